/* railwear — FASTSIM on the contact-ellipse grid (PHYSICS §5; 001 §4.1,
 * 002 §2.3 eqs. 6–16, 004 §4.1.1).  Discretisation and conventions: fastsim.h.
 *
 * The march along a strip is a recursion (each cell needs the traction of the
 * previous one), so the speed comes from marching several strips side by side
 * (BLK with SSE2, else LANES): their dependency chains (square root and
 * division in the slip zone) overlap.  Sums, maxima and the normal pressure are
 * formed afterwards in a contiguous pass per strip.  docs/performance.md has
 * the measurements behind these choices. */
#include "railwear/fastsim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/hertz.h"
#include "railwear/kalker.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#define RW_FASTSIM_SSE2 1
#endif

#define LANES 4 /* strips marched side by side by the portable kernel */
#define BLK 8   /* strips per block of the SSE2 kernel */

static void *alloc_array(size_t n, size_t size)
{
    size_t bytes = n * size;
    bytes = (bytes + 63) / 64 * 64;
    void *p = aligned_alloc(64, bytes ? bytes : 64);
    if (p)
        memset(p, 0, bytes ? bytes : 64);
    return p;
}

void rw_fastsim_ws_free(rw_fastsim_ws *ws)
{
    if (!ws)
        return;
    free(ws->y);
    free(ws->dx);
    free(ws->ha);
    free(ws->wear_strip);
    free(ws->pt_max);
    free(ws->pn);
    free(ws->px);
    free(ws->py);
    free(ws->sx);
    free(ws->sy);
    free(ws->stick);
    free(ws->yhat);
    free(ws->ahat);
    free(ws->shape[0]);
    free(ws->shape[1]);
    free(ws->shape_blk[0]);
    free(ws->shape_blk[1]);
    free(ws->pshape);
    free(ws);
}

rw_fastsim_ws *rw_fastsim_ws_new(int nx, int ny)
{
    if (nx < 1 || ny < 1 || nx > 4096 || ny > 4096) {
        RW_ERROR(RW_EINPUT, "FASTSIM grid %dx%d out of range (1..4096 each)", nx, ny);
        return NULL;
    }
    rw_fastsim_ws *ws = calloc(1, sizeof *ws);
    if (!ws) {
        RW_ERROR(RW_ENOMEM, "FASTSIM workspace");
        return NULL;
    }
    size_t nc = (size_t)nx * (size_t)ny;
    ws->nx = nx;
    ws->ny = ny;
    ws->ncell = nc;
    ws->y = alloc_array((size_t)ny, sizeof(double));
    ws->dx = alloc_array((size_t)ny, sizeof(double));
    ws->ha = alloc_array((size_t)ny, sizeof(double));
    ws->wear_strip = alloc_array((size_t)ny, sizeof(double));
    ws->pt_max = alloc_array((size_t)ny, sizeof(double));
    ws->yhat = alloc_array((size_t)ny, sizeof(double));
    ws->ahat = alloc_array((size_t)ny, sizeof(double));
    ws->pn = alloc_array(nc, sizeof(double));
    ws->px = alloc_array(nc, sizeof(double));
    ws->py = alloc_array(nc, sizeof(double));
    ws->sx = alloc_array(nc, sizeof(double));
    ws->sy = alloc_array(nc, sizeof(double));
    ws->stick = alloc_array(nc, 1);
    ws->shape[0] = alloc_array(nc, sizeof(double));
    ws->shape[1] = alloc_array(nc, sizeof(double));
    size_t nblk = (size_t)(ny / BLK) * (size_t)nx * BLK;
    ws->shape_blk[0] = alloc_array(nblk, sizeof(double));
    ws->shape_blk[1] = alloc_array(nblk, sizeof(double));
    ws->pshape = alloc_array(nc, sizeof(double));
    if (!ws->y || !ws->dx || !ws->ha || !ws->wear_strip || !ws->pt_max || !ws->yhat ||
        !ws->ahat || !ws->pn || !ws->px || !ws->py || !ws->sx || !ws->sy || !ws->stick ||
        !ws->shape[0] || !ws->shape[1] || !ws->shape_blk[0] || !ws->shape_blk[1] || !ws->pshape) {
        rw_fastsim_ws_free(ws);
        RW_ERROR(RW_ENOMEM, "FASTSIM workspace %dx%d", nx, ny);
        return NULL;
    }
    /* unit-ellipse grid: strip centres, half-lengths, pressure shapes at cell
     * centres, normalised so the discrete total force is 1 for a = b = 1 */
    double dyh = 2.0 / ny, sum[2] = { 0.0, 0.0 };
    for (int j = 0; j < ny; j++) {
        double yh = -1.0 + (j + 0.5) * dyh;
        double ah = sqrt(1.0 - yh * yh);
        ws->yhat[j] = yh;
        ws->ahat[j] = ah;
        double dxh = 2.0 * ah / nx;
        for (int i = 0; i < nx; i++) {
            double xh = ah - (i + 0.5) * dxh;
            double r = 1.0 - xh * xh - yh * yh;
            if (r < 0.0)
                r = 0.0;
            size_t c = (size_t)j * nx + i;
            ws->shape[RW_FASTSIM_ELLIPTIC][c] = sqrt(r);
            ws->shape[RW_FASTSIM_PARABOLIC][c] = r;
            sum[0] += sqrt(r) * dxh * dyh;
            sum[1] += r * dxh * dyh;
        }
    }
    for (size_t c = 0; c < nc; c++) {
        ws->shape[0][c] /= sum[0];
        ws->shape[1][c] /= sum[1];
    }
    /* the same, lane-interleaved per block of BLK strips: [block][i][lane] */
    for (int j = 0; j < ny / BLK * BLK; j++) {
        int blk = j / BLK, l = j % BLK;
        for (int i = 0; i < nx; i++)
            for (int bd = 0; bd < 2; bd++)
                ws->shape_blk[bd][((size_t)blk * nx + i) * BLK + l] = ws->shape[bd][(size_t)j * nx + i];
    }
    ws->cache_ab = -1.0;
    ws->cache_nu = -1.0;
    return ws;
}

double rw_fastsim_cells(const rw_fastsim_ws *ws)
{
    return ws ? ws->cells_done : 0.0;
}

