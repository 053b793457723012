/* railwear — progress report on stderr.
 *
 * On a terminal: one bar redrawn in place (label, percent, rate, ETA), at most
 * ~10 times a second.  Otherwise (batch logs): one plain line every ~5 s and one
 * at the end.  Nothing in quiet mode (rw_progress_set_quiet or log level below
 * info).  Update from one thread only (e.g. the master of an OpenMP loop). */
#ifndef RAILWEAR_PROGRESS_H
#define RAILWEAR_PROGRESS_H

#include <stddef.h>

typedef struct rw_progress {
    char label[64];
    double total;      /* units of work (0: unknown, no percent or ETA) */
    double done;
    const char *unit;  /* for the rate, e.g. "km" (default "items") */
    double t_start, t_last; /* monotonic seconds */
    int tty;           /* stderr is a terminal */
    int active;        /* begun and not ended */
    int drawn;         /* a bar is on screen (tty mode) */
    double eta_s, eta_t; /* the caller's remaining time (NAN: from the rate) and when given */
} rw_progress;

/* Process-wide quiet switch (--quiet). */
void rw_progress_set_quiet(int quiet);

void rw_progress_begin(rw_progress *p, const char *label, double total);
/* Same, with a unit for the rate line ("km", "steps"). */
void rw_progress_begin_unit(rw_progress *p, const char *label, double total, const char *unit);
void rw_progress_update(rw_progress *p, double done);
/* The remaining time, in seconds, as the caller estimates it (e.g. from what the
 * finished parts cost, railwear/eta.h): shown as the ETA, counted down until the
 * next call, instead of (total - done) / rate.  NAN goes back to the rate. */
void rw_progress_set_eta(rw_progress *p, double remaining_s);
void rw_progress_end(rw_progress *p);

/* Erase a bar drawn on the terminal so that a log line starts on a clean line
 * (a bar on a terminal makes it rw_log's line hook; redrawn at the next update). */
void rw_progress_clear_line(void);

/* Monotonic clock in seconds. */
double rw_progress_now(void);

#endif
