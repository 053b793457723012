/* railwear — chart API: layout, ticks, series, legend, colour maps, heat
 * maps and 3-D surfaces drawn on the canvas; text is queued and blended
 * into the pixels after the GL picture is resolved. */
#include "railwear/chart.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/png.h"
#include "railwear/text.h"
#include "railwear/vec.h"

enum { IT_LINE, IT_ERRBAR, IT_REFLINE, IT_RECT, IT_BARS, IT_TEXT, IT_HEAT, IT_HEATRGBA, IT_LEGEND_ONLY };
enum { AX_2D, AX_3D };

typedef struct item {
    int kind;
    int n;
    double *x, *y, *lo, *hi;   /* points, error bars; bars: x = edges (n + 1), y = heights */
    rw_chart_style st;
    char *label;
    rw_color fill;
    int vertical;
    double value;              /* refline */
    int nx, ny;                /* heat map */
    double *v;
    rw_color *rgba;
    int cmap;
    double vmin, vmax;
    char *text;
    int ha, va;
} item;

typedef struct text_job {
    double x, y, size;
    int rot, ha, va;
    rw_color color;
    char *s;
} text_job;

struct rw_chart_axes {
    rw_chart *ch;
    int kind;
    double cell_f[4];          /* left, top, width, height (fractions) */
    char *title, *xlabel, *ylabel, *zlabel;
    double xlim[2], ylim[2];
    int equal, inv_y, grid;
    item *items;
    int n_items;
    size_t cap_items;
    int legend_where;
    /* colour bar */
    int has_cb, cb_cmap;
    double cb_vmin, cb_vmax;
    char *cb_label;
    /* surface */
    int snx, sny, scmap;
    double *sx, *sy, *sz, azim, elev;
    /* resolved by layout */
    double cell[4];            /* px: x0, y0, x1, y1 */
    double p0x, p0y, p1x, p1y; /* plot area px */
    double x0, x1, y0, y1;     /* limits */
    double xstep, ystep;
    double lg[4];
    int legend_outside;
    rw_chart_axes *align;      /* shares left/right plot edges with this panel */
    double force_x0, force_x1; /* forced plot-area edges (NaN: free) */
};

struct rw_chart {
    int w, h;
    char *title;
    double fs_tick, fs_label, fs_title;
    rw_chart_axes **axes;
    int n_axes;
    size_t cap_axes;
    rw_canvas *cv;
    rw_font *font;
    text_job *texts;
    int n_texts;
    size_t cap_texts;
    uint8_t *pixels;
    int rendered;
    double top_band;
};

static const rw_color INK = {34, 34, 34, 255};
static const rw_color GRID = {222, 222, 222, 255};
static const rw_color WHITE = {255, 255, 255, 255};

/* ---------------------------------------------------------------- colours */

rw_color rw_chart_palette(int i)
{
    /* Okabe & Ito (2008) colour-blind safe set, black last */
    static const rw_color pal[8] = {{0, 114, 178, 255},  {213, 94, 0, 255},  {0, 158, 115, 255},
                                    {204, 121, 167, 255}, {230, 159, 0, 255}, {86, 180, 233, 255},
                                    {160, 140, 0, 255},   {0, 0, 0, 255}};
    if (i < 0)
        i = -i;
    return pal[i % 8];
}

/* Control points of the published maps (van der Walt & Smith, matplotlib
 * viridis / inferno) at t = 0, 1/9, ..., 1. */
static const uint8_t VIRIDIS[10][3] = {{68, 1, 84},    {72, 40, 120},  {62, 73, 137},  {49, 104, 142},
                                       {38, 130, 142}, {31, 158, 137}, {53, 183, 121}, {110, 206, 88},
                                       {181, 222, 43}, {253, 231, 37}};
static const uint8_t INFERNO[10][3] = {{0, 0, 4},      {27, 12, 65},   {74, 12, 107},  {120, 28, 109},
                                       {165, 44, 96},  {207, 68, 70},  {237, 105, 37}, {251, 155, 6},
                                       {247, 209, 61}, {252, 255, 164}};

rw_color rw_chart_colormap(int cmap, double t)
{
    if (!isfinite(t))
        return (rw_color){200, 200, 200, 255};
    if (t < 0)
        t = 0;
    if (t > 1)
        t = 1;
    const uint8_t(*cp)[3] = cmap == RW_CMAP_INFERNO ? INFERNO : VIRIDIS;
    if (cmap == RW_CMAP_VIRIDIS_LINES)
        t *= 0.86;
    double u = t * 9.0;
    int k = (int)floor(u);
    if (k > 8)
        k = 8;
    double f = u - k;
    rw_color c;
    c.r = (uint8_t)lround(cp[k][0] + f * (cp[k + 1][0] - cp[k][0]));
    c.g = (uint8_t)lround(cp[k][1] + f * (cp[k + 1][1] - cp[k][1]));
    c.b = (uint8_t)lround(cp[k][2] + f * (cp[k + 1][2] - cp[k][2]));
    c.a = 255;
    return c;
}

static rw_color darker(rw_color c, double f)
{
    return (rw_color){(uint8_t)(c.r * f), (uint8_t)(c.g * f), (uint8_t)(c.b * f), c.a};
}

/* ------------------------------------------------------------ allocation */

