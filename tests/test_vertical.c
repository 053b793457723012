/* Tests for the vertical vehicle–track model (vertical.h).
 * References: the beam on elastic foundation (Hetenyi) plus the Hertz approach of
 * rw_hertz_solve for the static wheel; the linear transfer function of an unsprung
 * mass on its primary suspension and the linearised Hertz spring for a long-wave
 * sinusoidal irregularity; the lower undamped eigenfrequency of the two-mass chain
 * wheel - contact - rail - pad - ground (P2); time-step halving. */
#include "rw_test_support.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/dynamics.h"
#include "railwear/error.h"
#include "railwear/hertz.h"
#include "railwear/irregularity.h"
#include "railwear/line.h"
#include "railwear/track.h"
#include "railwear/vertical.h"

static const rw_vertical_wheel WHEEL = {0.0, 0, 700.0, 70e3, 0.6e6, 5e3, 0.43};

static rw_vertical *make(const rw_vertical_wheel *w, size_t n, const rw_track_params *tp,
                         const rw_irregularity_params *irr, double dt)
{
    rw_vertical_options o = RW_VERTICAL_OPTIONS_INIT;
    o.dt = dt;
    o.frame_time = dt < 0 ? 0.0 : o.frame_time; /* dt < 0: fixed frame (analytic references) */
    o.dt = fabs(dt);
    o.travel_step = 0; /* fixed step */
    rw_vertical *v = NULL;
    if (rw_vertical_new(&v, w, n, tp, irr, &o) < 0)
        fail_msg("rw_vertical_new: %s", rw_error_message());
    return v;
}

static void check(int rc)
{
    if (rc < 0)
        fail_msg("%s", rw_error_message());
}

static double hertz_delta(double Q, double radius, double crown)
{
    rw_elastic el;
    rw_hertz h;
    check(rw_hertz_elastic(&el, 2.1e11, 0.28, 2.1e11, 0.28));
    check(rw_hertz_solve(&h, Q, 0.5 / radius, 0.5 / crown, el.Estar));
    return h.delta;
}

/* A wheel dropped (just touching, at rest) on the Zhai FE track settles to the
 * static BOEF deflection plus the Hertz approach. */
static void test_static_fe(void **state)
{
    (void)state;
    rw_track_params tp;
    rw_track_params_default(&tp);
    rw_vertical_wheel w = WHEEL;
    w.k1 = w.c1 = 0; /* dead load: the equilibrium does not depend on the frame */
    rw_vertical *v = make(&w, 1, &tp, NULL, 2.5e-4);
    double s = 30.0;
    check(rw_vertical_reset(v, s, 0));
    for (int k = 0; k < 2000; k++)
        check(rw_vertical_step(v, s));
    rw_vertical_state st;
    check(rw_vertical_get_state(v, 0, &st));
    double EI = tp.rail.E * tp.rail.I_vert, a = tp.ballast.spacing;
    double ks = 1.0 / (1.0 / tp.pad.k_vert + 1.0 / tp.ballast.k_ballast + 1.0 / tp.ballast.k_subgrade);
    double kf = ks / a, beta = pow(kf / (4 * EI), 0.25);
    double w0 = w.load * beta / (2 * kf), dH = hertz_delta(w.load, w.radius, 0.3);
    double zref = -(w0 + dH);
    print_message("static: wheel %.4f mm vs BOEF + Hertz %.4f mm (%+.2f %%); rail %.4f vs %.4f mm; N %.1f N; "
                  "v %.2e m/s\n",
                  1e3 * st.z, 1e3 * zref, 100 * (st.z / zref - 1), 1e3 * st.rail_uz, -1e3 * w0, st.N, st.vz);
    assert_close(st.z, zref, 0.02, 0);
    assert_close(st.rail_uz, -w0, 0.02, 0);
    assert_close(st.N, w.load, 1e-3, 0);
    rw_vertical_free(v);
}

