/* railwear — vehicle dynamics along a line on rigid track (PHYSICS §10).
 *
 * Degrees of freedom (docs/dynamics.md gives the reasoning): lateral y and yaw
 * psi of every body (wheelsets / wheel pairs, bogie frames, carbodies) in
 * track-following coordinates (relative to the local track centre line and
 * tangent), their velocities, and one stroke per damper that has a series
 * stiffness.  Forward motion follows the line's speed profile exactly.
 * Vertical wheel loads are quasi-static (static share + cant-deficiency load
 * transfer); the load of a wheel is split between its contact points by the
 * Hertz springs N = K delta^(3/2) with the separations of the geometry table.
 * Wheel spin is quasi-static: for each rigid axle (or clutched wheel pair) the
 * common spin makes the longitudinal creep forces balance the traction /
 * braking force of the pair; for each free independent wheel its own spin
 * makes its longitudinal creep force equal its share (004 §3).  Creepages
 * follow 002 §2.3 from the wheelset kinematics, curvature and rolling radii;
 * creep forces come from the chosen law of creep.h.  GSL odeiv2 integrates
 * (default msbdf with a finite-difference Jacobian: the creep forces make the
 * system stiff, eigenvalues ~ f22 / (m V)).
 *
 * Geometry: one contact geometry per wheel pair, either a table of the wrgeom
 * module (rw_dynamics_set_geometry; the table is read, not copied: keep it
 * alive during runs and replace it between runs after a profile update) or any
 * function filling an rw_wrgeom_state (rw_dynamics_set_geometry_fn; the
 * analytic cone below is one, used for the Klingel verification).
 *
 * Output: every `sample_distance` metres of travel of the vehicle reference,
 * one rw_contact_state per wheel and contact point is pushed to the sink
 * (contact_state.h), ds = the distance that sample stands for.  With
 * `sub_sample_distance` > 0 the states are interpolated between the integrator's
 * own steps (the trajectory does not depend on the sampling) and an interval in
 * which the steps are shorter than it on average is pushed as its sub-intervals.
 * Frames of the states: contact_state.h (y towards the field side of each
 * rail; wheel = 2 * pair + side, side 0 left). */
#ifndef RAILWEAR_DYNAMICS_H
#define RAILWEAR_DYNAMICS_H

#include <stddef.h>

#include "railwear/config.h"
#include "railwear/contact_state.h"
#include "railwear/creep.h"
#include "railwear/irregularity.h"
#include "railwear/line.h"
#include "railwear/profile.h"
#include "railwear/vehicle.h"
#include "railwear/wrgeom.h"

/* Global creep-force laws of the dynamics (creep.h), in the order of
 * rw_dyn_creep_law_names. */
typedef enum {
    RW_DYN_CREEP_LINEAR = 0,
    RW_DYN_CREEP_SHE,
    RW_DYN_CREEP_POLACH,
    RW_DYN_CREEP_FASTSIM,
    RW_DYN_CREEP_COUNT
} rw_dyn_creep_law;

/* GSL odeiv2 steppers, in the order of rw_dyn_stepper_names; rk4 runs with the
 * fixed step h_max. */
typedef enum {
    RW_DYN_STEP_MSBDF = 0,
    RW_DYN_STEP_RK4IMP,
    RW_DYN_STEP_RK2IMP,
    RW_DYN_STEP_BSIMP,
    RW_DYN_STEP_RKF45,
    RW_DYN_STEP_RKCK,
    RW_DYN_STEP_RK8PD,
    RW_DYN_STEP_RK4,
    RW_DYN_STEP_COUNT
} rw_dyn_stepper;

/* Their names (as in the YAML and in creep.h), NULL-terminated. */
extern const char *const rw_dyn_creep_law_names[];
extern const char *const rw_dyn_stepper_names[];

