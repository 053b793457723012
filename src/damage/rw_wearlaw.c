/* railwear — local wear laws (PHYSICS §6): USFD T-gamma, the hardness-ratio and
 * temperature law of 000, Archard.  See include/railwear/wearlaw.h. */
#include "railwear/wearlaw.h"

#include <math.h>
#include <stddef.h>
#include <string.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "railwear/error.h"

/* ---- unit boundary ------------------------------------------------------------------ */

/* Pa * (m/s) / (m/s) = Pa = N/m^2; 1 N/mm^2 = 1e6 Pa. */
#define IW_PER_PA 1e-6
/* ug/(m mm^2) = 1e-9 kg / (m 1e-6 m^2) = 1e-3 kg/(m m^2). */
#define KW_TO_SI 1e-3

double rw_wearlaw_index(double pt_abs, double slip_abs, double V)
{
    return pt_abs * slip_abs / V * IW_PER_PA; /* 002 eq. 18 */
}

double rw_wearlaw_kw_to_rate(double kw, double rho) { return kw * KW_TO_SI / rho; } /* 002 eq. 20 */

/* ---- USFD --------------------------------------------------------------------------- */

double rw_wearlaw_usfd_kw(const rw_wearlaw_usfd *p, double iw)
{
    /* 002 eq. 19 / 004 eq. 2, offset c3 as configured (see header) */
    if (iw < p->t1)
        return p->k1 * iw;
    if (iw <= p->t2)
        return p->k2;
    return p->k3 * iw - p->c3;
}

/* The USFD rates of n cells for one body (out_r NULL) or for wheel and rail at once:
 * one law for the pair (002 eq. 19), so I_w and K_w are evaluated once and scaled by
 * each body's 1e-3 / density.  With SSE2 two cells at a time, the branches of the
 * curve as lane masks (the same operations in the same order as the scalar loop, so
 * the results are bit-identical; the scalar loop does the remainder). */
static void usfd_cells(const rw_wearlaw_usfd *u, size_t n, const double *restrict px, const double *restrict py,
                       const double *restrict sx, const double *restrict sy, double V, double scale_w,
                       double *restrict out_w, double scale_r, double *restrict out_r)
{
    const double c = IW_PER_PA / V, t1 = u->t1, t2 = u->t2, k1 = u->k1, k2 = u->k2, k3 = u->k3, c3 = u->c3;
    size_t i = 0;
#if defined(__SSE2__)
    const __m128d vc = _mm_set1_pd(c), vt1 = _mm_set1_pd(t1), vt2 = _mm_set1_pd(t2), vk1 = _mm_set1_pd(k1),
                  vk2 = _mm_set1_pd(k2), vk3 = _mm_set1_pd(k3), vc3 = _mm_set1_pd(c3), zero = _mm_setzero_pd(),
                  vsw = _mm_set1_pd(scale_w), vsr = _mm_set1_pd(scale_r);
    for (; i + 2 <= n; i += 2) {
        __m128d x = _mm_loadu_pd(px + i), y = _mm_loadu_pd(py + i);
        __m128d a = _mm_loadu_pd(sx + i), b = _mm_loadu_pd(sy + i);
        __m128d pt = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(x, x), _mm_mul_pd(y, y)));
        __m128d sl = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(a, a), _mm_mul_pd(b, b)));
        __m128d iw = _mm_mul_pd(_mm_mul_pd(pt, sl), vc);
        __m128d mild = _mm_cmplt_pd(iw, vt1), plateau = _mm_cmple_pd(iw, vt2);
        __m128d steep = _mm_sub_pd(_mm_mul_pd(vk3, iw), vc3);
        __m128d upper = _mm_or_pd(_mm_and_pd(plateau, vk2), _mm_andnot_pd(plateau, steep));
        __m128d kw = _mm_or_pd(_mm_and_pd(mild, _mm_mul_pd(vk1, iw)), _mm_andnot_pd(mild, upper));
        __m128d wears = _mm_and_pd(_mm_cmpgt_pd(iw, zero), _mm_cmpgt_pd(kw, zero));
        _mm_storeu_pd(out_w + i, _mm_and_pd(wears, _mm_mul_pd(kw, vsw)));
        if (out_r)
            _mm_storeu_pd(out_r + i, _mm_and_pd(wears, _mm_mul_pd(kw, vsr)));
    }
