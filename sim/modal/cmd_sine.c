/* cmd_sine.c — `snowride-sim sine`: forced-excitation transmissibility
 * H_b, H_Zc, H_phic (seed §4.3.4, eq. 4.3, Fig. 4.15). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "snowride/cli.h"
#include "snowride/modal.h"
#include "snowride/modal_io.h"
#include "snowride/modal_target.h"
#include "cmd_modal_opts.h"
#include "snowride/proc.h"

static const sr_program prog = {
    "snowride-sim sine",
    "sine-sweep transmissibility H_b, H_Zc, H_phic (seed section 4.3.4, eq. 4.3)",
    "usage: snowride-sim sine --linear [--config NAME] --set cf=..,cr=.. [options] [-o DIR]\n"
    "       snowride-sim sine [VEHICLE] [--speed V] [--set P=V]... [options] [-o DIR]\n"
    "\n"
    "The ground under the ski and the rail moves by A sin(2 pi f t) (amplitude ramped in over\n"
    "the first cycle); after the transient (at least --settle seconds and --settle-cycles\n"
    "cycles, rounded up to whole cycles) the response is measured over --cycles whole cycles\n"
    "and H_b = rms(Azb)/rms(AZg), H_Zc = rms(Zc)/rms(Zg), H_phic = rms(phi_c)/rms(Zg) (eq.\n"
    "4.3; rms about the mean over those cycles). Local maxima of each curve are listed.\n"
    "\n"
    "The model: --linear shakes the 2-DOF model of eq. 4.1, which then needs damping\n"
    "(--set cf=...,cr=... : an undamped model has no steady state) and has no driver (H_b is\n"
    "reported as n/a); its analytic transmissibility is printed beside. Otherwise the full\n"
    "model of VEHICLE (default vehicle), driver free, dampers on, on flat ground held at\n"
    "--speed by the PD speed controller (§4.3.4: 4 m/s).\n"
    "\n"
    "Options:\n"
    "  --linear              the 2-DOF model of eq. 4.1 (see 'modes --help')\n"
    "  --config NAME         2-DOF configuration of Table 4.8 (default original)\n"
    "  --set KEY=VALUE       parameter override (2-DOF keys or vehicle paths), repeatable\n"
    "  --speed V             full model: forward speed held, m/s (default 4)\n"
    "  --kp G, --kd G        full model: PD gains, N m/m and N m s/m (default 400, 400)\n"
    "  --driver MODE         full model: free (default) or locked (then no H_b)\n"
    "  --amplitudes LIST     ground amplitudes, mm (default 0.5,10)\n"
    "  --freqs LIST          frequencies, Hz (default: --range and --count)\n"
    "  --range F0,F1         log-spaced range, Hz (default 0.1,20)\n"
    "  --count N             number of log-spaced frequencies (default 40)\n"
    "  --rate HZ             output rate, Hz; every frequency must be <= rate/2 (default 500)\n"
    "  --settle S            minimum settling time, s (default 4)\n"
    "  --settle-cycles N     minimum settling cycles (default 1)\n"
    "  --cycles N            whole cycles measured (default 2)\n"
    "  --jobs N              threads (default 2)\n"
    "  -o DIR                write DIR/sine.csv and DIR/sine.svg (a new folder)\n"};

enum { OPT_SPEED = SR_OPT_FIRST_FREE, OPT_KP, OPT_KD, OPT_AMPS, OPT_FREQS, OPT_RANGE, OPT_COUNT, OPT_RATE, OPT_SETTLE,
       OPT_SETTLE_CYCLES, OPT_CYCLES, OPT_JOBS };

static void print_peaks(const char *what, const double *f, const double *h, size_t n)
{
    double pf[16], ph[16];
    size_t np = sr_modal_local_peaks(f, h, n, pf, ph, 16);
    printf("    %-7s peaks:", what);
    if (np == 0)
        printf(" none");
    for (size_t k = 0; k < np && k < 16; k++)
        printf(" %.3g Hz (%.4g)", pf[k], ph[k]);
    printf("\n");
}

/* Options of one `sine` call (GMT module shape: parse, check, run). */
typedef struct sine_opts {
    sr_cli cli;
    sr_modal_args ma;
    sr_full_opts fo;
    sr_sine_opts so;
    const char *amps_text, *freqs_text;
    double f0, f1;
    long count;
    /* filled by sine_check */
    double *amps, *freqs;
    size_t namps, nf;
    sr_modal_target tg;
} sine_opts;

