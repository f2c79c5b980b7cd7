/* bench_modal_sine — the full sine sweep of seed §4.3.4 (Fig. 4.15): 40
 * log-spaced frequencies 0.1-20 Hz x 2 amplitudes (0.5 and 10 mm) on the
 * default vehicle held at 4 m/s by the PD controller, with 2 threads and
 * with 1 (the speed-up is the figure of merit of the threading). Target
 * (issue 7): <= 10 s wall on 2 cores. The seed's ADAMS model needed hours
 * per simulated second; the sweep simulates about 2 x 40 x 15 s.
 *
 * usage: bench_modal_sine [--linear]   (--linear: the 2-DOF model instead,
 * also used when the full model is not part of the build) */
#include <gsl/gsl_errno.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "snowride/modal.h"
#include "snowride/proc.h"
#include "snowride/modal_full.h"

#define TARGET_S 10.0

static int sweep(const sr_modal_system *sys, int jobs, double *wall, double *sim_s)
{
    double f[40], amps[2] = {0.0005, 0.010};
    sr_sine_logspace(0.1, 20.0, 40, f);
    sr_sine_opts o;
    sr_sine_opts_default(&o);
    o.jobs = jobs;
    sr_sine_point pts[40];
    sr_error err;
    double t0 = sr_monotonic_s();
    *sim_s = 0;
    for (int a = 0; a < 2; a++) {
        o.amplitude = amps[a];
        if (sr_sine_sweep(sys, f, 40, &o, pts, &err) != SR_OK) {
            sr_error_print(&err);
            return 1;
        }
        for (int k = 0; k < 40; k++)
            *sim_s += pts[k].t_measure + o.cycles / pts[k].freq;
    }
    *wall = sr_monotonic_s() - t0;
    return 0;
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    bool linear = argc > 1 && !strcmp(argv[1], "--linear");
    sr_modal_system sys;
    sr_pb2_params p;
    sr_full_model *fm = NULL;
    sr_error err;
    if (!linear) {
        sr_full_opts fo;
        sr_full_opts_default(&fo);
        fo.driver_locked = false;
        fo.damped = true;
        fo.speed = 4.0;
        if (sr_full_model_new(&fo, &fm, &err) != SR_OK) {
            fprintf(stderr, "bench_modal_sine: full model unavailable (%s); using the 2-DOF model\n",
                    err.what);
            linear = true;
        } else {
            sr_full_model_system(fm, &sys);
        }
    }
    if (linear) {
        sr_pb2_default(&p);
        p.cf = 700;
        p.cr = 900;
        sr_pb2_system(&p, &sys, &err);
    }
    printf("bench_modal_sine: %s\n", sys.name);
    double w2, w1, sim_s;
    if (sweep(&sys, 2, &w2, &sim_s) || sweep(&sys, 1, &w1, &sim_s))
        return 1;
    printf("  sweep 40 frequencies x 2 amplitudes, %.0f s simulated\n", sim_s);
    printf("  2 threads: %.3f s wall, %.4f s per frequency; target %.0f s: ratio %.3f (%s)\n", w2,
           w2 / 80.0, TARGET_S, w2 / TARGET_S, w2 <= TARGET_S ? "met" : "NOT met");
    printf("  1 thread:  %.3f s wall, %.4f s per frequency; speed-up with 2 threads %.2f\n", w1,
           w1 / 80.0, w1 / w2);
    printf("  simulated/wall time (2 threads): %.0f\n", sim_s / w2);
    sr_full_model_free(fm);
    return 0;
}
