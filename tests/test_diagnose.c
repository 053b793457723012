/* Tests of the discrepancy workflow's pure parts: measured-file parsing and its
 * errors, interpolation of a model series, gaps and residual trends, the small-sample
 * Akaike and Bayesian criteria (closed forms of Hurvich & Tsai 1989 and Schwarz 1978),
 * residual signatures, the effect catalogue and the synth effect parser. */
#include "rw_test_support.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "railwear/case.h"
#include "railwear/diagnose.h"
#include "railwear/effects.h"
#include "railwear/error.h"
#include "railwear/synth.h"

static void test_parse_good(void **state)
{
    (void)state;
    rw_measured m;
    const char *text = "# comment\nmileage_km,Hb_mm,Lbe_mm,Qr_mm\n0,18.83,20.43,1.76\n15684,18.71,20.08,1.78\n";
    assert_int_equal(rw_measured_parse(&m, text, "t.csv"), 0);
    assert_int_equal(m.n, 2);
    assert_non_null(m.value[RW_DQ_HB]);
    assert_non_null(m.value[RW_DQ_QR]);
    assert_null(m.value[RW_DQ_MAX_WEAR]);
    assert_close(m.mileage_km[1], 15684, 0, 1e-12);
    assert_close(m.value[RW_DQ_HB][1], 18.71, 0, 1e-12);
    assert_close(m.value[RW_DQ_LBE][1], 20.08, 0, 1e-12);
    rw_measured_free(&m);

    assert_int_equal(rw_measured_parse(&m, "mileage_km,max_wear_mm,wear_flange_tip_mm\n10,0.1,0.05\n", "w.csv"), 0);
    assert_non_null(m.value[RW_DQ_MAX_WEAR]);
    assert_non_null(m.value[RW_DQ_WEAR_FLANGE_TIP]);
    rw_measured_free(&m);
}

static void expect_error(const char *text, const char *where)
{
    rw_measured m;
    int rc = rw_measured_parse(&m, text, "bad.csv");
    assert_int_equal(rc, RW_EINPUT);
    if (!strstr(rw_error_message(), where))
        fail_msg("message '%s' lacks '%s'", rw_error_message(), where);
}

static void test_parse_errors(void **state)
{
    (void)state;
    expect_error("mileage_km,Hb_mm,foo_mm\n0,18.8,1\n", "bad.csv:1: unknown column 'foo_mm'");
    expect_error("mileage_km,Hb_mm\n100,18.8\n50,18.7\n", "bad.csv:3:");
    expect_error("Hb_mm,Lbe_mm\n18.8,20.4\n", "no mileage_km column");
    expect_error("mileage_km,Hb_mm\n0,18.8\n10,abc\n", "bad.csv:3");
    expect_error("mileage_km,Hb_mm\n-5,18.8\n", "bad.csv:2");
    expect_error("mileage_km,Hb_mm,Hb_mm\n0,1,2\n", "twice");
    expect_error("0,18.8\n10,18.7\n", "no header");
    expect_error("mileage_km,Hb_mm,Qr_mm\n0,18.8,1.7\n10,,1.7\n", "bad.csv:3");
}

/* A profile list file with `text` must fail to load with `part` in the message. */
static void expect_list_error(const char *path, const char *text, const char *part)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
    rw_measured m;
    assert_true(rw_measured_load(&m, path) < 0);
    if (!strstr(rw_error_message(), part))
        fail_msg("message lacks '%s': %s", part, rw_error_message());
}

/* Whole measured profiles: a list of profile files reduced to reference dimensions.
 * The Sirio wheel profile of the repository is built to 004 Table 5 at 0 km (Hb 18.83,
 * Lbe 20.43, Qr 1.76 mm). */
