/* railwear — command line: the main job and the subcommand dispatch. */
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "railwear/campaign.h"
#include "railwear/case.h"
#include "railwear/cli.h"
#include "railwear/cliopt.h"
#include "railwear/commands.h"
#include "railwear/config.h"
#include "railwear/error.h"
#include "railwear/fsutil.h"
#include "railwear/log.h"
#include "railwear/progress.h"
#include "railwear/signal.h"
#include "railwear/sweep.h"
#include "railwear/version.h"

typedef struct rw_command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *help;
} rw_command;

static const rw_command commands[] = {
    {"contact", rw_cmd_contact, "one wheel-rail contact: geometry, Hertz ellipse, creep forces, wear"},
    {"profile", rw_cmd_profile, "wheel and rail profiles: generate, inspect, reference dimensions"},
    {"irregularity", rw_cmd_irregularity, "check a measured track-irregularity CSV, its PSD against the German spectra"},
    {"collect", rw_cmd_collect, "merge the summary.json of the tasks of a sweep into one CSV table"},
    {"diagnose", rw_cmd_diagnose, "compare with measurements, find and fit the missing effect"},
    {"synth", rw_cmd_synth, "measured-like data from a case with an effect switched on"},
    {"line", rw_cmd_line, "sections of a line from a track survey (curvature CSV) or a map (GeoJSON)"},
};
#define N_COMMANDS (sizeof commands / sizeof commands[0])

enum {
    O_OUT = 1, O_SET, O_THREADS, O_CHECK, O_RESUME, O_SWEEP, O_TASK_INDEX, O_LIST_TASKS, O_QUIET, O_VERBOSE,
    O_HELP_CONFIG, O_MARKDOWN
};

static const rw_cli_option main_options[] = {
    {"out", 'o', 1, O_OUT, "DIR", "output directory (default: out/<CONFIG name>/)"},
    {"set", 0, 1, O_SET, "KEY=VALUE",
     "override one configuration value after the file, e.g.\n--set vehicle.wheel_radius=0.33 or\n"
     "--set line.sections[2].radius=25; typed and checked\nlike the file (repeatable, applied in order)"},
    {"threads", 'j', 1, O_THREADS, "N",
     "OpenMP threads, also -jN (default: OMP_NUM_THREADS or all cores);\nresults do not depend on N"},
    {"check", 0, 0, O_CHECK, NULL, "validate CONFIG, print a summary and exit"},
    {"resume", 0, 0, O_RESUME, NULL, "continue after the last finished step in the output dir"},
    {"sweep", 0, 1, O_SWEEP, "FILE",
     "run one task of a parameter sweep (YAML: grid: or tasks:,\nsee docs/hpc.md); its overrides follow the --set "
     "ones and\nit writes to OUT/<task name>/ (default OUT: out/<FILE name>)"},
    {"task-index", 0, 1, O_TASK_INDEX, "N",
     "the task to run, from 0 (default: $SLURM_ARRAY_TASK_ID);\n'all' runs every task in turn"},
    {"list-tasks", 0, 0, O_LIST_TASKS, NULL, "with --sweep: print the tasks and exit (no CONFIG needed)"},
    {"quiet", 'q', 0, O_QUIET, NULL, "only errors; no progress bar"},
    {"verbose", 'v', 0, O_VERBOSE, NULL, "debug messages"},
    {"help-config", 0, 0, O_HELP_CONFIG, NULL, "list every configuration key: type, unit, range, default"},
    {"markdown", 0, 0, O_MARKDOWN, NULL, "with --help-config: print it as Markdown (docs/config.md)"},
};

static const char help_head[] =
    "railwear " RW_VERSION " - wheel and rail wear and rolling contact fatigue over service life\n"
    "\n"
    "Usage:\n"
    "  railwear [options] CONFIG        run the campaign of a case file\n"
    "  railwear COMMAND [args]          run a tool (railwear COMMAND --help)\n"
    "  railwear help [COMMAND]          this text, or the help of COMMAND\n"
    "\n"
    "What it does:\n"
    "  For the vehicle, line, track and materials described in CONFIG (YAML), railwear\n"
    "  simulates vehicle-track dynamics, finds the wheel-rail contact points, solves\n"
    "  the contact (Hertz + Kalker/FASTSIM), accumulates wear (USFD / Archard) and\n"
    "  fatigue damage, and updates the wheel and rail profiles step by step over the\n"
    "  mileage.  Results: profile evolution, wear depths, reference dimensions, plots.\n"
    "\n"
    "Commands:\n";

