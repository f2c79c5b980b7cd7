/* test_doe_descent.c — Phase 1's steepest descent (seed section 5.3.2,
 * Table 5.4, Fig. 5.5) on a known bowl y = sum w_j (xi_j - xi*_j)^2: the
 * linear model of a two-level design gives the exact gradient at the centre
 * (the squares alias with the intercept), so the path is checkable: it
 * improves step by step, stops at the first step that does not, the key
 * factor moves one half-range per step, re-centring keeps improving, no
 * factor is taken through zero, and the batch size (threads) does not change
 * the path. */
#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>
#include "snowride/doe.h"
#include "testlib.h"

static const double OPT[3] = {2.0, 0.5, -0.3}; /* the third optimum is below zero */
static const double W[3] = {1.0, 4.0, 2.0};

/* ctx: an atomic count of evaluations at C <= 0 (designs and steps). */
static sr_status bowl(void *ctx, size_t index, const double *x, double *y, sr_error *err)
{
    if (ctx && x[2] <= 0)
        atomic_fetch_add((atomic_int *)ctx, 1);
    (void)index;
    (void)err;
    double v = 0;
    for (int j = 0; j < 3; j++)
        v += W[j] * (x[j] - OPT[j]) * (x[j] - OPT[j]);
    *y = v;
    return SR_OK;
}

int main(void)
{
    sr_test_begin("doe_descent");
    sr_doe_factors fs = {0};
    sr_error e;
    sr_doe_factors_add(&fs, "A", "p.a", 0.8, 1.2, &e);
    sr_doe_factors_add(&fs, "B", "p.b", 0.8, 1.2, &e);
    sr_doe_factors_add(&fs, "C", "p.c", 0.8, 1.2, &e);
    sr_doe_descent r, r3;
    atomic_int nonpositive = 0;
    SR_CHECK(sr_doe_descent_run(&fs, bowl, &nonpositive, 1, 4, 40, &r, &e) == SR_OK,
             "descent runs");
    SR_CHECK(r.nseq == 4, "four sequences (got %d)", r.nseq);
    /* Sequence 1 at the centre (1,1,1): gradient 2 w (1 - opt) = (-2, 4, 5.2);
     * coded b = gradient x 0.2; key C (largest |b|) moves -0.2 per step. */
    sr_check_close("sequence 1 key factor is C", (double)r.seq[0].key, 2.0, 0, "largest |b|");
    sr_check_close("C increment", r.seq[0].dnat[2], -0.2, 1e-12, "one coded unit (0.2)");
    sr_check_close("A increment", r.seq[0].dnat[0], 0.2 * 2.0 / 5.2, 1e-12,
                   "proportional: -step b_A/|b_C| x half-range");
    sr_check_close("B increment", r.seq[0].dnat[1], -0.2 * 4.0 / 5.2, 1e-12, "proportional");
    /* The path of sequence 1 improves until its best step, the next is worse. */
    int bad = 0, last = -1;
    double prev = INFINITY;
    for (size_t i = 0; i < r.nsteps && r.steps[i].seq == 1; i++) {
        if (r.steps[i].step <= r.seq[0].best_step)
            bad += !(r.steps[i].y < prev);
        prev = r.steps[i].y;
        last = r.steps[i].step;
    }
    SR_CHECK(bad == 0, "sequence 1 improves at every step up to the best (%d not)", bad);
    bool sign_stop = false;
    for (int j = 0; j < 3; j++)
        sign_stop |= r.seq[0].centre[j] + (last + 1) * r.seq[0].dnat[j] <= 0;
    SR_CHECK(last == r.seq[0].best_step + 1 || (last == r.seq[0].best_step && sign_stop),
             "sequence 1 stops at the first step that does not improve, or before a factor "
             "would change sign (last %d, best %d)", last, r.seq[0].best_step);
    bool monotone = true;
    for (int q = 1; q < r.nseq; q++)
        monotone &= r.seq[q].best <= r.seq[q - 1].best;
    SR_CHECK(monotone, "re-centring: each sequence's best is no worse than the previous");
    double y0, y1;
    double c0[3] = {1, 1, 1};
    bowl(NULL, 0, c0, &y0, NULL);
    bowl(NULL, 0, r.centre, &y1, NULL);
    /* the best reachable with C > 0 is 2 x 0.3^2 = 0.18 */
    SR_CHECK(y1 < 0.2 * y0 && y1 > 0.18, "the final centre cut the response fivefold within the "
             "reachable region (%g -> %g)", y0, y1);

    int crossed = 0;
    for (size_t i = 0; i < r.nsteps; i++)
        crossed += r.steps[i].x[2] <= 0;
    SR_CHECK(crossed == 0 && atomic_load(&nonpositive) == 0,
             "no step and no design point takes C through zero toward its optimum -0.3 "
             "(%d evaluations at C <= 0)", atomic_load(&nonpositive));
    SR_CHECK(sr_doe_descent_run(&fs, bowl, NULL, 3, 4, 40, &r3, &e) == SR_OK, "3 threads");
    bool same = r3.nseq == r.nseq && !memcmp(r3.centre, r.centre, sizeof(double) * 3);
    SR_CHECK(same, "batches of 3 runs give the same path as 1 (centre %g,%g,%g vs %g,%g,%g)",
             r3.centre[0], r3.centre[1], r3.centre[2], r.centre[0], r.centre[1], r.centre[2]);
    sr_doe_descent_free(&r3);
    sr_doe_descent_free(&r);
    SR_CHECK(sr_doe_descent_run(&fs, bowl, NULL, 1, 0, 10, &r, &e) == SR_E_INVALID,
             "zero sequences refused");
    return sr_test_end();
}
