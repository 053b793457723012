/* railwear — rigid wheel–rail contact geometry (see include/railwear/wrgeom.h).
 * Distance method (004 §2) on the wheel trace curve (002 §2.1). */
#include "railwear/wrgeom.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/roots.h"

#define MAX_CAND 48         /* local minima kept during one scan */
#define ROLL_TOL 1e-12      /* |G_left - G_right| at convergence, m */
#define ROLL_MAXIT 200
#define RAIL_TABLE_STEP 0.02e-3 /* m, rail surface table for the scan */

typedef struct side_geom {
    rw_profile *wheel;      /* wheel profile (own frame) */
    rw_profile *rail_in;    /* rail as passed in */
    rw_profile *rail;       /* rail after inclination */
    double rail_ymin, rail_ymax;
    double rail_off;        /* track |y| of the rail frame origin */
    /* rail surface z(y), dz/dy on a uniform grid for the scan (cubic Hermite) */
    size_t rn;
    double rh;
    double *rz, *rdz;
    double wheel_off;       /* body |y| of the wheel reference point */
    double r0;
    /* wheel surface sampled for the scan */
    size_t ns;
    double u0, du;
    double *zw, *dzw;
} side_geom;

struct rw_wrgeom {
    rw_wrgeom_params par;
    side_geom side[2];
    double z_ref;           /* axle height at y = 0, yaw = 0 */
};

/* Pose of the wheelset: trig of yaw and roll and the derived body axes. */
typedef struct pose {
    double y, psi, phi;
    double ax, ay, az;      /* axle direction R e_y */
    double ex_x, ex_y;      /* R e_x (z component 0) */
    double ez_x, ez_y, ez_z;/* R e_z */
    double alpha, rho;      /* d_x = rho sin(theta - alpha) */
    double sa, ca;          /* sin, cos of alpha */
    int yawed;
} pose;

typedef struct cand {
    double u, g;            /* wheel lateral coordinate, separation at z_c = 0 */
    size_t i;               /* sample index */
    double left_barrier;    /* highest sample between the previous candidate and this one */
} cand;

static const double SGN[2] = {1.0, -1.0};

static void pose_init(pose *p, double y, double psi, double phi)
{
    double cps = cos(psi), sps = sin(psi), cph = cos(phi), sph = sin(phi);
    p->y = y;
    p->psi = psi;
    p->phi = phi;
    /* R = Rz(psi) Rx(phi) */
    p->ax = -sps * cph;
    p->ay = cps * cph;
    p->az = sph;
    p->ex_x = cps;
    p->ex_y = sps;
    p->ez_x = sps * sph;
    p->ez_y = -cps * sph;
    p->ez_z = cph;
    p->alpha = atan2(p->ez_x, p->ex_x);
    p->rho = hypot(p->ez_x, p->ex_x);
    p->sa = sin(p->alpha);
    p->ca = cos(p->alpha);
    p->yawed = psi != 0.0;
}

/* Trace-curve point of wheel circle u (wheel surface zw, slope dzw) in the track
 * frame with the axle centre at height 0: the point of the circle where the wheel
 * normal lies in the cross-section (002 §2.1).  Returns the longitudinal offset
 * from the wheel centre in *px. */
static inline void trace_point(const side_geom *sg, int s, const pose *p, double u, double zw,
                               double dzw, double *py, double *pz, double *px)
{
    double sg_ = SGN[s];
    double b = sg_ * (sg->wheel_off + u);
    double r = sg->r0 - zw;
    double dy, dz, dx;
    if (p->yawed) {
        double drdb = -sg_ * dzw;
        double k = drdb * p->ax;
        double q = k / p->rho;
        double cq, st, ct;
        if (q > 1.0)
            q = 1.0;
        if (q < -1.0)
            q = -1.0;
        /* theta = alpha + asin(q), the solution near the bottom of the circle */
        cq = sqrt(1.0 - q * q);
        st = p->sa * cq + p->ca * q;
        ct = p->ca * cq - p->sa * q;
        /* d = sin(th) R e_x - cos(th) R e_z */
        dx = st * p->ex_x - ct * p->ez_x;
        dy = st * p->ex_y - ct * p->ez_y;
        dz = -ct * p->ez_z;
    } else {
        dx = 0.0;
        dy = -p->ez_y;
        dz = -p->ez_z;
    }
    *py = p->y + b * p->ay + r * dy;
    *pz = b * p->az + r * dz;
    *px = r * dx;
}

/* Rail surface from the Hermite table (scan only; refinement uses the spline). */
static inline double rail_fast(const side_geom *sg, double yr)
{
    double f = (yr - sg->rail_ymin) / sg->rh, t, t2, t3, h00, h10, h01, h11;
    size_t i;
    if (f < 0.0)
        f = 0.0;
    i = (size_t)f;
    if (i >= sg->rn - 1)
        i = sg->rn - 2;
    t = f - (double)i;
    t2 = t * t;
    t3 = t2 * t;
    h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    h10 = t3 - 2.0 * t2 + t;
    h01 = -2.0 * t3 + 3.0 * t2;
    h11 = t3 - t2;
    return h00 * sg->rz[i] + h10 * sg->rh * sg->rdz[i] + h01 * sg->rz[i + 1] +
           h11 * sg->rh * sg->rdz[i + 1];
}

/* Vertical separation at wheel coordinate u (exact evaluation); NAN off the rail. */
static double sep_exact(const side_geom *sg, int s, const pose *p, double u, rw_profile_cursor *rc)
{
    double zw, dzw, py, pz, px, yr, zr;
    rw_profile_z_at_y(sg->wheel, u, &zw, &dzw, NULL);
    trace_point(sg, s, p, u, zw, dzw, &py, &pz, &px);
    yr = SGN[s] * py - sg->rail_off;
    if (yr < sg->rail_ymin || yr > sg->rail_ymax)
        return NAN;
    rw_profile_z_at_y_cursor(sg->rail, rc, yr, &zr, NULL, NULL);
    return pz - zr;
}

/* Separation from the scan tables (wheel and rail cubic Hermite): for the first
 * phase of the refinement. */
static double sep_fast(const side_geom *sg, int s, const pose *p, double u)
{
    double f = (u - sg->u0) / sg->du, t, t2, t3, zw, dzw, py, pz, px, yr;
    size_t i;
    if (f < 0.0)
        f = 0.0;
    i = (size_t)f;
    if (i >= sg->ns - 1)
        i = sg->ns - 2;
    t = f - (double)i;
    t2 = t * t;
    t3 = t2 * t;
    zw = (2.0 * t3 - 3.0 * t2 + 1.0) * sg->zw[i] + (t3 - 2.0 * t2 + t) * sg->du * sg->dzw[i] +
         (-2.0 * t3 + 3.0 * t2) * sg->zw[i + 1] + (t3 - t2) * sg->du * sg->dzw[i + 1];
    dzw = ((6.0 * t2 - 6.0 * t) * sg->zw[i] + (-6.0 * t2 + 6.0 * t) * sg->zw[i + 1]) / sg->du +
          (3.0 * t2 - 4.0 * t + 1.0) * sg->dzw[i] + (3.0 * t2 - 2.0 * t) * sg->dzw[i + 1];
    trace_point(sg, s, p, u, zw, dzw, &py, &pz, &px);
    yr = SGN[s] * py - sg->rail_off;
    if (yr < sg->rail_ymin || yr > sg->rail_ymax)
        return NAN;
    return pz - rail_fast(sg, yr);
}

