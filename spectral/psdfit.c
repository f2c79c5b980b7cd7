/* psdfit.c — fitting eq. 2.1 (seed §2.5.1) by weighted SAE with Table 2.4's
 * band weights (GSL nmsimplex2, the Nelder-Mead simplex the seed used through
 * fminsearch), by log-space least squares (GSL multifit, exact), and jointly
 * over several curves sharing s1, s2 (Table 2.5). */
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_multimin.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/psdfit.h"
#include "psdfit_internal.h"

/* Simplex initial steps in (log10 c0, s1, s2): a tenth of a decade and a
 * tenth of an exponent, small against the basin, large against round-off. */
#define STEP_LOGC0 0.1
#define STEP_S 0.1
#define MAX_CURVES 64

void sr_fit_opts_default(sr_fit_opts *o)
{
    memset(o, 0, sizeof *o);
    o->omega1 = SR_POWERLAW_OMEGA1;
    /* Table 2.4. */
    o->nbands = 3;
    o->bands[0] = (sr_fit_band){0.0, 0.25, 1.0};
    o->bands[1] = (sr_fit_band){0.25, 2.0, pow(10.0, 2.5)};
    o->bands[2] = (sr_fit_band){2.0, 10.0, 1e7};
    o->max_iter = 20000;
    o->tol = 1e-10;
    o->skip_low = 1;
}

sr_status sr_fit_bands_parse(const char *spec, sr_fit_opts *o, sr_error *err)
{
    size_t nb = 0;
    const char *p = spec;
    while (p && *p) {
        double lo, hi, w;
        int used = 0;
        if (nb == SR_FIT_MAX_BANDS)
            return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "more than %d bands in '%s'",
                                SR_FIT_MAX_BANDS, spec);
        if (sscanf(p, "%lf:%lf:%lf%n", &lo, &hi, &w, &used) != 3 || !(lo >= 0.0) || !(hi > lo) ||
            !(w >= 0.0) || !isfinite(hi) || !isfinite(w))
            return sr_error_set(err, SR_E_INVALID, NULL, (int64_t)(p - spec), -1,
                                "bad band at '%s' (expected lo:hi:weight with 0 <= lo < hi, "
                                "weight >= 0, comma separated)", p);
        o->bands[nb++] = (sr_fit_band){lo, hi, w};
        p += used;
        if (*p == ',')
            p++;
        else if (*p)
            return sr_error_set(err, SR_E_INVALID, NULL, (int64_t)(p - spec), -1,
                                "unexpected '%s' after a band (bands are comma separated)", p);
    }
    if (nb == 0)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "no bands in '%s'", spec ? spec : "");
    o->nbands = nb;
    return SR_OK;
}

/* Weight of a bin (0: not used). */
double sr_fit_band_weight_(const sr_fit_opts *o, double f)
{
    for (size_t b = 0; b < o->nbands; b++)
        if (f > o->bands[b].lo && f <= o->bands[b].hi)
            return o->bands[b].weight;
    return 0.0;
}

bool sr_fit_usable_(const sr_fit_opts *o, double f, double s)
{
    return f > 0.0 && isfinite(f) && s > 0.0 && isfinite(s) && sr_fit_band_weight_(o, f) > 0.0;
}

double sr_fit_wsae(const double *freq, const double *psd, size_t n, const sr_fit_opts *o,
                   const sr_powerlaw *law, size_t *nused)
{
    double sum = 0.0;
    size_t used = 0;
    for (size_t i = 0; i < n; i++) {
        if (!sr_fit_usable_(o, freq[i], psd[i]))
            continue;
        sum += sr_fit_band_weight_(o, freq[i]) * fabs(psd[i] - sr_powerlaw_eval(law, freq[i]));
        used++;
    }
    if (nused)
        *nused = used;
    return sum;
}

