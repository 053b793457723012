/* Tests for the global creep-force laws and the slip-dependent friction:
 * linear limits, saturation limits, the law table. */
#include "rw_test_support.h"

#include <math.h>
#include <string.h>

#include "railwear/creep.h"
#include "railwear/error.h"
#include "railwear/fastsim.h"
#include "railwear/friction.h"
#include "railwear/kalker.h"
#include "railwear/profgen.h"
#include "railwear/wrgeom.h"

static rw_creep_input base_input(void)
{
    rw_creep_input in = { 0 };
    in.a = 6.304e-3;
    in.b = 12.61e-3;
    in.G = 82e9;
    in.nu = 0.28;
    in.N = 106.7e3;
    in.mu = 0.33;
    in.V = 10.0;
    return in;
}

static void linear(const rw_creep_input *in, double *Fx, double *Fy, double *Mz)
{
    rw_kalker_cij C;
    assert_int_equal(rw_kalker_coefficients(&C, in->a / in->b, in->nu), 0);
    rw_kalker_forces(Fx, Fy, Mz, &C, in->a, in->b, in->G, in->xi, in->eta, in->phi);
}

static void test_table(void **state)
{
    (void)state;
    const char *names[] = { "linear", "she", "polach", "fastsim" };
    for (int i = 0; i < 4; i++) {
        const rw_creep_law *l = rw_creep_law_find(names[i]);
        assert_non_null(l);
        assert_string_equal(l->name, names[i]);
        assert_non_null(l->solve);
    }
    assert_null(rw_creep_law_find("kalker2"));
    rw_creep_input in = base_input();
    rw_creep_output out;
    assert_int_equal(rw_creep_solve(&out, "nonsense", &in, NULL), RW_EINPUT);
    assert_non_null(strstr(rw_error_message(), "polach"));
    /* fastsim needs a workspace */
    rw_creep_params par = RW_CREEP_PARAMS_INIT;
    assert_int_equal(rw_creep_solve(&out, "fastsim", &in, &par), RW_EINPUT);
    in.a = -1.0;
    assert_int_equal(rw_creep_solve(&out, "linear", &in, NULL), RW_EINPUT);
}

static void test_linear(void **state)
{
    (void)state;
    rw_creep_input in = base_input();
    in.xi = 2e-3;
    in.eta = -1e-3;
    in.phi = 0.5;
    rw_creep_output out;
    assert_int_equal(rw_creep_solve(&out, "linear", &in, NULL), 0);
    double Fx, Fy, Mz;
    linear(&in, &Fx, &Fy, &Mz);
    assert_close(out.Fx, Fx, 1e-14, 0.0);
    assert_close(out.Fy, Fy, 1e-14, 0.0);
    assert_close(out.Mz, Mz, 1e-14, 0.0);
}

static void test_she(void **state)
{
    (void)state;
    rw_creep_input in = base_input();
    double Fx, Fy, Mz, muN = in.mu * in.N;
    rw_creep_output out;
    /* small creepage: linear; F'/F = 1 - u/3 + u^2/27 */
    in.xi = 1e-6;
    in.eta = 5e-7;
    linear(&in, &Fx, &Fy, &Mz);
    assert_int_equal(rw_creep_solve(&out, "she", &in, NULL), 0);
    double u = hypot(Fx, Fy) / muN;
    assert_close(out.Fx, Fx, 0.002, 0.0);
    assert_close(out.Fx / Fx, 1 - u / 3 + u * u / 27, 1e-12, 0.0);
    /* u = 1.5: F' = mu N (1.5 - 0.75 + 0.125) */
    in.eta = 0.0;
    in.xi = 1.0;
    linear(&in, &Fx, &Fy, &Mz);
    in.xi = 1.5 * muN / fabs(Fx);
    assert_int_equal(rw_creep_solve(&out, "she", &in, NULL), 0);
    assert_close(-out.Fx, 0.875 * muN, 1e-12, 0.0);
    /* saturation: u >= 3 gives exactly mu N, direction kept */
    for (double xi = 3.0 * muN / fabs(Fx) * 1.0000001; xi < 1.0; xi *= 3.0) {
        in.xi = xi;
        in.eta = -0.5 * xi;
        rw_creep_output o;
        assert_int_equal(rw_creep_solve(&o, "she", &in, NULL), 0);
        assert_close(hypot(o.Fx, o.Fy), muN, 1e-12, 0.0);
        double lx, ly, lm;
        linear(&in, &lx, &ly, &lm);
        assert_close(o.Fy / o.Fx, ly / lx, 1e-12, 0.0);
    }
    /* u = 3 is continuous and F' is monotone below */
    double prev = 0.0;
    for (double uu = 0.05; uu <= 3.0; uu += 0.05) {
        in.xi = uu * muN / fabs(Fx);
        in.eta = 0.0;
        assert_int_equal(rw_creep_solve(&out, "she", &in, NULL), 0);
        assert_true(-out.Fx > prev);
        prev = -out.Fx;
    }
    assert_close(prev, muN, 1e-9, 0.0);
}

