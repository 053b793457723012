/* railwear — CSV writer and numeric reader (see include/railwear/csv.h). */
#include "railwear/csv.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/fsutil.h"
#include "railwear/vec.h"

static int io_ok(FILE *fp) { return ferror(fp) ? RW_ERROR(RW_EIO, "cannot write CSV output") : 0; }

int rw_csv_write_header(FILE *fp, const char *const *names, size_t n)
{
    for (size_t i = 0; i < n; i++)
        fprintf(fp, "%s%s", i ? "," : "", names[i]);
    fputc('\n', fp);
    return io_ok(fp);
}

int rw_csv_write_header_str(FILE *fp, const char *names)
{
    fprintf(fp, "%s\n", names);
    return io_ok(fp);
}

int rw_csv_write_row(FILE *fp, const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (i)
            fputc(',', fp);
        if (isfinite(v[i]))
            fprintf(fp, "%.10g", v[i]);
    }
    fputc('\n', fp);
    return io_ok(fp);
}

int rw_csv_write_comment(FILE *fp, const char *text)
{
    const char *p = text;
    do {
        const char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p) : strlen(p);
        fprintf(fp, "# %.*s\n", (int)n, p);
        p = nl ? nl + 1 : NULL;
    } while (p && *p);
    return io_ok(fp);
}

void rw_csv_free(rw_csv_table *t)
{
    if (!t)
        return;
    if (t->names)
        for (size_t i = 0; i < t->ncols; i++)
            free(t->names[i]);
    free(t->names);
    if (t->text)
        for (size_t i = 0; i < t->nrows * t->ncols; i++)
            free(t->text[i]);
    free(t->text);
    free(t->data);
    free(t->line);
    memset(t, 0, sizeof *t);
}

long rw_csv_column(const rw_csv_table *t, const char *name)
{
    if (!t->names)
        return -1;
    for (size_t i = 0; i < t->ncols; i++)
        if (strcmp(t->names[i], name) == 0)
            return (long)i;
    return -1;
}

static int is_sep(char c) { return c == ',' || c == ';' || c == '\t' || c == ' '; }

/* Split a line into fields in place; returns the count (up to max). */
static size_t split(char *line, char **fields, size_t max, int *too_many)
{
    size_t n = 0;
    char *p = line;
    *too_many = 0;
    int comma_style = strpbrk(line, ",;\t") != NULL;
    while (*p) {
        while (*p == ' ')
            p++;
        if (!*p)
            break;
        char *start = p;
        if (comma_style) {
            while (*p && *p != ',' && *p != ';' && *p != '\t')
                p++;
        } else {
            while (*p && !is_sep(*p))
                p++;
        }
        char *e = p;
        while (e > start && isspace((unsigned char)e[-1]))
            e--;
        int had_sep = *p != '\0';
        if (*p)
            p++;
        *e = '\0';
        if (n < max)
            fields[n++] = start;
        else
            *too_many = 1;
        if (comma_style && had_sep && !*p && n < max)
            fields[n++] = p; /* trailing empty field */
    }
    return n;
}

#define CSV_MAX_COLS 256

/* RW_CSV_TEXT: room for the text of `rows` rows of ncols fields, the new ones NULL. */
static int reserve_text(char ***text, size_t *cap, size_t rows, size_t ncols)
{
    size_t old = *cap;
    RW_CHECK(rw_vec_reserve(text, cap, rows, ncols * sizeof **text, 64));
    if (*cap > old)
        memset(*text + old * ncols, 0, (*cap - old) * ncols * sizeof **text);
    return 0;
}