static const char help_after[] =
    "\n"
    "Outputs:\n"
    "  Everything goes to the output directory: step CSVs, summary.json, plots/*.png,\n"
    "  report.md and run.json (version, configuration hash, start and end time, wall\n"
    "  time, list of files).  Each file is written to a temporary name and renamed, so\n"
    "  an interrupted run leaves no half-written file; Ctrl-C (or SIGTERM) stops at the\n"
    "  next step boundary after a checkpoint, and --resume continues from it.\n"
    "  Messages and progress go to stderr; --check and --help-config print to stdout.\n"
    "\n"
    "Exit status:\n"
    "  0 success   1 usage error   2 bad input (configuration or data file)\n"
    "  3 numerical failure   4 I/O failure   130 interrupted (SIGINT)   143 (SIGTERM)\n"
    "\n"
    "Examples:\n"
    "  railwear --check config/florence_tram.yaml\n"
    "  railwear config/florence_tram.yaml --out out/florence --threads 8\n"
    "  railwear config/florence_tram.yaml --set vehicle.wheel_radius=0.33 --quiet\n"
    "  railwear --help-config | less\n"
    "  railwear --sweep sweep.yaml --list-tasks\n"
    "  railwear config/florence_tram.yaml --sweep sweep.yaml --task-index 3 --out out/sw\n"
    "  railwear collect out/sw --out out/sw/collect.csv\n"
    "  railwear contact --help\n"
    "  railwear line data/lines/tram_loop.geojson --json\n"
    "\n"
    "Documentation: README.md, docs/architecture.md, docs/config.md (make docs).\n";

/* The text before the options: help_head and the list of commands (help_text_init). */
static char help_text[sizeof help_head + N_COMMANDS * 160 + 32];

static const rw_cli_help main_help = {help_text, main_options, RW_CLI_NOPTS(main_options), help_after,
                                      "railwear " RW_VERSION};

static void help_text_init(void)
{
    size_t n = (size_t)snprintf(help_text, sizeof help_text, "%s", help_head);
    for (size_t i = 0; i < N_COMMANDS && n < sizeof help_text; i++)
        n += (size_t)snprintf(help_text + n, sizeof help_text - n, "  %-10s %s\n", commands[i].name,
                              commands[i].help);
    if (n < sizeof help_text)
        snprintf(help_text + n, sizeof help_text - n, "\nOptions (main job):\n");
}

