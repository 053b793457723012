/* railwear contact --wheel FILE --rail FILE — the contact patches of a wheelset on a
 * track from the real profiles: the rigid contact points (wrgeom.h), then per wheel
 * the patch of every point (Kik-Piotrowski, kp.h, or Hertz) with the wheel's approach
 * shared by its points (point k sits sep_k higher, wrgeom.h) and solved so that the
 * vertical components carry the wheel load (GSL Brent). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/chart.h"
#include "railwear/cliopt.h"
#include "railwear/commands.h"
#include "railwear/error.h"
#include "railwear/fsutil.h"
#include "railwear/gap.h"
#include "railwear/hertz.h"
#include "railwear/json.h"
#include "railwear/kp.h"
#include "railwear/profile.h"
#include "railwear/roots.h"
#include "railwear/wrgeom.h"

#define MAXP RW_WRGEOM_MAX_POINTS

typedef struct popts {
    const char *wheel, *rail, *maps;
    double y, yaw, load, inclination, gauge, flange_back, r0, E, nu;
    int strips, model, json;
    rw_kp_options kp;
} popts;

/* One point's patch on one wheel. */
typedef struct point_patch {
    const rw_wrgeom_point *g;
    rw_kp_patch *kp;   /* Kik-Piotrowski strips (model kp) */
    rw_hertz hz;       /* Hertz ellipse of the point (always, for comparison) */
    double N, approach;
    int loaded;
} point_patch;

typedef struct wheel_ctx {
    const popts *o;
    const rw_profile *wheel, *rail;
    const rw_wrgeom_side *side;
    rw_gap_ws *gap;
    point_patch pp[MAXP];
    double Estar;
} wheel_ctx;

enum {
    O_WHEEL = 1, O_RAIL, O_MODEL, O_REDUCTION_RULE, O_REDUCTION, O_Y, O_YAW, O_LOAD, O_INCLINATION, O_GAUGE,
    O_FLANGE_BACK, O_R0, O_E, O_NU, O_STRIPS, O_JSON, O_MAPS
};

static const rw_cli_option options[] = {
    {"wheel", 0, 1, O_WHEEL, "FILE", "wheel profile (both wheels)"},
    {"rail", 0, 1, O_RAIL, "FILE", "rail profile (both rails)"},
    {"model", 0, 1, O_MODEL, "NAME",
     "kik_piotrowski (default): patches from the gap between the real\nprofiles; hertz: one ellipse per point"},
    {"reduction-rule", 0, 1, O_REDUCTION_RULE, "R", "hertz_ratio (default) | fixed (one eps, [KP08])"},
    {"reduction", 0, 1, O_REDUCTION, "EPS", "eps of the fixed rule (0.55)"},
    {"y", 0, 1, O_Y, "MM", "lateral shift of the wheelset, positive to the left (0)"},
    {"yaw", 0, 1, O_YAW, "MRAD", "yaw angle, nose to the left (0)"},
    {"load", 0, 1, O_LOAD, "N", "vertical load of each wheel (10000)"},
    {"inclination", 0, 1, O_INCLINATION, "S", "rail cant as a slope (0.025; 0 when the rail file has it)"},
    {"gauge", 0, 1, O_GAUGE, "MM", "track gauge at 14 mm below the rail top (1435)"},
    {"flange-back", 0, 1, O_FLANGE_BACK, "MM", "distance of the wheels' inner faces (1360)"},
    {"r0", 0, 1, O_R0, "MM", "wheel radius at the reference circle (460)"},
    {"E", 0, 1, O_E, "PA", "Young's modulus of both bodies (2.1e11)"},
    {"nu", 0, 1, O_NU, "NU", "Poisson ratio of both bodies (0.28)"},
    {"strips", 0, 1, O_STRIPS, "N", "strips across a patch (40)"},
    {"json", 0, 0, O_JSON, NULL, "print JSON instead of text"},
    {"maps", 0, 1, O_MAPS, "DIR",
     "draw contact_patches.png there: the profiles with the patches,\nthe patch shapes and the pressure per strip"},
};

static const rw_cli_help help = RW_CLI_HELP_OF(
    "Usage: railwear contact --wheel FILE --rail FILE [options]\n"
    "\n"
    "The contact patches of a wheelset with the given wheel profile (both wheels) on a\n"
    "track with the given rail profile (both rails), at a lateral shift and a yaw: every\n"
    "contact point of each wheel, its patch and its share of the wheel load.\n"
    "\n",
    options,
    "\n"
    "Example (Manchester benchmark geometry, flange contact of the right wheel):\n"
    "  railwear contact --wheel S1002.prw --rail UIC60.prr --inclination 0 --y -7 --yaw -16.8\n");

