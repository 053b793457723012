/* railwear — profiles as cubic smoothing splines over arc length (see profile.h). */
#include "railwear/profile.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_vector.h>

#include "railwear/error.h"
#include "railwear/fsutil.h"
#include "railwear/vec.h"

#define DUP_TOL 1e-9      /* m: consecutive points closer than this are duplicates */
#define REVERSE_TOL 1e-7  /* m: tolerated backward step of y (noise on vertical walls) */
#define REPARAM_ITERS 2

struct rw_profile {
    rw_profile_kind kind;
    char name[RW_PROFILE_NAME_MAX];
    double smoothing;
    double inner_face;
    size_t n;
    double *y, *z, *s;      /* knots */
    double *cy, *cz;        /* 4 coefficients per segment, in u = s - s_i */
    size_t nruns;
    size_t *run_lo, *run_hi;/* knot index range of each monotonic run of y */
    int *run_dir;           /* +1 increasing y, -1 decreasing */
    double ymin, ymax;
    size_t i_ymin, i_ymax;  /* knots where the y range ends */
};

/* Problems found by validation (index refers to the input order). */
enum { BAD_NONE, BAD_FEW, BAD_NAN, BAD_DUP, BAD_MONO, BAD_CROSS, BAD_NARROW };

#define MIN_SPAN 1e-3 /* m: a wheel or rail profile spans tens of mm laterally */

static const char *bad_text(int what)
{
    switch (what) {
    case BAD_FEW: return "too few points";
    case BAD_NAN: return "value is NaN or infinite";
    case BAD_DUP: return "duplicate point (same as the previous one)";
    case BAD_MONO: return "non-monotonic y (the profile turns back laterally, so z(y) is not single-valued)";
    case BAD_CROSS: return "the profile intersects itself";
    case BAD_NARROW: return "the points span less than 1 mm laterally (not a wheel or rail profile)";
    default: return "invalid";
    }
}

/* ---- small helpers ---------------------------------------------------------------- */

