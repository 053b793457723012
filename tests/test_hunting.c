/* railwear — tests of the hunting continuation (hunting.h).
 *
 * Reference case: Wickens' suspended wheelset (m 1500 kg, I 700 kg m^2, ky 1 MN/m,
 * kpsi 1 MN m/rad, b 0.75 m, r0 0.46 m; Wickens 1965, Iwnicki (ed.), Handbook of
 * Railway Vehicle Dynamics, "wheelset dynamics"; docs/references.md "Wickens", "Describing function") with
 * linear creep forces, on wheels whose rolling-radius difference saturates,
 *   dr(y) = 2 lambda0 ys tanh(y / ys),
 * the only nonlinearity.  Its equivalent conicity at amplitude A is the first
 * harmonic (describing function, EN 15302's definition of gamma_e):
 *   lambda_e(A) = (lambda0 ys / (pi A)) int_0^2pi tanh(A sin t / ys) sin t dt,
 * falling from lambda0 at A -> 0.  A cycle of amplitude A exists where the Hurwitz
 * critical speed of the linear wheelset at lambda_e(A) equals V:
 *   Vc(lambda)^2 = P R a c / (m I R^2 + P^2 S - P Q R)   (test_indices.c derives it),
 * so the branch is supercritical (A grows with V from the Hopf point Vc(lambda0))
 * and the lowest speed with a cycle of at least a_min is Vc(lambda_e(a_min)).
 * The same reference on wheels with a second, flange-like rise of the radius difference
 * (nested cycles: the retry from the shrunk cycle), and a rigid two-axle bogie against
 * its closed-form critical speed and kinematic wavelength. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rw_test_support.h"

#include "railwear/dynamics.h"
#include "railwear/error.h"
#include "railwear/hunting.h"
#include "railwear/indices.h"
#include "railwear/vehicle.h"

#define LAMBDA0 0.2
#define YS 1e-3
#define LOAD (1500 * 9.80665)

static void test_amplitude(void **state)
{
    (void)state;
    double y[400];
    for (int i = 0; i < 400; i++)
        y[i] = 0.3e-3 + 2e-3 * sin(2 * M_PI * i / 40.0);
    /* half peak-to-peak of a sampled sine (40 per period hits both extrema) */
    assert_close(rw_hunting_amplitude(y, 200, 400), 2e-3, 1e-12, 0);
    assert_close(rw_hunting_amplitude(y, 400, 400), 0.0, 0, 0);
    /* errors: bad bracket */
    rw_hunting_options o = RW_HUNTING_OPTIONS_INIT;
    o.v_min = o.v_start;
    rw_hunting_result r;
    assert_int_equal(rw_hunting_continuation(&r, NULL, NULL, &o), RW_EINPUT);
}

/* Geometry of the saturating cone: rw_dyn_cone_lookup at the "effective" shift
 * ys tanh(y / ys), with the wheelset's own y kept. */
static int tanh_cone(void *ctx, double y, double yaw, rw_wrgeom_state *out)
{
    double ye = YS * tanh(y / YS);
    int rc = rw_dyn_cone_lookup(ctx, ye, yaw, out);
    out->y = y;
    out->droll_dy *= 1.0 / (cosh(y / YS) * cosh(y / YS));
    return rc;
}

/* Describing-function conicity of a half rolling-radius difference g at amplitude A:
 * (1 / (pi A)) int_0^2pi g(A sin t) sin t dt. */
static double describing(double (*g)(double), double A)
{
    const int n = 4000;
    double s = 0;
    for (int i = 0; i < n; i++) {
        double t = 2 * M_PI * (i + 0.5) / n;
        s += g(A * sin(t)) * sin(t);
    }
    return s * (2 * M_PI / n) / (M_PI * A);
}

static double g_tanh(double y) { return LAMBDA0 * YS * tanh(y / YS); }

static double lambda_e(double A) { return describing(g_tanh, A); }

typedef struct wheelset {
    double m, I, ky, kp, f11, f22, b, r0;
} wheelset;

