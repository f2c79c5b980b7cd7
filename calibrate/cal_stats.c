/* cal_stats.c — what the fit can say about each parameter: the covariance
 * s^2 (J^T J)^-1 of the linearised weighted least-squares problem at the
 * estimate (Seber & Wild, Nonlinear Regression, §5.1), s^2 = max(1,
 * chi2/(n-p)) so that model error the noise weights do not cover widens the
 * intervals instead of hiding in them (and a fit better than its weights
 * does not narrow them); 95 % intervals with Student's t on n-p degrees of
 * freedom, or the segment-clustered sandwich's when wider (cluster_var); the
 * correlation matrix; and the identifiability checks:
 *
 *   - a Jacobian column of zero (no residual moves the parameter);
 *   - a near-singular Jacobian: the columns, scaled to unit length, have a
 *     singular value below NEAR_SINGULAR of the largest, and the parameter
 *     takes part in that direction (|V_jk| > PART);
 *   - an interval wider than the bounds;
 *   - an estimate on a bound (within AT_BOUND of the width): the data would
 *     take it beyond, and the transformation's flat end makes any interval
 *     computed there meaningless (a tiny dx/du turns noise into a steep
 *     column).
 *
 * The SVD of the column-scaled Jacobian (GSL one-sided Jacobi) gives the
 * covariance as D^-1 V S^-2 V^T D^-1; a singular value of exactly zero
 * makes the variances it touches infinite. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_linalg.h>

#include "cal_internal.h"

#define NEAR_SINGULAR 1e-4
#define PART 0.3
#define AT_BOUND 1e-3

static void flag(sr_cal_param *p, const char *why)
{
    if (p->identifiable) {
        p->identifiable = false;
        snprintf(p->note, sizeof p->note, "%s", why);
    }
}

/* Near-singular directions: name the partners. */
static void singular_flags(sr_cal_problem *c, const gsl_matrix *V, const gsl_vector *S)
{
    size_t np = c->np;
    double smax = gsl_vector_get(S, 0);
    for (size_t k = 0; k < np; k++) {
        if (gsl_vector_get(S, k) >= NEAR_SINGULAR * smax)
            continue;
        for (size_t j = 0; j < np; j++) {
            if (fabs(gsl_matrix_get(V, j, k)) <= PART)
                continue;
            char why[200];
            int len = snprintf(why, sizeof why, "near-singular Jacobian: moves the residuals "
                                                "like");
            for (size_t m = 0; m < np && len < (int)sizeof why - 40; m++)
                if (m != j && fabs(gsl_matrix_get(V, m, k)) > PART)
                    len += snprintf(why + len, sizeof why - (size_t)len, " %s", c->p[m].path);
            if (len == (int)strlen("near-singular Jacobian: moves the residuals like"))
                snprintf(why, sizeof why, "near-singular Jacobian: the data barely move it");
            flag(&c->p[j], why);
        }
    }
}

/* The cluster-robust ("sandwich") variances of the estimate, clustered by
 * segment (Liang & Zeger 1986; Cameron & Miller 2015 §VI): the runs over
 * one segment share its rebuilt profile, whose error against the ground is
 * a model error the noise weights do not see and which does not average
 * out within the segment. With P = (J^T J)^-1 and g_s = sum over the
 * segment's residuals of J_i r_i,
 *     V = G/(G-1) P (sum_s g_s g_s^T) P,
 * with Student's t on G-1 degrees of freedom for the interval (few
 * clusters). Returns G (0 when there are fewer than MIN_CLUSTERS
 * segments: the noise covariance alone is used then). */
#define MIN_CLUSTERS 4
static size_t cluster_var(const sr_cal_problem *c, const double *J,
                          double P[SR_CAL_MAX_PARAMS][SR_CAL_MAX_PARAMS], double *var)
{
    size_t np = c->np, G = 0;
    const char *seg[SR_CAL_MAX_RUNS];
    for (size_t k = 0; k < c->nruns; k++) {
        size_t q = 0;
        while (q < G && strcmp(seg[q], c->runs[k].segment))
            q++;
        if (q == G)
            seg[G++] = c->runs[k].segment;
    }
    if (G < MIN_CLUSTERS || !c->r_end)
        return 0;
    double B[SR_CAL_MAX_PARAMS][SR_CAL_MAX_PARAMS] = {{0}};
    for (size_t q = 0; q < G; q++) {
        double g[SR_CAL_MAX_PARAMS] = {0};
        for (size_t i = 0; i < c->nres; i++)
            if (!strcmp(c->runs[c->res[i].run].segment, seg[q]))
                for (size_t a = 0; a < np; a++)
                    g[a] += J[i * np + a] * c->r_end[i];
        for (size_t a = 0; a < np; a++)
            for (size_t b = 0; b < np; b++)
                B[a][b] += g[a] * g[b];
    }
    for (size_t a = 0; a < np; a++) {
        double v = 0;
        for (size_t m = 0; m < np; m++)
            for (size_t k = 0; k < np; k++)
                v += P[a][m] * B[m][k] * P[k][a];
        var[a] = v * (double)G / (double)(G - 1);
    }
    return G;
}

