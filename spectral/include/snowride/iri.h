/* iri.h — International Roughness Index of a longitudinal profile (ASTM
 * E1926-08; Sayers 1995): the golden-car quarter car (k1 = 653, k2 = 63.3,
 * c = 6.0 1/s^2, 1/s^2, 1/s, mu = 0.15, all per unit sprung mass) driven at
 * 80 km/h over the profile smoothed by a 250 mm moving average, integrated
 * exactly between samples by the state-transition matrix (the profile slope
 * held constant over each interval), started from the slope over the first
 * 11 m; IRI = mean of the rectified suspension slope |zs' - zu'|/v, in m/km.
 * The car runs on over the whole profile; the index of a part (a segment,
 * each 100 m) is the mean over the samples inside it, as ProVAL reports. */
#ifndef SNOWRIDE_IRI_H
#define SNOWRIDE_IRI_H

#include <stddef.h>
#include "snowride/status.h"

#define SR_IRI_K1 653.0
#define SR_IRI_K2 63.3
#define SR_IRI_C 6.0
#define SR_IRI_MU 0.15
#define SR_IRI_SPEED (80.0 / 3.6) /* m/s */
#define SR_IRI_BASE 0.25          /* m, moving-average base length */
#define SR_IRI_INIT 11.0          /* m, initial-slope length */

typedef struct sr_iri_rs {
    size_t n;     /* slope intervals: the samples after smoothing, less one */
    double x0;    /* m, position of the end of interval 0 */
    double dx;    /* m */
    double *rs;   /* rectified slope at the end of each interval, m/m */
} sr_iri_rs;

/* The rectified slope of the quarter car along z[0..n-1] (spacing dx m).
 * SR_E_RANGE when dx > 0.25 m (the standard's limit) or the profile is
 * shorter than the 11 m start plus the 250 mm average. */
sr_status sr_iri_rectified_slope(const double *z, size_t n, double x0, double dx, sr_iri_rs *out,
                                 sr_error *err);
void sr_iri_rs_free(sr_iri_rs *r);
/* IRI (m/km) over [from, to) m: mean of the rectified slope of the
 * intervals ending inside; NaN when none does. *count the intervals used. */
double sr_iri_over(const sr_iri_rs *r, double from, double to, size_t *count);

#endif
