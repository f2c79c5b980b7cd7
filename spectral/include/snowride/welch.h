/* welch.h — Welch's averaged-periodogram PSD (Welch 1967) and cross spectra,
 * with FFTW r2c plans made once and reused across segments.
 *
 * Conventions match scipy.signal.welch / csd (REFERENCE.md): segments of
 * nperseg samples starting every nperseg - noverlap samples (the incomplete
 * tail is dropped), per-segment detrend, window, real FFT of length nperseg;
 * density scaling 1/(fs*sum w^2); one-sided: every bin doubled except DC and,
 * for even nperseg, Nyquist. Mean or median averaging (median divided by the
 * bias of the median of chi^2_2 variables, as scipy does). Units: unit^2/Hz
 * for a time signal (fs in Hz), m^2/(cycle/m) for a profile (fs = 1/dx in
 * samples per metre). The seed's settings (§2.5.1): 75 % overlap, Hann
 * window, blocks of 256 or 2048 samples by data length, a high-pass before
 * segmenting. */
#ifndef SNOWRIDE_WELCH_H
#define SNOWRIDE_WELCH_H

#include <complex.h>
#include <stddef.h>
#include "snowride/status.h"

typedef enum {
    SR_WINDOW_HANN = 0,     /* periodic ("DFT-even"), scipy 'hann' */
    SR_WINDOW_HAMMING,      /* periodic, 0.54 - 0.46 cos */
    SR_WINDOW_RECT,         /* boxcar */
    SR_WINDOW_BLACKMAN,     /* periodic, 0.42 - 0.5 cos + 0.08 cos 2 */
    SR_WINDOW_COUNT
} sr_window_kind;
typedef enum { SR_DETREND_NONE = 0, SR_DETREND_CONSTANT, SR_DETREND_LINEAR, SR_DETREND_COUNT } sr_detrend;
typedef enum { SR_AVERAGE_MEAN = 0, SR_AVERAGE_MEDIAN, SR_AVERAGE_COUNT } sr_average;

/* Names <-> enums ("hann", "hamming", "rect"|"boxcar", "blackman";
 * "none", "constant", "linear"; "mean", "median"). An unknown name is an
 * SR_E_INVALID naming it and the accepted ones. */
sr_status sr_window_parse(const char *name, sr_window_kind *out, sr_error *err);
sr_status sr_detrend_parse(const char *name, sr_detrend *out, sr_error *err);
sr_status sr_average_parse(const char *name, sr_average *out, sr_error *err);
const char *sr_window_name(sr_window_kind w);
const char *sr_detrend_name(sr_detrend d);
const char *sr_average_name(sr_average a);
/* w[0..n-1]; symmetric = 0 gives the periodic (spectral-analysis) form,
 * symmetric = 1 the symmetric form (Matlab's hamming(n), used by the
 * impulse FRF of §4.3.3). */
void sr_window_fill(sr_window_kind kind, int symmetric, size_t n, double *w);

/* Which filter --highpass F means (issue 16). SR_HP_PAIR_3DB (default, as
 * before): the forward-backward pair is -3 dB at F (core sr_butter_filtfilt
 * moves the one-pass design). SR_HP_SCIPY: the one-pass design at F, as
 * scipy.signal.filtfilt(butter(order, F)) — the pair is -6 dB at F. */
typedef enum { SR_HP_PAIR_3DB = 0, SR_HP_SCIPY = 1 } sr_highpass_convention;
const char *sr_highpass_convention_text(sr_highpass_convention c);
sr_status sr_highpass_convention_parse(const char *name, sr_highpass_convention *c, sr_error *err);

typedef struct sr_welch_opts {
    size_t nperseg;       /* 0: sr_welch_default_nperseg(n) */
    double overlap;       /* fraction of nperseg in [0, 1); default 0.75 */
    sr_window_kind window;/* default Hann */
    sr_detrend detrend;   /* default constant (scipy's default) */
    sr_average average;   /* default mean */
    double highpass;      /* > 0: zero-phase Butterworth high-pass cut-off (Hz or
                             cycle/m, same unit as fs) applied to the whole record
                             before segmenting (seed §2.5.1); 0: none (default) */
    int highpass_order;   /* order of that Butterworth (default 2; applied forward
                             and backward, so the magnitude is squared) */
    sr_highpass_convention hp_convention; /* default SR_HP_PAIR_3DB */
} sr_welch_opts;

