/* railwear — lateral/yaw vehicle dynamics on rigid track in track-following
 * coordinates, quasi-static vertical loads and wheel spin, GSL odeiv2.
 *
 * Why these DOF (docs/dynamics.md): wear depends on where the wheels touch
 * (lateral shift and yaw of each wheelset) and on the creepages, which come
 * from the lateral/yaw motion, the curvature and the rolling-radius
 * difference.  Vertical, roll and pitch modes are fast (10-100 Hz) and matter
 * for wear only through the wheel loads, which follow the track here (rigid
 * track, no irregularities) and are taken quasi-statically (static share plus
 * cant-deficiency load transfer).  Wheel spin relaxes on a time scale
 * I_w V / (f11 r^2) ~ 1e-4 s, far below anything wear sees: it is solved
 * algebraically (longitudinal creep forces balance the torque), which also
 * removes the stiffest eigenvalues.  What remains is 4 states per body. */
#include "railwear/dynamics.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <stdio.h>
#include <time.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include "railwear/config.h"
#include "railwear/error.h"
#include "railwear/hertz.h"
#include "railwear/kalker.h"
#include "railwear/roots.h"
#include "railwear/vec.h"

#define G_ACC 9.80665
#define MAXP RW_WRGEOM_MAX_POINTS

const char *const rw_dyn_creep_law_names[RW_DYN_CREEP_COUNT + 1] = {"linear", "she", "polach", "fastsim", NULL};
const char *const rw_dyn_stepper_names[RW_DYN_STEP_COUNT + 1] = {"msbdf", "rk4imp", "rk2imp", "bsimp", "rkf45",
                                                                 "rkck", "rk8pd", "rk4", NULL};

enum { LAW_LINEAR, LAW_SHE, LAW_TABLE };

typedef struct pair_rt {
    int body;
    double x, r0, b, load;
    int independent, clutch;
    double clutch_kappa;             /* clutch locked when |kappa| <= this */
    rw_dyn_geometry_fn fn;
    void *ctx;
    const rw_wrgeom_table *table;
    int lead_first_order;            /* the geometry has no yaw nodes: contact lead to first order */
    int has_tip[2];
    rw_dyn_flange_tip tip[2];
} pair_rt;

typedef struct elem_rt {
    int bi, bj;
    double x, y;
    double kx, ky, cx, cy, kxs, kys, krz, crz, bump_c, bump_k;
    int ux, uy;                      /* Maxwell stroke state index, -1: none */
} elem_rt;

typedef struct body_rt {
    double x, m, Iz;
} body_rt;

/* one evaluated contact point */
typedef struct cpoint {
    const rw_wrgeom_point *g;
    rw_wrgeom_point tip;             /* storage when the flange tip replaces the tread */
    double N, a, b, pen, mu;
    double xi0, c_eps, eta, phi, xi;
    double e;                        /* lateral arm from the wheelset centre */
    double lead;                     /* longitudinal position ahead of the wheel centre, m */
    double sd, cd;                   /* sine and cosine of the contact angle */
    double Fx, Fy, Mz;
    rw_kalker_cij C;
    rw_kalker_linear lin;            /* the linear forces' parts without xi, per spin solve */
    double f11;
    double dFx;                      /* d Fx / d xi at the last evaluation (linear, she) */
} cpoint;

typedef struct wheel_eval {
    int n;
    cpoint p[MAXP];
    double Q;
} wheel_eval;

typedef struct track_ctx {
    double t, s, V, Vd, Veff;
} track_ctx;

struct rw_dynamics {
    const rw_vehicle *veh;
    const rw_line *line;
    rw_dyn_options opt;
    rw_creep_params cpar;
    rw_fastsim_ws *ws;
    const rw_creep_law *law_tab;
    int law;
    rw_elastic el;
    size_t nb, np, ne, nstate;
    body_rt *bodies;
    pair_rt *pairs;
    elem_rt *elems;
    double *y0, *y, *ytmp, *f0, *f1;
    double *work;                    /* per wheel */
    rw_dyn_stats stats;
    int err;                         /* first error inside the RHS */
    int rail0;                       /* index of the rail-shift states, -1: rigid rails */
    /* Jacobian colouring: columns of one colour touch disjoint rows */
    int *colour;                     /* per column */
    int ncolour;
    int *rows_start, *rows;          /* CSR: rows affected by column j */
    double last_t;                   /* time of the state in y */
    /* dynamic wheel-load ratio (vertical.h), NULL: quasi-static loads */
    rw_dyn_load_ratio_fn ratio_fn;
    void *ratio_ctx;
    rw_irregularity *irr;       /* lateral irregularity, NULL: smooth rails */
    void (*ratio_free)(void *);
    int (*ratio_prepare)(void *);
    rw_dyn_record *record;           /* samples recorded for a replay, or NULL */
    /* flange-tip state of the contact evaluation: by the pair's position (0), or
       forced on with tip_feature (1) or off (2) for the parts of a split sample */
    int tip_mode;
    const rw_line_feature *tip_feature;
};

/* Samples of a run kept for rw_dynamics_replay (dynamics.h). */
struct rw_dyn_record {
    size_t nstate, np;               /* set by the first sample */
    size_t n, cap;
    double *t, *ds;                  /* per sample */
    double *y;                       /* n * nstate */
    double *fy;                      /* n * np: lateral wheel-rail force on each pair, N */
    unsigned char *flange;           /* n * np: a flange / check-lip point carried load */
};

/* contact angle above which a loaded point counts as flange (or check-lip) contact */
#define FLANGE_ANGLE 0.5

/* ---- options schema -------------------------------------------------------------------- */

int rw_dyn_check_sub_sample(double sub_sample_distance, const char *where)
{
    if (!(sub_sample_distance == 0 || sub_sample_distance >= RW_DYN_SUB_SAMPLE_MIN))
        return RW_ERROR(RW_EINPUT, "%s: sub_sample_distance %g m must be 0 (off) or at least %g m", where,
                        sub_sample_distance, RW_DYN_SUB_SAMPLE_MIN);
    return 0;
}

/* creep_law and stepper are hashed by name: the configuration hash of a case (run.json,
 * --resume) does not depend on the order of the names. */
static const rw_cfg_key config_keys[] = {
    {.name = "contact_lead", .type = RW_CFG_BOOL, .def = "true", .offset = offsetof(rw_dyn_config, contact_lead),
     .help = "the lateral creepage of a yawed wheel includes its contact lead (false: without it, for the "
             "wear-rate budget of docs/validation.md)"},
    {.name = "creep_law", .type = RW_CFG_ENUM, .enum_names = rw_dyn_creep_law_names, .def = "she",
     .flags = RW_CFG_HASH_NAME, .offset = offsetof(rw_dyn_config, creep_law),
     .help = "global creep-force law of the dynamics (creep.h)"},
    {.name = "stepper", .type = RW_CFG_ENUM, .enum_names = rw_dyn_stepper_names, .def = "msbdf",
     .flags = RW_CFG_HASH_NAME, .offset = offsetof(rw_dyn_config, stepper),
     .help = "GSL odeiv2 stepper (rk4: fixed steps of max_step)"},
    {.name = "max_step", .type = RW_CFG_DOUBLE, .unit = "ms", .scale = 1e-3, .min = 0.001, .max = 100, .def = "20",
     .offset = offsetof(rw_dyn_config, max_step), .help = "largest integration step"},
    {.name = "rtol", .type = RW_CFG_DOUBLE, .min = 1e-6, .max = 0.1, .def = "1e-3",
     .offset = offsetof(rw_dyn_config, rtol),
     .help = "relative error per integration step on every state (docs/performance.md, \"The integrator's "
             "tolerance\")"},
    {.name = "atol", .type = RW_CFG_DOUBLE, .min = 1e-10, .max = 1e-2, .def = "1e-5",
     .offset = offsetof(rw_dyn_config, atol),
     .help = "absolute error per integration step on every state (m, rad, m/s, rad/s alike)"},
    {.name = "y_range", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 1, .max = 40, .def = "14",
     .offset = offsetof(rw_dyn_config, y_range),
     .help = "contact-geometry tables cover lateral shifts -y_range..+y_range"},
    {.name = "y_step", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 0.005, .max = 1, .def = "0.1",
     .offset = offsetof(rw_dyn_config, y_step), .help = "contact-geometry table spacing"},
    {.name = "run_length", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 1e7, .def = "0",
     .offset = offsetof(rw_dyn_config, run_length),
     .help = "simulate only the first run_length metres of the line (0 = the whole line; short runs for tests)"},
    {.name = "segments", .type = RW_CFG_INT, .min = 1, .max = 64, .def = "1",
     .offset = offsetof(rw_dyn_config, segments),
     .help = "cut the run at the stations nearest to equal shares of the line into this many independent "
             "runs, each starting at rest centred on the track; they run in parallel on the threads "
             "(results depend on this number, not on the thread count)"},
};

const rw_cfg_schema rw_dyn_config_schema = RW_CFG_SCHEMA("dynamics", rw_dyn_config, config_keys, NULL);

/* ---- geometry sources ---------------------------------------------------------------- */

/* Lookup in a wrgeom table with every branch of the neighbouring nodes kept:
 * each branch is interpolated bilinearly in (y, yaw); where a branch is missing
 * at a node its separation is taken as FADE_SEP there, so a point appears and
 * disappears continuously and the Hertz split between the points makes the
 * tread -> flange transition smooth (two-point contact) instead of a jump. */
#define FADE_SEP 1e-3
#define MAXB (4 * RW_WRGEOM_MAX_POINTS)

typedef struct branch_acc {
    int id;
    double w;                      /* sum of weights of the nodes that have it */
    rw_wrgeom_point p;             /* weighted sum of the fields */
    double sep;                    /* weighted separation incl. fades */
} branch_acc;

static void acc_point(rw_wrgeom_point *a, const rw_wrgeom_point *q, double w)
{
    a->y_wheel += w * q->y_wheel;
    a->s_wheel += w * q->s_wheel;
    a->y_rail += w * q->y_rail;
    a->s_rail += w * q->s_rail;
    a->y_track += w * q->y_track;
    a->z_track += w * q->z_track;
    a->x += w * q->x;
    a->rolling_radius += w * q->rolling_radius;
    a->contact_angle += w * q->contact_angle;
    a->curv_wheel += w * q->curv_wheel;
    a->curv_rail += w * q->curv_rail;
}

static void locate(double v, double v0, double dv, size_t n, size_t *i, double *u)
{
    if (n < 2 || !(dv > 0)) {
        *i = 0;
        *u = 0;
        return;
    }
    double x = (v - v0) / dv;
    if (x <= 0) { *i = 0; *u = 0; return; }
    if (x >= (double)(n - 1)) { *i = n - 2; *u = 1; return; }
    *i = (size_t)x;
    *u = x - (double)*i;
}

