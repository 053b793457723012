/* railwear — outputs and checkpoints of the campaign (see rw_campaign.c).
 *
 * Layout of an output directory:
 *   profiles/wheel_new.txt, rail_new.txt         new profiles (mm)
 *   steps/rRR_wWW/wheel_<name>.txt               every wheel after the step (mm)
 *   steps/rRR_wWW/wear.csv                       cumulative wear and crack depth per wheel
 *   steps/rRR_wWW/contact_points.csv             contact-point distribution per wheel
 *   steps/rRR_wWW/substeps.csv                   mileage and deepest wear after each wear sub-step
 *   steps/rRR_wWW/rcf_indices.csv, shakedown_map.csv  RCF risk-index distributions (rcf on)
 *   rail_steps/rRR/rail_left.txt, rail_right.txt, rail_wear.csv
 *   refdims.csv                                  reference dimensions of every wheel and step
 *   summary.json, report.md                      results; run.json (written by main)
 *   checkpoint/                                  state after the last complete step
 * Every file is written to a temporary name and renamed. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/csv.h"
#include "railwear/error.h"
#include "railwear/fsutil.h"
#include "railwear/json.h"
#include "railwear/log.h"
#include "railwear/profile.h"
#include "railwear/safety.h"
#include "railwear/version.h"
#include "rw_campaign_impl.h"

#define CP_PATH 4096
/* checkpoint/state.txt: a text file, every field written by name or in a fixed order
 * with %.17g, so that it does not depend on the build's struct layout.  The format
 * version changes whenever the fields change; a checkpoint of another version is
 * refused with its version and the one this build reads. */
#define CHECKPOINT_MAGIC "railwear-checkpoint"
#define CHECKPOINT_FORMAT 2

static int join(char *out, const char *dir, const char *name)
{
    return rw_path_join(out, CP_PATH, dir, name);
}

static int open_out(rw_atomic_file *f, const rw_campaign *cp, const char *rel)
{
    char path[CP_PATH];
    RW_CHECK(join(path, cp->out_dir, rel));
    return rw_atomic_open(f, path);
}

static int commit(rw_atomic_file *f)
{
    if (ferror(f->fp)) {
        rw_atomic_abort(f);
        return RW_ERROR(RW_EIO, "cannot write %s", f->path);
    }
    return rw_atomic_commit(f);
}

static int mkdir_rel(const rw_campaign *cp, const char *rel)
{
    char path[CP_PATH];
    RW_CHECK(join(path, cp->out_dir, rel));
    return rw_mkdir_p(path);
}

static int write_profile_rel(const rw_campaign *cp, const rw_profile *p, const char *rel)
{
    char path[CP_PATH];
    RW_CHECK(join(path, cp->out_dir, rel));
    RW_CHECK(rw_profile_write(p, path));
    return rw_registry_add(path);
}

static double mm_or_nan(double m) { return isfinite(m) ? m * 1e3 : NAN; }

int rw_campaign_write_initial(rw_campaign *cp)
{
    RW_CHECK(mkdir_rel(cp, "profiles"));
    RW_CHECK(mkdir_rel(cp, "steps"));
    RW_CHECK(mkdir_rel(cp, "rail_steps"));
    RW_CHECK(mkdir_rel(cp, "checkpoint"));
    RW_CHECK(write_profile_rel(cp, cp->wheel_new, "profiles/wheel_new.txt"));
    RW_CHECK(write_profile_rel(cp, cp->rail_new, "profiles/rail_new.txt"));
    return 0;
}

static int write_wear_csv(rw_campaign *cp, const char *rel)
{
    rw_atomic_file f;
    RW_CHECK(open_out(&f, cp, rel));
    size_t n = cp->wgrid.n;
    fprintf(f.fp, "# cumulative wear depth and net crack depth (mm) per wheel since the new wheel,\n"
                  "# over the arc length s of the NEW wheel profile (from the flange back); y, z: new profile\n");
    /* the zones of rw_refdims_wheel_zone; the header text is part of the file format */
    fprintf(f.fp, "# zone: 0 tread, 1 flange root, 2 flange, 3 flange tip (rw_campaign_wheel_zone)\n");
    fprintf(f.fp, "s_mm,y_mm,z_mm,zone");
    char nm[32];
    for (int w = 0; w < cp->nwheels; w++) {
        rw_vehicle_wheel_name(nm, sizeof nm, w);
        fprintf(f.fp, ",wear_%s_mm,crack_%s_mm", nm, nm);
    }
    fprintf(f.fp, "\n");
    for (size_t i = 0; i < n; i++) {
        double s = cp->wgrid.s0 + ((double)i + 0.5) * cp->wgrid.ds;
        double y, z;
        rw_profile_eval(cp->wheel_new, s, &y, &z, NULL, NULL, NULL);
        fprintf(f.fp, "%.4f,%.4f,%.4f,%d", s * 1e3, y * 1e3, z * 1e3,
                rw_refdims_wheel_zone(cp->wheel_new, cp->refdims_new.vertex_y, s));
        for (int w = 0; w < cp->nwheels; w++)
            fprintf(f.fp, ",%.6g,%.6g", cp->wheel_wear_cum[(size_t)w * n + i] * 1e3,
                    cp->wheel_crack[(size_t)w * n + i] * 1e3);
        fprintf(f.fp, "\n");
    }
    return commit(&f);
}

