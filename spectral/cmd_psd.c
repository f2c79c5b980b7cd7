/* cmd_psd.c — snowride-spectral psd: Welch PSD of a run-store channel or a
 * profile (seed §2.5.1, §2.5.3) to the Spectra CSV. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "snowride/plot.h"
#include "snowride/powerlaw.h"

/* Bins below omega1 the Whittle fit needs: 3, plus the lowest one it leaves
 * out (psdfit.h skip_low). */
#define PSD_MIN_LOW_BINS 4
/* Round-off of a detrended straight line is ~1e-32 of its variance. */
#define PSD_DEGENERATE_RATIO 1e-20

static const sr_program prog = {
    "snowride-spectral psd",
    "Welch power spectral density of a run-store channel (unit^2/Hz) or a profile "
    "(m^2/(cycle/m))",
    "Usage:\n"
    "  snowride-spectral psd --run DIR --channel NAME [--from T] [--to T] [options] [-o PSD.csv]\n"
    "  snowride-spectral psd --profile PROFILE.csv [--from X] [--to X] [options] [-o PSD.csv]\n"
    "\n"
    "Input:\n"
    "      --run DIR         run store folder (time domain, fs = channel rate)\n"
    "      --channel NAME    channel of that run\n"
    "      --profile FILE    profile (space domain, fs = 1/dx samples per m): CSV or blank-\n"
    "                        separated text 'x z' (units from the column header, default m;\n"
    "                        x may be rounded to its printed digits), or an ERD file\n"
    "      --dx D            spacing, m, of a profile file holding z only\n"
    "      --erd-channel K   channel of an ERD file (default 1)\n"
    "      --from T, --to T  time range, s (run) or x range, m (profile) (default: all)\n"
    "Welch:\n" SP_WELCH_HELP
    "                        (profiles without -N: the smallest power of two spanning 96 m,\n"
    "                        24 bins below 0.25 cycle/m for the roughness fit, or the whole\n"
    "                        profile if shorter; refused below 16 m)\n"
    "Output:\n"
    "  -o, --output FILE     Spectra CSV freq,psd with units and settings in '#' lines\n"
    "                        (default: stdout)\n"
    "      --svg FILE        also draw the PSD (log-log) as SVG\n"};

/* Profiles without -N: the segment the roughness fit needs (welch.h,
 * sr_welch_roughness_nperseg), refused when even the whole record leaves
 * too few bins below omega1 for eq. 2.1 (issue 16: a 3 m profile). */
static sr_status psd_profile_segment(const sp_signal *sig, sr_welch_opts *wo, sr_error *err)
{
    wo->nperseg = sr_welch_roughness_nperseg(sig->n, sig->fs);
    double seg_m = (double)wo->nperseg / sig->fs, need = PSD_MIN_LOW_BINS / SR_POWERLAW_OMEGA1;
    if (seg_m < need)
        return sr_error_set(err, SR_E_RANGE, sig->source, -1, -1,
                            "profile of %.4g m is too short for the roughness band: the fit of "
                            "eq. 2.1 needs %d PSD bins below omega1 = %g cycle/m, so at least "
                            "%g m (give -N to take a PSD anyway)",
                            seg_m, PSD_MIN_LOW_BINS, SR_POWERLAW_OMEGA1, need);
    return SR_OK;
}

/* Nothing left after the detrend (a pure ramp with --detrend linear, a
 * constant): refused, not classified as the smoothest road. */
static sr_status psd_not_degenerate(const sp_signal *sig, const sr_psd *p, sr_error *err)
{
    double mean = 0.0, var = 0.0, pv = 0.0;
    for (size_t i = 0; i < sig->n; i++)
        mean += sig->x[i] / (double)sig->n;
    for (size_t i = 0; i < sig->n; i++)
        var += (sig->x[i] - mean) * (sig->x[i] - mean) / (double)sig->n;
    for (size_t k = 1; k < p->nfreq; k++)
        pv += p->psd[k] * p->df;
    if (!(pv > PSD_DEGENERATE_RATIO * var))
        return sr_error_set(err, SR_E_RANGE, sig->source, -1, -1,
                            "nothing left after the %s detrend (PSD variance %.3g against the "
                            "signal's %.3g): a straight line or a constant has no roughness",
                            sr_detrend_name(p->detrend), pv, var);
    return SR_OK;
}

