/* railwear — line model: layout, cant, speed profile, features, friction. */
#include "railwear/line.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/csv.h"
#include "railwear/error.h"
#include "railwear/linegeo.h"

#define KMH (1.0 / 3.6)
#define DEG (M_PI / 180.0)
#define G_ACC 9.80665

/* ---- schema ------------------------------------------------------------------------ */

static const char *const section_types[] = {"straight", "transition", "curve", NULL};
static const char *const directions[] = {"left", "right", NULL};
static const char *const speed_modes[] = {"stations", "csv", "constant", NULL};
static const char *const feature_types[] = {"crossing", "switch", NULL};
static const char *const sides[] = {"both", "left", "right", NULL};

static const rw_cfg_key section_keys[] = {
    {.name = "type", .type = RW_CFG_ENUM, .enum_names = section_types, .flags = RW_CFG_REQUIRED,
     .offset = offsetof(rw_line_section, type), .help = "straight | transition (clothoid) | curve"},
    {.name = "length", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 1e6,
     .flags = RW_CFG_REQUIRED, .offset = offsetof(rw_line_section, length), .help = "section length"},
    {.name = "radius", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 1e7, .def = "0",
     .offset = offsetof(rw_line_section, radius), .help = "curve radius (curve sections)"},
    {.name = "direction", .type = RW_CFG_ENUM, .enum_names = directions, .def = "left",
     .offset = offsetof(rw_line_section, direction), .help = "curve direction in the running sense"},
    {.name = "cant", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 0, .max = 250,
     .def = "0", .offset = offsetof(rw_line_section, cant),
     .help = "cant (superelevation) of a curve, towards its centre; ramps linearly in transitions"},
    {.name = "speed_limit", .type = RW_CFG_DOUBLE, .unit = "km/h", .scale = KMH, .min = 0, .max = 500,
     .def = "0", .offset = offsetof(rw_line_section, speed_limit), .help = "speed limit in this section (0: none)"},
    {.name = "mu_tread", .type = RW_CFG_DOUBLE, .min = 0, .max = 1, .def = "0",
     .offset = offsetof(rw_line_section, mu_tread), .help = "tread friction here (0: line default)"},
    {.name = "mu_flange", .type = RW_CFG_DOUBLE, .min = 0, .max = 1, .def = "0",
     .offset = offsetof(rw_line_section, mu_flange), .help = "flange friction here (0: line default)"},
};
static const rw_cfg_schema section_schema = RW_CFG_SCHEMA("line.section", rw_line_section,
                                                          section_keys, NULL);

static const rw_cfg_key station_keys[] = {
    {.name = "name", .type = RW_CFG_STRING, .def = "", .offset = offsetof(rw_line_station, name),
     .help = "station name"},
    {.name = "position", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 1e7, .flags = RW_CFG_REQUIRED,
     .offset = offsetof(rw_line_station, position), .help = "stopping position along the line"},
    {.name = "dwell", .type = RW_CFG_DOUBLE, .unit = "s", .min = 0, .max = 3600, .def = "20",
     .offset = offsetof(rw_line_station, dwell), .help = "dwell time"},
};
static const rw_cfg_schema station_schema = RW_CFG_SCHEMA("line.speed.station", rw_line_station,
                                                          station_keys, NULL);

static const rw_cfg_key limit_keys[] = {
    {.name = "from", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 1e7, .flags = RW_CFG_REQUIRED,
     .offset = offsetof(rw_line_limit, from), .help = "start of the limit"},
    {.name = "to", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 1e7, .flags = RW_CFG_REQUIRED,
     .offset = offsetof(rw_line_limit, to), .help = "end of the limit"},
    {.name = "speed", .type = RW_CFG_DOUBLE, .unit = "km/h", .scale = KMH, .min = 0, .max = 500,
     .flags = RW_CFG_REQUIRED, .offset = offsetof(rw_line_limit, speed), .help = "speed limit"},
};
static const rw_cfg_schema limit_schema = RW_CFG_SCHEMA("line.speed.limit", rw_line_limit, limit_keys, NULL);

