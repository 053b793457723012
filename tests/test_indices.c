/* railwear — tests of the performance indices and the re-profiling forecast. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rw_test_support.h"

#include "railwear/dynamics.h"
#include "railwear/error.h"
#include "railwear/hertz.h"
#include "railwear/indices.h"
#include "railwear/kalker.h"
#include "railwear/profile.h"
#include "railwear/vehicle.h"
#include "railwear/wrgeom.h"

#define G_ACC 9.80665

/* ---- linear critical speed of a single suspended wheelset ---------------------------- */

/* Wickens' suspended wheelset (A. H. Wickens 1965; Knothe & Boehm, Veh. Syst. Dyn.
 * 31 (1999) 5-6 "History of stability of railway and road vehicles"; Iwnicki (ed.),
 * Handbook of Railway Vehicle Dynamics, ch. "Wheelset dynamics"), lateral spring ky
 * and yaw spring kp to a frame moving straight, linear creep f11 = f22 = f,
 * no spin, gravity or gyroscopic terms:
 *   m y'' + (2 f / V) y' + ky y - 2 f psi = 0
 *   I psi'' + (2 f b^2 / V) psi' + kp psi + (2 f b lambda / r0) y = 0.
 * With a = 2 f22, c = 2 f11 b^2, eps = lambda / (b r0), u = 1/V the characteristic
 * quartic is  m I s^4 + u P s^3 + (Q + a c u^2) s^2 + u R s + S  with
 *   P = m c + I a, Q = m kp + I ky, R = a kp + c ky, S = ky kp + a c eps.
 * Hurwitz (a3 a2 a1 = a1^2 a4 + a3^2 a0) gives the critical speed and frequency
 *   Vc^2 = P R a c / (m I R^2 + P^2 S - P Q R),   omega_c^2 = R / P.
 * For m 1500 kg, I 700 kg m^2, ky 1 MN/m, kp 5 MN m/rad, f 10 MN, b 0.75 m,
 * r0 0.46 m, lambda 0.1:  a = 2e7, c = 1.125e7, eps = 0.289855,
 * P = 3.0875e10, Q = 8.2e9, R = 1.1125e14, S = 6.5217e13 + 5e12 = 7.0217e13,
 * Vc = 122.187 m/s, fc = sqrt(R/P)/(2 pi) = 9.5536 Hz. */
static rw_lin_model wickens_model(void)
{
    rw_lin_model m;
    memset(&m, 0, sizeof m);
    m.nws = 1;
    m.m_ws = 1500;
    m.I_ws = 700;
    m.ky1 = 1e6;
    m.kpsi1 = 5e6;
    m.f11 = m.f22 = 1e7;
    m.b = 0.75;
    m.r0 = 0.46;
    m.lambda = 0.1;
    return m;
}

static void wickens_analytic(const rw_lin_model *m, double *Vc, double *fc)
{
    double a = 2 * m->f22, c = 2 * m->f11 * m->b * m->b, eps = m->lambda / (m->b * m->r0);
    double P = m->m_ws * c + m->I_ws * a, Q = m->m_ws * m->kpsi1 + m->I_ws * m->ky1;
    double R = a * m->kpsi1 + c * m->ky1, S = m->ky1 * m->kpsi1 + a * c * eps;
    *Vc = sqrt(P * R * a * c / (m->m_ws * m->I_ws * R * R + P * P * S - P * Q * R));
    *fc = sqrt(R / P) / (2 * M_PI);
}

static void test_linear_wickens(void **state)
{
    (void)state;
    rw_lin_model m = wickens_model();
    double Vc, fc, V, f;
    wickens_analytic(&m, &Vc, &fc);
    assert_close(Vc, 122.187, 1e-4, 0); /* the hand evaluation in the comment */
    assert_close(fc, 9.5536, 1e-4, 0);
    assert_int_equal(rw_lin_critical_speed(&V, &f, &m, 5, 500, 1e-4), 0);
    printf("# linear Wickens: V %.5f m/s (analytic %.5f), f %.5f Hz (analytic %.5f)\n", V, Vc, f,
           fc);
    assert_close(V, Vc, 1e-5, 0);
    assert_close(f, fc, 1e-5, 0);
    /* a second parameter set: stiffer yaw, higher conicity */
    m.kpsi1 = 1e7; /* -> Vc = 102.20 m/s, fc = 13.165 Hz by the same formula */
    m.lambda = 0.3;
    wickens_analytic(&m, &Vc, &fc);
    assert_close(Vc, 102.2016, 1e-5, 0);
    assert_int_equal(rw_lin_critical_speed(&V, &f, &m, 5, 500, 1e-4), 0);
    assert_close(V, Vc, 1e-5, 0);
    assert_close(f, fc, 1e-5, 0);
    /* unsuspended free wheelset: kinematically unstable at every speed (Klingel) */
    m.ky1 = m.kpsi1 = 0;
    assert_int_equal(rw_lin_critical_speed(&V, &f, &m, 5, 500, 1e-4), 1);
    assert_close(V, 5, 0, 0);
}