static char *dup_str(const char *s)
{
    if (!s)
        return NULL;
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

static int set_str(char **dst, const char *s)
{
    if (!s)
        return 0;
    char *d = dup_str(s);
    if (!d)
        return RW_ERROR(RW_ENOMEM, "chart string");
    free(*dst);
    *dst = d;
    return 0;
}

static double *dup_d(int n, const double *src)
{
    if (!src || n <= 0)
        return NULL;
    double *d = malloc(sizeof *d * (size_t)n);
    if (d)
        memcpy(d, src, sizeof *d * (size_t)n);
    return d;
}

static void item_free(item *it)
{
    free(it->x);
    free(it->y);
    free(it->lo);
    free(it->hi);
    free(it->label);
    free(it->v);
    free(it->rgba);
    free(it->text);
}

static void axes_free(rw_chart_axes *ax)
{
    if (!ax)
        return;
    for (int i = 0; i < ax->n_items; i++)
        item_free(&ax->items[i]);
    free(ax->items);
    free(ax->title);
    free(ax->xlabel);
    free(ax->ylabel);
    free(ax->zlabel);
    free(ax->cb_label);
    free(ax->sx);
    free(ax->sy);
    free(ax->sz);
    free(ax);
}

void rw_chart_free(rw_chart *ch)
{
    if (!ch)
        return;
    for (int i = 0; i < ch->n_axes; i++)
        axes_free(ch->axes[i]);
    free(ch->axes);
    for (int i = 0; i < ch->n_texts; i++)
        free(ch->texts[i].s);
    free(ch->texts);
    free(ch->title);
    rw_canvas_free(ch->cv);
    rw_text_font_free(ch->font);
    free(ch);
}

int rw_chart_new(rw_chart **out, int width_px, int height_px)
{
    *out = NULL;
    if (width_px < 64 || height_px < 64 || width_px > 8192 || height_px > 8192)
        return RW_ERROR(RW_EINPUT, "figure size %d x %d px outside 64 .. 8192", width_px, height_px);
    rw_chart *ch = calloc(1, sizeof *ch);
    if (!ch)
        return RW_ERROR(RW_ENOMEM, "chart");
    ch->w = width_px;
    ch->h = height_px;
    double s = sqrt((double)width_px * height_px / (1600.0 * 1000.0));
    ch->fs_tick = fmax(16.0, 18.0 * s);
    ch->fs_label = fmax(17.0, 21.0 * s);
    ch->fs_title = fmax(19.0, 26.0 * s);
    *out = ch;
    return 0;
}

int rw_chart_width(const rw_chart *ch) { return ch->w; }
int rw_chart_height(const rw_chart *ch) { return ch->h; }

int rw_chart_title(rw_chart *ch, const char *title) { return set_str(&ch->title, title); }

void rw_chart_font_sizes(rw_chart *ch, double tick_px, double label_px, double title_px)
{
    if (tick_px > 0)
        ch->fs_tick = tick_px;
    if (label_px > 0)
        ch->fs_label = label_px;
    if (title_px > 0)
        ch->fs_title = title_px;
}

int rw_chart_add_axes(rw_chart *ch, rw_chart_axes **out, double left, double top, double width, double height)
{
    *out = NULL;
    if (!(width > 0 && height > 0))
        return RW_ERROR(RW_EINPUT, "panel size %g x %g (figure fractions) must be positive", width, height);
    RW_CHECK(RW_VEC_RESERVE(ch->axes, ch->cap_axes, (size_t)ch->n_axes + 1, 8));
    rw_chart_axes *ax = calloc(1, sizeof *ax);
    if (!ax)
        return RW_ERROR(RW_ENOMEM, "chart panel");
    ax->ch = ch;
    ax->kind = AX_2D;
    ax->cell_f[0] = left;
    ax->cell_f[1] = top;
    ax->cell_f[2] = width;
    ax->cell_f[3] = height;
    ax->xlim[0] = ax->xlim[1] = ax->ylim[0] = ax->ylim[1] = NAN;
    ax->grid = 1;
    ax->force_x0 = ax->force_x1 = NAN;
    ax->azim = -60;
    ax->elev = 30;
    ch->axes[ch->n_axes++] = ax;
    *out = ax;
    return 0;
}

int rw_chart_grid_axes(rw_chart *ch, rw_chart_axes **out, int rows, int cols, int row, int col)
{
    if (rows < 1 || cols < 1 || row < 0 || col < 0 || row >= rows || col >= cols)
        return RW_ERROR(RW_EINPUT, "panel (%d, %d) outside a %d x %d grid", row, col, rows, cols);
    return rw_chart_add_axes(ch, out, (double)col / cols, (double)row / rows, 1.0 / cols, 1.0 / rows);
}

int rw_chart_axes_labels(rw_chart_axes *ax, const char *title, const char *xlabel, const char *ylabel)
{
    RW_CHECK(set_str(&ax->title, title));
    RW_CHECK(set_str(&ax->xlabel, xlabel));
    RW_CHECK(set_str(&ax->ylabel, ylabel));
    return 0;
}

void rw_chart_axes_xlim(rw_chart_axes *ax, double lo, double hi)
{
    ax->xlim[0] = lo;
    ax->xlim[1] = hi;
}

void rw_chart_axes_ylim(rw_chart_axes *ax, double lo, double hi)
{
    ax->ylim[0] = lo;
    ax->ylim[1] = hi;
}

void rw_chart_axes_equal(rw_chart_axes *ax, int on) { ax->equal = on != 0; }
void rw_chart_axes_invert_y(rw_chart_axes *ax, int on) { ax->inv_y = on != 0; }
void rw_chart_axes_grid(rw_chart_axes *ax, int on) { ax->grid = on != 0; }

int rw_chart_axes_align_x(rw_chart_axes *ax, rw_chart_axes *ref)
{
    if (!ref || ref == ax || ref->ch != ax->ch)
        return RW_ERROR(RW_EINPUT, "x alignment needs another panel of the same figure");
    ax->align = ref;
    return 0;
}
void rw_chart_legend(rw_chart_axes *ax, int where) { ax->legend_where = where; }

static int new_item(rw_chart_axes *ax, item **out, int kind, const rw_chart_style *st)
{
    RW_CHECK(RW_VEC_RESERVE(ax->items, ax->cap_items, (size_t)ax->n_items + 1, 16));
    item *it = &ax->items[ax->n_items];
    memset(it, 0, sizeof *it);
    it->kind = kind;
    rw_chart_style def = RW_CHART_STYLE_INIT;
    it->st = st ? *st : def;
    it->st.label = NULL;
    if (st && st->label) {
        it->label = dup_str(st->label);
        if (!it->label)
            return RW_ERROR(RW_ENOMEM, "legend label");
    }
    ax->n_items++;
    *out = it;
    return 0;
}

/* Drop the last item after a failed copy. */
static int undo_item(rw_chart_axes *ax)
{
    ax->n_items--;
    item_free(&ax->items[ax->n_items]);
    return RW_ERROR(RW_ENOMEM, "chart data copy");
}

/* A new item of n points (x, y), copied. */
static int xy_item(rw_chart_axes *ax, item **out, int kind, int n, const double *x, const double *y,
                   const rw_chart_style *st)
{
    item *it;
    RW_CHECK(new_item(ax, &it, kind, st));
    it->n = n;
    if (n > 0) {
        it->x = dup_d(n, x);
        it->y = dup_d(n, y);
        if (!it->x || !it->y)
            return undo_item(ax);
    }
    *out = it;
    return 0;
}

int rw_chart_line(rw_chart_axes *ax, int n, const double *x, const double *y, const rw_chart_style *st)
{
    if (n < 0 || (n > 0 && (!x || !y)))
        return RW_ERROR(RW_EINPUT, "line series with %d points and NULL data", n);
    item *it;
    return xy_item(ax, &it, IT_LINE, n, x, y, st);
}

int rw_chart_errorbar(rw_chart_axes *ax, int n, const double *x, const double *y, const double *lo,
                      const double *hi, const rw_chart_style *st)
{
    if (n < 0 || (n > 0 && (!x || !y)))
        return RW_ERROR(RW_EINPUT, "error-bar series with %d points and NULL data", n);
    item *it;
    RW_CHECK(xy_item(ax, &it, IT_ERRBAR, n, x, y, st));
    if (n > 0) {
        it->lo = dup_d(n, lo);
        it->hi = dup_d(n, hi);
        if ((lo && !it->lo) || (hi && !it->hi))
            return undo_item(ax);
    }
    return 0;
}

int rw_chart_refline(rw_chart_axes *ax, int vertical, double value, const rw_chart_style *st)
{
    item *it;
    RW_CHECK(new_item(ax, &it, IT_REFLINE, st));
    it->vertical = vertical;
    it->value = value;
    return 0;
}

int rw_chart_rect(rw_chart_axes *ax, double x0, double y0, double x1, double y1, const rw_chart_style *st)
{
    double xs[5] = {x0, x1, x1, x0, x0}, ys[5] = {y0, y0, y1, y1, y0};
    item *it;
    return xy_item(ax, &it, IT_RECT, 5, xs, ys, st);
}

int rw_chart_bars(rw_chart_axes *ax, int n, const double *edges, const double *h, rw_color fill,
                  const rw_chart_style *st)
{
    if (n < 1 || !edges || !h)
        return RW_ERROR(RW_EINPUT, "histogram needs at least one bin");
    item *it;
    RW_CHECK(new_item(ax, &it, IT_BARS, st));
    it->n = n;
    it->fill = fill;
    it->x = dup_d(n + 1, edges);
    it->y = dup_d(n, h);
    if (!it->x || !it->y)
        return undo_item(ax);
    return 0;
}

int rw_chart_annotate(rw_chart_axes *ax, double x, double y, const char *text, int halign, int valign,
                      rw_color color)
{
    item *it;
    RW_CHECK(new_item(ax, &it, IT_TEXT, NULL));
    it->value = x;
    it->vmin = y;
    it->ha = halign;
    it->va = valign;
    it->fill = color;
    it->text = dup_str(text ? text : "");
    if (!it->text)
        return undo_item(ax);
    return 0;
}

static int check_grid(int nx, int ny, const double *x, const double *y)
{
    if (nx < 1 || ny < 1 || !x || !y)
        return RW_ERROR(RW_EINPUT, "heat map grid %d x %d without coordinates", nx, ny);
    for (int i = 0; i < nx; i++)
        if (!isfinite(x[i]) || (i > 0 && !(x[i] > x[i - 1])))
            return RW_ERROR(RW_EINPUT, "heat map x[%d] = %g is not increasing", i, x[i]);
    for (int j = 0; j < ny; j++)
        if (!isfinite(y[j]) || (j > 0 && !(y[j] > y[j - 1])))
            return RW_ERROR(RW_EINPUT, "heat map y[%d] = %g is not increasing", j, y[j]);
    return 0;
}

/* A new item on the grid of nx x ny points (x, y), the coordinates copied. */
static int grid_item(rw_chart_axes *ax, item **out, int kind, int nx, int ny, const double *x, const double *y)
{
    item *it;
    RW_CHECK(new_item(ax, &it, kind, NULL));
    it->nx = nx;
    it->ny = ny;
    it->x = dup_d(nx, x);
    it->y = dup_d(ny, y);
    if (!it->x || !it->y)
        return undo_item(ax);
    *out = it;
    return 0;
}

int rw_chart_heatmap(rw_chart_axes *ax, int nx, int ny, const double *x, const double *y, const double *v,
                     int cmap, double vmin, double vmax)
{
    RW_CHECK(check_grid(nx, ny, x, y));
    if (!v)
        return RW_ERROR(RW_EINPUT, "heat map without values");
    if (!(vmax > vmin)) {
        vmin = INFINITY;
        vmax = -INFINITY;
        for (int k = 0; k < nx * ny; k++)
            if (isfinite(v[k])) {
                vmin = fmin(vmin, v[k]);
                vmax = fmax(vmax, v[k]);
            }
        if (!(vmax > vmin)) {
            double c = isfinite(vmin) ? vmin : 0.0;
            vmin = c - 0.5;
            vmax = c + 0.5;
        }
    }
    item *it;
    RW_CHECK(grid_item(ax, &it, IT_HEAT, nx, ny, x, y));
    it->cmap = cmap;
    it->vmin = vmin;
    it->vmax = vmax;
    it->v = dup_d(nx * ny, v);
    if (!it->v)
        return undo_item(ax);
    return 0;
}

int rw_chart_heatmap_rgba(rw_chart_axes *ax, int nx, int ny, const double *x, const double *y,
                          const rw_color *colors)
{
    RW_CHECK(check_grid(nx, ny, x, y));
    if (!colors)
        return RW_ERROR(RW_EINPUT, "heat map without colours");
    item *it;
    RW_CHECK(grid_item(ax, &it, IT_HEATRGBA, nx, ny, x, y));
    it->rgba = malloc(sizeof *it->rgba * (size_t)nx * (size_t)ny);
    if (!it->rgba)
        return undo_item(ax);
    memcpy(it->rgba, colors, sizeof *it->rgba * (size_t)nx * (size_t)ny);
    return 0;
}

int rw_chart_colorbar(rw_chart_axes *ax, int cmap, double vmin, double vmax, const char *label)
{
    if (!(vmax > vmin) || !isfinite(vmin) || !isfinite(vmax))
        return RW_ERROR(RW_EINPUT, "colour bar range [%g, %g] is empty", vmin, vmax);
    ax->has_cb = 1;
    ax->cb_cmap = cmap;
    ax->cb_vmin = vmin;
    ax->cb_vmax = vmax;
    return set_str(&ax->cb_label, label);
}

int rw_chart_legend_entry(rw_chart_axes *ax, const rw_chart_style *st)
{
    if (!st || !st->label)
        return RW_ERROR(RW_EINPUT, "legend entry without a label");
    item *it;
    return new_item(ax, &it, IT_LEGEND_ONLY, st);
}

int rw_chart_surface(rw_chart_axes *ax, int nx, int ny, const double *x, const double *y, const double *z,
                     int cmap, double azimuth_deg, double elevation_deg, const char *zlabel)
{
    RW_CHECK(check_grid(nx, ny, x, y));
    if (nx < 2 || ny < 2 || !z)
        return RW_ERROR(RW_EINPUT, "surface needs at least 2 x 2 values (got %d x %d)", nx, ny);
    for (int k = 0; k < nx * ny; k++)
        if (!isfinite(z[k]))
            return RW_ERROR(RW_EINPUT, "surface value %d is %g", k, z[k]);
    free(ax->sx);
    free(ax->sy);
    free(ax->sz);
    ax->sx = dup_d(nx, x);
    ax->sy = dup_d(ny, y);
    ax->sz = dup_d(nx * ny, z);
    if (!ax->sx || !ax->sy || !ax->sz)
        return RW_ERROR(RW_ENOMEM, "surface copy");
    ax->kind = AX_3D;
    ax->snx = nx;
    ax->sny = ny;
    ax->scmap = cmap;
    ax->azim = isfinite(azimuth_deg) && azimuth_deg != 0 ? azimuth_deg : -60.0;
    ax->elev = isfinite(elevation_deg) && elevation_deg != 0 ? elevation_deg : 30.0;
    return set_str(&ax->zlabel, zlabel);
}

/* ------------------------------------------------------------ ticks, text */

double rw_chart_nice_step(double lo, double hi, int target)
{
    double span = fabs(hi - lo);
    if (!(span > 0) || !isfinite(span))
        return 1.0;
    if (target < 1)
        target = 1;
    double raw = span / target;
    double p = pow(10.0, floor(log10(raw)));
    double m = raw / p;
    double k = m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0;
    return k * p;
}

/* Superscript form of a small integer ("⁻⁵"). */
static void superscript(char *out, size_t n, int e)
{
    static const char *digit[10] = {"\xe2\x81\xb0", "\xc2\xb9", "\xc2\xb2", "\xc2\xb3", "\xe2\x81\xb4",
                                    "\xe2\x81\xb5", "\xe2\x81\xb6", "\xe2\x81\xb7", "\xe2\x81\xb8", "\xe2\x81\xb9"};
    char num[16];
    snprintf(num, sizeof num, "%d", e < 0 ? -e : e);
    size_t len = 0;
    out[0] = '\0';
    if (e < 0 && len + 4 < n) {
        memcpy(out, "\xe2\x81\xbb", 3);
        len = 3;
    }
    for (const char *p = num; *p && len + 4 < n; p++) {
        size_t dl = strlen(digit[*p - '0']);
        memcpy(out + len, digit[*p - '0'], dl);
        len += dl;
    }
    out[len] = '\0';
}

/* Tick label with as many decimals as the step needs; U+2212 for minus.
 * mag is the largest |value| of the axis: very large or very small axes
 * use a common power of ten ("4.5×10⁻⁵") so labels stay comparable. */
static void fmt_tick(char *buf, size_t n, double v, double step, double mag)
{
    if (fabs(v) < step * 1e-6)
        v = 0.0;
    char tmp[40];
    if (mag >= 1e6 || step < 1e-4) {
        int e = (int)floor(log10(mag > 0 ? mag : step));
        double f = pow(10.0, -e);
        int dec = (int)ceil(-log10(step * f) - 1e-9);
        dec = dec < 0 ? 0 : (dec > 6 ? 6 : dec);
        if (v == 0.0) {
            snprintf(tmp, sizeof tmp, "0");
        } else {
            char sup[24];
            superscript(sup, sizeof sup, e);
            snprintf(tmp, sizeof tmp, "%.*f\xc3\x97" "10%s", dec, v * f, sup);
        }
    } else {
        int dec = step >= 1.0 ? 0 : (int)ceil(-log10(step) - 1e-9);
        if (dec > 8)
            dec = 8;
        snprintf(tmp, sizeof tmp, "%.*f", dec, v);
    }
    if (tmp[0] == '-')
        snprintf(buf, n, "\xe2\x88\x92%s", tmp + 1);
    else
        snprintf(buf, n, "%s", tmp);
}

/* First tick index k with k * step >= lo (tolerant), count of ticks in [lo, hi]. */
static int tick_range(double lo, double hi, double step, double *first)
{
    double k0 = ceil(lo / step - 1e-9);
    double k1 = floor(hi / step + 1e-9);
    *first = k0;
    int n = (int)(k1 - k0) + 1;
    return n < 0 ? 0 : (n > 200 ? 200 : n);
}

static int push_text(rw_chart *ch, double x, double y, double size, int rot, int ha, int va, rw_color color,
                     const char *s)
{
    if (!s || !*s)
        return 0;
    RW_CHECK(RW_VEC_RESERVE(ch->texts, ch->cap_texts, (size_t)ch->n_texts + 1, 256));
    char *d = dup_str(s);
    if (!d)
        return RW_ERROR(RW_ENOMEM, "chart text");
    ch->texts[ch->n_texts++] = (text_job){x, y, size, rot, ha, va, color, d};
    return 0;
}

static double text_w(rw_chart *ch, double size, const char *s)
{
    rw_text_extent e;
    if (!s || rw_text_measure(ch->font, size, s, &e) < 0)
        return 0;
    return e.width;
}

static double text_h(rw_chart *ch, double size)
{
    rw_text_extent e;
    if (rw_text_measure(ch->font, size, "", &e) < 0)
        return size * 1.2;
    return e.ascent + e.descent;
}

/* Widest tick label of [lo, hi] with step. */
static double ticks_width(rw_chart *ch, double lo, double hi, double step)
{
    double k0, w = 0;
    int n = tick_range(lo, hi, step, &k0);
    char buf[64];
    for (int i = 0; i < n; i++) {
        fmt_tick(buf, sizeof buf, (k0 + i) * step, step, fmax(fabs(lo), fabs(hi)));
        w = fmax(w, text_w(ch, ch->fs_tick, buf));
    }
    return w;
}

/* ---------------------------------------------------------------- layout */

static double mapx(const rw_chart_axes *ax, double x)
{
    return ax->p0x + (x - ax->x0) / (ax->x1 - ax->x0) * (ax->p1x - ax->p0x);
}

static double mapy(const rw_chart_axes *ax, double y)
{
    double f = (y - ax->y0) / (ax->y1 - ax->y0);
    return ax->inv_y ? ax->p0y + f * (ax->p1y - ax->p0y) : ax->p1y - f * (ax->p1y - ax->p0y);
}

static void grow(double *lo, double *hi, double v)
{
    if (!isfinite(v))
        return;
    if (v < *lo)
        *lo = v;
    if (v > *hi)
        *hi = v;
}

/* Cell edges of grid centres c[n]: e[0..n]. */
static double cell_edge(const double *c, int n, int k)
{
    if (n == 1)
        return k == 0 ? c[0] - 0.5 : c[0] + 0.5;
    if (k == 0)
        return c[0] - 0.5 * (c[1] - c[0]);
    if (k == n)
        return c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]);
    return 0.5 * (c[k - 1] + c[k]);
}

