/* railwear — wheel and rail profiles generated from their public definitions.
 *
 * All construction is done in mm in the profile frame of profile.h and converted to
 * metres at the end.  Curves are sampled every SAMPLE_DS of arc length with every
 * section joint included, then interpolated by rw_profile (smoothing 0). */
#include "railwear/profgen.h"

#include <ctype.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <gsl/gsl_vector.h>

#include "railwear/error.h"
#include "railwear/refdims.h"
#include "railwear/roots.h"
#include "railwear/vec.h"

#define SAMPLE_DS 0.1 /* mm */

/* ---- point buffer (mm) -------------------------------------------------------------- */

typedef struct {
    double *y, *z;
    size_t n, cap;
    int oom;
} pbuf;

static void pb_add(pbuf *b, double y, double z)
{
    if (b->oom)
        return;
    if (b->n > 0 && hypot(y - b->y[b->n - 1], z - b->z[b->n - 1]) < 1e-5)
        return;
    size_t cap_y = b->cap; /* one capacity for both: it grows last */
    if (RW_VEC_RESERVE(b->y, cap_y, b->n + 1, 1024) < 0 || RW_VEC_RESERVE(b->z, b->cap, b->n + 1, 1024) < 0) {
        b->oom = 1;
        return;
    }
    b->y[b->n] = y;
    b->z[b->n] = z;
    b->n++;
}

static void pb_free(pbuf *b)
{
    free(b->y);
    free(b->z);
}

/* Straight line to (y1, z1); the start is the last point. */
static void pb_line(pbuf *b, double y1, double z1)
{
    double y0 = b->y[b->n - 1], z0 = b->z[b->n - 1];
    size_t m = (size_t)ceil(hypot(y1 - y0, z1 - z0) / SAMPLE_DS);
    if (m < 1)
        m = 1;
    for (size_t k = 1; k <= m; k++) {
        double t = (double)k / (double)m;
        pb_add(b, y0 + t * (y1 - y0), z0 + t * (z1 - z0));
    }
}

/* Circular arc centre (yc, zc), radius r, angle a0 -> a1 (rad, from +y towards +z);
 * the start point is added too (dropped when it repeats the last point). */
static void pb_arc(pbuf *b, double yc, double zc, double r, double a0, double a1)
{
    size_t m = (size_t)ceil(fabs(a1 - a0) * r / SAMPLE_DS);
    if (m < 1)
        m = 1;
    for (size_t k = 0; k <= m; k++) {
        double a = a0 + (a1 - a0) * (double)k / (double)m;
        pb_add(b, yc + r * cos(a), zc + r * sin(a));
    }
}

/* Profile from a buffer in mm. */
static int pb_finish(rw_profile **out, pbuf *b, rw_profile_kind kind, const char *name,
                     double inner_face)
{
    int rc = 0;
    *out = NULL;
    if (b->oom) {
        rc = RW_ERROR(RW_ENOMEM, "profile generator %s: out of memory", name);
        goto cleanup;
    }
    for (size_t i = 0; i < b->n; i++) {
        b->y[i] *= 1e-3;
        b->z[i] *= 1e-3;
    }
    rc = rw_profile_new_from_points(out, b->y, b->z, b->n, kind, 0.0);
    if (rc < 0) {
        rw_error_prefix("profile generator %s: ", name);
        goto cleanup;
    }
    rw_profile_set_name(*out, name);
    if (kind == RW_PROFILE_WHEEL)
        rw_profile_set_inner_face(*out, inner_face);
cleanup:
    pb_free(b);
    return rc;
}

/* ---- S1002 (EN 13715 / UIC 510-2), sections A..H ---------------------------------------
 * F(S) = offset towards the rail from the tape circle, S lateral from the tape circle
 * (flange at negative S); profile frame y = S, z = -F.  Coefficients: DLR (Netter). */

static const double S1002_BOUND[9] = {60.0,          32.15796,      -26.0,         -35.0,
                                      -38.426669071, -39.764473993, -49.662510381, -62.764705882,
                                      -70.0};

/* Arc sections D, F, G, H: F = Fc + sgn sqrt(R^2 - (S - Sc)^2). */
static const struct { double fc, r, sc, sgn; } S1002_ARC[8] = {
    [3] = {16.446, 13.0, -26.210665, -1.0},
    [5] = {8.834924130, 20.0, -58.558326413, 1.0},
    [6] = {16.0, 12.0, -55.0, 1.0},
    [7] = {9.519259302, 20.5, -49.5, 1.0},
};

