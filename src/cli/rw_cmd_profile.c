/* railwear profile — reference dimensions of a profile file, and the generators.
 *
 *   railwear profile FILE [--json] [--kind wheel|rail] [--inner-face MM] [--z-down]
 *                         [--mirror-y] [--format text|simpack|miniprof]
 *   railwear profile --generate NAME OUT
 *   railwear profile --generate-all DIR
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "railwear/cliopt.h"
#include "railwear/commands.h"
#include "railwear/error.h"
#include "railwear/profgen.h"
#include "railwear/profile.h"
#include "railwear/refdims.h"

enum { O_JSON = 1, O_KIND, O_INNER_FACE, O_Z_DOWN, O_MIRROR_Y, O_FORMAT, O_GENERATE, O_GENERATE_ALL };

static const rw_cli_option options[] = {
    {"json", 0, 0, O_JSON, NULL, "print the reference dimensions as JSON"},
    {"kind", 0, 1, O_KIND, "K", "wheel or rail when the file does not say (default wheel)"},
    {"inner-face", 0, 1, O_INNER_FACE, "MM",
     "distance from the profile's y = 0 to the inner face, mm\n(default: from the file, else 70)"},
    {"z-down", 0, 0, O_Z_DOWN, NULL,
     "flip z after reading: the file's z points the other way (a text\nfile with z down, e.g. flange +28)"},
    {"mirror-y", 0, 0, O_MIRROR_Y, NULL, "mirror y after reading (a flange at positive y)"},
    {"format", 0, 1, O_FORMAT, "F", "text, simpack or miniprof instead of the extension and content"},
    {"generate", 0, 1, O_GENERATE, "NAME OUT", "write one generated profile (mm text) to OUT"},
    {"generate-all", 0, 1, O_GENERATE_ALL, "DIR", "write every generated profile to DIR/<name>.txt"},
};

/* "  generators: s1002 ...", the help's last line (generators_init). */
static char generators[512];

static const rw_cli_help help = RW_CLI_HELP_OF(
    "usage: railwear profile FILE [--json] [--kind wheel|rail] [--inner-face MM] [--z-down]\n"
    "                        [--mirror-y] [--format text|simpack|miniprof]\n"
    "       railwear profile --generate NAME OUT\n"
    "       railwear profile --generate-all DIR\n"
    "\n"
    "  FILE: plain \"y z\" text in mm (blank, ',' or ';' separated, header lines and\n"
    "  '#' or '!' comments, \"reference point = Y Z\"), SIMPACK .prw/.prr, or MiniProf\n"
    "  .whl/.ban (docs/fielddata.md).\n"
    "  Prints the reference dimensions in mm: Sh, Sd, qR (EN 15313, tape circle\n"
    "  70 mm from the inner face) and Hb, Lbe, Qr (tram, point C 44 mm from the\n"
    "  internal face); n/a (null in JSON) where a definition does not apply.\n"
    "\n",
    options, generators);

static void generators_init(void)
{
    size_t n = (size_t)snprintf(generators, sizeof generators, "  generators:");
    for (size_t i = 0; i < rw_profgen_count() && n < sizeof generators; i++)
        n += (size_t)snprintf(generators + n, sizeof generators - n, " %s", rw_profgen_name(i));
    if (n < sizeof generators)
        snprintf(generators + n, sizeof generators - n, "\n");
}

static int fail(int rc)
{
    fprintf(stderr, "railwear profile: %s\n", rw_error_message());
    return rw_error_exit_status(rc);
}

static int mkdir_one(const char *dir)
{
    char buf[4096];
    size_t n = strlen(dir);
    if (n == 0 || n >= sizeof buf)
        return RW_ERROR(RW_EIO, "bad directory name '%s'", dir);
    memcpy(buf, dir, n + 1);
    for (size_t i = 1; i <= n; i++) {
        if (buf[i] == '/' || buf[i] == '\0') {
            char c = buf[i];
            buf[i] = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST)
                return RW_ERROR(RW_EIO, "%s: cannot create directory: %s", buf, strerror(errno));
            buf[i] = c;
        }
    }
    return 0;
}

