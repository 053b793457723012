/* railwear — summary.json of a campaign (rw_campaign_summary.c). */
#ifndef RW_CAMPAIGN_SUMMARY_H
#define RW_CAMPAIGN_SUMMARY_H

#include "rw_campaign_impl.h"
#include "rw_campaign_results.h"

/* Write out_dir/summary.json from the step records and `res`. */
int rw_campaign_summary_write(rw_campaign *cp, const rw_campaign_results *res);

#endif
