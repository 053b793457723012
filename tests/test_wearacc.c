/* Tests for the damage sink: conservation of the removed volume, a hand-computed
 * constant-creepage wear rate on prescribed cells, the full-slip FASTSIM limit,
 * arc-length mapping, operating-case weights, rail sums over wheels, different laws
 * for wheel and rail, invariance to the sampling distance, clipping and merging. */
#include "rw_test_support.h"

#include <math.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/fastsim.h"
#include "railwear/hertz.h"
#include "railwear/material.h"
#include "railwear/profile.h"
#include "railwear/wrgeom.h"
#include "railwear/wearacc.h"
#include "railwear/wearlaw.h"

/* Steels with the defaults of the schema (usfd, rho 7850) and k = 300 MPa. */
static void material(rw_material *m, int kind, double hb)
{
    memset(m, 0, sizeof *m);
    m->kind = kind;
    m->hardness = hb;
    m->density = 7850.0;
    m->youngs_modulus = 210e9;
    m->poisson = 0.283;
    m->yield_strength = 520e6;
    m->shear_yield = 300e6;
    rw_rcf_law law = RW_RCF_LAW_INIT;
    m->rcf = law;
    rw_wearlaw_params_default(&m->wear);
}

/* Prescribe a uniform patch: ny strips of width dy centred on y = 0, nx cells of
 * length dx each, every cell in slip with |p_t| = pt (along x) and |s| = s (along x). */
static void prescribe(rw_fastsim_ws *ws, double dx, double dy, double pn, double pt, double s)
{
    ws->dy = dy;
    for (int j = 0; j < ws->ny; j++) {
        ws->y[j] = (j + 0.5 - 0.5 * ws->ny) * dy;
        ws->dx[j] = dx;
        ws->ha[j] = 0.5 * dx * ws->nx;
        for (int i = 0; i < ws->nx; i++) {
            size_t c = (size_t)j * ws->nx + i;
            ws->pn[c] = pn;
            ws->px[c] = -pt;
            ws->py[c] = 0.0;
            ws->sx[c] = s;
            ws->sy[c] = 0.0;
            ws->stick[c] = 0;
        }
    }
}

static rw_contact_state base_state(void)
{
    rw_contact_state st;
    memset(&st, 0, sizeof st);
    st.wheel = 0;
    st.side = 0;
    st.ds = 1000.0;
    st.s_wheel = 0.050;
    st.s_rail = 0.040;
    st.rolling_radius = 0.33;
    st.V = 10.0;
    st.N = 5e4;
    st.a = 5e-3;
    st.b = 1e-3;
    st.mu = 0.3;
    st.Fx = -1.5e4;
    st.temperature = 20.0;
    return st;
}

static double sum(const double *v, size_t n)
{
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
        s += v[i];
    return s;
}

static void test_hand_wear_rate(void **state)
{
    (void)state;
    rw_material wm, rm;
    material(&wm, RW_MATERIAL_WHEEL, 289);
    material(&rm, RW_MATERIAL_RAIL, 278);
    rw_wearacc_options o;
    rw_wearacc_options_default(&o);
    o.nx = 10;
    o.ny = 1;
    rw_wearacc *acc = NULL;
    assert_int_equal(rw_wearacc_new(&acc, &o, &wm, &rm), 0);
    assert_int_equal(rw_wearacc_begin_case(acc, 1.0, 500.0), 0);
    rw_fastsim_ws *ws = rw_fastsim_ws_new(10, 1);
    assert_non_null(ws);
    /* Constant creepage in full slip: p_n = 1000 MPa, mu = 0.3 -> |p_t| = 300 MPa,
     * slip |s| = 0.05 m/s (xi = 0.005 at V = 10 m/s), 10 cells of 1 mm (2a = 10 mm),
     * one strip of width 2 mm.
     *   I_w = 3e8 * 0.05 / 10 = 1.5e6 Pa = 1.5 N/mm^2 < 10.4 -> K_w = 5.3 * 1.5 = 7.95 ug/(m mm^2)
     *   delta = 7.95 / 7850 = 1.012739e-3 mm/m = 1.012739e-6 m/m per cell
     *   sum_x delta dx = 1.012739e-6 * 0.010 = 1.012739e-8 m
     *   wheel: / (2 pi 0.33) = / 2.073451 -> 4.884317e-9 m per m travelled;
     *          * ds 1000 m -> 4.884317e-6 m over the strip [49, 51] mm of the wheel
     *   rail:  / l_track 500 -> 2.025478e-11 * 1000 = 2.025478e-8 m over [39, 41] mm */
    prescribe(ws, 1e-3, 2e-3, 1e9, 3e8, 0.05);
    rw_contact_state st = base_state();
    assert_int_equal(rw_wearacc_push_grid(acc, &st, ws), 0);
    rw_wearacc_grid g = rw_wearacc_wheel_grid(acc);
    const double *d = rw_wearacc_wheel_depth(acc, 0);
    assert_close(g.ds, 1e-4, 1e-12, 0);
    size_t i49 = (size_t)llround((0.049 - g.s0) / g.ds);
    assert_close(d[i49 + 5], 4.884317e-6, 1e-6, 0);
    assert_close(d[i49], 4.884317e-6, 1e-6, 0);
    assert_close(d[i49 + 19], 4.884317e-6, 1e-6, 0);
    assert_close(d[i49 - 1], 0.0, 0, 1e-20);
    assert_close(d[i49 + 20], 0.0, 0, 1e-20);
    const double *r = rw_wearacc_rail_depth(acc, 0);
    size_t i39 = (size_t)llround((0.039 - g.s0) / g.ds);
    assert_close(r[i39 + 10], 2.025478e-8, 1e-6, 0);
    assert_close(sum(rw_wearacc_rail_depth(acc, 1), rw_wearacc_rail_grid(acc).n), 0.0, 0, 0);
    /* A hot wheel (the thermal sink sets the density at the tread temperature):
     * the same mass loss is a deeper wheel wear, 7850 / 7655.494 = 1.025407 x,
     * the rail is untouched.  A second identical push adds 4.884317e-6 * 1.025407. */
    st.density = 7655.494;
    assert_int_equal(rw_wearacc_push_grid(acc, &st, ws), 0);
    assert_close(d[i49 + 5], 4.884317e-6 * (1.0 + 7850.0 / 7655.494), 1e-6, 0);
    assert_close(r[i39 + 10], 2.0 * 2.025478e-8, 1e-6, 0);
    rw_fastsim_ws_free(ws);
    rw_wearacc_free(acc);
}

