/* railwear — the campaign driver: the main job (PHYSICS §1, §7; 004 Fig. 8).
 *
 * One discrete wheel step = one dynamic run of the vehicle over the whole line
 * on the current wheel and rail profiles, with the contact states streamed to
 * the wear/RCF accumulators, then one profile update scaled so the deepest
 * wheel wear is D_step^w (002 eq. 28).  The same scale (km_step) applies to
 * every wheel of the vehicle, since they all run the same distance.
 *
 * Nested strategy (004 Fig. 8): each rail step runs the whole wheel evolution
 * (new wheels, `wheel_steps` steps) on the current rails; the rail wear per
 * vehicle passage of each wheel step is kept ("virtual rail profiles"), their
 * average weighted by the distance each wheel state ran (km_step) is scaled to
 * D_step^r (004 eq. 15) and removed from both rails.
 *
 * RCF (004 §4.2): the crack length of each step is scaled like the wear,
 * turned into a depth (CL/f), reduced by the wear depth of the same step and
 * floored at 0 (eq. 16), and added over the steps (eq. 17).
 *
 * After every wheel step the state is checkpointed; --resume continues after
 * the last complete step. */
#include "railwear/campaign.h"

#include <math.h>
#include <time.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/dynamics.h"
#include "railwear/vertical.h"
#include "railwear/error.h"
#include "railwear/fsutil.h"
#include "railwear/json.h"
#include "railwear/log.h"
#include "railwear/profgen.h"
#include "railwear/profile.h"
#include "railwear/rcf.h"
#include "railwear/update.h"
#include "railwear/progress.h"
#include "railwear/refdims.h"
#include "railwear/signal.h"
#include "railwear/spool.h"
#include "railwear/wearacc.h"
#include "railwear/wrgeom.h"
#include "rw_campaign_impl.h"
#include "rw_campaign_io.h"
#include "rw_campaign_plots.h"
#include "rw_campaign_report.h"
#include "rw_campaign_results.h"
#include "rw_campaign_summary.h"
#include "rw_checkpoint.h"

#define PATH_MAX_LEN 4096

/* ---- set-up -------------------------------------------------------------------------- */

/* Rebuild a profile from its own knots (interpolating spline).  Every profile the
 * campaign keeps goes through this, and so does a profile read back from a
 * checkpoint (rw_checkpoint.c stores the knots exactly), so a resumed run continues
 * from bit-identical profiles. */
static int canonical_profile(rw_profile **p)
{
    rw_profile *q = NULL;
    RW_CHECK(rw_profile_new_from_points(&q, rw_profile_y(*p), rw_profile_z(*p), rw_profile_n(*p),
                                        rw_profile_kind_of(*p), 0.0));
    if (rw_profile_kind_of(*p) == RW_PROFILE_WHEEL)
        rw_profile_set_inner_face(q, rw_profile_inner_face(*p));
    rw_profile_set_name(q, rw_profile_name(*p));
    rw_profile_free(*p);
    *p = q;
    return 0;
}


static int load_body_profile(rw_profile **out, const rw_case_body *b, rw_profile_kind kind)
{
    if (b->profile && b->profile[0])
        RW_CHECK(rw_profile_load(out, b->profile, kind));
    else
        RW_CHECK(rw_profgen_by_name(out, b->generate));
    if (kind == RW_PROFILE_WHEEL && b->inner_face > 0)
        rw_profile_set_inner_face(*out, b->inner_face);
    return 0;
}

static double pair_radius(const rw_campaign *cp, size_t pair)
{
    if (cp->c->wheel.radius > 0)
        return cp->c->wheel.radius;
    const rw_vehicle_body *b = &cp->veh->p.bodies[cp->veh->pairs[pair].body];
    return b->wheel_radius;
}

static int build_geometry(rw_campaign *cp)
{
    const rw_line_params *lp = rw_line_get_params(cp->line);
    rw_wrgeom_grid grid = RW_WRGEOM_GRID_INIT;
    grid.y_min = -cp->c->dynamics.y_range;
    grid.y_max = cp->c->dynamics.y_range;
    grid.dy = cp->c->dynamics.y_step;
    for (size_t p = 0; p < cp->npairs; p++) {
        const rw_vehicle_body *b = &cp->veh->p.bodies[cp->veh->pairs[p].body];
        rw_wrgeom_params gp = RW_WRGEOM_PARAMS_INIT;
        gp.gauge = lp->gauge;
        gp.inclination = lp->rail_inclination > 0 ? 1.0 / lp->rail_inclination : 0.0;
        gp.flange_back = b->flange_back;
        gp.r0_left = gp.r0_right = pair_radius(cp, p);
        const int *at = cp->dir[cp->cur].wheel_of;
        int rc = rw_wrgeom_new(&cp->geom[p], cp->wheel[at[2 * p]], cp->wheel[at[2 * p + 1]], cp->rail[0],
                               cp->rail[1], &gp);
        if (rc < 0) {
            rw_error_prefix("wheel pair %zu on the rails: ", p + 1);
            return rc;
        }
        rc = rw_wrgeom_table_new(&cp->table[p], cp->geom[p], &grid);
        if (rc < 0) {
            rw_error_prefix("contact-geometry table of wheel pair %zu: ", p + 1);
            return rc;
        }
    }
    return 0;
}

/* The geometry and the tables built anew from the current profiles: a fresh build is
 * a function of the profiles alone, so a resumed run gets the same tables. */
static int rebuild_tables(rw_campaign *cp)
{
    for (size_t p = 0; p < cp->npairs; p++) {
        rw_wrgeom_table_free(cp->table[p]);
        rw_wrgeom_free(cp->geom[p]);
        cp->table[p] = NULL;
        cp->geom[p] = NULL;
    }
    int rc = build_geometry(cp);
    if (rc < 0) {
        rw_error_prefix("after the profile update: ");
        return rc;
    }
    for (size_t p = 0; p < cp->npairs; p++)
        if (rw_wrgeom_table_fallbacks(cp->table[p]) > 0)
            rw_log_debug("contact geometry of wheel pair %zu: %zu table node(s) from a neighbour", p + 1,
                         rw_wrgeom_table_fallbacks(cp->table[p]));
    return 0;
}

/* An integrator's contact geometry: the current tables and flange tips. */
static int attach_geometry(rw_campaign *cp, rw_dynamics *dyn)
{
    for (size_t p = 0; p < cp->npairs; p++) {
        RW_CHECK(rw_dynamics_set_geometry(dyn, p, cp->table[p]));
        for (int side = 0; side < 2; side++) {
            rw_dyn_flange_tip tip;
            const rw_profile *wp = cp->wheel[cp->dir[cp->cur].wheel_of[2 * p + side]];
            int found = rw_dyn_flange_tip_from_profile(&tip, wp, pair_radius(cp, p)) == 0;
            RW_CHECK(rw_dynamics_set_flange_tip(dyn, p, side, found ? &tip : NULL));
        }
    }
    return 0;
}

/* New tables for a replay on the current profiles (wear sub-steps): the integrators
 * keep their record and vertical model, only their geometry changes. */
static int refresh_tables(rw_campaign *cp)
{
    RW_CHECK(rebuild_tables(cp));
    for (int k = 0; k < cp->nseg; k++)
        RW_CHECK(attach_geometry(cp, cp->seg_dyn[k]));
    return 0;
}

/* New tables and fresh integrators on them: each run starts from the same state
 * whatever ran before. */
