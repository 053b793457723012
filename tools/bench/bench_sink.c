/* The damage sink per contact state (FASTSIM 20 x 20, wear law of wheel and rail,
 * RCF strip stresses and crack growth, deposit on the profile grids) on one core,
 * for the R8T wheel on the UIC60 900A rail of the Florence case, and the wear-law
 * cell loop alone: one evaluation for the pair (rw_wearlaw_rates_pair) against one
 * per body (two rw_wearlaw_rates calls).  Each case runs for at least 0.3 s
 * (argument 1 changes it) in chunks of about 10 ms timed with the thread's CPU
 * clock; the table gives the median and the best chunk.  The ratio of the two
 * cell loops does not depend on the machine. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_clock.h"
#include "railwear/error.h"
#include "railwear/fastsim.h"
#include "railwear/material.h"
#include "railwear/wearacc.h"
#include "railwear/wearlaw.h"

typedef struct sink_case {
    const char *name;
    double N, a, b, xi, eta, phi, s_wheel; /* N, m, m, -, -, 1/m, m */
} sink_case;

typedef int (*bench_fn)(void *ctx, long k);

/* Median and best time per call (s) of fn over chunks of ~10 ms for min_time s. */
static int time_calls(bench_fn fn, void *ctx, double min_time, double *median, double *best)
{
    long chunk = 1;
    for (;;) {
        double t0 = cpu_now();
        for (long k = 0; k < chunk; k++)
            if (fn(ctx, k) < 0)
                return -1;
        if (cpu_now() - t0 > 0.01 || chunk > (1L << 24))
            break;
        chunk *= 2;
    }
    double per[2048], spent = 0.0;
    int n = 0;
    while ((spent < min_time || n < 5) && n < 2048) {
        double t0 = cpu_now();
        for (long k = 0; k < chunk; k++)
            if (fn(ctx, k) < 0)
                return -1;
        double t = cpu_now() - t0;
        spent += t;
        per[n++] = t / (double)chunk;
    }
    qsort(per, (size_t)n, sizeof per[0], cmp_double);
    *median = per[n / 2];
    *best = per[0];
    return 0;
}

typedef struct push_ctx {
    rw_wearacc *acc;
    rw_contact_state st;
} push_ctx;

static int push_one(void *ctx, long k)
{
    push_ctx *p = ctx;
    p->st.wheel = (int)(k & 7);
    p->st.side = (int)(k & 1);
    p->st.xi *= 1.0 + 1e-12 * (double)((k & 3) - 1.5); /* no two pushes alike */
    return rw_wearacc_push(p->acc, &p->st);
}

typedef struct law_ctx {
    const rw_wearlaw_eval *ew, *er;
    const rw_fastsim_ws *ws;
    double *out_w, *out_r;
    int pair;
} law_ctx;

static int law_cells(void *ctx, long k)
{
    law_ctx *c = ctx;
    const rw_fastsim_ws *ws = c->ws;
    double V = 10.0 + 1e-9 * (double)(k & 7);
    if (c->pair) {
        rw_wearlaw_rates_pair(c->ew, c->er, ws->ncell, ws->pn, ws->px, ws->py, ws->sx, ws->sy, V, c->out_w,
                              c->out_r);
    } else {
        rw_wearlaw_rates(c->ew, ws->ncell, ws->pn, ws->px, ws->py, ws->sx, ws->sy, V, c->out_w);
        rw_wearlaw_rates(c->er, ws->ncell, ws->pn, ws->px, ws->py, ws->sx, ws->sy, V, c->out_r);
    }
    return 0;
}

