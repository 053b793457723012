/* railwear — line geometry from field data: curvature traces and coordinates to sections. */
#include "railwear/linegeo.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multifit.h>

#include "railwear/csv.h"
#include "railwear/error.h"
#include "railwear/jsonread.h"
#include "railwear/pathspline.h"
#include "railwear/vec.h"



#define KMH (1.0 / 3.6)
#define LG_MAX_GAP 2000.0 /* m: largest distance between neighbouring points of a line */
#define DEG (M_PI / 180.0)
#define OPT(f) offsetof(rw_linegeo_options, f)

static const rw_cfg_key geo_keys[] = {
    {.name = "tolerance", .type = RW_CFG_DOUBLE, .unit = "1/m", .min = 0, .max = 0.1, .def = "0",
     .offset = OPT(tolerance),
     .help = "curvature noise a section may leave (RMS residual scale of the segmentation; 0: estimated)"},
    {.name = "max_jump", .type = RW_CFG_DOUBLE, .unit = "1/m", .min = 1e-4, .max = 1, .def = "0.1",
     .offset = OPT(max_jump), .help = "largest curvature step between neighbouring samples of a curvature file"},
    {.name = "min_radius", .type = RW_CFG_DOUBLE, .unit = "m", .min = 1, .max = 1e4, .def = "10",
     .offset = OPT(min_radius), .help = "smallest radius accepted in a curvature file"},
    {.name = "min_length", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.1, .max = 1e4, .def = "5",
     .offset = OPT(min_length), .help = "shortest recognised section"},
    {.name = "straight_radius", .type = RW_CFG_DOUBLE, .unit = "m", .min = 100, .max = 1e7, .def = "20000",
     .offset = OPT(straight_radius), .help = "constant-curvature pieces with a larger radius are straights"},
    {.name = "station_offset", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 1000, .def = "50",
     .offset = OPT(station_offset), .help = "farthest a GeoJSON station point may lie from the line"},
    {.name = "step", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.1, .max = 100, .def = "1",
     .offset = OPT(step), .help = "spacing of the curvature samples estimated from coordinates"},
    {.name = "knot_spacing", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.5, .max = 1000, .def = "2",
     .offset = OPT(knot_spacing),
     .help = "knot spacing of the smoothing spline of coordinates (at least twice the point spacing is used)"},
};

const rw_cfg_schema rw_linegeo_schema = RW_CFG_SCHEMA("line.geometry_fit", rw_linegeo_options,
                                                      geo_keys, NULL);

const char *rw_linegeo_source_name(rw_linegeo_source s)
{
    static const char *const names[] = {"curvature", "xy", "geojson"};
    return (unsigned)s < 3 ? names[s] : "?";
}

static rw_linegeo *geo_alloc(rw_linegeo_source src)
{
    rw_linegeo *g = calloc(1, sizeof *g);
    if (g) {
        g->source = src;
        g->gauge_mean = g->gauge_min = g->gauge_max = NAN;
        g->sigma = g->edf = g->projection_error = NAN;
    }
    return g;
}

void rw_linegeo_free(rw_linegeo *g)
{
    if (!g)
        return;
    for (size_t i = 0; i < g->nstations; i++)
        free(g->stations[i].name);
    free(g->stations);
    free(g->sections);
    free(g->fit);
    free(g->limits);
    free(g->s);
    free(g->kappa);
    free(g);
}

/* ---- segmentation (eq. LG2) ---------------------------------------------------------- */

typedef struct sums {
    double *c1, *c2, *k1, *k2, *sk; /* prefix sums of s, s^2, k, k^2, s k (s from s[0]) */
} sums;

static void piece_sse(const sums *p, size_t i, size_t j, double *sse_c, double *sse_l)
{
    double n = (double)(j - i);
    double S1 = p->c1[j] - p->c1[i], S2 = p->c2[j] - p->c2[i];
    double K1 = p->k1[j] - p->k1[i], K2 = p->k2[j] - p->k2[i], SK = p->sk[j] - p->sk[i];
    double Sss = S2 - S1 * S1 / n, Skk = K2 - K1 * K1 / n, Ssk = SK - S1 * K1 / n;
    *sse_c = Skk > 0 ? Skk : 0;
    double l = Sss > 0 ? Skk - Ssk * Ssk / Sss : Skk;
    *sse_l = l > 0 ? l : 0;
}

typedef struct piece {
    size_t i0, i1;  /* samples [i0, i1) */
    int lin;        /* transition */
    int straight;
    double c;       /* curvature of a constant piece */
} piece;

/* Optimal partition by dynamic programming with PELT pruning [KFE12], in two states:
 * F[0][j] the best cost of samples [0, j) ending with a constant piece, F[1][j] ending
 * with a transition.  A transition only follows a constant piece (not the start, not
 * another transition) and the line ends on a constant piece, as the line model joins
 * its transitions to the constant sections around them. */
static int segment(const double *s, const double *k, size_t n, double tol, double minlen, const double *bnd,
                   piece **out, size_t *npieces)
{
    int rc = 0;
    sums p = {0};
    double *F[2] = {malloc((n + 1) * sizeof(double)), malloc((n + 1) * sizeof(double))};
    size_t *last[2] = {malloc((n + 1) * sizeof(size_t)), malloc((n + 1) * sizeof(size_t))};
    unsigned char *from[2] = {malloc(n + 1), malloc(n + 1)};
    size_t *cand = malloc((n + 1) * sizeof *cand);
    p.c1 = calloc(n + 1, sizeof(double));
    p.c2 = calloc(n + 1, sizeof(double));
    p.k1 = calloc(n + 1, sizeof(double));
    p.k2 = calloc(n + 1, sizeof(double));
    p.sk = calloc(n + 1, sizeof(double));
    piece *pc = NULL;
    if (!F[0] || !F[1] || !last[0] || !last[1] || !from[0] || !from[1] || !cand || !p.c1 || !p.c2 || !p.k1 ||
        !p.k2 || !p.sk) {
        rc = RW_ERROR(RW_ENOMEM, "segmentation");
        goto cleanup;
    }
    for (size_t i = 0; i < n; i++) {
        double u = s[i] - s[0];
        p.c1[i + 1] = p.c1[i] + u;
        p.c2[i + 1] = p.c2[i] + u * u;
        p.k1[i + 1] = p.k1[i] + k[i];
        p.k2[i + 1] = p.k2[i] + k[i] * k[i];
        p.sk[i + 1] = p.sk[i] + u * k[i];
    }
    double ln = log((double)(n > 2 ? n : 2)), beta = 2 * ln, inv = 1.0 / (tol * tol);
    size_t nc = 1;
    cand[0] = 0;
    /* the start behaves as the end of a transition: a constant piece may follow it */
    F[0][0] = HUGE_VAL;
    F[1][0] = -beta;
    for (size_t j = 1; j <= n; j++) {
        F[0][j] = F[1][j] = HUGE_VAL;
        last[0][j] = last[1][j] = 0;
        from[0][j] = from[1][j] = 0;
        for (size_t q = 0; q < nc; q++) {
            size_t i = cand[q];
            int whole = i == 0 && j == n;
            if (!whole && (j - i < 2 || bnd[j] - bnd[i] < minlen))
                continue;
            double sc, sl;
            piece_sse(&p, i, j, &sc, &sl);
            double cc = sc * inv + beta, cl = j - i >= 3 ? sl * inv + ln + beta : HUGE_VAL;
            int st = F[0][i] <= F[1][i] ? 0 : 1;
            if (F[st][i] + cc < F[0][j]) {
                F[0][j] = F[st][i] + cc;
                last[0][j] = i;
                from[0][j] = (unsigned char)st;
            }
            if (F[0][i] + cl < F[1][j]) {
                F[1][j] = F[0][i] + cl;
                last[1][j] = i;
                from[1][j] = 0;
            }
        }
        /* prune (conservatively, with one more piece of margin): i can no longer start
           the last piece when its best piece to j, less the model penalty, is dearer
           than the best way to j plus two more pieces */
        double Fj = fmin(F[0][j], F[1][j]);
        size_t keep = 0;
        for (size_t q = 0; q < nc; q++) {
            size_t i = cand[q];
            if (j - i >= 2 && bnd[j] - bnd[i] >= minlen) {
                double sc, sl;
                piece_sse(&p, i, j, &sc, &sl);
                double c = fmin(sc * inv, sl * inv + ln);
                if (fmin(F[0][i], F[1][i]) + c - ln > Fj + 2 * beta)
                    continue;
            }
            cand[keep++] = i;
        }
        nc = keep;
        if (Fj < HUGE_VAL)
            cand[nc++] = j;
    }
    /* back from the end, which must close a constant piece */
    size_t m = 0;
    for (size_t j = n, st = 0; j > 0;) {
        size_t i = last[st][j];
        st = from[st][j];
        j = i;
        m++;
    }
    pc = calloc(m, sizeof *pc);
    if (!pc) {
        rc = RW_ERROR(RW_ENOMEM, "segmentation");
        goto cleanup;
    }
    size_t q = m;
    for (size_t j = n, st = 0; j > 0;) {
        size_t i = last[st][j];
        q--;
        pc[q].i0 = i;
        pc[q].i1 = j;
        pc[q].lin = st == 1;
        pc[q].c = (p.k1[j] - p.k1[i]) / (double)(j - i);
        st = from[st][j];
        j = i;
    }
    *out = pc;
    *npieces = m;
    pc = NULL;
cleanup:
    free(F[0]); free(F[1]); free(last[0]); free(last[1]); free(from[0]); free(from[1]); free(cand);
    free(p.c1); free(p.c2); free(p.k1); free(p.k2); free(p.sk);
    free(pc);
    return rc;
}

