/* trail_rebuild.h — a trail segment's profile from a profiling recording
 * (seed §2.5.1, the seven steps; drift modes of drift.h; the call
 * `snowride-reconstruct profile` and the pipeline make).
 *
 * Inputs: the run's Az_ski, Ax_ski, phi_ski channels (one rate, one t0),
 * the ski geometry, the survey (its header gives the protractor readings
 * unless the options do), the segment limits (given times, or the first and
 * last "flag" events of the run). The rebuilt reference point is the ski
 * pivot; the profile is the running surface below it,
 * G = P - ref_height * e_z(theta), i.e. the trail as the ski bridges it
 * (seed §2.5.1: the bridging smooths bumps shorter than the ski).
 * By default (smoother) steps 2-6 are the whole-record error-state Kalman
 * filter and RTS smoother of rts.h: rests, protractor, the ski's
 * non-holonomic constraint, the segment length and the survey's heights
 * used jointly (issue 15 item 2; docs/reconstruct.md). The classic path
 * (smoother false, or a recording without both rests): the gyro bias is one
 * constant from the rests and the protractor closure (strapdown.h), then
 * pulled by the segment length (the rebuilt distance between the limits
 * must be the surveyed one within 1 % + 0.2 m) and, optionally, by the
 * survey's slopes.
 * Output: the profile at constant spacing from x = 0 (first limit) to the
 * segment length, and the drift report with its warnings. */
#ifndef SNOWRIDE_TRAIL_REBUILD_H
#define SNOWRIDE_TRAIL_REBUILD_H

#include <stdbool.h>
#include "snowride/status.h"
#include "snowride/runstore.h"
#include "snowride/profile.h"
#include "snowride/imu_geometry.h"
#include "snowride/survey.h"
#include "snowride/drift.h"
#include "snowride/strapdown.h"

typedef struct sr_trail_opts {
    double t0, t1;          /* s, segment limits; NAN: from the flag events */
    const char *event_name; /* events giving the limits ("flag") */
    sr_drift_mode drift;    /* default SR_DRIFT_SURVEY */
    sr_survey_fit fit;      /* default SR_SURVEY_FIT_AUTO */
    double spacing;         /* m, default 0.05 (seed §2.5.1) */
    double theta0, theta1;  /* rad; NAN: the survey header's inclinations */
    sr_strapdown_opts sd;   /* theta0/theta1 there are overwritten */
    const char *ch_az, *ch_ax, *ch_rate;  /* "Az_ski", "Ax_ski", "phi_ski" */
    double aa_delay;        /* s, group delay of the IMU channels' anti-alias
                               filter against the unfiltered switch channel:
                               the limits are applied to the IMU samples this
                               much later (default sr_trail_aa_delay(6, 40)) */
    bool bridging;          /* raise survey points by the ski's bridging over
                               dips (drift.h; default true when the geometry
                               gives the ski's length) */
    bool survey_slopes;     /* refine the gyro bias with the survey's slopes
                               (trail_rebuild.c slope_bias; default false:
                               on the issue-15 bench it lowered the worst
                               case but raised the median, docs) */
    bool length_closure;    /* the segment length as evidence on the gyro bias
                               (trail_rebuild.c length_bias; default true) */
    bool z_from_angle;      /* Z of the running surface from the ski's angle,
                               dz/dx = -tan(theta) along the rebuilt X
                               (default true); false: the doubly integrated
                               accelerations (the seed's step 6) */
    bool smoother;          /* the whole-record error-state smoother (rts.h)
                               instead of the bias closures above (default
                               true; needs both rests, else classic) */
} sr_trail_opts;

/* Warning thresholds (issue 15): |x_scale - 1| and the closure left over */
#define SR_TRAIL_WARN_XSCALE 0.03
#define SR_TRAIL_WARN_CLOSURE 0.1 /* deg */
/* ... and the shift the segment length asks of the gyro bias, in standard
 * errors of the rests-and-closure estimate (a wrong length would otherwise
 * be absorbed into the bias) */
#define SR_TRAIL_WARN_LENGTH 2.5
/* ... and by at least this much (rad/s): an exact protractor makes the
 * closure's sigma vanish, not the meaning of a 1e-8 rad/s shift */
#define SR_TRAIL_WARN_BIAS_ABS 1e-5
/* Uncertainty of the rebuilt distance between the limits when the gyro bias
 * is right: the accelerometer's scale error (1 %, Table 2.2 datasheet level)
 * and its 12-bit steps */
#define SR_TRAIL_LENGTH_REL 0.01
#define SR_TRAIL_LENGTH_ABS 0.2 /* m */

/* Low-frequency group delay of an analogue Butterworth low-pass of the given
 * order and cut-off: tau = sum_k sin((2k-1) pi / (2 order)) / (2 pi fc)
 * (sum over the poles of -Re(p)/|p|^2). 6 poles at 40 Hz (seed §2.4.1):
 * 15.4 ms, i.e. 26 mm at 6 km/h. */
double sr_trail_aa_delay(int order, double fc);

void sr_trail_opts_default(sr_trail_opts *o);

/* Speeds below which the vehicle counts as stopped inside the limits, once
 * it has moved faster than twice that: the seed's profiling speed is
 * 5-7 km/h (1.4-1.9 m/s, §2.4.2). */
#define SR_TRAIL_STOP_SPEED 0.05   /* m/s */
/* A backward step larger than this inside the limits is a reversal. */
#define SR_TRAIL_REVERSE_TOL 0.05 /* m: well above the centimetre the rebuild can wander while
                                      creeping off the rest, far below a real reversal */

/* run_path and survey_path are used in messages. *out is initialised here;
 * rep may be NULL. */
sr_status sr_trail_rebuild(const sr_run *run, const char *run_path, const sr_imu_geometry *geom,
                           const sr_survey *sv, const char *survey_path, const sr_trail_opts *o,
                           sr_profile *out, sr_drift_report *rep, sr_error *err);

/* The files: PROFILE.csv, PROFILE's stem + ".drift.json", and with erd
 * the stem + ".erd", all or none (every output is checked for existence
 * before anything is written). */
sr_status sr_trail_rebuild_files(const char *run_dir, const char *geometry_path,
                                 const char *survey_path, const sr_trail_opts *o,
                                 const char *profile_path, bool erd, bool force,
                                 sr_drift_report *rep_out, sr_error *err);

/* "<dir>/S2.csv" -> "<dir>/S2<suffix>" */
void sr_trail_sibling_path(const char *profile_path, const char *suffix, char *buf, size_t size);

#endif
