/* railwear — measured-like data from the model (synth.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "railwear/diagnose.h"
#include "railwear/error.h"
#include "railwear/synth.h"

int rw_synth_parse_effect(const char *text, const rw_effect **out_effect, double *out_value)
{
    *out_effect = NULL;
    *out_value = NAN;
    if (!text || strcmp(text, "none") == 0)
        return 0;
    const char *eq = strchr(text, '=');
    char name[96];
    size_t n = eq ? (size_t)(eq - text) : strlen(text);
    if (n >= sizeof name)
        return RW_ERROR(RW_EINPUT, "effect name too long: '%s'", text);
    memcpy(name, text, n);
    name[n] = '\0';
    const rw_effect *e = rw_effects_find(name);
    if (!e) {
        char list[1024] = "";
        for (size_t i = 0; i < rw_effects_count(); i++) {
            strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
            strncat(list, rw_effects_get(i)->name, sizeof list - strlen(list) - 1);
        }
        return RW_ERROR(RW_EINPUT, "unknown effect '%s' (known: %s)", name, list);
    }
    double v = 1.0;
    if (eq) {
        char *end = NULL;
        v = strtod(eq + 1, &end);
        if (end == eq + 1 || *end || !isfinite(v))
            return RW_ERROR(RW_EINPUT, "effect '%s': '%s' is not a number", name, eq + 1);
    } else if (e->kind == RW_EFFECT_CONTINUOUS) {
        return RW_ERROR(RW_EINPUT, "effect '%s' needs a value: %s=VALUE (%s in [%g, %g] %s)", name, name, e->param,
                        e->lo, e->hi, e->unit);
    }
    if (!(v >= e->lo && v <= e->hi))
        return RW_ERROR(RW_EINPUT, "effect '%s': %s = %g is outside its range [%g, %g] %s", name, e->param, v, e->lo,
                        e->hi, e->unit);
    *out_effect = e;
    *out_value = v;
    return 0;
}

int rw_synth_run(const rw_synth_options *o)
{
    rw_model_series s;
    rw_measured m;
    gsl_rng *rng = NULL;
    int rc = 0;
    memset(&s, 0, sizeof s);
    memset(&m, 0, sizeof m);
    if (!(o->noise >= 0))
        return RW_ERROR(RW_EINPUT, "noise must be >= 0 mm");
    /* the model runs as far as the last requested mileage (no extrapolation) */
    rw_model_spec spec = {.config_path = o->config_path, .overrides = o->overrides, .n_overrides = o->n_overrides,
                          .wheel = o->wheel, .rail_step = o->rail_step, .threads = o->threads,
                          .cache_dir = o->cache_dir,
                          .until_km = o->mileages && o->n_mileages ? o->mileages[o->n_mileages - 1] : 0,
                          .max_wheel_steps = o->max_wheel_steps > 0 ? o->max_wheel_steps : 40};
    RW_TRY(rw_diagnose_model_run(&s, &spec, &o->effects, o->work_dir));
    int qs[RW_DQ_COUNT];
    size_t nq = 0;
    if (o->quantities) {
        for (size_t i = 0; i < o->n_quantities && nq < RW_DQ_COUNT; i++)
            qs[nq++] = o->quantities[i];
    } else {
        for (int q = 0; q < RW_DQ_COUNT; q++) {
            int ok = 1;
            for (size_t i = 0; i < s.n; i++)
                ok &= isfinite(s.value[q][i]);
            if (ok)
                qs[nq++] = q;
        }
    }
    size_t n = o->mileages ? o->n_mileages : s.n;
    RW_TRY(rw_measured_alloc(&m, n, qs, nq));
    rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!rng) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    gsl_rng_set(rng, o->seed);
    for (size_t r = 0; r < n; r++) {
        double km = o->mileages ? o->mileages[r] : s.mileage_km[r];
        if (!(km >= 0) || (r > 0 && km < m.mileage_km[r - 1])) {
            rc = RW_ERROR(RW_EINPUT, "mileages must be >= 0 and increasing (got %g)", km);
            goto cleanup;
        }
        m.mileage_km[r] = km;
        for (size_t k = 0; k < nq; k++) {
            double v = rw_model_series_at(&s, qs[k], km);
            if (!isfinite(v)) {
                rc = RW_ERROR(RW_EINPUT, "the model gives no %s at %g km (it ran to %g km)",
                              rw_diagnose_quantity_name(qs[k]), km, s.mileage_km[s.n - 1]);
                goto cleanup;
            }
            if (o->noise > 0)
                v += gsl_ran_gaussian(rng, o->noise);
            m.value[qs[k]][r] = v;
        }
    }
    char comment[1024];
    char effects[512];
    size_t len = 0;
    snprintf(effects, sizeof effects, "none");
    for (size_t k = 0; k < o->effects.n && len < sizeof effects; k++)
        len += (size_t)snprintf(effects + len, sizeof effects - len, "%s%s = %.6g", k ? ", " : "",
                                o->effects.e[k]->name, o->effects.value[k]);
    snprintf(comment, sizeof comment,
             "synthetic measurements from railwear synth: case %s, effect %s, noise %.6g mm (Gaussian), "
             "seed %lu\n%s",
             o->config_path, effects, o->noise, o->seed,
             "columns: mileage_km then quantities in mm (docs/diagnose.md)");
    RW_TRY(rw_measured_write(o->out_path, &m, comment));
cleanup:
    gsl_rng_free(rng);
    rw_measured_free(&m);
    rw_model_series_free(&s);
    return rc;
}
