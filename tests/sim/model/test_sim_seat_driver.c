/* test_sim_seat_driver — the seat and driver ride like the field's (issue 17
 * item 1). On the seed's reference protocol (§5.2: 33 m of a medium trail
 * synthesised from Table 2.5's mean curve, 15 m/s, P speed control) over
 * synthesis seeds 1-8, the seat response relative to the frame response is
 * judged against the field, not against the seed's ADAMS model:
 *   - rms Azb / rms Azl within 1.29 +- 20 % on every seed (Table 4.3, run
 *     C2P3: seat 8.45 over frame 6.57 m/s^2 = 1.29);
 *   - crest factor of Azb (peak@99 % over rms, the definition of Table 4.3)
 *     <= 4.0 on every seed (field 3.5);
 *   - the centre shock's stroke Dcs never beyond the unit's 90 mm (Table
 *     4.1 full travel; issue 17 item 4).
 * The reference figures come from the seed's field table, not from this
 * code. Printed per seed: rms Azb and Azl, the ratio, the crest factor, the
 * fraction of samples with the driver off the seat and the largest seat
 * force (landings); the median and range of rms Azb go in docs/sim/model.md
 * beside the seed's ADAMS 4.14 m/s^2. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/numerics.h"
#include "snowride/sim.h"
#include "testlib.h"
#include "sim_test_util.h"
#include "sim_trail.h"
#include "sim_protocol_config.h"

#define NSEEDS 8
#define RATIO_FIELD 1.29   /* Table 4.3: 8.45 / 6.57 */
#define RATIO_TOL 0.20     /* issue 17 item 1 */
#define CREST_MAX 4.0      /* issue 17 item 1 (field 3.5, Table 4.3) */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(void)
{
    sr_error err;
    sr_vehicle *v = sim_test_begin_vehicle("sim_seat_driver", &err);
    if (!v)
        return sr_test_end();
    double rms_b[NSEEDS], rms_l[NSEEDS], worst_ratio_dev = 0, worst_crest = 0, travel = 0;
    SR_CHECK(sr_vehicle_get(v, "centre.travel", &travel, &err) == SR_OK, "centre.travel");
    int nok = 0;
    for (int seed = 1; seed <= NSEEDS; seed++) {
        sr_profile trail;
        if (sim_trail_medium(&trail, 40.0, 3.0, (uint64_t)seed, &err) != SR_OK) {
            SR_CHECK(0, "trail %d: %s", seed, err.what);
            continue;
        }
        sr_sim_config c;
        sim_protocol_config(&c, &trail, 33.0);
        sr_sim_stats stats;
        sr_run *r = sim_protocol_run(v, &c, "protocol", &stats, &err);
        SR_CHECK(r != NULL, "seed %d: run completes (%s)", seed, r ? "ok" : err.what);
        if (r) {
            const sr_channel *azb = sr_run_find(r, "Azb"), *azl = sr_run_find(r, "Azl"),
                             *fs = sr_run_find(r, "F_seat"), *dcs = sr_run_find(r, "Dcs");
            size_t n = (size_t)azb->n, off = 0;
            double fsmax = 0;
            for (size_t i = 0; i < n; i++) {
                off += fs->data[i] <= 0.0;
                fsmax = fs->data[i] > fsmax ? fs->data[i] : fsmax;
            }
            double rb = sr_rms(azb->data, n), rl = sr_rms(azl->data, (size_t)azl->n);
            double crest = sr_abs_percentile(azb->data, n, 99.0, NULL) / rb, ratio = rb / rl;
            double dmax = sr_max(dcs->data, (size_t)dcs->n);
            rms_l[nok] = rl;
            rms_b[nok++] = rb;
            printf("seed %d: rms Azb %.3f Azl %.3f m/s^2, Azb/Azl %.3f (field 1.29), crest Azb %.2f "
                   "(field 3.5), off the seat %.1f %% of samples, largest seat force %.0f N, centre stroke up to %.2f mm\n",
                   seed, rb, rl, ratio, crest, 100.0 * (double)off / (double)n, fsmax, 1e3 * dmax);
            double dev = fabs(ratio / RATIO_FIELD - 1.0);
            worst_ratio_dev = dev > worst_ratio_dev ? dev : worst_ratio_dev;
            worst_crest = crest > worst_crest ? crest : worst_crest;
            SR_CHECK(dev <= RATIO_TOL, "seed %d: Azb/Azl %.3f within 1.29 +- 20 %%", seed, ratio);
            SR_CHECK(crest <= CREST_MAX, "seed %d: crest factor of Azb %.2f <= %.1f", seed, crest, CREST_MAX);
            SR_CHECK(dmax <= travel, "seed %d: centre stroke %.2f mm <= its %.0f mm travel", seed, 1e3 * dmax,
                     1e3 * travel);
        }
        sr_run_free(r);
        sr_profile_free(&trail);
    }
    if (nok > 0) {
        qsort(rms_b, (size_t)nok, sizeof rms_b[0], cmp_double);
        qsort(rms_l, (size_t)nok, sizeof rms_l[0], cmp_double);
        double med = nok % 2 ? rms_b[nok / 2] : 0.5 * (rms_b[nok / 2 - 1] + rms_b[nok / 2]);
        double medl = nok % 2 ? rms_l[nok / 2] : 0.5 * (rms_l[nok / 2 - 1] + rms_l[nok / 2]);
        printf("rms Azl over %d seeds: median %.2f, range %.2f-%.2f m/s^2 (field segment 2 6.57)\n", nok, medl,
               rms_l[0], rms_l[nok - 1]);
        printf("rms Azb over %d seeds: median %.2f, range %.2f-%.2f m/s^2 (seed's ADAMS model 4.14, "
               "field segment 2 8.45); worst Azb/Azl deviation %.1f %%, worst crest %.2f\n",
               nok, med, rms_b[0], rms_b[nok - 1], 100.0 * worst_ratio_dev, worst_crest);
    }
    sr_vehicle_free(v);
    return sr_test_end();
}
