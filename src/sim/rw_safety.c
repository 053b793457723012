/* railwear — running-safety checks on the contact states of a run (safety.h). */
#include "railwear/safety.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/indices.h"
#include "railwear/log.h"
#include "railwear/vehicle.h"

/* ---- schema ------------------------------------------------------------------------ */

const char *const rw_safety_check_names[RW_SAFETY_NCHECKS] = {"derailment", "contact_loss", "excursion",
                                                              "nonfinite"};
const char *const rw_safety_action_names[] = {"off", "warn", "fault", NULL};

#define DO(f) offsetof(rw_safety_derailment, f)
static const rw_cfg_key derail_keys[] = {
    {.name = "action", .type = RW_CFG_ENUM, .def = "warn", .enum_names = rw_safety_action_names,
     .offset = DO(action), .help = "Y/Q above the Nadal limit over the window: off | warn (log, report) | fault (exit 3)"},
    {.name = "window", .type = RW_CFG_DOUBLE, .unit = "m", .def = "2", .min = 0.01, .max = 1000,
     .offset = DO(window), .help = "running distance over which Y/Q must stay above the limit (EN 14363: 2 m)"},
    {.name = "margin", .type = RW_CFG_DOUBLE, .def = "1", .min = 0.05, .max = 10, .offset = DO(margin),
     .help = "factor on the Nadal limit (< 1: stricter)"},
    {.name = "flange_angle", .type = RW_CFG_DOUBLE, .unit = "deg", .scale = M_PI / 180.0, .def = "0", .min = 0,
     .max = 89, .offset = DO(flange_angle),
     .help = "flange angle of the Nadal limit (0: steepest front flank of each wheel's current profile)"},
    {.name = "mu", .type = RW_CFG_DOUBLE, .def = "0", .min = 0, .max = 1, .offset = DO(mu),
     .help = "friction of the Nadal limit (0: the line's flange friction at the wheel)"},
    {.name = "q_min", .type = RW_CFG_DOUBLE, .unit = "kN", .scale = 1e3, .def = "1", .min = 0, .max = 1000,
     .offset = DO(q_min), .help = "samples with a vertical wheel force Q below this are not rated"},
};
static const rw_cfg_schema derail_schema = RW_CFG_SCHEMA("safety_derailment", rw_safety_derailment,
                                                         derail_keys, NULL);

#define LO(f) offsetof(rw_safety_contact_loss, f)
static const rw_cfg_key loss_keys[] = {
    {.name = "action", .type = RW_CFG_ENUM, .def = "fault", .enum_names = rw_safety_action_names,
     .offset = LO(action), .help = "a wheel without normal load over the distance: off | warn | fault"},
    {.name = "distance", .type = RW_CFG_DOUBLE, .unit = "m", .def = "2", .min = 0, .max = 1000,
     .offset = LO(distance), .help = "running distance without a loaded contact point"},
};
static const rw_cfg_schema loss_schema = RW_CFG_SCHEMA("safety_contact_loss", rw_safety_contact_loss,
                                                       loss_keys, NULL);

#define EO(f) offsetof(rw_safety_excursion, f)
static const rw_cfg_key exc_keys[] = {
    {.name = "action", .type = RW_CFG_ENUM, .def = "fault", .enum_names = rw_safety_action_names,
     .offset = EO(action), .help = "a wheelset beyond the contact-geometry table (dynamics.y_range): off | warn | fault"},
    {.name = "distance", .type = RW_CFG_DOUBLE, .unit = "m", .def = "0", .min = 0, .max = 1000,
     .offset = EO(distance), .help = "running distance beyond the table (0: one sample)"},
    {.name = "margin", .type = RW_CFG_DOUBLE, .def = "1", .min = 0.05, .max = 10, .offset = EO(margin),
     .help = "factor on dynamics.y_range"},
};
static const rw_cfg_schema exc_schema = RW_CFG_SCHEMA("safety_excursion", rw_safety_excursion,
                                                      exc_keys, NULL);

