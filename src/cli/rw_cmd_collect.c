/* railwear collect — merge the summary.json of the tasks of a sweep into one CSV.
 *
 * Each task directory (written by `railwear --sweep FILE --task-index N`) holds
 * task.json (index, count, overrides) and, once finished, summary.json.  The
 * JSON files are read with libyaml (JSON is a YAML flow document); numbers are
 * copied as printed, so the table is as exact as summary.json itself. */
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <yaml.h>

#include "railwear/cliopt.h"
#include "railwear/commands.h"
#include "railwear/error.h"
#include "railwear/fsutil.h"
#include "railwear/vec.h"

#define CL_PATH 4096

typedef struct cl_kv {
    char *key, *value;
} cl_kv;

typedef struct cl_task {
    char dir[CL_PATH];
    char *name;
    char *sweep_hash;
    char *sweep;        /* sweep file as given to railwear */
    long index, count;
    cl_kv *ov;
    size_t nov;
    int done;           /* summary.json present and run.json (if any) says ok */
    char state[512];    /* why not done */
} cl_task;

typedef struct cl_set {
    cl_task *t;
    size_t n, cap;
} cl_set;

static const char *const step_cols[] = {"rail_step", "wheel_step", "mileage_km", "max_wear_mm"};
static const char *const wheel_cols[] = {"Sh", "Sd", "qR", "Hb", "Lbe", "Qr", "max_crack_mm"};
#define N_STEP_COLS (sizeof step_cols / sizeof step_cols[0])
#define N_WHEEL_COLS (sizeof wheel_cols / sizeof wheel_cols[0])

enum { O_OUT = 1, O_PARTIAL };

static const rw_cli_option options[] = {
    {"out", 'o', 1, O_OUT, "FILE", "write the table to FILE (atomically) instead of stdout"},
    {"partial", 0, 0, O_PARTIAL, NULL,
     "collect the finished tasks even when others are missing or\nunfinished (they are listed on stderr)"},
};

static const rw_cli_help help = RW_CLI_HELP_OF(
    "Usage: railwear collect DIR... [--out FILE.csv] [--partial]\n"
    "\n"
    "Merge the results of the tasks of a sweep into one CSV table: one row per task\n"
    "and wheel step.  Each DIR is a task directory (it holds task.json) or the output\n"
    "directory of a sweep (its subdirectories are the tasks).\n"
    "\n"
    "Columns: task (index), the values of the sweep keys, rail_step, wheel_step,\n"
    "mileage_km, max_wear_mm (deepest wheel wear over all wheels), then the reported\n"
    "wheel's Sh, Sd, qR, Hb, Lbe, Qr (mm) and max_crack_mm.\n"
    "\n"
    "Options:\n",
    options,
    "\n"
    "Exit status: 0 ok, 1 usage, 2 missing or unfinished tasks (without --partial)\n"
    "or a damaged file, 4 I/O error.\n"
    "\n"
    "Example:\n"
    "  railwear collect out/sweep --out out/sweep/collect.csv\n");

/* ---------------------------------------------------------------- JSON via libyaml */

typedef struct cl_doc {
    yaml_document_t doc;
    yaml_node_t *root;
    int loaded;
} cl_doc;

static int doc_load(cl_doc *d, const char *path)
{
    memset(d, 0, sizeof *d);
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return RW_ERROR(RW_EIO, "%s: %s", path, strerror(errno));
    yaml_parser_t p;
    if (!yaml_parser_initialize(&p)) {
        fclose(fp);
        return RW_ERROR(RW_ENOMEM, "out of memory (YAML parser)");
    }
    yaml_parser_set_input_file(&p, fp);
    int ok = yaml_parser_load(&p, &d->doc);
    int rc = 0;
    if (!ok)
        rc = RW_ERROR(RW_EINPUT, "%s:%zu:%zu: damaged JSON: %s", path, p.problem_mark.line + 1,
                      p.problem_mark.column + 1, p.problem ? p.problem : "unreadable");
    yaml_parser_delete(&p);
    fclose(fp);
    if (rc < 0)
        return rc;
    d->loaded = 1;
    d->root = yaml_document_get_root_node(&d->doc);
    if (!d->root || d->root->type != YAML_MAPPING_NODE)
        return RW_ERROR(RW_EINPUT, "%s: expected a JSON object", path);
    return 0;
}

