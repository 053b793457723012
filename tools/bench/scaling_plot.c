/* The scaling figure of `make bench`: reads build/bench/campaign.csv (written by
 * tools/bench/campaign.py) and draws wall time and peak memory of the main job
 * against line length, FASTSIM grid, number of wheel steps and thread count into
 * build/bench/scaling.png (or argv[2]).
 * Usage: scaling_plot [campaign.csv [scaling.png]] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench_clock.h"
#include "railwear/chart.h"
#include "railwear/csv.h"
#include "railwear/error.h"
#include "railwear/text.h"

enum { S_LENGTH, S_GRID, S_WHEEL_STEPS, S_THREADS, NSERIES };
#define MAXPTS 64

typedef struct {
    int n;
    double x[MAXPTS], wall[MAXPTS], rss[MAXPTS];
} series;

/* Repeated x (the alternating thread pairs): one point, the median wall time. */
static void median_by_x(series *s)
{
    series out = {0};
    for (int i = 0; i < s->n; i++) {
        int seen = 0;
        for (int k = 0; k < out.n; k++)
            seen |= out.x[k] == s->x[i];
        if (seen)
            continue;
        double w[MAXPTS], r = 0;
        int m = 0;
        for (int j = 0; j < s->n; j++)
            if (s->x[j] == s->x[i]) {
                w[m++] = s->wall[j];
                r = fmax(r, s->rss[j]);
            }
        qsort(w, (size_t)m, sizeof *w, cmp_double);
        out.x[out.n] = s->x[i];
        out.wall[out.n] = m % 2 ? w[m / 2] : 0.5 * (w[m / 2 - 1] + w[m / 2]);
        out.rss[out.n] = r;
        out.n++;
    }
    *s = out;
}

static int panel(rw_chart *ch, int k, const series *s, const char *title, const char *xlabel, int with_rss)
{
    rw_chart_axes *ax;
    RW_CHECK(rw_chart_grid_axes(ch, &ax, 2, 2, k / 2, k % 2));
    RW_CHECK(rw_chart_axes_labels(ax, title, xlabel, with_rss ? "wall time [s]  /  peak memory [100 MB]"
                                                               : "wall time [s]"));
    rw_chart_axes_grid(ax, 1);
    double ymax = 0, xmax = 0;
    for (int i = 0; i < s->n; i++) {
        ymax = fmax(ymax, fmax(s->wall[i], with_rss ? s->rss[i] / 100.0 : 0));
        xmax = fmax(xmax, s->x[i]);
    }
    if (k == S_THREADS)
        rw_chart_axes_xlim(ax, 0.5, xmax + 0.5);
    else
        rw_chart_axes_xlim(ax, 0, 1.08 * xmax);
    rw_chart_axes_ylim(ax, 0, 1.15 * ymax);
    rw_chart_style st = RW_CHART_STYLE_INIT;
    st.color = rw_chart_palette(0);
    st.marker = RW_MARKER_CIRCLE;
    st.marker_size = 10;
    st.label = "wall time";
    RW_CHECK(rw_chart_line(ax, s->n, s->x, s->wall, &st));
    if (with_rss) {
        double r[MAXPTS];
        for (int i = 0; i < s->n; i++)
            r[i] = s->rss[i] / 100.0;
        rw_chart_style sm = RW_CHART_STYLE_INIT;
        sm.color = rw_chart_palette(1);
        sm.dash = RW_DASH_DASHED;
        sm.marker = RW_MARKER_SQUARE;
        sm.marker_size = 10;
        sm.marker_hollow = 1;
        sm.label = "peak memory / 100 MB";
        RW_CHECK(rw_chart_line(ax, s->n, s->x, r, &sm));
    }
    if (k == S_THREADS && s->n >= 2 && s->x[0] == 1 && s->wall[1] > 0) {
        /* ideal scaling from the one-thread median */
        double xi[2] = {1, 2}, yi[2] = {s->wall[0], 0.5 * s->wall[0]};
        rw_chart_style si = RW_CHART_STYLE_INIT;
        si.color = rw_chart_palette(2);
        si.dash = RW_DASH_DOTTED;
        si.line_width = 2;
        si.label = "ideal (1 / threads)";
        RW_CHECK(rw_chart_line(ax, 2, xi, yi, &si));
        char txt[64];
        snprintf(txt, sizeof txt, "speed-up %.2f (ratio of the medians)", s->wall[0] / s->wall[1]);
        rw_color black = {0, 0, 0, 255};
        RW_CHECK(rw_chart_annotate(ax, 1.5, 0.2 * ymax, txt, RW_TEXT_CENTER, RW_TEXT_BOTTOM, black));
    }
    rw_chart_legend(ax, k == S_THREADS ? RW_LEGEND_UPPER_RIGHT : RW_LEGEND_AUTO);
    return 0;
}

int main(int argc, char **argv)
{
    const char *in = argc > 1 ? argv[1] : "build/bench/campaign.csv";
    const char *out = argc > 2 ? argv[2] : "build/bench/scaling.png";
    rw_csv_table t;
    if (rw_csv_read(in, 5, &t) < 0) {
        fprintf(stderr, "scaling_plot: %s\n", rw_error_message());
        return 1;
    }
    series s[NSERIES] = {{0}};
    for (size_t i = 0; i < t.nrows; i++) {
        int k = (int)rw_csv_at(&t, i, 0);
        if (k < 0 || k >= NSERIES || s[k].n == MAXPTS)
            continue;
        series *q = &s[k];
        q->x[q->n] = rw_csv_at(&t, i, 1);
        q->wall[q->n] = rw_csv_at(&t, i, 2);
        q->rss[q->n] = rw_csv_at(&t, i, 4);
        q->n++;
    }
    rw_csv_free(&t);
    for (int k = 0; k < NSERIES; k++)
        median_by_x(&s[k]);
    rw_chart *ch = NULL;
    int rc = rw_chart_new(&ch, 1600, 1100);
    if (rc == 0)
        rc = rw_chart_title(ch, "railwear main job (Florence case): cost against problem size and threads");
    if (rc == 0)
        rc = panel(ch, S_LENGTH, &s[S_LENGTH], "line length (1 wheel step, 1 thread)", "simulated line [km]", 1);
    if (rc == 0)
        rc = panel(ch, S_GRID, &s[S_GRID], "FASTSIM grid (600 m, 1 wheel step)", "cells per contact patch", 0);
    if (rc == 0)
        rc = panel(ch, S_WHEEL_STEPS, &s[S_WHEEL_STEPS], "wheel steps (600 m)", "wheel steps", 0);
    if (rc == 0)
        rc = panel(ch, S_THREADS, &s[S_THREADS], "threads (whole line, 1 wheel step, median)", "threads", 1);
    if (rc == 0)
        rc = rw_chart_save(ch, out);
    rw_chart_free(ch);
    if (rc < 0) {
        fprintf(stderr, "scaling_plot: %s\n", rw_error_message());
        return 1;
    }
    printf("scaling figure: %s\n", out);
    return 0;
}
