/* cmd_impulse.c — `snowride-sim impulse`: impulse FRFs, bounce and pitch,
 * and the amplitude study of Fig. 4.14 (seed §4.3.3, eq. 4.2). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/cli.h"
#include "snowride/log.h"
#include "snowride/modal.h"
#include "snowride/modal_io.h"
#include "snowride/modal_target.h"
#include "cmd_modal_opts.h"

static const sr_program prog = {
    "snowride-sim impulse",
    "impulse FRFs of the frame, bounce and pitch inputs (seed section 4.3.3, eq. 4.2)",
    "usage: snowride-sim impulse --linear [--config NAME] [--set KEY=VALUE]... [options] [-o DIR]\n"
    "       snowride-sim impulse [VEHICLE] [--driver locked|free] [--damped] [--set P=V]...\n"
    "                            [options] [-o DIR]\n"
    "\n"
    "From static equilibrium a smoothed ground pulse (two cubic STEPs, peak at t0) is applied\n"
    "under the ski and under the rail, in phase (bounce input) and out of phase (pitch input).\n"
    "The frame CM vertical motion Z_cm and pitch phi_c are recorded for the whole record; each\n"
    "is multiplied by a Hamming window with amplitude compensation, the input left rectangular,\n"
    "both zero padded, and H = response/input spectrum (eq. 4.2). The bounce mode is the peak of\n"
    "|H_z| under bounce input, the pitch mode the peak of |H_phi| under pitch input; the mode\n"
    "shapes (m/rad, eq. 4.1 sign) come from |H_z|/|H_phi| at the peaks.\n"
    "\n"
    "The model: --linear shakes the 2-DOF model of eq. 4.1 (see 'modes --help' for --config\n"
    "and --set); otherwise the full model of VEHICLE (default vehicle when omitted), by default\n"
    "with the driver locked and every damper off, the condition of Table 4.7.\n"
    "\n"
    "Options:\n"
    "  --linear              the 2-DOF model of eq. 4.1\n"
    "  --config NAME         2-DOF configuration of Table 4.8 (default original)\n"
    "  --set KEY=VALUE       parameter override (2-DOF keys or vehicle paths), repeatable\n"
    "  --driver MODE         full model: locked (default) or free\n"
    "  --damped              full model: keep the dampers (default: off, as Table 4.7)\n"
    "  --amplitudes LIST     peak pulse heights, mm, comma-separated (default 10); several\n"
    "                        values make the amplitude study of Fig. 4.14\n"
    "  --study               the amplitudes 0.2,0.5,1,2,5,10,20,40,55 mm (§4.3.3)\n"
    "  --width S             pulse duration, s (default 0.001)\n"
    "  --t0 S                pulse centre, s (default 0.1)\n"
    "  --duration S          record length, s (default 5)\n"
    "  --rate HZ             output rate, Hz (default 1000)\n"
    "  --nfft N              zero-padded length (default 32768)\n"
    "  --band LO,HI          peak search band, Hz (default 0.5,5)\n"
    "  -o DIR                write DIR/amplitudes.csv (the study table), DIR/frf_<mm>mm.csv\n"
    "                        (f, |H_z|, |H_phi| and the amplitude spectra, bounce and pitch\n"
    "                        input), DIR/frf.svg (first amplitude) and DIR/amplitudes.svg\n"};

enum { OPT_DAMPED = SR_OPT_FIRST_FREE, OPT_AMPS,
       OPT_STUDY, OPT_WIDTH, OPT_T0, OPT_DURATION, OPT_RATE, OPT_NFFT, OPT_BAND };

/* Table 4.7 (the simulator's two first modes from its impulse FRFs). */
static const double seed_t47_freq[2] = {1.431, 1.837};
static const double seed_t47_shape[2] = {-1.902, 0.1869};

