/* trail_rebuild.c — profile of a trail segment from the ski IMU (seed
 * §2.5.1 steps 1-7, resampled to 0.05 m); see trail_rebuild.h. */
#include "snowride/trail_rebuild.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/fsutil.h"
#include "snowride/json.h"
#include "snowride/log.h"
#include "snowride/numerics.h"
#include "snowride/rts.h"

/* passes of the smoother: the first without the survey's heights, each
 * later one with them at the passages the previous one placed (on the
 * issue-15 bench 2 passes gave 13.3 mm median, 3 gave 12.0, 4 gave 11.8) */
#define SMOOTH_PASSES 3
/* refinements of the gyro bias by the survey's slopes (converges in 2-3) */
#define SLOPE_ITER 4
/* m, model error of one survey point against the angle-integrated height
 * (bridging estimate, snow compliance, the gyro's scale error) */
#define SLOPE_MODEL_SIGMA 0.002

double sr_trail_aa_delay(int order, double fc)
{
    double s = 0.0;
    for (int k = 1; k <= order; k++)
        s += sin((2.0 * k - 1.0) * M_PI / (2.0 * order));
    return s / (2.0 * M_PI * fc);
}

void sr_trail_opts_default(sr_trail_opts *o)
{
    memset(o, 0, sizeof *o);
    o->t0 = o->t1 = NAN;
    o->event_name = "flag";
    o->drift = SR_DRIFT_SURVEY;
    o->fit = SR_SURVEY_FIT_AUTO;
    o->spacing = 0.05;
    o->theta0 = o->theta1 = NAN;
    sr_strapdown_opts_default(&o->sd);
    o->ch_az = "Az_ski";
    o->ch_ax = "Ax_ski";
    o->ch_rate = "phi_ski";
    o->aa_delay = sr_trail_aa_delay(6, 40.0); /* seed §2.4.1 */
    o->bridging = true;
    o->survey_slopes = false;
    o->length_closure = true;
    o->z_from_angle = false;
    o->smoother = true;
}

void sr_trail_sibling_path(const char *profile_path, const char *suffix, char *buf, size_t size)
{
    const char *slash = strrchr(profile_path, '/');
    const char *dot = strrchr(profile_path, '.');
    size_t stem = (dot && (!slash || dot > slash)) ? (size_t)(dot - profile_path)
                                                   : strlen(profile_path);
    snprintf(buf, size, "%.*s%s", (int)stem, profile_path, suffix);
}

/* The three channels: present, same rate, same start, same length, with
 * data (imu_channels.c). */
static sr_status get_channels(const sr_run *run, const char *run_path, const sr_trail_opts *o,
                              const sr_channel *ch[3], sr_error *err)
{
    const char *const names[3] = {o->ch_ax, o->ch_az, o->ch_rate};
    return sr_strapdown_channels(run, run_path, names, "the profiling layout of Table 2.2", ch, err);
}

static sr_status get_limits(const sr_run *run, const char *run_path, const sr_trail_opts *o,
                            const sr_channel *ch, double *t0, double *t1, sr_error *err)
{
    *t0 = o->t0;
    *t1 = o->t1;
    if (!isfinite(*t0) || !isfinite(*t1)) {
        size_t nf = 0;
        for (size_t i = 0; i < run->nevents; i++)
            if (!strcmp(run->events[i].name, o->event_name)) {
                if (nf == 0)
                    *t0 = run->events[i].t;
                *t1 = run->events[i].t;
                nf++;
            }
        if (nf < 2)
            return sr_error_set(err, SR_E_NOTFOUND, run_path, -1, -1,
                                "the run has %zu \"%s\" event%s; the segment limits need two "
                                "(or give --limits t0,t1)",
                                nf, o->event_name, nf == 1 ? "" : "s");
    }
    double a = ch->t0, b = sr_channel_time(ch, ch->n - 1);
    if (!(*t1 > *t0))
        return sr_error_set(err, SR_E_RANGE, run_path, -1, -1,
                            "segment limits %g, %g s: the second must follow the first", *t0,
                            *t1);
    if (*t0 < a - 0.5 / ch->rate || *t1 > b + 0.5 / ch->rate)
        return sr_error_set(err, SR_E_RANGE, run_path, -1, -1,
                            "segment limits %g .. %g s are outside the recording (%g .. %g s)",
                            *t0, *t1, a, b);
    return SR_OK;
}

/* the rebuilt track between the limits: x from the first limit (strictly
 * increasing), z, the ski's slope -tan(theta), time from the recording's
 * start (s) */
typedef struct track {
    size_t k;
    double *x, *z, *sl, *t;
} track;

static void track_free(track *t)
{
    free(t->x), free(t->z), free(t->sl), free(t->t);
    memset(t, 0, sizeof *t);
}

static sr_status run_strapdown(const sr_channel *ch[3], const char *run_path,
                               const sr_imu_geometry *geom, const sr_strapdown_opts *sd,
                               sr_strapdown *s, sr_error *err)
{
    const char *names[3] = {ch[0]->name, ch[1]->name, ch[2]->name};
    sr_status st = sr_strapdown_run(ch[0]->data, ch[1]->data, ch[2]->data, (size_t)ch[0]->n,
                                    ch[0]->rate, geom, sd, names, s, err);
    if (st && err && !err->file[0])
        snprintf(err->file, sizeof err->file, "%s", run_path);
    return st;
}

