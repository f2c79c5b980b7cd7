/* qa_stream.c — the per-sample QA checks of qa.h fed in windows, so a
 * channel of any length is checked in bounded memory (issue 18 item 1).
 *
 * Passes over each channel's samples (from memory or re-read from the run
 * store in windows):
 *   0  counts, finite min/max, |step| min/max, the run lengths of identical
 *      values (exact counts: the median hold of the clipping check);
 *   1+ the order statistics behind p1/p99 (the spread) and the median
 *      |step| (the spike scale), exact (qa_order.c): usually 2-3 passes;
 *   last  the checks: nonfinite, saturation, clipping, flatline, spike.
 * Memory per channel: 6 order statistics of 48 KiB while unresolved, the
 * flatline's window queues (32 bytes x flat_min_s x rate) and a few scalars.
 * Every check gives the flags the whole-channel code gave (it was rewritten
 * as these state machines; tests/ingest/test_qa*.c and the convert tests
 * hold it to the same time ranges). */
#include "qa_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/json.h"

#define MAD_TO_SIGMA 1.4826  /* MAD of a normal distribution times this = sigma */
#define RUN_SMALL 4096       /* run lengths counted in a table below this */

enum { P_STATS, P_ORDER, P_CHECK, P_DONE };
enum { O_P1A, O_P1B, O_P99A, O_P99B, O_STA, O_STB, O_N };

/* Monotone queue of (index, value) for a sliding maximum or minimum. */
typedef struct mono_item {
    int64_t idx;
    double val;
} mono_item;
typedef struct mono {
    mono_item *q;
    size_t cap, head, len;
} mono;

typedef struct chan {
    const sr_channel *c;
    const cJSON *gaps;           /* the reader's gaps of this channel */
    bool is_switch;
    int pass;
    int64_t pos;                 /* index of the next sample of this pass */
    /* pass 0 */
    int64_t n, m_fin, m_step;
    double lo, hi, smin, smax, prev;
    double run_val;
    int64_t run_len, nruns;
    uint64_t *runs_small;
    int64_t *runs_big;
    size_t nbig, capbig;
    /* order statistics */
    qa_order ord[O_N];
    qa_var vx, vs;               /* the finite values and the |steps| */
    double f1, f99, fs;
    double spread, sigma, tol;
    int64_t min_run, win;
    /* checks */
    qa_flag fl[5];               /* nonfinite, saturation, clipping, flatline, spike */
    bool do_sat, do_clip, do_flat, do_spike, low_end;
    double rmin, rmax, stol;
    double cv;                   /* clipping: the current run's value and start */
    int64_t cstart;
    int64_t fi;                  /* flatline: window start, phase, extremes */
    bool extend, single;         /* single: the window is the one sample sv, not queued */
    double hi_w, lo_w, sv;
    mono mx, mn;
    double first5[5], last5[5];  /* spike: the first and the latest five samples */
    double *ext;                 /* spike: a window and its residuals (2 x scap) */
    size_t scap;
    double thr_lo, thr_hi;       /* spike: |r| above thr_hi is one, not above thr_lo none */
    bool ambiguous;              /* an |r| between the two (codes: take the general path) */
    qa_codes *codes;             /* int16-coded: order statistics from code counts */
    bool coded;                  /* the check pass also resolves the median |step| */
    double med_lo, med_hi;       /* where that median lies (qa_codes_resolve) */
} chan;

enum { F_NONF, F_SAT, F_CLIP, F_FLAT, F_SPIKE };

struct qa_stream {
    const sr_run *run;
    sr_qa_thresholds t;
    const cJSON *gaps_all;
    size_t nch;
    chan *ch;
};

static bool is_switch(const sr_channel *c)
{
    return !strcmp(c->quantity, "switch");
}

sr_status qa_stream_new(const sr_run *run, const sr_qa_thresholds *t, qa_stream **out,
                        sr_error *err)
{
    *out = NULL;
    qa_stream *q = calloc(1, sizeof *q);
    if (!q || !(q->ch = calloc(run->nchannels + 1, sizeof *q->ch))) {
        free(q);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "QA of run %s", run->id);
    }
    q->run = run;
    q->t = *t;
    q->nch = run->nchannels;
    q->gaps_all = cJSON_GetObjectItem(cJSON_GetObjectItem(run->extra, "ingest"), "gaps");
    for (size_t i = 0; i < q->nch; i++) {
        chan *h = &q->ch[i];
        h->c = &run->channels[i];
        h->is_switch = is_switch(h->c);
        h->lo = h->smin = INFINITY;
        h->hi = h->smax = -INFINITY;
        h->prev = NAN;
        h->runs_small = calloc(RUN_SMALL, sizeof *h->runs_small);
        if (!h->runs_small) {
            qa_stream_free(q);
            return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "QA of run %s", run->id);
        }
    }
    *out = q;
    return SR_OK;
}