/* Brent's minimiser (golden section + parabolic steps) on [a, b] of the exact
 * separation (exact = 1) or of the table one (exact = 0).  Not rw_min_brent: GSL's
 * Brent steps no less than 1.5e-8 |u| (about 1e-9 m here), above the 1e-10 m the
 * exact phase asks for, so it runs to max_iter; on it rw_wrgeom_solve took 3 to 4
 * times as long and contact points moved by up to 1.3e-5 mm. */
static double brent_min(const side_geom *sg, int s, const pose *p, double a, double b, double x0,
                        double f0, double *fmin, rw_profile_cursor *rc, int exact, double tol)
{
    const double cgold = 0.3819660112501051;
    double x = x0, w = x0, v = x0, fx = f0, fw = f0, fv = f0;
    double d = 0.0, e = 0.0;
    int it;
    for (it = 0; it < 80; ++it) {
        double xm = 0.5 * (a + b);
        double tol1 = tol + 1e-12 * fabs(x), tol2 = 2.0 * tol1;
        double u, fu;
        if (fabs(x - xm) <= tol2 - 0.5 * (b - a))
            break;
        if (fabs(e) > tol1) {
            double r = (x - w) * (fx - fv);
            double q = (x - v) * (fx - fw);
            double pp = (x - v) * q - (x - w) * r;
            double etemp;
            q = 2.0 * (q - r);
            if (q > 0.0)
                pp = -pp;
            q = fabs(q);
            etemp = e;
            e = d;
            if (fabs(pp) >= fabs(0.5 * q * etemp) || pp <= q * (a - x) || pp >= q * (b - x)) {
                e = (x >= xm) ? a - x : b - x;
                d = cgold * e;
            } else {
                d = pp / q;
                u = x + d;
                if (u - a < tol2 || b - u < tol2)
                    d = (xm - x >= 0.0) ? tol1 : -tol1;
            }
        } else {
            e = (x >= xm) ? a - x : b - x;
            d = cgold * e;
        }
        u = (fabs(d) >= tol1) ? x + d : x + ((d >= 0.0) ? tol1 : -tol1);
        fu = exact ? sep_exact(sg, s, p, u, rc) : sep_fast(sg, s, p, u);
        if (isnan(fu))
            fu = DBL_MAX;
        if (fu <= fx) {
            if (u >= x)
                a = x;
            else
                b = x;
            v = w;
            fv = fw;
            w = x;
            fw = fx;
            x = u;
            fx = fu;
        } else {
            if (u < x)
                a = u;
            else
                b = u;
            if (fu <= fw || w == x) {
                v = w;
                fv = fw;
                w = u;
                fw = fu;
            } else if (fu <= fv || v == x || v == w) {
                v = u;
                fv = fu;
            }
        }
    }
    *fmin = fx;
    return x;
}

/* Push a local minimum, merging it with the previous one when the maximum
 * between them is not prominent enough (keeps the lower). */
static void cand_push(cand *c, int *nc, cand nw, double running_max, double prom)
{
    nw.left_barrier = running_max;
    while (*nc > 0) {
        cand *last = &c[*nc - 1];
        double hi = last->g > nw.g ? last->g : nw.g;
        if (nw.left_barrier - hi >= prom)
            break;
        /* merge */
        if (last->g <= nw.g)
            return; /* keep last; the barrier to the next one continues to grow */
        nw.left_barrier = last->left_barrier > nw.left_barrier ? last->left_barrier : nw.left_barrier;
        (*nc)--;
    }
    if (*nc == MAX_CAND) {
        /* full: drop the highest candidate */
        int k, worst = 0;
        for (k = 1; k < *nc; ++k)
            if (c[k].g > c[worst].g)
                worst = k;
        if (c[worst].g <= nw.g)
            return;
        memmove(&c[worst], &c[worst + 1], (size_t)(*nc - worst - 1) * sizeof *c);
        (*nc)--;
    }
    c[(*nc)++] = nw;
}

/* Scan one side: all refined local minima of the separation (axle height 0) with
 * value <= best + keep.  Returns the number of minima (sorted by g), 0 if the
 * wheel is nowhere above the rail. */
