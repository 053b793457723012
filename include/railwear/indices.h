/* railwear — vehicle performance indices and the re-profiling forecast
 * (PHYSICS §11; 001 §5).
 *
 * Indices evaluated on the profiles of a wheel step:
 *   - critical (hunting) speed by continuation of the limit cycle (hunting.h,
 *     `critical_speed_method: continuation`), or by the nonlinear perturbation method of 001
 *     §5.1: straight track at constant speed, an initial lateral offset and
 *     velocity of the wheelsets (the lateral response that the 5 mm x 5 mm
 *     ramp of 001 excites through the conicity), bisection on the speed with
 *     the decay criterion of rw_crit_options;
 *   - a linear estimate: eigenvalues (GSL nonsymmv) of a Jacobian built by
 *     finite differences of a small lateral model (one suspended wheelset, or
 *     a two-axle bogie frame on the secondary suspension), linear Kalker creep
 *     forces, equivalent conicity;
 *   - derailment quotient Y/Q per wheel against Nadal's limit and the wear
 *     number (001 eq. 19), from the contact states of a run (a sink);
 *   - Sperling's ride index W_z (001 eqs. 20-21, GSL FFT);
 *   - equivalent conicity at stated amplitudes (conicity.h).
 * Re-profiling forecast: mileage at which a series of reference dimensions,
 * crack depth or indices first reaches its configured limit.
 *
 * Units: SI everywhere except where a comment says otherwise (Sperling works
 * internally in cm/s^2, the unit of its weighting; the forecast keeps the
 * mileage unit of its input). */
#ifndef RAILWEAR_INDICES_H
#define RAILWEAR_INDICES_H

#include <stddef.h>
#include <stdio.h>

#include "railwear/config.h"
#include "railwear/contact_state.h"
#include "railwear/dynamics.h"
#include "railwear/hunting.h"
#include "railwear/json.h"
#include "railwear/vehicle.h"
#include "railwear/wrgeom.h"

/* ---- Nadal, wear number, Y/Q over a run ------------------------------------------- */

/* Nadal's flange-climb limit (tan d - mu) / (1 + mu tan d) at contact angle
 * delta (rad) and friction mu. */
double rw_indices_nadal(double delta, double mu);

/* Per-wheel results over a run.  Y is the lateral force of the wheel on the
 * rail towards the field side, Q the vertical force, both summed over the
 * contact points of one sample:  Y = sum N sin(d) - Fy cos(d),
 * Q = sum N cos(d) + Fy sin(d)  (contact frame of contact_state.h, Fy on the
 * wheel towards the field side).  Nadal's limit of a sample uses the contact
 * angle and friction of its loaded point with the largest contact angle. */
typedef struct rw_wheel_indices {
    double yq_max;           /* largest Y/Q of the run */
    double nadal_ratio_max;  /* largest (Y/Q) / Nadal limit */
    double nadal_limit;      /* Nadal limit at the sample of nadal_ratio_max */
    double delta_at_max;     /* contact angle there, rad */
    double s_at_max;         /* distance there, m */
    double wear_number_mean; /* distance-weighted mean of sum |Fx xi| + |Fy eta|, N (001 eq. 19) */
    double wear_number_max;  /* N */
    double distance;         /* m covered by the samples */
    size_t samples;
} rw_wheel_indices;

typedef struct rw_indices_acc rw_indices_acc;

/* Accumulator for `nwheels` wheels; samples with Q < q_min (N; <= 0: 1 kN)
 * are left out of Y/Q (wheel unloading makes the ratio meaningless). */
