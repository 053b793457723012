/* Tests for the bracketed root and minimum (roots.h). */
#include "rw_test_support.h"

#include <math.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/roots.h"

typedef struct counted {
    int calls;
    double last;     /* x of the last call */
    double fail_at;  /* an error where x exceeds this */
} counted;

/* x^2 - 2 or x^3 - 2 */
static int power_minus_2(counted *c, double x, double *f, int cube)
{
    c->calls++;
    c->last = x;
    if (x > c->fail_at)
        return RW_ERROR(RW_ENUMERIC, "beyond %g", c->fail_at);
    *f = cube ? x * x * x - 2 : x * x - 2;
    return 0;
}

static int square_minus_2(void *arg, double x, double *f)
{
    return power_minus_2(arg, x, f, 0);
}

static int cube_minus_2(void *arg, double x, double *f)
{
    return power_minus_2(arg, x, f, 1);
}

static int parabola(void *arg, double x, double *f)
{
    counted *c = arg;
    c->calls++;
    *f = (x - 0.3) * (x - 0.3) + 1;
    return 0;
}

static void test_root(void **state)
{
    (void)state;
    counted c = {0, NAN, INFINITY};
    rw_bracket_tol tol = {.xabs = 1e-14, .max_iter = 100};
    double x, f;
    assert_int_equal(rw_root_brent(square_minus_2, &c, 0, 3, &tol, &x, &f), RW_BRACKET_CONVERGED);
    assert_true(fabs(x - sqrt(2.0)) < 1e-13);
    assert_true(c.last == x); /* the last call is at the root */
    assert_true(f == x * x - 2);
    /* the residual tolerance stops earlier */
    counted c2 = {0, NAN, INFINITY};
    tol.ftol = 1e-3;
    assert_int_equal(rw_root_brent(square_minus_2, &c2, 0, 3, &tol, &x, &f), RW_BRACKET_CONVERGED);
    assert_true(fabs(f) <= 1e-3 && c2.calls < c.calls && c2.last == x);
}

static void test_root_outcomes(void **state)
{
    (void)state;
    counted c = {0, NAN, INFINITY};
    rw_bracket_tol tol = {.xabs = 1e-14, .max_iter = 2};
    double x, f;
    assert_int_equal(rw_root_brent(square_minus_2, &c, 0, 3, &tol, &x, &f), RW_BRACKET_MAXITER);
    assert_true(c.last == x && f == x * x - 2);
    assert_int_equal(rw_root_brent(square_minus_2, &c, 2, 3, &tol, &x, &f), RW_BRACKET_NONE);
    counted bad = {0, NAN, 2.5};
    assert_int_equal(rw_root_brent(square_minus_2, &bad, 0, 3, &tol, &x, &f), RW_ENUMERIC);
    assert_non_null(strstr(rw_error_message(), "beyond 2.5"));
    rw_error_clear();
}

static int cos_minus_x(void *arg, double x, double *f)
{
    counted *c = arg;
    c->calls++;
    c->last = x;
    *f = cos(x) - x;
    return 0;
}

/* Illinois: the cube root of 2 and the Dottie number (cos x = x, 0.739085133215160...),
 * to the residual tolerance asked for and, with that off, to the bracket width. */
static void test_illinois(void **state)
{
    (void)state;
    counted c = {0, NAN, INFINITY};
    rw_bracket_tol tol = {.ftol = 1e-12, .max_iter = 100};
    double x, f;
    assert_int_equal(rw_root_illinois(cube_minus_2, &c, 0, -2, 2, 6, &tol, &x, &f), RW_BRACKET_CONVERGED);
    assert_true(fabs(f) <= 1e-12 && f == x * x * x - 2 && c.last == x);
    assert_true(fabs(x - cbrt(2.0)) < 1e-12 / 4.7); /* |f'| = 3 x^2 > 4.7 at the root */
    assert_true(c.calls < 20); /* the halving keeps the convergence superlinear */
    counted d = {0, NAN, INFINITY};
    tol = (rw_bracket_tol){.xabs = 1e-15, .max_iter = 200};
    assert_int_equal(rw_root_illinois(cos_minus_x, &d, 1, cos(1.0) - 1, 0, 1, &tol, &x, &f), RW_BRACKET_CONVERGED);
    assert_true(fabs(x - 0.7390851332151607) < 4e-16 && d.last == x);
}

