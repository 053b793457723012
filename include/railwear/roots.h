/* railwear — bracketed root and minimum of a function of one variable (GSL Brent).
 *
 * The function may fail (an RW_E* code stops the search) and may keep state of
 * its last evaluation: a root search ends with a call at the returned root. */
#ifndef RAILWEAR_ROOTS_H
#define RAILWEAR_ROOTS_H

#include <math.h>
#include <stddef.h>

/* f at x into *fx; 0 or a negative RW_E* code. */
typedef int (*rw_fn1)(void *ctx, double x, double *fx);

typedef struct rw_bracket_tol {
    double xabs, xrel; /* converged when the bracket is below xabs + xrel |x| */
    double ftol;       /* roots: converged as well when |f| <= ftol (0: off) */
    int max_iter;      /* iterations after the set-up */
} rw_bracket_tol;

/* Outcomes >= 0; a negative return is the error of f (or RW_ENOMEM). */
enum { RW_BRACKET_CONVERGED = 0, RW_BRACKET_MAXITER = 1, RW_BRACKET_NONE = 2 };

/* Root of f in [lo, hi] (f(lo), f(hi) of opposite signs, else RW_BRACKET_NONE).
 * *x, *fx: the root and f there, also after RW_BRACKET_MAXITER. */
int rw_root_brent(rw_fn1 f, void *ctx, double lo, double hi, const rw_bracket_tol *tol, double *x,
                  double *fx);

/* Minimum of f from x[0] < x[1] < x[2] and their values fx, fx[1] below both
 * ends (else RW_BRACKET_NONE).  *xmin, *fmin: the best point (either may be NULL).
 * The bracket does not shrink below about 1e-8 |x| (GSL's step floor). */
int rw_min_brent(rw_fn1 f, void *ctx, const double x[3], const double fx[3], const rw_bracket_tol *tol,
                 double *xmin, double *fmin);

/* Minimum of f on [a, b] from an interior point x with its value fx: f is evaluated
 * at a and b, then rw_min_brent runs when fx is below both.  Otherwise the lowest of
 * the three points comes back (the minimum at an end of [a, b]) with
 * RW_BRACKET_NONE.  *xmin, *fmin: the best point (both needed); a negative return
 * is the error of f. */
int rw_min_brent_in(rw_fn1 f, void *ctx, double a, double x, double fx, double b, const rw_bracket_tol *tol,
                    double *xmin, double *fmin);

/* Index of the smallest of v[0 .. n-1], the first one when several are equal; 0 when
 * n is 0.  A NaN is never smaller than anything (so a NaN in v[0] stays the answer). */
size_t rw_index_of_min(const double *v, size_t n);

/* Illinois method (modified regula falsi; Dowell & Jarratt 1971, docs/references.md)
 * on a bracket [a, b] with fa, fb of opposite signs (else RW_BRACKET_NONE, f not
 * called): the secant point replaces the end of its sign, and the value kept at
 * the other end is halved when that end is kept twice running.  Stops after the
 * evaluation where |f| <= tol->ftol, or where the bracket the point came from was
 * narrower than tol->xabs (tol->xrel is not used); f was last called at *x, *fx.
 * Returns RW_BRACKET_CONVERGED, RW_BRACKET_MAXITER (after tol->max_iter
 * evaluations, *x the last; with none, *x = b) or the error of f.  Inline so that
 * a kernel's f can be inlined too; it does not allocate. */
static inline int rw_root_illinois(rw_fn1 f, void *ctx, double a, double fa, double b, double fb,
                                   const rw_bracket_tol *tol, double *x, double *fx)
{
    int side = 0; /* -1: b was replaced last, 1: a was */
    *x = b;
    *fx = fb;
    if ((fa > 0 && fb > 0) || (fa < 0 && fb < 0))
        return RW_BRACKET_NONE;
    for (int it = 0; it < tol->max_iter; it++) {
        double c = (a * fb - b * fa) / (fb - fa), fc = NAN;
        int rc = f(ctx, c, &fc);
        *x = c;
        if (rc < 0)
            return rc;
        *fx = fc;
        if (fabs(fc) <= tol->ftol || fabs(b - a) < tol->xabs)
            return RW_BRACKET_CONVERGED;
        if ((fc > 0) == (fb > 0)) {
            b = c;
            fb = fc;
            if (side == -1)
                fa *= 0.5;
            side = -1;
        } else {
            a = c;
            fa = fc;
            if (side == 1)
                fb *= 0.5;
            side = 1;
        }
    }
    return RW_BRACKET_MAXITER;
}

#endif
