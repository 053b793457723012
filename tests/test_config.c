/* Tests for the configuration loader: every error class, units, includes,
 * overrides, defaults, hashing and freeing.  Fixtures: tests/fixtures/config/. */
#include "rw_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/config.h"
#include "railwear/error.h"

#define FIX "tests/fixtures/config"

/* ------------------------------------------------------------ test schema */

typedef struct t_vehicle {
    double wheel_radius; /* m */
    double mass;         /* kg (YAML t) */
    int axles;
    int powered;
    int law;
    char *profile;
    double *stiffness;   /* N/m (YAML MN/m) */
    size_t nstiffness;
    double flange_angle; /* rad (YAML deg), optional */
} t_vehicle;

typedef struct t_section {
    double radius, length;
    char *label;
} t_section;

typedef struct t_brake {
    double force_min, force_max; /* N (YAML kN) */
} t_brake;

typedef struct t_case {
    char *name;
    char *description;
    t_vehicle vehicle;
    t_section *sections;
    size_t nsections;
    double speed;        /* m/s (YAML km/h) */
    double *weights;
    size_t nweights;
    t_brake brake;
} t_case;

static const char *const law_names[] = {"linear", "fastsim", "polach", NULL};

static const rw_cfg_key vehicle_keys[] = {
    {.name = "wheel_radius", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.2, .max = 0.7, .def = "0.46",
     .offset = offsetof(t_vehicle, wheel_radius), .help = "rolling radius of the new wheel"},
    {.name = "mass", .type = RW_CFG_DOUBLE, .unit = "t", .scale = 1000, .min = 1, .max = 200,
     .flags = RW_CFG_REQUIRED, .offset = offsetof(t_vehicle, mass), .help = "vehicle mass"},
    {.name = "axles", .type = RW_CFG_INT, .min = 1, .max = 16, .def = "4",
     .offset = offsetof(t_vehicle, axles), .help = "number of axles"},
    {.name = "powered", .type = RW_CFG_BOOL, .def = "false", .offset = offsetof(t_vehicle, powered),
     .help = "traction on"},
    {.name = "law", .type = RW_CFG_ENUM, .def = "fastsim", .enum_names = law_names,
     .offset = offsetof(t_vehicle, law), .help = "creep law"},
    {.name = "profile", .type = RW_CFG_PATH, .offset = offsetof(t_vehicle, profile),
     .help = "wheel profile file"},
    {.name = "stiffness", .type = RW_CFG_DOUBLE_LIST, .unit = "MN/m", .scale = 1e6, .min = 0, .max = 1000,
     .def = "[10, 20]", .offset = offsetof(t_vehicle, stiffness),
     .count_offset = offsetof(t_vehicle, nstiffness), .help = "spring stiffnesses"},
    {.name = "flange_angle", .type = RW_CFG_DOUBLE, .unit = "deg", .scale = M_PI / 180, .min = 45, .max = 80,
     .def = "70", .flags = RW_CFG_OPTIONAL, .offset = offsetof(t_vehicle, flange_angle),
     .help = "flange angle"},
};
static const rw_cfg_schema vehicle_schema = {
    .name = "vehicle", .size = sizeof(t_vehicle), .keys = vehicle_keys, .nkeys = RW_CFG_NKEYS(vehicle_keys)};

static int section_validate(void *obj, const char *where)
{
    const t_section *s = obj;
    if (s->radius != 0.0 && s->radius < 10.0)
        return RW_ERROR(RW_EINPUT, "%s: radius %g m is neither 0 (tangent) nor at least 10 m", where,
                        s->radius);
    return 0;
}

static const rw_cfg_key section_keys[] = {
    {.name = "radius", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = INFINITY, .def = "0",
     .offset = offsetof(t_section, radius), .help = "curve radius, 0 for tangent track"},
    {.name = "length", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0, .max = 1e5, .flags = RW_CFG_REQUIRED,
     .offset = offsetof(t_section, length), .help = "section length"},
    {.name = "label", .type = RW_CFG_STRING, .def = "", .offset = offsetof(t_section, label), .help = "name"},
};
static const rw_cfg_schema section_schema = {.name = "section", .size = sizeof(t_section),
                                             .keys = section_keys, .nkeys = RW_CFG_NKEYS(section_keys),
                                             .validate = section_validate};

static int brake_validate(void *obj, const char *where)
{
    const t_brake *b = obj;
    if (!(b->force_min < b->force_max))
        return RW_ERROR(RW_EINPUT, "%s: force_min must be below force_max", where);
    return 0;
}

static const rw_cfg_key brake_keys[] = {
    {.name = "force_min", .type = RW_CFG_DOUBLE, .unit = "kN", .scale = 1e3, .offset = offsetof(t_brake, force_min)},
    {.name = "force_max", .type = RW_CFG_DOUBLE, .unit = "kN", .scale = 1e3, .offset = offsetof(t_brake, force_max)},
};
static const rw_cfg_schema brake_schema = {.name = "brake", .size = sizeof(t_brake), .keys = brake_keys,
                                           .nkeys = RW_CFG_NKEYS(brake_keys), .validate = brake_validate};

static const rw_cfg_key case_keys[] = {
    {.name = "name", .type = RW_CFG_STRING, .flags = RW_CFG_REQUIRED, .offset = offsetof(t_case, name),
     .help = "case name"},
    {.name = "description", .type = RW_CFG_STRING, .def = "", .offset = offsetof(t_case, description),
     .help = "one line"},
    {.name = "vehicle", .type = RW_CFG_SECTION, .offset = offsetof(t_case, vehicle), .sub = &vehicle_schema,
     .help = "the vehicle"},
    {.name = "sections", .type = RW_CFG_LIST, .offset = offsetof(t_case, sections),
     .count_offset = offsetof(t_case, nsections), .sub = &section_schema, .help = "line sections"},
    {.name = "speed", .type = RW_CFG_DOUBLE, .unit = "km/h", .scale = 1 / 3.6, .min = 0, .max = 120,
     .def = "50", .offset = offsetof(t_case, speed), .help = "running speed"},
    {.name = "weights", .type = RW_CFG_DOUBLE_LIST, .flags = RW_CFG_OPTIONAL, .offset = offsetof(t_case, weights),
     .count_offset = offsetof(t_case, nweights), .help = "weights of the sections"},
    {.name = "brake", .type = RW_CFG_SECTION, .flags = RW_CFG_OPTIONAL, .offset = offsetof(t_case, brake),
     .sub = &brake_schema, .help = "optional brake limits"},
};
static const rw_cfg_schema case_schema = {
    .name = "case", .size = sizeof(t_case), .keys = case_keys, .nkeys = RW_CFG_NKEYS(case_keys)};

