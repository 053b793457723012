/* Benchmark of the vehicle dynamics: real-time factor (simulated running
 * seconds per wall second) of whole-line runs with the contact-state stream
 * going to a counting sink.
 *
 *   build/bench/bench_dynamics [case ...]      cases: sirio, sirio_s1002, erri (default: all)
 *   options: --stepper NAME  --law NAME  --hmax S  --rtol X  --sample M  --cone
 *
 * Geometry: wrgeom tables from the project's generated profiles (data/profiles),
 * or with --cone an analytic cone (lambda 0.05) for a geometry-independent
 * figure.  Run from the repository root. */
#include <math.h>
#include <time.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/dynamics.h"
#include "railwear/error.h"
#include "railwear/line.h"
#include "railwear/profile.h"
#include "railwear/vehicle.h"
#include "railwear/wrgeom.h"

typedef struct bench_case {
    const char *name, *vehicle, *line, *wheel, *rail;
    double inclination, flange_back, r0;
    double ytab; /* half range of the table in y, m */
} bench_case;

static const bench_case cases[] = {
    {"sirio", "data/vehicles/sirio_tram.yaml", "data/lines/florence_t1.yaml", "data/profiles/sirio_tram_wheel.txt",
     "data/profiles/60r2.txt", 0.0, 1.380, 0.330, 0.007},
    {"erri", "data/vehicles/erri_wagon.yaml", "data/lines/bhubaneswar_cuttack.yaml", "data/profiles/s1002.txt",
     "data/profiles/60e1.txt", 1.0 / 40.0, 1.360, 0.460, 0.012},
    /* the Sirio with S1002 / 60E1 geometry (flange contact present in the table) */
    {"sirio_s1002", "data/vehicles/sirio_tram.yaml", "data/lines/florence_t1.yaml", "data/profiles/s1002.txt",
     "data/profiles/60e1.txt", 1.0 / 40.0, 1.360, 0.330, 0.012},
};

typedef struct counter {
    size_t n;
    double Nsum;
} counter;

static int count_push(void *ctx, const rw_contact_state *c)
{
    counter *k = ctx;
    k->n++;
    k->Nsum += c->N;
    return 0;
}

