/* railwear — Kik–Piotrowski non-Hertzian normal contact on a sampled gap
 * ([KP08] eqs. KP-1 .. KP-5, docs/references.md).  See include/railwear/kp.h. */
#include "railwear/kp.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "railwear/error.h"
#include "railwear/hertz.h"
#include "railwear/roots.h"

static const char *const model_names[] = {"hertz", "kik_piotrowski", NULL};
static const char *const rule_names[] = {"fixed", "hertz_ratio", NULL};

#define OO(f) offsetof(rw_contact_options, f)
static const rw_cfg_key contact_keys[] = {
    {.name = "model", .type = RW_CFG_ENUM, .def = "hertz", .enum_names = model_names, .offset = OO(model),
     .help = "normal contact of the damage sink: one Hertz ellipse per point, or Kik-Piotrowski patches "
             "from the real profiles (strips with their own position, angle and radius)"},
    {.name = "reduction_rule", .type = RW_CFG_ENUM, .def = "hertz_ratio", .enum_names = rule_names, .offset = OO(kp.rule),
     .help = "Kik-Piotrowski reduction: one eps (fixed, [KP08]) or Hertz's eps_x, eps_y for the region's "
             "effective curvatures (hertz_ratio, KP-6)"},
    {.name = "reduction", .type = RW_CFG_DOUBLE, .def = "0.55", .min = 0.3, .max = 1.0, .offset = OO(kp.reduction),
     .help = "Kik-Piotrowski virtual-penetration factor eps (0.55 in [KP08])"},
    {.name = "prominence", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .def = "0.002", .min = 0,
     .max = 0.1, .offset = OO(kp.prominence),
     .help = "a hump of the gap this high above the minimum beyond it separates two patches"},
};
#undef OO
const rw_cfg_schema rw_contact_schema = RW_CFG_SCHEMA("contact", rw_contact_options, contact_keys, NULL);

rw_kp_patch *rw_kp_patch_new(int cap)
{
    if (cap < 1 || cap > 100000) {
        RW_ERROR(RW_EINPUT, "Kik-Piotrowski patch: %d strips out of range (1 .. 100000)", cap);
        return NULL;
    }
    rw_kp_patch *p = calloc(1, sizeof *p + 8 * (size_t)cap * sizeof(double));
    if (!p) {
        RW_ERROR(RW_ENOMEM, "Kik-Piotrowski patch of %d strips", cap);
        return NULL;
    }
    double *a = (double *)(p + 1);
    double **arr[] = {&p->y, &p->xl, &p->pk, &p->R, &p->delta, &p->s_wheel, &p->s_rail, &p->dRds};
    for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++)
        *arr[i] = a + i * (size_t)cap;
    return p;
}

void rw_kp_patch_free(rw_kp_patch *p) { free(p); }

/* 8-point Gauss-Legendre on [0, 1] */
static const double GL_T[8] = {0.0198550717512319, 0.1016667612931866, 0.2372337950418355,
                               0.4082826787521751, 0.5917173212478249, 0.7627662049581645,
                               0.8983332387068134, 0.9801449282487681};
static const double GL_W[8] = {0.0506142681451881, 0.1111905172266872, 0.1568533229389436,
                               0.1813418916891810, 0.1813418916891810, 0.1568533229389436,
                               0.1111905172266872, 0.0506142681451881};

/* The nodes of strip_s2 in theta = (pi/2) t^2: weight pi t cos^2(theta) w and sin(theta). */
static const double *quad_nodes(void)
{
    static double node[16];
    static int done = 0; /* a race writes the same values */
    if (!done) {
        for (int k = 0; k < 8; k++) {
            double t = GL_T[k], th = 0.5 * M_PI * t * t, ct = cos(th);
            node[2 * k] = GL_W[k] * M_PI * t * ct * ct;
            node[2 * k + 1] = sin(th);
        }
        done = 1;
    }
    return node;
}

