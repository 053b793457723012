/* Tests for the vehicle model: the data files load through the schema and
 * give the published masses and wheel arrangements; names resolve; static
 * loads; running resistance; bad inputs. */
#include "rw_test_support.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/vehicle.h"

#define G_ACC 9.80665

static rw_vehicle *load(const char *path)
{
    rw_vehicle *v = NULL;
    int rc = rw_vehicle_load(&v, path, NULL, 0);
    if (rc < 0)
        fail_msg("%s: %s", path, rw_error_message());
    return v;
}

/* Wheel names of the outputs (docs/outputs): the leading pair, then pairN from 2. */
static void test_wheel_names(void **state)
{
    (void)state;
    static const char *const want[] = {"leading_left", "leading_right", "pair2_left", "pair2_right",
                                       "pair3_left", "pair12_right"};
    static const int wheel[] = {0, 1, 2, 3, 4, 23};
    char nm[32];
    for (int k = 0; k < 6; k++) {
        rw_vehicle_wheel_name(nm, sizeof nm, wheel[k]);
        assert_string_equal(nm, want[k]);
        assert_int_equal(rw_vehicle_wheel_index(want[k], 24), wheel[k]);
    }
    assert_int_equal(rw_vehicle_wheel_index("pair3_left", 4), -1); /* a two-pair vehicle */
    assert_int_equal(rw_vehicle_wheel_index("leading", 4), -1);
}

static void test_sirio(void **state)
{
    (void)state;
    rw_vehicle *v = load("data/vehicles/sirio_tram.yaml");
    assert_int_equal(v->npairs, 6);            /* 004 §3: six drop axles */
    assert_close(v->mass, 40000, 0, 1e-6);     /* CASES.md: about 40 t empty */
    /* 6.7 t per axle (CASES.md) */
    for (size_t k = 0; k < v->npairs; k++)
        assert_close(v->pairs[k].load, 40000 * G_ACC / 6, 1e-12, 0);
    /* ordered from the front; wheelbase 1700 mm (004 Table 1) */
    for (size_t k = 1; k < v->npairs; k++)
        assert_true(v->pairs[k].x < v->pairs[k - 1].x);
    assert_close(v->pairs[0].x - v->pairs[1].x, 1.7, 1e-12, 0);
    const rw_vehicle_body *w = &v->p.bodies[v->pairs[0].body];
    assert_true(w->independent);
    assert_int_equal(w->clutch, RW_CLUTCH_STRAIGHT);
    assert_close(2 * w->wheel_radius, 0.660, 1e-12, 0);   /* 004 Table 1 */
    int motors = 0;
    for (size_t k = 0; k < v->npairs; k++)
        motors += v->p.bodies[v->pairs[k].body].motor;
    assert_int_equal(motors, 4);                /* two motor bogies */
    /* symmetric elements and body references resolved */
    assert_true(v->p.nelements > 0);
    for (size_t e = 0; e < v->p.nelements; e++) {
        assert_true(v->elem_body[e][0] >= 0);
        assert_true(v->elem_body[e][1] >= 0);
    }
    rw_vehicle_free(v);
}

static void test_erri_and_others(void **state)
{
    (void)state;
    rw_vehicle *v = load("data/vehicles/erri_wagon.yaml");
    /* 001 Table 1: 32000 + 2 x 2615 + 4 x (1503 + 2 x 155) */
    assert_close(v->mass, 32000 + 2 * 2615 + 4 * (1503 + 2 * 155), 1e-12, 0);
    assert_int_equal(v->npairs, 4);
    assert_close(v->p.bodies[v->pairs[0].body].wheel_radius, 0.46, 1e-12, 0);
    rw_vehicle_free(v);
    const char *more[] = {"data/vehicles/erri_hsr.yaml", "data/vehicles/crh2.yaml", "data/vehicles/metro_4car.yaml",
                          "data/vehicles/manchester_vehicle1.yaml"};
    const size_t pairs[] = {4, 4, 10, 4};
    for (size_t i = 0; i < 4; i++) {
        v = load(more[i]);
        assert_int_equal(v->npairs, pairs[i]);
        printf("%s: %.0f kg, %zu wheel pairs, %.2f t per axle\n", more[i], v->mass, v->npairs,
               v->pairs[0].load / G_ACC / 1e3);
        rw_vehicle_free(v);
    }
    v = load("data/vehicles/crh2.yaml");
    /* CASES.md: CRH2 axle load <= 14 t */
    assert_true(v->pairs[0].load / G_ACC <= 14000);
    rw_vehicle_free(v);
}