#endif
    for (; i < n; i++) {
        double iw = sqrt(px[i] * px[i] + py[i] * py[i]) * sqrt(sx[i] * sx[i] + sy[i] * sy[i]) * c;
        double kw = iw < t1 ? k1 * iw : (iw <= t2 ? k2 : k3 * iw - c3);
        int wears = iw > 0.0 && kw > 0.0;
        out_w[i] = wears ? kw * scale_w : 0.0;
        if (out_r)
            out_r[i] = wears ? kw * scale_r : 0.0;
    }
}

static void rates_usfd(const rw_wearlaw_eval *e, size_t n, const double *restrict pn,
                       const double *restrict px, const double *restrict py,
                       const double *restrict sx, const double *restrict sy, double V,
                       double *restrict out)
{
    (void)pn;
    usfd_cells(&e->p->usfd, n, px, py, sx, sy, V, e->rate_scale, out, 0.0, NULL);
}

/* One T-gamma curve: the six coefficients equal (the same material or two with the
 * same constants, as R8T on UIC60 900A in 002). */
static int same_curve_usfd(const rw_wearlaw_eval *ew, const rw_wearlaw_eval *er)
{
    const rw_wearlaw_usfd *uw = &ew->p->usfd, *ur = &er->p->usfd;
    return uw == ur || (uw->k1 == ur->k1 && uw->t1 == ur->t1 && uw->k2 == ur->k2 && uw->t2 == ur->t2 &&
                        uw->k3 == ur->k3 && uw->c3 == ur->c3);
}

static void pair_usfd(const rw_wearlaw_eval *ew, const rw_wearlaw_eval *er, size_t n, const double *restrict pn,
                      const double *restrict px, const double *restrict py, const double *restrict sx,
                      const double *restrict sy, double V, double *restrict out_w, double *restrict out_r)
{
    (void)pn;
    usfd_cells(&ew->p->usfd, n, px, py, sx, sy, V, ew->rate_scale, out_w, er->rate_scale, out_r);
}

/* ---- 000: hardness ratio and temperature --------------------------------------------- */

double rw_wearlaw_hr_factor(const rw_wearlaw_hrtemp *p, double hr)
{
    if (p->form == RW_WEARLAW_HR_RAIL)
        return p->a * exp(p->b * hr);            /* 000 eq. 6 (b_r < 0) */
    return p->a * (1.0 - p->b * exp(-p->c * hr)); /* 000 eq. 4 */
}

double rw_wearlaw_hr_m(const rw_wearlaw_hrtemp *p, double hr)
{
    return hr < p->hr_break ? p->m1 * hr + p->m2 : p->m3; /* 000 §3.2 */
}

double rw_wearlaw_temp_factor(const rw_wearlaw_hrtemp *p, double hr, double t)
{
    double k0 = rw_wearlaw_hr_factor(p, hr) * p->k1_0;
    if (!(k0 > 0.0))
        return 0.0;
    double f = (k0 + rw_wearlaw_hr_m(p, hr) * (t - p->t_ref)) / k0; /* 000 eqs. 5, 7 */
    return f > 0.0 ? f : 0.0;
}

double rw_wearlaw_hrtemp_kw(const rw_wearlaw_hrtemp *p, double hr, double t, double iw)
{
    double k = rw_wearlaw_hr_factor(p, hr) * rw_wearlaw_temp_factor(p, hr, t) * p->k1_0;
    if (!(k > 0.0) || !(iw > 0.0))
        return 0.0;
    return k * (iw < p->i_sat ? iw : p->i_sat); /* 000 eqs. 2–3; §4: severe = mild at i_sat */
}

/* The 000 rates of n cells, k_w min(I_w, I_sat) with k_w = f(Hr) f(T) K1_0 / density,
 * for one body (out_r NULL) or for wheel and rail at once (their own k, one I_sat). */
static void hrtemp_cells(double isat, size_t n, const double *restrict px, const double *restrict py,
                         const double *restrict sx, const double *restrict sy, double V, double k_w,
                         double *restrict out_w, double k_r, double *restrict out_r)
{
    const double c = IW_PER_PA / V;
    for (size_t i = 0; i < n; i++) {
        double iw = sqrt(px[i] * px[i] + py[i] * py[i]) * sqrt(sx[i] * sx[i] + sy[i] * sy[i]) * c;
        double f = iw < isat ? iw : isat;
        out_w[i] = k_w * f;
        if (out_r)
            out_r[i] = k_r * f;
    }
}

