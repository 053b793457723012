/* railwear — Basquin-type RCF crack model of 004 §4.2 and risk indices (PHYSICS §8). */
#include "railwear/rcf.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/hertz.h"
#include "railwear/update.h"

#define MPA 1e6

double rw_rcf_stress_index(double px, double py, double k)
{
    double si = sqrt(px * px + py * py) - k; /* 004 eq. 6 */
    return si > 0.0 ? si : 0.0;
}

double rw_rcf_crack_per_cycle(const rw_rcf_law *law, double sigma_t)
{
    if (!(sigma_t > 0.0))
        return 0.0;
    /* 004 eq. 5: c_p = 1 / (alpha (a sigma_t)^beta), a = 1/MPa */
    return 1.0 / (law->alpha * pow(sigma_t / MPA, law->beta));
}

void rw_rcf_strip_sigma_pair(double *restrict out_w, double *restrict out_r, const double *restrict px,
                             const double *restrict py, int nx, int ny, double k_w, double k_r)
{
    for (int j = 0; j < ny; j++) {
        const double *restrict x = px + (size_t)j * nx, *restrict y = py + (size_t)j * nx;
        double m = 0.0;
        for (int i = 0; i < nx; i++) {
            double t = x[i] * x[i] + y[i] * y[i];
            if (t > m)
                m = t;
        }
        double pt = sqrt(m), si = pt - k_w; /* 004 eq. 7: max over x of SI */
        out_w[j] = si > 0.0 ? si : 0.0;
        if (out_r) {
            si = pt - k_r;
            out_r[j] = si > 0.0 ? si : 0.0;
        }
    }
}

void rw_rcf_strip_sigma(double *restrict out, const double *restrict px, const double *restrict py,
                        int nx, int ny, double k)
{
    rw_rcf_strip_sigma_pair(out, NULL, px, py, nx, ny, k, 0.0);
}

void rw_rcf_wear_off(double *net, const double *crack, const double *restrict wear, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        double d = crack[i] - wear[i]; /* 004 eq. 16 */
        net[i] = d > 0.0 ? d : 0.0;
    }
}

void rw_rcf_accumulate(double *restrict total, const double *restrict net, size_t n)
{
    for (size_t i = 0; i < n; i++)
        total[i] += net[i]; /* 004 eq. 17 */
}

int rw_rcf_step(double *total, double *net, double *work, const double *crack_length,
                const double *wear_scaled_smoothed, size_t n, double bin, double scale, double sigma,
                const rw_rcf_law *law)
{
    if (!net || !work)
        return RW_ERROR(RW_EINPUT, "rcf: rw_rcf_step needs the net and work buffers");
    if (!(law->crack_ratio > 0.0))
        return RW_ERROR(RW_EINPUT, "rcf: crack_ratio f = %g must be > 0", law->crack_ratio);
    if (!(scale >= 0.0) || !isfinite(scale))
        return RW_ERROR(RW_EINPUT, "rcf: step scale %g must be finite and >= 0", scale);
    if (!(bin > 0.0))
        return RW_ERROR(RW_EINPUT, "rcf: bin width %g must be > 0", bin);
    double c = scale / law->crack_ratio; /* eqs. 12–13 then the scaling of §4.2.5 */
    for (size_t i = 0; i < n; i++)
        work[i] = crack_length[i] * c;
    rw_update_smooth(net, work, n, bin, sigma);
    rw_rcf_wear_off(net, net, wear_scaled_smoothed, n);
    if (total)
        rw_rcf_accumulate(total, net, n);
    return 0;
}

/* ---- risk indices ------------------------------------------------------------------ */

const char *const rw_shakedown_region_names[RW_SHAKEDOWN_NREGIONS + 1] = {"elastic", "subsurface",
                                                                          "surface", NULL};

