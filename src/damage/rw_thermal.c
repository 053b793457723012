/* railwear — tread-brake heating and steel at temperature (001 §3.3–3.4, §4.1–4.2). */
#include "railwear/thermal.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/friction.h"

/* ---- schema ------------------------------------------------------------------------ */

static const char *const brake_names[] = {"line", "contact", "adhesion", "paper001", NULL};
static const char *const pc_names[] = {"creep", "slip", NULL};
static const char *const chill_names[] = {"conductance", "transient", NULL};
static const char *const modulus_names[] = {"wheel", "pair", NULL};
static const char *const creep_names[] = {"force", "creepage", NULL};

#define BO(f) offsetof(rw_brake_block, f)
static const rw_cfg_key block_keys[] = {
    {.name = "name", .type = RW_CFG_STRING, .def = "composite", .offset = BO(name), .help = "block material"},
    {.name = "source", .type = RW_CFG_STRING, .def = "", .offset = BO(source), .help = "where the values come from"},
    {.name = "density", .type = RW_CFG_DOUBLE, .unit = "kg/m^3", .def = "2670", .min = 100, .max = 20000,
     .offset = BO(density), .help = "mass density (001 Table 2)"},
    {.name = "specific_heat", .type = RW_CFG_DOUBLE, .unit = "J/(kg K)", .def = "1500", .min = 1, .max = 10000,
     .offset = BO(specific_heat), .help = "specific heat c_p (001 Table 2)"},
    {.name = "conductivity", .type = RW_CFG_DOUBLE, .unit = "W/(m K)", .def = "5", .min = 0.01, .max = 1000,
     .offset = BO(conductivity), .help = "thermal conductivity (001 Table 2)"},
    {.name = "youngs_modulus", .type = RW_CFG_DOUBLE, .unit = "GPa", .scale = 1e9, .def = "10", .min = 0.01,
     .max = 1000, .offset = BO(youngs_modulus), .help = "Young's modulus (001 Table 2)"},
    {.name = "poisson", .type = RW_CFG_DOUBLE, .def = "0.25", .min = 0, .max = 0.5, .offset = BO(poisson),
     .help = "Poisson ratio (001 Table 2)"},
    {.name = "length", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .def = "320", .min = 1, .max = 2000,
     .offset = BO(length), .help = "block length along the circumference (001 §3.3)"},
    {.name = "width", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .def = "80", .min = 1, .max = 500,
     .offset = BO(width), .help = "block width across the tread (001 §3.3)"},
    {.name = "mu_k", .type = RW_CFG_DOUBLE, .def = "0.2", .min = 0.01, .max = 1, .offset = BO(mu_k),
     .help = "kinetic friction block-wheel (001 eq. 5)"},
    {.name = "count", .type = RW_CFG_INT, .def = "2", .min = 1, .max = 8, .offset = BO(count),
     .help = "blocks per wheel (001: 2, clasp)"},
};
const rw_cfg_schema rw_brake_block_schema = RW_CFG_SCHEMA("brake_block", rw_brake_block, block_keys, NULL);

#define GO(f) offsetof(rw_thermal_grid, f)
static const rw_cfg_key grid_keys[] = {
    {.name = "depth", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .def = "50", .min = 1, .max = 2000,
     .offset = GO(depth), .help = "depth of the column (rim), adiabatic below"},
    {.name = "h0", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .def = "0.02", .min = 1e-4, .max = 10,
     .offset = GO(h0), .help = "first cell under the tread"},
    {.name = "ratio", .type = RW_CFG_DOUBLE, .def = "1.15", .min = 1, .max = 2, .offset = GO(ratio),
     .help = "geometric growth of the cells"},
    {.name = "theta", .type = RW_CFG_DOUBLE, .def = "1", .min = 0.5, .max = 1, .offset = GO(theta),
     .help = "time scheme: 1 backward Euler, 0.5 Crank-Nicolson"},
    {.name = "max_dt", .type = RW_CFG_DOUBLE, .unit = "s", .def = "0.05", .min = 1e-6, .max = 100,
     .offset = GO(max_dt), .help = "largest sub-step"},
};
const rw_cfg_schema rw_thermal_grid_schema = RW_CFG_SCHEMA("thermal_grid", rw_thermal_grid, grid_keys, NULL);