static int nonfinite_validate(void *obj, const char *where)
{
    const rw_safety_nonfinite *n = obj;
    if (n->action == RW_SAFETY_WARN)
        return RW_ERROR(RW_EINPUT, "%s.action: 'warn' is not allowed here (a state with NaN or Inf cannot "
                        "be used); allowed: off, fault", where);
    return 0;
}

static const rw_cfg_key nonfinite_keys[] = {
    {.name = "action", .type = RW_CFG_ENUM, .def = "fault", .enum_names = rw_safety_action_names,
     .offset = offsetof(rw_safety_nonfinite, action),
     .help = "NaN or Inf in a contact state: off | fault (warn is refused)"},
};
static const rw_cfg_schema nonfinite_schema = RW_CFG_SCHEMA("safety_nonfinite", rw_safety_nonfinite,
                                                            nonfinite_keys, nonfinite_validate);

#define SO(f) offsetof(rw_safety_params, f)
static const rw_cfg_key safety_keys[] = {
    {.name = "enabled", .type = RW_CFG_BOOL, .def = "true", .offset = SO(enabled),
     .help = "check every contact state of the dynamics (false: no check at all)"},
    {.name = "derailment", .type = RW_CFG_SECTION, .sub = &derail_schema, .offset = SO(derailment),
     .help = "wheel climb: Y/Q against Nadal's limit over a running window"},
    {.name = "contact_loss", .type = RW_CFG_SECTION, .sub = &loss_schema, .offset = SO(contact_loss),
     .help = "a wheel without normal load"},
    {.name = "excursion", .type = RW_CFG_SECTION, .sub = &exc_schema, .offset = SO(excursion),
     .help = "lateral displacement beyond the contact-geometry table"},
    {.name = "nonfinite", .type = RW_CFG_SECTION, .sub = &nonfinite_schema, .offset = SO(nonfinite),
     .help = "NaN or Inf in a contact state"},
};
const rw_cfg_schema rw_safety_schema = RW_CFG_SCHEMA("safety", rw_safety_params, safety_keys, NULL);

void rw_safety_params_default(rw_safety_params *out)
{
    if (rw_cfg_defaults(&rw_safety_schema, out) < 0) {
        /* constant defaults: only allocation can fail; fall back to the same values */
        memset(out, 0, sizeof *out);
        out->enabled = 1;
        out->derailment = (rw_safety_derailment){RW_SAFETY_WARN, 2.0, 1.0, 0.0, 0.0, 1e3};
        out->contact_loss = (rw_safety_contact_loss){RW_SAFETY_FAULT, 2.0};
        out->excursion = (rw_safety_excursion){RW_SAFETY_FAULT, 0.0, 1.0};
        out->nonfinite.action = RW_SAFETY_FAULT;
    }
}

/* ---- checker ------------------------------------------------------------------------ */

static void section_text(char *out, size_t n, const rw_safety_event *e);

/* A stretch of the line where one check holds. */
typedef struct stretch {
    int open;
    int triggered;       /* reached its length: fault raised or warning to count */
    double severity;     /* of the worst sample */
    rw_safety_event ev;
} stretch;

/* Warnings of one check and wheel over the run. */
typedef struct warn_acc {
    size_t n;
    double length;
    int has;
    double severity;
    rw_safety_event worst;
} warn_acc;

typedef struct wheel_rt {
    double x;            /* m, position of the wheel pair on the vehicle */
    double flange_angle; /* rad, NaN: the sample's largest contact angle */
    int loaded;          /* a state with N > 0 in the current sample */
    double Y, Q, dmax, mu_dmax;
    stretch yq, noload, lateral; /* lateral: used on the left wheel of each pair */
    warn_acc warn[RW_SAFETY_NCHECKS];
} wheel_rt;

struct rw_safety {
    rw_safety_params p;
    rw_safety_run_info info;
    int nw;
    wheel_rt *w;
    rw_contact_sink next;
    int open;            /* a sample is being received */
    double t, dist, ds;  /* of the current sample */
    double last_ds, last_sref;
    double lat_ds;       /* m since the previous sample interval (lateral checks; 0: first) */
    int have_sref;
    int faulted;         /* a check raised the current error */
};

static int threshold_reached(double length, double thr)
{
    return length >= thr * (1.0 - 1e-9) - 1e-12;
}