/* p(S) = sum c[k] S^k, k = 0 .. deg, and p'(S) by Horner's scheme. */
static void poly_eval(const double *c, int deg, double S, double *p, double *dp)
{
    double f = 0.0, d = 0.0;
    for (int k = deg; k >= 0; k--) {
        f = f * S + c[k];
        if (k > 0)
            d = d * S + (double)k * c[k];
    }
    *p = f;
    *dp = d;
}

static void s1002_F(int sec, double S, double *F, double *dF)
{
    switch (sec) {
    case 0: /* A: tread outer cone 1:15 */
        *F = 1.364323640 - 0.066666667 * S;
        *dF = -0.066666667;
        return;
    case 1: { /* B: tread polynomial */
        static const double c[9] = {0.0,           -3.358537058e-02, 1.565681624e-03,
                                    -2.810427944e-05, 5.844240864e-08, -1.562379023e-08,
                                    5.309217349e-15, -5.957839843e-12, 2.646656573e-13};
        poly_eval(c, 8, S, F, dF);
        return;
    }
    case 2: { /* C: flange root polynomial, F = -(sum) */
        static const double c[8] = {4.320221063e+03, 1.038384026e+03, 1.065501873e+02,
                                    6.051367875,     2.054332446e-01, 4.169739389e-03,
                                    4.687195829e-05, 2.252755540e-07};
        double f, d;
        poly_eval(c, 7, S, &f, &d);
        *F = -f;
        *dF = -d;
        return;
    }
    case 4: /* E: flange flank line */
        *F = -93.576667419 - 2.747477419 * S;
        *dF = -2.747477419;
        return;
    default: {
        double u = S - S1002_ARC[sec].sc, r = S1002_ARC[sec].r;
        double q = sqrt(fmax(r * r - u * u, 0.0));
        *F = S1002_ARC[sec].fc + S1002_ARC[sec].sgn * q;
        *dF = q > 0 ? -S1002_ARC[sec].sgn * u / q : -S1002_ARC[sec].sgn * copysign(INFINITY, u);
        return;
    }
    }
}

static int s1002_section(double S)
{
    if (S > 60.0 + 1e-12 || S < -70.0 - 1e-12)
        return -1;
    for (int k = 0; k < 8; k++)
        if (S >= S1002_BOUND[k + 1])
            return k;
    return 7;
}

int rw_profgen_s1002_eval(double y, double *z, double *dzdy)
{
    double S = y * 1e3, F, dF;
    int sec = s1002_section(S);
    if (sec < 0)
        return -1;
    s1002_F(sec, S, &F, &dF);
    if (z)
        *z = -F * 1e-3;
    if (dzdy)
        *dzdy = -dF;
    return sec;
}

static void s1002_points(pbuf *b)
{
    /* from the flange back (S = -70) to the outer tread (S = +60) */
    for (int sec = 7; sec >= 0; sec--) {
        double S0 = S1002_BOUND[sec + 1], S1 = S1002_BOUND[sec];
        if (S1002_ARC[sec].r > 0) {
            double r = S1002_ARC[sec].r, sc = S1002_ARC[sec].sc, fc = S1002_ARC[sec].fc;
            double sg = S1002_ARC[sec].sgn;
            double a0 = acos(fmax(-1.0, fmin(1.0, (S0 - sc) / r)));
            double a1 = acos(fmax(-1.0, fmin(1.0, (S1 - sc) / r)));
            size_t m = (size_t)ceil(fabs(a1 - a0) * r / SAMPLE_DS);
            for (size_t k = (sec == 7 ? 0 : 1); k <= m; k++) {
                double a = a0 + (a1 - a0) * (double)k / (double)m;
                double S = sc + r * cos(a), F = fc + sg * r * sin(a);
                if (k == m) { /* joints exactly on the bounds */
                    double dF;
                    S = S1;
                    s1002_F(sec, S, &F, &dF);
                }
                pb_add(b, S, -F);
            }
        } else {
            double S = S0;
            while (S < S1) {
                double F, dF;
                s1002_F(sec, S, &F, &dF);
                double dS = SAMPLE_DS / sqrt(1.0 + dF * dF);
                S = fmin(S + dS, S1);
                if (S1 - S < 0.2 * dS)
                    S = S1;
                s1002_F(sec, S, &F, &dF);
                pb_add(b, S, -F);
            }
        }
    }
}

