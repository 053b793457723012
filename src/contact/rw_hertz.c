/* railwear — Hertz normal contact (PHYSICS §4). */
#include "railwear/hertz.h"

#include <math.h>
#include <pthread.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_sf_ellint.h>
#include <gsl/gsl_spline.h>

#include "railwear/error.h"
#include "railwear/roots.h"

int rw_hertz_elastic(rw_elastic *out, double E1, double nu1, double E2, double nu2)
{
    if (!(E1 > 0.0) || !(E2 > 0.0) || !isfinite(E1) || !isfinite(E2))
        return RW_ERROR(RW_EINPUT, "Young's moduli %g, %g Pa must be > 0", E1, E2);
    if (!(nu1 >= 0.0 && nu1 < 0.5) || !(nu2 >= 0.0 && nu2 < 0.5))
        return RW_ERROR(RW_EINPUT, "Poisson ratios %g, %g must be in [0, 0.5)", nu1, nu2);
    double G1 = E1 / (2.0 * (1.0 + nu1)), G2 = E2 / (2.0 * (1.0 + nu2));
    out->Estar = 1.0 / ((1.0 - nu1 * nu1) / E1 + (1.0 - nu2 * nu2) / E2);
    out->G = 2.0 / (1.0 / G1 + 1.0 / G2);
    out->nu = 0.5 * out->G * (nu1 / G1 + nu2 / G2);
    return 0;
}

int rw_hertz_elastic_from_G(rw_elastic *out, double G, double nu)
{
    if (!(G > 0.0) || !isfinite(G))
        return RW_ERROR(RW_EINPUT, "shear modulus G = %g Pa must be > 0", G);
    if (!(nu >= 0.0 && nu < 0.5))
        return RW_ERROR(RW_EINPUT, "Poisson ratio %g must be in [0, 0.5)", nu);
    out->Estar = G / (1.0 - nu);
    out->G = G;
    out->nu = nu;
    return 0;
}

/* Curvature ratio Bmax/Amin of an ellipse with axis ratio k = minor/major,
 * with K, E returned.  ln(ratio) as a function of t = -ln k is smooth and
 * increasing, so both the table and the root find work in (t, ln ratio). */
static int ratio_of_k(double k, double *ratio, double *K, double *E)
{
    if (k >= 1.0) {
        *ratio = 1.0;
        *K = *E = M_PI / 2.0;
        return 0;
    }
    double e = sqrt((1.0 - k) * (1.0 + k));
    gsl_sf_result rK, rE;
    if (gsl_sf_ellint_Kcomp_e(e, GSL_PREC_DOUBLE, &rK) != GSL_SUCCESS ||
        gsl_sf_ellint_Ecomp_e(e, GSL_PREC_DOUBLE, &rE) != GSL_SUCCESS)
        return RW_ERROR(RW_ENUMERIC, "complete elliptic integrals failed at e = %.17g", e);
    *K = rK.val;
    *E = rE.val;
    double num = rE.val / (k * k) - rK.val, den = rK.val - rE.val;
    if (k > 1.0 - 1e-6) { /* series in m = e^2 where num and den both vanish:
                             E/(1-m) - K = pi/2 (m/2 + 9m^2/16), K - E = pi/2 (m/2 + 3m^2/16) */
        double m2 = e * e;
        *ratio = (0.5 + 0.5625 * m2) / (0.5 + 0.1875 * m2);
        return 0;
    }
    *ratio = num / den;
    return 0;
}

/* ---- table: t = -ln k, and ln K, ln E, against u = ln(ratio) ---- */
#define HZ_N 1600
#define HZ_UMAX 11.6 /* ln(1e5) = 11.51 */
static gsl_spline *hz_t, *hz_lK, *hz_lE;
static double hz_umax;
static int hz_ok;
static pthread_once_t hz_once = PTHREAD_ONCE_INIT;

static void hz_build(void)
{
    static double u[HZ_N], t[HZ_N], lK[HZ_N], lE[HZ_N];
    /* ratio ~ k^(-3/2) for slender ellipses: t up to 8.5 covers u = 11.6 */
    int n = 0;
    for (int i = 0; i < HZ_N; i++) {
        double ti = 8.5 * pow((double)i / (HZ_N - 1), 1.2);
        double r, K, E;
        if (ratio_of_k(exp(-ti), &r, &K, &E) < 0)
            return;
        if (n > 0 && !(log(r) > u[n - 1]))
            continue;
        u[n] = log(r);
        t[n] = ti;
        lK[n] = log(K);
        lE[n] = log(E);
        n++;
    }
    hz_t = gsl_spline_alloc(gsl_interp_cspline, n);
    hz_lK = gsl_spline_alloc(gsl_interp_cspline, n);
    hz_lE = gsl_spline_alloc(gsl_interp_cspline, n);
    if (!hz_t || !hz_lK || !hz_lE)
        return;
    if (gsl_spline_init(hz_t, u, t, n) || gsl_spline_init(hz_lK, u, lK, n) ||
        gsl_spline_init(hz_lE, u, lE, n))
        return;
    hz_umax = u[n - 1] < HZ_UMAX ? u[n - 1] : HZ_UMAX;
    hz_ok = 1;
}

