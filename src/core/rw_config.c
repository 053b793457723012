/* railwear — declarative configuration loader (see include/railwear/config.h).
 *
 * The file is read with libyaml's document API so that every node keeps its
 * start mark; the schema table is walked against the node tree.  Values are
 * checked in the units the YAML is written in and stored in SI.  Every error is
 * reported as  file:line:column: key.path: message  with RW_EINPUT. */
#include "railwear/config.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include <yaml.h>

#include "railwear/error.h"
#include "railwear/fsutil.h"
#include "railwear/vec.h"

#define KP_MAX 512   /* longest key path kept in messages */
#define LOC_MAX 1200 /* "file:line:column" or "--set path=value" */

typedef struct cfg_loc {
    char *path; /* key path of a mapping ("" for the top level) */
    char *loc;  /* where it was given */
} cfg_loc;

typedef struct cfg_ctx {
    const char *file;     /* name of the current document for messages */
    const char *base_dir; /* directory relative paths and includes resolve against; NULL: cwd */
    const char *set_text; /* "--set a.b=v" while applying an override, else NULL */
    int defaults;         /* applying schema defaults */
    char **stack;         /* real paths of files being loaded (include cycles) */
    char **stack_names;   /* their names as written, for the cycle message */
    size_t nstack, capstack;
    cfg_loc *locs;        /* where each mapping was given, for validators */
    size_t nlocs, caplocs;
    cfg_loc *missing;     /* required keys not given so far: key path, message */
    size_t nmissing, capmissing;
} cfg_ctx;

/* ---------------------------------------------------------------- helpers */

static char *dup_n(const char *s, size_t n)
{
    char *d = malloc(n + 1);
    if (!d)
        return NULL;
    memcpy(d, s, n);
    d[n] = '\0';
    return d;
}

static char *dup_s(const char *s) { return dup_n(s, strlen(s)); }

static double key_scale(const rw_cfg_key *k) { return k->scale == 0.0 ? 1.0 : k->scale; }

static int key_bounded(const rw_cfg_key *k) { return !(k->min == 0.0 && k->max == 0.0); }

static void *field(void *obj, size_t off) { return (char *)obj + off; }

static const char *type_name(rw_cfg_type t)
{
    switch (t) {
    case RW_CFG_DOUBLE: return "number";
    case RW_CFG_INT: return "integer";
    case RW_CFG_BOOL: return "bool";
    case RW_CFG_STRING: return "string";
    case RW_CFG_PATH: return "path";
    case RW_CFG_ENUM: return "enum";
    case RW_CFG_DOUBLE_LIST: return "list of numbers";
    case RW_CFG_SECTION: return "section";
    case RW_CFG_LIST: return "list of sections";
    }
    return "?";
}

static void fmt_bound(char *buf, size_t n, double v)
{
    if (isinf(v))
        snprintf(buf, n, "%sinf", v < 0 ? "-" : "");
    else
        snprintf(buf, n, "%.10g", v);
}

/* "[0.2, 0.7] m" */
static void fmt_range(char *buf, size_t n, const rw_cfg_key *k)
{
    char lo[40], hi[40];
    fmt_bound(lo, sizeof lo, k->min);
    fmt_bound(hi, sizeof hi, k->max);
    snprintf(buf, n, "%s%s, %s%s%s%s", isinf(k->min) ? "(" : "[", lo, hi, isinf(k->max) ? ")" : "]",
             k->unit ? " " : "", k->unit ? k->unit : "");
}

static void kp_join(char *dst, size_t n, const char *parent, const char *name)
{
    if (parent && parent[0])
        snprintf(dst, n, "%s.%s", parent, name);
    else
        snprintf(dst, n, "%s", name);
}

static void kp_index(char *dst, size_t n, const char *parent, size_t i)
{
    int r = snprintf(dst, n, "%s[%zu]", parent, i);
    if (r < 0 || (size_t)r >= n)
        dst[n - 1] = '\0'; /* truncated paths only shorten messages */
}

/* Where a node is, for messages. */
static void where(const cfg_ctx *ctx, const yaml_node_t *node, char *buf, size_t n)
{
    if (ctx->set_text)
        snprintf(buf, n, "%s", ctx->set_text);
    else if (node)
        snprintf(buf, n, "%s:%zu:%zu", ctx->file, node->start_mark.line + 1,
                 node->start_mark.column + 1);
    else
        snprintf(buf, n, "%s", ctx->file);
}

#define CFG_FAIL(ctx, node, kpath, ...)                                            \
    do {                                                                           \
        char loc_[LOC_MAX];                                                        \
        char msg_[1024];                                                           \
        where((ctx), (node), loc_, sizeof loc_);                                   \
        snprintf(msg_, sizeof msg_, __VA_ARGS__);                                  \
        return RW_ERROR(RW_EINPUT, "%s: %s%s%s", loc_, (kpath), (kpath)[0] ? ": " : "", \
                        msg_);                                                     \
    } while (0)

static int is_null_scalar(const yaml_node_t *node)
{
    if (node->type != YAML_SCALAR_NODE || node->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
        return 0;
    const char *v = (const char *)node->data.scalar.value;
    return v[0] == '\0' || strcmp(v, "~") == 0 || strcmp(v, "null") == 0 ||
           strcmp(v, "Null") == 0 || strcmp(v, "NULL") == 0;
}

static int is_quoted(const yaml_node_t *node)
{
    return node->type == YAML_SCALAR_NODE &&
           (node->data.scalar.style == YAML_SINGLE_QUOTED_SCALAR_STYLE ||
            node->data.scalar.style == YAML_DOUBLE_QUOTED_SCALAR_STYLE);
}

/* "a mapping", "a list", "null", "the string \"x\"", "'x'" */
static void describe(const yaml_node_t *node, char *buf, size_t n)
{
    if (node->type == YAML_MAPPING_NODE)
        snprintf(buf, n, "a mapping");
    else if (node->type == YAML_SEQUENCE_NODE)
        snprintf(buf, n, "a list");
    else if (is_null_scalar(node))
        snprintf(buf, n, "no value");
    else if (is_quoted(node))
        snprintf(buf, n, "the quoted string \"%.200s\"", (const char *)node->data.scalar.value);
    else
        snprintf(buf, n, "'%.200s'", (const char *)node->data.scalar.value);
}

size_t rw_cfg_edit_distance(const char *a, const char *b)
{
    enum { M = 64 };
    size_t la = strlen(a), lb = strlen(b);
    if (la >= M || lb >= M)
        return (size_t)-1;
    size_t d[M][M];
    for (size_t i = 0; i <= la; i++)
        d[i][0] = i;
    for (size_t j = 0; j <= lb; j++)
        d[0][j] = j;
    for (size_t i = 1; i <= la; i++) {
        for (size_t j = 1; j <= lb; j++) {
            size_t cost = tolower((unsigned char)a[i - 1]) == tolower((unsigned char)b[j - 1]) ? 0 : 1;
            size_t best = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < best)
                best = d[i][j - 1] + 1;
            if (d[i - 1][j - 1] + cost < best)
                best = d[i - 1][j - 1] + cost;
            if (i > 1 && j > 1 && tolower((unsigned char)a[i - 1]) == tolower((unsigned char)b[j - 2]) &&
                tolower((unsigned char)a[i - 2]) == tolower((unsigned char)b[j - 1]) &&
                d[i - 2][j - 2] + 1 < best)
                best = d[i - 2][j - 2] + 1;
            d[i][j] = best;
        }
    }
    return d[la][lb];
}

/* Closest candidate within a distance that scales with the word length, or NULL. */
static const char *closest(const char *word, const char *const *cands, size_t n, size_t stride)
{
    const char *best = NULL;
    size_t bestd = (size_t)-1;
    size_t len = strlen(word);
    size_t limit = len <= 3 ? 1 : len <= 6 ? 2 : 3;
    for (size_t i = 0; i < n; i++) {
        const char *c = *(const char *const *)((const char *)cands + i * stride);
        if (!c)
            continue;
        size_t d = rw_cfg_edit_distance(word, c);
        if (d < bestd) {
            bestd = d;
            best = c;
        }
    }
    return bestd <= limit ? best : NULL;
}

int rw_cfg_enum_index(const char *const *names, const char *name)
{
    for (int i = 0; names && name && names[i]; i++)
        if (strcmp(name, names[i]) == 0)
            return i;
    return -1;
}

static const rw_cfg_key *find_key(const rw_cfg_schema *s, const char *name, size_t len)
{
    for (size_t i = 0; i < s->nkeys; i++)
        if (strlen(s->keys[i].name) == len && memcmp(s->keys[i].name, name, len) == 0)
            return &s->keys[i];
    return NULL;
}

