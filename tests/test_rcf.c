/* Tests for the RCF model of 004 §4.2: a single contact by hand (SI, sigma_t, c_p,
 * wheel and rail averaging), the wear-off rule, the step procedure, invariance to the
 * number of steps and to the sampling distance, and the risk indices. */
#include "rw_test_support.h"

#include <math.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/fastsim.h"
#include "railwear/profile.h"
#include "railwear/rcf.h"
#include "railwear/update.h"
#include "railwear/wearacc.h"

static void steel(rw_material *m, int kind)
{
    memset(m, 0, sizeof *m);
    m->kind = kind;
    m->hardness = 280;
    m->density = 7850;
    m->youngs_modulus = 210e9;
    m->poisson = 0.283;
    m->yield_strength = 520e6;
    m->shear_yield = 300e6;
    rw_rcf_law law = RW_RCF_LAW_INIT;
    m->rcf = law;
    rw_wearlaw_params_default(&m->wear);
}

static void test_point_functions(void **state)
{
    (void)state;
    rw_rcf_law law = RW_RCF_LAW_INIT;
    /* SI = max(|p_t| - k, 0): |(300, 400)| MPa = 500 MPa, k = 300 MPa -> 200 MPa; below k -> 0 */
    assert_close(rw_rcf_stress_index(300e6, 400e6, 300e6), 200e6, 1e-14, 0);
    assert_close(rw_rcf_stress_index(100e6, -150e6, 300e6), 0.0, 0, 0);
    /* c_p = 1/(alpha (a sigma)^beta) = 200^1.02 / 8.9e5 mm:
     * 200^1.02 = 200 * e^{0.02 ln 200} = 200 * e^{0.1059663} = 200 * 1.1117845 = 222.3569
     * -> 222.3569 / 8.9e5 = 2.498392e-4 mm = 2.498392e-7 m per cycle */
    assert_close(rw_rcf_crack_per_cycle(&law, 200e6), 2.498392e-7, 1e-6, 0);
    assert_close(rw_rcf_crack_per_cycle(&law, 0.0), 0.0, 0, 0);
    /* sigma_t = max over x: strip 0 |p_t| = 200, 350, 500, 420 MPa -> SI 0, 50, 200, 120 -> 200;
     * strip 1 all below k -> 0 */
    double px[8] = {200e6, 350e6, 300e6, 420e6, 100e6, 0, 0, 0};
    double py[8] = {0, 0, 400e6, 0, 0, 0, 250e6, 0};
    double sig[2];
    rw_rcf_strip_sigma(sig, px, py, 4, 2, 300e6);
    assert_close(sig[0], 200e6, 1e-14, 0);
    assert_close(sig[1], 0.0, 0, 0);
    /* two bodies at once: k 300 and 380 MPa -> strip 0: 200 and 120 MPa, strip 1: 0 */
    double sw[2], sr[2];
    rw_rcf_strip_sigma_pair(sw, sr, px, py, 4, 2, 300e6, 380e6);
    assert_memory_equal(sw, sig, sizeof sig);
    assert_close(sr[0], 120e6, 1e-14, 0);
    assert_close(sr[1], 0.0, 0, 0);
}