int rw_indices_acc_new(rw_indices_acc **out, int nwheels, double q_min);
void rw_indices_acc_free(rw_indices_acc *acc);
void rw_indices_acc_reset(rw_indices_acc *acc);
/* Sink for rw_dynamics_run (states of one sample of a wheel arrive together). */
rw_contact_sink rw_indices_acc_sink(rw_indices_acc *acc);
int rw_indices_acc_push(void *acc, const rw_contact_state *st);
/* Close the last sample of every wheel (call after the run; idempotent). */
int rw_indices_acc_finish(rw_indices_acc *acc);
const rw_wheel_indices *rw_indices_acc_wheel(const rw_indices_acc *acc, int wheel);
int rw_indices_acc_nwheels(const rw_indices_acc *acc);

/* Wear number of a list of contact states (001 eq. 19), N. */
double rw_indices_wear_number(const rw_contact_state *st, size_t n);

/* ---- Sperling ride index ------------------------------------------------------------ */

/* Lateral acceleration from a velocity record v[i] (m/s, step dt) by central
 * differences (one-sided at the ends), for rw_indices_sperling on a body
 * velocity streamed by the dynamics.  out has n values. */
int rw_indices_differentiate(double *out, const double *v, size_t n, double dt);

/* Sperling's weighting (001 eq. 21) at frequency f (Hz): B_v, and B_l = 1.25 B_v. */
double rw_indices_sperling_weight(double f, int lateral);

/* W_z of an acceleration record a[i] (m/s^2, step dt s), frequencies in
 * [f1, f2] Hz (0.5, 30 when both are 0):  W_z = (sum_k (a_k B(f_k))^2)^0.15,
 * a_k = single-sided FFT amplitude in cm/s^2 (a sinusoid of amplitude A on a
 * bin gives a_k = A).  0.15 = 3/20 is Sperling's (a^3 B^3)^(1/10), which 001
 * eq. 20 writes as the exponent 1/6.67.  The mean is removed first. */
int rw_indices_sperling(double *out_wz, const double *a, size_t n, double dt, int lateral,
                        double f1, double f2);

/* ---- equivalent conicity ------------------------------------------------------------ */

/* tan(gamma_e) at amplitudes y_hat[k] (m) by EN 15302 (conicity.h), dr on +-15 mm. */
int rw_indices_conicity(double *out, const rw_wrgeom *g, const double *y_hat, size_t n);

/* ---- linear stability model --------------------------------------------------------- */

/* Lateral/yaw model, linear Kalker creep forces without spin, gravitational
 * stiffness and gyroscopic terms (Wickens' wheelset):
 *   m yw'' = -2 f22 (yw'/V - psi) + primary forces
 *   I psi'' = -2 f11 b (b psi'/V + lambda yw / r0) + primary moments
 * nws = 1, m_frame = 0: one wheelset on springs ky1, kpsi1 (and dampers) to a
 * frame moving straight along the track ("single suspended wheelset").
 * nws = 2 (or m_frame > 0): the wheelsets at x = +-a on a bogie frame
 * (mass m_frame, yaw inertia I_frame) held by ky2/kpsi2/cy2/cpsi2 to the
 * straight-moving carbody. */
typedef struct rw_lin_model {
    int nws;                 /* 1 or 2 wheelsets (1) */
    double m_ws, I_ws;       /* wheelset mass kg, yaw inertia kg m^2 */
    double ky1, kpsi1;       /* primary per wheelset: lateral N/m, yaw N m/rad */
    double cy1, cpsi1;       /* primary dampers N s/m, N m s/rad */
    double a;                /* half wheelbase, m (nws = 2) */
    double m_frame, I_frame; /* bogie frame, kg, kg m^2 (0: frame fixed) */
    double ky2, kpsi2, cy2, cpsi2; /* secondary, frame to carbody */
    double f11, f22;         /* Kalker creep coefficients per wheel, N (G a b C11, G a b C22) */
    double b;                /* half distance of the contact points, m */
    double r0;               /* rolling radius, m */
    double lambda;           /* equivalent conicity */
} rw_lin_model;

