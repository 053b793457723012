/* railwear — track models behind one interface: rigid, lumped per wheel (003 Table 3),
 * and the sparse finite-element window (rw_track_fe.c).  See track.h. */
#include "railwear/track.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/track_fe.h"

const char *const rw_track_model_names[] = {"rigid", "lumped", "fe_ballasted", "fe_slab", NULL};

/* ---- configuration schema ------------------------------------------------ */

#define RAILK(f) offsetof(rw_track_rail_params, f)
static const rw_cfg_key rail_keys[] = {
    {.name = "E", .type = RW_CFG_DOUBLE, .unit = "GPa", .scale = 1e9, .min = 1, .max = 1000, .def = "205.9",
     .offset = RAILK(E), .help = "Young's modulus of the rail steel"},
    {.name = "G", .type = RW_CFG_DOUBLE, .unit = "GPa", .scale = 1e9, .min = 1, .max = 1000, .def = "79",
     .offset = RAILK(G), .help = "shear modulus of the rail steel"},
    {.name = "I_vertical", .type = RW_CFG_DOUBLE, .unit = "cm^4", .scale = 1e-8, .min = 1, .max = 1e5, .def = "3217",
     .offset = RAILK(I_vert), .help = "second moment of area for vertical bending (CHN60 3217)"},
    {.name = "I_lateral", .type = RW_CFG_DOUBLE, .unit = "cm^4", .scale = 1e-8, .min = 1, .max = 1e5, .def = "524",
     .offset = RAILK(I_lat), .help = "second moment of area for lateral bending (CHN60 524)"},
    {.name = "J_torsion", .type = RW_CFG_DOUBLE, .unit = "cm^4", .scale = 1e-8, .min = 1, .max = 1e5, .def = "200",
     .offset = RAILK(J_tors), .help = "torsion constant of the rail section (assumed ~200 for 60 kg/m rails)"},
    {.name = "mass", .type = RW_CFG_DOUBLE, .unit = "kg/m", .min = 1, .max = 1000, .def = "60.64",
     .offset = RAILK(mass), .help = "rail mass per length"},
    {.name = "rho_Ip", .type = RW_CFG_DOUBLE, .unit = "kg m", .min = 1e-4, .max = 100, .def = "0.294",
     .offset = RAILK(rho_Ip), .help = "torsional mass moment per length, density x (Iy + Iz)"},
    {.name = "rail_spacing", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.5, .max = 3, .def = "1.5",
     .offset = RAILK(rail_spacing), .help = "lateral distance between the two rail axes"},
};
static const rw_cfg_schema rail_schema = RW_CFG_SCHEMA("rail", rw_track_rail_params, rail_keys, NULL);

#define PADK(f) offsetof(rw_track_pad_params, f)
static const rw_cfg_key pad_keys[] = {
    {.name = "k_vertical", .type = RW_CFG_DOUBLE, .unit = "MN/m", .scale = 1e6, .min = 0.01, .max = 1e5, .def = "65",
     .offset = PADK(k_vert), .help = "railpad/fastener vertical stiffness per rail seat"},
    {.name = "c_vertical", .type = RW_CFG_DOUBLE, .unit = "kN s/m", .scale = 1e3, .min = 0, .max = 1e5, .def = "75",
     .offset = PADK(c_vert), .help = "railpad vertical damping per rail seat"},
    {.name = "k_lateral", .type = RW_CFG_DOUBLE, .unit = "MN/m", .scale = 1e6, .min = 0.01, .max = 1e5, .def = "30",
     .offset = PADK(k_lat), .help = "railpad/fastener lateral stiffness per rail seat"},
    {.name = "c_lateral", .type = RW_CFG_DOUBLE, .unit = "kN s/m", .scale = 1e3, .min = 0, .max = 1e5, .def = "60",
     .offset = PADK(c_lat), .help = "railpad lateral damping per rail seat"},
    {.name = "k_roll", .type = RW_CFG_DOUBLE, .unit = "kN m/rad", .scale = 1e3, .min = 0.001, .max = 1e6, .def = "100",
     .offset = PADK(k_roll), .help = "rotational stiffness of the rail on its seat (about the rail axis)"},
    {.name = "c_roll", .type = RW_CFG_DOUBLE, .unit = "N m s/rad", .min = 0, .max = 1e9, .def = "50",
     .offset = PADK(c_roll), .help = "rotational damping of the rail on its seat"},
};
static const rw_cfg_schema pad_schema = RW_CFG_SCHEMA("pad", rw_track_pad_params, pad_keys, NULL);

