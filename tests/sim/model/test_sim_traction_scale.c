/* test_sim_traction_scale — the snow-condition factor traction.scale on the
 * longitudinal force of eq. 3.16 (§3.2.3; docs/sim/model.md §3):
 *   - it is a parameter of the vehicle file with its provenance, --set works,
 *     an unknown path and a negative value still fail;
 *   - in the model, the force at a given slip and rail normal load is
 *     scale x eq. 3.16 (0.5 halves it, driving and braking), the load and
 *     the slip themselves unchanged;
 *   - at rest (zero slip, eq. 3.16 is 0 there) nothing changes: the whole
 *     right-hand side is bit-identical;
 *   - with half the traction the same launch torque needs more slip (the
 *     belt must slip further up the curve of eq. 3.16 to carry the load). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include "snowride/numerics.h"
#include "snowride/sim.h"
#include "testlib.h"
#include "sim_test_util.h"

/* Relative agreement of the model's F_lon with scale x eq. 3.16 at the
 * state's own slip and load: the same double operations, a few ulps. */
#define TOL_LAW 1e-12

static sr_sim *make_sim(const sr_vehicle *v, double v0)
{
    sr_sim_config c;
    sr_sim_config_init(&c);
    c.v0 = v0;
    sr_sim *s = NULL;
    sr_error err;
    sr_status st = sr_sim_new(v, &c, &s, &err);
    SR_CHECK(st == SR_OK, "simulation object (%s)", st ? err.what : "ok");
    return st == SR_OK ? s : NULL;
}

/* Outputs at the flat-ground equilibrium at speed v0 with the belt speed
 * multiplied by belt_factor (1.2: 20 % slip, driving; 0.7: braking). */
static bool outputs(const sr_vehicle *v, double v0, double belt_factor, sr_sim_outputs *o,
                    double dydt[SR_SIM_NY])
{
    sr_sim *s = make_sim(v, v0);
    if (!s)
        return false;
    double y[SR_SIM_NY];
    sr_error err;
    sr_status st = sr_sim_equilibrium(s, 0.0, v0, y, &err);
    SR_CHECK(st == SR_OK, "equilibrium at %g m/s (%s)", v0, st ? err.what : "ok");
    y[SR_SIM_V(SR_Q_PHI_B)] *= belt_factor;
    if (st == SR_OK)
        st = sr_sim_outputs_at(s, 0.0, y, o);
    if (st == SR_OK && dydt)
        st = sr_sim_rhs(s, 0.0, y, dydt);
    sr_sim_free(s);
    return st == SR_OK;
}

/* Mean slip over a 1 s launch from rest under a 140 N m torque step (the
 * test day's driver limit). */
static double launch_slip(const sr_vehicle *v, const sr_profile *flat)
{
    static const double tt[2] = {0.1, 0.15}, tq[2] = {0.0, 140.0};
    sr_sim_config c;
    sim_test_config(&c, flat, 0.0);
    c.duration = 1.15;
    c.rate = 100;
    sim_test_torque_table(&c, tt, tq, 2);
    sr_sim *s = NULL;
    sr_error err;
    double mean = NAN;
    if (sr_sim_new(v, &c, &s, &err) != SR_OK)
        return NAN;
    sr_run *r = sr_run_new("launch");
    if (sr_sim_run(s, NULL, r, NULL, &err) == SR_OK) {
        const sr_channel *sl = sr_run_find(r, "slip");
        mean = sl && sl->n > 20 ? sr_mean(sl->data + 15, (size_t)sl->n - 15) : NAN;
    } else {
        printf("launch: %s\n", err.what);
    }
    sr_run_free(r);
    sr_sim_free(s);
    return mean;
}

