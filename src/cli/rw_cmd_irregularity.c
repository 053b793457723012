/* railwear irregularity — check a measured track-irregularity record, print what the
 * model will use, and draw it beside its PSD against the German spectra.
 *
 *   railwear irregularity FILE [--band d1|d2|d1_d2|raw] [--plot PNG] [--base MM]
 *                              [--tolerance F] [--half-gauge M]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/cliopt.h"
#include "railwear/commands.h"
#include "railwear/error.h"
#include "railwear/figures.h"
#include "railwear/irregularity.h"
#include "railwear/irrmeas.h"

#define CMD "irregularity"

static const char *const band_names[] = {"d1", "d2", "d1_d2", "raw"};

enum { O_BAND = 1, O_PLOT, O_BASE, O_TOLERANCE, O_HALF_GAUGE };

static const rw_cli_option options[] = {
    {"band", 0, 1, O_BAND, "B", "EN 13848-1 band: d1 3-25 m (default), d2 25-70 m, d1_d2, raw"},
    {"plot", 0, 1, O_PLOT, "PNG", "the record beside its Welch PSD and the German low/high spectra"},
    {"base", 0, 1, O_BASE, "MM", "base of the recorded cross level (default 1500)"},
    {"tolerance", 0, 1, O_TOLERANCE, "F", "allowed relative deviation of a chainage step (default 0.05)"},
    {"half-gauge", 0, 1, O_HALF_GAUGE, "M", "half the model's rail spacing b (default 0.75)"},
};

static const rw_cli_help help = RW_CLI_HELP_OF(
    "usage: railwear irregularity FILE [--band d1|d2|d1_d2|raw] [--plot PNG] [--base MM]\n"
    "                             [--tolerance F] [--half-gauge M]\n"
    "\n"
    "  Read a measured track-irregularity CSV as a case's `irregularity.measured` does\n"
    "  (columns and conventions: docs/fielddata.md), check its sampling, band-pass it,\n"
    "  and print the grid and the rms of each channel in the band.\n"
    "\n",
    options, NULL);

typedef struct irr_opts {
    const char *file, *plot;
    rw_irrmeas_opts o;
    double b;
} irr_opts;

/* The arguments into io: 0, 1 after the help, or the error. */
static int parse(int argc, char **argv, irr_opts *io)
{
    int nfiles = 0;
    rw_cli_parser p;
    rw_cli_begin(&p, &help, argc, argv);
    for (int id; (id = rw_cli_next_strict(&p)) != RW_CLI_END;) {
        double v = 0;
        switch (id) {
        case RW_CLI_HELP: return 1;
        case O_PLOT: io->plot = p.value; break;
        case O_BAND: {
            int k = 0;
            while (k < 4 && strcmp(p.value, band_names[k]))
                k++;
            if (k == 4)
                return RW_ERROR(RW_EUSAGE, "--band: '%s' is not one of d1, d2, d1_d2, raw", p.value);
            io->o.band = k;
            break;
        }
        case O_BASE:
        case O_TOLERANCE:
        case O_HALF_GAUGE:
            RW_CHECK(rw_cli_parse_double(p.option->name, p.value, &v));
            if (id == O_BASE) io->o.base = 1e-3 * v;
            else if (id == O_TOLERANCE) io->o.tolerance = v;
            else io->b = v;
            break;
        case RW_CLI_ARG:
            if (nfiles++ == 0)
                io->file = p.value;
            break;
        default: return RW_ERROR(RW_EUSAGE, "unknown or incomplete option '%s'", p.text);
        }
    }
    if (nfiles != 1)
        return RW_ERROR(RW_EUSAGE, "give one FILE (%d arguments left)", nfiles);
    if (!(io->b > 0.1 && io->b < 2))
        return RW_ERROR(RW_EUSAGE, "--half-gauge: %g m is outside 0.1 .. 2", io->b);
    io->o.rail_spacing = 2 * io->b;
    return 0;
}

/* Welch segment: about 256 m, at most a quarter of the record, a power of two >= 8. */
static size_t segment(size_t n, double dx)
{
    size_t s = 8;
    while (2 * s <= n / 4 && 2 * s * dx <= 256.0)
        s *= 2;
    return s;
}

static const struct {
    int ch;
    const char *name, *unit;
    int vertical;
    int german;   /* channel of rw_irregularity_german_psd */
} CHANNELS[] = {
    {RW_IRRMEAS_LEVEL, "level", "mm", 1, 0},
    {RW_IRRMEAS_ALIGNMENT, "alignment", "mm", 0, 1},
    {RW_IRRMEAS_CROSS_ANGLE, "cross-level angle", "mrad", 1, 2},
    {RW_IRRMEAS_GAUGE, "gauge", "mm", 0, 3},
};