static int gen_s1002(rw_profile **out, const char *name)
{
    pbuf b = {0};
    s1002_points(&b);
    return pb_finish(out, &b, RW_PROFILE_WHEEL, name, 0.070);
}

/* ---- Vignole rail heads (60E1 and relatives) ---------------------------------------------
 * Right half (y >= 0) of the head, symmetric: crown arc R1 centred (0, -R1) to y1; arc
 * R2 tangent to y2; arc R3 tangent until the tangent has the flank slope (1:20); flank
 * line down to a fillet Rf tangent to the head underside (a line of slope 1:us through
 * (0, zu)); the half ends at the fillet's outermost point (vertical tangent), so y is
 * monotonic over the whole head. */

typedef struct {
    double r1, y1, r2, y2, r3, flank; /* flank: dy/dz magnitude (1/20) */
    double rf, under_slope, under_z0; /* fillet, underside dz/dy, underside z at y = 0 */
} head_def;

typedef struct {
    double c2y, c2z, c3y, c3z, p1z, p2z, p3y, p3z, c4y, c4z, t4y, t4z;
} head_geo;

static void head_geometry(const head_def *h, head_geo *g)
{
    double p1y = h->y1;
    g->p1z = -h->r1 + sqrt(h->r1 * h->r1 - p1y * p1y);
    /* R2 centre on the line P1 -> C1 at distance r2 from P1 */
    double ux = (0.0 - p1y) / h->r1, uz = (-h->r1 - g->p1z) / h->r1;
    g->c2y = p1y + h->r2 * ux;
    g->c2z = g->p1z + h->r2 * uz;
    double dy = h->y2 - g->c2y;
    g->p2z = g->c2z + sqrt(h->r2 * h->r2 - dy * dy);
    double vx = (g->c2y - h->y2) / h->r2, vz = (g->c2z - g->p2z) / h->r2;
    g->c3y = h->y2 + h->r3 * vx;
    g->c3z = g->p2z + h->r3 * vz;
    /* outward normal of the flank: perpendicular to (flank, -1) -> (1, flank)/norm */
    double nn = hypot(1.0, h->flank);
    g->p3y = g->c3y + h->r3 * 1.0 / nn;
    g->p3z = g->c3z + h->r3 * h->flank / nn;
    /* fillet centre: flank offset inwards by rf meets underside offset inwards by rf */
    double n1y = 1.0 / nn, n1z = h->flank / nn;      /* flank outward normal */
    double m = h->under_slope, mn = hypot(1.0, m);
    double n2y = m / mn, n2z = -1.0 / mn;            /* underside outward normal (down-out) */
    /* flank line: n1 . (P - P3) = 0; underside: n2 . (P - (0, zu)) = 0; offsets -rf */
    double a11 = n1y, a12 = n1z, b1 = n1y * g->p3y + n1z * g->p3z - h->rf;
    double a21 = n2y, a22 = n2z, b2 = n2y * 0.0 + n2z * h->under_z0 - h->rf;
    double det = a11 * a22 - a12 * a21;
    g->c4y = (b1 * a22 - a12 * b2) / det;
    g->c4z = (a11 * b2 - a21 * b1) / det;
    g->t4y = g->c4y + h->rf * n1y;
    g->t4z = g->c4z + h->rf * n1z;
}

/* Analytic right-half head for |y| <= p3y (mm); section 0..2 arcs, 3 flank. */
static int head_eval(const head_def *h, const head_geo *g, double y, double *z, double *dz)
{
    double a = fabs(y), sg = y < 0 ? -1.0 : 1.0, q, u;
    int sec;
    if (a <= h->y1) {
        u = a;
        q = sqrt(h->r1 * h->r1 - u * u);
        *z = -h->r1 + q;
        *dz = -u / q;
        sec = 0;
    } else if (a <= h->y2) {
        u = a - g->c2y;
        q = sqrt(h->r2 * h->r2 - u * u);
        *z = g->c2z + q;
        *dz = -u / q;
        sec = 1;
    } else if (a <= g->p3y) {
        u = a - g->c3y;
        q = sqrt(fmax(h->r3 * h->r3 - u * u, 0.0));
        *z = g->c3z + q;
        *dz = q > 0 ? -u / q : -INFINITY;
        sec = 2;
    } else if (a <= g->t4y) {
        *z = g->p3z - (a - g->p3y) / h->flank;
        *dz = -1.0 / h->flank;
        sec = 3;
    } else {
        return -1;
    }
    *dz *= sg;
    return sec;
}

