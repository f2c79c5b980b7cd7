/* test_sim_driveline — the drive line, the stops and the end of a run that
 * cannot go on (issue 17 item 4). Verified against:
 *   - the axle speed limit written anew here from its three parameters,
 *     w_max = engine.max_speed / (cvt.high_ratio chaincase.ratio): over the
 *     test day's 0.52 m mogul at 11 m/s (the case that spun the axle to
 *     1411 rad/s in the air) the axle never passes w_max;
 *   - the model's own need, about 240 rad/s at 22 m/s (22 / r_b): a P
 *     controller on level snow still reaches 22 m/s;
 *   - Table 4.1's 90 mm full travel of the centre unit: over the mogul its
 *     stroke stays inside it (the bumper goes solid there; the linear stop
 *     from 90 mm it replaced let it reach 142 mm);
 *   - a 2 m wall: the run ends with a "flipped" or "stalled" error within
 *     1 simulated second of the sled stopping (the message carries the time
 *     and the state), not after 66.7 s at X = -1012 m. */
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

static sr_status run(const sr_vehicle *v, const sr_sim_config *c, sr_run **out, sr_error *err)
{
    sr_sim *s = NULL;
    *out = sr_run_new("driveline");
    sr_status st = sr_sim_new(v, c, &s, err);
    if (!st)
        st = sr_sim_run(s, NULL, *out, NULL, err);
    sr_sim_free(s);
    if (st) {
        sr_run_free(*out);
        *out = NULL;
    }
    return st;
}

static void p_drive(sr_sim_config *c, double v)
{
    c->drive.mode = SR_DRIVE_SPEED_P;
    c->drive.v_target = v;
    c->drive.kp = 500;
    c->drive.tau_max = 800;
    c->drive.tau_min = -400;
}

int main(void)
{
    sr_error err;
    sr_vehicle *v = sim_test_begin_vehicle("sim_driveline", &err);
    if (!v)
        return sr_test_end();
    double we, rc, rk, rb, travel;
    sr_vehicle_get(v, "drive.engine.max_speed", &we, &err);
    sr_vehicle_get(v, "drive.cvt.high_ratio", &rc, &err);
    sr_vehicle_get(v, "drive.chaincase.ratio", &rk, &err);
    sr_vehicle_get(v, "track.axle.radius", &rb, &err);
    sr_vehicle_get(v, "centre.travel", &travel, &err);
    double wmax = we / (rc * rk);
    printf("axle speed limit %.1f rad/s (belt %.1f m/s); 22 m/s needs %.1f rad/s\n", wmax, wmax * rb, 22.0 / rb);
    SR_CHECK(wmax > 22.0 / rb, "limit %.0f rad/s above the %.0f rad/s of 22 m/s", wmax, 22.0 / rb);

    /* 1. the test day's mogul: 0.52 m, 6 m long, at 11 m/s */
    sr_profile mog;
    sim_trail_mogul(&mog, 80.0, 10.0, 6.0, 0.52);
    sr_sim_config c;
    sim_test_config(&c, &mog, 11.0);
    c.distance = 40.0;
    p_drive(&c, 11.0);
    sr_run *r;
    sr_status st = run(v, &c, &r, &err);
    SR_CHECK(st == SR_OK, "mogul run completes (%s)", st ? err.what : "ok");
    if (r) {
        const sr_channel *pb = sr_run_find(r, "phi_pb"), *vx = sr_run_find(r, "Vxl"), *dc = sr_run_find(r, "Dcs");
        double pbmax = sr_max(pb->data, (size_t)pb->n), vmax = sr_max(vx->data, (size_t)vx->n);
        double dcmax = sr_max(dc->data, (size_t)dc->n);
        printf("mogul: axle up to %.1f rad/s, speed up to %.2f m/s (start 11), centre unit up to %.1f mm\n", pbmax,
               vmax, 1e3 * dcmax);
        SR_CHECK(pbmax <= wmax * (1 + 1e-3), "axle %.1f rad/s <= limit %.1f rad/s", pbmax, wmax);
        SR_CHECK(dcmax <= travel, "mogul: centre stroke %.2f mm <= its %.0f mm travel", 1e3 * dcmax,
                 1e3 * travel);
        sr_run_free(r);
    }

    /* 2. level snow, 20 -> 22 m/s: the limit leaves the model's range */
    sr_profile flat;
    sim_trail_mogul(&flat, 400.0, 1e9, 1.0, 0.0);
    sim_test_config(&c, &flat, 20.0);
    c.distance = 200.0;
    c.rate = 50;
    p_drive(&c, 22.0);
    st = run(v, &c, &r, &err);
    SR_CHECK(st == SR_OK, "22 m/s run completes (%s)", st ? err.what : "ok");
    if (r) {
        const sr_channel *vx = sr_run_find(r, "Vxl");
        double vend = vx->data[vx->n - 1];
        printf("level snow: %.2f m/s after 200 m (target 22)\n", vend);
        SR_CHECK(vend > 21.5, "reaches 22 m/s (%.2f)", vend);
        sr_run_free(r);
    }

    /* 3. a 2 m wall at x = 20 m, met at 11 m/s */
    sr_profile wall;
    sr_profile_init(&wall, 0.0, 0.05, (size_t)(80.0 / 0.05) + 1);
    for (size_t i = 0; i < wall.n; i++) {
        double x = 0.05 * (double)i;
        wall.z[i] = x < 20.0 ? 0.0 : (x < 20.1 ? 20.0 * (x - 20.0) : 2.0);
    }
    sim_test_config(&c, &wall, 11.0);
    c.distance = 60.0;
    c.rate = 100;
    p_drive(&c, 11.0);
    st = run(v, &c, &r, &err);
    SR_CHECK(st != SR_OK, "the run over the wall does not complete");
    if (st) {
        printf("wall: %s\n", err.what);
        const char *at = strstr(err.what, "at t = ");
        double t = at ? atof(at + 7) : HUGE_VAL;
        bool why = strstr(err.what, "flipped") || strstr(err.what, "stalled");
        SR_CHECK(why && strstr(err.what, "state:"), "message says flipped or stalled and gives the state");
        /* the wall is met after about 15 m / 11 m/s = 1.4 s; it stops the
         * sled at once, and the run must end within 1 s of that */
        SR_CHECK(t <= 15.0 / 11.0 + 0.5 + 1.0, "ended at t = %.2f s, within 1 s of meeting the wall", t);
    }
    sr_run_free(r);
    sr_profile_free(&mog);
    sr_profile_free(&flat);
    sr_profile_free(&wall);
    sr_vehicle_free(v);
    return sr_test_end();
}
