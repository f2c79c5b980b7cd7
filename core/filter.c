/* filter.c — digital Butterworth filters as second-order sections and
 * zero-phase forward-backward filtering (the seed's high-pass treatment of
 * accelerations, §2.5.3, and its 25 Hz low-pass of profiles, §4.3.1).
 *
 * Design: analog prototype poles p_k = exp(i*pi*(2k+n+1)/(2n)), frequency
 * prewarped Wa = 2 fs tan(pi fc / fs) so the bilinear transform puts the
 * -3 dB point exactly at fc; each conjugate pair (or the real pole of an odd
 * order) becomes one section, normalised to unit gain in the pass band.
 * Edges of filtfilt follow scipy.signal.sosfiltfilt: odd extension and
 * steady-state initial conditions, so a constant passes unchanged. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/numerics.h"

#define PI 3.14159265358979323846

sr_status sr_butter(int order, double fc, double fs, sr_filter_kind kind, sr_sos *out, sr_error *err)
{
    out->nsec = 0;
    out->c = NULL;
    if (order < 1 || order > 16)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "Butterworth order %d outside 1..16", order);
    if (!(fs > 0) || !(fc > 0) || !(fc < fs / 2))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "cut-off %g Hz must lie strictly between 0 and half the rate (%g Hz)", fc, fs / 2);
    size_t nsec = (size_t)(order + 1) / 2;
    double *c = calloc(6 * nsec, sizeof *c);
    if (!c)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
    double k2 = 2.0 * fs;
    double wa = k2 * tan(PI * fc / fs);
    size_t sec = 0;
    /* Poles in the upper half plane, k = 0 .. order/2 - 1, pair with conjugates. */
    for (int k = 0; k < order / 2; k++) {
        double complex p = cexp(I * PI * (2.0 * k + order + 1) / (2.0 * order));
        double complex s = kind == SR_LOWPASS ? wa * p : wa / p;
        double complex z = (k2 + s) / (k2 - s);
        double *q = &c[6 * sec++];
        q[3] = 1.0;
        q[4] = -2.0 * creal(z);
        q[5] = creal(z) * creal(z) + cimag(z) * cimag(z);
        if (kind == SR_LOWPASS) {
            double g = (q[3] + q[4] + q[5]) / 4.0;
            q[0] = g, q[1] = 2 * g, q[2] = g;
        } else {
            double g = (q[3] - q[4] + q[5]) / 4.0;
            q[0] = g, q[1] = -2 * g, q[2] = g;
        }
    }
    if (order % 2) {
        /* The real pole at -1 of the prototype. */
        double s = -wa; /* wa*(-1) for the low-pass, wa/(-1) for the high-pass */
        double z = (k2 + s) / (k2 - s);
        double *q = &c[6 * sec++];
        q[3] = 1.0;
        q[4] = -z;
        q[5] = 0.0;
        if (kind == SR_LOWPASS) {
            double g = (1.0 - z) / 2.0;
            q[0] = g, q[1] = g, q[2] = 0;
        } else {
            double g = (1.0 + z) / 2.0;
            q[0] = g, q[1] = -g, q[2] = 0;
        }
    }
    out->nsec = nsec;
    out->c = c;
    return SR_OK;
}

void sr_sos_free(sr_sos *s)
{
    free(s->c);
    s->c = NULL;
    s->nsec = 0;
}

/* Transposed direct form II through all sections; z holds 2 states per
 * section and is updated in place. */
static void run_sos(const sr_sos *s, const double *x, size_t n, double *y, double *z)
{
    for (size_t i = 0; i < n; i++) {
        double v = x[i];
        for (size_t k = 0; k < s->nsec; k++) {
            const double *q = &s->c[6 * k];
            double *zk = &z[2 * k];
            double out = q[0] * v + zk[0];
            zk[0] = q[1] * v - q[4] * out + zk[1];
            zk[1] = q[2] * v - q[5] * out;
            v = out;
        }
        y[i] = v;
    }
}

void sr_sos_filter(const sr_sos *s, const double *x, size_t n, double *y)
{
    double *z = calloc(2 * s->nsec + 1, sizeof *z);
    if (!z)
        return;
    run_sos(s, x, n, y, z);
    free(z);
}

/* Steady-state states of each section for a unit step into the cascade. */
static void steady_state(const sr_sos *s, double *zi)
{
    double gain_in = 1.0;
    for (size_t k = 0; k < s->nsec; k++) {
        const double *q = &s->c[6 * k];
        double g = (q[0] + q[1] + q[2]) / (q[3] + q[4] + q[5]);
        double z2 = q[2] - q[5] * g;
        double z1 = q[1] - q[4] * g + z2;
        zi[2 * k] = z1 * gain_in;
        zi[2 * k + 1] = z2 * gain_in;
        gain_in *= g;
    }
}