static const rw_cfg_key speed_keys[] = {
    {.name = "mode", .type = RW_CFG_ENUM, .enum_names = speed_modes, .def = "constant",
     .offset = offsetof(rw_line_speed_params, mode), .help = "stations | csv | constant"},
    {.name = "max_speed", .type = RW_CFG_DOUBLE, .unit = "km/h", .scale = KMH, .min = 0.1, .max = 500,
     .def = "60", .offset = offsetof(rw_line_speed_params, max_speed), .help = "maximum speed"},
    {.name = "acceleration", .type = RW_CFG_DOUBLE, .unit = "m/s^2", .min = 0.01, .max = 5, .def = "1.0",
     .offset = offsetof(rw_line_speed_params, acceleration), .help = "traction acceleration"},
    {.name = "deceleration", .type = RW_CFG_DOUBLE, .unit = "m/s^2", .min = 0.01, .max = 5, .def = "1.0",
     .offset = offsetof(rw_line_speed_params, deceleration), .help = "service braking deceleration"},
    {.name = "coasting_deceleration", .type = RW_CFG_DOUBLE, .unit = "m/s^2", .min = 0, .max = 5,
     .def = "0.05", .offset = offsetof(rw_line_speed_params, coasting_deceleration),
     .help = "decelerations up to this count as coasting (no brake)"},
    {.name = "curve_lateral_acceleration", .type = RW_CFG_DOUBLE, .unit = "m/s^2", .min = 0, .max = 3,
     .def = "0", .offset = offsetof(rw_line_speed_params, curve_lateral_acceleration),
     .help = "allowed unbalanced lateral acceleration in curves (0: no curve speed limit)"},
    {.name = "start_speed", .type = RW_CFG_DOUBLE, .unit = "km/h", .scale = KMH, .min = 0, .max = 500,
     .def = "0", .offset = offsetof(rw_line_speed_params, start_speed),
     .help = "speed at s = 0 (stations mode without a station at 0)"},
    {.name = "stations", .type = RW_CFG_LIST, .sub = &station_schema, .flags = RW_CFG_OPTIONAL,
     .offset = offsetof(rw_line_speed_params, stations),
     .count_offset = offsetof(rw_line_speed_params, nstations), .help = "stops (stations mode)"},
    {.name = "limits", .type = RW_CFG_LIST, .sub = &limit_schema, .flags = RW_CFG_OPTIONAL,
     .offset = offsetof(rw_line_speed_params, limits),
     .count_offset = offsetof(rw_line_speed_params, nlimits), .help = "speed limits over distance ranges"},
    {.name = "csv", .type = RW_CFG_PATH, .flags = RW_CFG_OPTIONAL, .offset = offsetof(rw_line_speed_params, csv),
     .help = "csv mode: file of 'distance_m, speed_kmh' lines"},
    {.name = "grid", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.05, .max = 100, .def = "1",
     .offset = offsetof(rw_line_speed_params, grid), .help = "resolution of the speed table"},
};
static const rw_cfg_schema speed_schema = RW_CFG_SCHEMA("line.speed", rw_line_speed_params, speed_keys, NULL);

static const rw_cfg_key zone_keys[] = {
    {.name = "from", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 1e7, .flags = RW_CFG_REQUIRED,
     .offset = offsetof(rw_line_zone_friction, from), .help = "start"},
    {.name = "to", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 1e7, .flags = RW_CFG_REQUIRED,
     .offset = offsetof(rw_line_zone_friction, to), .help = "end"},
    {.name = "mu_tread", .type = RW_CFG_DOUBLE, .min = 0, .max = 1, .def = "0",
     .offset = offsetof(rw_line_zone_friction, mu_tread), .help = "tread friction (0: unchanged)"},
    {.name = "mu_flange", .type = RW_CFG_DOUBLE, .min = 0, .max = 1, .def = "0",
     .offset = offsetof(rw_line_zone_friction, mu_flange), .help = "flange friction (0: unchanged; lubricated ~0.1)"},
};
static const rw_cfg_schema zone_schema = RW_CFG_SCHEMA("line.friction_zone", rw_line_zone_friction,
                                                       zone_keys, NULL);

static const rw_cfg_key feature_keys[] = {
    {.name = "type", .type = RW_CFG_ENUM, .enum_names = feature_types, .def = "crossing",
     .offset = offsetof(rw_line_feature, type), .help = "crossing | switch"},
    {.name = "name", .type = RW_CFG_STRING, .def = "", .offset = offsetof(rw_line_feature, name), .help = "label"},
    {.name = "position", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 1e7, .flags = RW_CFG_REQUIRED,
     .offset = offsetof(rw_line_feature, position), .help = "start of the feature"},
    {.name = "length", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 1000, .def = "2",
     .offset = offsetof(rw_line_feature, length), .help = "length of the gap / raised groove bottom"},
    {.name = "flange_tip", .type = RW_CFG_BOOL, .def = "true", .offset = offsetof(rw_line_feature, flange_tip),
     .help = "flange-tip running over the gap (004 §5.1)"},
    {.name = "side", .type = RW_CFG_ENUM, .enum_names = sides, .def = "both",
     .offset = offsetof(rw_line_feature, side), .help = "rails concerned: both | left | right"},
};
static const rw_cfg_schema feature_schema = RW_CFG_SCHEMA("line.feature", rw_line_feature,
                                                          feature_keys, NULL);

static int line_validate(void *obj, const char *where);

