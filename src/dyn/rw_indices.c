/* railwear — vehicle performance indices and re-profiling forecast (PHYSICS §11). */
#include "railwear/indices.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_real.h>
#include <gsl/gsl_matrix.h>

#include "railwear/conicity.h"
#include "railwear/csv.h"
#include "railwear/error.h"
#include "railwear/figures.h"
#include "railwear/hertz.h"
#include "railwear/kalker.h"
#include "railwear/line.h"
#include "railwear/vec.h"

/* ---- Nadal, Y/Q, wear number -------------------------------------------------------- */

double rw_indices_nadal(double delta, double mu)
{
    double t = tan(delta);
    return (t - mu) / (1.0 + mu * t); /* PHYSICS §11 */
}

double rw_indices_wear_number(const rw_contact_state *st, size_t n)
{
    double w = 0.0;
    for (size_t i = 0; i < n; ++i)
        w += fabs(st[i].Fx * st[i].xi) + fabs(st[i].Fy * st[i].eta); /* 001 eq. 19 */
    return w;
}

typedef struct pending {
    int open;
    double t, distance, ds;
    double Y, Q, wn;
    double delta, mu, nmax; /* loaded point with the largest contact angle */
} pending;

struct rw_indices_acc {
    int nwheels;
    double q_min;
    pending *pend;
    rw_wheel_indices *res;
    double *wn_int; /* integral of the wear number over distance */
};

static void acc_clear(rw_indices_acc *acc)
{
    for (int w = 0; w < acc->nwheels; ++w) {
        memset(&acc->pend[w], 0, sizeof acc->pend[w]);
        memset(&acc->res[w], 0, sizeof acc->res[w]);
        acc->res[w].nadal_limit = NAN;
        acc->res[w].delta_at_max = NAN;
        acc->res[w].s_at_max = NAN;
        acc->wn_int[w] = 0.0;
    }
}

int rw_indices_acc_new(rw_indices_acc **out, int nwheels, double q_min)
{
    int rc = 0;
    rw_indices_acc *acc = NULL;
    *out = NULL;
    if (nwheels <= 0)
        return RW_ERROR(RW_EINPUT, "indices: %d wheels", nwheels);
    acc = calloc(1, sizeof *acc);
    if (!acc)
        return RW_ERROR(RW_ENOMEM, "indices: out of memory");
    acc->nwheels = nwheels;
    acc->q_min = q_min > 0 ? q_min : 1e3;
    acc->pend = calloc((size_t)nwheels, sizeof *acc->pend);
    acc->res = calloc((size_t)nwheels, sizeof *acc->res);
    acc->wn_int = calloc((size_t)nwheels, sizeof *acc->wn_int);
    if (!acc->pend || !acc->res || !acc->wn_int) {
        rc = RW_ERROR(RW_ENOMEM, "indices: out of memory");
        goto cleanup;
    }
    acc_clear(acc);
    *out = acc;
    acc = NULL;
cleanup:
    rw_indices_acc_free(acc);
    return rc;
}

void rw_indices_acc_free(rw_indices_acc *acc)
{
    if (!acc)
        return;
    free(acc->pend);
    free(acc->res);
    free(acc->wn_int);
    free(acc);
}

void rw_indices_acc_reset(rw_indices_acc *acc)
{
    if (acc)
        acc_clear(acc);
}

static void close_sample(rw_indices_acc *acc, int w)
{
    pending *p = &acc->pend[w];
    rw_wheel_indices *r = &acc->res[w];
    if (!p->open)
        return;
    r->samples++;
    r->distance += p->ds;
    acc->wn_int[w] += p->wn * p->ds;
    if (p->wn > r->wear_number_max)
        r->wear_number_max = p->wn;
    r->wear_number_mean = r->distance > 0 ? acc->wn_int[w] / r->distance : p->wn;
    if (p->Q >= acc->q_min) {
        double yq = p->Y / p->Q;
        if (yq > r->yq_max)
            r->yq_max = yq;
        if (p->nmax > 0) {
            double lim = rw_indices_nadal(p->delta, p->mu);
            if (lim > 0) {
                double ratio = yq / lim;
                if (ratio > r->nadal_ratio_max || isnan(r->nadal_limit)) {
                    r->nadal_ratio_max = ratio;
                    r->nadal_limit = lim;
                    r->delta_at_max = p->delta;
                    r->s_at_max = p->distance;
                }
            }
        }
    }
    p->open = 0;
}

int rw_indices_acc_push(void *ctx, const rw_contact_state *st)
{
    rw_indices_acc *acc = ctx;
    int w = st->wheel;
    pending *p;
    if (w < 0 || w >= acc->nwheels)
        return RW_ERROR(RW_EINPUT, "indices: wheel %d outside 0..%d", w, acc->nwheels - 1);
    p = &acc->pend[w];
    if (p->open && (st->t != p->t || st->distance != p->distance))
        close_sample(acc, w);
    if (!p->open) {
        memset(p, 0, sizeof *p);
        p->open = 1;
        p->t = st->t;
        p->distance = st->distance;
        p->ds = st->ds;
        p->delta = -INFINITY;
    }
    {
        double sd = sin(st->contact_angle), cd = cos(st->contact_angle);
        p->Y += st->N * sd - st->Fy * cd;
        p->Q += st->N * cd + st->Fy * sd;
        p->wn += rw_indices_wear_number(st, 1);
        if (st->N > 0 && st->contact_angle > p->delta) {
            p->delta = st->contact_angle;
            p->mu = st->mu;
            p->nmax = st->N;
        }
    }
    return 0;
}

int rw_indices_acc_finish(rw_indices_acc *acc)
{
    for (int w = 0; w < acc->nwheels; ++w)
        close_sample(acc, w);
    return 0;
}

rw_contact_sink rw_indices_acc_sink(rw_indices_acc *acc)
{
    rw_contact_sink s = {rw_indices_acc_push, acc};
    return s;
}

const rw_wheel_indices *rw_indices_acc_wheel(const rw_indices_acc *acc, int wheel)
{
    if (!acc || wheel < 0 || wheel >= acc->nwheels)
        return NULL;
    return &acc->res[wheel];
}

int rw_indices_acc_nwheels(const rw_indices_acc *acc)
{
    return acc ? acc->nwheels : 0;
}

/* ---- Sperling ----------------------------------------------------------------------- */

double rw_indices_sperling_weight(double f, int lateral)
{
    double f2 = f * f;
    double num = 1.911 * f2 + (0.25 * f2) * (0.25 * f2);
    double d1 = 1.0 - 0.277 * f2, d2 = 1.563 * f - 0.0368 * f2 * f;
    double bv = 0.588 * sqrt(num / (d1 * d1 + d2 * d2)); /* 001 eq. 21 */
    return lateral ? 1.25 * bv : bv;
}