static sr_status write_frf_csv(const char *dir, double amp, const sr_impulse_result *rb,
                               const sr_impulse_result *rp, double fmax, sr_error *err)
{
    sr_modal_text t;
    sr_status s = sr_modal_text_open(&t, err);
    if (s != SR_OK)
        return s;
    fprintf(t.f, "# impulse FRFs (seed eq. 4.2), peak pulse %g mm; H_z in m/m, H_phi in rad/m "
                 "(nose-down +); amplitude spectra 2|X|/n\n"
                 "freq_hz,bounce_hz_mag,bounce_hphi_mag,bounce_zo_amp,bounce_zc_amp,"
                 "bounce_phi_amp,pitch_hz_mag,pitch_hphi_mag,pitch_zo_amp,pitch_zc_amp,"
                 "pitch_phi_amp\n",
            amp * 1e3);
    for (size_t k = 0; k < rb->nfreq && rb->freq[k] <= fmax; k++)
        fprintf(t.f, "%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g\n", rb->freq[k],
                cabs(rb->hz[k]), cabs(rb->hphi[k]), rb->zo_amp[k], rb->zc_amp[k],
                rb->phi_amp[k], cabs(rp->hz[k]), cabs(rp->hphi[k]), rp->zo_amp[k],
                rp->zc_amp[k], rp->phi_amp[k]);
    char name[64];
    snprintf(name, sizeof name, "frf_%gmm.csv", amp * 1e3);
    return sr_modal_text_commit(&t, dir, name, err);
}

static sr_plot *frf_plot(const char *title, const sr_impulse_result *rb,
                         const sr_impulse_result *rp, double fmax)
{
    size_t n = 0;
    while (n < rb->nfreq && rb->freq[n] <= fmax)
        n++;
    double *y = malloc(4 * n * sizeof *y);
    if (!y)
        return NULL;
    for (size_t k = 0; k < n; k++) {
        y[k] = cabs(rb->hz[k]);
        y[n + k] = cabs(rb->hphi[k]);
        y[2 * n + k] = cabs(rp->hz[k]);
        y[3 * n + k] = cabs(rp->hphi[k]);
    }
    sr_plot *p = sr_plot_new(title, "frequency (Hz)", "|H_z| (m/m), |H_phi| (rad/m)",
                             SR_PLOT_LOGY);
    if (p) {
        sr_plot_line(p, rb->freq, y, n, "|H_z|, bounce input", SR_PLOT_SOLID);
        sr_plot_line(p, rb->freq, y + n, n, "|H_phi|, bounce input", SR_PLOT_DASHED);
        sr_plot_line(p, rb->freq, y + 2 * n, n, "|H_z|, pitch input", SR_PLOT_DOTTED);
        sr_plot_line(p, rb->freq, y + 3 * n, n, "|H_phi|, pitch input", SR_PLOT_SOLID);
    }
    free(y);
    return p;
}

/* Options of one `impulse` call (GMT module shape: parse, check, run). */
typedef struct impulse_opts {
    sr_cli cli;
    sr_modal_args ma;
    sr_full_opts fo;
    sr_impulse_opts io;
    const char *amps_text;
    /* filled by impulse_check */
    double *amps;
    size_t namps;
    sr_modal_target tg;
} impulse_opts;

