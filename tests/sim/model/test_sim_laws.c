/* test_sim_laws — the scalar force laws against their definitions:
 * ADAMS STEP (REFERENCE.md: cubic 3D^2 - 2D^3, values and zero slopes at
 * both ends), the traction law of eq. 3.16 (continuity at zero slip, slip
 * limits of §3.2.3, the residual force under zero normal load peaking at
 * about 63 N near slip 0.75, §3.2.3) and the slip ratio of eq. 3.15. */
#include <math.h>
#include <stdio.h>
#include "snowride/sim.h"
#include "testlib.h"

int main(void)
{
    sr_test_begin("sim_laws");
    double d;
    /* STEP(x, 1, 2, 3, 10) */
    sr_check_close("STEP at x0", sr_adams_step(1.0, 1.0, 2.0, 3.0, 10.0, &d), 2.0, 0, "definition");
    sr_check_close("STEP slope at x0", d, 0.0, 0, "definition");
    sr_check_close("STEP at x1", sr_adams_step(3.0, 1.0, 2.0, 3.0, 10.0, &d), 10.0, 0, "definition");
    sr_check_close("STEP slope at x1", d, 0.0, 0, "definition");
    sr_check_close("STEP below x0", sr_adams_step(-5.0, 1.0, 2.0, 3.0, 10.0, &d), 2.0, 0, "definition");
    sr_check_close("STEP above x1", sr_adams_step(7.0, 1.0, 2.0, 3.0, 10.0, &d), 10.0, 0, "definition");
    sr_check_close("STEP midpoint", sr_adams_step(2.0, 1.0, 2.0, 3.0, 10.0, &d), 6.0, 1e-12,
                   "cubic is symmetric: (h0+h1)/2");
    sr_check_close("STEP midpoint slope", d, 1.5 * 8.0 / 2.0, 1e-12, "6 u(1-u)(h1-h0)/L at u = 1/2");
    /* slopes just inside the ends tend to zero (C1 step) */
    sr_adams_step(1.0 + 1e-6, 1.0, 2.0, 3.0, 10.0, &d);
    SR_CHECK(fabs(d) < 1e-4, "STEP slope -> 0 at x0+ (%g)", d);
    sr_adams_step(3.0 - 1e-6, 1.0, 2.0, 3.0, 10.0, &d);
    SR_CHECK(fabs(d) < 1e-4, "STEP slope -> 0 at x1- (%g)", d);
    /* numerical slope agrees with the analytic one inside */
    double x = 1.7, h = 1e-6, dn = (sr_adams_step(x + h, 1, 2, 3, 10, NULL) - sr_adams_step(x - h, 1, 2, 3, 10, NULL)) / (2 * h);
    sr_adams_step(x, 1, 2, 3, 10, &d);
    sr_check_close("STEP slope vs central difference", d, dn, 1e-6, "O(h^2) difference");

    /* eq. 3.16: both branches vanish at zero slip for any load */
    for (double N = 0; N <= 10000; N += 2500) {
        double lo = sr_traction_force(-1e-9, N), hi = sr_traction_force(0.0, N);
        SR_CHECK(fabs(lo) < 1e-4 && fabs(hi) < 1e-9, "F_lon continuous at slip 0, N = %g (%g, %g)", N, lo, hi);
    }
    /* slip limits [-1, 7] of §3.2.3: beyond them the force is held */
    sr_check_close("slip > 7 held at 7", sr_traction_force(20.0, 2000), sr_traction_force(7.0, 2000), 0,
                   "limit of section 3.2.3");
    sr_check_close("slip < -1 held at -1", sr_traction_force(-5.0, 2000), sr_traction_force(-1.0, 2000), 0,
                   "track lock-up, section 3.2.3");
    SR_CHECK(sr_traction_force(0.2, 2000) > 0 && sr_traction_force(-0.2, 2000) < 0,
             "thrust for positive slip, braking force for negative slip");
    /* residual force under zero normal load: maximum about 63 N at 0.75 */
    double fmax = 0, gmax = 0;
    for (double g = 0; g <= 7.0; g += 0.001) {
        double f = sr_traction_force(g, 0.0);
        if (f > fmax) {
            fmax = f;
            gmax = g;
        }
    }
    printf("residual at N = 0: max %.2f N at slip %.3f\n", fmax, gmax);
    sr_check_close("residual peak force", fmax, 63.0, 1.0, "section 3.2.3: 'approaches its maximum of 63 N'");
    /* the exact maximum of eq. 3.16 at N = 0 is at 0.67; the seed rounds */
    sr_check_close("residual peak slip", gmax, 0.75, 0.1, "section 3.2.3: 'at gamma = 0.75'");
    sr_check_close("no residual for negative slip", sr_traction_force(-0.5, 0.0), 0.0, 1e-12,
                   "factor 1 - exp(-N/150) vanishes at N = 0");

    /* eq. 3.15 */
    sr_check_close("slip at rest", sr_slip_ratio(0.0, 0.0, 0.5), 0.0, 0, "section 3.2.3: zero when stationary");
    SR_CHECK(isfinite(sr_slip_ratio(5.0, 0.0, 0.5)) && sr_slip_ratio(5.0, 0.0, 0.5) == 7.0,
             "spinning belt at rest: finite, limited to +7");
    sr_check_close("locked belt", sr_slip_ratio(0.0, 15.0, 0.5), -1.0, 1e-3, "-1 under lock-up");
    sr_check_close("slip at speed", sr_slip_ratio(15.3, 15.0, 0.5), 0.3 / 15.0, 2e-5,
                   "(r w - V)/V; the regularisation changes it by 5.6e-4 relative (1.1e-5)");
    /* backwards: the denominator is positive for either sign of Vx, so the
     * ratio has the sign of the slip velocity r w - Vx and a locked track
     * sliding backwards is pushed forwards (a stop is stable, test_sim_brake) */
    double gb = sr_slip_ratio(0.0, -1.0, 0.5);
    SR_CHECK(gb > 0 && sr_traction_force(gb, 2000) > 0,
             "locked track sliding backwards: slip %.3f > 0, force forwards", gb);
    sr_check_close("backwards slip magnitude", gb, 1.0 / sqrt(1.25), 1e-12, "(0 - (-1)) / sqrt(1 + 0.5^2)");
    sr_check_close("backwards at the same speed as the belt", sr_slip_ratio(-1.0, -1.0, 0.5), 0.0, 0,
                   "no slip velocity, no slip");
    return sr_test_end();
}