static void test_profile_list(void **state)
{
    (void)state;
    char dir[512], path[700], cwd[512];
    assert_int_equal(rw_test_mkdtemp(dir, sizeof dir), 0);
    assert_non_null(getcwd(cwd, sizeof cwd));
    snprintf(path, sizeof path, "%s/profiles.txt", dir);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fprintf(fp, "# railwear-measured-profiles\n# mileage_km profile\n0 %s/data/profiles/sirio_tram_wheel.txt\n"
                "  \n1500.5 %s/data/profiles/sirio_tram_wheel.txt\n", cwd, cwd);
    fclose(fp);
    rw_measured m;
    assert_int_equal(rw_measured_load(&m, path), 0);
    assert_int_equal(m.n, 2);
    assert_close(m.mileage_km[1], 1500.5, 0, 1e-12);
    assert_int_equal(m.line[1], 5);
    assert_non_null(m.value[RW_DQ_HB]);
    assert_close(m.value[RW_DQ_HB][0], 18.83, 0, 0.02);
    assert_close(m.value[RW_DQ_LBE][0], 20.43, 0, 0.02);
    assert_close(m.value[RW_DQ_QR][1], 1.76, 0, 0.02);
    assert_non_null(m.value[RW_DQ_SH]); /* the tram wheel also has a tape circle 70 mm from the face */
    rw_measured_free(&m);

    /* errors name the file and line */
    char bad[1024];
    snprintf(bad, sizeof bad, "# railwear-measured-profiles\n100 %s/data/profiles/sirio_tram_wheel.txt\n50 x.txt\n",
             cwd);
    expect_list_error(path, bad, "profiles.txt:3: mileage 50 is below");
    expect_list_error(path, "# railwear-measured-profiles\n0 missing_profile.txt\n", "profiles.txt:2: ");
    expect_list_error(path, "# railwear-measured-profiles\nzero sirio.txt\n", "expected 'MILEAGE_KM PROFILE_FILE'");
    remove(path);
    rmdir(dir);
}

static void test_write_roundtrip(void **state)
{
    (void)state;
    char dir[512], path[600];
    assert_int_equal(rw_test_mkdtemp(dir, sizeof dir), 0);
    snprintf(path, sizeof path, "%s/m.csv", dir);
    int qs[] = {RW_DQ_QR, RW_DQ_WEAR_TREAD};
    rw_measured m, r;
    assert_int_equal(rw_measured_alloc(&m, 3, qs, 2), 0);
    for (size_t i = 0; i < 3; i++) {
        m.mileage_km[i] = 10.0 * (double)i;
        m.value[RW_DQ_QR][i] = 1.76 - 0.01 * (double)i;
        m.value[RW_DQ_WEAR_TREAD][i] = 0.125 * (double)i;
    }
    assert_int_equal(rw_measured_write(path, &m, "roundtrip"), 0);
    assert_int_equal(rw_measured_load(&r, path), 0);
    assert_int_equal(r.n, 3);
    for (size_t i = 0; i < 3; i++) {
        assert_close(r.value[RW_DQ_QR][i], m.value[RW_DQ_QR][i], 1e-9, 0);
        assert_close(r.value[RW_DQ_WEAR_TREAD][i], m.value[RW_DQ_WEAR_TREAD][i], 1e-9, 1e-15);
    }
    rw_measured_free(&m);
    rw_measured_free(&r);
    rw_test_rmtree(dir);
}

/* A model series that is linear in mileage: interpolation is exact. */
static void make_series(rw_model_series *s, double v0, double slope)
{
    memset(s, 0, sizeof *s);
    s->n = 4;
    s->mileage_km = calloc(4, sizeof(double));
    for (int q = 0; q < RW_DQ_COUNT; q++)
        s->value[q] = calloc(4, sizeof(double));
    for (size_t i = 0; i < 4; i++) {
        s->mileage_km[i] = 100.0 * (double)i;
        for (int q = 0; q < RW_DQ_COUNT; q++)
            s->value[q][i] = v0 + slope * s->mileage_km[i];
    }
}

