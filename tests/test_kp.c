/* Tests for the Kik–Piotrowski normal contact.  On analytic gaps: the Hertz circle in
 * closed form (eps = 1/2 is exact), [KP08]'s eps = 0.55 against Hertz at equal force,
 * elliptic gaps against rw_hertz for both reduction rules, two minima split at the
 * hump, the force inverse.  On real profiles: the gap sampler on an analytic cone and
 * crown, and the Manchester contact benchmark A-2.2 (S1002 / UIC60 1:40, y = 0 .. 10 mm
 * with yaw) against CONTACT's reference results (../shared/reference/
 * manchester_benchmark.txt, part A1): peak pressure per case. */
#include "rw_test_support.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/fastsim.h"
#include "railwear/gap.h"
#include "railwear/hertz.h"
#include "railwear/kp.h"
#include "railwear/profile.h"
#include "railwear/wrgeom.h"

#define EST 1.1e11   /* contact modulus of steel on steel, Pa */
#define NS 4001      /* gap samples */
#define NY 60        /* strips */

static rw_kp_patch *P; /* the patch of every test */

typedef struct gap_buf {
    double u[NS], f[NS], R[NS], delta[NS], sw[NS], sr[NS], dR[NS];
    rw_kp_gap g;
} gap_buf;


/* f = B u^2 (+ a second well when well > 0) on [-W, W]; wheel radius R (A = 1/(2R)). */
static void gap_quadratic(gap_buf *b, double B, double R, double W, double well)
{
    for (int k = 0; k < NS; k++) {
        double u = -W + 2.0 * W * k / (NS - 1);
        b->u[k] = u;
        b->f[k] = B * u * u;
        if (well > 0.0) /* a second minimum at u = well, 1 um above the first */
            b->f[k] = fmin(B * u * u, B * (u - well) * (u - well) + 1e-6);
        b->R[k] = R;
        b->delta[k] = 0.0;
        b->sw[k] = b->sr[k] = 0.05 + u;
        b->dR[k] = 0.0;
    }
    b->g = (rw_kp_gap){NS, b->u, b->f, b->R, b->delta, b->sw, b->sr, b->dR, 0, 0};
}

/* eps = 1/2 on a sphere of radius R on a plane: Hertz exactly (kp.h).  a^2 = R delta,
 * N = 4 E* a^3 / (3 R), p0 = 2 E* a / (pi R). */
static void test_circle_exact(void **state)
{
    (void)state;
    static gap_buf g;
    const double R = 0.46, delta = 0.1e-3;
    gap_quadratic(&g, 1.0 / (2.0 * R), R, 0.02, 0.0);
    rw_kp_options o = RW_KP_OPTIONS_INIT;
    o.rule = RW_KP_FIXED;
    o.reduction = 0.5;
    assert_int_equal(rw_kp_from_approach(P, NY, &g.g, delta, EST, &o), 0);
    double a = sqrt(R * delta);
    printf("circle: N %.6g (Hertz %.6g), p_max %.6g (%.6g), area %.6g (%.6g), half-width %.6g (%.6g)\n", P->N,
           4.0 * EST * a * a * a / (3.0 * R), P->p_max, 2.0 * EST * a / (M_PI * R), P->area, M_PI * a * a,
           0.5 * (P->u_hi - P->u_lo), a);
    assert_close(0.5 * (P->u_hi - P->u_lo), a, 1e-4, 0.0);
    assert_close(P->area, M_PI * a * a, 2e-3, 0.0);
    assert_close(P->N, 4.0 * EST * a * a * a / (3.0 * R), 5e-3, 0.0);
    assert_close(P->p_max, 2.0 * EST * a / (M_PI * R), 5e-3, 0.0);
    assert_close(P->a_eq, a, 2e-3, 0.0);
    assert_close(P->b_eq, a, 2e-3, 0.0);
}

/* [KP08]'s eps = 0.55 at equal force on the sphere: the analytic factors of kp.h,
 * width (1.1)^(1/3), p_max (1.1)^(-2/3), area (1.1)^(2/3). */
