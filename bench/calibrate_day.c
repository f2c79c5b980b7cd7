/* calibrate_day.c — benchmark of `snowride-calibrate OUT -o CAL -j 2` with the
 * default parameter set on every run of the embedded test day (the day and
 * its pipeline output made first, not timed). Prints the wall time, the
 * simulations and the time per simulation (from calibrate.json and the
 * program's summary), the ratio to the 60 s target (issue 14), and the
 * estimates against the embedded truth (manifest.json).
 *   bench_calibrate_day [BINDIR] [extra snowride-calibrate options...] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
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
    double t0 = now();
    int rc = system(cmd);
    double wall = now() - t0;
    printf("\nbench_calibrate_day: exit %d, wall %.1f s (target %.0f s, ratio %.2f)\n", rc, wall,
           TARGET_S, wall / TARGET_S);
    snprintf(cmd, sizeof cmd,
             "python3 -c \"import json; d=json.load(open('%s/cal/calibrate.json')); "
             "m=json.load(open('%s/out/day/manifest.json')); "
             "t={c['path']:c['value'] for c in m['truth_vehicle']['changes']}; "
             "print('simulations', d['simulations'], 'runs', len(d['runs']), "
             "'per simulation %%.0f ms wall (2 threads)' %% (1e3*%f/max(1,d['simulations'])/0.5)); "
             "[print('%%-24s %%10.5g  truth %%s  ci95 [%%.4g, %%.4g]%%s' %% (p['path'], p['value'], "
             "t.get(p['path'], '(default)'), p['ci95'][0] if p['ci95'][0] is not None else float('nan'), "
             "p['ci95'][1] if p['ci95'][1] is not None else float('nan'), "
             "'' if p['identifiable'] else '  not identifiable')) for p in d['parameters']]\"",
             dir, dir, wall);
    if (system(cmd) != 0)
        printf("(no calibrate.json)\n");
    printf("outputs kept in %s\n", dir);
    return rc == 0 ? 0 : 1;
}
