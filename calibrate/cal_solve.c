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
    double *X, *R;          /* one parameter vector and its residuals (f calls) */
    double ucache[SR_CAL_MAX_PARAMS];
    bool have_cache;
    cal_jac jac;            /* the Jacobian in u (cal_jac.c) */
    bool force_fd;          /* the next df call takes differences */
    bool jac_updated;       /* the Jacobian GSL holds is a Broyden update */
    sr_status st;
    sr_error err;
} fitctx;

static double fd_step(const sr_cal_problem *c)
{
    return c->opts.fd_step > 0 ? c->opts.fd_step : 0.02;
}

static void u_to_x(const sr_cal_problem *c, const double *u, double *x)
{
    for (size_t j = 0; j < c->np; j++)
        x[j] = sr_cal_to_x(&c->p[j], u[j]);
}

static void get_u(const sr_cal_problem *c, const gsl_vector *u, double *uu)
{
    for (size_t j = 0; j < c->np; j++)
        uu[j] = gsl_vector_get(u, j);
}

/* Residuals at u into F->R, from the cache when u is the last point. */
static sr_status eval_at(fitctx *F, const double *uu)
{
    sr_cal_problem *c = F->c;
    if (F->have_cache && !memcmp(uu, F->ucache, c->np * sizeof *uu))
        return SR_OK;
    u_to_x(c, uu, F->X);
    sr_status st = sr_cal_eval(c, 1, F->X, F->R, &F->err);
    if (st != SR_OK)
        return st;
    memcpy(F->ucache, uu, c->np * sizeof *uu);
    F->have_cache = true;
    return SR_OK;
}

static int f_cb(const gsl_vector *u, void *params, gsl_vector *f)
{
    fitctx *F = params;
    double uu[SR_CAL_MAX_PARAMS];
    get_u(F->c, u, uu);
    if ((F->st = eval_at(F, uu)) != SR_OK)
        return GSL_EFAILED;
    for (size_t i = 0; i < F->c->nres; i++)
        gsl_vector_set(f, i, F->R[i]);
    return GSL_SUCCESS;
}

/* GSL asks for the Jacobian at the point it has just accepted (whose
 * residuals are cached): a Broyden update from the last one while the
 * budget lasts, differences otherwise (cal_jac.c). */
static int df_cb(const gsl_vector *u, void *params, gsl_matrix *J)
{
    fitctx *F = params;
    sr_cal_problem *c = F->c;
    size_t np = c->np, n = c->nres;
    double uu[SR_CAL_MAX_PARAMS];
    get_u(c, u, uu);
    if ((F->st = eval_at(F, uu)) != SR_OK)
        return GSL_EFAILED;
    bool update = !F->force_fd && F->jac.updates < c->opts.broyden_max &&
                  cal_jac_broyden(c, &F->jac, uu, F->R);
    if (!update && (F->st = cal_jac_fd(c, &F->jac, uu, F->R, fd_step(c), &F->err)) != SR_OK)
        return GSL_EFAILED;
    F->force_fd = false;
    F->jac_updated = update;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < np; j++)
            gsl_matrix_set(J, i, j, F->jac.J[i * np + j]);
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
    if (c->opts.on_iter)
        c->opts.on_iter(c->opts.on_iter_ctx, c, h);
}

typedef struct start_result {
    double chi2;
    double u[SR_CAL_MAX_PARAMS];
    double *J;       /* n x np in x, weighted */
    char stop[128];
} start_result;

/* Restart the trust region at its current point with a difference
 * Jacobian (after it stalled or converged on an updated one). */
static int refresh(fitctx *F, gsl_multifit_nlinear_fdf *fdf, gsl_multifit_nlinear_workspace *w)
{
    double u[SR_CAL_MAX_PARAMS];
    get_u(F->c, w->x, u);
    gsl_vector_view uv = gsl_vector_view_array(u, F->c->np);
    F->force_fd = true;
    return gsl_multifit_nlinear_init(&uv.vector, fdf, w);
}

/* chi2 stalled: it fell by less than STALL_REL over the last STALL_N
 * iterations (GSL's own tests look at the step and the gradient only; on
 * simulated residuals the fit can creep along a flat valley for many
 * iterations, each a residual evaluation of every run). */
#define STALL_N 3
#define STALL_REL 1e-3

/* The iterations of one start. A convergence or a stall on a Broyden
 * Jacobian is not trusted: the start goes on from there with differences,
 * and ends only when a test passes (or the trust region stalls) on a
 * difference Jacobian. */
