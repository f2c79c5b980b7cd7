/* doe_fit.c — least-squares response surfaces and the statistics Design-Expert
 * reported for the seed (section 5.3: P-values and beta coefficients of Table
 * 5.2; R^2, adjusted R^2 and predicted R^2 of section 5.3.3, "0.9885 (adjusted
 * R^2 of 0.9678 and prediction R^2 of 0.7970)").
 *
 * Coefficients by gsl_multifit_linear on the coded model matrix. Statistics
 * (Montgomery, Design and Analysis of Experiments, ch. 10): sigma^2 = SSE/(n-p);
 * se_j = sigma sqrt([(X'X)^-1]_jj); t_j = b_j/se_j, P = 2 Q_t(|t_j|; n-p);
 * R^2 = 1 - SSE/SST; adjusted R^2 = 1 - (SSE/(n-p))/(SST/(n-1)); PRESS =
 * sum (e_i/(1-h_ii))^2 with h_ii the hat-matrix diagonal x_i'(X'X)^-1 x_i;
 * predicted R^2 = 1 - PRESS/SST. */
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_sf_gamma.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe.h"

/* A model column whose residual, after projection on the earlier columns,
 * keeps less than this fraction of its norm is a linear combination of them
 * (aliased in this design) and is dropped. Orthogonal designs give exact
 * zeros; 1e-9 leaves room for rounding in the Gram-Schmidt sweep. */
#define ALIAS_TOL 1e-9
/* A hat-matrix diagonal this close to 1 is a point the model interpolates:
 * its deleted residual is undefined and PRESS is reported as NaN. */
#define HAT_ONE_TOL 1e-10

void sr_doe_fit_free(sr_doe_fit *f)
{
    if (!f)
        return;
    free(f->terms);
    free(f->aliased);
    free(f->b);
    free(f->se);
    free(f->t);
    free(f->pval);
    free(f->beta);
    free(f->resid);
    free(f->hat);
    free(f->xtx_inv);
    free(f->nat_terms);
    free(f->nat_b);
    memset(f, 0, sizeof *f);
}

/* Add coef * prod_j xi_j^m_j to the natural-unit polynomial. */
static sr_status nat_add(sr_doe_fit *f, const sr_doe_term *m, double coef, size_t *cap)
{
    for (size_t i = 0; i < f->nnat; i++)
        if (!memcmp(f->nat_terms[i].e, m->e, sizeof m->e)) {
            f->nat_b[i] += coef;
            return SR_OK;
        }
    if (f->nnat == *cap) {
        size_t nc = *cap ? 2 * *cap : 32;
        sr_doe_term *t = realloc(f->nat_terms, nc * sizeof *t);
        if (!t)
            return SR_E_NOMEM;
        f->nat_terms = t;
        double *b = realloc(f->nat_b, nc * sizeof *b);
        if (!b)
            return SR_E_NOMEM;
        f->nat_b = b;
        *cap = nc;
    }
    f->nat_terms[f->nnat] = *m;
    f->nat_b[f->nnat++] = coef;
    return SR_OK;
}

/* Expand b * prod_j x_j^e_j with x_j = a_j xi_j + c_j (eq. 5.1 inverted:
 * a_j = 1/h_j, c_j = -centre_j/h_j) by the binomial theorem, factor by factor. */
static sr_status nat_expand(sr_doe_fit *f, const sr_doe_term *t, double b, const double *a,
                            const double *c, size_t j, sr_doe_term *m, size_t *cap)
{
    while (j < f->k && t->e[j] == 0)
        j++;
    if (j == f->k)
        return nat_add(f, m, b, cap);
    int e = t->e[j];
    for (int r = 0; r <= e; r++) {
        double w = gsl_sf_choose((unsigned)e, (unsigned)r) * pow(a[j], r) * pow(c[j], e - r);
        m->e[j] = (uint8_t)r;
        sr_status s = nat_expand(f, t, b * w, a, c, j + 1, m, cap);
        if (s)
            return s;
    }
    m->e[j] = 0;
    return SR_OK;
}

static sr_status natural_coefficients(sr_doe_fit *f, const sr_doe_factors *fs)
{
    double a[SR_DOE_MAX_FACTORS], c[SR_DOE_MAX_FACTORS];
    for (size_t j = 0; j < f->k; j++) {
        double centre = 0.5 * (fs->f[j].high + fs->f[j].low);
        double half = 0.5 * (fs->f[j].high - fs->f[j].low);
        a[j] = 1.0 / half;
        c[j] = -centre / half;
    }
    size_t cap = 0;
    for (size_t i = 0; i < f->p; i++) {
        sr_doe_term m;
        memset(&m, 0, sizeof m);
        sr_status s = nat_expand(f, &f->terms[i], f->b[i], a, c, 0, &m, &cap);
        if (s)
            return s;
    }
    return SR_OK;
}