void sr_cal_statistics(sr_cal_problem *c, const double *J, double chi2)
{
    size_t n = c->nres, np = c->np;
    double dof = (double)(n - np);
    /* s^2 widens the intervals for misfit beyond the noise weights, never
     * narrows them below the noise */
    double s2 = dof > 0 ? fmax(1.0, chi2 / dof) : NAN;
    double t = dof > 0 ? gsl_cdf_tdist_Pinv(0.975, dof) : NAN;
    gsl_matrix *A = gsl_matrix_alloc(n, np), *V = gsl_matrix_alloc(np, np);
    gsl_vector *S = gsl_vector_alloc(np), *wk = gsl_vector_alloc(np);
    double d[SR_CAL_MAX_PARAMS];
    free(c->corr);
    c->corr = calloc(np * np, sizeof *c->corr);
    if (!A || !V || !S || !wk || !c->corr)
        goto done;
    for (size_t j = 0; j < np; j++) {
        double ss = 0;
        for (size_t i = 0; i < n; i++)
            ss += J[i * np + j] * J[i * np + j];
        d[j] = sqrt(ss);
        c->p[j].identifiable = true;
        c->p[j].note[0] = 0;
        if (!(d[j] > 0))
            flag(&c->p[j], "no residual moves it (zero Jacobian column)");
        for (size_t i = 0; i < n; i++)
            gsl_matrix_set(A, i, j, d[j] > 0 ? J[i * np + j] / d[j] : 0.0);
    }
    gsl_linalg_SV_decomp_jacobi(A, V, S);
    double smax = gsl_vector_get(S, 0), smin = gsl_vector_get(S, np - 1);
    c->cond = smin > 0 ? smax / smin : INFINITY;
    singular_flags(c, V, S);
    double cov[SR_CAL_MAX_PARAMS][SR_CAL_MAX_PARAMS];
    for (size_t a = 0; a < np; a++)
        for (size_t b = 0; b < np; b++) {
            double sum = 0;
            for (size_t k = 0; k < np; k++) {
                double sk = gsl_vector_get(S, k);
                double term = gsl_matrix_get(V, a, k) * gsl_matrix_get(V, b, k);
                sum += sk > 0 ? term / (sk * sk) : (term != 0 ? INFINITY : 0);
            }
            cov[a][b] = d[a] > 0 && d[b] > 0 ? sum / (d[a] * d[b]) : INFINITY;
        }
    double cvar[SR_CAL_MAX_PARAMS];
    size_t G = cluster_var(c, J, cov, cvar);
    double tg = G ? gsl_cdf_tdist_Pinv(0.975, (double)(G - 1)) : NAN;
    for (size_t a = 0; a < np; a++)
        for (size_t b = 0; b < np; b++)
            cov[a][b] *= s2;
    for (size_t j = 0; j < np; j++) {
        sr_cal_param *p = &c->p[j];
        /* the wider of the noise interval and the segment-clustered one */
        double hw = t * sqrt(cov[j][j]);
        p->sd = sqrt(cov[j][j]);
        if (G && isfinite(cvar[j]) && tg * sqrt(cvar[j]) > hw) {
            hw = tg * sqrt(cvar[j]);
            p->sd = sqrt(cvar[j]);
        }
        p->ci_lo = p->value - hw;
        p->ci_hi = p->value + hw;
        double w = p->hi - p->lo;
        if (p->value - p->lo < AT_BOUND * w || p->hi - p->value < AT_BOUND * w)
            flag(p, "estimate on a bound: the data would take it beyond the bounds");
        if (!(p->ci_hi - p->ci_lo <= w))
            flag(p, "95 % interval wider than the bounds");
        for (size_t k = 0; k < np; k++)
            c->corr[j * np + k] = cov[j][k] / sqrt(cov[j][j] * cov[k][k]);
    }
done:
    gsl_matrix_free(A);
    gsl_matrix_free(V);
    gsl_vector_free(S);
    gsl_vector_free(wk);
}