/* Points of the right half from the crown outwards (mm). */
static void head_half(const head_def *h, const head_geo *g, pbuf *b)
{
    pb_add(b, 0.0, 0.0);
    pb_arc(b, 0.0, -h->r1, h->r1, M_PI / 2, atan2(g->p1z + h->r1, h->y1));
    pb_arc(b, g->c2y, g->c2z, h->r2, atan2(g->p1z - g->c2z, h->y1 - g->c2y),
           atan2(g->p2z - g->c2z, h->y2 - g->c2y));
    pb_arc(b, g->c3y, g->c3z, h->r3, atan2(g->p2z - g->c3z, h->y2 - g->c3y),
           atan2(g->p3z - g->c3z, g->p3y - g->c3y));
    pb_line(b, g->t4y, g->t4z);
    pb_arc(b, g->c4y, g->c4z, h->rf, atan2(g->t4z - g->c4z, g->t4y - g->c4y), 0.0);
}

/* Full symmetric head into b (gauge side first). */
static void head_points(const head_def *h, pbuf *b)
{
    head_geo g;
    pbuf half = {0};
    head_geometry(h, &g);
    head_half(h, &g, &half);
    if (half.oom) {
        b->oom = 1;
        pb_free(&half);
        return;
    }
    for (size_t k = half.n; k-- > 1;)
        pb_add(b, -half.y[k], half.z[k]);
    for (size_t k = 0; k < half.n; k++)
        pb_add(b, half.y[k], half.z[k]);
    pb_free(&half);
}

/* EN 13674-1 60E1: R300 to |y| 10.228, R80 to 26.0265, R13, 1:20 flank (head 72 mm),
 * R3 fillet, underside 1:2.75 through (0, -51). */
static const head_def HEAD_60E1 = {300.0, 10.228, 80.0, 26.0265, 13.0, 1.0 / 20.0,
                                   3.0,   1.0 / 2.75, -51.0};

int rw_profgen_60e1_eval(double y, double *z, double *dzdy)
{
    head_geo g;
    double zz, dz;
    head_geometry(&HEAD_60E1, &g);
    int sec = head_eval(&HEAD_60E1, &g, y * 1e3, &zz, &dz);
    if (sec < 0)
        return -1;
    if (z)
        *z = zz * 1e-3;
    if (dzdy)
        *dzdy = dz;
    return sec;
}

typedef struct width_ctx {
    head_def h;
    double w;
} width_ctx;

/* R3/flank tangent point minus the half width, for R2 ending at y2 (mm). */
static int width_residual(void *ctx, double y2, double *f)
{
    width_ctx *c = ctx;
    head_geo g;
    c->h.y2 = y2;
    head_geometry(&c->h, &g);
    *f = g.p3y - c->w;
    return 0;
}

/* Head with the R2 arc end y2 chosen so that the R3/flank tangent point lies at half
 * width w (Brent's root on y2, to the last digits). */
static head_def head_with_width(head_def h, double w)
{
    width_ctx c = {h, w};
    rw_bracket_tol tol = {.xrel = 2 * DBL_EPSILON, .max_iter = 100};
    double y2 = NAN, f;
    rw_root_brent(width_residual, &c, h.y1 + 0.5, w - 0.5, &tol, &y2, &f);
    h.y2 = y2;
    return h;
}

static int gen_head(rw_profile **out, const head_def *h, const char *name)
{
    pbuf b = {0};
    head_points(h, &b);
    return pb_finish(out, &b, RW_PROFILE_RAIL, name, NAN);
}

