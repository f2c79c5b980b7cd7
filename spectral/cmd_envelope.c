/* cmd_envelope.c — snowride-spectral envelope: lower, mean and upper PSD of
 * several spectra (seed §2.5.1, Fig. 2.8). Spectra on one grid (same bins)
 * are combined bin by bin; otherwise all are interpolated (log-log) onto a
 * common log-spaced grid over the frequency range they share. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "snowride/plot.h"
#include "snowride/psdfit.h"

/* Two grids are "the same" when every bin agrees to this relative
 * tolerance (the %.12g of the CSV). */
#define SAME_GRID_TOL 1e-9

static const sr_program prog = {
    "snowride-spectral envelope",
    "lower / mean / upper envelope of several PSDs (Fig. 2.8 of the seed)",
    "Usage:\n"
    "  snowride-spectral envelope PSD.csv PSD.csv... [--column psd] [-o ENVELOPE.csv] [--svg FILE]\n"
    "\n"
    "      --column NAME     spectrum column of each input (default psd)\n"
    "  -o, --output FILE     Spectra CSV freq,psd,lower,mean,upper (psd = mean) (default stdout)\n"
    "      --svg FILE        also draw the three curves and the inputs (log-log) as SVG\n"
    "Inputs with identical bins are combined bin by bin; otherwise they are interpolated\n"
    "log-log onto a common grid of log-spaced points over their shared range (as many\n"
    "points as the longest input).\n"};

static bool same_grid(const sr_spectrum *a, const sr_spectrum *b)
{
    if (a->n != b->n)
        return false;
    for (size_t i = 0; i < a->n; i++)
        if (fabs(a->col[0][i] - b->col[0][i]) > SAME_GRID_TOL * fmax(fabs(a->col[0][i]), 1e-300))
            return false;
    return true;
}

typedef struct envelope_options {
    sr_cli cli;
    const char *column, *svg;
    char **files;
    size_t m;
} envelope_options;

static int envelope_apply(sr_cli *cli, int c, const char *arg, void *opts)
{
    (void)cli;
    envelope_options *o = opts;
    switch (c) {
    case OPT_COLUMN: o->column = arg; return SR_CLI_TAKEN;
    case OPT_SVG: o->svg = arg; return SR_CLI_TAKEN;
    default: return SR_CLI_UNKNOWN;
    }
}

/* argv -> options. Returns -1 (SR_CLI_GO_ON) to go on, else the exit code. */
static int envelope_parse(int argc, char **argv, envelope_options *o)
{
    static const struct option opts[] = {
        SR_CLI_COMMON_LONGOPTS,
        SR_OPT("column", OPT_COLUMN), SR_OPT("svg", OPT_SVG), SR_OPTS_END};
    memset(o, 0, sizeof *o);
    sr_cli_init(&o->cli, &prog, argc, argv);
    o->column = "psd";
    int r = sr_cli_parse_options(&o->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts, envelope_apply,
                                 o, -1);
    if (r != SR_CLI_GO_ON)
        return r;
    o->files = argv + optind;
    o->m = (size_t)(argc - optind);
    if (o->m < 2)
        return sr_cli_usage_error(&o->cli, "need at least two PSD files (got %zu)", o->m);
    return SR_CLI_GO_ON;
}

/* Header lines of the envelope: the inputs' units and names, the grid. */
static void envelope_meta(sr_spectrum *out, const sr_spectrum *in, const envelope_options *o,
                          bool regrid)
{
    sr_spectrum_set_meta(out, "snowride-spectral", "envelope %s", SR_VERSION);
    for (size_t k = 0; k < in[0].nmeta; k++)
        if (!strcmp(in[0].meta_key[k], "domain") || !strcmp(in[0].meta_key[k], "unit_freq") ||
            !strcmp(in[0].meta_key[k], "unit_psd") || !strcmp(in[0].meta_key[k], "quantity"))
            sr_spectrum_set_meta(out, in[0].meta_key[k], "%s", in[0].meta_value[k]);
    sr_spectrum_set_meta(out, "inputs", "%zu", o->m);
    for (size_t j = 0; j < o->m; j++) {
        char key[32];
        snprintf(key, sizeof key, "input_%zu", j + 1);
        sr_spectrum_set_meta(out, key, "%s", o->files[j]);
    }
    sr_spectrum_set_meta(out, "grid", "%s", regrid ? "log-spaced, log-log interpolation"
                                                    : "common bins of the inputs");
    sr_spectrum_set_meta(out, "columns", "lower = min, mean = arithmetic mean, upper = max "
                                         "per bin; psd = mean");
}

