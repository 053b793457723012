/* Tests for the vehicle dynamics: analytic limits of a free conical wheelset
 * (Klingel wavelength, pure-rolling curving shift), the balance speed on cant
 * (Newton's law for the whole vehicle), time-step / sampling convergence, and
 * the contact-state stream. */
#include "rw_test_support.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "railwear/config.h"
#include "railwear/creep.h"
#include "railwear/dynamics.h"
#include "railwear/error.h"
#include "railwear/kalker.h"
#include "railwear/line.h"
#include "railwear/profile.h"
#include "railwear/wrgeom.h"
#include "railwear/vehicle.h"

#define G_ACC 9.80665

/* ---- fixtures -------------------------------------------------------------------------- */

/* A wheelset without suspension.  With yaw_damping > 0 it is joined to a
 * carrier body of huge yaw inertia (it keeps the track direction) by a
 * soft yaw spring (5e5 N m/rad) and a yaw damper: they damp
 * the neutrally stable kinematic oscillation of the free wheelset; the steady
 * yaw angle is ~1e-4 rad, so the spring moment (~50 N m) moves the steady
 * shift by ~1e-5 of the pure-rolling value (2 f11 b^2 lambda / r0 ~ 1e6 N m
 * per unit relative shift). */
static rw_vehicle *free_wheelset(double mass, double Iz, double r0, int independent, double yaw_damping)
{
    rw_vehicle_body b[2];
    memset(b, 0, sizeof b);
    b[0].name = "ws";
    b[0].type = RW_BODY_WHEELSET;
    b[0].mass = mass;
    b[0].Iz = Iz;
    b[0].Iy = 100;
    b[0].cg_height = r0;
    b[0].wheel_radius = r0;
    b[0].flange_back = 1.360;
    b[0].contact_spacing = 1.5;
    b[0].independent = independent;
    b[0].brake = 1;
    b[1].name = "carrier";
    b[1].type = RW_BODY_CARBODY;
    b[1].mass = 1e3;
    b[1].Iz = 1e10;
    b[1].cg_height = r0;
    rw_vehicle_element e;
    memset(&e, 0, sizeof e);
    e.name = "yaw damper";
    e.body1 = "carrier";
    e.body2 = "ws";
    e.crz = yaw_damping;
    e.krz = 5e5;
    rw_vehicle_params p;
    memset(&p, 0, sizeof p);
    p.name = "free wheelset";
    p.bodies = b;
    p.nbodies = yaw_damping > 0 ? 2 : 1;
    p.elements = &e;
    p.nelements = yaw_damping > 0 ? 1 : 0;
    p.rotating_mass = 1.0;
    rw_vehicle *v = NULL;
    assert_int_equal(rw_vehicle_new(&v, &p), 0);
    /* the quasi-static loads are those of the wheelset alone */
    v->pairs[0].load = mass * G_ACC;
    v->cg_height = r0;
    return v;
}

/* straight run-in, then (optionally) a curve of radius R with cant h */
static rw_line *simple_line(double straight, double R, double curve, double cant, double V)
{
    rw_line_section sec[3];
    memset(sec, 0, sizeof sec);
    size_t n = 0;
    sec[n].type = RW_LINE_STRAIGHT;
    sec[n++].length = straight;
    if (R > 0) {
        sec[n].type = RW_LINE_CURVE;
        sec[n].length = curve;
        sec[n].radius = R;
        sec[n].direction = RW_LINE_LEFT;
        sec[n++].cant = cant;
    }
    rw_line_params p;
    memset(&p, 0, sizeof p);
    p.gauge = 1.435;
    p.contact_spacing = 1.5;
    p.mu_tread = p.mu_flange = 0.4;
    p.sections = sec;
    p.nsections = n;
    p.speed.mode = RW_LINE_SPEED_CONSTANT;
    p.speed.max_speed = V;
    p.speed.grid = 1;
    rw_line *L = NULL;
    assert_int_equal(rw_line_new(&L, &p), 0);
    return L;
}

typedef struct trace {
    rw_dynamics *d;
    size_t n, cap;
    double s[20000], y[20000], psi[20000];
} trace;

static int record(void *ctx, const rw_dyn_progress *pg)
{
    trace *tr = ctx;
    double st[4];
    rw_dynamics_body_state(tr->d, 0, st);
    if (tr->n < 20000) {
        tr->s[tr->n] = pg->s;
        tr->y[tr->n] = st[0];
        tr->psi[tr->n] = st[1];
        tr->n++;
    }
    return 0;
}

/* ---- Klingel --------------------------------------------------------------------------- */

/* Mean wavelength of y(s) from its upward zero crossings (linear interpolation);
 * at least five crossings. */
static double wavelength_of(const trace *tr, int *ncross)
{
    double zc[64];
    int nz = 0;
    for (size_t i = 1; i < tr->n && nz < 64; i++)
        if (tr->y[i - 1] < 0 && tr->y[i] >= 0)
            zc[nz++] = tr->s[i - 1] + (tr->s[i] - tr->s[i - 1]) * (-tr->y[i - 1]) / (tr->y[i] - tr->y[i - 1]);
    assert_true(nz >= 5);
    *ncross = nz;
    return (zc[nz - 1] - zc[0]) / (nz - 1);
}