typedef struct psd_options {
    sr_cli cli;
    sr_welch_opts wo;
    sr_profile_read_opts ro;
    const char *run, *channel, *profile, *svg;
    double from, to;
} psd_options;

static int psd_apply(sr_cli *cli, int c, const char *arg, void *opts)
{
    psd_options *o = opts;
    int r = sp_welch_option(cli, c, arg, &o->wo);
    if (r == SR_CLI_UNKNOWN)
        r = sp_profile_read_option(cli, c, arg, &o->ro);
    if (r != SR_CLI_UNKNOWN)
        return r;
    switch (c) {
    case OPT_RUN: o->run = arg; return SR_CLI_TAKEN;
    case OPT_CHANNEL: o->channel = arg; return SR_CLI_TAKEN;
    case OPT_PROFILE: o->profile = arg; return SR_CLI_TAKEN;
    case OPT_SVG: o->svg = arg; return SR_CLI_TAKEN;
    case OPT_FROM: return sr_cli_take_double(cli, "--from", arg, &o->from);
    case OPT_TO: return sr_cli_take_double(cli, "--to", arg, &o->to);
    default: return SR_CLI_UNKNOWN;
    }
}

/* argv -> options. Returns -1 (SR_CLI_GO_ON) to go on, else the exit code. */
static int psd_parse(int argc, char **argv, psd_options *o)
{
    static const struct option opts[] = {
        SR_CLI_COMMON_LONGOPTS,
        SP_WELCH_LONGOPTS,
        SR_OPT("run", OPT_RUN), SR_OPT("channel", OPT_CHANNEL), SR_OPT("profile", OPT_PROFILE),
        SR_OPT("dx", OPT_DX), SR_OPT("erd-channel", OPT_ERD_CHANNEL), SR_OPT("from", OPT_FROM),
        SR_OPT("to", OPT_TO), SR_OPT("svg", OPT_SVG), SR_OPTS_END};
    memset(o, 0, sizeof *o);
    sr_cli_init(&o->cli, &prog, argc, argv);
    sr_welch_opts_default(&o->wo);
    sr_profile_read_opts_default(&o->ro);
    o->from = -INFINITY;
    o->to = INFINITY;
    return sr_cli_parse_options(&o->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS SP_WELCH_SHORTOPTS,
                                opts, psd_apply, o, 0);
}

/* Values consistent. Returns -1 to go on, else the exit code. */
static int psd_check(const psd_options *o)
{
    if ((o->ro.dx != 0.0 || o->ro.erd_channel != 1) && !o->profile)
        return sr_cli_usage_error(&o->cli, "--dx and --erd-channel go with --profile");
    if (o->ro.dx < 0.0 || !isfinite(o->ro.dx)) {
        sr_error err;
        sr_error_set(&err, SR_E_RANGE, NULL, -1, -1, "--dx %g must be > 0", o->ro.dx);
        return sp_fail(&err);
    }
    return -1;
}

