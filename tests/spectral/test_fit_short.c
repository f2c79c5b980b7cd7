/* test_fit_short.c — the default roughness chain (psd's profile segment
 * rule, then the Whittle fit) on the short segments of a test day (issue
 * 16): over 64 synthesis seeds per curve of Table 2.5 (lower, mean, upper;
 * different seeds per curve, pooled), at 90, 130 and 190 m and 0.05 m
 * spacing, the median of estimate/truth - 1 is within 10 % for c0 and 5 %
 * for s1 and s2, and the true value (Table 2.5, seed §2.5.1) lies inside
 * the fit's 95 % interval in at least 80 % of the seeds. The same on
 * windows cut from one long (non-periodic) realisation per curve. 22 m is
 * reported, not asserted. Verified against: Table 2.5's parameters, the
 * laws the profiles were drawn from, never against this code's output. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "snowride/roughtrial.h"
#include "snowride/synth.h"
#include "testlib.h"

#define DX 0.05
#define SEEDS 64
#define TOL_C0 0.10
#define TOL_S 0.05
#define MIN_COVER 0.80

static void one_length(double len, int windows, double *z_long[3], sr_fit_result *r, sr_powerlaw *t)
{
    size_t n = (size_t)(len / DX), ok = 0, failed = 0;
    double *z = malloc(n * sizeof *z);
    for (int b = 0; b < 3; b++) {
        sr_powerlaw law = sr_powerlaw_trail((sr_trail_bound)b);
        for (size_t s = 0; s < SEEDS; s++) {
            sr_error err;
            sr_error_clear(&err);
            const double *w = z_long[b] + s * n;
            if (!windows) {
                sr_synth_opts so;
                sr_synth_opts_default(&so);
                so.seed = 7 + (uint64_t)b * 1000 + s;
                SR_CHECK(sr_synth_powerlaw(&law, DX, n, &so, z, &err) == SR_OK, "synth");
                w = z;
            }
            if (sr_trial_fit(w, n, DX, SR_TRIAL_WHITTLE, &r[ok], &err) == SR_OK)
                t[ok++] = law;
            else
                failed++;
        }
    }
    sr_trial_stats st;
    sr_trial_summarise(r, t, ok, failed, &st);
    printf("%s %5.0f m: median c0 %+6.1f%% s1 %+6.1f%% s2 %+6.1f%%; in 95%%: %5.1f%% %5.1f%% "
           "%5.1f%% (%zu fits, %zu failed)\n", windows ? "windows " : "periodic", len,
           100 * st.med_c0, 100 * st.med_s1, 100 * st.med_s2, 100 * st.cover_c0,
           100 * st.cover_s1, 100 * st.cover_s2, st.n, st.failed);
    if (len >= 90.0) {
        SR_CHECK(failed == 0, "%.0f m: every fit succeeds (%zu failed)", len, failed);
        SR_CHECK(fabs(st.med_c0) <= TOL_C0, "%.0f m: median c0 bias %.3f", len, st.med_c0);
        SR_CHECK(fabs(st.med_s1) <= TOL_S, "%.0f m: median s1 bias %.3f", len, st.med_s1);
        SR_CHECK(fabs(st.med_s2) <= TOL_S, "%.0f m: median s2 bias %.3f", len, st.med_s2);
        SR_CHECK(st.cover_c0 >= MIN_COVER && st.cover_s1 >= MIN_COVER && st.cover_s2 >= MIN_COVER,
                 "%.0f m: coverage %.2f %.2f %.2f", len, st.cover_c0, st.cover_s1, st.cover_s2);
    }
    free(z);
}

int main(void)
{
    sr_test_begin("spectral_fit_short");
    static const double lengths[] = {22.0, 90.0, 130.0, 190.0};
    size_t longn = (size_t)(SEEDS * 190.0 / DX) + 16;
    double *z_long[3];
    for (int b = 0; b < 3; b++) {
        sr_powerlaw law = sr_powerlaw_trail((sr_trail_bound)b);
        sr_synth_opts so;
        sr_synth_opts_default(&so);
        so.seed = 5551 + (uint64_t)b;
        sr_error err;
        z_long[b] = malloc(longn * sizeof *z_long[b]);
        SR_CHECK(sr_synth_powerlaw(&law, DX, longn, &so, z_long[b], &err) == SR_OK, "long synth");
    }
    sr_fit_result *r = calloc(3 * SEEDS, sizeof *r);
    sr_powerlaw *t = calloc(3 * SEEDS, sizeof *t);
    for (int windows = 0; windows < 2; windows++)
        for (size_t i = 0; i < sizeof lengths / sizeof *lengths; i++)
            one_length(lengths[i], windows, z_long, r, t);

    /* Too short for the band: a 3 m profile is refused by the fit too. */
    {
        sr_powerlaw law = sr_powerlaw_trail(SR_TRAIL_MEAN);
        size_t n = (size_t)(3.0 / DX);
        double z[64];
        sr_synth_opts so;
        sr_synth_opts_default(&so);
        sr_error err;
        sr_error_clear(&err);
        SR_CHECK(sr_synth_powerlaw(&law, DX, n, &so, z, &err) == SR_OK, "synth 3 m");
        sr_fit_result fr;
        SR_CHECK(sr_trial_fit(z, n, DX, SR_TRIAL_WHITTLE, &fr, &err) == SR_E_RANGE,
                 "3 m refused (%s)", err.what);
    }
    free(r);
    free(t);
    for (int b = 0; b < 3; b++)
        free(z_long[b]);
    return sr_test_end();
}