/* Routh-Hurwitz critical speed of the two-degree-of-freedom body
 *   m y'' + (a / V) y' - a psi + ky y = 0,   I psi'' + (c / V) psi' + e y + kp psi = 0:
 * the determinant (m s^2 + a s / V + ky)(I s^2 + c s / V + kp) + a e has a root on the
 * imaginary axis at V^2 = P R a c / (m I R^2 + P^2 S - P Q R) (test_indices.c derives it). */
static double hurwitz_body(double m, double I, double ky, double kp, double a, double c, double e)
{
    double P = m * c + I * a, Q = m * kp + I * ky, R = a * kp + c * ky, S = ky * kp + a * e;
    return sqrt(P * R * a * c / (m * I * R * R + P * P * S - P * Q * R));
}

/* Wickens' wheelset: a = 2 f22, c = 2 f11 b^2, e = 2 f11 b lambda / r0. */
static double hurwitz(const wheelset *w, double lambda)
{
    return hurwitz_body(w->m, w->I, w->ky, w->kp, 2 * w->f22, 2 * w->f11 * w->b * w->b,
                        2 * w->f11 * w->b * lambda / w->r0);
}

/* amplitude of the describing-function cycle at V (bisection on lambda_e decreasing) */
static double cycle_amplitude(const wheelset *w, double V)
{
    double lo = 1e-5, hi = 0.03;
    for (int k = 0; k < 80; k++) {
        double mid = sqrt(lo * hi);
        if (hurwitz(w, lambda_e(mid)) < V)
            lo = mid;
        else
            hi = mid;
    }
    return sqrt(lo * hi);
}

/* Wickens' wheelset with its Kalker coefficients on the cone of LAMBDA0 */
static wheelset wickens(void)
{
    wheelset w = {1500, 700, 1e6, 1e6, 0, 0, 0.75, 0.46};
    assert_int_equal(rw_lin_creep_coefficients(&w.f11, &w.f22, LOAD / 2 / cos(atan(LAMBDA0)), 0.46, 1 / 0.3,
                                               1 / 0.3, atan(LAMBDA0), 2.1e11, 0.28),
                     0);
    return w;
}

static rw_vehicle *suspended(void)
{
    rw_vehicle_body b[2];
    memset(b, 0, sizeof b);
    b[0] = (rw_vehicle_body){.name = "ws", .type = RW_BODY_WHEELSET, .mass = 1500, .Iz = 700, .Iy = 100,
                             .cg_height = 0.46, .wheel_radius = 0.46, .flange_back = 1.360, .contact_spacing = 1.5};
    b[1] = (rw_vehicle_body){.name = "frame", .type = RW_BODY_CARBODY, .mass = 1e9, .Iz = 1e12, .cg_height = 0.46};
    rw_vehicle_element e;
    memset(&e, 0, sizeof e);
    e.name = "primary";
    e.body1 = "frame";
    e.body2 = "ws";
    e.ky = 1e6;
    e.krz = 1e6;
    rw_vehicle_params p;
    memset(&p, 0, sizeof p);
    p.name = "suspended wheelset on saturating cones";
    p.bodies = b;
    p.nbodies = 2;
    p.elements = &e;
    p.nelements = 1;
    p.rotating_mass = 1.0;
    rw_vehicle *v = NULL;
    assert_int_equal(rw_vehicle_new(&v, &p), 0);
    v->pairs[0].load = LOAD;
    v->cg_height = 0.46;
    return v;
}

/* The continuation of a vehicle on the cone geometry c->fn (hunting.h): linear creep,
 * 0.25 m samples, rigid rails, from a cycle of y0 at v_start down in steps of v_step,
 * bisection to tol.  The result is allocated: free it. */
typedef struct cont_setup {
    rw_dyn_geometry_fn fn;
    void *ctx;
    double v_start, v_min, v_step, tol, length, y0, a_min;
} cont_setup;

