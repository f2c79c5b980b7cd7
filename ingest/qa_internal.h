/* qa_internal.h — the parts of the QA (qa.h) shared by its files: flags
 * under construction, exact order statistics in passes (qa_order.c) and the
 * per-channel checks fed in windows (qa_stream.c). Private to ingest. */
#ifndef SNOWRIDE_QA_INTERNAL_H
#define SNOWRIDE_QA_INTERNAL_H

#include <stdbool.h>
#include <stdint.h>
#include <cjson/cJSON.h>
#include "snowride/qa.h"
#include "snowride/runstore.h"

#define QA_MAX_RANGES 50     /* ranges kept per flag; "count" has them all */

/* A flag under construction: ranges of flagged sample indices (given in
 * increasing order). */
typedef struct qa_flag {
    cJSON *obj, *ranges;
    int64_t count, nranges;
    int64_t open_from, last;
    const sr_channel *ch;
} qa_flag;
void qa_flag_begin(qa_flag *f, const sr_channel *ch, const char *check, const char *severity);
void qa_flag_mark(qa_flag *f, int64_t a, int64_t b);
/* Attach to flags when anything was marked; otherwise discard (threshold
 * is consumed either way). */
void qa_flag_end(qa_flag *f, cJSON *flags, cJSON *threshold);
/* A flag begun but never ended (a channel without those checks). */
void qa_flag_drop(qa_flag *f);

/* ---- exact k-th smallest (0-based) in passes (qa_order.c) ---- */
#define QA_ORDER_BINS1 32768  /* first pass, shared by a variable's ranks */
#define QA_ORDER_BINS 4096    /* later passes, per rank */
#define QA_ORDER_CAP 4096     /* values collected to pick a rank from */
#define QA_ORDER_DEPTH 12
enum { QA_ORDER_LEVEL1, QA_ORDER_HIST, QA_ORDER_COLLECT, QA_ORDER_DONE };
typedef struct qa_level {
    double lo, scale;      /* bin = floor((x - lo) * scale), clamped to [0, nb) */
    int nb, j;             /* bins; the one kept */
} qa_level;
typedef struct qa_bin {
    double first;          /* the bin's value, NaN once its values differ */
    uint64_t count;        /* (side by side with first: one cache line a value) */
} qa_bin;
typedef struct qa_hist {
    qa_level lev;
    qa_bin *bin;
} qa_hist;
typedef struct qa_order {
    int64_t k, r;          /* global rank; rank inside the current set */
    int state, depth;
    qa_level lev[QA_ORDER_DEPTH];
    qa_hist h;
    double *vals;
    int64_t nvals;
    double value;          /* the answer once state == QA_ORDER_DONE */
} qa_order;
typedef struct qa_var {
    double lo, hi;         /* every value's range (from the pass before) */
    qa_level l1;
    qa_hist h1;
    qa_order *t[4];
    int nt;
    bool deep;             /* a rank past the first level (this pass) */
} qa_var;
void qa_var_init(qa_var *v, double lo, double hi);
/* Rank k of the variable wanted in o (k < 0: none; o done at once). */
void qa_var_want(qa_var *v, qa_order *o, int64_t k);
bool qa_var_pending(const qa_var *v);
bool qa_var_begin(qa_var *v);   /* before a pass; false: out of memory */
void qa_var_add(qa_var *v, double x);
void qa_var_end(qa_var *v);
void qa_var_free(qa_var *v);
void qa_order_free(qa_order *o);
/* Type 7 (Hyndman & Fan; numpy's default): h = (m-1)p/100, the ranks
 * floor(h) and floor(h) + 1 and the weight f = h - floor(h). */
void qa_percentile_ranks(int64_t m, double p, int64_t *lo, double *f);
double qa_percentile_value(double a, double b, double f, bool have_b);

/* ---- int16-coded channels: order statistics from code counts (qa_codes.c) ---- */
typedef void (*qa_cal_fn)(const void *ctx, double *x, size_t n);
typedef struct qa_codes qa_codes;
/* Values decoded as (double)code * scale + offset (has false: (double)code),
 * then calibrated in place by cal(ctx, ...) (NULL: none). NULL: no memory
 * or an unusable form. */
qa_codes *qa_codes_new(double scale, double offset, bool has, qa_cal_fn cal, const void *ctx);
void qa_codes_free(qa_codes *k);
/* The first pass: the decoded values (before calibration; NaN = gap fill). */
void qa_codes_feed(qa_codes *k, const double *raw, size_t n);
/* After the first pass (m_fin finite values, m_step finite steps): the
 * values of ranks vr[i] (>= 0) into vv[i], exact; for the step ranks sr[j]
 * (>= 0) the interval [*ilo, *ihi] that holds them when the steps keep the
 * order of their code differences. False: take the general passes. */
