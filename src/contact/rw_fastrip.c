/* railwear — FaStrip on the contact-ellipse grid (Sichani, Enblom, Berg 2016).
 * Conventions and grid: fastsim.h; the model and its equations S1-S6: fastrip.h.
 *
 * FASTSIM (one flexibility, FR-1 and FR-2 of fastrip.h, elliptic bound) runs first on the
 * whole patch; each strip then takes the strip-theory traction over its adhesion zone (S4) and
 * the bound, in FASTSIM's direction, over its slip zone (S5), and the patch sums
 * are corrected by the changes.  The strip pass has no recursion along x: it runs
 * two cells at a time with SSE2 (one square root per cell), the adhesion zone four at a
 * time where the processor has AVX (the same operations and sums, so the same bits), and
 * S2-S3 two strips at a time.  Its cost is its square roots and divisions: they are
 * packed in pairs and issued early where their latency would stall the strip (the exact
 * cell of adhesion_zone, strip_block).  Against FASTSIM's: tools/bench/bench_fastrip.c,
 * docs/performance.md. */
#include "railwear/fastrip.h"

#include <math.h>
#include <stdbool.h>

#include "railwear/error.h"
#include "railwear/kalker.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#define RW_FASTRIP_SSE2 1
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define RW_FASTRIP_AVX 1 /* the adhesion zone four cells at a time where the processor has AVX */
#endif
#endif

/* Constants of one solve: S1 creepages, the traction scale, the slip-speed scale. */
typedef struct strip_coef {
    double xi, eta, phi;  /* xi', eta', phi' (S1) */
    double a, nu, g0;     /* semi-axis a, Poisson ratio, mu p0 / a */
    double sx, sy;        /* S5: X and eta' to creepage, pi^2 mu p0 / (2 (1 - nu) G Cii) */
    double V, mu;
} strip_coef;

/* One strip: slip length d (S2), traction factors kappa, lambda, lambda' (S3). */
typedef struct strip_adh {
    double d, kx, ly, lyp, vs; /* vs: slip speed per unit sqrt((x-d)^2 - c^2) (S5) */
} strip_adh;

/* The bound ellipse of a solve: sqrt(aj^2 - x^2) = ka pn at the cell centres (pn of
 * fastsim.h is elliptic), and the integrals of sqrt(1 - u^2) over cells of a strip in
 * units of a_j (memo_i, memo_q: cell i in slot i % MEMO, the same for every strip; the
 * exact cells lie within 7 of the trailing edge, adhesion_zone). */
#define MEMO 8
typedef struct unit_tables {
    double ka;
    int avx; /* the processor has AVX (adh_pairs), asked once per solve */
    int nx, memo_i[MEMO];
    double memo_q[MEMO];
} unit_tables;

static int check_input(const rw_fastsim_input *in)
{
    bool ok = in->a > 0.0 && in->b > 0.0 && in->G > 0.0 && in->V > 0.0 && in->N >= 0.0 &&
              in->mu >= 0.0 && isfinite(in->a) && isfinite(in->b) && isfinite(in->G) &&
              isfinite(in->V) && isfinite(in->N) && isfinite(in->mu);
    if (!ok)
        return RW_ERROR(RW_EINPUT, "FaStrip: need a, b, G, V > 0 and N, mu >= 0 (a %g, b %g, G %g, "
                                   "V %g, N %g, mu %g)", in->a, in->b, in->G, in->V, in->N, in->mu);
    if (!isfinite(in->xi) || !isfinite(in->eta) || !isfinite(in->phi))
        return RW_ERROR(RW_EINPUT, "FaStrip: creepages must be finite (xi %g, eta %g, phi %g)", in->xi,
                        in->eta, in->phi);
    return 0;
}

/* C11, C22, C23: given, else Kalker's table for (a/b, nu); C[3] the C23 of the sliding spin
 * flexibility (FR-1, fastrip.h): the table's at nu = 0, a given C23 times the table's
 * C23(a/b, 0) / C23(a/b, nu). */
static int coefficients(const rw_fastsim_input *in, double C[4])
{
    const double ab = in->a / in->b;
    rw_kalker_cij k = { in->C11, in->C22, in->C23, 0.0 }, t, t0;
    RW_CHECK(rw_kalker_coefficients(&t, ab, in->nu));
    RW_CHECK(rw_kalker_coefficients(&t0, ab, 0.0));
    if (!(k.C11 > 0.0 && k.C22 > 0.0 && k.C23 > 0.0)) {
        k = t;
        C[3] = t0.C23;
    } else {
        C[3] = k.C23 * t0.C23 / t.C23;
    }
    C[0] = k.C11;
    C[1] = k.C22;
    C[2] = k.C23;
    return 0;
}

/* FR-1, FR-2 (fastrip.h): the one flexibility of the FASTSIM pass, L1, L2 and the sliding
 * spin flexibility L3s (fastsim.h's flexibilities with C[3]) weighted by Kalker's linear
 * forces (kalker.h), clamped to [min, max] of the three where the lateral forces of eta and
 * phi cancel; as FASTSIM's weighted L it is L1 for zero creepage. */
