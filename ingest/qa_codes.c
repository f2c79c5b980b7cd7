/* qa_codes.c — the QA's order statistics of an int16-coded channel from
 * histograms of its codes, built while it is decoded (issue 18: no read-back
 * pass for p1/p99 and the median |step|).
 *
 * An eDAQ integer channel's values are (double)code * scale + offset
 * (sie.h sr_sie_channel_int16) and then calibrated (ingest_calib_apply):
 * every value is T[code] for one function T of 65536 codes. So
 *   - p1/p99: a count per code gives the exact multiset of the values; the
 *     present codes sorted by T[code] (one sort of <= 65536 values, or none
 *     when T is monotone, as an affine map is, reversed for a negative
 *     scale) give every order statistic exactly, the value a full sort of
 *     the calibrated doubles gives, so the type-7 percentile is bit-identical
 *     to sr_percentile;
 *   - median |step|: a count per |code difference| d says which d holds the
 *     wanted rank; the steps of that d (and of the next rank's) lie in the
 *     interval [min, max] of |T[c + d] - T[c]| over present codes. The check
 *     pass then counts the steps below that interval and collects the
 *     distinct step values inside it with their counts (a hash table); the
 *     rank is exact when it falls inside (always so when T keeps the steps
 *     ordered by d, as an affine map does up to rounding far below one code).
 * Every assumption is checked, none trusted: each decoded value must equal
 * its code's form bit for bit, the counts must add up to the QA's own
 * counts, the rank must fall inside the collected interval, the table must
 * not overflow; otherwise the caller takes the general passes (qa_order.c).
 * Memory: 2 x 256 KiB while decoding, 384 KiB in the check pass. */
#include "qa_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NCODES 65536
#define CODE_NONE INT32_MIN
#define HASH_BITS 15
#define HASH_MAX_LOAD 24576 /* 3/4 of 2^15 slots */
#define KEY_EMPTY UINT64_MAX /* a NaN pattern: never a step value */
#define CODE_CHUNK 4096

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define QA_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define QA_CLONES
#endif

struct qa_codes {
    double s, o, inv_s;
    bool has, ok;
    qa_cal_fn cal;
    const void *cal_ctx;
    uint32_t *hist, *dhist;   /* per code + 32768, per |code difference| */
    int32_t prev;             /* previous code, CODE_NONE after a gap */
    /* the check pass */
    double ilo, ihi, prevx;
    int64_t below, inside;
    uint64_t *key;
    uint32_t *cnt;
    size_t nkeys;
    bool overflow;
};

size_t qa_codes_hash_max = HASH_MAX_LOAD;

qa_codes *qa_codes_new(double scale, double offset, bool has, qa_cal_fn cal, const void *ctx)
{
    if (has && !(isfinite(scale) && isfinite(offset) && scale != 0))
        return NULL;
    qa_codes *k = calloc(1, sizeof *k);
    if (!k)
        return NULL;
    *k = (qa_codes){.s = has ? scale : 1.0, .o = has ? offset : 0.0, .has = has, .ok = true,
                    .cal = cal, .cal_ctx = ctx, .prev = CODE_NONE};
    k->inv_s = 1.0 / k->s;
    k->hist = calloc(NCODES, sizeof *k->hist);
    k->dhist = calloc(NCODES, sizeof *k->dhist);
    if (!k->hist || !k->dhist) {
        qa_codes_free(k);
        return NULL;
    }
    return k;
}

void qa_codes_free(qa_codes *k)
{
    if (!k)
        return;
    free(k->hist);
    free(k->dhist);
    free(k->key);
    free(k->cnt);
    free(k);
}

/* The decoder's value of code c, computed as the decoder computes it
 * (without a transform s = 1, o = 0: (double)c * 1 + 0 has the bits of
 * (double)c, +0 included). */
static inline double code_value(const qa_codes *k, int32_t c)
{
    return (double)c * k->s + k->o;
}

