/* qa_order.c — exact order statistics of a stream, in passes over the data
 * with bounded memory (qa_internal.h), for the QA's p1/p99 and medians.
 *
 * A variable (a channel's finite values, or its |steps|) has up to four
 * wanted ranks. The first pass sorts every value into QA_ORDER_BINS1 bins
 * over [min, max] (known from the pass before), shared by the ranks: a
 * count per bin and whether all its values are equal. Bin of x =
 * floor((x - lo) * scale), clamped: a monotone function, so the bins are
 * ordered and the cumulative counts say which bin holds a rank; every later
 * pass recomputes the same bin with the same operations, so membership never
 * disagrees between passes. A rank whose bin holds one value is resolved;
 * otherwise its bin is the next set: collected when it has at most
 * QA_ORDER_CAP values (the rank then picked after a sort), else binned again
 * (QA_ORDER_BINS bins over the bin's nominal range). The result is the exact
 * k-th smallest value, the one a full sort gives, so the type-7 percentile
 * built from it is bit-identical to core's sr_percentile
 * (tests/ingest/test_qa_order.c: real and synthetic data). Quantised data
 * (int16 loggers) resolve in one pass, continuous data in two; the nesting
 * stops at QA_ORDER_DEPTH levels (the nominal range shrinks 4096-fold a
 * level, doubles run out of distinct values first), where the bin's first
 * value is taken (never seen). */
#include "qa_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static inline int bin_of(const qa_level *l, double x)
{
    double f = (x - l->lo) * l->scale;
    return !(f >= 0) ? 0 : f >= l->nb - 1 ? l->nb - 1 : (int)f;
}

static bool hist_alloc(qa_hist *h, const qa_level *l)
{
    h->lev = *l;
    h->bin = calloc((size_t)l->nb, sizeof *h->bin);
    return h->bin != NULL;
}

static void hist_free(qa_hist *h)
{
    free(h->bin);
    h->bin = NULL;
}

static inline void hist_add(qa_hist *h, int b, double x)
{
    qa_bin *e = &h->bin[b];
    if (e->count++ == 0)
        e->first = x;
    else if (e->first != x)
        e->first = NAN; /* values differ (only finite values come here) */
}

static qa_level level_over(double lo, double hi, int nb)
{
    qa_level l = {lo, nb / (hi - lo), nb, -1};
    return l;
}

void qa_var_init(qa_var *v, double lo, double hi)
{
    memset(v, 0, sizeof *v);
    v->lo = lo;
    v->hi = hi;
}

void qa_var_want(qa_var *v, qa_order *o, int64_t k)
{
    memset(o, 0, sizeof *o);
    o->k = k;
    o->state = QA_ORDER_DONE;
    if (k < 0)
        return;
    if (!(v->hi > v->lo)) {
        o->value = v->lo; /* every value equal */
        return;
    }
    o->state = QA_ORDER_LEVEL1;
    v->t[v->nt++] = o;
}

bool qa_var_pending(const qa_var *v)
{
    for (int i = 0; i < v->nt; i++)
        if (v->t[i]->state != QA_ORDER_DONE)
            return true;
    return false;
}

bool qa_var_begin(qa_var *v)
{
    bool level1 = false;
    for (int i = 0; i < v->nt; i++) {
        qa_order *o = v->t[i];
        level1 |= o->state == QA_ORDER_LEVEL1;
        o->nvals = 0;
        if (o->state == QA_ORDER_COLLECT && !o->vals &&
            !(o->vals = malloc(QA_ORDER_CAP * sizeof *o->vals)))
            return false;
        if (o->state == QA_ORDER_HIST) {
            hist_free(&o->h);
            qa_level l = o->lev[o->depth - 1];
            double lo = l.lo + l.j / l.scale, hi = l.lo + (l.j + 1) / l.scale;
            if (!hist_alloc(&o->h, &(qa_level){lo, QA_ORDER_BINS / (hi - lo), QA_ORDER_BINS, -1}))
                return false;
        }
    }
    v->deep = false;
    for (int i = 0; i < v->nt; i++)
        v->deep |= v->t[i]->state == QA_ORDER_COLLECT || v->t[i]->state == QA_ORDER_HIST;
    v->l1 = level_over(v->lo, v->hi, QA_ORDER_BINS1);
    return !level1 || hist_alloc(&v->h1, &v->l1);
}

void qa_var_add(qa_var *v, double x)
{
    int b1 = bin_of(&v->l1, x);
    if (v->h1.bin)
        hist_add(&v->h1, b1, x);
    for (int i = 0; v->deep && i < v->nt; i++) {
        qa_order *o = v->t[i];
        if (o->state != QA_ORDER_COLLECT && o->state != QA_ORDER_HIST)
            continue;
        if (b1 != o->lev[0].j)
            continue;
        int d = 1;
        while (d < o->depth && bin_of(&o->lev[d], x) == o->lev[d].j)
            d++;
        if (d < o->depth)
            continue;
        if (o->state == QA_ORDER_COLLECT) {
            if (o->nvals < QA_ORDER_CAP)
                o->vals[o->nvals++] = x;
        } else {
            hist_add(&o->h, bin_of(&o->h.lev, x), x);
        }
    }
}

/* The bin of h holding rank o->r: resolved, or the next level. */
static void descend(qa_order *o, qa_hist *h)
{
    int j = 0;
    int64_t acc = 0;
    while (j < h->lev.nb - 1 && acc + (int64_t)h->bin[j].count <= o->r)
        acc += (int64_t)h->bin[j++].count;
    o->r -= acc;
    if (h->bin[j].count > 0 && !isnan(h->bin[j].first)) {
        o->value = h->bin[j].first;
        o->state = QA_ORDER_DONE;
    } else if (o->depth >= QA_ORDER_DEPTH) {
        o->value = h->bin[j].first; /* never reached: see the top */
        o->state = QA_ORDER_DONE;
    } else {
        o->lev[o->depth] = h->lev;
        o->lev[o->depth].j = j;
        o->depth++;
        o->state = h->bin[j].count <= QA_ORDER_CAP ? QA_ORDER_COLLECT : QA_ORDER_HIST;
    }
}

void qa_var_end(qa_var *v)
{
    for (int i = 0; i < v->nt; i++) {
        qa_order *o = v->t[i];
        if (o->state == QA_ORDER_LEVEL1) {
            o->r = o->k;
            descend(o, &v->h1);
        } else if (o->state == QA_ORDER_HIST) {
            descend(o, &o->h);
        } else if (o->state == QA_ORDER_COLLECT) {
            qsort(o->vals, (size_t)o->nvals, sizeof *o->vals, cmp_double);
            o->value = o->nvals ? o->vals[o->r < o->nvals ? o->r : o->nvals - 1] : NAN;
            o->state = QA_ORDER_DONE;
        }
        if (o->state == QA_ORDER_DONE)
            qa_order_free(o);
    }
    hist_free(&v->h1);
}

void qa_order_free(qa_order *o)
{
    hist_free(&o->h);
    free(o->vals);
    o->vals = NULL;
}

void qa_var_free(qa_var *v)
{
    hist_free(&v->h1);
    for (int i = 0; i < v->nt; i++)
        qa_order_free(v->t[i]);
    v->nt = 0;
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