typedef struct rw_dyn_options {
    double sample_distance; /* m between contact-state samples (0.5) */
    int creep_law;          /* rw_dyn_creep_law (she) */
    int stepper;            /* rw_dyn_stepper (msbdf) */
    double rtol, atol;      /* error control on the state (1e-3, 1e-5: m, rad, m/s, rad/s) */
    double h_init;          /* first step, s (1e-4) */
    double h_max;           /* largest step, s (0.02); also the fixed step of RW_DYN_STEP_RK4 */
    double v_min;           /* m/s: speeds below count as v_min in the creepages (0.5) */
    double E, nu;           /* wheel and rail steel: Young modulus Pa (2.1e11), Poisson (0.28) */
    double temperature;     /* reported wheel temperature, deg C (20) */
    double s_start, s_end;  /* travel range of the vehicle reference, m (0, 0 = whole line) */
    double y_stop;          /* m: beyond +-y_stop a wheelset meets a stiff lateral stop (0.02) */
    double k_stop;          /* N/m of that stop (1e8) */
    const rw_creep_params *creep_params; /* NULL = RW_CREEP_PARAMS_INIT (fastsim: a workspace is made) */
    /* Lateral compliance of the rail head under each wheel (massless spring and
     * damper in series with the contact), N/m and N s/m; k_rail = 0: rigid rails.
     * Default 40 MN/m, 100 kN s/m (docs/dynamics.md: it damps the flange-contact
     * modes that a rigid rail leaves at ~250 Hz with saturated creep). */
    double k_rail, c_rail;
    /* m; 0 (default): the integrator lands on the middle of every sample interval,
     * whose state stands for it.  > 0: the integrator takes its own steps, the
     * samples are interpolated between them, and an interval in which the steps
     * average less than this is sampled at sub-intervals of about this length. */
    double sub_sample_distance;
    /* 0 (default): a sub-sampled interval is pushed at its sub-intervals for every wheel
     * pair.  > 0: only for the pairs whose lateral velocity over V (the rigid part of the
     * lateral creepage) varies by more than this within the interval (the wheelset in a
     * flange impact); the others push their state at its middle for the whole interval,
     * as in an interval without short steps.  Not with a replay record (wear sub-steps),
     * which keeps every pair's sub-samples. */
    double sub_sample_creepage;
    /* 1 (default): the lateral creepage carries the contact lead of a yawed wheel
     * (creep.h, rw_creep_lateral_velocity); 0: without it (-psi cos(delta) in the
     * flange), for the comparisons of the wear-rate budget (docs/validation.md). */
    int contact_lead;
} rw_dyn_options;

/* Smallest non-zero sub_sample_distance, m (bounds the sub-sample buffers). */
#define RW_DYN_SUB_SAMPLE_MIN 1e-3

#define RW_DYN_OPTIONS_INIT                                                                   \
    { 0.5, RW_DYN_CREEP_SHE, RW_DYN_STEP_MSBDF, 1e-3, 1e-5, 1e-4, 0.02, 0.5, 2.1e11, 0.28, 20.0, \
      0.0, 0.0, 0.02, 1e8, NULL, 4e7, 1e5, 0.0, 0.0, 1 }

/* The `dynamics:` section of a case (rw_dyn_config_schema): what a user chooses
 * about the dynamic runs.  The campaign gives the integrator creep_law, stepper,
 * max_step (as h_max), rtol, atol and contact_lead, builds the contact-geometry tables over
 * -y_range..+y_range, and cuts the line's first run_length metres into segments
 * runs; the other rw_dyn_options keep RW_DYN_OPTIONS_INIT or come from the
 * campaign and the materials. */
typedef struct rw_dyn_config {
    int contact_lead;   /* rw_dyn_options.contact_lead */
    int creep_law;      /* rw_dyn_creep_law */
    int stepper;        /* rw_dyn_stepper */
    double max_step;    /* s: rw_dyn_options.h_max (YAML ms) */
    double rtol, atol;  /* rw_dyn_options.rtol, atol: the integrator's error control */
    double y_range;     /* m: geometry tables from -y_range to +y_range (YAML mm) */
    double y_step;      /* m: geometry table spacing (YAML mm) */
    double run_length;  /* m of the line simulated from its start (0 = the whole line) */
    int segments;       /* independent runs the line is cut into at stations, run in parallel */
} rw_dyn_config;

extern const rw_cfg_schema rw_dyn_config_schema;

/* Flange tip of a wheel for flange-tip running over crossings (004 §5.1). */
typedef struct rw_dyn_flange_tip {
    double y_wheel, s_wheel; /* position on the wheel profile, m */
    double radius;           /* rolling radius at the tip, m */
    double curv_wheel;       /* transverse curvature at the tip, 1/m (> 0) */
} rw_dyn_flange_tip;

/* Flange tip of a wheel profile: its lowest point (largest radius r0 - z). */
int rw_dyn_flange_tip_from_profile(rw_dyn_flange_tip *out, const rw_profile *wheel, double r0);

/* Any geometry source: fill `out` for lateral shift y (m, + left) and yaw (rad).
 * Must be thread-safe and must not allocate. Returns >= 0, or < 0 on failure. */
typedef int (*rw_dyn_geometry_fn)(void *ctx, double y, double yaw, rw_wrgeom_state *out);

/* Analytic conical wheelset on knife-edge rails (verification fixture):
 * r = r0 +- lambda y (left wheel grows with y), contact angle lambda on both
 * wheels (tan(delta) = lambda), contact points at +-b, no flange. */
