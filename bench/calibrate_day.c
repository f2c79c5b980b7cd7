/* calibrate_day.c — benchmark of `snowride-calibrate OUT -o CAL -j 2` with the
 * default parameter set on every run of the embedded test day (the day and
 * its pipeline output made first, not timed). Prints the wall time, the
 * simulations and the time per simulation (from calibrate.json and the
 * program's summary), the ratio to the 60 s target (issue 14), and the
 * estimates against the embedded truth (manifest.json). The machine is
 * shared: the load average before and after and the CPU time the program
 * used (its children's rusage) are printed too, with CPU / 2 as the wall
 * time it would take on two otherwise idle cores.
 *   bench_calibrate_day [BINDIR] [extra snowride-calibrate options...] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "snowride/fsutil.h"

#define TARGET_S 60.0

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    const char *bin = argc > 1 ? argv[1] : SR_BENCH_BIN_DIR;
    char extra[2048] = "";
    for (int i = 2; i < argc; i++) {
        strncat(extra, " ", sizeof extra - strlen(extra) - 1);
        strncat(extra, argv[i], sizeof extra - strlen(extra) - 1);
    }
    char dir[] = "/tmp/snowride-bench-calibrate-XXXXXX";
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "%s/snowride-pipeline %s/out -q > /dev/null 2>&1", bin, dir);
    printf("preparing the embedded day and its pipeline output in %s ...\n", dir);
    fflush(stdout);
    if (system(cmd) != 0)
        printf("(the pipeline reported failed units; calibrate needs only runs/ and profiles/)\n");
    snprintf(cmd, sizeof cmd, "%s/snowride-calibrate %s/out -o %s/cal -j 2%s", bin, dir, dir, extra);
    printf("%s\n", cmd);
    fflush(stdout);
    double la0[3] = {0, 0, 0}, la1[3] = {0, 0, 0};
    getloadavg(la0, 3);
    struct rusage ru0, ru1;
    getrusage(RUSAGE_CHILDREN, &ru0);
    double t0 = now();
    int rc = system(cmd);
    double wall = now() - t0;
    getrusage(RUSAGE_CHILDREN, &ru1);
    getloadavg(la1, 3);
    double cpu = (double)(ru1.ru_utime.tv_sec - ru0.ru_utime.tv_sec) +
                 1e-6 * (double)(ru1.ru_utime.tv_usec - ru0.ru_utime.tv_usec) +
                 (double)(ru1.ru_stime.tv_sec - ru0.ru_stime.tv_sec) +
                 1e-6 * (double)(ru1.ru_stime.tv_usec - ru0.ru_stime.tv_usec);
    printf("\nbench_calibrate_day: exit %d, wall %.1f s (target %.0f s, ratio %.2f), load average "
           "%.1f before, %.1f after\n", rc, wall, TARGET_S, wall / TARGET_S, la0[0], la1[0]);
    printf("CPU %.1f s: on 2 idle cores %.1f s wall (ratio to target %.2f)\n", cpu, cpu / 2,
           cpu / 2 / TARGET_S);
    snprintf(cmd, sizeof cmd,
             "python3 -c \"import json; d=json.load(open('%s/cal/calibrate.json')); "
             "m=json.load(open('%s/out/day/manifest.json')); "
             "t={c['path']:c['value'] for c in m['truth_vehicle']['changes']}; "
             "print('simulations', d['simulations'], 'runs', len(d['runs']), "
             "'difference Jacobians', d['jacobians_fd'], 'Broyden updates', d['jacobians_broyden'], "
             "'per simulation %%.1f ms CPU' %% (1e3*%f/max(1,d['simulations'])), "
             "'chi2', d['chi2_start'], '->', d['chi2_end'], d['stop']); "
             "[print('%%-24s %%10.5g  truth %%s  ci95 [%%.4g, %%.4g]%%s' %% (p['path'], p['value'], "
             "t.get(p['path'], '(default)'), p['ci95'][0] if p['ci95'][0] is not None else float('nan'), "
             "p['ci95'][1] if p['ci95'][1] is not None else float('nan'), "
             "'' if p['identifiable'] else '  not identifiable')) for p in d['parameters']]\"",
             dir, dir, cpu);
    if (system(cmd) != 0)
        printf("(no calibrate.json)\n");
    printf("outputs kept in %s\n", dir);
    return rc == 0 ? 0 : 1;
}
