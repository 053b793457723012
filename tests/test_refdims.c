/* Tests for reference dimensions: a manufactured profile worked out by hand, the
 * S1002 nominal values (EN 15313), the Florence Table 5 tram wheel, the CLI. */
#include "rw_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "railwear/error.h"
#include "railwear/profgen.h"
#include "railwear/profile.h"
#include "railwear/refdims.h"

#define MM 1e-3

/* Wheel (mm): back flank slope -1 from the inner face (y = -70) to a R5 tip centred at
 * (-55, -25), front flank slope +1, flat tread z = 0 to y = 50.  c = 5/sqrt(2). */
static rw_profile *manufactured(void)
{
    static double y[6000], z[6000];
    const double c = 5.0 / sqrt(2.0), h = 0.05;
    size_t n = 0;
    double yb = -55.0 - c, zb = -25.0 - c, ya = -55.0 + c, za = -25.0 - c, y0 = 2 * c - 30.0;
    for (double t = -70.0; t < yb - 1e-9; t += h) {
        y[n] = t;
        z[n++] = zb - (t - yb);
    }
    for (int k = 0; k <= 100; k++) {
        double a = 1.25 * M_PI + 0.5 * M_PI * k / 100.0;
        y[n] = -55.0 + 5.0 * cos(a);
        z[n++] = -25.0 + 5.0 * sin(a);
    }
    for (double t = ya + h; t < y0 - 1e-9; t += h) {
        y[n] = t;
        z[n++] = za + (t - ya);
    }
    for (double t = y0; t <= 50.0 + 1e-9; t += h) {
        y[n] = t;
        z[n++] = 0.0;
    }
    for (size_t i = 0; i < n; i++) {
        y[i] *= MM;
        z[i] *= MM;
    }
    rw_profile *p = NULL;
    assert_int_equal(rw_profile_new_from_points(&p, y, z, n, RW_PROFILE_WHEEL, 0.0), 0);
    return p;
}

/* Wheel (mm) of two straight pieces: a flank of `deg` degrees for y in [-15, 0], a flat
 * tread for y in [0, 40]; the zone at a point depends only on the slope there. */
static rw_profile *two_slopes(double deg)
{
    static double y[600], z[600];
    size_t n = 0;
    double t = tan(deg * M_PI / 180.0);
    for (double q = -15.0; q <= 40.0 + 1e-9; q += 0.1) {
        y[n] = q * MM;
        z[n++] = (q < 0 ? t * q : 0.0) * MM;
    }
    rw_profile *p = NULL;
    assert_int_equal(rw_profile_new_from_points(&p, y, z, n, RW_PROFILE_WHEEL, 0.0), 0);
    return p;
}

static int zone_at(const rw_profile *p, double vertex_y, double y_mm)
{
    double s;
    assert_int_equal(rw_profile_arc_at_y(p, y_mm * MM, &s), 0);
    return rw_refdims_wheel_zone(p, vertex_y, s);
}

/* The zones by their definition: steeper than 45 degrees flange, 10..45 degrees on the
 * flange side flange root, within 3 mm of the vertex flange tip, tread elsewhere. */
