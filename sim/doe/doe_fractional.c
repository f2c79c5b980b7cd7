/* doe_fractional.c — two-level fractional factorials 2^(k-p), their defining
 * relation, alias structure, resolution and minimum-aberration generators.
 *
 * The seed's screening (section 5.3.1) is an unreplicated 2^(9-3) of
 * resolution IV in 64 runs; Phase 1 (section 5.3.2) a 2^(5-1) of resolution V.
 * Nothing here is tabulated: the alias structure follows from the generators
 * (Box, Hunter & Hunter, ch. 6), and minimum aberration (Fries & Hunter 1980)
 * from an exhaustive search over generator sets. Effects are bit masks over
 * the k factors: the product of two effects is the XOR of their masks. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe.h"

static int popcount32(uint32_t m)
{
    return __builtin_popcount(m);
}

const char *sr_doe_effect_name(uint32_t mask, char *buf, size_t size)
{
    size_t o = 0;
    if (size == 0)
        return buf;
    if (mask == 0 && size > 1)
        buf[o++] = 'I';
    for (size_t j = 0; j < SR_DOE_MAX_FACTORS && o + 1 < size; j++)
        if (mask & (1u << j))
            buf[o++] = sr_doe_letter(j);
    buf[o] = '\0';
    return buf;
}

sr_status sr_doe_effect_parse(const char *word, size_t nletters, uint32_t *mask, sr_error *err)
{
    uint32_t m = 0;
    if (!word || !*word)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "empty generator word");
    for (const char *c = word; *c; c++) {
        size_t j = 0;
        char u = (*c >= 'a' && *c <= 'z') ? (char)(*c - 'a' + 'A') : *c;
        while (j < nletters && sr_doe_letter(j) != u)
            j++;
        if (j == nletters)
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                "generator '%s': letter '%c' is not one of the first %zu factors",
                                word, *c, nletters);
        if (m & (1u << j))
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                "generator '%s': letter '%c' repeated", word, *c);
        m |= 1u << j;
    }
    *mask = m;
    return SR_OK;
}

sr_status sr_doe_alias_compute(size_t k, size_t p, const uint32_t *gen, sr_doe_alias *a,
                               sr_error *err)
{
    memset(a, 0, sizeof *a);
    if (p >= k || p > 12)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "2^(%zu-%zu): need p < k and p <= 12", k, p);
    size_t b = k - p;
    a->k = k;
    a->p = p;
    /* The generator words: G = ABCD means I = ABCDG. */
    uint32_t w[12];
    for (size_t g = 0; g < p; g++)
        w[g] = gen[g] | (1u << (b + g));
    /* The defining relation: every product of a non-empty subset of words. */
    a->nwords = ((size_t)1 << p) - 1;
    for (size_t s = 1; s <= a->nwords; s++) {
        uint32_t m = 0;
        for (size_t g = 0; g < p; g++)
            if (s & ((size_t)1 << g))
                m ^= w[g];
        a->words[s - 1] = m;
        a->wlp[popcount32(m)]++;
    }
    a->resolution = 0;
    for (size_t L = 1; L <= k && p > 0; L++)
        if (a->wlp[L]) {
            a->resolution = (int)L;
            break;
        }
    return SR_OK;
}

size_t sr_doe_aliases_of(const sr_doe_alias *a, uint32_t effect, uint32_t *out, size_t max)
{
    size_t n = 0;
    for (size_t i = 0; i < a->nwords && n < max; i++)
        out[n++] = effect ^ a->words[i];
    return n;
}

/* Lexicographic comparison of word-length patterns from length 1 up. */
static int wlp_compare(const size_t *x, const size_t *y, size_t k)
{
    for (size_t L = 1; L <= k; L++)
        if (x[L] != y[L])
            return x[L] < y[L] ? -1 : 1;
    return 0;
}