static void test_polach(void **state)
{
    (void)state;
    rw_creep_input in = base_input();
    rw_creep_params par = RW_CREEP_PARAMS_INIT;
    rw_creep_output out;
    double Fx, Fy, Mz, muN = in.mu * in.N;
    /* small creepage: initial slope (kA + kS)/2 of Kalker's */
    in.xi = 1e-7;
    linear(&in, &Fx, &Fy, &Mz);
    assert_int_equal(rw_creep_solve(&out, "polach", &in, &par), 0);
    assert_close(out.Fx, Fx, 1e-4, 0.0);
    par.polach_kA = 0.8;
    par.polach_kS = 0.4;
    assert_int_equal(rw_creep_solve(&out, "polach", &in, &par), 0);
    assert_close(out.Fx, 0.6 * Fx, 1e-4, 0.0);
    /* large creepage: mu N */
    par.polach_kA = par.polach_kS = 1.0;
    in.xi = 0.5;
    in.eta = 0.3;
    assert_int_equal(rw_creep_solve(&out, "polach", &in, &par), 0);
    assert_close(hypot(out.Fx, out.Fy), muN, 5e-3, 0.0);
    assert_close(out.Fy / out.Fx, 0.6, 1e-12, 0.0);
    /* with kA < 1: the maximum (adhesion limit) and then mu N at infinite slip */
    par.polach_kA = 0.5;
    par.polach_kS = 0.2;
    in.eta = 0.0;
    in.xi = 10.0;
    assert_int_equal(rw_creep_solve(&out, "polach", &in, &par), 0);
    assert_close(-out.Fx, muN, 5e-3, 0.0);
    /* falling friction: mu(V s) -> mu0 A0 at large slip */
    rw_friction dry = RW_FRICTION_DRY_INIT;
    par.polach_kA = par.polach_kS = 1.0;
    par.friction = &dry;
    in.xi = 1.0;
    in.V = 100.0;
    assert_int_equal(rw_creep_solve(&out, "polach", &in, &par), 0);
    assert_close(-out.Fx, rw_friction_mu(&dry, 100.0) * in.N, 5e-3, 0.0);
    /* small spin: Kalker's spin force -G c^3 C23 phi */
    par.friction = NULL;
    in = base_input();
    in.phi = 1e-4;
    linear(&in, &Fx, &Fy, &Mz);
    assert_int_equal(rw_creep_solve(&out, "polach", &in, &par), 0);
    assert_close(out.Fy, Fy, 1e-3, 0.0);
    assert_close(out.Mz, Mz, 1e-3, 0.0);
    /* sign symmetry */
    rw_creep_output o2;
    in.xi = 2e-3;
    in.eta = 1e-3;
    in.phi = 0.3;
    assert_int_equal(rw_creep_solve(&out, "polach", &in, &par), 0);
    in.xi = -in.xi;
    in.eta = -in.eta;
    in.phi = -in.phi;
    assert_int_equal(rw_creep_solve(&o2, "polach", &in, &par), 0);
    assert_close(o2.Fx, -out.Fx, 1e-12, 0.0);
    assert_close(o2.Fy, -out.Fy, 1e-12, 0.0);
    assert_close(o2.Mz, -out.Mz, 1e-12, 0.0);
    par.polach_kS = 1.5;
    assert_int_equal(rw_creep_solve(&out, "polach", &in, &par), RW_EINPUT);
}