/* Weight of the value of each constant piece in the model curvature at sample i:
 * 1 on the piece, linear over the transitions next to it (as rw_line builds them). */
typedef struct model_ref {
    size_t prev, next;  /* constant pieces before / after a run of transitions (SIZE_MAX: none) */
    double u;           /* position in the run, 0 .. 1 */
} model_ref;

static model_ref model_at(const piece *pc, size_t m, size_t q, size_t i, const double *s, const double *bnd)
{
    model_ref r = {SIZE_MAX, SIZE_MAX, 0};
    if (!pc[q].lin) {
        r.prev = q;
        return r;
    }
    size_t a = q, b = q;
    while (a > 0 && pc[a - 1].lin)
        a--;
    while (b + 1 < m && pc[b + 1].lin)
        b++;
    if (a > 0)
        r.prev = a - 1;
    if (b + 1 < m)
        r.next = b + 1;
    double s0 = bnd[pc[a].i0], s1 = bnd[pc[b].i1];
    r.u = s1 > s0 ? (s[i] - s0) / (s1 - s0) : 0;
    r.u = r.u < 0 ? 0 : (r.u > 1 ? 1 : r.u);
    return r;
}

static double piece_value(const piece *pc, size_t q) { return q == SIZE_MAX || pc[q].straight ? 0.0 : pc[q].c; }

static double model_value(const piece *pc, size_t m, size_t q, size_t i, const double *s, const double *bnd)
{
    model_ref r = model_at(pc, m, q, i, s, bnd);
    if (!pc[q].lin)
        return piece_value(pc, q);
    return (1 - r.u) * piece_value(pc, r.prev) + r.u * piece_value(pc, r.next);
}

/* Least squares of the curvatures of the curves against the samples through the
 * model (normal equations, tridiagonal in the curves: a clothoid couples only the
 * curves on either side of it; GSL's symmetric tridiagonal solver). */
static int refit(piece *pc, size_t m, const double *s, const double *k, const double *bnd)
{
    size_t *col = malloc(m * sizeof *col), nv = 0;
    if (!col)
        return RW_ERROR(RW_ENOMEM, "refit");
    for (size_t q = 0; q < m; q++)
        col[q] = !pc[q].lin && !pc[q].straight ? nv++ : SIZE_MAX;
    int rc = 0;
    gsl_vector *diag = NULL, *off = NULL, *b = NULL, *x = NULL;
    if (nv == 0)
        goto cleanup;
    diag = gsl_vector_calloc(nv);
    off = gsl_vector_calloc(nv > 1 ? nv - 1 : 1);
    b = gsl_vector_calloc(nv);
    x = gsl_vector_alloc(nv);
    if (!diag || !off || !b || !x) {
        rc = RW_ERROR(RW_ENOMEM, "refit");
        goto cleanup;
    }
    for (size_t q = 0; q < m; q++)
        for (size_t i = pc[q].i0; i < pc[q].i1; i++) {
            model_ref r = model_at(pc, m, q, i, s, bnd);
            size_t c[2] = {SIZE_MAX, SIZE_MAX};
            double w[2] = {0, 0};
            if (!pc[q].lin) {
                c[0] = col[q];
                w[0] = 1;
            } else {
                if (r.prev != SIZE_MAX) { c[0] = col[r.prev]; w[0] = 1 - r.u; }
                if (r.next != SIZE_MAX) { c[1] = col[r.next]; w[1] = r.u; }
            }
            for (int a = 0; a < 2; a++) {
                if (c[a] == SIZE_MAX)
                    continue;
                *gsl_vector_ptr(b, c[a]) += w[a] * k[i];
                for (int d = 0; d < 2; d++) {
                    if (c[d] == SIZE_MAX)
                        continue;
                    if (c[d] == c[a])
                        *gsl_vector_ptr(diag, c[a]) += w[a] * w[d];
                    else if (a == 0 && c[d] == c[a] + 1) /* each pair once: (prev, next) */
                        *gsl_vector_ptr(off, c[a]) += w[a] * w[d];
                    else if (a == 0 || c[a] != c[d] + 1) {
                        rc = RW_ERROR(RW_EINTERNAL, "line geometry: curves %zu and %zu coupled", c[a], c[d]);
                        goto cleanup;
                    }
                }
            }
        }
    int ok = nv > 1 ? gsl_linalg_solve_symm_tridiag(diag, off, b, x) == GSL_SUCCESS : gsl_vector_get(diag, 0) > 0;
    if (nv == 1 && ok)
        gsl_vector_set(x, 0, gsl_vector_get(b, 0) / gsl_vector_get(diag, 0));
    if (!ok) {
        rc = RW_ERROR(RW_ENUMERIC, "line geometry: the least-squares fit of the curve radii failed");
        goto cleanup;
    }
    for (size_t q = 0; q < m; q++)
        if (col[q] != SIZE_MAX)
            pc[q].c = gsl_vector_get(x, col[q]);
cleanup:
    free(col);
    gsl_vector_free(diag);
    gsl_vector_free(off);
    gsl_vector_free(b);
    gsl_vector_free(x);
    return rc;
}

/* Straights among the constant pieces; neighbouring straights merged. */
static int classify(piece *pc, size_t *m, double kstraight, double tol)
{
    int changed = 0;
    for (size_t q = 0; q < *m; q++) {
        if (pc[q].lin || pc[q].straight)
            continue;
        double lim = fmax(kstraight, 2 * tol / sqrt((double)(pc[q].i1 - pc[q].i0)));
        if (fabs(pc[q].c) < lim) {
            pc[q].straight = 1;
            changed = 1;
        }
    }
    size_t w = 0;
    for (size_t q = 0; q < *m; q++) {
        if (w && pc[q].straight && pc[w - 1].straight && !pc[w - 1].lin && !pc[q].lin) {
            pc[w - 1].i1 = pc[q].i1;
            continue;
        }
        pc[w++] = pc[q];
    }
    *m = w;
    return changed;
}