static void test_volume_conservation(void **state)
{
    (void)state;
    rw_material wm, rm;
    material(&wm, RW_MATERIAL_WHEEL, 289);
    material(&rm, RW_MATERIAL_RAIL, 278);
    rw_wearacc_options o;
    rw_wearacc_options_default(&o);
    o.nx = 7;
    o.ny = 9;
    rw_wearacc *acc = NULL;
    assert_int_equal(rw_wearacc_new(&acc, &o, &wm, &rm), 0);
    assert_int_equal(rw_wearacc_begin_case(acc, 1.0, 250.0), 0);
    rw_fastsim_ws *ws = rw_fastsim_ws_new(7, 9);
    /* strips of 0.737 mm (not a multiple of the 0.1 mm bin), cells in different regimes */
    prescribe(ws, 0.9e-3, 0.737e-3, 1e9, 3e8, 0.05);
    double expect_w = 0.0, expect_r = 0.0, moment = 0.0;
    for (int j = 0; j < 9; j++)
        for (int i = 0; i < 7; i++) {
            size_t c = (size_t)j * 7 + i;
            double s = 0.01 * (1 + i + 2 * j); /* 0.01 .. 0.23 m/s */
            ws->sx[c] = s;
            /* hand law: I_w = 3e8 s / 10 * 1e-6 = 30 s N/mm^2 */
            double iw = 30.0 * s, kw = iw < 10.4 ? 5.3 * iw : (iw <= 77.2 ? 55.1 : 61.9 * iw - 4723.0);
            double v = kw * 1e-3 / 7850.0 * 0.9e-3 * 0.737e-3 * 1000.0; /* delta dx dy ds */
            expect_w += v / (2.0 * M_PI * 0.33);
            expect_r += v / 250.0;
            moment += v / (2.0 * M_PI * 0.33) * ws->y[j];
        }
    rw_contact_state st = base_state();
    assert_int_equal(rw_wearacc_push_grid(acc, &st, ws), 0);
    st.wheel = 3;
    st.s_wheel = 0.0801;
    assert_int_equal(rw_wearacc_push_grid(acc, &st, ws), 0);
    rw_wearacc_grid g = rw_wearacc_wheel_grid(acc), gr = rw_wearacc_rail_grid(acc);
    double vw0 = sum(rw_wearacc_wheel_depth(acc, 0), g.n) * g.ds;
    double vw3 = sum(rw_wearacc_wheel_depth(acc, 3), g.n) * g.ds;
    double vr = sum(rw_wearacc_rail_depth(acc, 0), gr.n) * gr.ds;
    assert_close(vw0, expect_w, 1e-12, 0);
    assert_close(vw3, expect_w, 1e-12, 0);
    /* rail: both wheels ran on the left rail -> twice */
    assert_close(vr, 2.0 * expect_r, 1e-12, 0);
    rw_wearacc_stats stt;
    rw_wearacc_get_stats(acc, &stt);
    assert_close(stt.volume_wheel, 2.0 * expect_w, 1e-12, 0);
    assert_close(stt.clipped_wheel, 0.0, 0, 0);
    /* centre of mass of wheel 3 at s_wheel + the strip-weighted mean of y (002 eq. 22) */
    const double *d3 = rw_wearacc_wheel_depth(acc, 3);
    double m1 = 0.0;
    for (size_t i = 0; i < g.n; i++)
        m1 += d3[i] * (g.s0 + (i + 0.5) * g.ds);
    /* within the bin quantisation (partial bins are represented by their centres) */
    assert_close(m1 / sum(d3, g.n), 0.0801 + moment / expect_w, 0, 0.1 * g.ds);
    rw_fastsim_ws_free(ws);
    rw_wearacc_free(acc);
}

