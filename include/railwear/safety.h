/* railwear — running-safety checks on the contact states of a dynamics run
 * (docs/reliability.md, "Numerical faults").
 *
 * A checker wraps a contact sink (like the thermal wrapper, thermal.h): every
 * state the dynamics streams is checked, then forwarded unchanged.  Checks:
 *   derailment    Y/Q of a wheel above margin x Nadal's limit (indices.h,
 *                 rw_indices_nadal) continuously over `window` metres of the
 *                 line (EN 14363 style).  Y, Q summed over the contact points
 *                 of one sample as in indices.h:  Y = sum N sin d - Fy cos d,
 *                 Q = sum N cos d + Fy sin d.  The limit uses the flange angle
 *                 of the wheel (the steepest front-flank angle of its current
 *                 profile, or the configured angle) and the flange friction of
 *                 the line at the wheel's position (or the configured mu).
 *                 Samples with Q < q_min are not rated.
 *   contact_loss  a wheel with no loaded contact point (every N = 0) over at
 *                 least `distance` metres.
 *   excursion     a wheelset's lateral displacement beyond margin x the range
 *                 of the contact-geometry table (+-dynamics.y_range), where the
 *                 table only repeats its edge, over at least `distance` metres.
 *   nonfinite     NaN or Inf in any number of a contact state (immediately).
 * Lengths are sums of the distances the samples stand for (state ds).
 * Each check is off, warn (logged once per run and wheel with the worst
 * stretch; counted in an rw_safety_summary) or fault (the run stops with
 * RW_ENUMERIC, exit status 3).  Messages, e.g.
 *   derailment risk: wheel leading_left Y/Q 1.42 > Nadal limit 0.93 (flange
 *   angle 64.7 deg, mu 0.40) over 2.0 m at s = 2229.5 to 2231.5 m (section 17,
 *   curve R 60 m), rail step 3, wheel step 5
 * s is the wheel's (or wheelset's) own position on the line, m; sections are
 * counted from 1 (section 17 = line.sections[16]).
 *
 * Samples: the states of one sample (same t and distance) arrive together; a
 * sample is rated when the next one starts, at rw_safety_end_sample (the
 * campaign calls it after each sample through the progress callback, which also
 * catches samples in which no wheel is loaded at all) and at rw_safety_finish. */
#ifndef RAILWEAR_SAFETY_H
#define RAILWEAR_SAFETY_H

#include <stddef.h>
#include <stdio.h>

#include "railwear/config.h"
#include "railwear/contact_state.h"
#include "railwear/dynamics.h"
#include "railwear/line.h"
#include "railwear/profile.h"
#include "railwear/vehicle.h"

typedef enum { RW_SAFETY_OFF = 0, RW_SAFETY_WARN = 1, RW_SAFETY_FAULT = 2 } rw_safety_action;

typedef enum {
    RW_SAFETY_DERAILMENT = 0,
    RW_SAFETY_CONTACT_LOSS = 1,
    RW_SAFETY_EXCURSION = 2,
    RW_SAFETY_NONFINITE = 3,
    RW_SAFETY_NCHECKS = 4
} rw_safety_check;

/* Names of the checks as in the YAML ("derailment", "contact_loss", "excursion", "nonfinite"). */
extern const char *const rw_safety_check_names[RW_SAFETY_NCHECKS];
/* Names of the actions ("off", "warn", "fault"). */
extern const char *const rw_safety_action_names[];

typedef struct rw_safety_derailment {
    int action;          /* rw_safety_action (warn) */
    double window;       /* m over which Y/Q must stay above the limit (2) */
    double margin;       /* factor on Nadal's limit (1) */
    double flange_angle; /* rad; 0 = steepest front flank of each wheel's current profile (0) */
    double mu;           /* flange friction; 0 = the line's at the wheel position (0) */
    double q_min;        /* N: samples with Q below are not rated (1 kN, as indices.h) */
} rw_safety_derailment;

typedef struct rw_safety_contact_loss {
    int action;          /* (fault) */
    double distance;     /* m without a loaded contact point (2) */
} rw_safety_contact_loss;

typedef struct rw_safety_excursion {
    int action;          /* (fault) */
    double distance;     /* m beyond the range (0: any sample) */
    double margin;       /* factor on the table range (1) */
} rw_safety_excursion;

typedef struct rw_safety_nonfinite {
    int action;          /* off or fault (fault); warn is refused */
} rw_safety_nonfinite;

/* YAML `safety:` of a case (units: window / distance m, flange_angle deg,
 * q_min kN). */
typedef struct rw_safety_params {
    int enabled;         /* (true) all checks; false = none */
    rw_safety_derailment derailment;
    rw_safety_contact_loss contact_loss;
    rw_safety_excursion excursion;
    rw_safety_nonfinite nonfinite;
} rw_safety_params;

extern const rw_cfg_schema rw_safety_schema;
/* The defaults above. */
void rw_safety_params_default(rw_safety_params *out);