static double pass_flexibility(const rw_fastsim_input *in, const double C[4])
{
    double L[3];
    rw_fastsim_flexibilities(L, in->a, in->b, in->G, C[0], C[1], C[3]); /* L[2] = L3s, FR-1 */
    const rw_kalker_cij k = { C[0], C[1], C[2], 0.0 };
    rw_kalker_linear le, lp; /* the lateral force of eta alone and of phi alone */
    rw_kalker_linear_of(&le, &k, in->a, in->b, in->G, in->eta, 0.0);
    rw_kalker_linear_of(&lp, &k, in->a, in->b, in->G, 0.0, in->phi);
    const double fx = le.kx * in->xi;
    const double lo = fmin(L[0], fmin(L[1], L[2])), hi = fmax(L[0], fmax(L[1], L[2]));
    const double num = hypot(fx * L[0], le.Fy * L[1] + lp.Fy * L[2]), den = hypot(fx, le.Fy + lp.Fy); /* FR-2 */
    if (!(num > 0.0))
        return L[0];
    const double Lp = num < hi * den ? num / den : hi;
    return Lp > lo ? Lp : lo;
}

/* arcsin u = pi/2 - sqrt(1 - u) sum a_i u^i for 0 <= u <= 1, |error| <= 2e-8 (Abramowitz &
 * Stegun 4.4.46). */
static const double asin_coef[8] = { 1.5707963050, -0.2145988016, 0.0889789874, -0.0501743046,
                                     0.0308918810, -0.0170881256, 0.0066700901, -0.0012624911 };

#ifdef RW_FASTRIP_SSE2
/* The primitive of sqrt(1 - u^2) from u = -1 (u clamped to [-1, 1]) in both lanes. */
static __m128d semi_area_pd(__m128d u)
{
    const __m128d one = _mm_set1_pd(1.0), sign = _mm_set1_pd(-0.0), au = _mm_andnot_pd(sign, u);
    __m128d p = _mm_set1_pd(asin_coef[7]);
    for (int i = 6; i >= 0; i--)
        p = _mm_add_pd(_mm_mul_pd(p, au), _mm_set1_pd(asin_coef[i]));
    const __m128d ap = _mm_sub_pd(_mm_set1_pd(0.5 * M_PI), _mm_mul_pd(_mm_sqrt_pd(_mm_sub_pd(one, au)), p));
    const __m128d as = _mm_xor_pd(ap, _mm_and_pd(_mm_cmplt_pd(u, _mm_setzero_pd()), sign));
    const __m128d w = _mm_mul_pd(u, _mm_sqrt_pd(_mm_sub_pd(one, _mm_mul_pd(u, u))));
    const __m128d r = _mm_add_pd(_mm_mul_pd(_mm_set1_pd(0.5), _mm_add_pd(w, as)), _mm_set1_pd(0.25 * M_PI));
    const __m128d hi = _mm_cmpge_pd(u, one), lo = _mm_cmple_pd(u, _mm_sub_pd(_mm_setzero_pd(), one));
    return _mm_andnot_pd(lo, _mm_or_pd(_mm_and_pd(hi, _mm_set1_pd(0.5 * M_PI)), _mm_andnot_pd(hi, r)));
}
#else
/* arcsin u for 0 <= u <= 1. */
static double asin_pos(double u)
{
    double p = asin_coef[7];
    for (int i = 6; i >= 0; i--)
        p = p * u + asin_coef[i];
    return 0.5 * M_PI - sqrt(1.0 - u) * p;
}

/* Primitive of sqrt(1 - u^2) from u = -1, u clamped to [-1, 1]. */
static double semi_area(double u)
{
    if (u >= 1.0)
        return 0.5 * M_PI;
    if (u <= -1.0)
        return 0.0;
    const double as = u >= 0.0 ? asin_pos(u) : -asin_pos(-u);
    return 0.5 * (u * sqrt(1.0 - u * u) + as) + 0.25 * M_PI;
}
#endif

/* semi_area(u1) - semi_area(u0). */
static double semi_area_step(double u1, double u0)
{
#ifdef RW_FASTRIP_SSE2
    double r[2];
    _mm_storeu_pd(r, semi_area_pd(_mm_set_pd(u0, u1)));
    return r[0] - r[1];
#else
    return semi_area(u1) - semi_area(u0);
#endif
}

/* Integral of sqrt(1 - u^2) over cell i of a strip, u from 1 - 2(i+1)/nx to 1 - 2i/nx;
 * memoised, as other strips ask for the same cell. */
static double unit_average(unit_tables *u, int i)
{
    const int m = i % MEMO;
    if (i != u->memo_i[m]) {
        u->memo_i[m] = i;
        u->memo_q[m] = semi_area_step(1.0 - 2.0 * i / u->nx, 1.0 - 2.0 * (i + 1) / u->nx);
    }
    return u->memo_q[m];
}

/* ka = a / p0 with p0 the peak of the sampled pressure: pn = p0 sqrt(1 - x^2/a^2 - y^2/b^2). */
static double bound_scale(const rw_fastsim_ws *ws, double a)
{
    const int j = ws->ny / 2, i = ws->nx / 2;
    const double yh = ws->yhat[j], xh = ws->ahat[j] * (1.0 - (2.0 * i + 1.0) / ws->nx);
    return a * sqrt(1.0 - xh * xh - yh * yh) / ws->pn[(size_t)j * ws->nx + i];
}