/* ---- pass 0 ---- */

static void count_run(chan *h, int64_t len)
{
    h->nruns++;
    if (len < RUN_SMALL) {
        h->runs_small[len]++;
        return;
    }
    if (h->nbig == h->capbig) {
        size_t cap = h->capbig ? 2 * h->capbig : 64;
        int64_t *nb = realloc(h->runs_big, cap * sizeof *nb);
        if (!nb)
            return; /* counted in nruns; the median then leans short (out of memory only) */
        h->runs_big = nb;
        h->capbig = cap;
    }
    h->runs_big[h->nbig++] = len;
}

/* Runs of identical values in a window without NaN (a live signal's
 * every sample is a run of one: those counted in bulk, qa_block.c). */
static void runs_finite(chan *h, const double *v, size_t n)
{
    double run_val = h->run_val;
    int64_t run_len = h->run_len;
    uint64_t ones = 0;
    size_t k = 0;
    while (k < n) {
        if (run_len > 0 && v[k] == run_val) {
            run_len++;
            k++;
            continue;
        }
        if (run_len == 1)
            ones++;
        else if (run_len > 0)
            count_run(h, run_len);
        /* v[k] opens a run; each later sample that differs from the one
         * before closes a run of one */
        size_t i = qa_first_repeat(v, k + 1, n);
        ones += i - (k + 1);
        run_val = v[i - 1];
        run_len = 1;
        k = i;
    }
    h->runs_small[1] += ones;
    h->nruns += (int64_t)ones;
    h->run_val = run_val;
    h->run_len = run_len;
}

/* feed_stats over a window of finite values (qa_block.c's loops). */
static void stats_finite(chan *h, const double *v, size_t n)
{
    double lo = h->lo, hi = h->hi;
    qa_range(v, n, &lo, &hi);
    if (lo == 0 || hi == 0) { /* a zero's sign as the in-order scan keeps it */
        lo = h->lo;
        hi = h->hi;
        for (size_t k = 0; k < n; k++) {
            lo = v[k] < lo ? v[k] : lo;
            hi = v[k] > hi ? v[k] : hi;
        }
    }
    double smin = h->smin, smax = h->smax;
    if (isfinite(h->prev)) {
        double s = fabs(v[0] - h->prev);
        smin = s < smin ? s : smin;
        smax = s > smax ? s : smax;
        h->m_step++;
    }
    qa_step_range(v, n, &smin, &smax);
    h->lo = lo;
    h->hi = hi;
    h->smin = smin;
    h->smax = smax;
    h->m_step += (int64_t)n - 1;
    h->m_fin += (int64_t)n;
    runs_finite(h, v, n);
    h->prev = v[n - 1];
    h->n += (int64_t)n;
}

/* (the running values in locals, stored back at the end: count_run's
 * stores could alias the struct's fields and force reloads every sample) */
static void feed_stats(chan *h, const double *v, size_t n)
{
    if (n > 0 && qa_all_finite(v, n)) {
        stats_finite(h, v, n);
        return;
    }
    double lo = h->lo, hi = h->hi, smin = h->smin, smax = h->smax, prev = h->prev;
    double run_val = h->run_val;
    int64_t m_fin = h->m_fin, m_step = h->m_step, run_len = h->run_len;
    for (size_t i = 0; i < n; i++) {
        double x = v[i];
        if (isfinite(x)) {
            m_fin++;
            lo = x < lo ? x : lo;
            hi = x > hi ? x : hi;
            if (isfinite(prev)) {
                double s = fabs(x - prev);
                m_step++;
                smin = s < smin ? s : smin;
                smax = s > smax ? s : smax;
            }
        }
        prev = x;
        /* runs of identical values (NaN != NaN: each NaN a run of its own) */
        if (run_len > 0 && x == run_val) {
            run_len++;
        } else {
            if (run_len > 0)
                count_run(h, run_len);
            run_val = x;
            run_len = 1;
        }
    }
    h->lo = lo;
    h->hi = hi;
    h->smin = smin;
    h->smax = smax;
    h->prev = prev;
    h->run_val = run_val;
    h->m_fin = m_fin;
    h->m_step = m_step;
    h->run_len = run_len;
    h->n += (int64_t)n;
}

