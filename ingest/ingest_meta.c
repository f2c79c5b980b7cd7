/* ingest_meta.c — a run's metadata before and after its data: the manifest
 * (mapping, calibration as steps applied to every sample, SI units), the
 * run's id, measured values and flag channel, and the result record; shared
 * by the whole-run path (ingest.c) and the streaming convert
 * (convert_stream.c).
 *
 * Calibration is the seed's linear form, Table 2.3: each channel's
 * engineering value EU = slope*raw + offset (e.g. "0 V = -9.81 m/s^2" is
 * offset -9.81 with the sensor's slope), then units go to SI through the
 * core table (units.h). Manifest fields: docs/ingest.md "Manifest". */
#define _GNU_SOURCE /* strcasestr */
#include "ingest_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "snowride/channels.h"
#include "snowride/json.h"
#include "snowride/units.h"
#include "ingest_str.h"

#define DEFAULT_DEBOUNCE_S 0.05   /* mechanical switch bounce lasts a few ms */

sr_status ingest_open_sie(const char *input, bool salvage, sr_sie_file **f, sr_error *err)
{
    sr_sie_read_options so = sr_sie_read_options_default();
    so.salvage = salvage;
    return sr_sie_open(input, &so, f, err);
}

/* ---- manifest ---- */

static const cJSON *manifest_channel(const cJSON *m, const char *logger)
{
    const cJSON *chs = cJSON_GetObjectItemCaseSensitive(m, "channels");
    return cJSON_GetObjectItemCaseSensitive(chs, logger);
}

/* Geographic latitude/longitude: kept in degrees (every GPS tool expects
 * them so; qa.c converts for its distances). "lon" alone, not as a part:
 * "longitudinal" is an axis. */
static bool is_geographic(const char *name)
{
    static const char *const exact[] = {"lat", "lon", "lng", "gps_lat", "gps_lon", "gps_lng", NULL};
    for (const char *const *e = exact; *e; e++)
        if (!strcasecmp(name, *e))
            return true;
    return strcasestr(name, "latitude") || strcasestr(name, "longitude");
}

/* The calibration steps, each as its own loop over a block so that the
 * compiler vectorises it (the AVX2 clone divides four samples at once):
 * every sample goes through the same operations in the same order as the
 * one-sample form (C11 without FP contraction, no FMA in the clones), so
 * the values are bit for bit those of applying the steps sample by sample. */
#define CALIB_CLONES __attribute__((target_clones("avx2", "default")))

CALIB_CLONES static void step_raw(const double *in, double *out, size_t n, double a_scale,
                                  double a_offset, double b_offset, double b_scale)
{
    for (size_t i = 0; i < n; i++)
        out[i] = ((in[i] * a_scale + a_offset) - b_offset) / b_scale;
}

CALIB_CLONES static void step_affine(double *x, size_t n, double scale, double offset)
{
    for (size_t i = 0; i < n; i++)
        x[i] = scale * x[i] + offset;
}

void ingest_calib_apply_to(const ingest_calib *k, const double *in, double *out, size_t n)
{
    if (!k || !(k->raw || k->linear || k->si)) {
        if (out != in)
            memcpy(out, in, n * sizeof *in);
        return;
    }
    /* the steps in their order, each as it was written for whole channels */
    if (k->raw) /* (in place too: each sample is read before it is written) */
        step_raw(in, out, n, k->a_scale, k->a_offset, k->b_offset, k->b_scale);
    else if (out != in)
        memcpy(out, in, n * sizeof *in);
    if (k->linear)
        step_affine(out, n, k->slope, k->offset);
    if (k->si)
        step_affine(out, n, k->si_scale, k->si_offset); /* v * si_scale + si_offset */
}

void ingest_calib_apply(const ingest_calib *k, double *x, size_t n)
{
    ingest_calib_apply_to(k, x, x, n);
}

/* Convert one channel to SI (the step goes to k); returns the status for
 * an unknown unit. */