/* "; did you mean 'x'?" or "; keys here: a, b, c" */
static void key_hint(const rw_cfg_schema *s, const char *word, char *buf, size_t n)
{
    const char *c = s->nkeys == 0 ? NULL : closest(word, (const char *const *)&s->keys[0].name, s->nkeys, sizeof(rw_cfg_key));
    if (c) {
        snprintf(buf, n, "; did you mean '%s'?", c);
        return;
    }
    size_t used = (size_t)snprintf(buf, n, s->nkeys ? "; known keys here: " : "; no keys are allowed here");
    for (size_t i = 0; i < s->nkeys && used < n; i++)
        used += (size_t)snprintf(buf + used, n - used, "%s%s", i ? ", " : "", s->keys[i].name);
}

static void enum_hint(const rw_cfg_key *k, const char *word, char *buf, size_t n)
{
    size_t used = (size_t)snprintf(buf, n, "allowed: ");
    size_t ne = 0;
    for (; k->enum_names && k->enum_names[ne]; ne++)
        if (used < n)
            used += (size_t)snprintf(buf + used, n - used, "%s%s", ne ? ", " : "", k->enum_names[ne]);
    const char *c = k->enum_names ? closest(word, k->enum_names, ne, sizeof(char *)) : NULL;
    if (c && used < n)
        snprintf(buf + used, n - used, "; did you mean '%s'?", c);
}

/* The entry of key path kpath among the n of v; n when there is none. */
static size_t loc_index(const cfg_loc *v, size_t n, const char *kpath)
{
    size_t i = 0;
    while (i < n && strcmp(v[i].path, kpath) != 0)
        i++;
    return i;
}

/* Append (kpath, text) to the array *v of *n entries and capacity *cap. */
static int loc_append(cfg_loc **v, size_t *n, size_t *cap, size_t first, const char *kpath, const char *text)
{
    RW_CHECK(rw_vec_reserve(v, cap, *n + 1, sizeof **v, first));
    char *a = dup_s(kpath), *b = dup_s(text);
    if (!a || !b) {
        free(a);
        free(b);
        return RW_ERROR(RW_ENOMEM, "out of memory");
    }
    (*v)[*n].path = a;
    (*v)[*n].loc = b;
    (*n)++;
    return 0;
}

static void locs_free(cfg_loc *v, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        free(v[i].path);
        free(v[i].loc);
    }
    free(v);
}

static int loc_record(cfg_ctx *ctx, const char *kpath, const char *loc)
{
    size_t i = loc_index(ctx->locs, ctx->nlocs, kpath);
    if (i == ctx->nlocs)
        return loc_append(&ctx->locs, &ctx->nlocs, &ctx->caplocs, 32, kpath, loc);
    char *l = dup_s(loc);
    if (!l)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    free(ctx->locs[i].loc);
    ctx->locs[i].loc = l;
    return 0;
}

static const char *loc_find(const cfg_ctx *ctx, const char *kpath)
{
    size_t i = loc_index(ctx->locs, ctx->nlocs, kpath);
    return i < ctx->nlocs ? ctx->locs[i].loc : NULL;
}

/* A required key not given: reported after the overrides, which may still set it. */
static int missing_add(cfg_ctx *ctx, const char *kpath, const char *msg)
{
    if (loc_index(ctx->missing, ctx->nmissing, kpath) < ctx->nmissing)
        return 0;
    return loc_append(&ctx->missing, &ctx->nmissing, &ctx->capmissing, 16, kpath, msg);
}

/* Forget missing keys at `kpath` (prefix = 1: also everything below it). */
static void missing_remove(cfg_ctx *ctx, const char *kpath, int prefix)
{
    size_t n = strlen(kpath), j = 0;
    for (size_t i = 0; i < ctx->nmissing; i++) {
        const char *p = ctx->missing[i].path;
        int hit = strcmp(p, kpath) == 0 ||
                  (prefix && strncmp(p, kpath, n) == 0 && (p[n] == '.' || p[n] == '['));
        if (hit) {
            free(ctx->missing[i].path);
            free(ctx->missing[i].loc);
        } else {
            ctx->missing[j++] = ctx->missing[i];
        }
    }
    ctx->nmissing = j;
}

static void ctx_release(cfg_ctx *ctx)
{
    locs_free(ctx->missing, ctx->nmissing);
    locs_free(ctx->locs, ctx->nlocs);
    for (size_t i = 0; i < ctx->nstack; i++) {
        free(ctx->stack[i]);
        free(ctx->stack_names[i]);
    }
    free(ctx->stack);
    free(ctx->stack_names);
    memset(ctx, 0, sizeof *ctx);
}

/* "dir/rel", or rel itself when it is absolute or dir is empty / ".". */
static char *resolve_rel(const char *dir, const char *rel)
{
    if (rel[0] == '/' || !dir || !dir[0] || strcmp(dir, ".") == 0)
        return dup_s(rel);
    size_t n = strlen(dir) + strlen(rel) + 2;
    char *p = malloc(n);
    if (p)
        snprintf(p, n, "%s/%s", dir, rel);
    return p;
}

static char *dir_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        return dup_s(".");
    if (slash == path)
        return dup_s("/");
    return dup_n(path, (size_t)(slash - path));
}

/* ------------------------------------------------------------- documents */

/* Configuration files are small; anything larger is the wrong file (or a
 * device such as /dev/zero) and is refused before it fills the memory. */
#define CFG_MAX_FILE ((size_t)16 << 20)

/* Code and text for a read_file failure: memory exhaustion is RW_ENOMEM. */
static int read_error_code(int err) { return err == ENOMEM ? RW_ENOMEM : RW_EINPUT; }
static const char *read_error_text(int err)
{
    return err == EFBIG ? "file too large (a configuration file holds at most 16 MiB)" : strerror(err);
}

static int read_file(const char *path, char **out, size_t *len, int *err)
{
    *out = NULL;
    *len = 0;
    struct stat st;
    if (stat(path, &st) != 0) {
        *err = errno;
        return -1;
    }
    if (S_ISDIR(st.st_mode)) {
        *err = EISDIR;
        return -1;
    }
    if (S_ISREG(st.st_mode) && (unsigned long long)st.st_size > CFG_MAX_FILE) {
        *err = EFBIG;
        return -1;
    }
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        *err = errno;
        return -1;
    }
    size_t n = 0;
    char *buf = rw_read_stream(fp, CFG_MAX_FILE, &n);
    int bad = ferror(fp);
    fclose(fp);
    if (buf && !bad && n > CFG_MAX_FILE) {
        free(buf);
        *err = EFBIG;
        return -1;
    }
    if (!buf || bad) {
        *err = buf ? EIO : ENOMEM;
        free(buf);
        return -1;
    }
    *out = buf;
    *len = n;
    return 0;
}

/* libyaml's scanner costs O(depth) per token, so a file of 10^5 nested '['
 * takes minutes; configurations nest a few levels.  An event pass stops at
 * CFG_MAX_DEPTH; syntax errors are left to the loader, which reports them. */
#define CFG_MAX_DEPTH 64

static int check_depth(const char *name, const char *text, size_t len)
{
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser))
        return RW_ERROR(RW_ENOMEM, "out of memory (YAML parser)");
    yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
    int depth = 0, rc = 0;
    for (;;) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&parser, &ev)) {
            if (parser.error == YAML_MEMORY_ERROR)
                rc = RW_ERROR(RW_ENOMEM, "%s: out of memory (YAML parser)", name);
            break;
        }
        yaml_event_type_t t = ev.type;
        if (t == YAML_SEQUENCE_START_EVENT || t == YAML_MAPPING_START_EVENT) {
            if (++depth > CFG_MAX_DEPTH) {
                rc = RW_ERROR(RW_EINPUT, "%s:%zu:%zu: nested deeper than %d levels", name,
                              ev.start_mark.line + 1, ev.start_mark.column + 1, CFG_MAX_DEPTH);
                yaml_event_delete(&ev);
                break;
            }
        } else if (t == YAML_SEQUENCE_END_EVENT || t == YAML_MAPPING_END_EVENT) {
            depth--;
        }
        yaml_event_delete(&ev);
        if (t == YAML_STREAM_END_EVENT)
            break;
    }
    yaml_parser_delete(&parser);
    return rc;
}