static rw_hunting_result *continuation(const rw_vehicle *v, const cont_setup *c)
{
    rw_dyn_options dopt = RW_DYN_OPTIONS_INIT;
    dopt.creep_law = RW_DYN_CREEP_LINEAR;
    dopt.sample_distance = 0.25;
    dopt.k_rail = 0;
    rw_hunting_options o = RW_HUNTING_OPTIONS_INIT;
    o.run.dyn = &dopt;
    o.run.geometry_fn = c->fn;
    o.run.geometry_ctx = c->ctx;
    o.v_start = c->v_start;
    o.v_min = c->v_min;
    o.v_step = c->v_step;
    o.tol = c->tol;
    o.run.length = c->length;
    o.y0 = c->y0;
    o.a_min = c->a_min;
    rw_hunting_result *r = malloc(sizeof *r);
    assert_non_null(r);
    if (rw_hunting_continuation(r, v, NULL, &o) < 0)
        fail_msg("%s", rw_error_message());
    return r;
}

static void test_continuation_describing_function(void **state)
{
    (void)state;
    rw_vehicle *v = suspended();
    rw_dyn_cone cone = {0.46, LAMBDA0, 0.75, 1.0 / 0.3, 1.0 / 0.3};
    const wheelset w = wickens();
    const double a_min = 1e-3;
    const double V_hopf = hurwitz(&w, LAMBDA0), V_star = hurwitz(&w, lambda_e(a_min));
    /* the linear model of the library at lambda0: the Hopf point */
    rw_lin_model m;
    memset(&m, 0, sizeof m);
    m.nws = 1;
    m.m_ws = w.m;
    m.I_ws = w.I;
    m.ky1 = w.ky;
    m.kpsi1 = w.kp;
    m.f11 = w.f11;
    m.f22 = w.f22;
    m.b = w.b;
    m.r0 = w.r0;
    m.lambda = LAMBDA0;
    double V_lin, f_lin;
    assert_int_equal(rw_lin_critical_speed(&V_lin, &f_lin, &m, 5, 500, 1e-3), 0);
    assert_close(V_lin, V_hopf, 1e-3, 0);

    /* from the 4 mm cycle */
    const cont_setup cs = {tanh_cone, &cone, hurwitz(&w, lambda_e(4e-3)), 0.5 * V_hopf, 0.04 * V_star,
                           0.005 * V_star, 800, 4e-3, a_min};
    rw_hunting_result *r = continuation(v, &cs);
    printf("# saturating cones (lambda0 %.2f, ys %.1f mm): Hopf %.2f m/s (eigenvalues %.2f); continuation "
           "critical speed %.2f m/s (no cycle at %.2f) vs describing function %.2f m/s at A = %.1f mm; "
           "%d runs, %.1f s\n",
           LAMBDA0, YS * 1e3, V_hopf, V_lin, r->V, r->v_dead, V_star, a_min * 1e3, r->runs, r->wall_time);
    assert_true(r->bracketed);
    /* the branch against the describing function: amplitude at each speed with a cycle */
    for (size_t k = 0; k < r->npoints; k++) {
        const rw_hunting_point *p = &r->points[k];
        double A = cycle_amplitude(&w, p->V);
        printf("#   V %6.2f m/s: A %.3f mm (describing function %.3f mm) %s\n", p->V, p->amplitude * 1e3, A * 1e3,
               p->alive ? "cycle" : "no cycle");
        if (p->alive && A > 1.5 * a_min)
            assert_close(p->amplitude, A, 0.15, 0);
    }
    /* one cycle family (lambda_e falls monotonically with A): the retries from the
     * shrunk cycle where it dies find nothing, and at least one was made */
    int retries = 0;
    for (size_t k = 0; k < r->npoints; k++)
        if (r->points[k].restart) {
            retries++;
            assert_false(r->points[k].alive);
        }
    assert_true(retries > 0);
    /* the lowest speed with a cycle >= a_min; the linear speed bounds it from below */
    assert_close(r->V, V_star, 0.05, 0);
    assert_true(r->V > V_lin);
    assert_true(r->V - r->v_dead <= cs.tol + 1e-9);
    free(r);
    rw_vehicle_free(v);
}