static const rw_cfg_key line_keys[] = {
    {.name = "name", .type = RW_CFG_STRING, .def = "line", .offset = offsetof(rw_line_params, name), .help = "line name"},
    {.name = "description", .type = RW_CFG_STRING, .def = "", .offset = offsetof(rw_line_params, description),
     .help = "source and reconstruction notes"},
    {.name = "gauge", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 600, .max = 2000, .def = "1435",
     .offset = offsetof(rw_line_params, gauge), .help = "nominal track gauge"},
    {.name = "rail_inclination", .type = RW_CFG_DOUBLE, .unit = "1:n", .min = 0, .max = 1000, .def = "40",
     .offset = offsetof(rw_line_params, rail_inclination), .help = "rail inclination 1:n (0: vertical rails)"},
    {.name = "contact_spacing", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 600, .max = 2200,
     .def = "1500", .offset = offsetof(rw_line_params, contact_spacing),
     .help = "lateral distance of the rolling circles (cant angle = asin(cant / this))"},
    {.name = "mu_tread", .type = RW_CFG_DOUBLE, .min = 0.01, .max = 1, .def = "0.4",
     .offset = offsetof(rw_line_params, mu_tread), .help = "default tread friction coefficient"},
    {.name = "mu_flange", .type = RW_CFG_DOUBLE, .min = 0.01, .max = 1, .def = "0.4",
     .offset = offsetof(rw_line_params, mu_flange), .help = "default flange friction coefficient"},
    {.name = "flange_angle", .type = RW_CFG_DOUBLE, .unit = "deg", .scale = DEG, .min = 1, .max = 89, .def = "25",
     .offset = offsetof(rw_line_params, flange_angle), .help = "contact angles above this are flange contacts"},
    {.name = "start", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 0, .def = "0",
     .offset = offsetof(rw_line_params, start), .help = "chainage of s = 0 (reports)"},
    {.name = "sections", .type = RW_CFG_LIST, .sub = &section_schema, .flags = RW_CFG_OPTIONAL,
     .offset = offsetof(rw_line_params, sections), .count_offset = offsetof(rw_line_params, nsections),
     .help = "layout, in running order (or geometry)"},
    {.name = "geometry", .type = RW_CFG_PATH, .flags = RW_CFG_OPTIONAL, .offset = offsetof(rw_line_params, geometry),
     .help = "in place of sections: a curvature CSV, x_m,y_m CSV or GeoJSON line whose sections are recognised "
             "(docs/lines.md)"},
    {.name = "geometry_fit", .type = RW_CFG_SECTION, .sub = &rw_linegeo_schema, .flags = RW_CFG_OPTIONAL,
     .offset = offsetof(rw_line_params, geometry_fit), .help = "how the sections of the geometry file are recognised"},
    {.name = "speed", .type = RW_CFG_SECTION, .sub = &speed_schema, .flags = RW_CFG_OPTIONAL,
     .offset = offsetof(rw_line_params, speed), .help = "speed profile"},
    {.name = "friction_zones", .type = RW_CFG_LIST, .sub = &zone_schema, .flags = RW_CFG_OPTIONAL,
     .offset = offsetof(rw_line_params, zones), .count_offset = offsetof(rw_line_params, nzones),
     .help = "friction over distance ranges (lubrication, rain)"},
    {.name = "features", .type = RW_CFG_LIST, .sub = &feature_schema, .flags = RW_CFG_OPTIONAL,
     .offset = offsetof(rw_line_params, features), .count_offset = offsetof(rw_line_params, nfeatures),
     .help = "switches and crossings"},
};

const rw_cfg_schema rw_line_schema = RW_CFG_SCHEMA("line", rw_line_params, line_keys, line_validate);

/* line.geometry: the sections (and, when the line gives none, the stations) recognised
 * from the file, resolved here, after the overrides, so that they are checked, hashed
 * and seen by every user of the parameters like written sections. */
static int resolve_geometry(rw_line_params *p, const char *where)
{
    if (p->geometry && p->nsections)
        return RW_ERROR(RW_EINPUT, "%s: give either sections or geometry, not both", where);
    if (!p->geometry && !p->nsections)
        return RW_ERROR(RW_EINPUT, "%s: sections (the layout) or geometry (a file to recognise it from) is needed",
                        where);
    if (!p->geometry)
        return 0;
    rw_linegeo *g = NULL;
    int rc = rw_linegeo_read(&g, p->geometry, &p->geometry_fit);
    if (rc < 0) {
        rw_error_prefix("%s: geometry: ", where);
        return rc;
    }
    rw_line_limit *lim = realloc(p->speed.limits, (p->speed.nlimits + g->nlimits + 1) * sizeof *lim);
    if (!lim) {
        rw_linegeo_free(g);
        return RW_ERROR(RW_ENOMEM, "line");
    }
    p->speed.limits = lim;
    for (size_t i = 0; i < g->nlimits; i++)
        p->speed.limits[p->speed.nlimits++] = g->limits[i];
    p->sections = g->sections;
    p->nsections = g->nsections;
    g->sections = NULL;
    if (!p->speed.nstations && g->nstations) {
        p->speed.stations = g->stations;
        p->speed.nstations = g->nstations;
        g->stations = NULL;
        g->nstations = 0;
    }
    rw_linegeo_free(g);
    return 0;
}

