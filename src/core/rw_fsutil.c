/* railwear — directories, atomic files and the run manifest (see include/railwear/fsutil.h). */
#include "railwear/fsutil.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include "railwear/error.h"
#include "railwear/json.h"
#include "railwear/vec.h"

int rw_path_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

int rw_mkdir_p(const char *path)
{
    char buf[4096];
    size_t n = strlen(path);
    if (n == 0)
        return 0;
    if (n >= sizeof buf)
        return RW_ERROR(RW_EIO, "directory path too long: '%.80s...'", path);
    memcpy(buf, path, n + 1);
    for (size_t i = 1; i <= n; i++) {
        if (buf[i] != '/' && buf[i] != '\0')
            continue;
        char c = buf[i];
        buf[i] = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
            int e = errno;
            return RW_ERROR(RW_EIO, "cannot create directory '%s': %s", buf, strerror(e));
        }
        buf[i] = c;
    }
    struct stat st;
    if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode))
        return RW_ERROR(RW_EIO, "cannot create directory '%s': a file of that name is in the way", path);
    return 0;
}

int rw_path_join(char *out, size_t out_size, const char *dir, const char *name)
{
    int r;
    if (!dir || !dir[0] || name[0] == '/')
        r = snprintf(out, out_size, "%s", name);
    else if (dir[strlen(dir) - 1] == '/')
        r = snprintf(out, out_size, "%s%s", dir, name);
    else
        r = snprintf(out, out_size, "%s/%s", dir, name);
    if (r < 0 || (size_t)r >= out_size)
        return RW_ERROR(RW_EINPUT, "path too long: '%s/%s'", dir ? dir : "", name);
    return 0;
}

void rw_path_stem(char *out, size_t out_size, const char *path)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    const char *dot = strrchr(base, '.');
    size_t n = dot && dot != base ? (size_t)(dot - base) : strlen(base);
    if (n >= out_size)
        n = out_size - 1;
    memcpy(out, base, n);
    out[n] = '\0';
}

/* ------------------------------------------------------------- registry */

static pthread_mutex_t rw_reg_lock = PTHREAD_MUTEX_INITIALIZER;
static char **rw_reg;
static size_t rw_reg_n, rw_reg_cap;

int rw_registry_add(const char *path)
{
    int rc = 0;
    pthread_mutex_lock(&rw_reg_lock);
    for (size_t i = 0; i < rw_reg_n; i++)
        if (strcmp(rw_reg[i], path) == 0)
            goto done; /* rewritten: listed once */
    if ((rc = RW_VEC_RESERVE(rw_reg, rw_reg_cap, rw_reg_n + 1, 64)) < 0)
        goto done;
    rw_reg[rw_reg_n] = strdup(path);
    if (!rw_reg[rw_reg_n])
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
    else
        rw_reg_n++;
done:
    pthread_mutex_unlock(&rw_reg_lock);
    return rc;
}

size_t rw_registry_count(void)
{
    pthread_mutex_lock(&rw_reg_lock);
    size_t n = rw_reg_n;
    pthread_mutex_unlock(&rw_reg_lock);
    return n;
}

const char *rw_registry_get(size_t i)
{
    pthread_mutex_lock(&rw_reg_lock);
    const char *p = i < rw_reg_n ? rw_reg[i] : NULL;
    pthread_mutex_unlock(&rw_reg_lock);
    return p;
}

void rw_registry_clear(void)
{
    pthread_mutex_lock(&rw_reg_lock);
    for (size_t i = 0; i < rw_reg_n; i++)
        free(rw_reg[i]);
    free(rw_reg);
    rw_reg = NULL;
    rw_reg_n = rw_reg_cap = 0;
    pthread_mutex_unlock(&rw_reg_lock);
}

/* --------------------------------------------------------- atomic files */

int rw_atomic_open(rw_atomic_file *out, const char *path)
{
    memset(out, 0, sizeof *out);
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    int dirlen = slash ? (int)(slash - path + 1) : 0;
    int r1 = snprintf(out->path, sizeof out->path, "%s", path);
    int r2 = snprintf(out->tmp, sizeof out->tmp, "%.*s.%s.tmp.XXXXXX", dirlen, path, base);
    if (!*base || r1 < 0 || (size_t)r1 >= sizeof out->path || r2 < 0 || (size_t)r2 >= sizeof out->tmp) {
        memset(out, 0, sizeof *out);
        return RW_ERROR(RW_EIO, "cannot write '%s': bad or overlong file name", path);
    }
    int fd = mkstemp(out->tmp);
    if (fd < 0) {
        int e = errno;
        memset(out, 0, sizeof *out);
        return RW_ERROR(RW_EIO, "cannot create a file next to '%s': %s", path, strerror(e));
    }
    /* mkstemp makes 0600; outputs are ordinary files (0666 & umask). */
    mode_t um = umask(0);
    umask(um);
    fchmod(fd, 0666 & ~um);
    out->fp = fdopen(fd, "wb");
    if (!out->fp) {
        int e = errno;
        close(fd);
        unlink(out->tmp);
        memset(out, 0, sizeof *out);
        return RW_ERROR(RW_EIO, "cannot open '%s': %s", path, strerror(e));
    }
    return 0;
}

