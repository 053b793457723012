/* railwear — the results of a campaign read back for its summary, report and figures
 * (see rw_campaign_results.h). */
#include "rw_campaign_results.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/fsutil.h"
#include "rw_campaign_io.h"

/* The values of a step's rcf_indices.csv (rw_campaign_io.c writes it) into
 * out[nwheels + 2]: the rows fi_surf_max, p0_sigma_y_max and region,surface, by the
 * names of the columns.  NaN where the file or a value is missing: rcf off, or an
 * output directory from before these files. */
static int rcf_load_step(const rw_campaign *cp, const rw_step_record *rec, rw_campaign_rcf_values *out)
{
    int ncol = cp->nwheels + 2;
    for (int k = 0; k < ncol; k++)
        out[k] = (rw_campaign_rcf_values){NAN, NAN, NAN};
    char rel[128], path[RW_CAMPAIGN_PATH];
    snprintf(rel, sizeof rel, "steps/r%02d_w%02d/rcf_indices.csv", rec->rail_step, rec->wheel_step);
    RW_CHECK(rw_campaign_io_path(path, cp, rel));
    if (!rw_path_exists(path))
        return 0;
    rw_csv_table t;
    /* labels (quantity, bin) and the open bin edges (-inf, inf) as text */
    RW_CHECK(rw_csv_read_flags(path, 4, RW_CSV_TEXT | RW_CSV_EMPTY_NAN, &t));
    for (int k = 0; k < ncol; k++) {
        char nm[32];
        if (k < cp->nwheels)
            rw_vehicle_wheel_name(nm, sizeof nm, k);
        else
            snprintf(nm, sizeof nm, "rail_%s", k == cp->nwheels ? "left" : "right");
        long c = rw_csv_column(&t, nm);
        if (c < 4)
            continue;
        for (size_t i = 0; i < t.nrows; i++) {
            const char *q = rw_csv_text(&t, i, 0), *bin = rw_csv_text(&t, i, 1);
            double v = rw_csv_at(&t, i, (size_t)c);
            if (!q)
                continue;
            if (strcmp(q, "fi_surf_max") == 0)
                out[k].fi_max = v;
            else if (strcmp(q, "p0_sigma_y_max") == 0)
                out[k].r_max = v;
            else if (strcmp(q, "region") == 0 && bin && strcmp(bin, "surface") == 0)
                out[k].surface_share = v;
        }
    }
    rw_csv_free(&t);
    return 0;
}

/* rw_campaign_rcf_values of every step: nsteps x (nwheels + 2), or NULL when rcf is off. */
static int rcf_load(const rw_campaign *cp, rw_campaign_rcf_values **out)
{
    *out = NULL;
    if (!cp->c->damage.rcf || cp->nsteps == 0)
        return 0;
    size_t ncol = (size_t)cp->nwheels + 2;
    rw_campaign_rcf_values *v = calloc(cp->nsteps * ncol, sizeof *v);
    if (!v)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    for (size_t k = 0; k < cp->nsteps; k++) {
        int rc = rcf_load_step(cp, &cp->steps[k], v + k * ncol);
        if (rc < 0) {
            free(v);
            return rc;
        }
    }
    *out = v;
    return 0;
}

int rw_campaign_results_load(rw_campaign_results *out, const rw_campaign *cp)
{
    static const char *const need[] = {"Hb_mm", "Lbe_mm", "Qr_mm", NULL};
    static const rw_csv_series s = {.key = "mileage_km", .need = need, .hint = "mileage_km, Hb_mm, Lbe_mm, Qr_mm"};
    memset(out, 0, sizeof *out);
    if (cp->c->measured && cp->c->measured[0]) {
        int rc = rw_csv_read_series(cp->c->measured, &s, &out->measured, out->measured_col);
        if (rc < 0) {
            rw_error_prefix("measured data: ");
            return rc;
        }
        out->have_measured = 1;
    }
    return rcf_load(cp, &out->rcf);
}

void rw_campaign_results_free(rw_campaign_results *r)
{
    if (r->have_measured)
        rw_csv_free(&r->measured);
    free(r->rcf);
    memset(r, 0, sizeof *r);
}

/* Linear interpolation of the reported wheel's dimension k (0 Hb, 1 Lbe, 2 Qr) of rail
 * step 1 at mileage km; the new wheel is at 0 km. */
double rw_campaign_results_simulated_at(const rw_campaign *cp, int k, double km)
{
    double x0 = 0, y0;
    const rw_refdims *d0 = &cp->refdims_new;
    y0 = k == 0 ? d0->Hb : k == 1 ? d0->Lbe : d0->Qr;
    for (size_t i = 0; i < cp->nsteps; i++) {
        const rw_step_record *r = &cp->steps[i];
        if (r->rail_step != 1)
            break;
        const rw_refdims *d = &r->wheels[cp->report_wheel].dims;
        double y1 = k == 0 ? d->Hb : k == 1 ? d->Lbe : d->Qr;
        double x1 = r->mileage_km;
        if (km <= x1)
            return (x1 > x0) ? y0 + (y1 - y0) * (km - x0) / (x1 - x0) : y1;
        x0 = x1;
        y0 = y1;
    }
    return NAN; /* beyond the simulated mileage */
}

/* Re-profiling forecast of the reported wheel over the first rail step (new wheel at 0 km). */
int rw_campaign_results_forecast(const rw_campaign *cp, rw_forecast_result *out)
{
    enum { NQ = 7 };
    static const char *const names[NQ] = {"Sh", "Sd", "qR", "Hb", "Lbe", "Qr", "crack"};
    size_t n = 1;
    while (n - 1 < cp->nsteps && cp->steps[n - 1].rail_step == 1)
        n++;
    double *km = calloc(n, sizeof(double)), *val = calloc(NQ * n, sizeof(double));
    if (!km || !val) {
        free(km);
        free(val);
        return RW_ERROR(RW_ENOMEM, "out of memory");
    }
    for (size_t k = 0; k < n; k++) {
        const rw_refdims *d = k == 0 ? &cp->refdims_new : &cp->steps[k - 1].wheels[cp->report_wheel].dims;
        km[k] = k == 0 ? 0.0 : cp->steps[k - 1].mileage_km;
        const double v[NQ] = {d->Sh, d->Sd, d->qR, d->Hb, d->Lbe, d->Qr,
                              k == 0 ? 0.0 : cp->steps[k - 1].wheels[cp->report_wheel].max_crack_mm * 1e-3};
        for (int q = 0; q < NQ; q++)
            val[(size_t)q * n + k] = v[q];
    }
    rw_forecast_series se[NQ];
    for (int q = 0; q < NQ; q++)
        se[q] = (rw_forecast_series){names[q], km, val + (size_t)q * n, n};
    int rc = rw_forecast_evaluate(out, &cp->c->forecast, se, NQ);
    free(km);
    free(val);
    return rc;
}