/* Increments of the traction per unit march length, split as
 * dpx/ds = kx0 + kxy y, dpy/ds = ky0 + kyx x (001 eq. 13 corrected: e = (xi - phi y, eta + phi x)). */
typedef struct march_coef {
    double kx0, kxy, ky0, kyx;
    double LV;    /* weighted flexibility times V: slip velocity scale */
    double gm;    /* mu N / (a b): traction bound per unit shape */
    /* three flexibilities: slip velocity s = (L_c V / step)(p - p_A) with the cell's own
     * L_c = |e| / |k| (k = traction increment per unit length), clamped to [Lmin, Lmax]:
     * zero in stick, V |e| in full sliding, L_i for a single creepage */
    double xi, eta, phi, V, Lmin, Lmax;
    double L1, L2, L3, Lw; /* the flexibilities and the weighted one (fastsim.h) */
} march_coef;

/* V |e| / |w| for rigid slip e and traction increment w of a step, clamped (see above). */
static inline double cell_sf(double ex, double ey, double wx, double wy, double V, double lo2,
                             double hi2)
{
    double r2 = (ex * ex + ey * ey) / (wx * wx + wy * wy);
    if (!(r2 <= hi2))
        r2 = hi2;
    if (r2 < lo2)
        r2 = lo2;
    return V * sqrt(r2);
}

/* Per-strip quantities of a block of strips, one entry per lane. */
typedef struct strip_lanes {
    double *px, *py, *wx, *wyA, *wyB, *sf, *ex, *eyA, *eyB, *lo2, *hi2;
    size_t *base;
} strip_lanes;

/* Lane l of a block: strip j's traction increments, rigid slips and L bounds, and
 * its first cell, a half step from the leading edge with the rigid slip at its
 * midpoint (stick or slip as in the march). */
static inline void strip_start(rw_fastsim_ws *restrict ws, const double *restrict shape, int j, int l,
                               int cell_L, const march_coef *restrict k, const strip_lanes *a)
{
    double *restrict PX = ws->px, *restrict PY = ws->py;
    double *restrict SX = ws->sx, *restrict SY = ws->sy;
    unsigned char *restrict ST = ws->stick;
    const double y = ws->y[j], aj = ws->ha[j], dx = ws->dx[j];
    const size_t c = (size_t)j * (size_t)ws->nx;
    a->base[l] = c;
    a->wx[l] = (k->kx0 + k->kxy * y) * dx;
    a->wyA[l] = (k->ky0 + k->kyx * aj) * dx;
    a->wyB[l] = k->kyx * dx * dx;
    a->sf[l] = k->LV / dx;
    a->ex[l] = k->xi - k->phi * y;
    a->eyA[l] = k->eta + k->phi * aj;
    a->eyB[l] = k->phi * dx;
    a->lo2[l] = k->Lmin / dx * (k->Lmin / dx);
    a->hi2[l] = k->Lmax / dx * (k->Lmax / dx);
    const double ax = -0.5 * a->wx[l];
    const double ay = -0.5 * dx * (k->ky0 + k->kyx * (aj - 0.25 * dx));
    const double g = k->gm * shape[c];
    const double q = ax * ax + ay * ay;
    if (q > g * g) {
        double r = g / sqrt(q), s2 = 2.0 * a->sf[l];
        if (cell_L)
            s2 = 2.0 * cell_sf(a->ex[l], a->eyA[l] - 0.25 * a->eyB[l], a->wx[l], 2.0 * ay, k->V, a->lo2[l],
                               a->hi2[l]);
        a->px[l] = ax * r;
        a->py[l] = ay * r;
        SX[c] = s2 * (a->px[l] - ax);
        SY[c] = s2 * (a->py[l] - ay);
        ST[c] = 0;
    } else {
        a->px[l] = ax;
        a->py[l] = ay;
        SX[c] = 0.0;
        SY[c] = 0.0;
        ST[c] = 1;
    }
    PX[c] = a->px[l];
    PY[c] = a->py[l];
}

/* March strips j0 .. j0+nl-1 (Coulomb friction).  Inlined with constant nl so
 * the lane loops unroll into independent chains. */
static inline __attribute__((always_inline)) void
march_block(rw_fastsim_ws *restrict ws, const double *restrict shape, int j0, const int nl,
            const int cell_L, const march_coef *restrict k)
{
    const int nx = ws->nx;
    double *restrict PX = ws->px, *restrict PY = ws->py;
    double *restrict SX = ws->sx, *restrict SY = ws->sy;
    unsigned char *restrict ST = ws->stick;
    double px[LANES], py[LANES], wx[LANES], wyA[LANES], wyB[LANES], sf[LANES];
    double ex[LANES], eyA[LANES], eyB[LANES], lo2[LANES], hi2[LANES];
    const double *restrict sh[LANES];
    size_t base[LANES];
    const strip_lanes lanes = {px, py, wx, wyA, wyB, sf, ex, eyA, eyB, lo2, hi2, base};

#pragma GCC unroll 4
    for (int l = 0; l < nl; l++) {
        strip_start(ws, shape, j0 + l, l, cell_L, k, &lanes);
        sh[l] = shape + base[l];
    }
    for (int i = 1; i < nx; i++) {
        double di = (double)i;
#pragma GCC unroll 4
        for (int l = 0; l < nl; l++) {
            size_t c = base[l] + (size_t)i;
            double g = k->gm * sh[l][i];
            double ax = px[l] - wx[l];
            double ay = py[l] - (wyA[l] - di * wyB[l]);
            double q = ax * ax + ay * ay;
            if (q > g * g) { /* slip: traction on the bound, slip velocity from the excess */
                double r = g / sqrt(q);
                double nxp = ax * r, nyp = ay * r;
                double sfc = sf[l];
                if (cell_L)
                    sfc = cell_sf(ex[l], eyA[l] - di * eyB[l], wx[l], wyA[l] - di * wyB[l], k->V,
                                  lo2[l], hi2[l]);
                SX[c] = sfc * (nxp - ax);
                SY[c] = sfc * (nyp - ay);
                ST[c] = 0;
                px[l] = nxp;
                py[l] = nyp;
            } else {
                px[l] = ax;
                py[l] = ay;
                SX[c] = 0.0;
                SY[c] = 0.0;
                ST[c] = 1;
            }
            PX[c] = px[l];
            PY[c] = py[l];
        }
    }
}