#define BALK(f) offsetof(rw_track_ballast_params, f)
static const rw_cfg_key ballast_keys[] = {
    {.name = "spacing", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.2, .max = 2, .def = "0.6",
     .offset = BALK(spacing), .help = "sleeper spacing"},
    {.name = "sleeper_mass", .type = RW_CFG_DOUBLE, .unit = "kg", .min = 1, .max = 1e4, .def = "251",
     .offset = BALK(sleeper_mass), .help = "mass of a whole sleeper (half under each rail vertically)"},
    {.name = "ballast_mass", .type = RW_CFG_DOUBLE, .unit = "kg", .min = 1, .max = 1e5, .def = "531.4",
     .offset = BALK(ballast_mass), .help = "vibrating ballast mass under each rail seat"},
    {.name = "k_ballast", .type = RW_CFG_DOUBLE, .unit = "MN/m", .scale = 1e6, .min = 0.01, .max = 1e5, .def = "137.75",
     .offset = BALK(k_ballast), .help = "ballast vertical stiffness per rail seat"},
    {.name = "c_ballast", .type = RW_CFG_DOUBLE, .unit = "kN s/m", .scale = 1e3, .min = 0, .max = 1e5, .def = "58.8",
     .offset = BALK(c_ballast), .help = "ballast vertical damping per rail seat"},
    {.name = "k_subgrade", .type = RW_CFG_DOUBLE, .unit = "MN/m", .scale = 1e6, .min = 0.01, .max = 1e5, .def = "77.5",
     .offset = BALK(k_subgrade), .help = "subgrade vertical stiffness per rail seat"},
    {.name = "c_subgrade", .type = RW_CFG_DOUBLE, .unit = "kN s/m", .scale = 1e3, .min = 0, .max = 1e5, .def = "31.15",
     .offset = BALK(c_subgrade), .help = "subgrade vertical damping per rail seat"},
    {.name = "k_lateral", .type = RW_CFG_DOUBLE, .unit = "MN/m", .scale = 1e6, .min = 0.01, .max = 1e5, .def = "50",
     .offset = BALK(k_lat), .help = "lateral ballast resistance per sleeper (assumed)"},
    {.name = "c_lateral", .type = RW_CFG_DOUBLE, .unit = "kN s/m", .scale = 1e3, .min = 0, .max = 1e5, .def = "40",
     .offset = BALK(c_lat), .help = "lateral ballast damping per sleeper (assumed)"},
};
static const rw_cfg_schema ballast_schema = RW_CFG_SCHEMA("ballast", rw_track_ballast_params,
                                                          ballast_keys, NULL);