/* The options into o: 0, 1 after the help, or the error. */
static int parse_opts(popts *o, int argc, char **argv)
{
    *o = (popts){.load = 1e4, .inclination = 0.025, .gauge = 1.435, .flange_back = 1.360, .r0 = 0.46,
                 .E = 2.1e11, .nu = 0.28, .strips = 40, .model = RW_CONTACT_KP, .kp = RW_KP_OPTIONS_INIT};
    const char *extra = NULL;
    rw_cli_parser p;
    rw_cli_begin(&p, &help, argc, argv);
    for (int id; (id = rw_cli_next_strict(&p)) != RW_CLI_END;) {
        const char *arg = p.value;
        double v = 0;
        switch (id) {
        case O_WHEEL: o->wheel = arg; break;
        case O_RAIL: o->rail = arg; break;
        case O_MAPS: o->maps = arg; break;
        case O_JSON: o->json = 1; break;
        case RW_CLI_HELP: return 1;
        case O_MODEL:
            if (strcmp(arg, "kik_piotrowski") == 0)
                o->model = RW_CONTACT_KP;
            else if (strcmp(arg, "hertz") == 0)
                o->model = RW_CONTACT_HERTZ;
            else
                return RW_ERROR(RW_EUSAGE, "--model: '%s' is neither kik_piotrowski nor hertz", arg);
            break;
        case O_REDUCTION_RULE:
            if (strcmp(arg, "hertz_ratio") == 0)
                o->kp.rule = RW_KP_HERTZ_RATIO;
            else if (strcmp(arg, "fixed") == 0)
                o->kp.rule = RW_KP_FIXED;
            else
                return RW_ERROR(RW_EUSAGE, "--reduction-rule: '%s' is neither hertz_ratio nor fixed", arg);
            break;
        case RW_CLI_ARG:
            if (!extra)
                extra = arg;
            break;
        case RW_CLI_UNKNOWN:
            return RW_ERROR(RW_EUSAGE, "unknown option or missing value: '%s'", p.text);
        default:
            RW_CHECK(rw_cli_parse_double(p.option->name, arg, &v));
            switch (id) {
            case O_REDUCTION: o->kp.reduction = v; break;
            case O_Y: o->y = v * 1e-3; break;
            case O_YAW: o->yaw = v * 1e-3; break;
            case O_LOAD: o->load = v; break;
            case O_INCLINATION: o->inclination = v; break;
            case O_GAUGE: o->gauge = v * 1e-3; break;
            case O_FLANGE_BACK: o->flange_back = v * 1e-3; break;
            case O_R0: o->r0 = v * 1e-3; break;
            case O_E: o->E = v; break;
            case O_NU: o->nu = v; break;
            default: o->strips = (int)v; break;
            }
        }
    }
    if (extra)
        return RW_ERROR(RW_EUSAGE, "unexpected argument '%s'", extra);
    if (!o->wheel || !o->rail)
        return RW_ERROR(RW_EUSAGE, "--wheel FILE and --rail FILE are both needed");
    if (!(o->load > 0) || o->strips < 2 || o->strips > 2000 || !(o->kp.reduction > 0 && o->kp.reduction <= 1))
        return RW_ERROR(RW_EUSAGE, "--load must be > 0, --strips in 2 .. 2000, --reduction in (0, 1]");
    return 0;
}

/* Hertz ellipse of a point (zero when its curvatures are not Hertzian). */
static void point_hertz(rw_hertz *h, const rw_wrgeom_point *g, double N, double Estar)
{
    double A, B;
    memset(h, 0, sizeof *h);
    if (rw_hertz_curvatures(&A, &B, g->rolling_radius, 1.0 / g->curv_wheel, 1.0 / g->curv_rail,
                            g->contact_angle) < 0 ||
        rw_hertz_solve(h, N, A, B, Estar) < 0)
        rw_error_clear();
}

