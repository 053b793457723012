/* railwear — tests of the running-safety checks (safety.h) on hand-made
 * contact-state streams: Y/Q against Nadal's limit over a 2 m window, loss of
 * contact, lateral excursion beyond the geometry table, NaN / Inf.
 *
 * References: Nadal's limit (tan g - mu) / (1 + mu tan g) evaluated here; the
 * S1002 front flank is a straight line of slope 2.747477419 = tan 70 deg
 * (EN 13715 section E, coefficients in the reference file header); lengths and
 * positions follow from the constructed streams. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rw_test_support.h"

#include "railwear/config.h"
#include "railwear/dynamics.h"
#include "railwear/error.h"
#include "railwear/line.h"
#include "railwear/profgen.h"
#include "railwear/profile.h"
#include "railwear/safety.h"
#include "railwear/vehicle.h"

#define DEG (M_PI / 180.0)

static double nadal_ref(double gamma, double mu)
{
    return (tan(gamma) - mu) / (1.0 + mu * tan(gamma));
}

static rw_safety_params base_params(int action)
{
    rw_safety_params p;
    rw_safety_params_default(&p);
    p.derailment.action = action;
    p.derailment.flange_angle = 70.0 * DEG;
    p.derailment.mu = 0.36;
    return p;
}

static rw_safety_run_info base_info(void)
{
    rw_safety_run_info info;
    memset(&info, 0, sizeof info);
    info.nwheels = 4;
    info.y_range = 0.014;
    info.rail_step = 3;
    info.wheel_step = 5;
    return info;
}

/* A one-point contact of angle delta with normal force N whose Y/Q is r:
 * Y = N sin d - Fy cos d = r (N cos d + Fy sin d). */
static rw_contact_state state_yq(int wheel, double dist, double ds, double delta, double N, double r)
{
    rw_contact_state st;
    memset(&st, 0, sizeof st);
    st.wheel = wheel;
    st.side = wheel % 2;
    st.point = delta > 0.5 ? 1 : 0;
    st.t = dist / 10.0;
    st.distance = dist;
    st.ds = ds;
    st.contact_angle = delta;
    st.rolling_radius = 0.33;
    st.N = N;
    st.Fy = N * (sin(delta) - r * cos(delta)) / (cos(delta) + r * sin(delta));
    st.a = st.b = 5e-3;
    st.penetration = 1e-4;
    st.V = 10.0;
    st.mu = 0.36;
    st.G = 8e10;
    st.nu = 0.28;
    st.temperature = 20.0;
    return st;
}

typedef struct counter {
    size_t n;
    rw_contact_state last;
} counter;

static int count_push(void *ctx, const rw_contact_state *st)
{
    counter *c = ctx;
    c->n++;
    c->last = *st;
    return 0;
}

/* One sample: wheel 0 at flange contact with Y/Q r0 (no state when r0 < 0), the
 * other wheels on the tread with Y/Q ~ 0. */
static int push_sample(rw_safety *s, double dist, double ds, double r0)
{
    for (int w = 0; w < 4; w++) {
        rw_contact_state st = w == 0 ? state_yq(0, dist, ds, 60.0 * DEG, 30e3, r0)
                                     : state_yq(w, dist, ds, 0.05, 30e3, 0.0);
        if (w == 0 && r0 < 0)
            continue;
        int rc = rw_safety_push(s, &st);
        if (rc < 0)
            return rc;
    }
    return 0;
}

/* n samples of ds from s0 with wheel 0 at Y/Q r; returns the first error. */
static int push_run(rw_safety *s, double *pos, int n, double ds, double r)
{
    for (int i = 0; i < n; i++) {
        int rc = push_sample(s, *pos, ds, r);
        if (rc < 0)
            return rc;
        *pos += ds;
    }
    return 0;
}

static void expect_text(const char *msg, const char *part)
{
    if (!strstr(msg, part))
        fail_msg("message lacks '%s':\n  %s", part, msg);
}

/* ---- configuration -------------------------------------------------------------------- */

