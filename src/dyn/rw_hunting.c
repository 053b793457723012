/* railwear — nonlinear critical speed by continuation of the limit cycle
 * (hunting.h; [Tru99], [Tru13], [Pol06] in docs/references.md). */
#include "railwear/hunting.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "railwear/error.h"
#include "railwear/vec.h"

double rw_hunting_amplitude(const double *y, size_t i0, size_t n)
{
    if (i0 >= n)
        return 0.0;
    double lo = y[i0], hi = y[i0];
    for (size_t i = i0 + 1; i < n; ++i) {
        lo = y[i] < lo ? y[i] : lo;
        hi = y[i] > hi ? y[i] : hi;
    }
    return 0.5 * (hi - lo);
}

static int straight_line(rw_line **out, double V, double length, double mu)
{
    rw_line_section sec;
    rw_line_params lp;
    memset(&sec, 0, sizeof sec);
    sec.type = RW_LINE_STRAIGHT;
    sec.length = length;
    memset(&lp, 0, sizeof lp);
    lp.name = (char *)"critical_speed_straight";
    lp.gauge = 1.435;
    lp.rail_inclination = 40;
    lp.contact_spacing = 1.5;
    lp.mu_tread = lp.mu_flange = mu;
    lp.flange_angle = 0.6;
    lp.sections = &sec;
    lp.nsections = 1;
    lp.speed.mode = RW_LINE_SPEED_CONSTANT;
    lp.speed.max_speed = V;
    lp.speed.start_speed = V;
    lp.speed.grid = 1.0;
    return rw_line_new(out, &lp);
}

int rw_decay_trace_start(rw_decay_trace *tr, const rw_vehicle *v, const rw_wrgeom_table *const *tables,
                         double V, const rw_decay_run_options *run)
{
    rw_dyn_options dopt = RW_DYN_OPTIONS_INIT;
    memset(tr, 0, sizeof *tr);
    if (run->dyn)
        dopt = *run->dyn;
    else
        dopt.sample_distance = 0.25;
    dopt.s_start = 0.0;
    dopt.s_end = 0.0;
    if (!tables && !run->geometry_fn)
        return RW_ERROR(RW_EINPUT, "critical speed: no geometry tables and no geometry function");
    tr->body = run->body >= 0 ? run->body : v->pairs[0].body;
    RW_CHECK(straight_line(&tr->line, V, run->length, run->mu));
    RW_CHECK(rw_dynamics_new(&tr->d, v, tr->line, tables, &dopt));
    if (!tables)
        for (size_t p = 0; p < v->npairs; ++p)
            RW_CHECK(rw_dynamics_set_geometry_fn(tr->d, p, run->geometry_fn, run->geometry_ctx));
    return 0;
}

void rw_decay_trace_free(rw_decay_trace *tr)
{
    free(tr->y);
    rw_dynamics_free(tr->d);
    rw_line_free(tr->line);
    memset(tr, 0, sizeof *tr);
}

double rw_hunting_peak(const double *y, size_t i0, size_t n)
{
    double amax = 0;
    for (size_t k = i0; k < n; ++k)
        if (fabs(y[k]) > amax)
            amax = fabs(y[k]);
    return amax;
}

/* What decay_record returns to rw_dynamics_run when the motion has died out. */
#define DECAY_STOP (-1001)

static int decay_record(void *ctx, const rw_dyn_progress *pg)
{
    rw_decay_trace *tr = ctx;
    double st[4];
    (void)pg;
    if (rw_dynamics_body_state(tr->d, (size_t)tr->body, st) < 0)
        return RW_ERROR(RW_EINTERNAL, "critical speed: no body %d", tr->body);
    RW_CHECK(RW_VEC_RESERVE(tr->y, tr->cap, tr->n + 1, 8192));
    tr->y[tr->n++] = st[0];
    /* the motion has died out: the last 200 samples (after the first third) all small */
    if (tr->n > 200 && 3 * tr->n > tr->n_expected && fabs(st[0]) < tr->y_now &&
        tr->measure(tr->y, tr->n - 200, tr->n) < tr->y_window) {
        tr->died = 1;
        return DECAY_STOP;
    }
    return 0;
}

