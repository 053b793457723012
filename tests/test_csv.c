/* Tests for the CSV writer and the numeric reader. */
#include "rw_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/csv.h"
#include "railwear/error.h"
#include "railwear/fsutil.h"

static void test_write(void **state)
{
    (void)state;
    char *buf = NULL;
    size_t n = 0;
    FILE *fp = open_memstream(&buf, &n);
    const char *names[] = {"s_mm", "z_mm", "w"};
    double row[] = {1.5, -0.25, NAN};
    double row2[] = {1.0 / 3.0, 1e20, 0};
    assert_int_equal(rw_csv_write_comment(fp, "wheel profile\nstep 3"), 0);
    assert_int_equal(rw_csv_write_header(fp, names, 3), 0);
    assert_int_equal(rw_csv_write_row(fp, row, 3), 0);
    assert_int_equal(rw_csv_write_row(fp, row2, 3), 0);
    fclose(fp);
    assert_string_equal(buf, "# wheel profile\n# step 3\ns_mm,z_mm,w\n1.5,-0.25,\n0.3333333333,1e+20,0\n");
    free(buf);
}

static void test_read_with_header_and_comments(void **state)
{
    (void)state;
    rw_csv_table t;
    const char *text = "# measured profile\n"
                       "\n"
                       "y_mm, z_mm   # units in mm\n"
                       "-10, 1.5\n"
                       "  0 ,0\n"
                       "# a comment between rows\n"
                       "10,-2e-1\n";
    assert_int_equal(rw_csv_read_string(text, "p.csv", 2, &t), 0);
    assert_int_equal(t.nrows, 3);
    assert_int_equal(t.ncols, 2);
    assert_non_null(t.names);
    assert_string_equal(t.names[1], "z_mm");
    assert_int_equal(rw_csv_column(&t, "y_mm"), 0);
    assert_int_equal(rw_csv_column(&t, "q"), -1);
    assert_close(rw_csv_at(&t, 0, 0), -10, 0, 0);
    assert_close(rw_csv_at(&t, 2, 1), -0.2, 1e-15, 0);
    assert_int_equal(t.line[0], 4);
    assert_int_equal(t.line[2], 7);
    rw_csv_free(&t);
    assert_null(t.data);
    rw_csv_free(NULL);
}

static void test_read_separators(void **state)
{
    (void)state;
    rw_csv_table t;
    assert_int_equal(rw_csv_read_string("1 2 3\n4\t5\t6\n", "s.txt", 0, &t), 0);
    assert_int_equal(t.nrows, 2);
    assert_int_equal(t.ncols, 3);
    assert_null(t.names);
    assert_close(rw_csv_at(&t, 1, 2), 6, 0, 0);
    rw_csv_free(&t);
    assert_int_equal(rw_csv_read_string("1;2\n3;4\n", "s.csv", 0, &t), 0);
    assert_close(rw_csv_at(&t, 1, 0), 3, 0, 0);
    rw_csv_free(&t);
}

static void test_read_errors_name_line(void **state)
{
    (void)state;
    rw_csv_table t;
    assert_int_equal(rw_csv_read_string("# c\n1,2\n3,x\n", "bad.csv", 0, &t), RW_EINPUT);
    assert_string_equal(rw_error_message(), "bad.csv:3: column 2: 'x' is not a number");
    assert_int_equal(rw_csv_read_string("a,b\n1,2\n3\n", "ragged.csv", 0, &t), RW_EINPUT);
    assert_string_equal(rw_error_message(), "ragged.csv:3: 1 columns, expected 2 (as on the header line)");
    assert_int_equal(rw_csv_read_string("a,b\n1,nan\n", "nan.csv", 0, &t), RW_EINPUT);
    assert_string_equal(rw_error_message(), "nan.csv:2: column 2: 'nan' is not a finite number");
    assert_int_equal(rw_csv_read_string("# only comments\n", "empty.csv", 0, &t), RW_EINPUT);
    assert_string_equal(rw_error_message(), "empty.csv: no data rows");
    assert_int_equal(rw_csv_read_string("1\n2\n", "one.csv", 2, &t), RW_EINPUT);
    assert_string_equal(rw_error_message(), "one.csv: 1 columns, at least 2 needed");
    assert_int_equal(rw_csv_read_string("1,,3\n", "gap.csv", 0, &t), RW_EINPUT);
    assert_string_equal(rw_error_message(), "gap.csv:1: column 2: '' is not a number");
    assert_null(t.data);
}