/* One strip's arrays (fastsim.h layout) and its geometry. */
typedef struct strip_view {
    double *px, *py, *sx, *sy;
    unsigned char *st;
    const double *pn;
    double aj, dx;
} strip_view;

/* Changes of a strip's sums: Fx, Fy, sum x py (for Mz), cells turned stick; and
 * the strip's friction power per unit width and max |p_t|^2. */
typedef struct strip_delta {
    double fx, fy, mz, pw, pt2;
    int stick;
} strip_delta;

static strip_view strip_arrays(rw_fastsim_ws *ws, int j)
{
    const size_t b = (size_t)j * (size_t)ws->nx;
    strip_view v = { ws->px + b, ws->py + b, ws->sx + b, ws->sy + b, ws->stick + b, ws->pn + b,
                     ws->ha[j], ws->dx[j] };
    return v;
}

/* S4 in cell i: traction from sqrt(aj^2 - x^2) = Sa, sqrt(c^2 - (x-d)^2) = Sc, capped at the
 * bound (spin beyond the strip theory's range); stick. */
static inline void adh_cell(const strip_view *v, int i, double Sa, double Sc, const strip_adh *s,
                            const strip_coef *k, strip_delta *z)
{
    const double x = v->aj - (i + 0.5) * v->dx, g = k->mu * v->pn[i];
    double qx = k->g0 * s->kx * (Sa - Sc), qy = k->g0 * (s->ly * Sa - s->lyp * Sc);
    double q2 = qx * qx + qy * qy;
    if (q2 > g * g) {
        const double r = g / sqrt(q2);
        qx *= r;
        qy *= r;
        q2 = g * g;
    }
    z->pt2 = q2 > z->pt2 ? q2 : z->pt2;
    z->fx += qx - v->px[i];
    z->fy += qy - v->py[i];
    z->mz += x * (qy - v->py[i]);
    z->stick += 1 - v->st[i];
    v->px[i] = qx;
    v->py[i] = qy;
    v->sx[i] = v->sy[i] = 0.0;
    v->st[i] = 1;
}

/* S5 in cell i: on the bound in FASTSIM's direction (FASTSIM's slip cells are on it),
 * slip speed sp antiparallel to the traction. */
static inline void slip_cell(const strip_view *v, int i, double sp, double mu, strip_delta *z)
{
    const double g = mu * v->pn[i], px = v->px[i], py = v->py[i];
    double qx = px, qy = py;
    if (v->st[i]) { /* FASTSIM stick cell: up to the bound */
        const double q2 = px * px + py * py;
        if (!(q2 > 0.0))
            return;
        const double r = g / sqrt(q2), x = v->aj - (i + 0.5) * v->dx;
        qx *= r;
        qy *= r;
        z->fx += qx - px;
        z->fy += qy - py;
        z->mz += x * (qy - py);
        z->stick--;
    }
    const double ig = g > 0.0 ? sp / g : 0.0;
    z->pw += g * sp;
    z->pt2 = g * g > z->pt2 ? g * g : z->pt2;
    v->px[i] = qx;
    v->py[i] = qy;
    v->sx[i] = -ig * qx;
    v->sy[i] = -ig * qy;
    v->st[i] = 0;
}

#ifdef RW_FASTRIP_SSE2
static double hsum(__m128d a)
{
    return _mm_cvtsd_f64(_mm_add_sd(a, _mm_unpackhi_pd(a, a)));
}

static double hmax(__m128d a)
{
    return _mm_cvtsd_f64(_mm_max_sd(a, _mm_unpackhi_pd(a, a)));
}

/* The lanes of (qx, qy) in `over` scaled to |q| = g, q2 = g^2 there (as adh_cell). */
static void cap_pair(__m128d over, __m128d g, __m128d g2, __m128d *qx, __m128d *qy, __m128d *q2)
{
    const __m128d r = _mm_div_pd(g, _mm_sqrt_pd(*q2)), one = _mm_set1_pd(1.0);
    const __m128d rr = _mm_or_pd(_mm_and_pd(over, r), _mm_andnot_pd(over, one));
    *qx = _mm_mul_pd(*qx, rr);
    *qy = _mm_mul_pd(*qy, rr);
    *q2 = _mm_or_pd(_mm_and_pd(over, g2), _mm_andnot_pd(over, *q2));
}

/* S4 of adh_cell in the lanes of vectors of either width (the operators act lane by lane, as
 * the intrinsics): pressures pn, t = x - d -> traction qx, qy, its q2 = |q|^2 and the
 * bound's g2; sqrt0 is the lanes' square root of max(., 0). */
#define ADH_LANES(sqrt0, ka, c2, gx, gy, gyp, mu, pn, t, qx, qy, q2, g, g2) \
    do {                                                                   \
        const __typeof__(pn) Sa_ = (ka) * (pn), Sc_ = sqrt0((c2) - (t) * (t)); \
        qx = (gx) * (Sa_ - Sc_);                                           \
        qy = (gy) * Sa_ - (gyp) * Sc_;                                     \
        g = (mu) * (pn);                                                   \
        g2 = g * g;                                                        \
        q2 = qx * qx + qy * qy;                                            \
    } while (0)

static inline __m128d sqrt0_2(__m128d a)
{
    return _mm_sqrt_pd(_mm_max_pd(a, _mm_setzero_pd()));
}

