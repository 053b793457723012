/* Tests for the Hertz normal contact: reference table of m, n (hertz_mn.txt),
 * the circular closed form, CONTACT's printed semi-axes, and the helpers. */
#include "rw_test_support.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/hertz.h"

#define EST 1.0e11 /* contact modulus used where only ratios matter, Pa */

/* a = m rho, b = n rho with rho = (3N/(4E*(A+B)))^(1/3) (hertz_mn.txt header). */
static double rho_of(double N, double A, double B, double Estar)
{
    return cbrt(3.0 * N / (4.0 * Estar * (A + B)));
}

static void test_reference_table(void **state)
{
    (void)state;
    const char *path = rw_test_reference_path("hertz_mn.txt");
    FILE *fp = fopen(path, "r");
    assert_non_null(fp);
    char line[512];
    int rows = 0;
    double worst_tab = 0.0, worst_calc = 0.0;
    while (fgets(line, sizeof line, fp)) {
        double th, mt, nt, mc, nc, ba, e;
        if (line[0] == '#')
            continue;
        if (sscanf(line, "%lf %lf %lf | %lf %lf %lf %lf", &th, &mt, &nt, &mc, &nc, &ba, &e) != 7)
            continue;
        /* file: A = lateral, B = rolling; cos(theta) = (A - B)/(A + B); take A + B = 2 1/m */
        double c = cos(th * M_PI / 180.0);
        double Alat = 1.0 + c, Broll = 1.0 - c;
        rw_hertz h;
        assert_int_equal(rw_hertz_solve(&h, 1.0e5, Broll, Alat, EST), 0);
        double rho = rho_of(1.0e5, Broll, Alat, EST);
        double m = h.a / rho, n = h.b / rho;
        /* the independent AGM computation printed in the file: 4-5 digits */
        assert_close(m, mc, 2e-4, 0.0);
        assert_close(n, nc, 6e-4, 0.0);
        worst_calc = fmax(worst_calc, fmax(fabs(m / mc - 1), fabs(n / nc - 1)));
        /* the published table: <= 0.5 % from theta = 1 deg (0.7 % at 0.5 deg, file header) */
        double tol = th >= 1.0 ? 5e-3 : 8e-3;
        assert_close(m, mt, tol, 0.0);
        assert_close(n, nt, tol, 0.0);
        if (th >= 1.0)
            worst_tab = fmax(worst_tab, fmax(fabs(m / mt - 1), fabs(n / nt - 1)));
        rows++;
    }
    fclose(fp);
    assert_int_equal(rows, 23);
    print_message("hertz: max rel. dev. vs table (theta >= 1 deg) %.2e, vs AGM calc %.2e\n",
                  worst_tab, worst_calc);
}

static void test_reference_ratios(void **state)
{
    (void)state;
    /* "Extra computed points" of hertz_mn.txt: B/A, b/a, m, n */
    static const double pts[][4] = {
        { 1.0, 1.00000, 1.00000, 1.00000 }, { 1.5, 0.76330, 1.14979, 0.87764 },
        { 2.0, 0.63060, 1.27582, 0.80453 }, { 3.0, 0.48263, 1.48582, 0.71710 },
        { 5.0, 0.34600, 1.81294, 0.62728 }, { 10.0, 0.22225, 2.39048, 0.53128 },
        { 20.0, 0.14433, 3.15704, 0.45565 }, { 50.0, 0.08284, 4.54427, 0.37646 },
        { 100.0, 0.05498, 5.96069, 0.32774 },
    };
    for (size_t i = 0; i < sizeof pts / sizeof pts[0]; i++) {
        double r = pts[i][0];
        /* larger curvature lateral: major axis along x */
        rw_hertz h;
        assert_int_equal(rw_hertz_solve(&h, 2.0e4, 1.0, r, EST), 0);
        double rho = rho_of(2.0e4, 1.0, r, EST);
        assert_close(h.b / h.a, pts[i][1], 2e-5, 1e-5);
        assert_close(h.a / rho, pts[i][2], 2e-5, 0.0);
        assert_close(h.b / rho, pts[i][3], 2e-5, 0.0);
        /* swapped: major axis along y */
        assert_int_equal(rw_hertz_solve(&h, 2.0e4, r, 1.0, EST), 0);
        assert_close(h.a / h.b, pts[i][1], 2e-5, 1e-5);
    }
}