static void test_klingel_wavelength(void **state)
{
    (void)state;
    const double r0 = 0.46, lambda = 0.1, b = 0.75;
    rw_dyn_cone cone = {r0, lambda, b, 1.0 / 0.3, 1.0 / 0.3};
    rw_vehicle *v = free_wheelset(1500, 700, r0, 0, 0);
    rw_line *L = simple_line(200, 0, 0, 0, 3.0);
    rw_dyn_options o = RW_DYN_OPTIONS_INIT;
    o.creep_law = RW_DYN_CREEP_LINEAR;
    o.sample_distance = 0.05;
    o.rtol = 1e-6;
    o.atol = 1e-9;
    rw_dynamics *d = NULL;
    assert_int_equal(rw_dynamics_new(&d, v, L, NULL, &o), 0);
    assert_int_equal(rw_dynamics_set_geometry_fn(d, 0, rw_dyn_cone_lookup, &cone), 0);
    rw_dynamics_set_initial(d, 0, 2e-3, 0, 0, 0);
    static trace tr;
    tr.d = d;
    tr.n = 0;
    int rc = rw_dynamics_run(d, NULL, record, &tr);
    if (rc < 0)
        fail_msg("run: %s", rw_error_message());
    int nz;
    double wl = wavelength_of(&tr, &nz);
    double klingel = 2 * M_PI * sqrt(r0 * b / lambda);
    printf("Klingel: wavelength %.4f m vs 2 pi sqrt(r0 b / lambda) = %.4f m (%.3f %%), %d crossings\n", wl,
           klingel, 100 * (wl - klingel) / klingel, nz);
    assert_close(wl, klingel, 0.02, 0);
    rw_dynamics_free(d);
    rw_line_free(L);
    rw_vehicle_free(v);
}

/* ---- lateral irregularity ----------------------------------------------------------- */

/* A wheelset on a cone with linear creep at walking speed follows Klingel's
 * kinematics relative to the rails, y'' = -k^2 (y - y_a), k = 2 pi / L_K: under an
 * alignment y_a = A sin(w s) its forced response is y = G A sin(w s) with
 * G = 1 / (1 - (w / k)^2) (started on it: y 0, yaw G A w).  Checked at 40 m
 * (G = 1.093 for L_K = 11.67 m); the same run with `lateral` off stays centred. */
static void test_alignment_response(void **state)
{
    (void)state;
    const double r0 = 0.46, lambda = 0.1, b = 0.75, V = 3.0, A = 2e-3, Lw = 40.0;
    rw_dyn_cone cone = {r0, lambda, b, 1.0 / 0.3, 1.0 / 0.3};
    const double k = 2 * M_PI / (2 * M_PI * sqrt(r0 * b / lambda)), w = 2 * M_PI / Lw;
    const double G = 1.0 / (1.0 - (w / k) * (w / k));
    rw_vehicle *v = free_wheelset(1500, 700, r0, 0, 0);
    rw_line *L = simple_line(200, 0, 0, 0, V);
    rw_irregularity_params ip;
    rw_irregularity_params_default(&ip);
    ip.type = RW_IRR_SINE;
    ip.wavelength = Lw;
    ip.amp_lateral = A;
    ip.amp_vertical = 0;
    rw_dyn_options o = RW_DYN_OPTIONS_INIT;
    o.creep_law = RW_DYN_CREEP_LINEAR;
    o.sample_distance = 0.05;
    o.rtol = 1e-6;
    o.atol = 1e-9;
    for (int on = 1; on >= 0; on--) {
        rw_dynamics *d = NULL;
        assert_int_equal(rw_dynamics_new(&d, v, L, NULL, &o), 0);
        assert_int_equal(rw_dynamics_set_geometry_fn(d, 0, rw_dyn_cone_lookup, &cone), 0);
        assert_int_equal(rw_dynamics_set_irregularity(d, on ? &ip : NULL, 0), 0);
        rw_dynamics_set_initial(d, 0, 0, on ? G * A * w : 0, on ? V * G * A * w : 0, 0);
        static trace tr;
        tr.d = d;
        tr.n = 0;
        if (rw_dynamics_run(d, NULL, record, &tr) < 0)
            fail_msg("run: %s", rw_error_message());
        /* least squares y ~ a sin(w s) + c cos(w s) over the run */
        double ss = 0, sc = 0, cc = 0, ys = 0, yc = 0, ymax = 0;
        for (size_t i = 0; i < tr.n; i++) {
            double si = sin(w * tr.s[i]), co = cos(w * tr.s[i]);
            ss += si * si; sc += si * co; cc += co * co;
            ys += tr.y[i] * si; yc += tr.y[i] * co;
            ymax = fmax(ymax, fabs(tr.y[i]));
        }
        double det = ss * cc - sc * sc, a = (ys * cc - yc * sc) / det, c = (yc * ss - ys * sc) / det;
        if (on) {
            printf("alignment %.0f m, %.1f mm: response %.4f (in phase) %.4f (quadrature) x A, "
                   "kinematic G = %.4f\n", Lw, A * 1e3, a / A, c / A, G);
            assert_close(a / A, G, 0.005, 0);
            assert_true(fabs(c / A) < 0.02);
        } else {
            assert_true(ymax < 1e-9); /* smooth rails: the wheelset stays centred */
        }
        rw_dynamics_free(d);
    }
    rw_line_free(L);
    rw_vehicle_free(v);
}

/* A cone whose rolling radii also grow with the square of the offset,
 * r = r0 +- lambda y + c y^2: symmetric, so on nominal gauge the rolling-radius
 * difference is 2 lambda y as on the plain cone. */
typedef struct quad_cone {
    rw_dyn_cone cone;
    double c;
} quad_cone;

static int quad_cone_lookup(void *ctx, double y, double yaw, rw_wrgeom_state *out)
{
    const quad_cone *q = ctx;
    int rc = rw_dyn_cone_lookup((void *)&q->cone, y, yaw, out);
    for (int s = 0; s < 2; s++)
        out->side[s].p[0].rolling_radius += q->c * y * y;
    return rc;
}

