/* drift.h — drift correction of a rebuilt trail (seed §2.5.1 step 7, §6.3
 * recommendation 1).
 *
 *  endpoints: the seed's correction. X is scaled about the first limit so
 *             the last point lands on the segment length L; Z receives the
 *             linear ramp (in X) that puts the first and last points on the
 *             survey's elevations there (raised for the ski's bridging as
 *             below, issue 15). Right when only the two ends are
 *             surveyed (segment 4 of the seed), or to reproduce the seed.
 *  survey:    X as above — or, when the time flag was pressed as the pivot
 *             passed each interior survey station (one flag per station),
 *             X mapped piecewise linearly through every station, which
 *             removes the horizontal drift the gyro's bias leaves (gravity
 *             leaking into Ax); Z receives a correction c(x) through every survey
 *             point: c_i = z_survey(x_i) - z(x_i), joined piecewise linearly
 *             (a 10 m water-level survey: few points, each trusted) or by a
 *             cubic smoothing spline with the survey's point error
 *             (a 0.1 m string-line survey: many points whose reading error
 *             would otherwise be copied into the profile).
 * Survey points are of the ground; the rebuilt profile is the running
 * surface of the ski, which bridges dips. The ground lies below every
 * position the ski took over it: below the line of the running surface at
 * each rebuilt sample whose footprint (a behind, b ahead of the pivot)
 * covers the survey point. The lowest of those lines at x_k, U(x_k), bounds
 * the ground from above; each survey point is raised by z(x_k) - U(x_k), the
 * part of the bridging the ski's own motion reveals (a dip much shorter than
 * the ski stays invisible). Without the slopes, a least-squares parabola of
 * the rebuilt profile over the footprint gives k*a*b/2 for a dip of
 * curvature k > 0 (a parabola's chord), crests none.
 * Both modes report the residual z_survey - z at every survey point after
 * (and before) the correction. */
#ifndef SNOWRIDE_DRIFT_H
#define SNOWRIDE_DRIFT_H

#include <stddef.h>
#include <cjson/cJSON.h>
#include "snowride/status.h"
#include "snowride/survey.h"

typedef enum { SR_DRIFT_ENDPOINTS = 0, SR_DRIFT_SURVEY = 1 } sr_drift_mode;
typedef enum {
    SR_SURVEY_FIT_AUTO = 0,  /* string-line: spline; otherwise linear */
    SR_SURVEY_FIT_LINEAR,
    SR_SURVEY_FIT_SPLINE
} sr_survey_fit;

sr_status sr_drift_mode_parse(const char *s, sr_drift_mode *m, sr_error *err);
sr_status sr_survey_fit_parse(const char *s, sr_survey_fit *f, sr_error *err);
const char *sr_drift_mode_name(sr_drift_mode m);
const char *sr_survey_fit_name(sr_survey_fit f);

typedef struct sr_drift_report {
    sr_drift_mode mode;
    sr_survey_fit fit;        /* the fit used (never AUTO) */
    double length;            /* m, segment length L */
    double x_scale;           /* X factor (L / rebuilt length) */
    size_t x_stations;        /* interior stations X was mapped through (0: scaled) */
    double z_offset;          /* m, Z shift at x = 0 */
    double z_slope;           /* endpoints: Z ramp, m per m of X */
    double lambda;            /* smoothing spline lambda (NAN otherwise) */
    size_t n;                 /* survey points used */
    double *x, *z_survey, *z_before, *z_after;   /* owned, n each */
    double *bridge;           /* owned, n: the bridging raise applied (m) */
    double rms_before, rms_after;  /* rms of z_survey - z, m */
    double max_after;              /* max |z_survey - z| after, m */
#define SR_DRIFT_MAX_WARN 4
    size_t nwarn;                  /* warnings (trail_rebuild.h thresholds) */
    char warn[SR_DRIFT_MAX_WARN][192];
} sr_drift_report;

void sr_drift_report_free(sr_drift_report *r);
/* drift.json content (docs/reconstruct.md). */
cJSON *sr_drift_report_json(const sr_drift_report *r);

/* x[0..n) strictly increasing from x[0] = 0 (the first limit) to x[n-1]
 * (the second limit), z the rebuilt elevations relative to z[0] = 0; both
 * corrected in place. The survey must cover [0, L] (first point <= 0 +
 * SR_DRIFT_COVER_TOL, last >= L - SR_DRIFT_COVER_TOL) and hold >= 2 points.
 * flag_x (nflag values, may be NULL): rebuilt x (same origin as x) at the
 * time flags strictly between the limits; used in survey mode when there is
 * one per interior survey station. */
#define SR_DRIFT_COVER_TOL 0.05 /* m: one resampling step of the seed's 0.05 m */
typedef struct sr_drift_opts {
    sr_drift_mode mode;
    sr_survey_fit fit;
    double bridge_rear, bridge_front;  /* m, ski footprint; 0: no compensation */
    const double *ski_slope;  /* n values or NULL: slope dz/dx of the ski's running
                                 surface at each rebuilt sample (-tan theta); with it
                                 the bridging is estimated from the ski lines */
} sr_drift_opts;

/* The bridging raise at x_k (the rebuilt height there zk): zk minus the
 * lowest line of the running surface, z[j] + slope[j] (x_k - x[j]), over the
 * samples j whose footprint (rear behind, front ahead of the pivot) covers
 * x_k; x strictly increasing. >= 0. */
double sr_drift_bridge_raise(const double *x, const double *z, const double *slope, size_t n,
                             double xk, double zk, double rear, double front);

sr_status sr_drift_correct(double *x, double *z, size_t n, const double *flag_x, size_t nflag,
                           const sr_survey *sv, const char *survey_path, const sr_drift_opts *o,
                           sr_drift_report *rep, sr_error *err);

#endif