static void test_circle_published_eps(void **state)
{
    (void)state;
    static gap_buf g;
    const double R = 0.46, N = 50e3;
    gap_quadratic(&g, 1.0 / (2.0 * R), R, 0.02, 0.0);
    rw_kp_options o = RW_KP_OPTIONS_INIT;
    o.rule = RW_KP_FIXED;
    assert_int_equal(rw_kp_solve(P, NY, &g.g, N, EST, 0.0, &o), 0);
    rw_hertz h;
    assert_int_equal(rw_hertz_solve(&h, N, 1.0 / (2.0 * R), 1.0 / (2.0 * R), EST), 0);
    double w = 0.5 * (P->u_hi - P->u_lo);
    printf("eps 0.55 sphere: N %.6g, half-width %.4g mm (Hertz %.4g), p_max %.4g MPa (%.4g), area %.4g mm2 (%.4g)\n",
           P->N, w * 1e3, h.a * 1e3, P->p_max * 1e-6, h.p0 * 1e-6, P->area * 1e6, M_PI * h.a * h.b * 1e6);
    assert_close(P->N, N, 1e-6, 0.0);
    assert_close(w / h.a, cbrt(1.1), 3e-3, 0.0);
    assert_close(P->p_max / h.p0, pow(1.1, -2.0 / 3.0), 6e-3, 0.0);
    assert_close(P->area / (M_PI * h.a * h.b), pow(1.1, 2.0 / 3.0), 5e-3, 0.0);
}

/* Elliptic gaps (a/b from 0.4 to 2.5) against Hertz at equal force.  [KP08]'s fixed
 * eps misses the semi-axes by up to 17 % and p_max by up to 9 % (measured, bounded
 * below); KP-6 is Hertz within the discretisation. */
static void test_ellipse_vs_hertz(void **state)
{
    (void)state;
    static gap_buf g;
    const double R = 0.46, A = 1.0 / (2.0 * R), N = 60e3;
    const double Bs[] = {0.25 * A, 0.5 * A, A, 2.0 * A, 4.0 * A, 16.0 * A};
    for (int rule = RW_KP_FIXED; rule <= RW_KP_HERTZ_RATIO; rule++) {
        rw_kp_options o = RW_KP_OPTIONS_INIT;
        o.rule = rule;
        for (size_t i = 0; i < sizeof Bs / sizeof Bs[0]; i++) {
            gap_quadratic(&g, Bs[i], R, 0.03, 0.0);
                    assert_int_equal(rw_kp_solve(P, NY, &g.g, N, EST, 0.0, &o), 0);
            rw_hertz h;
            assert_int_equal(rw_hertz_solve(&h, N, A, Bs[i], EST), 0);
            double b = 0.5 * (P->u_hi - P->u_lo), a = P->xl[NY / 2];
            double ea = a / h.a - 1, eb = b / h.b - 1, ep = P->p_max / h.p0 - 1;
            double ear = P->area / (M_PI * h.a * h.b) - 1, eap = P->approach / h.delta - 1;
            printf("%s B/A %5.2f: a/b Hertz %.3f; KP a %+.2f %%, b %+.2f %%, p_max %+.2f %%, area %+.2f %%, "
                   "approach %+.2f %%\n", rule ? "hertz_ratio" : "fixed", Bs[i] / A, h.a / h.b, 100 * ea,
                   100 * eb, 100 * ep, 100 * ear, 100 * eap);
            if (rule == RW_KP_HERTZ_RATIO) {
                assert_true(fabs(ea) < 2e-3 && fabs(eb) < 2e-3 && fabs(ep) < 3e-3);
                assert_true(fabs(ear) < 3e-3 && fabs(eap) < 3e-3);
            } else if (Bs[i] <= 4.0 * A) {
                assert_true(fabs(ea) < 0.18 && fabs(eb) < 0.18 && fabs(ep) < 0.10 && fabs(ear) < 0.11);
            }
        }
    }
}