#define TO(f) offsetof(rw_thermal_params, f)
static const rw_cfg_key thermal_keys[] = {
    {.name = "enabled", .type = RW_CFG_BOOL, .def = "false", .offset = TO(enabled),
     .help = "wrap the damage sink with the tread temperature model"},
    {.name = "brake_force", .type = RW_CFG_ENUM, .def = "line", .enum_names = brake_names, .offset = TO(brake_force),
     .help = "rail force of a braked wheel: line (speed profile, energy-consistent) | contact (creep forces) | "
             "adhesion (mu N, line friction) | paper001 (mu(s) N, 001 eq. 8)"},
    {.name = "contact_power", .type = RW_CFG_ENUM, .def = "creep", .enum_names = pc_names,
     .offset = TO(contact_power), .help = "wheel-rail heat: creep (|F.xi| V) | slip (mu N |xi| V, 001 eq. 7)"},
    {.name = "contact_partition", .type = RW_CFG_DOUBLE, .def = "0.5", .min = 0, .max = 1,
     .offset = TO(contact_partition), .help = "share of the contact heat into the wheel"},
    {.name = "beta", .type = RW_CFG_DOUBLE, .def = "0", .min = 0, .max = 1, .offset = TO(beta),
     .help = "share of the block heat into the wheel (0: 001 eq. 1 from the block and wheel data)"},
    {.name = "mu0", .type = RW_CFG_DOUBLE, .def = "0.55", .min = 0.01, .max = 1.5, .offset = TO(mu0),
     .help = "001 eq. 8 friction at zero slip (brake_force paper001)"},
    {.name = "mu_A0", .type = RW_CFG_DOUBLE, .def = "0.4", .min = 0, .max = 1, .offset = TO(mu_A0),
     .help = "001 eq. 8 ratio mu_inf / mu0 (brake_force paper001)"},
    {.name = "mu_B0", .type = RW_CFG_DOUBLE, .unit = "s/m", .def = "0.6", .min = 0, .max = 100, .offset = TO(mu_B0),
     .help = "001 eq. 8 exponential decrease with the slip speed (brake_force paper001)"},
    {.name = "band_width", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .def = "0", .min = 0, .max = 500,
     .offset = TO(band_width), .help = "heated tread band (0: block width)"},
    {.name = "wheel_radius", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .def = "0", .min = 0, .max = 1000,
     .offset = TO(wheel_radius), .help = "tread radius (0: the pair's nominal radius)"},
    {.name = "ambient", .type = RW_CFG_DOUBLE, .unit = "degC", .def = "30", .min = -80, .max = 80,
     .offset = TO(ambient), .help = "air temperature (001: 30)"},
    {.name = "initial", .type = RW_CFG_DOUBLE, .unit = "degC", .def = "30", .min = -80, .max = 1000,
     .offset = TO(initial), .help = "wheel temperature at the start of each run"},
    {.name = "alpha_v", .type = RW_CFG_DOUBLE, .unit = "W s/(m^3 K)", .def = "3.6", .min = 0, .max = 1000,
     .offset = TO(alpha_v), .help = "convection alpha = alpha_v V (Dufrenoy, 001 §3.3)"},
    {.name = "alpha_min", .type = RW_CFG_DOUBLE, .unit = "W/(m^2 K)", .def = "0", .min = 0, .max = 1000,
     .offset = TO(alpha_min), .help = "convection floor (at rest)"},
    {.name = "rail_conductance", .type = RW_CFG_DOUBLE, .unit = "W/(m^2 K)", .def = "3e6", .min = 0, .max = 1e9,
     .offset = TO(rail_conductance), .help = "wheel-rail thermal conductance (001 §3.3)"},
    {.name = "rail_temperature", .type = RW_CFG_DOUBLE, .unit = "degC", .def = "30", .min = -80, .max = 200,
     .offset = TO(rail_temperature), .help = "rail temperature (001: ambient, 30)"},
    {.name = "rail_chill", .type = RW_CFG_ENUM, .def = "conductance", .enum_names = chill_names,
     .offset = TO(rail_chill), .help = "conductance (001) | transient (rail resistance in series)"},
    {.name = "modulus", .type = RW_CFG_ENUM, .def = "wheel", .enum_names = modulus_names, .offset = TO(modulus),
     .help = "contact G at the wheel temperature (001) | pair with the rail at its temperature"},
    {.name = "nu_slope", .type = RW_CFG_DOUBLE, .unit = "1/K", .def = "3e-5", .min = 0, .max = 1e-3,
     .offset = TO(nu_slope), .help = "Poisson ratio rise per K above 20 degC (assumption)"},
    {.name = "v_min", .type = RW_CFG_DOUBLE, .unit = "m/s", .def = "0.5", .min = 1e-3, .max = 10,
     .offset = TO(v_min), .help = "floor of V in dt = ds / V"},
    {.name = "dwell", .type = RW_CFG_BOOL, .def = "true", .offset = TO(dwell),
     .help = "cool at rest during station dwell"},
    {.name = "creep", .type = RW_CFG_ENUM, .def = "force", .enum_names = creep_names, .offset = TO(creep),
     .help = "force: scale the creepages by G_in / G(T) to keep the dynamics' creep forces | creepage: unchanged"},
    {.name = "block", .type = RW_CFG_SECTION, .sub = &rw_brake_block_schema, .offset = TO(block),
     .help = "brake block (data/materials/brake_block_*.yaml)"},
    {.name = "grid", .type = RW_CFG_SECTION, .sub = &rw_thermal_grid_schema, .offset = TO(grid),
     .help = "1-D conduction grid under the tread"},
};
const rw_cfg_schema rw_thermal_schema = RW_CFG_SCHEMA("thermal", rw_thermal_params, thermal_keys, NULL);

