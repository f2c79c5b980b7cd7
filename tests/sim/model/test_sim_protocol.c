/* test_sim_protocol — plausibility on the seed's reference protocol (§5.2):
 * 33 m of a medium-roughness trail synthesised from Table 2.5's mean curve
 * (eq. 2.1), 15 m/s held by the P controller, start from the IC analysis.
 * The seed's reference run gave rms Azb = 4.143 m/s^2 (§5.3); our
 * realisation of the same spectrum (synth seed 1, the one bench/sim_protocol
 * times) must land in 2.5-6.5 m/s^2 with no NaN and a peak snow penetration
 * under 50 mm. Other realisations of the mean curve over 33 m give 4.8 to
 * 9.7 m/s^2 (seeds 1-8; test_sim_seat_driver judges them against the
 * field's Table 4.3, docs/sim/model.md section 8a): a 33 m window holds only
 * a few harmonics in the 1-4 Hz range of the body modes at 15 m/s, and the
 * seed's own measured segment-2 Azb was 8.45 m/s^2 rms (Table 4.3). */
#include <math.h>
#include <stdio.h>
#include "snowride/numerics.h"
#include "snowride/sim.h"
#include "testlib.h"
#include "sim_test_util.h"
#include "sim_trail.h"
#include "sim_protocol_config.h"

#define AZB_LO 2.5    /* issue 6: band around the seed's 4.14 m/s^2 */
#define AZB_HI 6.5
#define PEN_MAX 0.05  /* m: issue 6 */

int main(void)
{
    sr_error err;
    sr_vehicle *v = sim_test_begin_vehicle("sim_protocol", &err);
    if (!v)
        return sr_test_end();
    for (uint64_t seed = 1; seed <= 1; seed++) {
        sr_profile trail;
        SR_CHECK(sim_trail_medium(&trail, 40.0, 3.0, seed, &err) == SR_OK, "trail %llu", (unsigned long long)seed);
        sr_sim_config c;
        sim_protocol_config(&c, &trail, 33.0);
        sr_sim_stats stats;
        sr_run *r = sim_protocol_run(v, &c, "protocol", &stats, &err);
        SR_CHECK(r != NULL, "seed %llu: run completes (%s)", (unsigned long long)seed, r ? "ok" : err.what);
        if (r) {
            const sr_channel *azb = sr_run_find(r, "Azb");
            size_t bad = 0;
            bool finite = true;
            for (size_t k = 0; k < r->nchannels; k++)
                finite = finite && sr_all_finite(r->channels[k].data, (size_t)r->channels[k].n, &bad);
            double rms = sr_rms(azb->data, (size_t)azb->n);
            printf("seed %llu: rms Azb %.3f m/s^2 (seed's reference 4.143), peak penetration %.1f mm, "
                   "%llu steps, %llu RHS\n", (unsigned long long)seed, rms, 1e3 * stats.pen_max,
                   (unsigned long long)stats.steps, (unsigned long long)stats.rhs_evals);
            SR_CHECK(finite, "seed %llu: every channel finite", (unsigned long long)seed);
            SR_CHECK(rms >= AZB_LO && rms <= AZB_HI, "seed %llu: rms Azb %.3f in [%.1f, %.1f] m/s^2",
                     (unsigned long long)seed, rms, AZB_LO, AZB_HI);
            SR_CHECK(stats.pen_max < PEN_MAX, "seed %llu: peak penetration %.1f mm < 50 mm",
                     (unsigned long long)seed, 1e3 * stats.pen_max);
            sr_check_close("distance", stats.distance, 33.0, 0.05, "the run stops at 33 m (one sample)");
        }
        sr_run_free(r);
        sr_profile_free(&trail);
    }
    sr_vehicle_free(v);
    return sr_test_end();
}
