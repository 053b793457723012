/* railwear — the damage sink: FASTSIM + wear law + RCF per contact state, longitudinal
 * and track integration onto fixed arc-length grids (PHYSICS §7–8).
 * See include/railwear/wearacc.h. */
#include "railwear/wearacc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/fastrip.h"
#include "railwear/gap.h"
#include "railwear/hertz.h"
#include "railwear/wearlaw.h"

#define KP_HALF_WIDTH 0.04 /* m: the widest patch side sampled */
#define KP_GAP_SAMPLES 600  /* per side */
#define KP_SLOTS 4          /* gap samples kept, one per contact point index */
#define KP_REUSE 20e-6      /* m: a gap sample serves states whose points lie this close */

/* A gap sample kept for the next states of the same point (the campaign streams a wheel's
 * states in order, and its contact points move by micrometres from one to the next). */
typedef struct kp_slot {
    rw_gap_ws *ws;
    rw_kp_gap gap;
    const void *wp, *rp;     /* the profiles it was sampled on */
    double s_wheel, s_rail;  /* its contact point */
    double f_stop;           /* the gap it covers, m */
    double approach, N;      /* the last patch solved on it */
    int valid;
} kp_slot;

struct rw_wearacc {
    rw_wearacc_options opt;
    const rw_material *wm, *rm;
    double hr;                 /* hardness ratio used by usfd_hr_temp */
    rw_fastsim_ws *ws;
    size_t cap_cell, cap_strip;/* scratch capacity */
    rw_wearacc_grid gw, gr;
    int nw;
    double *wheel_depth;       /* nw * gw.n */
    double *rail_depth;        /* 2 * gr.n */
    double *wheel_crack;       /* nw * gw.n (rcf) */
    double *rail_crack;        /* 2 * gr.n (rcf) */
    rw_wearacc_risk *risk;     /* nw (rcf) */
    rw_rcf_dist *dist;         /* nw wheels then 2 rail sides (rcf) */
    double *region_s;          /* nw * RW_SHAKEDOWN_NREGIONS * gw.n: region weight over s_wheel (rcf) */
    double *rate_w, *rate_r;   /* per cell scratch */
    double *sig_w, *sig_r;     /* per strip scratch */
    double *pos_w, *pos_r, *rad;/* per strip: arc length on wheel and rail, rolling radius */
    double *dxi, *phi;         /* per strip slip offsets of a KP patch */
    double *cut;               /* 3 * cap_strip: y, half-length, peak of a cut Hertz patch */
    double p_cut;              /* flow pressure of pressure_cut, Pa (0: no cut) */
    kp_slot slot[KP_SLOTS];    /* KP: gap samples (contact.model kik_piotrowski) */
    rw_kp_patch *patch;
    double weight, l_track;
    double ambient;
    rw_wearacc_stats st;
};

/* ---- options ------------------------------------------------------------------------- */

void rw_wearacc_options_default(rw_wearacc_options *o)
{
    static const rw_friction dry = RW_FRICTION_DRY_INIT;
    memset(o, 0, sizeof *o);
    o->nx = 20;
    o->ny = 20;
    o->bound = RW_FASTSIM_ELLIPTIC;
    o->flex = RW_FASTSIM_FLEX_THREE;
    o->slip_friction = 0;
    o->friction = dry;
    o->nwheels = 8;
    o->wheel_s0 = 0.0;
    o->wheel_s1 = 0.25;
    o->rail_s0 = 0.0;
    o->rail_s1 = 0.20;
    o->bin = 1e-4;
    o->temperature_source = RW_WEARACC_T_AMBIENT;
    o->ambient_temperature = 20.0;
    o->hardness_ratio = 0.0;
    o->rcf = 1;
    o->subsurface_limit = RW_SHAKEDOWN_SUBSURFACE_LIMIT;
    o->contact = (rw_contact_options)RW_CONTACT_OPTIONS_INIT;
    o->tangential = RW_WEARACC_FASTSIM;
    o->pressure_cut = RW_WEARACC_CUT_HARDNESS;
}

static const char *const bound_names[] = {"elliptic", "parabolic", NULL};
/* in the order of the RW_FASTSIM_FLEX_* values: the schema stores a name's position */
static const char *const flex_names[] = {"three", "weighted", NULL};
static const char *const tsrc_names[] = {"ambient", "contact", NULL};
static const char *const tang_names[] = {"fastsim", "fastrip", NULL};
static const char *const cut_names[] = {"none", "hardness", NULL};

static int options_validate(void *obj, const char *where)
{
    const rw_wearacc_options *o = obj;
    if (!(o->wheel_s1 > o->wheel_s0) || !(o->rail_s1 > o->rail_s0))
        return RW_ERROR(RW_EINPUT, "%s: grid ranges need s1 > s0", where);
    if (o->tangential == RW_WEARACC_FASTRIP && o->slip_friction)
        return RW_ERROR(RW_EINPUT, "%s: tangential: fastrip runs with Coulomb friction (slip_friction: false)", where);
    return 0;
}