/* No irregularity, rigid track: the ratio stays 1. */
static void test_smooth_rigid(void **state)
{
    (void)state;
    rw_track_params tp;
    rw_track_params_default(&tp);
    tp.model = RW_TRACK_RIGID;
    rw_vertical_wheel w[2] = {WHEEL, WHEEL};
    w[1].rail = 1;
    w[1].x = -2.5;
    rw_vertical *v = make(w, 2, &tp, NULL, 2.5e-4);
    check(rw_vertical_run_constant(v, 30.0, 0.0, 60.0));
    rw_vertical_stats st;
    rw_vertical_get_stats(v, &st);
    print_message("smooth rigid: ratio %.12f .. %.12f over %zu steps\n", st.ratio_min, st.ratio_max, st.steps);
    assert_close(st.ratio_max, 1.0, 1e-9, 0);
    assert_close(st.ratio_min, 1.0, 1e-9, 0);
    assert_close(rw_vertical_ratio(v, 1, 10.0), 1.0, 1e-9, 0);
    assert_close(rw_vertical_ratio(v, 0, -50.0), 1.0, 0, 0);
    rw_vertical_free(v);
    assert_int_equal(rw_vertical_needed(&tp, NULL), 0);
}

/* Least-squares amplitude of N(t) - Q0 at frequency f over the steps [k0, k1). */
static double run_amplitude(rw_vertical *v, double V, double f, double s0, int k0, int k1, double dt)
{
    check(rw_vertical_reset(v, s0, 1));
    double scc = 0, sss = 0, scs = 0, syc = 0, sys = 0, sy = 0;
    int cnt = 0;
    for (int k = 1; k < k1; k++) {
        check(rw_vertical_step(v, s0 + V * dt * k));
        if (k < k0)
            continue;
        rw_vertical_state st;
        check(rw_vertical_get_state(v, 0, &st));
        double ph = 2 * M_PI * f * dt * k, c = cos(ph), s = sin(ph), y = st.N;
        scc += c * c;
        sss += s * s;
        scs += c * s;
        syc += y * c;
        sys += y * s;
        sy += y;
        cnt++;
    }
    (void)sy;
    (void)cnt;
    double det = scc * sss - scs * scs;
    double A = (syc * sss - sys * scs) / det, B = (sys * scc - syc * scs) / det;
    return hypot(A, B);
}

/* Long-wave sine on a rigid track: the load follows the linear quasi-static
 * response of the unsprung mass on the primary suspension and the contact spring:
 * dN / r = kH (k1 - m w^2 + i c1 w) / (k1 + kH - m w^2 + i c1 w). */
static void test_long_wave_rigid(void **state)
{
    (void)state;
    rw_track_params tp;
    rw_track_params_default(&tp);
    tp.model = RW_TRACK_RIGID;
    rw_irregularity_params ip;
    rw_irregularity_params_default(&ip);
    ip.type = RW_IRR_SINE;
    ip.wavelength = 20.0;
    ip.amp_vertical = 2e-3;
    double V = 20.0, f = V / ip.wavelength, dt = 2.5e-4;
    rw_vertical *v = make(&WHEEL, 1, &tp, &ip, -dt);
    assert_int_equal(rw_vertical_needed(&tp, &ip), 1);
    /* start at a crest (zero slope); fit over 4 whole periods after 1 s */
    int k0 = (int)(1.0 / dt), k1 = k0 + (int)lround(4.0 / (f * dt));
    double amp = run_amplitude(v, V, f, 0.25 * ip.wavelength, k0, k1, dt);
    const rw_vertical_wheel *w = &WHEEL;
    double dH = hertz_delta(w->load, w->radius, 0.3), kH = 1.5 * w->load / dH, om = 2 * M_PI * f;
    double complex num = w->k1 - w->mass * om * om + I * w->c1 * om;
    double complex H = kH * num / (num + kH);
    double ref = cabs(H) * ip.amp_vertical;
    print_message("long wave %.1f Hz: dN amplitude %.2f N vs linear %.2f N (%+.2f %%), quasi-static k1 a = %.2f N\n",
                  f, amp, ref, 100 * (amp / ref - 1), w->k1 * ip.amp_vertical);
    assert_close(amp, ref, 0.02, 0);
    rw_vertical_free(v);
}