static void test_defaults_and_schema(void **state)
{
    (void)state;
    rw_safety_params p;
    rw_safety_params_default(&p);
    assert_int_equal(p.enabled, 1);
    assert_int_equal(p.derailment.action, RW_SAFETY_WARN);
    assert_close(p.derailment.window, 2.0, 0, 0);
    assert_close(p.derailment.margin, 1.0, 0, 0);
    assert_close(p.derailment.flange_angle, 0.0, 0, 0);
    assert_close(p.derailment.q_min, 1e3, 0, 0);
    assert_int_equal(p.contact_loss.action, RW_SAFETY_FAULT);
    assert_close(p.contact_loss.distance, 2.0, 0, 0);
    assert_int_equal(p.excursion.action, RW_SAFETY_FAULT);
    assert_close(p.excursion.distance, 0.0, 0, 0);
    assert_int_equal(p.nonfinite.action, RW_SAFETY_FAULT);

    const char *yaml = "derailment: {action: fault, window: 3, flange_angle: 70, q_min: 2, margin: 0.8}\n"
                       "contact_loss: {action: warn, distance: 5}\n"
                       "excursion: {action: off}\n";
    rw_safety_params q;
    assert_int_equal(rw_cfg_load_string(&rw_safety_schema, yaml, "s.yaml", ".", NULL, 0, &q), 0);
    assert_int_equal(q.derailment.action, RW_SAFETY_FAULT);
    assert_close(q.derailment.window, 3.0, 0, 0);
    assert_close(q.derailment.flange_angle, 70.0 * DEG, 1e-12, 0);
    assert_close(q.derailment.q_min, 2e3, 1e-12, 0);
    assert_close(q.derailment.margin, 0.8, 0, 0);
    assert_int_equal(q.contact_loss.action, RW_SAFETY_WARN);
    assert_int_equal(q.excursion.action, RW_SAFETY_OFF);
    assert_int_equal(q.nonfinite.action, RW_SAFETY_FAULT);
    rw_cfg_free(&rw_safety_schema, &q);

    assert_int_equal(rw_cfg_load_string(&rw_safety_schema, "derailment: {action: maybe}\n", "s.yaml", ".", NULL, 0,
                                        &q),
                     RW_EINPUT);
    expect_text(rw_error_message(), "off, warn, fault");
    assert_int_equal(rw_cfg_load_string(&rw_safety_schema, "nonfinite: {action: warn}\n", "s.yaml", ".", NULL, 0,
                                        &q),
                     RW_EINPUT);
    expect_text(rw_error_message(), "'warn' is not allowed");
    assert_int_equal(rw_cfg_load_string(&rw_safety_schema, "derailment: {window: 0}\n", "s.yaml", ".", NULL, 0, &q),
                     RW_EINPUT);
}

/* ---- Y/Q against Nadal ----------------------------------------------------------------- */

static void test_yq_window(void **state)
{
    (void)state;
    rw_safety_params p = base_params(RW_SAFETY_FAULT);
    rw_safety_run_info info = base_info();
    double lim = nadal_ref(70.0 * DEG, 0.36); /* 1.2003 */
    rw_safety *s = NULL;
    double pos = 100.0;

    /* 1.9 m just over the limit, then back below: no fault */
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    assert_int_equal(push_run(s, &pos, 19, 0.1, 1.02 * lim), 0);
    assert_int_equal(push_run(s, &pos, 10, 0.1, 0.5 * lim), 0);
    assert_int_equal(rw_safety_finish(s, NULL), 0);
    rw_safety_free(s);

    /* just under the limit over 50 m: no fault */
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    assert_int_equal(push_run(s, &pos, 500, 0.1, 0.99 * lim), 0);
    assert_int_equal(rw_safety_finish(s, NULL), 0);
    rw_safety_free(s);

    /* 2.1 m over: the fault once 2.0 m are reached (when the 21st sample arrives) */
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    pos = 2229.55;
    int rc = 0, i;
    for (i = 0; i < 21 && rc == 0; i++, pos += 0.1)
        rc = push_sample(s, pos, 0.1, 1.05 * lim);
    assert_int_equal(rc, RW_ENUMERIC);
    assert_int_equal(i, 21);
    const char *m = rw_error_message();
    expect_text(m, "derailment risk: wheel leading_left Y/Q 1.26 > Nadal limit 1.20");
    expect_text(m, "(flange angle 70.0 deg, mu 0.36) over 2.0 m at s = 2229.5 to 2231.5 m");
    expect_text(m, "rail step 3, wheel step 5");
    rw_safety_free(s);

    /* a 1.5 m stretch, one sample under, another 1.5 m: not continuous, no fault */
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    assert_int_equal(push_run(s, &pos, 15, 0.1, 1.1 * lim), 0);
    assert_int_equal(push_run(s, &pos, 1, 0.1, 0.9 * lim), 0);
    assert_int_equal(push_run(s, &pos, 15, 0.1, 1.1 * lim), 0);
    assert_int_equal(rw_safety_finish(s, NULL), 0);
    rw_safety_free(s);
}

