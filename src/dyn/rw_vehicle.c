/* railwear — vehicle model: schema, name resolution, static loads. */
#include "railwear/vehicle.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/error.h"

#define G_ACC 9.80665

static const char *const body_types[] = {"carbody", "bogie", "wheelset", NULL};
static const char *const clutch_modes[] = {"none", "straight", "always", NULL};

static const rw_cfg_key body_keys[] = {
    {.name = "name", .type = RW_CFG_STRING, .flags = RW_CFG_REQUIRED, .offset = offsetof(rw_vehicle_body, name),
     .help = "body name (referenced by elements)"},
    {.name = "type", .type = RW_CFG_ENUM, .enum_names = body_types, .flags = RW_CFG_REQUIRED,
     .offset = offsetof(rw_vehicle_body, type), .help = "carbody | bogie | wheelset"},
    {.name = "x", .type = RW_CFG_DOUBLE, .unit = "m", .min = -500, .max = 500, .def = "0",
     .offset = offsetof(rw_vehicle_body, x), .help = "CG position along the vehicle, positive forward"},
    {.name = "mass", .type = RW_CFG_DOUBLE, .unit = "kg", .min = 1, .max = 1e6, .flags = RW_CFG_REQUIRED,
     .offset = offsetof(rw_vehicle_body, mass), .help = "mass"},
    {.name = "Ix", .type = RW_CFG_DOUBLE, .unit = "kg m^2", .min = 0, .max = 1e8, .def = "0",
     .offset = offsetof(rw_vehicle_body, Ix), .help = "roll inertia"},
    {.name = "Iy", .type = RW_CFG_DOUBLE, .unit = "kg m^2", .min = 0, .max = 1e8, .def = "0",
     .offset = offsetof(rw_vehicle_body, Iy), .help = "pitch inertia"},
    {.name = "Iz", .type = RW_CFG_DOUBLE, .unit = "kg m^2", .min = 0.1, .max = 1e8, .flags = RW_CFG_REQUIRED,
     .offset = offsetof(rw_vehicle_body, Iz), .help = "yaw inertia"},
    {.name = "cg_height", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 5, .def = "0.5",
     .offset = offsetof(rw_vehicle_body, cg_height), .help = "CG height above the top of rail"},
    {.name = "independent", .type = RW_CFG_BOOL, .def = "false", .offset = offsetof(rw_vehicle_body, independent),
     .help = "wheelset: independently rotating wheels"},
    {.name = "clutch", .type = RW_CFG_ENUM, .enum_names = clutch_modes, .def = "none",
     .offset = offsetof(rw_vehicle_body, clutch), .help = "independent wheels: none | straight | always"},
    {.name = "clutch_radius", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 1e9, .def = "1000",
     .offset = offsetof(rw_vehicle_body, clutch_radius), .help = "clutch locks when |R| >= this"},
    {.name = "wheel_radius", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 100, .max = 800,
     .def = "460", .offset = offsetof(rw_vehicle_body, wheel_radius), .help = "nominal rolling radius"},
    {.name = "flange_back", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 900, .max = 1700,
     .def = "1360", .offset = offsetof(rw_vehicle_body, flange_back), .help = "back-to-back distance"},
    {.name = "contact_spacing", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 900, .max = 2200,
     .def = "1500", .offset = offsetof(rw_vehicle_body, contact_spacing),
     .help = "lateral distance of the nominal contact points (2b)"},
    {.name = "wheel_inertia", .type = RW_CFG_DOUBLE, .unit = "kg m^2", .min = 0, .max = 1e4, .def = "0",
     .offset = offsetof(rw_vehicle_body, wheel_inertia), .help = "spin inertia of one wheel (0: Iy/2)"},
    {.name = "motor", .type = RW_CFG_BOOL, .def = "false", .offset = offsetof(rw_vehicle_body, motor),
     .help = "traction torque on this pair"},
    {.name = "brake", .type = RW_CFG_BOOL, .def = "true", .offset = offsetof(rw_vehicle_body, brake),
     .help = "braking torque on this pair"},
    {.name = "static_load", .type = RW_CFG_DOUBLE, .unit = "kN", .scale = 1e3, .min = 0, .max = 1e4, .def = "0",
     .offset = offsetof(rw_vehicle_body, static_load), .help = "vertical load of the pair (0: equal share)"},
};
static const rw_cfg_schema body_schema = RW_CFG_SCHEMA("vehicle.body", rw_vehicle_body, body_keys, NULL);

