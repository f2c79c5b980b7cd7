/* test_truth_directions.c — the test day's truth vehicle differs from the
 * default in known directions, and the validation metrics find them (issue
 * 8: "the ratios must not be 1"). One pass over segment S2 of the embedded
 * day (130 m, 15 m/s) by the truth vehicle, then the default vehicle driven
 * by the truth pass's own drive torque from rest (as the pipeline drives
 * its simulations), compared on the true ground by distance:
 *   centre spring stiffer in the truth  -> Dcs mean: sim/field > 1
 *   front coils softer in the truth     -> Dll, Dlr mean: sim/field < 1
 *   stickier snow (more rail drag)      -> Vxl initial slope: sim/field > 1
 * Physics: a stiffer spring under the same load compresses less (Hooke); with
 * the same torque and less resistance the default accelerates faster. The
 * truth's lower grip (traction.scale 0.8) does not add to that sign: the same
 * torque carries the same force at more slip (0.94 -> 0.98 with the springs
 * alone; fixtures/testday_truth.c), so the slope tests the drag.
 * Re-checked with the fixed test day (issue 13: the rest before the launch
 * carries no torque now): on S2 the ratios are Dcs 1.20, Dll and Dlr 0.86,
 * Vxl initial slope 1.07 (1.12 with the old rest's early launch). The slope
 * holds on S2 and S4 for the drag's reason, but reverses on S1 (0.82-0.93,
 * the pipeline's Sim_torque at 7 m/s over moguls): it stays asserted here,
 * on S2 only, and the pipeline test detects the drag by the torque needed
 * at the same speed instead (validate/detect.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/compare.h"
#include "snowride/sim.h"
#include "snowride/testday.h"
#include "testlib.h"

/* The default vehicle over the ground, replaying the truth's tau_b. */
static sr_run *default_replay(const sr_profile *ground, const sr_run *truth)
{
    const sr_channel *tb = sr_run_find(truth, "tau_b");
    if (!tb)
        return NULL;
    size_t n = (size_t)tb->n;
    double *t = malloc(n * sizeof *t);
    for (size_t i = 0; i < n; i++)
        t[i] = sr_channel_time(tb, (int64_t)i);
    sr_vehicle *v = NULL;
    sr_error e;
    sr_error_clear(&e);
    sr_run *out = NULL;
    if (sr_vehicle_load_default(&v, &e) == SR_OK) {
        sr_sim_config cfg;
        sr_sim_config_init(&cfg);
        cfg.ground.profile = ground;
        cfg.drive.mode = SR_DRIVE_TORQUE_TABLE;
        cfg.drive.table_t = t;
        cfg.drive.table_tau = tb->data;
        cfg.drive.table_n = n;
        cfg.v0 = 0;
        cfg.x_start = 0;
        cfg.duration = t[n - 1];
        cfg.rate = 500;
        sr_sim *s = NULL;
        out = sr_run_new("default");
        if (sr_sim_new(v, &cfg, &s, &e) != SR_OK || sr_sim_run(s, NULL, out, NULL, &e) != SR_OK) {
            printf("default replay failed: %s\n", e.what);
            sr_run_free(out);
            out = NULL;
        }
        sr_sim_free(s);
    } else {
        printf("default vehicle: %s\n", e.what);
    }
    sr_vehicle_free(v);
    free(t);
    return out;
}

int main(void)
{
    sr_test_begin("truth_directions");
    const sr_testday_segment *s2 = &SR_TESTDAY_SEGMENTS[1];
    SR_CHECK(strcmp(s2->id, "S2") == 0, "segment 2 is S2");
    sr_profile ground;
    sr_error e;
    sr_error_clear(&e);
    SR_CHECK(sr_testday_ground(s2, &ground, &e) == SR_OK, "ground of S2 (%s)", e.what);
    sr_run *truth = NULL;
    sr_status st = sr_testday_truth_run(s2, &ground, 1.0, "C2P1", &truth, &e);
    SR_CHECK(st == SR_OK, "truth pass (%s)", e.what);
    sr_run *def = truth ? default_replay(&ground, truth) : NULL;
    SR_CHECK(def != NULL, "default vehicle replays the truth's torque");
    if (truth && def) {
        const sr_run *runs[2] = {truth, def};
        static const char *const ch[] = {"Dcs", "Dll", "Dlr", "Vxl", "Azl"};
        sr_cmp_opts o;
        sr_cmp_opts_default(&o);
        o.channels = ch;
        o.nchannels = 5;
        sr_cmp *c = NULL;
        st = sr_cmp_run(runs, NULL, 2, &o, "truth", &c, &e);
        SR_CHECK(st == SR_OK, "compare (%s)", e.what);
        if (c) {
            char note[SR_CMP_NOTE];
            double dcs = sr_cmp_ratio(sr_cmp_find(c, "Dcs"), SR_CM_MEAN, 1, note, sizeof note);
            double dll = sr_cmp_ratio(sr_cmp_find(c, "Dll"), SR_CM_MEAN, 1, note, sizeof note);
            double dlr = sr_cmp_ratio(sr_cmp_find(c, "Dlr"), SR_CM_MEAN, 1, note, sizeof note);
            double vx = sr_cmp_ratio(sr_cmp_find(c, "Vxl"), SR_CM_INIT_SLOPE, 1, note, sizeof note);
            printf("ratios default/truth: Dcs mean %.3f, Dll mean %.3f, Dlr mean %.3f, "
                   "Vxl initial slope %.3f\n", dcs, dll, dlr, vx);
            SR_CHECK(dcs > 1.05, "stiffer truth centre spring: Dcs mean ratio %.3f > 1.05", dcs);
            SR_CHECK(dll < 0.95, "softer truth front coils: Dll mean ratio %.3f < 0.95", dll);
            SR_CHECK(dlr < 0.95, "softer truth front coils: Dlr mean ratio %.3f < 0.95", dlr);
            SR_CHECK(vx > 1.02, "stickier truth snow: Vxl initial slope ratio %.3f > 1.02", vx);
            sr_cmp_free(c);
        }
    }
    sr_run_free(truth);
    sr_run_free(def);
    sr_profile_free(&ground);
    return sr_test_end();
}