/* Gauge variation: each wheel meets its own rail.  On the quadratic cone widened by g
 * (each rail g/2 out) the left wheel sits at y - g/2 and the right at y + g/2 from its
 * rail, so r_L - r_R = 2 (lambda - c g) y: Klingel's wavelength with that conicity and
 * the contact half-spacing b + g/2.  lambda 0.1, c 5 /m, g 10 mm: 16.5 m against
 * 11.7 m on nominal gauge (9.5 m with the rails moved the wrong way). */
static void test_gauge_variation(void **state)
{
    (void)state;
    const double r0 = 0.46, lambda = 0.1, b = 0.75, cq = 5.0, g = 10e-3, Lw = 4000.0;
    quad_cone qc = {{r0, lambda, b, 1.0 / 0.3, 1.0 / 0.3}, cq};
    rw_vehicle *v = free_wheelset(1500, 700, r0, 0, 0);
    rw_line *L = simple_line(1200, 0, 0, 0, 3.0);
    /* rails in opposition on a 4 km wavelength: around x = 1000 m the gauge is g wider
       within 1.2 %, the alignment zero */
    rw_irregularity_params ip;
    rw_irregularity_params_default(&ip);
    ip.type = RW_IRR_SINE;
    ip.wavelength = Lw;
    ip.amp_lateral = 0.5 * g;
    ip.amp_vertical = 0;
    ip.phase_lr = M_PI;
    rw_dyn_options o = RW_DYN_OPTIONS_INIT;
    o.creep_law = RW_DYN_CREEP_LINEAR;
    o.sample_distance = 0.05;
    o.rtol = 1e-6;
    o.atol = 1e-9;
    o.s_start = 900;
    o.s_end = 1100;
    rw_dynamics *d = NULL;
    assert_int_equal(rw_dynamics_new(&d, v, L, NULL, &o), 0);
    assert_int_equal(rw_dynamics_set_geometry_fn(d, 0, quad_cone_lookup, &qc), 0);
    assert_int_equal(rw_dynamics_set_irregularity(d, &ip, 0), 0);
    rw_dynamics_set_initial(d, 0, 2e-3, 0, 0, 0);
    static trace tr;
    tr.d = d;
    tr.n = 0;
    if (rw_dynamics_run(d, NULL, record, &tr) < 0)
        fail_msg("run: %s", rw_error_message());
    int nz;
    double wl = wavelength_of(&tr, &nz);
    double expect = 2 * M_PI * sqrt(r0 * (b + 0.5 * g) / (lambda - cq * g));
    printf("gauge +%.0f mm on the quadratic cone: wavelength %.3f m vs %.3f m (nominal gauge %.3f m)\n", g * 1e3,
           wl, expect, 2 * M_PI * sqrt(r0 * b / lambda));
    assert_close(wl, expect, 0.02, 0);
    rw_dynamics_free(d);
    rw_line_free(L);
    rw_vehicle_free(v);
}

/* ---- steady curving -------------------------------------------------------------------- */

static void test_pure_rolling_curving(void **state)
{
    (void)state;
    const double r0 = 0.46, lambda = 0.05, b = 0.75, R = 1500;
    rw_dyn_cone cone = {r0, lambda, b, 1.0 / 0.3, 1.0 / 0.3};
    rw_vehicle *v = free_wheelset(1500, 700, r0, 0, 2e4);
    rw_line *L = simple_line(20, R, 300, 0, 2.0);
    rw_dyn_options o = RW_DYN_OPTIONS_INIT;
    o.creep_law = RW_DYN_CREEP_LINEAR;
    o.sample_distance = 1;
    rw_dynamics *d = NULL;
    assert_int_equal(rw_dynamics_new(&d, v, L, NULL, &o), 0);
    rw_dynamics_set_geometry_fn(d, 0, rw_dyn_cone_lookup, &cone);
    int rc = rw_dynamics_run(d, NULL, NULL, NULL);
    if (rc < 0)
        fail_msg("run: %s", rw_error_message());
    double st[4];
    rw_dynamics_body_state(d, 0, st);
    double y_pr = -r0 * b / (lambda * R);   /* outwards: to the right in a left curve */
    printf("pure rolling: y = %.4f mm vs -r0 b / (lambda R) = %.4f mm (%.3f %%), yaw %.2e rad\n", st[0] * 1e3,
           y_pr * 1e3, 100 * (st[0] - y_pr) / y_pr, st[1]);
    assert_close(st[0], y_pr, 0.01, 0);
    rw_dynamics_free(d);
    rw_line_free(L);
    rw_vehicle_free(v);
}

/* ---- balance speed on cant --------------------------------------------------------------- */

static void balance_case(double V, double R, double h, double *creep_lat, double *total_lat)
{
    const double r0 = 0.46;
    /* conicity 0.2: the pure-rolling shift at R 300 m is 5.75 mm, on the cone */
    rw_dyn_cone cone = {r0, 0.2, 0.75, 1.0 / 0.3, 1.0 / 0.3};
    rw_vehicle *v = free_wheelset(1500, 700, r0, 0, 2e4);
    rw_line *L = simple_line(20, R, 200, h, V);
    rw_dyn_options o = RW_DYN_OPTIONS_INIT;
    o.sample_distance = 1;
    rw_dynamics *d = NULL;
    assert_int_equal(rw_dynamics_new(&d, v, L, NULL, &o), 0);
    rw_dynamics_set_geometry_fn(d, 0, rw_dyn_cone_lookup, &cone);
    int rc = rw_dynamics_run(d, NULL, NULL, NULL);
    if (rc < 0)
        fail_msg("run: %s", rw_error_message());
    rw_dyn_pair_forces pf;
    assert_int_equal(rw_dynamics_pair_forces(d, 0, &pf), 0);
    *creep_lat = pf.creep_lateral;
    *total_lat = pf.total_lateral;
    rw_dynamics_free(d);
    rw_line_free(L);
    rw_vehicle_free(v);
}

