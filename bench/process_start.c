/* bench/process_start — what a user pays to start a program (issue 12 item 3).
 *
 * 1. `snowride-sim --version` as a whole process (posix_spawn + wait), beside
 *    an empty C program on the same machine (the floor: fork/exec/exit of
 *    this VM). Target <= 3 ms median.
 * 2. The seed's §5.2 protocol (33 m of a Table 2.5 mean-curve trail at 15 m/s,
 *    P controller, IC analysis; tests/sim/model/sim_protocol_config.h) as a
 *    whole process, `snowride-sim run TRAIL --speed 15 ... -o DIR --force`,
 *    reading the trail file and writing the run store, beside the same run
 *    in-process (sr_sim_run, no I/O). Target <= 25 ms median as a process,
 *    i.e. >= 10^4 x the seed's ADAMS (about 260 s per run, §5.2).
 * Prints each median with its min and max, the shared objects each program
 * maps (ldd), and the ratios. */
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <gsl/gsl_errno.h>
#include "snowride/datapath.h"
#include "snowride/proc.h"
#include "snowride/fsutil.h"
#include "snowride/numerics.h"
#include "snowride/sim.h"
#include "../tests/sim/model/sim_protocol_config.h"
#include "../tests/sim/model/sim_trail.h"

#define ADAMS_S_PER_RUN 260.0 /* §5.2: "the simulation time is kept around 260 s per run" */
#define TARGET_VERSION_MS 3.0
#define TARGET_RUN_MS 25.0
#define N_VERSION 201
#define N_RUN 31

extern char **environ;

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* CPU seconds (user + system) of the last child waited for: on a busy
 * machine wall times stretch, the CPU a process needs does not. */
static double last_cpu;

