/* test_sim_s2_seat — the seat targets of issue 17 item 1 on the test day's
 * segment 2, and the centre unit inside its travel (issue 17 item 4).
 * The ground is the test day's true S2 profile (fixtures: 130 m synthesised
 * from Table 2.5's mean curve, seed 12, the segment the seed's field run
 * C2P3 stands for); the default and the truth vehicle (the default with the
 * test day's changes, SR_TESTDAY_TRUTH) ride it at 15 m/s under the §5.2
 * P speed control. Verified against the field, not against this code:
 *   - rms Azb / rms Azl within 1.29 +- 20 % (Table 4.3, run C2P3: seat
 *     8.45 over frame 6.57 m/s^2);
 *   - crest factor of Azb (peak@99 % over rms, Table 4.3's definition)
 *     <= 4.0 (field 3.5);
 *   - the centre shock's stroke Dcs never beyond the unit's 90 mm (Table
 *     4.1 full travel; its bumper goes solid there).
 * Printed beside them: the stroke's standard deviation against the field's
 * 17.3 mm (Table 4.4) and its range against the 8-100 mm of section 2.5.2. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/numerics.h"
#include "snowride/sim.h"
#include "snowride/testday.h"
#include "testlib.h"
#include "sim_test_util.h"
#include "sim_protocol_config.h"

#define RATIO_FIELD 1.29 /* Table 4.3: 8.45 / 6.57 */
#define RATIO_TOL 0.20   /* issue 17 item 1 */
#define CREST_MAX 4.0    /* issue 17 item 1 (field 3.5, Table 4.3) */
#define S2_SPEED 15.0    /* m/s: the test day's S2 speed (testday.h) */

static void ride(const sr_vehicle *v, const sr_profile *ground, double length, const char *who,
                 double travel)
{
    sr_sim_config c;
    sim_protocol_config(&c, ground, length - 5.0);
    c.x_start = 0.0; /* the ski pivot on the segment's first limit */
    c.v0 = S2_SPEED;
    c.drive.v_target = S2_SPEED;
    sr_error err;
    sr_error_clear(&err);
    sr_sim_stats st;
    sr_run *r = sim_protocol_run(v, &c, who, &st, &err);
    SR_CHECK(r != NULL, "%s: S2 run completes (%s)", who, r ? "ok" : err.what);
    if (!r)
        return;
    const sr_channel *azb = sr_run_find(r, "Azb"), *azl = sr_run_find(r, "Azl"), *dcs = sr_run_find(r, "Dcs");
    size_t n = (size_t)azb->n, nd = (size_t)dcs->n;
    double rb = sr_rms(azb->data, n), rl = sr_rms(azl->data, (size_t)azl->n);
    double crest = sr_abs_percentile(azb->data, n, 99.0, NULL) / rb, ratio = rb / rl;
    double dmax = sr_max(dcs->data, nd), dmin = sr_min(dcs->data, nd), mean = 0, var = 0;
    for (size_t i = 0; i < nd; i++)
        mean += dcs->data[i] / (double)nd;
    for (size_t i = 0; i < nd; i++)
        var += (dcs->data[i] - mean) * (dcs->data[i] - mean) / (double)nd;
    printf("%s on S2 at %.0f m/s: rms Azb %.2f Azl %.2f m/s^2 (field 8.45, 6.57), Azb/Azl %.3f (field 1.29), "
           "crest Azb %.2f (field 3.5); Dcs %.1f..%.1f mm, mean %.1f, sd %.1f (field 8..100, 40.5, 17.3)\n",
           who, S2_SPEED, rb, rl, ratio, crest, 1e3 * dmin, 1e3 * dmax, 1e3 * mean, 1e3 * sqrt(var));
    SR_CHECK(fabs(ratio / RATIO_FIELD - 1.0) <= RATIO_TOL, "%s: Azb/Azl %.3f within 1.29 +- 20 %%", who, ratio);
    SR_CHECK(crest <= CREST_MAX, "%s: crest factor of Azb %.2f <= %.1f", who, crest, CREST_MAX);
    SR_CHECK(dmax <= travel, "%s: centre stroke %.2f mm <= its %.0f mm travel", who, 1e3 * dmax, 1e3 * travel);
    sr_run_free(r);
}

int main(void)
{
    sr_error err;
    sr_vehicle *v = sim_test_begin_vehicle("sim_s2_seat", &err);
    if (!v)
        return sr_test_end();
    sr_error_clear(&err);
    const sr_testday_segment *s2 = &SR_TESTDAY_SEGMENTS[1];
    SR_CHECK(strcmp(s2->id, "S2") == 0, "the test day's second segment is S2");
    double travel = 0;
    SR_CHECK(sr_vehicle_get(v, "centre.travel", &travel, &err) == SR_OK, "centre.travel (%s)", err.what);
    sr_profile ground;
    if (sr_testday_ground(s2, &ground, &err) != SR_OK) {
        SR_CHECK(0, "S2 ground: %s", err.what);
        sr_vehicle_free(v);
        return sr_test_end();
    }
    ride(v, &ground, s2->length, "default", travel);
    sr_vehicle *t = NULL;
    SR_CHECK(sr_vehicle_load_default(&t, &err) == SR_OK, "truth vehicle (%s)", err.what);
    for (size_t i = 0; t && i < SR_TESTDAY_TRUTH_N; i++)
        SR_CHECK(sr_vehicle_set(t, SR_TESTDAY_TRUTH[i].path, SR_TESTDAY_TRUTH[i].value, &err) == SR_OK,
                 "truth %s (%s)", SR_TESTDAY_TRUTH[i].path, err.what);
    if (t)
        ride(t, &ground, s2->length, "truth", travel);
    sr_vehicle_free(t);
    sr_profile_free(&ground);
    sr_vehicle_free(v);
    return sr_test_end();
}