/* Parse one YAML document; *root is NULL for an empty stream. */
static int parse_doc(const cfg_ctx *ctx, const char *name, const char *text, size_t len,
                     yaml_document_t *doc, yaml_node_t **root)
{
    yaml_parser_t parser;
    *root = NULL;
    RW_CHECK(check_depth(name, text, len));
    if (!yaml_parser_initialize(&parser))
        return RW_ERROR(RW_ENOMEM, "out of memory (YAML parser)");
    yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
    if (!yaml_parser_load(&parser, doc)) {
        /* libyaml 0.2.5 leaves error at YAML_NO_ERROR for some failed allocations. */
        if (parser.error == YAML_MEMORY_ERROR || parser.error == YAML_NO_ERROR) {
            yaml_parser_delete(&parser);
            return RW_ERROR(RW_ENOMEM, "%s: out of memory (YAML parser)", name);
        }
        char ctxmsg[256] = "";
        if (parser.context)
            snprintf(ctxmsg, sizeof ctxmsg, " (%s at line %zu, column %zu)", parser.context,
                     parser.context_mark.line + 1, parser.context_mark.column + 1);
        int rc;
        if (ctx->set_text)
            rc = RW_ERROR(RW_EINPUT, "%s: YAML syntax error in the value: %s%s", ctx->set_text,
                          parser.problem ? parser.problem : "unreadable", ctxmsg);
        else
            rc = RW_ERROR(RW_EINPUT, "%s:%zu:%zu: YAML syntax error: %s%s", name,
                          parser.problem_mark.line + 1, parser.problem_mark.column + 1,
                          parser.problem ? parser.problem : "unreadable", ctxmsg);
        yaml_parser_delete(&parser);
        return rc;
    }
    *root = yaml_document_get_root_node(doc);
    if (*root) {
        /* A second document would be silently ignored: refuse it. */
        yaml_document_t extra;
        if (yaml_parser_load(&parser, &extra)) {
            yaml_node_t *r2 = yaml_document_get_root_node(&extra);
            size_t line = r2 ? r2->start_mark.line + 1 : 0;
            yaml_document_delete(&extra);
            if (r2) {
                yaml_parser_delete(&parser);
                yaml_document_delete(doc);
                *root = NULL;
                return RW_ERROR(RW_EINPUT,
                                "%s:%zu:1: a second YAML document ('---') starts here; "
                                "a configuration file holds exactly one",
                                name, line);
            }
        } else {
            size_t line = parser.problem_mark.line + 1, col = parser.problem_mark.column + 1;
            const char *problem = parser.problem ? parser.problem : "unreadable";
            int nomem = parser.error == YAML_MEMORY_ERROR || parser.error == YAML_NO_ERROR;
            int rc = RW_ERROR(nomem ? RW_ENOMEM : RW_EINPUT, "%s:%zu:%zu: YAML syntax error: %s", name, line, col,
                              nomem ? "out of memory" : problem);
            yaml_parser_delete(&parser);
            yaml_document_delete(doc);
            *root = NULL;
            return rc;
        }
    }
    yaml_parser_delete(&parser);
    return 0;
}

/* ---------------------------------------------------------------- values */

static int apply_mapping(cfg_ctx *ctx, yaml_document_t *doc, yaml_node_t *node,
                         const rw_cfg_schema *s, void *obj, const char *kpath, int check_required);
static int apply_node(cfg_ctx *ctx, yaml_document_t *doc, yaml_node_t *node, const rw_cfg_key *k,
                      void *obj, const char *kpath);
static void free_obj(const rw_cfg_schema *s, void *obj);
static int defaults_obj(cfg_ctx *ctx, const rw_cfg_schema *s, void *obj, const char *kpath);

/* A number in YAML units, checked for type, finiteness, unit and range. */
static int parse_number(cfg_ctx *ctx, const yaml_node_t *node, const rw_cfg_key *k,
                        const char *kpath, int integer, double *out)
{
    char got[256];
    const char *want = integer ? "an integer" : "a number";
    const char *unit = k->unit;
    char inunit[80] = "";
    if (unit)
        snprintf(inunit, sizeof inunit, " in %s", unit);
    if (node->type != YAML_SCALAR_NODE || is_null_scalar(node) || is_quoted(node)) {
        describe(node, got, sizeof got);
        CFG_FAIL(ctx, node, kpath, "expected %s%s, got %s", want, inunit, got);
    }
    const char *text = (const char *)node->data.scalar.value;
    const char *t = text;
    while (isspace((unsigned char)*t))
        t++;
    /* YAML spellings of infinity and NaN, and C's, are not numbers here. */
    const char *u = t + (*t == '+' || *t == '-');
    if (strncasecmp(u, ".inf", 4) == 0 || strncasecmp(u, ".nan", 4) == 0 ||
        strncasecmp(u, "inf", 3) == 0 || strncasecmp(u, "nan", 3) == 0)
        CFG_FAIL(ctx, node, kpath, "value '%s' is not a finite number", text);
    if (t[0] == '0' && (t[1] == 'x' || t[1] == 'X'))
        CFG_FAIL(ctx, node, kpath, "expected %s%s, got '%s' (hexadecimal is not accepted)", want, inunit, text);
    char *end = NULL;
    errno = 0;
    double v = strtod(t, &end);
    if (end == t)
        CFG_FAIL(ctx, node, kpath, "expected %s%s, got '%s'", want, inunit, text);
    size_t numlen = (size_t)(end - t);
    const char *rest = end;
    while (isspace((unsigned char)*rest))
        rest++;
    if (*rest) {
        if (unit && strcmp(rest, unit) == 0) {
            /* "2.5 mm" where the key is in mm: accepted. */
        } else if (*rest == ',' && isdigit((unsigned char)rest[1])) {
            CFG_FAIL(ctx, node, kpath, "expected %s%s, got '%s' (use '.' as the decimal separator)", want,
                     inunit, text);
        } else if (rest > end || isalpha((unsigned char)*rest)) {
            if (unit)
                CFG_FAIL(ctx, node, kpath,
                         "expected a plain number in %s, got '%s' (write the number alone, in %s)",
                         unit, text, unit);
            CFG_FAIL(ctx, node, kpath, "expected %s, got '%s' (this key has no unit)", want, text);
        } else {
            CFG_FAIL(ctx, node, kpath, "expected %s%s, got '%s'", want, inunit, text);
        }
    }
    if (!isfinite(v) || errno == ERANGE)
        CFG_FAIL(ctx, node, kpath, "value '%s' is not a finite number in range", text);
    if (integer) {
        if (v != floor(v))
            CFG_FAIL(ctx, node, kpath, "expected an integer%s, got '%s'", inunit, text);
        if (v < (double)INT_MIN || v > (double)INT_MAX)
            CFG_FAIL(ctx, node, kpath, "value '%s' does not fit in an integer", text);
    }
    if (key_bounded(k) && (v < k->min || v > k->max)) {
        char range[128];
        fmt_range(range, sizeof range, k);
        CFG_FAIL(ctx, node, kpath, "value %.*s%s%s is out of range %s", (int)numlen, t,
                 unit ? " " : "", unit ? unit : "", range);
    }
    *out = v;
    return 0;
}

static int parse_bool(cfg_ctx *ctx, const yaml_node_t *node, const char *kpath, int *out)
{
    static const char *const yes[] = {"true", "yes", "on", NULL};
    static const char *const no[] = {"false", "no", "off", NULL};
    if (node->type == YAML_SCALAR_NODE && !is_quoted(node)) {
        const char *v = (const char *)node->data.scalar.value;
        for (int i = 0; yes[i]; i++)
            if (strcasecmp(v, yes[i]) == 0) {
                *out = 1;
                return 0;
            }
        for (int i = 0; no[i]; i++)
            if (strcasecmp(v, no[i]) == 0) {
                *out = 0;
                return 0;
            }
    }
    char got[256];
    describe(node, got, sizeof got);
    CFG_FAIL(ctx, node, kpath, "expected true or false (also yes/no, on/off), got %s", got);
}

static int parse_string(cfg_ctx *ctx, const yaml_node_t *node, const char *kpath, const char *what,
                        char **out)
{
    if (node->type != YAML_SCALAR_NODE || (what && is_null_scalar(node))) {
        char got[256];
        describe(node, got, sizeof got);
        CFG_FAIL(ctx, node, kpath, "expected %s, got %s", what ? what : "a string", got);
    }
    const char *v = (const char *)node->data.scalar.value;
    size_t n = node->data.scalar.length;
    if (memchr(v, '\0', n))
        CFG_FAIL(ctx, node, kpath, "the value contains a NUL character");
    if (!what && is_null_scalar(node))
        n = 0; /* `key:` with nothing after it is the empty string */
    char *s = dup_n(v, n);
    if (!s)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    *out = s;
    return 0;
}

