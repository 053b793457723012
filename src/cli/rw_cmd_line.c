/* railwear line FILE — the sections recognised from a track survey or a map
 * (linegeo.h): a curvature CSV, an x_m,y_m CSV or a GeoJSON line, printed as a
 * table or as JSON with the curvature residual of every section. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/cliopt.h"
#include "railwear/commands.h"
#include "railwear/error.h"
#include "railwear/json.h"
#include "railwear/linegeo.h"

enum {
    O_TOLERANCE = 1, O_MAX_JUMP, O_MIN_RADIUS, O_MIN_LENGTH, O_STRAIGHT_RADIUS, O_STATION_OFFSET, O_STEP,
    O_KNOT_SPACING, O_SAMPLES, O_JSON
};

static const rw_cli_option options[] = {
    {"tolerance", 0, 1, O_TOLERANCE, "K", "curvature noise a section may leave, 1/m (0: estimated)"},
    {"max-jump", 0, 1, O_MAX_JUMP, "K", "largest curvature step between samples, 1/m (0.1)"},
    {"min-radius", 0, 1, O_MIN_RADIUS, "M", "smallest radius accepted, m (10)"},
    {"min-length", 0, 1, O_MIN_LENGTH, "M", "shortest section, m (5)"},
    {"straight-radius", 0, 1, O_STRAIGHT_RADIUS, "M", "constant pieces with a larger radius are straights, m (20000)"},
    {"station-offset", 0, 1, O_STATION_OFFSET, "M", "farthest a station may lie from the line, m (50)"},
    {"step", 0, 1, O_STEP, "M", "curvature sample spacing from coordinates, m (1)"},
    {"knot-spacing", 0, 1, O_KNOT_SPACING, "M", "smoothing-spline knot spacing, m (2)"},
    {"samples", 0, 1, O_SAMPLES, "FILE", "also write the samples and the model's curvature as CSV"},
    {"json", 0, 0, O_JSON, NULL, "print JSON instead of the table"},
};

static const rw_cli_help help = RW_CLI_HELP_OF(
    "Usage: railwear line FILE [options]\n"
    "\n"
    "Recognise the sections (straight, clothoid transition, circular curve) of a line\n"
    "from field data and print them with the curvature residual of each (RMS and\n"
    "largest difference between the line model's curvature and the samples).\n"
    "FILE is one of (docs/lines.md):\n"
    "  *.csv with chainage_m and curvature_1pm or radius_m (> 0 turning left; a\n"
    "        straight is 0 curvature or an empty / inf radius), optional cant_mm,\n"
    "        gauge_mm, speed_limit_kmh\n"
    "  *.csv with x_m, y_m   projected coordinates in running order\n"
    "  *.geojson, *.json     one LineString in WGS 84 lon/lat (bare, a Feature or in a\n"
    "                        FeatureCollection) and Point features named as stations\n"
    "A case uses the same file with  line: {geometry: FILE}  in place of line.sections;\n"
    "the options below are the keys of line.geometry_fit.\n"
    "\n",
    options,
    "\n"
    "Example:\n"
    "  railwear line data/lines/tram_loop.geojson\n");

typedef struct lopts {
    const char *file, *samples;
    int json;
    rw_linegeo_options geo;
} lopts;

/* The options into o: 0, 1 after the help, or the error. */
static int parse_opts(lopts *o, int argc, char **argv)
{
    *o = (lopts){.geo = RW_LINEGEO_OPTIONS_INIT};
    const char *extra = NULL;
    rw_cli_parser p;
    rw_cli_begin(&p, &help, argc, argv);
    for (int id; (id = rw_cli_next_strict(&p)) != RW_CLI_END;) {
        double v = 0;
        switch (id) {
        case O_JSON: o->json = 1; break;
        case O_SAMPLES: o->samples = p.value; break;
        case RW_CLI_HELP: return 1;
        case RW_CLI_ARG:
            if (!o->file)
                o->file = p.value;
            else if (!extra)
                extra = p.value;
            break;
        case RW_CLI_UNKNOWN:
            return RW_ERROR(RW_EUSAGE, "unknown option or missing value: '%s'", p.text);
        default: {
            const char *name = p.option->name;
            RW_CHECK(rw_cli_parse_double(name, p.value, &v));
            if (!(v >= 0) || isinf(v) || (id != O_TOLERANCE && v == 0))
                return RW_ERROR(RW_EUSAGE, "--%s: %s must be a finite number > 0%s", name, p.value,
                                id == O_TOLERANCE ? " (or 0)" : "");
            switch (id) {
            case O_TOLERANCE: o->geo.tolerance = v; break;
            case O_MAX_JUMP: o->geo.max_jump = v; break;
            case O_MIN_RADIUS: o->geo.min_radius = v; break;
            case O_MIN_LENGTH: o->geo.min_length = v; break;
            case O_STRAIGHT_RADIUS: o->geo.straight_radius = v; break;
            case O_STATION_OFFSET: o->geo.station_offset = v; break;
            case O_STEP: o->geo.step = v; break;
            default: o->geo.knot_spacing = v; break;
            }
        }
        }
    }
    if (extra)
        return RW_ERROR(RW_EUSAGE, "unexpected argument '%s'", extra);
    if (!o->file)
        return RW_ERROR(RW_EUSAGE, "a geometry FILE is needed");
    return 0;
}