static int cmp_i64(const void *a, const void *b)
{
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

/* The r-th smallest run length (0-based) from the exact counts. */
static double run_rank(const chan *h, int64_t r)
{
    int64_t acc = 0;
    for (int64_t len = 0; len < RUN_SMALL; len++) {
        acc += (int64_t)h->runs_small[len];
        if (acc > r)
            return (double)len;
    }
    size_t k = (size_t)(r - acc);
    return k < h->nbig ? (double)h->runs_big[k] : (h->nbig ? (double)h->runs_big[h->nbig - 1] : 1);
}

/* The clipping check's shortest run: clip_min_s (at least clip_min_samples),
 * and for a sample-and-hold channel (GPS: one fix per second sampled at
 * 10 Hz, section 2.4.1) well beyond its median hold. */
static void clip_min_run(chan *h, const sr_qa_thresholds *t)
{
    if (h->run_len > 0)
        count_run(h, h->run_len);
    h->run_len = 0;
    if (h->nbig > 1)
        qsort(h->runs_big, h->nbig, sizeof *h->runs_big, cmp_i64);
    double mr = ceil(t->clip_min_s * h->c->rate); /* clamped in double: no overflow */
    h->min_run = mr < (double)h->n + 1 ? (int64_t)mr : h->n + 1;
    if (h->min_run < t->clip_min_samples)
        h->min_run = t->clip_min_samples;
    double hold = 1;
    if (h->nruns) {
        int64_t r;
        double f;
        qa_percentile_ranks(h->nruns, 50, &r, &f);
        hold = qa_percentile_value(run_rank(h, r), r + 1 < h->nruns ? run_rank(h, r + 1) : 0, f,
                                   r + 1 < h->nruns);
    }
    if (2 * (int64_t)hold + 1 > h->min_run && hold > 1)
        h->min_run = 2 * (int64_t)hold + 1;
}

static void order_setup(chan *h)
{
    int64_t r;
    qa_var_init(&h->vx, h->lo, h->hi);
    qa_var_init(&h->vs, h->smin, h->smax);
    qa_percentile_ranks(h->m_fin, 1, &r, &h->f1);
    qa_var_want(&h->vx, &h->ord[O_P1A], h->m_fin ? r : -1);
    qa_var_want(&h->vx, &h->ord[O_P1B], h->m_fin && h->f1 != 0 && r + 1 < h->m_fin ? r + 1 : -1);
    qa_percentile_ranks(h->m_fin, 99, &r, &h->f99);
    qa_var_want(&h->vx, &h->ord[O_P99A], h->m_fin ? r : -1);
    qa_var_want(&h->vx, &h->ord[O_P99B], h->m_fin && h->f99 != 0 && r + 1 < h->m_fin ? r + 1 : -1);
    qa_percentile_ranks(h->m_step, 50, &r, &h->fs);
    qa_var_want(&h->vs, &h->ord[O_STA], h->m_step ? r : -1);
    qa_var_want(&h->vs, &h->ord[O_STB], h->m_step && h->fs != 0 && r + 1 < h->m_step ? r + 1 : -1);
}

static bool orders_done(const chan *h)
{
    return !qa_var_pending(&h->vx) && !qa_var_pending(&h->vs);
}

static void feed_order(chan *h, const double *v, size_t n)
{
    bool want_x = qa_var_pending(&h->vx), want_s = qa_var_pending(&h->vs);
    double prev = h->prev; /* (a local: qa_var_add could alias it) */
    for (size_t i = 0; i < n; i++) {
        double x = v[i];
        if (isfinite(x)) {
            if (want_x)
                qa_var_add(&h->vx, x);
            if (want_s && isfinite(prev))
                qa_var_add(&h->vs, fabs(x - prev));
        }
        prev = x;
    }
    h->prev = prev;
}

static double ord_value(const chan *h, int k)
{
    return h->ord[k].value;
}

/* ---- the checks ---- */

static bool mono_alloc(mono *m, size_t cap)
{
    *m = (mono){malloc(cap * sizeof *m->q), cap, 0, 0};
    return m->q != NULL;
}

static void mono_free(mono *m)
{
    free(m->q);
    m->q = NULL;
}

static double mono_front(const mono *m) { return m->q[m->head].val; }

static inline size_t mono_at(const mono *m, size_t k)
{
    size_t i = m->head + k;
    return i >= m->cap ? i - m->cap : i;
}

static void mono_push(mono *m, int64_t i, double x, int sign)
{
    /* sign +1 keeps the maximum at the front, -1 the minimum */
    /* (head < cap and len <= cap: one subtraction wraps an index) */
    while (m->len && sign * (m->q[mono_at(m, m->len - 1)].val - x) <= 0)
        m->len--;
    m->q[mono_at(m, m->len)] = (mono_item){i, x};
    m->len++;
}

static void mono_pop_to(mono *m, int64_t i)
{
    while (m->len && m->q[m->head].idx < i) {
        m->head = m->head + 1 == m->cap ? 0 : m->head + 1;
        m->len--;
    }
}

/* The spike scale from the median |step| (a floor for a noise-free,
 * piecewise-constant signal, whose sigma is 0: its spread). */
static double sigma_of(const chan *h, double med)
{
    double sigma = h->m_step ? MAD_TO_SIGMA * med : NAN;
    double floor_sigma = 1e-3 * (h->spread > 0 ? h->spread : 1.0);
    return sigma > floor_sigma ? sigma : floor_sigma;
}

/* After the order statistics: thresholds and the check states. */
static sr_status check_setup(chan *h, const sr_qa_thresholds *t, sr_error *err)
{
    const sr_channel *c = h->c;
    double p1 = h->m_fin ? qa_percentile_value(ord_value(h, O_P1A), ord_value(h, O_P1B), h->f1,
                                               h->ord[O_P1B].k >= 0)
                         : NAN;
    double p99 = h->m_fin ? qa_percentile_value(ord_value(h, O_P99A), ord_value(h, O_P99B), h->f99,
                                                h->ord[O_P99B].k >= 0)
                          : NAN;
    h->spread = p99 - p1;
    double med = qa_percentile_value(ord_value(h, O_STA), ord_value(h, O_STB), h->fs,
                                     h->ord[O_STB].k >= 0);
    h->sigma = sigma_of(h, med);
    h->thr_lo = h->thr_hi = t->spike_z * h->sigma;
    const cJSON *range = c->qa ? cJSON_GetObjectItem(c->qa, "range") : NULL;
    h->do_sat = !h->is_switch && cJSON_GetArraySize(range) == 2;
    if (h->do_sat) {
        h->rmin = cJSON_GetArrayItem(range, 0)->valuedouble;
        h->rmax = cJSON_GetArrayItem(range, 1)->valuedouble;
        h->stol = t->sat_frac * (h->rmax - h->rmin);
        h->low_end = h->rmin < 0;
    }
    h->do_clip = !h->is_switch && h->hi > h->lo;
    double wd = ceil(t->flat_min_s * c->rate);
    h->win = wd < (double)h->n + 1 ? (int64_t)wd : h->n + 1;
    h->do_flat = !h->is_switch && h->win >= 2 && h->n >= h->win;
    h->tol = t->flat_rel * (h->spread > 0 ? h->spread : fabs(h->hi - h->lo));
    h->do_spike = !h->is_switch && h->n >= 5;
    qa_flag_begin(&h->fl[F_NONF], c, "nonfinite", "fail");
    qa_flag_begin(&h->fl[F_SAT], c, "saturation", "fail");
    qa_flag_begin(&h->fl[F_CLIP], c, "clipping", "fail");
    qa_flag_begin(&h->fl[F_FLAT], c, "flatline", "fail");
    qa_flag_begin(&h->fl[F_SPIKE], c, "spike", "warn");
    if (h->do_flat && (!mono_alloc(&h->mx, (size_t)h->win) || !mono_alloc(&h->mn, (size_t)h->win)))
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "QA of %s", c->name);
    h->cstart = -1;
    return SR_OK;
}