/* Number of states (4 per moving body). */
size_t rw_lin_nstates(const rw_lin_model *m);
/* Right-hand side dx/dt = f(x) at speed V (x, dx of rw_lin_nstates). */
void rw_lin_rhs(const rw_lin_model *m, double V, const double *x, double *dx);
/* Jacobian (row-major n x n) by central finite differences of rw_lin_rhs. */
int rw_lin_jacobian(double *out, const rw_lin_model *m, double V);
/* Largest real part of the eigenvalues at V and the imaginary part of that
 * eigenvalue (rad/s). */
int rw_lin_max_real(double *out_re, double *out_im, const rw_lin_model *m, double V);
/* Linear critical speed: the lowest V in [v_lo, v_hi] where the largest real
 * part crosses zero (scan of 200 geometric steps, then bisection to tol m/s);
 * *out_freq (may be NULL) = frequency of the critical mode, Hz.  When no
 * crossing is found *out_V = INFINITY (stable up to v_hi) or v_lo (unstable
 * at v_lo) and the function returns 1. */
int rw_lin_critical_speed(double *out_V, double *out_freq, const rw_lin_model *m, double v_lo,
                          double v_hi, double tol);
/* Kalker creep coefficients per wheel, f11 = G a b C11, f22 = G a b C22, of a
 * Hertz contact with wheel load N (N), rolling radius R, transverse
 * curvatures of wheel and rail (1/m, profile.h sign), contact angle delta. */
int rw_lin_creep_coefficients(double *out_f11, double *out_f22, double N, double R,
                              double curv_wheel, double curv_rail, double delta, double E,
                              double nu);
/* Masses, inertias and suspension of the leading wheel pair's bogie from a
 * vehicle: primary = the elements between the leading wheel pair and the body
 * it hangs from (ky, cy summed; yaw kpsi1 = sum kx y^2, cpsi1 = sum cx y^2,
 * `symmetric` counted twice); when that body is a bogie frame with a second
 * wheel pair, nws = 2 and the secondary is the elements between the frame and
 * the carbody (same sums; Maxwell series stiffnesses are left out), else the
 * wheel pair's body counts as fixed (nws = 1).  Creep and geometry fields are
 * left for rw_lin_from_geometry. */
int rw_lin_from_vehicle(rw_lin_model *m, const rw_vehicle *v);
/* Fill m->f11, f22, b, r0 and lambda from a geometry (centred contact points,
 * equivalent conicity at amplitude y_hat), wheel load N, steel E, nu. */
int rw_lin_from_geometry(rw_lin_model *m, const rw_wrgeom *g, double wheel_load, double y_hat,
                         double E, double nu);

/* ---- nonlinear critical speed (001 §5.1) -------------------------------------------- */

typedef struct rw_crit_options {
    double v_lo, v_hi;      /* m/s, bracket of the bisection (20, 150) */
    double tol;             /* m/s, width at which the bisection stops (0.5) */
    double y0;              /* initial lateral offset of every wheelset, m (3e-3) */
    double ydot0;           /* initial lateral velocity of every wheelset, m/s (0) */
    double decay_ratio;     /* stable when A_last / A_first < decay_ratio (0.5) */
    double y_negligible;    /* or when A_last < y_negligible, m (0.05e-3) */
    int ncycles;            /* cycles averaged at the start and at the end (2) */
    double v_step;          /* m/s, upward scan from v_lo before the bisection (10; 0: none) */
    rw_decay_run_options run;
} rw_crit_options;

#define RW_CRIT_OPTIONS_INIT \
    { 20.0, 150.0, 0.5, 3e-3, 0.0, 0.5, 0.05e-3, 2, 10.0, RW_DECAY_RUN_OPTIONS_INIT }