static void test_bad_element(void **state)
{
    (void)state;
    rw_vehicle_body b[2];
    memset(b, 0, sizeof b);
    b[0].name = "ws";
    b[0].type = RW_BODY_WHEELSET;
    b[0].mass = 1000;
    b[0].Iz = 500;
    b[0].wheel_radius = 0.46;
    b[0].contact_spacing = 1.5;
    b[1].name = "frame";
    b[1].type = RW_BODY_BOGIE;
    b[1].mass = 2000;
    b[1].Iz = 2000;
    rw_vehicle_element e;
    memset(&e, 0, sizeof e);
    e.name = "spring";
    e.body1 = "frame";
    e.body2 = "nowhere";
    rw_vehicle_params p;
    memset(&p, 0, sizeof p);
    p.bodies = b;
    p.nbodies = 2;
    p.elements = &e;
    p.nelements = 1;
    rw_vehicle *v = NULL;
    assert_int_equal(rw_vehicle_new(&v, &p), RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "nowhere"));
    assert_null(v);
    /* given static load + share of the rest */
    e.body2 = "ws";
    b[0].static_load = 20e3;
    assert_int_equal(rw_vehicle_new(&v, &p), 0);
    assert_close(v->pairs[0].load, 20e3, 1e-12, 0);
    assert_close(v->cg_height, 0, 0, 1e-12);
    rw_vehicle_free(v);
    /* no wheelset */
    b[0].type = RW_BODY_CARBODY;
    assert_int_equal(rw_vehicle_new(&v, &p), RW_EINPUT);
    rw_vehicle_free(NULL);
}

static void test_resistance(void **state)
{
    (void)state;
    rw_vehicle *v = load("data/vehicles/sirio_tram.yaml");
    assert_close(rw_vehicle_resistance(v, 10), 800 + 10 * 10 + 3 * 100, 1e-12, 0);
    /* the tram is its own train: 4 motored pairs of 6, all 6 braked */
    assert_int_equal(v->train_motored, 4);
    assert_int_equal(v->train_braked, 6);
    assert_close(v->train_mass, v->mass, 1e-15, 0);
    rw_vehicle_free(v);
}

/* Running resistance is the train's: per-wheel longitudinal force of the CRH2 motor
 * car at 300 km/h, constant speed, by hand from the data file's train. */
static void test_train_effort_by_hand(void **state)
{
    (void)state;
    rw_vehicle *v = load("data/vehicles/crh2.yaml");
    const double m_car = 34500 + 2 * 3500 + 4 * 2200, M = 8 * m_car, V = 300 / 3.6;
    assert_close(v->train_mass, M, 1e-15, 0);
    assert_int_equal(v->train_motored, 16);
    double R = 3472.7 + 105.68 * V + 5.8409 * V * V; /* 52.84 kN */
    assert_close(rw_vehicle_train_effort(v, V, 0), R, 1e-13, 0);
    assert_close(R, 52.84e3, 0, 10);
    for (size_t k = 0; k < v->npairs; k++) {
        double Fw = 0.5 * rw_vehicle_pair_effort(v, k, R), N = 0.5 * v->pairs[k].load;
        assert_close(Fw, R / 32, 1e-13, 0);
        /* Fx/N = 1.65 kN / 61.7 kN = 0.0268 (the car alone: 61.4 kN / 8 wheels, 0.124) */
        assert_close(Fw / N, 0.0268, 0, 5e-4);
    }
    /* accelerating at 0.3 m/s^2 adds M k_rot a over the same 16 axles */
    assert_close(rw_vehicle_train_effort(v, V, 0.3), R + M * 1.05 * 0.3, 1e-13, 0);
    /* braking: the train's braked axles (8 cars x 4) share it */
    assert_int_equal(v->train_braked, 32);
    assert_close(rw_vehicle_pair_effort(v, 0, -64e3), -2e3, 1e-15, 0);
    assert_close(rw_vehicle_pair_effort(v, 0, 64e3), 64e3 / 16, 1e-15, 0);
    rw_vehicle_free(v);
}