static int refresh_geometry(rw_campaign *cp)
{
    RW_CHECK(rebuild_tables(cp));
    for (int k = 0; k < cp->nseg; k++) {
        rw_dynamics_free(cp->seg_dyn[k]);
        cp->seg_dyn[k] = NULL;
    }
    cp->dyn = NULL;
    for (int k = 0; k < cp->nseg; k++) {
        rw_dyn_options o = cp->dopt;
        if (cp->nseg > 1 || cp->cur > 0) {
            o.s_start = cp->seg_bounds[k];
            o.s_end = cp->seg_bounds[k + 1];
        }
        RW_CHECK(rw_dynamics_new(&cp->seg_dyn[k], cp->veh, cp->line, NULL, &o));
        rw_dynamics *dyn = cp->seg_dyn[k];
        /* the return trip runs on the mirrored line: its irregularity is the track's at L - s */
        double mirror = cp->cur > 0 ? rw_line_length(cp->dir[0].line) : 0.0;
        if (cp->c->irregularity.lateral)
            RW_CHECK(rw_dynamics_set_irregularity(dyn, &cp->c->irregularity, mirror));
        /* ---- dynamic wheel loads on a flexible track or irregular rails (vertical.h,
         * docs/dynamics.md): vertical-lateral decoupling: the vertical model runs over
         * this segment's range before the lateral run, once per campaign (it does not
         * depend on the profiles); the campaign owns it, the integrator scales its loads */
        if (rw_vertical_needed(&cp->c->track, &cp->c->irregularity)) {
            if (!cp->seg_vert[k]) {
                size_t nvw = 2 * cp->veh->npairs;
                rw_vertical_wheel *vw = malloc(nvw * sizeof *vw);
                rw_vertical *vm = NULL;
                double vs0 = o.s_start, vs1 = o.s_end > 0 ? o.s_end : cp->line_length;
                int vrc = vw ? rw_vertical_wheels_from_vehicle(vw, cp->veh, NULL)
                             : RW_ERROR(RW_ENOMEM, "out of memory");
                if (vrc >= 0)
                    vrc = rw_vertical_new(&vm, vw, nvw, &cp->c->track, &cp->c->irregularity, NULL);
                free(vw);
                if (vrc >= 0) {
                    rw_vertical_set_mirror(vm, mirror);
                    vrc = rw_vertical_defer_line(vm, cp->line, vs0, vs1);
                }
                if (vrc < 0) {
                    rw_vertical_free(vm);
                    rw_error_prefix("vertical track model: ");
                    return vrc;
                }
                cp->seg_vert[k] = vm;
            }
            RW_CHECK(rw_dynamics_set_load_ratio(dyn, rw_vertical_ratio_fn, cp->seg_vert[k], NULL));
            /* the vertical run happens when an integrator first runs (on its thread) */
            RW_CHECK(rw_dynamics_set_load_ratio_prepare(dyn, rw_vertical_prepare));
        }
        /* ---- end of the dynamic wheel loads ---- */
        RW_CHECK(attach_geometry(cp, dyn));
    }
    cp->dyn = cp->seg_dyn[0];
    return 0;
}

/* Make direction d the running one: its vehicle, line and segments, the wheels at
 * their places on this trip, and fresh tables and integrators on them. */
static int use_direction(rw_campaign *cp, int d)
{
    cp->cur = d;
    cp->veh = cp->dir[d].veh;
    cp->line = cp->dir[d].line;
    cp->seg_bounds = cp->dir[d].seg_bounds;
    cp->seg_vert = cp->dir[d].seg_vert;
    cp->seg_rec = cp->dir[d].seg_rec;
    return refresh_geometry(cp);
}

/* Where the run is cut into dynamics.segments independent runs: at the station
 * nearest to each equal share of the simulated length (stops are where the
 * vehicle is at rest, so a run that starts there at rest, centred, loses
 * little), or at the share itself where no station lies within half a share.  A function of
 * the case alone, so the results do not depend on the thread count.  This cuts
 * [s0, s1] of `line` into cp->nseg runs (segment_bounds: per direction). */
static int cut_at_stations(rw_campaign *cp, const rw_line *line, double s0, double s1, double *bounds)
{
    int n = cp->nseg;
    bounds[0] = s0;
    bounds[n] = s1;
    const rw_line_params *lp = rw_line_get_params(line);
    double share = (s1 - s0) / n, ds = cp->c->campaign.sample_distance;
    if (n > 1 && !(share > 2 * ds))
        return RW_ERROR(RW_EINPUT, "dynamics.segments = %d: the simulated %.0f m cannot be cut into that many runs",
                        n, s1 - s0);
    for (int k = 1; k < n; k++) {
        /* the nearest station within half a share of the target, else the target */
        double target = s0 + share * k, best = target, dbest = 0.5 * share;
        for (size_t i = 0; i < lp->speed.nstations; i++) {
            double ps = lp->speed.stations[i].position;
            if (ps > bounds[k - 1] + ds && ps < s1 - ds && fabs(ps - target) < dbest) {
                dbest = fabs(ps - target);
                best = ps;
            }
        }
        bounds[k] = best;
    }
    if (n > 1) {
        char msg[512];
        size_t len = 0;
        for (int k = 0; k <= n && len < sizeof msg; k++)
            len += (size_t)snprintf(msg + len, sizeof msg - len, "%s%.0f", k ? ", " : "", bounds[k]);
        rw_log_info("dynamics: %d independent runs between s = %s m", n, msg);
    }
    return 0;
}

/* The integrators' and records' arrays, and each direction's cut of the simulated
 * stretch: the return trip covers the same track from its far end. */
static int segment_bounds(rw_campaign *cp)
{
    int n = cp->c->dynamics.segments > 1 ? cp->c->dynamics.segments : 1;
    cp->nseg = n;
    cp->seg_dyn = calloc((size_t)n, sizeof *cp->seg_dyn);
    if (!cp->seg_dyn)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    for (int d = 0; d < cp->ndir; d++) {
        rw_campaign_dir *dr = &cp->dir[d];
        dr->seg_vert = calloc((size_t)n, sizeof *dr->seg_vert);
        dr->seg_bounds = calloc((size_t)n + 1, sizeof *dr->seg_bounds);
        dr->seg_rec = calloc((size_t)n, sizeof *dr->seg_rec);
        if (!dr->seg_vert || !dr->seg_bounds || !dr->seg_rec)
            return RW_ERROR(RW_ENOMEM, "out of memory");
        if (cp->c->campaign.wear_substeps > 1)
            for (int k = 0; k < n; k++)
                RW_CHECK(rw_dyn_record_new(&dr->seg_rec[k]));
        /* the return trip covers the same stretch of track, from its far end */
        double s1 = d == 0 ? cp->line_length : rw_line_length(dr->line);
        RW_CHECK(cut_at_stations(cp, dr->line, s1 - cp->line_length, s1, dr->seg_bounds));
    }
    return 0;
}

/* Hand the buffered states to the per-wheel damage sinks: each wheel's states are
 * processed in their order by one thread, so the sums (and the results) do not
 * depend on the number of threads. */
static int flush_states(rw_campaign *cp)
{
    int rc = 0;
    int nw = cp->nwheels;
#pragma omp parallel for schedule(dynamic, 1) reduction(min : rc)
    for (int w = 0; w < nw; w++) {
        for (size_t i = 0; i < cp->nbuf; i++) {
            if (cp->buf[i].wheel != w)
                continue;
            int r = rw_wearacc_push(cp->acc[w], &cp->buf[i]);
            if (r < 0) {
                rc = r;
                break;
            }
        }
    }
    cp->nbuf = 0;
    return rc;
}