static int write_hist_csv(rw_campaign *cp, const char *rel)
{
    rw_atomic_file f;
    RW_CHECK(open_out(&f, cp, rel));
    fprintf(f.fp, "# share of the travelled distance with a loaded contact point in each 0.5 mm band of the\n"
                  "# wheel lateral coordinate (sum over contact points; a two-point contact counts twice)\n");
    fprintf(f.fp, "y_wheel_mm");
    char nm[32];
    for (int w = 0; w < cp->nwheels; w++) {
        rw_vehicle_wheel_name(nm, sizeof nm, w);
        fprintf(f.fp, ",%s", nm);
    }
    fprintf(f.fp, "\n");
    for (size_t b = 0; b < RW_HIST_N; b++) {
        fprintf(f.fp, "%.2f", (RW_HIST_Y0 + ((double)b + 0.5) * RW_HIST_DY) * 1e3);
        for (int w = 0; w < cp->nwheels; w++)
            fprintf(f.fp, ",%.6g", cp->hist[(size_t)w * RW_HIST_N + b] / cp->line_length);
        fprintf(f.fp, "\n");
    }
    return commit(&f);
}

/* substeps.csv: the mileage and the deepest cumulative wear of the reported wheel at the
 * end of every wear sub-step of the step (campaign.wear_substeps > 1) */
static int write_substeps_csv(rw_campaign *cp, const rw_step_record *rec, const char *rel)
{
    rw_atomic_file f;
    RW_CHECK(open_out(&f, cp, rel));
    fprintf(f.fp, "# end of each wear sub-step of the step: wheel mileage in the rail step and the deepest\n"
                  "# cumulative wear of the reported wheel (%s) since new\n", cp->c->campaign.report_wheel);
    fprintf(f.fp, "substep,mileage_km,max_wear_mm\n");
    for (int k = 0; k < rec->nsub; k++)
        fprintf(f.fp, "%d,%.6f,%.6f\n", k + 1, rec->sub_km[k], rec->sub_depth[k] * 1e3);
    return commit(&f);
}

/* ---- RCF risk indices of a step: rcf_indices.csv and shakedown_map.csv ------------------
 * Columns: every wheel (the distributions of its own sink), then rail_left and rail_right
 * (every wheel on that side, summed over the sinks in wheel order).  The sinks hold the
 * contacts of the step just run until the next step starts, so these files need nothing
 * from the checkpoint; summary.json and report.md read them back (rcf_load), so a resumed
 * run reports every step as the uninterrupted one. */

static int rcf_columns(rw_campaign *cp, rw_rcf_dist **out)
{
    int nw = cp->nwheels;
    rw_rcf_dist *d = calloc((size_t)nw + 2, sizeof *d);
    if (!d)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    for (int k = 0; k < nw + 2; k++)
        rw_rcf_dist_clear(&d[k]);
    for (int w = 0; w < nw; w++) {
        const rw_rcf_dist *src = rw_wearacc_wheel_dist(cp->acc[w], w);
        if (src)
            d[w] = *src;
        for (int side = 0; side < 2; side++) {
            const rw_rcf_dist *rs = rw_wearacc_rail_dist(cp->acc[w], side);
            if (rs)
                rw_rcf_dist_merge(&d[nw + side], rs);
        }
    }
    *out = d;
    return 0;
}

/* Share v / W of a column, NaN (empty field) when the column saw no contact. */
static void rcf_share(FILE *fp, double v, double W)
{
    if (W > 0.0)
        fprintf(fp, ",%.10g", v / W);
    else
        fprintf(fp, ",");
}

static void rcf_value(FILE *fp, double v)
{
    if (isfinite(v))
        fprintf(fp, ",%.10g", v);
    else
        fprintf(fp, ",");
}

static void rcf_edge(FILE *fp, double v)
{
    if (isinf(v))
        fprintf(fp, ",%s", v < 0 ? "-inf" : "inf");
    else
        fprintf(fp, ",%.10g", v);
}