#define OO(f) offsetof(rw_wearacc_options, f)
static const rw_cfg_key wearacc_keys[] = {
    {.name = "nx", .type = RW_CFG_INT, .def = "20", .min = 1, .max = 4096, .offset = OO(nx),
     .help = "FASTSIM cells per strip (rolling direction)"},
    {.name = "ny", .type = RW_CFG_INT, .def = "20", .min = 1, .max = 4096, .offset = OO(ny),
     .help = "FASTSIM strips (lateral)"},
    {.name = "pressure", .type = RW_CFG_ENUM, .def = "elliptic", .enum_names = bound_names, .offset = OO(bound),
     .help = "traction bound: elliptic Hertz pressure (seeds) or parabolic (Kalker's FASTSIM)"},
    {.name = "flexibility", .type = RW_CFG_ENUM, .def = "three", .enum_names = flex_names, .offset = OO(flex),
     .help = "FASTSIM flexibility: three L1, L2, L3, one per creepage (Kalker) or one weighted L (the seeds' "
             "formula, PHYSICS §5)"},
    {.name = "tangential", .type = RW_CFG_ENUM, .def = "fastsim", .enum_names = tang_names, .offset = OO(tangential),
     .help = "tangential solver on the Hertz ellipse: fastsim, or fastrip (strip theory, Sichani et al. 2016; "
             "Coulomb, elliptic bound, one flexibility in its slip zones, fastrip.h FR-1, FR-2)"},
    {.name = "pressure_cut", .type = RW_CFG_ENUM, .def = "hardness", .enum_names = cut_names, .offset = OO(pressure_cut),
     .help = "plastic limit of the contact pressure: hardness (cut at the softer body's Brinell hardness, the "
             "patch widened to carry N and solved strip by strip by FASTSIM; HZ-P on the Hertz ellipse, KP-7 "
             "on a Kik-Piotrowski patch) or none (elastic)"},
    {.name = "slip_friction", .type = RW_CFG_BOOL, .def = "false", .offset = OO(slip_friction),
     .help = "per-cell slip-dependent friction (001 eq. 8) instead of the state's mu"},
    {.name = "friction_mu0", .type = RW_CFG_DOUBLE, .def = "0.55", .min = 0.01, .max = 2, .offset = OO(friction.mu0),
     .help = "static friction of the slip law"},
    {.name = "friction_A0", .type = RW_CFG_DOUBLE, .def = "0.4", .min = 0, .max = 1, .offset = OO(friction.A0),
     .help = "mu_inf / mu0 of the slip law"},
    {.name = "friction_B0", .type = RW_CFG_DOUBLE, .unit = "s/m", .def = "0.6", .min = 0, .max = 100,
     .offset = OO(friction.B0), .help = "decay rate of the slip law"},
    {.name = "nwheels", .type = RW_CFG_INT, .def = "8", .min = 1, .max = 1024, .offset = OO(nwheels),
     .help = "wheels of the vehicle (one accumulator each)"},
    {.name = "wheel_s0", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .def = "0", .offset = OO(wheel_s0),
     .help = "start of the wheel arc-length grid"},
    {.name = "wheel_s1", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .def = "250", .offset = OO(wheel_s1),
     .help = "end of the wheel arc-length grid"},
    {.name = "rail_s0", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .def = "0", .offset = OO(rail_s0),
     .help = "start of the rail arc-length grid"},
    {.name = "rail_s1", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .def = "200", .offset = OO(rail_s1),
     .help = "end of the rail arc-length grid"},
    {.name = "bin", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .def = "0.1", .min = 0.001, .max = 10,
     .offset = OO(bin), .help = "bin width of the wear and crack distributions"},
    {.name = "temperature_source", .type = RW_CFG_ENUM, .def = "ambient", .enum_names = tsrc_names,
     .offset = OO(temperature_source), .help = "f(T) from the ambient temperature or the contact's tread temperature"},
    {.name = "ambient_temperature", .type = RW_CFG_DOUBLE, .unit = "degC", .def = "20", .min = -80, .max = 80,
     .offset = OO(ambient_temperature), .help = "ambient temperature (000 f(T))"},
    {.name = "hardness_ratio", .type = RW_CFG_DOUBLE, .def = "0", .min = 0, .max = 10, .offset = OO(hardness_ratio),
     .help = "Hr = H_rail / H_wheel override (0: from the materials)"},
    {.name = "rcf", .type = RW_CFG_BOOL, .def = "true", .offset = OO(rcf),
     .help = "crack accumulators and risk indices in the same pass"},
    {.name = "subsurface_limit", .type = RW_CFG_DOUBLE, .def = "4.0", .min = 1, .max = 20, .offset = OO(subsurface_limit),
     .help = "p0/k shakedown limit for the subsurface region of the map"},
};
#undef OO
const rw_cfg_schema rw_wearacc_schema = RW_CFG_SCHEMA("damage", rw_wearacc_options,
                                                      wearacc_keys, options_validate);

/* ---- life cycle ---------------------------------------------------------------------- */

static size_t grid_bins(double s0, double s1, double ds) { return (size_t)ceil((s1 - s0) / ds - 1e-9); }