/* A schema that can include itself through a list, for include cycles. */
typedef struct t_node {
    char *name;
    struct t_node *children;
    size_t nchildren;
} t_node;
static const rw_cfg_schema node_schema;
static const rw_cfg_key node_keys[] = {
    {.name = "name", .type = RW_CFG_STRING, .flags = RW_CFG_REQUIRED, .offset = offsetof(t_node, name)},
    {.name = "children", .type = RW_CFG_LIST, .offset = offsetof(t_node, children),
     .count_offset = offsetof(t_node, nchildren), .sub = &node_schema},
};
static const rw_cfg_schema node_schema = {
    .name = "node", .size = sizeof(t_node), .keys = node_keys, .nkeys = RW_CFG_NKEYS(node_keys)};

/* ---------------------------------------------------------------- helpers */

static int load_str(const char *text, t_case *c)
{
    rw_error_clear();
    return rw_cfg_load_string(&case_schema, text, "t.yaml", FIX, NULL, 0, c);
}

static int load_str_set(const char *text, const char *const *sets, size_t n, t_case *c)
{
    rw_cfg_override ov[8];
    static char storage[8][256];
    for (size_t i = 0; i < n; i++)
        assert_int_equal(rw_cfg_parse_override(sets[i], &ov[i], storage[i], sizeof storage[i]), 0);
    rw_error_clear();
    return rw_cfg_load_string(&case_schema, text, "t.yaml", FIX, ov, n, c);
}

/* The message contains `part`; prints the message otherwise. */
#define assert_msg_has(part)                                                                   \
    do {                                                                                       \
        if (!strstr(rw_error_message(), (part))) {                                             \
            print_error("message \"%s\" lacks \"%s\"\n", rw_error_message(), (part));          \
            fail();                                                                            \
        }                                                                                      \
    } while (0)

static int all_zero(const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++)
        if (b[i])
            return 0;
    return 1;
}

static const char *MINIMAL = "name: m\nvehicle:\n  mass: 30\n";

/* ------------------------------------------------------------------ tests */

static void test_good_file_units_and_includes(void **state)
{
    (void)state;
    t_case c;
    rw_error_clear();
    int rc = rw_cfg_load(&case_schema, FIX "/good.yaml", NULL, 0, &c);
    if (rc)
        print_error("%s\n", rw_error_message());
    assert_int_equal(rc, 0);
    assert_string_equal(c.name, "florence-like");
    assert_string_equal(c.description, "loader fixture: includes, lists, units");
    /* unit conversions: t -> kg, km/h -> m/s, MN/m -> N/m */
    assert_close(c.vehicle.mass, 35000.0, 1e-15, 0);
    assert_close(c.speed, 10.0, 1e-15, 0);
    assert_close(c.vehicle.wheel_radius, 0.34, 1e-15, 0);
    assert_int_equal(c.vehicle.axles, 6);
    assert_int_equal(c.vehicle.powered, 1);
    assert_int_equal(c.vehicle.law, 2);
    assert_int_equal(c.vehicle.nstiffness, 2);
    assert_close(c.vehicle.stiffness[0], 1.5e6, 1e-15, 0);
    assert_close(c.vehicle.stiffness[1], 2.5e6, 1e-15, 0);
    /* list with an inline item, an included item and a flow mapping */
    assert_int_equal(c.nsections, 3);
    assert_close(c.sections[0].length, 120, 0, 0);
    assert_close(c.sections[0].radius, 0, 0, 0);
    assert_string_equal(c.sections[0].label, "station");
    assert_close(c.sections[1].radius, 25, 0, 0);
    assert_string_equal(c.sections[1].label, "curve");
    assert_close(c.sections[2].length, 80, 0, 0);
    assert_string_equal(c.sections[2].label, "");
    assert_int_equal(c.nweights, 3);
    assert_close(c.weights[1], 0.25, 0, 0);
    /* optional key without value keeps zero (no default applied) */
    assert_close(c.vehicle.flange_angle, 0, 0, 0);
    rw_cfg_free(&case_schema, &c);
}

static void test_path_relative_to_including_file(void **state)
{
    (void)state;
    t_case c;
    assert_int_equal(rw_cfg_load(&case_schema, FIX "/good.yaml", NULL, 0, &c), 0);
    assert_string_equal(c.vehicle.profile, FIX "/vehicles/../profiles/wheel.csv");
    FILE *fp = fopen(c.vehicle.profile, "r");
    assert_non_null(fp);
    fclose(fp);
    rw_cfg_free(&case_schema, &c);
    /* in the top file, relative to its own folder; absolute paths untouched */
    assert_int_equal(load_str("name: p\nvehicle: {mass: 30, profile: profiles/w.csv}\n", &c), 0);
    assert_string_equal(c.vehicle.profile, FIX "/profiles/w.csv");
    rw_cfg_free(&case_schema, &c);
    assert_int_equal(load_str("name: p\nvehicle: {mass: 30, profile: /abs/w.csv}\n", &c), 0);
    assert_string_equal(c.vehicle.profile, "/abs/w.csv");
    rw_cfg_free(&case_schema, &c);
}

static void test_defaults_applied(void **state)
{
    (void)state;
    t_case c;
    assert_int_equal(load_str(MINIMAL, &c), 0);
    assert_close(c.vehicle.wheel_radius, 0.46, 1e-15, 0);
    assert_int_equal(c.vehicle.axles, 4);
    assert_int_equal(c.vehicle.powered, 0);
    assert_int_equal(c.vehicle.law, 1);
    assert_int_equal(c.vehicle.nstiffness, 2);
    assert_close(c.vehicle.stiffness[0], 1e7, 1e-15, 0);
    assert_close(c.vehicle.stiffness[1], 2e7, 1e-15, 0);
    assert_close(c.speed, 50 / 3.6, 1e-15, 0);
    assert_string_equal(c.description, "");
    assert_int_equal(c.nsections, 0);
    assert_null(c.sections);
    assert_null(c.weights);
    rw_cfg_free(&case_schema, &c);
}