static int set_string_field(char **slot, char *value)
{
    free(*slot);
    *slot = value;
    return 0;
}

static int include_file(cfg_ctx *ctx, const yaml_node_t *node, const rw_cfg_schema *sub, void *obj,
                        const char *kpath)
{
    int rc = 0;
    char *name = NULL, *text = NULL, *real = NULL, *dir = NULL;
    yaml_document_t doc;
    int have_doc = 0;
    const char *saved_file = ctx->file, *saved_dir = ctx->base_dir, *saved_set = ctx->set_text;
    int pushed = 0;
    const char *rel = (const char *)node->data.scalar.value;

    if (rel[0] == '\0') {
        char loc[LOC_MAX];
        where(ctx, node, loc, sizeof loc);
        rc = RW_ERROR(RW_EINPUT, "%s: %s: empty include path", loc, kpath);
        goto cleanup;
    }
    name = resolve_rel(ctx->set_text ? NULL : ctx->base_dir, rel);
    if (!name) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    size_t len = 0;
    int err = 0;
    if (read_file(name, &text, &len, &err) != 0) {
        char loc[LOC_MAX];
        where(ctx, node, loc, sizeof loc);
        if (strcmp(name, rel) != 0)
            rc = RW_ERROR(read_error_code(err), "%s: %s: cannot read included file '%s' (resolved to '%s'): %s",
                          loc, kpath, rel, name, read_error_text(err));
        else
            rc = RW_ERROR(read_error_code(err), "%s: %s: cannot read included file '%s': %s", loc, kpath, rel,
                          read_error_text(err));
        goto cleanup;
    }
    real = realpath(name, NULL);
    if (!real) {
        int e = errno;
        rc = RW_ERROR(e == ENOMEM ? RW_ENOMEM : RW_EINPUT, "%s: cannot resolve path: %s", name, strerror(e));
        goto cleanup;
    }
    for (size_t i = 0; i < ctx->nstack; i++) {
        if (strcmp(ctx->stack[i], real) == 0) {
            char chain[1024];
            size_t used = 0;
            for (size_t j = i; j < ctx->nstack && used < sizeof chain; j++)
                used += (size_t)snprintf(chain + used, sizeof chain - used, "%s -> ", ctx->stack_names[j]);
            if (used < sizeof chain)
                snprintf(chain + used, sizeof chain - used, "%s", name);
            char loc[LOC_MAX];
            where(ctx, node, loc, sizeof loc);
            rc = RW_ERROR(RW_EINPUT, "%s: %s: include cycle: %s", loc, kpath, chain);
            goto cleanup;
        }
    }
    size_t cap_names = ctx->capstack; /* capstack counts for both: it grows last */
    if ((rc = RW_VEC_RESERVE(ctx->stack_names, cap_names, ctx->nstack + 1, 8)) < 0 ||
        (rc = RW_VEC_RESERVE(ctx->stack, ctx->capstack, ctx->nstack + 1, 8)) < 0)
        goto cleanup;
    ctx->stack[ctx->nstack] = real;
    ctx->stack_names[ctx->nstack] = name;
    ctx->nstack++;
    real = NULL;
    pushed = 1;
    dir = dir_of(name);
    if (!dir) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    ctx->file = name;
    ctx->base_dir = dir;
    ctx->set_text = NULL;
    yaml_node_t *root = NULL;
    RW_TRY(parse_doc(ctx, name, text, len, &doc, &root));
    have_doc = 1;
    if (!root) {
        /* An empty file: the section keeps its defaults. */
        rc = apply_mapping(ctx, &doc, NULL, sub, obj, kpath, 1);
    } else if (root->type != YAML_MAPPING_NODE) {
        char got[256];
        describe(root, got, sizeof got);
        rc = RW_ERROR(RW_EINPUT, "%s:%zu:%zu: %s: an included file must hold a mapping of keys, got %s",
                      name, root->start_mark.line + 1, root->start_mark.column + 1, kpath, got);
    } else {
        rc = apply_mapping(ctx, &doc, root, sub, obj, kpath, 1);
    }

cleanup:
    ctx->file = saved_file;
    ctx->base_dir = saved_dir;
    ctx->set_text = saved_set;
    if (have_doc)
        yaml_document_delete(&doc);
    if (pushed) {
        ctx->nstack--;
        free(ctx->stack[ctx->nstack]);
        name = ctx->stack_names[ctx->nstack]; /* freed below */
    }
    free(name);
    free(real);
    free(text);
    free(dir);
    return rc;
}

/* A SECTION or LIST item: a mapping, or a string naming a file to include. */
static int apply_struct(cfg_ctx *ctx, yaml_document_t *doc, yaml_node_t *node,
                        const rw_cfg_schema *sub, void *obj, const char *kpath, int check_required)
{
    if (node->type == YAML_MAPPING_NODE)
        return apply_mapping(ctx, doc, node, sub, obj, kpath, check_required);
    if (node->type == YAML_SCALAR_NODE && !is_null_scalar(node))
        return include_file(ctx, node, sub, obj, kpath);
    char got[256];
    describe(node, got, sizeof got);
    CFG_FAIL(ctx, node, kpath, "expected a mapping of keys (or the path of a file to include), got %s",
             got);
}

static int apply_double_list(cfg_ctx *ctx, yaml_node_t *node, yaml_document_t *doc,
                             const rw_cfg_key *k, void *obj, const char *kpath)
{
    if (node->type != YAML_SEQUENCE_NODE) {
        char got[256];
        describe(node, got, sizeof got);
        CFG_FAIL(ctx, node, kpath, "expected a list of numbers%s%s (e.g. [1, 2, 3]), got %s",
                 k->unit ? " in " : "", k->unit ? k->unit : "", got);
    }
    size_t n = (size_t)(node->data.sequence.items.top - node->data.sequence.items.start);
    double *vals = n ? malloc(n * sizeof *vals) : NULL;
    if (n && !vals)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    double sc = key_scale(k);
    for (size_t i = 0; i < n; i++) {
        yaml_node_t *item = yaml_document_get_node(doc, node->data.sequence.items.start[i]);
        char ip[KP_MAX];
        kp_index(ip, sizeof ip, kpath, i);
        double v;
        int rc = parse_number(ctx, item, k, ip, 0, &v);
        if (rc < 0) {
            free(vals);
            return rc;
        }
        vals[i] = v * sc;
    }
    double **slot = field(obj, k->offset);
    free(*slot);
    *slot = vals;
    *(size_t *)field(obj, k->count_offset) = n;
    return 0;
}

static void free_list(const rw_cfg_key *k, void *obj)
{
    void **slot = field(obj, k->offset);
    size_t *count = field(obj, k->count_offset);
    if (*slot)
        for (size_t i = 0; i < *count; i++)
            free_obj(k->sub, (char *)*slot + i * k->sub->size);
    free(*slot);
    *slot = NULL;
    *count = 0;
}

static int apply_list(cfg_ctx *ctx, yaml_node_t *node, yaml_document_t *doc, const rw_cfg_key *k,
                      void *obj, const char *kpath)
{
    if (node->type != YAML_SEQUENCE_NODE) {
        char got[256];
        describe(node, got, sizeof got);
        CFG_FAIL(ctx, node, kpath, "expected a list of %s entries (one '- ' per item), got %s",
                 k->sub->name ? k->sub->name : "mapping", got);
    }
    free_list(k, obj);
    size_t n = (size_t)(node->data.sequence.items.top - node->data.sequence.items.start);
    if (n == 0)
        return 0;
    void *items = calloc(n, k->sub->size);
    if (!items)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    /* Owned by obj from here on, so an error below frees it with the rest. */
    *(void **)field(obj, k->offset) = items;
    *(size_t *)field(obj, k->count_offset) = n;
    for (size_t i = 0; i < n; i++) {
        char ip[KP_MAX];
        kp_index(ip, sizeof ip, kpath, i);
        void *it = (char *)items + i * k->sub->size;
        RW_CHECK(defaults_obj(ctx, k->sub, it, ip));
        yaml_node_t *item = yaml_document_get_node(doc, node->data.sequence.items.start[i]);
        RW_CHECK(apply_struct(ctx, doc, item, k->sub, it, ip, 1));
    }
    return 0;
}