static void test_fastsim_full_slip(void **state)
{
    (void)state;
    rw_material wm, rm;
    material(&wm, RW_MATERIAL_WHEEL, 289);
    material(&rm, RW_MATERIAL_RAIL, 278);
    rw_wearacc_options o;
    rw_wearacc_options_default(&o);
    o.nx = 40;
    o.ny = 40;
    o.rcf = 0;
    rw_wearacc *acc = NULL;
    assert_int_equal(rw_wearacc_new(&acc, &o, &wm, &rm), 0);
    assert_int_equal(rw_wearacc_begin_case(acc, 1.0, 1000.0), 0);
    /* Full slip with a pure longitudinal creepage: a = b = 5 mm, N = 1e5 N, mu = 0.2,
     * xi = 0.02 (saturation near 3 mu N / (G a b C11) ~ 0.007).  The friction power
     * density |p_t||s| then integrates to mu N xi V (the elastic correction of the slip
     * telescopes to ~0 along each strip), and with p0 = 3N/(2 pi a b) = 1.91e9 Pa every
     * cell has I_w <= mu p0 xi = 7.6 N/mm^2 < 10.4: mild USFD, K = 5.3 I_w.  So
     *   int delta dA = 5.3e-3/rho * 1e-6 * mu N xi = 5.3e-9 * 0.2 * 1e5 * 0.02 / 7850
     *                = 2.700637e-10 m^3 per m rolled;
     * wheel volume per section after ds = 100 m: * 100 / (2 pi 0.46) = 9.343907e-9 m^2. */
    rw_contact_state st = base_state();
    st.a = st.b = 5e-3;
    st.N = 1e5;
    st.mu = 0.2;
    st.xi = 0.02;
    st.V = 20.0;
    st.ds = 100.0;
    st.rolling_radius = 0.46;
    st.s_wheel = 0.1;
    st.s_rail = 0.06;
    assert_int_equal(rw_wearacc_push(acc, &st), 0);
    rw_wearacc_grid g = rw_wearacc_wheel_grid(acc);
    double vw = sum(rw_wearacc_wheel_depth(acc, 0), g.n) * g.ds;
    print_message("full slip: wheel section volume %.6e m^2, analytic %.6e (%.2f %%)\n", vw, 9.343907e-9,
                  100.0 * (vw / 9.343907e-9 - 1.0));
    assert_close(vw, 9.343907e-9, 0.03, 0);
    rw_wearacc_stats stt;
    rw_wearacc_get_stats(acc, &stt);
    assert_int_equal(stt.solved, 1);
    assert_close(stt.cells, 1600.0, 0, 0.5);
    /* no load: counted, nothing accumulated */
    st.N = 0.0;
    assert_int_equal(rw_wearacc_push(acc, &st), 0);
    rw_wearacc_get_stats(acc, &stt);
    assert_int_equal(stt.pushes, 2);
    assert_int_equal(stt.solved, 1);
    rw_wearacc_free(acc);
    /* damage.tangential: fastrip - the same state on FaStrip (fastrip.h), whose slip zone
       lies on the bound: the analytic volume within 0.5 % */
    o.tangential = RW_WEARACC_FASTRIP;
    assert_int_equal(rw_wearacc_new(&acc, &o, &wm, &rm), 0);
    assert_int_equal(rw_wearacc_begin_case(acc, 1.0, 1000.0), 0);
    st.N = 1e5;
    assert_int_equal(rw_wearacc_push(acc, &st), 0);
    double vf = sum(rw_wearacc_wheel_depth(acc, 0), g.n) * g.ds;
    print_message("full slip, FaStrip: wheel section volume %.6e m^2 (%.2f %%)\n", vf,
                  100.0 * (vf / 9.343907e-9 - 1.0));
    assert_close(vf, 9.343907e-9, 0.005, 0);
    rw_wearacc_free(acc);
}

/* damage.pressure_cut: hardness (HZ-P).  N = 5e4 N on a = 5, b = 1 mm gives p0 = 4.77 GPa,
 * above the softer body's 254 HB = 2.49 GPa: the patch widens and no cell carries more
 * than the hardness.  In full slip at mu 0.1, xi 0.04 every cut cell has
 * I_w <= mu p_c xi = 9.96 N/mm^2 < 10.4 (mild), so the wear volume is the mild law's
 * 5.3 I_w integrated: 5.3e-9 mu N xi / rho per m rolled whatever the pressure shape,
 *   = 5.3e-9 * 0.1 * 5e4 * 0.04 / 7850 * 100 m / (2 pi 0.46) = 4.671954e-9 m^2.
 * Without the cut the central cells reach 19 N/mm^2 (severe, K 55.1 < 5.3 I_w). */
