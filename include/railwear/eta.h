/* railwear — the remaining time of a campaign, from what its finished wheel steps cost.
 *
 * The wheel steps of a campaign do not cost the same: the first of a rail step (new
 * wheels) is cheaper than the later ones, and steps on worn rails can cost several
 * times those on new rails.  So the remaining time is not (runs left) x (mean time of
 * a run so far).  The estimate here (docs/performance.md, "ETA") takes the cost of
 * wheel step w of rail step r as a_r b_w:
 *   - b_w, the shape over the wheel steps: the cost of step w relative to the mean of
 *     its rail step, averaged over the rail steps that ran all their wheel steps
 *     (1 for every w before one has);
 *   - a_r, the level of the running rail step: its finished steps' cost over their
 *     b; with none finished, that of the last rail step with finished steps;
 *   - later rail steps at the running one's level (a trend over the rail steps is
 *     not extrapolated: on Florence the level rises and falls again);
 *   - the running step: its elapsed time over its done fraction, blended with a_r b_w
 *     until a quarter of it is done, less what it has already spent. */
#ifndef RAILWEAR_ETA_H
#define RAILWEAR_ETA_H

typedef struct rw_eta {
    int rail_steps, wheel_steps; /* R, W of the campaign */
    double *cost;                /* [R * W] seconds of each finished wheel step, NAN if not run */
    int *left;                   /* [R] wheel steps of each rail step still to run */
    double *shape;               /* [W] work array of rw_eta_remaining */
} rw_eta;

/* For R rail steps of W wheel steps each.  0 or RW_ENOMEM / RW_EINPUT. */
int rw_eta_init(rw_eta *e, int rail_steps, int wheel_steps);
void rw_eta_free(rw_eta *e);

/* Wheel step w of rail step r (both 0-based) finished after `seconds` of wall time. */
void rw_eta_step_done(rw_eta *e, int r, int w, double seconds);

/* n wheel steps of rail step r that will not run here: left out when the campaign
 * ends a rail step early (campaign.until_mileage), or run before a resume. */
void rw_eta_skip(rw_eta *e, int r, int n);

/* Seconds still to run while wheel step w of rail step r is `fraction` (0 .. 1) done
 * after `elapsed` seconds.  NAN when nothing is known yet (no finished step and
 * fraction 0). */
double rw_eta_remaining(const rw_eta *e, int r, int w, double fraction, double elapsed);

#endif
