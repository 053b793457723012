/* railwear — global creep-force laws (PHYSICS §5). */
#include "railwear/creep.h"

#include <math.h>
#include <string.h>

#include "railwear/error.h"
#include "railwear/kalker.h"

static int check_input(const rw_creep_input *in)
{
    if (!(in->a > 0.0) || !(in->b > 0.0) || !isfinite(in->a) || !isfinite(in->b))
        return RW_ERROR(RW_EINPUT, "creep law: semi-axes a = %g, b = %g m must be > 0", in->a, in->b);
    if (!(in->G > 0.0) || !isfinite(in->G))
        return RW_ERROR(RW_EINPUT, "creep law: shear modulus G = %g Pa must be > 0", in->G);
    if (!(in->nu >= 0.0 && in->nu <= 0.5))
        return RW_ERROR(RW_EINPUT, "creep law: Poisson ratio %g must be in [0, 0.5]", in->nu);
    if (!(in->N >= 0.0) || !isfinite(in->N))
        return RW_ERROR(RW_EINPUT, "creep law: normal force N = %g must be >= 0", in->N);
    if (!(in->mu >= 0.0) || !isfinite(in->mu))
        return RW_ERROR(RW_EINPUT, "creep law: friction coefficient %g must be >= 0", in->mu);
    if (!isfinite(in->xi) || !isfinite(in->eta) || !isfinite(in->phi))
        return RW_ERROR(RW_EINPUT, "creep law: creepages must be finite");
    return 0;
}

int rw_creep_linear(rw_creep_output *out, const rw_creep_input *in, const rw_creep_params *par)
{
    (void)par;
    RW_CHECK(check_input(in));
    rw_kalker_cij C;
    RW_CHECK(rw_kalker_coefficients(&C, in->a / in->b, in->nu));
    rw_kalker_forces(&out->Fx, &out->Fy, &out->Mz, &C, in->a, in->b, in->G, in->xi, in->eta,
                     in->phi);
    out->slip_fraction = -1.0;
    return 0;
}

int rw_creep_she(rw_creep_output *out, const rw_creep_input *in, const rw_creep_params *par)
{
    RW_CHECK(rw_creep_linear(out, in, par));
    double F = hypot(out->Fx, out->Fy), muN = in->mu * in->N;
    if (!(F > 0.0))
        return 0;
    double Fs;
    if (!(muN > 0.0)) {
        Fs = 0.0;
    } else {
        /* 002 eq. 5 */
        double u = F / muN;
        Fs = u <= 3.0 ? muN * (u - u * u / 3.0 + u * u * u / 27.0) : muN;
    }
    double s = Fs / F;
    out->Fx *= s;
    out->Fy *= s;
    out->Mz *= s;
    return 0;
}