static void test_pressure_cut(void **state)
{
    (void)state;
    rw_material wm, rm;
    material(&wm, RW_MATERIAL_WHEEL, 254);
    material(&rm, RW_MATERIAL_RAIL, 280);
    rw_wearacc_options o;
    rw_wearacc_options_default(&o);
    assert_int_equal(o.pressure_cut, RW_WEARACC_CUT_HARDNESS); /* the default */
    o.nx = 40;
    o.ny = 40;
    o.rcf = 0;
    rw_contact_state st = base_state();
    st.N = 5e4;
    st.mu = 0.1;
    st.xi = 0.04;
    st.V = 20.0;
    st.ds = 100.0;
    st.rolling_radius = 0.46;
    st.s_wheel = 0.1;
    st.s_rail = 0.06;
    double vol[2];
    for (int cut = 0; cut < 2; cut++) {
        o.pressure_cut = cut ? RW_WEARACC_CUT_HARDNESS : RW_WEARACC_CUT_NONE;
        rw_wearacc *acc = NULL;
        assert_int_equal(rw_wearacc_new(&acc, &o, &wm, &rm), 0);
        assert_int_equal(rw_wearacc_begin_case(acc, 1.0, 1000.0), 0);
        assert_int_equal(rw_wearacc_push(acc, &st), 0);
        rw_wearacc_grid g = rw_wearacc_wheel_grid(acc);
        vol[cut] = sum(rw_wearacc_wheel_depth(acc, 0), g.n) * g.ds;
        rw_wearacc_stats stt;
        rw_wearacc_get_stats(acc, &stt);
        assert_int_equal(stt.cut, (size_t)cut);
        rw_wearacc_free(acc);
    }
    print_message("pressure cut: wheel section volume %.6e m^2 (mild analytic 4.671954e-9, %.2f %%), "
                  "uncut %.6e\n", vol[1], 100.0 * (vol[1] / 4.671954e-9 - 1.0), vol[0]);
    assert_close(vol[1], 4.671954e-9, 0.03, 0);
    assert_true(vol[0] < 0.9 * vol[1]); /* the uncut centre is severe */
    /* the pressure of the cut patch: no cell above the hardness, the total N */
    rw_fastsim_ws *ws = rw_fastsim_ws_new(40, 40);
    double s;
    const double p0 = 1.5 * st.N / (M_PI * st.a * st.b), pc = 254 * RW_HB_TO_PA;
    assert_int_equal(rw_hertz_cut_scale(pc / p0, &s), 0);
    double y[40], ha[40], pk[40], as = st.a * s, bs = st.b * s;
    for (int j = 0; j < 40; j++) {
        double eta = (j + 0.5) / 20.0 - 1.0, u = sqrt(1.0 - eta * eta);
        y[j] = eta * bs;
        ha[j] = as * u;
        pk[j] = fmin(s * p0 * u, pc);
    }
    rw_fastsim_input in = RW_FASTSIM_INPUT_INIT;
    in.a = as;
    in.b = bs;
    in.G = 8.2e10;
    in.nu = 0.283;
    in.N = st.N;
    in.mu = 0.1;
    in.V = 20.0;
    rw_fastsim_patch pt = {40, 2.0 * bs / 40, y, ha, pk, NULL, NULL, as, bs};
    rw_fastsim_result res;
    assert_int_equal(rw_fastsim_solve_patch(ws, &in, &pt, &res), 0);
    double pmax = 0.0, total = 0.0;
    for (int j = 0; j < 40; j++)
        for (int i = 0; i < 40; i++) {
            pmax = fmax(pmax, ws->pn[(size_t)j * 40 + i]);
            total += ws->pn[(size_t)j * 40 + i] * ws->dx[j] * ws->dy;
        }
    print_message("pressure cut: s = %.4f, p_max %.4g Pa (hardness %.4g), total %.6g N\n", s, pmax, pc, total);
    assert_close(total, st.N, 1e-9, 0);
    assert_true(pmax < 1.02 * pc);
    rw_fastsim_ws_free(ws);
}