int main(void)
{
    sr_test_begin("sim_traction_scale");
    gsl_set_error_handler_off();
    sr_vehicle *v1 = NULL, *vh = NULL;
    sr_error err;
    if (sr_vehicle_load_default(&v1, &err)) {
        SR_CHECK(0, "default vehicle: %s", err.what);
        return sr_test_end();
    }

    /* the parameter: default 1 with its provenance; --set; bad paths/values */
    double val = NAN;
    SR_CHECK(sr_vehicle_get(v1, "traction.scale", &val, &err) == SR_OK && val == 1.0,
             "traction.scale defaults to 1 (%g)", val);
    const char *src = sr_vehicle_source(v1, "traction.scale");
    SR_CHECK(src && strstr(src, "assumed") && strstr(src, "3.16"), "provenance given: %s", src ? src : "(none)");
    vh = sr_vehicle_copy(v1);
    SR_CHECK(vh && sr_vehicle_apply_override(vh, "traction.scale=0.8", &err) == SR_OK, "--set traction.scale=0.8");
    SR_CHECK(sr_vehicle_get(vh, "traction.scale", &val, &err) == SR_OK && val == 0.8, "set to 0.8 (%g)", val);
    SR_CHECK(sr_vehicle_apply_override(vh, "traction.scal=0.8", &err) == SR_E_NOTFOUND,
             "mistyped path still fails: %s", err.what);
    SR_CHECK(sr_vehicle_apply_override(vh, "traction.scale=-0.5", &err) == SR_E_RANGE,
             "negative scale rejected: %s", err.what);
    SR_CHECK(sr_vehicle_set(vh, "traction.scale", 0.5, &err) == SR_OK, "scale 0.5");

    /* at speed, the belt 20 % fast (driving) and 30 % slow (braking) */
    static const double factors[2] = {1.2, 0.7};
    for (int i = 0; i < 2; i++) {
        sr_sim_outputs o1, oh;
        if (!outputs(v1, 10.0, factors[i], &o1, NULL) || !outputs(vh, 10.0, factors[i], &oh, NULL))
            continue;
        printf("belt x %.1f: slip %.4f, rail load %.1f N, F_lon %.2f N (scale 1) %.2f N (scale 0.5)\n",
               factors[i], o1.slip, o1.F_rail, o1.F_lon, oh.F_lon);
        SR_CHECK(o1.slip == oh.slip && o1.F_rail == oh.F_rail,
                 "same state, same slip and normal load (%g, %g N)", o1.slip, o1.F_rail);
        SR_CHECK(fabs(o1.slip) > 0.1 && o1.F_rail > 1000, "a real slip and load (%g, %g N)", o1.slip, o1.F_rail);
        sr_check_rel("scale 1 is eq. 3.16 at that slip and load", o1.F_lon,
                     sr_traction_force(o1.slip, o1.F_rail), TOL_LAW, "section 3.2.3, eq. 3.16");
        sr_check_rel("scale 0.5 halves the force", oh.F_lon, 0.5 * o1.F_lon, TOL_LAW, "definition of traction.scale");
    }

    /* at rest: zero slip, zero force, the same equations of motion */
    sr_sim_outputs r1, rh;
    double f1[SR_SIM_NY], fh[SR_SIM_NY];
    if (outputs(v1, 0.0, 1.0, &r1, f1) && outputs(vh, 0.0, 1.0, &rh, fh)) {
        SR_CHECK(r1.slip == 0.0 && r1.F_lon == 0.0 && rh.F_lon == 0.0,
                 "at rest: slip %g, F_lon %g / %g N", r1.slip, r1.F_lon, rh.F_lon);
        SR_CHECK(memcmp(f1, fh, sizeof f1) == 0, "at rest the right-hand side is unchanged by the scale");
    }

    /* the launch: less traction, more slip for the same torque */
    sr_profile flat;
    SR_CHECK(sr_profile_init(&flat, 0.0, 0.05, 801) == SR_OK, "flat 40 m profile");
    memset(flat.z, 0, flat.n * sizeof *flat.z);
    double s1 = launch_slip(v1, &flat), sh = launch_slip(vh, &flat);
    printf("launch at 140 N m: mean slip %.4f (scale 1), %.4f (scale 0.5)\n", s1, sh);
    SR_CHECK(isfinite(s1) && isfinite(sh) && sh > 1.5 * s1 && s1 > 0,
             "half the traction needs more slip (%.4f > 1.5 x %.4f)", sh, s1);
    sr_profile_free(&flat);
    sr_vehicle_free(vh);
    sr_vehicle_free(v1);
    return sr_test_end();
}