static void test_yq_warn_summary(void **state)
{
    (void)state;
    rw_safety_params p = base_params(RW_SAFETY_WARN);
    rw_safety_run_info info = base_info();
    double lim = nadal_ref(70.0 * DEG, 0.36);
    rw_safety_summary sum;
    memset(&sum, 0, sizeof sum);
    rw_safety *s = NULL;
    double pos = 50.0;
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    assert_int_equal(push_run(s, &pos, 21, 0.1, 1.05 * lim), 0); /* 2.1 m: a warning */
    assert_int_equal(push_run(s, &pos, 5, 0.1, 0.5 * lim), 0);
    assert_int_equal(push_run(s, &pos, 19, 0.1, 1.3 * lim), 0); /* 1.9 m: none */
    assert_int_equal(push_run(s, &pos, 5, 0.1, 0.5 * lim), 0);
    assert_int_equal(push_run(s, &pos, 30, 0.1, 1.2 * lim), 0); /* 3.0 m, worse: a warning */
    assert_int_equal(rw_safety_finish(s, &sum), 0);
    assert_int_equal(rw_safety_warnings(s, RW_SAFETY_DERAILMENT), 2);
    rw_safety_free(s);
    assert_int_equal(sum.events[RW_SAFETY_DERAILMENT], 2);
    assert_close(sum.length[RW_SAFETY_DERAILMENT], 5.1, 1e-9, 0);
    assert_int_equal(sum.has_worst[RW_SAFETY_DERAILMENT], 1);
    const rw_safety_event *e = &sum.worst[RW_SAFETY_DERAILMENT];
    assert_close(e->limit, lim, 1e-12, 0);
    assert_close(e->value, 1.2 * lim, 1e-9, 0);
    assert_close(e->length, 3.0, 1e-9, 0);
    assert_close(e->s0, 50.0 + 5.0 - 0.05, 1e-9, 0);
    assert_int_equal(e->wheel, 0);

    /* a second run adds to the summary; the report section lists it */
    info.wheel_step = 6;
    pos = 10.0;
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    assert_int_equal(push_run(s, &pos, 40, 0.1, 1.5 * lim), 0);
    assert_int_equal(rw_safety_finish(s, &sum), 0);
    rw_safety_free(s);
    assert_int_equal(sum.events[RW_SAFETY_DERAILMENT], 3);
    assert_close(sum.length[RW_SAFETY_DERAILMENT], 9.1, 1e-9, 0);
    assert_int_equal(sum.worst[RW_SAFETY_DERAILMENT].wheel_step, 6);
    char path[] = "/tmp/rw_safety_md_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w+");
    assert_non_null(fp);
    assert_int_equal(rw_safety_summary_markdown(fp, &sum), 0);
    rewind(fp);
    char buf[4096];
    size_t n = fread(buf, 1, sizeof buf - 1, fp);
    buf[n] = '\0';
    fclose(fp);
    remove(path);
    expect_text(buf, "## Running safety");
    expect_text(buf, "| derailment | 3 | 9.1 | derailment risk: wheel leading_left Y/Q 1.80 > Nadal limit 1.20");
    expect_text(buf, "wheel step 6 |");

    rw_safety_summary none;
    memset(&none, 0, sizeof none);
    fp = tmpfile();
    assert_non_null(fp);
    assert_int_equal(rw_safety_summary_markdown(fp, &none), 0);
    rewind(fp);
    n = fread(buf, 1, sizeof buf - 1, fp);
    buf[n] = '\0';
    fclose(fp);
    expect_text(buf, "No safety check gave a warning.");
}