/* Nested cycles: Wickens' wheelset on wheels whose rolling-radius difference has a
 * second rise (a flange-like bump) beyond |y| = C2,
 *   dr(y) / 2 = g(y) = lambda0 ys tanh(y / ys) + sgn(y) L2 S2 [tanh((|y| - C2) / S2) + tanh(C2 / S2)].
 * Its describing-function conicity falls from lambda0 (the small supercritical branch),
 * rises again past A1 ~ 3 mm and falls once more past A2 ~ 5.5 mm: by
 * Vc(lambda_e(A)) = V a small stable cycle, an unstable one and a large stable one share
 * the speeds between the large cycle's fold Vc(lambda_e(A2)) and the small one's
 * Vc(lambda_e(A1)).  Followed down from a large cycle the continuation loses it at the fold
 * and must land on the small cycle, which lives down to Vc(lambda_e(a_min)).  Runs of
 * 450 m end before the fall from the large cycle onto the small one has settled, so the
 * plain run there is judged dead and the retry from 0.7 x the large cycle's state has to
 * find the small cycle (with 800 m runs the plain run settles on it by itself). */
#define L2 0.2
#define C2 4e-3
#define S2 1.5e-3
static double g_bump(double y)
{
    double u = fabs(y), sg = y >= 0 ? 1.0 : -1.0;
    return LAMBDA0 * YS * tanh(y / YS) + sg * L2 * S2 * (tanh((u - C2) / S2) + tanh(C2 / S2));
}

static int bump_cone(void *ctx, double y, double yaw, rw_wrgeom_state *out)
{
    double ye = g_bump(y) / LAMBDA0; /* the cone's dr = 2 lambda0 ye = 2 g */
    int rc = rw_dyn_cone_lookup(ctx, ye, yaw, out);
    double sy = 1.0 / cosh(y / YS), s2 = 1.0 / cosh((fabs(y) - C2) / S2);
    out->y = y;
    out->droll_dy *= (LAMBDA0 * sy * sy + L2 * s2 * s2) / LAMBDA0;
    return rc;
}

static double lambda_e_bump(double A) { return describing(g_bump, A); }

static void test_continuation_nested_cycles(void **state)
{
    (void)state;
    rw_vehicle *v = suspended();
    rw_dyn_cone cone = {0.46, LAMBDA0, 0.75, 1.0 / 0.3, 1.0 / 0.3};
    const wheelset w = wickens();
    /* the describing-function branch: its turning points */
    double v_fold_large = INFINITY, v_top_small = 0, a_fold = 0;
    for (double A = 0.5e-3; A < 12e-3; A += 0.05e-3) {
        double V = hurwitz(&w, lambda_e_bump(A));
        if (A < 3.5e-3 && V > v_top_small)
            v_top_small = V;
        if (A > 3.5e-3 && A < 9e-3 && V < v_fold_large) {
            v_fold_large = V;
            a_fold = A;
        }
    }
    const double a_min = 1e-3, V_star = hurwitz(&w, lambda_e_bump(a_min));
    /* from the 10 mm cycle */
    const cont_setup cs = {bump_cone, &cone, hurwitz(&w, lambda_e_bump(10e-3)), 0.5 * V_star, 0.03 * V_star,
                           0.005 * V_star, 450, 10e-3, a_min};
    rw_hunting_result *r = continuation(v, &cs);
    printf("# nested cycles: large cycle's fold %.2f m/s at %.1f mm, small branch up to %.2f m/s; continuation "
           "%.2f m/s (no cycle at %.2f) vs describing function %.2f m/s at %.0f mm; %d runs\n",
           v_fold_large, a_fold * 1e3, v_top_small, r->V, r->v_dead, V_star, a_min * 1e3, r->runs);
    int saved = 0;
    for (size_t k = 0; k < r->npoints; k++) {
        const rw_hunting_point *p = &r->points[k];
        printf("#   V %6.2f m/s: A %.3f mm %s%s\n", p->V, p->amplitude * 1e3, p->alive ? "cycle" : "no cycle",
               p->restart ? " (retry)" : "");
        saved += p->restart && p->alive;
    }
    assert_true(v_fold_large > V_star && v_fold_large < v_top_small); /* the reference has nested cycles */
    assert_true(r->bracketed);
    assert_close(r->V, V_star, 0.05, 0);
    assert_true(saved > 0);
    free(r);
    rw_vehicle_free(v);
}