static void rates_hrtemp(const rw_wearlaw_eval *e, size_t n, const double *restrict pn,
                         const double *restrict px, const double *restrict py,
                         const double *restrict sx, const double *restrict sy, double V,
                         double *restrict out)
{
    (void)pn;
    hrtemp_cells(e->p->hr_temp.i_sat, n, px, py, sx, sy, V, e->kmild * e->rate_scale, out, 0.0, NULL);
}

/* The bodies' f(Hr) f(T) K1_0 are scales of the same min(I_w, I_sat): one curve when
 * the saturation index is the same. */
static int same_curve_hrtemp(const rw_wearlaw_eval *ew, const rw_wearlaw_eval *er)
{
    return ew->p->hr_temp.i_sat == er->p->hr_temp.i_sat;
}

static void pair_hrtemp(const rw_wearlaw_eval *ew, const rw_wearlaw_eval *er, size_t n, const double *restrict pn,
                        const double *restrict px, const double *restrict py, const double *restrict sx,
                        const double *restrict sy, double V, double *restrict out_w, double *restrict out_r)
{
    (void)pn;
    hrtemp_cells(ew->p->hr_temp.i_sat, n, px, py, sx, sy, V, ew->kmild * ew->rate_scale, out_w,
                 er->kmild * er->rate_scale, out_r);
}

/* ---- Archard ------------------------------------------------------------------------ */

double rw_wearlaw_archard_rate(const rw_wearlaw_archard *p, double pn, double slip_abs, double V)
{
    /* 003 eq. 5: dz = k p_n |s_dist| / H; per metre rolled the sliding distance is |s| / V */
    return p->k * pn * slip_abs / (p->hardness * V);
}

/* The Archard rates of n cells, (k/H) p_n |s| / V, for one body (out_r NULL) or for
 * wheel and rail at once (their own k/H). */
static void archard_cells(size_t n, const double *restrict pn, const double *restrict sx,
                          const double *restrict sy, double c_w, double *restrict out_w, double c_r,
                          double *restrict out_r)
{
    for (size_t i = 0; i < n; i++) {
        double sl = sqrt(sx[i] * sx[i] + sy[i] * sy[i]);
        out_w[i] = c_w * pn[i] * sl;
        if (out_r)
            out_r[i] = c_r * pn[i] * sl;
    }
}

static double archard_scale(const rw_wearlaw_eval *e, double V)
{
    return e->p->archard.k / (e->p->archard.hardness * V);
}

static void rates_archard(const rw_wearlaw_eval *e, size_t n, const double *restrict pn,
                          const double *restrict px, const double *restrict py,
                          const double *restrict sx, const double *restrict sy, double V,
                          double *restrict out)
{
    (void)px;
    (void)py;
    archard_cells(n, pn, sx, sy, archard_scale(e, V), out, 0.0, NULL);
}

/* k/H of each body scales the same p_n |s| / V. */
static int same_curve_archard(const rw_wearlaw_eval *ew, const rw_wearlaw_eval *er)
{
    (void)ew;
    (void)er;
    return 1;
}

static void pair_archard(const rw_wearlaw_eval *ew, const rw_wearlaw_eval *er, size_t n, const double *restrict pn,
                         const double *restrict px, const double *restrict py, const double *restrict sx,
                         const double *restrict sy, double V, double *restrict out_w, double *restrict out_r)
{
    (void)px;
    (void)py;
    archard_cells(n, pn, sx, sy, archard_scale(ew, V), out_w, archard_scale(er, V), out_r);
}

/* ---- table -------------------------------------------------------------------------- */

static const rw_wearlaw_type law_table[RW_WEARLAW_COUNT] = {
    {"usfd", rates_usfd, same_curve_usfd, pair_usfd, "USFD T-gamma K_w(I_w), R8T/UIC60 900A (002 eq. 19)"},
    {"usfd_hr_temp", rates_hrtemp, same_curve_hrtemp, pair_hrtemp,
     "USFD mild slope with f(Hr) f(T), wheel/rail forms (000 §3)"},
    {"archard", rates_archard, same_curve_archard, pair_archard, "Archard k p_n |s| / H (003 eq. 5)"},
};

