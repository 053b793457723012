/* Tests for the line model: clothoid curvature and cant ramps, curvature jumps,
 * the station speed profile against the closed-form kinematics of uniform
 * acceleration, limits, friction zones, features, CSV speed tables, the data
 * files and the return trip of a line. */
#include "rw_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/line.h"

#define KMH (1.0 / 3.6)

static rw_line *build(rw_line_section *sec, size_t n, rw_line_speed_params *sp)
{
    rw_line_params p;
    memset(&p, 0, sizeof p);
    p.gauge = 1.435;
    p.contact_spacing = 1.5;
    p.mu_tread = 0.4;
    p.mu_flange = 0.3;
    p.flange_angle = 25 * M_PI / 180;
    p.sections = sec;
    p.nsections = n;
    if (sp)
        p.speed = *sp;
    else {
        p.speed.mode = RW_LINE_SPEED_CONSTANT;
        p.speed.max_speed = 10;
    }
    if (p.speed.grid <= 0)
        p.speed.grid = 1;
    rw_line *L = NULL;
    int rc = rw_line_new(&L, &p);
    if (rc < 0)
        fail_msg("rw_line_new: %s", rw_error_message());
    return L;
}

static void test_clothoid(void **state)
{
    (void)state;
    rw_line_section sec[5];
    memset(sec, 0, sizeof sec);
    sec[0] = (rw_line_section){RW_LINE_STRAIGHT, 100, 0, 0, 0, 0, 0, 0};
    sec[1] = (rw_line_section){RW_LINE_TRANSITION, 50, 0, 0, 0, 0, 0, 0};
    sec[2] = (rw_line_section){RW_LINE_CURVE, 200, 500, RW_LINE_LEFT, 0.1, 0, 0, 0};
    sec[3] = (rw_line_section){RW_LINE_TRANSITION, 50, 0, 0, 0, 0, 0, 0};
    sec[4] = (rw_line_section){RW_LINE_STRAIGHT, 100, 0, 0, 0, 0, 0, 0};
    rw_line *L = build(sec, 5, NULL);
    assert_close(rw_line_length(L), 500, 1e-12, 0);
    assert_close(rw_line_curvature(L, 50), 0, 0, 1e-15);
    /* linear in the clothoid: kappa(s) = (s - s0) / (L R) */
    for (double s = 100; s <= 150; s += 12.5) {
        assert_close(rw_line_curvature(L, s), (s - 100) / (50 * 500.0), 1e-12, 1e-15);
        assert_close(rw_line_cant(L, s), 0.1 * (s - 100) / 50, 1e-12, 1e-15);
    }
    assert_close(rw_line_curvature_slope(L, 120), 1.0 / (50 * 500.0), 1e-12, 0);
    assert_close(rw_line_curvature(L, 250), 1.0 / 500, 1e-12, 0);
    assert_close(rw_line_cant(L, 250), 0.1, 1e-12, 0);
    assert_close(rw_line_cant_angle(L, 250), asin(0.1 / 1.5), 1e-12, 0);
    /* exit transition back to zero, symmetric */
    assert_close(rw_line_curvature(L, 375), 0.5 / 500, 1e-12, 0);
    assert_close(rw_line_cant(L, 375), 0.05, 1e-12, 0);
    assert_close(rw_line_curvature(L, 450), 0, 0, 1e-15);
    double share[3];
    rw_line_statistics(L, share);
    assert_close(share[0], 0.4, 1e-12, 0);
    assert_close(share[1], 0.2, 1e-12, 0);
    assert_close(share[2], 0.4, 1e-12, 0);
    rw_line_free(L);
}

static void test_jump_and_reverse_curve(void **state)
{
    (void)state;
    rw_line_section sec[4];
    memset(sec, 0, sizeof sec);
    sec[0] = (rw_line_section){RW_LINE_STRAIGHT, 10, 0, 0, 0, 0, 0, 0};
    sec[1] = (rw_line_section){RW_LINE_CURVE, 50, 50, RW_LINE_RIGHT, 0, 0, 0, 0};   /* no transition */
    sec[2] = (rw_line_section){RW_LINE_TRANSITION, 40, 0, 0, 0, 0, 0, 0};
    sec[3] = (rw_line_section){RW_LINE_CURVE, 50, 100, RW_LINE_LEFT, 0.06, 0, 0, 0};
    rw_line *L = build(sec, 4, NULL);
    assert_close(rw_line_curvature(L, 9.999), 0, 0, 1e-15);
    assert_close(rw_line_curvature(L, 10.001), -1.0 / 50, 1e-12, 0);
    /* reverse transition from -1/50 to +1/100 passes zero at 2/3 of its length */
    assert_close(rw_line_curvature(L, 60 + 40 * 2.0 / 3.0), 0, 0, 1e-12);
    assert_close(rw_line_curvature(L, 80), -0.02 + 0.5 * 0.03, 1e-12, 0);
    /* cant of the left curve is positive (right rail raised), ramped from 0 */
    assert_close(rw_line_cant(L, 80), 0.03, 1e-12, 0);
    assert_close(rw_line_cant(L, 120), 0.06, 1e-12, 0);
    assert_int_equal(rw_line_section_at(L, 61), 2);
    rw_line_free(L);
}

