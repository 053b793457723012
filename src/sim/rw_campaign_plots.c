/* railwear — the standard figures of a campaign (PNG files in plots/), drawn from the
 * files the campaign wrote (so a resumed run plots every step too). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/chart.h"
#include "railwear/csv.h"
#include "railwear/error.h"
#include "railwear/figures.h"
#include "railwear/fsutil.h"
#include "railwear/log.h"
#include "railwear/profile.h"
#include "railwear/rcf.h"
#include "rw_campaign_plots.h"

#define PL_PATH 4096
#define PL_MAX_CURVES 64

/* A growing set of curves read from files. */
typedef struct curves {
    int n;
    int npts[PL_MAX_CURVES];
    double *x[PL_MAX_CURVES], *y[PL_MAX_CURVES];
    double km[PL_MAX_CURVES];
} curves;

static void curves_free(curves *c)
{
    for (int k = 0; k < c->n; k++) {
        free(c->x[k]);
        free(c->y[k]);
    }
    c->n = 0;
}

static int curves_add(curves *c, const double *x, const double *y, size_t n, double scale, double km)
{
    if (c->n >= PL_MAX_CURVES || n == 0)
        return 0;
    int k = c->n;
    c->x[k] = malloc(n * sizeof(double));
    c->y[k] = malloc(n * sizeof(double));
    if (!c->x[k] || !c->y[k]) {
        free(c->x[k]);
        free(c->y[k]);
        return RW_ERROR(RW_ENOMEM, "out of memory");
    }
    for (size_t i = 0; i < n; i++) {
        c->x[k][i] = x[i] * scale;
        c->y[k][i] = y[i] * scale;
    }
    c->npts[k] = (int)n;
    c->km[k] = km;
    c->n++;
    return 0;
}

static int curves_add_profile_file(curves *c, const char *path, rw_profile_kind kind, double km)
{
    rw_profile *p = NULL;
    RW_CHECK(rw_profile_load(&p, path, kind));
    int rc = curves_add(c, rw_profile_y(p), rw_profile_z(p), rw_profile_n(p), 1e3, km);
    rw_profile_free(p);
    return rc;
}

static rw_fig_curve_set curve_set(const curves *c)
{
    rw_fig_curve_set s = {c->n, c->npts, (const double *const *)c->x, (const double *const *)c->y, c->km, NULL};
    return s;
}

/* Two columns of a step's CSV as a curve (x column, y column by name). */
static int curves_add_csv(curves *c, const char *path, const char *xcol, const char *ycol, double km)
{
    rw_csv_table t;
    RW_CHECK(rw_csv_read(path, 2, &t));
    long ix = rw_csv_column(&t, xcol), iy = rw_csv_column(&t, ycol);
    int rc = 0;
    if (ix < 0 || iy < 0) {
        rc = RW_ERROR(RW_EINTERNAL, "%s: no column %s or %s", path, xcol, ycol);
    } else {
        double *x = malloc(t.nrows * sizeof(double)), *y = malloc(t.nrows * sizeof(double));
        if (!x || !y) {
            rc = RW_ERROR(RW_ENOMEM, "out of memory");
        } else {
            for (size_t i = 0; i < t.nrows; i++) {
                x[i] = rw_csv_at(&t, i, (size_t)ix);
                y[i] = rw_csv_at(&t, i, (size_t)iy);
            }
            rc = curves_add(c, x, y, t.nrows, 1.0, km);
        }
        free(x);
        free(y);
    }
    rw_csv_free(&t);
    return rc;
}

static int plot_path(char *out, const rw_campaign *cp, const char *name)
{
    char rel[256];
    snprintf(rel, sizeof rel, "plots/%s", name);
    return rw_path_join(out, PL_PATH, cp->out_dir, rel);
}

static int finish_plot(const char *path, int rc)
{
    if (rc == 0)
        return rw_registry_add(path);
    return rc;
}

/* ---- the reported wheel over rail step 1 ---------------------------------------------- */

/* Its curves from the step files: the profiles (the new one first, then every step's
 * when they are written), the cumulative wear and the crack depth over y.  With more
 * steps than a figure holds curves, every stride-th step and the last are drawn. */
