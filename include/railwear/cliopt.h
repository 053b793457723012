/* railwear — the command-line parser shared by the main job and the subcommands.
 *
 * A command declares its options once, as a table of rw_cli_option; getopt_long's
 * `struct option` array and short-option string are made from it, and so is the
 * option list of its --help.  The module adds -h, --help to every command (and
 * -V, --version where the help names a version).  Arguments come back in the order given (getopt_long
 * in RETURN_IN_ORDER mode): options with their value (--name=value or --name value,
 * -x value or -xvalue), the other arguments as RW_CLI_ARG, everything after "--" as
 * RW_CLI_ARG.  Long options may be abbreviated to a unique prefix (getopt_long). */
#ifndef RAILWEAR_CLIOPT_H
#define RAILWEAR_CLIOPT_H

#include <getopt.h>
#include <stddef.h>
#include <stdio.h>

#include "railwear/cli.h"
#include "railwear/config.h"

/* One option: long name, short letter (0: none), whether it takes a value, the id
 * the command switches on (> 0), the value's name and the help text for --help
 * ('\n' continues it on the next line).  An entry without a name is a heading line
 * of the option list (its help text). */
typedef struct rw_cli_option {
    const char *name;
    char letter;
    int has_value;
    int id;
    const char *value_name;
    const char *help;
} rw_cli_option;

#define RW_CLI_NOPTS(t) (sizeof(t) / sizeof((t)[0]))
#define RW_CLI_MAX_OPTIONS 48

/* A command's --help: the text before the option list, the options, the text after
 * it (or NULL), and the version --version prints (or NULL: no --version). */
typedef struct rw_cli_help {
    const char *text;
    const rw_cli_option *opts;
    size_t nopts;
    const char *after;
    const char *version;
} rw_cli_help;

#define RW_CLI_HELP_OF(text, opts, after) {(text), (opts), RW_CLI_NOPTS(opts), (after), NULL}

/* What rw_cli_next found (besides an option's id). */
enum {
    RW_CLI_END = 0,      /* no arguments left */
    RW_CLI_ARG = -1,     /* an argument that is no option: value */
    RW_CLI_UNKNOWN = -2, /* an unknown option, or a value given to an option that takes none: text */
    RW_CLI_HELP = -3     /* --help or --version, printed on stdout: the command ends with status 0 */
};

typedef struct rw_cli_parser {
    const rw_cli_help *help;
    const rw_cli_option *opts;
    size_t nopts;
    int argc;
    char **argv;
    struct option longs[RW_CLI_MAX_OPTIONS + 3];
    char letters[3 * RW_CLI_MAX_OPTIONS + 5];
    int rest;                    /* > 0 once getopt_long ended ("--"): the next argument */
    const char *value;           /* the option's value (NULL: missing), or the argument (RW_CLI_ARG) */
    int missing;                 /* the option takes a value, but the arguments ended */
    const char *text;            /* the argument as written: "--out=x", "-x" */
    const rw_cli_option *option; /* the option found */
    char letter_text[3];
} rw_cli_parser;

/* Start parsing argv[1..argc-1] against the options of help.  A table of more than
 * RW_CLI_MAX_OPTIONS options (a bug) raises RW_EINTERNAL and knows no option. */
void rw_cli_begin(rw_cli_parser *p, const rw_cli_help *help, int argc, char **argv);

/* The next argument: an option's id (its value NULL and `missing` set when the
 * value is missing at the end), RW_CLI_ARG, RW_CLI_UNKNOWN, RW_CLI_HELP (the help
 * or the version printed) or RW_CLI_END.  One parser at a time (getopt_long keeps
 * its state in globals). */
int rw_cli_next(rw_cli_parser *p);

/* rw_cli_next, an option whose value is missing at the end as RW_CLI_UNKNOWN. */
int rw_cli_next_strict(rw_cli_parser *p);

/* The argument after the last one as it stands (a second value of an option, as in
 * --generate NAME OUT), or NULL at the end. */
const char *rw_cli_take(rw_cli_parser *p);

/* Print a command's help: its text, the option list ("  -o, --out DIR   help", the
 * help texts in one column, --help and --version last), the text after it. */
void rw_cli_print_help(FILE *out, const rw_cli_help *help);

/* Text kept for each --set (key.path=value). */
#define RW_CLI_SET_MAX 1024
typedef char rw_cli_set_storage[RW_MAX_OVERRIDES][RW_CLI_SET_MAX];

/* Parse one --set text into ovr[*n] (text kept in storage[*n]) and count it.
 * RW_EUSAGE with a message when the text is malformed or there are too many. */
int rw_cli_add_override(rw_cfg_override *ovr, size_t *n, rw_cli_set_storage storage, const char *text);

/* What the commands that run a case (diagnose, synth) take alike, under the ids
 * below (a command's own ids stay under RW_CLI_CASE_SET): the CONFIG argument
 * (one), --set (repeatable), --cache DIR, --wheel NAME and --quiet.  Large (the
 * --set texts): keep it static. */
enum { RW_CLI_CASE_SET = 200, RW_CLI_CASE_CACHE, RW_CLI_CASE_WHEEL, RW_CLI_CASE_QUIET };
typedef struct rw_cli_case {
    const char *cmd;
    const char *config;
    const char *cache_dir;
    const char *wheel;
    int quiet;
    size_t n_overrides;
    rw_cfg_override ovr[RW_MAX_OVERRIDES];
    rw_cli_set_storage storage;
} rw_cli_case;

/* What a case command's own handler of one argument returns besides 0 (taken) and
 * an exit status > 0. */
enum {
    RW_CLI_DONE = -1,    /* the command's work done (a listing): exit 0 */
    RW_CLI_NOT_MINE = -2, /* not a command's own option: CONFIG or a common one */
    RW_CLI_RUN = -3       /* rw_cli_case_parse: every argument taken, run */
};
typedef int (*rw_cli_take_fn)(void *ctx, const rw_cli_parser *p, int id);

/* Parse the arguments of a case command: each through take, the ones it leaves
 * (RW_CLI_NOT_MINE) as the common ones; a CONFIG is required.  RW_CLI_RUN
 * when all went well, else the exit status (0 after RW_CLI_DONE or --help, 1 after
 * "railwear CMD: error: ..." on stderr). */
int rw_cli_case_parse(rw_cli_case *c, const rw_cli_help *help, int argc, char **argv, rw_cli_take_fn take,
                      void *ctx);

/* A finite number >= 0 from text into *out: 0, or when text is NULL or no such
 * number the exit status 1 after "railwear CMD: error: MSG TEXT". */
int rw_cli_take_nonneg(const char *cmd, const char *msg, const char *text, double *out);

/* The number of option --name from text (inf, .inf, flat = infinity, with a sign);
 * RW_EUSAGE "--name: 'text' is not a number" otherwise. */
int rw_cli_parse_double(const char *name, const char *text, double *out);

/* Print "railwear CMD: error: <the last error>" to stderr; the exit status of rc. */
int rw_cli_fail(const char *cmd, int rc);

/* Print "railwear CMD: error: MSG ARG" and the --help hint to stderr; returns 1. */
int rw_cli_usage_error(const char *cmd, const char *msg, const char *arg);

#endif