/* Two minima 8 mm apart with the hump between them above the prominence: the patch of
 * the first ends at the hump, whatever the approach. */
static void test_two_minima_split(void **state)
{
    (void)state;
    static gap_buf g;
    const double R = 0.46, B = 2.0, well = 8e-3;
    gap_quadratic(&g, B, R, 0.03, well);
    /* hump at u = well / 2: f = B well^2 / 4 = 32 um; an approach of 200 um floods it */
    assert_int_equal(rw_kp_from_approach(P, NY, &g.g, 200e-6, EST, NULL), 0);
    printf("two minima: region %.3f .. %.3f mm\n", P->u_lo * 1e3, P->u_hi * 1e3);
    double hump = 0.5 * well + 1e-6 / (2.0 * B * well); /* where the two wells meet */
    assert_close(P->u_hi, hump, 0.0, 2.0 * g.u[1] - 2.0 * g.u[0]);
    assert_true(P->u_lo < -5e-3);
    assert_true(P->N > 0.0);
}

/* N grows with the approach, and the inverse finds the approach back. */
static void test_force_inverse(void **state)
{
    (void)state;
    static gap_buf g;
    gap_quadratic(&g, 3.0, 0.33, 0.03, 0.0);
    double last = 0.0;
    for (double d = 10e-6; d < 400e-6; d *= 1.5) {
        assert_int_equal(rw_kp_from_approach(P, NY, &g.g, d, EST, NULL), 0);
        assert_true(P->N > last);
        last = P->N;
        double N = P->N;
        assert_int_equal(rw_kp_solve(P, NY, &g.g, N, EST, 2.0 * d, NULL), 0);
        assert_close(P->approach, d, 1e-5, 0.0);
    }
}

/* KP-7 on an elliptic gap is HZ-P: with p_c = q p0 the approach deepens by s^2, the
 * region widens by s (s from hertz.h's closed form F, an independent computation), no
 * strip peak exceeds p_c and the strips carry N.  p_c above p_max leaves the patch
 * rw_kp_solve's. */
static void test_pressure_cut_hertz(void **state)
{
    (void)state;
    static gap_buf g;
    const double R = 0.46, A = 1.0 / (2.0 * R), N = 60e3;
    const double Bs[] = {0.5 * A, 4.0 * A}, qs[] = {0.3, 0.6, 0.9};
    rw_kp_options o = RW_KP_OPTIONS_INIT;
    for (size_t i = 0; i < 2; i++)
        for (size_t k = 0; k < 3; k++) {
            gap_quadratic(&g, Bs[i], R, 0.03, 0.0);
            rw_hertz h;
            assert_int_equal(rw_hertz_solve(&h, N, A, Bs[i], EST), 0);
            double s, pc = qs[k] * h.p0;
            assert_int_equal(rw_hertz_cut_scale(qs[k], &s), 0);
            assert_int_equal(rw_kp_solve_cut(P, NY, &g.g, N, EST, 0.0, &o, pc), 0);
            double b = 0.5 * (P->u_hi - P->u_lo), pk = 0.0, load = 0.0;
            for (int j = 0; j < P->ny; j++) {
                pk = fmax(pk, P->pk[j]);
                load += 0.5 * M_PI * P->xl[j] * P->pk[j] * P->dy;
            }
            printf("cut B/A %.1f q %.1f: s %.4f; KP approach / s^2 delta %+.3f %%, half-width / s b %+.3f %%, "
                   "x_l / s a %+.3f %%, strip load %.6g N, p_elastic / p0 %+.3f %%\n", Bs[i] / A, qs[k], s,
                   100 * (P->approach / (s * s * h.delta) - 1), 100 * (b / (s * h.b) - 1),
                   100 * (P->xl[NY / 2] / (s * h.a) - 1), load, 100 * (P->p_elastic / h.p0 - 1));
            assert_close(P->approach, s * s * h.delta, 2e-3, 0.0);
            assert_close(b, s * h.b, 1e-3, 0.0);
            assert_close(P->xl[NY / 2], s * h.a, 1e-3, 0.0);
            assert_close(P->N, N, 1e-5, 0.0);
            assert_close(load, N, 1e-5, 0.0);
            assert_true(pk <= pc && P->p_max == pc);
            assert_close(P->p_elastic, h.p0, 3e-3, 0.0);
        }
    gap_quadratic(&g, A, R, 0.03, 0.0);
    assert_int_equal(rw_kp_solve(P, NY, &g.g, N, EST, 0.0, &o), 0);
    double d = P->approach, pm = P->p_max;
    assert_int_equal(rw_kp_solve_cut(P, NY, &g.g, N, EST, 0.0, &o, 1.01 * pm), 0);
    assert_true(P->approach == d && P->p_max == pm && P->p_elastic == pm);
}