static void test_linear_bogie_runs(void **state)
{
    (void)state;
    /* a two-axle bogie: the stability limit exists and rises with the primary yaw stiffness */
    rw_lin_model m = wickens_model();
    double V1, V2;
    m.nws = 2;
    m.a = 1.25;
    m.kpsi1 = 0;
    m.ky1 = 5e6;
    m.m_frame = 2500;
    m.I_frame = 2000;
    m.ky2 = 3e5;
    m.kpsi2 = 2e5;
    m.cy2 = 3e4;
    m.cpsi2 = 1e5;
    m.kpsi1 = 2e6;
    assert_int_equal(rw_lin_nstates(&m), 12);
    assert_int_equal(rw_lin_critical_speed(&V1, NULL, &m, 5, 800, 1e-3), 0);
    m.kpsi1 = 8e6;
    assert_int_equal(rw_lin_critical_speed(&V2, NULL, &m, 5, 800, 1e-3), 0);
    printf("# linear bogie: V %.2f m/s (kpsi 2 MN m/rad), %.2f m/s (8 MN m/rad)\n", V1, V2);
    assert_true(V2 > V1);
}

/* ---- Sperling ---------------------------------------------------------------------- */

/* a(t) = A sin(2 pi f0 t), A = 0.1 m/s^2 = 10 cm/s^2, f0 = 2 Hz, dt = 0.01 s, n = 1000
 * (20 whole periods: the line falls on bin 20, amplitude A).  By hand:
 * f^2 = 4: numerator 1.911*4 + (0.25*4)^2 = 8.644; 1 - 0.277*4 = -0.108,
 * 1.563*2 - 0.0368*8 = 2.8316; denominator 0.011664 + 8.01796 = 8.02963;
 * B_v = 0.588 sqrt(1.0765139) = 0.588 * 1.0375518 = 0.610080, B_l = 1.25 B_v = 0.762601;
 * W_z = ((10 * 0.762601)^2)^0.15 = 7.62601^0.3 = exp(0.3 * 2.031563) = 1.83945 (lateral),
 * vertical 6.10080^0.3 = exp(0.3 * 1.808420) = 1.72035. */
static void test_sperling_sine(void **state)
{
    (void)state;
    const size_t n = 1000;
    double *a = malloc(n * sizeof *a), wz;
    assert_non_null(a);
    for (size_t i = 0; i < n; ++i)
        a[i] = 0.3 + 0.1 * sin(2 * M_PI * 2.0 * 0.01 * (double)i); /* offset is removed */
    assert_close(rw_indices_sperling_weight(2.0, 0), 0.610080, 2e-6, 0);
    assert_close(rw_indices_sperling_weight(2.0, 1), 0.762601, 2e-6, 0);
    assert_int_equal(rw_indices_sperling(&wz, a, n, 0.01, 1, 0, 0), 0);
    printf("# Sperling lateral %.6f (hand 1.83945)\n", wz);
    assert_close(wz, 1.83945, 2e-5, 0);
    assert_int_equal(rw_indices_sperling(&wz, a, n, 0.01, 0, 0, 0), 0);
    assert_close(wz, 1.72035, 2e-5, 0);
    /* the band excludes the line: nothing left */
    assert_int_equal(rw_indices_sperling(&wz, a, n, 0.01, 1, 3, 30), 0);
    assert_true(wz < 1e-3);
    /* odd length, line on a bin: 999 samples at dt = 0.01 -> bin spacing 1/9.99 Hz,
     * f0 = 20/9.99 Hz sits on bin 20 */
    for (size_t i = 0; i < 999; ++i)
        a[i] = 0.1 * sin(2 * M_PI * 20.0 / 999.0 * (double)i);
    assert_int_equal(rw_indices_sperling(&wz, a, 999, 0.01, 1, 0, 0), 0);
    assert_close(wz, pow(10 * rw_indices_sperling_weight(20.0 / 9.99, 1), 0.3), 1e-6, 0);
    assert_int_equal(rw_indices_sperling(&wz, a, 2, 0.01, 1, 0, 0), RW_EINPUT);
    /* from a velocity record v = -A/w cos(w t): central differences give A sin(w t) to
     * O((w dt)^2) = 1.6e-3 relative, W_z to 0.3 * that */
    double *vel = malloc(n * sizeof *vel), w0 = 2 * M_PI * 2.0;
    assert_non_null(vel);
    for (size_t i = 0; i < n; ++i)
        vel[i] = -0.1 / w0 * cos(w0 * 0.01 * (double)i);
    assert_int_equal(rw_indices_differentiate(a, vel, n, 0.01), 0);
    assert_int_equal(rw_indices_sperling(&wz, a, n, 0.01, 1, 0, 0), 0);
    assert_close(wz, 1.83945, 2e-3, 0);
    free(vel);
    free(a);
}

