/* Contact geometry speed: table build time for S1002 / 60E1 1:40 (1435 mm gauge,
 * 1360 mm flange-back distance; generated profiles), on one thread and on all
 * OpenMP threads, for the default grid (-15..15 mm at 0.05 mm) and for a grid with
 * five yaw nodes; direct solves per second; table lookups per second (random y and
 * yaw, one thread).  Each measurement repeats until min_time seconds have passed. */
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench_clock.h"
#include "railwear/error.h"
#include "railwear/profgen.h"
#include "railwear/wrgeom.h"

/* Wall time per build, and process CPU time per build (all threads summed). */
static int time_build(rw_wrgeom_table *t, const rw_wrgeom *g, double min_time, double *per_build,
                      double *cpu_per_build)
{
    int n = 0;
    double t0 = now(), t1;
    clock_t c0 = clock();
    do {
        if (rw_wrgeom_table_rebuild(t, g) < 0)
            return -1;
        n++;
        t1 = now();
    } while (t1 - t0 < min_time);
    *per_build = (t1 - t0) / n;
    *cpu_per_build = (double)(clock() - c0) / CLOCKS_PER_SEC / n;
    return 0;
}

int main(int argc, char **argv)
{
    double min_time = argc > 1 ? atof(argv[1]) : 0.5;
    rw_profile *w = NULL, *r = NULL;
    rw_wrgeom *g = NULL;
    rw_wrgeom_table *t = NULL, *ty = NULL;
    rw_wrgeom_grid grid = RW_WRGEOM_GRID_INIT, gy = RW_WRGEOM_GRID_INIT;
    const double yaw[5] = {-0.01, -0.005, 0.0, 0.005, 0.01};
    double tb1, tbn, tby, cb1, cbn, cby, t0, t1, sum = 0.0;
    long n, k;
    int nthreads = omp_get_max_threads(), rc = 1;
    unsigned long long seed = 12345;

    rw_error_init_gsl();
    if (rw_profgen_by_name(&w, "s1002") < 0 || rw_profgen_by_name(&r, "60e1") < 0 ||
        rw_wrgeom_new(&g, w, w, r, r, NULL) < 0 || rw_wrgeom_table_new(&t, g, &grid) < 0) {
        fprintf(stderr, "bench_wrgeom: %s\n", rw_error_message());
        goto cleanup;
    }
    gy.yaw = yaw;
    gy.nyaw = 5;
    if (rw_wrgeom_table_new(&ty, g, &gy) < 0) {
        fprintf(stderr, "bench_wrgeom: %s\n", rw_error_message());
        goto cleanup;
    }
    printf("S1002 / 60E1 1:40, table -15..15 mm at 0.05 mm (%zu nodes)\n", rw_wrgeom_table_ny(t));
    omp_set_num_threads(1);
    if (time_build(t, g, min_time, &tb1, &cb1) < 0)
        goto fail;
    omp_set_num_threads(nthreads);
    if (time_build(t, g, min_time, &tbn, &cbn) < 0 || time_build(ty, g, min_time, &tby, &cby) < 0)
        goto fail;
    printf("  table build, 1 thread:        %8.1f ms wall, %8.1f ms CPU  (%.0f solves per CPU s)\n",
           tb1 * 1e3, cb1 * 1e3, (double)rw_wrgeom_table_ny(t) / cb1);
    printf("  table build, %2d threads:      %8.1f ms wall, %8.1f ms CPU\n", nthreads, tbn * 1e3,
           cbn * 1e3);
    printf("  table with 5 yaw nodes, %2d threads: %8.1f ms wall, %8.1f ms CPU\n", nthreads,
           tby * 1e3, cby * 1e3);

    /* direct solves (include the two extra solves of the roll / height slopes) */
    n = 0;
    t0 = now();
    do {
        rw_wrgeom_state st;
        double y = -0.01 + 0.02 * ((double)(n % 101) / 100.0);
        if (rw_wrgeom_solve(g, y, 0.0, &st) < 0)
            goto fail;
        sum += st.dr;
        n++;
        t1 = now();
    } while (t1 - t0 < min_time);
    printf("  direct solve with slopes:     %8.0f /s\n", n / (t1 - t0));

    /* lookups */
    for (k = 0; k < 2; ++k) {
        const rw_wrgeom_table *tt = k == 0 ? t : ty;
        long reps = 0;
        clock_t c0 = clock();
        t0 = now();
        do {
            for (n = 0; n < 100000; ++n) {
                rw_wrgeom_state st;
                double u, v;
                seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
                u = (double)(seed >> 11) * (1.0 / 9007199254740992.0);
                seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
                v = (double)(seed >> 11) * (1.0 / 9007199254740992.0);
                rw_wrgeom_table_lookup(tt, -0.014 + 0.028 * u, -0.01 + 0.02 * v, &st);
                sum += st.side[0].p[0].rolling_radius;
            }
            reps++;
            t1 = now();
        } while (t1 - t0 < min_time);
        printf("  lookups (%s), 1 thread:  %8.2f M/s wall, %8.2f M per CPU s\n",
               k == 0 ? "y only  " : "y + yaw ", reps * 1e5 / (t1 - t0) * 1e-6,
               reps * 1e5 / ((double)(clock() - c0) / CLOCKS_PER_SEC) * 1e-6);
    }
    printf("  (checksum %.6g)\n", sum);
    rc = 0;
    goto cleanup;
fail:
    fprintf(stderr, "bench_wrgeom: %s\n", rw_error_message());
cleanup:
    rw_wrgeom_table_free(t);
    rw_wrgeom_table_free(ty);
    rw_wrgeom_free(g);
    rw_profile_free(w);
    rw_profile_free(r);
    return rc;
}
