/* railwear — the discrepancy workflow (diagnose.h, docs/diagnose.md): measured
 * files, model series from a campaign run, gaps, information criteria, residual
 * signatures and the search for the missing effect. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_multifit_nlinear.h>

#include "railwear/campaign.h"
#include "railwear/case.h"
#include "railwear/cli.h"
#include "railwear/csv.h"
#include "railwear/diagnose.h"
#include "railwear/error.h"
#include "railwear/figures.h"
#include "railwear/fsutil.h"
#include "railwear/json.h"
#include "railwear/jsonread.h"
#include "railwear/log.h"
#include "railwear/progress.h"
#include "railwear/refdims.h"
#include "railwear/profile.h"
#include "railwear/roots.h"

/* ---- quantities ----------------------------------------------------------------------- */

static const char *const q_names[RW_DQ_COUNT] = {
    "Hb", "Lbe", "Qr", "Sh", "Sd", "qR", "max_wear", "wear_tread", "wear_flange_root", "wear_flange",
    "wear_flange_tip", "mean_wear_tread", "mean_wear_flange_root", "mean_wear_flange", "mean_wear_flange_tip"};
static const char *const q_columns[RW_DQ_COUNT] = {
    "Hb_mm", "Lbe_mm", "Qr_mm", "Sh_mm", "Sd_mm", "qR_mm", "max_wear_mm", "wear_tread_mm", "wear_flange_root_mm",
    "wear_flange_mm", "wear_flange_tip_mm", "mean_wear_tread_mm", "mean_wear_flange_root_mm",
    "mean_wear_flange_mm", "mean_wear_flange_tip_mm"};
static const char *const q_zones[RW_DQ_COUNT] = {
    "flange (height)", "flange (thickness)", "flange (slope)", "flange (height)", "flange (thickness)",
    "flange (slope)", "whole wheel", "tread", "flange_root", "flange", "flange_tip", "tread", "flange_root",
    "flange", "flange_tip"};

const char *rw_diagnose_quantity_name(int q)
{
    return (q >= 0 && q < RW_DQ_COUNT) ? q_names[q] : "?";
}

const char *rw_diagnose_quantity_column(int q)
{
    return (q >= 0 && q < RW_DQ_COUNT) ? q_columns[q] : "?";
}

const char *rw_diagnose_quantity_zone(int q)
{
    return (q >= 0 && q < RW_DQ_COUNT) ? q_zones[q] : "?";
}

int rw_diagnose_quantity_of_column(const char *column)
{
    for (int q = 0; q < RW_DQ_COUNT; q++)
        if (strcmp(column, q_columns[q]) == 0)
            return q;
    return -1;
}

/* ---- measured data ------------------------------------------------------------------ */

void rw_measured_free(rw_measured *m)
{
    if (!m)
        return;
    free(m->mileage_km);
    free(m->line);
    for (int q = 0; q < RW_DQ_COUNT; q++)
        free(m->value[q]);
    memset(m, 0, sizeof *m);
}

int rw_measured_alloc(rw_measured *out, size_t n, const int *quantities, size_t nq)
{
    memset(out, 0, sizeof *out);
    out->n = n;
    out->mileage_km = calloc(n ? n : 1, sizeof(double));
    out->line = calloc(n ? n : 1, sizeof(size_t));
    if (!out->mileage_km || !out->line)
        goto oom;
    for (size_t i = 0; i < nq; i++) {
        int q = quantities[i];
        if (q < 0 || q >= RW_DQ_COUNT) {
            rw_measured_free(out);
            return RW_ERROR(RW_EINPUT, "unknown quantity index %d", q);
        }
        if (!out->value[q]) {
            out->value[q] = malloc((n ? n : 1) * sizeof(double));
            if (!out->value[q])
                goto oom;
            for (size_t r = 0; r < n; r++)
                out->value[q][r] = NAN;
        }
    }
    return 0;
oom:
    rw_measured_free(out);
    return RW_ERROR(RW_ENOMEM, "out of memory");
}

static const rw_csv_series measured_series = {
    .key = "mileage_km",
    .hint = "mileage_km, then any of Hb_mm, Lbe_mm, Qr_mm, Sh_mm, Sd_mm, qR_mm, max_wear_mm, wear_<zone>_mm "
            "(docs/diagnose.md)"};

/* The quantities of a measured series (rw_csv_read_series: header, mileage order). */
static int measured_from_table(rw_measured *out, rw_csv_table *t, size_t cm, const char *name)
{
    memset(out, 0, sizeof *out);
    int qcol[64];
    int qs[RW_DQ_COUNT];
    size_t nq = 0;
    if (t->ncols > 64)
        return RW_ERROR(RW_EINPUT, "%s: too many columns (%zu)", name, t->ncols);
    for (size_t c = 0; c < t->ncols; c++) {
        qcol[c] = -1;
        if (c == cm)
            continue;
        int q = rw_diagnose_quantity_of_column(t->names[c]);
        if (q < 0)
            return RW_ERROR(RW_EINPUT, "%s:%zu: unknown column '%s' (known: mileage_km, Hb_mm, Lbe_mm, Qr_mm, "
                                       "Sh_mm, Sd_mm, qR_mm, max_wear_mm, wear_tread_mm, wear_flange_root_mm, "
                                       "wear_flange_mm, wear_flange_tip_mm)", name, t->header_line, t->names[c]);
        for (size_t k = 0; k < nq; k++)
            if (qs[k] == q)
                return RW_ERROR(RW_EINPUT, "%s:%zu: column '%s' appears twice", name, t->header_line, t->names[c]);
        qcol[c] = q;
        qs[nq++] = q;
    }
    if (nq == 0)
        return RW_ERROR(RW_EINPUT, "%s:%zu: no measured quantity besides mileage_km", name, t->header_line);
    RW_CHECK(rw_measured_alloc(out, t->nrows, qs, nq));
    snprintf(out->name, sizeof out->name, "%s", name);
    for (size_t r = 0; r < t->nrows; r++) {
        out->line[r] = t->line[r];
        out->mileage_km[r] = rw_csv_at(t, r, cm);
        for (size_t c = 0; c < t->ncols; c++)
            if (qcol[c] >= 0)
                out->value[qcol[c]][r] = rw_csv_at(t, r, c);
    }
    return 0;
}

int rw_measured_parse(rw_measured *out, const char *text, const char *name)
{
    rw_csv_table t;
    size_t cm;
    memset(out, 0, sizeof *out);
    RW_CHECK(rw_csv_read_series_string(text, name, &measured_series, &t, &cm));
    int rc = measured_from_table(out, &t, cm, name);
    rw_csv_free(&t);
    return rc;
}

/* Whole measured profiles (e.g. a MiniProf series): a list file whose first line is
 * "# railwear-measured-profiles", then "MILEAGE_KM PROFILE_FILE" per line (the path
 * relative to the list; '#' comments).  Each profile is reduced to the reference
 * dimensions it defines (Hb, Lbe, Qr for a tram wheel, Sh, Sd, qR for EN 15313), which
 * every profile of the list must give. */
#define RW_PROFILE_LIST_MAGIC "# railwear-measured-profiles"

static int measured_from_profile_list(rw_measured *out, const char *path)
{
    int rc = 0;
    FILE *fp = fopen(path, "r");
    if (!fp)
        return RW_ERROR(RW_EIO, "%s: cannot open", path);
    char dir[1024];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash)
        slash[1] = '\0';
    else
        dir[0] = '\0';
    enum { MAXP = 256 };
    double km[MAXP], dims[MAXP][6];
    size_t lines[MAXP], n = 0, lineno = 0;
    char buf[2048];
    while (fgets(buf, sizeof buf, fp)) {
        lineno++;
        char *q = buf;
        while (isspace((unsigned char)*q))
            q++;
        if (*q == '#' || *q == '\0')
            continue;
        char file[1024];
        double m;
        if (sscanf(q, "%lf %1023s", &m, file) != 2 || !isfinite(m) || m < 0) {
            rc = RW_ERROR(RW_EINPUT, "%s:%zu: expected 'MILEAGE_KM PROFILE_FILE' with a mileage >= 0", path, lineno);
            goto cleanup;
        }
        if (n > 0 && m < km[n - 1]) {
            rc = RW_ERROR(RW_EINPUT, "%s:%zu: mileage %g is below the previous line's %g (lines must be in "
                                     "mileage order)", path, lineno, m, km[n - 1]);
            goto cleanup;
        }
        if (n == MAXP) {
            rc = RW_ERROR(RW_EINPUT, "%s:%zu: more than %d profiles", path, lineno, MAXP);
            goto cleanup;
        }
        char full[2100];
        snprintf(full, sizeof full, "%s%s", file[0] == '/' ? "" : dir, file);
        rw_profile *p = NULL;
        rw_refdims d;
        int r = rw_profile_load(&p, full, RW_PROFILE_WHEEL);
        if (r == 0)
            r = rw_refdims_compute(&d, p);
        rw_profile_free(p);
        if (r < 0) {
            rw_error_prefix("%s:%zu: ", path, lineno);
            rc = r;
            goto cleanup;
        }
        double v[6] = {d.Hb, d.Lbe, d.Qr, d.Sh, d.Sd, d.qR};
        for (int k = 0; k < 6; k++)
            dims[n][k] = v[k] * 1e3;
        km[n] = m;
        lines[n] = lineno;
        n++;
    }
    if (n == 0) {
        rc = RW_ERROR(RW_EINPUT, "%s: no profiles listed", path);
        goto cleanup;
    }
    /* the quantities every profile defines, in the order of rw_diagnose_quantity */
    static const int qk[6] = {RW_DQ_HB, RW_DQ_LBE, RW_DQ_QR, RW_DQ_SH, RW_DQ_SD, RW_DQ_QRR};
    int qs[6];
    size_t nq = 0;
    for (int k = 0; k < 6; k++) {
        int all = 1;
        for (size_t i = 0; i < n; i++)
            all = all && isfinite(dims[i][k]);
        if (all)
            qs[nq++] = qk[k];
    }
    if (nq == 0) {
        rc = RW_ERROR(RW_EINPUT, "%s: the profiles share no reference dimension (Hb, Lbe, Qr or Sh, Sd, qR)", path);
        goto cleanup;
    }
    RW_TRY(rw_measured_alloc(out, n, qs, nq));
    snprintf(out->name, sizeof out->name, "%s", path);
    for (size_t i = 0; i < n; i++) {
        out->mileage_km[i] = km[i];
        out->line[i] = lines[i];
        for (int k = 0; k < 6; k++)
            if (out->value[qk[k]])
                out->value[qk[k]][i] = dims[i][k];
    }
cleanup:
    fclose(fp);
    return rc;
}

int rw_measured_load(rw_measured *out, const char *path)
{
    rw_csv_table t;
    memset(&t, 0, sizeof t);
    memset(out, 0, sizeof *out);
    FILE *probe = fopen(path, "r");
    if (probe) {
        char first[64] = "";
        if (!fgets(first, sizeof first, probe))
            first[0] = '\0';
        fclose(probe);
        if (strncmp(first, RW_PROFILE_LIST_MAGIC, strlen(RW_PROFILE_LIST_MAGIC)) == 0)
            return measured_from_profile_list(out, path);
    }
    size_t cm;
    RW_CHECK(rw_csv_read_series(path, &measured_series, &t, &cm));
    int rc = measured_from_table(out, &t, cm, path);
    rw_csv_free(&t);
    return rc;
}

