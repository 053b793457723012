/* railwear — the command-line parser shared by the commands (see cliopt.h). */
#include "railwear/cliopt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "railwear/error.h"

/* The options every command has: --help, and --version where the help names a version. */
static const rw_cli_option std_options[] = {
    {"help", 'h', 0, RW_CLI_HELP, NULL, "this text"},
    {"version", 'V', 0, RW_CLI_HELP, NULL, "print the version"},
};

static size_t n_std(const rw_cli_help *h)
{
    return h->version ? 2 : 1;
}

/* getopt_long's val of entry k: its letter, else 256 + k (beyond any letter). */
static int val_of(const rw_cli_option *o, size_t k)
{
    return o->letter ? (unsigned char)o->letter : 256 + (int)k;
}

static const rw_cli_option *option_of_val(const rw_cli_parser *p, int val)
{
    for (size_t k = 0; k < p->nopts; k++)
        if (p->opts[k].name && val_of(&p->opts[k], k) == val)
            return &p->opts[k];
    for (size_t k = 0; k < n_std(p->help); k++)
        if (std_options[k].letter == val)
            return &std_options[k];
    return NULL;
}

/* Option o into the getopt_long tables (nl and ns their lengths so far). */
static void add_option(rw_cli_parser *p, const rw_cli_option *o, int val, size_t *nl, size_t *ns)
{
    if (o->letter) {
        p->letters[(*ns)++] = o->letter;
        if (o->has_value)
            p->letters[(*ns)++] = ':';
    }
    p->longs[(*nl)++] = (struct option){o->name, o->has_value ? required_argument : no_argument, NULL, val};
}

void rw_cli_begin(rw_cli_parser *p, const rw_cli_help *help, int argc, char **argv)
{
    size_t nopts = help->nopts;
    memset(p, 0, sizeof *p);
    if (nopts > RW_CLI_MAX_OPTIONS) {
        RW_ERROR(RW_EINTERNAL, "%zu options, at most %d", nopts, RW_CLI_MAX_OPTIONS);
        nopts = 0;
    }
    p->help = help;
    p->opts = help->opts;
    p->nopts = nopts;
    p->argc = argc;
    p->argv = argv;
    size_t nl = 0, ns = 0;
    p->letters[ns++] = '-'; /* the other arguments in order, as 1 (RETURN_IN_ORDER) */
    p->letters[ns++] = ':'; /* a missing value as ':' */
    for (size_t k = 0; k < nopts; k++)
        if (p->opts[k].name)
            add_option(p, &p->opts[k], val_of(&p->opts[k], k), &nl, &ns);
    for (size_t k = 0; k < n_std(help); k++)
        add_option(p, &std_options[k], std_options[k].letter, &nl, &ns);
    p->letters[ns] = '\0';
    p->longs[nl] = (struct option){NULL, 0, NULL, 0};
    optind = 0; /* glibc: a full reset, so that every parse in the process starts afresh */
    opterr = 0;
}

/* The argument as written for a message: the whole word of a long option, "-x" of a
 * letter. */
static const char *written(rw_cli_parser *p, int letter)
{
    if (letter) {
        snprintf(p->letter_text, sizeof p->letter_text, "-%c", letter);
        return p->letter_text;
    }
    return p->argv[optind - 1];
}