static int apply_value(cfg_ctx *ctx, yaml_document_t *doc, yaml_node_t *node, const rw_cfg_key *k,
                       void *obj, const char *kpath)
{
    switch (k->type) {
    case RW_CFG_DOUBLE: {
        double v;
        RW_CHECK(parse_number(ctx, node, k, kpath, 0, &v));
        *(double *)field(obj, k->offset) = v * key_scale(k);
        return 0;
    }
    case RW_CFG_INT: {
        double v;
        RW_CHECK(parse_number(ctx, node, k, kpath, 1, &v));
        *(int *)field(obj, k->offset) = (int)v;
        return 0;
    }
    case RW_CFG_BOOL:
        return parse_bool(ctx, node, kpath, (int *)field(obj, k->offset));
    case RW_CFG_STRING: {
        char *s = NULL;
        RW_CHECK(parse_string(ctx, node, kpath, NULL, &s));
        return set_string_field((char **)field(obj, k->offset), s);
    }
    case RW_CFG_PATH: {
        char *s = NULL;
        RW_CHECK(parse_string(ctx, node, kpath, "a file path", &s));
        char *r = resolve_rel(ctx->defaults || ctx->set_text ? NULL : ctx->base_dir, s);
        free(s);
        if (!r)
            return RW_ERROR(RW_ENOMEM, "out of memory");
        return set_string_field((char **)field(obj, k->offset), r);
    }
    case RW_CFG_ENUM: {
        char got[256], hint[512];
        if (node->type != YAML_SCALAR_NODE || is_null_scalar(node)) {
            describe(node, got, sizeof got);
            enum_hint(k, "", hint, sizeof hint);
            CFG_FAIL(ctx, node, kpath, "expected one of the names (%s), got %s", hint, got);
        }
        const char *v = (const char *)node->data.scalar.value;
        int i = rw_cfg_enum_index(k->enum_names, v);
        if (i >= 0) {
            *(int *)field(obj, k->offset) = i;
            return 0;
        }
        enum_hint(k, v, hint, sizeof hint);
        CFG_FAIL(ctx, node, kpath, "unknown value '%s'; %s", v, hint);
    }
    case RW_CFG_DOUBLE_LIST:
        return apply_double_list(ctx, node, doc, k, obj, kpath);
    case RW_CFG_SECTION:
        return apply_struct(ctx, doc, node, k->sub, field(obj, k->offset), kpath, ctx->set_text == NULL);
    case RW_CFG_LIST:
        return apply_list(ctx, node, doc, k, obj, kpath);
    }
    return RW_ERROR(RW_EINTERNAL, "%s: unknown key type %d in the schema", kpath, (int)k->type);
}

static int apply_node(cfg_ctx *ctx, yaml_document_t *doc, yaml_node_t *node, const rw_cfg_key *k,
                      void *obj, const char *kpath)
{
    /* A list given anew replaces the old items and what they lacked. */
    if (k->type == RW_CFG_LIST || k->type == RW_CFG_DOUBLE_LIST)
        missing_remove(ctx, kpath, 1);
    RW_CHECK(apply_value(ctx, doc, node, k, obj, kpath));
    missing_remove(ctx, kpath, 0);
    return 0;
}

/* Record required keys that were not given, descending into absent sections. */
static int check_missing(cfg_ctx *ctx, const yaml_node_t *node, const rw_cfg_schema *s,
                         const char *kpath, const unsigned char *seen, const char *absent_section)
{
    for (size_t i = 0; i < s->nkeys; i++) {
        const rw_cfg_key *k = &s->keys[i];
        if (seen && seen[i])
            continue;
        char kp[KP_MAX];
        kp_join(kp, sizeof kp, kpath, k->name);
        if (k->flags & RW_CFG_REQUIRED) {
            char loc[LOC_MAX];
            where(ctx, node, loc, sizeof loc);
            char what[256] = "";
            if (k->help)
                snprintf(what, sizeof what, " (%s%s%s)", k->help, k->unit ? ", in " : "",
                         k->unit ? k->unit : "");
            char msg[2048];
            if (absent_section)
                snprintf(msg, sizeof msg, "%s: %s: missing required key '%s'%s; section '%s' is absent",
                         loc, kp, k->name, what, absent_section);
            else
                snprintf(msg, sizeof msg, "%s: %s%smissing required key '%s'%s", loc, kpath,
                         kpath[0] ? ": " : "", k->name, what);
            RW_CHECK(missing_add(ctx, kp, msg));
            continue;
        }
        if (k->type == RW_CFG_SECTION && !(k->flags & RW_CFG_OPTIONAL))
            RW_CHECK(check_missing(ctx, node, k->sub, kp, NULL, absent_section ? absent_section : kp));
    }
    return 0;
}

static int apply_mapping(cfg_ctx *ctx, yaml_document_t *doc, yaml_node_t *node,
                         const rw_cfg_schema *s, void *obj, const char *kpath, int check_required)
{
    int rc = 0;
    unsigned char *seen = calloc(s->nkeys ? s->nkeys : 1, 1);
    yaml_node_t **first = calloc(s->nkeys ? s->nkeys : 1, sizeof *first);
    if (!seen || !first) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    char loc[LOC_MAX];
    where(ctx, node, loc, sizeof loc);
    RW_TRY(loc_record(ctx, kpath, loc));
    if (node) {
        for (yaml_node_pair_t *p = node->data.mapping.pairs.start; p < node->data.mapping.pairs.top; p++) {
            yaml_node_t *kn = yaml_document_get_node(doc, p->key);
            yaml_node_t *vn = yaml_document_get_node(doc, p->value);
            if (kn->type != YAML_SCALAR_NODE) {
                char l2[LOC_MAX];
                where(ctx, kn, l2, sizeof l2);
                rc = RW_ERROR(RW_EINPUT, "%s: %s%skeys must be plain names, not %s", l2, kpath,
                              kpath[0] ? ": " : "", kn->type == YAML_MAPPING_NODE ? "mappings" : "lists");
                goto cleanup;
            }
            const char *name = (const char *)kn->data.scalar.value;
            char kp[KP_MAX];
            kp_join(kp, sizeof kp, kpath, name);
            const rw_cfg_key *k = find_key(s, name, kn->data.scalar.length);
            if (!k) {
                char hint[1024], l2[LOC_MAX];
                key_hint(s, name, hint, sizeof hint);
                where(ctx, kn, l2, sizeof l2);
                if (strchr(name, '.'))
                    rc = RW_ERROR(RW_EINPUT, "%s: %s: unknown key '%s' (a dotted path works only with "
                                  "--set; in YAML nest the keys as mappings)", l2, kp, name);
                else
                    rc = RW_ERROR(RW_EINPUT, "%s: %s: unknown key '%s'%s", l2, kp, name, hint);
                goto cleanup;
            }
            size_t ki = (size_t)(k - s->keys);
            if (seen[ki]) {
                char l2[LOC_MAX];
                where(ctx, kn, l2, sizeof l2);
                rc = RW_ERROR(RW_EINPUT, "%s: %s: duplicate key '%s' (first given at line %zu, column %zu)",
                              l2, kp, name, first[ki]->start_mark.line + 1, first[ki]->start_mark.column + 1);
                goto cleanup;
            }
            seen[ki] = 1;
            first[ki] = kn;
            RW_TRY(apply_node(ctx, doc, vn, k, obj, kp));
        }
    }
    if (check_required)
        RW_TRY(check_missing(ctx, node, s, kpath, seen, NULL));

cleanup:
    free(seen);
    free(first);
    return rc;
}

/* -------------------------------------------------------------- defaults */

static int apply_text(cfg_ctx *ctx, const char *name, const char *text, const rw_cfg_key *k,
                      void *obj, const char *kpath)
{
    yaml_document_t doc;
    yaml_node_t *root = NULL;
    RW_CHECK(parse_doc(ctx, name, text, strlen(text), &doc, &root));
    int rc;
    if (!root && k->type == RW_CFG_STRING) {
        /* "" is the empty string */
        char *e = dup_s("");
        rc = e ? set_string_field((char **)field(obj, k->offset), e) : RW_ERROR(RW_ENOMEM, "out of memory");
    } else if (!root) {
        if (ctx->set_text)
            rc = RW_ERROR(RW_EINPUT, "%s: %s: no value after '='", ctx->set_text, kpath);
        else
            rc = RW_ERROR(RW_EINPUT, "%s: %s: empty value", name, kpath);
    } else {
        rc = apply_node(ctx, &doc, root, k, obj, kpath);
    }
    yaml_document_delete(&doc);
    return rc;
}