static void locate(const rw_safety *s, rw_safety_event *e, double pos)
{
    e->section = -1;
    e->section_type = 0;
    e->radius = 0;
    if (!s->info.line || !isfinite(pos))
        return;
    const rw_line_params *lp = rw_line_get_params(s->info.line);
    int k = rw_line_section_at(s->info.line, pos);
    if (k < 0 || (size_t)k >= lp->nsections)
        return;
    e->section = k;
    e->section_type = lp->sections[k].type;
    e->radius = lp->sections[k].radius;
}

static void event_init(const rw_safety *s, rw_safety_event *e, int check, int wheel)
{
    memset(e, 0, sizeof *e);
    e->check = check;
    e->wheel = wheel;
    e->point = -1;
    e->section = -1;
    e->flange_angle = e->mu = NAN;
    e->margin = 1.0;
    e->rail_step = s->info.rail_step;
    e->wheel_step = s->info.wheel_step;
}

/* One more sample of ds metres at position pos in the stretch; the worst sample
 * (largest severity) keeps its values. */
static int extend(const rw_safety *s, stretch *st, int check, int wheel, double pos, double ds, double value,
                  double limit, double severity)
{
    if (!st->open) {
        memset(st, 0, sizeof *st);
        st->open = 1;
        event_init(s, &st->ev, check, wheel);
        st->ev.s0 = pos - 0.5 * ds;
        st->severity = -INFINITY;
    }
    st->ev.length += ds;
    st->ev.s1 = pos + 0.5 * ds;
    if (severity > st->severity) {
        st->severity = severity;
        st->ev.wheel = wheel;
        st->ev.value = value;
        st->ev.limit = limit;
        st->ev.s_worst = pos;
        locate(s, &st->ev, pos);
        return 1;
    }
    return 0;
}

static int raise_fault(rw_safety *s, const rw_safety_event *e, const char *hint)
{
    char msg[640];
    s->faulted = 1;
    rw_safety_event_message(msg, sizeof msg, e);
    return RW_ERROR(RW_ENUMERIC, "%s%s", msg, hint);
}

static const char *fault_hint(int check)
{
    switch (check) {
    case RW_SAFETY_DERAILMENT: return " (safety.derailment.action: warn logs it and continues)";
    case RW_SAFETY_CONTACT_LOSS: return " (safety.contact_loss.action: warn logs it and continues)";
    case RW_SAFETY_EXCURSION: return " (a wider dynamics.y_range covers it)";
    default: return "";
    }
}

/* The stretch reached its length: a fault, or a warning counted when it closes. */
static int trigger(rw_safety *s, stretch *st, int action)
{
    if (st->triggered)
        return 0;
    st->triggered = 1;
    if (action == RW_SAFETY_FAULT)
        return raise_fault(s, &st->ev, fault_hint(st->ev.check));
    return 0;
}

static void close_stretch(rw_safety *s, stretch *st)
{
    if (st->open && st->triggered) {
        int w = st->ev.wheel >= 0 && st->ev.wheel < s->nw ? st->ev.wheel : 0;
        warn_acc *a = &s->w[w].warn[st->ev.check];
        a->n++;
        a->length += st->ev.length;
        if (!a->has || st->severity > a->severity) {
            a->has = 1;
            a->severity = st->severity;
            a->worst = st->ev;
        }
    }
    st->open = 0;
    st->triggered = 0;
}