static void data_limits(rw_chart_axes *ax)
{
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    int padx = 0, pady = 0, bars = 0;
    for (int i = 0; i < ax->n_items; i++) {
        item *it = &ax->items[i];
        switch (it->kind) {
        case IT_LINE:
        case IT_ERRBAR:
        case IT_RECT:
            for (int k = 0; k < it->n; k++) {
                if (!isfinite(it->x[k]) || !isfinite(it->y[k]))
                    continue;
                grow(&xlo, &xhi, it->x[k]);
                grow(&ylo, &yhi, it->y[k]);
                if (it->lo)
                    grow(&ylo, &yhi, it->y[k] - it->lo[k]);
                if (it->hi)
                    grow(&ylo, &yhi, it->y[k] + it->hi[k]);
            }
            if (it->kind != IT_RECT)
                padx = pady = 1;
            break;
        case IT_REFLINE:
            if (it->vertical)
                grow(&xlo, &xhi, it->value);
            else
                grow(&ylo, &yhi, it->value);
            break;
        case IT_BARS:
            for (int k = 0; k <= it->n; k++)
                grow(&xlo, &xhi, it->x[k]);
            grow(&ylo, &yhi, 0.0);
            for (int k = 0; k < it->n; k++)
                grow(&ylo, &yhi, it->y[k]);
            bars = 1;
            break;
        case IT_HEAT:
        case IT_HEATRGBA:
            grow(&xlo, &xhi, cell_edge(it->x, it->nx, 0));
            grow(&xlo, &xhi, cell_edge(it->x, it->nx, it->nx));
            grow(&ylo, &yhi, cell_edge(it->y, it->ny, 0));
            grow(&ylo, &yhi, cell_edge(it->y, it->ny, it->ny));
            break;
        default:
            break;
        }
    }
    if (!(xhi >= xlo)) {
        xlo = 0;
        xhi = 1;
    }
    if (!(yhi >= ylo)) {
        ylo = 0;
        yhi = 1;
    }
    /* a flat series gets a range around its value; spans below 1e-4 of the
     * magnitude are rounding noise and are widened to that */
    double xmin_span = 1e-4 * fmax(fabs(xlo), fabs(xhi)), ymin_span = 1e-4 * fmax(fabs(ylo), fabs(yhi));
    if (xhi == xlo && xlo == 0) {
        xlo = -1;
        xhi = 1;
    } else if (xhi - xlo < xmin_span) {
        double c = 0.5 * (xlo + xhi);
        xlo = c - 0.5 * xmin_span;
        xhi = c + 0.5 * xmin_span;
    }
    if (yhi == ylo && ylo == 0) {
        ylo = -1;
        yhi = 1;
    } else if (yhi - ylo < ymin_span) {
        double c = 0.5 * (ylo + yhi);
        ylo = c - 0.5 * ymin_span;
        yhi = c + 0.5 * ymin_span;
    }
    if (padx) {
        double d = 0.03 * (xhi - xlo);
        xlo -= d;
        xhi += d;
    }
    if (pady || bars) {
        double d = 0.04 * (yhi - ylo);
        if (!(bars && !pady && ylo == 0))
            ylo -= d;
        yhi += d;
    }
    if (isfinite(ax->xlim[0]))
        xlo = ax->xlim[0];
    if (isfinite(ax->xlim[1]))
        xhi = ax->xlim[1];
    if (isfinite(ax->ylim[0]))
        ylo = ax->ylim[0];
    if (isfinite(ax->ylim[1]))
        yhi = ax->ylim[1];
    if (!(xhi > xlo))
        xhi = xlo + 1;
    if (!(yhi > ylo))
        yhi = ylo + 1;
    ax->x0 = xlo;
    ax->x1 = xhi;
    ax->y0 = ylo;
    ax->y1 = yhi;
}

typedef struct legend_box {
    int n;
    double w, h, row, sample, pad;
} legend_box;

static int has_label(const item *it) { return it->label != NULL; }

static void legend_size(rw_chart_axes *ax, legend_box *lb)
{
    rw_chart *ch = ax->ch;
    double fs = ch->fs_tick;
    memset(lb, 0, sizeof *lb);
    double tw = 0;
    for (int i = 0; i < ax->n_items; i++)
        if (has_label(&ax->items[i])) {
            lb->n++;
            tw = fmax(tw, text_w(ch, fs, ax->items[i].label));
        }
    lb->pad = 0.6 * fs;
    lb->row = 1.5 * fs;
    lb->sample = 2.6 * fs;
    lb->w = 2 * lb->pad + lb->sample + 0.6 * fs + tw;
    lb->h = 2 * lb->pad + lb->n * lb->row - 0.3 * fs;
}

static void colorbar_ticks(const rw_chart_axes *ax, double *step)
{
    double len = ax->p1y - ax->p0y;
    int target = (int)fmax(3, len / 70);
    *step = rw_chart_nice_step(ax->cb_vmin, ax->cb_vmax, target);
}

/* Width the colour bar needs right of the plot area. */
static double colorbar_width(const rw_chart_axes *ax)
{
    if (!ax->has_cb)
        return 0;
    rw_chart *ch = ax->ch;
    double fs = ch->fs_tick, step;
    colorbar_ticks(ax, &step);
    double w = 0.9 * fs + 1.3 * fs + 0.45 * fs + 0.4 * fs + ticks_width(ch, ax->cb_vmin, ax->cb_vmax, step);
    if (ax->cb_label)
        w += 0.6 * fs + text_h(ch, ch->fs_label);
    return w + 0.5 * fs;
}

static void layout_2d(rw_chart_axes *ax)
{
    rw_chart *ch = ax->ch;
    double fs = ch->fs_tick, tick_len = 0.45 * fs, pad = 0.5 * fs;
    double th = text_h(ch, fs), lh = text_h(ch, ch->fs_label);
    double top = ax->title ? 0.5 * fs + text_h(ch, ch->fs_label * 1.05) + 0.5 * fs : 0.9 * fs;
    double bottom = tick_len + 0.35 * fs + th + (ax->xlabel ? 0.35 * fs + lh : 0) + pad;
    double left_fixed = tick_len + 0.4 * fs + (ax->ylabel ? 0.5 * fs + lh : 0) + pad;
    double left = left_fixed + 4 * fs;
    double right = 1.6 * fs;
    legend_box lb;
    legend_size(ax, &lb);
    data_limits(ax);
    double bx0 = ax->x0, bx1 = ax->x1, by0 = ax->y0, by1 = ax->y1;
    for (int pass = 0; pass < 3; pass++) {
        ax->x0 = bx0;
        ax->x1 = bx1;
        ax->y0 = by0;
        ax->y1 = by1;
        ax->p0x = floor(ax->cell[0] + left);
        ax->p1x = floor(ax->cell[2] - right);
        ax->p0y = floor(ax->cell[1] + top);
        ax->p1y = floor(ax->cell[3] - bottom);
        /* the colour bar and an outside legend take room on the right */
        double cbw = colorbar_width(ax);
        double lgw = ax->legend_outside ? lb.w + 0.8 * fs : 0;
        ax->p1x = floor(ax->cell[2] - right - cbw - lgw);
        if (cbw > 0 || lgw > 0)
            ax->p1x = floor(ax->cell[2] - cbw - lgw - 0.5 * fs);
        if (isfinite(ax->force_x0))
            ax->p0x = ax->force_x0;
        if (isfinite(ax->force_x1))
            ax->p1x = ax->force_x1;
        if (ax->p1x < ax->p0x + 20)
            ax->p1x = ax->p0x + 20;
        if (ax->p1y < ax->p0y + 20)
            ax->p1y = ax->p0y + 20;
        double pw = ax->p1x - ax->p0x, ph = ax->p1y - ax->p0y;
        if (ax->equal) {
            double sx = (ax->x1 - ax->x0) / pw, sy = (ax->y1 - ax->y0) / ph;
            if (sx > sy) {
                double c = 0.5 * (ax->y0 + ax->y1), half = 0.5 * sx * ph;
                ax->y0 = c - half;
                ax->y1 = c + half;
            } else {
                double c = 0.5 * (ax->x0 + ax->x1), half = 0.5 * sy * pw;
                ax->x0 = c - half;
                ax->x1 = c + half;
            }
        }
        ax->xstep = rw_chart_nice_step(ax->x0, ax->x1, (int)fmax(3, pw / 150));
        ax->ystep = rw_chart_nice_step(ax->y0, ax->y1, (int)fmax(3, ph / 90));
        double ytw = ticks_width(ch, ax->y0, ax->y1, ax->ystep);
        double nl = left_fixed + ytw;
        if (fabs(nl - left) < 0.5)
            break;
        left = nl;
    }
}

/* ------------------------------------------------------------- primitives */

static void hrule(rw_canvas *cv, double x0, double x1, double y, double t, rw_color c)
{
    double y0 = floor(y - 0.5 * t + 0.5);
    rw_canvas_fill_rect(cv, x0, y0, x1, y0 + t, c);
}

static void vrule(rw_canvas *cv, double y0, double y1, double x, double t, rw_color c)
{
    double x0 = floor(x - 0.5 * t + 0.5);
    rw_canvas_fill_rect(cv, x0, y0, x0 + t, y1, c);
}

static int dash_pattern(int dash, double w, double *out)
{
    double u = fmax(w, 1.5);
    switch (dash) {
    case RW_DASH_DASHED:
        out[0] = 3.5 * u + 4;
        out[1] = 2.0 * u + 3;
        return 2;
    case RW_DASH_DOTTED:
        out[0] = u;
        out[1] = 1.6 * u + 1;
        return 2;
    case RW_DASH_DASHDOT:
        out[0] = 3.5 * u + 4;
        out[1] = 1.6 * u + 2;
        out[2] = u;
        out[3] = 1.6 * u + 2;
        return 4;
    default:
        return 0;
    }
}

static void scaled_poly(double *out, const double *in, int n, double cx, double cy, double f)
{
    for (int k = 0; k < n; k++) {
        out[2 * k] = cx + f * (in[2 * k] - cx);
        out[2 * k + 1] = cy + f * (in[2 * k + 1] - cy);
    }
}

