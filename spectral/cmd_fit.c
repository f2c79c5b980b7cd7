/* cmd_fit.c — snowride-spectral fit: eq. 2.1 fitted to PSDs (seed §2.5.1,
 * Tables 2.4-2.5) by its likelihood (Whittle, default, with 95 % intervals),
 * by the seed's weighted SAE (Nelder-Mead) or log-space least squares, alone
 * or jointly (shared s1, s2); ISO 8608 class of spatial PSDs. Shape of a GMT
 * module: options struct, parse, check, run (issue 12). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "cmd_fit.h"
#include "snowride/log.h"

#define SAME_GRID_TOL 1e-9

static const sr_program prog = {
    "snowride-spectral fit",
    "fit the piecewise power law of eq. 2.1 to roughness PSDs",
    "Usage:\n"
    "  snowride-spectral fit PSD.csv... [--column NAMES] [--method whittle|sae|logls] [--joint]\n"
    "        [--omega1 W] [--bands lo:hi:w,...] [-o FIT.json] [--csv FIT.csv] [--svg FILE]\n"
    "\n"
    "  S(W) = c0*W^-s1 (W < omega1), C1*W^-s2 (W >= omega1), C1 = c0*omega1^(s2-s1);\n"
    "  W in cycle/m, S in m^2/(cycle/m).\n"
    "      --column NAMES    comma-separated columns to fit in every file (default: lower,mean,upper\n"
    "                        when a file has all three (an envelope), else psd)\n"
    "      --method M        whittle (default: the likelihood of the PSD bins, unbiased on\n"
    "                        90-190 m segments, with 95 % intervals), sae (the seed's weighted\n"
    "                        sum of absolute errors, Nelder-Mead) or logls (least squares of\n"
    "                        log10 S, solved exactly)\n"
    "      --joint           fit all curves together with shared s1, s2 and one c0 each (as\n"
    "                        Table 2.5, weighted SAE); the curves must share their bins\n"
    "      --omega1 W        transition frequency, cycle/m (default 0.25, the seed's)\n"
    "      --bands SPEC      bands lo:hi:weight (lo < W <= hi), comma separated (default\n"
    "                        Table 2.4: 0:0.25:1,0.25:2:316.227766,2:10:1e7); bins outside\n"
    "                        every band are not used; whittle uses the bands, not the weights\n"
    "  -o, --output FILE     fit JSON (parameters, 95 % intervals, ISO 8608, reference\n"
    "                        terrains); a summary table goes to stdout unless -q\n"
    "      --csv FILE        one row per curve: parameters and their 95 % intervals\n"
    "      --svg FILE        data, fits, Table 2.5 and the reference terrains (log-log)\n"
    "ISO 8608 (spatial PSDs only): Gd(n0) at n0 = 0.1 cycle/m from the least-squares fit of\n"
    "the w = 2 line to the PSD bins in 0.011..2.83 cycle/m (linear averaging); classes A..H\n"
    "(A < 32e-6 m^3, x4 per class, lower limit inclusive).\n"};

static int fit_apply(sr_cli *cli, int c, const char *arg, void *opts)
{
    fit_options *o = opts;
    sr_error err;
    switch (c) {
    case OPT_COLUMN: o->columns = arg; return SR_CLI_TAKEN;
    case OPT_METHOD: o->method_name = arg; return SR_CLI_TAKEN;
    case OPT_JOINT: o->joint = true; return SR_CLI_TAKEN;
    case OPT_SVG: o->svg = arg; return SR_CLI_TAKEN;
    case OPT_CSV: o->csv = arg; return SR_CLI_TAKEN;
    case OPT_OMEGA1: return sr_cli_take_double(cli, "--omega1", arg, &o->fo.omega1);
    case OPT_BANDS:
        return sr_fit_bands_parse(arg, &o->fo, &err) == SR_OK ? SR_CLI_TAKEN : sp_fail(&err);
    default: return SR_CLI_UNKNOWN;
    }
}

/* argv -> options. Returns -1 (SR_CLI_GO_ON) to go on, else the exit code. */
static int fit_parse(int argc, char **argv, fit_options *o)
{
    static const struct option opts[] = {
        SR_CLI_COMMON_LONGOPTS,
        SR_OPT("column", OPT_COLUMN), SR_OPT("method", OPT_METHOD), SR_FLAG("joint", OPT_JOINT),
        SR_OPT("omega1", OPT_OMEGA1), SR_OPT("bands", OPT_BANDS), SR_OPT("svg", OPT_SVG),
        SR_OPT("csv", OPT_CSV), SR_OPTS_END};
    memset(o, 0, sizeof *o);
    sr_cli_init(&o->cli, &prog, argc, argv);
    o->method_name = "whittle";
    sr_fit_opts_default(&o->fo);
    int r = sr_cli_parse_options(&o->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts, fit_apply, o, -1);
    if (r != SR_CLI_GO_ON)
        return r;
    o->files = argv + optind;
    o->nfiles = (size_t)(argc - optind);
    if (o->nfiles < 1)
        return sr_cli_usage_error(&o->cli, "no PSD file given");
    return SR_CLI_GO_ON;
}