int rw_safety_new(rw_safety **out, const rw_safety_params *p, const rw_safety_run_info *info)
{
    *out = NULL;
    if (!p || !info)
        return RW_ERROR(RW_EINPUT, "safety: parameters and run information needed");
    if (info->nwheels <= 0 || info->nwheels % 2)
        return RW_ERROR(RW_EINPUT, "safety: %d wheels (2 per wheel pair needed)", info->nwheels);
    if (!(p->derailment.window > 0) || !(p->derailment.margin > 0) || !(p->excursion.margin > 0) ||
        !(p->contact_loss.distance >= 0) || !(p->excursion.distance >= 0))
        return RW_ERROR(RW_EINPUT, "safety: window and margins must be > 0, distances >= 0");
    rw_safety *s = calloc(1, sizeof *s);
    if (!s)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    s->p = *p;
    s->info = *info;
    s->nw = info->nwheels;
    s->w = calloc((size_t)s->nw, sizeof *s->w);
    if (!s->w) {
        free(s);
        return RW_ERROR(RW_ENOMEM, "out of memory");
    }
    for (int w = 0; w < s->nw; w++) {
        wheel_rt *r = &s->w[w];
        size_t pair = (size_t)w / 2;
        r->x = (info->vehicle && pair < info->vehicle->npairs) ? info->vehicle->pairs[pair].x : 0.0;
        r->flange_angle = NAN;
        if (p->derailment.flange_angle > 0)
            r->flange_angle = p->derailment.flange_angle;
        else if (info->wheels && info->wheels[w])
            r->flange_angle = rw_safety_flange_angle(info->wheels[w]);
        if (p->enabled && p->derailment.action != RW_SAFETY_OFF && rw_log_enabled(RW_LOG_DEBUG)) {
            char nm[32];
            rw_vehicle_wheel_name(nm, sizeof nm, w);
            rw_log_debug("safety: wheel %s, flange angle of the Nadal limit %.1f deg", nm,
                         r->flange_angle * 180.0 / M_PI);
        }
    }
    *out = s;
    return 0;
}

void rw_safety_free(rw_safety *s)
{
    if (!s)
        return;
    free(s->w);
    free(s);
}

rw_contact_sink rw_safety_sink(rw_safety *s, const rw_contact_sink *next)
{
    return rw_contact_sink_chain(&s->next, next, rw_safety_push, s);
}

/* Rate the current sample: Y/Q against the limit, wheels without load. */
static int rate_sample(rw_safety *s)
{
    if (!s->open)
        return 0;
    s->open = 0;
    s->last_ds = s->ds;
    if (!s->p.enabled)
        return 0;
    const rw_safety_derailment *dp = &s->p.derailment;
    for (int w = 0; w < s->nw; w++) {
        wheel_rt *r = &s->w[w];
        double pos = s->dist + r->x;
        if (r->loaded) {
            close_stretch(s, &r->noload);
            if (dp->action == RW_SAFETY_OFF)
                continue;
            int over = 0;
            if (r->Q >= dp->q_min && r->Q > 0) {
                double yq = r->Y / r->Q;
                double angle = isfinite(r->flange_angle) ? r->flange_angle : r->dmax;
                double mu = dp->mu > 0 ? dp->mu
                            : s->info.line ? rw_line_friction(s->info.line, pos, RW_LINE_FLANGE)
                                           : r->mu_dmax;
                double nadal = rw_indices_nadal(angle, mu);
                double lim = dp->margin * nadal;
                if (nadal > 0 && isfinite(yq) && yq > lim) {
                    over = 1;
                    if (extend(s, &r->yq, RW_SAFETY_DERAILMENT, w, pos, s->ds, yq, lim, yq / lim)) {
                        r->yq.ev.flange_angle = angle;
                        r->yq.ev.mu = mu;
                        r->yq.ev.margin = dp->margin;
                    }
                    if (threshold_reached(r->yq.ev.length, dp->window))
                        RW_CHECK(trigger(s, &r->yq, dp->action));
                }
            }
            if (!over)
                close_stretch(s, &r->yq);
        } else {
            close_stretch(s, &r->yq);
            if (s->p.contact_loss.action == RW_SAFETY_OFF)
                continue;
            extend(s, &r->noload, RW_SAFETY_CONTACT_LOSS, w, pos, s->ds, 0.0, 0.0, 0.0);
            r->noload.ev.value = r->noload.ev.length;
            r->noload.ev.limit = s->p.contact_loss.distance;
            r->noload.severity = r->noload.ev.length;
            if (threshold_reached(r->noload.ev.length, s->p.contact_loss.distance))
                RW_CHECK(trigger(s, &r->noload, s->p.contact_loss.action));
        }
    }
    return 0;
}