static void test_defaults_function(void **state)
{
    (void)state;
    t_vehicle v;
    memset(&v, 0x5a, sizeof v); /* garbage in: zero-filled first */
    assert_int_equal(rw_cfg_defaults(&vehicle_schema, &v), 0);
    assert_close(v.wheel_radius, 0.46, 1e-15, 0);
    assert_close(v.mass, 0, 0, 0); /* required: no default */
    assert_null(v.profile);
    assert_int_equal(v.nstiffness, 2);
    rw_cfg_free(&vehicle_schema, &v);
    assert_null(v.stiffness);
    assert_int_equal(v.nstiffness, 0);
}

static void test_syntax_error_line_column(void **state)
{
    (void)state;
    t_case c;
    rw_error_clear();
    int rc = rw_cfg_load(&case_schema, FIX "/syntax.yaml", NULL, 0, &c);
    assert_int_equal(rc, RW_EINPUT);
    /* The flow list opened on line 4 is not closed before "speed:" on line 5. */
    assert_msg_has(FIX "/syntax.yaml:5:");
    assert_msg_has("YAML syntax error");
    assert_msg_has("line 4, column 10");
    assert_true(all_zero(&c, sizeof c));
    /* A tab used for indentation, from a string */
    assert_int_equal(load_str("name: x\nvehicle:\n\tmass: 3\n", &c), RW_EINPUT);
    assert_msg_has("t.yaml:3:1: YAML syntax error");
}

static void test_unknown_key_suggestion(void **state)
{
    (void)state;
    t_case c;
    rw_error_clear();
    assert_int_equal(rw_cfg_load(&case_schema, FIX "/misspelt.yaml", NULL, 0, &c), RW_EINPUT);
    assert_string_equal(rw_error_message(), FIX "/misspelt.yaml:4:3: vehicle.wheel_radus: unknown key "
                                                "'wheel_radus'; did you mean 'wheel_radius'?");
    assert_true(all_zero(&c, sizeof c));
}

static void test_unknown_key_transposition_and_case(void **state)
{
    (void)state;
    t_case c;
    assert_int_equal(load_str("nmae: x\n", &c), RW_EINPUT);
    assert_string_equal(rw_error_message(), "t.yaml:1:1: nmae: unknown key 'nmae'; did you mean 'name'?");
    assert_int_equal(load_str("name: x\nSpeed: 3\n", &c), RW_EINPUT);
    assert_msg_has("did you mean 'speed'?");
}

static void test_unknown_key_lists_known_keys(void **state)
{
    (void)state;
    t_case c;
    assert_int_equal(load_str("name: x\nvehicle:\n  mass: 3\n  bogie_pitch: 1.8\n", &c), RW_EINPUT);
    assert_msg_has("t.yaml:4:3: vehicle.bogie_pitch: unknown key 'bogie_pitch'; known keys here: "
                   "wheel_radius, mass, axles, powered, law, profile, stiffness, flange_angle");
}

static void test_wrong_type_number(void **state)
{
    (void)state;
    t_case c;
    assert_int_equal(load_str("name: x\nvehicle:\n  mass: heavy\n", &c), RW_EINPUT);
    assert_string_equal(rw_error_message(), "t.yaml:3:9: vehicle.mass: expected a number in t, got 'heavy'");
    assert_int_equal(load_str("name: x\nvehicle:\n  mass: \"30\"\n", &c), RW_EINPUT);
    assert_msg_has("expected a number in t, got the quoted string \"30\"");
    assert_int_equal(load_str("name: x\nvehicle:\n  mass:\n", &c), RW_EINPUT);
    assert_msg_has("vehicle.mass: expected a number in t, got no value");
    assert_int_equal(load_str("name: x\nvehicle:\n  mass: [1]\n", &c), RW_EINPUT);
    assert_msg_has("got a list");
}

static void test_wrong_type_structure(void **state)
{
    (void)state;
    t_case c;
    assert_int_equal(load_str("name: x\nvehicle: [1, 2]\n", &c), RW_EINPUT);
    assert_msg_has("t.yaml:2:10: vehicle: expected a mapping of keys (or the path of a file to include), got a list");
    assert_int_equal(load_str("name: x\nvehicle: {mass: 3}\nsections: {length: 3}\n", &c), RW_EINPUT);
    assert_msg_has("t.yaml:3:11: sections: expected a list of section entries");
    assert_int_equal(load_str("- a\n- b\n", &c), RW_EINPUT);
    assert_msg_has("t.yaml:1:1: the file must hold a mapping");
    assert_int_equal(load_str("name: [a]\n", &c), RW_EINPUT);
    assert_msg_has("name: expected a string, got a list");
}

static void test_out_of_range(void **state)
{
    (void)state;
    t_case c;
    assert_int_equal(load_str("name: x\nvehicle:\n  mass: 30\n  wheel_radius: 2.5\n", &c), RW_EINPUT);
    assert_string_equal(rw_error_message(),
                        "t.yaml:4:17: vehicle.wheel_radius: value 2.5 m is out of range [0.2, 0.7] m");
    /* one-sided bound written with INFINITY */
    assert_int_equal(load_str("name: x\nvehicle: {mass: 30}\nsections: [{radius: -5, length: 1}]\n", &c),
                     RW_EINPUT);
    assert_msg_has("sections[0].radius: value -5 m is out of range [0, inf) m");
    /* integers are range checked too */
    assert_int_equal(load_str("name: x\nvehicle: {mass: 30, axles: 17}\n", &c), RW_EINPUT);
    assert_msg_has("vehicle.axles: value 17 is out of range [1, 16]");
}

static void test_value_with_unit(void **state)
{
    (void)state;
    t_case c;
    assert_int_equal(load_str("name: x\nvehicle: {mass: 30 t, wheel_radius: 0.4 m}\n", &c), 0);
    assert_close(c.vehicle.mass, 30000, 1e-15, 0);
    assert_close(c.vehicle.wheel_radius, 0.4, 1e-15, 0);
    rw_cfg_free(&case_schema, &c);
    assert_int_equal(load_str("name: x\nvehicle: {mass: 30, wheel_radius: 400 mm}\n", &c), RW_EINPUT);
    assert_msg_has("vehicle.wheel_radius: expected a plain number in m, got '400 mm' (write the number alone, in m)");
}