/* Values consistent. Returns -1 to go on, else the exit code. */
static int fit_check(fit_options *o)
{
    sr_error err;
    sr_error_clear(&err);
    if (strcmp(o->method_name, "whittle") == 0)
        o->method = FIT_WHITTLE;
    else if (strcmp(o->method_name, "sae") == 0)
        o->method = FIT_SAE;
    else if (strcmp(o->method_name, "logls") == 0)
        o->method = FIT_LOGLS;
    else {
        sr_error_set(&err, SR_E_INVALID, NULL, -1, -1,
                     "unknown method '%s' (expected whittle, sae, logls)", o->method_name);
        return sp_fail_input(&err);
    }
    if (o->joint && o->method == FIT_LOGLS)
        return sr_cli_usage_error(&o->cli, "--joint uses the weighted-SAE simplex (drop --method logls)");
    if (o->joint)
        o->method = FIT_SAE; /* the joint fit of Table 2.5 is the seed's weighted SAE */
    if (!(o->fo.omega1 > 0.0)) {
        sr_error_set(&err, SR_E_RANGE, NULL, -1, -1, "--omega1 %g must be > 0", o->fo.omega1);
        return sp_fail(&err);
    }
    return -1;
}

/* The curves of file j (its columns) appended to cv. */
static sr_status add_curves(const fit_options *o, const char *path, const sr_spectrum *s,
                            fit_curve *cv, size_t *ncv, sr_error *err)
{
    const char *dom = sr_spectrum_get_meta(s, "domain");
    bool space = !dom || strcmp(dom, "space") == 0;
    if (!space)
        sr_log_warn("%s: domain '%s': eq. 2.1 is a spatial roughness law (frequencies taken as "
                    "cycle/m; no ISO 8608 class)", path, dom);
    char list[256];
    if (o->columns)
        snprintf(list, sizeof list, "%s", o->columns);
    else if (sr_spectrum_column(s, "lower") && sr_spectrum_column(s, "mean") &&
             sr_spectrum_column(s, "upper"))
        snprintf(list, sizeof list, "lower,mean,upper");
    else
        snprintf(list, sizeof list, "psd");
    for (char *tok = strtok(list, ","); tok; tok = strtok(NULL, ",")) {
        const double *col = sr_spectrum_column(s, tok);
        if (!col)
            return sr_error_set(err, SR_E_NOTFOUND, path, -1, -1, "no column '%s'", tok);
        if (*ncv == FIT_MAX_CURVES)
            return sr_error_set(err, SR_E_RANGE, path, -1, -1, "more than %d curves", FIT_MAX_CURVES);
        fit_curve *c = &cv[(*ncv)++];
        memset(c, 0, sizeof *c);
        /* strtok's token lives in list: keep the column name from s. */
        for (size_t k = 0; k < s->ncols; k++)
            if (s->col[k] == col)
                c->column = s->name[k];
        c->file = path;
        c->freq = s->col[0];
        c->psd = col;
        c->n = s->n;
        c->space = space;
    }
    return SR_OK;
}