static int gather_wheel(const rw_campaign *cp, const char *wname, curves *prof, curves *wear, curves *crack)
{
    char file[PL_PATH], rel[256], col[64];
    size_t n1 = 0;
    while (n1 < cp->nsteps && cp->steps[n1].rail_step == 1)
        n1++;
    const size_t stride = 1 + (n1 > 0 ? (n1 - 1) / (PL_MAX_CURVES - 1) : 0);
    RW_CHECK(rw_path_join(file, PL_PATH, cp->out_dir, "profiles/wheel_new.txt"));
    RW_CHECK(curves_add_profile_file(prof, file, RW_PROFILE_WHEEL, 0.0));
    for (size_t k = 0; k < n1; k++) {
        const rw_step_record *r = &cp->steps[k];
        if ((k + 1) % stride != 0 && k + 1 != n1)
            continue;
        snprintf(rel, sizeof rel, "steps/r%02d_w%02d/wheel_%s.txt", r->rail_step, r->wheel_step, wname);
        RW_CHECK(rw_path_join(file, PL_PATH, cp->out_dir, rel));
        if (cp->c->output.profiles_csv)
            RW_CHECK(curves_add_profile_file(prof, file, RW_PROFILE_WHEEL, r->mileage_km));
        snprintf(rel, sizeof rel, "steps/r%02d_w%02d/wear.csv", r->rail_step, r->wheel_step);
        RW_CHECK(rw_path_join(file, PL_PATH, cp->out_dir, rel));
        snprintf(col, sizeof col, "wear_%s_mm", wname);
        RW_CHECK(curves_add_csv(wear, file, "y_mm", col, r->mileage_km));
        snprintf(col, sizeof col, "crack_%s_mm", wname);
        RW_CHECK(curves_add_csv(crack, file, "y_mm", col, r->mileage_km));
    }
    return 0;
}

static int plot_wheel_profiles(const rw_campaign *cp, const char *wname, const curves *prof)
{
    char path[PL_PATH], title[256];
    rw_fig_wheel_profiles_data d = {0};
    d.profiles = curve_set(prof);
    d.zoom_y0_mm = 1;
    d.zoom_y1_mm = 0;
    snprintf(title, sizeof title, "%s: wheel profile evolution, %s (rail step 1)", cp->c->name, wname);
    d.title = title;
    RW_CHECK(plot_path(path, cp, "wheel_profiles.png"));
    return finish_plot(path, rw_figure_wheel_profiles(path, &d));
}

/* A depth figure (figures.h: wear or crack depth) of the curves c into plots/png. */
static int plot_depth(const rw_campaign *cp, const char *png, const curves *c, const char *subject,
                      const char *colour_label, const char *title,
                      int (*draw)(const char *, const rw_fig_depth_data *))
{
    char path[PL_PATH];
    rw_fig_depth_data d = {0};
    d.steps = curve_set(c);
    d.steps.colour_label = colour_label;
    d.subject = subject;
    d.critical_mm = NAN;
    d.title = title;
    RW_CHECK(plot_path(path, cp, png));
    return finish_plot(path, draw(path, &d));
}

static int plot_wheel_wear(const rw_campaign *cp, const char *wname, const curves *wear)
{
    char title[256];
    snprintf(title, sizeof title, "%s: cumulative wheel wear depth, %s", cp->c->name, wname);
    return plot_depth(cp, "wheel_wear.png", wear, "wheel", NULL, title, rw_figure_wear_depth);
}

static int plot_wheel_crack(const rw_campaign *cp, const char *wname, const curves *crack)
{
    char title[256];
    snprintf(title, sizeof title, "%s: RCF crack depth (net of wear), %s", cp->c->name, wname);
    return plot_depth(cp, "wheel_crack.png", crack, "wheel", NULL, title, rw_figure_crack_depth);
}

/* 3-D wear surface over the lateral coordinate and the mileage (the new wheel's zero
 * first): the bins whose y increases are kept (the flange back, where y turns, carries
 * no wear); nothing drawn with fewer than three. */