/* S4's constants of a strip (adh_cell) and the state of a run over its cells: the next
 * cell i, its centre x (and the next's), the sums of the changes by alternate cells. */
typedef struct adh_par {
    double ka, d, c2, gx, gy, gyp, mu, step;
} adh_par;

typedef struct adh_run {
    __m128d x, fx, fy, mz, pt2;
    int i, stick;
} adh_run;

#ifdef RW_FASTRIP_AVX
__attribute__((target("avx"))) static inline __m256d sqrt0_4(__m256d a)
{
    return _mm256_sqrt_pd(_mm256_max_pd(a, _mm256_setzero_pd()));
}

/* The pairs of adh_pairs two at a time (cells i .. i+3), every lane and every sum as there. */
__attribute__((target("avx"))) static void adh_quads(const strip_view *v, int i1, const adh_par *p,
                                                     adh_run *r)
{
    double *restrict px = v->px, *restrict py = v->py, *restrict sx = v->sx, *restrict sy = v->sy;
    const double *restrict pnv = v->pn;
    unsigned char *restrict st = v->st;
    const __m256d ka = _mm256_set1_pd(p->ka), d = _mm256_set1_pd(p->d), c2 = _mm256_set1_pd(p->c2);
    const __m256d gx = _mm256_set1_pd(p->gx), gy = _mm256_set1_pd(p->gy), gyp = _mm256_set1_pd(p->gyp);
    const __m256d mu = _mm256_set1_pd(p->mu), zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
    const __m128d step = _mm_set1_pd(p->step);
    __m128d x = r->x, fx = r->fx, fy = r->fy, mz = r->mz;
    __m256d pt2 = _mm256_insertf128_pd(_mm256_castpd128_pd256(r->pt2), r->pt2, 1);
    int i = r->i, stick = r->stick;
    for (; i + 4 <= i1; i += 4) {
        const __m128d xb = _mm_sub_pd(x, step);
        const __m256d xv = _mm256_insertf128_pd(_mm256_castpd128_pd256(x), xb, 1);
        x = _mm_sub_pd(xb, step);
        const __m256d pn = _mm256_loadu_pd(pnv + i);
        __m256d qx, qy, q2, g, g2;
        ADH_LANES(sqrt0_4, ka, c2, gx, gy, gyp, mu, pn, xv - d, qx, qy, q2, g, g2);
        const __m256d over = _mm256_cmp_pd(q2, g2, _CMP_GT_OS);
        if (_mm256_movemask_pd(over)) { /* as cap_pair */
            const __m256d rr = _mm256_blendv_pd(one, _mm256_div_pd(g, _mm256_sqrt_pd(q2)), over);
            qx = _mm256_mul_pd(qx, rr);
            qy = _mm256_mul_pd(qy, rr);
            q2 = _mm256_blendv_pd(q2, g2, over);
        }
        const __m256d ddx = _mm256_sub_pd(qx, _mm256_loadu_pd(px + i));
        const __m256d ddy = _mm256_sub_pd(qy, _mm256_loadu_pd(py + i)), dmz = _mm256_mul_pd(xv, ddy);
        fx = _mm_add_pd(_mm_add_pd(fx, _mm256_castpd256_pd128(ddx)), _mm256_extractf128_pd(ddx, 1));
        fy = _mm_add_pd(_mm_add_pd(fy, _mm256_castpd256_pd128(ddy)), _mm256_extractf128_pd(ddy, 1));
        mz = _mm_add_pd(_mm_add_pd(mz, _mm256_castpd256_pd128(dmz)), _mm256_extractf128_pd(dmz, 1));
        pt2 = _mm256_max_pd(pt2, q2);
        stick += 4 - st[i] - st[i + 1] - st[i + 2] - st[i + 3];
        _mm256_storeu_pd(px + i, qx);
        _mm256_storeu_pd(py + i, qy);
        _mm256_storeu_pd(sx + i, zero);
        _mm256_storeu_pd(sy + i, zero);
        st[i] = st[i + 1] = st[i + 2] = st[i + 3] = 1;
    }
    r->x = x;
    r->fx = fx;
    r->fy = fy;
    r->mz = mz;
    r->pt2 = _mm_max_pd(_mm256_castpd256_pd128(pt2), _mm256_extractf128_pd(pt2, 1));
    r->i = i;
    r->stick = stick;
}
#endif

