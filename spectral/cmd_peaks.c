/* cmd_peaks.c — snowride-spectral peaks: dominant PSD peaks of each input
 * and the frequency bands common to several spectra (seed §2.5.3, Tables
 * 2.6-2.7). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cjson/cJSON.h>
#include "cmd.h"
#include "snowride/json.h"
#include "snowride/peaks.h"

static const sr_program prog = {
    "snowride-spectral peaks",
    "dominant PSD peaks (prominence in dB) and the bands common to several spectra",
    "Usage:\n"
    "  snowride-spectral peaks PSD.csv... [--column psd] [--prominence DB] [--fmin F] [--fmax F]\n"
    "        [--max K] [--gap G] [--min-lists M] [-o PEAKS.json]\n"
    "\n"
    "      --column NAME     spectrum column (default psd)\n"
    "      --prominence DB   minimum topographic prominence of 10*log10(PSD), dB (default 3)\n"
    "      --fmin F, --fmax F  search range, unit of the file (default 0 .. 20; the seed's\n"
    "                        peaks lie below 20 Hz, §2.5.3)\n"
    "      --max K           keep the K most prominent peaks per spectrum (default 8; 0 all)\n"
    "      --gap G           peaks of different spectra closer than G join one band\n"
    "                        (default 0.2, unit of the file)\n"
    "      --min-lists M     a band is common when M spectra have a peak in it (default 2)\n"
    "  -o, --output FILE     JSON with every peak and band; a table always goes to stdout\n"};

/* The common bands: JSON array, and the table unless quiet. */
static void add_bands(cJSON *root, const sr_band *bands, size_t nb, bool quiet, long minl, size_t m,
                      double gap)
{
    if (!quiet)
        printf("common bands (>= %ld of %zu spectra, gap %g):\n", minl, m, gap);
    cJSON *ba = cJSON_AddArrayToObject(root, "common_bands");
    for (size_t b = 0; b < nb; b++) {
        if (!quiet)
            printf("  %.3g~%.3g  (%zu spectra, %zu peaks)\n", bands[b].lo, bands[b].hi,
                   bands[b].nlists, bands[b].npeaks);
        cJSON *bo = cJSON_CreateObject();
        sr_json_add_number(bo, "lo", bands[b].lo);
        sr_json_add_number(bo, "hi", bands[b].hi);
        cJSON_AddNumberToObject(bo, "spectra", (double)bands[b].nlists);
        cJSON_AddNumberToObject(bo, "peaks", (double)bands[b].npeaks);
        cJSON_AddItemToArray(ba, bo);
    }
}

typedef struct {
    sr_cli cli;
    sr_peak_opts po;
    const char *column;
    double gap;               /* Hz: peaks closer than this form one band */
    long maxp, minl;
    char **files;             /* the PSD files, argv's operands */
    size_t nfiles;
} peaks_options;

static int peaks_apply(sr_cli *cli, int c, const char *arg, void *opts)
{
    peaks_options *o = opts;
    switch (c) {
    case OPT_COLUMN: o->column = arg; return SR_CLI_TAKEN;
    case OPT_PROMINENCE: return sr_cli_take_double(cli, "--prominence", arg, &o->po.prominence_db);
    case OPT_FMIN: return sr_cli_take_double(cli, "--fmin", arg, &o->po.fmin);
    case OPT_FMAX: return sr_cli_take_double(cli, "--fmax", arg, &o->po.fmax);
    case OPT_GAP: return sr_cli_take_double(cli, "--gap", arg, &o->gap);
    case OPT_MAX: return sr_cli_take_long(cli, "--max", arg, &o->maxp);
    case OPT_MIN_LISTS: return sr_cli_take_long(cli, "--min-lists", arg, &o->minl);
    default: return SR_CLI_UNKNOWN;
    }
}