static int side_minima(const side_geom *sg, int s, const pose *p, double keep, double prom,
                       cand *out)
{
    cand c[MAX_CAND];
    int nc = 0, k, nout = 0;
    size_t i;
    rw_profile_cursor rc = RW_PROFILE_CURSOR_INIT;
    double g2 = NAN, g1 = NAN, running_max = INFINITY;
    double gbest = INFINITY, refine_margin;
    size_t ibest = 0, i_lo, i_hi;
    /* only the part of the wheel above the rail: yr ~ u + sgn y + wheel_off - rail_off
     * within r |phi| + |b psi^2| (margin 2 mm) */
    {
        double shift = SGN[s] * p->y + sg->wheel_off - sg->rail_off;
        double m = sg->r0 * fabs(p->phi) + fabs(p->psi) * (sg->r0 + 0.1) + 2e-3;
        double ulo = sg->rail_ymin - shift - m, uhi = sg->rail_ymax - shift + m;
        i_lo = ulo > sg->u0 ? (size_t)((ulo - sg->u0) / sg->du) : 0;
        i_hi = uhi > sg->u0 ? (size_t)((uhi - sg->u0) / sg->du) + 2 : 0;
        if (i_hi > sg->ns)
            i_hi = sg->ns;
    }
    for (i = i_lo; i < i_hi; ++i) {
        double u = sg->u0 + (double)i * sg->du;
        double py, pz, px, yr, g0;
        trace_point(sg, s, p, u, sg->zw[i], sg->dzw[i], &py, &pz, &px);
        yr = SGN[s] * py - sg->rail_off;
        if (yr < sg->rail_ymin || yr > sg->rail_ymax) {
            g2 = g1 = NAN;
            running_max = INFINITY;
            continue;
        }
        g0 = pz - rail_fast(sg, yr);
        if (g0 < gbest) {
            gbest = g0;
            ibest = i;
        }
        if (!isnan(g1) && !isnan(g2) && g1 <= g2 && g1 < g0) {
            cand nw = {sg->u0 + (double)(i - 1) * sg->du, g1, i - 1, 0.0};
            cand_push(c, &nc, nw, running_max, prom);
            running_max = g1;
        }
        if (!isnan(g1) && g1 > running_max)
            running_max = g1;
        g2 = g1;
        g1 = g0;
    }
    if (!isfinite(gbest))
        return 0;
    {
        /* the smallest sampled separation may lie at the end of a run (the end of the
           rail or of the wheel profile: a corner contact) rather than at an interior
           minimum; it is then a candidate of its own */
        int near = 0;
        for (k = 0; k < nc; ++k)
            near |= c[k].g <= gbest + 5e-5;
        if (!near && nc < MAX_CAND) {
            cand nw = {sg->u0 + (double)ibest * sg->du, gbest, ibest, INFINITY};
            c[nc++] = nw;
        }
    }
    /* refine the candidates that may end up within `keep` of the best one; the
     * sampled value exceeds the true minimum by at most ~g'' du^2 / 8 */
    refine_margin = keep + 5e-5;
    for (k = 0; k < nc; ++k) {
        double a, b, fm, um;
        if (c[k].g > gbest + refine_margin)
            continue;
        a = c[k].u - sg->du;
        b = c[k].u + sg->du;
        /* phase 1 on the tables, phase 2 exact in a window that widens while the
         * minimum sits on its edge (flat, conformal minima) */
        um = brent_min(sg, s, p, a, b, c[k].u, c[k].g, &fm, &rc, 0, 1e-9);
        {
            double w = 4e-6, u1 = um, f1;
            f1 = sep_exact(sg, s, p, u1, &rc);
            if (isnan(f1))
                f1 = DBL_MAX;
            for (;;) {
                double lo = u1 - w > a ? u1 - w : a, hi = u1 + w < b ? u1 + w : b;
                um = brent_min(sg, s, p, lo, hi, u1, f1, &fm, &rc, 1, 1e-10);
                if ((um - lo > 0.05 * w && hi - um > 0.05 * w) || (lo <= a && hi >= b))
                    break;
                u1 = um;
                f1 = fm;
                w *= 8.0;
            }
        }
        out[nout] = c[k];
        out[nout].u = um;
        out[nout].g = fm;
        nout++;
    }
    /* sort by separation */
    for (k = 1; k < nout; ++k) {
        cand t = out[k];
        int j = k - 1;
        while (j >= 0 && out[j].g > t.g) {
            out[j + 1] = out[j];
            --j;
        }
        out[j + 1] = t;
    }
    /* two neighbouring sample minima may refine to the same point: keep the lower */
    for (k = 1; k < nout; ++k) {
        int j, dup = 0;
        for (j = 0; j < k && !dup; ++j)
            dup = fabs(out[k].u - out[j].u) < 0.25 * sg->du;
        if (dup) {
            memmove(&out[k], &out[k + 1], (size_t)(nout - k - 1) * sizeof *out);
            nout--;
            k--;
        }
    }
    /* drop the ones now beyond keep */
    while (nout > 1 && out[nout - 1].g > out[0].g + keep)
        nout--;
    return nout;
}

/* Smallest separation of side s (axle height 0) for a pose; NAN if none. */
static double side_gmin(const side_geom *sg, int s, const pose *p, double prom)
{
    cand out[MAX_CAND];
    int n = side_minima(sg, s, p, 0.0, prom, out);
    return n > 0 ? out[0].g : NAN;
}

/* Smallest separation of side s and its rate of change with the roll:
 * rotating by d phi about x lifts the point by +-b d phi and moves it sideways by
 * r d phi along a rail of slope tan(delta), so dG/dphi = sgn (b - r tan(delta)). */
static double side_gmin_slope(const side_geom *sg, int s, const pose *p, double prom,
                              double *dg_dphi)
{
    cand out[MAX_CAND];
    int n = side_minima(sg, s, p, 0.0, prom, out);
    double zw, dzw, py, pz, px, yr, dzr, b, r;
    if (n <= 0)
        return NAN;
    rw_profile_z_at_y(sg->wheel, out[0].u, &zw, &dzw, NULL);
    trace_point(sg, s, p, out[0].u, zw, dzw, &py, &pz, &px);
    yr = SGN[s] * py - sg->rail_off;
    rw_profile_z_at_y(sg->rail, yr, NULL, &dzr, NULL);
    b = sg->wheel_off + out[0].u;
    r = sg->r0 - zw;
    *dg_dphi = SGN[s] * (b - r * dzr);
    return out[0].g;
}

/* Roll from the constraint f(phi) = G_left(phi) - G_right(phi) = 0 (both wheels on
 * their rails; 004 §2).  Safeguarded Newton with the analytic slope; the bracket,
 * once found, is kept and bisected when a Newton step leaves it. */
static int solve_roll(const rw_wrgeom *g, double y, double psi, double phi0, double *phi_out,
                      double *zc_out)
{
    const double prom = g->par.min_prominence;
    const double base = g->side[0].wheel_off + g->side[1].wheel_off;
    double phi = phi0, lo = -INFINITY, hi = INFINITY, gl = NAN, gr = NAN;
    pose p;
    int it;
    for (it = 0; it < ROLL_MAXIT; ++it) {
        double sl, sr, f, fp, next;
        pose_init(&p, y, psi, phi);
        gl = side_gmin_slope(&g->side[0], 0, &p, prom, &sl);
        gr = side_gmin_slope(&g->side[1], 1, &p, prom, &sr);
        if (isnan(gl) || isnan(gr))
            return RW_ERROR(RW_ENUMERIC, "no wheel-rail contact at y = %.4f mm, yaw = %.4f mrad, "
                            "roll = %.4f mrad", y * 1e3, psi * 1e3, phi * 1e3);
        f = gl - gr;
        if (fabs(f) < ROLL_TOL)
            break;
        if (f < 0.0)
            lo = phi > lo ? phi : lo;
        else
            hi = phi < hi ? phi : hi;
        fp = sl - sr;
        if (!(fp > 0.05 * base))
            fp = 0.05 * base; /* flange contact near 72 deg: keep the step finite */
        next = phi - f / fp;
        if (next - phi > 0.02)
            next = phi + 0.02;
        if (next - phi < -0.02)
            next = phi - 0.02;
        if (isfinite(lo) && isfinite(hi) && (next <= lo || next >= hi))
            next = 0.5 * (lo + hi);
        /* a bracket this narrow with f still not zero is a jump of f: one side switches
           between two contact points there (three-point contact, e.g. tread and the back
           of the flange on a grooved rail's check lip); the jump is the solution */
        if (isfinite(lo) && isfinite(hi) && hi - lo < 1e-10)
            break;
        phi = next;
    }
    if (it == ROLL_MAXIT)
        return RW_ERROR(RW_ENUMERIC, "roll angle did not converge at y = %.4f mm, yaw = %.4f mrad",
                        y * 1e3, psi * 1e3);
    *zc_out = -0.5 * (gl + gr);
    *phi_out = phi;
    return 0;
}

