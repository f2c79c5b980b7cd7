/* strapdown.c — in-plane strapdown integration (seed §2.5.1 steps 2-6,
 * with the static alignment and zero-velocity update of strapdown.h). */
#include "snowride/strapdown.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/numerics.h"

/* Rest detector: the 0.5 s centred moving average of each channel against
 * its mean over the first (last) 0.5 s. The averaging removes the engine and
 * track vibration (10 Hz and up) and the ADC flicker; the 12-bit quantum of
 * a +-20 g accelerometer is 0.096 m/s^2 and of a +-150 deg/s gyro
 * 1.3e-3 rad/s (Table 2.2), and motion is declared beyond 1.5 accelerometer
 * quanta or three gyro quanta. */
#define REST_ACC_TOL 0.15   /* m/s^2 */
#define REST_RATE_TOL 0.004 /* rad/s */
#define REST_WIN_S 0.5      /* s, averaging window and reference window */
/* s kept away from the detected motion: a smooth start reaches the
 * thresholds some 0.5 s after the body starts to move (the centred average
 * sees it a quarter second early, not enough). At the start the first time
 * flag gives the rest whole (find_rests); the final rest loses this margin
 * unless its length is given (rest_end_s). */
#define REST_MARGIN_S 0.5
/* block length of the rest-mean variance estimate (the 40 Hz anti-alias
 * filter correlates the noise over some 10 ms; 0.1 s blocks are nearly
 * independent) */
#define REST_BLOCK_S 0.1
/* floor of a rest mean's standard deviation, rad/s: a constant ADC code at
 * rest (noise below one 12-bit step) shows no scatter but is uncertain by a
 * fraction of the step (1.3e-3 rad/s over +-150 deg/s) */
#define REST_MEAN_FLOOR 2e-5

void sr_strapdown_opts_default(sr_strapdown_opts *o)
{
    o->theta0 = 0.0;
    o->theta1 = NAN;
    o->align = true;
    o->zupt = true;
    o->rest_min = 0.3;
    o->alpha_window = 0.02;
    o->theta1_correct = false;
    o->motion_start = NAN;
    o->motion_end = NAN;
    o->rest_start_s = NAN;
    o->rest_end_s = NAN;
    o->incl_sigma = 0.05 * M_PI / 180.0;
    o->gyro_bias = NAN;
}

/* Samples from one end (dir +1: the start) until motion. ma: the three
 * moving averages. */
static size_t rest_run(double *const ma[3], const double *const raw[3], size_t n, size_t nref,
                       int dir)
{
    static const double tol[3] = {REST_ACC_TOL, REST_ACC_TOL, REST_RATE_TOL};
    double ref[3] = {0, 0, 0};
    for (int c = 0; c < 3; c++) {
        for (size_t k = 0; k < nref; k++)
            ref[c] += raw[c][dir > 0 ? k : n - 1 - k];
        ref[c] /= (double)nref;
    }
    /* the centred average is whole only half a window from the ends */
    size_t k = nref / 2;
    for (; k < n; k++) {
        size_t i = dir > 0 ? k : n - 1 - k;
        int moving = 0;
        for (int c = 0; c < 3; c++)
            moving |= fabs(ma[c][i] - ref[c]) > tol[c];
        if (moving)
            break;
    }
    return k;
}

void sr_strapdown_detect_rest(const double *ax, const double *az, const double *omega, size_t n,
                              double fs, size_t *rest_start, size_t *rest_end)
{
    size_t nref = (size_t)(REST_WIN_S * fs);
    size_t margin = (size_t)(REST_MARGIN_S * fs);
    *rest_start = *rest_end = 0;
    if (nref < 1 || n < 4 * nref)
        return;
    const double *raw[3] = {ax, az, omega};
    double *ma[3] = {malloc(n * sizeof(double)), malloc(n * sizeof(double)),
                     malloc(n * sizeof(double))};
    if (ma[0] && ma[1] && ma[2]) {
        for (int c = 0; c < 3; c++)
            sr_moving_average(raw[c], n, nref | 1, ma[c]);
        size_t a = rest_run(ma, raw, n, nref, +1);
        size_t b = rest_run(ma, raw, n, nref, -1);
        if (a >= n) { /* never moved: the whole recording is one rest */
            *rest_start = n;
        } else {
            *rest_start = a > margin ? a - margin : 0;
            *rest_end = b > margin ? b - margin : 0;
        }
    }
    for (int c = 0; c < 3; c++)
        free(ma[c]);
}