static int impulse_apply(sr_cli *cli, int c, const char *arg, void *vo)
{
    impulse_opts *o = vo;
    int r = sr_modal_args_option(cli, c, arg, &o->ma, &o->fo);
    if (r != SR_CLI_UNKNOWN)
        return r;
    long lv;
    switch (c) {
    case OPT_DAMPED: o->fo.damped = true; return SR_CLI_TAKEN;
    case OPT_AMPS: o->amps_text = arg; return SR_CLI_TAKEN;
    case OPT_STUDY: o->amps_text = "0.2,0.5,1,2,5,10,20,40,55"; return SR_CLI_TAKEN;
    case OPT_WIDTH: return sr_cli_take_double(cli, "--width", arg, &o->io.width);
    case OPT_T0: return sr_cli_take_double(cli, "--t0", arg, &o->io.t0);
    case OPT_DURATION: return sr_cli_take_double(cli, "--duration", arg, &o->io.duration);
    case OPT_RATE: return sr_cli_take_double(cli, "--rate", arg, &o->io.rate);
    case OPT_NFFT:
        if (!sr_cli_parse_long(cli, "--nfft", arg, &lv))
            return SR_EXIT_USAGE;
        if (lv < 16 || lv > (1L << 24))
            return sr_cli_usage_error(cli, "--nfft %ld outside 16 .. 16777216", lv);
        o->io.nfft = (size_t)lv;
        return SR_CLI_TAKEN;
    case OPT_BAND: return sr_cli_take_pair(cli, "--band", arg, &o->io.fmin, &o->io.fmax);
    default: return SR_CLI_UNKNOWN;
    }
}

/* argv -> options; usage errors exit 2. -1 to go on. */
static int impulse_parse(impulse_opts *o, int argc, char **argv)
{
    memset(o, 0, sizeof *o);
    sr_cli_init(&o->cli, &prog, argc, argv);
    static const struct option opts[] = {
        SR_CLI_COMMON_LONGOPTS,
        SR_MODAL_LONGOPTS,
        SR_FLAG("damped", OPT_DAMPED), SR_OPT("amplitudes", OPT_AMPS), SR_FLAG("study", OPT_STUDY),
        SR_OPT("width", OPT_WIDTH), SR_OPT("t0", OPT_T0), SR_OPT("duration", OPT_DURATION),
        SR_OPT("rate", OPT_RATE), SR_OPT("nfft", OPT_NFFT), SR_OPT("band", OPT_BAND), SR_OPTS_END};
    o->amps_text = "10";
    sr_full_opts_default(&o->fo);
    sr_impulse_opts_default(&o->io);
    if (!sr_modal_args_init(&o->ma, argc))
        return SR_EXIT_INTERNAL;
    int rc = sr_cli_parse_options(&o->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts, impulse_apply, o, -1);
    if (rc != SR_CLI_GO_ON)
        return rc;
    return sr_modal_vehicle_operand(&o->cli, argc, argv, &o->ma, &o->fo);
}

/* Values consistent (amplitudes, pulse, record, FFT) and the model opens. */
static sr_status impulse_check(impulse_opts *o, sr_error *err)
{
    sr_status s = sr_modal_parse_amplitudes(o->amps_text, &o->amps, &o->namps, err);
    if (s == SR_OK)
        s = sr_impulse_opts_check(&o->io, err);
    if (s == SR_OK)
        s = sr_modal_target_open(&o->tg, o->ma.linear, o->ma.config, o->ma.sets, o->ma.nsets, &o->fo, err);
    return s;
}