static void test_nan_inf_rejected(void **state)
{
    (void)state;
    t_case c;
    const char *bad[] = {".nan", ".inf", "-.inf", ".NaN", "inf", "nan", "1e999"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char text[128];
        snprintf(text, sizeof text, "name: x\nvehicle: {mass: 30}\nspeed: %s\n", bad[i]);
        assert_int_equal(load_str(text, &c), RW_EINPUT);
        assert_msg_has("speed: value");
        assert_msg_has("not a finite number");
    }
}

static void test_missing_required_key(void **state)
{
    (void)state;
    t_case c;
    assert_int_equal(load_str("vehicle: {mass: 30}\n", &c), RW_EINPUT);
    assert_string_equal(rw_error_message(), "t.yaml:1:1: missing required key 'name' (case name)");
    assert_int_equal(load_str("name: x\nvehicle:\n  axles: 2\n", &c), RW_EINPUT);
    assert_string_equal(rw_error_message(),
                        "t.yaml:3:3: vehicle: missing required key 'mass' (vehicle mass, in t)");
    assert_true(all_zero(&c, sizeof c));
}

static void test_missing_required_in_absent_section(void **state)
{
    (void)state;
    t_case c;
    assert_int_equal(load_str("name: x\n", &c), RW_EINPUT);
    assert_msg_has("vehicle.mass: missing required key 'mass'");
    assert_msg_has("section 'vehicle' is absent");
}

static void test_required_key_given_by_override(void **state)
{
    (void)state;
    t_case c;
    /* required keys missing from the file may come from --set */
    const char *sets[] = {"vehicle.mass=12", "name=from-set"};
    assert_int_equal(load_str_set("speed: 10\n", sets, 2, &c), 0);
    assert_close(c.vehicle.mass, 12000, 1e-15, 0);
    assert_string_equal(c.name, "from-set");
    rw_cfg_free(&case_schema, &c);
    /* several missing keys: the first is reported, the others named */
    assert_int_equal(load_str("speed: 10\nsections: [{radius: 20}]\n", &c), RW_EINPUT);
    assert_string_equal(rw_error_message(), "t.yaml:2:12: sections[0]: missing required key 'length' "
                                            "(section length, in m) (also missing: name, vehicle.mass)");
    /* an error in an override comes before keys the file lacks */
    const char *range[] = {"speed=500"};
    assert_int_equal(load_str_set("description: x\n", range, 1, &c), RW_EINPUT);
    assert_msg_has("--set speed=500: speed: value 500 km/h is out of range [0, 120] km/h");
}

static void test_missing_required_in_list_item(void **state)
{
    (void)state;
    t_case c;
    assert_int_equal(load_str("name: x\nvehicle: {mass: 3}\nsections:\n  - length: 5\n  - radius: 30\n", &c),
                     RW_EINPUT);
    assert_string_equal(rw_error_message(),
                        "t.yaml:5:5: sections[1]: missing required key 'length' (section length, in m)");
}

static void test_duplicate_key(void **state)
{
    (void)state;
    t_case c;
    rw_error_clear();
    assert_int_equal(rw_cfg_load(&case_schema, FIX "/dup.yaml", NULL, 0, &c), RW_EINPUT);
    assert_string_equal(rw_error_message(),
                        FIX "/dup.yaml:5:3: vehicle.mass: duplicate key 'mass' (first given at line 3, column 3)");
}

static void test_bad_include_path(void **state)
{
    (void)state;
    t_case c;
    rw_error_clear();
    assert_int_equal(rw_cfg_load(&case_schema, FIX "/bad_include.yaml", NULL, 0, &c), RW_EINPUT);
    assert_string_equal(rw_error_message(),
                        FIX "/bad_include.yaml:2:10: vehicle: cannot read included file "
                            "'vehicles/no_such_vehicle.yaml' (resolved to '" FIX
                            "/vehicles/no_such_vehicle.yaml'): No such file or directory");
    /* a directory is not a file */
    assert_int_equal(load_str("name: x\nvehicle: vehicles\n", &c), RW_EINPUT);
    assert_msg_has("Is a directory");
}

static void test_include_cycle(void **state)
{
    (void)state;
    t_node n;
    rw_error_clear();
    assert_int_equal(rw_cfg_load(&node_schema, FIX "/tree_a.yaml", NULL, 0, &n), RW_EINPUT);
    assert_msg_has(FIX "/tree_b.yaml:4:5: children[0].children[1]: include cycle: ");
    assert_msg_has(FIX "/tree_a.yaml -> " FIX "/tree_b.yaml -> " FIX "/tree_a.yaml");
    assert_true(all_zero(&n, sizeof n));
}

static void test_nested_lists_and_repeated_includes(void **state)
{
    (void)state;
    t_node n;
    rw_error_clear();
    /* the same file included twice on different branches is not a cycle */
    assert_int_equal(rw_cfg_load(&node_schema, FIX "/tree_root.yaml", NULL, 0, &n), 0);
    assert_string_equal(n.name, "root");
    assert_int_equal(n.nchildren, 2);
    assert_string_equal(n.children[0].name, "leaf");
    assert_string_equal(n.children[1].name, "inline");
    assert_int_equal(n.children[1].nchildren, 1);
    assert_string_equal(n.children[1].children[0].name, "leaf");
    rw_cfg_free(&node_schema, &n);
    assert_null(n.children);
}

static void test_error_inside_included_file(void **state)
{
    (void)state;
    t_case c;
    /* the location is the included file's own line and column */
    assert_int_equal(load_str("name: x\nvehicle: vehicles/tram.yaml\nspeed: 10\n", &c), 0);
    rw_cfg_free(&case_schema, &c);
    assert_int_equal(load_str("name: x\nvehicle: {mass: 3}\nsections: [lines/curve.yaml, {length: 1, radius: 5}]\n", &c),
                     RW_EINPUT);
    assert_msg_has("t.yaml:3:30: sections[1]: radius 5 m is neither 0");
}