sr_status sr_sos_filtfilt(const sr_sos *s, const double *x, size_t n, double *y, sr_error *err)
{
    if (n < 2)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "filtfilt needs at least 2 samples, got %zu", n);
    size_t ntaps = 2 * s->nsec + 1, zb = 0, za = 0;
    for (size_t k = 0; k < s->nsec; k++) {
        zb += s->c[6 * k + 2] == 0.0;
        za += s->c[6 * k + 5] == 0.0;
    }
    ntaps -= zb < za ? zb : za;
    size_t pad = 3 * ntaps;
    if (pad > n - 1)
        pad = n - 1;
    size_t m = n + 2 * pad;
    double *e = malloc(m * sizeof *e), *zi = malloc(2 * s->nsec * sizeof *zi),
           *z = malloc(2 * s->nsec * sizeof *z);
    if (!e || !zi || !z) {
        free(e);
        free(zi);
        free(z);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
    }
    /* Odd extension about both end points. */
    for (size_t i = 0; i < pad; i++)
        e[i] = 2.0 * x[0] - x[pad - i];
    memcpy(e + pad, x, n * sizeof *x);
    for (size_t i = 0; i < pad; i++)
        e[pad + n + i] = 2.0 * x[n - 1] - x[n - 2 - i];
    steady_state(s, zi);
    for (size_t k = 0; k < 2 * s->nsec; k++)
        z[k] = zi[k] * e[0];
    run_sos(s, e, m, e, z);
    /* Backward pass on the reversed signal. */
    for (size_t i = 0; i < m / 2; i++) {
        double t = e[i];
        e[i] = e[m - 1 - i];
        e[m - 1 - i] = t;
    }
    for (size_t k = 0; k < 2 * s->nsec; k++)
        z[k] = zi[k] * e[0];
    run_sos(s, e, m, e, z);
    for (size_t i = 0; i < n; i++)
        y[i] = e[m - 1 - pad - i];
    free(e);
    free(zi);
    free(z);
    return SR_OK;
}

double complex sr_sos_response(const sr_sos *s, double f, double fs)
{
    double complex zinv = cexp(-I * 2.0 * PI * f / fs), h = 1.0;
    for (size_t k = 0; k < s->nsec; k++) {
        const double *q = &s->c[6 * k];
        h *= (q[0] + q[1] * zinv + q[2] * zinv * zinv) / (q[3] + q[4] * zinv + q[5] * zinv * zinv);
    }
    return h;
}

sr_status sr_butter_zerophase(int order, double fc, double fs, sr_filter_kind kind, sr_sos *out, sr_error *err)
{
    out->nsec = 0;
    out->c = NULL;
    if (order < 1 || order > 16 || !(fs > 0) || !(fc > 0) || !(fc < fs / 2))
        return sr_butter(order, fc, fs, kind, out, err); /* same checks, same messages */
    /* Two passes square the magnitude: |H|^2 = 1/(1+(W/Wd)^2n) per pass in the
     * prewarped domain, so the pair is at -3 dB where (W/Wd)^2n = sqrt(2)-1. */
    double r = pow(sqrt(2.0) - 1.0, 1.0 / (2.0 * order));
    double wa = 2.0 * fs * tan(PI * fc / fs);
    double wd = kind == SR_LOWPASS ? wa / r : wa * r;
    double fd = fs / PI * atan(wd / (2.0 * fs));
    return sr_butter(order, fd, fs, kind, out, err);
}

sr_status sr_butter_filtfilt(int order, double fc, double fs, sr_filter_kind kind, const double *x, size_t n,
                             double *y, sr_error *err)
{
    sr_sos s;
    sr_status st = sr_butter_zerophase(order, fc, fs, kind, &s, err);
    if (st != SR_OK)
        return st;
    st = sr_sos_filtfilt(&s, x, n, y, err);
    sr_sos_free(&s);
    return st;
}

/* scipy's convention (issue 16): the one-pass Butterworth designed at fc, run
 * forward and backward, so the pair is -6 dB at fc; equals
 * scipy.signal.sosfiltfilt(butter(order, fc, output='sos', fs=fs), x), and
 * filtfilt(*butter(order, fc, fs=fs), x) up to round-off (same padding for
 * order 2). Added beside sr_butter_filtfilt, whose pair is -3 dB at fc. */
sr_status sr_butter_filtfilt_scipy(int order, double fc, double fs, sr_filter_kind kind,
                                   const double *x, size_t n, double *y, sr_error *err)
{
    sr_sos s;
    sr_status st = sr_butter(order, fc, fs, kind, &s, err);
    if (st != SR_OK)
        return st;
    st = sr_sos_filtfilt(&s, x, n, y, err);
    sr_sos_free(&s);
    return st;
}