/* A rigid two-axle bogie (Wickens, Fundamentals of Rail Vehicle Dynamics, 2003, "the
 * two-axle bogie with rigid frame"; docs/references.md "Wickens"): two wheelsets held at
 * x = +-a0 in a frame by a primary of 1e9 N/m and 1e9 N m/rad, the frame held to the
 * ground by ky2, kpsi2.  As one body of mass M = mf + 2 m and yaw inertia
 * I = If + 2 Iw + 2 m a0^2 its four wheels give
 *   lateral: 4 f22 (y'/V - psi),  yaw: 4 (f11 b^2 + f22 a0^2) psi'/V + 4 f11 b lambda y / r0
 * (the wheelsets' lateral forces at +-a0 add a yaw damping 4 f22 a0^2 / V; their
 * longitudinal creep moments from y +- a0 psi add to 4 f11 b lambda y / r0), the body of
 * hurwitz_body.  Checks: the library's linear bogie (rw_lin_critical_speed, nws 2) against
 * that closed form, and the continuation on saturating cones (ys 3 mm, so that the cycle
 * floor of 1 mm sits near the Hopf point: lambda_e(1 mm) = 0.97 lambda0) against the
 * closed form at the leading wheelset's describing-function conicity (the rear wheelset
 * runs at a smaller amplitude: 5 %). */
#define BOG_YS 3e-3
static int tanh_cone3(void *ctx, double y, double yaw, rw_wrgeom_state *out)
{
    double ye = BOG_YS * tanh(y / BOG_YS);
    int rc = rw_dyn_cone_lookup(ctx, ye, yaw, out);
    out->y = y;
    out->droll_dy *= 1.0 / (cosh(y / BOG_YS) * cosh(y / BOG_YS));
    return rc;
}

static double lambda_e3(double A)
{
    return lambda_e(A * YS / BOG_YS); /* lambda_e scales with A / ys */
}

