/* railwear — sparse finite-element track in a moving window (see track_fe.h). */
#include "railwear/track_fe.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cholmod.h>
#include <umfpack.h>

#include "railwear/error.h"
#include "railwear/vec.h"

enum { NDOF_NODE = 5 };                 /* uz, duz/dx, uy, duy/dx, phi */
enum { D_UZ = 0, D_SZ = 1, D_UY = 2, D_SY = 3, D_PHI = 4 };

struct rw_track_fe {
    int model;
    int ne;               /* elements per bay */
    int P;                /* bays per period */
    int S;                /* structure DOFs per period */
    long nper;            /* periods in the window */
    long ncell;           /* bays in the window */
    long nnode;           /* rail nodes per rail (ncell*ne + 1) */
    size_t B;             /* DOFs per period block */
    size_t n;             /* DOFs */
    double a, le;         /* bay length, element length */
    double period;        /* period length */
    double margin;
    double x0;            /* window start (first support) */
    long nshift;
    long nfactor;
    double t;

    cholmod_common cm;
    int cm_started;
    cholmod_sparse *K, *C, *M, *Keff;  /* upper triangle, same pattern */
    cholmod_factor *L;
    double fact_dt;       /* dt of the current factor; -1 static K; 0 none */
    double factor_seconds, solve_seconds;

    cholmod_dense *u, *v, *acc, *f, *w1, *w2, *X, *Y, *E;
    double *tmp;          /* n, for shifting */
    /* full CSR of M and C without explicit zeros (gather products, no scatter) */
    int *mp, *mi, *cp, *ci;
    double *mx, *cx;
};

/* ---- numbering ----------------------------------------------------------- */

static size_t rail_dof(const rw_track_fe *fe, int r, long g, int k)
{
    if (g >= fe->ncell * fe->ne)
        return (size_t)fe->nper * fe->B + (size_t)(r * NDOF_NODE + k);
    long c = g / fe->ne, j = g % fe->ne;
    long p = c / fe->P, q = c % fe->P;
    return (size_t)p * fe->B + (size_t)(q * 2 * NDOF_NODE * fe->ne + r * NDOF_NODE * fe->ne + j * NDOF_NODE + k);
}

static size_t struct_dof(const rw_track_fe *fe, long p, int s)
{
    return (size_t)p * fe->B + (size_t)(fe->P * 2 * NDOF_NODE * fe->ne + s);
}

/* ---- assembly ------------------------------------------------------------ */

typedef struct {
    size_t n, cap;
    int *i, *j;
    double *k, *c, *m;
} trip;

static int trip_add(trip *t, size_t i, size_t j, double k, double c, double m)
{
    if (i > j) {
        size_t s = i;
        i = j;
        j = s;
    }
    size_t need = t->n + 1, ci = t->cap, cj = t->cap, ck = t->cap, cc = t->cap; /* t->cap grows last */
    RW_CHECK(RW_VEC_RESERVE(t->i, ci, need, 4096));
    RW_CHECK(RW_VEC_RESERVE(t->j, cj, need, 4096));
    RW_CHECK(RW_VEC_RESERVE(t->k, ck, need, 4096));
    RW_CHECK(RW_VEC_RESERVE(t->c, cc, need, 4096));
    RW_CHECK(RW_VEC_RESERVE(t->m, t->cap, need, 4096));
    t->i[t->n] = (int)i;
    t->j[t->n] = (int)j;
    t->k[t->n] = k;
    t->c[t->n] = c;
    t->m[t->n] = m;
    t->n++;
    return 0;
}

/* Spring–damper on the linear combination sum coef[q]*u[dof[q]] (ground implied). */
static int add_spring(trip *t, int nd, const size_t *dof, const double *coef, double k, double c)
{
    for (int p = 0; p < nd; p++)
        for (int q = p; q < nd; q++)
            RW_CHECK(trip_add(t, dof[p], dof[q], k * coef[p] * coef[q], c * coef[p] * coef[q], 0.0));
    return 0;
}

static int add_mass(trip *t, size_t dof, double m) { return trip_add(t, dof, dof, 0.0, 0.0, m); }

/* Hermite beam element (w1, s1, w2, s2): stiffness EI and consistent mass m per length. */
static int add_beam(trip *t, const size_t dof[4], double EI, double m, double L)
{
    double L2 = L * L, kk = EI / (L2 * L), mm = m * L / 420.0;
    const double ks[4][4] = {{12, 6 * L, -12, 6 * L}, {6 * L, 4 * L2, -6 * L, 2 * L2},
                             {-12, -6 * L, 12, -6 * L}, {6 * L, 2 * L2, -6 * L, 4 * L2}};
    const double ms[4][4] = {{156, 22 * L, 54, -13 * L}, {22 * L, 4 * L2, 13 * L, -3 * L2},
                             {54, 13 * L, 156, -22 * L}, {-13 * L, -3 * L2, -22 * L, 4 * L2}};
    for (int p = 0; p < 4; p++)
        for (int q = p; q < 4; q++)
            RW_CHECK(trip_add(t, dof[p], dof[q], kk * ks[p][q], 0.0, mm * ms[p][q]));
    return 0;
}

static int add_rod(trip *t, size_t d1, size_t d2, double GJ, double rhoIp, double L)
{
    RW_CHECK(trip_add(t, d1, d1, GJ / L, 0.0, rhoIp * L / 3.0));
    RW_CHECK(trip_add(t, d2, d2, GJ / L, 0.0, rhoIp * L / 3.0));
    RW_CHECK(trip_add(t, d1, d2, -GJ / L, 0.0, rhoIp * L / 6.0));
    return 0;
}