int rw_cli_next(rw_cli_parser *p)
{
    p->value = p->text = NULL;
    p->option = NULL;
    p->missing = 0;
    if (p->rest > 0) {
        if (p->rest >= p->argc)
            return RW_CLI_END;
        p->value = p->text = p->argv[p->rest++];
        return RW_CLI_ARG;
    }
    int c = getopt_long(p->argc, p->argv, p->letters, p->longs, NULL);
    switch (c) {
    case -1: /* the end, or "--": what follows are arguments */
        p->rest = optind;
        return rw_cli_next(p);
    case 1:
        p->value = p->text = optarg;
        return RW_CLI_ARG;
    case '?': /* unknown; or known (optopt its val) but given a value it does not take */
        p->option = optopt ? option_of_val(p, optopt) : NULL;
        p->text = written(p, optopt && !p->option ? optopt : 0);
        p->option = NULL;
        return RW_CLI_UNKNOWN;
    case ':':
        p->option = option_of_val(p, optopt);
        p->text = written(p, 0);
        p->missing = 1;
        return p->option ? p->option->id : RW_CLI_UNKNOWN;
    default:
        p->option = option_of_val(p, c);
        if (p->option && p->option->id == RW_CLI_HELP) {
            if (p->option == &std_options[1])
                printf("%s\n", p->help->version);
            else
                rw_cli_print_help(stdout, p->help);
            return RW_CLI_HELP;
        }
        p->value = optarg;
        /* the word of the option: before its value when that is the next word */
        p->text = optarg && optind >= 2 && optarg == p->argv[optind - 1] ? p->argv[optind - 2] : written(p, 0);
        return p->option ? p->option->id : RW_CLI_UNKNOWN;
    }
}

int rw_cli_next_strict(rw_cli_parser *p)
{
    int id = rw_cli_next(p);
    return p->missing ? RW_CLI_UNKNOWN : id;
}

const char *rw_cli_take(rw_cli_parser *p)
{
    if (p->rest > 0)
        return p->rest < p->argc ? p->argv[p->rest++] : NULL;
    return optind < p->argc ? p->argv[optind++] : NULL;
}

/* "  -o, --out DIR" or "      --set KEY=VALUE" (no letters in the table: "  --set ..."). */
static int left_column(char *buf, size_t n, const rw_cli_option *o, int letters)
{
    const char *v = o->has_value && o->value_name ? o->value_name : "";
    const char *sep = *v ? " " : "";
    if (o->letter)
        return snprintf(buf, n, "  -%c, --%s%s%s", o->letter, o->name, sep, v);
    return snprintf(buf, n, "  %s--%s%s%s", letters ? "    " : "", o->name, sep, v);
}

static void print_options(FILE *out, const rw_cli_option *opts, size_t nopts)
{
    enum { WIDEST = 26 };
    char left[128];
    int letters = 0, width = 0;
    for (size_t k = 0; k < nopts; k++)
        letters |= opts[k].name && opts[k].letter;
    for (size_t k = 0; k < nopts; k++) {
        int w = opts[k].name ? left_column(left, sizeof left, &opts[k], letters) : 0;
        if (w <= WIDEST && w > width)
            width = w;
    }
    for (size_t k = 0; k < nopts; k++) {
        const rw_cli_option *o = &opts[k];
        if (!o->name) {
            fprintf(out, "%s\n", o->help);
            continue;
        }
        int w = left_column(left, sizeof left, o, letters);
        const char *h = o->help ? o->help : "";
        if (w > width)
            fprintf(out, "%s\n%*s", left, width + 2, "");
        else
            fprintf(out, "%-*s", width + 2, left);
        for (const char *nl; (nl = strchr(h, '\n')); h = nl + 1)
            fprintf(out, "%.*s\n%*s", (int)(nl - h), h, width + 2, "");
        fprintf(out, "%s\n", h);
    }
}

void rw_cli_print_help(FILE *out, const rw_cli_help *help)
{
    rw_cli_option rows[RW_CLI_MAX_OPTIONS + 2];
    size_t n = 0;
    for (size_t k = 0; k < help->nopts && k < RW_CLI_MAX_OPTIONS; k++)
        rows[n++] = help->opts[k];
    for (size_t k = 0; k < n_std(help); k++)
        rows[n++] = std_options[k];
    if (help->text)
        fputs(help->text, out);
    print_options(out, rows, n);
    if (help->after)
        fputs(help->after, out);
}