static void test_zones_by_slope(void **state)
{
    (void)state;
    rw_profile *steep = two_slopes(60.0), *root = two_slopes(20.0), *flat = two_slopes(5.0);
    assert_int_equal(zone_at(steep, NAN, -8.0), RW_REFDIMS_ZONE_FLANGE);
    assert_int_equal(zone_at(steep, NAN, 20.0), RW_REFDIMS_ZONE_TREAD);
    assert_int_equal(zone_at(root, NAN, -8.0), RW_REFDIMS_ZONE_FLANGE_ROOT);
    assert_int_equal(zone_at(flat, NAN, -8.0), RW_REFDIMS_ZONE_TREAD);
    /* the tip goes by the lateral distance to the vertex only: 2.5 mm in, 3.5 mm out */
    assert_int_equal(zone_at(flat, -10.5 * MM, -8.0), RW_REFDIMS_ZONE_FLANGE_TIP);
    assert_int_equal(zone_at(steep, -4.5 * MM, -8.0), RW_REFDIMS_ZONE_FLANGE);
    rw_profile_free(steep);
    rw_profile_free(root);
    rw_profile_free(flat);
    /* the manufactured wheel: the vertex of its R5 tip, 41 degrees on the arc 3.3 mm
     * from the vertex (flange side), the flat tread */
    rw_profile *p = manufactured();
    rw_refdims d;
    assert_int_equal(rw_refdims_compute(&d, p), 0);
    assert_int_equal(zone_at(p, d.vertex_y, -55.0), RW_REFDIMS_ZONE_FLANGE_TIP);
    assert_int_equal(zone_at(p, d.vertex_y, -51.7), RW_REFDIMS_ZONE_FLANGE_ROOT);
    assert_int_equal(zone_at(p, d.vertex_y, 20.0), RW_REFDIMS_ZONE_TREAD);
    rw_profile_free(p);
    assert_string_equal(rw_refdims_zone_name(RW_REFDIMS_ZONE_TREAD), "tread");
    assert_string_equal(rw_refdims_zone_name(RW_REFDIMS_ZONE_FLANGE_ROOT), "flange_root");
    assert_string_equal(rw_refdims_zone_name(RW_REFDIMS_ZONE_FLANGE), "flange");
    assert_string_equal(rw_refdims_zone_name(RW_REFDIMS_ZONE_FLANGE_TIP), "flange_tip");
    assert_string_equal(rw_refdims_zone_name(-1), "none");
    assert_string_equal(rw_refdims_zone_name(RW_REFDIMS_NZONES), "none");
}

static void test_manufactured_by_hand(void **state)
{
    (void)state;
    rw_profile *p = manufactured();
    rw_refdims d;
    const double c = 5.0 / sqrt(2.0);
    assert_int_equal(rw_refdims_compute(&d, p), 0); /* inner face 70 mm by default */
    assert_close(d.vertex_y, -55.0 * MM, 0.0, 1e-3 * MM);
    assert_close(d.vertex_z, -30.0 * MM, 0.0, 1e-4 * MM);
    assert_close(d.Sh, 30.0 * MM, 0.0, 1e-3 * MM);
    assert_close(d.Sd, (30.0 + 2 * c) * MM, 0.0, 1e-3 * MM);  /* 37.0711 */
    assert_close(d.qR, 18.0 * MM, 0.0, 1e-3 * MM);
    assert_close(d.Hb, (34.0 - 2 * c) * MM, 0.0, 1e-3 * MM);  /* 26.9289 */
    assert_close(d.Lbe, 34.0 * MM, 0.0, 1e-3 * MM);
    assert_close(d.Qr, (22.0 - 2 * c) * MM, 0.0, 1e-3 * MM);  /* 14.9289 */
    /* moving the inner face 4 mm outwards moves both reference points with it */
    assert_int_equal(rw_refdims_compute_at(&d, p, 0.074), 0);
    assert_close(d.Sd, (34.0 + 2 * c) * MM, 0.0, 1e-3 * MM);
    rw_profile_free(p);
}

static void test_not_applicable(void **state)
{
    (void)state;
    /* flangeless cone: no vertex, everything NaN */
    double y[50], z[50];
    for (int i = 0; i < 50; i++) {
        y[i] = (-70.0 + 2.6 * i) * MM;
        z[i] = y[i] / 40.0;
    }
    rw_profile *p = NULL;
    rw_refdims d;
    assert_int_equal(rw_profile_new_from_points(&p, y, z, 50, RW_PROFILE_WHEEL, 0.0), 0);
    assert_int_equal(rw_refdims_compute(&d, p), 0);
    assert_true(isnan(d.Sh) && isnan(d.Sd) && isnan(d.qR) && isnan(d.Hb) && isnan(d.Lbe) &&
                isnan(d.Qr));
    rw_profile_free(p);
    /* a rail is not a wheel */
    for (int i = 0; i < 50; i++)
        z[i] = -y[i] * y[i] / 0.6;
    assert_int_equal(rw_profile_new_from_points(&p, y, z, 50, RW_PROFILE_RAIL, 0.0), 0);
    assert_int_equal(rw_refdims_compute(&d, p), RW_EINPUT);
    assert_true(isnan(d.Sh) && isnan(d.Qr));
    rw_profile_free(p);
    /* a flange lower than 10 mm: heights exist, the 10 mm thickness points do not */
    double yy[400], zz[400];
    for (int i = 0; i < 400; i++) { /* shallow V flange 6 mm high at y = -55 */
        yy[i] = (-70.0 + 120.0 * i / 399.0) * MM;
        double t = yy[i] / MM;
        zz[i] = t < -55.0 ? -6.0 + (-55.0 - t) * 0.4 : (t < -40.0 ? -6.0 + (t + 55.0) * 0.4 : 0.0);
        zz[i] *= MM;
    }
    assert_int_equal(rw_profile_new_from_points(&p, yy, zz, 400, RW_PROFILE_WHEEL, 0.0), 0);
    assert_int_equal(rw_refdims_compute(&d, p), 0);
    assert_close(d.Sh, 6.0 * MM, 0.0, 0.05 * MM);
    assert_true(isnan(d.Sd) && isnan(d.qR) && isnan(d.Lbe) && isnan(d.Qr));
    assert_true(isfinite(d.Hb));
    rw_profile_free(p);
    /* a 1.5 mm ridge is not a flange (the 2 mm slope-quota point would not exist) */
    for (int i = 0; i < 400; i++) {
        double t = yy[i] / MM;
        zz[i] = (t < -55.0 ? -1.5 + (-55.0 - t) * 0.1 : (t < -40.0 ? -1.5 + (t + 55.0) * 0.1 : 0.0)) * MM;
    }
    assert_int_equal(rw_profile_new_from_points(&p, yy, zz, 400, RW_PROFILE_WHEEL, 0.0), 0);
    assert_int_equal(rw_refdims_compute(&d, p), 0);
    assert_true(isnan(d.Sh) && isnan(d.Hb));
    rw_profile_free(p);
}