#ifdef RW_FASTSIM_SSE2
/* Cells c0 and c1 of a pair of SSE2 lanes: traction, slip velocity and stick flag
 * (m the slip mask). */
static inline __attribute__((always_inline)) void store_pair(rw_fastsim_ws *restrict ws, size_t c0, size_t c1,
                                                             __m128d px, __m128d py, __m128d sx, __m128d sy, int m)
{
    _mm_storel_pd(ws->px + c0, px);
    _mm_storeh_pd(ws->px + c1, px);
    _mm_storel_pd(ws->py + c0, py);
    _mm_storeh_pd(ws->py + c1, py);
    _mm_storel_pd(ws->sx + c0, sx);
    _mm_storeh_pd(ws->sx + c1, sx);
    _mm_storel_pd(ws->sy + c0, sy);
    _mm_storeh_pd(ws->sy + c1, sy);
    ws->stick[c0] = !(m & 1);
    ws->stick[c1] = !(m & 2);
}

/* march_block for BLK = 8 strips as four pairs of SSE2 lanes: the same
 * operations in the same order as march_block (bit-identical results),
 * stick/slip by masks.  Eight independent chains hide the latency of the
 * square root and division of the slip cells. */
static void march_block_sse2(rw_fastsim_ws *restrict ws, const double *restrict shape,
                             const double *restrict shape_blk, int j0, const int cell_L,
                             const march_coef *restrict k)
{
    const int nx = ws->nx;
    double px[BLK], py[BLK], wx[BLK], wyA[BLK], wyB[BLK], sf[BLK];
    double ex[BLK], eyA[BLK], eyB[BLK], lo2[BLK], hi2[BLK];
    size_t base[BLK];
    const strip_lanes lanes = {px, py, wx, wyA, wyB, sf, ex, eyA, eyB, lo2, hi2, base};
    for (int l = 0; l < BLK; l++)
        strip_start(ws, shape, j0 + l, l, cell_L, k, &lanes);
    __m128d vpx[BLK / 2], vpy[BLK / 2], vwx[BLK / 2], vwyA[BLK / 2], vwyB[BLK / 2], vsf[BLK / 2], vex[BLK / 2], veyA[BLK / 2], veyB[BLK / 2], vlo[BLK / 2], vhi[BLK / 2];
#pragma GCC unroll 8
    for (int h = 0; h < BLK / 2; h++) {
        vpx[h] = _mm_loadu_pd(px + 2 * h);
        vpy[h] = _mm_loadu_pd(py + 2 * h);
        vwx[h] = _mm_loadu_pd(wx + 2 * h);
        vwyA[h] = _mm_loadu_pd(wyA + 2 * h);
        vwyB[h] = _mm_loadu_pd(wyB + 2 * h);
        vsf[h] = _mm_loadu_pd(sf + 2 * h);
        vex[h] = _mm_loadu_pd(ex + 2 * h);
        veyA[h] = _mm_loadu_pd(eyA + 2 * h);
        veyB[h] = _mm_loadu_pd(eyB + 2 * h);
        vlo[h] = _mm_sqrt_pd(_mm_loadu_pd(lo2 + 2 * h)); /* bounds of |e|/|w| */
        vhi[h] = _mm_sqrt_pd(_mm_loadu_pd(hi2 + 2 * h));
    }
    const __m128d one = _mm_set1_pd(1.0), gm = _mm_set1_pd(k->gm), V = _mm_set1_pd(k->V);
    for (int i = 1; i < nx; i++) {
        const __m128d di = _mm_set1_pd((double)i);
        const double *restrict sh = shape_blk + (size_t)i * BLK;
#pragma GCC unroll 8
    for (int h = 0; h < BLK / 2; h++) {
            __m128d g = _mm_mul_pd(gm, _mm_load_pd(sh + 2 * h));
            __m128d wy = _mm_sub_pd(vwyA[h], _mm_mul_pd(di, vwyB[h]));
            __m128d ax = _mm_sub_pd(vpx[h], vwx[h]);
            __m128d ay = _mm_sub_pd(vpy[h], wy);
            __m128d q = _mm_add_pd(_mm_mul_pd(ax, ax), _mm_mul_pd(ay, ay));
            __m128d slip = _mm_cmpgt_pd(q, _mm_mul_pd(g, g));
            int m = _mm_movemask_pd(slip);
            size_t c0 = base[2 * h] + (size_t)i, c1 = base[2 * h + 1] + (size_t)i;
            __m128d npx = ax, npy = ay, sx = _mm_setzero_pd(), sy = _mm_setzero_pd();
            if (m) {
                __m128d r = _mm_div_pd(g, _mm_sqrt_pd(q));
                r = _mm_or_pd(_mm_and_pd(slip, r), _mm_andnot_pd(slip, one));
                npx = _mm_mul_pd(ax, r);
                npy = _mm_mul_pd(ay, r);
                __m128d sfc = vsf[h];
                if (cell_L) {
                    /* V |e|/|w|, clamped as cell_sf (NaN -> hi) */
                    __m128d ey = _mm_sub_pd(veyA[h], _mm_mul_pd(di, veyB[h]));
                    __m128d e2 = _mm_add_pd(_mm_mul_pd(vex[h], vex[h]), _mm_mul_pd(ey, ey));
                    __m128d w2 = _mm_add_pd(_mm_mul_pd(vwx[h], vwx[h]), _mm_mul_pd(wy, wy));
                    __m128d rr = _mm_sqrt_pd(_mm_div_pd(e2, w2));
                    rr = _mm_min_pd(rr, vhi[h]);
                    rr = _mm_max_pd(rr, vlo[h]);
                    sfc = _mm_mul_pd(V, rr);
                }
                sx = _mm_mul_pd(sfc, _mm_sub_pd(npx, ax));
                sy = _mm_mul_pd(sfc, _mm_sub_pd(npy, ay));
            }
            store_pair(ws, c0, c1, npx, npy, sx, sy, m);
            vpx[h] = npx;
            vpy[h] = npy;
        }
    }
}
#endif

/* Slip speed w of a slipping cell with slip-dependent friction:
 * w = sf (|pA| - mu(w) pn), bracketed in [0, sf (|pA| - mu_inf pn)]; safeguarded Newton. */