int rw_indices_sperling(double *out_wz, const double *a, size_t n, double dt, int lateral,
                        double f1, double f2)
{
    int rc = 0;
    double *x = NULL, mean = 0.0, sum = 0.0;
    gsl_fft_real_wavetable *wt = NULL;
    gsl_fft_real_workspace *ws = NULL;
    *out_wz = NAN;
    if (n < 4 || !(dt > 0))
        return RW_ERROR(RW_EINPUT, "sperling: need >= 4 samples and dt > 0 (n %zu, dt %g)", n, dt);
    if (f1 == 0 && f2 == 0) {
        f1 = 0.5;
        f2 = 30.0;
    }
    x = malloc(n * sizeof *x);
    wt = gsl_fft_real_wavetable_alloc(n);
    ws = gsl_fft_real_workspace_alloc(n);
    if (!x || !wt || !ws) {
        rc = RW_ERROR(RW_ENOMEM, "sperling: out of memory");
        goto cleanup;
    }
    for (size_t i = 0; i < n; ++i)
        mean += a[i];
    mean /= (double)n;
    for (size_t i = 0; i < n; ++i)
        x[i] = (a[i] - mean) * 100.0; /* cm/s^2: the unit of Sperling's weighting */
    if (gsl_fft_real_transform(x, 1, n, wt, ws) != GSL_SUCCESS) {
        rc = RW_ERROR(RW_ENUMERIC, "sperling: FFT failed");
        goto cleanup;
    }
    /* halfcomplex: x[2k-1] = Re X_k, x[2k] = Im X_k; x[n-1] = X_{n/2} for even n */
    for (size_t k = 1; k <= n / 2; ++k) {
        double f = (double)k / ((double)n * dt), re, im, amp;
        if (f < f1 || f > f2)
            continue;
        if (2 * k == n) {
            re = x[n - 1];
            im = 0.0;
            amp = fabs(re) / (double)n;
        } else {
            re = x[2 * k - 1];
            im = x[2 * k];
            amp = 2.0 * sqrt(re * re + im * im) / (double)n;
        }
        double ab = amp * rw_indices_sperling_weight(f, lateral);
        sum += ab * ab; /* 001 eq. 20 */
    }
    *out_wz = pow(sum, 0.15);
cleanup:
    free(x);
    if (wt)
        gsl_fft_real_wavetable_free(wt);
    if (ws)
        gsl_fft_real_workspace_free(ws);
    return rc;
}

int rw_indices_differentiate(double *out, const double *v, size_t n, double dt)
{
    if (n < 2 || !(dt > 0))
        return RW_ERROR(RW_EINPUT, "differentiate: need >= 2 samples and dt > 0");
    out[0] = (v[1] - v[0]) / dt;
    out[n - 1] = (v[n - 1] - v[n - 2]) / dt;
    for (size_t i = 1; i + 1 < n; ++i)
        out[i] = (v[i + 1] - v[i - 1]) / (2.0 * dt);
    return 0;
}

/* ---- conicity ----------------------------------------------------------------------- */

int rw_indices_conicity(double *out, const rw_wrgeom *g, const double *y_hat, size_t n)
{
    RW_CHECK(rw_conicity_from_geometry(out, g, y_hat, n, 0.015, 0.1e-3, RW_CONICITY_EN15302));
    return 0;
}

/* ---- linear model ------------------------------------------------------------------- */

static int frame_moves(const rw_lin_model *m)
{
    return m->nws == 2 || m->m_frame > 0;
}

size_t rw_lin_nstates(const rw_lin_model *m)
{
    size_t nws = m->nws == 2 ? 2 : 1;
    return 4 * (nws + (frame_moves(m) ? 1 : 0));
}

/* State layout per body: y, psi, y', psi'; wheelsets first, then the frame. */
void rw_lin_rhs(const rw_lin_model *m, double V, const double *x, double *dx)
{
    int nws = m->nws == 2 ? 2 : 1, fm = frame_moves(m);
    const double *xf = fm ? x + 4 * nws : NULL;
    double yf = 0, pf = 0, vyf = 0, vpf = 0, Ff = 0, Mf = 0;
    if (fm) {
        yf = xf[0];
        pf = xf[1];
        vyf = xf[2];
        vpf = xf[3];
    }
    for (int i = 0; i < nws; ++i) {
        const double *s = x + 4 * i;
        double *d = dx + 4 * i;
        double xi = nws == 2 ? (i == 0 ? m->a : -m->a) : 0.0;
        double y = s[0], psi = s[1], vy = s[2], vpsi = s[3];
        /* Wickens' creep forces (Kalker linear, no spin) */
        double Fy = -2.0 * m->f22 * (vy / V - psi);
        double Mz = -2.0 * m->f11 * m->b * (m->b * vpsi / V + m->lambda * y / m->r0);
        /* primary suspension to the frame point at xi */
        double dyr = y - (yf + xi * pf), dvr = vy - (vyf + xi * vpf);
        double Fp = -m->ky1 * dyr - m->cy1 * dvr;
        double Mp = -m->kpsi1 * (psi - pf) - m->cpsi1 * (vpsi - vpf);
        d[0] = vy;
        d[1] = vpsi;
        d[2] = (Fy + Fp) / m->m_ws;
        d[3] = (Mz + Mp) / m->I_ws;
        Ff -= Fp;
        Mf -= Mp + xi * Fp;
    }
    if (fm) {
        double *d = dx + 4 * nws;
        Ff += -m->ky2 * yf - m->cy2 * vyf;
        Mf += -m->kpsi2 * pf - m->cpsi2 * vpf;
        d[0] = vyf;
        d[1] = vpf;
        d[2] = Ff / m->m_frame;
        d[3] = Mf / m->I_frame;
    }
}

#define LIN_MAXN 12

int rw_lin_jacobian(double *out, const rw_lin_model *m, double V)
{
    size_t n = rw_lin_nstates(m);
    double x[LIN_MAXN] = {0}, fp[LIN_MAXN], fm[LIN_MAXN];
    if (!(V > 0) || m->m_ws <= 0 || m->I_ws <= 0 || m->r0 <= 0 ||
        (frame_moves(m) && (m->m_frame <= 0 || m->I_frame <= 0)))
        return RW_ERROR(RW_EINPUT, "linear model: V %g, masses/inertias and r0 must be > 0", V);
    for (size_t j = 0; j < n; ++j) {
        double h = (j % 4) < 2 ? 1e-6 : 1e-5; /* displacement / velocity scale */
        x[j] = h;
        rw_lin_rhs(m, V, x, fp);
        x[j] = -h;
        rw_lin_rhs(m, V, x, fm);
        x[j] = 0.0;
        for (size_t i = 0; i < n; ++i)
            out[i * n + j] = (fp[i] - fm[i]) / (2.0 * h);
    }
    return 0;
}

int rw_lin_max_real(double *out_re, double *out_im, const rw_lin_model *m, double V)
{
    int rc = 0;
    size_t n = rw_lin_nstates(m);
    double J[LIN_MAXN * LIN_MAXN];
    gsl_eigen_nonsymm_workspace *ws = NULL;
    gsl_vector_complex *ev = NULL;
    RW_CHECK(rw_lin_jacobian(J, m, V));
    gsl_matrix_view A = gsl_matrix_view_array(J, n, n);
    ws = gsl_eigen_nonsymm_alloc(n);
    ev = gsl_vector_complex_alloc(n);
    if (!ws || !ev) {
        rc = RW_ERROR(RW_ENOMEM, "linear model: out of memory");
        goto cleanup;
    }
    gsl_eigen_nonsymm_params(0, 1, ws); /* balance: the matrix mixes s^-1 and s^-2 scales */
    if (gsl_eigen_nonsymm(&A.matrix, ev, ws) != GSL_SUCCESS) {
        rc = RW_ERROR(RW_ENUMERIC, "linear model: eigenvalues did not converge at V %g", V);
        goto cleanup;
    }
    {
        double best = -INFINITY, bim = 0;
        for (size_t i = 0; i < n; ++i) {
            gsl_complex z = gsl_vector_complex_get(ev, i);
            if (GSL_REAL(z) > best) {
                best = GSL_REAL(z);
                bim = fabs(GSL_IMAG(z));
            }
        }
        *out_re = best;
        if (out_im)
            *out_im = bim;
    }
cleanup:
    if (ws)
        gsl_eigen_nonsymm_free(ws);
    if (ev)
        gsl_vector_complex_free(ev);
    return rc;
}