static int plot_wear_surface(const rw_campaign *cp, const char *wname, const curves *wear)
{
    char path[PL_PATH], title[256];
    int rc = 0, nl0 = wear->npts[0], nm = wear->n + 1, nl = 0;
    int *keep = malloc((size_t)nl0 * sizeof(int));
    double *surf = calloc((size_t)nl0 * (size_t)nm, sizeof(double));
    double *km = calloc((size_t)nm, sizeof(double));
    double *ys = malloc((size_t)nl0 * sizeof(double));
    if (!surf || !km || !keep || !ys) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    for (int i = 0; i < nl0; i++)
        if (nl == 0 || wear->x[0][i] > ys[nl - 1]) {
            keep[nl] = i;
            ys[nl++] = wear->x[0][i];
        }
    for (int j = 0; j < wear->n; j++) {
        km[j + 1] = wear->km[j];
        for (int i = 0; i < nl; i++)
            surf[(size_t)(j + 1) * (size_t)nl + (size_t)i] = keep[i] < wear->npts[j] ? wear->y[j][keep[i]] : 0.0;
    }
    if (nl > 2) {
        rw_fig_wear_surface_data d = {0};
        d.n_lateral = nl;
        d.n_mileage = nm;
        d.y_mm = ys;
        d.mileage_km = km;
        d.depth_mm = surf;
        d.subject = "wheel";
        snprintf(title, sizeof title, "%s: wheel wear over mileage, %s", cp->c->name, wname);
        d.title = title;
        RW_TRY(plot_path(path, cp, "wheel_wear_surface.png"));
        RW_TRY(finish_plot(path, rw_figure_wear_surface(path, &d)));
    }
cleanup:
    free(keep);
    free(surf);
    free(km);
    free(ys);
    return rc;
}

/* Reference dimensions of the reported wheel against the mileage of rail step 1, with
 * the measurements (Hb, Lbe, Qr) where the case has them; the dimensions that do not
 * apply to the new wheel are left out. */
static int plot_refdims(const rw_campaign *cp, const char *wname, const rw_campaign_results *res)
{
    static const char *const names[6] = {"Hb flange height", "Lbe flange thickness", "Qr flange steepness",
                                          "Sh flange height", "Sd flange thickness", "qR flange slope"};
    char path[PL_PATH], title[256];
    const rw_csv_table *mt = &res->measured;
    const size_t *mc = res->measured_col;
    int rc = 0, ns = 1, nq = 0;
    for (size_t k = 0; k < cp->nsteps && cp->steps[k].rail_step == 1; k++)
        ns++;
    double *mkm = NULL, *mv = NULL;
    double *sim = calloc((size_t)ns * 7, sizeof(double)); /* mileage, then the six dimensions */
    if (!sim) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    for (int k = 0; k < ns; k++) {
        const rw_refdims *rd = k == 0 ? &cp->refdims_new : &cp->steps[k - 1].wheels[cp->report_wheel].dims;
        sim[k] = k == 0 ? 0.0 : cp->steps[k - 1].mileage_km;
        const double v[6] = {rd->Hb, rd->Lbe, rd->Qr, rd->Sh, rd->Sd, rd->qR};
        for (int q = 0; q < 6; q++)
            sim[(size_t)(q + 1) * (size_t)ns + (size_t)k] = v[q] * 1e3;
    }
    if (res->have_measured) {
        mkm = calloc(mt->nrows, sizeof(double));
        mv = calloc(3 * mt->nrows, sizeof(double));
        if (mkm && mv)
            for (size_t i = 0; i < mt->nrows; i++) {
                mkm[i] = rw_csv_at(mt, i, mc[0]);
                for (int c = 0; c < 3; c++)
                    mv[(size_t)c * mt->nrows + i] = rw_csv_at(mt, i, mc[c + 1]);
            }
    }
    rw_fig_refdim q[6];
    for (int k = 0; k < 6; k++) {
        const double *vals = sim + (size_t)(k + 1) * (size_t)ns;
        if (!isfinite(vals[0]))
            continue;
        memset(&q[nq], 0, sizeof q[nq]);
        q[nq].name = names[k];
        q[nq].unit = "mm";
        q[nq].n_sim = ns;
        q[nq].sim_mileage_km = sim;
        q[nq].sim_value = vals;
        q[nq].limit_lo = q[nq].limit_hi = NAN;
        if (k < 3 && res->have_measured && mkm && mv) {
            q[nq].n_meas = (int)mt->nrows;
            q[nq].meas_mileage_km = mkm;
            q[nq].meas_value = mv + (size_t)k * mt->nrows;
        }
        nq++;
    }
    if (nq > 0) {
        rw_fig_refdims_data d = {0};
        d.n_quantities = nq;
        d.q = q;
        snprintf(title, sizeof title, "%s: reference dimensions of %s vs mileage%s", cp->c->name, wname,
                 res->have_measured ? " (markers: measured)" : "");
        d.title = title;
        RW_TRY(plot_path(path, cp, "refdims.png"));
        RW_TRY(finish_plot(path, rw_figure_refdims(path, &d)));
    }
cleanup:
    free(mkm);
    free(mv);
    free(sim);
    return rc;
}

