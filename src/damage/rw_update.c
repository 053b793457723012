/* railwear — step scaling, smoothing and the profile update (PHYSICS §7).
 * See include/railwear/update.h. */
#include "railwear/update.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/error.h"

#define SPIKE_PASSES 4
#define INTERSECT_RETRIES 3

void rw_update_options_default(rw_update_options *out)
{
    out->sigma = 1e-3;
    out->resample = 2.5e-4;
    out->max_slope = 0.5;
    out->scale_on_raw = 0;
}

static const rw_cfg_key update_keys[] = {
    {.name = "sigma", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .def = "1.0", .min = 0, .max = 50,
     .offset = offsetof(rw_update_options, sigma),
     .help = "standard deviation of the Gaussian smoothing of the wear depth (0 = none)"},
    {.name = "resample", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .def = "0.25", .min = 0.01,
     .max = 5, .offset = offsetof(rw_update_options, resample),
     .help = "profile point spacing used for the removal along the normal"},
    {.name = "max_slope", .type = RW_CFG_DOUBLE, .def = "0.5", .min = 0.001, .max = 10,
     .offset = offsetof(rw_update_options, max_slope),
     .help = "spike guard: largest |d depth / ds| before extra smoothing"},
    {.name = "scale_on_raw", .type = RW_CFG_BOOL, .def = "false", .offset = offsetof(rw_update_options, scale_on_raw),
     .help = "take max(Delta) of the raw distribution (002 eq. 28 as printed) instead of the smoothed one"},
};
const rw_cfg_schema rw_update_schema = RW_CFG_SCHEMA("update", rw_update_options, update_keys, NULL);

static double vmax(const double *v, size_t n)
{
    double m = 0.0;
    for (size_t i = 0; i < n; i++)
        if (v[i] > m)
            m = v[i];
    return m;
}

static double vsum(const double *v, size_t n)
{
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
        s += v[i];
    return s;
}

int rw_update_scale_factor(double *out, const double *depth, size_t n, double d_step)
{
    double m = vmax(depth, n);
    if (!(m > 0.0) || !isfinite(m))
        return RW_ERROR(RW_ENUMERIC, "step scaling: the wear distribution has no positive maximum (%g)", m);
    if (!(d_step > 0.0))
        return RW_ERROR(RW_EINPUT, "step scaling: D_step = %g must be > 0", d_step);
    *out = d_step / m; /* 002 eq. 28 / 004 eq. 15 */
    return 0;
}

void rw_update_smooth(double *restrict out, const double *restrict in, size_t n, double ds,
                      double sigma)
{
    if (!(sigma > 0.0) || !(ds > 0.0) || n < 2) {
        memmove(out, in, n * sizeof *out);
        return;
    }
    const double h = ds * ds / (2.0 * sigma * sigma);
    size_t m = (size_t)ceil(4.0 * sigma / ds);
    if (m > n)
        m = n;
    const double e2h = exp(-2.0 * h);
    for (size_t i = 0; i < n; i++) {
        /* weights w_k = exp(-k^2 h) by the recurrence w_{k+1} = w_k q_k, q_{k+1} = q_k e^{-2h} */
        double acc = in[i], wsum = 1.0, w = 1.0, q = exp(-h);
        for (size_t k = 1; k <= m; k++) {
            w *= q;
            q *= e2h;
            if (i >= k) {
                acc += w * in[i - k];
                wsum += w;
            }
            if (i + k < n) {
                acc += w * in[i + k];
                wsum += w;
            }
        }
        out[i] = acc / wsum;
    }
    /* the gather above is normalised per output; rescale so sum(out) = sum(in) exactly */
    double sin_ = vsum(in, n), sout = vsum(out, n);
    if (sout > 0.0 && sin_ > 0.0) {
        double f = sin_ / sout;
        for (size_t i = 0; i < n; i++)
            out[i] *= f;
    }
}

static double max_slope_of(const double *v, size_t n, double ds)
{
    double m = 0.0;
    for (size_t i = 1; i < n; i++) {
        double d = fabs(v[i] - v[i - 1]) / ds;
        if (d > m)
            m = d;
    }
    return m;
}