static void test_series_and_gap(void **state)
{
    (void)state;
    rw_model_series s;
    make_series(&s, 18.83, -1e-3);
    assert_close(rw_model_series_at(&s, RW_DQ_HB, 50), 18.78, 0, 1e-12);
    assert_close(rw_model_series_at(&s, RW_DQ_HB, 300), 18.53, 0, 1e-12);  /* the last point */
    assert_true(isnan(rw_model_series_at(&s, RW_DQ_HB, 300.001)));        /* no extrapolation */
    assert_close(rw_model_series_at(&s, RW_DQ_HB, 0), 18.83, 0, 1e-12);

    /* residuals +0.01, +0.02, +0.03 at 1000, 2000, 3000 km... in this series' km: 50, 150, 250 */
    int qs[] = {RW_DQ_HB};
    rw_measured m;
    assert_int_equal(rw_measured_alloc(&m, 3, qs, 1), 0);
    snprintf(m.name, sizeof m.name, "x");
    double km[] = {50, 150, 250}, off[] = {0.01, 0.02, 0.03};
    for (size_t i = 0; i < 3; i++) {
        m.mileage_km[i] = km[i];
        m.value[RW_DQ_HB][i] = 18.83 - 1e-3 * km[i] + off[i];
    }
    rw_gap g;
    assert_int_equal(rw_diagnose_gap(&g, &m, &s), 0);
    assert_int_equal(g.n, 3);
    assert_close(g.rss, 1e-4 + 4e-4 + 9e-4, 1e-9, 0);
    assert_close(g.rms, sqrt(14e-4 / 3.0), 1e-9, 0);
    assert_close(g.mean_q[RW_DQ_HB], 0.02, 1e-9, 0);
    /* slope of the residual: 0.01 mm per 100 km = 0.1 mm per 1000 km */
    assert_close(g.trend_q[RW_DQ_HB], 0.1, 1e-9, 0);
    assert_int_equal(g.n_q[RW_DQ_LBE], 0);
    assert_true(isnan(g.rms_q[RW_DQ_LBE]));

    assert_int_equal(g.n_beyond, 0);
    assert_close(g.model_end_km, 300, 0, 1e-12);

    /* a value past the model's last mileage is counted, not compared */
    rw_measured m2;
    assert_int_equal(rw_measured_alloc(&m2, 4, qs, 1), 0);
    snprintf(m2.name, sizeof m2.name, "x");
    for (size_t i = 0; i < 3; i++) {
        m2.mileage_km[i] = km[i] - 50;
        m2.value[RW_DQ_HB][i] = 18.83 - 1e-3 * (km[i] - 50) + off[i];
    }
    m2.mileage_km[3] = 400;
    m2.value[RW_DQ_HB][3] = 0; /* absurd: it must not enter the gap */
    double res[4] = {NAN, NAN, NAN, NAN};
    rw_gap g2;
    assert_int_equal(rw_diagnose_gap_res(&g2, &m2, &s, res, 4), 0);
    assert_int_equal(g2.n, 3);
    assert_int_equal(g2.n_beyond, 1);
    assert_close(res[0], 0.01, 1e-9, 0);
    assert_close(res[2], 0.03, 1e-9, 0);
    assert_true(isnan(res[3]));
    assert_close(g2.rss, 14e-4, 1e-9, 0);
    rw_measured_free(&m2);

    rw_signature sig;
    rw_diagnose_signature(&sig, &g);
    assert_int_equal(sig.quantity, RW_DQ_HB);
    assert_true(sig.grows);
    char words[512];
    rw_diagnose_signature_words(words, sizeof words, &sig);
    assert_non_null(strstr(words, "Hb"));
    assert_non_null(strstr(words, "growing"));
    rw_measured_free(&m);
    rw_model_series_free(&s);
}

