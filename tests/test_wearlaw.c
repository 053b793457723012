/* Tests for the wear laws: USFD branches and the c3 note, unit conversion, the
 * hardness-ratio / temperature factors of 000 worked by hand, Archard, the table. */
#include "rw_test_support.h"

#include <math.h>
#include <string.h>

#include "railwear/config.h"
#include "railwear/error.h"
#include "railwear/wearlaw.h"

static void test_usfd_branches(void **state)
{
    (void)state;
    rw_wearlaw_usfd u = RW_WEARLAW_USFD_INIT;
    /* mild: 5.3 * 5 = 26.5 */
    assert_close(rw_wearlaw_usfd_kw(&u, 5.0), 26.5, 1e-12, 0);
    /* just below t1: 5.3 * 10.39 = 55.067; at t1 the plateau 55.1 */
    assert_close(rw_wearlaw_usfd_kw(&u, 10.39), 55.067, 1e-12, 0);
    assert_close(rw_wearlaw_usfd_kw(&u, 10.4), 55.1, 1e-12, 0);
    assert_close(rw_wearlaw_usfd_kw(&u, 50.0), 55.1, 1e-12, 0);
    assert_close(rw_wearlaw_usfd_kw(&u, 77.2), 55.1, 1e-12, 0);
    /* catastrophic, default c3 = 4723: 61.9 * 100 - 4723 = 1467 */
    assert_close(rw_wearlaw_usfd_kw(&u, 100.0), 1467.0, 1e-12, 0);
    /* the c3 note (PHYSICS §6): just above 77.2 the continuous constant gives
     * 61.9 * 77.2 - 4723 = 4778.68 - 4723 = 55.68, within 0.6 of the plateau 55.1,
     * while the printed 4778.7 gives 4778.68 - 4778.7 = -0.02 (a drop to ~0). */
    assert_close(rw_wearlaw_usfd_kw(&u, 77.2 + 1e-9), 55.68, 0, 1e-6);
    rw_wearlaw_usfd printed = u;
    printed.c3 = 4778.7;
    assert_close(rw_wearlaw_usfd_kw(&printed, 77.2 + 1e-9), -0.02, 0, 1e-6);
    assert_close(rw_wearlaw_usfd_kw(&printed, 100.0), 1411.3, 1e-12, 0);
}

static void test_unit_conversion(void **state)
{
    (void)state;
    /* |p_t| = 300 MPa, |s| = 0.02 m/s, V = 10 m/s: I_w = 3e8 * 0.02 / 10 = 6e5 Pa = 0.6 N/mm^2 */
    assert_close(rw_wearlaw_index(3e8, 0.02, 10.0), 0.6, 1e-14, 0);
    /* K_w = 55.1 ug/(m mm^2), rho = 7850 kg/m^3 = 7850 ug/mm^3:
     * 55.1 / 7850 = 7.0191e-3 mm^3/(m mm^2) = 7.0191e-3 mm/m = 7.0191e-6 m/m */
    assert_close(rw_wearlaw_kw_to_rate(55.1, 7850.0), 7.019108e-6, 1e-6, 0);
}

static void test_usfd_kernel(void **state)
{
    (void)state;
    rw_wearlaw_params p;
    rw_wearlaw_params_default(&p);
    rw_wearlaw_eval e;
    assert_int_equal(rw_wearlaw_eval_init(&e, &p, 7850.0, 0.96, 20.0), 0);
    /* cell 0: p_t = (3e8, 0) Pa, s = (0, 0.02) m/s (direction does not matter), V = 10:
     *   I_w = 0.6 -> K_w = 5.3 * 0.6 = 3.18 -> 3.18e-3 / 7850 = 4.05096e-7 m/m
     * cell 1: stick (s = 0) -> 0
     * cell 2: p_t = (3e8, 4e8) -> 5e8 Pa, s = (0.3, 0.4) -> 0.5 m/s, V = 10: I_w = 25
     *   -> plateau 55.1 -> 7.019108e-6 */
    double pn[3] = {1e9, 1e9, 1e9}, px[3] = {3e8, 3e8, 3e8}, py[3] = {0, 0, 4e8};
    double sx[3] = {0, 0, 0.3}, sy[3] = {0.02, 0, 0.4}, out[3];
    rw_wearlaw_rates(&e, 3, pn, px, py, sx, sy, 10.0, out);
    assert_close(out[0], 4.050955e-7, 1e-6, 0);
    assert_close(out[1], 0.0, 0, 0);
    assert_close(out[2], 7.019108e-6, 1e-6, 0);
}