static size_t seg_of(const double *restrict s, size_t n, double t)
{
    /* largest i in [0, n-2] with s[i] <= t */
    size_t lo = 0, hi = n - 1;
    if (t <= s[0])
        return 0;
    if (t >= s[n - 1])
        return n - 2;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (s[mid] <= t)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

static inline void cubic(const double *restrict c, double u, double *v, double *d1, double *d2)
{
    *v = c[0] + u * (c[1] + u * (c[2] + u * c[3]));
    *d1 = c[1] + u * (2.0 * c[2] + 3.0 * c[3] * u);
    *d2 = 2.0 * c[2] + 6.0 * c[3] * u;
}

/* Segments (i, i+1) and (j, j+1) of a polyline intersect (touching counts). */
static int seg_cross(const double *y, const double *z, size_t i, size_t j)
{
    double ax = y[i], ay = z[i], bx = y[i + 1], by = z[i + 1];
    double cx = y[j], cy = z[j], dx = y[j + 1], dy = z[j + 1];
    double d1 = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    double d2 = (bx - ax) * (dy - ay) - (by - ay) * (dx - ax);
    double d3 = (dx - cx) * (ay - cy) - (dy - cy) * (ax - cx);
    double d4 = (dx - cx) * (by - cy) - (dy - cy) * (bx - cx);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
        return 1;
    if (d1 == 0 && d2 == 0) { /* collinear: overlap of the bounding boxes */
        return fmax(ax, bx) >= fmin(cx, dx) && fmax(cx, dx) >= fmin(ax, bx) &&
               fmax(ay, by) >= fmin(cy, dy) && fmax(cy, dy) >= fmin(ay, by);
    }
    return 0;
}

typedef struct { double lo, hi; size_t i; } seg_box;

static int box_cmp(const void *a, const void *b)
{
    double x = ((const seg_box *)a)->lo, w = ((const seg_box *)b)->lo;
    return (x > w) - (x < w);
}

/* First pair of non-adjacent intersecting segments; returns 1 and sets *si < *sj.
 * A polyline with strictly increasing (or decreasing) y cannot cross itself. */
static int find_crossing(const double *y, const double *z, size_t n, size_t *si, size_t *sj,
                         int *nomem)
{
    size_t nseg = n - 1, k;
    int inc = 1, dec = 1;
    *nomem = 0;
    for (k = 0; k < nseg; k++) {
        if (!(y[k + 1] > y[k]))
            inc = 0;
        if (!(y[k + 1] < y[k]))
            dec = 0;
    }
    if (inc || dec)
        return 0;
    seg_box *b = malloc(nseg * sizeof *b);
    if (!b) {
        *nomem = 1;
        return 0;
    }
    for (k = 0; k < nseg; k++) {
        b[k].lo = fmin(y[k], y[k + 1]);
        b[k].hi = fmax(y[k], y[k + 1]);
        b[k].i = k;
    }
    qsort(b, nseg, sizeof *b, box_cmp);
    int found = 0;
    for (k = 0; k < nseg && !found; k++) {
        for (size_t m = k + 1; m < nseg && b[m].lo <= b[k].hi; m++) {
            size_t i = b[k].i, j = b[m].i;
            if (i + 1 == j || j + 1 == i || i == j)
                continue;
            if (seg_cross(y, z, i, j)) {
                *si = i < j ? i : j;
                *sj = i < j ? j : i;
                found = 1;
                break;
            }
        }
    }
    free(b);
    return found;
}

/* Validate raw points in input order; returns BAD_* and the offending index. */
static int validate(const double *y, const double *z, size_t n, int check_mono, size_t *bad)
{
    size_t i;
    *bad = 0;
    for (i = 0; i < n; i++) {
        if (!isfinite(y[i]) || !isfinite(z[i])) {
            *bad = i;
            return BAD_NAN;
        }
    }
    if (n < RW_PROFILE_MIN_POINTS) {
        *bad = n ? n - 1 : 0;
        return BAD_FEW;
    }
    for (i = 1; i < n; i++) {
        if (hypot(y[i] - y[i - 1], z[i] - z[i - 1]) < DUP_TOL) {
            *bad = i;
            return BAD_DUP;
        }
    }
    double ylo = y[0], yhi = y[0];
    for (i = 1; i < n; i++) {
        ylo = fmin(ylo, y[i]);
        yhi = fmax(yhi, y[i]);
    }
    if (yhi - ylo < MIN_SPAN) {
        *bad = n - 1;
        return BAD_NARROW;
    }
    if (check_mono) {
        double dir = y[n - 1] >= y[0] ? 1.0 : -1.0;
        for (i = 1; i < n; i++) {
            if (dir * (y[i] - y[i - 1]) < -REVERSE_TOL) {
                *bad = i;
                return BAD_MONO;
            }
        }
    }
    return BAD_NONE;
}

/* ---- spline fit -------------------------------------------------------------------- */

/* Reinsch smoothing spline (Green & Silverman form) of data x at parameters t with
 * weights w and alpha = L^4; writes knot values g and second derivatives gam. */
static int fit_coord(size_t n, const double *t, const double *x, const double *w, double alpha,
                     double *g, double *gam, gsl_matrix *ab, gsl_vector *rhs, gsl_vector *sol)
{
    size_t m = n - 2, j;
    double *h = g; /* g used as scratch for h until the end */
    for (j = 0; j + 1 < n; j++)
        h[j] = t[j + 1] - t[j];
    gsl_matrix_set_zero(ab);
    for (j = 1; j + 1 < n; j++) {
        size_t r = j - 1;
        double aj = 1.0 / h[j - 1], cj = 1.0 / h[j], bj = -aj - cj;
        gsl_vector_set(rhs, r, (x[j + 1] - x[j]) / h[j] - (x[j] - x[j - 1]) / h[j - 1]);
        double diag = (h[j - 1] + h[j]) / 3.0;
        double off1 = (j + 2 < n) ? h[j] / 6.0 : 0.0;
        double off2 = 0.0;
        if (alpha > 0) {
            diag += alpha * (aj * aj / w[j - 1] + bj * bj / w[j] + cj * cj / w[j + 1]);
            if (j + 2 < n) {
                double a1 = 1.0 / h[j], c1 = 1.0 / h[j + 1], b1 = -a1 - c1;
                off1 += alpha * (bj * a1 / w[j] + cj * b1 / w[j + 1]);
                if (j + 3 < n) {
                    double a2 = 1.0 / h[j + 1];
                    off2 = alpha * cj * a2 / w[j + 1];
                }
            }
        }
        gsl_matrix_set(ab, r, 0, diag);
        if (r + 1 < m)
            gsl_matrix_set(ab, r, 1, off1);
        if (r + 2 < m)
            gsl_matrix_set(ab, r, 2, off2);
    }
    if (gsl_linalg_cholesky_band_decomp(ab) != GSL_SUCCESS)
        return RW_ERROR(RW_ENUMERIC, "spline fit: banded Cholesky failed (n = %zu)", n);
    if (gsl_linalg_cholesky_band_solve(ab, rhs, sol) != GSL_SUCCESS)
        return RW_ERROR(RW_ENUMERIC, "spline fit: banded solve failed (n = %zu)", n);
    gam[0] = gam[n - 1] = 0.0;
    for (j = 1; j + 1 < n; j++)
        gam[j] = gsl_vector_get(sol, j - 1);
    if (alpha > 0) {
        /* g = x - alpha W^-1 Q gam, row i of Q gam: gam[i-1]/h[i-1] - gam[i](1/h[i-1]+1/h[i]) + gam[i+1]/h[i] */
        double *qg = malloc(n * sizeof *qg);
        if (!qg)
            return RW_ERROR(RW_ENOMEM, "spline fit: out of memory");
        for (size_t i = 0; i < n; i++) {
            double v = 0.0;
            if (i >= 1)
                v += gam[i - 1] / h[i - 1] - gam[i] / h[i - 1];
            if (i + 1 < n)
                v += gam[i + 1] / h[i] - gam[i] / h[i];
            qg[i] = v;
        }
        for (size_t i = 0; i < n; i++)
            g[i] = x[i] - alpha * qg[i] / w[i];
        free(qg);
    } else {
        memcpy(g, x, n * sizeof *g);
    }
    return 0;
}

static void coeffs(size_t n, const double *t, const double *g, const double *gam, double *c)
{
    for (size_t i = 0; i + 1 < n; i++) {
        double h = t[i + 1] - t[i];
        c[4 * i + 0] = g[i];
        c[4 * i + 1] = (g[i + 1] - g[i]) / h - h * (2.0 * gam[i] + gam[i + 1]) / 6.0;
        c[4 * i + 2] = 0.5 * gam[i];
        c[4 * i + 3] = (gam[i + 1] - gam[i]) / (6.0 * h);
    }
}

/* Arc length of each segment of the fitted spline (5-point Gauss-Legendre). */
static void seg_lengths(size_t n, const double *t, const double *cy, const double *cz, double *len)
{
    static const double xg[5] = {0.0, -0.5384693101056831, 0.5384693101056831,
                                 -0.9061798459386640, 0.9061798459386640};
    static const double wg[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                 0.2369268850561891, 0.2369268850561891};
    for (size_t i = 0; i + 1 < n; i++) {
        double h = t[i + 1] - t[i], sum = 0.0;
        for (int k = 0; k < 5; k++) {
            double u = 0.5 * h * (1.0 + xg[k]), v, dy, dz, d2;
            cubic(cy + 4 * i, u, &v, &dy, &d2);
            cubic(cz + 4 * i, u, &v, &dz, &d2);
            sum += wg[k] * hypot(dy, dz);
        }
        len[i] = 0.5 * h * sum;
    }
}

static void build_runs(rw_profile *p)
{
    size_t n = p->n, r = 0, i;
    int dir = 0;
    p->run_lo[0] = 0;
    for (i = 0; i + 1 < n; i++) {
        double dy = p->y[i + 1] - p->y[i];
        int d = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
        if (d == 0)
            continue;
        if (dir == 0) {
            dir = d;
        } else if (d != dir) {
            p->run_hi[r] = i;
            p->run_dir[r] = dir;
            r++;
            p->run_lo[r] = i;
            dir = d;
        }
    }
    p->run_hi[r] = n - 1;
    p->run_dir[r] = dir ? dir : 1;
    p->nruns = r + 1;
    p->ymin = p->ymax = p->y[0];
    p->i_ymin = p->i_ymax = 0;
    for (i = 1; i < n; i++) {
        if (p->y[i] < p->ymin) {
            p->ymin = p->y[i];
            p->i_ymin = i;
        }
        if (p->y[i] > p->ymax) {
            p->ymax = p->y[i];
            p->i_ymax = i;
        }
    }
}

static rw_profile *alloc_profile(size_t n)
{
    rw_profile *p = calloc(1, sizeof *p);
    if (!p)
        return NULL;
    p->n = n;
    p->y = malloc(n * sizeof *p->y);
    p->z = malloc(n * sizeof *p->z);
    p->s = malloc(n * sizeof *p->s);
    p->cy = malloc(4 * (n - 1) * sizeof *p->cy);
    p->cz = malloc(4 * (n - 1) * sizeof *p->cz);
    p->run_lo = malloc(n * sizeof *p->run_lo);
    p->run_hi = malloc(n * sizeof *p->run_hi);
    p->run_dir = malloc(n * sizeof *p->run_dir);
    if (!p->y || !p->z || !p->s || !p->cy || !p->cz || !p->run_lo || !p->run_hi || !p->run_dir) {
        rw_profile_free(p);
        return NULL;
    }
    return p;
}

/* Fit a profile to validated points (already in any order; reversed here if needed). */
static int build(rw_profile **out, const double *yin, const double *zin, size_t n,
                 rw_profile_kind kind, double smoothing)
{
    int rc = 0;
    rw_profile *p = NULL;
    double *x = NULL, *w = NULL, *gam = NULL, *len = NULL;
    gsl_matrix *ab = NULL;
    gsl_vector *rhs = NULL, *sol = NULL;
    *out = NULL;
    if (kind != RW_PROFILE_WHEEL && kind != RW_PROFILE_RAIL)
        return RW_ERROR(RW_EINPUT, "profile kind must be wheel or rail");
    if (!(smoothing >= 0.0) || !isfinite(smoothing))
        return RW_ERROR(RW_EINPUT, "profile smoothing %g m must be finite and >= 0", smoothing);
    p = alloc_profile(n);
    x = malloc(2 * n * sizeof *x);
    w = malloc(n * sizeof *w);
    gam = malloc(n * sizeof *gam);
    len = malloc(n * sizeof *len);
    ab = gsl_matrix_alloc(n - 2, 3);
    rhs = gsl_vector_alloc(n - 2);
    sol = gsl_vector_alloc(n - 2);
    if (!p || !x || !w || !gam || !len || !ab || !rhs || !sol) {
        rc = RW_ERROR(RW_ENOMEM, "profile of %zu points: out of memory", n);
        goto cleanup;
    }
    p->kind = kind;
    p->smoothing = smoothing;
    p->inner_face = kind == RW_PROFILE_WHEEL ? 0.070 : NAN;
    {
        int rev = yin[n - 1] < yin[0];
        for (size_t i = 0; i < n; i++) {
            size_t k = rev ? n - 1 - i : i;
            x[i] = yin[k];
            x[n + i] = zin[k];
        }
    }
    /* chord-length start, then re-parameterise on the spline's own arc length */
    p->s[0] = 0.0;
    for (size_t i = 1; i < n; i++)
        p->s[i] = p->s[i - 1] + hypot(x[i] - x[i - 1], x[n + i] - x[n + i - 1]);
    double alpha = pow(smoothing, 4);
    for (int it = 0; it <= REPARAM_ITERS; it++) {
        for (size_t i = 0; i < n; i++) {
            double hl = i > 0 ? p->s[i] - p->s[i - 1] : 0.0;
            double hr = i + 1 < n ? p->s[i + 1] - p->s[i] : 0.0;
            w[i] = 0.5 * (hl + hr);
        }
        RW_TRY(fit_coord(n, p->s, x, w, alpha, p->y, gam, ab, rhs, sol));
        coeffs(n, p->s, p->y, gam, p->cy);
        RW_TRY(fit_coord(n, p->s, x + n, w, alpha, p->z, gam, ab, rhs, sol));
        coeffs(n, p->s, p->z, gam, p->cz);
        if (it == REPARAM_ITERS)
            break;
        seg_lengths(n, p->s, p->cy, p->cz, len);
        for (size_t i = 1; i < n; i++) {
            if (!(len[i - 1] > 0.0)) {
                rc = RW_ERROR(RW_ENUMERIC, "spline segment %zu has zero length", i - 1);
                goto cleanup;
            }
            p->s[i] = p->s[i - 1] + len[i - 1];
        }
    }
    build_runs(p);
    snprintf(p->name, sizeof p->name, "%s", kind == RW_PROFILE_WHEEL ? "wheel" : "rail");
    *out = p;
    p = NULL;
cleanup:
    rw_profile_free(p);
    free(x);
    free(w);
    free(gam);
    free(len);
    gsl_matrix_free(ab);
    gsl_vector_free(rhs);
    gsl_vector_free(sol);
    return rc;
}

static void copy_meta(rw_profile *dst, const rw_profile *src)
{
    memcpy(dst->name, src->name, sizeof dst->name);
    dst->inner_face = src->inner_face;
    dst->smoothing = src->smoothing;
}

/* ---- public construction ---------------------------------------------------------- */

int rw_profile_new_from_points(rw_profile **out, const double *y, const double *z, size_t n,
                               rw_profile_kind kind, double smoothing)
{
    size_t bad;
    *out = NULL;
    if (!y || !z)
        return RW_ERROR(RW_EINPUT, "profile: no points given");
    int what = validate(y, z, n, 1, &bad);
    if (what == BAD_FEW)
        return RW_ERROR(RW_EINPUT, "profile: too few points (%zu, need at least %d)", n,
                        RW_PROFILE_MIN_POINTS);
    if (what != BAD_NONE)
        return RW_ERROR(RW_EINPUT, "profile point %zu (y = %.6g mm, z = %.6g mm): %s", bad,
                        y[bad] * 1e3, z[bad] * 1e3, bad_text(what));
    size_t i0, j0;
    int nomem;
    if (find_crossing(y, z, n, &i0, &j0, &nomem))
        return RW_ERROR(RW_EINPUT, "profile: segments at points %zu and %zu intersect: %s", i0,
                        j0, bad_text(BAD_CROSS));
    if (nomem)
        return RW_ERROR(RW_ENOMEM, "profile: out of memory");
    return build(out, y, z, n, kind, smoothing);
}

void rw_profile_free(rw_profile *p)
{
    if (!p)
        return;
    free(p->y);
    free(p->z);
    free(p->s);
    free(p->cy);
    free(p->cz);
    free(p->run_lo);
    free(p->run_hi);
    free(p->run_dir);
    free(p);
}

int rw_profile_copy(rw_profile **out, const rw_profile *p)
{
    size_t n = p->n;
    rw_profile *q = alloc_profile(n);
    *out = NULL;
    if (!q)
        return RW_ERROR(RW_ENOMEM, "profile copy: out of memory");
    q->kind = p->kind;
    copy_meta(q, p);
    memcpy(q->y, p->y, n * sizeof *q->y);
    memcpy(q->z, p->z, n * sizeof *q->z);
    memcpy(q->s, p->s, n * sizeof *q->s);
    memcpy(q->cy, p->cy, 4 * (n - 1) * sizeof *q->cy);
    memcpy(q->cz, p->cz, 4 * (n - 1) * sizeof *q->cz);
    memcpy(q->run_lo, p->run_lo, n * sizeof *q->run_lo);
    memcpy(q->run_hi, p->run_hi, n * sizeof *q->run_hi);
    memcpy(q->run_dir, p->run_dir, n * sizeof *q->run_dir);
    q->nruns = p->nruns;
    q->ymin = p->ymin;
    q->ymax = p->ymax;
    q->i_ymin = p->i_ymin;
    q->i_ymax = p->i_ymax;
    *out = q;
    return 0;
}

/* ---- evaluation --------------------------------------------------------------------- */

static void eval_seg(const rw_profile *p, size_t i, double u, double *y, double *z, double *ny,
                     double *nz, double *kappa)
{
    double vy, dy, ddy, vz, dz, ddz;
    cubic(p->cy + 4 * i, u, &vy, &dy, &ddy);
    cubic(p->cz + 4 * i, u, &vz, &dz, &ddz);
    double sp = hypot(dy, dz);
    if (y)
        *y = vy;
    if (z)
        *z = vz;
    /* rail: outward = tangent turned +90 deg; wheel: turned -90 deg */
    double sg = p->kind == RW_PROFILE_RAIL ? 1.0 : -1.0;
    if (ny)
        *ny = -sg * dz / sp;
    if (nz)
        *nz = sg * dy / sp;
    if (kappa) /* convex positive: rail turns clockwise over its crown, a wheel anticlockwise */
        *kappa = -sg * (dy * ddz - dz * ddy) / (sp * sp * sp);
}

void rw_profile_eval(const rw_profile *p, double s, double *y, double *z, double *ny,
                     double *nz, double *curvature)
{
    double L = p->s[p->n - 1];
    if (s < 0.0)
        s = 0.0;
    if (s > L)
        s = L;
    size_t i = seg_of(p->s, p->n, s);
    eval_seg(p, i, s - p->s[i], y, z, ny, nz, curvature);
}

/* Largest segment i in knot range [lo, hi) of a run whose y-interval holds yq. */
static size_t run_seg(const rw_profile *p, size_t r, double yq)
{
    size_t lo = p->run_lo[r], hi = p->run_hi[r];
    int dir = p->run_dir[r];
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (dir * (p->y[mid] - yq) <= 0)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* Solve y(u) = yq in segment i (safeguarded Newton); returns u. */
static double solve_u(const rw_profile *p, size_t i, double yq)
{
    const double *c = p->cy + 4 * i;
    double h = p->s[i + 1] - p->s[i];
    double f0 = p->y[i] - yq, f1 = p->y[i + 1] - yq;
    double a = 0.0, b = h;
    if (f0 == 0.0)
        return 0.0;
    if (f1 == 0.0)
        return h;
    double u = (f1 != f0) ? h * f0 / (f0 - f1) : 0.5 * h;
    int sa = f0 > 0;
    for (int it = 0; it < 60; it++) {
        double v, d1, d2;
        cubic(c, u, &v, &d1, &d2);
        double f = v - yq;
        if ((f > 0) == sa)
            a = u;
        else
            b = u;
        double un = (d1 != 0.0) ? u - f / d1 : 0.5 * (a + b);
        if (!(un > a && un < b))
            un = 0.5 * (a + b);
        if (fabs(un - u) < 1e-15 * (1.0 + h) || b - a < 1e-16) {
            u = un;
            break;
        }
        u = un;
    }
    return u;
}

static void surf_at(const rw_profile *p, size_t i, double u, double *z, double *dzdy,
                    double *d2zdy2)
{
    double vy, dy, ddy, vz, dz, ddz;
    cubic(p->cy + 4 * i, u, &vy, &dy, &ddy);
    cubic(p->cz + 4 * i, u, &vz, &dz, &ddz);
    if (z)
        *z = vz;
    if (dzdy)
        *dzdy = dz / dy;
    if (d2zdy2)
        *d2zdy2 = (ddz * dy - dz * ddy) / (dy * dy * dy);
}

/* Outside the y range: continue the end tangent. */
static int outside(const rw_profile *p, double yq, double *z, double *dzdy, double *d2zdy2,
                   double *s_out)
{
    size_t k = yq < p->ymin ? p->i_ymin : p->i_ymax;
    size_t i = k + 1 < p->n ? k : k - 1;
    double u = p->s[k] - p->s[i], vy, dy, ddy, vz, dz, ddz;
    cubic(p->cy + 4 * i, u, &vy, &dy, &ddy);
    cubic(p->cz + 4 * i, u, &vz, &dz, &ddz);
    double slope = dz / dy;
    if (z)
        *z = p->z[k] + slope * (yq - p->y[k]);
    if (dzdy)
        *dzdy = slope;
    if (d2zdy2)
        *d2zdy2 = 0.0;
    if (s_out)
        *s_out = p->s[k];
    return 1;
}

/* Branch facing the counterpart: rail max z, wheel min z. */
static int surface(const rw_profile *p, rw_profile_cursor *cur, double yq, size_t *seg, double *u)
{
    if (!(yq >= p->ymin && yq <= p->ymax))
        return 1;
    if (p->nruns == 1) {
        size_t i;
        const double *y = p->y;
        int dir = p->run_dir[0];
        if (cur && cur->seg + 1 < p->n && dir * (y[cur->seg] - yq) <= 0 &&
            dir * (y[cur->seg + 1] - yq) >= 0) {
            i = cur->seg;
        } else if (cur && cur->seg + 2 < p->n && dir * (y[cur->seg + 1] - yq) <= 0 &&
                   dir * (y[cur->seg + 2] - yq) >= 0) {
            i = cur->seg + 1;
        } else if (cur && cur->seg >= 1 && cur->seg < p->n && dir * (y[cur->seg - 1] - yq) <= 0 &&
                   dir * (y[cur->seg] - yq) >= 0) {
            i = cur->seg - 1;
        } else {
            i = run_seg(p, 0, yq);
            if (i + 1 >= p->n)
                i = p->n - 2;
        }
        if (cur) {
            cur->run = 0;
            cur->seg = i;
        }
        *seg = i;
        *u = solve_u(p, i, yq);
        return 0;
    }
    int found = 0;
    double best = 0.0;
    for (size_t r = 0; r < p->nruns; r++) {
        size_t lo = p->run_lo[r], hi = p->run_hi[r];
        double a = p->y[lo], b = p->y[hi];
        if (!(yq >= fmin(a, b) && yq <= fmax(a, b)))
            continue;
        size_t i = run_seg(p, r, yq);
        if (i >= hi)
            i = hi - 1;
        double uu = solve_u(p, i, yq), zz, d1, d2;
        cubic(p->cz + 4 * i, uu, &zz, &d1, &d2);
        int better = !found || (p->kind == RW_PROFILE_RAIL ? zz > best : zz < best);
        if (better) {
            found = 1;
            best = zz;
            *seg = i;
            *u = uu;
        }
    }
    if (cur && found) {
        cur->run = 0;
        cur->seg = *seg;
    }
    return found ? 0 : 1;
}

int rw_profile_z_at_y_cursor(const rw_profile *p, rw_profile_cursor *cur, double y, double *z,
                             double *dzdy, double *d2zdy2)
{
    size_t i;
    double u;
    if (surface(p, cur, y, &i, &u))
        return outside(p, y, z, dzdy, d2zdy2, NULL);
    surf_at(p, i, u, z, dzdy, d2zdy2);
    return 0;
}

int rw_profile_z_at_y(const rw_profile *p, double y, double *z, double *dzdy, double *d2zdy2)
{
    return rw_profile_z_at_y_cursor(p, NULL, y, z, dzdy, d2zdy2);
}

int rw_profile_arc_at_y(const rw_profile *p, double y, double *s)
{
    size_t i;
    double u;
    if (surface(p, NULL, y, &i, &u))
        return outside(p, y, NULL, NULL, NULL, s);
    *s = p->s[i] + u;
    return 0;
}

void rw_profile_y_range(const rw_profile *p, double *ymin, double *ymax)
{
    if (ymin)
        *ymin = p->ymin;
    if (ymax)
        *ymax = p->ymax;
}

double rw_profile_length(const rw_profile *p) { return p->s[p->n - 1]; }

/* ---- transformations ------------------------------------------------------------------- */

/* New profile through transformed knots of p (interpolating: the same curve moved). */
static int from_knots(rw_profile **out, const rw_profile *p, const double *y, const double *z,
                      size_t n)
{
    RW_CHECK(build(out, y, z, n, p->kind, 0.0));
    copy_meta(*out, p);
    return 0;
}

int rw_profile_resample(rw_profile **out, const rw_profile *p, double ds)
{
    int rc = 0;
    double L = rw_profile_length(p);
    *out = NULL;
    if (!(ds > 0.0) || !isfinite(ds))
        return RW_ERROR(RW_EINPUT, "resample step %g m must be > 0", ds);
    double nd = ceil(L / ds);
    if (nd > 1e7)
        return RW_ERROR(RW_EINPUT, "resample step %g m too small for a %g m profile", ds, L);
    size_t n = (size_t)nd + 1;
    if (n < RW_PROFILE_MIN_POINTS)
        n = RW_PROFILE_MIN_POINTS;
    double *y = malloc(2 * n * sizeof *y);
    if (!y)
        return RW_ERROR(RW_ENOMEM, "resample: out of memory");
    for (size_t i = 0; i < n; i++)
        rw_profile_eval(p, L * (double)i / (double)(n - 1), y + i, y + n + i, NULL, NULL, NULL);
    RW_TRY(from_knots(out, p, y, y + n, n));
cleanup:
    free(y);
    return rc;
}

static int transform(rw_profile **out, const rw_profile *p, double c, double sn, double yc,
                     double zc, double my, double dy, double dz)
{
    int rc = 0;
    size_t n = p->n;
    double *y = malloc(2 * n * sizeof *y);
    *out = NULL;
    if (!y)
        return RW_ERROR(RW_ENOMEM, "profile transform: out of memory");
    for (size_t i = 0; i < n; i++) {
        double a = my * p->y[i] - yc, b = p->z[i] - zc;
        y[i] = yc + c * a - sn * b + dy;
        y[n + i] = zc + sn * a + c * b + dz;
    }
    RW_TRY(from_knots(out, p, y, y + n, n));
cleanup:
    free(y);
    return rc;
}

int rw_profile_mirror(rw_profile **out, const rw_profile *p)
{
    return transform(out, p, 1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0);
}

int rw_profile_rotate(rw_profile **out, const rw_profile *p, double angle, double yc, double zc)
{
    if (!isfinite(angle) || !isfinite(yc) || !isfinite(zc)) {
        *out = NULL;
        return RW_ERROR(RW_EINPUT, "rotation angle/centre must be finite");
    }
    return transform(out, p, cos(angle), sin(angle), yc, zc, 1.0, 0.0, 0.0);
}

int rw_profile_incline(rw_profile **out, const rw_profile *p, double inclination)
{
    if (!isfinite(inclination) || fabs(inclination) > 0.5) {
        *out = NULL;
        return RW_ERROR(RW_EINPUT, "rail inclination %g must be a small slope like 1/40", inclination);
    }
    return rw_profile_rotate(out, p, atan(inclination), 0.0, 0.0);
}

int rw_profile_shift(rw_profile **out, const rw_profile *p, double dy, double dz)
{
    if (!isfinite(dy) || !isfinite(dz)) {
        *out = NULL;
        return RW_ERROR(RW_EINPUT, "profile shift must be finite");
    }
    return transform(out, p, 1.0, 0.0, 0.0, 0.0, 1.0, dy, dz);
}

int rw_profile_offset_normal(rw_profile **out, const rw_profile *p, const double *s_nodes,
                             const double *depth, size_t n)
{
    int rc = 0;
    size_t m = p->n, i;
    double *y = NULL;
    *out = NULL;
    if (n < 2 || !s_nodes || !depth)
        return RW_ERROR(RW_EINPUT, "offset: need at least two depth nodes (got %zu)", n);
    for (i = 0; i < n; i++) {
        if (!isfinite(s_nodes[i]) || !isfinite(depth[i]))
            return RW_ERROR(RW_EINPUT, "offset: node %zu (s = %g m) is NaN or infinite", i,
                            s_nodes[i]);
        if (i > 0 && !(s_nodes[i] > s_nodes[i - 1]))
            return RW_ERROR(RW_EINPUT, "offset: s_nodes not strictly increasing at node %zu", i);
    }
    y = malloc(2 * m * sizeof *y);
    if (!y)
        return RW_ERROR(RW_ENOMEM, "offset: out of memory");
    size_t k = 0;
    for (i = 0; i < m; i++) {
        double s = p->s[i], d = 0.0, ny, nz;
        if (s >= s_nodes[0] && s <= s_nodes[n - 1]) {
            while (k + 2 < n && s_nodes[k + 1] < s)
                k++;
            double t = (s - s_nodes[k]) / (s_nodes[k + 1] - s_nodes[k]);
            d = depth[k] + t * (depth[k + 1] - depth[k]);
        }
        rw_profile_eval(p, s, NULL, NULL, &ny, &nz, NULL);
        y[i] = p->y[i] - d * ny;
        y[m + i] = p->z[i] - d * nz;
    }
    for (i = 1; i < m; i++) {
        /* a segment that shrank to nothing or turned round: the offset passed a centre
         * of curvature (swallowtail) */
        double dyo = p->y[i] - p->y[i - 1], dzo = p->z[i] - p->z[i - 1];
        double dyn = y[i] - y[i - 1], dzn = y[m + i] - y[m + i - 1];
        if (hypot(dyn, dzn) < DUP_TOL || dyo * dyn + dzo * dzn <= 0.0) {
            rc = RW_ERROR(RW_ENUMERIC,
                          "offset: the moved profile folds onto itself at s = %.3f mm "
                          "(depth too large for the local curvature)", p->s[i] * 1e3);
            goto cleanup;
        }
    }
    {
        size_t i0, j0;
        int nomem;
        if (find_crossing(y, y + m, m, &i0, &j0, &nomem)) {
            rc = RW_ERROR(RW_ENUMERIC,
                          "offset: the moved profile intersects itself between s = %.3f mm and "
                          "s = %.3f mm (depth too large for the local curvature)",
                          p->s[i0] * 1e3, p->s[j0] * 1e3);
            goto cleanup;
        }
        if (nomem) {
            rc = RW_ERROR(RW_ENOMEM, "offset: out of memory");
            goto cleanup;
        }
    }
    RW_TRY(from_knots(out, p, y, y + m, m));
cleanup:
    free(y);
    return rc;
}

/* ---- accessors ------------------------------------------------------------------------- */

size_t rw_profile_n(const rw_profile *p) { return p->n; }
const double *rw_profile_y(const rw_profile *p) { return p->y; }
const double *rw_profile_z(const rw_profile *p) { return p->z; }
const double *rw_profile_s(const rw_profile *p) { return p->s; }
rw_profile_kind rw_profile_kind_of(const rw_profile *p) { return p->kind; }
const char *rw_profile_name(const rw_profile *p) { return p->name; }
double rw_profile_smoothing(const rw_profile *p) { return p->smoothing; }
double rw_profile_inner_face(const rw_profile *p) { return p->inner_face; }

void rw_profile_set_name(rw_profile *p, const char *name)
{
    snprintf(p->name, sizeof p->name, "%s", name ? name : "");
}

void rw_profile_set_inner_face(rw_profile *p, double inner_face)
{
    if (p->kind == RW_PROFILE_WHEEL)
        p->inner_face = inner_face;
}

/* ---- files ------------------------------------------------------------------------------ */

typedef struct {
    double *y, *z;
    int *line;
    size_t n, cap;
} pt_buf;

static int pt_push(pt_buf *b, double y, double z, int line)
{
    size_t cap_y = b->cap, cap_z = b->cap; /* one capacity for all three: it grows last */
    RW_CHECK(RW_VEC_RESERVE(b->y, cap_y, b->n + 1, 512));
    RW_CHECK(RW_VEC_RESERVE(b->z, cap_z, b->n + 1, 512));
    RW_CHECK(RW_VEC_RESERVE(b->line, b->cap, b->n + 1, 512));
    b->y[b->n] = y;
    b->z[b->n] = z;
    b->line[b->n] = line;
    b->n++;
    return 0;
}

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    size_t k = strlen(s);
    while (k > 0 && isspace((unsigned char)s[k - 1]))
        s[--k] = '\0';
    return s;
}

static void strip_comment(char *s)
{
    char *c = strpbrk(s, "#!");
    if (c)
        *c = '\0';
}

/* Parse "y z [w]"; returns 0 ok, 1 not two numbers, 2 not finite. */
static int parse_pair(const char *s, double *y, double *z)
{
    char *end;
    errno = 0;
    *y = strtod(s, &end);
    if (end == s)
        return 1;
    const char *t = end;
    while (*t == ' ' || *t == '\t')
        t++;
    if (*t == ',' || *t == ';')
        t++;
    *z = strtod(t, &end);
    if (end == t)
        return 1;
    while (isspace((unsigned char)*end) || *end == ',' || *end == ';')
        end++;
    if (*end != '\0') { /* optional third numeric column (SIMPACK weight) */
        char *e2;
        (void)strtod(end, &e2);
        if (e2 == end)
            return 1;
        while (isspace((unsigned char)*e2))
            e2++;
        if (*e2 != '\0')
            return 1;
    }
    if (!isfinite(*y) || !isfinite(*z))
        return 2;
    return 0;
}

typedef struct {
    double len_f, ang_f, shift_y, shift_z, rotate, dist_min;
    double bymin, bymax, bzmin, bzmax;
    int mirror_y, mirror_z, inversion, type;
} simpack_hdr;

static void simpack_key(simpack_hdr *h, const char *key, double v)
{
    if (!strcmp(key, "units.len.f")) h->len_f = v;
    else if (!strcmp(key, "units.ang.f")) h->ang_f = v;
    else if (!strcmp(key, "shift.y")) h->shift_y = v;
    else if (!strcmp(key, "shift.z")) h->shift_z = v;
    else if (!strcmp(key, "rotate")) h->rotate = v;
    else if (!strcmp(key, "point.dist.min")) h->dist_min = v;
    else if (!strcmp(key, "bound.y.min")) h->bymin = v;
    else if (!strcmp(key, "bound.y.max")) h->bymax = v;
    else if (!strcmp(key, "bound.z.min")) h->bzmin = v;
    else if (!strcmp(key, "bound.z.max")) h->bzmax = v;
    /* flags: set when (int)v would be non-zero, without its undefined behaviour
     * for values beyond int (or NaN) */
    else if (!strcmp(key, "mirror.y")) h->mirror_y = fabs(v) >= 1.0;
    else if (!strcmp(key, "mirror.z")) h->mirror_z = fabs(v) >= 1.0;
    else if (!strcmp(key, "inversion")) h->inversion = fabs(v) >= 1.0;
}

static const char *base_name(const char *path, char *buf, size_t size)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    snprintf(buf, size, "%s", b);
    char *dot = strrchr(buf, '.');
    if (dot && dot != buf)
        *dot = '\0';
    return buf;
}

