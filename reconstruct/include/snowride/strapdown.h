/* strapdown.h — in-plane strapdown integration of two single-axis
 * accelerometers and a pitch-rate gyro (seed §2.5.1 steps 2-6; the same
 * algorithm rebuilds the frame CM motion, Figs. 2.12-2.14).
 *
 * Signs (MODEL.md): X forward, Z up, theta positive nose-down, body axes
 * e_x = (cos t, -sin t), e_z = (sin t, cos t). Accelerometers read specific
 * force f = a - g_vec (g_vec = (0, -g)) along their axis plus their offset
 * (sr_imu_geometry.ax_offset/az_offset).
 *
 * Steps:
 *  0. rests: the recording starts and ends at rest (seed §2.4.2: the ski is
 *     aligned at rest on the first limit; the vehicle is stopped past the
 *     second), found from the data (all three channels stationary), the
 *     initial one up to the first time flag, or given (rest_start_s,
 *     rest_end_s); used whole. The accelerometer biases: the initial rest's
 *     mean reading minus the gravity expected at the measured initial
 *     inclination — a static alignment the seed did not do (recommendation
 *     1 of §6.3); without an initial rest the final one at theta1.
 *  1. theta = theta0 + integral of (rate - b) (step 3) with one constant gyro
 *     bias b from all the evidence (issue 15): the mean rate over both rests
 *     and the protractor closure theta1 - theta0, weighted by their
 *     variances (gyro_bias_sigma); trail_rebuild.h refines it with the
 *     survey's slopes. theta1_correct: the closure alone (the seed's "linear
 *     gyro-bias correction"). theta1_mismatch is the closure left over.
 *  2. both readings carried to Q midway between the sensors with the
 *     rigid-body terms of half their separation (angular acceleration from
 *     the alpha_window-smoothed rate), gravity removed with theta (step 4),
 *     rotated to the inertial frame.
 *  3. velocity and position of Q by the trapezoid rule twice (second order,
 *     steps 5-6), from rest. When a final rest exists, the velocity at it is
 *     driven to zero by a linear-in-time correction over the motion (a
 *     zero-velocity update: the vehicle is known to be stopped).
 *  4. the reference point P = Q - R(theta) c (c: Q's lever arm): at position
 *     level (exact: no smoothing floor). */
#ifndef SNOWRIDE_STRAPDOWN_H
#define SNOWRIDE_STRAPDOWN_H

#include <stdbool.h>
#include <stddef.h>
#include "snowride/status.h"
#include "snowride/runstore.h"
#include "snowride/imu_geometry.h"

typedef struct sr_strapdown_opts {
    double theta0;        /* rad, measured initial inclination (required) */
    double theta1;        /* rad, measured final inclination, NAN unknown */
    bool align;           /* static alignment on the initial rest (default true) */
    bool zupt;            /* zero-velocity update on the final rest (default true) */
    double rest_min;      /* s, shortest rest used for alignment/ZUPT (0.3) */
    double alpha_window;  /* s, moving-average window before differencing the
                             rate (0.02: 10 samples at 500 Hz, well above the
                             40 Hz anti-alias cut-off's time scale) */
    bool theta1_correct;  /* use theta1 as a correction even with a final rest */
    double motion_start;  /* s from the first sample: the initial rest ends
                             here at the latest (the first time flag); NAN */
    double motion_end;    /* s: the final rest starts here at the earliest
                             (the second time flag); NAN */
    double rest_start_s;  /* s, the initial rest's length as given; NAN: found */
    double rest_end_s;    /* s, the final rest's length as given; NAN: found */
    double incl_sigma;    /* rad, protractor reading error (0.05 deg, assumed):
                             weighs the closure against the rests */
    double gyro_bias;     /* rad/s, given bias (NAN: estimated) */
} sr_strapdown_opts;

void sr_strapdown_opts_default(sr_strapdown_opts *o);

typedef struct sr_strapdown {
    size_t n;             /* samples */
    double fs;            /* Hz */
    double *theta;        /* rad */
    double *omega;        /* rad/s, corrected rate */
    double *X, *Z;        /* m, reference point, inertial, from (0, 0) */
    double *VX, *VZ;      /* m/s, reference point, inertial */
    size_t rest_start;    /* samples of the initial rest (0: none found) */
    size_t rest_end;      /* samples of the final rest (0: none found) */
    double gyro_bias;     /* rad/s removed (constant) */
    double gyro_bias_sigma;   /* rad/s, its standard error from the rests and
                                 the closure (INFINITY: neither) */
    double gyro_bias_rests;   /* rad/s, from the rests alone (NAN: none) */
    double gyro_bias_closure; /* rad/s, from the closure alone (NAN: no theta1) */
    double ax_bias, az_bias;  /* m/s^2 removed (alignment) */
    double theta1_mismatch;   /* rad, integrated minus measured final
                                 inclination with the bias removed (the
                                 closure left over; NAN: no theta1) */
    double zupt_vx, zupt_vz;  /* m/s, velocity at the final rest removed */
} sr_strapdown;

/* ax, az, omega: n >= 2 samples at fs (all finite; a NaN is an
 * SR_E_NUMERIC naming the channel and sample, with chan_names[3] the names
 * used in the message, may be NULL). */
sr_status sr_strapdown_run(const double *ax, const double *az, const double *omega, size_t n,
                           double fs, const sr_imu_geometry *geom, const sr_strapdown_opts *o,
                           const char *const chan_names[3], sr_strapdown *out, sr_error *err);
void sr_strapdown_free(sr_strapdown *s);

/* Samples at rest at the start and at the end: the 0.5 s centred moving
 * average of each channel against its mean over the first (last) 0.5 s,
 * within 0.15 m/s^2 and 0.004 rad/s, less a 0.5 s margin (strapdown.c). */
void sr_strapdown_detect_rest(const double *ax, const double *az, const double *omega, size_t n,
                              double fs, size_t *rest_start, size_t *rest_end);

/* The three channels a rebuild integrates (names[] = Ax, Az, pitch rate),
 * found in run: present, with samples, one rate, same start and length.
 * layout names what needs them in the missing-channel message ("the
 * profiling layout of Table 2.2", "the motion rebuild of Table 2.3"). */
sr_status sr_strapdown_channels(const sr_run *run, const char *run_path, const char *const names[3],
                                const char *layout, const sr_channel *ch[3], sr_error *err);

#endif
