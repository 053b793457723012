/* railwear — the catalogue of candidate missing effects (railwear diagnose).
 *
 * Each entry is a feature the model already has, reached through configuration
 * overrides (the same key paths as --set): a switch, one parameter with a range
 * that the search fits, and the signature the effect leaves on the measured
 * quantities (zone of the wheel profile, trend over mileage, quantity).
 * docs/diagnose.md. */
#ifndef RAILWEAR_EFFECTS_H
#define RAILWEAR_EFFECTS_H

#include <stddef.h>

#include "railwear/case.h"

typedef enum {
    RW_EFFECT_CONTINUOUS = 0,  /* one parameter fitted over [lo, hi] */
    RW_EFFECT_SWITCH = 1       /* on/off only (value 1 = on) */
} rw_effect_kind;

typedef struct rw_effect {
    const char *name;        /* catalogue name, e.g. "flange_lubrication" */
    const char *title;       /* one line for reports */
    rw_effect_kind kind;
    const char *param;       /* fitted parameter, e.g. "line.mu_flange" */
    const char *unit;        /* of the parameter ("" dimensionless) */
    double lo, hi;           /* range of the parameter */
    const char *paths;       /* the override paths the effect sets (documentation) */
    const char *zone;        /* signature: zone of the wheel profile */
    const char *trend;       /* signature: trend over mileage */
    const char *quantity;    /* signature: quantities that move */
    const char *reason;      /* when it is not applicable (rw_effect_state) */
} rw_effect;

#define RW_EFFECT_MAX_OVERRIDES 64

/* Overrides of one effect at one value, with their own storage. */
typedef struct rw_effect_overrides {
    size_t n;
    char path[RW_EFFECT_MAX_OVERRIDES][96];
    char value[RW_EFFECT_MAX_OVERRIDES][48];
} rw_effect_overrides;

size_t rw_effects_count(void);
const rw_effect *rw_effects_get(size_t i);
/* By name, or NULL. */
const rw_effect *rw_effects_find(const char *name);

/* Value of the parameter in the configuration `c` (base value of the search). */
double rw_effect_base_value(const rw_effect *e, const rw_case *c);
/* 1 when the effect is already switched on in `c` (then it is not a candidate),
 * 0 when it is absent, -1 when it cannot act on this case (e.g. flange-tip running
 * on a line without crossings); `why` (may be NULL) receives a short reason. */
int rw_effect_state(const rw_effect *e, const rw_case *c, char *why, size_t why_size);
/* The overrides that switch the effect on with parameter `value` in case `c`
 * (appended to out).  RW_EINPUT when the value is outside [lo, hi] or the effect
 * cannot act on `c`. */
int rw_effect_overrides_for(rw_effect_overrides *out, const rw_effect *e, const rw_case *c, double value);

/* Where the schema `root` mounts a section of schema `target` (depth first, nested
 * sections only, not lists): 1 with its dotted key path ("thermal", "track.pad") in
 * path[n] and its byte offset in the root struct, 0 when it has none (path "").
 * The irregularity entry finds its keys in rw_case_schema this way, so that it acts
 * as soon as the case carries a section of rw_irregularity_schema. */
int rw_effects_schema_section(const rw_cfg_schema *root, const rw_cfg_schema *target, char *path, size_t n,
                              size_t *out_offset);

#endif
