/* ingest.c — a recording to calibrated, checked run stores (ingest.h).
 *
 * Calibration is the seed's linear form, Table 2.3: each channel's
 * engineering value EU = slope*raw + offset (e.g. "0 V = -9.81 m/s^2" is
 * offset -9.81 with the sensor's slope), then units go to SI through the
 * core table (units.h). Events: the time-flag switch of sections 2.4.1-2.4.2
 * (a N.O. switch recorded at 500 Hz and 10 Hz) becomes one event per press,
 * debounced. Manifest fields: docs/ingest.md "Manifest". */
#define _GNU_SOURCE /* strcasestr */
#include "snowride/ingest.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "snowride/channels.h"
#include "snowride/fsutil.h"
#include "snowride/json.h"
#include "snowride/qa.h"
#include "snowride/sie.h"
#include "snowride/textlog.h"
#include "snowride/units.h"
#include "ingest_str.h"
#include "ingest_internal.h"

#define DEFAULT_DEBOUNCE_S 0.05   /* mechanical switch bounce lasts a few ms */

sr_ingest_options sr_ingest_options_default(void)
{
    sr_ingest_options o;
    memset(&o, 0, sizeof o);
    o.test_id = -1;
    return o;
}

void sr_ingest_result_free(sr_ingest_result *r)
{
    if (!r)
        return;
    cJSON_Delete(r->qa);
    r->qa = NULL;
}

static bool looks_sie(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return false;
    unsigned char h[12];
    size_t n = fread(h, 1, 12, f);
    fclose(f);
    return n == 12 && h[8] == 0x51 && h[9] == 0xED && h[10] == 0xA7 && h[11] == 0xA0;
}

static bool has_ext(const char *path, const char *ext)
{
    size_t a = strlen(path), b = strlen(ext);
    return a > b && !strcasecmp(path + a - b, ext);
}

sr_status ingest_open_sie(const char *input, bool salvage, sr_sie_file **f, sr_error *err)
{
    sr_sie_read_options so = sr_sie_read_options_default();
    so.salvage = salvage;
    return sr_sie_open(input, &so, f, err);
}

bool ingest_streamable(const char *input, const sr_ingest_options *o)
{
    const char *whole = getenv("SNOWRIDE_INGEST_WHOLE");
    return !(whole && whole[0] && strcmp(whole, "0")) && !o->split && !o->csv && !o->mat &&
           sr_path_exists(input) && !sr_path_is_dir(input) &&
           (looks_sie(input) || has_ext(input, ".sie"));
}

