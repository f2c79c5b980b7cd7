/* roughtrial.c — the roughness chain of one trial and pooled statistics
 * (see roughtrial.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/roughtrial.h"
#include "snowride/welch.h"

sr_status sr_trial_fit(const double *z, size_t n, double dx, sr_trial_method m, sr_fit_result *r,
                       sr_error *err)
{
    sr_welch_opts wo;
    sr_welch_opts_default(&wo);
    wo.nperseg = sr_welch_roughness_nperseg(n, 1.0 / dx);
    sr_psd p;
    sr_status st = sr_welch_psd(z, n, 1.0 / dx, &wo, "trial", &p, err);
    if (st != SR_OK)
        return st;
    sr_fit_opts fo;
    sr_fit_opts_default(&fo);
    st = m == SR_TRIAL_WHITTLE ? sr_fit_whittle(p.freq, p.psd, p.nfreq, &fo, r, err)
                               : sr_fit_sae(p.freq, p.psd, p.nfreq, &fo, r, err);
    sr_psd_free(&p);
    return st;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, size_t n)
{
    if (n == 0)
        return NAN;
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void sr_trial_summarise(const sr_fit_result *est, const sr_powerlaw *truth, size_t n,
                        size_t failed, sr_trial_stats *out)
{
    memset(out, 0, sizeof *out);
    out->n = n;
    out->failed = failed;
    double *e = malloc((n ? n : 1) * 3 * sizeof *e);
    if (!e) {
        out->med_c0 = out->med_s1 = out->med_s2 = NAN;
        return;
    }
    size_t in[3] = {0, 0, 0};
    for (size_t i = 0; i < n; i++) {
        const sr_fit_result *r = &est[i];
        const sr_powerlaw *t = &truth[i];
        e[i] = r->law.c0 / t->c0 - 1.0;
        e[n + i] = r->law.s1 / t->s1 - 1.0;
        e[2 * n + i] = r->law.s2 / t->s2 - 1.0;
        in[0] += r->has_ci && r->c0_lo <= t->c0 && t->c0 <= r->c0_hi;
        in[1] += r->has_ci && r->s1_lo <= t->s1 && t->s1 <= r->s1_hi;
        in[2] += r->has_ci && r->s2_lo <= t->s2 && t->s2 <= r->s2_hi;
    }
    out->med_c0 = median(e, n);
    out->med_s1 = median(e + n, n);
    out->med_s2 = median(e + 2 * n, n);
    double total = (double)(n + failed);
    out->cover_c0 = total > 0 ? (double)in[0] / total : NAN;
    out->cover_s1 = total > 0 ? (double)in[1] / total : NAN;
    out->cover_s2 = total > 0 ? (double)in[2] / total : NAN;
    free(e);
}
