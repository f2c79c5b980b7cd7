/* The O(n) percentile (core/stats.c, selection instead of a sort) against
 * Hyndman & Fan type 7 written anew here on a fully sorted copy (qsort, once per input), over
 * inputs that break naive quickselects: sorted, reversed, all equal, two
 * values, organ pipe, many duplicates, heavy-tailed, and random data over
 * 20 seeds and many sizes. The result must be bit-identical (same order
 * statistics, same interpolation formula). Also checks that a caller's work
 * buffer equal to x is allowed and that p = 0 / 100 give min / max. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/numerics.h"
#include "testlib.h"

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* type 7, numpy's default: h = (n-1) p / 100 on the sorted data */
static double ref_percentile(const double *s, size_t n, double p)
{
    double h = (double)(n - 1) * p / 100.0;
    size_t lo = (size_t)floor(h);
    return lo + 1 < n ? s[lo] + (h - (double)lo) * (s[lo + 1] - s[lo]) : s[n - 1];
}

static uint64_t rng = 88172645463325252ULL;
static double urand(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0;
}

static void fill(double *x, size_t n, int kind)
{
    for (size_t i = 0; i < n; i++) {
        switch (kind) {
        case 0: x[i] = urand(); break;
        case 1: x[i] = (double)i; break;
        case 2: x[i] = (double)(n - i); break;
        case 3: x[i] = 3.5; break;
        case 4: x[i] = urand() < 0.5 ? -1.0 : 1.0; break;
        case 5: x[i] = (double)(i < n / 2 ? i : n - i); break;
        case 6: x[i] = floor(urand() * 7); break;
        default: x[i] = tan(3.1 * (urand() - 0.5)); break; /* Cauchy-like tails */
        }
    }
}

int main(void)
{
    sr_test_begin("core_stats_select");
    static const size_t sizes[] = {1, 2, 3, 4, 5, 7, 16, 101, 1000, 4097, 100000};
    static const double ps[] = {0, 1, 25, 50, 75, 99, 99.9, 100, 33.3333};
    int bad = 0, total = 0;
    for (int seed = 0; seed < 20; seed++)
        for (size_t si = 0; si < sizeof sizes / sizeof *sizes; si++)
            for (int kind = 0; kind < 8; kind++) {
                size_t n = sizes[si];
                double *x = malloc(n * sizeof *x), *keep = malloc(n * sizeof *x);
                double *sorted = malloc(n * sizeof *x);
                fill(x, n, kind);
                memcpy(keep, x, n * sizeof *x);
                memcpy(sorted, x, n * sizeof *x);
                qsort(sorted, n, sizeof *sorted, cmp);
                for (size_t pi = 0; pi < sizeof ps / sizeof *ps; pi++) {
                    double want = ref_percentile(sorted, n, ps[pi]);
                    double got = sr_percentile(x, n, ps[pi], NULL);
                    total++;
                    if (memcmp(&got, &want, sizeof got)) {
                        if (bad++ < 5)
                            SR_CHECK(0, "n=%zu kind=%d p=%g: %.17g, type 7 gives %.17g", n, kind,
                                     ps[pi], got, want);
                    }
                }
                if (memcmp(x, keep, n * sizeof *x) && bad++ < 5)
                    SR_CHECK(0, "n=%zu kind=%d: input changed without work=x", n, kind);
                /* work == x: selection in place on the caller's copy */
                double want = ref_percentile(sorted, n, 50);
                double got = sr_percentile(x, n, 50, x);
                total++;
                if (got != want && bad++ < 5)
                    SR_CHECK(0, "in place n=%zu kind=%d: %.17g vs %.17g", n, kind, got, want);
                free(x);
                free(keep);
                free(sorted);
            }
    SR_CHECK(bad == 0, "%d of %d percentiles bit-identical to sorted type 7", total - bad, total);
    double a[] = {-2, 5, 1, 9, 0};
    SR_CHECK(sr_abs_percentile(a, 5, 100, NULL) == 9 && sr_abs_percentile(a, 5, 0, NULL) == 0,
             "abs percentile: 0th and 100th of |x| are min and max of |x|");
    return sr_test_end();
}