static void test_yq_margin_and_qmin(void **state)
{
    (void)state;
    rw_safety_params p = base_params(RW_SAFETY_FAULT);
    p.derailment.margin = 0.5;
    rw_safety_run_info info = base_info();
    double lim = nadal_ref(70.0 * DEG, 0.36);
    rw_safety *s = NULL;
    double pos = 0.05;
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    assert_int_equal(push_run(s, &pos, 30, 0.1, 0.6 * lim), RW_ENUMERIC);
    expect_text(rw_error_message(), "Y/Q 0.72 > 0.50 x Nadal limit 1.20 = 0.60");
    rw_safety_free(s);

    /* Q below q_min (10 kN here): not rated however large Y/Q */
    p.derailment.margin = 1.0;
    p.derailment.q_min = 10e3;
    p.contact_loss.action = RW_SAFETY_OFF; /* only wheel 0 has states here */
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    for (int i = 0; i < 40; i++) {
        rw_contact_state st = state_yq(0, 0.05 + 0.1 * i, 0.1, 60.0 * DEG, 5e3, 3.0 * lim); /* Q ~ 1.9 kN */
        assert_int_equal(rw_safety_push(s, &st), 0);
    }
    assert_int_equal(rw_safety_finish(s, NULL), 0);
    rw_safety_free(s);
}

/* ---- flange angle of a profile, limit from the line ------------------------------------ */

static void test_flange_angle_s1002(void **state)
{
    (void)state;
    const double ref = atan(2.747477419); /* EN 13715 section E: 70.0 deg */
    rw_profile *w = NULL;
    assert_int_equal(rw_profgen_by_name(&w, "s1002"), 0);
    assert_close(rw_safety_flange_angle(w), ref, 0, 0.3 * DEG);
    rw_profile_free(w);
    const char *path = rw_test_reference_path("profiles/CONTACT_MBench_S1002_v3.prw");
    assert_int_equal(rw_profile_load(&w, path, RW_PROFILE_WHEEL), 0);
    assert_close(rw_safety_flange_angle(w), ref, 0, 0.3 * DEG);
    rw_profile_free(w);
    /* a cone without flange (lowest point on the field side): no flange angle */
    double y[5] = {-0.06, -0.03, 0.0, 0.03, 0.06}, z[5];
    for (int i = 0; i < 5; i++)
        z[i] = -0.05 * y[i];
    assert_int_equal(rw_profile_new_from_points(&w, y, z, 5, RW_PROFILE_WHEEL, 0.0), 0);
    assert_true(isnan(rw_safety_flange_angle(w)));
    rw_profile_free(w);
}

static rw_line *test_line(void)
{
    rw_line_section sec[3];
    memset(sec, 0, sizeof sec);
    sec[0] = (rw_line_section){RW_LINE_STRAIGHT, 100, 0, 0, 0, 0, 0, 0};
    sec[1] = (rw_line_section){RW_LINE_CURVE, 50, 60, RW_LINE_LEFT, 0, 0, 0, 0.5};
    sec[2] = (rw_line_section){RW_LINE_STRAIGHT, 100, 0, 0, 0, 0, 0, 0};
    rw_line_params lp;
    memset(&lp, 0, sizeof lp);
    lp.gauge = 1.435;
    lp.contact_spacing = 1.5;
    lp.mu_tread = 0.4;
    lp.mu_flange = 0.3;
    lp.flange_angle = 25 * DEG;
    lp.sections = sec;
    lp.nsections = 3;
    lp.speed.mode = RW_LINE_SPEED_CONSTANT;
    lp.speed.max_speed = 10;
    lp.speed.grid = 1;
    rw_line *L = NULL;
    if (rw_line_new(&L, &lp) < 0)
        fail_msg("rw_line_new: %s", rw_error_message());
    return L;
}