/* argv -> options, checked. Returns SR_CLI_GO_ON, else the exit code. */
static int peaks_parse(int argc, char **argv, peaks_options *o)
{
    static const struct option opts[] = {
        SR_CLI_COMMON_LONGOPTS,
        SR_OPT("column", OPT_COLUMN), SR_OPT("prominence", OPT_PROMINENCE),
        SR_OPT("fmin", OPT_FMIN), SR_OPT("fmax", OPT_FMAX), SR_OPT("max", OPT_MAX),
        SR_OPT("gap", OPT_GAP), SR_OPT("min-lists", OPT_MIN_LISTS), SR_OPTS_END};
    *o = (peaks_options){.column = "psd", .gap = 0.2, .maxp = 8, .minl = 2};
    sr_peak_opts_default(&o->po);
    o->po.fmax = 20.0;
    sr_cli_init(&o->cli, &prog, argc, argv);
    int r = sr_cli_parse_options(&o->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts, peaks_apply, o,
                                 -1);
    if (r != SR_CLI_GO_ON)
        return r;
    if (o->maxp < 0 || o->minl < 1 || !(o->po.prominence_db >= 0.0) || !(o->gap >= 0.0)) {
        sr_error err;
        sr_error_set(&err, SR_E_RANGE, NULL, -1, -1,
                     "need --max >= 0, --min-lists >= 1, --prominence >= 0, --gap >= 0");
        return sp_fail(&err);
    }
    o->po.max_peaks = (size_t)o->maxp;
    o->files = argv + optind;
    o->nfiles = (size_t)(argc - optind);
    if (o->nfiles < 1)
        return sr_cli_usage_error(&o->cli, "no PSD file given");
    return SR_CLI_GO_ON;
}

int sr_spectral_cmd_peaks(int argc, char **argv)
{
    peaks_options o;
    int code = peaks_parse(argc, argv, &o);
    if (code != SR_CLI_GO_ON)
        return code;
    code = 0;
    const sr_cli cli = o.cli;
    const sr_peak_opts po = o.po;
    const char *column = o.column;
    const double gap = o.gap;
    const long minl = o.minl;
    const size_t m = o.nfiles;
    sr_error err;
    sr_error_clear(&err);
    sr_peak **lists = calloc(m, sizeof *lists);
    size_t *counts = calloc(m, sizeof *counts);
    for (size_t j = 0; j < m && !code; j++) {
        const char *path = o.files[j];
        sr_spectrum s;
        if (sr_spectrum_read(path, &s, &err) != SR_OK) {
            code = sp_fail(&err);
            break;
        }
        const double *col = sr_spectrum_column(&s, column);
        if (!col) {
            sr_error_set(&err, SR_E_NOTFOUND, path, -1, -1, "no column '%s'", column);
            code = sp_fail(&err);
        } else if (sr_psd_peaks(s.col[0], col, s.n, &po, &lists[j], &counts[j], &err) != SR_OK) {
            snprintf(err.file, sizeof err.file, "%.500s", path);
            code = sp_fail(&err);
        }
        sr_spectrum_free(&s);
    }
    sr_band *bands = NULL;
    size_t nb = 0;
    if (!code && sr_common_bands((const sr_peak *const *)lists, counts, m, gap, (size_t)minl, &bands,
                                 &nb, &err) != SR_OK)
        code = sp_fail(&err);
    if (!code) {
        cJSON *root = cJSON_CreateObject();
        cJSON_AddStringToObject(root, "program", "snowride-spectral peaks " SR_VERSION);
        sr_json_add_number(root, "prominence_db", po.prominence_db);
        sr_json_add_number(root, "gap", gap);
        cJSON *sp = cJSON_AddArrayToObject(root, "spectra");
        for (size_t j = 0; j < m; j++) {
            if (!cli.quiet)
                printf("%s: %zu peaks\n%10s %10s %14s %9s\n", o.files[j], counts[j],
                       "freq", "interp", "psd", "prom_dB");
            cJSON *so = cJSON_CreateObject();
            cJSON_AddStringToObject(so, "source", o.files[j]);
            cJSON *pa = cJSON_AddArrayToObject(so, "peaks");
            for (size_t i = 0; i < counts[j]; i++) {
                const sr_peak *p = &lists[j][i];
                if (!cli.quiet)
                    printf("%10.4f %10.4f %14.6g %9.2f\n", p->freq, p->freq_interp, p->psd, p->prominence);
                cJSON *po_ = cJSON_CreateObject();
                sr_json_add_number(po_, "freq", p->freq);
                sr_json_add_number(po_, "freq_interp", p->freq_interp);
                sr_json_add_number(po_, "psd", p->psd);
                sr_json_add_number(po_, "prominence_db", p->prominence);
                cJSON_AddItemToArray(pa, po_);
            }
            cJSON_AddItemToArray(sp, so);
        }
        add_bands(root, bands, nb, cli.quiet, minl, m, gap);
        if (cli.output && sr_json_write_file(cli.output, root, cli.force, &err) != SR_OK)
            code = sp_fail(&err);
        cJSON_Delete(root);
    }
    for (size_t j = 0; j < m; j++)
        free(lists[j]);
    free(lists);
    free(counts);
    free(bands);
    return code;
}