static void clip_run_end(chan *h, int64_t end)
{
    if (h->cstart < 0)
        return;
    /* exact zeros at the bottom of a never-negative channel are its rest
     * state (speed, rpm at standstill), not a clipped sensor; a dead
     * sensor's zeros are still caught as a flatline */
    bool rest_zero = h->cv == 0.0 && h->lo == 0.0;
    if ((h->cv == h->hi || (h->cv == h->lo && !rest_zero)) && end - h->cstart >= h->min_run)
        qa_flag_mark(&h->fl[F_CLIP], h->cstart, end - 1);
}

/* flatline: a stretch of flat_min_s whose values vary by less than tol.
 * The greedy left-to-right scan of the whole-channel version (each start i
 * has a longest window with max - min <= tol; windows of win samples are
 * extended as far as they stay within tol, flagged, and the scan goes on
 * after them), as a state machine taking sample j: the queues hold the
 * window [fi, j) with its running maximum and minimum. */
static void flat_step(chan *h, int64_t j, double x)
{
    /* the common case of a live signal: a window of one sample that x
     * leaves at once; the loop below would drop it and start over at x.
     * That window is kept as its value sv (single), queued only when a
     * sample stays within tol of it */
    if (!h->extend && j - h->fi == 1 && isfinite(x) && !(0 > h->tol)) {
        double w = h->single ? h->sv : mono_front(&h->mx), a = x > w ? x : w, b = x < w ? x : w;
        if (a - b > h->tol) {
            h->fi = j;
            h->sv = x;
            h->single = true;
            return;
        }
    }
    if (h->single) {
        h->mx.head = h->mn.head = 0;
        h->mx.len = h->mn.len = 1;
        h->mx.q[0].idx = h->mn.q[0].idx = h->fi;
        h->mx.q[0].val = h->mn.q[0].val = h->sv;
        h->single = false;
    }
    for (;;) {
        if (h->extend) {
            if (isfinite(x)) {
                double a = x > h->hi_w ? x : h->hi_w, b = x < h->lo_w ? x : h->lo_w;
                if (!(a - b > h->tol)) {
                    h->hi_w = a;
                    h->lo_w = b;
                    return;
                }
            }
            qa_flag_mark(&h->fl[F_FLAT], h->fi, j - 1);
            h->fi = j;
            h->extend = false;
            h->mx.len = h->mn.len = 0;
            continue; /* x starts the next window */
        }
        if (!isfinite(x)) {
            h->fi = j + 1;
            h->mx.len = h->mn.len = 0;
            return;
        }
        double a = h->mx.len && mono_front(&h->mx) > x ? mono_front(&h->mx) : x;
        double b = h->mn.len && mono_front(&h->mn) < x ? mono_front(&h->mn) : x;
        if (a - b > h->tol) {
            h->fi++;
            if (h->fi > j) { /* x itself does not fit (a negative tolerance) */
                h->mx.len = h->mn.len = 0;
                return;
            }
            mono_pop_to(&h->mx, h->fi);
            mono_pop_to(&h->mn, h->fi);
            continue;
        }
        mono_push(&h->mx, j, x, 1);
        mono_push(&h->mn, j, x, -1);
        if (j + 1 - h->fi >= h->win) {
            h->extend = true;
            h->hi_w = mono_front(&h->mx);
            h->lo_w = mono_front(&h->mn);
        }
        return;
    }
}