int rw_measured_write(const char *path, const rw_measured *m, const char *comment)
{
    rw_atomic_file f;
    memset(&f, 0, sizeof f);
    RW_CHECK(rw_atomic_open(&f, path));
    int rc = 0;
    if (comment)
        RW_TRY(rw_csv_write_comment(f.fp, comment));
    const char *names[RW_DQ_COUNT + 1];
    int qs[RW_DQ_COUNT];
    size_t nc = 0;
    names[nc++] = "mileage_km";
    for (int q = 0; q < RW_DQ_COUNT; q++)
        if (m->value[q]) {
            qs[nc - 1] = q;
            names[nc++] = q_columns[q];
        }
    RW_TRY(rw_csv_write_header(f.fp, names, nc));
    for (size_t r = 0; r < m->n; r++) {
        double row[RW_DQ_COUNT + 1];
        row[0] = m->mileage_km[r];
        for (size_t k = 1; k < nc; k++)
            row[k] = m->value[qs[k - 1]][r];
        RW_TRY(rw_csv_write_row(f.fp, row, nc));
    }
    RW_TRY(rw_atomic_commit(&f));
cleanup:
    if (rc < 0)
        rw_atomic_abort(&f);
    return rc;
}

/* ---- summary.json of a campaign run (jsonread.h) ------------------------------------ */

typedef rw_jsonread_value jnode;

/* The number `key` of an object; NaN when absent, null or not a number. */
static double jnum(const jnode *obj, const char *key)
{
    const jnode *n = rw_jsonread_get(obj, key);
    return (n && n->type == RW_JSONREAD_NUMBER) ? n->number : NAN;
}

/* ---- model series -------------------------------------------------------------------- */

void rw_model_series_free(rw_model_series *s)
{
    if (!s)
        return;
    free(s->mileage_km);
    for (int q = 0; q < RW_DQ_COUNT; q++)
        free(s->value[q]);
    memset(s, 0, sizeof *s);
}

static int series_alloc(rw_model_series *s, size_t n)
{
    memset(s, 0, sizeof *s);
    s->n = n;
    s->mileage_km = calloc(n, sizeof(double));
    if (!s->mileage_km)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    for (int q = 0; q < RW_DQ_COUNT; q++) {
        s->value[q] = calloc(n, sizeof(double));
        if (!s->value[q]) {
            rw_model_series_free(s);
            return RW_ERROR(RW_ENOMEM, "out of memory");
        }
    }
    return 0;
}

static void dims_from(rw_model_series *s, size_t i, const jnode *w)
{
    s->value[RW_DQ_HB][i] = jnum(w, "Hb");
    s->value[RW_DQ_LBE][i] = jnum(w, "Lbe");
    s->value[RW_DQ_QR][i] = jnum(w, "Qr");
    s->value[RW_DQ_SH][i] = jnum(w, "Sh");
    s->value[RW_DQ_SD][i] = jnum(w, "Sd");
    s->value[RW_DQ_QRR][i] = jnum(w, "qR");
}

static int zone_wear(rw_model_series *s, size_t i, const char *csv_path, const char *wheel)
{
    rw_csv_table t;
    memset(&t, 0, sizeof t);
    RW_CHECK(rw_csv_read(csv_path, 4, &t));
    int rc = 0;
    char col[96];
    snprintf(col, sizeof col, "wear_%s_mm", wheel);
    /* the campaign writes the zone of every bin (rw_campaign_wheel_zone) */
    long cz = rw_csv_column(&t, "zone"), cw = rw_csv_column(&t, col);
    if (cz < 0 || cw < 0) {
        rc = RW_ERROR(RW_EINPUT, "%s: columns zone or %s missing", csv_path, col);
        goto cleanup;
    }
    /* the bins are equal in arc length (wearacc grid): the mean depth of a zone is
       its removed area over its arc length */
    double zmax[4] = {0, 0, 0, 0}, zsum[4] = {0, 0, 0, 0};
    size_t zn_count[4] = {0, 0, 0, 0};
    for (size_t r = 0; r < t.nrows; r++) {
        double w = rw_csv_at(&t, r, (size_t)cw);
        int zn = (int)rw_csv_at(&t, r, (size_t)cz);
        if (zn < 0 || zn >= 4 || !isfinite(w))
            continue;
        if (w > zmax[zn])
            zmax[zn] = w;
        zsum[zn] += w;
        zn_count[zn]++;
    }
    for (int z = 0; z < 4; z++) {
        s->value[RW_DQ_WEAR_TREAD + z][i] = zmax[z];
        s->value[RW_DQ_MEAN_WEAR_TREAD + z][i] = zn_count[z] ? zsum[z] / (double)zn_count[z] : NAN;
    }
cleanup:
    rw_csv_free(&t);
    return rc;
}

int rw_model_series_read(rw_model_series *out, const char *run_dir, const char *wheel, int rail_step)
{
    char path[4096];
    jnode root = {0};
    int rc = 0;
    memset(out, 0, sizeof *out);
    snprintf(path, sizeof path, "%s/summary.json", run_dir);
    RW_TRY(rw_jsonread_file(&root, path));
    const jnode *steps = rw_jsonread_get(&root, "steps");
    const jnode *nw = rw_jsonread_get(&root, "new_wheel");
    if (!steps || steps->type != RW_JSONREAD_ARRAY || !nw) {
        rc = RW_ERROR(RW_EINPUT, "%s: no steps or new_wheel", path);
        goto cleanup;
    }
    int last = 0;
    const jnode *st_end = steps->items + steps->n;
    for (const jnode *st = steps->items; st < st_end; st++) {
        int r = (int)jnum(st, "rail_step");
        if (r > last)
            last = r;
    }
    const jnode *reached = rw_jsonread_get(&root, "until_mileage_reached");
    int want = rail_step > 0 ? rail_step : last;
    size_t n = 1;
    for (const jnode *st = steps->items; st < st_end; st++)
        if ((int)jnum(st, "rail_step") == want)
            n++;
    if (n < 2) {
        rc = RW_ERROR(RW_EINPUT, "%s: no step of rail step %d", path, want);
        goto cleanup;
    }
    RW_TRY(series_alloc(out, n));
    out->until_missed = reached && reached->type == RW_JSONREAD_BOOL && !reached->boolean;
    out->mileage_km[0] = 0;
    dims_from(out, 0, nw);
    for (int q = RW_DQ_MAX_WEAR; q < RW_DQ_COUNT; q++)
        out->value[q][0] = 0;
    size_t i = 1;
    for (const jnode *st = steps->items; st < st_end; st++) {
        if ((int)jnum(st, "rail_step") != want)
            continue;
        const jnode *w = rw_jsonread_get(rw_jsonread_get(st, "wheels"), wheel);
        if (!w) {
            rc = RW_ERROR(RW_EINPUT, "%s: no wheel '%s' in the steps", path, wheel);
            goto cleanup;
        }
        out->mileage_km[i] = jnum(st, "mileage_km");
        dims_from(out, i, w);
        out->value[RW_DQ_MAX_WEAR][i] = jnum(w, "max_wear_mm");
        char csv[4096];
        snprintf(csv, sizeof csv, "%s/steps/r%02d_w%02d/wear.csv", run_dir, want, (int)jnum(st, "wheel_step"));
        RW_TRY(zone_wear(out, i, csv, wheel));
        i++;
    }
cleanup:
    rw_jsonread_free(&root);
    if (rc < 0)
        rw_model_series_free(out);
    return rc;
}

double rw_model_series_at(const rw_model_series *s, int q, double km)
{
    if (!s || s->n == 0 || q < 0 || q >= RW_DQ_COUNT)
        return NAN;
    const double *x = s->mileage_km, *v = s->value[q];
    if (km > x[s->n - 1] + 1e-9)
        return NAN; /* no extrapolation: past the last step the model did not run */
    if (s->n == 1)
        return v[0];
    size_t i = 1;
    while (i < s->n - 1 && km > x[i])
        i++;
    double dx = x[i] - x[i - 1];
    if (!(dx > 0))
        return v[i];
    double t = (km - x[i - 1]) / dx;
    if (t < 0)
        t = 0; /* mileage below 0 does not occur (measured files are checked) */
    return v[i - 1] + t * (v[i] - v[i - 1]);
}

/* ---- gaps, information criteria, signature ------------------------------------------- */

int rw_diagnose_gap(rw_gap *out, const rw_measured *m, const rw_model_series *s)
{
    return rw_diagnose_gap_res(out, m, s, NULL, 0);
}

int rw_diagnose_gap_res(rw_gap *out, const rw_measured *m, const rw_model_series *s, double *res_out, size_t nres)
{
    memset(out, 0, sizeof *out);
    double end_km = s->n ? s->mileage_km[s->n - 1] : 0;
    out->model_end_km = end_km;
    size_t nr = 0;
    double sx[RW_DQ_COUNT] = {0}, sxx[RW_DQ_COUNT] = {0}, sr[RW_DQ_COUNT] = {0}, sxr[RW_DQ_COUNT] = {0},
           srr[RW_DQ_COUNT] = {0};
    for (int q = 0; q < RW_DQ_COUNT; q++) {
        out->rms_q[q] = out->mean_q[q] = out->trend_q[q] = NAN;
        if (!m->value[q])
            continue;
        for (size_t r = 0; r < m->n; r++) {
            double v = m->value[q][r];
            if (!isfinite(v))
                continue;
            if (m->mileage_km[r] > end_km + 1e-9) {
                out->n_beyond++;
                continue;
            }
            double mod = rw_model_series_at(s, q, m->mileage_km[r]);
            if (!isfinite(mod))
                return RW_ERROR(RW_EINPUT, "%s:%zu: the model gives no %s (not defined for this profile)",
                                m->name, m->line[r], q_names[q]);
            double res = v - mod, x = m->mileage_km[r] / 1000.0;
            if (res_out && nr < nres)
                res_out[nr] = res;
            nr++;
            out->n_q[q]++;
            sx[q] += x;
            sxx[q] += x * x;
            sr[q] += res;
            sxr[q] += x * res;
            srr[q] += res * res;
        }
        size_t k = out->n_q[q];
        if (k == 0)
            continue;
        out->n += k;
        out->rss += srr[q];
        out->rms_q[q] = sqrt(srr[q] / (double)k);
        out->mean_q[q] = sr[q] / (double)k;
        double den = (double)k * sxx[q] - sx[q] * sx[q];
        out->trend_q[q] = (k > 1 && den > 0) ? ((double)k * sxr[q] - sx[q] * sr[q]) / den : 0.0;
    }
    if (out->n == 0)
        return RW_ERROR(RW_EINPUT, "%s: no measured value to compare%s", m->name,
                        out->n_beyond ? " within the mileage the model ran" : "");
    out->rms = sqrt(out->rss / (double)out->n);
    return 0;
}

