/* railwear — nonlinear critical (hunting) speed by continuation of the limit
 * cycle (PHYSICS §11; the method of the bifurcation analyses of railway
 * vehicles; docs/references.md [Tru99], [Tru13], [Pol06]).
 *
 * The vehicle runs on straight track at constant speed.  The first run starts
 * at v_start (above the linear critical speed) with every wheelset offset by
 * y0, so that the motion settles on the large-amplitude limit cycle (hunting,
 * flange to flange when the cycle is large).  Then the speed is lowered by
 * v_step and each run starts from the state (y, yaw, their rates, of every
 * body) at the end of the last run that still had a cycle.  The cycle is
 * alive at a speed when, after the transient, the half peak-to-peak lateral
 * amplitude A of the watched wheelset over the last `window` of the run is at
 * least a_min and has not fallen below `hold` times its value over the window
 * before (a cycle that is dying slowly near the fold is not counted).  a_min
 * is a floor well below the amplitude at which a branch folds (the cycles
 * collapse from a finite amplitude there): a floor near that amplitude would
 * find the speed where A crosses it instead of the fold.  The
 * first speed without a cycle brackets the fold; bisection between the last
 * speed with a cycle and the first without, each run again from the last
 * cycle's state, refines it to tol.  The nonlinear critical speed is the
 * lowest speed with a stable limit cycle; below it only the centred running
 * (zero branch) is stable.  Several cycles can coexist (a large flange-to-flange
 * one and smaller tread cycles), each with its own fold, and a cycle followed
 * down reports the fold of its own branch only.  So wherever the followed cycle
 * dies (in the descent and in the bisection), the run is repeated once from the
 * last cycle's state scaled by `shrink`: when that run lands on a smaller cycle
 * that is alive there, the continuation goes on along it.  The result is the
 * lowest fold among the nested branches reachable this way.  Damper strokes of
 * series-stiffness dampers start each run from zero (their state is not part
 * of the body state; they relax within c / k ~ 10 ms).
 *
 * Branch data: every run's (V, A, alive) in the order run, for the
 * bifurcation diagram (figures.h, rw_figure_bifurcation). */
#ifndef RAILWEAR_HUNTING_H
#define RAILWEAR_HUNTING_H

#include <stddef.h>

#include "railwear/dynamics.h"
#include "railwear/line.h"
#include "railwear/vehicle.h"
#include "railwear/wrgeom.h"

/* The straight-track runs of a critical-speed search (continuation or bisection). */
typedef struct rw_decay_run_options {
    double length;       /* m of straight track per run (1500) */
    double mu;           /* friction on tread and flange (0.4) */
    int body;            /* body watched; -1 = the leading wheel pair (-1) */
    const rw_dyn_options *dyn; /* NULL: RW_DYN_OPTIONS_INIT with sample_distance 0.25 m */
    rw_dyn_geometry_fn geometry_fn; /* for every wheel pair when tables is NULL (NULL) */
    void *geometry_ctx;
} rw_decay_run_options;

#define RW_DECAY_RUN_OPTIONS_INIT { 1500.0, 0.4, -1, NULL, NULL, NULL }

typedef struct rw_hunting_options {
    double v_start;      /* m/s, first speed, on the large cycle (150) */
    double v_min;        /* m/s, lowest speed tried (20) */
    double v_step;       /* m/s, speed decrement of the continuation (5) */
    double tol;          /* m/s, bisection width (0.5) */
    double y0;           /* m, initial offset of every wheelset at v_start (6e-3) */
    double a_min;        /* m, a cycle has A >= a_min (0.1e-3): a floor well below the fold's amplitude */
    double window;       /* fraction of the run over which A is measured (0.2) */
    double hold;         /* alive also needs A_last >= hold A_before (0.8) */
    double shrink;       /* where the cycle dies, retry from the last cycle's state times shrink
                            (0: no retry) to reach a smaller cycle's branch (0.7) */
    rw_decay_run_options run;
} rw_hunting_options;

#define RW_HUNTING_OPTIONS_INIT \
    { 150.0, 20.0, 5.0, 0.5, 6e-3, 0.1e-3, 0.2, 0.8, 0.7, RW_DECAY_RUN_OPTIONS_INIT }