static void test_read_file_roundtrip(void **state)
{
    (void)state;
    char dir[256], path[512];
    assert_int_equal(rw_test_mkdtemp(dir, sizeof dir), 0);
    snprintf(path, sizeof path, "%s/t.csv", dir);
    rw_atomic_file f;
    assert_int_equal(rw_atomic_open(&f, path), 0);
    const char *names[] = {"x", "y"};
    rw_csv_write_header(f.fp, names, 2);
    for (int i = 0; i < 100; i++) {
        double r[2] = {i * 0.1, sin(i * 0.1)};
        rw_csv_write_row(f.fp, r, 2);
    }
    assert_int_equal(rw_atomic_commit(&f), 0);
    rw_csv_table t;
    assert_int_equal(rw_csv_read(path, 2, &t), 0);
    assert_int_equal(t.nrows, 100);
    /* %.10g keeps ten significant digits */
    assert_close(rw_csv_at(&t, 57, 1), sin(5.7), 1e-9, 1e-12);
    rw_csv_free(&t);
    snprintf(path, sizeof path, "%s/missing.csv", dir);
    assert_int_equal(rw_csv_read(path, 0, &t), RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "No such file"));
    rw_registry_clear();
    rw_test_rmtree(dir);
}

/* rw_csv_read_series_string fails with `part` in the message. */
static void expect_series_error(const char *text, const char *part)
{
    static const char *const need[] = {"Hb_mm", NULL};
    const rw_csv_series s = {.key = "mileage_km", .need = need, .hint = "mileage_km, Hb_mm"};
    rw_csv_table t;
    assert_int_equal(rw_csv_read_series_string(text, "m.csv", &s, &t, NULL), RW_EINPUT);
    if (!strstr(rw_error_message(), part))
        fail_msg("message '%s' lacks '%s'", rw_error_message(), part);
    assert_null(t.data);
}

static void test_read_series(void **state)
{
    (void)state;
    static const char *const need[] = {"Hb_mm", NULL};
    const rw_csv_series s = {.key = "mileage_km", .need = need, .hint = "mileage_km, Hb_mm"};
    rw_csv_table t;
    size_t col[2];
    assert_int_equal(rw_csv_read_series_string("# c\nHb_mm,mileage_km\n18.8,0\n18.7,10\n", "m.csv", &s, &t, col), 0);
    assert_int_equal(t.header_line, 2);
    assert_int_equal(col[0], 1);
    assert_int_equal(col[1], 0);
    assert_true(rw_csv_at(&t, 1, col[0]) == 10);
    rw_csv_free(&t);
    expect_series_error("0,18.8\n", "m.csv: no header line; the first line must name the columns: mileage_km");
    expect_series_error("km,Hb_mm\n0,18.8\n", "m.csv:1: no mileage_km column");
    expect_series_error("mileage_km,Lbe_mm\n0,18.8\n", "m.csv:1: no Hb_mm column");
    expect_series_error("mileage_km,Hb_mm\n10,18.8\n5,18.7\n", "m.csv:3: mileage_km 5 is below");
    expect_series_error("mileage_km,Hb_mm\n-1,18.8\n", "m.csv:2: mileage_km must be a number >= 0");
    expect_series_error("mileage_km,Hb_mm\n0,x\n", "m.csv:2: column 2 (Hb_mm)");
    rw_error_clear();
}

/* Empty fields and infinities only with the flags that allow them. */
/* RW_CSV_TEXT: labels kept as text and read as NaN, numbers as numbers, the rest as
 * without the flag. */
