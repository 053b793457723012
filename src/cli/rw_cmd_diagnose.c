/* railwear diagnose — where the model and the field disagree, and which missing
 * effect explains it (diagnose.h, docs/diagnose.md).
 *
 *   railwear diagnose CONFIG --measured FILE [--json] [--out DIR] [--noise MM] ... */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "railwear/cli.h"
#include "railwear/cliopt.h"
#include "railwear/commands.h"
#include "railwear/config.h"
#include "railwear/diagnose.h"
#include "railwear/effects.h"
#include "railwear/error.h"
#include "railwear/fsutil.h"
#include "railwear/log.h"
#include "railwear/progress.h"

#define CMD "diagnose"

enum {
    O_MEASURED = 1, O_OUT, O_JSON, O_NOISE, O_THRESHOLD, O_MAX_FITS, O_MAX_EFFECTS, O_MAX_WHEEL_STEPS, O_ONLY,
    O_RAIL_STEP, O_LIST_EFFECTS, O_THREADS
};

static const rw_cli_option options[] = {
    {"measured", 0, 1, O_MEASURED, "FILE", "measured data (required)"},
    {"out", 'o', 1, O_OUT, "DIR", "output directory (default out/diagnose_<CONFIG name>)"},
    {"json", 0, 0, O_JSON, NULL,
     "print one JSON object (named_effect, fitted, gap_before,\ngap_after, ranking, ...) instead of the report"},
    {"noise", 0, 1, O_NOISE, "MM", "measurement noise (standard deviation); default: estimated"},
    {"threshold", 0, 1, O_THRESHOLD, "D", "AICc drop a candidate must earn (default 10)"},
    {"max-fits", 0, 1, O_MAX_FITS, "N", "candidates fitted after screening (default 2)"},
    {"max-effects", 0, 1, O_MAX_EFFECTS, "N", "effects the forward selection may name (default 3, at most 4)"},
    {"max-wheel-steps", 0, 1, O_MAX_WHEEL_STEPS, "N",
     "cap of the wheel steps run to the last measured mileage\n(default 40)"},
    {"only", 0, 1, O_ONLY, "LIST", "comma list of catalogue names to try"},
    {"wheel", 0, 1, RW_CLI_CASE_WHEEL, "NAME", "wheel compared (default: campaign.report_wheel)"},
    {"rail-step", 0, 1, O_RAIL_STEP, "N", "rail step compared (default: the last)"},
    {"set", 0, 1, RW_CLI_CASE_SET, "KEY=VALUE", "configuration override (repeatable), as for the main job"},
    {"cache", 0, 1, RW_CLI_CASE_CACHE, "DIR", "keep model runs in DIR by configuration hash and reuse them"},
    {"list-effects", 0, 0, O_LIST_EFFECTS, NULL, "print the effect catalogue and exit"},
    {"threads", 'j', 1, O_THREADS, "N", "OpenMP threads of each run"},
    {"quiet", 'q', 0, RW_CLI_CASE_QUIET, NULL, "no progress messages"},
};

static const rw_cli_help help = RW_CLI_HELP_OF(
    "usage: railwear diagnose CONFIG --measured FILE [options]\n"
    "\n"
    "  Runs the case, compares it with the measurements (gap per quantity, per zone of\n"
    "  the wheel profile and over mileage), then tries every candidate missing effect of\n"
    "  the catalogue that the case lacks: screening at a few values, a 1-D Brent fit of\n"
    "  the best, an AICc score that charges each fitted parameter.  When the winner\n"
    "  earns its parameter, forward selection adds the next effect that lowers the AICc\n"
    "  most, refits all named effects jointly (GSL nonlinear least squares), and stops\n"
    "  when none earns its parameter; each value gets a 95 % interval, and effects\n"
    "  correlated beyond 0.9 are reported as confounded.  The model runs as far as the\n"
    "  measurements reach (wheel steps added up to --max-wheel-steps); values beyond\n"
    "  it are not compared.  The named effects are written as a corrected\n"
    "  configuration, rerun, and shown before/after.  Files in the output directory:\n"
    "  report.md, diagnose.json, corrected.yaml, diagnose.png, runs/ (every model run).\n"
    "\n"
    "  FILE: CSV, header line mileage_km,<quantities> with quantities among Hb_mm Lbe_mm\n"
    "        Qr_mm Sh_mm Sd_mm qR_mm max_wear_mm wear_tread_mm wear_flange_root_mm\n"
    "        wear_flange_mm wear_flange_tip_mm mean_wear_tread_mm mean_wear_flange_root_mm\n"
    "        mean_wear_flange_mm mean_wear_flange_tip_mm (mm; every field of a row given)\n"
    "\n"
    "options:\n",
    options, NULL);

static void list_effects(FILE *fp)
{
    for (size_t i = 0; i < rw_effects_count(); i++) {
        const rw_effect *e = rw_effects_get(i);
        fprintf(fp, "%-22s %s\n%22s parameter %s in [%g, %g] %s; sets %s\n%22s signature: %s; %s; %s\n", e->name,
                e->title, "", e->param, e->lo, e->hi, e->unit, e->paths, "", e->zone, e->trend, e->quantity);
    }
}