static void test_bad_input(void **state)
{
    (void)state;
    static gap_buf g;
    gap_quadratic(&g, 3.0, 0.33, 0.03, 0.0);
    assert_int_equal(rw_kp_from_approach(P, NY, &g.g, -1e-6, EST, NULL), RW_EINPUT);
    assert_int_equal(rw_kp_solve(P, NY, &g.g, 0.0, EST, 0.0, NULL), RW_EINPUT);
    assert_int_equal(rw_kp_solve(P, 0, &g.g, 1e3, EST, 0.0, NULL), RW_EINPUT);
    g.u[10] = g.u[9];
    assert_int_equal(rw_kp_solve(P, NY, &g.g, 1e3, EST, 0.0, NULL), RW_EINPUT);
}

static rw_profile *load_ref(const char *rel, rw_profile_kind kind)
{
    rw_profile *prof = NULL;
    if (rw_profile_load(&prof, rw_test_reference_path(rel), kind) < 0)
        fail_msg("%s", rw_error_message());
    return prof;
}

/* KP patch of point p of a solved state; Hertz of the same point in *h. */
static int kp_of_point(rw_gap_ws *ws, const rw_profile *wheel, const rw_profile *rail,
                       const rw_wrgeom_point *p, double N, double Estar, const rw_kp_options *o, rw_hertz *h)
{
    double A, B;
    if (rw_hertz_curvatures(&A, &B, p->rolling_radius, 1.0 / p->curv_wheel, 1.0 / p->curv_rail,
                            p->contact_angle) < 0 ||
        rw_hertz_solve(h, N, A, B, Estar) < 0)
        memset(h, 0, sizeof *h);
    rw_gap_request rq = {wheel, rail, p->s_wheel, p->s_rail, p->rolling_radius, p->contact_angle,
                         h->b > 0 ? fmax(0.01e-3, h->b / 8) : 0.05e-3, 4.0 * fmax(h->delta, 20e-6), 0.03,
                         2e-6};
    rw_kp_gap gap;
    assert_int_equal(rw_gap_sample(ws, &rq, &gap), 0);
    return rw_kp_solve(P, NY, &gap, N, Estar, h->delta, o);
}

/* A cone of slope 1:20 on a 300 mm crown: the sampled gap is the analytic one,
 * f(u) = u^2 / (2 * 0.3) to second order, and the radius follows the cone. */