#define EK(nm, field, u, hlp)                                                                           \
    {.name = nm, .type = RW_CFG_DOUBLE, .unit = u, .min = 0, .max = 1e12, .def = "0",                   \
     .offset = offsetof(rw_vehicle_element, field), .help = hlp}

static const rw_cfg_key element_keys[] = {
    {.name = "name", .type = RW_CFG_STRING, .def = "", .offset = offsetof(rw_vehicle_element, name), .help = "label"},
    {.name = "body1", .type = RW_CFG_STRING, .flags = RW_CFG_REQUIRED, .offset = offsetof(rw_vehicle_element, body1),
     .help = "first body"},
    {.name = "body2", .type = RW_CFG_STRING, .flags = RW_CFG_REQUIRED, .offset = offsetof(rw_vehicle_element, body2),
     .help = "second body"},
    {.name = "x", .type = RW_CFG_DOUBLE, .unit = "m", .min = -500, .max = 500, .def = "0",
     .offset = offsetof(rw_vehicle_element, x), .help = "attachment point along the vehicle"},
    {.name = "y", .type = RW_CFG_DOUBLE, .unit = "m", .min = -3, .max = 3, .def = "0",
     .offset = offsetof(rw_vehicle_element, y), .help = "lateral offset of the attachment point"},
    {.name = "z", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 5, .def = "0.5",
     .offset = offsetof(rw_vehicle_element, z), .help = "height of the attachment point"},
    {.name = "symmetric", .type = RW_CFG_BOOL, .def = "false", .offset = offsetof(rw_vehicle_element, symmetric),
     .help = "place the element at +y and -y"},
    EK("kx", kx, "N/m", "longitudinal stiffness"),
    EK("ky", ky, "N/m", "lateral stiffness"),
    EK("kz", kz, "N/m", "vertical stiffness"),
    EK("cx", cx, "N s/m", "longitudinal damping"),
    EK("cy", cy, "N s/m", "lateral damping"),
    EK("cz", cz, "N s/m", "vertical damping"),
    EK("kx_series", kx_series, "N/m", "series stiffness of the longitudinal damper (0: none)"),
    EK("ky_series", ky_series, "N/m", "series stiffness of the lateral damper (0: none)"),
    EK("krz", krz, "N m/rad", "yaw stiffness"),
    EK("crz", crz, "N m s/rad", "yaw damping"),
    {.name = "bump_clearance", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 0, .max = 500,
     .def = "0", .offset = offsetof(rw_vehicle_element, bump_clearance), .help = "lateral bump-stop clearance"},
    EK("bump_stiffness", bump_stiffness, "N/m", "lateral bump-stop stiffness beyond the clearance"),
};
static const rw_cfg_schema element_schema = RW_CFG_SCHEMA("vehicle.element", rw_vehicle_element,
                                                          element_keys, NULL);

#define TR(f) offsetof(rw_vehicle_train, f)
static const rw_cfg_key train_keys[] = {
    {.name = "vehicles", .type = RW_CFG_INT, .min = 1, .max = 100, .def = "1", .offset = TR(vehicles),
     .help = "vehicles in the train (the simulated one included)"},
    {.name = "mass", .type = RW_CFG_DOUBLE, .unit = "t", .scale = 1e3, .min = 0, .max = 1e5, .def = "0",
     .offset = TR(mass), .help = "train mass (0: vehicles x this vehicle's mass)"},
    {.name = "motored_axles", .type = RW_CFG_INT, .min = 0, .max = 1000, .def = "0", .offset = TR(motored_axles),
     .help = "motored axles of the whole train (0: vehicles x this vehicle's motored pairs)"},
    {.name = "braked_axles", .type = RW_CFG_INT, .min = 0, .max = 1000, .def = "0", .offset = TR(braked_axles),
     .help = "braked axles of the whole train (0: vehicles x this vehicle's braked pairs)"},
    {.name = "resistance_a", .type = RW_CFG_DOUBLE, .unit = "N", .min = 0, .max = 1e6, .def = "0",
     .offset = TR(resistance_a), .help = "running resistance of the whole train, constant term"},
    {.name = "resistance_b", .type = RW_CFG_DOUBLE, .unit = "N s/m", .min = 0, .max = 1e6, .def = "0",
     .offset = TR(resistance_b), .help = "running resistance of the whole train, linear term"},
    {.name = "resistance_c", .type = RW_CFG_DOUBLE, .unit = "N s^2/m^2", .min = 0, .max = 1e4, .def = "0",
     .offset = TR(resistance_c), .help = "running resistance of the whole train, quadratic term"},
};
#undef TR
static const rw_cfg_schema train_schema = RW_CFG_SCHEMA("vehicle.train", rw_vehicle_train, train_keys, NULL);

