/* railwear — report.md of a campaign (rw_campaign_report.c). */
#ifndef RW_CAMPAIGN_REPORT_H
#define RW_CAMPAIGN_REPORT_H

#include "rw_campaign_impl.h"
#include "rw_campaign_results.h"

/* Write out_dir/report.md from the step records and `res`. */
int rw_campaign_report_write(rw_campaign *cp, const rw_campaign_results *res);

#endif