void rw_thermal_params_default(rw_thermal_params *out)
{
    if (rw_cfg_defaults(&rw_thermal_schema, out) < 0) {
        /* the defaults are constant text: only allocation can fail; leave numbers usable */
        memset(out, 0, sizeof *out);
    }
}

void rw_thermal_params_free(rw_thermal_params *p)
{
    if (p)
        rw_cfg_free(&rw_thermal_schema, p);
}

/* ---- formulas ------------------------------------------------------------------------ */

double rw_thermal_partition(double kappa_w, double lambda_w, double area_w, double kappa_b, double lambda_b,
                            double area_b)
{
    /* 001 eq. 1 */
    return 1.0 / (1.0 + sqrt(kappa_w / kappa_b) * lambda_b * area_b / (lambda_w * area_w));
}

double rw_thermal_block_force(double f, double J, double R, double theta_dd, int n, double mu_k)
{
    /* 001 eq. 5: J theta'' = -(n mu_k F_b - f) R */
    double Fb = (f - J * theta_dd / R) / ((double)n * mu_k);
    return Fb > 0.0 ? Fb : 0.0;
}

double rw_thermal_brake_power(double Fb, int n, double mu_k, double omega, double R)
{
    return (double)n * mu_k * Fb * fabs(omega) * R; /* 001 eq. 6 */
}

double rw_thermal_contact_power_slip(double mu, double N, double V, double omegaR)
{
    return mu * N * fabs(V - omegaR); /* 001 eq. 7 */
}

double rw_thermal_contact_power_creep(const rw_contact_state *s)
{
    return fabs(s->Fx * s->xi + s->Fy * s->eta + s->Mz * s->phi) * s->V;
}

double rw_thermal_slip_speed(const rw_contact_state *s)
{
    return fabs(s->V) * sqrt(s->xi * s->xi + s->eta * s->eta);
}

double rw_thermal_convection(double alpha_v, double alpha_min, double V)
{
    double a = alpha_v * fabs(V);
    return a > alpha_min ? a : alpha_min;
}

/* EN 1993-1-2 Table 3.1, k_E,theta */
static const double kE_T[] = {20, 100, 200, 300, 400, 500, 600, 700, 800, 900, 1000, 1100, 1200};
static const double kE_v[] = {1.0, 1.0, 0.9, 0.8, 0.7, 0.6, 0.31, 0.13, 0.09, 0.0675, 0.045, 0.0225, 0.0};

double rw_thermal_kE(double T)
{
    const size_t n = sizeof kE_T / sizeof kE_T[0];
    if (!(T > kE_T[0]))
        return kE_v[0];
    if (T >= kE_T[n - 1])
        return kE_v[n - 1];
    size_t i = 0;
    while (T > kE_T[i + 1])
        i++;
    double u = (T - kE_T[i]) / (kE_T[i + 1] - kE_T[i]);
    return kE_v[i] + u * (kE_v[i + 1] - kE_v[i]);
}

double rw_thermal_strain(double T)
{
    /* EN 1993-1-2 §3.4.1.1 (carbon steel), eps = dl/l from 20 degC */
    if (T < 750.0)
        return 1.2e-5 * T + 0.4e-8 * T * T - 2.416e-4;
    if (T <= 860.0)
        return 1.1e-2;
    return 2e-5 * T - 6.2e-3;
}

double rw_thermal_density(double rho20, double T)
{
    double e = 1.0 + rw_thermal_strain(T);
    return rho20 / (e * e * e);
}

double rw_thermal_poisson(double nu20, double slope, double T)
{
    double nu = T > 20.0 ? nu20 + slope * (T - 20.0) : nu20;
    return nu < 0.49 ? nu : 0.49;
}

double rw_thermal_shear_modulus(double E20, double nu20, double slope, double T)
{
    return E20 * rw_thermal_kE(T) / (2.0 * (1.0 + rw_thermal_poisson(nu20, slope, T)));
}

/* ---- the column ------------------------------------------------------------------------ */

struct rw_thermal_column {
    size_t n;
    double rho_c, lambda, theta, max_dt;
    double *z, *w, *g;   /* node depth, control-volume width, conductance lambda / h_i (n - 1) */
    double *T, *cp, *dp; /* temperatures, Thomas workspace */
    double T_ref, stored_ref;
    double e_in, e_lost;
};