int rw_lin_critical_speed(double *out_V, double *out_freq, const rw_lin_model *m, double v_lo,
                          double v_hi, double tol)
{
    const int nscan = 200;
    double re, im, vprev = v_lo, reprev;
    if (!(v_lo > 0) || !(v_hi > v_lo))
        return RW_ERROR(RW_EINPUT, "linear critical speed: bracket %g..%g m/s", v_lo, v_hi);
    if (!(tol > 0))
        tol = 1e-3;
    RW_CHECK(rw_lin_max_real(&reprev, &im, m, v_lo));
    if (reprev > 0) {
        *out_V = v_lo;
        if (out_freq)
            *out_freq = im / (2 * M_PI);
        return 1;
    }
    for (int k = 1; k <= nscan; ++k) {
        double V = v_lo * pow(v_hi / v_lo, (double)k / nscan);
        RW_CHECK(rw_lin_max_real(&re, &im, m, V));
        if (re > 0) {
            double lo = vprev, hi = V;
            while (hi - lo > tol) {
                double mid = 0.5 * (lo + hi);
                RW_CHECK(rw_lin_max_real(&re, &im, m, mid));
                if (re > 0)
                    hi = mid;
                else
                    lo = mid;
            }
            *out_V = 0.5 * (lo + hi);
            RW_CHECK(rw_lin_max_real(&re, &im, m, *out_V));
            if (out_freq)
                *out_freq = im / (2 * M_PI);
            return 0;
        }
        vprev = V;
    }
    *out_V = INFINITY;
    if (out_freq)
        *out_freq = NAN;
    return 1;
}

int rw_lin_creep_coefficients(double *out_f11, double *out_f22, double N, double R,
                              double curv_wheel, double curv_rail, double delta, double E,
                              double nu)
{
    rw_elastic el;
    rw_hertz h;
    rw_kalker_cij c;
    double A = cos(delta) / (2.0 * R), B = 0.5 * (curv_wheel + curv_rail);
    if (!(N > 0) || !(R > 0) || !(A > 0) || !(B > 0))
        return RW_ERROR(RW_EINPUT, "creep coefficients: N %g, R %g, curvature sum %g must be > 0",
                        N, R, B);
    RW_CHECK(rw_hertz_elastic(&el, E, nu, E, nu));
    RW_CHECK(rw_hertz_solve(&h, N, A, B, el.Estar));
    RW_CHECK(rw_kalker_coefficients(&c, h.a / h.b, el.nu));
    *out_f11 = el.G * h.a * h.b * c.C11; /* PHYSICS §5, Kalker linear */
    *out_f22 = el.G * h.a * h.b * c.C22;
    return 0;
}

/* Sums of the elements joining bodies a and b: ky, cy, kx y^2, cx y^2. */
static int link_sums(const rw_vehicle *v, int a, int b, double out[4])
{
    int found = 0;
    memset(out, 0, 4 * sizeof *out);
    for (size_t e = 0; e < v->p.nelements; ++e) {
        const rw_vehicle_element *el = &v->p.elements[e];
        int b1 = v->elem_body[e][0], b2 = v->elem_body[e][1];
        double mult = el->symmetric ? 2.0 : 1.0, y2 = el->y * el->y;
        if (!((b1 == a && b2 == b) || (b1 == b && b2 == a)))
            continue;
        found = 1;
        out[0] += mult * el->ky;
        out[1] += mult * el->cy;
        out[2] += mult * el->kx * y2 + el->krz;
        out[3] += mult * el->cx * y2 + el->crz;
    }
    return found;
}

int rw_lin_from_vehicle(rw_lin_model *m, const rw_vehicle *v)
{
    int ws, frame = -1, second = -1, car = -1;
    double s[4];
    if (!v || v->npairs < 1)
        return RW_ERROR(RW_EINPUT, "linear model: vehicle without wheel pairs");
    ws = v->pairs[0].body;
    memset(m, 0, sizeof *m);
    m->m_ws = v->p.bodies[ws].mass;
    m->I_ws = v->p.bodies[ws].Iz;
    for (size_t b = 0; b < v->p.nbodies; ++b)
        if ((int)b != ws && link_sums(v, ws, (int)b, s)) {
            frame = (int)b;
            break;
        }
    if (frame < 0)
        return RW_ERROR(RW_EINPUT, "linear model: the leading wheel pair '%s' has no suspension",
                        v->p.bodies[ws].name);
    link_sums(v, ws, frame, s);
    m->ky1 = s[0];
    m->cy1 = s[1];
    m->kpsi1 = s[2];
    m->cpsi1 = s[3];
    m->nws = 1;
    if (v->p.bodies[frame].type == RW_BODY_BOGIE) {
        double s2[4];
        for (size_t p = 1; p < v->npairs; ++p)
            if (v->pairs[p].body != ws && link_sums(v, v->pairs[p].body, frame, s2)) {
                second = (int)p;
                break;
            }
        for (size_t b = 0; b < v->p.nbodies; ++b)
            if (v->p.bodies[b].type == RW_BODY_CARBODY && link_sums(v, frame, (int)b, s2)) {
                car = (int)b;
                break;
            }
        if (second >= 0 && car >= 0) {
            link_sums(v, frame, car, s2);
            m->nws = 2;
            m->a = 0.5 * fabs(v->pairs[0].x - v->pairs[second].x);
            m->m_frame = v->p.bodies[frame].mass;
            m->I_frame = v->p.bodies[frame].Iz;
            m->ky2 = s2[0];
            m->cy2 = s2[1];
            m->kpsi2 = s2[2];
            m->cpsi2 = s2[3];
        }
    }
    m->r0 = v->p.bodies[ws].wheel_radius;
    m->b = 0.5 * v->p.bodies[ws].contact_spacing;
    return 0;
}

int rw_lin_from_geometry(rw_lin_model *m, const rw_wrgeom *g, double wheel_load, double y_hat,
                         double E, double nu)
{
    rw_wrgeom_state st;
    double f11[2], f22[2], lam;
    RW_CHECK(rw_wrgeom_solve(g, 0.0, 0.0, &st));
    for (int s = 0; s < 2; ++s) {
        const rw_wrgeom_point *p = &st.side[s].p[0];
        RW_CHECK(rw_lin_creep_coefficients(&f11[s], &f22[s], wheel_load / cos(p->contact_angle),
                                           p->rolling_radius, p->curv_wheel, p->curv_rail,
                                           p->contact_angle, E, nu));
    }
    RW_CHECK(rw_indices_conicity(&lam, g, &y_hat, 1));
    m->f11 = 0.5 * (f11[0] + f11[1]);
    m->f22 = 0.5 * (f22[0] + f22[1]);
    m->b = 0.5 * fabs(st.side[0].p[0].y_track - st.side[1].p[0].y_track);
    m->r0 = 0.5 * (st.side[0].p[0].rolling_radius + st.side[1].p[0].rolling_radius);
    m->lambda = lam;
    return 0;
}

/* ---- nonlinear critical speed ------------------------------------------------------- */

