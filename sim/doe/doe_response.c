/* doe_response.c — the response of a run: a metric of one output channel,
 * by default the seed's comfort metric rms A_zb (section 5.2), optionally
 * after the single-point spike smoothing of section 5.2 ("identify the
 * localized response peak values and compare them to the neighboring values
 * to determine if the identified peak forms an outlier. When it does, an
 * averaging is performed using the neighboring data points"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe.h"
#include "snowride/numerics.h"

/* 1.4826 MAD estimates the standard deviation of normal data (Hampel 1974). */
#define MAD_TO_SIGMA 1.4826

const char *sr_doe_metric_name(sr_doe_metric m)
{
    switch (m) {
    case SR_DOE_RMS: return "rms";
    case SR_DOE_PEAK99: return "peak99";
    case SR_DOE_MEAN: return "mean";
    case SR_DOE_STD: return "std";
    }
    return "?";
}

sr_status sr_doe_response_parse(const char *spec, sr_doe_response *r, sr_error *err)
{
    memset(r, 0, sizeof *r);
    r->metric = SR_DOE_RMS;
    r->spike_threshold = SR_DOE_SPIKE_THRESHOLD_DEFAULT;
    const char *colon = strchr(spec, ':');
    size_t len = colon ? (size_t)(colon - spec) : strlen(spec);
    if (len == 0 || len >= sizeof r->channel)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "response '%s': expected CHANNEL[:rms|peak99|mean|std]", spec);
    memcpy(r->channel, spec, len);
    r->channel[len] = '\0';
    if (colon) {
        int i;
        for (i = SR_DOE_RMS; i <= SR_DOE_STD; i++)
            if (!strcmp(colon + 1, sr_doe_metric_name((sr_doe_metric)i)))
                break;
        if (i > SR_DOE_STD)
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                "response '%s': unknown metric '%s' (rms, peak99, mean, std)",
                                spec, colon + 1);
        r->metric = (sr_doe_metric)i;
    }
    return SR_OK;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

size_t sr_doe_smooth_spikes(double *x, size_t n, double threshold)
{
    if (n < 5)
        return 0;
    /* Second difference against the neighbours' mean: a single-point spike of
     * height s gives r = s there; a feature spanning several samples (the
     * rear suspension bottoming out) gives a small r compared with its height. */
    size_t m = n - 2;
    double *r = malloc(m * sizeof *r), *a = malloc(m * sizeof *a);
    if (!r || !a) {
        free(r);
        free(a);
        return 0;
    }
    for (size_t i = 1; i + 1 < n; i++) {
        r[i - 1] = x[i] - 0.5 * (x[i - 1] + x[i + 1]);
        a[i - 1] = fabs(r[i - 1]);
    }
    qsort(a, m, sizeof *a, cmp_double);
    double mad = m % 2 ? a[m / 2] : 0.5 * (a[m / 2 - 1] + a[m / 2]);
    double limit = threshold * MAD_TO_SIGMA * mad;
    size_t nspikes = 0;
    for (size_t i = 1; i + 1 < n; i++) {
        double ri = r[i - 1];
        /* a peak: the sample stands out from each neighbour on the same
         * side by more than the limit and by more than the neighbours differ
         * from each other (the corner where a steep feature begins has one
         * small one-sided difference and is not a peak) */
        double d1 = x[i] - x[i - 1], d2 = x[i] - x[i + 1];
        double rise = fmin(fabs(d1), fabs(d2));
        bool peak = d1 * d2 > 0 && rise > limit && rise > fabs(x[i + 1] - x[i - 1]);
        /* an outlier only when both neighbours are themselves ordinary */
        bool lone = (i < 2 || fabs(r[i - 2]) < 0.75 * fabs(ri)) &&
                    (i + 2 >= n || fabs(r[i]) < 0.75 * fabs(ri));
        if (peak && lone && fabs(ri) > limit && limit > 0) {
            x[i] = 0.5 * (x[i - 1] + x[i + 1]);
            nspikes++;
        }
    }
    free(r);
    free(a);
    return nspikes;
}

sr_status sr_doe_metric_value(const sr_doe_response *r, const double *x, size_t n, double *out,
                              sr_error *err)
{
    if (n == 0)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "channel %s has no samples",
                            r->channel);
    double *w = malloc(n * sizeof *w);
    if (!w)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "metric of %zu samples", n);
    memcpy(w, x, n * sizeof *w);
    size_t bad;
    if (!sr_all_finite(w, n, &bad)) {
        free(w);
        return sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1,
                            "channel %s: sample %zu is not finite", r->channel, bad);
    }
    if (r->smooth_spikes)
        sr_doe_smooth_spikes(w, n, r->spike_threshold);
    switch (r->metric) {
    case SR_DOE_RMS: *out = sr_rms(w, n); break;
    case SR_DOE_PEAK99: *out = sr_abs_percentile(w, n, 99.0, NULL); break;
    case SR_DOE_MEAN: *out = sr_mean(w, n); break;
    case SR_DOE_STD: *out = sr_std(w, n, 1); break;
    }
    free(w);
    return SR_OK;
}