/* Running surface under the pivot G = P - h e_z(theta) over [i0, i1]; a stop
 * or a reversal inside the limits is an error (the profile would not be a
 * function of X). */
static sr_status extract_track(const sr_strapdown *s, size_t i0, size_t i1,
                               const sr_imu_geometry *geom, const sr_channel *ch,
                               bool z_from_angle, const char *run_path, track *tk, sr_error *err)
{
    size_t m = i1 - i0 + 1, n = s->n;
    memset(tk, 0, sizeof *tk);
    tk->x = malloc(m * sizeof *tk->x), tk->z = malloc(m * sizeof *tk->z);
    tk->sl = malloc(m * sizeof *tk->sl), tk->t = malloc(m * sizeof *tk->t);
    if (!tk->x || !tk->z || !tk->sl || !tk->t) {
        track_free(tk);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
    }
    const double h = geom->ref_height;
    double gx0 = s->X[i0] - h * sin(s->theta[i0]), gz0 = s->Z[i0] - h * cos(s->theta[i0]);
    double xmax = -INFINITY;
    bool moving = false;
    sr_status st = SR_OK;
    size_t k = 0;
    for (size_t i = i0; i <= i1 && !st; i++) {
        double gx = s->X[i] - h * sin(s->theta[i]) - gx0;
        double gz = s->Z[i] - h * cos(s->theta[i]) - gz0;
        double v = s->VX[i];
        if (v > 2 * SR_TRAIL_STOP_SPEED)
            moving = true;
        else if (moving && v < SR_TRAIL_STOP_SPEED) {
            /* stopping, or passing through zero into a reversal? */
            size_t j = i;
            while (j < n && fabs(s->VX[j]) <= 2 * SR_TRAIL_STOP_SPEED)
                j++;
            if (j < n && s->VX[j] < 0)
                st = sr_error_set(err, SR_E_RANGE, run_path, -1, -1,
                                  "the vehicle reverses inside the segment limits (backwards "
                                  "from t = %.3f s): non-monotonic X",
                                  sr_channel_time(ch, (int64_t)i));
            else
                st = sr_error_set(err, SR_E_RANGE, run_path, -1, -1,
                                  "the vehicle stops inside the segment limits (speed %.3f m/s "
                                  "at t = %.3f s); the profile would not be a function of X",
                                  v, sr_channel_time(ch, (int64_t)i));
        }
        if (!st && gx < xmax - SR_TRAIL_REVERSE_TOL)
            st = sr_error_set(err, SR_E_RANGE, run_path, -1, -1,
                              "the vehicle reverses inside the segment limits (X goes back by "
                              "%.3f m at t = %.3f s): non-monotonic X",
                              xmax - gx, sr_channel_time(ch, (int64_t)i));
        if (gx > xmax) {
            /* the ski as an inclinometer: the running surface's slope is
             * the ski's angle, dz/dx = -tan(theta), integrated along the
             * rebuilt X (trapezoid); free of the accelerometers' errors,
             * which at the 12-bit datasheet levels drift the doubly
             * integrated Z by metres */
            if (z_from_angle)
                gz = k ? tk->z[k - 1] + 0.5 * (tk->sl[k - 1] - tan(s->theta[i])) *
                                            (gx - tk->x[k - 1])
                       : 0.0;
            xmax = gx;
            tk->x[k] = gx;
            tk->z[k] = gz;
            tk->sl[k] = -tan(s->theta[i]);
            tk->t[k] = (double)i / s->fs;
            k++;
        }
    }
    tk->k = k;
    if (st)
        track_free(tk);
    return st;
}

/* Distance between the limits the strapdown gives (running surface under
 * the pivot), m. */
static double track_length(const sr_strapdown *s, size_t i0, size_t i1, double h)
{
    return s->X[i1] - h * sin(s->theta[i1]) - (s->X[i0] - h * sin(s->theta[i0]));
}

/* The segment length as evidence on the gyro bias (issue 15: the rests and
 * the protractor leave ~1.5e-5 rad/s, and a bias error b leaks gravity into
 * Ax, g b t, which the zero-velocity update leaves as an X error of about
 * -g b T^3 / 12: 6 m over an 80 s run, the 10 % X scale the issue saw). The
 * rebuilt distance between the limits must be the surveyed length L within
 * sigma_L = SR_TRAIL_LENGTH_REL L + SR_TRAIL_LENGTH_ABS (the accelerometer's
 * scale error and 12-bit steps); with the prior b0 +- sigma_b from the rests
 * and the closure, the bias minimising ((D(b) - L) / sigma_L)^2 + ((b - b0) /
 * sigma_b)^2, by Gauss-Newton with the slope dD/db taken once by a finite
 * difference (D is nearly linear in b). */