static int assemble_rails(const rw_track_fe *fe, const rw_track_params *p, trip *t)
{
    const rw_track_rail_params *r = &p->rail;
    for (int rr = 0; rr < 2; rr++)
        for (long g = 0; g + 1 < fe->nnode; g++) {
            size_t dv[4] = {rail_dof(fe, rr, g, D_UZ), rail_dof(fe, rr, g, D_SZ),
                            rail_dof(fe, rr, g + 1, D_UZ), rail_dof(fe, rr, g + 1, D_SZ)};
            size_t dl[4] = {rail_dof(fe, rr, g, D_UY), rail_dof(fe, rr, g, D_SY),
                            rail_dof(fe, rr, g + 1, D_UY), rail_dof(fe, rr, g + 1, D_SY)};
            RW_CHECK(add_beam(t, dv, r->E * r->I_vert, r->mass, fe->le));
            RW_CHECK(add_beam(t, dl, r->E * r->I_lat, r->mass, fe->le));
            RW_CHECK(add_rod(t, rail_dof(fe, rr, g, D_PHI), rail_dof(fe, rr, g + 1, D_PHI),
                             r->G * r->J_tors, r->rho_Ip, fe->le));
        }
    return 0;
}

/* Ballasted period = one sleeper: 0 zs_L, 1 zs_R, 2 ys, 3 zb_L, 4 zb_R. */
static int assemble_ballasted(const rw_track_fe *fe, const rw_track_params *p, trip *t)
{
    const rw_track_pad_params *pd = &p->pad;
    const rw_track_ballast_params *b = &p->ballast;
    double bw = p->rail.rail_spacing;
    for (long per = 0; per < fe->nper; per++) {
        long g = per * fe->ne; /* P = 1 */
        size_t zs[2] = {struct_dof(fe, per, 0), struct_dof(fe, per, 1)};
        size_t ys = struct_dof(fe, per, 2);
        size_t zb[2] = {struct_dof(fe, per, 3), struct_dof(fe, per, 4)};
        for (int r = 0; r < 2; r++) {
            size_t d2[2];
            double c2[2] = {1.0, -1.0};
            d2[0] = rail_dof(fe, r, g, D_UZ);
            d2[1] = zs[r];
            RW_CHECK(add_spring(t, 2, d2, c2, pd->k_vert, pd->c_vert));
            d2[0] = rail_dof(fe, r, g, D_UY);
            d2[1] = ys;
            RW_CHECK(add_spring(t, 2, d2, c2, pd->k_lat, pd->c_lat));
            /* rail roll against sleeper roll (zs_L - zs_R)/b */
            size_t d3[3] = {rail_dof(fe, r, g, D_PHI), zs[0], zs[1]};
            double c3[3] = {1.0, -1.0 / bw, 1.0 / bw};
            RW_CHECK(add_spring(t, 3, d3, c3, pd->k_roll, pd->c_roll));
            d2[0] = zs[r];
            d2[1] = zb[r];
            RW_CHECK(add_spring(t, 2, d2, c2, b->k_ballast, b->c_ballast));
            RW_CHECK(add_spring(t, 1, &zb[r], c2, b->k_subgrade, b->c_subgrade));
            RW_CHECK(add_mass(t, zs[r], 0.5 * b->sleeper_mass));
            RW_CHECK(add_mass(t, zb[r], b->ballast_mass));
        }
        RW_CHECK(add_spring(t, 1, &ys, (const double[]){1.0}, b->k_lat, b->c_lat));
        RW_CHECK(add_mass(t, ys, b->sleeper_mass));
    }
    return 0;
}

/* Slab period: 0 zs, 1 pitch (z at d: zs + d*th), 2 roll (z at y: zs + y*ps), 3 ys,
 * 4..7 the same for the base. */
static int assemble_slab(const rw_track_fe *fe, const rw_track_params *p, trip *t)
{
    const rw_track_pad_params *pd = &p->pad;
    const rw_track_slab_params *s = &p->slab;
    double bw = p->rail.rail_spacing;
    double ms = s->density * s->length * s->width * s->thickness;
    double mb = s->density * fe->period * s->base_width * s->base_thickness;
    for (long per = 0; per < fe->nper; per++) {
        size_t d[8];
        for (int k = 0; k < 8; k++)
            d[k] = struct_dof(fe, per, k);
        RW_CHECK(add_mass(t, d[0], ms));
        RW_CHECK(add_mass(t, d[1], ms * (s->length * s->length + s->thickness * s->thickness) / 12.0));
        RW_CHECK(add_mass(t, d[2], ms * (s->width * s->width + s->thickness * s->thickness) / 12.0));
        RW_CHECK(add_mass(t, d[3], ms));
        RW_CHECK(add_mass(t, d[4], mb));
        RW_CHECK(add_mass(t, d[5], mb * (fe->period * fe->period + s->base_thickness * s->base_thickness) / 12.0));
        RW_CHECK(add_mass(t, d[6], mb * (s->base_width * s->base_width + s->base_thickness * s->base_thickness) / 12.0));
        RW_CHECK(add_mass(t, d[7], mb));
        for (int q = 0; q < fe->P; q++) {
            long g = (per * fe->P + q) * fe->ne;
            double dx = (q - 0.5 * (fe->P - 1)) * fe->a;
            for (int r = 0; r < 2; r++) {
                double yr = r == 0 ? 0.5 * bw : -0.5 * bw;
                size_t d4[4] = {rail_dof(fe, r, g, D_UZ), d[0], d[1], d[2]};
                double c4[4] = {1.0, -1.0, -dx, -yr};
                RW_CHECK(add_spring(t, 4, d4, c4, pd->k_vert, pd->c_vert));
                size_t d2[2] = {rail_dof(fe, r, g, D_UY), d[3]};
                double c2[2] = {1.0, -1.0};
                RW_CHECK(add_spring(t, 2, d2, c2, pd->k_lat, pd->c_lat));
                d2[0] = rail_dof(fe, r, g, D_PHI);
                d2[1] = d[2];
                RW_CHECK(add_spring(t, 2, d2, c2, pd->k_roll, pd->c_roll));
                size_t d6[6] = {d[0], d[1], d[2], d[4], d[5], d[6]};
                double c6[6] = {1.0, dx, yr, -1.0, -dx, -yr};
                RW_CHECK(add_spring(t, 6, d6, c6, s->k_ca, s->c_ca));
                d2[0] = d[3];
                d2[1] = d[7];
                RW_CHECK(add_spring(t, 2, d2, c2, s->k_ca_lat, s->c_ca_lat));
                RW_CHECK(add_spring(t, 3, &d[4], (const double[]){1.0, dx, yr}, s->k_subgrade, s->c_subgrade));
                RW_CHECK(add_spring(t, 1, &d[7], (const double[]){1.0}, s->k_subgrade_lat, s->c_subgrade_lat));
            }
        }
    }
    return 0;
}