const char *const rw_wearlaw_names[RW_WEARLAW_COUNT + 1] = {"usfd", "usfd_hr_temp", "archard", NULL};

const rw_wearlaw_type *rw_wearlaw_get(int law)
{
    return law >= 0 && law < RW_WEARLAW_COUNT ? &law_table[law] : NULL;
}

int rw_wearlaw_find(const char *name)
{
    for (int i = 0; name && i < RW_WEARLAW_COUNT; i++)
        if (strcmp(name, law_table[i].name) == 0)
            return i;
    return -1;
}

void rw_wearlaw_params_default(rw_wearlaw_params *out)
{
    static const rw_wearlaw_usfd u = RW_WEARLAW_USFD_INIT;
    static const rw_wearlaw_hrtemp h = RW_WEARLAW_HRTEMP_WHEEL_INIT;
    static const rw_wearlaw_archard a = RW_WEARLAW_ARCHARD_INIT;
    memset(out, 0, sizeof *out);
    out->law = RW_WEARLAW_USFD;
    out->usfd = u;
    out->hr_temp = h;
    out->archard = a;
}

int rw_wearlaw_eval_init(rw_wearlaw_eval *out, const rw_wearlaw_params *p, double density,
                         double hardness_ratio, double temperature)
{
    memset(out, 0, sizeof *out);
    if (!rw_wearlaw_get(p->law))
        return RW_ERROR(RW_EINPUT, "unknown wear law index %d", p->law);
    if (!(density > 0.0))
        return RW_ERROR(RW_EINPUT, "wear law %s: density %g kg/m^3 must be > 0",
                        law_table[p->law].name, density);
    out->law = p->law;
    out->p = p;
    out->density = density;
    out->hardness_ratio = hardness_ratio;
    out->temperature = temperature;
    out->rate_scale = KW_TO_SI / density;
    if (p->law == RW_WEARLAW_USFD_HR_TEMP) {
        if (!(hardness_ratio > 0.0) || !isfinite(hardness_ratio))
            return RW_ERROR(RW_EINPUT, "wear law usfd_hr_temp: hardness ratio %g must be > 0",
                            hardness_ratio);
        if (!isfinite(temperature))
            return RW_ERROR(RW_EINPUT, "wear law usfd_hr_temp: temperature is not finite");
        out->kmild = rw_wearlaw_hr_factor(&p->hr_temp, hardness_ratio) *
                     rw_wearlaw_temp_factor(&p->hr_temp, hardness_ratio, temperature) * p->hr_temp.k1_0;
        if (out->kmild < 0.0)
            out->kmild = 0.0;
    } else if (p->law == RW_WEARLAW_ARCHARD) {
        if (!(p->archard.hardness > 0.0))
            return RW_ERROR(RW_EINPUT, "wear law archard: hardness %g Pa must be > 0", p->archard.hardness);
    }
    return 0;
}

void rw_wearlaw_rates(const rw_wearlaw_eval *e, size_t n, const double *restrict pn,
                      const double *restrict px, const double *restrict py,
                      const double *restrict sx, const double *restrict sy, double V,
                      double *restrict out)
{
    law_table[e->law].rates(e, n, pn, px, py, sx, sy, V, out);
}

void rw_wearlaw_rates_pair(const rw_wearlaw_eval *ew, const rw_wearlaw_eval *er, size_t n,
                           const double *restrict pn, const double *restrict px, const double *restrict py,
                           const double *restrict sx, const double *restrict sy, double V,
                           double *restrict out_w, double *restrict out_r)
{
    const rw_wearlaw_type *t = &law_table[ew->law];
    if (ew->law == er->law && t->same_curve(ew, er)) {
        t->pair(ew, er, n, pn, px, py, sx, sy, V, out_w, out_r);
        return;
    }
    rw_wearlaw_rates(ew, n, pn, px, py, sx, sy, V, out_w);
    rw_wearlaw_rates(er, n, pn, px, py, sx, sy, V, out_r);
}

/* ---- schema ------------------------------------------------------------------------- */

