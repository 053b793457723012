/* railwear — the catalogue of candidate missing effects (effects.h, docs/diagnose.md). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "railwear/effects.h"
#include "railwear/error.h"
#include "railwear/irregularity.h"
#include "railwear/thermal.h"
#include "railwear/track.h"
#include "railwear/wearlaw.h"

enum {
    E_FRICTION = 0,
    E_LUBRICATION,
    E_FLANGE_TIP,
    E_TEMPERATURE,
    E_HARDNESS,
    E_TRACTION,
    E_RAIL_EVOLUTION,
    E_TRACK_FLEX,
    E_IRREGULARITY,
    E_TREAD_BRAKE,
    E_COUNT
};

static const rw_effect catalogue[E_COUNT] = {
    [E_FRICTION] = {
        .name = "friction_level", .title = "friction level on tread and flange (dry / wet / contaminated rails)",
        .kind = RW_EFFECT_CONTINUOUS, .param = "line.mu", .unit = "", .lo = 0.15, .hi = 0.6,
        .paths = "line.mu_tread, line.mu_flange (same value)",
        .zone = "tread and flange", .trend = "wear rate changes from the first step on (mileage scale)",
        .quantity = "max wear depth, Qr and Hb (flange thinning vs tread hollowing ratio)"},
    [E_LUBRICATION] = {
        .name = "flange_lubrication", .title = "flange lubrication (lower flange friction only)",
        .kind = RW_EFFECT_CONTINUOUS, .param = "line.mu_flange", .unit = "", .lo = 0.05, .hi = 0.4,
        .paths = "line.mu_flange",
        .zone = "flange and flange root", .trend = "flange wear slows; tread unchanged",
        .quantity = "flange-zone wear, Lbe / Sd (flange thickness), Qr"},
    [E_FLANGE_TIP] = {
        .name = "flange_tip_running", .title = "flange-tip running over crossings and switches (004 §5.1)",
        .kind = RW_EFFECT_CONTINUOUS, .param = "line.features[].length", .unit = "m", .lo = 0.5, .hi = 6.0,
        .paths = "line.features[i].flange_tip = true, line.features[i].length (every feature)",
        .zone = "flange tip", .trend = "flange height falls steadily with mileage",
        .quantity = "Hb / Sh (flange height), flange-tip wear, Qr",
        .reason = "the line has no crossings or switches (line.features)"},
    [E_TEMPERATURE] = {
        .name = "ambient_temperature", .title = "ambient-temperature wear law (000 §3, usfd_hr_temp f(T))",
        .kind = RW_EFFECT_CONTINUOUS, .param = "damage.ambient_temperature", .unit = "degC", .lo = -10, .hi = 45,
        .paths = "wheel.material.wear.law = rail.material.wear.law = usfd_hr_temp, damage.ambient_temperature",
        .zone = "tread and flange alike", .trend = "wear rate scaled uniformly (mileage scale)",
        .quantity = "max wear depth and every reference dimension in proportion"},
    [E_HARDNESS] = {
        .name = "hardness_ratio", .title = "hardness-ratio wear law (000 §3, usfd_hr_temp f(Hr))",
        .kind = RW_EFFECT_CONTINUOUS, .param = "damage.hardness_ratio", .unit = "", .lo = 0.85, .hi = 1.6,
        .paths = "wheel.material.wear.law = rail.material.wear.law = usfd_hr_temp, damage.hardness_ratio",
        .zone = "tread and flange alike", .trend = "wear rate scaled uniformly (mileage scale)",
        .quantity = "max wear depth and every reference dimension in proportion",
        /* the wheel form f(Hr) = a (1 - b exp(-c Hr)) of 000 eq. 4 is > 0 only above
           ln(b) / c = 0.77: the range starts where the wheel still wears */
        .reason = NULL},
    [E_TRACTION] = {
        .name = "traction_braking", .title = "traction and braking regime (acceleration and service braking)",
        .kind = RW_EFFECT_CONTINUOUS, .param = "line.speed.acceleration", .unit = "m/s^2", .lo = 0.4, .hi = 2.5,
        .paths = "line.speed.acceleration, line.speed.deceleration (scaled by the same factor)",
        .zone = "tread", .trend = "tread wear rate changes; speed through curves changes",
        .quantity = "tread wear, Qr, max wear depth",
        .reason = "the speed profile has no stations (line.speed.mode constant): no traction or braking"},
    [E_RAIL_EVOLUTION] = {
        .name = "rail_wear_evolution", .title = "rail profile evolution between rail steps (004 Fig. 8)",
        .kind = RW_EFFECT_SWITCH, .param = "campaign.update_rail", .unit = "", .lo = 1, .hi = 1,
        .paths = "campaign.update_rail = true",
        .zone = "where the worn rail moves the contact", .trend = "acts from the second rail step on",
        .quantity = "every quantity of the later rail steps",
        .reason = "the campaign has one rail step (campaign.rail_steps = 1): the rail update never acts"},
    [E_TRACK_FLEX] = {
        .name = "track_flexibility", .title = "track flexibility: vehicle on a finite-element track, railpad stiffness "
                                              "(002 §2.2, Table 3)",
        .kind = RW_EFFECT_CONTINUOUS, .param = "track.pad.k_vertical", .unit = "MN/m", .lo = 5, .hi = 150,
        .paths = "track.model = fe_ballasted, track.pad.k_vertical, track.pad.k_lateral (scaled by the same factor)",
        .zone = "tread and flange (where the dynamic wheel load moves the contact)",
        .trend = "wear rate changes from the first step on; softer pads: lower dynamic loads, slower and less "
                 "concentrated wear",
        .quantity = "max wear depth, tread and flange-root wear, Qr",
        .reason = "the case already runs on a flexible track (track.model is not rigid)"},
    [E_IRREGULARITY] = {
        .name = "track_irregularities", .title = "track irregularities: random rails of the German spectra, amplitude "
                                                 "scale (003 §4)",
        .kind = RW_EFFECT_CONTINUOUS, .param = "irregularity.scale", .unit = "", .lo = 0.25, .hi = 3.0,
        .paths = "<irregularity section>.type = psd, .spectrum = german_low, .scale (amplitude factor; german_high "
                 "is about 1.64)",
        .zone = "tread and flange alike", .trend = "wear rate raised from the first step on (003 §4: +20-30 %)",
        .quantity = "max wear depth and every reference dimension, tread wear first",
        .reason = "the case schema has no irregularity section yet (no case key feeds irregularity.h into the "
                  "campaign dynamics)"},
    [E_TREAD_BRAKE] = {
        .name = "tread_brake_heating", .title = "tread-brake heating: hot tread softens the steel, G(T) (001 §3.3-4.2)",
        .kind = RW_EFFECT_CONTINUOUS, .param = "thermal.initial", .unit = "degC", .lo = 30, .hi = 400,
        .paths = "thermal.enabled = true, thermal.initial (rim temperature the wheel brings into the run from the "
                 "braking before it)",
        .zone = "tread first (braked tread band), flange with it",
        .trend = "wear rate rises from the first step on above about 100 degC (E(T) of EN 1993-1-2), more where "
                 "the creepage is high",
        .quantity = "max wear depth, tread wear, Qr"},
};