#define SLABK(f) offsetof(rw_track_slab_params, f)
static const rw_cfg_key slab_keys[] = {
    {.name = "spacing", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.2, .max = 2, .def = "0.629",
     .offset = SLABK(spacing), .help = "fastener spacing"},
    {.name = "fasteners_per_slab", .type = RW_CFG_INT, .min = 1, .max = 64, .def = "8",
     .offset = SLABK(fasteners_per_slab), .help = "fasteners on one slab (the window moves by one slab)"},
    {.name = "length", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.1, .max = 100, .def = "4.962",
     .offset = SLABK(length), .help = "slab length"},
    {.name = "width", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.1, .max = 10, .def = "2.4",
     .offset = SLABK(width), .help = "slab width"},
    {.name = "thickness", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.01, .max = 2, .def = "0.19",
     .offset = SLABK(thickness), .help = "slab thickness"},
    {.name = "density", .type = RW_CFG_DOUBLE, .unit = "kg/m^3", .min = 100, .max = 10000, .def = "2500",
     .offset = SLABK(density), .help = "concrete density (slab and base)"},
    {.name = "base_width", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.1, .max = 10, .def = "3.0",
     .offset = SLABK(base_width), .help = "concrete base width (assumed)"},
    {.name = "base_thickness", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.01, .max = 3, .def = "0.3",
     .offset = SLABK(base_thickness), .help = "concrete base thickness (assumed)"},
    {.name = "k_ca", .type = RW_CFG_DOUBLE, .unit = "MN/m", .scale = 1e6, .min = 0.01, .max = 1e6, .def = "60",
     .offset = SLABK(k_ca), .help = "CA mortar vertical stiffness per rail seat"},
    {.name = "c_ca", .type = RW_CFG_DOUBLE, .unit = "kN s/m", .scale = 1e3, .min = 0, .max = 1e5, .def = "90",
     .offset = SLABK(c_ca), .help = "CA mortar vertical damping per rail seat"},
    {.name = "k_ca_lateral", .type = RW_CFG_DOUBLE, .unit = "MN/m", .scale = 1e6, .min = 0.01, .max = 1e6, .def = "30",
     .offset = SLABK(k_ca_lat), .help = "CA mortar lateral stiffness per rail seat (assumed)"},
    {.name = "c_ca_lateral", .type = RW_CFG_DOUBLE, .unit = "kN s/m", .scale = 1e3, .min = 0, .max = 1e5, .def = "60",
     .offset = SLABK(c_ca_lat), .help = "CA mortar lateral damping per rail seat (assumed)"},
    {.name = "k_subgrade", .type = RW_CFG_DOUBLE, .unit = "MN/m", .scale = 1e6, .min = 0.01, .max = 1e6, .def = "80",
     .offset = SLABK(k_subgrade), .help = "subgrade vertical stiffness under the base per rail seat (assumed)"},
    {.name = "c_subgrade", .type = RW_CFG_DOUBLE, .unit = "kN s/m", .scale = 1e3, .min = 0, .max = 1e5, .def = "60",
     .offset = SLABK(c_subgrade), .help = "subgrade vertical damping per rail seat (assumed)"},
    {.name = "k_subgrade_lateral", .type = RW_CFG_DOUBLE, .unit = "MN/m", .scale = 1e6, .min = 0.01, .max = 1e6,
     .def = "40", .offset = SLABK(k_subgrade_lat), .help = "subgrade lateral stiffness per rail seat (assumed)"},
    {.name = "c_subgrade_lateral", .type = RW_CFG_DOUBLE, .unit = "kN s/m", .scale = 1e3, .min = 0, .max = 1e5,
     .def = "60", .offset = SLABK(c_subgrade_lat), .help = "subgrade lateral damping per rail seat (assumed)"},
};
static const rw_cfg_schema slab_schema = RW_CFG_SCHEMA("slab", rw_track_slab_params, slab_keys, NULL);

