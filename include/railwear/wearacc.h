/* railwear — the damage sink: wear and RCF accumulators fed by contact states
 * (PHYSICS §7–8; 002 §2.5 eqs. 21–26, 004 §4.1.3 and §4.2).
 *
 * For each rw_contact_state pushed (rw_contact_sink):
 *   1. FASTSIM on the sink's own workspace (nx x ny cells, no allocation per push);
 *   2. per cell the wear law of each body (wheel and rail may use different laws
 *      and coefficients) -> depth rate delta (m per m rolled);
 *   3. per strip j: wheel  delta_tot = (1 / (2 pi R_j)) sum_i delta_ij dx_j   (002 eq. 21)
 *                   rail   delta_tot = (1 / l_track)   sum_i delta_ij dx_j
 *      with R_j = R - y_j sin(contact_angle) the rolling radius of the strip;
 *   4. strip y_j -> arc length s = s_contact + y_j (002 eq. 22; the patch y and the
 *      profile arc length both run towards the field side);
 *   5. time integration with V dt = state->ds (002 eq. 24): the strip
 *      [s - dy/2, s + dy/2] adds delta_tot * ds * weight, spread over the bins it
 *      covers in proportion to the overlap, so the volume is conserved exactly;
 *   6. sums over contact points (eq. 25) and, for the rail, over every wheel on
 *      that side;
 *   7. RCF in the same pass: sigma_t(y_j) = max_i max(|p_t| - k, 0) with the k of
 *      each body, crack length per cycle c_p, averaged 1/(2 pi R_j) or 1/l_track,
 *      integrated over ds like the wear (004 eqs. 5–11, 14);
 *   8. risk indices of the contact (p0/sigma_y, FI_surf, shakedown region, rcf.h) into
 *      fixed-bin distributions per wheel and per rail side, weighted by ds (no
 *      allocation per push).
 *
 * CONTACT MODEL (options.contact, kp.h).  Hertz (default): the state's ellipse a x b,
 * strip j at s_contact + y_j on both profiles.  Kik-Piotrowski: when the state carries
 * its two profiles, the gap across the point is sampled (gap.h) and the patch that
 * carries the state's N solved; FASTSIM marches its strips (rw_fastsim_solve_patch)
 * with each strip's own longitudinal slip and spin from its rolling radius and slope,
 *     dxi_j = -[(R_j - R0) - R'_0 y_j] / R0,   phi_j = phi + (R'_j - R'_0) / R0
 * (R' = dR/ds on the wheel; the linear part is the point's spin term -phi y), the
 * lateral creepage held; each strip's wear lands at its own arc length on the wheel
 * and on the rail and is averaged over its own circumference 2 pi R_j; the risk indices
 * see the patch's p_max.  States without profiles, or whose gap gives no patch, take
 * the Hertz path (counted in the stats).  A gap sample serves the following states of
 * the same point index whose wheel and rail points lie within 20 um of its own (the
 * strips are re-referred to each state's point); rw_wearacc_reset forgets them.
 *
 * OPERATING CASES (002 eq. 26).  Before the states of case k call
 * rw_wearacc_begin_case(acc, w_k, l_k): w_k weights every later push and
 * l_k is the track length of that simulation (the rail divisor).  The sink keeps
 * the represented distance L = sum_k w_k l_k: with 002's weights p_k (sum 1) over
 * curves of one length, L = l_track; for one run over a whole line, w = 1 and
 * l_track = the LINE LENGTH (each vehicle passes every rail section once).  Then
 *   wheel wear per metre of running = wheel_depth / L   (km_step = L D / max, update.h)
 *   rail wear per vehicle passage   = rail_depth        (N_step = D / max).
 * Averaging over wheelsets (002 eq. 26, 1/N_w sum_j) is rw_wearacc_wheel_mean().
 *
 * GRIDS.  Fixed arc-length grids, one for all wheels and one for both rails:
 * bin i covers [s0 + i ds, s0 + (i + 1) ds], centre s0 + (i + 1/2) ds.  Material
 * falling outside is counted in the stats (clipped volume), never wrapped.
 *
 * THREADS.  A sink is used by one thread; for parallel operating cases make one
 * sink per case and rw_wearacc_merge() them (deterministic order). */
#ifndef RAILWEAR_WEARACC_H
#define RAILWEAR_WEARACC_H

#include <stddef.h>

#include "railwear/config.h"
#include "railwear/contact_state.h"
#include "railwear/fastsim.h"
#include "railwear/friction.h"
#include "railwear/kp.h"
#include "railwear/material.h"
#include "railwear/rcf.h"