/* Fill one contact point from a refined minimum. */
static void fill_point(const rw_wrgeom *g, int s, const pose *p, double zc, const cand *cd,
                       double g0, rw_wrgeom_point *pt)
{
    const side_geom *sg = &g->side[s];
    double zw, dzw, py, pz, px, yr, zr, dzr, sr, sw, kw, kr, yin;
    double incl = atan(g->par.inclination);
    rw_profile_z_at_y(sg->wheel, cd->u, &zw, &dzw, NULL);
    trace_point(sg, s, p, cd->u, zw, dzw, &py, &pz, &px);
    yr = SGN[s] * py - sg->rail_off;
    rw_profile_z_at_y(sg->rail, yr, &zr, &dzr, NULL);
    rw_profile_arc_at_y(sg->wheel, cd->u, &sw);
    rw_profile_eval(sg->wheel, sw, NULL, NULL, NULL, NULL, &kw);
    /* rail point back in the frame of the profile passed in: undo the inclination
     * (rotation by +atan(inclination) about the origin) */
    yin = cos(incl) * yr + sin(incl) * zr;
    if (rw_profile_arc_at_y(sg->rail_in, yin, &sr) != 0)
        rw_profile_arc_at_y(sg->rail, yr, &sr);
    rw_profile_eval(sg->rail, sr, NULL, NULL, NULL, NULL, &kr);
    memset(pt, 0, sizeof *pt);
    pt->y_wheel = cd->u;
    pt->s_wheel = sw;
    pt->y_rail = yin;
    pt->s_rail = sr;
    pt->y_track = py;
    pt->z_track = pz + zc;
    pt->x = px;
    pt->rolling_radius = sg->r0 - zw;
    pt->contact_angle = atan(dzr); /* rail normal tilted to the gauge side when z rises outwards */
    pt->curv_wheel = kw;
    pt->curv_rail = kr;
    pt->separation = cd->g - g0;
    if (pt->separation < 0.0)
        pt->separation = 0.0;
    pt->branch = -1;
}

/* Constraint + points with separation <= keep. */
static int solve_state(const rw_wrgeom *g, double y, double psi, double keep, rw_wrgeom_state *out)
{
    double phi = 0.0, zc = 0.0, zs[2];
    pose p;
    int s;
    if (g->par.rigid_roll) {
        RW_CHECK(solve_roll(g, y, psi, 0.0, &phi, &zc));
        zs[0] = zs[1] = zc;
    } else {
        phi = 0.0;
        pose_init(&p, y, psi, 0.0);
        for (s = 0; s < 2; ++s) {
            double gm = side_gmin(&g->side[s], s, &p, g->par.min_prominence);
            if (isnan(gm))
                return RW_ERROR(RW_ENUMERIC, "no wheel-rail contact at y = %.4f mm", y * 1e3);
            zs[s] = -gm;
        }
        zc = 0.5 * (zs[0] + zs[1]);
    }
    pose_init(&p, y, psi, phi);
    memset(out, 0, sizeof *out);
    out->y = y;
    out->yaw = psi;
    out->roll = phi;
    out->z = zc;
    out->lift = zc - g->z_ref;
    for (s = 0; s < 2; ++s) {
        cand mins[MAX_CAND];
        int n = side_minima(&g->side[s], s, &p, keep, g->par.min_prominence, mins), k;
        if (n <= 0)
            return RW_ERROR(RW_ENUMERIC, "no contact on the %s side at y = %.4f mm",
                            s == 0 ? "left" : "right", y * 1e3);
        if (n > RW_WRGEOM_MAX_POINTS)
            n = RW_WRGEOM_MAX_POINTS;
        for (k = 0; k < n; ++k)
            fill_point(g, s, &p, zs[s], &mins[k], mins[0].g, &out->side[s].p[k]);
        out->side[s].n = n;
    }
    out->dr = out->side[0].p[0].rolling_radius - out->side[1].p[0].rolling_radius;
    out->dgamma = out->side[0].p[0].contact_angle - out->side[1].p[0].contact_angle;
    return 0;
}

/* ---- configuration ----------------------------------------------------------------- */

static int check_params(const rw_wrgeom_params *p);

static int schema_validate(void *obj, const char *where)
{
    int rc = check_params((const rw_wrgeom_params *)obj);
    if (rc < 0)
        rw_error_prefix("%s: ", where);
    return rc;
}

#define WGK(f) offsetof(rw_wrgeom_params, f)
static const rw_cfg_key wrgeom_keys[] = {
    {.name = "gauge", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 500, .max = 3000,
     .def = "1435", .offset = WGK(gauge), .help = "track gauge, measured gauge_height below the rail top"},
    {.name = "gauge_height", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 0, .max = 50,
     .def = "14", .offset = WGK(gauge_height), .help = "depth of the gauge points below the rail top"},
    {.name = "inclination", .type = RW_CFG_DOUBLE, .unit = "-", .min = -0.2, .max = 0.2,
     .def = "0.025", .offset = WGK(inclination),
     .help = "rail cant as a slope (1:40 = 0.025, 1:20 = 0.05); 0 when the rail files contain it"},
    {.name = "flange_back", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 300, .max = 3000,
     .def = "1360", .offset = WGK(flange_back), .help = "distance between the wheels' inner faces"},
    {.name = "wheel_radius_left", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 50,
     .max = 2000, .def = "460", .offset = WGK(r0_left),
     .help = "left wheel radius at its reference (tape) circle"},
    {.name = "wheel_radius_right", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 50,
     .max = 2000, .def = "460", .offset = WGK(r0_right),
     .help = "right wheel radius at its reference (tape) circle"},
    {.name = "sep_max", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 0, .max = 10,
     .def = "0.2", .offset = WGK(sep_max),
     .help = "secondary contact points are reported up to this vertical separation"},
    {.name = "table_sep", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 0, .max = 20,
     .def = "2", .offset = WGK(table_sep),
     .help = "separation up to which tables keep points to follow branches (>= sep_max)"},
    {.name = "scan_step", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 0.001, .max = 2,
     .def = "0.25", .offset = WGK(scan_step), .help = "sampling step of the separation function"},
    {.name = "min_prominence", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 0,
     .max = 1, .def = "0.002", .offset = WGK(min_prominence),
     .help = "depth below the neighbouring maximum for a separate contact point"},
    {.name = "rigid_roll", .type = RW_CFG_BOOL, .def = "true", .offset = WGK(rigid_roll),
     .help = "roll from the two-sided constraint (false: no roll, as the EN 15302 benchmark dr)"},
};
#undef WGK

const rw_cfg_schema rw_wrgeom_schema = RW_CFG_SCHEMA("contact_geometry", rw_wrgeom_params,
                                                     wrgeom_keys, schema_validate);

/* ---- construction ------------------------------------------------------------------ */

