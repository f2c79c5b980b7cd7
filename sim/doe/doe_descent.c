/* doe_descent.c — the increments of the method of steepest descent (seed
 * section 5.3.2, eq. 5.2 and Table 5.4; Montgomery, "method of steepest
 * ascent"). The factor with the largest coded linear coefficient |b_key| moves
 * `step` coded units against the gradient; the others move in proportion:
 * dx_j = -step b_j/|b_key|. With eq. 5.2's coefficients and Table 5.1's +-20 %
 * ranges this gives Table 5.4 (D_s +0.2, D_r -0.1205, K_r +0.04994,
 * K_f -0.03906, K_s -0.01575): one coded unit of D_s is 0.2.
 * sr_doe_descent_run walks the path (Fig. 5.5) and re-centres (section
 * 5.3.2: "the central point is taken as the sixth increment point of the
 * first sequence"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe.h"

void sr_doe_descent_increments(const sr_doe_factors *fs, const double *b, double step,
                               double *dnat, size_t *key)
{
    size_t kmax = 0;
    for (size_t j = 1; j < fs->k; j++)
        if (fabs(b[j]) > fabs(b[kmax]))
            kmax = j;
    double bk = fabs(b[kmax]);
    for (size_t j = 0; j < fs->k; j++) {
        double half = 0.5 * (fs->f[j].high - fs->f[j].low);
        dnat[j] = bk > 0 ? -step * b[j] / bk * half : 0.0;
    }
    if (key)
        *key = kmax;
}

size_t sr_doe_default_fraction(size_t k)
{
    size_t p = 0;
    while (k >= p + 3 && ((size_t)1 << (k - (p + 1))) >= 2 * k && p + 1 <= 12)
        p++;
    return p;
}

void sr_doe_descent_free(sr_doe_descent *d)
{
    free(d->steps);
    memset(d, 0, sizeof *d);
}

/* Evaluate n points given in natural units, in parallel through a design
 * whose coded values are relative to fs. */
static sr_status eval_points(const sr_doe_factors *fs, const double *nat, size_t n,
                             sr_doe_eval_fn fn, void *ctx, int threads, double *y, sr_error *err)
{
    sr_doe_design d;
    sr_status s = sr_doe_design_alloc(&d, n, fs->k, err);
    if (s)
        return s;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < fs->k; j++)
            d.x[i * fs->k + j] = sr_doe_coded(&fs->f[j], nat[i * fs->k + j]);
    sr_doe_outcome *out = calloc(n, sizeof *out);
    size_t nf = 0;
    if (!out)
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "outcomes");
    if (!s)
        s = sr_doe_run(&d, fs, fn, ctx, threads, out, &nf, err);
    for (size_t i = 0; !s && i < n; i++)
        y[i] = out[i].y;
    free(out);
    sr_doe_design_free(&d);
    return s;
}

static sr_status push_step(sr_doe_descent *r, size_t *cap, int seq, int step, const double *x,
                           size_t k, double y)
{
    if (r->nsteps == *cap) {
        size_t nc = *cap ? 2 * *cap : 64;
        sr_doe_descent_step *t = realloc(r->steps, nc * sizeof *t);
        if (!t)
            return SR_E_NOMEM;
        r->steps = t;
        *cap = nc;
    }
    sr_doe_descent_step *st = &r->steps[r->nsteps++];
    memset(st, 0, sizeof *st);
    st->seq = seq;
    st->step = step;
    memcpy(st->x, x, k * sizeof *x);
    st->y = y;
    return SR_OK;
}

/* One sequence's linear model around `centre`. */
static sr_status sequence_model(const sr_doe_factors *sf, sr_doe_eval_fn fn, void *ctx,
                                int threads, sr_doe_descent_seq *q, sr_error *err)
{
    size_t k = sf->k;
    sr_doe_design d;
    sr_status s = sr_doe_fractional(k, sr_doe_default_fraction(k), NULL, &d, err);
    if (s)
        return s;
    double *y = malloc(d.n * sizeof *y), *nat = malloc(d.n * k * sizeof *nat);
    if (!y || !nat)
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "descent design");
    for (size_t i = 0; !s && i < d.n * k; i++)
        nat[i] = sr_doe_natural(&sf->f[i % k], d.x[i]);
    if (!s)
        s = eval_points(sf, nat, d.n, fn, ctx, threads, y, err);
    sr_doe_fit lin;
    memset(&lin, 0, sizeof lin);
    if (!s)
        s = sr_doe_fit_model(&d, y, SR_DOE_LINEAR, sf, &lin, err);
    if (!s) {
        for (size_t t = 0; t < lin.p; t++)
            for (size_t j = 0; j < k; j++)
                if (sr_doe_term_order(&lin.terms[t], k) == 1 && lin.terms[t].e[j])
                    q->b[j] = lin.b[t];
        q->r2 = lin.r2;
        sr_doe_descent_increments(sf, q->b, 1.0, q->dnat, &q->key);
    }
    sr_doe_fit_free(&lin);
    free(y);
    free(nat);
    sr_doe_design_free(&d);
    return s;
}