double rw_diagnose_aicc(double rss, size_t n, int k, double sigma)
{
    double dn = (double)n;
    if (sigma > 0) {
        if (dn - k - 1 <= 0)
            return NAN;
        return rss / (sigma * sigma) + 2.0 * k + 2.0 * k * (k + 1) / (dn - k - 1);
    }
    int p = k + 1;
    if (dn - p - 1 <= 0 || !(rss >= 0))
        return NAN;
    double r = rss > 0 ? rss : 1e-300;
    return dn * log(r / dn) + 2.0 * p + 2.0 * p * (p + 1) / (dn - p - 1);
}

double rw_diagnose_bic(double rss, size_t n, int k, double sigma)
{
    double dn = (double)n;
    if (n == 0)
        return NAN;
    if (sigma > 0)
        return rss / (sigma * sigma) + k * log(dn);
    double r = rss > 0 ? rss : 1e-300;
    return dn * log(r / dn) + (k + 1) * log(dn);
}

void rw_diagnose_signature(rw_signature *out, const rw_gap *g)
{
    memset(out, 0, sizeof *out);
    out->quantity = -1;
    out->zone = "none";
    double best = -1;
    for (int q = 0; q < RW_DQ_COUNT; q++)
        if (g->n_q[q] > 0 && g->rms_q[q] > best) {
            best = g->rms_q[q];
            out->quantity = q;
        }
    if (out->quantity < 0)
        return;
    int q = out->quantity;
    out->zone = q_zones[q];
    out->rms = g->rms_q[q];
    out->mean = g->mean_q[q];
    out->trend = g->trend_q[q];
    /* the gap grows when the residual's slope carries it away from zero */
    out->grows = isfinite(out->trend) && out->trend * out->mean > 0;
}

void rw_diagnose_signature_words(char *out, size_t n, const rw_signature *sig)
{
    if (sig->quantity < 0) {
        snprintf(out, n, "no measured quantity");
        return;
    }
    int q = sig->quantity;
    /* residual = measured - model */
    const char *dir = sig->mean > 0 ? "below" : "above";
    snprintf(out, n, "largest gap in %s (%s): the model stays %s the measurements by %.3f mm on average "
                     "(rms %.3f mm), the gap %s with mileage (residual slope %+.3f mm per 1000 km)",
             q_names[q], sig->zone, dir, fabs(sig->mean), sig->rms, sig->grows ? "growing" : "not growing",
             sig->trend);
}

/* ---- one model run --------------------------------------------------------------------- */

/* Size and modification time of the running program: a run cache kept across a
 * rebuild must not serve the runs of the old build. */
static unsigned long long program_identity(void)
{
    struct stat st;
    if (stat("/proc/self/exe", &st) != 0)
        return 0;
    unsigned long long h = (unsigned long long)st.st_size * 0x9E3779B97F4A7C15ULL;
    return h ^ ((unsigned long long)st.st_mtim.tv_sec * 0xC2B2AE3D27D4EB4FULL) ^
           (unsigned long long)st.st_mtim.tv_nsec;
}

int rw_diagnose_model_run(rw_model_series *out, const rw_model_spec *spec, const rw_effect_set *set,
                          const char *run_dir)
{
    rw_case c0, c;
    memset(&c0, 0, sizeof c0);
    memset(&c, 0, sizeof c);
    static rw_run_options ro; /* large (overrides table); one run at a time */
    static rw_effect_overrides eo;
    static char until_text[2][48];
    int rc = 0;
    memset(out, 0, sizeof *out);
    size_t nbase = spec->n_overrides, nset = set ? set->n : 0;
    if (nbase + 2 > RW_MAX_OVERRIDES)
        return RW_ERROR(RW_EUSAGE, "too many overrides (%zu)", nbase);
    memset(&ro, 0, sizeof ro);
    memset(&eo, 0, sizeof eo);
    for (size_t i = 0; i < nbase; i++)
        ro.overrides[i] = spec->overrides[i];
    ro.n_overrides = nbase;
    if (spec->until_km > 0) {
        /* as far as the measurements reach: wheel steps until the mileage, capped */
        snprintf(until_text[0], sizeof until_text[0], "%.6g", spec->until_km);
        snprintf(until_text[1], sizeof until_text[1], "%d", spec->max_wheel_steps > 0 ? spec->max_wheel_steps : 40);
        ro.overrides[ro.n_overrides++] = (rw_cfg_override){.path = "campaign.until_mileage", .value = until_text[0]};
        ro.overrides[ro.n_overrides++] = (rw_cfg_override){.path = "campaign.wheel_steps", .value = until_text[1]};
    }
    if (nset > 0) {
        RW_TRY(rw_case_load(spec->config_path, ro.overrides, ro.n_overrides, &c0));
        for (size_t k = 0; k < nset; k++)
            RW_TRY(rw_effect_overrides_for(&eo, set->e[k], &c0, set->value[k]));
        if (ro.n_overrides + eo.n > RW_MAX_OVERRIDES) {
            rc = RW_ERROR(RW_EUSAGE, "too many overrides (%zu)", ro.n_overrides + eo.n);
            goto cleanup;
        }
        for (size_t i = 0; i < eo.n; i++)
            ro.overrides[ro.n_overrides++] = (rw_cfg_override){.path = eo.path[i], .value = eo.value[i]};
    }
    RW_TRY(rw_case_load(spec->config_path, ro.overrides, ro.n_overrides, &c));
    const char *wheel = spec->wheel ? spec->wheel : c.campaign.report_wheel;
    char cached[4096];
    if (spec->cache_dir) {
        snprintf(cached, sizeof cached, "%s/%016llx", spec->cache_dir,
                 rw_cfg_hash(&rw_case_schema, &c) ^ program_identity());
        run_dir = cached;
        char sj[4200];
        snprintf(sj, sizeof sj, "%s/summary.json", run_dir);
        if (rw_path_exists(sj)) {
            rw_log_debug("diagnose: reusing the run in %s", run_dir);
            RW_TRY(rw_model_series_read(out, run_dir, wheel, spec->rail_step));
            goto cleanup;
        }
    }
    ro.config_path = spec->config_path;
    ro.out_dir = run_dir;
    ro.quiet = 1;
    ro.threads = spec->threads;
    RW_TRY(rw_mkdir_p(run_dir));
    rw_log_level lvl = rw_log_get_level();
    rw_log_set_level(RW_LOG_ERROR);
    rw_progress_set_quiet(1);
    rc = rw_campaign_run(&c, NULL, run_dir); /* from the start: no --resume */
    rw_log_set_level(lvl);
    rw_registry_clear();
    if (rc < 0) {
        if (nset > 0)
            rw_error_prefix("model run with %s = %g%s: ", set->e[0]->param, set->value[0],
                            nset > 1 ? " and more effects" : "");
        goto cleanup;
    }
    RW_TRY(rw_model_series_read(out, run_dir, wheel, spec->rail_step));
cleanup:
    rw_case_free(&c0);
    rw_case_free(&c);
    return rc;
}

/* ---- the search -------------------------------------------------------------------------- */

#define MAX_EVALS 16
#define MAX_SET_EVALS 128
#define RUN_FAILED_RSS 1e30
#define FD_STEP 0.05          /* finite-difference step of the joint fits, fraction of each range */
#define JOINT_MAX_ITER 6

/* One evaluated set of effects: its gap and residual vector (measured - model, mm). */
typedef struct set_eval {
    rw_effect_set set;
    double rss;
    rw_gap gap;
    double *res;              /* [nres]; NaN when the run failed */
} set_eval;

typedef struct cand_work {
    int npts;
    double p[MAX_EVALS], rss[MAX_EVALS];
    rw_gap gap[MAX_EVALS];
    const set_eval *ev[MAX_EVALS]; /* the evaluation of each point (NULL: the base) */
} cand_work;

typedef struct search {
    const rw_diagnose_options *opt;
    rw_model_spec spec;
    const rw_measured *m;     /* the measured values the base model reaches */
    const rw_case *c;
    int runs;
    double sigma;             /* > 0 given; 0 estimated */
    size_t n;                 /* compared residuals */
    int failed_runs;
    const rw_effect_set *held; /* effects held at their values in eval_point (NULL: none) */
    set_eval memo[MAX_SET_EVALS];
    size_t nmemo;
} search;

static int same_set(const rw_effect_set *a, const rw_effect_set *b)
{
    size_t na = a ? a->n : 0, nb = b ? b->n : 0;
    if (na != nb)
        return 0;
    for (size_t k = 0; k < na; k++)
        if (a->e[k] != b->e[k] || fabs(a->value[k] - b->value[k]) > 1e-9 * (1 + fabs(a->value[k])))
            return 0;
    return 1;
}

static void set_label(char *out, size_t n, const rw_effect_set *set)
{
    size_t len = 0;
    out[0] = '\0';
    if (!set || set->n == 0) {
        snprintf(out, n, "base");
        return;
    }
    for (size_t k = 0; k < set->n && len < n; k++)
        len += (size_t)snprintf(out + len, n - len, "%s%s=%.4g", k ? "," : "", set->e[k]->param, set->value[k]);
}

/* Keep the evaluation of `set` from its model series (s NULL: the run failed). */
static int memo_store(search *S, const rw_effect_set *set, const rw_model_series *s, const set_eval **out)
{
    if (S->nmemo >= MAX_SET_EVALS)
        return RW_ERROR(RW_EINTERNAL, "diagnose: more than %d model evaluations", MAX_SET_EVALS);
    set_eval *ev = &S->memo[S->nmemo];
    memset(ev, 0, sizeof *ev);
    if (set)
        ev->set = *set;
    ev->res = malloc((S->n ? S->n : 1) * sizeof(double));
    if (!ev->res)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    int rc = s ? rw_diagnose_gap_res(&ev->gap, S->m, s, ev->res, S->n) : RW_EINPUT;
    if (rc == 0 && ev->gap.n_beyond > 0)
        rc = RW_ERROR(RW_EINPUT, "the run stops at %.0f km, before the last compared mileage (the cap of %d wheel "
                      "steps)", ev->gap.model_end_km, S->spec.max_wheel_steps);
    if (rc < 0) {
        if (s) {
            char label[512];
            set_label(label, sizeof label, set);
            rw_log_warn("diagnose: %s: %s", label, rw_error_message());
        }
        memset(&ev->gap, 0, sizeof ev->gap);
        ev->gap.rss = RUN_FAILED_RSS;
        ev->gap.rms = NAN;
        for (size_t i = 0; i < S->n; i++)
            ev->res[i] = NAN;
        S->failed_runs++;
    }
    ev->rss = ev->gap.rss;
    S->nmemo++;
    *out = ev;
    return 0;
}

/* Run (or recall) one set of effects.  A value where the model cannot run, or a run
 * that stops before a measured mileage the base reached, counts as a very bad fit,
 * so that the search turns away from it; the report notes it. */