static void test_single_contact_by_hand(void **state)
{
    (void)state;
    rw_material wm, rm;
    steel(&wm, RW_MATERIAL_WHEEL);
    steel(&rm, RW_MATERIAL_RAIL);
    rm.shear_yield = 380e6;
    rw_wearacc_options o;
    rw_wearacc_options_default(&o);
    o.nx = 4;
    o.ny = 1;
    rw_wearacc *acc = NULL;
    assert_int_equal(rw_wearacc_new(&acc, &o, &wm, &rm), 0);
    assert_int_equal(rw_wearacc_begin_case(acc, 1.0, 500.0), 0);
    rw_fastsim_ws *ws = rw_fastsim_ws_new(4, 1);
    assert_non_null(ws);
    ws->dy = 2e-3;
    ws->y[0] = 0.0;
    ws->dx[0] = 2e-3;
    ws->ha[0] = 4e-3;
    double px[4] = {200e6, 350e6, 300e6, 420e6}, py[4] = {0, 0, 400e6, 0};
    for (int i = 0; i < 4; i++) {
        ws->pn[i] = 1.2e9;
        ws->px[i] = px[i];
        ws->py[i] = py[i];
        ws->sx[i] = ws->sy[i] = 0.0; /* stick: no wear, cracks still grow */
        ws->stick[i] = 1;
    }
    rw_contact_state st;
    memset(&st, 0, sizeof st);
    st.ds = 1000.0;
    st.V = 10.0;
    st.rolling_radius = 0.33;
    st.s_wheel = 0.050;
    st.s_rail = 0.030;
    st.N = 1e5;
    st.a = 6e-3;
    st.b = 4e-3;
    st.Fx = 2e4;
    st.Fy = 1.5e4;
    assert_int_equal(rw_wearacc_push_grid(acc, &st, ws), 0);
    /* wheel: sigma_t = 200 MPa (k 300), c_p = 2.498392e-7 m per cycle;
     *   cycles in 1000 m = 1000 / (2 pi 0.33) = 482.2877 -> CL = 1.204944e-4 m (0.1205 mm),
     *   CD = CL / 9 = 0.013388 mm
     * rail: k = 380 MPa -> sigma_t = 120 MPa, c_p = 120^1.02 / 8.9e5 = 1.483798e-4 mm;
     *   ds / l_track = 2 passes -> CL = 2.967597e-7 m */
    rw_wearacc_grid g = rw_wearacc_wheel_grid(acc);
    size_t i50 = (size_t)llround(0.050 / g.ds), i30 = (size_t)llround(0.030 / g.ds);
    assert_close(rw_wearacc_wheel_crack(acc, 0)[i50], 1.204944e-4, 1e-6, 0);
    assert_close(rw_wearacc_rail_crack(acc, 0)[i30], 2.967597e-7, 1e-6, 0);
    assert_close(rw_wearacc_wheel_depth(acc, 0)[i50], 0.0, 0, 0);
    /* crack depth of one step with scale 1, no smoothing, no wear: CD = CL / 9 */
    double net[4000], work[4000], total[4000] = {0}, zero[4000] = {0};
    assert_true(g.n <= 4000);
    assert_int_equal(rw_rcf_step(total, net, work, rw_wearacc_wheel_crack(acc, 0), zero, g.n, g.ds, 1.0, 0.0,
                                 &wm.rcf),
                     0);
    assert_close(net[i50] * 1e3, 0.013388264, 1e-6, 0);
    assert_close(total[i50], net[i50], 0, 0);
    /* risk indices of this contact, by hand:
     *   p0 = 3N/(2 pi a b) = 3e5 / (2 pi 24e-6) = 1.989437e9 Pa; mu_eff = 2.5e4 / 1e5 = 0.25
     *   FI_surf = 0.25 - 2 pi a b k / (3 N) = 0.25 - 300e6 / 1.989437e9 = 0.25 - 0.150796 = 0.099204
     *   p0 / k = 6.631456; p0 / sigma_y = 1.989437e9 / 520e6 = 3.825840 */
    const rw_wearacc_risk *r = rw_wearacc_wheel_risk(acc, 0);
    assert_non_null(r);
    assert_close(r->fi_max, 0.099204, 1e-5, 0);
    assert_close(r->load_at_fi_max, 6.631456, 1e-6, 0);
    assert_close(r->r_max, 3.825840, 1e-6, 0);
    assert_close(r->region_distance[RW_SHAKEDOWN_SURFACE], 1000.0, 0, 0);
    rw_fastsim_ws_free(ws);
    rw_wearacc_free(acc);
}

static void test_wear_off_rule(void **state)
{
    (void)state;
    /* eq. 16: max(CD - wear, 0) */
    double crack[3] = {0.10e-3, 0.05e-3, 0.0}, wear[3] = {0.02e-3, 0.08e-3, 0.01e-3}, net[3];
    rw_rcf_wear_off(net, crack, wear, 3);
    assert_close(net[0], 0.08e-3, 1e-12, 0);
    assert_close(net[1], 0.0, 0, 0);
    assert_close(net[2], 0.0, 0, 0);
    /* eq. 17: accumulation */
    double total[3] = {1e-4, 0, 0};
    rw_rcf_accumulate(total, net, 3);
    assert_close(total[0], 1.8e-4, 1e-12, 0);
    /* in-place use (net aliasing crack) */
    rw_rcf_wear_off(crack, crack, wear, 3);
    assert_close(crack[0], 0.08e-3, 1e-12, 0);
}

/* Constant conditions: raw wear and crack distributions per run; n steps of D_step. */
static double campaign(double *total, const double *wear_raw, const double *crack_raw, size_t n, double ds,
                       int nsteps, double d_step, double *mileage)
{
    static double wsc[2000], net[2000], work[2000];
    rw_update_options o;
    rw_update_options_default(&o);
    rw_rcf_law law = RW_RCF_LAW_INIT;
    memset(total, 0, n * sizeof *total);
    *mileage = 0.0;
    for (int k = 0; k < nsteps; k++) {
        rw_update_step info;
        assert_int_equal(rw_update_prepare(wsc, &info, work, wear_raw, n, ds, 1000.0, d_step, &o), 0);
        *mileage += info.km_step;
        assert_int_equal(rw_rcf_step(total, net, work, crack_raw, wsc, n, ds, info.scale, o.sigma, &law), 0);
    }
    double m = 0.0;
    for (size_t i = 0; i < n; i++)
        m = fmax(m, total[i]);
    return m;
}

