/* test_iso18571.c — ISO/TS 18571 rating against what follows from its
 * definitions (REFERENCE.md), every expected value computed here: a curve
 * against itself scores exactly 1 in every part; a copy delayed by k
 * samples is found at shift k and scores the phase 1 - k/(0.2 n) (kp = 1)
 * while magnitude and slope stay 1, its corridor score being the formula's
 * on the unshifted curves; a copy scaled by 1.2 has the corridor score of
 * d = 0.2 |T| against a0 = 0.05, b0 = 0.5 of max|T| (kz = 2), a slope error
 * of 0.2 (ES = 1 - 0.2/2 = 0.9) and the magnitude error of a dynamic time
 * warping written anew here (forward accumulation in a 10 % Sakoe-Chiba
 * band, carrying the path's sums instead of walking it back); the overall
 * rating is 0.4 Z + 0.2 EP + 0.2 EM + 0.2 ES of those. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "snowride/iso18571.h"
#include "testlib.h"

#define N 1000

static void signal(double *x, double phase_samples)
{
    for (int i = 0; i < N; i++) {
        double u = (i - phase_samples) / (double)N;
        /* a decaying pulse train, non-periodic over the window so the
         * correlation has a single maximum */
        x[i] = exp(-3 * u) * sin(2 * M_PI * 5 * u) + 0.3 * sin(2 * M_PI * 1.3 * u);
    }
}

/* Corridor score of C against T (REFERENCE.md): 1 inside a0 max|T|, 0
 * outside b0 max|T|, ((b - d)/(b - a))^2 between, averaged. */
static double corridor(const double *T, const double *C, size_t n)
{
    double M = 0, z = 0;
    for (size_t i = 0; i < n; i++)
        M = fmax(M, fabs(T[i]));
    double a = 0.05 * M, b = 0.5 * M;
    for (size_t i = 0; i < n; i++) {
        double d = fabs(C[i] - T[i]);
        z += d <= a ? 1.0 : d < b ? pow((b - d) / (b - a), 2) : 0.0;
    }
    return z / (double)n;
}

/* DTW magnitude error sum|C_w - T_w| / sum|T_w| along the least-cost path
 * (cost |T_i - C_j|, steps (i-1,j), (i,j-1), (i-1,j-1), |i - j| <= r),
 * each cell carrying the cost, |C - T| and |T| summed along its best path
 * (the diagonal first on a tie). */
static double dtw_eps(const double *T, const double *C, size_t n, size_t r)
{
    double *cost = malloc(n * n * sizeof *cost), *num = malloc(n * n * sizeof *num),
           *den = malloc(n * n * sizeof *den);
    double eps = NAN;
    if (cost && num && den) {
        for (size_t i = 0; i < n; i++)
            for (size_t j = 0; j < n; j++) {
                size_t k = i * n + j;
                cost[k] = INFINITY;
                if ((i > j ? i - j : j - i) > r)
                    continue;
                double c = fabs(T[i] - C[j]);
                if (i == 0 && j == 0) {
                    cost[k] = c, num[k] = c, den[k] = fabs(T[0]);
                    continue;
                }
                size_t from[3], m = 0, best = SIZE_MAX;
                if (i && j)
                    from[m++] = k - n - 1;
                if (i)
                    from[m++] = k - n;
                if (j)
                    from[m++] = k - 1;
                for (size_t q = 0; q < m; q++)
                    if (isfinite(cost[from[q]]) && (best == SIZE_MAX || cost[from[q]] < cost[best]))
                        best = from[q];
                if (best == SIZE_MAX)
                    continue;
                cost[k] = cost[best] + c;
                num[k] = num[best] + c;
                den[k] = den[best] + fabs(T[i]);
            }
        eps = num[n * n - 1] / den[n * n - 1];
    }
    free(cost), free(num), free(den);
    return eps;
}

static double weighted(double z, double p, double m, double s)
{
    return 0.4 * z + 0.2 * p + 0.2 * m + 0.2 * s;
}