static int write_rcf_indices(rw_campaign *cp, const char *rel, const rw_rcf_dist *d)
{
    int nw = cp->nwheels, ncol = nw + 2;
    size_t n = cp->wgrid.n;
    /* region weight per zone of the wheel profile (classified on the new profile, as wear.csv) */
    double *zr = calloc((size_t)nw * RW_REFDIMS_NZONES * RW_SHAKEDOWN_NREGIONS, sizeof(double));
    int *zone = malloc(n * sizeof(int));
    if (!zr || !zone) {
        free(zr);
        free(zone);
        return RW_ERROR(RW_ENOMEM, "out of memory");
    }
    for (size_t i = 0; i < n; i++)
        zone[i] = rw_refdims_wheel_zone(cp->wheel_new, cp->refdims_new.vertex_y,
                                         cp->wgrid.s0 + ((double)i + 0.5) * cp->wgrid.ds);
    for (int w = 0; w < nw; w++) {
        const double *rp = rw_wearacc_wheel_region_profile(cp->acc[w], w);
        for (int r = 0; rp && r < RW_SHAKEDOWN_NREGIONS; r++)
            for (size_t i = 0; i < n; i++)
                if (zone[i] >= 0 && zone[i] < RW_REFDIMS_NZONES)
                    zr[((size_t)w * RW_REFDIMS_NZONES + (size_t)zone[i]) * RW_SHAKEDOWN_NREGIONS + (size_t)r] +=
                        rp[(size_t)r * n + i];
    }
    free(zone);

    rw_atomic_file f;
    int rc = open_out(&f, cp, rel);
    if (rc < 0) {
        free(zr);
        return rc;
    }
    FILE *o = f.fp;
    const rw_wearacc_options *dm = &cp->c->damage;
    fprintf(o, "# RCF risk indices of the contacts of this wheel step (one run over the line on the profiles\n"
               "# the step started with).  Weight of a contact = distance rolled by its contact point (ds):\n"
               "# proportional to the load cycles of the wheel (ds / 2 pi R) and to the wheel passages over\n"
               "# the rail; a two-point contact counts both points.  Wheel columns: that wheel, wheel material;\n"
               "# rail_left / rail_right: every wheel on that rail, rail material.\n"
               "# p0 = 3N / (2 pi a b); mu_eff = |(Fx, Fy)| / N; FI_surf = mu_eff - 2 pi a b k / (3 N) = mu_eff - k/p0;\n"
               "# region: surface (surface ratchetting) when FI_surf > 0, else subsurface when p0/k > %g, else\n"
               "# elastic (elastic or elastic shakedown).  Shares are of the column's total weight (distance_km);\n"
               "# region_<zone>: by zone of the contact point on the new wheel profile (wear.csv zones), shares of\n"
               "# the same total (all zones and regions add up to the region rows; rails: not split).\n"
               "# Histogram bins are (lo, hi]; the first FI_surf bin and the last of each are open.\n",
            dm->subsurface_limit > 0 ? dm->subsurface_limit : RW_SHAKEDOWN_SUBSURFACE_LIMIT);
    fprintf(o, "quantity,bin,lo,hi");
    char nm[32];
    for (int w = 0; w < nw; w++) {
        rw_vehicle_wheel_name(nm, sizeof nm, w);
        fprintf(o, ",%s", nm);
    }
    fprintf(o, ",rail_left,rail_right\n");

    fprintf(o, "distance_km,,,");
    for (int k = 0; k < ncol; k++)
        fprintf(o, ",%.10g", d[k].weight / 1000.0);
    fprintf(o, "\ncontacts,,,");
    for (int k = 0; k < ncol; k++)
        fprintf(o, ",%.0f", d[k].contacts);
    static const char *const scalar[] = {"fi_surf_max", "mu_eff_at_fi_surf_max", "p0_k_at_fi_surf_max", "p0_k_max",
                                         "p0_sigma_y_max"};
    for (int q = 0; q < 5; q++) {
        fprintf(o, "\n%s,,,", scalar[q]);
        for (int k = 0; k < ncol; k++) {
            int any = d[k].contacts > 0;
            double v = q == 0 ? d[k].fi_max : q == 1 ? d[k].mu_at_fi_max : q == 2 ? d[k].load_at_fi_max
                     : q == 3 ? d[k].load_max : d[k].r_max;
            rcf_value(o, any ? v : NAN);
        }
    }
    for (int r = 0; r < RW_SHAKEDOWN_NREGIONS; r++) {
        fprintf(o, "\nregion,%s,,", rw_shakedown_region_names[r]);
        for (int k = 0; k < ncol; k++)
            rcf_share(o, d[k].region[r], d[k].weight);
    }
    for (int z = 0; z < RW_REFDIMS_NZONES; z++)
        for (int r = 0; r < RW_SHAKEDOWN_NREGIONS; r++) {
            fprintf(o, "\nregion_%s,%s,,", rw_refdims_zone_name(z), rw_shakedown_region_names[r]);
            for (int w = 0; w < nw; w++)
                rcf_share(o, zr[((size_t)w * RW_REFDIMS_NZONES + (size_t)z) * RW_SHAKEDOWN_NREGIONS + (size_t)r],
                          d[w].weight);
            fprintf(o, ",,");
        }
    static const char *const hname[2] = {"fi_surf", "p0_k"};
    for (int h = 0; h < 2; h++) {
        int nb = h == 0 ? RW_RCF_FI_NBINS : RW_RCF_LOAD_NBINS;
        for (int b = 0; b < nb; b++) {
            double lo, hi;
            rw_rcf_bin_edges(h, b, &lo, &hi);
            fprintf(o, "\n%s,%d", hname[h], b);
            rcf_edge(o, lo);
            rcf_edge(o, hi);
            for (int k = 0; k < ncol; k++)
                rcf_share(o, h == 0 ? d[k].fi[b] : d[k].load[b], d[k].weight);
        }
    }
    fprintf(o, "\n");
    free(zr);
    return commit(&f);
}

static int write_shakedown_map(rw_campaign *cp, const char *rel, const rw_rcf_dist *d)
{
    int nw = cp->nwheels, ncol = nw + 2;
    rw_atomic_file f;
    RW_CHECK(open_out(&f, cp, rel));
    FILE *o = f.fp;
    fprintf(o, "# shakedown map of this wheel step: joint distribution of (mu_eff, p0/k) over the contacts,\n"
               "# share of each column's weight (rcf_indices.csv) per cell; cells (lo, lo + %g] x (lo, lo + %g],\n"
               "# the cell at mu_eff_lo = %g holds every mu_eff above it, at p0_k_lo = %g every p0/k above;\n"
               "# only cells with running in some column are listed\n",
            RW_RCF_MU_STEP, RW_RCF_LOAD_STEP, (RW_RCF_MU_NBINS - 1) * RW_RCF_MU_STEP,
            (RW_RCF_LOAD_NBINS - 1) * RW_RCF_LOAD_STEP);
    fprintf(o, "mu_eff_lo,p0_k_lo");
    char nm[32];
    for (int w = 0; w < nw; w++) {
        rw_vehicle_wheel_name(nm, sizeof nm, w);
        fprintf(o, ",%s", nm);
    }
    fprintf(o, ",rail_left,rail_right\n");
    for (int im = 0; im < RW_RCF_MU_NBINS; im++)
        for (int il = 0; il < RW_RCF_LOAD_NBINS; il++) {
            size_t c = (size_t)im * RW_RCF_LOAD_NBINS + (size_t)il;
            int any = 0;
            for (int k = 0; k < ncol && !any; k++)
                any = d[k].map[c] > 0.0;
            if (!any)
                continue;
            fprintf(o, "%.4g,%.4g", im * RW_RCF_MU_STEP, il * RW_RCF_LOAD_STEP);
            for (int k = 0; k < ncol; k++)
                fprintf(o, ",%.10g", d[k].weight > 0.0 ? d[k].map[c] / d[k].weight : 0.0);
            fprintf(o, "\n");
        }
    return commit(&f);
}

