/* railwear — the campaign's checkpoint (rw_checkpoint.c). */
#ifndef RW_CHECKPOINT_H
#define RW_CHECKPOINT_H

#include "rw_campaign_impl.h"

/* Write out_dir/checkpoint/state.txt: the step records, the accumulators and the exact
 * knots of every profile; the run continues at rail step next_rail, wheel step
 * next_wheel (from 0). */
int rw_checkpoint_save(rw_campaign *cp, int next_rail, int next_wheel);
/* Read it back into cp and the step to continue at; no checkpoint: from the start
 * (0, 0).  A checkpoint of another format or configuration is refused (RW_EINPUT). */
int rw_checkpoint_load(rw_campaign *cp, int *next_rail, int *next_wheel);

#endif
