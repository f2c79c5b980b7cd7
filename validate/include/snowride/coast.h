/* coast.h — the coasting window of a measured run (§4.3.1: "The braking part
 * of each run was excluded, since the first intended model use focuses on
 * relatively constant speed coasting"; for PSDs "only the coasting part of
 * the signals is used, removing the initial acceleration and strong
 * transients").
 *
 * Automatic detection, thresholds named here and in docs/validate.md:
 *   a(t) = Axl smoothed by a centred moving average of smooth_s;
 *   launch: the maximum a_pk of a(t) in the first half of the record; when
 *           a_pk < launch_min the run has no launch and starts coasting at once;
 *   start:  the first time after the launch peak where a(t) < accel_fraction*a_pk;
 *   end:    the first time after the start where tau_b smoothed by brake_smooth_s
 *           falls below -brake_torque (braking is negative drive torque, MODEL.md),
 *           or, without tau_b, where a(t) < -brake_decel; else the record's end.
 * The window must last at least min_duration: one period of the lowest body
 * mode the ride ratios speak of (bounce, Table 4.7: 1.431 Hz -> 0.70 s) and a
 * little more, so that an rms over the window holds a whole cycle of it. A
 * short segment such as the test day's S3 (a 22 m mogul) coasts for about
 * 1 s between launch and braking. */
#ifndef SNOWRIDE_COAST_H
#define SNOWRIDE_COAST_H

#include "snowride/runstore.h"
#include "snowride/status.h"

typedef struct sr_coast_opts {
    double smooth_s;        /* 0.5 s: longer than the 1-2 Hz bounce/pitch period's half */
    double launch_min;      /* 0.5 m/s^2: below it there is no launch phase */
    double accel_fraction;  /* 0.3 of the launch peak ends the launch */
    double brake_smooth_s;  /* 0.2 s */
    double brake_torque;    /* 10 N m of negative drive torque is braking */
    double brake_decel;     /* 2.0 m/s^2 (about 0.2 g) without tau_b */
    double min_duration;    /* 0.75 s: a bounce period (Table 4.7) and a margin */
} sr_coast_opts;

void sr_coast_opts_default(sr_coast_opts *o);

typedef struct sr_coast {
    double t_start, t_end;  /* s from the run start */
    char how[256];          /* how each end was found, for the report */
} sr_coast;

sr_status sr_coast_find(const sr_run *run, const char *what, const sr_coast_opts *o,
                        sr_coast *out, sr_error *err);

#endif