static void test_hr_factors_by_hand(void **state)
{
    (void)state;
    rw_wearlaw_hrtemp w = RW_WEARLAW_HRTEMP_WHEEL_INIT, r = RW_WEARLAW_HRTEMP_RAIL_INIT;
    /* Hr = 0.96 (ER9 289 HB / U71Mn 278 HB, 000 Table 1: 278/289 = 0.962 -> 0.96)
     * wheel: f_w = 4.6185 (1 - 3.5597 e^{-1.6554*0.96}) = 4.6185 (1 - 3.5597 * 0.204092)
     *            = 4.6185 * 0.273505 = 1.263129
     * rail:  f_r = 14.3282 e^{-2.891*0.96} = 14.3282 * 0.0623271 = 0.893034 */
    assert_close(rw_wearlaw_hr_factor(&w, 0.96), 1.263129, 2e-6, 0);
    assert_close(rw_wearlaw_hr_factor(&r, 0.96), 0.893034, 2e-6, 0);
    /* Hr = 0.93 (000 §4 metro, R260Mn/B6T): f_w = 1.092288, f_r = 0.973945 */
    assert_close(rw_wearlaw_hr_factor(&w, 0.93), 1.092288, 2e-6, 0);
    assert_close(rw_wearlaw_hr_factor(&r, 0.93), 0.973945, 2e-6, 0);
    /* m(Hr): wheel 0.4671*0.96 - 0.5302 = -0.081784; rail 0.4015*0.96 - 0.4613 = -0.07586;
     * above 1.2 the constants 0.0303 / 0.0217 */
    assert_close(rw_wearlaw_hr_m(&w, 0.96), -0.081784, 1e-9, 0);
    assert_close(rw_wearlaw_hr_m(&r, 0.96), -0.07586, 1e-9, 0);
    assert_close(rw_wearlaw_hr_m(&w, 1.3), 0.0303, 1e-12, 0);
    assert_close(rw_wearlaw_hr_m(&r, 1.3), 0.0217, 1e-12, 0);
}

static void test_temperature_factor_by_hand(void **state)
{
    (void)state;
    rw_wearlaw_hrtemp w = RW_WEARLAW_HRTEMP_WHEEL_INIT, r = RW_WEARLAW_HRTEMP_RAIL_INIT;
    /* f(T = 20) = 1 at any Hr (reference temperature) */
    assert_close(rw_wearlaw_temp_factor(&w, 0.96, 20.0), 1.0, 1e-14, 0);
    assert_close(rw_wearlaw_temp_factor(&r, 1.3, 20.0), 1.0, 1e-14, 0);
    /* wheel, Hr 0.96, T = -40: f_w K1_0 = 1.263129 * 5.1135 = 6.459010;
     * m (T - 20) = -0.081784 * -60 = 4.90704; f(T) = (6.459010 + 4.90704) / 6.459010 = 1.759720
     * (colder -> more wear for Hr < 1, 000 §3.2) */
    assert_close(rw_wearlaw_temp_factor(&w, 0.96, -40.0), 1.759720, 2e-6, 0);
    /* rail, Hr 0.96, T = 0: f_r K1_0 = 0.893034 * 1.8111 = 1.617374;
     * m (T - 20) = -0.07586 * -20 = 1.5172; f(T) = 3.134574 / 1.617374 = 1.938064 */
    assert_close(rw_wearlaw_temp_factor(&r, 0.96, 0.0), 1.938064, 2e-6, 0);
    /* wheel, Hr 1.3, T = 0: f_w = 2.707310, f_w K1_0 = 13.843830; m (T - 20) = 0.0303 * -20 = -0.606;
     * f(T) = 13.23783 / 13.84383 = 0.956226 */
    assert_close(rw_wearlaw_temp_factor(&w, 1.3, 0.0), 0.956226, 2e-6, 0);
    /* rail, Hr 1.3, T = -40: f_r K1_0 = 0.334182 * 1.8111 = 0.605238; m (T-20) = 0.0217 * -60 = -1.302
     * -> (0.605238 - 1.302) / 0.605238 = -1.15 < 0: floored at 0 (the fit leaves its range) */
    assert_close(rw_wearlaw_temp_factor(&r, 1.3, -40.0), 0.0, 0, 0);
}

