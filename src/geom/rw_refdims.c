/* railwear — reference dimensions Sh, Sd, qR (EN 15313) and Hb, Lbe, Qr (004 §5). */
#include "railwear/refdims.h"

#include <math.h>
#include <stddef.h>

#include "railwear/error.h"
#include "railwear/roots.h"

#define SCAN_STEP 2.5e-5 /* m: scan step along the flank when looking for a level */

static int z_of_s(void *ctx, double s, double *z)
{
    rw_profile_eval(ctx, s, NULL, z, NULL, NULL, NULL);
    return 0;
}

/* Lowest point of the wheel (flange vertex), refined inside its spline segment.
 * Returns 0 when it is an interior minimum, 1 when it lies at a profile end. */
static int vertex(const rw_profile *p, double *yv, double *zv)
{
    size_t n = rw_profile_n(p), k = 0;
    const double *z = rw_profile_z(p), *s = rw_profile_s(p);
    for (size_t i = 1; i < n; i++)
        if (z[i] < z[k])
            k = i;
    if (k == 0 || k == n - 1)
        return 1;
    /* Brent's minimum of z(s) over the two neighbouring segments, to 1e-12 m */
    double sm = s[k], zm;
    z_of_s((void *)p, sm, &zm);
    rw_bracket_tol tol = {.xabs = 1e-12, .max_iter = 80};
    rw_min_brent_in(z_of_s, (void *)p, s[k - 1], sm, zm, s[k + 1], &tol, &sm, &zm);
    rw_profile_eval(p, sm, yv, zv, NULL, NULL, NULL);
    return 0;
}

typedef struct level_ctx {
    const rw_profile *p;
    rw_profile_cursor cur;
    double zl;
} level_ctx;

static int level_f(void *ctx, double y, double *f)
{
    level_ctx *c = ctx;
    rw_profile_z_at_y_cursor(c->p, &c->cur, y, f, NULL, NULL);
    *f -= c->zl;
    return 0;
}

/* First y in (y0, y1] (scanning from y0 towards y1) where the surface z(y) reaches
 * level zl; NaN when it does not. */
static double level_y(const rw_profile *p, double y0, double y1, double zl)
{
    level_ctx c = {p, RW_PROFILE_CURSOR_INIT, zl};
    double dir = y1 > y0 ? 1.0 : -1.0, ya = y0, za;
    if (rw_profile_z_at_y_cursor(p, &c.cur, ya, &za, NULL, NULL) != 0)
        return NAN;
    double fa = za - zl;
    if (fa == 0.0)
        return ya;
    size_t nstep = (size_t)ceil(fabs(y1 - y0) / SCAN_STEP);
    for (size_t k = 1; k <= nstep; k++) {
        double yb = (k == nstep) ? y1 : y0 + dir * SCAN_STEP * (double)k, zb;
        if (rw_profile_z_at_y_cursor(p, &c.cur, yb, &zb, NULL, NULL) != 0)
            return NAN;
        double fb = zb - zl;
        if ((fa < 0) != (fb < 0) || fb == 0.0) {
            /* Brent's root in the scan step, to 1e-12 m */
            rw_bracket_tol tol = {.xabs = 1e-12, .max_iter = 60};
            double yl, fl;
            int rc = rw_root_brent(level_f, &c, fmin(ya, yb), fmax(ya, yb), &tol, &yl, &fl);
            return rc == RW_BRACKET_CONVERGED || rc == RW_BRACKET_MAXITER ? yl : NAN;
        }
        ya = yb;
        fa = fb;
    }
    return NAN;
}

/* The three quotas for a reference point at distance ref from the inner face. */
static void quotas(const rw_profile *p, double y_if, double ref, double yv, double zv,
                   double *h, double *thick, double *slope)
{
    double ymin, ymax, yr = y_if + ref, zr;
    *h = *thick = *slope = NAN;
    rw_profile_y_range(p, &ymin, &ymax);
    if (yr < ymin || yr > ymax || !(yv > y_if - 1e-9 && yv < yr))
        return;
    if (rw_profile_z_at_y(p, yr, &zr, NULL, NULL) != 0)
        return;
    double hh = zr - zv;
    if (!(hh > 0.002)) /* no flange: the slope quota needs 2 mm of flank below the vertex */
        return;
    *h = hh;
    /* front flank, from the vertex towards the reference point */
    double y10 = level_y(p, yv, yr, zr - 0.010);
    double y2 = level_y(p, yv, yr, zv + 0.002);
    if (isfinite(y10))
        *thick = y10 - y_if;
    if (isfinite(y10) && isfinite(y2))
        *slope = y10 - y2;
}

int rw_refdims_compute_at(rw_refdims *out, const rw_profile *p, double inner_face)
{
    out->Sh = out->Sd = out->qR = out->Hb = out->Lbe = out->Qr = NAN;
    out->vertex_y = out->vertex_z = NAN;
    if (rw_profile_kind_of(p) != RW_PROFILE_WHEEL)
        return RW_ERROR(RW_EINPUT, "reference dimensions: '%s' is not a wheel profile",
                        rw_profile_name(p));
    if (!isfinite(inner_face) || inner_face <= 0.0)
        return RW_ERROR(RW_EINPUT, "reference dimensions: inner-face distance %g m is invalid",
                        inner_face);
    double yv, zv;
    if (vertex(p, &yv, &zv) != 0)
        return 0; /* lowest point at an end: no flange */
    out->vertex_y = yv;
    out->vertex_z = zv;
    double y_if = -inner_face;
    quotas(p, y_if, RW_REFDIMS_TAPE_OFFSET, yv, zv, &out->Sh, &out->Sd, &out->qR);
    quotas(p, y_if, RW_REFDIMS_C_OFFSET, yv, zv, &out->Hb, &out->Lbe, &out->Qr);
    return 0;
}

int rw_refdims_compute(rw_refdims *out, const rw_profile *p)
{
    return rw_refdims_compute_at(out, p, rw_profile_inner_face(p));
}

const char *rw_refdims_zone_name(int zone)
{
    static const char *const names[] = {"tread", "flange_root", "flange", "flange_tip"};
    return (zone >= 0 && zone < RW_REFDIMS_NZONES) ? names[zone] : "none";
}

int rw_refdims_wheel_zone(const rw_profile *wheel, double vertex_y, double s)
{
    double y, z, ny, nz;
    rw_profile_eval(wheel, s, &y, &z, &ny, &nz, NULL);
    if (isfinite(vertex_y) && fabs(y - vertex_y) <= 3e-3)
        return RW_REFDIMS_ZONE_FLANGE_TIP;
    double slope = atan2(fabs(ny), fabs(nz));
    if (slope > M_PI / 4)
        return RW_REFDIMS_ZONE_FLANGE;
    if (slope > 10.0 * M_PI / 180.0 && y < 0)
        return RW_REFDIMS_ZONE_FLANGE_ROOT;
    return RW_REFDIMS_ZONE_TREAD;
}