/* Stations 0, 500, 1000 m: accelerate at a, cruise at vmax, brake at d. */
static void test_station_speed_profile(void **state)
{
    (void)state;
    rw_line_section sec[1] = {{RW_LINE_STRAIGHT, 1000, 0, 0, 0, 0, 0, 0}};
    rw_line_station st[3] = {{NULL, 0, 0}, {NULL, 500, 25}, {NULL, 1000, 0}};
    rw_line_speed_params sp;
    memset(&sp, 0, sizeof sp);
    sp.mode = RW_LINE_SPEED_STATIONS;
    sp.max_speed = 50 * KMH;
    sp.acceleration = 1.0;
    sp.deceleration = 0.8;
    sp.coasting_deceleration = 0.05;
    sp.stations = st;
    sp.nstations = 3;
    sp.grid = 0.5;
    rw_line *L = build(sec, 1, &sp);
    double v = 50 * KMH, a = 1.0, dd = 0.8;
    assert_close(rw_line_speed(L, 0), 0, 0, 1e-12);
    assert_close(rw_line_speed(L, 500), 0, 0, 1e-12);
    assert_close(rw_line_speed(L, 1000), 0, 0, 1e-12);
    assert_close(rw_line_speed(L, 10), sqrt(2 * a * 10), 1e-9, 0);
    assert_close(rw_line_speed(L, 250), v, 1e-12, 0);
    assert_close(rw_line_speed(L, 490), sqrt(2 * dd * 10), 1e-9, 0);
    assert_int_equal(rw_line_phase_at(L, 10), RW_LINE_TRACTION);
    assert_int_equal(rw_line_phase_at(L, 250), RW_LINE_CRUISE);
    assert_int_equal(rw_line_phase_at(L, 490), RW_LINE_BRAKING);
    assert_close(rw_line_acceleration(L, 10.2), a, 1e-9, 0);
    assert_close(rw_line_acceleration(L, 490.2), -dd, 1e-9, 0);
    /* running time between stops, closed form */
    double xa = v * v / (2 * a), xb = v * v / (2 * dd);
    double t1 = v / a + v / dd + (500 - xa - xb) / v;
    assert_close(rw_line_time_at(L, 500), t1, 1e-6, 0);
    assert_close(rw_line_running_time(L), 2 * t1, 1e-6, 0);
    assert_close(rw_line_total_time(L), 2 * t1 + 25, 1e-6, 0);
    /* time and position invert each other */
    for (double s = 3; s < 1000; s += 97) {
        double t = rw_line_time_at(L, s);
        assert_close(rw_line_position_at_time(L, t), s, 0, 1e-6);
    }
    rw_line_free(L);
}

static void test_limits_and_curve_speed(void **state)
{
    (void)state;
    rw_line_section sec[3] = {{RW_LINE_STRAIGHT, 600, 0, 0, 0, 0, 0, 0},
                              {RW_LINE_CURVE, 100, 50, RW_LINE_LEFT, 0, 0, 0, 0},
                              {RW_LINE_STRAIGHT, 600, 0, 0, 0, 0, 0, 0}};
    rw_line_limit lim[1] = {{1000, 1300, 20 * KMH}};
    rw_line_speed_params sp;
    memset(&sp, 0, sizeof sp);
    sp.mode = RW_LINE_SPEED_STATIONS;
    sp.max_speed = 60 * KMH;
    sp.acceleration = 1;
    sp.deceleration = 1;
    sp.curve_lateral_acceleration = 0.5;
    sp.start_speed = 60 * KMH;
    sp.limits = lim;
    sp.nlimits = 1;
    sp.grid = 1;
    rw_line *L = build(sec, 3, &sp);
    double vc = sqrt(0.5 * 50);   /* curve limit without cant */
    assert_close(rw_line_speed(L, 650), vc, 1e-9, 0);
    /* braking ahead of the curve from 60 km/h at 1 m/s^2 */
    double v0 = 60 * KMH, sb = 600 - (v0 * v0 - vc * vc) / 2;
    assert_close(rw_line_speed(L, sb - 20), v0, 1e-9, 0);
    assert_close(rw_line_speed(L, 590), sqrt(vc * vc + 2 * 10), 1e-6, 0);
    assert_close(rw_line_speed(L, 1100), 20 * KMH, 1e-9, 0);
    assert_true(rw_line_speed(L, 999) < 20 * KMH + 0.5);
    rw_line_free(L);
}