static int check_raw(const double *raw, size_t n, double ds, double represented_length)
{
    if (n == 0 || !(ds > 0.0))
        return RW_ERROR(RW_EINPUT, "step update: empty grid (n = %zu, ds = %g)", n, ds);
    if (!(represented_length > 0.0))
        return RW_ERROR(RW_EINPUT, "step update: represented length %g must be > 0", represented_length);
    for (size_t i = 0; i < n; i++)
        if (!isfinite(raw[i]) || raw[i] < 0.0)
            return RW_ERROR(RW_ENUMERIC, "step update: wear depth %g at bin %zu is not finite and >= 0",
                            raw[i], i);
    return 0;
}

/* Smooth raw into work (spike guard for the given scale, or for D_step / max when
 * d_step > 0) and return the scale in *scale. */
static int smooth_guarded(double *restrict work, double *scale, const double *restrict raw, size_t n,
                          double ds, double d_step, const rw_update_options *opt)
{
    double sigma = opt->sigma;
    for (int pass = 0; pass <= SPIKE_PASSES; pass++) {
        rw_update_smooth(work, raw, n, ds, sigma);
        if (d_step > 0.0)
            RW_CHECK(rw_update_scale_factor(scale, opt->scale_on_raw ? raw : work, n, d_step));
        if (*scale * max_slope_of(work, n, ds) <= opt->max_slope || pass == SPIKE_PASSES)
            break;
        sigma = sigma > 0.0 ? 2.0 * sigma : 2.0 * ds; /* spike guard: widen, volume kept */
    }
    return 0;
}

static void finish(double *restrict out, rw_update_step *info, const double *restrict work,
                   const double *restrict raw, size_t n, double ds, double represented_length, double scale)
{
    for (size_t i = 0; i < n; i++)
        out[i] = scale * work[i]; /* 002 eq. 27 */
    info->max_raw = vmax(raw, n);
    info->volume_raw = vsum(raw, n) * ds;
    info->scale = scale;
    info->km_step = represented_length * scale; /* 002 eq. 28 */
    info->max_scaled = vmax(out, n);
    info->volume_scaled = vsum(out, n) * ds;
}

/* The step update of one profile: scaled so that its maximum is d_step when
 * d_step > 0 (the scale found is returned in info), else with the given scale. */
static int update_one(double *restrict out, rw_update_step *info, double *restrict work,
                      const double *restrict raw, size_t n, double ds, double represented_length,
                      double d_step, double scale, const rw_update_options *opt)
{
    rw_update_options def;
    if (!opt) {
        rw_update_options_default(&def);
        opt = &def;
    }
    memset(info, 0, sizeof *info);
    RW_CHECK(check_raw(raw, n, ds, represented_length));
    RW_CHECK(smooth_guarded(work, &scale, raw, n, ds, d_step, opt));
    finish(out, info, work, raw, n, ds, represented_length, scale);
    return 0;
}

int rw_update_prepare(double *restrict out, rw_update_step *info, double *restrict work,
                      const double *restrict raw, size_t n, double ds, double represented_length,
                      double d_step, const rw_update_options *opt)
{
    if (!(d_step > 0.0)) {
        memset(info, 0, sizeof *info);
        return RW_ERROR(RW_EINPUT, "step update: D_step = %g must be > 0", d_step);
    }
    return update_one(out, info, work, raw, n, ds, represented_length, d_step, 0.0, opt);
}

int rw_update_apply(double *restrict out, rw_update_step *info, double *restrict work,
                    const double *restrict raw, size_t n, double ds, double represented_length,
                    double scale, const rw_update_options *opt)
{
    if (!(scale >= 0.0) || !isfinite(scale)) {
        memset(info, 0, sizeof *info);
        return RW_ERROR(RW_EINPUT, "step update: scale %g must be finite and >= 0", scale);
    }
    return update_one(out, info, work, raw, n, ds, represented_length, 0.0, scale, opt);
}