/* P2 resonance: wheel on a lumped track (rail mass on the pad, stiff ballast). The
 * dynamic-load amplitude over a frequency sweep peaks near the lower undamped
 * eigenfrequency of the chain (k1 + kH, -kH; -kH, kH + kp) with masses (mw, mr). */
static void test_p2_peak(void **state)
{
    (void)state;
    rw_track_params tp;
    rw_track_params_default(&tp);
    tp.model = RW_TRACK_LUMPED;
    double mr = 150, kp = 100e6;
    tp.lumped.rail_mass = mr;
    tp.lumped.k_rail[1] = kp;
    tp.lumped.c_rail[1] = 30e3;
    tp.lumped.ballast_mass = 1.0;
    tp.lumped.k_ballast[1] = 1e12;
    tp.lumped.c_ballast[1] = 0;
    rw_irregularity_params ip;
    rw_irregularity_params_default(&ip);
    ip.type = RW_IRR_SINE;
    ip.amp_vertical = 0.02e-3;
    const rw_vertical_wheel *w = &WHEEL;
    double dH = hertz_delta(w->load, w->radius, 0.3), kH = 1.5 * w->load / dH;
    /* det(K - w^2 M) = 0 */
    double k11 = w->k1 + kH, k22 = kH + kp, k12 = -kH, m1 = w->mass, m2 = mr;
    double aa = m1 * m2, bb = -(k11 * m2 + k22 * m1), cc = k11 * k22 - k12 * k12;
    double lam = (-bb - sqrt(bb * bb - 4 * aa * cc)) / (2 * aa), fP2 = sqrt(lam) / (2 * M_PI);
    double V = 20.0, dt = 2.5e-4, best = 0, fbest = 0, amps[64], fs[64];
    int nf = 0;
    for (double f = 0.6 * fP2; f <= 1.4 * fP2 && nf < 64; f += 0.025 * fP2) {
        ip.wavelength = V / f;
        rw_vertical *v = make(w, 1, &tp, &ip, -dt);
        int k0 = (int)(0.3 / dt), k1 = k0 + (int)lround(20.0 / (f * dt));
        double amp = run_amplitude(v, V, f, 0.25 * ip.wavelength, k0, k1, dt);
        rw_vertical_free(v);
        fs[nf] = f;
        amps[nf++] = amp;
        if (amp > best) {
            best = amp;
            fbest = f;
        }
    }
    /* parabola through the largest sample and its neighbours */
    for (int i = 1; i + 1 < nf; i++)
        if (fs[i] == fbest) {
            double y0 = amps[i - 1], y1 = amps[i], y2 = amps[i + 1], h = fs[i + 1] - fs[i];
            double den = y0 - 2 * y1 + y2;
            if (den < 0)
                fbest = fs[i] + 0.5 * h * (y0 - y2) / den;
        }
    print_message("P2: peak %.2f Hz (dN %.0f N for 0.02 mm) vs eigenfrequency %.2f Hz (%+.2f %%)\n", fbest, best, fP2,
                  100 * (fbest / fP2 - 1));
    assert_close(fbest, fP2, 0.05, 0);
}

/* German low-disturbance irregularity on the Zhai FE track: halving the step
 * changes the RMS of the ratio by < 2 %. */