/* Decay criterion (the 001 §5.1 test "the lateral oscillation decays and
 * becomes negligible"): A = half the difference of successive extrema of the
 * watched wheelset's lateral displacement (the initial offset counts as the
 * first extremum); A_first = mean of the first 2 ncycles half-cycles, A_last =
 * mean of the last 2 ncycles (when fewer than 4 ncycles half-cycles were seen,
 * at least the swing since the last extremum).  Stable when A_last <
 * y_negligible or A_last / A_first < decay_ratio.  A run stops early, stable,
 * once |y| stayed below y_negligible / 2 for the last 200 samples; a run the
 * dynamics aborts with RW_ENUMERIC (wheel off the rail) counts as unstable. */
typedef struct rw_crit_run {
    double V;               /* m/s */
    double a_first, a_last; /* m */
    double ratio;           /* a_last / a_first */
    int nextrema;
    int stable;             /* 1 decayed, 0 sustained or growing */
    int failed;             /* the run stopped (RW_ENUMERIC: lost contact) -> unstable */
} rw_crit_run;

/* One perturbation run at speed V on straight track. */
int rw_crit_run_at(rw_crit_run *out, const rw_vehicle *v, const rw_wrgeom_table *const *tables,
                   double V, const rw_crit_options *opt);
/* Decay analysis of a recorded displacement y[i] (used by rw_crit_run_at). */
void rw_crit_decay(rw_crit_run *out, const double *y, size_t n, const rw_crit_options *opt);

typedef struct rw_crit_result {
    double V;               /* critical speed, m/s (lowest unstable speed of the bracket) */
    double v_stable;        /* highest stable speed found */
    double v_unstable;      /* lowest unstable speed found */
    int runs;
    int bracketed;          /* 0: stable at v_hi (V = INFINITY) or unstable at v_lo (V = v_lo) */
    double wall_time;       /* s */
} rw_crit_result;

/* Lowest unstable speed: runs at v_lo, v_lo + v_step, ... up to v_hi until the
 * first unstable one (stability need not be monotone: a vehicle may hunt in a
 * speed band only), then bisection between the last stable and the first
 * unstable speed to tol.  V = INFINITY when every speed of the scan is stable,
 * v_lo when v_lo itself is unstable (bracketed = 0 in both cases). */
int rw_crit_speed(rw_crit_result *out, const rw_vehicle *v, const rw_wrgeom_table *const *tables,
                  const rw_crit_options *opt);

/* ---- indices of one wheel step: CSV and JSON ---------------------------------------- */

#define RW_INDICES_MAX_WHEELS 32
#define RW_INDICES_MAX_AMPL 4

enum { RW_CRIT_METHOD_PERTURBATION = 0, RW_CRIT_METHOD_CONTINUATION = 1 };

typedef struct rw_step_indices {
    double mileage;                     /* km */
    double v_crit;                      /* nonlinear, m/s (NaN: not computed) */
    int crit_method;                    /* RW_CRIT_METHOD_* of v_crit */
    double v_crit_dead;                 /* continuation: highest speed without a cycle below v_crit (NaN) */
    size_t nbranch;                     /* continuation runs: speed m/s, amplitude m, cycle alive */
    double branch_v[RW_HUNTING_MAX_POINTS], branch_a[RW_HUNTING_MAX_POINTS];
    unsigned char branch_alive[RW_HUNTING_MAX_POINTS];
    unsigned char branch_retry[RW_HUNTING_MAX_POINTS]; /* 1: retry from the shrunk state (hunting.h) */
    double v_crit_lin, f_crit_lin;      /* linear, m/s, Hz (NaN: not computed) */
    size_t nampl;
    double ampl[RW_INDICES_MAX_AMPL];   /* m */
    double conicity[RW_INDICES_MAX_AMPL];
    double sperling_lat;                /* W_z lateral (NaN: not computed) */
    int nwheels;
    rw_wheel_indices wheel[RW_INDICES_MAX_WHEELS];
} rw_step_indices;