static void test_limit_from_profile_and_line(void **state)
{
    (void)state;
    rw_line *L = test_line();
    rw_profile *w = NULL;
    assert_int_equal(rw_profgen_by_name(&w, "s1002"), 0);
    const rw_profile *wheels[4] = {w, w, w, w};
    rw_safety_params p;
    rw_safety_params_default(&p);
    p.derailment.action = RW_SAFETY_FAULT;
    rw_safety_run_info info = base_info();
    info.line = L;
    info.wheels = wheels;
    double g = rw_safety_flange_angle(w);
    /* in the curve the flange friction is 0.5 (section value) */
    double lim = nadal_ref(g, 0.5);
    rw_safety *s = NULL;
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    double pos = 110.25;
    assert_int_equal(push_run(s, &pos, 10, 0.5, 1.1 * lim), RW_ENUMERIC);
    const char *m = rw_error_message();
    expect_text(m, "mu 0.50) over 2.0 m at s = 110.0 to 112.0 m (section 2, curve R 60 m)");
    char want[64];
    snprintf(want, sizeof want, "Nadal limit %.2f (flange angle %.1f deg", lim, g / DEG);
    expect_text(m, want);
    rw_safety_free(s);
    /* on the straight the line default 0.3 applies: 1.1 x Nadal(0.5) is below Nadal(0.3) */
    assert_true(1.1 * lim < nadal_ref(g, 0.3));
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    pos = 20.25;
    assert_int_equal(push_run(s, &pos, 20, 0.5, 1.1 * lim), 0);
    assert_int_equal(rw_safety_finish(s, NULL), 0);
    rw_safety_free(s);
    rw_profile_free(w);
    rw_line_free(L);
}

/* ---- loss of contact ------------------------------------------------------------------ */

static void test_contact_loss(void **state)
{
    (void)state;
    rw_safety_params p = base_params(RW_SAFETY_FAULT);
    rw_safety_run_info info = base_info();
    rw_safety *s = NULL;
    double pos = 0.05;
    /* wheel 0 without a state over 1.9 m: no fault */
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    assert_int_equal(push_run(s, &pos, 19, 0.1, -1.0), 0);
    assert_int_equal(push_run(s, &pos, 5, 0.1, 0.1), 0);
    assert_int_equal(rw_safety_finish(s, NULL), 0);
    rw_safety_free(s);
    /* over 2.1 m: fault at 2.0 m */
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    pos = 500.05;
    assert_int_equal(push_run(s, &pos, 21, 0.1, -1.0), RW_ENUMERIC);
    expect_text(rw_error_message(), "loss of contact: wheel leading_left has no normal load over 2.0 m (limit 2.0 m) "
                                    "at s = 500.0 to 502.0 m, rail step 3, wheel step 5");
    rw_safety_free(s);
    /* a state with N = 0 is no load either; wheel 3 */
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    int rc = 0;
    for (int i = 0; i < 30 && rc == 0; i++) {
        for (int w = 0; w < 4 && rc == 0; w++) {
            rw_contact_state st = state_yq(w, 0.05 + 0.1 * i, 0.1, 0.05, w == 3 ? 0.0 : 30e3, 0.0);
            rc = rw_safety_push(s, &st);
        }
    }
    assert_int_equal(rc, RW_ENUMERIC);
    expect_text(rw_error_message(), "wheel pair2_right has no normal load over 2.0 m");
    rw_safety_free(s);
    /* samples without any state (every wheel unloaded), each 0.5 m (sample_distance) */
    info.sample_distance = 0.5;
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    assert_int_equal(push_sample(s, 0.25, 0.5, 0.1), 0);
    assert_int_equal(rw_safety_end_sample(s, 0.25), 0);
    for (int i = 1; i <= 3; i++)
        assert_int_equal(rw_safety_end_sample(s, 0.25 + 0.5 * i), 0);
    assert_int_equal(rw_safety_end_sample(s, 2.25), RW_ENUMERIC);
    expect_text(rw_error_message(), "wheel leading_left has no normal load over 2.0 m (limit 2.0 m) at s = 0.5 to 2.5 m");
    rw_safety_free(s);
    /* warn: counted, no fault */
    p.contact_loss.action = RW_SAFETY_WARN;
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    pos = 0.05;
    assert_int_equal(push_run(s, &pos, 30, 0.1, -1.0), 0);
    assert_int_equal(rw_safety_finish(s, NULL), 0);
    assert_int_equal(rw_safety_warnings(s, RW_SAFETY_CONTACT_LOSS), 1);
    rw_safety_free(s);
}

/* ---- lateral excursion ---------------------------------------------------------------- */