static void test_gap_cone_crown(void **state)
{
    (void)state;
    double wy[241], wz[241], ry[121], rz[121];
    const double tg = 0.05, Rc = 0.3;
    for (int i = 0; i < 241; ++i) {
        wy[i] = -0.060 + 0.0005 * i;
        wz[i] = tg * wy[i];
    }
    for (int i = 0; i < 121; ++i) {
        ry[i] = -0.030 + 0.0005 * i;
        rz[i] = sqrt(Rc * Rc - ry[i] * ry[i]) - Rc;
    }
    rw_profile *w = NULL, *r = NULL;
    assert_int_equal(rw_profile_new_from_points(&w, wy, wz, 241, RW_PROFILE_WHEEL, 0.0), 0);
    assert_int_equal(rw_profile_new_from_points(&r, ry, rz, 121, RW_PROFILE_RAIL, 0.0), 0);
    double sw, sr;
    assert_int_equal(rw_profile_arc_at_y(w, 0.0, &sw), 0);
    /* the crown point whose normal matches the cone: y = -Rc sin(atan(tg)) */
    assert_int_equal(rw_profile_arc_at_y(r, -Rc * sin(atan(tg)), &sr), 0);
    rw_gap_ws *ws = rw_gap_ws_new(400);
    assert_non_null(ws);
    rw_gap_request rq = {w, r, sw, sr, 0.46, atan(tg), 0.05e-3, 200e-6, 0.02, 2e-6};
    rw_kp_gap g;
    assert_int_equal(rw_gap_sample(ws, &rq, &g), 0);
    assert_true(g.n > 20);
    double worst = 0.0;
    for (size_t k = 0; k < g.n; k++) {
        double u = g.u[k], fa = Rc - sqrt(Rc * Rc - u * u); /* circle below its tangent line */
        worst = fmax(worst, fabs(g.f[k] - fa));
        /* along the cone the radius changes by -tan(gamma) per unit of y (R = r0 - z) */
        assert_close(g.R[k], 0.46 - tg * cos(atan(tg)) * u, 0.0, 2e-6);
        assert_close(g.delta[k], atan(tg) - asin(u / Rc), 0.0, 2e-3);
    }
    printf("cone on crown: %zu samples, |u| to %.2f mm, worst gap error %.2e m\n", g.n,
           fmax(-g.u[0], g.u[g.n - 1]) * 1e3, worst);
    assert_true(worst < 1e-6);
    rw_gap_ws_free(ws);
    rw_profile_free(w);
    rw_profile_free(r);
}

typedef struct mb_row {
    int id;
    double y, yaw;     /* mm, rad (CONTACT frame) */
    double ycp_r;      /* mm, CONTACT rail coordinates */
    double deltcp;     /* rad */
    double cksi, ceta, cphi; /* creepages, cphi in rad/mm */
    double FN, FX, FS, MN, pmax; /* N, N mm, N/mm^2 */
} mb_row;

/* Part A1 of manchester_benchmark.txt, side 0 = left, 1 = right. */
static int read_a1(mb_row rows[2][32])
{
    FILE *f = fopen(rw_test_reference_path("manchester_benchmark.txt"), "r");
    assert_non_null(f);
    char line[1024];
    int side = -1, n[2] = {0, 0};
    while (fgets(line, sizeof line, f)) {
        if (strstr(line, "# A2."))
            break;
        if (strstr(line, "# side=left"))
            side = 0;
        else if (strstr(line, "# side=right"))
            side = 1;
        if (side < 0 || line[0] == '#' || n[side] >= 32)
            continue;
        mb_row r;
        double d[12];
        if (sscanf(line,
                   "%d %lf %lf %lf %lf %lf | %lf %lf %lf | p1 %lf %lf %lf %lf %lf | %lf %lf %lf | %lf %lf "
                   "%lf %lf %lf",
                   &r.id, &r.y, &d[0], &d[1], &r.yaw, &d[2], &d[3], &d[4], &d[5], &r.ycp_r, &d[6], &r.deltcp,
                   &d[7], &d[8], &r.cksi, &r.ceta, &r.cphi, &r.FN, &r.FX, &r.FS, &r.MN, &r.pmax) == 22)
            rows[side][n[side]++] = r;
    }
    fclose(f);
    return n[0] == n[1] ? n[0] : -1;
}

/* The benchmark's wheelset: S1002 / UIC60 (canted in the file), FBD 1360 mm. */
static rw_wrgeom *mb_geom(rw_profile **w, rw_profile **r)
{
    *w = load_ref("profiles/CONTACT_MBench_S1002_v3.prw", RW_PROFILE_WHEEL);
    *r = load_ref("profiles/CONTACT_MBench_UIC60_v3.prr", RW_PROFILE_RAIL);
    rw_wrgeom_params par = RW_WRGEOM_PARAMS_INIT;
    par.inclination = 0.0;
    rw_wrgeom *g = NULL;
    assert_int_equal(rw_wrgeom_new(&g, *w, *w, *r, *r, &par), 0);
    return g;
}