void sr_strapdown_free(sr_strapdown *s)
{
    if (!s)
        return;
    free(s->theta);
    free(s->omega);
    free(s->X);
    free(s->Z);
    free(s->VX);
    free(s->VZ);
    memset(s, 0, sizeof *s);
}

static double mean_of(const double *x, size_t i0, size_t i1)
{
    double m = 0;
    for (size_t i = i0; i < i1; i++)
        m += x[i];
    return i1 > i0 ? m / (double)(i1 - i0) : 0.0;
}

/* Rest lengths in samples: detected (strapdown.h), capped by the time
 * flags, or as given; shorter than rest_min: none. */
static void find_rests(const double *ax, const double *az, const double *omega, size_t n,
                       double fs, const sr_strapdown_opts *o, size_t *r0p, size_t *r1p)
{
    size_t r0 = 0, r1 = 0;
    sr_strapdown_detect_rest(ax, az, omega, n, fs, &r0, &r1);
    if (r0 < n && isfinite(o->motion_start) && o->motion_start >= 0) {
        /* at rest on the first limit until the first flag (seed §2.4.2): the
         * detector's verdict, up to the flag, and the whole of it when the
         * detector saw no motion before */
        size_t cap = (size_t)floor(o->motion_start * fs);
        size_t det = r0 + (size_t)(REST_MARGIN_S * fs);
        r0 = det >= cap ? cap : r0;
    }
    if (isfinite(o->motion_end) && o->motion_end >= 0) {
        size_t first = (size_t)ceil(o->motion_end * fs);
        size_t cap = first < n ? n - first : 0;
        if (r1 > cap)
            r1 = cap;
    }
    if (isfinite(o->rest_start_s) && o->rest_start_s >= 0)
        r0 = (size_t)floor(o->rest_start_s * fs);
    if (isfinite(o->rest_end_s) && o->rest_end_s >= 0)
        r1 = (size_t)floor(o->rest_end_s * fs);
    size_t rmin = (size_t)ceil(o->rest_min * fs);
    if (r0 >= n) { /* no motion at all: alignment over everything */
        r0 = n;
        r1 = 0;
    }
    if (r0 < rmin)
        r0 = 0;
    if (r1 < rmin || r0 + r1 >= n)
        r1 = 0;
    *r0p = r0;
    *r1p = r1;
}

/* Sum of squared deviations of REST_BLOCK_S block means from m over
 * [i0, i1), and the number of blocks. */
static void block_scatter(const double *x, size_t i0, size_t i1, size_t blk, double m,
                          double *ss, size_t *nb)
{
    for (size_t b = i0; b + blk <= i1; b += blk) {
        double d = mean_of(x, b, b + blk) - m;
        *ss += d * d;
        (*nb)++;
    }
}

/* The constant gyro bias from all the evidence (issue 15): the mean rate
 * over both rests (weighted by their length; its variance from the scatter of
 * 0.1 s block means) and the protractor closure, (integral of the rate - (theta1
 * - theta0)) / T with variance 2 sigma_incl^2 / T^2, combined by inverse
 * variance (a constant bias: the rests are some 80 s apart and the
 * 12-bit rate's rest means scatter by ~1e-4 rad/s, so a ramp between them
 * bends X by several per cent). theta1_correct: the closure alone (the
 * seed's linear gyro-bias correction). */
static void gyro_bias(const double *omega, size_t n, double fs, size_t r0, size_t r1,
                      const sr_strapdown_opts *o, sr_strapdown *out)
{
    double dt = 1.0 / fs, T = (double)(n - 1) * dt;
    double br = NAN, vr = INFINITY, bc = NAN, vc = INFINITY;
    if (o->align && r0 + r1 > 0) {
        br = (mean_of(omega, 0, r0) * (double)r0 + mean_of(omega, n - r1, n) * (double)r1) /
             (double)(r0 + r1);
        size_t blk = (size_t)lround(REST_BLOCK_S * fs), nb = 0;
        double ss = 0;
        if (blk < 1)
            blk = 1;
        block_scatter(omega, 0, r0, blk, br, &ss, &nb);
        block_scatter(omega, n - r1, n, blk, br, &ss, &nb);
        double v = nb > 1 ? ss / (double)(nb - 1) / (double)nb : 0.0;
        vr = fmax(v, REST_MEAN_FLOOR * REST_MEAN_FLOOR);
    }
    if (isfinite(o->theta1) && T > 0) {
        double integ = 0;
        for (size_t i = 1; i < n; i++)
            integ += 0.5 * (omega[i] + omega[i - 1]) * dt;
        bc = (integ - (o->theta1 - o->theta0)) / T;
        double si = o->incl_sigma > 0 ? o->incl_sigma : 1e-6;
        vc = 2.0 * si * si / (T * T);
    }
    out->gyro_bias_rests = br;
    out->gyro_bias_closure = bc;
    double b = 0.0, v = INFINITY;
    if (o->theta1_correct && isfinite(bc))
        b = bc, v = vc;
    else if (isfinite(br) && isfinite(bc))
        v = 1.0 / (1.0 / vr + 1.0 / vc), b = v * (br / vr + bc / vc);
    else if (isfinite(br))
        b = br, v = vr;
    else if (isfinite(bc))
        b = bc, v = vc;
    if (isfinite(o->gyro_bias))
        b = o->gyro_bias;
    out->gyro_bias = b;
    out->gyro_bias_sigma = sqrt(v);
}