static sr_status length_bias(const sr_channel *ch[3], const char *run_path,
                             const sr_imu_geometry *geom, sr_strapdown_opts *sd, size_t i0,
                             size_t i1, double L, double *shift, sr_error *err)
{
    sr_strapdown s;
    *shift = 0.0;
    sr_status st = run_strapdown(ch, run_path, geom, sd, &s, err);
    if (st)
        return st;
    double h = geom->ref_height, b0 = s.gyro_bias, sb = s.gyro_bias_sigma;
    double D = track_length(&s, i0, i1, h);
    sr_strapdown_free(&s);
    if (!isfinite(sb) || !(sb > 0) || !(L > 0))
        return SR_OK;
    const double db = 1e-5;
    sd->gyro_bias = b0 + db;
    if ((st = run_strapdown(ch, run_path, geom, sd, &s, err)))
        return st;
    double k = (track_length(&s, i0, i1, h) - D) / db;
    sr_strapdown_free(&s);
    double sL = SR_TRAIL_LENGTH_REL * L + SR_TRAIL_LENGTH_ABS;
    double wL = 1.0 / (sL * sL), wb = 1.0 / (sb * sb), b = b0;
    for (int it = 0; it < 3 && isfinite(k) && k != 0.0; it++) {
        double step = (k * (L - D) * wL - (b - b0) * wb) / (k * k * wL + wb);
        b += step;
        sd->gyro_bias = b;
        if ((st = run_strapdown(ch, run_path, geom, sd, &s, err)))
            return st;
        D = track_length(&s, i0, i1, h);
        sr_strapdown_free(&s);
        if (fabs(step) < 1e-9)
            break;
    }
    sd->gyro_bias = b;
    *shift = b - b0;
    return SR_OK;
}

/* Solve the 3x3 system M c = r (Gaussian elimination with partial
 * pivoting); false when singular. */
static bool solve3(double M[3][3], double r[3], double c[3])
{
    for (int p = 0; p < 3; p++) {
        int q = p;
        for (int i = p + 1; i < 3; i++)
            if (fabs(M[i][p]) > fabs(M[q][p]))
                q = i;
        if (!(fabs(M[q][p]) > 0))
            return false;
        for (int j = 0; j < 3; j++) {
            double t = M[p][j];
            M[p][j] = M[q][j], M[q][j] = t;
        }
        double t = r[p];
        r[p] = r[q], r[q] = t;
        for (int i = p + 1; i < 3; i++) {
            double f = M[i][p] / M[p][p];
            for (int j = p; j < 3; j++)
                M[i][j] -= f * M[p][j];
            r[i] -= f * r[p];
        }
    }
    for (int p = 2; p >= 0; p--) {
        double v = r[p];
        for (int j = p + 1; j < 3; j++)
            v -= M[p][j] * c[j];
        c[p] = v / M[p][p];
    }
    return true;
}

/* The survey's slopes as evidence on the gyro bias (issue 15). The ski's
 * angle integrated over X, z_theta(x) = int -tan(theta) dx (X scaled to the
 * segment length), must climb between survey points as the survey does
 * (each point raised for the ski's bridging). A bias error beta and an
 * inclination offset a change theta by a + beta t, so z_theta by
 * -a int sec^2 dx - beta int t sec^2 dx; the weighted least squares of the
 * offset c, a and beta over the survey points, with priors a ~ N(0,
 * (3 sigma_incl)^2) and beta ~ N(0, sigma_b^2) (the rests and the closure),
 * gives beta. The points used are those the drift mode uses (the two ends in
 * endpoints mode). Point variance: the survey's sigma^2 times the readings
 * accumulated from the first point (a water level adds one reading per
 * interval) plus SLOPE_MODEL_SIGMA^2. */
