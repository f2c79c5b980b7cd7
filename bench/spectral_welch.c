/* spectral_welch.c — benchmark: sr_welch_psd vs scipy.signal.welch on the same
 * 10^7 samples (N = 2048, 75 % overlap, Hann, constant detrend, mean), both
 * timed in this run (best of 3 each); prints both times, the ratio and the
 * largest relative difference between the two PSDs (issue 4: target >= 3x).
 * Usage: bench_spectral_welch [n] (default 10000000). Needs /usr/bin/python3
 * with scipy for the peer; without it only the C time is printed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "snowride/welch.h"
#include "snowride/proc.h"

#define REPEAT 3
#define FS 500.0
#define NPERSEG 2048

static int write_raw(const char *path, const double *v, size_t n)
{
    FILE *fp = fopen(path, "wb");
    if (!fp)
        return -1;
    size_t w = fwrite(v, sizeof *v, n, fp);
    return fclose(fp) == 0 && w == n ? 0 : -1;
}

int main(int argc, char **argv)
{
    size_t n = argc > 1 ? (size_t)strtoull(argv[1], NULL, 10) : 10000000;
    double *x = malloc(n * sizeof *x);
    if (!x || n < NPERSEG) {
        fprintf(stderr, "bench_spectral_welch: need n >= %d and memory for it\n", NPERSEG);
        return 1;
    }
    /* Deterministic test signal: LCG noise plus two sines. */
    unsigned long long s = 12345;
    for (size_t i = 0; i < n; i++) {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        double u = (double)(s >> 11) * (1.0 / 9007199254740992.0) - 0.5;
        double t = (double)i / FS;
        x[i] = u + 0.8 * sin(2 * M_PI * 7.3 * t) + 0.3 * sin(2 * M_PI * 61.0 * t);
    }
    sr_welch_opts o;
    sr_welch_opts_default(&o);
    o.nperseg = NPERSEG;
    sr_error err;
    sr_error_clear(&err);
    sr_psd p;
    memset(&p, 0, sizeof p);
    double best = INFINITY;
    for (int r = 0; r < REPEAT; r++) {
        sr_psd_free(&p);
        double t0 = sr_monotonic_s();
        if (sr_welch_psd(x, n, FS, &o, "bench", &p, &err) != SR_OK) {
            sr_error_print(&err);
            return 3;
        }
        best = fmin(best, sr_monotonic_s() - t0);
    }
    printf("snowride sr_welch_psd: n = %zu, nperseg %d, noverlap %zu, %zu segments: %.4f s (best of %d)\n",
           n, NPERSEG, p.noverlap, p.nseg, best, REPEAT);
    char dir[] = "/tmp/sr_bench_welch_XXXXXX";
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 3;
    }
    char data[128], psd[128], cmd[1024];
    snprintf(data, sizeof data, "%s/x.f64", dir);
    snprintf(psd, sizeof psd, "%s/psd.f64", dir);
    int rc = 1;
    if (write_raw(data, x, n) == 0 && write_raw(psd, p.psd, p.nfreq) == 0) {
        snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s %s %s %g %d %zu", SR_BENCH_SCIPY_SCRIPT, data,
                 psd, FS, NPERSEG, p.noverlap);
        FILE *pp = popen(cmd, "r");
        char line[256] = "";
        double ts = NAN, diff = NAN;
        char ver[32] = "?";
        if (pp && fgets(line, sizeof line, pp) &&
            sscanf(line, "scipy_seconds %lf max_rel_diff %lf scipy %31s", &ts, &diff, ver) >= 2) {
            printf("scipy.signal.welch %s (same data, same settings): %.4f s (best of %d)\n", ver, ts,
                   REPEAT);
            printf("ratio scipy/snowride: %.2fx (target >= 3x: %s); max relative PSD difference %.3g\n",
                   ts / best, ts / best >= 3.0 ? "met" : "NOT met", diff);
            rc = 0;
        } else {
            printf("scipy peer unavailable (%s): only the snowride time is shown\n", cmd);
        }
        if (pp)
            pclose(pp);
    }
    unlink(data);
    unlink(psd);
    rmdir(dir);
    sr_psd_free(&p);
    free(x);
    return rc;
}
