/* cmd_iri.c — snowride-spectral iri: the International Roughness Index
 * (ASTM E1926, iri.h) of a profile, whole, per segment and per interval
 * (100 m by default), the quarter car running on across the boundaries as
 * ProVAL does. Options struct, parse, check, run (issue 12). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "snowride/fsutil.h"
#include "snowride/iri.h"

#define IRI_MAX_SEGMENTS 256

static const sr_program prog = {
    "snowride-spectral iri",
    "International Roughness Index (ASTM E1926 golden car, 80 km/h) of a profile",
    "Usage:\n"
    "  snowride-spectral iri --profile FILE [--dx D] [--erd-channel K] [--interval L]\n"
    "        [--segments A:B,B:C,...] [-o IRI.csv]\n"
    "\n"
    "      --profile FILE    profile (CSV, blank-separated text or ERD; see psd --help)\n"
    "      --dx D            spacing, m, of a file holding z only\n"
    "      --erd-channel K   channel of an ERD file (default 1)\n"
    "      --interval L      report the IRI of every L m from the profile's start (default 100;\n"
    "                        0: none)\n"
    "      --segments LIST   also report these parts, from:to in m, comma separated\n"
    "  -o, --output FILE     CSV part,from_m,to_m,iri_m_per_km,intervals (default: stdout)\n"
    "Quarter car k1 653, k2 63.3, c 6.0, mu 0.15 (per unit sprung mass), 80 km/h, 250 mm\n"
    "moving average, started from the slope over the first 11 m, integrated exactly\n"
    "(state-transition matrix); spacing must be <= 0.25 m. A part's IRI is the mean of the\n"
    "rectified slope over the samples inside it, from one run over the whole profile.\n"};

typedef struct iri_options {
    sr_cli cli;
    const char *profile;
    sr_profile_read_opts ro;
    double interval;
    size_t nseg;
    double seg_from[IRI_MAX_SEGMENTS], seg_to[IRI_MAX_SEGMENTS];
} iri_options;

static int parse_segments(iri_options *o, const char *spec)
{
    const char *p = spec;
    while (*p) {
        double a, b;
        int used = 0;
        if (o->nseg == IRI_MAX_SEGMENTS || sscanf(p, "%lf:%lf%n", &a, &b, &used) != 2 ||
            !isfinite(a) || !isfinite(b) || !(b > a))
            return sr_cli_usage_error(&o->cli, "--segments '%s': expected from:to pairs (m, "
                                      "from < to), comma separated, at most %d", spec,
                                      IRI_MAX_SEGMENTS);
        o->seg_from[o->nseg] = a;
        o->seg_to[o->nseg++] = b;
        p += used;
        if (*p == ',')
            p++;
        else if (*p)
            return sr_cli_usage_error(&o->cli, "--segments: unexpected '%s'", p);
    }
    return -1;
}

static int iri_apply(sr_cli *cli, int c, const char *arg, void *opts)
{
    iri_options *o = opts;
    int r = sp_profile_read_option(cli, c, arg, &o->ro);
    if (r != SR_CLI_UNKNOWN)
        return r;
    switch (c) {
    case OPT_PROFILE: o->profile = arg; return SR_CLI_TAKEN;
    case OPT_INTERVAL: return sr_cli_take_double(cli, "--interval", arg, &o->interval);
    case OPT_SEGMENTS: r = parse_segments(o, arg); return r >= 0 ? r : SR_CLI_TAKEN;
    default: return SR_CLI_UNKNOWN;
    }
}

static int iri_parse(int argc, char **argv, iri_options *o)
{
    static const struct option opts[] = {
        SR_CLI_COMMON_LONGOPTS,
        SR_OPT("profile", OPT_PROFILE), SR_OPT("dx", OPT_DX),
        SR_OPT("erd-channel", OPT_ERD_CHANNEL), SR_OPT("interval", OPT_INTERVAL),
        SR_OPT("segments", OPT_SEGMENTS), SR_OPTS_END};
    memset(o, 0, sizeof *o);
    sr_cli_init(&o->cli, &prog, argc, argv);
    sr_profile_read_opts_default(&o->ro);
    o->interval = 100.0;
    int r = sr_cli_parse_options(&o->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts, iri_apply, o, 0);
    if (r != SR_CLI_GO_ON)
        return r;
    if (!o->profile)
        return sr_cli_usage_error(&o->cli, "no --profile given");
    return SR_CLI_GO_ON;
}

static int iri_check(const iri_options *o)
{
    sr_error err;
    if (!(o->interval >= 0.0) || !isfinite(o->interval)) {
        sr_error_set(&err, SR_E_RANGE, NULL, -1, -1, "--interval %g must be >= 0", o->interval);
        return sp_fail(&err);
    }
    if (o->ro.dx < 0.0) {
        sr_error_set(&err, SR_E_RANGE, NULL, -1, -1, "--dx %g must be > 0", o->ro.dx);
        return sp_fail(&err);
    }
    return -1;
}

static void row(FILE *f, const char *part, double a, double b, const sr_iri_rs *r)
{
    size_t cnt;
    double iri = sr_iri_over(r, a, b, &cnt);
    fprintf(f, "%s,%.6g,%.6g,%.6g,%zu\n", part, a, b, iri, cnt);
}

static int iri_run(const iri_options *o)
{
    sr_error err;
    sr_error_clear(&err);
    sr_profile p;
    if (sr_profile_read_ex(o->profile, &o->ro, &p, &err) != SR_OK)
        return sp_fail(&err);
    sr_iri_rs r;
    sr_status st = sr_iri_rectified_slope(p.z, p.n, p.x0, p.dx, &r, &err);
    if (st != SR_OK) {
        snprintf(err.file, sizeof err.file, "%.500s", o->profile);
        sr_profile_free(&p);
        return sp_fail(&err);
    }
    double x1 = sr_profile_x_end(&p) + 0.5 * p.dx;
    sr_afile *a = NULL;
    FILE *f = stdout;
    if (o->cli.output && strcmp(o->cli.output, "-") != 0) {
        st = sr_afile_open(o->cli.output, o->cli.force, &a, &err);
        f = st == SR_OK ? sr_afile_stream(a) : NULL;
    }
    if (st == SR_OK) {
        fprintf(f, "# snowride-spectral iri %s\n# source: %s\n# method: ASTM E1926 golden car "
                   "(k1 653, k2 63.3, c 6.0, mu 0.15), 80 km/h, 250 mm moving average, 11 m start, "
                   "state-transition matrix; one run over the whole profile\n"
                   "# spacing_m: %.10g\npart,from_m,to_m,iri_m_per_km,intervals\n",
                SR_VERSION, o->profile, p.dx);
        row(f, "profile", p.x0, x1, &r);
        for (size_t s = 0; s < o->nseg; s++)
            row(f, "segment", o->seg_from[s], o->seg_to[s], &r);
        for (double x = p.x0; o->interval > 0.0 && x < x1 - 1e-9; x += o->interval)
            row(f, "interval", x, fmin(x + o->interval, x1), &r);
        if (a)
            st = sr_afile_commit(a, &err);
    }
    if (st == SR_OK && a && !o->cli.quiet)
        printf("%s: IRI %.3f m/km over %.1f m (%zu parts)\n", o->profile,
               sr_iri_over(&r, p.x0, x1, NULL), x1 - p.x0,
               o->nseg + (o->interval > 0 ? (size_t)ceil((x1 - p.x0) / o->interval) : 0));
    sr_iri_rs_free(&r);
    sr_profile_free(&p);
    return st == SR_OK ? 0 : sp_fail(&err);
}

int sr_spectral_cmd_iri(int argc, char **argv)
{
    iri_options o;
    int code = iri_parse(argc, argv, &o);
    if (code < 0)
        code = iri_check(&o);
    return code < 0 ? iri_run(&o) : code;
}