/* Numbers of a contact state checked for NaN / Inf. */
typedef struct field_def {
    const char *name;
    size_t offset;
} field_def;
#define CF(f) {#f, offsetof(rw_contact_state, f)}
static const field_def state_fields[] = {
    CF(t),  CF(distance), CF(ds), CF(y_wheel), CF(y_rail), CF(s_wheel), CF(s_rail), CF(contact_angle),
    CF(rolling_radius), CF(N), CF(a), CF(b), CF(penetration), CF(V), CF(xi), CF(eta), CF(phi), CF(mu),
    CF(Fx), CF(Fy), CF(Mz), CF(G), CF(nu), CF(temperature),
};

static int check_finite(rw_safety *s, const rw_contact_state *st)
{
    const char *base = (const char *)st;
    for (size_t i = 0; i < sizeof state_fields / sizeof state_fields[0]; i++) {
        double v;
        memcpy(&v, base + state_fields[i].offset, sizeof v);
        if (isfinite(v))
            continue;
        rw_safety_event e;
        event_init(s, &e, RW_SAFETY_NONFINITE, st->wheel);
        e.point = st->point;
        e.value = v;
        snprintf(e.field, sizeof e.field, "%s", state_fields[i].name);
        double pos = st->distance + s->w[st->wheel].x;
        e.s0 = e.s1 = e.s_worst = pos;
        e.length = st->ds;
        locate(s, &e, pos);
        return raise_fault(s, &e, "");
    }
    return 0;
}

int rw_safety_push(void *ctx, const rw_contact_state *st)
{
    rw_safety *s = ctx;
    if (st->wheel < 0 || st->wheel >= s->nw)
        return RW_ERROR(RW_EINTERNAL, "safety: contact state of wheel %d, the vehicle has %d", st->wheel, s->nw);
    if (s->p.enabled) {
        if (s->p.nonfinite.action == RW_SAFETY_FAULT)
            RW_CHECK(check_finite(s, st));
        if (s->open && (st->t != s->t || st->distance != s->dist))
            RW_CHECK(rate_sample(s));
        if (!s->open) {
            s->open = 1;
            s->t = st->t;
            s->dist = st->distance;
            s->ds = st->ds;
            for (int w = 0; w < s->nw; w++) {
                wheel_rt *r = &s->w[w];
                r->loaded = 0;
                r->Y = r->Q = 0.0;
                r->dmax = -INFINITY;
                r->mu_dmax = 0.0;
            }
        }
        if (st->N > 0) {
            wheel_rt *r = &s->w[st->wheel];
            double sd = sin(st->contact_angle), cd = cos(st->contact_angle);
            r->loaded = 1;
            r->Y += st->N * sd - st->Fy * cd; /* as rw_indices_acc (indices.h) */
            r->Q += st->N * cd + st->Fy * sd;
            if (st->contact_angle > r->dmax) {
                r->dmax = st->contact_angle;
                r->mu_dmax = st->mu;
            }
        }
    }
    return s->next.push ? s->next.push(s->next.ctx, st) : 0;
}

int rw_safety_end_sample(rw_safety *s, double s_ref)
{
    if (!s->p.enabled)
        return 0;
    if (!s->open) {
        /* no state at all in this sample: no wheel is loaded */
        double ds = s->info.sample_distance > 0 ? s->info.sample_distance
                    : s->last_ds > 0               ? s->last_ds
                    : s->have_sref                 ? s_ref - s->last_sref
                                                   : 0.0;
        s->open = 1;
        s->t = NAN;
        s->dist = s_ref;
        s->ds = ds > 0 ? ds : 0.0;
        for (int w = 0; w < s->nw; w++)
            s->w[w].loaded = 0;
    }
    /* the lateral checks run once per sample interval, whose states may be sub-samples */
    s->lat_ds = s->have_sref && s_ref > s->last_sref ? s_ref - s->last_sref : 0.0;
    s->last_sref = s_ref;
    s->have_sref = 1;
    return rate_sample(s);
}