/* "# railwear-profile kind=wheel name=x inner_face_mm=70" */
static void parse_meta(const char *line, int *kind, char *name, size_t name_size, double *inner)
{
    const char *p = strstr(line, "railwear-profile");
    if (!p)
        return;
    p += strlen("railwear-profile");
    char tok[128];
    while (sscanf(p, " %127s", tok) == 1) {
        const char *q = strstr(p, tok);
        p = q + strlen(tok);
        if (!strcmp(tok, "kind=wheel"))
            *kind = RW_PROFILE_WHEEL;
        else if (!strcmp(tok, "kind=rail"))
            *kind = RW_PROFILE_RAIL;
        else if (!strncmp(tok, "name=", 5)) {
            size_t k = 0;
            for (const char *c = tok + 5; *c && k + 1 < name_size; c++)
                name[k++] = *c;
            name[k] = '\0';
        }
        else if (!strncmp(tok, "inner_face_mm=", 14))
            *inner = strtod(tok + 14, NULL) * 1e-3;
    }
}

/* "reference point [=:] Y Z" (mm, any case) anywhere in a header or comment line. */
static int parse_refpoint(const char *line, double *ry, double *rz)
{
    const char *p = line;
    for (; *p; p++)
        if (!strncasecmp(p, "reference point", 15) || !strncasecmp(p, "reference_point", 15))
            break;
    if (!*p)
        return 0;
    p += 15;
    while (*p && !isdigit((unsigned char)*p) && *p != '-' && *p != '+' && *p != '.')
        p++;
    double y, z;
    if (parse_pair(p, &y, &z) != 0)
        return 0;
    *ry = y;
    *rz = z;
    return 1;
}