static void test_balance_speed(void **state)
{
    (void)state;
    const double R = 300, h = 0.1, s0 = 1.5, m = 1500;
    double Vb = sqrt(G_ACC * R * h / s0), cl, tl;
    balance_case(Vb, R, h, &cl, &tl);
    double scale = m * G_ACC * h / s0;   /* gravity component in the track plane */
    printf("balance speed %.3f m/s: lateral creep force %.3f N (%.4f %% of m g h/s = %.1f N)\n", Vb, cl,
           100 * cl / scale, scale);
    assert_close(cl, 0.0, 0, 0.01 * scale);
    /* above the balance speed the wheels must supply m (V^2/R cos - g sin) (Newton) */
    double V2 = 1.4 * Vb, th = asin(h / s0);
    balance_case(V2, R, h, &cl, &tl);
    double need = m * (V2 * V2 / R * cos(th) - G_ACC * sin(th));
    printf("at %.3f m/s: wheel-rail lateral force %.2f N vs m a_nc = %.2f N\n", V2, tl, need);
    assert_close(tl, need, 0.01, 0);
}

/* ---- convergence ---------------------------------------------------------------------- */

/* A damped free wheelset on a cone (yaw damper to a carrier), started 1 or 3 mm off
 * centre on `straight` m of track and optionally a curve; the run's states go to
 * `sink` (may be NULL); returns the frictional work of both wheels, J. */
typedef struct cone_run {
    double lambda, straight, R, curve, cant, V; /* geometry and speed */
    double h_max, sample, rtol, sub, y0;        /* options and initial shift */
    double sub_creepage;                        /* rw_dyn_options.sub_sample_creepage (0) */
} cone_run;

static double run_on_cone(const cone_run *cr, const rw_contact_sink *sink, double st[4], size_t *sub_sampled,
                          double work[2])
{
    const double r0 = 0.46;
    rw_dyn_cone cone = {r0, cr->lambda, 0.75, 1.0 / 0.3, 1.0 / 0.3};
    rw_vehicle *v = free_wheelset(1500, 700, r0, 0, 2e4);
    rw_line *L = simple_line(cr->straight, cr->R, cr->curve, cr->cant, cr->V);
    rw_dyn_options o = RW_DYN_OPTIONS_INIT;
    o.h_max = cr->h_max;
    o.sample_distance = cr->sample;
    o.rtol = cr->rtol;
    o.sub_sample_distance = cr->sub;
    o.sub_sample_creepage = cr->sub_creepage;
    rw_dynamics *d = NULL;
    assert_int_equal(rw_dynamics_new(&d, v, L, NULL, &o), 0);
    rw_dynamics_set_geometry_fn(d, 0, rw_dyn_cone_lookup, &cone);
    rw_dynamics_set_initial(d, 0, cr->y0, 0, 0, 0);
    int rc = rw_dynamics_run(d, sink, NULL, NULL);
    if (rc < 0)
        fail_msg("run: %s", rw_error_message());
    if (st)
        rw_dynamics_body_state(d, 0, st);
    if (sub_sampled)
        *sub_sampled = rw_dynamics_stats(d)->sub_sampled;
    if (sub_sampled && cr->sub_creepage > 0) /* then the pairs pushed at the sub-intervals */
        *sub_sampled = rw_dynamics_stats(d)->sub_sampled_pairs;
    double w[2] = {rw_dynamics_wheel_work(d, 0), rw_dynamics_wheel_work(d, 1)};
    if (work)
        memcpy(work, w, sizeof w);
    rw_dynamics_free(d);
    rw_line_free(L);
    rw_vehicle_free(v);
    return w[0] + w[1];
}

static void test_step_convergence(void **state)
{
    (void)state;
    cone_run c1 = {0.15, 30, 200, 60, 0.05, 8.0, 0.02, 0.5, 1e-3, 0.0, 1e-3, 0.0};
    cone_run c2 = c1;
    c2.h_max = 0.01;
    c2.sample = 0.25;
    c2.rtol = 5e-4;
    double w1[2], w2[2];
    run_on_cone(&c1, NULL, NULL, NULL, w1);
    run_on_cone(&c2, NULL, NULL, NULL, w2);
    for (int i = 0; i < 2; i++) {
        printf("wheel %d creep work: %.4f J (h 20 ms, ds 0.5 m) vs %.4f J (halved): %.3f %%\n", i, w1[i], w2[i],
               100 * (w1[i] - w2[i]) / w2[i]);
        assert_close(w1[i], w2[i], 0.01, 0);
    }
}

/* ---- sink ------------------------------------------------------------------------------ */

typedef struct counter {
    size_t n;
    double ds_sum[2];
    int bad;
} counter;

static int count_push(void *ctx, const rw_contact_state *c)
{
    counter *k = ctx;
    k->n++;
    if (c->wheel < 0 || c->wheel > 1 || c->side != c->wheel || !(c->N > 0) || !(c->a > 0) || !(c->b > 0) ||
        !(c->V > 0) || !(c->mu > 0) || !(c->G > 0))
        k->bad++;
    k->ds_sum[c->wheel] += c->ds;
    return 0;
}