static int eval_set(search *S, const rw_effect_set *set, const set_eval **out)
{
    for (size_t i = 0; i < S->nmemo; i++)
        if (same_set(&S->memo[i].set, set)) {
            *out = &S->memo[i];
            return 0;
        }
    char label[512], dir[4096];
    set_label(label, sizeof label, set);
    snprintf(dir, sizeof dir, "%s/runs/%02d_%s", S->opt->out_dir, S->runs + 1, label);
    rw_model_series s;
    double t0 = rw_wall_time();
    int rc = rw_diagnose_model_run(&s, &S->spec, set, dir);
    S->runs++;
    if (rc == RW_EINTERRUPT || rc == RW_ENOMEM)
        return rc;
    if (rc < 0)
        rw_log_warn("diagnose: %s: %s", label, rw_error_message());
    rc = memo_store(S, set, rc < 0 ? NULL : &s, out);
    if ((*out) && rc == 0 && (*out)->rss < RUN_FAILED_RSS)
        rw_log_info("diagnose: run %d: %s: rms gap %.4f mm (%.1f s)", S->runs, label, (*out)->gap.rms,
                    rw_wall_time() - t0);
    rw_model_series_free(&s);
    return rc;
}

static void search_free(search *S)
{
    for (size_t i = 0; i < S->nmemo; i++)
        free(S->memo[i].res);
    S->nmemo = 0;
}

/* Set `base` with one more effect at value p (base may be NULL). */
static rw_effect_set set_plus(const rw_effect_set *base, const rw_effect *e, double p)
{
    rw_effect_set s;
    memset(&s, 0, sizeof s);
    if (base)
        s = *base;
    if (s.n < RW_DIAGNOSE_MAX_EFFECTS) {
        s.e[s.n] = e;
        s.value[s.n] = p;
        s.n++;
    }
    return s;
}

static int eval_point(search *S, cand_work *w, const rw_effect *e, double p, double *out_rss)
{
    for (int i = 0; i < w->npts; i++)
        if (fabs(w->p[i] - p) <= 1e-9 * (1 + fabs(p))) {
            *out_rss = w->rss[i];
            return 0;
        }
    if (w->npts >= MAX_EVALS)
        return RW_ERROR(RW_EINTERNAL, "too many evaluations of %s", e->name);
    rw_effect_set one = set_plus(S->held, e, p);
    const set_eval *ev;
    RW_CHECK(eval_set(S, &one, &ev));
    w->p[w->npts] = p;
    w->rss[w->npts] = ev->rss;
    w->gap[w->npts] = ev->gap;
    w->ev[w->npts] = ev;
    w->npts++;
    *out_rss = ev->rss;
    return 0;
}

/* ---- joint fits of several effects (gsl_multifit_nlinear) ------------------------------------ */

/* Each parameter is fitted on its range scaled to [0, 1] (u = (p - lo) / (hi - lo)),
 * clamped there; the residuals are weighted by the noise when it is given. */
typedef struct joint_ctx {
    search *S;
    rw_effect_set set;        /* effects; values = the current point */
    size_t np;                /* fitted parameters: the continuous effects */
    size_t idx[RW_DIAGNOSE_MAX_EFFECTS]; /* their places in set (switches stay as they are) */
    double weight;            /* 1 / sigma, or 1 */
    double fail_res;          /* residual given to every value of a failed run */
    int rc;                   /* first project error inside a callback */
} joint_ctx;

static double u_clamp(double u)
{
    return u < 0 ? 0 : (u > 1 ? 1 : u);
}

static void set_at_u(joint_ctx *jc, const gsl_vector *x, rw_effect_set *out)
{
    *out = jc->set;
    for (size_t j = 0; j < jc->np; j++) {
        size_t k = jc->idx[j];
        const rw_effect *e = out->e[k];
        out->value[k] = e->lo + u_clamp(gsl_vector_get(x, j)) * (e->hi - e->lo);
    }
}

static int joint_res(joint_ctx *jc, const rw_effect_set *set, gsl_vector *f)
{
    const set_eval *ev;
    int rc = eval_set(jc->S, set, &ev);
    if (rc < 0) {
        jc->rc = rc;
        return GSL_EBADFUNC;
    }
    for (size_t i = 0; i < jc->S->n; i++) {
        double r = ev->res[i];
        gsl_vector_set(f, i, isfinite(r) ? r * jc->weight : jc->fail_res);
    }
    return GSL_SUCCESS;
}

static int joint_f(const gsl_vector *x, void *params, gsl_vector *f)
{
    joint_ctx *jc = params;
    rw_effect_set set;
    set_at_u(jc, x, &set);
    return joint_res(jc, &set, f);
}

/* Forward differences over FD_STEP of each range (backward at the upper end): the
 * model's response is smooth only on that scale (docs/diagnose.md). */
static int joint_df(const gsl_vector *x, void *params, gsl_matrix *J)
{
    joint_ctx *jc = params;
    size_t n = jc->S->n, k = jc->np;
    gsl_vector *f0 = gsl_vector_alloc(n), *f1 = gsl_vector_alloc(n), *x1 = gsl_vector_alloc(k);
    int st = GSL_ENOMEM;
    if (!f0 || !f1 || !x1)
        goto done;
    for (size_t j = 0; j < k; j++)
        gsl_vector_set(x1, j, u_clamp(gsl_vector_get(x, j)));
    rw_effect_set set;
    set_at_u(jc, x1, &set);
    if ((st = joint_res(jc, &set, f0)) != GSL_SUCCESS)
        goto done;
    for (size_t j = 0; j < k; j++) {
        double u = gsl_vector_get(x1, j), h = u + FD_STEP <= 1 ? FD_STEP : -FD_STEP;
        gsl_vector_set(x1, j, u + h);
        set_at_u(jc, x1, &set);
        st = joint_res(jc, &set, f1);
        gsl_vector_set(x1, j, u);
        if (st != GSL_SUCCESS)
            goto done;
        for (size_t i = 0; i < n; i++)
            gsl_matrix_set(J, i, j, (gsl_vector_get(f1, i) - gsl_vector_get(f0, i)) / h);
    }
done:
    gsl_vector_free(f0);
    gsl_vector_free(f1);
    gsl_vector_free(x1);
    return st;
}

/* Least squares of the effects of `set` jointly, from its values; on return set
 * holds the best point evaluated and *out its evaluation.  When cov is not NULL it
 * receives the covariance of the values from the Jacobian at that point, scaled by
 * sigma^2 (given) or by the residual variance rss / (n - k). */
static int joint_fit(search *S, rw_effect_set *set, int max_iter, const set_eval **out, gsl_matrix *cov)
{
    joint_ctx jc = {.S = S, .set = *set, .weight = S->sigma > 0 ? 1.0 / S->sigma : 1.0, .rc = 0};
    for (size_t j = 0; j < set->n; j++)
        if (set->e[j]->kind == RW_EFFECT_CONTINUOUS)
            jc.idx[jc.np++] = j;
    size_t n = S->n, k = jc.np;
    if (n <= set->n)
        return RW_ERROR(RW_EINPUT, "%zu measured values cannot fit %zu effects", n, set->n);
    const set_eval *start;
    RW_CHECK(eval_set(S, set, &start));
    *out = start;
    if (k == 0)
        return 0; /* switches only: nothing to fit */
    double base_rms = isfinite(start->gap.rms) ? start->gap.rms : 1.0;
    jc.fail_res = 10.0 * (base_rms > 0 ? base_rms : 1.0) * jc.weight;
    gsl_multifit_nlinear_fdf fdf = {.f = joint_f, .df = joint_df, .fvv = NULL, .n = n, .p = k, .params = &jc};
    gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
    gsl_multifit_nlinear_workspace *w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, n, k);
    gsl_vector *x = gsl_vector_alloc(k);
    gsl_matrix *Jc = gsl_matrix_alloc(n, k);
    int rc = 0;
    if (!w || !x || !Jc) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    for (size_t j = 0; j < k; j++) {
        const rw_effect *e = set->e[jc.idx[j]];
        gsl_vector_set(x, j, (set->value[jc.idx[j]] - e->lo) / (e->hi - e->lo));
    }
    if (max_iter > 0) {
        gsl_multifit_nlinear_init(x, &fdf, w);
        int info = 0;
        int st = gsl_multifit_nlinear_driver((size_t)max_iter, 1e-3, 1e-8, 1e-8, NULL, NULL, &info, w);
        if (jc.rc < 0) {
            rc = jc.rc;
            goto cleanup;
        }
        if (st != GSL_SUCCESS && st != GSL_EMAXITER && st != GSL_ENOPROG)
            rw_log_warn("diagnose: joint fit: %s", gsl_strerror(st));
    }
    /* the best point evaluated along the way (the trust region may end elsewhere) */
    const set_eval *best = start;
    for (size_t i = 0; i < S->nmemo; i++) {
        const set_eval *ev = &S->memo[i];
        int same_effects = ev->set.n == set->n;
        for (size_t j = 0; same_effects && j < set->n; j++)
            same_effects = ev->set.e[j] == set->e[j] &&
                           (set->e[j]->kind == RW_EFFECT_CONTINUOUS || ev->set.value[j] == set->value[j]);
        if (same_effects && ev->rss < best->rss)
            best = ev;
    }
    *set = best->set;
    *out = best;
    if (cov) {
        for (size_t j = 0; j < k; j++) {
            const rw_effect *e = set->e[jc.idx[j]];
            gsl_vector_set(x, j, (set->value[jc.idx[j]] - e->lo) / (e->hi - e->lo));
        }
        if (joint_df(x, &jc, Jc) != GSL_SUCCESS) {
            rc = jc.rc < 0 ? jc.rc : RW_ERROR(RW_EINTERNAL, "diagnose: Jacobian of the fit");
            goto cleanup;
        }
        gsl_matrix *cu = gsl_matrix_alloc(k, k);
        if (!cu) {
            rc = RW_ERROR(RW_ENOMEM, "out of memory");
            goto cleanup;
        }
        gsl_multifit_nlinear_covar(Jc, 0.0, cu);
        double s2 = S->sigma > 0 ? 1.0 : best->rss / (double)(n - k);
        /* cov over every effect of the set; a switch has none */
        gsl_matrix_set_zero(cov);
        for (size_t a = 0; a < k; a++)
            for (size_t b = 0; b < k; b++) {
                const rw_effect *ea = set->e[jc.idx[a]], *eb = set->e[jc.idx[b]];
                gsl_matrix_set(cov, jc.idx[a], jc.idx[b],
                               gsl_matrix_get(cu, a, b) * s2 * (ea->hi - ea->lo) * (eb->hi - eb->lo));
            }
        gsl_matrix_free(cu);
    }
cleanup:
    gsl_multifit_nlinear_free(w);
    gsl_vector_free(x);
    gsl_matrix_free(Jc);
    return rc;
}

/* Residual sum of squares of `cur` plus the candidate's own change of the model
 * from the base at its screening point p (first-order screening of a further
 * effect: the effects' changes are taken as additive). */
static double additive_rss(const search *S, const set_eval *cur, const set_eval *base, const set_eval *cand)
{
    double rss = 0;
    for (size_t i = 0; i < S->n; i++) {
        double r = cur->res[i] - (base->res[i] - cand->res[i]);
        if (!isfinite(r))
            return RUN_FAILED_RSS;
        rss += r * r;
    }
    return rss;
}

