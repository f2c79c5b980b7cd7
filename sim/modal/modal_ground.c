/* modal_ground.c — the ground motions of the chapter-4 checks: the smoothed
 * 1 ms impulse of §4.3.3 and the ramped sinusoid of §4.3.4, under the ski
 * (front) and the rail (rear). */
#include "snowride/modal.h"

#include <math.h>

/* ADAMS STEP(x, x0, 0, x1, 1) (REFERENCE.md) and its first two derivatives
 * with respect to x. */
static void step01(double x, double x0, double x1, double *h, double *hd, double *hdd)
{
    double L = x1 - x0;
    if (x <= x0 || x >= x1) {
        *h = x <= x0 ? 0.0 : 1.0;
        *hd = 0.0;
        *hdd = 0.0;
        return;
    }
    double u = (x - x0) / L;
    *h = u * u * (3.0 - 2.0 * u);
    *hd = 6.0 * u * (1.0 - u) / L;
    *hdd = (6.0 - 12.0 * u) / (L * L);
}

void sr_modal_ground(const sr_modal_excitation *e, double t, int rear, double *z, double *zd,
                     double *zdd)
{
    double h = 0.0, hd = 0.0, hdd = 0.0;
    double sgn = rear ? e->rear_sign : 1.0;
    switch (e->kind) {
    case SR_EXC_IMPULSE: {
        /* Up from t0 - w/2 to the peak at t0, down to zero at t0 + w/2: two
         * cubic STEPs, continuous in slope (the seed's "smoothed" pulse). */
        double half = 0.5 * e->width;
        if (t < e->t0)
            step01(t, e->t0 - half, e->t0, &h, &hd, &hdd);
        else {
            step01(t, e->t0, e->t0 + half, &h, &hd, &hdd);
            h = 1.0 - h;
            hd = -hd;
            hdd = -hdd;
        }
        h *= e->amplitude;
        hd *= e->amplitude;
        hdd *= e->amplitude;
        break;
    }
    case SR_EXC_SINE: {
        /* A sin(w t) times a STEP envelope from 0 to 1 over the ramp, so the
         * ground starts at rest (no velocity jump into the damping). */
        double w = 2.0 * M_PI * e->freq;
        double g = 1.0, gd = 0.0, gdd = 0.0;
        if (e->ramp > 0)
            step01(t, 0.0, e->ramp, &g, &gd, &gdd);
        double s = sin(w * t), c = cos(w * t);
        h = e->amplitude * g * s;
        hd = e->amplitude * (gd * s + g * w * c);
        hdd = e->amplitude * (gdd * s + 2.0 * gd * w * c - g * w * w * s);
        break;
    }
    case SR_EXC_NONE:
        break;
    }
    if (z)
        *z = sgn * h;
    if (zd)
        *zd = sgn * hd;
    if (zdd)
        *zdd = sgn * hdd;
}

double sr_modal_ground_sample(const sr_modal_excitation *e, double t, double dt)
{
    if (e->kind != SR_EXC_IMPULSE) {
        double z;
        sr_modal_ground(e, t, 0, &z, NULL, NULL);
        return z;
    }
    double lo = t - 0.5 * dt, hi = t + 0.5 * dt;
    double p0 = e->t0 - 0.5 * e->width, p1 = e->t0 + 0.5 * e->width;
    if (hi <= p0 || lo >= p1)
        return 0.0;
    /* Composite Simpson over the overlap, split at the peak so each part is
     * one cubic: exact. */
    double sum = 0.0;
    double edges[3] = {p0, e->t0, p1};
    for (int k = 0; k < 2; k++) {
        double x0 = fmax(lo, edges[k]), x1 = fmin(hi, edges[k + 1]);
        if (x1 <= x0)
            continue;
        double fa, fm, fb;
        sr_modal_ground(e, x0, 0, &fa, NULL, NULL);
        sr_modal_ground(e, 0.5 * (x0 + x1), 0, &fm, NULL, NULL);
        sr_modal_ground(e, x1, 0, &fb, NULL, NULL);
        sum += (x1 - x0) * (fa + 4.0 * fm + fb) / 6.0;
    }
    return sum / dt;
}
