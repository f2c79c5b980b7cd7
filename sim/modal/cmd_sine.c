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

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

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

int sr_sim_cmd_sine(int argc, char **argv)
{
    sr_cli cli;
    sr_cli_init(&cli, &prog, argc, argv);
    struct option opts[] = {SR_CLI_COMMON_LONGOPTS,
                            SR_MODAL_LONGOPTS,
                            {"speed", required_argument, 0, OPT_SPEED},
                            {"kp", required_argument, 0, OPT_KP},
                            {"kd", required_argument, 0, OPT_KD},
                            {"amplitudes", required_argument, 0, OPT_AMPS},
                            {"freqs", required_argument, 0, OPT_FREQS},
                            {"range", required_argument, 0, OPT_RANGE},
                            {"count", required_argument, 0, OPT_COUNT},
                            {"rate", required_argument, 0, OPT_RATE},
                            {"settle", required_argument, 0, OPT_SETTLE},
                            {"settle-cycles", required_argument, 0, OPT_SETTLE_CYCLES},
                            {"cycles", required_argument, 0, OPT_CYCLES},
                            {"jobs", required_argument, 0, OPT_JOBS},
                            {0, 0, 0, 0}};
    const char *amps_text = "0.5,10", *freqs_text = NULL;
    double f0 = 0.1, f1 = 20.0;
    long count = 40, lv;
    sr_full_opts fo;
    sr_full_opts_default(&fo);
    fo.driver_locked = false;
    fo.damped = true;
    fo.speed = 4.0;     /* §4.3.4 */
    sr_sine_opts so;
    sr_sine_opts_default(&so);
    sr_modal_args ma;
    if (!sr_modal_args_init(&ma, argc))
        return SR_EXIT_INTERNAL;
    int c, rc = -1;
    while (rc < 0 && (c = sr_cli_next_option(&cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts,
                                             &rc)) != SR_CLI_END) {
        if (c == SR_CLI_STOP)
            break;
        if (sr_modal_args_option(&cli, c, optarg, &ma, &fo, &rc))
            continue;
        bool ok = true;
        switch (c) {
        case OPT_SPEED: ok = sr_cli_parse_double(&cli, "--speed", optarg, &fo.speed); break;
        case OPT_KP: ok = sr_cli_parse_double(&cli, "--kp", optarg, &fo.kp); break;
        case OPT_KD: ok = sr_cli_parse_double(&cli, "--kd", optarg, &fo.kd); break;
        case OPT_AMPS: amps_text = optarg; break;
        case OPT_FREQS: freqs_text = optarg; break;
        case OPT_RANGE: ok = sr_cli_parse_pair(&cli, "--range", optarg, &f0, &f1); break;
        case OPT_COUNT: ok = sr_cli_parse_long(&cli, "--count", optarg, &count); break;
        case OPT_RATE: ok = sr_cli_parse_double(&cli, "--rate", optarg, &so.rate); break;
        case OPT_SETTLE: ok = sr_cli_parse_double(&cli, "--settle", optarg, &so.settle); break;
        case OPT_SETTLE_CYCLES:
            ok = sr_cli_parse_long(&cli, "--settle-cycles", optarg, &lv);
            so.settle_cycles = (int)(lv < 0 ? -1 : lv > 10000 ? 10000 : lv);
            break;
        case OPT_CYCLES:
            ok = sr_cli_parse_long(&cli, "--cycles", optarg, &lv);
            so.cycles = (int)(lv < 0 ? 0 : lv > 10000 ? 10000 : lv);
            break;
        case OPT_JOBS:
            ok = sr_cli_parse_long(&cli, "--jobs", optarg, &lv);
            so.jobs = (int)(lv < 0 ? 0 : lv > 256 ? 256 : lv);
            break;
        default: rc = sr_cli_usage_error(&cli, NULL); break;
        }
        if (!ok)
            rc = SR_EXIT_USAGE;
    }
    if (rc >= 0) {
        sr_modal_args_free(&ma);
        return rc;
    }
    sr_cli_finish(&cli);
    if (optind + 1 < argc || (ma.linear && optind < argc)) {
        sr_modal_args_free(&ma);
        return sr_cli_usage_error(&cli, "at most one vehicle file, none with --linear");
    }
    fo.vehicle = optind < argc ? argv[optind] : NULL;

    sr_error err;
    sr_error_clear(&err);
    double *amps = NULL, *freqs = NULL;
    size_t namps = 0, nf = 0;
    sr_sine_point *pts = NULL;
    sr_modal_target tg;
    memset(&tg, 0, sizeof tg);
    sr_adir *dir = NULL;
    sr_status s = sr_modal_parse_amplitudes(amps_text, &amps, &namps, &err);
    if (s == SR_OK) {
        if (freqs_text) {
            s = sr_modal_parse_list("--freqs", freqs_text, 1.0, &freqs, &nf, &err);
        } else if (count < 1 || count > 100000 || !(f0 > 0) || !(f1 >= f0)) {
            s = sr_error_set(&err, SR_E_RANGE, NULL, -1, -1,
                             "--range %g,%g / --count %ld: need 0 < F0 <= F1 and 1 <= N", f0, f1,
                             count);
        } else {
            nf = (size_t)count;
            freqs = malloc(nf * sizeof *freqs);
            if (!freqs)
                s = sr_error_set(&err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
            else
                sr_sine_logspace(f0, f1, nf, freqs);
        }
    }
    if (s == SR_OK) {
        so.amplitude = amps[0];
        s = sr_sine_check(freqs, nf, &so, &err);
    }
    if (s == SR_OK)
        s = sr_modal_target_open(&tg, ma.linear, ma.config, ma.sets, ma.nsets, &fo, &err);
    if (s == SR_OK && tg.linear && tg.pb2.cf == 0 && tg.pb2.cr == 0)
        s = sr_error_set(&err, SR_E_RANGE, NULL, -1, -1,
                         "the undamped 2-DOF model has no steady state under a sinusoid: give "
                         "damping with --set cf=VALUE --set cr=VALUE (N s/m)");
    if (s == SR_OK && cli.output)
        s = sr_adir_begin(cli.output, cli.force, &dir, &err);
    if (s == SR_OK && !(pts = calloc(namps * nf, sizeof *pts)))
        s = sr_error_set(&err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
    double t_start = wall_now();
    for (size_t a = 0; s == SR_OK && a < namps; a++) {
        so.amplitude = amps[a];
        s = sr_sine_sweep(&tg.sys, freqs, nf, &so, pts + a * nf, &err);
    }
    double wall = wall_now() - t_start;
    if (s == SR_OK) {
        printf("sine-sweep transmissibility (seed section 4.3.4, eq. 4.3): %s\n", tg.title);
        if (!tg.linear)
            printf("  flat ground, speed held at %g m/s by the PD controller (kp %g, kd %g)\n",
                   fo.speed, fo.kp, fo.kd);
        printf("  %zu frequencies %.3g..%.3g Hz x %zu amplitudes; settle >= %g s / %d cycles, "
               "%d cycles measured; %.3g s wall (%.3g s per frequency, %d threads)\n",
               nf, freqs[0], freqs[nf - 1], namps, so.settle, so.settle_cycles, so.cycles, wall,
               wall / (double)(nf * namps), so.jobs);
        for (size_t a = 0; a < namps; a++) {
            const sr_sine_point *p = pts + a * nf;
            printf("  amplitude %g mm\n", amps[a] * 1e3);
            printf("    %9s %10s %12s %14s%s\n", "freq Hz", "H_b", "H_Zc m/m", "H_phic rad/m",
                   tg.linear ? "   analytic H_Zc  H_phic" : "");
            double *hb = malloc(3 * nf * sizeof *hb);
            for (size_t k = 0; k < nf; k++) {
                char b[32];
                if (isnan(p[k].hb))
                    snprintf(b, sizeof b, "n/a");
                else
                    snprintf(b, sizeof b, "%.4g", p[k].hb);
                printf("    %9.4g %10s %12.4g %14.4g", p[k].freq, b, p[k].hzc, p[k].hphic);
                if (tg.linear) {
                    double complex hz, hp;
                    sr_pb2_frf(&tg.pb2, p[k].freq, 1.0, &hz, &hp);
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
                if (tg.sys.has_driver)
                    print_peaks("H_b", freqs, hb, nf);
                print_peaks("H_Zc", freqs, hb + nf, nf);
                print_peaks("H_phic", freqs, hb + 2 * nf, nf);
            }
            free(hb);
        }
    }
    if (s == SR_OK && dir) {
        const char *d = sr_adir_path(dir);
        sr_modal_text t;
        s = sr_modal_text_open(&t, &err);
        if (s == SR_OK) {
            fprintf(t.f, "# sine-sweep transmissibility (seed eq. 4.3): %s\n"
                         "amplitude_mm,freq_hz,h_b,h_zc_m_per_m,h_phic_rad_per_m,t_measure_s\n",
                    tg.title);
            for (size_t a = 0; a < namps; a++)
                for (size_t k = 0; k < nf; k++) {
                    const sr_sine_point *p = pts + a * nf + k;
                    fprintf(t.f, "%g,%.8g,", amps[a] * 1e3, p->freq);
                    if (isnan(p->hb))
                        fprintf(t.f, ",");
                    else
                        fprintf(t.f, "%.8g,", p->hb);
                    fprintf(t.f, "%.8g,%.8g,%.6g\n", p->hzc, p->hphic, p->t_measure);
                }
            s = sr_modal_text_commit(&t, d, "sine.csv", &err);
        }
        if (s == SR_OK) {
            char title[400];
            snprintf(title, sizeof title, "Transmissibility (Fig. 4.15): %s", tg.title);
            sr_plot *p = sr_plot_new(title, "frequency (Hz)", "H_b, H_Zc (m/m), H_phic (rad/m)",
                                     SR_PLOT_LOGX | SR_PLOT_LOGY);
            double *y = malloc(nf * sizeof *y);
            if (p && y) {
                for (size_t a = 0; a < namps; a++) {
                    const sr_sine_point *pp = pts + a * nf;
                    char label[96];
                    for (int q = 0; q < 3; q++) {
                        if (q == 0 && !tg.sys.has_driver)
                            continue;
                        for (size_t k = 0; k < nf; k++)
                            y[k] = q == 0 ? pp[k].hb : q == 1 ? pp[k].hzc : pp[k].hphic;
                        snprintf(label, sizeof label, "%s, %g mm",
                                 q == 0 ? "H_b" : q == 1 ? "H_Zc" : "H_phic", amps[a] * 1e3);
                        sr_plot_line(p, freqs, y, nf, label,
                                     a == 0 ? SR_PLOT_SOLID : SR_PLOT_DASHED);
                    }
                }
                s = sr_modal_plot_commit(p, d, "sine.svg", &err);
            } else {
                sr_plot_free(p);
                s = sr_error_set(&err, SR_E_NOMEM, NULL, -1, -1, "plot");
            }
            free(y);
        }
        if (s == SR_OK) {
            s = sr_adir_commit(dir, &err);
            dir = NULL;
        }
    }
    if (dir)
        sr_adir_abort(dir);
    free(pts);
    free(amps);
    free(freqs);
    sr_modal_args_free(&ma);
    sr_modal_target_close(&tg);
    if (s != SR_OK) {
        sr_error_print(&err);
        return sr_modal_exit_code(s);
    }
    return SR_EXIT_OK;
}
