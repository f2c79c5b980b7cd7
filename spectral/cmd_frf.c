/* cmd_frf.c — snowride-spectral frf: H1 = Gxy/Gxx with coherence, or the
 * impulse procedure of seed §4.3.3 (eq. 4.2), between two channels. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "snowride/frf.h"

static const sr_program prog = {
    "snowride-spectral frf",
    "frequency response function between an input and an output channel",
    "Usage:\n"
    "  snowride-spectral frf --run DIR --input NAME --output-channel NAME [--input-run DIR]\n"
    "        [--from T] [--to T] [--method h1|impulse] [Welch options] [--nfft N]\n"
    "        [--out-window W] [-o FRF.csv]\n"
    "\n"
    "      --run DIR         run store of the output channel (and of the input by default)\n"
    "      --input-run DIR   run store of the input channel, when different\n"
    "      --input NAME      input (excitation) channel x\n"
    "      --output-channel NAME  output (response) channel y\n"
    "      --from T, --to T  time range, s (default all)\n"
    "      --method M        h1 (default): Welch cross spectra, H1 = Gxy/Gxx, coherence\n"
    "                        |Gxy|^2/(Gxx Gyy); impulse: the seed's §4.3.3 procedure, |Y|/|X|\n"
    "                        with the response Hamming-windowed (amplitude compensated), the\n"
    "                        input rectangular, both zero padded to --nfft\n"
    "Welch (h1):\n" SP_WELCH_HELP
    "Impulse:\n"
    "      --nfft N          zero-padded length (default 32768, grown to a power of two >= n)\n"
    "      --out-window W    response window: hamming (default, symmetric), rect, hann, blackman\n"
    "Output:\n"
    "  -o, --output FILE     CSV freq,mag,phase_deg,coherence (h1) or freq,mag,phase_deg,x_amp,y_amp\n"
    "                        (impulse; amplitude spectra 2|X|/n) (default stdout)\n"};

/* The FRF as a Spectra table with its settings in the header. */
static void frf_table(sr_spectrum *s, const sr_frf *f, const sp_signal *x, const sp_signal *y,
                      size_t n, bool impulse, const sr_frf_impulse_opts *io,
                      const sr_welch_opts *wo)
{
    for (size_t k = 0; k < f->nfreq; k++) {
        s->col[0][k] = f->freq[k];
        s->col[1][k] = f->mag[k];
        s->col[2][k] = carg(f->h[k]) * 180.0 / M_PI;
        if (impulse) {
            s->col[3][k] = f->x_amp[k];
            s->col[4][k] = f->y_amp[k];
        } else {
            s->col[3][k] = f->coherence[k];
        }
    }
    sr_spectrum_set_meta(s, "snowride-spectral", "frf %s", SR_VERSION);
    sr_spectrum_set_meta(s, "input", "%s (%s)", x->source, x->unit);
    sr_spectrum_set_meta(s, "output", "%s (%s)", y->source, y->unit);
    sr_spectrum_set_meta(s, "unit_freq", "Hz");
    sr_spectrum_set_meta(s, "unit_mag", "(%s)/(%s)", y->unit, x->unit);
    sr_spectrum_set_meta(s, "fs", "%.12g Hz", x->fs);
    sr_spectrum_set_meta(s, "samples", "%zu", n);
    if (impulse) {
        sr_spectrum_set_meta(s, "method", "impulse (seed §4.3.3, eq. 4.2): |Y|/|X|");
        sr_spectrum_set_meta(s, "nfft", "%zu (zero padded)", f->nfft);
        sr_spectrum_set_meta(s, "windows", "response %s (symmetric, amplitude compensated), "
                             "input %s", sr_window_name(io->out_window), sr_window_name(io->in_window));
    } else {
        sr_spectrum_set_meta(s, "method", "H1 = Gxy/Gxx, coherence |Gxy|^2/(Gxx Gyy)");
        sr_spectrum_set_meta(s, "nperseg", "%zu", f->nperseg);
        sr_spectrum_set_meta(s, "segments", "%zu", f->nseg);
        sr_spectrum_set_meta(s, "window", "%s (periodic)", sr_window_name(wo->window));
        sr_spectrum_set_meta(s, "overlap", "%g %%", 100.0 * wo->overlap);
        sr_spectrum_set_meta(s, "detrend", "%s", sr_detrend_name(wo->detrend));
    }
    /* NaN bins (no input energy) cannot be written as numbers: mark them. */
    size_t nan = 0;
    for (size_t k = 0; k < f->nfreq; k++)
        for (size_t j = 1; j < s->ncols; j++)
            if (!isfinite(s->col[j][k])) {
                s->col[j][k] = 0.0;
                nan++;
            }
    if (nan)
        sr_spectrum_set_meta(s, "undefined", "%zu values without input energy written as 0", nan);
}

typedef struct {
    sr_cli cli;
    sr_welch_opts wo;
    sr_frf_impulse_opts io;
    const char *run, *irun, *in, *outc, *method;
    double from, to;
    long nfft;
    bool impulse;
} frf_options;