size_t rw_effects_count(void)
{
    return E_COUNT;
}

const rw_effect *rw_effects_get(size_t i)
{
    return i < E_COUNT ? &catalogue[i] : NULL;
}

const rw_effect *rw_effects_find(const char *name)
{
    for (size_t i = 0; i < E_COUNT; i++)
        if (name && strcmp(catalogue[i].name, name) == 0)
            return &catalogue[i];
    return NULL;
}

static int index_of(const rw_effect *e)
{
    return (int)(e - catalogue);
}

static int hrtemp_law(const rw_case *c)
{
    return c->wheel.material.wear.law == RW_WEARLAW_USFD_HR_TEMP;
}

static double material_hr(const rw_case *c)
{
    if (c->damage.hardness_ratio > 0)
        return c->damage.hardness_ratio;
    if (c->wheel.material.hardness > 0 && c->rail.material.hardness > 0)
        return c->rail.material.hardness / c->wheel.material.hardness;
    return 1.0;
}

static int find_section(const rw_cfg_schema *s, const rw_cfg_schema *target, int depth, char *path, size_t n,
                        size_t base, size_t *out_offset)
{
    if (depth > 4)
        return 0;
    size_t len = strlen(path);
    for (size_t i = 0; i < s->nkeys; i++) {
        const rw_cfg_key *k = &s->keys[i];
        if (k->type != RW_CFG_SECTION || !k->sub)
            continue;
        snprintf(path + len, n - len, "%s%s", len ? "." : "", k->name);
        if (k->sub == target) {
            *out_offset = base + k->offset;
            return 1;
        }
        if (find_section(k->sub, target, depth + 1, path, n, base + k->offset, out_offset))
            return 1;
        path[len] = '\0';
    }
    return 0;
}

int rw_effects_schema_section(const rw_cfg_schema *root, const rw_cfg_schema *target, char *path, size_t n,
                              size_t *out_offset)
{
    size_t off = 0;
    if (!path || n == 0)
        return 0;
    path[0] = '\0';
    int found = root && target && find_section(root, target, 0, path, n, 0, &off);
    if (!found)
        path[0] = '\0';
    if (out_offset)
        *out_offset = found ? off : 0;
    return found;
}

/* The irregularity section of a case: its path (e.g. "irregularity") and its
 * parameters in c, or NULL when the case schema has none. */