static int table_lookup(void *ctx, double y, double yaw, rw_wrgeom_state *out)
{
    const rw_wrgeom_table *t = ctx;
    size_t ny = rw_wrgeom_table_ny(t), nw = rw_wrgeom_table_nyaw(t);
    if (ny < 2)
        return rw_wrgeom_table_lookup(t, y, yaw, out);
    const rw_wrgeom_state *n00 = rw_wrgeom_table_node(t, 0, 0);
    double y0 = n00->y, dy = rw_wrgeom_table_node(t, 1, 0)->y - y0;
    double w0 = n00->yaw, dw = nw > 1 ? rw_wrgeom_table_node(t, 0, 1)->yaw - w0 : 0;
    size_t i, j;
    double u, v;
    locate(y, y0, dy, ny, &i, &u);
    locate(yaw, w0, dw, nw, &j, &v);
    const rw_wrgeom_state *nd[4];
    double wt[4];
    int nn = 0;
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < (nw > 1 ? 2 : 1); b++) {
            double wgt = (a ? u : 1 - u) * (nw > 1 ? (b ? v : 1 - v) : 1.0);
            nd[nn] = rw_wrgeom_table_node(t, i + (size_t)a, j + (size_t)b);
            wt[nn++] = wgt;
        }
    memset(out, 0, sizeof *out);
    out->y = y;
    out->yaw = yaw;
    for (int k = 0; k < nn; k++) {
        out->roll += wt[k] * nd[k]->roll;
        out->z += wt[k] * nd[k]->z;
        out->lift += wt[k] * nd[k]->lift;
        out->droll_dy += wt[k] * nd[k]->droll_dy;
        out->dz_dy += wt[k] * nd[k]->dz_dy;
    }
    for (int sd = 0; sd < 2; sd++) {
        branch_acc br[MAXB];
        int nb = 0;
        for (int k = 0; k < nn; k++) {
            const rw_wrgeom_side *ss = &nd[k]->side[sd];
            for (int q = 0; q < ss->n; q++) {
                int id = ss->p[q].branch, f = -1;
                for (int c = 0; c < nb; c++)
                    if (br[c].id == id) { f = c; break; }
                if (f < 0) {
                    if (nb == MAXB)
                        continue;
                    f = nb++;
                    memset(&br[f], 0, sizeof br[f]);
                    br[f].id = id;
                }
                br[f].w += wt[k];
                acc_point(&br[f].p, &ss->p[q], wt[k]);
                br[f].sep += wt[k] * ss->p[q].separation;
            }
        }
        /* normalise; nodes without the branch count with separation FADE_SEP */
        rw_wrgeom_side *os = &out->side[sd];
        os->n = 0;
        for (int c = 0; c < nb; c++) {
            if (!(br[c].w > 1e-12))
                continue;
            rw_wrgeom_point P = br[c].p;
            double iw = 1.0 / br[c].w;
            P.y_wheel *= iw; P.s_wheel *= iw; P.y_rail *= iw; P.s_rail *= iw;
            P.y_track *= iw; P.z_track *= iw; P.x *= iw; P.rolling_radius *= iw;
            P.contact_angle *= iw; P.curv_wheel *= iw; P.curv_rail *= iw;
            P.separation = br[c].sep + (1.0 - br[c].w) * FADE_SEP;
            P.branch = br[c].id;
            if (P.separation >= FADE_SEP)
                continue;
            /* keep the RW_WRGEOM_MAX_POINTS smallest separations, sorted */
            int pos = os->n < RW_WRGEOM_MAX_POINTS ? os->n : RW_WRGEOM_MAX_POINTS - 1;
            if (os->n == RW_WRGEOM_MAX_POINTS && P.separation >= os->p[pos].separation)
                continue;
            while (pos > 0 && os->p[pos - 1].separation > P.separation) {
                os->p[pos] = os->p[pos - 1];
                pos--;
            }
            os->p[pos] = P;
            if (os->n < RW_WRGEOM_MAX_POINTS)
                os->n++;
        }
        if (os->n == 0)
            return -1;
        /* re-reference: the main point has separation 0 */
        double s0 = os->p[0].separation;
        for (int q = 0; q < os->n; q++)
            os->p[q].separation -= s0;
    }
    out->dr = out->side[0].p[0].rolling_radius - out->side[1].p[0].rolling_radius;
    out->dgamma = out->side[0].p[0].contact_angle - out->side[1].p[0].contact_angle;
    return 0;
}

int rw_dyn_cone_lookup(void *ctx, double y, double yaw, rw_wrgeom_state *out)
{
    const rw_dyn_cone *c = ctx;
    double d = atan(c->lambda);
    int clamped = 0;
    if (fabs(y) > 0.03) {             /* like a table: hold the end values */
        y = y > 0 ? 0.03 : -0.03;
        clamped = 1;
    }
    memset(out, 0, sizeof *out);
    out->y = y;
    out->yaw = yaw;
    out->roll = c->lambda * y / c->b;
    out->z = c->r0;
    out->droll_dy = c->lambda / c->b;
    out->dr = 2 * c->lambda * y;
    for (int k = 0; k < 2; k++) {
        double sg = k == 0 ? 1.0 : -1.0;
        rw_wrgeom_point *p = &out->side[k].p[0];
        out->side[k].n = 1;
        p->y_wheel = -sg * y;
        p->s_wheel = p->y_wheel;
        p->y_track = sg * c->b;
        p->rolling_radius = c->r0 + sg * c->lambda * y;
        p->contact_angle = d;
        p->curv_wheel = c->curv_wheel;
        p->curv_rail = c->curv_rail;
        p->branch = 0;
    }
    return clamped;
}

int rw_dyn_flange_tip_from_profile(rw_dyn_flange_tip *out, const rw_profile *wheel, double r0)
{
    if (!out || !wheel || !(r0 > 0))
        return RW_ERROR(RW_EINPUT, "flange tip: profile and r0 > 0 needed");
    double L = rw_profile_length(wheel), zmin = INFINITY, smin = 0;
    const int n = 4000;
    for (int i = 0; i <= n; i++) {
        double s = L * i / n, z;
        rw_profile_eval(wheel, s, NULL, &z, NULL, NULL, NULL);
        if (z < zmin) {
            zmin = z;
            smin = s;
        }
    }
    double y, z, k;
    rw_profile_eval(wheel, smin, &y, &z, NULL, NULL, &k);
    out->y_wheel = y;
    out->s_wheel = smin;
    out->radius = r0 - z;
    out->curv_wheel = k > 1.0 ? k : 1.0 / 0.015;   /* a sharp tip: at least R 15 mm */
    return 0;
}

/* ---- construction --------------------------------------------------------------------- */

void rw_dynamics_free(rw_dynamics *d)
{
    if (!d)
        return;
    rw_fastsim_ws_free(d->ws);
    free(d->bodies);
    free(d->pairs);
    free(d->elems);
    free(d->y0);
    free(d->y);
    free(d->ytmp);
    free(d->f0);
    free(d->f1);
    free(d->work);
    free(d->colour);
    free(d->rows_start);
    free(d->rows);
    if (d->ratio_free && d->ratio_ctx)
        d->ratio_free(d->ratio_ctx);
    rw_irregularity_free(d->irr);
    free(d);
}

/* Sparsity of the Jacobian from the model's structure: a state belongs to a
 * unit (a body, a damper stroke, the rail pair of a wheel pair); a unit's
 * derivatives depend only on the units it shares an element or a wheel pair
 * with.  Greedy colouring of the columns by disjoint row sets. */
static int build_colouring(rw_dynamics *d)
{
    size_t n = d->nstate, nu = d->nb + d->ne + d->np;
    int *unit = malloc(n * sizeof *unit);
    unsigned char *adj = calloc(nu * nu, 1);
    unsigned char *used = NULL;
    int rc = 0;
    d->colour = malloc(n * sizeof *d->colour);
    d->rows_start = malloc((n + 1) * sizeof *d->rows_start);
    if (!unit || !adj || !d->colour || !d->rows_start) {
        rc = RW_ERROR(RW_ENOMEM, "dynamics: Jacobian pattern");
        goto cleanup;
    }
    for (size_t i = 0; i < 4 * d->nb; i++)
        unit[i] = (int)(i / 4);
    for (size_t e = 0; e < d->ne; e++) {
        const elem_rt *r = &d->elems[e];
        int ue = (int)(d->nb + e);
        if (r->ux >= 0) unit[r->ux] = ue;
        if (r->uy >= 0) unit[r->uy] = ue;
        adj[r->bi * nu + r->bj] = adj[r->bj * nu + r->bi] = 1;
        adj[r->bi * nu + ue] = adj[ue * nu + r->bi] = 1;
        adj[r->bj * nu + ue] = adj[ue * nu + r->bj] = 1;
    }
    for (size_t k = 0; k < d->np; k++) {
        int ur = (int)(d->nb + d->ne + k), b = d->pairs[k].body;
        if (d->rail0 >= 0)
            unit[d->rail0 + 2 * k] = unit[d->rail0 + 2 * k + 1] = ur;
        adj[b * nu + ur] = adj[ur * nu + b] = 1;
    }
    for (size_t u = 0; u < nu; u++)
        adj[u * nu + u] = 1;
    size_t cnt = 0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            cnt += adj[unit[j] * nu + unit[i]];
    d->rows = malloc((cnt ? cnt : 1) * sizeof *d->rows);
    used = calloc(n * n, 1);    /* used[c * n + i]: row i taken by colour c */
    if (!d->rows || !used) {
        rc = RW_ERROR(RW_ENOMEM, "dynamics: Jacobian pattern");
        goto cleanup;
    }
    cnt = 0;
    for (size_t j = 0; j < n; j++) {
        d->rows_start[j] = (int)cnt;
        for (size_t i = 0; i < n; i++)
            if (adj[unit[j] * nu + unit[i]])
                d->rows[cnt++] = (int)i;
    }
    d->rows_start[n] = (int)cnt;
    d->ncolour = 0;
    for (size_t j = 0; j < n; j++) {
        int c = 0;
        for (;; c++) {
            int ok = 1;
            for (int q = d->rows_start[j]; q < d->rows_start[j + 1] && ok; q++)
                ok = !used[(size_t)c * n + (size_t)d->rows[q]];
            if (ok)
                break;
        }
        d->colour[j] = c;
        for (int q = d->rows_start[j]; q < d->rows_start[j + 1]; q++)
            used[(size_t)c * n + (size_t)d->rows[q]] = 1;
        if (c + 1 > d->ncolour)
            d->ncolour = c + 1;
    }
cleanup:
    free(unit);
    free(adj);
    free(used);
    return rc;
}

/* The creep law of the options: its kind, its table entry, a FASTSIM workspace. */
static int init_creep_law(rw_dynamics *d)
{
    rw_creep_params cp = RW_CREEP_PARAMS_INIT;
    d->cpar = d->opt.creep_params ? *d->opt.creep_params : cp;
    if (d->opt.creep_law == RW_DYN_CREEP_LINEAR) {
        d->law = LAW_LINEAR;
        return 0;
    }
    if (d->opt.creep_law == RW_DYN_CREEP_SHE) {
        d->law = LAW_SHE;
        return 0;
    }
    d->law = LAW_TABLE;
    d->law_tab = rw_creep_law_find(rw_dyn_creep_law_names[d->opt.creep_law]);
    if (!d->law_tab)
        return RW_ERROR(RW_EINPUT, "dynamics: creep law '%s' is not in creep.h",
                        rw_dyn_creep_law_names[d->opt.creep_law]);
    if (d->opt.creep_law == RW_DYN_CREEP_FASTSIM && !d->cpar.ws) {
        d->ws = rw_fastsim_ws_new(20, 20);
        if (!d->ws)
            return RW_ERROR(RW_ENOMEM, "dynamics: fastsim workspace");
        d->cpar.ws = d->ws;
    }
    return 0;
}

