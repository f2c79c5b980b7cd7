/* test_sim_driver_mass — driver.mass alone is a rider-mass study (issue 17
 * item 4): the frame is solved from the layout with the seed's 83.9 kg test
 * driver (layout.driver_mass) and the actual driver then rides on the seat.
 * Verified against closed forms written here: the total mass and weight
 * grow by the added mass, the whole-system CM moves by the lever rule
 * a' = (M a + dm x_d) / (M + dm), the static cells carry the new weight, the
 * skis take the share dm g (d - x_d) / d of the added weight (lever rule on
 * Table 4.5's equivalent wheelbase d = 1.6319 m; 25 % tolerance for the
 * three-cell rig not being a two-point beam), and the seat compression
 * follows the seat curve at 70 % of the new driver weight (Fig. 3.2 zone 1). */
#include <math.h>
#include <stdio.h>
#include "snowride/sim.h"
#include "testlib.h"
#include "sim_test_util.h"

int main(void)
{
    sr_error err;
    sr_vehicle *v = sim_test_begin_vehicle("sim_driver_mass", &err);
    if (!v)
        return sr_test_end();
    double M, a, md0, xd, g;
    SR_CHECK(!sr_vehicle_get(v, "layout.total_mass", &M, &err) && !sr_vehicle_get(v, "layout.a", &a, &err) &&
                 !sr_vehicle_get(v, "driver.mass", &md0, &err) && !sr_vehicle_get(v, "driver.cm_x", &xd, &err) &&
                 !sr_vehicle_get(v, "env.gravity", &g, &err),
             "layout parameters readable");
    sr_static_result r0, r1;
    SR_CHECK(sr_vehicle_static(v, &r0, &err) == SR_OK, "nominal static solve");
    sr_vehicle_summary s0, s1;
    sr_vehicle_summarise(v, &s0);
    sr_check_rel("nominal total mass", s0.mass_total, M, 1e-12, "layout.total_mass with the layout driver");
    sr_check_close("nominal a", s0.a_system, a, 1e-9, "layout.a with the layout driver");

    const double dm = 20.0;  /* a 103.9 kg rider */
    SR_CHECK(sr_vehicle_set(v, "driver.mass", md0 + dm, &err) == SR_OK, "driver.mass = %.1f kg", md0 + dm);
    sr_vehicle_summarise(v, &s1);
    sr_check_rel("total mass grows by dm", s1.mass_total, M + dm, 1e-12, "closed form M + dm");
    double a1 = (M * a + dm * (-xd)) / (M + dm);
    sr_check_close("system CM by the lever rule", s1.a_system, a1, 1e-9, "closed form (M a + dm x_d)/(M + dm)");
    SR_CHECK(s1.inertia_sprung > s0.inertia_sprung, "sprung inertia grows (%.2f > %.2f kg m^2)",
             s1.inertia_sprung, s0.inertia_sprung);
    SR_CHECK(sr_vehicle_static(v, &r1, &err) == SR_OK, "static solve with the heavier rider");
    sr_check_rel("cells carry the new weight", r1.load_total, (M + dm) * g, 1e-4, "closed form (M + dm) g");
    double dfront = (r1.load_front_left + r1.load_front_right) - (r0.load_front_left + r0.load_front_right);
    double lever = dm * g * (1.6319 + xd) / 1.6319;
    printf("added %.0f kg: skis +%.1f N (lever rule %.1f N), rear cells +%.1f N, seat %.1f -> %.1f mm\n", dm,
           dfront, lever, (r1.load_centre + r1.load_rear) - (r0.load_centre + r0.load_rear),
           1e3 * r0.q[SR_Q_DS], 1e3 * r1.q[SR_Q_DS]);
    SR_CHECK(fabs(dfront - lever) <= 0.25 * lever, "ski share %.1f N within 25 %% of the lever rule %.1f N",
             dfront, lever);
    /* zone 1 of the seat curve: 625 N at 68.577 mm, linear from zero */
    double Fs = 0.7 * (md0 + dm) * g, zone1 = 625.0 / 0.068577;
    if (Fs < 625.0)
        sr_check_close("seat compression", r1.q[SR_Q_DS], Fs / zone1, 2e-4, "Fig. 3.2 zone 1 at 70 % of the weight");
    else
        SR_CHECK(r1.q[SR_Q_DS] > 0.068577, "seat past zone 1 (%.1f mm)", 1e3 * r1.q[SR_Q_DS]);
    sr_vehicle_free(v);
    return sr_test_end();
}
