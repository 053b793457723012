/* railwear — local wear laws: depth removed per metre rolled at one FASTSIM cell
 * (PHYSICS §6).
 *
 * Laws are a table chosen by name in the material YAML (`wear: law: ...`):
 *   "usfd"          USFD T-gamma, R8T wheel vs UIC60 900A rail, dry
 *                   (002 eq. 19, 004 eq. 2, 001 eq. 16); the same K_w for
 *                   both bodies, each divided by its own density (002 eq. 20).
 *   "usfd_hr_temp"  hardness-ratio and ambient-temperature law of 000 §3,
 *                   wheel and rail forms separately (000 eqs. 2–7).
 *   "archard"       Archard, local form of 003 eq. 5: dz = k p_n |s| / H per
 *                   unit sliding distance.
 *
 * UNITS.  The laws are stated in their lab units and stored so in the
 * parameter structs: wear index I_w in N/mm^2, wear rate K_w in
 * ug/(m mm^2).  The kernels take SI inputs (Pa, m/s) and return SI; the
 * conversion happens once, here:
 *   I_w [N/mm^2] = |p_t| [Pa] * |s| [m/s] / V [m/s] * 1e-6
 *   depth rate [m/m] = K_w [ug/(m mm^2)] * 1e-3 / rho [kg/m^3]
 * (K_w ug/(m mm^2) / rho ug/mm^3 = mm^3 removed per m rolled per mm^2 = mm/m,
 *  and rho[ug/mm^3] = rho[kg/m^3]; mm/m * 1e-3 = m/m).
 *
 * The rate is the depth (m) removed per metre rolled at a point of the
 * surface while it lies in that cell; wearacc integrates it over x and divides
 * by 2 pi R (wheel) or l_track (rail) (PHYSICS §7).  Stick cells (s = 0) wear
 * nothing under every law.
 *
 * USFD CONSTANT c3.  002 and 004 print K_w = 61.9 I_w - 4778.7 above 77.2, which
 * drops from 55.1 to ~0 at the transition (61.9 * 77.2 = 4778.7); 001 prints
 * -4723, which keeps the law continuous.  c3 is a material parameter; the
 * DEFAULT is the continuous 4723 (set c3: 4778.7 to reproduce the print). */
#ifndef RAILWEAR_WEARLAW_H
#define RAILWEAR_WEARLAW_H

#include <stddef.h>

#include "railwear/config.h"

enum {
    RW_WEARLAW_USFD = 0,
    RW_WEARLAW_USFD_HR_TEMP = 1,
    RW_WEARLAW_ARCHARD = 2,
    RW_WEARLAW_COUNT = 3
};

/* f(Hr) form of 000 eq. 4 (wheel) or eq. 6 (rail). */
enum { RW_WEARLAW_HR_WHEEL = 0, RW_WEARLAW_HR_RAIL = 1 };

/* USFD T-gamma (lab units: K in ug/(m mm^2), thresholds in N/mm^2). */
typedef struct rw_wearlaw_usfd {
    double k1;  /* mild slope, 5.3 */
    double t1;  /* mild/severe threshold, 10.4 */
    double k2;  /* severe plateau, 55.1 (001 prints 55) */
    double t2;  /* severe/catastrophic threshold, 77.2 */
    double k3;  /* catastrophic slope, 61.9 */
    double c3;  /* catastrophic offset, 4723 (continuous; 002/004 print 4778.7) */
} rw_wearlaw_usfd;
#define RW_WEARLAW_USFD_INIT { 5.3, 10.4, 55.1, 77.2, 61.9, 4723.0 }

/* 000 §3: K = f(Hr) f(T) K1_0 min(I_w, i_sat).  Wheel form (DEFAULT):
 *   f(Hr) = a (1 - b exp(-c Hr)); rail form: f(Hr) = a exp(b Hr) (c unused).
 *   f(T) = [f(Hr) K1_0 + m(Hr) (T - t_ref)] / [f(Hr) K1_0], floored at 0
 *          (000 eq. 7 prints K1_0^w in the rail numerator: typo, K1_0 of the body)
 *   m(Hr) = m1 Hr + m2 for Hr < hr_break, m3 above.
 *   Severe/catastrophic regimes: the mild value at I_w = i_sat = 25 N/mm^2
 *   (000 §4). */
