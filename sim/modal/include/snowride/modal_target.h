/* modal_target.h — what the modal commands shake: the 2-DOF model of eq.
 * 4.1 (--linear) or the full vehicle model (modal_full.h), behind one
 * sr_modal_system; and the list parsing the commands share. */
#ifndef SNOWRIDE_MODAL_TARGET_H
#define SNOWRIDE_MODAL_TARGET_H

#include <stdbool.h>
#include <stddef.h>
#include "snowride/modal.h"
#include "snowride/modal_full.h"

typedef struct sr_modal_target {
    bool linear;
    sr_pb2_params pb2;        /* --linear: the parameters (sys.ctx points here) */
    sr_pb2_modes pb2_modes;   /* --linear: linear theory */
    sr_full_model *full;      /* otherwise */
    sr_modal_system sys;
    char title[300];
} sr_modal_target;

/* --linear: config (Table 4.8 name) then sets "key=value" (sr_pb2_set).
 * Otherwise fo describes the full model. t must not move afterwards. */
sr_status sr_modal_target_open(sr_modal_target *t, bool linear, const char *config,
                               const char *const *sets, size_t nsets, const sr_full_opts *fo,
                               sr_error *err);
void sr_modal_target_close(sr_modal_target *t);

/* "a,b,c" -> malloc'ed doubles times scale. An empty text gives n = 0 (the
 * caller decides whether that is allowed); a malformed item is SR_E_INVALID
 * naming the option and the item. */
sr_status sr_modal_parse_list(const char *opt, const char *text, double scale, double **out,
                              size_t *n, sr_error *err);

/* --amplitudes of the ground inputs (impulse heights, §4.3.3; sine
 * amplitudes, §4.3.4): "a,b,c" in mm -> malloc'ed metres, a non-empty list of
 * values > 0 (SR_E_RANGE otherwise, naming the item; *out freed). */
sr_status sr_modal_parse_amplitudes(const char *text, double **out, size_t *n, sr_error *err);

/* Exit code of a modal command that failed with s: a malformed option value
 * (SR_E_INVALID from the list parsers) is a usage error (2); everything else
 * as sr_status_exit_code (bad input 1, internal 3). */
int sr_modal_exit_code(sr_status s);

#endif