/* Rows of part A1, the benchmark's wheelset and a gap workspace. */
typedef struct mb_fixture {
    mb_row rows[2][32];
    int n;
    rw_profile *w, *r;
    rw_wrgeom *g;
    rw_gap_ws *ws;
} mb_fixture;

static void mb_open(mb_fixture *f)
{
    f->n = read_a1(f->rows);
    assert_int_equal(f->n, 21);
    f->g = mb_geom(&f->w, &f->r);
    f->ws = rw_gap_ws_new(2000);
    assert_non_null(f->ws);
}

static void mb_close(mb_fixture *f)
{
    rw_gap_ws_free(f->ws);
    rw_wrgeom_free(f->g);
    rw_profile_free(f->w);
    rw_profile_free(f->r);
}

/* Case k, side s: the rigid point at CONTACT's position and its KP patch (into P) and
 * Hertz ellipse at CONTACT's normal force. */
static const mb_row *mb_solve(mb_fixture *f, int k, int s, double Estar, const rw_kp_options *o, rw_hertz *h)
{
    rw_wrgeom_state st;
    const mb_row *m = &f->rows[s][k];
    /* CONTACT: y to the right, yaw about z down; ours: y left, yaw about z up */
    assert_int_equal(rw_wrgeom_solve(f->g, -f->rows[0][k].y * 1e-3, -f->rows[0][k].yaw, &st), 0);
    assert_int_equal(kp_of_point(f->ws, f->w, f->r, &st.side[s].p[0], m->FN, Estar, o, h), 0);
    return m;
}

/* Manchester: KP p_max against CONTACT's at CONTACT's normal force, beside Hertz.
 * Bounds: flange cases (y >= 6.5 mm, right wheel) within 15 %. */
static void test_manchester_pmax(void **state)
{
    (void)state;
    static mb_fixture F;
    mb_open(&F);
    const double Estar = 82e9 / (1.0 - 0.28);
    for (int rule = RW_KP_FIXED; rule <= RW_KP_HERTZ_RATIO; rule++) {
        rw_kp_options o = RW_KP_OPTIONS_INIT;
        o.rule = rule;
        double worst_flange = 0.0, sum_kp = 0.0, sum_h = 0.0, sum_fl = 0.0, sum_hfl = 0.0;
        int cnt = 0, nfl = 0;
        printf("rule %s\ncase side  y_mm  CONTACT pmax | KP pmax  err | Hertz p0  err | KP width mm  a_eq b_eq mm\n",
               rule ? "hertz_ratio" : "fixed");
        for (int k = 0; k < F.n; k++) {
            for (int s = 0; s < 2; s++) {
                rw_hertz h;
                const mb_row *m = mb_solve(&F, k, s, Estar, &o, &h);
                double ref = m->pmax * 1e6, ekp = P->p_max / ref - 1, eh = h.p0 > 0 ? h.p0 / ref - 1 : NAN;
                printf("%4d %c %5.1f %9.0f | %7.0f %+6.1f%% | %7.0f %+6.1f%% | %6.2f  %5.2f %5.2f\n", m->id,
                       s ? 'R' : 'L', m->y, m->pmax, P->p_max * 1e-6, 100 * ekp, h.p0 * 1e-6, 100 * eh,
                       (P->u_hi - P->u_lo) * 1e3, P->a_eq * 1e3, P->b_eq * 1e3);
                sum_kp += fabs(ekp);
                sum_h += isfinite(eh) ? fabs(eh) : 0.0;
                cnt++;
                if (s == 1 && m->y >= 6.5) {
                    worst_flange = fmax(worst_flange, fabs(ekp));
                    sum_fl += fabs(ekp);
                    sum_hfl += fabs(eh);
                    nfl++;
                }
            }
        }
        printf("Manchester A-2.2 p_max, rule %s: mean |error| KP %.1f %%, Hertz %.1f %%; flange cases "
               "(y >= 6.5 mm) mean KP %.1f %%, Hertz %.1f %%, KP worst %.1f %%\n", rule ? "hertz_ratio" : "fixed",
               100 * sum_kp / cnt, 100 * sum_h / cnt, 100 * sum_fl / nfl, 100 * sum_hfl / nfl, 100 * worst_flange);
        if (rule == RW_KP_HERTZ_RATIO)
            assert_true(worst_flange <= 0.15);
    }
    mb_close(&F);
}