static void test_signature_pick(void **state)
{
    (void)state;
    rw_gap g;
    memset(&g, 0, sizeof g);
    for (int q = 0; q < RW_DQ_COUNT; q++)
        g.rms_q[q] = g.mean_q[q] = g.trend_q[q] = NAN;
    g.n_q[RW_DQ_QR] = 4;
    g.rms_q[RW_DQ_QR] = 0.02;
    g.mean_q[RW_DQ_QR] = 0.01;
    g.trend_q[RW_DQ_QR] = 0.0;
    g.n_q[RW_DQ_WEAR_FLANGE_TIP] = 4;
    g.rms_q[RW_DQ_WEAR_FLANGE_TIP] = 0.05;
    g.mean_q[RW_DQ_WEAR_FLANGE_TIP] = 0.04; /* measured deeper than the model ... */
    g.trend_q[RW_DQ_WEAR_FLANGE_TIP] = -0.2; /* ... by less and less: not growing */
    rw_signature sig;
    rw_diagnose_signature(&sig, &g);
    assert_int_equal(sig.quantity, RW_DQ_WEAR_FLANGE_TIP);
    assert_string_equal(sig.zone, "flange_tip");
    assert_false(sig.grows);
}

static void test_information_criteria(void **state)
{
    (void)state;
    /* known noise: chi^2 + 2k + 2k(k+1)/(n-k-1) */
    assert_close(rw_diagnose_aicc(2.0, 10, 1, 1.0), 2.0 + 2.0 + 4.0 / 8.0, 1e-12, 0);
    assert_close(rw_diagnose_aicc(2.0, 10, 0, 1.0), 2.0, 1e-12, 0);
    assert_close(rw_diagnose_aicc(0.08, 10, 1, 0.2), 2.0 + 2.0 + 0.5, 1e-12, 0);
    /* estimated noise: n ln(rss/n) + 2p + 2p(p+1)/(n-p-1), p = k + 1 */
    assert_close(rw_diagnose_aicc(10.0, 10, 0, 0), 2.0 + 4.0 / 8.0, 1e-12, 1e-12);
    assert_close(rw_diagnose_aicc(10.0 * exp(-1.0), 10, 1, 0), -10.0 + 4.0 + 12.0 / 7.0, 1e-12, 0);
    /* too few points for the correction */
    assert_true(isnan(rw_diagnose_aicc(1.0, 2, 1, 1.0)));
    /* large n: AICc -> AIC = chi^2 + 2k */
    assert_close(rw_diagnose_aicc(1e6, 1000000, 1, 1.0), 1e6 + 2.0, 1e-9, 0);
    /* one parameter that removes half of chi^2 = 40 earns it; one that removes 1 does not */
    double base = rw_diagnose_aicc(40.0, 30, 0, 1.0);
    assert_true(base - rw_diagnose_aicc(20.0, 30, 1, 1.0) > 10.0);
    assert_true(base - rw_diagnose_aicc(39.0, 30, 1, 1.0) < 0.0);
    /* BIC: chi^2 + k ln n, or n ln(rss/n) + p ln n */
    assert_close(rw_diagnose_bic(3.0, 20, 1, 1.0), 3.0 + log(20.0), 1e-12, 0);
    assert_close(rw_diagnose_bic(20.0, 20, 0, 0), log(20.0), 1e-12, 1e-12);
}