int rw_update_common_scale(double *out, const double *const *raw, size_t nd, size_t n, double ds,
                           double d_step, const rw_update_options *opt, double *work)
{
    rw_update_options def;
    if (!opt) {
        rw_update_options_default(&def);
        opt = &def;
    }
    double m = 0.0;
    for (size_t k = 0; k < nd; k++) {
        if (opt->scale_on_raw) {
            m = fmax(m, vmax(raw[k], n));
        } else {
            rw_update_smooth(work, raw[k], n, ds, opt->sigma);
            m = fmax(m, vmax(work, n));
        }
    }
    if (!(m > 0.0) || !isfinite(m))
        return RW_ERROR(RW_ENUMERIC, "step scaling: none of the %zu distributions has a positive maximum", nd);
    if (!(d_step > 0.0))
        return RW_ERROR(RW_EINPUT, "step scaling: D_step = %g must be > 0", d_step);
    *out = d_step / m; /* 002 eq. 28 over all wheels */
    return 0;
}

/* 1 when the knots' lateral coordinate decreases anywhere (the profile module rejects
 * such a curve as a surface z(y)). */
static int turns_back(const rw_profile *p)
{
    const double *y = rw_profile_y(p);
    for (size_t i = 1; i < rw_profile_n(p); i++)
        if (y[i] < y[i - 1] - 1e-7)
            return 1;
    return 0;
}

/* The knots of p whose lateral coordinate keeps increasing, as a new profile. */
static int monotone_profile(rw_profile **out, const rw_profile *p)
{
    size_t n = rw_profile_n(p), m = 0;
    const double *y = rw_profile_y(p), *z = rw_profile_z(p);
    double *yy = malloc(n * sizeof *yy), *zz = malloc(n * sizeof *zz);
    int rc = 0;
    if (!yy || !zz) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    for (size_t i = 0; i < n; i++) {
        if (m > 0 && y[i] <= yy[m - 1] + 1e-6)
            continue;
        yy[m] = y[i];
        zz[m] = z[i];
        m++;
    }
    rc = rw_profile_new_from_points(out, yy, zz, m, rw_profile_kind_of(p), 0.0);
    if (rc == 0) {
        if (rw_profile_kind_of(p) == RW_PROFILE_WHEEL)
            rw_profile_set_inner_face(*out, rw_profile_inner_face(p));
        rw_profile_set_name(*out, rw_profile_name(p));
    }
cleanup:
    free(yy);
    free(zz);
    return rc;
}

int rw_update_profile(rw_profile **out, const rw_profile *p, const rw_wearacc_grid *g,
                      const double *depth, const rw_update_options *opt)
{
    rw_update_options def;
    if (!opt) {
        rw_update_options_default(&def);
        opt = &def;
    }
    *out = NULL;
    int rc = 0;
    rw_profile *pr = NULL, *res = NULL;
    double *s = NULL, *d = NULL, *tmp = NULL;
    const size_t n = g->n;
    if (n < 2 || !(g->ds > 0.0))
        return RW_ERROR(RW_EINPUT, "profile update: grid needs >= 2 bins and ds > 0");
    double dmax = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(depth[i]) || depth[i] < 0.0)
            return RW_ERROR(RW_ENUMERIC, "profile update: depth %g at s = %.4f mm is not finite and >= 0",
                            depth[i], (g->s0 + (i + 0.5) * g->ds) * 1e3);
        if (depth[i] > dmax)
            dmax = depth[i];
    }
    s = malloc(n * sizeof *s);
    d = malloc(n * sizeof *d);
    tmp = malloc(n * sizeof *tmp);
    if (!s || !d || !tmp) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    for (size_t i = 0; i < n; i++)
        s[i] = g->s0 + (i + 0.5) * g->ds;
    memcpy(d, depth, n * sizeof *d);
    RW_TRY(rw_profile_resample(&pr, p, opt->resample));
    double sigma = opt->sigma > 0.0 ? opt->sigma : 4.0 * g->ds;
    for (int attempt = 0;; attempt++) {
        rc = rw_profile_offset_normal(&res, pr, s, d, n); /* 002 eq. 30, 004 eq. 4 */
        if (rc == 0 && !turns_back(res))
            break;
        if (rc == 0 && attempt == INTERSECT_RETRIES) {
            /* still an overhang after the extra smoothing: keep the part of the curve the
               counterpart can touch (drop the knots that turn back) */
            rw_profile *mono = NULL;
            rc = monotone_profile(&mono, res);
            rw_profile_free(res);
            res = mono;
            if (rc < 0)
                goto cleanup;
            break;
        }
        if (rc == 0) {
            /* on a steep flank a depth gradient above cot(flank angle) makes the curve turn
               back laterally (an overhang no z(y) surface can hold): treat it like a fold */
            rc = RW_ERROR(RW_ENUMERIC, "profile update: the worn profile would turn back laterally "
                          "(an overhang on a steep flank)");
            rw_profile_free(res);
            res = NULL;
        }
        if (rc != RW_ENUMERIC || attempt == INTERSECT_RETRIES)
            goto cleanup;
        /* self-intersection guard: smooth the depth more (volume kept) and retry */
        rw_update_smooth(tmp, d, n, g->ds, sigma);
        memcpy(d, tmp, n * sizeof *d);
        sigma *= 2.0;
        rw_error_clear();
    }
    /* spike guard on the result: no knot may move further than the deepest removal */
    if (rw_profile_n(res) == rw_profile_n(pr)) {
        const double *y0 = rw_profile_y(pr), *z0 = rw_profile_z(pr);
        const double *y1 = rw_profile_y(res), *z1 = rw_profile_z(res);
        const double *s0 = rw_profile_s(pr);
        double lim = 1.5 * dmax + 1e-6;
        for (size_t i = 0; i < rw_profile_n(res); i++) {
            double dy = y1[i] - y0[i], dz = z1[i] - z0[i];
            if (dy * dy + dz * dz > lim * lim) {
                rc = RW_ERROR(RW_ENUMERIC,
                              "profile update: point at s = %.3f mm moved %.4f mm, more than the "
                              "deepest removal %.4f mm (spike)",
                              s0[i] * 1e3, sqrt(dy * dy + dz * dz) * 1e3, dmax * 1e3);
                goto cleanup;
            }
        }
    }
    *out = res;
    res = NULL;