static inline double min2(double a, double b) { return b < a ? b : a; }
static inline double max2(double a, double b) { return b > a ? b : a; }

/* Median of 5: of x0..x3, the smallest and the largest lie on opposite
 * sides of the median of all five, so dropping them leaves it: the median
 * of x4 and the middle two of x0..x3. Samples with a NaN: insertion sort
 * (its NaN behaviour is the one the tests know). */
static double median5(const double *x)
{
    if (!isfinite(x[0] + x[1] + x[2] + x[3] + x[4])) {
        double a[5];
        memcpy(a, x, sizeof a);
        for (int i = 1; i < 5; i++)
            for (int j = i; j > 0 && a[j - 1] > a[j]; j--) {
                double t = a[j];
                a[j] = a[j - 1];
                a[j - 1] = t;
            }
        return a[2];
    }
    double f = max2(min2(x[0], x[1]), min2(x[2], x[3]));
    double g = min2(max2(x[0], x[1]), max2(x[2], x[3]));
    double lo = min2(f, g), hi = max2(f, g);
    return x[4] < lo ? lo : x[4] > hi ? hi : x[4];
}

/* spike at i: x[i] far from the 5-point running median (the window shrinks
 * to the first or last five samples at the ends) against the robust scale
 * of the first differences. */
static void spike_at(chan *h, int64_t i, double xi, const double *w5)
{
    double r = fabs(xi - median5(w5));
    if (!isfinite(r))
        return;
    if (r > h->thr_hi)
        qa_flag_mark(&h->fl[F_SPIKE], i, i);
    else if (r > h->thr_lo)
        h->ambiguous = true;
}

static void spike_step(chan *h, int64_t j, double x)
{
    if (j < 5)
        h->first5[j] = x;
    h->last5[0] = h->last5[1];
    h->last5[1] = h->last5[2];
    h->last5[2] = h->last5[3];
    h->last5[3] = h->last5[4];
    h->last5[4] = x;
    if (j == 4) {
        spike_at(h, 0, h->first5[0], h->first5);
        spike_at(h, 1, h->first5[1], h->first5);
    }
    if (j >= 4 && j - 2 + 2 < h->n)
        spike_at(h, j - 2, h->last5[2], h->last5);
}

static bool in_gap(const cJSON *gaps, double t)
{
    const cJSON *g;
    cJSON_ArrayForEach(g, gaps) {
        double a = sr_json_number_or(g, "t_start", NAN), b = sr_json_number_or(g, "t_end", NAN);
        if (t >= a - 1e-12 && t < b - 1e-12)
            return true;
    }
    return false;
}

/* ---- the checks over a window of finite samples (qa_block.c) ---- */

static void sat_finite(chan *h, const double *v, size_t n)
{
    double top = h->rmax - h->stol, bottom = h->low_end ? h->rmin + h->stol : -INFINITY;
    for (size_t k = 0; k < n; k++)
        if (v[k] >= top || v[k] <= bottom)
            qa_flag_mark(&h->fl[F_SAT], h->pos + (int64_t)k, h->pos + (int64_t)k);
}

/* The runs of equal values in a finite window: a run that ends matters
 * only at the channel's maximum or minimum, so only the runs that start on
 * one are followed (found by qa_first_equal, vectorised), besides the run
 * carried in and the last one (carried out). The same calls to clip_run_end
 * as taking every sample in turn, with the same run. */
