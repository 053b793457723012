/* Tests for directories, atomic files, the registry and run.json. */
#include "rw_test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "railwear/error.h"
#include "railwear/fsutil.h"

static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    static char buf[65536];
    size_t n = fread(buf, 1, sizeof buf - 1, fp);
    fclose(fp);
    buf[n] = '\0';
    return buf;
}

static void test_mkdir_p(void **state)
{
    (void)state;
    char dir[256], path[512];
    assert_int_equal(rw_test_mkdtemp(dir, sizeof dir), 0);
    snprintf(path, sizeof path, "%s/a/b/c/", dir);
    assert_int_equal(rw_mkdir_p(path), 0);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    assert_true(S_ISDIR(st.st_mode));
    assert_int_equal(rw_mkdir_p(path), 0); /* existing: fine */
    /* a file in the way */
    snprintf(path, sizeof path, "%s/a/file", dir);
    assert_int_equal(rw_atomic_write(path, "x", 1), 0);
    snprintf(path, sizeof path, "%s/a/file/sub", dir);
    assert_int_equal(rw_mkdir_p(path), RW_EIO);
    assert_non_null(strstr(rw_error_message(), "cannot create directory"));
    rw_registry_clear();
    rw_test_rmtree(dir);
}

static void test_atomic_commit_renames(void **state)
{
    (void)state;
    char dir[256], path[512];
    assert_int_equal(rw_test_mkdtemp(dir, sizeof dir), 0);
    snprintf(path, sizeof path, "%s/out.csv", dir);
    rw_atomic_file f;
    assert_int_equal(rw_atomic_open(&f, path), 0);
    fprintf(f.fp, "a,b\n1,2\n");
    /* before commit: only the temporary exists, the final name does not */
    assert_false(rw_path_exists(path));
    assert_true(rw_path_exists(f.tmp));
    assert_int_equal(rw_test_count_entries(dir), 1);
    assert_int_equal(rw_atomic_commit(&f), 0);
    assert_true(rw_path_exists(path));
    assert_int_equal(rw_test_count_entries(dir), 1);
    assert_string_equal(slurp(path), "a,b\n1,2\n");
    rw_atomic_abort(&f); /* after commit: no-op, the file stays */
    assert_true(rw_path_exists(path));
    rw_registry_clear();
    rw_test_rmtree(dir);
}

static void test_atomic_abort_leaves_nothing(void **state)
{
    (void)state;
    char dir[256], path[512];
    assert_int_equal(rw_test_mkdtemp(dir, sizeof dir), 0);
    snprintf(path, sizeof path, "%s/partial.csv", dir);
    rw_atomic_file f;
    assert_int_equal(rw_atomic_open(&f, path), 0);
    fprintf(f.fp, "half a file");
    rw_atomic_abort(&f);
    assert_false(rw_path_exists(path));
    assert_int_equal(rw_test_count_entries(dir), 0);
    assert_int_equal(rw_registry_count(), 0);
    /* an existing file is untouched by an aborted rewrite */
    assert_int_equal(rw_atomic_write(path, "old\n", 4), 0);
    assert_int_equal(rw_atomic_open(&f, path), 0);
    fprintf(f.fp, "new and unfinished");
    rw_atomic_abort(&f);
    assert_string_equal(slurp(path), "old\n");
    assert_int_equal(rw_test_count_entries(dir), 1);
    rw_atomic_file z;
    memset(&z, 0, sizeof z);
    rw_atomic_abort(&z);
    rw_atomic_abort(NULL);
    rw_registry_clear();
    rw_test_rmtree(dir);
}

/* rw_atomic_finish: a failed writer's status aborts (the old file stays, the status
 * comes back), a good one commits. */
static void test_atomic_finish(void **state)
{
    (void)state;
    char dir[256], path[512];
    assert_int_equal(rw_test_mkdtemp(dir, sizeof dir), 0);
    snprintf(path, sizeof path, "%s/a.json", dir);
    assert_int_equal(rw_atomic_write(path, "old\n", 4), 0);
    rw_atomic_file f;
    assert_int_equal(rw_atomic_open(&f, path), 0);
    fprintf(f.fp, "broken");
    assert_int_equal(rw_atomic_finish(&f, RW_EINTERNAL), RW_EINTERNAL);
    assert_string_equal(slurp(path), "old\n");
    assert_int_equal(rw_test_count_entries(dir), 1);
    assert_int_equal(rw_atomic_open(&f, path), 0);
    fprintf(f.fp, "{}\n");
    assert_int_equal(rw_atomic_finish(&f, 0), 0);
    assert_string_equal(slurp(path), "{}\n");
    assert_int_equal(rw_test_count_entries(dir), 1);
    rw_registry_clear();
    rw_test_rmtree(dir);
}

