/* test_modal_pb2_dynamics.c — the impulse (§4.3.3, eq. 4.2) and sine
 * (§4.3.4, eq. 4.3) procedures run on the 2-DOF model of eq. 4.1 integrated
 * in time, checked against its linear theory: impulse peak frequencies within
 * 3 % of the undamped natural frequencies (the seed's own procedure is within
 * 2.5 % on average, Table 4.8), sine transmissibility within 5 % of the
 * analytic FRF away from resonances (issue 7). */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/modal.h"
#include "testlib.h"

/* Tolerances named by the issue. */
#define IMPULSE_FREQ_TOL 0.03   /* vs linear theory */
#define SINE_TOL 0.05           /* vs the analytic FRF, away from resonances */
/* "Away from resonances": farther than 25 % from either natural frequency. */
#define RESONANCE_BAND 0.25
/* k^2/(ab) = 1 puts the modes 0.225 Hz apart, inside the main lobe of the
 * 5 s Hamming window (+-0.4 Hz): the peaks merge and pull apart. The seed's
 * own procedure is off by -2.4 and -3.4 % on this row (Table 4.8); ours by
 * about 3.5 %. A 20 s record separates them (checked within 1 %). */
#define MERGED_PEAKS_TOL 0.05
#define LONG_RECORD_TOL 0.01

static void impulse_checks(const char *cfg, double tol, double duration)
{
    sr_pb2_params p;
    sr_pb2_modes m;
    sr_error err;
    sr_modal_system sys;
    sr_pb2_config(cfg, &p, &err);
    sr_pb2_modes_solve(&p, &m, &err);
    SR_CHECK(sr_pb2_system(&p, &sys, &err) == SR_OK, "2-DOF system %s", cfg);
    sr_impulse_opts o;
    sr_impulse_opts_default(&o);
    o.duration = duration;
    sr_impulse_result rb, rp;
    SR_CHECK(sr_impulse_run(&sys, &o, 0.010, +1.0, &rb, &err) == SR_OK, "bounce impulse %s: %s", cfg, err.what);
    SR_CHECK(sr_impulse_run(&sys, &o, 0.010, -1.0, &rp, &err) == SR_OK, "pitch impulse %s: %s", cfg, err.what);
    char what[96];
    snprintf(what, sizeof what, "%s (%g s) impulse bounce peak vs theory %.4f Hz", cfg, duration, m.mode[0].freq);
    sr_check_rel(what, rb.peak_freq, m.mode[0].freq, tol, "named tolerance");
    snprintf(what, sizeof what, "%s (%g s) impulse pitch peak vs theory %.4f Hz", cfg, duration, m.mode[1].freq);
    sr_check_rel(what, rp.peak_freq, m.mode[1].freq, tol, "named tolerance");
    printf("  %s (%g s): bounce %.4f Hz (theory %.4f, %+.2f %%) shape %.4g (theory %.4g); pitch %.4f Hz (theory %.4f, %+.2f %%) shape %.4g (theory %.4g)\n",
           cfg, duration, rb.peak_freq, m.mode[0].freq, 100 * (rb.peak_freq / m.mode[0].freq - 1), rb.peak_shape,
           m.mode[0].shape, rp.peak_freq, m.mode[1].freq, 100 * (rp.peak_freq / m.mode[1].freq - 1),
           rp.peak_shape, m.mode[1].shape);
    if (!strcmp(cfg, "original") && duration == 5.0) {
        /* Seed: mode shapes agree within 0.44 % / 2.9 % on this coupled configuration;
         * ours from the FRF ratio within 10 %. */
        sr_check_rel("original bounce shape from FRF ratio", rb.peak_shape, m.mode[0].shape, 0.10,
                     "coupled configuration: the seed's procedure is within 3 % (Table 4.8)");
        sr_check_rel("original pitch shape from FRF ratio", rp.peak_shape, m.mode[1].shape, 0.10,
                     "coupled configuration");
        /* Linearity: 0.2 mm and 55 mm give the same peaks (the model is linear). */
        sr_impulse_result small, big;
        sr_impulse_run(&sys, &o, 0.0002, +1.0, &small, &err);
        sr_impulse_run(&sys, &o, 0.055, +1.0, &big, &err);
        sr_check_rel("linearity 0.2 vs 55 mm peak", small.peak_freq, big.peak_freq, 1e-6,
                     "linear model: the FRF is amplitude independent");
        sr_check_rel("linearity of the response peak", big.peak_zc / small.peak_zc, 275.0, 1e-4,
                     "response scales with the input");
        sr_impulse_result_free(&small);
        sr_impulse_result_free(&big);
    }
    sr_impulse_result_free(&rb);
    sr_impulse_result_free(&rp);
}