static void draw_marker(rw_canvas *cv, int type, double cx, double cy, double size, rw_color col, int hollow)
{
    double r = 0.5 * size;
    if (r <= 0 || type == RW_MARKER_NONE)
        return;
    rw_color edge = hollow ? col : darker(col, 0.55);
    double e = hollow ? fmax(2.0, size / 6.0) : fmax(1.0, size / 10.0);
    rw_color inner = hollow ? WHITE : col;
    double poly[8], in[8];
    int np = 0;
    switch (type) {
    case RW_MARKER_CIRCLE:
        rw_canvas_disc(cv, cx, cy, r, edge);
        rw_canvas_disc(cv, cx, cy, r - e, inner);
        return;
    case RW_MARKER_SQUARE:
        r *= 0.88;
        rw_canvas_fill_rect(cv, cx - r, cy - r, cx + r, cy + r, edge);
        rw_canvas_fill_rect(cv, cx - r + e, cy - r + e, cx + r - e, cy + r - e, inner);
        return;
    case RW_MARKER_TRIANGLE:
        r *= 1.12;
        poly[0] = cx; poly[1] = cy - r;
        poly[2] = cx + 0.866 * r; poly[3] = cy + 0.5 * r;
        poly[4] = cx - 0.866 * r; poly[5] = cy + 0.5 * r;
        np = 3;
        break;
    case RW_MARKER_DIAMOND:
        r *= 1.1;
        poly[0] = cx; poly[1] = cy - r;
        poly[2] = cx + 0.8 * r; poly[3] = cy;
        poly[4] = cx; poly[5] = cy + r;
        poly[6] = cx - 0.8 * r; poly[7] = cy;
        np = 4;
        break;
    case RW_MARKER_CROSS: {
        double t = fmax(2.0, size / 5.0), a = r * 0.8;
        double l1[4] = {cx - a, cy - a, cx + a, cy + a}, l2[4] = {cx - a, cy + a, cx + a, cy - a};
        rw_canvas_polyline(cv, 2, l1, t, col, NULL, 0, 0);
        rw_canvas_polyline(cv, 2, l2, t, col, NULL, 0, 0);
        return;
    }
    default:
        return;
    }
    rw_canvas_fill_convex(cv, np, poly, edge);
    /* inner: shrink about the centroid so the edge is about e wide */
    double f = type == RW_MARKER_TRIANGLE ? 1.0 - 2.0 * e / r : 1.0 - 1.5 * e / r;
    double gx = 0, gy = 0;
    for (int k = 0; k < np; k++) {
        gx += poly[2 * k] / np;
        gy += poly[2 * k + 1] / np;
    }
    if (f > 0.05) {
        scaled_poly(in, poly, np, gx, gy, f);
        rw_canvas_fill_convex(cv, np, in, inner);
    }
}

/* Pixel coordinates of a series (NaN kept) into a scratch array. */
static int to_pixels(const rw_chart_axes *ax, int n, const double *x, const double *y, double **buf)
{
    double *p = malloc(sizeof *p * 2 * (size_t)(n > 0 ? n : 1));
    if (!p)
        return RW_ERROR(RW_ENOMEM, "pixel coordinates");
    for (int k = 0; k < n; k++) {
        int ok = isfinite(x[k]) && isfinite(y[k]);
        p[2 * k] = ok ? mapx(ax, x[k]) : NAN;
        p[2 * k + 1] = ok ? mapy(ax, y[k]) : NAN;
    }
    *buf = p;
    return 0;
}

static int styled_line(rw_canvas *cv, int n, const double *pxy, const rw_chart_style *st, int closed)
{
    if (st->line_width <= 0)
        return 0;
    double dash[4];
    int nd = dash_pattern(st->dash, st->line_width, dash);
    return rw_canvas_polyline(cv, n, pxy, st->line_width, st->color, nd ? dash : NULL, nd, closed);
}

static void heat_cells(rw_canvas *cv, const rw_chart_axes *ax, const item *it)
{
    size_t cells = (size_t)it->nx * (size_t)it->ny;
    float *xyz = malloc(sizeof *xyz * cells * 18);
    uint8_t *rgba = malloc(cells * 24);
    if (!xyz || !rgba) {
        free(xyz);
        free(rgba);
        return;
    }
    int nv = 0;
    for (int j = 0; j < it->ny; j++) {
        double ya = mapy(ax, cell_edge(it->y, it->ny, j)), yb = mapy(ax, cell_edge(it->y, it->ny, j + 1));
        for (int i = 0; i < it->nx; i++) {
            rw_color c;
            if (it->kind == IT_HEAT) {
                double v = it->v[(size_t)j * it->nx + i];
                if (!isfinite(v))
                    continue;
                c = rw_chart_colormap(it->cmap, (v - it->vmin) / (it->vmax - it->vmin));
            } else {
                c = it->rgba[(size_t)j * it->nx + i];
                if (c.a == 0)
                    continue;
            }
            double xa = mapx(ax, cell_edge(it->x, it->nx, i)), xb = mapx(ax, cell_edge(it->x, it->nx, i + 1));
            double q[12] = {xa, ya, xb, ya, xb, yb, xa, ya, xb, yb, xa, yb};
            for (int k = 0; k < 6; k++) {
                xyz[3 * nv] = (float)q[2 * k];
                xyz[3 * nv + 1] = (float)q[2 * k + 1];
                xyz[3 * nv + 2] = 0.0f;
                memcpy(rgba + 4 * nv, &c, 4);
                nv++;
            }
        }
    }
    rw_canvas_triangles(cv, nv, xyz, rgba, 0);
    free(xyz);
    free(rgba);
}

static int draw_item(rw_chart_axes *ax, const item *it)
{
    rw_canvas *cv = ax->ch->cv;
    int rc = 0;
    double *p = NULL;
    switch (it->kind) {
    case IT_LINE:
    case IT_RECT:
        RW_TRY(to_pixels(ax, it->n, it->x, it->y, &p));
        RW_TRY(styled_line(cv, it->n, p, &it->st, 0));
        for (int k = 0; k < it->n; k++)
            if (isfinite(p[2 * k]))
                draw_marker(cv, it->st.marker, p[2 * k], p[2 * k + 1], it->st.marker_size, it->st.color,
                            it->st.marker_hollow);
        break;
    case IT_ERRBAR: {
        RW_TRY(to_pixels(ax, it->n, it->x, it->y, &p));
        RW_TRY(styled_line(cv, it->n, p, &it->st, 0));
        double t = fmax(1.5, 0.6 * (it->st.line_width > 0 ? it->st.line_width : 2.5));
        double cap = 0.35 * it->st.marker_size + 2;
        for (int k = 0; k < it->n; k++) {
            if (!isfinite(p[2 * k]))
                continue;
            double lo = it->lo ? it->lo[k] : 0, hi = it->hi ? it->hi[k] : 0;
            if (!(lo > 0 || hi > 0))
                continue;
            double ya = mapy(ax, it->y[k] - lo), yb = mapy(ax, it->y[k] + hi), x = p[2 * k];
            double seg[4] = {x, ya, x, yb};
            rw_canvas_polyline(cv, 2, seg, t, it->st.color, NULL, 0, 0);
            double c1[4] = {x - cap, ya, x + cap, ya}, c2[4] = {x - cap, yb, x + cap, yb};
            rw_canvas_polyline(cv, 2, c1, t, it->st.color, NULL, 0, 0);
            rw_canvas_polyline(cv, 2, c2, t, it->st.color, NULL, 0, 0);
        }
        for (int k = 0; k < it->n; k++)
            if (isfinite(p[2 * k]))
                draw_marker(cv, it->st.marker, p[2 * k], p[2 * k + 1], it->st.marker_size, it->st.color,
                            it->st.marker_hollow);
        break;
    }
    case IT_REFLINE: {
        double q[4];
        if (it->vertical) {
            q[0] = q[2] = mapx(ax, it->value);
            q[1] = ax->p0y;
            q[3] = ax->p1y;
        } else {
            q[1] = q[3] = mapy(ax, it->value);
            q[0] = ax->p0x;
            q[2] = ax->p1x;
        }
        RW_TRY(styled_line(cv, 2, q, &it->st, 0));
        break;
    }
    case IT_BARS: {
        p = malloc(sizeof *p * (4 * (size_t)it->n + 4));
        if (!p) {
            rc = RW_ERROR(RW_ENOMEM, "histogram outline");
            goto cleanup;
        }
        double base = mapy(ax, fmax(ax->y0, fmin(ax->y1, 0.0)));
        int m = 0;
        p[m++] = mapx(ax, it->x[0]);
        p[m++] = base;
        for (int k = 0; k < it->n; k++) {
            double xa = mapx(ax, it->x[k]), xb = mapx(ax, it->x[k + 1]), yh = mapy(ax, it->y[k]);
            if (it->y[k] != 0)
                rw_canvas_fill_rect(cv, xa, fmin(base, yh), xb, fmax(base, yh), it->fill);
            p[m++] = xa;
            p[m++] = yh;
            p[m++] = xb;
            p[m++] = yh;
        }
        p[m++] = mapx(ax, it->x[it->n]);
        p[m++] = base;
        RW_TRY(styled_line(cv, m / 2, p, &it->st, 0));
        break;
    }
    case IT_TEXT:
        RW_TRY(push_text(ax->ch, mapx(ax, it->value), mapy(ax, it->vmin), ax->ch->fs_tick, 0, it->ha, it->va,
                         it->fill, it->text));
        break;
    case IT_HEAT:
    case IT_HEATRGBA:
        heat_cells(cv, ax, it);
        break;
    default:
        break;
    }
cleanup:
    free(p);
    return rc;
}

/* ---------------------------------------------------------------- legend */

static double seg_hits(const double *r, double xa, double ya, double xb, double yb)
{
    double len = hypot(xb - xa, yb - ya);
    int n = (int)ceil(len / 2.0) + 1;
    double hits = 0;
    for (int k = 0; k < n; k++) {
        double f = n > 1 ? (double)k / (n - 1) : 0.0;
        double x = xa + f * (xb - xa), y = ya + f * (yb - ya);
        if (x >= r[0] && x <= r[2] && y >= r[1] && y <= r[3])
            hits += 1;
    }
    return hits;
}

static int rect_overlap(const double *a, const double *b)
{
    return a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
}