static void test_continuation_rigid_bogie(void **state)
{
    (void)state;
    const double m = 1500, Iw = 700, mf = 2500, If = 1500, a0 = 1.25, b = 0.75, r0 = 0.46;
    const double ky2 = 1e6, kp2 = 5e6, kp1 = 1e9, ky1 = 1e9;
    rw_vehicle_body bd[4];
    memset(bd, 0, sizeof bd);
    bd[0] = (rw_vehicle_body){.name = "ws1", .type = RW_BODY_WHEELSET, .x = a0, .mass = m, .Iz = Iw, .Iy = 100,
                              .cg_height = r0, .wheel_radius = r0, .flange_back = 1.360, .contact_spacing = 2 * b};
    bd[1] = bd[0];
    bd[1].name = "ws2";
    bd[1].x = -a0;
    bd[2] = (rw_vehicle_body){.name = "frame", .type = RW_BODY_BOGIE, .mass = mf, .Iz = If, .Ix = 1000, .Iy = 1000,
                              .cg_height = r0};
    bd[3] = (rw_vehicle_body){.name = "ground", .type = RW_BODY_CARBODY, .mass = 1e9, .Iz = 1e12, .cg_height = r0};
    rw_vehicle_element el[3];
    memset(el, 0, sizeof el);
    el[0] = (rw_vehicle_element){.name = "primary1", .body1 = "frame", .body2 = "ws1", .x = a0, .ky = ky1, .krz = kp1};
    el[1] = (rw_vehicle_element){.name = "primary2", .body1 = "frame", .body2 = "ws2", .x = -a0, .ky = ky1, .krz = kp1};
    el[2] = (rw_vehicle_element){.name = "secondary", .body1 = "ground", .body2 = "frame", .ky = ky2, .krz = kp2};
    rw_vehicle_params p;
    memset(&p, 0, sizeof p);
    p.name = "rigid two-axle bogie on saturating cones";
    p.bodies = bd;
    p.nbodies = 4;
    p.elements = el;
    p.nelements = 3;
    p.rotating_mass = 1.0;
    rw_vehicle *v = NULL;
    if (rw_vehicle_new(&v, &p) < 0)
        fail_msg("%s", rw_error_message());
    assert_int_equal(v->npairs, 2);
    for (int k = 0; k < 2; k++)
        v->pairs[k].load = LOAD;
    v->cg_height = r0;
    double f11, f22;
    assert_int_equal(rw_lin_creep_coefficients(&f11, &f22, LOAD / 2 / cos(atan(LAMBDA0)), r0, 1 / 0.3, 1 / 0.3,
                                               atan(LAMBDA0), 2.1e11, 0.28),
                     0);
    const double M = mf + 2 * m, I = If + 2 * Iw + 2 * m * a0 * a0;
#define BOGIE_VC(lam) hurwitz_body(M, I, ky2, kp2, 4 * f22, 4 * (f11 * b * b + f22 * a0 * a0), 4 * f11 * b * (lam) / r0)
    const double V_hopf = BOGIE_VC(LAMBDA0), a_min = 1e-3, V_star = BOGIE_VC(lambda_e3(a_min));
    /* the library's linear bogie: the rigid closed form within the primary's flexibility */
    rw_lin_model lm;
    memset(&lm, 0, sizeof lm);
    lm.nws = 2;
    lm.m_ws = m;
    lm.I_ws = Iw;
    lm.ky1 = ky1;
    lm.kpsi1 = kp1;
    lm.a = a0;
    lm.m_frame = mf;
    lm.I_frame = If;
    lm.ky2 = ky2;
    lm.kpsi2 = kp2;
    lm.f11 = f11;
    lm.f22 = f22;
    lm.b = b;
    lm.r0 = r0;
    lm.lambda = LAMBDA0;
    double V_lin, f_lin;
    assert_int_equal(rw_lin_critical_speed(&V_lin, &f_lin, &lm, 5, 500, 1e-3), 0);
    rw_dyn_cone cone = {r0, LAMBDA0, b, 1.0 / 0.3, 1.0 / 0.3};
    const cont_setup cs = {tanh_cone3, &cone, 1.5 * V_hopf, 0.5 * V_hopf, 0.04 * V_star, 0.005 * V_star, 800, 6e-3,
                           a_min};
    rw_hunting_result *r = continuation(v, &cs);
    printf("# rigid two-axle bogie (f11 %.3g N, f22 %.3g N): closed-form Hopf %.2f m/s, linear bogie model %.2f m/s "
           "(%.2f Hz); continuation %.2f m/s (no cycle at %.2f) vs closed form at lambda_e(%.0f mm) %.2f m/s; "
           "%d runs, %.1f s\n",
           f11, f22, V_hopf, V_lin, f_lin, r->V, r->v_dead, a_min * 1e3, V_star, r->runs, r->wall_time);
    for (size_t k = 0; k < r->npoints; k++)
        printf("#   V %6.2f m/s: leading wheelset %.3f mm %s\n", r->points[k].V, r->points[k].amplitude * 1e3,
               r->points[k].alive ? "cycle" : "no cycle");
    assert_close(V_lin, V_hopf, 0.01, 0);
    /* the hunting frequency near the kinematic one of a rigid bogie (Klingel):
     * L = 2 pi sqrt(r0 b (1 + a0^2 / b^2) / lambda0), 16.06 m; inertia lowers it a little */
    const double L_kin = 2 * M_PI * sqrt(r0 * b * (1 + a0 * a0 / (b * b)) / LAMBDA0);
    printf("# rigid bogie: frequency at the Hopf point %.3f Hz, kinematic V / L %.3f Hz (L %.2f m)\n", f_lin,
           V_lin / L_kin, L_kin);
    assert_close(f_lin, V_lin / L_kin, 0.05, 0);
    assert_true(r->bracketed);
    assert_close(r->V, V_star, 0.05, 0);
    assert_true(r->V > 0.99 * V_hopf);
#undef BOGIE_VC
    free(r);
    rw_vehicle_free(v);
}

int main(void)
{
    rw_error_init_gsl();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_amplitude),
        cmocka_unit_test(test_continuation_describing_function),
        cmocka_unit_test(test_continuation_rigid_bogie),
        cmocka_unit_test(test_continuation_nested_cycles),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