static int line_validate(void *obj, const char *where)
{
    rw_line_params *p = obj;
    RW_CHECK(resolve_geometry(p, where));
    for (size_t i = 0; i < p->nsections; i++)
        if (p->sections[i].type == RW_LINE_CURVE && p->sections[i].radius <= 0)
            return RW_ERROR(RW_EINPUT, "%s: sections[%zu]: a curve needs radius > 0", where, i);
    for (size_t i = 1; i < p->speed.nstations; i++)
        if (p->speed.stations[i].position <= p->speed.stations[i - 1].position)
            return RW_ERROR(RW_EINPUT, "%s: speed.stations[%zu]: positions must increase", where, i);
    if (p->speed.mode == RW_LINE_SPEED_CSV && !p->speed.csv)
        return RW_ERROR(RW_EINPUT, "%s: speed.mode csv needs speed.csv", where);
    return 0;
}

/* ---- runtime object ---------------------------------------------------------------- */

struct rw_line {
    rw_line_params p;            /* deep copy of the arrays (names not kept) */
    double length;
    double *s0;                  /* start of section i, nsections + 1 entries */
    double *k_end, *h_end;       /* curvature and signed cant at the end of section i */
    double *k_beg, *h_beg;       /* ... and at its start */
    /* speed table on a uniform grid */
    size_t ng;
    double dg;
    double *v, *t;               /* speed, running time at grid nodes */
    unsigned char *stop;         /* node is a station */
    double dwell_total;
};

static void *dup_array(const void *src, size_t n, size_t size)
{
    if (!n || !src)
        return NULL;
    void *d = malloc(n * size);
    if (d)
        memcpy(d, src, n * size);
    return d;
}

static double section_curv(const rw_line_section *q)
{
    if (q->type != RW_LINE_CURVE)
        return 0.0;
    return (q->direction == RW_LINE_RIGHT ? -1.0 : 1.0) / q->radius;
}

static double section_cant(const rw_line_section *q)
{
    if (q->type == RW_LINE_CURVE)
        return (q->direction == RW_LINE_RIGHT ? -1.0 : 1.0) * q->cant;
    return 0.0;
}

/* The speed table: rows of distance_m, speed_kmh (further columns ignored). */
static int read_speed_csv(const char *path, double **ds, double **dv, size_t *n)
{
    rw_csv_table t;
    RW_CHECK(rw_csv_read(path, 2, &t));
    double *a = malloc(t.nrows * sizeof *a), *b = malloc(t.nrows * sizeof *b);
    int rc = 0;
    if (!a || !b) {
        rc = RW_ERROR(RW_ENOMEM, "speed table");
        goto cleanup;
    }
    for (size_t i = 0; i < t.nrows; i++) {
        a[i] = rw_csv_at(&t, i, 0);
        b[i] = rw_csv_at(&t, i, 1) * KMH;
        if (rw_csv_at(&t, i, 1) < 0) {
            rc = RW_ERROR(RW_EINPUT, "%s:%zu: speed %g km/h must be >= 0", path, t.line[i], rw_csv_at(&t, i, 1));
            goto cleanup;
        }
        if (i && !(a[i] > a[i - 1])) {
            rc = RW_ERROR(RW_EINPUT, "%s:%zu: distances must increase (%g m after %g m)", path, t.line[i], a[i],
                          a[i - 1]);
            goto cleanup;
        }
    }
    if (t.nrows < 2)
        rc = RW_ERROR(RW_EINPUT, "%s: speed table needs at least 2 rows", path);
cleanup:
    *n = t.nrows;
    rw_csv_free(&t);
    if (rc < 0) {
        free(a);
        free(b);
        return rc;
    }
    *ds = a;
    *dv = b;
    return 0;
}

static double interp_table(const double *x, const double *y, size_t n, double s)
{
    if (s <= x[0])
        return y[0];
    if (s >= x[n - 1])
        return y[n - 1];
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (x[mid] <= s) lo = mid; else hi = mid;
    }
    double u = (s - x[lo]) / (x[hi] - x[lo]);
    return y[lo] + u * (y[hi] - y[lo]);
}