static int write_rcf_step(rw_campaign *cp, const char *dir)
{
    char rel[320];
    rw_rcf_dist *d = NULL;
    RW_CHECK(rcf_columns(cp, &d));
    snprintf(rel, sizeof rel, "%s/rcf_indices.csv", dir);
    int rc = write_rcf_indices(cp, rel, d);
    if (rc == 0) {
        snprintf(rel, sizeof rel, "%s/shakedown_map.csv", dir);
        rc = write_shakedown_map(cp, rel, d);
    }
    free(d);
    return rc;
}

/* What summary.json and report.md give per step and column (wheels, then the rails). */
typedef struct rcf_values {
    double surface_share, fi_max, r_max;
} rcf_values;

/* Fields of one CSV line (split in place at ','). */
static size_t split_fields(char *line, char **f, size_t maxf)
{
    size_t n = 0;
    char *p = line;
    line[strcspn(line, "\r\n")] = 0;
    while (n < maxf) {
        f[n++] = p;
        char *c = strchr(p, ',');
        if (!c)
            break;
        *c = 0;
        p = c + 1;
    }
    return n;
}

static double field_number(const char *s)
{
    char *end;
    if (!*s)
        return NAN;
    double v = strtod(s, &end);
    return *end ? NAN : v;
}

/* Values of a step's rcf_indices.csv into out[nwheels + 2] (NaN where the file or a value is
 * missing: rcf off, or an output directory from before these files). */
static int rcf_load_step(const rw_campaign *cp, const rw_step_record *rec, rcf_values *out)
{
    int ncol = cp->nwheels + 2;
    for (int k = 0; k < ncol; k++)
        out[k] = (rcf_values){NAN, NAN, NAN};
    char rel[128], path[CP_PATH];
    snprintf(rel, sizeof rel, "steps/r%02d_w%02d/rcf_indices.csv", rec->rail_step, rec->wheel_step);
    RW_CHECK(join(path, cp->out_dir, rel));
    FILE *fp = fopen(path, "r");
    if (!fp)
        return 0;
    size_t maxf = (size_t)ncol + 4;
    char **f = malloc(maxf * sizeof *f);
    int *col = malloc((size_t)ncol * sizeof *col); /* field index of column k, -1 none */
    char *line = NULL;
    size_t cap = 0;
    int rc = 0, header = 0;
    if (!f || !col) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    while (getline(&line, &cap, fp) > 0) {
        if (line[0] == '#')
            continue;
        size_t nf = split_fields(line, f, maxf);
        if (!header) {
            char nm[32];
            for (int k = 0; k < ncol; k++) {
                if (k < cp->nwheels)
                    rw_vehicle_wheel_name(nm, sizeof nm, k);
                else
                    snprintf(nm, sizeof nm, "rail_%s", k == cp->nwheels ? "left" : "right");
                col[k] = -1;
                for (size_t i = 4; i < nf; i++)
                    if (strcmp(f[i], nm) == 0)
                        col[k] = (int)i;
            }
            header = 1;
            continue;
        }
        int q = strcmp(f[0], "fi_surf_max") == 0      ? 1
                : strcmp(f[0], "p0_sigma_y_max") == 0 ? 2
                : (strcmp(f[0], "region") == 0 && nf > 1 && strcmp(f[1], "surface") == 0) ? 3
                                                                                           : 0;
        if (!q)
            continue;
        for (int k = 0; k < ncol; k++) {
            double v = col[k] >= 0 && (size_t)col[k] < nf ? field_number(f[col[k]]) : NAN;
            if (q == 1)
                out[k].fi_max = v;
            else if (q == 2)
                out[k].r_max = v;
            else
                out[k].surface_share = v;
        }
    }
cleanup:
    free(line);
    free(f);
    free(col);
    fclose(fp);
    return rc;
}

/* rcf_values of every step: nsteps x (nwheels + 2), or NULL when rcf is off. */
static int rcf_load(const rw_campaign *cp, rcf_values **out)
{
    *out = NULL;
    if (!cp->c->damage.rcf || cp->nsteps == 0)
        return 0;
    size_t ncol = (size_t)cp->nwheels + 2;
    rcf_values *v = calloc(cp->nsteps * ncol, sizeof *v);
    if (!v)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    for (size_t k = 0; k < cp->nsteps; k++) {
        int rc = rcf_load_step(cp, &cp->steps[k], v + k * ncol);
        if (rc < 0) {
            free(v);
            return rc;
        }
    }
    *out = v;
    return 0;
}

static void json_rcf(rw_json *j, const rcf_values *v)
{
    rw_json_kv_number(j, "surface_ratchetting_share", v->surface_share);
    rw_json_kv_number(j, "fi_surf_max", v->fi_max);
    rw_json_kv_number(j, "p0_sigma_y_max", v->r_max);
}

