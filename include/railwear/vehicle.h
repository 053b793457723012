/* railwear — data-driven vehicle model: rigid bodies and force elements.
 *
 * Bodies: carbodies, bogie frames, wheelsets (rigid axle) or independent-wheel
 * pairs (pseudo-axles, 004 §3), each with mass, inertia, CG height and its
 * longitudinal position x along the vehicle (m, positive FORWARD, any origin;
 * the origin is the point that follows the line's speed profile).
 *
 * Force elements join two bodies at a point (x along the vehicle, y lateral
 * offset from the vehicle centre line, z height).  Per direction: linear
 * stiffness and viscous damping; a damper may have a series stiffness
 * (Maxwell element, 001 Table 1 lists them); the lateral direction may have a
 * bump-stop (clearance, then linear stiffness); a yaw (torsional) stiffness
 * and damping act on the relative yaw.  `symmetric: true` places the element
 * twice, at +y and -y (the usual left/right pair), with the values given per
 * element.  The vertical values (kz, cz) are kept for the quasi-static load
 * distribution and for models with vertical DOF; the lateral-yaw dynamics of
 * dynamics.h uses kx, ky, krz, cx, cy, crz and the bump-stops.
 *
 * Wheel pairs are numbered from the front (largest x) backwards; wheel
 * index = 2 * pair + side (side 0 left, 1 right), as in contact_state.h.
 *
 * Units in YAML: kg, kg m^2, m, N/m, N s/m, N m/rad, N m s/rad. */
#ifndef RAILWEAR_VEHICLE_H
#define RAILWEAR_VEHICLE_H

#include <stddef.h>

#include "railwear/config.h"

typedef enum { RW_BODY_CARBODY = 0, RW_BODY_BOGIE = 1, RW_BODY_WHEELSET = 2 } rw_body_type;
typedef enum {
    RW_CLUTCH_NONE = 0,     /* independent wheels always free */
    RW_CLUTCH_STRAIGHT = 1, /* locked on straight track / radius >= clutch_radius (Sirio, 004 §3) */
    RW_CLUTCH_ALWAYS = 2    /* always locked (behaves as a rigid axle for spin) */
} rw_clutch_mode;

typedef struct rw_vehicle_body {
    char *name;
    int type;                 /* rw_body_type */
    double x;                 /* CG position along the vehicle, m, + forward */
    double mass;              /* kg */
    double Ix, Iy, Iz;        /* kg m^2 (roll, pitch, yaw) */
    double cg_height;         /* m above the top of rail */
    /* wheelsets / wheel pairs */
    int independent;          /* 0: rigid axle; 1: independent wheels */
    int clutch;               /* rw_clutch_mode (independent wheels) */
    double clutch_radius;     /* m: the clutch locks when |R| >= this (straight: R = inf) */
    double wheel_radius;      /* nominal rolling radius r0, m */
    double flange_back;       /* back-to-back (flange-back) distance, m */
    double contact_spacing;   /* lateral distance of the nominal contact points, m (2 b) */
    double wheel_inertia;     /* spin inertia of one wheel (rigid axle: half the axle's), kg m^2 */
    int motor;                /* 1: traction torque acts on this pair */
    int brake;                /* 1: braking torque acts on this pair */
    double static_load;       /* N, vertical load of the pair; 0 = total weight / pairs */
} rw_vehicle_body;

typedef struct rw_vehicle_element {
    char *name;
    char *body1, *body2;      /* body names; force on body2 = -force on body1 */
    double x, y, z;           /* attachment point, m (vehicle frame) */
    int symmetric;            /* 1: the element is placed at +y and -y */
    double kx, ky, kz;        /* N/m */
    double cx, cy, cz;        /* N s/m */
    double kx_series, ky_series; /* series stiffness of the x / y dampers, N/m (0: none) */
    double krz, crz;          /* yaw stiffness N m/rad, yaw damping N m s/rad */
    double bump_clearance;    /* lateral bump-stop clearance, m (0 with bump_stiffness 0: none) */
    double bump_stiffness;    /* N/m beyond the clearance */
} rw_vehicle_element;