/* Bodies and wheel pairs from the vehicle; the pairs' geometry from tables. */
static void init_bodies(rw_dynamics *d, const rw_vehicle *veh, const rw_wrgeom_table *const *tables)
{
    for (size_t i = 0; i < d->nb; i++) {
        d->bodies[i].x = veh->p.bodies[i].x;
        d->bodies[i].m = veh->p.bodies[i].mass;
        d->bodies[i].Iz = veh->p.bodies[i].Iz;
    }
    for (size_t k = 0; k < d->np; k++) {
        const rw_vehicle_body *b = &veh->p.bodies[veh->pairs[k].body];
        pair_rt *p = &d->pairs[k];
        p->body = veh->pairs[k].body;
        p->x = b->x;
        p->r0 = b->wheel_radius;
        p->b = 0.5 * b->contact_spacing;
        p->load = veh->pairs[k].load;
        p->independent = b->independent;
        p->clutch = b->clutch;
        p->clutch_kappa = b->clutch_radius > 0 ? 1.0 / b->clutch_radius : 0.0;
        if (tables && tables[k]) {
            p->table = tables[k];
            p->fn = table_lookup;
            p->lead_first_order = rw_wrgeom_table_nyaw(tables[k]) < 2;
            p->ctx = (void *)tables[k];
        }
    }
}

/* Elements, symmetric ones twice; Maxwell strokes numbered from ns on.  Returns
 * the state count after them. */
static size_t init_elements(rw_dynamics *d, const rw_vehicle *veh, size_t ns)
{
    for (size_t e = 0, j = 0; e < veh->p.nelements; e++) {
        const rw_vehicle_element *el = &veh->p.elements[e];
        for (int rep = 0; rep < (el->symmetric ? 2 : 1); rep++, j++) {
            elem_rt *r = &d->elems[j];
            r->bi = veh->elem_body[e][0];
            r->bj = veh->elem_body[e][1];
            r->x = el->x;
            r->y = rep ? -el->y : el->y;
            r->kx = el->kx; r->ky = el->ky; r->cx = el->cx; r->cy = el->cy;
            r->kxs = el->kx_series; r->kys = el->ky_series;
            r->krz = el->krz; r->crz = el->crz;
            r->bump_c = el->bump_clearance; r->bump_k = el->bump_stiffness;
            r->ux = (r->kxs > 0 && r->cx > 0) ? (int)ns++ : -1;
            r->uy = (r->kys > 0 && r->cy > 0) ? (int)ns++ : -1;
        }
    }
    return ns;
}

static int check_options(const rw_dyn_options *o)
{
    if (!(o->sample_distance > 0) || !(o->rtol > 0) || !(o->h_max > 0) || !(o->v_min > 0))
        return RW_ERROR(RW_EINPUT, "dynamics: sample_distance, rtol, h_max, v_min must be > 0");
    RW_CHECK(rw_dyn_check_sub_sample(o->sub_sample_distance, "dynamics"));
    if (!(o->sub_sample_creepage >= 0.0) || !isfinite(o->sub_sample_creepage))
        return RW_ERROR(RW_EINPUT, "dynamics: sub_sample_creepage %g must be >= 0", o->sub_sample_creepage);
    if (!(o->creep_law >= 0 && o->creep_law < RW_DYN_CREEP_COUNT) ||
        !(o->stepper >= 0 && o->stepper < RW_DYN_STEP_COUNT))
        return RW_ERROR(RW_EINPUT, "dynamics: creep law %d or stepper %d is not an rw_dyn_creep_law / rw_dyn_stepper",
                        o->creep_law, o->stepper);
    if (o->k_rail > 0 && !(o->c_rail > 0))
        return RW_ERROR(RW_EINPUT, "dynamics: c_rail must be > 0 with a rail compliance");
    return 0;
}

int rw_dynamics_new(rw_dynamics **out, const rw_vehicle *veh, const rw_line *line,
                    const rw_wrgeom_table *const *tables, const rw_dyn_options *opt)
{
    int rc = 0;
    *out = NULL;
    if (!veh || !line)
        return RW_ERROR(RW_EINPUT, "dynamics: vehicle and line are needed");
    rw_dynamics *d = calloc(1, sizeof *d);
    if (!d)
        return RW_ERROR(RW_ENOMEM, "dynamics");
    rw_dyn_options def = RW_DYN_OPTIONS_INIT;
    d->opt = opt ? *opt : def;
    d->veh = veh;
    d->line = line;
    RW_TRY(check_options(&d->opt));
    RW_TRY(init_creep_law(d));
    RW_TRY(rw_hertz_elastic(&d->el, d->opt.E, d->opt.nu, d->opt.E, d->opt.nu));
    d->nb = veh->p.nbodies;
    d->np = veh->npairs;
    d->bodies = calloc(d->nb, sizeof *d->bodies);
    d->pairs = calloc(d->np, sizeof *d->pairs);
    d->work = calloc(2 * d->np, sizeof *d->work);
    size_t ne = 0;
    for (size_t e = 0; e < veh->p.nelements; e++)
        ne += veh->p.elements[e].symmetric ? 2 : 1;
    d->elems = ne ? calloc(ne, sizeof *d->elems) : NULL;
    if (!d->bodies || !d->pairs || !d->work || (ne && !d->elems)) {
        rc = RW_ERROR(RW_ENOMEM, "dynamics");
        goto cleanup;
    }
    init_bodies(d, veh, tables);
    size_t ns = init_elements(d, veh, 4 * d->nb);
    d->ne = ne;
    d->rail0 = -1;
    if (d->opt.k_rail > 0) {
        d->rail0 = (int)ns;     /* rail head shift under each wheel */
        ns += 2 * d->np;
    }
    d->nstate = ns;
    d->y0 = calloc(ns, sizeof(double));
    d->y = calloc(ns, sizeof(double));
    d->ytmp = calloc(ns, sizeof(double));
    d->f0 = calloc(ns, sizeof(double));
    d->f1 = calloc(ns, sizeof(double));
    if (!d->y0 || !d->y || !d->ytmp || !d->f0 || !d->f1) {
        rc = RW_ERROR(RW_ENOMEM, "dynamics: state");
        goto cleanup;
    }
    RW_TRY(build_colouring(d));
    *out = d;
    return 0;
cleanup:
    rw_dynamics_free(d);
    return rc;
}

size_t rw_dynamics_npairs(const rw_dynamics *d) { return d->np; }

int rw_dynamics_set_geometry(rw_dynamics *d, size_t pair, const rw_wrgeom_table *table)
{
    if (pair >= d->np || !table)
        return RW_ERROR(RW_EINPUT, "dynamics: wheel pair %zu of %zu, table %p", pair, d->np, (const void *)table);
    d->pairs[pair].table = table;
    d->pairs[pair].lead_first_order = rw_wrgeom_table_nyaw(table) < 2;
    d->pairs[pair].fn = table_lookup;
    d->pairs[pair].ctx = (void *)table;
    return 0;
}

int rw_dynamics_set_geometry_fn(rw_dynamics *d, size_t pair, rw_dyn_geometry_fn fn, void *ctx)
{
    if (pair >= d->np || !fn)
        return RW_ERROR(RW_EINPUT, "dynamics: wheel pair %zu of %zu needs a geometry function", pair, d->np);
    d->pairs[pair].table = NULL;
    d->pairs[pair].lead_first_order = 0;
    d->pairs[pair].fn = fn;
    d->pairs[pair].ctx = ctx;
    return 0;
}

int rw_dynamics_set_flange_tip(rw_dynamics *d, size_t pair, int side, const rw_dyn_flange_tip *tip)
{
    if (pair >= d->np || side < 0 || side > 1)
        return RW_ERROR(RW_EINPUT, "dynamics: flange tip of pair %zu side %d", pair, side);
    d->pairs[pair].has_tip[side] = tip != NULL;
    if (tip)
        d->pairs[pair].tip[side] = *tip;
    return 0;
}

int rw_dynamics_set_initial(rw_dynamics *d, size_t body, double y, double yaw, double ydot, double yawdot)
{
    if (body >= d->nb)
        return RW_ERROR(RW_EINPUT, "dynamics: body %zu of %zu", body, d->nb);
    d->y0[4 * body] = y;
    d->y0[4 * body + 1] = yaw;
    d->y0[4 * body + 2] = ydot;
    d->y0[4 * body + 3] = yawdot;
    return 0;
}

int rw_dynamics_body_state(const rw_dynamics *d, size_t body, double out[4])
{
    if (body >= d->nb)
        return RW_ERROR(RW_EINPUT, "dynamics: body %zu of %zu", body, d->nb);
    memcpy(out, d->y + 4 * body, 4 * sizeof(double));
    return 0;
}

double rw_dynamics_wheel_work(const rw_dynamics *d, int wheel)
{
    return (wheel >= 0 && (size_t)wheel < 2 * d->np) ? d->work[wheel] : NAN;
}

const rw_dyn_stats *rw_dynamics_stats(const rw_dynamics *d) { return &d->stats; }

int rw_dynamics_set_load_ratio(rw_dynamics *d, rw_dyn_load_ratio_fn fn, void *ctx, void (*ctx_free)(void *))
{
    if (d->ratio_free && d->ratio_ctx && d->ratio_ctx != ctx)
        d->ratio_free(d->ratio_ctx);
    d->ratio_fn = fn;
    d->ratio_ctx = ctx;
    d->ratio_free = ctx_free;
    return 0;
}

int rw_dynamics_set_load_ratio_prepare(rw_dynamics *d, int (*prepare)(void *ctx))
{
    d->ratio_prepare = prepare;
    return 0;
}

int rw_dynamics_set_rail_compliance(rw_dynamics *d, double k_rail, double c_rail)
{
    if (d->rail0 < 0)
        return RW_ERROR(RW_EINPUT, "dynamics: built with rigid rails (k_rail = 0)");
    if (!(k_rail > 0) || !(c_rail > 0) || !isfinite(k_rail) || !isfinite(c_rail))
        return RW_ERROR(RW_EINPUT, "dynamics: rail compliance %g N/m, %g N s/m must be positive", k_rail, c_rail);
    d->opt.k_rail = k_rail;
    d->opt.c_rail = c_rail;
    return 0;
}

int rw_dynamics_set_irregularity(rw_dynamics *d, const rw_irregularity_params *p, double mirror_length)
{
    rw_irregularity_free(d->irr);
    d->irr = NULL;
    if (!p || p->type == RW_IRR_NONE)
        return 0;
    RW_CHECK(rw_irregularity_new(&d->irr, p));
    rw_irregularity_set_mirror(d->irr, mirror_length);
    return 0;
}

/* ---- wheel–rail forces ---------------------------------------------------------------- */

static void track_at(const rw_dynamics *d, double t, track_ctx *c)
{
    c->t = t;
    c->s = rw_line_position_at_time(d->line, t);
    c->V = rw_line_speed(d->line, c->s);
    c->Vd = rw_line_acceleration(d->line, c->s);
    c->Veff = c->V > d->opt.v_min ? c->V : d->opt.v_min;
}