static int build_speed(rw_line *L, const char *csv)
{
    const rw_line_speed_params *sp = &L->p.speed;
    double grid = sp->grid > 0 ? sp->grid : 1.0;
    L->ng = (size_t)ceil(L->length / grid) + 1;
    if (L->ng < 2)
        L->ng = 2;
    L->dg = L->length / (double)(L->ng - 1);
    L->v = calloc(L->ng, sizeof *L->v);
    L->t = calloc(L->ng, sizeof *L->t);
    L->stop = calloc(L->ng, 1);
    if (!L->v || !L->t || !L->stop)
        return RW_ERROR(RW_ENOMEM, "speed table");
    double vmax = sp->max_speed > 0 ? sp->max_speed : 60 * KMH;
    double *ds = NULL, *dv = NULL;
    size_t nd = 0;
    if (sp->mode == RW_LINE_SPEED_CSV)
        RW_CHECK(read_speed_csv(csv, &ds, &dv, &nd));
    for (size_t i = 0; i < L->ng; i++) {
        double s = (double)i * L->dg, lim = vmax;
        if (sp->mode == RW_LINE_SPEED_CSV) {
            L->v[i] = interp_table(ds, dv, nd, s);
            continue;
        }
        if (sp->mode == RW_LINE_SPEED_STATIONS) {
            int k = rw_line_section_at(L, s);
            if (L->p.sections[k].speed_limit > 0 && L->p.sections[k].speed_limit < lim)
                lim = L->p.sections[k].speed_limit;
            for (size_t j = 0; j < sp->nlimits; j++)
                if (s >= sp->limits[j].from && s <= sp->limits[j].to && sp->limits[j].speed < lim)
                    lim = sp->limits[j].speed;
            double kap = fabs(rw_line_curvature(L, s));
            if (sp->curve_lateral_acceleration > 0 && kap > 0) {
                double h = fabs(rw_line_cant(L, s));
                double vc = sqrt((sp->curve_lateral_acceleration + G_ACC * h / L->p.contact_spacing) / kap);
                if (vc < lim)
                    lim = vc;
            }
        }
        L->v[i] = lim;
    }
    free(ds);
    free(dv);
    if (sp->mode == RW_LINE_SPEED_STATIONS) {
        for (size_t j = 0; j < sp->nstations; j++) {
            double pos = sp->stations[j].position;
            if (pos < -1e-9 || pos > L->length + 1e-9)
                return RW_ERROR(RW_EINPUT, "station %zu at %.1f m is outside the line (0 .. %.1f m)", j,
                                pos, L->length);
            size_t i = (size_t)llround(pos / L->dg);
            if (i >= L->ng) i = L->ng - 1;
            L->stop[i] = 1;
            L->v[i] = 0.0;
            L->dwell_total += sp->stations[j].dwell;
        }
        if (!L->stop[0])
            L->v[0] = fmin(L->v[0], sp->start_speed);
        /* forward pass: traction limit; backward pass: braking limit */
        for (size_t i = 1; i < L->ng; i++) {
            double va = sqrt(L->v[i - 1] * L->v[i - 1] + 2 * sp->acceleration * L->dg);
            if (L->v[i] > va)
                L->v[i] = va;
        }
        for (size_t i = L->ng - 1; i-- > 0;) {
            double vb = sqrt(L->v[i + 1] * L->v[i + 1] + 2 * sp->deceleration * L->dg);
            if (L->v[i] > vb)
                L->v[i] = vb;
        }
    }
    /* running time: exact for uniform acceleration in each cell */
    const double vfloor = 0.05;
    L->t[0] = 0;
    for (size_t i = 1; i < L->ng; i++) {
        double vs = L->v[i - 1] + L->v[i];
        if (vs < 2 * vfloor)
            vs = 2 * vfloor;
        L->t[i] = L->t[i - 1] + 2 * L->dg / vs;
    }
    return 0;
}