sr_status sr_ingest_read(const char *input, const sr_ingest_options *opt, sr_run **out,
                         sr_error *err)
{
    *out = NULL;
    sr_ingest_options o = opt ? *opt : sr_ingest_options_default();
    if (sr_path_is_dir(input))
        return sr_error_set(err, SR_E_IO, input, -1, -1,
                            "is a directory, expected a recording (.sie or delimited text)");
    if (!sr_path_exists(input))
        return sr_error_set(err, SR_E_NOTFOUND, input, -1, -1, "no such file");
    if (looks_sie(input) || has_ext(input, ".sie")) {
        sr_sie_read_options so = sr_sie_read_options_default();
        so.salvage = o.salvage;
        return sr_sie_read_to_run(input, o.test_id, &so, out, err);
    }
    sr_textlog_options to = sr_textlog_options_default();
    to.sample_rate = o.sample_rate;
    return sr_textlog_read(input, &to, out, err);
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

void ingest_calib_apply(const ingest_calib *k, double *x, size_t n)
{
    if (!k || !(k->raw || k->linear || k->si))
        return;
    /* the steps in their order, each as it was written for whole channels */
    for (size_t i = 0; i < n; i++) {
        double v = x[i];
        if (k->raw)
            v = ((v * k->a_scale + k->a_offset) - k->b_offset) / k->b_scale;
        if (k->linear)
            v = k->slope * v + k->offset;
        if (k->si)
            v = v * k->si_scale + k->si_offset;
        x[i] = v;
    }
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

/* ---- events: debounced presses of the time-flag switch ---- */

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

/* The presses of the flag switch (events.c) of a channel held whole. */
static void switch_events(sr_run *run, size_t ch, double debounce_s)
{
    const sr_channel *c = &run->channels[ch];
    double lo = INFINITY, hi = -INFINITY;
    for (int64_t i = 0; i < c->n; i++)
        if (isfinite(c->data[i])) {
            lo = c->data[i] < lo ? c->data[i] : lo;
            hi = c->data[i] > hi ? c->data[i] : hi;
        }
    ingest_switch d;
    if (!ingest_switch_begin(&d, run, ch, lo, hi, c->n, debounce_s))
        return;
    ingest_switch_feed(&d, c->data, (size_t)c->n);
    ingest_switch_end(&d);
}

/* ---- split ---- */

static sr_status slice_run(const sr_run *run, double ta, double tb, int k, sr_run **out,
                           sr_error *err)
{
    char id[sizeof run->id];
    snprintf(id, sizeof id, "%.100s_%d", run->id, k);
    sr_run *r = sr_run_new(id);
    if (!r)
        return sr_error_set(err, SR_E_NOMEM, run->source, -1, -1, "run");
    copy_str(r->source, sizeof r->source, run->source);
    copy_str(r->start_time, sizeof r->start_time, run->start_time);
    r->test_id = run->test_id;
    r->extra = run->extra ? cJSON_Duplicate(run->extra, 1) : cJSON_CreateObject();
    cJSON *ing = cJSON_GetObjectItem(r->extra, "ingest");
    if (!ing)
        ing = cJSON_AddObjectToObject(r->extra, "ingest");
    cJSON *sp = cJSON_AddObjectToObject(ing, "split");
    cJSON_AddNumberToObject(sp, "piece", k);
    cJSON_AddNumberToObject(sp, "t_from", ta);
    sr_json_add_number(sp, "t_to", tb);
    cJSON_AddStringToObject(sp, "of_run", run->id);
    for (size_t i = 0; i < run->nchannels; i++) {
        const sr_channel *c = &run->channels[i];
        int64_t a = (int64_t)ceil((ta - c->t0) * c->rate - 1e-9);
        int64_t b = isfinite(tb) ? (int64_t)ceil((tb - c->t0) * c->rate - 1e-9) : c->n;
        a = a < 0 ? 0 : a > c->n ? c->n : a;
        b = b < a ? a : b > c->n ? c->n : b;
        if (b == a)
            continue;
        sr_channel *nc;
        sr_status s = sr_run_add_channel(r, c->name, c->quantity, c->unit, c->rate,
                                         sr_channel_time(c, a) - ta, c->data + a, b - a, &nc, err);
        if (s != SR_OK) {
            sr_run_free(r);
            return s;
        }
        copy_str(nc->sensor, sizeof nc->sensor, c->sensor);
        copy_str(nc->calibration, sizeof nc->calibration, c->calibration);
        copy_str(nc->source, sizeof nc->source, c->source);
        if (c->qa)
            nc->qa = cJSON_Duplicate(c->qa, 1);
    }
    for (size_t i = 0; i < run->nevents; i++)
        if (run->events[i].t >= ta && run->events[i].t < tb)
            sr_run_add_event(r, run->events[i].name, run->events[i].t - ta);
    *out = r;
    return SR_OK;
}

/* ---- the conversion ---- */

static const cJSON *manifest_run(const cJSON *m, const char *input)
{
    const cJSON *runs = cJSON_GetObjectItem(m, "runs"), *r;
    const char *base = strrchr(input, '/');
    base = base ? base + 1 : input;
    cJSON_ArrayForEach(r, runs) {
        const char *f = sr_json_string_or(r, "file", NULL);
        if (!f)
            continue;
        const char *fb = strrchr(f, '/');
        fb = fb ? fb + 1 : f;
        if (!strcmp(fb, base))
            return r;
    }
    return NULL;
}

/* Everything of one run into dir (a fresh folder inside the caller's
 * staging folder): the run store, qa.json and the exports, so that they are
 * committed together or not at all (issue 18: a failed --mat used to leave
 * the run store behind). */
static sr_status write_one(sr_run *run, const char *dir, const sr_ingest_options *o,
                           const sr_qa_thresholds *th, sr_ingest_result *res, sr_error *err)
{
    cJSON *qa;
    int nf, nw;
    sr_status s = sr_qa_run(run, th, &qa, &nf, &nw, err);
    if (s != SR_OK)
        return s;
    if (o->strict && nf > 0) {
        cJSON_Delete(qa);
        return sr_error_set(err, SR_E_RANGE, run->source, -1, -1,
                            "run %s: %d channel(s) failed QA (--strict)", run->id, nf);
    }
    s = sr_run_write(run, dir, true, err);
    char p[1200];
    if (s == SR_OK) {
        snprintf(p, sizeof p, "%s/qa.json", dir);
        s = sr_json_write_file(p, qa, true, err);
    }
    if (s == SR_OK && o->csv) {
        /* its own folder: the export commits a whole directory */
        snprintf(p, sizeof p, "%s/csv", dir);
        s = sr_run_export_csv(run, p, true, err);
    }
    if (s == SR_OK && o->mat) {
        snprintf(p, sizeof p, "%s/%s.mat", dir, run->id);
        s = sr_run_export_mat(run, p, true, err);
    }
    if (s != SR_OK) {
        cJSON_Delete(qa);
        return s;
    }
    ingest_note_result(res, run, qa, nf, nw);
    return SR_OK;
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

/* One run (test test_id) read whole, mapped, named and given its events.
 * multi: one of several tests converted together (its id gets the test's). */
static sr_status build_run(const char *input, const sr_ingest_options *o, int64_t test_id,
                           bool multi, const cJSON *m, const cJSON *mrun, sr_run **out,
                           sr_error *err)
{
    sr_ingest_options oo = *o;
    oo.test_id = test_id;
    sr_run *run = NULL;
    long flag = -1;
    double deb = 0;
    sr_status s = sr_ingest_read(input, &oo, &run, err);
    if (s == SR_OK)
        s = sr_ingest_apply_manifest(run, m, o->manifest, err);
    if (s == SR_OK)
        s = ingest_name_run(run, input, o, test_id, multi, m, mrun, &flag, &deb, err);
    if (s == SR_OK && flag >= 0)
        switch_events(run, (size_t)flag, deb);
    if (s == SR_OK && o->split && run->nevents == 0)
        s = sr_error_set(err, SR_E_NOTFOUND, input, -1, -1,
                         "--split: no flag events in the recording (flag channel?)");
    if (s != SR_OK) {
        sr_run_free(run);
        return s;
    }
    *out = run;
    return SR_OK;
}

/* The run, or its pieces at the flag events, into the staging folder
 * stage: at its root (whole, alone) or as stage/<id>/ (pieces, tests). */
static sr_status emit_run(sr_run *run, const char *stage, bool at_root, const sr_ingest_options *o,
                          const sr_qa_thresholds *th, sr_ingest_result *res, sr_error *err)
{
    char p[1200];
    if (!o->split) {
        if (at_root)
            return write_one(run, stage, o, th, res, err);
        snprintf(p, sizeof p, "%s/%s", stage, run->id);
        return write_one(run, p, o, th, res, err);
    }
    sr_status s = SR_OK;
    double prev = -INFINITY;
    for (size_t k = 0; s == SR_OK && k <= run->nevents; k++) {
        double tb = k < run->nevents ? run->events[k].t : INFINITY;
        sr_run *piece = NULL;
        s = slice_run(run, prev == -INFINITY ? 0.0 : prev, tb, (int)k + 1, &piece, err);
        if (s == SR_OK && piece->nchannels > 0) {
            snprintf(p, sizeof p, "%s/%s", stage, piece->id);
            s = write_one(piece, p, o, th, res, err);
        }
        sr_run_free(piece);
        prev = tb;
    }
    return s;
}

/* The tests to convert: the one asked for (or -1: the reader's choice),
 * or, for an SIE file with several tests holding time histories and no
 * --test, every one of them (issue 18: the others used to be dropped
 * without a word). */
static sr_status tests_to_convert(const char *input, const sr_ingest_options *o,
                                  int64_t *ids, size_t max, size_t *n, sr_error *err)
{
    *n = 1;
    ids[0] = o->test_id;
    if (o->test_id >= 0 || !(looks_sie(input) || has_ext(input, ".sie")))
        return SR_OK;
    sr_sie_file *f;
    sr_status s = ingest_open_sie(input, o->salvage, &f, err);
    if (s != SR_OK)
        return s;
    size_t k = 0;
    for (size_t t = 0; t < sr_sie_test_count(f) && k < max; t++) {
        int64_t id = sr_sie_test_at(f, t)->id;
        bool any = false;
        for (size_t i = 0; i < sr_sie_channel_count(f) && !any; i++) {
            const sr_sie_channel_info *ci = sr_sie_channel_at(f, i);
            any = ci->test_id == id && ci->convertible;
        }
        if (any)
            ids[k++] = id;
    }
    sr_sie_close(f);
    if (k > 1)
        *n = k;
    return SR_OK;
}

#define MAX_TESTS 1000

sr_status sr_ingest_convert(const char *input, const char *outdir, const sr_ingest_options *opt,
                            sr_ingest_result *res, sr_error *err)
{
    sr_ingest_options o = opt ? *opt : sr_ingest_options_default();
    if (res)
        memset(res, 0, sizeof *res);
    if (!o.force && sr_path_exists(outdir))
        return sr_error_set(err, SR_E_EXISTS, outdir, -1, -1,
                            "output exists (use --force to replace it)");
    cJSON *m = NULL;
    sr_status s = SR_OK;
    if (o.manifest && (s = sr_json_read_file(o.manifest, &m, err)) != SR_OK)
        return s;
    const cJSON *mrun = m ? manifest_run(m, input) : NULL;
    if (mrun && o.test_id < 0)
        o.test_id = (int64_t)sr_json_number_or(mrun, "test", -1);
    sr_qa_thresholds th = sr_qa_defaults();
    sr_qa_thresholds_from_json(&th, cJSON_GetObjectItem(m, "qa"));
    int64_t *ids = malloc(MAX_TESTS * sizeof *ids);
    size_t nt = 1;
    if (!ids)
        s = sr_error_set(err, SR_E_NOMEM, input, -1, -1, "out of memory");
    else if (sr_path_exists(input) && !sr_path_is_dir(input))
        s = tests_to_convert(input, &o, ids, MAX_TESTS, &nt, err);
    else
        ids[0] = o.test_id; /* sr_ingest_read names the problem */
    /* every output of the call is staged in one folder, committed at the end */
    sr_adir *d = NULL;
    if (s == SR_OK)
        s = sr_adir_begin(outdir, o.force, &d, err);
    for (size_t k = 0; k < nt && s == SR_OK; k++) {
        if (ingest_streamable(input, &o)) {
            s = ingest_convert_stream(input, sr_adir_path(d), nt == 1, &o, ids[k], nt > 1, m,
                                      mrun, &th, res, err);
            if (s != SR_E_UNSUPPORTED)
                continue;
            sr_error_clear(err); /* this test needs the whole path */
            s = SR_OK;
        }
        sr_run *run = NULL;
        s = build_run(input, &o, ids[k], nt > 1, m, mrun, &run, err);
        if (s == SR_OK)
            s = emit_run(run, sr_adir_path(d), nt == 1, &o, &th, res, err);
        sr_run_free(run);
    }
    if (s == SR_OK) {
        s = sr_adir_commit(d, err);
    } else if (d) {
        /* name the place the user asked for, not the staging folder */
        const char *sp = sr_adir_path(d);
        size_t n = strlen(sp);
        if (err && !strncmp(err->file, sp, n)) {
            char buf[sizeof err->file];
            snprintf(buf, sizeof buf, "%s%s", outdir, err->file + n);
            copy_str(err->file, sizeof err->file, buf);
        }
        sr_adir_abort(d);
    }
    if (s != SR_OK && res) {
        cJSON_Delete(res->qa);
        memset(res, 0, sizeof *res);
    }
    free(ids);
    cJSON_Delete(m);
    return s;
}
