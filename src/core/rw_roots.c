/* railwear — bracketed root and minimum on GSL's Brent solvers (roots.h). */
#include "railwear/roots.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>
#include <math.h>

#include "railwear/error.h"

typedef struct call {
    rw_fn1 f;
    void *ctx;
    int rc;         /* first error of f */
    double x, fx;   /* last evaluation */
} call;

static double call_f(double x, void *arg)
{
    call *c = arg;
    if (c->rc < 0)
        return GSL_NAN;
    c->x = x;
    c->rc = c->f(c->ctx, x, &c->fx);
    return c->rc < 0 ? GSL_NAN : c->fx;
}

/* f at x unless it was the last evaluation (state of f then is of x). */
static int call_at(call *c, double x)
{
    if (c->x != x)
        call_f(x, c);
    return c->rc;
}

static int root_loop(gsl_root_fsolver *s, call *c, const rw_bracket_tol *tol)
{
    for (int it = 0; it < tol->max_iter; it++) {
        int gs = gsl_root_fsolver_iterate(s);
        if (c->rc < 0)
            return c->rc;
        if (gs != GSL_SUCCESS)
            return RW_BRACKET_MAXITER;
        RW_CHECK(call_at(c, gsl_root_fsolver_root(s)));
        if (tol->ftol > 0 && fabs(c->fx) <= tol->ftol)
            return RW_BRACKET_CONVERGED;
        double a = gsl_root_fsolver_x_lower(s), b = gsl_root_fsolver_x_upper(s);
        if (gsl_root_test_interval(a, b, tol->xabs, tol->xrel) == GSL_SUCCESS)
            return RW_BRACKET_CONVERGED;
    }
    return RW_BRACKET_MAXITER;
}

int rw_root_brent(rw_fn1 f, void *ctx, double lo, double hi, const rw_bracket_tol *tol, double *x,
                  double *fx)
{
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!s)
        return RW_ERROR(RW_ENOMEM, "root solver: out of memory");
    call c = {f, ctx, 0, NAN, NAN};
    gsl_function F = {call_f, &c};
    int rc = gsl_root_fsolver_set(s, &F, lo, hi) == GSL_SUCCESS ? root_loop(s, &c, tol) : RW_BRACKET_NONE;
    if (c.rc < 0)
        rc = c.rc;
    if (rc == RW_BRACKET_CONVERGED || rc == RW_BRACKET_MAXITER) {
        *x = gsl_root_fsolver_root(s);
        rc = call_at(&c, *x) < 0 ? c.rc : rc;
        *fx = c.fx;
    }
    gsl_root_fsolver_free(s);
    return rc;
}

static int min_loop(gsl_min_fminimizer *m, call *c, const rw_bracket_tol *tol)
{
    for (int it = 0; it < tol->max_iter; it++) {
        int gs = gsl_min_fminimizer_iterate(m);
        if (c->rc < 0)
            return c->rc;
        if (gs != GSL_SUCCESS)
            return RW_BRACKET_MAXITER;
        double a = gsl_min_fminimizer_x_lower(m), b = gsl_min_fminimizer_x_upper(m);
        if (gsl_min_test_interval(a, b, tol->xabs, tol->xrel) == GSL_SUCCESS)
            return RW_BRACKET_CONVERGED;
    }
    return RW_BRACKET_MAXITER;
}

int rw_min_brent(rw_fn1 f, void *ctx, const double x[3], const double fx[3], const rw_bracket_tol *tol,
                 double *xmin, double *fmin)
{
    gsl_min_fminimizer *m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    if (!m)
        return RW_ERROR(RW_ENOMEM, "minimiser: out of memory");
    call c = {f, ctx, 0, NAN, NAN};
    gsl_function F = {call_f, &c};
    int rc = RW_BRACKET_NONE;
    if (gsl_min_fminimizer_set_with_values(m, &F, x[1], fx[1], x[0], fx[0], x[2], fx[2]) == GSL_SUCCESS)
        rc = min_loop(m, &c, tol);
    if (rc >= 0 && rc != RW_BRACKET_NONE) {
        if (xmin)
            *xmin = gsl_min_fminimizer_x_minimum(m);
        if (fmin)
            *fmin = gsl_min_fminimizer_f_minimum(m);
    }
    gsl_min_fminimizer_free(m);
    return rc;
}

int rw_min_brent_in(rw_fn1 f, void *ctx, double a, double x, double fx, double b, const rw_bracket_tol *tol,
                    double *xmin, double *fmin)
{
    double xs[3] = {a, x, b}, fs[3] = {NAN, fx, NAN};
    RW_CHECK(f(ctx, a, &fs[0]));
    RW_CHECK(f(ctx, b, &fs[2]));
    int best = fs[0] < fs[1] ? (fs[0] < fs[2] ? 0 : 2) : (fs[1] < fs[2] ? 1 : 2);
    *xmin = xs[best];
    *fmin = fs[best];
    if (best != 1)
        return RW_BRACKET_NONE;
    return rw_min_brent(f, ctx, xs, fs, tol, xmin, fmin);
}

/* One linear scan; the strict < keeps the first of equal values. */
size_t rw_index_of_min(const double *v, size_t n)
{
    size_t k0 = 0;
    for (size_t k = 1; k < n; k++)
        if (v[k] < v[k0])
            k0 = k;
    return k0;
}