static void doc_free(cl_doc *d)
{
    if (d->loaded)
        yaml_document_delete(&d->doc);
    d->loaded = 0;
}

static yaml_node_t *get(cl_doc *d, const yaml_node_t *map, const char *key)
{
    if (!map || map->type != YAML_MAPPING_NODE)
        return NULL;
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = yaml_document_get_node(&d->doc, p->key);
        if (k && k->type == YAML_SCALAR_NODE && strcmp((const char *)k->data.scalar.value, key) == 0)
            return yaml_document_get_node(&d->doc, p->value);
    }
    return NULL;
}

/* Scalar text of map[key], or NULL.  JSON null gives "". */
static const char *get_text(cl_doc *d, const yaml_node_t *map, const char *key)
{
    yaml_node_t *v = get(d, map, key);
    if (!v || v->type != YAML_SCALAR_NODE)
        return NULL;
    const char *s = (const char *)v->data.scalar.value;
    if (v->data.scalar.style == YAML_PLAIN_SCALAR_STYLE && strcmp(s, "null") == 0)
        return "";
    return s;
}

static int get_long(cl_doc *d, const yaml_node_t *map, const char *key, long *out)
{
    const char *s = get_text(d, map, key);
    char *end = NULL;
    if (!s || !*s)
        return -1;
    errno = 0;
    *out = strtol(s, &end, 10);
    return (*end || errno) ? -1 : 0;
}

/* ---------------------------------------------------------------- tasks */

static void task_free(cl_task *t)
{
    free(t->name);
    free(t->sweep_hash);
    free(t->sweep);
    for (size_t i = 0; i < t->nov; i++) {
        free(t->ov[i].key);
        free(t->ov[i].value);
    }
    free(t->ov);
}

static void set_free(cl_set *s)
{
    for (size_t i = 0; i < s->n; i++)
        task_free(&s->t[i]);
    free(s->t);
}

static int read_task(cl_task *t, const char *dir)
{
    char path[CL_PATH];
    memset(t, 0, sizeof *t);
    snprintf(t->dir, sizeof t->dir, "%s", dir);
    RW_CHECK(rw_path_join(path, sizeof path, dir, "task.json"));
    cl_doc d;
    int rc = doc_load(&d, path);
    if (rc < 0)
        goto cleanup;
    const char *name = get_text(&d, d.root, "name");
    const char *hash = get_text(&d, d.root, "sweep_hash");
    yaml_node_t *ov = get(&d, d.root, "overrides");
    if (!name || !hash || get_long(&d, d.root, "index", &t->index) < 0 ||
        get_long(&d, d.root, "count", &t->count) < 0 || !ov || ov->type != YAML_SEQUENCE_NODE ||
        t->index < 0 || t->index >= t->count) {
        rc = RW_ERROR(RW_EINPUT, "%s: not a task.json of railwear (name, sweep_hash, index, count, overrides)", path);
        goto cleanup;
    }
    t->name = strdup(name);
    t->sweep_hash = strdup(hash);
    const char *sw = get_text(&d, d.root, "sweep");
    t->sweep = strdup(sw ? sw : "?");
    size_t n = (size_t)(ov->data.sequence.items.top - ov->data.sequence.items.start);
    t->ov = calloc(n ? n : 1, sizeof *t->ov);
    if (!t->name || !t->sweep_hash || !t->sweep || !t->ov) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    for (size_t i = 0; i < n; i++) {
        yaml_node_t *item = yaml_document_get_node(&d.doc, ov->data.sequence.items.start[i]);
        const char *k = get_text(&d, item, "key"), *v = get_text(&d, item, "value");
        if (!k || !v) {
            rc = RW_ERROR(RW_EINPUT, "%s: overrides[%zu]: expected {key, value}", path, i);
            goto cleanup;
        }
        t->ov[i].key = strdup(k);
        t->ov[i].value = strdup(v);
        t->nov = i + 1;
        if (!t->ov[i].key || !t->ov[i].value) {
            rc = RW_ERROR(RW_ENOMEM, "out of memory");
            goto cleanup;
        }
    }
    doc_free(&d);

    /* finished?  summary.json is written last by the campaign, run.json after it */
    char sum[CL_PATH], run[CL_PATH], cp[CL_PATH];
    RW_TRY(rw_path_join(sum, sizeof sum, dir, "summary.json"));
    RW_TRY(rw_path_join(run, sizeof run, dir, "run.json"));
    RW_TRY(rw_path_join(cp, sizeof cp, dir, "checkpoint/state.txt"));
    char status[64] = "";
    if (rw_path_exists(run)) {
        cl_doc r;
        if (doc_load(&r, run) == 0) {
            const char *st = get_text(&r, r.root, "status");
            snprintf(status, sizeof status, "%s", st ? st : "");
        } else {
            snprintf(status, sizeof status, "unreadable");
        }
        doc_free(&r);
    }
    if (rw_path_exists(sum) && (!status[0] || strcmp(status, "ok") == 0)) {
        t->done = 1;
    } else {
        char progress[128] = "no checkpoint yet";
        FILE *fp = fopen(cp, "r");
        if (fp) {
            char line[256];
            size_t steps = 0;
            while (fgets(line, sizeof line, fp))
                if (sscanf(line, "steps %zu", &steps) == 1) {
                    snprintf(progress, sizeof progress, "checkpoint after %zu wheel step%s", steps,
                             steps == 1 ? "" : "s");
                    break;
                }
            fclose(fp);
        }
        snprintf(t->state, sizeof t->state, "not finished (%s%s%s); rerun the task with --resume", progress,
                 status[0] ? ", run.json status " : "", status);
    }
cleanup:
    doc_free(&d);
    if (rc < 0)
        task_free(t);
    return rc;
}