typedef struct trace_extra {
    const double *cant;   /* m, NaN unknown; may be NULL */
    const double *speed;  /* m/s, NaN or 0 none; may be NULL */
} trace_extra;

static int build_sections(rw_linegeo *g, const piece *pc, size_t m, const double *s, const double *k,
                          const double *bnd, const trace_extra *ex)
{
    g->sections = calloc(m, sizeof *g->sections);
    g->fit = calloc(m, sizeof *g->fit);
    if (!g->sections || !g->fit)
        return RW_ERROR(RW_ENOMEM, "line geometry");
    g->nsections = m;
    double ss = 0, smax = 0;
    for (size_t q = 0; q < m; q++) {
        rw_line_section *sec = &g->sections[q];
        rw_linegeo_fit *f = &g->fit[q];
        sec->type = pc[q].lin ? RW_LINE_TRANSITION : pc[q].straight ? RW_LINE_STRAIGHT : RW_LINE_CURVE;
        sec->length = bnd[pc[q].i1] - bnd[pc[q].i0];
        if (sec->type == RW_LINE_CURVE) {
            sec->radius = 1.0 / fabs(pc[q].c);
            sec->direction = pc[q].c > 0 ? RW_LINE_LEFT : RW_LINE_RIGHT;
            double hs = 0;
            size_t hn = 0;
            for (size_t i = pc[q].i0; ex->cant && i < pc[q].i1; i++)
                if (!isnan(ex->cant[i])) {
                    hs += fabs(ex->cant[i]);
                    hn++;
                }
            sec->cant = hn ? hs / (double)hn : 0;
        }
        f->start = bnd[pc[q].i0] - bnd[0];
        f->nsamples = pc[q].i1 - pc[q].i0;
        double e2 = 0, emax = 0;
        for (size_t i = pc[q].i0; i < pc[q].i1; i++) {
            double e = fabs(k[i] - model_value(pc, m, q, i, s, bnd));
            e2 += e * e;
            emax = fmax(emax, e);
        }
        f->rms = sqrt(e2 / (double)f->nsamples);
        f->max = emax;
        if (pc[q].lin) {
            /* a transition runs from the section before it to the one after it */
            f->k_beg = q > 0 && !pc[q - 1].lin ? piece_value(pc, q - 1) : model_value(pc, m, q, pc[q].i0, s, bnd);
            f->k_end = q + 1 < m && !pc[q + 1].lin ? piece_value(pc, q + 1)
                                                    : model_value(pc, m, q, pc[q].i1 - 1, s, bnd);
        } else {
            f->k_beg = f->k_end = piece_value(pc, q);
        }
        ss += e2;
        smax = fmax(smax, emax);
    }
    g->rms = sqrt(ss / (double)(pc[m - 1].i1));
    g->max = smax;
    g->length = bnd[pc[m - 1].i1] - bnd[0];
    /* speed limits: runs of one value */
    if (ex->speed) {
        size_t n = pc[m - 1].i1, cap = 0;
        for (size_t i = 0; i < n;) {
            double v = ex->speed[i];
            size_t j = i + 1;
            while (j < n && (ex->speed[j] == v || (isnan(v) && isnan(ex->speed[j]))))
                j++;
            if (v > 0) {
                RW_CHECK(RW_VEC_RESERVE(g->limits, cap, g->nlimits + 1, 8));
                g->limits[g->nlimits++] = (rw_line_limit){bnd[i] - bnd[0], bnd[j] - bnd[0], v};
            }
            i = j;
        }
    }
    return 0;
}

/* A transition meets its constant neighbour where their lines cross (a kink falls on a
 * sample, not half-way to the next one): the boundary moves there, within the gap
 * between the two samples it separates. */
static void refine_boundaries(const piece *pc, size_t m, const double *s, const double *k, size_t n, double *bnd)
{
    for (size_t q = 0; q < m; q++) {
        if (!pc[q].lin)
            continue;
        double sm = 0, km = 0, sxx = 0, sxy = 0, c = (double)(pc[q].i1 - pc[q].i0);
        for (size_t i = pc[q].i0; i < pc[q].i1; i++) {
            sm += s[i] / c;
            km += k[i] / c;
        }
        for (size_t i = pc[q].i0; i < pc[q].i1; i++) {
            sxx += (s[i] - sm) * (s[i] - sm);
            sxy += (s[i] - sm) * (k[i] - km);
        }
        if (!(sxx > 0) || sxy == 0)
            continue;
        double b = sxy / sxx;
        size_t ends[2] = {pc[q].i0, pc[q].i1};
        int nb[2] = {q > 0 && !pc[q - 1].lin, q + 1 < m && !pc[q + 1].lin};
        double cv[2] = {q > 0 ? pc[q - 1].c : 0, q + 1 < m ? pc[q + 1].c : 0};
        for (int e = 0; e < 2; e++) {
            size_t i = ends[e];
            if (!nb[e] || i == 0 || i >= n)
                continue;
            double x = sm + (cv[e] - km) / b;
            bnd[i] = x < s[i - 1] ? s[i - 1] : (x > s[i] ? s[i] : x);
        }
    }
}