static int generate(const char *name, const char *out_path)
{
    rw_profile *p = NULL;
    int rc = rw_profgen_by_name(&p, name);
    if (rc == 0)
        rc = rw_profile_write(p, out_path);
    rw_profile_free(p);
    return rc;
}

static void print_dim(const char *key, double v, const char *what)
{
    if (isfinite(v))
        printf("  %-4s %9.3f mm   %s\n", key, v * 1e3, what);
    else
        printf("  %-4s %9s      %s\n", key, "n/a", what);
}

static void json_num(const char *key, double v, int last)
{
    if (isfinite(v))
        printf("  \"%s\": %.4f%s\n", key, v * 1e3, last ? "" : ",");
    else
        printf("  \"%s\": null%s\n", key, last ? "" : ",");
}

/* What the command line asks for: one of FILE, --generate, --generate-all. */
typedef struct profile_args {
    const char *file, *gen, *gen_out, *gen_all;
    int json;
    rw_profile_read_opts ro;
    rw_profile_kind kind;
    double inner; /* m; NaN: from the file */
} profile_args;

enum { GO_ON = -1 }; /* parse_args: every argument taken */

/* One option with its value v: GO_ON, or the exit status. */
static int take_option(profile_args *a, int id, const char *v, const rw_cli_parser *cl)
{
    switch (id) {
    case RW_CLI_HELP: return 0;
    case O_JSON: a->json = 1; break;
    case O_Z_DOWN: a->ro.flip_z = 1; break;
    case O_MIRROR_Y: a->ro.mirror_y = 1; break;
    case O_FORMAT: {
        static const char *const fmts[] = {"text", "simpack", "miniprof"};
        int k = 0;
        while (k < 3 && strcmp(v, fmts[k]))
            k++;
        if (k == 3) {
            fprintf(stderr, "railwear profile: --format must be text, simpack or miniprof, not '%s'\n", v);
            return 1;
        }
        a->ro.format = RW_PROFILE_FORMAT_TEXT + k;
        break;
    }
    case O_KIND:
        if (!strcmp(v, "wheel"))
            a->kind = RW_PROFILE_WHEEL;
        else if (!strcmp(v, "rail"))
            a->kind = RW_PROFILE_RAIL;
        else {
            fprintf(stderr, "railwear profile: --kind must be wheel or rail, not '%s'\n", v);
            return 1;
        }
        break;
    case O_INNER_FACE: {
        char *end;
        a->inner = strtod(v, &end) * 1e-3;
        if (*end != '\0' || !(a->inner > 0.0) || !isfinite(a->inner)) {
            fprintf(stderr, "railwear profile: --inner-face needs a positive number of mm\n");
            return 1;
        }
        break;
    }
    case O_GENERATE: a->gen = v; break;
    case O_GENERATE_ALL: a->gen_all = v; break;
    case RW_CLI_ARG:
        if (a->file) {
            fprintf(stderr, "railwear profile: more than one FILE given ('%s')\n", v);
            return 1;
        }
        a->file = v;
        break;
    default:
        fprintf(stderr, "railwear profile: unknown or incomplete option '%s'\n", cl->text);
        rw_cli_print_help(stderr, &help);
        return 1;
    }
    return GO_ON;
}

/* The arguments into a: GO_ON, or the exit status. */
static int parse_args(profile_args *a, int argc, char **argv)
{
    rw_cli_parser cl;
    rw_cli_begin(&cl, &help, argc, argv);
    for (int id; (id = rw_cli_next_strict(&cl)) != RW_CLI_END;) {
        const char *v = cl.value;
        if (id == O_GENERATE && v && !(a->gen_out = rw_cli_take(&cl)))
            id = RW_CLI_UNKNOWN; /* NAME without OUT */
        int rc = take_option(a, id, v, &cl);
        if (rc != GO_ON)
            return rc;
    }
    int modes = (a->file != NULL) + (a->gen != NULL) + (a->gen_all != NULL);
    if (modes != 1) {
        rw_cli_print_help(stderr, &help);
        return 1;
    }
    return GO_ON;
}