static void clip_finite(chan *h, const double *v, size_t n)
{
    size_t k = 0;
    if (n == 0)
        return;
    if (h->cstart >= 0) {
        while (k < n && v[k] == h->cv)
            k++;
        if (k == n)
            return;
        clip_run_end(h, h->pos + (int64_t)k); /* (it checks the value) */
    }
    /* v[k] starts a run; so does every first extreme after a non-extreme */
    for (;;) {
        size_t e = qa_first_equal(v, k, n, h->hi, h->lo), r = e + 1;
        if (e == n)
            break;
        while (r < n && v[r] == v[e])
            r++;
        h->cv = v[e];
        h->cstart = h->pos + (int64_t)e;
        if (r == n)
            return;
        clip_run_end(h, h->pos + (int64_t)r);
        k = r;
    }
    size_t last = n - 1;
    while (last > k && v[last - 1] == v[n - 1])
        last--;
    h->cv = v[n - 1];
    h->cstart = h->pos + (int64_t)last;
}

/* flat_step's common case in bulk: while each sample leaves the one-sample
 * window of the one before (|step| > tol, the same comparison), the window
 * just moves on; the first sample that stays goes through flat_step. */
static void flat_finite(chan *h, const double *v, size_t n)
{
    size_t k = 0;
    while (k < n) {
        if (h->single && !(0 > h->tol) && h->pos + (int64_t)k - h->fi == 1) {
            size_t i = qa_first_step_within(v, k, n, h->sv, h->tol);
            if (i > k) {
                h->fi = h->pos + (int64_t)i - 1;
                h->sv = v[i - 1];
            }
            if ((k = i) == n)
                break;
        }
        flat_step(h, h->pos + (int64_t)k, v[k]);
        k++;
    }
}

/* spike_step over the window: the residuals at once, then the few above
 * the lower threshold one by one */
static void spike_finite(chan *h, const double *v, size_t n)
{
    size_t k0 = 0;
    for (; k0 < n && h->pos + (int64_t)k0 < 5; k0++) /* the first five: first5 */
        spike_step(h, h->pos + (int64_t)k0, v[k0]);
    size_t m = n - k0;
    if (m > 0 && m + 4 > h->scap) {
        free(h->ext);
        h->scap = m + 4 > 8196 ? m + 4 : 8196;
        if (!(h->ext = malloc(2 * h->scap * sizeof *h->ext)))
            h->scap = 0;
    }
    if (m == 0 || !h->ext) {
        for (; k0 < n; k0++) /* (no memory for the window: one by one) */
            spike_step(h, h->pos + (int64_t)k0, v[k0]);
        return;
    }
    double *e = h->ext, *r = h->ext + h->scap;
    /* e: the four samples before the window's sample k0, then the window */
    memcpy(e, h->last5 + 1, 4 * sizeof *e);
    memcpy(e + 4, v + k0, m * sizeof *e);
    qa_spike_residuals(e, m, r);
    int64_t c0 = h->pos + (int64_t)k0 - 2; /* the sample r[0] is about */
    for (size_t i = qa_first_above(r, 0, m, h->thr_lo); i < m;
         i = qa_first_above(r, i + 1, m, h->thr_lo)) {
        if (!isfinite(r[i]))
            continue;
        if (r[i] > h->thr_hi)
            qa_flag_mark(&h->fl[F_SPIKE], c0 + (int64_t)i, c0 + (int64_t)i);
        else
            h->ambiguous = true;
    }
    memcpy(h->last5, e + m - 1, 5 * sizeof *e);
}

static void feed_checks(qa_stream *q, chan *h, const double *v, size_t n)
{
    const cJSON *gaps = h->gaps;
    if (qa_all_finite(v, n)) {
        if (h->do_sat)
            sat_finite(h, v, n);
        if (h->do_clip)
            clip_finite(h, v, n);
        if (h->do_flat)
            flat_finite(h, v, n);
        if (h->do_spike)
            spike_finite(h, v, n);
        return;
    }
    for (size_t k = 0; k < n; k++) {
        int64_t j = h->pos + (int64_t)k;
        double x = v[k];
        if (!isfinite(x) && !in_gap(gaps, sr_channel_time(h->c, j)))
            qa_flag_mark(&h->fl[F_NONF], j, j);
        if (h->do_sat && isfinite(x) &&
            (x >= h->rmax - h->stol || (h->low_end && x <= h->rmin + h->stol)))
            qa_flag_mark(&h->fl[F_SAT], j, j);
        if (h->do_clip && !(h->cstart >= 0 && x == h->cv)) {
            clip_run_end(h, j);
            h->cv = x;
            h->cstart = j;
        }
        if (h->do_flat)
            flat_step(h, j, x);
        if (h->do_spike)
            spike_step(h, j, x);
    }
}

/* The end of the check pass: open runs and windows close at n. */
static void checks_end(chan *h)
{
    if (h->do_clip)
        clip_run_end(h, h->n);
    if (h->do_flat && h->extend)
        qa_flag_mark(&h->fl[F_FLAT], h->fi, h->n - 1);
    if (h->do_spike)
        for (int64_t i = h->n - 2 > 2 ? h->n - 2 : 2; i < h->n; i++)
            if (i + 2 >= h->n)
                spike_at(h, i, h->last5[4 - (h->n - 1 - i)], h->last5);
    mono_free(&h->mx);
    mono_free(&h->mn);
}

