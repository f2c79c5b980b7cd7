/* doe_design.c — the design matrix and the full factorial (seed section
 * 5.3.1: "an experiment involving the full factorial design would require
 * 2^9 or 512 trials"). Coded units throughout; eq. 5.1 maps them back. */
#include <stdlib.h>
#include <string.h>
#include <stdio.h>
#include "snowride/doe.h"

void sr_doe_design_free(sr_doe_design *d)
{
    if (!d)
        return;
    free(d->x);
    free(d->kind);
    memset(d, 0, sizeof *d);
}

sr_status sr_doe_design_alloc(sr_doe_design *d, size_t n, size_t k, sr_error *err)
{
    memset(d, 0, sizeof *d);
    if (n == 0 || k == 0 || k > SR_DOE_MAX_FACTORS)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "a design needs at least one run and 1..%d factors (got %zu x %zu)",
                            SR_DOE_MAX_FACTORS, n, k);
    d->x = calloc(n * k, sizeof *d->x);
    d->kind = calloc(n, sizeof *d->kind);
    if (!d->x || !d->kind) {
        sr_doe_design_free(d);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "design of %zu runs", n);
    }
    for (size_t i = 0; i < n; i++)
        d->kind[i] = SR_DOE_PT_OTHER;
    d->n = n;
    d->k = k;
    d->p = -1;
    return SR_OK;
}

sr_status sr_doe_full_factorial(size_t k, size_t levels, sr_doe_design *d, sr_error *err)
{
    if (levels < 2)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "a full factorial needs at least 2 levels (got %zu)", levels);
    double n = 1;
    for (size_t j = 0; j < k; j++)
        n *= (double)levels;
    if (n > 1e7)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "%zu^%zu runs is too large a full factorial", levels, k);
    sr_status s = sr_doe_design_alloc(d, (size_t)n, k, err);
    if (s)
        return s;
    for (size_t i = 0; i < d->n; i++) {
        size_t r = i;
        for (size_t j = 0; j < k; j++) {
            size_t level = r % levels; /* factor 1 fastest: standard order */
            r /= levels;
            d->x[i * k + j] = -1.0 + 2.0 * (double)level / (double)(levels - 1);
        }
        d->kind[i] = SR_DOE_PT_FACTORIAL;
    }
    if (levels == 2)
        d->p = 0;
    snprintf(d->name, sizeof d->name, "%zu^%zu full factorial", levels, k);
    return SR_OK;
}