static sr_status check_inputs(const double *freq, size_t n, const sr_fit_opts *o, sr_error *err)
{
    if (!(o->omega1 > 0.0))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "omega1 %g must be > 0", o->omega1);
    if (o->nbands == 0 || o->nbands > SR_FIT_MAX_BANDS)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "%zu fit bands (need 1..%d)", o->nbands,
                            SR_FIT_MAX_BANDS);
    for (size_t i = 1; i < n; i++)
        if (!(freq[i] > freq[i - 1]))
            return sr_error_set(err, SR_E_FORMAT, NULL, -1, -1,
                                "frequency %zu (%g) not above the previous one (%g)", i, freq[i],
                                freq[i - 1]);
    return SR_OK;
}

void sr_fit_finish_(const double *freq, const double *psd, size_t n, const sr_fit_opts *o,
                   sr_fit_result *r)
{
    r->c1 = sr_powerlaw_c1(&r->law);
    r->wsae = sr_fit_wsae(freq, psd, n, o, &r->law, &r->nused);
    double ss = 0.0;
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (sr_fit_usable_(o, freq[i], psd[i])) {
            double d = log10(psd[i] / sr_powerlaw_eval(&r->law, freq[i]));
            ss += d * d;
            m++;
        }
    r->rms_log = m ? sqrt(ss / (double)m) : NAN;
    r->gd_n0 = sr_powerlaw_eval(&r->law, SR_ISO8608_N0);
    r->iso_class = sr_iso8608_class(r->gd_n0);
}

/* Joint log-space least squares: unknowns a_j = log10 c0_j (j < m), s1, s2.
 * Row for curve j at frequency f (L = log10 f, Lw = log10 omega1):
 *   f < omega1:  y = a_j - s1*L
 *   f >= omega1: y = a_j - s1*Lw + s2*(Lw - L)      (eq. 2.1 with C1 continuity) */
static sr_status logls_joint(const double *freq, const double *const *psd, size_t m, size_t n,
                             const sr_fit_opts *o, double *a, double *s1, double *s2,
                             sr_error *err)
{
    size_t rows = 0, below = 0, above = 0;
    for (size_t j = 0; j < m; j++)
        for (size_t i = 0; i < n; i++)
            if (sr_fit_usable_(o, freq[i], psd[j][i])) {
                rows++;
                if (freq[i] < o->omega1)
                    below++;
                else
                    above++;
            }
    size_t p = m + 2;
    if (rows < p + 1 || below < 2 || above < 2)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "too few usable bins to fit (%zu below and %zu above omega1 = %g; "
                            "need 2 each and %zu in all)", below, above, o->omega1, p + 1);
    gsl_matrix *X = gsl_matrix_calloc(rows, p);
    gsl_vector *y = gsl_vector_alloc(rows), *c = gsl_vector_alloc(p);
    gsl_matrix *cov = gsl_matrix_alloc(p, p);
    gsl_multifit_linear_workspace *ws = gsl_multifit_linear_alloc(rows, p);
    sr_status st = SR_OK;
    if (!X || !y || !c || !cov || !ws) {
        st = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "least-squares workspace");
        goto done;
    }
    double lw = log10(o->omega1);
    size_t r = 0;
    for (size_t j = 0; j < m; j++)
        for (size_t i = 0; i < n; i++) {
            if (!sr_fit_usable_(o, freq[i], psd[j][i]))
                continue;
            double L = log10(freq[i]);
            gsl_matrix_set(X, r, j, 1.0);
            if (freq[i] < o->omega1) {
                gsl_matrix_set(X, r, m, -L);
            } else {
                gsl_matrix_set(X, r, m, -lw);
                gsl_matrix_set(X, r, m + 1, lw - L);
            }
            gsl_vector_set(y, r, log10(psd[j][i]));
            r++;
        }
    double chisq;
    if (gsl_multifit_linear(X, y, c, cov, &chisq, ws) != GSL_SUCCESS) {
        st = sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1, "log-space least squares failed");
        goto done;
    }
    for (size_t j = 0; j < m; j++)
        a[j] = gsl_vector_get(c, j);
    *s1 = gsl_vector_get(c, m);
    *s2 = gsl_vector_get(c, m + 1);