static inline bool same_bits(double a, double b)
{
    uint64_t x, y;
    memcpy(&x, &a, sizeof x);
    memcpy(&y, &b, sizeof y);
    return x == y;
}

/* The code of decoded value x, or CODE_NONE when x is no code's value. */
static inline int32_t code_of(const qa_codes *k, double x)
{
    double t = (x - k->o) * k->inv_s;
    if (!(t > -32769.0 && t < 32768.0))
        return CODE_NONE;
    /* (t is within rounding of the code: truncated, the code is c or a
     * neighbour; each is checked exactly) */
    int32_t c = (int32_t)t;
    if (c >= -32768 && c <= 32767 && same_bits(code_value(k, c), x))
        return c;
    for (int32_t e = c - 1; e <= c + 1; e += 2)
        if (e >= -32768 && e <= 32767 && same_bits(code_value(k, e), x))
            return e;
    return CODE_NONE;
}

#define ROUND_MAGIC 6755399441055744.0 /* 1.5 x 2^52: t + M has round(t) in its low bits */

/* The codes of a window without gap fills, in a loop the compiler
 * vectorises: false when any value is not its rounded code's value. */
QA_CLONES
static bool codes_exact(const double *raw, size_t n, double s, double o, double inv_s, int32_t *c)
{
    int64_t bad = 0;
    for (size_t i = 0; i < n; i++) {
        /* t + M holds round(t) in its low bits (|t| < 2^31; otherwise some
         * integer e, which the checks below refuse) */
        double u = (raw[i] - o) * inv_s + ROUND_MAGIC;
        int64_t ub, xb, rb;
        memcpy(&ub, &u, sizeof ub);
        int32_t e = (int32_t)(uint32_t)(uint64_t)ub;
        double x = (double)e * s + o;
        memcpy(&xb, &x, sizeof xb);
        memcpy(&rb, &raw[i], sizeof rb);
        /* e is the code when its value has raw's bits, e is an int16 and
         * raw no NaN (a gap fill; the sample-by-sample loop takes it) */
        bad |= (xb != rb) | ((uint32_t)(e + 32768) > 65535u) |
               ((rb & 0x7ff0000000000000LL) == 0x7ff0000000000000LL);
        c[i] = e;
    }
    return !bad;
}

static void codes_any(qa_codes *k, const double *raw, size_t n);

void qa_codes_feed(qa_codes *k, const double *raw, size_t n)
{
    if (!k->ok)
        return;
    int32_t cb[CODE_CHUNK];
    while (n > CODE_CHUNK) { /* (convert hands 64 Ki values at most) */
        qa_codes_feed(k, raw, CODE_CHUNK);
        raw += CODE_CHUNK;
        n -= CODE_CHUNK;
    }
    if (codes_exact(raw, n, k->s, k->o, k->inv_s, cb)) {
        uint32_t *hist = k->hist, *dhist = k->dhist;
        int32_t prev = k->prev;
        for (size_t i = 0; i < n; i++) {
            int32_t c = cb[i];
            hist[c + 32768]++;
            if (prev != CODE_NONE)
                dhist[c > prev ? c - prev : prev - c]++;
            prev = c;
        }
        k->prev = prev;
        return;
    }
    codes_any(k, raw, n);
}

/* A window with gap fills (or a value that is no code's: then the general
 * passes), sample by sample. */
static void codes_any(qa_codes *k, const double *raw, size_t n)
{
    uint32_t *hist = k->hist, *dhist = k->dhist;
    int32_t prev = k->prev;
    for (size_t i = 0; i < n; i++) {
        double x = raw[i];
        if (isnan(x)) { /* a gap's fill: the step chain restarts after it */
            prev = CODE_NONE;
            continue;
        }
        int32_t c = code_of(k, x);
        if (c == CODE_NONE) {
            k->ok = false;
            return;
        }
        hist[c + 32768]++;
        if (prev != CODE_NONE)
            dhist[c > prev ? c - prev : prev - c]++;
        prev = c;
    }
    k->prev = prev;
}

