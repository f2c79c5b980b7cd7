/* psdfit_internal.h — pieces of psdfit.c shared with whittle.c (private to
 * libsnowride-spectral). */
#ifndef SNOWRIDE_PSDFIT_INTERNAL_H
#define SNOWRIDE_PSDFIT_INTERNAL_H

#include <stdbool.h>
#include "snowride/psdfit.h"

/* Weight of the band holding f (0: in no band). */
double sr_fit_band_weight_(const sr_fit_opts *o, double f);
/* Bin usable: f > 0, S > 0, both finite, inside a band. */
bool sr_fit_usable_(const sr_fit_opts *o, double f, double s);
/* C1, weighted SAE, rms log error, Gd(n0) and ISO class of r->law on the data. */
void sr_fit_finish_(const double *freq, const double *psd, size_t n, const sr_fit_opts *o,
                    sr_fit_result *r);

#endif