static void test_double_list(void **state)
{
    (void)state;
    t_case c;
    assert_int_equal(load_str("name: x\nvehicle:\n  mass: 3\n  stiffness: [1, 2e2, 3]\n", &c), 0);
    assert_int_equal(c.vehicle.nstiffness, 3);
    assert_close(c.vehicle.stiffness[1], 2e8, 1e-15, 0);
    rw_cfg_free(&case_schema, &c);
    assert_int_equal(load_str("name: x\nvehicle:\n  mass: 3\n  stiffness: [1, x, 3]\n", &c), RW_EINPUT);
    assert_string_equal(rw_error_message(), "t.yaml:4:18: vehicle.stiffness[1]: expected a number in MN/m, got 'x'");
    assert_int_equal(load_str("name: x\nvehicle:\n  mass: 3\n  stiffness: [1, 2000]\n", &c), RW_EINPUT);
    assert_msg_has("vehicle.stiffness[1]: value 2000 MN/m is out of range [0, 1000] MN/m");
    assert_int_equal(load_str("name: x\nvehicle:\n  mass: 3\n  stiffness: 5\n", &c), RW_EINPUT);
    assert_msg_has("vehicle.stiffness: expected a list of numbers in MN/m");
    /* an empty list is allowed */
    assert_int_equal(load_str("name: x\nvehicle:\n  mass: 3\n  stiffness: []\n", &c), 0);
    assert_int_equal(c.vehicle.nstiffness, 0);
    rw_cfg_free(&case_schema, &c);
}

static void test_enum(void **state)
{
    (void)state;
    t_case c;
    assert_int_equal(load_str("name: x\nvehicle: {mass: 3, law: linear}\n", &c), 0);
    assert_int_equal(c.vehicle.law, 0);
    rw_cfg_free(&case_schema, &c);
    assert_int_equal(load_str("name: x\nvehicle: {mass: 3, law: fastsimm}\n", &c), RW_EINPUT);
    assert_string_equal(rw_error_message(), "t.yaml:2:25: vehicle.law: unknown value 'fastsimm'; allowed: "
                                            "linear, fastsim, polach; did you mean 'fastsim'?");
}

static void test_bool_and_int(void **state)
{
    (void)state;
    t_case c;
    const char *yes[] = {"true", "True", "yes", "on", "ON"};
    for (size_t i = 0; i < 5; i++) {
        char text[128];
        snprintf(text, sizeof text, "name: x\nvehicle: {mass: 3, powered: %s}\n", yes[i]);
        assert_int_equal(load_str(text, &c), 0);
        assert_int_equal(c.vehicle.powered, 1);
        rw_cfg_free(&case_schema, &c);
    }
    assert_int_equal(load_str("name: x\nvehicle: {mass: 3, powered: off}\n", &c), 0);
    assert_int_equal(c.vehicle.powered, 0);
    rw_cfg_free(&case_schema, &c);
    assert_int_equal(load_str("name: x\nvehicle: {mass: 3, powered: maybe}\n", &c), RW_EINPUT);
    assert_msg_has("vehicle.powered: expected true or false (also yes/no, on/off), got 'maybe'");
    assert_int_equal(load_str("name: x\nvehicle: {mass: 3, axles: 2.5}\n", &c), RW_EINPUT);
    assert_msg_has("vehicle.axles: expected an integer, got '2.5'");
    assert_int_equal(load_str("name: x\nvehicle: {mass: 3, axles: 1e1}\n", &c), 0);
    assert_int_equal(c.vehicle.axles, 10);
    rw_cfg_free(&case_schema, &c);
}

static void test_override_simple(void **state)
{
    (void)state;
    t_case c;
    const char *sets[] = {"vehicle.mass=40", "speed=72", "vehicle.law=linear", "name=renamed"};
    assert_int_equal(load_str_set(MINIMAL, sets, 4, &c), 0);
    assert_close(c.vehicle.mass, 40000, 1e-15, 0);
    assert_close(c.speed, 20, 1e-15, 0);
    assert_int_equal(c.vehicle.law, 0);
    assert_string_equal(c.name, "renamed");
    rw_cfg_free(&case_schema, &c);
}

static void test_override_strings_verbatim(void **state)
{
    (void)state;
    t_case c;
    /* string keys take the text after '=' as written; paths stay relative to the cwd */
    const char *sets[] = {"description=line T1: Villa Costanza - SMN [2012]", "vehicle.profile=data/w.csv",
                          "name="};
    assert_int_equal(load_str_set(MINIMAL, sets, 3, &c), 0);
    assert_string_equal(c.description, "line T1: Villa Costanza - SMN [2012]");
    assert_string_equal(c.vehicle.profile, "data/w.csv");
    assert_string_equal(c.name, "");
    rw_cfg_free(&case_schema, &c);
    const char *nopath[] = {"vehicle.profile="};
    assert_int_equal(load_str_set(MINIMAL, nopath, 1, &c), RW_EINPUT);
    assert_msg_has("vehicle.profile: expected a file path, got no value");
    /* a dotted key in YAML is explained */
    assert_int_equal(load_str("name: x\nvehicle.mass: 3\n", &c), RW_EINPUT);
    assert_msg_has("t.yaml:2:1: vehicle.mass: unknown key 'vehicle.mass' (a dotted path works only with --set");
}

static void test_override_list_index(void **state)
{
    (void)state;
    t_case c;
    const char *text = "name: x\nvehicle: {mass: 3}\nsections: [{length: 1}, {length: 2}]\n";
    const char *sets[] = {"sections[1].radius=300", "vehicle.stiffness[1]=7", "sections[0]={length: 9}"};
    assert_int_equal(load_str_set(text, sets, 3, &c), 0);
    assert_close(c.sections[1].radius, 300, 0, 0);
    assert_close(c.sections[1].length, 2, 0, 0);
    assert_close(c.sections[0].length, 9, 0, 0);
    assert_close(c.vehicle.stiffness[1], 7e6, 1e-15, 0);
    rw_cfg_free(&case_schema, &c);
    /* appending an item needs the whole mapping, and its required keys */
    const char *app[] = {"sections[2]={length: 4, label: new}", "vehicle.stiffness=[5, 6, 7]"};
    assert_int_equal(load_str_set(text, app, 2, &c), 0);
    assert_int_equal(c.nsections, 3);
    assert_string_equal(c.sections[2].label, "new");
    assert_close(c.sections[2].radius, 0, 0, 0);
    assert_int_equal(c.vehicle.nstiffness, 3);
    assert_close(c.vehicle.stiffness[2], 7e6, 1e-15, 0);
    rw_cfg_free(&case_schema, &c);
    const char *app_bad[] = {"sections[2]={radius: 40}"};
    assert_int_equal(load_str_set(text, app_bad, 1, &c), RW_EINPUT);
    assert_msg_has("--set sections[2]={radius: 40}: sections[2]: missing required key 'length'");
}