typedef struct vc {
    double v;
    uint64_t n;
} vc;

static int cmp_vc(const void *a, const void *b)
{
    double x = ((const vc *)a)->v, y = ((const vc *)b)->v;
    return (x > y) - (x < y);
}

/* T[c] for every code: the decoder's value, then the calibration, the
 * same function each decoded value went through. */
static double *code_table(const qa_codes *k)
{
    double *t = malloc(NCODES * sizeof *t);
    if (!t)
        return NULL;
    for (int32_t c = 0; c < NCODES; c++)
        t[c] = code_value(k, c - 32768);
    if (k->cal)
        k->cal(k->cal_ctx, t, NCODES);
    return t;
}

/* The present codes' values in increasing order with their counts. */
static vc *sorted_values(const qa_codes *k, const double *t, size_t *nv, uint64_t *total)
{
    vc *a = malloc(NCODES * sizeof *a);
    if (!a)
        return NULL;
    size_t m = 0;
    uint64_t sum = 0;
    bool up = true, down = true;
    for (int32_t c = 0; c < NCODES; c++) {
        if (!k->hist[c])
            continue;
        if (m) {
            up &= !(t[c] < a[m - 1].v);
            down &= !(t[c] > a[m - 1].v);
        }
        a[m++] = (vc){t[c], k->hist[c]};
        sum += k->hist[c];
    }
    if (!up && down) {
        for (size_t i = 0; i < m / 2; i++) {
            vc x = a[i];
            a[i] = a[m - 1 - i];
            a[m - 1 - i] = x;
        }
    } else if (!up) {
        qsort(a, m, sizeof *a, cmp_vc); /* (NaN values fail the count check) */
    }
    *nv = m;
    *total = sum;
    return a;
}

static double value_at(const vc *a, size_t m, int64_t r)
{
    uint64_t acc = 0;
    for (size_t i = 0; i < m; i++) {
        acc += a[i].n;
        if (acc > (uint64_t)r)
            return a[i].v;
    }
    return NAN;
}

/* The |code difference| holding step rank r. */
static int32_t step_bin(const qa_codes *k, int64_t r)
{
    uint64_t acc = 0;
    for (int32_t d = 0; d < NCODES; d++) {
        acc += k->dhist[d];
        if (acc > (uint64_t)r)
            return d;
    }
    return -1;
}

/* The range of |T[c + d] - T[c]| over the present codes. */
static void bin_range(const qa_codes *k, const double *t, int32_t d, double *lo, double *hi)
{
    for (int32_t c = 0; c + d < NCODES; c++)
        if (k->hist[c] && k->hist[c + d]) {
            double v = fabs(t[c + d] - t[c]);
            *lo = v < *lo ? v : *lo;
            *hi = v > *hi ? v : *hi;
        }
}

bool qa_codes_resolve(qa_codes *k, int64_t m_fin, int64_t m_step, const int64_t vr[4],
                      double vv[4], const int64_t sr[2], double *ilo, double *ihi)
{
    if (!k->ok)
        return false;
    double *t = code_table(k);
    size_t m = 0;
    uint64_t total = 0, dtotal = 0;
    vc *a = t ? sorted_values(k, t, &m, &total) : NULL;
    for (int32_t d = 0; d < NCODES; d++)
        dtotal += k->dhist[d];
    bool ok = a && total == (uint64_t)m_fin && dtotal == (uint64_t)m_step;
    for (int i = 0; ok && i < 4; i++)
        if (vr[i] >= 0)
            ok = isfinite(vv[i] = value_at(a, m, vr[i]));
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; ok && i < 2; i++)
        if (sr[i] >= 0) {
            int32_t d = step_bin(k, sr[i]);
            ok = d >= 0;
            if (ok)
                bin_range(k, t, d, &lo, &hi);
        }
    bool need_steps = sr[0] >= 0 || sr[1] >= 0;
    ok = ok && (!need_steps || lo <= hi);
    free(a);
    free(t);
    free(k->hist);
    free(k->dhist);
    k->hist = k->dhist = NULL;
    if (ok && need_steps) {
        k->key = malloc(((size_t)1 << HASH_BITS) * sizeof *k->key);
        k->cnt = calloc((size_t)1 << HASH_BITS, sizeof *k->cnt);
        ok = k->key && k->cnt;
        if (ok)
            memset(k->key, 0xff, ((size_t)1 << HASH_BITS) * sizeof *k->key);
    }
    k->ok = ok;
    k->ilo = *ilo = lo;
    k->ihi = *ihi = hi;
    k->prevx = NAN;
    return ok;
}