/* The summary table beside the linear theory or Table 4.7 (stdout). */
static void impulse_print(const impulse_opts *o, const sr_impulse_result *rb, const sr_impulse_result *rp)
{
    const sr_impulse_opts *io = &o->io;
    printf("impulse FRFs (seed section 4.3.3): %s\n", o->tg.title);
    printf("  pulse %g s at t0 = %g s, record %g s at %g Hz, padded to %zu, band %g..%g Hz\n", io->width, io->t0,
           io->duration, io->rate, rb[0].nfreq * 2 - 2, io->fmin, io->fmax);
    printf("  %8s %11s %12s %11s %12s %10s %11s\n", "amp mm", "bounce Hz", "shape m/rad", "pitch Hz",
           "shape m/rad", "peak Zc mm", "peak phi rad");
    for (size_t k = 0; k < o->namps; k++) {
        char sb[32], sp[32];
        sr_modal_shape_str(rb[k].peak_kind, rb[k].peak_shape, 4, sb, sizeof sb);
        sr_modal_shape_str(rp[k].peak_kind, rp[k].peak_shape, 4, sp, sizeof sp);
        printf("  %8g %11.4f %12s %11.4f %12s %10.4g %11.3g\n", o->amps[k] * 1e3, rb[k].peak_freq, sb,
               rp[k].peak_freq, sp, fmax(rb[k].peak_zc, rp[k].peak_zc) * 1e3,
               fmax(rb[k].peak_phic, rp[k].peak_phic));
    }
    if (o->tg.linear) {
        const sr_pb2_modes *m = &o->tg.pb2_modes;
        char s1[32], s2[32];
        printf("  linear theory: bounce %.4f Hz shape %s; pitch %.4f Hz shape %s\n", m->mode[0].freq,
               sr_modal_shape_str(m->mode[0].kind, m->mode[0].shape, 4, s1, sizeof s1), m->mode[1].freq,
               sr_modal_shape_str(m->mode[1].kind, m->mode[1].shape, 4, s2, sizeof s2));
        printf("  deviation (first amplitude): bounce %+.2f %%, pitch %+.2f %% (the seed's "
               "procedure: -2.5 %% on average, Table 4.8)\n",
               100 * (rb[0].peak_freq / m->mode[0].freq - 1), 100 * (rp[0].peak_freq / m->mode[1].freq - 1));
    } else {
        printf("  seed Table 4.7: bounce %.3f Hz shape %.4g; pitch %.3f Hz shape %.4g\n", seed_t47_freq[0],
               seed_t47_shape[0], seed_t47_freq[1], seed_t47_shape[1]);
        printf("  deviation (first amplitude): bounce %+.2f %%, pitch %+.2f %%\n",
               100 * (rb[0].peak_freq / seed_t47_freq[0] - 1), 100 * (rp[0].peak_freq / seed_t47_freq[1] - 1));
    }
}

static sr_status write_amplitudes_csv(const impulse_opts *o, const sr_impulse_result *rb,
                                      const sr_impulse_result *rp, const char *d, sr_error *err)
{
    sr_modal_text t;
    sr_status s = sr_modal_text_open(&t, err);
    if (s)
        return s;
    fprintf(t.f, "# impulse amplitude study (seed Fig. 4.14): %s\n"
                 "amplitude_mm,bounce_freq_hz,bounce_shape_m_per_rad,pitch_freq_hz,"
                 "pitch_shape_m_per_rad,peak_zc_m,peak_phic_rad\n",
            o->tg.title);
    for (size_t k = 0; k < o->namps; k++) {
        char sb[32], sp[32];
        sr_modal_shape_str(rb[k].peak_kind, rb[k].peak_shape, 8, sb, sizeof sb);
        sr_modal_shape_str(rp[k].peak_kind, rp[k].peak_shape, 8, sp, sizeof sp);
        fprintf(t.f, "%g,%.8g,%s,%.8g,%s,%.6g,%.6g\n", o->amps[k] * 1e3, rb[k].peak_freq, sb, rp[k].peak_freq,
                sp, fmax(rb[k].peak_zc, rp[k].peak_zc), fmax(rb[k].peak_phic, rp[k].peak_phic));
    }
    return sr_modal_text_commit(&t, d, "amplitudes.csv", err);
}

static sr_status amplitudes_plot(const impulse_opts *o, const sr_impulse_result *rb, const sr_impulse_result *rp,
                                 const char *d, sr_error *err)
{
    size_t n = o->namps;
    double *y = malloc(2 * n * sizeof *y), *x = malloc(n * sizeof *x);
    sr_plot *p = y && x ? sr_plot_new("Effect of the pulse amplitude (Fig. 4.14)", "peak pulse height (mm)",
                                      "natural frequency (Hz)", SR_PLOT_LOGX)
                        : NULL;
    sr_status s;
    if (p) {
        for (size_t k = 0; k < n; k++) {
            x[k] = o->amps[k] * 1e3;
            y[k] = rb[k].peak_freq;
            y[n + k] = rp[k].peak_freq;
        }
        sr_plot_line(p, x, y, n, "bounce mode", SR_PLOT_POINTS);
        sr_plot_line(p, x, y + n, n, "pitch mode", SR_PLOT_POINTS);
        s = sr_modal_plot_commit(p, d, "amplitudes.svg", err);
    } else {
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "plot");
    }
    free(x);
    free(y);
    return s;
}