/* ---- 60R2 (Ri60) grooved tram rail, APPROXIMATION ------------------------------------------
 * No coordinate file of EN 14811 60R2 is public; this head is built from its documented
 * overall dimensions and the usual grooved-rail layout, every value an assumption:
 *   running head 55 mm wide at the top corners (|y| <= 27.5), crown R300 to |y| 10,
 *     R80 to the R13 corners (head_with_width), then 1:20 faces;
 *   groove on the gauge side (-y): 36 mm wide at the top, 47 mm deep below the running
 *     table, walls 1:20 (narrowing downwards), flat bottom with R6 fillets;
 *   check lip (tram side): 22 mm wide, top 1 mm below the running table, R3 corner at
 *     the groove, R5 outer corner, outer face 1:20 down to 12 mm below the top;
 *   field side: 1:20 face down to 30 mm below the top.
 *   Overall head width 113 mm (lip + groove + running head). */
static int gen_60r2(rw_profile **out, const char *name)
{
    pbuf b = {0};
    head_def h = {300.0, 10.0, 80.0, 20.0, 13.0, 1.0 / 20.0, 3.0, 1.0 / 2.75, -51.0};
    h = head_with_width(h, 27.5);
    head_geo g;
    head_geometry(&h, &g);
    const double fl = 1.0 / 20.0;
    const double depth = 47.0, gw = 36.0, rb = 6.0;   /* groove */
    const double lip_w = 22.0, lip_dz = 1.0, r_in = 3.0, r_out = 5.0, lip_face = 12.0;
    double y_gf = -g.p3y;                      /* running-head gauge corner tangent point */
    double zg = g.p3z;
    double y_lip_in = y_gf - gw;               /* groove-side edge of the lip (at its top) */
    double y_lip_out = y_lip_in - lip_w;
    double zl = -lip_dz;
    /* lip: outer face from (y_lip_out - fl*lip_face.., -lip_face) up to the R5 corner */
    double oy = y_lip_out - fl * (lip_face - r_out); /* bottom of the outer face */
    pb_add(&b, oy, -lip_face);
    /* R5 outer corner: tangent to the top (z = zl) and to the outer face (nearly vertical) */
    double c5y = y_lip_out + r_out, c5z = zl - r_out;
    pb_line(&b, y_lip_out, c5z);
    pb_arc(&b, c5y, c5z, r_out, M_PI, M_PI / 2);
    /* lip top to the R3 groove-side corner */
    double c3y = y_lip_in - r_in, c3z = zl - r_in;
    pb_line(&b, c3y, zl);
    double aw = atan2(fl, 1.0); /* the wall leans so that the groove narrows downwards */
    pb_arc(&b, c3y, c3z, r_in, M_PI / 2, aw);
    /* groove wall of the lip: down and slightly towards +y */
    double zb = -depth;
    double wy0 = c3y + r_in * cos(aw), wz0 = c3z + r_in * sin(aw);
    double y_w1 = wy0 + fl * (wz0 - (zb + rb));       /* lip wall at the fillet centre level */
    double y_w2 = y_gf - fl * (zg - (zb + rb));       /* gauge face at the same level */
    double f1y = y_w1 + rb, f2y = y_w2 - rb;
    if (!(f2y > f1y)) {
        pb_free(&b);
        return RW_ERROR(RW_EINTERNAL, "60r2: groove narrower than its fillets");
    }
    pb_line(&b, y_w1, zb + rb);
    pb_arc(&b, f1y, zb + rb, rb, M_PI, 1.5 * M_PI);
    pb_line(&b, f2y, zb);
    pb_arc(&b, f2y, zb + rb, rb, 1.5 * M_PI, 2.0 * M_PI);
    /* running-head gauge face up to the R13 corner and the head (mirror of the half) */
    {
        pbuf half = {0};
        head_half(&h, &g, &half);
        if (half.oom) {
            b.oom = 1;
        } else {
            /* skip the flank/fillet part of the half below the corner on the gauge side */
            size_t k = half.n;
            while (k > 1 && half.y[k - 1] > g.p3y + 1e-9)
                k--;
            pb_line(&b, -half.y[k - 1], half.z[k - 1]);
            for (size_t j = k; j-- > 1;)
                pb_add(&b, -half.y[j], half.z[j]);
            for (size_t j = 0; j < k; j++)
                pb_add(&b, half.y[j], half.z[j]);
        }
        pb_free(&half);
    }
    /* field face 1:20 down to 30 mm below the top */
    pb_line(&b, g.p3y + fl * (30.0 + g.p3z), -30.0);
    return pb_finish(out, &b, RW_PROFILE_RAIL, name, NAN);
}