int rw_decay_trace_run(rw_decay_trace *tr, int *outcome)
{
    int rc = rw_dynamics_run(tr->d, NULL, decay_record, tr);
    *outcome = RW_DECAY_RAN;
    if (rc == DECAY_STOP || tr->died) {
        rw_error_clear();
        *outcome = RW_DECAY_DIED;
        return 0;
    }
    if (rc == RW_ENUMERIC) {
        rw_error_clear();
        *outcome = RW_DECAY_LOST;
        return 0;
    }
    return rc < 0 ? rc : 0;
}

static void options(rw_hunting_options *o, const rw_hunting_options *in)
{
    rw_hunting_options d = RW_HUNTING_OPTIONS_INIT;
    *o = in ? *in : d;
}

int rw_hunting_run_at(rw_hunting_point *out, double *state, const rw_vehicle *v,
                      const rw_wrgeom_table *const *tables, double V, const rw_hunting_options *opt_in)
{
    int rc = 0, outcome;
    rw_hunting_options opt;
    rw_decay_trace tr;
    memset(out, 0, sizeof *out);
    options(&opt, opt_in);
    out->V = V;
    if (!(V > 0) || !(opt.run.length > 0) || !(opt.window > 0 && opt.window <= 0.5) || !(opt.a_min > 0))
        return RW_ERROR(RW_EINPUT, "hunting: V %g m/s, length %g m, window %g (0, 0.5], a_min %g m", V, opt.run.length,
                        opt.window, opt.a_min);
    RW_TRY(rw_decay_trace_start(&tr, v, tables, V, &opt.run));
    for (size_t b = 0; b < v->p.nbodies; ++b)
        RW_TRY(rw_dynamics_set_initial(tr.d, b, state[4 * b], state[4 * b + 1], state[4 * b + 2], state[4 * b + 3]));
    tr.n_expected = (size_t)(opt.run.length / (opt.run.dyn ? opt.run.dyn->sample_distance : 0.25));
    tr.y_now = tr.y_window = 0.25 * opt.a_min;
    tr.measure = rw_hunting_amplitude;
    RW_TRY(rw_decay_trace_run(&tr, &outcome));
    if (outcome == RW_DECAY_DIED) {
        out->alive = 0;
        out->amplitude = rw_hunting_amplitude(tr.y, tr.n > 200 ? tr.n - 200 : 0, tr.n);
        out->before = NAN;
    } else if (outcome == RW_DECAY_LOST) {
        /* lost contact at speed: hunting beyond the flange, the state is not kept */
        out->failed = 1;
        out->alive = 1;
        out->amplitude = out->before = NAN;
    } else {
        size_t w = (size_t)(opt.window * (double)tr.n);
        size_t i1 = tr.n - w, i0 = i1 > w ? i1 - w : 0;
        out->amplitude = rw_hunting_amplitude(tr.y, i1, tr.n);
        out->before = rw_hunting_amplitude(tr.y, i0, i1);
        out->alive = out->amplitude >= opt.a_min && out->amplitude >= opt.hold * out->before;
        for (size_t b = 0; b < v->p.nbodies; ++b)
            RW_TRY(rw_dynamics_body_state(tr.d, b, state + 4 * b));
    }
cleanup:
    rw_decay_trace_free(&tr);
    return rc;
}

static int add_point(rw_hunting_result *r, const rw_hunting_point *p)
{
    r->runs++;
    if (r->npoints >= RW_HUNTING_MAX_POINTS)
        return RW_ERROR(RW_EINPUT, "hunting: more than %d runs (v_step or tol too small)", RW_HUNTING_MAX_POINTS);
    r->points[r->npoints++] = *p;
    return 0;
}

/* One run of the continuation at V from the last cycle's state cyc; when the
 * cycle has died there, one more run from cyc times shrink (hunting.h: a smaller
 * cycle that lives at V).  *alive = 1 with the state to go on from in trial (start
 * when the run failed: its state is not kept), 0 when no cycle lives at V. */