static cholmod_sparse *trip_to_sparse(const rw_track_fe *fe, const trip *t, const double *val,
                                      cholmod_common *cm)
{
    cholmod_triplet *T = cholmod_allocate_triplet(fe->n, fe->n, t->n, 1, CHOLMOD_REAL, cm);
    if (!T)
        return NULL;
    memcpy(T->i, t->i, t->n * sizeof(int));
    memcpy(T->j, t->j, t->n * sizeof(int));
    memcpy(T->x, val, t->n * sizeof(double));
    T->nnz = t->n;
    cholmod_sparse *A = cholmod_triplet_to_sparse(T, t->n, cm);
    cholmod_free_triplet(&T, cm);
    return A;
}

static int validate(const rw_track_params *p)
{
    const rw_track_rail_params *r = &p->rail;
    if (!(r->E > 0 && r->G > 0 && r->I_vert > 0 && r->I_lat > 0 && r->J_tors > 0 && r->mass > 0 &&
          r->rho_Ip > 0 && r->rail_spacing > 0))
        return RW_ERROR(RW_EINPUT, "track: rail properties must be positive");
    if (p->window.elements_per_bay < 1 || p->window.elements_per_bay > 64)
        return RW_ERROR(RW_EINPUT, "track: window.elements_per_bay %d out of 1..64", p->window.elements_per_bay);
    if (!(p->window.length > 0) || !(p->window.margin >= 0))
        return RW_ERROR(RW_EINPUT, "track: window length/margin invalid");
    if (!(p->pad.k_vert > 0 && p->pad.k_lat > 0 && p->pad.k_roll > 0))
        return RW_ERROR(RW_EINPUT, "track: railpad stiffnesses must be positive");
    if (!(p->pad.c_vert >= 0 && p->pad.c_lat >= 0 && p->pad.c_roll >= 0 && p->ballast.c_ballast >= 0 &&
          p->ballast.c_subgrade >= 0 && p->ballast.c_lat >= 0 && p->slab.c_ca >= 0 && p->slab.c_ca_lat >= 0 &&
          p->slab.c_subgrade >= 0 && p->slab.c_subgrade_lat >= 0))
        return RW_ERROR(RW_EINPUT, "track: damping coefficients must not be negative");
    if (p->model == RW_TRACK_FE_BALLASTED) {
        const rw_track_ballast_params *b = &p->ballast;
        if (!(b->spacing > 0 && b->sleeper_mass > 0 && b->ballast_mass > 0 && b->k_ballast > 0 &&
              b->k_subgrade > 0 && b->k_lat > 0))
            return RW_ERROR(RW_EINPUT, "track: ballasted track parameters must be positive");
    } else if (p->model == RW_TRACK_FE_SLAB) {
        const rw_track_slab_params *s = &p->slab;
        if (!(s->spacing > 0 && s->fasteners_per_slab >= 1 && s->length > 0 && s->width > 0 &&
              s->thickness > 0 && s->density > 0 && s->base_width > 0 && s->base_thickness > 0 &&
              s->k_ca > 0 && s->k_ca_lat > 0 && s->k_subgrade > 0 && s->k_subgrade_lat > 0))
            return RW_ERROR(RW_EINPUT, "track: slab track parameters must be positive");
        if (s->length > s->spacing * s->fasteners_per_slab + 1e-9)
            return RW_ERROR(RW_EINPUT, "track: slab length %g m exceeds fasteners_per_slab x spacing %g m",
                            s->length, s->spacing * s->fasteners_per_slab);
    } else {
        return RW_ERROR(RW_EINPUT, "track: model %d is not a finite-element model", p->model);
    }
    return 0;
}

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Full (both triangles) compressed rows of a symmetric upper-stored matrix, zeros dropped. */
static int build_csr(const rw_track_fe *fe, const cholmod_sparse *A, int **op, int **oi, double **ox)
{
    const int *Ap = A->p, *Ai = A->i;
    const double *Ax = A->x;
    size_t n = fe->n;
    int *cnt = calloc(n + 1, sizeof *cnt);
    if (!cnt)
        return RW_ERROR(RW_ENOMEM, "track: out of memory");
    for (size_t j = 0; j < n; j++)
        for (int q = Ap[j]; q < Ap[j + 1]; q++)
            if (Ax[q] != 0.0) {
                cnt[Ai[q] + 1]++;
                if ((size_t)Ai[q] != j)
                    cnt[j + 1]++;
            }
    for (size_t i = 0; i < n; i++)
        cnt[i + 1] += cnt[i];
    int *p = malloc((n + 1) * sizeof *p), *ix = malloc(((size_t)cnt[n] + 1) * sizeof *ix);
    double *x = malloc(((size_t)cnt[n] + 1) * sizeof *x);
    if (!p || !ix || !x) {
        free(cnt);
        free(p);
        free(ix);
        free(x);
        return RW_ERROR(RW_ENOMEM, "track: out of memory");
    }
    memcpy(p, cnt, (n + 1) * sizeof *p);
    for (size_t j = 0; j < n; j++)
        for (int q = Ap[j]; q < Ap[j + 1]; q++)
            if (Ax[q] != 0.0) {
                int i = Ai[q];
                ix[cnt[i]] = (int)j;
                x[cnt[i]++] = Ax[q];
                if ((size_t)i != j) {
                    ix[cnt[j]] = i;
                    x[cnt[j]++] = Ax[q];
                }
            }
    free(cnt);
    *op = p;
    *oi = ix;
    *ox = x;
    return 0;
}