static sr_status envelope_svg(const envelope_options *o, const sr_spectrum *out, sr_error *err)
{
    const char *uf = sr_spectrum_get_meta(out, "unit_freq"), *up = sr_spectrum_get_meta(out, "unit_psd");
    char xl[64], yl[96];
    snprintf(xl, sizeof xl, "frequency (%s)", uf ? uf : "?");
    snprintf(yl, sizeof yl, "PSD (%s)", up ? up : "?");
    sr_plot *pl = sr_plot_new("PSD envelope", xl, yl, SR_PLOT_LOGX | SR_PLOT_LOGY);
    size_t n = out->n, s0 = out->col[0][0] > 0.0 ? 0 : 1;
    sr_plot_line(pl, out->col[0] + s0, out->col[2] + s0, n - s0, "lower", SR_PLOT_DASHED);
    sr_plot_line(pl, out->col[0] + s0, out->col[3] + s0, n - s0, "mean", SR_PLOT_SOLID);
    sr_plot_line(pl, out->col[0] + s0, out->col[4] + s0, n - s0, "upper", SR_PLOT_DASHED);
    sr_status st = sr_plot_write_svg(pl, o->svg, o->cli.force, err);
    sr_plot_free(pl);
    return st;
}

static int envelope_run(const envelope_options *o)
{
    size_t m = o->m;
    const char *column = o->column;
    sr_error err;
    sr_error_clear(&err);
    sr_spectrum *in = calloc(m, sizeof *in);
    double **cols = calloc(m, sizeof *cols);
    int code = 0;
    sr_spectrum out;
    memset(&out, 0, sizeof out);
    if (!in || !cols) {
        free(in);
        free(cols);
        sr_error_set(&err, SR_E_NOMEM, NULL, -1, -1, "inputs");
        return sp_fail(&err);
    }
    bool regrid = false;
    for (size_t j = 0; j < m && !code; j++) {
        const char *path = o->files[j];
        if (sr_spectrum_read(path, &in[j], &err) != SR_OK) {
            code = sp_fail(&err);
            break;
        }
        if (!sr_spectrum_column(&in[j], column)) {
            sr_error_set(&err, SR_E_NOTFOUND, path, -1, -1, "no column '%s'", column);
            code = sp_fail(&err);
            break;
        }
        const char *u0 = sr_spectrum_get_meta(&in[0], "unit_psd"), *u = sr_spectrum_get_meta(&in[j], "unit_psd");
        if (u0 && u && strcmp(u0, u) != 0) {
            sr_error_set(&err, SR_E_MISMATCH, path, -1, -1, "PSD unit '%s' differs from '%s' of %s",
                         u, u0, o->files[0]);
            code = sp_fail(&err);
            break;
        }
        if (j && !same_grid(&in[0], &in[j]))
            regrid = true;
    }
    size_t n = 0;
    double *grid = NULL;
    if (!code) {
        if (!regrid) {
            n = in[0].n;
            grid = malloc(n * sizeof *grid);
            memcpy(grid, in[0].col[0], n * sizeof *grid);
            for (size_t j = 0; j < m; j++)
                cols[j] = sr_spectrum_column(&in[j], column);
        } else {
            double lo = 0.0, hi = INFINITY;
            for (size_t j = 0; j < m; j++) {
                double fmin_pos = in[j].col[0][0] > 0.0 ? in[j].col[0][0] : in[j].col[0][1];
                lo = fmax(lo, fmin_pos);
                hi = fmin(hi, in[j].col[0][in[j].n - 1]);
                n = in[j].n > n ? in[j].n : n;
            }
            if (!(hi > lo)) {
                sr_error_set(&err, SR_E_MISMATCH, o->files[0], -1, -1,
                             "the spectra share no frequency range (common %g..%g)", lo, hi);
                code = sp_fail(&err);
            } else {
                grid = malloc(n * sizeof *grid);
                for (size_t i = 0; i < n; i++)
                    grid[i] = lo * pow(hi / lo, (double)i / (double)(n - 1));
                grid[n - 1] = hi;
                for (size_t j = 0; j < m && !code; j++) {
                    cols[j] = malloc(n * sizeof(double));
                    if (sr_psd_regrid(in[j].col[0], sr_spectrum_column(&in[j], column), in[j].n,
                                      grid, n, cols[j], &err) != SR_OK)
                        code = sp_fail(&err);
                }
            }
        }
    }
    if (!code && sr_spectrum_init(&out, n, "freq,psd,lower,mean,upper", &err) != SR_OK)
        code = sp_fail(&err);
    if (!code) {
        memcpy(out.col[0], grid, n * sizeof *grid);
        sr_envelope((const double *const *)cols, m, n, out.col[2], out.col[3], out.col[4], &err);
        memcpy(out.col[1], out.col[3], n * sizeof(double));
        envelope_meta(&out, in, o, regrid);
        sr_status st = sr_spectrum_write(o->cli.output ? o->cli.output : "-", &out, o->cli.force, &err);
        if (st == SR_OK && o->svg)
            st = envelope_svg(o, &out, &err);
        if (st != SR_OK)
            code = sp_fail(&err);
    }
    for (size_t j = 0; j < m; j++) {
        if (regrid)
            free(cols[j]);
        sr_spectrum_free(&in[j]);
    }
    sr_spectrum_free(&out);
    free(grid);
    free(cols);
    free(in);
    return code;
}

int sr_spectral_cmd_envelope(int argc, char **argv)
{
    envelope_options o;
    int code = envelope_parse(argc, argv, &o);
    return code < 0 ? envelope_run(&o) : code;
}
