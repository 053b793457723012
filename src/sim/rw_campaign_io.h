/* railwear — the files of every campaign step (steps/, rail_steps/, refdims.csv,
 * indices.csv) and the output helpers the campaign's other writers share
 * (rw_campaign_io.c). */
#ifndef RW_CAMPAIGN_IO_H
#define RW_CAMPAIGN_IO_H

#include <math.h>

#include "railwear/fsutil.h"
#include "rw_campaign_impl.h"

#define RW_CAMPAIGN_PATH 4096 /* room for a path in the output directory */

/* out_dir/rel into out (RW_CAMPAIGN_PATH characters). */
int rw_campaign_io_path(char *out, const rw_campaign *cp, const char *rel);
/* out_dir/rel opened under a temporary name (rw_atomic_open). */
int rw_campaign_io_open(rw_atomic_file *f, const rw_campaign *cp, const char *rel);
/* Rename a file of rw_campaign_io_open into place, or drop it after a write error. */
int rw_campaign_io_commit(rw_atomic_file *f);
/* Metres to millimetres, NaN (a dimension that does not apply) kept. */
static inline double rw_campaign_io_mm(double m) { return isfinite(m) ? m * 1e3 : NAN; }

/* The directories and the new profiles. */
int rw_campaign_io_write_initial(rw_campaign *cp);
/* The files of the step just run (rec), the rail step's when it ended one, and
 * refdims.csv / indices.csv of every step so far. */
int rw_campaign_io_write_step(rw_campaign *cp, const rw_step_record *rec);

#endif
