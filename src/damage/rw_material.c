/* railwear — wheel and rail materials (data/materials/<grade>.yaml). */
#include "railwear/material.h"

#include <math.h>
#include <stddef.h>

#include "railwear/error.h"

static const char *const kind_names[] = {"wheel", "rail", NULL};

static int material_validate(void *obj, const char *where)
{
    const rw_material *m = obj;
    if (m->wear.law == RW_WEARLAW_USFD_HR_TEMP) {
        int want = m->kind == RW_MATERIAL_RAIL ? RW_WEARLAW_HR_RAIL : RW_WEARLAW_HR_WHEEL;
        if (m->wear.hr_temp.form != want)
            return RW_ERROR(RW_EINPUT, "%s: wear.hr_temp.form is '%s' but the material is a %s steel",
                            where, kind_names[m->wear.hr_temp.form == RW_WEARLAW_HR_RAIL],
                            kind_names[m->kind]);
    }
    if (m->rcf.beta >= 0.0)
        return RW_ERROR(RW_EINPUT, "%s: rcf.beta = %g must be negative (004: -1.02)", where, m->rcf.beta);
    return 0;
}

static const rw_cfg_key material_keys[] = {
    {.name = "name", .type = RW_CFG_STRING, .flags = RW_CFG_REQUIRED, .offset = offsetof(rw_material, name),
     .help = "steel grade"},
    {.name = "kind", .type = RW_CFG_ENUM, .flags = RW_CFG_REQUIRED, .enum_names = kind_names,
     .offset = offsetof(rw_material, kind), .help = "wheel or rail steel"},
    {.name = "source", .type = RW_CFG_STRING, .def = "", .offset = offsetof(rw_material, source),
     .help = "where the values come from"},
    {.name = "hardness", .type = RW_CFG_DOUBLE, .unit = "HB", .flags = RW_CFG_REQUIRED, .min = 50,
     .max = 900, .offset = offsetof(rw_material, hardness), .help = "Brinell hardness (000 Table 1)"},
    {.name = "density", .type = RW_CFG_DOUBLE, .unit = "kg/m^3", .def = "7850", .min = 1000, .max = 20000,
     .offset = offsetof(rw_material, density), .help = "mass density (001 Table 2)"},
    {.name = "youngs_modulus", .type = RW_CFG_DOUBLE, .unit = "GPa", .scale = 1e9, .def = "210",
     .min = 1, .max = 1000, .offset = offsetof(rw_material, youngs_modulus), .help = "Young's modulus"},
    {.name = "poisson", .type = RW_CFG_DOUBLE, .def = "0.283", .min = 0, .max = 0.5,
     .offset = offsetof(rw_material, poisson), .help = "Poisson ratio"},
    {.name = "specific_heat", .type = RW_CFG_DOUBLE, .unit = "J/(kg K)", .def = "460", .min = 1, .max = 10000,
     .offset = offsetof(rw_material, specific_heat), .help = "specific heat capacity c_p"},
    {.name = "conductivity", .type = RW_CFG_DOUBLE, .unit = "W/(m K)", .def = "51.9", .min = 0.01, .max = 1000,
     .offset = offsetof(rw_material, conductivity), .help = "thermal conductivity lambda"},
    {.name = "yield_strength", .type = RW_CFG_DOUBLE, .unit = "MPa", .scale = 1e6, .flags = RW_CFG_REQUIRED,
     .min = 1, .max = 5000, .offset = offsetof(rw_material, yield_strength),
     .help = "yield strength sigma_y (003 eq. 3 risk index)"},
    {.name = "shear_yield", .type = RW_CFG_DOUBLE, .unit = "MPa", .scale = 1e6, .flags = RW_CFG_REQUIRED,
     .min = 1, .max = 3000, .offset = offsetof(rw_material, shear_yield),
     .help = "yield limit in shear k (004 eq. 6, FI_surf)"},
    {.name = "rcf", .type = RW_CFG_SECTION, .sub = &rw_rcf_law_schema, .offset = offsetof(rw_material, rcf),
     .help = "Basquin crack law (004 §4.2)"},
    {.name = "wear", .type = RW_CFG_SECTION, .sub = &rw_wearlaw_schema, .offset = offsetof(rw_material, wear),
     .help = "wear law of this body"},
};

const rw_cfg_schema rw_material_schema = RW_CFG_SCHEMA("material", rw_material,
                                                       material_keys, material_validate);

int rw_material_load(const char *path, rw_material *out)
{
    return rw_cfg_load(&rw_material_schema, path, NULL, 0, out);
}

void rw_material_free(rw_material *m)
{
    if (m)
        rw_cfg_free(&rw_material_schema, m);
}

int rw_material_hardness_ratio(double *out, const rw_material *wheel, const rw_material *rail)
{
    if (!(wheel->hardness > 0.0) || !(rail->hardness > 0.0))
        return RW_ERROR(RW_EINPUT, "hardness ratio: hardness must be > 0 (wheel %g, rail %g)",
                        wheel->hardness, rail->hardness);
    *out = rail->hardness / wheel->hardness; /* 000: Hr = rail / wheel (278/289 = 0.96) */
    return 0;
}

double rw_material_shear_modulus(const rw_material *m)
{
    return m->youngs_modulus / (2.0 * (1.0 + m->poisson));
}