static void test_circle_closed_form(void **state)
{
    (void)state;
    /* sphere of radius R on a plane: A = B = 1/(2R);
     * a^3 = 3NR/(4E*), delta = a^2/R, p0 = 3N/(2 pi a^2), N = (4/3) E* sqrt(R) delta^1.5 */
    double R = 0.46, N = 80e3, Es = 1.15e11;
    rw_hertz h;
    assert_int_equal(rw_hertz_solve(&h, N, 0.5 / R, 0.5 / R, Es), 0);
    double a = cbrt(3.0 * N * R / (4.0 * Es));
    assert_close(h.a, a, 1e-12, 0.0);
    assert_close(h.b, a, 1e-12, 0.0);
    assert_close(h.delta, a * a / R, 1e-12, 0.0);
    assert_close(h.p0, 3.0 * N / (2.0 * M_PI * a * a), 1e-12, 0.0);
    assert_close(h.K, 4.0 / 3.0 * Es * sqrt(R), 1e-12, 0.0);
    assert_close(h.e, 0.0, 0.0, 1e-12);
    /* nearly circular: continuous through the series branch */
    rw_hertz h2;
    assert_int_equal(rw_hertz_solve_exact(&h2, N, 0.5 / R, 0.5 / R * (1 + 1e-9), Es), 0);
    assert_close(h2.a, a, 1e-8, 0.0);
    assert_int_equal(rw_hertz_solve(&h2, N, 0.5 / R, 0.5 / R * (1 + 1e-4), Es), 0);
    assert_close(sqrt(h2.a * h2.b), a * pow(1.0 + 0.5e-4, -1.0 / 3.0), 1e-7, 0.0);
}

static void test_contact_case(void **state)
{
    (void)state;
    /* CONTACT tractcurv case 1 (fastsim_vs_exact.txt T1): A1 = 0.8e-3, B1 = 0.2814e-3 1/mm,
     * FN = 106.7 kN, G = 82 GPa, nu = 0.28 -> AA = 6.304 mm, BB = 12.61 mm */
    rw_elastic el;
    assert_int_equal(rw_hertz_elastic_from_G(&el, 82e9, 0.28), 0);
    rw_hertz h;
    assert_int_equal(rw_hertz_solve(&h, 106.7e3, 0.8, 0.2814, el.Estar), 0);
    assert_close(h.a, 6.304e-3, 2e-4, 0.0);
    assert_close(h.b, 12.61e-3, 4e-4, 0.0);
    print_message("hertz: CONTACT case a = %.4f mm (6.304), b = %.4f mm (12.61), p0 = %.1f MPa\n",
                  h.a * 1e3, h.b * 1e3, h.p0 * 1e-6);
}

static void test_table_vs_root_find(void **state)
{
    (void)state;
    double worst = 0.0;
    for (double lr = 0.0; lr <= 6.5; lr += 0.0137) {
        double r = pow(10.0, lr);
        rw_hertz h, he;
        assert_int_equal(rw_hertz_solve(&h, 1e5, 1.0, r, EST), 0);
        assert_int_equal(rw_hertz_solve_exact(&he, 1e5, 1.0, r, EST), 0);
        double d = fmax(fabs(h.a / he.a - 1), fmax(fabs(h.b / he.b - 1), fabs(h.delta / he.delta - 1)));
        worst = fmax(worst, d);
        /* the defining equation of the eccentricity holds for the exact solve */
        double k = he.b / he.a, K = he.Kell, E = he.Eell;
        if (r > 1.01)
            assert_close((E / (k * k) - K) / (K - E), r, 1e-9, 0.0);
    }
    assert_true(worst < 1e-7);
    print_message("hertz: table vs root find, max rel. dev. %.2e (ratios 1 .. 3e6)\n", worst);
}

/* One shape, many loads: the semi-axes grow as N^(1/3) at a fixed ratio, the spring
 * constant of the unit load carries every other load (N = K delta^1.5), and the shape
 * agrees with the exact root find, on the tabulated range and beyond it (ratio 3e6). */