/* ---- tram wheel (Florence Sirio), APPROXIMATION of UNI 3332 ---------------------------------
 * Frame: y = 0 at the reference point C, 44 mm from the internal face (which is the plane
 * y = -44 mm); z = 0 at C.  From the internal face outwards:
 *   vertical back face y = -44 from z = -5 mm down to the back arc (radius back_radius,
 *   tangent to the back face and internally to the tip arc); tip arc (tip_radius) whose
 *   lowest point, the flange vertex, is at z = -flange_height; front flank, a straight
 *   line at flank_angle from horizontal crossing z = -10 mm at y = -44 + flange_thick;
 *   root fillet (root_radius) to the tread, a cone tread_slope through C; outer
 *   chamfer of chamfer_width at chamfer_slope; total width 84 mm. */

rw_tram_wheel_params rw_tram_wheel_params_default(void)
{
    rw_tram_wheel_params p = {
        .width = 0.084,
        .inner_face = 0.044,
        .flange_height = 0.01883,
        .flange_thick = 0.02043,
        .flank_angle = 75.0 * M_PI / 180.0,
        .tip_radius = 0.004,
        .back_radius = 0.020,
        .root_radius = 0.010,
        .tread_slope = 1.0 / 40.0,
        .chamfer_width = 0.005,
        .chamfer_slope = 1.0 / 3.0,
    };
    return p;
}

int rw_profgen_tram_wheel(rw_profile **out, const rw_tram_wheel_params *prm)
{
    pbuf b = {0};
    double W = prm->width * 1e3, yi = -prm->inner_face * 1e3, h = prm->flange_height * 1e3;
    double t = prm->flange_thick * 1e3, be = prm->flank_angle, rt = prm->tip_radius * 1e3;
    double rb = prm->back_radius * 1e3, rr = prm->root_radius * 1e3, ts = prm->tread_slope;
    double cw = prm->chamfer_width * 1e3, cs = prm->chamfer_slope;
    *out = NULL;
    if (!(h > 2.5 && h < 40 && t > 5 && t < 60 && be > 0.5 && be < 1.56 && rt > 0.5 &&
          rb > rt && rr > 0.5 && W > t + 10 && cw >= 0 && cw < 20)) {
        return RW_ERROR(RW_EINPUT, "tram wheel: parameters out of range (height %.3f mm, "
                        "thickness %.3f mm, flank angle %.2f deg)", h, t, be * 180 / M_PI);
    }
    /* front flank line: through F0 = (yi + t, -10), direction going down d = (-cos, -sin) */
    double f0y = yi + t, f0z = -10.0;
    double dy = -cos(be), dz = -sin(be);
    /* flank outward normal (towards +y and down): n = (sin, -cos) */
    double ny = sin(be), nz = -cos(be);
    /* tip arc centre: at z = -h + rt, at distance rt from the flank line (inside) */
    double ctz = -h + rt;
    /* n.(C - F0) = -rt  ->  ny*(cy - f0y) + nz*(ctz - f0z) = -rt */
    double cty = f0y + (-rt - nz * (ctz - f0z)) / ny;
    /* tangency point of the tip arc with the flank */
    double tfy = cty + rt * ny, tfz = ctz + rt * nz;
    /* back arc: centre (yi + rb, cbz), internally tangent to the tip arc */
    double cby = yi + rb, ddy = cty - cby;
    if (fabs(ddy) >= rb - rt)
        return RW_ERROR(RW_EINPUT, "tram wheel: flange too thick for the back arc");
    double cbz = ctz + sqrt((rb - rt) * (rb - rt) - ddy * ddy);
    /* tangency of back and tip arcs: along the line of centres, from Cb through Ct */
    double ua = (cty - cby) / (rb - rt), ub = (ctz - cbz) / (rb - rt);
    double tby = cty + rt * ua, tbz = ctz + rt * ub;
    if (!(ua < 0.0))
        return RW_ERROR(RW_EINPUT, "tram wheel: back arc too small (the vertex would not be on "
                        "the tip arc)");
    /* root fillet between the flank and the tread line z = ts*y (cone through C) */
    /* fillet centre on the air side: offset flank by +rr along n, tread by -rr along its
     * outward normal (down): tread outward normal m = (ts, -1)/norm */
    double mn = hypot(ts, 1.0), my = ts / mn, mz = -1.0 / mn;
    /* n.(C - F0) = rr ; m.(C - (0,0)) = rr */
    double a11 = ny, a12 = nz, b1 = ny * f0y + nz * f0z + rr;
    double a21 = my, a22 = mz, b2 = rr;
    double det = a11 * a22 - a12 * a21;
    double cry = (b1 * a22 - a12 * b2) / det, crz = (a11 * b2 - a21 * b1) / det;
    double rfy = cry - rr * ny, rfz = crz - rr * nz; /* on the flank */
    double rty = cry - rr * my, rtz = crz - rr * mz; /* on the tread */
    if (!(rfz > tfz) || !(rfy > tfy) || rty > W + yi - cw)
        return RW_ERROR(RW_EINPUT, "tram wheel: flank too short for the tip and root radii");
    (void)dy;
    (void)dz;
    double ye = W + yi;           /* outer face */
    double yc = ye - cw;          /* chamfer start */
    double ab0 = M_PI, ab1 = atan2(ub, ua) + 2.0 * M_PI;
    if (cbz < -5.0) { /* vertical back face from 5 mm below C down to the back arc */
        pb_add(&b, yi, -5.0);
        pb_line(&b, yi, cbz);
    } else { /* the back arc starts 5 mm below C */
        ab0 = M_PI + asin((cbz + 5.0) / rb);
        if (!(ab0 < ab1))
            return RW_ERROR(RW_EINPUT, "tram wheel: flange too short for its back arc");
        pb_add(&b, cby + rb * cos(ab0), cbz + rb * sin(ab0));
    }
    pb_arc(&b, cby, cbz, rb, ab0, ab1);
    pb_arc(&b, cty, ctz, rt, atan2(tbz - ctz, tby - cty), atan2(tfz - ctz, tfy - cty));
    pb_line(&b, rfy, rfz);
    pb_arc(&b, cry, crz, rr, atan2(rfz - crz, rfy - cry), atan2(rtz - crz, rty - cry));
    pb_line(&b, yc, ts * yc);
    pb_line(&b, ye, ts * yc + cs * cw);
    return pb_finish(out, &b, RW_PROFILE_WHEEL, "sirio_tram_wheel", prm->inner_face);
}