static int run_from_cycle(int *alive, rw_hunting_result *out, double *trial, const double *cyc, const double *start,
                          size_t ns, const rw_vehicle *v, const rw_wrgeom_table *const *tables, double V,
                          const rw_hunting_options *opt)
{
    rw_hunting_point pt;
    memcpy(trial, cyc, ns * sizeof *trial);
    RW_CHECK(rw_hunting_run_at(&pt, trial, v, tables, V, opt));
    RW_CHECK(add_point(out, &pt));
    if (pt.alive) {
        if (pt.failed)
            memcpy(trial, start, ns * sizeof *trial);
        *alive = 1;
        return 0;
    }
    *alive = 0;
    if (!(opt->shrink > 0))
        return 0;
    for (size_t i = 0; i < ns; ++i)
        trial[i] = opt->shrink * cyc[i];
    RW_CHECK(rw_hunting_run_at(&pt, trial, v, tables, V, opt));
    pt.restart = 1;
    RW_CHECK(add_point(out, &pt));
    *alive = pt.alive && !pt.failed;
    return 0;
}

int rw_hunting_continuation(rw_hunting_result *out, const rw_vehicle *v, const rw_wrgeom_table *const *tables,
                            const rw_hunting_options *opt_in)
{
    int rc = 0;
    rw_hunting_options opt;
    rw_hunting_point pt;
    struct timespec t0, t1;
    double *cyc = NULL, *trial = NULL, *start = NULL;
    double v_cyc = NAN, v_dead = NAN;
    options(&opt, opt_in);
    memset(out, 0, sizeof *out);
    out->V = INFINITY;
    out->v_dead = NAN;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    if (!(opt.v_start > opt.v_min) || !(opt.v_min > 0) || !(opt.v_step > 0) || !(opt.tol > 0))
        return RW_ERROR(RW_EINPUT, "hunting: need v_start %g > v_min %g > 0, v_step %g > 0, tol %g > 0 m/s",
                        opt.v_start, opt.v_min, opt.v_step, opt.tol);
    const size_t ns = 4 * v->p.nbodies;
    cyc = calloc(ns, sizeof *cyc);
    trial = calloc(ns, sizeof *trial);
    start = calloc(ns, sizeof *start);
    if (!cyc || !trial || !start) {
        rc = RW_ERROR(RW_ENOMEM, "hunting: states of %zu bodies", v->p.nbodies);
        goto cleanup;
    }
    /* the large cycle: every wheelset offset by y0 at v_start */
    for (size_t p = 0; p < v->npairs; ++p)
        start[4 * (size_t)v->pairs[p].body] = opt.y0;
    memcpy(cyc, start, ns * sizeof *cyc);
    RW_TRY(rw_hunting_run_at(&pt, cyc, v, tables, opt.v_start, &opt));
    RW_TRY(add_point(out, &pt));
    if (!pt.alive)
        goto done; /* no cycle at v_start: V = INFINITY */
    if (pt.failed)
        memcpy(cyc, start, ns * sizeof *cyc);
    v_cyc = opt.v_start;
    /* lower the speed step by step from the last cycle */
    for (double V = v_cyc - opt.v_step; V > opt.v_min - 1e-9; V -= opt.v_step) {
        int alive;
        RW_TRY(run_from_cycle(&alive, out, trial, cyc, start, ns, v, tables, V, &opt));
        if (!alive) {
            v_dead = V;
            break;
        }
        v_cyc = V;
        memcpy(cyc, trial, ns * sizeof *cyc);
    }
    if (isnan(v_dead)) {
        out->V = v_cyc; /* alive down to v_min */
        goto done;
    }
    /* bisection between the last speed with a cycle and the first without */
    while (v_cyc - v_dead > opt.tol) {
        double mid = 0.5 * (v_cyc + v_dead);
        int alive;
        RW_TRY(run_from_cycle(&alive, out, trial, cyc, start, ns, v, tables, mid, &opt));
        if (alive) {
            v_cyc = mid;
            memcpy(cyc, trial, ns * sizeof *cyc);
        } else {
            v_dead = mid;
        }
    }
    out->V = v_cyc;
    out->v_dead = v_dead;
    out->bracketed = 1;
done:
    clock_gettime(CLOCK_MONOTONIC, &t1);
    out->wall_time = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
cleanup:
    free(cyc);
    free(trial);
    free(start);
    return rc;
}
