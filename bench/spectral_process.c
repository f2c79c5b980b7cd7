/* spectral_process.c — benchmark (issue 16, item 6): the PSD of a 10^7-sample
 * run-store channel (N 2048, 75 %, Hann) as whole processes,
 * `snowride-spectral psd --run R --channel Azs ...` against a Python script
 * that reads the same WAV with soundfile and calls scipy.signal.welch
 * (spectral_process_peer.py; target >= 5x), best of 3 wall times each; and
 * in process, sr_welch_psd against FFTW's own time for the same transforms
 * (the same plan kind, FFTW_ESTIMATE r2c of 2048, executed on every segment;
 * target within 1.3x). Prints every figure and ratio, and the largest
 * relative difference between the two PSD files.
 * Usage: bench_spectral_process [n] (default 10000000). */
#include <fftw3.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "snowride/runstore.h"
#include "snowride/welch.h"

#define REPEAT 3
#define NPERSEG 2048

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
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
    double tw = INFINITY, tf = INFINITY;
    size_t step = NPERSEG / 4, nseg = ((size_t)n - 3 * step) / step;
    double *in = fftw_malloc(NPERSEG * sizeof *in);
    fftw_complex *out = fftw_malloc((NPERSEG / 2 + 1) * sizeof *out);
    fftw_plan plan = fftw_plan_dft_r2c_1d(NPERSEG, in, out, FFTW_ESTIMATE);
    double sink = 0.0;
    for (int r = 0; r < REPEAT; r++) {
        sr_psd p;
        double t = now();
        if (sr_welch_psd(x, (size_t)n, 500.0, &o, "bench", &p, &err) != SR_OK)
            return;
        tw = fmin(tw, now() - t);
        sink += p.psd[1];
        sr_psd_free(&p);
        t = now();
        for (size_t j = 0; j < nseg; j++) {
            memcpy(in, x + j * step, NPERSEG * sizeof *in);
            fftw_execute(plan);
            sink += out[1][0];
        }
        tf = fmin(tf, now() - t);
    }
    printf("in process: sr_welch_psd %.4f s, FFTW alone (%zu r2c of %d + copy) %.4f s: ratio %.2f "
           "(target <= 1.3) [%g]\n", tw, nseg, NPERSEG, tf, tw / tf, sink * 0.0);
    fftw_destroy_plan(plan);
    fftw_free(in);
    fftw_free(out);
    free(x);
}

int main(int argc, char **argv)
{
    unsigned long long n = argc > 1 ? strtoull(argv[1], NULL, 10) : 10000000ULL;
    char dir[] = "/tmp/bench_spectral_processXXXXXX", cmd[4096];
    if (!mkdtemp(dir))
        return 3;
    snprintf(cmd, sizeof cmd, "%s synth --law mean --time --spacing 0.002 -n %llu --channel Azs "
             "--unit m/s^2 -o %s/run -q", SR_BENCH_SPECTRAL, n, dir);
    if (system(cmd) != 0)
        return 3;
    snprintf(cmd, sizeof cmd, "%s psd --run %s/run --channel Azs -N 2048 --overlap 75 "
             "--window hann -o %s/c.csv --force -q", SR_BENCH_SPECTRAL, dir, dir);
    double tc = best_of(cmd);
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s %s/run/500Hz.wav %s/py.csv", SR_BENCH_PEER, dir, dir);
    double tp = best_of(cmd);
    char a[4200], b[4200];
    snprintf(a, sizeof a, "%s/c.csv", dir);
    snprintf(b, sizeof b, "%s/py.csv", dir);
    printf("whole process, %llu samples: snowride-spectral psd %.3f s, python soundfile + "
           "scipy.signal.welch %.3f s: ratio %.2f (target >= 5); PSDs differ by %.2g at most\n",
           n, tc, tp, tp / tc, compare(a, b));
    snprintf(a, sizeof a, "%s/run", dir);
    in_process(a);
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd) == 0 ? 0 : 3;
}
