/* railwear — remaining time of a campaign (see include/railwear/eta.h). */
#include "railwear/eta.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/error.h"

#define RW_ETA_RATE_TRUST 0.25 /* done fraction from which a step's own rate is trusted alone */

int rw_eta_init(rw_eta *e, int rail_steps, int wheel_steps)
{
    memset(e, 0, sizeof *e);
    if (rail_steps < 1 || wheel_steps < 1)
        return RW_ERROR(RW_EINPUT, "ETA of %d x %d steps", rail_steps, wheel_steps);
    e->rail_steps = rail_steps;
    e->wheel_steps = wheel_steps;
    e->cost = malloc((size_t)rail_steps * (size_t)wheel_steps * sizeof *e->cost);
    e->left = malloc((size_t)rail_steps * sizeof *e->left);
    e->shape = malloc((size_t)wheel_steps * sizeof *e->shape);
    if (!e->cost || !e->left || !e->shape) {
        rw_eta_free(e);
        return RW_ERROR(RW_ENOMEM, "out of memory");
    }
    for (int i = 0; i < rail_steps * wheel_steps; i++)
        e->cost[i] = NAN;
    for (int r = 0; r < rail_steps; r++)
        e->left[r] = wheel_steps;
    return 0;
}

void rw_eta_free(rw_eta *e)
{
    free(e->cost);
    free(e->left);
    free(e->shape);
    memset(e, 0, sizeof *e);
}

static int valid_step(const rw_eta *e, int r, int w)
{
    return r >= 0 && r < e->rail_steps && w >= 0 && w < e->wheel_steps;
}

void rw_eta_step_done(rw_eta *e, int r, int w, double seconds)
{
    if (!valid_step(e, r, w) || e->left[r] <= 0)
        return;
    e->left[r]--;
    if (isfinite(seconds) && seconds >= 0)
        e->cost[r * e->wheel_steps + w] = seconds;
}

void rw_eta_skip(rw_eta *e, int r, int n)
{
    if (!valid_step(e, r, 0) || n <= 0)
        return;
    e->left[r] = n >= e->left[r] ? 0 : e->left[r] - n;
}

/* b_w into shape[W]: step w's cost over its rail step's mean, averaged over the rail
 * steps before r that ran every wheel step; 1 where there is none. */
static void wheel_shape(const rw_eta *e, int r, double *shape)
{
    int W = e->wheel_steps, n = 0;
    for (int w = 0; w < W; w++)
        shape[w] = 0;
    for (int k = 0; k < r; k++) {
        const double *c = e->cost + k * W;
        double sum = 0;
        int full = 1;
        for (int w = 0; w < W && full; w++) {
            full = isfinite(c[w]);
            sum += c[w];
        }
        if (!full || !(sum > 0))
            continue;
        for (int w = 0; w < W; w++)
            shape[w] += c[w] * W / sum;
        n++;
    }
    for (int w = 0; w < W; w++)
        shape[w] = n > 0 ? shape[w] / n : 1.0;
}

/* a_k of rail step k: its finished steps' cost over their b; NAN when none finished. */
static double rail_level(const rw_eta *e, int k, const double *shape)
{
    const double *c = e->cost + k * e->wheel_steps;
    double sum = 0, weight = 0;
    for (int w = 0; w < e->wheel_steps; w++)
        if (isfinite(c[w])) {
            sum += c[w];
            weight += shape[w];
        }
    return weight > 0 ? sum / weight : NAN;
}

double rw_eta_remaining(const rw_eta *e, int r, int w, double fraction, double elapsed)
{
    if (!valid_step(e, r, w))
        return NAN;
    int W = e->wheel_steps;
    double *shape = e->shape;
    wheel_shape(e, r, shape);
    double level = NAN;
    for (int k = r; k >= 0 && isnan(level); k--)
        level = rail_level(e, k, shape);
    /* the running step: its own rate, trusted in proportion to how much of it is done */
    double f = fmin(fmax(fraction, 0.0), 1.0);
    double prior = level * shape[w], own = f > 0 ? elapsed / f : NAN;
    double trust = fmin(f / RW_ETA_RATE_TRUST, 1.0), step;
    if (isnan(prior) && isnan(own))
        return NAN;
    if (isnan(prior)) {
        step = own;
        level = shape[w] > 0 ? own / shape[w] : own;
    } else if (isnan(own)) {
        step = prior;
    } else {
        step = trust * own + (1.0 - trust) * prior;
    }
    if (e->left[r] <= 0)
        return 0.0;
    double remaining = fmax(step - elapsed, 0.0);
    /* the rest of this rail step, then the later ones, all at this rail step's level */
    for (int j = w + 1; j < W && j < w + e->left[r]; j++)
        remaining += level * shape[j];
    for (int k = r + 1; k < e->rail_steps; k++)
        for (int j = 0; j < e->left[k]; j++)
            remaining += level * shape[j];
    return remaining;
}
