/* coast.c — automatic coasting window from Axl and tau_b (coast.h). */
#include "snowride/coast.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "snowride/numerics.h"

void sr_coast_opts_default(sr_coast_opts *o)
{
    o->smooth_s = 0.5;
    o->launch_min = 0.5;
    o->accel_fraction = 0.3;
    o->brake_smooth_s = 0.2;
    o->brake_torque = 10.0;
    o->brake_decel = 2.0;
    o->min_duration = 0.75;
}

static double *smoothed(const sr_channel *ch, double seconds)
{
    size_t n = (size_t)ch->n;
    double *s = malloc(n * sizeof *s);
    if (!s)
        return NULL;
    size_t w = (size_t)lround(seconds * ch->rate);
    sr_moving_average(ch->data, n, w < 1 ? 1 : w, s);
    return s;
}

static sr_status finite_channel(const sr_channel *ch, const sr_run *run, const char *what,
                                sr_error *err)
{
    size_t bad;
    if (!ch->data || ch->n < 4)
        return sr_error_set(err, SR_E_INVALID, what, -1, -1,
                            "run '%s': channel %s has %lld samples", run->id, ch->name,
                            (long long)ch->n);
    if (!sr_all_finite(ch->data, (size_t)ch->n, &bad))
        return sr_error_set(err, SR_E_NUMERIC, what, -1, -1,
                            "run '%s': channel %s is not finite at t = %.4f s: cannot find the "
                            "coasting window (give --range)",
                            run->id, ch->name, sr_channel_time(ch, (int64_t)bad));
    return SR_OK;
}

sr_status sr_coast_find(const sr_run *run, const char *what, const sr_coast_opts *o,
                        sr_coast *out, sr_error *err)
{
    const sr_channel *axl = sr_run_find(run, "Axl");
    if (!axl)
        return sr_error_set(err, SR_E_NOTFOUND, what, -1, -1,
                            "run '%s' has no Axl channel: cannot find the coasting window "
                            "automatically (give --range)",
                            run->id);
    sr_status st = finite_channel(axl, run, what, err);
    if (st != SR_OK)
        return st;
    double *a = smoothed(axl, o->smooth_s);
    if (!a)
        return sr_error_set(err, SR_E_NOMEM, what, -1, -1, "coasting window");
    size_t n = (size_t)axl->n, half = n / 2, ipk = 0;
    for (size_t i = 1; i < half; i++)
        if (a[i] > a[ipk])
            ipk = i;
    size_t istart = 0;
    int len;
    if (a[ipk] < o->launch_min) {
        len = snprintf(out->how, sizeof out->how,
                       "start: record start (no launch: peak smoothed Axl %.2f m/s^2 < %.2f)",
                       a[ipk], o->launch_min);
    } else {
        istart = ipk;
        while (istart < n && a[istart] >= o->accel_fraction * a[ipk])
            istart++;
        if (istart >= n) {
            double level = o->accel_fraction * a[ipk];
            free(a);
            return sr_error_set(err, SR_E_RANGE, what, -1, -1,
                                "run '%s': the launch never ends (smoothed Axl stays above "
                                "%.2f m/s^2): give --range",
                                run->id, level);
        }
        len = snprintf(out->how, sizeof out->how,
                       "start: smoothed Axl below %.0f %% of its launch peak %.2f m/s^2",
                       100 * o->accel_fraction, a[ipk]);
    }
    out->t_start = sr_channel_time(axl, (int64_t)istart);
    out->t_end = sr_channel_time(axl, axl->n - 1);
    const char *end_how = "end: record end (no braking found)";
    char buf[128];
    const sr_channel *tau = sr_run_find(run, "tau_b");
    if (tau && finite_channel(tau, run, what, NULL) == SR_OK) {
        double *tb = smoothed(tau, o->brake_smooth_s);
        if (!tb) {
            free(a);
            return sr_error_set(err, SR_E_NOMEM, what, -1, -1, "coasting window");
        }
        for (int64_t i = 0; i < tau->n; i++) {
            double t = sr_channel_time(tau, i);
            if (t > out->t_start && tb[i] < -o->brake_torque) {
                /* the centred average crosses the threshold up to half its
                 * window after the brake is applied: step back by that */
                out->t_end = fmax(out->t_start, t - 0.5 * o->brake_smooth_s);
                snprintf(buf, sizeof buf, "end: braking, smoothed tau_b below -%.0f N m",
                         o->brake_torque);
                end_how = buf;
                break;
            }
        }
        free(tb);
    } else {
        for (size_t i = istart; i < n; i++) {
            if (a[i] < -o->brake_decel) {
                out->t_end = fmax(out->t_start, sr_channel_time(axl, (int64_t)i) - 0.5 * o->smooth_s);
                snprintf(buf, sizeof buf, "end: braking, smoothed Axl below -%.1f m/s^2",
                         o->brake_decel);
                end_how = buf;
                break;
            }
        }
    }
    free(a);
    if (len > 0 && (size_t)len < sizeof out->how)
        snprintf(out->how + len, sizeof out->how - (size_t)len, "; %s", end_how);
    if (out->t_end - out->t_start < o->min_duration)
        return sr_error_set(err, SR_E_RANGE, what, -1, -1,
                            "run '%s': coasting window %.3f-%.3f s is shorter than %.1f s (%s): "
                            "give --range",
                            run->id, out->t_start, out->t_end, o->min_duration, out->how);
    return SR_OK;
}
