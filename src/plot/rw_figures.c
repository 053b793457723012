/* railwear — the standard figures of a run, from plain arrays. */
#include "railwear/figures.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/chart.h"
#include "railwear/error.h"

static const rw_color FIG_INK = {40, 40, 40, 255};
static const rw_color FIG_LIMIT = {200, 30, 30, 255};

static int new_chart(rw_chart **out, int w, int h, const char *title, const char *def_title)
{
    RW_CHECK(rw_chart_new(out, w > 0 ? w : 1600, h > 0 ? h : 1000));
    return rw_chart_title(*out, title ? title : def_title);
}

/* Mileage axis: km below 10 000 km, else 10³ km. */
typedef struct mscale {
    double f;
    const char *label;
} mscale;

static mscale mileage_scale(int n, const double *km)
{
    double mx = 0;
    for (int k = 0; k < n; k++)
        if (isfinite(km[k]))
            mx = fmax(mx, fabs(km[k]));
    if (mx >= 1e4)
        return (mscale){1e-3, "mileage [10\xc2\xb3 km]"};
    return (mscale){1.0, "mileage [km]"};
}

static int check_curves(const rw_fig_curve_set *c, const char *what)
{
    if (c->n < 1 || !c->n_points || !c->x || !c->y || !c->mileage_km)
        return RW_ERROR(RW_EINPUT, "%s: no curves (n = %d) or NULL arrays", what, c->n);
    for (int k = 0; k < c->n; k++)
        if (c->n_points[k] < 0 || (c->n_points[k] > 0 && (!c->x[k] || !c->y[k])))
            return RW_ERROR(RW_EINPUT, "%s: curve %d has %d points and NULL data", what, k, c->n_points[k]);
    return 0;
}

/* Range of the mileages; 0 when they are all equal (then a legend replaces the colour bar). */
static int range_of(int n, const double *m, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int k = 0; k < n; k++)
        if (isfinite(m[k])) {
            *lo = fmin(*lo, m[k]);
            *hi = fmax(*hi, m[k]);
        }
    if (!(*hi > *lo)) {
        double c = isfinite(*lo) ? *lo : 0.0;
        *lo = c - 0.5;
        *hi = c + 0.5;
        return 0;
    }
    return 1;
}

/* "after 447 km" / "after 120·10³ km" */
static void mileage_label(char *buf, size_t n, double km, mscale ms)
{
    double v = km * ms.f;
    int dec = fabs(v) >= 100 || v == floor(v) ? 0 : 1;
    snprintf(buf, n, "%s %.*f %s", km > 0 ? "after" : "at", dec, v, ms.f == 1.0 ? "km" : "10\xc2\xb3 km");
}

/* The key of curves coloured by mileage: a legend when they are few, else a colour bar. */
static int mileage_key(rw_chart_axes *ax, int legend, double mlo, double mhi, mscale ms)
{
    if (legend) {
        rw_chart_legend(ax, RW_LEGEND_AUTO);
        return 0;
    }
    return rw_chart_colorbar(ax, RW_CMAP_VIRIDIS_LINES, mlo * ms.f, mhi * ms.f, ms.label);
}

/* Points without a line, hollow squares in the second colour: what was measured, or
 * did not happen, beside the model's curve in the first. */
static rw_chart_style hollow_squares(double size, const char *label)
{
    rw_chart_style st = RW_CHART_STYLE_INIT;
    st.color = rw_chart_palette(1);
    st.line_width = 0;
    st.marker = RW_MARKER_SQUARE;
    st.marker_size = size;
    st.marker_hollow = 1;
    st.label = label;
    return st;
}

/* Free the chart of a figure; on failure prefix the error with the figure and file. */
static int close_chart(rw_chart *ch, int rc, const char *what, const char *png_path)
{
    rw_chart_free(ch);
    if (rc < 0)
        rw_error_prefix("%s figure %s: ", what, png_path ? png_path : "(null)");
    return rc;
}

/* Curves coloured by mileage (scaled) into ax. */
static int curves_by_mileage(rw_chart_axes *ax, const rw_fig_curve_set *c, double yscale, double width,
                             double mlo, double mhi, int legend, mscale ms)
{
    int rc = 0;
    double *ys = NULL;
    char lab[64];
    for (int k = 0; k < c->n; k++) {
        int n = c->n_points[k];
        rw_chart_style st = RW_CHART_STYLE_INIT;
        st.line_width = width;
        st.color = rw_chart_colormap(RW_CMAP_VIRIDIS_LINES, (c->mileage_km[k] - mlo) / (mhi - mlo));
        if (legend) {
            /* no mileage range to colour by: distinct colours and a legend */
            st.color = rw_chart_palette(k);
            st.dash = k / 8 % 4;
            mileage_label(lab, sizeof lab, c->mileage_km[k], ms);
            st.label = k < 12 ? lab : NULL;
        }
        if (yscale == 1.0) {
            RW_TRY(rw_chart_line(ax, n, c->x[k], c->y[k], &st));
            continue;
        }
        free(ys);
        ys = malloc(sizeof *ys * (size_t)(n > 0 ? n : 1));
        if (!ys) {
            rc = RW_ERROR(RW_ENOMEM, "curve copy");
            goto cleanup;
        }
        for (int i = 0; i < n; i++)
            ys[i] = c->y[k][i] * yscale;
        RW_TRY(rw_chart_line(ax, n, c->x[k], ys, &st));
    }
cleanup:
    free(ys);
    return rc;
}

/* Linear interpolation of curve (x, y) at xq (x sorted either way); NaN outside. */
static double interp(int n, const double *x, const double *y, double xq)
{
    if (n < 2)
        return NAN;
    int inc = x[n - 1] > x[0];
    for (int i = 0; i + 1 < n; i++) {
        double a = x[i], b = x[i + 1];
        if ((inc && xq >= a && xq <= b) || (!inc && xq <= a && xq >= b)) {
            if (b == a)
                return y[i];
            double f = (xq - a) / (b - a);
            return y[i] + f * (y[i + 1] - y[i]);
        }
    }
    return NAN;
}

