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

/* A run on profile p from x = 5 m at v0 m/s, the rest sr_sim_config_init's
 * defaults: the start the behaviour tests share. */
static inline void sim_test_config(sr_sim_config *c, const sr_profile *p, double v0)
{
    sr_sim_config_init(c);
    c->ground.profile = p;
    c->x_start = 5.0;
    c->v0 = v0;
}

/* Drive by the axle-torque table (t[i], tau[i]), i < n. */
static inline void sim_test_torque_table(sr_sim_config *c, const double *t, const double *tau, size_t n)
{
    c->drive.mode = SR_DRIVE_TORQUE_TABLE;
    c->drive.table_t = t;
    c->drive.table_tau = tau;
    c->drive.table_n = n;
}

#endif