int rw_thermal_column_new(rw_thermal_column **out, const rw_thermal_grid *gr, double rho, double c, double lambda,
                          double T0)
{
    *out = NULL;
    if (!(gr->depth > 0.0) || !(gr->h0 > 0.0) || !(gr->h0 < gr->depth) || !(gr->ratio >= 1.0) ||
        !(gr->theta >= 0.5 && gr->theta <= 1.0) || !(gr->max_dt > 0.0))
        return RW_ERROR(RW_EINPUT, "thermal grid: depth %g > h0 %g > 0, ratio %g >= 1, theta %g in [0.5, 1], "
                        "max_dt %g > 0 required", gr->depth, gr->h0, gr->ratio, gr->theta, gr->max_dt);
    if (!(rho > 0.0) || !(c > 0.0) || !(lambda > 0.0))
        return RW_ERROR(RW_EINPUT, "thermal column: rho %g, c %g, lambda %g must be > 0", rho, c, lambda);
    /* count the cells of the geometric grid */
    size_t ncell = 0;
    double zz = 0.0, h = gr->h0;
    while (zz < gr->depth * (1.0 - 1e-12)) {
        zz += h;
        h *= gr->ratio;
        ncell++;
        if (ncell > 100000)
            return RW_ERROR(RW_EINPUT, "thermal grid: more than 1e5 cells (h0 %g, depth %g)", gr->h0, gr->depth);
    }
    if (ncell < 2)
        ncell = 2;
    int rc = 0;
    rw_thermal_column *col = calloc(1, sizeof *col);
    if (!col)
        return RW_ERROR(RW_ENOMEM, "thermal column");
    col->n = ncell + 1;
    col->rho_c = rho * c;
    col->lambda = lambda;
    col->theta = gr->theta;
    col->max_dt = gr->max_dt;
    col->z = calloc(col->n, sizeof *col->z);
    col->w = calloc(col->n, sizeof *col->w);
    col->g = calloc(col->n, sizeof *col->g);
    col->T = calloc(col->n, sizeof *col->T);
    col->cp = calloc(col->n, sizeof *col->cp);
    col->dp = calloc(col->n, sizeof *col->dp);
    if (!col->z || !col->w || !col->g || !col->T || !col->cp || !col->dp) {
        rc = RW_ERROR(RW_ENOMEM, "thermal column of %zu nodes", col->n);
        goto cleanup;
    }
    /* nodes: geometric cells, the last one stretched or shrunk to end at depth */
    h = gr->h0;
    for (size_t i = 1; i < col->n; i++) {
        col->z[i] = col->z[i - 1] + h;
        h *= gr->ratio;
    }
    {
        double sc = gr->depth / col->z[col->n - 1];
        for (size_t i = 1; i < col->n; i++)
            col->z[i] *= sc;
    }
    for (size_t i = 0; i + 1 < col->n; i++)
        col->g[i] = lambda / (col->z[i + 1] - col->z[i]);
    for (size_t i = 0; i < col->n; i++) {
        double lo = i > 0 ? 0.5 * (col->z[i] - col->z[i - 1]) : 0.0;
        double hi = i + 1 < col->n ? 0.5 * (col->z[i + 1] - col->z[i]) : 0.0;
        col->w[i] = lo + hi;
    }
    rw_thermal_column_reset(col, T0);
    *out = col;
    col = NULL;
cleanup:
    rw_thermal_column_free(col);
    return rc;
}

void rw_thermal_column_free(rw_thermal_column *col)
{
    if (!col)
        return;
    free(col->z);
    free(col->w);
    free(col->g);
    free(col->T);
    free(col->cp);
    free(col->dp);
    free(col);
}

void rw_thermal_column_reset(rw_thermal_column *col, double T0)
{
    for (size_t i = 0; i < col->n; i++)
        col->T[i] = T0;
    col->T_ref = T0;
    col->e_in = col->e_lost = 0.0;
}

/* One theta step of length dt: (rho c w_i)(T' - T)/dt = theta L T' + (1 - theta) L T + b_i. */
static void column_substep(rw_thermal_column *col, double dt, double q_in, double h, double T_env)
{
    const size_t n = col->n;
    const double th = col->theta, th1 = 1.0 - th;
    const double *restrict g = col->g, *restrict w = col->w;
    double *restrict T = col->T, *restrict cp = col->cp, *restrict dp = col->dp;
    const double Ts_old = T[0];
    /* forward sweep of the Thomas algorithm, rows built on the fly */
    for (size_t i = 0; i < n; i++) {
        double m = col->rho_c * w[i] / dt;
        double gl = i > 0 ? g[i - 1] : 0.0, gr = i + 1 < n ? g[i] : 0.0;
        double diag = m + th * (gl + gr);
        double rhs = m * T[i] - th1 * (gl + gr) * T[i];
        if (i > 0)
            rhs += th1 * gl * T[i - 1];
        if (i + 1 < n)
            rhs += th1 * gr * T[i + 1];
        if (i == 0) {
            diag += th * h;
            rhs += q_in + h * T_env - th1 * h * T[0];
        }
        double a = -th * gl, c = -th * gr;
        if (i > 0) {
            double den = diag - a * cp[i - 1];
            cp[i] = c / den;
            dp[i] = (rhs - a * dp[i - 1]) / den;
        } else {
            cp[i] = c / diag;
            dp[i] = rhs / diag;
        }
    }
    T[n - 1] = dp[n - 1];
    for (size_t i = n - 1; i-- > 0;)
        T[i] = dp[i] - cp[i] * T[i + 1];
    col->e_in += q_in * dt;
    col->e_lost += h * (th * (T[0] - T_env) + th1 * (Ts_old - T_env)) * dt;
}