void rw_crit_decay(rw_crit_run *out, const double *y, size_t n, const rw_crit_options *opt)
{
    int nc = opt->ncycles > 0 ? opt->ncycles : 2, nh = 2 * nc, ne = 0;
    double first = 0, last = 0, prev_ext = NAN;
    double *amp = NULL;
    size_t cap = n / 2 + 2, na = 0;
    out->a_first = out->a_last = out->ratio = NAN;
    out->nextrema = 0;
    amp = malloc(cap * sizeof *amp);
    if (!amp) {
        out->stable = 0;
        return;
    }
    /* extrema of y: sign changes of the increment (plateaus skipped) */
    {
        int dir = 0;
        for (size_t i = 1; i < n; ++i) {
            double d = y[i] - y[i - 1];
            int nd = d > 0 ? 1 : (d < 0 ? -1 : 0);
            if (nd == 0)
                continue;
            if (dir != 0 && nd != dir) {
                double e = y[i - 1];
                if (!isnan(prev_ext) && na < cap)
                    amp[na++] = 0.5 * fabs(e - prev_ext);
                prev_ext = e;
                ne++;
            } else if (dir == 0 && isnan(prev_ext)) {
                prev_ext = y[0]; /* the initial offset counts as the first extremum */
            }
            dir = nd;
        }
    }
    out->nextrema = ne;
    if (na == 0) {
        /* no oscillation: monotone creep back to the centre or divergence */
        double a0 = n ? fabs(y[0]) : 0, a1 = n ? fabs(y[n - 1]) : 0;
        out->a_first = a0;
        out->a_last = a1;
        out->ratio = a0 > 0 ? a1 / a0 : NAN;
        out->stable = a1 < opt->y_negligible || (a0 > 0 && a1 / a0 < opt->decay_ratio);
        free(amp);
        return;
    }
    {
        size_t k1 = na < (size_t)nh ? na : (size_t)nh;
        for (size_t i = 0; i < k1; ++i)
            first += amp[i];
        first /= (double)k1;
        for (size_t i = na - k1; i < na; ++i)
            last += amp[i];
        last /= (double)k1;
        /* the tail after the last extremum bounds the current amplitude from below */
        {
            double tail = 0.5 * fabs(y[n - 1] - prev_ext);
            if (na < (size_t)(2 * nh) && tail > last)
                last = tail;
        }
    }
    out->a_first = first;
    out->a_last = last;
    out->ratio = first > 0 ? last / first : NAN;
    out->stable = last < opt->y_negligible || (first > 0 && last / first < opt->decay_ratio);
    free(amp);
}

static void crit_opts(rw_crit_options *o, const rw_crit_options *opt)
{
    rw_crit_options d = RW_CRIT_OPTIONS_INIT;
    *o = opt ? *opt : d;
}

int rw_crit_run_at(rw_crit_run *out, const rw_vehicle *v, const rw_wrgeom_table *const *tables,
                   double V, const rw_crit_options *opt_in)
{
    int rc = 0, outcome;
    rw_crit_options opt;
    rw_decay_trace tr;
    memset(out, 0, sizeof *out);
    crit_opts(&opt, opt_in);
    out->V = V;
    if (!(V > 0) || !(opt.run.length > 0))
        return RW_ERROR(RW_EINPUT, "critical speed: V %g m/s, length %g m", V, opt.run.length);
    RW_TRY(rw_decay_trace_start(&tr, v, tables, V, &opt.run));
    for (size_t p = 0; p < v->npairs; ++p)
        RW_TRY(rw_dynamics_set_initial(tr.d, (size_t)v->pairs[p].body, opt.y0, 0.0, opt.ydot0, 0.0));
    /* stopped once displacement and velocity have died out */
    tr.y_now = 0.2 * opt.y_negligible;
    tr.y_window = 0.5 * opt.y_negligible;
    tr.measure = rw_hunting_peak;
    RW_TRY(rw_decay_trace_run(&tr, &outcome));
    /* lost contact / integrator failure at speed: counted as unstable */
    out->failed = outcome == RW_DECAY_LOST;
    rw_crit_decay(out, tr.y, tr.n, &opt);
    if (tr.died)
        out->stable = 1;
    if (out->failed)
        out->stable = 0;
cleanup:
    rw_decay_trace_free(&tr);
    return rc;
}

int rw_crit_speed(rw_crit_result *out, const rw_vehicle *v, const rw_wrgeom_table *const *tables,
                  const rw_crit_options *opt_in)
{
    rw_crit_options opt;
    rw_crit_run r;
    double lo, hi;
    struct timespec t0, t1;
    crit_opts(&opt, opt_in);
    memset(out, 0, sizeof *out);
    clock_gettime(CLOCK_MONOTONIC, &t0);
    if (!(opt.v_lo > 0) || !(opt.v_hi > opt.v_lo))
        return RW_ERROR(RW_EINPUT, "critical speed: bracket %g..%g m/s", opt.v_lo, opt.v_hi);
    if (!(opt.tol > 0))
        opt.tol = 0.5;
    out->v_stable = NAN;
    out->v_unstable = NAN;
    lo = opt.v_lo;
    RW_CHECK(rw_crit_run_at(&r, v, tables, lo, &opt));
    out->runs++;
    if (!r.stable) {
        out->V = lo;
        out->v_unstable = lo;
        goto done;
    }
    hi = NAN;
    {
        double step = opt.v_step > 0 ? opt.v_step : opt.v_hi - opt.v_lo;
        for (double V = lo + step;; V += step) {
            if (V > opt.v_hi - 1e-9 * opt.v_hi)
                V = opt.v_hi;
            RW_CHECK(rw_crit_run_at(&r, v, tables, V, &opt));
            out->runs++;
            if (!r.stable) {
                hi = V;
                break;
            }
            lo = V;
            if (V >= opt.v_hi)
                break;
        }
    }
    out->v_stable = lo;
    if (isnan(hi)) {
        out->V = INFINITY;
        goto done;
    }
    out->bracketed = 1;
    while (hi - lo > opt.tol) {
        double mid = 0.5 * (lo + hi);
        RW_CHECK(rw_crit_run_at(&r, v, tables, mid, &opt));
        out->runs++;
        if (r.stable)
            lo = mid;
        else
            hi = mid;
    }
    out->v_stable = lo;
    out->v_unstable = hi;
    out->V = hi;
done:
    clock_gettime(CLOCK_MONOTONIC, &t1);
    out->wall_time = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    return 0;
}

void rw_indices_options_init(rw_indices_options *o)
{
    rw_crit_options c = RW_CRIT_OPTIONS_INIT;
    memset(o, 0, sizeof *o);
    o->nonlinear = 1;
    o->linear = 1;
    o->nampl = 3;
    o->ampl[0] = 1e-3;
    o->ampl[1] = 3e-3;
    o->ampl[2] = 5e-3;
    o->lin_amplitude = 3e-3;
    o->E = 2.1e11;
    o->nu = 0.28;
    o->crit = c;
    {
        rw_hunting_options h = RW_HUNTING_OPTIONS_INIT;
        o->hunt = h;
    }
    o->method = RW_CRIT_METHOD_PERTURBATION;
}

static const char *const crit_method_names[] = {"perturbation", "continuation", NULL};