/* One run of the continuation. */
typedef struct rw_hunting_point {
    double V;            /* m/s */
    double amplitude;    /* m, A over the last window */
    double before;       /* m, A over the window before */
    int alive;           /* 1: limit cycle */
    int failed;          /* the dynamics stopped (lost contact): counted alive, state not kept */
    int restart;         /* 1: a retry from the shrunk state of the last cycle */
} rw_hunting_point;

#define RW_HUNTING_MAX_POINTS 160

typedef struct rw_hunting_result {
    double V;            /* lowest speed with a cycle, m/s; INFINITY: no cycle at v_start;
                            v_min: the cycle lives down to v_min */
    double v_dead;       /* highest speed tried without a cycle below V (NaN: none) */
    int bracketed;       /* 1: the fold lies in [v_dead, V] */
    int runs;
    size_t npoints;
    rw_hunting_point points[RW_HUNTING_MAX_POINTS];
    double wall_time;    /* s */
} rw_hunting_result;

/* Half peak-to-peak of y[i0 .. n) (0 when empty). */
double rw_hunting_amplitude(const double *y, size_t i0, size_t n);

/* The lateral displacement of one body, sampled along a critical-speed run, that
 * stops the run once the motion has died out.  With n samples recorded, the run
 * stops when n > 200, 3 n > n_expected, |y| of the last sample < y_now, and
 * measure(y, n - 200, n) < y_window: measure is rw_hunting_amplitude (half peak
 * to peak) or rw_hunting_peak (largest |y|).  The trace owns the run's line and
 * dynamics. */
typedef struct rw_decay_trace {
    rw_line *line;
    rw_dynamics *d;
    int body;
    double *y;
    size_t n, cap;
    size_t n_expected; /* samples the whole run would give (0: no minimum) */
    double y_now;      /* m */
    double y_window;   /* m */
    double (*measure)(const double *y, size_t i0, size_t n);
    int died;          /* 1: the run was stopped because the motion died out */
} rw_decay_trace;

/* The outcome of rw_decay_trace_run. */
enum { RW_DECAY_RAN = 0, RW_DECAY_DIED = 1, RW_DECAY_LOST = 2 };

/* Start a trace (zero-filled first) of run->body on the line and dynamics of a
 * critical-speed run: straight constant-speed track of run->length m at V, 1435 mm
 * gauge, 1:40, friction run->mu on tread and flange; dynamics options run->dyn over
 * the whole line; geometry from the tables, or run->geometry_fn for every wheel pair
 * when tables is NULL.  Set the initial state on tr->d and the trace's thresholds,
 * then call rw_decay_trace_run; rw_decay_trace_free in any case. */
int rw_decay_trace_start(rw_decay_trace *tr, const rw_vehicle *v, const rw_wrgeom_table *const *tables,
                         double V, const rw_decay_run_options *run);

/* Run the trace's dynamics to the end of its line or until the motion dies out;
 * *outcome is RW_DECAY_RAN, RW_DECAY_DIED, or RW_DECAY_LOST when contact was lost
 * or the integrator failed (the error is cleared).  Returns 0 or another error. */
int rw_decay_trace_run(rw_decay_trace *tr, int *outcome);

/* Free the samples, the dynamics and the line (the struct itself is the caller's). */
void rw_decay_trace_free(rw_decay_trace *tr);

/* Largest |y| of y[i0 .. n) (0 when empty). */
double rw_hunting_peak(const double *y, size_t i0, size_t n);

/* One run at V from state[4 * nbodies] (y, yaw, ydot, yawdot per body, the
 * layout of rw_dynamics_set_initial); on return state holds the end state
 * (unchanged when the run failed). */
int rw_hunting_run_at(rw_hunting_point *out, double *state, const rw_vehicle *v,
                      const rw_wrgeom_table *const *tables, double V, const rw_hunting_options *opt);

/* The continuation described above. */
int rw_hunting_continuation(rw_hunting_result *out, const rw_vehicle *v, const rw_wrgeom_table *const *tables,
                            const rw_hunting_options *opt);

#endif