static sr_status to_si(sr_channel *c, const char *file, sr_error *err, bool strict_unit,
                       ingest_calib *k)
{
    const sr_unit *u;
    if (sr_unit_lookup(c->unit, &u) != SR_OK) {
        if (strict_unit)
            return sr_error_set(err, SR_E_NOTFOUND, file, -1, -1,
                                "channel %s: unit \"%s\" is not known (see docs/ingest.md)",
                                c->name, c->unit);
        return SR_OK; /* kept in its own unit, recorded in run.json */
    }
    if (!strcmp(u->name, "deg") && (is_geographic(c->name) || is_geographic(c->source))) {
        copy_str(c->unit, sizeof c->unit, "deg");
        if (!c->quantity[0])
            copy_str(c->quantity, sizeof c->quantity, "geographic_angle");
        return SR_OK;
    }
    if (u->scale != 1.0 || u->offset != 0.0) {
        k->si = true;
        k->si_scale = u->scale;
        k->si_offset = u->offset;
    }
    if (u->scale != 1.0 || u->offset != 0.0 || strcmp(c->unit, u->si)) {
        char buf[600];
        snprintf(buf, sizeof buf, "%s%s%s -> %s (x%.10g%+.10g)", c->calibration,
                 c->calibration[0] ? "; " : "", c->unit, u->si[0] ? u->si : "1", u->scale,
                 u->offset);
        copy_str(c->calibration, sizeof c->calibration, buf);
    }
    /* ranges declared in the file's units follow the data */
    cJSON *range = c->qa ? cJSON_GetObjectItem(c->qa, "range") : NULL;
    if (cJSON_GetArraySize(range) == 2) {
        for (int e = 0; e < 2; e++) {
            cJSON *it = cJSON_GetArrayItem(range, e);
            cJSON_SetNumberValue(it, it->valuedouble * u->scale + u->offset);
        }
    }
    copy_str(c->unit, sizeof c->unit, u->si);
    if (!c->quantity[0] && u->what && strcmp(u->what, "dimensionless"))
        copy_str(c->quantity, sizeof c->quantity, u->what);
    return SR_OK;
}

static void set_range(sr_channel *c, double lo, double hi)
{
    if (!isfinite(lo) || !isfinite(hi) || !(hi > lo))
        return;
    if (!c->qa)
        c->qa = cJSON_CreateObject();
    cJSON_DeleteItemFromObject(c->qa, "range");
    double r[2] = {lo, hi};
    cJSON_AddItemToObject(c->qa, "range", cJSON_CreateDoubleArray(r, 2));
}

sr_status sr_ingest_apply_manifest(sr_run *run, const cJSON *m, const char *mpath, sr_error *err)
{
    return ingest_apply_manifest(run, m, mpath, NULL, err);
}

static sr_status map_channel(sr_run *run, sr_channel *c, const cJSON *mc, const char *mfile,
                             ingest_calib *k, sr_error *err);

sr_status ingest_apply_manifest(sr_run *run, const cJSON *m, const char *mpath, ingest_calib *cal,
                                sr_error *err)
{
    const char *mfile = mpath ? mpath : "manifest";
    cJSON *unmapped = cJSON_CreateArray();
    for (size_t i = 0; i < run->nchannels; i++) {
        sr_channel *c = &run->channels[i];
        ingest_calib k;
        memset(&k, 0, sizeof k);
        if (!c->source[0])
            copy_str(c->source, sizeof c->source, c->name);
        const cJSON *mc = m ? manifest_channel(m, c->source) : NULL;
        if (!mc)
            cJSON_AddItemToArray(unmapped, cJSON_CreateString(c->name));
        sr_status s = mc ? map_channel(run, c, mc, mfile, &k, err)
                         : to_si(c, run->source, err, false, &k);
        if (s != SR_OK) {
            cJSON_Delete(unmapped);
            return s;
        }
        if (c->data)
            ingest_calib_apply(&k, c->data, (size_t)c->n);
        if (cal)
            cal[i] = k;
    }
    if (!run->extra)
        run->extra = cJSON_CreateObject();
    cJSON *ing = cJSON_GetObjectItem(run->extra, "ingest");
    if (!ing)
        ing = cJSON_AddObjectToObject(run->extra, "ingest");
    cJSON_AddItemToObject(ing, "unmapped", unmapped);
    return SR_OK;
}

/* A channel the manifest names: its raw unit, calibration, name, range,
 * sensor, SI unit (the steps go to k). */
