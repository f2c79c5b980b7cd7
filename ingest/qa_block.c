/* qa_block.c — branch-free loops over a window of samples for the QA's
 * checks (qa_stream.c): the compiler vectorises them, so the check pass
 * costs a few instructions per sample where the state machines took a
 * function call and a dozen branches (issue 18: convert within 4x the I/O
 * bound). Each computes exactly what the per-sample code computes (the same
 * IEEE operations on the same operands; x86's minpd/maxpd are the
 * comparisons written below), so the flags do not move. */
#include "qa_internal.h"

#include <math.h>
#include <string.h>

/* gcc on x86-64: also compiled for AVX2 (4 doubles per instruction; the
 * loader picks it when the CPU has it; same arithmetic, no fused
 * multiply-add: -std=c11 keeps -ffp-contract=off) */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define QA_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define QA_CLONES
#endif

#define EXP_MASK 0x7ff0000000000000ULL /* all ones: an infinity or a NaN */

QA_CLONES
bool qa_all_finite(const double *v, size_t n)
{
    uint64_t bad = 0;
    for (size_t i = 0; i < n; i++) {
        uint64_t b;
        memcpy(&b, &v[i], sizeof b);
        bad |= (b & EXP_MASK) == EXP_MASK;
    }
    return !bad;
}

static inline double min2(double a, double b) { return b < a ? b : a; }
static inline double max2(double a, double b) { return b > a ? b : a; }

/* r[i] = |e[i+2] - median(e[i..i+4])| for i < m (e holds m + 4 finite
 * values): qa_stream.c median5's network (of e[i..i+3], the smallest and
 * the largest lie on opposite sides of the median of all five, so it is the
 * median of e[i+4] and their middle two). */
QA_CLONES
void qa_spike_residuals(const double *e, size_t m, double *r)
{
    for (size_t i = 0; i < m; i++) {
        double x0 = e[i], x1 = e[i + 1], x2 = e[i + 2], x3 = e[i + 3], x4 = e[i + 4];
        double f = max2(min2(x0, x1), min2(x2, x3));
        double g = min2(max2(x0, x1), max2(x2, x3));
        double lo = min2(f, g), hi = max2(f, g);
        double med = x4 < lo ? lo : x4 > hi ? hi : x4;
        r[i] = fabs(x2 - med);
    }
}


/* Four lanes' minima and maxima folded, in lane order, into *lo and *hi. */
static inline void fold_lanes(const double l[4], const double u[4], double *lo, double *hi)
{
    double a = l[0], b = u[0];
    for (int k = 1; k < 4; k++) {
        a = l[k] < a ? l[k] : a;
        b = u[k] > b ? u[k] : b;
    }
    *lo = a;
    *hi = b;
}

/* The running minimum and maximum after v (x < lo ? x : lo, in order),
 * in four lanes merged at the end: the same values except that of equal
 * values the lanes may keep another one; only zeros of two signs differ
 * so, and the caller redoes a window whose result is a zero in order.
 * steps: of |v[i] - v[i-1]|, i >= 1, instead (never -0: fabs). */
static inline double element(const double *v, size_t i, bool steps)
{
    return steps ? fabs(v[i] - v[i - 1]) : v[i];
}

QA_CLONES
static void range_lanes(const double *v, size_t n, bool steps, double *lo, double *hi)
{
    double l[4] = {*lo, *lo, *lo, *lo}, u[4] = {*hi, *hi, *hi, *hi};
    size_t i = steps ? 1 : 0;
    for (; i + 4 <= n; i += 4)
        for (int k = 0; k < 4; k++) {
            double x = element(v, i + (size_t)k, steps);
            l[k] = x < l[k] ? x : l[k];
            u[k] = x > u[k] ? x : u[k];
        }
    for (; i < n; i++) {
        double x = element(v, i, steps);
        l[0] = x < l[0] ? x : l[0];
        u[0] = x > u[0] ? x : u[0];
    }
    fold_lanes(l, u, lo, hi);
}

