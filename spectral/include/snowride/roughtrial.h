/* roughtrial.h — one Monte-Carlo trial of the roughness chain (synthesis of
 * a law, Welch PSD with the profile defaults, fit) and the pooled statistics
 * of many trials: median relative error of c0, s1, s2 and how often the true
 * value lies inside the fit's 95 % interval (issue 16). Shared by the test
 * (tests/spectral/test_fit_short.c) and the bench (bench/spectral_fit_bias.c);
 * the truth they compare with is Table 2.5, not anything computed here. */
#ifndef SNOWRIDE_ROUGHTRIAL_H
#define SNOWRIDE_ROUGHTRIAL_H

#include <stddef.h>
#include <stdint.h>
#include "snowride/psdfit.h"

typedef enum { SR_TRIAL_WHITTLE = 0, SR_TRIAL_SAE = 1 } sr_trial_method;

typedef struct sr_trial_stats {
    size_t n;                  /* trials */
    size_t failed;             /* fits that returned an error */
    double med_c0, med_s1, med_s2;   /* median of estimate/truth - 1 */
    double cover_c0, cover_s1, cover_s2; /* fraction of trials inside the 95 % interval */
} sr_trial_stats;

/* Welch (profile defaults: sr_welch_roughness_nperseg, Hann, 75 %, constant
 * detrend) and fit of z[0..n-1] at spacing dx; *r the fit. */
sr_status sr_trial_fit(const double *z, size_t n, double dx, sr_trial_method m,
                       sr_fit_result *r, sr_error *err);

/* Accumulate trials: est[i] the fits, truth[i] the law of trial i. */
void sr_trial_summarise(const sr_fit_result *est, const sr_powerlaw *truth, size_t n,
                        size_t failed, sr_trial_stats *out);

#endif
