/* railwear — files and output directories.
 *
 * Every output is written through rw_atomic_file: a temporary name in the same
 * directory, fsync, then rename on commit (remove on abort), so an interrupted run
 * never leaves a half-written file.  Committed files are added to the run's
 * registry, and rw_run_manifest_write lists them in run.json. */
#ifndef RAILWEAR_FSUTIL_H
#define RAILWEAR_FSUTIL_H

#include <stddef.h>
#include <stdio.h>

/* mkdir -p (mode 0777 & umask).  Existing directories are fine; RW_EIO otherwise. */
int rw_mkdir_p(const char *path);

/* Non-zero when `path` exists (any type). */
int rw_path_exists(const char *path);

/* Join "dir" and "name" into out (RW_EINPUT when it does not fit). */
int rw_path_join(char *out, size_t out_size, const char *dir, const char *name);

/* Base name of a path without its directory and extension ("config/a.yaml" -> "a"). */
void rw_path_stem(char *out, size_t out_size, const char *path);

typedef struct rw_atomic_file {
    FILE *fp;           /* write here */
    char path[4096];    /* final name */
    char tmp[4096];     /* temporary name in the same directory */
} rw_atomic_file;

/* Open `path` for writing under a temporary name ("w" or "wb" mode).  Creates no
 * directories. */
int rw_atomic_open(rw_atomic_file *out, const char *path);
/* Flush, fsync, close and rename onto the final name; registers the file in the
 * manifest registry.  On failure the temporary is removed. */
int rw_atomic_commit(rw_atomic_file *f);
/* Close and remove the temporary; the final name is untouched.  Safe to call
 * after commit or on a zeroed struct (no-op). */
void rw_atomic_abort(rw_atomic_file *f);
/* The end of a file written through f: commit it when rc, the status of writing
 * it, is >= 0, else abort it and return rc. */
int rw_atomic_finish(rw_atomic_file *f, int rc);

/* Write a whole buffer atomically. */
int rw_atomic_write(const char *path, const void *data, size_t n);

/* Read fp to its end into a malloc'd, NUL-terminated buffer (*len bytes before
 * the NUL).  Stops once more than `limit` bytes are read (0: no limit); the
 * caller compares *len with it.  NULL when out of memory; check ferror(fp). */
char *rw_read_stream(FILE *fp, size_t limit, size_t *len);
/* Read the file `path` whole into *out (malloc'd, NUL-terminated, *len bytes before
 * the NUL).  RW_EINPUT "cannot open 'path': ..." when it is missing, RW_EIO when it
 * cannot be read, RW_ENOMEM. */
int rw_read_file(const char *path, char **out, size_t *len);

/* Registry of files written during this run (thread-safe). */
int rw_registry_add(const char *path);
size_t rw_registry_count(void);
const char *rw_registry_get(size_t i);
void rw_registry_clear(void);

/* Manifest of one run. */
typedef struct rw_run_info {
    const char *version;          /* railwear version */
    const char *config_path;      /* configuration file */
    unsigned long long config_hash; /* rw_cfg_hash of the resolved configuration */
    double start_time, end_time;  /* wall-clock seconds since the epoch (rw_wall_time) */
    const char *status;           /* "ok", "interrupted", "failed", ... */
} rw_run_info;

/* Wall-clock time in seconds since the epoch (sub-second resolution). */
double rw_wall_time(void);
/* ISO-8601 UTC "2026-12-13T05:45:05Z" into out (at least 32 bytes). */
void rw_iso8601(char *out, size_t out_size, double t);

/* Write dir/run.json atomically: version, config, hash, start/end (ISO-8601), wall
 * time, status and every file in the registry (paths relative to dir when below it). */
int rw_run_manifest_write(const char *dir, const rw_run_info *info);

#endif
