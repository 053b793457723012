/* Benchmark of the standard figure set on synthetic data of realistic size
 * (25 profiles x 500 points, 3-D surface 200 x 25, 20 000 contact points,
 * a 41 x 41 FASTSIM grid).  Writes the PNGs to build/plot-demo/ (or argv[1])
 * so they can be looked at, and prints the render time of each figure. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "bench_clock.h"
#include "railwear/canvas.h"
#include "railwear/error.h"
#include "railwear/figures.h"

#define NPROF 25
#define NPT 500
#define MMAX_KM 120000.0

/* Smooth maximum: blends a tread line and a flange (mm). */
static double smax(double a, double b, double k) { return fmax(a, b) + log1p(exp(-k * fabs(a - b))) / k; }

static double wheel_z(double y) { return smax(-0.025 * y, 28.0 - 0.19 * (y + 45.0) * (y + 45.0), 1.5); }
static double wheel_wear(double y, double f)
{
    return f * (0.9 * exp(-pow((y - 5.0) / 14.0, 2)) + 1.1 * exp(-pow((y + 32.0) / 4.0, 2)));
}
static double rail_z(double y) { return -30.0 * pow(fabs(y) / 36.0, 6) - y * y / 600.0; }
static double rail_wear(double y, double f)
{
    return f * (0.6 * exp(-pow((y - 2.0) / 12.0, 2)) + 1.4 * exp(-pow((y + 27.0) / 4.0, 2)));
}

/* Deterministic pseudo-random numbers (LCG), standard normal by Box-Muller. */
static unsigned long long rng = 12345;
static double urand(void)
{
    rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
    return ((rng >> 11) + 0.5) / 9007199254740992.0;
}
static double nrand(void) { return sqrt(-2.0 * log(urand())) * cos(2.0 * M_PI * urand()); }

typedef struct curves {
    int n[NPROF];
    double x[NPROF][NPT], y[NPROF][NPT];
    const double *xp[NPROF], *yp[NPROF];
    double km[NPROF];
} curves;

static void fill(curves *c, double y0, double y1, double (*shape)(double), double (*wear)(double, double),
                 int what)
{
    for (int k = 0; k < NPROF; k++) {
        double f = (double)k / (NPROF - 1);
        c->n[k] = NPT;
        c->km[k] = MMAX_KM * f;
        for (int i = 0; i < NPT; i++) {
            double y = y0 + (y1 - y0) * i / (NPT - 1);
            c->x[k][i] = y;
            if (what == 0)
                c->y[k][i] = shape(y) - wear(y, f);
            else if (what == 1)
                c->y[k][i] = wear(y, f);
            else
                c->y[k][i] = 0.45 * pow(f, 1.5) * exp(-pow((y + 18.0) / 6.0, 2));
        }
        c->xp[k] = c->x[k];
        c->yp[k] = c->y[k];
    }
}

static rw_fig_curve_set as_set(const curves *c)
{
    return (rw_fig_curve_set){NPROF, c->n, c->xp, c->yp, c->km, NULL};
}

