/* bench/sim_protocol — the seed's DOE protocol (§5.2: 33 m of a medium
 * trail at 15 m/s under the P controller, IC analysis first) timed beside
 * the seed's figure for the same protocol in ADAMS (about 260 s per run,
 * §5.2); target <= 25 ms median (a ratio of 10^4). Then the full 130 m
 * segment at 15 m/s: simulated time / wall time, target >= 100. Prints
 * steps, RHS evaluations and the ratios. Trail: Table 2.5 mean curve
 * (eq. 2.1), synth seed 1, as tests/sim/model/test_sim_protocol. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <gsl/gsl_errno.h>
#include "snowride/numerics.h"
#include "snowride/proc.h"
#include "snowride/sim.h"
#include "../tests/sim/model/sim_trail.h"
#include "../tests/sim/model/sim_protocol_config.h"
#include "bench_protocol_run.h"

#define ADAMS_S_PER_RUN 260.0  /* §5.2: "the simulation time is kept around 260 s per run" */
#define TARGET_MS 25.0
#define TARGET_RT 100.0
#define REPEATS 21

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int run(const sr_vehicle *v, const sr_profile *p, double dist, double *wall, double *cpu,
               sr_sim_stats *st, double *rms)
{
    sr_sim_config c;
    sim_protocol_config(&c, p, dist);
    bench_protocol_result r;
    if (bench_protocol_run(v, &c, st, &r))
        return 1;
    *wall = r.wall;
    *cpu = r.cpu;
    *rms = r.rms;
    return 0;
}

int main(void)
{
    gsl_set_error_handler_off();
    sr_vehicle *v;
    sr_error err;
    if (sr_vehicle_load_default(&v, &err)) {
        sr_error_print(&err);
        return 1;
    }
    sr_profile p33, p130;
    if (sim_trail_medium(&p33, 40.0, 3.0, 1, &err) || sim_trail_medium(&p130, 137.0, 3.0, 1, &err)) {
        sr_error_print(&err);
        return 1;
    }
    double w[REPEATS], c[REPEATS], rms = 0;
    sr_sim_stats st;
    double load0 = sr_load_average();
    for (int i = 0; i < REPEATS; i++)
        if (run(v, &p33, 33.0, &w[i], &c[i], &st, &rms))
            return 1;
    qsort(w, REPEATS, sizeof w[0], cmp);
    qsort(c, REPEATS, sizeof c[0], cmp);
    double med = w[REPEATS / 2];
    printf("machine load average %.2f (wall times stretch on a busy machine; CPU time does not)\n", load0);
    printf("protocol (seed section 5.2): 33 m at 15 m/s, P controller, IC analysis, 500 Hz output, rkck rtol 1e-3\n");
    printf("  simulated %.3f s, %llu steps, %llu RHS evaluations, rms Azb %.3f m/s^2\n", st.t_end,
           (unsigned long long)st.steps, (unsigned long long)st.rhs_evals, rms);
    printf("  wall: median %.2f ms (min %.2f, max %.2f) over %d runs; CPU median %.2f ms; %.2f us CPU per RHS\n",
           1e3 * med, 1e3 * w[0], 1e3 * w[REPEATS - 1], REPEATS, 1e3 * c[REPEATS / 2],
           1e6 * c[REPEATS / 2] / (double)st.rhs_evals);
    printf("  seed's ADAMS: about %.0f s per run -> ratio %.3g (target 1e4: <= %.0f ms): %s\n", ADAMS_S_PER_RUN,
           ADAMS_S_PER_RUN / med, TARGET_MS, 1e3 * med <= TARGET_MS ? "met" : "NOT met");
    double w130[5], c130[5];
    for (int i = 0; i < 5; i++)
        if (run(v, &p130, 130.0, &w130[i], &c130[i], &st, &rms))
            return 1;
    qsort(w130, 5, sizeof w130[0], cmp);
    qsort(c130, 5, sizeof c130[0], cmp);
    double rt = st.t_end / w130[2];
    printf("full segment: 130 m at 15 m/s: simulated %.3f s, median %.3f s wall (%.3f s CPU) over 5 runs, %llu "
           "steps, %llu RHS, rms Azb %.3f\n",
           st.t_end, w130[2], c130[2], (unsigned long long)st.steps, (unsigned long long)st.rhs_evals, rms);
    printf("  simulated/wall %.0f (CPU: %.0f; target >= %.0f): %s\n", rt, st.t_end / c130[2], TARGET_RT,
           rt >= TARGET_RT ? "met" : "NOT met");
    sr_profile_free(&p33);
    sr_profile_free(&p130);
    sr_vehicle_free(v);
    return 0;
}