/* What the command line asks for. */
typedef struct diagnose_args {
    rw_cli_case c;
    rw_diagnose_options o;
    int json;
    char out_dir[4096];
} diagnose_args;

/* A whole-number option: 0, or the usage error's exit status. */
static int take_count(diagnose_args *a, int id, const char *v)
{
    char *end = NULL;
    errno = 0;
    long x = v ? strtol(v, &end, 10) : -1;
    if (!v || end == v || *end || errno || x < 0 || x > 4096)
        return rw_cli_usage_error(CMD, "a whole number >= 0 is needed, got ", v ? v : "");
    if (id == O_MAX_EFFECTS && (x < 1 || x > RW_DIAGNOSE_MAX_EFFECTS))
        return rw_cli_usage_error(CMD, "--max-effects needs 1 to 4, got ", v);
    if (id == O_MAX_WHEEL_STEPS && (x < 1 || x > 1000))
        return rw_cli_usage_error(CMD, "--max-wheel-steps needs 1 to 1000, got ", v);
    switch (id) {
    case O_MAX_FITS: a->o.max_fits = (int)x; break;
    case O_MAX_EFFECTS: a->o.max_effects = (int)x; break;
    case O_MAX_WHEEL_STEPS: a->o.max_wheel_steps = (int)x; break;
    case O_RAIL_STEP: a->o.rail_step = (int)x; break;
    default: a->o.threads = (int)x; break;
    }
    return 0;
}

/* One of the command's own arguments (rw_cli_take_fn). */
static int take_arg(void *ctx, const rw_cli_parser *p, int id)
{
    diagnose_args *a = ctx;
    const char *v = p->value;
    switch (id) {
    case O_LIST_EFFECTS:
        list_effects(stdout);
        return RW_CLI_DONE;
    case O_JSON: a->json = 1; return 0;
    case O_MEASURED:
        return (a->o.measured_path = v) ? 0 : rw_cli_usage_error(CMD, "--measured needs a file", NULL);
    case O_OUT:
        if (!v || !*v)
            return rw_cli_usage_error(CMD, "--out needs a directory", NULL);
        snprintf(a->out_dir, sizeof a->out_dir, "%s", v);
        return 0;
    case O_NOISE:
        return rw_cli_take_nonneg(CMD, "--noise needs a number of mm >= 0, got ", v, &a->o.noise);
    case O_THRESHOLD:
        return rw_cli_take_nonneg(CMD, "--threshold needs a number >= 0, got ", v, &a->o.threshold);
    case O_MAX_FITS:
    case O_MAX_EFFECTS:
    case O_MAX_WHEEL_STEPS:
    case O_RAIL_STEP:
    case O_THREADS: return take_count(a, id, v);
    case O_ONLY:
        return (a->o.only = v) ? 0 : rw_cli_usage_error(CMD, "--only needs a comma list of effects", NULL);
    default: return RW_CLI_NOT_MINE;
    }
}

/* The arguments into a: RW_CLI_RUN, or the exit status. */
static int parse_args(diagnose_args *a, int argc, char **argv)
{
    int rc = rw_cli_case_parse(&a->c, &help, argc, argv, take_arg, a);
    if (rc != RW_CLI_RUN)
        return rc;
    if (!a->o.measured_path)
        return rw_cli_usage_error(CMD, "--measured FILE is required", NULL);
    if (!a->out_dir[0]) {
        char stem[256];
        rw_path_stem(stem, sizeof stem, a->c.config);
        snprintf(a->out_dir, sizeof a->out_dir, "out/diagnose_%s", stem);
    }
    a->o.config_path = a->c.config;
    a->o.cache_dir = a->c.cache_dir;
    a->o.wheel = a->c.wheel;
    a->o.out_dir = a->out_dir;
    a->o.overrides = a->c.ovr;
    a->o.n_overrides = a->c.n_overrides;
    return RW_CLI_RUN;
}

/* The report the run wrote, to stdout. */
static void print_report(const char *out_dir)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/report.md", out_dir);
    FILE *fp = fopen(path, "r");
    if (!fp)
        return;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, fp)) > 0)
        fwrite(buf, 1, n, stdout);
    fclose(fp);
}

int rw_cmd_diagnose(int argc, char **argv)
{
    static diagnose_args a = {.c = {.cmd = CMD}, .o = RW_DIAGNOSE_OPTIONS_INIT};
    static rw_diagnose_result res;
    int rc = parse_args(&a, argc, argv);
    if (rc != RW_CLI_RUN)
        return rc;
    if (a.c.quiet)
        rw_log_set_level(RW_LOG_ERROR);
#ifdef _OPENMP
    if (a.o.threads > 0)
        omp_set_num_threads(a.o.threads);
#endif
    rc = rw_diagnose_run(&res, &a.o);
    if (rc < 0)
        return rw_cli_fail(CMD, rc);
    if (!a.json)
        print_report(a.out_dir);
    else if ((rc = rw_diagnose_write_json(stdout, &res)) < 0)
        return rw_cli_fail(CMD, rc);
    return 0;
}