static void test_sink_stream(void **state)
{
    (void)state;
    const double r0 = 0.46;
    rw_dyn_cone cone = {r0, 0.05, 0.75, 1.0 / 0.3, 1.0 / 0.3};
    rw_vehicle *v = free_wheelset(1500, 700, r0, 0, 2e4);
    rw_line *L = simple_line(50, 500, 50.3, 0, 5.0);
    rw_dyn_options o = RW_DYN_OPTIONS_INIT;
    o.sample_distance = 0.5;
    rw_dynamics *d = NULL;
    assert_int_equal(rw_dynamics_new(&d, v, L, NULL, &o), 0);
    rw_dynamics_set_geometry_fn(d, 0, rw_dyn_cone_lookup, &cone);
    counter k = {0, {0, 0}, 0};
    rw_contact_sink sink = {count_push, &k};
    assert_int_equal(rw_dynamics_run(d, &sink, NULL, NULL), 0);
    assert_int_equal(k.bad, 0);
    assert_int_equal(k.n, 2 * 201);   /* 100.3 m / 0.5 m -> 201 samples, 2 wheels */
    assert_close(k.ds_sum[0], 100.3, 1e-12, 0);
    assert_close(k.ds_sum[1], 100.3, 1e-12, 0);
    rw_dynamics_free(d);
    rw_line_free(L);
    rw_vehicle_free(v);
}

/* Sub-sampled streaming (sub_sample_distance > 0): the integrator takes its own
 * steps, so the trajectory is the same for any sampling distance (bit for bit); the
 * states stand for exactly the distance travelled; an interval with several steps
 * is streamed as its sub-intervals; and on a smooth (damped Klingel) motion the
 * frictional work integrated from the interpolated states matches a run that lands
 * on samples 10 times denser. */
static double run_cone(double sample, double sub, counter *k, double st[4], size_t *sub_sampled)
{
    cone_run cr = {0.05, 100, 0, 0, 0, 5.0, 0.02, sample, 1e-3, sub, 3e-3, 0.0};
    rw_contact_sink sink = {count_push, k};
    return run_on_cone(&cr, &sink, st, sub_sampled, NULL);
}

static void test_sub_sampling(void **state)
{
    (void)state;
    double a[4], b[4], c[4];
    size_t na, nb, nc;
    counter ka = {0, {0, 0}, 0}, kb = {0, {0, 0}, 0}, kc = {0, {0, 0}, 0}, kr = {0, {0, 0}, 0};
    double wa = run_cone(0.5, 0.01, &ka, a, &na);
    double wb = run_cone(0.25, 0.01, &kb, b, &nb);
    /* same trajectory, whatever the sampling: the runs end at the same time (the last
     * sub-interval middle, 5 mm before the end) in the same state, bit for bit */
    for (int i = 0; i < 4; i++)
        assert_true(a[i] == b[i]);
    assert_int_equal(ka.bad + kb.bad, 0);
    assert_close(ka.ds_sum[0], 100.0, 1e-12, 0);
    assert_close(kb.ds_sum[1], 100.0, 1e-12, 0);
    /* steps of at most h_max = 20 ms at 5 m/s: every 0.5 m interval takes >= 5 steps, so
     * with sub-intervals of 0.25 m (m = 2) every interval is streamed as 2 states */
    double wc = run_cone(0.5, 0.25, &kc, c, &nc);
    assert_int_equal(nc, 200);
    assert_int_equal(kc.n, 2 * 2 * 200);
    assert_close(kc.ds_sum[0], 100.0, 1e-12, 0);
    /* reference: the classic mode landing every 0.05 m */
    double ref[4];
    size_t nr;
    double wr = run_cone(0.05, 0.0, &kr, ref, &nr);
    assert_int_equal(nr, 0);
    printf("frictional work: sub-sampled 0.5 m %.6g J, 0.25 m %.6g J, 0.5 m / 2 %.6g J; landing on 0.05 m %.6g J\n",
           wa, wb, wc, wr);
    assert_close(wa, wr, 0.005, 0);
    assert_close(wb, wr, 0.005, 0);
    assert_close(wc, wr, 0.005, 0);
    assert_close(a[0], ref[0], 0, 2e-6); /* final lateral shift, m: the landing only perturbs the steps */

    /* sub_sample_creepage: on this motion the wheelset's lateral velocity over V varies by
     * at most about 2e-4 within an interval.  With a bound of 0.01 it keeps one state per
     * interval (its middle, for the whole interval) on the same trajectory; with 1e-9 it is
     * pushed at the sub-intervals wherever the decaying motion still moves it by more */
    cone_run cr = {0.05, 100, 0, 0, 0, 5.0, 0.02, 0.5, 1e-3, 0.25, 3e-3, 0.01};
    counter kd = {0, {0, 0}, 0}, ke = {0, {0, 0}, 0};
    rw_contact_sink sd = {count_push, &kd}, se = {count_push, &ke};
    double dst[4], e[4];
    size_t nd, ne;
    double wd = run_on_cone(&cr, &sd, dst, &nd, NULL);
    for (int i = 0; i < 4; i++)
        assert_true(dst[i] == c[i]);
    assert_int_equal(nd, 0);
    assert_int_equal(kd.n, 2 * 200);
    assert_close(kd.ds_sum[0], 100.0, 1e-12, 0);
    assert_close(kd.ds_sum[1], 100.0, 1e-12, 0);
    assert_close(wd, wr, 0.005, 0);
    cr.sub_creepage = 1e-9;
    double we = run_on_cone(&cr, &se, e, &ne, NULL);
    printf("sub_sample_creepage 1e-9: %zu of 200 intervals at their sub-intervals\n", ne);
    assert_true(ne > 190 && ne <= 200);
    assert_int_equal(ke.n, 2 * (2 * ne + (200 - ne)));
    assert_close(ke.ds_sum[0], 100.0, 1e-12, 0);
    assert_close(we, wc, 1e-6, 0);
    for (int i = 0; i < 4; i++)
        assert_true(c[i] == e[i]);
}