static cholmod_dense *zeros(const rw_track_fe *fe, cholmod_common *cm)
{
    return cholmod_zeros(fe->n, 1, CHOLMOD_REAL, cm);
}

int rw_track_fe_new(rw_track_fe **out, const rw_track_params *p, double x_start)
{
    int rc = 0;
    trip t = {0};
    rw_track_fe *fe = NULL;
    *out = NULL;
    RW_TRY(validate(p));
    fe = calloc(1, sizeof *fe);
    if (!fe) {
        rc = RW_ERROR(RW_ENOMEM, "track: out of memory");
        goto cleanup;
    }
    fe->model = p->model;
    fe->ne = p->window.elements_per_bay;
    if (p->model == RW_TRACK_FE_BALLASTED) {
        fe->P = 1;
        fe->S = 5;
        fe->a = p->ballast.spacing;
    } else {
        fe->P = p->slab.fasteners_per_slab;
        fe->S = 8;
        fe->a = p->slab.spacing;
    }
    fe->le = fe->a / fe->ne;
    fe->period = fe->a * fe->P;
    fe->nper = (long)ceil(p->window.length / fe->period - 1e-9);
    if (fe->nper < 2)
        fe->nper = 2;
    fe->ncell = fe->nper * fe->P;
    fe->nnode = fe->ncell * fe->ne + 1;
    fe->B = (size_t)(fe->P * 2 * NDOF_NODE * fe->ne + fe->S);
    fe->n = (size_t)fe->nper * fe->B + 2 * NDOF_NODE;
    fe->margin = p->window.margin;
    fe->x0 = x_start;
    if (fe->n > 20000000u) {
        rc = RW_ERROR(RW_EINPUT, "track: window of %zu DOFs is too large", fe->n);
        goto cleanup;
    }

    cholmod_start(&fe->cm);
    fe->cm_started = 1;
    fe->cm.print = 0;
    /* banded-like pattern, small fronts: the simplicial LDL' solve beats BLAS supernodes */
    fe->cm.supernodal = CHOLMOD_SIMPLICIAL;

    RW_TRY(assemble_rails(fe, p, &t));
    if (p->model == RW_TRACK_FE_BALLASTED)
        RW_TRY(assemble_ballasted(fe, p, &t));
    else
        RW_TRY(assemble_slab(fe, p, &t));

    fe->K = trip_to_sparse(fe, &t, t.k, &fe->cm);
    fe->C = trip_to_sparse(fe, &t, t.c, &fe->cm);
    fe->M = trip_to_sparse(fe, &t, t.m, &fe->cm);
    fe->Keff = fe->K ? cholmod_copy_sparse(fe->K, &fe->cm) : NULL;
    if (!fe->K || !fe->C || !fe->M || !fe->Keff) {
        rc = RW_ERROR(RW_ENOMEM, "track: sparse assembly failed (CHOLMOD status %d)", fe->cm.status);
        goto cleanup;
    }
    /* The three matrices share one pattern (same triplet sequence). */
    {
        size_t nz = ((int *)fe->K->p)[fe->n];
        if ((size_t)((int *)fe->M->p)[fe->n] != nz || (size_t)((int *)fe->C->p)[fe->n] != nz ||
            memcmp(fe->K->i, fe->M->i, nz * sizeof(int)) || memcmp(fe->K->i, fe->C->i, nz * sizeof(int))) {
            rc = RW_ERROR(RW_EINTERNAL, "track: K, C, M patterns differ");
            goto cleanup;
        }
    }
    RW_TRY(build_csr(fe, fe->M, &fe->mp, &fe->mi, &fe->mx));
    RW_TRY(build_csr(fe, fe->C, &fe->cp, &fe->ci, &fe->cx));
    fe->L = cholmod_analyze(fe->Keff, &fe->cm);
    if (!fe->L) {
        rc = RW_ERROR(RW_ENUMERIC, "track: CHOLMOD analyse failed (status %d)", fe->cm.status);
        goto cleanup;
    }
    fe->u = zeros(fe, &fe->cm);
    fe->v = zeros(fe, &fe->cm);
    fe->acc = zeros(fe, &fe->cm);
    fe->f = zeros(fe, &fe->cm);
    fe->w1 = zeros(fe, &fe->cm);
    fe->w2 = zeros(fe, &fe->cm);
    fe->tmp = malloc(fe->n * sizeof(double));
    if (!fe->u || !fe->v || !fe->acc || !fe->f || !fe->w1 || !fe->w2 || !fe->tmp) {
        rc = RW_ERROR(RW_ENOMEM, "track: out of memory");
        goto cleanup;
    }
    *out = fe;
    fe = NULL;
cleanup:
    free(t.i);
    free(t.j);
    free(t.k);
    free(t.c);
    free(t.m);
    rw_track_fe_free(fe);
    return rc;
}

