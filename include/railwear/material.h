/* railwear — wheel and rail steels (data/materials/<name>.yaml).
 *
 * A material holds its hardness (000 Table 1 where the paper gives it), its
 * thermal and elastic data (001 Table 2), the strength values used by the RCF
 * model and risk indices, the Basquin crack law (004) and the wear law of the
 * body (wearlaw.h).  Example file:
 *
 *   name: ER9
 *   kind: wheel
 *   hardness: 289          # HB
 *   density: 7850          # kg/m^3
 *   youngs_modulus: 210    # GPa
 *   poisson: 0.283
 *   specific_heat: 460     # J/(kg K)
 *   conductivity: 51.9     # W/(m K)
 *   yield_strength: 580    # MPa
 *   shear_yield: 335       # MPa
 *   rcf: {alpha: 8.9e5, beta: -1.02, crack_ratio: 9}
 *   wear: {law: usfd_hr_temp, hr_temp: {form: wheel}}
 *
 * In a case file the material is included by path:
 *   wheel_material: ../data/materials/ER9.yaml
 * (a SECTION given as a string is an include; see config.h). */
#ifndef RAILWEAR_MATERIAL_H
#define RAILWEAR_MATERIAL_H

#include "railwear/config.h"
#include "railwear/rcf.h"
#include "railwear/wearlaw.h"

enum { RW_MATERIAL_WHEEL = 0, RW_MATERIAL_RAIL = 1 };

/* Brinell HB (kgf/mm^2 of the ball's indentation) to Pa. */
#define RW_HB_TO_PA 9.80665e6

typedef struct rw_material {
    char *name;
    int kind;                 /* RW_MATERIAL_WHEEL | RW_MATERIAL_RAIL */
    char *source;             /* where the numbers come from (free text) */
    double hardness;          /* Brinell HB (dimensionless number, as tabulated) */
    double density;           /* kg/m^3 */
    double youngs_modulus;    /* Pa (YAML GPa) */
    double poisson;           /* - */
    double specific_heat;     /* J/(kg K) */
    double conductivity;      /* W/(m K) */
    double yield_strength;    /* Pa (YAML MPa): sigma_y of 003 eq. 3 */
    double shear_yield;       /* Pa (YAML MPa): k of 004 eq. 6 and FI_surf */
    rw_rcf_law rcf;           /* `rcf:` */
    rw_wearlaw_params wear;   /* `wear:` */
} rw_material;

extern const rw_cfg_schema rw_material_schema;

/* Load a material file (RW_EINPUT with file:line:column on bad input). */
int rw_material_load(const char *path, rw_material *out);
/* Free what the loader allocated (not m itself); NULL ok. */
void rw_material_free(rw_material *m);

/* Hardness ratio of 000: Hr = H_rail / H_wheel (RW_EINPUT when a hardness <= 0). */
int rw_material_hardness_ratio(double *out, const rw_material *wheel, const rw_material *rail);

/* Shear modulus E / (2 (1 + nu)), Pa. */
double rw_material_shear_modulus(const rw_material *m);

#endif