static double slip_speed(const rw_friction *f, double sf, double qa, double pn)
{
    double lo = 0.0, hi = sf * (qa - f->mu0 * f->A0 * pn);
    if (hi <= 0.0)
        return 0.0;
    double w = sf * (qa - rw_friction_mu(f, 0.0) * pn);
    if (w < 0.0)
        w = 0.0;
    for (int it = 0; it < 60; it++) {
        double fw = w - sf * (qa - rw_friction_mu(f, w) * pn);
        if (fw < 0.0)
            lo = w;
        else
            hi = w;
        double d = 1.0 + sf * pn * rw_friction_dmu(f, w);
        double wn = d > 0.0 ? w - fw / d : 0.5 * (lo + hi);
        if (!(wn > lo && wn < hi))
            wn = 0.5 * (lo + hi);
        if (fabs(wn - w) <= 1e-13 * (fabs(w) + 1e-300) || hi - lo <= 1e-14 * hi) {
            w = wn;
            break;
        }
        w = wn;
    }
    return w;
}

/* One strip with slip-dependent friction (001 eq. 8): stick test with the
 * static mu0, slip traction mu(w) pn. */
static void march_strip_friction(rw_fastsim_ws *restrict ws, const double *restrict shape, int j,
                                 int cell_L, const march_coef *restrict k, double pscale,
                                 const rw_friction *f)
{
    const int nx = ws->nx;
    double y = ws->y[j], aj = ws->ha[j], dx = ws->dx[j];
    size_t base = (size_t)j * nx;
    double wx = (k->kx0 + k->kxy * y) * dx;
    double px = 0.0, py = 0.0;
    for (int i = 0; i < nx; i++) {
        size_t c = base + (size_t)i;
        double step = i == 0 ? 0.5 * dx : dx;
        double xm = i == 0 ? aj - 0.25 * dx : aj - i * dx;
        double ax = px - (i == 0 ? 0.5 * wx : wx);
        double ay = py - (k->ky0 + k->kyx * xm) * step;
        double pn = pscale * shape[c];
        double q = sqrt(ax * ax + ay * ay);
        double g0 = f->mu0 * pn;
        if (q > g0) {
            double sf = k->LV / step;
            if (cell_L) {
                double wxs = i == 0 ? 0.5 * wx : wx, wys = (k->ky0 + k->kyx * xm) * step;
                double lo = k->Lmin / step, hi = k->Lmax / step;
                sf = cell_sf(k->xi - k->phi * y, k->eta + k->phi * xm, wxs, wys, k->V, lo * lo,
                             hi * hi);
            }
            double w = slip_speed(f, sf, q, pn);
            double r = rw_friction_mu(f, w) * pn / q;
            px = ax * r;
            py = ay * r;
            ws->sx[c] = -w * ax / q;
            ws->sy[c] = -w * ay / q;
            ws->stick[c] = 0;
        } else {
            px = ax;
            py = ay;
            ws->sx[c] = 0.0;
            ws->sy[c] = 0.0;
            ws->stick[c] = 1;
        }
        ws->px[c] = px;
        ws->py[c] = py;
    }
}

/* One cell c of the Coulomb march of a patch strip: the traction (*px, *py) of the cell
 * before it becomes this cell's, from the increment (wxs, wys) over the cell, the bound
 * g0 = mu pn and the slip-velocity factor sf (cell_L: V |e| / |w| with e = (ex, ey)). */
static inline __attribute__((always_inline)) void
coulomb_cell(rw_fastsim_ws *restrict ws, size_t c, double g0, double *px, double *py, double wxs, double wys,
             double sf, const int cell_L, double ex, double ey, double V, double lo2, double hi2)
{
    double ax = *px - wxs, ay = *py - wys;
    double q = sqrt(ax * ax + ay * ay);
    if (q > g0) {
        if (cell_L)
            sf = cell_sf(ex, ey, wxs, wys, V, lo2, hi2);
        double w = sf * (q - g0);
        double r = g0 / q;
        *px = ax * r;
        *py = ay * r;
        ws->sx[c] = -w * ax / q;
        ws->sy[c] = -w * ay / q;
        ws->stick[c] = 0;
    } else {
        *px = ax;
        *py = ay;
        ws->sx[c] = 0.0;
        ws->sy[c] = 0.0;
        ws->stick[c] = 1;
    }
    ws->px[c] = *px;
    ws->py[c] = *py;
}

/* Per-strip constants of a block of patch strips, one entry per lane. */
typedef struct patch_lanes {
    double *px, *py, *wx, *ky0, *kyx, *aj, *dx, *sf, *ex, *eta, *phi, *lo2, *hi2;
    size_t *base;
} patch_lanes;

/* Lane l of a block of patch strips: strip j's constants from its coefficients k and its
 * first cell, a half step from the leading edge (Coulomb friction mu). */
static inline __attribute__((always_inline)) void
patch_start(rw_fastsim_ws *restrict ws, const double *restrict shape, int j, int l, const int cell_L,
            const march_coef *restrict k, double mu, const patch_lanes *a)
{
    const double y = ws->y[j], dx = ws->dx[j], st = 0.5 * dx, aj = ws->ha[j];
    a->aj[l] = aj;
    a->dx[l] = dx;
    a->base[l] = (size_t)j * (size_t)ws->nx;
    a->wx[l] = (k->kx0 + k->kxy * y) * dx;
    a->ky0[l] = k->ky0;
    a->kyx[l] = k->kyx;
    a->ex[l] = k->xi - k->phi * y;
    a->eta[l] = k->eta;
    a->phi[l] = k->phi;
    const double xm = aj - 0.25 * dx, lo = k->Lmin / st, hi = k->Lmax / st;
    a->px[l] = a->py[l] = 0.0;
    coulomb_cell(ws, a->base[l], mu * shape[a->base[l]], &a->px[l], &a->py[l], 0.5 * a->wx[l],
                 (k->ky0 + k->kyx * xm) * st, k->LV / st, cell_L, a->ex[l], k->eta + k->phi * xm, k->V,
                 lo * lo, hi * hi);
    const double lo1 = k->Lmin / dx, hi1 = k->Lmax / dx;
    a->sf[l] = k->LV / dx;
    a->lo2[l] = lo1 * lo1;
    a->hi2[l] = hi1 * hi1;
}

/* Strips j0 .. j0+nl-1 of a patch with Coulomb friction mu, side by side (as march_block),
 * strip j0+l with its own coefficients k[l].  Inlined with constant nl so the lanes
 * unroll into independent chains. */
