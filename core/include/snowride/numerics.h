/* numerics.h — shared numerics: integration, resampling, zero-phase
 * Butterworth filtering, statistics, moving average. double throughout,
 * size_t for lengths, inputs const (CONVENTIONS.md item 12). */
#ifndef SNOWRIDE_NUMERICS_H
#define SNOWRIDE_NUMERICS_H

#include <complex.h>
#include <stddef.h>
#include "status.h"

/* ---- integration (trapezoid rule: exact for degree <= 1, O(h^2)) ---- */
/* out[0] = y0, out[i] = y0 + sum of trapezoids up to i (n values). */
void sr_cumtrapz(const double *y, size_t n, double dx, double y0, double *out);
/* Non-uniform abscissae x (n values). */
void sr_cumtrapz_x(const double *x, const double *y, size_t n, double y0, double *out);
double sr_trapz(const double *y, size_t n, double dx);
/* Central-difference derivative (one-sided second-order at the ends). */
void sr_gradient(const double *y, size_t n, double dx, double *out);

/* ---- resampling ---- */
typedef enum { SR_EXTRAP_CLAMP, SR_EXTRAP_NAN, SR_EXTRAP_LINEAR } sr_extrap;
/* Linear interpolation of (x, y) at xq; x strictly increasing (else
 * SR_E_FORMAT with the index). */
sr_status sr_interp_linear(const double *x, const double *y, size_t n, const double *xq,
                           size_t nq, sr_extrap ex, double *out, sr_error *err);
/* Same at nq points x0 + k*dx. */
sr_status sr_resample_uniform(const double *x, const double *y, size_t n, double x0, double dx,
                              size_t nq, sr_extrap ex, double *out, sr_error *err);
/* Interpolate one value (x increasing; binary search). */
double sr_interp1(const double *x, const double *y, size_t n, double xq);
/* Index i with x[i] <= xq < x[i+1] (x increasing, n >= 2), clamped to
 * [0, n-2]: the segment a linear interpolation uses (bisection). */
size_t sr_bracket(const double *x, size_t n, double xq);

/* ---- Butterworth, second-order sections ---- */
typedef enum { SR_LOWPASS, SR_HIGHPASS } sr_filter_kind;
typedef struct sr_sos {
    size_t nsec;     /* sections */
    double *c;       /* 6*nsec: b0 b1 b2 a0 a1 a2 per section (a0 = 1) */
} sr_sos;
/* Digital Butterworth of the given order (1..16) by the bilinear transform
 * with prewarping, so the -3 dB point is exactly fc. 0 < fc < fs/2. */
sr_status sr_butter(int order, double fc, double fs, sr_filter_kind kind, sr_sos *out,
                    sr_error *err);
void sr_sos_free(sr_sos *s);
/* Causal filtering from rest. */
void sr_sos_filter(const sr_sos *s, const double *x, size_t n, double *y);
/* Zero-phase forward-backward filtering (the magnitude response squared).
 * Edges: odd extension of 3*(2*nsec+1) samples (capped at n-1) and initial
 * conditions of each pass set to the steady state of its first input value,
 * as scipy.signal.sosfiltfilt does. n must exceed 1; x and y may alias. */
sr_status sr_sos_filtfilt(const sr_sos *s, const double *x, size_t n, double *y, sr_error *err);
/* Frequency response of the (one-pass) filter at f. */
double complex sr_sos_response(const sr_sos *s, double f, double fs);
/* Sections for forward-backward use whose two-pass (zero-phase) response is
 * -3 dB at fc: the one-pass design cut-off is moved so that the squared
 * magnitude crosses 1/sqrt(2) at fc. Use with sr_sos_filtfilt. */
sr_status sr_butter_zerophase(int order, double fc, double fs, sr_filter_kind kind, sr_sos *out,
                              sr_error *err);
/* Convenience: zero-phase Butterworth in one call (sr_butter_zerophase +
 * sr_sos_filtfilt): -3 dB at fc, zero phase, constants preserved by the
 * low-pass. */
sr_status sr_butter_filtfilt(int order, double fc, double fs, sr_filter_kind kind,
                             const double *x, size_t n, double *y, sr_error *err);
/* scipy's convention: the one-pass design at fc forward and backward (the
 * pair -6 dB at fc), = scipy.signal.sosfiltfilt(butter(order, fc, fs=fs,
 * output='sos'), x) = filtfilt(butter(order, fc, fs=fs), x) to round-off. */
sr_status sr_butter_filtfilt_scipy(int order, double fc, double fs, sr_filter_kind kind,
                                   const double *x, size_t n, double *y, sr_error *err);

/* ---- statistics ---- */
double sr_mean(const double *x, size_t n);
/* Standard deviation with ddof (0: population, 1: sample). */
double sr_std(const double *x, size_t n, int ddof);
double sr_rms(const double *x, size_t n);
double sr_min(const double *x, size_t n);
double sr_max(const double *x, size_t n);
/* Percentile p in [0, 100] by linear interpolation between order statistics
 * (Hyndman & Fan type 7, numpy's default): h = (n-1)p/100, x[floor h] +
 * (h - floor h)(x[floor h + 1] - x[floor h]) of the sorted data, found by
 * selection in O(n) expected time (no sort). work: n doubles of scratch or
 * NULL (then allocated); work may be x itself, which is then reordered.
 * x must hold no NaN. NaN for n == 0. */
double sr_percentile(const double *x, size_t n, double p, double *work);
/* Same on |x| (the seed's peak@99 %: 99th percentile of |x|, Table 4.3). */
double sr_abs_percentile(const double *x, size_t n, double p, double *work);
/* Centred moving average over w samples (w odd; even w is made w+1); the
 * window shrinks symmetrically at the ends. */
void sr_moving_average(const double *x, size_t n, size_t w, double *out);
/* true when every value is finite; *bad receives the first bad index. */
int sr_all_finite(const double *x, size_t n, size_t *bad);

#endif