static int iterate_start(fitctx *F, int s, gsl_multifit_nlinear_fdf *fdf,
                         gsl_multifit_nlinear_workspace *w, char *stop, size_t size)
{
    sr_cal_problem *c = F->c;
    int gs = GSL_SUCCESS, since = 0;
    bool checked = false; /* a stall was seen and a difference Jacobian taken there */
    double last[STALL_N + 1];
    gsl_blas_ddot(w->f, w->f, &last[0]);
    snprintf(stop, size, "iteration limit (%d)", c->opts.max_iter);
    for (int it = 1; gs == GSL_SUCCESS && it <= c->opts.max_iter; it++) {
        bool updated = F->jac_updated;
        gs = gsl_multifit_nlinear_iterate(w);
        if (gs == GSL_ENOPROG && updated) {
            gs = refresh(F, fdf, w);
            since = 0;
            gsl_blas_ddot(w->f, w->f, &last[0]);
            continue;
        }
        if (gs == GSL_ENOPROG) {
            snprintf(stop, size, "no further progress (trust region, %d iterations)", it);
            return GSL_SUCCESS;
        }
        if (gs != GSL_SUCCESS)
            break;
        record(c, s, it, w->x, w->f);
        double chi2;
        gsl_blas_ddot(w->f, w->f, &chi2);
        if (since == STALL_N)
            memmove(last, last + 1, STALL_N * sizeof *last);
        else
            since++;
        last[since] = chi2;
        int info = 0;
        bool stalled = since == STALL_N && last[0] - chi2 < STALL_REL * chi2;
        if (since == STALL_N && !stalled)
            checked = false; /* progress again */
        if (!stalled && gsl_multifit_nlinear_test(1e-4, 1e-6, 1e-6, &info, w) != GSL_SUCCESS)
            continue;
        /* a stall that goes on after a fresh Jacobian ends the start, whatever the
         * Jacobian now (the steps after a refresh are Broyden updates again) */
        if (F->jac_updated && !(stalled && checked)) {
            checked = checked || stalled;
            gs = refresh(F, fdf, w);
            since = 0;
            gsl_blas_ddot(w->f, w->f, &last[0]);
            continue;
        }
        snprintf(stop, size, "converged (%s, %d iterations)",
                 stalled ? "chi2 fell < 0.1 % over 3 iterations"
                 : info == 1 ? "step below xtol" : "gradient below gtol", it);
        break;
    }
    return gs;
}

/* One start: iterate to convergence or max_iter; the result's Jacobian, a
 * difference one at the estimate, is turned from u to x (J_x = J_u / the
 * secant dx/du of the step taken). */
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
    F->st = SR_OK;
    F->force_fd = true;
    F->jac.valid = false;
    int gs = gsl_multifit_nlinear_init(&uv.vector, &fdf, w);
    if (gs == GSL_SUCCESS) {
        record(c, s, 0, w->x, w->f);
        gs = iterate_start(F, s, &fdf, w, out->stop, sizeof out->stop);
    }
    double u[SR_CAL_MAX_PARAMS];
    get_u(c, w->x, u);
    if (gs == GSL_SUCCESS && F->st == SR_OK && F->jac_updated) {
        /* the covariance needs differences at the estimate */
        F->st = eval_at(F, u);
        if (F->st == SR_OK)
            F->st = cal_jac_fd(c, &F->jac, u, F->R, fd_step(c), &F->err);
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
            out->u[j] = u[j];
            double h = fd_step(c);
            double d = (sr_cal_to_x(&c->p[j], u[j] + h) - sr_cal_to_x(&c->p[j], u[j])) / h;
            for (size_t i = 0; i < n; i++)
                out->J[i * np + j] = F->jac.J[i * np + j] / d;
        }
    }
    gsl_multifit_nlinear_free(w);
    return st;
}

/* Residuals at u into dst (malloc'ed); the last point's from the cache. */
static sr_status residuals_at(fitctx *F, const double *u, double **dst, double *chi2,
                              sr_error *err)
{
    sr_cal_problem *c = F->c;
    *dst = malloc(c->nres * sizeof **dst);
    if (!*dst)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "residuals");
    sr_status st = eval_at(F, u);
    if (st != SR_OK) {
        *err = F->err;
        return st;
    }
    memcpy(*dst, F->R, c->nres * sizeof **dst);
    *chi2 = 0;
    for (size_t i = 0; i < c->nres; i++)
        *chi2 += (*dst)[i] * (*dst)[i];
    return st;
}

sr_status sr_cal_solve(sr_cal_problem *c, sr_error *err)
{
    gsl_set_error_handler_off();
    fitctx F = {.c = c};
    F.X = malloc(c->np * sizeof *F.X);
    F.R = malloc(c->nres * sizeof *F.R);
    if (!F.X || !F.R || cal_jac_init(&F.jac, c->nres, c->np, err) != SR_OK) {
        free(F.X);
        free(F.R);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "solver buffers");
    }
    double u0[SR_CAL_MAX_PARAMS];
    start_point(c, 0, u0); /* the vehicle's values: start 0's first point */
    sr_status st = residuals_at(&F, u0, &c->r_start, &c->chi2_start, err);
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
        st = residuals_at(&F, best.u, &c->r_end, &c->chi2_end, err);
    }
    if (st == SR_OK)
        sr_cal_statistics(c, best.J, c->chi2_end);
    free(best.J);
    free(F.X);
    free(F.R);
    cal_jac_free(&F.jac);
    return st;
}