/* The lateral zone where the last profile departs most from the first. */
static void worn_zone(const rw_fig_curve_set *c, double *y0, double *y1)
{
    int n0 = c->n_points[0];
    const double *x0 = c->x[0], *z0 = c->y[0];
    int nl = c->n_points[c->n - 1];
    const double *xl = c->x[c->n - 1], *zl = c->y[c->n - 1];
    double lo = INFINITY, hi = -INFINITY, dmax = 0;
    for (int i = 0; i < n0; i++) {
        lo = fmin(lo, x0[i]);
        hi = fmax(hi, x0[i]);
        double d = fabs(interp(nl, xl, zl, x0[i]) - z0[i]);
        if (isfinite(d))
            dmax = fmax(dmax, d);
    }
    if (!(hi > lo)) {
        *y0 = -1;
        *y1 = 1;
        return;
    }
    if (!(dmax > 0)) {
        *y0 = lo + (hi - lo) / 3;
        *y1 = hi - (hi - lo) / 3;
        return;
    }
    /* the contiguous stretch around the largest change where it exceeds a quarter of it */
    int imax = 0;
    double best = -1;
    for (int i = 0; i < n0; i++) {
        double d = fabs(interp(nl, xl, zl, x0[i]) - z0[i]);
        if (isfinite(d) && d > best) {
            best = d;
            imax = i;
        }
    }
    int ia = imax, ib = imax;
    while (ia > 0) {
        double d = fabs(interp(nl, xl, zl, x0[ia - 1]) - z0[ia - 1]);
        if (!(isfinite(d) && d >= 0.25 * dmax))
            break;
        ia--;
    }
    while (ib + 1 < n0) {
        double d = fabs(interp(nl, xl, zl, x0[ib + 1]) - z0[ib + 1]);
        if (!(isfinite(d) && d >= 0.25 * dmax))
            break;
        ib++;
    }
    double a = fmin(x0[ia], x0[ib]), b = fmax(x0[ia], x0[ib]);
    double m = fmax(0.3 * (b - a), 3.0);
    *y0 = fmax(lo, a - m);
    *y1 = fmin(hi, b + m);
}

static int profiles_figure(const char *png_path, const rw_fig_profiles_data *d, const char *def_title,
                           const char *what)
{
    if (!d)
        return RW_ERROR(RW_EINPUT, "%s figure: no data", what);
    RW_CHECK(check_curves(&d->profiles, what));
    const rw_fig_curve_set *c = &d->profiles;
    int rc = 0;
    rw_chart *ch = NULL;
    rw_chart_axes *top, *zoom;
    mscale ms = c->colour_label ? (mscale){1.0, c->colour_label} : mileage_scale(c->n, c->mileage_km);
    double mlo, mhi;
    int legend = !range_of(c->n, c->mileage_km, &mlo, &mhi);
    /* wide, flat profiles (wheels) stack the panels; compact ones (rail heads) sit side by side */
    double xa = INFINITY, xb = -INFINITY, za = INFINITY, zb = -INFINITY;
    for (int k = 0; k < c->n; k++)
        for (int i = 0; i < c->n_points[k]; i++)
            if (isfinite(c->x[k][i]) && isfinite(c->y[k][i])) {
                xa = fmin(xa, c->x[k][i]);
                xb = fmax(xb, c->x[k][i]);
                za = fmin(za, c->y[k][i]);
                zb = fmax(zb, c->y[k][i]);
            }
    int stacked = !(zb > za) || (xb - xa) > 1.3 * (zb - za);
    RW_TRY(new_chart(&ch, d->width_px, d->height_px, d->title, def_title));
    if (stacked) {
        RW_TRY(rw_chart_add_axes(ch, &top, 0, 0, 1, 0.47));
        RW_TRY(rw_chart_add_axes(ch, &zoom, 0, 0.47, 1, 0.53));
    } else {
        RW_TRY(rw_chart_add_axes(ch, &top, 0, 0, 0.46, 1));
        RW_TRY(rw_chart_add_axes(ch, &zoom, 0.46, 0, 0.54, 1));
    }
    RW_TRY(rw_chart_axes_labels(top, "whole profile (equal scale)", "lateral position y [mm]", "vertical z [mm]"));
    rw_chart_axes_equal(top, 1);
    rw_chart_axes_invert_y(top, d->z_down);
    rw_chart_axes_invert_y(zoom, d->z_down);
    RW_TRY(curves_by_mileage(top, c, 1.0, 2.0, mlo, mhi, legend, ms));
    double y0 = d->zoom_y0_mm, y1 = d->zoom_y1_mm;
    if (!(y1 > y0))
        worn_zone(c, &y0, &y1);
    double zlo = INFINITY, zhi = -INFINITY;
    for (int k = 0; k < c->n; k++)
        for (int i = 0; i < c->n_points[k]; i++)
            if (c->x[k][i] >= y0 && c->x[k][i] <= y1 && isfinite(c->y[k][i])) {
                zlo = fmin(zlo, c->y[k][i]);
                zhi = fmax(zhi, c->y[k][i]);
            }
    if (!(zhi > zlo)) {
        zlo = -1;
        zhi = 1;
    }
    double pad = 0.08 * (zhi - zlo);
    zlo -= pad;
    zhi += pad;
    rw_chart_style box = RW_CHART_STYLE_INIT;
    box.color = FIG_INK;
    box.line_width = 1.5;
    box.dash = RW_DASH_DASHED;
    RW_TRY(rw_chart_rect(top, y0, zlo, y1, zhi, &box));
    char zt[128];
    snprintf(zt, sizeof zt, "worn zone y = %.0f \xe2\x80\xa6 %.0f mm (zoom)", y0, y1);
    for (char *p = zt; *p; p++)
        if (*p == '-') {
            memmove(p + 3, p + 1, strlen(p + 1) + 1);
            memcpy(p, "\xe2\x88\x92", 3);
        }
    RW_TRY(rw_chart_axes_labels(zoom, zt, "lateral position y [mm]", "vertical z [mm]"));
    RW_TRY(curves_by_mileage(zoom, c, 1.0, 2.5, mlo, mhi, legend, ms));
    rw_chart_axes_xlim(zoom, y0, y1);
    rw_chart_axes_ylim(zoom, zlo, zhi);
    RW_TRY(mileage_key(zoom, legend, mlo, mhi, ms));
    if (stacked)
        RW_TRY(rw_chart_axes_align_x(top, zoom));
    RW_TRY(rw_chart_save(ch, png_path));
cleanup:
    return close_chart(ch, rc, what, png_path);
}