static void test_sampling_invariance_and_cases(void **state)
{
    (void)state;
    rw_material wm, rm;
    material(&wm, RW_MATERIAL_WHEEL, 289);
    material(&rm, RW_MATERIAL_RAIL, 278);
    rw_wearacc_options o;
    rw_wearacc_options_default(&o);
    o.nx = 12;
    o.ny = 12;
    rw_wearacc *a1 = NULL, *a2 = NULL;
    assert_int_equal(rw_wearacc_new(&a1, &o, &wm, &rm), 0);
    assert_int_equal(rw_wearacc_new(&a2, &o, &wm, &rm), 0);
    rw_contact_state st = base_state();
    st.a = 6e-3;
    st.b = 4e-3;
    st.N = 6e4;
    st.xi = 1e-3;
    st.eta = -2e-3;
    st.phi = 0.5;
    st.V = 12.0;
    /* 10 samples of 100 m against 1000 samples of 1 m: same distance, same state */
    assert_int_equal(rw_wearacc_begin_case(a1, 1.0, 1000.0), 0);
    assert_int_equal(rw_wearacc_begin_case(a2, 1.0, 1000.0), 0);
    st.ds = 100.0;
    for (int k = 0; k < 10; k++)
        assert_int_equal(rw_wearacc_push(a1, &st), 0);
    st.ds = 1.0;
    for (int k = 0; k < 1000; k++)
        assert_int_equal(rw_wearacc_push(a2, &st), 0);
    rw_wearacc_grid g = rw_wearacc_wheel_grid(a1);
    const double *d1 = rw_wearacc_wheel_depth(a1, 0), *d2 = rw_wearacc_wheel_depth(a2, 0);
    const double *c1 = rw_wearacc_wheel_crack(a1, 0), *c2 = rw_wearacc_wheel_crack(a2, 0);
    double m = 0.0;
    for (size_t i = 0; i < g.n; i++)
        m = fmax(m, d1[i]);
    assert_true(m > 0.0);
    for (size_t i = 0; i < g.n; i++) {
        assert_close(d2[i], d1[i], 1e-9, 1e-12 * m);
        assert_close(c2[i], c1[i], 1e-9, 1e-30);
    }
    /* weighted cases (002 eq. 26): L = 0.25 * 100 + 0.75 * 200 = 175 m; the rail divides
     * by each case's own length */
    rw_wearacc_reset(a1);
    assert_int_equal(rw_wearacc_begin_case(a1, 0.25, 100.0), 0);
    st.ds = 10.0;
    assert_int_equal(rw_wearacc_push(a1, &st), 0);
    assert_int_equal(rw_wearacc_begin_case(a1, 0.75, 200.0), 0);
    assert_int_equal(rw_wearacc_push(a1, &st), 0);
    assert_close(rw_wearacc_represented_length(a1), 175.0, 1e-15, 0);
    rw_wearacc_reset(a2);
    assert_int_equal(rw_wearacc_begin_case(a2, 1.0, 100.0), 0);
    assert_int_equal(rw_wearacc_push(a2, &st), 0);
    rw_wearacc_grid gr = rw_wearacc_rail_grid(a1);
    double vw1 = sum(rw_wearacc_wheel_depth(a1, 0), g.n), vw2 = sum(rw_wearacc_wheel_depth(a2, 0), g.n);
    double vr1 = sum(rw_wearacc_rail_depth(a1, 0), gr.n), vr2 = sum(rw_wearacc_rail_depth(a2, 0), gr.n);
    assert_close(vw1, (0.25 + 0.75) * vw2, 1e-12, 0);
    assert_close(vr1, (0.25 + 0.75 * 100.0 / 200.0) * vr2, 1e-12, 0);
    /* merge: a2 into a1 adds */
    assert_int_equal(rw_wearacc_merge(a1, a2), 0);
    assert_close(sum(rw_wearacc_wheel_depth(a1, 0), g.n), vw1 + vw2, 1e-12, 0);
    assert_close(rw_wearacc_represented_length(a1), 275.0, 1e-15, 0);
    /* mean over wheels 0 and 1 (wheel 1 empty) is half */
    double mean[4000];
    assert_true(g.n <= 4000);
    int wl[2] = {0, 1};
    assert_int_equal(rw_wearacc_wheel_mean(a1, wl, 2, 0, mean), 0);
    assert_close(sum(mean, g.n), 0.5 * (vw1 + vw2), 1e-12, 0);
    rw_wearacc_free(a1);
    rw_wearacc_free(a2);
}

static void test_wheel_rail_laws_differ(void **state)
{
    (void)state;
    rw_material wm, rm;
    material(&wm, RW_MATERIAL_WHEEL, 289);
    material(&rm, RW_MATERIAL_RAIL, 278);
    wm.wear.law = RW_WEARLAW_USFD_HR_TEMP;
    rm.wear.law = RW_WEARLAW_USFD_HR_TEMP;
    rw_wearlaw_hrtemp hw = RW_WEARLAW_HRTEMP_WHEEL_INIT, hrl = RW_WEARLAW_HRTEMP_RAIL_INIT;
    wm.wear.hr_temp = hw;
    rm.wear.hr_temp = hrl;
    rw_wearacc_options o;
    rw_wearacc_options_default(&o);
    o.nx = 10;
    o.ny = 1;
    o.hardness_ratio = 0.96;
    o.ambient_temperature = -40.0;
    rw_wearacc *acc = NULL;
    assert_int_equal(rw_wearacc_new(&acc, &o, &wm, &rm), 0);
    assert_int_equal(rw_wearacc_begin_case(acc, 1.0, 500.0), 0);
    rw_fastsim_ws *ws = rw_fastsim_ws_new(10, 1);
    prescribe(ws, 1e-3, 2e-3, 1e9, 3e8, 0.05); /* I_w = 1.5 N/mm^2 (see test_hand_wear_rate) */
    rw_contact_state st = base_state();
    assert_int_equal(rw_wearacc_push_grid(acc, &st, ws), 0);
    /* 000 at Hr 0.96, T = -40 degC (worked in test_wearlaw):
     *   wheel K = 1.263129 * 1.759720 * 5.1135 * 1.5 = 17.04907 ug/(m mm^2)
     *   rail  K = 0.893034 * 3.814191 * 1.8111 * 1.5 = 9.253459 ug/(m mm^2)
     *   wheel depth = 17.04907e-3/7850 * 0.01 / (2 pi 0.33) * 1000 = 1.047460e-5 m
     *   rail  depth = 9.253459e-3/7850 * 0.01 / 500 * 1000 = 2.357569e-8 m */
    rw_wearacc_grid g = rw_wearacc_wheel_grid(acc);
    size_t i50 = (size_t)llround((0.0500 - g.s0) / g.ds);
    size_t i40 = (size_t)llround((0.0400 - g.s0) / g.ds);
    assert_close(rw_wearacc_wheel_depth(acc, 0)[i50], 1.047460e-5, 2e-6, 0);
    assert_close(rw_wearacc_rail_depth(acc, 0)[i40], 2.357569e-8, 2e-6, 0);
    /* ambient temperature back to 20 degC: f(T) = 1 */
    rw_wearacc_reset(acc);
    assert_int_equal(rw_wearacc_begin_case(acc, 1.0, 500.0), 0);
    rw_wearacc_set_ambient_temperature(acc, 20.0);
    assert_int_equal(rw_wearacc_push_grid(acc, &st, ws), 0);
    assert_close(rw_wearacc_wheel_depth(acc, 0)[i50], 1.047460e-5 / 1.759720, 2e-6, 0);
    rw_fastsim_ws_free(ws);
    rw_wearacc_free(acc);
}