int rw_rcf_risk_eval(rw_rcf_risk *out, double N, double Fx, double Fy, double a, double b, double k,
                     double sigma_y, double subsurface_limit)
{
    memset(out, 0, sizeof *out);
    if (!(N > 0.0) || !(a > 0.0) || !(b > 0.0))
        return RW_ERROR(RW_EINPUT, "risk indices need N, a, b > 0 (got %g N, %g m, %g m)", N, a, b);
    if (!(k > 0.0) || !(sigma_y > 0.0))
        return RW_ERROR(RW_EINPUT, "risk indices need k, sigma_y > 0 (got %g, %g Pa)", k, sigma_y);
    out->p0 = rw_hertz_peak_pressure(N, a, b);           /* 003 eq. 1 */
    out->mu_eff = sqrt(Fx * Fx + Fy * Fy) / N;
    out->load = out->p0 / k;
    out->fi_surf = out->mu_eff - 2.0 * M_PI * a * b * k / (3.0 * N); /* = mu_eff - k / p0 */
    out->r_mtl = out->p0 / sigma_y;                      /* 003 eq. 3 */
    if (out->fi_surf > 0.0)
        out->region = RW_SHAKEDOWN_SURFACE;
    else if (out->load > (subsurface_limit > 0.0 ? subsurface_limit : RW_SHAKEDOWN_SUBSURFACE_LIMIT))
        out->region = RW_SHAKEDOWN_SUBSURFACE;
    else
        out->region = RW_SHAKEDOWN_ELASTIC;
    return 0;
}

/* ---- distributions of the risk indices ------------------------------------------------ */

/* Bins (lo, hi] of width step from 0: v in ((k-1) step, k step] has k = ceil(v / step - tol);
 * bin index k - 1, with v <= 0 in bin 0 and everything above (nbins - 1) step in the last.
 * tol (in bin widths) puts values a rounding error above an edge on the edge. */
static int positive_bin(double v, double step, int nbins, double tol)
{
    double k = ceil(v / step - tol);
    if (!(k > 1.0))
        return 0; /* also NaN */
    if (k > (double)(nbins - 1))
        return nbins - 1;
    return (int)k - 1;
}

int rw_rcf_fi_bin(double fi)
{
    /* k = ceil(FI / step) counted from 0, so FI = 0 falls in (-step, 0] exactly; bin = k + the
     * number of bins between FI_LO and 0 */
    if (!(fi > RW_RCF_FI_LO))
        return 0;
    double b = ceil(fi / RW_RCF_FI_STEP) + (double)lround(-RW_RCF_FI_LO / RW_RCF_FI_STEP);
    if (b < 1.0)
        return 1;
    if (b > (double)(RW_RCF_FI_NBINS - 2))
        return RW_RCF_FI_NBINS - 1;
    return (int)b;
}

int rw_rcf_load_bin(double load) { return positive_bin(load, RW_RCF_LOAD_STEP, RW_RCF_LOAD_NBINS, 0.0); }

/* Full slip gives mu_eff = mu, usually a round number on an edge, up to the rounding of
 * |(Fx, Fy)| / N: those contacts must not scatter over two bins. */
int rw_rcf_mu_bin(double mu) { return positive_bin(mu, RW_RCF_MU_STEP, RW_RCF_MU_NBINS, 1e-9); }

int rw_rcf_bin_edges(int axis, int b, double *lo, double *hi)
{
    static const int nb[3] = {RW_RCF_FI_NBINS, RW_RCF_LOAD_NBINS, RW_RCF_MU_NBINS};
    if (axis < 0 || axis > 2 || b < 0 || b >= nb[axis])
        return RW_ERROR(RW_EINPUT, "rcf bins: no bin %d on axis %d", b, axis);
    if (axis == 0) {
        *lo = b == 0 ? -INFINITY : RW_RCF_FI_LO + (b - 1) * RW_RCF_FI_STEP;
        *hi = b == nb[0] - 1 ? INFINITY : RW_RCF_FI_LO + b * RW_RCF_FI_STEP;
        return 0;
    }
    double step = axis == 1 ? RW_RCF_LOAD_STEP : RW_RCF_MU_STEP;
    *lo = b * step;
    *hi = b == nb[axis] - 1 ? INFINITY : (b + 1) * step;
    return 0;
}

void rw_rcf_dist_clear(rw_rcf_dist *d)
{
    memset(d, 0, sizeof *d);
    d->fi_max = -INFINITY;
}