/* Intervals and correlations of the named effects from their covariance. */
static void named_uncertainty(rw_diagnose_result *out, const gsl_matrix *cov, size_t n)
{
    size_t k = out->named.n;
    double t = out->noise_given ? gsl_cdf_ugaussian_Pinv(0.975)
                                : gsl_cdf_tdist_Pinv(0.975, (double)(n > k ? n - k : 1));
    out->confounded = 0;
    for (size_t a = 0; a < k; a++) {
        const rw_effect *e = out->named.e[a];
        double se = sqrt(fabs(gsl_matrix_get(cov, a, a)));
        out->std_err[a] = se;
        out->ci_lo[a] = fmax(e->lo, out->named.value[a] - t * se);
        out->ci_hi[a] = fmin(e->hi, out->named.value[a] + t * se);
        for (size_t b = 0; b < k; b++) {
            double sb = sqrt(fabs(gsl_matrix_get(cov, b, b)));
            out->corr[a][b] = se > 0 && sb > 0 ? gsl_matrix_get(cov, a, b) / (se * sb) : (a == b ? 1.0 : 0.0);
            if (a != b && fabs(out->corr[a][b]) > 0.9)
                out->confounded = 1;
        }
    }
}

/* The point of the smallest RSS so far. */
static int best_point(const cand_work *w)
{
    return (int)rw_index_of_min(w->rss, (size_t)w->npts);
}

/* Vertex of the parabola through three points; ok = 0 when it is not convex. */
static double parabola_min(double x0, double f0, double x1, double f1, double x2, double f2, int *ok)
{
    double d01 = (f1 - f0) / (x1 - x0), d12 = (f2 - f1) / (x2 - x1);
    double c2 = (d12 - d01) / (x2 - x0);
    *ok = 0;
    if (!(c2 > 0) || !isfinite(c2))
        return x1;
    *ok = 1;
    /* f = f0 + d01 (x - x0) + c2 (x - x0)(x - x1): f' = 0 */
    return 0.5 * (x0 + x1) - d01 / (2.0 * c2);
}

typedef struct brent_ctx {
    search *S;
    cand_work *w;
    const rw_effect *e;
} brent_ctx;

static int brent_f(void *arg, double p, double *r)
{
    brent_ctx *b = arg;
    return eval_point(b->S, b->w, b->e, p, r);
}

/* Screening points of a candidate: a quarter and three quarters of the range (the
 * base run is a third point when the effect's family contains the base model). */
static int screening_points(const rw_effect *e, double *pts)
{
    if (e->kind == RW_EFFECT_SWITCH) {
        pts[0] = 1.0;
        return 1;
    }
    pts[0] = e->lo + 0.25 * (e->hi - e->lo);
    pts[1] = e->lo + 0.75 * (e->hi - e->lo);
    return 2;
}

static int family_has_base(const rw_effect *e)
{
    /* friction, lubrication and traction move a value the base already has; a
       flange-tip length -> 0 tends to the base; the usfd_hr_temp laws change the law */
    return strcmp(e->name, "friction_level") == 0 || strcmp(e->name, "flange_lubrication") == 0 ||
           strcmp(e->name, "traction_braking") == 0;
}

static int fit_candidate(search *S, rw_diagnose_candidate *cd, cand_work *w)
{
    const rw_effect *e = cd->effect;
    double lo = e->lo, hi = e->hi, tol = 0.02 * (hi - lo);
    if (e->kind == RW_EFFECT_SWITCH)
        return 0;
    int budget = 4;
    for (int it = 0; it < budget; it++) {
        /* sort the points by parameter */
        for (int i = 1; i < w->npts; i++)
            for (int j = i; j > 0 && w->p[j] < w->p[j - 1]; j--) {
                double tp = w->p[j], tr = w->rss[j];
                rw_gap tg = w->gap[j];
                const set_eval *te = w->ev[j];
                w->p[j] = w->p[j - 1];
                w->rss[j] = w->rss[j - 1];
                w->gap[j] = w->gap[j - 1];
                w->ev[j] = w->ev[j - 1];
                w->p[j - 1] = tp;
                w->rss[j - 1] = tr;
                w->gap[j - 1] = tg;
                w->ev[j - 1] = te;
            }
        int b = best_point(w);
        double next;
        if (b > 0 && b < w->npts - 1) {
            /* bracketed: Brent from here */
            double a = w->p[b - 1], m = w->p[b], c = w->p[b + 1];
            if (c - a <= 2 * tol)
                break;
            brent_ctx bc = {S, w, e};
            const double xs[3] = {a, m, c}, fs[3] = {w->rss[b - 1], w->rss[b], w->rss[b + 1]};
            rw_bracket_tol bt = {.xabs = tol, .max_iter = budget - it};
            RW_CHECK(rw_min_brent(brent_f, &bc, xs, fs, &bt, NULL, NULL));
            break;
        }
        if (w->npts >= 2) {
            int ok = 0;
            if (w->npts >= 3) {
                int i0 = b == 0 ? 0 : w->npts - 3;
                next = parabola_min(w->p[i0], w->rss[i0], w->p[i0 + 1], w->rss[i0 + 1], w->p[i0 + 2],
                                    w->rss[i0 + 2], &ok);
            }
            if (!ok) {
                /* step beyond the best end by the spacing of its neighbour */
                int nb = b == 0 ? 1 : w->npts - 2;
                next = w->p[b] + (w->p[b] - w->p[nb]);
            }
        } else {
            next = w->p[0] > 0.5 * (lo + hi) ? lo + 0.2 * (hi - lo) : lo + 0.8 * (hi - lo);
        }
        /* stay in range and on the open side of the best point */
        if (b == 0 && next > w->p[0])
            next = 0.5 * (lo + w->p[0]);
        if (b == w->npts - 1 && next < w->p[b])
            next = 0.5 * (hi + w->p[b]);
        if (next < lo)
            next = lo;
        if (next > hi)
            next = hi;
        int seen = 0;
        for (int i = 0; i < w->npts; i++)
            seen |= fabs(w->p[i] - next) <= 0.5 * tol;
        if (seen)
            break; /* the best point is at the range end */
        double r;
        RW_CHECK(eval_point(S, w, e, next, &r));
    }
    return 0;
}

static int cand_rank_cmp(const void *a, const void *b)
{
    const rw_diagnose_candidate *x = a, *y = b;
    int xa = x->status <= RW_CAND_SCREENED, ya = y->status <= RW_CAND_SCREENED;
    if (xa != ya)
        return ya - xa;
    if (!xa)
        return (int)x->status - (int)y->status;
    return (x->delta_aicc < y->delta_aicc) - (x->delta_aicc > y->delta_aicc);
}

static int in_list(const char *list, const char *name)
{
    if (!list || !*list)
        return 1;
    size_t n = strlen(name);
    for (const char *p = list; *p;) {
        const char *q = strchr(p, ',');
        size_t len = q ? (size_t)(q - p) : strlen(p);
        if (len == n && strncmp(p, name, n) == 0)
            return 1;
        if (!q)
            break;
        p = q + 1;
    }
    return 0;
}

static void score(search *S, rw_diagnose_candidate *cd, double aicc0)
{
    cd->rms = sqrt(cd->rss / (double)S->n);
    cd->aicc = rw_diagnose_aicc(cd->rss, S->n, 1, S->sigma);
    cd->delta_aicc = aicc0 - cd->aicc;
}

/* Corrected configuration: the base file plus the recorded overrides (docs/diagnose.md). */
static int write_corrected(const char *path, const rw_diagnose_options *opt, const rw_effect_set *named,
                           const rw_effect_overrides *eo)
{
    rw_atomic_file f;
    memset(&f, 0, sizeof f);
    RW_CHECK(rw_atomic_open(&f, path));
    FILE *fp = f.fp;
    fprintf(fp, "# Corrected configuration from railwear diagnose: the base case plus the fitted effects.\n");
    fprintf(fp, "# It records overrides; run it as\n#   railwear %s", opt->config_path);
    for (size_t i = 0; i < opt->n_overrides; i++)
        fprintf(fp, " --set %s=%s", opt->overrides[i].path, opt->overrides[i].value);
    for (size_t i = 0; i < eo->n; i++)
        fprintf(fp, " --set %s=%s", eo->path[i], eo->value[i]);
    fprintf(fp, "\nbase: \"%s\"\neffects:\n", opt->config_path);
    for (size_t k = 0; k < named->n; k++)
        fprintf(fp, "  - %s\n", named->e[k]->name);
    fprintf(fp, "fitted:\n");
    for (size_t k = 0; k < named->n; k++)
        fprintf(fp, "  %s: %.6g\n", named->e[k]->param, named->value[k]);
    fprintf(fp, "set:\n");
    for (size_t i = 0; i < opt->n_overrides; i++)
        fprintf(fp, "  - \"%s=%s\"\n", opt->overrides[i].path, opt->overrides[i].value);
    for (size_t i = 0; i < eo->n; i++)
        fprintf(fp, "  - \"%s=%s\"\n", eo->path[i], eo->value[i]);
    return rw_atomic_commit(&f);
}

/* Read the `set:` list of a corrected configuration back (the rerun uses the file). */
static int read_corrected(const char *path, char storage[][1100], rw_cfg_override *ovr, size_t max, size_t *n)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return RW_ERROR(RW_EIO, "%s: %s", path, strerror(errno));
    char line[1200];
    int in_set = 0, rc = 0;
    *n = 0;
    while (fgets(line, sizeof line, fp)) {
        if (strncmp(line, "set:", 4) == 0) {
            in_set = 1;
            continue;
        }
        if (!in_set || strncmp(line, "  - \"", 5) != 0)
            continue;
        char *q = strrchr(line + 5, '"');
        if (!q || *n >= max) {
            rc = RW_ERROR(RW_EINPUT, "%s: bad set line", path);
            break;
        }
        *q = '\0';
        rc = rw_cfg_parse_override(line + 5, &ovr[*n], storage[*n], 1100);
        if (rc < 0)
            break;
        (*n)++;
    }
    fclose(fp);
    return rc;
}

static int write_figure(const char *png, const rw_measured *m, const rw_gap *g, const rw_model_series *before,
                        const rw_model_series *after, const char *title)
{
    rw_fig_refdim q[RW_FIG_REFDIMS_MAX];
    static char names[RW_FIG_REFDIMS_MAX][96];
    int nq = 0;
    /* the quantities with the largest gap of the base model: up to 3, each before and after */
    int order[RW_DQ_COUNT], no = 0;
    for (int k = 0; k < RW_DQ_COUNT; k++)
        if (m->value[k] && g->n_q[k] > 0)
            order[no++] = k;
    for (int i = 1; i < no; i++)
        for (int j = i; j > 0 && g->rms_q[order[j]] > g->rms_q[order[j - 1]]; j--) {
            int t = order[j];
            order[j] = order[j - 1];
            order[j - 1] = t;
        }
    if (no > 3)
        no = 3;
    for (int pass = 0; pass < 2; pass++)
        for (int i = 0; i < no; i++) {
            const rw_model_series *s = pass == 0 ? before : after;
            if (!s)
                continue;
            int k = order[i];
            snprintf(names[nq], sizeof names[nq], "%s %s", q_names[k], pass == 0 ? "(base model)" : "(corrected)");
            q[nq] = (rw_fig_refdim){.name = names[nq], .unit = "mm", .n_sim = (int)s->n,
                                    .sim_mileage_km = s->mileage_km, .sim_value = s->value[k], .n_meas = (int)m->n,
                                    .meas_mileage_km = m->mileage_km, .meas_value = m->value[k], .meas_err = NULL,
                                    .limit_lo = NAN, .limit_hi = NAN};
            nq++;
        }
    if (nq == 0)
        return 0;
    rw_fig_refdims_data d = {.n_quantities = nq, .q = q, .title = title, .width_px = 1200, .height_px = 800};
    return rw_figure_refdims(png, &d);
}