int rw_line_new(rw_line **out, const rw_line_params *par)
{
    int rc = 0;
    *out = NULL;
    if (!par || par->nsections == 0)
        return RW_ERROR(RW_EINPUT, "line: at least one section is needed");
    rw_line *L = calloc(1, sizeof *L);
    if (!L)
        return RW_ERROR(RW_ENOMEM, "line");
    L->p = *par;
    L->p.name = NULL;
    L->p.description = NULL;
    L->p.geometry = NULL;
    L->p.speed.csv = NULL;
    L->p.sections = dup_array(par->sections, par->nsections, sizeof *par->sections);
    L->p.speed.stations = dup_array(par->speed.stations, par->speed.nstations, sizeof *par->speed.stations);
    L->p.speed.limits = dup_array(par->speed.limits, par->speed.nlimits, sizeof *par->speed.limits);
    L->p.zones = dup_array(par->zones, par->nzones, sizeof *par->zones);
    L->p.features = dup_array(par->features, par->nfeatures, sizeof *par->features);
    size_t ns = par->nsections;
    L->s0 = calloc(ns + 1, sizeof *L->s0);
    L->k_end = calloc(ns, sizeof(double));
    L->h_end = calloc(ns, sizeof(double));
    L->k_beg = calloc(ns, sizeof(double));
    L->h_beg = calloc(ns, sizeof(double));
    if (!L->p.sections || !L->s0 || !L->k_end || !L->h_end || !L->k_beg || !L->h_beg ||
        (par->speed.nstations && !L->p.speed.stations) || (par->speed.nlimits && !L->p.speed.limits) ||
        (par->nzones && !L->p.zones) || (par->nfeatures && !L->p.features)) {
        rc = RW_ERROR(RW_ENOMEM, "line");
        goto cleanup;
    }
    for (size_t i = 0; i < par->speed.nstations; i++)
        L->p.speed.stations[i].name = NULL;
    for (size_t i = 0; i < par->nfeatures; i++)
        L->p.features[i].name = NULL;
    if (L->p.contact_spacing <= 0)
        L->p.contact_spacing = 1.5;
    if (L->p.gauge <= 0)
        L->p.gauge = 1.435;
    if (L->p.flange_angle <= 0)
        L->p.flange_angle = 25 * DEG;
    if (L->p.mu_tread <= 0)
        L->p.mu_tread = 0.4;
    if (L->p.mu_flange <= 0)
        L->p.mu_flange = L->p.mu_tread;
    if (L->p.speed.max_speed <= 0)
        L->p.speed.max_speed = 60 * KMH;
    if (L->p.speed.acceleration <= 0)
        L->p.speed.acceleration = 1.0;
    if (L->p.speed.deceleration <= 0)
        L->p.speed.deceleration = 1.0;
    for (size_t i = 0; i < ns; i++) {
        const rw_line_section *q = &L->p.sections[i];
        if (q->length <= 0 || (q->type == RW_LINE_CURVE && q->radius <= 0)) {
            rc = RW_ERROR(RW_EINPUT, "line: sections[%zu]: length > 0 and (curves) radius > 0 needed", i);
            goto cleanup;
        }
        L->s0[i + 1] = L->s0[i] + q->length;
    }
    L->length = L->s0[ns];
    /* end values: straight and curve constant; transition linear between neighbours */
    for (size_t i = 0; i < ns; i++) {
        const rw_line_section *q = &L->p.sections[i];
        if (q->type != RW_LINE_TRANSITION) {
            L->k_beg[i] = L->k_end[i] = section_curv(q);
            L->h_beg[i] = L->h_end[i] = section_cant(q);
        }
    }
    for (size_t i = 0; i < ns; i++) {
        if (L->p.sections[i].type != RW_LINE_TRANSITION)
            continue;
        /* previous / next non-transition sections (consecutive transitions share them) */
        double kb = 0, hb = 0, ke = 0, he = 0;
        if (i > 0) { kb = L->k_end[i - 1]; hb = L->h_end[i - 1]; }
        size_t j = i + 1;
        while (j < ns && L->p.sections[j].type == RW_LINE_TRANSITION)
            j++;
        if (j < ns) { ke = L->k_beg[j]; he = L->h_beg[j]; }
        /* within a run of transitions, interpolate by length to the next fixed section */
        double run = L->s0[j] - L->s0[i];
        L->k_beg[i] = kb; L->h_beg[i] = hb;
        L->k_end[i] = kb + (ke - kb) * L->p.sections[i].length / run;
        L->h_end[i] = hb + (he - hb) * L->p.sections[i].length / run;
    }
    if (L->p.speed.mode == RW_LINE_SPEED_CSV && !par->speed.csv) {
        rc = RW_ERROR(RW_EINPUT, "line: speed mode csv needs a csv path");
        goto cleanup;
    }
    RW_TRY(build_speed(L, par->speed.csv));
    *out = L;
    return 0;
cleanup:
    rw_line_free(L);
    return rc;
}

