/* modal_target.c — the system a modal command shakes (modal_target.h). */
#include "snowride/modal_target.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

sr_status sr_modal_target_open(sr_modal_target *t, bool linear, const char *config,
                               const char *const *sets, size_t nsets, const sr_full_opts *fo,
                               sr_error *err)
{
    memset(t, 0, sizeof *t);
    t->linear = linear;
    if (linear) {
        sr_status s = sr_pb2_config(config, &t->pb2, err);
        for (size_t k = 0; s == SR_OK && k < nsets; k++)
            s = sr_pb2_set(&t->pb2, sets[k], err);
        if (s == SR_OK)
            s = sr_pb2_modes_solve(&t->pb2, &t->pb2_modes, err);
        if (s == SR_OK)
            s = sr_pb2_system(&t->pb2, &t->sys, err);
        snprintf(t->title, sizeof t->title, "2-DOF pitch-bounce model (eq. 4.1), %s%s", config,
                 nsets ? " with --set" : "");
        return s;
    }
    sr_full_opts o = *fo;
    o.sets = sets;
    o.nsets = nsets;
    sr_status s = sr_full_model_new(&o, &t->full, err);
    if (s != SR_OK)
        return s;
    sr_full_model_system(t->full, &t->sys);
    snprintf(t->title, sizeof t->title, "%s", sr_full_model_name(t->full));
    return SR_OK;
}

void sr_modal_target_close(sr_modal_target *t)
{
    sr_full_model_free(t->full);
    t->full = NULL;
}

sr_status sr_modal_parse_list(const char *opt, const char *text, double scale, double **out,
                              size_t *n, sr_error *err)
{
    *out = NULL;
    *n = 0;
    size_t cap = 1;
    for (const char *c = text; *c; c++)
        cap += *c == ',';
    double *v = malloc(cap * sizeof *v);
    if (!v)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "%s: out of memory", opt);
    const char *p = text;
    size_t k = 0;
    while (*p) {
        char *end = NULL;
        double x = strtod(p, &end);
        if (end == p || (*end != ',' && *end != '\0') || !isfinite(x)) {
            free(v);
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                "%s '%s': item %zu is not a number", opt, text, k + 1);
        }
        v[k++] = x * scale;
        p = *end == ',' ? end + 1 : end;
        if (*end == ',' && *p == '\0') {
            free(v);
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                "%s '%s': trailing comma", opt, text);
        }
    }
    *out = v;
    *n = k;
    return SR_OK;
}

sr_status sr_modal_parse_amplitudes(const char *text, double **out, size_t *n, sr_error *err)
{
    sr_status s = sr_modal_parse_list("--amplitudes", text, 1e-3, out, n, err);
    if (s == SR_OK && *n == 0)
        s = sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "--amplitudes: the list is empty");
    for (size_t k = 0; s == SR_OK && k < *n; k++)
        if (!((*out)[k] > 0))
            s = sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                             "--amplitudes: item %zu (%g mm) must be > 0", k + 1,
                             (*out)[k] * 1e3);
    if (s != SR_OK) {
        free(*out);
        *out = NULL;
        *n = 0;
    }
    return s;
}

int sr_modal_exit_code(sr_status s)
{
    return s == SR_E_INVALID ? SR_EXIT_USAGE : sr_status_exit_code(s);
}