int rw_thermal_column_step(rw_thermal_column *col, double dt, double q_in, double h, double T_env)
{
    if (!(dt >= 0.0) || !isfinite(dt) || !isfinite(q_in) || !(h >= 0.0) || !isfinite(h) || !isfinite(T_env))
        return RW_ERROR(RW_EINPUT, "thermal column step: dt %g >= 0, q %g, h %g >= 0, T_env %g finite required",
                        dt, q_in, h, T_env);
    if (dt == 0.0)
        return 0;
    double ns = ceil(dt / col->max_dt);
    if (ns > 1e7)
        return RW_ERROR(RW_EINPUT, "thermal column step: dt %g s needs %g sub-steps of %g s", dt, ns, col->max_dt);
    size_t nsub = (size_t)ns;
    if (nsub < 1)
        nsub = 1;
    double h_dt = dt / (double)nsub;
    for (size_t k = 0; k < nsub; k++)
        column_substep(col, h_dt, q_in, h, T_env);
    if (!isfinite(col->T[0]))
        return RW_ERROR(RW_ENUMERIC, "thermal column: surface temperature is not finite");
    return 0;
}

double rw_thermal_column_surface(const rw_thermal_column *col) { return col->T[0]; }
size_t rw_thermal_column_nodes(const rw_thermal_column *col) { return col->n; }
const double *rw_thermal_column_z(const rw_thermal_column *col) { return col->z; }
const double *rw_thermal_column_T(const rw_thermal_column *col) { return col->T; }

void rw_thermal_column_energy(const rw_thermal_column *col, double *stored, double *in, double *lost)
{
    double s = 0.0;
    for (size_t i = 0; i < col->n; i++)
        s += col->w[i] * (col->T[i] - col->T_ref);
    if (stored)
        *stored = s * col->rho_c;
    if (in)
        *in = col->e_in;
    if (lost)
        *lost = col->e_lost;
}

/* ---- wheels ------------------------------------------------------------------------------- */

typedef struct pending {
    int active;
    double t, s, ds, V;
    double pc;      /* contact power, W */
    double area;    /* sum pi a b */
    double amax;    /* largest a */
    double fx;      /* sum Fx */
    double muN;     /* sum mu N (line friction) */
    double muN_law; /* sum mu(s) N (001 eq. 8) */
} pending;

struct rw_thermal {
    rw_thermal_params p;      /* numbers only (strings not kept) */
    const rw_material *wm, *rm;
    const rw_vehicle *veh;
    const rw_line *line;
    int nw;
    double beta, area_b, e_rail;
    double *radius, *J, *area_w; /* per wheel */
    int *braked;
    rw_thermal_column **col;
    rw_thermal_wheel_stats *st;
    pending *pend;
    double *clock;               /* running time incl. dwell, per wheel */
    rw_contact_sink next;
};

int rw_thermal_new(rw_thermal **out, const rw_thermal_params *p, const rw_material *wheel,
                   const rw_material *rail, const rw_vehicle *vehicle, const rw_line *line, int nwheels)
{
    *out = NULL;
    if (nwheels < 1 || nwheels > 4096)
        return RW_ERROR(RW_EINPUT, "thermal: %d wheels", nwheels);
    if (!wheel)
        return RW_ERROR(RW_EINPUT, "thermal: the wheel material is required");
    if (vehicle && (size_t)(nwheels + 1) / 2 > vehicle->npairs)
        return RW_ERROR(RW_EINPUT, "thermal: %d wheels but the vehicle has %zu wheel pairs", nwheels,
                        vehicle->npairs);
    if (p->modulus == RW_THERMAL_MODULUS_PAIR && !rail)
        return RW_ERROR(RW_EINPUT, "thermal: modulus 'pair' needs the rail material");
    const rw_brake_block *b = &p->block;
    if (!(b->density > 0) || !(b->specific_heat > 0) || !(b->conductivity > 0) || !(b->length > 0) ||
        !(b->width > 0) || !(b->mu_k > 0) || b->count < 1)
        return RW_ERROR(RW_EINPUT, "thermal: brake block data must be > 0 (density, c_p, lambda, size, mu_k, count)");
    if (p->brake_force == RW_THERMAL_BRAKE_PAPER001) {
        const rw_friction law = {p->mu0, p->mu_A0, p->mu_B0};
        RW_CHECK(rw_friction_check(&law));
    }
    int rc = 0;
    rw_thermal *th = calloc(1, sizeof *th);
    if (!th)
        return RW_ERROR(RW_ENOMEM, "thermal");
    th->p = *p;
    th->p.block.name = th->p.block.source = NULL;
    th->wm = wheel;
    th->rm = rail;
    th->veh = vehicle;
    th->line = line;
    th->nw = nwheels;
    size_t n = (size_t)nwheels;
    th->radius = calloc(n, sizeof *th->radius);
    th->J = calloc(n, sizeof *th->J);
    th->area_w = calloc(n, sizeof *th->area_w);
    th->braked = calloc(n, sizeof *th->braked);
    th->col = calloc(n, sizeof *th->col);
    th->st = calloc(n, sizeof *th->st);
    th->pend = calloc(n, sizeof *th->pend);
    th->clock = calloc(n, sizeof *th->clock);
    if (!th->radius || !th->J || !th->area_w || !th->braked || !th->col || !th->st || !th->pend || !th->clock) {
        rc = RW_ERROR(RW_ENOMEM, "thermal: %d wheels", nwheels);
        goto cleanup;
    }
    const double band = p->band_width > 0.0 ? p->band_width : b->width;
    for (int w = 0; w < nwheels; w++) {
        double R = p->wheel_radius, J = 0.0;
        int braked = 1;
        if (vehicle) {
            const rw_vehicle_body *bd = &vehicle->p.bodies[vehicle->pairs[w / 2].body];
            if (!(R > 0.0))
                R = bd->wheel_radius;
            J = bd->wheel_inertia;
            braked = vehicle->braked[w / 2];
        }
        if (!(R > 0.0)) {
            rc = RW_ERROR(RW_EINPUT, "thermal: wheel %d has no radius (set thermal.wheel_radius or a vehicle)", w);
            goto cleanup;
        }
        th->radius[w] = R;
        th->J[w] = J;
        th->braked[w] = braked;
        th->area_w[w] = 2.0 * M_PI * R * band;
        RW_TRY(rw_thermal_column_new(&th->col[w], &p->grid, wheel->density, wheel->specific_heat,
                                     wheel->conductivity, p->initial));
    }
    /* 001 eq. 1 with the faces of all blocks against the band they sweep */
    th->area_b = (double)b->count * b->length * b->width;
    if (p->beta > 0.0) {
        th->beta = p->beta;
    } else {
        double kw = wheel->conductivity / (wheel->density * wheel->specific_heat);
        double kb = b->conductivity / (b->density * b->specific_heat);
        th->beta = rw_thermal_partition(kw, wheel->conductivity, th->area_w[0], kb, b->conductivity, th->area_b);
    }
    {
        const rw_material *r = rail ? rail : wheel;
        th->e_rail = sqrt(r->conductivity * r->density * r->specific_heat);
    }
    rw_thermal_reset(th);
    *out = th;
    th = NULL;
cleanup:
    rw_thermal_free(th);
    return rc;
}

