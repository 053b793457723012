/* Vertical vehicle–track model (vertical.h): cost and the railpad cases.
 *
 * 1. Cost: DOFs and steps per second of the CRH2 (8 wheels, 250 km/h) and the Sirio
 *    tram (12 wheels, 50 km/h) on the rigid, lumped, FE ballasted and FE slab tracks, German
 *    low-disturbance irregularity, over `length` metres (argument 1, default 100 m).
 * 2. The railpad cases of 002 Table 3 (data/tracks/railpad_case1..5.yaml) under the
 *    CRH2 at 250 km/h with the German low-disturbance irregularity (seed 1, 1–100 m):
 *    maximum, minimum and RMS of the wheel–rail normal force over all wheels.
 * Run from the repository root (reads data/). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "railwear/error.h"
#include "railwear/irregularity.h"
#include "railwear/track.h"
#include "railwear/vehicle.h"
#include "railwear/vertical.h"

static int die(void)
{
    fprintf(stderr, "bench_vertical: %s\n", rw_error_message());
    return 1;
}

typedef struct result {
    double nmax, nmin, nrms, dyn_rms; /* N */
    rw_vertical_stats st;
} result;

static int run(result *out, const rw_vehicle *veh, const char *track, const rw_irregularity_params *ip, double V,
               double length)
{
    rw_track_params tp;
    int rc = 0;
    if (track) {
        RW_CHECK(rw_track_params_load(track, NULL, 0, &tp));
    } else {
        rw_track_params_default(&tp);
        tp.model = RW_TRACK_LUMPED;
        tp.name = NULL;
    }
    size_t nw = 2 * veh->npairs;
    rw_vertical_wheel *w = malloc(nw * sizeof *w);
    rw_vertical *v = NULL;
    if (!w) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    RW_TRY(rw_vertical_wheels_from_vehicle(w, veh, NULL));
    RW_TRY(rw_vertical_new(&v, w, nw, &tp, ip, NULL));
    RW_TRY(rw_vertical_run_constant(v, V, 50.0, 50.0 + length));
    double mx = -INFINITY, mn = INFINITY, s2 = 0, d2 = 0;
    size_t cnt = 0;
    for (size_t i = 0; i < nw; i++) {
        size_t n;
        const double *r = rw_vertical_samples(v, (int)i, NULL, NULL, &n);
        for (size_t k = 0; k < n; k++) {
            double N = r[k] * w[i].load;
            if (N > mx) mx = N;
            if (N < mn) mn = N;
            s2 += N * N;
            d2 += (N - w[i].load) * (N - w[i].load);
            cnt++;
        }
    }
    out->nmax = mx;
    out->nmin = mn;
    out->nrms = sqrt(s2 / (double)cnt);
    out->dyn_rms = sqrt(d2 / (double)cnt);
    rw_vertical_get_stats(v, &out->st);
cleanup:
    rw_vertical_free(v);
    free(w);
    if (track)
        rw_track_params_free(&tp);
    return rc;
}

int main(int argc, char **argv)
{
    double length = argc > 1 ? atof(argv[1]) : 100.0;
    rw_vehicle *crh2 = NULL, *sirio = NULL;
    if (rw_vehicle_load(&crh2, "data/vehicles/crh2.yaml", NULL, 0) < 0 ||
        rw_vehicle_load(&sirio, "data/vehicles/sirio_tram.yaml", NULL, 0) < 0)
        return die();
    rw_irregularity_params ip;
    rw_irregularity_params_default(&ip);
    ip.type = RW_IRR_PSD;
    ip.spectrum = RW_IRR_GERMAN_LOW;

    const char *tracks[] = {"data/tracks/rigid.yaml", NULL, "data/tracks/zhai_ballasted.yaml",
                            "data/tracks/crts1_slab.yaml"};
    const char *tnames[] = {"rigid", "lumped (defaults)", "FE ballasted (Zhai)", "FE slab (CRTS I)"};
    printf("vertical model cost, dt 0.5 ms (1 ms for the tram at 50 km/h: travel_step), German low irregularity, %.0f m\n",
           length);
    printf("%-10s %-20s %6s %8s %10s %10s %12s\n", "vehicle", "track", "V km/h", "DOF", "steps/s", "us/step",
           "sim s / s");
    for (int vi = 0; vi < 2; vi++) {
        const rw_vehicle *veh = vi == 0 ? crh2 : sirio;
        double V = vi == 0 ? 250 / 3.6 : 50 / 3.6;
        for (int t = 0; t < 4; t++) {
            result r;
            if (run(&r, veh, tracks[t], &ip, V, length) < 0)
                return die();
            printf("%-10s %-20s %6.0f %8zu %10.0f %10.1f %12.3f\n", vi == 0 ? "CRH2" : "Sirio", tnames[t], V * 3.6,
                   r.st.ndof, r.st.steps_per_second, 1e6 / r.st.steps_per_second,
                   r.st.sim_time / r.st.wall_time);
        }
    }

    printf("\nrailpad cases of 002 Table 3, CRH2 at 250 km/h, German low irregularity, %.0f m\n", length);
    printf("%-8s %10s %10s %10s %12s %10s\n", "case", "N max kN", "N min kN", "N rms kN", "dN rms kN", "DLR max");
    for (int c = 0; c <= 5; c++) {
        char path[64];
        if (c == 0)
            snprintf(path, sizeof path, "data/tracks/rigid.yaml");
        else
            snprintf(path, sizeof path, "data/tracks/railpad_case%d.yaml", c);
        result r;
        if (run(&r, crh2, path, &ip, 250 / 3.6, length) < 0)
            return die();
        char name[16];
        snprintf(name, sizeof name, c == 0 ? "rigid" : "case %d", c);
        printf("%-8s %10.1f %10.1f %10.1f %12.2f %10.3f\n", name, 1e-3 * r.nmax, 1e-3 * r.nmin, 1e-3 * r.nrms,
               1e-3 * r.dyn_rms, r.st.ratio_max);
    }
    rw_vehicle_free(crh2);
    rw_vehicle_free(sirio);
    return 0;
}
