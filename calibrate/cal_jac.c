/* cal_jac.c — the Jacobian of the weighted residuals in the logistic
 * variables u, by forward differences (np columns x nruns simulations in
 * one parallel batch, cal_eval.c) or by Broyden's rank-1 secant update
 * between them (Broyden 1965; Dennis & Schnabel, Numerical Methods for
 * Unconstrained Optimization, §8.1; the same update Transtrum & Sethna use
 * in geodesic LM):
 *
 *     J+ = J + (df - J du) du^T / (du^T du)
 *
 * from the last point whose Jacobian is known to the point just accepted.
 * An update costs no simulation, a difference Jacobian np x nruns: on the
 * embedded day's 12 runs and the 11-parameter default set, 132 against the
 * 12 of one residual evaluation. The fit (cal_solve.c) takes a fresh
 * difference Jacobian at the start, after opts.broyden_max updates in a
 * row, whenever the trust region stalls or converges on an updated one,
 * and at the estimate (the covariance of cal_stats.c is never a secant's). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cal_internal.h"

sr_status cal_jac_init(cal_jac *J, size_t n, size_t np, sr_error *err)
{
    memset(J, 0, sizeof *J);
    J->n = n;
    J->np = np;
    J->J = malloc(n * np * sizeof *J->J);
    J->f = malloc(n * sizeof *J->f);
    J->X = malloc((np + 1) * np * sizeof *J->X);
    J->R = malloc((np + 1) * n * sizeof *J->R);
    if (!J->J || !J->f || !J->X || !J->R) {
        cal_jac_free(J);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "Jacobian buffers");
    }
    return SR_OK;
}

void cal_jac_free(cal_jac *J)
{
    free(J->J);
    free(J->f);
    free(J->X);
    free(J->R);
    memset(J, 0, sizeof *J);
}

/* Forward differences at u, whose residuals f are known: rows 1..np of the
 * batch are one step h each. */
sr_status cal_jac_fd(sr_cal_problem *c, cal_jac *J, const double *u, const double *f, double h,
                     sr_error *err)
{
    size_t np = J->np, n = J->n;
    for (size_t q = 0; q < np; q++) {
        double v[SR_CAL_MAX_PARAMS];
        memcpy(v, u, np * sizeof *v);
        v[q] += h;
        for (size_t j = 0; j < np; j++)
            J->X[q * np + j] = sr_cal_to_x(&c->p[j], v[j]);
    }
    sr_status st = sr_cal_eval(c, np, J->X, J->R, err);
    if (st != SR_OK)
        return st;
    for (size_t q = 0; q < np; q++)
        for (size_t i = 0; i < n; i++)
            J->J[i * np + q] = (J->R[q * n + i] - f[i]) / h;
    memcpy(J->u, u, np * sizeof *u);
    memcpy(J->f, f, n * sizeof *f);
    J->valid = true;
    J->updates = 0;
    c->jac_fd++;
    return SR_OK;
}

/* Broyden's update from (J->u, J->f) to (u, f); false (J unchanged) when
 * the step is zero. */
bool cal_jac_broyden(sr_cal_problem *c, cal_jac *J, const double *u, const double *f)
{
    size_t np = J->np, n = J->n;
    double du[SR_CAL_MAX_PARAMS], dd = 0;
    for (size_t j = 0; j < np; j++) {
        du[j] = u[j] - J->u[j];
        dd += du[j] * du[j];
    }
    if (!J->valid || !(dd > 0))
        return false;
    for (size_t i = 0; i < n; i++) {
        double pred = 0;
        for (size_t j = 0; j < np; j++)
            pred += J->J[i * np + j] * du[j];
        double r = (f[i] - J->f[i] - pred) / dd;
        for (size_t j = 0; j < np; j++)
            J->J[i * np + j] += r * du[j];
    }
    memcpy(J->u, u, np * sizeof *u);
    memcpy(J->f, f, n * sizeof *f);
    J->updates++;
    c->jac_broyden++;
    return true;
}
