/* railwear — track irregularities (see irregularity.h). */
#include "railwear/irregularity.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include "railwear/error.h"
#include "railwear/irrmeas.h"

const char *const rw_irregularity_type_names[] = {"none", "sine", "psd", "measured", NULL};
static const char *const band_names[] = {"d1", "d2", "d1_d2", "raw", NULL};
static const char *const outside_names[] = {"error", "zero", NULL};
const char *const rw_irregularity_spectrum_names[] = {"german_low", "german_high", "custom", NULL};

#define IRK(f) offsetof(rw_irregularity_params, f)
static const rw_cfg_key irr_keys[] = {
    {.name = "type", .type = RW_CFG_ENUM, .def = "none", .offset = IRK(type),
     .enum_names = rw_irregularity_type_names, .help = "none, sine, psd (random from a spectrum) or measured (a recording car's CSV, `measured`); "
             "`measured` alone implies it"},
    {.name = "scale", .type = RW_CFG_DOUBLE, .min = 0, .max = 100, .def = "1", .offset = IRK(scale),
     .help = "factor applied to every irregularity channel"},
    {.name = "wavelength", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.01, .max = 1e4, .def = "20",
     .offset = IRK(wavelength), .help = "sine: wavelength"},
    {.name = "amplitude_vertical", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 0, .max = 100,
     .def = "0.5", .offset = IRK(amp_vertical), .help = "sine: vertical amplitude of each rail"},
    {.name = "amplitude_lateral", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 0, .max = 100,
     .def = "0.5", .offset = IRK(amp_lateral), .help = "sine: lateral amplitude of each rail"},
    {.name = "phase_left_right", .type = RW_CFG_DOUBLE, .unit = "deg", .scale = M_PI / 180, .min = -360, .max = 360,
     .def = "0", .offset = IRK(phase_lr), .help = "sine: phase of the right rail after the left"},
    {.name = "x_start", .type = RW_CFG_DOUBLE, .unit = "m", .def = "0", .offset = IRK(x_start),
     .help = "sine: start of the irregular stretch"},
    {.name = "x_end", .type = RW_CFG_DOUBLE, .unit = "m", .def = "1e9", .offset = IRK(x_end),
     .help = "sine: end of the irregular stretch"},
    {.name = "spectrum", .type = RW_CFG_ENUM, .def = "german_low", .offset = IRK(spectrum),
     .enum_names = rw_irregularity_spectrum_names, .help = "psd: german_low, german_high, or custom constants"},
    {.name = "Av", .type = RW_CFG_DOUBLE, .unit = "m rad", .min = 0, .max = 1, .def = "4.032e-7", .offset = IRK(Av),
     .help = "psd custom: vertical constant"},
    {.name = "Aa", .type = RW_CFG_DOUBLE, .unit = "m rad", .min = 0, .max = 1, .def = "2.119e-7", .offset = IRK(Aa),
     .help = "psd custom: alignment constant"},
    {.name = "Ag", .type = RW_CFG_DOUBLE, .unit = "m rad", .min = 0, .max = 1, .def = "0.532e-7", .offset = IRK(Ag),
     .help = "psd custom: gauge constant"},
    {.name = "omega_c", .type = RW_CFG_DOUBLE, .unit = "rad/m", .min = 1e-6, .max = 100, .def = "0.8246",
     .offset = IRK(omega_c), .help = "psd custom: cut-off frequency Wc"},
    {.name = "omega_r", .type = RW_CFG_DOUBLE, .unit = "rad/m", .min = 1e-6, .max = 100, .def = "0.0206",
     .offset = IRK(omega_r), .help = "psd custom: cut-off frequency Wr"},
    {.name = "omega_s", .type = RW_CFG_DOUBLE, .unit = "rad/m", .min = 1e-6, .max = 100, .def = "0.4380",
     .offset = IRK(omega_s), .help = "psd custom: cut-off frequency Ws"},
    {.name = "half_gauge", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.1, .max = 2, .def = "0.75",
     .offset = IRK(half_gauge), .help = "psd, measured: b, half the rail spacing (cross-level angle to height)"},
    {.name = "lambda_min", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.01, .max = 1e4, .def = "1",
     .offset = IRK(lambda_min), .help = "psd: shortest wavelength"},
    {.name = "lambda_max", .type = RW_CFG_DOUBLE, .unit = "m", .min = 0.01, .max = 1e5, .def = "100",
     .offset = IRK(lambda_max), .help = "psd: longest wavelength"},
    {.name = "harmonics", .type = RW_CFG_INT, .min = 1, .max = 100000, .def = "1000", .offset = IRK(nharmonics),
     .help = "psd: harmonics per channel"},
    {.name = "seed", .type = RW_CFG_INT, .min = 0, .max = 2147483647, .def = "1", .offset = IRK(seed),
     .help = "psd: seed of the random generator"},
    {.name = "block_length", .type = RW_CFG_DOUBLE, .unit = "m", .min = 1, .max = 1e5, .def = "200",
     .offset = IRK(block_length), .help = "psd: length of a tabulated block"},
    {.name = "measured", .type = RW_CFG_PATH, .offset = IRK(measured),
     .help = "measured: CSV of chainage_m and level/alignment per rail or level_mm, cross_level_mm, "
             "alignment_mm, gauge_mm (docs/fielddata.md), relative to this file"},
    {.name = "band", .type = RW_CFG_ENUM, .def = "d1", .offset = IRK(band), .enum_names = band_names,
     .help = "measured: EN 13848-1 wavelength band kept, d1 (3-25 m), d2 (25-70 m), d1_d2 (3-70 m) or raw"},
    {.name = "sampling_tolerance", .type = RW_CFG_DOUBLE, .min = 0.001, .max = 0.5, .def = "0.05",
     .offset = IRK(sampling_tolerance),
     .help = "measured: allowed relative deviation of a chainage step from the median step"},
    {.name = "outside", .type = RW_CFG_ENUM, .def = "error", .offset = IRK(outside), .enum_names = outside_names,
     .help = "measured: beyond the recorded chainage, error or zero (smooth rails)"},
    {.name = "chainage_start", .type = RW_CFG_DOUBLE, .unit = "m", .min = -1e8, .max = 1e8, .def = "0",
     .offset = IRK(chainage_start), .help = "measured: chainage of the record at line position 0"},
    {.name = "cross_level_base", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 100, .max = 5000,
     .def = "1500", .offset = IRK(cross_level_base),
     .help = "measured: base of the recorded cross level (EN 13848-1: 1500 mm for 1435 mm gauge)"},
    {.name = "lateral", .type = RW_CFG_BOOL, .def = "true", .offset = IRK(lateral),
     .help = "the alignment also under the lateral dynamics (contact geometry relative to the rails; "
             "gauge variation neglected); false: vertical model only"},
};

