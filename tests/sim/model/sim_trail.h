/* sim_trail.h — test trails for the vehicle model: a medium-roughness trail
 * synthesised from Table 2.5's mean curve of eq. 2.1 (spectral synth, random
 * phases, seeded), optional flat run-in, and simple obstacles. */
#ifndef SNOWRIDE_TESTS_SIM_TRAIL_H
#define SNOWRIDE_TESTS_SIM_TRAIL_H

#include <math.h>
#include <string.h>
#include "snowride/powerlaw.h"
#include "snowride/profile.h"
#include "snowride/synth.h"

/* length m at 0.05 m spacing (§2.5.1 resampling), x from 0. The first
 * flat_in metres are blended from level (STEP-like) so the IC analysis
 * starts on smooth snow. */
static inline sr_status sim_trail_medium(sr_profile *p, double length, double flat_in, uint64_t seed,
                                         sr_error *err)
{
    size_t n = (size_t)(length / 0.05) + 1;
    sr_status st = sr_profile_init(p, 0.0, 0.05, n);
    if (st)
        return st;
    sr_powerlaw law = sr_powerlaw_trail(SR_TRAIL_MEAN);
    sr_synth_opts o;
    sr_synth_opts_default(&o);
    o.seed = seed;
    st = sr_synth_powerlaw(&law, 0.05, n, &o, p->z, err);
    if (st)
        return st;
    double z0 = p->z[0];
    for (size_t i = 0; i < n; i++) {
        double x = 0.05 * (double)i, w = 1.0;
        if (flat_in > 0 && x < flat_in) {
            double u = x / flat_in;
            w = u * u * (3.0 - 2.0 * u);
        }
        p->z[i] = w * (p->z[i] - z0);
    }
    sr_profile_set_meta(p, "source", "test: eq. 2.1, Table 2.5 mean curve, random phases");
    return SR_OK;
}

/* Level ground with a smooth (cosine) mogul of height h and length L whose
 * start is at x0. */
static inline sr_status sim_trail_mogul(sr_profile *p, double length, double x0, double L, double h)
{
    size_t n = (size_t)(length / 0.05) + 1;
    sr_status st = sr_profile_init(p, 0.0, 0.05, n);
    if (st)
        return st;
    for (size_t i = 0; i < n; i++) {
        double x = 0.05 * (double)i;
        p->z[i] = (x > x0 && x < x0 + L) ? 0.5 * h * (1.0 - cos(2.0 * M_PI * (x - x0) / L)) : 0.0;
    }
    return SR_OK;
}

#endif
