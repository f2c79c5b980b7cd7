/* comparable.h — does a simulation compare like with like (issue 13)? A
 * ratio of ride metrics means something only when the simulation rode the
 * same stretch of trail at the same speed as the field run. For each
 * simulated series of a comparison this measures, and says so:
 *   - the median forward speed (Vxl) over the comparison window, sim / field;
 *   - the trail distance range each series covers, and how much of the
 *     field run's range on its segment the simulation covers (the segment:
 *     between the field run's first and last time-flag events, the limits of
 *     §2.4.2; the whole run without two flags), that range cut to the part
 *     the segment's profile can carry the whole vehicle over (as the
 *     simulations record it: extra.sim join_x, cut "profile end"), which is
 *     also the stretch the comparison window is cut to;
 *   - whether a "simulation" is in fact a field recording (ingested, no
 *     extra.sim); one of another segment (its flag-to-flag length differs
 *     from the field's by more than the tolerance) is refused.
 * A difference over the tolerance (default 10 %) is a warning. */
#ifndef SNOWRIDE_COMPARABLE_H
#define SNOWRIDE_COMPARABLE_H

#include <stdbool.h>
#include <stddef.h>
#include "snowride/compare.h"
#include "snowride/runstore.h"
#include "snowride/status.h"

#define SR_COMPARABLE_TOL 0.10
#define SR_COMPARABLE_MAX_WARN 16

typedef struct sr_comparable {
    size_t nseries;
    char label[SR_CMP_MAX_SERIES][64];
    double v_median[SR_CMP_MAX_SERIES];  /* m/s, median Vxl in the window (NaN: no Vxl) */
    double x_lo[SR_CMP_MAX_SERIES], x_hi[SR_CMP_MAX_SERIES];  /* m, trail range covered */
    double field_lo, field_hi;           /* m, the field run's range on its segment */
    double use_lo, use_hi;               /* m, the part of it the profile carries the vehicle over */
    double profile_share;                /* (use_hi - use_lo) / (field_hi - field_lo) */
    bool field_flags;                    /* that range is flag to flag */
    double speed_ratio[SR_CMP_MAX_SERIES];  /* sim / field median speed (series >= 1) */
    double coverage[SR_CMP_MAX_SERIES];     /* share of [use_lo, use_hi] the sim covers */
    bool recording[SR_CMP_MAX_SERIES];      /* the series is a field recording */
    double tol;
    size_t nwarn;
    char warn[SR_COMPARABLE_MAX_WARN][256];
} sr_comparable;

/* Check runs[1..n) against runs[0] over the comparison c (same runs, same
 * order). SR_E_MISMATCH naming `what` when a "simulation" is a field
 * recording of another segment; otherwise SR_OK with the warnings in out. */
sr_status sr_comparable_check(const sr_run *const *runs, size_t n, const sr_cmp *c, double tol,
                              const char *what, sr_comparable *out, sr_error *err);

/* metrics.json object of the check. */
struct cJSON;
struct cJSON *sr_comparable_json(const sr_comparable *k);

#endif