static int usage_error(const char *fmt, const char *arg)
{
    fprintf(stderr, "railwear: error: ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, "\nTry 'railwear --help' for more information.\n");
    return 1;
}

static const rw_command *find_command(const char *name)
{
    for (size_t i = 0; i < N_COMMANDS; i++)
        if (strcmp(commands[i].name, name) == 0)
            return &commands[i];
    return NULL;
}

/* "task 3 of sweep.yaml: " while a sweep task runs, else "". */
static char error_context[1200];

static int print_error(int rc)
{
    fprintf(stderr, "railwear: error: %s%s\n", error_context,
            rw_error_message()[0] ? rw_error_message() : rw_error_name(rc));
    if (rw_log_enabled(RW_LOG_DEBUG) && rw_error_origin()[0])
        fprintf(stderr, "railwear: debug: raised at %s\n", rw_error_origin());
    if (rc == RW_EINTERRUPT) {
        int st = rw_signal_exit_status();
        return st ? st : 130;
    }
    return rw_error_exit_status(rc);
}

/* The output directory: --out as given, else out/<name of the file at path>. */
static void out_dir_of(char *buf, size_t n, const char *given, const char *path)
{
    if (given) {
        snprintf(buf, n, "%s", given);
    } else {
        char stem[256];
        rw_path_stem(stem, sizeof stem, path);
        snprintf(buf, n, "out/%s", stem);
    }
}

static int run_main_job(rw_run_options *opt)
{
    rw_case c;
    memset(&c, 0, sizeof c);
    int rc = rw_case_load(opt->config_path, opt->overrides, opt->n_overrides, &c);
    if (rc < 0)
        return print_error(rc);
    if (opt->check) {
        rw_case_print_summary(stdout, &c);
        printf("configuration OK: %s (hash %016llx)\n", opt->config_path, rw_cfg_hash(&rw_case_schema, &c));
        rw_case_free(&c);
        return 0;
    }
    char out_dir[4096];
    out_dir_of(out_dir, sizeof out_dir, opt->out_dir, opt->config_path);
    rc = rw_mkdir_p(out_dir);
    if (rc < 0) {
        rw_case_free(&c);
        return print_error(rc);
    }
    rw_log_info("railwear %s: case '%s' -> %s/", RW_VERSION, c.name ? c.name : opt->config_path, out_dir);
    rw_run_info info = {.version = RW_VERSION, .config_path = opt->config_path,
                        .config_hash = rw_cfg_hash(&rw_case_schema, &c), .start_time = rw_wall_time()};
    rw_campaign_options co = RW_CAMPAIGN_OPTIONS_INIT;
    co.resume = opt->resume;
    rc = rw_campaign_run(&c, &co, out_dir);
    info.end_time = rw_wall_time();
    info.status = rc == 0 ? "ok" : rc == RW_EINTERRUPT ? "interrupted" : "failed";
    char saved[2048];
    int saved_code = rc;
    if (rc < 0)
        snprintf(saved, sizeof saved, "%s", rw_error_message());
    int mrc = rw_run_manifest_write(out_dir, &info);
    if (rc < 0) {
        if (mrc < 0)
            rw_log_warn("%s", rw_error_message());
        rw_error_set(saved_code, __FILE__, __LINE__, __func__, "%s", saved);
    } else {
        rc = mrc;
    }
    rw_case_free(&c);
    rw_registry_clear();
    if (rc < 0)
        return print_error(rc);
    rw_log_info("done: %s/run.json (%.1f s)", out_dir, info.end_time - info.start_time);
    return 0;
}

/* Options of a sweep run (--sweep, --task-index, --list-tasks). */
typedef struct sweep_options {
    const char *path;
    const char *index_text; /* --task-index value, or NULL */
    int list;
} sweep_options;

/* One task: its overrides appended after the command-line ones, its own output
 * directory OUT/<name>/ with task.json, then the main job. */
static int run_sweep_task(rw_run_options *opt, const rw_sweep *sw, size_t index, const char *root)
{
    rw_sweep_task t;
    size_t n_cli = opt->n_overrides;
    if (rw_sweep_task_get(sw, index, &t) < 0)
        return print_error(RW_EUSAGE);
    if (n_cli + t.n > RW_MAX_OVERRIDES)
        return usage_error("too many overrides with the sweep task (at most %s)", "256");
    for (size_t i = 0; i < t.n; i++)
        opt->overrides[n_cli + i] = t.overrides[i];
    opt->n_overrides = n_cli + t.n;
    char dir[4096];
    int rc = 0;
    snprintf(error_context, sizeof error_context, "task %zu of %s (%s): ", index, rw_sweep_path(sw), t.where);
    if ((rc = rw_path_join(dir, sizeof dir, root, t.name)) < 0 || (!opt->check && (rc = rw_mkdir_p(dir)) < 0) ||
        (!opt->check && (rc = rw_sweep_write_task_json(dir, sw, index, opt->overrides, n_cli)) < 0)) {
        rc = print_error(rc);
    } else {
        const char *saved = opt->out_dir;
        opt->out_dir = dir;
        rw_log_info("sweep %s: task %zu of %zu%s%s%s", rw_sweep_path(sw), index, rw_sweep_count(sw),
                    opt->check ? "" : " -> ", opt->check ? "" : dir, opt->check ? "" : "/");
        rc = run_main_job(opt);
        opt->out_dir = saved;
    }
    error_context[0] = '\0';
    opt->n_overrides = n_cli;
    return rc;
}

static int run_sweep(rw_run_options *opt, const sweep_options *so)
{
    rw_sweep *sw = NULL;
    int rc = rw_sweep_load(&sw, so->path);
    if (rc < 0)
        return print_error(rc);
    size_t count = rw_sweep_count(sw);
    if (so->list) {
        rw_sweep_print(stdout, sw);
        rw_sweep_free(sw);
        return 0;
    }
    const char *text = so->index_text, *what = "--task-index";
    if (!text && getenv("SLURM_ARRAY_TASK_ID") && getenv("SLURM_ARRAY_TASK_ID")[0]) {
        text = getenv("SLURM_ARRAY_TASK_ID");
        what = "SLURM_ARRAY_TASK_ID";
    }
    if (!text && opt->check)
        text = "all"; /* --check --sweep validates every task */
    if (!text) {
        fprintf(stderr,
                "railwear: error: --sweep %s: which task? give --task-index N (0..%zu) or 'all', or run it in a "
                "Slurm job array (SLURM_ARRAY_TASK_ID); --list-tasks prints the tasks\n",
                so->path, count - 1);
        rw_sweep_free(sw);
        return 1;
    }
    char root[4096];
    out_dir_of(root, sizeof root, opt->out_dir, so->path);
    int status = 0;
    if (strcmp(text, "all") == 0) {
        for (size_t i = 0; i < count; i++) {
            int st = run_sweep_task(opt, sw, i, root);
            if (st && !status)
                status = st;
            if (st == 130 || st == 143 || rw_signal_pending())
                break;
        }
    } else {
        size_t index = 0;
        if (rw_sweep_parse_index(&index, text, what) < 0 || rw_sweep_task_get(sw, index, &(rw_sweep_task){0}) < 0) {
            if (what[0] == 'S')
                rw_error_prefix("SLURM_ARRAY_TASK_ID=%s: ", text);
            status = print_error(RW_EUSAGE);
        } else {
            status = run_sweep_task(opt, sw, index, root);
        }
    }
    rw_sweep_free(sw);
    return status;
}

/* LeakSanitizer (make asan): Mesa's OSMesa keeps a few blocks from the first context
 * creation for the life of the process (the same leak tools/valgrind.supp suppresses);
 * they are not railwear's.  An ordinary build never calls this. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libOSMesa.so\n"; }

enum { GO_ON = -1 }; /* the arguments so far leave the main job to run */

/* What the command line of the main job asks for. */
typedef struct main_args {
    rw_run_options opt;
    rw_cli_set_storage set_storage;
    sweep_options so;
    int help_config, markdown;
} main_args;

/* `railwear COMMAND ...` and `railwear help [COMMAND]`: the exit status, or GO_ON
 * when argv[1] names no command. */
static int run_command(int argc, char **argv)
{
    if (argc <= 1 || argv[1][0] == '-')
        return GO_ON;
    const rw_command *cmd = find_command(argv[1]);
    if (cmd)
        return cmd->run(argc - 1, argv + 1);
    if (strcmp(argv[1], "help") != 0)
        return GO_ON;
    if (argc > 2) {
        cmd = find_command(argv[2]);
        if (!cmd)
            return usage_error("unknown command '%s'", argv[2]);
        char *sub[] = {argv[2], (char *)"--help", NULL};
        return cmd->run(2, sub);
    }
    rw_cli_print_help(stdout, &main_help);
    return 0;
}

/* One argument of the main job: GO_ON, or the exit status. */
static int take_arg(main_args *a, const rw_cli_parser *p, int id)
{
    rw_run_options *opt = &a->opt;
    const char *v = p->value;
    switch (id) {
    case RW_CLI_HELP: return 0;
    case O_OUT:
        if (!v || !v[0])
            return usage_error("%s needs a directory", "--out");
        opt->out_dir = v;
        break;
    case O_SET:
        if (rw_cli_add_override(opt->overrides, &opt->n_overrides, a->set_storage, v) < 0)
            return usage_error("%s", rw_error_message());
        break;
    case O_THREADS: { /* -j N, -jN (as make), --threads N, --threads=N */
        char *end = NULL;
        errno = 0;
        long n = v ? strtol(v, &end, 10) : 0;
        if (!v || end == v || *end || errno || n < 1 || n > 4096)
            return usage_error("--threads needs a whole number from 1 to 4096, got '%s'", v ? v : "");
        opt->threads = (int)n;
        break;
    }
    case O_QUIET: opt->quiet = 1; break;
    case O_VERBOSE: opt->verbose = 1; break;
    case O_CHECK: opt->check = 1; break;
    case O_RESUME: opt->resume = 1; break;
    case O_SWEEP:
        if (!v || !v[0])
            return usage_error("%s needs a sweep file (YAML)", "--sweep");
        a->so.path = v;
        break;
    case O_TASK_INDEX:
        if (!v || !v[0])
            return usage_error("%s needs a task number from 0, or 'all'", "--task-index");
        a->so.index_text = v;
        break;
    case O_LIST_TASKS: a->so.list = 1; break;
    case O_HELP_CONFIG: a->help_config = 1; break;
    case O_MARKDOWN: a->markdown = 1; break;
    case RW_CLI_ARG:
        if (opt->config_path)
            return usage_error("unexpected argument '%s' (one CONFIG only)", v);
        opt->config_path = v;
        break;
    default:
        return usage_error("unknown option '%s'", p->text);
    }
    return GO_ON;
}

/* The options of the main job into a, the log level set: GO_ON, or the exit status. */
static int parse_args(main_args *a, int argc, char **argv)
{
    rw_cli_parser p;
    rw_cli_begin(&p, &main_help, argc, argv);
    for (int id; (id = rw_cli_next(&p)) != RW_CLI_END;) {
        int rc = take_arg(a, &p, id);
        if (rc != GO_ON)
            return rc;
    }
    if (a->opt.quiet && a->opt.verbose)
        return usage_error("%s", "--quiet and --verbose exclude each other");
    if (a->opt.quiet) {
        rw_log_set_level(RW_LOG_ERROR);
        rw_progress_set_quiet(1);
    } else if (a->opt.verbose) {
        rw_log_set_level(RW_LOG_DEBUG);
    }
    if (a->markdown && !a->help_config)
        return usage_error("%s only goes with --help-config", "--markdown");
    return GO_ON;
}

/* A CONFIG that is no file but close to a command's name: a mistyped command, which
 * reads better as that than as a missing file (exit status 1); else GO_ON. */
static int mistyped_command(const char *config)
{
    if (strchr(config, '.') || strchr(config, '/') || rw_path_exists(config))
        return GO_ON;
    for (size_t i = 0; i < N_COMMANDS; i++)
        if (rw_cfg_edit_distance(config, commands[i].name) <= 2) {
            fprintf(stderr, "railwear: error: unknown command '%s'; did you mean '%s'?\n", config,
                    commands[i].name);
            return 1;
        }
    return GO_ON;
}

/* The campaign of CONFIG, or the sweep's tasks of it. */
static int run_job(main_args *a)
{
    rw_run_options *opt = &a->opt;
    const sweep_options *so = &a->so;
    if (!so->path && (so->list || so->index_text))
        return usage_error("%s needs --sweep FILE", so->list ? "--list-tasks" : "--task-index");
    if (so->path && so->list)
        return run_sweep(opt, so);
    if (!opt->config_path)
        return usage_error("%s", "no CONFIG file given (e.g. railwear config/florence_tram.yaml)");
    if (opt->check && opt->resume)
        return usage_error("%s", "--check and --resume exclude each other");
    int rc = mistyped_command(opt->config_path);
    if (rc != GO_ON)
        return rc;
#ifdef _OPENMP
    if (opt->threads > 0)
        omp_set_num_threads(opt->threads);
#endif
    if (so->path)
        return run_sweep(opt, so);
    return run_main_job(opt);
}

int main(int argc, char **argv)
{
    static main_args a;
    rw_error_init_gsl();
    help_text_init();
    if (rw_signal_install() < 0)
        rw_log_warn("%s", rw_error_message());
    int rc = run_command(argc, argv);
    if (rc == GO_ON)
        rc = parse_args(&a, argc, argv);
    if (rc != GO_ON)
        return rc;
    if (a.help_config) {
        rw_cfg_print_help(stdout, &rw_case_schema, a.markdown);
        return 0;
    }
    return run_job(&a);
}