/* Polach: creep part eps and saturation (Wear 258 (2005) 992, with kA, kS). */
int rw_creep_polach(rw_creep_output *out, const rw_creep_input *in, const rw_creep_params *par)
{
    RW_CHECK(check_input(in));
    double kA = par ? par->polach_kA : 1.0, kS = par ? par->polach_kS : 1.0;
    if (!(kA > 0.0 && kA <= 1.0) || !(kS > 0.0 && kS <= kA))
        return RW_ERROR(RW_EINPUT, "Polach: need 0 < kS <= kA <= 1 (kA = %g, kS = %g)", kA, kS);
    const rw_friction *fr = par ? par->friction : NULL;
    if (fr)
        RW_CHECK(rw_friction_check(fr));
    rw_kalker_cij C;
    RW_CHECK(rw_kalker_coefficients(&C, in->a / in->b, in->nu));
    const double a = in->a, b = in->b, G = in->G, Q = in->N;
    const double sx = in->xi, sy = in->eta, phi = in->phi;
    double s = hypot(sx, sy);
    /* slip-dependent friction at the slip speed w = V s (Polach 2005) */
    double mu = fr ? rw_friction_mu(fr, in->V * s) : in->mu;
    double lin_Fx, lin_Fy, lin_Mz;
    rw_kalker_forces(&lin_Fx, &lin_Fy, &lin_Mz, &C, a, b, G, sx, sy, phi);
    out->Fx = out->Fy = out->Mz = 0.0;
    out->slip_fraction = -1.0;
    if (!(Q > 0.0) || !(mu > 0.0))
        return 0;
    double muQ = mu * Q;
    double Fc = 0.0, ratio = 1.0;
    if (s > 0.0) {
        double cjj = hypot(C.C11 * sx / s, C.C22 * sy / s);
        /* eps = (2/3) C pi a^2 b s / (Q mu), C = (3/8) (G/a) cjj */
        double eps = 0.25 * G * M_PI * a * b * cjj * s / muQ;
        double ke = kA * eps;
        Fc = 2.0 * muQ / M_PI * (ke / (1.0 + ke * ke) + atan(kS * eps));
        out->Fx = -Fc * sx / s;
        out->Fy = -Fc * sy / s;
        double Flin = G * a * b * cjj * s;
        ratio = Fc / Flin;
    }
    /* spin: lateral force of Polach (1999) eqs. for the spin part */
    if (phi != 0.0) {
        double syc = fabs(sy + phi * a) > fabs(sy) ? sy + phi * a : sy;
        double sc = hypot(sx, syc);
        double cap = 1.0 + 6.3 * (1.0 - exp(-a / b));
        double epsM = 8.0 / 3.0 * G * b * sqrt(a * b) / muQ * C.C23 * sc / cap;
        double e2 = epsM * epsM;
        double d = (e2 - 1.0) / (e2 + 1.0);
        double om = 1.0 - d * d;
        double KM = fabs(epsM) * (d * d * d / 3.0 - d * d / 2.0 + 1.0 / 6.0) - sqrt(om * om * om) / 3.0;
        /* Polach's sign is that of the creepage; forces here oppose it */
        out->Fy += (9.0 / 16.0) * a * muQ * KM * cap * phi / sc;
    }
    /* spin moment: linear moment scaled by the creep saturation ratio */
    out->Mz = lin_Mz * (s > 0.0 ? ratio : 1.0);
    if (s == 0.0 && phi != 0.0) {
        double Fl = fabs(lin_Fy);
        out->Mz = Fl > 0.0 ? lin_Mz * fabs(out->Fy) / Fl : 0.0;
    }
    return 0;
}

int rw_creep_fastsim(rw_creep_output *out, const rw_creep_input *in, const rw_creep_params *par)
{
    if (!par || !par->ws)
        return RW_ERROR(RW_EINPUT, "creep law fastsim needs a FASTSIM workspace in the parameters");
    RW_CHECK(check_input(in));
    const rw_fastsim_input fi = {.a = in->a, .b = in->b, .G = in->G, .nu = in->nu, .N = in->N, .mu = in->mu,
                                 .xi = in->xi, .eta = in->eta, .phi = in->phi, .V = in->V > 0.0 ? in->V : 1.0,
                                 .bound = par->bound, .flex = par->flex, .friction = par->friction};
    rw_fastsim_result r;
    RW_CHECK(rw_fastsim_solve(par->ws, &fi, &r));
    out->Fx = r.Fx;
    out->Fy = r.Fy;
    out->Mz = r.Mz;
    out->slip_fraction = r.slip_fraction;
    return 0;
}

const rw_creep_law rw_creep_laws[] = {
    { "linear", rw_creep_linear, "Kalker's linear theory (no saturation)" },
    { "she", rw_creep_she, "Shen-Hedrick-Elkins saturation of the linear forces (002 eq. 5)" },
    { "polach", rw_creep_polach, "Polach's method with reduction factors kA, kS (2005)" },
    { "fastsim", rw_creep_fastsim, "Kalker's FASTSIM on the contact grid" },
    { NULL, NULL, NULL },
};

const rw_creep_law *rw_creep_law_find(const char *name)
{
    if (!name)
        return NULL;
    for (const rw_creep_law *l = rw_creep_laws; l->name; l++)
        if (strcmp(l->name, name) == 0)
            return l;
    return NULL;
}

int rw_creep_solve(rw_creep_output *out, const char *law, const rw_creep_input *in,
                   const rw_creep_params *par)
{
    const rw_creep_law *l = rw_creep_law_find(law);
    if (!l)
        return RW_ERROR(RW_EINPUT, "unknown creep law '%s' (known: linear, she, polach, fastsim)",
                        law ? law : "(null)");
    return l->solve(out, in, par);
}

double rw_creep_lateral_velocity(double sg, double dydt_minus_Vpsi, double vz, double omega_x, double sin_delta,
                                  double cos_delta)
{
    return sg * dydt_minus_Vpsi * cos_delta + (vz - omega_x) * sin_delta;
}
