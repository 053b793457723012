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
 * and the lowest speed with a cycle of at least a_min is Vc(lambda_e(a_min)). */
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

static double lambda_e(double A)
{
    const int n = 4000;
    double s = 0;
    for (int i = 0; i < n; i++) {
        double t = 2 * M_PI * (i + 0.5) / n;
        s += tanh(A * sin(t) / YS) * sin(t);
    }
    return LAMBDA0 * YS / (M_PI * A) * s * (2 * M_PI / n);
}

typedef struct wheelset {
    double m, I, ky, kp, f11, f22, b, r0;
} wheelset;

static double hurwitz(const wheelset *w, double lambda)
{
    double a = 2 * w->f22, c = 2 * w->f11 * w->b * w->b, eps = lambda / (w->b * w->r0);
    double P = w->m * c + w->I * a, Q = w->m * w->kp + w->I * w->ky;
    double R = a * w->kp + c * w->ky, S = w->ky * w->kp + a * c * eps;
    return sqrt(P * R * a * c / (w->m * w->I * R * R + P * P * S - P * Q * R));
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

static void test_continuation_describing_function(void **state)
{
    (void)state;
    rw_vehicle *v = suspended();
    rw_dyn_cone cone = {0.46, LAMBDA0, 0.75, 1.0 / 0.3, 1.0 / 0.3};
    wheelset w = {1500, 700, 1e6, 1e6, 0, 0, 0.75, 0.46};
    assert_int_equal(rw_lin_creep_coefficients(&w.f11, &w.f22, LOAD / 2 / cos(atan(LAMBDA0)), 0.46, 1 / 0.3,
                                               1 / 0.3, atan(LAMBDA0), 2.1e11, 0.28),
                     0);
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

    rw_dyn_options dopt = RW_DYN_OPTIONS_INIT;
    dopt.creep_law = RW_DYN_CREEP_LINEAR;
    dopt.sample_distance = 0.25;
    dopt.k_rail = 0;
    rw_hunting_options o = RW_HUNTING_OPTIONS_INIT;
    o.dyn = &dopt;
    o.geometry_fn = tanh_cone;
    o.geometry_ctx = &cone;
    o.v_start = hurwitz(&w, lambda_e(4e-3)); /* on the 4 mm cycle */
    o.v_min = 0.5 * V_hopf;
    o.v_step = 0.04 * V_star;
    o.tol = 0.005 * V_star;
    o.length = 800;
    o.y0 = 4e-3;
    o.a_min = a_min;
    rw_hunting_result *r = malloc(sizeof *r);
    assert_non_null(r);
    if (rw_hunting_continuation(r, v, NULL, &o) < 0)
        fail_msg("%s", rw_error_message());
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
    assert_true(r->V - r->v_dead <= o.tol + 1e-9);
    free(r);
    rw_vehicle_free(v);
}

int main(void)
{
    rw_error_init_gsl();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_amplitude),
        cmocka_unit_test(test_continuation_describing_function),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