/* What rw_step_indices_compute evaluates. */
typedef struct rw_indices_options {
    int nonlinear;            /* nonlinear critical speed (1); it costs several dynamics runs */
    int linear;               /* linear estimate (1) */
    size_t nampl;             /* conicity amplitudes (3) */
    double ampl[RW_INDICES_MAX_AMPL]; /* m (1, 3, 5 mm) */
    double lin_amplitude;     /* m, conicity amplitude of the linear model (3 mm) */
    double E, nu;             /* steel for the creep coefficients (2.1e11, 0.28) */
    rw_crit_options crit;     /* nonlinear search (RW_CRIT_OPTIONS_INIT) */
    int method;               /* RW_CRIT_METHOD_* (perturbation) */
    rw_hunting_options hunt;  /* continuation (RW_HUNTING_OPTIONS_INIT); dyn and geometry from crit */
    const char *bifurcation_png; /* continuation: write the bifurcation diagram here (NULL: none) */
} rw_indices_options;

/* Fill with the defaults above. */
void rw_indices_options_init(rw_indices_options *o);

/* YAML `indices:` section (SI after loading; rw_cfg_free releases amplitudes). */
typedef struct rw_indices_config {
    int enabled;              /* compute the indices per wheel step (true) */
    int nonlinear, linear;    /* (true, true) */
    double *amplitudes;       /* conicity amplitudes, mm in YAML ([1, 3, 5]) */
    size_t namplitudes;
    double lin_amplitude;     /* mm in YAML (3) */
    double v_lo, v_hi, v_step, tol; /* km/h in YAML (72, 540, 36, 1.8) */
    double length;            /* m (1500) */
    double y0;                /* mm (3) */
    double decay_ratio;       /* (0.5) */
    double mu;                /* (0.4) */
    int method;               /* critical_speed_method (perturbation) */
    double cont_start;        /* km/h in YAML, 0 = v_max */
    double cont_step;         /* km/h in YAML (18) */
    double cont_y0;           /* mm in YAML (6) */
    double cont_amin;         /* mm in YAML (0.1) */
    double cont_shrink;       /* retry factor where the cycle dies (0.7; 0: off) */
} rw_indices_config;
extern const rw_cfg_schema rw_indices_schema;
/* Options from a loaded configuration (crit.dyn stays NULL: set it to the
 * campaign's dynamics options if wanted). */
int rw_indices_options_from_config(rw_indices_options *out, const rw_indices_config *cfg);

/* Profile-dependent indices of a wheel step on the geometry g (the leading
 * wheel pair's wheels and rails) and one table per wheel pair for the
 * nonlinear search: conicity, linear and nonlinear critical speed (the
 * linear one only for rigid axles; NaN for independent wheels).  The
 * run-dependent ones (Y/Q, wear number: rw_step_indices_from_acc; Sperling)
 * are filled by the caller.  s->mileage is left as it is. */
int rw_step_indices_compute(rw_step_indices *s, const rw_vehicle *v, const rw_wrgeom *g,
                            const rw_wrgeom_table *const *tables, const rw_indices_options *opt);

/* All fields NaN / zero counts. */
void rw_step_indices_init(rw_step_indices *s);
/* Bifurcation diagram of a continuation (figures.h, rw_figure_bifurcation). */
int rw_step_indices_bifurcation_png(const rw_step_indices *s, const char *png_path);
/* Copy the accumulator's per-wheel results into s. */
int rw_step_indices_from_acc(rw_step_indices *s, const rw_indices_acc *acc);
/* CSV: header then one row per step (mileage_km, v_crit_kmh, v_crit_lin_kmh,
 * f_crit_lin_Hz, conicity_<a>mm..., sperling_lat, then per wheel w:
 * yq_max_w, nadal_ratio_w, wear_number_w). */
int rw_step_indices_csv_header(FILE *fp, const rw_step_indices *s);
int rw_step_indices_csv_row(FILE *fp, const rw_step_indices *s);
/* The indices as a JSON object (the caller writes the key before). */
void rw_step_indices_json(rw_json *j, const rw_step_indices *s);