static int neg_z(void *ctx, double s, double *f)
{
    double z;
    rw_profile_eval(ctx, s, NULL, &z, NULL, NULL, NULL);
    *f = -z;
    return 0;
}

/* Gauge point of an (inclined) rail: first point on the gauge side gauge_height
 * below the highest point.  Returns its lateral coordinate. */
static int rail_gauge_point(const rw_profile *rail, double h, double *y_out)
{
    size_t n = rw_profile_n(rail), i, itop = 0;
    const double *z = rw_profile_z(rail), *s = rw_profile_s(rail);
    double ztop, sa, sb, target;
    int it;
    for (i = 1; i < n; ++i)
        if (z[i] > z[itop])
            itop = i;
    /* refine the top on the spline: Brent's minimum of -z over the neighbouring knots */
    {
        double st = s[itop], fz;
        rw_bracket_tol tol = {.xabs = 1e-12, .max_iter = 100};
        neg_z((void *)rail, st, &fz);
        rw_min_brent_in(neg_z, (void *)rail, s[itop > 0 ? itop - 1 : 0], st, fz, s[itop + 1 < n ? itop + 1 : n - 1],
                        &tol, &st, &fz);
        ztop = -fz;
    }
    target = ztop - h;
    for (i = itop; i > 0 && z[i - 1] >= target; --i)
        ;
    if (i == 0)
        return RW_ERROR(RW_EINPUT, "rail profile '%s' does not reach %.1f mm below its top on the "
                        "gauge side", rw_profile_name(rail), h * 1e3);
    sa = s[i - 1];
    sb = s[i];
    for (it = 0; it < 200 && sb - sa > 1e-13; ++it) {
        double m = 0.5 * (sa + sb), zm;
        rw_profile_eval(rail, m, NULL, &zm, NULL, NULL, NULL);
        if (zm < target)
            sa = m;
        else
            sb = m;
    }
    rw_profile_eval(rail, 0.5 * (sa + sb), y_out, NULL, NULL, NULL, NULL);
    return 0;
}

static void side_clear(side_geom *sg)
{
    rw_profile_free(sg->wheel);
    rw_profile_free(sg->rail_in);
    rw_profile_free(sg->rail);
    free(sg->zw);
    free(sg->dzw);
    free(sg->rz);
    free(sg->rdz);
    memset(sg, 0, sizeof *sg);
}

/* Sample the wheel surface for the scan. */
static int side_sample_wheel(side_geom *sg, double step)
{
    double ymin, ymax;
    size_t i, n;
    rw_profile_cursor cur = RW_PROFILE_CURSOR_INIT;
    rw_profile_y_range(sg->wheel, &ymin, &ymax);
    n = (size_t)floor((ymax - ymin) / step) + 1;
    if (n < 3)
        return RW_ERROR(RW_EINPUT, "wheel profile '%s' is narrower than three scan steps",
                        rw_profile_name(sg->wheel));
    free(sg->zw);
    free(sg->dzw);
    sg->zw = malloc(n * sizeof *sg->zw);
    sg->dzw = malloc(n * sizeof *sg->dzw);
    if (!sg->zw || !sg->dzw)
        return RW_ERROR(RW_ENOMEM, "wheel scan samples (%zu)", n);
    sg->ns = n;
    sg->u0 = ymin;
    sg->du = step;
    for (i = 0; i < n; ++i)
        rw_profile_z_at_y_cursor(sg->wheel, &cur, ymin + (double)i * step, &sg->zw[i], &sg->dzw[i],
                                 NULL);
    return 0;
}

static int side_set_rail(side_geom *sg, const rw_wrgeom_params *par, const rw_profile *rail)
{
    rw_profile *in = NULL, *inc = NULL;
    double ygp;
    int rc = 0;
    if (rw_profile_kind_of(rail) != RW_PROFILE_RAIL)
        return RW_ERROR(RW_EINPUT, "profile '%s' is not a rail profile", rw_profile_name(rail));
    RW_TRY(rw_profile_copy(&in, rail));
    if (par->inclination != 0.0)
        RW_TRY(rw_profile_incline(&inc, rail, par->inclination));
    else
        RW_TRY(rw_profile_copy(&inc, rail));
    RW_TRY(rail_gauge_point(inc, par->gauge_height, &ygp));
    rw_profile_free(sg->rail_in);
    rw_profile_free(sg->rail);
    sg->rail_in = in;
    sg->rail = inc;
    in = inc = NULL;
    rw_profile_y_range(sg->rail, &sg->rail_ymin, &sg->rail_ymax);
    sg->rail_off = 0.5 * par->gauge - ygp;
    {
        rw_profile_cursor cur = RW_PROFILE_CURSOR_INIT;
        size_t i, n = (size_t)ceil((sg->rail_ymax - sg->rail_ymin) / RAIL_TABLE_STEP) + 1;
        if (n < 2)
            n = 2;
        free(sg->rz);
        free(sg->rdz);
        sg->rz = malloc(n * sizeof *sg->rz);
        sg->rdz = malloc(n * sizeof *sg->rdz);
        if (!sg->rz || !sg->rdz) {
            rc = RW_ERROR(RW_ENOMEM, "rail surface table (%zu)", n);
            goto cleanup;
        }
        sg->rn = n;
        sg->rh = (sg->rail_ymax - sg->rail_ymin) / (double)(n - 1);
        for (i = 0; i < n; ++i)
            rw_profile_z_at_y_cursor(sg->rail, &cur, sg->rail_ymin + (double)i * sg->rh,
                                     &sg->rz[i], &sg->rdz[i], NULL);
    }
cleanup:
    rw_profile_free(in);
    rw_profile_free(inc);
    return rc;
}

static int side_set_wheel(side_geom *sg, const rw_wrgeom_params *par, const rw_profile *wheel)
{
    rw_profile *w = NULL;
    double f;
    int rc = 0;
    if (rw_profile_kind_of(wheel) != RW_PROFILE_WHEEL)
        return RW_ERROR(RW_EINPUT, "profile '%s' is not a wheel profile", rw_profile_name(wheel));
    f = rw_profile_inner_face(wheel);
    if (!(f > 0.0) || !isfinite(f))
        return RW_ERROR(RW_EINPUT, "wheel profile '%s' has no inner-face distance",
                        rw_profile_name(wheel));
    RW_TRY(rw_profile_copy(&w, wheel));
    rw_profile_free(sg->wheel);
    sg->wheel = w;
    w = NULL;
    sg->wheel_off = 0.5 * par->flange_back + f;
    RW_TRY(side_sample_wheel(sg, par->scan_step));
cleanup:
    rw_profile_free(w);
    return rc;
}

static int update_reference(rw_wrgeom *g)
{
    rw_wrgeom_state st;
    g->z_ref = 0.0;
    RW_CHECK(solve_state(g, 0.0, 0.0, 0.0, &st));
    g->z_ref = st.z;
    return 0;
}