/* MiniProf ColumnDef "X,Y,A,C": the positions of X (lateral) and Y (vertical). */
static int parse_columndef(const char *val, int *cx, int *cy)
{
    int k = 0, fx = -1, fy = -1;
    for (const char *c = val; *c; c++) {
        if (*c == ',' || isspace((unsigned char)*c))
            continue;
        if (*c == 'X' || *c == 'x') fx = k;
        else if (*c == 'Y' || *c == 'y') fy = k;
        k++;
        while (c[1] && c[1] != ',' && !isspace((unsigned char)c[1]))
            c++;
    }
    if (fx < 0 || fy < 0 || k > 8)
        return -1;
    *cx = fx;
    *cy = fy;
    return 0;
}

/* Columns cx, cy of a MiniProf data line (',' or blank separated, at most 8 numbers). */
static int parse_miniprof(const char *s, int cx, int cy, double *y, double *z)
{
    double v[8];
    int n = 0;
    const char *p = s;
    while (*p && n < 8) {
        while (*p == ',' || *p == ';' || isspace((unsigned char)*p))
            p++;
        if (!*p)
            break;
        char *end;
        v[n] = strtod(p, &end);
        if (end == p)
            return 1;
        n++;
        p = end;
    }
    while (*p == ',' || isspace((unsigned char)*p))
        p++;
    if (*p || n <= cx || n <= cy)
        return 1;
    *y = v[cx];
    *z = v[cy];
    return isfinite(*y) && isfinite(*z) ? 0 : 2;
}