/* the inline SHE law equals creep.h's */
static void test_she_matches_creep_module(void **state)
{
    (void)state;
    /* a wheelset braked hard on a straight: large creepage, saturated forces */
    const double r0 = 0.46;
    rw_dyn_cone cone = {r0, 0.05, 0.75, 1.0 / 0.3, 1.0 / 0.3};
    rw_vehicle *v = free_wheelset(1500, 700, r0, 0, 2e4);
    rw_line *L = simple_line(30, 300, 30, 0, 5.0);
    double fx[2];
    for (int law = 0; law < 2; law++) {
        rw_dyn_options o = RW_DYN_OPTIONS_INIT;
        o.creep_law = law ? RW_DYN_CREEP_POLACH : RW_DYN_CREEP_SHE;
        rw_creep_params cp = RW_CREEP_PARAMS_INIT;
        o.creep_params = &cp;
        rw_dynamics *d = NULL;
        assert_int_equal(rw_dynamics_new(&d, v, L, NULL, &o), 0);
        rw_dynamics_set_geometry_fn(d, 0, rw_dyn_cone_lookup, &cone);
        assert_int_equal(rw_dynamics_run(d, NULL, NULL, NULL), 0);
        fx[law] = rw_dynamics_wheel_work(d, 0);
        rw_dynamics_free(d);
    }
    /* Polach with kA = kS = 1 and SHE agree in the linear range to a few per cent */
    assert_close(fx[1], fx[0], 0.1, 0);
    rw_line_free(L);
    rw_vehicle_free(v);
}

/* ---- flange-tip running over a crossing (004 §5.1) --------------------------------------- */

typedef struct tipcheck {
    size_t n;
    double xiL, xiR, rL, rR, FxL, FxR, NL, dL;
} tipcheck;

static int tip_push(void *ctx, const rw_contact_state *c)
{
    tipcheck *k = ctx;
    if (c->distance < 25 || c->distance > 35)
        return 0;
    if (c->side == 0) {
        k->xiL = c->xi; k->rL = c->rolling_radius; k->FxL = c->Fx; k->NL = c->N; k->dL = c->contact_angle;
        k->n++;
    } else {
        k->xiR = c->xi; k->rR = c->rolling_radius; k->FxR = c->Fx;
    }
    return 0;
}

static void test_flange_tip_running(void **state)
{
    (void)state;
    const double r0 = 0.46;
    rw_dyn_cone cone = {r0, 0.05, 0.75, 1.0 / 0.3, 1.0 / 0.3};
    rw_vehicle *v = free_wheelset(1500, 700, r0, 0, 2e4);
    /* hold the yaw firmly: the tip's longitudinal creep moment must not steer it */
    v->p.elements[0].krz = 5e7;
    v->p.elements[0].crz = 2e5;
    rw_line_section sec[1] = {{RW_LINE_STRAIGHT, 60, 0, 0, 0, 0, 0, 0}};
    rw_line_feature ft[1] = {{RW_LINE_CROSSING, 20, 20, 1, RW_LINE_SIDE_LEFT, NULL}};
    rw_line_params lp;
    memset(&lp, 0, sizeof lp);
    lp.sections = sec;
    lp.nsections = 1;
    lp.features = ft;
    lp.nfeatures = 1;
    lp.speed.mode = RW_LINE_SPEED_CONSTANT;
    lp.speed.max_speed = 2.0;
    lp.speed.grid = 1;
    rw_line *L = NULL;
    assert_int_equal(rw_line_new(&L, &lp), 0);
    rw_dyn_options o = RW_DYN_OPTIONS_INIT;
    rw_dynamics *d = NULL;
    assert_int_equal(rw_dynamics_new(&d, v, L, NULL, &o), 0);
    rw_dynamics_set_geometry_fn(d, 0, rw_dyn_cone_lookup, &cone);
    rw_dyn_flange_tip tip = {-0.055, 0.0, r0 + 0.028, 1.0 / 0.015};   /* S1002-like flange height */
    assert_int_equal(rw_dynamics_set_flange_tip(d, 0, 0, &tip), 0);
    tipcheck k;
    memset(&k, 0, sizeof k);
    rw_contact_sink sink = {tip_push, &k};
    int rc = rw_dynamics_run(d, &sink, NULL, NULL);
    if (rc < 0)
        fail_msg("run: %s", rw_error_message());
    assert_true(k.n > 0);
    assert_close(k.rL, r0 + 0.028, 1e-12, 0);
    assert_close(k.dL, 0, 0, 1e-15);
    assert_close(k.NL, 1500 * G_ACC / 2, 0.01, 0);   /* whole wheel load on the tip, contact angle 0 */
    /* rigid axle, no traction: the creep forces balance (saturated: the tip
     * wheel slides) and the creepage difference is the radius difference
     * (kinematics, 002 §2.3) */
    double dxi = k.xiL - k.xiR, expect = -(k.rL - k.rR) / r0;
    printf("flange tip: xi L %.5f, R %.5f; difference %.5f vs -(r_tip - r_R)/r0 = %.5f; Fx %.1f / %.1f N\n", k.xiL,
           k.xiR, dxi, expect, k.FxL, k.FxR);
    assert_close(dxi, expect, 0.01, 0);
    assert_close(k.FxL, -k.FxR, 1e-6, 1e-6);
    rw_dynamics_free(d);
    rw_line_free(L);
    rw_vehicle_free(v);
}

/* ---- kinematic record and replay (wear sub-steps) -------------------------------------- */

/* The S1002 / 60E1 table of a wheelset moved laterally by `shift` on its axle: the
 * geometry at y is the original one at y - shift, every contact point shifted with it
 * (what the flange of a profile does when it is worn by `shift` along the lateral
 * direction, seen from the wheelset centre). */
typedef struct shifted_geometry {
    const rw_wrgeom_table *t;
    double shift;
} shifted_geometry;

static int shifted_lookup(void *ctx, double y, double yaw, rw_wrgeom_state *out)
{
    const shifted_geometry *g = ctx;
    int rc = rw_wrgeom_table_lookup(g->t, y - g->shift, yaw, out);
    out->y = y;
    for (int s = 0; s < 2; s++)
        for (int i = 0; i < out->side[s].n; i++)
            out->side[s].p[i].y_track += g->shift;
    return rc;
}