static void test_step_invariance(void **state)
{
    (void)state;
    enum { N = 1200 };
    static double wear[N], crack[N], t5[N], t10[N];
    const double ds = 1e-4;
    for (size_t i = 0; i < N; i++) {
        double s = (i + 0.5) * ds;
        /* wear bump at 40 mm (width 5 mm); crack band at 70 mm where wear is low, and under the
         * wear bump where it is worn off partly */
        wear[i] = 2e-6 * exp(-0.5 * pow((s - 0.040) / 0.005, 2)) + 1e-8;
        crack[i] = 9.0 * 3e-6 * exp(-0.5 * pow((s - 0.070) / 0.004, 2)) +
                   9.0 * 1.5e-6 * exp(-0.5 * pow((s - 0.040) / 0.008, 2));
    }
    double m5, m10, km5, km10;
    m5 = campaign(t5, wear, crack, N, ds, 5, 0.4e-3, &km5);
    m10 = campaign(t10, wear, crack, N, ds, 10, 0.2e-3, &km10);
    /* same mileage, same crack distribution (the net crack per step is linear in the step) */
    assert_close(km10, km5, 1e-12, 0);
    assert_true(m5 > 0.0);
    for (size_t i = 0; i < N; i++)
        assert_close(t10[i], t5[i], 1e-9, 1e-12 * m5);
    assert_close(m10, m5, 1e-9, 0);
    /* where the wear exceeds the crack growth the crack is worn off entirely */
    size_t i40 = (size_t)(0.040 / ds);
    assert_close(t5[i40], 0.0, 0, 0);
    print_message("5 x 0.4 mm vs 10 x 0.2 mm: max crack %.6f vs %.6f mm after %.1f km\n", m5 * 1e3, m10 * 1e3,
                  km5 / 1e3);
}

static void test_sampling_invariance(void **state)
{
    (void)state;
    rw_material wm, rm;
    steel(&wm, RW_MATERIAL_WHEEL);
    steel(&rm, RW_MATERIAL_RAIL);
    wm.shear_yield = rm.shear_yield = 150e6;
    rw_wearacc_options o;
    rw_wearacc_options_default(&o);
    rw_wearacc *a1 = NULL, *a2 = NULL;
    assert_int_equal(rw_wearacc_new(&a1, &o, &wm, &rm), 0);
    assert_int_equal(rw_wearacc_new(&a2, &o, &wm, &rm), 0);
    assert_int_equal(rw_wearacc_begin_case(a1, 1.0, 300.0), 0);
    assert_int_equal(rw_wearacc_begin_case(a2, 1.0, 300.0), 0);
    rw_contact_state st;
    memset(&st, 0, sizeof st);
    st.V = 15.0;
    st.rolling_radius = 0.33;
    st.s_wheel = 0.07;
    st.s_rail = 0.05;
    st.N = 5e4;
    st.a = 5e-3;
    st.b = 4e-3;
    st.mu = 0.35;
    st.xi = 2e-3;
    st.eta = 1e-3;
    st.Fx = -1e4;
    /* 300 m in 3 samples vs in 300 samples */
    st.ds = 100.0;
    for (int k = 0; k < 3; k++)
        assert_int_equal(rw_wearacc_push(a1, &st), 0);
    st.ds = 1.0;
    for (int k = 0; k < 300; k++)
        assert_int_equal(rw_wearacc_push(a2, &st), 0);
    rw_wearacc_grid g = rw_wearacc_wheel_grid(a1), gr = rw_wearacc_rail_grid(a1);
    const double *c1 = rw_wearacc_wheel_crack(a1, 0), *c2 = rw_wearacc_wheel_crack(a2, 0);
    const double *r1 = rw_wearacc_rail_crack(a1, 0), *r2 = rw_wearacc_rail_crack(a2, 0);
    double m = 0.0, mr = 0.0;
    for (size_t i = 0; i < g.n; i++)
        m = fmax(m, c1[i]);
    for (size_t i = 0; i < gr.n; i++)
        mr = fmax(mr, r1[i]);
    assert_true(m > 0.0 && mr > 0.0);
    for (size_t i = 0; i < g.n; i++)
        assert_close(c2[i], c1[i], 1e-9, 1e-12 * m);
    for (size_t i = 0; i < gr.n; i++)
        assert_close(r2[i], r1[i], 1e-9, 1e-12 * mr);
    rw_wearacc_free(a1);
    rw_wearacc_free(a2);
}