int rw_figure_wheel_profiles(const char *png_path, const rw_fig_wheel_profiles_data *data)
{
    return profiles_figure(png_path, data, "Wheel profile evolution", "wheel profile");
}

int rw_figure_rail_profiles(const char *png_path, const rw_fig_rail_profiles_data *data)
{
    return profiles_figure(png_path, data, "Rail profile evolution", "rail profile");
}

static int depth_figure(const char *png_path, const rw_fig_depth_data *d, const char *quantity,
                        const char *def_title, const char *what)
{
    if (!d)
        return RW_ERROR(RW_EINPUT, "%s figure: no data", what);
    RW_CHECK(check_curves(&d->steps, what));
    const rw_fig_curve_set *c = &d->steps;
    int rc = 0;
    rw_chart *ch = NULL;
    rw_chart_axes *ax;
    double dmax = 0;
    for (int k = 0; k < c->n; k++)
        for (int i = 0; i < c->n_points[k]; i++)
            if (isfinite(c->y[k][i]))
                dmax = fmax(dmax, fabs(c->y[k][i]));
    if (isfinite(d->critical_mm) && d->critical_mm > 0)
        dmax = fmax(dmax, d->critical_mm);
    int micro = dmax < 0.1;
    double f = micro ? 1000.0 : 1.0;
    mscale ms = c->colour_label ? (mscale){1.0, c->colour_label} : mileage_scale(c->n, c->mileage_km);
    double mlo, mhi;
    int legend = !range_of(c->n, c->mileage_km, &mlo, &mhi);
    char title[160], ylabel[96], xlabel[96];
    if (d->subject)
        snprintf(title, sizeof title, "%s %s per step", d->subject, quantity);
    else
        snprintf(title, sizeof title, "%s", def_title);
    if (d->subject && title[0] >= 'a' && title[0] <= 'z')
        title[0] = (char)(title[0] - 32);
    snprintf(ylabel, sizeof ylabel, "%s [%s]", quantity, micro ? "\xc2\xb5m" : "mm");
    snprintf(xlabel, sizeof xlabel, "lateral position on the %s [mm]", d->subject ? d->subject : "profile");
    RW_TRY(new_chart(&ch, d->width_px, d->height_px, d->title, title));
    RW_TRY(rw_chart_add_axes(ch, &ax, 0, 0, 1, 1));
    RW_TRY(rw_chart_axes_labels(ax, NULL, xlabel, ylabel));
    RW_TRY(curves_by_mileage(ax, c, f, 2.5, mlo, mhi, legend, ms));
    if (isfinite(d->critical_mm) && d->critical_mm > 0) {
        rw_chart_style st = RW_CHART_STYLE_INIT;
        st.color = FIG_LIMIT;
        st.dash = RW_DASH_DASHED;
        st.line_width = 2.5;
        char lab[96];
        snprintf(lab, sizeof lab, "critical depth %.3g %s", d->critical_mm * f, micro ? "\xc2\xb5m" : "mm");
        st.label = lab;
        RW_TRY(rw_chart_refline(ax, 0, d->critical_mm * f, &st));
        rw_chart_legend(ax, RW_LEGEND_AUTO);
    }
    RW_TRY(mileage_key(ax, legend, mlo, mhi, ms));
    RW_TRY(rw_chart_save(ch, png_path));
cleanup:
    return close_chart(ch, rc, what, png_path);
}

int rw_figure_wear_depth(const char *png_path, const rw_fig_wear_depth_data *data)
{
    return depth_figure(png_path, data, "wear depth", "Wear depth per step", "wear depth");
}

int rw_figure_crack_depth(const char *png_path, const rw_fig_crack_depth_data *data)
{
    return depth_figure(png_path, data, "crack depth", "Crack depth per step", "crack depth");
}

int rw_figure_refdims(const char *png_path, const rw_fig_refdims_data *d)
{
    if (!d || d->n_quantities < 1 || d->n_quantities > RW_FIG_REFDIMS_MAX || !d->q)
        return RW_ERROR(RW_EINPUT, "reference dimensions figure: %d quantities (1 .. %d)", d ? d->n_quantities : 0,
                        RW_FIG_REFDIMS_MAX);
    int nq = d->n_quantities;
    for (int k = 0; k < nq; k++) {
        const rw_fig_refdim *q = &d->q[k];
        if (q->n_sim < 0 || q->n_meas < 0 || (q->n_sim > 0 && (!q->sim_mileage_km || !q->sim_value)) ||
            (q->n_meas > 0 && (!q->meas_mileage_km || !q->meas_value)))
            return RW_ERROR(RW_EINPUT, "reference dimension %d (%s): NULL arrays", k, q->name ? q->name : "?");
    }
    static const int rows_of[7] = {0, 1, 1, 1, 2, 2, 2}, cols_of[7] = {0, 1, 2, 3, 2, 3, 3};
    int rows = rows_of[nq], cols = cols_of[nq];
    int rc = 0;
    rw_chart *ch = NULL;
    double *buf = NULL;
    /* one mileage scale for all panels */
    double mmax = 0;
    for (int k = 0; k < nq; k++) {
        for (int i = 0; i < d->q[k].n_sim; i++)
            mmax = fmax(mmax, fabs(d->q[k].sim_mileage_km[i]));
        for (int i = 0; i < d->q[k].n_meas; i++)
            mmax = fmax(mmax, fabs(d->q[k].meas_mileage_km[i]));
    }
    mscale ms = mileage_scale(1, &mmax);
    RW_TRY(new_chart(&ch, d->width_px, d->height_px, d->title, "Reference dimensions vs mileage"));
    for (int k = 0; k < nq; k++) {
        const rw_fig_refdim *q = &d->q[k];
        rw_chart_axes *ax;
        RW_TRY(rw_chart_grid_axes(ch, &ax, rows, cols, k / cols, k % cols));
        char yl[128];
        snprintf(yl, sizeof yl, "%s [%s]", q->name ? q->name : "value", q->unit ? q->unit : "-");
        RW_TRY(rw_chart_axes_labels(ax, NULL, ms.label, yl));
        int n = q->n_sim > q->n_meas ? q->n_sim : q->n_meas;
        free(buf);
        buf = malloc(sizeof *buf * (size_t)(n > 0 ? n : 1));
        if (!buf) {
            rc = RW_ERROR(RW_ENOMEM, "mileage copy");
            goto cleanup;
        }
        if (q->n_sim > 0) {
            for (int i = 0; i < q->n_sim; i++)
                buf[i] = q->sim_mileage_km[i] * ms.f;
            rw_chart_style st = RW_CHART_STYLE_INIT;
            st.color = rw_chart_palette(0);
            st.marker = q->n_sim <= 60 ? RW_MARKER_CIRCLE : RW_MARKER_NONE;
            st.marker_size = 9;
            st.label = "simulated";
            RW_TRY(rw_chart_line(ax, q->n_sim, buf, q->sim_value, &st));
        }
        if (q->n_meas > 0) {
            for (int i = 0; i < q->n_meas; i++)
                buf[i] = q->meas_mileage_km[i] * ms.f;
            rw_chart_style st = hollow_squares(12, "measured");
            RW_TRY(rw_chart_errorbar(ax, q->n_meas, buf, q->meas_value, q->meas_err, q->meas_err, &st));
        }
        int first_limit = 1;
        double lims[2] = {q->limit_lo, q->limit_hi};
        for (int l = 0; l < 2; l++) {
            if (!isfinite(lims[l]))
                continue;
            rw_chart_style st = RW_CHART_STYLE_INIT;
            st.color = FIG_LIMIT;
            st.dash = RW_DASH_DASHED;
            st.line_width = 2;
            st.label = first_limit ? "limit" : NULL;
            first_limit = 0;
            RW_TRY(rw_chart_refline(ax, 0, lims[l], &st));
        }
        rw_chart_legend(ax, RW_LEGEND_AUTO);
    }
    RW_TRY(rw_chart_save(ch, png_path));
cleanup:
    free(buf);
    return close_chart(ch, rc, "reference dimensions", png_path);
}