int main(void)
{
    sr_test_begin("modal_pb2_dynamics");
    gsl_set_error_handler_off();
    sr_error err;

    /* The pulse: a smoothed 1 ms triangle of area A w / 2, kept by the box
     * samples. */
    sr_modal_excitation e = {.kind = SR_EXC_IMPULSE, .amplitude = 0.01, .rear_sign = -1,
                             .t0 = 0.1, .width = 0.001};
    double area = 0;
    for (int k = 0; k < 200; k++)
        area += sr_modal_ground_sample(&e, k * 0.001, 0.001) * 0.001;
    sr_check_rel("pulse area", area, 0.01 * 0.001 / 2, 1e-12, "each cubic STEP averages 1/2");
    double zr, zf;
    sr_modal_ground(&e, 0.1, 1, &zr, NULL, NULL);
    sr_modal_ground(&e, 0.1, 0, &zf, NULL, NULL);
    SR_CHECK(zf == 0.01 && zr == -0.01, "peak at t0, rear out of phase (%g, %g)", zf, zr);

    impulse_checks("original", IMPULSE_FREQ_TOL, 5.0);
    impulse_checks("a125", IMPULSE_FREQ_TOL, 5.0);
    impulse_checks("k2ab1", MERGED_PEAKS_TOL, 5.0);
    impulse_checks("k2ab1", LONG_RECORD_TOL, 20.0);
    {
        /* Uncoupled: the bounce peak has no pitch at all, reported as an
         * infinite shape, not a huge number (Table 4.8's 5.82E6). */
        sr_pb2_params pu;
        sr_pb2_config("uncoupled", &pu, &err);
        sr_modal_system su;
        sr_pb2_system(&pu, &su, &err);
        sr_impulse_opts ou;
        sr_impulse_opts_default(&ou);
        sr_impulse_result ru;
        SR_CHECK(sr_impulse_run(&su, &ou, 0.01, 1, &ru, &err) == SR_OK, "uncoupled impulse");
        SR_CHECK(ru.peak_kind == SR_SHAPE_INFINITE, "uncoupled bounce shape infinite (%g)", ru.peak_shape);
        sr_impulse_result_free(&ru);
    }

    /* Sine: Table 4.5 with viscous damping at the contacts (zeta ~ 0.15-0.2)
     * so a steady state exists. */
    sr_pb2_params p;
    sr_pb2_default(&p);
    p.cf = 700;
    p.cr = 900;
    sr_pb2_modes m;
    sr_pb2_modes_solve(&p, &m, &err);
    sr_modal_system sys;
    sr_pb2_system(&p, &sys, &err);
    double f[40];
    sr_sine_logspace(0.1, 20, 40, f);
    sr_sine_opts so;
    sr_sine_opts_default(&so);
    so.amplitude = 0.0005;
    sr_sine_point pt[40];
    SR_CHECK(sr_sine_sweep(&sys, f, 40, &so, pt, &err) == SR_OK, "sine sweep: %s", err.what);
    double worst = 0;
    int checked = 0;
    for (int k = 0; k < 40; k++) {
        double complex hz, hp;
        sr_pb2_frf(&p, f[k], 1.0, &hz, &hp);
        bool near = false;
        for (int j = 0; j < 2; j++)
            near |= fabs(f[k] / m.mode[j].freq - 1) < RESONANCE_BAND;
        double ez = pt[k].hzc / cabs(hz) - 1, ep = pt[k].hphic / cabs(hp) - 1;
        if (!near) {
            worst = fmax(worst, fmax(fabs(ez), fabs(ep)));
            checked++;
        }
    }
    printf("  sine: %d frequencies away from resonance, worst deviation %.3g %%\n", checked, 100 * worst);
    SR_CHECK(checked >= 30, "enough frequencies checked (%d)", checked);
    SR_CHECK(worst < SINE_TOL, "sine transmissibility within 5 %% of the analytic FRF (worst %.3g %%)", 100 * worst);
    /* And at resonance too it should be close (the model is linear). */
    double worst_all = 0;
    for (int k = 0; k < 40; k++) {
        double complex hz, hp;
        sr_pb2_frf(&p, f[k], 1.0, &hz, &hp);
        worst_all = fmax(worst_all, fabs(pt[k].hzc / cabs(hz) - 1));
    }
    printf("  sine: worst H_Zc deviation over all 40 frequencies %.3g %%\n", 100 * worst_all);

    /* Bad inputs. */
    SR_CHECK(sr_sine_check(f, 0, &so, &err) == SR_E_RANGE, "empty list: %s", err.what);
    double hi = 300;
    SR_CHECK(sr_sine_check(&hi, 1, &so, &err) == SR_E_RANGE && strstr(err.what, "half the output rate"),
             "above rate/2: %s", err.what);
    so.amplitude = 0;
    SR_CHECK(sr_sine_check(f, 40, &so, &err) == SR_E_RANGE, "amplitude 0: %s", err.what);
    sr_impulse_opts io;
    sr_impulse_opts_default(&io);
    sr_impulse_result r;
    SR_CHECK(sr_impulse_run(&sys, &io, -0.01, 1, &r, &err) == SR_E_RANGE, "impulse amplitude < 0: %s", err.what);
    return sr_test_end();
}
