/* test_sim_behaviour — the vehicle does what a snowmobile does (issue 6):
 * a drive-torque step pitches the frame nose-up (phi_c < 0) and sends the
 * rear pivot arm Dp across its travel towards its rear stop (section 2.3:
 * drive torque / rear suspension coupling through the track tensions);
 * braking reverses both;
 * over a 0.6 m mogul at speed the vehicle leaves the ground (every contact
 * force zero for a span) and lands without divergence; the P speed
 * controller of §5.2 holds 15 m/s within 0.3 m/s over 33 m of a
 * segment-2-like trail (Table 2.5 mean curve). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "snowride/numerics.h"
#include "snowride/sim.h"
#include "testlib.h"
#include "sim_test_util.h"
#include "sim_trail.h"
#include "sim_protocol_config.h"

static sr_run *run_case(const sr_vehicle *v, sr_sim_config *cfg, const char *label)
{
    sr_sim *s;
    sr_error err;
    sr_status st = sr_sim_new(v, cfg, &s, &err);
    SR_CHECK(st == SR_OK, "%s: configuration accepted (%s)", label, st ? err.what : "ok");
    if (st)
        return NULL;
    sr_run *run = sr_run_new(label);
    sr_sim_stats stats;
    st = sr_sim_run(s, NULL, run, &stats, &err);
    SR_CHECK(st == SR_OK, "%s: run completes (%s)", label, st ? err.what : "ok");
    printf("%s: %.2f s, %.2f m, %llu steps, %llu RHS\n", label, stats.t_end, stats.distance,
           (unsigned long long)stats.steps, (unsigned long long)stats.rhs_evals);
    sr_sim_free(s);
    if (st) {
        sr_run_free(run);
        return NULL;
    }
    return run;
}

static const sr_channel *ch(const sr_run *r, const char *n) { return sr_run_find(r, n); }

int main(void)
{
    sr_error err;
    sr_vehicle *v = sim_test_begin_vehicle("sim_behaviour", &err);
    if (!v)
        return sr_test_end();
    double dp_travel;
    sr_vehicle_get(v, "pivot_arm.travel", &dp_travel, &err);
    sr_profile flat;
    sim_trail_mogul(&flat, 60.0, 1e9, 1.0, 0.0);

    /* 1. full-throttle torque step at 5 m/s: 0 -> 600 N m at 0.3 s */
    static const double tt[2] = {0.30, 0.35}, tq[2] = {0.0, 600.0};
    sr_sim_config c;
    sim_test_config(&c, &flat, 5.0);
    c.duration = 1.5;
    c.rate = 100;
    sim_test_torque_table(&c, tt, tq, 2);
    sr_run *r = run_case(v, &c, "torque step");
    if (r) {
        const sr_channel *ph = ch(r, "phi_c"), *dp = ch(r, "Dp");
        double ph0 = ph->data[0], phmin = sr_min(ph->data, (size_t)ph->n), dpmax = sr_max(dp->data, (size_t)dp->n);
        printf("  phi_c %.4f -> min %.4f rad; Dp max %.1f mm (stop at %.1f mm)\n", ph0, phmin, 1e3 * dpmax,
               1e3 * dp_travel);
        SR_CHECK(phmin < -0.05, "torque step pitches nose-up: phi_c down to %.3f rad", phmin);
        /* Dp rises from its static ~1 mm across at least 90 % of its travel
         * towards the stop at dp_travel. (Issue 17's rear torsion rate, 9.7
         * kN/m at the rail instead of 6.3 with the centre motion ratio 0.45,
         * holds it 2.6 mm short of contact under this 600 N m step; with
         * 6.3 kN/m it went 13.6 mm into the rubber.) */
        SR_CHECK(dpmax >= 0.9 * dp_travel, "Dp goes towards its rear stop (%.1f >= 0.9 x %.1f mm)", 1e3 * dpmax,
                 1e3 * dp_travel);
        sr_run_free(r);
    }

    /* 2. braking at 15 m/s: 600 N m from 0.3 s */
    sim_test_config(&c, &flat, 15.0);
    c.duration = 1.5;
    c.rate = 100;
    c.drive.mode = SR_DRIVE_NONE;
    c.drive.brake_torque = 600.0;
    c.drive.brake_on = 0.3;
    c.drive.brake_off = 10.0;
    r = run_case(v, &c, "braking");
    if (r) {
        const sr_channel *ph = ch(r, "phi_c"), *dp = ch(r, "Dp"), *vx = ch(r, "Vxl");
        int64_t i0 = 25; /* 0.25 s, before the brake */
        double phmax = sr_max(ph->data + 40, (size_t)(ph->n - 40)), dpmin = sr_min(dp->data + 40, (size_t)(dp->n - 40));
        printf("  phi_c %.4f -> max %.4f rad; Dp %.2f -> min %.2f mm; V %.2f -> %.2f m/s\n", ph->data[i0], phmax,
               1e3 * dp->data[i0], 1e3 * dpmin, vx->data[0], vx->data[vx->n - 1]);
        SR_CHECK(phmax > ph->data[i0] + 0.002, "braking pitches nose-down (phi_c up by %.4f rad)", phmax - ph->data[i0]);
        SR_CHECK(dpmin <= 0.0, "Dp goes to its front stop (%.2f mm <= 0)", 1e3 * dpmin);
        SR_CHECK(vx->data[vx->n - 1] < vx->data[0] - 2.0, "the vehicle slows down");
        sr_run_free(r);
    }

    /* 3. 0.6 m mogul (6 m long) at 12 m/s under the P controller */
    sr_profile mog;
    sim_trail_mogul(&mog, 60.0, 10.0, 6.0, 0.6);
    sim_test_config(&c, &mog, 12.0);
    c.distance = 30.0;
    c.rate = 200;
    c.drive.mode = SR_DRIVE_SPEED_P;
    c.drive.v_target = 12.0;
    c.drive.kp = 500;
    c.drive.tau_max = 800;
    c.drive.tau_min = -400;
    r = run_case(v, &c, "mogul");
    if (r) {
        const sr_channel *fs = ch(r, "F_ski"), *fr = ch(r, "F_rail"), *zg = ch(r, "Zg");
        int64_t run = 0, best = 0;
        for (int64_t i = 0; i < fs->n; i++) {
            run = (fs->data[i] == 0.0 && fr->data[i] == 0.0) ? run + 1 : 0;
            if (run > best)
                best = run;
        }
        double air = (double)best / c.rate;
        printf("  airborne %.3f s, Zg max %.3f m, final Zg %.3f m\n", air, sr_max(zg->data, (size_t)zg->n),
               zg->data[zg->n - 1]);
        SR_CHECK(air > 0.2, "airborne span with every contact force zero: %.3f s", air);
        /* landed: over the last 0.5 s the snow carries the weight again
         * (mean contact force within 25 % of m g; the pitch still rings) */
        int64_t n5 = (int64_t)(0.5 * c.rate), i5 = fs->n - n5;
        double sum = 0;
        for (int64_t i = i5; i < fs->n; i++)
            sum += fs->data[i] + fr->data[i];
        double W = 3432.9;
        printf("  mean contact force over the last 0.5 s: %.0f N (weight %.0f N)\n", sum / (double)n5, W);
        SR_CHECK(fabs(sum / (double)n5 - W) < 0.25 * W, "lands: the snow carries the weight again");
        size_t bad;
        SR_CHECK(sr_all_finite(zg->data, (size_t)zg->n, &bad), "no divergence");
        sr_run_free(r);
    }
    sr_profile_free(&mog);

    /* 4. P controller, 15 m/s over 33 m of a segment-2-like trail */
    sr_profile trail;
    SR_CHECK(sim_trail_medium(&trail, 45.0, 3.0, 2, &err) == SR_OK, "trail synthesised");
    sim_protocol_config(&c, &trail, 33.0);
    c.rate = 200;
    r = run_case(v, &c, "P controller");
    if (r) {
        const sr_channel *vx = ch(r, "Vxl");
        double lo = sr_min(vx->data, (size_t)vx->n), hi = sr_max(vx->data, (size_t)vx->n);
        printf("  Vxl %.3f .. %.3f m/s\n", lo, hi);
        SR_CHECK(lo >= 14.7 && hi <= 15.3, "speed held within 15 +- 0.3 m/s (%.3f .. %.3f)", lo, hi);
        sr_run_free(r);
    }
    /* 5. divergence detection: the same run with the snow strip cut to
     * 22 mm must stop with SR_E_NUMERIC naming the time and the state */
    c.max_penetration = 0.022; /* the IC sits at 19 mm; the trail pushes deeper */
    sr_sim *s;
    if (sr_sim_new(v, &c, &s, &err) == SR_OK) {
        sr_run *rr = sr_run_new("strip");
        sr_sim_stats stats;
        sr_status st = sr_sim_run(s, NULL, rr, &stats, &err);
        printf("  %s\n", err.what);
        SR_CHECK(st == SR_E_NUMERIC && strstr(err.what, "diverged at t =") && strstr(err.what, "beyond the") &&
                     strstr(err.what, "phi_c="),
                 "penetration beyond the strip stops the run with time and state");
        SR_CHECK(rr->nchannels == 0, "nothing written into the run after a divergence");
        sr_run_free(rr);
        sr_sim_free(s);
    }
    sr_profile_free(&trail);
    sr_profile_free(&flat);
    sr_vehicle_free(v);
    return sr_test_end();
}