/* Lateral range of the contact figure: given, or that of the contacts and the profile. */
static void dist_range(const rw_fig_contact_dist_data *d, double *lo_out, double *hi_out)
{
    double lo = d->y_lo_mm, hi = d->y_hi_mm;
    if (!(hi > lo)) {
        lo = INFINITY;
        hi = -INFINITY;
        for (int s = 0; s < d->n_sets; s++)
            for (int i = 0; i < d->sets[s].n; i++)
                if (isfinite(d->sets[s].y_mm[i])) {
                    lo = fmin(lo, d->sets[s].y_mm[i]);
                    hi = fmax(hi, d->sets[s].y_mm[i]);
                }
        for (int i = 0; i < d->n_profile; i++)
            if (isfinite(d->profile_y_mm[i])) {
                lo = fmin(lo, d->profile_y_mm[i]);
                hi = fmax(hi, d->profile_y_mm[i]);
            }
        if (!(hi > lo)) {
            lo = isfinite(lo) ? lo - 5 : -5;
            hi = lo + 10;
        }
    }
    *lo_out = lo;
    *hi_out = hi;
}

/* Histogram h of the nb bins of width bin from e0 of one set's (weighted) contacts;
 * in percent of the set's total unless the weights have their own label. */
static void dist_histogram(const rw_fig_contact_set *cs, double e0, double bin, int nb, int percent, double *h)
{
    double tot = 0;
    for (int b = 0; b < nb; b++)
        h[b] = 0;
    for (int i = 0; i < cs->n; i++) {
        double w = cs->weight ? cs->weight[i] : 1.0, y = cs->y_mm[i];
        if (!isfinite(y) || !isfinite(w))
            continue;
        int b = (int)floor((y - e0) / bin);
        if (b < 0 || b >= nb)
            continue;
        h[b] += w;
        tot += w;
    }
    if (percent && tot > 0)
        for (int b = 0; b < nb; b++)
            h[b] *= 100.0 / tot;
}

/* Mark on the profile panel where a set's contacts lie (bins above 2 % of its peak). */
static int dist_marks(rw_chart_axes *prof, const rw_fig_contact_dist_data *d, const double *edges, const double *h,
                      int nb, rw_color color)
{
    rw_chart_style mk = RW_CHART_STYLE_INIT;
    mk.color = color;
    mk.line_width = 0;
    mk.marker = RW_MARKER_CIRCLE;
    mk.marker_size = 7;
    double hmax = 0;
    for (int b = 0; b < nb; b++)
        hmax = fmax(hmax, h[b]);
    for (int b = 0; b < nb; b++) {
        if (!(h[b] > 0.02 * hmax))
            continue;
        double yc = 0.5 * (edges[b] + edges[b + 1]);
        double zc = interp(d->n_profile, d->profile_y_mm, d->profile_z_mm, yc);
        if (isfinite(zc))
            RW_CHECK(rw_chart_line(prof, 1, &yc, &zc, &mk));
    }
    return 0;
}