static void test_risk_regions(void **state)
{
    (void)state;
    rw_rcf_risk r;
    /* low traction, high load: mu_eff = 0.1 < k/p0 = 0.1508 and p0/k = 6.63 > 4 -> subsurface */
    assert_int_equal(rw_rcf_risk_eval(&r, 1e5, 1e4, 0.0, 6e-3, 4e-3, 300e6, 520e6, 4.0), 0);
    assert_int_equal(r.region, RW_SHAKEDOWN_SUBSURFACE);
    assert_close(r.fi_surf, 0.1 - 0.150796, 1e-5, 0);
    /* light load: N = 1e4 -> p0 = 1.989e8, p0/k = 0.663: elastic; FI = 0.1 - 1.508 < 0 */
    assert_int_equal(rw_rcf_risk_eval(&r, 1e4, 1e3, 0.0, 6e-3, 4e-3, 300e6, 520e6, 4.0), 0);
    assert_int_equal(r.region, RW_SHAKEDOWN_ELASTIC);
    assert_string_equal(rw_shakedown_region_names[RW_SHAKEDOWN_SURFACE], "surface");
    assert_int_equal(rw_rcf_risk_eval(&r, 0.0, 0, 0, 6e-3, 4e-3, 300e6, 520e6, 4.0), RW_EINPUT);
}

static double flange_z(double y)
{
    if (y >= -0.02)
        return 0.0;
    if (y >= -0.055)
        return -0.028 * pow((-0.02 - y) / 0.035, 2);
    return -0.028 + 0.018 * pow((-0.055 - y) / 0.015, 2);
}

static void test_wheel_zones(void **state)
{
    (void)state;
    /* synthetic wheel: flat tread, flange 28 mm high with its tip at y = -55 mm */
    enum { NP = 261 };
    double y[NP], z[NP];
    for (int i = 0; i < NP; i++) {
        y[i] = -0.07 + i * 0.5e-3;
        z[i] = flange_z(y[i]);
    }
    rw_profile *p = NULL;
    assert_int_equal(rw_profile_new_from_points(&p, y, z, NP, RW_PROFILE_WHEEL, 0.0), 0);
    /* y = 30 mm: tread; -25 mm: z = -0.57 mm (within 1 mm) tread; -32 mm: z = -3.3 mm, above
     * 0.35 * 28 = 9.8 mm below the reference: flange root; -45 mm: z = -14.3 mm: flange;
     * -62 mm: beyond the tip (flange back): flange */
    static const struct { double y; int zone; } want[] = {
        {0.030, RW_WHEEL_ZONE_TREAD}, {-0.025, RW_WHEEL_ZONE_TREAD}, {-0.032, RW_WHEEL_ZONE_FLANGE_ROOT},
        {-0.045, RW_WHEEL_ZONE_FLANGE}, {-0.062, RW_WHEEL_ZONE_FLANGE}};
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        double sq;
        assert_int_equal(rw_profile_arc_at_y(p, want[i].y, &sq), 0);
        assert_int_equal(rw_rcf_wheel_zone(p, sq), want[i].zone);
    }
    assert_string_equal(rw_wheel_zone_names[RW_WHEEL_ZONE_FLANGE_ROOT], "flange_root");
    rw_profile_free(p);
}


/* ---- distributions of the risk indices ---------------------------------------------- */