static void test_step_halving(void **state)
{
    (void)state;
    rw_track_params tp;
    rw_track_params_default(&tp);
    rw_irregularity_params ip;
    rw_irregularity_params_default(&ip);
    ip.type = RW_IRR_PSD;
    ip.spectrum = RW_IRR_GERMAN_LOW;
    ip.lambda_min = 1.0;
    ip.nharmonics = 300;
    rw_vertical_wheel w[2] = {WHEEL, WHEEL};
    w[1].x = -2.5;
    double rms[2], mx[2];
    size_t ndof = 0;
    double sps = 0;
    for (int h = 0; h < 2; h++) {
        rw_vertical *v = make(w, 2, &tp, &ip, h == 0 ? 5e-4 : 2.5e-4);
        check(rw_vertical_run_constant(v, 50.0, 20.0, 50.0));
        rw_vertical_stats st;
        rw_vertical_get_stats(v, &st);
        rms[h] = st.ratio_rms;
        mx[h] = st.ratio_max;
        ndof = st.ndof;
        if (h == 0)
            sps = st.steps_per_second;
        rw_vertical_free(v);
    }
    print_message("step halving: ratio RMS %.5f (0.5 ms) vs %.5f (0.25 ms): %+.2f %%; max %.4f vs %.4f; "
                  "%zu DOF, %.0f steps/s\n",
                  rms[0], rms[1], 100 * (rms[0] / rms[1] - 1), mx[0], mx[1], ndof, sps);
    assert_true(rms[1] > 1e-3);
    assert_close(rms[0], rms[1], 0.02, 0);
}

/* Vertical equilibrium of the sprung masses: over a soft, damped slab track at
 * 250 km/h the mean wheel-rail force equals the static load (the frame follows the
 * wheel's mean level), while a frame held at the static position carries more. */
static void test_mean_load(void **state)
{
    (void)state;
    rw_track_params tp;
    rw_track_params_default(&tp);
    tp.model = RW_TRACK_FE_SLAB;
    tp.pad.k_vert = 1.5e6;
    tp.pad.c_vert = 50e3;
    double mean[2];
    for (int f = 0; f < 2; f++) {
        rw_vertical *v = make(&WHEEL, 1, &tp, NULL, f == 0 ? 5e-4 : -5e-4);
        check(rw_vertical_run_constant(v, 250 / 3.6, 20.0, 80.0));
        size_t n;
        const double *r = rw_vertical_samples(v, 0, NULL, NULL, &n);
        double sum = 0;
        for (size_t k = n / 2; k < n; k++)
            sum += r[k];
        mean[f] = sum / (double)(n - n / 2);
        rw_vertical_free(v);
    }
    print_message("mean load ratio over a soft slab track at 250 km/h: %.4f (frame follows), %.4f (fixed frame)\n",
                  mean[0], mean[1]);
    assert_close(mean[0], 1.0, 2e-3, 0);
    assert_true(mean[1] > 1.01);
}

/* The hook of dynamics.h: on a conical wheelset (one contact point, contact angle
 * atan(lambda)) N = Q ratio / cos(delta), so the normal forces with a ratio are those
 * without it times the ratio at the wheel's position, whatever the lateral state. */
typedef struct hook_rec {
    size_t n[2];
    double N[2][4096], x[2][4096];
} hook_rec;

static int hook_push(void *ctx, const rw_contact_state *st)
{
    hook_rec *r = ctx;
    int w = st->wheel;
    if (w >= 0 && w <= 1 && r->n[w] < 4096) {
        r->N[w][r->n[w]] = st->N;
        r->x[w][r->n[w]++] = st->distance;
    }
    return 0;
}

static double hook_ratio(void *ctx, int wheel, double x)
{
    (void)ctx;
    return 1.0 + (wheel == 0 ? 0.2 : -0.1) * sin(2 * M_PI * x / 7.0);
}

static int hook_freed;
static void hook_free(void *ctx)
{
    (void)ctx;
    hook_freed++;
}

