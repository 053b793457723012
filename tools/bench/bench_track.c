/* Flexible track cost: DOFs, nonzeros, factorisation and per-step solve times, steps
 * per second and real-time factor for one vehicle (4 axles, 8 wheel–rail contacts,
 * axles at 0, 2.5, 17.5, 20 m as on a CRH2 car) running at 300 km/h with dt = 0.1 ms,
 * for the track models and a few window sizes.  Each case runs for at least
 * `min_time` seconds (argument 1, default 1 s) in chunks of 128 steps, each timed
 * with the thread's CPU clock; the table gives the median and the best chunk. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_clock.h"
#include "railwear/error.h"
#include "railwear/irregularity.h"
#include "railwear/track.h"
#include "railwear/track_fe.h"

enum { CHUNK = 128, MAXCHUNK = 100000 };
static double chunk_us[MAXCHUNK];

typedef struct {
    const char *name;
    int model;
    double length;
    int ne;
} bench_case;

int main(int argc, char **argv)
{
    double min_time = argc > 1 ? atof(argv[1]) : 1.0;
    const double axle[4] = {0, 2.5, 17.5, 20};
    const double V = 300 / 3.6, dt = 1e-4;
    const bench_case cases[] = {
        {"rigid", RW_TRACK_RIGID, 60, 4},
        {"lumped", RW_TRACK_LUMPED, 60, 4},
        {"fe_ballasted", RW_TRACK_FE_BALLASTED, 50, 2},
        {"fe_ballasted", RW_TRACK_FE_BALLASTED, 60, 4},
        {"fe_ballasted", RW_TRACK_FE_BALLASTED, 120, 4},
        {"fe_slab", RW_TRACK_FE_SLAB, 60, 4},
        {"fe_slab", RW_TRACK_FE_SLAB, 120, 4},
    };
    rw_error_init_gsl();
    printf("Track models, one vehicle (8 contacts), 300 km/h, dt = %.0f us, Newmark average acceleration\n",
           dt * 1e6);
    printf("%-13s %7s %4s %7s %8s %8s %10s %9s %9s %10s %9s %7s\n", "model", "window", "ne", "DOF", "nnz(K)",
           "nnz(L)", "factor ms", "us/step", "best us", "steps/s", "RT factor", "moves");
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        rw_track_params p;
        rw_track_params_default(&p);
        p.model = cases[c].model;
        p.window.length = cases[c].length;
        p.window.elements_per_bay = cases[c].ne;
        rw_track *t = NULL;
        double t0 = now();
        if (rw_track_new(&t, &p, 8, 0.0) < 0) {
            fprintf(stderr, "bench_track: %s\n", rw_error_message());
            return 1;
        }
        double t_build = now() - t0;
        rw_track_load L[8];
        rw_track_rail_state S[8];
        double x = 20.0, sink = 0.0;
        long steps = 0;
        int nchunk = 0;
        t0 = now();
        do {
            double c0 = cpu_now();
            for (int k = 0; k < CHUNK; k++) {
                x += V * dt;
                for (int i = 0; i < 8; i++) {
                    L[i] = (rw_track_load){.x = x - axle[i / 2], .rail = i % 2, .fz = -70e3 * (1 + 0.05 * sin(x)),
                                           .fy = (i % 2 ? -1 : 1) * 5e3, .mx = 0};
                }
                if (rw_track_step(t, S, dt, 8, L) < 0) {
                    fprintf(stderr, "bench_track: %s\n", rw_error_message());
                    return 1;
                }
                sink += S[0].uz;
                steps++;
            }
            double us = 1e6 * (cpu_now() - c0) / CHUNK;
            if (steps > CHUNK && nchunk < MAXCHUNK) /* the first chunk holds the factorisation */
                chunk_us[nchunk++] = us;
        } while (now() - t0 < min_time || nchunk < 3);
        qsort(chunk_us, (size_t)nchunk, sizeof(double), cmp_double);
        double med = chunk_us[nchunk / 2], best = chunk_us[0];
        rw_track_info in;
        rw_track_get_info(t, &in);
        printf("%-13s %5.0f m %4d %7zu %8zu %8zu %10.3f %9.2f %9.2f %10.0f %9.1f %7ld\n", cases[c].name,
               p.model >= RW_TRACK_FE_BALLASTED ? in.window_length : 0.0, p.model >= RW_TRACK_FE_BALLASTED ? cases[c].ne : 0,
               in.ndof, in.nnz_K, in.nnz_L, 1e3 * in.factor_seconds, med, best, 1e6 / med, 1e6 / med * dt, in.nshift);
        if (p.model >= RW_TRACK_FE_BALLASTED)
            printf("%-13s   (assembly + analysis %.1f ms, %ld numeric factorisation(s) in %ld steps)\n", "",
                   1e3 * t_build, in.nfactor, steps);
        rw_track_free(t);
        if (!isfinite(sink))
            return 1;
    }

    /* irregularity lookup (German low, 1000 harmonics per channel, 1..100 m) */
    rw_irregularity_params ip;
    rw_irregularity_params_default(&ip);
    ip.type = RW_IRR_PSD;
    rw_irregularity *irr = NULL;
    if (rw_irregularity_new(&irr, &ip) < 0) {
        fprintf(stderr, "bench_track: %s\n", rw_error_message());
        return 1;
    }
    double t0 = now(), x = 0, sink = 0;
    long n = 0;
    do {
        for (int k = 0; k < 1024; k++, n++) {
            rw_irregularity_sample s;
            x += V * dt / 8;
            rw_irregularity_eval(irr, x, &s);
            sink += s.vertical;
        }
    } while (now() - t0 < min_time);
    double el = now() - t0;
    printf("irregularity psd (1000 harmonics x 4 channels, 200 m blocks): %.3f us per lookup, %.2f ms per block "
           "(%.0f m of line)%s\n",
           1e6 * el / n, 1e3 * el / (x / ip.block_length), x, isfinite(sink) ? "" : " !");
    rw_irregularity_free(irr);
    return 0;
}
