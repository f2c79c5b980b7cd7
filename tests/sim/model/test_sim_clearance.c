/* test_sim_clearance — stops and clearances (issue 17 item 2). Verified
 * against the seed's measurement and the vehicle file itself:
 *   - the nominal vehicle at rest on flat snow and on the load-cell rig is
 *     clear of every stop; the rear pivot arm sits 0.98 +- 0.3 mm off its
 *     rear stop on snow (Table 4.1: measured static Dp 0.98 mm);
 *   - the seat's bottoming zone starts where the vehicle file's seat curve
 *     enters its last segment (read back from the file's points);
 *   - a pivot-arm clearance is the Dp of the static result (two routes to
 *     the same number);
 *   - a stiffer rear (rear.spring.scale 1.5) lifts the rail's rear until
 *     the pivot arm rests on its rear stop, and the stop is reported. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "snowride/sim.h"
#include "testlib.h"
#include "sim_test_util.h"

static bool at_rest(const sr_vehicle *v, double q[SR_SIM_NQ])
{
    sr_sim_config c;
    sr_sim_config_init(&c);
    sr_sim *s = NULL;
    sr_error err;
    double y[SR_SIM_NY];
    bool ok = sr_sim_new(v, &c, &s, &err) == SR_OK && sr_sim_equilibrium(s, 0.0, 0.0, y, &err) == SR_OK;
    sr_sim_free(s);
    if (ok)
        memcpy(q, y, SR_SIM_NQ * sizeof(double));
    return ok;
}

static double find(const sr_clearance *c, size_t n, const char *stop)
{
    for (size_t i = 0; i < n; i++)
        if (!strcmp(c[i].stop, stop))
            return c[i].clearance;
    return NAN;
}

int main(void)
{
    sr_error err;
    sr_vehicle *v = sim_test_begin_vehicle("sim_clearance", &err);
    if (!v)
        return sr_test_end();
    double q[SR_SIM_NQ];
    SR_CHECK(at_rest(v, q), "equilibrium at rest on snow");
    sr_clearance c[SR_CLEARANCE_MAX];
    size_t n = sr_vehicle_clearances(v, q, c, SR_CLEARANCE_MAX);
    SR_CHECK(n >= 11 && n <= SR_CLEARANCE_MAX, "%zu stops listed", n);
    for (size_t i = 0; i < n; i++) {
        printf("  %-24s %8.2f %s\n", c[i].stop, 1e3 * c[i].clearance, c[i].unit[0] == 'r' ? "mrad" : "mm");
        SR_CHECK(c[i].clearance > 0, "on snow: clear of the %s (%.2f)", c[i].stop, 1e3 * c[i].clearance);
    }
    SR_CHECK(sr_vehicle_stops_engaged(v, q, NULL, 0) == 0, "no stop engaged at rest");
    sr_check_close("pivot arm off its rear stop on snow", find(c, n, "pivot arm rear stop"), 0.98e-3, 0.3e-3,
                   "Table 4.1: measured static Dp 0.98 mm");
    double x3;
    SR_CHECK(sr_vehicle_get(v, "seat.spring.curve.x.3", &x3, &err) == SR_OK, "seat curve point 3");
    sr_check_close("seat bottoming start", sr_vehicle_seat_bottoming(v), x3, 1e-15,
                   "the vehicle file's curve: last segment from its 1875 N point");
    sr_check_close("seat clearance", find(c, n, "seat bottoming zone"), x3 - q[SR_Q_DS], 1e-15,
                   "bottoming start minus D_s");

    sr_static_result r;
    SR_CHECK(sr_vehicle_static(v, &r, &err) == SR_OK, "static solve on the rig");
    n = sr_vehicle_clearances(v, r.q, c, SR_CLEARANCE_MAX);
    for (size_t i = 0; i < n; i++)
        SR_CHECK(c[i].clearance > 0, "on the rig: clear of the %s (%.2f)", c[i].stop, 1e3 * c[i].clearance);
    sr_check_close("rig pivot clearance = static Dp", find(c, n, "pivot arm rear stop"), r.d_rear_pivot, 1e-12,
                   "sr_vehicle_static's Dp");

    SR_CHECK(sr_vehicle_set(v, "rear.spring.scale", 1.5, &err) == SR_OK, "rear.spring.scale = 1.5");
    SR_CHECK(at_rest(v, q), "equilibrium with the stiffer rear");
    char names[256];
    size_t hits = sr_vehicle_stops_engaged(v, q, names, sizeof names);
    printf("rear.spring.scale 1.5: %zu engaged (%s)\n", hits, names);
    SR_CHECK(hits >= 1 && strstr(names, "pivot arm rear stop"), "the pivot arm rear stop is reported engaged");
    sr_vehicle_free(v);
    return sr_test_end();
}