static int irr_validate(void *obj, const char *where)
{
    const rw_irregularity_params *p = obj;
    if (p->type == RW_IRR_PSD && !(p->lambda_min < p->lambda_max))
        return RW_ERROR(RW_EINPUT, "%s: lambda_min %g m must be below lambda_max %g m", where, p->lambda_min,
                        p->lambda_max);
    rw_irregularity_params *q = obj;
    int has = p->measured && p->measured[0];
    if (has && q->type == RW_IRR_NONE)
        q->type = RW_IRR_MEASURED;
    if (p->type == RW_IRR_MEASURED && !has)
        return RW_ERROR(RW_EINPUT, "%s: type measured needs `measured: FILE`", where);
    if (has && p->type != RW_IRR_MEASURED)
        return RW_ERROR(RW_EINPUT, "%s: `measured` is given with type %s; drop one of them", where,
                        rw_irregularity_type_names[p->type]);
    return 0;
}

const rw_cfg_schema rw_irregularity_schema = RW_CFG_SCHEMA("irregularity", rw_irregularity_params,
                                                           irr_keys, irr_validate);

int rw_irregularity_params_default(rw_irregularity_params *out)
{
    memset(out, 0, sizeof *out);
    out->type = RW_IRR_NONE;
    out->scale = 1;
    out->wavelength = 20;
    out->amp_vertical = out->amp_lateral = 0.5e-3;
    out->x_end = 1e9;
    out->spectrum = RW_IRR_GERMAN_LOW;
    out->Av = 4.032e-7;
    out->Aa = 2.119e-7;
    out->Ag = 0.532e-7;
    out->omega_c = 0.8246;
    out->omega_r = 0.0206;
    out->omega_s = 0.4380;
    out->half_gauge = 0.75;
    out->lambda_min = 1;
    out->lambda_max = 100;
    out->nharmonics = 1000;
    out->seed = 1;
    out->block_length = 200;
    out->band = RW_IRRMEAS_D1;
    out->sampling_tolerance = 0.05;
    out->outside = RW_IRRMEAS_OUTSIDE_ERROR;
    out->cross_level_base = 1.5;
    out->lateral = 1;
    return 0;
}

