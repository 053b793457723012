/* railwear — Hertz normal contact of wheel and rail (PHYSICS §4).
 *
 * Geometry convention: the undeformed gap between the bodies near the contact
 * point is h(x, y) = A x^2 + B y^2, x in the rolling direction, y lateral in
 * the contact plane.  So A and B are HALF the sums of principal curvatures:
 *     A = (1/R1x + 1/R2x) / 2   (rolling direction),
 *     B = (1/R1y + 1/R2y) / 2   (lateral),
 * convex surfaces positive, concave negative; A > 0, B > 0 required.
 * The ellipse semi-axes are a (rolling direction, along x) and b (lateral).
 *
 * Elastic constants: E* = 1 / ((1-nu1^2)/E1 + (1-nu2^2)/E2) (the contact
 * modulus), G and nu combined after Kalker: 2/G = 1/G1 + 1/G2,
 * nu/G = (nu1/G1 + nu2/G2)/2.
 *
 * Solution: e^2 = 1 - (minor/major)^2 solves
 *     Bmax/Amin = [E(e)/(1-e^2) - K(e)] / [K(e) - E(e)],
 *     major = m rho, minor = n rho, rho = (3N / (4 E* (A+B)))^(1/3),
 *     m = (2E(e) / (pi (1-e^2)))^(1/3), n = m sqrt(1-e^2),
 *     p0 = 3N / (2 pi a b), approach delta = 3 N K(e) / (2 pi major E*),
 * the major axis lying along the direction of the smaller curvature sum.
 * rw_hertz_solve() interpolates a table of the eccentricity (built once with
 * GSL's complete elliptic integrals, thread-safe, accurate to ~1e-7 relative)
 * for curvature ratios up to 1e5 and falls back to the root find beyond;
 * rw_hertz_solve_exact() always does the root find (Brent, GSL Kcomp/Ecomp). */
#ifndef RAILWEAR_HERTZ_H
#define RAILWEAR_HERTZ_H

/* Elastic constants of the pair. */
typedef struct rw_elastic {
    double Estar; /* contact modulus E*, Pa */
    double G;     /* combined shear modulus, Pa (Kalker) */
    double nu;    /* combined Poisson ratio */
} rw_elastic;

/* Combine two materials (E in Pa, 0 <= nu < 0.5).  Identical materials give
 * E* = E / (2 (1 - nu^2)), G = E / (2 (1 + nu)), nu. */
int rw_hertz_elastic(rw_elastic *out, double E1, double nu1, double E2, double nu2);

/* Same, from one (G, nu) of identical materials: E* = G / (1 - nu). */
int rw_hertz_elastic_from_G(rw_elastic *out, double G, double nu);

/* Result of the normal problem. */
typedef struct rw_hertz {
    double a, b;   /* semi-axes, m: a rolling direction, b lateral */
    double c;      /* sqrt(a b), m */
    double p0;     /* maximum pressure 3N/(2 pi a b), Pa */
    double delta;  /* normal approach of distant points, m */
    double K;      /* nonlinear spring constant: N = K delta^(3/2), N/m^1.5 (002 eq. 2) */
    double m, n;   /* Hertz coefficients: a = m rho, b = n rho (m along x) */
    double e;      /* eccentricity sqrt(1 - (minor/major)^2) */
    double Kell, Eell; /* complete elliptic integrals K(e), E(e) */
} rw_hertz;

/* Solve for normal force N > 0 (N = 0 gives a zero patch), A, B > 0 (1/m),
 * contact modulus Estar > 0.  RW_EINPUT on bad values. */
int rw_hertz_solve(rw_hertz *out, double N, double A, double B, double Estar);
int rw_hertz_solve_exact(rw_hertz *out, double N, double A, double B, double Estar);

/* The shape of a Hertz contact: what depends on the curvature sums and E* only
 * (k = minor / major axis, K(e), E(e)), so that one contact solved for several loads
 * finds it once.  rw_hertz_solve(out, N, A, B, Estar) is rw_hertz_shape_of then
 * rw_hertz_solve_shape, to the last bit. */
typedef struct rw_hertz_shape {
    double A, B, Estar;
    double k, K, E;
} rw_hertz_shape;

int rw_hertz_shape_of(rw_hertz_shape *s, double A, double B, double Estar);
int rw_hertz_solve_shape(rw_hertz *out, double N, const rw_hertz_shape *s); /* RW_EINPUT: bad N */
double rw_hertz_shape_stiffness(const rw_hertz_shape *s); /* K of N = K delta^1.5 */

/* Peak pressure of the Hertz ellipse with semi-axes a, b carrying N: p0 = 3 N / (2 pi a b)
 * (003 eq. 1, 001 eq. 12, [Hertz]). */
double rw_hertz_peak_pressure(double N, double a, double b);

/* Spring constant K of N = K delta^(3/2) for given curvature sums: independent
 * of N; 002 eq. 2 writes N = (delta/G_H)^(3/2), i.e. G_H = K^(-2/3). */
int rw_hertz_stiffness(double *out_K, double A, double B, double Estar);

/* Normal force and patch from an approach delta >= 0 (inverse of the spring). */
int rw_hertz_from_approach(rw_hertz *out, double delta, double A, double B, double Estar);

/* Elastic-perfectly-plastic cut of the Hertz pressure at a flow pressure p_c = qc p0
 * (HZ-P, docs/references.md).  The ellipse is scaled by s >= 1 (semi-axes a s, b s, peak
 * s p0: the elastic field of a deeper approach) and the pressure of every lateral strip
 * is cut at p_c: strip peak min(s p0 u, p_c), strip half-length a s u, u = sqrt(1 - eta^2),
 * eta = y / (b s).  The load of that field is (pi/2) a b p0 s^3 F(qc / s) with
 *   F(q) = q (e1 q + asin e1) + 2 [(1 - e1) - (1 - e1^3) / 3],  e1 = sqrt(1 - q^2)
 * (F(1) = 4/3: Hertz), so it carries Hertz's N when s^3 F(qc / s) = 4/3.
 * rw_hertz_cut_load: F(q) for q in (0, 1] (q >= 1: 4/3).
 * rw_hertz_cut_scale: that s (1 when qc >= 1); RW_EINPUT when qc <= 0. */
double rw_hertz_cut_load(double q);
int rw_hertz_cut_scale(double qc, double *s);

/* Curvature sums from wheel/rail geometry:
 *   R        wheel rolling radius (m, > 0),
 *   r_wheel  wheel transverse profile radius at the contact (m; INFINITY = flat
 *            (conical tread), negative = concave, e.g. hollow tread or flange root),
 *   r_rail   rail transverse profile radius (m; INFINITY = flat, positive = convex head),
 *   contact_angle delta (rad): the wheel curvature in the rolling direction
 *            seen in the contact plane is cos(delta)/R.
 *   A = cos(delta) / (2 R),  B = (1/r_wheel + 1/r_rail) / 2.
 * RW_EINPUT when A <= 0 or B <= 0 (conformal beyond Hertz's reach). */
int rw_hertz_curvatures(double *out_A, double *out_B, double R, double r_wheel,
                        double r_rail, double contact_angle);

#endif