void rw_track_fe_free(rw_track_fe *fe)
{
    if (!fe)
        return;
    if (fe->cm_started) {
        cholmod_free_sparse(&fe->K, &fe->cm);
        cholmod_free_sparse(&fe->C, &fe->cm);
        cholmod_free_sparse(&fe->M, &fe->cm);
        cholmod_free_sparse(&fe->Keff, &fe->cm);
        cholmod_free_factor(&fe->L, &fe->cm);
        cholmod_free_dense(&fe->u, &fe->cm);
        cholmod_free_dense(&fe->v, &fe->cm);
        cholmod_free_dense(&fe->acc, &fe->cm);
        cholmod_free_dense(&fe->f, &fe->cm);
        cholmod_free_dense(&fe->w1, &fe->cm);
        cholmod_free_dense(&fe->w2, &fe->cm);
        cholmod_free_dense(&fe->X, &fe->cm);
        cholmod_free_dense(&fe->Y, &fe->cm);
        cholmod_free_dense(&fe->E, &fe->cm);
        cholmod_finish(&fe->cm);
    }
    free(fe->tmp);
    free(fe->mp);
    free(fe->mi);
    free(fe->mx);
    free(fe->cp);
    free(fe->ci);
    free(fe->cx);
    free(fe);
}

/* ---- window motion ------------------------------------------------------- */

static void shift_vector(rw_track_fe *fe, double *restrict x, long m)
{
    double *restrict y = fe->tmp;
    long nshift_nodes = m * fe->P * fe->ne;
    for (int r = 0; r < 2; r++)
        for (long g = 0; g < fe->nnode; g++) {
            long go = g + nshift_nodes;
            for (int k = 0; k < NDOF_NODE; k++)
                y[rail_dof(fe, r, g, k)] = (go >= 0 && go < fe->nnode) ? x[rail_dof(fe, r, go, k)] : 0.0;
        }
    for (long p = 0; p < fe->nper; p++) {
        long po = p + m;
        for (int s = 0; s < fe->S; s++)
            y[struct_dof(fe, p, s)] = (po >= 0 && po < fe->nper) ? x[struct_dof(fe, po, s)] : 0.0;
    }
    memcpy(x, y, fe->n * sizeof(double));
}

int rw_track_fe_shift(rw_track_fe *fe, long nperiods)
{
    if (nperiods == 0)
        return 0;
    shift_vector(fe, fe->u->x, nperiods);
    shift_vector(fe, fe->v->x, nperiods);
    shift_vector(fe, fe->acc->x, nperiods);
    fe->x0 += (double)nperiods * fe->period;
    fe->nshift++;
    return 0;
}

int rw_track_fe_place(rw_track_fe *fe, size_t n, const rw_track_load *loads)
{
    if (n == 0)
        return 0;
    double xmin = loads[0].x, xmax = loads[0].x;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(loads[i].x))
            return RW_ERROR(RW_ENUMERIC, "track: contact %zu position is not finite", i);
        if (loads[i].x < xmin) xmin = loads[i].x;
        if (loads[i].x > xmax) xmax = loads[i].x;
    }
    double Lw = (double)fe->ncell * fe->a;
    if (xmin >= fe->x0 + fe->margin && xmax <= fe->x0 + Lw - fe->margin)
        return 0;
    double target = 0.5 * (xmin + xmax) - 0.5 * Lw;
    long m = lround((target - fe->x0) / fe->period);
    RW_CHECK(rw_track_fe_shift(fe, m));
    if (xmin < fe->x0 + fe->margin - 1e-9 || xmax > fe->x0 + Lw - fe->margin + 1e-9)
        return RW_ERROR(RW_EINPUT,
                        "track: contacts span %.3f m, more than the window (%.3f m) less 2 x margin (%.3f m)",
                        xmax - xmin, Lw, fe->margin);
    return 0;
}

/* ---- shape functions ----------------------------------------------------- */

typedef struct {
    size_t dz[4], dy[4], dp[2];
    double N[4], dN[4], T[2];
} shape;

static int locate(const rw_track_fe *fe, double x, int rail, shape *sh)
{
    if (rail < 0 || rail > 1)
        return RW_ERROR(RW_EINPUT, "track: rail index %d (0 left, 1 right)", rail);
    double xi = (x - fe->x0) / fe->le;
    long nel = fe->nnode - 1;
    if (!(xi >= -1e-9 && xi <= (double)nel + 1e-9))
        return RW_ERROR(RW_EINPUT, "track: position %.3f m outside the window [%.3f, %.3f] m", x, fe->x0,
                        fe->x0 + (double)nel * fe->le);
    long e = (long)floor(xi);
    if (e < 0) e = 0;
    if (e > nel - 1) e = nel - 1;
    double s = xi - (double)e, L = fe->le;
    sh->N[0] = 1 - 3 * s * s + 2 * s * s * s;
    sh->N[1] = L * (s - 2 * s * s + s * s * s);
    sh->N[2] = 3 * s * s - 2 * s * s * s;
    sh->N[3] = L * (-s * s + s * s * s);
    sh->dN[0] = (-6 * s + 6 * s * s) / L;
    sh->dN[1] = 1 - 4 * s + 3 * s * s;
    sh->dN[2] = (6 * s - 6 * s * s) / L;
    sh->dN[3] = -2 * s + 3 * s * s;
    sh->T[0] = 1 - s;
    sh->T[1] = s;
    sh->dz[0] = rail_dof(fe, rail, e, D_UZ);
    sh->dz[1] = rail_dof(fe, rail, e, D_SZ);
    sh->dz[2] = rail_dof(fe, rail, e + 1, D_UZ);
    sh->dz[3] = rail_dof(fe, rail, e + 1, D_SZ);
    sh->dy[0] = rail_dof(fe, rail, e, D_UY);
    sh->dy[1] = rail_dof(fe, rail, e, D_SY);
    sh->dy[2] = rail_dof(fe, rail, e + 1, D_UY);
    sh->dy[3] = rail_dof(fe, rail, e + 1, D_SY);
    sh->dp[0] = rail_dof(fe, rail, e, D_PHI);
    sh->dp[1] = rail_dof(fe, rail, e + 1, D_PHI);
    return 0;
}