/* Sections from a curvature trace: segmentation, classification, refit, residuals. */
static int recognise(rw_linegeo *g, const double *s, const double *k, size_t n, const rw_linegeo_options *o,
                     double tol, const trace_extra *ex)
{
    int rc = 0;
    piece *pc = NULL;
    size_t m = 0;
    double *bnd = malloc((n + 1) * sizeof *bnd);
    if (!bnd)
        return RW_ERROR(RW_ENOMEM, "line geometry");
    bnd[0] = s[0];
    bnd[n] = s[n - 1];
    for (size_t i = 1; i < n; i++)
        bnd[i] = 0.5 * (s[i - 1] + s[i]);
    g->tolerance = tol;
    RW_TRY(segment(s, k, n, tol, o->min_length, bnd, &pc, &m));
    refine_boundaries(pc, m, s, k, n, bnd);
    classify(pc, &m, 1.0 / o->straight_radius, tol);
    for (int it = 0; it < 4; it++) {
        RW_TRY(refit(pc, m, s, k, bnd));
        if (!classify(pc, &m, 1.0 / o->straight_radius, tol))
            break;
    }
    RW_TRY(build_sections(g, pc, m, s, k, bnd, ex));
    g->s = malloc(n * sizeof *g->s);
    g->kappa = malloc(n * sizeof *g->kappa);
    if (!g->s || !g->kappa) {
        rc = RW_ERROR(RW_ENOMEM, "line geometry");
        goto cleanup;
    }
    for (size_t i = 0; i < n; i++) {
        g->s[i] = s[i] - s[0];
        g->kappa[i] = k[i];
    }
    g->nsamples = n;
cleanup:
    free(pc);
    free(bnd);
    return rc;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Noise of a curvature trace from its first differences (robust: 1.4826 MAD / sqrt 2). */
static double diff_noise(const double *k, size_t n)
{
    if (n < 3)
        return 0;
    double *d = malloc((n - 1) * sizeof *d);
    if (!d)
        return 0;
    for (size_t i = 1; i < n; i++)
        d[i - 1] = fabs(k[i] - k[i - 1]);
    qsort(d, n - 1, sizeof *d, cmp_double);
    double med = d[(n - 1) / 2];
    free(d);
    return 1.4826 * med / sqrt(2.0);
}

static int check_options(const rw_linegeo_options *o)
{
    if (!(o->min_length > 0) || !(o->straight_radius > 0) || !(o->step > 0) || !(o->knot_spacing > 0) ||
        !(o->max_jump > 0) || !(o->min_radius > 0) || o->tolerance < 0)
        return RW_ERROR(RW_EINPUT, "line.geometry_fit: step, knot_spacing, min_length, straight_radius, "
                                   "max_jump and min_radius must be > 0, tolerance >= 0");
    return 0;
}

static int from_curvature(rw_linegeo **out, const double *s, const double *k, size_t n, const rw_linegeo_options *o,
                          const char *name, const size_t *line, const trace_extra *ex)
{
    *out = NULL;
    RW_CHECK(check_options(o));
    if (n < 2)
        return RW_ERROR(RW_EINPUT, "%s: %zu curvature sample%s, at least 2 needed", name, n, n == 1 ? "" : "s");
    char at[64] = "", prev[64] = "";
    for (size_t i = 0; i < n; i++) {
        if (line)
            snprintf(at, sizeof at, ":%zu", line[i]);
        else
            snprintf(at, sizeof at, ": sample %zu", i);
        if (!isfinite(s[i]) || !isfinite(k[i]))
            return RW_ERROR(RW_EINPUT, "%s%s: chainage and curvature must be finite numbers", name, at);
        if (i && !(s[i] > s[i - 1]))
            return RW_ERROR(RW_EINPUT, "%s%s: chainage %.6g m is not greater than %.6g m%s (the chainage must "
                                       "increase; a reversed export or a chainage equation?)",
                            name, at, s[i], s[i - 1], prev);
        if (fabs(k[i]) > 1.0 / o->min_radius)
            return RW_ERROR(RW_EINPUT, "%s%s: radius %.4g m is below min_radius = %g m (curvature %.4g 1/m)", name,
                            at, 1.0 / fabs(k[i]), o->min_radius, k[i]);
        if (i && fabs(k[i] - k[i - 1]) > o->max_jump)
            return RW_ERROR(RW_EINPUT, "%s%s: the curvature jumps by %.4g 1/m (from %.4g to %.4g) since the row "
                                       "before; at most max_jump = %g 1/m (a missing row or a sign error?)",
                            name, at, fabs(k[i] - k[i - 1]), k[i - 1], k[i], o->max_jump);
        if (line)
            snprintf(prev, sizeof prev, " on line %zu", line[i]);
    }
    rw_linegeo *g = geo_alloc(RW_LINEGEO_CURVATURE);
    if (!g)
        return RW_ERROR(RW_ENOMEM, "line geometry");
    double tol = o->tolerance > 0 ? o->tolerance : fmax(1e-5, 2 * diff_noise(k, n));
    int rc = recognise(g, s, k, n, o, tol, ex);
    if (rc < 0) {
        rw_linegeo_free(g);
        return rc;
    }
    *out = g;
    return 0;
}

int rw_linegeo_from_curvature(rw_linegeo **out, const double *s, const double *kappa, size_t n,
                              const rw_linegeo_options *opt, const char *name, const size_t *line)
{
    rw_linegeo_options o = opt ? *opt : (rw_linegeo_options)RW_LINEGEO_OPTIONS_INIT;
    trace_extra ex = {NULL, NULL};
    return from_curvature(out, s, kappa, n, &o, name ? name : "curvature", line, &ex);
}

/* ---- curvature CSV ----------------------------------------------------------------- */

static int read_curvature_csv(rw_linegeo **out, const rw_csv_table *t, const char *path, const rw_linegeo_options *o)
{
    *out = NULL;
    long cs = rw_csv_column(t, "chainage_m"), ck = rw_csv_column(t, "curvature_1pm"),
         cr = rw_csv_column(t, "radius_m"), ch = rw_csv_column(t, "cant_mm"), cg = rw_csv_column(t, "gauge_mm"),
         cv = rw_csv_column(t, "speed_limit_kmh");
    if ((ck < 0) == (cr < 0))
        return RW_ERROR(RW_EINPUT, "%s:%zu: give one of the columns curvature_1pm or radius_m (%s)", path,
                        t->header_line, ck < 0 ? "neither is there" : "both are there");
    size_t n = t->nrows;
    int rc = 0;
    double *s = calloc(n, sizeof *s), *k = calloc(n, sizeof *k);
    double *cant = ch >= 0 ? malloc(n * sizeof *cant) : NULL, *v = cv >= 0 ? malloc(n * sizeof *v) : NULL;
    double gs = 0, gmin = HUGE_VAL, gmax = -HUGE_VAL;
    size_t gn = 0;
    if (!s || !k || (ch >= 0 && !cant) || (cv >= 0 && !v)) {
        rc = RW_ERROR(RW_ENOMEM, "line geometry");
        goto cleanup;
    }
    for (size_t i = 0; i < n; i++) {
        size_t ln = t->line[i];
        s[i] = rw_csv_at(t, i, (size_t)cs);
        if (isnan(s[i]) || isinf(s[i])) {
            rc = RW_ERROR(RW_EINPUT, "%s:%zu: chainage_m must be a finite number", path, ln);
            goto cleanup;
        }
        if (ck >= 0) {
            k[i] = rw_csv_at(t, i, (size_t)ck);
            if (!isfinite(k[i])) {
                rc = RW_ERROR(RW_EINPUT, "%s:%zu: curvature_1pm must be a number (0 on a straight)", path, ln);
                goto cleanup;
            }
        } else {
            double r = rw_csv_at(t, i, (size_t)cr);
            if (r == 0) {
                rc = RW_ERROR(RW_EINPUT, "%s:%zu: radius_m 0; a straight is an empty field or inf", path, ln);
                goto cleanup;
            }
            k[i] = isnan(r) || isinf(r) ? 0.0 : 1.0 / r;
        }
        if (cant) {
            double h = rw_csv_at(t, i, (size_t)ch);
            if (fabs(h) > 250 || isinf(h)) {
                rc = RW_ERROR(RW_EINPUT, "%s:%zu: cant_mm %g outside -250 .. 250 mm", path, ln, h);
                goto cleanup;
            }
            cant[i] = h * 1e-3;
        }
        if (v) {
            double x = rw_csv_at(t, i, (size_t)cv);
            if (x < 0 || x > 500 || isinf(x)) {
                rc = RW_ERROR(RW_EINPUT, "%s:%zu: speed_limit_kmh %g outside 0 .. 500 km/h", path, ln, x);
                goto cleanup;
            }
            v[i] = x * KMH;
        }
        if (cg >= 0) {
            double x = rw_csv_at(t, i, (size_t)cg);
            if (isnan(x))
                continue;
            if (x < 600 || x > 2000) {
                rc = RW_ERROR(RW_EINPUT, "%s:%zu: gauge_mm %g outside 600 .. 2000 mm", path, ln, x);
                goto cleanup;
            }
            gs += x * 1e-3;
            gmin = fmin(gmin, x * 1e-3);
            gmax = fmax(gmax, x * 1e-3);
            gn++;
        }
    }
    trace_extra ex = {cant, v};
    RW_TRY(from_curvature(out, s, k, n, o, path, t->line, &ex));
    if (gn) {
        (*out)->gauge_mean = gs / (double)gn;
        (*out)->gauge_min = gmin;
        (*out)->gauge_max = gmax;
    }
cleanup:
    free(s); free(k); free(cant); free(v);
    return rc;
}

/* ---- coordinates ------------------------------------------------------------------- */

/* Where input point i came from, for messages. */
typedef struct pt_src {
    const char *name;
    const size_t *line, *col;  /* NULL when unknown */
    long feature;              /* GeoJSON: feature index, -1 for a bare geometry; -2 CSV */
} pt_src;

static void describe_point(const pt_src *src, size_t i, char *buf, size_t n)
{
    if (src->feature == -2)
        snprintf(buf, n, "%s:%zu", src->name, src->line ? src->line[i] : i + 1);
    else if (src->feature >= 0)
        snprintf(buf, n, "%s:%zu:%zu: features[%ld].geometry.coordinates[%zu]", src->name, src->line[i],
                 src->col[i], src->feature, i);
    else
        snprintf(buf, n, "%s:%zu:%zu: coordinates[%zu]", src->name, src->line[i], src->col[i], i);
}

static size_t nearest_point(const rw_pathspline *sp, double s)
{
    size_t best = 0;
    for (size_t i = 1; i < sp->npoints; i++)
        if (fabs(sp->s_point[i] - s) < fabs(sp->s_point[best] - s))
            best = i;
    return best;
}

static double cross2(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

/* Does segment (p1,p2) cross (p3,p4)?  Proper crossings and touching both count. */
static int seg_cross(const double *x, const double *y, size_t a, size_t b)
{
    double d1 = cross2(x[a + 1] - x[a], y[a + 1] - y[a], x[b] - x[a], y[b] - y[a]);
    double d2 = cross2(x[a + 1] - x[a], y[a + 1] - y[a], x[b + 1] - x[a], y[b + 1] - y[a]);
    double d3 = cross2(x[b + 1] - x[b], y[b + 1] - y[b], x[a] - x[b], y[a] - y[b]);
    double d4 = cross2(x[b + 1] - x[b], y[b + 1] - y[b], x[a + 1] - x[b], y[a + 1] - y[b]);
    return ((d1 <= 0 && d2 >= 0) || (d1 >= 0 && d2 <= 0)) && ((d3 <= 0 && d4 >= 0) || (d3 >= 0 && d4 <= 0));
}

typedef struct cell_entry {
    unsigned long long key;  /* grid cell */
    size_t seg;
} cell_entry;

static int by_cell(const void *a, const void *b)
{
    const cell_entry *x = a, *y = b;
    return x->key != y->key ? (x->key > y->key) - (x->key < y->key) : (x->seg > y->seg) - (x->seg < y->seg);
}

/* The fitted line must not cross itself (a closed loop may end where it starts).  The
 * segments between the samples go into a grid of cells 8 samples wide (each touches at
 * most 4 cells) and only segments sharing a cell are compared: O(n) on real lines. */
static int check_crossing(const rw_pathspline *sp, int closed, const pt_src *src)
{
    if (sp->n < 3 || sp->n > ((size_t)1 << 40))
        return 0;
    size_t ns = sp->n - 1;
    double h = sp->s[1] - sp->s[0], cell = 8 * h, ends = 20.0;
    size_t skip = (size_t)ceil(5.0 / h) + 1;
    double x0 = HUGE_VAL, y0 = HUGE_VAL;
    for (size_t i = 0; i < sp->n; i++) {
        x0 = fmin(x0, sp->x[i]);
        y0 = fmin(y0, sp->y[i]);
    }
    cell_entry *e = malloc(4 * ns * sizeof *e);
    if (!e)
        return RW_ERROR(RW_ENOMEM, "line geometry");
    size_t ne = 0;
    for (size_t i = 0; i < ns; i++) {
        unsigned long long ix0 = (unsigned long long)((fmin(sp->x[i], sp->x[i + 1]) - x0) / cell);
        unsigned long long ix1 = (unsigned long long)((fmax(sp->x[i], sp->x[i + 1]) - x0) / cell);
        unsigned long long iy0 = (unsigned long long)((fmin(sp->y[i], sp->y[i + 1]) - y0) / cell);
        unsigned long long iy1 = (unsigned long long)((fmax(sp->y[i], sp->y[i + 1]) - y0) / cell);
        for (unsigned long long ix = ix0; ix <= ix1 && ix <= ix0 + 1; ix++)
            for (unsigned long long iy = iy0; iy <= iy1 && iy <= iy0 + 1; iy++)
                e[ne++] = (cell_entry){(ix << 32) | iy, i};
    }
    qsort(e, ne, sizeof *e, by_cell);
    int rc = 0;
    for (size_t q = 0; q < ne && rc == 0; q++)
        for (size_t r = q + 1; r < ne && e[r].key == e[q].key && rc == 0; r++) {
            size_t lo = e[q].seg, hi = e[r].seg;
            if (hi - lo <= skip)
                continue;
            if (closed && sp->s[lo] < ends && sp->length - sp->s[hi] < ends)
                continue;
            if (!seg_cross(sp->x, sp->y, lo, hi))
                continue;
            char p1[256], p2[256];
            describe_point(src, nearest_point(sp, sp->s[lo]), p1, sizeof p1);
            describe_point(src, nearest_point(sp, sp->s[hi]), p2, sizeof p2);
            rc = RW_ERROR(RW_EINPUT, "%s: the line crosses itself: at %.1f m (near %s) and again at %.1f m (near %s); "
                                     "a line is one track in running order, without loops over itself",
                          src->name, sp->s[lo], p1, sp->s[hi], p2);
        }
    free(e);
    return rc;
}

/* The radius of each curve section from the points themselves: a least-squares
 * circle (eq. LG3, [Kas76]) through the points on the middle 80 % of the section,
 * when they turn through at least 0.3 rad; smoothing flattens the curvature of the
 * spline, the circle fit has no such bias. */
static int circle_radii(rw_linegeo *g, const double *x, const double *y, const rw_pathspline *sp)
{
    gsl_multifit_linear_workspace *ws = NULL;
    gsl_matrix *X = NULL, *cov = NULL;
    gsl_vector *b = NULL, *c = NULL;
    int rc = 0;
    size_t n = sp->npoints;
    X = gsl_matrix_alloc(n, 3);
    cov = gsl_matrix_alloc(3, 3);
    b = gsl_vector_alloc(n);
    c = gsl_vector_alloc(3);
    if (!X || !cov || !b || !c) {
        rc = RW_ERROR(RW_ENOMEM, "circle fit");
        goto cleanup;
    }
    for (size_t q = 0; q < g->nsections; q++) {
        rw_line_section *sec = &g->sections[q];
        if (sec->type != RW_LINE_CURVE || sec->length / sec->radius < 0.3)
            continue;
        double a = g->fit[q].start + 0.1 * sec->length, e = g->fit[q].start + 0.9 * sec->length;
        double mx = 0, my = 0;
        size_t m = 0;
        for (size_t i = 0; i < n; i++)
            if (sp->s_point[i] >= a && sp->s_point[i] <= e) {
                mx += x[i];
                my += y[i];
                m++;
            }
        if (m < 6)
            continue;
        mx /= (double)m;
        my /= (double)m;
        gsl_matrix_view Xv = gsl_matrix_submatrix(X, 0, 0, m, 3);
        gsl_vector_view bv = gsl_vector_subvector(b, 0, m);
        size_t r = 0;
        for (size_t i = 0; i < n; i++)
            if (sp->s_point[i] >= a && sp->s_point[i] <= e) {
                double u = x[i] - mx, v = y[i] - my;
                gsl_matrix_set(&Xv.matrix, r, 0, u);
                gsl_matrix_set(&Xv.matrix, r, 1, v);
                gsl_matrix_set(&Xv.matrix, r, 2, 1.0);
                gsl_vector_set(&bv.vector, r, -(u * u + v * v));
                r++;
            }
        ws = gsl_multifit_linear_alloc(m, 3);
        double chi2;
        if (!ws) {
            rc = RW_ERROR(RW_ENOMEM, "circle fit");
            goto cleanup;
        }
        int st = gsl_multifit_linear(&Xv.matrix, &bv.vector, c, cov, &chi2, ws);
        gsl_multifit_linear_free(ws);
        ws = NULL;
        double D = gsl_vector_get(c, 0), E = gsl_vector_get(c, 1), F = gsl_vector_get(c, 2);
        double R2 = 0.25 * (D * D + E * E) - F;
        if (st != GSL_SUCCESS || !(R2 > 0))
            continue;
        double R = sqrt(R2);
        /* keep the spline's radius when the circle disagrees wildly (points not on an arc) */
        if (R > 0.5 * sec->radius && R < 2 * sec->radius)
            sec->radius = R;
    }
cleanup:
    gsl_multifit_linear_free(ws);
    gsl_matrix_free(X);
    gsl_matrix_free(cov);
    gsl_vector_free(b);
    gsl_vector_free(c);
    return rc;
}

/* Coordinates to sections: consecutive duplicates dropped, spline, checks, segmentation. */
static int from_points(rw_linegeo **out, rw_linegeo_source src_type, const double *x, const double *y, size_t n,
                       const rw_linegeo_options *o, const pt_src *src, rw_pathspline *keep)
{
    *out = NULL;
    RW_CHECK(check_options(o));
    int rc = 0;
    rw_linegeo *g = NULL;
    rw_pathspline sp = {0};
    double *xs = malloc((n ? n : 1) * sizeof *xs), *ys = malloc((n ? n : 1) * sizeof *ys);
    size_t *idx = malloc((n ? n : 1) * sizeof *idx), m = 0;
    size_t *ln = NULL, *cl = NULL;
    double *ts = NULL, *tk = NULL;
    if (!xs || !ys || !idx) {
        rc = RW_ERROR(RW_ENOMEM, "line geometry");
        goto cleanup;
    }
    for (size_t i = 0; i < n; i++) {
        if (m && hypot(x[i] - xs[m - 1], y[i] - ys[m - 1]) < 1e-3)
            continue;
        xs[m] = x[i];
        ys[m] = y[i];
        idx[m++] = i;
    }
    for (size_t i = 1; i < m; i++)
        if (hypot(xs[i] - xs[i - 1], ys[i] - ys[i - 1]) > LG_MAX_GAP) {
            char p1[256];
            describe_point(src, idx[i], p1, sizeof p1);
            rc = RW_ERROR(RW_EINPUT, "%s: %.0f m from the point before, more than %.0f m: a gap in the line (or a "
                                     "stray point)",
                          p1, hypot(xs[i] - xs[i - 1], ys[i] - ys[i - 1]), LG_MAX_GAP);
            goto cleanup;
        }
    if (m < 4) {
        char where[64] = "";
        if (src->feature >= 0)
            snprintf(where, sizeof where, " features[%ld].geometry:", src->feature);
        rc = RW_ERROR(RW_EINPUT, "%s:%s %zu distinct point%s on the line, at least 4 needed", src->name, where, m,
                      m == 1 ? "" : "s");
        goto cleanup;
    }
    rw_pathspline_options po = RW_PATHSPLINE_OPTIONS_INIT;
    po.knot_spacing = o->knot_spacing;
    po.step = o->step;
    rc = rw_pathspline_fit(&sp, xs, ys, m, &po);
    if (rc < 0) {
        rw_error_prefix("%s: ", src->name);
        goto cleanup;
    }
    /* messages name the input points: map the kept points back */
    ln = malloc(m * sizeof *ln);
    cl = malloc(m * sizeof *cl);
    if (!ln || !cl) {
        rc = RW_ERROR(RW_ENOMEM, "line geometry");
        goto cleanup;
    }
    for (size_t i = 0; i < m; i++) {
        ln[i] = src->line ? src->line[idx[i]] : idx[i] + 1;
        cl[i] = src->col ? src->col[idx[i]] : 0;
    }
    pt_src kept = {src->name, ln, cl, src->feature};
    int closed = hypot(xs[m - 1] - xs[0], ys[m - 1] - ys[0]) < 2 * o->knot_spacing + 5.0;
    RW_TRY(check_crossing(&sp, closed, &kept));
    g = geo_alloc(src_type);
    if (!g) {
        rc = RW_ERROR(RW_ENOMEM, "line geometry");
        goto cleanup;
    }
    g->npoints = m;
    g->sigma = sp.sigma;
    g->edf = sp.edf;
    /* the spline's curvature errors are correlated over its bandwidth l = L / edf:
       segment block means over l / 2, nearly independent, whose noise then follows
       from their differences like that of a measured trace (docs/lines.md) */
    double l = sp.length / fmax(sp.edf, 1.0);
    size_t blk = (size_t)fmax(1.0, floor(l / (2 * o->step))), nt = sp.n / blk;
    if (nt < 2) {
        blk = 1;
        nt = sp.n;
    }
    ts = malloc(nt * sizeof *ts);
    tk = malloc(nt * sizeof *tk);
    if (!ts || !tk) {
        rc = RW_ERROR(RW_ENOMEM, "line geometry");
        goto cleanup;
    }
    for (size_t i = 0; i < nt; i++) {
        size_t a = i * blk, b = i + 1 == nt ? sp.n : a + blk;
        double ss = 0, kk = 0;
        for (size_t j = a; j < b; j++) {
            ss += sp.s[j];
            kk += sp.kappa[j];
        }
        ts[i] = i == 0 ? sp.s[0] : (i + 1 == nt ? sp.s[sp.n - 1] : ss / (double)(b - a));
        tk[i] = kk / (double)(b - a);
    }
    double tol = o->tolerance > 0 ? o->tolerance : fmax(5e-4, diff_noise(tk, nt));
    trace_extra ex = {NULL, NULL};
    RW_TRY(recognise(g, ts, tk, nt, o, tol, &ex));
    RW_TRY(circle_radii(g, xs, ys, &sp));
    *out = g;
    g = NULL;
    if (keep) {
        *keep = sp;
        memset(&sp, 0, sizeof sp);
    }
cleanup:
    rw_linegeo_free(g);
    rw_pathspline_free(&sp);
    free(xs); free(ys); free(idx); free(ln); free(cl); free(ts); free(tk);
    return rc;
}

int rw_linegeo_from_xy(rw_linegeo **out, const double *x, const double *y, size_t n, const rw_linegeo_options *opt,
                       const char *name, const size_t *line)
{
    rw_linegeo_options o = opt ? *opt : (rw_linegeo_options)RW_LINEGEO_OPTIONS_INIT;
    pt_src src = {name ? name : "points", line, NULL, -2};
    return from_points(out, RW_LINEGEO_XY, x, y, n, &o, &src, NULL);
}

static int read_xy_csv(rw_linegeo **out, const rw_csv_table *t, const char *path, const rw_linegeo_options *o)
{
    long cx = rw_csv_column(t, "x_m"), cy = rw_csv_column(t, "y_m");
    if (cx < 0 || cy < 0)
        return RW_ERROR(RW_EINPUT, "%s:%zu: a coordinates file needs the columns x_m and y_m", path, t->header_line);
    double *x = malloc(t->nrows * sizeof *x), *y = malloc(t->nrows * sizeof *y);
    int rc = 0;
    if (!x || !y) {
        rc = RW_ERROR(RW_ENOMEM, "line geometry");
        goto cleanup;
    }
    for (size_t i = 0; i < t->nrows; i++) {
        x[i] = rw_csv_at(t, i, (size_t)cx);
        y[i] = rw_csv_at(t, i, (size_t)cy);
        if (!isfinite(x[i]) || !isfinite(y[i])) {
            rc = RW_ERROR(RW_EINPUT, "%s:%zu: x_m and y_m must be finite numbers", path, t->line[i]);
            goto cleanup;
        }
    }
    pt_src src = {path, t->line, NULL, -2};
    rc = from_points(out, RW_LINEGEO_XY, x, y, t->nrows, o, &src, NULL);
cleanup:
    free(x);
    free(y);
    return rc;
}

/* ---- GeoJSON ----------------------------------------------------------------------- */

#define WGS84_A 6378137.0
#define WGS84_F (1.0 / 298.257223563)

/* Meridional and prime-vertical radii of curvature at latitude phi (rad). */
static void wgs84_radii(double phi, double *M, double *N)
{
    double e2 = WGS84_F * (2 - WGS84_F), s = sin(phi), w = 1 - e2 * s * s;
    *M = WGS84_A * (1 - e2) / (w * sqrt(w));
    *N = WGS84_A / sqrt(w);
}

/* eq. LG1: x = N0 cos(phi0) (lon - lon0), y = M0 (lat - lat0) */
void rw_linegeo_project(double lon0, double lat0, double lon, double lat, double *x, double *y)
{
    double M0, N0;
    wgs84_radii(lat0 * DEG, &M0, &N0);
    *x = N0 * cos(lat0 * DEG) * (lon - lon0) * DEG;
    *y = M0 * (lat - lat0) * DEG;
}

typedef struct gj_station {
    const char *name;
    double lon, lat;
    size_t feature;
} gj_station;

typedef struct gj {
    const char *path;
    const rw_jsonread_value *coords;  /* the LineString's coordinates */
    long feature;
    gj_station *st;
    size_t nst;
} gj;

static int gj_fail(const gj *d, const rw_jsonread_value *v, const char *where, const char *what)
{
    return RW_ERROR(RW_EINPUT, "%s:%zu:%zu: %s: %s", d->path, v->line, v->column, where, what);
}

static const char *gj_type(const rw_jsonread_value *v)
{
    const rw_jsonread_value *t = rw_jsonread_get(v, "type");
    return t && t->type == RW_JSONREAD_STRING ? t->string : NULL;
}

/* One geometry (of the Feature owner, number f, or the root geometry owner when
 * f < 0): the line, a station, or an error. */
static int gj_geometry(gj *d, const rw_jsonread_value *owner, long f)
{
    const rw_jsonread_value *geom = f >= 0 ? rw_jsonread_get(owner, "geometry") : owner;
    const rw_jsonread_value *props = f >= 0 ? rw_jsonread_get(owner, "properties") : NULL;
    char where[96];
    if (f >= 0)
        snprintf(where, sizeof where, "features[%ld].geometry", f);
    else
        snprintf(where, sizeof where, "geometry");
    if (!geom || geom->type != RW_JSONREAD_OBJECT)
        return gj_fail(d, geom ? geom : owner, where, "a geometry object with \"type\" and \"coordinates\" is needed");
    const char *type = gj_type(geom);
    if (!type)
        return gj_fail(d, geom, where, "no \"type\"");
    const rw_jsonread_value *c = rw_jsonread_get(geom, "coordinates");
    if (strcmp(type, "LineString") == 0) {
        if (d->coords) {
            char msg[160];
            snprintf(msg, sizeof msg, "a second LineString (features[%ld] is the line); a line is one LineString "
                                      "in running order: join the parts", d->feature);
            return gj_fail(d, geom, where, msg);
        }
        if (!c || c->type != RW_JSONREAD_ARRAY)
            return gj_fail(d, geom, where, "\"coordinates\" must be an array of [lon, lat] positions");
        d->coords = c;
        d->feature = f;
        return 0;
    }
    if (strcmp(type, "Point") == 0 && f >= 0) {
        const rw_jsonread_value *nm = rw_jsonread_get(props, "name");
        if (!c || c->type != RW_JSONREAD_ARRAY || c->n < 2 || c->items[0].type != RW_JSONREAD_NUMBER ||
            c->items[1].type != RW_JSONREAD_NUMBER)
            return gj_fail(d, c ? c : geom, where, "a Point needs \"coordinates\": [lon, lat]");
        if (!nm || nm->type != RW_JSONREAD_STRING || !nm->string[0])
            return gj_fail(d, geom, where, "a station Point needs a \"name\" in its properties");
        double lon = c->items[0].number, lat = c->items[1].number;
        if (fabs(lon) > 180 || fabs(lat) > 90) {
            char msg[128];
            snprintf(msg, sizeof msg, "position (lon %g, lat %g) outside lon -180 .. 180, lat -90 .. 90", lon, lat);
            return gj_fail(d, c, where, msg);
        }
        gj_station *ns = realloc(d->st, (d->nst + 1) * sizeof *ns);
        if (!ns)
            return RW_ERROR(RW_ENOMEM, "GeoJSON");
        d->st = ns;
        d->st[d->nst++] = (gj_station){nm->string, lon, lat, (size_t)f};
        return 0;
    }
    char msg[200];
    snprintf(msg, sizeof msg, "geometry type %.40s is not read here (the line is one LineString in WGS 84 "
                              "lon/lat, stations are Points)", type);
    return gj_fail(d, geom, where, msg);
}

static int gj_walk(gj *d, const rw_jsonread_value *root)
{
    if (root->type != RW_JSONREAD_OBJECT)
        return gj_fail(d, root, "GeoJSON", "the document must be an object with a \"type\"");
    const char *type = gj_type(root);
    if (!type)
        return gj_fail(d, root, "GeoJSON", "no \"type\" (FeatureCollection, Feature or LineString)");
    if (strcmp(type, "FeatureCollection") == 0) {
        const rw_jsonread_value *fs = rw_jsonread_get(root, "features");
        if (!fs || fs->type != RW_JSONREAD_ARRAY)
            return gj_fail(d, root, "features", "a FeatureCollection needs a \"features\" array");
        for (size_t i = 0; i < fs->n; i++) {
            const rw_jsonread_value *ft = &fs->items[i];
            char where[64];
            snprintf(where, sizeof where, "features[%zu]", i);
            if (ft->type != RW_JSONREAD_OBJECT || !gj_type(ft) || strcmp(gj_type(ft), "Feature") != 0)
                return gj_fail(d, ft, where, "each member of \"features\" must be a Feature");
            RW_CHECK(gj_geometry(d, ft, (long)i));
        }
    } else if (strcmp(type, "Feature") == 0) {
        RW_CHECK(gj_geometry(d, root, 0));
    } else {
        RW_CHECK(gj_geometry(d, root, -1));
    }
    if (!d->coords)
        return gj_fail(d, root, "GeoJSON", d->nst ? "only Points, no LineString: the line itself is missing"
                                                  : "no LineString: the line itself is missing");
    return 0;
}

/* Stations snapped to the fitted line: chainage of the nearest point. */
static int snap_stations(rw_linegeo *g, const gj *d, const rw_pathspline *sp, double lon0, double lat0,
                         const rw_linegeo_options *o)
{
    if (!d->nst)
        return 0;
    g->stations = calloc(d->nst, sizeof *g->stations);
    if (!g->stations)
        return RW_ERROR(RW_ENOMEM, "GeoJSON");
    for (size_t q = 0; q < d->nst; q++) {
        double px, py, best = HUGE_VAL, sbest = 0;
        rw_linegeo_project(lon0, lat0, d->st[q].lon, d->st[q].lat, &px, &py);
        for (size_t i = 0; i + 1 < sp->n; i++) {
            double ex = sp->x[i + 1] - sp->x[i], ey = sp->y[i + 1] - sp->y[i], l2 = ex * ex + ey * ey;
            double u = l2 > 0 ? ((px - sp->x[i]) * ex + (py - sp->y[i]) * ey) / l2 : 0;
            u = u < 0 ? 0 : (u > 1 ? 1 : u);
            double dd = hypot(sp->x[i] + u * ex - px, sp->y[i] + u * ey - py);
            if (dd < best) {
                best = dd;
                sbest = sp->s[i] + u * (sp->s[i + 1] - sp->s[i]);
            }
        }
        if (best > o->station_offset)
            return RW_ERROR(RW_EINPUT, "%s: features[%zu]: station '%s' lies %.1f m from the line, at most "
                                       "station_offset = %g m",
                            d->path, d->st[q].feature, d->st[q].name, best, o->station_offset);
        /* insertion by chainage */
        size_t k = g->nstations;
        while (k > 0 && g->stations[k - 1].position > sbest) {
            g->stations[k] = g->stations[k - 1];
            k--;
        }
        g->stations[k] = (rw_line_station){strdup(d->st[q].name), sbest, 20.0};
        g->nstations++;
        if (!g->stations[k].name)
            return RW_ERROR(RW_ENOMEM, "GeoJSON");
    }
    for (size_t k = 1; k < g->nstations; k++)
        if (g->stations[k].position - g->stations[k - 1].position < 1.0)
            return RW_ERROR(RW_EINPUT, "%s: stations '%s' and '%s' snap to the same place (%.1f m)", d->path,
                            g->stations[k - 1].name, g->stations[k].name, g->stations[k].position);
    return 0;
}

static int read_geojson(rw_linegeo **out, const char *path, const rw_linegeo_options *o)
{
    *out = NULL;
    rw_jsonread_value root;
    RW_CHECK(rw_jsonread_file(&root, path));
    gj d = {.path = path, .feature = -1};
    rw_linegeo *g = NULL;
    rw_pathspline sp = {0};
    double *x = NULL, *y = NULL;
    size_t *ln = NULL, *cl = NULL;
    int rc = 0;
    RW_TRY(gj_walk(&d, &root));
    size_t n = d.coords->n;
    x = malloc((n ? n : 1) * sizeof *x);
    y = malloc((n ? n : 1) * sizeof *y);
    ln = malloc((n ? n : 1) * sizeof *ln);
    cl = malloc((n ? n : 1) * sizeof *cl);
    if (!x || !y || !ln || !cl) {
        rc = RW_ERROR(RW_ENOMEM, "GeoJSON");
        goto cleanup;
    }
    double lon0 = 0, lat0 = 0, lonmin = HUGE_VAL, lonmax = -HUGE_VAL, latmin = HUGE_VAL, latmax = -HUGE_VAL;
    char where[96];
    for (size_t i = 0; i < n; i++) {
        const rw_jsonread_value *c = &d.coords->items[i];
        if (d.feature >= 0)
            snprintf(where, sizeof where, "features[%ld].geometry.coordinates[%zu]", d.feature, i);
        else
            snprintf(where, sizeof where, "coordinates[%zu]", i);
        if (c->type != RW_JSONREAD_ARRAY || c->n < 2 || c->n > 3 || c->items[0].type != RW_JSONREAD_NUMBER ||
            c->items[1].type != RW_JSONREAD_NUMBER || (c->n == 3 && c->items[2].type != RW_JSONREAD_NUMBER)) {
            rc = gj_fail(&d, c, where, "a position is [lon, lat] or [lon, lat, height] in numbers");
            goto cleanup;
        }
        x[i] = c->items[0].number;
        y[i] = c->items[1].number;
        if (fabs(x[i]) > 180 || fabs(y[i]) > 90) {
            char msg[256];
            snprintf(msg, sizeof msg, "position (lon %g, lat %g) outside lon -180 .. 180, lat -90 .. 90%s", x[i], y[i],
                     fabs(y[i]) <= 180 && fabs(x[i]) <= 90 ? " (lat and lon swapped? GeoJSON is [lon, lat])" : "");
            rc = gj_fail(&d, c, where, msg);
            goto cleanup;
        }
        ln[i] = c->line;
        cl[i] = c->column;
        lon0 += x[i] / (double)n;
        lat0 += y[i] / (double)n;
        lonmin = fmin(lonmin, x[i]); lonmax = fmax(lonmax, x[i]);
        latmin = fmin(latmin, y[i]); latmax = fmax(latmax, y[i]);
    }
    if (n && (lonmax - lonmin > 2 || latmax - latmin > 2 || fabs(lat0) > 85)) {
        rc = gj_fail(&d, d.coords, "coordinates", "the line spans more than 2 degrees or lies beyond 85 degrees "
                                                   "latitude: the local projection is not accurate there");
        goto cleanup;
    }
    /* projection and its scale error over the line (eq. LG1) */
    double M0, N0, err = 0;
    wgs84_radii(lat0 * DEG, &M0, &N0);
    for (size_t i = 0; i < n; i++) {
        double M, N;
        wgs84_radii(y[i] * DEG, &M, &N);
        err = fmax(err, fmax(fabs(N0 * cos(lat0 * DEG) / (N * cos(y[i] * DEG)) - 1), fabs(M0 / M - 1)));
        double lon = x[i], lat = y[i];
        rw_linegeo_project(lon0, lat0, lon, lat, &x[i], &y[i]);
    }
    pt_src src = {path, ln, cl, d.feature};
    RW_TRY(from_points(&g, RW_LINEGEO_GEOJSON, x, y, n, o, &src, &sp));
    g->projection_error = err;
    RW_TRY(snap_stations(g, &d, &sp, lon0, lat0, o));
    *out = g;
    g = NULL;
cleanup:
    rw_linegeo_free(g);
    rw_pathspline_free(&sp);
    rw_jsonread_free(&root);
    free(d.st);
    free(x); free(y); free(ln); free(cl);
    return rc;
}

/* ---- entry ------------------------------------------------------------------------- */

static int ends_with(const char *s, const char *suffix)
{
    size_t a = strlen(s), b = strlen(suffix);
    return a >= b && strcasecmp(s + a - b, suffix) == 0;
}

int rw_linegeo_read(rw_linegeo **out, const char *path, const rw_linegeo_options *opt)
{
    *out = NULL;
    rw_linegeo_options o = opt ? *opt : (rw_linegeo_options)RW_LINEGEO_OPTIONS_INIT;
    if (ends_with(path, ".geojson") || ends_with(path, ".json"))
        return read_geojson(out, path, &o);
    rw_csv_table t;
    RW_CHECK(rw_csv_read_flags(path, 2, RW_CSV_EMPTY_NAN | RW_CSV_INF, &t));
    int rc;
    if (!t.names)
        rc = RW_ERROR(RW_EINPUT, "%s: no header line; name the columns: chainage_m, curvature_1pm or radius_m "
                                 "[, cant_mm, gauge_mm, speed_limit_kmh], or x_m, y_m",
                      path);
    else if (rw_csv_column(&t, "chainage_m") >= 0)
        rc = read_curvature_csv(out, &t, path, &o);
    else if (rw_csv_column(&t, "x_m") >= 0)
        rc = read_xy_csv(out, &t, path, &o);
    else
        rc = RW_ERROR(RW_EINPUT, "%s:%zu: neither a chainage_m (curvature) nor an x_m, y_m (coordinates) column",
                      path, t.header_line);
    rw_csv_free(&t);
    return rc;
}