/* Tangential solver on the Hertz ellipse (the patch model always uses FASTSIM strip by strip). */
enum { RW_WEARACC_FASTSIM = 0, RW_WEARACC_FASTRIP = 1 /* fastrip.h */ };

/* Plastic limit of the contact pressure in the sink (HZ-P, hertz.h rw_hertz_cut_scale, on
 * the Hertz ellipse; KP-7, kp.h rw_kp_solve_cut, on Kik-Piotrowski patches): none, or the
 * Brinell hardness of the softer body (HB x 9.80665 MPa, Tabor's flow pressure of a fully
 * plastic contact, [Johnson] §6.2) with the patch widened to carry N. */
enum { RW_WEARACC_CUT_NONE = 0, RW_WEARACC_CUT_HARDNESS = 1 };

enum {
    RW_WEARACC_T_AMBIENT = 0, /* f(T) from the ambient temperature (000; DEFAULT) */
    RW_WEARACC_T_CONTACT = 1  /* from rw_contact_state.temperature (tread temperature) */
};

typedef struct rw_wearacc_options {
    int nx, ny;               /* FASTSIM cells per strip and strips (20 x 20) */
    int bound;                /* RW_FASTSIM_ELLIPTIC (default) | RW_FASTSIM_PARABOLIC */
    int flex;                 /* RW_FASTSIM_FLEX_WEIGHTED (default) | RW_FASTSIM_FLEX_THREE */
    int slip_friction;        /* 1: mu(|s|) of `friction` per cell; 0 (default): the state's mu */
    rw_friction friction;     /* used when slip_friction (default dry 0.55/0.4/0.6) */
    int nwheels;              /* wheels of the vehicle: state->wheel in [0, nwheels) (8) */
    double wheel_s0, wheel_s1;/* wheel grid range, m (0 .. 0.16) */
    double rail_s0, rail_s1;  /* rail grid range, m (0 .. 0.12) */
    double bin;               /* bin width, m (1e-4 = 0.1 mm) */
    int temperature_source;   /* RW_WEARACC_T_AMBIENT | RW_WEARACC_T_CONTACT */
    double ambient_temperature; /* degC (20) */
    double hardness_ratio;    /* Hr override; <= 0 (default): H_rail / H_wheel of the materials */
    int rcf;                  /* 1 (default): crack accumulators and risk indices */
    double subsurface_limit;  /* p0/k shakedown limit for the region (4.0) */
    rw_contact_options contact; /* normal contact of each state (Hertz; kp.h; case section "contact") */
    int tangential;           /* RW_WEARACC_FASTSIM (default) | RW_WEARACC_FASTRIP on Hertz ellipses */
    int pressure_cut;         /* RW_WEARACC_CUT_HARDNESS (default) | RW_WEARACC_CUT_NONE */
} rw_wearacc_options;

/* Defaults as listed above. */
void rw_wearacc_options_default(rw_wearacc_options *out);
/* YAML section (grid, bin_mm, ranges in mm, temperature, ...). */
extern const rw_cfg_schema rw_wearacc_schema;

typedef struct rw_wearacc rw_wearacc;

typedef struct rw_wearacc_grid {
    double s0;   /* m */
    double ds;   /* bin width, m */
    size_t n;    /* bins */
} rw_wearacc_grid;

/* Risk indices per wheel over the run (distance-weighted by ds * weight); the full
 * distributions are rw_wearacc_wheel_dist / rw_wearacc_rail_dist below. */
typedef struct rw_wearacc_risk {
    double distance;                 /* weighted distance of the pushes counted, m */
    double fi_max, r_max;            /* max FI_surf, max p0/sigma_y (rail sigma_y for r_max_rail) */
    double r_max_rail;
    double mu_eff_at_fi_max, load_at_fi_max; /* shakedown-map point of fi_max */
    double region_distance[RW_SHAKEDOWN_NREGIONS]; /* weighted distance per region, m */
} rw_wearacc_risk;

typedef struct rw_wearacc_stats {
    size_t pushes;            /* states received */
    size_t solved;            /* states with N > 0 run through FASTSIM */
    double cells;             /* FASTSIM cells visited */
    double represented_length;/* L = sum_k w_k l_k, m */
    double volume_wheel;      /* sum over wheels and bins of depth * ds, m^2 (area per section) */
    double volume_rail;       /* both rails */
    double clipped_wheel;     /* area that fell outside the wheel grid, m^2 */
    double clipped_rail;
    size_t kp_patches;        /* states solved on a Kik-Piotrowski patch */
    size_t kp_fallback;       /* states of the KP model that took the Hertz path */
    size_t kp_window;         /* KP patches that reached the sampling window (40 mm) */
    size_t kp_reused;         /* KP patches solved on the gap sample of an earlier state */
    size_t cut;               /* states whose pressure was cut (pressure_cut), either model */
} rw_wearacc_stats;