int rw_safety_lateral(rw_safety *s, int pair, double s_ref, double y)
{
    const rw_safety_excursion *ep = &s->p.excursion;
    if (!s->p.enabled || ep->action == RW_SAFETY_OFF || !(s->info.y_range > 0))
        return 0;
    if (pair < 0 || 2 * pair + 1 >= s->nw)
        return RW_ERROR(RW_EINTERNAL, "safety: wheel pair %d, the vehicle has %d", pair, s->nw / 2);
    wheel_rt *left = &s->w[2 * pair];
    stretch *st = &left->lateral;
    double pos = s_ref + left->x;
    double lim = ep->margin * s->info.y_range;
    double ds = s->lat_ds > 0 ? s->lat_ds : s->last_ds > 0 ? s->last_ds : s->info.sample_distance;
    if (!isfinite(y) || fabs(y) > lim) {
        int wheel = y > 0 ? 2 * pair : 2 * pair + 1; /* y + left: the left wheel leads into its flange */
        double a = isfinite(y) ? fabs(y) : INFINITY;
        extend(s, st, RW_SAFETY_EXCURSION, wheel, pos, ds, isfinite(y) ? y : NAN, lim, a / lim);
        st->ev.margin = ep->margin;
        if (threshold_reached(st->ev.length, ep->distance))
            RW_CHECK(trigger(s, st, ep->action));
    } else {
        close_stretch(s, st);
    }
    return 0;
}

static void log_warnings(const rw_safety *s, int check)
{
    for (int w = 0; w < s->nw; w++) {
        const warn_acc *a = &s->w[w].warn[check];
        if (!a->n)
            continue;
        char msg[640];
        rw_safety_event_message(msg, sizeof msg, &a->worst);
        if (a->n > 1)
            rw_log_warn("%s (the worst of %zu stretches of this run, %.1f m in all)", msg, a->n, a->length);
        else
            rw_log_warn("%s", msg);
    }
}

/* How bad a warning stretch is: metres without load, else value / limit. */
static double event_severity(int check, const rw_safety_event *e)
{
    return check == RW_SAFETY_CONTACT_LOSS ? e->length : fabs(e->value) / e->limit;
}

int rw_safety_finish(rw_safety *s, rw_safety_summary *summary)
{
    if (!s->p.enabled)
        return 0;
    RW_CHECK(rate_sample(s));
    for (int w = 0; w < s->nw; w++) {
        close_stretch(s, &s->w[w].yq);
        close_stretch(s, &s->w[w].noload);
        close_stretch(s, &s->w[w].lateral);
    }
    for (int c = 0; c < RW_SAFETY_NCHECKS; c++)
        log_warnings(s, c);
    if (summary) {
        for (int c = 0; c < RW_SAFETY_NCHECKS; c++)
            for (int w = 0; w < s->nw; w++) {
                const warn_acc *a = &s->w[w].warn[c];
                if (!a->n)
                    continue;
                summary->events[c] += a->n;
                summary->length[c] += a->length;
                double sev_old = summary->has_worst[c] ? event_severity(c, &summary->worst[c]) : -INFINITY;
                if (a->severity > sev_old) {
                    summary->has_worst[c] = 1;
                    summary->worst[c] = a->worst;
                }
            }
    }
    return 0;
}

void rw_safety_summary_merge(rw_safety_summary *dst, const rw_safety_summary *src)
{
    for (int c = 0; c < RW_SAFETY_NCHECKS; c++) {
        dst->events[c] += src->events[c];
        dst->length[c] += src->length[c];
        if (src->has_worst[c] &&
            (!dst->has_worst[c] || event_severity(c, &src->worst[c]) > event_severity(c, &dst->worst[c]))) {
            dst->has_worst[c] = 1;
            dst->worst[c] = src->worst[c];
        }
    }
}

size_t rw_safety_warnings(const rw_safety *s, int check)
{
    size_t n = 0;
    if (!s || check < 0 || check >= RW_SAFETY_NCHECKS)
        return 0;
    for (int w = 0; w < s->nw; w++)
        n += s->w[w].warn[check].n;
    return n;
}

/* ---- the wrapped run ----------------------------------------------------------------- */

typedef struct run_ctx {
    rw_safety *s;
    rw_dynamics *dyn;
    const rw_vehicle *veh;
    size_t npairs;       /* checked for excursions (0: none) */
    rw_dyn_progress_fn progress;
    void *ctx;
    double last_s;       /* m, vehicle position of the last finished sample (NaN: none) */
} run_ctx;