void rw_thermal_free(rw_thermal *th)
{
    if (!th)
        return;
    if (th->col)
        for (int w = 0; w < th->nw; w++)
            rw_thermal_column_free(th->col[w]);
    free(th->col);
    free(th->radius);
    free(th->J);
    free(th->area_w);
    free(th->braked);
    free(th->st);
    free(th->pend);
    free(th->clock);
    free(th);
}

void rw_thermal_reset(rw_thermal *th)
{
    for (int w = 0; w < th->nw; w++) {
        rw_thermal_column_reset(th->col[w], th->p.initial);
        memset(&th->st[w], 0, sizeof th->st[w]);
        th->st[w].peak = th->p.initial;
        memset(&th->pend[w], 0, sizeof th->pend[w]);
        th->clock[w] = 0.0;
    }
}

double rw_thermal_beta(const rw_thermal *th) { return th->beta; }

double rw_thermal_band_area(const rw_thermal *th, int wheel)
{
    return wheel >= 0 && wheel < th->nw ? th->area_w[wheel] : 0.0;
}

double rw_thermal_surface(const rw_thermal *th, int wheel)
{
    return wheel >= 0 && wheel < th->nw ? rw_thermal_column_surface(th->col[wheel]) : th->p.initial;
}

const rw_thermal_column *rw_thermal_wheel_column(const rw_thermal *th, int wheel)
{
    return wheel >= 0 && wheel < th->nw ? th->col[wheel] : NULL;
}

const rw_thermal_wheel_stats *rw_thermal_stats(const rw_thermal *th, int wheel)
{
    return wheel >= 0 && wheel < th->nw ? &th->st[wheel] : NULL;
}

double rw_thermal_line_rail_force(const rw_thermal *th, int wheel, double s, double V)
{
    if (!th->veh || !th->line || wheel < 0 || wheel >= th->nw || !th->braked[wheel])
        return 0.0;
    if (rw_line_phase_at(th->line, s) != RW_LINE_BRAKING)
        return 0.0;
    double a = rw_line_acceleration(th->line, s);
    if (!(a < 0.0))
        return 0.0;
    /* the rail forces of the train's braked wheels decelerate the translating mass of
     * the train; running resistance helps; the spin inertia is the J term of 001 eq. 5 */
    double F = th->veh->train_mass * (-a) - rw_vehicle_resistance(th->veh, V);
    /* this wheel's half of its pair's share of the braking effort (vehicle.h) */
    return F > 0.0 ? -0.5 * rw_vehicle_pair_effort(th->veh, (size_t)(wheel / 2), -F) : 0.0;
}