static void add_base_point(cand_work *w, double base, const set_eval *base_ev)
{
    for (int i = 0; i < w->npts; i++)
        if (fabs(w->p[i] - base) < 1e-12)
            return;
    if (w->npts >= MAX_EVALS)
        return;
    w->p[w->npts] = base;
    w->rss[w->npts] = base_ev->rss;
    w->gap[w->npts] = base_ev->gap;
    w->ev[w->npts] = base_ev;
    w->npts++;
}

static void take_best(rw_diagnose_candidate *cd, const cand_work *w)
{
    int b = best_point(w);
    cd->value = w->p[b];
    cd->rss = w->rss[b];
    cd->gap = w->gap[b];
    cd->runs = w->npts;
}

/* The measured values up to the base model's last mileage: the ones the search compares. */
static int measured_within(rw_measured *out, const rw_measured *m, double end_km)
{
    int qs[RW_DQ_COUNT];
    size_t nq = 0, n = 0;
    for (int q = 0; q < RW_DQ_COUNT; q++)
        if (m->value[q])
            qs[nq++] = q;
    while (n < m->n && m->mileage_km[n] <= end_km + 1e-9)
        n++;
    RW_CHECK(rw_measured_alloc(out, n, qs, nq));
    snprintf(out->name, sizeof out->name, "%s", m->name);
    for (size_t r = 0; r < n; r++) {
        out->mileage_km[r] = m->mileage_km[r];
        out->line[r] = m->line[r];
        for (size_t k = 0; k < nq; k++)
            out->value[qs[k]][r] = m->value[qs[k]][r];
    }
    return 0;
}

static int in_set(const rw_effect_set *s, const rw_effect *e)
{
    for (size_t k = 0; k < s->n; k++)
        if (s->e[k] == e)
            return 1;
    return 0;
}

/* Screening and one-dimensional fits of every candidate against the base (round 1). */
static int screen_candidates(search *S, rw_diagnose_result *out, cand_work *work, const set_eval *base_ev)
{
    const rw_diagnose_options *opt = S->opt;
    size_t ne = out->ncand;
    for (size_t i = 0; i < ne; i++) {
        rw_diagnose_candidate *cd = &out->cand[i];
        const rw_effect *e = rw_effects_get(i);
        cd->effect = e;
        cd->slot = (int)i;
        cd->value = cd->rss = cd->rms = cd->aicc = cd->delta_aicc = NAN;
        cd->base_value = rw_effect_base_value(e, S->c);
        int st = rw_effect_state(e, S->c, cd->note, sizeof cd->note);
        if (st < 0) {
            cd->status = RW_CAND_NOT_APPLICABLE;
            continue;
        }
        if (st > 0) {
            cd->status = RW_CAND_PRESENT;
            continue;
        }
        if (!in_list(opt->only, e->name)) {
            cd->status = RW_CAND_EXCLUDED;
            snprintf(cd->note, sizeof cd->note, "left out (--only)");
            continue;
        }
        if (family_has_base(e) && cd->base_value >= e->lo && cd->base_value <= e->hi)
            add_base_point(&work[i], cd->base_value, base_ev);
        double pts[2];
        int np = screening_points(e, pts);
        int failed = 0;
        for (int k = 0; k < np; k++) {
            double r;
            RW_CHECK(eval_point(S, &work[i], e, pts[k], &r));
            failed += work[i].rss[work[i].npts - 1] >= RUN_FAILED_RSS;
        }
        if (failed)
            snprintf(cd->note, sizeof cd->note, "%d screening run(s) failed", failed);
        if (work[i].npts == 0 || failed == np) {
            cd->status = RW_CAND_FAILED;
            snprintf(cd->note, sizeof cd->note, "every screening run failed");
            continue;
        }
        cd->status = RW_CAND_SCREENED;
        take_best(cd, &work[i]);
        score(S, cd, out->aicc_before);
    }
    /* fit the best screened candidates */
    for (int f = 0; f < (opt->max_fits > 0 ? opt->max_fits : 1); f++) {
        int best = -1;
        for (size_t i = 0; i < ne; i++)
            if (out->cand[i].status == RW_CAND_SCREENED &&
                (best < 0 || out->cand[i].delta_aicc > out->cand[best].delta_aicc))
                best = (int)i;
        if (best < 0)
            break;
        rw_diagnose_candidate *cd = &out->cand[best];
        int before_fail = S->failed_runs;
        int frc = fit_candidate(S, cd, &work[best]);
        if (frc == RW_EINTERRUPT || frc == RW_ENOMEM)
            return frc;
        if (frc < 0)
            rw_log_warn("diagnose: fit of %s: %s", cd->effect->name, rw_error_message());
        if (S->failed_runs > before_fail)
            snprintf(cd->note, sizeof cd->note, "the model failed at %d value(s) tried in the fit",
                     S->failed_runs - before_fail);
        cd->status = RW_CAND_FITTED;
        take_best(cd, &work[best]);
        score(S, cd, out->aicc_before);
    }
    qsort(out->cand, ne, sizeof out->cand[0], cand_rank_cmp);
    if (out->cand[0].status <= RW_CAND_SCREENED) {
        if (out->cand[0].delta_aicc >= opt->threshold)
            out->winner = 0;
        if (ne > 1 && out->cand[1].status <= RW_CAND_SCREENED) {
            out->runner_up = 1;
            out->ambiguous = out->winner == 0 && out->cand[1].delta_aicc >= out->cand[0].delta_aicc - 2.0;
        }
    }
    return 0;
}

/* Forward selection from the round-1 winner: screen every further candidate to first
 * order (its own change of the model added to the current residuals), fit the best
 * jointly with the effects already named, keep it when it lowers the AICc by the
 * threshold; then the covariance of the named values at the final point. */
static int forward_select(search *S, rw_diagnose_result *out, const cand_work *work, const set_eval *base_ev,
                          gsl_matrix **cov_out)
{
    const rw_diagnose_options *opt = S->opt;
    rw_diagnose_candidate *w0 = &out->cand[0];
    out->named = set_plus(NULL, w0->effect, w0->value);
    out->delta_aicc_step[0] = w0->delta_aicc;
    const set_eval *cur;
    RW_CHECK(eval_set(S, &out->named, &cur));
    double aicc_cur = w0->aicc;
    int max_eff = opt->max_effects < 1 ? 1 : (opt->max_effects > RW_DIAGNOSE_MAX_EFFECTS ? RW_DIAGNOSE_MAX_EFFECTS
                                                                                        : opt->max_effects);
    snprintf(out->stop_reason, sizeof out->stop_reason, "the limit of %d effect(s) (--max-effects)", max_eff);
    while ((int)out->named.n < max_eff) {
        int best = -1;
        double best_rss = INFINITY, best_p = NAN;
        for (size_t i = 0; i < out->ncand; i++) {
            const rw_diagnose_candidate *cd = &out->cand[i];
            if (cd->status > RW_CAND_SCREENED || in_set(&out->named, cd->effect))
                continue;
            const cand_work *wk = &work[cd->slot];
            for (int p = 0; p < wk->npts; p++) {
                if (wk->ev[p] == base_ev)
                    continue;
                double r = additive_rss(S, cur, base_ev, wk->ev[p]);
                if (r < best_rss) {
                    best_rss = r;
                    best = (int)i;
                    best_p = wk->p[p];
                }
            }
        }
        if (best < 0) {
            snprintf(out->stop_reason, sizeof out->stop_reason, "no candidate left to add");
            break;
        }
        const rw_effect *e = out->cand[best].effect;
        int k1 = (int)out->named.n + 1;
        double approx = aicc_cur - rw_diagnose_aicc(best_rss, S->n, k1, S->sigma);
        if (!(approx >= 0.5 * opt->threshold)) {
            snprintf(out->stop_reason, sizeof out->stop_reason,
                     "no further effect earns its parameter: the best, %s, would lower the AICc by about %.1f "
                     "(first-order screening; threshold %.0f)", e->name, approx, opt->threshold);
            break;
        }
        /* its own value with the named effects held, then all of them jointly */
        cand_work w2;
        memset(&w2, 0, sizeof w2);
        rw_diagnose_candidate cd = out->cand[best];
        S->held = &out->named;
        if (family_has_base(e) && cd.base_value >= e->lo && cd.base_value <= e->hi)
            add_base_point(&w2, cd.base_value, cur);
        double pts[2], r;
        int np = screening_points(e, pts), frc = 0;
        for (int q = 0; q < np && frc == 0; q++)
            frc = eval_point(S, &w2, e, pts[q], &r);
        if (frc == 0 && fabs(best_p - pts[0]) > 1e-12 && (np < 2 || fabs(best_p - pts[1]) > 1e-12))
            frc = eval_point(S, &w2, e, best_p, &r);
        if (frc == 0)
            frc = fit_candidate(S, &cd, &w2);
        S->held = NULL;
        RW_CHECK(frc);
        rw_effect_set trial = set_plus(&out->named, e, w2.p[best_point(&w2)]);
        const set_eval *fit;
        rw_log_info("diagnose: joint fit of %zu effects, adding %s", trial.n, e->name);
        RW_CHECK(joint_fit(S, &trial, JOINT_MAX_ITER, &fit, NULL));
        double drop = aicc_cur - rw_diagnose_aicc(fit->rss, S->n, (int)trial.n, S->sigma);
        if (!(drop >= opt->threshold)) {
            snprintf(out->stop_reason, sizeof out->stop_reason,
                     "no further effect earns its parameter: the best, %s, fitted jointly lowers the AICc by %.1f "
                     "(threshold %.0f)", e->name, drop, opt->threshold);
            break;
        }
        out->named = trial;
        out->delta_aicc_step[trial.n - 1] = drop;
        aicc_cur -= drop;
        cur = fit;
    }
    size_t k = out->named.n;
    gsl_matrix *cov = gsl_matrix_alloc(k, k);
    if (!cov)
        return RW_ERROR(RW_ENOMEM, "out of memory");
    *cov_out = cov;
    RW_CHECK(joint_fit(S, &out->named, 0, &cur, cov));
    out->aicc_named = rw_diagnose_aicc(cur->rss, S->n, (int)k, S->sigma);
    out->n_named = (int)k;
    if (!out->noise_given)
        out->noise = S->n > k ? sqrt(cur->rss / (double)(S->n - k)) : NAN;
    named_uncertainty(out, cov, S->n);
    return 0;
}