/* Patch of point k for its own approach d (> 0); its normal force. */
static int point_at(wheel_ctx *w, int k, double d)
{
    point_patch *p = &w->pp[k];
    p->approach = d;
    p->N = 0.0;
    p->loaded = d > 0.0;
    if (!p->loaded)
        return 0;
    if (w->o->model == RW_CONTACT_HERTZ) {
        double A, B, K;
        if (rw_hertz_curvatures(&A, &B, p->g->rolling_radius, 1.0 / p->g->curv_wheel, 1.0 / p->g->curv_rail,
                                p->g->contact_angle) < 0 ||
            rw_hertz_stiffness(&K, A, B, w->Estar) < 0) {
            rw_error_clear();
            p->loaded = 0;
            return 0;
        }
        p->N = K * d * sqrt(d);
        return 0;
    }
    rw_gap_request rq = {w->wheel, w->rail, p->g->s_wheel, p->g->s_rail, p->g->rolling_radius,
                         p->g->contact_angle, 0.02e-3, 2.0 * d + 10e-6, 0.04, w->o->kp.prominence};
    rw_kp_gap gap;
    RW_CHECK(rw_gap_sample(w->gap, &rq, &gap));
    RW_CHECK(rw_kp_from_approach(p->kp, w->o->strips, &gap, d, w->Estar, &w->o->kp));
    p->N = p->kp->N;
    return 0;
}

/* Vertical load of the wheel carried at main-point approach d, minus the target. */
static int load_residual(void *ctx, double d, double *r)
{
    wheel_ctx *w = ctx;
    double Q = 0.0;
    for (int k = 0; k < w->side->n; k++) {
        RW_CHECK(point_at(w, k, d - w->side->p[k].separation));
        Q += w->pp[k].N * cos(w->side->p[k].contact_angle);
    }
    *r = Q - w->o->load;
    return 0;
}

/* The approach that carries the wheel load (bracket by doubling, then Brent). */
static int solve_wheel(wheel_ctx *w)
{
    double hi = 20e-6, r = NAN;
    int rc;
    while ((rc = load_residual(w, hi, &r)) == 0 && r < 0.0 && hi < 0.02)
        hi *= 2.0;
    if (rc < 0 || !(r >= 0.0))
        return RW_ERROR(RW_ENUMERIC, "no approach up to %g m carries the wheel load %g N", hi, w->o->load);
    const rw_bracket_tol tol = {1e-12, 1e-9, 0.0, 100};
    double d;
    rc = rw_root_brent(load_residual, w, 0.0, hi, &tol, &d, &r); /* leaves the patches of the root */
    if (rc == RW_BRACKET_NONE)
        return RW_ERROR(RW_ENUMERIC, "root bracket");
    RW_CHECK(rc);
    for (int k = 0; k < w->side->n; k++)
        point_hertz(&w->pp[k].hz, w->pp[k].g, w->pp[k].N > 0 ? w->pp[k].N : 1.0, w->Estar);
    return 0;
}

static double kp_max_xl(const rw_kp_patch *q)
{
    double m = 0.0;
    for (int j = 0; j < q->ny; j++)
        m = fmax(m, q->xl[j]);
    return m;
}

static void print_text(const wheel_ctx *w, int side)
{
    printf("%s wheel: load %.0f N\n", side ? "right" : "left", w->o->load);
    for (int k = 0; k < w->side->n; k++) {
        const point_patch *p = &w->pp[k];
        const rw_wrgeom_point *g = p->g;
        printf("  point %d: rail y %.2f mm, wheel y %.2f mm, angle %.2f deg, R %.2f mm, separation %.3f mm\n", k + 1,
               g->y_rail * 1e3, g->y_wheel * 1e3, g->contact_angle * 180 / M_PI, g->rolling_radius * 1e3,
               g->separation * 1e3);
        if (!p->loaded || !(p->N > 0)) {
            printf("    not loaded\n");
            continue;
        }
        printf("    N %.0f N (%.1f %% of the wheel's vertical load), approach %.4f mm\n", p->N,
               100 * p->N * cos(g->contact_angle) / w->o->load, p->approach * 1e3);
        if (w->o->model == RW_CONTACT_KP) {
            const rw_kp_patch *q = p->kp;
            printf("    patch: rail s %.2f .. %.2f mm, wheel s %.2f .. %.2f mm, width %.2f mm, length %.2f mm, "
                   "area %.2f mm2, p_max %.0f MPa\n", q->s_rail[0] * 1e3, q->s_rail[q->ny - 1] * 1e3,
                   q->s_wheel[0] * 1e3, q->s_wheel[q->ny - 1] * 1e3, (q->u_hi - q->u_lo) * 1e3,
                   2 * kp_max_xl(q) * 1e3, q->area * 1e6, q->p_max * 1e-6);
            printf("    angle across the patch %.2f .. %.2f deg, radius %.2f .. %.2f mm\n",
                   q->delta[0] * 180 / M_PI, q->delta[q->ny - 1] * 180 / M_PI, q->R[0] * 1e3, q->R[q->ny - 1] * 1e3);
        }
        if (p->hz.a > 0)
            printf("    Hertz at this N: a %.2f mm, b %.2f mm, area %.2f mm2, p0 %.0f MPa\n", p->hz.a * 1e3,
                   p->hz.b * 1e3, M_PI * p->hz.a * p->hz.b * 1e6, p->hz.p0 * 1e-6);
    }
}