static void sine_free(sine_opts *o)
{
    free(o->amps);
    free(o->freqs);
    sr_modal_args_free(&o->ma);
    sr_modal_target_close(&o->tg);
}

static int sine_apply(sr_cli *cli, int c, const char *arg, void *vo)
{
    sine_opts *o = vo;
    int r = sr_modal_args_option(cli, c, arg, &o->ma, &o->fo);
    if (r != SR_CLI_UNKNOWN)
        return r;
    long lv;
    switch (c) {
    case OPT_SPEED: return sr_cli_take_double(cli, "--speed", arg, &o->fo.speed);
    case OPT_KP: return sr_cli_take_double(cli, "--kp", arg, &o->fo.kp);
    case OPT_KD: return sr_cli_take_double(cli, "--kd", arg, &o->fo.kd);
    case OPT_AMPS: o->amps_text = arg; return SR_CLI_TAKEN;
    case OPT_FREQS: o->freqs_text = arg; return SR_CLI_TAKEN;
    case OPT_RANGE: return sr_cli_take_pair(cli, "--range", arg, &o->f0, &o->f1);
    case OPT_COUNT: return sr_cli_take_long(cli, "--count", arg, &o->count);
    case OPT_RATE: return sr_cli_take_double(cli, "--rate", arg, &o->so.rate);
    case OPT_SETTLE: return sr_cli_take_double(cli, "--settle", arg, &o->so.settle);
    case OPT_SETTLE_CYCLES:
        if (!sr_cli_parse_long(cli, "--settle-cycles", arg, &lv))
            return SR_EXIT_USAGE;
        o->so.settle_cycles = (int)(lv < 0 ? -1 : lv > 10000 ? 10000 : lv);
        return SR_CLI_TAKEN;
    case OPT_CYCLES:
        if (!sr_cli_parse_long(cli, "--cycles", arg, &lv))
            return SR_EXIT_USAGE;
        o->so.cycles = (int)(lv < 0 ? 0 : lv > 10000 ? 10000 : lv);
        return SR_CLI_TAKEN;
    case OPT_JOBS:
        if (!sr_cli_parse_long(cli, "--jobs", arg, &lv))
            return SR_EXIT_USAGE;
        o->so.jobs = (int)(lv < 0 ? 0 : lv > 256 ? 256 : lv);
        return SR_CLI_TAKEN;
    default: return SR_CLI_UNKNOWN;
    }
}

/* argv -> options; usage errors exit 2. -1 to go on. */
static int sine_parse(sine_opts *o, int argc, char **argv)
{
    memset(o, 0, sizeof *o);
    sr_cli_init(&o->cli, &prog, argc, argv);
    static const struct option opts[] = {
        SR_CLI_COMMON_LONGOPTS,
        SR_MODAL_LONGOPTS,
        SR_OPT("speed", OPT_SPEED), SR_OPT("kp", OPT_KP), SR_OPT("kd", OPT_KD),
        SR_OPT("amplitudes", OPT_AMPS), SR_OPT("freqs", OPT_FREQS), SR_OPT("range", OPT_RANGE),
        SR_OPT("count", OPT_COUNT), SR_OPT("rate", OPT_RATE), SR_OPT("settle", OPT_SETTLE),
        SR_OPT("settle-cycles", OPT_SETTLE_CYCLES), SR_OPT("cycles", OPT_CYCLES),
        SR_OPT("jobs", OPT_JOBS), SR_OPTS_END};
    o->amps_text = "0.5,10";
    o->f0 = 0.1;
    o->f1 = 20.0;
    o->count = 40;
    sr_full_opts_default(&o->fo);
    o->fo.driver_locked = false;
    o->fo.damped = true;
    o->fo.speed = 4.0; /* §4.3.4 */
    sr_sine_opts_default(&o->so);
    if (!sr_modal_args_init(&o->ma, argc))
        return SR_EXIT_INTERNAL;
    int rc = sr_cli_parse_options(&o->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts, sine_apply, o, -1);
    if (rc != SR_CLI_GO_ON)
        return rc;
    return sr_modal_vehicle_operand(&o->cli, argc, argv, &o->ma, &o->fo);
}