typedef struct job {
    const char *name;
    int rc;
    double ms;
} job;

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "build/plot-demo";
    if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "cannot create %s\n", dir);
        return 1;
    }
    int reps = argc > 2 ? atoi(argv[2]) : 3;
    if (reps < 1)
        reps = 1;
    static curves wp, rp, wd, cd;
    fill(&wp, -65, 65, wheel_z, wheel_wear, 0);
    fill(&rp, -36, 36, rail_z, rail_wear, 0);
    fill(&wd, -65, 65, wheel_z, wheel_wear, 1);
    fill(&cd, -36, 36, rail_z, rail_wear, 2);

    rw_fig_profiles_data wpd = {as_set(&wp), 0, 0, 1, NULL, 0, 0};
    rw_fig_profiles_data rpd = {as_set(&rp), 0, 0, 0, NULL, 0, 0};
    rw_fig_depth_data wdd = {as_set(&wd), "wheel", NAN, NULL, 0, 0};
    rw_fig_depth_data cdd = {as_set(&cd), "rail", 0.3, NULL, 0, 0};

    /* reference dimensions */
    enum { NS = 26, NM = 8 };
    static double skm[NS], mkm[NM], sv[6][NS], mv[6][NM], me[6][NM];
    const char *names[6] = {"Sh flange height", "Sd flange thickness", "qR flange slope",
                            "rail head loss", "rail side wear", "equivalent conicity"};
    const char *units[6] = {"mm", "mm", "mm", "mm", "mm", "\xe2\x80\x93"};
    double v0[6] = {28.0, 32.0, 10.5, 0.0, 0.0, 0.12}, v1[6] = {30.2, 27.2, 7.9, 1.1, 2.3, 0.31};
    for (int i = 0; i < NS; i++)
        skm[i] = MMAX_KM * i / (NS - 1);
    for (int i = 0; i < NM; i++)
        mkm[i] = MMAX_KM * (i + 0.3) / NM;
    rw_fig_refdim q[6];
    for (int k = 0; k < 6; k++) {
        for (int i = 0; i < NS; i++)
            sv[k][i] = v0[k] + (v1[k] - v0[k]) * pow(skm[i] / MMAX_KM, 0.8);
        for (int i = 0; i < NM; i++) {
            double tr = v0[k] + (v1[k] - v0[k]) * pow(mkm[i] / MMAX_KM, 0.8);
            me[k][i] = 0.03 * fabs(v1[k] - v0[k]) + 0.02 * fabs(v0[k]) * 0.1;
            mv[k][i] = tr + 1.5 * me[k][i] * nrand();
        }
        q[k] = (rw_fig_refdim){names[k], units[k], NS, skm, sv[k], NM, mkm, mv[k], me[k], NAN, NAN};
    }
    q[0].limit_hi = 32.0;
    q[1].limit_lo = 26.0;
    q[2].limit_lo = 6.5;
    q[5].meas_err = NULL;
    rw_fig_refdims_data rdd = {6, q, NULL, 0, 0};

    /* contact points: tread and flange-root clusters */
    enum { NC = 20000 };
    static double ct[NC], cf[NC / 4], wt[NC], py[NPT], pz[NPT];
    for (int i = 0; i < NC; i++) {
        ct[i] = 4.0 + 7.0 * nrand();
        wt[i] = 1.0 + urand();
    }
    for (int i = 0; i < NC / 4; i++)
        cf[i] = -33.0 + 1.6 * nrand();
    for (int i = 0; i < NPT; i++) {
        py[i] = wp.x[0][i];
        pz[i] = wp.y[0][i];
    }
    rw_fig_contact_set sets[2] = {{"tread contact", NC, ct, wt}, {"flange contact", NC / 4, cf, NULL}};
    rw_fig_contact_dist_data cdist = {2, sets, 1.0, 0, 0, NULL, NPT, py, pz, 1, NULL, 0, 0};

    /* 3-D wear surface 200 x 25 */
    enum { SL = 200, SM = 25 };
    static double sy[SL], sm[SM], sd[SM * SL];
    for (int i = 0; i < SL; i++)
        sy[i] = -65.0 + 130.0 * i / (SL - 1);
    for (int j = 0; j < SM; j++) {
        sm[j] = MMAX_KM * j / (SM - 1);
        for (int i = 0; i < SL; i++)
            sd[j * SL + i] = wheel_wear(sy[i], (double)j / (SM - 1));
    }
    rw_fig_wear_surface_data wsd = {SL, SM, sy, sm, sd, "wheel", 0, 0, NULL, 0, 0};

    /* contact patch: Hertz pressure, strip-wise traction with slip at the trailing edge */
    enum { GX = 41, GY = 41 };
    static double gx[GX], gy[GY], gp[GX * GY], gq[GX * GY];
    static signed char gs[GX * GY];
    double a = 6.2e-3, b = 4.1e-3, p0 = 1150e6, mu = 0.35, C = 0.9 * mu * p0 / a;
    for (int i = 0; i < GX; i++)
        gx[i] = -a + 2 * a * (i + 0.5) / GX;
    for (int j = 0; j < GY; j++)
        gy[j] = -b + 2 * b * (j + 0.5) / GY;
    for (int j = 0; j < GY; j++)
        for (int i = 0; i < GX; i++) {
            double r = pow(gx[i] / a, 2) + pow(gy[j] / b, 2);
            size_t k = (size_t)j * GX + i;
            if (r >= 1) {
                gp[k] = gq[k] = 0;
                gs[k] = 0;
                continue;
            }
            double ay = a * sqrt(1 - pow(gy[j] / b, 2));
            gp[k] = p0 * sqrt(1 - r);
            double lin = C * (ay - gx[i]) * sqrt(1 - pow(gy[j] / b, 2));
            double bound = mu * gp[k];
            gs[k] = lin < bound ? 1 : 2;
            gq[k] = fmin(lin, bound);
        }
    rw_fig_contact_maps_data cmd = {GX, GY, gx, gy, gp, gq, gs, a, b, mu,
                                    "N = 62 kN, \xce\xbe = 0.12 %, \xce\xbc = 0.35", NULL, 0, 0};

    job jobs[8] = {{"wheel_profiles", 0, 0}, {"rail_profiles", 0, 0},  {"wear_depth", 0, 0},
                   {"crack_depth", 0, 0},    {"refdims", 0, 0},        {"contact_distribution", 0, 0},
                   {"wear_surface", 0, 0},   {"contact_maps", 0, 0}};
    double total = 0;
    char path[512];
    for (int j = 0; j < 8; j++) {
        snprintf(path, sizeof path, "%s/%s.png", dir, jobs[j].name);
        double best = INFINITY;
        for (int r = 0; r < reps; r++) {
            double t0 = now();
            int rc = 0;
            switch (j) {
            case 0: rc = rw_figure_wheel_profiles(path, &wpd); break;
            case 1: rc = rw_figure_rail_profiles(path, &rpd); break;
            case 2: rc = rw_figure_wear_depth(path, &wdd); break;
            case 3: rc = rw_figure_crack_depth(path, &cdd); break;
            case 4: rc = rw_figure_refdims(path, &rdd); break;
            case 5: rc = rw_figure_contact_distribution(path, &cdist); break;
            case 6: rc = rw_figure_wear_surface(path, &wsd); break;
            default: rc = rw_figure_contact_maps(path, &cmd); break;
            }
            double dt = now() - t0;
            if (rc < 0) {
                fprintf(stderr, "%s: %s\n", jobs[j].name, rw_error_message());
                return 1;
            }
            best = fmin(best, dt);
        }
        jobs[j].ms = 1e3 * best;
        total += jobs[j].ms;
    }
    printf("bench_plot: standard figure set, 1600 x 1000 px, best of %d runs\n", reps);
    for (int j = 0; j < 8; j++)
        printf("  %-22s %8.1f ms   %s/%s.png\n", jobs[j].name, jobs[j].ms, dir, jobs[j].name);
    printf("  %-22s %8.1f ms\n", "total", total);
    rw_canvas_release_context();
    return 0;
}