static void check_s1002(const rw_profile *p, const char *what)
{
    rw_refdims d;
    assert_int_equal(rw_refdims_compute(&d, p), 0);
    print_message("%s: Sh %.4f  Sd %.4f  qR %.4f  Hb %.4f  Lbe %.4f  Qr %.4f mm\n", what,
                  d.Sh / MM, d.Sd / MM, d.qR / MM, d.Hb / MM, d.Lbe / MM, d.Qr / MM);
    /* EN 15313 nominal S1002: Sh 28, Sd 32.5, qR 10.8 mm (the standard rounds qR to
     * 0.1 mm; the analytic sections give 10.794): tolerance 0.01 mm */
    assert_close(d.Sh, 28.0 * MM, 0.0, 0.01 * MM);
    assert_close(d.Sd, 32.5 * MM, 0.0, 0.01 * MM);
    assert_close(d.qR, 10.8 * MM, 0.0, 0.01 * MM);
}

static void test_s1002_nominal(void **state)
{
    (void)state;
    rw_profile *p = NULL;
    assert_int_equal(rw_profgen_by_name(&p, "s1002"), 0);
    check_s1002(p, "S1002 generated");
    rw_profile_free(p);
    const char *ref = rw_test_reference_path("profiles/CONTACT_MBench_S1002_v3.prw");
    assert_int_equal(rw_profile_load(&p, ref, RW_PROFILE_AUTO), 0);
    check_s1002(p, "S1002 MBench .prw");
    rw_profile_free(p);
}

static void test_sirio_table5(void **state)
{
    (void)state;
    rw_profile *p = NULL;
    rw_refdims d;
    assert_int_equal(rw_profgen_by_name(&p, "sirio_tram_wheel"), 0);
    assert_close(rw_profile_inner_face(p), 0.044, 0.0, 1e-15);
    assert_int_equal(rw_refdims_compute(&d, p), 0);
    print_message("Sirio tram wheel: Hb %.4f  Lbe %.4f  Qr %.4f mm (Table 5, 0 km: 18.83 20.43 "
                  "1.76); Sh %.3f Sd %.3f qR %.3f\n", d.Hb / MM, d.Lbe / MM, d.Qr / MM,
                  d.Sh / MM, d.Sd / MM, d.qR / MM);
    /* 004 Table 5, leading axle left wheel at 0 km */
    assert_close(d.Hb, 18.83 * MM, 0.0, 0.02 * MM);
    assert_close(d.Lbe, 20.43 * MM, 0.0, 0.02 * MM);
    assert_close(d.Qr, 1.76 * MM, 0.0, 0.02 * MM);
    /* 84 mm wide: from the internal face (-44) to the outer face (+40) */
    double a, b;
    rw_profile_y_range(p, &a, &b);
    assert_true(a >= -0.044 - 1e-12);
    assert_close(b, 0.040, 0.0, 1e-12);
    rw_profile_free(p);
}