int rw_figure_contact_distribution(const char *png_path, const rw_fig_contact_dist_data *d)
{
    if (!d || d->n_sets < 1 || d->n_sets > RW_FIG_CONTACT_SETS_MAX || !d->sets)
        return RW_ERROR(RW_EINPUT, "contact distribution figure: %d sets (1 .. %d)", d ? d->n_sets : 0,
                        RW_FIG_CONTACT_SETS_MAX);
    for (int s = 0; s < d->n_sets; s++)
        if (d->sets[s].n < 0 || (d->sets[s].n > 0 && !d->sets[s].y_mm))
            return RW_ERROR(RW_EINPUT, "contact set %d: %d points and NULL positions", s, d->sets[s].n);
    if (d->n_profile > 0 && (!d->profile_y_mm || !d->profile_z_mm))
        return RW_ERROR(RW_EINPUT, "contact distribution: profile with NULL arrays");
    int rc = 0;
    rw_chart *ch = NULL;
    double *edges = NULL, *h = NULL;
    double lo, hi;
    dist_range(d, &lo, &hi);
    double bin = d->bin_mm > 0 ? d->bin_mm : 1.0;
    double e0 = floor(lo / bin) * bin;
    int nb = (int)ceil((hi - e0) / bin - 1e-9);
    if (nb < 1)
        nb = 1;
    if (nb > 20000) {
        rc = RW_ERROR(RW_EINPUT, "contact distribution: %d bins of %g mm (too many)", nb, bin);
        goto cleanup;
    }
    edges = malloc(sizeof *edges * (size_t)(nb + 1));
    h = malloc(sizeof *h * (size_t)nb);
    if (!edges || !h) {
        rc = RW_ERROR(RW_ENOMEM, "histogram");
        goto cleanup;
    }
    for (int b = 0; b <= nb; b++)
        edges[b] = e0 + b * bin;
    RW_TRY(new_chart(&ch, d->width_px, d->height_px, d->title, "Contact points on the wheel"));
    rw_chart_axes *prof = NULL, *hist;
    double split = d->n_profile > 0 ? 0.38 : 0.0;
    if (d->n_profile > 0) {
        RW_TRY(rw_chart_add_axes(ch, &prof, 0, 0, 1, split));
        RW_TRY(rw_chart_axes_labels(prof, NULL, NULL, "z [mm]"));
        rw_chart_style st = RW_CHART_STYLE_INIT;
        st.color = FIG_INK;
        st.line_width = 2.5;
        RW_TRY(rw_chart_line(prof, d->n_profile, d->profile_y_mm, d->profile_z_mm, &st));
        rw_chart_axes_equal(prof, 1);
        rw_chart_axes_invert_y(prof, d->z_down);
        rw_chart_axes_xlim(prof, e0, edges[nb]);
    }
    RW_TRY(rw_chart_add_axes(ch, &hist, 0, split, 1, 1 - split));
    RW_TRY(rw_chart_axes_labels(hist, NULL, "lateral position on the wheel [mm]",
                                d->weight_label ? d->weight_label : "share of contacts [%]"));
    rw_chart_axes_xlim(hist, e0, edges[nb]);
    for (int s = 0; s < d->n_sets; s++) {
        const rw_fig_contact_set *cs = &d->sets[s];
        dist_histogram(cs, e0, bin, nb, !d->weight_label, h);
        rw_chart_style st = RW_CHART_STYLE_INIT;
        st.color = rw_chart_palette(s);
        st.line_width = 2.0;
        st.label = d->n_sets > 1 || cs->name ? (cs->name ? cs->name : "contacts") : NULL;
        rw_color fill = st.color;
        fill.a = d->n_sets > 1 ? 80 : 140;
        RW_TRY(rw_chart_bars(hist, nb, edges, h, fill, &st));
        if (prof) /* mark where the contacts lie on the profile */
            RW_TRY(dist_marks(prof, d, edges, h, nb, st.color));
    }
    rw_chart_legend(hist, RW_LEGEND_AUTO);
    if (prof)
        RW_TRY(rw_chart_axes_align_x(prof, hist));
    RW_TRY(rw_chart_save(ch, png_path));
cleanup:
    free(edges);
    free(h);
    return close_chart(ch, rc, "contact distribution", png_path);
}

int rw_figure_wear_surface(const char *png_path, const rw_fig_wear_surface_data *d)
{
    if (!d || d->n_lateral < 2 || d->n_mileage < 2 || !d->y_mm || !d->mileage_km || !d->depth_mm)
        return RW_ERROR(RW_EINPUT, "wear surface figure: needs at least 2 x 2 values and non-NULL arrays");
    int rc = 0;
    rw_chart *ch = NULL;
    double *m = NULL, *z = NULL;
    size_t nz = (size_t)d->n_lateral * (size_t)d->n_mileage;
    mscale ms = mileage_scale(d->n_mileage, d->mileage_km);
    double dmax = 0;
    for (size_t k = 0; k < nz; k++)
        if (isfinite(d->depth_mm[k]))
            dmax = fmax(dmax, fabs(d->depth_mm[k]));
    int micro = dmax < 0.1;
    double f = micro ? 1000.0 : 1.0;
    m = malloc(sizeof *m * (size_t)d->n_mileage);
    z = malloc(sizeof *z * nz);
    if (!m || !z) {
        rc = RW_ERROR(RW_ENOMEM, "wear surface copy");
        goto cleanup;
    }
    for (int j = 0; j < d->n_mileage; j++)
        m[j] = d->mileage_km[j] * ms.f;
    double zlo = INFINITY, zhi = -INFINITY;
    for (size_t k = 0; k < nz; k++) {
        z[k] = isfinite(d->depth_mm[k]) ? d->depth_mm[k] * f : 0.0;
        zlo = fmin(zlo, z[k]);
        zhi = fmax(zhi, z[k]);
    }
    if (!(zhi > zlo))
        zhi = zlo + 1;
    char title[128], xl[96], zl[64];
    const char *subj = d->subject ? d->subject : "profile";
    snprintf(title, sizeof title, "Wear of the %s over mileage", subj);
    snprintf(xl, sizeof xl, "lateral position [mm]");
    snprintf(zl, sizeof zl, "wear depth [%s]", micro ? "\xc2\xb5m" : "mm");
    RW_TRY(new_chart(&ch, d->width_px, d->height_px, d->title, title));
    rw_chart_axes *ax;
    RW_TRY(rw_chart_add_axes(ch, &ax, 0, 0, 1, 1));
    RW_TRY(rw_chart_axes_labels(ax, NULL, xl, ms.label));
    RW_TRY(rw_chart_surface(ax, d->n_lateral, d->n_mileage, d->y_mm, m, z, RW_CMAP_VIRIDIS, d->azimuth_deg,
                            d->elevation_deg, zl));
    RW_TRY(rw_chart_colorbar(ax, RW_CMAP_VIRIDIS, zlo, zhi, zl));
    RW_TRY(rw_chart_save(ch, png_path));
cleanup:
    free(m);
    free(z);
    return close_chart(ch, rc, "wear surface", png_path);
}

static int ellipse_outline(rw_chart_axes *ax, double a_mm, double b_mm)
{
    if (!(a_mm > 0 && b_mm > 0))
        return 0;
    enum { NE = 181 };
    double x[NE], y[NE];
    for (int k = 0; k < NE; k++) {
        double t = 2.0 * M_PI * k / (NE - 1);
        x[k] = a_mm * cos(t);
        y[k] = b_mm * sin(t);
    }
    rw_chart_style st = RW_CHART_STYLE_INIT;
    st.color = FIG_INK;
    st.line_width = 1.5;
    return rw_chart_line(ax, NE, x, y, &st);
}

