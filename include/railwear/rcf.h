/* railwear — rolling contact fatigue: the Basquin-type crack model of 004 §4.2
 * and the risk indices beside it (PHYSICS §8).
 *
 * Crack model (per body, computed in the same pass as wear by wearacc):
 *   SI(x, y)  = max(|p_t| - k, 0)                          004 eq. 6, k = shear yield
 *   sigma_t(y) = max_x SI(x, y)                            004 eq. 7
 *   c_p(y)    = 1 / (alpha (a sigma_t)^beta), a = 1/MPa    004 eq. 5
 *             = (sigma_t / MPa)^1.02 / 8.9e5 mm per load cycle (alpha = 8.9e5 1/mm,
 *               beta = -1.02, 004 §4.3)
 *   wheel: c = c_p / (2 pi R), rail: c = c_p / l_track     004 eq. 11
 *   CL(s) = sum over time (V dt) and contact points (rail: and wheels) of c   eqs. 9–10, 14
 *   CD = CL / f, f = 9                                     eqs. 12–13
 *   scaled with km_step / l_track (wheel) or N_step (rail), smoothed,
 *   CD_net = max(CD_sc_sm - Delta_sc_sm, 0)                eq. 16 (worn off by wear)
 *   CD_tot = sum over steps of CD_net                      eq. 17
 * Units: SI (alpha in 1/m, YAML in 1/mm; lengths m).
 *
 * Risk indices per contact:
 *   R_mtl = p_max / sigma_y                                003 eq. 3
 *   FI_surf = mu_eff - 2 pi a b k / (3 F_z) = mu_eff - k / p0,  mu_eff = |(Fx, Fy)| / N
 *   shakedown-map position (mu_eff, p0 / k), p0 = 3N / (2 pi a b); region:
 *     surface ratchetting when FI_surf > 0; else subsurface plastic flow when
 *     p0/k > subsurface limit (4.0, Johnson's line-contact shakedown limit for
 *     low traction; a parameter); else elastic / elastic shakedown. */
#ifndef RAILWEAR_RCF_H
#define RAILWEAR_RCF_H

#include <stddef.h>

#include "railwear/config.h"
#include "railwear/profile.h"

typedef struct rw_rcf_law {
    double alpha;        /* 1/m (8.9e8, i.e. 8.9e5 1/mm) */
    double beta;         /* -1.02 */
    double crack_ratio;  /* f = CL / CD, 9 */
} rw_rcf_law;
#define RW_RCF_LAW_INIT { 8.9e8, -1.02, 9.0 }

extern const rw_cfg_schema rw_rcf_law_schema;

/* SI of one cell (Pa) from the traction components (Pa) and shear yield k (Pa). */
double rw_rcf_stress_index(double px, double py, double k);

/* Crack length per load cycle (m) at stress magnitude sigma_t (Pa); 0 for sigma_t <= 0. */
double rw_rcf_crack_per_cycle(const rw_rcf_law *law, double sigma_t);

/* sigma_t of each strip: out[j] = max_i SI over the nx cells of strip j (strip-major
 * px, py of ny*nx cells as in the FASTSIM workspace). */
void rw_rcf_strip_sigma(double *restrict out, const double *restrict px,
                        const double *restrict py, int nx, int ny, double k);
/* The same for two bodies at once (wheel with k_w, rail with k_r; out_r may be NULL):
 * the largest traction of a strip is found once. */
void rw_rcf_strip_sigma_pair(double *restrict out_w, double *restrict out_r, const double *restrict px,
                             const double *restrict py, int nx, int ny, double k_w, double k_r);

/* Worn-off rule (eq. 16): net[i] = max(crack[i] - wear[i], 0); net may alias crack. */
void rw_rcf_wear_off(double *net, const double *crack, const double *restrict wear, size_t n);

/* Accumulation over steps (eq. 17): total[i] += net[i]. */
void rw_rcf_accumulate(double *restrict total, const double *restrict net, size_t n);

/* One discrete step for one body on the accumulator grid (n bins of width bin, m):
 *   CD_sc = crack_length / f * scale  (scale = km_step / l_track for the wheel,
 *                                      N_step for the rail: the wear scale factor)
 *   smoothed with the same Gaussian as the wear (sigma in m; 0 = none; volume kept),
 *   net = max(CD_sc_sm - wear_scaled_smoothed, 0), total += net.
 * net (n doubles, the step's net crack depth) and work (n doubles of scratch) are
 * required and must not alias the inputs; total may be NULL. */
int rw_rcf_step(double *total, double *net, double *work, const double *crack_length,
                const double *wear_scaled_smoothed, size_t n, double bin, double scale,
                double sigma, const rw_rcf_law *law);

/* ---- risk indices ------------------------------------------------------------------ */

enum {
    RW_SHAKEDOWN_ELASTIC = 0,      /* below both limits: elastic or elastic shakedown */
    RW_SHAKEDOWN_SUBSURFACE = 1,   /* p0/k above the subsurface limit, FI_surf <= 0 */
    RW_SHAKEDOWN_SURFACE = 2,      /* FI_surf > 0: surface ratchetting (RCF initiation) */
    RW_SHAKEDOWN_NREGIONS = 3
};
extern const char *const rw_shakedown_region_names[]; /* "elastic", "subsurface", "surface" */

#define RW_SHAKEDOWN_SUBSURFACE_LIMIT 4.0