static void test_read_text(void **state)
{
    (void)state;
    rw_csv_table t;
    const char *text = "# labelled rows\nquantity,bin,lo,a,b\nfi_max,,,0.25,\nregion,surface,-inf,0.5,1e-3\n"
                       "contacts,,,3,4\n";
    assert_int_equal(rw_csv_read_string_flags(text, "l.csv", 2, RW_CSV_TEXT, &t), 0);
    assert_string_equal(rw_csv_text(&t, 0, 1), ""); /* an empty field is text too */
    rw_csv_free(&t);
    assert_int_equal(rw_csv_read_string_flags(text, "l.csv", 2, RW_CSV_TEXT | RW_CSV_EMPTY_NAN, &t), 0);
    assert_int_equal(t.nrows, 3);
    assert_int_equal(t.ncols, 5);
    assert_string_equal(rw_csv_text(&t, 0, 0), "fi_max");
    assert_string_equal(rw_csv_text(&t, 1, 1), "surface");
    assert_string_equal(rw_csv_text(&t, 1, 2), "-inf"); /* inf is text without RW_CSV_INF */
    assert_null(rw_csv_text(&t, 0, 3));
    assert_null(rw_csv_text(&t, 0, 1)); /* empty with RW_CSV_EMPTY_NAN: NaN, not text */
    assert_null(rw_csv_text(&t, 2, 4));
    assert_true(isnan(rw_csv_at(&t, 0, 0)));
    assert_true(isnan(rw_csv_at(&t, 0, 4)));
    assert_true(rw_csv_at(&t, 0, 3) == 0.25);
    assert_true(rw_csv_at(&t, 1, 4) == 1e-3);
    assert_true(rw_csv_at(&t, 2, 4) == 4.0);
    rw_csv_free(&t);
    assert_int_equal(rw_csv_read_string_flags(text, "l.csv", 2, RW_CSV_TEXT | RW_CSV_EMPTY_NAN | RW_CSV_INF, &t), 0);
    assert_null(rw_csv_text(&t, 1, 2));
    assert_true(isinf(rw_csv_at(&t, 1, 2)) && rw_csv_at(&t, 1, 2) < 0);
    rw_csv_free(&t);
    /* without the flag a label is an error that names the line and the column */
    assert_int_equal(rw_csv_read_string_flags(text, "l.csv", 2, RW_CSV_EMPTY_NAN, &t), RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "l.csv:3: column 1 (quantity)"));
    /* a table of numbers has no text */
    assert_int_equal(rw_csv_read_string_flags("a,b\n1,2\n", "n.csv", 2, RW_CSV_TEXT, &t), 0);
    assert_null(rw_csv_text(&t, 0, 0));
    rw_csv_free(&t);
}

static void test_read_flags(void **state)
{
    (void)state;
    rw_csv_table t;
    const char *text = "chainage_m,radius_m\n0,\n10,inf\n20,-25\n";
    assert_int_equal(rw_csv_read_string(text, "g.csv", 2, &t), RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "g.csv:2:"));
    assert_int_equal(rw_csv_read_string_flags(text, "g.csv", 2, RW_CSV_EMPTY_NAN, &t), RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "g.csv:3:"));
    assert_int_equal(rw_csv_read_string_flags(text, "g.csv", 2, RW_CSV_EMPTY_NAN | RW_CSV_INF, &t), 0);
    assert_true(isnan(rw_csv_at(&t, 0, 1)));
    assert_true(isinf(rw_csv_at(&t, 1, 1)) && rw_csv_at(&t, 1, 1) > 0);
    assert_close(rw_csv_at(&t, 2, 1), -25, 0, 0);
    rw_csv_free(&t);
    /* nan is never a value */
    assert_int_equal(rw_csv_read_string_flags("a,b\n1,nan\n", "g.csv", 2, RW_CSV_EMPTY_NAN | RW_CSV_INF, &t),
                     RW_EINPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_write),
        cmocka_unit_test(test_read_with_header_and_comments),
        cmocka_unit_test(test_read_separators),
        cmocka_unit_test(test_read_flags),
        cmocka_unit_test(test_read_text),
        cmocka_unit_test(test_read_errors_name_line),
        cmocka_unit_test(test_read_file_roundtrip),
        cmocka_unit_test(test_read_series),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