/* ---- passes ---- */

void qa_stream_feed(qa_stream *q, size_t ch, const double *v, size_t n)
{
    chan *h = &q->ch[ch];
    switch (h->pass) {
    case P_STATS: feed_stats(h, v, n); break;
    case P_ORDER: feed_order(h, v, n); break;
    case P_CHECK:
        feed_checks(q, h, v, n);
        if (h->coded)
            qa_codes_steps(h->codes, v, n);
        break;
    default: break;
    }
    h->pos += (int64_t)n;
}

/* ---- int16-coded channels (qa_codes.c) ---- */

static bool pending(const qa_order *o)
{
    return o->state != QA_ORDER_DONE;
}

/* After the first pass: p1/p99 from the code counts, and the interval of
 * the median |step| the check pass resolves. False: the general passes. */
static bool codes_begin(chan *h)
{
    static const int vi[4] = {O_P1A, O_P1B, O_P99A, O_P99B};
    int64_t vr[4], sr[2] = {pending(&h->ord[O_STA]) ? h->ord[O_STA].k : -1,
                            pending(&h->ord[O_STB]) ? h->ord[O_STB].k : -1};
    double vv[4];
    for (int i = 0; i < 4; i++)
        vr[i] = pending(&h->ord[vi[i]]) ? h->ord[vi[i]].k : -1;
    bool ok = qa_codes_resolve(h->codes, h->m_fin, h->m_step, vr, vv, sr, &h->med_lo, &h->med_hi);
    for (int i = 0; ok && i < 4; i++)
        if (vr[i] >= 0) {
            h->ord[vi[i]].value = vv[i];
            h->ord[vi[i]].state = QA_ORDER_DONE;
        }
    h->coded = ok && (sr[0] >= 0 || sr[1] >= 0);
    if (!h->coded) {
        qa_codes_free(h->codes);
        h->codes = NULL;
    }
    return ok;
}

/* After the check pass: the exact median |step| and sigma; false when the
 * check pass's decisions might differ from the exact threshold's. */
static bool codes_end(chan *h, const sr_qa_thresholds *t)
{
    double a = 0, b = 0;
    bool have_b = h->ord[O_STB].k >= 0;
    bool ok = qa_codes_step_rank(h->codes, h->ord[O_STA].k, &a) &&
              (!have_b || qa_codes_step_rank(h->codes, h->ord[O_STB].k, &b));
    double sigma = ok ? sigma_of(h, qa_percentile_value(a, b, h->fs, have_b)) : NAN;
    double thr = t->spike_z * sigma;
    ok = ok && !h->ambiguous && thr >= h->thr_lo && thr <= h->thr_hi;
    if (ok) {
        h->sigma = sigma;
        h->ord[O_STA].value = a;
        h->ord[O_STB].value = b;
    }
    qa_codes_free(h->codes);
    h->codes = NULL;
    h->coded = false;
    return ok;
}

/* The check states back to the start (the general passes follow). */
static void checks_reset(chan *h)
{
    for (int k = 0; k < 5; k++)
        qa_flag_drop(&h->fl[k]);
    h->cv = 0;
    h->cstart = -1;
    h->fi = 0;
    h->extend = h->single = false;
    h->hi_w = h->lo_w = h->sv = 0;
    h->ambiguous = false;
    memset(h->first5, 0, sizeof h->first5);
    memset(h->last5, 0, sizeof h->last5);
}

void qa_stream_code_map(qa_stream *q, size_t ch, double scale, double offset, bool has,
                        qa_cal_fn cal, const void *ctx)
{
    chan *h = &q->ch[ch];
    if (!h->is_switch && h->pass == P_STATS && h->n == 0 && !h->codes)
        h->codes = qa_codes_new(scale, offset, has, cal, ctx);
}

void qa_stream_feed_raw(qa_stream *q, size_t ch, const double *raw, size_t n)
{
    chan *h = &q->ch[ch];
    if (h->codes && h->pass == P_STATS)
        qa_codes_feed(h->codes, raw, n);
}

