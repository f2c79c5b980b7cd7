/* ingest.c — a recording to calibrated, checked run stores (ingest.h).
 *
 * Calibration is the seed's linear form, Table 2.3: each channel's
 * engineering value EU = slope*raw + offset (e.g. "0 V = -9.81 m/s^2" is
 * offset -9.81 with the sensor's slope), then units go to SI through the
 * core table (units.h). Events: the time-flag switch of sections 2.4.1-2.4.2
 * (a N.O. switch recorded at 500 Hz and 10 Hz) becomes one event per press,
 * debounced. Manifest fields: docs/ingest.md "Manifest". */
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

/* ---- events: debounced presses of the time-flag switch ---- */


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