static void test_tram_solver_table5(void **state)
{
    (void)state;
    /* every row of 004 Table 5 (km -> Hb, Lbe, Qr mm) is reachable by the flange model */
    static const double t5[5][4] = {{0, 18.83, 20.43, 1.76},     {15684, 18.71, 20.08, 1.78},
                                    {35387, 18.57, 19.92, 1.64}, {52386, 18.52, 19.88, 1.74},
                                    {70156, 18.39, 19.87, 1.82}};
    for (int k = 0; k < 5; k++) {
        rw_tram_wheel_params prm = rw_tram_wheel_params_default();
        rw_profile *p = NULL;
        rw_refdims d;
        assert_int_equal(rw_profgen_tram_wheel_solve(&p, &prm, t5[k][1] * MM, t5[k][2] * MM,
                                                     t5[k][3] * MM, 2e-6), 0);
        assert_int_equal(rw_refdims_compute(&d, p), 0);
        print_message("Table 5 at %6.0f km: height %.3f mm, thickness %.3f mm, flank %.2f deg, "
                      "tip R %.1f mm -> Hb %.3f Lbe %.3f Qr %.3f\n", t5[k][0],
                      prm.flange_height / MM, prm.flange_thick / MM,
                      prm.flank_angle * 180.0 / M_PI, prm.tip_radius / MM, d.Hb / MM,
                      d.Lbe / MM, d.Qr / MM);
        assert_close(d.Hb, t5[k][1] * MM, 0.0, 0.02 * MM);
        assert_close(d.Lbe, t5[k][2] * MM, 0.0, 0.02 * MM);
        assert_close(d.Qr, t5[k][3] * MM, 0.0, 0.02 * MM);
        rw_profile_free(p);
    }
    /* impossible parameters are refused, not drawn */
    rw_tram_wheel_params bad = rw_tram_wheel_params_default();
    bad.flank_angle = 0.1;
    rw_profile *p = NULL;
    assert_int_equal(rw_profgen_tram_wheel(&p, &bad), RW_EINPUT);
    assert_null(p);
}

static void test_cli_json(void **state)
{
    (void)state;
    const char *ref = rw_test_reference_path("profiles/CONTACT_MBench_S1002_v3.prw");
    const char *exe = rw_test_railwear();
    if (access(exe, X_OK) != 0)
        fail_msg("railwear executable '%s' is not there (make builds it; RW_RAILWEAR names another)", exe);
    char cmd[2048], buf[4096];
    snprintf(cmd, sizeof cmd, "'%s' profile '%s' --json", exe, ref);
    FILE *fp = popen(cmd, "r");
    assert_non_null(fp);
    size_t n = fread(buf, 1, sizeof buf - 1, fp);
    buf[n] = '\0';
    assert_int_equal(pclose(fp), 0);
    const char *keys[6] = {"\"Sh\": ", "\"Sd\": ", "\"qR\": ", "\"Hb\": ", "\"Lbe\": ", "\"Qr\": "};
    double want[3] = {28.0, 32.5, 10.8};
    for (int k = 0; k < 6; k++) {
        const char *q = strstr(buf, keys[k]);
        assert_non_null(q);
        if (k < 3)
            assert_close(strtod(q + strlen(keys[k]), NULL), want[k], 0.0, 0.01);
    }
    /* a rail: every key null */
    snprintf(cmd, sizeof cmd, "'%s' profile '%s' --json",
             exe, rw_test_reference_path("profiles/CONTACT_MBench_UIC60_v3.prr"));
    fp = popen(cmd, "r");
    assert_non_null(fp);
    n = fread(buf, 1, sizeof buf - 1, fp);
    buf[n] = '\0';
    assert_int_equal(pclose(fp), 0);
    assert_non_null(strstr(buf, "\"Sh\": null"));
    assert_non_null(strstr(buf, "\"Qr\": null"));
}

int main(void)
{
    rw_error_init_gsl();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_manufactured_by_hand),
        cmocka_unit_test(test_zones_by_slope),
        cmocka_unit_test(test_not_applicable),
        cmocka_unit_test(test_s1002_nominal),
        cmocka_unit_test(test_sirio_table5),
        cmocka_unit_test(test_tram_solver_table5),
        cmocka_unit_test(test_cli_json),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
