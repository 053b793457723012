/* railwear — the checkpoint of a campaign: checkpoint/state.txt after every complete
 * step, read back by --resume.
 *
 * A text file, every field written by name or in a fixed order with %.17g, so that it
 * does not depend on the build's struct layout.  The format version changes whenever
 * the fields change; a checkpoint of another version is refused with its version and
 * the one this build reads. */
#include "rw_checkpoint.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/log.h"
#include "railwear/profile.h"
#include "railwear/version.h"
#include "rw_campaign_io.h"

#define CHECKPOINT_MAGIC "railwear-checkpoint"
#define CHECKPOINT_FORMAT 2

/* The indices of a step, field by field. */
static void write_indices(FILE *fp, const rw_step_indices *x)
{
    fprintf(fp, "indices %.17g %.17g %.17g %.17g %.17g %zu %d\n", x->mileage, x->v_crit, x->v_crit_lin,
            x->f_crit_lin, x->sperling_lat, x->nampl, x->nwheels);
    for (size_t i = 0; i < x->nampl && i < RW_INDICES_MAX_AMPL; i++)
        fprintf(fp, "%.17g %.17g\n", x->ampl[i], x->conicity[i]);
    for (int w = 0; w < x->nwheels && w < RW_INDICES_MAX_WHEELS; w++) {
        const rw_wheel_indices *q = &x->wheel[w];
        fprintf(fp, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %zu\n", q->yq_max, q->nadal_ratio_max,
                q->nadal_limit, q->delta_at_max, q->s_at_max, q->wear_number_mean, q->wear_number_max,
                q->distance, q->samples);
    }
}

static int read_indices(FILE *fp, rw_step_indices *x, const char *path, size_t step)
{
    rw_step_indices_init(x);
    if (fscanf(fp, " indices %lg %lg %lg %lg %lg %zu %d", &x->mileage, &x->v_crit, &x->v_crit_lin, &x->f_crit_lin,
               &x->sperling_lat, &x->nampl, &x->nwheels) != 7 ||
        x->nampl > RW_INDICES_MAX_AMPL || x->nwheels < 0 || x->nwheels > RW_INDICES_MAX_WHEELS)
        return RW_ERROR(RW_EINPUT, "%s: damaged checkpoint (indices of step %zu)", path, step);
    for (size_t i = 0; i < x->nampl; i++)
        if (fscanf(fp, "%lg %lg", &x->ampl[i], &x->conicity[i]) != 2)
            return RW_ERROR(RW_EINPUT, "%s: damaged checkpoint (conicity of step %zu)", path, step);
    for (int w = 0; w < x->nwheels; w++) {
        rw_wheel_indices *q = &x->wheel[w];
        if (fscanf(fp, "%lg %lg %lg %lg %lg %lg %lg %lg %zu", &q->yq_max, &q->nadal_ratio_max, &q->nadal_limit,
                   &q->delta_at_max, &q->s_at_max, &q->wear_number_mean, &q->wear_number_max, &q->distance,
                   &q->samples) != 9)
            return RW_ERROR(RW_EINPUT, "%s: damaged checkpoint (wheel indices of step %zu)", path, step);
    }
    return 0;
}

static void write_doubles(FILE *fp, const char *name, const double *v, size_t n)
{
    fprintf(fp, "%s %zu\n", name, n);
    for (size_t i = 0; i < n; i++)
        fprintf(fp, "%.17g\n", v[i]);
}

static int read_doubles(FILE *fp, const char *name, double *v, size_t n, const char *path)
{
    char tag[64];
    size_t m;
    if (fscanf(fp, "%63s %zu", tag, &m) != 2 || strcmp(tag, name) != 0 || m != n)
        return RW_ERROR(RW_EINPUT, "%s: checkpoint does not match this case (section '%s')", path, name);
    for (size_t i = 0; i < n; i++)
        if (fscanf(fp, "%lg", &v[i]) != 1)
            return RW_ERROR(RW_EINPUT, "%s: truncated checkpoint in section '%s'", path, name);
    return 0;
}

