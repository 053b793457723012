/* railwear — a spool of contact states: a sink that keeps the states it is given,
 * in order, a bounded block in memory and the rest in an unlinked temporary file,
 * and hands them to another sink later.
 *
 * The run cut into segments (dynamics.segments) integrates its segments in
 * parallel, but the damage sinks must see the states in line order (the tread
 * temperature is a path, the sums are taken in one order so that the thread count
 * does not change a bit).  Each segment spools its states; afterwards they are
 * drained into the sinks segment by segment.  Memory stays one block per segment
 * whatever the line length (ARCHITECTURE: states are streamed, never stored
 * whole); the file lives in $TMPDIR (else /tmp), is unlinked as soon as it is
 * created and so disappears with the process, however it ends. */
#ifndef RAILWEAR_SPOOL_H
#define RAILWEAR_SPOOL_H

#include <stddef.h>

#include "railwear/contact_state.h"

typedef struct rw_state_spool rw_state_spool;

/* States held in memory before the spool starts writing to its file. */
#define RW_SPOOL_BLOCK_STATES 16384

/* A new, empty spool holding up to `block_states` (>= 1) states in memory; its
 * file, if it needs one, goes into `dir` (NULL: $TMPDIR, else /tmp). */
int rw_state_spool_new(rw_state_spool **out, size_t block_states, const char *dir);
void rw_state_spool_free(rw_state_spool *sp);

/* Sink interface: append one state (ctx is the spool).  RW_EIO when the file
 * cannot be created or written (the message names the directory). */
int rw_state_spool_push(void *ctx, const rw_contact_state *st);
rw_contact_sink rw_state_spool_sink(rw_state_spool *sp);

/* Push every held state into `to`, oldest first, and leave the spool empty (its
 * file truncated, ready for another pass).  Stops at the first error of `to`. */
int rw_state_spool_drain(rw_state_spool *sp, const rw_contact_sink *to);

/* States held (in memory and in the file) and of those, in the file. */
size_t rw_state_spool_count(const rw_state_spool *sp);
size_t rw_state_spool_on_disk(const rw_state_spool *sp);

#endif