enum { NCH = 4, NSLOT = 3 };

typedef struct {
    long index;          /* block number, or LONG_MIN when empty */
    unsigned long used;  /* LRU stamp */
    double *val, *der;   /* [NCH][ns + 1] */
} block;

struct rw_irregularity {
    rw_irregularity_params p;
    double Av, Aa, Ag, wc, wr, ws;
    /* psd harmonics */
    int nh;
    double *amp, *omega, *phase; /* [NCH][nh] */
    int ns;                      /* samples per block */
    double dx;
    block slot[NSLOT];
    unsigned long clock;
    rw_irrmeas *meas; /* measured record */
    double mirror;    /* > 0: the mirrored line of this length (rw_irregularity_set_mirror) */
};

/* The spectra of the top of irregularity.h for constants A[3] = {Av, Aa, Ag}, Wc, Wr, Ws. */
static double spectrum(const double A[3], double wc, double wr, double ws, double b, int c, double w)
{
    double w2 = w * w, wc2 = wc * wc, wr2 = wr * wr, ws2 = ws * ws;
    switch (c) {
    case 0: return A[0] * wc2 / ((w2 + wr2) * (w2 + wc2));
    case 1: return A[1] * wc2 / ((w2 + wr2) * (w2 + wc2));
    case 2: return A[0] / (b * b) * wc2 * w2 / ((w2 + wr2) * (w2 + wc2) * (w2 + ws2));
    case 3: return A[2] * wc2 * w2 / ((w2 + wr2) * (w2 + wc2) * (w2 + ws2));
    default: return 0.0;
    }
}

/* German low / high disturbance constants Av, Aa, Ag (m rad) and Wc, Wr, Ws (rad/m). */
static const double GERMAN_A[2][3] = {{4.032e-7, 2.119e-7, 0.532e-7}, {1.080e-6, 6.125e-7, 1.032e-7}};
#define GERMAN_WC 0.8246
#define GERMAN_WR 0.0206
#define GERMAN_WS 0.4380

double rw_irregularity_german_psd(int sp, int c, double w, double half_gauge)
{
    if (sp != RW_IRR_GERMAN_LOW && sp != RW_IRR_GERMAN_HIGH)
        return NAN;
    return spectrum(GERMAN_A[sp == RW_IRR_GERMAN_HIGH], GERMAN_WC, GERMAN_WR, GERMAN_WS, half_gauge, c, w);
}

double rw_irregularity_psd(const rw_irregularity *irr, int c, double w)
{
    const double A[3] = {irr->Av, irr->Aa, irr->Ag};
    return spectrum(A, irr->wc, irr->wr, irr->ws, irr->p.half_gauge, c, w);
}