static int write_rail_step(rw_campaign *cp, int rail_step)
{
    char dir[256], rel[300];
    snprintf(dir, sizeof dir, "rail_steps/r%02d", rail_step);
    RW_CHECK(mkdir_rel(cp, dir));
    snprintf(rel, sizeof rel, "%s/rail_left.txt", dir);
    RW_CHECK(write_profile_rel(cp, cp->rail[0], rel));
    snprintf(rel, sizeof rel, "%s/rail_right.txt", dir);
    RW_CHECK(write_profile_rel(cp, cp->rail[1], rel));
    snprintf(rel, sizeof rel, "%s/rail_wear.csv", dir);
    rw_atomic_file f;
    RW_CHECK(open_out(&f, cp, rel));
    size_t n = cp->rgrid.n;
    fprintf(f.fp, "# cumulative rail wear depth (mm) over the arc length of the NEW rail profile\n");
    fprintf(f.fp, "s_mm,y_mm,z_mm,wear_left_mm,wear_right_mm\n");
    for (size_t i = 0; i < n; i++) {
        double s = cp->rgrid.s0 + ((double)i + 0.5) * cp->rgrid.ds;
        double y, z;
        rw_profile_eval(cp->rail_new, s, &y, &z, NULL, NULL, NULL);
        fprintf(f.fp, "%.4f,%.4f,%.4f,%.6g,%.6g\n", s * 1e3, y * 1e3, z * 1e3, cp->rail_wear_cum[i] * 1e3,
                cp->rail_wear_cum[n + i] * 1e3);
    }
    return commit(&f);
}

static int write_refdims_csv(rw_campaign *cp)
{
    rw_atomic_file f;
    RW_CHECK(open_out(&f, cp, "refdims.csv"));
    fprintf(f.fp, "# reference dimensions (mm) after each step; NaN where a definition does not apply\n");
    fprintf(f.fp, "rail_step,wheel_step,mileage_km,wheel,Sh,Sd,qR,Hb,Lbe,Qr,max_wear_mm,max_crack_mm\n");
    char nm[32];
    /* the new wheel first */
    for (int w = 0; w < cp->nwheels; w++) {
        rw_vehicle_wheel_name(nm, sizeof nm, w);
        const rw_refdims *d = &cp->refdims_new;
        fprintf(f.fp, "1,0,0,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,0,0\n", nm, mm_or_nan(d->Sh), mm_or_nan(d->Sd),
                mm_or_nan(d->qR), mm_or_nan(d->Hb), mm_or_nan(d->Lbe), mm_or_nan(d->Qr));
    }
    for (size_t k = 0; k < cp->nsteps; k++) {
        const rw_step_record *r = &cp->steps[k];
        for (int w = 0; w < r->nwheels; w++) {
            rw_vehicle_wheel_name(nm, sizeof nm, w);
            const rw_refdims *d = &r->wheels[w].dims;
            fprintf(f.fp, "%d,%d,%.3f,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f\n", r->rail_step, r->wheel_step,
                    r->mileage_km, nm, mm_or_nan(d->Sh), mm_or_nan(d->Sd), mm_or_nan(d->qR), mm_or_nan(d->Hb),
                    mm_or_nan(d->Lbe), mm_or_nan(d->Qr), r->wheels[w].max_wear_mm, r->wheels[w].max_crack_mm);
        }
    }
    return commit(&f);
}

static int write_indices_csv(rw_campaign *cp)
{
    rw_atomic_file f;
    RW_CHECK(open_out(&f, cp, "indices.csv"));
    fprintf(f.fp, "# vehicle performance indices of the profiles each wheel step ran on (001 §5);\n"
                  "# mileage at the start of the step; NaN where an index is not computed\n");
    fprintf(f.fp, "rail_step,wheel_step,");
    if (cp->nsteps > 0)
        rw_step_indices_csv_header(f.fp, &cp->steps[0].indices);
    for (size_t k = 0; k < cp->nsteps; k++) {
        fprintf(f.fp, "%d,%d,", cp->steps[k].rail_step, cp->steps[k].wheel_step);
        rw_step_indices_csv_row(f.fp, &cp->steps[k].indices);
    }
    return commit(&f);
}

int rw_campaign_write_step(rw_campaign *cp, const rw_step_record *rec)
{
    char dir[256], rel[320], nm[32];
    snprintf(dir, sizeof dir, "steps/r%02d_w%02d", rec->rail_step, rec->wheel_step);
    RW_CHECK(mkdir_rel(cp, dir));
    if (cp->c->output.profiles_csv) {
        for (int w = 0; w < cp->nwheels; w++) {
            rw_vehicle_wheel_name(nm, sizeof nm, w);
            snprintf(rel, sizeof rel, "%s/wheel_%s.txt", dir, nm);
            RW_CHECK(write_profile_rel(cp, cp->wheel[w], rel));
        }
    }
    snprintf(rel, sizeof rel, "%s/wear.csv", dir);
    RW_CHECK(write_wear_csv(cp, rel));
    snprintf(rel, sizeof rel, "%s/contact_points.csv", dir);
    RW_CHECK(write_hist_csv(cp, rel));
    if (rec->nsub > 1) {
        snprintf(rel, sizeof rel, "%s/substeps.csv", dir);
        RW_CHECK(write_substeps_csv(cp, rec, rel));
    }
    if (cp->c->damage.rcf)
        RW_CHECK(write_rcf_step(cp, dir));
    if (cp->last_wheel_step)
        RW_CHECK(write_rail_step(cp, rec->rail_step));
    if (cp->iacc)
        RW_CHECK(write_indices_csv(cp));
    return write_refdims_csv(cp);
}

/* ---- measured data ------------------------------------------------------------------ */

typedef struct measured {
    rw_csv_table t;
    size_t col[4]; /* mileage_km, Hb_mm, Lbe_mm, Qr_mm */
    int loaded;
} measured;

int rw_campaign_measured_read(const rw_campaign *cp, rw_csv_table *t, size_t col[4])
{
    static const char *const need[] = {"Hb_mm", "Lbe_mm", "Qr_mm", NULL};
    static const rw_csv_series s = {.key = "mileage_km", .need = need, .hint = "mileage_km, Hb_mm, Lbe_mm, Qr_mm"};
    int rc = rw_csv_read_series(cp->c->measured, &s, t, col);
    if (rc < 0)
        rw_error_prefix("measured data: ");
    return rc;
}