static void test_catalogue(void **state)
{
    (void)state;
    size_t n = rw_effects_count(), avail = 0;
    assert_true(n >= 9);
    for (size_t i = 0; i < n; i++) {
        const rw_effect *e = rw_effects_get(i);
        assert_non_null(e->name);
        assert_ptr_equal(rw_effects_find(e->name), e);
        avail++;
        assert_true(e->lo <= e->hi);
        assert_non_null(e->zone);
        assert_non_null(e->trend);
        assert_non_null(e->quantity);
    }
    assert_true(avail >= 10);
    assert_null(rw_effects_find("no_such_effect"));

    rw_case c;
    memset(&c, 0, sizeof c);
    if (rw_case_load("config/ci/diagnose_base.yaml", NULL, 0, &c) < 0)
        fail_msg("shipped config/ci/diagnose_base.yaml does not load: %s", rw_error_message());
    const rw_effect *tip = rw_effects_find("flange_tip_running");
    assert_int_equal(rw_effect_state(tip, &c, NULL, 0), 0);
    rw_effect_overrides o;
    memset(&o, 0, sizeof o);
    assert_int_equal(rw_effect_overrides_for(&o, tip, &c, 3.0), 0);
    assert_int_equal(o.n, 2 * c.line.nfeatures);
    assert_string_equal(o.path[0], "line.features[0].flange_tip");
    assert_string_equal(o.value[0], "true");
    assert_string_equal(o.value[1], "3");
    memset(&o, 0, sizeof o);
    assert_int_equal(rw_effect_overrides_for(&o, rw_effects_find("flange_lubrication"), &c, 0.9), RW_EINPUT);
    assert_int_equal(rw_effect_overrides_for(&o, rw_effects_find("flange_lubrication"), &c, 0.1), 0);
    assert_int_equal(o.n, 1);
    assert_string_equal(o.path[0], "line.mu_flange");
    assert_int_equal(rw_effect_state(rw_effects_find("rail_wear_evolution"), &c, NULL, 0), -1); /* one rail step */
    assert_close(rw_effect_base_value(rw_effects_find("friction_level"), &c), 0.4, 0, 1e-12);
    /* overrides apply: the case loads with them */
    memset(&o, 0, sizeof o);
    assert_int_equal(rw_effect_overrides_for(&o, rw_effects_find("hardness_ratio"), &c, 1.3), 0);
    rw_cfg_override ov[RW_EFFECT_MAX_OVERRIDES];
    for (size_t i = 0; i < o.n; i++) {
        ov[i].path = o.path[i];
        ov[i].value = o.value[i];
    }
    rw_case c2;
    memset(&c2, 0, sizeof c2);
    assert_int_equal(rw_case_load("config/ci/diagnose_base.yaml", ov, o.n, &c2), 0);
    assert_close(c2.damage.hardness_ratio, 1.3, 0, 1e-12);
    assert_int_equal(rw_effect_state(rw_effects_find("hardness_ratio"), &c2, NULL, 0), 1);
    rw_case_free(&c2);
    rw_case_free(&c);
}

/* Overrides of an effect as --set entries, and the case loaded with them. */
static int load_with(rw_case *out, const rw_effect_overrides *o)
{
    rw_cfg_override ov[RW_EFFECT_MAX_OVERRIDES];
    for (size_t i = 0; i < o->n; i++) {
        ov[i].path = o->path[i];
        ov[i].value = o->value[i];
    }
    memset(out, 0, sizeof *out);
    return rw_case_load("config/ci/diagnose_base.yaml", ov, o->n, out);
}