/* Run argv once with stdout and stderr on /dev/null; wall seconds, or -1. */
static double spawn_once(char *const *argv)
{
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    double t0 = sr_monotonic_s();
    pid_t pid;
    int rc = posix_spawn(&pid, argv[0], &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0)
        return -1;
    int status;
    struct rusage ru;
    if (wait4(pid, &status, 0, &ru) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return -1;
    double wall = sr_monotonic_s() - t0;
    last_cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
               (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
    return wall;
}

/* Median (and min, max) of n spawns of argv in ms, and the median CPU ms in
 * out[3]; false if one failed. */
static bool time_spawns(char *const *argv, int n, double out[4])
{
    double *t = malloc(2 * (size_t)n * sizeof *t), *c = t + n;
    if (!t)
        return false;
    spawn_once(argv); /* warm the page cache */
    for (int i = 0; i < n; i++) {
        if ((t[i] = spawn_once(argv)) < 0) {
            fprintf(stderr, "bench: '%s' failed\n", argv[0]);
            free(t);
            return false;
        }
        c[i] = last_cpu;
    }
    qsort(t, (size_t)n, sizeof *t, cmp);
    qsort(c, (size_t)n, sizeof *c, cmp);
    out[0] = 1e3 * t[n / 2], out[1] = 1e3 * t[0], out[2] = 1e3 * t[n - 1], out[3] = 1e3 * c[n / 2];
    free(t);
    return true;
}

static int shared_objects(const char *prog)
{
    char cmd[4400];
    snprintf(cmd, sizeof cmd, "ldd '%s' 2>/dev/null | wc -l", prog);
    FILE *f = popen(cmd, "r");
    int n = -1;
    if (f) {
        if (fscanf(f, "%d", &n) != 1)
            n = -1;
        pclose(f);
    }
    return n;
}

static double in_process_ms(const sr_vehicle *v, const sr_profile *trail, double *t_end)
{
    double t[N_RUN];
    for (int i = 0; i < N_RUN; i++) {
        sr_sim_config c;
        sim_protocol_config(&c, trail, 33.0);
        sr_error err;
        sr_sim_stats st;
        double t0 = sr_monotonic_s();
        sr_run *r = sim_protocol_run(v, &c, "bench", &st, &err);
        t[i] = sr_monotonic_s() - t0;
        if (!r) {
            sr_error_print(&err);
            return NAN;
        }
        *t_end = st.t_end;
        sr_run_free(r);
    }
    qsort(t, N_RUN, sizeof t[0], cmp);
    return 1e3 * t[N_RUN / 2];
}

int main(void)
{
    gsl_set_error_handler_off();
    char prefix[4096], sim[4200], empty[4200];
    sr_error err;
    if (sr_prefix_dir(prefix, sizeof prefix, &err)) {
        sr_error_print(&err);
        return 1;
    }
    snprintf(sim, sizeof sim, "%s/bin/snowride-sim", prefix);
    char tmp[] = "/tmp/snowride-bench-start-XXXXXX";
    if (!mkdtemp(tmp))
        return 1;
    /* The floor: an empty program (a copy of /bin/true is not empty: it is a
     * coreutils binary). Built here with the system compiler. */
    snprintf(empty, sizeof empty, "%s/empty", tmp);
    char cc[4600];
    snprintf(cc, sizeof cc, "printf 'int main(void){return 0;}\\n' | cc -O2 -x c - -o '%s'", empty);
    bool have_empty = system(cc) == 0;

    sr_profile trail;
    sr_vehicle *v = NULL;
    char trail_path[4400], out_path[4400];
    snprintf(trail_path, sizeof trail_path, "%s/trail.csv", tmp);
    snprintf(out_path, sizeof out_path, "%s/run", tmp);
    if (sim_trail_medium(&trail, 40.0, 3.0, 1, &err) || sr_profile_write(trail_path, &trail, true, &err) ||
        sr_vehicle_load_default(&v, &err)) {
        sr_error_print(&err);
        return 1;
    }

    double ver[4], floor_ms[4] = {NAN, NAN, NAN, NAN}, proc[4];
    char *ver_argv[] = {sim, "--version", NULL};
    char *empty_argv[] = {empty, NULL};
    char *run_argv[] = {sim, "run", trail_path, "--speed", "15", "--kp", "500", "--x-start", "3",
                        "--distance", "33", "-q", "--force", "-o", out_path, NULL};
    if (!time_spawns(ver_argv, N_VERSION, ver) || (have_empty && !time_spawns(empty_argv, N_VERSION, floor_ms)) ||
        !time_spawns(run_argv, N_RUN, proc))
        return 1;
    double t_end = NAN;
    double inproc = in_process_ms(v, &trail, &t_end);

    double load[3] = {NAN, NAN, NAN};
    if (getloadavg(load, 3) < 1)
        load[0] = NAN;
    printf("machine load average %.2f (wall times stretch on a busy machine)\n", load[0]);
    printf("snowride-sim maps %d shared objects (ldd)\n", shared_objects(sim));
    printf("empty C program (the machine's floor): median %.2f ms (min %.2f, max %.2f; CPU %.2f ms) over %d runs\n",
           floor_ms[0], floor_ms[1], floor_ms[2], floor_ms[3], N_VERSION);
    printf("snowride-sim --version: median %.2f ms (min %.2f, max %.2f; CPU %.2f ms) over %d runs; target <= %.0f ms: "
           "%s\n",
           ver[0], ver[1], ver[2], ver[3], N_VERSION, TARGET_VERSION_MS, ver[0] <= TARGET_VERSION_MS ? "met" : "NOT met");
    printf("protocol (§5.2: 33 m at 15 m/s, simulated %.3f s):\n", t_end);
    printf("  in-process sr_sim_run:      median %.2f ms over %d runs\n", inproc, N_RUN);
    printf("  process `snowride-sim run`: median %.2f ms (min %.2f, max %.2f; CPU %.2f ms) over %d runs, trail "
           "read and run store written; process overhead %.2f ms\n",
           proc[0], proc[1], proc[2], proc[3], N_RUN, proc[0] - inproc);
    printf("  seed's ADAMS: about %.0f s per run -> ratio %.3g as a process (target >= 1e4, i.e. <= %.0f ms): %s\n",
           ADAMS_S_PER_RUN, ADAMS_S_PER_RUN / (1e-3 * proc[0]), TARGET_RUN_MS,
           proc[0] <= TARGET_RUN_MS ? "met" : "NOT met");

    char rm[4400];
    snprintf(rm, sizeof rm, "rm -rf '%s'", tmp);
    if (system(rm) != 0)
        fprintf(stderr, "bench: could not remove %s\n", tmp);
    sr_profile_free(&trail);
    sr_vehicle_free(v);
    return 0;
}