static void test_excursion(void **state)
{
    (void)state;
    rw_safety_params p = base_params(RW_SAFETY_FAULT);
    rw_safety_run_info info = base_info();
    rw_safety *s = NULL;
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    assert_int_equal(push_sample(s, 300.25, 0.5, 0.1), 0);
    assert_int_equal(rw_safety_end_sample(s, 300.25), 0);
    assert_int_equal(rw_safety_lateral(s, 0, 300.25, 0.0139), 0);
    assert_int_equal(rw_safety_lateral(s, 1, 300.25, -0.0139), 0);
    assert_int_equal(rw_safety_lateral(s, 0, 300.25, 0.0145), RW_ENUMERIC);
    expect_text(rw_error_message(), "lateral excursion: the wheelset of wheel leading_left moved 14.5 mm to the left, "
                                    "beyond the contact-geometry table (dynamics.y_range 14.0 mm) over 0.5 m at s = "
                                    "300.0 to 300.5 m, rail step 3, wheel step 5");
    rw_safety_free(s);

    /* over a distance of 1 m: the second sample beyond raises it; the right side */
    p.excursion.distance = 1.0;
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    double pos = 10.25;
    for (int i = 0; i < 3; i++, pos += 0.5) {
        assert_int_equal(push_sample(s, pos, 0.5, 0.1), 0);
        assert_int_equal(rw_safety_end_sample(s, pos), 0);
        int rc = rw_safety_lateral(s, 1, pos, -0.015);
        assert_int_equal(rc, i == 1 ? RW_ENUMERIC : 0);
        if (rc < 0)
            break;
    }
    expect_text(rw_error_message(), "wheel pair2_right moved 15.0 mm to the right");
    expect_text(rw_error_message(), "over 1.0 m at s = 10.0 to 11.0 m");
    rw_safety_free(s);

    /* margin 0.9 of the range; y_range 0 switches the check off */
    p.excursion.distance = 0.0;
    p.excursion.margin = 0.9;
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    assert_int_equal(push_sample(s, 0.25, 0.5, 0.1), 0);
    assert_int_equal(rw_safety_end_sample(s, 0.25), 0);
    assert_int_equal(rw_safety_lateral(s, 0, 0.25, 0.0130), RW_ENUMERIC);
    expect_text(rw_error_message(), "(0.90 x dynamics.y_range = 12.6 mm)");
    rw_safety_free(s);
    info.y_range = 0.0;
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    assert_int_equal(rw_safety_lateral(s, 0, 0.25, 0.05), 0);
    rw_safety_free(s);
}

/* ---- NaN / Inf, forwarding ------------------------------------------------------------ */

static void test_nonfinite(void **state)
{
    (void)state;
    rw_safety_params p = base_params(RW_SAFETY_FAULT);
    rw_safety_run_info info = base_info();
    counter c = {0};
    rw_contact_sink next = {count_push, &c};
    rw_safety *s = NULL;
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    rw_contact_sink k = rw_safety_sink(s, &next);
    rw_contact_state st = state_yq(0, 12.5, 0.5, 60.0 * DEG, 30e3, 0.3);
    assert_int_equal(k.push(k.ctx, &st), 0);
    assert_int_equal(c.n, 1);
    st.Fy = NAN;
    assert_int_equal(k.push(k.ctx, &st), RW_ENUMERIC);
    assert_int_equal(c.n, 1); /* not forwarded */
    expect_text(rw_error_message(), "non-finite contact state: wheel leading_left, contact point 1: Fy = nan at s = "
                                    "12.5 m, rail step 3, wheel step 5");
    st = state_yq(3, 13.0, 0.5, 0.05, 30e3, 0.0);
    st.N = INFINITY;
    assert_int_equal(k.push(k.ctx, &st), RW_ENUMERIC);
    expect_text(rw_error_message(), "wheel pair2_right, contact point 0: N = inf");
    st = state_yq(1, NAN, 0.5, 0.05, 30e3, 0.0);
    st.t = 1.0;
    assert_int_equal(k.push(k.ctx, &st), RW_ENUMERIC);
    expect_text(rw_error_message(), "distance = nan at an unknown position");
    rw_safety_free(s);
    /* off: forwarded as it is */
    p.nonfinite.action = RW_SAFETY_OFF;
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    k = rw_safety_sink(s, &next);
    st = state_yq(0, 12.5, 0.5, 60.0 * DEG, 30e3, 0.3);
    st.Mz = NAN;
    assert_int_equal(k.push(k.ctx, &st), 0);
    assert_int_equal(c.n, 2);
    assert_true(isnan(c.last.Mz));
    rw_safety_free(s);
}