static int run_progress(void *ctx, const rw_dyn_progress *p)
{
    run_ctx *r = ctx;
    r->last_s = p->s;
    RW_CHECK(rw_safety_end_sample(r->s, p->s));
    for (size_t k = 0; k < r->npairs; k++) {
        double q[4];
        RW_CHECK(rw_dynamics_body_state(r->dyn, (size_t)r->veh->pairs[k].body, q));
        RW_CHECK(rw_safety_lateral(r->s, (int)k, p->s, q[0]));
    }
    return r->progress ? r->progress(r->ctx, p) : 0;
}

int rw_safety_run(const rw_safety_params *p, const rw_safety_run_info *info, rw_dynamics *dyn,
                  const rw_contact_sink *next, rw_dyn_progress_fn progress, void *progress_ctx,
                  rw_safety_summary *summary)
{
    if (!p || !p->enabled)
        return rw_dynamics_run(dyn, next, progress, progress_ctx);
    rw_safety *s = NULL;
    RW_CHECK(rw_safety_new(&s, p, info));
    run_ctx r = {s, dyn, info->vehicle, 0, progress, progress_ctx, NAN};
    if (info->vehicle && p->excursion.action != RW_SAFETY_OFF && info->y_range > 0) {
        r.npairs = info->vehicle->npairs;
        if (r.npairs > (size_t)info->nwheels / 2)
            r.npairs = (size_t)info->nwheels / 2;
    }
    rw_contact_sink sink = rw_safety_sink(s, next);
    int rc = rw_dynamics_run(dyn, &sink, run_progress, &r);
    if (rc == RW_ENUMERIC && !s->faulted) {
        /* the dynamics' own failure (integrator, no contact, non-finite derivative): where */
        if (isfinite(r.last_s)) {
            rw_safety_event e;
            event_init(s, &e, RW_SAFETY_NONFINITE, 0);
            locate(s, &e, r.last_s);
            char sec[96];
            section_text(sec, sizeof sec, &e);
            rw_error_prefix("after the sample at s = %.1f m%s: ", r.last_s, sec);
        } else {
            rw_error_prefix("in the first sample of the run: ");
        }
    }
    if (rc == 0)
        rc = rw_safety_finish(s, summary);
    rw_safety_free(s);
    return rc;
}

/* ---- profiles ------------------------------------------------------------------------ */

double rw_safety_flange_angle(const rw_profile *wheel)
{
    size_t n = rw_profile_n(wheel);
    const double *y = rw_profile_y(wheel), *z = rw_profile_z(wheel);
    if (n < 2)
        return NAN;
    size_t iv = 0;
    for (size_t i = 1; i < n; i++)
        if (z[i] < z[iv])
            iv = i;
    double ymin, ymax;
    rw_profile_y_range(wheel, &ymin, &ymax);
    double y0 = y[iv], y1 = ymax < 0.0 ? ymax : 0.0;
    if (!(y1 > y0 + 1e-4))
        return NAN; /* the lowest point is not on the flange side of the reference point */
    const double dy = 0.05e-3;
    double best = 0.0;
    for (double yy = y0; yy <= y1; yy += dy) {
        double zz, slope;
        if (rw_profile_z_at_y(wheel, yy, &zz, &slope, NULL) < 0)
            continue;
        if (slope > best)
            best = slope;
    }
    return best > 0.0 ? atan(best) : NAN;
}

/* ---- messages ------------------------------------------------------------------------ */

/* " (section 17, curve R 60 m)" or "" */
static void section_text(char *out, size_t n, const rw_safety_event *e)
{
    out[0] = '\0';
    if (e->section < 0)
        return;
    if (e->section_type == RW_LINE_CURVE)
        snprintf(out, n, " (section %d, curve R %.0f m)", e->section + 1, e->radius);
    else
        snprintf(out, n, " (section %d, %s)", e->section + 1,
                 e->section_type == RW_LINE_TRANSITION ? "transition" : "straight");
}