sr_status sr_doe_min_aberration(size_t k, size_t p, uint32_t *gen, sr_error *err)
{
    if (p == 0)
        return SR_OK;
    if (p >= k || k - p > 20 || p > 12)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "2^(%zu-%zu): need 0 < p < k, k-p <= 20, p <= 12", k, p);
    size_t b = k - p;
    /* Candidate generators: base-factor words of length >= 2 (a length-1
     * word would alias a main effect with a base factor). */
    size_t ncand = 0;
    uint32_t *cand = malloc(sizeof *cand * ((size_t)1 << b));
    if (!cand)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "generator candidates");
    for (uint32_t m = 1; m < (1u << b); m++)
        if (popcount32(m) >= 2)
            cand[ncand++] = m;
    if (ncand < p) {
        free(cand);
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "2^(%zu-%zu): only %zu distinct generators exist for %zu base factors",
                            k, p, ncand, b);
    }
    double combos = 1;
    for (size_t i = 0; i < p; i++)
        combos = combos * (double)(ncand - i) / (double)(i + 1);
    if (combos > (double)SR_DOE_MA_SEARCH_MAX) {
        free(cand);
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "2^(%zu-%zu): %.3g generator sets exceed the search limit %lu; "
                            "give the generators (--generators)",
                            k, p, combos, SR_DOE_MA_SEARCH_MAX);
    }
    size_t idx[12];
    for (size_t i = 0; i < p; i++)
        idx[i] = i;
    static _Thread_local sr_doe_alias trial, best;
    uint32_t g[12];
    bool have = false;
    for (;;) {
        for (size_t i = 0; i < p; i++)
            g[i] = cand[idx[i]];
        sr_doe_alias_compute(k, p, g, &trial, NULL);
        if (!have || wlp_compare(trial.wlp, best.wlp, k) < 0) {
            best = trial;
            memcpy(gen, g, p * sizeof *g);
            have = true;
        }
        /* next combination in lexicographic order */
        size_t i = p;
        while (i > 0 && idx[i - 1] == ncand - p + (i - 1))
            i--;
        if (i == 0)
            break;
        idx[i - 1]++;
        for (size_t j = i; j < p; j++)
            idx[j] = idx[j - 1] + 1;
    }
    free(cand);
    return SR_OK;
}

sr_status sr_doe_fractional(size_t k, size_t p, const char *const *gens, sr_doe_design *d,
                            sr_error *err)
{
    if (k < 1 || k > SR_DOE_MAX_FACTORS || (p > 0 && p >= k) || k - p > 20 || p > 12)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "2^(%zu-%zu) is not a valid fractional factorial "
                            "(need 1 <= k <= %d, p < k, k-p <= 20, p <= 12)",
                            k, p, SR_DOE_MAX_FACTORS);
    size_t b = k - p;
    uint32_t gen[SR_DOE_MAX_FACTORS] = {0};
    sr_status s;
    if (gens) {
        for (size_t g = 0; g < p; g++) {
            if ((s = sr_doe_effect_parse(gens[g], b, &gen[g], err)))
                return s;
            if (popcount32(gen[g]) < 2)
                return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                    "generator %c = %s aliases two main effects (need >= 2 "
                                    "base letters)",
                                    sr_doe_letter(b + g), gens[g]);
            for (size_t h = 0; h < g; h++)
                if (gen[h] == gen[g])
                    return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                        "generators %c and %c are both %s (aliased factors)",
                                        sr_doe_letter(b + h), sr_doe_letter(b + g), gens[g]);
        }
    } else if ((s = sr_doe_min_aberration(k, p, gen, err))) {
        return s;
    }
    if ((s = sr_doe_design_alloc(d, (size_t)1 << b, k, err)))
        return s;
    for (size_t i = 0; i < d->n; i++) {
        double *row = d->x + i * k;
        for (size_t j = 0; j < b; j++)
            row[j] = (i >> j) & 1 ? 1.0 : -1.0; /* standard (Yates) order */
        for (size_t g = 0; g < p; g++) {
            double v = 1.0;
            for (size_t j = 0; j < b; j++)
                if (gen[g] & (1u << j))
                    v *= row[j];
            row[b + g] = v;
        }
        d->kind[i] = SR_DOE_PT_FACTORIAL;
    }
    d->p = (int)p;
    memcpy(d->gen, gen, sizeof gen);
    if (p)
        snprintf(d->name, sizeof d->name, "2^(%zu-%zu) fractional factorial", k, p);
    else
        snprintf(d->name, sizeof d->name, "2^%zu full factorial", k);
    return SR_OK;
}