/* The train the simulated vehicle runs in: running resistance and tractive effort
 * are properties of the whole train, not of one vehicle.  The tractive effort
 * M k_rot dV/dt + R(V) (R = a + b V + c V^2, Davis, for the whole train) is shared
 * equally over the motored axles of the train; a vehicle without motored pairs (a
 * hauled coach or wagon) carries none of it.  A braking effort (negative) is shared
 * over the braked axles of the train.  Absent: the vehicle is its own train. */
typedef struct rw_vehicle_train {
    int vehicles;             /* vehicles in the train (>= 1) */
    double mass;              /* train mass, kg (0: vehicles x this vehicle's mass) */
    int motored_axles;        /* motored axles of the train (0: vehicles x the motored pairs here) */
    int braked_axles;         /* braked axles of the train (0: vehicles x the braked pairs here) */
    double resistance_a;      /* running resistance of the whole train R = a + b V + c V^2: N */
    double resistance_b;      /* N s/m */
    double resistance_c;      /* N s^2/m^2 */
} rw_vehicle_train;

typedef struct rw_vehicle_params {
    char *name;
    char *description;
    rw_vehicle_body *bodies; size_t nbodies;
    rw_vehicle_element *elements; size_t nelements;
    rw_vehicle_train train;
    double rotating_mass;     /* equivalent rotating mass factor (>= 1) for traction force */
} rw_vehicle_params;

extern const rw_cfg_schema rw_vehicle_schema;

/* Resolved vehicle. */
typedef struct rw_vehicle_pair {
    int body;                 /* index in bodies */
    double x;                 /* m */
    double load;              /* static vertical load of the pair, N */
} rw_vehicle_pair;

typedef struct rw_vehicle {
    rw_vehicle_params p;      /* deep copy (strings included) */
    int (*elem_body)[2];      /* body indices of each element */
    rw_vehicle_pair *pairs; size_t npairs;
    double mass;              /* total, kg */
    double cg_height;         /* mass-weighted CG height, m */
    double train_mass;        /* kg (train.mass resolved) */
    int train_motored;        /* motored axles of the train (resolved) */
    int train_braked;         /* braked axles of the train (resolved) */
    int *braked;              /* per pair (front first): 1 when the pair brakes */
    double x_min, x_max;      /* extent of the wheel pairs along the vehicle, m */
} rw_vehicle;

/* Resolve names, order wheel pairs from the front, distribute the loads.
 * RW_EINPUT: unknown body name, no wheel pair, non-positive mass or radius. */
int rw_vehicle_new(rw_vehicle **out, const rw_vehicle_params *par);
int rw_vehicle_load(rw_vehicle **out, const char *path, const rw_cfg_override *overrides, size_t n);
void rw_vehicle_free(rw_vehicle *v);

/* The vehicle turned end for end and seen in a mirror (x -> -x for every body and
 * element, y kept): the vehicle of the return trip on rw_line_new_reversed's line.
 * Its pair k (from the front) is this vehicle's pair npairs - 1 - k. */
int rw_vehicle_new_turned(rw_vehicle **out, const rw_vehicle *v);

/* Index of a body by name, or -1. */
int rw_vehicle_body_index(const rw_vehicle *v, const char *name);

/* Name of wheel `wheel` (2 * pair + side, pairs from the front, side 0 left) in the
 * outputs: "leading_left", "leading_right", then "pair2_left", ... */
void rw_vehicle_wheel_name(char *out, size_t n, int wheel);
/* Index of the wheel named `name` among nwheels (rw_vehicle_wheel_name), or -1. */
int rw_vehicle_wheel_index(const char *name, int nwheels);

/* Running resistance of the whole train at speed V, N. */
double rw_vehicle_resistance(const rw_vehicle *v, double V);

/* Longitudinal effort of the whole train at speed V and acceleration Vd, N:
 * M_train k_rot Vd + R(V) (positive: traction, negative: braking). */
double rw_vehicle_train_effort(const rw_vehicle *v, double V, double Vd);

/* Share of the train effort F (rw_vehicle_train_effort) carried by wheel pair k
 * (front first), N: F / motored axles of the train on a motored pair when F > 0,
 * F / braked axles on a braked pair when F < 0, else 0. */
double rw_vehicle_pair_effort(const rw_vehicle *v, size_t k, double F);

#endif