static void test_override_errors(void **state)
{
    (void)state;
    t_case c;
    const char *range[] = {"vehicle.wheel_radius=2.5"};
    assert_int_equal(load_str_set(MINIMAL, range, 1, &c), RW_EINPUT);
    assert_string_equal(rw_error_message(), "--set vehicle.wheel_radius=2.5: vehicle.wheel_radius: value 2.5 m "
                                            "is out of range [0.2, 0.7] m");
    assert_true(all_zero(&c, sizeof c));
    const char *unknown[] = {"vehicle.wheel_radios=0.3"};
    assert_int_equal(load_str_set(MINIMAL, unknown, 1, &c), RW_EINPUT);
    assert_msg_has("--set vehicle.wheel_radios=0.3: vehicle.wheel_radios: unknown key 'wheel_radios'; "
                   "did you mean 'wheel_radius'?");
    const char *index[] = {"sections[5].radius=30"};
    assert_int_equal(load_str_set(MINIMAL, index, 1, &c), RW_EINPUT);
    assert_msg_has("sections[5]: index 5 is out of range: the list has 0 items");
    const char *noindex[] = {"sections.radius=30"};
    assert_int_equal(load_str_set(MINIMAL, noindex, 1, &c), RW_EINPUT);
    assert_msg_has("sections: is a list; give an item index, e.g. sections[0].radius");
    const char *type[] = {"vehicle.mass=heavy"};
    assert_int_equal(load_str_set(MINIMAL, type, 1, &c), RW_EINPUT);
    assert_msg_has("--set vehicle.mass=heavy: vehicle.mass: expected a number in t, got 'heavy'");
    const char *syntax[] = {"speed=[1, 2"};
    assert_int_equal(load_str_set(MINIMAL, syntax, 1, &c), RW_EINPUT);
    assert_msg_has("--set speed=[1, 2: YAML syntax error in the value");
    const char *scalar[] = {"speed.x=1"};
    assert_int_equal(load_str_set(MINIMAL, scalar, 1, &c), RW_EINPUT);
    assert_msg_has("speed: is a number and has no keys below it");
    const char *empty[] = {"speed="};
    assert_int_equal(load_str_set(MINIMAL, empty, 1, &c), RW_EINPUT);
    assert_msg_has("speed: expected a number in km/h, got no value");
}

/* One override on `text` fails with exactly `msg` and leaves nothing behind. */
static void assert_set_fails(const char *text, const char *set, const char *msg)
{
    t_case c;
    const char *sets[] = {set};
    assert_int_equal(load_str_set(text, sets, 1, &c), RW_EINPUT);
    assert_string_equal(rw_error_message(), msg);
    assert_true(all_zero(&c, sizeof c));
}

/* Every stage of an override path: malformed segments, indices on keys that are no
 * lists, items of a list of numbers (set, appended, out of range), items of a list of
 * mappings past its end. */
static void test_override_path_stages(void **state)
{
    (void)state;
    const char *text = "name: x\nvehicle: {mass: 3}\nsections: [{length: 1}, {length: 2}]\n";
    assert_set_fails(text, "vehicle..mass=1", "--set vehicle..mass=1: malformed key path (empty or overlong name)");
    assert_set_fails(text, "sections[x]=1",
                     "--set sections[x]=1: malformed key path: expected a non-negative index after '['");
    assert_set_fails(text, "sections[1=1", "--set sections[1=1: malformed key path: expected ']' after the index");
    assert_set_fails(text, "vehicle.=1", "--set vehicle.=1: malformed key path: trailing '.'");
    assert_set_fails(text, "vehicle.mass[0]=3",
                     "--set vehicle.mass[0]=3: vehicle.mass: is a number, not a list; remove '[0]'");
    assert_set_fails(text, "vehicle.stiffness[0].x=1",
                     "--set vehicle.stiffness[0].x=1: vehicle.stiffness[0]: is a list of numbers; nothing is "
                     "below its items");
    assert_set_fails(text, "vehicle.stiffness[3]=1",
                     "--set vehicle.stiffness[3]=1: vehicle.stiffness[3]: index 3 is out of range: the list has "
                     "2 items");
    assert_set_fails(text, "vehicle.stiffness[0]=2000",
                     "--set vehicle.stiffness[0]=2000: vehicle.stiffness[0]: value 2000 MN/m is out of range "
                     "[0, 1000] MN/m");
    assert_set_fails(text, "sections[2].radius=30",
                     "--set sections[2].radius=30: sections[2]: index 2 is out of range: the list has 2 items; "
                     "to add one, set the whole item to a mapping (e.g. --set 'a[3]={x: 1}')");
    /* the default [10, 20] MN/m gains a third number; the item set last keeps its length */
    t_case c;
    const char *append[] = {"vehicle.stiffness[2]=30", "sections[1]={radius: 50}"};
    assert_int_equal(load_str_set(text, append, 2, &c), 0);
    assert_int_equal(c.vehicle.nstiffness, 3);
    assert_close(c.vehicle.stiffness[0], 10e6, 1e-15, 0);
    assert_close(c.vehicle.stiffness[2], 30e6, 1e-15, 0);
    assert_close(c.sections[1].radius, 50, 0, 0);
    assert_close(c.sections[1].length, 2, 0, 0);
    rw_cfg_free(&case_schema, &c);
}