/* Creep forces of one point for longitudinal creepage xi (other inputs in p). */
static int point_creep(const rw_dynamics *d, cpoint *p, double xi, double V)
{
    p->xi = xi;
    if (!(p->N > 0)) {
        p->Fx = p->Fy = p->Mz = 0;
        p->dFx = 0; /* an unloaded point adds nothing to the spin iteration's slope */
        return 0;
    }
    if (d->law == LAW_TABLE) {
        rw_creep_input in = {p->a, p->b, d->el.G, d->el.nu, p->N, p->mu, xi, p->eta, p->phi, V};
        rw_creep_output o;
        int rc = d->law_tab->solve(&o, &in, &d->cpar);
        if (rc < 0)
            return rc;
        p->Fx = o.Fx;
        p->Fy = o.Fy;
        p->Mz = o.Mz;
        return 0;
    }
    p->Fx = p->lin.kx * xi; /* rw_kalker_forces split: lin set by solve_spin */
    p->Fy = p->lin.Fy;
    p->Mz = p->lin.Mz;
    p->dFx = -p->f11;
    if (d->law == LAW_SHE) {
        /* 002 eq. 5 (same as rw_creep_she, with the coefficients kept per point);
         * dFx/dxi for the spin Newton iteration */
        double F = sqrt(p->Fx * p->Fx + p->Fy * p->Fy), muN = p->mu * p->N;
        if (F > 0 && muN > 0) {
            double u = F / muN, sc, dsc;
            if (u <= 3.0) {
                double g = u - u * u / 3.0 + u * u * u / 27.0, dg = 1 - 2 * u / 3.0 + u * u / 9.0;
                sc = g / u;
                dsc = (dg * u - g) / (u * u);
            } else {
                sc = 1 / u;
                dsc = -1 / (u * u);
            }
            double du = p->Fx * (-p->f11) / (F * muN);
            p->dFx = sc * (-p->f11) + p->Fx * dsc * du;
            p->Fx *= sc;
            p->Fy *= sc;
            p->Mz *= sc;
        }
    }
    return 0;
}

/* Spin of a group of points (one wheel, or both wheels of a locked pair):
 * find eps (omega = V (1 + eps) / r0) with sum Fx = target.  g(eps) = sum Fx -
 * target increases with eps; the root is bracketed and refined by the Illinois
 * method to a tight tolerance, so that the right-hand side stays smooth for
 * the implicit stepper's finite-difference Jacobian. */
static int spin_residual(const rw_dynamics *d, cpoint **pts, int n, double eps, double target, double V,
                         double *g)
{
    double sum = -target;
    for (int i = 0; i < n; i++) {
        RW_CHECK(point_creep(d, pts[i], pts[i]->xi0 - eps * pts[i]->c_eps, V));
        sum += pts[i]->Fx;
    }
    *g = sum;
    return 0;
}

typedef struct spin_ctx {
    const rw_dynamics *d;
    cpoint **pts;
    int n;
    double target, V;
} spin_ctx;

static int spin_f(void *arg, double eps, double *g)
{
    const spin_ctx *c = arg;
    return spin_residual(c->d, c->pts, c->n, eps, c->target, c->V, g);
}

static int solve_spin(const rw_dynamics *d, cpoint **pts, int n, double target, double V)
{
    double sf = 0, sfx = 0, muN = 0;
    for (int i = 0; i < n; i++)
        if (pts[i]->N > 0 && d->law != LAW_TABLE)
            rw_kalker_linear_of(&pts[i]->lin, &pts[i]->C, pts[i]->a, pts[i]->b, d->el.G, pts[i]->eta, pts[i]->phi);
    for (int i = 0; i < n; i++) {
        sf += pts[i]->f11 * pts[i]->c_eps;
        sfx += pts[i]->f11 * pts[i]->xi0;
        muN += pts[i]->mu * pts[i]->N;
    }
    if (!(sf > 0)) {
        for (int i = 0; i < n; i++)
            RW_CHECK(point_creep(d, pts[i], pts[i]->xi0, V));
        return 0;
    }
    /* adhesion limit: traction beyond 0.9 mu N would spin the wheel */
    double lim = 0.9 * muN;
    if (target > lim) target = lim;
    if (target < -lim) target = -lim;
    double e0 = (target + sfx) / sf;    /* exact for the linear law */
    double g0;
    RW_CHECK(spin_residual(d, pts, n, e0, target, V, &g0));
    if (d->law == LAW_LINEAR)
        return 0;
    double tol = 1e-9 * muN + 1e-9;
    if (fabs(g0) <= tol)
        return 0;
    if (d->law == LAW_SHE) {
        /* Newton with the analytic slope; g is increasing and concave towards
         * saturation, so from the linear guess the iterates approach monotonically */
        double e = e0, g = g0;
        for (int it = 0; it < 30; it++) {
            double dg = 0;
            for (int i = 0; i < n; i++)
                dg += -pts[i]->c_eps * pts[i]->dFx;
            if (!(dg > 1e-9 * sf))
                break;
            double de = -g / dg;
            e += de;
            RW_CHECK(spin_residual(d, pts, n, e, target, V, &g));
            if (fabs(g) <= tol)
                return 0;
            if (fabs(de) < 1e-14)
                break;
        }
        e0 = e;
        g0 = g;
    }
    /* bracket: saturation only lowers the slope, so the linear step undershoots */
    double step = -g0 / sf, e1 = e0, g1 = g0;
    for (int it = 0; it < 60; it++) {
        step *= 2;
        e1 = e0 + step;
        RW_CHECK(spin_residual(d, pts, n, e1, target, V, &g1));
        if ((g1 > 0) != (g0 > 0) || fabs(g1) <= tol)
            break;
        e0 = e1;
        g0 = g1;
    }
    if (fabs(g1) <= tol)
        return 0;
    if ((g1 > 0) == (g0 > 0))
        return spin_residual(d, pts, n, e1, target, V, &g1);   /* saturated: keep the last */
    spin_ctx sc = {d, pts, n, target, V};
    rw_bracket_tol bt = {.xabs = 1e-15, .ftol = tol, .max_iter = 100};
    double e, g;
    RW_CHECK(rw_root_illinois(spin_f, &sc, e0, g0, e1, g1, &bt, &e, &g));
    return 0;
}

/* Normal problem of one wheel: points, loads, Hertz patch. */
static int wheel_normal(const rw_dynamics *d, const rw_wrgeom_side *gs, double Q, wheel_eval *w)
{
    int n = gs->n < MAXP ? gs->n : MAXP;
    double K[MAXP], cd[MAXP], A[MAXP], B[MAXP];
    rw_hertz_shape sh[MAXP];
    w->n = n;
    w->Q = Q;
    for (int i = 0; i < n; i++) {
        cpoint *p = &w->p[i];
        p->tip = gs->p[i]; /* own copy: gs may be a temporary of the caller */
        p->g = &p->tip;
        double R = p->g->rolling_radius, del = p->g->contact_angle;
        p->sd = sin(del);
        p->cd = cos(del);
        cd[i] = p->cd < 0.05 ? 0.05 : p->cd;
        A[i] = cd[i] / (2 * R);
        B[i] = 0.5 * (p->g->curv_wheel + p->g->curv_rail);
        if (B[i] < 0.5) B[i] = 0.5;          /* near-conformal: keep Hertz solvable (radius <= 1 m) */
        RW_CHECK(rw_hertz_shape_of(&sh[i], A[i], B[i], d->el.Estar));
        p->N = 0;
    }
    double sep0 = INFINITY;
    for (int i = 0; i < n; i++)
        if (gs->p[i].separation < sep0) sep0 = gs->p[i].separation;
    if (n == 1 || Q <= 0) {
        if (n >= 1 && Q > 0)
            w->p[0].N = Q / cd[0];
        for (int i = 1; i < n; i++) w->p[i].N = 0;
    } else {
        /* common vertical approach z: sum K ((z - g) cos)^1.5 cos = Q (convex, increasing) */
        for (int i = 0; i < n; i++)
            K[i] = rw_hertz_shape_stiffness(&sh[i]);
        int im = 0;
        for (int i = 0; i < n; i++)
            if (gs->p[i].separation <= sep0) { im = i; break; }
        double z = pow(Q / (K[im] * pow(cd[im], 2.5)), 2.0 / 3.0) + sep0;
        for (int it = 0; it < 50; it++) {
            double f = -Q, df = 0;
            for (int i = 0; i < n; i++) {
                double pen = (z - gs->p[i].separation) * cd[i];
                if (pen > 0) {
                    double sq = sqrt(pen);
                    f += K[i] * pen * sq * cd[i];
                    df += 1.5 * K[i] * sq * cd[i] * cd[i];
                }
            }
            if (!(df > 0)) break;
            double dz = f / df;
            z -= dz;
            if (fabs(dz) < 1e-12 + 1e-9 * fabs(z)) break;
        }
        for (int i = 0; i < n; i++) {
            double pen = (z - gs->p[i].separation) * cd[i];
            w->p[i].N = pen > 0 ? K[i] * pen * sqrt(pen) : 0;
        }
    }
    for (int i = 0; i < n; i++) {
        cpoint *p = &w->p[i];
        if (p->N > 0) {
            rw_hertz h;
            RW_CHECK(rw_hertz_solve_shape(&h, p->N, &sh[i]));
            p->a = h.a;
            p->b = h.b;
            p->pen = h.delta;
            RW_CHECK(rw_kalker_coefficients(&p->C, h.a / h.b, d->el.nu));
            p->f11 = d->el.G * h.a * h.b * p->C.C11;
        } else {
            p->a = p->b = p->pen = p->f11 = 0;
            memset(&p->C, 0, sizeof p->C);
        }
    }
    return 0;
}

typedef struct pair_out {
    double Fy, Mz;           /* generalised forces on the wheelset body */
    double creep_lat, creep_long;
    double Q[2];
    wheel_eval w[2];
} pair_out;

/* Where pair k runs: its offset and yaw relative to the (displaced, irregular)
 * rails and the contact geometry there. */
typedef struct pair_geom {
    double yw, psig, ydr;    /* offset, yaw and lateral velocity relative to the rails */
    double yr[2];            /* rail head shifts */
    double ylook[2];         /* offset of each wheel to its own rail */
    double sp, kap, th;      /* position, curvature and cant at the pair */
    rw_wrgeom_state gs;
} pair_geom;