static int ext_is(const char *path, const char *e1, const char *e2)
{
    size_t n = strlen(path);
    return n > 4 && (!strcasecmp(path + n - 4, e1) || !strcasecmp(path + n - 4, e2));
}

/* Largest step between consecutive points of a profile file, m: about the width of a
 * contact patch, whose curvature the spline could not follow beyond it. */
#define MAX_STEP 10e-3
/* Depth of a wheel flange, height of a rail head that the orientation check needs, m. */
#define FLANGE_MIN 5e-3
#define HEAD_MIN 2e-3

/* Wheel/rail orientation of points already in the railwear frame (profile.h): returns
 * 0 or RW_EINPUT naming the file line of the point that shows the wrong sign.  A wheel's
 * flange is an interior minimum of z deeper than FLANGE_MIN below both ends; an
 * interior maximum that high above both ends, with no such minimum, is a flange
 * pointing up.  A rail's head centre (y = 0) is its top: the profile falls away from it. */
static int check_orientation(const pt_buf *b, rw_profile_kind kind, const char *path)
{
    size_t n = b->n, i0 = 0, imin = 0, imax = 0;
    double ylo = b->y[0], yhi = b->y[0];
    for (size_t i = 0; i < n; i++) {
        ylo = fmin(ylo, b->y[i]);
        yhi = fmax(yhi, b->y[i]);
        if (fabs(b->y[i]) < fabs(b->y[i0])) i0 = i;
        if (b->z[i] < b->z[imin]) imin = i;
        if (b->z[i] > b->z[imax]) imax = i;
    }
    double zlo_end = fmin(b->z[0], b->z[n - 1]), zhi_end = fmax(b->z[0], b->z[n - 1]);
    if (kind == RW_PROFILE_WHEEL) {
        int down = imin > 0 && imin + 1 < n && zlo_end - b->z[imin] > FLANGE_MIN;
        int up = imax > 0 && imax + 1 < n && b->z[imax] - zhi_end > FLANGE_MIN;
        if (up && !down)
            return RW_ERROR(RW_EINPUT, "%s:%d: wheel profile upside down: the flange points up (%.2f mm above both "
                            "ends); railwear's z is up and a wheel's flange points down (S1002 tip at z = -28 mm): "
                            "the file's z points down (flip z: --z-down)", path, b->line[imax],
                            1e3 * (b->z[imax] - zhi_end));
        if (down && b->y[imin] > 0.0)
            return RW_ERROR(RW_EINPUT, "%s:%d: wheel profile mirrored: the flange tip is at y = +%.2f mm; railwear "
                            "puts the flange at negative y, the field side at positive y (mirror y: --mirror-y)",
                            path, b->line[imin], 1e3 * b->y[imin]);
        return 0;
    }
    if (!(ylo <= 0.0 && yhi >= 0.0))
        return 0; /* the head centre is not on the profile: nothing to compare with */
    double zr = b->z[i0], below = zr - b->z[imin], above = b->z[imax] - zr;
    if (fmax(below, above) >= HEAD_MIN && above > below)
        return RW_ERROR(RW_EINPUT, "%s:%d: rail profile upside down: the profile rises %.2f mm above the head "
                        "centre (y = 0) instead of falling away from it; railwear's z is up with the top of the "
                        "rail at z = 0: the file's z points down (flip z: --z-down)", path, b->line[imax],
                        1e3 * above);
    return 0;
}