#define LUMK(f) offsetof(rw_track_lumped_params, f)
static const rw_cfg_key lumped_keys[] = {
    {.name = "rail_mass", .type = RW_CFG_DOUBLE, .unit = "kg", .min = 0.1, .max = 1e5, .def = "60",
     .offset = LUMK(rail_mass), .help = "rail mass per wheel (003 Table 3)"},
    {.name = "rail_roll_inertia", .type = RW_CFG_DOUBLE, .unit = "kg m^2", .min = 1e-3, .max = 1e5, .def = "10",
     .offset = LUMK(rail_roll_inertia), .help = "rail roll inertia per wheel (003 Table 3)"},
    {.name = "ballast_mass", .type = RW_CFG_DOUBLE, .unit = "kg", .min = 0.1, .max = 1e6, .def = "500",
     .offset = LUMK(ballast_mass), .help = "ballast mass per wheel (003 Table 3)"},
    {.name = "ballast_roll_inertia", .type = RW_CFG_DOUBLE, .unit = "kg m^2", .min = 1e-3, .max = 1e6, .def = "100",
     .offset = LUMK(ballast_roll_inertia), .help = "ballast roll inertia per wheel (003 Table 3)"},
    {.name = "k_rail_lateral", .type = RW_CFG_DOUBLE, .unit = "MN/m", .scale = 1e6, .min = 1e-6, .max = 1e6, .def = "0.24",
     .offset = LUMK(k_rail[0]), .help = "rail -> ballast lateral stiffness"},
    {.name = "k_rail_vertical", .type = RW_CFG_DOUBLE, .unit = "MN/m", .scale = 1e6, .min = 1e-6, .max = 1e6, .def = "1",
     .offset = LUMK(k_rail[1]), .help = "rail -> ballast vertical stiffness"},
    {.name = "k_rail_roll", .type = RW_CFG_DOUBLE, .unit = "MN m/rad", .scale = 1e6, .min = 1e-6, .max = 1e6, .def = "0.01",
     .offset = LUMK(k_rail[2]), .help = "rail -> ballast roll stiffness"},
    {.name = "c_rail_lateral", .type = RW_CFG_DOUBLE, .unit = "kN s/m", .scale = 1e3, .min = 0, .max = 1e6, .def = "240",
     .offset = LUMK(c_rail[0]), .help = "rail -> ballast lateral damping"},
    {.name = "c_rail_vertical", .type = RW_CFG_DOUBLE, .unit = "kN s/m", .scale = 1e3, .min = 0, .max = 1e6, .def = "50000",
     .offset = LUMK(c_rail[1]), .help = "rail -> ballast vertical damping"},
    {.name = "c_rail_roll", .type = RW_CFG_DOUBLE, .unit = "kN m s/rad", .scale = 1e3, .min = 0, .max = 1e6, .def = "10",
     .offset = LUMK(c_rail[2]), .help = "rail -> ballast roll damping"},
    {.name = "k_ballast_lateral", .type = RW_CFG_DOUBLE, .unit = "MN/m", .scale = 1e6, .min = 1e-6, .max = 1e6, .def = "37",
     .offset = LUMK(k_ballast[0]), .help = "ballast -> ground lateral stiffness"},
    {.name = "k_ballast_vertical", .type = RW_CFG_DOUBLE, .unit = "MN/m", .scale = 1e6, .min = 1e-6, .max = 1e6, .def = "1000",
     .offset = LUMK(k_ballast[1]), .help = "ballast -> ground vertical stiffness"},
    {.name = "k_ballast_roll", .type = RW_CFG_DOUBLE, .unit = "MN m/rad", .scale = 1e6, .min = 1e-6, .max = 1e6, .def = "10",
     .offset = LUMK(k_ballast[2]), .help = "ballast -> ground roll stiffness"},
    {.name = "c_ballast_lateral", .type = RW_CFG_DOUBLE, .unit = "kN s/m", .scale = 1e3, .min = 0, .max = 1e6, .def = "43000",
     .offset = LUMK(c_ballast[0]), .help = "ballast -> ground lateral damping"},
    {.name = "c_ballast_vertical", .type = RW_CFG_DOUBLE, .unit = "kN s/m", .scale = 1e3, .min = 0, .max = 1e6, .def = "240",
     .offset = LUMK(c_ballast[1]), .help = "ballast -> ground vertical damping"},
    {.name = "c_ballast_roll", .type = RW_CFG_DOUBLE, .unit = "kN m s/rad", .scale = 1e3, .min = 0, .max = 1e6, .def = "10000",
     .offset = LUMK(c_ballast[2]), .help = "ballast -> ground roll damping"},
};
static const rw_cfg_schema lumped_schema = RW_CFG_SCHEMA("lumped", rw_track_lumped_params, lumped_keys, NULL);

#define WINK(f) offsetof(rw_track_window_params, f)
static const rw_cfg_key window_keys[] = {
    {.name = "elements_per_bay", .type = RW_CFG_INT, .min = 1, .max = 64, .def = "4",
     .offset = WINK(elements_per_bay), .help = "rail beam elements between two supports"},
    {.name = "length", .type = RW_CFG_DOUBLE, .unit = "m", .min = 1, .max = 10000, .def = "60",
     .offset = WINK(length), .help = "length of the moving finite-element window"},
    {.name = "margin", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 1000, .def = "12",
     .offset = WINK(margin), .help = "least distance from a wheel to either end of the window"},
};
static const rw_cfg_schema window_schema = RW_CFG_SCHEMA("window", rw_track_window_params, window_keys, NULL);