static void test_bins_by_hand(void **state)
{
    (void)state;
    /* FI_surf: (lo, hi] bins of 0.05 from -1.0, bin 20 = (-0.05, 0], so FI = 0 exactly is not in
     * a surface bin and any FI > 0 is */
    assert_int_equal(rw_rcf_fi_bin(0.0), 20);
    assert_int_equal(rw_rcf_fi_bin(1e-12), 21);
    assert_int_equal(rw_rcf_fi_bin(-1e-12), 20);
    assert_int_equal(rw_rcf_fi_bin(-1.0), 0);
    assert_int_equal(rw_rcf_fi_bin(-7.0), 0);
    assert_int_equal(rw_rcf_fi_bin(-0.999), 1);
    assert_int_equal(rw_rcf_fi_bin(0.099204), 22); /* (0.05, 0.10] */
    assert_int_equal(rw_rcf_fi_bin(0.59), 32);
    assert_int_equal(rw_rcf_fi_bin(0.61), 33);
    /* p0/k: 0.25 wide from 0; 3.0 / 0.25 = 12 -> (2.75, 3.0] = bin 11; 3.1 -> (3.0, 3.25] = 12 */
    assert_int_equal(rw_rcf_load_bin(3.0), 11);
    assert_int_equal(rw_rcf_load_bin(3.1), 12);
    assert_int_equal(rw_rcf_load_bin(6.631456), 26);
    assert_int_equal(rw_rcf_load_bin(0.0), 0);
    assert_int_equal(rw_rcf_load_bin(19.9), 79);
    assert_int_equal(rw_rcf_load_bin(25.0), 80);
    /* mu_eff: 0.02 wide; full slip at mu = 0.4 stays in (0.38, 0.40] whichever way it rounds */
    assert_int_equal(rw_rcf_mu_bin(0.4), 19);
    assert_int_equal(rw_rcf_mu_bin(0.4 * (1.0 + 4e-16)), 19);
    assert_int_equal(rw_rcf_mu_bin(0.4 * (1.0 - 4e-16)), 19);
    assert_int_equal(rw_rcf_mu_bin(0.41), 20);
    assert_int_equal(rw_rcf_mu_bin(0.0), 0);
    assert_int_equal(rw_rcf_mu_bin(1.5), 40);
    double lo, hi;
    assert_int_equal(rw_rcf_bin_edges(0, 20, &lo, &hi), 0);
    assert_close(lo, -0.05, 1e-12, 0);
    assert_close(hi, 0.0, 0, 1e-15);
    assert_int_equal(rw_rcf_bin_edges(0, 0, &lo, &hi), 0);
    assert_true(isinf(lo) && lo < 0);
    assert_close(hi, -1.0, 0, 0);
    assert_int_equal(rw_rcf_bin_edges(0, 33, &lo, &hi), 0);
    assert_close(lo, 0.6, 1e-12, 0);
    assert_true(isinf(hi));
    assert_int_equal(rw_rcf_bin_edges(1, 26, &lo, &hi), 0);
    assert_close(lo, 6.5, 0, 0);
    assert_close(hi, 6.75, 0, 0);
    assert_int_equal(rw_rcf_bin_edges(2, 40, &lo, &hi), 0);
    assert_close(lo, 0.8, 1e-12, 0);
    assert_true(isinf(hi));
    assert_int_equal(rw_rcf_bin_edges(1, 81, &lo, &hi), RW_EINPUT);
    assert_int_equal(rw_rcf_bin_edges(3, 0, &lo, &hi), RW_EINPUT);
}

/* A uniform prescribed patch (one strip of 4 stick cells) so that only the state's forces,
 * patch and ds drive the risk indices. */
static void prescribed_patch(rw_fastsim_ws *ws)
{
    ws->dy = 2e-3;
    ws->y[0] = 0.0;
    ws->dx[0] = 2e-3;
    ws->ha[0] = 4e-3;
    for (int i = 0; i < 4; i++) {
        ws->pn[i] = 1.0e9;
        ws->px[i] = 1e8;
        ws->py[i] = 0.0;
        ws->sx[i] = ws->sy[i] = 0.0;
        ws->stick[i] = 1;
    }
}

static rw_contact_state risk_state(double N, double Fx, double Fy, double ds, double s_wheel)
{
    rw_contact_state st;
    memset(&st, 0, sizeof st);
    st.ds = ds;
    st.V = 10.0;
    st.rolling_radius = 0.33;
    st.s_wheel = s_wheel;
    st.s_rail = 0.030;
    st.N = N;
    st.a = 6e-3;
    st.b = 4e-3;
    st.Fx = Fx;
    st.Fy = Fy;
    return st;
}

static double dist_sum(const double *v, size_t n)
{
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
        s += v[i];
    return s;
}