/* Knots of a profile, exactly (%.17g, metres); read back as rw_campaign.c rebuilds every
 * profile it keeps (an interpolating spline through them). */
static void write_profile_exact(FILE *o, const char *tag, const rw_profile *p)
{
    size_t n = rw_profile_n(p);
    const double *y = rw_profile_y(p), *z = rw_profile_z(p);
    double inner = rw_profile_kind_of(p) == RW_PROFILE_WHEEL ? rw_profile_inner_face(p) : 0.0;
    fprintf(o, "profile %s %d %.17g %zu\n", tag, (int)rw_profile_kind_of(p), inner, n);
    for (size_t i = 0; i < n; i++)
        fprintf(o, "%.17g %.17g\n", y[i], z[i]);
}

static int read_profile_exact(FILE *fp, const char *tag, rw_profile **slot, const char *path)
{
    char t[64];
    int kind;
    double inner;
    size_t n;
    if (fscanf(fp, " profile %63s %d %lg %zu", t, &kind, &inner, &n) != 4 || strcmp(t, tag) != 0 || n < 2 ||
        n > 10000000)
        return RW_ERROR(RW_EINPUT, "%s: damaged checkpoint (profile %s)", path, tag);
    double *y = malloc(n * sizeof(double)), *z = malloc(n * sizeof(double));
    int rc = 0;
    if (!y || !z) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    for (size_t i = 0; i < n; i++)
        if (fscanf(fp, "%lg %lg", &y[i], &z[i]) != 2) {
            rc = RW_ERROR(RW_EINPUT, "%s: truncated checkpoint (profile %s)", path, tag);
            goto cleanup;
        }
    rw_profile *p = NULL;
    RW_TRY(rw_profile_new_from_points(&p, y, z, n, (rw_profile_kind)kind, 0.0));
    if (kind == RW_PROFILE_WHEEL)
        rw_profile_set_inner_face(p, inner);
    rw_profile_set_name(p, rw_profile_name(*slot));
    rw_profile_free(*slot);
    *slot = p;
cleanup:
    free(y);
    free(z);
    return rc;
}

int rw_checkpoint_save(rw_campaign *cp, int next_rail, int next_wheel)
{
    char nm[32];
    rw_atomic_file f;
    RW_CHECK(rw_campaign_io_open(&f, cp, "checkpoint/state.txt"));
    FILE *o = f.fp;
    fprintf(o, "%s %d\nwritten_by railwear %s\n", CHECKPOINT_MAGIC, CHECKPOINT_FORMAT, RW_VERSION);
    fprintf(o, "hash %llu\n", rw_cfg_hash(&rw_case_schema, cp->c));
    fprintf(o, "next %d %d\n", next_rail, next_wheel);
    fprintf(o, "mileage %.17g\npasses %.17g\nvirtual_weight %.17g\n", cp->mileage_km, cp->rail_passes,
            cp->rail_virtual_weight);
    fprintf(o, "steps %zu %d\n", cp->nsteps, cp->nwheels);
    for (size_t k = 0; k < cp->nsteps; k++) {
        const rw_step_record *r = &cp->steps[k];
        fprintf(o, "%d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", r->rail_step, r->wheel_step, r->km_step,
                r->mileage_km, r->rail_passes_before, r->max_wear_mm, r->dyn_wall_s, r->dyn_sim_s,
                r->ambient_temperature);
        write_indices(o, &r->indices);
        for (int w = 0; w < r->nwheels; w++) {
            const rw_wheel_record *wr = &r->wheels[w];
            const rw_refdims *d = &wr->dims;
            fprintf(o, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %d %.17g %d\n", d->Sh, d->Sd,
                    d->qR, d->Hb, d->Lbe, d->Qr, d->vertex_y, d->vertex_z, wr->max_wear_mm, wr->max_wear_s,
                    wr->wear_zone, wr->max_crack_mm, wr->crack_zone);
        }
    }
    fprintf(o, "rail %d\n", cp->nrail);
    for (int k = 0; k < cp->nrail; k++)
        fprintf(o, "%d %.17g %.17g %.17g\n", cp->rail_records[k].rail_step, cp->rail_records[k].passes,
                cp->rail_records[k].passes_total, cp->rail_records[k].max_wear_mm);
    size_t nw = (size_t)cp->nwheels * cp->wgrid.n;
    write_doubles(o, "wheel_crack", cp->wheel_crack, nw);
    write_doubles(o, "wheel_wear", cp->wheel_wear_cum, nw);
    write_doubles(o, "rail_virtual", cp->rail_virtual, 2 * cp->rgrid.n);
    write_doubles(o, "rail_wear", cp->rail_wear_cum, 2 * cp->rgrid.n);
    for (int w = 0; w < cp->nwheels; w++) {
        rw_vehicle_wheel_name(nm, sizeof nm, w);
        write_profile_exact(o, nm, cp->wheel[w]);
    }
    write_profile_exact(o, "rail_left", cp->rail[0]);
    write_profile_exact(o, "rail_right", cp->rail[1]);
    fprintf(o, "end\n");
    return rw_campaign_io_commit(&f);
}