done:
    gsl_matrix_free(X);
    gsl_vector_free(y);
    gsl_vector_free(c);
    gsl_matrix_free(cov);
    if (ws)
        gsl_multifit_linear_free(ws);
    return st;
}

sr_status sr_fit_logls(const double *freq, const double *psd, size_t n, const sr_fit_opts *o,
                       sr_fit_result *out, sr_error *err)
{
    memset(out, 0, sizeof *out);
    sr_status s = check_inputs(freq, n, o, err);
    if (s != SR_OK)
        return s;
    double a, s1, s2;
    s = logls_joint(freq, &psd, 1, n, o, &a, &s1, &s2, err);
    if (s != SR_OK)
        return s;
    out->law = (sr_powerlaw){pow(10.0, a), s1, s2, o->omega1};
    sr_fit_finish_(freq, psd, n, o, out);
    return SR_OK;
}

typedef struct {
    const double *freq;
    const double *const *psd;
    size_t m, n;
    const sr_fit_opts *o;
} sae_ctx;

/* Sum over curves of the weighted SAE; x = (a_0..a_{m-1}, s1, s2). */
static double sae_objective(const gsl_vector *x, void *params)
{
    const sae_ctx *c = params;
    double s1 = gsl_vector_get(x, c->m), s2 = gsl_vector_get(x, c->m + 1), sum = 0.0;
    for (size_t j = 0; j < c->m; j++) {
        sr_powerlaw law = {pow(10.0, gsl_vector_get(x, j)), s1, s2, c->o->omega1};
        sum += sr_fit_wsae(c->freq, c->psd[j], c->n, c->o, &law, NULL);
    }
    return isfinite(sum) ? sum : GSL_POSINF;
}

/* Nelder-Mead from x (in place); restarted once from its result, the usual
 * guard against a simplex collapsed early on a non-smooth (L1) objective. */
static sr_status simplex(sae_ctx *ctx, gsl_vector *x, size_t *iters, sr_error *err)
{
    size_t p = x->size;
    const gsl_multimin_fminimizer_type *T = gsl_multimin_fminimizer_nmsimplex2;
    gsl_multimin_fminimizer *mz = gsl_multimin_fminimizer_alloc(T, p);
    gsl_vector *step = gsl_vector_alloc(p);
    if (!mz || !step) {
        if (mz)
            gsl_multimin_fminimizer_free(mz);
        gsl_vector_free(step);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "simplex workspace");
    }
    gsl_multimin_function fn = {sae_objective, p, ctx};
    size_t total = 0;
    sr_status st = SR_OK;
    for (int pass = 0; pass < 2 && st == SR_OK; pass++) {
        for (size_t j = 0; j < p; j++)
            gsl_vector_set(step, j, j < ctx->m ? STEP_LOGC0 : STEP_S);
        if (gsl_multimin_fminimizer_set(mz, &fn, x, step) != GSL_SUCCESS) {
            st = sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1, "simplex start failed");
            break;
        }
        int status = GSL_CONTINUE;
        size_t it = 0;
        while (status == GSL_CONTINUE && it < ctx->o->max_iter) {
            it++;
            if (gsl_multimin_fminimizer_iterate(mz) != GSL_SUCCESS)
                break;
            status = gsl_multimin_test_size(gsl_multimin_fminimizer_size(mz), ctx->o->tol);
        }
        total += it;
        gsl_vector_memcpy(x, gsl_multimin_fminimizer_x(mz));
    }
    *iters = total;
    gsl_multimin_fminimizer_free(mz);
    gsl_vector_free(step);
    return st;
}