/* One channel's pass ended: what it needs next. */
static sr_status pass_end(qa_stream *q, chan *h, sr_error *err)
{
    sr_status s = SR_OK;
    bool coded = false;
    if (h->pass == P_STATS) {
        clip_min_run(h, &q->t);
        free(h->runs_small);
        h->runs_small = NULL;
        const char *src = h->c->source[0] ? h->c->source : h->c->name;
        h->gaps = cJSON_GetObjectItem(q->gaps_all, src);
        if (h->n == 0) {
            h->pass = P_DONE; /* no samples: no flags at all */
            return SR_OK;
        }
        order_setup(h);
        h->pass = P_ORDER;
        coded = h->codes && codes_begin(h);
    } else if (h->pass == P_ORDER) {
        qa_var_end(&h->vx);
        qa_var_end(&h->vs);
    } else if (h->pass == P_CHECK) {
        checks_end(h);
        if (!h->coded || codes_end(h, &q->t)) {
            h->pass = P_DONE;
            return SR_OK;
        }
        checks_reset(h); /* (rare: see codes_end) */
        order_setup(h);
        h->pass = P_ORDER;
    }
    /* switches have no checks that need the order statistics */
    if (h->pass == P_ORDER && (coded || orders_done(h) || h->is_switch)) {
        qa_var_free(&h->vx);
        qa_var_free(&h->vs);
        s = check_setup(h, &q->t, err);
        if (h->coded) {
            /* the spike thresholds of the median's two ends: a residual
             * outside both is decided in the check pass, one between them
             * sends the channel to the general passes (codes_end) */
            h->thr_lo = q->t.spike_z * sigma_of(h, h->med_lo);
            h->thr_hi = q->t.spike_z * sigma_of(h, h->med_hi);
        }
        h->pass = P_CHECK;
    }
    if (s == SR_OK && h->pass == P_ORDER && (!qa_var_begin(&h->vx) || !qa_var_begin(&h->vs)))
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "QA of %s", h->c->name);
    h->prev = NAN;
    return s;
}

bool qa_stream_next_pass(qa_stream *q, bool *want, sr_error *err, sr_status *status)
{
    bool more = false;
    *status = SR_OK;
    for (size_t i = 0; i < q->nch; i++) {
        chan *h = &q->ch[i];
        if (h->pass != P_DONE && *status == SR_OK)
            *status = pass_end(q, h, err);
        h->pos = 0;
        want[i] = h->pass != P_DONE;
        more |= want[i];
    }
    return more && *status == SR_OK;
}

void qa_stream_range(const qa_stream *q, size_t ch, double *lo, double *hi)
{
    *lo = q->ch[ch].lo;
    *hi = q->ch[ch].hi;
}

static cJSON *threshold_of(const chan *h, int which, const sr_qa_thresholds *t)
{
    cJSON *th = cJSON_CreateObject();
    switch (which) {
    case F_SAT:
        sr_json_add_number(th, "range_min", h->rmin);
        sr_json_add_number(th, "range_max", h->rmax);
        sr_json_add_number(th, "tolerance", h->stol);
        break;
    case F_CLIP: cJSON_AddNumberToObject(th, "min_samples", (double)h->min_run); break;
    case F_FLAT:
        cJSON_AddNumberToObject(th, "min_s", t->flat_min_s);
        sr_json_add_number(th, "max_variation", h->tol);
        break;
    case F_SPIKE:
        cJSON_AddNumberToObject(th, "z", t->spike_z);
        sr_json_add_number(th, "sigma", h->sigma);
        break;
    default: break;
    }
    return th;
}

cJSON *qa_stream_flags(qa_stream *q, size_t ch, const cJSON *gaps)
{
    chan *h = &q->ch[ch];
    cJSON *flags = cJSON_CreateArray();
    if (h->n == 0 || !h->fl[F_NONF].obj)
        return flags;
    qa_flag_end(&h->fl[F_NONF], flags, cJSON_CreateObject());
    /* the reader's gaps, as listed */
    qa_flag f;
    qa_flag_begin(&f, h->c, "gap", "fail");
    const cJSON *g;
    cJSON_ArrayForEach(g, gaps) {
        double a = sr_json_number_or(g, "t_start", NAN), b = sr_json_number_or(g, "t_end", NAN);
        if (f.nranges < QA_MAX_RANGES) {
            double r[2] = {a, b};
            cJSON_AddItemToArray(f.ranges, cJSON_CreateDoubleArray(r, 2));
        }
        f.nranges++;
        f.count += (int64_t)sr_json_number_or(g, "samples", 0);
    }
    f.open_from = -2;
    qa_flag_end(&f, flags, cJSON_CreateObject());
    bool on[5] = {true, h->do_sat, h->do_clip, h->do_flat, h->do_spike};
    for (int k = F_SAT; k <= F_SPIKE; k++) {
        if (on[k])
            qa_flag_end(&h->fl[k], flags, threshold_of(h, k, &q->t));
        else
            qa_flag_drop(&h->fl[k]);
    }
    return flags;
}

void qa_stream_free(qa_stream *q)
{
    if (!q)
        return;
    for (size_t i = 0; q->ch && i < q->nch; i++) {
        chan *h = &q->ch[i];
        free(h->runs_small);
        free(h->runs_big);
        qa_var_free(&h->vx);
        qa_var_free(&h->vs);
        qa_codes_free(h->codes);
        free(h->ext);
        mono_free(&h->mx);
        mono_free(&h->mn);
        for (int k = 0; k < 5; k++)
            qa_flag_drop(&h->fl[k]);
    }
    free(q->ch);
    free(q);
}
