/* railwear — the standard figures of a campaign (rw_campaign_plots.c). */
#ifndef RW_CAMPAIGN_PLOTS_H
#define RW_CAMPAIGN_PLOTS_H

#include "rw_campaign_impl.h"
#include "rw_campaign_results.h"

/* The figures into out_dir/plots/, drawn from the files the run wrote and `res`
 * (the measurements). */
int rw_campaign_plots_write(rw_campaign *cp, const rw_campaign_results *res);

#endif