static void test_errors_and_clipping(void **state)
{
    (void)state;
    rw_material wm, rm;
    material(&wm, RW_MATERIAL_WHEEL, 289);
    material(&rm, RW_MATERIAL_RAIL, 278);
    rw_wearacc_options o;
    rw_wearacc_options_default(&o);
    o.nx = 10;
    o.ny = 1;
    o.nwheels = 2;
    rw_wearacc *acc = NULL;
    assert_int_equal(rw_wearacc_new(&acc, &o, &wm, &rm), 0);
    rw_fastsim_ws *ws = rw_fastsim_ws_new(10, 1);
    prescribe(ws, 1e-3, 2e-3, 1e9, 3e8, 0.05);
    rw_contact_state st = base_state();
    /* no begin_case yet */
    assert_int_equal(rw_wearacc_push_grid(acc, &st, ws), RW_EINPUT);
    assert_int_equal(rw_wearacc_begin_case(acc, 1.0, 0.0), RW_EINPUT);
    assert_int_equal(rw_wearacc_begin_case(acc, 1.0, 100.0), 0);
    st.wheel = 2;
    assert_int_equal(rw_wearacc_push_grid(acc, &st, ws), RW_EINPUT);
    st.wheel = 1;
    /* half of the strip [-0.5, 1.5] mm lies before the grid start */
    st.s_wheel = 0.5e-3;
    assert_int_equal(rw_wearacc_push_grid(acc, &st, ws), 0);
    rw_wearacc_stats stt;
    rw_wearacc_get_stats(acc, &stt);
    rw_wearacc_grid g = rw_wearacc_wheel_grid(acc);
    double kept = sum(rw_wearacc_wheel_depth(acc, 1), g.n) * g.ds;
    assert_close(stt.clipped_wheel, 0.25 * stt.volume_wheel, 1e-12, 0);
    assert_close(kept + stt.clipped_wheel, stt.volume_wheel, 1e-12, 0);
    rw_fastsim_ws_free(ws);
    rw_wearacc_free(acc);
    rw_wearacc_free(NULL);
}


/* Kik-Piotrowski patches in the sink (wearacc.h, CONTACT MODEL): on S1002 / UIC60 at a
 * tread (y = 0) and a flange contact (y = 7 mm, yaw 16.8 mrad, Manchester) the
 * removed volume equals the depth integrated over the grids, the wear lies on the
 * patch's own arc lengths, and its total is the Hertz sink's within what the patch shapes
 * differ by; without profiles the KP sink is the Hertz sink exactly. */
/* The state of the left wheel of the Manchester case (y, yaw) carrying N, with its Hertz
 * ellipse and the two profiles. */
static rw_contact_state manchester_state(const rw_wrgeom *g, double y, double yaw, double N, const rw_profile *w,
                                         const rw_profile *r)
{
    rw_wrgeom_state gs;
    assert_int_equal(rw_wrgeom_solve(g, y, yaw, &gs), 0);
    const rw_wrgeom_point *p = &gs.side[0].p[0]; /* left wheel: flange at y > 0 */
    rw_elastic el;
    assert_int_equal(rw_hertz_elastic(&el, 210e9, 0.283, 210e9, 0.283), 0);
    double A, B;
    assert_int_equal(rw_hertz_curvatures(&A, &B, p->rolling_radius, 1.0 / p->curv_wheel, 1.0 / p->curv_rail,
                                         p->contact_angle), 0);
    rw_hertz h;
    assert_int_equal(rw_hertz_solve(&h, N, A, B, el.Estar), 0);
    rw_contact_state st = base_state();
    st.s_wheel = p->s_wheel;
    st.s_rail = p->s_rail;
    st.contact_angle = p->contact_angle;
    st.rolling_radius = p->rolling_radius;
    st.N = N;
    st.a = h.a;
    st.b = h.b;
    st.penetration = h.delta;
    st.xi = 2e-3;
    st.eta = 3e-3;
    st.phi = -sin(p->contact_angle) / p->rolling_radius;
    st.wheel_profile = w;
    st.rail_profile = r;
    return st;
}

