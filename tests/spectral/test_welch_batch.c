/* test_welch_batch.c — the Welch engine's fast path (issue 16 speed work:
 * segments in batches of SR_WELCH_BATCH, the constant detrend applied in
 * the frequency domain, the scale applied once) against a Welch written
 * here anew: per segment, detrend and window in long double, a direct
 * DFT (long double cos/sin table, no FFT), |X|^2 summed and scaled as
 * scipy.signal.welch documents. Segment counts 1..9 and 23 cover every
 * remainder of a batch; four windows, three detrends, a DC offset.
 * Second, the AVX2 copy of the inner loops (chosen at run time) gives the
 * same bits as the portable copy, on random data of awkward lengths. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/welch.h"
#include "spectral_testsig.h"
#include "testlib.h"

/* The library's loops, compiled into this test under other names so that
 * both copies (portable and AVX2) can be called directly. */
#define sr_welch_window_sum test_window_sum
#define sr_welch_square_add test_square_add
#include "../../spectral/welch_kernels.c"
#undef sr_welch_window_sum
#undef sr_welch_square_add

/* The engine's round-off: an FFT of 256 points and sums over <= 23
 * segments, ~1e-15 relative on bins near the spectrum's level; bins far
 * below it (a detrended DC bin, the stop band of a window's leakage) carry
 * the absolute round-off of the FFT, eps * log2(N) * the spectrum's peak.
 * So each bin is held to 1e-12 of its own value or 1e-13 of the peak. */
#define TOL_REL 1e-12
#define TOL_PEAK 1e-13

static const size_t N = 256;

/* Reference PSD (long double throughout) of x, nseg segments every step. */
static void reference(const double *x, size_t nseg, size_t step, sr_window_kind wk, sr_detrend d,
                      double fs, double *psd)
{
    size_t nf = N / 2 + 1;
    double w[256];
    long double c[256], s[256], ssq = 0.0L, acc[129] = {0};
    sr_window_fill(wk, 0, N, w);
    for (size_t m = 0; m < N; m++) {
        long double a = 2.0L * 3.141592653589793238462643383279503L * (long double)m / (long double)N;
        c[m] = cosl(a);
        s[m] = sinl(a);
        ssq += (long double)w[m] * w[m];
    }
    for (size_t j = 0; j < nseg; j++) {
        const double *seg = x + j * step;
        long double y[256], mean = 0.0L, slope = 0.0L, tc = 0.5L * (long double)(N - 1), stt = 0.0L;
        for (size_t i = 0; i < N; i++)
            mean += seg[i];
        mean /= (long double)N;
        for (size_t i = 0; i < N; i++) {
            stt += ((long double)i - tc) * ((long double)i - tc);
            slope += ((long double)i - tc) * (seg[i] - mean);
        }
        slope /= stt;
        for (size_t i = 0; i < N; i++) {
            long double r = seg[i];
            if (d == SR_DETREND_CONSTANT)
                r -= mean;
            else if (d == SR_DETREND_LINEAR)
                r -= mean + slope * ((long double)i - tc);
            y[i] = r * w[i];
        }
        for (size_t k = 0; k < nf; k++) {
            long double re = 0.0L, im = 0.0L;
            for (size_t i = 0; i < N; i++) {
                size_t m = (k * i) % N;
                re += y[i] * c[m];
                im -= y[i] * s[m];
            }
            acc[k] += re * re + im * im;
        }
    }
    for (size_t k = 0; k < nf; k++) {
        long double side = (k == 0 || k == N / 2) ? 1.0L : 2.0L;
        psd[k] = (double)(acc[k] * side / ((long double)fs * ssq * (long double)nseg));
    }
}