/* ---- Nadal, wear number, Y/Q ------------------------------------------------------- */

static void test_nadal(void **state)
{
    (void)state;
    /* 45 deg, mu 0: tan = 1 -> 1 */
    assert_close(rw_indices_nadal(M_PI / 4, 0.0), 1.0, 1e-12, 0);
    /* 70 deg, mu 0.3: (2.747477 - 0.3) / (1 + 0.3 * 2.747477) = 2.447477 / 1.824243 = 1.341640 */
    assert_close(rw_indices_nadal(70 * M_PI / 180, 0.3), 1.341640, 1e-6, 0);
    /* 60 deg, mu 0.5: (1.732051 - 0.5) / (1 + 0.866025) = 0.660254 */
    assert_close(rw_indices_nadal(M_PI / 3, 0.5), 0.660254, 1e-6, 0);
    /* tan(delta) = mu: no margin at all */
    assert_close(rw_indices_nadal(atan(0.4), 0.4), 0.0, 0, 1e-12);
}

static rw_contact_state mk(int wheel, double t, double s, double delta, double N, double Fx,
                           double Fy, double xi, double eta)
{
    rw_contact_state c;
    memset(&c, 0, sizeof c);
    c.wheel = wheel;
    c.t = t;
    c.distance = s;
    c.ds = 0.5;
    c.contact_angle = delta;
    c.N = N;
    c.Fx = Fx;
    c.Fy = Fy;
    c.xi = xi;
    c.eta = eta;
    c.mu = 0.4;
    return c;
}

static void test_wear_number_and_yq(void **state)
{
    (void)state;
    rw_contact_state st[5];
    /* wheel 0, sample 1: tread (delta 0) + flange (60 deg); sample 2 at s = 0.5: tread only */
    st[0] = mk(0, 0.0, 0.0, 0.0, 50e3, -3e3, -2e3, 1e-3, -2e-3);
    st[1] = mk(0, 0.0, 0.0, M_PI / 3, 20e3, 1e3, 1e3, -4e-3, 5e-3);
    st[2] = mk(1, 0.0, 0.0, 0.02, 50e3, 2e3, 0.0, -1e-3, 0.0);
    st[3] = mk(0, 0.01, 0.5, 0.0, 60e3, -1e3, 0.0, 2e-3, 0.0);
    st[4] = mk(1, 0.01, 0.5, 0.02, 40e3, 2e3, 0.0, -1e-3, 0.0);
    /* eq. 19 by hand: |-3e3*1e-3| + |-2e3*-2e-3| + |1e3*-4e-3| + |1e3*5e-3| = 3 + 4 + 4 + 5 = 16 N */
    assert_close(rw_indices_wear_number(st, 2), 16.0, 1e-12, 0);

    rw_indices_acc *acc = NULL;
    assert_int_equal(rw_indices_acc_new(&acc, 2, 0), 0);
    rw_contact_sink sink = rw_indices_acc_sink(acc);
    for (int i = 0; i < 5; ++i)
        assert_int_equal(sink.push(sink.ctx, &st[i]), 0);
    assert_int_equal(rw_indices_acc_finish(acc), 0);
    const rw_wheel_indices *w0 = rw_indices_acc_wheel(acc, 0);
    assert_int_equal(w0->samples, 2);
    /* sample 1: Y = 0 - (-2e3)*1 + 20e3 sin60 - 1e3 cos60 = 2000 + 17320.508 - 500 = 18820.508
     *           Q = 50e3 + 20e3 cos60 + 1e3 sin60 = 50000 + 10000 + 866.025 = 60866.025
     * Y/Q = 0.309212; sample 2: Y = 0 -> Y/Q 0.
     * Nadal at 60 deg, mu 0.4 = (1.732051 - 0.4) / (1 + 0.692820) = 0.786883; ratio 0.392958 */
    assert_close(w0->yq_max, 18820.508 / 60866.025, 1e-6, 0);
    assert_close(w0->nadal_limit, 0.786883, 1e-6, 0);
    assert_close(w0->nadal_ratio_max, 0.309212 / 0.786883, 1e-5, 0);
    assert_close(w0->delta_at_max, M_PI / 3, 1e-12, 0);
    /* wear number: sample 1 = 16 N, sample 2 = |-1e3*2e-3| = 2 N; mean over 1 m = 9 N, max 16 */
    assert_close(w0->wear_number_mean, 9.0, 1e-12, 0);
    assert_close(w0->wear_number_max, 16.0, 1e-12, 0);
    assert_close(w0->distance, 1.0, 1e-12, 0);
    const rw_wheel_indices *w1 = rw_indices_acc_wheel(acc, 1);
    assert_int_equal(w1->samples, 2);
    assert_close(w1->wear_number_mean, 2.0, 1e-12, 0);
    /* out-of-range wheel */
    rw_contact_state bad = mk(5, 0, 0, 0, 1, 0, 0, 0, 0);
    assert_int_equal(rw_indices_acc_push(acc, &bad), RW_EINPUT);

    /* step record: CSV + JSON write without error */
    rw_step_indices s;
    rw_step_indices_init(&s);
    s.mileage = 10044;
    s.nampl = 1;
    s.ampl[0] = 3e-3;
    s.conicity[0] = 0.17;
    s.v_crit = INFINITY;
    assert_int_equal(rw_step_indices_from_acc(&s, acc), 0);
    FILE *fp = tmpfile();
    assert_non_null(fp);
    assert_int_equal(rw_step_indices_csv_header(fp, &s), 0);
    assert_int_equal(rw_step_indices_csv_row(fp, &s), 0);
    rw_json j;
    rw_json_init(&j, fp, 0);
    rw_step_indices_json(&j, &s);
    assert_int_equal(rw_json_finish(&j), 0);
    rewind(fp);
    char line[512];
    assert_non_null(fgets(line, sizeof line, fp));
    assert_non_null(strstr(line, "conicity_3mm"));
    assert_non_null(strstr(line, "wear_number_N_1"));
    assert_non_null(fgets(line, sizeof line, fp));
    assert_int_equal(strncmp(line, "10044,,", 7), 0); /* infinite critical speed: empty field */
    fclose(fp);
    rw_indices_acc_free(acc);
    rw_indices_acc_free(NULL);
}

