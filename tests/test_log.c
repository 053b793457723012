/* Tests for log levels and the progress report (stderr captured in a file). */
#include "rw_test_support.h"

#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "railwear/log.h"
#include "railwear/progress.h"

static char captured[8192];

/* Run fn with stderr going to a temporary file; its text lands in `captured`. */
static void capture(void (*fn)(void))
{
    char path[] = "/tmp/rwlogXXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    fflush(stderr);
    int saved = dup(STDERR_FILENO);
    dup2(fd, STDERR_FILENO);
    fn();
    fflush(stderr);
    dup2(saved, STDERR_FILENO);
    close(saved);
    lseek(fd, 0, SEEK_SET);
    ssize_t n = read(fd, captured, sizeof captured - 1);
    captured[n > 0 ? n : 0] = '\0';
    close(fd);
    unlink(path);
}

static void log_at_levels(void)
{
    rw_log_set_level(RW_LOG_INFO);
    rw_log_info("info %d", 1);
    rw_log_debug("hidden debug");
    rw_log_warn("careful");
    rw_log_error("broken %s", "thing");
    rw_log_set_level(RW_LOG_DEBUG);
    rw_log_debug("shown debug\n");
    rw_log_set_level(RW_LOG_ERROR);
    rw_log_info("hidden info");
    rw_log_error("still shown");
    rw_log_set_level(RW_LOG_QUIET);
    rw_log_error("hidden error");
    rw_log_set_level(RW_LOG_INFO);
}

static void test_levels(void **state)
{
    (void)state;
    capture(log_at_levels);
    assert_string_equal(captured, "info 1\n"
                                  "railwear: warning: careful\n"
                                  "railwear: error: broken thing\n"
                                  "railwear: debug: shown debug\n"
                                  "railwear: error: still shown\n");
    assert_true(rw_log_enabled(RW_LOG_INFO));
    assert_false(rw_log_enabled(RW_LOG_DEBUG));
}

static void progress_batch(void)
{
    rw_progress p;
    rw_progress_begin_unit(&p, "wheel step 1", 200, "km");
    for (int i = 0; i <= 100; i++)
        rw_progress_update(&p, i); /* well inside the 5 s period: no line */
    p.t_last -= 6;                 /* as if 6 s had passed since the last line */
    p.t_start -= 1000;             /* 100 km in 1000 s: 0.1 km/s; 100 km left: ETA 1000 s */
    rw_progress_update(&p, 100);
    rw_progress_end(&p);
}

/* the caller's remaining time instead of the rate's: 2 h 05 min, whatever the rate says */
static void progress_caller_eta(void)
{
    rw_progress p;
    rw_progress_begin_unit(&p, "campaign", 25, "runs");
    p.t_start -= 100;
    rw_progress_set_eta(&p, 7500.0);
    p.t_last -= 6;
    rw_progress_update(&p, 5); /* the rate alone would say 400 s */
    rw_progress_set_eta(&p, NAN);
    p.t_last -= 6;
    rw_progress_update(&p, 5); /* back to the rate */
    rw_progress_end(&p);
}

static void progress_short(void)
{
    rw_progress p;
    rw_progress_begin(&p, "short", 10);
    rw_progress_update(&p, 10);
    rw_progress_end(&p);
}

static void progress_quiet(void)
{
    rw_progress_set_quiet(1);
    rw_progress p;
    rw_progress_begin(&p, "quiet", 10);
    p.t_last -= 6;
    rw_progress_update(&p, 5);
    rw_progress_end(&p);
    rw_progress_set_quiet(0);
}

static void test_progress_plain_lines(void **state)
{
    (void)state;
    capture(progress_batch);
    /* stderr is a file here, so plain lines, one per period and one at the end */
    assert_non_null(strstr(captured, "wheel step 1: 50.0% (100 of 200 km), 0.1 km/s, ETA 16m40s\n"));
    assert_non_null(strstr(captured, "wheel step 1: 50.0% (100 of 200 km), 0.1 km/s, took 16m40s\n"));
    capture(progress_caller_eta);
    assert_non_null(strstr(captured, "campaign: 20.0% (5 of 25 runs), 0.05 runs/s, ETA 2h05m\n"));
    assert_non_null(strstr(captured, "campaign: 20.0% (5 of 25 runs), 0.05 runs/s, ETA 6m40s\n"));
    capture(progress_short);
    assert_string_equal(captured, ""); /* a job shorter than one period stays silent */
    capture(progress_quiet);
    assert_string_equal(captured, "");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_levels),
        cmocka_unit_test(test_progress_plain_lines),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
