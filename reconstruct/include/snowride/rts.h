/* rts.h — error-state Kalman filter and Rauch-Tung-Striebel smoother over a
 * whole profiling recording (issue 15 item 2: all the evidence used jointly).
 *
 * The strapdown (strapdown.h, run without its zero-velocity ramp) is the
 * nominal trajectory; the smoother estimates its errors, a linear(ised)
 * Gauss-Markov model in the vertical plane (Groves, "Principles of GNSS,
 * Inertial, and Multisensor Integrated Navigation Systems", 2nd ed.,
 * §14.2 error-state filtering, §16.3 zero-velocity and non-holonomic
 * constraints; Rauch, Tung & Striebel 1965, AIAA J. 3(8), fixed-interval
 * smoother). States, true = nominal + e:
 *   e = [X, Z, VX, VZ, theta, b_g, b_x, b_z, k_x, k_g]
 * (pivot position and velocity, inertial; pitch; gyro bias, a random walk
 * of small density; accelerometer biases along the body axes; the Ax and
 * gyro scale errors, constants). With the nominal specific force (f_x, f_z)
 * along the body axes (biases removed) and A = R(theta) f - g:
 *   VX' = (A_Z + g) theta - cos(t) b_x - sin(t) b_z - f_x cos(t) k_x + w
 *   VZ' = -A_X theta + sin(t) b_x - cos(t) b_z + f_x sin(t) k_x + w
 *   theta' = -b_g - omega k_g + w_g,  b_g' = w_b
 * (gravity leaks into A_X through a pitch error: the X warp of issue 15).
 * Measurements:
 *   rests         V = 0 (ZUPT) and the rate = the bias (ZARU), per step;
 *   protractor    theta at the end (theta1; theta0 is the nominal start,
 *                 the prior's pitch variance is its reading error);
 *   motion        the running surface slides along the ski, V . e_z = 0
 *                 (the non-holonomic constraint: ties the vertical
 *                 velocity to the pitch, so Z follows the ski's angle where
 *                 the accelerometers' 12-bit steps would drift it, and the
 *                 survey's heights then reach the pitch error), with the
 *                 ski's rotations about its contact points as its noise;
 *   limits        X at the second limit = the segment length;
 *   survey        Z of the running surface at the moment the ski passes a
 *                 survey point: e_Z - slope e_X (X known only through the
 *                 state; the survey's grade links the two).
 * Filter at a decimated step (sensor samples averaged over it), smoother
 * backwards, the smoothed errors interpolated to every sample and added to
 * the nominal trajectory. */
#ifndef SNOWRIDE_RTS_H
#define SNOWRIDE_RTS_H

#include <stddef.h>
#include "snowride/status.h"
#include "snowride/strapdown.h"

/* a height measurement of the running surface below the pivot, relative
 * to its value at the first limit */
typedef struct sr_rts_height {
    size_t sample;   /* sample index of the passage */
    double x;        /* m, the survey point's distance from the first limit */
    double dz;       /* m, surveyed height relative to the first limit's */
    double slope;    /* dz/dx of the survey there (its grade) */
    double sigma;    /* m */
} sr_rts_height;

typedef struct sr_rts_opts {
    size_t step;          /* samples per filter step (10: 50 Hz at 500 Hz) */
    size_t rest_start, rest_end;  /* samples at rest at either end */
    double theta1;        /* rad, final protractor reading (NAN: none) */
    double incl_sigma;    /* rad, protractor error */
    size_t i0, i1;        /* samples of the two limits */
    double length;        /* m, X(i1) - X(i0) (NAN: unused) */
    double length_sigma;  /* m */
    double ref_height;    /* m, pivot above the running surface */
    const sr_rts_height *heights;
    size_t nheights;
    /* noise model (Table 2.2 datasheet levels, docs/reconstruct.md) */
    double acc_density;   /* m/s^2/sqrt(Hz), accelerometer white noise + ADC steps */
    double gyro_density;  /* rad/s/sqrt(Hz), angle random walk */
    double bias_density;  /* rad/s^2/sqrt(Hz), gyro bias random walk */
    double nhc_sigma;     /* m/s per step, the constraint's noise */
    double nhc_min_speed; /* m/s, constraint applied above this speed */
    double nhc_interval;  /* s between constraint applications (0.5: the
                             violations' correlation time) */
    double nhc_gate;      /* innovations beyond this many standard deviations
                             are the ski tipping about a contact: skipped */
    double zupt_sigma;    /* m/s per step at rest */
} sr_rts_opts;

void sr_rts_opts_default(sr_rts_opts *o);
/* acc_density and gyro_density from the recording: the rests' scatter
 * (o->rest_start, rest_end set) and the ADC quantum (rts.c) */
void sr_rts_noise_from_data(const double *ax, const double *az, const double *omega, size_t n,
                            double fs, sr_rts_opts *o);

typedef struct sr_rts_result {
    double ax_scale;      /* the Ax scale error smoothed (a wrong segment
                             length ends up here: trail_rebuild.c warns) */
    double gyro_scale;    /* the gyro's */
} sr_rts_result;

/* s: the nominal strapdown (corrected in place: theta, omega, X, Z, VX,
 * VZ, gyro_bias); fx, fz: the nominal specific force along the body axes
 * (readings less offsets and biases), n = s->n samples; res may be NULL. */
sr_status sr_rts_correct(sr_strapdown *s, const double *fx, const double *fz,
                         const sr_rts_opts *o, sr_rts_result *res, sr_error *err);

#endif