/* How much of the panel's content a legend at r would cover. */
static double legend_cost(const rw_chart_axes *ax, const double *r0)
{
    double r[4] = {r0[0] - 3, r0[1] - 3, r0[2] + 3, r0[3] + 3};
    double cost = 0;
    for (int i = 0; i < ax->n_items; i++) {
        const item *it = &ax->items[i];
        switch (it->kind) {
        case IT_LINE:
        case IT_ERRBAR:
        case IT_RECT: {
            double pxa = NAN, pya = NAN;
            for (int k = 0; k < it->n; k++) {
                int ok = isfinite(it->x[k]) && isfinite(it->y[k]);
                double px = ok ? mapx(ax, it->x[k]) : NAN, py = ok ? mapy(ax, it->y[k]) : NAN;
                if (ok && it->st.marker != RW_MARKER_NONE && px >= r[0] - it->st.marker_size &&
                    px <= r[2] + it->st.marker_size && py >= r[1] - it->st.marker_size &&
                    py <= r[3] + it->st.marker_size)
                    cost += 8;
                if (ok && it->lo && it->hi) {
                    double ya = mapy(ax, it->y[k] - it->lo[k]), yb = mapy(ax, it->y[k] + it->hi[k]);
                    cost += seg_hits(r, px, ya, px, yb);
                }
                if (ok && isfinite(pxa) && it->st.line_width > 0)
                    cost += seg_hits(r, pxa, pya, px, py);
                pxa = px;
                pya = py;
            }
            break;
        }
        case IT_REFLINE:
            if (it->vertical)
                cost += seg_hits(r, mapx(ax, it->value), ax->p0y, mapx(ax, it->value), ax->p1y);
            else
                cost += seg_hits(r, ax->p0x, mapy(ax, it->value), ax->p1x, mapy(ax, it->value));
            break;
        case IT_BARS:
            for (int k = 0; k < it->n; k++) {
                double b[4] = {mapx(ax, it->x[k]), fmin(mapy(ax, 0), mapy(ax, it->y[k])), mapx(ax, it->x[k + 1]),
                               fmax(mapy(ax, 0), mapy(ax, it->y[k]))};
                if (it->y[k] != 0 && rect_overlap(b, r))
                    cost += (fmin(b[2], r[2]) - fmax(b[0], r[0])) * (fmin(b[3], r[3]) - fmax(b[1], r[1])) / 20.0;
            }
            break;
        case IT_TEXT: {
            double px = mapx(ax, it->value), py = mapy(ax, it->vmin);
            if (px >= r[0] && px <= r[2] && py >= r[1] && py <= r[3])
                cost += 100;
            break;
        }
        case IT_HEAT:
        case IT_HEATRGBA:
            for (int j = 0; j < it->ny; j++)
                for (int ii = 0; ii < it->nx; ii++) {
                    size_t c = (size_t)j * it->nx + ii;
                    if (it->kind == IT_HEAT ? !isfinite(it->v[c]) : it->rgba[c].a == 0)
                        continue;
                    double px = mapx(ax, it->x[ii]), py = mapy(ax, it->y[j]);
                    if (px >= r[0] && px <= r[2] && py >= r[1] && py <= r[3])
                        cost += 4;
                }
            break;
        default:
            break;
        }
    }
    /* panels drawn later (insets) hide whatever is under them */
    rw_chart *ch = ax->ch;
    int after = 0;
    for (int i = 0; i < ch->n_axes; i++) {
        if (ch->axes[i] == ax) {
            after = 1;
            continue;
        }
        if (after && rect_overlap(ch->axes[i]->cell, r))
            cost += 1e6;
    }
    return cost;
}

/* Extra legend places tried by RW_LEGEND_AUTO. */
enum { LEGEND_UPPER_CENTRE = 100, LEGEND_LOWER_CENTRE = 101 };

static void legend_candidate(const rw_chart_axes *ax, int where, const legend_box *lb, double *r)
{
    double m = 0.6 * ax->ch->fs_tick;
    double x0 = ax->p1x - m - lb->w, y0 = ax->p0y + m;
    switch (where) {
    case RW_LEGEND_UPPER_LEFT:
        x0 = ax->p0x + m;
        break;
    case RW_LEGEND_LOWER_LEFT:
        x0 = ax->p0x + m;
        y0 = ax->p1y - m - lb->h;
        break;
    case RW_LEGEND_LOWER_RIGHT:
        y0 = ax->p1y - m - lb->h;
        break;
    case RW_LEGEND_OUTSIDE_RIGHT:
        x0 = ax->p1x + 0.8 * ax->ch->fs_tick + (ax->has_cb ? colorbar_width(ax) : 0);
        break;
    case LEGEND_UPPER_CENTRE:
        x0 = 0.5 * (ax->p0x + ax->p1x - lb->w);
        break;
    case LEGEND_LOWER_CENTRE:
        x0 = 0.5 * (ax->p0x + ax->p1x - lb->w);
        y0 = ax->p1y - m - lb->h;
        break;
    default:
        break;
    }
    r[0] = floor(x0);
    r[1] = floor(y0);
    r[2] = r[0] + ceil(lb->w);
    r[3] = r[1] + ceil(lb->h);
}

/* Choose the legend place; may move it outside and redo the layout. */
static void place_legend(rw_chart_axes *ax)
{
    legend_box lb;
    legend_size(ax, &lb);
    memset(ax->lg, 0, sizeof ax->lg);
    if (lb.n == 0 || ax->legend_where == RW_LEGEND_NONE || ax->kind != AX_2D)
        return;
    if (ax->legend_where != RW_LEGEND_AUTO) {
        if (ax->legend_where == RW_LEGEND_OUTSIDE_RIGHT && !ax->legend_outside) {
            ax->legend_outside = 1;
            layout_2d(ax);
        }
        legend_candidate(ax, ax->legend_where, &lb, ax->lg);
        return;
    }
    static const int order[6] = {RW_LEGEND_UPPER_RIGHT, RW_LEGEND_UPPER_LEFT, RW_LEGEND_LOWER_RIGHT,
                                 RW_LEGEND_LOWER_LEFT, LEGEND_UPPER_CENTRE, LEGEND_LOWER_CENTRE};
    double best = INFINITY;
    int bw = RW_LEGEND_UPPER_RIGHT;
    for (int k = 0; k < 6; k++) {
        double r[4];
        legend_candidate(ax, order[k], &lb, r);
        if (r[0] < ax->p0x || r[2] > ax->p1x || r[1] < ax->p0y || r[3] > ax->p1y)
            continue;
        double c = legend_cost(ax, r);
        if (c < best - 1e-9) {
            best = c;
            bw = order[k];
        }
    }
    if (best > 3 && !ax->legend_outside) {
        ax->legend_outside = 1;
        layout_2d(ax);
        bw = RW_LEGEND_OUTSIDE_RIGHT;
    }
    legend_candidate(ax, bw, &lb, ax->lg);
}

static int draw_legend(rw_chart_axes *ax)
{
    rw_chart *ch = ax->ch;
    rw_canvas *cv = ch->cv;
    if (ax->lg[2] <= ax->lg[0])
        return 0;
    legend_box lb;
    legend_size(ax, &lb);
    double fs = ch->fs_tick;
    rw_canvas_fill_rect(cv, ax->lg[0], ax->lg[1], ax->lg[2], ax->lg[3], (rw_color){190, 190, 190, 255});
    rw_canvas_fill_rect(cv, ax->lg[0] + 1, ax->lg[1] + 1, ax->lg[2] - 1, ax->lg[3] - 1,
                        (rw_color){255, 255, 255, 240});
    int row = 0;
    for (int i = 0; i < ax->n_items; i++) {
        const item *it = &ax->items[i];
        if (!has_label(it))
            continue;
        double cy = ax->lg[1] + lb.pad + row * lb.row + 0.5 * (lb.row - 0.3 * fs);
        double xa = ax->lg[0] + lb.pad, xb = xa + lb.sample, cx = 0.5 * (xa + xb);
        const rw_chart_style *st = &it->st;
        if (it->kind == IT_BARS) {
            rw_canvas_fill_rect(cv, xa + 0.2 * fs, cy - 0.45 * fs, xb - 0.2 * fs, cy + 0.45 * fs, it->fill);
            double q[10] = {xa + 0.2 * fs, cy - 0.45 * fs, xb - 0.2 * fs, cy - 0.45 * fs, xb - 0.2 * fs,
                            cy + 0.45 * fs, xa + 0.2 * fs, cy + 0.45 * fs};
            if (st->line_width > 0)
                rw_canvas_polyline(cv, 4, q, fmin(st->line_width, 2.5), st->color, NULL, 0, 1);
        } else if (it->kind == IT_LEGEND_ONLY && st->line_width <= 0 && st->marker == RW_MARKER_NONE) {
            rw_canvas_fill_rect(cv, xa + 0.5 * fs, cy - 0.5 * fs, xb - 0.5 * fs, cy + 0.5 * fs, st->color);
        } else {
            double q[4] = {xa, cy, xb, cy};
            RW_CHECK(styled_line(cv, 2, q, st, 0));
            if (it->kind == IT_ERRBAR) {
                double t = fmax(1.5, 0.6 * (st->line_width > 0 ? st->line_width : 2.5));
                double v[4] = {cx, cy - 0.6 * fs, cx, cy + 0.6 * fs};
                rw_canvas_polyline(cv, 2, v, t, st->color, NULL, 0, 0);
            }
            draw_marker(cv, st->marker, cx, cy, st->marker_size, st->color, st->marker_hollow);
        }
        RW_CHECK(push_text(ch, xb + 0.6 * fs, cy, fs, 0, RW_TEXT_LEFT, RW_TEXT_MIDDLE, INK, it->label));
        row++;
    }
    return 0;
}

/* ------------------------------------------------------------ frame, ticks */

static int frame_t(const rw_chart *ch) { return (int)fmax(1.0, floor(ch->fs_tick / 12.0 + 0.5)); }

static int draw_colorbar(rw_chart_axes *ax, double y0, double y1)
{
    rw_chart *ch = ax->ch;
    rw_canvas *cv = ch->cv;
    double fs = ch->fs_tick, tick_len = 0.45 * fs;
    double bx0 = floor(ax->p1x + frame_t(ch) + 0.9 * fs), bx1 = bx0 + floor(1.3 * fs);
    if (ax->kind == AX_3D)
        bx0 = floor(ax->cell[2] - colorbar_width(ax) + 0.9 * fs), bx1 = bx0 + floor(1.3 * fs);
    enum { NSTRIP = 128 };
    float xyz[NSTRIP * 18];
    uint8_t rgba[NSTRIP * 24];
    for (int k = 0; k < NSTRIP; k++) {
        double ta = (double)k / NSTRIP, tb = (double)(k + 1) / NSTRIP;
        double ya = y1 - ta * (y1 - y0), yb = y1 - tb * (y1 - y0);
        rw_color ca = rw_chart_colormap(ax->cb_cmap, ta), cb = rw_chart_colormap(ax->cb_cmap, tb);
        double q[12] = {bx0, ya, bx1, ya, bx1, yb, bx0, ya, bx1, yb, bx0, yb};
        rw_color cc[6] = {ca, ca, cb, ca, cb, cb};
        for (int v = 0; v < 6; v++) {
            xyz[18 * k + 3 * v] = (float)q[2 * v];
            xyz[18 * k + 3 * v + 1] = (float)q[2 * v + 1];
            xyz[18 * k + 3 * v + 2] = 0;
            memcpy(rgba + 24 * k + 4 * v, &cc[v], 4);
        }
    }
    RW_CHECK(rw_canvas_triangles(cv, NSTRIP * 6, xyz, rgba, 0));
    int t = frame_t(ch);
    rw_canvas_fill_rect(cv, bx0 - t, y0 - t, bx1 + t, y0, INK);
    rw_canvas_fill_rect(cv, bx0 - t, y1, bx1 + t, y1 + t, INK);
    rw_canvas_fill_rect(cv, bx0 - t, y0, bx0, y1, INK);
    rw_canvas_fill_rect(cv, bx1, y0, bx1 + t, y1, INK);
    double step = rw_chart_nice_step(ax->cb_vmin, ax->cb_vmax, (int)fmax(3, (y1 - y0) / 70)), k0;
    int n = tick_range(ax->cb_vmin, ax->cb_vmax, step, &k0);
    double tw = 0;
    char buf[64];
    for (int i = 0; i < n; i++) {
        double v = (k0 + i) * step;
        double py = y1 - (v - ax->cb_vmin) / (ax->cb_vmax - ax->cb_vmin) * (y1 - y0);
        hrule(cv, bx1 + t, bx1 + t + tick_len, py, t, INK);
        fmt_tick(buf, sizeof buf, v, step, fmax(fabs(ax->cb_vmin), fabs(ax->cb_vmax)));
        tw = fmax(tw, text_w(ch, fs, buf));
        RW_CHECK(push_text(ch, bx1 + t + tick_len + 0.35 * fs, py, fs, 0, RW_TEXT_LEFT, RW_TEXT_MIDDLE, INK, buf));
    }
    if (ax->cb_label)
        RW_CHECK(push_text(ch, bx1 + t + tick_len + 0.35 * fs + tw + 0.6 * fs, 0.5 * (y0 + y1), ch->fs_label, 90,
                           RW_TEXT_CENTER, RW_TEXT_TOP, INK, ax->cb_label));
    return 0;
}

static int inset_of_earlier(const rw_chart_axes *ax)
{
    rw_chart *ch = ax->ch;
    for (int i = 0; i < ch->n_axes && ch->axes[i] != ax; i++) {
        const rw_chart_axes *o = ch->axes[i];
        double pr[4] = {o->p0x, o->p0y, o->p1x, o->p1y};
        if (rect_overlap(pr, ax->cell))
            return 1;
    }
    return 0;
}

