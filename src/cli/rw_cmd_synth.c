/* railwear synth — measured-like data from a configuration with effects switched
 * on (synth.h, docs/diagnose.md).
 *
 *   railwear synth CONFIG --effect NAME=VALUE --noise SIGMA --seed N --out FILE */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/cli.h"
#include "railwear/cliopt.h"
#include "railwear/commands.h"
#include "railwear/config.h"
#include "railwear/diagnose.h"
#include "railwear/error.h"
#include "railwear/log.h"
#include "railwear/synth.h"

#define MAX_LIST 256

#define CMD "synth"

enum {
    O_EFFECT = 1, O_NOISE, O_SEED, O_OUT, O_MILEAGES, O_QUANTITIES, O_WORK
};

static const rw_cli_option options[] = {
    {"effect", 0, 1, O_EFFECT, "NAME=VALUE",
     "effect and its parameter (\"none\": the case as it is); give it up to\n"
     "4 times to switch several effects on together"},
    {"noise", 0, 1, O_NOISE, "SIGMA", "standard deviation of the noise, mm (default 0)"},
    {"seed", 0, 1, O_SEED, "N", "random seed (default 1)"},
    {"out", 'o', 1, O_OUT, "FILE", "CSV written (required)"},
    {"mileages", 0, 1, O_MILEAGES, "LIST", "comma list of km (default: the model's step mileages)"},
    {"quantities", 0, 1, O_QUANTITIES, "LIST",
     "comma list of columns, e.g. Hb_mm,Qr_mm,max_wear_mm\n(default: every quantity the model defines)"},
    {"wheel", 0, 1, RW_CLI_CASE_WHEEL, "NAME", "wheel (default: campaign.report_wheel)"},
    {"work", 0, 1, O_WORK, "DIR", "directory of the model run (default FILE.run)"},
    {"set", 0, 1, RW_CLI_CASE_SET, "KEY=VALUE", "configuration override (repeatable)"},
    {"cache", 0, 1, RW_CLI_CASE_CACHE, "DIR", "keep the model run in DIR by configuration hash (reused)"},
    {"quiet", 'q', 0, RW_CLI_CASE_QUIET, NULL, "no progress messages"},
};

static const rw_cli_help help = RW_CLI_HELP_OF(
    "usage: railwear synth CONFIG --effect NAME=VALUE --noise SIGMA --seed N --out FILE [options]\n"
    "\n"
    "  Runs the case with one effect of the catalogue switched on (railwear diagnose\n"
    "  --list-effects) and writes the quantities of the reported wheel at the given\n"
    "  mileages plus Gaussian noise (GSL mt19937, reproducible for a seed), in the\n"
    "  measured-file format of railwear diagnose.\n"
    "\n"
    "options:\n",
    options, NULL);

/* What the command line asks for. */
typedef struct synth_args {
    rw_cli_case c;
    rw_synth_options o;
    const char *effect[RW_DIAGNOSE_MAX_EFFECTS], *work;
    size_t neffect;
    double km[MAX_LIST];
    int qs[RW_DQ_COUNT];
    char work_dir[4200];
} synth_args;

static int mileages_error(const char *v)
{
    return rw_cli_usage_error(CMD, "--mileages: increasing numbers >= 0 separated by commas, got ", v);
}

/* --mileages LIST: 0, or the usage error's exit status. */
static int take_mileages(synth_args *a, const char *v)
{
    if (!v)
        return rw_cli_usage_error(CMD, "--mileages needs a comma list of km", NULL);
    size_t n = 0;
    const char *q = v;
    while (*q) {
        char *end = NULL;
        double x = strtod(q, &end);
        if (end == q || !(x >= 0) || n >= MAX_LIST || (n > 0 && x < a->km[n - 1]))
            return mileages_error(v);
        a->km[n++] = x;
        q = end;
        if (*q == ',')
            q++;
        else if (*q)
            return mileages_error(v);
    }
    a->o.mileages = n > 0 ? a->km : NULL;
    a->o.n_mileages = n;
    return 0;
}

/* --quantities LIST: 0, or the usage error's exit status. */
static int take_quantities(synth_args *a, const char *v)
{
    if (!v)
        return rw_cli_usage_error(CMD, "--quantities needs a comma list of columns", NULL);
    size_t n = 0;
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", v);
    for (char *t = strtok(buf, ","); t; t = strtok(NULL, ",")) {
        int q = rw_diagnose_quantity_of_column(t);
        if (q < 0 || n >= RW_DQ_COUNT)
            return rw_cli_usage_error(CMD, "--quantities: unknown column ", t);
        a->qs[n++] = q;
    }
    a->o.quantities = n > 0 ? a->qs : NULL;
    a->o.n_quantities = n;
    return 0;
}

