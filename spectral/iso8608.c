/* iso8608.c — the ISO 8608 roughness of a displacement PSD: Gd(n0) at
 * n0 = 0.1 cycle/m from a least-squares fit of Gd(n) = Gd(n0)*(n/n0)^-w with
 * the standard's fixed waviness w = 2 over its band 0.011..2.83 cycle/m, and
 * the class A..H of that value (limits in powerlaw.c).
 *
 * Averaging (stated in every output): the PSD bins' values brought to n0
 * along the w = 2 line, G_k*(n_k/n0)^w, are averaged in each third-octave
 * band of the standard's band (24 bands, 0.011*2^(j/3)); the fit minimises
 * sum_b (g_b - Gd(n0))^2 over the bands holding a bin, so Gd(n0) is the mean
 * of the band values: each band counts once (a linear grid of bins would
 * otherwise let the many high-frequency bins decide). Linear, not log,
 * averaging: the log of a periodogram bin is biased by -0.25 decade
 * (E ln of an exponential variate = -Euler's gamma), a class's width is 0.6
 * decade, so a log fit of one-segment PSDs moves roads by a class. */
#include <math.h>
#include "snowride/iso8608.h"

sr_status sr_iso8608_fit(const double *freq, const double *psd, size_t n, sr_iso8608_result *out,
                         sr_error *err)
{
    out->gd_n0 = NAN;
    out->nbins = 0;
    out->cls = '?';
    /* Third-octave bands 0.011 * 2^(j/3), j = 0..23, up to 2.83 (= 0.011 * 2^8). */
    enum { NBANDS = 24 };
    double bsum[NBANDS] = {0}, lo = INFINITY, hi = 0.0;
    size_t bcount[NBANDS] = {0};
    for (size_t i = 0; i < n; i++) {
        double f = freq[i];
        if (!(f >= SR_ISO8608_NMIN && f <= SR_ISO8608_NMAX) || !isfinite(psd[i]))
            continue;
        int b = (int)floor(3.0 * log2(f / SR_ISO8608_NMIN));
        b = b < 0 ? 0 : b >= NBANDS ? NBANDS - 1 : b;
        bsum[b] += psd[i] * pow(f / SR_ISO8608_N0, SR_ISO8608_W);
        bcount[b]++;
        out->nbins++;
        lo = fmin(lo, f);
        hi = fmax(hi, f);
    }
    double sum = 0.0;
    size_t nb = 0;
    for (int b = 0; b < NBANDS; b++)
        if (bcount[b]) {
            sum += bsum[b] / (double)bcount[b];
            nb++;
        }
    out->nbands = nb;
    if (out->nbins < SR_ISO8608_MIN_BINS)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "ISO 8608 needs at least %d PSD bins in %g..%g cycle/m, found %zu",
                            SR_ISO8608_MIN_BINS, SR_ISO8608_NMIN, SR_ISO8608_NMAX, out->nbins);
    out->gd_n0 = sum / (double)nb;
    if (!(out->gd_n0 > 0.0))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "ISO 8608: the PSD is zero over %g..%g cycle/m (nothing to classify)",
                            SR_ISO8608_NMIN, SR_ISO8608_NMAX);
    out->nmin_used = lo;
    out->nmax_used = hi;
    out->cls = sr_iso8608_class(out->gd_n0);
    return SR_OK;
}
