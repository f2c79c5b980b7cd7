/* qa_order.c — an exact order statistic of a stream, in passes over the
 * data with bounded memory (qa_internal.h), for the QA's p1/p99 and medians.
 *
 * Each pass counts the values below the current interval [lo, hi] and sorts
 * those inside into QA_ORDER_BINS bins with explicit edges (bin membership by
 * comparison only, so every pass agrees with the previous one on which value
 * is where). The bin holding the wanted rank becomes the next interval; once
 * it holds at most QA_ORDER_CAP values they are collected and the rank is
 * picked from them, or once all its values are equal (min == max) that is
 * the answer. The result is the exact k-th smallest value, the one a full
 * sort gives, so the type-7 percentile built from it is bit-identical to
 * core's sr_percentile (tests/ingest/test_qa_stream.c checks both on real
 * and synthetic data). Typically 2-3 passes; at most QA_ORDER_MAX_PASSES
 * (the interval shrinks by 4096 per pass; doubles run out of distinct
 * values first); past that (never seen) the interval's minimum is taken. */
#include "qa_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define QA_ORDER_MAX_PASSES 16

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

void qa_order_init(qa_order *o, int64_t k, double lo, double hi)
{
    memset(o, 0, sizeof *o);
    o->k = k;
    o->lo = lo;
    o->hi = hi;
    o->closed = true;
    o->state = k < 0 ? QA_ORDER_DONE : QA_ORDER_HIST;
    if (o->state != QA_ORDER_DONE && !(hi > lo)) {
        o->state = QA_ORDER_DONE; /* one value (or none) */
        o->value = lo;
    }
}

void qa_order_free(qa_order *o)
{
    free(o->hist);
    free(o->edge);
    free(o->vals);
    o->hist = NULL;
    o->edge = NULL;
    o->vals = NULL;
}

/* Before a pass: bins and counters (memory only while unresolved). */
bool qa_order_begin(qa_order *o)
{
    if (o->state == QA_ORDER_DONE)
        return true;
    o->below = o->count = 0;
    o->vmin = INFINITY;
    o->vmax = -INFINITY;
    if (o->state == QA_ORDER_COLLECT) {
        o->vals = o->vals ? o->vals : malloc(QA_ORDER_CAP * sizeof *o->vals);
        return o->vals != NULL;
    }
    o->hist = o->hist ? o->hist : malloc(QA_ORDER_BINS * sizeof *o->hist);
    o->edge = o->edge ? o->edge : malloc((QA_ORDER_BINS + 1) * sizeof *o->edge);
    if (!o->hist || !o->edge)
        return false;
    memset(o->hist, 0, QA_ORDER_BINS * sizeof *o->hist);
    double w = (o->hi - o->lo) / QA_ORDER_BINS;
    for (int j = 0; j < QA_ORDER_BINS; j++)
        o->edge[j] = o->lo + w * j;
    o->edge[QA_ORDER_BINS] = o->hi;
    o->scale = QA_ORDER_BINS / (o->hi - o->lo);
    return true;
}

void qa_order_add(qa_order *o, double x)
{
    if (x < o->lo) {
        o->below++;
        return;
    }
    if (!(x < o->hi || (o->closed && x == o->hi)))
        return;
    o->count++;
    o->vmin = x < o->vmin ? x : o->vmin;
    o->vmax = x > o->vmax ? x : o->vmax;
    if (o->state == QA_ORDER_COLLECT) {
        if (o->nvals < QA_ORDER_CAP)
            o->vals[o->nvals++] = x;
        return;
    }
    double f = (x - o->lo) * o->scale;
    int j = !(f >= 0) ? 0 : f >= QA_ORDER_BINS - 1 ? QA_ORDER_BINS - 1 : (int)f;
    /* the edges decide, not the rounding of f */
    while (j > 0 && x < o->edge[j])
        j--;
    while (j < QA_ORDER_BINS - 1 && x >= o->edge[j + 1])
        j++;
    o->hist[j]++;
}

/* After a pass: resolved, or the next interval chosen. */
void qa_order_end(qa_order *o)
{
    if (o->state == QA_ORDER_DONE)
        return;
    o->passes++;
    int64_t r = o->k - o->below; /* rank inside the interval */
    if (o->count == 0 || r < 0 || r >= o->count) {
        o->value = o->count ? o->vmin : o->lo; /* cannot happen with the same data */
        o->state = QA_ORDER_DONE;
    } else if (o->vmin == o->vmax) {
        o->value = o->vmin;
        o->state = QA_ORDER_DONE;
    } else if (o->state == QA_ORDER_COLLECT) {
        qsort(o->vals, (size_t)o->nvals, sizeof *o->vals, cmp_double);
        o->value = o->vals[r < o->nvals ? r : o->nvals - 1];
        o->state = QA_ORDER_DONE;
    } else if (o->passes >= QA_ORDER_MAX_PASSES) {
        o->value = o->vmin;
        o->state = QA_ORDER_DONE;
    } else {
        int j = 0;
        int64_t acc = 0; /* values of the bins before j: k stays global */
        while (j < QA_ORDER_BINS - 1 && acc + (int64_t)o->hist[j] <= r)
            acc += o->hist[j++];
        bool last = j == QA_ORDER_BINS - 1;
        double nlo = o->edge[j], nhi = o->edge[j + 1];
        o->closed = last ? o->closed : false;
        o->lo = nlo;
        o->hi = nhi;
        o->state = o->hist[j] <= QA_ORDER_CAP ? QA_ORDER_COLLECT : QA_ORDER_HIST;
        o->nvals = 0;
    }
    if (o->state == QA_ORDER_DONE)
        qa_order_free(o);
}

/* Type-7 percentile p of m values from the order statistics a = x(lo) and
 * b = x(lo + 1), as core/stats.c percentile_select computes it. */
void qa_percentile_ranks(int64_t m, double p, int64_t *lo, double *f)
{
    if (p <= 0) {
        *lo = 0;
        *f = 0;
    } else if (p >= 100) {
        *lo = m - 1;
        *f = 0;
    } else {
        double h = (double)(m - 1) * p / 100.0;
        *lo = (int64_t)floor(h);
        *f = h - (double)*lo;
    }
    if (*lo >= m)
        *lo = m - 1;
}

double qa_percentile_value(double a, double b, double f, bool have_b)
{
    if (f == 0 || !have_b)
        return a;
    return a + f * (b - a);
}