static void where_text(char *out, size_t n, const rw_safety_event *e, int span)
{
    char sec[96], steps[64] = "", at[96];
    section_text(sec, sizeof sec, e);
    if (e->rail_step > 0 && e->wheel_step > 0)
        snprintf(steps, sizeof steps, ", rail step %d, wheel step %d", e->rail_step, e->wheel_step);
    if (!isfinite(e->s_worst))
        snprintf(at, sizeof at, "at an unknown position");
    else if (span)
        snprintf(at, sizeof at, "at s = %.1f to %.1f m", e->s0, e->s1);
    else
        snprintf(at, sizeof at, "at s = %.1f m", e->s_worst);
    snprintf(out, n, "%s%s%s", at, sec, steps);
}

void rw_safety_event_message(char *out, size_t n, const rw_safety_event *e)
{
    char nm[32], where[256];
    rw_vehicle_wheel_name(nm, sizeof nm, e->wheel);
    switch (e->check) {
    case RW_SAFETY_DERAILMENT: {
        where_text(where, sizeof where, e, 1);
        char lim[96];
        if (fabs(e->margin - 1.0) > 1e-12)
            snprintf(lim, sizeof lim, "%.2f x Nadal limit %.2f = %.2f", e->margin, e->limit / e->margin, e->limit);
        else
            snprintf(lim, sizeof lim, "Nadal limit %.2f", e->limit);
        snprintf(out, n, "derailment risk: wheel %s Y/Q %.2f > %s (flange angle %.1f deg, mu %.2f) over %.1f m %s",
                 nm, e->value, lim, e->flange_angle * 180.0 / M_PI, e->mu, e->length, where);
        break;
    }
    case RW_SAFETY_CONTACT_LOSS:
        where_text(where, sizeof where, e, 1);
        snprintf(out, n, "loss of contact: wheel %s has no normal load over %.1f m (limit %.1f m) %s", nm,
                 e->length, e->limit, where);
        break;
    case RW_SAFETY_EXCURSION: {
        where_text(where, sizeof where, e, 1);
        char lim[64];
        if (fabs(e->margin - 1.0) > 1e-12)
            snprintf(lim, sizeof lim, "%.2f x dynamics.y_range = %.1f mm", e->margin, e->limit * 1e3);
        else
            snprintf(lim, sizeof lim, "dynamics.y_range %.1f mm", e->limit * 1e3);
        if (isfinite(e->value))
            snprintf(out, n, "lateral excursion: the wheelset of wheel %s moved %.1f mm to the %s, beyond the "
                     "contact-geometry table (%s) over %.1f m %s", nm, fabs(e->value) * 1e3,
                     e->value > 0 ? "left" : "right", lim, e->length, where);
        else
            snprintf(out, n, "lateral excursion: the wheelset of wheel %s has a non-finite lateral position "
                     "(table %s) %s", nm, lim, where);
        break;
    }
    case RW_SAFETY_NONFINITE:
        where_text(where, sizeof where, e, 0);
        snprintf(out, n, "non-finite contact state: wheel %s, contact point %d: %s = %g %s", nm, e->point, e->field,
                 e->value, where);
        break;
    default:
        snprintf(out, n, "safety check %d", e->check);
    }
}

int rw_safety_summary_markdown(FILE *fp, const rw_safety_summary *sum)
{
    size_t total = 0;
    for (int c = 0; c < RW_SAFETY_NCHECKS; c++)
        total += sum->events[c];
    fprintf(fp, "\n## Running safety\n\n");
    if (!total) {
        fprintf(fp, "No safety check gave a warning.\n");
        return ferror(fp) ? RW_ERROR(RW_EIO, "safety summary: write failed") : 0;
    }
    fprintf(fp, "| check | stretches | length m | worst |\n|---|---|---|---|\n");
    for (int c = 0; c < RW_SAFETY_NCHECKS; c++) {
        if (!sum->events[c])
            continue;
        char msg[640] = "";
        if (sum->has_worst[c])
            rw_safety_event_message(msg, sizeof msg, &sum->worst[c]);
        fprintf(fp, "| %s | %zu | %.1f | %s |\n", rw_safety_check_names[c], sum->events[c], sum->length[c], msg);
    }
    return ferror(fp) ? RW_ERROR(RW_EIO, "safety summary: write failed") : 0;
}
