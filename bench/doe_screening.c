/* bench_doe_screening — the seed's Phase 0 screening (section 5.3.1): 64 runs
 * of the 2^(9-3) over the section 5.2 protocol (33 m at 15 m/s), on 2
 * threads. Prints wall time, runs per second, the ratio to the 3 s
 * target and to the seed's ADAMS/Insight protocol ("simulation time is kept
 * around 260 s per run", section 5.2).
 * usage: bench_doe_screening [threads]   (default 2) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "snowride/doe_study.h"
#include "snowride/proc.h"
#include "snowride/log.h"

#define TARGET_S 3.0          /* issue 9: the 64-run screening <= 3 s wall on 2 cores */
#define SEED_S_PER_RUN 260.0  /* seed section 5.2 */

int main(int argc, char **argv)
{
    sr_log_init("bench_doe_screening");
    int threads = argc > 1 ? atoi(argv[1]) : 2;
    sr_error e;
    sr_doe_study_opts o;
    sr_doe_study_opts_default(&o);
    sr_vehicle *v = NULL;
    sr_doe_factors fs;
    sr_doe_design d;
    sr_profile trail;
    if (sr_doe_load_vehicle(NULL, NULL, 0, &v, &e) || sr_doe_default_factors(v, &fs, &e) ||
        sr_doe_build_design(&o, &fs, &d, &e) || sr_doe_trail(&o.protocol, &trail, &e)) {
        sr_error_print(&e);
        return 1;
    }
    sr_doe_outcome *out = calloc(d.n, sizeof *out);
    sr_doe_simctx ctx = {.base = v, .fs = &fs, .response = o.response, .protocol = &o.protocol,
                         .trail = &trail};
    size_t nfailed = 0;
    double t0 = sr_monotonic_s();
    sr_status s = sr_doe_run(&d, &fs, sr_doe_sim_eval, &ctx, threads, out, &nfailed, &e);
    double wall = sr_monotonic_s() - t0;
    if (s) {
        sr_error_print(&e);
        return 1;
    }
    double cpu = 0;
    for (size_t i = 0; i < d.n; i++)
        cpu += out[i].seconds;
    printf("doe screening: %s, %zu runs (%zu failed), %d threads\n", d.name, d.n, nfailed,
           threads);
    printf("  wall %.3f s, %.2f runs/s, mean %.3f s per run (thread time)\n", wall,
           (double)d.n / wall, cpu / (double)d.n);
    printf("  target %.1f s: ratio wall/target %.2f (%s)\n", TARGET_S, wall / TARGET_S,
           wall <= TARGET_S ? "met" : "NOT met");
    printf("  seed (ADAMS, %.0f s per run, %.0f s for 64 runs): %.0fx faster\n", SEED_S_PER_RUN,
           SEED_S_PER_RUN * (double)d.n, SEED_S_PER_RUN * (double)d.n / wall);
    free(out);
    sr_profile_free(&trail);
    sr_doe_design_free(&d);
    sr_doe_free_vehicle(v);
    return 0;
}
