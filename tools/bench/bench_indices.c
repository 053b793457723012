/* railwear — benchmark of the performance indices: nonlinear critical speed by the
 * perturbation method (001 §5.1) of a vehicle on given wheel/rail profiles, the
 * linear estimate of one of its bogies, and the equivalent conicity.
 *
 * Usage: bench_indices [vehicle.yaml [wheel profile [rail profile [v_lo v_hi [length]]]]]
 * Defaults: data/vehicles/erri_wagon.yaml, data/profiles/s1002.txt,
 * data/profiles/60e1.txt (1:40), bracket 40..160 m/s, 1500 m per run.
 * Environment: RW_CRIT_CREEP (creep law, default "she"), RW_CRIT_Y0 (mm, 3),
 * RW_CRIT_TOL (m/s, 1), RW_CRIT_AT (m/s: one run at that speed only),
 * RW_CRIT_SET ("key=value;key=value": overrides of the vehicle file), RW_CRIT_WEAR (mm: a hollow wear band of that depth,
 * +-25 mm around the tape circle, to show the trend), RW_CRIT_METHOD ("continuation": the
 * limit-cycle continuation of hunting.h from v_hi down to v_lo instead of the perturbation
 * search; RW_CRIT_STEP m/s, 5; RW_CRIT_Y0 then the start offset, default 6 mm;
 * RW_CRIT_AMIN mm, 0.5). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/dynamics.h"
#include "railwear/error.h"
#include "railwear/hunting.h"
#include "railwear/indices.h"
#include "railwear/profile.h"
#include "railwear/vehicle.h"
#include "railwear/wrgeom.h"

static double env_num(const char *name, double def)
{
    const char *s = getenv(name);
    return s && *s ? atof(s) : def;
}

static int hollow(rw_profile **out, const rw_profile *w, double depth)
{
    size_t n = rw_profile_n(w);
    const double *y = rw_profile_y(w), *z = rw_profile_z(w);
    double *zw = malloc(n * sizeof *zw);
    int rc;
    if (!zw)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    for (size_t i = 0; i < n; ++i) {
        double u = y[i] / 25e-3;
        zw[i] = z[i] + (fabs(u) < 1 ? depth * (1 - u * u) : 0.0);
    }
    rc = rw_profile_new_from_points(out, y, zw, n, RW_PROFILE_WHEEL, 0);
    if (rc == 0)
        rw_profile_set_inner_face(*out, rw_profile_inner_face(w));
    free(zw);
    return rc;
}

int main(int argc, char **argv)
{
    const char *vpath = argc > 1 ? argv[1] : "data/vehicles/erri_wagon.yaml";
    const char *wpath = argc > 2 ? argv[2] : "data/profiles/s1002.txt";
    const char *rpath = argc > 3 ? argv[3] : "data/profiles/60e1.txt";
    rw_vehicle *v = NULL;
    rw_profile *w = NULL, *r = NULL, *wu = NULL;
    rw_wrgeom *g = NULL;
    rw_wrgeom_table *t = NULL;
    const rw_wrgeom_table **tables = NULL;
    rw_wrgeom_grid grid = RW_WRGEOM_GRID_INIT;
    rw_dyn_options dopt = RW_DYN_OPTIONS_INIT;
    rw_crit_options o = RW_CRIT_OPTIONS_INIT;
    rw_crit_result cr;
    double amp[3] = {1e-3, 3e-3, 5e-3}, con[3];
    int rc = 0;

    rw_cfg_override ov[8];
    char ovbuf[8][256];
    size_t nov = 0;

    rw_error_init_gsl();
    if (getenv("RW_CRIT_SET")) {
        char all[2048], *save = NULL;
        snprintf(all, sizeof all, "%s", getenv("RW_CRIT_SET"));
        for (char *tok = strtok_r(all, ";", &save); tok && nov < 8; tok = strtok_r(NULL, ";", &save)) {
            RW_TRY(rw_cfg_parse_override(tok, &ov[nov], ovbuf[nov], sizeof ovbuf[nov]));
            nov++;
        }
    }
    RW_TRY(rw_vehicle_load(&v, vpath, ov, nov));
    RW_TRY(rw_profile_load(&w, wpath, RW_PROFILE_WHEEL));
    RW_TRY(rw_profile_load(&r, rpath, RW_PROFILE_RAIL));
    if (env_num("RW_CRIT_WEAR", 0) > 0) {
        RW_TRY(hollow(&wu, w, env_num("RW_CRIT_WEAR", 0) * 1e-3));
        rw_profile_free(w);
        w = wu;
        wu = NULL;
    }
    {
        rw_wrgeom_params gp = RW_WRGEOM_PARAMS_INIT;
        gp.r0_left = gp.r0_right = v->p.bodies[v->pairs[0].body].wheel_radius;
        gp.flange_back = v->p.bodies[v->pairs[0].body].flange_back;
        RW_TRY(rw_wrgeom_new(&g, w, w, r, r, &gp));
    }
    RW_TRY(rw_wrgeom_table_new(&t, g, &grid));
    tables = calloc(v->npairs, sizeof *tables);
    if (!tables) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    for (size_t p = 0; p < v->npairs; ++p)
        tables[p] = t;
    RW_TRY(rw_indices_conicity(con, g, amp, 3));
    printf("equivalent conicity at 1, 3, 5 mm: %.4f %.4f %.4f\n", con[0], con[1], con[2]);

    /* linear estimate: the leading bogie of the vehicle file */
    {
        rw_lin_model m;
        double Vl, fl;
        RW_TRY(rw_lin_from_vehicle(&m, v));
        RW_TRY(rw_lin_from_geometry(&m, g, v->pairs[0].load / 2, 3e-3, 2.1e11, 0.28));
        rc = rw_lin_critical_speed(&Vl, &fl, &m, 5, 500, 0.01);
        if (rc < 0)
            goto cleanup;
        rc = 0;
        printf("linear bogie (%d wheelsets, lambda %.4f, f11 %.3g N, f22 %.3g N, ky1 %.3g, kpsi1 %.3g, "
               "kpsi2 %.3g, cpsi2 %.3g): V %.2f m/s (%.0f km/h), %.2f Hz\n",
               m.nws, m.lambda, m.f11, m.f22, m.ky1, m.kpsi1, m.kpsi2, m.cpsi2, Vl, Vl * 3.6, fl);
    }

    if (getenv("RW_CRIT_CREEP"))
        dopt.creep_law = rw_cfg_enum_index(rw_dyn_creep_law_names, getenv("RW_CRIT_CREEP"));
    dopt.sample_distance = 0.25;
    o.run.dyn = &dopt;
    o.v_lo = argc > 5 ? atof(argv[4]) : 40;
    o.v_hi = argc > 5 ? atof(argv[5]) : 160;
    o.run.length = argc > 6 ? atof(argv[6]) : 1500;
    o.y0 = env_num("RW_CRIT_Y0", 3) * 1e-3;
    o.tol = env_num("RW_CRIT_TOL", 1);
    if (getenv("RW_CRIT_AT")) {
        rw_crit_run run;
        RW_TRY(rw_crit_run_at(&run, v, tables, atof(getenv("RW_CRIT_AT")), &o));
        printf("run at %.2f m/s: A_first %.3f mm, A_last %.3f mm, ratio %.3f, extrema %d, %s%s\n",
               run.V, run.a_first * 1e3, run.a_last * 1e3, run.ratio, run.nextrema,
               run.stable ? "stable" : "unstable", run.failed ? " (run failed)" : "");
        goto cleanup;
    }
    if (getenv("RW_CRIT_METHOD") && !strcmp(getenv("RW_CRIT_METHOD"), "continuation")) {
        rw_hunting_options ho = RW_HUNTING_OPTIONS_INIT;
        rw_hunting_result *hr = malloc(sizeof *hr);
        if (!hr) {
            rc = RW_ERROR(RW_ENOMEM, "out of memory");
            goto cleanup;
        }
        ho.run.dyn = &dopt;
        ho.v_start = o.v_hi;
        ho.v_min = o.v_lo;
        ho.run.length = o.run.length;
        ho.tol = o.tol;
        ho.y0 = env_num("RW_CRIT_Y0", 6) * 1e-3;
        ho.v_step = env_num("RW_CRIT_STEP", 5);
        ho.a_min = env_num("RW_CRIT_AMIN", 0.5) * 1e-3;
        rc = rw_hunting_continuation(hr, v, tables, &ho);
        if (rc == 0) {
            for (size_t k = 0; k < hr->npoints; ++k)
                printf("  V %7.2f m/s (%5.0f km/h): A %.3f mm (before %.3f) %s%s\n", hr->points[k].V,
                       hr->points[k].V * 3.6, hr->points[k].amplitude * 1e3, hr->points[k].before * 1e3,
                       hr->points[k].alive ? "cycle" : "no cycle", hr->points[k].failed ? " (run failed)" : "");
            printf("continuation critical speed (%s, start %.1f m/s, y0 %.1f mm, step %.2f m/s, %.0f m per run): "
                   "%.2f m/s (%.0f km/h); no cycle at %.2f; %d runs, %.1f s\n",
                   rw_dyn_creep_law_names[dopt.creep_law], ho.v_start, ho.y0 * 1e3, ho.v_step, ho.run.length, hr->V,
                   hr->V * 3.6, hr->v_dead, hr->runs, hr->wall_time);
        }
        free(hr);
        goto cleanup;
    }
    RW_TRY(rw_crit_speed(&cr, v, tables, &o));
    printf("nonlinear critical speed (%s, y0 %.1f mm, %.0f m per run): %.2f m/s (%.0f km/h); "
           "stable %.2f, unstable %.2f; %d runs, %.1f s\n",
           rw_dyn_creep_law_names[dopt.creep_law], o.y0 * 1e3, o.run.length, cr.V, cr.V * 3.6, cr.v_stable,
           cr.v_unstable, cr.runs, cr.wall_time);
cleanup:
    if (rc < 0)
        fprintf(stderr, "bench_indices: %s\n", rw_error_message());
    free(tables);
    rw_wrgeom_table_free(t);
    rw_wrgeom_free(g);
    rw_profile_free(w);
    rw_profile_free(wu);
    rw_profile_free(r);
    rw_vehicle_free(v);
    return rc < 0 ? 1 : 0;
}
