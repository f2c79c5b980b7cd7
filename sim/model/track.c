/* track.c — geometry of the belt polygon (§3.2.2, Fig. 3.3, eq. 3.2).
 *
 * The belt runs clockwise in the x-forward/z-up view (forward along the top,
 * backwards under the rail) around four circles: drive axle (arc AB), rail
 * front (CD), wheel 4 (EF), wheel 5 (GH). Each straight span is the outer
 * common tangent of two consecutive circles: with D = c_j - c_i, L = |D|,
 * s = (r_i - r_j)/L, the unit outward normal of the span is
 * n = sqrt(1 - s^2) rot90(D/L) + s D/L, the tangent points are c + r n and
 * the span length is sqrt(L^2 - (r_i - r_j)^2). The wrap angle of an arc is
 * the clockwise angle between the normals of the spans entering and leaving
 * it; it equals eq. 3.2's 2 asin(|IJ|/(2r)) for the chord IJ of the arc,
 * without the 180-degree limit of the arcsine. */
#include <math.h>
#include "track.h"

static inline bool track_geometry(const double c[4][2], const double r[4], sr_track_geo *g, bool full)
{
    double n[4][2];
    g->length = 0.0;
    for (int i = 0; i < 4; i++) {
        int j = (i + 1) & 3;
        double Dx = c[j][0] - c[i][0], Dz = c[j][1] - c[i][1];
        double L = sqrt(Dx * Dx + Dz * Dz);
        double dr = r[i] - r[j];
        if (!(L > fabs(dr)))
            return false;
        /* one division and one root per span besides |D|: the span length
         * sqrt(L^2 - dr^2) is L cs (the RHS calls this every time) */
        double iL = 1.0 / L, dx = Dx * iL, dz = Dz * iL, s = dr * iL, cs = sqrt(1.0 - s * s);
        n[i][0] = -dz * cs + dx * s;
        n[i][1] = dx * cs + dz * s;
        double l = L * cs, il = 1.0 / l;
        g->span[i] = l;
        g->u[i][0] = (Dx - dr * n[i][0]) * il;
        g->u[i][1] = (Dz - dr * n[i][1]) * il;
        g->length += l;
    }
    /* corner k is entered by span k-1 and left by span k */
    for (int k = full ? 0 : 1; k < 4; k++) {
        const double *ni = n[(k + 3) & 3], *no = n[k];
        double cr = ni[0] * no[1] - ni[1] * no[0], dt = ni[0] * no[0] + ni[1] * no[1];
        double w = -atan2(cr, dt);
        if (w < 0)
            w += 2.0 * M_PI;
        g->wrap[k] = w;
        g->length += r[k] * w;
    }
    if (!full) {
        g->wrap[0] = NAN;
        g->length = NAN;
    }
    return true;
}

bool sr_track_geometry(const double c[4][2], const double r[4], sr_track_geo *g)
{
    return track_geometry(c, r, g, true);
}

bool sr_track_geometry_forces(const double c[4][2], const double r[4], sr_track_geo *g)
{
    return track_geometry(c, r, g, false);
}