int rw_profile_load(rw_profile **out, const char *path, rw_profile_kind kind)
{
    rw_profile_read_opts o = RW_PROFILE_READ_OPTS_INIT;
    o.kind = kind;
    return rw_profile_load_opts(out, path, &o);
}

/* A profile file being read: its format, what its header and comments said, its points. */
typedef struct prof_reader {
    const char *path;
    int lineno, fmt, simpack, miniprof, in_points, seen_points, file_kind;
    int mp_x, mp_y, has_ref; /* MiniProf columns; a reference point given */
    double inner, ref_y, ref_z;
    char name[RW_PROFILE_NAME_MAX];
    simpack_hdr h;
    pt_buf b;
} prof_reader;

/* The format from the options or the file name (auto: also from the first lines). */
static int reader_init(prof_reader *r, const char *path, int fmt)
{
    memset(r, 0, sizeof *r);
    r->path = path;
    r->mp_y = 1;
    r->inner = NAN;
    r->h = (simpack_hdr){1000.0, 1.0, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, -1};
    if (fmt < RW_PROFILE_FORMAT_AUTO || fmt > RW_PROFILE_FORMAT_MINIPROF)
        return RW_ERROR(RW_EINPUT, "%s: unknown profile format %d", path, fmt);
    if (fmt == RW_PROFILE_FORMAT_AUTO)
        fmt = ext_is(path, ".prw", ".prr") ? RW_PROFILE_FORMAT_SIMPACK
              : ext_is(path, ".whl", ".ban") ? RW_PROFILE_FORMAT_MINIPROF : RW_PROFILE_FORMAT_AUTO;
    r->fmt = fmt;
    r->simpack = fmt == RW_PROFILE_FORMAT_SIMPACK;
    r->miniprof = fmt == RW_PROFILE_FORMAT_MINIPROF;
    if (r->miniprof && ext_is(path, ".whl", ".whl"))
        r->file_kind = RW_PROFILE_WHEEL;
    else if (r->miniprof && ext_is(path, ".ban", ".ban"))
        r->file_kind = RW_PROFILE_RAIL;
    return 0;
}