static const char *type_name(const rw_line_section *q)
{
    return q->type == RW_LINE_STRAIGHT ? "straight" : q->type == RW_LINE_TRANSITION ? "transition" : "curve";
}

static void section_json(rw_json *j, const rw_linegeo *g, size_t i)
{
    const rw_line_section *q = &g->sections[i];
    const rw_linegeo_fit *f = &g->fit[i];
    rw_json_kv_string(j, "type", type_name(q));
    rw_json_kv_number(j, "start_m", f->start);
    rw_json_kv_number(j, "length_m", q->length);
    if (q->type == RW_LINE_CURVE) {
        rw_json_kv_number(j, "radius_m", q->radius);
        rw_json_kv_string(j, "direction", q->direction == RW_LINE_LEFT ? "left" : "right");
        rw_json_kv_number(j, "cant_mm", q->cant * 1e3);
    }
    rw_json_kv_number(j, "curvature_begin_1pm", f->k_beg);
    rw_json_kv_number(j, "curvature_end_1pm", f->k_end);
    rw_json_kv_number(j, "rms_1pm", f->rms);
    rw_json_kv_number(j, "max_1pm", f->max);
    rw_json_kv_int(j, "samples", (long long)f->nsamples);
}

static void station_json(rw_json *j, const rw_linegeo *g, size_t i)
{
    rw_json_kv_string(j, "name", g->stations[i].name);
    rw_json_kv_number(j, "position_m", g->stations[i].position);
}

static void limit_json(rw_json *j, const rw_linegeo *g, size_t i)
{
    rw_json_kv_number(j, "from_m", g->limits[i].from);
    rw_json_kv_number(j, "to_m", g->limits[i].to);
    rw_json_kv_number(j, "speed_kmh", g->limits[i].speed * 3.6);
}

/* "key": [n objects, item i's fields by item]. */
static void json_list(rw_json *j, const char *key, const rw_linegeo *g, size_t n,
                      void (*item)(rw_json *, const rw_linegeo *, size_t))
{
    rw_json_key(j, key);
    rw_json_begin_array(j);
    for (size_t i = 0; i < n; i++) {
        rw_json_begin_object(j);
        item(j, g, i);
        rw_json_end_object(j);
    }
    rw_json_end_array(j);
}

static void print_json(const rw_linegeo *g, const char *file)
{
    rw_json j;
    rw_json_init(&j, stdout, 2);
    rw_json_begin_object(&j);
    rw_json_kv_string(&j, "file", file);
    rw_json_kv_string(&j, "source", rw_linegeo_source_name(g->source));
    rw_json_kv_number(&j, "length_m", g->length);
    rw_json_kv_int(&j, "samples", (long long)g->nsamples);
    rw_json_kv_int(&j, "points", (long long)g->npoints);
    rw_json_kv_number(&j, "tolerance_1pm", g->tolerance);
    rw_json_kv_number(&j, "rms_1pm", g->rms);
    rw_json_kv_number(&j, "max_1pm", g->max);
    rw_json_kv_number(&j, "point_noise_m", g->sigma);
    rw_json_kv_number(&j, "spline_dof", g->edf);
    rw_json_kv_number(&j, "projection_scale_error", g->projection_error);
    rw_json_kv_number(&j, "gauge_mean_mm", g->gauge_mean * 1e3);
    json_list(&j, "sections", g, g->nsections, section_json);
    json_list(&j, "stations", g, g->nstations, station_json);
    json_list(&j, "speed_limits", g, g->nlimits, limit_json);
    rw_json_end_object(&j);
    rw_json_finish(&j);
}

