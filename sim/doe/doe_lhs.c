/* doe_lhs.c — Latin hypercube sampling (McKay, Beckman & Conover 1979), the
 * "space filling" design of the seed's Fig. 5.8 (30 trials over K_r, D_r).
 * Deterministic: GSL's mt19937 seeded by the caller. */
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <stdio.h>
#include <stdlib.h>
#include "snowride/doe.h"

sr_status sr_doe_lhs(size_t k, size_t n, unsigned long seed, sr_doe_design *d, sr_error *err)
{
    if (n < 2)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "a Latin hypercube needs at least 2 runs (got %zu)", n);
    sr_status s = sr_doe_design_alloc(d, n, k, err);
    if (s)
        return s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    size_t *perm = malloc(n * sizeof *perm);
    if (!rng || !perm) {
        gsl_rng_free(rng);
        free(perm);
        sr_doe_design_free(d);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "Latin hypercube of %zu runs", n);
    }
    gsl_rng_set(rng, seed);
    for (size_t j = 0; j < k; j++) {
        for (size_t i = 0; i < n; i++)
            perm[i] = i;
        gsl_ran_shuffle(rng, perm, n, sizeof *perm);
        for (size_t i = 0; i < n; i++) {
            /* stratum perm[i] of n equal ones over [-1, 1], uniform inside */
            double u = ((double)perm[i] + gsl_rng_uniform(rng)) / (double)n;
            d->x[i * k + j] = -1.0 + 2.0 * u;
        }
    }
    gsl_rng_free(rng);
    free(perm);
    snprintf(d->name, sizeof d->name, "Latin hypercube (%zu runs, seed %lu)", n, seed);
    return SR_OK;
}