/* A MiniProf line (comment already handled): ColumnDef, a section, or a point. */
static int miniprof_line(prof_reader *r, char *t)
{
    /* comments start at '"', '!', '%' or '#'; "[Section]" lines and empty ones carry nothing */
    t[strcspn(t, "\"!%#")] = '\0';
    t = trim(t);
    if (*t == '\0' || *t == '[')
        return 0;
    char *eq = strchr(t, '=');
    if (eq) {
        *eq = '\0';
        char *key = trim(t), *val = trim(eq + 1);
        if (!strcasecmp(key, "ColumnDef") && parse_columndef(val, &r->mp_x, &r->mp_y) < 0)
            return RW_ERROR(RW_EINPUT, "%s:%d: ColumnDef '%.40s' must name the columns X and Y (at most 8)", r->path,
                            r->lineno, val);
        return 0;
    }
    double y, z;
    int pr = parse_miniprof(t, r->mp_x, r->mp_y, &y, &z);
    if (pr)
        return RW_ERROR(RW_EINPUT, "%s:%d: %s", r->path, r->lineno,
                        pr == 2 ? bad_text(BAD_NAN) : "expected the numbers of ColumnDef (X lateral, Y vertical, mm)");
    return pt_push(&r->b, y, z, r->lineno);
}

/* A SIMPACK line outside the point block: "key = value" of the header, or point.begin. */
static void simpack_header_line(prof_reader *r, char *t)
{
    if (!strncmp(t, "point.begin", 11)) {
        r->in_points = 1;
        r->seen_points = 1;
        return;
    }
    char *eq = strchr(t, '=');
    if (!eq)
        return;
    *eq = '\0';
    char *key = trim(t), *val = trim(eq + 1);
    char *end;
    double v = strtod(val, &end);
    if (!strcmp(key, "type") && r->h.type == -1 && !r->seen_points)
        /* the first "type" is the header's profile type; out-of-range values
         * (no valid int) mean neither wheel nor rail */
        r->h.type = (v > -1e9 && v < 1e9) ? (int)v : -2;
    else if (end != val)
        simpack_key(&r->h, key, v);
}

/* One trimmed line of the file. */
static int read_line(prof_reader *r, char *t)
{
    if (r->fmt == RW_PROFILE_FORMAT_AUTO && !r->simpack && !r->miniprof && r->b.n == 0) {
        if (!strncmp(t, "point.begin", 11))
            r->simpack = 1;
        else if (!strncasecmp(t, "ColumnDef", 9) || !strncasecmp(t, "XYPoints", 8))
            r->miniprof = 1; /* MiniProf keys (CONTACT reads this form too) */
    }
    if (*t == '#' || *t == '!') {
        parse_meta(t, &r->file_kind, r->name, sizeof r->name, &r->inner);
        if (!r->simpack && !r->miniprof)
            r->has_ref |= parse_refpoint(t, &r->ref_y, &r->ref_z);
        return 0;
    }
    if (r->miniprof)
        return miniprof_line(r, t);
    strip_comment(t);
    t = trim(t);
    if (*t == '\0')
        return 0;
    if (r->simpack && !r->in_points) {
        simpack_header_line(r, t);
        return 0;
    }
    if (r->simpack && !strncmp(t, "point.end", 9)) {
        r->in_points = 0;
        return 0;
    }
    double y, z;
    int pr = parse_pair(t, &y, &z);
    if (pr == 1 && !r->simpack && r->b.n == 0) {
        /* text before the first pair is a header ("y_mm;z_mm", "Profile S1002") */
        r->has_ref |= parse_refpoint(t, &r->ref_y, &r->ref_z);
        return 0;
    }
    if (pr == 1)
        return RW_ERROR(RW_EINPUT, "%s:%d: expected two numbers \"y z\" (mm), got \"%.40s\"", r->path, r->lineno, t);
    if (pr == 2)
        return RW_ERROR(RW_EINPUT, "%s:%d: %s", r->path, r->lineno, bad_text(BAD_NAN));
    return pt_push(&r->b, y, z, r->lineno);
}

/* Every line of f, then what the whole file must hold. */
static int read_lines(prof_reader *r, FILE *f)
{
    char line[4096];
    while (fgets(line, sizeof line, f)) {
        r->lineno++;
        if (!strchr(line, '\n') && !feof(f)) {
            /* fgets stops only at a newline: a shorter string means a NUL byte */
            if (strlen(line) < sizeof line - 1)
                return RW_ERROR(RW_EINPUT, "%s:%d: NUL byte (binary data, not a profile file)", r->path, r->lineno);
            return RW_ERROR(RW_EINPUT, "%s:%d: line too long", r->path, r->lineno);
        }
        RW_CHECK(read_line(r, trim(line)));
    }
    if (ferror(f))
        return RW_ERROR(RW_EIO, "%s: read error", r->path);
    if (r->simpack && !r->seen_points)
        return RW_ERROR(RW_EINPUT, "%s: SIMPACK profile without a point.begin ... point.end block", r->path);
    if (r->simpack && r->in_points)
        return RW_ERROR(RW_EINPUT, "%s:%d: point.begin without point.end", r->path, r->lineno);
    if (!r->simpack && !r->miniprof && r->b.n == 0 && r->lineno > 0)
        return RW_ERROR(RW_EINPUT, "%s: no \"y z\" pair found (%d lines of header or comments)", r->path, r->lineno);
    return 0;
}

/* The kind asked for (auto: the file's), checked against what the file says. */
static int reader_kind(const prof_reader *r, rw_profile_kind *kind)
{
    int file_kind = r->file_kind;
    if (r->simpack) {
        if (r->h.type == 0)
            file_kind = RW_PROFILE_RAIL;
        else if (r->h.type == 1)
            file_kind = RW_PROFILE_WHEEL;
    }
    if (*kind == RW_PROFILE_AUTO) {
        if (!file_kind)
            return RW_ERROR(RW_EINPUT, "%s: cannot tell whether this is a wheel or a rail profile "
                            "(give the kind, or a '# railwear-profile kind=...' line)", r->path);
        *kind = (rw_profile_kind)file_kind;
    } else if (file_kind && file_kind != (int)*kind) {
        return RW_ERROR(RW_EINPUT, "%s: file says %s profile, %s expected", r->path,
                        file_kind == RW_PROFILE_WHEEL ? "wheel" : "rail", *kind == RW_PROFILE_WHEEL ? "wheel" : "rail");
    }
    return 0;
}