/* Linear interpolation of the reported wheel's dimension k (0 Hb, 1 Lbe, 2 Qr) of rail
 * step 1 at mileage km; the new wheel is at 0 km. */
static double simulated_at(const rw_campaign *cp, int k, double km)
{
    double x0 = 0, y0;
    const rw_refdims *d0 = &cp->refdims_new;
    y0 = k == 0 ? d0->Hb : k == 1 ? d0->Lbe : d0->Qr;
    for (size_t i = 0; i < cp->nsteps; i++) {
        const rw_step_record *r = &cp->steps[i];
        if (r->rail_step != 1)
            break;
        const rw_refdims *d = &r->wheels[cp->report_wheel].dims;
        double y1 = k == 0 ? d->Hb : k == 1 ? d->Lbe : d->Qr;
        double x1 = r->mileage_km;
        if (km <= x1)
            return (x1 > x0) ? y0 + (y1 - y0) * (km - x0) / (x1 - x0) : y1;
        x0 = x1;
        y0 = y1;
    }
    return NAN; /* beyond the simulated mileage */
}

static void json_dims(rw_json *j, const rw_refdims *d)
{
    rw_json_kv_number(j, "Sh", mm_or_nan(d->Sh));
    rw_json_kv_number(j, "Sd", mm_or_nan(d->Sd));
    rw_json_kv_number(j, "qR", mm_or_nan(d->qR));
    rw_json_kv_number(j, "Hb", mm_or_nan(d->Hb));
    rw_json_kv_number(j, "Lbe", mm_or_nan(d->Lbe));
    rw_json_kv_number(j, "Qr", mm_or_nan(d->Qr));
}

/* Re-profiling forecast of the reported wheel over the first rail step (new wheel at 0 km). */
static int forecast_reported_wheel(const rw_campaign *cp, rw_forecast_result *out)
{
    enum { NQ = 7 };
    static const char *const names[NQ] = {"Sh", "Sd", "qR", "Hb", "Lbe", "Qr", "crack"};
    size_t n = 1;
    while (n - 1 < cp->nsteps && cp->steps[n - 1].rail_step == 1)
        n++;
    double *km = calloc(n, sizeof(double)), *val = calloc(NQ * n, sizeof(double));
    if (!km || !val) {
        free(km);
        free(val);
        return RW_ERROR(RW_ENOMEM, "out of memory");
    }
    for (size_t k = 0; k < n; k++) {
        const rw_refdims *d = k == 0 ? &cp->refdims_new : &cp->steps[k - 1].wheels[cp->report_wheel].dims;
        km[k] = k == 0 ? 0.0 : cp->steps[k - 1].mileage_km;
        const double v[NQ] = {d->Sh, d->Sd, d->qR, d->Hb, d->Lbe, d->Qr,
                              k == 0 ? 0.0 : cp->steps[k - 1].wheels[cp->report_wheel].max_crack_mm * 1e-3};
        for (int q = 0; q < NQ; q++)
            val[(size_t)q * n + k] = v[q];
    }
    rw_forecast_series se[NQ];
    for (int q = 0; q < NQ; q++)
        se[q] = (rw_forecast_series){names[q], km, val + (size_t)q * n, n};
    int rc = rw_forecast_evaluate(out, &cp->c->forecast, se, NQ);
    free(km);
    free(val);
    return rc;
}