static void test_forwarding_and_disabled(void **state)
{
    (void)state;
    rw_safety_params p = base_params(RW_SAFETY_FAULT);
    rw_safety_run_info info = base_info();
    counter c = {0};
    rw_contact_sink next = {count_push, &c};
    rw_safety *s = NULL;
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    rw_contact_sink k = rw_safety_sink(s, &next);
    for (int i = 0; i < 100; i++) {
        rw_contact_state st = state_yq(i % 4, 0.25 + 0.5 * (i / 4), 0.5, 0.05 + 0.01 * i, 20e3 + i, 0.01 * i);
        assert_int_equal(k.push(k.ctx, &st), 0);
        assert_int_equal(c.n, (size_t)i + 1);
        assert_memory_equal(&c.last, &st, sizeof st); /* unchanged */
    }
    assert_int_equal(rw_safety_finish(s, NULL), 0);
    rw_safety_free(s);

    /* enabled: false checks nothing */
    p.enabled = 0;
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    k = rw_safety_sink(s, &next);
    double pos = 0.05, lim = nadal_ref(70.0 * DEG, 0.36);
    assert_int_equal(push_run(s, &pos, 50, 0.1, 2.0 * lim), 0);
    rw_contact_state st = state_yq(0, pos, 0.1, 0.05, 30e3, 0.0);
    st.N = NAN;
    assert_int_equal(k.push(k.ctx, &st), 0);
    assert_int_equal(rw_safety_lateral(s, 0, pos, 1.0), 0);
    assert_int_equal(rw_safety_finish(s, NULL), 0);
    rw_safety_free(s);

    /* bad wheel index and bad set-up */
    p.enabled = 1;
    assert_int_equal(rw_safety_new(&s, &p, &info), 0);
    st = state_yq(7, 1.0, 0.1, 0.05, 30e3, 0.0);
    assert_int_equal(rw_safety_push(s, &st), RW_EINTERNAL);
    rw_safety_free(s);
    info.nwheels = 3;
    assert_int_equal(rw_safety_new(&s, &p, &info), RW_EINPUT);
    assert_null(s);
    rw_safety_free(NULL);
}

/* ---- a real run: rw_safety_run around the dynamics ----------------------------------- */

/* A free wheelset (no suspension) on an analytic cone, straight track: the
 * kinematic (Klingel) oscillation keeps about its initial amplitude. */
static rw_vehicle *free_wheelset(void)
{
    rw_vehicle_body b;
    memset(&b, 0, sizeof b);
    b.name = "ws";
    b.type = RW_BODY_WHEELSET;
    b.mass = 1500;
    b.Iz = 700;
    b.Iy = 100;
    b.cg_height = 0.46;
    b.wheel_radius = 0.46;
    b.flange_back = 1.360;
    b.contact_spacing = 1.5;
    rw_vehicle_params p;
    memset(&p, 0, sizeof p);
    p.name = "free wheelset";
    p.bodies = &b;
    p.nbodies = 1;
    p.rotating_mass = 1.0;
    rw_vehicle *v = NULL;
    assert_int_equal(rw_vehicle_new(&v, &p), 0);
    return v;
}

typedef struct failing_cone {
    rw_dyn_cone cone;
    long calls, fail_after; /* the geometry has no contact after this many calls */
} failing_cone;

static int failing_lookup(void *ctx, double y, double yaw, rw_wrgeom_state *out)
{
    failing_cone *f = ctx;
    if (f->fail_after >= 0 && ++f->calls > f->fail_after)
        return -1;
    return rw_dyn_cone_lookup(&f->cone, y, yaw, out);
}

static long geometry_calls; /* of the last run_case */