/* corrected.yaml of the named effects, and its rerun against every measured value */
static int rerun_corrected(search *S, rw_diagnose_result *out, const rw_measured *m_all, rw_model_series *after)
{
    static rw_effect_overrides eo;
    static char set_storage[RW_MAX_OVERRIDES][1100];
    static rw_cfg_override set_ovr[RW_MAX_OVERRIDES];
    const rw_diagnose_options *opt = S->opt;
    memset(&eo, 0, sizeof eo);
    for (size_t k = 0; k < out->named.n; k++)
        RW_CHECK(rw_effect_overrides_for(&eo, out->named.e[k], S->c, out->named.value[k]));
    snprintf(out->corrected_path, sizeof out->corrected_path, "%s/corrected.yaml", opt->out_dir);
    RW_CHECK(write_corrected(out->corrected_path, opt, &out->named, &eo));
    /* rerun from the written file: its recorded overrides on the base case */
    size_t nset = 0;
    RW_CHECK(read_corrected(out->corrected_path, set_storage, set_ovr, RW_MAX_OVERRIDES, &nset));
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/runs/corrected", opt->out_dir);
    rw_log_info("diagnose: rerun of the corrected configuration");
    rw_model_spec spec = S->spec;
    spec.overrides = set_ovr;
    spec.n_overrides = nset;
    RW_CHECK(rw_diagnose_model_run(after, &spec, NULL, dir));
    S->runs++;
    return rw_diagnose_gap(&out->gap_after, m_all, after);
}

static int write_outputs(const rw_diagnose_result *out, const rw_diagnose_options *opt, const rw_measured *m)
{
    char path[4096];
    rw_atomic_file f;
    snprintf(path, sizeof path, "%s/report.md", opt->out_dir);
    memset(&f, 0, sizeof f);
    RW_CHECK(rw_atomic_open(&f, path));
    RW_CHECK(rw_atomic_finish(&f, rw_diagnose_write_report(f.fp, out, m)));
    snprintf(path, sizeof path, "%s/diagnose.json", opt->out_dir);
    memset(&f, 0, sizeof f);
    RW_CHECK(rw_atomic_open(&f, path));
    return rw_atomic_finish(&f, rw_diagnose_write_json(f.fp, out));
}

/* The search over the case c, with the model spec of the options. */
static search *search_new(const rw_diagnose_options *opt, const rw_case *c, const rw_measured *m_all,
                          const char *wheel)
{
    search *S = calloc(1, sizeof *S);
    if (!S) {
        RW_ERROR(RW_ENOMEM, "out of memory");
        return NULL;
    }
    S->opt = opt;
    S->c = c;
    S->sigma = opt->noise > 0 ? opt->noise : 0.0;
    S->spec = (rw_model_spec){.config_path = opt->config_path, .overrides = opt->overrides,
                              .n_overrides = opt->n_overrides, .wheel = wheel, .rail_step = opt->rail_step,
                              .threads = opt->threads, .cache_dir = opt->cache_dir,
                              .until_km = m_all->n ? m_all->mileage_km[m_all->n - 1] : 0,
                              .max_wheel_steps = opt->max_wheel_steps > 0 ? opt->max_wheel_steps : 40};
    return S;
}

/* The base model, as far as the measurements reach: its gap, the measured values it
 * reaches (*m), their evaluation, and the score to beat. */
static int base_stage(search *S, rw_diagnose_result *out, rw_measured *m, const rw_measured *m_all,
                      rw_model_series *base, const set_eval **base_ev)
{
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/runs/00_base", S->opt->out_dir);
    rw_log_info("diagnose: base model run to %.0f km", S->spec.until_km);
    RW_CHECK(rw_diagnose_model_run(base, &S->spec, NULL, dir));
    S->runs++;
    RW_CHECK(rw_diagnose_gap(&out->gap_before, m_all, base));
    if (out->gap_before.n_beyond > 0)
        rw_log_warn("diagnose: the model reaches %.0f km of the measured %.0f km (the cap of %d wheel steps, "
                    "--max-wheel-steps): %zu measured value(s) beyond it are not compared",
                    out->gap_before.model_end_km, S->spec.until_km, S->spec.max_wheel_steps,
                    out->gap_before.n_beyond);
    RW_CHECK(measured_within(m, m_all, out->gap_before.model_end_km));
    if (m->n == 0 || !(m->mileage_km[m->n - 1] > 0)) {
        /* only the new wheel compared: a difference of profiles, not of wear */
        size_t first = m->n;
        return RW_ERROR(RW_EINPUT, "%s: the model ran to %.0f km (the cap of %d wheel steps, --max-wheel-steps), "
                        "short of the first measurement after new at %.0f km: no worn value to compare",
                        m_all->name, out->gap_before.model_end_km, S->spec.max_wheel_steps,
                        first < m_all->n ? m_all->mileage_km[first] : S->spec.until_km);
    }
    S->m = m;
    S->n = out->gap_before.n;
    RW_CHECK(memo_store(S, NULL, base, base_ev));
    out->n_points = S->n;
    out->noise_given = S->opt->noise > 0;
    out->noise = S->opt->noise;
    out->threshold = S->opt->threshold;
    out->aicc_before = rw_diagnose_aicc(out->gap_before.rss, S->n, 0, S->sigma);
    rw_diagnose_signature(&out->sig_before, &out->gap_before);
    if (!isfinite(out->aicc_before))
        return RW_ERROR(RW_EINPUT, "%s: %zu measured values are too few to fit and score an effect", m->name, S->n);
    return 0;
}

/* diagnose.png: measured against the model before and after the named effects (a
 * figure that fails is a warning, not an error). */
static void diagnose_figure(rw_diagnose_result *out, const rw_diagnose_options *opt, const rw_measured *m_all,
                            const rw_model_series *base, const rw_model_series *after)
{
    snprintf(out->figure_path, sizeof out->figure_path, "%s/diagnose.png", opt->out_dir);
    char title[512], names[160];
    size_t len = 0;
    names[0] = '\0';
    for (size_t k = 0; k < out->named.n && len < sizeof names; k++)
        len += (size_t)snprintf(names + len, sizeof names - len, "%s%s", k ? " + " : "", out->named.e[k]->name);
    snprintf(title, sizeof title, "%s: measured vs model before and after %s", out->case_name,
             out->named.n ? names : "(no effect named)");
    int frc = write_figure(out->figure_path, m_all, &out->gap_before, base, out->named.n ? after : NULL, title);
    if (frc < 0) {
        rw_log_warn("diagnose: figure: %s", rw_error_message());
        out->figure_path[0] = '\0';
    }
}

int rw_diagnose_run(rw_diagnose_result *out, const rw_diagnose_options *opt)
{
    rw_measured m_all, m;
    rw_case c;
    rw_model_series base, after;
    search *S = NULL;
    cand_work *work = NULL;
    gsl_matrix *cov = NULL;
    int rc = 0;
    memset(out, 0, sizeof *out);
    memset(&m_all, 0, sizeof m_all);
    memset(&m, 0, sizeof m);
    memset(&c, 0, sizeof c);
    memset(&base, 0, sizeof base);
    memset(&after, 0, sizeof after);
    out->winner = out->runner_up = -1;
    double t0 = rw_wall_time();
    if (!opt->config_path || !opt->measured_path || !opt->out_dir)
        return RW_ERROR(RW_EUSAGE, "diagnose needs a configuration, a measured file and an output directory");
    RW_TRY(rw_measured_load(&m_all, opt->measured_path));
    RW_TRY(rw_case_load(opt->config_path, opt->overrides, opt->n_overrides, &c));
    RW_TRY(rw_mkdir_p(opt->out_dir));
    snprintf(out->case_name, sizeof out->case_name, "%s", c.name ? c.name : opt->config_path);
    snprintf(out->wheel, sizeof out->wheel, "%s", opt->wheel ? opt->wheel : c.campaign.report_wheel);
    if (!(S = search_new(opt, &c, &m_all, out->wheel))) {
        rc = RW_ENOMEM;
        goto cleanup;
    }
    const set_eval *base_ev;
    RW_TRY(base_stage(S, out, &m, &m_all, &base, &base_ev));

    size_t ne = rw_effects_count();
    out->ncand = ne > RW_DIAGNOSE_MAX_CAND ? RW_DIAGNOSE_MAX_CAND : ne;
    work = calloc(out->ncand, sizeof *work);
    if (!work) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    RW_TRY(screen_candidates(S, out, work, base_ev));
    if (out->winner == 0) {
        RW_TRY(forward_select(S, out, work, base_ev, &cov));
        RW_TRY(rerun_corrected(S, out, &m_all, &after));
    } else {
        out->gap_after = out->gap_before;
        if (!out->noise_given)
            out->noise = S->n > 0 ? sqrt(out->gap_before.rss / (double)S->n) : NAN;
        snprintf(out->stop_reason, sizeof out->stop_reason, "no candidate earns its parameter");
    }
    rw_diagnose_signature(&out->sig_after, &out->gap_after);
    diagnose_figure(out, opt, &m_all, &base, &after);
    out->runs = S->runs;
    out->wall_s = rw_wall_time() - t0;
    RW_TRY(write_outputs(out, opt, &m_all));
cleanup:
    free(work);
    if (S)
        search_free(S);
    free(S);
    gsl_matrix_free(cov);
    rw_model_series_free(&base);
    rw_model_series_free(&after);
    rw_measured_free(&m);
    rw_measured_free(&m_all);
    rw_case_free(&c);
    rw_registry_clear();
    return rc;
}

/* ---- output ------------------------------------------------------------------------------ */

static const char *status_name(rw_cand_status s)
{
    static const char *const n[] = {"fitted", "screened", "present", "not_applicable", "unavailable", "excluded",
                                    "failed"};
    return (unsigned)s < 7 ? n[s] : "?";
}

static void json_gap(rw_json *j, const char *key, const rw_gap *g)
{
    rw_json_key(j, key);
    rw_json_begin_object(j);
    rw_json_kv_number(j, "rms_mm", g->rms);
    rw_json_kv_int(j, "n", (long long)g->n);
    rw_json_key(j, "per_quantity");
    rw_json_begin_object(j);
    for (int q = 0; q < RW_DQ_COUNT; q++) {
        if (g->n_q[q] == 0)
            continue;
        rw_json_key(j, q_names[q]);
        rw_json_begin_object(j);
        rw_json_kv_string(j, "zone", q_zones[q]);
        rw_json_kv_number(j, "rms_mm", g->rms_q[q]);
        rw_json_kv_number(j, "mean_mm", g->mean_q[q]);
        rw_json_kv_number(j, "trend_mm_per_1000km", g->trend_q[q]);
        rw_json_end_object(j);
    }
    rw_json_end_object(j);
    rw_json_end_object(j);
}