static int draw_2d(rw_chart_axes *ax)
{
    rw_chart *ch = ax->ch;
    rw_canvas *cv = ch->cv;
    double fs = ch->fs_tick, tick_len = 0.45 * fs;
    int t = frame_t(ch);
    if (inset_of_earlier(ax)) {
        rw_canvas_fill_rect(cv, ax->cell[0], ax->cell[1], ax->cell[2], ax->cell[3], (rw_color){150, 150, 150, 255});
        rw_canvas_fill_rect(cv, ax->cell[0] + 1, ax->cell[1] + 1, ax->cell[2] - 1, ax->cell[3] - 1, WHITE);
    }
    rw_canvas_fill_rect(cv, ax->p0x, ax->p0y, ax->p1x, ax->p1y, WHITE);
    double kx0, ky0;
    int nxt = tick_range(ax->x0, ax->x1, ax->xstep, &kx0), nyt = tick_range(ax->y0, ax->y1, ax->ystep, &ky0);
    if (ax->grid) {
        for (int i = 0; i < nxt; i++) {
            double px = mapx(ax, (kx0 + i) * ax->xstep);
            if (px > ax->p0x + 1 && px < ax->p1x - 1)
                vrule(cv, ax->p0y, ax->p1y, px, 1, GRID);
        }
        for (int i = 0; i < nyt; i++) {
            double py = mapy(ax, (ky0 + i) * ax->ystep);
            if (py > ax->p0y + 1 && py < ax->p1y - 1)
                hrule(cv, ax->p0x, ax->p1x, py, 1, GRID);
        }
    }
    rw_canvas_clip(cv, (int)ax->p0x, (int)ax->p0y, (int)ax->p1x, (int)ax->p1y);
    for (int i = 0; i < ax->n_items; i++)
        if (ax->items[i].kind == IT_HEAT || ax->items[i].kind == IT_HEATRGBA)
            RW_CHECK(draw_item(ax, &ax->items[i]));
    for (int i = 0; i < ax->n_items; i++)
        if (ax->items[i].kind != IT_HEAT && ax->items[i].kind != IT_HEATRGBA)
            RW_CHECK(draw_item(ax, &ax->items[i]));
    rw_canvas_clip_reset(cv);
    /* frame outside the plot area */
    rw_canvas_fill_rect(cv, ax->p0x - t, ax->p0y - t, ax->p1x + t, ax->p0y, INK);
    rw_canvas_fill_rect(cv, ax->p0x - t, ax->p1y, ax->p1x + t, ax->p1y + t, INK);
    rw_canvas_fill_rect(cv, ax->p0x - t, ax->p0y, ax->p0x, ax->p1y, INK);
    rw_canvas_fill_rect(cv, ax->p1x, ax->p0y, ax->p1x + t, ax->p1y, INK);
    char buf[64];
    for (int i = 0; i < nxt; i++) {
        double v = (kx0 + i) * ax->xstep, px = mapx(ax, v);
        vrule(cv, ax->p1y + t, ax->p1y + t + tick_len, px, t, INK);
        fmt_tick(buf, sizeof buf, v, ax->xstep, fmax(fabs(ax->x0), fabs(ax->x1)));
        RW_CHECK(push_text(ch, px, ax->p1y + t + tick_len + 0.3 * fs, fs, 0, RW_TEXT_CENTER, RW_TEXT_TOP, INK, buf));
    }
    double ytw = 0;
    for (int i = 0; i < nyt; i++) {
        double v = (ky0 + i) * ax->ystep, py = mapy(ax, v);
        hrule(cv, ax->p0x - t - tick_len, ax->p0x - t, py, t, INK);
        fmt_tick(buf, sizeof buf, v, ax->ystep, fmax(fabs(ax->y0), fabs(ax->y1)));
        ytw = fmax(ytw, text_w(ch, fs, buf));
        RW_CHECK(push_text(ch, ax->p0x - t - tick_len - 0.35 * fs, py, fs, 0, RW_TEXT_RIGHT, RW_TEXT_MIDDLE, INK, buf));
    }
    double th = text_h(ch, fs);
    if (ax->xlabel)
        RW_CHECK(push_text(ch, 0.5 * (ax->p0x + ax->p1x), ax->p1y + t + tick_len + 0.3 * fs + th + 0.35 * fs,
                           ch->fs_label, 0, RW_TEXT_CENTER, RW_TEXT_TOP, INK, ax->xlabel));
    if (ax->ylabel)
        RW_CHECK(push_text(ch, ax->p0x - t - tick_len - 0.35 * fs - ytw - 0.5 * fs, 0.5 * (ax->p0y + ax->p1y),
                           ch->fs_label, 90, RW_TEXT_CENTER, RW_TEXT_BOTTOM, INK, ax->ylabel));
    if (ax->title)
        RW_CHECK(push_text(ch, 0.5 * (ax->p0x + ax->p1x), ax->p0y - t - 0.45 * fs, ch->fs_label * 1.05, 0,
                           RW_TEXT_CENTER, RW_TEXT_BOTTOM, INK, ax->title));
    if (ax->has_cb)
        RW_CHECK(draw_colorbar(ax, ax->p0y, ax->p1y));
    return draw_legend(ax);
}

/* -------------------------------------------------------------------- 3-D */

typedef struct view3 {
    double r[3], u[3], e[3];   /* screen right, screen up, towards the eye */
    double D, R;               /* eye distance, box radius */
    double scale, ox, oy;
    double b[3];               /* box half sizes */
    double lo[3], hi[3];       /* data limits */
} view3;

static void v3_setup(view3 *v, double az_deg, double el_deg)
{
    double az = az_deg * M_PI / 180.0, el = el_deg * M_PI / 180.0;
    v->e[0] = cos(el) * cos(az);
    v->e[1] = cos(el) * sin(az);
    v->e[2] = sin(el);
    v->r[0] = -sin(az);
    v->r[1] = cos(az);
    v->r[2] = 0;
    v->u[0] = -sin(el) * cos(az);
    v->u[1] = -sin(el) * sin(az);
    v->u[2] = cos(el);
    v->b[0] = 1.3;
    v->b[1] = 1.0;
    v->b[2] = 0.7;
    v->R = sqrt(v->b[0] * v->b[0] + v->b[1] * v->b[1] + v->b[2] * v->b[2]);
    v->D = 4.0 * v->R;
    v->scale = 1;
    v->ox = v->oy = 0;
}

/* Box coordinates (each in [-b, b]) to screen px and depth in [0, 1]. */
static void v3_project(const view3 *v, const double *p, double *sx, double *sy, double *depth)
{
    double xc = p[0] * v->r[0] + p[1] * v->r[1] + p[2] * v->r[2];
    double yc = p[0] * v->u[0] + p[1] * v->u[1] + p[2] * v->u[2];
    double zc = p[0] * v->e[0] + p[1] * v->e[1] + p[2] * v->e[2];
    double f = v->D / (v->D - zc);
    *sx = v->ox + v->scale * xc * f;
    *sy = v->oy - v->scale * yc * f;
    if (depth) {
        double d = (v->D - zc - (v->D - v->R)) / (2.0 * v->R);
        *depth = d < 0 ? 0 : (d > 1 ? 1 : d);
    }
}

static double v3_box(const view3 *v, int axis, double value)
{
    return ((value - v->lo[axis]) / (v->hi[axis] - v->lo[axis]) * 2.0 - 1.0) * v->b[axis];
}

static void layout_3d(rw_chart_axes *ax, view3 *v)
{
    rw_chart *ch = ax->ch;
    double fs = ch->fs_tick;
    v3_setup(v, ax->azim, ax->elev);
    const double *data[2] = {ax->sx, ax->sy};
    int nn[2] = {ax->snx, ax->sny};
    for (int a = 0; a < 2; a++) {
        v->lo[a] = data[a][0];
        v->hi[a] = data[a][nn[a] - 1];
    }
    v->lo[2] = INFINITY;
    v->hi[2] = -INFINITY;
    for (int k = 0; k < ax->snx * ax->sny; k++)
        grow(&v->lo[2], &v->hi[2], ax->sz[k]);
    double lims[3][2] = {{ax->xlim[0], ax->xlim[1]}, {ax->ylim[0], ax->ylim[1]}, {NAN, NAN}};
    for (int a = 0; a < 3; a++) {
        if (isfinite(lims[a][0]))
            v->lo[a] = lims[a][0];
        if (isfinite(lims[a][1]))
            v->hi[a] = lims[a][1];
        if (!(v->hi[a] > v->lo[a])) {
            double d = v->lo[a] != 0 ? 0.1 * fabs(v->lo[a]) : 1.0;
            v->lo[a] -= d;
            v->hi[a] += d;
        }
    }
    double top = ax->title ? 0.5 * fs + text_h(ch, ch->fs_label * 1.05) + 0.5 * fs : 0.5 * fs;
    double mx = 7.0 * fs, my = 4.0 * fs;
    ax->p0x = ax->cell[0] + mx;
    ax->p1x = ax->cell[2] - mx - (ax->has_cb ? colorbar_width(ax) : 0);
    ax->p0y = ax->cell[1] + top + 1.5 * fs;
    ax->p1y = ax->cell[3] - my;
    double bx0 = INFINITY, bx1 = -INFINITY, by0 = INFINITY, by1 = -INFINITY;
    for (int c = 0; c < 8; c++) {
        double p[3] = {(c & 1 ? 1 : -1) * v->b[0], (c & 2 ? 1 : -1) * v->b[1], (c & 4 ? 1 : -1) * v->b[2]}, sx, sy;
        v3_project(v, p, &sx, &sy, NULL);
        grow(&bx0, &bx1, sx);
        grow(&by0, &by1, sy);
    }
    double aw = ax->p1x - ax->p0x, ah = ax->p1y - ax->p0y;
    v->scale = fmin(aw / (bx1 - bx0), ah / (by1 - by0));
    v->ox = 0.5 * (ax->p0x + ax->p1x) - v->scale * 0.5 * (bx0 + bx1);
    v->oy = 0.5 * (ax->p0y + ax->p1y) - v->scale * 0.5 * (by0 + by1);
    /* the plot rect becomes the projected box */
    ax->x0 = v->lo[0];
    ax->x1 = v->hi[0];
    ax->y0 = v->lo[1];
    ax->y1 = v->hi[1];
}

static double sgn(double a) { return a >= 0 ? 1.0 : -1.0; }

static void put_vertex(float *xyz, uint8_t *rgba, int *nv, const view3 *v, const double *p, rw_color c)
{
    double sx, sy, d;
    v3_project(v, p, &sx, &sy, &d);
    xyz[3 * *nv] = (float)sx;
    xyz[3 * *nv + 1] = (float)sy;
    xyz[3 * *nv + 2] = (float)d;
    memcpy(rgba + 4 * *nv, &c, 4);
    (*nv)++;
}

static void put_line(float *xyz, int *nv, const view3 *v, const double *a, const double *b)
{
    double sx, sy, d;
    v3_project(v, a, &sx, &sy, &d);
    xyz[3 * *nv] = (float)sx, xyz[3 * *nv + 1] = (float)sy, xyz[3 * *nv + 2] = (float)d;
    (*nv)++;
    v3_project(v, b, &sx, &sy, &d);
    xyz[3 * *nv] = (float)sx, xyz[3 * *nv + 1] = (float)sy, xyz[3 * *nv + 2] = (float)d;
    (*nv)++;
}

/* Labels of the 3-D box: measured first (to fit the box with its labels in
 * the cell), then emitted; a tick label that would overlap one already
 * placed is left out. */
typedef struct labels3 {
    int emit, n;
    double r[96][4];
    double bb[4];
} labels3;