static const rw_irregularity_params *case_irregularity(const rw_case *c, char *path, size_t n)
{
    size_t off = 0;
    if (!rw_effects_schema_section(&rw_case_schema, &rw_irregularity_schema, path, n, &off))
        return NULL;
    return (const rw_irregularity_params *)(const void *)((const char *)c + off);
}

double rw_effect_base_value(const rw_effect *e, const rw_case *c)
{
    switch (index_of(e)) {
    case E_FRICTION: return c->line.mu_tread;
    case E_LUBRICATION: return c->line.mu_flange;
    case E_FLANGE_TIP: {
        for (size_t i = 0; i < c->line.nfeatures; i++)
            if (c->line.features[i].flange_tip)
                return c->line.features[i].length;
        return 0.0;
    }
    case E_TEMPERATURE: return c->damage.ambient_temperature;
    case E_HARDNESS: return material_hr(c);
    case E_TRACTION: return c->line.speed.acceleration;
    case E_RAIL_EVOLUTION: return c->campaign.update_rail ? 1.0 : 0.0;
    case E_TRACK_FLEX: /* MN/m, as the parameter; a rigid track is an infinitely stiff one */
        return c->track.model == RW_TRACK_RIGID ? INFINITY : c->track.pad.k_vert / 1e6;
    case E_IRREGULARITY: {
        char path[128];
        const rw_irregularity_params *ip = case_irregularity(c, path, sizeof path);
        return ip && ip->type != RW_IRR_NONE ? ip->scale : 0.0;
    }
    case E_TREAD_BRAKE: return c->thermal.initial;
    default: return NAN;
    }
}

static void say(char *why, size_t n, const char *s)
{
    if (why && n)
        snprintf(why, n, "%s", s);
}

int rw_effect_state(const rw_effect *e, const rw_case *c, char *why, size_t why_size)
{
    say(why, why_size, "");
    switch (index_of(e)) {
    case E_FRICTION:
        return 0; /* the level itself is always open to the fit */
    case E_LUBRICATION:
        if (c->line.mu_flange < c->line.mu_tread) {
            say(why, why_size, "the flange friction is already below the tread friction");
            return 1;
        }
        return 0;
    case E_FLANGE_TIP:
        if (c->line.nfeatures == 0) {
            say(why, why_size, e->reason);
            return -1;
        }
        for (size_t i = 0; i < c->line.nfeatures; i++)
            if (c->line.features[i].flange_tip) {
                say(why, why_size, "flange-tip running is already on at some features");
                return 1;
            }
        return 0;
    case E_TEMPERATURE:
    case E_HARDNESS:
        if (hrtemp_law(c)) {
            say(why, why_size, "the wheel already wears by the usfd_hr_temp law");
            return 1;
        }
        return 0;
    case E_TRACTION:
        if (c->line.speed.mode != RW_LINE_SPEED_STATIONS) {
            say(why, why_size, e->reason);
            return -1;
        }
        return 0;
    case E_RAIL_EVOLUTION:
        if (c->campaign.update_rail) {
            say(why, why_size, "the rails already evolve (campaign.update_rail)");
            return 1;
        }
        if (c->campaign.rail_steps < 2) {
            say(why, why_size, e->reason);
            return -1;
        }
        return 0;
    case E_TRACK_FLEX:
        if (c->track.model != RW_TRACK_RIGID) {
            char msg[160];
            snprintf(msg, sizeof msg, "the case already runs on a flexible track (track.model = %s)",
                     rw_track_model_names[c->track.model]);
            say(why, why_size, msg);
            return 1;
        }
        return 0;
    case E_IRREGULARITY: {
        char path[128];
        const rw_irregularity_params *ip = case_irregularity(c, path, sizeof path);
        if (!ip) {
            say(why, why_size, e->reason);
            return -1;
        }
        if (ip->type != RW_IRR_NONE) {
            char msg[200];
            snprintf(msg, sizeof msg, "the rails already have irregularities (%s.type = %s)", path,
                     rw_irregularity_type_names[ip->type]);
            say(why, why_size, msg);
            return 1;
        }
        return 0;
    }
    case E_TREAD_BRAKE:
        if (c->thermal.enabled) {
            say(why, why_size, "the tread temperature model is already on (thermal.enabled)");
            return 1;
        }
        return 0;
    default:
        return -1;
    }
}

static int add(rw_effect_overrides *o, const char *path, const char *fmt, double v)
{
    if (o->n >= RW_EFFECT_MAX_OVERRIDES)
        return RW_ERROR(RW_EINPUT, "too many overrides for one effect (at most %d)", RW_EFFECT_MAX_OVERRIDES);
    snprintf(o->path[o->n], sizeof o->path[0], "%s", path);
    snprintf(o->value[o->n], sizeof o->value[0], fmt, v);
    o->n++;
    return 0;
}

