/* welch.c — Welch PSD and cross spectra (Welch 1967; seed §2.5.1 settings).
 *
 * The engine holds the window and one FFTW r2c plan per nperseg, made once
 * with FFTW_ESTIMATE (deterministic, CONVENTIONS.md item 5) and executed on
 * every segment with fftw_execute_dft_r2c on the engine's own aligned
 * buffers. Order per segment, as scipy.signal: detrend, window, FFT.
 *
 * Speed (issue 16: within 1.3x of FFTW alone for the same transforms). The
 * mean PSD runs SR_WELCH_BATCH segments through FFTW, then adds their
 * |X|^2 to the accumulator in one pass (one read and write of it per batch,
 * not per segment); the accumulator keeps re^2 and im^2 apart, so that pass
 * is a plain element-wise loop, and the density scale and one-sided factor
 * are applied once at the end instead of per bin per segment. The constant
 * detrend costs no pass of its own: FFT((x - m)w) = FFT(xw) - m FFT(w), the
 * segment sum m*n taken in the window's pass (welch_kernels.c). */
#include <fftw3.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/numerics.h"
#include "snowride/welch.h"
#include "snowride/powerlaw.h"
#include "welch_kernels.h"

struct sr_welch {
    size_t n;            /* nperseg */
    size_t nfreq;
    sr_window_kind kind;
    double *win;
    double sumsq;        /* sum of w^2 */
    double *in[SR_WELCH_BATCH];        /* fftw_malloc'ed, n each (same alignment) */
    fftw_complex *out[SR_WELCH_BATCH]; /* nfreq each */
    double *sq;          /* 2*nfreq: sums of re^2, im^2 per bin (mean PSD) */
    fftw_complex *wft;   /* FFT of the window: the constant detrend as X - mean*W */
    double *side;        /* one-sided factor of each bin */
    size_t nw;           /* bins 0..nw-1 hold the window's spectrum (beyond: < 1e-12 W0) */
    fftw_plan plan;
};

void sr_welch_opts_default(sr_welch_opts *o)
{
    memset(o, 0, sizeof *o);
    o->overlap = 0.75;
    o->window = SR_WINDOW_HANN;
    o->detrend = SR_DETREND_CONSTANT;
    o->average = SR_AVERAGE_MEAN;
    o->highpass = 0.0;
    o->highpass_order = 2;
}

size_t sr_welch_default_nperseg(size_t n)
{
    return n >= 4096 ? 2048 : 256;
}

const char *sr_highpass_convention_text(sr_highpass_convention c)
{
    return c == SR_HP_SCIPY ? "scipy: filtfilt(butter(order, F)), the pair -6 dB at F"
                            : "pair: the forward-backward pair -3 dB at F";
}

sr_status sr_highpass_convention_parse(const char *name, sr_highpass_convention *c, sr_error *err)
{
    if (!strcmp(name, "pair"))
        *c = SR_HP_PAIR_3DB;
    else if (!strcmp(name, "scipy"))
        *c = SR_HP_SCIPY;
    else
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "unknown high-pass convention '%s' (expected pair, scipy)", name);
    return SR_OK;
}

size_t sr_welch_roughness_nperseg(size_t n, double fs)
{
    double need = ceil((double)SR_ROUGHNESS_LOW_BINS / SR_POWERLAW_OMEGA1 * fs);
    size_t nn = 2;
    while ((double)nn < need && nn < ((size_t)1 << 40))
        nn *= 2;
    return n < nn ? n : nn;
}

size_t sr_welch_noverlap(size_t nperseg, double overlap)
{
    return (size_t)floor(overlap * (double)nperseg);
}

void sr_psd_free(sr_psd *p)
{
    if (!p)
        return;
    free(p->freq);
    free(p->psd);
    memset(p, 0, sizeof *p);
}

void sr_csd_free(sr_csd *c)
{
    if (!c)
        return;
    free(c->freq);
    free(c->gxx);
    free(c->gyy);
    free(c->gxy);
    memset(c, 0, sizeof *c);
}

static double side_factor(size_t k, size_t n);