static int defaults_obj(cfg_ctx *ctx, const rw_cfg_schema *s, void *obj, const char *kpath)
{
    int saved = ctx->defaults;
    const char *saved_file = ctx->file, *saved_set = ctx->set_text;
    int rc = 0;
    for (size_t i = 0; i < s->nkeys && rc == 0; i++) {
        const rw_cfg_key *k = &s->keys[i];
        char kp[KP_MAX];
        kp_join(kp, sizeof kp, kpath, k->name);
        if (k->type == RW_CFG_SECTION) {
            rc = defaults_obj(ctx, k->sub, field(obj, k->offset), kp);
            if (rc < 0)
                break;
        }
        if (!k->def || (k->flags & (RW_CFG_REQUIRED | RW_CFG_OPTIONAL)))
            continue;
        ctx->defaults = 1;
        ctx->file = "(schema default)";
        ctx->set_text = NULL;
        rc = apply_text(ctx, ctx->file, k->def, k, obj, kp);
        ctx->defaults = saved;
        ctx->file = saved_file;
        ctx->set_text = saved_set;
        if (rc < 0 && rc != RW_ENOMEM) {
            char msg[2048];
            snprintf(msg, sizeof msg, "%s", rw_error_message());
            rc = RW_ERROR(RW_EINTERNAL, "invalid default '%s' in the schema: %s", k->def, msg);
        }
    }
    return rc;
}

int rw_cfg_defaults(const rw_cfg_schema *schema, void *out)
{
    cfg_ctx ctx;
    memset(&ctx, 0, sizeof ctx);
    memset(out, 0, schema->size);
    ctx.file = "(schema default)";
    int rc = defaults_obj(&ctx, schema, out, "");
    ctx_release(&ctx);
    if (rc < 0) {
        free_obj(schema, out);
        memset(out, 0, schema->size);
    }
    return rc;
}

/* ------------------------------------------------------------- overrides */

int rw_cfg_parse_override(const char *text, rw_cfg_override *out, char *storage, size_t storage_size)
{
    size_t n = strlen(text);
    if (n + 1 > storage_size)
        return RW_ERROR(RW_EUSAGE, "--set '%.60s...' is too long (at most %zu characters)", text,
                        storage_size ? storage_size - 1 : 0);
    const char *eq = strchr(text, '=');
    if (!eq)
        return RW_ERROR(RW_EUSAGE, "--set expects key.path=value, got '%s' (no '=')", text);
    memcpy(storage, text, n + 1);
    char *e = storage + (eq - text);
    *e = '\0';
    char *p = storage;
    while (isspace((unsigned char)*p))
        p++;
    char *pe = e;
    while (pe > p && isspace((unsigned char)pe[-1]))
        *--pe = '\0';
    if (!*p)
        return RW_ERROR(RW_EUSAGE, "--set expects key.path=value, got '%s' (empty key path)", text);
    for (const char *c = p; *c; c++)
        if (!(isalnum((unsigned char)*c) || *c == '_' || *c == '-' || *c == '.' || *c == '[' || *c == ']'))
            return RW_ERROR(RW_EUSAGE, "--set '%s': the key path may hold only names, '.' and [index]",
                            text);
    out->path = p;
    out->value = e + 1;
    return 0;
}

/* One segment "name" or "name[12]" of an override path. */
static int next_segment(const char **pp, char *name, size_t nname, long *index, const char *set_text)
{
    const char *p = *pp;
    size_t n = 0;
    while (p[n] && p[n] != '.' && p[n] != '[')
        n++;
    if (n == 0 || n >= nname)
        return RW_ERROR(RW_EINPUT, "%s: malformed key path (empty or overlong name)", set_text);
    memcpy(name, p, n);
    name[n] = '\0';
    p += n;
    *index = -1;
    if (*p == '[') {
        char *end = NULL;
        if (!isdigit((unsigned char)p[1]))
            return RW_ERROR(RW_EINPUT, "%s: malformed key path: expected a non-negative index after '['",
                            set_text);
        errno = 0;
        long v = strtol(p + 1, &end, 10);
        if (*end != ']' || errno == ERANGE)
            return RW_ERROR(RW_EINPUT, "%s: malformed key path: expected ']' after the index", set_text);
        *index = v;
        p = end + 1;
    }
    if (*p == '.') {
        p++;
        if (!*p)
            return RW_ERROR(RW_EINPUT, "%s: malformed key path: trailing '.'", set_text);
    } else if (*p) {
        return RW_ERROR(RW_EINPUT, "%s: malformed key path near '%s'", set_text, p);
    }
    *pp = p;
    return 0;
}

/* The key an override path ends at, from the schema alone (NULL if it does not resolve). */
static const rw_cfg_key *schema_lookup(const rw_cfg_schema *s, const char *path)
{
    const rw_cfg_key *k = NULL;
    while (*path) {
        size_t n = strcspn(path, ".[");
        if (!s || !(k = find_key(s, path, n)))
            return NULL;
        path += n;
        if (*path == '[')
            path += strcspn(path, "]") + (strchr(path, ']') ? 1 : 0);
        if (*path == '.')
            path++;
        else if (*path)
            return NULL;
        s = (k->type == RW_CFG_SECTION || k->type == RW_CFG_LIST) ? k->sub : NULL;
    }
    return k;
}

/* A one-scalar document holding `text` (quoted style: taken as written). */
static int literal_doc(yaml_document_t *doc, const char *text, yaml_scalar_style_t style, yaml_node_t **root)
{
    if (!yaml_document_initialize(doc, NULL, NULL, NULL, 1, 1))
        return RW_ERROR(RW_ENOMEM, "out of memory");
    int id = yaml_document_add_scalar(doc, NULL, (yaml_char_t *)text, (int)strlen(text), style);
    *root = id ? yaml_document_get_node(doc, id) : NULL;
    if (!*root) {
        yaml_document_delete(doc);
        return RW_ERROR(RW_ENOMEM, "out of memory");
    }
    return 0;
}

/* The value of an override as a one-node document: string keys take the text after
 * '=' as written ("a: b" is not a mapping there); "key=" is the empty string.  On
 * failure nothing is left to delete. */
static int override_value(cfg_ctx *ctx, const rw_cfg_schema *root, const rw_cfg_override *ov,
                          const char *set_text, yaml_document_t *doc, yaml_node_t **vnode)
{
    int rc;
    const rw_cfg_key *target = schema_lookup(root, ov->path);
    if (target && (target->type == RW_CFG_STRING || (target->type == RW_CFG_PATH && ov->value[0])))
        rc = literal_doc(doc, ov->value, YAML_SINGLE_QUOTED_SCALAR_STYLE, vnode);
    else
        rc = parse_doc(ctx, set_text, ov->value, strlen(ov->value), doc, vnode);
    if (rc < 0 || *vnode)
        return rc;
    /* "key=" sets a string key to ""; anything else needs a value */
    yaml_document_delete(doc);
    return literal_doc(doc, "", YAML_PLAIN_SCALAR_STYLE, vnode);
}

/* Item i of a list of numbers set to the override's value; i == count appends one. */
static int override_number_item(cfg_ctx *ctx, yaml_node_t *vnode, const rw_cfg_key *k, void *obj, size_t i,
                                int last, const char *ip, const char *set_text)
{
    size_t *count = field(obj, k->count_offset);
    double **vals = field(obj, k->offset);
    if (!last)
        return RW_ERROR(RW_EINPUT, "%s: %s: is a list of numbers; nothing is below its items", set_text, ip);
    if (i > *count)
        return RW_ERROR(RW_EINPUT, "%s: %s: index %zu is out of range: the list has %zu items%s", set_text, ip, i,
                        *count, *count ? "" : " (use [0] to start it)");
    double v;
    RW_CHECK(parse_number(ctx, vnode, k, ip, 0, &v));
    if (i == *count) {
        double *nv = realloc(*vals, (*count + 1) * sizeof *nv);
        if (!nv)
            return RW_ERROR(RW_ENOMEM, "out of memory");
        *vals = nv;
        (*count)++;
    }
    (*vals)[i] = v * key_scale(k);
    return 0;
}

/* Item i of a list of mappings: the override's value applied to it when it is the
 * last segment (i == count appends a new item from its defaults), else *next is
 * the item the walk goes on into. */
static int override_list_item(cfg_ctx *ctx, yaml_document_t *doc, yaml_node_t *vnode, const rw_cfg_key *k,
                              void *obj, size_t i, int last, const char *ip, const char *set_text, void **next)
{
    size_t *count = field(obj, k->count_offset);
    void **items = field(obj, k->offset);
    *next = NULL;
    if (i > *count || (i == *count && !last))
        return RW_ERROR(RW_EINPUT, "%s: %s: index %zu is out of range: the list has %zu item%s%s", set_text, ip,
                        i, *count, *count == 1 ? "" : "s",
                        i == *count ? "; to add one, set the whole item to a mapping "
                                      "(e.g. --set 'a[3]={x: 1}')"
                                    : "");
    if (i == *count) {
        void *ni = realloc(*items, (*count + 1) * k->sub->size);
        if (!ni)
            return RW_ERROR(RW_ENOMEM, "out of memory");
        *items = ni;
        memset((char *)ni + i * k->sub->size, 0, k->sub->size);
        (*count)++;
        void *it = (char *)ni + i * k->sub->size;
        RW_CHECK(defaults_obj(ctx, k->sub, it, ip));
        return apply_struct(ctx, doc, vnode, k->sub, it, ip, 1);
    }
    void *it = (char *)*items + i * k->sub->size;
    if (last)
        return apply_struct(ctx, doc, vnode, k->sub, it, ip, 0);
    *next = it;
    return 0;
}

