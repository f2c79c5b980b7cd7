/* bench/sim_steppers — the measurement behind the default integrator
 * (MODEL.md "choose by measurement"): the §5.2 protocol with every GSL
 * stepper offered and three tolerances; steps, RHS evaluations, wall time,
 * and the error of rms Azb and peak |Azb| against a reference run (rk8pd,
 * rtol 1e-10). */
#include <math.h>
#include <stdio.h>
#include <time.h>
#include <gsl/gsl_errno.h>
#include "snowride/numerics.h"
#include "snowride/proc.h"
#include "snowride/sim.h"
#include "../tests/sim/model/sim_trail.h"
#include "../tests/sim/model/sim_protocol_config.h"
#include "bench_protocol_run.h"

static int one(const sr_vehicle *v, const sr_profile *p, sr_stepper stp, double rtol, double atol, double *rms,
               double *peak, double *wall, sr_sim_stats *st)
{
    sr_sim_config c;
    sim_protocol_config(&c, p, 33.0);
    c.stepper = stp;
    c.rtol = rtol;
    c.atol = atol;
    bench_protocol_result r;
    if (bench_protocol_run(v, &c, st, &r))
        return 1;
    *rms = r.rms;
    *peak = r.peak;
    *wall = r.wall;
    return 0;
}

int main(void)
{
    gsl_set_error_handler_off();
    sr_vehicle *v;
    sr_error err;
    sr_profile p;
    if (sr_vehicle_load_default(&v, &err) || sim_trail_medium(&p, 40.0, 3.0, 1, &err)) {
        sr_error_print(&err);
        return 1;
    }
    double rms0, pk0, w;
    sr_sim_stats st;
    if (one(v, &p, SR_STEP_RK8PD, 1e-10, 1e-12, &rms0, &pk0, &w, &st))
        return 1;
    printf("reference rk8pd rtol 1e-10: rms Azb %.6f, peak %.4f m/s^2, %llu steps, %llu RHS, %.1f ms\n\n", rms0, pk0,
           (unsigned long long)st.steps, (unsigned long long)st.rhs_evals, 1e3 * w);
    printf("%-8s %-6s %8s %9s %9s %12s %12s\n", "stepper", "rtol", "steps", "RHS", "wall ms", "d rms Azb", "d peak Azb");
    const double tols[3] = {1e-3, 1e-4, 1e-6};
    for (int k = 0; k < SR_STEP_COUNT; k++)
        for (int j = 0; j < 3; j++) {
            double rms, pk;
            if (one(v, &p, (sr_stepper)k, tols[j], 1e-6, &rms, &pk, &w, &st))
                continue;
            printf("%-8s %-6.0e %8llu %9llu %9.1f %12.2e %12.2e\n", sr_stepper_name((sr_stepper)k), tols[j],
                   (unsigned long long)st.steps, (unsigned long long)st.rhs_evals, 1e3 * w,
                   fabs(rms - rms0) / rms0, fabs(pk - pk0) / pk0);
        }
    sr_profile_free(&p);
    sr_vehicle_free(v);
    return 0;
}