static void test_friction_and_features(void **state)
{
    (void)state;
    rw_line_section sec[2] = {{RW_LINE_STRAIGHT, 100, 0, 0, 0, 0, 0, 0},
                              {RW_LINE_CURVE, 100, 100, RW_LINE_LEFT, 0, 0, 0.35, 0.25}};
    rw_line_zone_friction z[1] = {{150, 160, 0, 0.1}};
    rw_line_feature f[1] = {{RW_LINE_CROSSING, 40, 2, 1, RW_LINE_BOTH, NULL}};
    rw_line_params p;
    memset(&p, 0, sizeof p);
    p.sections = sec;
    p.nsections = 2;
    p.mu_tread = 0.45;
    p.mu_flange = 0.4;
    p.flange_angle = 25 * M_PI / 180;
    p.zones = z;
    p.nzones = 1;
    p.features = f;
    p.nfeatures = 1;
    p.speed.mode = RW_LINE_SPEED_CONSTANT;
    p.speed.max_speed = 5;
    p.speed.grid = 1;
    rw_line *L = NULL;
    assert_int_equal(rw_line_new(&L, &p), 0);
    assert_close(rw_line_friction(L, 50, RW_LINE_TREAD), 0.45, 0, 1e-15);
    assert_close(rw_line_friction(L, 50, RW_LINE_FLANGE), 0.4, 0, 1e-15);
    assert_close(rw_line_friction(L, 120, RW_LINE_TREAD), 0.35, 0, 1e-15);
    assert_close(rw_line_friction(L, 120, RW_LINE_FLANGE), 0.25, 0, 1e-15);
    assert_close(rw_line_friction(L, 155, RW_LINE_FLANGE), 0.1, 0, 1e-15);   /* lubricated */
    assert_close(rw_line_friction(L, 155, RW_LINE_TREAD), 0.35, 0, 1e-15);
    assert_int_equal(rw_line_zone_of_angle(L, 0.05), RW_LINE_TREAD);
    assert_int_equal(rw_line_zone_of_angle(L, 1.1), RW_LINE_FLANGE);
    assert_null(rw_line_feature_at(L, 39.9));
    assert_non_null(rw_line_feature_at(L, 40.5));
    assert_true(rw_line_feature_at(L, 41.5)->flange_tip);
    assert_null(rw_line_feature_at(L, 42.0));
    /* the feature [40, 42): share of a sample interval it covers, by hand */
    const rw_line_feature *ft = NULL;
    assert_close(rw_line_tip_cover(L, 39.0, 39.5, &ft), 0.0, 0, 0);
    assert_null(ft);
    assert_close(rw_line_tip_cover(L, 39.75, 40.25, &ft), 0.5, 0, 1e-12);
    assert_non_null(ft);
    assert_close(rw_line_tip_cover(L, 40.5, 41.0, &ft), 1.0, 0, 1e-12);
    assert_close(rw_line_tip_cover(L, 41.9, 42.4, &ft), 0.2, 0, 1e-12);
    assert_close(rw_line_tip_cover(L, 39.0, 43.0, &ft), 0.5, 0, 1e-12);
    rw_line_free(L);
    f[0].flange_tip = 0; /* a crossing run on the flange: no tip running to split */
    assert_int_equal(rw_line_new(&L, &p), 0);
    assert_close(rw_line_tip_cover(L, 40.5, 41.0, &ft), 0.0, 0, 0);
    assert_null(ft);
    rw_line_free(L);
}