static bool slope_bias(const track *tk, const sr_survey *sv, const sr_trail_opts *o,
                       const sr_imu_geometry *geom, double sigma_b, double sigma_incl,
                       double *beta)
{
    size_t k = tk->k;
    double L = sr_survey_length(sv), xe = tk->x[k - 1];
    if (!(L > 0) || !(xe > 0) || sv->n < 2)
        return false;
    double *xs = malloc(k * sizeof *xs), *zt = malloc(k * sizeof *zt);
    double *A = malloc(k * sizeof *A), *B = malloc(k * sizeof *B);
    bool ok = xs && zt && A && B;
    for (size_t i = 0; ok && i < k; i++) {
        xs[i] = tk->x[i] * L / xe;
        if (i == 0) {
            zt[0] = A[0] = B[0] = 0.0;
            continue;
        }
        double dx = xs[i] - xs[i - 1];
        double s0 = 1 + tk->sl[i - 1] * tk->sl[i - 1], s1 = 1 + tk->sl[i] * tk->sl[i];
        zt[i] = zt[i - 1] + 0.5 * (tk->sl[i - 1] + tk->sl[i]) * dx;
        A[i] = A[i - 1] + 0.5 * (s0 + s1) * dx;
        B[i] = B[i - 1] + 0.5 * (tk->t[i - 1] * s0 + tk->t[i] * s1) * dx;
    }
    double M[3][3] = {{0}}, r[3] = {0}, c[3] = {0};
    double sa = 3.0 * (sigma_incl > 0 ? sigma_incl : 1e-3);
    M[1][1] = 1.0 / (sa * sa);
    M[2][2] = isfinite(sigma_b) && sigma_b > 0 ? 1.0 / (sigma_b * sigma_b) : 0.0;
    double sig = isfinite(sv->sigma) ? sv->sigma : sr_survey_default_sigma(sv);
    bool rear = o->bridging && geom->ski_length > 0;
    size_t used = 0, first = SIZE_MAX;
    for (size_t j = 0; ok && j < sv->n; j++) {
        double xj = sv->x[j];
        if (xj < -SR_DRIFT_COVER_TOL || xj > L + SR_DRIFT_COVER_TOL)
            continue;
        if (o->drift == SR_DRIFT_ENDPOINTS && xj > SR_DRIFT_COVER_TOL &&
            xj < L - SR_DRIFT_COVER_TOL)
            continue;
        if (first == SIZE_MAX)
            first = j;
        double zj = sr_interp1(xs, zt, k, xj);
        double y = sv->z[j];
        if (rear)
            y += sr_drift_bridge_raise(xs, zt, tk->sl, k, xj, zj, geom->pivot_from_tail,
                                       geom->ski_length - geom->pivot_from_tail);
        double res = y - zj;
        double h[3] = {1.0, -sr_interp1(xs, A, k, xj), -sr_interp1(xs, B, k, xj)};
        double acc = !strcmp(sv->method, "water-level") ? (double)(j - first) + 1.0 : 1.0;
        double w = 1.0 / (sig * sig * acc + SLOPE_MODEL_SIGMA * SLOPE_MODEL_SIGMA);
        for (int p = 0; p < 3; p++) {
            r[p] += w * h[p] * res;
            for (int q = 0; q < 3; q++)
                M[p][q] += w * h[p] * h[q];
        }
        used++;
    }
    ok = ok && used >= 2 && solve3(M, r, c) && isfinite(c[2]);
    free(xs), free(zt), free(A), free(B);
    if (ok)
        *beta = c[2];
    return ok;
}

/* Warnings (stderr and drift.json): the X scale or the closure beyond what
 * a sound recording shows (issue 15: 3 %, 0.1 deg); the gyro bias the
 * length (and with the smoother the survey) pulled from the rests' and the
 * protractor's estimate by more than SR_TRAIL_WARN_LENGTH sigma and
 * SR_TRAIL_WARN_BIAS_ABS; the smoother's Ax scale error beyond 3 %
 * (ax_scale, NAN: classic path). */
static void add_warnings(sr_drift_report *rep, double mismatch, double len_shift,
                         double sigma_b, double ax_scale, const char *run_path)
{
    if (isfinite(sigma_b) && fabs(len_shift) > SR_TRAIL_WARN_LENGTH * sigma_b &&
        fabs(len_shift) > SR_TRAIL_WARN_BIAS_ABS && rep->nwarn < SR_DRIFT_MAX_WARN) {
        snprintf(rep->warn[rep->nwarn], sizeof rep->warn[0],
                 "the segment length needs a gyro bias %.1f sigma from the rests' and the "
                 "protractor's (%.3g rad/s): wrong segment length, limits or survey distances?",
                 len_shift / sigma_b, len_shift);
        sr_log_warn("%s: %s", run_path, rep->warn[rep->nwarn++]);
    }
    if (isfinite(ax_scale) && fabs(ax_scale) > SR_TRAIL_WARN_XSCALE &&
        rep->nwarn < SR_DRIFT_MAX_WARN) {
        snprintf(rep->warn[rep->nwarn], sizeof rep->warn[0],
                 "the segment length needs an Ax scale error of %.1f %% (datasheet bound 1 %%): "
                 "wrong segment length, limits or survey distances?",
                 100.0 * ax_scale);
        sr_log_warn("%s: %s", run_path, rep->warn[rep->nwarn++]);
    }
    if (fabs(rep->x_scale - 1.0) > SR_TRAIL_WARN_XSCALE && rep->nwarn < SR_DRIFT_MAX_WARN) {
        snprintf(rep->warn[rep->nwarn], sizeof rep->warn[0],
                 "x_scale %.4f is more than %.0f %% from 1: the distance travelled disagrees "
                 "with the segment length (wrong limits, length or sensor calibration?)",
                 rep->x_scale, 100 * SR_TRAIL_WARN_XSCALE);
        sr_log_warn("%s: %s", run_path, rep->warn[rep->nwarn++]);
    }
    if (isfinite(mismatch) && fabs(mismatch) > SR_TRAIL_WARN_CLOSURE * M_PI / 180.0 &&
        rep->nwarn < SR_DRIFT_MAX_WARN) {
        snprintf(rep->warn[rep->nwarn], sizeof rep->warn[0],
                 "closure mismatch %.3f deg exceeds %.1f deg: the rests, the gyro and the "
                 "protractor readings disagree",
                 mismatch * 180.0 / M_PI, SR_TRAIL_WARN_CLOSURE);
        sr_log_warn("%s: %s", run_path, rep->warn[rep->nwarn++]);
    }
}

/* The survey points as height measurements for the smoother (rts.h): each
 * at the sample where the pass-1 track (X scaled to the segment length)
 * reaches it, raised for the ski's bridging (drift.h) as the drift
 * correction raises it, relative to the first limit; its slope the
 * survey's grade there. Endpoints mode: the end point alone. */