static void test_hrtemp_kernel_and_saturation(void **state)
{
    (void)state;
    rw_wearlaw_params p;
    rw_wearlaw_params_default(&p);
    p.law = RW_WEARLAW_USFD_HR_TEMP;
    rw_wearlaw_eval e;
    assert_int_equal(rw_wearlaw_eval_init(&e, &p, 7850.0, 0.96, -40.0), 0);
    /* K = f_w f(T) K1_0 I_w = 1.263129 * 1.759720 * 5.1135 * I_w = 11.36605 * I_w;
     * I_w = 10 -> 113.6605 ug/(m mm^2); I_w = 40 > i_sat 25 -> 11.36605 * 25 = 284.1512 */
    assert_close(rw_wearlaw_hrtemp_kw(&p.hr_temp, 0.96, -40.0, 10.0), 113.6605, 2e-6, 0);
    assert_close(rw_wearlaw_hrtemp_kw(&p.hr_temp, 0.96, -40.0, 40.0), 284.1512, 2e-6, 0);
    /* kernel: p_t 1e8 Pa, s 1 m/s, V 10 m/s -> I_w = 10 N/mm^2 -> 113.6605e-3 / 7850 m/m */
    double pn = 1e9, px = 1e8, py = 0, sx = 1.0, sy = 0, out;
    rw_wearlaw_rates(&e, 1, &pn, &px, &py, &sx, &sy, 10.0, &out);
    assert_close(out, 113.6605e-3 / 7850.0, 2e-6, 0);
    /* a bad hardness ratio is refused */
    assert_int_equal(rw_wearlaw_eval_init(&e, &p, 7850.0, 0.0, 20.0), RW_EINPUT);
}

/* Wheel and rail rates in one pass: by hand for the shared USFD curve (the rail's
 * density scales the same K_w), and equal to two single-body evaluations bit for bit
 * on every branch, with different coefficients and with another law on one body; the
 * 000 law (wheel and rail forms) and Archard shared where their curve is one. */
static void test_rates_pair(void **state)
{
    (void)state;
    rw_wearlaw_params pw, pr;
    rw_wearlaw_params_default(&pw);
    rw_wearlaw_params_default(&pr);
    enum { N = 7 };
    /* I_w = 0.6 (mild), 0 (stick), 25 (plateau), 100 (catastrophic), 10.4 (t1), 77.2 (t2),
       then a cell with traction but no slip */
    double pn[N] = {1e9, 1e9, 1e9, 1e9, 1e9, 1e9, 1e9};
    double px[N] = {3e8, 3e8, 3e8, 1e9, 1.04e8, 7.72e8, 2e8}, py[N] = {0, 0, 4e8, 0, 0, 0, 0};
    double sx[N] = {0, 0, 0.3, 1.0, 1.0, 1.0, 0}, sy[N] = {0.02, 0, 0.4, 0, 0, 0, 0};
    double w2[N], r2[N], w1[N], r1[N];
    static const rw_wearlaw_hrtemp hr_rail = RW_WEARLAW_HRTEMP_RAIL_INIT;
    /* variant: shared curve expected?  0 USFD equal, 1 USFD other c3, 2 USFD / 000 law,
       3 the 000 law wheel and rail forms (different f(Hr) f(T), one I_sat), 4 the same
       with another I_sat, 5 Archard with other k and H on the rail */
    static const int shared[6] = {1, 0, 0, 1, 0, 1};
    for (int variant = 0; variant < 6; variant++) {
        if (variant == 1)
            pr.usfd.c3 = 4778.7; /* another curve for the rail: two evaluations */
        if (variant == 2)
            pr.law = RW_WEARLAW_USFD_HR_TEMP;
        if (variant == 3) {
            pw.law = RW_WEARLAW_USFD_HR_TEMP;
            pr.hr_temp = hr_rail;
        }
        if (variant == 4)
            pr.hr_temp.i_sat = 30.0;
        if (variant == 5) {
            pw.law = pr.law = RW_WEARLAW_ARCHARD;
            pr.archard.k = 3e-3;
            pr.archard.hardness = 2 * pw.archard.hardness;
        }
        rw_wearlaw_eval ew, er;
        assert_int_equal(rw_wearlaw_eval_init(&ew, &pw, 7850.0, 0.96, 20.0), 0);
        assert_int_equal(rw_wearlaw_eval_init(&er, &pr, 7800.0, 0.96, variant >= 3 ? 45.0 : 20.0), 0);
        int same = ew.law == er.law && rw_wearlaw_get(ew.law)->same_curve(&ew, &er);
        assert_int_equal(same, shared[variant]);
        if (variant == 3)
            assert_true(fabs(er.kmild * er.rate_scale / (ew.kmild * ew.rate_scale) - 1) > 0.01); /* scales differ */
        rw_wearlaw_rates_pair(&ew, &er, N, pn, px, py, sx, sy, 10.0, w2, r2);
        rw_wearlaw_rates(&ew, N, pn, px, py, sx, sy, 10.0, w1);
        rw_wearlaw_rates(&er, N, pn, px, py, sx, sy, 10.0, r1);
        assert_memory_equal(w2, w1, sizeof w1);
        assert_memory_equal(r2, r1, sizeof r1);
    }
    /* Archard by hand, cell 3: p_n 1e9 Pa, |s| 1 m/s, V 10 m/s: wheel 1e-3 * 1e9 * 0.1 / 2943e6,
       rail 3e-3 * 1e9 * 0.1 / 5886e6 m/m */
    assert_close(w2[3], 1e-3 * 1e8 / 2943e6, 1e-12, 0);
    assert_close(r2[3], 3e-3 * 1e8 / 5886e6, 1e-12, 0);
    /* the shared curve by hand: cell 3, I_w = 1e9 * 1 / 10 Pa = 100 N/mm^2 -> 61.9 * 100 - 4723
       = 1467 ug/(m mm^2) -> 1.467 / 7850 (wheel) and 1.467 / 7800 (rail) m/m */
    rw_wearlaw_params_default(&pw);
    rw_wearlaw_params_default(&pr);
    rw_wearlaw_eval ew, er;
    assert_int_equal(rw_wearlaw_eval_init(&ew, &pw, 7850.0, 0.96, 20.0), 0);
    assert_int_equal(rw_wearlaw_eval_init(&er, &pr, 7800.0, 0.96, 20.0), 0);
    rw_wearlaw_rates_pair(&ew, &er, N, pn, px, py, sx, sy, 10.0, w2, r2);
    assert_close(w2[3], 1.467 / 7850.0, 1e-12, 0);
    assert_close(r2[3], 1.467 / 7800.0, 1e-12, 0);
    assert_close(w2[1], 0.0, 0, 0);
    assert_close(r2[6], 0.0, 0, 0);
}