void rw_rcf_dist_add(rw_rcf_dist *d, const rw_rcf_risk *r, double w)
{
    int bl = rw_rcf_load_bin(r->load);
    d->weight += w;
    d->contacts += 1.0;
    d->fi[rw_rcf_fi_bin(r->fi_surf)] += w;
    d->load[bl] += w;
    d->region[r->region] += w;
    d->map[(size_t)rw_rcf_mu_bin(r->mu_eff) * RW_RCF_LOAD_NBINS + (size_t)bl] += w;
    if (r->fi_surf > d->fi_max) {
        d->fi_max = r->fi_surf;
        d->mu_at_fi_max = r->mu_eff;
        d->load_at_fi_max = r->load;
    }
    if (r->load > d->load_max)
        d->load_max = r->load;
    if (r->r_mtl > d->r_max)
        d->r_max = r->r_mtl;
}

void rw_rcf_dist_merge(rw_rcf_dist *dst, const rw_rcf_dist *src)
{
    dst->weight += src->weight;
    dst->contacts += src->contacts;
    for (int i = 0; i < RW_RCF_FI_NBINS; i++)
        dst->fi[i] += src->fi[i];
    for (int i = 0; i < RW_RCF_LOAD_NBINS; i++)
        dst->load[i] += src->load[i];
    for (int i = 0; i < RW_SHAKEDOWN_NREGIONS; i++)
        dst->region[i] += src->region[i];
    for (size_t i = 0; i < (size_t)RW_RCF_MU_NBINS * RW_RCF_LOAD_NBINS; i++)
        dst->map[i] += src->map[i];
    if (src->fi_max > dst->fi_max) {
        dst->fi_max = src->fi_max;
        dst->mu_at_fi_max = src->mu_at_fi_max;
        dst->load_at_fi_max = src->load_at_fi_max;
    }
    dst->load_max = fmax(dst->load_max, src->load_max);
    dst->r_max = fmax(dst->r_max, src->r_max);
}

/* ---- schema ------------------------------------------------------------------------ */

static const rw_cfg_key rcf_keys[] = {
    {.name = "alpha", .type = RW_CFG_DOUBLE, .unit = "1/mm", .scale = 1e3, .def = "8.9e5", .min = 1e-6,
     .max = 1e15, .offset = offsetof(rw_rcf_law, alpha), .help = "Basquin alpha (004 §4.3: 8.9e5 1/mm)"},
    {.name = "beta", .type = RW_CFG_DOUBLE, .def = "-1.02", .min = -10, .max = 10,
     .offset = offsetof(rw_rcf_law, beta), .help = "Basquin exponent (004 §4.3: -1.02)"},
    {.name = "crack_ratio", .type = RW_CFG_DOUBLE, .def = "9", .min = 0.1, .max = 1000,
     .offset = offsetof(rw_rcf_law, crack_ratio), .help = "f = crack length / crack depth (004 eq. 12)"},
};
const rw_cfg_schema rw_rcf_law_schema = RW_CFG_SCHEMA("rcf", rw_rcf_law, rcf_keys, NULL);

/* ---- wheel zones ----------------------------------------------------------------------- */

const char *const rw_wheel_zone_names[] = {"tread", "flange_root", "flange", NULL};

int rw_rcf_wheel_zone(const rw_profile *p, double s)
{
    size_t n = rw_profile_n(p);
    const double *y = rw_profile_y(p), *z = rw_profile_z(p), *sk = rw_profile_s(p);
    size_t itip = 0;
    for (size_t i = 1; i < n; i++)
        if (z[i] < z[itip])
            itip = i;
    double zref = 0.0, yq, zq;
    if (rw_profile_z_at_y(p, 0.0, &zref, NULL, NULL) != 0)
        zref = z[n - 1];
    rw_profile_eval(p, s, &yq, &zq, NULL, NULL, NULL);
    double h = zref - z[itip];
    if (s < sk[itip] || (h > 0.0 && zq < zref - 0.35 * h))
        return RW_WHEEL_ZONE_FLANGE;
    if (yq < 0.0 && zq < zref - 1e-3)
        return RW_WHEEL_ZONE_FLANGE_ROOT;
    (void)y;
    return RW_WHEEL_ZONE_TREAD;
}