static const rw_cfg_key usfd_keys[] = {
    {.name = "k1", .type = RW_CFG_DOUBLE, .unit = "ug/(m mm^2) per N/mm^2", .def = "5.3",
     .offset = offsetof(rw_wearlaw_usfd, k1), .help = "mild-regime slope (002 eq. 19)"},
    {.name = "t1", .type = RW_CFG_DOUBLE, .unit = "N/mm^2", .def = "10.4",
     .offset = offsetof(rw_wearlaw_usfd, t1), .help = "mild/severe threshold of I_w"},
    {.name = "k2", .type = RW_CFG_DOUBLE, .unit = "ug/(m mm^2)", .def = "55.1",
     .offset = offsetof(rw_wearlaw_usfd, k2), .help = "severe plateau (001 prints 55)"},
    {.name = "t2", .type = RW_CFG_DOUBLE, .unit = "N/mm^2", .def = "77.2",
     .offset = offsetof(rw_wearlaw_usfd, t2), .help = "severe/catastrophic threshold of I_w"},
    {.name = "k3", .type = RW_CFG_DOUBLE, .unit = "ug/(m mm^2) per N/mm^2", .def = "61.9",
     .offset = offsetof(rw_wearlaw_usfd, k3), .help = "catastrophic slope"},
    {.name = "c3", .type = RW_CFG_DOUBLE, .unit = "ug/(m mm^2)", .def = "4723",
     .offset = offsetof(rw_wearlaw_usfd, c3),
     .help = "catastrophic offset: 4723 keeps K_w continuous (001); 002/004 print 4778.7"},
};
static const rw_cfg_schema usfd_schema = RW_CFG_SCHEMA("usfd", rw_wearlaw_usfd, usfd_keys, NULL);

static const char *const hr_form_names[] = {"wheel", "rail", NULL};

static const rw_cfg_key hrtemp_keys[] = {
    {.name = "form", .type = RW_CFG_ENUM, .def = "wheel", .enum_names = hr_form_names,
     .offset = offsetof(rw_wearlaw_hrtemp, form),
     .help = "f(Hr) form: wheel a(1 - b exp(-c Hr)) (000 eq. 4) or rail a exp(b Hr) (eq. 6)"},
    {.name = "a", .type = RW_CFG_DOUBLE, .def = "4.6185", .offset = offsetof(rw_wearlaw_hrtemp, a),
     .help = "f(Hr) coefficient a (000 Table 3: wheel 4.6185, rail 14.3282)"},
    {.name = "b", .type = RW_CFG_DOUBLE, .def = "3.5597", .offset = offsetof(rw_wearlaw_hrtemp, b),
     .help = "f(Hr) coefficient b (wheel 3.5597, rail -2.891)"},
    {.name = "c", .type = RW_CFG_DOUBLE, .def = "1.6554", .offset = offsetof(rw_wearlaw_hrtemp, c),
     .help = "f(Hr) coefficient c (wheel form only, 1.6554)"},
    {.name = "k1_0", .type = RW_CFG_DOUBLE, .unit = "ug/(m mm^2) per N/mm^2", .def = "5.1135",
     .offset = offsetof(rw_wearlaw_hrtemp, k1_0), .help = "reference mild slope (wheel 5.1135, rail 1.8111)"},
    {.name = "m1", .type = RW_CFG_DOUBLE, .unit = "1/degC", .def = "0.4671",
     .offset = offsetof(rw_wearlaw_hrtemp, m1), .help = "m(Hr) = m1 Hr + m2 below hr_break (rail 0.4015)"},
    {.name = "m2", .type = RW_CFG_DOUBLE, .unit = "1/degC", .def = "-0.5302",
     .offset = offsetof(rw_wearlaw_hrtemp, m2), .help = "(rail -0.4613)"},
    {.name = "m3", .type = RW_CFG_DOUBLE, .unit = "1/degC", .def = "0.0303",
     .offset = offsetof(rw_wearlaw_hrtemp, m3), .help = "m above hr_break (rail 0.0217)"},
    {.name = "hr_break", .type = RW_CFG_DOUBLE, .def = "1.2", .min = 0.1, .max = 10,
     .offset = offsetof(rw_wearlaw_hrtemp, hr_break), .help = "Hr where m(Hr) becomes constant"},
    {.name = "i_sat", .type = RW_CFG_DOUBLE, .unit = "N/mm^2", .def = "25", .min = 0.1, .max = 1000,
     .offset = offsetof(rw_wearlaw_hrtemp, i_sat),
     .help = "severe/catastrophic regimes use the mild value at this I_w (000 §4)"},
    {.name = "t_ref", .type = RW_CFG_DOUBLE, .unit = "degC", .def = "20",
     .offset = offsetof(rw_wearlaw_hrtemp, t_ref), .help = "reference temperature of f(T)"},
};
static const rw_cfg_schema hrtemp_schema = RW_CFG_SCHEMA("hr_temp", rw_wearlaw_hrtemp, hrtemp_keys, NULL);