int rw_diagnose_write_json(FILE *fp, const rw_diagnose_result *r)
{
    rw_json j;
    rw_json_init(&j, fp, 2);
    rw_json_begin_object(&j);
    rw_json_kv_string(&j, "case", r->case_name);
    rw_json_kv_string(&j, "wheel", r->wheel);
    const rw_effect_set *nm = &r->named;
    rw_json_kv_string(&j, "named_effect", nm->n ? nm->e[0]->name : NULL);
    rw_json_key(&j, "named_effects");
    rw_json_begin_array(&j);
    for (size_t k = 0; k < nm->n; k++)
        rw_json_string(&j, nm->e[k]->name);
    rw_json_end_array(&j);
    rw_json_key(&j, "fitted");
    rw_json_begin_object(&j);
    for (size_t k = 0; k < nm->n; k++)
        rw_json_kv_number(&j, nm->e[k]->param, nm->value[k]);
    rw_json_end_object(&j);
    rw_json_key(&j, "interval_95");
    rw_json_begin_object(&j);
    for (size_t k = 0; k < nm->n; k++) {
        rw_json_key(&j, nm->e[k]->param);
        rw_json_begin_array(&j);
        rw_json_number(&j, r->ci_lo[k]);
        rw_json_number(&j, r->ci_hi[k]);
        rw_json_end_array(&j);
    }
    rw_json_end_object(&j);
    rw_json_key(&j, "std_error");
    rw_json_begin_object(&j);
    for (size_t k = 0; k < nm->n; k++)
        rw_json_kv_number(&j, nm->e[k]->param, r->std_err[k]);
    rw_json_end_object(&j);
    rw_json_key(&j, "correlation");
    rw_json_begin_array(&j);
    for (size_t a = 0; a < nm->n; a++) {
        rw_json_begin_array(&j);
        for (size_t b = 0; b < nm->n; b++)
            rw_json_number(&j, r->corr[a][b]);
        rw_json_end_array(&j);
    }
    rw_json_end_array(&j);
    rw_json_kv_bool(&j, "confounded", r->confounded);
    rw_json_kv_string(&j, "selection_stop", r->stop_reason);
    rw_json_kv_number(&j, "model_end_km", r->gap_before.model_end_km);
    rw_json_kv_int(&j, "measured_beyond_model", (long long)r->gap_before.n_beyond);
    rw_json_kv_number(&j, "gap_before", r->gap_before.rms);
    rw_json_kv_number(&j, "gap_after", r->gap_after.rms);
    rw_json_kv_number(&j, "gap_reduction", r->gap_before.rms > 0 ? 1.0 - r->gap_after.rms / r->gap_before.rms : 0);
    rw_json_kv_number(&j, "noise_mm", r->noise);
    rw_json_kv_bool(&j, "noise_given", r->noise_given);
    rw_json_kv_number(&j, "threshold", r->threshold);
    rw_json_kv_int(&j, "n_points", (long long)r->n_points);
    rw_json_kv_number(&j, "aicc_base", r->aicc_before);
    rw_json_kv_bool(&j, "ambiguous", r->ambiguous);
    rw_json_kv_string(&j, "runner_up", r->runner_up >= 0 ? r->cand[r->runner_up].effect->name : NULL);
    rw_json_kv_string(&j, "corrected_config", r->corrected_path[0] ? r->corrected_path : NULL);
    rw_json_kv_string(&j, "figure", r->figure_path[0] ? r->figure_path : NULL);
    rw_json_kv_int(&j, "model_runs", r->runs);
    rw_json_kv_number(&j, "wall_s", r->wall_s);
    rw_json_key(&j, "ranking");
    rw_json_begin_array(&j);
    for (size_t i = 0; i < r->ncand; i++) {
        const rw_diagnose_candidate *cd = &r->cand[i];
        rw_json_begin_object(&j);
        rw_json_kv_string(&j, "name", cd->effect->name);
        rw_json_kv_string(&j, "status", status_name(cd->status));
        rw_json_kv_string(&j, "parameter", cd->effect->param);
        rw_json_kv_number(&j, "base_value", cd->base_value);
        rw_json_kv_number(&j, "value", cd->value);
        rw_json_kv_number(&j, "rms_mm", cd->rms);
        rw_json_kv_number(&j, "aicc", cd->aicc);
        rw_json_kv_number(&j, "score", cd->delta_aicc);
        rw_json_kv_int(&j, "runs", cd->runs);
        rw_json_kv_string(&j, "signature_zone", cd->effect->zone);
        rw_json_kv_string(&j, "signature_trend", cd->effect->trend);
        rw_json_kv_string(&j, "signature_quantity", cd->effect->quantity);
        if (cd->note[0])
            rw_json_kv_string(&j, "note", cd->note);
        rw_json_end_object(&j);
    }
    rw_json_end_array(&j);
    json_gap(&j, "gap_before_detail", &r->gap_before);
    json_gap(&j, "gap_after_detail", &r->gap_after);
    rw_json_end_object(&j);
    return rw_json_finish(&j);
}

static double named_base_value(const rw_diagnose_result *r, const rw_effect *e)
{
    for (size_t i = 0; i < r->ncand; i++)
        if (r->cand[i].effect == e)
            return r->cand[i].base_value;
    return NAN;
}

int rw_diagnose_write_report(FILE *fp, const rw_diagnose_result *r, const rw_measured *m)
{
    char words[512];
    const rw_diagnose_candidate *w = r->winner >= 0 ? &r->cand[r->winner] : NULL;
    fprintf(fp, "# Diagnosis: %s, wheel %s\n\n", r->case_name, r->wheel);
    fprintf(fp, "Measured: %s (%zu values).  Noise level: %.4f mm (%s).  %d model runs, %.0f s.\n\n", m->name,
            r->n_points, r->noise, r->noise_given ? "given" : "estimated from the residuals", r->runs, r->wall_s);
    fprintf(fp, "## Gap of the base model\n\n");
    rw_diagnose_signature_words(words, sizeof words, &r->sig_before);
    fprintf(fp, "RMS gap %.4f mm; %s.\n\n", r->gap_before.rms, words);
    fprintf(fp, "| quantity | zone | rms before (mm) | mean before (mm) | trend (mm/1000 km) | rms after (mm) |\n");
    fprintf(fp, "|---|---|---|---|---|---|\n");
    for (int q = 0; q < RW_DQ_COUNT; q++) {
        if (r->gap_before.n_q[q] == 0)
            continue;
        fprintf(fp, "| %s | %s | %.4f | %+.4f | %+.4f | %.4f |\n", q_names[q], q_zones[q], r->gap_before.rms_q[q],
                r->gap_before.mean_q[q], r->gap_before.trend_q[q], r->gap_after.rms_q[q]);
    }
    if (r->gap_before.n_beyond > 0)
        fprintf(fp, "The model ran to %.0f km (the cap of wheel steps, --max-wheel-steps); %zu measured value(s) "
                    "beyond are not compared (no extrapolation).\n\n", r->gap_before.model_end_km,
                r->gap_before.n_beyond);
    fprintf(fp, "\n## Verdict\n\n");
    if (r->named.n > 1) {
        fprintf(fp, "Missing effects (forward selection, fitted jointly): RMS gap %.4f -> %.4f mm (%.0f %% "
                    "smaller).\n\n| effect | parameter | fitted | 95 %% interval | configuration | AICc drop on "
                    "entry |\n|---|---|---|---|---|---|\n",
                r->gap_before.rms, r->gap_after.rms,
                r->gap_before.rms > 0 ? 100.0 * (1.0 - r->gap_after.rms / r->gap_before.rms) : 0.0);
        for (size_t k = 0; k < r->named.n; k++) {
            const rw_effect *e = r->named.e[k];
            fprintf(fp, "| **%s** | %s | %.4g %s | %.4g - %.4g | %.4g | %.1f |\n", e->name, e->param,
                    r->named.value[k], e->unit, r->ci_lo[k], r->ci_hi[k], named_base_value(r, e),
                    r->delta_aicc_step[k]);
        }
        for (size_t a = 0; a < r->named.n; a++)
            for (size_t b = a + 1; b < r->named.n; b++)
                if (fabs(r->corr[a][b]) > 0.9)
                    fprintf(fp, "\n%s and %s are confounded (correlation %+.2f): the data do not tell them "
                                "apart.\n", r->named.e[a]->name, r->named.e[b]->name, r->corr[a][b]);
        fprintf(fp, "\nThe selection stopped: %s.\n", r->stop_reason);
        rw_diagnose_signature_words(words, sizeof words, &r->sig_after);
        fprintf(fp, "\nAfter the correction: %s.\n", words);
        fprintf(fp, "\nCorrected configuration: %s.  Figure: %s.\n", r->corrected_path,
                r->figure_path[0] ? r->figure_path : "(none)");
    } else if (w) {
        const char *sp = w->effect->unit[0] ? " " : "";
        fprintf(fp, "Missing effect: **%s** (%s), %s = %.4g%s%s (configuration: %.4g).  AICc drops by %.1f "
                    "(threshold %.0f); RMS gap %.4f -> %.4f mm (%.0f %% smaller).\n",
                w->effect->name, w->effect->title, w->effect->param, w->value, sp, w->effect->unit, w->base_value,
                w->delta_aicc, r->threshold, r->gap_before.rms, r->gap_after.rms,
                r->gap_before.rms > 0 ? 100.0 * (1.0 - r->gap_after.rms / r->gap_before.rms) : 0.0);
        fprintf(fp, "Expected signature: %s; %s; %s.\n", w->effect->zone, w->effect->trend, w->effect->quantity);
        fprintf(fp, "95 %% interval of %s: %.4g - %.4g%s%s.  No second effect: %s.\n", w->effect->param,
                r->ci_lo[0], r->ci_hi[0], sp, w->effect->unit, r->stop_reason);
        if (r->ambiguous)
            fprintf(fp, "\nThe runner-up **%s** explains the data almost as well (AICc within 2): the data do not "
                        "tell the two apart.\n", r->cand[r->runner_up].effect->name);
        rw_diagnose_signature_words(words, sizeof words, &r->sig_after);
        fprintf(fp, "\nAfter the correction: %s.\n", words);
        fprintf(fp, "\nCorrected configuration: %s.  Figure: %s.\n", r->corrected_path,
                r->figure_path[0] ? r->figure_path : "(none)");
    } else {
        fprintf(fp, "**No significant missing effect**: no candidate earns its parameter (best AICc drop %.1f, "
                    "threshold %.0f).\n",
                r->ncand && r->cand[0].status <= RW_CAND_SCREENED ? r->cand[0].delta_aicc : 0.0, r->threshold);
    }
    fprintf(fp, "\n## Ranking\n\n| effect | status | parameter | configuration | best value | rms (mm) | AICc drop |"
                " note |\n|---|---|---|---|---|---|---|---|\n");
    for (size_t i = 0; i < r->ncand; i++) {
        const rw_diagnose_candidate *cd = &r->cand[i];
        fprintf(fp, "| %s | %s | %s | %.4g | %.4g | %.4f | %.1f | %s |\n", cd->effect->name, status_name(cd->status),
                cd->effect->param, cd->base_value, cd->value, cd->rms, cd->delta_aicc, cd->note);
    }
    return ferror(fp) ? RW_ERROR(RW_EIO, "report: write error") : 0;
}