static sr_status map_channel(sr_run *run, sr_channel *c, const cJSON *mc, const char *mfile,
                             ingest_calib *k, sr_error *err)
{
    if (!cJSON_IsObject(mc)) {
        return sr_error_set(err, SR_E_FORMAT, mfile, -1, -1,
                            "channels.%s: expected an object", c->source);
    }
    const char *name = sr_json_string_or(mc, "name", c->name);
    const char *raw_unit = sr_json_string_or(mc, "raw_unit", NULL);
    double slope = sr_json_number_or(mc, "slope", 1.0);
    double offset = sr_json_number_or(mc, "offset", 0.0);
    const char *unit = sr_json_string_or(mc, "unit", NULL);
    if (!isfinite(slope) || slope == 0 || !isfinite(offset)) {
        return sr_error_set(err, SR_E_RANGE, mfile, -1, -1,
                            "channels.%s: slope must be finite and non-zero", c->source);
    }
    /* the file's unit to the unit the calibration expects */
    if (raw_unit && strcmp(raw_unit, c->unit)) {
        const sr_unit *a, *b;
        if (sr_unit_lookup(c->unit, &a) != SR_OK || sr_unit_lookup(raw_unit, &b) != SR_OK ||
            strcmp(a->si, b->si)) {
            return sr_error_set(err, SR_E_MISMATCH, mfile, -1, -1,
                                "channels.%s: the file gives \"%s\", the manifest expects raw "
                                "unit \"%s\"", c->source, c->unit, raw_unit);
        }
        *k = (ingest_calib){.raw = true, .a_scale = a->scale, .a_offset = a->offset,
                            .b_scale = b->scale, .b_offset = b->offset};
        copy_str(c->unit, sizeof c->unit, raw_unit);
    }
    if (cJSON_GetObjectItem(mc, "slope") || cJSON_GetObjectItem(mc, "offset")) {
        k->linear = true;
        k->slope = slope;
        k->offset = offset;
        char buf[300];
        snprintf(buf, sizeof buf, "EU = %.10g*%s %+.10g", slope, c->unit[0] ? c->unit : "raw",
                 offset);
        copy_str(c->calibration, sizeof c->calibration, buf);
        /* a declared range in raw units follows the calibration */
        cJSON *range = c->qa ? cJSON_GetObjectItem(c->qa, "range") : NULL;
        if (cJSON_GetArraySize(range) == 2) {
            double r0 = slope * cJSON_GetArrayItem(range, 0)->valuedouble + offset;
            double r1 = slope * cJSON_GetArrayItem(range, 1)->valuedouble + offset;
            set_range(c, r0 < r1 ? r0 : r1, r0 < r1 ? r1 : r0);
        }
    }
    if (unit)
        copy_str(c->unit, sizeof c->unit, unit);
    const cJSON *rg = cJSON_GetObjectItem(mc, "range");
    if (cJSON_GetArraySize(rg) == 2)
        set_range(c, cJSON_GetArrayItem(rg, 0)->valuedouble,
                  cJSON_GetArrayItem(rg, 1)->valuedouble);
    copy_str(c->sensor, sizeof c->sensor, sr_json_string_or(mc, "sensor", c->sensor));
    if (strcmp(name, c->name)) {
        if (sr_run_find(run, name)) {
            return sr_error_set(err, SR_E_MISMATCH, mfile, -1, -1,
                                "channels.%s: maps to \"%s\", which another channel already "
                                "has", c->source, name);
        }
        copy_str(c->name, sizeof c->name, name);
    }
    sr_status s = to_si(c, mfile, err, true, k);
    if (s != SR_OK)
        return s;
    const sr_canonical *can = sr_canonical_find(c->name);
    if (can) {
        /* a switch is thresholded, so its unit (V, counts) does not matter */
        if (strcmp(can->quantity, "switch") && strcmp(can->unit, c->unit)) {
            return sr_error_set(err, SR_E_MISMATCH, mfile, -1, -1,
                                "channels.%s -> %s: unit %s after calibration, but %s is in "
                                "%s",
                                c->source, c->name, c->unit[0] ? c->unit : "(none)", c->name,
                                can->unit[0] ? can->unit : "(none)");
        }
        copy_str(c->quantity, sizeof c->quantity, can->quantity);
    }
    return SR_OK;
}