static void test_csv_speed(void **state)
{
    (void)state;
    char dir[256], path[300];
    assert_int_equal(rw_test_mkdtemp(dir, sizeof dir), 0);
    snprintf(path, sizeof path, "%s/speed.csv", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "# distance, speed\ndistance_m,speed_kmh\n0, 0\n100, 36\n200, 36\n300, 18\n");
    fclose(f);
    rw_line_section sec[1] = {{RW_LINE_STRAIGHT, 300, 0, 0, 0, 0, 0, 0}};
    rw_line_speed_params sp;
    memset(&sp, 0, sizeof sp);
    sp.mode = RW_LINE_SPEED_CSV;
    sp.csv = path;
    sp.grid = 1;
    rw_line *L = build(sec, 1, &sp);
    assert_close(rw_line_speed(L, 150), 10, 1e-12, 0);
    assert_close(rw_line_speed(L, 250), 7.5, 1e-9, 0);
    /* a recorded speed profile has no return trip */
    rw_line *R = NULL;
    assert_int_equal(rw_line_new_reversed(&R, L), RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "csv"));
    assert_null(R);
    rw_line_free(L);
    /* a bad row is reported with its line number */
    f = fopen(path, "w");
    fprintf(f, "0, 0\n100, x\n");
    fclose(f);
    rw_line_params p;
    memset(&p, 0, sizeof p);
    p.sections = sec;
    p.nsections = 1;
    p.speed = sp;
    assert_int_equal(rw_line_new(&L, &p), RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), ":2:"));
    /* distances that do not increase, and a negative speed, name their line */
    const char *bad[] = {"# s, v\n0, 0\n100, 36\n100, 36\n", "distance_m,speed_kmh\n0, 0\n\n100, -1\n"};
    const char *what[] = {"increase", ">= 0"};
    for (int k = 0; k < 2; k++) {
        f = fopen(path, "w");
        fputs(bad[k], f);
        fclose(f);
        assert_int_equal(rw_line_new(&L, &p), RW_EINPUT);
        assert_non_null(strstr(rw_error_message(), ":4:"));
        assert_non_null(strstr(rw_error_message(), what[k]));
    }
    rw_test_rmtree(dir);
}

static void test_bad_inputs(void **state)
{
    (void)state;
    rw_line_section sec[1] = {{RW_LINE_CURVE, 100, 0, 0, 0, 0, 0, 0}};
    rw_line_params p;
    memset(&p, 0, sizeof p);
    p.sections = sec;
    p.nsections = 1;
    rw_line *L = NULL;
    assert_int_equal(rw_line_new(&L, &p), RW_EINPUT);
    assert_null(L);
    sec[0].radius = 100;
    rw_line_station st[1] = {{NULL, 150, 10}};
    p.speed.mode = RW_LINE_SPEED_STATIONS;
    p.speed.stations = st;
    p.speed.nstations = 1;
    assert_int_equal(rw_line_new(&L, &p), RW_EINPUT);
    rw_line_free(NULL);
}

/* every line data file loads; Florence matches the public figures */
static void test_data_files(void **state)
{
    (void)state;
    const char *files[] = {"data/lines/florence_t1.yaml", "data/lines/bhubaneswar_cuttack.yaml",
                           "data/lines/wuhan_guangzhou.yaml", "data/lines/metro_12_8km.yaml",
                           "data/lines/vietnam_r5000.yaml"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        rw_line *L = NULL;
        int rc = rw_line_load(&L, files[i], NULL, 0);
        if (rc < 0)
            fail_msg("%s: %s", files[i], rw_error_message());
        assert_true(rw_line_length(L) > 0);
        rw_line_free(L);
    }
    rw_line *L = NULL;
    assert_int_equal(rw_line_load(&L, "data/lines/florence_t1.yaml", NULL, 0), 0);
    assert_close(rw_line_length(L), 7400, 1e-9, 0);   /* CASES.md: 7.4 km */
    assert_int_equal(rw_line_get_params(L)->speed.nstations, 14);
    double vc = 3.6 * rw_line_length(L) / rw_line_total_time(L);
    printf("Florence T1: commercial speed %.2f km/h (public: about 19 km/h)\n", vc);
    assert_close(vc, 19.0, 0.1, 0);
    rw_line_free(L);
    assert_int_equal(rw_line_load(&L, "data/lines/bhubaneswar_cuttack.yaml", NULL, 0), 0);
    double sh[3];
    rw_line_statistics(L, sh);
    printf("Bhubaneswar-Cuttack: %.1f km, %.2f / %.2f / %.2f %% straight / transition / curve\n",
           rw_line_length(L) / 1e3, 100 * sh[0], 100 * sh[1], 100 * sh[2]);
    assert_close(rw_line_length(L), 27900, 1e-6, 0);   /* 001 §3.2 */
    assert_close(sh[0], 0.694, 0, 0.005);
    assert_close(sh[1], 0.149, 0, 0.005);
    assert_close(sh[2], 0.1565, 0, 0.005);
    rw_line_free(L);
}