static void test_catalogue_thermal_track(void **state)
{
    (void)state;
    const rw_effect *tb = rw_effects_find("tread_brake_heating");
    const rw_effect *tf = rw_effects_find("track_flexibility");
    const rw_effect *ti = rw_effects_find("track_irregularities");
    assert_non_null(tb);
    assert_non_null(tf);
    assert_non_null(ti);
    /* real entries: a parameter with a range and a signature */
    assert_int_equal(tb->kind, RW_EFFECT_CONTINUOUS);
    assert_int_equal(tf->kind, RW_EFFECT_CONTINUOUS);
    assert_int_equal(ti->kind, RW_EFFECT_CONTINUOUS);
    assert_string_equal(tb->param, "thermal.initial");
    assert_string_equal(tb->unit, "degC");
    assert_close(tb->lo, 30, 0, 0);
    assert_close(tb->hi, 400, 0, 0);
    assert_string_equal(tf->param, "track.pad.k_vertical");
    assert_string_equal(tf->unit, "MN/m");
    /* the range spans the railpads of 002 Table 3 above 1.5 MN/m and the Zhai ballasted pad (65 MN/m) */
    assert_true(tf->lo <= 7.5 && tf->hi >= 65);
    assert_string_equal(ti->param, "irregularity.scale");
    /* the German high-disturbance spectrum is sqrt(1.080e-6 / 4.032e-7) = 1.64 times the low one in amplitude */
    assert_true(ti->lo < 1.0 && ti->hi > sqrt(1.080e-6 / 4.032e-7));
    const rw_effect *list[3] = {tb, tf, ti};
    for (int i = 0; i < 3; i++) {
        assert_true(list[i]->lo < list[i]->hi);
        assert_true(strlen(list[i]->zone) > 0 && strlen(list[i]->trend) > 1 && strlen(list[i]->quantity) > 1);
    }

    rw_case c;
    memset(&c, 0, sizeof c);
    if (rw_case_load("config/ci/diagnose_base.yaml", NULL, 0, &c) < 0)
        fail_msg("shipped config/ci/diagnose_base.yaml does not load: %s", rw_error_message());
    rw_effect_overrides o;
    rw_case c2;

    /* tread-brake heating: thermal off in the base, on with the rim temperature after */
    assert_int_equal(rw_effect_state(tb, &c, NULL, 0), 0);
    assert_close(rw_effect_base_value(tb, &c), c.thermal.initial, 0, 0);
    memset(&o, 0, sizeof o);
    assert_int_equal(rw_effect_overrides_for(&o, tb, &c, 500.0), RW_EINPUT);
    assert_int_equal(rw_effect_overrides_for(&o, tb, &c, 20.0), RW_EINPUT);
    assert_int_equal(rw_effect_overrides_for(&o, tb, &c, 250.0), 0);
    assert_int_equal(o.n, 2);
    assert_string_equal(o.path[0], "thermal.enabled");
    assert_string_equal(o.value[0], "true");
    assert_string_equal(o.path[1], "thermal.initial");
    assert_string_equal(o.value[1], "250");
    assert_int_equal(load_with(&c2, &o), 0);
    assert_int_equal(c2.thermal.enabled, 1);
    assert_close(c2.thermal.initial, 250.0, 0, 1e-12);
    char why[256];
    assert_int_equal(rw_effect_state(tb, &c2, why, sizeof why), 1);
    assert_non_null(strstr(why, "thermal.enabled"));
    rw_case_free(&c2);

    /* track flexibility: rigid base -> ballasted FE track with the pad stiffness; the
       lateral pad follows in the ratio of the case's pads (SI: MN/m x 1e6) */
    assert_int_equal(c.track.model, RW_TRACK_RIGID);
    assert_int_equal(rw_effect_state(tf, &c, NULL, 0), 0);
    double kv0 = c.track.pad.k_vert, kl0 = c.track.pad.k_lat;
    assert_true(isinf(rw_effect_base_value(tf, &c)));
    memset(&o, 0, sizeof o);
    assert_int_equal(rw_effect_overrides_for(&o, tf, &c, 1.5), RW_EINPUT);
    assert_int_equal(rw_effect_overrides_for(&o, tf, &c, 15.0), 0);
    assert_int_equal(o.n, 3);
    assert_string_equal(o.path[0], "track.model");
    assert_string_equal(o.value[0], "fe_ballasted");
    assert_string_equal(o.path[1], "track.pad.k_vertical");
    assert_string_equal(o.value[1], "15");
    assert_string_equal(o.path[2], "track.pad.k_lateral");
    assert_int_equal(load_with(&c2, &o), 0);
    assert_int_equal(c2.track.model, RW_TRACK_FE_BALLASTED);
    assert_close(c2.track.pad.k_vert, 15e6, 1e-12, 0);
    assert_close(c2.track.pad.k_lat, kl0 * 15e6 / kv0, 1e-5, 0);
    assert_close(rw_effect_base_value(tf, &c2), 15.0, 1e-12, 0);
    assert_int_equal(rw_effect_state(tf, &c2, why, sizeof why), 1);
    assert_non_null(strstr(why, "fe_ballasted"));
    rw_case_free(&c2);

    /* the schema walk the irregularity entry relies on: known mounts of the case schema */
    char sec[128];
    size_t off = 1;
    assert_int_equal(rw_effects_schema_section(&rw_case_schema, &rw_thermal_schema, sec, sizeof sec, &off), 1);
    assert_string_equal(sec, "thermal");
    assert_int_equal(off, offsetof(rw_case, thermal));
    assert_int_equal(rw_effects_schema_section(&rw_case_schema, &rw_track_schema, sec, sizeof sec, &off), 1);
    assert_string_equal(sec, "track");
    assert_int_equal(off, offsetof(rw_case, track));
    assert_int_equal(rw_effects_schema_section(&rw_case_schema, &rw_brake_block_schema, sec, sizeof sec, &off), 1);
    assert_string_equal(sec, "thermal.block");
    assert_int_equal(off, offsetof(rw_case, thermal) + offsetof(rw_thermal_params, block));
    assert_int_equal(rw_effects_schema_section(&rw_track_schema, &rw_case_schema, sec, sizeof sec, &off), 0);
    assert_string_equal(sec, "");
    assert_int_equal(off, 0);

    /* irregularities: a candidate only where the case schema carries an irregularity section */
    int st = rw_effect_state(ti, &c, why, sizeof why);
    memset(&o, 0, sizeof o);
    int orc = rw_effect_overrides_for(&o, ti, &c, 1.5);
    if (st < 0) {
        assert_string_equal(why, ti->reason);
        assert_int_equal(orc, RW_EINPUT);
    } else {
        assert_int_equal(st, 0);
        assert_int_equal(orc, 0);
        assert_int_equal(o.n, 3);
        assert_non_null(strstr(o.path[0], ".type"));
        assert_string_equal(o.value[0], "psd");
        assert_non_null(strstr(o.path[2], ".scale"));
        assert_string_equal(o.value[2], "1.5");
        assert_int_equal(load_with(&c2, &o), 0);
        assert_int_equal(rw_effect_state(ti, &c2, NULL, 0), 1);
        assert_close(rw_effect_base_value(ti, &c2), 1.5, 1e-12, 0);
        rw_case_free(&c2);
    }
    rw_case_free(&c);
}