static void print_json_wheel(rw_json *j, const wheel_ctx *w)
{
    rw_json_begin_object(j);
    rw_json_kv_number(j, "load_N", w->o->load);
    rw_json_key(j, "points");
    rw_json_begin_array(j);
    for (int k = 0; k < w->side->n; k++) {
        const point_patch *p = &w->pp[k];
        rw_json_begin_object(j);
        rw_json_kv_number(j, "y_rail_mm", p->g->y_rail * 1e3);
        rw_json_kv_number(j, "y_wheel_mm", p->g->y_wheel * 1e3);
        rw_json_kv_number(j, "contact_angle_rad", p->g->contact_angle);
        rw_json_kv_number(j, "rolling_radius_mm", p->g->rolling_radius * 1e3);
        rw_json_kv_number(j, "separation_mm", p->g->separation * 1e3);
        rw_json_kv_number(j, "N", p->loaded ? p->N : 0.0);
        rw_json_kv_number(j, "load_share", p->loaded ? p->N * cos(p->g->contact_angle) / w->o->load : 0.0);
        rw_json_kv_number(j, "approach_mm", p->approach * 1e3);
        if (p->loaded && p->N > 0 && w->o->model == RW_CONTACT_KP) {
            const rw_kp_patch *q = p->kp;
            rw_json_kv_number(j, "p_max_MPa", q->p_max * 1e-6);
            rw_json_kv_number(j, "area_mm2", q->area * 1e6);
            rw_json_kv_number(j, "width_mm", (q->u_hi - q->u_lo) * 1e3);
            rw_json_kv_number(j, "length_mm", 2 * kp_max_xl(q) * 1e3);
            rw_json_kv_number(j, "s_rail_from_mm", q->s_rail[0] * 1e3);
            rw_json_kv_number(j, "s_rail_to_mm", q->s_rail[q->ny - 1] * 1e3);
        }
        if (p->hz.a > 0) {
            rw_json_kv_number(j, "hertz_a_mm", p->hz.a * 1e3);
            rw_json_kv_number(j, "hertz_b_mm", p->hz.b * 1e3);
            rw_json_kv_number(j, "hertz_p0_MPa", p->hz.p0 * 1e-6);
        }
        rw_json_end_object(j);
    }
    rw_json_end_array(j);
    rw_json_end_object(j);
}

/* The placement of the wheel on the rail at the wheel's main point. */
static rw_gap_request main_placement(const wheel_ctx *w)
{
    const rw_wrgeom_point *g = &w->side->p[0];
    rw_gap_request rq = {w->wheel, w->rail, g->s_wheel, g->s_rail, g->rolling_radius, g->contact_angle,
                         1e-4, 1e-4, 0.04, 2e-6};
    return rq;
}

/* Row 1: both profiles around the contact, the wheel placed on the rail at its main
 * point, each patch as a thick segment on the rail; row 2: the patch shapes (half-length
 * over the rail arc length); row 3: peak pressure per strip. */