static void test_shape_many_loads(void **state)
{
    (void)state;
    const double ratios[] = {1.0, 2.7, 40.0, 3e6};
    for (size_t i = 0; i < sizeof ratios / sizeof ratios[0]; i++) {
        rw_hertz_shape sh;
        rw_hertz unit, h, he;
        assert_int_equal(rw_hertz_shape_of(&sh, 1.0, ratios[i], EST), 0);
        assert_int_equal(rw_hertz_solve_shape(&unit, 1.0, &sh), 0);
        assert_true(rw_hertz_shape_stiffness(&sh) == unit.K);
        for (double N = 1e2; N < 1e6; N *= 7.3) {
            assert_int_equal(rw_hertz_solve_shape(&h, N, &sh), 0);
            assert_int_equal(rw_hertz_solve_exact(&he, N, 1.0, ratios[i], EST), 0);
            assert_close(N, unit.K * pow(h.delta, 1.5), 1e-10, 0.0);
            assert_close(h.a, unit.a * cbrt(N), 1e-12, 0.0);
            assert_close(h.b / h.a, unit.b / unit.a, 1e-12, 0.0);
            assert_close(h.a, he.a, 1e-7, 0.0);
            assert_close(h.b, he.b, 1e-7, 0.0);
        }
    }
    rw_hertz_shape bad, sh0;
    assert_int_equal(rw_hertz_shape_of(&sh0, 1.0, 2.0, EST), 0);
    assert_int_equal(rw_hertz_shape_of(&bad, 0.0, 1.0, EST), RW_EINPUT);
    rw_hertz hb;
    assert_int_equal(rw_hertz_solve_shape(&hb, NAN, &sh0), RW_EINPUT);
}

static void test_spring(void **state)
{
    (void)state;
    double A = 0.9, B = 3.2, Es = 1.13e11, K;
    assert_int_equal(rw_hertz_stiffness(&K, A, B, Es), 0);
    for (double N = 1e3; N < 3e5; N *= 3.1) {
        rw_hertz h, h2;
        assert_int_equal(rw_hertz_solve(&h, N, A, B, Es), 0);
        assert_close(N, K * pow(h.delta, 1.5), 1e-10, 0.0);
        assert_int_equal(rw_hertz_from_approach(&h2, h.delta, A, B, Es), 0);
        assert_close(h2.a, h.a, 1e-10, 0.0);
        /* p0 pi a b = 3N/2 */
        assert_close(h.p0 * M_PI * h.a * h.b, 1.5 * N, 1e-12, 0.0);
    }
    rw_hertz z;
    assert_int_equal(rw_hertz_solve(&z, 0.0, A, B, Es), 0);
    assert_true(z.a == 0.0 && z.b == 0.0 && z.p0 == 0.0);
    assert_close(z.K, K, 1e-12, 0.0);
}

static void test_elastic(void **state)
{
    (void)state;
    rw_elastic e;
    double E = 2.1e11, nu = 0.3;
    assert_int_equal(rw_hertz_elastic(&e, E, nu, E, nu), 0);
    assert_close(e.Estar, E / (2.0 * (1.0 - nu * nu)), 1e-14, 0.0);
    assert_close(e.G, E / (2.0 * (1.0 + nu)), 1e-14, 0.0);
    assert_close(e.nu, nu, 1e-14, 0.0);
    rw_elastic g;
    assert_int_equal(rw_hertz_elastic_from_G(&g, e.G, nu), 0);
    assert_close(g.Estar, e.Estar, 1e-14, 0.0);
    /* different materials: symmetric, between the two */
    rw_elastic d1, d2;
    assert_int_equal(rw_hertz_elastic(&d1, 2.1e11, 0.3, 1.7e11, 0.26), 0);
    assert_int_equal(rw_hertz_elastic(&d2, 1.7e11, 0.26, 2.1e11, 0.3), 0);
    assert_close(d1.Estar, d2.Estar, 1e-15, 0.0);
    assert_close(d1.G, d2.G, 1e-15, 0.0);
    assert_true(d1.nu > 0.26 && d1.nu < 0.3);
    assert_close(1.0 / d1.Estar, (1 - 0.09) / 2.1e11 + (1 - 0.26 * 0.26) / 1.7e11, 1e-14, 0.0);
    assert_int_equal(rw_hertz_elastic(&d1, -1.0, 0.3, E, nu), RW_EINPUT);
    assert_int_equal(rw_hertz_elastic(&d1, E, 0.5, E, nu), RW_EINPUT);
}