typedef struct {
    rw_tram_wheel_params base;
    double target[3];
    int err;
} tram_fit;

static int tram_residual(const gsl_vector *x, void *params, gsl_vector *f)
{
    tram_fit *tf = params;
    rw_tram_wheel_params q = tf->base;
    q.flange_height = gsl_vector_get(x, 0);
    q.flange_thick = gsl_vector_get(x, 1);
    q.flank_angle = gsl_vector_get(x, 2);
    rw_profile *p = NULL;
    rw_refdims d;
    if (rw_profgen_tram_wheel(&p, &q) < 0) {
        tf->err = 1;
        return GSL_EDOM;
    }
    rw_refdims_compute(&d, p);
    rw_profile_free(p);
    if (!isfinite(d.Hb) || !isfinite(d.Lbe) || !isfinite(d.Qr)) {
        tf->err = 1;
        return GSL_EDOM;
    }
    gsl_vector_set(f, 0, d.Hb - tf->target[0]);
    gsl_vector_set(f, 1, d.Lbe - tf->target[1]);
    gsl_vector_set(f, 2, d.Qr - tf->target[2]);
    return GSL_SUCCESS;
}

int rw_profgen_tram_wheel_solve(rw_profile **out, rw_tram_wheel_params *prm, double hb,
                                double lbe, double qr, double tol)
{
    int rc = 0, status;
    tram_fit tf = {*prm, {hb, lbe, qr}, 0};
    gsl_multiroot_function fn = {tram_residual, 3, &tf};
    gsl_vector *x = gsl_vector_alloc(3);
    gsl_multiroot_fsolver *s = gsl_multiroot_fsolver_alloc(gsl_multiroot_fsolver_hybrids, 3);
    if (out)
        *out = NULL;
    if (!x || !s) {
        rc = RW_ERROR(RW_ENOMEM, "tram wheel solver: out of memory");
        goto cleanup;
    }
    gsl_vector_set(x, 0, hb);
    gsl_vector_set(x, 1, lbe);
    gsl_vector_set(x, 2, prm->flank_angle);
    if (gsl_multiroot_fsolver_set(s, &fn, x) != GSL_SUCCESS) {
        rc = RW_ERROR(RW_ENUMERIC, "tram wheel solver: the start point is not a valid wheel");
        goto cleanup;
    }
    int it = 0;
    do {
        it++;
        status = gsl_multiroot_fsolver_iterate(s);
        if (status != GSL_SUCCESS)
            break;
        status = gsl_multiroot_test_residual(s->f, tol);
    } while (status == GSL_CONTINUE && it < 100);
    if (gsl_multiroot_test_residual(s->f, tol) != GSL_SUCCESS) {
        rc = RW_ERROR(RW_ENUMERIC,
                      "tram wheel solver: Hb/Lbe/Qr not met after %d iterations (%s); residuals "
                      "%.4f %.4f %.4f mm", it, gsl_strerror(status), gsl_vector_get(s->f, 0) * 1e3,
                      gsl_vector_get(s->f, 1) * 1e3, gsl_vector_get(s->f, 2) * 1e3);
        goto cleanup;
    }
    prm->flange_height = gsl_vector_get(s->x, 0);
    prm->flange_thick = gsl_vector_get(s->x, 1);
    prm->flank_angle = gsl_vector_get(s->x, 2);
    if (out)
        RW_TRY(rw_profgen_tram_wheel(out, prm));
cleanup:
    gsl_multiroot_fsolver_free(s);
    gsl_vector_free(x);
    return rc;
}