/* The legend of the stick / slip panel. */
static int stick_slip_legend(rw_chart_axes *as, rw_color stick, rw_color slip)
{
    rw_chart_style lg = RW_CHART_STYLE_INIT;
    lg.line_width = 0;
    lg.color = stick;
    lg.label = "stick (adhesion)";
    RW_CHECK(rw_chart_legend_entry(as, &lg));
    lg.color = slip;
    lg.label = "slip";
    RW_CHECK(rw_chart_legend_entry(as, &lg));
    rw_chart_legend(as, RW_LEGEND_AUTO);
    return 0;
}

/* Fourth panel: traction and its bound mu p along x on the strip nearest y = 0
 * (x, y in mm, p, q in MPa; cx, cp, cq: room for nx values). */
static int maps_section(rw_chart *ch, const rw_fig_contact_maps_data *d, const double *x, const double *y,
                        const double *p, const double *q, double *cx, double *cp, double *cq)
{
    const int nx = d->nx, ny = d->ny;
    rw_chart_axes *ac;
    RW_CHECK(rw_chart_grid_axes(ch, &ac, 2, 2, 1, 1));
    int jc = 0;
    for (int j = 1; j < ny; j++)
        if (fabs(y[j]) < fabs(y[jc]))
            jc = j;
    char t2[96];
    snprintf(t2, sizeof t2, "along x at y = %.2f mm", fabs(y[jc]) < 5e-3 ? 0.0 : y[jc]);
    RW_CHECK(rw_chart_axes_labels(ac, t2, "rolling direction x [mm]", "stress [MPa]"));
    for (int i = 0; i < nx; i++) {
        size_t k = (size_t)jc * nx + i;
        int in = d->state[k] != 0;
        cx[i] = x[i];
        cp[i] = in ? d->mu * p[k] : NAN;
        cq[i] = in ? q[k] : NAN;
    }
    rw_chart_style st = RW_CHART_STYLE_INIT;
    st.color = rw_chart_palette(1);
    st.dash = RW_DASH_DASHED;
    st.label = "traction bound \xce\xbcp";
    RW_CHECK(rw_chart_line(ac, nx, cx, cp, &st));
    st.color = rw_chart_palette(0);
    st.dash = RW_DASH_SOLID;
    st.line_width = 3;
    st.label = "traction |q|";
    RW_CHECK(rw_chart_line(ac, nx, cx, cq, &st));
    rw_chart_legend(ac, RW_LEGEND_AUTO);
    return 0;
}

int rw_figure_contact_maps(const char *png_path, const rw_fig_contact_maps_data *d)
{
    if (!d || d->nx < 1 || d->ny < 1 || !d->x_m || !d->y_m || !d->pressure_pa || !d->traction_pa || !d->state)
        return RW_ERROR(RW_EINPUT, "contact maps figure: empty grid or NULL arrays");
    int rc = 0, nx = d->nx, ny = d->ny;
    size_t nc = (size_t)nx * (size_t)ny;
    rw_chart *ch = NULL;
    double *x = malloc(sizeof *x * (size_t)nx), *y = malloc(sizeof *y * (size_t)ny);
    double *p = malloc(sizeof *p * nc), *q = malloc(sizeof *q * nc);
    rw_color *ss = malloc(sizeof *ss * nc);
    double *cx = malloc(sizeof *cx * (size_t)nx), *cp = malloc(sizeof *cp * (size_t)nx),
           *cq = malloc(sizeof *cq * (size_t)nx);
    if (!x || !y || !p || !q || !ss || !cx || !cp || !cq) {
        rc = RW_ERROR(RW_ENOMEM, "contact maps copy");
        goto cleanup;
    }
    for (int i = 0; i < nx; i++)
        x[i] = d->x_m[i] * 1e3;
    for (int j = 0; j < ny; j++)
        y[j] = d->y_m[j] * 1e3;
    const rw_color stick = rw_chart_palette(0), slip = rw_chart_palette(4);
    double pmax = 0, qmax = 0;
    for (size_t k = 0; k < nc; k++) {
        int in = d->state[k] != 0;
        p[k] = in ? d->pressure_pa[k] * 1e-6 : NAN;
        q[k] = in ? d->traction_pa[k] * 1e-6 : NAN;
        if (in && isfinite(p[k]))
            pmax = fmax(pmax, p[k]);
        if (in && isfinite(q[k]))
            qmax = fmax(qmax, q[k]);
        ss[k] = d->state[k] == 1 ? stick : d->state[k] == 2 ? slip : (rw_color){0, 0, 0, 0};
    }
    if (!(pmax > 0))
        pmax = 1;
    if (!(qmax > 0))
        qmax = 1;
    char title[256];
    const char *base = d->title ? d->title : "Contact patch";
    if (d->subtitle)
        snprintf(title, sizeof title, "%s: %s", base, d->subtitle);
    else
        snprintf(title, sizeof title, "%s", base);
    RW_TRY(new_chart(&ch, d->width_px, d->height_px, title, title));
    int four = d->mu > 0;
    int rows = four ? 2 : 1, cols = four ? 2 : 3;
    rw_chart_axes *ap, *aq, *as;
    RW_TRY(rw_chart_grid_axes(ch, &ap, rows, cols, 0, 0));
    RW_TRY(rw_chart_grid_axes(ch, &aq, rows, cols, 0, 1));
    RW_TRY(rw_chart_grid_axes(ch, &as, rows, cols, four ? 1 : 0, four ? 0 : 2));
    const char *xl = "rolling direction x [mm]", *yl = "lateral y [mm]";
    RW_TRY(rw_chart_axes_labels(ap, "normal pressure", xl, yl));
    RW_TRY(rw_chart_axes_labels(aq, "tangential traction |q|", xl, yl));
    RW_TRY(rw_chart_axes_labels(as, "stick / slip", xl, yl));
    RW_TRY(rw_chart_heatmap(ap, nx, ny, x, y, p, RW_CMAP_INFERNO, 0, pmax));
    RW_TRY(rw_chart_colorbar(ap, RW_CMAP_INFERNO, 0, pmax, "pressure [MPa]"));
    RW_TRY(rw_chart_heatmap(aq, nx, ny, x, y, q, RW_CMAP_VIRIDIS, 0, qmax));
    RW_TRY(rw_chart_colorbar(aq, RW_CMAP_VIRIDIS, 0, qmax, "traction [MPa]"));
    RW_TRY(rw_chart_heatmap_rgba(as, nx, ny, x, y, ss));
    rw_chart_axes *all[3] = {ap, aq, as};
    for (int k = 0; k < 3; k++) {
        rw_chart_axes_equal(all[k], 1);
        RW_TRY(ellipse_outline(all[k], d->a_m * 1e3, d->b_m * 1e3));
    }
    RW_TRY(stick_slip_legend(as, stick, slip));
    if (four)
        RW_TRY(maps_section(ch, d, x, y, p, q, cx, cp, cq));
    RW_TRY(rw_chart_save(ch, png_path));
cleanup:
    free(x);
    free(y);
    free(p);
    free(q);
    free(ss);
    free(cx);
    free(cp);
    free(cq);
    return close_chart(ch, rc, "contact maps", png_path);
}

