/* railwear — non-Hertzian normal contact of wheel and rail after Kik and Piotrowski
 * ([KP08], docs/references.md eqs. KP-1 .. KP-7): the contact region from the
 * virtual interpenetration of the undeformed profiles, a semi-elliptic pressure
 * along every strip in the rolling direction, the normal force from the approach.
 *
 * INPUT: the undeformed gap across one contact, sampled along the tangent of the
 *   contact plane (include/railwear/gap.h builds it from two real profiles):
 *   u lateral coordinate in the contact plane, positive towards the field side
 *   (the patch y of fastsim.h), f(u) >= 0 the gap along the common normal, zero at
 *   the contact point, and per sample the rolling radius R(u), the local contact
 *   angle delta(u) (track frame, contact_state.h sign) and the wheel and rail arc
 *   lengths of the two surface points.  Samples are strictly increasing in u.
 *
 * MODEL (per patch):
 *   g(u) = eps * delta0 - f(u) > 0             interpenetration, eps the reduction
 *                                               factor (KP-1; 0.55 in [KP08])
 *   x_l(u) = sqrt(g(u) / A(u)),  A(u) = cos(delta(u)) / (2 R(u))
 *                                               front edge of strip u (KP-2): the
 *                                               wheel circle seen in the contact plane
 *   p(x, u) = (N / S1) sqrt(x_l(u)^2 - x^2)     semi-elliptic along x (KP-3)
 *   S1 = int int sqrt(x_l^2 - x^2) dx du = (pi/2) int x_l(u)^2 du
 *   N  = pi E* delta0 S1 / S2,  S2 = int int sqrt(x_l^2 - x^2) / r dx du    (KP-4)
 *        r the distance from the point of largest interpenetration: the elastic
 *        approach there equals the rigid one (the contact condition of [KP08]);
 *   p_max = N x_l,max / S1 (KP-5).
 *   KP-6 (rule RW_KP_HERTZ_RATIO): in place of one eps, g = eps_y delta0 - f and
 *   x_l = sqrt(kappa g / A), where eps_x = A a^2 / delta and eps_y = B b^2 / delta
 *   (eps_x + eps_y = 1) are Hertz's for the rolling curvature A at the point of
 *   largest interpenetration and the effective lateral curvature of the region,
 *   B_eff = eps_y delta0 / w^2 (w its half-width), kappa = eps_x / eps_y; solved by
 *   fixed point from eps_y = 1/2.  This is the idea of [AC05]'s correction (the
 *   semi-Hertzian region made Hertz's ellipse where the gap is elliptic).
 *   For a Hertzian gap f = B u^2 with constant A the region is the ellipse with
 *   semi-axes sqrt(eps delta0 / A), sqrt(eps delta0 / B); with A = B and eps = 1/2
 *   area, pressure and force are Hertz's exactly (tests/test_kp.c).  [KP08]'s
 *   eps = 0.55 is its compromise over the ellipticities of wheel-rail contact: at
 *   equal force it makes a circular patch 3.2 % wider and p_max 6 % lower.
 *   The region runs from the contact point both ways while g > 0; it also ends at
 *   a hump of the gap (a local maximum more than `prominence` above the minimum
 *   beyond it): another minimum beyond a hump is another contact point with its
 *   own patch, so two patches never overlap.
 *
 * STRIPS: ny strips of equal width over the region [u1, u2] (edges interpolated
 *   between samples); per strip its centre, x_l, peak pressure, R, delta and the
 *   two arc lengths (linear between samples).  The equivalent ellipse (same area,
 *   a/b = x_l,max over the half-width, [KP08] §4) gives FASTSIM its flexibilities.
 *
 * UNITS: SI.  No allocation in the solvers: the caller owns the patch arrays. */
#ifndef RAILWEAR_KP_H
#define RAILWEAR_KP_H

#include <stddef.h>

#include "railwear/config.h"

#define RW_KP_REDUCTION 0.55 /* eps of [KP08] */

/* How the interpenetration is reduced (KP-1, KP-2). */
enum {
    RW_KP_FIXED = 0,        /* one eps in both directions, [KP08] */
    RW_KP_HERTZ_RATIO = 1   /* eps_y laterally and eps_x / eps_y along x from Hertz theory for the
                               effective curvatures of the region (KP-6): an elliptic gap gives
                               Hertz's ellipse and pressure exactly, a conformal one its own shape */
};