void sr_welch_opts_default(sr_welch_opts *o);
/* The seed's rule (§2.5.1: "256 or 2048 samples blocks, depending on the
 * original length of the data"), made explicit: 2048 when n >= 4096 (at least
 * five 75 %-overlapped blocks), else 256. */
size_t sr_welch_default_nperseg(size_t n);
/* Segment length for a roughness profile at fs samples per metre (issue 16):
 * the fit of eq. 2.1 needs SR_ROUGHNESS_LOW_BINS bins below omega1 =
 * 0.25 cycle/m, so a segment must span LOW_BINS/omega1 = 96 m; the smallest
 * power of two that long (2048 at the seed's 0.05 m, the seed's own choice
 * for long records), or the whole record (one Hann segment) when shorter.
 * Short segments of the seed's 256 samples (12.8 m) leave 3 bins below
 * omega1 and bias c0 by +150 %. */
#define SR_ROUGHNESS_LOW_BINS 24
size_t sr_welch_roughness_nperseg(size_t n, double fs);
/* noverlap = floor(overlap*nperseg), as scipy takes an integer noverlap. */
size_t sr_welch_noverlap(size_t nperseg, double overlap);

/* A one-sided spectrum on the grid f_k = k*fs/nperseg, k = 0..nfreq-1. */
typedef struct sr_psd {
    size_t nfreq;     /* nperseg/2 + 1 */
    double *freq;     /* Hz or cycle/m */
    double *psd;      /* unit^2/Hz or m^2/(cycle/m) */
    double fs;        /* sampling rate of the input (Hz or samples/m) */
    double df;        /* fs/nperseg */
    size_t nperseg, noverlap, nseg;
    sr_window_kind window;
    sr_detrend detrend;
    sr_average average;
    double highpass;
    int highpass_order;
    sr_highpass_convention hp_convention;
} sr_psd;
void sr_psd_free(sr_psd *p);   /* frees arrays, leaves a zeroed struct; NULL-safe */

/* Cross spectra of x (input) and y (output) on the same grid: gxx, gyy real,
 * gxy = conj(X)*Y (scipy.signal.csd's convention), same scaling. */
typedef struct sr_csd {
    size_t nfreq;
    double *freq;
    double *gxx, *gyy;
    double complex *gxy;
    double fs, df;
    size_t nperseg, noverlap, nseg;
} sr_csd;
void sr_csd_free(sr_csd *c);

/* The reusable engine: window, FFTW plan and buffers for one nperseg. */
typedef struct sr_welch sr_welch;
sr_status sr_welch_new(size_t nperseg, sr_window_kind window, sr_welch **out, sr_error *err);
void sr_welch_free(sr_welch *w);
size_t sr_welch_nperseg(const sr_welch *w);

/* Validate x (n samples, all finite, not constant, n >= nperseg), then
 * estimate. o->nperseg must equal the engine's (or be 0) and o->window its
 * window. name ("" or NULL allowed) is used in error messages (the file or
 * channel). */
sr_status sr_welch_run(sr_welch *w, const double *x, size_t n, double fs,
                       const sr_welch_opts *o, const char *name, sr_psd *out, sr_error *err);
sr_status sr_welch_run_csd(sr_welch *w, const double *x, const double *y, size_t n, double fs,
                           const sr_welch_opts *o, const char *name, sr_csd *out, sr_error *err);

/* One-shot forms (make an engine, run, free it). */
sr_status sr_welch_psd(const double *x, size_t n, double fs, const sr_welch_opts *o,
                       const char *name, sr_psd *out, sr_error *err);
sr_status sr_welch_csd(const double *x, const double *y, size_t n, double fs,
                       const sr_welch_opts *o, const char *name, sr_csd *out, sr_error *err);

/* Checks shared by every spectral entry point: n >= need, every value
 * finite, not all equal (zero variance). */
sr_status sr_spectral_check_signal(const double *x, size_t n, size_t need, const char *name,
                                   sr_error *err);

#endif