static void print_table(const rw_linegeo *g, const char *file)
{
    printf("%s: %s, %.1f m, %zu sections from %zu curvature samples", file, rw_linegeo_source_name(g->source),
           g->length, g->nsections, g->nsamples);
    if (g->npoints)
        printf(" (%zu points)", g->npoints);
    printf("\ntolerance %.3g 1/m; curvature residual RMS %.3g, max %.3g 1/m\n", g->tolerance, g->rms, g->max);
    if (!isnan(g->sigma))
        printf("point noise %.2f m (smoothing spline, %.1f degrees of freedom)\n", g->sigma, g->edf);
    if (!isnan(g->projection_error))
        printf("projection scale error at most %.2g (relative; radii and lengths alike)\n", g->projection_error);
    if (!isnan(g->gauge_mean))
        printf("gauge %.1f mm mean (%.1f .. %.1f); the line model uses line.gauge\n", g->gauge_mean * 1e3,
               g->gauge_min * 1e3, g->gauge_max * 1e3);
    printf("\n%4s  %-10s %9s %9s %9s %-5s %7s %10s %10s\n", "#", "type", "start_m", "length_m", "radius_m", "dir",
           "cant_mm", "rms_1pm", "max_1pm");
    for (size_t i = 0; i < g->nsections; i++) {
        const rw_line_section *q = &g->sections[i];
        const rw_linegeo_fit *f = &g->fit[i];
        char r[32] = "-", h[32] = "-";
        if (q->type == RW_LINE_CURVE) {
            snprintf(r, sizeof r, "%.1f", q->radius);
            snprintf(h, sizeof h, "%.0f", q->cant * 1e3);
        }
        printf("%4zu  %-10s %9.1f %9.1f %9s %-5s %7s %10.3g %10.3g\n", i, type_name(q), f->start, q->length, r,
               q->type == RW_LINE_CURVE ? (q->direction == RW_LINE_LEFT ? "left" : "right") : "-", h, f->rms,
               f->max);
    }
    if (g->nstations) {
        printf("\nstations (snapped to the line):\n");
        for (size_t i = 0; i < g->nstations; i++)
            printf("  %9.1f m  %s\n", g->stations[i].position, g->stations[i].name);
    }
    for (size_t i = 0; i < g->nlimits; i++)
        printf("%s%9.1f .. %.1f m: %.0f km/h\n", i ? "  " : "\nspeed limits:\n  ", g->limits[i].from,
               g->limits[i].to, g->limits[i].speed * 3.6);
}

/* The samples with the model's curvature (sections' linear pieces) as CSV. */
static int write_samples(const rw_linegeo *g, const char *path)
{
    FILE *fp = fopen(path, "w");
    if (!fp)
        return RW_ERROR(RW_EIO, "cannot write '%s'", path);
    fprintf(fp, "chainage_m,curvature_1pm,model_1pm,section\n");
    size_t q = 0;
    for (size_t i = 0; i < g->nsamples; i++) {
        while (q + 1 < g->nsections && g->s[i] >= g->fit[q + 1].start)
            q++;
        const rw_linegeo_fit *f = &g->fit[q];
        double u = g->sections[q].length > 0 ? (g->s[i] - f->start) / g->sections[q].length : 0;
        u = u < 0 ? 0 : (u > 1 ? 1 : u);
        fprintf(fp, "%.4f,%.8g,%.8g,%zu\n", g->s[i], g->kappa[i], f->k_beg + u * (f->k_end - f->k_beg), q);
    }
    if (fclose(fp) != 0)
        return RW_ERROR(RW_EIO, "cannot write '%s'", path);
    return 0;
}

static int run(int argc, char **argv)
{
    lopts o;
    int rc = parse_opts(&o, argc, argv);
    if (rc)
        return rc < 0 ? rc : 0;
    rw_linegeo *g = NULL;
    RW_CHECK(rw_linegeo_read(&g, o.file, &o.geo));
    rc = o.samples ? write_samples(g, o.samples) : 0;
    if (rc == 0) {
        if (o.json)
            print_json(g, o.file);
        else
            print_table(g, o.file);
    }
    rw_linegeo_free(g);
    return rc;
}

int rw_cmd_line(int argc, char **argv)
{
    int rc = run(argc, argv);
    if (rc < 0) {
        if (rc == RW_EUSAGE)
            return rw_cli_usage_error("line", rw_error_message(), "");
        return rw_cli_fail("line", rc);
    }
    return 0;
}