sr_status sr_fit_joint(const double *freq, const double *const *psd, size_t ncurves, size_t n,
                       const sr_fit_opts *o, sr_fit_result *out, sr_error *err)
{
    if (ncurves == 0 || ncurves > MAX_CURVES)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "%zu curves to fit (need 1..%d)",
                            ncurves, MAX_CURVES);
    memset(out, 0, ncurves * sizeof *out);
    sr_status s = check_inputs(freq, n, o, err);
    if (s != SR_OK)
        return s;
    double a[MAX_CURVES], s1, s2;
    s = logls_joint(freq, psd, ncurves, n, o, a, &s1, &s2, err);
    if (s != SR_OK)
        return s;
    gsl_vector *x = gsl_vector_alloc(ncurves + 2);
    if (!x)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "simplex start vector");
    for (size_t j = 0; j < ncurves; j++)
        gsl_vector_set(x, j, a[j]);
    gsl_vector_set(x, ncurves, s1);
    gsl_vector_set(x, ncurves + 1, s2);
    sae_ctx ctx = {freq, psd, ncurves, n, o};
    size_t iters = 0;
    s = simplex(&ctx, x, &iters, err);
    if (s == SR_OK) {
        for (size_t j = 0; j < ncurves; j++) {
            out[j].law = (sr_powerlaw){pow(10.0, gsl_vector_get(x, j)), gsl_vector_get(x, ncurves),
                                       gsl_vector_get(x, ncurves + 1), o->omega1};
            out[j].iterations = iters;
            sr_fit_finish_(freq, psd[j], n, o, &out[j]);
        }
    }
    gsl_vector_free(x);
    return s;
}

sr_status sr_fit_sae(const double *freq, const double *psd, size_t n, const sr_fit_opts *o,
                     sr_fit_result *out, sr_error *err)
{
    return sr_fit_joint(freq, &psd, 1, n, o, out, err);
}

sr_status sr_envelope(const double *const *psd, size_t m, size_t n, double *lower, double *mean,
                      double *upper, sr_error *err)
{
    if (m == 0 || n == 0)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "envelope of %zu spectra of %zu bins", m,
                            n);
    for (size_t i = 0; i < n; i++) {
        double lo = INFINITY, hi = -INFINITY, sum = 0.0;
        for (size_t j = 0; j < m; j++) {
            double v = psd[j][i];
            lo = fmin(lo, v);
            hi = fmax(hi, v);
            sum += v;
        }
        if (lower)
            lower[i] = lo;
        if (upper)
            upper[i] = hi;
        if (mean)
            mean[i] = sum / (double)m;
    }
    return SR_OK;
}

sr_status sr_psd_regrid(const double *f, const double *s, size_t n, const double *fq, size_t nq,
                        double *out, sr_error *err)
{
    if (n < 2)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "regrid needs 2 bins (got %zu)", n);
    for (size_t i = 1; i < n; i++)
        if (!(f[i] > f[i - 1]))
            return sr_error_set(err, SR_E_FORMAT, NULL, -1, -1,
                                "frequency %zu (%g) not above the previous (%g)", i, f[i], f[i - 1]);
    size_t lo = 0;
    for (size_t q = 0; q < nq; q++) {
        double x = fq[q];
        if (!(x >= f[0]) || !(x <= f[n - 1]) || !(x > 0.0)) {
            out[q] = NAN;
            continue;
        }
        while (lo + 2 < n && f[lo + 1] < x)
            lo++;
        while (lo > 0 && f[lo] > x)
            lo--;
        double f0 = f[lo], f1 = f[lo + 1], p0 = s[lo], p1 = s[lo + 1];
        if (f0 > 0.0 && p0 > 0.0 && p1 > 0.0) {
            double v = log(x / f0) / log(f1 / f0);
            out[q] = exp(log(p0) + v * (log(p1) - log(p0)));
        } else {
            out[q] = p0 + (x - f0) / (f1 - f0) * (p1 - p0);
        }
    }
    return SR_OK;
}