int rw_atomic_commit(rw_atomic_file *f)
{
    if (!f->fp)
        return RW_ERROR(RW_EINTERNAL, "atomic file '%s' is not open", f->path);
    int bad = fflush(f->fp) != 0 || ferror(f->fp);
    int e = errno;
    if (!bad && fsync(fileno(f->fp)) != 0) {
        bad = 1;
        e = errno;
    }
    if (fclose(f->fp) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    f->fp = NULL;
    if (!bad && rename(f->tmp, f->path) != 0) {
        bad = 1;
        e = errno;
    }
    if (bad) {
        unlink(f->tmp);
        f->tmp[0] = '\0';
        return RW_ERROR(RW_EIO, "cannot write '%s': %s", f->path, strerror(e));
    }
    f->tmp[0] = '\0';
    /* Make the rename durable too (best effort). */
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", f->path);
    char *slash = strrchr(dir, '/');
    if (slash)
        *slash = '\0';
    else
        snprintf(dir, sizeof dir, ".");
    int dfd = open(dir, O_RDONLY | O_DIRECTORY);
    if (dfd >= 0) {
        fsync(dfd);
        close(dfd);
    }
    return rw_registry_add(f->path);
}

void rw_atomic_abort(rw_atomic_file *f)
{
    if (!f)
        return;
    if (f->fp) {
        fclose(f->fp);
        f->fp = NULL;
    }
    if (f->tmp[0]) {
        unlink(f->tmp);
        f->tmp[0] = '\0';
    }
}

int rw_atomic_finish(rw_atomic_file *f, int rc)
{
    if (rc < 0) {
        rw_atomic_abort(f);
        return rc;
    }
    return rw_atomic_commit(f);
}

int rw_atomic_write(const char *path, const void *data, size_t n)
{
    rw_atomic_file f;
    RW_CHECK(rw_atomic_open(&f, path));
    if (n && fwrite(data, 1, n, f.fp) != n) {
        int e = errno;
        rw_atomic_abort(&f);
        return RW_ERROR(RW_EIO, "cannot write '%s': %s", path, strerror(e));
    }
    return rw_atomic_commit(&f);
}

/* -------------------------------------------------------------- manifest */

double rw_wall_time(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void rw_iso8601(char *out, size_t out_size, double t)
{
    time_t s = (time_t)t;
    struct tm tm;
    gmtime_r(&s, &tm);
    strftime(out, out_size, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

int rw_run_manifest_write(const char *dir, const rw_run_info *info)
{
    char path[4096];
    RW_CHECK(rw_path_join(path, sizeof path, dir, "run.json"));
    rw_atomic_file f;
    RW_CHECK(rw_atomic_open(&f, path));
    char start[40], end[40], hash[24];
    rw_iso8601(start, sizeof start, info->start_time);
    rw_iso8601(end, sizeof end, info->end_time);
    snprintf(hash, sizeof hash, "%016llx", info->config_hash);
    rw_json j;
    rw_json_init(&j, f.fp, 2);
    rw_json_begin_object(&j);
    rw_json_kv_string(&j, "program", "railwear");
    rw_json_kv_string(&j, "version", info->version);
    rw_json_kv_string(&j, "config", info->config_path);
    rw_json_kv_string(&j, "config_hash", hash);
    rw_json_kv_string(&j, "status", info->status ? info->status : "ok");
    rw_json_kv_string(&j, "start_time", start);
    rw_json_kv_string(&j, "end_time", end);
    rw_json_kv_number(&j, "wall_time_s", info->end_time - info->start_time);
    rw_json_key(&j, "files");
    rw_json_begin_array(&j);
    size_t dl = strlen(dir);
    while (dl > 1 && dir[dl - 1] == '/')
        dl--;
    size_t n = rw_registry_count();
    for (size_t i = 0; i < n; i++) {
        const char *p = rw_registry_get(i);
        if (strcmp(p, path) == 0)
            continue; /* run.json does not list itself */
        if (strncmp(p, dir, dl) == 0 && p[dl] == '/')
            p += dl + 1;
        rw_json_string(&j, p);
    }
    rw_json_end_array(&j);
    rw_json_end_object(&j);
    return rw_atomic_finish(&f, rw_json_finish(&j));
}

char *rw_read_stream(FILE *fp, size_t limit, size_t *len)
{
    size_t cap = 0, n = 0;
    char *buf = NULL;
    while (1) {
        if (RW_VEC_RESERVE(buf, cap, n + 1024, 1 << 14) < 0) {
            free(buf);
            return NULL;
        }
        size_t got = fread(buf + n, 1, cap - n - 1, fp);
        n += got;
        if (got == 0 || (limit && n > limit))
            break;
    }
    buf[n] = '\0';
    *len = n;
    return buf;
}

int rw_read_file(const char *path, char **out, size_t *len)
{
    *out = NULL;
    *len = 0;
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        int e = errno;
        return RW_ERROR(e == ENOENT ? RW_EINPUT : e == ENOMEM ? RW_ENOMEM : RW_EIO, "cannot open '%s': %s", path,
                        strerror(e));
    }
    char *buf = rw_read_stream(fp, 0, len);
    int rc = 0;
    if (!buf)
        rc = RW_ERROR(RW_ENOMEM, "out of memory reading '%s'", path);
    else if (ferror(fp))
        rc = RW_ERROR(RW_EIO, "cannot read '%s': %s", path, strerror(errno));
    fclose(fp);
    if (rc < 0) {
        free(buf);
        *len = 0;
        return rc;
    }
    *out = buf;
    return 0;
}