#define IC(f) offsetof(rw_indices_config, f)
static const rw_cfg_key indices_keys[] = {
    {.name = "enabled", .type = RW_CFG_BOOL, .def = "true", .offset = IC(enabled),
     .help = "evaluate the performance indices on the profiles of every wheel step"},
    {.name = "nonlinear", .type = RW_CFG_BOOL, .def = "false", .offset = IC(nonlinear),
     .help = "nonlinear critical speed by the perturbation method (001 §5.1; several dynamics runs)"},
    {.name = "linear", .type = RW_CFG_BOOL, .def = "true", .offset = IC(linear),
     .help = "linear critical speed of the leading bogie from the eigenvalues"},
    {.name = "amplitudes", .type = RW_CFG_DOUBLE_LIST, .unit = "mm", .scale = 1e-3, .def = "[1, 3, 5]",
     .offset = IC(amplitudes), .count_offset = IC(namplitudes),
     .help = "amplitudes of the equivalent conicity (at most 4)"},
    {.name = "linear_amplitude", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 0.1,
     .max = 10, .def = "3", .offset = IC(lin_amplitude),
     .help = "conicity amplitude used by the linear model"},
    {.name = "v_min", .type = RW_CFG_DOUBLE, .unit = "km/h", .scale = 1.0 / 3.6, .min = 1,
     .max = 2000, .def = "72", .offset = IC(v_lo), .help = "lowest speed of the critical-speed search"},
    {.name = "v_max", .type = RW_CFG_DOUBLE, .unit = "km/h", .scale = 1.0 / 3.6, .min = 1,
     .max = 2000, .def = "540", .offset = IC(v_hi), .help = "highest speed of the search"},
    {.name = "v_step", .type = RW_CFG_DOUBLE, .unit = "km/h", .scale = 1.0 / 3.6, .min = 0,
     .max = 2000, .def = "36", .offset = IC(v_step), .help = "upward scan step before the bisection"},
    {.name = "tolerance", .type = RW_CFG_DOUBLE, .unit = "km/h", .scale = 1.0 / 3.6, .min = 0.01,
     .max = 100, .def = "1.8", .offset = IC(tol), .help = "width at which the bisection stops"},
    {.name = "length", .type = RW_CFG_DOUBLE, .unit = "m", .min = 50, .max = 1e5, .def = "1500",
     .offset = IC(length), .help = "straight track per perturbation run"},
    {.name = "perturbation", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 0.01,
     .max = 15, .def = "3", .offset = IC(y0), .help = "initial lateral offset of every wheelset"},
    {.name = "decay_ratio", .type = RW_CFG_DOUBLE, .min = 0.01, .max = 1, .def = "0.5",
     .offset = IC(decay_ratio),
     .help = "stable when the last cycles' amplitude is below this fraction of the first ones'"},
    {.name = "mu", .type = RW_CFG_DOUBLE, .min = 0.01, .max = 1, .def = "0.4", .offset = IC(mu),
     .help = "friction on the straight track of the critical-speed runs"},
    {.name = "critical_speed_method", .type = RW_CFG_ENUM, .def = "perturbation", .enum_names = crit_method_names,
     .offset = IC(method),
     .help = "nonlinear critical speed: perturbation (001 §5.1, bisection on decay) | continuation "
             "(limit cycle followed down from continuation_start, hunting.h)"},
    {.name = "continuation_start", .type = RW_CFG_DOUBLE, .unit = "km/h", .scale = 1.0 / 3.6, .min = 0,
     .max = 2000, .def = "0", .offset = IC(cont_start),
     .help = "first speed of the continuation, on the large cycle (0: v_max)"},
    {.name = "continuation_step", .type = RW_CFG_DOUBLE, .unit = "km/h", .scale = 1.0 / 3.6, .min = 0.1,
     .max = 500, .def = "18", .offset = IC(cont_step), .help = "speed decrement of the continuation"},
    {.name = "continuation_offset", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 0.01,
     .max = 15, .def = "6", .offset = IC(cont_y0),
     .help = "initial lateral offset of every wheelset at the first continuation speed"},
    {.name = "cycle_amplitude", .type = RW_CFG_DOUBLE, .unit = "mm", .scale = 1e-3, .min = 0.001,
     .max = 10, .def = "0.1", .offset = IC(cont_amin),
     .help = "a limit cycle has at least this lateral amplitude of the leading wheelset after the transient "
             "(and does not decay); well below the amplitude at the fold, where the cycle collapses"},
    {.name = "continuation_shrink", .type = RW_CFG_DOUBLE, .min = 0, .max = 0.95, .def = "0.7",
     .offset = IC(cont_shrink),
     .help = "where the followed cycle dies, one retry from its last state times this factor, to go on "
             "along a smaller cycle that lives there (0: no retry; on the ERRI wagon 0.5 and 0.6 fell "
             "below the smaller cycle's basin, 0.7 reached it; hunting.h)"},
};
#undef IC

static int indices_validate(void *obj, const char *where)
{
    const rw_indices_config *c = obj;
    if (c->v_hi <= c->v_lo)
        return RW_ERROR(RW_EINPUT, "%s: indices: v_max must exceed v_min", where);
    if (c->namplitudes > RW_INDICES_MAX_AMPL)
        return RW_ERROR(RW_EINPUT, "%s: indices: at most %d amplitudes", where, RW_INDICES_MAX_AMPL);
    return 0;
}

const rw_cfg_schema rw_indices_schema = RW_CFG_SCHEMA("indices", rw_indices_config,
                                                      indices_keys, indices_validate);

int rw_indices_options_from_config(rw_indices_options *out, const rw_indices_config *cfg)
{
    rw_indices_options_init(out);
    if (cfg->namplitudes > RW_INDICES_MAX_AMPL)
        return RW_ERROR(RW_EINPUT, "indices: at most %d amplitudes", RW_INDICES_MAX_AMPL);
    out->nonlinear = cfg->enabled && cfg->nonlinear;
    out->linear = cfg->enabled && cfg->linear;
    out->nampl = cfg->enabled ? cfg->namplitudes : 0;
    for (size_t k = 0; k < out->nampl; ++k)
        out->ampl[k] = cfg->amplitudes[k];
    out->lin_amplitude = cfg->lin_amplitude;
    out->crit.v_lo = cfg->v_lo;
    out->crit.v_hi = cfg->v_hi;
    out->crit.v_step = cfg->v_step;
    out->crit.tol = cfg->tol;
    out->crit.y0 = cfg->y0;
    out->crit.decay_ratio = cfg->decay_ratio;
    out->method = cfg->method;
    out->hunt.v_start = cfg->cont_start > 0 ? cfg->cont_start : cfg->v_hi;
    out->hunt.v_min = cfg->v_lo;
    out->hunt.v_step = cfg->cont_step;
    out->hunt.tol = cfg->tol;
    out->hunt.y0 = cfg->cont_y0;
    out->hunt.a_min = cfg->cont_amin;
    out->hunt.shrink = cfg->cont_shrink;
    out->crit.run.length = out->hunt.run.length = cfg->length;
    out->crit.run.mu = out->hunt.run.mu = cfg->mu;
    return 0;
}

