/* railwear — a spool of contact states (spool.h): a bounded block in memory, the
 * rest in an unlinked temporary file, drained in order. */
#include "railwear/spool.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "railwear/error.h"

/* States read back per call of fread while draining. */
#define SPOOL_READ_STATES 1024

struct rw_state_spool {
    rw_contact_state *block; /* the newest states, not yet in the file */
    size_t nblock, cap;
    rw_contact_state *read;  /* drain buffer */
    size_t nread;
    FILE *fp;                /* NULL until the first block is written */
    size_t on_disk;          /* states in the file */
    char dir[4096];
};

int rw_state_spool_new(rw_state_spool **out, size_t block_states, const char *dir)
{
    *out = NULL;
    if (block_states < 1)
        return RW_ERROR(RW_EINTERNAL, "a state spool needs room for at least one state");
    rw_state_spool *sp = calloc(1, sizeof *sp);
    if (!sp)
        return RW_ERROR(RW_ENOMEM, "out of memory for a state spool");
    sp->cap = block_states;
    sp->nread = block_states < SPOOL_READ_STATES ? block_states : SPOOL_READ_STATES;
    sp->block = malloc(sp->cap * sizeof *sp->block);
    sp->read = malloc(sp->nread * sizeof *sp->read);
    if (!dir || !*dir)
        dir = getenv("TMPDIR");
    if (!dir || !*dir)
        dir = "/tmp";
    int n = snprintf(sp->dir, sizeof sp->dir, "%s", dir);
    if (!sp->block || !sp->read || n < 0 || (size_t)n >= sizeof sp->dir) {
        rw_state_spool_free(sp);
        return n >= 0 && (size_t)n >= sizeof sp->dir ? RW_ERROR(RW_EINPUT, "spool directory name too long: %s", dir)
                                                     : RW_ERROR(RW_ENOMEM, "out of memory for a state spool");
    }
    *out = sp;
    return 0;
}

void rw_state_spool_free(rw_state_spool *sp)
{
    if (!sp)
        return;
    if (sp->fp)
        fclose(sp->fp);
    free(sp->block);
    free(sp->read);
    free(sp);
}

/* The file, created and unlinked at once, so that nothing is left behind. */
static int spool_open(rw_state_spool *sp)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/railwear-states-XXXXXX", sp->dir);
    int fd = mkstemp(path);
    if (fd < 0)
        return RW_ERROR(RW_EIO, "cannot create the contact-state spool file in %s: %s (set TMPDIR to a writable "
                        "directory)", sp->dir, strerror(errno));
    unlink(path);
    sp->fp = fdopen(fd, "w+b");
    if (!sp->fp) {
        close(fd);
        return RW_ERROR(RW_EIO, "cannot open the contact-state spool file in %s: %s", sp->dir, strerror(errno));
    }
    return 0;
}

static int spool_write_block(rw_state_spool *sp)
{
    if (!sp->fp)
        RW_CHECK(spool_open(sp));
    if (fwrite(sp->block, sizeof *sp->block, sp->nblock, sp->fp) != sp->nblock)
        return RW_ERROR(RW_EIO, "cannot write the contact-state spool file in %s: %s (set TMPDIR to a directory "
                        "with more space)", sp->dir, strerror(errno));
    sp->on_disk += sp->nblock;
    sp->nblock = 0;
    return 0;
}

int rw_state_spool_push(void *ctx, const rw_contact_state *st)
{
    rw_state_spool *sp = ctx;
    if (sp->nblock == sp->cap)
        RW_CHECK(spool_write_block(sp));
    sp->block[sp->nblock++] = *st;
    return 0;
}

rw_contact_sink rw_state_spool_sink(rw_state_spool *sp)
{
    rw_contact_sink s = {rw_state_spool_push, sp};
    return s;
}

static int spool_rewind(rw_state_spool *sp)
{
    if (fflush(sp->fp) != 0 || fseek(sp->fp, 0, SEEK_SET) != 0)
        return RW_ERROR(RW_EIO, "cannot rewind the contact-state spool file in %s: %s", sp->dir, strerror(errno));
    return 0;
}

int rw_state_spool_drain(rw_state_spool *sp, const rw_contact_sink *to)
{
    int rc = 0;
    if (sp->on_disk > 0) {
        RW_CHECK(spool_rewind(sp));
        size_t left = sp->on_disk;
        while (left > 0 && rc == 0) {
            size_t want = left < sp->nread ? left : sp->nread;
            if (fread(sp->read, sizeof *sp->read, want, sp->fp) != want)
                return RW_ERROR(RW_EIO, "cannot read back the contact-state spool file in %s: %s", sp->dir,
                                feof(sp->fp) ? "file shorter than written" : strerror(errno));
            for (size_t i = 0; i < want && rc == 0; i++)
                rc = to->push(to->ctx, &sp->read[i]);
            left -= want;
        }
    }
    for (size_t i = 0; i < sp->nblock && rc == 0; i++)
        rc = to->push(to->ctx, &sp->block[i]);
    RW_CHECK(rc);
    sp->nblock = 0;
    if (sp->on_disk > 0) {
        RW_CHECK(spool_rewind(sp));
        if (ftruncate(fileno(sp->fp), 0) != 0)
            return RW_ERROR(RW_EIO, "cannot truncate the contact-state spool file in %s: %s", sp->dir,
                            strerror(errno));
        sp->on_disk = 0;
    }
    return 0;
}

size_t rw_state_spool_count(const rw_state_spool *sp)
{
    return sp->on_disk + sp->nblock;
}

size_t rw_state_spool_on_disk(const rw_state_spool *sp)
{
    return sp->on_disk;
}