static int pair_geometry(const rw_dynamics *d, size_t k, const track_ctx *tc, const double *y, pair_geom *pg)
{
    const pair_rt *pr = &d->pairs[k];
    const double *q = y + 4 * pr->body;
    double yw = q[0];
    pg->yr[0] = pg->yr[1] = 0;
    if (d->rail0 >= 0) {
        /* contact geometry relative to the displaced rails (gauge change neglected) */
        pg->yr[0] = y[d->rail0 + 2 * (int)k];
        pg->yr[1] = y[d->rail0 + 2 * (int)k + 1];
        yw -= 0.5 * (pg->yr[0] + pg->yr[1]);
    }
    double sp = tc->s + pr->x;
    pg->sp = sp;
    pg->kap = rw_line_curvature(d->line, sp);
    pg->th = rw_line_cant_angle(d->line, sp);
    /* relative to irregular rails (dynamics.h): offset, yaw and lateral velocity */
    double psig = q[1], ydr = q[2], half_gauge = 0;
    if (d->irr) {
        rw_irregularity_sample irs;
        RW_CHECK(rw_irregularity_eval(d->irr, sp, &irs));
        double slope = 0.5 * (irs.dy_dx[0] + irs.dy_dx[1]);
        yw -= irs.lateral;
        psig -= slope;
        ydr -= tc->V * slope;
        half_gauge = 0.5 * irs.gauge;
    }
    pg->yw = yw;
    pg->psig = psig;
    pg->ydr = ydr;
    /* gauge variation (dynamics.h): each wheel's contact from the table at its offset
       to its own rail, the left rail moved out by half the widening, the right rail
       too; the wheelset's rise and roll rates from the mean of the two (to first
       order those of the mean offset) */
    pg->ylook[0] = yw - half_gauge;
    pg->ylook[1] = yw + half_gauge;
    rw_wrgeom_state *gs = &pg->gs;
    int grc = pr->fn(pr->ctx, pg->ylook[0], psig, gs);
    if (grc >= 0 && half_gauge != 0) {
        rw_wrgeom_state gr;
        grc = pr->fn(pr->ctx, pg->ylook[1], psig, &gr);
        gs->side[1] = gr.side[1];
        gs->dz_dy = 0.5 * (gs->dz_dy + gr.dz_dy);
        gs->droll_dy = 0.5 * (gs->droll_dy + gr.droll_dy);
    }
    if (grc < 0)
        return RW_ERROR(RW_ENUMERIC, "dynamics: pair %zu: no contact at y = %.2f mm, yaw = %.2f mrad", k,
                        yw * 1e3, psig * 1e3);
    return 0;
}

/* Quasi-static vertical wheel loads with cant-deficiency transfer, times the
 * dynamic load ratio of the vertical model where there is one. */
static void pair_loads(const rw_dynamics *d, size_t k, const pair_geom *pg, double V, double Q[2])
{
    const pair_rt *pr = &d->pairs[k];
    double kap = pg->kap, th = pg->th;
    double P = pr->load * (cos(th) + V * V * kap * sin(th) / G_ACC);
    double anc = V * V * kap * cos(th) - G_ACC * sin(th);
    double dQ = P * anc * d->veh->cg_height / (G_ACC * 2 * pr->b);
    Q[0] = 0.5 * P - dQ;
    Q[1] = 0.5 * P + dQ;
    for (int s = 0; s < 2; s++)
        if (Q[s] < 0.02 * P) Q[s] = 0.02 * P;
    if (d->ratio_fn)
        for (int s = 0; s < 2; s++) {
            /* vertical–lateral decoupling: the dynamic load of the vertical model */
            double rq = d->ratio_fn(d->ratio_ctx, 2 * (int)k + s, pg->sp);
            Q[s] *= rq > 0 ? rq : 0.0;
        }
}

/* The contact sides of pair k: the geometry's, or the flange tip where a
 * crossing feature makes it run on it (004 §5.1); tipside is the storage. */
static void pair_sides(const rw_dynamics *d, size_t k, const pair_geom *pg, rw_wrgeom_side tipside[2],
                       const rw_wrgeom_side *use[2])
{
    const pair_rt *pr = &d->pairs[k];
    const rw_line_feature *ft = d->tip_mode == 0 ? rw_line_feature_at(d->line, pg->sp)
                                : (d->tip_mode == 1 ? d->tip_feature : NULL);
    for (int s = 0; s < 2; s++) {
        use[s] = &pg->gs.side[s];
        if (ft && ft->flange_tip && pr->has_tip[s] &&
            (ft->side == RW_LINE_BOTH || ft->side == (s == 0 ? RW_LINE_SIDE_LEFT : RW_LINE_SIDE_RIGHT))) {
            const rw_wrgeom_point *m = &pg->gs.side[s].p[0];
            rw_wrgeom_point *t = &tipside[s].p[0];
            *t = *m;
            t->y_wheel = pr->tip[s].y_wheel;
            t->s_wheel = pr->tip[s].s_wheel;
            t->y_rail = m->y_rail + (pr->tip[s].y_wheel - m->y_wheel);
            t->rolling_radius = pr->tip[s].radius;
            t->contact_angle = 0;
            t->curv_wheel = pr->tip[s].curv_wheel;
            t->curv_rail = 0;
            t->separation = 0;
            tipside[s].n = 1;
            use[s] = &tipside[s];
        }
    }
}

/* Creepages, spin-free part of the longitudinal one, and friction of the points
 * of wheel s (002 §2.3). */
static void wheel_creepages(const rw_dynamics *d, size_t k, const track_ctx *tc, const double *y,
                            const pair_geom *pg, int s, wheel_eval *w)
{
    const pair_rt *pr = &d->pairs[k];
    const double *q = y + 4 * pr->body;
    double psi = q[1], yd = q[2], psid = q[3];
    double V = tc->V, Ve = tc->Veff, kap = pg->kap;
    double Oz = psid + V * kap;
    double sg = s == 0 ? 1.0 : -1.0;
    for (int i = 0; i < w->n; i++) {
        cpoint *p = &w->p[i];
        const rw_wrgeom_point *g = p->g;
        double del = g->contact_angle, sd = p->sd, cdl = p->cd, r = g->rolling_radius;
        p->e = g->y_track - pg->ylook[s]; /* lateral arm from the wheelset centre */
        /* 002 §2.3: contact-point velocity of the wheel relative to the rail */
        p->xi0 = (V * (1 - kap * pg->yw) - Oz * p->e - V * r / pr->r0) / Ve;
        p->c_eps = V * r / (pr->r0 * Ve);
        /* contact lead: the geometry's, or where its table has no yaw nodes its first
           order r tan(delta) psi (wrgeom.h; x > 0 ahead on the left for psi > 0);
           without contact_lead the geometry's x as it is, and none in the creepage */
        int lead = d->opt.contact_lead;
        p->lead = lead && pr->lead_first_order ? sg * r * tan(del) * pg->psig : g->x;
        /* the wheelset rising and rolling with y; the wheel moving down at omega x
           at the lead (creep.h) */
        double vz = (pg->gs.dz_dy + pg->gs.droll_dy * p->e) * pg->ydr;
        double omega_x = lead ? V * p->lead / pr->r0 : 0.0;
        p->eta = rw_creep_lateral_velocity(sg, yd - V * psi, vz, omega_x, sd, cdl) / Ve;
        p->phi = (-sd * V / pr->r0 + sg * cdl * Oz) / Ve;
        p->mu = rw_line_friction(d->line, pg->sp, rw_line_zone_of_angle(d->line, del));
    }
}

/* Wheel spin of pair k for its share of the train's traction / braking effort:
 * both wheels together when locked, each alone with half the effort otherwise. */
static int pair_spin(const rw_dynamics *d, size_t k, const track_ctx *tc, double kap, pair_out *o)
{
    const pair_rt *pr = &d->pairs[k];
    double V = tc->V;
    double Fp = rw_vehicle_pair_effort(d->veh, k, rw_vehicle_train_effort(d->veh, V, tc->Vd));
    int locked = !pr->independent || pr->clutch == RW_CLUTCH_ALWAYS ||
                 (pr->clutch == RW_CLUTCH_STRAIGHT && fabs(kap) <= pr->clutch_kappa);
    cpoint *grp[2 * MAXP];
    int ng = 0;
    if (locked) {
        for (int s = 0; s < 2; s++)
            for (int i = 0; i < o->w[s].n; i++)
                grp[ng++] = &o->w[s].p[i];
        return solve_spin(d, grp, ng, Fp, V);
    }
    for (int s = 0; s < 2; s++) {
        ng = 0;
        for (int i = 0; i < o->w[s].n; i++)
            grp[ng++] = &o->w[s].p[i];
        RW_CHECK(solve_spin(d, grp, ng, 0.5 * Fp, V));
    }
    return 0;
}

/* Generalised forces of the contact on the wheelset (lateral, yaw), the rail-head
 * rates into f (when given) and the lateral stop. */
static void pair_forces(const rw_dynamics *d, size_t k, const pair_geom *pg, pair_out *o, double *f)
{
    const pair_rt *pr = &d->pairs[k];
    double Fy = 0, Mz = 0, cl = 0, cx = 0;
    for (int s = 0; s < 2; s++) {
        double sg = s == 0 ? 1.0 : -1.0, Fside = 0;
        for (int i = 0; i < o->w[s].n; i++) {
            const cpoint *p = &o->w[s].p[i];
            double sd = p->sd, cdl = p->cd;
            double flat = sg * (cdl * p->Fy - sd * p->N);
            Fy += flat;
            Fside += flat;
            cl += sg * cdl * p->Fy;
            cx += p->Fx;
            Mz += -p->e * p->Fx + p->lead * flat + sg * cdl * p->Mz;
        }
        /* massless rail head: c yr' = (force of the wheel on the rail) - k yr */
        if (f && d->rail0 >= 0)
            f[d->rail0 + 2 * (int)k + s] = (-Fside - d->opt.k_rail * pg->yr[s]) / d->opt.c_rail;
    }
    double yw = pg->yw;
    if (fabs(yw) > d->opt.y_stop) {
        /* stiff lateral stop, critically damped (it must not ring) */
        double m = d->bodies[pr->body].m, c = 2 * sqrt(d->opt.k_stop * m);
        Fy -= d->opt.k_stop * (fabs(yw) - d->opt.y_stop) * (yw > 0 ? 1 : -1) + c * pg->ydr;
    }
    o->Fy = Fy;
    o->Mz = Mz;
    o->creep_lat = cl;
    o->creep_long = cx;
}

static int eval_pair(const rw_dynamics *d, size_t k, const track_ctx *tc, const double *y, pair_out *o,
                     double *f)
{
    if (!d->pairs[k].fn)
        return RW_ERROR(RW_EINPUT, "dynamics: wheel pair %zu has no contact geometry", k);
    pair_geom pg;
    RW_CHECK(pair_geometry(d, k, tc, y, &pg));
    pair_loads(d, k, &pg, tc->V, o->Q);
    rw_wrgeom_side tipside[2];
    const rw_wrgeom_side *use[2];
    pair_sides(d, k, &pg, tipside, use);
    for (int s = 0; s < 2; s++) {
        RW_CHECK(wheel_normal(d, use[s], o->Q[s], &o->w[s]));
        wheel_creepages(d, k, tc, y, &pg, s, &o->w[s]);
    }
    RW_CHECK(pair_spin(d, k, tc, pg.kap, o));
    pair_forces(d, k, &pg, o, f);
    return 0;
}

/* ---- equations of motion --------------------------------------------------------------- */

/* Force of a damper c: on the relative velocity vel, or in series with a spring ks
 * (Maxwell element) on the displacement disp less the damper stroke y[u], whose
 * rate goes to f[u]. */
static double damper_force(const double *y, double *f, int u, double ks, double c, double disp, double vel)
{
    if (u < 0)
        return c * vel;
    double fd = ks * (disp - y[u]);
    f[u] = fd / c;
    return fd;
}