/* ---- (9) measured track irregularities ------------------------------------------------ */

/* log10 of the positive values of y at x into lx, ly; the count kept. */
static int log_pairs(int n, const double *x, const double *y, double *lx, double *ly)
{
    int k = 0;
    for (int i = 0; i < n; i++)
        if (x[i] > 0 && y[i] > 0 && isfinite(x[i]) && isfinite(y[i])) {
            lx[k] = log10(x[i]);
            ly[k] = log10(y[i]);
            k++;
        }
    return k;
}

int rw_figure_irregularity(const char *png_path, const rw_fig_irregularity_data *d)
{
    if (!d || d->n_channels < 1 || d->n_channels > RW_FIG_IRR_MAX || !d->ch || d->n < 2 || !d->chainage_m ||
        d->n_psd < 2 || !d->omega)
        return RW_ERROR(RW_EINPUT, "irregularity figure: %d channels (1 .. %d), %d record points, %d PSD points",
                        d ? d->n_channels : 0, RW_FIG_IRR_MAX, d ? d->n : 0, d ? d->n_psd : 0);
    for (int c = 0; c < d->n_channels; c++)
        if (!d->ch[c].value || !d->ch[c].psd)
            return RW_ERROR(RW_EINPUT, "irregularity figure: channel %d has NULL arrays", c);
    int rc = 0, nc = d->n_channels;
    rw_chart *ch = NULL;
    double *lx = malloc(sizeof *lx * (size_t)d->n_psd), *ly = malloc(sizeof *ly * (size_t)d->n_psd);
    if (!lx || !ly) {
        rc = RW_ERROR(RW_ENOMEM, "irregularity figure: out of memory");
        goto cleanup;
    }
    RW_TRY(new_chart(&ch, d->width_px, d->height_px, d->title, "Measured track irregularities and their PSD"));
    for (int c = 0; c < nc; c++) {
        const rw_fig_irr_channel *q = &d->ch[c];
        char yl[128];
        rw_chart_axes *ax;
        RW_TRY(rw_chart_grid_axes(ch, &ax, nc, 2, c, 0));
        snprintf(yl, sizeof yl, "%s [%s]", q->name ? q->name : "irregularity", q->unit ? q->unit : "-");
        RW_TRY(rw_chart_axes_labels(ax, NULL, c == nc - 1 ? "chainage [m]" : NULL, yl));
        rw_chart_style st = RW_CHART_STYLE_INIT;
        st.line_width = 1.2;
        RW_TRY(rw_chart_line(ax, d->n, d->chainage_m, q->value, &st));
        RW_TRY(rw_chart_grid_axes(ch, &ax, nc, 2, c, 1));
        /* the unit in the title: a y label that long would run into the left column */
        char tl[160];
        snprintf(tl, sizeof tl, "PSD S of the %s [%s\xc2\xb2/(rad/m)]", q->name ? q->name : "irregularity",
                 q->unit ? q->unit : "-");
        RW_TRY(rw_chart_axes_labels(ax, tl, c == nc - 1 ? "log10 spatial frequency [rad/m]" : NULL, "log10 S"));
        const double *sp[3] = {q->psd, q->german_low, q->german_high};
        static const char *const lab[3] = {"measured (Welch)", "German low", "German high"};
        double ylo = INFINITY, yhi = -INFINITY;
        for (int k = 0; k < 3; k++) {
            if (!sp[k])
                continue;
            int m = log_pairs(d->n_psd, d->omega, sp[k], lx, ly);
            if (m < 2)
                continue;
            for (int i = 0; i < m; i++) {
                ylo = fmin(ylo, ly[i]);
                yhi = fmax(yhi, ly[i]);
            }
            rw_chart_style s2 = RW_CHART_STYLE_INIT;
            s2.color = rw_chart_palette(k);
            s2.line_width = k ? 2.5 : 1.5;
            s2.dash = k == 2 ? RW_DASH_DASHED : RW_DASH_SOLID;
            s2.label = lab[k];
            RW_TRY(rw_chart_line(ax, m, lx, ly, &s2));
        }
        double edges[2] = {d->lambda_min, d->lambda_max};
        for (int k = 0; k < 2; k++)
            if (edges[k] > 0 && isfinite(edges[k])) {
                rw_chart_style s3 = RW_CHART_STYLE_INIT;
                s3.color = FIG_INK;
                s3.dash = RW_DASH_DASHED;
                s3.line_width = 1.5;
                RW_TRY(rw_chart_refline(ax, 1, log10(2 * M_PI / edges[k]), &s3));
            }
        if (yhi > ylo) /* eight decades: what a filter removed stays below */
            rw_chart_axes_ylim(ax, fmax(ylo, yhi - 8.0) - 0.2, yhi + 0.5);
        if (c == 0) /* inside, where the spectra have fallen: the panels keep one width */
            rw_chart_legend(ax, RW_LEGEND_UPPER_RIGHT);
    }
    RW_TRY(rw_chart_save(ch, png_path));
cleanup:
    free(lx);
    free(ly);
    return close_chart(ch, rc, "irregularity", png_path);
}

/* ---- (10) bifurcation diagram of the hunting continuation --------------------------------- */