/* adh_cell on cells i0, i0+1, ... two at a time up to i1 (exclusive); returns the next cell. */
static int adh_pairs(const strip_view *v, int i0, int i1, const strip_adh *s, const strip_coef *k,
                     const unit_tables *u, strip_delta *z)
{
    const double c = v->aj - s->d, h = v->dx, x0 = v->aj - (i0 + 0.5) * h;
    const adh_par p = { u->ka, s->d, c * c, k->g0 * s->kx, k->g0 * s->ly, k->g0 * s->lyp, k->mu, 2.0 * h };
    const __m128d zero = _mm_setzero_pd();
    adh_run r = { _mm_set_pd(x0 - h, x0), zero, zero, zero, zero, i0, 0 };
#ifdef RW_FASTRIP_AVX
    if (i1 - i0 >= 4 && u->avx)
        adh_quads(v, i1, &p, &r);
#endif
    const __m128d ka = _mm_set1_pd(p.ka), d = _mm_set1_pd(p.d), c2 = _mm_set1_pd(p.c2);
    const __m128d gx = _mm_set1_pd(p.gx), gy = _mm_set1_pd(p.gy), gyp = _mm_set1_pd(p.gyp);
    const __m128d mu = _mm_set1_pd(p.mu), step = _mm_set1_pd(p.step);
    /* the arrays do not overlap: stores to st (char) need not reload the others */
    double *restrict px = v->px, *restrict py = v->py, *restrict sx = v->sx, *restrict sy = v->sy;
    const double *restrict pnv = v->pn;
    unsigned char *restrict st = v->st;
    __m128d x = r.x, fx = r.fx, fy = r.fy, mz = r.mz, pt2 = r.pt2;
    int i = r.i, stick = r.stick;
    for (; i + 2 <= i1; i += 2, x = _mm_sub_pd(x, step)) {
        const __m128d pn = _mm_loadu_pd(pnv + i);
        __m128d qx, qy, q2, g, g2;
        ADH_LANES(sqrt0_2, ka, c2, gx, gy, gyp, mu, pn, x - d, qx, qy, q2, g, g2);
        const __m128d over = _mm_cmpgt_pd(q2, g2);
        if (_mm_movemask_pd(over))
            cap_pair(over, g, g2, &qx, &qy, &q2);
        const __m128d ox = _mm_loadu_pd(px + i), oy = _mm_loadu_pd(py + i);
        fx = _mm_add_pd(fx, _mm_sub_pd(qx, ox));
        fy = _mm_add_pd(fy, _mm_sub_pd(qy, oy));
        mz = _mm_add_pd(mz, _mm_mul_pd(x, _mm_sub_pd(qy, oy)));
        pt2 = _mm_max_pd(pt2, q2);
        stick += 2 - st[i] - st[i + 1];
        _mm_storeu_pd(px + i, qx);
        _mm_storeu_pd(py + i, qy);
        _mm_storeu_pd(sx + i, zero);
        _mm_storeu_pd(sy + i, zero);
        st[i] = st[i + 1] = 1;
    }
    z->stick += stick;
    z->fx += hsum(fx);
    z->fy += hsum(fy);
    z->mz += hsum(mz);
    const double m = hmax(pt2);
    z->pt2 = m > z->pt2 ? m : z->pt2;
    return i;
}

/* slip_cell on cells i, i+1 with slip speeds sp where one is a FASTSIM stick cell, the
 * square roots and divisions of both at once, the sums in slip_cell's order; false
 * (nothing done) when slip_cell would leave a stick cell (p_t = 0) or a cell has p_n = 0. */
static bool slip_pair_stick(const strip_view *v, int i, __m128d sp, double mu_s, strip_delta *z)
{
    const __m128d zero = _mm_setzero_pd(), neg = _mm_set1_pd(-0.0);
    const __m128d st = _mm_cmpgt_pd(_mm_set_pd(v->st[i + 1], v->st[i]), zero);
    const __m128d g = _mm_mul_pd(_mm_set1_pd(mu_s), _mm_loadu_pd(v->pn + i));
    const __m128d px = _mm_loadu_pd(v->px + i), py = _mm_loadu_pd(v->py + i);
    const __m128d q2 = _mm_add_pd(_mm_mul_pd(px, px), _mm_mul_pd(py, py));
    const int ok = _mm_movemask_pd(_mm_cmpgt_pd(g, zero)) &
                   (_mm_movemask_pd(_mm_cmpgt_pd(q2, zero)) | ~_mm_movemask_pd(st));
    if (ok != 3)
        return false;
    const __m128d r = _mm_div_pd(g, _mm_sqrt_pd(q2)), ig = _mm_div_pd(sp, g);
    const __m128d qx = _mm_or_pd(_mm_and_pd(st, _mm_mul_pd(px, r)), _mm_andnot_pd(st, px));
    const __m128d qy = _mm_or_pd(_mm_and_pd(st, _mm_mul_pd(py, r)), _mm_andnot_pd(st, py));
    const __m128d x = _mm_sub_pd(_mm_set1_pd(v->aj), _mm_mul_pd(_mm_set_pd(i + 1.5, i + 0.5), _mm_set1_pd(v->dx)));
    const __m128d nig = _mm_xor_pd(neg, ig);
    const __m128d ddx = _mm_sub_pd(qx, px), ddy = _mm_sub_pd(qy, py), dmz = _mm_mul_pd(x, ddy);
    const __m128d pw = _mm_mul_pd(g, sp), g2 = _mm_mul_pd(g, g);
    for (int l = 0; l < 2; l++) { /* lane l in the low half */
        if (v->st[i + l]) {
            z->fx += _mm_cvtsd_f64(l ? _mm_unpackhi_pd(ddx, ddx) : ddx);
            z->fy += _mm_cvtsd_f64(l ? _mm_unpackhi_pd(ddy, ddy) : ddy);
            z->mz += _mm_cvtsd_f64(l ? _mm_unpackhi_pd(dmz, dmz) : dmz);
            z->stick--;
        }
        const double gl = _mm_cvtsd_f64(l ? _mm_unpackhi_pd(g2, g2) : g2);
        z->pw += _mm_cvtsd_f64(l ? _mm_unpackhi_pd(pw, pw) : pw);
        z->pt2 = gl > z->pt2 ? gl : z->pt2;
    }
    _mm_storeu_pd(v->px + i, qx);
    _mm_storeu_pd(v->py + i, qy);
    _mm_storeu_pd(v->sx + i, _mm_mul_pd(nig, qx));
    _mm_storeu_pd(v->sy + i, _mm_mul_pd(nig, qy));
    v->st[i] = v->st[i + 1] = 0;
    return true;
}

