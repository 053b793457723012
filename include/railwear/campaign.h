/* railwear — the main job: a whole wear + RCF campaign (rail steps x wheel steps). */
#ifndef RAILWEAR_CAMPAIGN_H
#define RAILWEAR_CAMPAIGN_H

#include "railwear/case.h"

/* How a campaign runs, apart from its case. */
typedef struct rw_campaign_options {
    int resume; /* continue after the last checkpointed step of out_dir (none: from the start) */
} rw_campaign_options;

#define RW_CAMPAIGN_OPTIONS_INIT {.resume = 0}

/* Run the campaign of `c` writing into `out_dir` (created; files written atomically).
 * opt: NULL for the defaults (RW_CAMPAIGN_OPTIONS_INIT).
 * Returns 0 or a negative RW_E* code (RW_EINTERRUPT after a clean checkpoint). */
int rw_campaign_run(const rw_case *c, const rw_campaign_options *opt, const char *out_dir);

#endif
