/* railwear — one wheel–rail contact at one instant, as the dynamics streams it
 * to the damage accumulators (wear, RCF, temperature).
 *
 * Units are SI.  Frames: the contact patch has x in the rolling direction and
 * y lateral in the tangent plane, positive towards the field side of the rail
 * the wheel runs on.  Profile positions are the lateral coordinates of the
 * contact point in each profile's own frame (see include/railwear/profile.h). */
#ifndef RAILWEAR_CONTACT_STATE_H
#define RAILWEAR_CONTACT_STATE_H

#include <stddef.h>

typedef struct rw_contact_state {
    /* who and where */
    int wheel;            /* index of the wheel in the vehicle (0 = leading left, 1 = leading right, ...) */
    int side;             /* 0 = left rail, 1 = right rail */
    int point;            /* index of the contact point on that wheel (0 = tread, 1 = flange, ...) */
    double t;             /* simulated time, s */
    double distance;      /* travelled distance along the line, m */
    double ds;            /* travelled distance this sample stands for, m (the sink integrates with it) */
    /* contact position */
    double y_wheel;       /* lateral coordinate of the point in the wheel profile frame, m */
    double y_rail;        /* lateral coordinate in the rail profile frame, m */
    double s_wheel;       /* arc length on the wheel profile, m */
    double s_rail;        /* arc length on the rail profile, m */
    double contact_angle; /* delta, rad (positive: contact plane tilted towards the flange) */
    double rolling_radius;/* R, m */
    /* normal problem */
    double N;             /* normal force, N */
    double a, b;          /* Hertz semi-axes: a rolling direction, b lateral, m */
    double penetration;   /* normal approach, m */
    /* tangential problem */
    double V;             /* rolling speed, m/s */
    double xi, eta, phi;  /* longitudinal, lateral creepage (-), spin (1/m) */
    double mu;            /* friction coefficient in force at this contact */
    double Fx, Fy, Mz;    /* creep forces on the wheel in the contact frame, N, N m */
    /* material state (temperature and elastic constants may vary, 001 §4.2) */
    double G;             /* combined shear modulus, Pa */
    double nu;            /* Poisson ratio */
    double temperature;   /* wheel tread temperature, deg C */
    double density;       /* wheel steel density at `temperature`, kg/m^3 (0: the wheel material's) */
    /* the two profiles touching here (y_wheel, s_wheel and y_rail, s_rail are on them), for
       contact models that need the real surfaces (kp.h); NULL when the producer has none */
    const struct rw_profile *wheel_profile, *rail_profile;
} rw_contact_state;

/* A consumer of contact states (wear / RCF accumulators, writers, statistics).
 * The producer calls `push` for each state; returning < 0 aborts the run. */
typedef struct rw_contact_sink {
    int (*push)(void *ctx, const rw_contact_state *state);
    void *ctx;
} rw_contact_sink;

/* The sink of a wrapper that passes every state on: push(ctx, state), with the next
 * sink (NULL: none) kept in *keep for push to hand the state to. */
static inline rw_contact_sink rw_contact_sink_chain(rw_contact_sink *keep, const rw_contact_sink *next,
                                                    int (*push)(void *ctx, const rw_contact_state *state),
                                                    void *ctx)
{
    *keep = next ? *next : (rw_contact_sink){0};
    return (rw_contact_sink){push, ctx};
}

#endif
