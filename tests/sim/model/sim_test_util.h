/* sim_test_util.h — set-up shared by the tests/sim/model tests: start the
 * suite and load the default vehicle, so each test does not repeat it. */
#ifndef SNOWRIDE_TESTS_SIM_TEST_UTIL_H
#define SNOWRIDE_TESTS_SIM_TEST_UTIL_H

#include <gsl/gsl_errno.h>
#include "snowride/sim.h"
#include "testlib.h"

/* Begins suite `name`, turns GSL's abort-on-error handler off (the model
 * reports solver failures through sr_status), and loads the default
 * vehicle. On failure records a failed check and returns NULL: the caller
 * then returns sr_test_end(). */
static inline sr_vehicle *sim_test_begin_vehicle(const char *name, sr_error *err)
{
    sr_test_begin(name);
    gsl_set_error_handler_off();
    sr_vehicle *v;
    if (sr_vehicle_load_default(&v, err)) {
        SR_CHECK(0, "default vehicle: %s", err->what);
        return NULL;
    }
    return v;
}

#endif
