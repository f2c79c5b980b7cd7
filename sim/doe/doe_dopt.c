/* doe_dopt.c — D-optimal designs by point exchange (Fedorov 1972; Atkinson,
 * Donev & Tobias, Optimum Experimental Designs, ch. 12), the design of the
 * seed's Phase 1 refinement ("D-optimal design and involving 4 levels per
 * factor and 64 runs", section 5.3.2) and of Fig. 5.6.
 *
 * Swapping design point x_i for candidate x_j multiplies det(M), M = X'X, by
 *   Delta = 1 + d(x_j) - d(x_i) - [d(x_i) d(x_j) - d(x_i, x_j)^2],
 * d(u, v) = f(u)' M^-1 f(v), d(u) = d(u, u). Each pass applies the best swap
 * while Delta > 1 + EXCHANGE_GAIN. */
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe.h"

/* A swap must grow det(X'X) by more than this relative amount to count: it
 * stops the exchange on rounding-level gains. */
#define EXCHANGE_GAIN 1e-9
/* The random start may be singular; a ridge of this size times n keeps M
 * invertible until exchanges reach a non-singular design. */
#define RIDGE 1e-6
#define MAX_PASSES 10000

/* log det and inverse of M = F_d' F_d + ridge I by Cholesky; false if not
 * positive definite. */
static bool moment_inverse(const double *F, size_t p, const size_t *rows, size_t n, double ridge,
                           gsl_matrix *M, double *logdet)
{
    gsl_matrix_set_zero(M);
    for (size_t r = 0; r < n; r++) {
        const double *f = F + rows[r] * p;
        for (size_t a = 0; a < p; a++)
            for (size_t b = 0; b <= a; b++)
                *gsl_matrix_ptr(M, a, b) += f[a] * f[b];
    }
    for (size_t a = 0; a < p; a++) {
        *gsl_matrix_ptr(M, a, a) += ridge;
        for (size_t b = 0; b < a; b++)
            gsl_matrix_set(M, b, a, gsl_matrix_get(M, a, b));
    }
    if (gsl_linalg_cholesky_decomp1(M))
        return false;
    double ld = 0;
    for (size_t a = 0; a < p; a++)
        ld += 2.0 * log(gsl_matrix_get(M, a, a));
    *logdet = ld;
    return gsl_linalg_cholesky_invert(M) == 0;
}

static sr_status model_rows(const double *pts, size_t np, size_t k, sr_doe_model_kind m,
                            double **F, size_t *p, sr_error *err)
{
    sr_doe_term *t;
    size_t nt;
    sr_status s = sr_doe_model_terms(m, k, &t, &nt, err);
    if (s)
        return s;
    *F = malloc(np * nt * sizeof **F);
    if (!*F) {
        free(t);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "model rows");
    }
    for (size_t i = 0; i < np; i++)
        for (size_t a = 0; a < nt; a++)
            (*F)[i * nt + a] = sr_doe_term_eval(&t[a], k, pts + i * k);
    free(t);
    *p = nt;
    return SR_OK;
}

double sr_doe_logdet(const sr_doe_design *d, sr_doe_model_kind m)
{
    double *F, ld = -INFINITY;
    size_t p;
    if (model_rows(d->x, d->n, d->k, m, &F, &p, NULL))
        return NAN;
    size_t *rows = malloc(d->n * sizeof *rows);
    gsl_matrix *M = gsl_matrix_alloc(p, p);
    if (rows && M) {
        for (size_t i = 0; i < d->n; i++)
            rows[i] = i;
        if (!moment_inverse(F, p, rows, d->n, 0.0, M, &ld))
            ld = -INFINITY;
    }
    free(rows);
    gsl_matrix_free(M);
    free(F);
    return ld;
}

sr_status sr_doe_dopt(const double *cand, size_t ncand, size_t k, sr_doe_model_kind m, size_t n,
                      unsigned long seed, sr_doe_design *d, sr_error *err)
{
    double *F = NULL;
    size_t p = 0;
    sr_status s = model_rows(cand, ncand, k, m, &F, &p, err);
    if (s)
        return s;
    if (n < p) {
        free(F);
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "a D-optimal design for the %s model in %zu factors needs at least "
                            "%zu runs (got %zu)",
                            sr_doe_model_name(m), k, p, n);
    }
    size_t *rows = malloc(n * sizeof *rows);
    double *G = malloc(ncand * p * sizeof *G), *dv = malloc(ncand * sizeof *dv);
    gsl_matrix *M = gsl_matrix_alloc(p, p);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!rows || !G || !dv || !M || !rng) {
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "D-optimal search");
        goto done;
    }
    gsl_rng_set(rng, seed);
    for (size_t i = 0; i < n; i++)
        rows[i] = gsl_rng_uniform_int(rng, ncand);
    double ridge = RIDGE * (double)n, logdet = 0;
    for (int pass = 0; pass < MAX_PASSES; pass++) {
        if (!moment_inverse(F, p, rows, n, ridge, M, &logdet)) {
            s = sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1, "D-optimal: moment matrix singular");
            goto done;
        }
        /* G = F M^-1, dv = diag(F M^-1 F') */
        for (size_t j = 0; j < ncand; j++) {
            const double *f = F + j * p;
            double dd = 0;
            for (size_t a = 0; a < p; a++) {
                double g = 0;
                for (size_t b = 0; b < p; b++)
                    g += gsl_matrix_get(M, a, b) * f[b];
                G[j * p + a] = g;
                dd += g * f[a];
            }
            dv[j] = dd;
        }
        double best = 1.0 + EXCHANGE_GAIN;
        size_t bi = n, bj = 0;
        for (size_t i = 0; i < n; i++) {
            size_t ci = rows[i];
            const double *gi = G + ci * p;
            for (size_t j = 0; j < ncand; j++) {
                if (j == ci)
                    continue;
                const double *fj = F + j * p;
                double dij = 0;
                for (size_t a = 0; a < p; a++)
                    dij += gi[a] * fj[a];
                double delta = 1.0 + dv[j] - dv[ci] - (dv[ci] * dv[j] - dij * dij);
                if (delta > best) {
                    best = delta;
                    bi = i;
                    bj = j;
                }
            }
        }
        if (bi == n) {
            if (ridge > 0) { /* converged on the ridged criterion: polish without it */
                ridge = 0;
                double ld;
                if (moment_inverse(F, p, rows, n, 0.0, M, &ld))
                    continue;
                s = sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1,
                                 "D-optimal: no non-singular %zu-run design found for the %s "
                                 "model in these candidates",
                                 n, sr_doe_model_name(m));
                goto done;
            }
            break;
        }
        rows[bi] = bj;
    }
    if ((s = sr_doe_design_alloc(d, n, k, err)))
        goto done;
    for (size_t i = 0; i < n; i++)
        memcpy(d->x + i * k, cand + rows[i] * k, k * sizeof *d->x);
    snprintf(d->name, sizeof d->name, "D-optimal (%s model, %zu runs)", sr_doe_model_name(m), n);
done:
    free(F);
    free(rows);
    free(G);
    free(dv);
    gsl_matrix_free(M);
    gsl_rng_free(rng);
    return s;
}