#define TRK(f) offsetof(rw_track_params, f)
static const rw_cfg_key track_keys[] = {
    {.name = "model", .type = RW_CFG_ENUM, .def = "fe_ballasted", .offset = TRK(model),
     .enum_names = rw_track_model_names, .help = "track model: rigid, lumped, fe_ballasted, fe_slab"},
    {.name = "name", .type = RW_CFG_STRING, .def = "", .offset = TRK(name), .help = "label of the track"},
    {.name = "rail", .type = RW_CFG_SECTION, .offset = TRK(rail), .sub = &rail_schema, .help = "rail beam"},
    {.name = "pad", .type = RW_CFG_SECTION, .offset = TRK(pad), .sub = &pad_schema, .help = "railpad / fastener"},
    {.name = "ballast", .type = RW_CFG_SECTION, .offset = TRK(ballast), .sub = &ballast_schema,
     .help = "sleepers, ballast, subgrade (fe_ballasted)"},
    {.name = "slab", .type = RW_CFG_SECTION, .offset = TRK(slab), .sub = &slab_schema,
     .help = "slab, CA mortar, base, subgrade (fe_slab)"},
    {.name = "lumped", .type = RW_CFG_SECTION, .offset = TRK(lumped), .sub = &lumped_schema,
     .help = "lumped track per wheel (003 Table 3)"},
    {.name = "window", .type = RW_CFG_SECTION, .offset = TRK(window), .sub = &window_schema,
     .help = "finite-element discretisation and moving window"},
};
const rw_cfg_schema rw_track_schema = RW_CFG_SCHEMA("track", rw_track_params, track_keys, NULL);

/* The same defaults as the schema, in C (usable without the YAML engine). */
int rw_track_params_default(rw_track_params *out)
{
    memset(out, 0, sizeof *out);
    out->model = RW_TRACK_FE_BALLASTED;
    out->rail = (rw_track_rail_params){.E = 205.9e9, .G = 79e9, .I_vert = 3217e-8, .I_lat = 524e-8,
                                       .J_tors = 200e-8, .mass = 60.64, .rho_Ip = 0.294, .rail_spacing = 1.5};
    out->pad = (rw_track_pad_params){.k_vert = 65e6, .c_vert = 75e3, .k_lat = 30e6, .c_lat = 60e3,
                                     .k_roll = 100e3, .c_roll = 50};
    out->ballast = (rw_track_ballast_params){.spacing = 0.6, .sleeper_mass = 251, .ballast_mass = 531.4,
                                             .k_ballast = 137.75e6, .c_ballast = 58.8e3, .k_subgrade = 77.5e6,
                                             .c_subgrade = 31.15e3, .k_lat = 50e6, .c_lat = 40e3};
    out->slab = (rw_track_slab_params){.spacing = 0.629, .fasteners_per_slab = 8, .length = 4.962, .width = 2.4,
                                       .thickness = 0.19, .density = 2500, .base_width = 3.0,
                                       .base_thickness = 0.3, .k_ca = 60e6, .c_ca = 90e3, .k_ca_lat = 30e6,
                                       .c_ca_lat = 60e3, .k_subgrade = 80e6, .c_subgrade = 60e3,
                                       .k_subgrade_lat = 40e6, .c_subgrade_lat = 60e3};
    /* 003 Table 3 as published: [lateral, vertical, roll] */
    out->lumped = (rw_track_lumped_params){.rail_mass = 60, .rail_roll_inertia = 10, .ballast_mass = 500,
                                           .ballast_roll_inertia = 100,
                                           .k_rail = {2.4e5, 1e6, 1e4}, .c_rail = {2.4e5, 5e7, 1e4},
                                           .k_ballast = {3.7e7, 1e9, 1e7}, .c_ballast = {4.3e7, 2.4e5, 1e7}};
    out->window = (rw_track_window_params){.elements_per_bay = 4, .length = 60, .margin = 12};
    return 0;
}

int rw_track_model_from_name(const char *name, int *out)
{
    for (int i = 0; rw_track_model_names[i]; i++)
        if (name && strcmp(name, rw_track_model_names[i]) == 0) {
            *out = i;
            return 0;
        }
    return RW_ERROR(RW_EINPUT, "track: unknown model '%s' (rigid, lumped, fe_ballasted, fe_slab)",
                    name ? name : "(null)");
}

/* ---- lumped track -------------------------------------------------------- */

/* Per slot and direction d (0 lateral, 1 vertical, 2 roll): rail mass m1 on spring
 * k1/c1 to ballast mass m2 on k2/c2 to ground (003 Table 3). */
typedef struct {
    rw_track_lumped_params p;
    size_t nslot;
    double *u, *v, *a; /* [slot][dir][2], one block, followed by */
    double *su;        /* the saved u, v, a of a trial step */
    double dt;         /* of the inverse below */
    double inv[3][2][2];
} lumped;