static int set_push(cl_set *s, const char *dir)
{
    RW_CHECK(RW_VEC_RESERVE(s->t, s->cap, s->n + 1, 16));
    RW_CHECK(read_task(&s->t[s->n], dir));
    s->n++;
    return 0;
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* DIR is a task directory, or holds task directories. */
static int add_dir(cl_set *s, const char *dir)
{
    char path[CL_PATH];
    RW_CHECK(rw_path_join(path, sizeof path, dir, "task.json"));
    if (rw_path_exists(path))
        return set_push(s, dir);
    DIR *d = opendir(dir);
    if (!d)
        return RW_ERROR(errno == ENOENT ? RW_EINPUT : RW_EIO, "%s: %s", dir, strerror(errno));
    char **names = NULL;
    size_t n = 0, cap = 0;
    int rc = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (e->d_name[0] == '.')
            continue;
        char sub[CL_PATH];
        if (rw_path_join(sub, sizeof sub, dir, e->d_name) < 0 ||
            rw_path_join(path, sizeof path, sub, "task.json") < 0 || !rw_path_exists(path))
            continue;
        if ((rc = RW_VEC_RESERVE(names, cap, n + 1, 16)) < 0)
            goto cleanup;
        if (!(names[n] = strdup(sub))) {
            rc = RW_ERROR(RW_ENOMEM, "out of memory");
            goto cleanup;
        }
        n++;
    }
    if (n == 0) {
        rc = RW_ERROR(RW_EINPUT, "%s: no task.json in it or in its subdirectories (not the output of "
                      "railwear --sweep)", dir);
        goto cleanup;
    }
    qsort(names, n, sizeof *names, cmp_str);
    for (size_t i = 0; i < n; i++)
        RW_TRY(set_push(s, names[i]));
cleanup:
    closedir(d);
    for (size_t i = 0; i < n; i++)
        free(names[i]);
    free(names);
    return rc;
}

static int cmp_task(const void *a, const void *b)
{
    const cl_task *x = a, *y = b;
    int c = strcmp(x->sweep_hash, y->sweep_hash);
    if (c)
        return c;
    return (x->index > y->index) - (x->index < y->index);
}

/* ---------------------------------------------------------------- CSV */

static void csv_field(FILE *o, const char *s)
{
    if (strpbrk(s, ",\"\n\r")) {
        fputc('"', o);
        for (; *s; s++) {
            if (*s == '"')
                fputc('"', o);
            fputc(*s, o);
        }
        fputc('"', o);
    } else {
        fputs(s, o);
    }
}

static const char *task_value(const cl_task *t, const char *key)
{
    for (size_t i = 0; i < t->nov; i++)
        if (strcmp(t->ov[i].key, key) == 0)
            return t->ov[i].value;
    return "";
}