/* The contact-point distribution of the reported wheel in step `step`
 * (contact_points.csv) into wv[RW_HIST_N]; 0 where the file has no such wheel. */
static int read_contact_points(const rw_campaign *cp, const char *wname, const rw_step_record *r, double *wv)
{
    char file[PL_PATH], rel[256];
    snprintf(rel, sizeof rel, "steps/r%02d_w%02d/contact_points.csv", r->rail_step, r->wheel_step);
    RW_CHECK(rw_path_join(file, PL_PATH, cp->out_dir, rel));
    rw_csv_table t;
    RW_CHECK(rw_csv_read(file, 2, &t));
    long col = rw_csv_column(&t, wname);
    for (size_t b = 0; b < RW_HIST_N; b++)
        wv[b] = (col >= 0 && b < t.nrows) ? rw_csv_at(&t, b, (size_t)col) : 0.0;
    rw_csv_free(&t);
    return 0;
}

/* Contact points on the reported wheel in the first and the last step, over its new
 * profile (prof: the first curve). */
static int plot_contact_points(const rw_campaign *cp, const char *wname, const curves *prof)
{
    char path[PL_PATH], title[256];
    rw_fig_contact_set sets[2];
    double ybin[RW_HIST_N];
    double w0[RW_HIST_N], w1[RW_HIST_N];
    int nsets = 0;
    for (int b = 0; b < RW_HIST_N; b++)
        ybin[b] = (RW_HIST_Y0 + ((double)b + 0.5) * RW_HIST_DY) * 1e3;
    size_t pick[2] = {0, cp->nsteps - 1};
    for (int k = 0; k < 2 && k < (int)cp->nsteps; k++) {
        if (k == 1 && pick[1] == pick[0])
            break;
        double *wv = k == 0 ? w0 : w1;
        RW_CHECK(read_contact_points(cp, wname, &cp->steps[pick[k]], wv));
        sets[nsets].name = k == 0 ? "first wheel step" : "last wheel step";
        sets[nsets].n = RW_HIST_N;
        sets[nsets].y_mm = ybin;
        sets[nsets].weight = wv;
        nsets++;
    }
    rw_fig_contact_dist_data d = {0};
    d.n_sets = nsets;
    d.sets = sets;
    d.bin_mm = 1.0;
    if (prof->n > 0 && prof->npts[0] > 1) {
        d.y_lo_mm = prof->x[0][0];
        d.y_hi_mm = prof->x[0][prof->npts[0] - 1];
    }
    d.n_profile = prof->n > 0 ? prof->npts[0] : 0;
    d.profile_y_mm = prof->n > 0 ? prof->x[0] : NULL;
    d.profile_z_mm = prof->n > 0 ? prof->y[0] : NULL;
    snprintf(title, sizeof title, "%s: contact points on the %s wheel (share of travelled distance)", cp->c->name,
             wname);
    d.title = title;
    RW_CHECK(plot_path(path, cp, "contact_points.png"));
    return finish_plot(path, rw_figure_contact_distribution(path, &d));
}