/* int over the strip u - u_max in [c1, c2], x in [-xl, xl] of sqrt(xl^2 - x^2) / r (KP-4):
 * the lateral integral in closed form, asinh(c2/q) - asinh(c1/q) = ln of one ratio
 * (q = xl sin(theta)), x = xl sin(theta), theta = (pi/2) t^2 so the logarithmic
 * singularity at r = 0 is integrable by Gauss-Legendre in t.  The ratios two nodes at a
 * time (SSE2: the same operations), the logarithms summed in node order. */
static double strip_s2(double xl, double c1, double c2)
{
    if (!(xl > 0.0))
        return 0.0;
    const double *nd = quad_nodes();
    double sum = 0.0, a1 = fabs(c1), a2 = fabs(c2), arg[8];
    /* asinh(a / q) = ln((a + sqrt(a^2 + q^2)) / q), asinh odd */
    const int side = c1 >= 0.0 ? 1 : (c2 <= 0.0 ? -1 : 0);
    int k = 0;
#if defined(__SSE2__)
    const __m128d va1 = _mm_set1_pd(a1), va2 = _mm_set1_pd(a2), vxl = _mm_set1_pd(xl);
    const __m128d s1 = _mm_set1_pd(a1 * a1), s2 = _mm_set1_pd(a2 * a2);
    for (; k < 8; k += 2) {
        __m128d q = _mm_mul_pd(vxl, _mm_set_pd(nd[2 * k + 3], nd[2 * k + 1])), q2 = _mm_mul_pd(q, q);
        __m128d r1 = _mm_add_pd(va1, _mm_sqrt_pd(_mm_add_pd(s1, q2)));
        __m128d r2 = _mm_add_pd(va2, _mm_sqrt_pd(_mm_add_pd(s2, q2)));
        __m128d v = side > 0 ? _mm_div_pd(r2, r1)
                             : (side < 0 ? _mm_div_pd(r1, r2) : _mm_div_pd(_mm_mul_pd(r1, r2), q2));
        _mm_storeu_pd(arg + k, v);
    }
#endif
    for (; k < 8; k++) {
        double q = xl * nd[2 * k + 1], q2 = q * q;
        double r1 = a1 + sqrt(a1 * a1 + q2), r2 = a2 + sqrt(a2 * a2 + q2);
        arg[k] = side > 0 ? r2 / r1 : (side < 0 ? r1 / r2 : r1 * r2 / q2);
    }
    for (k = 0; k < 8; k++)
        sum += nd[2 * k] * log(arg[k]);
    return 2.0 * xl * xl * sum;
}