static int parse(char *text, const char *name, size_t min_cols, unsigned flags, rw_csv_table *out)
{
    int rc = 0;
    size_t cap = 0, nrows = 0, ncols = 0, cap_text = 0;
    double *data = NULL;
    size_t *lines = NULL;
    char **names = NULL, **texts = NULL;
    char *fields[CSV_MAX_COLS];
    size_t lineno = 0;
    char *p = text;
    memset(out, 0, sizeof *out);
    while (p && *p) {
        char *nl = strchr(p, '\n');
        if (nl)
            *nl = '\0';
        char *line = p;
        p = nl ? nl + 1 : NULL;
        lineno++;
        char *hash = strchr(line, '#');
        if (hash)
            *hash = '\0';
        size_t len = strlen(line);
        while (len && isspace((unsigned char)line[len - 1]))
            line[--len] = '\0';
        while (isspace((unsigned char)*line))
            line++;
        if (!*line)
            continue;
        int too_many;
        size_t nf = split(line, fields, CSV_MAX_COLS, &too_many);
        if (too_many) {
            rc = RW_ERROR(RW_EINPUT, "%s:%zu: more than %d columns", name, lineno, CSV_MAX_COLS);
            goto cleanup;
        }
        /* The first non-comment line is a header when its first field is not a number. */
        if (nrows == 0 && !names && ncols == 0) {
            char *end;
            strtod(fields[0], &end);
            if (end == fields[0] || *end) {
                names = calloc(nf, sizeof *names);
                if (!names) {
                    rc = RW_ERROR(RW_ENOMEM, "out of memory");
                    goto cleanup;
                }
                ncols = nf;
                out->header_line = lineno;
                for (size_t i = 0; i < nf; i++) {
                    names[i] = strdup(fields[i]);
                    if (!names[i]) {
                        rc = RW_ERROR(RW_ENOMEM, "out of memory");
                        goto cleanup;
                    }
                }
                continue;
            }
        }
        if (ncols == 0)
            ncols = nf;
        if (nf != ncols) {
            rc = RW_ERROR(RW_EINPUT, "%s:%zu: %zu columns, expected %zu (as on the %s)", name, lineno, nf,
                          ncols, names ? "header line" : "first data line");
            goto cleanup;
        }
        size_t cap_data = cap; /* rows of ncols values; cap counts for both: it grows last */
        if ((rc = rw_vec_reserve(&data, &cap_data, nrows + 1, ncols * sizeof *data, 64)) < 0 ||
            (rc = RW_VEC_RESERVE(lines, cap, nrows + 1, 64)) < 0 ||
            ((flags & RW_CSV_TEXT) && (rc = reserve_text(&texts, &cap_text, nrows + 1, ncols)) < 0))
            goto cleanup;
        for (size_t i = 0; i < nf; i++) {
            char *end;
            errno = 0;
            if (!fields[i][0] && (flags & RW_CSV_EMPTY_NAN)) {
                data[nrows * ncols + i] = NAN;
                continue;
            }
            double v = strtod(fields[i], &end);
            int number = end != fields[i] && !*end && errno != ERANGE &&
                         (isfinite(v) || (isinf(v) && (flags & RW_CSV_INF)));
            if (!number && (flags & RW_CSV_TEXT)) {
                if (!(texts[nrows * ncols + i] = strdup(fields[i]))) {
                    rc = RW_ERROR(RW_ENOMEM, "out of memory");
                    goto cleanup;
                }
                data[nrows * ncols + i] = NAN;
                continue;
            }
            if (end == fields[i] || *end) {
                rc = RW_ERROR(RW_EINPUT, "%s:%zu: column %zu%s%s%s: '%s' is not a number", name, lineno, i + 1,
                              names ? " (" : "", names ? names[i] : "", names ? ")" : "", fields[i]);
                goto cleanup;
            }
            if (isinf(v) && (flags & RW_CSV_INF) && errno != ERANGE) {
                data[nrows * ncols + i] = v;
                continue;
            }
            if (!isfinite(v) || errno == ERANGE) {
                rc = RW_ERROR(RW_EINPUT, "%s:%zu: column %zu: '%s' is not a finite number", name, lineno, i + 1,
                              fields[i]);
                goto cleanup;
            }
            data[nrows * ncols + i] = v;
        }
        lines[nrows] = lineno;
        nrows++;
    }
    if (nrows == 0) {
        rc = RW_ERROR(RW_EINPUT, "%s: no data rows", name);
        goto cleanup;
    }
    if (min_cols && ncols < min_cols) {
        rc = RW_ERROR(RW_EINPUT, "%s: %zu columns, at least %zu needed", name, ncols, min_cols);
        goto cleanup;
    }
    out->nrows = nrows;
    out->ncols = ncols;
    out->data = data;
    out->line = lines;
    out->names = names;
    out->text = texts;
    return 0;

cleanup:
    if (names)
        for (size_t i = 0; i < ncols; i++)
            free(names[i]);
    free(names);
    if (texts)
        for (size_t i = 0; i < cap_text * ncols; i++)
            free(texts[i]);
    free(texts);
    free(data);
    free(lines);
    return rc;
}