sr_status sr_welch_new(size_t nperseg, sr_window_kind window, sr_welch **out, sr_error *err)
{
    *out = NULL;
    if (nperseg < 2)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "segment length %zu too short (need at least 2 samples)", nperseg);
    if ((unsigned)window >= SR_WINDOW_COUNT)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "unknown window id %d", (int)window);
    sr_welch *w = calloc(1, sizeof *w);
    if (!w)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "Welch engine");
    w->n = nperseg;
    w->nfreq = nperseg / 2 + 1;
    w->kind = window;
    w->win = malloc(nperseg * sizeof *w->win);
    w->sq = fftw_malloc(2 * w->nfreq * sizeof *w->sq);
    bool ok = w->win && w->sq;
    for (size_t b = 0; b < SR_WELCH_BATCH; b++) {
        w->in[b] = fftw_malloc(nperseg * sizeof *w->in[b]);
        w->out[b] = fftw_malloc(w->nfreq * sizeof *w->out[b]);
        ok = ok && w->in[b] && w->out[b];
    }
    if (!ok) {
        sr_welch_free(w);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "Welch buffers for nperseg %zu", nperseg);
    }
    sr_window_fill(window, 0, nperseg, w->win);
    w->sumsq = 0.0;
    for (size_t i = 0; i < nperseg; i++)
        w->sumsq += w->win[i] * w->win[i];
    w->plan = fftw_plan_dft_r2c_1d((int)nperseg, w->in[0], w->out[0], FFTW_ESTIMATE);
    w->wft = fftw_malloc(w->nfreq * sizeof *w->wft);
    w->side = malloc(w->nfreq * sizeof *w->side);
    if (!w->plan || !w->wft || !w->side) {
        sr_welch_free(w);
        return sr_error_set(err, SR_E_INTERNAL, NULL, -1, -1, "FFTW plan for %zu points", nperseg);
    }
    memcpy(w->in[0], w->win, nperseg * sizeof *w->in[0]);
    fftw_execute_dft_r2c(w->plan, w->in[0], w->wft);
    for (size_t k = 0; k < w->nfreq; k++) {
        w->side[k] = side_factor(k, nperseg);
        if (hypot(w->wft[k][0], w->wft[k][1]) > 1e-12 * fabs(w->wft[0][0]))
            w->nw = k + 1;
    }
    *out = w;
    return SR_OK;
}

void sr_welch_free(sr_welch *w)
{
    if (!w)
        return;
    if (w->plan)
        fftw_destroy_plan(w->plan);
    for (size_t b = 0; b < SR_WELCH_BATCH; b++) {
        fftw_free(w->in[b]);
        fftw_free(w->out[b]);
    }
    fftw_free(w->sq);
    fftw_free(w->wft);
    free(w->side);
    free(w->win);
    free(w);
}

size_t sr_welch_nperseg(const sr_welch *w)
{
    return w->n;
}

/* The checks of sr_spectral_check_signal; the finiteness pass only when
 * `finite` (sr_welch_run defers it: a non-finite sample makes its mean PSD
 * non-finite, and only then is the sample looked for). */
static sr_status check_signal(const double *x, size_t n, size_t need, const char *name, bool finite,
                              sr_error *err)
{
    const char *nm = name ? name : "";
    if (n < need)
        return sr_error_set(err, SR_E_RANGE, nm, -1, -1,
                            "too few samples: %zu, need at least %zu for one segment", n, need);
    size_t bad = 0;
    if (finite && !sr_all_finite(x, n, &bad))
        return sr_error_set(err, SR_E_NUMERIC, nm, -1, -1,
                            "sample %zu is %s (every value must be finite)", bad,
                            isnan(x[bad]) ? "NaN" : "infinite");
    size_t i = 1;
    while (i < n && x[i] == x[0])
        i++;
    if (i == n)
        return sr_error_set(err, SR_E_RANGE, nm, -1, -1,
                            "zero variance: all %zu samples equal %g (no spectrum to estimate)", n,
                            x[0]);
    return SR_OK;
}

sr_status sr_spectral_check_signal(const double *x, size_t n, size_t need, const char *name,
                                   sr_error *err)
{
    return check_signal(x, n, need, name, true, err);
}