/* ln(ratio) at t = -ln k, minus the target u. */
static int root_f(void *ctx, double t, double *f)
{
    const double *u = ctx;
    double r, K, E;
    RW_CHECK(ratio_of_k(exp(-t), &r, &K, &E));
    *f = log(r) - *u;
    return 0;
}

/* Solve t = -ln(minor/major) for u = ln(ratio) by Brent's method. */
static int solve_t(double u, double *t_out)
{
    if (u <= 0.0) {
        *t_out = 0.0;
        return 0;
    }
    /* ratio >= k^(-1) and <= k^(-2) roughly: bracket t in [u/2.5, u+1] widened */
    double lo = 0.0, hi = u + 2.0, f;
    while (root_f(&u, hi, &f) == 0 && f < 0.0 && hi < 700.0)
        hi *= 2.0;
    const rw_bracket_tol tol = {1e-15, 1e-14, 0.0, 200};
    int rc = rw_root_brent(root_f, &u, lo, hi, &tol, t_out, &f);
    if (rc == RW_BRACKET_NONE)
        return RW_ERROR(RW_ENUMERIC, "Hertz eccentricity: no bracket for ln ratio %g", u);
    return rc < 0 ? rc : 0;
}

static int check_load(double N)
{
    if (!(N >= 0.0) || !isfinite(N))
        return RW_ERROR(RW_EINPUT, "Hertz: normal force N = %g must be >= 0", N);
    return 0;
}

static int check_args(double N, double A, double B, double Estar)
{
    RW_CHECK(check_load(N));
    if (!(A > 0.0) || !(B > 0.0) || !isfinite(A) || !isfinite(B))
        return RW_ERROR(RW_EINPUT, "Hertz: curvature sums A = %g, B = %g 1/m must be > 0", A, B);
    if (!(Estar > 0.0) || !isfinite(Estar))
        return RW_ERROR(RW_EINPUT, "Hertz: contact modulus E* = %g must be > 0", Estar);
    return 0;
}

/* Patch from k = minor/major and K(e), E(e). */
static void finish(rw_hertz *out, double N, double A, double B, double Estar,
                   double k, double K, double E)
{
    double Nn = N > 0.0 ? N : 1.0; /* shape and spring constant from a unit load when N = 0 */
    double rho = cbrt(3.0 * Nn / (4.0 * Estar * (A + B)));
    double m = cbrt(2.0 * E / (M_PI * k * k)); /* along the major axis */
    double n = m * k;
    double major = m * rho, minor = n * rho;
    double delta = 3.0 * Nn * K / (2.0 * M_PI * major * Estar);
    out->K = Nn / (delta * sqrt(delta));
    if (A <= B) { /* smaller curvature in the rolling direction: major axis along x */
        out->a = major;
        out->b = minor;
        out->m = m;
        out->n = n;
    } else {
        out->a = minor;
        out->b = major;
        out->m = n;
        out->n = m;
    }
    out->e = sqrt((1.0 - k) * (1.0 + k));
    out->Kell = K;
    out->Eell = E;
    if (N > 0.0) {
        out->c = sqrt(out->a * out->b);
        out->p0 = rw_hertz_peak_pressure(N, out->a, out->b);
        out->delta = delta;
    } else {
        out->a = out->b = out->c = out->p0 = out->delta = 0.0;
    }
}

/* k, K(e), E(e) from the exact inversion of the axis ratio (solve_t). */
static int shape_exact(rw_hertz_shape *s)
{
    double u = log(fmax(s->A, s->B) / fmin(s->A, s->B)), t = 0.0, r;
    RW_CHECK(solve_t(u, &t));
    s->k = exp(-t);
    return ratio_of_k(s->k, &r, &s->K, &s->E);
}

int rw_hertz_solve_exact(rw_hertz *out, double N, double A, double B, double Estar)
{
    RW_CHECK(check_args(N, A, B, Estar));
    rw_hertz_shape s = {.A = A, .B = B, .Estar = Estar};
    RW_CHECK(shape_exact(&s));
    return rw_hertz_solve_shape(out, N, &s);
}

int rw_hertz_shape_of(rw_hertz_shape *s, double A, double B, double Estar)
{
    RW_CHECK(check_args(0.0, A, B, Estar));
    pthread_once(&hz_once, hz_build);
    s->A = A;
    s->B = B;
    s->Estar = Estar;
    double u = log(fmax(A, B) / fmin(A, B));
    if (!hz_ok || u > hz_umax)
        return shape_exact(s);
    double t = gsl_spline_eval(hz_t, u, NULL);
    s->K = exp(gsl_spline_eval(hz_lK, u, NULL));
    s->E = exp(gsl_spline_eval(hz_lE, u, NULL));
    s->k = exp(-t);
    return 0;
}