/* The PSD as a Spectra table with its settings in the header. */
static sr_status psd_table(const sp_signal *sig, const sr_psd *p, sr_spectrum *s, sr_error *err)
{
    if (sr_spectrum_init(s, p->nfreq, "freq,psd", err) != SR_OK)
        return err->status;
    memcpy(s->col[0], p->freq, p->nfreq * sizeof(double));
    memcpy(s->col[1], p->psd, p->nfreq * sizeof(double));
    char unit[64];
    sp_psd_unit(sig, unit, sizeof unit);
    double var = 0.0;
    for (size_t k = 0; k < p->nfreq; k++)
        var += p->psd[k] * p->df;
    sr_spectrum_set_meta(s, "snowride-spectral", "psd %s", SR_VERSION);
    sr_spectrum_set_meta(s, "source", "%s", sig->source);
    sr_spectrum_set_meta(s, "domain", "%s", sig->space ? "space" : "time");
    sr_spectrum_set_meta(s, "quantity", "%s", sig->quantity[0] ? sig->quantity : "unknown");
    sr_spectrum_set_meta(s, "unit_freq", "%s", sig->space ? "cycle/m" : "Hz");
    sr_spectrum_set_meta(s, "unit_psd", "%s", unit);
    sr_spectrum_set_meta(s, "fs", "%.12g %s", sig->fs, sig->space ? "samples/m" : "Hz");
    sr_spectrum_set_meta(s, "samples", "%zu", sig->n);
    sr_spectrum_set_meta(s, "start", "%.12g %s", sig->t0, sig->space ? "m" : "s");
    sr_spectrum_set_meta(s, "nperseg", "%zu", p->nperseg);
    sr_spectrum_set_meta(s, "noverlap", "%zu", p->noverlap);
    sr_spectrum_set_meta(s, "segments", "%zu", p->nseg);
    sr_spectrum_set_meta(s, "df", "%.12g", p->df);
    sr_spectrum_set_meta(s, "window", "%s (periodic)", sr_window_name(p->window));
    sr_spectrum_set_meta(s, "detrend", "%s", sr_detrend_name(p->detrend));
    sr_spectrum_set_meta(s, "average", "%s", sr_average_name(p->average));
    if (p->highpass > 0.0)
    {
        sr_spectrum_set_meta(s, "highpass", "%.12g, Butterworth order %d, zero-phase", p->highpass,
                             p->highpass_order);
        sr_spectrum_set_meta(s, "highpass_convention", "%s",
                             sr_highpass_convention_text(p->hp_convention));
    } else
        sr_spectrum_set_meta(s, "highpass", "none");
    sr_spectrum_set_meta(s, "scaling", "one-sided density, 1/(fs*sum(w^2))");
    sr_spectrum_set_meta(s, "variance", "%.12g (sum psd*df)", var);
    return SR_OK;
}

static sr_status psd_svg(const psd_options *o, const sp_signal *sig, const sr_psd *p, sr_error *err)
{
    char title[800], xl[64], yl[96], unit[64];
    sp_psd_unit(sig, unit, sizeof unit);
    snprintf(title, sizeof title, "PSD of %s", sig->source);
    snprintf(xl, sizeof xl, "%s", sig->space ? "spatial frequency (cycle/m)" : "frequency (Hz)");
    snprintf(yl, sizeof yl, "PSD (%s)", unit);
    sr_plot *pl = sr_plot_new(title, xl, yl, SR_PLOT_LOGX | SR_PLOT_LOGY);
    sr_plot_line(pl, p->freq + 1, p->psd + 1, p->nfreq - 1, "Welch", SR_PLOT_SOLID);
    sr_status st = sr_plot_write_svg(pl, o->svg, o->cli.force, err);
    sr_plot_free(pl);
    return st;
}

static int psd_run(psd_options *o)
{
    sp_signal sig;
    int code = sp_load_signal(&o->cli, o->run, o->channel, o->profile, &o->ro, o->from, o->to, &sig);
    if (code != 0)
        return code;
    sr_error err;
    sr_error_clear(&err);
    sr_psd p;
    memset(&p, 0, sizeof p);
    sr_spectrum s;
    memset(&s, 0, sizeof s);
    sr_status st = SR_OK;
    if (sig.space && o->wo.nperseg == 0)
        st = psd_profile_segment(&sig, &o->wo, &err);
    if (st == SR_OK)
        st = sr_welch_psd(sig.x, sig.n, sig.fs, &o->wo, sig.source, &p, &err);
    if (st == SR_OK)
        st = psd_not_degenerate(&sig, &p, &err);
    if (st == SR_OK)
        st = psd_table(&sig, &p, &s, &err);
    if (st == SR_OK)
        st = sr_spectrum_write(o->cli.output ? o->cli.output : "-", &s, o->cli.force, &err);
    if (st == SR_OK && o->svg)
        st = psd_svg(o, &sig, &p, &err);
    sr_spectrum_free(&s);
    sr_psd_free(&p);
    sp_signal_free(&sig);
    return st == SR_OK ? 0 : sp_fail(&err);
}

int sr_spectral_cmd_psd(int argc, char **argv)
{
    psd_options o;
    int code = psd_parse(argc, argv, &o);
    if (code < 0)
        code = psd_check(&o);
    return code < 0 ? psd_run(&o) : code;
}