static void check_engine(void)
{
    const size_t counts[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 23};
    const sr_window_kind wins[] = {SR_WINDOW_HANN, SR_WINDOW_HAMMING, SR_WINDOW_BLACKMAN, SR_WINDOW_RECT};
    const sr_detrend dets[] = {SR_DETREND_NONE, SR_DETREND_CONSTANT, SR_DETREND_LINEAR};
    size_t step = N / 4, worst_k = 0;
    double fs = 200.0, worst = 0.0, ref[129];
    double *x = malloc((23 * step + N) * sizeof *x);
    int cases = 0, bad = 0;
    for (size_t ic = 0; ic < sizeof counts / sizeof *counts; ic++) {
        size_t nseg = counts[ic], n = (nseg - 1) * step + N + step / 2; /* a dropped tail */
        lcg_signal(x, n, 1000 + nseg, fs);
        for (size_t i = 0; i < n; i++)
            x[i] += 3.0; /* a DC offset for the constant detrend to remove */
        for (size_t iw = 0; iw < 4; iw++)
            for (size_t id = 0; id < 3; id++) {
                sr_welch_opts o;
                sr_welch_opts_default(&o);
                o.nperseg = N;
                o.window = wins[iw];
                o.detrend = dets[id];
                sr_psd p;
                sr_error err;
                if (sr_welch_psd(x, n, fs, &o, "batch", &p, &err) != SR_OK || p.nseg != nseg) {
                    SR_CHECK(0, "nseg %zu %s/%s ran (%s)", nseg, sr_window_name(wins[iw]),
                             sr_detrend_name(dets[id]), err.what);
                    bad++;
                    continue;
                }
                reference(x, nseg, step, wins[iw], dets[id], fs, ref);
                double peak = 0.0, rel = 0.0;
                size_t kr = 0;
                for (size_t k = 0; k < p.nfreq; k++)
                    peak = fmax(peak, ref[k]);
                for (size_t k = 0; k < p.nfreq; k++) {
                    double e = fabs(p.psd[k] - ref[k]) / fmax(TOL_REL * fabs(ref[k]), TOL_PEAK * peak);
                    if (e > rel) {
                        rel = e;
                        kr = k;
                    }
                }
                if (rel > 1.0) {
                    SR_CHECK(0, "nseg %zu %s/%s: bin %zu %.17g vs direct %.17g", nseg,
                             sr_window_name(wins[iw]), sr_detrend_name(dets[id]), kr, p.psd[kr], ref[kr]);
                    bad++;
                }
                if (rel > worst) {
                    worst = rel;
                    worst_k = kr;
                }
                cases++;
                sr_psd_free(&p);
            }
    }
    SR_CHECK(bad == 0 && cases == 120, "%d cases equal the direct long-double Welch: worst bin %zu at "
             "%.3g of the tolerance (%g of the bin or %g of the peak)", cases, worst_k, worst, TOL_REL,
             TOL_PEAK);
    free(x);
}

/* The two copies of each loop, on the same inputs, bit for bit. */
static void check_kernels(void)
{
#ifdef SR_WELCH_DISPATCH
    if (!have_avx2())
        sr_test_skip("no AVX2 on this CPU: only the portable loops run here");
    sr_test_rng rng;
    sr_test_rng_seed(&rng, 7);
    const size_t lens[] = {1, 3, 4, 5, 255, 256, 257, 2047, 2048, 4099};
    double *x = malloc(4099 * sizeof *x), *win = malloc(4099 * sizeof *win);
    double *b1 = malloc(4099 * sizeof *b1), *b2 = malloc(4099 * sizeof *b2);
    double *s1 = malloc(4099 * sizeof *s1), *s2 = malloc(4099 * sizeof *s2);
    double *spec[4];
    for (int m = 0; m < 4; m++) {
        spec[m] = malloc(4099 * sizeof *spec[m]);
        for (size_t i = 0; i < 4099; i++)
            spec[m][i] = 1e3 * sr_test_normal(&rng);
    }
    for (size_t i = 0; i < 4099; i++) {
        x[i] = 1e4 + sr_test_normal(&rng); /* a large mean: summation order shows */
        win[i] = sr_test_uniform(&rng);
        s1[i] = s2[i] = sr_test_uniform(&rng);
    }
    int same = 1;
    for (size_t il = 0; il < sizeof lens / sizeof *lens; il++) {
        size_t n = lens[il];
        double a = window_sum_body(x, win, b1, n), b = window_sum_avx2(x, win, b2, n);
        same &= memcmp(&a, &b, sizeof a) == 0 && memcmp(b1, b2, n * sizeof *b1) == 0;
        for (size_t nb = 1; nb <= 4; nb++) {
            square_add_body(s1, (const double *const *)spec, nb, il, n);
            square_add_avx2(s2, (const double *const *)spec, nb, il, n);
        }
    }
    same &= memcmp(s1, s2, 4099 * sizeof *s1) == 0;
    SR_CHECK(same, "AVX2 and portable loops give identical bits (window, sum, squares)");
    for (int m = 0; m < 4; m++)
        free(spec[m]);
    free(x); free(win); free(b1); free(b2); free(s1); free(s2);
#else
    SR_CHECK(1, "no run-time dispatch on this platform: one copy of the loops");
#endif
}

int main(void)
{
    sr_test_begin("spectral_welch_batch");
    check_engine();
    check_kernels();
    return sr_test_end();
}