typedef struct rw_kp_options {
    int rule;           /* RW_KP_HERTZ_RATIO (default) | RW_KP_FIXED */
    double reduction;   /* eps of RW_KP_FIXED, (0, 1] (0.55) */
    double prominence;  /* a hump this far above the minimum beyond it ends a patch, m (2e-6) */
} rw_kp_options;
#define RW_KP_OPTIONS_INIT { RW_KP_HERTZ_RATIO, RW_KP_REDUCTION, 2e-6 }

/* Which normal-contact model the damage sink and `railwear contact` use. */
enum { RW_CONTACT_HERTZ = 0, RW_CONTACT_KP = 1 };
typedef struct rw_contact_options {
    int model;          /* RW_CONTACT_HERTZ (default) | RW_CONTACT_KP */
    rw_kp_options kp;
} rw_contact_options;
#define RW_CONTACT_OPTIONS_INIT { RW_CONTACT_HERTZ, RW_KP_OPTIONS_INIT }
/* YAML section "contact": model (hertz | kik_piotrowski), reduction, prominence (mm). */
extern const rw_cfg_schema rw_contact_schema;

/* The sampled gap across one contact (arrays of length n, owned by the caller). */
typedef struct rw_kp_gap {
    size_t n;
    const double *u;        /* tangent coordinate, m, strictly increasing */
    const double *f;        /* gap along the normal, m, >= 0 */
    const double *R;        /* rolling radius of the wheel point, m */
    const double *delta;    /* local contact angle, rad */
    const double *s_wheel;  /* arc length of the wheel point, m */
    const double *s_rail;   /* arc length of the rail point, m */
    const double *dRds;     /* d R / d s_wheel at the wheel point (sine of the local slope) */
    int open_lo, open_hi;   /* 1 when the sampling stopped at a window end (not at a hump
                               or above the gap asked for): the region may continue there */
} rw_kp_gap;

/* One patch; the strip arrays (at least ny entries each) are owned by the caller. */
typedef struct rw_kp_patch {
    int ny;                 /* strips in use */
    double dy;              /* strip width, m */
    double *y;              /* strip centre u_j, m (same frame as the gap) */
    double *xl;             /* half-length x_l(u_j), m */
    double *pk;             /* peak pressure of the strip N x_l / S1, Pa */
    double *R, *delta, *s_wheel, *s_rail, *dRds;  /* at the strip centre */
    /* totals */
    double N;               /* normal force, N */
    double approach;        /* delta0, m */
    double u_lo, u_hi;      /* region edges, m */
    double u_max;           /* point of largest interpenetration, m */
    double area;            /* int 2 x_l du, m^2 */
    double p_max;           /* Pa */
    double p_elastic;       /* p_max of the elastic patch carrying N (rw_kp_solve_cut: before the cut), Pa */
    double a_eq, b_eq;      /* equivalent ellipse: a rolling, b lateral, m */
    double eps, kappa;      /* the reduction used: eps (eps_y for KP-6) and x_l's kappa */
    int hit_window;         /* the region reached an open end of the gap sample */
} rw_kp_patch;

/* A patch with strip arrays for up to cap strips (one allocation); NULL when out of memory. */
rw_kp_patch *rw_kp_patch_new(int cap);
void rw_kp_patch_free(rw_kp_patch *p);

/* Patch for a given approach delta0 > 0 (KP-1 .. KP-5): fills every field.  ny strips
 * (1 <= ny <= cap).  N = 0 and ny = 0 when g <= 0 everywhere (delta0 too small). */
int rw_kp_from_approach(rw_kp_patch *out, int ny, const rw_kp_gap *gap, double delta0, double Estar,
                        const rw_kp_options *opt);

/* Patch carrying normal force N > 0: the approach solved from KP-4 (N within 1e-5).
 * guess > 0 starts the search (e.g. the Hertz approach), else one is made up. */
int rw_kp_solve(rw_kp_patch *out, int ny, const rw_kp_gap *gap, double N, double Estar, double guess,
                const rw_kp_options *opt);

/* rw_kp_solve with the pressure cut at the flow pressure p_cut (KP-7, the strip form of
 * HZ-P): where the elastic patch's p_max exceeds p_cut, the approach deepens until the
 * strips, each with its semi-elliptic peak cut to min(pk, p_cut) and its half-length
 * kept, carry N; pk and p_max are then the cut ones, p_elastic the elastic patch's peak.
 * p_cut <= 0 or p_max <= p_cut: rw_kp_solve's patch. */
int rw_kp_solve_cut(rw_kp_patch *out, int ny, const rw_kp_gap *gap, double N, double Estar, double guess,
                    const rw_kp_options *opt, double p_cut);

#endif