int rw_checkpoint_load(rw_campaign *cp, int *next_rail, int *next_wheel)
{
    char path[RW_CAMPAIGN_PATH], line[256];
    RW_CHECK(rw_campaign_io_path(path, cp, "checkpoint/state.txt"));
    FILE *fp = fopen(path, "r");
    if (!fp) {
        if (errno == ENOENT) {
            rw_log_info("--resume: no checkpoint in %s, starting from the beginning", cp->out_dir);
            *next_rail = *next_wheel = 0;
            return 0;
        }
        return RW_ERROR(RW_EIO, "%s: %s", path, strerror(errno));
    }
    int rc = 0;
    unsigned long long hash = 0;
    size_t nsteps = 0;
    int nwheels = 0;
    int format = 0;
    char writer[64] = "";
    if (!fgets(line, sizeof line, fp) || strncmp(line, CHECKPOINT_MAGIC " ", strlen(CHECKPOINT_MAGIC) + 1) != 0 ||
        sscanf(line + strlen(CHECKPOINT_MAGIC), "%d", &format) != 1) {
        rc = RW_ERROR(RW_EINPUT, "%s: not a railwear checkpoint", path);
        goto cleanup;
    }
    if (format != CHECKPOINT_FORMAT) {
        rc = RW_ERROR(RW_EINPUT, "%s: checkpoint format %d (an older or newer railwear); this railwear %s reads "
                      "format %d: remove %s/checkpoint or run without --resume", path, format, RW_VERSION,
                      CHECKPOINT_FORMAT, cp->out_dir);
        goto cleanup;
    }
    if (fscanf(fp, " written_by railwear %63s", writer) != 1) {
        rc = RW_ERROR(RW_EINPUT, "%s: damaged checkpoint header", path);
        goto cleanup;
    }
    if (fscanf(fp, " hash %llu next %d %d mileage %lg passes %lg virtual_weight %lg steps %zu %d", &hash,
               next_rail, next_wheel, &cp->mileage_km, &cp->rail_passes, &cp->rail_virtual_weight, &nsteps,
               &nwheels) != 8) {
        rc = RW_ERROR(RW_EINPUT, "%s: damaged checkpoint header", path);
        goto cleanup;
    }
    if (hash != rw_cfg_hash(&rw_case_schema, cp->c)) {
        rc = RW_ERROR(RW_EINPUT, "%s: the checkpoint was written for a different configuration; "
                      "remove %s/checkpoint or run without --resume", path, cp->out_dir);
        goto cleanup;
    }
    size_t maxsteps = (size_t)cp->c->campaign.rail_steps * (size_t)cp->c->campaign.wheel_steps;
    if (nwheels != cp->nwheels || nsteps > maxsteps) {
        rc = RW_ERROR(RW_EINPUT, "%s: checkpoint does not match this vehicle", path);
        goto cleanup;
    }
    for (size_t k = 0; k < nsteps; k++) {
        rw_step_record *r = &cp->steps[k];
        if (fscanf(fp, "%d %d %lg %lg %lg %lg %lg %lg %lg", &r->rail_step, &r->wheel_step, &r->km_step,
                   &r->mileage_km, &r->rail_passes_before, &r->max_wear_mm, &r->dyn_wall_s, &r->dyn_sim_s,
                   &r->ambient_temperature) != 9) {
            rc = RW_ERROR(RW_EINPUT, "%s: damaged step record %zu", path, k + 1);
            goto cleanup;
        }
        r->nwheels = nwheels;
        r->wheels = calloc((size_t)nwheels, sizeof *r->wheels);
        if (!r->wheels) {
            rc = RW_ERROR(RW_ENOMEM, "out of memory");
            goto cleanup;
        }
        cp->nsteps = k + 1;
        RW_TRY(read_indices(fp, &r->indices, path, k + 1));
        for (int w = 0; w < nwheels; w++) {
            rw_wheel_record *wr = &r->wheels[w];
            rw_refdims *d = &wr->dims;
            if (fscanf(fp, "%lg %lg %lg %lg %lg %lg %lg %lg %lg %lg %d %lg %d", &d->Sh, &d->Sd, &d->qR, &d->Hb,
                       &d->Lbe, &d->Qr, &d->vertex_y, &d->vertex_z, &wr->max_wear_mm, &wr->max_wear_s,
                       &wr->wear_zone, &wr->max_crack_mm, &wr->crack_zone) != 13) {
                rc = RW_ERROR(RW_EINPUT, "%s: damaged wheel record in step %zu", path, k + 1);
                goto cleanup;
            }
        }
    }
    if (fscanf(fp, " rail %d", &cp->nrail) != 1 || cp->nrail < 0 || cp->nrail > cp->c->campaign.rail_steps) {
        rc = RW_ERROR(RW_EINPUT, "%s: damaged rail records", path);
        goto cleanup;
    }
    for (int k = 0; k < cp->nrail; k++) {
        rw_rail_record *rr = &cp->rail_records[k];
        if (fscanf(fp, "%d %lg %lg %lg", &rr->rail_step, &rr->passes, &rr->passes_total, &rr->max_wear_mm) != 4) {
            rc = RW_ERROR(RW_EINPUT, "%s: damaged rail record", path);
            goto cleanup;
        }
    }
    size_t nw = (size_t)cp->nwheels * cp->wgrid.n;
    RW_TRY(read_doubles(fp, "wheel_crack", cp->wheel_crack, nw, path));
    RW_TRY(read_doubles(fp, "wheel_wear", cp->wheel_wear_cum, nw, path));
    RW_TRY(read_doubles(fp, "rail_virtual", cp->rail_virtual, 2 * cp->rgrid.n, path));
    RW_TRY(read_doubles(fp, "rail_wear", cp->rail_wear_cum, 2 * cp->rgrid.n, path));
    char nm[32];
    for (int w = 0; w < cp->nwheels; w++) {
        rw_vehicle_wheel_name(nm, sizeof nm, w);
        RW_TRY(read_profile_exact(fp, nm, &cp->wheel[w], path));
    }
    RW_TRY(read_profile_exact(fp, "rail_left", &cp->rail[0], path));
    RW_TRY(read_profile_exact(fp, "rail_right", &cp->rail[1], path));
    if (fscanf(fp, " %255s", line) != 1 || strcmp(line, "end") != 0) {
        rc = RW_ERROR(RW_EINPUT, "%s: truncated checkpoint", path);
        goto cleanup;
    }
    rw_log_info("--resume: continuing at rail step %d, wheel step %d (%zu steps done)", *next_rail + 1,
                *next_wheel + 1, cp->nsteps);
cleanup:
    fclose(fp);
    return rc;
}