/* A hauled wagon carries no tractive effort at its wheels; it brakes on its own axles. */
static void test_hauled_wagon(void **state)
{
    (void)state;
    rw_vehicle *v = load("data/vehicles/erri_wagon.yaml");
    assert_int_equal(v->train_motored, 0);
    double F = rw_vehicle_train_effort(v, 30, 0);
    assert_true(F > 0);
    for (size_t k = 0; k < v->npairs; k++) {
        assert_close(rw_vehicle_pair_effort(v, k, F), 0, 0, 0);
        assert_close(rw_vehicle_pair_effort(v, k, -F), -F / 4, 1e-15, 0);
    }
    rw_vehicle_free(v);
}

/* Train counts below the vehicle's own are input errors naming the key. */
static void test_train_bad_counts(void **state)
{
    (void)state;
    rw_vehicle_body b[3] = {{.name = "car", .type = RW_BODY_CARBODY, .mass = 30000, .Iz = 1e6},
                            {.name = "ws1", .type = RW_BODY_WHEELSET, .x = 1, .mass = 1500, .Iz = 800,
                             .wheel_radius = 0.46, .contact_spacing = 1.5, .motor = 1, .brake = 1},
                            {.name = "ws2", .type = RW_BODY_WHEELSET, .x = -1, .mass = 1500, .Iz = 800,
                             .wheel_radius = 0.46, .contact_spacing = 1.5, .motor = 1, .brake = 1}};
    rw_vehicle_params p;
    memset(&p, 0, sizeof p);
    p.bodies = b;
    p.nbodies = 3;
    p.train.vehicles = 2;
    p.train.motored_axles = 1;
    rw_vehicle *v = NULL;
    assert_int_equal(rw_vehicle_new(&v, &p), RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "train.motored_axles"));
    p.train.motored_axles = 0;
    p.train.braked_axles = 1;
    assert_int_equal(rw_vehicle_new(&v, &p), RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "train.braked_axles"));
    p.train.braked_axles = 0;
    p.train.mass = 10000;
    assert_int_equal(rw_vehicle_new(&v, &p), RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "train.mass"));
    p.train.mass = 0;
    assert_int_equal(rw_vehicle_new(&v, &p), 0);
    assert_close(v->train_mass, 2 * 33000, 1e-15, 0);
    assert_int_equal(v->train_motored, 4);
    assert_int_equal(v->train_braked, 4);
    /* the 4 motored axles of the 2-vehicle train share 1000 N of traction */
    assert_close(rw_vehicle_pair_effort(v, 0, 1000), 250, 1e-15, 0);
    rw_vehicle_free(v);
}

/* The turned vehicle of the return trip: pairs in reverse order, x negated, loads,
 * motors and the train unchanged. */
static void test_turned(void **state)
{
    (void)state;
    rw_vehicle *v = load("data/vehicles/metro_4car.yaml"), *t = NULL;
    assert_int_equal(rw_vehicle_new_turned(&t, v), 0);
    assert_int_equal(t->npairs, v->npairs);
    for (size_t k = 0; k < v->npairs; k++) {
        const rw_vehicle_pair *a = &v->pairs[k], *b = &t->pairs[v->npairs - 1 - k];
        assert_close(b->x, -a->x, 0, 0);
        assert_close(b->load, a->load, 1e-15, 0);
        assert_int_equal(t->p.bodies[b->body].motor, v->p.bodies[a->body].motor);
        assert_string_equal(t->p.bodies[b->body].name, v->p.bodies[a->body].name);
    }
    for (size_t e = 0; e < v->p.nelements; e++) {
        assert_close(t->p.elements[e].x, -v->p.elements[e].x, 0, 0);
        assert_close(t->p.elements[e].y, v->p.elements[e].y, 0, 0);
    }
    assert_close(t->train_mass, v->train_mass, 0, 0);
    assert_int_equal(t->train_motored, v->train_motored);
    assert_close(t->mass, v->mass, 1e-15, 0);
    rw_vehicle_free(t);
    rw_vehicle_free(v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_wheel_names),
        cmocka_unit_test(test_sirio),
        cmocka_unit_test(test_erri_and_others),
        cmocka_unit_test(test_bad_element),
        cmocka_unit_test(test_resistance),
        cmocka_unit_test(test_train_effort_by_hand),
        cmocka_unit_test(test_hauled_wagon),
        cmocka_unit_test(test_train_bad_counts),
        cmocka_unit_test(test_turned),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