static int add_str(rw_effect_overrides *o, const char *path, const char *value)
{
    if (o->n >= RW_EFFECT_MAX_OVERRIDES)
        return RW_ERROR(RW_EINPUT, "too many overrides for one effect (at most %d)", RW_EFFECT_MAX_OVERRIDES);
    snprintf(o->path[o->n], sizeof o->path[0], "%s", path);
    snprintf(o->value[o->n], sizeof o->value[0], "%s", value);
    o->n++;
    return 0;
}

static int hrtemp_overrides(rw_effect_overrides *o)
{
    RW_CHECK(add_str(o, "wheel.material.wear.law", "usfd_hr_temp"));
    RW_CHECK(add_str(o, "wheel.material.wear.hr_temp.form", "wheel"));
    RW_CHECK(add_str(o, "rail.material.wear.law", "usfd_hr_temp"));
    RW_CHECK(add_str(o, "rail.material.wear.hr_temp.form", "rail"));
    return 0;
}

int rw_effect_overrides_for(rw_effect_overrides *out, const rw_effect *e, const rw_case *c, double value)
{
    if (!e)
        return RW_ERROR(RW_EINPUT, "no effect given");
    if (!(value >= e->lo - 1e-12 && value <= e->hi + 1e-12))
        return RW_ERROR(RW_EINPUT, "effect '%s': %s = %g is outside its range [%g, %g]", e->name, e->param, value,
                        e->lo, e->hi);
    char path[96];
    switch (index_of(e)) {
    case E_FRICTION:
        RW_CHECK(add(out, "line.mu_tread", "%.6g", value));
        RW_CHECK(add(out, "line.mu_flange", "%.6g", value));
        return 0;
    case E_LUBRICATION:
        return add(out, "line.mu_flange", "%.6g", value);
    case E_FLANGE_TIP:
        if (c->line.nfeatures == 0)
            return RW_ERROR(RW_EINPUT, "effect '%s': %s", e->name, e->reason);
        for (size_t i = 0; i < c->line.nfeatures; i++) {
            snprintf(path, sizeof path, "line.features[%zu].flange_tip", i);
            RW_CHECK(add_str(out, path, "true"));
            snprintf(path, sizeof path, "line.features[%zu].length", i);
            RW_CHECK(add(out, path, "%.6g", value));
        }
        return 0;
    case E_TEMPERATURE:
        RW_CHECK(hrtemp_overrides(out));
        return add(out, "damage.ambient_temperature", "%.6g", value);
    case E_HARDNESS:
        RW_CHECK(hrtemp_overrides(out));
        return add(out, "damage.hardness_ratio", "%.6g", value);
    case E_TRACTION: {
        double a0 = c->line.speed.acceleration;
        double f = a0 > 0 ? value / a0 : 1.0;
        RW_CHECK(add(out, "line.speed.acceleration", "%.6g", value));
        return add(out, "line.speed.deceleration", "%.6g", c->line.speed.deceleration * f);
    }
    case E_RAIL_EVOLUTION:
        return add_str(out, "campaign.update_rail", "true");
    case E_TRACK_FLEX: {
        /* the ballasted FE track of the case's track section (its defaults: Zhai); the
           lateral pad stiffness follows the vertical one, as 002 Table 3 pairs them */
        double kv0 = c->track.pad.k_vert, f = kv0 > 0 ? value * 1e6 / kv0 : 1.0;
        if (c->track.model == RW_TRACK_RIGID)
            RW_CHECK(add_str(out, "track.model", "fe_ballasted"));
        RW_CHECK(add(out, "track.pad.k_vertical", "%.6g", value));
        return add(out, "track.pad.k_lateral", "%.6g", c->track.pad.k_lat * f / 1e6);
    }
    case E_IRREGULARITY: {
        char sec[64];
        if (!case_irregularity(c, sec, sizeof sec))
            return RW_ERROR(RW_EINPUT, "effect '%s': %s", e->name, e->reason);
        snprintf(path, sizeof path, "%s.type", sec);
        RW_CHECK(add_str(out, path, "psd"));
        snprintf(path, sizeof path, "%s.spectrum", sec);
        RW_CHECK(add_str(out, path, "german_low"));
        snprintf(path, sizeof path, "%s.scale", sec);
        return add(out, path, "%.6g", value);
    }
    case E_TREAD_BRAKE:
        /* block heat of the braking phases and rolling-contact heat on a rim that starts
           the run at `value` (001 §3.3); softening through E(T), G(T) (001 §4.2) */
        RW_CHECK(add_str(out, "thermal.enabled", "true"));
        return add(out, "thermal.initial", "%.6g", value);
    default:
        return RW_ERROR(RW_EINTERNAL, "effect '%s' has no overrides", e->name);
    }
}