double rw_irregularity_direct(const rw_irregularity *irr, int c, double x)
{
    if (!irr->amp || c < 0 || c >= NCH)
        return 0.0;
    const double *a = irr->amp + (size_t)c * irr->nh, *w = irr->omega + (size_t)c * irr->nh,
                 *ph = irr->phase + (size_t)c * irr->nh;
    double s = 0.0;
    for (int k = 0; k < irr->nh; k++)
        s += a[k] * cos(w[k] * x + ph[k]);
    return s;
}

static int setup_psd(rw_irregularity *irr)
{
    const rw_irregularity_params *p = &irr->p;
    if (p->spectrum == RW_IRR_GERMAN_LOW || p->spectrum == RW_IRR_GERMAN_HIGH) {
        const double *A = GERMAN_A[p->spectrum == RW_IRR_GERMAN_HIGH];
        irr->wc = GERMAN_WC;
        irr->wr = GERMAN_WR;
        irr->ws = GERMAN_WS;
        irr->Av = A[0];
        irr->Aa = A[1];
        irr->Ag = A[2];
    } else {
        irr->wc = p->omega_c;
        irr->wr = p->omega_r;
        irr->ws = p->omega_s;
        irr->Av = p->Av;
        irr->Aa = p->Aa;
        irr->Ag = p->Ag;
    }
    if (!(p->lambda_min > 0 && p->lambda_min < p->lambda_max) || p->nharmonics < 1 || !(p->block_length > 0) ||
        !(p->half_gauge > 0))
        return RW_ERROR(RW_EINPUT, "irregularity: need 0 < lambda_min < lambda_max, harmonics >= 1, "
                                   "block_length > 0, half_gauge > 0");
    irr->nh = p->nharmonics;
    size_t n = (size_t)NCH * (size_t)irr->nh;
    irr->amp = malloc(n * sizeof(double));
    irr->omega = malloc(n * sizeof(double));
    irr->phase = malloc(n * sizeof(double));
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!irr->amp || !irr->omega || !irr->phase || !rng) {
        gsl_rng_free(rng);
        return RW_ERROR(RW_ENOMEM, "irregularity: out of memory");
    }
    gsl_rng_set(rng, (unsigned long)p->seed);
    double w1 = 2 * M_PI / p->lambda_max, w2 = 2 * M_PI / p->lambda_min, r = log(w2 / w1);
    for (int c = 0; c < NCH; c++)
        for (int k = 0; k < irr->nh; k++) {
            double lo = w1 * exp(r * k / irr->nh), hi = w1 * exp(r * (k + 1) / irr->nh);
            double w = lo + (hi - lo) * gsl_rng_uniform(rng);
            size_t q = (size_t)c * irr->nh + k;
            irr->omega[q] = w;
            irr->amp[q] = sqrt(2.0 * rw_irregularity_psd(irr, c, w) * (hi - lo));
            irr->phase[q] = 2 * M_PI * gsl_rng_uniform(rng);
        }
    gsl_rng_free(rng);
    /* 16 samples per shortest wavelength; cubic Hermite with exact slopes */
    irr->ns = (int)ceil(p->block_length / (p->lambda_min / 16.0));
    if (irr->ns < 4)
        irr->ns = 4;
    irr->dx = p->block_length / irr->ns;
    for (int s = 0; s < NSLOT; s++) {
        irr->slot[s].index = LONG_MIN;
        irr->slot[s].val = malloc((size_t)NCH * (irr->ns + 1) * sizeof(double));
        irr->slot[s].der = malloc((size_t)NCH * (irr->ns + 1) * sizeof(double));
        if (!irr->slot[s].val || !irr->slot[s].der)
            return RW_ERROR(RW_ENOMEM, "irregularity: out of memory");
    }
    return 0;
}