static int check_params(const rw_wrgeom_params *p)
{
    if (!(p->gauge > 0.5 && p->gauge < 3.0))
        return RW_ERROR(RW_EINPUT, "gauge %g m out of range (0.5, 3)", p->gauge);
    if (!(p->gauge_height >= 0.0 && p->gauge_height < 0.05))
        return RW_ERROR(RW_EINPUT, "gauge_height %g m out of range [0, 0.05)", p->gauge_height);
    if (!(fabs(p->inclination) < 0.2))
        return RW_ERROR(RW_EINPUT, "rail inclination %g out of range (-0.2, 0.2)", p->inclination);
    if (!(p->flange_back > 0.3 && p->flange_back < p->gauge))
        return RW_ERROR(RW_EINPUT, "flange_back %g m must lie in (0.3, gauge)", p->flange_back);
    if (!(p->r0_left > 0.05 && p->r0_right > 0.05 && p->r0_left < 2.0 && p->r0_right < 2.0))
        return RW_ERROR(RW_EINPUT, "wheel radii %g / %g m out of range (0.05, 2)", p->r0_left,
                        p->r0_right);
    if (!(p->sep_max >= 0.0 && p->table_sep >= p->sep_max))
        return RW_ERROR(RW_EINPUT, "need 0 <= sep_max (%g) <= table_sep (%g)", p->sep_max,
                        p->table_sep);
    if (!(p->scan_step >= 1e-6 && p->scan_step <= 2e-3))
        return RW_ERROR(RW_EINPUT, "scan_step %g m out of range [1e-6, 2e-3]", p->scan_step);
    if (!(p->min_prominence >= 0.0))
        return RW_ERROR(RW_EINPUT, "min_prominence %g must be >= 0", p->min_prominence);
    return 0;
}

int rw_wrgeom_new(rw_wrgeom **out, const rw_profile *wheel_left, const rw_profile *wheel_right,
                  const rw_profile *rail_left, const rw_profile *rail_right,
                  const rw_wrgeom_params *par)
{
    static const rw_wrgeom_params def = RW_WRGEOM_PARAMS_INIT;
    rw_wrgeom *g = NULL;
    int rc = 0;
    *out = NULL;
    if (!wheel_left || !wheel_right || !rail_left || !rail_right)
        return RW_ERROR(RW_EINPUT, "wheel-rail geometry needs four profiles");
    if (!par)
        par = &def;
    RW_CHECK(check_params(par));
    g = calloc(1, sizeof *g);
    if (!g)
        return RW_ERROR(RW_ENOMEM, "wheel-rail geometry");
    g->par = *par;
    g->side[0].r0 = par->r0_left;
    g->side[1].r0 = par->r0_right;
    RW_TRY(side_set_wheel(&g->side[0], par, wheel_left));
    RW_TRY(side_set_wheel(&g->side[1], par, wheel_right));
    RW_TRY(side_set_rail(&g->side[0], par, rail_left));
    RW_TRY(side_set_rail(&g->side[1], par, rail_right));
    RW_TRY(update_reference(g));
    *out = g;
    g = NULL;
cleanup:
    rw_wrgeom_free(g);
    return rc;
}

void rw_wrgeom_free(rw_wrgeom *g)
{
    if (!g)
        return;
    side_clear(&g->side[0]);
    side_clear(&g->side[1]);
    free(g);
}

int rw_wrgeom_set_profile(rw_wrgeom *g, int side, rw_profile_kind kind, const rw_profile *p)
{
    if (!g || !p || (side != 0 && side != 1))
        return RW_ERROR(RW_EINPUT, "set_profile: bad side %d or NULL profile", side);
    if (kind == RW_PROFILE_WHEEL)
        RW_CHECK(side_set_wheel(&g->side[side], &g->par, p));
    else if (kind == RW_PROFILE_RAIL)
        RW_CHECK(side_set_rail(&g->side[side], &g->par, p));
    else
        return RW_ERROR(RW_EINPUT, "set_profile: kind must be wheel or rail");
    return update_reference(g);
}

const rw_wrgeom_params *rw_wrgeom_params_of(const rw_wrgeom *g) { return &g->par; }

void rw_wrgeom_rail_origin(const rw_wrgeom *g, double *y_left, double *y_right)
{
    if (y_left)
        *y_left = g->side[0].rail_off;
    if (y_right)
        *y_right = -g->side[1].rail_off;
}

int rw_wrgeom_solve(const rw_wrgeom *g, double y, double yaw, rw_wrgeom_state *out)
{
    const double h = 1e-5;
    rw_wrgeom_state sp, sm;
    RW_CHECK(solve_state(g, y, yaw, g->par.sep_max, out));
    RW_CHECK(solve_state(g, y + h, yaw, 0.0, &sp));
    RW_CHECK(solve_state(g, y - h, yaw, 0.0, &sm));
    out->droll_dy = (sp.roll - sm.roll) / (2.0 * h);
    out->dz_dy = (sp.z - sm.z) / (2.0 * h);
    return 0;
}

/* ---- tables ------------------------------------------------------------------------ */

struct rw_wrgeom_table {
    double y_min, dy;
    size_t ny, nyaw;
    double *yaw;
    double sep_max, jump_tol;
    size_t nfallback;      /* nodes of the last rebuild taken from a neighbour */
    rw_wrgeom_state *node; /* [j * ny + i] */
};

size_t rw_wrgeom_table_fallbacks(const rw_wrgeom_table *t) { return t->nfallback; }

int rw_wrgeom_table_new(rw_wrgeom_table **out, const rw_wrgeom *g, const rw_wrgeom_grid *grid)
{
    static const rw_wrgeom_grid def = RW_WRGEOM_GRID_INIT;
    rw_wrgeom_table *t = NULL;
    size_t j;
    int rc = 0;
    *out = NULL;
    if (!grid)
        grid = &def;
    if (!(grid->dy > 0.0) || !(grid->y_max > grid->y_min))
        return RW_ERROR(RW_EINPUT, "table grid: need y_max > y_min and dy > 0");
    t = calloc(1, sizeof *t);
    if (!t)
        return RW_ERROR(RW_ENOMEM, "wheel-rail table");
    t->y_min = grid->y_min;
    t->dy = grid->dy;
    t->ny = (size_t)floor((grid->y_max - grid->y_min) / grid->dy + 0.5) + 1;
    if (t->ny < 2)
        t->ny = 2;
    t->nyaw = (grid->yaw && grid->nyaw > 0) ? grid->nyaw : 1;
    t->yaw = calloc(t->nyaw, sizeof *t->yaw);
    t->node = calloc(t->ny * t->nyaw, sizeof *t->node);
    if (!t->yaw || !t->node) {
        rc = RW_ERROR(RW_ENOMEM, "wheel-rail table (%zu x %zu nodes)", t->ny, t->nyaw);
        goto cleanup;
    }
    for (j = 0; j < t->nyaw; ++j) {
        t->yaw[j] = (grid->yaw && grid->nyaw > 0) ? grid->yaw[j] : 0.0;
        if (j > 0 && !(t->yaw[j] > t->yaw[j - 1])) {
            rc = RW_ERROR(RW_EINPUT, "table grid: yaw nodes must increase strictly");
            goto cleanup;
        }
    }
    RW_TRY(rw_wrgeom_table_rebuild(t, g));
    *out = t;
    t = NULL;
cleanup:
    rw_wrgeom_table_free(t);
    return rc;
}