static const rw_cfg_key vehicle_keys[] = {
    {.name = "name", .type = RW_CFG_STRING, .def = "vehicle", .offset = offsetof(rw_vehicle_params, name),
     .help = "vehicle name"},
    {.name = "description", .type = RW_CFG_STRING, .def = "", .offset = offsetof(rw_vehicle_params, description),
     .help = "sources and assumptions"},
    {.name = "bodies", .type = RW_CFG_LIST, .sub = &body_schema, .flags = RW_CFG_REQUIRED,
     .offset = offsetof(rw_vehicle_params, bodies), .count_offset = offsetof(rw_vehicle_params, nbodies),
     .help = "rigid bodies"},
    {.name = "elements", .type = RW_CFG_LIST, .sub = &element_schema, .flags = RW_CFG_OPTIONAL,
     .offset = offsetof(rw_vehicle_params, elements), .count_offset = offsetof(rw_vehicle_params, nelements),
     .help = "suspension and coupling elements"},
    {.name = "train", .type = RW_CFG_SECTION, .sub = &train_schema, .offset = offsetof(rw_vehicle_params, train),
     .help = "the train the vehicle runs in: composition and running resistance"},
    {.name = "rotating_mass", .type = RW_CFG_DOUBLE, .min = 1, .max = 2, .def = "1.05",
     .offset = offsetof(rw_vehicle_params, rotating_mass), .help = "rotating mass factor for the traction force"},
};

const rw_cfg_schema rw_vehicle_schema = RW_CFG_SCHEMA("vehicle", rw_vehicle_params, vehicle_keys, NULL);

void rw_vehicle_free(rw_vehicle *v)
{
    if (!v)
        return;
    for (size_t i = 0; i < v->p.nbodies && v->p.bodies; i++)
        free(v->p.bodies[i].name);
    for (size_t i = 0; i < v->p.nelements && v->p.elements; i++) {
        free(v->p.elements[i].name);
        free(v->p.elements[i].body1);
        free(v->p.elements[i].body2);
    }
    free(v->p.bodies);
    free(v->p.elements);
    free(v->braked);
    free(v->p.name);
    free(v->p.description);
    free(v->elem_body);
    free(v->pairs);
    free(v);
}

int rw_vehicle_body_index(const rw_vehicle *v, const char *name)
{
    if (!name)
        return -1;
    for (size_t i = 0; i < v->p.nbodies; i++)
        if (v->p.bodies[i].name && strcmp(v->p.bodies[i].name, name) == 0)
            return (int)i;
    return -1;
}

void rw_vehicle_wheel_name(char *out, size_t n, int wheel)
{
    int pair = wheel / 2;
    const char *side = (wheel % 2) ? "right" : "left";
    if (pair == 0)
        snprintf(out, n, "leading_%s", side);
    else
        snprintf(out, n, "pair%d_%s", pair + 1, side);
}

int rw_vehicle_wheel_index(const char *name, int nwheels)
{
    char buf[64];
    for (int w = 0; w < nwheels; w++) {
        rw_vehicle_wheel_name(buf, sizeof buf, w);
        if (strcmp(buf, name) == 0)
            return w;
    }
    return -1;
}

static int cmp_pair(const void *a, const void *b)
{
    const rw_vehicle_pair *p = a, *q = b;
    return p->x < q->x ? 1 : (p->x > q->x ? -1 : 0);   /* front (largest x) first */
}

/* A copy of n records of `size` bytes with the double at byte offset `off` of each
 * negated (the x of bodies and elements). */
static void *dup_negated_x(const void *src, size_t n, size_t size, size_t off)
{
    unsigned char *d = malloc(n * size);
    if (!d)
        return NULL;
    memcpy(d, src, n * size);
    for (size_t i = 0; i < n; i++) {
        double x;
        memcpy(&x, d + i * size + off, sizeof x);
        x = -x;
        memcpy(d + i * size + off, &x, sizeof x);
    }
    return d;
}

