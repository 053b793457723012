/* Tests for the campaign's remaining-time estimate (eta.h) against hand sums: the
 * running step from its own rate and from the finished steps, blended by its done
 * fraction; the wheel-step shape learnt from a rail step that ran all its steps and
 * the level of the running rail step; steps left out; and a campaign whose costs are
 * one level times one shape, where the estimate is exact once a rail step has run. */
#include "rw_test_support.h"

#include <math.h>

#include "railwear/error.h"
#include "railwear/eta.h"

static void test_nothing_known(void **state)
{
    (void)state;
    rw_eta e;
    assert_int_equal(rw_eta_init(&e, 2, 3), 0);
    assert_true(isnan(rw_eta_remaining(&e, 0, 0, 0.0, 0.0)));
    /* half of the first step in 10 s: 10 s more for it, 20 s for each of the 5 others */
    assert_close(rw_eta_remaining(&e, 0, 0, 0.5, 10.0), 10.0 + 5 * 20.0, 0, 1e-12);
    assert_true(isnan(rw_eta_remaining(&e, 2, 0, 0.5, 1.0))); /* no such rail step */
    assert_true(isnan(rw_eta_remaining(&e, 0, 3, 0.5, 1.0))); /* no such wheel step */
    rw_eta_free(&e);
    assert_int_equal(rw_eta_init(&e, 0, 3), RW_EINPUT);
}

static void test_blend(void **state)
{
    (void)state;
    rw_eta e;
    assert_int_equal(rw_eta_init(&e, 2, 2), 0);
    rw_eta_step_done(&e, 0, 0, 10.0);
    /* 1/8 of the second step after 5 s: own rate 40 s, weight 0.5 against the 10 s
       of the finished step: the step costs 25 s, 20 s of it left; then the next rail
       step's two steps at the level of this one, 10 s each (no shape known yet) */
    assert_close(rw_eta_remaining(&e, 0, 1, 0.125, 5.0), 20.0 + 2 * 10.0, 0, 1e-12);
    /* past a quarter the own rate alone: 0.5 after 15 s -> 30 s, 15 s left */
    assert_close(rw_eta_remaining(&e, 0, 1, 0.5, 15.0), 15.0 + 2 * 10.0, 0, 1e-12);
    rw_eta_free(&e);
}

static void test_shape_and_level(void **state)
{
    (void)state;
    rw_eta e;
    assert_int_equal(rw_eta_init(&e, 3, 2), 0);
    rw_eta_step_done(&e, 0, 0, 10.0);
    rw_eta_step_done(&e, 0, 1, 30.0); /* shape 0.5, 1.5 of the mean 20 s */
    /* the second rail step before any of its steps: level 20 s, steps 10 and 30 s */
    assert_close(rw_eta_remaining(&e, 1, 0, 0.0, 0.0), 10.0 + 30.0 + 40.0, 0, 1e-12);
    rw_eta_step_done(&e, 1, 0, 20.0); /* its first step at 2x: level 40 s */
    assert_close(rw_eta_remaining(&e, 1, 1, 0.0, 0.0), 60.0 + 20.0 + 60.0, 0, 1e-12);
    rw_eta_free(&e);
}

static void test_left_out(void **state)
{
    (void)state;
    rw_eta e;
    assert_int_equal(rw_eta_init(&e, 2, 3), 0);
    /* the first rail step ends after one step of 10 s (campaign.until_mileage) */
    rw_eta_skip(&e, 0, 2);
    rw_eta_step_done(&e, 0, 0, 10.0);
    assert_close(rw_eta_remaining(&e, 1, 0, 0.0, 0.0), 30.0, 0, 1e-12);
    /* a resume after the first step of the second rail step */
    rw_eta_skip(&e, 1, 1);
    assert_close(rw_eta_remaining(&e, 1, 1, 0.0, 0.0), 20.0, 0, 1e-12);
    rw_eta_skip(&e, 1, 99);
    rw_eta_step_done(&e, 1, 2, 5.0); /* nothing left: ignored */
    assert_close(rw_eta_remaining(&e, 1, 2, 0.5, 5.0), 0.0, 0, 1e-12);
    rw_eta_free(&e);
}

/* Wheel step w costs 11 s times 0.5, 1.2, 1.0, 1.3 on every rail step, run at a
 * constant rate: from the second rail step on the estimate is the true remaining time
 * at every instant. */
static void test_level_times_shape(void **state)
{
    (void)state;
    enum { R = 4, W = 4 };
    const double shape[W] = {0.5, 1.2, 1.0, 1.3};
    double total = 0;
    for (int w = 0; w < W; w++)
        total += R * 11.0 * shape[w];
    rw_eta e;
    assert_int_equal(rw_eta_init(&e, R, W), 0);
    double spent = 0;
    int checked = 0;
    for (int r = 0; r < R; r++)
        for (int w = 0; w < W; w++) {
            double cost = 11.0 * shape[w];
            for (int q = 1; q < 8; q++) {
                double f = q / 8.0, el = f * cost;
                double est = rw_eta_remaining(&e, r, w, f, el), truth = total - spent - el;
                if (r >= 1) {
                    assert_close(est, truth, 1e-9, 1e-9);
                    checked++;
                } else if (w == 0) {
                    assert_false(fabs(est - truth) < 1e-3 * total); /* no shape yet: not exact */
                }
            }
            rw_eta_step_done(&e, r, w, cost);
            spent += cost;
        }
    assert_int_equal(checked, 7 * W * (R - 1));
    rw_eta_free(&e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nothing_known),
        cmocka_unit_test(test_blend),
        cmocka_unit_test(test_shape_and_level),
        cmocka_unit_test(test_left_out),
        cmocka_unit_test(test_level_times_shape),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