static int frf_apply(sr_cli *cli, int c, const char *arg, void *opts)
{
    frf_options *o = opts;
    int r = sp_welch_option(cli, c, arg, &o->wo);
    if (r != SR_CLI_UNKNOWN)
        return r;
    sr_error err;
    switch (c) {
    case OPT_RUN: o->run = arg; return SR_CLI_TAKEN;
    case OPT_INPUT_RUN: o->irun = arg; return SR_CLI_TAKEN;
    case OPT_INPUT: o->in = arg; return SR_CLI_TAKEN;
    case OPT_OUTPUT_CH: o->outc = arg; return SR_CLI_TAKEN;
    case OPT_METHOD: o->method = arg; return SR_CLI_TAKEN;
    case OPT_FROM: return sr_cli_take_double(cli, "--from", arg, &o->from);
    case OPT_TO: return sr_cli_take_double(cli, "--to", arg, &o->to);
    case OPT_NFFT: return sr_cli_take_long(cli, "--nfft", arg, &o->nfft);
    case OPT_OUT_WINDOW:
        return sr_window_parse(arg, &o->io.out_window, &err) == SR_OK ? SR_CLI_TAKEN
                                                                       : sp_fail_input(&err);
    default: return SR_CLI_UNKNOWN;
    }
}

/* argv -> options, checked. Returns SR_CLI_GO_ON, else the exit code. */
static int frf_parse(int argc, char **argv, frf_options *o)
{
    static const struct option opts[] = {
        SR_CLI_COMMON_LONGOPTS,
        SP_WELCH_LONGOPTS,
        SR_OPT("run", OPT_RUN), SR_OPT("input-run", OPT_INPUT_RUN), SR_OPT("input", OPT_INPUT),
        SR_OPT("output-channel", OPT_OUTPUT_CH), SR_OPT("from", OPT_FROM), SR_OPT("to", OPT_TO),
        SR_OPT("method", OPT_METHOD), SR_OPT("nfft", OPT_NFFT),
        SR_OPT("out-window", OPT_OUT_WINDOW), SR_OPTS_END};
    *o = (frf_options){.method = "h1", .from = -INFINITY, .to = INFINITY,
                       .nfft = SR_FRF_IMPULSE_NFFT};
    sr_welch_opts_default(&o->wo);
    sr_frf_impulse_opts_default(&o->io);
    sr_cli_init(&o->cli, &prog, argc, argv);
    int r = sr_cli_parse_options(&o->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS SP_WELCH_SHORTOPTS,
                                 opts, frf_apply, o, 0);
    if (r != SR_CLI_GO_ON)
        return r;
    sr_error err;
    o->impulse = strcmp(o->method, "impulse") == 0;
    if (!o->impulse && strcmp(o->method, "h1") != 0) {
        sr_error_set(&err, SR_E_INVALID, NULL, -1, -1, "unknown method '%s' (expected h1, impulse)",
                     o->method);
        return sp_fail_input(&err);
    }
    if (!o->run || !o->in || !o->outc)
        return sr_cli_usage_error(&o->cli, "--run, --input and --output-channel are required");
    if (o->nfft < 2) {
        sr_error_set(&err, SR_E_RANGE, NULL, -1, -1, "--nfft %ld must be >= 2", o->nfft);
        return sp_fail(&err);
    }
    o->io.nfft = (size_t)o->nfft;
    return SR_CLI_GO_ON;
}

int sr_spectral_cmd_frf(int argc, char **argv)
{
    frf_options o;
    int code = frf_parse(argc, argv, &o);
    if (code != SR_CLI_GO_ON)
        return code;
    const sr_cli cli = o.cli;
    const sr_welch_opts wo = o.wo;
    const sr_frf_impulse_opts io = o.io;
    const char *run = o.run, *irun = o.irun, *in = o.in, *outc = o.outc;
    const double from = o.from, to = o.to;
    const bool impulse = o.impulse;
    sr_error err;
    sr_error_clear(&err);
    sp_signal x, y;
    if ((code = sp_load_signal(&cli, irun ? irun : run, in, NULL, NULL, from, to, &x)) != 0)
        return code;
    if ((code = sp_load_signal(&cli, run, outc, NULL, NULL, from, to, &y)) != 0) {
        sp_signal_free(&x);
        return code;
    }
    sr_status st = SR_OK;
    if (fabs(x.fs - y.fs) > 1e-9 * x.fs)
        st = sr_error_set(&err, SR_E_MISMATCH, y.source, -1, -1,
                          "rate %g Hz differs from the input's %g Hz (resample first)", y.fs, x.fs);
    else if (fabs(x.t0 - y.t0) > 0.5 / x.fs)
        st = sr_error_set(&err, SR_E_MISMATCH, y.source, -1, -1,
                          "starts at %g s, the input at %g s: the channels are not aligned", y.t0, x.t0);
    size_t n = x.n < y.n ? x.n : y.n;
    sr_frf f;
    memset(&f, 0, sizeof f);
    if (st == SR_OK) {
        char name[1500];
        snprintf(name, sizeof name, "%s -> %s", x.source, y.source);
        st = impulse ? sr_frf_impulse(x.x, y.x, n, x.fs, &io, name, &f, &err)
                     : sr_frf_h1(x.x, y.x, n, x.fs, &wo, name, &f, &err);
    }
    sr_spectrum s;
    memset(&s, 0, sizeof s);
    if (st == SR_OK)
        st = sr_spectrum_init(&s, f.nfreq, impulse ? "freq,mag,phase_deg,x_amp,y_amp"
                                                   : "freq,mag,phase_deg,coherence", &err);
    if (st == SR_OK) {
        frf_table(&s, &f, &x, &y, n, impulse, &io, &wo);
        st = sr_spectrum_write(cli.output ? cli.output : "-", &s, cli.force, &err);
    }
    sr_spectrum_free(&s);
    sr_frf_free(&f);
    sp_signal_free(&x);
    sp_signal_free(&y);
    return st == SR_OK ? 0 : sp_fail(&err);
}