int rw_hertz_solve_shape(rw_hertz *out, double N, const rw_hertz_shape *s)
{
    RW_CHECK(check_load(N));
    finish(out, N, s->A, s->B, s->Estar, s->k, s->K, s->E);
    return 0;
}

double rw_hertz_shape_stiffness(const rw_hertz_shape *s)
{
    rw_hertz h; /* K is the same for every load: that of the unit load */
    finish(&h, 1.0, s->A, s->B, s->Estar, s->k, s->K, s->E);
    return h.K;
}

int rw_hertz_solve(rw_hertz *out, double N, double A, double B, double Estar)
{
    RW_CHECK(check_load(N));
    rw_hertz_shape s;
    RW_CHECK(rw_hertz_shape_of(&s, A, B, Estar));
    return rw_hertz_solve_shape(out, N, &s);
}

double rw_hertz_cut_load(double q)
{
    if (q >= 1.0)
        return 4.0 / 3.0;
    const double e1 = sqrt(1.0 - q * q); /* |eta| below e1: the strip peak is cut (HZ-P) */
    return q * (e1 * q + asin(e1)) + 2.0 * ((1.0 - e1) - (1.0 - e1 * e1 * e1) / 3.0);
}

static int cut_residual(void *ctx, double s, double *f)
{
    const double qc = *(const double *)ctx;
    *f = s * s * s * rw_hertz_cut_load(qc / s) - 4.0 / 3.0;
    return 0;
}

int rw_hertz_cut_scale(double qc, double *s)
{
    *s = 1.0;
    if (!(qc > 0.0))
        return RW_ERROR(RW_EINPUT, "pressure cut: p_c / p0 = %g must be > 0", qc);
    if (qc >= 1.0)
        return 0;
    /* s^3 F(qc/s) grows with s and F(q) >= 4q/3, so it passes 4/3 below s = qc^-1/2 */
    double hi = 1.0 / sqrt(qc) + 1.0, fx;
    const rw_bracket_tol tol = {1e-12, 1e-12, 0.0, 200};
    int rc = rw_root_brent(cut_residual, &qc, 1.0, hi, &tol, s, &fx);
    if (rc < 0)
        return rc;
    if (rc != RW_BRACKET_CONVERGED)
        return RW_ERROR(RW_ENUMERIC, "pressure cut: no scale found for p_c / p0 = %g", qc);
    return 0;
}

int rw_hertz_stiffness(double *out_K, double A, double B, double Estar)
{
    rw_hertz_shape s;
    RW_CHECK(rw_hertz_shape_of(&s, A, B, Estar));
    *out_K = rw_hertz_shape_stiffness(&s);
    return 0;
}

int rw_hertz_from_approach(rw_hertz *out, double delta, double A, double B, double Estar)
{
    if (!(delta >= 0.0) || !isfinite(delta))
        return RW_ERROR(RW_EINPUT, "Hertz: approach %g m must be >= 0", delta);
    double K;
    RW_CHECK(rw_hertz_stiffness(&K, A, B, Estar));
    return rw_hertz_solve(out, K * delta * sqrt(delta), A, B, Estar);
}

int rw_hertz_curvatures(double *out_A, double *out_B, double R, double r_wheel,
                        double r_rail, double contact_angle)
{
    if (!(R > 0.0) || !isfinite(R))
        return RW_ERROR(RW_EINPUT, "wheel rolling radius R = %g m must be > 0", R);
    if (r_wheel == 0.0 || r_rail == 0.0 || isnan(r_wheel) || isnan(r_rail))
        return RW_ERROR(RW_EINPUT, "transverse radii must be non-zero (inf = flat): wheel %g, rail %g",
                        r_wheel, r_rail);
    if (!(fabs(contact_angle) < M_PI / 2.0))
        return RW_ERROR(RW_EINPUT, "contact angle %g rad must be within (-pi/2, pi/2)", contact_angle);
    double A = 0.5 * cos(contact_angle) / R;
    double B = 0.5 * (1.0 / r_wheel + 1.0 / r_rail); /* 1/inf = 0: flat */
    if (!(B > 0.0))
        return RW_ERROR(RW_EINPUT,
                        "lateral curvature sum B = %g 1/m <= 0 (wheel r = %g, rail r = %g m): "
                        "conformal or concave contact outside Hertz theory", B, r_wheel, r_rail);
    *out_A = A;
    *out_B = B;
    return 0;
}

double rw_hertz_peak_pressure(double N, double a, double b)
{
    return 3.0 * N / (2.0 * M_PI * a * b);
}
