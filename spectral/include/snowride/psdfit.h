/* psdfit.h — fitting eq. 2.1 to roughness PSDs (seed §2.5.1, Tables 2.4 and
 * 2.5) and the lower/mean/upper envelope of several PSDs (Fig. 2.8).
 *
 * Weighted SAE = sum_i w(Omega_i) * |S_i - S_model(Omega_i)|, w from the
 * bands (Table 2.4: 1 for Omega <= 0.25, 10^2.5 for 0.25 < Omega <= 2, 10^7
 * for 2 < Omega <= 10 cycle/m; bins outside every band and DC are ignored).
 * Minimised by GSL's Nelder-Mead simplex (nmsimplex2; the seed used Matlab's
 * fminsearch, also Nelder-Mead) over (log10 c0, s1, s2), started from the
 * log-space least-squares fit. Omega1 is held fixed (seed: 0.25 cycle/m). */
#ifndef SNOWRIDE_PSDFIT_H
#define SNOWRIDE_PSDFIT_H

#include <stddef.h>
#include "snowride/status.h"
#include "snowride/powerlaw.h"

#define SR_FIT_MAX_BANDS 16
typedef struct sr_fit_band {
    double lo, hi;    /* lo < Omega <= hi */
    double weight;
} sr_fit_band;

typedef struct sr_fit_opts {
    double omega1;                       /* default SR_POWERLAW_OMEGA1 */
    size_t nbands;                       /* default 3 (Table 2.4) */
    sr_fit_band bands[SR_FIT_MAX_BANDS];
    size_t max_iter;                     /* simplex iterations (default 20000) */
    double tol;                          /* simplex size to stop at (default 1e-10) */
    size_t skip_low;                     /* Whittle: lowest positive-frequency bins left
                                            out (default 1: bin 1/L carries the window's
                                            leakage from below 1/L and the detrend) */
} sr_fit_opts;
void sr_fit_opts_default(sr_fit_opts *o);
/* Parse "lo:hi:w,lo:hi:w,..." into o->bands. */
sr_status sr_fit_bands_parse(const char *spec, sr_fit_opts *o, sr_error *err);

typedef struct sr_fit_result {
    sr_powerlaw law;
    double c1;         /* continuity constant of eq. 2.1 */
    double wsae;       /* weighted SAE of the law on the data */
    double rms_log;    /* rms of log10(S/S_model) over the bins used */
    size_t nused;      /* bins used */
    size_t iterations;
    double gd_n0;      /* S_model(0.1 cycle/m), m^3 (ISO 8608 Gd(n0)) */
    char iso_class;    /* ISO 8608 class of gd_n0 */
    /* 95 % confidence intervals (Whittle fit only; has_ci false otherwise):
     * c0 log-normal exp(ln c0 +- 1.96 se), s1 and s2 +- 1.96 se. */
    int has_ci;
    double se_ln_c0, se_s1, se_s2;
    double c0_lo, c0_hi, s1_lo, s1_hi, s2_lo, s2_hi;
    double dispersion; /* Pearson dispersion of P/S - 1 (1/2 for... see whittle.c) */
    double rho[3];     /* correlation of neighbouring bins' residuals, lags 1..3 */
} sr_fit_result;

/* Log-space least squares: minimise sum of w_ls*(log10 S - log10 model)^2 over
 * the banded bins with unit weights (w only selects bins). Linear in
 * (log10 c0, s1, s2) for fixed omega1, so solved exactly (GSL multifit). */
sr_status sr_fit_logls(const double *freq, const double *psd, size_t n, const sr_fit_opts *o,
                       sr_fit_result *out, sr_error *err);
/* Whittle (likelihood) fit of the PSD bins: minimise
 *   sum_k [ln S(f_k) + P_k / S(f_k)]
 * over (ln c0, s1, s2) for fixed omega1, the likelihood of independent
 * scaled chi^2 (Gamma) estimates with a common shape (Whittle 1953; the same
 * minimiser for a periodogram or a Welch average of any segment count).
 * ln S is linear in the parameters, so the objective is convex; Newton with
 * step halving from the log-space least-squares start. Bins: those inside
 * the bands (their weights are not used: the likelihood needs none) except
 * the skip_low lowest. The 95 % intervals come from the sandwich covariance
 * H^-1 V H^-1, H = sum x_k x_k^T, V = phi * sum_jk rho_|j-k| x_j x_k^T with
 * the dispersion phi and the lag-1..3 correlations rho of the residuals
 * P_k/S_k - 1 estimated from the data (Welch averaging lowers phi below 1;
 * the Hann window correlates neighbouring bins). */
sr_status sr_fit_whittle(const double *freq, const double *psd, size_t n, const sr_fit_opts *o,
                         sr_fit_result *out, sr_error *err);
/* Weighted-SAE Nelder-Mead fit (the seed's method). */
sr_status sr_fit_sae(const double *freq, const double *psd, size_t n, const sr_fit_opts *o,
                     sr_fit_result *out, sr_error *err);
/* Joint fit of ncurves PSDs on one grid sharing s1 and s2, separate c0 (as
 * Table 2.5's three curves do); minimises the sum of their weighted SAEs.
 * out[ncurves]. */
sr_status sr_fit_joint(const double *freq, const double *const *psd, size_t ncurves, size_t n,
                       const sr_fit_opts *o, sr_fit_result *out, sr_error *err);
/* Weighted SAE of a given law on data. */
double sr_fit_wsae(const double *freq, const double *psd, size_t n, const sr_fit_opts *o,
                   const sr_powerlaw *law, size_t *nused);

/* Envelope of m PSDs on a common grid: lower = min, mean = arithmetic mean,
 * upper = max at every bin (Fig. 2.8). freq/psd[j] of length n each.
 * Spectra on different grids are first brought onto one with
 * sr_psd_regrid. */
sr_status sr_envelope(const double *const *psd, size_t m, size_t n, double *lower,
                      double *mean, double *upper, sr_error *err);
/* Log-log interpolation of (f, s) onto fq (0 or NaN outside -> NaN). */
sr_status sr_psd_regrid(const double *f, const double *s, size_t n, const double *fq, size_t nq,
                        double *out, sr_error *err);

#endif