/* The sink the dynamics sees: contact-point histograms, then the accumulators. */
static int campaign_push(void *ctx, const rw_contact_state *st)
{
    rw_campaign *cp = ctx;
    if (st->wheel < 0 || st->wheel >= cp->nwheels)
        return RW_ERROR(RW_EINTERNAL, "contact state of wheel %d of %d", st->wheel, cp->nwheels);
    /* the wheel at this place on this trip */
    int wheel = cp->dir[cp->cur].wheel_of[st->wheel];
    if (!cp->replaying && st->N > 0) {
        double y = st->y_wheel;
        long bin = lround(floor((y - RW_HIST_Y0) / RW_HIST_DY));
        if (bin >= 0 && bin < RW_HIST_N)
            cp->hist[(size_t)wheel * RW_HIST_N + (size_t)bin] += st->ds;
    }
    if (cp->states_fp)
        fprintf(cp->states_fp, "%d,%d,%d,%.4f,%.3f,%.3f,%.3f,%.3f,%.4f,%.5f,%.1f,%.3f,%.3f,%.4f,%.6g,%.6g,%.6g,%.3f,%.1f,%.1f\n",
                st->wheel, st->side, st->point, st->t, st->distance, st->y_wheel * 1e3, st->y_rail * 1e3,
                st->contact_angle * 180.0 / M_PI, st->rolling_radius * 1e3, st->ds, st->N, st->a * 1e3,
                st->b * 1e3, st->V, st->xi, st->eta, st->phi, st->mu, st->Fx, st->Fy);
    if (cp->iacc && !cp->replaying && cp->cur == 0) /* the indices of the way out */
        RW_CHECK(rw_indices_acc_push(cp->iacc, st));
    cp->buf[cp->nbuf] = *st;
    cp->buf[cp->nbuf].wheel_profile = cp->wheel[wheel]; /* the surfaces of this contact (kp.h) */
    cp->buf[cp->nbuf].rail_profile = cp->rail[st->side];
    cp->buf[cp->nbuf++].wheel = wheel;
    return cp->nbuf == RW_STATE_BUFFER ? flush_states(cp) : 0;
}

/* Optional stream of every contact state of the run (output.contact_states). */
static int states_open(rw_campaign *cp, rw_atomic_file *f)
{
    char rel[128], dir[PATH_MAX_LEN], path[PATH_MAX_LEN];
    snprintf(rel, sizeof rel, "steps/r%02d_w%02d", cp->rail_step + 1, cp->wheel_step + 1);
    RW_CHECK(rw_path_join(dir, sizeof dir, cp->out_dir, rel));
    RW_CHECK(rw_mkdir_p(dir));
    RW_CHECK(rw_path_join(path, sizeof path, dir, "contact_states.csv"));
    RW_CHECK(rw_atomic_open(f, path));
    fprintf(f->fp, "wheel,side,point,t_s,distance_m,y_wheel_mm,y_rail_mm,contact_angle_deg,R_mm,ds_m,N,a_mm,b_mm,"
                   "V,xi,eta,phi_1pm,mu,Fx,Fy\n");
    cp->states_fp = f->fp;
    return 0;
}

/* The campaign's progress with the running wheel step `fraction` done. */
static void campaign_progress(rw_campaign *cp, double fraction)
{
    if (cp->eta.rail_steps > 0)
        rw_progress_set_eta(&cp->progress, rw_eta_remaining(&cp->eta, cp->rail_step, cp->wheel_step, fraction,
                                                            rw_progress_now() - cp->step_t0));
    rw_progress_update(&cp->progress, cp->runs_done + fraction);
}

static int dyn_progress(void *ctx, const rw_dyn_progress *p)
{
    rw_campaign *cp = ctx;
    campaign_progress(cp, (cp->pass_done + p->fraction) / cp->ndir);
    if (rw_signal_pending())
        return RW_ERROR(RW_EINTERRUPT, "interrupted at %.0f m of the line during wheel step %d of rail step %d",
                        p->s, cp->wheel_step + 1, cp->rail_step + 1);
    return 0;
}

/* ---- the run cut into independent segments (dynamics.segments) -------------------- */

typedef struct seg_run {
    rw_campaign *cp;
    int k;
    double *fraction;          /* per segment, shared */
    rw_state_spool *states;    /* the segment's states, drained in line order afterwards */
    int rc;
    char msg[600];
    rw_safety_summary safety;  /* this segment's warnings, merged in order afterwards */
    rw_dyn_replay_stats replay; /* of a replay */
} seg_run;

static int seg_progress(void *ctx, const rw_dyn_progress *p)
{
    seg_run *r = ctx;
    rw_campaign *cp = r->cp;
#pragma omp atomic write
    r->fraction[r->k] = p->fraction;
    if (omp_get_thread_num() == 0) {
        double sum = 0;
        for (int k = 0; k < cp->nseg; k++) {
            double f;
#pragma omp atomic read
            f = r->fraction[k];
            sum += f;
        }
        campaign_progress(cp, (cp->pass_done + sum / cp->nseg) / cp->ndir);
    }
    if (rw_signal_pending())
        return RW_ERROR(RW_EINTERRUPT, "interrupted at %.0f m of the line during wheel step %d of rail step %d",
                        p->s, cp->wheel_step + 1, cp->rail_step + 1);
    return 0;
}

static void replay_log(const rw_dyn_replay_stats *st, int segment)
{
    rw_log_debug("replay of run segment %d: %zu samples, %zu flange pairs re-balanced (largest shift %.3f mm), "
                 "%zu not", segment, st->samples, st->balanced, st->max_shift * 1e3, st->unbalanced);
}

/* How a pass over the line makes its contact states. */
typedef struct {
    int replay;       /* 0: a dynamics run (recorded when the step has wear sub-steps); 1: a replay
                         of the run's record on the current profiles (rw_dynamics_replay) */
    double max_shift; /* replay: how far a flange-contact pair may move laterally, m */
} line_pass;

static const line_pass dynamics_pass = {0, 0.0};

/* Run the segments in parallel, each into its own spool (spool.h: memory flat in
 * the line length), then hand every state to `sink` in line order, as one run
 * would (or replay each segment's record). */