static int rhs_eval(rw_dynamics *d, double t, const double *y, double *f)
{
    track_ctx tc;
    track_at(d, t, &tc);
    size_t nb = d->nb;
    double V = tc.V;
    memset(f, 0, d->nstate * sizeof *f);
    /* f[4i+2], f[4i+3] collect forces first, divided by the inertia at the end */
    for (size_t i = 0; i < nb; i++) {
        const body_rt *b = &d->bodies[i];
        double sb = tc.s + b->x;
        double kap = rw_line_curvature(d->line, sb), th = rw_line_cant_angle(d->line, sb);
        double dk = rw_line_curvature_slope(d->line, sb);
        f[4 * i] = y[4 * i + 2];
        f[4 * i + 1] = y[4 * i + 3];
        f[4 * i + 2] = b->m * (G_ACC * sin(th) - V * V * kap * cos(th));
        f[4 * i + 3] = -b->Iz * (tc.Vd * kap + V * V * dk);
    }
    for (size_t e = 0; e < d->ne; e++) {
        const elem_rt *r = &d->elems[e];
        const body_rt *bi = &d->bodies[r->bi], *bj = &d->bodies[r->bj];
        double ai = r->x - bi->x, aj = r->x - bj->x;
        double ki = rw_line_curvature(d->line, tc.s + bi->x + 0.5 * ai);
        double kj = rw_line_curvature(d->line, tc.s + bj->x + 0.5 * aj);
        const double *qi = y + 4 * r->bi, *qj = y + 4 * r->bj;
        /* attachment point relative to the track at the element (curve offsets) */
        double Yi = qi[0] + ai * qi[1] - 0.5 * ki * ai * ai, Yj = qj[0] + aj * qj[1] - 0.5 * kj * aj * aj;
        double Pi = qi[1] - ki * ai, Pj = qj[1] - kj * aj;
        double dy = Yj - Yi, dpsi = Pj - Pi, dx = -r->y * dpsi;
        double vdy = (qj[2] + aj * qj[3]) - (qi[2] + ai * qi[3]);
        double vdpsi = qj[3] - qi[3], vdx = -r->y * vdpsi;
        double Fy = -r->ky * dy, Fx = -r->kx * dx, M = -r->krz * dpsi - r->crz * vdpsi;
        Fy -= damper_force(y, f, r->uy, r->kys, r->cy, dy, vdy);
        Fx -= damper_force(y, f, r->ux, r->kxs, r->cx, dx, vdx);
        if (r->bump_k > 0 && fabs(dy) > r->bump_c)
            Fy -= r->bump_k * (fabs(dy) - r->bump_c) * (dy > 0 ? 1 : -1);
        /* virtual work: dY = dy + a dpsi, dX = -y dpsi */
        f[4 * r->bj + 2] += Fy;
        f[4 * r->bj + 3] += aj * Fy - r->y * Fx + M;
        f[4 * r->bi + 2] -= Fy;
        f[4 * r->bi + 3] -= ai * Fy - r->y * Fx + M;
    }
    for (size_t k = 0; k < d->np; k++) {
        pair_out po;
        RW_CHECK(eval_pair(d, k, &tc, y, &po, f));
        int b = d->pairs[k].body;
        f[4 * b + 2] += po.Fy;
        f[4 * b + 3] += po.Mz;
    }
    for (size_t i = 0; i < nb; i++) {
        f[4 * i + 2] /= d->bodies[i].m;
        f[4 * i + 3] /= d->bodies[i].Iz;
    }
    d->stats.rhs_evals++;
    return 0;
}

static int gsl_rhs(double t, const double y[], double f[], void *params)
{
    rw_dynamics *d = params;
    int rc = rhs_eval(d, t, y, f);
    if (rc < 0) {
        /* a trial state of the stepper may be far off (no contact, Hertz out of
         * range): let the caller retry with a smaller step */
        if (!d->err)
            d->err = rc;
        return GSL_FAILURE;
    }
    for (size_t i = 0; i < d->nstate; i++)
        if (!isfinite(f[i])) {
            if (!d->err)
                d->err = RW_ERROR(RW_ENUMERIC, "dynamics: non-finite state derivative at t = %.3f s", t);
            return GSL_FAILURE;
        }
    return GSL_SUCCESS;
}

/* Finite-difference Jacobian: forward differences, one RHS per colour of
 * structurally independent columns (build_colouring). */
static int gsl_jac(double t, const double y[], double *dfdy, double dfdt[], void *params)
{
    rw_dynamics *d = params;
    size_t n = d->nstate;
    if (gsl_rhs(t, y, d->f0, d) != GSL_SUCCESS)
        return GSL_FAILURE;
    memset(dfdy, 0, n * n * sizeof *dfdy);
    memcpy(d->ytmp, y, n * sizeof *y);
    for (int c = 0; c < d->ncolour; c++) {
        for (size_t j = 0; j < n; j++)
            if (d->colour[j] == c)
                d->ytmp[j] = y[j] + (1e-8 + 1e-6 * fabs(y[j]));
        if (gsl_rhs(t, d->ytmp, d->f1, d) != GSL_SUCCESS)
            return GSL_FAILURE;
        for (size_t j = 0; j < n; j++) {
            if (d->colour[j] != c)
                continue;
            double h = d->ytmp[j] - y[j];
            d->ytmp[j] = y[j];
            for (int q = d->rows_start[j]; q < d->rows_start[j + 1]; q++) {
                int i = d->rows[q];
                dfdy[(size_t)i * n + j] = (d->f1[i] - d->f0[i]) / h;
            }
        }
    }
    double ht = 1e-5;
    if (gsl_rhs(t + ht, y, d->f1, d) != GSL_SUCCESS)
        return GSL_FAILURE;
    for (size_t i = 0; i < n; i++)
        dfdt[i] = (d->f1[i] - d->f0[i]) / ht;
    d->stats.jac_evals++;
    return GSL_SUCCESS;
}

static const gsl_odeiv2_step_type *stepper_type(int stepper)
{
    switch (stepper) {
    case RW_DYN_STEP_MSBDF: return gsl_odeiv2_step_msbdf;
    case RW_DYN_STEP_RK4IMP: return gsl_odeiv2_step_rk4imp;
    case RW_DYN_STEP_RK2IMP: return gsl_odeiv2_step_rk2imp;
    case RW_DYN_STEP_BSIMP: return gsl_odeiv2_step_bsimp;
    case RW_DYN_STEP_RKF45: return gsl_odeiv2_step_rkf45;
    case RW_DYN_STEP_RKCK: return gsl_odeiv2_step_rkck;
    case RW_DYN_STEP_RK8PD: return gsl_odeiv2_step_rk8pd;
    default: return gsl_odeiv2_step_rk4;
    }
}

/* ---- sampling -------------------------------------------------------------------------- */

/* ---- samples: contact states to the sink, kinematic record, replay -------------------- */

/* The contact states of wheel pair k, evaluated in po, to the sink; creep work. */
static int push_pair(rw_dynamics *d, size_t k, const track_ctx *tc, const pair_out *po, double t, double ds,
                     const rw_contact_sink *sink)
{
    for (int s = 0; s < 2; s++) {
        const wheel_eval *w = &po->w[s];
        for (int i = 0; i < w->n; i++) {
            const cpoint *p = &w->p[i];
            if (!(p->N > 0))
                continue;
            int wheel = (int)(2 * k) + s;
            d->work[wheel] += fabs(p->Fx * p->xi + p->Fy * p->eta + p->Mz * p->phi) * ds;
            if (!sink || !sink->push)
                continue;
            rw_contact_state cs;
            memset(&cs, 0, sizeof cs);
            cs.wheel = wheel;
            cs.side = s;
            cs.point = i;
            cs.t = t;
            cs.distance = tc->s;
            cs.ds = ds;
            cs.y_wheel = p->g->y_wheel;
            cs.y_rail = p->g->y_rail;
            cs.s_wheel = p->g->s_wheel;
            cs.s_rail = p->g->s_rail;
            cs.contact_angle = p->g->contact_angle;
            cs.rolling_radius = p->g->rolling_radius;
            cs.N = p->N;
            cs.a = p->a;
            cs.b = p->b;
            cs.penetration = p->pen;
            cs.V = tc->Veff;
            cs.xi = p->xi;
            cs.eta = p->eta;
            cs.phi = p->phi;
            cs.mu = p->mu;
            cs.Fx = p->Fx;
            cs.Fy = p->Fy;
            cs.Mz = p->Mz;
            cs.G = d->el.G;
            cs.nu = d->el.nu;
            cs.temperature = d->opt.temperature;
            int rc = sink->push(sink->ctx, &cs);
            if (rc < 0)
                return rc;
        }
    }
    return 0;
}

static int pair_in_flange_contact(const pair_out *po)
{
    for (int s = 0; s < 2; s++)
        for (int i = 0; i < po->w[s].n; i++)
            if (po->w[s].p[i].N > 0 && fabs(po->w[s].p[i].g->contact_angle) > FLANGE_ANGLE)
                return 1;
    return 0;
}

static int record_grow(rw_dyn_record *r, size_t nstate, size_t np)
{
    if (r->n == 0 && r->cap == 0) {
        r->nstate = nstate;
        r->np = np;
    }
    if (r->nstate != nstate || r->np != np)
        return RW_ERROR(RW_EINPUT, "dynamics: a kinematic record holds %zu states and %zu pairs, not %zu and %zu",
                        r->nstate, r->np, nstate, np);
    /* one capacity in samples for all five arrays: r->cap grows last */
    size_t need = r->n + 1, ct = r->cap, cd = r->cap, cy = r->cap, cf = r->cap;
    RW_CHECK(RW_VEC_RESERVE(r->t, ct, need, 4096));
    RW_CHECK(RW_VEC_RESERVE(r->ds, cd, need, 4096));
    RW_CHECK(rw_vec_reserve(&r->y, &cy, need, nstate * sizeof *r->y, 4096));
    RW_CHECK(rw_vec_reserve(&r->fy, &cf, need, np * sizeof *r->fy, 4096));
    return rw_vec_reserve(&r->flange, &r->cap, need, np, 4096);
}

/* The state y at time t for the distance ds: every wheel pair (only NULL) or the pairs k
 * with only[k] (a sub-sampled interval, sub_sample_creepage). */
static int emit_samples(rw_dynamics *d, double t, const double *y, double ds, const unsigned char *only,
                        const rw_contact_sink *sink)
{
    track_ctx tc;
    track_at(d, t, &tc);
    rw_dyn_record *r = d->record;
    if (r) {
        RW_CHECK(record_grow(r, d->nstate, d->np));
        r->t[r->n] = t;
        r->ds[r->n] = ds;
        memcpy(r->y + r->n * d->nstate, y, d->nstate * sizeof *y);
    }
    for (size_t k = 0; k < d->np; k++) {
        if (only && !only[k])
            continue;
        pair_out po;
        /* a flange-tip feature over part of the pair's sample interval: the sample is
           split into the parts with and without it, so that the damage is continuous
           in the feature's extent rather than a staircase of whole samples */
        double sp = tc.s + d->pairs[k].x;
        const rw_line_feature *ft;
        double cover = rw_line_tip_cover(d->line, sp - 0.5 * ds, sp + 0.5 * ds, &ft);
        int split = cover > 1e-9 && cover < 1 - 1e-9;
        if (!split || r) {
            /* the state by position: pushed whole, or kept for the replay record */
            RW_CHECK(eval_pair(d, k, &tc, y, &po, NULL));
            if (r) {
                r->fy[r->n * d->np + k] = po.Fy;
                r->flange[r->n * d->np + k] = (unsigned char)pair_in_flange_contact(&po);
            }
        }
        if (!split) {
            RW_CHECK(push_pair(d, k, &tc, &po, t, ds, sink));
            continue;
        }
        int rc = 0;
        for (int part = 1; part <= 2 && rc == 0; part++) {
            d->tip_mode = part;
            d->tip_feature = ft;
            rc = eval_pair(d, k, &tc, y, &po, NULL);
            if (rc == 0)
                rc = push_pair(d, k, &tc, &po, t, part == 1 ? ds * cover : ds * (1 - cover), sink);
        }
        d->tip_mode = 0;
        d->tip_feature = NULL;
        RW_CHECK(rc);
    }
    if (r)
        r->n++;
    d->stats.samples++;
    return 0;
}