void qa_range(const double *v, size_t n, double *lo, double *hi)
{
    range_lanes(v, n, false, lo, hi);
}

void qa_step_range(const double *v, size_t n, double *lo, double *hi)
{
    range_lanes(v, n, true, lo, hi);
}

/* ---- the first sample that meets a condition ----
 * Each condition is written as a loop that fills a byte mask (vectorised),
 * over blocks that grow from 64 to 4096 samples (a hit near the start costs
 * little, a long stretch without one a few instructions a sample), and the
 * mask is searched with memchr. */

typedef struct scan {
    const double *v;
    double a, b;
} scan;
typedef void (*mask_fn)(const scan *c, size_t from, size_t to, unsigned char *m);

#define MASK_MAX 4096

static size_t first_hit(const scan *c, mask_fn fn, size_t from, size_t n)
{
    unsigned char m[MASK_MAX];
    size_t blk = 64;
    while (from < n) {
        size_t to = n - from < blk ? n : from + blk;
        fn(c, from, to, m);
        const unsigned char *p = memchr(m, 1, to - from);
        if (p)
            return from + (size_t)(p - m);
        from = to;
        blk = blk < MASK_MAX ? 2 * blk : MASK_MAX;
    }
    return n;
}

QA_CLONES
static void mask_above(const scan *c, size_t from, size_t to, unsigned char *m)
{
    const double *v = c->v + from;
    double t = c->a;
    for (size_t i = 0; i < to - from; i++)
        m[i] = v[i] > t;
}

/* (from >= 1 for the step masks: v[from - 1] is read) */
QA_CLONES
static void mask_step_within(const scan *c, size_t from, size_t to, unsigned char *m)
{
    const double *v = c->v + from;
    double t = c->a;
    for (size_t i = 0; i < to - from; i++)
        m[i] = !(fabs(v[i] - v[i - 1]) > t);
}

QA_CLONES
static void mask_repeat(const scan *c, size_t from, size_t to, unsigned char *m)
{
    const double *v = c->v + from;
    for (size_t i = 0; i < to - from; i++)
        m[i] = v[i] == v[i - 1];
}

QA_CLONES
static void mask_equal(const scan *c, size_t from, size_t to, unsigned char *m)
{
    const double *v = c->v + from;
    double a = c->a, b = c->b;
    for (size_t i = 0; i < to - from; i++)
        m[i] = (v[i] == a) | (v[i] == b);
}

QA_CLONES
static void mask_step_in(const scan *c, size_t from, size_t to, unsigned char *m)
{
    const double *v = c->v + from;
    double lo = c->a, hi = c->b;
    for (size_t i = 0; i < to - from; i++) {
        double d = fabs(v[i] - v[i - 1]);
        m[i] = (d >= lo) & (d <= hi);
    }
}

size_t qa_first_above(const double *r, size_t from, size_t m, double t)
{
    return first_hit(&(scan){r, t, 0}, mask_above, from, m);
}

size_t qa_first_step_within(const double *v, size_t from, size_t n, double prev, double t)
{
    if (from == 0 && n > 0) {
        if (!(fabs(v[0] - prev) > t))
            return 0;
        from = 1;
    }
    return first_hit(&(scan){v, t, 0}, mask_step_within, from, n);
}

size_t qa_first_repeat(const double *v, size_t from, size_t n)
{
    return first_hit(&(scan){v, 0, 0}, mask_repeat, from, n);
}

size_t qa_first_equal(const double *v, size_t from, size_t n, double a, double b)
{
    return first_hit(&(scan){v, a, b}, mask_equal, from, n);
}

size_t qa_first_step_in(const double *v, size_t from, size_t n, double lo, double hi)
{
    return first_hit(&(scan){v, lo, hi}, mask_step_in, from, n);
}