/* The cell loop (two cells per SSE2 step, a scalar remainder) against the scalar
 * curve rw_wearlaw_usfd_kw cell by cell, bit for bit: 1001 cells (odd: the remainder
 * runs) over stick, mild, both thresholds, plateau and catastrophic I_w, and a
 * curve whose catastrophic branch dips below zero (printed c3). */
static void test_usfd_cells_match_curve(void **state)
{
    (void)state;
    enum { N = 1001 };
    static double pn[N], px[N], py[N], sx[N], sy[N], out[N];
    const double V = 8.0, c = 1e-6 / V;
    for (int i = 0; i < N; i++) {
        double u = (double)i / (N - 1);
        pn[i] = 1e9;
        px[i] = 1e9 * u;
        py[i] = 3e8 * (1.0 - u);
        sx[i] = i % 7 == 0 ? 0.0 : 0.9 * u * u; /* every 7th cell sticks */
        sy[i] = i % 7 == 0 ? 0.0 : 0.1 * u;
    }
    px[500] = 10.4e6 * V, py[500] = 0, sx[500] = 1.0, sy[500] = 0; /* I_w = t1 exactly */
    px[501] = 77.2e6 * V, py[501] = 0, sx[501] = 1.0, sy[501] = 0; /* I_w = t2 exactly */
    for (int variant = 0; variant < 2; variant++) {
        rw_wearlaw_params p;
        rw_wearlaw_params_default(&p);
        if (variant == 1)
            p.usfd.c3 = 4778.7;
        rw_wearlaw_eval e;
        assert_int_equal(rw_wearlaw_eval_init(&e, &p, 7850.0, 1.0, 20.0), 0);
        rw_wearlaw_rates(&e, N, pn, px, py, sx, sy, V, out);
        int branches[4] = {0, 0, 0, 0};
        for (int i = 0; i < N; i++) {
            double iw = sqrt(px[i] * px[i] + py[i] * py[i]) * sqrt(sx[i] * sx[i] + sy[i] * sy[i]) * c;
            double kw = rw_wearlaw_usfd_kw(&p.usfd, iw);
            double want = iw > 0.0 && kw > 0.0 ? kw * e.rate_scale : 0.0;
            assert_memory_equal(&out[i], &want, sizeof want);
            branches[iw <= 0 ? 0 : iw < p.usfd.t1 ? 1 : iw <= p.usfd.t2 ? 2 : 3]++;
        }
        for (int b = 0; b < 4; b++)
            assert_true(branches[b] > 10);
    }
}

