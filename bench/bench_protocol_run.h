/* bench_protocol_run.h — one timed run of the §5.2 protocol for the
 * simulation benchmarks: the run under the given configuration, its wall
 * and CPU seconds, and the rms and peak |Azb| (the seat response the DOE
 * optimises, §5.2). Returns 0, or 1 after printing the error. */
#ifndef SNOWRIDE_BENCH_PROTOCOL_RUN_H
#define SNOWRIDE_BENCH_PROTOCOL_RUN_H

#include <math.h>
#include "snowride/numerics.h"
#include "snowride/proc.h"
#include "snowride/sim.h"
#include "../tests/sim/model/sim_protocol_config.h"

typedef struct {
    double wall, cpu;   /* s */
    double rms, peak;   /* m/s², Azb */
} bench_protocol_result;

static inline int bench_protocol_run(const sr_vehicle *v, const sr_sim_config *c, sr_sim_stats *st,
                                     bench_protocol_result *out)
{
    sr_error err;
    double t0 = sr_monotonic_s(), c0 = sr_cpu_s();
    sr_run *r = sim_protocol_run(v, c, "bench", st, &err);
    out->wall = sr_monotonic_s() - t0;
    out->cpu = sr_cpu_s() - c0;
    if (!r) {
        sr_error_print(&err);
        return 1;
    }
    const sr_channel *a = sr_run_find(r, "Azb");
    out->rms = sr_rms(a->data, (size_t)a->n);
    out->peak = fmax(fabs(sr_min(a->data, (size_t)a->n)), sr_max(a->data, (size_t)a->n));
    sr_run_free(r);
    return 0;
}

#endif