static void test_dynamics_hook(void **state)
{
    (void)state;
    const double r0 = 0.46;
    rw_vehicle_body b;
    memset(&b, 0, sizeof b);
    b.name = "ws";
    b.type = RW_BODY_WHEELSET;
    b.mass = 1500;
    b.Iz = 700;
    b.Iy = 100;
    b.cg_height = r0;
    b.wheel_radius = r0;
    b.flange_back = 1.36;
    b.contact_spacing = 1.5;
    b.brake = 1;
    rw_vehicle_params vp;
    memset(&vp, 0, sizeof vp);
    vp.name = "wheelset";
    vp.bodies = &b;
    vp.nbodies = 1;
    vp.rotating_mass = 1.0;
    rw_vehicle *veh = NULL;
    check(rw_vehicle_new(&veh, &vp));
    rw_line_section sec;
    memset(&sec, 0, sizeof sec);
    sec.type = RW_LINE_STRAIGHT;
    sec.length = 60;
    rw_line_params lp;
    memset(&lp, 0, sizeof lp);
    lp.gauge = 1.435;
    lp.contact_spacing = 1.5;
    lp.mu_tread = lp.mu_flange = 0.4;
    lp.sections = &sec;
    lp.nsections = 1;
    lp.speed.mode = RW_LINE_SPEED_CONSTANT;
    lp.speed.max_speed = 10.0;
    lp.speed.grid = 1;
    rw_line *L = NULL;
    check(rw_line_new(&L, &lp));
    rw_dyn_cone cone = {r0, 0.1, 0.75, 1.0 / 0.3, 1.0 / 0.3};
    static hook_rec rec[2];
    for (int pass = 0; pass < 2; pass++) {
        rw_dyn_options o = RW_DYN_OPTIONS_INIT;
        o.sample_distance = 0.25;
        rw_dynamics *d = NULL;
        check(rw_dynamics_new(&d, veh, L, NULL, &o));
        check(rw_dynamics_set_geometry_fn(d, 0, rw_dyn_cone_lookup, &cone));
        rw_dynamics_set_initial(d, 0, 2e-3, 0, 0, 0);
        if (pass == 1)
            check(rw_dynamics_set_load_ratio(d, hook_ratio, NULL, hook_free));
        assert_true(rw_dynamics_set_rail_compliance(d, -1.0, 1e5) < 0);
        check(rw_dynamics_set_rail_compliance(d, o.k_rail, o.c_rail)); /* the defaults: no change */
        rec[pass].n[0] = rec[pass].n[1] = 0;
        rw_contact_sink sink = {hook_push, &rec[pass]};
        check(rw_dynamics_run(d, &sink, NULL, NULL));
        rw_dynamics_free(d);
    }
    assert_int_equal(hook_freed, 0); /* ctx NULL: nothing to free */
    assert_true(rec[0].n[0] > 100 && rec[0].n[0] == rec[1].n[0] && rec[0].n[1] == rec[1].n[1]);
    double worst = 0;
    for (int w = 0; w < 2; w++)
        for (size_t k = 0; k < rec[0].n[w]; k++) {
            double want = rec[0].N[w][k] * hook_ratio(NULL, w, rec[0].x[w][k]);
            double e = fabs(rec[1].N[w][k] / want - 1);
            if (e > worst) worst = e;
        }
    print_message("dynamics hook: %zu samples, N / (N0 ratio) - 1 at most %.2e\n", rec[0].n[0], worst);
    assert_true(worst < 1e-9);
    rw_line_free(L);
    rw_vehicle_free(veh);
}

/* Low speed (tram, 25 km/h): the step grows to 2 ms (travel_step); against 1 ms and
 * the fixed 0.5 ms the ratio RMS changes by < 2 %. */