/* Tabulate block b: rotate each harmonic's phasor by w dx per sample. */
static void fill_block(rw_irregularity *irr, block *bl, long b)
{
    int ns = irr->ns;
    double x0 = (double)b * irr->p.block_length;
    for (int c = 0; c < NCH; c++) {
        double *restrict v = bl->val + (size_t)c * (ns + 1), *restrict d = bl->der + (size_t)c * (ns + 1);
        memset(v, 0, (size_t)(ns + 1) * sizeof(double));
        memset(d, 0, (size_t)(ns + 1) * sizeof(double));
        for (int k = 0; k < irr->nh; k++) {
            size_t q = (size_t)c * irr->nh + k;
            double a = irr->amp[q], w = irr->omega[q];
            double cr = cos(w * irr->dx), sr = sin(w * irr->dx);
            double co = cos(w * x0 + irr->phase[q]), si = sin(w * x0 + irr->phase[q]);
            for (int j = 0; j <= ns; j++) {
                v[j] += a * co;
                d[j] -= a * w * si;
                double cn = co * cr - si * sr;
                si = si * cr + co * sr;
                co = cn;
                if ((j & 255) == 255) { /* re-anchor against drift */
                    double ph = w * (x0 + (j + 1) * irr->dx) + irr->phase[q];
                    co = cos(ph);
                    si = sin(ph);
                }
            }
        }
    }
    bl->index = b;
}

static const block *get_block(rw_irregularity *irr, long b)
{
    int best = 0;
    for (int s = 0; s < NSLOT; s++) {
        if (irr->slot[s].index == b) {
            irr->slot[s].used = ++irr->clock;
            return &irr->slot[s];
        }
        if (irr->slot[s].used < irr->slot[best].used)
            best = s;
    }
    fill_block(irr, &irr->slot[best], b);
    irr->slot[best].used = ++irr->clock;
    return &irr->slot[best];
}

/* The measured record of p->measured, read and band-passed as p says. */
static int open_measured(rw_irregularity *irr, const rw_irregularity_params *p)
{
    if (!p->measured)
        return RW_ERROR(RW_EINPUT, "irregularity: type measured needs a file");
    rw_irrmeas_opts o = RW_IRRMEAS_OPTS_INIT;
    o.band = p->band;
    o.tolerance = p->sampling_tolerance;
    o.outside = p->outside;
    o.chainage_start = p->chainage_start;
    o.base = p->cross_level_base;
    o.rail_spacing = 2.0 * p->half_gauge;
    return rw_irrmeas_load(&irr->meas, p->measured, &o);
}

int rw_irregularity_new(rw_irregularity **out, const rw_irregularity_params *p)
{
    int rc = 0;
    *out = NULL;
    rw_irregularity *irr = calloc(1, sizeof *irr);
    if (!irr)
        return RW_ERROR(RW_ENOMEM, "irregularity: out of memory");
    irr->p = *p;
    irr->p.measured = NULL;
    switch (p->type) {
    case RW_IRR_NONE:
        break;
    case RW_IRR_SINE:
        if (!(p->wavelength > 0)) {
            rc = RW_ERROR(RW_EINPUT, "irregularity: wavelength must be positive");
            goto cleanup;
        }
        break;
    case RW_IRR_PSD:
        RW_TRY(setup_psd(irr));
        break;
    case RW_IRR_MEASURED:
        RW_TRY(open_measured(irr, p));
        break;
    default:
        rc = RW_ERROR(RW_EINPUT, "irregularity: unknown type %d", p->type);
        goto cleanup;
    }
    *out = irr;
    irr = NULL;
cleanup:
    rw_irregularity_free(irr);
    return rc;
}

void rw_irregularity_free(rw_irregularity *irr)
{
    if (!irr)
        return;
    free(irr->amp);
    free(irr->omega);
    free(irr->phase);
    for (int s = 0; s < NSLOT; s++) {
        free(irr->slot[s].val);
        free(irr->slot[s].der);
    }
    rw_irrmeas_free(irr->meas);
    free(irr);
}