static void lumped_mats(const rw_track_lumped_params *p, int d, double m[2], double K[2][2], double C[2][2])
{
    m[0] = d == 2 ? p->rail_roll_inertia : p->rail_mass;
    m[1] = d == 2 ? p->ballast_roll_inertia : p->ballast_mass;
    K[0][0] = p->k_rail[d];
    K[0][1] = K[1][0] = -p->k_rail[d];
    K[1][1] = p->k_rail[d] + p->k_ballast[d];
    C[0][0] = p->c_rail[d];
    C[0][1] = C[1][0] = -p->c_rail[d];
    C[1][1] = p->c_rail[d] + p->c_ballast[d];
}

static int inv2(const double A[2][2], double out[2][2])
{
    double det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
    if (!(fabs(det) > 0) || !isfinite(det))
        return RW_ERROR(RW_ENUMERIC, "track: lumped system singular");
    out[0][0] = A[1][1] / det;
    out[1][1] = A[0][0] / det;
    out[0][1] = -A[0][1] / det;
    out[1][0] = -A[1][0] / det;
    return 0;
}

static double load_dir(const rw_track_load *l, int d) { return d == 0 ? l->fy : d == 1 ? l->fz : l->mx; }

static int lumped_step(lumped *lm, double dt, size_t n, const rw_track_load *loads)
{
    const double a0 = 4.0 / (dt * dt), a1 = 2.0 / dt;
    if (lm->dt != dt) {
        for (int d = 0; d < 3; d++) {
            double m[2], K[2][2], C[2][2], A[2][2];
            lumped_mats(&lm->p, d, m, K, C);
            for (int i = 0; i < 2; i++)
                for (int j = 0; j < 2; j++)
                    A[i][j] = K[i][j] + a1 * C[i][j] + (i == j ? a0 * m[i] : 0.0);
            RW_CHECK(inv2(A, lm->inv[d]));
        }
        lm->dt = dt;
    }
    for (size_t s = 0; s < n; s++)
        for (int d = 0; d < 3; d++) {
            double m[2], K[2][2], C[2][2];
            lumped_mats(&lm->p, d, m, K, C);
            double *u = lm->u + 6 * s + 2 * d, *v = lm->v + 6 * s + 2 * d, *a = lm->a + 6 * s + 2 * d;
            double r[2] = {load_dir(&loads[s], d), 0.0};
            for (int i = 0; i < 2; i++) {
                r[i] += m[i] * (a0 * u[i] + 4.0 / dt * v[i] + a[i]);
                for (int j = 0; j < 2; j++)
                    r[i] += C[i][j] * (a1 * u[j] + v[j]);
            }
            double un[2] = {lm->inv[d][0][0] * r[0] + lm->inv[d][0][1] * r[1],
                            lm->inv[d][1][0] * r[0] + lm->inv[d][1][1] * r[1]};
            for (int i = 0; i < 2; i++) {
                double an = a0 * (un[i] - u[i]) - 4.0 / dt * v[i] - a[i];
                v[i] += 0.5 * dt * (a[i] + an);
                a[i] = an;
                u[i] = un[i];
            }
            if (!isfinite(un[0]) || !isfinite(un[1]))
                return RW_ERROR(RW_ENUMERIC, "track: lumped track diverged");
        }
    return 0;
}

static int lumped_static(lumped *lm, size_t n, const rw_track_load *loads)
{
    for (size_t s = 0; s < n; s++)
        for (int d = 0; d < 3; d++) {
            double m[2], K[2][2], C[2][2], Ki[2][2];
            lumped_mats(&lm->p, d, m, K, C);
            RW_CHECK(inv2(K, Ki));
            double f = load_dir(&loads[s], d);
            double *u = lm->u + 6 * s + 2 * d;
            u[0] = Ki[0][0] * f;
            u[1] = Ki[1][0] * f;
            lm->v[6 * s + 2 * d] = lm->v[6 * s + 2 * d + 1] = 0.0;
            lm->a[6 * s + 2 * d] = lm->a[6 * s + 2 * d + 1] = 0.0;
        }
    return 0;
}