/* ---- shakedown map of the reported wheel --------------------------------------------------
 * The (mu_eff, p0/k) distribution of every wheel step of rail step 1 (shakedown_map.csv),
 * weighted by the mileage each step represents (km_step), with the limits the regions of
 * rcf.h use: surface ratchetting above FI_surf = 0, i.e. p0/k = 1/mu_eff (Johnson's surface
 * limit), and the subsurface limit p0/k = L (4 for line contact, damage.subsurface_limit)
 * up to where it meets that curve (mu_eff = 1/L). */
enum { SD_NM = RW_RCF_MU_NBINS, SD_NL = RW_RCF_LOAD_NBINS, SD_NCURVE = 200 };

/* The mileage-weighted cells dens[SD_NL][SD_NM] of the reported wheel over the steps of
 * rail step 1 that have a map, their number and the mileage they represent. */
static int shakedown_gather(const rw_campaign *cp, const char *wname, double *dens, int *nsteps, double *km_total)
{
    char file[PL_PATH], rel[256];
    *nsteps = 0;
    *km_total = 0.0;
    for (size_t k = 0; k < cp->nsteps && cp->steps[k].rail_step == 1; k++) {
        const rw_step_record *r = &cp->steps[k];
        snprintf(rel, sizeof rel, "steps/r%02d_w%02d/shakedown_map.csv", r->rail_step, r->wheel_step);
        RW_CHECK(rw_path_join(file, PL_PATH, cp->out_dir, rel));
        rw_csv_table t;
        if (rw_csv_read(file, 3, &t) < 0)
            continue; /* rcf off in that step's run, or no contact at all */
        long cm = rw_csv_column(&t, "mu_eff_lo"), cl = rw_csv_column(&t, "p0_k_lo"), cw = rw_csv_column(&t, wname);
        if (cm >= 0 && cl >= 0 && cw >= 0) {
            for (size_t i = 0; i < t.nrows; i++) {
                long im = lround(rw_csv_at(&t, i, (size_t)cm) / RW_RCF_MU_STEP);
                long il = lround(rw_csv_at(&t, i, (size_t)cl) / RW_RCF_LOAD_STEP);
                if (im >= 0 && im < SD_NM && il >= 0 && il < SD_NL)
                    dens[(size_t)il * SD_NM + (size_t)im] += r->km_step * rw_csv_at(&t, i, (size_t)cw);
            }
            *km_total += r->km_step;
            (*nsteps)++;
        }
        rw_csv_free(&t);
    }
    return 0;
}

/* The map drawn from the cells: log10 of the share of the mileage per cell over five
 * decades (empty cells white), the panel the occupied cells with a margin, at least the
 * corner where the limits meet, and the two limits. */
