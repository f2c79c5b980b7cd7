/* test_sim_static — the static equilibrium against the seed's Tables 4.1 and
 * 4.2 (the seed's own errors as acceptance: loads within 6 % of the
 * prototype, deflections within 4 % of full travel of the measurements), and
 * the parameter interface (paths, ranges, overrides). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include "snowride/sim.h"
#include "testlib.h"

#define LOAD_TOL 0.06   /* Table 4.2: largest simulator error 5.9 % */
#define DEFL_TOL 0.04   /* Table 4.1: largest error 4 % of full travel */

int main(void)
{
    sr_test_begin("sim_static");
    gsl_set_error_handler_off();
    sr_vehicle *v;
    sr_error err;
    sr_status st = sr_vehicle_load_default(&v, &err);
    SR_CHECK(st == SR_OK, "default vehicle loads (%s)", st ? err.what : "ok");
    if (st)
        return sr_test_end();
    sr_static_result r;
    st = sr_vehicle_static(v, &r, &err);
    SR_CHECK(st == SR_OK, "static solve converges (%s)", st ? err.what : "ok");
    const sr_seed_static *sd = sr_seed_static_tables();
    double load[4] = {r.load_front_right, r.load_front_left, r.load_centre, r.load_rear};
    double defl[4] = {r.d_front_right, r.d_front_left, r.d_centre, r.d_rear_pivot};
    const char *ln[4] = {"front right", "front left", "centre", "rear pivot"};
    for (int i = 0; i < 4; i++) {
        double e = (load[i] - sd->load_measured[i]) / sd->load_measured[i];
        SR_CHECK(fabs(e) <= LOAD_TOL, "load %s %.1f N vs prototype %.1f N: %.1f %%", ln[i], load[i],
                 sd->load_measured[i], 100 * e);
        double ed = (defl[i] - sd->defl_measured[i]) / sd->full_travel[i];
        SR_CHECK(fabs(ed) <= DEFL_TOL, "deflection %s %.2f mm vs measured %.2f mm: %.2f %% of travel", ln[i],
                 1e3 * defl[i], 1e3 * sd->defl_measured[i], 100 * ed);
    }
    sr_check_rel("total load = weight", r.load_total, 3432.9, 1e-4, "Table 4.2 simulator total; rigid cells 1e7 N/m");
    SR_CHECK(r.residual < 1e-3, "Newton residual %.2g N", r.residual);
    /* seat: 576 N at 63.2 mm (section 3.2.1) */
    sr_check_close("seat compression", r.q[SR_Q_DS], 0.0632, 2e-4, "section 3.2.1: 576 N gives 63.2 mm");

    /* summary: Table 4.5 sprung mass and CM */
    sr_vehicle_summary sum;
    sr_vehicle_summarise(v, &sum);
    sr_check_rel("sprung mass", sum.mass_sprung, 307.46, 0.002, "Table 4.5 m = 307.46 kg");
    sr_check_close("sprung CM from ski pivot", sum.a_sprung, 1.0506, 0.005, "Table 4.5 a = 1.0506 m");
    printf("belt polygon %.3f m (track.length 3.073 m), drive inertia %.4f kg m^2, %zu + %zu contact points\n",
           sum.belt_length, sum.inertia_drive, sum.contact_points_ski, sum.contact_points_rail);
    sr_check_rel("belt polygon length", sum.belt_length, 3.073, 0.05, "121 in track within 5 %");

    /* parameter interface */
    double x;
    SR_CHECK(sr_vehicle_get(v, "front.spring.scale", &x, &err) == SR_OK && x == 1.0, "get a scale");
    SR_CHECK(sr_vehicle_get(v, "front.damper.curve.y.4", &x, &err) == SR_OK && x == 180.0,
             "get a curve point (%g)", x);
    SR_CHECK(sr_vehicle_get(v, "front.sprig.scale", &x, &err) == SR_E_NOTFOUND &&
                 strstr(err.what, "front.sprig.scale"),
             "mistyped path is SR_E_NOTFOUND naming it: %s", err.what);
    SR_CHECK(sr_vehicle_set(v, "rail.mass", -3.0, &err) == SR_E_RANGE, "negative mass is SR_E_RANGE: %s", err.what);
    SR_CHECK(sr_vehicle_set(v, "centre.spring.rate", -1.0, &err) == SR_E_RANGE,
             "negative stiffness is SR_E_RANGE: %s", err.what);
    SR_CHECK(sr_vehicle_apply_override(v, "seat.damper.scale=0.8", &err) == SR_OK &&
                 sr_vehicle_get(v, "seat.damper.scale", &x, &err) == SR_OK && x == 0.8,
             "override path=value");
    SR_CHECK(!strcmp(sr_vehicle_source(v, "seat.damper.scale"), "override (--set)"), "override provenance");
    SR_CHECK(sr_vehicle_apply_override(v, "seat.damper.scale", &err) == SR_E_INVALID, "malformed override");
    SR_CHECK(sr_vehicle_apply_override(v, "seat.damper.scale=abc", &err) == SR_E_INVALID, "non-number override");
    SR_CHECK(sr_vehicle_source(v, "contact.rail.sinkage") &&
                 strstr(sr_vehicle_source(v, "contact.rail.sinkage"), "3.3"),
             "provenance carried from the file");
    /* every parameter has a provenance string */
    size_t missing = 0;
    for (size_t i = 0; i < sr_vehicle_param_count(); i++) {
        const char *s = sr_vehicle_source(v, sr_vehicle_param_at(i)->path);
        if (!s || !*s)
            missing++;
    }
    SR_CHECK(missing == 0, "every one of %zu parameters has a source", sr_vehicle_param_count());
    /* layout.a moves the CM: front load grows when a shrinks */
    sr_vehicle *w = sr_vehicle_copy(v);
    SR_CHECK(sr_vehicle_set(w, "layout.a", 0.95, &err) == SR_OK, "set layout.a");
    sr_static_result r2;
    SR_CHECK(sr_vehicle_static(w, &r2, &err) == SR_OK, "static after moving the CM");
    SR_CHECK(r2.load_front_left > r.load_front_left + 20, "CM forward: more on the skis (%.1f > %.1f N)",
             r2.load_front_left, r.load_front_left);
    sr_check_close("static a follows layout.a", r2.a_system - r.a_system, 0.95 - 1.06226, 0.01,
                   "the CM moves by the change of a");
    sr_vehicle_free(w);
    sr_vehicle_free(v);
    return sr_test_end();
}