/* ---- forecast ---------------------------------------------------------------------- */

static void test_forecast(void **state)
{
    (void)state;
    rw_forecast_params par;
    rw_forecast_result r;
    assert_int_equal(rw_forecast_defaults(&par), 0);
    assert_close(par.q[RW_FC_SD].min, 22e-3, 1e-12, 0);
    assert_close(par.q[RW_FC_SD].max, 33e-3, 1e-12, 0);
    assert_close(par.q[RW_FC_SH].max, 36e-3, 1e-12, 0);
    assert_close(par.q[RW_FC_QR].min, 6.5e-3, 1e-12, 0);
    assert_false(par.q[RW_FC_HB].enabled);

    const double km[3] = {0, 50000, 100000};
    const double sd[3] = {32.5e-3, 30e-3, 27e-3};   /* Sd falls 3 mm per 50 000 km at the end */
    const double qr[3] = {10e-3, 8e-3, 6e-3};       /* qR crosses 6.5 mm inside */
    const double sh[3] = {28e-3, 28.5e-3, 29e-3};   /* Sh 0.5 mm per 50 000 km */
    rw_forecast_series ser[3] = {{"Sd", km, sd, 3}, {"qR", km, qr, 3}, {"Sh", km, sh, 3}};
    assert_int_equal(rw_forecast_evaluate(&r, &par, ser, 3), 0);
    /* qR: between 50 000 (8) and 100 000 (6): t = (6.5 - 8)/(6 - 8) = 0.75 -> 87 500 km */
    assert_true(r.item[RW_FC_QR].reached);
    assert_false(r.item[RW_FC_QR].extrapolated);
    assert_close(r.item[RW_FC_QR].mileage, 87500, 1e-9, 0);
    /* Sd: extrapolated, 100 000 + (27 - 22)/(3/50 000) = 183 333.3 km (within 3 ranges) */
    assert_true(r.item[RW_FC_SD].extrapolated);
    assert_close(r.item[RW_FC_SD].mileage, 100000 + 5.0 / 3.0 * 50000, 1e-9, 0);
    assert_int_equal(r.item[RW_FC_SD].bound, -1);
    /* Sh: 100 000 + 7/(0.5/50 000) = 800 000 km > 100 000 + 3 * 100 000: not reached */
    assert_false(r.item[RW_FC_SH].reached);
    assert_true(isinf(r.item[RW_FC_SH].mileage));
    assert_int_equal(r.limiting, RW_FC_QR);
    assert_close(r.mileage, 87500, 1e-9, 0);
    assert_false(r.extrapolated);
    assert_close(r.last_mileage, 100000, 0, 0);

    /* without qR the first limit is Sd, extrapolated */
    assert_int_equal(rw_forecast_evaluate(&r, &par, ser, 1), 0);
    assert_int_equal(r.limiting, RW_FC_SD);
    assert_true(r.extrapolated);
    /* unbounded extrapolation reaches Sh at 800 000 km */
    par.max_extrapolation = 0;
    double m;
    assert_int_equal(rw_forecast_crossing(&m, km, sh, 3, 36e-3, 0, 0), 2);
    assert_close(m, 800000, 1e-9, 0);
    /* already beyond the limit at the first point; NaN points skipped; moving away */
    const double v_bad[3] = {5e-3, NAN, 7e-3};
    assert_int_equal(rw_forecast_crossing(&m, km, v_bad, 3, 6.5e-3, 1, 0), 1);
    assert_close(m, 0, 0, 0);
    const double v_nan[3] = {NAN, 10e-3, 12e-3};
    assert_int_equal(rw_forecast_crossing(&m, km, v_nan, 3, 6.5e-3, 1, 0), 0);
    /* upper bound crossed inside, with a NaN gap: 20 -> 40 between 0 and 100 000 */
    const double v_gap[3] = {20, NAN, 40};
    assert_int_equal(rw_forecast_crossing(&m, km, v_gap, 3, 35, 0, 0), 1);
    assert_close(m, 75000, 1e-9, 0);
    /* a tram limit set in YAML, the critical speed in km/h; unknown series name */
    rw_forecast_params tp;
    const char *yaml = "Hb: {enabled: true, max: 20}\ncritical_speed: {enabled: true, min: 200}\n";
    assert_int_equal(rw_cfg_load_string(&rw_forecast_schema, yaml, "t.yaml", ".", NULL, 0, &tp), 0);
    assert_close(tp.q[RW_FC_HB].max, 20e-3, 1e-12, 0);
    assert_close(tp.q[RW_FC_VCRIT].min, 200 / 3.6, 1e-12, 0);
    const double vc[3] = {97, 99, 90};
    rw_forecast_series sv = {"critical_speed", km, vc, 3};
    assert_int_equal(rw_forecast_evaluate(&r, &tp, &sv, 1), 0);
    /* 99 -> 90 m/s over 50 000 km, limit 55.56 m/s: 100 000 + 34.44/9*50 000 = 291 358 km */
    assert_int_equal(r.limiting, RW_FC_VCRIT);
    assert_close(r.mileage, 100000 + (90 - 200 / 3.6) / 9.0 * 50000, 1e-9, 0);
    rw_forecast_series su = {"Zz", km, vc, 3};
    assert_int_equal(rw_forecast_evaluate(&r, &tp, &su, 1), RW_EINPUT);
    assert_int_equal(rw_cfg_load_string(&rw_forecast_schema, "Sd: {min: 30, max: 25}\n", "t.yaml",
                                        ".", NULL, 0, &tp),
                     RW_EINPUT);
    /* JSON and Markdown */
    FILE *fp = tmpfile();
    rw_json j;
    assert_int_equal(rw_forecast_evaluate(&r, &par, ser, 3), 0);
    rw_json_init(&j, fp, 2);
    rw_forecast_json(&j, &r);
    assert_int_equal(rw_json_finish(&j), 0);
    assert_int_equal(rw_forecast_markdown(fp, &r, "leading left"), 0);
    fclose(fp);
}