/* ---- re-profiling forecast --------------------------------------------------------- */

/* A bound pair on one quantity; 0 means "no bound" (none of these quantities
 * has a meaningful bound at exactly 0). */
typedef struct rw_forecast_bound {
    int enabled;
    double min, max;
} rw_forecast_bound;

enum {
    RW_FC_SH = 0, RW_FC_SD, RW_FC_QR, RW_FC_HB, RW_FC_LBE, RW_FC_QRT, RW_FC_CRACK,
    RW_FC_VCRIT, RW_FC_CONICITY, RW_FC_NADAL, RW_FC_NQ
};
/* Quantity names as series names: "Sh", "Sd", "qR", "Hb", "Lbe", "Qr", "crack",
 * "critical_speed", "conicity", "nadal_ratio". */
extern const char *const rw_forecast_names[RW_FC_NQ];

/* Defaults (EN 15313 mainline wheels): Sh <= 36 mm, 22 <= Sd <= 33 mm
 * (national 20: set Sd.min), qR >= 6.5 mm; tram Hb, Lbe, Qr, crack depth,
 * critical speed, conicity and Y/Q-to-Nadal ratio disabled until limits are
 * given (crack mm, critical speed km/h, conicity and ratio plain numbers). */
typedef struct rw_forecast_params {
    int enabled;                        /* (true) */
    double max_extrapolation;           /* extrapolate up to this many times the
                                           simulated mileage range beyond its end (3; 0: unbounded) */
    rw_forecast_bound q[RW_FC_NQ];      /* SI (m, m/s, -) */
} rw_forecast_params;

extern const rw_cfg_schema rw_forecast_schema;
/* Defaults of the schema without YAML. */
int rw_forecast_defaults(rw_forecast_params *out);

typedef struct rw_forecast_series {
    const char *name;                   /* one of rw_forecast_names */
    const double *mileage, *value;      /* n points, mileage increasing; NaN values skipped */
    size_t n;
} rw_forecast_series;

typedef struct rw_forecast_item {
    int quantity;                       /* RW_FC_* */
    int evaluated;                      /* limit configured and >= 1 valid point */
    int reached;                        /* 1: a limit is reached (inside or by extrapolation) */
    int extrapolated;                   /* 1: beyond the last simulated point */
    int bound;                          /* -1 lower bound, +1 upper bound */
    double limit;                       /* SI */
    double mileage;                     /* where it is reached, input unit; INFINITY if not */
} rw_forecast_item;

typedef struct rw_forecast_result {
    rw_forecast_item item[RW_FC_NQ];
    int limiting;                       /* RW_FC_* of the first limit reached, -1 none */
    double mileage;                     /* its mileage (INFINITY none) */
    int extrapolated;
    double last_mileage;                /* end of the simulated range */
} rw_forecast_result;

/* First crossing of `limit` (lower bound when is_min) by a series: linear
 * interpolation between the simulated points; beyond the last point the line
 * through the last two valid points, up to max_extrap times the simulated
 * range (0: unbounded).  Returns 1 reached inside, 2 reached by
 * extrapolation, 0 not reached (*out = INFINITY); a first point already past
 * the limit gives its own mileage. */
int rw_forecast_crossing(double *out, const double *mileage, const double *value, size_t n,
                         double limit, int is_min, double max_extrap);

/* Evaluate every configured limit on the given series (unknown names are
 * RW_EINPUT); out->limiting names the first limit reached. */
int rw_forecast_evaluate(rw_forecast_result *out, const rw_forecast_params *par,
                         const rw_forecast_series *series, size_t nseries);
/* The result as a JSON object (caller writes the key), limits in report units
 * (mm, km/h). */
void rw_forecast_json(rw_json *j, const rw_forecast_result *r);
/* One Markdown paragraph for the run report. */
int rw_forecast_markdown(FILE *fp, const rw_forecast_result *r, const char *wheel_name);

#endif