/* One of the command's own arguments (rw_cli_take_fn). */
static int take_arg(void *ctx, const rw_cli_parser *p, int id)
{
    synth_args *a = ctx;
    const char *v = p->value;
    switch (id) {
    case O_EFFECT:
        if (a->neffect >= RW_DIAGNOSE_MAX_EFFECTS)
            return rw_cli_usage_error(CMD, "--effect: at most 4 effects", NULL);
        return (a->effect[a->neffect++] = v) ? 0 : rw_cli_usage_error(CMD, "--effect needs NAME=VALUE", NULL);
    case O_NOISE:
        return rw_cli_take_nonneg(CMD, "--noise needs a number of mm >= 0, got ", v, &a->o.noise);
    case O_SEED: {
        char *end = NULL;
        errno = 0;
        unsigned long long s = v ? strtoull(v, &end, 10) : 0;
        if (!v || end == v || *end || errno || v[0] == '-')
            return rw_cli_usage_error(CMD, "--seed needs a whole number >= 0, got ", v ? v : "");
        a->o.seed = (unsigned long)s;
        return 0;
    }
    case O_OUT:
        return (a->o.out_path = v) && *v ? 0 : rw_cli_usage_error(CMD, "--out needs a file", NULL);
    case O_WORK:
        return (a->work = v) ? 0 : rw_cli_usage_error(CMD, "--work needs a directory", NULL);
    case O_MILEAGES: return take_mileages(a, v);
    case O_QUANTITIES: return take_quantities(a, v);
    default: return RW_CLI_NOT_MINE;
    }
}

/* The --effect texts into the set switched on: 0, or the exit status. */
static int take_effects(synth_args *a)
{
    rw_effect_set *set = &a->o.effects;
    for (size_t k = 0; k < a->neffect; k++) {
        const rw_effect *e = NULL;
        double v = 0;
        int rc = rw_synth_parse_effect(a->effect[k], &e, &v);
        if (rc < 0)
            return rw_cli_fail(CMD, rc);
        if (!e && a->neffect > 1)
            return rw_cli_usage_error(CMD, "--effect none cannot be combined with other effects", NULL);
        for (size_t j = 0; e && j < set->n; j++)
            if (set->e[j] == e)
                return rw_cli_usage_error(CMD, "--effect given twice for ", e->name);
        if (e) {
            set->e[set->n] = e;
            set->value[set->n++] = v;
        }
    }
    if (a->neffect == 0)
        return rw_cli_usage_error(CMD, "--effect NAME=VALUE is required (\"none\": the case as it is)", NULL);
    return 0;
}

/* The arguments into a: RW_CLI_RUN, or the exit status. */
static int parse_args(synth_args *a, int argc, char **argv)
{
    int rc = rw_cli_case_parse(&a->c, &help, argc, argv, take_arg, a);
    if (rc != RW_CLI_RUN)
        return rc;
    if (!a->o.out_path)
        return rw_cli_usage_error(CMD, "--out FILE is required", NULL);
    if ((rc = take_effects(a)))
        return rc;
    snprintf(a->work_dir, sizeof a->work_dir, "%s.run", a->o.out_path);
    a->o.config_path = a->c.config;
    a->o.cache_dir = a->c.cache_dir;
    a->o.wheel = a->c.wheel;
    a->o.work_dir = a->work ? a->work : a->work_dir;
    a->o.overrides = a->c.ovr;
    a->o.n_overrides = a->c.n_overrides;
    return RW_CLI_RUN;
}

int rw_cmd_synth(int argc, char **argv)
{
    static synth_args a = {.c = {.cmd = CMD}, .o = {.seed = 1}};
    int rc = parse_args(&a, argc, argv);
    if (rc != RW_CLI_RUN)
        return rc;
    if (a.c.quiet)
        rw_log_set_level(RW_LOG_ERROR);
    rc = rw_synth_run(&a.o);
    if (rc < 0)
        return rw_cli_fail(CMD, rc);
    if (!a.c.quiet)
        rw_log_info("synth: %s written", a.o.out_path);
    return 0;
}