static int write_summary(rw_campaign *cp, measured *m, const rcf_values *rv)
{
    rw_atomic_file f;
    RW_CHECK(open_out(&f, cp, "summary.json"));
    rw_json j;
    rw_json_init(&j, f.fp, 2);
    rw_json_begin_object(&j);
    rw_json_kv_string(&j, "case", cp->c->name);
    rw_json_kv_string(&j, "vehicle", cp->c->vehicle.name);
    rw_json_kv_string(&j, "line", cp->c->line.name);
    rw_json_kv_number(&j, "line_length_km", cp->line_length / 1000.0);
    rw_json_kv_string(&j, "report_wheel", cp->c->campaign.report_wheel);
    rw_json_kv_number(&j, "wall_s", cp->wall_s);
    if (cp->c->campaign.until_mileage > 0) {
        rw_json_kv_number(&j, "until_mileage_km", cp->c->campaign.until_mileage);
        rw_json_kv_bool(&j, "until_mileage_reached", cp->until_reached);
    }
    rw_json_key(&j, "new_wheel");
    rw_json_begin_object(&j);
    json_dims(&j, &cp->refdims_new);
    rw_json_end_object(&j);
    rw_json_key(&j, "steps");
    rw_json_begin_array(&j);
    char nm[32];
    for (size_t k = 0; k < cp->nsteps; k++) {
        const rw_step_record *r = &cp->steps[k];
        rw_json_begin_object(&j);
        rw_json_kv_int(&j, "rail_step", r->rail_step);
        rw_json_kv_int(&j, "wheel_step", r->wheel_step);
        rw_json_kv_number(&j, "mileage_km", r->mileage_km);
        rw_json_kv_number(&j, "km_step", r->km_step);
        rw_json_kv_number(&j, "max_wear_mm", r->max_wear_mm);
        rw_json_kv_number(&j, "rail_passes_before", r->rail_passes_before);
        rw_json_kv_number(&j, "dynamics_wall_s", r->dyn_wall_s);
        rw_json_kv_number(&j, "dynamics_sim_s", r->dyn_sim_s);
        rw_json_kv_number(&j, "ambient_temperature_C", r->ambient_temperature);
        if (cp->iacc) {
            rw_json_key(&j, "indices");
            rw_step_indices_json(&j, &r->indices);
        }
        rw_json_key(&j, "wheels");
        rw_json_begin_object(&j);
        for (int w = 0; w < r->nwheels; w++) {
            const rw_wheel_record *wr = &r->wheels[w];
            rw_vehicle_wheel_name(nm, sizeof nm, w);
            rw_json_key(&j, nm);
            rw_json_begin_object(&j);
            json_dims(&j, &wr->dims);
            rw_json_kv_number(&j, "max_wear_mm", wr->max_wear_mm);
            rw_json_kv_string(&j, "wear_zone", rw_refdims_zone_name(wr->wear_zone));
            rw_json_kv_number(&j, "max_crack_mm", wr->max_crack_mm);
            if (wr->crack_zone >= 0)
                rw_json_kv_string(&j, "crack_zone", rw_refdims_zone_name(wr->crack_zone));
            else
                rw_json_kv_string(&j, "crack_zone", NULL);
            if (rv)
                json_rcf(&j, &rv[k * ((size_t)cp->nwheels + 2) + (size_t)w]);
            rw_json_end_object(&j);
        }
        rw_json_end_object(&j);
        if (rv) {
            rw_json_key(&j, "rail_rcf");
            rw_json_begin_object(&j);
            for (int side = 0; side < 2; side++) {
                rw_json_key(&j, side ? "right" : "left");
                rw_json_begin_object(&j);
                json_rcf(&j, &rv[k * ((size_t)cp->nwheels + 2) + (size_t)cp->nwheels + (size_t)side]);
                rw_json_end_object(&j);
            }
            rw_json_end_object(&j);
        }
        rw_json_end_object(&j);
    }
    rw_json_end_array(&j);
    rw_json_key(&j, "rail_steps");
    rw_json_begin_array(&j);
    for (int k = 0; k < cp->nrail; k++) {
        const rw_rail_record *rr = &cp->rail_records[k];
        rw_json_begin_object(&j);
        rw_json_kv_int(&j, "rail_step", rr->rail_step);
        rw_json_kv_number(&j, "passes", rr->passes);
        rw_json_kv_number(&j, "passes_total", rr->passes_total);
        rw_json_kv_number(&j, "max_wear_mm", rr->max_wear_mm);
        rw_json_end_object(&j);
    }
    rw_json_end_array(&j);
    if (cp->c->forecast.enabled) {
        rw_forecast_result fr;
        RW_CHECK(forecast_reported_wheel(cp, &fr));
        rw_json_key(&j, "forecast");
        rw_json_begin_object(&j);
        rw_json_kv_string(&j, "wheel", cp->c->campaign.report_wheel);
        rw_json_key(&j, "result");
        rw_forecast_json(&j, &fr);
        rw_json_end_object(&j);
    }
    if (m->loaded) {
        static const char *const q[3] = {"Hb", "Lbe", "Qr"};
        rw_json_key(&j, "measured");
        rw_json_begin_object(&j);
        rw_json_kv_string(&j, "file", cp->c->measured);
        rw_json_key(&j, "points");
        rw_json_begin_array(&j);
        double se[3] = {0, 0, 0};
        int ne[3] = {0, 0, 0};
        for (size_t i = 0; i < m->t.nrows; i++) {
            double km = rw_csv_at(&m->t, i, m->col[0]);
            rw_json_begin_object(&j);
            rw_json_kv_number(&j, "mileage_km", km);
            for (int k = 0; k < 3; k++) {
                double sim = simulated_at(cp, k, km) * 1e3, meas = rw_csv_at(&m->t, i, m->col[k + 1]);
                char key[32];
                snprintf(key, sizeof key, "%s_measured", q[k]);
                rw_json_kv_number(&j, key, meas);
                snprintf(key, sizeof key, "%s_simulated", q[k]);
                rw_json_kv_number(&j, key, sim);
                if (isfinite(sim) && km > 0) {
                    se[k] += (sim - meas) * (sim - meas);
                    ne[k]++;
                }
            }
            rw_json_end_object(&j);
        }
        rw_json_end_array(&j);
        rw_json_key(&j, "rms_mm");
        rw_json_begin_object(&j);
        for (int k = 0; k < 3; k++)
            rw_json_kv_number(&j, q[k], ne[k] ? sqrt(se[k] / ne[k]) : NAN);
        rw_json_end_object(&j);
        rw_json_end_object(&j);
    }
    rw_json_end_object(&j);
    int rc = rw_json_finish(&j);
    if (rc < 0) {
        rw_atomic_abort(&f);
        return rc;
    }
    return commit(&f);
}