/* Accelerometer biases: at rest the accelerometers read gravity at the
 * measured inclination (f_x = -g sin theta, f_z = g cos theta); the initial
 * rest, else the final one at theta1. */
static void accel_bias(const double *ax, const double *az, size_t n, size_t r0, size_t r1,
                       const sr_imu_geometry *geom, const sr_strapdown_opts *o, double *bx,
                       double *bz)
{
    double g = geom->gravity;
    *bx = *bz = 0.0;
    if (!o->align)
        return;
    if (r0 > 0) {
        *bx = mean_of(ax, 0, r0) - geom->ax_offset + g * sin(o->theta0);
        *bz = mean_of(az, 0, r0) - geom->az_offset - g * cos(o->theta0);
    } else if (r1 > 0 && isfinite(o->theta1)) {
        *bx = mean_of(ax, n - r1, n) - geom->ax_offset + g * sin(o->theta1);
        *bz = mean_of(az, n - r1, n) - geom->az_offset - g * cos(o->theta1);
    }
}

/* Linear-in-time zero-velocity update of v over the motion [ia, ib): zero
 * on the initial rest, the final rest's mean removed at ib and after. */
static double zupt(double *v, size_t n, size_t ia, size_t ib)
{
    double v0 = v[ia], e = mean_of(v, ib, n) - v0;
    for (size_t i = 0; i < n; i++) {
        double f = i <= ia ? 0.0 : i >= ib ? 1.0 : (double)(i - ia) / (double)(ib - ia);
        v[i] -= v0 + e * f;
    }
    for (size_t i = 0; i < ia; i++)
        v[i] = 0.0;
    for (size_t i = ib; i < n; i++)
        v[i] = 0.0;
    return e + v0;
}

/* Inertial acceleration of Q, the point midway between the two sensors
 * (body c = (r_ax + r_az) / 2), steps 2-4: each reading carried to Q with
 * the rigid-body terms of its half of the separation d = r_az - r_ax,
 * (R r)'' . e_x = alpha r_z - omega^2 r_x and (R r)'' . e_z = -alpha r_x -
 * omega^2 r_z (e_x' = -omega e_z, e_z' = omega e_x); the lever arm c itself
 * is removed at position level afterwards (exact, no smoothed angular
 * acceleration), so the smoothing acts on |d| / 2 alone (1 cm on the
 * default ski instead of the 7 cm arm). */
static void accel_q(const double *ax, const double *az, size_t n, const double *th,
                    const double *w, const double *alpha, const sr_imu_geometry *geom, double bx,
                    double bz, double *AX, double *AZ)
{
    const double g = geom->gravity;
    const double hu = 0.5 * (geom->lever_az[0] - geom->lever_ax[0]);
    const double hw = 0.5 * (geom->lever_az[1] - geom->lever_ax[1]);
    for (size_t i = 0; i < n; i++) {
        double s = sin(th[i]), c = cos(th[i]), w2 = w[i] * w[i];
        double asx = ax[i] - geom->ax_offset - bx + g * s;  /* a . e_x at the Ax sensor */
        double asz = az[i] - geom->az_offset - bz - g * c;  /* a . e_z at the Az sensor */
        /* r_ax - c = -(hu, hw), r_az - c = (hu, hw) */
        double aqx = asx - (alpha[i] * -hw - w2 * -hu);
        double aqz = asz - (-alpha[i] * hu - w2 * hw);
        AX[i] = aqx * c + aqz * s;
        AZ[i] = -aqx * s + aqz * c;
    }
}