/* ---- conicity of a new and a manufactured hollow-worn S1002 ------------------------- */

/* Kalker's published C11 (k = 0) or C22 (k = 1) at ellipse ratio a/b (a rolling) and
 * Poisson ratio nu, straight from the table (rw_kalker_table_row, the numbers
 * tests/test_kalker.c checks against reference/kalker_cij.txt): linear in
 * g = min(a/b, b/a) between the two bracketing rows, linear in nu between the two
 * bracketing columns 0, 0.25, 0.5. */
static double kalker_published(int k, double ratio, double nu)
{
    int n = rw_kalker_table_row(-1, NULL, NULL), i;
    double r0, r1, C0[4][3], C1[4][3];
    for (i = 0; i + 1 < n; ++i) {
        rw_kalker_table_row(i + 1, &r1, NULL);
        if (ratio <= r1)
            break;
    }
    assert_true(i + 1 < n);
    rw_kalker_table_row(i, &r0, C0);
    rw_kalker_table_row(i + 1, &r1, C1);
    assert_true(ratio >= r0 && ratio <= r1);
    double g = fmin(ratio, 1 / ratio), g0 = fmin(r0, 1 / r0), g1 = fmin(r1, 1 / r1);
    double t = (g - g0) / (g1 - g0);
    int l = nu < 0.25 ? 0 : 1;
    double u = (nu - 0.25 * l) / 0.25;
    double c0 = (1 - u) * C0[k][l] + u * C0[k][l + 1], c1 = (1 - u) * C1[k][l] + u * C1[k][l + 1];
    return (1 - t) * c0 + t * c1;
}

