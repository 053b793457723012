/* railwear — declarative configuration schema and the libyaml loader.
 *
 * A schema is a table of keys; each key says its YAML name, type, unit, the
 * factor to SI, bounds, default, where in the target struct the value goes, and
 * a help line.  Modules own the schema of their own parameter struct (e.g.
 * rw_vehicle_schema in src/dyn/rw_vehicle.c) and nest them with RW_CFG_SECTION
 * and RW_CFG_LIST.  The loader walks the table, converts to SI, checks bounds,
 * and reports errors as  file:line:column: key.path: message  (RW_EINPUT).
 *
 * A SECTION or LIST item written as a string instead of a mapping is an
 * include: the string is a path relative to the including file, loaded with the
 * same sub-schema (cycles and missing files are errors). */
#ifndef RAILWEAR_CONFIG_H
#define RAILWEAR_CONFIG_H

#include <stddef.h>
#include <stdio.h>

typedef enum {
    RW_CFG_DOUBLE,       /* double; YAML number times `scale` -> SI */
    RW_CFG_INT,          /* int */
    RW_CFG_BOOL,         /* int 0/1; true/false/yes/no/on/off */
    RW_CFG_STRING,       /* char * (owned, freed by rw_cfg_free) */
    RW_CFG_PATH,         /* char *, resolved relative to the file that sets it */
    RW_CFG_ENUM,         /* int index into enum_names */
    RW_CFG_DOUBLE_LIST,  /* double *values at offset, size_t count at count_offset; each times scale */
    RW_CFG_SECTION,      /* nested struct at offset, keys from `sub` */
    RW_CFG_LIST          /* sequence of mappings: void *items at offset (array of sub->size bytes
                            each), size_t count at count_offset */
} rw_cfg_type;

enum {
    RW_CFG_REQUIRED = 1u << 0, /* must be given (def is ignored) */
    RW_CFG_OPTIONAL = 1u << 1, /* may be absent; no default applied (SECTION: zero-filled,
                                  then its own defaults) */
    RW_CFG_NOHASH = 1u << 2,   /* cannot change a result (checks, reporting): left out of
                                  rw_cfg_hash, so --resume and the run cache accept a change */
    RW_CFG_HASH_NAME = 1u << 3 /* ENUM: rw_cfg_hash takes its name, not its index (a key that
                                  was a string keeps its hash, and runs made before resume) */
};

struct rw_cfg_schema;

typedef struct rw_cfg_key {
    const char *name;          /* YAML key at this level */
    rw_cfg_type type;
    const char *unit;          /* unit the YAML value is written in ("mm", "km/h", "MN/m"), or NULL */
    double scale;              /* SI value = YAML value * scale (0 means 1) */
    double min, max;           /* allowed range in YAML units (both 0: unbounded) */
    const char *def;           /* default as YAML text, or NULL */
    unsigned flags;            /* RW_CFG_REQUIRED, ... */
    size_t offset;             /* offsetof(target struct, field) */
    size_t count_offset;       /* LIST / DOUBLE_LIST: offsetof the size_t count */
    const char *const *enum_names;   /* ENUM: NULL-terminated names */
    const struct rw_cfg_schema *sub; /* SECTION / LIST: schema of the nested struct */
    const char *help;          /* one line for --help-config and docs/config.md */
} rw_cfg_key;

typedef struct rw_cfg_schema {
    const char *name;          /* e.g. "vehicle" (used in docs) */
    size_t size;               /* sizeof the target struct */
    const rw_cfg_key *keys;
    size_t nkeys;
    /* Optional cross-field check after loading (e.g. min < max); returns 0 or
     * RW_ERROR(RW_EINPUT, ...). `where` is "file:line:column: key.path". */
    int (*validate)(void *obj, const char *where);
} rw_cfg_schema;

#define RW_CFG_NKEYS(arr) (sizeof(arr) / sizeof((arr)[0]))

/* A schema: its name, the struct it fills, its key table and its cross-field check
 * (or NULL). */
#define RW_CFG_SCHEMA(name_, type_, keys_, validate_)                                           \
    {.name = name_, .size = sizeof(type_), .keys = keys_, .nkeys = RW_CFG_NKEYS(keys_), .validate = validate_}

/* One --set override: "key.path=value" (value parsed as YAML scalar or flow). */
typedef struct rw_cfg_override {
    const char *path;   /* "vehicle.wheel_radius" or "line.sections[2].radius" */
    const char *value;  /* text after '=' */
} rw_cfg_override;

/* Parse "a.b=c" into an override (pointers into a copy kept in `storage`). */
int rw_cfg_parse_override(const char *text, rw_cfg_override *out, char *storage, size_t storage_size);

/* Load `path` into `out` (which must be sizeof schema->size, zero-filled or not):
 * defaults first, then the file, then the overrides in order; then validators.
 * On error, everything allocated in `out` is freed and `out` is zero-filled. */
int rw_cfg_load(const rw_cfg_schema *schema, const char *path, const rw_cfg_override *overrides,
                size_t noverrides, void *out);

/* Load from a string (for tests); `name` stands for the file name in messages
 * and `base_dir` resolves relative paths and includes. */
int rw_cfg_load_string(const rw_cfg_schema *schema, const char *text, const char *name,
                       const char *base_dir, const rw_cfg_override *overrides,
                       size_t noverrides, void *out);

/* Apply the defaults of a schema to `out` (zero-fills first). */
int rw_cfg_defaults(const rw_cfg_schema *schema, void *out);

/* Free everything the loader allocated inside `obj` (not obj itself). NULL ok. */
/* Optimal string alignment distance (Damerau-Levenshtein with adjacent swaps),
 * case-insensitive, for the "did you mean" of keys, enum values and command names;
 * (size_t)-1 for words of 64 characters or more. */
size_t rw_cfg_edit_distance(const char *a, const char *b);

void rw_cfg_free(const rw_cfg_schema *schema, void *obj);

/* Index of `name` in the NULL-terminated `names` of an ENUM key, -1 when absent. */
int rw_cfg_enum_index(const char *const *names, const char *name);

/* Print the schema as text (--help-config) or Markdown (docs/config.md). */
void rw_cfg_print_help(FILE *out, const rw_cfg_schema *schema, int markdown);

/* FNV-1a 64-bit hash of the fully resolved configuration (for run.json), keys
 * flagged RW_CFG_NOHASH left out. */
unsigned long long rw_cfg_hash(const rw_cfg_schema *schema, const void *obj);

#endif