static void test_atomic_open_missing_dir(void **state)
{
    (void)state;
    rw_atomic_file f;
    assert_int_equal(rw_atomic_open(&f, "/nonexistent-dir-rw/x.csv"), RW_EIO);
    assert_non_null(strstr(rw_error_message(), "/nonexistent-dir-rw/x.csv"));
    assert_null(f.fp);
}

static void test_registry_and_manifest(void **state)
{
    (void)state;
    char dir[256], path[512];
    rw_registry_clear();
    assert_int_equal(rw_test_mkdtemp(dir, sizeof dir), 0);
    snprintf(path, sizeof path, "%s/plots", dir);
    assert_int_equal(rw_mkdir_p(path), 0);
    snprintf(path, sizeof path, "%s/summary.json", dir);
    assert_int_equal(rw_atomic_write(path, "{}\n", 3), 0);
    snprintf(path, sizeof path, "%s/plots/wear.png", dir);
    assert_int_equal(rw_atomic_write(path, "png", 3), 0);
    assert_int_equal(rw_atomic_write(path, "png2", 4), 0); /* rewritten: listed once */
    assert_int_equal(rw_registry_count(), 2);
    rw_run_info info = {.version = "9.9.9", .config_path = "config/x.yaml", .config_hash = 0xabcULL,
                        .start_time = 1781329505.0, .end_time = 1781329565.5, .status = "ok"};
    assert_int_equal(rw_run_manifest_write(dir, &info), 0);
    snprintf(path, sizeof path, "%s/run.json", dir);
    const char *j = slurp(path);
    assert_non_null(j);
    assert_non_null(strstr(j, "\"version\": \"9.9.9\""));
    assert_non_null(strstr(j, "\"config\": \"config/x.yaml\""));
    assert_non_null(strstr(j, "\"config_hash\": \"0000000000000abc\""));
    /* 1781329505 s after the epoch is 2026-06-13 05:45:05 UTC */
    assert_non_null(strstr(j, "\"start_time\": \"2026-06-13T05:45:05Z\""));
    assert_non_null(strstr(j, "\"end_time\": \"2026-06-13T05:46:05Z\""));
    assert_non_null(strstr(j, "\"wall_time_s\": 60.5"));
    assert_non_null(strstr(j, "\"summary.json\""));
    assert_non_null(strstr(j, "\"plots/wear.png\""));
    assert_null(strstr(j, "\"run.json\""));
    rw_registry_clear();
    assert_int_equal(rw_registry_count(), 0);
    rw_test_rmtree(dir);
}

static void test_paths(void **state)
{
    (void)state;
    char out[64];
    rw_path_stem(out, sizeof out, "config/florence_tram.yaml");
    assert_string_equal(out, "florence_tram");
    rw_path_stem(out, sizeof out, "a.b/c");
    assert_string_equal(out, "c");
    rw_path_stem(out, sizeof out, ".hidden");
    assert_string_equal(out, ".hidden");
    assert_int_equal(rw_path_join(out, sizeof out, "out/x", "run.json"), 0);
    assert_string_equal(out, "out/x/run.json");
    assert_int_equal(rw_path_join(out, sizeof out, "out/x/", "a"), 0);
    assert_string_equal(out, "out/x/a");
    assert_int_equal(rw_path_join(out, sizeof out, "out", "/abs"), 0);
    assert_string_equal(out, "/abs");
    char tiny[4];
    assert_int_equal(rw_path_join(tiny, sizeof tiny, "out", "file"), RW_EINPUT);
    char iso[40];
    rw_iso8601(iso, sizeof iso, 0.0);
    assert_string_equal(iso, "1970-01-01T00:00:00Z");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mkdir_p),
        cmocka_unit_test(test_atomic_commit_renames),
        cmocka_unit_test(test_atomic_abort_leaves_nothing),
        cmocka_unit_test(test_atomic_finish),
        cmocka_unit_test(test_atomic_open_missing_dir),
        cmocka_unit_test(test_registry_and_manifest),
        cmocka_unit_test(test_paths),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