typedef struct rw_wearlaw_hrtemp {
    int form;          /* RW_WEARLAW_HR_WHEEL | RW_WEARLAW_HR_RAIL */
    double a, b, c;    /* f(Hr) coefficients */
    double k1_0;       /* reference mild slope, ug/(m mm^2) per N/mm^2 */
    double m1, m2, m3; /* m(Hr), per degC */
    double hr_break;   /* 1.2 */
    double i_sat;      /* N/mm^2, 25 */
    double t_ref;      /* degC, 20 */
} rw_wearlaw_hrtemp;
#define RW_WEARLAW_HRTEMP_WHEEL_INIT \
    { RW_WEARLAW_HR_WHEEL, 4.6185, 3.5597, 1.6554, 5.1135, 0.4671, -0.5302, 0.0303, 1.2, 25.0, 20.0 }
#define RW_WEARLAW_HRTEMP_RAIL_INIT \
    { RW_WEARLAW_HR_RAIL, 14.3282, -2.891, 0.0, 1.8111, 0.4015, -0.4613, 0.0217, 1.2, 25.0, 20.0 }

/* Archard (003): dimensionless k, hardness H in Pa (YAML: MPa). */
typedef struct rw_wearlaw_archard {
    double k;         /* 1e-3 */
    double hardness;  /* 2943e6 Pa */
} rw_wearlaw_archard;
#define RW_WEARLAW_ARCHARD_INIT { 1e-3, 2943e6 }

/* The `wear:` section of a material. */
typedef struct rw_wearlaw_params {
    int law;                    /* RW_WEARLAW_* (YAML: law name) */
    rw_wearlaw_usfd usfd;       /* `usfd:` */
    rw_wearlaw_hrtemp hr_temp;  /* `hr_temp:` */
    rw_wearlaw_archard archard; /* `archard:` */
} rw_wearlaw_params;

extern const rw_cfg_schema rw_wearlaw_schema;
extern const char *const rw_wearlaw_names[]; /* NULL-terminated, index = RW_WEARLAW_* */

/* Everything a law needs for one body at one contact (set up once per contact). */
typedef struct rw_wearlaw_eval {
    int law;
    const rw_wearlaw_params *p;
    double density;          /* of the wearing body, kg/m^3 */
    double hardness_ratio;   /* Hr = H_rail / H_wheel (000) */
    double temperature;      /* degC */
    double kmild;            /* usfd_hr_temp: f(Hr) f(T) K1_0 (lab units) */
    double rate_scale;       /* 1e-3 / density: K_w -> m/m */
} rw_wearlaw_eval;

/* Per-cell kernel: out[i] = depth rate (m/m) of cell i.  Inputs SI, flat arrays
 * as the FASTSIM workspace holds them (tractions px, py in Pa, slip velocity
 * sx, sy in m/s), V > 0 the rolling speed. */
typedef void (*rw_wearlaw_rates_fn)(const rw_wearlaw_eval *e, size_t n,
                                    const double *restrict pn, const double *restrict px,
                                    const double *restrict py, const double *restrict sx,
                                    const double *restrict sy, double V, double *restrict out);

/* Wheel (ew) and rail (er) rates of the same cells in one pass, for two bodies whose
 * law has one curve (same_curve): what differs is only a per-body scale. */
typedef void (*rw_wearlaw_pair_fn)(const rw_wearlaw_eval *ew, const rw_wearlaw_eval *er, size_t n,
                                   const double *restrict pn, const double *restrict px,
                                   const double *restrict py, const double *restrict sx,
                                   const double *restrict sy, double V, double *restrict out_w,
                                   double *restrict out_r);

typedef struct rw_wearlaw_type {
    const char *name;
    rw_wearlaw_rates_fn rates;
    /* non-zero when wheel and rail evaluations of this law (both bodies using it)
       share the curve of the cells and differ only in a scale */
    int (*same_curve)(const rw_wearlaw_eval *ew, const rw_wearlaw_eval *er);
    rw_wearlaw_pair_fn pair;
    const char *help;
} rw_wearlaw_type;