int rw_step_indices_compute(rw_step_indices *s, const rw_vehicle *v, const rw_wrgeom *g,
                            const rw_wrgeom_table *const *tables, const rw_indices_options *opt_in)
{
    rw_indices_options opt;
    if (opt_in)
        opt = *opt_in;
    else
        rw_indices_options_init(&opt);
    if (opt.nampl > RW_INDICES_MAX_AMPL)
        return RW_ERROR(RW_EINPUT, "indices: %zu conicity amplitudes > %d", opt.nampl,
                        RW_INDICES_MAX_AMPL);
    s->nampl = opt.nampl;
    for (size_t k = 0; k < opt.nampl; ++k)
        s->ampl[k] = opt.ampl[k];
    if (opt.nampl)
        RW_CHECK(rw_indices_conicity(s->conicity, g, opt.ampl, opt.nampl));
    /* Wickens' model needs a rigid axle: independent wheels have no yaw moment
     * from the rolling-radius difference, so no linear estimate for them */
    if (opt.linear && v && v->npairs > 0 && !v->p.bodies[v->pairs[0].body].independent) {
        rw_lin_model m;
        double V, f;
        int rc;
        RW_CHECK(rw_lin_from_vehicle(&m, v));
        RW_CHECK(rw_lin_from_geometry(&m, g, v->pairs[0].load / 2, opt.lin_amplitude, opt.E, opt.nu));
        rc = rw_lin_critical_speed(&V, &f, &m, 1.0, 1000.0, 0.01);
        if (rc < 0)
            return rc;
        s->v_crit_lin = V;
        s->f_crit_lin = f;
    }
    s->crit_method = opt.method;
    if (opt.nonlinear && tables && opt.method == RW_CRIT_METHOD_CONTINUATION) {
        rw_hunting_options h = opt.hunt;
        rw_hunting_result *hr = malloc(sizeof *hr);
        if (!hr)
            return RW_ERROR(RW_ENOMEM, "indices: continuation result");
        h.run = opt.crit.run;
        int rc = rw_hunting_continuation(hr, v, tables, &h);
        if (rc == 0) {
            s->v_crit = hr->V;
            s->v_crit_dead = hr->v_dead;
            s->nbranch = hr->npoints;
            for (size_t k = 0; k < hr->npoints; ++k) {
                s->branch_v[k] = hr->points[k].V;
                s->branch_a[k] = hr->points[k].amplitude;
                s->branch_alive[k] = (unsigned char)hr->points[k].alive;
                s->branch_retry[k] = (unsigned char)hr->points[k].restart;
            }
        }
        free(hr);
        RW_CHECK(rc);
        if (opt.bifurcation_png)
            RW_CHECK(rw_step_indices_bifurcation_png(s, opt.bifurcation_png));
    } else if (opt.nonlinear && tables) {
        rw_crit_result cr;
        RW_CHECK(rw_crit_speed(&cr, v, tables, &opt.crit));
        s->v_crit = cr.V;
    }
    return 0;
}

/* ---- step indices: CSV, JSON, bifurcation diagram ---------------------------------- */

int rw_step_indices_bifurcation_png(const rw_step_indices *s, const char *png_path)
{
    double v[RW_HUNTING_MAX_POINTS], a[RW_HUNTING_MAX_POINTS];
    int alive[RW_HUNTING_MAX_POINTS];
    size_t n = s->nbranch < RW_HUNTING_MAX_POINTS ? s->nbranch : RW_HUNTING_MAX_POINTS;
    for (size_t k = 0; k < n; ++k) {
        v[k] = s->branch_v[k] * 3.6;
        a[k] = s->branch_a[k] * 1e3;
        alive[k] = s->branch_alive[k];
    }
    rw_fig_bifurcation_data d;
    memset(&d, 0, sizeof d);
    d.n = (int)n;
    d.speed_kmh = v;
    d.amplitude_mm = a;
    d.alive = alive;
    d.v_crit_kmh = s->v_crit * 3.6;
    d.v_lin_kmh = s->v_crit_lin * 3.6;
    d.mileage_km = s->mileage;
    return rw_figure_bifurcation(png_path, &d);
}

/* ---- step indices: CSV and JSON ----------------------------------------------------- */

void rw_step_indices_init(rw_step_indices *s)
{
    memset(s, 0, sizeof *s);
    s->mileage = NAN;
    s->v_crit = s->v_crit_lin = s->f_crit_lin = s->sperling_lat = NAN;
    s->v_crit_dead = NAN;
    for (int k = 0; k < RW_INDICES_MAX_AMPL; ++k)
        s->ampl[k] = s->conicity[k] = NAN;
}

int rw_step_indices_from_acc(rw_step_indices *s, const rw_indices_acc *acc)
{
    int n = rw_indices_acc_nwheels(acc);
    if (n > RW_INDICES_MAX_WHEELS)
        return RW_ERROR(RW_EINPUT, "indices: %d wheels > %d", n, RW_INDICES_MAX_WHEELS);
    s->nwheels = n;
    for (int w = 0; w < n; ++w)
        s->wheel[w] = *rw_indices_acc_wheel(acc, w);
    return 0;
}

int rw_step_indices_csv_header(FILE *fp, const rw_step_indices *s)
{
    if (fprintf(fp, "mileage_km,v_crit_kmh,v_crit_lin_kmh,f_crit_lin_Hz") < 0)
        return RW_ERROR(RW_EIO, "indices CSV: write failed");
    for (size_t k = 0; k < s->nampl && k < RW_INDICES_MAX_AMPL; ++k)
        fprintf(fp, ",conicity_%gmm", s->ampl[k] * 1e3);
    fprintf(fp, ",sperling_lat");
    for (int w = 0; w < s->nwheels; ++w)
        fprintf(fp, ",yq_max_%d,nadal_ratio_%d,wear_number_N_%d", w, w, w);
    if (fprintf(fp, "\n") < 0)
        return RW_ERROR(RW_EIO, "indices CSV: write failed");
    return 0;
}

int rw_step_indices_csv_row(FILE *fp, const rw_step_indices *s)
{
    double v[4 + RW_INDICES_MAX_AMPL + 1 + 3 * RW_INDICES_MAX_WHEELS];
    size_t n = 0;
    v[n++] = s->mileage;
    v[n++] = s->v_crit * 3.6;
    v[n++] = s->v_crit_lin * 3.6;
    v[n++] = s->f_crit_lin;
    for (size_t k = 0; k < s->nampl && k < RW_INDICES_MAX_AMPL; ++k)
        v[n++] = s->conicity[k];
    v[n++] = s->sperling_lat;
    for (int w = 0; w < s->nwheels && w < RW_INDICES_MAX_WHEELS; ++w) {
        v[n++] = s->wheel[w].samples ? s->wheel[w].yq_max : NAN;
        v[n++] = s->wheel[w].samples ? s->wheel[w].nadal_ratio_max : NAN;
        v[n++] = s->wheel[w].samples ? s->wheel[w].wear_number_mean : NAN;
    }
    for (size_t i = 0; i < n; ++i)
        if (isinf(v[i]))
            v[i] = NAN; /* "stable up to the bracket": empty field */
    RW_CHECK(rw_csv_write_row(fp, v, n));
    return 0;
}