/* The Manchester profiles (S1002 / UIC60, no inclination), their contact geometry and
 * the two materials. */
typedef struct manchester_fixture {
    rw_material wm, rm;
    rw_profile *w, *r;
    rw_wrgeom *g;
} manchester_fixture;

static void manchester_open(manchester_fixture *f, double wheel_hb, double rail_hb)
{
    material(&f->wm, RW_MATERIAL_WHEEL, wheel_hb);
    material(&f->rm, RW_MATERIAL_RAIL, rail_hb);
    f->w = f->r = NULL;
    f->g = NULL;
    assert_int_equal(rw_profile_load(&f->w, rw_test_reference_path("profiles/CONTACT_MBench_S1002_v3.prw"),
                                     RW_PROFILE_WHEEL), 0);
    assert_int_equal(rw_profile_load(&f->r, rw_test_reference_path("profiles/CONTACT_MBench_UIC60_v3.prr"),
                                     RW_PROFILE_RAIL), 0);
    rw_wrgeom_params par = RW_WRGEOM_PARAMS_INIT;
    par.inclination = 0.0;
    assert_int_equal(rw_wrgeom_new(&f->g, f->w, f->w, f->r, f->r, &par), 0);
}

static void manchester_close(manchester_fixture *f)
{
    rw_wrgeom_free(f->g);
    rw_profile_free(f->w);
    rw_profile_free(f->r);
}

static void test_kp_patches(void **state)
{
    (void)state;
    manchester_fixture f;
    manchester_open(&f, 289, 278);
    const double ys[2] = {0.0, 7e-3}, yaws[2] = {0.0, 16.8e-3}, Ns[2] = {1e4, 1.4e4};
    for (int c = 0; c < 2; c++) {
        rw_contact_state st = manchester_state(f.g, ys[c], yaws[c], Ns[c], f.w, f.r);
        rw_wearacc *acc[3] = {NULL, NULL, NULL};
        for (int m = 0; m < 3; m++) {
            rw_wearacc_options o;
            rw_wearacc_options_default(&o);
            o.contact.model = m == 0 ? RW_CONTACT_HERTZ : RW_CONTACT_KP;
            assert_int_equal(rw_wearacc_new(&acc[m], &o, &f.wm, &f.rm), 0);
            assert_int_equal(rw_wearacc_begin_case(acc[m], 1.0, 100.0), 0);
            rw_contact_state sm = st;
            if (m == 2)
                sm.wheel_profile = sm.rail_profile = NULL; /* KP model, no profiles: Hertz path */
            assert_int_equal(rw_wearacc_push(acc[m], &sm), 0);
        }
        rw_wearacc_grid gw = rw_wearacc_wheel_grid(acc[1]);
        rw_wearacc_stats sh, sk, sf;
        rw_wearacc_get_stats(acc[0], &sh);
        rw_wearacc_get_stats(acc[1], &sk);
        rw_wearacc_get_stats(acc[2], &sf);
        assert_int_equal(sk.kp_patches, 1);
        assert_int_equal(sf.kp_fallback, 1);
        const double *dk = rw_wearacc_wheel_depth(acc[1], 0), *dh = rw_wearacc_wheel_depth(acc[0], 0);
        const double *df = rw_wearacc_wheel_depth(acc[2], 0);
        double vk = sum(dk, gw.n) * gw.ds, lo = INFINITY, hi = -INFINITY, lh = INFINITY, hh = -INFINITY;
        for (size_t i = 0; i < gw.n; i++) {
            double s = gw.s0 + (i + 0.5) * gw.ds;
            assert_true(df[i] == dh[i]);
            if (dk[i] > 0) {
                lo = fmin(lo, s);
                hi = fmax(hi, s);
            }
            if (dh[i] > 0) {
                lh = fmin(lh, s);
                hh = fmax(hh, s);
            }
        }
        print_message("%s: wear volume KP %.4g, Hertz %.4g m^2; on the wheel KP %.2f .. %.2f mm, Hertz %.2f .. %.2f mm\n",
                      c ? "flange" : "tread", vk, sh.volume_wheel, lo * 1e3, hi * 1e3, lh * 1e3, hh * 1e3);
        assert_close(vk, sk.volume_wheel, 1e-12, 0.0);
        assert_true(sk.clipped_wheel == 0.0);
        assert_close(vk, sh.volume_wheel, 0.05, 0.0); /* measured 1.3 % tread, 0.4 % flange */
        for (int m = 0; m < 3; m++)
            rw_wearacc_free(acc[m]);
    }
    manchester_close(&f);
}