static inline __attribute__((always_inline)) void
march_patch_block(rw_fastsim_ws *restrict ws, const double *restrict shape, int j0, const int nl,
                  const int cell_L, const march_coef *restrict k, double mu)
{
    const int nx = ws->nx;
    double px[LANES], py[LANES], wx[LANES], ky0[LANES], kyx[LANES], aj[LANES], dx[LANES], sf[LANES];
    double ex[LANES], eta[LANES], phi[LANES], lo2[LANES], hi2[LANES];
    size_t base[LANES];
    const patch_lanes lanes = {px, py, wx, ky0, kyx, aj, dx, sf, ex, eta, phi, lo2, hi2, base};
#pragma GCC unroll 4
    for (int l = 0; l < nl; l++)
        patch_start(ws, shape, j0 + l, l, cell_L, k + l, mu, &lanes);
    for (int i = 1; i < nx; i++) {
#pragma GCC unroll 4
        for (int l = 0; l < nl; l++) {
            const size_t c = base[l] + (size_t)i;
            const double xm = aj[l] - i * dx[l];
            coulomb_cell(ws, c, mu * shape[c], &px[l], &py[l], wx[l], (ky0[l] + kyx[l] * xm) * dx[l], sf[l],
                         cell_L, ex[l], eta[l] + phi[l] * xm, k[l].V, lo2[l], hi2[l]);
        }
    }
}

#ifdef RW_FASTSIM_SSE2
/* march_patch_block for LANES strips as two pairs of SSE2 lanes: coulomb_cell's
 * operations in its order (bit-identical; cell_sf's clamp taken after the root as in
 * march_block_sse2), stick/slip by masks, the roots and divisions of a slip cell for
 * two strips at once. */
static void march_patch_sse2(rw_fastsim_ws *restrict ws, const double *restrict shape, int j0, const int cell_L,
                             const march_coef *restrict k, double mu)
{
    const int nx = ws->nx;
    double px[LANES], py[LANES], wx[LANES], ky0[LANES], kyx[LANES], aj[LANES], dx[LANES], sf[LANES];
    double ex[LANES], eta[LANES], phi[LANES], lo2[LANES], hi2[LANES];
    size_t base[LANES];
    const patch_lanes lanes = {px, py, wx, ky0, kyx, aj, dx, sf, ex, eta, phi, lo2, hi2, base};
    for (int l = 0; l < LANES; l++)
        patch_start(ws, shape, j0 + l, l, cell_L, k + l, mu, &lanes);
    __m128d vpx[LANES / 2], vpy[LANES / 2], vlo[LANES / 2], vhi[LANES / 2];
    for (int h = 0; h < LANES / 2; h++) {
        vpx[h] = _mm_loadu_pd(px + 2 * h);
        vpy[h] = _mm_loadu_pd(py + 2 * h);
        vlo[h] = _mm_sqrt_pd(_mm_loadu_pd(lo2 + 2 * h)); /* bounds of |e|/|w| */
        vhi[h] = _mm_sqrt_pd(_mm_loadu_pd(hi2 + 2 * h));
    }
    const __m128d vmu = _mm_set1_pd(mu), sign = _mm_set1_pd(-0.0), V = _mm_set1_pd(k->V);
    for (int i = 1; i < nx; i++) {
        const __m128d di = _mm_set1_pd((double)i);
#pragma GCC unroll 2
        for (int h = 0; h < LANES / 2; h++) {
            const size_t c0 = base[2 * h] + (size_t)i, c1 = base[2 * h + 1] + (size_t)i;
            __m128d g0 = _mm_mul_pd(vmu, _mm_set_pd(shape[c1], shape[c0]));
            const __m128d vdx = _mm_loadu_pd(dx + 2 * h);
            __m128d xm = _mm_sub_pd(_mm_loadu_pd(aj + 2 * h), _mm_mul_pd(di, vdx));
            __m128d wys = _mm_mul_pd(_mm_add_pd(_mm_loadu_pd(ky0 + 2 * h), _mm_mul_pd(_mm_loadu_pd(kyx + 2 * h), xm)), vdx);
            const __m128d vwx = _mm_loadu_pd(wx + 2 * h);
            __m128d ax = _mm_sub_pd(vpx[h], vwx);
            __m128d ay = _mm_sub_pd(vpy[h], wys);
            __m128d q = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(ax, ax), _mm_mul_pd(ay, ay)));
            __m128d slip = _mm_cmpgt_pd(q, g0);
            int m = _mm_movemask_pd(slip);
            __m128d npx = ax, npy = ay, sx = _mm_setzero_pd(), sy = _mm_setzero_pd();
            if (m) {
                __m128d sfc = _mm_loadu_pd(sf + 2 * h);
                if (cell_L) { /* V |e|/|w|, clamped as cell_sf (NaN -> hi) */
                    __m128d ey = _mm_add_pd(_mm_loadu_pd(eta + 2 * h), _mm_mul_pd(_mm_loadu_pd(phi + 2 * h), xm));
                    __m128d vex = _mm_loadu_pd(ex + 2 * h);
                    __m128d e2 = _mm_add_pd(_mm_mul_pd(vex, vex), _mm_mul_pd(ey, ey));
                    __m128d w2 = _mm_add_pd(_mm_mul_pd(vwx, vwx), _mm_mul_pd(wys, wys));
                    __m128d rr = _mm_min_pd(_mm_sqrt_pd(_mm_div_pd(e2, w2)), vhi[h]);
                    sfc = _mm_mul_pd(V, _mm_max_pd(rr, vlo[h]));
                }
                __m128d w = _mm_mul_pd(sfc, _mm_sub_pd(q, g0));
                __m128d r = _mm_div_pd(g0, q);
                __m128d nw = _mm_xor_pd(w, sign);
                npx = _mm_or_pd(_mm_and_pd(slip, _mm_mul_pd(ax, r)), _mm_andnot_pd(slip, ax));
                npy = _mm_or_pd(_mm_and_pd(slip, _mm_mul_pd(ay, r)), _mm_andnot_pd(slip, ay));
                sx = _mm_and_pd(slip, _mm_div_pd(_mm_mul_pd(nw, ax), q));
                sy = _mm_and_pd(slip, _mm_div_pd(_mm_mul_pd(nw, ay), q));
            }
            store_pair(ws, c0, c1, npx, npy, sx, sy, m);
            vpx[h] = npx;
            vpy[h] = npy;
        }
    }
}
#endif

