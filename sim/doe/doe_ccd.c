/* doe_ccd.c — central composite designs (Box & Wilson 1951), used by the
 * seed's Phase 1 (section 5.3.2: "central composite design (CCD) type,
 * involving 5 levels per factors but requiring only 28 runs" = a 2^(5-1) core,
 * 10 axial and 2 centre points) and its face-centred variant (Fig. 5.7). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "snowride/doe.h"

double sr_doe_ccd_rotatable_alpha(size_t nf)
{
    /* Rotatability (Box & Hunter 1957): alpha = n_F^(1/4), the prediction
     * variance then depends only on the distance from the centre. */
    return pow((double)nf, 0.25);
}

sr_status sr_doe_ccd(size_t k, size_t p, const char *const *gens, double alpha, size_t nc,
                     sr_doe_design *d, sr_error *err)
{
    sr_doe_design core;
    sr_status s = sr_doe_fractional(k, p, gens, &core, err);
    if (s)
        return s;
    if (!(alpha > 0))
        alpha = sr_doe_ccd_rotatable_alpha(core.n);
    if (!isfinite(alpha)) {
        sr_doe_design_free(&core);
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "CCD axial distance must be finite");
    }
    size_t n = core.n + 2 * k + nc;
    if ((s = sr_doe_design_alloc(d, n, k, err))) {
        sr_doe_design_free(&core);
        return s;
    }
    memcpy(d->x, core.x, core.n * k * sizeof *d->x);
    for (size_t i = 0; i < core.n; i++)
        d->kind[i] = SR_DOE_PT_FACTORIAL;
    for (size_t j = 0; j < k; j++)
        for (size_t sgn = 0; sgn < 2; sgn++) {
            size_t i = core.n + 2 * j + sgn;
            d->x[i * k + j] = sgn ? alpha : -alpha;
            d->kind[i] = SR_DOE_PT_AXIAL;
        }
    for (size_t i = core.n + 2 * k; i < n; i++)
        d->kind[i] = SR_DOE_PT_CENTRE;
    d->alpha = alpha;
    d->p = -1; /* not a two-level design any more */
    memcpy(d->gen, core.gen, sizeof d->gen);
    snprintf(d->name, sizeof d->name, "%s CCD (alpha %.4g, %zu centre)",
             fabs(alpha - 1.0) < 1e-12 ? "face-centred" : "central composite", alpha, nc);
    sr_doe_design_free(&core);
    return SR_OK;
}