static int run(const irr_opts *io)
{
    int rc = 0;
    rw_irrmeas *m = NULL;
    double *buf = NULL, *x = NULL;
    rw_fig_irr_channel fc[RW_FIG_IRR_MAX];
    memset(fc, 0, sizeof fc);
    RW_TRY(rw_irrmeas_load(&m, io->file, &io->o));
    rw_irrmeas_info in;
    rw_irrmeas_get_info(m, &in);
    printf("%s: %zu rows, grid of %zu points from chainage %.3f m, step %.4g m, %.1f m long\n", io->file, in.rows,
           in.n, in.x0, in.dx, in.length);
    if (io->o.band == RW_IRRMEAS_RAW)
        printf("band: raw (no filter)\n");
    else
        printf("band: %s, %g .. %g m\n", band_names[io->o.band], in.lambda_min, in.lambda_max);
    size_t nseg = segment(in.n, in.dx), nk = nseg / 2 - 1;
    int nch = 0;
    buf = malloc((in.n + 5 * RW_FIG_IRR_MAX * nk + 1) * sizeof *buf);
    x = malloc(in.n * sizeof *x);
    if (!buf || !x) {
        rc = RW_ERROR(RW_ENOMEM, "out of memory");
        goto cleanup;
    }
    double *omega = buf + in.n; /* then per channel: value, psd, low, high */
    for (size_t i = 0; i < in.n; i++)
        x[i] = in.x0 + (double)i * in.dx;
    for (int k = 0; k < 4; k++) {
        if (!(CHANNELS[k].vertical ? in.has_vertical : in.has_lateral))
            continue;
        double *v = malloc(in.n * sizeof *v);
        double *ps = omega + nk * (size_t)(1 + 3 * nch), *lo = ps + nk, *hi = lo + nk;
        if (!v) {
            rc = RW_ERROR(RW_ENOMEM, "out of memory");
            goto cleanup;
        }
        fc[nch].value = v;
        RW_TRY(rw_irrmeas_channel(m, CHANNELS[k].ch, 0, v));
        double s2 = 0;
        for (size_t i = 0; i < in.n; i++) {
            v[i] *= 1e3; /* m -> mm, rad -> mrad */
            s2 += v[i] * v[i];
        }
        printf("  %-18s rms %.3f %s\n", CHANNELS[k].name, sqrt(s2 / (double)in.n), CHANNELS[k].unit);
        if (io->plot && nseg <= in.n) {
            RW_TRY(rw_irrmeas_welch(v, in.n, in.dx, nseg, omega, ps));
            for (size_t j = 0; j < nk; j++) {
                lo[j] = 1e6 * rw_irregularity_german_psd(RW_IRR_GERMAN_LOW, CHANNELS[k].german, omega[j], io->b);
                hi[j] = 1e6 * rw_irregularity_german_psd(RW_IRR_GERMAN_HIGH, CHANNELS[k].german, omega[j], io->b);
            }
        }
        fc[nch].name = CHANNELS[k].name;
        fc[nch].unit = CHANNELS[k].unit;
        fc[nch].psd = ps;
        fc[nch].german_low = lo;
        fc[nch].german_high = hi;
        nch++;
    }
    if (io->plot) {
        if (nseg > in.n) {
            rc = RW_ERROR(RW_EINPUT, "%s: %zu grid points are too few for a PSD", io->file, in.n);
            goto cleanup;
        }
        rw_fig_irregularity_data fd = {.n = (int)in.n, .chainage_m = x, .n_psd = (int)nk, .omega = omega,
                                       .n_channels = nch, .ch = fc, .lambda_min = in.lambda_min,
                                       .lambda_max = in.lambda_max};
        RW_TRY(rw_figure_irregularity(io->plot, &fd));
        printf("wrote %s (Welch: %zu-point segments of %.0f m)\n", io->plot, nseg, (double)nseg * in.dx);
    }
cleanup:
    for (int k = 0; k < RW_FIG_IRR_MAX; k++)
        free((void *)fc[k].value);
    free(buf);
    free(x);
    rw_irrmeas_free(m);
    return rc;
}

int rw_cmd_irregularity(int argc, char **argv)
{
    irr_opts io = {.o = RW_IRRMEAS_OPTS_INIT, .b = 0.75};
    rw_error_init_gsl();
    int rc = parse(argc, argv, &io);
    if (rc > 0)
        return 0;
    if (rc < 0) {
        fprintf(stderr, "railwear " CMD ": error: %s\n", rw_error_message());
        rw_cli_print_help(stderr, &help);
        return rw_error_exit_status(rc);
    }
    rc = run(&io);
    return rc < 0 ? rw_cli_fail(CMD, rc) : 0;
}