static int gen_sirio(rw_profile **out, const char *name)
{
    rw_tram_wheel_params prm = rw_tram_wheel_params_default();
    /* Florence Table 5, 0 km (004 §5) */
    RW_CHECK(rw_profgen_tram_wheel_solve(out, &prm, 18.83e-3, 20.43e-3, 1.76e-3, 2e-6));
    rw_profile_set_name(*out, name);
    return 0;
}

/* ---- UNI50, LMA, CN60 -------------------------------------------------------------------------
 * uni50: 50E5-like head (Italian 50 UNI), ASSUMED: crown R300 to |y| 10, R80, R13 corners,
 *   1:20 faces, head 67 mm wide, R3 fillet, underside 1:2.75 through (0, -42).
 * lma:   SUBSTITUTE: S1002 geometry (same 28 mm flange height family; the LMA tread
 *   arcs are not used).
 * cn60:  SUBSTITUTE: 60E1-type head (R300/R80/R13, 1:20) with the CN60 head width 73 mm,
 *   underside through (0, -48.5). */

static int gen_uni50(rw_profile **out, const char *name)
{
    head_def h = {300.0, 10.0, 80.0, 24.0, 13.0, 1.0 / 20.0, 3.0, 1.0 / 2.75, -42.0};
    h = head_with_width(h, 33.5);
    return gen_head(out, &h, name);
}

static int gen_cn60(rw_profile **out, const char *name)
{
    head_def h = HEAD_60E1;
    h.under_z0 = -48.5;
    h = head_with_width(h, 36.5);
    return gen_head(out, &h, name);
}

static int gen_60e1(rw_profile **out, const char *name) { return gen_head(out, &HEAD_60E1, name); }

/* ---- table ------------------------------------------------------------------------------------ */

typedef struct {
    const char *name;
    int (*gen)(rw_profile **, const char *);
} gen_entry;

static const gen_entry GENS[] = {
    {"s1002", gen_s1002},   {"60e1", gen_60e1},   {"60r2", gen_60r2},
    {"sirio_tram_wheel", gen_sirio}, {"uni50", gen_uni50}, {"lma", gen_s1002},
    {"cn60", gen_cn60},
};

size_t rw_profgen_count(void) { return sizeof GENS / sizeof GENS[0]; }

const char *rw_profgen_name(size_t i) { return i < rw_profgen_count() ? GENS[i].name : NULL; }

static int same_name(const char *a, const char *b)
{
    for (; *a && *b; a++, b++)
        if (tolower((unsigned char)*a) != tolower((unsigned char)*b))
            return 0;
    return *a == *b;
}

int rw_profgen_by_name(rw_profile **out, const char *name)
{
    *out = NULL;
    for (size_t i = 0; i < rw_profgen_count(); i++)
        if (same_name(name, GENS[i].name))
            return GENS[i].gen(out, GENS[i].name);
    return RW_ERROR(RW_EINPUT, "unknown profile generator '%s' (known: s1002, 60e1, 60r2, "
                    "sirio_tram_wheel, uni50, lma, cn60)", name);
}