static int place_label(rw_chart *ch, labels3 *L, double x, double y, double size, int rot, int ha, int va,
                       const char *s, int check)
{
    double w = text_w(ch, size, s), h = text_h(ch, size), r[4];
    double fh = ha == RW_TEXT_LEFT ? 0 : ha == RW_TEXT_CENTER ? 0.5 : 1.0;
    double fv = va == RW_TEXT_TOP ? 0 : va == RW_TEXT_MIDDLE ? 0.5 : 1.0;
    if (rot == 0) {
        r[0] = x - fh * w;
        r[1] = y - fv * h;
        r[2] = r[0] + w;
        r[3] = r[1] + h;
    } else { /* reads upwards: text x along -y, text down along +x */
        r[1] = y - (1.0 - fh) * w;
        r[3] = r[1] + w;
        r[0] = x - fv * h;
        r[2] = r[0] + h;
    }
    if (check)
        for (int i = 0; i < L->n; i++)
            if (rect_overlap(r, L->r[i]))
                return 0;
    if (L->n < 96)
        memcpy(L->r[L->n++], r, sizeof r);
    L->bb[0] = fmin(L->bb[0], r[0]);
    L->bb[1] = fmin(L->bb[1], r[1]);
    L->bb[2] = fmax(L->bb[2], r[2]);
    L->bb[3] = fmax(L->bb[3], r[3]);
    if (L->emit)
        return push_text(ch, x, y, size, rot, ha, va, INK, s);
    return 0;
}

/* Tick marks and labels of one axis along a box edge, and the axis label beyond them. */
static int axis_3d(rw_chart_axes *ax, const view3 *v, labels3 *L, int axis, const double *edge,
                   const double *outward, const char *label, int label_rot)
{
    rw_chart *ch = ax->ch;
    rw_canvas *cv = ch->cv;
    double fs = ch->fs_tick;
    double step = rw_chart_nice_step(v->lo[axis], v->hi[axis], axis == 2 ? 4 : 5), k0;
    int n = tick_range(v->lo[axis], v->hi[axis], step, &k0);
    double p[3], q[3], sx, sy, qx, qy;
    memcpy(p, edge, sizeof p);
    p[axis] = 0;
    v3_project(v, p, &sx, &sy, NULL);
    for (int a = 0; a < 3; a++)
        q[a] = p[a] + 0.3 * outward[a];
    v3_project(v, q, &qx, &qy, NULL);
    double dx = qx - sx, dy = qy - sy, dl = hypot(dx, dy);
    if (dl < 1e-9)
        dx = -1, dy = 0, dl = 1;
    dx /= dl;
    dy /= dl;
    int ha = dx > 0.35 ? RW_TEXT_LEFT : dx < -0.35 ? RW_TEXT_RIGHT : RW_TEXT_CENTER;
    int va = dy > 0.35 ? RW_TEXT_TOP : dy < -0.35 ? RW_TEXT_BOTTOM : RW_TEXT_MIDDLE;
    double maxw = 0, th = text_h(ch, fs), gap = 0.6 * fs;
    char buf[64];
    for (int i = 0; i < n; i++) {
        double val = (k0 + i) * step;
        memcpy(p, edge, sizeof p);
        p[axis] = v3_box(v, axis, val);
        for (int a = 0; a < 3; a++)
            q[a] = p[a] + 0.06 * outward[a];
        double ps[2], qs[2];
        v3_project(v, p, &ps[0], &ps[1], NULL);
        v3_project(v, q, &qs[0], &qs[1], NULL);
        if (L->emit) {
            double l[4] = {ps[0], ps[1], qs[0], qs[1]};
            rw_canvas_polyline(cv, 2, l, 1.5, INK, NULL, 0, 0);
        }
        fmt_tick(buf, sizeof buf, val, step, fmax(fabs(v->lo[axis]), fabs(v->hi[axis])));
        maxw = fmax(maxw, text_w(ch, fs, buf));
        RW_CHECK(place_label(ch, L, qs[0] + dx * gap, qs[1] + dy * gap, fs, 0, ha, va, buf, 1));
    }
    if (label) {
        memcpy(p, edge, sizeof p);
        p[axis] = 0;
        for (int a = 0; a < 3; a++)
            q[a] = p[a] + 0.06 * outward[a];
        v3_project(v, q, &qx, &qy, NULL);
        double ext = fabs(dx) * maxw + fabs(dy) * th;
        double dist = gap + ext + 0.5 * fs;
        int lha = label_rot ? RW_TEXT_CENTER : ha, lva = label_rot ? (dx < 0 ? RW_TEXT_BOTTOM : RW_TEXT_TOP) : va;
        RW_CHECK(place_label(ch, L, qx + dx * dist, qy + dy * dist, ch->fs_label, label_rot, lha, lva, label, 0));
    }
    return 0;
}

/* The three labelled axes of the box (x and y on the floor's front edges,
 * z on the silhouette edge further left). */
static int axes_3d(rw_chart_axes *ax, const view3 *v, labels3 *L)
{
    double sxs = sgn(v->e[0]), sys = sgn(v->e[1]), szs = sgn(v->e[2]);
    double bxk = -sxs * v->b[0], byk = -sys * v->b[1], bzk = -szs * v->b[2];
    double ex[3] = {0, sys * v->b[1], bzk}, ox_[3] = {0, sys, 0};
    double ey[3] = {sxs * v->b[0], 0, bzk}, oy_[3] = {sxs, 0, 0};
    double c1[3] = {bxk, sys * v->b[1], 0}, c2[3] = {sxs * v->b[0], byk, 0}, s1x, s2x, tmp;
    v3_project(v, c1, &s1x, &tmp, NULL);
    v3_project(v, c2, &s2x, &tmp, NULL);
    double *ez = s1x < s2x ? c1 : c2;
    double oz_[3] = {s1x < s2x ? 0 : sxs, s1x < s2x ? sys : 0, 0};
    L->n = 0;
    L->bb[0] = L->bb[1] = INFINITY;
    L->bb[2] = L->bb[3] = -INFINITY;
    RW_CHECK(axis_3d(ax, v, L, 0, ex, ox_, ax->xlabel, 0));
    RW_CHECK(axis_3d(ax, v, L, 1, ey, oy_, ax->ylabel, 0));
    return axis_3d(ax, v, L, 2, ez, oz_, ax->zlabel, 90);
}

/* Scale and centre the projected box so that it fits the panel with its labels. */
static int fit_3d(rw_chart_axes *ax, view3 *v, labels3 *L)
{
    double ux0 = INFINITY, ux1 = -INFINITY, uy0 = INFINITY, uy1 = -INFINITY;
    double save_s = v->scale, save_x = v->ox, save_y = v->oy;
    v->scale = 1;
    v->ox = v->oy = 0;
    for (int c = 0; c < 8; c++) {
        double p[3] = {(c & 1 ? 1 : -1) * v->b[0], (c & 2 ? 1 : -1) * v->b[1], (c & 4 ? 1 : -1) * v->b[2]}, sx, sy;
        v3_project(v, p, &sx, &sy, NULL);
        grow(&ux0, &ux1, sx);
        grow(&uy0, &uy1, sy);
    }
    v->scale = save_s;
    v->ox = save_x;
    v->oy = save_y;
    double fs = ax->ch->fs_tick;
    double A0 = ax->cell[0] + 0.6 * fs, A1 = ax->cell[2] - 0.6 * fs - (ax->has_cb ? colorbar_width(ax) : 0);
    double B0 = ax->p0y - 1.0 * fs, B1 = ax->cell[3] - 0.4 * fs;
    for (int it = 0; it < 3; it++) {
        L->emit = 0;
        RW_CHECK(axes_3d(ax, v, L));
        double b0 = v->ox + v->scale * ux0, b1 = v->ox + v->scale * ux1;
        double c0 = v->oy + v->scale * uy0, c1 = v->oy + v->scale * uy1;
        double mL = fmax(0, b0 - L->bb[0]), mR = fmax(0, L->bb[2] - b1);
        double mT = fmax(0, c0 - L->bb[1]), mB = fmax(0, L->bb[3] - c1);
        double sw = (A1 - A0 - mL - mR) / (ux1 - ux0), sh = (B1 - B0 - mT - mB) / (uy1 - uy0);
        double s = fmin(sw, sh);
        if (s < 10)
            s = 10;
        v->scale = s;
        double wbox = s * (ux1 - ux0), hbox = s * (uy1 - uy0);
        double left = A0 + 0.5 * (A1 - A0 - wbox - mL - mR) + mL;
        double top = B0 + 0.5 * (B1 - B0 - hbox - mT - mB) + mT;
        v->ox = left - s * ux0;
        v->oy = top - s * uy0;
    }
    return 0;
}

/* Buffers of a 3-D panel: triangle vertices, surface points and colours, line vertices;
 * the back planes (the coordinate of the pane normal to each axis). */
typedef struct surf3 {
    float *xyz, *lines;
    uint8_t *rgba;
    double *P;
    rw_color *C;
    size_t lcap;
    double bk[3];
} surf3;

/* The back panes, drawn without depth, and the grid lines of the ticks on them. */
static int draw_panes(rw_chart_axes *ax, const view3 *v, surf3 *s)
{
    rw_canvas *cv = ax->ch->cv;
    const double bxk = s->bk[0], byk = s->bk[1], bzk = s->bk[2];
    double tstep[3], tk0[3];
    int tn[3];
    for (int a = 0; a < 3; a++) {
        tstep[a] = rw_chart_nice_step(v->lo[a], v->hi[a], a == 2 ? 4 : 5);
        tn[a] = tick_range(v->lo[a], v->hi[a], tstep[a], &tk0[a]);
    }
    int nv = 0;
    rw_color pane = {240, 240, 242, 255};
    double quads[3][4][3] = {
        {{bxk, -v->b[1], -v->b[2]}, {bxk, v->b[1], -v->b[2]}, {bxk, v->b[1], v->b[2]}, {bxk, -v->b[1], v->b[2]}},
        {{-v->b[0], byk, -v->b[2]}, {v->b[0], byk, -v->b[2]}, {v->b[0], byk, v->b[2]}, {-v->b[0], byk, v->b[2]}},
        {{-v->b[0], -v->b[1], bzk}, {v->b[0], -v->b[1], bzk}, {v->b[0], v->b[1], bzk}, {-v->b[0], v->b[1], bzk}}};
    for (int f = 0; f < 3; f++) {
        static const int tri[6] = {0, 1, 2, 0, 2, 3};
        for (int k = 0; k < 6; k++)
            put_vertex(s->xyz, s->rgba, &nv, v, quads[f][tri[k]], pane);
    }
    /* the panes are the farthest faces: drawn without depth so a surface lying
     * on the floor cannot z-fight with it */
    RW_CHECK(rw_canvas_triangles(cv, nv, s->xyz, s->rgba, 0));
    int nl = 0;
    for (int a = 0; a < 3; a++)
        for (int i = 0; i < tn[a]; i++) {
            double w = v3_box(v, a, (tk0[a] + i) * tstep[a]);
            for (int f = 0; f < 3; f++) {
                if (f == a)
                    continue;
                /* on the pane normal to f, a line of constant axis a along the third axis */
                int o = 3 - a - f;
                double p0[3], p1[3];
                p0[f] = p1[f] = s->bk[f];
                p0[a] = p1[a] = w;
                p0[o] = -v->b[o];
                p1[o] = v->b[o];
                if ((size_t)nl + 2 <= s->lcap)
                    put_line(s->lines, &nl, v, p0, p1);
            }
        }
    for (int k = 0; k < nl; k++)
        s->lines[3 * k + 2] = 0.999f;
    return rw_canvas_lines_depth(cv, nl, s->lines, 1.0, (rw_color){200, 200, 204, 255}, 0.0);
}

/* Surface points in the box, and their colours: by height, Lambert + Blinn-Phong
 * lighting, two-sided. */