/* The interval of the samples holding u (0 .. n-2; 0 below the first sample). */
static size_t interval_of(const rw_kp_gap *g, double u)
{
    size_t lo = 0, hi = g->n - 1;
    if (g->n < 2)
        return 0;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (g->u[mid] <= u)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* interval_of for u not below the u whose interval is i: walked on from i. */
static size_t interval_next(const rw_kp_gap *g, size_t i, double u)
{
    while (i + 2 < g->n && g->u[i + 1] <= u)
        i++;
    return i;
}

/* Position of u in interval i (n >= 2), for lerp. */
static double interval_t(const rw_kp_gap *g, size_t i, double u)
{
    return (u - g->u[i]) / (g->u[i + 1] - g->u[i]);
}

/* Linear interpolation of the samples v at position t of interval i. */
static inline double lerp(const double *v, size_t i, double t) { return v[i] + t * (v[i + 1] - v[i]); }

/* Region edge walking from the minimum k0 in direction dir (+1 / -1) for the level e:
 * where f reaches e, a hump ends it, or the samples end (open: *hit = 1). */
static double region_edge(const rw_kp_gap *g, size_t k0, int dir, double e, double prom, int *hit)
{
    size_t k = k0, peak = k0;
    for (;;) {
        int at_end = dir > 0 ? k + 1 >= g->n : k == 0;
        if (at_end) {
            if (dir > 0 ? g->open_hi : g->open_lo)
                *hit = 1;
            return g->u[k];
        }
        size_t nk = dir > 0 ? k + 1 : k - 1;
        if (g->f[nk] >= e) { /* crossing between k and nk */
            double t = (e - g->f[k]) / (g->f[nk] - g->f[k]);
            return g->u[k] + t * (g->u[nk] - g->u[k]);
        }
        if (g->f[nk] > g->f[peak])
            peak = nk;
        else if (g->f[nk] < g->f[peak] - prom)
            return g->u[peak]; /* a hump: the next minimum is another patch */
        k = nk;
    }
}

static int check_gap(const rw_kp_gap *g, int ny)
{
    if (!g || g->n < 1 || !g->u || !g->f || !g->R || !g->delta || !g->s_wheel || !g->s_rail || !g->dRds)
        return RW_ERROR(RW_EINPUT, "Kik-Piotrowski: incomplete gap sample");
    if (ny < 1)
        return RW_ERROR(RW_EINPUT, "Kik-Piotrowski: %d strips", ny);
    for (size_t k = 1; k < g->n; k++)
        if (!(g->u[k] > g->u[k - 1]))
            return RW_ERROR(RW_EINPUT, "Kik-Piotrowski: gap samples not increasing at %zu", k);
    return 0;
}

/* Strips of the region [u1, u2] at level e: centre, R and delta interpolated, x_l (KP-2).
 * The arc lengths and dR/ds come with strip_arcs once the approach is found (n >= 2). */
static void fill_strips(rw_kp_patch *p, int ny, const rw_kp_gap *g, double e, double kappa, double u1,
                        double u2)
{
    p->ny = ny;
    p->dy = (u2 - u1) / ny;
    p->u_lo = u1;
    p->u_hi = u2;
    size_t i = interval_of(g, u1 + 0.5 * p->dy);
    for (int j = 0; j < ny; j++) {
        double u = u1 + (j + 0.5) * p->dy;
        i = interval_next(g, i, u);
        double t = interval_t(g, i, u);
        p->y[j] = u;
        p->R[j] = lerp(g->R, i, t);
        p->delta[j] = lerp(g->delta, i, t);
        double gj = e - lerp(g->f, i, t);
        double A = cos(p->delta[j]) / (2.0 * p->R[j]);
        p->xl[j] = gj > 0.0 && A > 0.0 ? sqrt(kappa * gj / A) : 0.0;
    }
}

/* The strips' wheel and rail arc lengths and dR/ds at their centres (fill_strips). */
static void strip_arcs(rw_kp_patch *p, const rw_kp_gap *g)
{
    size_t i = p->ny > 0 ? interval_of(g, p->y[0]) : 0;
    for (int j = 0; j < p->ny; j++) {
        i = interval_next(g, i, p->y[j]);
        double t = interval_t(g, i, p->y[j]);
        p->s_wheel[j] = lerp(g->s_wheel, i, t);
        p->s_rail[j] = lerp(g->s_rail, i, t);
        p->dRds[j] = lerp(g->dRds, i, t);
    }
}

/* Hertz's eps_x = A a^2 / delta, eps_y = B b^2 / delta for the rolling curvature A
 * and the lateral curvature B (KP-6). */
static int hertz_ratio(double *ex, double *ey, double A, double B)
{
    rw_hertz h;
    RW_CHECK(rw_hertz_solve(&h, 1.0, A, B, 1e11));
    *ex = A * h.a * h.a / h.delta;
    *ey = B * h.b * h.b / h.delta;
    return 0;
}

static void empty_patch(rw_kp_patch *p, double delta0)
{
    p->ny = 0;
    p->dy = 0.0;
    p->N = 0.0;
    p->approach = delta0;
    p->u_lo = p->u_hi = p->u_max = 0.0;
    p->area = p->p_max = p->p_elastic = p->a_eq = p->b_eq = 0.0;
    p->eps = 0.5;
    p->kappa = 1.0;
}

/* The gap's contact point for the solves on it: the sample k0 of least gap and the
 * rolling curvature A there (KP-6). */
typedef struct gap_point {
    size_t k0;
    double A;
} gap_point;

static int gap_point_of(gap_point *gp, const rw_kp_gap *gap, int ny)
{
    RW_CHECK(check_gap(gap, ny));
    gp->k0 = rw_index_of_min(gap->f, gap->n);
    gp->A = cos(gap->delta[gp->k0]) / (2.0 * gap->R[gp->k0]);
    return 0;
}

/* rw_kp_from_approach without the strips' arc lengths (strip_arcs), on the contact point
 * gp of the gap, with the fixed point of KP-6 started at eps_start (> 0). */
static int from_approach(rw_kp_patch *out, int ny, const rw_kp_gap *gap, const gap_point *gp, double delta0,
                         double Estar, const rw_kp_options *opt, double eps_start)
{
    rw_kp_options o = RW_KP_OPTIONS_INIT;
    if (opt)
        o = *opt;
    if (!(delta0 > 0.0) || !(Estar > 0.0) || !(o.reduction > 0.0 && o.reduction <= 1.0))
        return RW_ERROR(RW_EINPUT, "Kik-Piotrowski: approach %g m, E* %g Pa, eps %g out of range", delta0, Estar,
                        o.reduction);
    out->hit_window = 0;
    const size_t k0 = gp->k0;
    if (gap->n < 2) {
        empty_patch(out, delta0);
        return 0;
    }
    double eps = o.rule == RW_KP_HERTZ_RATIO ? eps_start : o.reduction, kappa = 1.0, u1 = 0.0, u2 = 0.0, e = 0.0;
    for (int it = 0; it < 30; it++) {
        e = eps * delta0 + gap->f[k0]; /* KP-1 */
        out->hit_window = 0;
        u1 = region_edge(gap, k0, -1, e, o.prominence, &out->hit_window);
        u2 = region_edge(gap, k0, +1, e, o.prominence, &out->hit_window);
        if (o.rule != RW_KP_HERTZ_RATIO || !(u2 > u1))
            break;
        double ex, ey; /* KP-6 */
        RW_CHECK(hertz_ratio(&ex, &ey, gp->A, eps * delta0 / (0.25 * (u2 - u1) * (u2 - u1))));
        kappa = ex / ey;
        if (fabs(ey - eps) < 1e-6)
            break;
        eps = ey;
    }
    out->eps = eps;
    out->kappa = kappa;
    if (!(u2 > u1)) {
        empty_patch(out, delta0);
        return 0;
    }
    fill_strips(out, ny, gap, e, kappa, u1, u2);
    /* the point of largest interpenetration and the sums of KP-4 */
    double um = gap->u[k0], s1 = 0.0, s2 = 0.0, xlmax = 0.0, area = 0.0;
    for (int j = 0; j < ny; j++) {
        double xl = out->xl[j], c = out->y[j] - um;
        s1 += 0.5 * M_PI * xl * xl * out->dy;
        s2 += strip_s2(xl, c - 0.5 * out->dy, c + 0.5 * out->dy);
        area += 2.0 * xl * out->dy;
        if (xl > xlmax)
            xlmax = xl;
    }
    if (!(s2 > 0.0)) {
        empty_patch(out, delta0);
        return 0;
    }
    out->u_max = um;
    out->approach = delta0;
    out->N = M_PI * Estar * delta0 * s1 / s2; /* KP-4 */
    for (int j = 0; j < ny; j++)
        out->pk[j] = out->N * out->xl[j] / s1; /* KP-3 */
    out->p_max = out->N * xlmax / s1;         /* KP-5 */
    out->p_elastic = out->p_max;
    out->area = area;
    /* equivalent ellipse: same area, a/b = x_l,max / half-width */
    double ratio = xlmax / (0.5 * (u2 - u1));
    out->a_eq = sqrt(area * ratio / M_PI);
    out->b_eq = sqrt(area / (M_PI * ratio));
    return 0;
}

int rw_kp_from_approach(rw_kp_patch *out, int ny, const rw_kp_gap *gap, double delta0, double Estar,
                        const rw_kp_options *opt)
{
    gap_point gp;
    RW_CHECK(gap_point_of(&gp, gap, ny));
    RW_CHECK(from_approach(out, ny, gap, &gp, delta0, Estar, opt, 0.5));
    strip_arcs(out, gap);
    return 0;
}

/* Load of the patch with every strip's peak cut at p_cut (KP-7): each strip keeps its
 * half-length and a semi-elliptic pressure of peak min(pk, p_cut). */
static double cut_load(const rw_kp_patch *p, double p_cut)
{
    if (!(p_cut > 0.0))
        return p->N;
    double el = 0.0, cut = 0.0;
    for (int j = 0; j < p->ny; j++) {
        el += p->xl[j] * p->pk[j];
        cut += p->xl[j] * (p->pk[j] < p_cut ? p->pk[j] : p_cut); /* fmin: p_cut > 0 */
    }
    return el > 0.0 ? p->N * cut / el : 0.0;
}

/* The approach whose patch carries N, the strips cut at p_cut when p_cut > 0: secant
 * on log N(log delta), the slope bounded (Hertz: 3/2). */
static int solve_load(rw_kp_patch *out, int ny, const rw_kp_gap *gap, double N, double Estar, double guess,
                      const rw_kp_options *opt, double p_cut)
{
    if (!(N > 0.0) || !isfinite(N))
        return RW_ERROR(RW_EINPUT, "Kik-Piotrowski: normal force %g N must be > 0", N);
    gap_point gp;
    RW_CHECK(gap_point_of(&gp, gap, ny));
    double d = guess > 0.0 ? guess : 1e-4, dprev = 0.0, Nprev = 0.0, p = 1.5, eps = 0.5, load = 0.0;
    for (int it = 0; it < 60; it++) {
        RW_CHECK(from_approach(out, ny, gap, &gp, d, Estar, opt, eps));
        load = cut_load(out, p_cut);
        if (out->N > 0.0)
            eps = out->eps; /* the next approach starts KP-6 where this one ended */
        if (load > 0.0 && fabs(load / N - 1.0) <= 1e-5)
            return 0;
        if (!(load > 0.0)) { /* below the first sample: open the region */
            dprev = 0.0;
            d *= 4.0;
            continue;
        }
        if (dprev > 0.0 && Nprev > 0.0 && d != dprev && load != Nprev) {
            double ps = log(load / Nprev) / log(d / dprev);
            p = isfinite(ps) ? fmin(4.0, fmax(0.5, ps)) : 1.5;
        }
        dprev = d;
        Nprev = load;
        double step = pow(N / load, 1.0 / p);
        d *= fmin(8.0, fmax(0.125, step));
    }
    return RW_ERROR(RW_ENUMERIC, "Kik-Piotrowski: no approach carries N = %g N (last %g N at %g m)", N, load, d);
}

/* The elastic patch carrying N, without the strips' arc lengths (strip_arcs). */
static int solve_elastic(rw_kp_patch *out, int ny, const rw_kp_gap *gap, double N, double Estar, double guess,
                         const rw_kp_options *opt)
{
    RW_CHECK(solve_load(out, ny, gap, N, Estar, guess, opt, 0.0));
    out->p_elastic = out->p_max;
    return 0;
}

int rw_kp_solve(rw_kp_patch *out, int ny, const rw_kp_gap *gap, double N, double Estar, double guess,
                const rw_kp_options *opt)
{
    RW_CHECK(solve_elastic(out, ny, gap, N, Estar, guess, opt));
    strip_arcs(out, gap);
    return 0;
}

int rw_kp_solve_cut(rw_kp_patch *out, int ny, const rw_kp_gap *gap, double N, double Estar, double guess,
                    const rw_kp_options *opt, double p_cut)
{
    RW_CHECK(solve_elastic(out, ny, gap, N, Estar, guess, opt));
    const double p_el = out->p_max;
    if (p_cut > 0.0 && !(p_el <= p_cut)) {
        /* Hertz: the approach grows as s^2 >= p0 / p_c (HZ-P's small-cut limit 8 p0 / (3 pi p_c)) */
        RW_CHECK(solve_load(out, ny, gap, N, Estar, out->approach * p_el / p_cut, opt, p_cut));
        out->N = cut_load(out, p_cut);
        for (int j = 0; j < out->ny; j++)
            out->pk[j] = fmin(out->pk[j], p_cut);
        out->p_max = fmin(out->p_max, p_cut);
        out->p_elastic = p_el;
    }
    strip_arcs(out, gap);
    return 0;
}
