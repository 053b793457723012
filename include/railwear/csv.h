/* railwear — CSV files of numbers.
 *
 * Writer: a header line then rows of doubles (%.10g, empty field for NaN).
 * Reader: numeric tables with '#' comments and blank lines, an optional header
 * line of names, ',' ';' tab or space separated; errors name file:line. */
#ifndef RAILWEAR_CSV_H
#define RAILWEAR_CSV_H

#include <stddef.h>
#include <stdio.h>

/* "a,b,c\n" from names. */
int rw_csv_write_header(FILE *fp, const char *const *names, size_t n);
/* "a,b,c\n" from a comma-separated string ("s_mm,z_mm"). */
int rw_csv_write_header_str(FILE *fp, const char *names);
/* One row; NaN is written as an empty field. */
int rw_csv_write_row(FILE *fp, const double *v, size_t n);
/* "# text\n" comment lines (each line of `text` prefixed). */
int rw_csv_write_comment(FILE *fp, const char *text);

typedef struct rw_csv_table {
    size_t nrows, ncols;
    double *data;        /* row-major nrows * ncols */
    char **names;        /* ncols column names, or NULL when the file has no header */
    size_t *line;        /* source line number of each row (for messages) */
    size_t header_line;  /* line of the header, 0 when none */
    char **text;         /* with RW_CSV_TEXT: nrows * ncols, the text of each field that is not
                            a number (its value NaN), NULL for numbers; NULL when none */
} rw_csv_table;

/* Read `path`.  min_cols: at least this many columns (0: any).  Every data row must
 * have the same number of columns.  Errors RW_EINPUT "file:line: ..." or RW_EIO. */
int rw_csv_read(const char *path, size_t min_cols, rw_csv_table *out);
/* The same from a string (tests); `name` stands for the file name in messages. */
int rw_csv_read_string(const char *text, const char *name, size_t min_cols, rw_csv_table *out);
/* The same with flags: RW_CSV_EMPTY_NAN reads an empty field as NaN, RW_CSV_INF
 * accepts inf / -inf (e.g. the radius of a straight), RW_CSV_TEXT keeps a field that
 * is not a number as text (rw_csv_text; its value NaN), e.g. a column of labels. */
enum { RW_CSV_EMPTY_NAN = 1u << 0, RW_CSV_INF = 1u << 1, RW_CSV_TEXT = 1u << 2 };
int rw_csv_read_flags(const char *path, size_t min_cols, unsigned flags, rw_csv_table *out);
int rw_csv_read_string_flags(const char *text, const char *name, size_t min_cols, unsigned flags,
                             rw_csv_table *out);
void rw_csv_free(rw_csv_table *t);

/* Measured data, e.g. mileage_km,Hb_mm,...: a header naming the columns, the key
 * column among them with values >= 0 in non-decreasing order, and the columns of
 * need (NULL-terminated, may be NULL).  hint: the expected columns, for messages. */
typedef struct rw_csv_series {
    const char *key;
    const char *const *need;
    const char *hint;
} rw_csv_series;

/* Read `path` (or text, with `name` for the file) as measured data; col (may be
 * NULL): the key's index then those of need.  Errors RW_EINPUT "file:line: ...". */
int rw_csv_read_series(const char *path, const rw_csv_series *s, rw_csv_table *out, size_t *col);
int rw_csv_read_series_string(const char *text, const char *name, const rw_csv_series *s, rw_csv_table *out,
                              size_t *col);

/* Element (row, col). */
static inline double rw_csv_at(const rw_csv_table *t, size_t row, size_t col)
{
    return t->data[row * t->ncols + col];
}
/* Text of field (row, col) read with RW_CSV_TEXT, or NULL when it is a number. */
static inline const char *rw_csv_text(const rw_csv_table *t, size_t row, size_t col)
{
    return t->text ? t->text[row * t->ncols + col] : NULL;
}
/* Index of a named column, or -1. */
long rw_csv_column(const rw_csv_table *t, const char *name);

#endif
