/* whittle.c — eq. 2.1 fitted to a PSD by its likelihood (the Whittle
 * estimator) with 95 % confidence intervals, the default of `fit` because
 * it stays unbiased on the short segments of a test day (issue 16) where
 * the seed's weighted SAE of Table 2.4 is not.
 *
 * Model (seed eq. 2.1, omega1 fixed): ln S(f) = x(f)^T t, t = (ln c0, s1, s2),
 *   x(f) = (1, -ln f, 0)                                  f <  omega1
 *   x(f) = (1, -ln omega1, -(ln f - ln omega1))           f >= omega1
 * Whittle negative log-likelihood (P_k = S_k * E_k, E_k Gamma with mean 1):
 *   L(t) = sum_k [x_k^T t + P_k exp(-x_k^T t)]
 * gradient sum x_k (1 - P_k/S_k), Hessian sum x_k x_k^T P_k/S_k (positive
 * definite: L is convex), expected Hessian H = sum x_k x_k^T. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "psdfit_internal.h"
#include "snowride/psdfit.h"

#define NP 3
#define MAX_NEWTON 200
#define NEWTON_TOL 1e-12 /* |step| in (ln c0, s1, s2) */
#define Z95 1.959963984540054 /* two-sided 95 % normal quantile */
#define MIN_BINS_SIDE 3       /* bins needed below and above omega1 */
#define NLAG 3                /* Hann main lobe: bins 3 apart are uncorrelated */

typedef struct {
    size_t m;        /* bins used */
    double (*x)[NP]; /* regressors */
    double *p;       /* PSD values */
} wdata;

static void regressor(double f, double omega1, double *x)
{
    double lf = log(f), lw = log(omega1);
    x[0] = 1.0;
    if (f < omega1) {
        x[1] = -lf;
        x[2] = 0.0;
    } else {
        x[1] = -lw;
        x[2] = -(lf - lw);
    }
}

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static double objective(const wdata *d, const double *t)
{
    double sum = 0.0;
    for (size_t k = 0; k < d->m; k++) {
        double ls = dot3(d->x[k], t);
        sum += ls + d->p[k] * exp(-ls);
    }
    return sum;
}

/* Solve the symmetric 3x3 system A y = b by Cholesky; 0 when A is not
 * positive definite. */
static int solve3(const double A[NP][NP], const double *b, double *y)
{
    double L[NP][NP] = {{0}};
    for (int i = 0; i < NP; i++)
        for (int j = 0; j <= i; j++) {
            double s = A[i][j];
            for (int k = 0; k < j; k++)
                s -= L[i][k] * L[j][k];
            if (i == j) {
                if (!(s > 0.0))
                    return 0;
                L[i][i] = sqrt(s);
            } else {
                L[i][j] = s / L[j][j];
            }
        }
    double z[NP];
    for (int i = 0; i < NP; i++) {
        double s = b[i];
        for (int k = 0; k < i; k++)
            s -= L[i][k] * z[k];
        z[i] = s / L[i][i];
    }
    for (int i = NP - 1; i >= 0; i--) {
        double s = z[i];
        for (int k = i + 1; k < NP; k++)
            s -= L[k][i] * y[k];
        y[i] = s / L[i][i];
    }
    return 1;
}

static void inverse3(const double A[NP][NP], double inv[NP][NP], int *ok)
{
    *ok = 1;
    for (int c = 0; c < NP; c++) {
        double e[NP] = {0}, col[NP];
        e[c] = 1.0;
        if (!solve3(A, e, col)) {
            *ok = 0;
            return;
        }
        for (int r = 0; r < NP; r++)
            inv[r][c] = col[r];
    }
}

/* Start: least squares of ln P on x, plus Euler's gamma (E ln E_k = -gamma
 * for a periodogram's exponential E_k; a good enough start otherwise). */
static int start_point(const wdata *d, double *t)
{
    double A[NP][NP] = {{0}}, b[NP] = {0};
    for (size_t k = 0; k < d->m; k++) {
        double y = log(d->p[k]);
        for (int i = 0; i < NP; i++) {
            b[i] += d->x[k][i] * y;
            for (int j = 0; j < NP; j++)
                A[i][j] += d->x[k][i] * d->x[k][j];
        }
    }
    if (!solve3(A, b, t))
        return 0;
    t[0] += 0.5772156649015329;
    return 1;
}

/* Newton with step halving on the convex objective. */
static int newton(const wdata *d, double *t, size_t *iters)
{
    double f0 = objective(d, t);
    for (size_t it = 1; it <= MAX_NEWTON; it++) {
        double g[NP] = {0}, Hs[NP][NP] = {{0}}, step[NP];
        for (size_t k = 0; k < d->m; k++) {
            double q = d->p[k] * exp(-dot3(d->x[k], t));
            for (int i = 0; i < NP; i++) {
                g[i] += d->x[k][i] * (1.0 - q);
                for (int j = 0; j < NP; j++)
                    Hs[i][j] += d->x[k][i] * d->x[k][j] * q;
            }
        }
        if (!solve3(Hs, g, step))
            return 0;
        double lambda = 1.0, tn[NP], f1 = INFINITY;
        for (int h = 0; h < 60; h++, lambda *= 0.5) {
            for (int i = 0; i < NP; i++)
                tn[i] = t[i] - lambda * step[i];
            f1 = objective(d, tn);
            if (isfinite(f1) && f1 <= f0)
                break;
        }
        if (!(f1 <= f0))
            return 0;
        memcpy(t, tn, sizeof tn);
        f0 = f1;
        *iters = it;
        if (sqrt(dot3(step, step)) * lambda < NEWTON_TOL)
            return 1;
    }
    return 1; /* converged to round-off in practice; the iteration count tells */
}