typedef struct rw_dyn_cone {
    double r0;          /* m */
    double lambda;      /* conicity (tan of the cone angle) */
    double b;           /* half distance of the contact points, m */
    double curv_wheel;  /* wheel transverse curvature (small > 0 for Hertz), 1/m */
    double curv_rail;   /* rail crown curvature, 1/m */
} rw_dyn_cone;
int rw_dyn_cone_lookup(void *ctx, double y, double yaw, rw_wrgeom_state *out);

typedef struct rw_dyn_progress {
    double t;        /* running time, s */
    double s;        /* position of the vehicle reference, m */
    double V;        /* speed, m/s */
    double fraction; /* of the run */
    size_t samples;  /* samples pushed so far */
} rw_dyn_progress;
/* Called after every sample; returning < 0 stops the run with that code. */
typedef int (*rw_dyn_progress_fn)(void *ctx, const rw_dyn_progress *p);

typedef struct rw_dyn_stats {
    double sim_time;     /* running time integrated, s */
    double distance;     /* m travelled */
    double wall_time;    /* s */
    size_t rhs_evals, jac_evals, samples;
    size_t sub_sampled;  /* sample intervals taken at their sub-intervals */
    size_t sub_sampled_pairs; /* of those, wheel pairs pushed at the sub-intervals */
    size_t steps, failed_steps; /* of the adaptive stepper */
    double cpu_time;     /* s of processor time of the run */
} rw_dyn_stats;

typedef struct rw_dynamics rw_dynamics;

/* Build for a vehicle on a line.  `tables` (may be NULL) has one geometry table
 * per wheel pair (NULL entries set later); opt NULL = RW_DYN_OPTIONS_INIT.
 * The vehicle, line and tables are referenced, not copied. */
int rw_dynamics_new(rw_dynamics **out, const rw_vehicle *vehicle, const rw_line *line,
                    const rw_wrgeom_table *const *tables, const rw_dyn_options *opt);
void rw_dynamics_free(rw_dynamics *dyn);

size_t rw_dynamics_npairs(const rw_dynamics *dyn);
/* Geometry of wheel pair `pair` (0 = front): a wrgeom table or a function. */
int rw_dynamics_set_geometry(rw_dynamics *dyn, size_t pair, const rw_wrgeom_table *table);
int rw_dynamics_set_geometry_fn(rw_dynamics *dyn, size_t pair, rw_dyn_geometry_fn fn, void *ctx);
/* Flange tips used over flange-tip crossings (side 0 left, 1 right); without
 * them the tread contact is kept there. */
int rw_dynamics_set_flange_tip(rw_dynamics *dyn, size_t pair, int side, const rw_dyn_flange_tip *tip);

/* Initial state of a body (default all zero): y (m), yaw (rad) and their rates. */
int rw_dynamics_set_initial(rw_dynamics *dyn, size_t body, double y, double yaw, double ydot,
                            double yawdot);

/* Integrate over [s_start, s_end]; streams to `sink` (may be NULL), calls
 * `progress` (may be NULL) after each sample.  Each run starts from the
 * initial state.  RW_ENUMERIC on integrator failure or lost contact. */
int rw_dynamics_run(rw_dynamics *dyn, const rw_contact_sink *sink, rw_dyn_progress_fn progress,
                    void *progress_ctx);

/* ---- kinematic record and replay (wear sub-steps, campaign.wear_substeps) ----------------
 * A record keeps, for every sample of a run, its time, the distance it stands for, the
 * whole state vector and, per wheel pair, the total lateral wheel-rail force and whether
 * a flange (or check-lip) point carried load.  rw_dynamics_replay evaluates the contacts
 * of every recorded sample again on the integrator's current geometry tables (e.g. after
 * a part of the step's wear was removed from the profiles) and pushes the new states to
 * the sink, without integrating: the vehicle runs as recorded, except that a wheel pair
 * that was in flange contact is moved laterally (by at most max_shift) until its lateral
 * wheel-rail force equals the recorded one again -- the suspension and inertia forces on
 * it are those of the run, so the worn flange stays pressed against the rail instead of
 * losing contact (quasi-static re-balance, docs/dynamics.md). */
typedef struct rw_dyn_record rw_dyn_record;
int rw_dyn_record_new(rw_dyn_record **out);
void rw_dyn_record_free(rw_dyn_record *rec);
void rw_dyn_record_clear(rw_dyn_record *rec);
size_t rw_dyn_record_samples(const rw_dyn_record *rec);
/* Record the samples of the following runs into rec (appended; NULL: stop). */
void rw_dynamics_set_record(rw_dynamics *dyn, rw_dyn_record *rec);