static int write_report(rw_campaign *cp, measured *m, const rcf_values *rv)
{
    rw_atomic_file f;
    RW_CHECK(open_out(&f, cp, "report.md"));
    FILE *o = f.fp;
    const rw_case *c = cp->c;
    fprintf(o, "# railwear report: %s\n\n", c->name);
    if (c->description && c->description[0])
        fprintf(o, "%s\n\n", c->description);
    fprintf(o, "Vehicle %s (%zu wheel pairs) on line %s (%.2f km). %d rail step(s) of %.2f mm x %d wheel "
               "step(s) of %.2f mm. Wall time %.1f s.\n\n",
            c->vehicle.name, cp->npairs, c->line.name, cp->line_length / 1000.0, c->campaign.rail_steps,
            c->campaign.rail_step_depth * 1e3, c->campaign.wheel_steps, c->campaign.wheel_step_depth * 1e3,
            cp->wall_s);
    if (cp->ndir > 1)
        fprintf(o, "Two-way running (campaign.operation shuttle): every wheel step runs the line out and back, "
                   "the vehicle turned on the return trip; wheels are named by their places on the way out, "
                   "and the mileage counts both ways.\n\n");
    fprintf(o, "D_step of a wheel step is measured on %s.\n\n",
            c->campaign.step_scaling == RW_STEP_WHEEL_MEAN ? "the wear averaged over all wheels (002 eq. 26)"
                                                             : "the deepest wear of the most worn wheel");
    fprintf(o, "## Wheel %s\n\n", c->campaign.report_wheel);
    fprintf(o, "| rail step | wheel step | mileage km | Sh | Sd | qR | Hb | Lbe | Qr | max wear mm | wear zone | "
               "max crack mm | crack zone |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    const rw_refdims *d0 = &cp->refdims_new;
    fprintf(o, "| 1 | 0 | 0 | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | 0 | | 0 | |\n", mm_or_nan(d0->Sh),
            mm_or_nan(d0->Sd), mm_or_nan(d0->qR), mm_or_nan(d0->Hb), mm_or_nan(d0->Lbe), mm_or_nan(d0->Qr));
    for (size_t k = 0; k < cp->nsteps; k++) {
        const rw_step_record *r = &cp->steps[k];
        const rw_wheel_record *w = &r->wheels[cp->report_wheel];
        fprintf(o, "| %d | %d | %.0f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.3f | %s | %.3f | %s |\n",
                r->rail_step, r->wheel_step, r->mileage_km, mm_or_nan(w->dims.Sh), mm_or_nan(w->dims.Sd),
                mm_or_nan(w->dims.qR), mm_or_nan(w->dims.Hb), mm_or_nan(w->dims.Lbe), mm_or_nan(w->dims.Qr),
                w->max_wear_mm, rw_refdims_zone_name(w->wear_zone), w->max_crack_mm,
                w->crack_zone >= 0 ? rw_refdims_zone_name(w->crack_zone) : "");
    }
    if (rv) {
        fprintf(o, "\n## RCF risk indices, wheel %s\n\nShare of the running in surface ratchetting "
                   "(FI_surf > 0), maximum FI_surf and p0/sigma_y of each wheel step "
                   "(steps/rRR_wWW/rcf_indices.csv).\n\n| rail step | wheel step | mileage km | surface ratchetting %% | "
                   "max FI_surf | max p0/sigma_y |\n|---|---|---|---|---|---|\n",
                c->campaign.report_wheel);
        for (size_t k = 0; k < cp->nsteps; k++) {
            const rw_step_record *r = &cp->steps[k];
            const rcf_values *v = &rv[k * ((size_t)cp->nwheels + 2) + (size_t)cp->report_wheel];
            fprintf(o, "| %d | %d | %.0f | %.2f | %.3f | %.2f |\n", r->rail_step, r->wheel_step, r->mileage_km,
                    100.0 * v->surface_share, v->fi_max, v->r_max);
        }
    }
    if (cp->nrail > 0) {
        fprintf(o, "\n## Rails\n\n| rail step | vehicle passes | total passes | max rail wear mm |\n|---|---|---|---|\n");
        for (int k = 0; k < cp->nrail; k++)
            fprintf(o, "| %d | %.0f | %.0f | %.3f |\n", cp->rail_records[k].rail_step, cp->rail_records[k].passes,
                    cp->rail_records[k].passes_total, cp->rail_records[k].max_wear_mm);
    }
    if (cp->c->forecast.enabled) {
        rw_forecast_result fr;
        if (forecast_reported_wheel(cp, &fr) == 0) {
            fprintf(o, "\n## Re-profiling forecast\n\n");
            rw_forecast_markdown(o, &fr, cp->c->campaign.report_wheel);
        }
    }
    if (m->loaded) {
        fprintf(o, "\n## Measured vs simulated (%s, first rail step)\n\n", c->measured);
        fprintf(o, "| mileage km | Hb meas | Hb sim | Lbe meas | Lbe sim | Qr meas | Qr sim |\n|---|---|---|---|---|---|---|\n");
        for (size_t i = 0; i < m->t.nrows; i++) {
            double km = rw_csv_at(&m->t, i, m->col[0]);
            fprintf(o, "| %.0f", km);
            for (int k = 0; k < 3; k++)
                fprintf(o, " | %.2f | %.2f", rw_csv_at(&m->t, i, m->col[k + 1]), simulated_at(cp, k, km) * 1e3);
            fprintf(o, " |\n");
        }
    }
    /* running-safety warnings of the runs made by this process (safety.h) */
    fprintf(o, "\n");
    if (rw_safety_summary_markdown(o, &cp->safety) < 0) {
        rw_atomic_abort(&f);
        return RW_ERROR(RW_EIO, "report.md: running-safety section");
    }
    return commit(&f);
}

int rw_campaign_write_final(rw_campaign *cp)
{
    measured m = {0};
    if (cp->c->measured && cp->c->measured[0]) {
        RW_CHECK(rw_campaign_measured_read(cp, &m.t, m.col));
        m.loaded = 1;
    }
    rcf_values *rv = NULL;
    int rc = rcf_load(cp, &rv);
    if (rc == 0)
        rc = write_summary(cp, &m, rv);
    if (rc == 0)
        rc = write_report(cp, &m, rv);
    free(rv);
    if (rc == 0 && cp->c->output.plots)
        rc = rw_campaign_plots(cp);
    if (m.loaded)
        rw_csv_free(&m.t);
    return rc;
}

/* ---- checkpoint --------------------------------------------------------------------- */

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

/* Knots of a profile, exactly (%.17g, metres); rebuilt by rw_campaign_canonical_profile. */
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

int rw_campaign_checkpoint_save(rw_campaign *cp, int next_rail, int next_wheel)
{
    char nm[32];
    rw_atomic_file f;
    RW_CHECK(open_out(&f, cp, "checkpoint/state.txt"));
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
    return commit(&f);
}

int rw_campaign_checkpoint_load(rw_campaign *cp, int *next_rail, int *next_wheel)
{
    char path[CP_PATH], line[256];
    RW_CHECK(join(path, cp->out_dir, "checkpoint/state.txt"));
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