static void test_low_speed_step(void **state)
{
    (void)state;
    rw_track_params tp;
    rw_track_params_default(&tp);
    rw_irregularity_params ip;
    rw_irregularity_params_default(&ip);
    ip.type = RW_IRR_PSD;
    ip.spectrum = RW_IRR_GERMAN_LOW;
    ip.nharmonics = 300;
    rw_vertical_wheel w[2] = {{0.0, 0, 400.0, 30e3, 0.6e6, 5e3, 0.33}, {-1.8, 0, 400.0, 30e3, 0.6e6, 5e3, 0.33}};
    double dtmax[3] = {2e-3, 1e-3, 5e-4}, rms[3];
    size_t steps[3];
    for (int c = 0; c < 3; c++) {
        rw_vertical_options o = RW_VERTICAL_OPTIONS_INIT;
        o.dt_max = dtmax[c];
        rw_vertical *v = NULL;
        check(rw_vertical_new(&v, w, 2, &tp, &ip, &o));
        check(rw_vertical_run_constant(v, 7.0, 20.0, 32.0));
        rw_vertical_stats st;
        rw_vertical_get_stats(v, &st);
        rms[c] = st.ratio_rms;
        steps[c] = st.steps;
        rw_vertical_free(v);
    }
    print_message("7 m/s: ratio RMS %.5f (2 ms, %zu steps), %.5f (1 ms), %.5f (0.5 ms, %zu steps): %+.2f %%, %+.2f %%\n",
                  rms[0], steps[0], rms[1], rms[2], steps[2], 100 * (rms[0] / rms[1] - 1), 100 * (rms[0] / rms[2] - 1));
    assert_true(steps[0] * 3 < steps[2]);
    assert_close(rms[0], rms[1], 0.02, 0);
    assert_close(rms[0], rms[2], 0.02, 0);
}

/* Lateral stiffness of the FE track at the rail axis with the sleepers held
 * laterally: the beam on the lateral pads, 2 k / beta (Hetenyi), k = pad / spacing. */
static void test_lateral_stiffness(void **state)
{
    (void)state;
    rw_track_params tp;
    rw_track_params_default(&tp);
    tp.ballast.k_lat = 1e13;
    double k;
    check(rw_vertical_track_lateral_stiffness(&k, &tp, 0.0));
    double kf = tp.pad.k_lat / tp.ballast.spacing, EI = tp.rail.E * tp.rail.I_lat, beta = pow(kf / (4 * EI), 0.25);
    double ref = 2 * kf / beta, kh;
    check(rw_vertical_track_lateral_stiffness(&kh, &tp, 0.08));
    print_message("lateral stiffness: %.2f MN/m vs BOEF %.2f MN/m (%+.2f %%); at the head %.2f MN/m\n", k / 1e6,
                  ref / 1e6, 100 * (k / ref - 1), kh / 1e6);
    assert_close(k, ref, 0.02, 0);
    assert_true(kh < k);
    tp.model = RW_TRACK_RIGID;
    check(rw_vertical_track_lateral_stiffness(&k, &tp, 0.08));
    assert_close(k, 0, 0, 0);
}

static void test_errors(void **state)
{
    (void)state;
    rw_vertical *v = NULL;
    rw_vertical_wheel w = WHEEL;
    w.mass = 0;
    assert_true(rw_vertical_new(&v, &w, 1, NULL, NULL, NULL) < 0);
    assert_null(v);
    assert_true(rw_vertical_new(&v, &WHEEL, 0, NULL, NULL, NULL) < 0);
    rw_vertical_free(NULL);
    assert_close(rw_vertical_ratio(NULL, 0, 0), 1.0, 0, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_static_fe),
        cmocka_unit_test(test_smooth_rigid),
        cmocka_unit_test(test_long_wave_rigid),
        cmocka_unit_test(test_p2_peak),
        cmocka_unit_test(test_step_halving),
        cmocka_unit_test(test_low_speed_step),
        cmocka_unit_test(test_mean_load),
        cmocka_unit_test(test_dynamics_hook),
        cmocka_unit_test(test_lateral_stiffness),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