static void test_fastsim_law(void **state)
{
    (void)state;
    rw_fastsim_ws *ws = rw_fastsim_ws_new(30, 30);
    rw_creep_params par = RW_CREEP_PARAMS_INIT;
    par.ws = ws;
    rw_creep_input in = base_input();
    in.xi = 1e-3;
    in.eta = 5e-4;
    in.phi = 0.2;
    rw_creep_output out;
    assert_int_equal(rw_creep_solve(&out, "fastsim", &in, &par), 0);
    rw_fastsim_input fi = RW_FASTSIM_INPUT_INIT;
    fi.a = in.a;
    fi.b = in.b;
    fi.G = in.G;
    fi.nu = in.nu;
    fi.N = in.N;
    fi.mu = in.mu;
    fi.xi = in.xi;
    fi.eta = in.eta;
    fi.phi = in.phi;
    fi.V = in.V;
    rw_fastsim_result r;
    assert_int_equal(rw_fastsim_solve(ws, &fi, &r), 0);
    assert_close(out.Fx, r.Fx, 1e-15, 0.0);
    assert_close(out.Fy, r.Fy, 1e-15, 0.0);
    assert_close(out.slip_fraction, r.slip_fraction, 1e-15, 0.0);
    /* the four laws agree in the linear range */
    in.xi = 1e-6;
    in.eta = 0.0;
    in.phi = 0.0;
    const char *names[] = { "linear", "she", "polach", "fastsim" };
    double ref = 0.0;
    for (int i = 0; i < 4; i++) {
        assert_int_equal(rw_creep_solve(&out, names[i], &in, &par), 0);
        if (i == 0)
            ref = out.Fx;
        assert_close(out.Fx, ref, 0.01, 0.0);
    }
    rw_fastsim_ws_free(ws);
}

static void test_friction(void **state)
{
    (void)state;
    rw_friction f = RW_FRICTION_DRY_INIT;
    assert_close(rw_friction_mu(&f, 0.0), 0.55, 1e-15, 0.0);
    assert_close(rw_friction_mu(&f, 1e6), 0.55 * 0.4, 1e-12, 0.0);
    /* 001 eq. 8 at s = 2 m/s */
    assert_close(rw_friction_mu(&f, 2.0), 0.55 * (0.6 * exp(-1.2) + 0.4), 1e-15, 0.0);
    assert_close(rw_friction_mu(&f, -2.0), rw_friction_mu(&f, 2.0), 1e-15, 0.0);
    double h = 1e-6;
    assert_close(rw_friction_dmu(&f, 1.0), (rw_friction_mu(&f, 1.0 + h) - rw_friction_mu(&f, 1.0 - h)) / (2 * h),
                 1e-7, 0.0);
    rw_friction c = RW_FRICTION_COULOMB_INIT(0.3);
    assert_close(rw_friction_mu(&c, 5.0), 0.3, 1e-15, 0.0);
    assert_int_equal(rw_friction_check(&f), 0);
    rw_friction bad = { 0.5, 1.5, 0.6 };
    assert_int_equal(rw_friction_check(&bad), RW_EINPUT);
    bad = (rw_friction){ -0.1, 0.4, 0.6 };
    assert_int_equal(rw_friction_check(&bad), RW_EINPUT);
}