static int shakedown_draw(const rw_campaign *cp, const char *wname, const double *dens, int nsteps,
                          double km_total)
{
    char path[PL_PATH], title[256], cbar[128], lab[96];
    int rc = 0;
    rw_chart *ch = NULL;
    double *v = malloc((size_t)SD_NM * SD_NL * sizeof(double));
    if (!v) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    double vmax = -INFINITY;
    for (size_t i = 0; i < (size_t)SD_NM * SD_NL; i++) {
        double s = dens[i] / km_total;
        v[i] = s > 0.0 ? log10(s) : NAN;
        if (s > 0.0)
            vmax = fmax(vmax, v[i]);
    }
    vmax = ceil(vmax);
    int im_hi = 0, il_hi = 0;
    for (int j = 0; j < SD_NL; j++)
        for (int i = 0; i < SD_NM; i++)
            if (dens[(size_t)j * SD_NM + (size_t)i] > 0.0) {
                im_hi = i > im_hi ? i : im_hi;
                il_hi = j > il_hi ? j : il_hi;
            }
    double vmin = vmax - 5.0;
    for (size_t i = 0; i < (size_t)SD_NM * SD_NL; i++)
        if (isfinite(v[i]) && v[i] < vmin)
            v[i] = vmin;
    double xm[SD_NM], yl[SD_NL];
    for (int i = 0; i < SD_NM; i++)
        xm[i] = (i + 0.5) * RW_RCF_MU_STEP;
    for (int j = 0; j < SD_NL; j++)
        yl[j] = (j + 0.5) * RW_RCF_LOAD_STEP;

    RW_TRY(rw_chart_new(&ch, 1600, 1000));
    snprintf(title, sizeof title, "%s: shakedown map of the %s wheel (rail step 1, %d wheel step%s, %.0f km)",
             cp->c->name, wname, nsteps, nsteps == 1 ? "" : "s", km_total);
    RW_TRY(rw_chart_title(ch, title));
    rw_chart_axes *ax;
    RW_TRY(rw_chart_add_axes(ch, &ax, 0, 0, 1, 1));
    RW_TRY(rw_chart_axes_labels(ax, "below both limits: elastic or elastic shakedown; colour: share of the "
                                    "running weighted by the mileage of each step",
                                "traction coefficient \xce\xbc_eff = |(Fx, Fy)| / N",
                                "load factor p\xe2\x82\x80 / k"));
    double xhi =
        fmin(SD_NM * RW_RCF_MU_STEP, fmax(0.5, ceil(((im_hi + 1) * RW_RCF_MU_STEP + 0.05) * 10.0) / 10.0));
    double yhi =
        fmin(SD_NL * RW_RCF_LOAD_STEP, fmax(8.0, 2.0 * ceil(((il_hi + 1) * RW_RCF_LOAD_STEP + 1.0) / 2.0)));
    rw_chart_axes_xlim(ax, 0.0, xhi);
    rw_chart_axes_ylim(ax, 0.0, yhi);
    RW_TRY(rw_chart_heatmap(ax, SD_NM, SD_NL, xm, yl, v, RW_CMAP_VIRIDIS, vmin, vmax));
    snprintf(cbar, sizeof cbar, "share of the mileage per cell (%.2g x %.2g), log\xe2\x82\x81\xe2\x82\x80",
             RW_RCF_MU_STEP, RW_RCF_LOAD_STEP);
    RW_TRY(rw_chart_colorbar(ax, RW_CMAP_VIRIDIS, vmin, vmax, cbar));

    double L = cp->c->damage.subsurface_limit > 0 ? cp->c->damage.subsurface_limit : RW_SHAKEDOWN_SUBSURFACE_LIMIT;
    double cx[SD_NCURVE], cy[SD_NCURVE];
    double mu0 = 1.0 / yhi; /* where 1/mu leaves the top of the panel */
    for (int i = 0; i < SD_NCURVE; i++) {
        cx[i] = mu0 + (xhi - mu0) * i / (SD_NCURVE - 1.0);
        cy[i] = 1.0 / cx[i];
    }
    rw_chart_style st = RW_CHART_STYLE_INIT;
    st.color = (rw_color){200, 30, 30, 255};
    st.line_width = 3.5;
    st.label = "FI_surf = 0 (p\xe2\x82\x80/k = 1/\xce\xbc_eff): surface ratchetting above";
    RW_TRY(rw_chart_line(ax, SD_NCURVE, cx, cy, &st));
    double sx[2] = {0.0, 1.0 / L}, sy[2] = {L, L};
    snprintf(lab, sizeof lab, "p\xe2\x82\x80/k = %g: subsurface flow above (left of the curve)", L);
    st.color = (rw_color){20, 20, 20, 255};
    st.dash = RW_DASH_DASHED;
    st.label = lab;
    RW_TRY(rw_chart_line(ax, 2, sx, sy, &st));
    rw_chart_legend(ax, RW_LEGEND_UPPER_RIGHT);
    RW_TRY(plot_path(path, cp, "shakedown_map.png"));
    RW_TRY(finish_plot(path, rw_chart_save(ch, path)));
cleanup:
    rw_chart_free(ch);
    free(v);
    return rc;
}

/* The shakedown map, when some step of rail step 1 ran with contacts. */
static int plot_shakedown_map(const rw_campaign *cp, const char *wname)
{
    int rc = 0, nsteps = 0;
    double km_total = 0.0;
    double *dens = calloc((size_t)SD_NM * SD_NL, sizeof(double));
    if (!dens)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    RW_TRY(shakedown_gather(cp, wname, dens, &nsteps, &km_total));
    if (nsteps > 0 && km_total > 0.0)
        RW_TRY(shakedown_draw(cp, wname, dens, nsteps, km_total));
cleanup:
    free(dens);
    return rc;
}

