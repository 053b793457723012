/* railwear — the files of every campaign step, and the output helpers the other
 * writers of the campaign share (see rw_campaign.c).
 *
 * Layout of an output directory:
 *   profiles/wheel_new.txt, rail_new.txt         new profiles (mm)
 *   steps/rRR_wWW/wheel_<name>.txt               every wheel after the step (mm)
 *   steps/rRR_wWW/wear.csv                       cumulative wear and crack depth per wheel
 *   steps/rRR_wWW/contact_points.csv             contact-point distribution per wheel
 *   steps/rRR_wWW/substeps.csv                   mileage and deepest wear after each wear sub-step
 *   steps/rRR_wWW/rcf_indices.csv, shakedown_map.csv  RCF risk-index distributions (rcf on)
 *   rail_steps/rRR/rail_left.txt, rail_right.txt, rail_wear.csv
 *   refdims.csv, indices.csv                     reference dimensions / indices of every step
 *   summary.json (rw_campaign_summary.c), report.md (rw_campaign_report.c);
 *   run.json (written by main)
 *   plots/                                       figures (rw_campaign_plots.c)
 *   checkpoint/                                  state after the last complete step (rw_checkpoint.c)
 * Every file is written to a temporary name and renamed. */
#include "rw_campaign_io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/profile.h"
#include "railwear/rcf.h"

int rw_campaign_io_path(char *out, const rw_campaign *cp, const char *rel)
{
    return rw_path_join(out, RW_CAMPAIGN_PATH, cp->out_dir, rel);
}

int rw_campaign_io_open(rw_atomic_file *f, const rw_campaign *cp, const char *rel)
{
    char path[RW_CAMPAIGN_PATH];
    RW_CHECK(rw_campaign_io_path(path, cp, rel));
    return rw_atomic_open(f, path);
}

int rw_campaign_io_commit(rw_atomic_file *f)
{
    if (ferror(f->fp)) {
        rw_atomic_abort(f);
        return RW_ERROR(RW_EIO, "cannot write %s", f->path);
    }
    return rw_atomic_commit(f);
}

static int mkdir_rel(const rw_campaign *cp, const char *rel)
{
    char path[RW_CAMPAIGN_PATH];
    RW_CHECK(rw_campaign_io_path(path, cp, rel));
    return rw_mkdir_p(path);
}

static int write_profile_rel(const rw_campaign *cp, const rw_profile *p, const char *rel)
{
    char path[RW_CAMPAIGN_PATH];
    RW_CHECK(rw_campaign_io_path(path, cp, rel));
    RW_CHECK(rw_profile_write(p, path));
    return rw_registry_add(path);
}

int rw_campaign_io_write_initial(rw_campaign *cp)
{
    RW_CHECK(mkdir_rel(cp, "profiles"));
    RW_CHECK(mkdir_rel(cp, "steps"));
    RW_CHECK(mkdir_rel(cp, "rail_steps"));
    RW_CHECK(mkdir_rel(cp, "checkpoint"));
    RW_CHECK(write_profile_rel(cp, cp->wheel_new, "profiles/wheel_new.txt"));
    RW_CHECK(write_profile_rel(cp, cp->rail_new, "profiles/rail_new.txt"));
    return 0;
}

/* The rest of a CSV header line: a column per wheel named by the wheel, then tail. */
static void wheel_columns(FILE *o, int nwheels, const char *tail)
{
    char nm[32];
    for (int w = 0; w < nwheels; w++) {
        rw_vehicle_wheel_name(nm, sizeof nm, w);
        fprintf(o, ",%s", nm);
    }
    fputs(tail, o);
}

static int write_wear_csv(rw_campaign *cp, const char *rel)
{
    rw_atomic_file f;
    RW_CHECK(rw_campaign_io_open(&f, cp, rel));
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
    return rw_campaign_io_commit(&f);
}

static int write_hist_csv(rw_campaign *cp, const char *rel)
{
    rw_atomic_file f;
    RW_CHECK(rw_campaign_io_open(&f, cp, rel));
    fprintf(f.fp, "# share of the travelled distance with a loaded contact point in each 0.5 mm band of the\n"
                  "# wheel lateral coordinate (sum over contact points; a two-point contact counts twice)\n");
    fprintf(f.fp, "y_wheel_mm");
    wheel_columns(f.fp, cp->nwheels, "\n");
    for (size_t b = 0; b < RW_HIST_N; b++) {
        fprintf(f.fp, "%.2f", (RW_HIST_Y0 + ((double)b + 0.5) * RW_HIST_DY) * 1e3);
        for (int w = 0; w < cp->nwheels; w++)
            fprintf(f.fp, ",%.6g", cp->hist[(size_t)w * RW_HIST_N + b] / cp->line_length);
        fprintf(f.fp, "\n");
    }
    return rw_campaign_io_commit(&f);
}

/* substeps.csv: the mileage and the deepest cumulative wear of the reported wheel at the
 * end of every wear sub-step of the step (campaign.wear_substeps > 1) */