void rw_step_indices_json(rw_json *j, const rw_step_indices *s)
{
    rw_json_begin_object(j);
    rw_json_kv_number(j, "mileage_km", s->mileage);
    rw_json_kv_number(j, "critical_speed_kmh", s->v_crit * 3.6);
    rw_json_kv_bool(j, "critical_speed_above_bracket", isinf(s->v_crit) && s->v_crit > 0);
    rw_json_kv_string(j, "critical_speed_method", s->crit_method == RW_CRIT_METHOD_CONTINUATION ? "continuation"
                                                                                                : "perturbation");
    if (s->crit_method == RW_CRIT_METHOD_CONTINUATION) {
        rw_json_kv_number(j, "critical_speed_no_cycle_kmh", s->v_crit_dead * 3.6);
        rw_json_key(j, "continuation");
        rw_json_begin_array(j);
        for (size_t k = 0; k < s->nbranch; ++k) {
            rw_json_begin_object(j);
            rw_json_kv_number(j, "speed_kmh", s->branch_v[k] * 3.6);
            rw_json_kv_number(j, "amplitude_mm", s->branch_a[k] * 1e3);
            rw_json_kv_bool(j, "cycle", s->branch_alive[k]);
            rw_json_kv_bool(j, "retry", s->branch_retry[k]);
            rw_json_end_object(j);
        }
        rw_json_end_array(j);
    }
    rw_json_kv_number(j, "critical_speed_linear_kmh", s->v_crit_lin * 3.6);
    rw_json_kv_number(j, "critical_frequency_linear_Hz", s->f_crit_lin);
    rw_json_key(j, "conicity");
    rw_json_begin_array(j);
    for (size_t k = 0; k < s->nampl && k < RW_INDICES_MAX_AMPL; ++k) {
        rw_json_begin_object(j);
        rw_json_kv_number(j, "amplitude_mm", s->ampl[k] * 1e3);
        rw_json_kv_number(j, "tan_gamma_e", s->conicity[k]);
        rw_json_end_object(j);
    }
    rw_json_end_array(j);
    rw_json_kv_number(j, "sperling_lateral", s->sperling_lat);
    rw_json_key(j, "wheels");
    rw_json_begin_array(j);
    for (int w = 0; w < s->nwheels && w < RW_INDICES_MAX_WHEELS; ++w) {
        const rw_wheel_indices *r = &s->wheel[w];
        rw_json_begin_object(j);
        rw_json_kv_int(j, "wheel", w);
        rw_json_kv_number(j, "yq_max", r->samples ? r->yq_max : NAN);
        rw_json_kv_number(j, "nadal_ratio_max", r->samples ? r->nadal_ratio_max : NAN);
        rw_json_kv_number(j, "nadal_limit", r->nadal_limit);
        rw_json_kv_number(j, "contact_angle_deg", r->delta_at_max * 180.0 / M_PI);
        rw_json_kv_number(j, "wear_number_mean_N", r->samples ? r->wear_number_mean : NAN);
        rw_json_kv_number(j, "wear_number_max_N", r->samples ? r->wear_number_max : NAN);
        rw_json_end_object(j);
    }
    rw_json_end_array(j);
    rw_json_end_object(j);
}

/* ---- forecast ----------------------------------------------------------------------- */

/* One row per forecast quantity: enum, schema id, key, unit, factor from the file's unit
 * to SI, factor from SI to the report's unit, default enabled / min / max, what it is,
 * and the help of its section. */
#define FC_QUANTITIES(X)                                                                                  \
    X(RW_FC_SH, fc_sh, "Sh", "mm", 1e-3, 1e3, "true", "0", "36", "flange height Sh (EN 15313)",          \
      "flange height limits")                                                                           \
    X(RW_FC_SD, fc_sd, "Sd", "mm", 1e-3, 1e3, "true", "22", "33",                                       \
      "flange thickness Sd (EN 15313; national 20)", "flange thickness limits")                         \
    X(RW_FC_QR, fc_qr, "qR", "mm", 1e-3, 1e3, "true", "6.5", "0", "flange slope qR (EN 15313)",         \
      "flange slope limits")                                                                            \
    X(RW_FC_HB, fc_hb, "Hb", "mm", 1e-3, 1e3, "false", "0", "0", "tram flange height Hb",               \
      "tram flange height limits")                                                                      \
    X(RW_FC_LBE, fc_lbe, "Lbe", "mm", 1e-3, 1e3, "false", "0", "0", "tram flange width Lbe",            \
      "tram flange width limits")                                                                       \
    X(RW_FC_QRT, fc_qrt, "Qr", "mm", 1e-3, 1e3, "false", "0", "0", "tram flange slope Qr",              \
      "tram flange slope limits")                                                                       \
    X(RW_FC_CRACK, fc_crack, "crack", "mm", 1e-3, 1e3, "false", "0", "0", "crack depth",                \
      "crack depth limits")                                                                             \
    X(RW_FC_VCRIT, fc_vcrit, "critical_speed", "km/h", 1.0 / 3.6, 3.6, "false", "0", "0",               \
      "critical speed", "critical speed limits")                                                        \
    X(RW_FC_CONICITY, fc_con, "conicity", "-", 1.0, 1.0, "false", "0", "0", "equivalent conicity",      \
      "equivalent conicity limits")                                                                     \
    X(RW_FC_NADAL, fc_nadal, "nadal_ratio", "-", 1.0, 1.0, "false", "0", "0", "Y/Q over the Nadal limit", \
      "Y/Q over Nadal limit")

#define FC_NAME(e, id, key, un, sc, rep, en, mn, mx, what, sec) [e] = key,
#define FC_UNIT(e, id, key, un, sc, rep, en, mn, mx, what, sec) [e] = un,
#define FC_REPORT(e, id, key, un, sc, rep, en, mn, mx, what, sec) [e] = rep,
const char *const rw_forecast_names[RW_FC_NQ] = {FC_QUANTITIES(FC_NAME)};
static const char *const fc_unit[RW_FC_NQ] = {FC_QUANTITIES(FC_UNIT)};
static const double fc_scale[RW_FC_NQ] = {FC_QUANTITIES(FC_REPORT)};
#define FC_ONE(e, id, key, un, sc, rep, en, mn, mx, what, sec) +1
_Static_assert(0 FC_QUANTITIES(FC_ONE) == RW_FC_NQ, "one FC_QUANTITIES row per forecast quantity");
#undef FC_ONE
#undef FC_NAME
#undef FC_UNIT
#undef FC_REPORT

#define FB(f) offsetof(rw_forecast_bound, f)
#define FC_BOUND_SCHEMA(e, id, key, un, sc, rep, en, mn, mx, what, sec)                          \
    static const rw_cfg_key id##_keys[] = {                                                     \
        {.name = "enabled", .type = RW_CFG_BOOL, .def = en, .offset = FB(enabled),              \
         .help = "check this limit"},                                                           \
        {.name = "min", .type = RW_CFG_DOUBLE, .unit = un, .scale = sc, .def = mn,            \
         .offset = FB(min), .help = "lower limit of " what " (0: none)"},                       \
        {.name = "max", .type = RW_CFG_DOUBLE, .unit = un, .scale = sc, .def = mx,            \
         .offset = FB(max), .help = "upper limit of " what " (0: none)"},                       \
    };                                                                                          \
    static const rw_cfg_schema id##_schema = RW_CFG_SCHEMA(#id, rw_forecast_bound, id##_keys, NULL);
FC_QUANTITIES(FC_BOUND_SCHEMA)
#undef FC_BOUND_SCHEMA
#undef FB