/* ---- the left rail over the rail steps --------------------------------------------------- */

/* Its profiles (the new one first) and cumulative wear, coloured by thousands of
 * vehicle passes. */
static int gather_rail(const rw_campaign *cp, curves *prof, curves *wear)
{
    char file[PL_PATH], rel[256];
    RW_CHECK(rw_path_join(file, PL_PATH, cp->out_dir, "profiles/rail_new.txt"));
    RW_CHECK(curves_add_profile_file(prof, file, RW_PROFILE_RAIL, 0.0));
    for (int k = 0; k < cp->nrail; k++) {
        double kpasses = cp->rail_records[k].passes_total / 1000.0;
        snprintf(rel, sizeof rel, "rail_steps/r%02d/rail_left.txt", k + 1);
        RW_CHECK(rw_path_join(file, PL_PATH, cp->out_dir, rel));
        RW_CHECK(curves_add_profile_file(prof, file, RW_PROFILE_RAIL, kpasses));
        snprintf(rel, sizeof rel, "rail_steps/r%02d/rail_wear.csv", k + 1);
        RW_CHECK(rw_path_join(file, PL_PATH, cp->out_dir, rel));
        RW_CHECK(curves_add_csv(wear, file, "y_mm", "wear_left_mm", kpasses));
    }
    return 0;
}

static int plot_rail_profiles(const rw_campaign *cp, const curves *prof)
{
    char path[PL_PATH], title[256];
    rw_fig_rail_profiles_data d = {0};
    d.profiles = curve_set(prof);
    d.profiles.colour_label = "10\xc2\xb3 vehicle passes";
    d.zoom_y0_mm = 1;
    d.zoom_y1_mm = 0;
    snprintf(title, sizeof title, "%s: left rail profile evolution over the rail steps", cp->c->name);
    d.title = title;
    RW_CHECK(plot_path(path, cp, "rail_profiles.png"));
    return finish_plot(path, rw_figure_rail_profiles(path, &d));
}

static int plot_rail_wear(const rw_campaign *cp, const curves *wear)
{
    char title[256];
    snprintf(title, sizeof title, "%s: cumulative left rail wear over the rail steps", cp->c->name);
    return plot_depth(cp, "rail_wear.png", wear, "rail", "10\xc2\xb3 vehicle passes", title, rw_figure_wear_depth);
}

/* ---- all of them ------------------------------------------------------------------------- */

int rw_campaign_plots_write(rw_campaign *cp, const rw_campaign_results *res)
{
    char path[PL_PATH], wname[32];
    int rc = 0;
    curves prof = {0}, wear = {0}, crack = {0};
    rw_vehicle_wheel_name(wname, sizeof wname, cp->report_wheel);
    RW_TRY(rw_path_join(path, PL_PATH, cp->out_dir, "plots"));
    RW_TRY(rw_mkdir_p(path));
    double t0 = rw_wall_time();

    RW_TRY(gather_wheel(cp, wname, &prof, &wear, &crack));
    RW_TRY(plot_wheel_profiles(cp, wname, &prof));
    if (wear.n > 0) {
        RW_TRY(plot_wheel_wear(cp, wname, &wear));
        RW_TRY(plot_wheel_crack(cp, wname, &crack));
        RW_TRY(plot_wear_surface(cp, wname, &wear));
    }
    RW_TRY(plot_refdims(cp, wname, res));
    if (cp->nsteps > 0)
        RW_TRY(plot_contact_points(cp, wname, &prof));
    if (cp->c->damage.rcf)
        RW_TRY(plot_shakedown_map(cp, wname));
    if (cp->nrail > 0) {
        curves_free(&prof);
        curves_free(&wear);
        RW_TRY(gather_rail(cp, &prof, &wear));
        RW_TRY(plot_rail_profiles(cp, &prof));
        RW_TRY(plot_rail_wear(cp, &wear));
    }
    rw_log_info("plots: %s/plots/ (%.1f s)", cp->out_dir, rw_wall_time() - t0);
cleanup:
    curves_free(&prof);
    curves_free(&wear);
    curves_free(&crack);
    return rc;
}