/* Lateral creepage of a contact point: on the tread (delta = 0) the plain
 * (dy/dt - V psi) of the wheelset; on a rigid conical flange with its exact lead
 * x = r tan(delta) psi the usual -psi / cos(delta) (Garg & Dukkipati). */
static void test_lateral_creepage_formula(void **state)
{
    (void)state;
    const double V = 20, psi = 0.01, yd = 0.05, r0 = 0.46;
    /* tread: no lead, no vertical motion */
    assert_close(rw_creep_lateral_velocity(1, yd - V * psi, 0, 0, 0, 1), yd - V * psi, 1e-15, 0);
    assert_close(rw_creep_lateral_velocity(-1, yd - V * psi, 0, 0, 0, 1), -(yd - V * psi), 1e-15, 0);
    /* flange, left (sg +1, x > 0 for psi > 0) and right (x < 0) */
    for (double del = 0.2; del < 1.3; del += 0.1) {
        double x = r0 * tan(del) * psi;
        double eL = rw_creep_lateral_velocity(1, -V * psi, 0, V * x / r0, sin(del), cos(del)) / V;
        double eR = rw_creep_lateral_velocity(-1, -V * psi, 0, -V * x / r0, sin(del), cos(del)) / V;
        assert_close(eL, -psi / cos(del), 1e-12, 0);
        assert_close(eR, psi / cos(del), 1e-12, 0);
    }
    /* the vertical term enters with sin(delta) */
    assert_close(rw_creep_lateral_velocity(1, 0, 0.3, 0, sin(0.5), cos(0.5)), 0.3 * sin(0.5), 1e-15, 0);
}

/* The same on real profiles: S1002 on 60E1 1:40, a wheelset yawed by 10 mrad and
 * shifted 6.5 mm into flange contact (delta 1.17 rad); the contact lead x of the geometry makes the yaw part
 * of the lateral creepage -sg psi / cos(delta) within the r / r0 of the flange point
 * (without the lead it would be -sg psi cos(delta), 1/cos^2 = 4-8 times smaller). */
static void test_lateral_creepage_flange(void **state)
{
    (void)state;
    rw_profile *w = NULL, *r = NULL;
    rw_wrgeom *g = NULL;
    assert_int_equal(rw_profgen_by_name(&w, "s1002"), 0);
    assert_int_equal(rw_profgen_by_name(&r, "60e1"), 0);
    assert_int_equal(rw_wrgeom_new(&g, w, w, r, r, NULL), 0);
    const double V = 20, psi = 0.01, r0 = 0.46;
    for (int s = 0; s < 2; s++) {
        double sg = s == 0 ? 1 : -1;
        rw_wrgeom_state st;
        assert_int_equal(rw_wrgeom_solve(g, sg * 6.5e-3, psi, &st), 0);
        const rw_wrgeom_point *pt = &st.side[s].p[0];
        double del = pt->contact_angle;
        assert_true(del > 1.0); /* flange */
        double eta = rw_creep_lateral_velocity(sg, -V * psi, 0, V * pt->x / r0, sin(del), cos(del)) / V;
        double usual = -sg * psi / cos(del) * (cos(del) * cos(del) + pt->rolling_radius / r0 * sin(del) * sin(del));
        print_message("side %d: delta %.3f rad, x %.2f mm, eta %.5f, -sg psi/cos %.5f\n", s, del, pt->x * 1e3, eta,
                      -sg * psi / cos(del));
        assert_close(eta, usual, 0.05, 0);
        assert_close(eta, -sg * psi / cos(del), 0.10, 0);
    }
    rw_wrgeom_free(g);
    rw_profile_free(w);
    rw_profile_free(r);
}

int main(void)
{
    rw_error_init_gsl();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table),   cmocka_unit_test(test_linear),
        cmocka_unit_test(test_she),     cmocka_unit_test(test_polach),
        cmocka_unit_test(test_fastsim_law), cmocka_unit_test(test_friction),
        cmocka_unit_test(test_lateral_creepage_formula), cmocka_unit_test(test_lateral_creepage_flange),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
