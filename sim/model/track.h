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
/* The same but what the belt forces use (forces.c): spans, their directions
 * and the wraps of corners 1-3; wrap[0] (the driven arc, whose transient
 * tension increment is zero) and length are left NaN. Each value it sets is
 * sr_track_geometry's, bit for bit, one atan2 fewer per RHS call. */
bool sr_track_geometry_forces(const double c[4][2], const double r[4], sr_track_geo *g);

#endif