static int write_rows(FILE *o, const cl_task *t, char *const *keys, size_t nkeys, size_t *nrows)
{
    char path[CL_PATH];
    RW_CHECK(rw_path_join(path, sizeof path, t->dir, "summary.json"));
    cl_doc d;
    int rc = doc_load(&d, path);
    if (rc < 0)
        goto cleanup;
    const char *rwheel = get_text(&d, d.root, "report_wheel");
    yaml_node_t *steps = get(&d, d.root, "steps");
    if (!rwheel || !steps || steps->type != YAML_SEQUENCE_NODE) {
        rc = RW_ERROR(RW_EINPUT, "%s: no report_wheel or steps (not a summary.json of railwear)", path);
        goto cleanup;
    }
    size_t ns = (size_t)(steps->data.sequence.items.top - steps->data.sequence.items.start);
    for (size_t i = 0; i < ns; i++) {
        yaml_node_t *st = yaml_document_get_node(&d.doc, steps->data.sequence.items.start[i]);
        yaml_node_t *w = get(&d, get(&d, st, "wheels"), rwheel);
        if (!w) {
            rc = RW_ERROR(RW_EINPUT, "%s: steps[%zu]: no wheels.%s", path, i, rwheel);
            goto cleanup;
        }
        fprintf(o, "%ld", t->index);
        for (size_t k = 0; k < nkeys; k++) {
            fputc(',', o);
            csv_field(o, task_value(t, keys[k]));
        }
        for (size_t c = 0; c < N_STEP_COLS; c++) {
            const char *v = get_text(&d, st, step_cols[c]);
            if (!v) {
                rc = RW_ERROR(RW_EINPUT, "%s: steps[%zu]: no %s", path, i, step_cols[c]);
                goto cleanup;
            }
            fputc(',', o);
            csv_field(o, v);
        }
        for (size_t c = 0; c < N_WHEEL_COLS; c++) {
            const char *v = get_text(&d, w, wheel_cols[c]);
            if (!v) {
                rc = RW_ERROR(RW_EINPUT, "%s: steps[%zu].wheels.%s: no %s", path, i, rwheel, wheel_cols[c]);
                goto cleanup;
            }
            fputc(',', o);
            csv_field(o, v);
        }
        fputc('\n', o);
        (*nrows)++;
    }
cleanup:
    doc_free(&d);
    return rc;
}