static sr_rts_height *survey_heights(const track *tk, const sr_survey *sv, const sr_trail_opts *o,
                                     const sr_imu_geometry *geom, double fs, size_t *nh)
{
    size_t k = tk->k, m = 0;
    double L = sr_survey_length(sv), xe = tk->x[k - 1];
    *nh = 0;
    double *xs = malloc(k * sizeof *xs);
    sr_rts_height *h = malloc((sv->n ? sv->n : 1) * sizeof *h);
    if (!xs || !h || !(xe > 0) || !(L > 0)) {
        free(xs), free(h);
        return NULL;
    }
    for (size_t i = 0; i < k; i++)
        xs[i] = tk->x[i] * L / xe;
    bool rear = o->bridging && geom->ski_length > 0;
    double front = geom->ski_length - geom->pivot_from_tail;
    double base = sr_interp1(sv->x, sv->z, sv->n, 0.0);
    if (rear)
        base += sr_drift_bridge_raise(xs, tk->z, tk->sl, k, 0.0, tk->z[0], geom->pivot_from_tail,
                                      front);
    double sig = isfinite(sv->sigma) ? sv->sigma : sr_survey_default_sigma(sv);
    for (size_t j = 0; j < sv->n; j++) {
        double xj = sv->x[j];
        if (xj <= SR_DRIFT_COVER_TOL || xj > L + SR_DRIFT_COVER_TOL)
            continue;
        if (o->drift == SR_DRIFT_ENDPOINTS && xj < L - SR_DRIFT_COVER_TOL)
            continue;
        double zj = sr_interp1(xs, tk->z, k, xj), y = sv->z[j];
        if (rear)
            y += sr_drift_bridge_raise(xs, tk->z, tk->sl, k, xj, zj, geom->pivot_from_tail,
                                       front);
        /* the ski's slope where it passes the point: the running surface's
         * local slope links an X error to a height error */
        h[m].slope = sr_interp1(xs, tk->sl, k, xj);
        h[m].x = xj;
        h[m].dz = y - base;
        h[m].sigma = sqrt(sig * sig + SLOPE_MODEL_SIGMA * SLOPE_MODEL_SIGMA);
        h[m].sample = (size_t)lround(sr_interp1(xs, tk->t, k, xj) * fs);
        m++;
    }
    free(xs);
    *nh = m;
    return h;
}

/* The whole-record smoother (rts.h) on the strapdown without its ramp
 * zero-velocity update: pass 1 with the rests, the protractor, the
 * constraint and the segment length; pass 2 adds the survey's heights at
 * the passages pass 1 places. */
static sr_status smooth_track(const sr_channel *ch[3], const char *run_path,
                              const sr_imu_geometry *geom, const sr_survey *sv,
                              const sr_trail_opts *o, const sr_strapdown_opts *sd0, size_t i0,
                              size_t i1, sr_strapdown *s, track *tk, sr_rts_result *res0,
                              double *bias_shift, sr_error *err)
{
    sr_strapdown_opts sd = *sd0;
    sd.zupt = false;
    size_t n = (size_t)ch[0]->n;
    double *fx = malloc(n * sizeof *fx), *fz = malloc(n * sizeof *fz);
    sr_rts_height *hs = NULL;
    size_t nh = 0;
    sr_status st = SR_OK;
    if (!fx || !fz)
        st = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
    const int npass = SMOOTH_PASSES;
    for (int pass = 0; !st && pass < npass; pass++) {
        if ((st = run_strapdown(ch, run_path, geom, &sd, s, err)))
            break;
        for (size_t i = 0; i < n; i++) {
            fx[i] = ch[0]->data[i] - geom->ax_offset - s->ax_bias;
            fz[i] = ch[1]->data[i] - geom->az_offset - s->az_bias;
        }
        sr_rts_opts ro;
        sr_rts_opts_default(&ro);
        ro.rest_start = s->rest_start;
        ro.rest_end = s->rest_end;
        sr_rts_noise_from_data(ch[0]->data, ch[1]->data, ch[2]->data, n, ch[0]->rate, &ro);
        ro.theta1 = sd.theta1;
        ro.incl_sigma = sd.incl_sigma;
        ro.i0 = i0, ro.i1 = i1;
        ro.length = o->length_closure ? sr_survey_length(sv) : NAN;
        ro.ref_height = geom->ref_height;
        ro.heights = hs;
        ro.nheights = nh;
        if (pass >= 1 && !hs)
            st = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
        double b0 = s->gyro_bias, vx1 = s->VX[n - 1], vz1 = s->VZ[n - 1];
        sr_rts_result res;
        if (!st)
            st = sr_rts_correct(s, fx, fz, &ro, pass == 0 ? res0 : &res, err);
        /* the corrections as the classic path reports them: the bias shift
         * (gyro_bias_rests_closure_length_survey, the length warning), the
         * end velocity removed, the closure left over */
        *bias_shift = s->gyro_bias - b0;
        s->zupt_vx = vx1, s->zupt_vz = vz1;
        if (isfinite(sd.theta1))
            s->theta1_mismatch = s->theta[n - 1] - sd.theta1;
        if (!st)
            st = extract_track(s, i0, i1, geom, ch[0], o->z_from_angle, run_path, tk, err);
        if (st) {
            sr_strapdown_free(s);
            break;
        }
        if (pass + 1 < npass) {
            free(hs);
            hs = survey_heights(tk, sv, o, geom, ch[0]->rate, &nh);
            track_free(tk);
            sr_strapdown_free(s);
        }
    }
    free(fx), free(fz), free(hs);
    return st;
}

