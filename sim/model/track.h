/* track.h — the belt polygon of §3.2.2 (Fig. 3.3): four corner circles in
 * travel order (drive axle, rail front, wheel 4, wheel 5), the tangent spans
 * between them and the wrap angle of each arc (eq. 3.2). Internal to sim/. */
#ifndef SNOWRIDE_SIM_TRACK_H
#define SNOWRIDE_SIM_TRACK_H

#include <stdbool.h>

typedef struct sr_track_geo {
    double u[4][2];        /* unit vector of span k, from corner k to corner k+1 (BC, DE, FG, HA) */
    double span[4];        /* span lengths |BC|, |DE|, |FG|, |HA| */
    double wrap[4];        /* wrap angle at corner k (AB, CD, EF, GH), rad */
    double length;         /* belt centre-line length */
} sr_track_geo;

/* c: corner centres (world or any common frame), r: belt centre-line radii.
 * False when two circles overlap (no tangent). */
bool sr_track_geometry(const double c[4][2], const double r[4], sr_track_geo *g);

#endif