/* Detrend seg in place (scipy.signal.detrend 'constant' / 'linear': the
 * least-squares residual; centred abscissa for accuracy). */
static void detrend(double *seg, size_t n, sr_detrend d)
{
    if (d == SR_DETREND_NONE)
        return;
    double mean = 0.0;
    for (size_t i = 0; i < n; i++)
        mean += seg[i];
    mean /= (double)n;
    if (d == SR_DETREND_CONSTANT) {
        for (size_t i = 0; i < n; i++)
            seg[i] -= mean;
        return;
    }
    double c = 0.5 * (double)(n - 1), stt = 0.0, sty = 0.0;
    for (size_t i = 0; i < n; i++) {
        double t = (double)i - c;
        stt += t * t;
        sty += t * (seg[i] - mean);
    }
    double slope = stt > 0.0 ? sty / stt : 0.0;
    for (size_t i = 0; i < n; i++)
        seg[i] -= mean + slope * ((double)i - c);
}

/* Load segment starting at x, detrend, window into buf. */
static void prepare(const sr_welch *w, const double *x, sr_detrend d, double *buf)
{
    memcpy(buf, x, w->n * sizeof *buf);
    detrend(buf, w->n, d);
    for (size_t i = 0; i < w->n; i++)
        buf[i] *= w->win[i];
}

/* Segment at x into buf, ready for the FFT; returns the mean that the
 * constant detrend subtracts in the frequency domain (0 otherwise). */
static double load_segment(const sr_welch *w, const double *x, sr_detrend d, double *buf)
{
    if (d == SR_DETREND_LINEAR) {
        prepare(w, x, d, buf);
        return 0.0;
    }
    double sum = sr_welch_window_sum(x, w->win, buf, w->n);
    return d == SR_DETREND_CONSTANT ? sum / (double)w->n : 0.0;
}

/* One-sided density factor of bin k: 2 except DC and (even n) Nyquist. */
static double side_factor(size_t k, size_t n)
{
    if (k == 0)
        return 1.0;
    if (n % 2 == 0 && k == n / 2)
        return 1.0;
    return 2.0;
}

/* Bias of the median of chi^2_2 variates relative to their mean (scipy's
 * _median_bias): 1 + sum_{k=1}^{(m-1)/2} (1/(2k+1) - 1/(2k)). */