static double lumped_energy(const lumped *lm)
{
    double e = 0.0;
    for (size_t s = 0; s < lm->nslot; s++)
        for (int d = 0; d < 3; d++) {
            double m[2], K[2][2], C[2][2];
            lumped_mats(&lm->p, d, m, K, C);
            const double *u = lm->u + 6 * s + 2 * d, *v = lm->v + 6 * s + 2 * d;
            for (int i = 0; i < 2; i++) {
                e += 0.5 * m[i] * v[i] * v[i];
                for (int j = 0; j < 2; j++)
                    e += 0.5 * u[i] * K[i][j] * u[j];
            }
        }
    return e;
}

/* ---- the dispatching handle --------------------------------------------- */

struct rw_track {
    int model;
    size_t ncontacts;
    double t;
    lumped *lm;
    rw_track_fe *fe;
    double *xs; /* ncontacts positions, for sampling */
    int *rails;
};

/* The lumped model's state for ncontacts contacts, its parameters checked first. */
static int lumped_new(lumped **out, const rw_track_lumped_params *q, size_t ncontacts)
{
    if (!(q->rail_mass > 0 && q->ballast_mass > 0 && q->rail_roll_inertia > 0 && q->ballast_roll_inertia > 0))
        return RW_ERROR(RW_EINPUT, "track: lumped masses and inertias must be positive");
    for (int d = 0; d < 3; d++)
        if (!(q->k_rail[d] > 0 && q->k_ballast[d] > 0 && q->c_rail[d] >= 0 && q->c_ballast[d] >= 0))
            return RW_ERROR(RW_EINPUT, "track: lumped stiffness must be positive, damping non-negative");
    lumped *lm = calloc(1, sizeof *lm);
    if (!lm)
        return RW_ERROR(RW_ENOMEM, "track: out of memory");
    size_t n = 6 * (ncontacts ? ncontacts : 1);
    lm->p = *q;
    lm->nslot = ncontacts;
    lm->u = calloc(6 * n, sizeof(double)); /* u, v, a, and su of 3 n */
    if (!lm->u) {
        free(lm);
        return RW_ERROR(RW_ENOMEM, "track: out of memory");
    }
    lm->v = lm->u + n;
    lm->a = lm->v + n;
    lm->su = lm->a + n;
    *out = lm;
    return 0;
}

int rw_track_new(rw_track **out, const rw_track_params *p, size_t ncontacts, double x_start)
{
    int rc = 0;
    rw_track *t = calloc(1, sizeof *t);
    *out = NULL;
    if (!t)
        return RW_ERROR(RW_ENOMEM, "track: out of memory");
    t->model = p->model;
    t->ncontacts = ncontacts;
    t->xs = calloc(ncontacts ? ncontacts : 1, sizeof *t->xs);
    t->rails = calloc(ncontacts ? ncontacts : 1, sizeof *t->rails);
    if (!t->xs || !t->rails) {
        rc = RW_ERROR(RW_ENOMEM, "track: out of memory");
        goto cleanup;
    }
    switch (p->model) {
    case RW_TRACK_RIGID:
        break;
    case RW_TRACK_LUMPED:
        RW_TRY(lumped_new(&t->lm, &p->lumped, ncontacts));
        break;
    case RW_TRACK_FE_BALLASTED:
    case RW_TRACK_FE_SLAB:
        RW_TRY(rw_track_fe_new(&t->fe, p, x_start - p->window.margin));
        break;
    default:
        rc = RW_ERROR(RW_EINPUT, "track: unknown model %d", p->model);
        goto cleanup;
    }
    *out = t;
    t = NULL;
cleanup:
    rw_track_free(t);
    return rc;
}

void rw_track_free(rw_track *t)
{
    if (!t)
        return;
    if (t->lm) {
        free(t->lm->u);
        free(t->lm);
    }
    rw_track_fe_free(t->fe);
    free(t->xs);
    free(t->rails);
    free(t);
}

static int report(rw_track *t, rw_track_rail_state *out, size_t n, const rw_track_load *loads)
{
    if (!out)
        return 0;
    if (t->fe) {
        for (size_t i = 0; i < n; i++) {
            t->xs[i] = loads[i].x;
            t->rails[i] = loads[i].rail;
        }
        return rw_track_fe_sample(t->fe, out, n, t->xs, t->rails);
    }
    for (size_t i = 0; i < n; i++) {
        rw_track_rail_state s = {0};
        if (t->lm) {
            const double *u = t->lm->u + 6 * i, *v = t->lm->v + 6 * i;
            s.uy = u[0];
            s.uz = u[2];
            s.phi = u[4];
            s.vy = v[0];
            s.vz = v[2];
            s.vphi = v[4];
        }
        out[i] = s;
    }
    return 0;
}