static void test_illinois_outcomes(void **state)
{
    (void)state;
    counted c = {0, NAN, INFINITY};
    rw_bracket_tol tol = {.ftol = 1e-14, .max_iter = 3};
    double x, f;
    assert_int_equal(rw_root_illinois(cube_minus_2, &c, 0, -2, 2, 6, &tol, &x, &f), RW_BRACKET_MAXITER);
    assert_true(c.calls == 3 && c.last == x && f == x * x * x - 2 && fabs(f) > 1e-14);
    /* no iteration: the upper end comes back */
    tol.max_iter = 0;
    assert_int_equal(rw_root_illinois(cube_minus_2, &c, 0, -2, 2, 6, &tol, &x, &f), RW_BRACKET_MAXITER);
    assert_true(x == 2 && f == 6 && c.calls == 3);
    /* the error of f stops the search, with its message */
    /* a bad bracket is refused without a call */
    assert_int_equal(rw_root_illinois(cube_minus_2, &c, 1.5, 1.375, 2, 6, &tol, &x, &f), RW_BRACKET_NONE);
    assert_int_equal(c.calls, 3);
    counted bad = {0, NAN, 0.4};
    tol.max_iter = 100;
    assert_int_equal(rw_root_illinois(cube_minus_2, &bad, 0, -2, 2, 6, &tol, &x, &f), RW_ENUMERIC);
    assert_int_equal(bad.calls, 1);
    assert_non_null(strstr(rw_error_message(), "beyond 0.4"));
    rw_error_clear();
}

static void test_min(void **state)
{
    (void)state;
    counted c = {0, NAN, INFINITY};
    const double xs[3] = {-1, 0, 2}, fs[3] = {2.69, 1.09, 3.89};
    rw_bracket_tol tol = {.xabs = 1e-6, .max_iter = 100};
    double x, f;
    assert_int_equal(rw_min_brent(parabola, &c, xs, fs, &tol, &x, &f), RW_BRACKET_CONVERGED);
    assert_true(fabs(x - 0.3) < 1e-6 && fabs(f - 1) < 1e-12);
    const double ys[3] = {0.5, 1, 2}, gs[3] = {1.04, 1.49, 3.89}; /* not enclosing */
    assert_int_equal(rw_min_brent(parabola, &c, ys, gs, &tol, &x, &f), RW_BRACKET_NONE);
    tol.max_iter = 1;
    assert_int_equal(rw_min_brent(parabola, &c, xs, fs, &tol, NULL, NULL), RW_BRACKET_MAXITER);
}

/* (x - 0.3)^2 + 1 on [a, b] from an interior point: Brent to the width asked for, the
 * end where the minimum lies outside, and the error of f. */
static void test_min_in(void **state)
{
    (void)state;
    counted c = {0, NAN, INFINITY};
    rw_bracket_tol tol = {.xabs = 1e-6, .max_iter = 100};
    double x, f;
    assert_int_equal(rw_min_brent_in(parabola, &c, -1, 0, 1.09, 2, &tol, &x, &f), RW_BRACKET_CONVERGED);
    assert_true(fabs(x - 0.3) < 1e-6 && fabs(f - 1) < 1e-12);
    /* the minimum left of [0.5, 2]: the lower end */
    assert_int_equal(rw_min_brent_in(parabola, &c, 0.5, 1, 1.49, 2, &tol, &x, &f), RW_BRACKET_NONE);
    assert_true(x == 0.5 && f == (0.5 - 0.3) * (0.5 - 0.3) + 1);
    /* right of [-2, 0]: the upper end */
    assert_int_equal(rw_min_brent_in(parabola, &c, -2, -1, 2.69, 0, &tol, &x, &f), RW_BRACKET_NONE);
    assert_true(x == 0 && fabs(f - 1.09) < 1e-15);
    counted bad = {0, NAN, 1.5};
    tol.xabs = 1e-14;
    assert_int_equal(rw_min_brent_in(square_minus_2, &bad, -1, 0, -2, 2, &tol, &x, &f), RW_ENUMERIC);
    assert_non_null(strstr(rw_error_message(), "beyond 1.5"));
    rw_error_clear();
}

static void test_index_of_min(void **state)
{
    (void)state;
    const double v[] = {3.0, 1.0, 2.0, 1.0, NAN};
    assert_int_equal(rw_index_of_min(v, 5), 1); /* the first of the two equal minima */
    assert_int_equal(rw_index_of_min(v, 1), 0);
    assert_int_equal(rw_index_of_min(v, 0), 0);
    const double w[] = {NAN, 2.0, -1.0};
    assert_int_equal(rw_index_of_min(w, 3), 0); /* nothing is smaller than a leading NaN */
    assert_int_equal(rw_index_of_min(w + 1, 2), 1);
}

int main(void)
{
    rw_error_init_gsl();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_root),
        cmocka_unit_test(test_root_outcomes),
        cmocka_unit_test(test_illinois),
        cmocka_unit_test(test_illinois_outcomes),
        cmocka_unit_test(test_min),
        cmocka_unit_test(test_min_in),
        cmocka_unit_test(test_index_of_min),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