/* f11 = G a b C11 and f22 = G a b C22 (Kalker) of the centred contact of g, from the
 * Hertz patch of each side and the published table; the mean of the two sides. */
static void kalker_expected(double *f11, double *f22, double *ratio, const rw_wrgeom *g, double N,
                            double E, double nu)
{
    rw_wrgeom_state st;
    rw_elastic el;
    assert_int_equal(rw_wrgeom_solve(g, 0.0, 0.0, &st), 0);
    assert_int_equal(rw_hertz_elastic(&el, E, nu, E, nu), 0);
    *f11 = *f22 = 0;
    for (int s = 0; s < 2; ++s) {
        const rw_wrgeom_point *p = &st.side[s].p[0];
        rw_hertz h;
        double A = cos(p->contact_angle) / (2 * p->rolling_radius), B = 0.5 * (p->curv_wheel + p->curv_rail);
        assert_int_equal(rw_hertz_solve(&h, N / cos(p->contact_angle), A, B, el.Estar), 0);
        *ratio = h.a / h.b;
        *f11 += 0.5 * el.G * h.a * h.b * kalker_published(0, h.a / h.b, nu);
        *f22 += 0.5 * el.G * h.a * h.b * kalker_published(1, h.a / h.b, nu);
    }
}

static void test_conicity_worn(void **state)
{
    (void)state;
    rw_profile *w = NULL, *worn = NULL, *rail = NULL;
    rw_wrgeom *g = NULL;
    if (rw_profile_load(&w, "data/profiles/s1002.txt", RW_PROFILE_WHEEL) < 0)
        fail_msg("shipped data/profiles/s1002.txt does not load: %s", rw_error_message());
    if (rw_profile_load(&rail, "data/profiles/60e1.txt", RW_PROFILE_RAIL) < 0)
        fail_msg("shipped data/profiles/60e1.txt does not load: %s", rw_error_message());
    /* hollow wear band centred on the tape circle (y = 0 in the S1002 frame):
     * depth 0.6 mm (1 - (y/25 mm)^2); a concave tread makes the rolling-radius
     * difference grow faster with the lateral shift, so the equivalent conicity rises */
    size_t n = rw_profile_n(w);
    const double *y = rw_profile_y(w), *z = rw_profile_z(w);
    double *zw = malloc(n * sizeof *zw);
    assert_non_null(zw);
    for (size_t i = 0; i < n; ++i) {
        double u = y[i] / 25e-3;
        zw[i] = z[i] + (fabs(u) < 1 ? 0.6e-3 * (1 - u * u) : 0.0);
    }
    assert_int_equal(rw_profile_new_from_points(&worn, y, zw, n, RW_PROFILE_WHEEL, 0), 0);
    rw_profile_set_inner_face(worn, rw_profile_inner_face(w));
    double amp[2] = {2e-3, 3e-3}, c_new[2], c_worn[2];
    assert_int_equal(rw_wrgeom_new(&g, w, w, rail, rail, NULL), 0);
    assert_int_equal(rw_indices_conicity(c_new, g, amp, 2), 0);
    rw_wrgeom_free(g);
    g = NULL;
    assert_int_equal(rw_wrgeom_new(&g, worn, worn, rail, rail, NULL), 0);
    assert_int_equal(rw_indices_conicity(c_worn, g, amp, 2), 0);
    printf("# conicity S1002/60E1 1:40 at 2, 3 mm: new %.4f %.4f, hollow-worn %.4f %.4f\n",
           c_new[0], c_new[1], c_worn[0], c_worn[1]);
    /* new S1002 / 60E1 1:40, gauge 1435: EN 15302-type values 0.1-0.25 at 3 mm */
    assert_true(c_new[1] > 0.05 && c_new[1] < 0.3);
    assert_true(c_worn[0] > c_new[0]);
    assert_true(c_worn[1] > c_new[1]);
    /* the linear model built from this geometry */
    rw_lin_model m = wickens_model();
    assert_int_equal(rw_lin_from_geometry(&m, g, 50e3, 3e-3, 2.1e11, 0.28), 0);
    assert_close(m.lambda, c_worn[1], 1e-12, 0);
    /* Kalker's f11, f22 against the published table for this patch (a/b 2.84, so between
     * the rows b/a = 0.4 and 0.3).  At nu = 0.25, a column of the table, the code and the
     * table agree to rounding (measured 2e-16): 1e-12.  At nu = 0.28 the code interpolates
     * 1/C quadratically in nu (as CONTACT's linrol does), the check here C linearly:
     * measured -0.25 % (f11) and -0.24 % (f22); 0.5 %. */
    double f11, f22, ratio;
    kalker_expected(&f11, &f22, &ratio, g, 50e3, 2.1e11, 0.28);
    printf("# f11 %.6g N (published %.6g, %+.2e), f22 %.6g N (published %.6g, %+.2e), a/b %.4f\n", m.f11, f11,
           m.f11 / f11 - 1, m.f22, f22, m.f22 / f22 - 1, ratio);
    assert_close(ratio, 2.84, 0.01, 0);
    assert_close(m.f11, f11, 5e-3, 0);
    assert_close(m.f22, f22, 5e-3, 0);
    rw_lin_model m25 = wickens_model();
    assert_int_equal(rw_lin_from_geometry(&m25, g, 50e3, 3e-3, 2.1e11, 0.25), 0);
    kalker_expected(&f11, &f22, &ratio, g, 50e3, 2.1e11, 0.25);
    assert_close(m25.f11, f11, 1e-12, 0);
    assert_close(m25.f22, f22, 1e-12, 0);
    assert_close(m.b, 0.75, 0.03, 0);
    /* the step record of the same geometry (no nonlinear search without tables) */
    rw_step_indices si;
    rw_indices_options io;
    rw_step_indices_init(&si);
    rw_indices_options_init(&io);
    io.linear = 0;
    assert_int_equal(rw_step_indices_compute(&si, NULL, g, NULL, &io), 0);
    assert_int_equal(si.nampl, 3);
    assert_close(si.conicity[1], c_worn[1], 1e-12, 0);
    assert_true(isnan(si.v_crit));
    /* the indices: section */
    rw_indices_config ic;
    assert_int_equal(rw_cfg_load_string(&rw_indices_schema, "amplitudes: [2, 4]\nv_max: 400\n",
                                        "i.yaml", ".", NULL, 0, &ic),
                     0);
    assert_int_equal(rw_indices_options_from_config(&io, &ic), 0);
    assert_int_equal(io.nampl, 2);
    assert_close(io.ampl[1], 4e-3, 1e-12, 0);
    assert_close(io.crit.v_hi, 400 / 3.6, 1e-12, 0);
    assert_close(io.crit.v_lo, 20, 1e-12, 0);
    assert_close(io.crit.y0, 3e-3, 1e-12, 0);
    rw_cfg_free(&rw_indices_schema, &ic);
    rw_wrgeom_free(g);
    rw_profile_free(w);
    rw_profile_free(worn);
    rw_profile_free(rail);
    free(zw);
}