static int draw_profiles(rw_chart_axes *ax, const wheel_ctx *w)
{
    const size_t n = 600;
    double *buf = malloc(4 * n * sizeof *buf);
    if (!buf)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    double *ry = buf, *rz = buf + n, *wy = buf + 2 * n, *wz = buf + 3 * n;
    const rw_wrgeom_point *g = &w->side->p[0];
    double yc, zc, Lr = rw_profile_length(w->rail), Lw = rw_profile_length(w->wheel);
    rw_profile_eval(w->rail, g->s_rail, &yc, &zc, NULL, NULL, NULL);
    rw_gap_request rq = main_placement(w);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / (double)(n - 1);
        rw_profile_eval(w->rail, t * Lr, &ry[i], &rz[i], NULL, NULL, NULL);
        rw_gap_place_wheel(&rq, t * Lw, &wy[i], &wz[i]);
        ry[i] *= 1e3;
        rz[i] *= 1e3;
        wy[i] *= 1e3;
        wz[i] *= 1e3;
    }
    rw_chart_style st = RW_CHART_STYLE_INIT;
    st.color = (rw_color){90, 90, 90, 255};
    st.line_width = 1.5;
    st.label = "rail";
    int rc = rw_chart_line(ax, (int)n, ry, rz, &st);
    st.dash = RW_DASH_DASHED;
    st.label = "wheel";
    if (rc == 0)
        rc = rw_chart_line(ax, (int)n, wy, wz, &st);
    rw_chart_axes_xlim(ax, yc * 1e3 - 15.0, yc * 1e3 + 15.0);
    rw_chart_axes_ylim(ax, zc * 1e3 - 6.0, zc * 1e3 + 6.0);
    free(buf);
    return rc;
}

static int draw_side(rw_chart *ch, const wheel_ctx *w, int side)
{
    rw_chart_axes *ax[3];
    for (int r = 0; r < 3; r++)
        RW_CHECK(rw_chart_grid_axes(ch, &ax[r], 3, 2, r, side));
    char title[96];
    snprintf(title, sizeof title, "%s wheel on its rail", side ? "right" : "left");
    RW_CHECK(rw_chart_axes_labels(ax[0], title, "rail y [mm]", "rail z [mm]"));
    RW_CHECK(rw_chart_axes_labels(ax[1], "patch shapes", "rail arc length s [mm]", "x [mm]"));
    RW_CHECK(rw_chart_axes_labels(ax[2], "pressure along the patch", "rail arc length s [mm]",
                                  "peak pressure of the strip [MPa]"));
    RW_CHECK(draw_profiles(ax[0], w));
    double *bx = malloc(4 * (size_t)w->o->strips * sizeof *bx);
    if (!bx)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    int rc = 0;
    for (int k = 0; k < w->side->n && rc == 0; k++) {
        const point_patch *p = &w->pp[k];
        if (!p->loaded || !(p->N > 0) || w->o->model != RW_CONTACT_KP)
            continue;
        const rw_kp_patch *q = p->kp;
        int m = q->ny;
        double *py = bx, *pz = bx + m, *up = bx + 2 * m, *lo = bx + 3 * m;
        for (int j = 0; j < m; j++) {
            double yy, zz;
            rw_profile_eval(w->rail, q->s_rail[j], &yy, &zz, NULL, NULL, NULL);
            py[j] = yy * 1e3;
            pz[j] = zz * 1e3;
        }
        rw_chart_style ps = RW_CHART_STYLE_INIT;
        ps.color = rw_chart_palette(k + 1);
        ps.line_width = 6.0;
        char lab[64];
        snprintf(lab, sizeof lab, "patch %d: %.0f N, %.0f MPa", k + 1, p->N, q->p_max * 1e-6);
        ps.label = lab;
        rc = rw_chart_line(ax[0], m, py, pz, &ps);
        for (int j = 0; j < m; j++) {
            py[j] = q->s_rail[j] * 1e3;
            up[j] = q->xl[j] * 1e3;
            lo[j] = -q->xl[j] * 1e3;
            pz[j] = q->pk[j] * 1e-6;
        }
        ps.line_width = 2.5;
        ps.label = NULL;
        if (rc == 0)
            rc = rw_chart_line(ax[1], m, py, up, &ps);
        if (rc == 0)
            rc = rw_chart_line(ax[1], m, py, lo, &ps);
        if (rc == 0)
            rc = rw_chart_line(ax[2], m, py, pz, &ps);
    }
    rw_chart_legend(ax[0], RW_LEGEND_LOWER_RIGHT);
    free(bx);
    return rc;
}