sr_status sr_strapdown_run(const double *ax, const double *az, const double *omega, size_t n,
                           double fs, const sr_imu_geometry *geom, const sr_strapdown_opts *o,
                           const char *const chan_names[3], sr_strapdown *out, sr_error *err)
{
    memset(out, 0, sizeof *out);
    if (n < 2 || !(fs > 0))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "strapdown needs at least 2 samples at a positive rate (n=%zu, fs=%g)",
                            n, fs);
    const double *in[3] = {ax, az, omega};
    static const char *const dflt[3] = {"Ax", "Az", "pitch rate"};
    for (int c = 0; c < 3; c++) {
        size_t bad;
        if (!sr_all_finite(in[c], n, &bad))
            return sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1,
                                "channel %s: sample %zu (t = %.4f s) is not finite",
                                chan_names ? chan_names[c] : dflt[c], bad, (double)bad / fs);
    }
    const double dt = 1.0 / fs;
    double *th = malloc(n * sizeof *th), *w = malloc(n * sizeof *w);
    double *alpha = malloc(n * sizeof *alpha), *tmp = malloc(n * sizeof *tmp);
    double *AX = malloc(n * sizeof *AX), *AZ = malloc(n * sizeof *AZ);
    double *VX = malloc(n * sizeof *VX), *VZ = malloc(n * sizeof *VZ);
    double *X = malloc(n * sizeof *X), *Z = malloc(n * sizeof *Z);
    if (!th || !w || !alpha || !tmp || !AX || !AZ || !VX || !VZ || !X || !Z) {
        free(th), free(w), free(alpha), free(tmp), free(AX), free(AZ);
        free(VX), free(VZ), free(X), free(Z);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory (%zu samples)", n);
    }

    /* 0. rests, biases */
    size_t r0, r1;
    find_rests(ax, az, omega, n, fs, o, &r0, &r1);
    out->rest_start = r0;
    out->rest_end = r1;
    size_t ia = r0, ib = n - r1; /* motion interval [ia, ib) */
    gyro_bias(omega, n, fs, r0, r1, o, out);
    accel_bias(ax, az, n, r0, r1, geom, o, &out->ax_bias, &out->az_bias);
    for (size_t i = 0; i < n; i++)
        w[i] = omega[i] - out->gyro_bias;

    /* 1. inclination (step 3); the closure left over */
    sr_cumtrapz(w, n, dt, o->theta0, th);
    out->theta1_mismatch = isfinite(o->theta1) ? th[n - 1] - o->theta1 : NAN;

    /* 2. angular acceleration: smoothed rate, central differences (used
     * only on the Ax-Az sensor separation, accel_q) */
    size_t win = (size_t)lround(o->alpha_window * fs);
    if (win < 1)
        win = 1;
    sr_moving_average(w, n, win, tmp);
    sr_gradient(tmp, n, dt, alpha);
    accel_q(ax, az, n, th, w, alpha, geom, out->ax_bias, out->az_bias, AX, AZ);

    /* 4. velocity of Q from rest, zero-velocity update, position */
    sr_cumtrapz(AX, n, dt, 0.0, VX);
    sr_cumtrapz(AZ, n, dt, 0.0, VZ);
    if (o->zupt && r1 > 0 && ib > ia + 1) {
        out->zupt_vx = zupt(VX, n, ia, ib);
        out->zupt_vz = zupt(VZ, n, ia, ib);
    }
    sr_cumtrapz(VX, n, dt, 0.0, X);
    sr_cumtrapz(VZ, n, dt, 0.0, Z);
    /* the reference point P = Q - R(theta) c, from (0, 0) at the start;
     * its velocity V_Q - omega (w e_x - u e_z) */
    const double u = 0.5 * (geom->lever_ax[0] + geom->lever_az[0]);
    const double wl = 0.5 * (geom->lever_ax[1] + geom->lever_az[1]);
    const double qx0 = u * cos(th[0]) + wl * sin(th[0]), qz0 = -u * sin(th[0]) + wl * cos(th[0]);
    for (size_t i = 0; i < n; i++) {
        double s = sin(th[i]), c = cos(th[i]);
        X[i] -= u * c + wl * s - qx0;
        Z[i] -= -u * s + wl * c - qz0;
        VX[i] -= w[i] * (wl * c - u * s);
        VZ[i] -= w[i] * (-wl * s - u * c);
    }

    free(alpha), free(tmp), free(AX), free(AZ);
    out->n = n;
    out->fs = fs;
    out->theta = th;
    out->omega = w;
    out->X = X;
    out->Z = Z;
    out->VX = VX;
    out->VZ = VZ;
    return SR_OK;
}
