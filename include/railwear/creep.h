/* railwear — global creep-force laws behind one interface (PHYSICS §5).
 *
 * A law maps the contact patch, the load and the creepages to the creep
 * forces on the wheel (conventions of fastsim.h / kalker.h: forces oppose
 * the creepage).  Laws are chosen by name from rw_creep_laws[]:
 *   "linear"  Kalker's linear theory (no saturation).
 *   "she"     Shen–Hedrick–Elkins (002 eq. 5): linear forces scaled by
 *             F'/F, F' = mu N (u - u^2/3 + u^3/27) for u = F/(mu N) <= 3, else mu N.
 *   "polach"  Polach's method (Wear 258 (2005) 992; spin part of Veh. Syst. Dyn.
 *             Suppl. 33 (1999)):
 *             F = (2 mu N / pi) [kA eps / (1 + (kA eps)^2) + atan(kS eps)],
 *             eps = G pi a b C_jj s / (4 mu N), s = |(xi, eta)|,
 *             C_jj = sqrt((C11 xi/s)^2 + (C22 eta/s)^2), Fx, Fy along -(xi, eta);
 *             spin adds Fy_s = -(9/16) a mu N K_M [1 + 6.3 (1 - exp(-a/b))] phi/s_C
 *             (sign of this file), s_C = |(xi, eta + phi a)| when that exceeds |eta|;
 *             mu(w) of friction.h at the slip speed w = V s when a friction law
 *             is given.  kA = kS = 1: initial slope = Kalker's; small spin gives
 *             Kalker's -G c^3 C23 phi.
 *   "fastsim" totals of the FASTSIM grid (needs a workspace in the params).
 * Mz: "linear" exact linear; "she" and "polach" scale the linear Mz by the
 * same saturation factor as the forces; "fastsim" integrates the grid. */
#ifndef RAILWEAR_CREEP_H
#define RAILWEAR_CREEP_H

#include "railwear/fastsim.h"
#include "railwear/friction.h"

typedef struct rw_creep_input {
    double a, b;         /* semi-axes, m (a rolling direction) */
    double G, nu;        /* combined shear modulus Pa, Poisson ratio */
    double N;            /* normal force, N */
    double mu;           /* friction coefficient (when params->friction == NULL) */
    double xi, eta, phi; /* creepages (-, -, 1/m) */
    double V;            /* rolling speed, m/s */
} rw_creep_input;

typedef struct rw_creep_output {
    double Fx, Fy, Mz;   /* on the wheel, N, N m */
    double slip_fraction;/* fastsim only (else -1: not known) */
} rw_creep_output;

typedef struct rw_creep_params {
    double polach_kA;            /* Polach reduction in the adhesion area (default 1) */
    double polach_kS;            /* Polach reduction in the slip area (default 1; 0 < kS <= kA <= 1) */
    const rw_friction *friction; /* NULL: constant mu; else slip-dependent (polach, fastsim) */
    rw_fastsim_ws *ws;           /* fastsim: caller-owned workspace (required) */
    int bound;                   /* fastsim: RW_FASTSIM_ELLIPTIC (default) | RW_FASTSIM_PARABOLIC */
    int flex;                    /* fastsim: RW_FASTSIM_FLEX_THREE (default) | _WEIGHTED */
} rw_creep_params;

#define RW_CREEP_PARAMS_INIT { 1.0, 1.0, NULL, NULL, RW_FASTSIM_ELLIPTIC, RW_FASTSIM_FLEX_THREE }

typedef int (*rw_creep_fn)(rw_creep_output *out, const rw_creep_input *in,
                           const rw_creep_params *par);

typedef struct rw_creep_law {
    const char *name;
    rw_creep_fn solve;
    const char *help;
} rw_creep_law;

/* The laws, terminated by {NULL, NULL, NULL}. */
extern const rw_creep_law rw_creep_laws[];

/* Law by name, NULL when unknown. */
const rw_creep_law *rw_creep_law_find(const char *name);

/* Convenience: find by name and solve; RW_EINPUT for an unknown name (the
 * message lists the known ones) or bad inputs. */
int rw_creep_solve(rw_creep_output *out, const char *law, const rw_creep_input *in,
                   const rw_creep_params *par);

/* Lateral slip velocity of the wheel relative to the rail in the contact plane of a
 * point with contact angle delta (rad, positive towards the flange; given by its sine
 * and cosine, which the caller has) on side sg (+1 left, -1 right), m/s; the lateral
 * creepage is this over the speed.
 *   v_lat = sg (dy/dt - V psi) cos(delta) + (vz - omega x) sin(delta)
 * with vz the vertical velocity of the wheel at the point from the wheelset's rise
 * and roll, and omega x the downward velocity of the wheel's material at a point
 * x ahead of the wheel centre (omega = V / r0).  At a yawed flange x ~ r tan(delta)
 * psi (the contact lead), and the yaw part becomes -sg psi V / cos(delta), the
 * usual form of Garg & Dukkipati (docs/references.md [GD84]); on the tread
 * (delta ~ 0, x ~ 0) it is sg (dy/dt - V psi). */
double rw_creep_lateral_velocity(double sg, double dydt_minus_Vpsi, double vz, double omega_x, double sin_delta,
                                  double cos_delta);

/* The individual laws (also reachable through the table). */
int rw_creep_linear(rw_creep_output *out, const rw_creep_input *in, const rw_creep_params *par);
int rw_creep_she(rw_creep_output *out, const rw_creep_input *in, const rw_creep_params *par);
int rw_creep_polach(rw_creep_output *out, const rw_creep_input *in, const rw_creep_params *par);
int rw_creep_fastsim(rw_creep_output *out, const rw_creep_input *in, const rw_creep_params *par);

#endif
