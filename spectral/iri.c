/* iri.c — the International Roughness Index (see iri.h; ASTM E1926-08).
 *
 * Quarter car per unit sprung mass, input the profile elevation y:
 *   zs'' = -c (zs' - zu') - k2 (zs - zu)
 *   mu zu'' = c (zs' - zu') + k2 (zs - zu) - k1 (zu - y)
 * The system is linear and time-invariant, so the time derivatives of its
 * states, w = (zs', zs'', zu', zu''), obey the same equations with y' as the
 * input: w' = A w + B y'. With the smoothed profile linear between samples,
 * y' = v*s_i is constant over interval i (s_i the slope), and the exact
 * step is w_{i+1} = S w_i + P v s_i, S = exp(A dt), P = A^-1 (S - I) B,
 * dt = dx/v (the standard's state-transition method). RS_i = |w1 - w3|/v. */
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/iri.h"

static void system_matrices(double A[4][4], double B[4])
{
    const double k1 = SR_IRI_K1, k2 = SR_IRI_K2, c = SR_IRI_C, mu = SR_IRI_MU;
    double a[4][4] = {{0, 1, 0, 0},
                      {-k2, -c, k2, c},
                      {0, 0, 0, 1},
                      {k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu}};
    memcpy(A, a, sizeof a);
    B[0] = B[1] = B[2] = 0.0;
    B[3] = k1 / mu;
}

/* S = exp(A dt) (GSL), P = A^-1 (S - I) B (LU solve). */
static int transition(double dt, double S[4][4], double P[4])
{
    double A[4][4], B[4];
    system_matrices(A, B);
    gsl_matrix *Ad = gsl_matrix_alloc(4, 4), *E = gsl_matrix_alloc(4, 4), *LU = gsl_matrix_alloc(4, 4);
    gsl_vector *rhs = gsl_vector_alloc(4), *sol = gsl_vector_alloc(4);
    gsl_permutation *perm = gsl_permutation_alloc(4);
    int ok = Ad && E && LU && rhs && sol && perm, sign;
    if (ok) {
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                gsl_matrix_set(Ad, i, j, A[i][j] * dt);
                gsl_matrix_set(LU, i, j, A[i][j]);
            }
        ok = gsl_linalg_exponential_ss(Ad, E, GSL_PREC_DOUBLE) == GSL_SUCCESS;
    }
    if (ok) {
        for (int i = 0; i < 4; i++) {
            double r = 0.0;
            for (int j = 0; j < 4; j++) {
                S[i][j] = gsl_matrix_get(E, i, j);
                r += (S[i][j] - (i == j)) * B[j];
            }
            gsl_vector_set(rhs, i, r);
        }
        ok = gsl_linalg_LU_decomp(LU, perm, &sign) == GSL_SUCCESS &&
             gsl_linalg_LU_solve(LU, perm, rhs, sol) == GSL_SUCCESS;
    }
    if (ok)
        for (int i = 0; i < 4; i++)
            P[i] = gsl_vector_get(sol, i);
    gsl_matrix_free(Ad);
    gsl_matrix_free(E);
    gsl_matrix_free(LU);
    gsl_vector_free(rhs);
    gsl_vector_free(sol);
    gsl_permutation_free(perm);
    return ok;
}

sr_status sr_iri_rectified_slope(const double *z, size_t n, double x0, double dx, sr_iri_rs *out,
                                 sr_error *err)
{
    memset(out, 0, sizeof *out);
    if (!(dx > 0.0) || !isfinite(dx))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "IRI: spacing %g must be > 0", dx);
    if (dx > SR_IRI_BASE + 1e-9)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "IRI: spacing %g m is coarser than the standard's 250 mm (ASTM E1926 "
                            "needs dx <= 0.25 m)", dx);
    /* Moving average over k samples = slopes over k intervals. */
    size_t k = (size_t)fmax(1.0, floor(SR_IRI_BASE / dx + 0.5));
    size_t i11 = (size_t)floor(SR_IRI_INIT / dx + 0.5);
    if (n < i11 + k + 1)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "IRI: a profile of %.4g m is shorter than the standard's 11 m start "
                            "plus the 250 mm average", dx * (double)(n ? n - 1 : 0));
    for (size_t i = 0; i < n; i++)
        if (!isfinite(z[i]))
            return sr_error_set(err, SR_E_NUMERIC, NULL, (int64_t)i, -1, "IRI: sample %zu is not finite", i);
    double S[4][4], P[4];
    if (!transition(dx / SR_IRI_SPEED, S, P))
        return sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1, "IRI: state-transition matrix failed");
    size_t m = n - k; /* slopes s_i = (z[i+k] - z[i]) / (k dx), i < m */
    out->rs = malloc(m * sizeof *out->rs);
    if (!out->rs)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "IRI: %zu slopes", m);
    const double v = SR_IRI_SPEED, kd = (double)k * dx;
    double s11 = (z[i11] - z[0]) / ((double)i11 * dx); /* E1926: slope over the first 11 m */
    double w[4] = {v * s11, 0.0, v * s11, 0.0};
    for (size_t i = 0; i < m; i++) {
        double u = v * (z[i + k] - z[i]) / kd, wn[4];
        for (int r = 0; r < 4; r++)
            wn[r] = S[r][0] * w[0] + S[r][1] * w[1] + S[r][2] * w[2] + S[r][3] * w[3] + P[r] * u;
        memcpy(w, wn, sizeof w);
        out->rs[i] = fabs(w[0] - w[2]) / v;
    }
    out->n = m;
    out->dx = dx;
    /* Slope interval i spans the smoothed samples i..i+1, centred on the
     * moving average's middle: its end sits at x0 + (i + 1 + (k-1)/2) dx. */
    out->x0 = x0 + (1.0 + 0.5 * (double)(k - 1)) * dx;
    return SR_OK;
}

void sr_iri_rs_free(sr_iri_rs *r)
{
    if (!r)
        return;
    free(r->rs);
    memset(r, 0, sizeof *r);
}

double sr_iri_over(const sr_iri_rs *r, double from, double to, size_t *count)
{
    double sum = 0.0;
    size_t c = 0;
    for (size_t i = 0; i < r->n; i++) {
        double x = r->x0 + r->dx * (double)i;
        if (x >= from && x < to) {
            sum += r->rs[i];
            c++;
        }
    }
    if (count)
        *count = c;
    return c ? 1000.0 * sum / (double)c : NAN;
}