static int check_n(const rw_track *t, size_t n)
{
    if (n > t->ncontacts)
        return RW_ERROR(RW_EINPUT, "track: %zu contacts, the track was made for %zu", n, t->ncontacts);
    return 0;
}

int rw_track_step(rw_track *t, rw_track_rail_state *out, double dt, size_t n, const rw_track_load *loads)
{
    RW_CHECK(check_n(t, n));
    if (!(dt > 0) || !isfinite(dt))
        return RW_ERROR(RW_EINPUT, "track: time step %g s must be positive", dt);
    if (t->fe)
        RW_CHECK(rw_track_fe_step(t->fe, dt, n, loads));
    else if (t->lm)
        RW_CHECK(lumped_step(t->lm, dt, n, loads));
    t->t += dt;
    return report(t, out, n, loads);
}

int rw_track_trial(rw_track *t, rw_track_rail_state *out, double dt, size_t n, const rw_track_load *loads)
{
    RW_CHECK(check_n(t, n));
    if (!(dt > 0) || !isfinite(dt))
        return RW_ERROR(RW_EINPUT, "track: time step %g s must be positive", dt);
    if (t->fe) {
        for (size_t i = 0; i < n; i++) {
            t->xs[i] = loads[i].x;
            t->rails[i] = loads[i].rail;
        }
        return rw_track_fe_trial(t->fe, out, dt, n, loads, t->xs, t->rails);
    }
    if (t->lm) {
        size_t bytes = 6 * t->lm->nslot * sizeof(double);
        memcpy(t->lm->su, t->lm->u, 3 * bytes); /* u, v, a lie one after the other */
        int rc = lumped_step(t->lm, dt, n, loads);
        if (rc == 0)
            rc = report(t, out, n, loads);
        memcpy(t->lm->u, t->lm->su, 3 * bytes);
        return rc;
    }
    return report(t, out, n, loads);
}

int rw_track_static(rw_track *t, rw_track_rail_state *out, size_t n, const rw_track_load *loads)
{
    RW_CHECK(check_n(t, n));
    if (t->fe)
        RW_CHECK(rw_track_fe_static(t->fe, n, loads));
    else if (t->lm)
        RW_CHECK(lumped_static(t->lm, n, loads));
    return report(t, out, n, loads);
}

int rw_track_sample(const rw_track *t, rw_track_rail_state *out, size_t n, const double *x, const int *rail)
{
    if (t->fe)
        return rw_track_fe_sample(t->fe, out, n, x, rail);
    if (t->lm && n > t->lm->nslot)
        return RW_ERROR(RW_EINPUT, "track: lumped track sampled at %zu slots, has %zu", n, t->lm->nslot);
    for (size_t i = 0; i < n; i++) {
        rw_track_rail_state s = {0};
        if (t->lm) {
            const double *u = t->lm->u + 6 * i, *v = t->lm->v + 6 * i;
            s = (rw_track_rail_state){.uy = u[0], .uz = u[2], .phi = u[4], .vy = v[0], .vz = v[2], .vphi = v[4]};
        }
        out[i] = s;
    }
    return 0;
}

void rw_track_reset(rw_track *t)
{
    if (t->fe)
        rw_track_fe_reset(t->fe);
    if (t->lm) {
        memset(t->lm->u, 0, 6 * t->lm->nslot * sizeof(double));
        memset(t->lm->v, 0, 6 * t->lm->nslot * sizeof(double));
        memset(t->lm->a, 0, 6 * t->lm->nslot * sizeof(double));
    }
    t->t = 0.0;
}

double rw_track_energy(const rw_track *t)
{
    if (t->fe)
        return rw_track_fe_energy(t->fe);
    if (t->lm)
        return lumped_energy(t->lm);
    return 0.0;
}

void rw_track_get_info(const rw_track *t, rw_track_info *out)
{
    memset(out, 0, sizeof *out);
    if (t->fe)
        rw_track_fe_info(t->fe, out);
    else if (t->lm)
        out->ndof = 6 * t->lm->nslot;
    out->model = t->model;
    out->t = t->t;
}

struct rw_track_fe *rw_track_fe_of(rw_track *t) { return t ? t->fe : NULL; }