static sr_channel *find_flag(sr_run *run, const char *name)
{
    if (name) {
        sr_channel *c = sr_run_find(run, name);
        if (c)
            return c;
        for (size_t i = 0; i < run->nchannels; i++)
            if (!strcmp(run->channels[i].source, name))
                return &run->channels[i];
        return NULL;
    }
    /* the canonical flag; of several (500 Hz and 10 Hz), the fastest */
    sr_channel *best = NULL;
    for (size_t i = 0; i < run->nchannels; i++) {
        sr_channel *c = &run->channels[i];
        if ((!strcmp(c->name, "flag") || !strncmp(c->name, "flag_", 5)) &&
            (!best || c->rate > best->rate))
            best = c;
    }
    return best;
}

void ingest_note_result(sr_ingest_result *res, const sr_run *run, cJSON *qa, int nf, int nw)
{
    if (res) {
        res->nruns++;
        res->qa_fail += nf;
        res->qa_warn += nw;
        if (!res->qa) {
            res->not_converted = cJSON_GetArraySize(
                sr_json_path(run->extra, "ingest.not_converted"));
            res->qa = qa;
            qa = NULL;
        }
    }
    cJSON_Delete(qa);
}

/* The manifest run's field measurements (protractor inclinations, final
 * position: docs/formats.md "Manifest") go with the run, as run.json
 * extra.measured, when it keeps the manifest's id; pieces of --split do not
 * (the readings belong to the whole run's ends). */
static sr_status add_measured(sr_run *run, const cJSON *mrun, const sr_ingest_options *o,
                              const char *input, sr_error *err)
{
    const cJSON *meas = mrun ? cJSON_GetObjectItem(mrun, "measured") : NULL;
    if (!cJSON_IsObject(meas) || o->split || strcmp(run->id, sr_json_string_or(mrun, "id", "")))
        return SR_OK;
    if (!run->extra)
        run->extra = cJSON_CreateObject();
    cJSON *dup = cJSON_Duplicate(meas, 1);
    if (!run->extra || !dup) {
        cJSON_Delete(dup);
        return sr_error_set(err, SR_E_NOMEM, input, -1, -1, "out of memory");
    }
    cJSON_DeleteItemFromObjectCaseSensitive(run->extra, "measured");
    cJSON_AddItemToObject(run->extra, "measured", dup);
    return SR_OK;
}

/* One run (test test_id) read, mapped, named and given its events. multi:
 * one of several tests converted together (its id gets the test's). */
sr_status ingest_name_run(sr_run *run, const char *input, const sr_ingest_options *o,
                          int64_t test_id, bool multi, const cJSON *m, const cJSON *mrun,
                          long *flag, double *debounce_s, sr_error *err)
{
    const char *id = o->run_id ? o->run_id : mrun ? sr_json_string_or(mrun, "id", NULL) : NULL;
    if (id && multi) {
        char buf[sizeof run->id];
        snprintf(buf, sizeof buf, "%.100s_T%lld", id, (long long)test_id);
        copy_str(run->id, sizeof run->id, buf);
    } else if (id) {
        copy_str(run->id, sizeof run->id, id);
    }
    sr_status s = add_measured(run, mrun, o, input, err);
    const cJSON *ev = cJSON_GetObjectItem(m, "events");
    const char *fname = o->flag_channel ? o->flag_channel : sr_json_string_or(ev, "channel", NULL);
    *debounce_s = o->debounce_s > 0 ? o->debounce_s
                                    : sr_json_number_or(ev, "debounce_s", DEFAULT_DEBOUNCE_S);
    sr_channel *fc = s == SR_OK ? find_flag(run, fname) : NULL;
    *flag = fc ? (long)(fc - run->channels) : -1;
    if (s == SR_OK && fname && !fc)
        s = sr_error_set(err, SR_E_NOTFOUND, input, -1, -1,
                         "no flag channel \"%s\" in the recording", fname);
    else if (fc)
        copy_str(fc->quantity, sizeof fc->quantity, "switch");
    return s;
}
