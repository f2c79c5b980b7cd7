/* spectral_process.c — benchmark (issue 16, item 6): the PSD of a 10^7-sample
 * run-store channel (N 2048, 75 %, Hann) as whole processes,
 * `snowride-spectral psd --run R --channel Azs ...` against a Python script
 * that reads the same WAV with soundfile and calls scipy.signal.welch
 * (spectral_process_peer.py; target >= 5x), best of 3 wall times each; and
 * in process, sr_welch_psd against FFTW's own time for the same transforms
 * (the same plan kind, FFTW_ESTIMATE r2c of 2048, executed on every segment
 * after a copy of the segment into the plan's input; target within 1.3x).
 * The in-process pair is timed REPEAT_IN times, alternating which goes
 * first, best of each, in wall and in CPU time, with a verdict on each:
 * on a quiet machine the two agree; on the shared 2-core machine at load
 * 10-20 a wall time is mostly other people's work, the CPU time is not.
 * sr_welch_psd's time includes making its engine (plan, window) and the
 * checks of the input; the FFTW loop's plan is made outside the clock.
 * Prints every figure and ratio, the load average, and the largest
 * relative difference between the two PSD files.
 * Usage: bench_spectral_process [n [in-process]] (n default 10000000; a
 * second argument "in-process" skips the whole-process pair). */
#include <fftw3.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "snowride/runstore.h"
#include "snowride/welch.h"

#define REPEAT 3
#define REPEAT_IN 5
#define NPERSEG 2048
#define TARGET_IN 1.3

static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double now(void)
{
    return clock_s(CLOCK_MONOTONIC);
}

/* Best wall and CPU seconds over the repetitions. */
typedef struct {
    double wall, cpu;
} best_time;

static void best_update(best_time *b, double wall0, double cpu0)
{
    b->wall = fmin(b->wall, now() - wall0);
    b->cpu = fmin(b->cpu, clock_s(CLOCK_PROCESS_CPUTIME_ID) - cpu0);
}

static double best_of(const char *cmd)
{
    double best = INFINITY;
    for (int r = 0; r < REPEAT; r++) {
        double t = now();
        if (system(cmd) != 0)
            return NAN;
        best = fmin(best, now() - t);
    }
    return best;
}

/* Largest relative difference of the psd columns of two CSV files. */
static double compare(const char *a, const char *b)
{
    FILE *fa = fopen(a, "r"), *fb = fopen(b, "r");
    char la[256], lb[256];
    double worst = 0.0;
    size_t rows = 0;
    while (fa && fb && fgets(la, sizeof la, fa)) {
        double f1, p1, f2, p2;
        if (la[0] == '#' || sscanf(la, "%lf,%lf", &f1, &p1) != 2)
            continue;
        do {
            if (!fgets(lb, sizeof lb, fb))
                goto done;
        } while (lb[0] == '#' || sscanf(lb, "%lf,%lf", &f2, &p2) != 2);
        if (p2 > 0)
            worst = fmax(worst, fabs(p1 - p2) / p2);
        rows++;
    }
done:
    if (fa)
        fclose(fa);
    if (fb)
        fclose(fb);
    return rows ? worst : NAN;
}

/* FFTW alone: the same transforms as sr_welch_psd, each after a copy of its
 * segment into the plan's input (how data gets into FFTW at all). */
static double fftw_alone(fftw_plan plan, double *in, fftw_complex *out, const double *x,
                         size_t nseg, size_t step)
{
    double sink = 0.0;
    for (size_t j = 0; j < nseg; j++) {
        memcpy(in, x + j * step, NPERSEG * sizeof *in);
        fftw_execute(plan);
        sink += out[1][0];
    }
    return sink;
}