/* Steps 2-6: by default the whole-record smoother (smooth_track) when the
 * recording has both rests; otherwise (or with o->smoother false) the
 * classic path, the gyro bias from the rests and the closure (strapdown.c),
 * the segment length (length_bias), optionally the survey's slopes
 * (slope_bias, iterated: the track moves with the bias). *smoothed: which. */
static sr_status rebuild_track(const sr_channel *ch[3], const char *run_path,
                               const sr_imu_geometry *geom, const sr_survey *sv,
                               const sr_trail_opts *o, sr_strapdown_opts *sd, size_t i0,
                               size_t i1, sr_strapdown *s, track *tk, double *len_shift,
                               double *beta_sum, bool *smoothed, sr_error *err)
{
    sr_status st;
    bool rests = false;
    if (o->smoother) { /* the smoother needs both rests (its ZUPTs); else classic */
        if ((st = run_strapdown(ch, run_path, geom, sd, s, err)))
            return st;
        rests = s->rest_start > 0 && s->rest_end > 0;
        sr_strapdown_free(s);
    }
    *smoothed = rests;
    if (rests) {
        sr_rts_result res;
        st = smooth_track(ch, run_path, geom, sv, o, sd, i0, i1, s, tk, &res, len_shift, err);
        if (!st) /* the Ax scale error the length asked for (add_warnings) */
            *beta_sum = res.ax_scale;
        return st;
    }
    if (o->length_closure &&
        (st = length_bias(ch, run_path, geom, sd, i0, i1, sr_survey_length(sv), len_shift, err)))
        return st;
    for (size_t it = 0;; it++) {
        if ((st = run_strapdown(ch, run_path, geom, sd, s, err)))
            return st;
        if ((st = extract_track(s, i0, i1, geom, ch[0], o->z_from_angle, run_path, tk, err))) {
            sr_strapdown_free(s);
            return st;
        }
        double beta;
        if (it >= SLOPE_ITER || !o->survey_slopes ||
            !slope_bias(tk, sv, o, geom, s->gyro_bias_sigma, sd->incl_sigma, &beta) ||
            fabs(beta) < 1e-9)
            return SR_OK;
        *beta_sum += beta;
        sd->gyro_bias = s->gyro_bias - beta;
        track_free(tk);
        sr_strapdown_free(s);
    }
}

/* Rebuilt x (from the first limit) at the flags strictly between the limits
 * (station flags); *out owned by the caller (NULL: out of memory). */
static size_t station_flags(const sr_run *run, const char *event_name, const sr_strapdown *s,
                            const sr_channel *ch, double t0, double t1, double d, size_t i0,
                            double h, double **out)
{
    double fs = ch->rate, gx0 = s->X[i0] - h * sin(s->theta[i0]);
    size_t nfl = 0;
    double *flx = malloc((run->nevents ? run->nevents : 1) * sizeof *flx);
    for (size_t e = 0; flx && e < run->nevents; e++) {
        const sr_event *ev = &run->events[e];
        if (strcmp(ev->name, event_name) || !(ev->t > t0 + 0.5 / fs) || !(ev->t < t1 - 0.5 / fs))
            continue;
        size_t ie = (size_t)lround((ev->t + d - ch->t0) * fs);
        if (ie >= s->n)
            continue;
        flx[nfl++] = s->X[ie] - h * sin(s->theta[ie]) - gx0;
    }
    *out = flx;
    return nfl;
}

/* The profile's header: provenance, the corrections and their evidence. */
static void set_meta(sr_profile *out, const sr_run *run, const char *run_path,
                     const char *survey_path, const sr_trail_opts *o, const sr_drift_report *rep,
                     double t0, double t1, double gyro_bias, char diag[5][96])
{
    char buf[208];
    sr_profile_set_meta(out, "source", run_path);
    sr_profile_set_meta(out, "run", run->id);
    snprintf(buf, sizeof buf, "%g", o->spacing);
    sr_profile_set_meta(out, "spacing_m", buf);
    snprintf(buf, sizeof buf, "%s%s%s", sr_drift_mode_name(rep->mode),
             rep->mode == SR_DRIFT_SURVEY ? " " : "",
             rep->mode == SR_DRIFT_SURVEY ? sr_survey_fit_name(rep->fit) : "");
    sr_profile_set_meta(out, "drift_correction", buf);
    snprintf(buf, sizeof buf, "%.4f,%.4f", t0, t1);
    sr_profile_set_meta(out, "limits_s", buf);
    snprintf(buf, sizeof buf, "%.6f", rep->x_scale);
    sr_profile_set_meta(out, "x_scale", buf);
    snprintf(buf, sizeof buf, "%.6f", rep->rms_after);
    sr_profile_set_meta(out, "survey_rms_residual_m", buf);
    snprintf(buf, sizeof buf, "%.6g", gyro_bias);
    sr_profile_set_meta(out, "gyro_bias_rad_s", buf);
    sr_profile_set_meta(out, "accel_bias_mps2", diag[0]);
    sr_profile_set_meta(out, "theta1_mismatch_deg", diag[1]);
    sr_profile_set_meta(out, "rests_s", diag[2]);
    sr_profile_set_meta(out, "zupt_removed_mps", diag[3]);
    sr_profile_set_meta(out, "gyro_bias_rests_closure_length_survey", diag[4]);
    snprintf(buf, sizeof buf, "%zu", rep->x_stations);
    sr_profile_set_meta(out, "x_stations", buf);
    sr_profile_set_meta(out, "z_source", o->z_from_angle ? "ski angle" : "accelerations");
    sr_profile_set_meta(out, "survey", survey_path ? survey_path : "");
    sr_profile_set_meta(out, "reference", "ski running surface below the pivot (seed 2.5.1)");
}