/* Consistent nodal loads of point forces (Hermite / linear shape functions). */
static int build_load(rw_track_fe *fe, size_t n, const rw_track_load *loads)
{
    double *restrict f = fe->f->x;
    memset(f, 0, fe->n * sizeof(double));
    for (size_t i = 0; i < n; i++) {
        shape sh;
        if (!isfinite(loads[i].fy) || !isfinite(loads[i].fz) || !isfinite(loads[i].mx))
            return RW_ERROR(RW_ENUMERIC, "track: contact %zu force is not finite", i);
        RW_CHECK(locate(fe, loads[i].x, loads[i].rail, &sh));
        for (int k = 0; k < 4; k++) {
            f[sh.dz[k]] += sh.N[k] * loads[i].fz;
            f[sh.dy[k]] += sh.N[k] * loads[i].fy;
        }
        f[sh.dp[0]] += sh.T[0] * loads[i].mx;
        f[sh.dp[1]] += sh.T[1] * loads[i].mx;
    }
    return 0;
}

static int predict(rw_track_fe *fe, double dt, size_t n, const rw_track_load *loads);

/* Rail states from displacements u and velocities v; when u_old is given the velocity
 * is the average-acceleration one of the step u_old -> u: 2 (u - u_old)/dt - v. */
static int sample_impl(const rw_track_fe *fe, const double *u, const double *v, const double *u_old, double c,
                       rw_track_rail_state *out, size_t n, const double *x, const int *rail)
{
#define VEL(d) (u_old ? c * (u[d] - u_old[d]) - v[d] : v[d])
    for (size_t i = 0; i < n; i++) {
        shape sh;
        RW_CHECK(locate(fe, x[i], rail[i], &sh));
        rw_track_rail_state s = {0};
        for (int k = 0; k < 4; k++) {
            s.uz += sh.N[k] * u[sh.dz[k]];
            s.vz += sh.N[k] * VEL(sh.dz[k]);
            s.uy += sh.N[k] * u[sh.dy[k]];
            s.vy += sh.N[k] * VEL(sh.dy[k]);
            s.duz_dx += sh.dN[k] * u[sh.dz[k]];
            s.duy_dx += sh.dN[k] * u[sh.dy[k]];
        }
        s.phi = sh.T[0] * u[sh.dp[0]] + sh.T[1] * u[sh.dp[1]];
        s.vphi = sh.T[0] * VEL(sh.dp[0]) + sh.T[1] * VEL(sh.dp[1]);
        out[i] = s;
    }
#undef VEL
    return 0;
}

int rw_track_fe_sample(const rw_track_fe *fe, rw_track_rail_state *out, size_t n, const double *x,
                       const int *rail)
{
    return sample_impl(fe, fe->u->x, fe->v->x, NULL, 0.0, out, n, x, rail);
}

int rw_track_fe_trial(rw_track_fe *fe, rw_track_rail_state *out, double dt, size_t n, const rw_track_load *loads,
                      const double *x, const int *rail)
{
    RW_CHECK(predict(fe, dt, n, loads));
    return sample_impl(fe, fe->X->x, fe->v->x, fe->u->x, 2.0 / dt, out, n, x, rail);
}

/* ---- factorisation and solves ------------------------------------------- */

static int factorize(rw_track_fe *fe, double cK, double cC, double cM, double tag)
{
    const double *k = fe->K->x, *c = fe->C->x, *m = fe->M->x;
    double *restrict e = fe->Keff->x;
    size_t nz = (size_t)((int *)fe->K->p)[fe->n];
    for (size_t q = 0; q < nz; q++)
        e[q] = cK * k[q] + cC * c[q] + cM * m[q];
    double t0 = now_seconds();
    if (!cholmod_factorize(fe->Keff, fe->L, &fe->cm) || fe->cm.status != CHOLMOD_OK) {
        fe->fact_dt = 0.0;
        return RW_ERROR(RW_ENUMERIC, "track: factorisation failed (CHOLMOD status %d): matrix not positive definite",
                        fe->cm.status);
    }
    fe->factor_seconds = now_seconds() - t0;
    fe->fact_dt = tag;
    fe->nfactor++;
    return 0;
}

static int solve(rw_track_fe *fe, cholmod_dense *b)
{
    if (!cholmod_solve2(CHOLMOD_A, fe->L, b, NULL, &fe->X, NULL, &fe->Y, &fe->E, &fe->cm))
        return RW_ERROR(RW_ENUMERIC, "track: solve failed (CHOLMOD status %d)", fe->cm.status);
    return 0;
}