static void test_parse_override(void **state)
{
    (void)state;
    rw_cfg_override ov;
    char buf[64];
    assert_int_equal(rw_cfg_parse_override(" a.b[2].c = x=y", &ov, buf, sizeof buf), 0);
    assert_string_equal(ov.path, "a.b[2].c");
    assert_string_equal(ov.value, " x=y");
    assert_int_equal(rw_cfg_parse_override("a.b", &ov, buf, sizeof buf), RW_EUSAGE);
    assert_msg_has("--set expects key.path=value, got 'a.b' (no '=')");
    assert_int_equal(rw_cfg_parse_override("=3", &ov, buf, sizeof buf), RW_EUSAGE);
    assert_int_equal(rw_cfg_parse_override("a b=3", &ov, buf, sizeof buf), RW_EUSAGE);
    char tiny[4];
    assert_int_equal(rw_cfg_parse_override("abc=3", &ov, tiny, sizeof tiny), RW_EUSAGE);
}

static void test_validator_location(void **state)
{
    (void)state;
    t_case c;
    assert_int_equal(load_str("name: x\nvehicle: {mass: 3}\nsections:\n  - {length: 1}\n  - {length: 2, radius: 4}\n", &c),
                     RW_EINPUT);
    assert_string_equal(rw_error_message(), "t.yaml:5:5: sections[1]: radius 4 m is neither 0 (tangent) nor at least 10 m");
    /* validators also see values changed by --set */
    const char *sets[] = {"sections[0].radius=3"};
    assert_int_equal(load_str_set("name: x\nvehicle: {mass: 3}\nsections: [{length: 1}]\n", sets, 1, &c), RW_EINPUT);
    assert_msg_has("sections[0]: radius 3 m is neither 0");
}

static void test_optional_section_validated_only_when_given(void **state)
{
    (void)state;
    t_case c;
    /* absent: its validator (which would fail on zeros) is not run */
    assert_int_equal(load_str(MINIMAL, &c), 0);
    rw_cfg_free(&case_schema, &c);
    assert_int_equal(load_str("name: x\nvehicle: {mass: 3}\nbrake:\n  force_min: 5\n  force_max: 2\n", &c),
                     RW_EINPUT);
    assert_string_equal(rw_error_message(), "t.yaml:4:3: brake: force_min must be below force_max");
    const char *sets[] = {"brake.force_max=-1"};
    assert_int_equal(load_str_set(MINIMAL, sets, 1, &c), RW_EINPUT);
    assert_string_equal(rw_error_message(), "--set brake.force_max=-1: brake: force_min must be below force_max");
    /* decimal comma */
    assert_int_equal(load_str("name: x\nvehicle: {mass: 3}\nspeed: 3,5\n", &c), RW_EINPUT);
    assert_msg_has("(use '.' as the decimal separator)");
}

static void test_second_document_and_empty(void **state)
{
    (void)state;
    t_case c;
    assert_int_equal(load_str("name: a\nvehicle: {mass: 3}\n---\nname: b\n", &c), RW_EINPUT);
    assert_msg_has("t.yaml:4:1: a second YAML document");
    /* an empty file is an empty mapping: required keys are reported */
    assert_int_equal(load_str("# nothing\n", &c), RW_EINPUT);
    assert_msg_has("missing required key 'name'");
}

static void test_missing_top_file(void **state)
{
    (void)state;
    t_case c;
    rw_error_clear();
    assert_int_equal(rw_cfg_load(&case_schema, FIX "/nope.yaml", NULL, 0, &c), RW_EINPUT);
    assert_string_equal(rw_error_message(),
                        "cannot read configuration '" FIX "/nope.yaml': No such file or directory");
}

static void test_hash_stability(void **state)
{
    (void)state;
    t_case a, b, d;
    assert_int_equal(load_str("name: x\nspeed: 36\nvehicle: {mass: 30, axles: 2}\n", &a), 0);
    /* same values in another order and spelling: same hash */
    assert_int_equal(load_str("vehicle:\n  axles: 2\n  mass: 30.0\nspeed: 3.6e1\nname: x\n", &b), 0);
    assert_true(rw_cfg_hash(&case_schema, &a) == rw_cfg_hash(&case_schema, &b));
    assert_true(rw_cfg_hash(&case_schema, &a) == rw_cfg_hash(&case_schema, &a));
    const char *sets[] = {"vehicle.axles=3"};
    assert_int_equal(load_str_set("name: x\nspeed: 36\nvehicle: {mass: 30, axles: 2}\n", sets, 1, &d), 0);
    assert_true(rw_cfg_hash(&case_schema, &a) != rw_cfg_hash(&case_schema, &d));
    rw_cfg_free(&case_schema, &a);
    rw_cfg_free(&case_schema, &b);
    rw_cfg_free(&case_schema, &d);
    /* FNV-1a 64 offset basis for no data (published constant) */
    assert_true(rw_cfg_hash(NULL, NULL) == 14695981039346656037ULL);
}

/* An ENUM flagged RW_CFG_HASH_NAME hashes as a string key of the same name and text
 * would: FNV-1a 64 over "law\0polach\0", computed here from the published constants. */
typedef struct t_law {
    int law;
} t_law;
static const rw_cfg_key law_name_keys[] = {
    {.name = "law", .type = RW_CFG_ENUM, .def = "fastsim", .enum_names = law_names, .flags = RW_CFG_HASH_NAME,
     .offset = offsetof(t_law, law), .help = "creep law"},
};
static const rw_cfg_schema law_name_schema = {
    .name = "law", .size = sizeof(t_law), .keys = law_name_keys, .nkeys = RW_CFG_NKEYS(law_name_keys)};
static const rw_cfg_key law_index_keys[] = {
    {.name = "law", .type = RW_CFG_ENUM, .def = "fastsim", .enum_names = law_names,
     .offset = offsetof(t_law, law), .help = "creep law"},
};
static const rw_cfg_schema law_index_schema = {
    .name = "law", .size = sizeof(t_law), .keys = law_index_keys, .nkeys = RW_CFG_NKEYS(law_index_keys)};