int rw_line_new_reversed(rw_line **out, const rw_line *line)
{
    *out = NULL;
    const rw_line_params *f = &line->p;
    if (f->speed.mode == RW_LINE_SPEED_CSV)
        return RW_ERROR(RW_EINPUT, "line: the return trip of a line with a csv speed profile is not defined "
                                   "(give the line with speed mode stations or constant)");
    double L = line->length;
    rw_line_params r = *f;
    r.sections = dup_array(f->sections, f->nsections, sizeof *f->sections);
    r.speed.stations = dup_array(f->speed.stations, f->speed.nstations, sizeof *f->speed.stations);
    r.speed.limits = dup_array(f->speed.limits, f->speed.nlimits, sizeof *f->speed.limits);
    r.zones = dup_array(f->zones, f->nzones, sizeof *f->zones);
    r.features = dup_array(f->features, f->nfeatures, sizeof *f->features);
    int rc = 0;
    if (!r.sections || (f->speed.nstations && !r.speed.stations) || (f->speed.nlimits && !r.speed.limits) ||
        (f->nzones && !r.zones) || (f->nfeatures && !r.features)) {
        rc = RW_ERROR(RW_ENOMEM, "line");
        goto cleanup;
    }
    /* s' = L - s: sections and stations in reverse order, ranges mirrored; curve
       directions kept (the mirror image of the return trip, line.h) */
    for (size_t i = 0; i < f->nsections; i++)
        r.sections[i] = f->sections[f->nsections - 1 - i];
    for (size_t i = 0; i < f->speed.nstations; i++) {
        r.speed.stations[i] = f->speed.stations[f->speed.nstations - 1 - i];
        r.speed.stations[i].position = L - r.speed.stations[i].position;
    }
    for (size_t i = 0; i < f->speed.nlimits; i++) {
        r.speed.limits[i].from = L - f->speed.limits[i].to;
        r.speed.limits[i].to = L - f->speed.limits[i].from;
    }
    for (size_t i = 0; i < f->nzones; i++) {
        r.zones[i].from = L - f->zones[i].to;
        r.zones[i].to = L - f->zones[i].from;
    }
    for (size_t i = 0; i < f->nfeatures; i++)
        r.features[i].position = L - f->features[i].position - f->features[i].length;
    rc = rw_line_new(out, &r);
cleanup:
    free(r.sections);
    free(r.speed.stations);
    free(r.speed.limits);
    free(r.zones);
    free(r.features);
    return rc;
}

int rw_line_load(rw_line **out, const char *path, const rw_cfg_override *overrides, size_t n)
{
    rw_line_params p;
    memset(&p, 0, sizeof p);
    *out = NULL;
    RW_CHECK(rw_cfg_load(&rw_line_schema, path, overrides, n, &p));
    int rc = rw_line_new(out, &p);
    rw_cfg_free(&rw_line_schema, &p);
    if (rc < 0)
        rw_error_prefix("%s: ", path);
    return rc;
}

void rw_line_free(rw_line *L)
{
    if (!L)
        return;
    free(L->p.sections);
    free(L->p.speed.stations);
    free(L->p.speed.limits);
    free(L->p.zones);
    free(L->p.features);
    free(L->s0);
    free(L->k_end);
    free(L->h_end);
    free(L->k_beg);
    free(L->h_beg);
    free(L->v);
    free(L->t);
    free(L->stop);
    free(L);
}

/* ---- queries ----------------------------------------------------------------------- */

const rw_line_params *rw_line_get_params(const rw_line *L) { return &L->p; }
double rw_line_length(const rw_line *L) { return L->length; }
double rw_line_gauge(const rw_line *L) { return L->p.gauge; }
double rw_line_rail_inclination(const rw_line *L)
{
    return L->p.rail_inclination > 0 ? atan(1.0 / L->p.rail_inclination) : 0.0;
}

int rw_line_section_at(const rw_line *L, double s)
{
    size_t ns = L->p.nsections;
    if (s <= 0)
        return 0;
    if (s >= L->length)
        return (int)ns - 1;
    size_t lo = 0, hi = ns;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (L->s0[mid] <= s) lo = mid; else hi = mid;
    }
    return (int)lo;
}

static double section_frac(const rw_line *L, int i, double s)
{
    double u = (s - L->s0[i]) / L->p.sections[i].length;
    return u < 0 ? 0 : (u > 1 ? 1 : u);
}

double rw_line_curvature(const rw_line *L, double s)
{
    int i = rw_line_section_at(L, s);
    double u = section_frac(L, i, s);
    return L->k_beg[i] + u * (L->k_end[i] - L->k_beg[i]);
}

double rw_line_curvature_slope(const rw_line *L, double s)
{
    int i = rw_line_section_at(L, s);
    return (L->k_end[i] - L->k_beg[i]) / L->p.sections[i].length;
}

double rw_line_cant(const rw_line *L, double s)
{
    int i = rw_line_section_at(L, s);
    double u = section_frac(L, i, s);
    return L->h_beg[i] + u * (L->h_end[i] - L->h_beg[i]);
}

double rw_line_cant_angle(const rw_line *L, double s)
{
    double r = rw_line_cant(L, s) / L->p.contact_spacing;
    return asin(r > 1 ? 1 : (r < -1 ? -1 : r));
}

static void grid_at(const rw_line *L, double s, size_t *i, double *u)
{
    double x = s / L->dg;
    if (x <= 0) { *i = 0; *u = 0; return; }
    if (x >= (double)(L->ng - 1)) { *i = L->ng - 2; *u = 1; return; }
    *i = (size_t)x;
    *u = x - (double)*i;
}

double rw_line_speed(const rw_line *L, double s)
{
    size_t i;
    double u;
    grid_at(L, s, &i, &u);
    /* uniform acceleration inside a cell: v^2 linear */
    double a = L->v[i] * L->v[i], b = L->v[i + 1] * L->v[i + 1];
    return sqrt(a + u * (b - a));
}