static int run_case(rw_safety_params *p, double y_range, long fail_after, size_t *nstates)
{
    rw_vehicle *v = free_wheelset();
    rw_line_section sec = {RW_LINE_STRAIGHT, 60, 0, 0, 0, 0, 0, 0};
    rw_line_params lp;
    memset(&lp, 0, sizeof lp);
    lp.gauge = 1.435;
    lp.contact_spacing = 1.5;
    lp.mu_tread = lp.mu_flange = 0.4;
    lp.sections = &sec;
    lp.nsections = 1;
    lp.speed.mode = RW_LINE_SPEED_CONSTANT;
    lp.speed.max_speed = 3.0;
    lp.speed.grid = 1;
    rw_line *L = NULL;
    assert_int_equal(rw_line_new(&L, &lp), 0);
    rw_dyn_options o = RW_DYN_OPTIONS_INIT;
    o.creep_law = RW_DYN_CREEP_LINEAR;
    o.sample_distance = 0.5;
    failing_cone fc = {{0.46, 0.1, 0.75, 1.0 / 0.3, 1.0 / 0.3}, 0, fail_after};
    if (fail_after < 0)
        fc.fail_after = LONG_MAX; /* count the calls */
    rw_dynamics *d = NULL;
    assert_int_equal(rw_dynamics_new(&d, v, L, NULL, &o), 0);
    assert_int_equal(rw_dynamics_set_geometry_fn(d, 0, failing_lookup, &fc), 0);
    assert_int_equal(rw_dynamics_set_initial(d, 0, 2e-3, 0, 0, 0), 0);
    rw_safety_run_info info;
    memset(&info, 0, sizeof info);
    info.line = L;
    info.vehicle = v;
    info.nwheels = 2;
    info.y_range = y_range;
    info.sample_distance = 0.5;
    info.rail_step = info.wheel_step = 1;
    counter c = {0};
    rw_contact_sink next = {count_push, &c};
    int rc = rw_safety_run(p, &info, d, &next, NULL, NULL, NULL);
    *nstates = c.n;
    geometry_calls = fc.calls;
    rw_dynamics_free(d);
    rw_line_free(L);
    rw_vehicle_free(v);
    return rc;
}

static void test_run_wrapper(void **state)
{
    (void)state;
    rw_safety_params p = base_params(RW_SAFETY_FAULT);
    size_t n_on = 0, n_off = 0;
    /* inside a 14 mm table: the same states as without the checks */
    assert_int_equal(run_case(&p, 0.014, -1, &n_on), 0);
    long calls = geometry_calls;
    rw_safety_params off = p;
    off.enabled = 0;
    assert_int_equal(run_case(&off, 0.014, -1, &n_off), 0);
    assert_true(n_on > 200);
    assert_int_equal(n_on, n_off);
    /* a 1.5 mm table: the wheelset starting 2 mm to the left is beyond it at once */
    assert_int_equal(run_case(&p, 1.5e-3, -1, &n_on), RW_ENUMERIC);
    expect_text(rw_error_message(), "lateral excursion: the wheelset of wheel leading_left moved 2.0 mm to the left, "
                                    "beyond the contact-geometry table (dynamics.y_range 1.5 mm) over 0.5 m at s = "
                                    "0.0 to 0.5 m (section 1, straight), rail step 1, wheel step 1");
    /* the dynamics' own failure gets the position of the last finished sample */
    assert_int_equal(run_case(&p, 0.014, calls / 2, &n_on), RW_ENUMERIC);
    expect_text(rw_error_message(), "after the sample at s = ");
    expect_text(rw_error_message(), " m (section 1, straight): dynamics: pair 0: no contact");
    assert_int_equal(run_case(&p, 0.014, 0, &n_on), RW_ENUMERIC);
    expect_text(rw_error_message(), "in the first sample of the run: dynamics: pair 0: no contact");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_and_schema),   cmocka_unit_test(test_yq_window),
        cmocka_unit_test(test_yq_warn_summary),       cmocka_unit_test(test_yq_margin_and_qmin),
        cmocka_unit_test(test_flange_angle_s1002),    cmocka_unit_test(test_limit_from_profile_and_line),
        cmocka_unit_test(test_contact_loss),          cmocka_unit_test(test_excursion),
        cmocka_unit_test(test_nonfinite),             cmocka_unit_test(test_forwarding_and_disabled),
        cmocka_unit_test(test_run_wrapper),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