static void test_curvatures(void **state)
{
    (void)state;
    double A, B;
    assert_int_equal(rw_hertz_curvatures(&A, &B, 0.46, INFINITY, 0.3, 0.0), 0);
    assert_close(A, 1.0 / 0.92, 1e-15, 0.0);
    assert_close(B, 1.0 / 0.6, 1e-15, 0.0);
    /* contact angle tilts the rolling-direction curvature by cos(delta) */
    assert_int_equal(rw_hertz_curvatures(&A, &B, 0.46, -0.5, 0.08, 0.6), 0);
    assert_close(A, cos(0.6) / 0.92, 1e-15, 0.0);
    assert_close(B, 0.5 * (1.0 / 0.08 - 1.0 / 0.5), 1e-15, 0.0);
    /* concave wheel tighter than the rail: conformal, refused */
    assert_int_equal(rw_hertz_curvatures(&A, &B, 0.46, -0.07, 0.08, 0.0), RW_EINPUT);
    assert_int_equal(rw_hertz_curvatures(&A, &B, -0.46, INFINITY, 0.3, 0.0), RW_EINPUT);
    assert_int_equal(rw_hertz_curvatures(&A, &B, 0.46, INFINITY, INFINITY, 0.0), RW_EINPUT);
}

/* HZ-P: the cut Hertz field carries N.  Independent check: a midpoint sum over the
 * widened ellipse of min(s p0 u, p_c) sqrt(1 - x^2 / (a s u)^2), u = sqrt(1 - eta^2),
 * against N = (2/3) pi a b p0; the limits s(1) = 1 and s^2 -> 8 / (3 pi qc) as qc -> 0
 * (every strip at p_c: N = (pi^2 / 4) p_c a b s^2). */
static void test_pressure_cut(void **state)
{
    (void)state;
    assert_close(rw_hertz_cut_load(1.0), 4.0 / 3.0, 1e-15, 0);
    double s;
    assert_int_equal(rw_hertz_cut_scale(1.0, &s), 0);
    assert_close(s, 1.0, 0, 0);
    assert_int_equal(rw_hertz_cut_scale(2.0, &s), 0);
    assert_close(s, 1.0, 0, 0);
    const double qcs[] = {0.9, 0.5, 0.2, 0.05};
    for (size_t k = 0; k < 4; k++) {
        double qc = qcs[k];
        assert_int_equal(rw_hertz_cut_scale(qc, &s), 0);
        const int n = 1200;
        double sumN = 0.0; /* a = b = p0 = 1 */
        for (int j = 0; j < n; j++) {
            double eta = (j + 0.5) / n * 2.0 - 1.0, u = sqrt(1.0 - eta * eta), pk = fmin(s * u, qc);
            double ha = s * u, dy = 2.0 * s / n;
            for (int i = 0; i < n; i++) {
                double x = ((i + 0.5) / n * 2.0 - 1.0) * ha;
                sumN += pk * sqrt(1.0 - x * x / (ha * ha)) * (2.0 * ha / n) * dy;
            }
        }
        print_message("cut at %.2f p0: s = %.6f, load %.6f of Hertz's\n", qc, s, sumN / (2.0 * M_PI / 3.0));
        assert_close(sumN, 2.0 * M_PI / 3.0, 2e-4, 0);
    }
    assert_int_equal(rw_hertz_cut_scale(1e-4, &s), 0);
    assert_close(s * s, 8.0 / (3.0 * M_PI * 1e-4), 0.01, 0);
    assert_int_equal(rw_hertz_cut_scale(0.0, &s), RW_EINPUT);
}

static void test_bad_input(void **state)
{
    (void)state;
    rw_hertz h;
    assert_int_equal(rw_hertz_solve(&h, -1.0, 1.0, 1.0, EST), RW_EINPUT);
    assert_int_equal(rw_hertz_solve(&h, 1.0, 0.0, 1.0, EST), RW_EINPUT);
    assert_int_equal(rw_hertz_solve(&h, 1.0, 1.0, NAN, EST), RW_EINPUT);
    assert_int_equal(rw_hertz_solve(&h, 1.0, 1.0, 1.0, 0.0), RW_EINPUT);
    assert_int_equal(rw_hertz_from_approach(&h, -1e-6, 1.0, 1.0, EST), RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "approach"));
}

int main(void)
{
    rw_error_init_gsl();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_table),   cmocka_unit_test(test_reference_ratios),
        cmocka_unit_test(test_circle_closed_form), cmocka_unit_test(test_contact_case),
        cmocka_unit_test(test_table_vs_root_find), cmocka_unit_test(test_spring),
        cmocka_unit_test(test_elastic),           cmocka_unit_test(test_curvatures),
        cmocka_unit_test(test_bad_input),         cmocka_unit_test(test_pressure_cut),
        cmocka_unit_test(test_shape_many_loads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