typedef struct state_list {
    size_t n;
    int wheel[4096], point[4096];
    double N[4096], angle[4096], y_wheel[4096], xi[4096], eta[4096];
} state_list;

static int list_push(void *ctx, const rw_contact_state *c)
{
    state_list *l = ctx;
    if (l->n < 4096) {
        l->wheel[l->n] = c->wheel;
        l->point[l->n] = c->point;
        l->N[l->n] = c->N;
        l->angle[l->n] = c->contact_angle;
        l->y_wheel[l->n] = c->y_wheel;
        l->xi[l->n] = c->xi;
        l->eta[l->n] = c->eta;
        l->n++;
    }
    return 0;
}

/* A replay on the recorded geometry gives back the run's states bit for bit; on the
 * geometry shifted by 0.3 mm away from the flanged rail the flange-contact samples are re-balanced by that shift
 * and give back the run's loads and contact points (the lateral force equation is
 * solved to 1e-3 of the wheel-pair load); held at the recorded position instead, the
 * flange loses its load. */
static void test_replay(void **state)
{
    (void)state;
    rw_profile *w = NULL, *rail = NULL;
    assert_int_equal(rw_profile_load(&w, "data/profiles/s1002.txt", RW_PROFILE_WHEEL), 0);
    assert_int_equal(rw_profile_load(&rail, "data/profiles/60e1.txt", RW_PROFILE_RAIL), 0);
    rw_wrgeom *g = NULL;
    rw_wrgeom_table *t = NULL;
    assert_int_equal(rw_wrgeom_new(&g, w, w, rail, rail, NULL), 0);
    rw_wrgeom_grid grid = RW_WRGEOM_GRID_INIT;
    grid.y_min = -0.012;
    grid.y_max = 0.012;
    assert_int_equal(rw_wrgeom_table_new(&t, g, &grid), 0);
    const double r0 = 0.46;
    rw_vehicle *v = free_wheelset(1500, 700, r0, 0, 2e4);
    rw_line *L = simple_line(20, 120, 60, 0, 8.0);   /* R 120 m: the outer flange runs against the rail */
    rw_dyn_options o = RW_DYN_OPTIONS_INIT;
    rw_dynamics *d = NULL;
    assert_int_equal(rw_dynamics_new(&d, v, L, NULL, &o), 0);
    shifted_geometry sg = {t, 0.0};
    rw_dynamics_set_geometry_fn(d, 0, shifted_lookup, &sg);
    rw_dyn_record *rec = NULL;
    assert_int_equal(rw_dyn_record_new(&rec), 0);
    rw_dynamics_set_record(d, rec);
    static state_list run, same, moved;
    memset(&run, 0, sizeof run);
    memset(&same, 0, sizeof same);
    memset(&moved, 0, sizeof moved);
    rw_contact_sink s_run = {list_push, &run}, s_same = {list_push, &same}, s_moved = {list_push, &moved};
    if (rw_dynamics_run(d, &s_run, NULL, NULL) < 0)
        fail_msg("run: %s", rw_error_message());
    rw_dynamics_set_record(d, NULL);
    assert_int_equal(rw_dyn_record_samples(rec), rw_dynamics_stats(d)->samples);
    rw_dyn_replay_stats st;
    assert_int_equal(rw_dynamics_replay(d, rec, 1e-3, &s_same, &st), 0);
    assert_int_equal(same.n, run.n);
    for (size_t i = 0; i < run.n; i++) {
        assert_true(same.N[i] == run.N[i] && same.xi[i] == run.xi[i] && same.y_wheel[i] == run.y_wheel[i]);
    }
    assert_true(st.balanced > 0);           /* flange contact in the curve */
    assert_true(st.max_shift == 0);
    /* the flanges moved 0.3 mm away from the outer (right) rail, as a worn flange does:
       re-balanced by 0.3 mm towards it */
    sg.shift = -0.3e-3;
    assert_int_equal(rw_dynamics_replay(d, rec, 1e-3, &s_moved, &st), 0);
    printf("replay: %zu samples, %zu flange samples re-balanced, %zu not, largest shift %.4f mm\n", st.samples,
           st.balanced, st.unbalanced, st.max_shift * 1e3);
    assert_int_equal(st.unbalanced, 0);
    /* the lateral force is not monotone on the flank: a few samples find an equal force
       a little further on (the nearest root of the bracket), so the largest shift is
       0.3 mm or a little more; the flange loads and their contact point are the run's */
    assert_true(st.max_shift > 0.29e-3 && st.max_shift < 0.36e-3);
    double nf[2] = {0, 0}, yf[2] = {0, 0};
    const state_list *ls[2] = {&run, &moved};
    for (int q = 0; q < 2; q++)
        for (size_t i = 0; i < ls[q]->n; i++)
            if (fabs(ls[q]->angle[i]) > 0.5) {
                nf[q] += ls[q]->N[i];
                yf[q] += ls[q]->N[i] * ls[q]->y_wheel[i];
            }
    printf("replay: flange load %.1f vs %.1f kN s, its mean contact point %.3f vs %.3f mm\n", nf[1] * 1e-3,
           nf[0] * 1e-3, 1e3 * yf[1] / nf[1], 1e3 * yf[0] / nf[0]);
    assert_true(nf[0] > 0);
    assert_close(nf[1], nf[0], 0.02, 0);
    assert_close(yf[1] / nf[1], yf[0] / nf[0], 0, 0.1e-3);
    /* without the re-balance the flange would lose its load */
    static state_list fixed;
    memset(&fixed, 0, sizeof fixed);
    rw_contact_sink s_fixed = {list_push, &fixed};
    assert_int_equal(rw_dynamics_replay(d, rec, 0, &s_fixed, &st), 0);
    double nf_run = 0, nf_fixed = 0;
    for (size_t i = 0; i < run.n; i++)
        if (fabs(run.angle[i]) > 0.5)
            nf_run += run.N[i];
    for (size_t i = 0; i < fixed.n; i++)
        if (fabs(fixed.angle[i]) > 0.5)
            nf_fixed += fixed.N[i];
    printf("replay: flange load without re-balance %.1f %% of the run's\n", 100 * nf_fixed / nf_run);
    assert_true(nf_fixed < 0.9 * nf_run);
    rw_dyn_record_free(rec);
    rw_dynamics_free(d);
    rw_line_free(L);
    rw_vehicle_free(v);
    rw_wrgeom_table_free(t);
    rw_wrgeom_free(g);
    rw_profile_free(w);
    rw_profile_free(rail);
}