/* ---- decay criterion on synthetic records ------------------------------------------- */

static void test_decay_criterion(void **state)
{
    (void)state;
    rw_crit_options o = RW_CRIT_OPTIONS_INIT;
    rw_crit_run r;
    const size_t n = 4000;
    double *y = malloc(n * sizeof *y);
    assert_non_null(y);
    /* damped: y = 3 mm exp(-0.002 i) cos(2 pi i / 100): 40 cycles, ratio ~ exp(-0.002*3600) */
    for (size_t i = 0; i < n; ++i)
        y[i] = 3e-3 * exp(-0.002 * (double)i) * cos(2 * M_PI * (double)i / 100.0);
    rw_crit_decay(&r, y, n, &o);
    assert_true(r.stable);
    assert_true(r.ratio < 0.01);
    /* limit cycle of 4 mm growing from 3 mm */
    for (size_t i = 0; i < n; ++i)
        y[i] = (4e-3 - 1e-3 * exp(-0.001 * (double)i)) * cos(2 * M_PI * (double)i / 100.0);
    rw_crit_decay(&r, y, n, &o);
    assert_false(r.stable);
    assert_close(r.a_first, 3.0e-3, 0.05, 0);
    assert_close(r.a_last, 4e-3, 0.01, 0);
    free(y);
}

/* ---- nonlinear critical speed of a suspended wheelset on cones --------------------- */