double rw_line_acceleration(const rw_line *L, double s)
{
    size_t i;
    double u;
    grid_at(L, s, &i, &u);
    return (L->v[i + 1] * L->v[i + 1] - L->v[i] * L->v[i]) / (2 * L->dg);
}

rw_line_phase rw_line_phase_at(const rw_line *L, double s)
{
    double v = rw_line_speed(L, s), a = rw_line_acceleration(L, s);
    if (v < 1e-3)
        return RW_LINE_DWELL;
    if (a > 1e-6)
        return RW_LINE_TRACTION;
    if (a > -1e-6)
        return RW_LINE_CRUISE;
    if (-a <= L->p.speed.coasting_deceleration)
        return RW_LINE_COASTING;
    return RW_LINE_BRAKING;
}

const char *rw_line_phase_name(rw_line_phase p)
{
    static const char *const names[] = {"dwell", "traction", "cruise", "coasting", "braking"};
    return (unsigned)p < 5 ? names[p] : "?";
}

double rw_line_time_at(const rw_line *L, double s)
{
    size_t i;
    double u;
    grid_at(L, s, &i, &u);
    /* inside the cell: uniform acceleration from v[i] */
    double v0 = L->v[i], acc = (L->v[i + 1] * L->v[i + 1] - v0 * v0) / (2 * L->dg);
    double x = u * L->dg, dt;
    double vx = sqrt(fmax(v0 * v0 + 2 * acc * x, 0));
    if (v0 + vx < 0.1)
        dt = 2 * x / fmax(v0 + vx, 0.1);
    else
        dt = 2 * x / (v0 + vx);
    double full = L->t[i + 1] - L->t[i];
    return L->t[i] + (dt < full ? dt : full);
}

double rw_line_position_at_time(const rw_line *L, double t)
{
    if (t <= 0)
        return 0;
    if (t >= L->t[L->ng - 1])
        return L->length;
    size_t lo = 0, hi = L->ng - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (L->t[mid] <= t) lo = mid; else hi = mid;
    }
    /* invert the uniform-acceleration cell */
    double v0 = L->v[lo], acc = (L->v[hi] * L->v[hi] - v0 * v0) / (2 * L->dg);
    double tau = t - L->t[lo];
    double x;
    if (v0 + L->v[hi] < 0.1)
        x = tau * 0.05;
    else
        x = v0 * tau + 0.5 * acc * tau * tau;
    if (x < 0) x = 0;
    if (x > L->dg) x = L->dg;
    return (double)lo * L->dg + x;
}

double rw_line_running_time(const rw_line *L) { return L->t[L->ng - 1]; }
double rw_line_total_time(const rw_line *L) { return L->t[L->ng - 1] + L->dwell_total; }

double rw_line_friction(const rw_line *L, double s, rw_line_zone zone)
{
    const rw_line_section *q = &L->p.sections[rw_line_section_at(L, s)];
    double mu = zone == RW_LINE_FLANGE ? L->p.mu_flange : L->p.mu_tread;
    double ms = zone == RW_LINE_FLANGE ? q->mu_flange : q->mu_tread;
    if (ms > 0)
        mu = ms;
    for (size_t j = 0; j < L->p.nzones; j++) {
        const rw_line_zone_friction *z = &L->p.zones[j];
        if (s >= z->from && s < z->to) {
            double mz = zone == RW_LINE_FLANGE ? z->mu_flange : z->mu_tread;
            if (mz > 0)
                mu = mz;
        }
    }
    return mu;
}

rw_line_zone rw_line_zone_of_angle(const rw_line *L, double contact_angle)
{
    return fabs(contact_angle) > L->p.flange_angle ? RW_LINE_FLANGE : RW_LINE_TREAD;
}

const rw_line_feature *rw_line_feature_at(const rw_line *L, double s)
{
    for (size_t j = 0; j < L->p.nfeatures; j++) {
        const rw_line_feature *f = &L->p.features[j];
        if (s >= f->position && s < f->position + f->length)
            return f;
    }
    return NULL;
}

double rw_line_tip_cover(const rw_line *L, double a, double b, const rw_line_feature **out)
{
    *out = NULL;
    for (size_t j = 0; j < L->p.nfeatures; j++) {
        const rw_line_feature *f = &L->p.features[j];
        double lo = fmax(a, f->position), hi = fmin(b, f->position + f->length);
        if (f->flange_tip && hi > lo) {
            *out = f;
            return (hi - lo) / (b - a);
        }
    }
    return 0.0;
}

void rw_line_statistics(const rw_line *L, double out_share[3])
{
    out_share[0] = out_share[1] = out_share[2] = 0;
    for (size_t i = 0; i < L->p.nsections; i++)
        out_share[L->p.sections[i].type] += L->p.sections[i].length / L->length;
}