int rw_dyn_record_new(rw_dyn_record **out)
{
    *out = calloc(1, sizeof **out);
    return *out ? 0 : RW_ERROR(RW_ENOMEM, "out of memory");
}

void rw_dyn_record_free(rw_dyn_record *r)
{
    if (!r)
        return;
    free(r->t);
    free(r->ds);
    free(r->y);
    free(r->fy);
    free(r->flange);
    free(r);
}

void rw_dyn_record_clear(rw_dyn_record *r)
{
    if (r)
        r->n = 0;
}

size_t rw_dyn_record_samples(const rw_dyn_record *r)
{
    return r ? r->n : 0;
}

void rw_dynamics_set_record(rw_dynamics *d, rw_dyn_record *r)
{
    d->record = r;
}

/* Pair k's lateral force with its body moved by x from y0, minus target (po: the
 * evaluation there); for the root and minimum searches of balance_pair. */
typedef struct shift_ctx {
    rw_dynamics *d;
    size_t k;
    const track_ctx *tc;
    double *y, y0, target;
    pair_out *po;
} shift_ctx;

static int shift_residual(void *arg, double x, double *g)
{
    shift_ctx *c = arg;
    c->y[4 * c->d->pairs[c->k].body] = c->y0 + x;
    int rc = eval_pair(c->d, c->k, c->tc, c->y, c->po, NULL);
    *g = rc < 0 ? NAN : c->po->Fy - c->target;
    return rc;
}

/* |residual|, DBL_MAX where the contact cannot be evaluated. */
static int shift_abs(void *arg, double x, double *g)
{
    *g = shift_residual(arg, x, g) < 0 ? DBL_MAX : fabs(*g);
    return 0;
}

/* Outward probes of balance_pair: a sign change in [a, b], or per side the first
 * local minimum of |residual| going outwards (where the pair goes without a root). */
typedef struct shift_probe {
    int bracketed;
    double a, ga, b, gb;
    double xmin[2], gmin[2];
} shift_probe;

static void probe_shift(shift_ctx *c, double g0, double max_shift, shift_probe *pr)
{
    double xp[2] = {0, 0}, gp[2] = {g0, g0}; /* last probe on the + and - side */
    int past_min[2] = {0, 0};
    *pr = (shift_probe){.xmin = {0, 0}, .gmin = {fabs(g0), fabs(g0)}};
    for (double h = 2e-5;; h = fmin(2 * h, max_shift)) {
        for (int side = 0; side < 2 && !pr->bracketed; side++) {
            double x = side == 0 ? h : -h, g;
            if (shift_residual(c, x, &g) < 0)
                continue;
            if (!past_min[side] && fabs(g) < pr->gmin[side]) {
                pr->xmin[side] = x;
                pr->gmin[side] = fabs(g);
            } else {
                past_min[side] = 1;
            }
            if (g * gp[side] <= 0) {
                *pr = (shift_probe){1, xp[side], gp[side], x, g, {pr->xmin[0], pr->xmin[1]},
                                    {pr->gmin[0], pr->gmin[1]}};
            }
            xp[side] = x;
            gp[side] = g;
        }
        if (pr->bracketed || h >= max_shift)
            return;
    }
}

/* The root in the bracket of the probes by the Illinois method (roots.h), to tol in
 * the force or a 1 um bracket; 0 when it fails (bracketed cleared where the contact
 * cannot be evaluated). */
static int refine_shift(shift_ctx *c, shift_probe *pr, double tol, double *x)
{
    rw_bracket_tol bt = {.xabs = 1e-6, .ftol = tol, .max_iter = 60};
    double g;
    int rc = rw_root_illinois(shift_residual, c, pr->a, pr->ga, pr->b, pr->gb, &bt, x, &g);
    if (rc < 0)
        pr->bracketed = 0;
    return rc == RW_BRACKET_CONVERGED;
}

/* No sign change: the recorded force is the largest the flank can give (the contact
 * at its steepest point); the position closest to it by Brent's minimum of |residual|
 * between the neighbour probes of the nearer local minimum (the smaller one of the
 * two sides; the minimum nearest the recorded position, so that the result moves
 * little when the profile or the rounding does).  Returns 1 with *x when within 2 %
 * of the pair load (20 tol), else 0. */
static int nearest_min(shift_ctx *c, const shift_probe *pr, double tol, double max_shift, double *x)
{
    int sm = pr->gmin[1] < pr->gmin[0];
    double xb = pr->xmin[sm], gb = pr->gmin[sm];
    double xs[3] = {xb == 0 ? -2e-5 : fmin(0.5 * xb, 2 * xb), xb, xb == 0 ? 2e-5 : fmax(0.5 * xb, 2 * xb)};
    double fs[3] = {0, gb, 0};
    shift_abs(c, xs[0], &fs[0]);
    shift_abs(c, xs[2], &fs[2]);
    rw_bracket_tol bt = {.xabs = 1e-7, .max_iter = 24};
    double xm, fm;
    if (rw_min_brent(shift_abs, c, xs, fs, &bt, &xm, &fm) != RW_BRACKET_NONE && fm < gb) {
        xb = xm;
        gb = fm;
    }
    *x = xb;
    return gb <= 20 * tol && fabs(xb) <= max_shift;
}

/* Move pair k's body laterally (y[4 body], by at most max_shift) until the lateral
 * wheel-rail force equals target again; po holds the evaluation at the accepted
 * position.  In flange contact the force is not monotone in y (with the quasi-static
 * wheel loads it follows Q tan(delta) of the flange angle at the contact, which falls
 * beyond the steepest point of the flank), so the nearest root is bracketed by steps
 * doubling from 0.02 mm on both sides, then refined by the Illinois method; a jump
 * of the force (the contact changing branch) counts as the root when the bracket has
 * shrunk to 1 um.  Returns 1 when balanced, 0 when the force could not be matched
 * (the recorded position is kept). */
static int balance_pair(rw_dynamics *d, size_t k, const track_ctx *tc, double *y, double target, double max_shift,
                        pair_out *po, double *shift)
{
    double *yb = y + 4 * d->pairs[k].body;
    shift_ctx c = {d, k, tc, y, *yb, target, po};
    double tol = 1e-3 * d->pairs[k].load, g0, x = 0;
    *shift = 0;
    RW_CHECK(shift_residual(&c, 0, &g0));
    if (fabs(g0) <= tol)
        return 1;
    shift_probe pr;
    probe_shift(&c, g0, max_shift, &pr);
    int ok = pr.bracketed ? refine_shift(&c, &pr, tol, &x) : 0;
    if (!pr.bracketed)
        ok = nearest_min(&c, &pr, tol, max_shift, &x);
    if (!ok) {
        *yb = c.y0;
        rw_error_clear();
        RW_CHECK(eval_pair(d, k, tc, y, po, NULL));
        return 0;
    }
    if (*yb != c.y0 + x) {
        *yb = c.y0 + x;
        RW_CHECK(eval_pair(d, k, tc, y, po, NULL));
    }
    *shift = x;
    return 1;
}

int rw_dynamics_replay(rw_dynamics *d, const rw_dyn_record *r, double max_shift, const rw_contact_sink *sink,
                       rw_dyn_replay_stats *stats)
{
    rw_dyn_replay_stats st = {0};
    if (r->n > 0 && (r->nstate != d->nstate || r->np != d->np))
        return RW_ERROR(RW_EINPUT, "dynamics: the kinematic record (%zu states, %zu pairs) is not of this vehicle "
                        "(%zu states, %zu pairs)", r->nstate, r->np, d->nstate, d->np);
    for (size_t k = 0; k < d->np; k++)
        if (!d->pairs[k].fn)
            return RW_ERROR(RW_EINPUT, "dynamics: wheel pair %zu has no contact geometry", k);
    if (d->ratio_fn && d->ratio_prepare)
        RW_CHECK(d->ratio_prepare(d->ratio_ctx));
    memset(d->work, 0, 2 * d->np * sizeof *d->work);
    double *y = malloc(d->nstate * sizeof *y);
    if (!y)
        return RW_ERROR(RW_ENOMEM, "dynamics: replay state");
    int rc = 0;
    for (size_t i = 0; i < r->n && rc == 0; i++) {
        track_ctx tc;
        track_at(d, r->t[i], &tc);
        for (size_t k = 0; k < d->np && rc == 0; k++) {
            memcpy(y, r->y + i * d->nstate, d->nstate * sizeof *y);
            pair_out po;
            if (r->flange[i * d->np + k] && max_shift > 0) {
                double sh = 0;
                rc = balance_pair(d, k, &tc, y, r->fy[i * d->np + k], max_shift, &po, &sh);
                if (rc == 1) {
                    st.balanced++;
                    if (fabs(sh) > st.max_shift)
                        st.max_shift = fabs(sh);
                    rc = 0;
                } else if (rc == 0) {
                    st.unbalanced++;
                }
            } else {
                rc = eval_pair(d, k, &tc, y, &po, NULL);
            }
            if (rc == 0)
                rc = push_pair(d, k, &tc, &po, r->t[i], r->ds[i], sink);
        }
        st.samples++;
    }
    free(y);
    if (stats)
        *stats = st;
    return rc;
}

int rw_dynamics_pair_forces(rw_dynamics *d, size_t pair, rw_dyn_pair_forces *out)
{
    if (pair >= d->np)
        return RW_ERROR(RW_EINPUT, "dynamics: wheel pair %zu of %zu", pair, d->np);
    track_ctx tc;
    track_at(d, d->last_t, &tc);
    pair_out po;
    RW_CHECK(eval_pair(d, pair, &tc, d->y, &po, NULL));
    out->creep_lateral = po.creep_lat;
    out->total_lateral = po.Fy;
    out->creep_long = po.creep_long;
    out->Q[0] = po.Q[0];
    out->Q[1] = po.Q[1];
    out->y = d->y[4 * d->pairs[pair].body];
    out->yaw = d->y[4 * d->pairs[pair].body + 1];
    return 0;
}

/* The state at time tq in [t0, t1] by linear interpolation between y0 (t0) and
 * y1 (t1); y1 itself at or after t1. */
static void interpolate_state(double *out, const double *y0, const double *y1, size_t n, double t0, double t1,
                              double tq)
{
    if (tq >= t1 || !(t1 > t0)) {
        memcpy(out, y1, n * sizeof *out);
        return;
    }
    double u = tq > t0 ? (tq - t0) / (t1 - t0) : 0.0;
    for (size_t q = 0; q < n; q++)
        out[q] = y0[q] + u * (y1[q] - y0[q]);
}

