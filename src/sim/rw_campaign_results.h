/* railwear — what summary.json, report.md and the figures of a campaign take from the
 * run besides its step records (rw_campaign_results.c): the case's measured file, the
 * RCF indices of every step read back from its rcf_indices.csv (so that a resumed run
 * reports every step as the uninterrupted one), the reported wheel's dimensions at a
 * mileage and its re-profiling forecast. */
#ifndef RW_CAMPAIGN_RESULTS_H
#define RW_CAMPAIGN_RESULTS_H

#include "railwear/csv.h"
#include "railwear/indices.h"
#include "rw_campaign_impl.h"

/* RCF values of one step and column (a wheel, or rail_left / rail_right). */
typedef struct rw_campaign_rcf_values {
    double surface_share, fi_max, r_max;
} rw_campaign_rcf_values;

typedef struct rw_campaign_results {
    int have_measured;             /* the case names a measured file */
    rw_csv_table measured;         /* its rows */
    size_t measured_col[4];        /* columns mileage_km, Hb_mm, Lbe_mm, Qr_mm */
    rw_campaign_rcf_values *rcf;   /* nsteps x (nwheels + 2), or NULL when rcf is off */
} rw_campaign_results;

/* Read the measured file (errors name file and line) and the RCF indices of every
 * step; *out is freeable (rw_campaign_results_free) whatever the return. */
int rw_campaign_results_load(rw_campaign_results *out, const rw_campaign *cp);
void rw_campaign_results_free(rw_campaign_results *r);

/* The reported wheel's dimension k (0 Hb, 1 Lbe, 2 Qr) over rail step 1, linear between
 * the steps, at mileage km (the new wheel at 0 km), m; NaN beyond the last step. */
double rw_campaign_results_simulated_at(const rw_campaign *cp, int k, double km);

/* Re-profiling forecast of the reported wheel over the first rail step. */
int rw_campaign_results_forecast(const rw_campaign *cp, rw_forecast_result *out);

#endif