typedef struct rw_rcf_risk {
    double p0;        /* peak Hertz pressure 3N/(2 pi a b), Pa */
    double mu_eff;    /* |(Fx, Fy)| / N */
    double load;      /* p0 / k */
    double fi_surf;   /* mu_eff - k / p0 */
    double r_mtl;     /* p0 / sigma_y (003 eq. 3) */
    int region;       /* RW_SHAKEDOWN_* */
} rw_rcf_risk;

/* Indices of one contact (N > 0, a, b > 0, k > 0, sigma_y > 0; else RW_EINPUT). */
int rw_rcf_risk_eval(rw_rcf_risk *out, double N, double Fx, double Fy, double a, double b,
                     double k, double sigma_y, double subsurface_limit);

/* ---- distributions of the risk indices ------------------------------------------------ */

/* Fixed bins, all of the form (lo, hi] (a value on an edge goes to the lower bin, up to
 * the rounding of the edge itself; FI_surf = 0 exactly is in the bin below 0, like the
 * region rule "surface when FI_surf > 0").
 *   FI_surf: bin 0 = (-inf, -1.0], bins 1..32 of 0.05 over (-1.0, 0.6], bin 33 = (0.6, inf)
 *            (the bins above 0, 21..33, hold exactly the surface-ratchetting running)
 *   p0/k:    bins 0..79 of 0.25 over (0, 20], bin 80 = (20, inf)  (p0/k = 0 in bin 0)
 *   mu_eff:  bins 0..39 of 0.02 over (0, 0.8], bin 40 = (0.8, inf) (mu_eff = 0 in bin 0;
 *            within 1e-9 bin widths above an edge counts as on it: a full-slip contact has
 *            mu_eff = mu up to rounding, and a round mu sits on an edge)
 * The shakedown map is the joint (mu_eff, p0/k) histogram on the same bins. */
#define RW_RCF_FI_LO (-1.0)
#define RW_RCF_FI_STEP 0.05
#define RW_RCF_FI_NBINS 34
#define RW_RCF_LOAD_STEP 0.25
#define RW_RCF_LOAD_NBINS 81
#define RW_RCF_MU_STEP 0.02
#define RW_RCF_MU_NBINS 41

/* Weighted distributions over contacts.  The weight of a contact is the distance its
 * contact point rolls (ds x case weight, m): for a wheel proportional to its load cycles
 * ds / (2 pi R), for a rail to the wheel passages over the length ds.  A two-point
 * contact adds both points.  Plain data (no pointers): copy, merge or memset freely. */
typedef struct rw_rcf_dist {
    double weight;                            /* sum of weights, m */
    double contacts;                          /* number of contacts counted */
    double fi[RW_RCF_FI_NBINS];               /* weight per FI_surf bin */
    double load[RW_RCF_LOAD_NBINS];           /* weight per p0/k bin */
    double region[RW_SHAKEDOWN_NREGIONS];     /* weight per shakedown region */
    double map[RW_RCF_MU_NBINS * RW_RCF_LOAD_NBINS]; /* [mu_bin * RW_RCF_LOAD_NBINS + load_bin] */
    double fi_max;                            /* max FI_surf (-inf when empty) */
    double mu_at_fi_max, load_at_fi_max;      /* shakedown-map point of fi_max */
    double load_max;                          /* max p0/k (0 when empty) */
    double r_max;                             /* max p0/sigma_y (003 eq. 3; 0 when empty) */
} rw_rcf_dist;

/* Bin of a value on the axes above. */
int rw_rcf_fi_bin(double fi_surf);
int rw_rcf_load_bin(double load);
int rw_rcf_mu_bin(double mu_eff);
/* Edges (lo, hi] of bin b (+-INFINITY for the open bins); axis 0 FI_surf, 1 p0/k, 2 mu_eff.
 * RW_EINPUT for a bin or axis out of range. */
int rw_rcf_bin_edges(int axis, int b, double *lo, double *hi);

/* Empty distribution (fi_max = -inf). */
void rw_rcf_dist_clear(rw_rcf_dist *d);
/* Count one contact with weight w >= 0 (no allocation). */
void rw_rcf_dist_add(rw_rcf_dist *d, const rw_rcf_risk *r, double w);
/* dst += src (maxima combined). */
void rw_rcf_dist_merge(rw_rcf_dist *dst, const rw_rcf_dist *src);

/* ---- where a crack sits on a wheel ------------------------------------------------- */

enum { RW_WHEEL_ZONE_TREAD = 0, RW_WHEEL_ZONE_FLANGE_ROOT = 1, RW_WHEEL_ZONE_FLANGE = 2 };
extern const char *const rw_wheel_zone_names[]; /* "tread", "flange_root", "flange" */

/* Zone of arc length s on wheel profile p (profile.h frame: flange at negative y, pointing
 * down).  With z_ref = z at the reference point (y = 0), z_tip = the lowest z (flange tip)
 * and H = z_ref - z_tip the flange height:
 *   flange       z < z_ref - 0.35 H, or beyond the tip (flange back);
 *   flange_root  y < 0 and z < z_ref - 1 mm otherwise;
 *   tread        everything else (including the field-side chamfer).
 * A geometric convention for reports, not a quantity of the papers. */
int rw_rcf_wheel_zone(const rw_profile *p, double s);

#endif