int rw_csv_read_string(const char *text, const char *name, size_t min_cols, rw_csv_table *out)
{
    return rw_csv_read_string_flags(text, name, min_cols, 0, out);
}

int rw_csv_read_string_flags(const char *text, const char *name, size_t min_cols, unsigned flags,
                             rw_csv_table *out)
{
    memset(out, 0, sizeof *out);
    char *copy = strdup(text);
    if (!copy)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    int rc = parse(copy, name ? name : "(string)", min_cols, flags, out);
    free(copy);
    return rc;
}

int rw_csv_read(const char *path, size_t min_cols, rw_csv_table *out)
{
    return rw_csv_read_flags(path, min_cols, 0, out);
}

int rw_csv_read_flags(const char *path, size_t min_cols, unsigned flags, rw_csv_table *out)
{
    memset(out, 0, sizeof *out);
    size_t n = 0;
    char *buf = NULL;
    RW_CHECK(rw_read_file(path, &buf, &n));
    int rc;
    /* A NUL byte would end the text early and the rest would be ignored. */
    const char *nul = memchr(buf, '\0', n);
    if (nul) {
        size_t line = 1;
        for (const char *q = buf; q < nul; q++)
            line += *q == '\n';
        rc = RW_ERROR(RW_EINPUT, "%s:%zu: NUL byte (binary data, not a CSV file)", path, line);
    } else {
        rc = parse(buf, path, min_cols, flags, out);
    }
    free(buf);
    return rc;
}

/* Column `col` of a measured series into *idx, or an error at the header. */
static int series_column(const rw_csv_table *t, const char *name, const rw_csv_series *s, const char *col,
                         size_t *idx)
{
    long c = rw_csv_column(t, col);
    if (c < 0)
        return RW_ERROR(RW_EINPUT, "%s:%zu: no %s column (columns: %s)", name, t->header_line, col, s->hint);
    *idx = (size_t)c;
    return 0;
}

static int series_check(const rw_csv_table *t, const char *name, const rw_csv_series *s, size_t *col)
{
    if (!t->names)
        return RW_ERROR(RW_EINPUT, "%s: no header line; the first line must name the columns: %s", name, s->hint);
    size_t ck = 0;
    RW_CHECK(series_column(t, name, s, s->key, &ck));
    for (size_t i = 0; s->need && s->need[i]; i++) {
        size_t c = 0;
        RW_CHECK(series_column(t, name, s, s->need[i], &c));
        if (col)
            col[i + 1] = c;
    }
    if (col)
        col[0] = ck;
    for (size_t r = 0; r < t->nrows; r++) {
        double v = rw_csv_at(t, r, ck), prev = r > 0 ? rw_csv_at(t, r - 1, ck) : 0;
        if (!(v >= 0))
            return RW_ERROR(RW_EINPUT, "%s:%zu: %s must be a number >= 0", name, t->line[r], s->key);
        if (v < prev)
            return RW_ERROR(RW_EINPUT, "%s:%zu: %s %g is below the previous row's %g (rows must be in %s order)",
                            name, t->line[r], s->key, v, prev, s->key);
    }
    return 0;
}

static int series_done(int rc, const char *name, const rw_csv_series *s, rw_csv_table *out, size_t *col)
{
    if (rc == 0)
        rc = series_check(out, name, s, col);
    if (rc < 0)
        rw_csv_free(out);
    return rc;
}

int rw_csv_read_series(const char *path, const rw_csv_series *s, rw_csv_table *out, size_t *col)
{
    return series_done(rw_csv_read(path, 2, out), path, s, out, col);
}

int rw_csv_read_series_string(const char *text, const char *name, const rw_csv_series *s, rw_csv_table *out,
                              size_t *col)
{
    name = name ? name : "(string)";
    return series_done(rw_csv_read_string(text, name, 2, out), name, s, out, col);
}