int rw_thermal_advance(rw_thermal *th, int wheel, double dt, const rw_thermal_input *in, double s)
{
    if (wheel < 0 || wheel >= th->nw)
        return RW_ERROR(RW_EINPUT, "thermal: wheel %d outside [0, %d)", wheel, th->nw);
    if (!(in->brake_power >= 0.0) || !(in->contact_power >= 0.0) || !(in->contact_area >= 0.0) ||
        !isfinite(in->V))
        return RW_ERROR(RW_EINPUT, "thermal: powers %g, %g W and contact area %g must be >= 0", in->brake_power,
                        in->contact_power, in->contact_area);
    const rw_thermal_params *p = &th->p;
    const double Aw = th->area_w[wheel];
    const double beta = th->beta, chi = p->contact_partition;
    const double q_in = (beta * in->brake_power + chi * in->contact_power) / Aw;
    /* surfaces of the band: under the blocks while braking, under the rail, free */
    double covered = (in->brake_power > 0.0 ? th->area_b : 0.0) + in->contact_area;
    double share = 1.0 - covered / Aw;
    if (share < 0.0)
        share = 0.0;
    const double hc = rw_thermal_convection(p->alpha_v, p->alpha_min, in->V) * share;
    double hwr = p->rail_conductance;
    if (p->rail_chill == RW_THERMAL_CHILL_TRANSIENT && hwr > 0.0) {
        double V = fabs(in->V);
        if (V > 0.0 && in->contact_a > 0.0) {
            double tc = 2.0 * in->contact_a / V;
            double hr = 2.0 * th->e_rail / sqrt(M_PI * tc); /* rail held at a surface step for t_c */
            hwr = 1.0 / (1.0 / hwr + 1.0 / hr);
        }
    }
    const double hr = hwr * in->contact_area / Aw;
    const double h = hc + hr;
    const double Tenv = h > 0.0 ? (hc * p->ambient + hr * p->rail_temperature) / h : p->ambient;
    double lost0;
    rw_thermal_column_energy(th->col[wheel], NULL, NULL, &lost0);
    RW_CHECK(rw_thermal_column_step(th->col[wheel], dt, q_in, h, Tenv));
    double lost1;
    rw_thermal_column_energy(th->col[wheel], NULL, NULL, &lost1);
    rw_thermal_wheel_stats *st = &th->st[wheel];
    const double Ts = rw_thermal_column_surface(th->col[wheel]);
    double dl = (lost1 - lost0) * Aw;
    /* split the loss by the two surface terms at the end-of-step temperature */
    double lc = hc * (Ts - p->ambient), lr = hr * (Ts - p->rail_temperature);
    double den = lc + lr;
    double fc = fabs(den) > 0.0 ? lc / den : (h > 0.0 ? hc / h : 0.0);
    st->convection += dl * fc;
    st->chill += dl * (1.0 - fc);
    st->brake_energy += in->brake_power * dt;
    st->brake_heat += beta * in->brake_power * dt;
    st->contact_heat += chi * in->contact_power * dt;
    if (in->brake_power > st->max_brake_power)
        st->max_brake_power = in->brake_power;
    th->clock[wheel] += dt;
    st->time = th->clock[wheel];
    if (Ts > st->peak) {
        st->peak = Ts;
        st->peak_distance = s;
        st->peak_time = th->clock[wheel];
    }
    return 0;
}

void rw_thermal_fill_state(const rw_thermal *th, rw_contact_state *s, double T)
{
    const rw_thermal_params *p = &th->p;
    double nuw = rw_thermal_poisson(th->wm->poisson, p->nu_slope, T);
    double Gw = th->wm->youngs_modulus * rw_thermal_kE(T) / (2.0 * (1.0 + nuw));
    s->temperature = T;
    s->density = rw_thermal_density(th->wm->density, T); /* wear mass -> depth (001 §4.2) */
    if (p->modulus == RW_THERMAL_MODULUS_PAIR && th->rm) {
        double Tr = p->rail_temperature;
        double nur = rw_thermal_poisson(th->rm->poisson, p->nu_slope, Tr);
        double Gr = th->rm->youngs_modulus * rw_thermal_kE(Tr) / (2.0 * (1.0 + nur));
        s->G = 2.0 * Gw * Gr / (Gw + Gr); /* Kalker: 2/G = 1/G1 + 1/G2 */
        s->nu = 0.5 * (nuw + nur);
    } else {
        s->G = Gw; /* 001 §4.1: the shear modulus at the wheel temperature */
        s->nu = nuw;
    }
}

/* ---- the sink -------------------------------------------------------------------------------- */

/* Brake and contact inputs of a pending sample. */
static void pending_input(const rw_thermal *th, int w, const pending *pd, rw_thermal_input *in)
{
    const rw_thermal_params *p = &th->p;
    memset(in, 0, sizeof *in);
    in->V = pd->V;
    in->contact_power = pd->pc;
    in->contact_area = pd->area;
    in->contact_a = pd->amax;
    if (!th->braked[w] || rw_line_phase_at(th->line, pd->s) != RW_LINE_BRAKING)
        return;
    double a = rw_line_acceleration(th->line, pd->s);
    if (!(a < 0.0))
        return;
    double f = 0.0;
    switch (p->brake_force) {
    case RW_THERMAL_BRAKE_CONTACT: f = -pd->fx; break;
    case RW_THERMAL_BRAKE_ADHESION: f = pd->muN; break;
    case RW_THERMAL_BRAKE_PAPER001: f = pd->muN_law; break;
    default: f = rw_thermal_line_rail_force(th, w, pd->s, pd->V); break;
    }
    const double R = th->radius[w];
    double Fb = rw_thermal_block_force(f, th->J[w], R, a / R, p->block.count, p->block.mu_k);
    in->brake_power = rw_thermal_brake_power(Fb, p->block.count, p->block.mu_k, pd->V / R, R);
}