static const rw_cfg_key archard_keys[] = {
    {.name = "k", .type = RW_CFG_DOUBLE, .def = "1e-3", .min = 0, .max = 1,
     .offset = offsetof(rw_wearlaw_archard, k), .help = "dimensionless wear coefficient (003)"},
    {.name = "hardness", .type = RW_CFG_DOUBLE, .unit = "MPa", .scale = 1e6, .def = "2943",
     .min = 1, .max = 20000, .offset = offsetof(rw_wearlaw_archard, hardness),
     .help = "hardness H (003: 2943 MPa ~ 300 HB)"},
};
static const rw_cfg_schema archard_schema = RW_CFG_SCHEMA("archard", rw_wearlaw_archard, archard_keys, NULL);

static const rw_cfg_key wearlaw_keys[] = {
    {.name = "law", .type = RW_CFG_ENUM, .def = "usfd", .enum_names = rw_wearlaw_names,
     .offset = offsetof(rw_wearlaw_params, law), .help = "wear law: usfd, usfd_hr_temp or archard"},
    {.name = "usfd", .type = RW_CFG_SECTION, .sub = &usfd_schema,
     .offset = offsetof(rw_wearlaw_params, usfd), .help = "USFD T-gamma constants"},
    {.name = "hr_temp", .type = RW_CFG_SECTION, .sub = &hrtemp_schema,
     .offset = offsetof(rw_wearlaw_params, hr_temp), .help = "hardness-ratio / temperature law (000)"},
    {.name = "archard", .type = RW_CFG_SECTION, .sub = &archard_schema,
     .offset = offsetof(rw_wearlaw_params, archard), .help = "Archard constants (003)"},
};
const rw_cfg_schema rw_wearlaw_schema = RW_CFG_SCHEMA("wear", rw_wearlaw_params, wearlaw_keys, NULL);

/* ---- temperature schedule ----------------------------------------------------------- */

static const char *const tsched_by_names[] = {"mileage", "step", NULL};

static int tsched_validate(void *obj, const char *where)
{
    const rw_temperature_schedule *s = obj;
    if (s->nat != s->ntemperature)
        return RW_ERROR(RW_EINPUT, "%s: 'at' has %zu entries but 'temperature' has %zu", where,
                        s->nat, s->ntemperature);
    for (size_t i = 1; i < s->nat; i++)
        if (!(s->at[i] > s->at[i - 1]))
            return RW_ERROR(RW_EINPUT, "%s: 'at' must increase (entry %zu)", where, i);
    return 0;
}

static const rw_cfg_key tsched_keys[] = {
    {.name = "by", .type = RW_CFG_ENUM, .def = "mileage", .enum_names = tsched_by_names,
     .offset = offsetof(rw_temperature_schedule, by), .help = "what 'at' counts: mileage (km) or step"},
    {.name = "at", .type = RW_CFG_DOUBLE_LIST, .unit = "km (or step)", .def = "[]",
     .offset = offsetof(rw_temperature_schedule, at), .count_offset = offsetof(rw_temperature_schedule, nat),
     .help = "start of each period (km of mileage when by: mileage, step index when by: step)"},
    {.name = "temperature", .type = RW_CFG_DOUBLE_LIST, .unit = "degC", .def = "[]",
     .offset = offsetof(rw_temperature_schedule, temperature),
     .count_offset = offsetof(rw_temperature_schedule, ntemperature),
     .help = "ambient temperature of each period"},
};
const rw_cfg_schema rw_temperature_schedule_schema = RW_CFG_SCHEMA("temperature_schedule", rw_temperature_schedule,
                                                                   tsched_keys, tsched_validate);

double rw_temperature_schedule_at(const rw_temperature_schedule *s, double x, double fallback)
{
    if (!s || s->nat == 0 || s->ntemperature < s->nat)
        return fallback;
    size_t i = 0;
    while (i + 1 < s->nat && s->at[i + 1] <= x)
        i++;
    return s->temperature[i];
}