static void test_hash_enum_by_name(void **state)
{
    (void)state;
    static const char bytes[] = "law\0polach"; /* with the terminating NUL: 11 bytes */
    unsigned long long want = 14695981039346656037ULL;
    for (size_t i = 0; i < sizeof bytes; i++) {
        want ^= (unsigned char)bytes[i];
        want *= 1099511628211ULL;
    }
    t_law a, b;
    assert_int_equal(rw_cfg_load_string(&law_name_schema, "law: polach\n", "t.yaml", ".", NULL, 0, &a), 0);
    assert_int_equal(a.law, 2);
    assert_true(rw_cfg_hash(&law_name_schema, &a) == want);
    /* by index, the same value hashes otherwise */
    assert_int_equal(rw_cfg_load_string(&law_index_schema, "law: polach\n", "t.yaml", ".", NULL, 0, &b), 0);
    assert_true(rw_cfg_hash(&law_index_schema, &b) != want);
    assert_int_equal(rw_cfg_enum_index(law_names, "polach"), 2);
    assert_int_equal(rw_cfg_enum_index(law_names, "linear"), 0);
    assert_int_equal(rw_cfg_enum_index(law_names, "kalker"), -1);
    assert_int_equal(rw_cfg_enum_index(law_names, NULL), -1);
    assert_int_equal(rw_cfg_enum_index(NULL, "linear"), -1);
}

static void test_free_everything(void **state)
{
    (void)state;
    t_case c;
    assert_int_equal(rw_cfg_load(&case_schema, FIX "/good.yaml", NULL, 0, &c), 0);
    rw_cfg_free(&case_schema, &c);
    assert_null(c.name);
    assert_null(c.sections);
    assert_int_equal(c.nsections, 0);
    assert_null(c.vehicle.stiffness);
    assert_null(c.vehicle.profile);
    rw_cfg_free(&case_schema, &c); /* twice is harmless */
    rw_cfg_free(&case_schema, NULL);
    rw_cfg_free(NULL, &c);
    /* a failure after lists were allocated frees them and zero-fills */
    assert_int_equal(load_str("name: x\nvehicle: {mass: 3}\nsections: [{length: 1}, {length: 2}]\nspeed: 999\n", &c),
                     RW_EINPUT);
    assert_true(all_zero(&c, sizeof c));
}

static void test_print_help(void **state)
{
    (void)state;
    char *buf = NULL;
    size_t n = 0;
    FILE *fp = open_memstream(&buf, &n);
    assert_non_null(fp);
    rw_cfg_print_help(fp, &case_schema, 0);
    fclose(fp);
    assert_non_null(strstr(buf, "vehicle.wheel_radius  (number, m, range [0.2, 0.7] m, default 0.46)"));
    assert_non_null(strstr(buf, "vehicle.mass  (number, t, range [1, 200] t, required)"));
    assert_non_null(strstr(buf, "sections[].length"));
    assert_non_null(strstr(buf, "one of linear|fastsim|polach"));
    assert_non_null(strstr(buf, "    rolling radius of the new wheel"));
    free(buf);
    fp = open_memstream(&buf, &n);
    rw_cfg_print_help(fp, &case_schema, 1);
    fclose(fp);
    assert_non_null(strstr(buf, "| key | type | unit | range | default | description |"));
    assert_non_null(strstr(buf, "| `vehicle.wheel_radius` | number | m | [0.2, 0.7] m | `0.46` | rolling radius"));
    assert_non_null(strstr(buf, "| `vehicle.law` | one of linear\\|fastsim\\|polach |"));
    free(buf);
}

/* The "did you mean" distance: optimal string alignment, by hand. */
static void test_edit_distance(void **state)
{
    (void)state;
    assert_int_equal(rw_cfg_edit_distance("kitten", "sitting"), 3);
    assert_int_equal(rw_cfg_edit_distance("wheel_step_depht", "wheel_step_depth"), 1); /* one swap */
    assert_int_equal(rw_cfg_edit_distance("Sample", "sample"), 0);                   /* case-insensitive */
    assert_int_equal(rw_cfg_edit_distance("", "abc"), 3);
    assert_int_equal(rw_cfg_edit_distance("ca", "abc"), 3); /* no edit of a swapped pair */
    char longer[80];
    memset(longer, 'a', sizeof longer - 1);
    longer[sizeof longer - 1] = 0;
    assert_true(rw_cfg_edit_distance(longer, "a") == (size_t)-1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_good_file_units_and_includes),
        cmocka_unit_test(test_path_relative_to_including_file),
        cmocka_unit_test(test_defaults_applied),
        cmocka_unit_test(test_defaults_function),
        cmocka_unit_test(test_syntax_error_line_column),
        cmocka_unit_test(test_unknown_key_suggestion),
        cmocka_unit_test(test_unknown_key_transposition_and_case),
        cmocka_unit_test(test_unknown_key_lists_known_keys),
        cmocka_unit_test(test_wrong_type_number),
        cmocka_unit_test(test_wrong_type_structure),
        cmocka_unit_test(test_out_of_range),
        cmocka_unit_test(test_value_with_unit),
        cmocka_unit_test(test_nan_inf_rejected),
        cmocka_unit_test(test_missing_required_key),
        cmocka_unit_test(test_missing_required_in_absent_section),
        cmocka_unit_test(test_missing_required_in_list_item),
        cmocka_unit_test(test_required_key_given_by_override),
        cmocka_unit_test(test_duplicate_key),
        cmocka_unit_test(test_bad_include_path),
        cmocka_unit_test(test_include_cycle),
        cmocka_unit_test(test_nested_lists_and_repeated_includes),
        cmocka_unit_test(test_error_inside_included_file),
        cmocka_unit_test(test_double_list),
        cmocka_unit_test(test_enum),
        cmocka_unit_test(test_bool_and_int),
        cmocka_unit_test(test_override_simple),
        cmocka_unit_test(test_override_strings_verbatim),
        cmocka_unit_test(test_override_list_index),
        cmocka_unit_test(test_override_errors),
        cmocka_unit_test(test_override_path_stages),
        cmocka_unit_test(test_parse_override),
        cmocka_unit_test(test_validator_location),
        cmocka_unit_test(test_optional_section_validated_only_when_given),
        cmocka_unit_test(test_second_document_and_empty),
        cmocka_unit_test(test_missing_top_file),
        cmocka_unit_test(test_hash_stability),
        cmocka_unit_test(test_hash_enum_by_name),
        cmocka_unit_test(test_free_everything),
        cmocka_unit_test(test_print_help),
        cmocka_unit_test(test_edit_distance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
