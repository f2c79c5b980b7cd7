/* cal_solve.c — the fit: GSL multifit_nlinear's trust region with
 * Levenberg-Marquardt steps and geodesic acceleration (Transtrum & Sethna
 * 2012; GSL manual "Nonlinear Least-Squares Fitting"), in the logistic
 * variables u of cal_param.c so every iterate stays inside the bounds. The
 * Jacobian is by forward differences in u, all np columns simulated in one
 * parallel batch (cal_eval.c); the residual vector at the current point is
 * cached from the last f call, as GSL asks for df at the point it has just
 * evaluated. Multi-start: opts.starts points, the first the vehicle's own
 * values, the others a Halton sequence over the box; the lowest cost wins. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include "cal_internal.h"

typedef struct fitctx {
    sr_cal_problem *c;
    double *X, *R;          /* (np+1) parameter vectors and their residuals */
    double ucache[SR_CAL_MAX_PARAMS];
    bool have_cache;
    sr_status st;
    sr_error err;
} fitctx;

static void u_to_x(const sr_cal_problem *c, const double *u, double *x)
{
    for (size_t j = 0; j < c->np; j++)
        x[j] = sr_cal_to_x(&c->p[j], u[j]);
}

static int f_cb(const gsl_vector *u, void *params, gsl_vector *f)
{
    fitctx *F = params;
    sr_cal_problem *c = F->c;
    double uu[SR_CAL_MAX_PARAMS];
    for (size_t j = 0; j < c->np; j++)
        uu[j] = gsl_vector_get(u, j);
    u_to_x(c, uu, F->X);
    sr_status st = sr_cal_eval(c, 1, F->X, F->R, &F->err);
    if (st != SR_OK) {
        F->st = st;
        return GSL_EFAILED;
    }
    for (size_t i = 0; i < c->nres; i++)
        gsl_vector_set(f, i, F->R[i]);
    memcpy(F->ucache, uu, sizeof uu);
    F->have_cache = true;
    return GSL_SUCCESS;
}

static int df_cb(const gsl_vector *u, void *params, gsl_matrix *J)
{
    fitctx *F = params;
    sr_cal_problem *c = F->c;
    size_t np = c->np, n = c->nres;
    double uu[SR_CAL_MAX_PARAMS];
    for (size_t j = 0; j < np; j++)
        uu[j] = gsl_vector_get(u, j);
    bool cached = F->have_cache && !memcmp(uu, F->ucache, np * sizeof *uu);
    /* row 0: the point itself (unless cached), rows 1..np: one step each */
    size_t first = cached ? 1 : 0;
    double h = c->opts.fd_step > 0 ? c->opts.fd_step : 0.02;
    for (size_t q = first; q <= np; q++) {
        double v[SR_CAL_MAX_PARAMS];
        memcpy(v, uu, sizeof v);
        if (q > 0)
            v[q - 1] += h;
        u_to_x(c, v, F->X + q * np);
    }
    sr_status st = sr_cal_eval(c, np + 1 - first, F->X + first * np, F->R + first * n, &F->err);
    if (st != SR_OK) {
        F->st = st;
        return GSL_EFAILED;
    }
    if (!cached) {
        F->have_cache = true;
        memcpy(F->ucache, uu, sizeof uu);
    }
    for (size_t q = 1; q <= np; q++)
        for (size_t i = 0; i < n; i++)
            gsl_matrix_set(J, i, q - 1, (F->R[q * n + i] - F->R[i]) / h);
    return GSL_SUCCESS;
}

/* Radical inverse in base b (Halton), for the multi-start points. */
static double halton(unsigned i, unsigned b)
{
    double f = 1, r = 0;
    while (i > 0) {
        f /= b;
        r += f * (double)(i % b);
        i /= b;
    }
    return r;
}

static void start_point(const sr_cal_problem *c, int s, double *u)
{
    static const unsigned primes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29, 31, 37,
                                      41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89};
    for (size_t j = 0; j < c->np; j++) {
        double x = c->p[j].start;
        if (s > 0) {
            double a = halton((unsigned)s + c->opts.seed, primes[j]);
            x = c->p[j].lo + (0.05 + 0.9 * a) * (c->p[j].hi - c->p[j].lo);
        }
        u[j] = sr_cal_to_u(&c->p[j], x);
    }
}

static void record(sr_cal_problem *c, int s, int it, const gsl_vector *u, const gsl_vector *f)
{
    if (c->niter == SR_CAL_MAX_ITER_HIST)
        return;
    sr_cal_iter *h = &c->hist[c->niter++];
    h->start = s;
    h->iter = it;
    double chi = 0;
    gsl_blas_ddot(f, f, &chi);
    h->chi2 = chi;
    for (size_t j = 0; j < c->np; j++)
        h->x[j] = sr_cal_to_x(&c->p[j], gsl_vector_get(u, j));
}

typedef struct start_result {
    double chi2;
    double u[SR_CAL_MAX_PARAMS];
    double *J;       /* n x np in x, weighted */
    char stop[128];
} start_result;

/* One start: iterate to convergence or max_iter; the result's Jacobian is
 * turned from u to x (J_x = J_u / (dx/du)). */
