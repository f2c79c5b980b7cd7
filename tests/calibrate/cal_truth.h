/* cal_truth.h — the truth vehicle of a day written by snowride-testday: the
 * built-in vehicle with its manifest's truth_vehicle.changes applied (what
 * the generator rode), for the calibrate tests and probe_calibrate. */
#ifndef SNOWRIDE_TESTS_CAL_TRUTH_H
#define SNOWRIDE_TESTS_CAL_TRUTH_H
#include "snowride/sim.h"

/* NULL when the manifest or the built-in vehicle does not load. */
sr_vehicle *cal_truth_vehicle(const char *day);
#endif