sr_status sr_doe_descent_run(const sr_doe_factors *fs, sr_doe_eval_fn fn, void *ctx, int threads,
                             int sequences, int max_steps, sr_doe_descent *r, sr_error *err)
{
    return sr_doe_descent_run_feasible(fs, fn, ctx, NULL, NULL, threads, sequences, max_steps, r, err);
}

/* The first of the nb path points from m0 that may not be evaluated: a
 * scale or a length would change sign, or the constraint refuses it
 * (q->halt says why). nb when all may. */
static int path_valid(const double *pn, int nb, int m0, size_t k, const double *centre,
                      sr_doe_feasible_fn feasible, void *fctx, sr_doe_descent_seq *q)
{
    for (int m = 0; m < nb; m++) {
        const double *x = pn + (size_t)m * k;
        for (size_t j = 0; j < k; j++)
            if (centre[j] > 0 && x[j] <= 0)
                return m;
        char why[160];
        if (feasible && !feasible(fctx, x, why, sizeof why)) {
            snprintf(q->halt, sizeof q->halt, "infeasible at step %d: %s", m0 + m, why);
            return m;
        }
    }
    return nb;
}

sr_status sr_doe_descent_run_feasible(const sr_doe_factors *fs, sr_doe_eval_fn fn, void *ctx,
                                      sr_doe_feasible_fn feasible, void *fctx, int threads,
                                      int sequences, int max_steps, sr_doe_descent *r, sr_error *err)
{
    memset(r, 0, sizeof *r);
    if (sequences < 1 || sequences > SR_DOE_MAX_SEQUENCES || max_steps < 1)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "descent: 1..%d sequences and at least 1 step (got %d, %d)",
                            SR_DOE_MAX_SEQUENCES, sequences, max_steps);
    if (threads < 1)
        threads = 1;
    size_t k = fs->k, cap = 0;
    double centre[SR_DOE_MAX_FACTORS], half[SR_DOE_MAX_FACTORS];
    for (size_t j = 0; j < k; j++) {
        centre[j] = 0.5 * (fs->f[j].low + fs->f[j].high);
        half[j] = 0.5 * (fs->f[j].high - fs->f[j].low);
    }
    sr_status s = SR_OK;
    double *pn = malloc((size_t)threads * k * sizeof *pn), *py = malloc((size_t)threads * sizeof *py);
    if (!pn || !py)
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "descent steps");
    for (int qi = 0; !s && qi < sequences; qi++) {
        sr_doe_descent_seq *q = &r->seq[qi];
        memcpy(q->centre, centre, k * sizeof *centre);
        sr_doe_factors sf = *fs; /* same paths, ranges around the current centre */
        for (size_t j = 0; j < k; j++) {
            /* a positive factor keeps its design points positive: near zero
             * the half-range shrinks to half the centre */
            double h = centre[j] > 0 ? fmin(half[j], 0.5 * centre[j]) : half[j];
            sf.f[j].low = centre[j] - h;
            sf.f[j].high = centre[j] + h;
        }
        if ((s = sequence_model(&sf, fn, ctx, threads, q, err)))
            break;
        r->nseq = qi + 1;
        double prev = NAN;
        q->best = INFINITY;
        q->best_step = 0;
        bool stop = false;
        for (int m0 = 0; !s && !stop && m0 <= max_steps; m0 += threads) {
            int nb = m0 + threads - 1 > max_steps ? max_steps - m0 + 1 : threads;
            for (int m = 0; m < nb; m++)
                for (size_t j = 0; j < k; j++)
                    pn[(size_t)m * k + j] = centre[j] + (double)(m0 + m) * q->dnat[j];
            /* a scale or a length keeps its sign, and an infeasible point
             * is not a design: the path ends there */
            int valid = path_valid(pn, nb, m0, k, centre, feasible, fctx, q);
            if (valid == 0)
                break;
            if ((s = eval_points(&sf, pn, (size_t)valid, fn, ctx, threads, py, err)))
                break;
            for (int m = 0; m < valid && !stop; m++) {
                if (push_step(r, &cap, qi + 1, m0 + m, pn + (size_t)m * k, k, py[m])) {
                    s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "descent steps");
                    break;
                }
                /* "until the response reaches its minimum": the first step that
                 * does not improve (or fails) ends the sequence */
                if (!isfinite(py[m]) || (isfinite(prev) && py[m] >= prev)) {
                    stop = true;
                } else if (py[m] < q->best) {
                    q->best = py[m];
                    q->best_step = m0 + m;
                }
                prev = py[m];
            }
            if (valid < nb)
                stop = true;
        }
        for (size_t j = 0; j < k; j++)
            centre[j] += (double)q->best_step * q->dnat[j];
    }
    memcpy(r->centre, centre, k * sizeof *centre);
    free(pn);
    free(py);
    if (s)
        sr_doe_descent_free(r);
    return s;
}