/* slip_cell on cells i0 .. i1-1, pairs of FASTSIM slip cells two at a time; returns the next cell. */
static int slip_pairs(const strip_view *v, int i0, int i1, const strip_adh *s, double mu_s,
                      strip_delta *zs)
{
    strip_delta zl = *zs, *z = &zl; /* a local: the stores to st cannot reach it */
    const double h = v->dx, x0 = v->aj - (i0 + 0.5) * h, c = s->d < v->aj ? v->aj - s->d : 0.0;
    const __m128d d = _mm_set1_pd(s->d), c2 = _mm_set1_pd(c * c), vs = _mm_set1_pd(s->vs);
    const __m128d mu = _mm_set1_pd(mu_s), zero = _mm_setzero_pd(), step = _mm_set1_pd(2.0 * h);
    __m128d x = _mm_set_pd(x0 - h, x0), pw = zero, pt2 = zero;
    int i = i0;
    for (; i + 2 <= i1; i += 2, x = _mm_sub_pd(x, step)) {
        const __m128d t = _mm_sub_pd(x, d);
        const __m128d w = _mm_max_pd(_mm_sub_pd(_mm_mul_pd(t, t), c2), zero);
        const __m128d sp = _mm_mul_pd(vs, _mm_sqrt_pd(w));
        if ((v->st[i] | v->st[i + 1]) && slip_pair_stick(v, i, sp, mu_s, z))
            continue;
        if (v->st[i] | v->st[i + 1]) { /* a stick cell slip_cell leaves, or p_n = 0 */
            double spv[2];
            _mm_storeu_pd(spv, sp);
            slip_cell(v, i, spv[0], mu_s, z);
            slip_cell(v, i + 1, spv[1], mu_s, z);
            continue;
        }
        const __m128d g = _mm_mul_pd(mu, _mm_loadu_pd(v->pn + i)), ig = _mm_div_pd(sp, g);
        pw = _mm_add_pd(pw, _mm_mul_pd(g, sp));
        pt2 = _mm_max_pd(pt2, _mm_mul_pd(g, g));
        _mm_storeu_pd(v->sx + i, _mm_sub_pd(zero, _mm_mul_pd(ig, _mm_loadu_pd(v->px + i))));
        _mm_storeu_pd(v->sy + i, _mm_sub_pd(zero, _mm_mul_pd(ig, _mm_loadu_pd(v->py + i))));
    }
    const double m = hmax(pt2);
    z->pw += hsum(pw);
    z->pt2 = m > z->pt2 ? m : z->pt2;
    *zs = zl;
    return i;
}

#endif

/* S4 over the adhesion zone, cells 0 .. na-1.  Near the linear limit (d < 3 dx) the last
 * cell takes exact averages: there sqrt(aj^2 - x^2) - sqrt(c^2 - (x-d)^2) behaves as
 * d sqrt((aj - x)/(aj + x)), singular at the trailing edge. */
static void adhesion_zone(const strip_view *v, int na, const strip_adh *s, const strip_coef *k,
                          unit_tables *u, strip_delta *z)
{
    const double aj = v->aj, dx = v->dx, c = aj - s->d;
    const int ex0 = s->d < 3.0 * dx ? na - 1 : na;
    double Sa_e = 0.0, Sc_e = 0.0; /* the exact cell's, first: its latency overlaps the rest */
    if (ex0 < na) {
        const double e1 = aj - ex0 * dx - s->d, e0 = e1 - dx;
        Sa_e = aj * aj * unit_average(u, ex0) / dx;
        Sc_e = c * c * semi_area_step(e1 / c, e0 / c) / dx;
    }
    int i = 0;
#ifdef RW_FASTRIP_SSE2
    i = adh_pairs(v, 0, ex0, s, k, u, z);
#endif
    for (; i < ex0; i++) {
        const double t = aj - (i + 0.5) * dx - s->d, w = c * c - t * t;
        adh_cell(v, i, u->ka * v->pn[i], w > 0.0 ? sqrt(w) : 0.0, s, k, z);
    }
    if (i < na)
        adh_cell(v, i, Sa_e, Sc_e, s, k, z);
}

/* S5 over the slip zone, cells na .. nx-1: slip speed vs sqrt((x-d)^2 - c^2). */
static void slip_zone(const strip_view *v, int nx, int na, const strip_adh *s, double mu,
                      strip_delta *z)
{
    const double aj = v->aj, dx = v->dx, c2 = s->d < aj ? (aj - s->d) * (aj - s->d) : 0.0;
    int i = na;
#ifdef RW_FASTRIP_SSE2
    i = slip_pairs(v, na, nx, s, mu, z);
#endif
    for (; i < nx; i++) {
        const double t = aj - (i + 0.5) * dx - s->d, w = t * t - c2;
        slip_cell(v, i, s->vs * sqrt(w > 0.0 ? w : 0.0), mu, z);
    }
}

