/* driver_track.c — the track driver: the drive-axle torque follows a
 * measured distance-time history X(t) with a PD controller on position and
 * speed (the seed's §4.3.4 controller, there holding 4 m/s on the motion
 * generator; here with the field run's X(t) as a moving reference), so that
 * a validation run rides the same stretch at the same speed as the field
 * run it is compared with (issue 13). The torque law itself sits with the
 * other drive inputs in forces.c (sr_drive_torque); this file holds the
 * reference, its checks and the helpers that build it from a run store. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "sim_internal.h" /* before numerics.h: complex.h defines I */
#include "bracket_hint.h"
#include "snowride/numerics.h"
#include "snowride/sim.h"

void sr_drive_track_init(sr_drive *d, const double *t, const double *x, const double *v, size_t n)
{
    d->mode = SR_DRIVE_TRACK;
    d->track_t = t;
    d->track_x = x;
    d->track_v = v;
    d->track_n = n;
    d->kp = SR_TRACK_KP_DEFAULT;
    d->kd = SR_TRACK_KD_DEFAULT;
    d->tau_ff = 0.0;
    d->tau_max = SR_TRACK_TAU_MAX_DEFAULT;
    d->tau_min = SR_TRACK_TAU_MIN_DEFAULT;
}

void sr_drive_track_ref(const sr_drive *d, double t, double *x, double *v)
{
    size_t hint = 0;
    sr_drive_track_ref_hint(d, t, x, v, &hint);
}

void sr_drive_track_ref_hint(const sr_drive *d, double t, double *x, double *v, size_t *hint)
{
    const double *tt = d->track_t, *xx = d->track_x, *vv = d->track_v;
    size_t n = d->track_n;
    double x0 = xx[0];
    if (n < 2 || t <= tt[0]) {
        *x = 0.0; /* before the history: at its start */
        *v = vv ? vv[0] : 0.0;
        return;
    }
    if (t >= tt[n - 1]) {
        *x = xx[n - 1] - x0;
        *v = 0.0; /* after it: hold the last position */
        return;
    }
    size_t lo = sr_bracket_hint(tt, n, t, hint); /* t[0] < t < t[n-1] here */
    double h = tt[lo + 1] - tt[lo], w = (t - tt[lo]) / h;
    *x = xx[lo] + w * (xx[lo + 1] - xx[lo]) - x0;
    *v = vv ? vv[lo] + w * (vv[lo + 1] - vv[lo]) : (xx[lo + 1] - xx[lo]) / h;
}

sr_status sr_drive_track_check(const sr_drive *d, sr_error *err)
{
    if (!d->track_t || !d->track_x || d->track_n < 2)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "track driver: the distance-time history needs at least 2 samples");
    for (size_t i = 0; i < d->track_n; i++) {
        if (!isfinite(d->track_t[i]) || !isfinite(d->track_x[i]) ||
            (d->track_v && !isfinite(d->track_v[i])))
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                "track driver: sample %zu is not finite", i);
        if (i && d->track_t[i] <= d->track_t[i - 1])
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                "track driver: times must increase (sample %zu)", i);
    }
    if (!(d->kp >= 0) || !(d->kd >= 0) || !(d->tau_max > d->tau_min))
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "track driver: gains must be >= 0 and tau_max > tau_min "
                            "(kp %g N m/m, kd %g N m/(m/s), limits %g..%g N m)",
                            d->kp, d->kd, d->tau_min, d->tau_max);
    return SR_OK;
}

sr_status sr_sim_track_from_run(const sr_run *run, const char *where, double **t, double **x,
                                double **v, size_t *n, sr_error *err)
{
    *t = *x = *v = NULL;
    *n = 0;
    const sr_channel *ch = sr_run_find(run, "Xg");
    if (!ch || !ch->data)
        return sr_error_set(err, SR_E_NOTFOUND, where, -1, -1,
                            "the run has no channel 'Xg' (frame CM position) to follow; "
                            "rebuild it first with `snowride-reconstruct motion`");
    size_t m = (size_t)ch->n, k = 0;
    double *tt = malloc((m ? m : 1) * sizeof *tt), *xx = malloc((m ? m : 1) * sizeof *xx);
    double *vv = malloc((m ? m : 1) * sizeof *vv);
    if (!tt || !xx || !vv) {
        free(tt);
        free(xx);
        free(vv);
        return sr_error_set(err, SR_E_NOMEM, where, -1, -1, "out of memory");
    }
    for (size_t i = 0; i < m; i++)
        if (isfinite(ch->data[i])) {
            tt[k] = sr_channel_time(ch, (int64_t)i);
            xx[k++] = ch->data[i];
        }
    if (k < 2) {
        free(tt);
        free(xx);
        free(vv);
        return sr_error_set(err, SR_E_RANGE, where, -1, -1,
                            "channel 'Xg' has fewer than 2 finite samples");
    }
    /* speed: central difference over SR_TRACK_V_WINDOW s (one-sided at the
     * ends), so that the derivative term does not amplify sample noise */
    size_t j0 = 0, j1 = 0;
    for (size_t i = 0; i < k; i++) {
        while (tt[i] - tt[j0] > 0.5 * SR_TRACK_V_WINDOW)
            j0++;
        if (j1 < i)
            j1 = i;
        while (j1 + 1 < k && tt[j1 + 1] - tt[i] <= 0.5 * SR_TRACK_V_WINDOW)
            j1++;
        size_t a = j0, b = j1;
        if (a == b) {
            a = i ? i - 1 : i;
            b = i + 1 < k ? i + 1 : i;
        }
        vv[i] = (xx[b] - xx[a]) / (tt[b] - tt[a]);
    }
    *t = tt;
    *x = xx;
    *v = vv;
    *n = k;
    return SR_OK;
}

double sr_sim_run_distance(const sr_run *run)
{
    const sr_channel *ch = sr_run_find(run, "Xg");
    if (!ch || !ch->data)
        return NAN;
    double first = NAN, last = NAN;
    for (int64_t i = 0; i < ch->n; i++)
        if (isfinite(ch->data[i])) {
            if (isnan(first))
                first = ch->data[i];
            last = ch->data[i];
        }
    return last - first;
}

void sr_sim_trim_at_distance(sr_run *run, double distance)
{
    const sr_channel *xg = sr_run_find(run, "Xg");
    if (!xg || !xg->data || xg->n < 1 || !isfinite(distance))
        return;
    int64_t cut = -1;
    for (int64_t i = 0; i < xg->n; i++)
        if (xg->data[i] - xg->data[0] >= distance) {
            cut = i;
            break;
        }
    if (cut < 0)
        return;
    double t_cut = sr_channel_time(xg, cut);
    for (size_t c = 0; c < run->nchannels; c++) {
        sr_channel *ch = &run->channels[c];
        int64_t nk = (int64_t)floor((t_cut - ch->t0) * ch->rate + 1e-9) + 1;
        if (nk < ch->n && nk >= 1)
            ch->n = nk;
    }
}
