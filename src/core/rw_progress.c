/* railwear — progress on stderr (see include/railwear/progress.h). */
#include "railwear/progress.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "railwear/log.h"

#define RW_TTY_PERIOD 0.1   /* s between redraws on a terminal */
#define RW_PLAIN_PERIOD 5.0 /* s between lines in batch logs */

static int rw_quiet;
static volatile int rw_bar_visible; /* a tty bar is on the current line */

void rw_progress_clear_line(void)
{
    if (rw_bar_visible) {
        fputs("\r\033[K", stderr);
        rw_bar_visible = 0;
    }
}

void rw_progress_set_quiet(int quiet) { rw_quiet = quiet; }

double rw_progress_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int silent(void) { return rw_quiet || !rw_log_enabled(RW_LOG_INFO); }

/* "1h02m", "3m05s", "12s" */
static void fmt_duration(char *buf, size_t n, double s)
{
    if (!isfinite(s) || s < 0) {
        snprintf(buf, n, "--");
        return;
    }
    long t = (long)(s + 0.5);
    if (t >= 3600)
        snprintf(buf, n, "%ldh%02ldm", t / 3600, (t / 60) % 60);
    else if (t >= 60)
        snprintf(buf, n, "%ldm%02lds", t / 60, t % 60);
    else
        snprintf(buf, n, "%lds", t);
}

static void render(const rw_progress *p, double now, int final)
{
    double el = now - p->t_start;
    double rate = el > 0 ? p->done / el : 0;
    char eta[32], elapsed[32];
    fmt_duration(elapsed, sizeof elapsed, el);
    if (p->total > 0 && isfinite(p->eta_s))
        fmt_duration(eta, sizeof eta, fmax(p->eta_s - (now - p->eta_t), 0.0));
    else if (p->total > 0 && rate > 0)
        fmt_duration(eta, sizeof eta, (p->total - p->done) / rate);
    else
        snprintf(eta, sizeof eta, "--");
    const char *unit = p->unit ? p->unit : "items";
    double frac = p->total > 0 ? p->done / p->total : 0;
    if (frac < 0)
        frac = 0;
    if (frac > 1)
        frac = 1;
    if (p->tty) {
        char bar[31];
        int w = 30, fill = (int)(frac * w + 0.5);
        for (int i = 0; i < w; i++)
            bar[i] = i < fill ? '#' : '.';
        bar[w] = '\0';
        if (p->total > 0)
            fprintf(stderr, "\r%-20.20s [%s] %5.1f%%  %.3g %s/s  %s %s\033[K", p->label, bar, 100 * frac,
                    rate, unit, final ? "took" : "ETA", final ? elapsed : eta);
        else
            fprintf(stderr, "\r%-20.20s %.6g %s  %.3g %s/s  %s\033[K", p->label, p->done, unit, rate, unit,
                    elapsed);
        rw_bar_visible = !final;
        if (final)
            fputc('\n', stderr);
    } else if (p->total > 0) {
        fprintf(stderr, "%s: %.1f%% (%.6g of %.6g %s), %.3g %s/s, %s %s\n", p->label, 100 * frac, p->done,
                p->total, unit, rate, unit, final ? "took" : "ETA", final ? elapsed : eta);
    } else {
        fprintf(stderr, "%s: %.6g %s, %.3g %s/s, %s elapsed\n", p->label, p->done, unit, rate, unit, elapsed);
    }
    fflush(stderr);
}

void rw_progress_begin_unit(rw_progress *p, const char *label, double total, const char *unit)
{
    memset(p, 0, sizeof *p);
    snprintf(p->label, sizeof p->label, "%s", label ? label : "");
    p->total = total > 0 && isfinite(total) ? total : 0;
    p->unit = unit;
    p->t_start = p->t_last = rw_progress_now();
    p->eta_s = NAN;
    p->tty = isatty(STDERR_FILENO);
    p->active = 1;
    if (p->tty)
        rw_log_set_line_hook(rw_progress_clear_line);
}

void rw_progress_begin(rw_progress *p, const char *label, double total)
{
    rw_progress_begin_unit(p, label, total, NULL);
}

void rw_progress_update(rw_progress *p, double done)
{
    if (!p->active)
        return;
    p->done = done;
    if (silent())
        return;
    double now = rw_progress_now();
    double period = p->tty ? RW_TTY_PERIOD : RW_PLAIN_PERIOD;
    if (now - p->t_last < period)
        return;
    p->t_last = now;
    render(p, now, 0);
    p->drawn = 1;
}

void rw_progress_set_eta(rw_progress *p, double remaining_s)
{
    p->eta_s = remaining_s;
    p->eta_t = rw_progress_now();
}

void rw_progress_end(rw_progress *p)
{
    if (!p->active)
        return;
    p->active = 0;
    if (silent())
        return;
    /* Short jobs that never drew stay silent in batch logs. */
    if (!p->tty && !p->drawn)
        return;
    render(p, rw_progress_now(), 1);
}
