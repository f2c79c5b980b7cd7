/* doe_effects.c — the screening analyses of the seed's section 5.3.1: the
 * effects of a two-level design with their alias chains (the half-normal
 * probability plot of Fig. 5.3, Daniel 1959) and the rankings of Table 5.2
 * (terms by increasing P-value and by decreasing |beta|). */
#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe.h"

/* Order alias-chain members: fewer letters first, then alphabetical (the
 * lowest-order member names the chain, as Design-Expert does). */
static int effect_before(uint32_t a, uint32_t b)
{
    int la = __builtin_popcount(a), lb = __builtin_popcount(b);
    if (la != lb)
        return la < lb;
    char na[32], nb[32];
    sr_doe_effect_name(a, na, sizeof na);
    sr_doe_effect_name(b, nb, sizeof nb);
    return strcmp(na, nb) < 0;
}

static int cmp_abs_effect(const void *pa, const void *pb)
{
    double a = fabs(((const sr_doe_effect *)pa)->effect);
    double b = fabs(((const sr_doe_effect *)pb)->effect);
    return (a > b) - (a < b);
}

sr_status sr_doe_effects(const sr_doe_design *d, const double *y, sr_doe_effect **effects,
                         size_t *neffects, sr_error *err)
{
    if (d->p < 0)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "effects and the half-normal plot need a two-level factorial design "
                            "(this is a %s)",
                            d->name);
    for (size_t i = 0; i < d->n; i++)
        if (!isfinite(y[i]))
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                "run %zu has no response: the contrasts of a two-level design "
                                "need every run",
                                i + 1);
    size_t k = d->k, p = (size_t)d->p, b = k - p, m = ((size_t)1 << b) - 1;
    sr_doe_alias al;
    sr_status s = sr_doe_alias_compute(k, p, d->gen, &al, err);
    if (s)
        return s;
    sr_doe_effect *e = calloc(m, sizeof *e);
    if (!e)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "effects");
    for (size_t w = 1; w <= m; w++) {
        double sum = 0;
        for (size_t i = 0; i < d->n; i++) {
            double c = 1.0;
            for (size_t j = 0; j < b; j++)
                if (w & ((size_t)1 << j))
                    c *= d->x[i * k + j];
            sum += c * y[i];
        }
        sr_doe_effect *ef = &e[w - 1];
        ef->effect = 2.0 * sum / (double)d->n; /* mean(+) - mean(-) */
        /* The chain: w times every word of the defining relation. */
        uint32_t chain[1u << 12];
        size_t nc = 0;
        chain[nc++] = (uint32_t)w;
        nc += sr_doe_aliases_of(&al, (uint32_t)w, chain + nc, (sizeof chain / sizeof *chain) - 1);
        for (size_t a = 1; a < nc; a++) /* insertion sort, chains are short */
            for (size_t c2 = a; c2 > 0 && effect_before(chain[c2], chain[c2 - 1]); c2--) {
                uint32_t t = chain[c2];
                chain[c2] = chain[c2 - 1];
                chain[c2 - 1] = t;
            }
        ef->mask = chain[0];
        size_t o = 0;
        for (size_t a = 0; a < nc && __builtin_popcount(chain[a]) <= 3; a++) {
            char nm[32];
            int wr = snprintf(ef->chain + o, sizeof ef->chain - o, "%s%s", a ? " = " : "",
                              sr_doe_effect_name(chain[a], nm, sizeof nm));
            if (wr < 0 || (size_t)wr >= sizeof ef->chain - o)
                break;
            o += (size_t)wr;
        }
    }
    qsort(e, m, sizeof *e, cmp_abs_effect);
    for (size_t r = 0; r < m; r++)
        e[r].halfnormal = gsl_cdf_ugaussian_Pinv(0.5 + 0.5 * ((double)r + 0.5) / (double)m);
    *effects = e;
    *neffects = m;
    return SR_OK;
}

/* NaN keys sort last. */
static bool p_before(const sr_doe_fit *f, size_t a, size_t b)
{
    double x = f->pval[a], y = f->pval[b];
    if (isnan(x) || isnan(y))
        return !isnan(x) && isnan(y);
    return x < y;
}

static bool beta_before(const sr_doe_fit *f, size_t a, size_t b)
{
    double x = fabs(f->beta[a]), y = fabs(f->beta[b]);
    if (isnan(x) || isnan(y))
        return !isnan(x) && isnan(y);
    return x > y;
}

/* Stable insertion sort (models have at most a few hundred terms), so equal
 * keys keep the model's term order. */
static void rank_by(const sr_doe_fit *f, size_t *idx, bool (*before)(const sr_doe_fit *, size_t, size_t))
{
    for (size_t i = 0; i < f->p; i++)
        idx[i] = i;
    for (size_t i = 1; i < f->p; i++)
        for (size_t j = i; j > 0 && before(f, idx[j], idx[j - 1]); j--) {
            size_t t = idx[j];
            idx[j] = idx[j - 1];
            idx[j - 1] = t;
        }
}

void sr_doe_rank(const sr_doe_fit *f, size_t *by_p, size_t *by_beta)
{
    rank_by(f, by_p, p_before);
    rank_by(f, by_beta, beta_before);
}