static int write_substeps_csv(rw_campaign *cp, const rw_step_record *rec, const char *rel)
{
    rw_atomic_file f;
    RW_CHECK(rw_campaign_io_open(&f, cp, rel));
    fprintf(f.fp, "# end of each wear sub-step of the step: wheel mileage in the rail step and the deepest\n"
                  "# cumulative wear of the reported wheel (%s) since new\n", cp->c->campaign.report_wheel);
    fprintf(f.fp, "substep,mileage_km,max_wear_mm\n");
    for (int k = 0; k < rec->nsub; k++)
        fprintf(f.fp, "%d,%.6f,%.6f\n", k + 1, rec->sub_km[k], rec->sub_depth[k] * 1e3);
    return rw_campaign_io_commit(&f);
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
    int rc = rw_campaign_io_open(&f, cp, rel);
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
    wheel_columns(o, nw, ",rail_left,rail_right\n");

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
    return rw_campaign_io_commit(&f);
}

static int write_shakedown_map(rw_campaign *cp, const char *rel, const rw_rcf_dist *d)
{
    int nw = cp->nwheels, ncol = nw + 2;
    rw_atomic_file f;
    RW_CHECK(rw_campaign_io_open(&f, cp, rel));
    FILE *o = f.fp;
    fprintf(o, "# shakedown map of this wheel step: joint distribution of (mu_eff, p0/k) over the contacts,\n"
               "# share of each column's weight (rcf_indices.csv) per cell; cells (lo, lo + %g] x (lo, lo + %g],\n"
               "# the cell at mu_eff_lo = %g holds every mu_eff above it, at p0_k_lo = %g every p0/k above;\n"
               "# only cells with running in some column are listed\n",
            RW_RCF_MU_STEP, RW_RCF_LOAD_STEP, (RW_RCF_MU_NBINS - 1) * RW_RCF_MU_STEP,
            (RW_RCF_LOAD_NBINS - 1) * RW_RCF_LOAD_STEP);
    fprintf(o, "mu_eff_lo,p0_k_lo");
    wheel_columns(o, nw, ",rail_left,rail_right\n");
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
    return rw_campaign_io_commit(&f);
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
    RW_CHECK(rw_campaign_io_open(&f, cp, rel));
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
    return rw_campaign_io_commit(&f);
}

static int write_refdims_csv(rw_campaign *cp)
{
    rw_atomic_file f;
    RW_CHECK(rw_campaign_io_open(&f, cp, "refdims.csv"));
    fprintf(f.fp, "# reference dimensions (mm) after each step; NaN where a definition does not apply\n");
    fprintf(f.fp, "rail_step,wheel_step,mileage_km,wheel,Sh,Sd,qR,Hb,Lbe,Qr,max_wear_mm,max_crack_mm\n");
    char nm[32];
    /* the new wheel first */
    for (int w = 0; w < cp->nwheels; w++) {
        rw_vehicle_wheel_name(nm, sizeof nm, w);
        const rw_refdims *d = &cp->refdims_new;
        fprintf(f.fp, "1,0,0,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,0,0\n", nm, rw_campaign_io_mm(d->Sh), rw_campaign_io_mm(d->Sd),
                rw_campaign_io_mm(d->qR), rw_campaign_io_mm(d->Hb), rw_campaign_io_mm(d->Lbe), rw_campaign_io_mm(d->Qr));
    }
    for (size_t k = 0; k < cp->nsteps; k++) {
        const rw_step_record *r = &cp->steps[k];
        for (int w = 0; w < r->nwheels; w++) {
            rw_vehicle_wheel_name(nm, sizeof nm, w);
            const rw_refdims *d = &r->wheels[w].dims;
            fprintf(f.fp, "%d,%d,%.3f,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f\n", r->rail_step, r->wheel_step,
                    r->mileage_km, nm, rw_campaign_io_mm(d->Sh), rw_campaign_io_mm(d->Sd), rw_campaign_io_mm(d->qR), rw_campaign_io_mm(d->Hb),
                    rw_campaign_io_mm(d->Lbe), rw_campaign_io_mm(d->Qr), r->wheels[w].max_wear_mm, r->wheels[w].max_crack_mm);
        }
    }
    return rw_campaign_io_commit(&f);
}

static int write_indices_csv(rw_campaign *cp)
{
    rw_atomic_file f;
    RW_CHECK(rw_campaign_io_open(&f, cp, "indices.csv"));
    fprintf(f.fp, "# vehicle performance indices of the profiles each wheel step ran on (001 §5);\n"
                  "# mileage at the start of the step; NaN where an index is not computed\n");
    fprintf(f.fp, "rail_step,wheel_step,");
    if (cp->nsteps > 0)
        rw_step_indices_csv_header(f.fp, &cp->steps[0].indices);
    for (size_t k = 0; k < cp->nsteps; k++) {
        fprintf(f.fp, "%d,%d,", cp->steps[k].rail_step, cp->steps[k].wheel_step);
        rw_step_indices_csv_row(f.fp, &cp->steps[k].indices);
    }
    return rw_campaign_io_commit(&f);
}

int rw_campaign_io_write_step(rw_campaign *cp, const rw_step_record *rec)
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
