/* railwear — Kalker's linear theory of rolling contact (PHYSICS §5).
 *
 * Creepage coefficients C11, C22, C23 (= C32), C33 of elliptic contact
 * patches versus the ratio a/b (a rolling direction, b lateral) and the
 * Poisson ratio nu, from Kalker's published table (nu = 0, 0.25, 0.5; rows
 * a/b = 0.1 ... 1 and b/a = 0.9 ... 0.1).  Interpolation: linear in
 * g = min(a/b, b/a) between the rows of the same branch, then a quadratic
 * through the three nu nodes applied to 1/Cij.  For g < 0.1 the slender-
 * ellipse asymptotes are used, multiplied by a factor that goes linearly from
 * table/asymptote at g = 0.1 to 1 at g = 0 (continuous, exact in the limit);
 * C33 for b/a < 0.1, which has no asymptote in the sources, continues the
 * straight line through the rows b/a = 0.2 and 0.1.  Valid 0 <= nu <= 0.5.
 *
 * Forces and spin moment on the wheel (standard form, PHYSICS §5; creepages
 * xi, eta dimensionless, spin phi in 1/m, c = sqrt(a b)):
 *   Fx = -G a b C11 xi
 *   Fy = -G a b C22 eta - G c^3 C23 phi
 *   Mz =  G c^3 C23 eta - G c^4 C33 phi */
#ifndef RAILWEAR_KALKER_H
#define RAILWEAR_KALKER_H

typedef struct rw_kalker_cij {
    double C11, C22, C23, C33;
} rw_kalker_cij;

/* Coefficients for a/b > 0 and 0 <= nu <= 0.5 (RW_EINPUT otherwise). */
int rw_kalker_coefficients(rw_kalker_cij *out, double a_over_b, double nu);

/* The raw table: 19 rows, *out_ratio = a/b of row i (0.1 ... 1 ... 10),
 * C[4][3] = {C11, C22, C23, C33} x {nu = 0, 0.25, 0.5}.  Returns the row count
 * when i is out of range (use i = -1 to ask). */
int rw_kalker_table_row(int i, double *out_ratio, double C[4][3]);

/* Linear creep forces (above) from the coefficients. */
void rw_kalker_forces(double *out_Fx, double *out_Fy, double *out_Mz,
                      const rw_kalker_cij *C, double a, double b, double G,
                      double xi, double eta, double phi);

/* The same split for a search over xi alone (a wheel's spin): Fx = kx xi, and Fy, Mz,
 * which do not depend on xi; rw_kalker_forces gives the same numbers to the last bit. */
typedef struct rw_kalker_linear {
    double kx;     /* -G a b C11, N */
    double Fy, Mz; /* N, N m */
} rw_kalker_linear;

void rw_kalker_linear_of(rw_kalker_linear *out, const rw_kalker_cij *C, double a, double b, double G,
                         double eta, double phi);

#endif