int rw_cli_add_override(rw_cfg_override *ovr, size_t *n, rw_cli_set_storage storage, const char *text)
{
    if (!text)
        return RW_ERROR(RW_EUSAGE, "--set needs key.path=value");
    if (*n >= RW_MAX_OVERRIDES)
        return RW_ERROR(RW_EUSAGE, "too many --set options (at most %d)", RW_MAX_OVERRIDES);
    RW_CHECK(rw_cfg_parse_override(text, &ovr[*n], storage[*n], sizeof storage[0]));
    (*n)++;
    return 0;
}

/* One argument common to the case commands: 0, or the usage error's exit status. */
static int case_arg(rw_cli_case *c, const rw_cli_parser *p, int id)
{
    const char *v = p->value;
    switch (id) {
    case RW_CLI_CASE_SET:
        return rw_cli_add_override(c->ovr, &c->n_overrides, c->storage, v) < 0
                   ? rw_cli_usage_error(c->cmd, rw_error_message(), NULL)
                   : 0;
    case RW_CLI_CASE_CACHE:
        return (c->cache_dir = v) ? 0 : rw_cli_usage_error(c->cmd, "--cache needs a directory", NULL);
    case RW_CLI_CASE_WHEEL:
        return (c->wheel = v) ? 0 : rw_cli_usage_error(c->cmd, "--wheel needs a wheel name", NULL);
    case RW_CLI_CASE_QUIET: c->quiet = 1; return 0;
    case RW_CLI_HELP: return RW_CLI_DONE;
    case RW_CLI_ARG:
        if (c->config)
            return rw_cli_usage_error(c->cmd, "one CONFIG only; unexpected ", v);
        c->config = v;
        return 0;
    default: return rw_cli_usage_error(c->cmd, "unknown option ", p->text);
    }
}

int rw_cli_case_parse(rw_cli_case *c, const rw_cli_help *help, int argc, char **argv, rw_cli_take_fn take,
                      void *ctx)
{
    rw_cli_parser p;
    rw_cli_begin(&p, help, argc, argv);
    for (int id; (id = rw_cli_next(&p)) != RW_CLI_END;) {
        int rc = take(ctx, &p, id);
        if (rc == RW_CLI_NOT_MINE)
            rc = case_arg(c, &p, id);
        if (rc)
            return rc == RW_CLI_DONE ? 0 : rc;
    }
    return c->config ? RW_CLI_RUN : rw_cli_usage_error(c->cmd, "no CONFIG given", NULL);
}

int rw_cli_take_nonneg(const char *cmd, const char *msg, const char *text, double *out)
{
    char *end = NULL;
    double x = text ? strtod(text, &end) : NAN;
    if (!text || end == text || *end || !(x >= 0) || !isfinite(x))
        return rw_cli_usage_error(cmd, msg, text ? text : "");
    *out = x;
    return 0;
}

int rw_cli_fail(const char *cmd, int rc)
{
    fprintf(stderr, "railwear %s: error: %s\n", cmd, rw_error_message());
    return rw_error_exit_status(rc);
}

int rw_cli_usage_error(const char *cmd, const char *msg, const char *arg)
{
    fprintf(stderr, "railwear %s: error: %s%s\nTry 'railwear %s --help'.\n", cmd, msg, arg ? arg : "", cmd);
    return 1;
}

int rw_cli_parse_double(const char *name, const char *text, double *out)
{
    char *end = NULL;
    const char *t = text;
    while (*t == ' ')
        t++;
    const char *u = t + (*t == '+' || *t == '-');
    if (strcasecmp(u, "inf") == 0 || strcasecmp(u, ".inf") == 0 || strcasecmp(u, "flat") == 0) {
        *out = *t == '-' ? -INFINITY : INFINITY;
        return 0;
    }
    double v = strtod(t, &end);
    if (end == t || *end || isnan(v))
        return RW_ERROR(RW_EUSAGE, "--%s: '%s' is not a number", name, text);
    *out = v;
    return 0;
}