void rw_wrgeom_table_free(rw_wrgeom_table *t)
{
    if (!t)
        return;
    free(t->yaw);
    free(t->node);
    free(t);
}

/* Link the points of consecutive y nodes into branches (continuity of the rail
 * and wheel positions). */
static void assign_branches(rw_wrgeom_table *t, size_t j)
{
    int s;
    for (s = 0; s < 2; ++s) {
        int next_id = 0;
        size_t i;
        for (i = 0; i < t->ny; ++i) {
            rw_wrgeom_side *cur = &t->node[j * t->ny + i].side[s];
            int k;
            for (k = 0; k < cur->n; ++k)
                cur->p[k].branch = -1;
            if (i > 0) {
                const rw_wrgeom_side *prev = &t->node[j * t->ny + i - 1].side[s];
                int used[RW_WRGEOM_MAX_POINTS] = {0};
                /* greedy: closest pairs first */
                for (;;) {
                    double best = t->jump_tol;
                    int bk = -1, bq = -1, q;
                    for (k = 0; k < cur->n; ++k) {
                        if (cur->p[k].branch >= 0)
                            continue;
                        for (q = 0; q < prev->n; ++q) {
                            double d1, d2, d;
                            if (used[q])
                                continue;
                            d1 = fabs(cur->p[k].y_rail - prev->p[q].y_rail);
                            d2 = fabs(cur->p[k].y_wheel - prev->p[q].y_wheel);
                            d = d1 > d2 ? d1 : d2;
                            if (d < best) {
                                best = d;
                                bk = k;
                                bq = q;
                            }
                        }
                    }
                    if (bk < 0)
                        break;
                    cur->p[bk].branch = prev->p[bq].branch;
                    used[bq] = 1;
                }
            }
            for (k = 0; k < cur->n; ++k)
                if (cur->p[k].branch < 0)
                    cur->p[k].branch = next_id++;
            /* ids only need to be unique among live branches; next_id keeps them unique */
        }
    }
}

int rw_wrgeom_table_rebuild(rw_wrgeom_table *t, const rw_wrgeom *g)
{
    size_t total = t->ny * t->nyaw, j;
    long k, nk = (long)total;
    t->sep_max = g->par.sep_max;
    t->jump_tol = t->dy * 4.0 > 1e-3 ? t->dy * 4.0 : 1e-3;
    t->nfallback = 0;
#pragma omp parallel for schedule(dynamic, 8)
    for (k = 0; k < nk; ++k) {
        size_t i = (size_t)k % t->ny, jj = (size_t)k / t->ny;
        double y = t->y_min + (double)i * t->dy;
        if (solve_state(g, y, t->yaw[jj], g->par.table_sep, &t->node[k]) < 0)
            t->node[k].side[0].n = 0; /* marks a node without a solution */
    }
    /* A node can lack a solution where the constraint jumps between contact
     * configurations (three-point contact on grooved rails, worn profiles): retry a
     * quarter step beside it, then take the nearest solved neighbour of its row. */
    for (j = 0; j < t->nyaw; ++j) {
        size_t i, nsolved = 0;
        for (i = 0; i < t->ny; ++i) {
            rw_wrgeom_state *st = &t->node[j * t->ny + i];
            if (st->side[0].n > 0) {
                nsolved++;
                continue;
            }
            double y = t->y_min + (double)i * t->dy;
            if (solve_state(g, y + 0.25 * t->dy, t->yaw[j], g->par.table_sep, st) == 0 ||
                solve_state(g, y - 0.25 * t->dy, t->yaw[j], g->par.table_sep, st) == 0) {
                st->y = y;
                t->nfallback++;
                nsolved++;
            } else {
                st->side[0].n = 0;
            }
        }
        if (nsolved == 0)
            return RW_ERROR(RW_ENUMERIC, "contact table: no solution at any lateral shift (yaw = %.4f mrad); "
                            "do the wheels fit the rails (gauge, flange-back distance)?", t->yaw[j] * 1e3);
        for (i = 0; i < t->ny; ++i) {
            rw_wrgeom_state *st = &t->node[j * t->ny + i];
            if (st->side[0].n > 0)
                continue;
            size_t d, src = i;
            for (d = 1; d < t->ny; ++d) {
                if (i >= d && t->node[j * t->ny + i - d].side[0].n > 0) {
                    src = i - d;
                    break;
                }
                if (i + d < t->ny && t->node[j * t->ny + i + d].side[0].n > 0) {
                    src = i + d;
                    break;
                }
            }
            *st = t->node[j * t->ny + src];
            st->y = t->y_min + (double)i * t->dy;
            t->nfallback++;
        }
    }
    for (j = 0; j < t->nyaw; ++j) {
        size_t i;
        assign_branches(t, j);
        for (i = 0; i < t->ny; ++i) {
            rw_wrgeom_state *st = &t->node[j * t->ny + i];
            size_t i0 = i > 0 ? i - 1 : i, i1 = i + 1 < t->ny ? i + 1 : i;
            const rw_wrgeom_state *a = &t->node[j * t->ny + i0], *b = &t->node[j * t->ny + i1];
            st->droll_dy = (b->roll - a->roll) / ((double)(i1 - i0) * t->dy);
            st->dz_dy = (b->z - a->z) / ((double)(i1 - i0) * t->dy);
        }
    }
    return 0;
}

size_t rw_wrgeom_table_ny(const rw_wrgeom_table *t) { return t->ny; }
size_t rw_wrgeom_table_nyaw(const rw_wrgeom_table *t) { return t->nyaw; }

const rw_wrgeom_state *rw_wrgeom_table_node(const rw_wrgeom_table *t, size_t i, size_t j)
{
    if (i >= t->ny || j >= t->nyaw)
        return NULL;
    return &t->node[j * t->ny + i];
}

static void lerp_point(rw_wrgeom_point *o, const rw_wrgeom_point *a, const rw_wrgeom_point *b,
                       double w)
{
    double v = 1.0 - w;
#define L_(f) o->f = v * a->f + w * b->f
    L_(y_wheel);
    L_(s_wheel);
    L_(y_rail);
    L_(s_rail);
    L_(y_track);
    L_(z_track);
    L_(x);
    L_(rolling_radius);
    L_(contact_angle);
    L_(curv_wheel);
    L_(curv_rail);
    L_(separation);
#undef L_
    o->branch = a->branch;
}