/* The return trip: the line read backwards (curvature, cant, friction, features at
 * L - s), the speed profile computed anew from the mirrored stations; twice reversed
 * is the line itself; a csv speed profile has no return trip. */
static void test_reversed(void **state)
{
    (void)state;
    rw_line *F = NULL, *R = NULL, *RR = NULL;
    assert_int_equal(rw_line_load(&F, "data/lines/florence_t1.yaml", NULL, 0), 0);
    assert_int_equal(rw_line_new_reversed(&R, F), 0);
    assert_int_equal(rw_line_new_reversed(&RR, R), 0);
    double L = rw_line_length(F);
    assert_close(rw_line_length(R), L, 1e-12, 0);
    const rw_line_params *pf = rw_line_get_params(F), *pr = rw_line_get_params(R);
    assert_int_equal(pr->speed.nstations, pf->speed.nstations);
    for (size_t i = 0; i < pf->speed.nstations; i++)
        assert_close(pr->speed.stations[i].position, L - pf->speed.stations[pf->speed.nstations - 1 - i].position,
                     0, 1e-9);
    for (double s = 0.5; s < L; s += 7.3) {
        /* inside sections (the ends are where one-sided values differ) */
        assert_close(rw_line_curvature(R, L - s), rw_line_curvature(F, s), 0, 1e-12);
        assert_close(rw_line_cant(R, L - s), rw_line_cant(F, s), 0, 1e-12);
        assert_close(rw_line_friction(R, L - s, RW_LINE_FLANGE), rw_line_friction(F, s, RW_LINE_FLANGE), 0, 0);
        assert_int_equal(rw_line_feature_at(R, L - s) != NULL, rw_line_feature_at(F, s) != NULL);
        assert_close(rw_line_speed(RR, s), rw_line_speed(F, s), 0, 1e-9);
        assert_close(rw_line_curvature(RR, s), rw_line_curvature(F, s), 0, 1e-12);
    }
    /* the return trip runs from the last station to the first in the same time when
       acceleration and braking are equal; here they are not, and it differs */
    printf("Florence T1: running time out %.1f s, back %.1f s\n", rw_line_running_time(F), rw_line_running_time(R));
    assert_close(rw_line_running_time(RR), rw_line_running_time(F), 1e-9, 0);
    rw_line_free(F);
    rw_line_free(R);
    rw_line_free(RR);
    /* a line symmetric about its middle with equal acceleration and braking is its own return trip */
    rw_line_section sec[] = {{.type = RW_LINE_STRAIGHT, .length = 100},
                             {.type = RW_LINE_TRANSITION, .length = 20},
                             {.type = RW_LINE_CURVE, .length = 60, .radius = 50, .direction = RW_LINE_RIGHT, .cant = 0.05},
                             {.type = RW_LINE_TRANSITION, .length = 20},
                             {.type = RW_LINE_STRAIGHT, .length = 100}};
    rw_line_station st[] = {{NULL, 0, 20}, {NULL, 300, 20}};
    rw_line_speed_params sp = {.mode = RW_LINE_SPEED_STATIONS, .max_speed = 40 * KMH, .acceleration = 1.1,
                               .deceleration = 1.1, .stations = st, .nstations = 2, .grid = 0.5};
    F = build(sec, 5, &sp);
    assert_int_equal(rw_line_new_reversed(&R, F), 0);
    for (double s = 0; s <= 300; s += 0.5) {
        assert_close(rw_line_curvature(R, s), rw_line_curvature(F, s), 0, 1e-15);
        assert_close(rw_line_speed(R, s), rw_line_speed(F, s), 0, 1e-12);
        assert_close(rw_line_acceleration(R, s), rw_line_acceleration(F, s), 0, 1e-12);
    }
    rw_line_free(R);
    rw_line_free(F);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clothoid),
        cmocka_unit_test(test_jump_and_reverse_curve),
        cmocka_unit_test(test_station_speed_profile),
        cmocka_unit_test(test_limits_and_curve_speed),
        cmocka_unit_test(test_friction_and_features),
        cmocka_unit_test(test_csv_speed),
        cmocka_unit_test(test_bad_inputs),
        cmocka_unit_test(test_data_files),
        cmocka_unit_test(test_reversed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
