/* clearance.c — how far a pose is from every stop of the vehicle (issue 17
 * item 2): the nominal static state must sit clear of all of them (the
 * seed's Table 4.1 places the rear pivot arm about 1 mm off its rear stop),
 * and the analyses that linearise about an equilibrium (modes, the DOE)
 * warn when one is engaged there, since a stop's stiffness then enters the
 * result. */
#include <math.h>
#include <string.h>
#include "sim_internal.h"

static void put(sr_clearance *out, size_t cap, size_t *n, const char *stop, const char *unit, double value,
                double clearance)
{
    if (*n < cap) {
        out[*n].stop = stop;
        out[*n].unit = unit;
        out[*n].value = value;
        out[*n].clearance = clearance;
    }
    (*n)++;
}

/* Start of the seat's bottoming zone: the last point of the seat curve
 * below its last segment (Fig. 3.2: beyond the 1875 N zone). */
double sr_vehicle_seat_bottoming(const sr_vehicle *v)
{
    const sr_curve *c = &v->p.seat_spring;
    size_t n = (size_t)c->n;
    return n >= 2 ? c->x[n - 2] : HUGE_VAL;
}

size_t sr_vehicle_clearances(const sr_vehicle *v, const double q[SR_SIM_NQ], sr_clearance *out, size_t cap)
{
    const sr_vparams *p = &v->p;
    double y[SR_SIM_NY] = {0};
    memcpy(y, q, SR_SIM_NQ * sizeof(double));
    sr_kstate k;
    sr_kstate_set(&k, y);
    sr_railgeo rg;
    sr_rail_geometry(v, &k, &rg);
    size_t n = 0;
    double xf = p->front.motion_ratio * q[SR_Q_DL], xc = p->centre.motion_ratio * rg.df;
    put(out, cap, &n, "front bump stop", "m", xf, (p->front.travel - p->front.bump_length) - xf);
    put(out, cap, &n, "front top-out", "m", xf, xf);
    put(out, cap, &n, "centre bump stop", "m", xc, (p->centre.travel - p->centre.bump_length) - xc);
    put(out, cap, &n, "centre top-out", "m", xc, xc);
    put(out, cap, &n, "rear bump stop", "m", rg.dr, p->rear_travel - rg.dr);
    put(out, cap, &n, "rear top-out", "m", rg.dr, rg.dr);
    put(out, cap, &n, "pivot arm rear stop", "m", rg.Dp, rg.Dp);
    put(out, cap, &n, "pivot arm front stop", "m", rg.Dp, p->pivot_travel - rg.Dp);
    put(out, cap, &n, "ski nose-up limiter", "rad", q[SR_Q_PHI_S], q[SR_Q_PHI_S] - p->ski_pitch_min);
    put(out, cap, &n, "ski nose-down limiter", "rad", q[SR_Q_PHI_S], p->ski_pitch_max - q[SR_Q_PHI_S]);
    put(out, cap, &n, "seat bottoming zone", "m", q[SR_Q_DS], sr_vehicle_seat_bottoming(v) - q[SR_Q_DS]);
    return n;
}

size_t sr_vehicle_stops_engaged(const sr_vehicle *v, const double q[SR_SIM_NQ], char *names, size_t len)
{
    sr_clearance c[SR_CLEARANCE_MAX];
    size_t n = sr_vehicle_clearances(v, q, c, SR_CLEARANCE_MAX), hits = 0;
    if (names && len)
        names[0] = '\0';
    for (size_t i = 0; i < n && i < SR_CLEARANCE_MAX; i++) {
        if (c[i].clearance >= 0)
            continue;
        if (names && len) {
            size_t used = strlen(names);
            if (used + strlen(c[i].stop) + 3 < len) {
                if (hits)
                    strcat(names, ", ");
                strcat(names, c[i].stop);
            }
        }
        hits++;
    }
    return hits;
}