static int write_maps(const char *dir, const wheel_ctx w[2], const popts *o)
{
    RW_CHECK(rw_mkdir_p(dir));
    char path[4096];
    RW_CHECK(rw_path_join(path, sizeof path, dir, "contact_patches.png"));
    rw_chart *ch = NULL;
    RW_CHECK(rw_chart_new(&ch, 1600, 1500));
    char title[160];
    snprintf(title, sizeof title, "%s contact patches, y = %.2f mm, yaw = %.2f mrad, %.0f N per wheel",
             o->model == RW_CONTACT_KP ? "Kik-Piotrowski" : "Hertz", o->y * 1e3, o->yaw * 1e3, o->load);
    int rc = rw_chart_title(ch, title);
    for (int s = 0; s < 2 && rc == 0; s++)
        rc = draw_side(ch, &w[s], s);
    if (rc == 0)
        rc = rw_chart_render(ch);
    if (rc == 0)
        rc = rw_chart_save(ch, path);
    rw_chart_free(ch);
    if (rc == 0)
        fprintf(stderr, "maps: %s\n", path);
    return rc;
}

int rw_contact_profiles_run(int argc, char **argv)
{
    popts o;
    int rc = parse_opts(&o, argc, argv);
    if (rc)
        return rc < 0 ? rc : 0;
    rw_profile *wp = NULL, *rp = NULL;
    rw_wrgeom *g = NULL;
    wheel_ctx w[2];
    memset(w, 0, sizeof w);
    RW_TRY(rw_profile_load(&wp, o.wheel, RW_PROFILE_WHEEL));
    RW_TRY(rw_profile_load(&rp, o.rail, RW_PROFILE_RAIL));
    rw_wrgeom_params par = RW_WRGEOM_PARAMS_INIT;
    par.inclination = o.inclination;
    par.gauge = o.gauge;
    par.flange_back = o.flange_back;
    par.r0_left = par.r0_right = o.r0;
    RW_TRY(rw_wrgeom_new(&g, wp, wp, rp, rp, &par));
    rw_wrgeom_state st;
    RW_TRY(rw_wrgeom_solve(g, o.y, o.yaw, &st));
    rw_elastic el;
    RW_TRY(rw_hertz_elastic(&el, o.E, o.nu, o.E, o.nu));
    for (int s = 0; s < 2; s++) {
        w[s] = (wheel_ctx){.o = &o, .wheel = wp, .rail = rp, .side = &st.side[s], .Estar = el.Estar};
        w[s].gap = rw_gap_ws_new(4000);
        if (!w[s].gap) {
            rc = rw_error_code();
            goto cleanup;
        }
        for (int k = 0; k < st.side[s].n; k++) {
            w[s].pp[k].g = &st.side[s].p[k];
            w[s].pp[k].kp = rw_kp_patch_new(o.strips);
            if (!w[s].pp[k].kp) {
                rc = rw_error_code();
                goto cleanup;
            }
        }
        rc = solve_wheel(&w[s]);
        if (rc < 0) {
            rw_error_prefix("%s wheel: ", s ? "right" : "left");
            goto cleanup;
        }
    }
    if (o.json) {
        rw_json j;
        rw_json_init(&j, stdout, 2);
        rw_json_begin_object(&j);
        rw_json_kv_string(&j, "model", o.model == RW_CONTACT_KP ? "kik_piotrowski" : "hertz");
        rw_json_kv_number(&j, "y_mm", o.y * 1e3);
        rw_json_kv_number(&j, "yaw_mrad", o.yaw * 1e3);
        rw_json_kv_number(&j, "roll_rad", st.roll);
        rw_json_key(&j, "left");
        print_json_wheel(&j, &w[0]);
        rw_json_key(&j, "right");
        print_json_wheel(&j, &w[1]);
        rw_json_end_object(&j);
        RW_TRY(rw_json_finish(&j));
    } else {
        printf("wheelset y = %.2f mm, yaw = %.2f mrad: roll %.3f mrad, rolling radius difference %.3f mm, "
               "%s contact\n", o.y * 1e3, o.yaw * 1e3, st.roll * 1e3, st.dr * 1e3,
               o.model == RW_CONTACT_KP ? "Kik-Piotrowski" : "Hertz");
        print_text(&w[0], 0);
        print_text(&w[1], 1);
    }
    if (o.maps)
        RW_TRY(write_maps(o.maps, w, &o));
cleanup:
    for (int s = 0; s < 2; s++) {
        rw_gap_ws_free(w[s].gap);
        for (int k = 0; k < MAXP; k++)
            rw_kp_patch_free(w[s].pp[k].kp);
    }
    rw_wrgeom_free(g);
    rw_profile_free(wp);
    rw_profile_free(rp);
    return rc;
}