/* Walk the override's key path through sections and list items from `root` and
 * apply the value at its end. */
static int override_walk(cfg_ctx *ctx, yaml_document_t *doc, yaml_node_t *vnode, const rw_cfg_schema *root,
                         void *out, const char *path, const char *set_text)
{
    const rw_cfg_schema *s = root;
    void *obj = out;
    const char *p = path;
    char kpath[KP_MAX] = "";
    while (*p) {
        char name[128], kp[KP_MAX];
        long idx = -1;
        RW_CHECK(next_segment(&p, name, sizeof name, &idx, set_text));
        kp_join(kp, sizeof kp, kpath, name);
        const rw_cfg_key *k = find_key(s, name, strlen(name));
        if (!k) {
            char hint[1024];
            key_hint(s, name, hint, sizeof hint);
            return RW_ERROR(RW_EINPUT, "%s: %s: unknown key '%s'%s", set_text, kp, name, hint);
        }
        int last = *p == '\0';
        if (idx >= 0) {
            if (k->type != RW_CFG_LIST && k->type != RW_CFG_DOUBLE_LIST)
                return RW_ERROR(RW_EINPUT, "%s: %s: is a %s, not a list; remove '[%ld]'", set_text, kp,
                                type_name(k->type), idx);
            char ip[KP_MAX];
            kp_index(ip, sizeof ip, kp, (size_t)idx);
            if (k->type == RW_CFG_DOUBLE_LIST)
                return override_number_item(ctx, vnode, k, obj, (size_t)idx, last, ip, set_text);
            void *item;
            RW_CHECK(override_list_item(ctx, doc, vnode, k, obj, (size_t)idx, last, ip, set_text, &item));
            if (!item)
                return 0;
            s = k->sub;
            obj = item;
            snprintf(kpath, sizeof kpath, "%s", ip);
            continue;
        }
        if (last)
            return apply_node(ctx, doc, vnode, k, obj, kp);
        if (k->type == RW_CFG_LIST)
            return RW_ERROR(RW_EINPUT, "%s: %s: is a list; give an item index, e.g. %s[0].%s", set_text, kp, kp,
                            p);
        if (k->type != RW_CFG_SECTION)
            return RW_ERROR(RW_EINPUT, "%s: %s: is a %s and has no keys below it", set_text, kp,
                            type_name(k->type));
        if (!loc_find(ctx, kp))
            RW_CHECK(loc_record(ctx, kp, set_text));
        s = k->sub;
        obj = field(obj, k->offset);
        snprintf(kpath, sizeof kpath, "%s", kp);
    }
    return 0;
}

/* One --set override: its value document, then the walk to its key. */
static int apply_override(cfg_ctx *ctx, const rw_cfg_schema *root, void *out, const rw_cfg_override *ov)
{
    char set_text[LOC_MAX];
    snprintf(set_text, sizeof set_text, "--set %s=%s", ov->path, ov->value);
    ctx->set_text = set_text;
    ctx->file = set_text;
    yaml_document_t doc;
    yaml_node_t *vnode = NULL;
    int rc = override_value(ctx, root, ov, set_text, &doc, &vnode);
    if (rc == 0) {
        rc = override_walk(ctx, &doc, vnode, root, out, ov->path, set_text);
        yaml_document_delete(&doc);
    }
    ctx->set_text = NULL;
    return rc;
}

/* ------------------------------------------------------------ validators */

static int validate_obj(cfg_ctx *ctx, const rw_cfg_schema *s, void *obj, const char *kpath)
{
    for (size_t i = 0; i < s->nkeys; i++) {
        const rw_cfg_key *k = &s->keys[i];
        char kp[KP_MAX];
        kp_join(kp, sizeof kp, kpath, k->name);
        if (k->type == RW_CFG_SECTION) {
            /* An optional section left out is not checked: nothing in it was asked for. */
            if ((k->flags & RW_CFG_OPTIONAL) && !loc_find(ctx, kp))
                continue;
            RW_CHECK(validate_obj(ctx, k->sub, field(obj, k->offset), kp));
        } else if (k->type == RW_CFG_LIST) {
            void *items = *(void **)field(obj, k->offset);
            size_t n = *(size_t *)field(obj, k->count_offset);
            for (size_t j = 0; j < n; j++) {
                char ip[KP_MAX];
                kp_index(ip, sizeof ip, kp, j);
                RW_CHECK(validate_obj(ctx, k->sub, (char *)items + j * k->sub->size, ip));
            }
        }
    }
    if (!s->validate)
        return 0;
    const char *loc = loc_find(ctx, kpath);
    char w[LOC_MAX + KP_MAX + 4];
    snprintf(w, sizeof w, "%s: %s", loc ? loc : ctx->file, kpath[0] ? kpath : (s->name ? s->name : "(top level)"));
    rw_error_clear();
    int rc = s->validate(obj, w);
    if (rc < 0 && rw_error_code() == 0)
        return RW_ERROR(rc, "%s: invalid combination of values", w);
    return rc;
}

/* ------------------------------------------------------------------ load */

static int load_common(const rw_cfg_schema *schema, const char *name, const char *base_dir,
                       const char *text, size_t len, char *real, const rw_cfg_override *ov,
                       size_t nov, void *out)
{
    cfg_ctx ctx;
    memset(&ctx, 0, sizeof ctx);
    int rc = 0;
    yaml_document_t doc;
    int have_doc = 0;
    ctx.file = name;
    ctx.base_dir = base_dir;
    memset(out, 0, schema->size);
    if (real) {
        ctx.stack = malloc(sizeof *ctx.stack);
        ctx.stack_names = malloc(sizeof *ctx.stack_names);
        char *nm = dup_s(name);
        if (!ctx.stack || !ctx.stack_names || !nm) {
            free(nm);
            free(real);
            rc = RW_ERROR(RW_ENOMEM, "out of memory");
            goto cleanup;
        }
        ctx.stack[0] = real;
        ctx.stack_names[0] = nm;
        ctx.nstack = ctx.capstack = 1;
    }
    RW_TRY(defaults_obj(&ctx, schema, out, ""));
    yaml_node_t *root = NULL;
    RW_TRY(parse_doc(&ctx, name, text, len, &doc, &root));
    have_doc = 1;
    if (root && root->type != YAML_MAPPING_NODE) {
        char got[256];
        describe(root, got, sizeof got);
        rc = RW_ERROR(RW_EINPUT, "%s:%zu:%zu: the file must hold a mapping of keys (key: value), got %s",
                      name, root->start_mark.line + 1, root->start_mark.column + 1, got);
        goto cleanup;
    }
    RW_TRY(apply_mapping(&ctx, &doc, root, schema, out, "", 1));
    for (size_t i = 0; i < nov; i++)
        RW_TRY(apply_override(&ctx, schema, out, &ov[i]));
    ctx.file = name;
    if (ctx.nmissing) {
        char also[512] = "";
        size_t used = 0;
        for (size_t i = 1; i < ctx.nmissing && i <= 6 && used < sizeof also; i++)
            used += (size_t)snprintf(also + used, sizeof also - used, "%s%s", i > 1 ? ", " : "",
                                     i == 6 ? "..." : ctx.missing[i].path);
        if (ctx.nmissing == 1)
            rc = RW_ERROR(RW_EINPUT, "%s", ctx.missing[0].loc);
        else
            rc = RW_ERROR(RW_EINPUT, "%s (also missing: %s)", ctx.missing[0].loc, also);
        goto cleanup;
    }
    RW_TRY(validate_obj(&ctx, schema, out, ""));

cleanup:
    if (have_doc)
        yaml_document_delete(&doc);
    ctx_release(&ctx);
    if (rc < 0) {
        free_obj(schema, out);
        memset(out, 0, schema->size);
    }
    return rc;
}