int main(int argc, char **argv)
{
    double min_time = argc > 1 ? atof(argv[1]) : 0.3;
    rw_material wm, rm;
    if (rw_material_load("data/materials/R8T.yaml", &wm) < 0 ||
        rw_material_load("data/materials/UIC60_900A.yaml", &rm) < 0) {
        fprintf(stderr, "bench_sink: %s (run from the repository root)\n", rw_error_message());
        return 1;
    }
    /* a tread contact in partial slip, a flange contact with large spin, full sliding */
    const sink_case cases[] = {
        {"tread", 40e3, 5.0e-3, 4.0e-3, 1.0e-3, 1.5e-3, 0.5, 0.060},
        {"flange", 25e3, 3.0e-3, 2.0e-3, 2.0e-3, 1.0e-2, 15.0, 0.020},
        {"full-slip", 40e3, 5.0e-3, 4.0e-3, 2.0e-2, 1.0e-2, 1.0, 0.060},
    };
    rw_wearacc_options o;
    rw_wearacc_options_default(&o);
    o.nwheels = 8;
    o.wheel_s0 = 0.0;
    o.wheel_s1 = 0.12;
    o.rail_s0 = 0.0;
    o.rail_s1 = 0.20;
    printf("Damage sink per contact state, one core, FASTSIM %d x %d, R8T on UIC60 900A, RCF on\n", o.nx, o.ny);
    printf("%-10s %13s %13s %17s %15s\n", "case", "us/state med", "us/state best", "law pair ns/cell",
           "law x2 ns/cell");
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        rw_wearacc *acc = NULL;
        if (rw_wearacc_new(&acc, &o, &wm, &rm) < 0 || rw_wearacc_begin_case(acc, 1.0, 7400.0) < 0) {
            fprintf(stderr, "bench_sink: %s\n", rw_error_message());
            return 1;
        }
        push_ctx pc;
        memset(&pc, 0, sizeof pc);
        pc.acc = acc;
        pc.st.V = 10.0;
        pc.st.ds = 0.01;
        pc.st.rolling_radius = 0.33;
        pc.st.N = cases[c].N;
        pc.st.a = cases[c].a;
        pc.st.b = cases[c].b;
        pc.st.mu = 0.35;
        pc.st.xi = cases[c].xi;
        pc.st.eta = cases[c].eta;
        pc.st.phi = cases[c].phi;
        pc.st.s_wheel = cases[c].s_wheel;
        pc.st.s_rail = 0.05;
        double med, best;
        if (time_calls(push_one, &pc, min_time, &med, &best) < 0) {
            fprintf(stderr, "bench_sink: %s\n", rw_error_message());
            return 1;
        }
        /* the cell loop alone, on a FASTSIM solution of the same state */
        rw_fastsim_ws *ws = rw_fastsim_ws_new(o.nx, o.ny);
        double *out = malloc(2 * ws->ncell * sizeof *out);
        rw_fastsim_input in = RW_FASTSIM_INPUT_INIT;
        in.a = cases[c].a;
        in.b = cases[c].b;
        in.G = 80e9;
        in.nu = 0.28;
        in.N = cases[c].N;
        in.mu = 0.35;
        in.xi = cases[c].xi;
        in.eta = cases[c].eta;
        in.phi = cases[c].phi;
        in.V = 10.0;
        rw_fastsim_result r;
        rw_wearlaw_eval ew, er;
        if (!out || rw_fastsim_solve(ws, &in, &r) < 0 ||
            rw_wearlaw_eval_init(&ew, &wm.wear, wm.density, 1.0, 20.0) < 0 ||
            rw_wearlaw_eval_init(&er, &rm.wear, rm.density, 1.0, 20.0) < 0) {
            fprintf(stderr, "bench_sink: %s\n", rw_error_message());
            return 1;
        }
        law_ctx lc = {&ew, &er, ws, out, out + ws->ncell, 1};
        double lp_med, lp_best, l2_med, l2_best;
        if (time_calls(law_cells, &lc, min_time / 3, &lp_med, &lp_best) < 0)
            return 1;
        lc.pair = 0;
        if (time_calls(law_cells, &lc, min_time / 3, &l2_med, &l2_best) < 0)
            return 1;
        printf("%-10s %13.2f %13.2f %17.2f %15.2f   (slip fraction %.2f)\n", cases[c].name, 1e6 * med, 1e6 * best,
               1e9 * lp_best / (double)ws->ncell, 1e9 * l2_best / (double)ws->ncell, r.slip_fraction);
        free(out);
        rw_fastsim_ws_free(ws);
        rw_wearacc_free(acc);
    }
    rw_material_free(&wm);
    rw_material_free(&rm);
    return 0;
}