static int check_input(const rw_fastsim_input *in)
{
    if (!(in->a > 0.0) || !(in->b > 0.0) || !isfinite(in->a) || !isfinite(in->b))
        return RW_ERROR(RW_EINPUT, "FASTSIM: semi-axes a = %g, b = %g m must be > 0", in->a, in->b);
    if (!(in->G > 0.0) || !isfinite(in->G))
        return RW_ERROR(RW_EINPUT, "FASTSIM: shear modulus G = %g Pa must be > 0", in->G);
    if (!(in->N >= 0.0) || !isfinite(in->N))
        return RW_ERROR(RW_EINPUT, "FASTSIM: normal force N = %g must be >= 0", in->N);
    if (!in->friction && (!(in->mu >= 0.0) || !isfinite(in->mu)))
        return RW_ERROR(RW_EINPUT, "FASTSIM: friction coefficient mu = %g must be >= 0", in->mu);
    if (!(in->V > 0.0) || !isfinite(in->V))
        return RW_ERROR(RW_EINPUT, "FASTSIM: rolling speed V = %g m/s must be > 0", in->V);
    if (!isfinite(in->xi) || !isfinite(in->eta) || !isfinite(in->phi))
        return RW_ERROR(RW_EINPUT, "FASTSIM: creepages must be finite (xi %g, eta %g, phi %g)",
                        in->xi, in->eta, in->phi);
    if (in->bound != RW_FASTSIM_ELLIPTIC && in->bound != RW_FASTSIM_PARABOLIC)
        return RW_ERROR(RW_EINPUT, "FASTSIM: unknown traction bound %d", in->bound);
    if (in->flex != RW_FASTSIM_FLEX_WEIGHTED && in->flex != RW_FASTSIM_FLEX_THREE)
        return RW_ERROR(RW_EINPUT, "FASTSIM: unknown flexibility model %d", in->flex);
    if (!(in->L >= 0.0) || !isfinite(in->L))
        return RW_ERROR(RW_EINPUT, "FASTSIM: given flexibility L = %g m/Pa must be >= 0", in->L);
    if (in->friction)
        RW_CHECK(rw_friction_check(in->friction));
    return 0;
}

#ifdef RW_FASTSIM_SSE2
/* The sum of the four lanes of a pair of accumulators: a[0] + a[1] lane by lane,
 * then the two lanes. */
static double sum_lanes(const __m128d a[2])
{
    double t[2];
    _mm_storeu_pd(t, _mm_add_pd(a[0], a[1]));
    return t[0] + t[1];
}
#endif

/* Sums per strip (contiguous): pn = pscale shape, forces, moment about the origin, wear
 * integrand and traction maxima, slip fraction. */
static void reduce_strips(rw_fastsim_ws *ws, const double *shape, double pscale, rw_fastsim_result *out)
{
    const int nx = ws->nx, ny = ws->ny;
    const double dy = ws->dy;
    double Fx = 0.0, Fy = 0.0, Mz = 0.0, slip_area = 0.0, area = 0.0, wear_total = 0.0;
    for (int j = 0; j < ny; j++) {
        size_t base = (size_t)j * nx;
        const double *restrict sh = shape + base;
        const double *restrict px = ws->px + base, *restrict py = ws->py + base;
        const double *restrict sx = ws->sx + base, *restrict sy = ws->sy + base;
        const unsigned char *restrict st = ws->stick + base;
        double *restrict pn = ws->pn + base;
        double spx = 0.0, spy = 0.0, sipy = 0.0, wear = 0.0, pt2 = 0.0;
        int nstick = 0, i = 0;
#ifdef RW_FASTSIM_SSE2
        /* two cells per operation and two accumulators per sum: the scalar loop
         * below is bound by the latency of its accumulator chains */
        {
            const __m128d ps = _mm_set1_pd(pscale);
            __m128d aspx[2], aspy[2], asipy[2], awear[2], apt2[2];
            __m128d iv[2] = { _mm_set_pd(1.0, 0.0), _mm_set_pd(3.0, 2.0) };
            const __m128d four = _mm_set1_pd(4.0);
#pragma GCC unroll 2
            for (int h = 0; h < 2; h++)
                aspx[h] = aspy[h] = asipy[h] = awear[h] = apt2[h] = _mm_setzero_pd();
            for (; i + 4 <= nx; i += 4) {
#pragma GCC unroll 2
                for (int h = 0; h < 2; h++) {
                    int o = i + 2 * h;
                    _mm_storeu_pd(pn + o, _mm_mul_pd(ps, _mm_loadu_pd(sh + o)));
                    __m128d vx = _mm_loadu_pd(px + o), vy = _mm_loadu_pd(py + o);
                    __m128d wsx = _mm_loadu_pd(sx + o), wsy = _mm_loadu_pd(sy + o);
                    aspx[h] = _mm_add_pd(aspx[h], vx);
                    aspy[h] = _mm_add_pd(aspy[h], vy);
                    asipy[h] = _mm_add_pd(asipy[h], _mm_mul_pd(iv[h], vy));
                    awear[h] = _mm_sub_pd(awear[h], _mm_add_pd(_mm_mul_pd(vx, wsx), _mm_mul_pd(vy, wsy)));
                    apt2[h] = _mm_max_pd(apt2[h], _mm_add_pd(_mm_mul_pd(vx, vx), _mm_mul_pd(vy, vy)));
                    iv[h] = _mm_add_pd(iv[h], four);
                }
            }
            spx = sum_lanes(aspx);
            spy = sum_lanes(aspy);
            sipy = sum_lanes(asipy);
            wear = sum_lanes(awear);
            double t[2];
            _mm_storeu_pd(t, _mm_max_pd(apt2[0], apt2[1]));
            pt2 = t[0] > t[1] ? t[0] : t[1];
        }
#endif
        for (; i < nx; i++) {
            pn[i] = pscale * sh[i];
            spx += px[i];
            spy += py[i];
            sipy += (double)i * py[i];
            /* p_t and s are antiparallel in the slip zone: |p_t||s| = -p_t.s */
            wear -= px[i] * sx[i] + py[i] * sy[i];
            double t2 = px[i] * px[i] + py[i] * py[i];
            pt2 = t2 > pt2 ? t2 : pt2;
        }
        for (int ic = 0; ic < nx; ic++)
            nstick += st[ic];
        double dx = ws->dx[j], dA = dx * dy, y = ws->y[j], aj = ws->ha[j];
        Fx += dA * spx;
        Fy += dA * spy;
        /* sum of x_i py_i with x_i = aj - (i + 1/2) dx */
        Mz += dA * ((aj - 0.5 * dx) * spy - dx * sipy - y * spx);
        ws->wear_strip[j] = wear * dx;
        ws->pt_max[j] = sqrt(pt2);
        wear_total += wear * dA;
        slip_area += dA * (nx - nstick);
        area += dA * nx;
    }
    out->Fx = Fx;
    out->Fy = Fy;
    out->Mz = Mz;
    out->slip_fraction = area > 0.0 ? slip_area / area : 0.0;
    out->wear_total = wear_total;
}