/* Values consistent (amplitudes, frequencies, rate), the model opens, and a
 * 2-DOF model has damping. */
static sr_status sine_check(sine_opts *o, sr_error *err)
{
    sr_status s = sr_modal_parse_amplitudes(o->amps_text, &o->amps, &o->namps, err);
    if (s == SR_OK) {
        if (o->freqs_text) {
            s = sr_modal_parse_list("--freqs", o->freqs_text, 1.0, &o->freqs, &o->nf, err);
        } else if (o->count < 1 || o->count > 100000 || !(o->f0 > 0) || !(o->f1 >= o->f0)) {
            s = sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                             "--range %g,%g / --count %ld: need 0 < F0 <= F1 and 1 <= N", o->f0, o->f1, o->count);
        } else {
            o->nf = (size_t)o->count;
            if (!(o->freqs = malloc(o->nf * sizeof *o->freqs)))
                s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
            else
                sr_sine_logspace(o->f0, o->f1, o->nf, o->freqs);
        }
    }
    if (s == SR_OK) {
        o->so.amplitude = o->amps[0];
        s = sr_sine_check(o->freqs, o->nf, &o->so, err);
    }
    if (s == SR_OK)
        s = sr_modal_target_open(&o->tg, o->ma.linear, o->ma.config, o->ma.sets, o->ma.nsets, &o->fo, err);
    if (s == SR_OK && o->tg.linear && o->tg.pb2.cf == 0 && o->tg.pb2.cr == 0)
        s = sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                         "the undamped 2-DOF model has no steady state under a sinusoid: give "
                         "damping with --set cf=VALUE --set cr=VALUE (N s/m)");
    return s;
}

/* The table of one amplitude and its peaks (stdout, the human summary). */
static void sine_print_amplitude(const sine_opts *o, double amp, const sr_sine_point *p)
{
    size_t nf = o->nf;
    printf("  amplitude %g mm\n", amp * 1e3);
    printf("    %9s %10s %12s %14s%s\n", "freq Hz", "H_b", "H_Zc m/m", "H_phic rad/m",
           o->tg.linear ? "   analytic H_Zc  H_phic" : "");
    double *hb = malloc(3 * nf * sizeof *hb);
    for (size_t k = 0; k < nf; k++) {
        char b[32];
        if (isnan(p[k].hb))
            snprintf(b, sizeof b, "n/a");
        else
            snprintf(b, sizeof b, "%.4g", p[k].hb);
        printf("    %9.4g %10s %12.4g %14.4g", p[k].freq, b, p[k].hzc, p[k].hphic);
        if (o->tg.linear) {
            double complex hz, hp;
            sr_pb2_frf(&o->tg.pb2, p[k].freq, 1.0, &hz, &hp);
            printf("   %13.4g %7.4g", cabs(hz), cabs(hp));
        }
        printf("\n");
        if (hb) {
            hb[k] = p[k].hb;
            hb[nf + k] = p[k].hzc;
            hb[2 * nf + k] = p[k].hphic;
        }
    }
    if (hb) {
        if (o->tg.sys.has_driver)
            print_peaks("H_b", o->freqs, hb, nf);
        print_peaks("H_Zc", o->freqs, hb + nf, nf);
        print_peaks("H_phic", o->freqs, hb + 2 * nf, nf);
    }
    free(hb);
}

static sr_status sine_write_csv(const sine_opts *o, const sr_sine_point *pts, const char *d, sr_error *err)
{
    sr_modal_text t;
    sr_status s = sr_modal_text_open(&t, err);
    if (s)
        return s;
    fprintf(t.f, "# sine-sweep transmissibility (seed eq. 4.3): %s\n"
                 "amplitude_mm,freq_hz,h_b,h_zc_m_per_m,h_phic_rad_per_m,t_measure_s\n",
            o->tg.title);
    for (size_t a = 0; a < o->namps; a++)
        for (size_t k = 0; k < o->nf; k++) {
            const sr_sine_point *p = pts + a * o->nf + k;
            fprintf(t.f, "%g,%.8g,", o->amps[a] * 1e3, p->freq);
            if (isnan(p->hb))
                fprintf(t.f, ",");
            else
                fprintf(t.f, "%.8g,", p->hb);
            fprintf(t.f, "%.8g,%.8g,%.6g\n", p->hzc, p->hphic, p->t_measure);
        }
    return sr_modal_text_commit(&t, d, "sine.csv", err);
}