/* Train composition: defaults from this vehicle, checks of the counts. */
static int resolve_train(rw_vehicle *v)
{
    const rw_vehicle_train *t = &v->p.train;
    int vehicles = t->vehicles > 0 ? t->vehicles : 1;
    int nmot = 0, nbr = 0;
    for (size_t k = 0; k < v->npairs; k++) {
        const rw_vehicle_body *b = &v->p.bodies[v->pairs[k].body];
        nmot += b->motor != 0;
        nbr += b->brake != 0;
    }
    /* a vehicle with no pair marked as braked brakes on all of them */
    for (size_t k = 0; k < v->npairs; k++)
        v->braked[k] = nbr == 0 || v->p.bodies[v->pairs[k].body].brake != 0;
    if (nbr == 0)
        nbr = (int)v->npairs;
    v->train_mass = t->mass > 0 ? t->mass : vehicles * v->mass;
    v->train_motored = t->motored_axles > 0 ? t->motored_axles : vehicles * nmot;
    v->train_braked = t->braked_axles > 0 ? t->braked_axles : vehicles * nbr;
    if (v->train_mass < v->mass * (1 - 1e-9))
        return RW_ERROR(RW_EINPUT, "vehicle '%s': train.mass %.1f t is less than the vehicle's own %.1f t",
                        v->p.name, v->train_mass * 1e-3, v->mass * 1e-3);
    if (v->train_motored < nmot)
        return RW_ERROR(RW_EINPUT, "vehicle '%s': train.motored_axles %d is less than the vehicle's %d motored pairs",
                        v->p.name, v->train_motored, nmot);
    if (v->train_braked < nbr)
        return RW_ERROR(RW_EINPUT, "vehicle '%s': train.braked_axles %d is less than the vehicle's %d braked pairs",
                        v->p.name, v->train_braked, nbr);
    return 0;
}

int rw_vehicle_new(rw_vehicle **out, const rw_vehicle_params *par)
{
    int rc = 0;
    *out = NULL;
    if (!par || par->nbodies == 0)
        return RW_ERROR(RW_EINPUT, "vehicle: no bodies");
    rw_vehicle *v = calloc(1, sizeof *v);
    if (!v)
        return RW_ERROR(RW_ENOMEM, "vehicle");
    v->p = *par;
    v->p.name = strdup(par->name ? par->name : "vehicle");
    v->p.description = strdup(par->description ? par->description : "");
    v->p.bodies = calloc(par->nbodies, sizeof *v->p.bodies);
    v->p.elements = par->nelements ? calloc(par->nelements, sizeof *v->p.elements) : NULL;
    v->elem_body = par->nelements ? calloc(par->nelements, sizeof *v->elem_body) : NULL;
    v->pairs = calloc(par->nbodies, sizeof *v->pairs);
    v->braked = calloc(par->nbodies, sizeof *v->braked);
    if (!v->p.bodies || (par->nelements && (!v->p.elements || !v->elem_body)) || !v->pairs || !v->braked) {
        v->p.nbodies = v->p.nelements = 0;
        rc = RW_ERROR(RW_ENOMEM, "vehicle");
        goto cleanup;
    }
    for (size_t i = 0; i < par->nbodies; i++) {
        v->p.bodies[i] = par->bodies[i];
        v->p.bodies[i].name = strdup(par->bodies[i].name ? par->bodies[i].name : "");
    }
    for (size_t i = 0; i < par->nelements; i++) {
        v->p.elements[i] = par->elements[i];
        v->p.elements[i].name = strdup(par->elements[i].name ? par->elements[i].name : "");
        v->p.elements[i].body1 = par->elements[i].body1 ? strdup(par->elements[i].body1) : NULL;
        v->p.elements[i].body2 = par->elements[i].body2 ? strdup(par->elements[i].body2) : NULL;
    }
    if (v->p.rotating_mass < 1)
        v->p.rotating_mass = 1;
    double msum = 0, mh = 0, given = 0;
    size_t ngiven = 0;
    for (size_t i = 0; i < v->p.nbodies; i++) {
        rw_vehicle_body *b = &v->p.bodies[i];
        if (!(b->mass > 0) || !(b->Iz > 0)) {
            rc = RW_ERROR(RW_EINPUT, "vehicle: body '%s': mass and Iz must be > 0", b->name);
            goto cleanup;
        }
        msum += b->mass;
        mh += b->mass * b->cg_height;
        if (b->type == RW_BODY_WHEELSET) {
            if (!(b->wheel_radius > 0) || !(b->contact_spacing > 0)) {
                rc = RW_ERROR(RW_EINPUT, "vehicle: wheelset '%s': wheel_radius and contact_spacing must be > 0",
                              b->name);
                goto cleanup;
            }
            if (b->wheel_inertia <= 0)
                b->wheel_inertia = b->Iy > 0 ? 0.5 * b->Iy : 0.5 * b->mass * b->wheel_radius * b->wheel_radius;
            v->pairs[v->npairs].body = (int)i;
            v->pairs[v->npairs].x = b->x;
            v->pairs[v->npairs].load = b->static_load;
            if (b->static_load > 0) {
                given += b->static_load;
                ngiven++;
            }
            v->npairs++;
        }
    }
    if (v->npairs == 0) {
        rc = RW_ERROR(RW_EINPUT, "vehicle '%s': no wheelset", v->p.name);
        goto cleanup;
    }
    v->mass = msum;
    v->cg_height = mh / msum;
    /* loads not given: equal share of the remaining weight */
    double rest = msum * G_ACC - given;
    if (ngiven < v->npairs && rest <= 0) {
        rc = RW_ERROR(RW_EINPUT, "vehicle '%s': the given static loads exceed the weight", v->p.name);
        goto cleanup;
    }
    for (size_t k = 0; k < v->npairs; k++)
        if (v->pairs[k].load <= 0)
            v->pairs[k].load = rest / (double)(v->npairs - ngiven);
    qsort(v->pairs, v->npairs, sizeof *v->pairs, cmp_pair);
    v->x_max = v->pairs[0].x;
    v->x_min = v->pairs[v->npairs - 1].x;
    rc = resolve_train(v);
    if (rc < 0)
        goto cleanup;
    for (size_t e = 0; e < v->p.nelements; e++) {
        const rw_vehicle_element *el = &v->p.elements[e];
        v->elem_body[e][0] = rw_vehicle_body_index(v, el->body1);
        v->elem_body[e][1] = rw_vehicle_body_index(v, el->body2);
        if (v->elem_body[e][0] < 0 || v->elem_body[e][1] < 0 || v->elem_body[e][0] == v->elem_body[e][1]) {
            rc = RW_ERROR(RW_EINPUT, "vehicle: element %zu '%s': bodies '%s' and '%s' must be two known bodies", e,
                          el->name, el->body1 ? el->body1 : "?", el->body2 ? el->body2 : "?");
            goto cleanup;
        }
    }
    *out = v;
    return 0;
cleanup:
    rw_vehicle_free(v);
    return rc;
}

