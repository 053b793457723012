/* FASTSIM throughput: cells per second on one core for three regimes and
 * three grids.  Geometry of CONTACT's tractcurv case (a = 6.3 mm, b = 12.6 mm,
 * N = 106.7 kN, G = 82 GPa, nu = 0.28, mu = 0.33, V = 10 m/s).  Each case runs
 * for at least 0.5 s (argument 1 changes it) in chunks of about 10 ms timed
 * with the thread's CPU clock; the table gives the median and the best chunk
 * (the best is what the code does when nothing else competes for the core).
 * Creepages are jittered by 1e-9 relative per call so no work can be skipped. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_clock.h"
#include "railwear/error.h"
#include "railwear/fastsim.h"
#include "railwear/hertz.h"

typedef struct bench_case {
    const char *name;
    double xi, eta, phi;
} bench_case;

int main(int argc, char **argv)
{
    double min_time = argc > 1 ? atof(argv[1]) : 0.5;
    const bench_case cases[] = {
        { "adhesion", 2.0e-4, 1.0e-4, 0.05 },
        { "partial", 1.2e-3, 0.6e-3, 0.3 },
        { "full-slip", 2.0e-2, 1.0e-2, 1.0 },
    };
    const int grids[] = { 20, 40, 100 };
    printf("FASTSIM, one core, elliptic bound, three flexibilities, Coulomb friction\n");
    printf("%-10s %-8s %10s %12s %12s %12s %10s\n", "case", "grid", "solves", "us/solve", "cells/s med",
           "cells/s best", "slip frac");
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        for (size_t g = 0; g < sizeof grids / sizeof grids[0]; g++) {
            int n = grids[g];
            rw_fastsim_ws *ws = rw_fastsim_ws_new(n, n);
            if (!ws) {
                fprintf(stderr, "bench_fastsim: %s\n", rw_error_message());
                return 1;
            }
            rw_fastsim_input in = RW_FASTSIM_INPUT_INIT;
            in.a = 6.304e-3;
            in.b = 12.61e-3;
            in.G = 82e9;
            in.nu = 0.28;
            in.N = 106.7e3;
            in.mu = 0.33;
            in.V = 10.0;
            rw_fastsim_result r;
            double sink = 0.0, wall0 = now();
            double rates[4096];
            int nrates = 0;
            long solves = 0, chunk = 1;
            /* size a chunk to about 10 ms */
            for (;;) {
                double t0 = cpu_now();
                for (long k = 0; k < chunk; k++)
                    if (rw_fastsim_solve(ws, &in, &r) < 0)
                        return 1;
                if (cpu_now() - t0 > 0.01 || chunk > (1L << 24))
                    break;
                chunk *= 2;
            }
            while ((now() - wall0 < min_time || nrates < 5) && nrates < 4096) {
                double c0 = rw_fastsim_cells(ws), t0 = cpu_now();
                for (long k = 0; k < chunk; k++) {
                    double jit = 1.0 + 1e-9 * (double)(k & 7);
                    in.xi = cases[c].xi * jit;
                    in.eta = cases[c].eta * jit;
                    in.phi = cases[c].phi * jit;
                    if (rw_fastsim_solve(ws, &in, &r) < 0) {
                        fprintf(stderr, "bench_fastsim: %s\n", rw_error_message());
                        return 1;
                    }
                    sink += r.Fx;
                }
                double t = cpu_now() - t0;
                rates[nrates++] = (rw_fastsim_cells(ws) - c0) / t;
                solves += chunk;
            }
            qsort(rates, (size_t)nrates, sizeof rates[0], cmp_double);
            double median = rates[nrates / 2], best = rates[nrates - 1];
            char gname[32];
            snprintf(gname, sizeof gname, "%dx%d", n, n);
            printf("%-10s %-8s %10ld %12.3f %12.3e %12.3e %10.3f\n", cases[c].name, gname, solves,
                   1e6 * n * n / best, median, best, r.slip_fraction);
            if (sink == 12345.678)
                printf(" ");
            rw_fastsim_ws_free(ws);
        }
    }
    /* Hertz: the dynamics calls it per contact and step */
    printf("\nHertz ellipse, one core\n%-24s %12s\n", "solver", "ns/solve");
    for (int exact = 0; exact < 2; exact++) {
        rw_hertz h;
        double acc = 0.0, t0 = cpu_now();
        long n = exact ? 20000 : 2000000;
        for (long k = 0; k < n; k++) {
            double B = 0.2 + 1e-6 * (double)(k % 100000); /* ratios 0.25 .. 0.37 of A */
            int rc = exact ? rw_hertz_solve_exact(&h, 8e4, 0.8, B, 1.15e11)
                           : rw_hertz_solve(&h, 8e4, 0.8, B, 1.15e11);
            if (rc < 0)
                return 1;
            acc += h.a;
        }
        double t = cpu_now() - t0;
        printf("%-24s %12.1f\n", exact ? "rw_hertz_solve_exact" : "rw_hertz_solve (table)", 1e9 * t / n);
        if (acc == 1.0)
            printf(" ");
    }
    return 0;
}