static void hash_add(qa_codes *k, double v)
{
    uint64_t b;
    memcpy(&b, &v, sizeof b);
    size_t mask = ((size_t)1 << HASH_BITS) - 1;
    size_t i = (size_t)((b * 0x9E3779B97F4A7C15ULL) >> (64 - HASH_BITS));
    while (k->key[i] != b && k->key[i] != KEY_EMPTY)
        i = (i + 1) & mask;
    if (k->key[i] == KEY_EMPTY) {
        if (k->nkeys >= qa_codes_hash_max) {
            k->overflow = true;
            return;
        }
        k->key[i] = b;
        k->nkeys++;
    }
    k->cnt[i]++;
}

/* The steps of a window without NaN below lo, counted in a loop the
 * compiler vectorises. */
QA_CLONES
static int64_t count_below(const double *x, size_t n, double lo)
{
    int64_t below = 0;
    for (size_t i = 1; i < n; i++)
        below += fabs(x[i] - x[i - 1]) < lo;
    return below;
}

void qa_codes_steps(qa_codes *k, const double *x, size_t n)
{
    if (!k->ok || k->overflow || !k->key || n == 0)
        return;
    double prev = k->prevx, lo = k->ilo, hi = k->ihi;
    int64_t below = k->below, inside = k->inside;
    if (qa_all_finite(x, n)) {
        double s = fabs(x[0] - prev); /* (NaN when prev is: no step) */
        below += s < lo;
        if (s >= lo && s <= hi) {
            inside++;
            hash_add(k, s);
        }
        below += count_below(x, n, lo);
        for (size_t i = qa_first_step_in(x, 1, n, lo, hi); i < n;
             i = qa_first_step_in(x, i + 1, n, lo, hi)) {
            inside++;
            hash_add(k, fabs(x[i] - x[i - 1]));
        }
        prev = x[n - 1];
        n = 0;
    }
    for (size_t i = 0; i < n; i++) {
        double v = x[i];
        if (isfinite(v) && isfinite(prev)) {
            double s = fabs(v - prev);
            if (s < lo) {
                below++;
            } else if (!(s > hi)) {
                inside++;
                hash_add(k, s);
            }
        }
        prev = v;
    }
    k->prevx = prev;
    k->below = below;
    k->inside = inside;
}

bool qa_codes_step_rank(const qa_codes *k, int64_t r, double *value)
{
    if (!k->ok || k->overflow || !k->key || r < k->below || r >= k->below + k->inside ||
        k->inside > (int64_t)UINT32_MAX)
        return false;
    vc *a = malloc((k->nkeys ? k->nkeys : 1) * sizeof *a);
    if (!a)
        return false;
    size_t m = 0;
    for (size_t i = 0; i < ((size_t)1 << HASH_BITS); i++)
        if (k->key[i] != KEY_EMPTY) {
            memcpy(&a[m].v, &k->key[i], sizeof a[m].v);
            a[m++].n = k->cnt[i];
        }
    qsort(a, m, sizeof *a, cmp_vc);
    *value = value_at(a, m, r - k->below);
    free(a);
    return isfinite(*value);
}
