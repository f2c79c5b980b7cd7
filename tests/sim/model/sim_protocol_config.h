/* sim_protocol_config.h — the seed's DOE run protocol (§5.2): start on the
 * trail at x = 3 m (the end of sim_trail_medium's flat run-in) at 15 m/s and
 * hold 15 m/s with the P speed controller over `distance` metres; and the
 * run itself. Shared by tests/sim and bench/sim_*.c so that the tests check
 * and the benchmarks time the same run. */
#ifndef SNOWRIDE_TESTS_SIM_PROTOCOL_CONFIG_H
#define SNOWRIDE_TESTS_SIM_PROTOCOL_CONFIG_H

#include "snowride/profile.h"
#include "snowride/runstore.h"
#include "snowride/sim.h"

static inline void sim_protocol_config(sr_sim_config *c, const sr_profile *trail, double distance)
{
    sr_sim_config_init(c);
    c->ground.profile = trail;
    c->x_start = 3.0;
    c->v0 = 15.0;
    c->distance = distance;
    c->drive.mode = SR_DRIVE_SPEED_P;
    c->drive.v_target = 15.0;
    c->drive.kp = 500;        /* N m/(m/s) */
    c->drive.tau_max = 800;   /* N m */
    c->drive.tau_min = -400;  /* N m */
}

/* Simulate c with v into a fresh run store named id (sr_sim_new, then
 * sr_sim_run from the configuration's initial conditions): the run, or NULL
 * with err set. */
static inline sr_run *sim_protocol_run(const sr_vehicle *v, const sr_sim_config *c, const char *id,
                                       sr_sim_stats *stats, sr_error *err)
{
    sr_run *r = sr_run_new(id);
    if (!r) {
        sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "run store '%s'", id);
        return NULL;
    }
    sr_sim *s = NULL;
    sr_status st = sr_sim_new(v, c, &s, err);
    if (!st)
        st = sr_sim_run(s, NULL, r, stats, err);
    sr_sim_free(s);
    if (st) {
        sr_run_free(r);
        return NULL;
    }
    return r;
}

#endif