/* --generate-all DIR: every generator's profile to DIR/<name>.txt. */
static int generate_all(const char *dir)
{
    int rc = mkdir_one(dir);
    if (rc < 0)
        return fail(rc);
    for (size_t i = 0; i < rw_profgen_count(); i++) {
        char path[4096];
        const char *name = rw_profgen_name(i);
        if (snprintf(path, sizeof path, "%s/%s.txt", dir, name) >= (int)sizeof path)
            return fail(RW_ERROR(RW_EIO, "output path too long"));
        rc = generate(name, path);
        if (rc < 0)
            return fail(rc);
        printf("wrote %s\n", path);
    }
    return 0;
}

/* The profile file, read as a wheel when its kind was not given and cannot be told. */
static int load_profile(rw_profile **out, const profile_args *a)
{
    rw_profile_read_opts ro = a->ro;
    ro.kind = a->kind;
    int rc = rw_profile_load_opts(out, a->file, &ro);
    if (rc < 0 && a->kind == RW_PROFILE_AUTO && rw_error_code() == RW_EINPUT &&
        strstr(rw_error_message(), "cannot tell")) {
        rw_error_clear();
        ro.kind = RW_PROFILE_WHEEL;
        rc = rw_profile_load_opts(out, a->file, &ro);
    }
    return rc;
}

static void print_json(const rw_refdims *d)
{
    printf("{\n");
    json_num("Sh", d->Sh, 0);
    json_num("Sd", d->Sd, 0);
    json_num("qR", d->qR, 0);
    json_num("Hb", d->Hb, 0);
    json_num("Lbe", d->Lbe, 0);
    json_num("Qr", d->Qr, 1);
    printf("}\n");
}

/* The profile's extent, its inner face and flange vertex, and the dimensions. */
static void print_text(const rw_profile *p, const rw_refdims *d, int is_wheel, double inner_face)
{
    double a, b;
    rw_profile_y_range(p, &a, &b);
    printf("%s: %s profile, %zu points, y %.3f .. %.3f mm, arc length %.3f mm\n", rw_profile_name(p),
           is_wheel ? "wheel" : "rail", rw_profile_n(p), a * 1e3, b * 1e3, rw_profile_length(p) * 1e3);
    if (is_wheel) {
        printf("inner face at y = %.3f mm", -inner_face * 1e3);
        if (isfinite(d->vertex_y))
            printf("; flange vertex at y = %.3f mm, z = %.3f mm\n", d->vertex_y * 1e3, d->vertex_z * 1e3);
        else
            printf("; no flange vertex\n");
    } else {
        printf("reference dimensions apply to wheel profiles only\n");
    }
    print_dim("Sh", d->Sh, "flange height (EN 15313)");
    print_dim("Sd", d->Sd, "flange thickness (EN 15313)");
    print_dim("qR", d->qR, "flange slope quota (EN 15313)");
    print_dim("Hb", d->Hb, "tram flange height (C -> vertex)");
    print_dim("Lbe", d->Lbe, "tram flange thickness (internal face -> 10 mm above C)");
    print_dim("Qr", d->Qr, "tram flange slope quota");
}

/* FILE: its reference dimensions, printed. */
static int inspect(const profile_args *a)
{
    rw_profile *p = NULL;
    int rc = load_profile(&p, a);
    if (rc < 0)
        return fail(rc);
    rw_refdims d = {NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN};
    int is_wheel = rw_profile_kind_of(p) == RW_PROFILE_WHEEL;
    double f = NAN;
    if (is_wheel) {
        f = isfinite(a->inner) ? a->inner : rw_profile_inner_face(p);
        rc = rw_refdims_compute_at(&d, p, f);
        if (rc < 0) {
            rw_profile_free(p);
            return fail(rc);
        }
    }
    if (a->json)
        print_json(&d);
    else
        print_text(p, &d, is_wheel, f);
    rw_profile_free(p);
    return 0;
}

int rw_cmd_profile(int argc, char **argv)
{
    profile_args a = {.ro = RW_PROFILE_READ_OPTS_INIT, .kind = RW_PROFILE_AUTO, .inner = NAN};
    rw_error_init_gsl();
    generators_init();
    int rc = parse_args(&a, argc, argv);
    if (rc != GO_ON)
        return rc;
    if (a.gen) {
        rc = generate(a.gen, a.gen_out);
        if (rc < 0)
            return fail(rc);
        printf("wrote %s\n", a.gen_out);
        return 0;
    }
    return a.gen_all ? generate_all(a.gen_all) : inspect(&a);
}