/* Manchester creep forces: CONTACT's creepages and normal force given, the
 * tangential forces of FASTSIM on the Hertz ellipse and on the KP patch (strips with
 * their own slip, wearacc.h) against CONTACT's exact ones, |F| = |(FX, FS)| and MN. */
static void test_manchester_creep(void **state)
{
    (void)state;
    static mb_fixture F;
    mb_open(&F);
    rw_fastsim_ws *fw = rw_fastsim_ws_new(40, NY);
    assert_non_null(fw);
    const double G = 82e9, nu = 0.28, Estar = G / (1.0 - nu);
    double sum_h = 0, sum_k = 0, sum_hm = 0, sum_km = 0;
    int cnt = 0;
    printf("case side | CONTACT |F| MN | Hertz |F| MN | KP |F| MN\n");
    for (int k = 0; k < F.n; k++) {
        for (int s = 0; s < 2; s++) {
            rw_hertz h;
            const mb_row *m = mb_solve(&F, k, s, Estar, NULL, &h);
            rw_fastsim_input in = RW_FASTSIM_INPUT_INIT;
            in.G = G;
            in.nu = nu;
            in.N = m->FN;
            in.mu = 0.3;
            /* CONTACT's left rail coordinates are mirrored (y to the track centre): there the
               lateral creepage and the spin change sign in the profile frame of this side */
            double mir = s == 0 ? -1.0 : 1.0;
            in.xi = m->cksi;
            in.eta = mir * m->ceta;
            in.phi = mir * m->cphi * 1e3;
            in.V = 2.0;
            in.a = h.a;
            in.b = h.b;
            rw_fastsim_result rh, rk;
            assert_int_equal(rw_fastsim_solve(fw, &in, &rh), 0);
            /* CONTACT's creepages refer to its patch's reference point: the strips about the
               patch centre, not about the rigid point (which wanders on a conformal tread) */
            double yc[NY];
            for (int j = 0; j < P->ny; j++)
                yc[j] = P->y[j] - 0.5 * (P->u_lo + P->u_hi);
            rw_fastsim_patch pt = {P->ny, P->dy, yc, P->xl, P->pk, NULL, NULL, P->a_eq, P->b_eq};
            assert_int_equal(rw_fastsim_solve_patch(fw, &in, &pt, &rk), 0);
            double Fc = hypot(m->FX, m->FS), Fh = hypot(rh.Fx, rh.Fy), Fk = hypot(rk.Fx, rk.Fy);
            double Mc = fabs(m->MN) * 1e-3;
            printf("%4d %c | %7.0f %7.2f | %7.0f %7.2f | %7.0f %7.2f\n", m->id, s ? 'R' : 'L', Fc, Mc, Fh,
                   fabs(rh.Mz), Fk, fabs(rk.Mz));
            sum_h += fabs(Fh / Fc - 1);
            sum_k += fabs(Fk / Fc - 1);
            if (s == 1 && m->y >= 6.5) /* flange: saturated, both within 1 % */
                assert_true(fabs(Fk / Fc - 1) < 0.01 && fabs(Fh / Fc - 1) < 0.01);
            sum_hm += fabs(fabs(rh.Mz) - Mc);
            sum_km += fabs(fabs(rk.Mz) - Mc);
            cnt++;
        }
    }
    printf("Manchester A-2.2 creep force |F|: mean error Hertz+FASTSIM %.1f %%, KP+FASTSIM %.1f %%; "
           "spin moment mean |error| %.2f / %.2f N m\n", 100 * sum_h / cnt, 100 * sum_k / cnt, sum_hm / cnt,
           sum_km / cnt);
    /* measured: 13.3 % (the pure-spin conformal tread cases 1-2 carry it) and 1.9 %; the
       spin moment 0.15 against Hertz's 0.27 N m */
    assert_true(sum_k / cnt < 0.15 && sum_km < sum_hm);
    rw_fastsim_ws_free(fw);
    mb_close(&F);
}