int rw_track_fe_static(rw_track_fe *fe, size_t n, const rw_track_load *loads)
{
    RW_CHECK(rw_track_fe_place(fe, n, loads));
    RW_CHECK(build_load(fe, n, loads));
    if (fe->fact_dt != -1.0)
        RW_CHECK(factorize(fe, 1.0, 0.0, 0.0, -1.0));
    RW_CHECK(solve(fe, fe->f));
    memcpy(fe->u->x, fe->X->x, fe->n * sizeof(double));
    memset(fe->v->x, 0, fe->n * sizeof(double));
    memset(fe->acc->x, 0, fe->n * sizeof(double));
    return 0;
}

/* Newmark, average acceleration (beta = 1/4, gamma = 1/2): unconditionally stable,
 * no numerical dissipation, second order. */
/* u_{n+1} for these loads into fe->X, without touching the state (the window may move). */
static int predict(rw_track_fe *fe, double dt, size_t n, const rw_track_load *loads)
{
    if (!(dt > 0) || !isfinite(dt))
        return RW_ERROR(RW_EINPUT, "track: time step %g s must be positive", dt);
    const double beta = 0.25, gamma = 0.5;
    const double a0 = 1.0 / (beta * dt * dt), a1 = gamma / (beta * dt), a2 = 1.0 / (beta * dt);
    const double a3 = 1.0 / (2.0 * beta) - 1.0, a4 = gamma / beta - 1.0, a5 = 0.5 * dt * (gamma / beta - 2.0);
    RW_CHECK(rw_track_fe_place(fe, n, loads));
    RW_CHECK(build_load(fe, n, loads));
    if (fe->fact_dt != dt)
        RW_CHECK(factorize(fe, 1.0, a1, a0, dt));
    double t0 = now_seconds();
    double *restrict u = fe->u->x, *restrict v = fe->v->x, *restrict ac = fe->acc->x;
    double *restrict w1 = fe->w1->x, *restrict w2 = fe->w2->x;
    for (size_t i = 0; i < fe->n; i++) {
        w1[i] = a0 * u[i] + a2 * v[i] + a3 * ac[i];
        w2[i] = a1 * u[i] + a4 * v[i] + a5 * ac[i];
    }
    /* f += M w1 + C w2 (row gathers, zeros dropped) */
    {
        double *restrict y = fe->f->x;
        const int *restrict mp = fe->mp, *restrict mi = fe->mi, *restrict cp = fe->cp, *restrict ci = fe->ci;
        const double *restrict mx = fe->mx, *restrict cx = fe->cx;
        for (size_t i = 0; i < fe->n; i++) {
            double s = 0.0;
            for (int q = mp[i]; q < mp[i + 1]; q++)
                s += mx[q] * w1[mi[q]];
            for (int q = cp[i]; q < cp[i + 1]; q++)
                s += cx[q] * w2[ci[q]];
            y[i] += s;
        }
    }
    RW_CHECK(solve(fe, fe->f));
    fe->solve_seconds = now_seconds() - t0;
    return 0;
}

int rw_track_fe_step(rw_track_fe *fe, double dt, size_t n, const rw_track_load *loads)
{
    const double beta = 0.25, gamma = 0.5;
    const double a0 = 1.0 / (beta * dt * dt), a2 = 1.0 / (beta * dt), a3 = 1.0 / (2.0 * beta) - 1.0;
    RW_CHECK(predict(fe, dt, n, loads));
    double *restrict u = fe->u->x, *restrict v = fe->v->x, *restrict ac = fe->acc->x;
    const double *restrict un = fe->X->x;
    int bad = 0;
    for (size_t i = 0; i < fe->n; i++) {
        double anew = a0 * (un[i] - u[i]) - a2 * v[i] - a3 * ac[i];
        v[i] += dt * ((1.0 - gamma) * ac[i] + gamma * anew);
        ac[i] = anew;
        u[i] = un[i];
        bad |= !isfinite(un[i]);
    }
    if (bad)
        return RW_ERROR(RW_ENUMERIC, "track: non-finite displacement at t = %g s", fe->t);
    fe->t += dt;
    return 0;
}

void rw_track_fe_reset(rw_track_fe *fe)
{
    memset(fe->u->x, 0, fe->n * sizeof(double));
    memset(fe->v->x, 0, fe->n * sizeof(double));
    memset(fe->acc->x, 0, fe->n * sizeof(double));
    fe->t = 0.0;
}

static double quad(const rw_track_fe *fe, cholmod_sparse *A, cholmod_dense *x)
{
    cholmod_common *cm = (cholmod_common *)&fe->cm; /* CHOLMOD takes a non-const common */
    double one[2] = {1.0, 0.0}, zero[2] = {0.0, 0.0};
    if (!cholmod_sdmult(A, 0, one, zero, x, fe->w1, cm))
        return NAN;
    const double *a = x->x, *b = fe->w1->x;
    double s = 0.0;
    for (size_t i = 0; i < fe->n; i++)
        s += a[i] * b[i];
    return s;
}

double rw_track_fe_energy(const rw_track_fe *fe)
{
    return 0.5 * quad(fe, fe->M, fe->v) + 0.5 * quad(fe, fe->K, fe->u);
}

void rw_track_fe_info(const rw_track_fe *fe, rw_track_info *out)
{
    memset(out, 0, sizeof *out);
    out->model = fe->model;
    out->ndof = fe->n;
    out->nnz_K = (size_t)((int *)fe->K->p)[fe->n];
    if (fe->L && fe->L->is_super)
        out->nnz_L = fe->L->xsize;
    else if (fe->L && fe->L->p)
        out->nnz_L = (size_t)((int *)fe->L->p)[fe->n];
    out->window_start = fe->x0;
    out->window_length = (double)fe->ncell * fe->a;
    out->period = fe->period;
    out->nshift = fe->nshift;
    out->nfactor = fe->nfactor;
    out->t = fe->t;
    out->factor_seconds = fe->factor_seconds;
}