/* The `dynamics:` section: its defaults are the integrator's own (RW_DYN_OPTIONS_INIT),
 * max_step is written in ms and y_range / y_step in mm; the creep law and the stepper
 * are names, checked with a "did you mean". */
static void test_config_schema(void **state)
{
    (void)state;
    rw_dyn_config c;
    rw_dyn_options ref = RW_DYN_OPTIONS_INIT;
    memset(&c, 0, sizeof c);
    assert_int_equal(rw_cfg_defaults(&rw_dyn_config_schema, &c), 0);
    assert_int_equal(c.creep_law, ref.creep_law);
    assert_int_equal(c.stepper, ref.stepper);
    assert_int_equal(c.contact_lead, ref.contact_lead);
    assert_close(c.max_step, ref.h_max, 1e-15, 0);
    assert_true(c.rtol == ref.rtol && c.atol == ref.atol); /* the same doubles: runs bit-identical */
    assert_int_equal(c.segments, 1);
    assert_string_equal(rw_dyn_creep_law_names[c.creep_law], "she");
    assert_string_equal(rw_dyn_stepper_names[c.stepper], "msbdf");
    /* every name of the dynamics is a law of creep.h */
    for (int i = 0; i < RW_DYN_CREEP_COUNT; i++)
        assert_non_null(rw_creep_law_find(rw_dyn_creep_law_names[i]));
    assert_null(rw_dyn_creep_law_names[RW_DYN_CREEP_COUNT]);
    assert_null(rw_dyn_stepper_names[RW_DYN_STEP_COUNT]);

    memset(&c, 0, sizeof c);
    assert_int_equal(rw_cfg_load_string(&rw_dyn_config_schema, "max_step: 5\ny_range: 12\ncreep_law: polach\n"
                                        "stepper: rk4\n", "t.yaml", ".", NULL, 0, &c), 0);
    assert_close(c.max_step, 5e-3, 1e-15, 0);
    assert_close(c.y_range, 12e-3, 1e-15, 0);
    assert_int_equal(c.creep_law, RW_DYN_CREEP_POLACH);
    assert_int_equal(c.stepper, RW_DYN_STEP_RK4);

    memset(&c, 0, sizeof c);
    assert_int_equal(rw_cfg_load_string(&rw_dyn_config_schema, "stepper: euler\n", "t.yaml", ".", NULL, 0, &c),
                     RW_EINPUT);
    memset(&c, 0, sizeof c);
    assert_int_equal(rw_cfg_load_string(&rw_dyn_config_schema, "creep_law: kalker\n", "t.yaml", ".", NULL, 0, &c),
                     RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "t.yaml:1:12: creep_law: unknown value 'kalker'"));
    memset(&c, 0, sizeof c);
    assert_int_equal(rw_cfg_load_string(&rw_dyn_config_schema, "creep_law: polah\n", "t.yaml", ".", NULL, 0, &c),
                     RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "did you mean 'polach'?"));
    memset(&c, 0, sizeof c);
    assert_int_equal(rw_cfg_load_string(&rw_dyn_config_schema, "max_step: 200\n", "t.yaml", ".", NULL, 0, &c),
                     RW_EINPUT);
    memset(&c, 0, sizeof c);
    assert_int_equal(rw_cfg_load_string(&rw_dyn_config_schema, "rtol: 0.5\n", "t.yaml", ".", NULL, 0, &c),
                     RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "rtol"));

    /* an index that is no law or stepper is refused by the integrator */
    rw_vehicle *v = free_wheelset(1500, 700, 0.46, 0, 0);
    rw_line *L = simple_line(20, 0, 0, 0, 3.0);
    rw_dyn_options o = RW_DYN_OPTIONS_INIT;
    rw_dynamics *d = NULL;
    o.creep_law = RW_DYN_CREEP_COUNT;
    assert_int_equal(rw_dynamics_new(&d, v, L, NULL, &o), RW_EINPUT);
    assert_null(d);
    o.creep_law = RW_DYN_CREEP_SHE;
    o.stepper = -1;
    assert_int_equal(rw_dynamics_new(&d, v, L, NULL, &o), RW_EINPUT);
    assert_null(d);
    rw_line_free(L);
    rw_vehicle_free(v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_klingel_wavelength),
        cmocka_unit_test(test_alignment_response),
        cmocka_unit_test(test_gauge_variation),
        cmocka_unit_test(test_pure_rolling_curving),
        cmocka_unit_test(test_balance_speed),
        cmocka_unit_test(test_step_convergence),
        cmocka_unit_test(test_sink_stream),
        cmocka_unit_test(test_sub_sampling),
        cmocka_unit_test(test_she_matches_creep_module),
        cmocka_unit_test(test_flange_tip_running),
        cmocka_unit_test(test_replay),
        cmocka_unit_test(test_config_schema),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