/* Main point first (separations re-referenced to it), then by separation, only
 * those within sep_max. */
static void side_finish(rw_wrgeom_side *sd, const rw_wrgeom_point *pts, int n, double sep_max)
{
    int k, m = 0, order[2 * RW_WRGEOM_MAX_POINTS];
    double smin = INFINITY;
    for (k = 0; k < n; ++k) {
        order[k] = k;
        if (pts[k].separation < smin)
            smin = pts[k].separation;
    }
    for (k = 1; k < n; ++k) {
        int t = order[k], j = k - 1;
        while (j >= 0 && pts[order[j]].separation > pts[t].separation) {
            order[j + 1] = order[j];
            --j;
        }
        order[j + 1] = t;
    }
    for (k = 0; k < n && m < RW_WRGEOM_MAX_POINTS; ++k) {
        rw_wrgeom_point p = pts[order[k]];
        p.separation -= smin;
        if (m > 0 && p.separation > sep_max)
            break;
        sd->p[m++] = p;
    }
    sd->n = m;
}

/* y-interpolation within one yaw layer. */
static void lookup_y(const rw_wrgeom_table *t, size_t j, size_t i, double w, rw_wrgeom_state *o)
{
    const rw_wrgeom_state *a = &t->node[j * t->ny + i], *b = &t->node[j * t->ny + i + 1];
    double v = 1.0 - w;
    int s;
    o->roll = v * a->roll + w * b->roll;
    o->z = v * a->z + w * b->z;
    o->lift = v * a->lift + w * b->lift;
    o->droll_dy = (b->roll - a->roll) / t->dy;
    o->dz_dy = (b->z - a->z) / t->dy;
    for (s = 0; s < 2; ++s) {
        rw_wrgeom_point pts[2 * RW_WRGEOM_MAX_POINTS];
        int n = 0, k, q, bused[RW_WRGEOM_MAX_POINTS] = {0};
        const rw_wrgeom_side *sa = &a->side[s], *sb = &b->side[s];
        for (k = 0; k < sa->n; ++k) {
            int found = -1;
            for (q = 0; q < sb->n; ++q)
                if (!bused[q] && sb->p[q].branch == sa->p[k].branch) {
                    found = q;
                    break;
                }
            if (found >= 0) {
                bused[found] = 1;
                lerp_point(&pts[n++], &sa->p[k], &sb->p[found], w);
            } else if (w < 0.5) {
                pts[n++] = sa->p[k]; /* branch ends inside the interval: snap */
            }
        }
        for (q = 0; q < sb->n; ++q)
            if (!bused[q] && w >= 0.5)
                pts[n++] = sb->p[q];
        if (n == 0) {
            /* nothing continues and nothing snapped: take the nearer node */
            const rw_wrgeom_side *src = w < 0.5 ? sa : sb;
            for (k = 0; k < src->n; ++k)
                pts[n++] = src->p[k];
        }
        side_finish(&o->side[s], pts, n, t->sep_max);
    }
}

int rw_wrgeom_table_lookup(const rw_wrgeom_table *t, double y, double yaw, rw_wrgeom_state *out)
{
    int clamped = 0;
    double fy = (y - t->y_min) / t->dy, w;
    size_t i, j = 0;
    double wyaw = 0.0;
    if (fy < 0.0) {
        fy = 0.0;
        clamped = 1;
    }
    if (fy > (double)(t->ny - 1)) {
        fy = (double)(t->ny - 1);
        clamped = 1;
    }
    i = (size_t)fy;
    if (i >= t->ny - 1)
        i = t->ny - 2;
    w = fy - (double)i;
    if (t->nyaw > 1) {
        if (yaw <= t->yaw[0]) {
            clamped |= yaw < t->yaw[0];
            j = 0;
            wyaw = 0.0;
        } else if (yaw >= t->yaw[t->nyaw - 1]) {
            clamped |= yaw > t->yaw[t->nyaw - 1];
            j = t->nyaw - 2;
            wyaw = 1.0;
        } else {
            /* yaw lists are short: linear search */
            while (j + 2 < t->nyaw && t->yaw[j + 1] <= yaw)
                ++j;
            wyaw = (yaw - t->yaw[j]) / (t->yaw[j + 1] - t->yaw[j]);
        }
    }
    lookup_y(t, j, i, w, out);
    if (t->nyaw > 1) {
        rw_wrgeom_state b;
        double v = 1.0 - wyaw;
        int s;
        lookup_y(t, j + 1, i, w, &b);
        out->roll = v * out->roll + wyaw * b.roll;
        out->z = v * out->z + wyaw * b.z;
        out->lift = v * out->lift + wyaw * b.lift;
        out->droll_dy = v * out->droll_dy + wyaw * b.droll_dy;
        out->dz_dy = v * out->dz_dy + wyaw * b.dz_dy;
        for (s = 0; s < 2; ++s) {
            rw_wrgeom_point pts[2 * RW_WRGEOM_MAX_POINTS];
            int n = 0, k, q, bused[RW_WRGEOM_MAX_POINTS] = {0};
            const rw_wrgeom_side *sa = &out->side[s], *sb = &b.side[s];
            for (k = 0; k < sa->n; ++k) {
                int found = -1;
                double best = t->jump_tol;
                for (q = 0; q < sb->n; ++q) {
                    double d = fabs(sb->p[q].y_rail - sa->p[k].y_rail);
                    if (!bused[q] && d < best) {
                        best = d;
                        found = q;
                    }
                }
                if (found >= 0) {
                    bused[found] = 1;
                    lerp_point(&pts[n++], &sa->p[k], &sb->p[found], wyaw);
                } else if (wyaw < 0.5) {
                    pts[n++] = sa->p[k];
                }
            }
            for (q = 0; q < sb->n; ++q)
                if (!bused[q] && wyaw >= 0.5)
                    pts[n++] = sb->p[q];
            if (n == 0) {
                const rw_wrgeom_side *src = wyaw < 0.5 ? sa : sb;
                for (k = 0; k < src->n; ++k)
                    pts[n++] = src->p[k];
            }
            side_finish(&out->side[s], pts, n, t->sep_max);
        }
    }
    out->y = t->y_min + fy * t->dy;
    out->yaw = t->nyaw > 1 ? (1.0 - wyaw) * t->yaw[j] + wyaw * t->yaw[j + 1] : t->yaw[0];
    if (!clamped) {
        out->y = y;
        if (t->nyaw > 1)
            out->yaw = yaw;
    }
    out->dr = out->side[0].p[0].rolling_radius - out->side[1].p[0].rolling_radius;
    out->dgamma = out->side[0].p[0].contact_angle - out->side[1].p[0].contact_angle;
    return clamped;
}