static int collect(cl_set *s, const char *out_path, int partial, int *status)
{
    int rc = 0;
    char **keys = NULL;
    size_t nkeys = 0, cap_keys = 0;
    rw_atomic_file f;
    memset(&f, 0, sizeof f);
    *status = 0;

    qsort(s->t, s->n, sizeof *s->t, cmp_task);
    size_t problems = 0, ngroups = 0;
    for (size_t i = 0; i < s->n; i++) {
        cl_task *t = &s->t[i];
        int first = i == 0 || strcmp(s->t[i - 1].sweep_hash, t->sweep_hash) != 0;
        if (first) {
            ngroups++;
            /* indices of this sweep not found before t */
            for (long m = 0; m < t->index; m++, problems++)
                fprintf(stderr, "railwear collect: task %ld of %ld (sweep %s): no task directory found\n", m,
                        t->count, t->sweep);
        } else {
            const cl_task *p = &s->t[i - 1];
            if (p->index == t->index) {
                rc = RW_ERROR(RW_EINPUT, "task %ld appears twice: %s and %s; collect one copy of the sweep",
                              t->index, p->dir, t->dir);
                goto cleanup;
            }
            for (long m = p->index + 1; m < t->index; m++, problems++)
                fprintf(stderr, "railwear collect: task %ld of %ld (sweep %s): no task directory found\n", m,
                        t->count, t->sweep);
        }
        int last = i + 1 == s->n || strcmp(s->t[i + 1].sweep_hash, t->sweep_hash) != 0;
        if (last)
            for (long m = t->index + 1; m < t->count; m++, problems++)
                fprintf(stderr, "railwear collect: task %ld of %ld (sweep %s): no task directory found\n", m,
                        t->count, t->sweep);
        if (!t->done) {
            fprintf(stderr, "railwear collect: task %ld (%s): %s\n", t->index, t->dir, t->state);
            problems++;
        }
    }
    if (ngroups > 1)
        fprintf(stderr, "railwear collect: warning: the tasks come from %zu different sweeps\n", ngroups);
    if (problems && !partial) {
        rc = RW_ERROR(RW_EINPUT, "%zu task%s missing or unfinished; no table written (finish them, or use "
                      "--partial to collect the finished ones)", problems, problems == 1 ? "" : "s");
        goto cleanup;
    }
    /* columns: keys in order of first appearance */
    for (size_t i = 0; i < s->n; i++)
        for (size_t k = 0; k < s->t[i].nov; k++) {
            size_t q = 0;
            while (q < nkeys && strcmp(keys[q], s->t[i].ov[k].key) != 0)
                q++;
            if (q < nkeys)
                continue;
            RW_TRY(RW_VEC_RESERVE(keys, cap_keys, nkeys + 1, 16));
            keys[nkeys++] = s->t[i].ov[k].key;
        }
    FILE *o = stdout;
    if (out_path) {
        RW_TRY(rw_atomic_open(&f, out_path));
        o = f.fp;
    }
    fputs("task", o);
    for (size_t k = 0; k < nkeys; k++) {
        fputc(',', o);
        csv_field(o, keys[k]);
    }
    for (size_t c = 0; c < N_STEP_COLS; c++)
        fprintf(o, ",%s", step_cols[c]);
    for (size_t c = 0; c < N_WHEEL_COLS; c++)
        fprintf(o, ",%s", wheel_cols[c]);
    fputc('\n', o);
    size_t nrows = 0, ntasks = 0;
    for (size_t i = 0; i < s->n; i++) {
        if (!s->t[i].done)
            continue;
        RW_TRY(write_rows(o, &s->t[i], keys, nkeys, &nrows));
        ntasks++;
    }
    if (out_path) {
        RW_TRY(rw_atomic_commit(&f));
    } else if (fflush(stdout) != 0 || ferror(stdout)) {
        rc = RW_ERROR(RW_EIO, "cannot write the table to stdout");
        goto cleanup;
    }
    fprintf(stderr, "railwear collect: %zu task%s, %zu row%s%s%s%s\n", ntasks, ntasks == 1 ? "" : "s", nrows,
            nrows == 1 ? "" : "s", out_path ? " -> " : "", out_path ? out_path : "",
            problems ? " (partial)" : "");
cleanup:
    rw_atomic_abort(&f);
    free(keys);
    return rc;
}

int rw_cmd_collect(int argc, char **argv)
{
    const char *out_path = NULL;
    int partial = 0;
    const char **dirs = calloc((size_t)(argc > 0 ? argc : 1), sizeof *dirs);
    size_t ndirs = 0;
    if (!dirs) {
        fprintf(stderr, "railwear collect: error: out of memory\n");
        return 4;
    }
    int status = 0;
    rw_cli_parser p;
    rw_cli_begin(&p, &help, argc, argv);
    for (int id; (id = rw_cli_next(&p)) != RW_CLI_END;) {
        switch (id) {
        case RW_CLI_HELP:
            free(dirs);
            return 0;
        case O_OUT:
            if (!p.value || !p.value[0]) {
                fprintf(stderr, "railwear collect: error: %.*s needs a file name\n", (int)strcspn(p.text, "="),
                        p.text);
                free(dirs);
                return 1;
            }
            out_path = p.value;
            break;
        case O_PARTIAL: partial = 1; break;
        case RW_CLI_ARG: dirs[ndirs++] = p.value; break;
        default:
            fprintf(stderr, "railwear collect: error: unknown option '%s'\nTry 'railwear collect --help'.\n", p.text);
            free(dirs);
            return 1;
        }
    }
    if (ndirs == 0) {
        fprintf(stderr, "railwear collect: error: no DIR given\n");
        rw_cli_print_help(stderr, &help);
        free(dirs);
        return 1;
    }
    cl_set s = {0};
    int rc = 0;
    for (size_t i = 0; i < ndirs && rc == 0; i++)
        rc = add_dir(&s, dirs[i]);
    if (rc == 0)
        rc = collect(&s, out_path, partial, &status);
    set_free(&s);
    free(dirs);
    if (rc < 0) {
        fprintf(stderr, "railwear collect: error: %s\n", rw_error_message());
        return rw_error_exit_status(rc);
    }
    return status;
}