/* The output folder: amplitudes.csv, frf_<mm>mm.csv, frf.svg, amplitudes.svg. */
static sr_status impulse_write(const impulse_opts *o, const sr_impulse_result *rb, const sr_impulse_result *rp,
                               sr_adir *dir, sr_error *err)
{
    const char *d = sr_adir_path(dir);
    sr_status s = write_amplitudes_csv(o, rb, rp, d, err);
    for (size_t k = 0; s == SR_OK && k < o->namps; k++)
        s = write_frf_csv(d, o->amps[k], &rb[k], &rp[k], 20.0, err);
    if (s == SR_OK) {
        char title[400];
        snprintf(title, sizeof title, "Impulse FRFs, %g mm: %s", o->amps[0] * 1e3, o->tg.title);
        sr_plot *p = frf_plot(title, &rb[0], &rp[0], o->io.fmax);
        s = p ? sr_modal_plot_commit(p, d, "frf.svg", err) : sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "plot");
    }
    if (s == SR_OK)
        s = amplitudes_plot(o, rb, rp, d, err);
    return s;
}

/* The bounce and pitch impulses at every amplitude, the summary (unless
 * -q) and the output folder. */
static sr_status impulse_run(impulse_opts *o, sr_error *err)
{
    sr_adir *dir = NULL;
    sr_status s = SR_OK;
    if (o->cli.output)
        s = sr_adir_begin(o->cli.output, o->cli.force, &dir, err);
    sr_impulse_result *rb = calloc(o->namps, sizeof *rb), *rp = calloc(o->namps, sizeof *rp);
    if (s == SR_OK && (!rb || !rp))
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
    for (size_t k = 0; s == SR_OK && k < o->namps; k++) {
        if (!o->cli.quiet)
            sr_progress("impulse", (double)k, (double)o->namps);
        s = sr_impulse_run(&o->tg.sys, &o->io, o->amps[k], +1.0, &rb[k], err);
        if (s == SR_OK)
            s = sr_impulse_run(&o->tg.sys, &o->io, o->amps[k], -1.0, &rp[k], err);
    }
    if (!o->cli.quiet)
        sr_progress_done();
    if (s == SR_OK && !o->cli.quiet)
        impulse_print(o, rb, rp);
    if (s == SR_OK && dir) {
        s = impulse_write(o, rb, rp, dir, err);
        if (s == SR_OK) {
            s = sr_adir_commit(dir, err);
            dir = NULL;
        }
    }
    if (dir)
        sr_adir_abort(dir);
    for (size_t k = 0; rb && rp && k < o->namps; k++) {
        sr_impulse_result_free(&rb[k]);
        sr_impulse_result_free(&rp[k]);
    }
    free(rb);
    free(rp);
    return s;
}

int sr_sim_cmd_impulse(int argc, char **argv)
{
    impulse_opts o;
    int rc = impulse_parse(&o, argc, argv);
    sr_error err;
    sr_error_clear(&err);
    sr_status s = SR_OK;
    if (rc < 0) {
        s = impulse_check(&o, &err);
        if (s == SR_OK)
            s = impulse_run(&o, &err);
    }
    free(o.amps);
    sr_modal_args_free(&o.ma);
    sr_modal_target_close(&o.tg);
    if (rc >= 0)
        return rc;
    if (s != SR_OK) {
        sr_error_print(&err);
        return sr_modal_exit_code(s);
    }
    return SR_EXIT_OK;
}
