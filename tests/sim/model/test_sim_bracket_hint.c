/* test_sim_bracket_hint — the drive tables' remembered-index lookup
 * (sim/model/bracket_hint.h) against the bisection it replaces (core's
 * sr_bracket, an independent implementation): on strictly increasing
 * tables of random spacing, for queries that walk forwards and backwards
 * by small steps (an integrator's stages, rejected tries, output samples),
 * jump anywhere, sit exactly on a node or lie outside the table, the index
 * must be the bisection's, whatever the hint was. Five tables per size
 * (seeds 1..5), sizes 2 (the smallest a table may have) to 9000 (a field
 * run's X(t) at 500 Hz over 18 s). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include "snowride/numerics.h"
#include "../../../sim/model/bracket_hint.h"
#include "testlib.h"

/* xorshift64*: reproducible on every platform */
static double urand(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ull) >> 11) / 9007199254740992.0;
}

/* One table, many queries: returns the number of mismatches. */
static long check_table(size_t n, uint64_t seed, long *nq)
{
    double *x = malloc(n * sizeof *x);
    if (!x)
        return 1;
    uint64_t s = seed * 0x9e3779b97f4a7c15ull + 1;
    x[0] = urand(&s) - 0.5;
    for (size_t i = 1; i < n; i++)
        x[i] = x[i - 1] + 1e-6 + 2e-3 * urand(&s) * (urand(&s) < 0.05 ? 100.0 : 1.0);
    double lo = x[0], hi = x[n - 1], span = hi - lo;
    size_t hint = (size_t)(urand(&s) * (double)n) + n; /* also beyond the table: clamped */
    long bad = 0;
    double q = lo;
    for (int i = 0; i < 20000; i++) {
        double u = urand(&s);
        if (u < 0.70)
            q += (urand(&s) - 0.3) * 4e-3;                     /* small steps, mostly forwards */
        else if (u < 0.85)
            q = lo + urand(&s) * span;                          /* jump */
        else if (u < 0.95)
            q = x[(size_t)(urand(&s) * (double)n) % n];         /* exactly on a node */
        else
            q = urand(&s) < 0.5 ? lo - urand(&s) : hi + urand(&s); /* outside */
        size_t want = sr_bracket(x, n, q), got = sr_bracket_hint(x, n, q, &hint);
        if (got != want) {
            if (bad < 5)
                printf("  n %zu seed %llu: q %.17g -> %zu, bisection %zu\n", n, (unsigned long long)seed, q, got,
                       want);
            bad++;
        }
        (*nq)++;
    }
    free(x);
    return bad;
}

int main(void)
{
    sr_test_begin("sim_bracket_hint");
    const size_t sizes[] = {2, 3, 5, 17, 400, 9000};
    long bad = 0, nq = 0;
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++)
        for (uint64_t seed = 1; seed <= 5; seed++)
            bad += check_table(sizes[k], seed, &nq);
    SR_CHECK(bad == 0, "hinted lookup equals the bisection on %ld queries (%ld differ)", nq, bad);
    /* the walk must be taken: a query in the next interval answers from the hint */
    double x[6] = {0, 1, 2, 3, 4, 5};
    size_t h = 1;
    SR_CHECK(sr_bracket_hint(x, 6, 2.5, &h) == 2 && h == 2, "next interval from hint 1: %zu", h);
    SR_CHECK(sr_bracket_hint(x, 6, 0.5, &h) == 0 && h == 0, "two intervals back from hint 2: %zu", h);
    return sr_test_end();
}