static void test_archard_by_hand(void **state)
{
    (void)state;
    rw_wearlaw_archard a = RW_WEARLAW_ARCHARD_INIT;
    /* 003: k = 1e-3, H = 2943 MPa.  p_n = 1000 MPa, |s| = 0.05 m/s, V = 50 m/s:
     * per metre rolled the cell slides |s|/V = 1e-3 m, dz = 1e-3 * 1e9 * 1e-3 / 2943e6 = 3.39789e-7 m */
    assert_close(rw_wearlaw_archard_rate(&a, 1e9, 0.05, 50.0), 3.397893e-7, 1e-6, 0);
    rw_wearlaw_params p;
    rw_wearlaw_params_default(&p);
    p.law = RW_WEARLAW_ARCHARD;
    rw_wearlaw_eval e;
    assert_int_equal(rw_wearlaw_eval_init(&e, &p, 7850.0, 1.0, 20.0), 0);
    double pn = 1e9, px = 0, py = 0, sx = 0.03, sy = -0.04, out;
    rw_wearlaw_rates(&e, 1, &pn, &px, &py, &sx, &sy, 50.0, &out);
    assert_close(out, 3.397893e-7, 1e-6, 0);
}

static void test_table_and_schema(void **state)
{
    (void)state;
    assert_int_equal(rw_wearlaw_find("usfd"), RW_WEARLAW_USFD);
    assert_int_equal(rw_wearlaw_find("usfd_hr_temp"), RW_WEARLAW_USFD_HR_TEMP);
    assert_int_equal(rw_wearlaw_find("archard"), RW_WEARLAW_ARCHARD);
    assert_int_equal(rw_wearlaw_find("nope"), -1);
    assert_null(rw_wearlaw_get(7));
    for (int i = 0; i < RW_WEARLAW_COUNT; i++)
        assert_string_equal(rw_wearlaw_get(i)->name, rw_wearlaw_names[i]);
    rw_wearlaw_params p;
    assert_int_equal(rw_cfg_load_string(&rw_wearlaw_schema,
                                        "law: archard\narchard: {k: 2e-3, hardness: 3000}\n",
                                        "t.yaml", ".", NULL, 0, &p), 0);
    assert_int_equal(p.law, RW_WEARLAW_ARCHARD);
    assert_close(p.archard.k, 2e-3, 1e-15, 0);
    assert_close(p.archard.hardness, 3000e6, 1e-15, 0);
    assert_close(p.usfd.c3, 4723.0, 0, 0); /* the continuous default */
    rw_cfg_free(&rw_wearlaw_schema, &p);
    assert_int_equal(rw_cfg_load_string(&rw_wearlaw_schema, "law: tgamma\n", "t.yaml", ".", NULL, 0, &p),
                     RW_EINPUT);
}

static void test_temperature_schedule(void **state)
{
    (void)state;
    rw_temperature_schedule s;
    assert_int_equal(rw_cfg_load_string(&rw_temperature_schedule_schema,
                                        "by: mileage\nat: [0, 10448, 30359]\ntemperature: [28, 22, 12]\n",
                                        "t.yaml", ".", NULL, 0, &s), 0);
    assert_close(rw_temperature_schedule_at(&s, 5000, 20), 28, 0, 0);
    assert_close(rw_temperature_schedule_at(&s, 10448, 20), 22, 0, 0);
    assert_close(rw_temperature_schedule_at(&s, 1e6, 20), 12, 0, 0);
    rw_cfg_free(&rw_temperature_schedule_schema, &s);
    assert_int_equal(rw_cfg_load_string(&rw_temperature_schedule_schema, "at: [0, 1]\ntemperature: [3]\n",
                                        "t.yaml", ".", NULL, 0, &s),
                     RW_EINPUT);
    rw_temperature_schedule empty = {0};
    assert_close(rw_temperature_schedule_at(&empty, 3, 17), 17, 0, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_usfd_branches),
        cmocka_unit_test(test_unit_conversion),
        cmocka_unit_test(test_usfd_kernel),
        cmocka_unit_test(test_hr_factors_by_hand),
        cmocka_unit_test(test_temperature_factor_by_hand),
        cmocka_unit_test(test_hrtemp_kernel_and_saturation),
        cmocka_unit_test(test_rates_pair),
        cmocka_unit_test(test_usfd_cells_match_curve),
        cmocka_unit_test(test_archard_by_hand),
        cmocka_unit_test(test_table_and_schema),
        cmocka_unit_test(test_temperature_schedule),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