static rw_vehicle *suspended_wheelset(double m, double Iz, double r0, double ky, double kpsi)
{
    rw_vehicle_body b[2];
    memset(b, 0, sizeof b);
    b[0].name = "ws";
    b[0].type = RW_BODY_WHEELSET;
    b[0].mass = m;
    b[0].Iz = Iz;
    b[0].Iy = 100;
    b[0].cg_height = r0;
    b[0].wheel_radius = r0;
    b[0].flange_back = 1.360;
    b[0].contact_spacing = 1.5;
    b[1].name = "frame";
    b[1].type = RW_BODY_CARBODY;
    b[1].mass = 1e9;
    b[1].Iz = 1e12;
    b[1].cg_height = r0;
    rw_vehicle_element e;
    memset(&e, 0, sizeof e);
    e.name = "primary";
    e.body1 = "frame";
    e.body2 = "ws";
    e.ky = ky;
    e.krz = kpsi;
    rw_vehicle_params p;
    memset(&p, 0, sizeof p);
    p.name = "suspended wheelset";
    p.bodies = b;
    p.nbodies = 2;
    p.elements = &e;
    p.nelements = 1;
    p.rotating_mass = 1.0;
    rw_vehicle *v = NULL;
    assert_int_equal(rw_vehicle_new(&v, &p), 0);
    v->pairs[0].load = m * G_ACC;
    v->cg_height = r0;
    return v;
}

/* The perturbation method (001 §5.1) on the dynamics module, for a wheelset on
 * springs ky = kpsi-equivalent 1 MN/m, 1 MN m/rad running on cones (lambda 0.1,
 * knife-edge rails, rigid rails, linear creep law): at small amplitude the onset
 * of hunting must match Wickens' Hurwitz speed of the same wheelset, with the
 * creep coefficients of its Hertz patch (load 7.35 kN, radii 0.3 m), within the
 * terms the linear model leaves out (spin creep, gravitational stiffness). */
static void test_nonlinear_wheelset(void **state)
{
    (void)state;
    rw_vehicle *v = suspended_wheelset(1500, 700, 0.46, 1e6, 1e6);
    rw_dyn_cone cone = {0.46, 0.1, 0.75, 1.0 / 0.3, 1.0 / 0.3};
    rw_dyn_options dopt = RW_DYN_OPTIONS_INIT;
    dopt.creep_law = RW_DYN_CREEP_LINEAR;
    dopt.sample_distance = 0.25;
    dopt.k_rail = 0;
    rw_crit_options o = RW_CRIT_OPTIONS_INIT;
    o.run.dyn = &dopt;
    o.run.geometry_fn = rw_dyn_cone_lookup;
    o.run.geometry_ctx = &cone;
    o.v_lo = 40;
    o.v_hi = 90;
    o.tol = 1;
    o.run.length = 300;
    o.y0 = 0.5e-3;
    rw_crit_result cr;
    int rc = rw_crit_speed(&cr, v, NULL, &o);
    if (rc < 0)
        fail_msg("%s", rw_error_message());
    rw_lin_model m = wickens_model();
    m.ky1 = 1e6;
    m.kpsi1 = 1e6;
    assert_int_equal(rw_lin_creep_coefficients(&m.f11, &m.f22, 1500 * G_ACC / 2 / cos(atan(0.1)),
                                               0.46, 1 / 0.3, 1 / 0.3, atan(0.1), 2.1e11, 0.28),
                     0);
    double Vc, fc;
    wickens_analytic(&m, &Vc, &fc);
    printf("# nonlinear suspended wheelset on cones: V %.2f m/s (stable %.2f) vs Hurwitz %.2f m/s "
           "(f11 %.3g N, f22 %.3g N); %d runs, %.2f s\n",
           cr.V, cr.v_stable, Vc, m.f11, m.f22, cr.runs, cr.wall_time);
    assert_true(cr.bracketed);
    assert_close(cr.V, Vc, 0.05, 0);
    /* the linear model read from the same vehicle: frame fixed, ky1 and kpsi1 of the element */
    rw_lin_model mv;
    assert_int_equal(rw_lin_from_vehicle(&mv, v), 0);
    assert_int_equal(mv.nws, 1);
    assert_close(mv.ky1, 1e6, 1e-12, 0);
    assert_close(mv.kpsi1, 1e6, 1e-12, 0);
    assert_close(mv.m_ws, 1500, 1e-12, 0);
    assert_close(mv.I_ws, 700, 1e-12, 0);
    assert_close(mv.b, 0.75, 1e-12, 0);
    rw_vehicle_free(v);
}

int main(void)
{
    rw_error_init_gsl();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_linear_wickens),    cmocka_unit_test(test_linear_bogie_runs),
        cmocka_unit_test(test_sperling_sine),     cmocka_unit_test(test_nadal),
        cmocka_unit_test(test_wear_number_and_yq), cmocka_unit_test(test_forecast),
        cmocka_unit_test(test_conicity_worn),     cmocka_unit_test(test_decay_criterion),
        cmocka_unit_test(test_nonlinear_wheelset),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