static void test_distribution_by_hand(void **state)
{
    (void)state;
    rw_material wm, rm;
    steel(&wm, RW_MATERIAL_WHEEL); /* k 300 MPa, sigma_y 520 MPa */
    steel(&rm, RW_MATERIAL_RAIL);
    rm.shear_yield = 380e6;
    rm.yield_strength = 600e6;
    rw_wearacc_options o;
    rw_wearacc_options_default(&o);
    o.nx = 4;
    o.ny = 1;
    o.nwheels = 2;
    rw_wearacc *acc = NULL;
    assert_int_equal(rw_wearacc_new(&acc, &o, &wm, &rm), 0);
    assert_int_equal(rw_wearacc_begin_case(acc, 1.0, 1000.0), 0);
    rw_fastsim_ws *ws = rw_fastsim_ws_new(4, 1);
    assert_non_null(ws);
    prescribed_patch(ws);
    /* a = 6 mm, b = 4 mm: p0 = 3N / (2 pi a b); N = 1e5 -> p0 = 1.989437e9 Pa, N = 1e4 -> 1.989437e8 Pa
     *   A (300 m, s 50.05 mm): mu 0.25 -> FI = 0.25 - 0.150796 = +0.099204 surface; p0/k 6.631456
     *   B (200 m, s 60.05 mm): mu 0.10 -> FI = -0.050796, p0/k 6.63 > 4: subsurface
     *   C (500 m, s 50.05 mm): N 1e4, mu 0.10 -> FI = 0.1 - 1.507964 = -1.407964, p0/k 0.663: elastic
     *   rail (k 380 MPa, sigma_y 600 MPa): A FI = 0.25 - 0.191008 = 0.058992, p0/k 5.235 (surface),
     *   B -0.091008 and 5.235 > 4 (subsurface), C elastic; p0/sigma_y max 3.315728 */
    rw_contact_state A = risk_state(1e5, 2e4, 1.5e4, 300.0, 0.05005);
    rw_contact_state B = risk_state(1e5, 1e4, 0.0, 200.0, 0.06005);
    rw_contact_state C = risk_state(1e4, 0.0, -1e3, 500.0, 0.05005);
    rw_contact_state D = A; /* the other wheel, right rail */
    D.wheel = 1;
    D.side = 1;
    D.ds = 100.0;
    assert_int_equal(rw_wearacc_push_grid(acc, &A, ws), 0);
    assert_int_equal(rw_wearacc_push_grid(acc, &B, ws), 0);
    assert_int_equal(rw_wearacc_push_grid(acc, &C, ws), 0);
    assert_int_equal(rw_wearacc_push_grid(acc, &D, ws), 0);

    const rw_rcf_dist *d = rw_wearacc_wheel_dist(acc, 0);
    assert_non_null(d);
    /* the weights add up to the travelled distance, in every view */
    assert_close(d->weight, 1000.0, 0, 0);
    assert_close(d->contacts, 3.0, 0, 0);
    assert_close(dist_sum(d->fi, RW_RCF_FI_NBINS), 1000.0, 1e-15, 0);
    assert_close(dist_sum(d->load, RW_RCF_LOAD_NBINS), 1000.0, 1e-15, 0);
    assert_close(dist_sum(d->region, RW_SHAKEDOWN_NREGIONS), 1000.0, 1e-15, 0);
    assert_close(dist_sum(d->map, (size_t)RW_RCF_MU_NBINS * RW_RCF_LOAD_NBINS), 1000.0, 1e-15, 0);
    /* regions: elastic C 500 m, subsurface B 200 m, surface A 300 m -> shares 0.5 / 0.2 / 0.3 */
    assert_close(d->region[RW_SHAKEDOWN_ELASTIC], 500.0, 0, 0);
    assert_close(d->region[RW_SHAKEDOWN_SUBSURFACE], 200.0, 0, 0);
    assert_close(d->region[RW_SHAKEDOWN_SURFACE], 300.0, 0, 0);
    /* FI bins: A in (0.05, 0.10] = 22, B in (-0.10, -0.05] = 19, C below -1.0 = 0 */
    assert_close(d->fi[22], 300.0, 0, 0);
    assert_close(d->fi[19], 200.0, 0, 0);
    assert_close(d->fi[0], 500.0, 0, 0);
    /* the bins above FI = 0 hold exactly the surface-ratchetting running */
    assert_close(dist_sum(d->fi + 21, RW_RCF_FI_NBINS - 21), d->region[RW_SHAKEDOWN_SURFACE], 0, 0);
    /* p0/k bins: A and B in (6.5, 6.75] = 26, C in (0.5, 0.75] = 2 */
    assert_close(d->load[26], 500.0, 0, 0);
    assert_close(d->load[2], 500.0, 0, 0);
    /* map cells: A (0.24, 0.26] x 26, B (0.08, 0.10] x 26, C (0.08, 0.10] x 2 */
    assert_close(d->map[12 * RW_RCF_LOAD_NBINS + 26], 300.0, 0, 0);
    assert_close(d->map[4 * RW_RCF_LOAD_NBINS + 26], 200.0, 0, 0);
    assert_close(d->map[4 * RW_RCF_LOAD_NBINS + 2], 500.0, 0, 0);
    assert_close(d->fi_max, 0.099204, 1e-5, 0);
    assert_close(d->mu_at_fi_max, 0.25, 1e-14, 0);
    assert_close(d->load_at_fi_max, 6.631456, 1e-6, 0);
    assert_close(d->load_max, 6.631456, 1e-6, 0);
    assert_close(d->r_max, 3.825840, 1e-6, 0);

    /* left rail: the same contacts with the rail's k and sigma_y */
    const rw_rcf_dist *rl = rw_wearacc_rail_dist(acc, 0), *rr = rw_wearacc_rail_dist(acc, 1);
    assert_non_null(rl);
    assert_close(rl->weight, 1000.0, 0, 0);
    assert_close(rl->region[RW_SHAKEDOWN_SURFACE], 300.0, 0, 0);
    assert_close(rl->region[RW_SHAKEDOWN_SUBSURFACE], 200.0, 0, 0);
    assert_close(rl->region[RW_SHAKEDOWN_ELASTIC], 500.0, 0, 0);
    assert_close(rl->fi_max, 0.058992, 1e-4, 0);
    assert_close(rl->r_max, 3.315728, 1e-6, 0);
    assert_close(rl->fi[rw_rcf_fi_bin(0.058992)], 300.0, 0, 0); /* (0.05, 0.10] */
    assert_close(rl->load[20], 500.0, 0, 0);                    /* 5.235 in (5.0, 5.25] */
    /* the other wheel and the right rail saw D only */
    const rw_rcf_dist *d1 = rw_wearacc_wheel_dist(acc, 1);
    assert_close(d1->weight, 100.0, 0, 0);
    assert_close(d1->region[RW_SHAKEDOWN_SURFACE], 100.0, 0, 0);
    assert_close(rr->weight, 100.0, 0, 0);
    assert_null(rw_wearacc_wheel_dist(acc, 2));
    assert_null(rw_wearacc_rail_dist(acc, 2));

    /* where on the profile: bin of s = 50.05 mm has C elastic and A surface, 60.05 mm B */
    rw_wearacc_grid g = rw_wearacc_wheel_grid(acc);
    const double *rp = rw_wearacc_wheel_region_profile(acc, 0);
    assert_non_null(rp);
    size_t i50 = (size_t)((0.05005 - g.s0) / g.ds), i60 = (size_t)((0.06005 - g.s0) / g.ds);
    assert_close(rp[RW_SHAKEDOWN_ELASTIC * g.n + i50], 500.0, 0, 0);
    assert_close(rp[RW_SHAKEDOWN_SURFACE * g.n + i50], 300.0, 0, 0);
    assert_close(rp[RW_SHAKEDOWN_SUBSURFACE * g.n + i60], 200.0, 0, 0);
    assert_close(dist_sum(rp, RW_SHAKEDOWN_NREGIONS * g.n), 1000.0, 1e-15, 0);

    /* merge: A alone + (B, C, D) in another sink = all four */
    rw_wearacc *a1 = NULL, *a2 = NULL;
    assert_int_equal(rw_wearacc_new(&a1, &o, &wm, &rm), 0);
    assert_int_equal(rw_wearacc_new(&a2, &o, &wm, &rm), 0);
    assert_int_equal(rw_wearacc_begin_case(a1, 1.0, 1000.0), 0);
    assert_int_equal(rw_wearacc_begin_case(a2, 1.0, 1000.0), 0);
    assert_int_equal(rw_wearacc_push_grid(a1, &A, ws), 0);
    assert_int_equal(rw_wearacc_push_grid(a2, &B, ws), 0);
    assert_int_equal(rw_wearacc_push_grid(a2, &C, ws), 0);
    assert_int_equal(rw_wearacc_push_grid(a2, &D, ws), 0);
    assert_int_equal(rw_wearacc_merge(a1, a2), 0);
    assert_memory_equal(rw_wearacc_wheel_dist(a1, 0), d, sizeof *d);
    assert_memory_equal(rw_wearacc_rail_dist(a1, 0), rl, sizeof *rl);
    assert_memory_equal(rw_wearacc_wheel_region_profile(a1, 0), rp, RW_SHAKEDOWN_NREGIONS * g.n * sizeof(double));

    /* reset empties them */
    rw_wearacc_reset(acc);
    d = rw_wearacc_wheel_dist(acc, 0);
    assert_close(d->weight, 0.0, 0, 0);
    assert_true(isinf(d->fi_max) && d->fi_max < 0);
    assert_close(dist_sum(d->map, (size_t)RW_RCF_MU_NBINS * RW_RCF_LOAD_NBINS), 0.0, 0, 0);
    assert_close(dist_sum(rw_wearacc_wheel_region_profile(acc, 0), RW_SHAKEDOWN_NREGIONS * g.n), 0.0, 0, 0);

    /* rcf off: no distributions */
    rw_wearacc *off = NULL;
    o.rcf = 0;
    assert_int_equal(rw_wearacc_new(&off, &o, &wm, &rm), 0);
    assert_null(rw_wearacc_wheel_dist(off, 0));
    assert_null(rw_wearacc_rail_dist(off, 0));
    assert_null(rw_wearacc_wheel_region_profile(off, 0));
    rw_wearacc_free(off);
    rw_wearacc_free(a1);
    rw_wearacc_free(a2);
    rw_fastsim_ws_free(ws);
    rw_wearacc_free(acc);
}