typedef struct rw_dyn_replay_stats {
    size_t samples;       /* samples replayed */
    size_t balanced;      /* pair evaluations re-balanced laterally */
    size_t unbalanced;    /* flange pairs whose force could not be matched within max_shift (kept) */
    double max_shift;     /* largest lateral move applied, m */
} rw_dyn_replay_stats;

/* Replay rec (made by an integrator of the same vehicle and options) on dyn's current
 * geometry.  max_shift, m: bound of the lateral re-balance (0: none). */
int rw_dynamics_replay(rw_dynamics *dyn, const rw_dyn_record *rec, double max_shift,
                       const rw_contact_sink *sink, rw_dyn_replay_stats *stats);

/* Current state of a body: out[4] = y, yaw, ydot, yawdot (valid inside the
 * progress callback and after a run). */
int rw_dynamics_body_state(const rw_dynamics *dyn, size_t body, double out[4]);

/* Wheel-pair forces at the current state (evaluated on demand): lateral
 * creep force (sum over the pair's contacts, track frame, + left), total
 * lateral wheel-rail force (creep + normal), and vertical loads. */
typedef struct rw_dyn_pair_forces {
    double creep_lateral;   /* N */
    double total_lateral;   /* N */
    double creep_long;      /* N, sum of Fx */
    double Q[2];            /* N, quasi-static vertical wheel loads, left/right */
    double y, yaw;          /* wheelset state */
} rw_dyn_pair_forces;
int rw_dynamics_pair_forces(rw_dynamics *dyn, size_t pair, rw_dyn_pair_forces *out);

/* Wear-relevant output per wheel over the last run: the creep work, sum over
 * samples and contact points of |Fx xi + Fy eta + Mz phi| ds, in J (N m);
 * used as the step- and sampling-convergence measure. */
double rw_dynamics_wheel_work(const rw_dynamics *dyn, int wheel);

const rw_dyn_stats *rw_dynamics_stats(const rw_dynamics *dyn);

/* Dynamic wheel loads (vertical–lateral decoupling, vertical.h): the quasi-static
 * load of wheel `wheel` (2 * pair + side) at wheel position x (m along the line) is
 * multiplied by fn(ctx, wheel, x) (negative values count as 0).  fn must be
 * thread-safe and must not allocate.  ctx_free (may be NULL) is called on ctx when
 * the integrator is freed or the ratio replaced: the integrator then owns ctx.
 * fn NULL: quasi-static loads (the default). */
typedef double (*rw_dyn_load_ratio_fn)(void *ctx, int wheel, double x);
int rw_dynamics_set_load_ratio(rw_dynamics *dyn, rw_dyn_load_ratio_fn fn, void *ctx, void (*ctx_free)(void *));
/* Called with the ratio's ctx at the start of every rw_dynamics_run, before the
 * integration (e.g. rw_vertical_prepare: the vertical run on first use); < 0 stops
 * the run with that code.  NULL: none. */
int rw_dynamics_set_load_ratio_prepare(rw_dynamics *dyn, int (*prepare)(void *ctx));

/* Replace the lateral rail-head compliance k_rail (N/m, > 0) and c_rail (N s/m, > 0)
 * of the options after construction (e.g. in series with a track model's lateral
 * stiffness).  RW_EINPUT when the integrator was built with rigid rails (k_rail 0). */
int rw_dynamics_set_rail_compliance(rw_dynamics *dyn, double k_rail, double c_rail);

/* Lateral track irregularity under the wheels (irregularity.h): each wheel pair's
 * contact geometry is taken relative to the rails' mean lateral position
 * y_a = (yL + yR)/2 at the pair and to their direction y_a' (yaw relative to the
 * rails), its rise and roll follow the relative lateral velocity ydot - V y_a'; the
 * slip stays the wheel's over the fixed rails.  Gauge variation g = yL - yR: each
 * wheel's contact points come from the pair table at its offset to its own rail
 * (y - y_a - g/2 on the left, y - y_a + g/2 on the right), the wheelset's rise and
 * roll rates the mean of the two lookups (to first order those of the mean offset:
 * their change with the gauge is neglected).  mirror_length > 0 for the return trip of a shuttle
 * (rw_irregularity_set_mirror).  The integrator builds its own object from p (one
 * per thread); p NULL or type none: smooth rails. */
int rw_dynamics_set_irregularity(rw_dynamics *dyn, const rw_irregularity_params *p, double mirror_length);

/* RW_EINPUT naming `where` unless sub_sample_distance is 0 or >= RW_DYN_SUB_SAMPLE_MIN. */
int rw_dyn_check_sub_sample(double sub_sample_distance, const char *where);

#endif