bool qa_codes_resolve(qa_codes *k, int64_t m_fin, int64_t m_step, const int64_t vr[4],
                      double vv[4], const int64_t sr[2], double *ilo, double *ihi);
/* The check pass: the calibrated values, for the steps inside the interval. */
void qa_codes_steps(qa_codes *k, const double *x, size_t n);
/* After it: the step of rank r, exact; false when r fell outside. */
bool qa_codes_step_rank(const qa_codes *k, int64_t r, double *value);
/* Distinct step values kept (tests lower it to reach the general path). */
extern size_t qa_codes_hash_max;

/* ---- loops over a window of samples, vectorised (qa_block.c) ---- */
bool qa_all_finite(const double *v, size_t n);
/* r[i] = |e[i+2] - median of e[i..i+4]| for i < m; e holds m + 4 finite values. */
void qa_spike_residuals(const double *e, size_t m, double *r);
/* The running minimum and maximum of v (of its steps |v[i] - v[i-1]|)
 * folded into *lo, *hi; of equal values another may be kept (only zeros of
 * two signs show it). */
void qa_range(const double *v, size_t n, double *lo, double *hi);
void qa_step_range(const double *v, size_t n, double *lo, double *hi);
/* The first i in [from, n) with !(|v[i] - v[i-1]| > t), v[-1] = prev; with
 * v[i] == v[i-1] (from >= 1); with v[i] equal to a or b; else n. */
size_t qa_first_step_within(const double *v, size_t from, size_t n, double prev, double t);
size_t qa_first_repeat(const double *v, size_t from, size_t n);
size_t qa_first_equal(const double *v, size_t from, size_t n, double a, double b);
/* The first i in [from, n), from >= 1, with lo <= |v[i] - v[i-1]| <= hi, else n. */
size_t qa_first_step_in(const double *v, size_t from, size_t n, double lo, double hi);
/* The first i in [from, m) with r[i] > t, else m. */
size_t qa_first_above(const double *r, size_t from, size_t m, double t);

/* ---- the per-sample checks in passes over the data (qa_stream.c) ---- */
typedef struct qa_stream qa_stream;
/* The channels' metadata (quantity, rate, qa "range") must be final; the
 * sample counts are learnt in the first pass. gaps_all: run.json
 * extra.ingest.gaps. */
sr_status qa_stream_new(const sr_run *run, const sr_qa_thresholds *t, qa_stream **out,
                        sr_error *err);
void qa_stream_feed(qa_stream *q, size_t ch, const double *v, size_t n);
/* Channel ch is int16-coded (qa_codes_new's arguments): its first pass
 * also takes the decoded values, before calibration, through
 * qa_stream_feed_raw, and its order statistics come from code counts. */
void qa_stream_code_map(qa_stream *q, size_t ch, double scale, double offset, bool has,
                        qa_cal_fn cal, const void *ctx);
void qa_stream_feed_raw(qa_stream *q, size_t ch, const double *raw, size_t n);
/* Ends a pass; true when another is needed, want[ch] = channel ch needs it. */
bool qa_stream_next_pass(qa_stream *q, bool *want, sr_error *err, sr_status *status);
/* Finite minimum and maximum of a channel (after the first pass). */
void qa_stream_range(const qa_stream *q, size_t ch, double *lo, double *hi);
/* After the last pass: each channel's flags, in the order of the checks. */
cJSON *qa_stream_flags(qa_stream *q, size_t ch, const cJSON *gaps);
void qa_stream_free(qa_stream *q);

/* One pass over the wanted channels' samples: qa_stream_feed each. */
typedef sr_status (*qa_source_fn)(void *user, qa_stream *q, const bool *want, sr_error *err);
/* The passes after the first (already fed) from src, then qa.json as
 * sr_qa_run gives it (GPS checks use the data of the GPS channels, which
 * must be in memory). Takes q. */
sr_status qa_complete(sr_run *run, qa_stream *q, const sr_qa_thresholds *t, qa_source_fn src,
                      void *user, cJSON **qa_json, int *nfail, int *nwarn, sr_error *err);
/* Marks (need[i] = true) the channels the GPS check reads whole. */
void qa_gps_channels(const sr_run *run, bool *need);

#endif