int rw_wearacc_new(rw_wearacc **out, const rw_wearacc_options *opt, const rw_material *wheel,
                   const rw_material *rail)
{
    *out = NULL;
    int rc = 0;
    rw_wearacc *a = calloc(1, sizeof *a);
    if (!a)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    if (opt)
        a->opt = *opt;
    else
        rw_wearacc_options_default(&a->opt);
    const rw_wearacc_options *o = &a->opt;
    if (!wheel || !rail) {
        rc = RW_ERROR(RW_EINPUT, "damage sink: wheel and rail materials are required");
        goto cleanup;
    }
    if (o->nwheels < 1 || !(o->bin > 0.0) || !(o->wheel_s1 > o->wheel_s0) || !(o->rail_s1 > o->rail_s0)) {
        rc = RW_ERROR(RW_EINPUT, "damage sink: need nwheels >= 1, bin > 0 and s1 > s0 for both grids");
        goto cleanup;
    }
    if (o->slip_friction)
        RW_TRY(rw_friction_check(&o->friction));
    a->wm = wheel;
    a->rm = rail;
    if (o->hardness_ratio > 0.0)
        a->hr = o->hardness_ratio;
    else
        RW_TRY(rw_material_hardness_ratio(&a->hr, wheel, rail));
    a->ws = rw_fastsim_ws_new(o->nx, o->ny);
    if (!a->ws) {
        rc = rw_error_code() < 0 ? rw_error_code() : RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    a->nw = o->nwheels;
    a->gw = (rw_wearacc_grid){o->wheel_s0, o->bin, grid_bins(o->wheel_s0, o->wheel_s1, o->bin)};
    a->gr = (rw_wearacc_grid){o->rail_s0, o->bin, grid_bins(o->rail_s0, o->rail_s1, o->bin)};
    a->cap_cell = (size_t)o->nx * (size_t)o->ny;
    a->cap_strip = (size_t)o->ny;
    a->wheel_depth = calloc((size_t)a->nw * a->gw.n, sizeof(double));
    a->rail_depth = calloc(2 * a->gr.n, sizeof(double));
    a->rate_w = malloc(a->cap_cell * sizeof(double));
    a->rate_r = malloc(a->cap_cell * sizeof(double));
    a->sig_w = malloc(a->cap_strip * sizeof(double));
    a->sig_r = malloc(a->cap_strip * sizeof(double));
    a->pos_w = malloc(a->cap_strip * sizeof(double));
    a->pos_r = malloc(a->cap_strip * sizeof(double));
    a->rad = malloc(a->cap_strip * sizeof(double));
    a->dxi = malloc(a->cap_strip * sizeof(double));
    a->phi = malloc(a->cap_strip * sizeof(double));
    a->cut = malloc(3 * a->cap_strip * sizeof(double));
    if (!a->wheel_depth || !a->rail_depth || !a->rate_w || !a->rate_r || !a->sig_w || !a->sig_r || !a->pos_w ||
        !a->pos_r || !a->rad || !a->dxi || !a->phi || !a->cut) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    if (o->contact.model == RW_CONTACT_KP) {
        int ok = 1;
        for (int k = 0; k < KP_SLOTS; k++)
            ok = ok && (a->slot[k].ws = rw_gap_ws_new(KP_GAP_SAMPLES)) != NULL;
        a->patch = rw_kp_patch_new(o->ny);
        if (!ok || !a->patch) {
            rc = rw_error_code() < 0 ? rw_error_code() : RW_ERROR(RW_ENOMEM, "out of memory");
            goto cleanup;
        }
    }
    if (o->rcf) {
        a->wheel_crack = calloc((size_t)a->nw * a->gw.n, sizeof(double));
        a->rail_crack = calloc(2 * a->gr.n, sizeof(double));
        a->risk = calloc((size_t)a->nw, sizeof *a->risk);
        a->dist = calloc((size_t)a->nw + 2, sizeof *a->dist);
        a->region_s = calloc((size_t)a->nw * RW_SHAKEDOWN_NREGIONS * a->gw.n, sizeof(double));
        if (!a->wheel_crack || !a->rail_crack || !a->risk || !a->dist || !a->region_s) {
            rc = RW_ERROR(RW_ENOMEM, "out of memory");
            goto cleanup;
        }
    }
    if (o->pressure_cut == RW_WEARACC_CUT_HARDNESS)
        a->p_cut = RW_HB_TO_PA * fmin(wheel->hardness, rail->hardness);
    a->weight = 1.0;
    a->l_track = 0.0;
    a->ambient = o->ambient_temperature;
    rw_wearacc_reset(a);
    *out = a;
    a = NULL;
cleanup:
    rw_wearacc_free(a);
    return rc;
}

void rw_wearacc_free(rw_wearacc *a)
{
    if (!a)
        return;
    rw_fastsim_ws_free(a->ws);
    free(a->wheel_depth);
    free(a->rail_depth);
    free(a->wheel_crack);
    free(a->rail_crack);
    free(a->risk);
    free(a->dist);
    free(a->region_s);
    free(a->rate_w);
    free(a->rate_r);
    free(a->sig_w);
    free(a->sig_r);
    free(a->pos_w);
    free(a->pos_r);
    free(a->rad);
    free(a->dxi);
    free(a->phi);
    free(a->cut);
    for (int k = 0; k < KP_SLOTS; k++)
        rw_gap_ws_free(a->slot[k].ws);
    rw_kp_patch_free(a->patch);
    free(a);
}

rw_contact_sink rw_wearacc_sink(rw_wearacc *acc)
{
    rw_contact_sink s = {rw_wearacc_push, acc};
    return s;
}

int rw_wearacc_begin_case(rw_wearacc *a, double weight, double l_track)
{
    if (!(weight >= 0.0) || !isfinite(weight))
        return RW_ERROR(RW_EINPUT, "operating case weight %g must be finite and >= 0", weight);
    if (!(l_track > 0.0) || !isfinite(l_track))
        return RW_ERROR(RW_EINPUT, "operating case track length %g m must be > 0", l_track);
    a->weight = weight;
    a->l_track = l_track;
    a->st.represented_length += weight * l_track; /* L = sum_k w_k l_k */
    return 0;
}

void rw_wearacc_set_ambient_temperature(rw_wearacc *a, double t) { a->ambient = t; }

void rw_wearacc_reset(rw_wearacc *a)
{
    for (int k = 0; k < KP_SLOTS; k++)
        a->slot[k].valid = 0; /* profiles may have changed (a freed one's address reused) */
    memset(a->wheel_depth, 0, (size_t)a->nw * a->gw.n * sizeof(double));
    memset(a->rail_depth, 0, 2 * a->gr.n * sizeof(double));
    if (a->wheel_crack) {
        memset(a->wheel_crack, 0, (size_t)a->nw * a->gw.n * sizeof(double));
        memset(a->rail_crack, 0, 2 * a->gr.n * sizeof(double));
        for (int w = 0; w < a->nw; w++) {
            memset(&a->risk[w], 0, sizeof a->risk[w]);
            a->risk[w].fi_max = -INFINITY;
        }
        for (int k = 0; k < a->nw + 2; k++)
            rw_rcf_dist_clear(&a->dist[k]);
        memset(a->region_s, 0, (size_t)a->nw * RW_SHAKEDOWN_NREGIONS * a->gw.n * sizeof(double));
    }
    memset(&a->st, 0, sizeof a->st);
    a->weight = 1.0;
    a->l_track = 0.0; /* a new begin_case is required */
}

/* ---- accumulation -------------------------------------------------------------------- */

/* Add an intensive quantity `value` (depth or crack length) carried by the interval
 * [lo, hi] to the bins, in proportion to the overlap with each bin, so that
 * sum(bins) * ds gains value * (hi - lo).  Returns the part (value * length) outside. */
static double deposit(double *restrict bins, const rw_wearacc_grid *g, double lo, double hi, double value)
{
    double s1 = g->s0 + g->n * g->ds;
    double clipped = 0.0;
    if (lo < g->s0) {
        clipped += (fmin(hi, g->s0) - lo) * value;
        lo = g->s0;
    }
    if (hi > s1) {
        clipped += (hi - fmax(lo, s1)) * value;
        hi = s1;
    }
    if (!(hi > lo))
        return clipped;
    double u0 = (lo - g->s0) / g->ds, u1 = (hi - g->s0) / g->ds;
    size_t i0 = (size_t)u0, i1 = (size_t)u1;
    if (i1 >= g->n)
        i1 = g->n - 1;
    if (i0 > i1)
        i0 = i1;
    if (i0 == i1) {
        bins[i0] += value * (u1 - u0);
        return clipped;
    }
    bins[i0] += value * ((double)(i0 + 1) - u0);
    for (size_t i = i0 + 1; i < i1; i++)
        bins[i] += value;
    bins[i1] += value * (u1 - (double)i1);
    return clipped;
}

static double temperature_of(const rw_wearacc *a, const rw_contact_state *st)
{
    return a->opt.temperature_source == RW_WEARACC_T_CONTACT ? st->temperature : a->ambient;
}

static int check_state(const rw_wearacc *a, const rw_contact_state *st, const rw_fastsim_ws *ws)
{
    if (st->wheel < 0 || st->wheel >= a->nw)
        return RW_ERROR(RW_EINPUT, "damage sink: wheel index %d outside [0, %d)", st->wheel, a->nw);
    if (st->side != 0 && st->side != 1)
        return RW_ERROR(RW_EINPUT, "damage sink: rail side %d is neither 0 (left) nor 1 (right)", st->side);
    if (!(a->l_track > 0.0))
        return RW_ERROR(RW_EINPUT, "damage sink: call rw_wearacc_begin_case (track length) before pushing");
    if (!(st->V > 0.0) || !(st->ds >= 0.0) || !isfinite(st->ds))
        return RW_ERROR(RW_EINPUT, "damage sink: V = %g m/s must be > 0 and ds = %g m >= 0", st->V, st->ds);
    if (!(st->rolling_radius > 0.0))
        return RW_ERROR(RW_EINPUT, "damage sink: rolling radius %g m must be > 0", st->rolling_radius);
    const size_t nc = (size_t)ws->nx * (size_t)ws->ny;
    if (nc > a->cap_cell || (size_t)ws->ny > a->cap_strip)
        return RW_ERROR(RW_EINPUT, "damage sink: grid %d x %d larger than the sink's %d x %d", ws->nx, ws->ny,
                        a->opt.nx, a->opt.ny);
    return 0;
}

/* Risk indices of one contact (rcf.h) into the wheel's record and the distributions;
 * (ar, br) the ellipse whose 3N / (2 pi ar br) is the contact's peak pressure. */
static int add_risk(rw_wearacc *a, const rw_contact_state *st, double ar, double br, double fw)
{
    rw_rcf_risk rk, rkr;
    RW_CHECK(rw_rcf_risk_eval(&rk, st->N, st->Fx, st->Fy, ar, br, a->wm->shear_yield, a->wm->yield_strength,
                              a->opt.subsurface_limit));
    RW_CHECK(rw_rcf_risk_eval(&rkr, st->N, st->Fx, st->Fy, ar, br, a->rm->shear_yield, a->rm->yield_strength,
                              a->opt.subsurface_limit));
    rw_wearacc_risk *r = &a->risk[st->wheel];
    r->distance += fw;
    r->region_distance[rk.region] += fw;
    if (rk.fi_surf > r->fi_max) {
        r->fi_max = rk.fi_surf;
        r->mu_eff_at_fi_max = rk.mu_eff;
        r->load_at_fi_max = rk.load;
    }
    if (rk.r_mtl > r->r_max)
        r->r_max = rk.r_mtl;
    if (rkr.r_mtl > r->r_max_rail)
        r->r_max_rail = rkr.r_mtl;
    /* distributions: wheel (wheel material), rail side (rail material), and where on the
       wheel profile each region runs (the bin of the contact point) */
    rw_rcf_dist_add(&a->dist[st->wheel], &rk, fw);
    rw_rcf_dist_add(&a->dist[a->nw + st->side], &rkr, fw);
    double u = (st->s_wheel - a->gw.s0) / a->gw.ds;
    if (u >= 0.0 && u < (double)a->gw.n)
        a->region_s[((size_t)st->wheel * RW_SHAKEDOWN_NREGIONS + (size_t)rk.region) * a->gw.n + (size_t)u] += fw;
    return 0;
}

/* Wear and cracks of a solved grid: strip j lands at pos_w[j] on the wheel (averaged over
 * 2 pi rad[j]) and pos_r[j] on the rail, width ws->dy (002 eqs. 21-25). */
static int accumulate(rw_wearacc *a, const rw_contact_state *st, const rw_fastsim_ws *ws, double ar, double br)
{
    const int nx = ws->nx, ny = ws->ny;
    const size_t nc = (size_t)nx * (size_t)ny;
    const double w = a->weight;
    const double T = temperature_of(a, st);
    rw_wearlaw_eval ew, er;
    /* wheel density at the tread temperature when the thermal sink set it (001 §4.2) */
    const double rho_w = st->density > 0.0 ? st->density : a->wm->density;
    RW_CHECK(rw_wearlaw_eval_init(&ew, &a->wm->wear, rho_w, a->hr, T));
    RW_CHECK(rw_wearlaw_eval_init(&er, &a->rm->wear, a->rm->density, a->hr, T));
    rw_wearlaw_rates_pair(&ew, &er, nc, ws->pn, ws->px, ws->py, ws->sx, ws->sy, st->V, a->rate_w, a->rate_r);
    const int do_rcf = a->opt.rcf;
    if (do_rcf)
        rw_rcf_strip_sigma_pair(a->sig_w, a->sig_r, ws->px, ws->py, nx, ny, a->wm->shear_yield,
                                a->rm->shear_yield);
    double *wd = a->wheel_depth + (size_t)st->wheel * a->gw.n;
    double *rd = a->rail_depth + (size_t)st->side * a->gr.n;
    double *wc = do_rcf ? a->wheel_crack + (size_t)st->wheel * a->gw.n : NULL;
    double *rc_ = do_rcf ? a->rail_crack + (size_t)st->side * a->gr.n : NULL;
    const double dy = ws->dy;
    const double fw = st->ds * w, fr = st->ds * w / a->l_track; /* V dt = ds (002 eq. 24) */
    for (int j = 0; j < ny; j++) {
        const double *restrict rw_ = a->rate_w + (size_t)j * nx, *restrict rr = a->rate_r + (size_t)j * nx;
        double sw = 0.0, sr = 0.0;
        for (int i = 0; i < nx; i++) {
            sw += rw_[i];
            sr += rr[i];
        }
        sw *= ws->dx[j]; /* integral over x of delta (002 eq. 21) */
        sr *= ws->dx[j];
        const double cw = fw / (2.0 * M_PI * a->rad[j]);
        const double yw = a->pos_w[j], yr = a->pos_r[j];
        double vw = sw * cw, vr = sr * fr;
        if (vw > 0.0) {
            a->st.clipped_wheel += deposit(wd, &a->gw, yw - 0.5 * dy, yw + 0.5 * dy, vw);
            a->st.volume_wheel += vw * dy;
        }
        if (vr > 0.0) {
            a->st.clipped_rail += deposit(rd, &a->gr, yr - 0.5 * dy, yr + 0.5 * dy, vr);
            a->st.volume_rail += vr * dy;
        }
        if (do_rcf) {
            /* 004 eqs. 5, 11: crack length per cycle averaged over the circumference / track */
            double cpw = rw_rcf_crack_per_cycle(&a->wm->rcf, a->sig_w[j]) * cw;
            double cpr = rw_rcf_crack_per_cycle(&a->rm->rcf, a->sig_r[j]) * fr;
            if (cpw > 0.0)
                deposit(wc, &a->gw, yw - 0.5 * dy, yw + 0.5 * dy, cpw);
            if (cpr > 0.0)
                deposit(rc_, &a->gr, yr - 0.5 * dy, yr + 0.5 * dy, cpr);
        }
    }
    if (do_rcf && st->N > 0.0 && ar > 0.0 && br > 0.0)
        RW_CHECK(add_risk(a, st, ar, br, fw));
    return 0;
}

int rw_wearacc_push_grid(rw_wearacc *a, const rw_contact_state *st, const rw_fastsim_ws *ws)
{
    RW_CHECK(check_state(a, st, ws));
    const double sd = sin(st->contact_angle), R = st->rolling_radius;
    for (int j = 0; j < ws->ny; j++) {
        double Rj = R - ws->y[j] * sd; /* rolling radius of the strip (flange side larger) */
        if (Rj < 0.5 * R)
            Rj = 0.5 * R;
        a->rad[j] = Rj;
        a->pos_w[j] = st->s_wheel + ws->y[j]; /* 002 eq. 22 */
        a->pos_r[j] = st->s_rail + ws->y[j];
    }
    return accumulate(a, st, ws, st->a, st->b);
}

/* Combined shear modulus of the pair (Kalker): 2 / G = 1 / G1 + 1 / G2. */
static double pair_G(const rw_material *w, const rw_material *r)
{
    double g1 = rw_material_shear_modulus(w), g2 = rw_material_shear_modulus(r);
    return 2.0 * g1 * g2 / (g1 + g2);
}

/* FASTSIM input of a state (the patch geometry comes separately). */
static rw_fastsim_input fastsim_input(const rw_wearacc *a, const rw_contact_state *st)
{
    const rw_fastsim_input in = {.a = st->a,
                                 .b = st->b,
                                 .G = st->G > 0.0 ? st->G : pair_G(a->wm, a->rm),
                                 .nu = st->nu > 0.0 ? st->nu : 0.5 * (a->wm->poisson + a->rm->poisson),
                                 .N = st->N,
                                 .mu = st->mu,
                                 .xi = st->xi,
                                 .eta = st->eta,
                                 .phi = st->phi,
                                 .V = st->V,
                                 .bound = a->opt.bound,
                                 .flex = a->opt.flex,
                                 .friction = a->opt.slip_friction ? &a->opt.friction : NULL};
    return in;
}

/* The Kik-Piotrowski patch of a state carrying N (kp.h): 1 when solved, 0 when the gap
 * gives none (the caller takes the Hertz path). */
static int kp_patch(rw_wearacc *a, const rw_contact_state *st, const rw_fastsim_input *in)
{
    rw_elastic el;
    RW_CHECK(rw_hertz_elastic_from_G(&el, in->G, in->nu));
    kp_slot *c = &a->slot[(st->point >= 0 ? st->point : 0) % KP_SLOTS];
    double guess = st->penetration > 0.0 ? st->penetration : 0.0;
    int hit = c->valid && c->wp == (const void *)st->wheel_profile && c->rp == (const void *)st->rail_profile &&
              fabs(st->s_wheel - c->s_wheel) <= KP_REUSE && fabs(st->s_rail - c->s_rail) <= KP_REUSE;
    if (hit)
        guess = c->approach * pow(st->N / c->N, 2.0 / 3.0);
    rw_gap_request rq = {st->wheel_profile, st->rail_profile, st->s_wheel, st->s_rail, st->rolling_radius,
                         st->contact_angle, fmin(0.25e-3, fmax(0.01e-3, st->b / 6.0)), 1.5 * fmax(guess, 10e-6),
                         KP_HALF_WIDTH, a->opt.contact.kp.prominence};
    for (int tries = 0; tries < 6; tries++) {
        if (!hit) {
            RW_CHECK(rw_gap_sample(c->ws, &rq, &c->gap));
            *c = (kp_slot){c->ws, c->gap, st->wheel_profile, st->rail_profile, st->s_wheel, st->s_rail, rq.f_stop,
                           0.0, 0.0, c->gap.n >= 3};
            if (!c->valid)
                return 0;
        }
        int rc = rw_kp_solve_cut(a->patch, a->opt.ny, &c->gap, st->N, el.Estar, guess, &a->opt.contact.kp,
                                 a->p_cut);
        if (rc < 0) {
            rw_error_clear();
            c->valid = 0;
            return 0;
        }
        if (a->patch->approach < c->f_stop) { /* the sampled gap covers the region */
            a->st.kp_window += (size_t)a->patch->hit_window;
            a->st.kp_reused += (size_t)hit;
            c->approach = a->patch->approach;
            c->N = st->N;
            /* strips about this state's point, not the sample's (u runs along the rail) */
            for (int j = 0; j < a->patch->ny; j++)
                a->patch->y[j] -= st->s_rail - c->s_rail;
            return a->patch->ny > 0 && a->patch->N > 0.0;
        }
        hit = 0;
        guess = a->patch->approach;
        rq.f_stop = 2.0 * a->patch->approach;
    }
    return 0;
}

/* One state on its Kik-Piotrowski patch: strips with their own slip, position, radius. */
static int push_kp(rw_wearacc *a, const rw_contact_state *st, const rw_fastsim_input *in)
{
    const rw_kp_patch *p = a->patch;
    const double R0 = st->rolling_radius;
    double nyw;
    rw_profile_eval(st->wheel_profile, st->s_wheel, NULL, NULL, &nyw, NULL, NULL);
    const double dR0 = -nyw; /* dR/ds at the point (gap.h) */
    for (int j = 0; j < p->ny; j++) {
        a->dxi[j] = -((p->R[j] - R0) - dR0 * p->y[j]) / R0;
        a->phi[j] = st->phi + (p->dRds[j] - dR0) / R0;
        a->pos_w[j] = p->s_wheel[j];
        a->pos_r[j] = p->s_rail[j];
        a->rad[j] = p->R[j] > 0.5 * R0 ? p->R[j] : 0.5 * R0;
    }
    rw_fastsim_patch pt = {p->ny, p->dy, p->y, p->xl, p->pk, a->dxi, a->phi, p->a_eq, p->b_eq};
    rw_fastsim_result res;
    RW_CHECK(rw_fastsim_solve_patch(a->ws, in, &pt, &res));
    a->st.solved++;
    a->st.kp_patches++;
    a->st.cut += (size_t)(p->p_elastic > p->p_max);
    /* the risk ellipse: the elastic patch's peak pressure (as HZ-P keeps the elastic
     * ellipse), with the equivalent ellipse's ratio */
    double ab = 3.0 * st->N / (2.0 * M_PI * p->p_elastic), r = p->a_eq / p->b_eq;
    return accumulate(a, st, a->ws, sqrt(ab * r), sqrt(ab / r));
}

/* One state on its Hertz ellipse with the pressure cut at a->p_cut (HZ-P): strips of
 * the widened ellipse, each semi-elliptic along x with its peak cut, solved by the
 * strip-wise FASTSIM with the widened ellipse's flexibilities. */
static int push_cut(rw_wearacc *a, const rw_contact_state *st, rw_fastsim_input *in, double qc)
{
    double s;
    RW_CHECK(rw_hertz_cut_scale(qc, &s));
    const int ny = a->opt.ny;
    const double as = st->a * s, bs = st->b * s, q = qc / s, dy = 2.0 * bs / ny;
    double *y = a->cut, *ha = a->cut + a->cap_strip, *pk = a->cut + 2 * a->cap_strip;
    for (int j = 0; j < ny; j++) {
        double eta = (j + 0.5) / ny * 2.0 - 1.0, u = sqrt(1.0 - eta * eta);
        y[j] = eta * bs;
        ha[j] = as * u;
        pk[j] = fmin(u, q); /* relative: the solver scales the total to N */
    }
    in->a = as;
    in->b = bs;
    rw_fastsim_patch pt = {ny, dy, y, ha, pk, NULL, NULL, as, bs};
    rw_fastsim_result res;
    RW_CHECK(rw_fastsim_solve_patch(a->ws, in, &pt, &res));
    a->st.solved++;
    a->st.cut++;
    return rw_wearacc_push_grid(a, st, a->ws);
}

int rw_wearacc_push(void *ctx, const rw_contact_state *st)
{
    rw_wearacc *a = ctx;
    a->st.pushes++;
    if (!(st->N > 0.0) || !(st->a > 0.0) || !(st->b > 0.0) || !(st->V > 0.0) || !(st->ds > 0.0))
        return 0; /* no load, no patch or no travel: nothing to wear */
    rw_fastsim_input in = fastsim_input(a, st);
    if (a->opt.contact.model == RW_CONTACT_KP) {
        int got = 0;
        if (st->wheel_profile && st->rail_profile) {
            RW_CHECK(check_state(a, st, a->ws));
            got = kp_patch(a, st, &in);
            RW_CHECK(got);
        }
        if (got)
            return push_kp(a, st, &in);
        a->st.kp_fallback++;
    }
    if (a->p_cut > 0.0) {
        double p0 = rw_hertz_peak_pressure(st->N, st->a, st->b);
        if (p0 > a->p_cut)
            return push_cut(a, st, &in, a->p_cut / p0);
    }
    rw_fastsim_result res;
    if (a->opt.tangential == RW_WEARACC_FASTRIP)
        RW_CHECK(rw_fastrip_solve(a->ws, &in, &res));
    else
        RW_CHECK(rw_fastsim_solve(a->ws, &in, &res));
    a->st.solved++;
    return rw_wearacc_push_grid(a, st, a->ws);
}

int rw_wearacc_merge(rw_wearacc *dst, const rw_wearacc *src)
{
    if (dst->nw != src->nw || dst->gw.n != src->gw.n || dst->gr.n != src->gr.n ||
        dst->gw.s0 != src->gw.s0 || dst->gr.s0 != src->gr.s0 || dst->gw.ds != src->gw.ds ||
        (dst->wheel_crack == NULL) != (src->wheel_crack == NULL))
        return RW_ERROR(RW_EINPUT, "damage sink merge: the two sinks have different grids or options");
    size_t nwb = (size_t)dst->nw * dst->gw.n, nrb = 2 * dst->gr.n;
    for (size_t i = 0; i < nwb; i++)
        dst->wheel_depth[i] += src->wheel_depth[i];
    for (size_t i = 0; i < nrb; i++)
        dst->rail_depth[i] += src->rail_depth[i];
    if (dst->wheel_crack) {
        for (size_t i = 0; i < nwb; i++)
            dst->wheel_crack[i] += src->wheel_crack[i];
        for (size_t i = 0; i < nrb; i++)
            dst->rail_crack[i] += src->rail_crack[i];
        for (int w = 0; w < dst->nw; w++) {
            rw_wearacc_risk *d = &dst->risk[w];
            const rw_wearacc_risk *s = &src->risk[w];
            d->distance += s->distance;
            for (int k = 0; k < RW_SHAKEDOWN_NREGIONS; k++)
                d->region_distance[k] += s->region_distance[k];
            if (s->fi_max > d->fi_max) {
                d->fi_max = s->fi_max;
                d->mu_eff_at_fi_max = s->mu_eff_at_fi_max;
                d->load_at_fi_max = s->load_at_fi_max;
            }
            d->r_max = fmax(d->r_max, s->r_max);
            d->r_max_rail = fmax(d->r_max_rail, s->r_max_rail);
        }
        for (int k = 0; k < dst->nw + 2; k++)
            rw_rcf_dist_merge(&dst->dist[k], &src->dist[k]);
        size_t nrs = (size_t)dst->nw * RW_SHAKEDOWN_NREGIONS * dst->gw.n;
        for (size_t i = 0; i < nrs; i++)
            dst->region_s[i] += src->region_s[i];
    }
    dst->st.pushes += src->st.pushes;
    dst->st.solved += src->st.solved;
    dst->st.cells += rw_fastsim_cells(src->ws);
    dst->st.represented_length += src->st.represented_length;
    dst->st.volume_wheel += src->st.volume_wheel;
    dst->st.volume_rail += src->st.volume_rail;
    dst->st.clipped_wheel += src->st.clipped_wheel;
    dst->st.clipped_rail += src->st.clipped_rail;
    return 0;
}

/* ---- reading --------------------------------------------------------------------------- */

rw_wearacc_grid rw_wearacc_wheel_grid(const rw_wearacc *a) { return a->gw; }
rw_wearacc_grid rw_wearacc_rail_grid(const rw_wearacc *a) { return a->gr; }
int rw_wearacc_nwheels(const rw_wearacc *a) { return a->nw; }

const double *rw_wearacc_wheel_depth(const rw_wearacc *a, int wheel)
{
    return wheel >= 0 && wheel < a->nw ? a->wheel_depth + (size_t)wheel * a->gw.n : NULL;
}

const double *rw_wearacc_rail_depth(const rw_wearacc *a, int side)
{
    return side == 0 || side == 1 ? a->rail_depth + (size_t)side * a->gr.n : NULL;
}

const double *rw_wearacc_wheel_crack(const rw_wearacc *a, int wheel)
{
    return a->wheel_crack && wheel >= 0 && wheel < a->nw ? a->wheel_crack + (size_t)wheel * a->gw.n : NULL;
}

const double *rw_wearacc_rail_crack(const rw_wearacc *a, int side)
{
    return a->rail_crack && (side == 0 || side == 1) ? a->rail_crack + (size_t)side * a->gr.n : NULL;
}

const rw_wearacc_risk *rw_wearacc_wheel_risk(const rw_wearacc *a, int wheel)
{
    return a->risk && wheel >= 0 && wheel < a->nw ? &a->risk[wheel] : NULL;
}

const rw_rcf_dist *rw_wearacc_wheel_dist(const rw_wearacc *a, int wheel)
{
    return a->dist && wheel >= 0 && wheel < a->nw ? &a->dist[wheel] : NULL;
}

const rw_rcf_dist *rw_wearacc_rail_dist(const rw_wearacc *a, int side)
{
    return a->dist && (side == 0 || side == 1) ? &a->dist[a->nw + side] : NULL;
}

const double *rw_wearacc_wheel_region_profile(const rw_wearacc *a, int wheel)
{
    return a->region_s && wheel >= 0 && wheel < a->nw
               ? a->region_s + (size_t)wheel * RW_SHAKEDOWN_NREGIONS * a->gw.n
               : NULL;
}

int rw_wearacc_wheel_mean(const rw_wearacc *a, const int *wheels, size_t nw, int kind, double *out)
{
    const double *base = kind == 1 ? a->wheel_crack : a->wheel_depth;
    if (!base)
        return RW_ERROR(RW_EINPUT, "wheel mean: crack accumulators are off (rcf: false)");
    size_t cnt = wheels ? nw : (size_t)a->nw;
    if (cnt == 0)
        return RW_ERROR(RW_EINPUT, "wheel mean: no wheels listed");
    memset(out, 0, a->gw.n * sizeof *out);
    for (size_t k = 0; k < cnt; k++) {
        int w = wheels ? wheels[k] : (int)k;
        if (w < 0 || w >= a->nw)
            return RW_ERROR(RW_EINPUT, "wheel mean: wheel %d outside [0, %d)", w, a->nw);
        const double *restrict d = base + (size_t)w * a->gw.n;
        for (size_t i = 0; i < a->gw.n; i++)
            out[i] += d[i];
    }
    for (size_t i = 0; i < a->gw.n; i++)
        out[i] /= (double)cnt; /* 002 eq. 26: 1/N_w sum_j */
    return 0;
}

double rw_wearacc_represented_length(const rw_wearacc *a) { return a->st.represented_length; }

void rw_wearacc_get_stats(const rw_wearacc *a, rw_wearacc_stats *out)
{
    *out = a->st;
    out->cells += rw_fastsim_cells(a->ws);
}