static void test_synth_parse(void **state)
{
    (void)state;
    const rw_effect *e;
    double v;
    assert_int_equal(rw_synth_parse_effect("friction_level=0.3", &e, &v), 0);
    assert_string_equal(e->name, "friction_level");
    assert_close(v, 0.3, 0, 1e-15);
    assert_int_equal(rw_synth_parse_effect("none", &e, &v), 0);
    assert_null(e);
    assert_int_equal(rw_synth_parse_effect("friction_level=0.9", &e, &v), RW_EINPUT);
    assert_int_equal(rw_synth_parse_effect("friction_level", &e, &v), RW_EINPUT);
    assert_int_equal(rw_synth_parse_effect("friction_level=x", &e, &v), RW_EINPUT);
    assert_int_equal(rw_synth_parse_effect("track_flexibility=1", &e, &v), RW_EINPUT); /* below 5 MN/m */
    assert_int_equal(rw_synth_parse_effect("track_flexibility=20", &e, &v), 0);
    assert_close(v, 20.0, 0, 0);
    assert_int_equal(rw_synth_parse_effect("tread_brake_heating=300", &e, &v), 0);
    assert_string_equal(e->name, "tread_brake_heating");
    assert_int_equal(rw_synth_parse_effect("tread_brake_heating", &e, &v), RW_EINPUT);
    assert_int_equal(rw_synth_parse_effect("nope=1", &e, &v), RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "known:"));
    assert_int_equal(rw_synth_parse_effect("rail_wear_evolution", &e, &v), 0);
    assert_close(v, 1.0, 0, 0);
}