/* The points to metres and the railwear frame: reference point, the SIMPACK header's
 * shift, rotation, bounds, spacing and mirrors, MiniProf's downward z, the options. */
static int reader_to_frame(prof_reader *r, const rw_profile_read_opts *opts)
{
    const simpack_hdr *h = &r->h;
    pt_buf *b = &r->b;
    size_t k = 0;
    double lf = r->simpack ? h->len_f : 1000.0;
    if (!(lf > 0))
        return RW_ERROR(RW_EINPUT, "%s: units.len.f must be > 0", r->path);
    double ang = r->simpack ? h->rotate / h->ang_f : 0.0;
    double ca = cos(ang), sa = sin(ang);
    for (size_t i = 0; i < b->n; i++) {
        double y = b->y[i], z = b->z[i];
        if (r->has_ref) { /* the stated reference point is railwear's origin */
            y -= r->ref_y;
            z -= r->ref_z;
        }
        if (r->miniprof)
            z = -z; /* MiniProf's vertical points down, as in SIMPACK and CONTACT */
        if (r->simpack) {
            y += h->shift_y;
            z += h->shift_z;
            if (ang != 0.0) {
                double yr = ca * y - sa * z, zr = sa * y + ca * z;
                y = yr;
                z = zr;
            }
            if (h->bymin < h->bymax && (y < h->bymin || y > h->bymax))
                continue;
            if (h->bzmin < h->bzmax && (z < h->bzmin || z > h->bzmax))
                continue;
            if (h->dist_min > 0 && k > 0) {
                double py = b->y[k - 1] * lf * (h->mirror_y ? -1 : 1);
                double pz = b->z[k - 1] * lf * (h->mirror_z ? 1 : -1);
                if (hypot(y - py, z - pz) < h->dist_min)
                    continue;
            }
            if (h->mirror_y)
                y = -y;
            z = h->mirror_z ? z : -z; /* SIMPACK z points down */
        }
        if (opts->mirror_y)
            y = -y;
        if (opts->flip_z)
            z = -z;
        b->y[k] = y / lf;
        b->z[k] = z / lf;
        /* Header transforms (shift, rotate, units) can overflow or give NaN; a
         * real profile lies within metres of its origin. */
        if (!(fabs(b->y[k]) <= 10.0 && fabs(b->z[k]) <= 10.0))
            return RW_ERROR(RW_EINPUT, "%s:%d: point (%g, %g) mm is not finite or is more than 10 m from "
                            "the profile origin", r->path, b->line[i], b->y[k] * 1e3, b->z[k] * 1e3);
        b->line[k] = b->line[i];
        k++;
    }
    b->n = k;
    return 0;
}

/* The points make a profile: enough, finite, monotone, not crossing, dense, the right
 * way up; errors name the file line. */
static int check_points(const pt_buf *b, rw_profile_kind kind, const char *path)
{
    size_t bad;
    int what = validate(b->y, b->z, b->n, 1, &bad);
    if (what == BAD_FEW)
        return RW_ERROR(RW_EINPUT, "%s: too few points (%zu, need at least %d)", path, b->n, RW_PROFILE_MIN_POINTS);
    if (what != BAD_NONE)
        return RW_ERROR(RW_EINPUT, "%s:%d: %s", path, b->line[bad], bad_text(what));
    size_t i0, j0;
    int nomem;
    if (find_crossing(b->y, b->z, b->n, &i0, &j0, &nomem))
        return RW_ERROR(RW_EINPUT, "%s:%d: %s (segment from this line crosses the one from line %d)", path,
                        b->line[j0], bad_text(BAD_CROSS), b->line[i0]);
    if (nomem)
        return RW_ERROR(RW_ENOMEM, "profile reader: out of memory");
    for (size_t i = 1; i < b->n; i++) {
        double step = hypot(b->y[i] - b->y[i - 1], b->z[i] - b->z[i - 1]);
        if (step > MAX_STEP)
            return RW_ERROR(RW_EINPUT, "%s:%d: too sparse: %.2f mm from the previous point (line %d); a profile "
                            "file needs a point at least every %.0f mm", path, b->line[i], 1e3 * step,
                            b->line[i - 1], 1e3 * MAX_STEP);
    }
    return check_orientation(b, kind, path);
}

/* The profile of the points, named by the file (or its base name). */
static int reader_build(rw_profile **out, const prof_reader *r, rw_profile_kind kind)
{
    rw_profile *p = NULL;
    int rc = build(&p, r->b.y, r->b.z, r->b.n, kind, 0.0);
    if (rc < 0) {
        rw_error_prefix("%s: ", r->path);
        return rc;
    }
    if (r->name[0]) {
        rw_profile_set_name(p, r->name);
    } else {
        char bn[RW_PROFILE_NAME_MAX];
        rw_profile_set_name(p, base_name(r->path, bn, sizeof bn));
    }
    if (kind == RW_PROFILE_WHEEL && isfinite(r->inner))
        p->inner_face = r->inner;
    *out = p;
    return 0;
}

int rw_profile_load_opts(rw_profile **out, const char *path, const rw_profile_read_opts *opts)
{
    prof_reader r;
    rw_profile_kind kind = opts->kind;
    *out = NULL;
    RW_CHECK(reader_init(&r, path, opts->format));
    FILE *f = fopen(path, "r");
    if (!f)
        return RW_ERROR(RW_EIO, "%s: cannot open: %s", path, strerror(errno));
    int rc = 0;
    RW_TRY(read_lines(&r, f));
    RW_TRY(reader_kind(&r, &kind));
    RW_TRY(reader_to_frame(&r, opts));
    RW_TRY(check_points(&r.b, kind, path));
    RW_TRY(reader_build(out, &r, kind));
cleanup:
    fclose(f);
    free(r.b.y);
    free(r.b.z);
    free(r.b.line);
    return rc;
}

int rw_profile_write(const rw_profile *p, const char *path)
{
    /* rw_atomic_*: unique temporary, fsync, rename; the run manifest lists the file */
    rw_atomic_file af;
    RW_CHECK(rw_atomic_open(&af, path));
    FILE *f = af.fp;
    int ok = 1;
    ok &= fprintf(f, "# railwear-profile kind=%s name=%s",
                  p->kind == RW_PROFILE_WHEEL ? "wheel" : "rail", p->name[0] ? p->name : "-") > 0;
    if (p->kind == RW_PROFILE_WHEEL && isfinite(p->inner_face))
        ok &= fprintf(f, " inner_face_mm=%.6f", p->inner_face * 1e3) > 0;
    ok &= fprintf(f, "\n# %s profile, %zu points, y lateral (+ field side), z vertical (+ up), mm\n",
                  p->kind == RW_PROFILE_WHEEL ? "wheel" : "rail", p->n) > 0;
    ok &= fprintf(f, "# y_mm z_mm\n") > 0;
    for (size_t i = 0; i < p->n && ok; i++)
        ok &= fprintf(f, "%.6f %.6f\n", p->y[i] * 1e3, p->z[i] * 1e3) > 0;
    if (!ok) {
        int e = errno;
        rw_atomic_abort(&af);
        return RW_ERROR(RW_EIO, "cannot write '%s': %s", path, strerror(e));
    }
    return rw_atomic_commit(&af);
}
