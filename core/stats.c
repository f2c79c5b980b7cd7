/* stats.c — the statistics of Tables 4.3-4.4: mean, std, rms, the
 * percentile (Hyndman & Fan type 7, by selection in O(n)) behind peak@99 %,
 * moving average. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/numerics.h"

double sr_mean(const double *x, size_t n)
{
    if (n == 0)
        return NAN;
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += x[i];
    return s / (double)n;
}

double sr_std(const double *x, size_t n, int ddof)
{
    if (n == 0 || (size_t)ddof >= n)
        return NAN;
    double m = sr_mean(x, n), s = 0;
    for (size_t i = 0; i < n; i++)
        s += (x[i] - m) * (x[i] - m);
    return sqrt(s / (double)(n - (size_t)ddof));
}

double sr_rms(const double *x, size_t n)
{
    if (n == 0)
        return NAN;
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += x[i] * x[i];
    return sqrt(s / (double)n);
}

double sr_min(const double *x, size_t n)
{
    double m = INFINITY;
    for (size_t i = 0; i < n; i++)
        if (x[i] < m)
            m = x[i];
    return n ? m : NAN;
}

double sr_max(const double *x, size_t n)
{
    double m = -INFINITY;
    for (size_t i = 0; i < n; i++)
        if (x[i] > m)
            m = x[i];
    return n ? m : NAN;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void swap_d(double *a, double *b)
{
    double t = *a;
    *a = *b;
    *b = t;
}

/* Put the k-th smallest of w[0..n) at w[k], smaller ones before it and
 * larger ones after (Hoare's FIND / quickselect, median-of-three pivot):
 * O(n) expected. The percentile used to qsort a copy of the whole channel,
 * which was most of a convert's time (issue 18). When the partitions stop
 * shrinking (adversarial input) the remaining range is sorted, so the worst
 * case stays O(n log n). NaN must not be present (callers filter them). */
static void select_kth(double *w, size_t n, size_t k)
{
    size_t lo = 0, hi = n - 1;
    int budget = 2 * 64; /* about 2 log2(n) rounds before the sort fallback */
    while (hi > lo) {
        if (budget-- <= 0) {
            qsort(w + lo, hi - lo + 1, sizeof *w, cmp_double);
            return;
        }
        size_t mid = lo + (hi - lo) / 2;
        if (w[mid] < w[lo])
            swap_d(&w[mid], &w[lo]);
        if (w[hi] < w[lo])
            swap_d(&w[hi], &w[lo]);
        if (w[hi] < w[mid])
            swap_d(&w[hi], &w[mid]);
        double pivot = w[mid];
        size_t i = lo, j = hi;
        /* Hoare partition: [lo, j] <= pivot <= [i, hi] afterwards */
        while (i <= j) {
            while (w[i] < pivot)
                i++;
            while (w[j] > pivot)
                j--;
            if (i <= j) {
                swap_d(&w[i], &w[j]);
                i++;
                if (j == 0)
                    break;
                j--;
            }
        }
        if (k <= j && j != (size_t)-1)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            return; /* j < k < i: w[k] == pivot, in place */
    }
}

/* Type-7 percentile of w (scrambled in place): the order statistics
 * floor(h) and floor(h) + 1 by selection, the second as the minimum of the
 * part above the first, so the value equals that of the sorted formula. */
static double percentile_select(double *w, size_t n, double p)
{
    size_t lo;
    double f;
    if (p <= 0) {
        lo = 0;
        f = 0;
    } else if (p >= 100) {
        lo = n - 1;
        f = 0;
    } else {
        double h = (double)(n - 1) * p / 100.0;
        lo = (size_t)floor(h);
        f = h - (double)lo;
    }
    if (lo >= n)
        lo = n - 1;
    select_kth(w, n, lo);
    double a = w[lo];
    if (f == 0 || lo + 1 >= n)
        return a;
    double b = w[lo + 1];
    for (size_t i = lo + 2; i < n; i++)
        b = w[i] < b ? w[i] : b;
    return a + f * (b - a);
}

static double percentile_impl(const double *x, size_t n, double p, double *work, int absolute)
{
    if (n == 0 || !(p >= 0 && p <= 100))
        return NAN;
    double *w = work ? work : malloc(n * sizeof *w);
    if (!w)
        return NAN;
    if (w != x || absolute)
        for (size_t i = 0; i < n; i++)
            w[i] = absolute ? fabs(x[i]) : x[i];
    double r = percentile_select(w, n, p);
    if (!work)
        free(w);
    return r;
}

double sr_percentile(const double *x, size_t n, double p, double *work)
{
    return percentile_impl(x, n, p, work, 0);
}

double sr_abs_percentile(const double *x, size_t n, double p, double *work)
{
    return percentile_impl(x, n, p, work, 1);
}

/* Half-width of the centred window at i: shrinks symmetrically at the ends. */
static size_t window_half(size_t i, size_t n, size_t half)
{
    size_t h = half;
    if (h > i)
        h = i;
    if (h > n - 1 - i)
        h = n - 1 - i;
    return h;
}

void sr_moving_average(const double *x, size_t n, size_t w, double *out)
{
    if (n == 0)
        return;
    size_t half = w / 2; /* even w behaves as w + 1 */
    double *prefix = malloc((n + 1) * sizeof *prefix);
    if (!prefix) {
        /* Direct sums: same windows, slower; never fails (x must not alias out). */
        for (size_t i = 0; i < n; i++) {
            size_t h = window_half(i, n, half);
            double s = 0;
            for (size_t k = i - h; k <= i + h; k++)
                s += x[k];
            out[i] = s / (double)(2 * h + 1);
        }
        return;
    }
    prefix[0] = 0;
    for (size_t i = 0; i < n; i++)
        prefix[i + 1] = prefix[i] + x[i];
    for (size_t i = 0; i < n; i++) {
        size_t h = window_half(i, n, half);
        out[i] = (prefix[i + h + 1] - prefix[i - h]) / (double)(2 * h + 1);
    }
    free(prefix);
}

int sr_all_finite(const double *x, size_t n, size_t *bad)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i])) {
            if (bad)
                *bad = i;
            return 0;
        }
    return 1;
}
