/* bracket_hint.h — sr_bracket (core/resample.c: the i with x[i] <= xq <
 * x[i+1] by bisection) from a remembered index. The drive inputs look up a
 * time table (the track driver's X(t), a torque table) at every RHS call;
 * consecutive calls of an integrator fall in the same or a neighbouring
 * interval, so a walk of a few intervals from the last answer finds it, and
 * anything further falls back to the bisection itself. For a strictly
 * increasing x (sr_drive_track_check, sr_sim_new check it) the interval
 * holding xq is unique, so the answer is sr_bracket's exactly, for any hint
 * (tests/sim/model/test_sim_bracket_hint.c checks that on random queries). */
#ifndef SNOWRIDE_SIM_BRACKET_HINT_H
#define SNOWRIDE_SIM_BRACKET_HINT_H

#include <stddef.h>
#include "snowride/numerics.h"

#define SR_BRACKET_WALK 4 /* intervals walked before bisecting */

/* n >= 2; *hint any value (updated to the answer). */
static inline size_t sr_bracket_hint(const double *x, size_t n, double xq, size_t *hint)
{
    size_t i = *hint < n - 1 ? *hint : n - 2;
    if (x[i] <= xq) {
        /* x[i] <= xq holds at every i walked: the first x[i+1] > xq ends it */
        for (int k = 0; k <= SR_BRACKET_WALK; k++) {
            if (xq < x[i + 1]) {
                *hint = i;
                return i;
            }
            if (i + 2 >= n)
                break; /* xq >= x[n-1]: the bisection's answer */
            i++;
        }
    } else {
        /* x[i] > xq: the first x[i-1] <= xq below ends it */
        for (int k = 0; k < SR_BRACKET_WALK && i > 0; k++) {
            i--;
            if (x[i] <= xq) {
                *hint = i;
                return i;
            }
        }
    }
    i = sr_bracket(x, n, xq);
    *hint = i;
    return i;
}

#endif