/* Law by index (NULL when out of range) and index by name (-1 when unknown). */
const rw_wearlaw_type *rw_wearlaw_get(int law);
int rw_wearlaw_find(const char *name);

/* Defaults of the `wear:` section: usfd, all three parameter sets at their defaults. */
void rw_wearlaw_params_default(rw_wearlaw_params *out);

/* Prepare the evaluation of `p` for a body of `density` (kg/m^3) at hardness
 * ratio Hr and temperature T (degC).  RW_EINPUT for density <= 0, Hr <= 0 with
 * usfd_hr_temp, H <= 0 with archard, unknown law. */
int rw_wearlaw_eval_init(rw_wearlaw_eval *out, const rw_wearlaw_params *p, double density,
                         double hardness_ratio, double temperature);

/* Evaluate n cells with the law of e (dispatch through the table). */
void rw_wearlaw_rates(const rw_wearlaw_eval *e, size_t n, const double *restrict pn,
                      const double *restrict px, const double *restrict py,
                      const double *restrict sx, const double *restrict sy, double V,
                      double *restrict out);

/* Wheel (ew) and rail (er) rates of the same n cells: where both bodies use the same
 * law and its same_curve holds (USFD with equal coefficients: one T-gamma curve for
 * the pair; the 000 law with equal saturation, the bodies' f(Hr) f(T) a scale;
 * Archard, k/H a scale) the cells are evaluated once; the results equal two
 * rw_wearlaw_rates calls bit for bit. */
void rw_wearlaw_rates_pair(const rw_wearlaw_eval *ew, const rw_wearlaw_eval *er, size_t n,
                           const double *restrict pn, const double *restrict px, const double *restrict py,
                           const double *restrict sx, const double *restrict sy, double V,
                           double *restrict out_w, double *restrict out_r);

/* ---- scalar pieces (lab units unless stated), for tests and reports ---------------- */

/* I_w in N/mm^2 from |p_t| (Pa), |s| (m/s), V (m/s). */
double rw_wearlaw_index(double pt_abs, double slip_abs, double V);
/* K_w ug/(m mm^2) -> depth rate m/m for density rho (kg/m^3). */
double rw_wearlaw_kw_to_rate(double kw, double rho);
/* USFD K_w(I_w), ug/(m mm^2). */
double rw_wearlaw_usfd_kw(const rw_wearlaw_usfd *p, double iw);
/* 000: f(Hr), m(Hr), f(T) (floored at 0), K(I_w). */
double rw_wearlaw_hr_factor(const rw_wearlaw_hrtemp *p, double hr);
double rw_wearlaw_hr_m(const rw_wearlaw_hrtemp *p, double hr);
double rw_wearlaw_temp_factor(const rw_wearlaw_hrtemp *p, double hr, double t);
double rw_wearlaw_hrtemp_kw(const rw_wearlaw_hrtemp *p, double hr, double t, double iw);
/* Archard depth rate (m/m) for p_n (Pa), |s| (m/s), V (m/s). */
double rw_wearlaw_archard_rate(const rw_wearlaw_archard *p, double pn, double slip_abs, double V);

/* ---- ambient temperature schedule (000 §4: monthly temperatures) -------------------- */

enum { RW_TSCHED_MILEAGE = 0, RW_TSCHED_STEP = 1 };

/* Piecewise constant: temperature[i] holds from at[i] (km of mileage, or wheel
 * step index) up to at[i+1]; before at[0] temperature[0]. */
typedef struct rw_temperature_schedule {
    int by;               /* RW_TSCHED_MILEAGE (YAML "mileage", km) | RW_TSCHED_STEP ("step") */
    double *at;           /* as written: km of mileage (by mileage) or step index (by step) */
    size_t nat;
    double *temperature;  /* degC */
    size_t ntemperature;
} rw_temperature_schedule;

extern const rw_cfg_schema rw_temperature_schedule_schema;

/* Temperature at x (km of mileage, or step index, as `by` says); `fallback` when
 * the schedule is empty. */
double rw_temperature_schedule_at(const rw_temperature_schedule *s, double x, double fallback);

#endif