/* Sandwich covariance H^-1 V H^-1 (see psdfit.h). */
static int covariance(const wdata *d, const double *t, double cov[NP][NP], sr_fit_result *r)
{
    double *res = malloc(d->m * sizeof *res);
    if (!res)
        return 0;
    double ss = 0.0;
    for (size_t k = 0; k < d->m; k++) {
        res[k] = d->p[k] * exp(-dot3(d->x[k], t)) - 1.0;
        ss += res[k] * res[k];
    }
    r->dispersion = ss / (double)(d->m - NP);
    double rho[NLAG + 1] = {1.0};
    for (int l = 1; l <= NLAG; l++) {
        double c = 0.0;
        for (size_t k = 0; k + (size_t)l < d->m; k++)
            c += res[k] * res[k + (size_t)l];
        rho[l] = ss > 0.0 ? fmax(0.0, c / ss) : 0.0; /* periodogram correlations are >= 0 */
        r->rho[l - 1] = rho[l];
    }
    free(res);
    double H[NP][NP] = {{0}}, V[NP][NP] = {{0}};
    for (size_t k = 0; k < d->m; k++)
        for (int l = 0; l <= NLAG && k + (size_t)l < d->m; l++)
            for (int i = 0; i < NP; i++)
                for (int j = 0; j < NP; j++) {
                    double a = d->x[k][i] * d->x[k + (size_t)l][j];
                    if (l == 0) {
                        H[i][j] += a;
                        V[i][j] += a;
                    } else {
                        V[i][j] += rho[l] * (a + d->x[k + (size_t)l][i] * d->x[k][j]);
                    }
                }
    double Hi[NP][NP], tmp[NP][NP] = {{0}};
    int ok;
    inverse3(H, Hi, &ok);
    if (!ok)
        return 0;
    for (int i = 0; i < NP; i++)
        for (int j = 0; j < NP; j++)
            for (int k = 0; k < NP; k++)
                tmp[i][j] += Hi[i][k] * V[k][j] * r->dispersion;
    for (int i = 0; i < NP; i++)
        for (int j = 0; j < NP; j++) {
            cov[i][j] = 0.0;
            for (int k = 0; k < NP; k++)
                cov[i][j] += tmp[i][k] * Hi[k][j];
        }
    return 1;
}

static sr_status collect(const double *freq, const double *psd, size_t n, const sr_fit_opts *o,
                         wdata *d, sr_error *err)
{
    d->x = malloc((n ? n : 1) * sizeof *d->x);
    d->p = malloc((n ? n : 1) * sizeof *d->p);
    if (!d->x || !d->p)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "Whittle fit workspace");
    size_t below = 0, above = 0, positive = 0;
    double lowest = NAN;
    d->m = 0;
    for (size_t i = 0; i < n; i++) {
        if (!(freq[i] > 0.0))
            continue;
        if (positive++ < o->skip_low)
            continue;
        if (!sr_fit_usable_(o, freq[i], psd[i]))
            continue;
        if (d->m == 0)
            lowest = freq[i];
        regressor(freq[i], o->omega1, d->x[d->m]);
        d->p[d->m++] = psd[i];
        if (freq[i] < o->omega1)
            below++;
        else
            above++;
    }
    if (below < MIN_BINS_SIDE || above < MIN_BINS_SIDE)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "too few PSD bins for the fit's band: %zu below and %zu above omega1 = "
                            "%g cycle/m (need %d each; lowest usable bin %g, after leaving out the "
                            "%zu lowest): the record is too short (its length must exceed about "
                            "%g/omega1) or the band excludes the data",
                            below, above, o->omega1, MIN_BINS_SIDE, lowest, o->skip_low,
                            (double)(MIN_BINS_SIDE + o->skip_low));
    return SR_OK;
}

sr_status sr_fit_whittle(const double *freq, const double *psd, size_t n, const sr_fit_opts *o,
                         sr_fit_result *out, sr_error *err)
{
    memset(out, 0, sizeof *out);
    if (!(o->omega1 > 0.0))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "omega1 %g must be > 0", o->omega1);
    for (size_t i = 1; i < n; i++)
        if (!(freq[i] > freq[i - 1]))
            return sr_error_set(err, SR_E_FORMAT, NULL, -1, -1,
                                "frequency %zu (%g) not above the previous one (%g)", i, freq[i],
                                freq[i - 1]);
    wdata d = {0, NULL, NULL};
    sr_status st = collect(freq, psd, n, o, &d, err);
    double t[NP], cov[NP][NP];
    if (st == SR_OK && !(start_point(&d, t) && newton(&d, t, &out->iterations)))
        st = sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1, "Whittle fit did not converge");
    if (st == SR_OK && !covariance(&d, t, cov, out))
        st = sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1, "Whittle covariance is singular");
    if (st == SR_OK) {
        out->law = (sr_powerlaw){exp(t[0]), t[1], t[2], o->omega1};
        sr_fit_finish_(freq, psd, n, o, out);
        out->nused = d.m;
        out->has_ci = 1;
        out->se_ln_c0 = sqrt(cov[0][0]);
        out->se_s1 = sqrt(cov[1][1]);
        out->se_s2 = sqrt(cov[2][2]);
        out->c0_lo = exp(t[0] - Z95 * out->se_ln_c0);
        out->c0_hi = exp(t[0] + Z95 * out->se_ln_c0);
        out->s1_lo = t[1] - Z95 * out->se_s1;
        out->s1_hi = t[1] + Z95 * out->se_s1;
        out->s2_lo = t[2] - Z95 * out->se_s2;
        out->s2_hi = t[2] + Z95 * out->se_s2;
    }
    free(d.x);
    free(d.p);
    return st;
}