int rw_cfg_load(const rw_cfg_schema *schema, const char *path, const rw_cfg_override *overrides,
                size_t noverrides, void *out)
{
    char *text = NULL, *dir = NULL;
    size_t len = 0;
    int err = 0;
    memset(out, 0, schema->size);
    if (read_file(path, &text, &len, &err) != 0)
        return RW_ERROR(read_error_code(err), "cannot read configuration '%s': %s", path, read_error_text(err));
    char *real = realpath(path, NULL);
    dir = dir_of(path);
    int rc;
    if (!dir || !real) {
        free(real);
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
    } else {
        rc = load_common(schema, path, dir, text, len, real, overrides, noverrides, out);
    }
    free(dir);
    free(text);
    return rc;
}

int rw_cfg_load_string(const rw_cfg_schema *schema, const char *text, const char *name,
                       const char *base_dir, const rw_cfg_override *overrides, size_t noverrides,
                       void *out)
{
    return load_common(schema, name ? name : "(string)", base_dir, text, strlen(text), NULL,
                       overrides, noverrides, out);
}

/* ------------------------------------------------------------------ free */

static void free_obj(const rw_cfg_schema *s, void *obj)
{
    for (size_t i = 0; i < s->nkeys; i++) {
        const rw_cfg_key *k = &s->keys[i];
        switch (k->type) {
        case RW_CFG_STRING:
        case RW_CFG_PATH: {
            char **p = field(obj, k->offset);
            free(*p);
            *p = NULL;
            break;
        }
        case RW_CFG_DOUBLE_LIST: {
            double **p = field(obj, k->offset);
            free(*p);
            *p = NULL;
            *(size_t *)field(obj, k->count_offset) = 0;
            break;
        }
        case RW_CFG_SECTION:
            free_obj(k->sub, field(obj, k->offset));
            break;
        case RW_CFG_LIST:
            free_list(k, obj);
            break;
        default:
            break;
        }
    }
}

void rw_cfg_free(const rw_cfg_schema *schema, void *obj)
{
    if (schema && obj)
        free_obj(schema, obj);
}

/* ------------------------------------------------------------------ hash */

static void fnv(unsigned long long *h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < n; i++) {
        *h ^= p[i];
        *h *= 1099511628211ULL;
    }
}

static void hash_double(unsigned long long *h, double v)
{
    if (v == 0.0)
        v = 0.0; /* -0 and +0 hash alike */
    fnv(h, &v, sizeof v);
}

static void hash_obj(unsigned long long *h, const rw_cfg_schema *s, const void *obj)
{
    for (size_t i = 0; i < s->nkeys; i++) {
        const rw_cfg_key *k = &s->keys[i];
        const char *base = obj;
        if (k->flags & RW_CFG_NOHASH)
            continue;
        fnv(h, k->name, strlen(k->name) + 1);
        switch (k->type) {
        case RW_CFG_DOUBLE:
            hash_double(h, *(const double *)(base + k->offset));
            break;
        case RW_CFG_ENUM:
            if (k->flags & RW_CFG_HASH_NAME) {
                const char *str = k->enum_names[*(const int *)(base + k->offset)];
                fnv(h, str, strlen(str) + 1);
                break;
            }
            /* fall through */
        case RW_CFG_INT:
        case RW_CFG_BOOL: {
            long long v = *(const int *)(base + k->offset);
            fnv(h, &v, sizeof v);
            break;
        }
        case RW_CFG_STRING:
        case RW_CFG_PATH: {
            const char *str = *(char *const *)(base + k->offset);
            if (str)
                fnv(h, str, strlen(str) + 1);
            else
                fnv(h, "\xff", 1);
            break;
        }
        case RW_CFG_DOUBLE_LIST: {
            const double *v = *(double *const *)(base + k->offset);
            unsigned long long n = *(const size_t *)(base + k->count_offset);
            fnv(h, &n, sizeof n);
            for (size_t j = 0; j < n; j++)
                hash_double(h, v[j]);
            break;
        }
        case RW_CFG_SECTION:
            hash_obj(h, k->sub, base + k->offset);
            break;
        case RW_CFG_LIST: {
            const char *items = *(char *const *)(base + k->offset);
            unsigned long long n = *(const size_t *)(base + k->count_offset);
            fnv(h, &n, sizeof n);
            for (size_t j = 0; j < n; j++)
                hash_obj(h, k->sub, items + j * k->sub->size);
            break;
        }
        }
    }
}

unsigned long long rw_cfg_hash(const rw_cfg_schema *schema, const void *obj)
{
    unsigned long long h = 14695981039346656037ULL;
    if (schema && obj)
        hash_obj(&h, schema, obj);
    return h;
}

/* ------------------------------------------------------------------ help */

static void md_cell(FILE *out, const char *s)
{
    for (; s && *s; s++) {
        if (*s == '|')
            fputs("\\|", out);
        else
            fputc(*s, out);
    }
}

static void print_keys(FILE *out, const rw_cfg_schema *s, const char *prefix, int markdown, int depth)
{
    if (depth > 16)
        return;
    for (size_t i = 0; i < s->nkeys; i++) {
        const rw_cfg_key *k = &s->keys[i];
        char kp[KP_MAX];
        kp_join(kp, sizeof kp, prefix, k->name);
        if (k->type == RW_CFG_LIST)
            snprintf(kp + strlen(kp), sizeof kp - strlen(kp), "[]");
        char range[128] = "";
        if (key_bounded(k) && (k->type == RW_CFG_DOUBLE || k->type == RW_CFG_INT ||
                               k->type == RW_CFG_DOUBLE_LIST))
            fmt_range(range, sizeof range, k);
        char type[256];
        if (k->type == RW_CFG_ENUM) {
            size_t used = (size_t)snprintf(type, sizeof type, "one of ");
            for (int j = 0; k->enum_names && k->enum_names[j] && used < sizeof type; j++)
                used += (size_t)snprintf(type + used, sizeof type - used, "%s%s", j ? "|" : "",
                                         k->enum_names[j]);
        } else {
            snprintf(type, sizeof type, "%s", type_name(k->type));
        }
        const char *req = (k->flags & RW_CFG_REQUIRED) ? "required" : NULL;
        const char *def = k->def;
        if (markdown) {
            fprintf(out, "| `%s` | ", kp);
            md_cell(out, type);
            fprintf(out, " | %s | %s | ", k->unit ? k->unit : "", range);
            if (req)
                fputs("*required*", out);
            else if (def) {
                fputs("`", out);
                md_cell(out, def[0] ? def : "\"\"");
                fputs("`", out);
            }
            fputs(" | ", out);
            md_cell(out, k->help);
            if (k->type == RW_CFG_SECTION || k->type == RW_CFG_LIST)
                fputs(k->type == RW_CFG_SECTION ? " (a mapping, or the path of a file to include)"
                                                : " (each item a mapping, or the path of a file to include)",
                      out);
            fputs(" |\n", out);
        } else {
            fprintf(out, "%s  (%s", kp, type);
            if (k->unit)
                fprintf(out, ", %s", k->unit);
            if (range[0])
                fprintf(out, ", range %s", range);
            if (req)
                fprintf(out, ", required");
            else if (def)
                fprintf(out, ", default %s", def[0] ? def : "\"\"");
            fprintf(out, ")\n");
            if (k->help)
                fprintf(out, "    %s\n", k->help);
            if (k->type == RW_CFG_SECTION)
                fprintf(out, "    a mapping, or the path of a file to include (relative to this file)\n");
            else if (k->type == RW_CFG_LIST)
                fprintf(out, "    a list; each item a mapping, or the path of a file to include\n");
        }
        if (k->sub && (k->type == RW_CFG_SECTION || k->type == RW_CFG_LIST))
            print_keys(out, k->sub, kp, markdown, depth + 1);
    }
}

void rw_cfg_print_help(FILE *out, const rw_cfg_schema *schema, int markdown)
{
    if (markdown) {
        fprintf(out, "# Configuration reference\n\n"
                     "Generated by `railwear --help-config --markdown` from the schema tables.\n"
                     "Values are written in the unit shown and converted to SI when loaded.\n"
                     "A section (or a list item) given as a string is the path of a YAML file to\n"
                     "include, relative to the file that names it; paths resolve the same way.\n"
                     "Any key can be overridden on the command line with `--set key.path=value`\n"
                     "(list items: `--set a.b[2].c=value`).\n\n"
                     "| key | type | unit | range | default | description |\n"
                     "|---|---|---|---|---|---|\n");
    } else {
        fprintf(out, "Configuration keys (%s). Values are in the unit shown; a section or list item\n"
                     "given as a string is a file to include, relative to the including file.\n"
                     "Override any key with --set key.path=value (list items: a.b[2].c=value).\n\n",
                schema->name ? schema->name : "top level");
    }
    print_keys(out, schema, "", markdown, 0);
}