double rw_track_fe_window_start(const rw_track_fe *fe) { return fe->x0; }
double rw_track_fe_spacing(const rw_track_fe *fe) { return fe->a; }
double rw_track_fe_last_solve_seconds(const rw_track_fe *fe) { return fe->solve_seconds; }

/* ---- frequency response -------------------------------------------------- */

int rw_track_fe_receptance(rw_track_fe *fe, double *out_re, double *out_im, double x, int rail,
                           int dir, const double *freq_hz, size_t nf)
{
    int rc = 0;
    cholmod_sparse *Kf = NULL, *Cf = NULL, *Mf = NULL;
    void *sym = NULL, *num = NULL;
    double *Ax = NULL, *Az = NULL, *br = NULL, *bi = NULL, *xr = NULL, *xi = NULL;
    shape sh;
    double wt[4];
    size_t dofs[4];
    int nd;
    if (dir < 0 || dir > 2)
        return RW_ERROR(RW_EINPUT, "track: receptance direction %d (0 lateral, 1 vertical, 2 roll)", dir);
    RW_CHECK(locate(fe, x, rail, &sh));
    if (dir == 2) {
        nd = 2;
        for (int k = 0; k < 2; k++) {
            dofs[k] = sh.dp[k];
            wt[k] = sh.T[k];
        }
    } else {
        nd = 4;
        for (int k = 0; k < 4; k++) {
            dofs[k] = dir == 1 ? sh.dz[k] : sh.dy[k];
            wt[k] = sh.N[k];
        }
    }
    Kf = cholmod_copy(fe->K, 0, 1, &fe->cm);
    Cf = cholmod_copy(fe->C, 0, 1, &fe->cm);
    Mf = cholmod_copy(fe->M, 0, 1, &fe->cm);
    if (!Kf || !Cf || !Mf) {
        rc = RW_ERROR(RW_ENOMEM, "track: receptance: out of memory");
        goto cleanup;
    }
    size_t nz = (size_t)((int *)Kf->p)[fe->n];
    if ((size_t)((int *)Mf->p)[fe->n] != nz || (size_t)((int *)Cf->p)[fe->n] != nz) {
        rc = RW_ERROR(RW_EINTERNAL, "track: receptance: patterns differ");
        goto cleanup;
    }
    Ax = malloc(nz * sizeof *Ax);
    Az = malloc(nz * sizeof *Az);
    br = calloc(fe->n, sizeof *br);
    bi = calloc(fe->n, sizeof *bi);
    xr = malloc(fe->n * sizeof *xr);
    xi = malloc(fe->n * sizeof *xi);
    if (!Ax || !Az || !br || !bi || !xr || !xi) {
        rc = RW_ERROR(RW_ENOMEM, "track: receptance: out of memory");
        goto cleanup;
    }
    for (int k = 0; k < nd; k++)
        br[dofs[k]] += wt[k];
    const int *Ap = Kf->p, *Ai = Kf->i;
    const double *kx = Kf->x, *cx = Cf->x, *mx = Mf->x;
    int n = (int)fe->n;
    for (size_t q = 0; q < nz; q++) {
        Ax[q] = kx[q];
        Az[q] = 0.0;
    }
    if (umfpack_zi_symbolic(n, n, Ap, Ai, Ax, Az, &sym, NULL, NULL) != UMFPACK_OK) {
        rc = RW_ERROR(RW_ENUMERIC, "track: receptance: UMFPACK symbolic analysis failed");
        goto cleanup;
    }
    for (size_t f = 0; f < nf; f++) {
        double w = 2.0 * M_PI * freq_hz[f];
        for (size_t q = 0; q < nz; q++) {
            Ax[q] = kx[q] - w * w * mx[q];
            Az[q] = w * cx[q];
        }
        int st = umfpack_zi_numeric(Ap, Ai, Ax, Az, sym, &num, NULL, NULL);
        if (st != UMFPACK_OK && st != UMFPACK_WARNING_singular_matrix) {
            rc = RW_ERROR(RW_ENUMERIC, "track: receptance: UMFPACK numeric failed (%d) at %g Hz", st, freq_hz[f]);
            goto cleanup;
        }
        st = umfpack_zi_solve(UMFPACK_A, Ap, Ai, Ax, Az, xr, xi, br, bi, num, NULL, NULL);
        umfpack_zi_free_numeric(&num);
        if (st != UMFPACK_OK) {
            rc = RW_ERROR(RW_ENUMERIC, "track: receptance: UMFPACK solve failed (%d) at %g Hz", st, freq_hz[f]);
            goto cleanup;
        }
        double re = 0.0, im = 0.0;
        for (int k = 0; k < nd; k++) {
            re += wt[k] * xr[dofs[k]];
            im += wt[k] * xi[dofs[k]];
        }
        out_re[f] = re;
        out_im[f] = im;
    }
cleanup:
    if (num)
        umfpack_zi_free_numeric(&num);
    if (sym)
        umfpack_zi_free_symbolic(&sym);
    cholmod_free_sparse(&Kf, &fe->cm);
    cholmod_free_sparse(&Cf, &fe->cm);
    cholmod_free_sparse(&Mf, &fe->cm);
    free(Ax);
    free(Az);
    free(br);
    free(bi);
    free(xr);
    free(xi);
    return rc;
}