static void finish(rw_irregularity_sample *o, double scale)
{
    for (int r = 0; r < 2; r++) {
        o->z[r] *= scale;
        o->y[r] *= scale;
        o->dz_dx[r] *= scale;
        o->dy_dx[r] *= scale;
    }
    o->vertical = 0.5 * (o->z[0] + o->z[1]);
    o->lateral = 0.5 * (o->y[0] + o->y[1]);
    o->cross_level = o->z[0] - o->z[1];
    o->gauge = o->y[0] - o->y[1];
}

/* rw_irregularity_eval in the track's own chainage */
static int eval_track(rw_irregularity *irr, double x, rw_irregularity_sample *out)
{
    const rw_irregularity_params *p = &irr->p;
    if (p->type == RW_IRR_SINE) {
        if (x >= p->x_start && x <= p->x_end) {
            double k = 2 * M_PI / p->wavelength, ph[2] = {k * x, k * x + p->phase_lr};
            for (int r = 0; r < 2; r++) {
                out->z[r] = p->amp_vertical * sin(ph[r]);
                out->y[r] = p->amp_lateral * sin(ph[r]);
                out->dz_dx[r] = p->amp_vertical * k * cos(ph[r]);
                out->dy_dx[r] = p->amp_lateral * k * cos(ph[r]);
            }
        }
    } else if (p->type == RW_IRR_PSD) {
        long b = (long)floor(x / p->block_length);
        const block *bl = get_block(irr, b);
        double u = (x - (double)b * p->block_length) / irr->dx;
        int j = (int)floor(u);
        if (j < 0) j = 0;
        if (j > irr->ns - 1) j = irr->ns - 1;
        double s = u - j, h = irr->dx;
        double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s), h01 = s * s * (3 - 2 * s),
               h11 = s * s * (s - 1);
        double g00 = 6 * s * s - 6 * s, g10 = 1 - 4 * s + 3 * s * s, g01 = 6 * s - 6 * s * s, g11 = 3 * s * s - 2 * s;
        double ch[NCH], dch[NCH];
        for (int c = 0; c < NCH; c++) {
            const double *v = bl->val + (size_t)c * (irr->ns + 1), *d = bl->der + (size_t)c * (irr->ns + 1);
            ch[c] = h00 * v[j] + h * h10 * d[j] + h01 * v[j + 1] + h * h11 * d[j + 1];
            dch[c] = (g00 * v[j] + g01 * v[j + 1]) / h + g10 * d[j] + g11 * d[j + 1];
        }
        double b2 = p->half_gauge;
        out->z[0] = ch[0] + b2 * ch[2];
        out->z[1] = ch[0] - b2 * ch[2];
        out->y[0] = ch[1] + 0.5 * ch[3];
        out->y[1] = ch[1] - 0.5 * ch[3];
        out->dz_dx[0] = dch[0] + b2 * dch[2];
        out->dz_dx[1] = dch[0] - b2 * dch[2];
        out->dy_dx[0] = dch[1] + 0.5 * dch[3];
        out->dy_dx[1] = dch[1] - 0.5 * dch[3];
    } else if (p->type == RW_IRR_MEASURED) {
        RW_CHECK(rw_irrmeas_eval(irr->meas, x, out->z, out->y, out->dz_dx, out->dy_dx));
    }
    finish(out, p->scale);
    return 0;
}

void rw_irregularity_set_mirror(rw_irregularity *irr, double length)
{
    irr->mirror = length > 0 ? length : 0.0;
}

int rw_irregularity_eval(rw_irregularity *irr, double x, rw_irregularity_sample *out)
{
    memset(out, 0, sizeof *out);
    if (!isfinite(x))
        return RW_ERROR(RW_EINPUT, "irregularity: position is not finite");
    if (irr->mirror > 0) {
        RW_CHECK(eval_track(irr, irr->mirror - x, out));
        for (int r = 0; r < 2; r++) {
            out->dz_dx[r] = -out->dz_dx[r];
            out->dy_dx[r] = -out->dy_dx[r];
        }
        return 0;
    }
    return eval_track(irr, x, out);
}