/* What the checker knows about the run (all borrowed for its lifetime). */
typedef struct rw_safety_run_info {
    const rw_line *line;           /* sections, friction, positions; may be NULL (no section named,
                                      mu: derailment.mu or the state's) */
    const rw_vehicle *vehicle;     /* wheel-pair positions x and bodies; may be NULL (x = 0,
                                      rw_safety_run cannot check excursions) */
    const rw_profile *const *wheels; /* current profile of every wheel (flange angle); may be NULL
                                      (flange_angle or, without it, the sample's largest contact angle) */
    int nwheels;                   /* 2 per wheel pair */
    double y_range;                /* m, half range of the geometry tables (0: no excursion check) */
    double sample_distance;        /* m, ds of a sample without states (0: the previous sample's) */
    int rail_step, wheel_step;     /* from 1, named in messages (0: not named) */
} rw_safety_run_info;

/* One stretch where a check held. */
typedef struct rw_safety_event {
    int check;                     /* rw_safety_check */
    int wheel;                     /* wheel index (excursion: the wheel on the side moved to) */
    int point;                     /* nonfinite: contact point; else -1 */
    double s0, s1;                 /* m, the stretch on the line */
    double length;                 /* m the check held */
    double value, limit;           /* worst value and its limit: Y/Q; m of no load (limit: distance);
                                      |y| m (limit: margin y_range) */
    double s_worst;                /* m, position of the worst value */
    double flange_angle, mu;       /* derailment: what the limit came from */
    double margin;                 /* derailment / excursion margin */
    int section;                   /* index at s_worst (-1: no line) */
    int section_type;              /* rw_line_section_type */
    double radius;                 /* m (curve) */
    int rail_step, wheel_step;
    char field[16];                /* nonfinite: name of the first non-finite number */
} rw_safety_event;

/* Warnings over one or more runs (a campaign): per check the number of
 * stretches, their total length and the worst one (largest value / limit). */
typedef struct rw_safety_summary {
    size_t events[RW_SAFETY_NCHECKS];
    double length[RW_SAFETY_NCHECKS];
    int has_worst[RW_SAFETY_NCHECKS];
    rw_safety_event worst[RW_SAFETY_NCHECKS];
} rw_safety_summary;

typedef struct rw_safety rw_safety;

/* Checker for one run.  RW_EINPUT on bad parameters. */
int rw_safety_new(rw_safety **out, const rw_safety_params *p, const rw_safety_run_info *info);
void rw_safety_free(rw_safety *s);
/* The wrapper sink (push = rw_safety_push, ctx = s) forwarding every state to
 * `next` (copied; may be NULL or have push NULL: check only). */
rw_contact_sink rw_safety_sink(rw_safety *s, const rw_contact_sink *next);
int rw_safety_push(void *ctx, const rw_contact_state *state);
/* End of a sample at vehicle position s_ref (m): rate it; a sample without any
 * state counts as no load on every wheel over sample_distance. */
int rw_safety_end_sample(rw_safety *s, double s_ref);
/* Lateral displacement y (m, + left) of wheel pair `pair` at vehicle position
 * s_ref (m), for the sample just ended. */
int rw_safety_lateral(rw_safety *s, int pair, double s_ref, double y);
/* Rate the last sample, close open stretches, log one warning per check and
 * wheel (the worst stretch of the run), add the run's warnings to `summary`
 * (may be NULL).  Returns the fault of a last stretch, else 0. */
int rw_safety_finish(rw_safety *s, rw_safety_summary *summary);
/* Add the warnings of `src` to `dst` (counts, lengths, the worse worst stretch). */
void rw_safety_summary_merge(rw_safety_summary *dst, const rw_safety_summary *src);
/* Warning stretches of the run so far (after finish: all). */
size_t rw_safety_warnings(const rw_safety *s, int check);

/* rw_dynamics_run with the checker around `next` and `progress`; checks off
 * (p NULL or !p->enabled): rw_dynamics_run alone.  The excursion check reads
 * every wheel pair's body state after each sample (vehicle needed). */
int rw_safety_run(const rw_safety_params *p, const rw_safety_run_info *info, rw_dynamics *dyn,
                  const rw_contact_sink *next, rw_dyn_progress_fn progress, void *progress_ctx,
                  rw_safety_summary *summary);

/* Steepest angle (rad) of the front flank of a wheel profile, between its
 * flange vertex (lowest point) and the reference point y = 0: the flange angle
 * of Nadal's formula (S1002: 70 deg).  NaN without a flange. */
double rw_safety_flange_angle(const rw_profile *wheel);

/* The message of an event (formats in docs/reliability.md). */
void rw_safety_event_message(char *out, size_t n, const rw_safety_event *e);
/* The summary as a Markdown section for report.md ("none" when empty). */
int rw_safety_summary_markdown(FILE *fp, const rw_safety_summary *sum);

#endif