/* The same contact states split into finer samples give the same distributions (FASTSIM
 * path, three different states, 10 x 10 m per 100 m and so on). */
static void test_distribution_sampling_invariance(void **state)
{
    (void)state;
    rw_material wm, rm;
    steel(&wm, RW_MATERIAL_WHEEL);
    steel(&rm, RW_MATERIAL_RAIL);
    rw_wearacc_options o;
    rw_wearacc_options_default(&o);
    rw_wearacc *a1 = NULL, *a2 = NULL;
    assert_int_equal(rw_wearacc_new(&a1, &o, &wm, &rm), 0);
    assert_int_equal(rw_wearacc_new(&a2, &o, &wm, &rm), 0);
    assert_int_equal(rw_wearacc_begin_case(a1, 1.0, 400.0), 0);
    assert_int_equal(rw_wearacc_begin_case(a2, 1.0, 400.0), 0);
    rw_contact_state st[3];
    for (int k = 0; k < 3; k++) {
        st[k] = risk_state(5e4 * (k + 1), -1e4 * (k + 1), 2e3 * k, 100.0 * (k + 1), 0.05 + 0.01 * k);
        st[k].mu = 0.35;
        st[k].xi = 2e-3 * (k + 1);
        st[k].eta = 1e-3;
        st[k].a = 5e-3;
        st[k].b = 4e-3 - 1e-3 * k;
    }
    /* one sample per state vs ten samples per state, interleaved */
    for (int k = 0; k < 3; k++)
        assert_int_equal(rw_wearacc_push(a1, &st[k]), 0);
    for (int r = 0; r < 10; r++)
        for (int k = 0; k < 3; k++) {
            rw_contact_state f = st[k];
            f.ds = st[k].ds / 10.0;
            assert_int_equal(rw_wearacc_push(a2, &f), 0);
        }
    const rw_rcf_dist *d1 = rw_wearacc_wheel_dist(a1, 0), *d2 = rw_wearacc_wheel_dist(a2, 0);
    assert_close(d1->weight, 600.0, 1e-15, 0);
    assert_close(d2->weight, 600.0, 1e-14, 0);
    for (int b = 0; b < RW_RCF_FI_NBINS; b++)
        assert_close(d2->fi[b], d1->fi[b], 1e-12, 1e-12);
    for (int b = 0; b < RW_RCF_LOAD_NBINS; b++)
        assert_close(d2->load[b], d1->load[b], 1e-12, 1e-12);
    for (int b = 0; b < RW_SHAKEDOWN_NREGIONS; b++)
        assert_close(d2->region[b], d1->region[b], 1e-12, 1e-12);
    for (size_t c = 0; c < (size_t)RW_RCF_MU_NBINS * RW_RCF_LOAD_NBINS; c++)
        assert_close(d2->map[c], d1->map[c], 1e-12, 1e-12);
    assert_close(d2->fi_max, d1->fi_max, 0, 0);
    assert_close(d2->r_max, d1->r_max, 0, 0);
    assert_close(d2->contacts, 10.0 * d1->contacts, 0, 0);
    const rw_rcf_dist *r1 = rw_wearacc_rail_dist(a1, 0), *r2 = rw_wearacc_rail_dist(a2, 0);
    for (int b = 0; b < RW_RCF_FI_NBINS; b++)
        assert_close(r2->fi[b], r1->fi[b], 1e-12, 1e-12);
    /* mu_eff = |(Fx, Fy)| / N: 0.2, sqrt(2e4^2 + 2e3^2)/1e5 = 0.200998, sqrt(3e4^2 + 4e3^2)/1.5e5 = 0.201770:
     * all in (0.20, 0.22] but the first, which sits on the edge 0.20 -> (0.18, 0.20] */
    double m19 = 0.0, m20 = 0.0;
    for (int b = 0; b < RW_RCF_LOAD_NBINS; b++) {
        m19 += d1->map[9 * RW_RCF_LOAD_NBINS + b];
        m20 += d1->map[10 * RW_RCF_LOAD_NBINS + b];
    }
    assert_close(m19, 100.0, 0, 0);
    assert_close(m20, 500.0, 1e-15, 0);
    rw_wearacc_free(a1);
    rw_wearacc_free(a2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_point_functions),
        cmocka_unit_test(test_single_contact_by_hand),
        cmocka_unit_test(test_wear_off_rule),
        cmocka_unit_test(test_step_invariance),
        cmocka_unit_test(test_sampling_invariance),
        cmocka_unit_test(test_risk_regions),
        cmocka_unit_test(test_wheel_zones),
        cmocka_unit_test(test_bins_by_hand),
        cmocka_unit_test(test_distribution_by_hand),
        cmocka_unit_test(test_distribution_sampling_invariance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