static double median_bias(size_t m)
{
    double b = 1.0;
    for (size_t k = 1; k <= (m - 1) / 2; k++)
        b += 1.0 / (double)(2 * k + 1) - 1.0 / (double)(2 * k);
    return b;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* numpy.median of v[0..m-1] (sorted in place). */
static double median_of(double *v, size_t m)
{
    qsort(v, m, sizeof *v, cmp_double);
    return m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
}

/* Common validation and preparation (optional high-pass copy). */
static sr_status setup(const sr_welch *w, const double *x, size_t n, double fs,
                       const sr_welch_opts *o, const char *name, bool defer_ok, size_t *noverlap,
                       size_t *nseg, double **filtered, sr_error *err)
{
    const char *nm = name ? name : "";
    *filtered = NULL;
    if (!(fs > 0.0) || !isfinite(fs))
        return sr_error_set(err, SR_E_RANGE, nm, -1, -1, "sampling rate %g must be > 0", fs);
    if (o->nperseg && o->nperseg != w->n)
        return sr_error_set(err, SR_E_INTERNAL, nm, -1, -1,
                            "options ask nperseg %zu of an engine made for %zu", o->nperseg, w->n);
    if (o->window != w->kind)
        return sr_error_set(err, SR_E_INTERNAL, nm, -1, -1,
                            "options ask window %s of an engine made for %s",
                            sr_window_name(o->window), sr_window_name(w->kind));
    if (!(o->overlap >= 0.0) || !(o->overlap < 1.0))
        return sr_error_set(err, SR_E_RANGE, nm, -1, -1,
                            "overlap %g %% out of range (0 <= overlap < 100 %%)", 100.0 * o->overlap);
    if ((unsigned)o->detrend >= SR_DETREND_COUNT || (unsigned)o->average >= SR_AVERAGE_COUNT)
        return sr_error_set(err, SR_E_INVALID, nm, -1, -1, "unknown detrend or averaging id");
    /* Deferred finiteness: only for the mean of an unfiltered record (a
     * median could hide a NaN bin; sr_welch_run checks the result). */
    bool defer = o->average == SR_AVERAGE_MEAN && !(o->highpass > 0.0) && defer_ok;
    sr_status s = check_signal(x, n, w->n, name, !defer, err);
    if (s != SR_OK)
        return s;
    *noverlap = sr_welch_noverlap(w->n, o->overlap);
    size_t step = w->n - *noverlap;
    *nseg = (n - *noverlap) / step;
    if (o->highpass > 0.0) {
        if (!(o->highpass < 0.5 * fs))
            return sr_error_set(err, SR_E_RANGE, nm, -1, -1,
                                "high-pass cut-off %g must be below half the sampling rate %g",
                                o->highpass, 0.5 * fs);
        double *y = malloc(n * sizeof *y);
        if (!y)
            return sr_error_set(err, SR_E_NOMEM, nm, -1, -1, "high-pass copy of %zu samples", n);
        s = o->hp_convention == SR_HP_SCIPY
                ? sr_butter_filtfilt_scipy(o->highpass_order, o->highpass, fs, SR_HIGHPASS, x, n, y, err)
                : sr_butter_filtfilt(o->highpass_order, o->highpass, fs, SR_HIGHPASS, x, n, y, err);
        if (s != SR_OK) {
            free(y);
            return s;
        }
        *filtered = y;
    }
    return SR_OK;
}

static double *freq_grid(size_t nfreq, double fs, size_t n)
{
    double *f = malloc(nfreq * sizeof *f);
    if (f)
        for (size_t k = 0; k < nfreq; k++)
            f[k] = (double)k * fs / (double)n;
    return f;
}

/* Sums over the segments of re^2 and im^2 of each bin, into w->sq. The
 * segments go through FFTW SR_WELCH_BATCH at a time and the batch's
 * squares are added in one pass; the mean's spectrum m*W (constant
 * detrend) lives in the first nw bins only, corrected one segment at a
 * time. */
static void accumulate_squares(sr_welch *w, const double *data, size_t nseg, size_t step,
                               sr_detrend d)
{
    size_t nf = w->nfreq, kw = w->nw < nf ? w->nw : nf;
    double *sq = w->sq;
    const fftw_complex *W = w->wft;
    memset(sq, 0, 2 * nf * sizeof *sq);
    for (size_t j = 0; j < nseg; j += SR_WELCH_BATCH) {
        size_t nb = nseg - j < SR_WELCH_BATCH ? nseg - j : SR_WELCH_BATCH;
        const double *spec[SR_WELCH_BATCH];
        for (size_t b = 0; b < nb; b++) {
            double mean = load_segment(w, data + (j + b) * step, d, w->in[b]);
            fftw_execute_dft_r2c(w->plan, w->in[b], w->out[b]);
            const fftw_complex *X = w->out[b];
            for (size_t k = 0; k < kw; k++) {
                double re = X[k][0] - mean * W[k][0], im = X[k][1] - mean * W[k][1];
                sq[2 * k] += re * re;
                sq[2 * k + 1] += im * im;
            }
            spec[b] = (const double *)w->out[b];
        }
        sr_welch_square_add(sq, spec, nb, 2 * kw, 2 * nf);
    }
}

/* Each segment's periodogram, scaled, into all[k*nseg + j] (median). */
static void collect_median(sr_welch *w, const double *data, size_t nseg, size_t step,
                           sr_detrend d, double scale, double *all)
{
    const fftw_complex *X = w->out[0], *W = w->wft;
    for (size_t j = 0; j < nseg; j++) {
        double mean = load_segment(w, data + j * step, d, w->in[0]);
        fftw_execute_dft_r2c(w->plan, w->in[0], w->out[0]);
        for (size_t k = 0; k < w->nfreq; k++) {
            double re = X[k][0] - mean * W[k][0], im = X[k][1] - mean * W[k][1];
            all[k * nseg + j] = (re * re + im * im) * scale * w->side[k];
        }
    }
}

sr_status sr_welch_run(sr_welch *w, const double *x, size_t n, double fs,
                       const sr_welch_opts *o, const char *name, sr_psd *out, sr_error *err)
{
    memset(out, 0, sizeof *out);
    size_t noverlap = 0, nseg = 0;
    double *filtered = NULL;
    sr_status s = setup(w, x, n, fs, o, name, true, &noverlap, &nseg, &filtered, err);
    if (s != SR_OK)
        return s;
    const double *data = filtered ? filtered : x;
    size_t nf = w->nfreq, step = w->n - noverlap;
    bool median = o->average == SR_AVERAGE_MEDIAN;
    double *acc = malloc(nf * sizeof *acc);
    double *all = median ? malloc(nf * nseg * sizeof *all) : NULL; /* [k][seg] */
    double *f = freq_grid(nf, fs, w->n);
    if (!acc || !f || (median && !all)) {
        free(acc); free(all); free(f); free(filtered);
        return sr_error_set(err, SR_E_NOMEM, name ? name : "", -1, -1, "Welch accumulators");
    }
    if (median)
        collect_median(w, data, nseg, step, o->detrend, 1.0 / (fs * w->sumsq), all);
    else
        accumulate_squares(w, data, nseg, step, o->detrend);
    if (median) {
        double bias = median_bias(nseg);
        for (size_t k = 0; k < nf; k++)
            acc[k] = median_of(all + k * nseg, nseg) / bias;
    } else {
        /* Density scale and one-sided factor once, on the segments' sum. */
        double scale = 1.0 / (fs * w->sumsq), per = 1.0 / (double)nseg;
        bool finite = true;
        for (size_t k = 0; k < nf; k++) {
            acc[k] = (w->sq[2 * k] + w->sq[2 * k + 1]) * (scale * w->side[k]) * per;
            finite = finite && isfinite(acc[k]);
        }
        size_t covered = (nseg - 1) * step + w->n, bad;
        if (!filtered && (!finite || !sr_all_finite(x + covered, n - covered, &bad))) {
            s = sr_spectral_check_signal(x, n, w->n, name, err);
            if (s == SR_OK)
                s = sr_error_set(err, SR_E_NUMERIC, name ? name : "", -1, -1,
                                 "the PSD is not finite (samples too large?)");
            free(acc); free(all); free(f);
            return s;
        }
    }
    free(all);
    free(filtered);
    out->nfreq = nf;
    out->freq = f;
    out->psd = acc;
    out->fs = fs;
    out->df = fs / (double)w->n;
    out->nperseg = w->n;
    out->noverlap = noverlap;
    out->nseg = nseg;
    out->window = w->kind;
    out->detrend = o->detrend;
    out->average = o->average;
    out->highpass = o->highpass;
    out->highpass_order = o->highpass > 0.0 ? o->highpass_order : 0;
    out->hp_convention = o->hp_convention;
    return SR_OK;
}

sr_status sr_welch_run_csd(sr_welch *w, const double *x, const double *y, size_t n, double fs,
                           const sr_welch_opts *o, const char *name, sr_csd *out, sr_error *err)
{
    memset(out, 0, sizeof *out);
    size_t noverlap = 0, nseg = 0;
    double *fx = NULL, *fy = NULL;
    sr_status s = setup(w, x, n, fs, o, name, false, &noverlap, &nseg, &fx, err);
    if (s == SR_OK)
        s = setup(w, y, n, fs, o, name, false, &noverlap, &nseg, &fy, err);
    if (s != SR_OK) {
        free(fx);
        return s;
    }
    const double *dx = fx ? fx : x, *dy = fy ? fy : y;
    size_t nf = w->nfreq, step = w->n - noverlap;
    bool median = o->average == SR_AVERAGE_MEDIAN;
    double *gxx = calloc(nf, sizeof *gxx), *gyy = calloc(nf, sizeof *gyy);
    double complex *gxy = calloc(nf, sizeof *gxy);
    double *all = median ? malloc(4 * nf * nseg * sizeof *all) : NULL;
    double *f = freq_grid(nf, fs, w->n);
    if (!gxx || !gyy || !gxy || !f || (median && !all)) {
        free(gxx); free(gyy); free(gxy); free(all); free(f); free(fx); free(fy);
        return sr_error_set(err, SR_E_NOMEM, name ? name : "", -1, -1, "cross-spectrum accumulators");
    }
    double scale = 1.0 / (fs * w->sumsq);
    for (size_t j = 0; j < nseg; j++) {
        prepare(w, dx + j * step, o->detrend, w->in[0]);
        prepare(w, dy + j * step, o->detrend, w->in[1]);
        fftw_execute_dft_r2c(w->plan, w->in[0], w->out[0]);
        fftw_execute_dft_r2c(w->plan, w->in[1], w->out[1]);
        for (size_t k = 0; k < nf; k++) {
            double c = scale * side_factor(k, w->n);
            double xr = w->out[0][k][0], xi = w->out[0][k][1];
            double yr = w->out[1][k][0], yi = w->out[1][k][1];
            double pxx = (xr * xr + xi * xi) * c, pyy = (yr * yr + yi * yi) * c;
            /* conj(X)*Y */
            double re = (xr * yr + xi * yi) * c, im = (xr * yi - xi * yr) * c;
            if (median) {
                all[(4 * k + 0) * nseg + j] = pxx;
                all[(4 * k + 1) * nseg + j] = pyy;
                all[(4 * k + 2) * nseg + j] = re;
                all[(4 * k + 3) * nseg + j] = im;
            } else {
                gxx[k] += pxx;
                gyy[k] += pyy;
                gxy[k] += re + I * im;
            }
        }
    }
    if (median) {
        /* scipy.signal.csd: median of the real and imaginary parts separately. */
        double bias = median_bias(nseg);
        for (size_t k = 0; k < nf; k++) {
            gxx[k] = median_of(all + (4 * k + 0) * nseg, nseg) / bias;
            gyy[k] = median_of(all + (4 * k + 1) * nseg, nseg) / bias;
            gxy[k] = (median_of(all + (4 * k + 2) * nseg, nseg) +
                      I * median_of(all + (4 * k + 3) * nseg, nseg)) / bias;
        }
    } else {
        for (size_t k = 0; k < nf; k++) {
            gxx[k] /= (double)nseg;
            gyy[k] /= (double)nseg;
            gxy[k] /= (double)nseg;
        }
    }
    free(all);
    free(fx);
    free(fy);
    out->nfreq = nf;
    out->freq = f;
    out->gxx = gxx;
    out->gyy = gyy;
    out->gxy = gxy;
    out->fs = fs;
    out->df = fs / (double)w->n;
    out->nperseg = w->n;
    out->noverlap = noverlap;
    out->nseg = nseg;
    return SR_OK;
}

static sr_status one_shot_engine(size_t n, const sr_welch_opts *o, const char *name,
                                 sr_welch **w, sr_welch_opts *eff, sr_error *err)
{
    *eff = *o;
    if (!eff->nperseg)
        eff->nperseg = sr_welch_default_nperseg(n);
    if (n < eff->nperseg)
        return sr_error_set(err, SR_E_RANGE, name ? name : "", -1, -1,
                            "too few samples: %zu, need at least %zu for one segment", n,
                            eff->nperseg);
    return sr_welch_new(eff->nperseg, o->window, w, err);
}

sr_status sr_welch_psd(const double *x, size_t n, double fs, const sr_welch_opts *o,
                       const char *name, sr_psd *out, sr_error *err)
{
    sr_welch *w = NULL;
    sr_welch_opts eff;
    memset(out, 0, sizeof *out);
    sr_status s = one_shot_engine(n, o, name, &w, &eff, err);
    if (s == SR_OK)
        s = sr_welch_run(w, x, n, fs, &eff, name, out, err);
    sr_welch_free(w);
    return s;
}

sr_status sr_welch_csd(const double *x, const double *y, size_t n, double fs,
                       const sr_welch_opts *o, const char *name, sr_csd *out, sr_error *err)
{
    sr_welch *w = NULL;
    sr_welch_opts eff;
    memset(out, 0, sizeof *out);
    sr_status s = one_shot_engine(n, o, name, &w, &eff, err);
    if (s == SR_OK)
        s = sr_welch_run_csd(w, x, y, n, fs, &eff, name, out, err);
    sr_welch_free(w);
    return s;
}