static sr_status sine_write_plot(const sine_opts *o, const sr_sine_point *pts, const char *d, sr_error *err)
{
    char title[400];
    snprintf(title, sizeof title, "Transmissibility (Fig. 4.15): %s", o->tg.title);
    sr_plot *p = sr_plot_new(title, "frequency (Hz)", "H_b, H_Zc (m/m), H_phic (rad/m)",
                             SR_PLOT_LOGX | SR_PLOT_LOGY);
    double *y = malloc(o->nf * sizeof *y);
    sr_status s;
    if (p && y) {
        for (size_t a = 0; a < o->namps; a++) {
            const sr_sine_point *pp = pts + a * o->nf;
            char label[96];
            for (int q = 0; q < 3; q++) {
                if (q == 0 && !o->tg.sys.has_driver)
                    continue;
                for (size_t k = 0; k < o->nf; k++)
                    y[k] = q == 0 ? pp[k].hb : q == 1 ? pp[k].hzc : pp[k].hphic;
                snprintf(label, sizeof label, "%s, %g mm", q == 0 ? "H_b" : q == 1 ? "H_Zc" : "H_phic",
                         o->amps[a] * 1e3);
                sr_plot_line(p, o->freqs, y, o->nf, label, a == 0 ? SR_PLOT_SOLID : SR_PLOT_DASHED);
            }
        }
        s = sr_modal_plot_commit(p, d, "sine.svg", err);
    } else {
        sr_plot_free(p);
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "plot");
    }
    free(y);
    return s;
}

/* The sweep, the summary (unless -q) and the output folder. */
static sr_status sine_run(sine_opts *o, sr_error *err)
{
    sr_adir *dir = NULL;
    sr_sine_point *pts = NULL;
    sr_status s = SR_OK;
    if (o->cli.output)
        s = sr_adir_begin(o->cli.output, o->cli.force, &dir, err);
    if (s == SR_OK && !(pts = calloc(o->namps * o->nf, sizeof *pts)))
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
    double t_start = sr_monotonic_s();
    for (size_t a = 0; s == SR_OK && a < o->namps; a++) {
        o->so.amplitude = o->amps[a];
        s = sr_sine_sweep(&o->tg.sys, o->freqs, o->nf, &o->so, pts + a * o->nf, err);
    }
    double wall = sr_monotonic_s() - t_start;
    if (s == SR_OK && !o->cli.quiet) {
        printf("sine-sweep transmissibility (seed section 4.3.4, eq. 4.3): %s\n", o->tg.title);
        if (!o->tg.linear)
            printf("  flat ground, speed held at %g m/s by the PD controller (kp %g, kd %g)\n", o->fo.speed,
                   o->fo.kp, o->fo.kd);
        printf("  %zu frequencies %.3g..%.3g Hz x %zu amplitudes; settle >= %g s / %d cycles, "
               "%d cycles measured; %.3g s wall (%.3g s per frequency, %d threads)\n",
               o->nf, o->freqs[0], o->freqs[o->nf - 1], o->namps, o->so.settle, o->so.settle_cycles,
               o->so.cycles, wall, wall / (double)(o->nf * o->namps), o->so.jobs);
        for (size_t a = 0; a < o->namps; a++)
            sine_print_amplitude(o, o->amps[a], pts + a * o->nf);
    }
    if (s == SR_OK && dir) {
        s = sine_write_csv(o, pts, sr_adir_path(dir), err);
        if (s == SR_OK)
            s = sine_write_plot(o, pts, sr_adir_path(dir), err);
        if (s == SR_OK) {
            s = sr_adir_commit(dir, err);
            dir = NULL;
        }
    }
    if (dir)
        sr_adir_abort(dir);
    free(pts);
    return s;
}

int sr_sim_cmd_sine(int argc, char **argv)
{
    sine_opts o;
    int rc = sine_parse(&o, argc, argv);
    if (rc >= 0) {
        sine_free(&o);
        return rc;
    }
    sr_error err;
    sr_error_clear(&err);
    sr_status s = sine_check(&o, &err);
    if (s == SR_OK)
        s = sine_run(&o, &err);
    sine_free(&o);
    if (s != SR_OK) {
        sr_error_print(&err);
        return sr_modal_exit_code(s);
    }
    return SR_EXIT_OK;
}