/* Cool at rest over the dwell of stations in (s0, s1]: no brake, no air speed, the
 * wheel standing on the rail over the patch of the last sample. */
static int dwell_between(rw_thermal *th, int w, double s0, double s1, const pending *pd)
{
    if (!th->p.dwell)
        return 0;
    const rw_line_params *lp = rw_line_get_params(th->line);
    for (size_t i = 0; i < lp->speed.nstations; i++) {
        const rw_line_station *stn = &lp->speed.stations[i];
        if (stn->dwell > 0.0 && stn->position > s0 && stn->position <= s1) {
            rw_thermal_input rest = {0};
            rest.contact_area = pd->area;
            rest.contact_a = pd->amax;
            RW_CHECK(rw_thermal_advance(th, w, stn->dwell, &rest, stn->position));
        }
    }
    return 0;
}

/* Advance wheel w over its pending sample; (t1, s1) of the next sample when has_next. */
static int finalize(rw_thermal *th, int w, int has_next, double t1, double s1)
{
    pending *pd = &th->pend[w];
    if (!pd->active)
        return 0;
    double V = pd->V > th->p.v_min ? pd->V : th->p.v_min;
    double dt = has_next && t1 > pd->t ? t1 - pd->t : pd->ds / V;
    rw_thermal_input in;
    pending_input(th, w, pd, &in);
    pd->active = 0;
    RW_CHECK(rw_thermal_advance(th, w, dt, &in, pd->s));
    return dwell_between(th, w, pd->s, has_next ? s1 : pd->s + pd->ds, pd);
}

int rw_thermal_push(void *ctx, const rw_contact_state *st)
{
    rw_thermal *th = ctx;
    if (!th->line || !th->veh)
        return RW_ERROR(RW_EINPUT, "thermal sink: the model needs the vehicle and the line");
    const int w = st->wheel;
    if (w < 0 || w >= th->nw)
        return RW_ERROR(RW_EINPUT, "thermal sink: wheel %d outside [0, %d)", w, th->nw);
    pending *pd = &th->pend[w];
    if (pd->active && (st->t != pd->t || st->distance != pd->s))
        RW_CHECK(finalize(th, w, 1, st->t, st->distance));
    if (!pd->active) {
        memset(pd, 0, sizeof *pd);
        pd->active = 1;
        pd->t = st->t;
        pd->s = st->distance;
        pd->ds = st->ds;
        pd->V = st->V;
    }
    if (st->N > 0.0) {
        const rw_friction law = {th->p.mu0, th->p.mu_A0, th->p.mu_B0};
        const double mu_law = rw_friction_mu(&law, rw_thermal_slip_speed(st)); /* 001 eq. 8 */
        const double mu = th->p.brake_force == RW_THERMAL_BRAKE_PAPER001 ? mu_law : st->mu;
        double pc = th->p.contact_power == RW_THERMAL_PC_SLIP
                        ? rw_thermal_contact_power_slip(mu, st->N, st->V, st->V * (1.0 - st->xi))
                        : rw_thermal_contact_power_creep(st);
        if (isfinite(pc))
            pd->pc += pc;
        if (st->a > 0.0 && st->b > 0.0) {
            pd->area += M_PI * st->a * st->b;
            if (st->a > pd->amax)
                pd->amax = st->a;
        }
        pd->fx += st->Fx;
        pd->muN += st->mu * st->N;
        pd->muN_law += mu_law * st->N;
    }
    if (!th->next.push)
        return 0;
    rw_contact_state out = *st;
    rw_thermal_fill_state(th, &out, rw_thermal_column_surface(th->col[w]));
    if (th->p.creep == RW_THERMAL_KEEP_FORCE && out.G > 0.0) {
        /* Kalker linear theory F ~ G xi: the same forces from the softer steel */
        double G_in = st->G;
        if (!(G_in > 0.0)) {
            rw_contact_state ref = *st;
            rw_thermal_fill_state(th, &ref, 20.0);
            G_in = ref.G;
        }
        const double k = G_in / out.G;
        out.xi *= k;
        out.eta *= k;
        out.phi *= k;
    }
    return th->next.push(th->next.ctx, &out);
}

int rw_thermal_flush(rw_thermal *th)
{
    for (int w = 0; w < th->nw; w++)
        RW_CHECK(finalize(th, w, 0, 0.0, 0.0));
    return 0;
}

rw_contact_sink rw_thermal_sink(rw_thermal *th, const rw_contact_sink *next)
{
    return rw_contact_sink_chain(&th->next, next, rw_thermal_push, th);
}