#define FP(f) offsetof(rw_forecast_params, f)
#define FC_SECTION(e, id, key, un, sc, rep, en, mn, mx, what, sec)                                \
    {.name = key, .type = RW_CFG_SECTION, .offset = FP(q) + (size_t)(e) * sizeof(rw_forecast_bound), \
     .sub = &id##_schema, .help = sec},
static const rw_cfg_key forecast_keys[] = {
    {.name = "enabled", .type = RW_CFG_BOOL, .def = "true", .offset = FP(enabled),
     .help = "compute the re-profiling forecast"},
    {.name = "max_extrapolation", .type = RW_CFG_DOUBLE, .unit = "-", .min = 0, .max = 1000,
     .def = "3", .offset = FP(max_extrapolation),
     .help = "extrapolate beyond the last step up to this many simulated ranges (0: unbounded)"},
    FC_QUANTITIES(FC_SECTION)
};
#undef FC_SECTION
#undef FP

static int forecast_validate(void *obj, const char *where)
{
    const rw_forecast_params *p = obj;
    for (int i = 0; i < RW_FC_NQ; ++i)
        if (p->q[i].enabled && p->q[i].min != 0 && p->q[i].max != 0 && p->q[i].min >= p->q[i].max)
            return RW_ERROR(RW_EINPUT, "%s: forecast.%s: min must be below max", where,
                            rw_forecast_names[i]);
    return 0;
}

const rw_cfg_schema rw_forecast_schema = RW_CFG_SCHEMA("forecast", rw_forecast_params,
                                                       forecast_keys, forecast_validate);

int rw_forecast_defaults(rw_forecast_params *out)
{
    RW_CHECK(rw_cfg_defaults(&rw_forecast_schema, out));
    return 0;
}

static int violates(double v, double limit, int is_min)
{
    return is_min ? v < limit : v > limit;
}

int rw_forecast_crossing(double *out, const double *mileage, const double *value, size_t n,
                         double limit, int is_min, double max_extrap)
{
    size_t i0 = (size_t)-1, i1 = (size_t)-1, first = (size_t)-1;
    *out = INFINITY;
    for (size_t i = 0; i < n; ++i) {
        if (isnan(value[i]) || isnan(mileage[i]))
            continue;
        if (first == (size_t)-1) {
            first = i;
            if (violates(value[i], limit, is_min) || value[i] == limit) {
                *out = mileage[i];
                return 1;
            }
        } else if (violates(value[i], limit, is_min) || value[i] == limit) {
            /* linear interpolation between the previous valid point and this one */
            double m0 = mileage[i1], v0 = value[i1];
            double t = (limit - v0) / (value[i] - v0);
            *out = m0 + t * (mileage[i] - m0);
            return 1;
        }
        i0 = i1;
        i1 = i;
    }
    if (i0 == (size_t)-1 || i1 == (size_t)-1)
        return 0;
    {
        double dm = mileage[i1] - mileage[i0], dv = value[i1] - value[i0], slope, m;
        if (!(dm > 0))
            return 0;
        slope = dv / dm;
        if (slope == 0 || (is_min ? slope > 0 : slope < 0))
            return 0; /* moving away from the limit */
        m = mileage[i1] + (limit - value[i1]) / slope;
        if (max_extrap > 0 && m > mileage[i1] + max_extrap * (mileage[i1] - mileage[first]))
            return 0;
        *out = m;
        return 2;
    }
}

int rw_forecast_evaluate(rw_forecast_result *out, const rw_forecast_params *par,
                         const rw_forecast_series *series, size_t nseries)
{
    memset(out, 0, sizeof *out);
    out->limiting = -1;
    out->mileage = INFINITY;
    out->last_mileage = NAN;
    for (int q = 0; q < RW_FC_NQ; ++q) {
        out->item[q].quantity = q;
        out->item[q].mileage = INFINITY;
        out->item[q].limit = NAN;
    }
    for (size_t s = 0; s < nseries; ++s) {
        int q = -1;
        for (int k = 0; k < RW_FC_NQ; ++k)
            if (series[s].name && strcmp(series[s].name, rw_forecast_names[k]) == 0)
                q = k;
        if (q < 0)
            return RW_ERROR(RW_EINPUT, "forecast: unknown series '%s'",
                            series[s].name ? series[s].name : "(null)");
        for (size_t i = series[s].n; i-- > 0;)
            if (!isnan(series[s].mileage[i]) && !isnan(series[s].value[i])) {
                if (isnan(out->last_mileage) || series[s].mileage[i] > out->last_mileage)
                    out->last_mileage = series[s].mileage[i];
                break;
            }
        if (!par->enabled || !par->q[q].enabled)
            continue;
        for (int side = 0; side < 2; ++side) {
            double limit = side == 0 ? par->q[q].min : par->q[q].max, m;
            int r, valid = 0;
            if (limit == 0)
                continue;
            for (size_t i = 0; i < series[s].n; ++i)
                valid += !isnan(series[s].value[i]);
            if (!valid)
                continue;
            r = rw_forecast_crossing(&m, series[s].mileage, series[s].value, series[s].n, limit,
                                     side == 0, par->max_extrapolation);
            rw_forecast_item *it = &out->item[q];
            if (!it->evaluated || (r > 0 && m < it->mileage)) {
                it->evaluated = 1;
                it->bound = side == 0 ? -1 : 1;
                it->limit = limit;
                it->reached = r > 0;
                it->extrapolated = r == 2;
                it->mileage = r > 0 ? m : INFINITY;
            }
        }
    }
    for (int q = 0; q < RW_FC_NQ; ++q)
        if (out->item[q].reached && out->item[q].mileage < out->mileage) {
            out->mileage = out->item[q].mileage;
            out->limiting = q;
            out->extrapolated = out->item[q].extrapolated;
        }
    return 0;
}

void rw_forecast_json(rw_json *j, const rw_forecast_result *r)
{
    rw_json_begin_object(j);
    rw_json_kv_string(j, "limiting_criterion", r->limiting >= 0 ? rw_forecast_names[r->limiting] : NULL);
    rw_json_kv_number(j, "reprofiling_mileage_km", r->mileage);
    rw_json_kv_bool(j, "extrapolated", r->extrapolated);
    rw_json_kv_number(j, "simulated_until_km", r->last_mileage);
    rw_json_key(j, "criteria");
    rw_json_begin_object(j);
    for (int q = 0; q < RW_FC_NQ; ++q) {
        const rw_forecast_item *it = &r->item[q];
        if (!it->evaluated)
            continue;
        rw_json_key(j, rw_forecast_names[q]);
        rw_json_begin_object(j);
        rw_json_kv_string(j, "bound", it->bound < 0 ? "min" : "max");
        rw_json_kv_number(j, "limit", it->limit * fc_scale[q]);
        rw_json_kv_string(j, "unit", fc_unit[q]);
        rw_json_kv_bool(j, "reached", it->reached);
        rw_json_kv_number(j, "mileage_km", it->mileage);
        rw_json_kv_bool(j, "extrapolated", it->extrapolated);
        rw_json_end_object(j);
    }
    rw_json_end_object(j);
    rw_json_end_object(j);
}

int rw_forecast_markdown(FILE *fp, const rw_forecast_result *r, const char *wheel_name)
{
    const char *w = wheel_name ? wheel_name : "wheel";
    int e;
    if (r->limiting < 0)
        e = fprintf(fp, "- %s: no configured limit is reached within the simulated %.0f km "
                        "(nor by extrapolation).\n", w, r->last_mileage);
    else
        e = fprintf(fp, "- %s: re-profiling at %.0f km, limited by %s (%s %g %s)%s.\n", w,
                    r->mileage, rw_forecast_names[r->limiting],
                    r->item[r->limiting].bound < 0 ? "min" : "max",
                    r->item[r->limiting].limit * fc_scale[r->limiting], fc_unit[r->limiting],
                    r->extrapolated ? ", extrapolated beyond the simulated range from the last two steps" : "");
    return e < 0 ? RW_ERROR(RW_EIO, "forecast: write failed") : 0;
}