static void write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

/* The model series from a run's summary.json and wear.csv: the numbers written there,
 * zone maxima and means by hand; malformed JSON names the file, line and column. */
static void test_model_series_read(void **state)
{
    (void)state;
    char dir[512], path[700];
    assert_int_equal(rw_test_mkdtemp(dir, sizeof dir), 0);
    snprintf(path, sizeof path, "%s/steps", dir);
    assert_int_equal(mkdir(path, 0755), 0);
    snprintf(path, sizeof path, "%s/steps/r01_w02", dir);
    assert_int_equal(mkdir(path, 0755), 0);
    snprintf(path, sizeof path, "%s/steps/r01_w02/wear.csv", dir);
    write_text(path, "s_mm,y_mm,z_mm,zone,wear_w_mm\n0,0,0,0,0.1\n1,0,0,0,0.3\n2,0,0,2,0.5\n");
    snprintf(path, sizeof path, "%s/summary.json", dir);
    write_text(path, "{\"new_wheel\": {\"Sh\": 28, \"Sd\": 32.5, \"qR\": 10.5, \"Hb\": 25.25, \"Lbe\": 31.25,"
                     " \"Qr\": 9.5},\n \"until_mileage_reached\": false,\n \"steps\": [{\"rail_step\": 1, "
                     "\"wheel_step\": 2, \"mileage_km\": 1250.5, \"wheels\": {\"w\": {\"Sh\": 27.75, \"Sd\": 31,"
                     " \"qR\": 10, \"Hb\": 25, \"Lbe\": null, \"Qr\": 9, \"max_wear_mm\": 0.5}}}]}\n");
    rw_model_series s;
    assert_int_equal(rw_model_series_read(&s, dir, "w", 0), 0);
    assert_int_equal(s.n, 2);
    assert_true(s.until_missed);
    assert_true(s.mileage_km[0] == 0 && s.mileage_km[1] == 1250.5);
    assert_true(s.value[RW_DQ_SH][0] == 28 && s.value[RW_DQ_SH][1] == 27.75);
    assert_true(s.value[RW_DQ_QRR][0] == 10.5 && s.value[RW_DQ_HB][1] == 25);
    assert_true(isnan(s.value[RW_DQ_LBE][1])); /* null */
    assert_true(s.value[RW_DQ_MAX_WEAR][1] == 0.5);
    assert_close(s.value[RW_DQ_WEAR_TREAD][1], 0.3, 0, 1e-15);
    assert_close(s.value[RW_DQ_MEAN_WEAR_TREAD][1], 0.2, 0, 1e-15);
    assert_close(s.value[RW_DQ_WEAR_TREAD + 2][1], 0.5, 0, 1e-15);
    assert_true(isnan(s.value[RW_DQ_MEAN_WEAR_TREAD + 1][1])); /* no bin in the zone */
    rw_model_series_free(&s);
    assert_int_equal(rw_model_series_read(&s, dir, "x", 0), RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "no wheel 'x'"));
    rw_error_clear();
    write_text(path, "{\"steps\": [\n  {\"rail_step\": 1,}]}\n");
    assert_int_equal(rw_model_series_read(&s, dir, "w", 0), RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "summary.json:2:"));
    rw_error_clear();
    rw_test_rmtree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_good),
        cmocka_unit_test(test_parse_errors),
        cmocka_unit_test(test_write_roundtrip),
        cmocka_unit_test(test_profile_list),
        cmocka_unit_test(test_series_and_gap),
        cmocka_unit_test(test_signature_pick),
        cmocka_unit_test(test_information_criteria),
        cmocka_unit_test(test_catalogue),
        cmocka_unit_test(test_catalogue_thermal_track),
        cmocka_unit_test(test_synth_parse),
        cmocka_unit_test(test_model_series_read),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