#ifdef RW_FASTRIP_SSE2
/* strip_adhesion and adhesion_cells of strips j and j1 (j1 = j: one strip), the same
 * operations lane by lane: their square roots and divisions two at a time. */
static void strip_pair(const rw_fastsim_ws *ws, int j, int j1, const strip_coef *k, strip_adh s[2],
                       int na[2], bool ok[2])
{
    const __m128d zero = _mm_setzero_pd(), eta = _mm_set1_pd(k->eta), phi = _mm_set1_pd(k->phi);
    const __m128d y = _mm_set_pd(ws->y[j1], ws->y[j]), aj = _mm_set_pd(ws->ha[j1], ws->ha[j]);
    const __m128d X = _mm_sub_pd(_mm_set1_pd(k->xi), _mm_div_pd(_mm_mul_pd(phi, y), _mm_set1_pd(k->a)));
    const __m128d r = _mm_add_pd(_mm_mul_pd(eta, eta), _mm_mul_pd(_mm_mul_pd(_mm_set1_pd(1.0 - k->phi * k->phi), X), X));
    const __m128d den = _mm_sub_pd(_mm_sqrt_pd(r), _mm_mul_pd(eta, phi)); /* NaN for r < 0 */
    const int okm = _mm_movemask_pd(_mm_cmpgt_pd(den, zero));
    ok[0] = okm & 1;
    ok[1] = okm >> 1 & 1;
    if (!okm)
        return;
    const __m128d t = _mm_div_pd(_mm_add_pd(_mm_mul_pd(X, X), _mm_mul_pd(eta, eta)), den);
    const __m128d d = _mm_div_pd(_mm_mul_pd(t, _mm_set1_pd(k->a)), _mm_set1_pd(1.0 - k->nu));
    const __m128d tp = _mm_cmpgt_pd(t, zero), dp = _mm_cmpgt_pd(d, zero);
    const __m128d kx = _mm_and_pd(tp, _mm_div_pd(X, t)), lyp = _mm_and_pd(tp, _mm_div_pd(eta, t));
    const __m128d ex = _mm_mul_pd(_mm_set1_pd(k->sx), X), ey = _mm_mul_pd(_mm_set1_pd(k->sy), eta);
    const __m128d sv = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(ex, ex), _mm_mul_pd(ey, ey)));
    const __m128d vs = _mm_and_pd(dp, _mm_div_pd(_mm_mul_pd(_mm_set1_pd(k->V), sv), d));
    const __m128d q = _mm_sub_pd(_mm_div_pd(_mm_mul_pd(_mm_set1_pd(2.0), _mm_sub_pd(aj, d)),
                                            _mm_set_pd(ws->dx[j1], ws->dx[j])), _mm_set1_pd(0.5));
    double dv[2], kv[2], lv[2], vv[2], qv[2];
    _mm_storeu_pd(dv, d);
    _mm_storeu_pd(kv, kx);
    _mm_storeu_pd(lv, lyp);
    _mm_storeu_pd(vv, vs);
    _mm_storeu_pd(qv, q);
    const int in = _mm_movemask_pd(_mm_cmplt_pd(d, aj));
    for (int l = 0; l < 2; l++) {
        const strip_adh e = { dv[l], kv[l], lv[l] + k->phi, lv[l], vv[l] };
        const int n = in >> l & 1 ? (int)ceil(qv[l]) : 0;
        s[l] = e;
        na[l] = n < 0 ? 0 : n > ws->nx ? ws->nx : n;
    }
}
#else
/* S2, S3 for strip y; false when strip theory has no solution (S6). */
static bool strip_adhesion(const strip_coef *k, double y, strip_adh *s)
{
    const double X = k->xi - k->phi * y / k->a, f2 = 1.0 - k->phi * k->phi;
    const double r = k->eta * k->eta + f2 * X * X;
    const double den = r >= 0.0 ? sqrt(r) - k->eta * k->phi : -1.0;
    if (!(den > 0.0))
        return false; /* no root t >= 0 of t = |(X, eta' + phi' t)| */
    const double t = (X * X + k->eta * k->eta) / den;
    s->d = t * k->a / (1.0 - k->nu);
    s->kx = t > 0.0 ? X / t : 0.0;
    s->lyp = t > 0.0 ? k->eta / t : 0.0;
    s->ly = s->lyp + k->phi;
    const double ex = k->sx * X, ey = k->sy * k->eta;
    s->vs = s->d > 0.0 ? k->V * sqrt(ex * ex + ey * ey) / s->d : 0.0;
    return true;
}

/* The adhesion zone x > 2 d - aj of a strip (none when d >= aj; cell centres
 * aj - (i + 1/2) dx): its number of cells. */
static int adhesion_cells(const strip_adh *s, double aj, double dx, int nx)
{
    const int na = s->d < aj ? (int)ceil(2.0 * (aj - s->d) / dx - 0.5) : 0;
    return na < 0 ? 0 : na > nx ? nx : na;
}
#endif

/* Strip j with its S2, S3 in s and na adhesion cells; returns the changes of the patch
 * sums in acc (Fx, Fy, Mz, power, stick area). */