sr_status sr_trail_rebuild(const sr_run *run, const char *run_path, const sr_imu_geometry *geom,
                           const sr_survey *sv, const char *survey_path, const sr_trail_opts *o,
                           sr_profile *out, sr_drift_report *rep, sr_error *err)
{
    memset(out, 0, sizeof *out);
    sr_drift_report local;
    if (!rep)
        rep = &local;
    memset(rep, 0, sizeof *rep);
    const sr_channel *ch[3];
    sr_status st = get_channels(run, run_path, o, ch, err);
    if (st)
        return st;
    double t0, t1;
    if ((st = get_limits(run, run_path, o, ch[0], &t0, &t1, err)))
        return st;
    if (sv->n < 2)
        return sr_error_set(err, SR_E_RANGE, survey_path, -1, -1,
                            "survey has %zu point%s; the rebuild needs at least two", sv->n,
                            sv->n == 1 ? "" : "s");
    sr_strapdown_opts sd = o->sd;
    sd.theta0 = isfinite(o->theta0) ? o->theta0 : sv->incl_start;
    sd.theta1 = isfinite(o->theta1) ? o->theta1 : sv->incl_end;
    /* seed §2.4.2: at rest on the first limit until the first flag, stopped
     * only past the second limit */
    sd.motion_start = t0 + o->aa_delay - ch[0]->t0;
    sd.motion_end = t1 + o->aa_delay - ch[0]->t0;
    if (!isfinite(sd.theta0))
        return sr_error_set(err, SR_E_NOTFOUND, survey_path, -1, -1,
                            "no initial inclination: the survey has no inclination_start_deg "
                            "and none was given (step 1 of seed §2.5.1 needs it)");
    if (!(o->spacing > 0))
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "spacing must be > 0");

    /* steps 2-6, the gyro bias refined by the survey's slopes */
    size_t n = (size_t)ch[0]->n;
    double fs = ch[0]->rate, d = o->aa_delay;
    size_t i0 = (size_t)lround((t0 + d - ch[0]->t0) * fs);
    size_t i1 = (size_t)lround((t1 + d - ch[0]->t0) * fs);
    if (i1 >= n)
        i1 = n - 1;
    if (i0 >= i1)
        i0 = i1 > 0 ? i1 - 1 : 0;
    sr_strapdown s;
    track tk = {0};
    double len_shift = 0.0, beta_sum = 0.0;
    bool smoothed = false;
    if ((st = rebuild_track(ch, run_path, geom, sv, o, &sd, i0, i1, &s, &tk, &len_shift,
                            &beta_sum, &smoothed, err)))
        return st;
    size_t k = tk.k;
    double *x = tk.x, *z = tk.z, *sl = tk.sl;
    free(tk.t);
    tk.t = NULL;
    if (s.rest_start == 0)
        sr_log_warn("%s: no rest found at the start of the recording; no static alignment",
                    run_path);
    if (s.rest_end == 0)
        sr_log_warn("%s: no rest found at the end of the recording; no zero-velocity update",
                    run_path);
    double *flx;
    size_t nfl = station_flags(run, o->event_name, &s, ch[0], t0, t1, d, i0, geom->ref_height,
                               &flx);
    double s_theta_bias = s.gyro_bias, mismatch = s.theta1_mismatch;
    double sigma_b = s.gyro_bias_sigma;
    /* smoother: beta_sum carried the Ax scale state (no slope fit there) */
    double ax_scale = smoothed ? beta_sum : NAN;
    beta_sum = smoothed ? 0.0 : beta_sum;
    char diag[5][96];
    snprintf(diag[0], sizeof diag[0], "%.6g,%.6g", s.ax_bias, s.az_bias);
    snprintf(diag[1], sizeof diag[1], "%.4f", s.theta1_mismatch * 180.0 / M_PI);
    snprintf(diag[2], sizeof diag[2], "%.2f,%.2f", (double)s.rest_start / fs,
             (double)s.rest_end / fs);
    snprintf(diag[3], sizeof diag[3], "%.6g,%.6g", s.zupt_vx, s.zupt_vz);
    snprintf(diag[4], sizeof diag[4], "%.6g,%.6g,%.6g,%.6g", s.gyro_bias_rests,
             s.gyro_bias_closure, len_shift, -beta_sum);
    sr_strapdown_free(&s);
    if (!flx)
        st = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
    if (!st && k < 2)
        st = sr_error_set(err, SR_E_RANGE, run_path, -1, -1,
                          "the ski does not move between the segment limits %g and %g s", t0, t1);
    /* step 7 */
    if (!st)
    {
        sr_drift_opts dop = {o->drift, o->fit, 0.0, 0.0, sl};
        if (o->bridging && geom->ski_length > 0) {
            dop.bridge_rear = geom->pivot_from_tail;
            dop.bridge_front = geom->ski_length - geom->pivot_from_tail;
        }
        st = sr_drift_correct(x, z, k, flx, nfl, sv, survey_path, &dop, rep, err);
    }
    if (!st)
        add_warnings(rep, mismatch, len_shift, sigma_b, ax_scale, run_path);
    free(flx);
    free(sl);
    if (st) {
        free(x), free(z);
        if (rep == &local)
            sr_drift_report_free(rep);
        return st;
    }
    /* resampling (seed §2.5.1: constant 0.05 m) */
    double L = rep->length;
    size_t nq = (size_t)floor(L / o->spacing + 1e-9) + 1;
    st = sr_profile_init(out, 0.0, o->spacing, nq);
    if (!st)
        st = sr_resample_uniform(x, z, k, 0.0, o->spacing, nq, SR_EXTRAP_CLAMP, out->z, err);
    free(x), free(z);
    if (st) {
        sr_profile_free(out);
        if (rep == &local)
            sr_drift_report_free(rep);
        return st;
    }
    set_meta(out, run, run_path, survey_path, o, rep, t0, t1, s_theta_bias, diag);
    if (rep == &local)
        sr_drift_report_free(rep);
    return SR_OK;
}