/* Speed range of the bifurcation diagram: the runs and the linear critical speed. */
static void bif_speed_range(const rw_fig_bifurcation_data *d, double *vlo_out, double *vhi_out)
{
    double vlo = INFINITY, vhi = -INFINITY;
    for (int i = 0; i < d->n; i++) {
        if (isfinite(d->speed_kmh[i])) {
            vlo = fmin(vlo, d->speed_kmh[i]);
            vhi = fmax(vhi, d->speed_kmh[i]);
        }
    }
    if (isfinite(d->v_lin_kmh)) {
        vlo = fmin(vlo, d->v_lin_kmh);
        vhi = fmax(vhi, d->v_lin_kmh);
    }
    if (!(vhi > vlo)) {
        vlo = isfinite(vlo) ? vlo - 10 : 0;
        vhi = vlo + 20;
    }
    *vlo_out = vlo;
    *vhi_out = vhi;
}

/* The runs: those with a cycle as the upper branch in speed order, the decayed ones
 * as hollow squares (xs, ys: room for 2 n + 2 values). */
static int bif_branches(rw_chart_axes *ax, const rw_fig_bifurcation_data *d, double *xs, double *ys)
{
    int n = d->n, nc = 0, nd = 0;
    /* upper branch: the runs with a cycle, in speed order (insertion sort, few points) */
    for (int i = 0; i < n; i++) {
        if (!d->alive[i] || !isfinite(d->amplitude_mm[i]))
            continue;
        int k = nc++;
        while (k > 0 && xs[k - 1] > d->speed_kmh[i]) {
            xs[k] = xs[k - 1];
            ys[k] = ys[k - 1];
            k--;
        }
        xs[k] = d->speed_kmh[i];
        ys[k] = d->amplitude_mm[i];
    }
    if (nc > 0) {
        rw_chart_style st = RW_CHART_STYLE_INIT;
        st.color = rw_chart_palette(0);
        st.marker = RW_MARKER_CIRCLE;
        st.marker_size = 9;
        st.label = "limit cycle (continuation)";
        RW_CHECK(rw_chart_line(ax, nc, xs, ys, &st));
    }
    for (int i = 0; i < n; i++) {
        if (d->alive[i])
            continue;
        xs[n + nd] = d->speed_kmh[i];
        ys[n + nd] = isfinite(d->amplitude_mm[i]) ? d->amplitude_mm[i] : 0.0;
        nd++;
    }
    if (nd > 0) {
        rw_chart_style st = hollow_squares(11, "no cycle (decayed)");
        RW_CHECK(rw_chart_line(ax, nd, xs + n, ys + n, &st));
    }
    return 0;
}

/* The zero branch (stable below the linear critical speed, unstable above) and the
 * linear and nonlinear critical speeds. */
static int bif_reference_lines(rw_chart_axes *ax, const rw_fig_bifurcation_data *d, double vlo, double vhi)
{
    double vl = isfinite(d->v_lin_kmh) ? fmin(fmax(d->v_lin_kmh, vlo), vhi) : vhi;
    double zx[2] = {vlo, vl}, zy[2] = {0, 0};
    rw_chart_style st = RW_CHART_STYLE_INIT;
    st.color = (rw_color){40, 40, 40, 255};
    st.label = "centred running, stable";
    RW_CHECK(rw_chart_line(ax, 2, zx, zy, &st));
    if (vl < vhi) {
        double ux[2] = {vl, vhi};
        st.dash = RW_DASH_DASHED;
        st.label = "centred running, unstable";
        RW_CHECK(rw_chart_line(ax, 2, ux, zy, &st));
    }
    if (isfinite(d->v_lin_kmh)) {
        rw_chart_style sl = RW_CHART_STYLE_INIT;
        sl.color = rw_chart_palette(2);
        sl.dash = RW_DASH_DOTTED;
        sl.line_width = 2;
        sl.label = "linear critical speed";
        RW_CHECK(rw_chart_refline(ax, 1, d->v_lin_kmh, &sl));
    }
    if (isfinite(d->v_crit_kmh)) {
        rw_chart_style sc = RW_CHART_STYLE_INIT;
        sc.color = FIG_LIMIT;
        sc.dash = RW_DASH_DASHED;
        sc.line_width = 2;
        sc.label = "nonlinear critical speed";
        RW_CHECK(rw_chart_refline(ax, 1, d->v_crit_kmh, &sc));
    }
    return 0;
}

int rw_figure_bifurcation(const char *png_path, const rw_fig_bifurcation_data *d)
{
    if (!d || d->n < 0 || (d->n > 0 && (!d->speed_kmh || !d->amplitude_mm || !d->alive)))
        return RW_ERROR(RW_EINPUT, "bifurcation figure: %d points with NULL arrays", d ? d->n : -1);
    int rc = 0;
    rw_chart *ch = NULL;
    double *xs = NULL, *ys = NULL;
    int n = d->n;
    xs = malloc(sizeof *xs * (size_t)(2 * n + 2));
    ys = malloc(sizeof *ys * (size_t)(2 * n + 2));
    if (!xs || !ys) {
        rc = RW_ERROR(RW_ENOMEM, "bifurcation figure");
        goto cleanup;
    }
    double vlo, vhi;
    bif_speed_range(d, &vlo, &vhi);
    const char *sub = "Bifurcation diagram of hunting (continuation of the limit cycle)";
    char title[160];
    if (!d->title && isfinite(d->mileage_km)) {
        snprintf(title, sizeof title, "%s, after %.0f km", sub, d->mileage_km);
        sub = title;
    }
    RW_TRY(new_chart(&ch, d->width_px, d->height_px, d->title, sub));
    rw_chart_axes *ax;
    RW_TRY(rw_chart_grid_axes(ch, &ax, 1, 1, 0, 0));
    RW_TRY(rw_chart_axes_labels(ax, NULL, "speed [km/h]", "lateral amplitude of the leading wheelset [mm]"));
    RW_TRY(bif_branches(ax, d, xs, ys));
    RW_TRY(bif_reference_lines(ax, d, vlo, vhi));
    rw_chart_axes_xlim(ax, vlo - 0.03 * (vhi - vlo), vhi + 0.03 * (vhi - vlo));
    rw_chart_legend(ax, RW_LEGEND_AUTO);
    RW_TRY(rw_chart_save(ch, png_path));
cleanup:
    free(xs);
    free(ys);
    return close_chart(ch, rc, "bifurcation", png_path);
}