static sr_status fit_joint_curves(const fit_options *o, fit_curve *cv, size_t ncv, sr_error *err)
{
    for (size_t k = 1; k < ncv; k++) {
        bool same = cv[k].n == cv[0].n;
        for (size_t i = 0; same && i < cv[0].n; i++)
            same = fabs(cv[k].freq[i] - cv[0].freq[i]) <= SAME_GRID_TOL * fabs(cv[0].freq[i]);
        if (!same)
            return sr_error_set(err, SR_E_MISMATCH, cv[k].file, -1, -1,
                                "--joint needs one frequency grid; bins differ from %s (make an "
                                "envelope first)", cv[0].file);
    }
    const double *ps[FIT_MAX_CURVES];
    sr_fit_result res[FIT_MAX_CURVES];
    for (size_t k = 0; k < ncv; k++)
        ps[k] = cv[k].psd;
    sr_status st = sr_fit_joint(cv[0].freq, ps, ncv, cv[0].n, &o->fo, res, err);
    for (size_t k = 0; st == SR_OK && k < ncv; k++)
        cv[k].res = res[k];
    return st;
}

/* Fit every curve; the ISO 8608 class of the data of each spatial PSD. */
static sr_status fit_curves(const fit_options *o, fit_curve *cv, size_t ncv, sr_error *err)
{
    sr_status st = SR_OK;
    if (o->joint)
        st = fit_joint_curves(o, cv, ncv, err);
    for (size_t k = 0; !o->joint && k < ncv && st == SR_OK; k++) {
        fit_curve *c = &cv[k];
        st = o->method == FIT_WHITTLE ? sr_fit_whittle(c->freq, c->psd, c->n, &o->fo, &c->res, err)
             : o->method == FIT_SAE   ? sr_fit_sae(c->freq, c->psd, c->n, &o->fo, &c->res, err)
                                      : sr_fit_logls(c->freq, c->psd, c->n, &o->fo, &c->res, err);
        if (st != SR_OK && !err->file[0])
            snprintf(err->file, sizeof err->file, "%.500s", c->file);
    }
    for (size_t k = 0; k < ncv && st == SR_OK; k++) {
        fit_curve *c = &cv[k];
        if (!c->space) {
            snprintf(c->iso_why, sizeof c->iso_why, "time-domain PSD: ISO 8608 classifies "
                     "spatial displacement PSDs only");
            continue;
        }
        sr_error ie;
        sr_error_clear(&ie);
        c->iso_ok = sr_iso8608_fit(c->freq, c->psd, c->n, &c->iso, &ie) == SR_OK;
        if (!c->iso_ok)
            snprintf(c->iso_why, sizeof c->iso_why, "%.150s", ie.what);
    }
    return st;
}

static int fit_run(fit_options *o)
{
    sr_error err;
    sr_error_clear(&err);
    sr_spectrum *in = calloc(o->nfiles, sizeof *in);
    fit_curve *cv = calloc(FIT_MAX_CURVES, sizeof *cv);
    size_t ncv = 0, nread = 0;
    sr_status st = in && cv ? SR_OK : sr_error_set(&err, SR_E_NOMEM, NULL, -1, -1, "fit curves");
    for (size_t j = 0; j < o->nfiles && st == SR_OK; j++) {
        st = sr_spectrum_read(o->files[j], &in[j], &err);
        if (st == SR_OK) {
            nread++;
            st = add_curves(o, o->files[j], &in[j], cv, &ncv, &err);
        }
    }
    if (st == SR_OK)
        st = fit_curves(o, cv, ncv, &err);
    if (st == SR_OK) {
        if (!o->cli.quiet)
            fit_print_table(o, cv, ncv);
        if (o->cli.output)
            st = fit_write_json(o, cv, ncv, &err);
        if (st == SR_OK && o->csv)
            st = fit_write_csv(o, cv, ncv, &err);
        if (st == SR_OK && o->svg)
            st = fit_write_svg(o, cv, ncv, &err);
    }
    int code = st == SR_OK ? 0 : sp_fail(&err);
    for (size_t j = 0; j < nread; j++)
        sr_spectrum_free(&in[j]);
    free(in);
    free(cv);
    return code;
}

int sr_spectral_cmd_fit(int argc, char **argv)
{
    fit_options o;
    int code = fit_parse(argc, argv, &o);
    if (code < 0)
        code = fit_check(&o);
    return code < 0 ? fit_run(&o) : code;
}