void rw_fastsim_flexibilities(double L[3], double a, double b, double G, double C11, double C22, double C23)
{
    /* PHYSICS §5, with the 1/c of L3 */
    const double c = sqrt(a * b);
    L[0] = 8.0 * a / (3.0 * G * C11);
    L[1] = 8.0 * a / (3.0 * G * C22);
    L[2] = M_PI * a * a / (4.0 * G * c * C23);
}

/* Kalker coefficients (given, or from the table cached per a/b, nu), flexibilities
 * and the march coefficients of the creepages of in on the ellipse (a, b). */
static int march_setup(rw_fastsim_ws *ws, const rw_fastsim_input *in, double a, double b, march_coef *kout,
                       double *Lout, int *cell_Lout)
{
    const double G = in->G;
    /* Kalker coefficients: given, or from the table (cached per a/b, nu) */
    double C11 = in->C11, C22 = in->C22, C23 = in->C23;
    if (!(C11 > 0.0 && C22 > 0.0 && C23 > 0.0)) {
        double ab_ratio = a / b;
        if (ab_ratio != ws->cache_ab || in->nu != ws->cache_nu) {
            rw_kalker_cij C;
            RW_CHECK(rw_kalker_coefficients(&C, ab_ratio, in->nu));
            ws->cache_C[0] = C.C11;
            ws->cache_C[1] = C.C22;
            ws->cache_C[2] = C.C23;
            ws->cache_ab = ab_ratio;
            ws->cache_nu = in->nu;
        }
        C11 = ws->cache_C[0];
        C22 = ws->cache_C[1];
        C23 = ws->cache_C[2];
    }

    double Lk[3];
    rw_fastsim_flexibilities(Lk, a, b, G, C11, C22, C23);
    const double c = sqrt(a * b), L1 = Lk[0], L2 = Lk[1], L3 = Lk[2];
    const double xi = in->xi, eta = in->eta, phi = in->phi;
    double den = sqrt(xi * xi + eta * eta + c * c * phi * phi);
    double L = den > 0.0 ? (fabs(xi) * L1 + fabs(eta) * L2 + c * fabs(phi) * L3) / den : L1;
    if (in->flex == RW_FASTSIM_FLEX_WEIGHTED && in->L > 0.0)
        L = in->L;

    march_coef k;
    if (in->flex == RW_FASTSIM_FLEX_THREE) {
        k.kx0 = xi / L1;
        k.kxy = -phi / L3;
        k.ky0 = eta / L2;
        k.kyx = phi / L3;
    } else {
        k.kx0 = xi / L;
        k.kxy = -phi / L;
        k.ky0 = eta / L;
        k.kyx = phi / L;
    }
    k.LV = L * in->V;
    k.xi = xi;
    k.eta = eta;
    k.phi = phi;
    k.V = in->V;
    k.Lmin = fmin(L1, fmin(L2, L3));
    k.Lmax = fmax(L1, fmax(L2, L3));
    k.L1 = L1;
    k.L2 = L2;
    k.L3 = L3;
    k.Lw = L;
    int cell_L = in->flex == RW_FASTSIM_FLEX_THREE;
    if (cell_L && phi == 0.0) {
        /* without spin e and the increment are uniform: one L_c = |e| / |k| for all cells */
        double kk = hypot(k.kx0, k.ky0), ee = hypot(xi, eta);
        double Lc = kk > 0.0 ? ee / kk : L;
        k.LV = fmin(k.Lmax, fmax(k.Lmin, Lc)) * in->V;
        cell_L = 0;
    }
    *kout = k;
    *Lout = L;
    *cell_Lout = cell_L;
    return 0;
}

int rw_fastsim_solve(rw_fastsim_ws *ws, const rw_fastsim_input *in, rw_fastsim_result *out)
{
    if (!ws || !in || !out)
        return RW_ERROR(RW_EINTERNAL, "FASTSIM: NULL argument");
    RW_CHECK(check_input(in));
    const double a = in->a, b = in->b;
    const int nx = ws->nx, ny = ws->ny;

    march_coef k;
    double L;
    int cell_L;
    RW_CHECK(march_setup(ws, in, a, b, &k, &L, &cell_L));
    const double pscale = in->N / (a * b);
    const double mu = in->friction ? in->friction->mu0 : in->mu;
    k.gm = mu * pscale;

    /* strip geometry */
    const double dy = 2.0 * b / ny;
    ws->dy = dy;
    for (int j = 0; j < ny; j++) {
        ws->y[j] = b * ws->yhat[j];
        ws->ha[j] = a * ws->ahat[j];
        ws->dx[j] = 2.0 * ws->ha[j] / nx;
    }

    const double *shape = ws->shape[in->bound];
    if (in->friction) {
        for (int j = 0; j < ny; j++)
            march_strip_friction(ws, shape, j, cell_L, &k, pscale, in->friction);
    } else {
        int j = 0;
#ifdef RW_FASTSIM_SSE2
        const double *shape_blk = ws->shape_blk[in->bound];
        for (; j + BLK <= ny; j += BLK)
            march_block_sse2(ws, shape, shape_blk + (size_t)(j / BLK) * nx * BLK, j, cell_L, &k);
#endif
        for (; j + LANES <= ny; j += LANES) {
            if (cell_L)
                march_block(ws, shape, j, LANES, 1, &k);
            else
                march_block(ws, shape, j, LANES, 0, &k);
        }
        for (; j < ny; j++) {
            if (cell_L)
                march_block(ws, shape, j, 1, 1, &k);
            else
                march_block(ws, shape, j, 1, 0, &k);
        }
    }

    reduce_strips(ws, shape, pscale, out);
    out->p_max = in->bound == RW_FASTSIM_ELLIPTIC ? rw_hertz_peak_pressure(in->N, a, b)
                                                  : 2.0 * in->N / (M_PI * a * b);
    out->L = L;
    ws->cells_done += (double)ws->ncell;
    return 0;
}

