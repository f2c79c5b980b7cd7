/* cmd_vehicle_opts.h — the --vehicle/--set handling shared by the sim core
 * subcommands (static, run). Header-only so it stays out of the library. */
#ifndef SNOWRIDE_CMD_VEHICLE_OPTS_H
#define SNOWRIDE_CMD_VEHICLE_OPTS_H

#include <stdio.h>
#include <string.h>
#include "snowride/sim.h"
#include "snowride/status.h"

#define SR_SIM_MAX_SETS 128

typedef struct sr_vehicle_opts {
    const char *file;
    const char *sets[SR_SIM_MAX_SETS];
    int nsets;
} sr_vehicle_opts;

/* Load the vehicle and apply the --set overrides, printing any error. */
static inline int sr_vehicle_opts_load(const sr_vehicle_opts *o, sr_vehicle **v)
{
    sr_error err;
    sr_error_clear(&err);
    const char *file = o->file ? o->file : sr_vehicle_default_path();
    sr_status st = sr_vehicle_load(file, v, &err);
    if (st) {
        sr_error_print(&err);
        return sr_status_exit_code(st);
    }
    for (int i = 0; i < o->nsets; i++) {
        sr_error_clear(&err);
        st = sr_vehicle_apply_override(*v, o->sets[i], &err);
        if (st) {
            char what[sizeof err.what];
            memcpy(what, err.what, sizeof what);
            sr_error_set(&err, st, file, -1, -1, "--set %.200s: %.700s", o->sets[i], what);
            sr_error_print(&err);
            sr_vehicle_free(*v);
            *v = NULL;
            return 1;
        }
    }
    return 0;
}

#endif