static void shade_surface(const rw_chart_axes *ax, const view3 *v, double *P, rw_color *C)
{
    const int nx = ax->snx, ny = ax->sny;
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            size_t k = (size_t)j * nx + i;
            P[3 * k] = v3_box(v, 0, ax->sx[i]);
            P[3 * k + 1] = v3_box(v, 1, ax->sy[j]);
            P[3 * k + 2] = v3_box(v, 2, ax->sz[k]);
        }
    double Ld[3] = {v->e[0] + 0.5 * v->u[0] - 0.4 * v->r[0], v->e[1] + 0.5 * v->u[1] - 0.4 * v->r[1],
                   v->e[2] + 0.5 * v->u[2] - 0.4 * v->r[2]};
    double ll = sqrt(Ld[0] * Ld[0] + Ld[1] * Ld[1] + Ld[2] * Ld[2]);
    double H[3];
    for (int a = 0; a < 3; a++) {
        Ld[a] /= ll;
        H[a] = Ld[a] + v->e[a];
    }
    double hl = sqrt(H[0] * H[0] + H[1] * H[1] + H[2] * H[2]);
    for (int a = 0; a < 3; a++)
        H[a] /= hl;
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            size_t k = (size_t)j * nx + i;
            int i0 = i > 0 ? i - 1 : i, i1 = i < nx - 1 ? i + 1 : i, j0 = j > 0 ? j - 1 : j, j1 = j < ny - 1 ? j + 1 : j;
            const double *a0 = &P[3 * ((size_t)j * nx + i0)], *a1 = &P[3 * ((size_t)j * nx + i1)];
            const double *b0 = &P[3 * ((size_t)j0 * nx + i)], *b1 = &P[3 * ((size_t)j1 * nx + i)];
            double tx[3] = {a1[0] - a0[0], a1[1] - a0[1], a1[2] - a0[2]};
            double ty[3] = {b1[0] - b0[0], b1[1] - b0[1], b1[2] - b0[2]};
            double nrm[3] = {tx[1] * ty[2] - tx[2] * ty[1], tx[2] * ty[0] - tx[0] * ty[2], tx[0] * ty[1] - tx[1] * ty[0]};
            double nn = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
            if (nn > 0)
                for (int a = 0; a < 3; a++)
                    nrm[a] /= nn;
            if (nrm[0] * v->e[0] + nrm[1] * v->e[1] + nrm[2] * v->e[2] < 0)
                for (int a = 0; a < 3; a++)
                    nrm[a] = -nrm[a];
            double dif = fmax(0.0, nrm[0] * Ld[0] + nrm[1] * Ld[1] + nrm[2] * Ld[2]);
            double spe = pow(fmax(0.0, nrm[0] * H[0] + nrm[1] * H[1] + nrm[2] * H[2]), 40.0);
            double shade = 0.45 + 0.55 * dif;
            rw_color base = rw_chart_colormap(ax->scmap, (ax->sz[k] - v->lo[2]) / (v->hi[2] - v->lo[2]));
            double sp = 0.10 * 255.0 * spe;
            C[k].r = (uint8_t)fmin(255.0, base.r * shade + sp);
            C[k].g = (uint8_t)fmin(255.0, base.g * shade + sp);
            C[k].b = (uint8_t)fmin(255.0, base.b * shade + sp);
            C[k].a = 255;
        }
}

/* The shaded surface, its mesh lines (every mileage row, about 25 lateral columns),
 * then the box edges on the back panes. */
static int draw_surface(rw_chart_axes *ax, const view3 *v, surf3 *s)
{
    rw_canvas *cv = ax->ch->cv;
    const int nx = ax->snx, ny = ax->sny;
    const double *P = s->P;
    int nv = 0;
    for (int j = 0; j + 1 < ny; j++)
        for (int i = 0; i + 1 < nx; i++) {
            size_t k00 = (size_t)j * nx + i, k10 = k00 + 1, k01 = k00 + nx, k11 = k01 + 1;
            size_t tri[6] = {k00, k10, k11, k00, k11, k01};
            for (int q = 0; q < 6; q++)
                put_vertex(s->xyz, s->rgba, &nv, v, &P[3 * tri[q]], s->C[tri[q]]);
        }
    RW_CHECK(rw_canvas_triangles(cv, nv, s->xyz, s->rgba, 1));
    int nl = 0;
    int jstep = ny > 40 ? (ny + 29) / 30 : 1, istep = nx > 25 ? (nx + 24) / 25 : 1;
    for (int j = 0; j < ny; j += jstep)
        for (int i = 0; i + 1 < nx; i++)
            if ((size_t)nl + 2 <= s->lcap)
                put_line(s->lines, &nl, v, &P[3 * ((size_t)j * nx + i)], &P[3 * ((size_t)j * nx + i + 1)]);
    for (int i = 0; i < nx; i += istep)
        for (int j = 0; j + 1 < ny; j++)
            if ((size_t)nl + 2 <= s->lcap)
                put_line(s->lines, &nl, v, &P[3 * ((size_t)j * nx + i)], &P[3 * ((size_t)(j + 1) * nx + i)]);
    RW_CHECK(rw_canvas_lines_depth(cv, nl, s->lines, 1.0, (rw_color){20, 20, 30, 90}, 0.004));
    nl = 0;
    for (int a = 0; a < 3; a++) {
        for (int s1 = -1; s1 <= 1; s1 += 2)
            for (int s2 = -1; s2 <= 1; s2 += 2) {
                int o1 = (a + 1) % 3, o2 = (a + 2) % 3;
                double p0[3], p1[3];
                p0[a] = -v->b[a];
                p1[a] = v->b[a];
                p0[o1] = p1[o1] = s1 * v->b[o1];
                p0[o2] = p1[o2] = s2 * v->b[o2];
                /* only edges on a back pane */
                if (p0[o1] != s->bk[o1] && p0[o2] != s->bk[o2])
                    continue;
                put_line(s->lines, &nl, v, p0, p1);
            }
    }
    return rw_canvas_lines_depth(cv, nl, s->lines, 1.5, (rw_color){120, 120, 125, 255}, 0.0);
}

static int draw_3d(rw_chart_axes *ax)
{
    rw_chart *ch = ax->ch;
    int rc = 0;
    view3 v;
    labels3 *L = malloc(sizeof *L);
    if (!L)
        return RW_ERROR(RW_ENOMEM, "3-D labels");
    layout_3d(ax, &v);
    rc = fit_3d(ax, &v, L);
    if (rc < 0) {
        free(L);
        return rc;
    }
    int nx = ax->snx, ny = ax->sny;
    size_t nq = (size_t)(nx - 1) * (size_t)(ny - 1);
    size_t cap = nq * 6 + 64;
    surf3 s;
    s.xyz = malloc(sizeof *s.xyz * 3 * cap);
    s.rgba = malloc(4 * cap);
    s.P = malloc(sizeof *s.P * 3 * (size_t)nx * (size_t)ny);
    s.C = malloc(sizeof *s.C * (size_t)nx * (size_t)ny);
    s.lcap = 2 * ((size_t)nx * ny * 2 + 200);
    s.lines = malloc(sizeof *s.lines * 3 * s.lcap);
    if (!s.xyz || !s.rgba || !s.P || !s.C || !s.lines) {
        rc = RW_ERROR(RW_ENOMEM, "surface buffers");
        goto cleanup;
    }
    for (int a = 0; a < 3; a++) /* back planes */
        s.bk[a] = -sgn(v.e[a]) * v.b[a];
    RW_TRY(draw_panes(ax, &v, &s));
    shade_surface(ax, &v, s.P, s.C);
    RW_TRY(draw_surface(ax, &v, &s));
    L->emit = 1;
    RW_TRY(axes_3d(ax, &v, L));
    if (ax->title)
        RW_TRY(push_text(ch, 0.5 * (ax->cell[0] + ax->cell[2]), ax->cell[1] + 0.5 * ch->fs_tick, ch->fs_label * 1.05, 0,
                         RW_TEXT_CENTER, RW_TEXT_TOP, INK, ax->title));
    if (ax->has_cb) {
        double h = ax->cell[3] - ax->cell[1];
        RW_TRY(draw_colorbar(ax, ax->cell[1] + 0.2 * h, ax->cell[3] - 0.2 * h));
    }
cleanup:
    free(s.xyz);
    free(s.rgba);
    free(s.P);
    free(s.C);
    free(s.lines);
    free(L);
    return rc;
}

/* ---------------------------------------------------------------- render */

int rw_chart_render(rw_chart *ch)
{
    if (ch->rendered)
        return 0;
    int rc = 0;
    if (!ch->font)
        RW_TRY(rw_text_font_new(&ch->font, NULL));
    if (!ch->cv)
        RW_TRY(rw_canvas_new(&ch->cv, ch->w, ch->h));
    ch->top_band = ch->title ? 0.5 * ch->fs_title + text_h(ch, ch->fs_title) + 0.2 * ch->fs_title : 0.3 * ch->fs_tick;
    for (int i = 0; i < ch->n_axes; i++) {
        rw_chart_axes *ax = ch->axes[i];
        double hh = ch->h - ch->top_band;
        ax->cell[0] = floor(ax->cell_f[0] * ch->w);
        ax->cell[1] = floor(ch->top_band + ax->cell_f[1] * hh);
        ax->cell[2] = floor((ax->cell_f[0] + ax->cell_f[2]) * ch->w);
        ax->cell[3] = floor(ch->top_band + (ax->cell_f[1] + ax->cell_f[3]) * hh);
        ax->legend_outside = 0;
        ax->force_x0 = ax->force_x1 = NAN;
        if (ax->kind == AX_2D)
            layout_2d(ax);
    }
    for (int i = 0; i < ch->n_axes; i++) {
        rw_chart_axes *ax = ch->axes[i], *o = ax->align;
        if (!o || ax->kind != AX_2D || o->kind != AX_2D)
            continue;
        double x0 = fmax(ax->p0x, o->p0x), x1 = fmin(ax->p1x, o->p1x);
        ax->force_x0 = o->force_x0 = x0;
        ax->force_x1 = o->force_x1 = x1;
        layout_2d(ax);
        layout_2d(o);
    }
    for (int i = 0; i < ch->n_axes; i++)
        place_legend(ch->axes[i]);
    for (int i = 0; i < ch->n_axes; i++) {
        rw_chart_axes *ax = ch->axes[i];
        if (ax->kind == AX_3D)
            RW_TRY(draw_3d(ax));
        else
            RW_TRY(draw_2d(ax));
    }
    if (ch->title)
        RW_TRY(push_text(ch, 0.5 * ch->w, 0.5 * ch->fs_title, ch->fs_title, 0, RW_TEXT_CENTER, RW_TEXT_TOP, INK,
                         ch->title));
    RW_TRY(rw_canvas_finish(ch->cv, &ch->pixels));
    for (int i = 0; i < ch->n_texts; i++) {
        const text_job *t = &ch->texts[i];
        RW_TRY(rw_text_draw(ch->font, ch->pixels, ch->w, ch->h, t->x, t->y, t->size, t->rot, t->ha, t->va, t->color,
                            t->s));
    }
    ch->rendered = 1;
cleanup:
    return rc;
}

int rw_chart_save(rw_chart *ch, const char *png_path)
{
    RW_CHECK(rw_chart_render(ch));
    return rw_png_write_rgb_from_rgba(png_path, ch->pixels, ch->w, ch->h);
}

const uint8_t *rw_chart_pixels(const rw_chart *ch) { return ch->rendered ? ch->pixels : NULL; }

int rw_chart_axes_to_pixel(const rw_chart_axes *ax, double x, double y, double *out_px, double *out_py)
{
    if (!ax->ch->rendered || ax->kind != AX_2D)
        return RW_ERROR(RW_EINPUT, "data-to-pixel mapping needs a rendered 2-D panel");
    *out_px = mapx(ax, x);
    *out_py = mapy(ax, y);
    return 0;
}

void rw_chart_axes_plot_rect(const rw_chart_axes *ax, double *x0, double *y0, double *x1, double *y1)
{
    *x0 = ax->p0x;
    *y0 = ax->p0y;
    *x1 = ax->p1x;
    *y1 = ax->p1y;
}

void rw_chart_axes_limits(const rw_chart_axes *ax, double *xlo, double *xhi, double *ylo, double *yhi)
{
    *xlo = ax->x0;
    *xhi = ax->x1;
    *ylo = ax->y0;
    *yhi = ax->y1;
}

void rw_chart_axes_legend_rect(const rw_chart_axes *ax, double *x0, double *y0, double *x1, double *y1)
{
    *x0 = ax->lg[0];
    *y0 = ax->lg[1];
    *x1 = ax->lg[2];
    *y1 = ax->lg[3];
}
