/* iso8608.h — road roughness class by ISO 8608:2016 from a displacement
 * PSD (see iso8608.c for the fit and the averaging). The class limits and
 * class values are in powerlaw.h (sr_iso8608_class). */
#ifndef SNOWRIDE_ISO8608_H
#define SNOWRIDE_ISO8608_H

#include <stddef.h>
#include "snowride/powerlaw.h"
#include "snowride/status.h"

#define SR_ISO8608_NMIN 0.011 /* cycle/m, the standard's band */
#define SR_ISO8608_NMAX 2.83
#define SR_ISO8608_MIN_BINS 3
#define SR_ISO8608_CONVENTION                                                                   \
    "ISO 8608: Gd(n0), n0 = 0.1 cycle/m, least squares of Gd(n0)*(n/n0)^-2 (w = 2 fixed) over "  \
    "0.011..2.83 cycle/m: G(n)*(n/n0)^2 averaged per third-octave band, each band one point, "   \
    "linear averaging (Gd(n0) = mean of the band values); classes A < 32e-6 m^3, x4 per class, lower limit inclusive; class value "  \
    "= geometric mean of the limits"

typedef struct sr_iso8608_result {
    double gd_n0;     /* m^3 */
    size_t nbins;     /* bins used */
    size_t nbands;    /* third-octave bands holding a bin */
    double nmin_used, nmax_used;
    char cls;         /* 'A'..'H' */
} sr_iso8608_result;

/* Gd(n0) and class of a spatial displacement PSD (freq cycle/m, psd m^3).
 * SR_E_RANGE when fewer than SR_ISO8608_MIN_BINS bins lie in the band or the
 * PSD is zero there. */
sr_status sr_iso8608_fit(const double *freq, const double *psd, size_t n, sr_iso8608_result *out,
                         sr_error *err);

#endif