cleanup:
    rw_profile_free(res);
    rw_profile_free(pr);
    free(s);
    free(d);
    free(tmp);
    return rc;
}

double rw_update_removed_area(const rw_profile *old_p, const rw_profile *new_p)
{
    size_t n0 = rw_profile_n(old_p), n1 = rw_profile_n(new_p);
    const double *y0 = rw_profile_y(old_p), *z0 = rw_profile_z(old_p);
    const double *y1 = rw_profile_y(new_p), *z1 = rw_profile_z(new_p);
    /* shoelace over old (forward) then new (backward); coordinates relative to the
       first point to limit cancellation */
    double yc = y0[0], zc = z0[0], a = 0.0;
    size_t nt = n0 + n1;
    for (size_t k = 0; k < nt; k++) {
        size_t k1 = (k + 1) % nt;
        double ya = k < n0 ? y0[k] : y1[n1 - 1 - (k - n0)];
        double za = k < n0 ? z0[k] : z1[n1 - 1 - (k - n0)];
        double yb = k1 < n0 ? y0[k1] : y1[n1 - 1 - (k1 - n0)];
        double zb = k1 < n0 ? z0[k1] : z1[n1 - 1 - (k1 - n0)];
        a += (ya - yc) * (zb - zc) - (yb - yc) * (za - zc);
    }
    return fabs(0.5 * a);
}

int rw_update_average(double *restrict out, const double *const *depths, const double *weights,
                      size_t nd, size_t n)
{
    if (nd == 0)
        return RW_ERROR(RW_EINPUT, "average of rail distributions: none given");
    double wsum = 0.0;
    for (size_t k = 0; k < nd; k++)
        wsum += weights ? weights[k] : 1.0;
    if (!(wsum > 0.0))
        return RW_ERROR(RW_EINPUT, "average of rail distributions: weights sum to %g", wsum);
    for (size_t i = 0; i < n; i++)
        out[i] = 0.0;
    for (size_t k = 0; k < nd; k++) {
        double w = (weights ? weights[k] : 1.0) / wsum; /* 004 Fig. 8: mean of the virtual rails */
        const double *restrict dk = depths[k];
        for (size_t i = 0; i < n; i++)
            out[i] += w * dk[i];
    }
    return 0;
}