static int run_case(const bench_case *bc, const rw_dyn_options *o, int cone)
{
    int rc = 0;
    rw_vehicle *v = NULL;
    rw_line *L = NULL;
    rw_dynamics *d = NULL;
    rw_profile *w = NULL, *r = NULL;
    rw_wrgeom *g = NULL;
    rw_wrgeom_table *t = NULL;
    RW_TRY(rw_vehicle_load(&v, bc->vehicle, NULL, 0));
    RW_TRY(rw_line_load(&L, bc->line, NULL, 0));
    RW_TRY(rw_dynamics_new(&d, v, L, NULL, o));
    rw_dyn_cone cn = {bc->r0, 0.05, 0.75, 1.0 / 0.3, 1.0 / 0.3};
    double t_geo = 0;
    if (cone) {
        for (size_t k = 0; k < rw_dynamics_npairs(d); k++)
            RW_TRY(rw_dynamics_set_geometry_fn(d, k, rw_dyn_cone_lookup, &cn));
    } else {
        RW_TRY(rw_profile_load(&w, bc->wheel, RW_PROFILE_WHEEL));
        RW_TRY(rw_profile_load(&r, bc->rail, RW_PROFILE_RAIL));
        rw_wrgeom_params gp = RW_WRGEOM_PARAMS_INIT;
        gp.gauge = rw_line_gauge(L);
        gp.inclination = bc->inclination;
        gp.flange_back = bc->flange_back;
        gp.r0_left = gp.r0_right = bc->r0;
        RW_TRY(rw_wrgeom_new(&g, w, w, r, r, &gp));
        rw_wrgeom_grid grid = RW_WRGEOM_GRID_INIT;
        grid.y_min = -bc->ytab;
        grid.y_max = bc->ytab;
        grid.dy = 0.1e-3;
        double yaws[3] = {-0.02, 0.0, 0.02};
        grid.yaw = yaws;
        grid.nyaw = 3;
        struct timespec a, b;
        clock_gettime(CLOCK_MONOTONIC, &a);
        RW_TRY(rw_wrgeom_table_new(&t, g, &grid));
        clock_gettime(CLOCK_MONOTONIC, &b);
        t_geo = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
        rw_dyn_flange_tip tip;
        RW_TRY(rw_dyn_flange_tip_from_profile(&tip, w, bc->r0));
        for (size_t k = 0; k < rw_dynamics_npairs(d); k++) {
            RW_TRY(rw_dynamics_set_geometry(d, k, t));
            RW_TRY(rw_dynamics_set_flange_tip(d, k, 0, &tip));
            RW_TRY(rw_dynamics_set_flange_tip(d, k, 1, &tip));
        }
    }
    counter k = {0, 0};
    rw_contact_sink sink = {count_push, &k};
    RW_TRY(rw_dynamics_run(d, &sink, NULL, NULL));
    const rw_dyn_stats *s = rw_dynamics_stats(d);
    double share[3];
    rw_line_statistics(L, share);
    printf("%-6s %-26s %-8s %-7s | %7.1f m %7.1f s run (%6.1f s with dwell) | wall %6.3f s cpu %6.3f s | RTF %6.1f (cpu %6.1f) | "
           "rhs %8zu jac %6zu steps %7zu (%zu failed) | states %8zu | geometry table %.2f s\n",
           bc->name, cone ? "cone lambda 0.05" : "wrgeom table", rw_dyn_stepper_names[o->stepper],
           rw_dyn_creep_law_names[o->creep_law], s->distance,
           s->sim_time, rw_line_total_time(L), s->wall_time, s->cpu_time, s->sim_time / s->wall_time,
           s->sim_time / s->cpu_time, s->rhs_evals,
           s->jac_evals, s->steps, s->failed_steps, k.n, t_geo);
    double work = 0;
    for (size_t w2 = 0; w2 < 2 * rw_dynamics_npairs(d); w2++)
        work += rw_dynamics_wheel_work(d, (int)w2);
    printf("       creep work, all wheels: %.6g J; leading wheels: %.6g / %.6g J\n", work,
           rw_dynamics_wheel_work(d, 0), rw_dynamics_wheel_work(d, 1));
    printf("       line: %.1f %% straight, %.1f %% transition, %.1f %% curve; commercial speed %.1f km/h\n",
           100 * share[0], 100 * share[1], 100 * share[2], 3.6 * rw_line_length(L) / rw_line_total_time(L));
cleanup:
    if (rc < 0)
        fprintf(stderr, "%s: %s\n", bc->name, rw_error_message());
    rw_wrgeom_table_free(t);
    rw_wrgeom_free(g);
    rw_profile_free(w);
    rw_profile_free(r);
    rw_dynamics_free(d);
    rw_line_free(L);
    rw_vehicle_free(v);
    return rc;
}

int main(int argc, char **argv)
{
    rw_dyn_options o = RW_DYN_OPTIONS_INIT;
    int cone = 0, any = 0, rc = 0;
    const char *want[8];
    int nwant = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--stepper") && i + 1 < argc)
            o.stepper = rw_cfg_enum_index(rw_dyn_stepper_names, argv[++i]);
        else if (!strcmp(argv[i], "--law") && i + 1 < argc)
            o.creep_law = rw_cfg_enum_index(rw_dyn_creep_law_names, argv[++i]);
        else if (!strcmp(argv[i], "--hmax") && i + 1 < argc) o.h_max = atof(argv[++i]);
        else if (!strcmp(argv[i], "--rtol") && i + 1 < argc) o.rtol = atof(argv[++i]);
        else if (!strcmp(argv[i], "--atol") && i + 1 < argc) o.atol = atof(argv[++i]);
        else if (!strcmp(argv[i], "--krail") && i + 1 < argc) o.k_rail = atof(argv[++i]);
        else if (!strcmp(argv[i], "--sample") && i + 1 < argc) o.sample_distance = atof(argv[++i]);
        else if (!strcmp(argv[i], "--cone")) cone = 1;
        else if (!strcmp(argv[i], "--end") && i + 1 < argc) o.s_end = atof(argv[++i]);
        else if (nwant < 8) want[nwant++] = argv[i];
    }
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        int sel = nwant == 0;
        for (int j = 0; j < nwant; j++)
            sel |= !strcmp(want[j], cases[c].name);
        if (!sel)
            continue;
        any = 1;
        if (run_case(&cases[c], &o, cone) < 0)
            rc = 1;
    }
    if (!any) {
        fprintf(stderr, "unknown case (sirio, sirio_s1002, erri)\n");
        return 1;
    }
    return rc;
}