static int run_segments(rw_campaign *cp, const rw_safety_run_info *info, const rw_contact_sink *sink,
                        const line_pass *pass, double *wall_s, double *sim_s)
{
    int n = cp->nseg, rc = 0;
    seg_run *runs = calloc((size_t)n, sizeof *runs);
    double *fraction = calloc((size_t)n, sizeof *fraction);
    if (!runs || !fraction) {
        free(runs);
        free(fraction);
        return RW_ERROR(RW_ENOMEM, "out of memory");
    }
    for (int k = 0; k < n && rc == 0; k++)
        rc = rw_state_spool_new(&runs[k].states, RW_SPOOL_BLOCK_STATES, NULL);
    if (rc < 0) {
        for (int k = 0; k < n; k++)
            rw_state_spool_free(runs[k].states);
        free(runs);
        free(fraction);
        return rc;
    }
    /* longest expected run first (simulated time), so two threads finish together */
    int order[64];
    for (int k = 0; k < n; k++) {
        int i = k;
        double tk = rw_line_time_at(cp->line, cp->seg_bounds[k + 1]) - rw_line_time_at(cp->line, cp->seg_bounds[k]);
        while (i > 0) {
            int o = order[i - 1];
            double to = rw_line_time_at(cp->line, cp->seg_bounds[o + 1]) - rw_line_time_at(cp->line, cp->seg_bounds[o]);
            if (to >= tk)
                break;
            order[i] = o;
            i--;
        }
        order[i] = k;
    }
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
#pragma omp parallel for schedule(dynamic, 1)
    for (int q = 0; q < n; q++) {
        int k = order[q];
        seg_run *r = &runs[k];
        r->cp = cp;
        r->k = k;
        r->fraction = fraction;
        rw_contact_sink mine = rw_state_spool_sink(r->states);
        if (pass->replay)
            r->rc = rw_dynamics_replay(cp->seg_dyn[k], cp->seg_rec[k], pass->max_shift, &mine, &r->replay);
        else
            r->rc = rw_safety_run(&cp->c->safety, info, cp->seg_dyn[k], &mine, seg_progress, r, &r->safety);
        if (r->rc < 0)
            snprintf(r->msg, sizeof r->msg, "%s", rw_error_message());
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    *wall_s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    *sim_s = 0;
    for (int k = 0; k < n && rc == 0; k++) {
        if (runs[k].rc < 0) {
            /* the error text lives in the worker's thread: raise it here */
            rc = runs[k].rc == RW_EINTERRUPT ? RW_ERROR(RW_EINTERRUPT, "%s", runs[k].msg)
                                             : RW_ERROR(runs[k].rc, "run segment %d (s = %.0f .. %.0f m): %s", k + 1,
                                                        cp->seg_bounds[k], cp->seg_bounds[k + 1], runs[k].msg);
            break;
        }
        if (pass->replay) {
            replay_log(&runs[k].replay, k + 1);
        } else {
            const rw_dyn_stats *ds = rw_dynamics_stats(cp->seg_dyn[k]);
            *sim_s += ds->sim_time;
            rw_safety_summary_merge(&cp->safety, &runs[k].safety);
            rw_log_debug("run segment %d (s = %.0f .. %.0f m): %.1f s simulated in %.1f s", k + 1, cp->seg_bounds[k],
                         cp->seg_bounds[k + 1], ds->sim_time, ds->wall_time);
        }
        rc = rw_state_spool_drain(runs[k].states, sink);
    }
    for (int k = 0; k < n; k++)
        rw_state_spool_free(runs[k].states);
    free(runs);
    free(fraction);
    return rc;
}

static void campaign_free(rw_campaign *cp)
{
    rw_eta_free(&cp->eta);
    for (int k = 0; k < cp->nseg; k++)
        rw_dynamics_free(cp->seg_dyn[k]);
    free(cp->seg_dyn);
    for (int d = 0; d < 2; d++) {
        rw_campaign_dir *dr = &cp->dir[d];
        for (int k = 0; k < cp->nseg && dr->seg_vert; k++)
            rw_vertical_free(dr->seg_vert[k]);
        for (int k = 0; k < cp->nseg && dr->seg_rec; k++)
            rw_dyn_record_free(dr->seg_rec[k]);
        free(dr->seg_rec);
        free(dr->seg_vert);
        free(dr->seg_bounds);
        free(dr->wheel_of);
        rw_line_free(dr->line);
        rw_vehicle_free(dr->veh);
    }
    free(cp->pos_wheel);
    for (size_t p = 0; p < cp->npairs; p++) {
        if (cp->table)
            rw_wrgeom_table_free(cp->table[p]);
        if (cp->geom)
            rw_wrgeom_free(cp->geom[p]);
    }
    free(cp->table);
    free(cp->geom);
    for (int w = 0; w < cp->nwheels; w++)
        if (cp->wheel)
            rw_profile_free(cp->wheel[w]);
    free(cp->wheel);
    rw_profile_free(cp->wheel_new);
    rw_profile_free(cp->rail_new);
    for (int s = 0; s < 2; s++)
        rw_profile_free(cp->rail[s]);
    for (int w = 0; w < cp->nwheels; w++)
        if (cp->acc)
            rw_wearacc_free(cp->acc[w]);
    free(cp->acc);
    free(cp->buf);
    free(cp->rail_run);
    rw_thermal_free(cp->thermal);
    rw_indices_acc_free(cp->iacc);
    free(cp->wheel_crack);
    free(cp->wheel_wear_cum);
    free(cp->rail_virtual);
    free(cp->rail_wear_cum);
    free(cp->hist);
    free(cp->work);
    free(cp->raw_ptrs);
    free(cp->steps);
    free(cp->rail_records);
}

/* The directions of running (campaign.operation): the way out with every wheel at
 * its own place; for a shuttle also the return trip, the vehicle turned, where the
 * wheel of pair n - 1 - k runs at pair k on its own side (line.h). */
static int setup_directions(rw_campaign *cp)
{
    const rw_case *c = cp->c;
    cp->ndir = c->campaign.operation == RW_OPERATION_SHUTTLE ? 2 : 1;
    if (cp->ndir > 1 && c->thermal.enabled)
        return RW_ERROR(RW_EINPUT, "campaign.operation: shuttle does not carry the tread temperature over the "
                                   "return trip (thermal.enabled must be false, or operation one_way)");
    cp->pos_wheel = calloc((size_t)cp->nwheels, sizeof *cp->pos_wheel);
    if (!cp->pos_wheel)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    for (int d = 0; d < cp->ndir; d++) {
        cp->dir[d].wheel_of = calloc((size_t)cp->nwheels, sizeof *cp->dir[d].wheel_of);
        if (!cp->dir[d].wheel_of)
            return RW_ERROR(RW_ENOMEM, "out of memory");
        for (int w = 0; w < cp->nwheels; w++) {
            int pair = w / 2, side = w % 2;
            cp->dir[d].wheel_of[w] = d == 0 ? w : 2 * ((int)cp->npairs - 1 - pair) + side;
        }
    }
    if (cp->ndir > 1) {
        RW_CHECK(rw_vehicle_new_turned(&cp->dir[1].veh, cp->dir[0].veh));
        int rc = rw_line_new_reversed(&cp->dir[1].line, cp->dir[0].line);
        if (rc < 0) {
            rw_error_prefix("campaign.operation shuttle: ");
            return rc;
        }
    }
    return 0;
}

static int campaign_setup(rw_campaign *cp, const rw_case *c, const rw_campaign_options *opt, const char *out_dir)
{
    static const rw_campaign_options defaults = RW_CAMPAIGN_OPTIONS_INIT;
    memset(cp, 0, sizeof *cp);
    cp->c = c;
    cp->opt = opt ? *opt : defaults;
    cp->out_dir = out_dir;
    RW_CHECK(rw_vehicle_new(&cp->dir[0].veh, &c->vehicle));
    RW_CHECK(rw_line_new(&cp->dir[0].line, &c->line));
    cp->veh = cp->dir[0].veh;
    cp->line = cp->dir[0].line;
    cp->line_length = rw_line_length(cp->line);
    if (c->dynamics.run_length > 0 && c->dynamics.run_length < cp->line_length)
        cp->line_length = c->dynamics.run_length; /* l_track of the rail divisor, 004 eq. 11 */
    cp->npairs = cp->veh->npairs;
    cp->nwheels = (int)(2 * cp->npairs);
    RW_CHECK(setup_directions(cp));

    RW_CHECK(load_body_profile(&cp->wheel_new, &c->wheel, RW_PROFILE_WHEEL));
    RW_CHECK(load_body_profile(&cp->rail_new, &c->rail, RW_PROFILE_RAIL));
    RW_CHECK(canonical_profile(&cp->wheel_new));
    RW_CHECK(canonical_profile(&cp->rail_new));
    cp->wheel = calloc((size_t)cp->nwheels, sizeof *cp->wheel);
    cp->geom = calloc(cp->npairs, sizeof *cp->geom);
    cp->table = calloc(cp->npairs, sizeof *cp->table);
    if (!cp->wheel || !cp->geom || !cp->table)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    for (int w = 0; w < cp->nwheels; w++)
        RW_CHECK(rw_profile_copy(&cp->wheel[w], cp->wheel_new));
    for (int s = 0; s < 2; s++)
        RW_CHECK(rw_profile_copy(&cp->rail[s], cp->rail_new));
    rw_refdims_compute(&cp->refdims_new, cp->wheel_new);

    cp->report_wheel = rw_vehicle_wheel_index(c->campaign.report_wheel, cp->nwheels);
    if (cp->report_wheel < 0)
        return RW_ERROR(RW_EINPUT, "campaign.report_wheel: '%s' is not a wheel of this vehicle "
                        "(leading_left, leading_right, pair2_left, ... up to pair%zu_right)",
                        c->campaign.report_wheel, cp->npairs);

    /* Accumulator grids cover the whole profiles (arc length from the flange back / gauge side). */
    rw_wearacc_options ao = c->damage;
    ao.nwheels = cp->nwheels;
    ao.wheel_s0 = 0.0;
    ao.wheel_s1 = rw_profile_length(cp->wheel_new) + 0.01;
    ao.rail_s0 = 0.0;
    ao.rail_s1 = rw_profile_length(cp->rail_new) + 0.01;
    cp->acc = calloc((size_t)cp->nwheels, sizeof *cp->acc);
    cp->buf = malloc(RW_STATE_BUFFER * sizeof *cp->buf);
    if (!cp->acc || !cp->buf)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    for (int w = 0; w < cp->nwheels; w++)
        RW_CHECK(rw_wearacc_new(&cp->acc[w], &ao, &c->wheel.material, &c->rail.material));
    cp->wgrid = rw_wearacc_wheel_grid(cp->acc[0]);
    cp->rgrid = rw_wearacc_rail_grid(cp->acc[0]);
    if (c->indices.enabled) {
        RW_CHECK(rw_indices_options_from_config(&cp->iopt, &c->indices));
        cp->iopt.E = c->wheel.material.youngs_modulus;
        cp->iopt.nu = c->wheel.material.poisson;
        RW_CHECK(rw_indices_acc_new(&cp->iacc, cp->nwheels, 0));
    }
    if (c->thermal.enabled)
        RW_CHECK(rw_thermal_new(&cp->thermal, &c->thermal, &c->wheel.material, &c->rail.material, cp->veh,
                                cp->line, cp->nwheels));
    cp->rail_run = calloc(2 * cp->rgrid.n, sizeof(double));
    if (!cp->rail_run)
        return RW_ERROR(RW_ENOMEM, "out of memory");

    size_t nw = (size_t)cp->nwheels;
    size_t maxsteps = (size_t)c->campaign.rail_steps * (size_t)c->campaign.wheel_steps;
    cp->wheel_crack = calloc(nw * cp->wgrid.n, sizeof(double));
    cp->wheel_wear_cum = calloc(nw * cp->wgrid.n, sizeof(double));
    cp->rail_virtual = calloc(2 * cp->rgrid.n, sizeof(double));
    cp->rail_wear_cum = calloc(2 * cp->rgrid.n, sizeof(double));
    cp->hist = calloc(nw * RW_HIST_N, sizeof(double));
    size_t nwork = cp->wgrid.n > cp->rgrid.n ? cp->wgrid.n : cp->rgrid.n;
    cp->work = calloc(4 * nwork, sizeof(double)); /* rail step: 2n averages + 2n scratch */
    cp->raw_ptrs = calloc(nw, sizeof *cp->raw_ptrs);
    cp->steps = calloc(maxsteps, sizeof *cp->steps);
    cp->rail_records = calloc((size_t)c->campaign.rail_steps, sizeof *cp->rail_records);
    if (!cp->wheel_crack || !cp->wheel_wear_cum || !cp->rail_virtual || !cp->rail_wear_cum || !cp->hist ||
        !cp->work || !cp->raw_ptrs || !cp->steps || !cp->rail_records)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    for (size_t i = 0; i < maxsteps; i++)
        cp->steps[i].wheels = NULL;

    rw_dyn_options dopt = RW_DYN_OPTIONS_INIT;
    dopt.sample_distance = c->campaign.sample_distance;
    dopt.sub_sample_distance = c->campaign.sub_sample_distance;
    dopt.sub_sample_creepage = c->campaign.sub_sample_creepage;
    dopt.creep_law = c->dynamics.creep_law;
    dopt.stepper = c->dynamics.stepper;
    dopt.h_max = c->dynamics.max_step;
    dopt.rtol = c->dynamics.rtol;
    dopt.atol = c->dynamics.atol;
    dopt.contact_lead = c->dynamics.contact_lead;
    if (c->dynamics.run_length > 0)
        dopt.s_end = cp->line_length;
    dopt.E = c->wheel.material.youngs_modulus;
    dopt.nu = c->wheel.material.poisson;
    cp->dopt = dopt;
    RW_CHECK(segment_bounds(cp));
    RW_CHECK(use_direction(cp, 0));
    return 0;
}

/* ---- one wheel step ------------------------------------------------------------------ */

/* One pass over the line in the running direction into the damage sinks. */
static int run_pass(rw_campaign *cp, const line_pass *pass, double *wall_s, double *sim_s)
{
    const rw_case *c = cp->c;
    for (int w = 0; w < cp->nwheels; w++)
        cp->pos_wheel[w] = cp->wheel[cp->dir[cp->cur].wheel_of[w]];
    rw_contact_sink inner = {campaign_push, cp}, sink = inner;
    if (cp->thermal) {
        /* tread temperature sets T, G and nu of every state before the damage sinks (001 §4.2) */
        rw_thermal_reset(cp->thermal);
        sink = rw_thermal_sink(cp->thermal, &inner);
    }
    rw_atomic_file states = {0};
    if (c->output.contact_states && !cp->replaying && cp->cur == 0)
        RW_CHECK(states_open(cp, &states));
    /* running safety (safety.h): every state checked for wheel climb, lost contact,
       lateral excursion beyond the geometry tables and NaN, before the sinks */
    rw_safety_run_info safety_info = {cp->line, cp->veh, (const rw_profile *const *)cp->pos_wheel, cp->nwheels,
                                      c->dynamics.y_range, c->campaign.sample_distance, cp->rail_step + 1,
                                      cp->wheel_step + 1};
    double seg_wall = 0, seg_sim = 0;
    int rc = 0;
    if (cp->nseg > 1) {
        rc = run_segments(cp, &safety_info, &sink, pass, &seg_wall, &seg_sim);
    } else if (cp->replaying) {
        rw_dyn_replay_stats rs;
        rc = rw_dynamics_replay(cp->dyn, cp->seg_rec[0], pass->max_shift, &sink, &rs);
        if (rc == 0)
            replay_log(&rs, 1);
    } else {
        rc = rw_safety_run(&c->safety, &safety_info, cp->dyn, &sink, dyn_progress, cp, &cp->safety);
    }
    if (rc == 0 && cp->thermal)
        rc = rw_thermal_flush(cp->thermal);
    if (rc == 0)
        rc = flush_states(cp);
    if (cp->states_fp) {
        cp->states_fp = NULL;
        int fin = rw_atomic_finish(&states, rc); /* rc when rc < 0 */
        if (rc == 0)
            RW_CHECK(fin);
    }
    if (rc < 0) {
        if (rc != RW_EINTERRUPT)
            rw_error_prefix("%s of wheel step %d, rail step %d%s: ", pass->replay ? "replay" : "dynamics",
                            cp->wheel_step + 1, cp->rail_step + 1, cp->cur ? " (return trip)" : "");
        return rc;
    }
    const rw_dyn_stats *ds = rw_dynamics_stats(cp->dyn);
    *wall_s += cp->nseg > 1 ? seg_wall : ds->wall_time;
    *sim_s += cp->nseg > 1 ? seg_sim : ds->sim_time;
    return 0;
}

/* The contact states of one wheel step's running into the damage sinks: one pass
 * over the line, or (shuttle) the return trip and then the way out, each weighted
 * 1/2 (wearacc.h operating cases), so that the sinks hold the wear per metre of
 * the round trip and the rails the wear per vehicle passage. */
/* How many states of the step the damage sinks solved on Kik-Piotrowski patches or
 * with the pressure cut. */
static void log_patches(const rw_campaign *cp)
{
    size_t n = 0, kp = 0, fb = 0, win = 0, re = 0, cut = 0;
    for (int w = 0; w < cp->nwheels; w++) {
        rw_wearacc_stats st;
        rw_wearacc_get_stats(cp->acc[w], &st);
        n += st.solved;
        kp += st.kp_patches;
        fb += st.kp_fallback;
        win += st.kp_window;
        re += st.kp_reused;
        cut += st.cut;
    }
    if (cut > 0)
        rw_log_info("contact: %zu of %zu loaded states with the pressure cut at the hardness", cut, n);
    if (kp + fb == 0)
        return;
    rw_log_info("contact: %zu of %zu loaded states on Kik-Piotrowski patches (%zu on an earlier state's gap), "
                "%zu on Hertz (no patch from the gap), %zu patches at the 40 mm window", kp, n, re, fb, win);
}

static int accumulate(rw_campaign *cp, rw_step_record *rec, double ambient, const line_pass *pass)
{
    for (int w = 0; w < cp->nwheels; w++) {
        rw_wearacc_reset(cp->acc[w]);
        rw_wearacc_set_ambient_temperature(cp->acc[w], ambient);
    }
    cp->nbuf = 0;
    cp->replaying = pass->replay;
    if (cp->iacc && !cp->replaying)
        rw_indices_acc_reset(cp->iacc);
    if (!cp->replaying)
        memset(cp->hist, 0, (size_t)cp->nwheels * RW_HIST_N * sizeof(double));
    double wall = 0, sim = 0;
    int rc = 0;
    for (int d = cp->ndir - 1; d >= 0 && rc == 0; d--) {
        cp->pass_done = cp->ndir - 1 - d;
        /* the geometry of this pass's profiles: a shuttle's trip makes fresh tables and
           integrators for its direction; one way, a replay refreshes the tables only */
        if (cp->ndir > 1)
            rc = use_direction(cp, d);
        else if (pass->replay)
            rc = refresh_tables(cp);
        /* a dynamics run of a step with wear sub-steps records its samples for the replays
           of this direction (use_direction makes fresh integrators) */
        for (int k = 0; k < cp->nseg && rc == 0 && !pass->replay; k++)
            if (cp->seg_rec[k]) {
                rw_dyn_record_clear(cp->seg_rec[k]);
                rw_dynamics_set_record(cp->seg_dyn[k], cp->seg_rec[k]);
            }
        /* one run over the whole line: every rail section is passed once (wearacc.h) */
        for (int w = 0; w < cp->nwheels && rc == 0; w++)
            rc = rw_wearacc_begin_case(cp->acc[w], 1.0 / cp->ndir, cp->line_length);
        if (rc == 0)
            rc = run_pass(cp, pass, &wall, &sim);
    }
    cp->pass_done = 0;
    cp->replaying = 0;
    if (rc < 0)
        return rc;
    log_patches(cp);
    if (pass->replay)
        return rc;
    rw_step_indices_init(&rec->indices);
    if (cp->iacc) {
        /* indices of the profiles this step ran on (001 §5), at the mileage it started */
        RW_CHECK(rw_indices_acc_finish(cp->iacc));
        rec->indices.mileage = cp->mileage_km;
        /* the continuation's bifurcation diagram of this step, with the run's plots */
        char bif[4096];
        rw_indices_options io = cp->iopt;
        if (cp->c->output.plots && io.nonlinear && io.method == RW_CRIT_METHOD_CONTINUATION) {
            char rel[64];
            snprintf(rel, sizeof rel, "plots/bifurcation_r%02d_w%02d.png", cp->rail_step + 1, cp->wheel_step + 1);
            RW_CHECK(rw_path_join(bif, sizeof bif, cp->out_dir, "plots"));
            RW_CHECK(rw_mkdir_p(bif));
            RW_CHECK(rw_path_join(bif, sizeof bif, cp->out_dir, rel));
            io.bifurcation_png = bif;
        }
        rc = rw_step_indices_compute(&rec->indices, cp->veh, cp->geom[0], (const rw_wrgeom_table *const *)cp->table,
                                     &io);
        if (rc == 0 && io.bifurcation_png)
            rc = rw_registry_add(io.bifurcation_png);
        if (rc < 0) {
            rw_error_prefix("performance indices of wheel step %d: ", cp->wheel_step + 1);
            return rc;
        }
        RW_CHECK(rw_step_indices_from_acc(&rec->indices, cp->iacc));
    }
    rec->dyn_wall_s = wall;
    rec->dyn_sim_s = sim;
    return 0;
}

/* The bin of a wheel grid's distribution (cumulative wear, crack length) with the
 * largest value: the first of equal maxima. */
static size_t deepest_bin(const double *v, size_t n)
{
    size_t imax = 0;
    for (size_t i = 1; i < n; i++)
        if (v[i] > v[imax])
            imax = i;
    return imax;
}

/* Remove the accumulated wear from the wheels, scaled so that the deepest smoothed
 * wheel wear is depth_target (002 eq. 28), or to km_target of running with
 * step_scaling fixed_mileage; cracks and the virtual rail wear follow the same
 * mileage. */
static int remove_wear(rw_campaign *cp, rw_step_record *rec, double depth_target, double km_target)
{
    const rw_case *c = cp->c;
    size_t n = cp->wgrid.n;
    int rc;
    double L = rw_wearacc_represented_length(cp->acc[0]);
    /* rail wear per passage: every wheel of the vehicle, in wheel order */
    memset(cp->rail_run, 0, 2 * cp->rgrid.n * sizeof(double));
    for (int w = 0; w < cp->nwheels; w++)
        for (int side = 0; side < 2; side++) {
            const double *rd = rw_wearacc_rail_depth(cp->acc[w], side);
            double *rr = cp->rail_run + (size_t)side * cp->rgrid.n;
            for (size_t i = 0; i < cp->rgrid.n; i++)
                rr[i] += rd[i];
        }

    /* one scale for all wheels: the deepest smoothed wheel wear = depth_target (002 eq. 28),
     * or the deepest of the wear averaged over the wheels (002 eq. 26) */
    const double **raws = cp->raw_ptrs;
    for (int w = 0; w < cp->nwheels; w++)
        raws[w] = rw_wearacc_wheel_depth(cp->acc[w], w);
    double scale = 0;
    rc = 0;
    if (c->campaign.step_scaling == RW_STEP_FIXED_MILEAGE) {
        scale = km_target * 1000.0 / L; /* km = L scale / 1000 below */
    } else if (c->campaign.step_scaling == RW_STEP_WHEEL_MEAN) {
        double *mean = cp->work + 2 * n;
        for (size_t i = 0; i < n; i++) {
            double sum = 0;
            for (int w = 0; w < cp->nwheels; w++)
                sum += raws[w][i];
            mean[i] = sum / cp->nwheels;
        }
        const double *one[1] = {mean};
        rc = rw_update_common_scale(&scale, one, 1, n, cp->wgrid.ds, depth_target, &c->update, cp->work);
    } else {
        rc = rw_update_common_scale(&scale, raws, (size_t)cp->nwheels, n, cp->wgrid.ds, depth_target, &c->update,
                                    cp->work);
    }
    if (rc < 0) {
        rw_error_prefix("wheel step %d of rail step %d produced no wheel wear (is any contact slipping?): ",
                        cp->wheel_step + 1, cp->rail_step + 1);
        return rc;
    }
    double km = L * scale / 1000.0;
    rec->km_step += km;

    /* wheels: scale, smooth, remove along the normal; cracks (004 eqs. 12-17) */
    double *depth = cp->work;
    double removed = 0;
    double *scratch = cp->work + n;
    double *net = cp->work + 2 * n;
    for (int w = 0; w < cp->nwheels; w++) {
        rw_update_step info;
        RW_CHECK(rw_update_apply(depth, &info, scratch, raws[w], n, cp->wgrid.ds, L, scale, &c->update));
        rw_profile *next = NULL;
        rc = rw_update_profile(&next, cp->wheel[w], &cp->wgrid, depth, &c->update);
        if (rc < 0) {
            char nm[32];
            rw_vehicle_wheel_name(nm, sizeof nm, w);
            rw_error_prefix("profile update of wheel %s, wheel step %d, rail step %d: ", nm, cp->wheel_step + 1,
                            cp->rail_step + 1);
            return rc;
        }
        RW_CHECK(canonical_profile(&next));
        rw_profile_free(cp->wheel[w]);
        cp->wheel[w] = next;
        double *cum = cp->wheel_wear_cum + (size_t)w * n;
        for (size_t i = 0; i < n; i++) {
            cum[i] += depth[i];
            removed = fmax(removed, depth[i]);
        }
        const double *cl = rw_wearacc_wheel_crack(cp->acc[w], w);
        if (cl)
            RW_CHECK(rw_rcf_step(cp->wheel_crack + (size_t)w * n, net, scratch, cl, depth, n, cp->wgrid.ds, scale,
                                 c->update.sigma, &c->wheel.material.rcf));
    }
    /* rail: wear per vehicle passage of this wheel state, weighted by the distance it ran */
    for (int side = 0; side < 2; side++) {
        const double *rd = cp->rail_run + (size_t)side * cp->rgrid.n;
        double *rv = cp->rail_virtual + (size_t)side * cp->rgrid.n;
        for (size_t i = 0; i < cp->rgrid.n; i++)
            rv[i] += km * rd[i];
    }
    cp->rail_virtual_weight += km;
    rec->removed_max += removed;
    if (rec->nsub < RW_MAX_SUBSTEPS) {
        const double *cum = cp->wheel_wear_cum + (size_t)cp->report_wheel * n;
        rec->sub_km[rec->nsub] = cp->mileage_km + rec->km_step;
        rec->sub_depth[rec->nsub++] = cum[deepest_bin(cum, n)];
    }
    return 0;
}

static int wheel_step(rw_campaign *cp, rw_step_record *rec)
{
    const rw_case *c = cp->c;
    const rw_temperature_schedule *ts = &c->temperature_schedule;
    double ambient = c->damage.ambient_temperature;
    if (ts->nat > 0) /* 000 §4: the mild-regime slope follows the month's temperature */
        ambient = rw_temperature_schedule_at(ts, ts->by == RW_TSCHED_MILEAGE ? cp->mileage_km
                                                                             : (double)(cp->wheel_step + 1), ambient);
    rec->ambient_temperature = ambient;
    /* wear sub-steps (campaign.wear_substeps): the step's wear comes off in nsub equal
     * parts; after each part the contacts of the recorded run are evaluated again on the
     * intermediate profiles, the flange-contact pairs moved laterally until their
     * lateral force is the run's again, so the wear distribution follows the profile as
     * it wears instead of staying the new profile's for the whole step */
    int nsub = c->campaign.wear_substeps > 1 ? c->campaign.wear_substeps : 1;
    double part = c->campaign.wheel_step_depth / nsub;
    double part_km = c->campaign.wheel_step_km / nsub;
    rec->km_step = 0;
    rec->nsub = 0;
    rec->removed_max = 0;
    for (int j = 0; j < nsub; j++) {
        line_pass pass = dynamics_pass;
        if (j > 0) {
            /* a flange worn by d along its normal (>= 29 deg) moves the pair by at most
               d / sin(29 deg) ~ 2.1 d: bound 3 d, d >= the deepest wear any wheel has lost
               in this step (removed_max; above j parts when the mean or a mileage sets it) */
            pass.replay = 1;
            pass.max_shift = 3.0 * rec->removed_max;
        }
        RW_CHECK(accumulate(cp, rec, ambient, &pass));
        RW_CHECK(remove_wear(cp, rec, part, part_km));
    }
    return 0;
}

/* ---- rail step ----------------------------------------------------------------------- */

static int rail_step(rw_campaign *cp, rw_rail_record *rr)
{
    const rw_case *c = cp->c;
    size_t n = cp->rgrid.n;
    if (!(cp->rail_virtual_weight > 0))
        return RW_ERROR(RW_EINTERNAL, "rail step without wheel steps");
    /* average of the virtual rail distributions, weighted by the distance each wheel
       state ran (004 Fig. 8) */
    double *avg = cp->work;       /* 2 n: left, right */
    double *depth = cp->work + 2 * n;
    double *scratch = cp->work + 3 * n;
    for (size_t i = 0; i < 2 * n; i++)
        avg[i] = cp->rail_virtual[i] / cp->rail_virtual_weight;
    const double *sides[2] = {avg, avg + n};
    double scale = 0; /* N_step, 004 eq. 15 */
    int rc = rw_update_common_scale(&scale, sides, 2, n, cp->rgrid.ds, c->campaign.rail_step_depth, &c->update,
                                    scratch);
    if (rc < 0) {
        rw_error_prefix("rail step %d: ", cp->rail_step + 1);
        return rc;
    }
    rr->passes = scale;
    rr->max_wear_mm = 0;
    for (int side = 0; side < 2; side++) {
        rw_update_step info;
        RW_CHECK(rw_update_apply(depth, &info, scratch, sides[side], n, cp->rgrid.ds, 1.0, scale, &c->update));
        double *cum = cp->rail_wear_cum + (size_t)side * n;
        double m = 0;
        for (size_t i = 0; i < n; i++) {
            cum[i] += depth[i];
            if (cum[i] > m)
                m = cum[i];
        }
        if (m * 1e3 > rr->max_wear_mm)
            rr->max_wear_mm = m * 1e3;
        if (c->campaign.update_rail) {
            rw_profile *next = NULL;
            rc = rw_update_profile(&next, cp->rail[side], &cp->rgrid, depth, &c->update);
            if (rc < 0) {
                rw_error_prefix("profile update of the %s rail, rail step %d: ", side ? "right" : "left",
                                cp->rail_step + 1);
                return rc;
            }
            RW_CHECK(canonical_profile(&next));
            rw_profile_free(cp->rail[side]);
            cp->rail[side] = next;
        }
    }
    memset(cp->rail_virtual, 0, 2 * n * sizeof(double));
    cp->rail_virtual_weight = 0;
    return 0;
}

/* ---- bookkeeping of a step ---------------------------------------------------------- */

static int record_wheels(rw_campaign *cp, rw_step_record *rec)
{
    size_t n = cp->wgrid.n;
    rec->nwheels = cp->nwheels;
    rec->wheels = calloc((size_t)cp->nwheels, sizeof *rec->wheels);
    if (!rec->wheels)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    rec->max_wear_mm = 0;
    for (int w = 0; w < cp->nwheels; w++) {
        rw_wheel_record *wr = &rec->wheels[w];
        rw_refdims_compute(&wr->dims, cp->wheel[w]);
        const double *cum = cp->wheel_wear_cum + (size_t)w * n;
        const double *crack = cp->wheel_crack + (size_t)w * n;
        size_t imax = deepest_bin(cum, n), cmax = deepest_bin(crack, n);
        wr->max_wear_mm = cum[imax] * 1e3;
        wr->max_wear_s = cp->wgrid.s0 + ((double)imax + 0.5) * cp->wgrid.ds;
        wr->max_crack_mm = crack[cmax] * 1e3;
        double sc = cp->wgrid.s0 + ((double)cmax + 0.5) * cp->wgrid.ds;
        wr->crack_zone = wr->max_crack_mm > 0
                             ? rw_refdims_wheel_zone(cp->wheel_new, cp->refdims_new.vertex_y, sc)
                             : -1;
        wr->wear_zone = rw_refdims_wheel_zone(cp->wheel_new, cp->refdims_new.vertex_y, wr->max_wear_s);
        if (wr->max_wear_mm > rec->max_wear_mm)
            rec->max_wear_mm = wr->max_wear_mm;
    }
    return 0;
}

static void reset_wheels_for_rail_step(rw_campaign *cp)
{
    size_t n = cp->wgrid.n * (size_t)cp->nwheels;
    memset(cp->wheel_crack, 0, n * sizeof(double));
    memset(cp->wheel_wear_cum, 0, n * sizeof(double));
}

static int reset_wheel_profiles(rw_campaign *cp)
{
    for (int w = 0; w < cp->nwheels; w++) {
        rw_profile_free(cp->wheel[w]);
        cp->wheel[w] = NULL;
        RW_CHECK(rw_profile_copy(&cp->wheel[w], cp->wheel_new));
    }
    return 0;
}

/* Does the wheel step just run end its rail step?  After wheel_steps steps, or with
 * campaign.until_mileage once the mileage reaches it (a warning when the cap ends the
 * rail step first). */
static int wheel_steps_end(rw_campaign *cp)
{
    const rw_case_campaign *cc = &cp->c->campaign;
    int capped = cp->wheel_step == cc->wheel_steps - 1;
    if (!(cc->until_mileage > 0))
        return capped;
    if (cp->mileage_km >= cc->until_mileage)
        return 1;
    if (capped) {
        cp->until_reached = 0;
        rw_log_warn("rail step %d ended by its cap of %d wheel steps (campaign.wheel_steps) at %.0f km, short of "
                    "campaign.until_mileage %.0f km: raise wheel_steps or %s to run further",
                    cp->rail_step + 1, cc->wheel_steps, cp->mileage_km, cc->until_mileage,
                    cc->step_scaling == RW_STEP_FIXED_MILEAGE ? "wheel_step_km" : "wheel_step_depth");
    }
    return capped;
}

/* summary.json, report.md and the figures, from the step records and the files the
 * run wrote (so that a resumed run reports every step). */
static int write_final(rw_campaign *cp)
{
    rw_campaign_results res;
    int rc = rw_campaign_results_load(&res, cp);
    if (rc == 0)
        rc = rw_campaign_summary_write(cp, &res);
    if (rc == 0)
        rc = rw_campaign_report_write(cp, &res);
    if (rc == 0 && cp->c->output.plots)
        rc = rw_campaign_plots_write(cp, &res);
    rw_campaign_results_free(&res);
    return rc;
}

int rw_campaign_run(const rw_case *c, const rw_campaign_options *opt, const char *out_dir)
{
    rw_campaign cp;
    int rc = campaign_setup(&cp, c, opt, out_dir);
    if (rc < 0)
        goto cleanup;
    double t0 = rw_wall_time();
    int R = c->campaign.rail_steps, W = c->campaign.wheel_steps;
    int start_r = 0, start_w = 0;
    if (cp.opt.resume) {
        rc = rw_checkpoint_load(&cp, &start_r, &start_w);
        if (rc < 0)
            goto cleanup;
        RW_TRY(refresh_geometry(&cp));
    }
    RW_TRY(rw_campaign_io_write_initial(&cp));
    cp.until_reached = 1;
    rw_progress_begin_unit(&cp.progress, "campaign", (double)(R * W), "runs");
    cp.runs_done = (double)(start_r * W + start_w);
    RW_TRY(rw_eta_init(&cp.eta, R, W));
    for (int r = 0; r < start_r; r++)
        rw_eta_skip(&cp.eta, r, W);
    rw_eta_skip(&cp.eta, start_r, start_w);
    for (cp.rail_step = start_r; cp.rail_step < R; cp.rail_step++) {
        if (cp.rail_step != start_r || start_w == 0) {
            RW_TRY(reset_wheel_profiles(&cp));
            reset_wheels_for_rail_step(&cp);
            cp.mileage_km = 0;
            RW_TRY(refresh_geometry(&cp));
        }
        int w0 = (cp.rail_step == start_r) ? start_w : 0;
        cp.last_wheel_step = 0;
        for (cp.wheel_step = w0; cp.wheel_step < W && !cp.last_wheel_step; cp.wheel_step++) {
            rw_step_record *rec = &cp.steps[cp.nsteps];
            rec->rail_step = cp.rail_step + 1;
            rec->wheel_step = cp.wheel_step + 1;
            cp.step_t0 = rw_progress_now();
            RW_TRY(wheel_step(&cp, rec));
            cp.mileage_km += rec->km_step;
            rec->mileage_km = cp.mileage_km;
            rec->rail_passes_before = cp.rail_passes;
            RW_TRY(record_wheels(&cp, rec));
            cp.nsteps++;
            cp.runs_done += 1.0;
            int last_wheel = wheel_steps_end(&cp);
            cp.last_wheel_step = last_wheel;
            if (last_wheel) {
                cp.runs_done += (double)(W - 1 - cp.wheel_step); /* the steps until_mileage left out */
                rw_eta_skip(&cp.eta, cp.rail_step, W - 1 - cp.wheel_step);
                rw_rail_record *rr = &cp.rail_records[cp.rail_step];
                rr->rail_step = cp.rail_step + 1;
                RW_TRY(rail_step(&cp, rr));
                cp.rail_passes += rr->passes;
                rr->passes_total = cp.rail_passes;
                cp.nrail = cp.rail_step + 1;
            }
            RW_TRY(rw_campaign_io_write_step(&cp, rec));
            RW_TRY(rw_checkpoint_save(&cp, last_wheel ? cp.rail_step + 1 : cp.rail_step,
                                               last_wheel ? 0 : cp.wheel_step + 1));
            /* the outputs of the step are on disk before the new geometry is built (a
               shuttle builds it for each trip when the next step runs) */
            if (cp.ndir == 1)
                RW_TRY(refresh_geometry(&cp));
            rw_eta_step_done(&cp.eta, cp.rail_step, cp.wheel_step, rw_progress_now() - cp.step_t0);
            rw_log_info("rail step %d/%d, wheel step %d/%d: %.0f km (step %.0f km), max wheel wear %.2f mm, "
                        "%s Hb %.2f Lbe %.2f Qr %.2f mm, dynamics %.1f s",
                        rec->rail_step, R, rec->wheel_step, W, rec->mileage_km, rec->km_step, rec->max_wear_mm,
                        c->campaign.report_wheel, rec->wheels[cp.report_wheel].dims.Hb * 1e3,
                        rec->wheels[cp.report_wheel].dims.Lbe * 1e3, rec->wheels[cp.report_wheel].dims.Qr * 1e3,
                        rec->dyn_wall_s);
        }
        if (cp.rail_step < R - 1) {
            /* the next rail step starts with new wheels on the updated rails */
            start_w = 0;
        }
    }
    rw_progress_end(&cp.progress);
    cp.wall_s = rw_wall_time() - t0;
    RW_TRY(write_final(&cp));
cleanup:
    if (rc < 0)
        rw_progress_end(&cp.progress);
    for (size_t i = 0; i < cp.nsteps; i++)
        free(cp.steps[i].wheels);
    campaign_free(&cp);
    return rc;
}