/* Strip j's march coefficients on a patch (fastsim.h, rw_fastsim_solve_patch): the strip's
 * longitudinal rigid slip xi + dxi_j - phi0 y_j and its own spin phi_j along x, written in
 * the form e = (xi_j - phi_j y, eta + phi_j x) of the march. */
static march_coef strip_coef(const march_coef *k0, int three, double y, double dxi, double phij)
{
    march_coef k = *k0;
    double exj = k0->xi + dxi - k0->phi * y; /* rigid slip along x, constant on the strip */
    k.xi = exj + phij * y;
    k.phi = phij;
    if (three) {
        k.kx0 = (k0->xi + dxi) / k0->L1 - (k0->phi - phij) * y / k0->L3;
        k.kxy = -phij / k0->L3;
        k.kyx = phij / k0->L3;
    } else {
        k.kx0 = k.xi / k0->Lw;
        k.kxy = -phij / k0->Lw;
        k.kyx = phij / k0->Lw;
    }
    return k;
}

/* Semi-elliptic pressure of every strip at the cell centres, scaled to total N;
 * returns the peak.  The cells of a strip two at a time (SSE2: the same operations),
 * summed in cell order afterwards. */
static double patch_pressure(rw_fastsim_ws *ws, const rw_fastsim_patch *pt, double N)
{
    const int nx = ws->nx;
    double *restrict ps = ws->pshape;
    double total = 0.0, pmax = 0.0;
    for (int j = 0; j < ws->ny; j++) {
        const double ha = ws->ha[j], dx = ws->dx[j], pk = pt->pk[j], h2 = ha * ha;
        double *restrict row = ps + (size_t)j * nx, sum = 0.0;
        int i = 0;
#ifdef RW_FASTSIM_SSE2
        if (ha > 0.0) {
            const __m128d vha = _mm_set1_pd(ha), vdx = _mm_set1_pd(dx), vh2 = _mm_set1_pd(h2);
            const __m128d vpk = _mm_set1_pd(pk), one = _mm_set1_pd(1.0), zero = _mm_setzero_pd();
            for (; i + 2 <= nx; i += 2) {
                __m128d x = _mm_sub_pd(vha, _mm_mul_pd(_mm_set_pd(i + 1.5, i + 0.5), vdx));
                __m128d r = _mm_sub_pd(one, _mm_div_pd(_mm_mul_pd(x, x), vh2));
                _mm_storeu_pd(row + i, _mm_mul_pd(vpk, _mm_sqrt_pd(_mm_max_pd(r, zero))));
            }
        }
#endif
        for (; i < nx; i++) {
            double x = ha - (i + 0.5) * dx, r = ha > 0.0 ? 1.0 - x * x / h2 : 0.0;
            row[i] = pk * sqrt(r > 0.0 ? r : 0.0);
        }
        for (i = 0; i < nx; i++)
            sum += row[i];
        total += sum * dx * ws->dy;
    }
    double sc = total > 0.0 ? N / total : 0.0;
    for (size_t c = 0; c < ws->ncell; c++) {
        double p = ps[c] * sc;
        ps[c] = p;
        pmax = p > pmax ? p : pmax; /* fmax: p >= 0 or NaN */
    }
    return pmax;
}

int rw_fastsim_solve_patch(rw_fastsim_ws *ws, const rw_fastsim_input *in, const rw_fastsim_patch *pt,
                           rw_fastsim_result *out)
{
    if (!ws || !in || !pt || !out)
        return RW_ERROR(RW_EINTERNAL, "FASTSIM patch: NULL argument");
    if (pt->ny != ws->ny || !(pt->dy > 0.0))
        return RW_ERROR(RW_EINPUT, "FASTSIM patch: %d strips of %g m on a workspace of %d strips", pt->ny, pt->dy,
                        ws->ny);
    rw_fastsim_input e = *in;
    e.a = pt->a_eq;
    e.b = pt->b_eq;
    RW_CHECK(check_input(&e));
    march_coef k;
    double L;
    int cell_L;
    RW_CHECK(march_setup(ws, &e, e.a, e.b, &k, &L, &cell_L));
    const int nx = ws->nx, three = in->flex == RW_FASTSIM_FLEX_THREE;
    ws->dy = pt->dy;
    for (int j = 0; j < ws->ny; j++) {
        ws->y[j] = pt->y[j];
        ws->ha[j] = pt->ha[j] > 0.0 ? pt->ha[j] : 0.0;
        ws->dx[j] = 2.0 * ws->ha[j] / nx;
    }
    out->p_max = patch_pressure(ws, pt, in->N);
    march_coef kj[LANES];
    for (int j = 0; j < ws->ny;) {
        const int nl = ws->ny - j >= LANES && !in->friction ? LANES : 1;
        for (int l = 0; l < nl; l++)
            kj[l] = strip_coef(&k, three, pt->y[j + l], pt->dxi ? pt->dxi[j + l] : 0.0,
                               pt->phi ? pt->phi[j + l] : in->phi);
        if (in->friction)
            march_strip_friction(ws, ws->pshape, j, three, kj, 1.0, in->friction);
#ifdef RW_FASTSIM_SSE2
        else if (nl == LANES)
            march_patch_sse2(ws, ws->pshape, j, three, kj, in->mu);
#else
        else if (nl == LANES && three)
            march_patch_block(ws, ws->pshape, j, LANES, 1, kj, in->mu);
        else if (nl == LANES)
            march_patch_block(ws, ws->pshape, j, LANES, 0, kj, in->mu);
#endif
        else if (three)
            march_patch_block(ws, ws->pshape, j, 1, 1, kj, in->mu);
        else
            march_patch_block(ws, ws->pshape, j, 1, 0, kj, in->mu);
        j += nl;
    }
    reduce_strips(ws, ws->pshape, 1.0, out);
    out->L = L;
    ws->cells_done += (double)ws->ncell;
    return 0;
}