static sr_status one_start(fitctx *F, int s, start_result *out, sr_error *err)
{
    sr_cal_problem *c = F->c;
    size_t n = c->nres, np = c->np;
    gsl_multifit_nlinear_fdf fdf = {f_cb, df_cb, NULL, n, np, F, 0, 0, 0};
    gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
    /* plain LM by default: with a finite-difference second directional
     * derivative on simulated residuals the geodesic acceleration rejected
     * most steps (docs/calibrate.md "Solver" gives the measurement) */
    par.trs = c->opts.accel ? gsl_multifit_nlinear_trs_lmaccel : gsl_multifit_nlinear_trs_lm;
    par.h_fvv = 0.2;
    par.scale = gsl_multifit_nlinear_scale_more;
    gsl_multifit_nlinear_workspace *w =
        gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, n, np);
    if (!w)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "solver workspace");
    double u0[SR_CAL_MAX_PARAMS];
    start_point(c, s, u0);
    gsl_vector_view uv = gsl_vector_view_array(u0, np);
    F->have_cache = false;
    F->st = SR_OK;
    int gs = gsl_multifit_nlinear_init(&uv.vector, &fdf, w);
    snprintf(out->stop, sizeof out->stop, "iteration limit (%d)", c->opts.max_iter);
    if (gs == GSL_SUCCESS)
        record(c, s, 0, w->x, w->f);
    for (int it = 1; gs == GSL_SUCCESS && it <= c->opts.max_iter; it++) {
        gs = gsl_multifit_nlinear_iterate(w);
        if (gs == GSL_ENOPROG) {
            snprintf(out->stop, sizeof out->stop, "no further progress (trust region)");
            gs = GSL_SUCCESS;
            break;
        }
        if (gs != GSL_SUCCESS)
            break;
        record(c, s, it, w->x, w->f);
        int info = 0;
        if (gsl_multifit_nlinear_test(1e-4, 1e-6, 1e-6, &info, w) == GSL_SUCCESS) {
            snprintf(out->stop, sizeof out->stop, "converged (%s, %d iterations)",
                     info == 1 ? "step below xtol" : "gradient below gtol", it);
            break;
        }
    }
    sr_status st = SR_OK;
    if (F->st != SR_OK) {
        *err = F->err;
        st = F->st;
    } else if (gs != GSL_SUCCESS) {
        st = sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1, "solver: %s", gsl_strerror(gs));
    }
    if (st == SR_OK) {
        gsl_blas_ddot(w->f, w->f, &out->chi2);
        out->J = malloc(n * np * sizeof *out->J);
        if (!out->J)
            st = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "Jacobian");
        for (size_t j = 0; j < np && st == SR_OK; j++) {
            out->u[j] = gsl_vector_get(w->x, j);
            /* the secant of the difference actually taken, dx per unit of u */
            double h = c->opts.fd_step > 0 ? c->opts.fd_step : 0.02;
            double d = (sr_cal_to_x(&c->p[j], out->u[j] + h) - sr_cal_to_x(&c->p[j], out->u[j])) / h;
            for (size_t i = 0; i < n; i++)
                out->J[i * np + j] = gsl_matrix_get(w->J, i, j) / d;
        }
    }
    gsl_multifit_nlinear_free(w);
    return st;
}

/* Residuals at the given values into dst (malloc'ed). */
static sr_status residuals_at(fitctx *F, const double *x, double **dst, double *chi2,
                              sr_error *err)
{
    sr_cal_problem *c = F->c;
    *dst = malloc(c->nres * sizeof **dst);
    if (!*dst)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "residuals");
    sr_status st = sr_cal_eval(c, 1, x, *dst, err);
    *chi2 = 0;
    for (size_t i = 0; st == SR_OK && i < c->nres; i++)
        *chi2 += (*dst)[i] * (*dst)[i];
    return st;
}

sr_status sr_cal_solve(sr_cal_problem *c, sr_error *err)
{
    gsl_set_error_handler_off();
    fitctx F = {.c = c};
    F.X = malloc((c->np + 1) * c->np * sizeof *F.X);
    F.R = malloc((c->np + 1) * c->nres * sizeof *F.R);
    if (!F.X || !F.R) {
        free(F.X);
        free(F.R);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "solver buffers");
    }
    double x0[SR_CAL_MAX_PARAMS];
    for (size_t j = 0; j < c->np; j++)
        x0[j] = c->p[j].start;
    sr_status st = residuals_at(&F, x0, &c->r_start, &c->chi2_start, err);
    start_result best = {.chi2 = INFINITY};
    int starts = c->opts.starts > 0 ? c->opts.starts : 1;
    for (int s = 0; s < starts && st == SR_OK; s++) {
        if (c->opts.only_start > 0 && s != c->opts.only_start - 1)
            continue; /* a cluster unit runs its start alone (cal_cluster.h) */
        start_result r = {0};
        st = one_start(&F, s, &r, err);
        if (st == SR_OK && r.chi2 < best.chi2) {
            free(best.J);
            best = r;
            c->start_best = s;
        } else {
            free(r.J);
        }
    }
    if (st == SR_OK) {
        snprintf(c->stop_reason, sizeof c->stop_reason, "%s", best.stop);
        for (size_t j = 0; j < c->np; j++)
            c->p[j].value = sr_cal_to_x(&c->p[j], best.u[j]);
        double x[SR_CAL_MAX_PARAMS];
        for (size_t j = 0; j < c->np; j++)
            x[j] = c->p[j].value;
        st = residuals_at(&F, x, &c->r_end, &c->chi2_end, err);
    }
    if (st == SR_OK)
        sr_cal_statistics(c, best.J, c->chi2_end);
    free(best.J);
    free(F.X);
    free(F.R);
    return st;
}