static double wall_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The integrator and the sample buffers of one run. */
typedef struct run_state {
    gsl_odeiv2_driver *drv;
    gsl_odeiv2_system sys;
    int fixed, landing, m;
    double t, tprev, t_end;
    double *yprev;             /* state at tprev (the state at t is d->y) */
    double *ysub, *tsub;       /* m + 1 sample states and times of the interval */
    unsigned char *fine;       /* [2 np]: the pairs pushed at the sub-intervals, then the others */
} run_state;

/* Marks in rs->fine the wheel pairs to push at the m sub-intervals of a sub-sampled
 * interval: with sub_sample_creepage > 0 (and no replay record) those whose lateral
 * velocity over V varies by more than it over the interval's sub-sample states, else
 * all; rs->fine + np marks the others.  Returns how many are marked. */
static size_t mark_fine_pairs(const rw_dynamics *d, run_state *rs, double V)
{
    const size_t np = d->np, ns = d->nstate;
    const double tol = d->opt.sub_sample_creepage;
    size_t n = 0;
    for (size_t k = 0; k < np; k++) {
        int fine = 1;
        if (tol > 0.0 && !d->record) {
            const size_t iv = 4 * (size_t)d->pairs[k].body + 2; /* lateral velocity */
            double lo = rs->ysub[iv], hi = lo;
            for (int j = 1; j <= rs->m; j++) {
                const double v = rs->ysub[(size_t)j * ns + iv];
                lo = v < lo ? v : lo;
                hi = v > hi ? v : hi;
            }
            fine = hi - lo > tol * V;
        }
        rs->fine[k] = (unsigned char)fine;
        rs->fine[np + k] = (unsigned char)!fine;
        n += (size_t)fine;
    }
    return n;
}

/* One integrator step from rs->t towards t1 (classic: onto t1); GSL status. */
static int run_step(rw_dynamics *d, run_state *rs, double t1)
{
    gsl_odeiv2_driver *drv = rs->drv;
    if (rs->fixed && rs->landing) {
        unsigned long nst = (unsigned long)ceil((t1 - rs->t) / d->opt.h_max - 1e-9);
        if (nst < 1) nst = 1;
        return gsl_odeiv2_driver_apply_fixed_step(drv, &rs->t, (t1 - rs->t) / (double)nst, nst, d->y);
    }
    if (rs->fixed) {
        double h = fmin(d->opt.h_max, rs->t_end - rs->t);
        return gsl_odeiv2_evolve_apply_fixed_step(drv->e, NULL, drv->s, &rs->sys, &rs->t, h, d->y);
    }
    int st = GSL_SUCCESS;
    for (int retries = 0;;) {
        if (drv->h > d->opt.h_max)
            drv->h = d->opt.h_max;
        st = gsl_odeiv2_evolve_apply(drv->e, drv->c, drv->s, &rs->sys, &rs->t, t1, &drv->h, d->y);
        if (st == GSL_SUCCESS) {
            d->err = 0;
            break;
        }
        if (++retries > 30 || drv->h < 1e-10)
            break;
        drv->h *= 0.25;      /* failed trial (see gsl_rhs): retry smaller */
        gsl_odeiv2_step_reset(drv->s);
        gsl_odeiv2_evolve_reset(drv->e);
    }
    return st;
}

/* Integrate over the sample interval [a, b] until every sample time of it is
 * passed, the sample states interpolated between the two steps around them. */
static int run_interval(rw_dynamics *d, run_state *rs, double a, double b)
{
    const size_t ns = d->nstate;
    const int m = rs->m;
    double *ysub = rs->ysub, *tsub = rs->tsub;
    /* sample times: tsub[0..m-1] the sub-interval middles, tsub[m] the middle */
    for (int j = 0; j < m; j++)
        tsub[j] = rw_line_time_at(d->line, a + (j + 0.5) * (b - a) / m);
    tsub[m] = rw_line_time_at(d->line, 0.5 * (a + b));
    int next = 0, mid_done = 0; /* sub-interval middles filled; the middle filled */
    for (;;) {
        /* the samples inside the last step [tprev, t] (each from the same two states) */
        while (next < m && tsub[next] <= rs->t) {
            interpolate_state(ysub + (size_t)next * ns, rs->yprev, d->y, ns, rs->tprev, rs->t, tsub[next]);
            next++;
        }
        if (!mid_done && tsub[m] <= rs->t) {
            interpolate_state(ysub + (size_t)m * ns, rs->yprev, d->y, ns, rs->tprev, rs->t, tsub[m]);
            mid_done = 1;
        }
        if (next >= m && mid_done)
            return 0;
        if (rs->t >= rs->t_end) { /* rounding at the end of the run: the last state */
            for (; next < m; next++)
                memcpy(ysub + (size_t)next * ns, d->y, ns * sizeof *d->y);
            if (!mid_done)
                memcpy(ysub + (size_t)m * ns, d->y, ns * sizeof *d->y);
            return 0;
        }
        memcpy(rs->yprev, d->y, ns * sizeof *rs->yprev);
        rs->tprev = rs->t;
        int st = run_step(d, rs, rs->landing ? tsub[m] : rs->t_end);
        if (st != GSL_SUCCESS)
            return d->err ? d->err
                          : RW_ERROR(RW_ENUMERIC, "dynamics: integrator failed (%s) at s = %.1f m, t = %.3f s",
                                     gsl_strerror(st), 0.5 * (a + b), rs->t);
    }
}

int rw_dynamics_run(rw_dynamics *d, const rw_contact_sink *sink, rw_dyn_progress_fn progress, void *pctx)
{
    int rc = 0;
    for (size_t k = 0; k < d->np; k++)
        if (!d->pairs[k].fn)
            return RW_ERROR(RW_EINPUT, "dynamics: wheel pair %zu has no contact geometry", k);
    if (d->ratio_fn && d->ratio_prepare)
        RW_CHECK(d->ratio_prepare(d->ratio_ctx));
    rw_error_init_gsl();
    double L = rw_line_length(d->line);
    double s0 = d->opt.s_start, s1 = d->opt.s_end > 0 ? d->opt.s_end : L;
    if (s1 > L) s1 = L;
    if (!(s1 > s0))
        return RW_ERROR(RW_EINPUT, "dynamics: empty travel range %.1f .. %.1f m", s0, s1);
    memset(&d->stats, 0, sizeof d->stats);
    memset(d->work, 0, 2 * d->np * sizeof *d->work);
    memcpy(d->y, d->y0, d->nstate * sizeof *d->y);
    d->err = 0;
    double w0 = wall_seconds();
    clock_t c0 = clock();
    run_state rs = {.sys = {gsl_rhs, gsl_jac, d->nstate, d}, .fixed = d->opt.stepper == RW_DYN_STEP_RK4};
    rs.drv = gsl_odeiv2_driver_alloc_y_new(&rs.sys, stepper_type(d->opt.stepper), d->opt.h_init, d->opt.atol,
                                           d->opt.rtol);
    if (!rs.drv)
        return RW_ERROR(RW_ENOMEM, "dynamics: GSL driver");
    gsl_odeiv2_driver_set_hmax(rs.drv, d->opt.h_max);
    rs.t = rw_line_time_at(d->line, s0);
    double t_begin = rs.t;
    d->last_t = rs.t;
    /* Sampling.  Classic (sub_sample_distance 0): the integrator lands on the middle of
     * every sample interval [a, b] and that state stands for it (ds = b - a).
     * Sub-sampled (sub_sample_distance > 0): the integrator takes its own steps and the
     * sample states are interpolated linearly between the two steps around them, so the
     * trajectory does not depend on the sampling; an interval is represented by the
     * state at its middle or, when the integrator needed steps shorter than
     * sub_sample_distance on average inside it (flange impacts, fast transients), by
     * the states at the middles of its m sub-intervals (ds = (b - a) / m each), so that
     * short events are integrated by the damage sinks instead of being hit or missed by
     * one sample (docs/performance.md, sampling). */
    rs.landing = !(d->opt.sub_sample_distance > 0);
    double dsamp = d->opt.sample_distance;
    rs.m = 1;
    if (!rs.landing && d->opt.sub_sample_distance < dsamp)
        rs.m = (int)ceil(dsamp / d->opt.sub_sample_distance - 1e-9);
    const int m = rs.m;
    const size_t ns = d->nstate;
    rs.yprev = malloc(ns * sizeof *rs.yprev);
    rs.ysub = malloc((size_t)(m + 1) * ns * sizeof *rs.ysub);
    rs.tsub = malloc((size_t)(m + 1) * sizeof *rs.tsub);
    rs.fine = malloc(2 * d->np + 1);
    if (!rs.yprev || !rs.ysub || !rs.tsub || !rs.fine) {
        rc = RW_ERROR(RW_ENOMEM, "dynamics: sample buffers");
        goto cleanup;
    }
    memcpy(rs.yprev, d->y, ns * sizeof *rs.yprev);
    rs.tprev = rs.t;
    rs.t_end = rw_line_time_at(d->line, s1);
    size_t nsamp = (size_t)ceil((s1 - s0) / dsamp - 1e-9);
    for (size_t k = 0; k < nsamp; k++) {
        double a = s0 + (double)k * dsamp, b = a + dsamp;
        if (b > s1) b = s1;
        size_t steps0 = rs.drv->e->count;
        RW_TRY(run_interval(d, &rs, a, b));
        d->last_t = rs.t;
        if (m > 1 && rs.drv->e->count - steps0 >= (size_t)m) {
            size_t nfine = mark_fine_pairs(d, &rs, rw_line_speed(d->line, 0.5 * (a + b)));
            const unsigned char *fine = nfine < d->np ? rs.fine : NULL;
            for (int j = 0; j < m && nfine > 0; j++)
                RW_TRY(emit_samples(d, rs.tsub[j], rs.ysub + (size_t)j * ns, (b - a) / m, fine, sink));
            if (nfine < d->np)
                RW_TRY(emit_samples(d, rs.tsub[m], rs.ysub + (size_t)m * ns, b - a, rs.fine + d->np, sink));
            d->stats.sub_sampled++;
            d->stats.sub_sampled_pairs += nfine;
        } else {
            RW_TRY(emit_samples(d, rs.tsub[m], rs.ysub + (size_t)m * ns, b - a, NULL, sink));
        }
        if (progress) {
            double sm = 0.5 * (a + b);
            rw_dyn_progress pg = {rs.t, sm, rw_line_speed(d->line, sm), (b - s0) / (s1 - s0), d->stats.samples};
            RW_TRY(progress(pctx, &pg));
        }
    }
    d->stats.sim_time = rs.t - t_begin;
    d->stats.steps = rs.drv->e->count;
    d->stats.failed_steps = rs.drv->e->failed_steps;
    d->stats.distance = s1 - s0;
cleanup:
    d->stats.wall_time = wall_seconds() - w0;
    d->stats.cpu_time = (double)(clock() - c0) / CLOCKS_PER_SEC;
    free(rs.yprev);
    free(rs.ysub);
    free(rs.tsub);
    free(rs.fine);
    gsl_odeiv2_driver_free(rs.drv);
    return rc;
}