/* Tread contact of the project's own S1002 on 60E1 1:40 at y = 0 (data/profiles): p_max
 * and area against Hertz at the same force.  The gap flattens from the R300 crown towards
 * the R80 arcs, so the patch is wider than Hertz's ellipse (measured +38 %) and a little
 * shorter; p_max +1.2 %, area +8.8 % (CONTACT on the benchmark's S1002 / UIC60 at y = 0:
 * p_max 5 % below Hertz, 1 % below this model). */
static void test_tread_s1002_60e1(void **state)
{
    (void)state;
    rw_profile *w = NULL, *r = NULL;
    assert_int_equal(rw_profile_load(&w, "data/profiles/s1002.txt", RW_PROFILE_WHEEL), 0);
    assert_int_equal(rw_profile_load(&r, "data/profiles/60e1.txt", RW_PROFILE_RAIL), 0);
    rw_wrgeom *g = NULL;
    assert_int_equal(rw_wrgeom_new(&g, w, w, r, r, NULL), 0);
    rw_wrgeom_state st;
    assert_int_equal(rw_wrgeom_solve(g, 0.0, 0.0, &st), 0);
    rw_gap_ws *ws = rw_gap_ws_new(2000);
    assert_non_null(ws);
    rw_elastic el;
    assert_int_equal(rw_hertz_elastic(&el, 2.1e11, 0.28, 2.1e11, 0.28), 0);
    rw_hertz h;
    assert_int_equal(kp_of_point(ws, w, r, &st.side[0].p[0], 1e4, el.Estar, NULL, &h), 0);
    double width = P->u_hi - P->u_lo, length = 0.0;
    for (int j = 0; j < P->ny; j++)
        length = fmax(length, 2.0 * P->xl[j]);
    print_message("S1002 / 60E1 y = 0: KP width %.2f mm, length %.2f mm, area %.2f mm2, p_max %.0f MPa; "
                  "Hertz 2b %.2f, 2a %.2f, area %.2f, p0 %.0f\n", width * 1e3, length * 1e3, P->area * 1e6,
                  P->p_max * 1e-6, 2 * h.b * 1e3, 2 * h.a * 1e3, M_PI * h.a * h.b * 1e6, h.p0 * 1e-6);
    assert_close(P->p_max, h.p0, 0.05, 0.0);
    assert_close(P->area, M_PI * h.a * h.b, 0.12, 0.0);
    assert_true(width > 2.0 * h.b && length < 2.0 * h.a);
    rw_gap_ws_free(ws);
    rw_wrgeom_free(g);
    rw_profile_free(w);
    rw_profile_free(r);
}

static int group_setup(void **state)
{
    (void)state;
    P = rw_kp_patch_new(NY);
    return P ? 0 : -1;
}

static int group_teardown(void **state)
{
    (void)state;
    rw_kp_patch_free(P);
    return 0;
}

int main(void)
{
    rw_error_init_gsl();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_circle_exact),     cmocka_unit_test(test_circle_published_eps),
        cmocka_unit_test(test_ellipse_vs_hertz), cmocka_unit_test(test_two_minima_split),
        cmocka_unit_test(test_force_inverse),    cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_pressure_cut_hertz),
        cmocka_unit_test(test_gap_cone_crown),   cmocka_unit_test(test_manchester_pmax),
        cmocka_unit_test(test_manchester_creep), cmocka_unit_test(test_tread_s1002_60e1),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