/* New sink for a wheel material and a rail material (borrowed: they must outlive
 * the sink).  opt NULL = defaults.  Allocates everything here, once. */
int rw_wearacc_new(rw_wearacc **out, const rw_wearacc_options *opt,
                   const rw_material *wheel, const rw_material *rail);
void rw_wearacc_free(rw_wearacc *acc);

/* The sink to hand to the dynamics (push = rw_wearacc_push, ctx = acc). */
rw_contact_sink rw_wearacc_sink(rw_wearacc *acc);

/* Start operating case k: weight w >= 0 and track length l_track > 0 (m); adds
 * w * l_track to the represented distance.  Call it at least once after new/reset:
 * loaded states pushed before it are refused (RW_EINPUT). */
int rw_wearacc_begin_case(rw_wearacc *acc, double weight, double l_track);

/* Change the ambient temperature (degC) for later pushes (monthly schedule). */
void rw_wearacc_set_ambient_temperature(rw_wearacc *acc, double t);

/* Push one state (the sink's callback; ctx = rw_wearacc *).  States with N <= 0,
 * a, b <= 0 or V <= 0 carry no wear and are counted only.  Returns 0 or RW_E*. */
int rw_wearacc_push(void *ctx, const rw_contact_state *state);

/* Accumulate from a grid already solved (or prescribed) in ws for this state:
 * uses ws->y, dy, dx, pn, px, py, sx, sy and state->V, ds, s_wheel, s_rail,
 * rolling_radius, contact_angle, wheel, side, N, Fx, Fy, a, b, temperature. */
int rw_wearacc_push_grid(rw_wearacc *acc, const rw_contact_state *state, const rw_fastsim_ws *ws);

/* Zero all accumulators and statistics (grids and options kept). */
void rw_wearacc_reset(rw_wearacc *acc);

/* Add src into dst (same grids and wheel count; RW_EINPUT otherwise). */
int rw_wearacc_merge(rw_wearacc *dst, const rw_wearacc *src);

/* ---- reading the distributions (valid until the next push/reset/free) ----------- */

rw_wearacc_grid rw_wearacc_wheel_grid(const rw_wearacc *acc);
rw_wearacc_grid rw_wearacc_rail_grid(const rw_wearacc *acc);
int rw_wearacc_nwheels(const rw_wearacc *acc);

/* Wear depth Delta(s), m, over the run (weighted), per wheel / per rail side (0 left). */
const double *rw_wearacc_wheel_depth(const rw_wearacc *acc, int wheel);
const double *rw_wearacc_rail_depth(const rw_wearacc *acc, int side);
/* Crack length CL(s), m (before / f), same grids; NULL when rcf is off. */
const double *rw_wearacc_wheel_crack(const rw_wearacc *acc, int wheel);
const double *rw_wearacc_rail_crack(const rw_wearacc *acc, int side);
/* Risk indices of a wheel's contacts (NULL when rcf is off or out of range). */
const rw_wearacc_risk *rw_wearacc_wheel_risk(const rw_wearacc *acc, int wheel);

/* Distributions of the risk indices (rcf.h rw_rcf_dist) of the contacts pushed since the
 * last reset, NULL when rcf is off or out of range.  Wheel: the wheel material's k and
 * sigma_y; rail side (0 left, 1 right): every wheel on that side, the rail material's.
 * Weights ds x case weight: the sum is the distance rolled by the contact points. */
const rw_rcf_dist *rw_wearacc_wheel_dist(const rw_wearacc *acc, int wheel);
const rw_rcf_dist *rw_wearacc_rail_dist(const rw_wearacc *acc, int side);
/* Where on the wheel profile each shakedown region runs: RW_SHAKEDOWN_NREGIONS rows of
 * grid.n values, out[region * n + i] = weight of the wheel's contacts whose point s_wheel
 * lies in wheel-grid bin i (contacts off the grid are only in the distribution).  Summed
 * over a zone's bins this splits the regions by profile zone.  NULL when rcf is off. */
const double *rw_wearacc_wheel_region_profile(const rw_wearacc *acc, int wheel);

/* Mean over the listed wheels (002 eq. 26, 1/N_w sum_j): out has grid.n values.
 * wheels NULL = all. kind 0 = wear depth, 1 = crack length. */
int rw_wearacc_wheel_mean(const rw_wearacc *acc, const int *wheels, size_t nw, int kind,
                          double *out);

double rw_wearacc_represented_length(const rw_wearacc *acc);
void rw_wearacc_get_stats(const rw_wearacc *acc, rw_wearacc_stats *out);

#endif