static double column_std(const gsl_matrix *X, size_t j)
{
    size_t n = X->size1;
    double mean = 0, ss = 0;
    for (size_t i = 0; i < n; i++)
        mean += gsl_matrix_get(X, i, j);
    mean /= (double)n;
    for (size_t i = 0; i < n; i++) {
        double v = gsl_matrix_get(X, i, j) - mean;
        ss += v * v;
    }
    return n > 1 ? sqrt(ss / (double)(n - 1)) : 0.0;
}

/* Keep the columns of Xall that are independent of the earlier ones
 * (modified Gram-Schmidt, orthonormal basis in Q): Design-Expert's "aliased
 * terms". Kept terms go to f->terms and their column numbers to keep;
 * returns how many were kept. */
static size_t independent_columns(const gsl_matrix *Xall, gsl_matrix *Q, size_t n, size_t nt,
                                  const sr_doe_term *all, sr_doe_fit *f, size_t *keep)
{
    size_t p = 0;
    for (size_t t = 0; t < nt; t++) {
        gsl_vector_view q = gsl_matrix_column(Q, p);
        gsl_vector_const_view col = gsl_matrix_const_column(Xall, t);
        gsl_vector_memcpy(&q.vector, &col.vector);
        double norm0 = gsl_blas_dnrm2(&q.vector);
        for (size_t u = 0; u < p; u++) {
            gsl_vector_view qu = gsl_matrix_column(Q, u);
            double dot;
            gsl_blas_ddot(&qu.vector, &q.vector, &dot);
            gsl_blas_daxpy(-dot, &qu.vector, &q.vector);
        }
        double norm = gsl_blas_dnrm2(&q.vector);
        if (norm0 == 0 || norm <= ALIAS_TOL * norm0 || p == n) {
            f->aliased[f->naliased++] = all[t];
            continue;
        }
        gsl_vector_scale(&q.vector, 1.0 / norm);
        f->terms[p] = all[t];
        keep[p++] = t;
    }
    return p;
}

/* Residuals, leverages h_ii = x_i' (X'X)^-1 x_i, and the fit's summary:
 * SSE, SST, PRESS (leave-one-out residuals e/(1-h)), R^2, adjusted and
 * predicted R^2, sigma. */
static void residual_statistics(sr_doe_fit *f, const gsl_matrix *X, const gsl_vector *yv, size_t n, size_t p)
{
    double ymean = 0;
    for (size_t i = 0; i < n; i++)
        ymean += gsl_vector_get(yv, i);
    ymean /= (double)n;
    f->ymean = ymean;
    double sse = 0, sst = 0, press = 0;
    bool press_ok = true;
    for (size_t i = 0; i < n; i++) {
        double yhat = 0, h = 0;
        for (size_t a = 0; a < p; a++) {
            double xa = gsl_matrix_get(X, i, a);
            yhat += xa * f->b[a];
            for (size_t b2 = 0; b2 < p; b2++)
                h += xa * f->xtx_inv[a * p + b2] * gsl_matrix_get(X, i, b2);
        }
        double e = gsl_vector_get(yv, i) - yhat, dy = gsl_vector_get(yv, i) - ymean;
        f->resid[i] = e;
        f->hat[i] = h;
        sse += e * e;
        sst += dy * dy;
        if (1.0 - h < HAT_ONE_TOL)
            press_ok = false;
        else
            press += (e / (1.0 - h)) * (e / (1.0 - h));
    }
    f->sse = sse;
    f->sst = sst;
    f->press = press_ok ? press : NAN;
    f->r2 = sst > 0 ? 1.0 - sse / sst : NAN;
    f->r2adj = (sst > 0 && f->dof > 0)
                   ? 1.0 - (sse / (double)f->dof) / (sst / (double)(n - 1))
                   : NAN;
    f->r2pred = (sst > 0 && press_ok) ? 1.0 - press / sst : NAN;
    f->sigma = f->dof > 0 ? sqrt(sse / (double)f->dof) : NAN;
}

/* Per term: standard error sigma sqrt((X'X)^-1_aa), t, two-sided p from
 * Student's t on the residual dof, and the standardised coefficient. */
static void term_statistics(sr_doe_fit *f, const gsl_matrix *X, size_t n, size_t p)
{
    double sy = sqrt(f->sst / (double)(n - 1));
    for (size_t a = 0; a < p; a++) {
        double se = f->sigma * sqrt(f->xtx_inv[a * p + a]);
        f->se[a] = se;
        if (f->dof == 0) {
            f->t[a] = f->pval[a] = NAN;
        } else if (se > 0) {
            f->t[a] = f->b[a] / se;
            f->pval[a] = 2.0 * gsl_cdf_tdist_Q(fabs(f->t[a]), (double)f->dof);
        } else {
            /* an exact fit: the effect is certain unless it is zero */
            f->t[a] = f->b[a] == 0 ? 0 : copysign(INFINITY, f->b[a]);
            f->pval[a] = f->b[a] == 0 ? 1.0 : 0.0;
        }
        f->beta[a] = sy > 0 ? f->b[a] * column_std(X, a) / sy : NAN;
    }
}

