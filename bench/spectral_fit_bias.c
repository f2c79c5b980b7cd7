/* spectral_fit_bias.c — bias and 95 % interval coverage of the roughness fit
 * on short segments (issue 16): for Table 2.5's lower, mean and upper laws
 * (seed §2.5.1), SEEDS synthesis seeds each (different seeds per curve,
 * pooled), at 22, 90, 130 and 190 m and 0.05 m spacing; each profile goes
 * through the profile defaults of `psd` and then `fit` (Whittle, the
 * default) and, for comparison, the seed's weighted SAE. A second set cuts
 * the windows from one long realisation per curve (non-periodic windows).
 * Prints the median of estimate/truth - 1 and the coverage per length.
 * Usage: bench_spectral_fit_bias [seeds] (default 256). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "snowride/roughtrial.h"
#include "snowride/synth.h"

#define DX 0.05

static const double lengths[] = {22.0, 90.0, 130.0, 190.0};

static void report(const char *what, double len, sr_trial_method m, const sr_fit_result *r,
                   const sr_powerlaw *t, size_t ok, size_t failed)
{
    sr_trial_stats s;
    sr_trial_summarise(r, t, ok, failed, &s);
    printf("%-9s %-7s %6.0f m %5zu %4zu  %+8.1f%% %+8.1f%% %+8.1f%%   %5.1f%% %5.1f%% %5.1f%%\n",
           what, m == SR_TRIAL_WHITTLE ? "whittle" : "sae", len, s.n, s.failed, 100 * s.med_c0,
           100 * s.med_s1, 100 * s.med_s2, 100 * s.cover_c0, 100 * s.cover_s1, 100 * s.cover_s2);
}

int main(int argc, char **argv)
{
    size_t seeds = argc > 1 ? (size_t)strtoull(argv[1], NULL, 10) : 256;
    size_t ntr = 3 * seeds;
    sr_fit_result *r = calloc(ntr, sizeof *r);
    sr_powerlaw *t = calloc(ntr, sizeof *t);
    size_t longn = (size_t)(seeds * 190.0 / DX) + 16;
    double *z = malloc(longn * sizeof *z);
    if (!r || !t || !z)
        return 3;
    printf("set       method  length  fits fail  median c0  median s1  median s2   in95 c0  s1     s2\n");
    for (int set = 0; set < 2; set++)
        for (int mi = 0; mi < 2; mi++)
            for (size_t li = 0; li < sizeof lengths / sizeof *lengths; li++) {
                size_t n = (size_t)(lengths[li] / DX), ok = 0, failed = 0;
                for (int b = 0; b < 3; b++) {
                    sr_powerlaw law = sr_powerlaw_trail((sr_trail_bound)b);
                    sr_synth_opts so;
                    sr_synth_opts_default(&so);
                    sr_error err;
                    if (set == 1) { /* one long realisation per curve, windows cut from it */
                        so.seed = 900001 + (uint64_t)b;
                        if (sr_synth_powerlaw(&law, DX, longn, &so, z, &err) != SR_OK)
                            return 3;
                    }
                    for (size_t s = 0; s < seeds; s++) {
                        const double *w = z + s * n;
                        if (set == 0) {
                            so.seed = 1 + (uint64_t)b * 100000 + s;
                            if (sr_synth_powerlaw(&law, DX, n, &so, z, &err) != SR_OK)
                                return 3;
                            w = z;
                        }
                        if (sr_trial_fit(w, n, DX, (sr_trial_method)mi, &r[ok], &err) == SR_OK)
                            t[ok++] = law;
                        else
                            failed++;
                    }
                }
                report(set ? "windows" : "periodic", lengths[li], (sr_trial_method)mi, r, t, ok,
                       failed);
            }
    free(r);
    free(t);
    free(z);
    return 0;
}