int main(void)
{
    sr_test_begin("iso18571");
    static double T[N], C[N];
    signal(T, 0);
    sr_iso18571 r;
    SR_CHECK(sr_iso18571_rate(T, T, N, 0.01, &r, NULL) == SR_OK, "rate T against itself");
    SR_CHECK(r.corridor == 1.0 && r.phase == 1.0 && r.magnitude == 1.0 && r.slope == 1.0,
             "every sub-score of a curve against itself is 1 (Z %g EP %g EM %g ES %g)",
             r.corridor, r.phase, r.magnitude, r.slope);
    SR_CHECK(r.overall == 1.0, "overall rating of a curve against itself is exactly 1 (%.17g)",
             r.overall);
    SR_CHECK(r.shift == 0, "no shift (%ld)", r.shift);

    /* delayed copy: C(i) = T(i - 30) */
    signal(C, 30);
    SR_CHECK(sr_iso18571_rate(T, C, N, 0.01, &r, NULL) == SR_OK, "rate a delayed copy");
    SR_CHECK(r.shift == 30, "shift found: %ld samples (want 30)", r.shift);
    sr_check_close("phase score", r.phase, 1.0 - 30.0 / (0.2 * N), 1e-12, "kp = 1, eps_P* = 20 %");
    sr_check_close("magnitude after the shift", r.magnitude, 1.0, 1e-12,
                   "the shifted curves coincide");
    sr_check_close("slope after the shift", r.slope, 1.0, 1e-12, "the shifted curves coincide");
    sr_check_close("corridor of the delayed copy", r.corridor, corridor(T, C, N), 1e-12,
                   "REFERENCE.md: a0 0.05, b0 0.5, kz 2, on the curves as given");
    sr_check_close("overall of the delayed copy", r.overall,
                   weighted(corridor(T, C, N), 1.0 - 30.0 / (0.2 * N), 1, 1), 1e-12,
                   "0.4 Z + 0.2 EP + 0.2 EM + 0.2 ES");

    /* scaled copy */
    for (int i = 0; i < N; i++)
        C[i] = 1.2 * T[i];
    SR_CHECK(sr_iso18571_rate(T, C, N, 0.01, &r, NULL) == SR_OK, "rate a scaled copy");
    SR_CHECK(r.shift == 0, "scaling does not shift (%ld)", r.shift);
    /* the unwarped (diagonal) path has error exactly 0.2; warping pairs
     * samples of equal value and lowers it, but a scaled curve can never be
     * matched exactly (its extremes are 1.2x the reference's) */
    SR_CHECK(r.eps_mag <= 0.2 + 1e-12 && r.eps_mag > 0.01, "DTW magnitude error %.4f in (0.01, 0.2]",
             r.eps_mag);
    sr_check_close("slope error of a 1.2x copy", r.eps_slope, 0.2, 1e-9,
                   "slopes scale with the curve: sum|1.2T'-T'|/sum|T'|");
    sr_check_close("slope score", r.slope, 0.9, 1e-9, "1 - 0.2/2.0");
    double z = corridor(T, C, N), eps = dtw_eps(T, C, N, (size_t)ceil(0.1 * N));
    sr_check_close("corridor of the 1.2x copy", r.corridor, z, 1e-12,
                   "d = 0.2|T| against 0.05 and 0.5 max|T|, kz = 2");
    sr_check_close("DTW magnitude error of the 1.2x copy", r.eps_mag, eps, 1e-9,
                   "the DTW written here, band 10 %");
    sr_check_close("magnitude score", r.magnitude, 1 - eps / 0.5, 1e-9, "eps* = 0.5, kM = 1");
    sr_check_close("overall of the 1.2x copy", r.overall, weighted(z, 1, 1 - eps / 0.5, 0.9), 1e-9,
                   "0.4 Z + 0.2 EP + 0.2 EM + 0.2 ES");
    printf("1.2x copy: Z %.4f, EP %.4f, EM %.4f (eps %.4f), ES %.4f, R %.4f (%s)\n", r.corridor,
           r.phase, r.magnitude, r.eps_mag, r.slope, r.overall, sr_iso18571_grade(r.overall));

    /* bad input is an error, not a number */
    T[10] = NAN;
    SR_CHECK(sr_iso18571_rate(T, C, N, 0.01, &r, NULL) == SR_E_NUMERIC, "NaN is refused");
    SR_CHECK(sr_iso18571_rate(C, C, 8, 0.01, &r, NULL) == SR_E_INVALID, "8 samples are refused");
    SR_CHECK(sr_iso18571_grade(0.95)[0] == 'e' && sr_iso18571_grade(0.5)[0] == 'p',
             "grades: excellent above 0.94, poor at or below 0.58");
    return sr_test_end();
}