sr_status sr_doe_fit_model(const sr_doe_design *d, const double *y, sr_doe_model_kind m,
                           const sr_doe_factors *fs, sr_doe_fit *f, sr_error *err)
{
    memset(f, 0, sizeof *f);
    f->model = m;
    f->k = d->k;
    size_t k = d->k, nt = 0;
    sr_doe_term *all = NULL;
    sr_status s = sr_doe_model_terms(m, k, &all, &nt, err);
    if (s)
        return s;
    size_t n = 0;
    for (size_t i = 0; i < d->n; i++)
        n += isfinite(y[i]) ? 1 : 0;
    if (n < 2) {
        free(all);
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "only %zu of %zu runs have a response: nothing to fit", n, d->n);
    }
    f->n = n;
    gsl_matrix *Xall = gsl_matrix_alloc(n, nt), *Q = gsl_matrix_alloc(n, nt);
    gsl_vector *yv = gsl_vector_alloc(n);
    size_t *keep = malloc(nt * sizeof *keep);
    f->terms = calloc(nt, sizeof *f->terms);
    f->aliased = calloc(nt, sizeof *f->aliased);
    if (!Xall || !Q || !yv || !keep || !f->terms || !f->aliased) {
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "model matrix %zu x %zu", n, nt);
        goto done;
    }
    for (size_t i = 0, r = 0; i < d->n; i++) {
        if (!isfinite(y[i]))
            continue;
        for (size_t t = 0; t < nt; t++)
            gsl_matrix_set(Xall, r, t, sr_doe_term_eval(&all[t], k, d->x + i * k));
        gsl_vector_set(yv, r++, y[i]);
    }
    size_t p = independent_columns(Xall, Q, n, nt, all, f, keep);
    f->p = p;
    f->dof = n - p;
    f->b = calloc(p, sizeof *f->b);
    f->se = calloc(p, sizeof *f->se);
    f->t = calloc(p, sizeof *f->t);
    f->pval = calloc(p, sizeof *f->pval);
    f->beta = calloc(p, sizeof *f->beta);
    f->resid = calloc(n, sizeof *f->resid);
    f->hat = calloc(n, sizeof *f->hat);
    f->xtx_inv = calloc(p * p, sizeof *f->xtx_inv);
    if (!f->b || !f->se || !f->t || !f->pval || !f->beta || !f->resid || !f->hat || !f->xtx_inv) {
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "fit of %zu terms", p);
        goto done;
    }
    {
        gsl_matrix *X = gsl_matrix_alloc(n, p), *cov = gsl_matrix_alloc(p, p),
                   *A = gsl_matrix_alloc(p, p);
        gsl_vector *c = gsl_vector_alloc(p);
        gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc(n, p);
        if (!X || !cov || !A || !c || !w) {
            s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "fit workspace");
        } else {
            for (size_t t = 0; t < p; t++) {
                gsl_vector_const_view col = gsl_matrix_const_column(Xall, keep[t]);
                gsl_matrix_set_col(X, t, &col.vector);
            }
            double chisq;
            int g = gsl_multifit_linear(X, yv, c, cov, &chisq, w);
            /* (X'X)^-1 by Cholesky: X has full column rank by construction. */
            gsl_blas_dgemm(CblasTrans, CblasNoTrans, 1.0, X, X, 0.0, A);
            if (!g)
                g = gsl_linalg_cholesky_decomp1(A);
            if (!g)
                g = gsl_linalg_cholesky_invert(A);
            if (g) {
                s = sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1,
                                 "least-squares fit of the %s model failed: %s",
                                 sr_doe_model_name(m), gsl_strerror(g));
            } else {
                for (size_t a = 0; a < p; a++) {
                    f->b[a] = gsl_vector_get(c, a);
                    for (size_t b2 = 0; b2 < p; b2++)
                        f->xtx_inv[a * p + b2] = gsl_matrix_get(A, a, b2);
                }
                residual_statistics(f, X, yv, n, p);
                term_statistics(f, X, n, p);
                if (fs && natural_coefficients(f, fs))
                    s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "natural coefficients");
            }
        }
        gsl_matrix_free(X);
        gsl_matrix_free(cov);
        gsl_matrix_free(A);
        gsl_vector_free(c);
        if (w)
            gsl_multifit_linear_free(w);
    }
done:
    gsl_matrix_free(Xall);
    gsl_matrix_free(Q);
    gsl_vector_free(yv);
    free(keep);
    free(all);
    if (s)
        sr_doe_fit_free(f);
    return s;
}

double sr_doe_predict(const sr_doe_fit *f, const double *x, double *se)
{
    double xt[4096], yhat = 0;
    size_t p = f->p < 4096 ? f->p : 4096;
    for (size_t a = 0; a < p; a++) {
        xt[a] = sr_doe_term_eval(&f->terms[a], f->k, x);
        yhat += xt[a] * f->b[a];
    }
    if (se) {
        double q = 0;
        for (size_t a = 0; a < p; a++)
            for (size_t b = 0; b < p; b++)
                q += xt[a] * f->xtx_inv[a * f->p + b] * xt[b];
        *se = f->sigma * sqrt(q);
    }
    return yhat;
}