/* damage.pressure_cut on a Kik-Piotrowski patch (KP-7): the Manchester flange state at
 * 14 kN (p_max 2.6 GPa) on a wheel of 150 HB (p_c 1.47 GPa).  The patch is cut, and its
 * wear is the cut Hertz ellipse's (HZ-P, a separate computation) within 2 % (the two
 * models differ by 0.4 % uncut, test_kp_patches); the cut changes the wear. */
static void test_kp_pressure_cut(void **state)
{
    (void)state;
    manchester_fixture f;
    manchester_open(&f, 150, 278);
    rw_contact_state st = manchester_state(f.g, 7e-3, 16.8e-3, 1.4e4, f.w, f.r);
    double vol[3];
    for (int m = 0; m < 3; m++) { /* Hertz cut, KP cut, KP uncut */
        rw_wearacc_options o;
        rw_wearacc_options_default(&o);
        o.contact.model = m == 0 ? RW_CONTACT_HERTZ : RW_CONTACT_KP;
        o.pressure_cut = m == 2 ? RW_WEARACC_CUT_NONE : RW_WEARACC_CUT_HARDNESS;
        rw_wearacc *acc = NULL;
        assert_int_equal(rw_wearacc_new(&acc, &o, &f.wm, &f.rm), 0);
        assert_int_equal(rw_wearacc_begin_case(acc, 1.0, 100.0), 0);
        assert_int_equal(rw_wearacc_push(acc, &st), 0);
        rw_wearacc_stats sk;
        rw_wearacc_get_stats(acc, &sk);
        assert_int_equal(sk.cut, m == 2 ? 0 : 1);
        assert_int_equal(sk.kp_patches, m == 0 ? 0 : 1);
        vol[m] = sk.volume_wheel;
        rw_wearacc_free(acc);
    }
    print_message("KP pressure cut: wheel wear volume KP cut %.4g, Hertz cut %.4g (%+.2f %%), KP uncut %.4g m^2\n",
                  vol[1], vol[0], 100.0 * (vol[1] / vol[0] - 1.0), vol[2]);
    assert_close(vol[1], vol[0], 0.02, 0.0);
    assert_true(fabs(vol[1] / vol[2] - 1.0) > 0.05);
    manchester_close(&f);
}

static void test_schema(void **state)
{
    (void)state;
    rw_wearacc_options o;
    assert_int_equal(rw_cfg_load_string(&rw_wearacc_schema, "nx: 30\nbin: 0.05\nwheel_s1: 140\n", "d.yaml",
                                        ".", NULL, 0, &o),
                     0);
    assert_int_equal(o.nx, 30);
    assert_int_equal(o.ny, 20);
    assert_close(o.bin, 5e-5, 1e-12, 0);
    assert_close(o.wheel_s1, 0.14, 1e-12, 0);
    assert_int_equal(o.rcf, 1);
    /* the file's defaults are the options' own, and every enum name selects its value */
    rw_wearacc_options d;
    rw_wearacc_options_default(&d);
    assert_int_equal(o.flex, d.flex);
    assert_int_equal(o.flex, RW_FASTSIM_FLEX_THREE);
    assert_int_equal(o.bound, d.bound);
    assert_int_equal(o.tangential, d.tangential);
    assert_int_equal(o.pressure_cut, d.pressure_cut);
    rw_cfg_free(&rw_wearacc_schema, &o);
    const struct { const char *yaml; int flex, bound, tangential, cut; } named[] = {
        {"flexibility: weighted\n", RW_FASTSIM_FLEX_WEIGHTED, RW_FASTSIM_ELLIPTIC, RW_WEARACC_FASTSIM,
         RW_WEARACC_CUT_HARDNESS},
        {"flexibility: three\npressure: parabolic\n", RW_FASTSIM_FLEX_THREE, RW_FASTSIM_PARABOLIC,
         RW_WEARACC_FASTSIM, RW_WEARACC_CUT_HARDNESS},
        {"tangential: fastrip\npressure_cut: none\n", RW_FASTSIM_FLEX_THREE, RW_FASTSIM_ELLIPTIC,
         RW_WEARACC_FASTRIP, RW_WEARACC_CUT_NONE},
    };
    for (size_t i = 0; i < sizeof named / sizeof named[0]; i++) {
        assert_int_equal(rw_cfg_load_string(&rw_wearacc_schema, named[i].yaml, "d.yaml", ".", NULL, 0, &o), 0);
        assert_int_equal(o.flex, named[i].flex);
        assert_int_equal(o.bound, named[i].bound);
        assert_int_equal(o.tangential, named[i].tangential);
        assert_int_equal(o.pressure_cut, named[i].cut);
        rw_cfg_free(&rw_wearacc_schema, &o);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hand_wear_rate),
        cmocka_unit_test(test_volume_conservation),
        cmocka_unit_test(test_fastsim_full_slip),
        cmocka_unit_test(test_pressure_cut),
        cmocka_unit_test(test_sampling_invariance_and_cases),
        cmocka_unit_test(test_wheel_rail_laws_differ),
        cmocka_unit_test(test_errors_and_clipping),
        cmocka_unit_test(test_schema),
        cmocka_unit_test(test_kp_patches),
        cmocka_unit_test(test_kp_pressure_cut),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