static void strip_apply(rw_fastsim_ws *ws, int j, const strip_adh *s, int na, const strip_coef *k,
                        unit_tables *u, double acc[5])
{
    const double dx = ws->dx[j], y = ws->y[j], dA = dx * ws->dy;
    const strip_view v = strip_arrays(ws, j);
    strip_delta z = { 0.0, 0.0, 0.0, 0.0, 0.0, 0 };
    adhesion_zone(&v, na, s, k, u, &z);
    slip_zone(&v, ws->nx, na, s, k->mu, &z);
    ws->pt_max[j] = sqrt(z.pt2);
    acc[0] += z.fx * dA;
    acc[1] += z.fy * dA;
    acc[2] += (z.mz - y * z.fx) * dA;
    acc[3] += (z.pw * dx - ws->wear_strip[j]) * ws->dy;
    acc[4] += z.stick * dA;
    ws->wear_strip[j] = z.pw * dx;
}

/* Strips j0 .. j0 + nb - 1 (nb <= STRIP_BLOCK): S2, S3 of all first, as they do not
 * depend on each other (their square roots and divisions overlap), then the strips. */
#define STRIP_BLOCK 8
static void strip_block(rw_fastsim_ws *ws, int j0, int nb, const strip_coef *k, unit_tables *u,
                        double acc[5])
{
    strip_adh s[STRIP_BLOCK + 1];
    int na[STRIP_BLOCK + 1];
    bool ok[STRIP_BLOCK + 1];
#ifdef RW_FASTRIP_SSE2
    for (int b = 0; b < nb; b += 2)
        strip_pair(ws, j0 + b, b + 1 < nb ? j0 + b + 1 : j0 + b, k, s + b, na + b, ok + b);
#else
    for (int b = 0; b < nb; b++) {
        ok[b] = strip_adhesion(k, ws->y[j0 + b], &s[b]);
        na[b] = ok[b] ? adhesion_cells(&s[b], ws->ha[j0 + b], ws->dx[j0 + b], ws->nx) : 0;
    }
#endif
    for (int b = 0; b < nb; b++)
        if (ok[b]) /* else S6: FASTSIM's solution stands */
            strip_apply(ws, j0 + b, &s[b], na[b], k, u, acc);
}

/* S1 from the input and the coefficients. */
static strip_coef strip_constants(const rw_fastsim_input *in, const double C[3], double mp0)
{
    const double G = in->G, nu = in->nu, pi2 = M_PI * M_PI;
    strip_coef k;
    k.xi = -2.0 * (1.0 - nu) * G * C[0] * in->xi / (pi2 * mp0);
    k.eta = -2.0 * (1.0 - nu) * G * C[1] * in->eta / (pi2 * mp0);
    k.phi = -3.0 * G * sqrt(in->a * in->b) * C[2] * in->phi / (2.0 * M_PI * mp0);
    k.a = in->a;
    k.nu = nu;
    k.g0 = mp0 / in->a;
    k.sx = pi2 * mp0 / (2.0 * (1.0 - nu) * G * C[0]);
    k.sy = pi2 * mp0 / (2.0 * (1.0 - nu) * G * C[1]);
    k.V = in->V;
    k.mu = in->mu;
    return k;
}

int rw_fastrip_solve(rw_fastsim_ws *ws, const rw_fastsim_input *in, rw_fastsim_result *out)
{
    if (!ws || !in || !out)
        return RW_ERROR(RW_EINTERNAL, "FaStrip: NULL argument");
    RW_CHECK(check_input(in));
    double C[4];
    RW_CHECK(coefficients(in, C));
    /* FASTSIM: one flexibility (S5), FR-1 and FR-2's, elliptic bound, Coulomb */
    rw_fastsim_input f = *in;
    f.C11 = C[0];
    f.C22 = C[1];
    f.C23 = C[2];
    f.L = pass_flexibility(in, C);
    f.bound = RW_FASTSIM_ELLIPTIC;
    f.flex = RW_FASTSIM_FLEX_WEIGHTED;
    f.friction = NULL;
    RW_CHECK(rw_fastsim_solve(ws, &f, out));
    const double mp0 = in->mu * 3.0 * in->N / (2.0 * M_PI * in->a * in->b);
    if (!(mp0 > 0.0))
        return 0; /* no traction bound: FASTSIM's full sliding stands */
    const strip_coef k = strip_constants(in, C, mp0);
    const int nx = ws->nx;
    unit_tables u = { .ka = bound_scale(ws, in->a), .nx = nx };
#ifdef RW_FASTRIP_AVX
    u.avx = __builtin_cpu_supports("avx");
#endif
    for (int m = 0; m < MEMO; m++)
        u.memo_i[m] = -1;
    double acc[5] = { 0.0, 0.0, 0.0, 0.0, 0.0 }, area = 0.0;
    for (int j = 0; j < ws->ny; j += STRIP_BLOCK)
        strip_block(ws, j, ws->ny - j < STRIP_BLOCK ? ws->ny - j : STRIP_BLOCK, &k, &u, acc);
    for (int j = 0; j < ws->ny; j++)
        area += ws->dx[j] * ws->dy * nx;
    out->Fx += acc[0];
    out->Fy += acc[1];
    out->Mz += acc[2];
    out->wear_total += acc[3];
    out->slip_fraction -= acc[4] / area;
    return 0;
}
