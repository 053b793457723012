/* Tests for the contact-state spool: order and bits kept across the memory block
 * and the file, empty after a drain, errors passed on, nothing left on disk. */
#include "rw_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/spool.h"

/* A state whose every field depends on i (bits that a lost or reordered state changes). */
static rw_contact_state state_of(int i)
{
    rw_contact_state s;
    memset(&s, 0, sizeof s);
    s.wheel = i % 12;
    s.side = i % 2;
    s.point = i % 3;
    s.t = 0.001 * i;
    s.distance = 0.5 * i + 1.0 / 3.0;
    s.ds = 0.5;
    s.N = 1e4 + i * M_PI;
    s.xi = -1e-3 * sin(i);
    s.eta = 1e-3 * cos(i);
    s.phi = 0.1 / (i + 1.0);
    s.temperature = 20.0 + i / 7.0;
    return s;
}

typedef struct {
    rw_contact_state got[256];
    int n;
    int fail_at; /* return an error at this state (-1: never) */
} recorder;

static int record_push(void *ctx, const rw_contact_state *st)
{
    recorder *r = ctx;
    if (r->n == r->fail_at)
        return RW_ERROR(RW_ENUMERIC, "sink refused state %d", r->n);
    if (r->n < 256)
        r->got[r->n] = *st;
    r->n++;
    return 0;
}

/* 23 states through a block of 5: 20 written to the file, 3 in memory; drained in
 * the order pushed and bit for bit; the spool is empty and reusable afterwards;
 * the file never appears in the directory. */
static void test_spool_order_and_bits(void **state)
{
    (void)state;
    char dir[256];
    assert_int_equal(rw_test_mkdtemp(dir, sizeof dir), 0);
    rw_state_spool *sp;
    assert_int_equal(rw_state_spool_new(&sp, 5, dir), 0);
    rw_contact_sink in = rw_state_spool_sink(sp);
    for (int pass = 0; pass < 2; pass++) {
        int n = pass == 0 ? 23 : 4; /* the second pass stays in memory */
        for (int i = 0; i < n; i++) {
            rw_contact_state s = state_of(100 * pass + i);
            assert_int_equal(in.push(in.ctx, &s), 0);
        }
        assert_int_equal(rw_state_spool_count(sp), (size_t)n);
        assert_int_equal(rw_state_spool_on_disk(sp), pass == 0 ? 20u : 0u);
        assert_int_equal(rw_test_count_entries(dir), 0); /* unlinked at creation */
        recorder r = {.n = 0, .fail_at = -1};
        rw_contact_sink out = {record_push, &r};
        assert_int_equal(rw_state_spool_drain(sp, &out), 0);
        assert_int_equal(r.n, n);
        for (int i = 0; i < n; i++) {
            rw_contact_state s = state_of(100 * pass + i);
            assert_memory_equal(&r.got[i], &s, sizeof s);
        }
        assert_int_equal(rw_state_spool_count(sp), 0u);
        /* drained twice: nothing more */
        r.n = 0;
        assert_int_equal(rw_state_spool_drain(sp, &out), 0);
        assert_int_equal(r.n, 0);
    }
    rw_state_spool_free(sp);
    assert_int_equal(rw_test_count_entries(dir), 0);
    rw_test_rmtree(dir);
}

/* An error of the target sink stops the drain at that state, from the file and from memory. */
static void test_spool_sink_error(void **state)
{
    (void)state;
    for (int fail = 2; fail <= 9; fail += 7) { /* state 2 is in the file, 9 in memory */
        rw_state_spool *sp;
        assert_int_equal(rw_state_spool_new(&sp, 4, NULL), 0);
        for (int i = 0; i < 11; i++) {
            rw_contact_state s = state_of(i);
            assert_int_equal(rw_state_spool_push(sp, &s), 0);
        }
        recorder r = {.n = 0, .fail_at = fail};
        rw_contact_sink out = {record_push, &r};
        assert_int_equal(rw_state_spool_drain(sp, &out), RW_ENUMERIC);
        assert_int_equal(r.n, fail);
        assert_non_null(strstr(rw_error_message(), "sink refused"));
        rw_state_spool_free(sp);
    }
}

/* A directory that does not exist: the push that needs the file fails with its name. */
static void test_spool_bad_directory(void **state)
{
    (void)state;
    rw_state_spool *sp;
    assert_int_equal(rw_state_spool_new(&sp, 2, "/nonexistent/railwear-spool"), 0);
    rw_contact_state s = state_of(1);
    assert_int_equal(rw_state_spool_push(sp, &s), 0);
    assert_int_equal(rw_state_spool_push(sp, &s), 0);
    assert_int_equal(rw_state_spool_push(sp, &s), RW_EIO); /* the block is full: needs the file */
    assert_non_null(strstr(rw_error_message(), "/nonexistent/railwear-spool"));
    assert_non_null(strstr(rw_error_message(), "TMPDIR"));
    rw_state_spool_free(sp);
    assert_int_equal(rw_state_spool_new(&sp, 0, NULL), RW_EINTERNAL);
    assert_null(sp);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_spool_order_and_bits),
        cmocka_unit_test(test_spool_sink_error),
        cmocka_unit_test(test_spool_bad_directory),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