static void in_process(const char *run)
{
    double *x = NULL, t0;
    int64_t n = 0;
    sr_error err;
    if (sr_run_read_range(run, "Azs", -INFINITY, INFINITY, &x, &n, &t0, &err) != SR_OK) {
        fprintf(stderr, "bench: cannot read %s\n", run);
        return;
    }
    sr_welch_opts o;
    sr_welch_opts_default(&o);
    o.nperseg = NPERSEG;
    best_time tw = {INFINITY, INFINITY}, tf = {INFINITY, INFINITY};
    size_t step = NPERSEG / 4, nseg = ((size_t)n - 3 * step) / step;
    double *in = fftw_malloc(NPERSEG * sizeof *in);
    fftw_complex *out = fftw_malloc((NPERSEG / 2 + 1) * sizeof *out);
    fftw_plan plan = fftw_plan_dft_r2c_1d(NPERSEG, in, out, FFTW_ESTIMATE);
    double sink = 0.0;
    /* Order W F F W W F ...: neither side always runs on a warm cache. */
    for (int r = 0; r < 2 * REPEAT_IN; r++) {
        double w0 = now(), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
        if ((r % 2 == 0) == (r / 2 % 2 == 0)) {
            sr_psd p;
            if (sr_welch_psd(x, (size_t)n, 500.0, &o, "bench", &p, &err) != SR_OK)
                return;
            best_update(&tw, w0, c0);
            sink += p.psd[1];
            sr_psd_free(&p);
        } else {
            sink += fftw_alone(plan, in, out, x, nseg, step);
            best_update(&tf, w0, c0);
        }
    }
    double load[3] = {NAN, NAN, NAN};
    if (getloadavg(load, 3) < 1)
        load[0] = NAN;
    double rw = tw.wall / tf.wall, rc = tw.cpu / tf.cpu;
    printf("in process (load average %.2f on %ld CPUs), best of %d: sr_welch_psd %.4f s wall "
           "(%.4f s CPU), FFTW alone (%zu r2c of %d + copy) %.4f s wall (%.4f s CPU): ratio %.2f "
           "wall, %.2f CPU (target <= %.1f: wall %s, CPU %s) [%g]\n",
           load[0], sysconf(_SC_NPROCESSORS_ONLN), REPEAT_IN, tw.wall, tw.cpu, nseg, NPERSEG,
           tf.wall, tf.cpu, rw, rc, TARGET_IN, rw <= TARGET_IN ? "met" : "NOT met",
           rc <= TARGET_IN ? "met" : "NOT met", sink * 0.0);
    fftw_destroy_plan(plan);
    fftw_free(in);
    fftw_free(out);
    free(x);
}

/* snowride-spectral psd against soundfile + scipy.signal.welch, best of
 * REPEAT wall times each, on the run store in dir. */
static void whole_process(const char *dir, unsigned long long n)
{
    char cmd[4096], a[4200], b[4200];
    snprintf(cmd, sizeof cmd, "%s psd --run %s/run --channel Azs -N 2048 --overlap 75 "
             "--window hann -o %s/c.csv --force -q", SR_BENCH_SPECTRAL, dir, dir);
    double tc = best_of(cmd);
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s %s/run/500Hz.wav %s/py.csv", SR_BENCH_PEER, dir, dir);
    double tp = best_of(cmd);
    snprintf(a, sizeof a, "%s/c.csv", dir);
    snprintf(b, sizeof b, "%s/py.csv", dir);
    printf("whole process, %llu samples: snowride-spectral psd %.3f s, python soundfile + "
           "scipy.signal.welch %.3f s: ratio %.2f (target >= 5); PSDs differ by %.2g at most\n",
           n, tc, tp, tp / tc, compare(a, b));
}

int main(int argc, char **argv)
{
    unsigned long long n = argc > 1 ? strtoull(argv[1], NULL, 10) : 10000000ULL;
    int whole = !(argc > 2 && strcmp(argv[2], "in-process") == 0);
    char dir[] = "/tmp/bench_spectral_processXXXXXX", cmd[4096];
    if (!mkdtemp(dir))
        return 3;
    snprintf(cmd, sizeof cmd, "%s synth --law mean --time --spacing 0.002 -n %llu --channel Azs "
             "--unit m/s^2 -o %s/run -q", SR_BENCH_SPECTRAL, n, dir);
    if (system(cmd) != 0)
        return 3;
    char a[4200];
    if (whole)
        whole_process(dir, n);
    snprintf(a, sizeof a, "%s/run", dir);
    in_process(a);
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd) == 0 ? 0 : 3;
}