sr_status sr_trail_rebuild_files(const char *run_dir, const char *geometry_path,
                                 const char *survey_path, const sr_trail_opts *o,
                                 const char *profile_path, bool erd, bool force,
                                 sr_drift_report *rep_out, sr_error *err)
{
    char drift_path[1024], erd_path[1024];
    sr_trail_sibling_path(profile_path, ".drift.json", drift_path, sizeof drift_path);
    sr_trail_sibling_path(profile_path, ".erd", erd_path, sizeof erd_path);
    if (!force) {
        const char *outs[3] = {profile_path, drift_path, erd ? erd_path : NULL};
        for (int k = 0; k < 3; k++)
            if (outs[k] && sr_path_exists(outs[k]))
                return sr_error_set(err, SR_E_EXISTS, outs[k], -1, -1,
                                    "output exists (use --force to overwrite)");
    }
    sr_imu_geometry geom;
    sr_status st = sr_imu_geometry_read(geometry_path, &geom, err);
    if (st)
        return st;
    sr_survey sv;
    if ((st = sr_survey_read(survey_path, &sv, err)))
        return st;
    sr_run *run = NULL;
    if ((st = sr_run_read(run_dir, true, &run, err))) {
        sr_survey_free(&sv);
        return st;
    }
    sr_profile prof;
    sr_drift_report rep;
    st = sr_trail_rebuild(run, run_dir, &geom, &sv, survey_path, o, &prof, &rep, err);
    sr_run_free(run);
    sr_survey_free(&sv);
    if (st)
        return st;
    cJSON *dj = sr_drift_report_json(&rep);
    if (dj) {
        /* the strapdown's own corrections, as in the profile's header */
        static const char *const keys[] = {"limits_s", "gyro_bias_rad_s", "accel_bias_mps2",
                                           "theta1_mismatch_deg", "rests_s",
                                           "zupt_removed_mps",
                                           "gyro_bias_rests_closure_length_survey"};
        cJSON *rb = cJSON_AddObjectToObject(dj, "rebuild");
        for (size_t k = 0; rb && k < sizeof keys / sizeof keys[0]; k++) {
            const char *v = sr_profile_get_meta(&prof, keys[k]);
            if (v)
                cJSON_AddStringToObject(rb, keys[k], v);
        }
        cJSON_AddStringToObject(dj, "run", run_dir);
        cJSON_AddStringToObject(dj, "survey", survey_path);
        cJSON_AddStringToObject(dj, "geometry", geometry_path);
    }
    /* write the JSON and ERD first so a failure leaves no profile behind */
    if (!dj)
        st = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
    if (!st)
        st = sr_json_write_file(drift_path, dj, force, err);
    if (!st && erd) {
        const char *title = sr_profile_get_meta(&prof, "run");
        st = sr_profile_write_erd(erd_path, &prof, title ? title : "snowride profile", force, err);
        if (st)
            remove(drift_path);
    }
    if (!st) {
        st = sr_profile_write(profile_path, &prof, force, err);
        if (st) {
            remove(drift_path);
            if (erd)
                remove(erd_path);
        }
    }
    cJSON_Delete(dj);
    sr_profile_free(&prof);
    if (rep_out)
        *rep_out = rep;
    else
        sr_drift_report_free(&rep);
    return st;
}