int rw_vehicle_new_turned(rw_vehicle **out, const rw_vehicle *v)
{
    *out = NULL;
    rw_vehicle_params p = v->p;
    p.bodies = dup_negated_x(v->p.bodies, v->p.nbodies, sizeof *v->p.bodies, offsetof(rw_vehicle_body, x));
    p.elements = v->p.nelements ? dup_negated_x(v->p.elements, v->p.nelements, sizeof *v->p.elements,
                                                offsetof(rw_vehicle_element, x))
                                : NULL;
    int rc = (!p.bodies || (v->p.nelements && !p.elements)) ? RW_ERROR(RW_ENOMEM, "vehicle") : rw_vehicle_new(out, &p);
    free(p.bodies);
    free(p.elements);
    return rc;
}

int rw_vehicle_load(rw_vehicle **out, const char *path, const rw_cfg_override *overrides, size_t n)
{
    rw_vehicle_params p;
    memset(&p, 0, sizeof p);
    *out = NULL;
    RW_CHECK(rw_cfg_load(&rw_vehicle_schema, path, overrides, n, &p));
    int rc = rw_vehicle_new(out, &p);
    rw_cfg_free(&rw_vehicle_schema, &p);
    if (rc < 0)
        rw_error_prefix("%s: ", path);
    return rc;
}

double rw_vehicle_resistance(const rw_vehicle *v, double V)
{
    const rw_vehicle_train *t = &v->p.train;
    return t->resistance_a + t->resistance_b * V + t->resistance_c * V * V;
}

double rw_vehicle_train_effort(const rw_vehicle *v, double V, double Vd)
{
    return v->train_mass * v->p.rotating_mass * Vd + rw_vehicle_resistance(v, V);
}

double rw_vehicle_pair_effort(const rw_vehicle *v, size_t k, double F)
{
    if (k >= v->npairs)
        return 0;
    if (F > 0)
        return v->p.bodies[v->pairs[k].body].motor && v->train_motored > 0 ? F / v->train_motored : 0;
    return v->braked[k] && v->train_braked > 0 ? F / v->train_braked : 0;
}
