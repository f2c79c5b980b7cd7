/* qa.c — the per-channel quality checks of qa.h.
 *
 * Why these checks: the seed inspected every recording by eye for sensor
 * saturation and broken wires/disconnected sensors (section 2.4.2) and
 * discarded GPS data with jumps (2.4.1). Each check returns the time ranges
 * of the samples it flags, so a run can still be used outside them. Robust
 * statistics (median, MAD) keep one bad stretch from hiding another. */
#include "snowride/qa.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "snowride/json.h"
#include "snowride/numerics.h"
#include "qa_internal.h"


sr_qa_thresholds sr_qa_defaults(void)
{
    sr_qa_thresholds t = {
        .sat_frac = 0.001,
        .clip_min_s = 0.05,
        .clip_min_samples = 10,
        .flat_min_s = 2.0,
        .flat_rel = 1e-4,
        .spike_z = 8.0,
        .gps_factor = 3.0,
        .gps_slack_m = 10.0,
        .duration_tol_s = 0.5,
    };
    return t;
}

void sr_qa_thresholds_from_json(sr_qa_thresholds *t, const cJSON *o)
{
    if (!o)
        return;
    t->sat_frac = sr_json_number_or(o, "sat_frac", t->sat_frac);
    t->clip_min_s = sr_json_number_or(o, "clip_min_s", t->clip_min_s);
    t->clip_min_samples = (int)sr_json_number_or(o, "clip_min_samples", t->clip_min_samples);
    t->flat_min_s = sr_json_number_or(o, "flat_min_s", t->flat_min_s);
    t->flat_rel = sr_json_number_or(o, "flat_rel", t->flat_rel);
    t->spike_z = sr_json_number_or(o, "spike_z", t->spike_z);
    t->gps_factor = sr_json_number_or(o, "gps_factor", t->gps_factor);
    t->gps_slack_m = sr_json_number_or(o, "gps_slack_m", t->gps_slack_m);
    t->duration_tol_s = sr_json_number_or(o, "duration_tol_s", t->duration_tol_s);
}


static bool name_is(const char *a, const char *const *names)
{
    for (; *names; names++)
        if (!strcasecmp(a, *names))
            return true;
    return false;
}

/* GPS position steps against the speed (section 2.4.1: GPS refreshed once
 * per second, sampled at 10 Hz, so positions step once per fix). */
static void find_gps(const sr_run *run, sr_channel **v, sr_channel **px, sr_channel **lat,
                     sr_channel **lon)
{
    static const char *const speed_names[] = {"V_gps", "gps_speed", "ground_speed", "speed", NULL};
    static const char *const x_names[] = {"X_gps", NULL};
    static const char *const lat_names[] = {"lat", "latitude", "gps_lat", NULL};
    static const char *const lon_names[] = {"lon", "longitude", "gps_lon", NULL};
    *v = *px = *lat = *lon = NULL;
    for (size_t i = 0; i < run->nchannels; i++) {
        sr_channel *c = &run->channels[i];
        if (name_is(c->name, speed_names))
            *v = c;
        else if (name_is(c->name, x_names))
            *px = c;
        else if (name_is(c->name, lat_names))
            *lat = c;
        else if (name_is(c->name, lon_names))
            *lon = c;
    }
}

void qa_gps_channels(const sr_run *run, bool *need)
{
    sr_channel *c[4];
    find_gps(run, &c[0], &c[1], &c[2], &c[3]);
    for (int k = 0; k < 4; k++)
        if (c[k])
            need[c[k] - run->channels] = true;
}

static void check_gps(sr_run *run, const sr_qa_thresholds *t, cJSON *chans)
{
    sr_channel *v, *px, *lat, *lon;
    find_gps(run, &v, &px, &lat, &lon);
    sr_channel *pos = px ? px : (lat && lon && lat->n == lon->n && lat->rate == lon->rate) ? lat : NULL;
    if (!v || !pos || !v->data || !pos->data || (!px && !lon->data))
        return;
    /* lat/lon: degrees are kept for geographic coordinates (ingest.c), radians
     * otherwise; metres on a sphere (WGS-84 mean radius) */
    const double R = 6371008.8;
    double ks = lat && !strcmp(lat->unit, "deg") ? 3.14159265358979323846 / 180.0 : 1.0;
    qa_flag f;
    qa_flag_begin(&f, pos, "gps_jump", "fail");
    int64_t last = 0;
    double vmax_since = 0;
    for (int64_t i = 1; i < pos->n; i++) {
        double tt = sr_channel_time(pos, i);
        int64_t k = (int64_t)llround((tt - v->t0) * v->rate);
        if (k >= 0 && k < v->n && isfinite(v->data[k]) && fabs(v->data[k]) > vmax_since)
            vmax_since = fabs(v->data[k]);
        double d;
        if (px) {
            d = fabs(pos->data[i] - pos->data[last]);
        } else {
            double dlat = ks * (lat->data[i] - lat->data[last]);
            double dlon = ks * (lon->data[i] - lon->data[last]) *
                          cos(0.5 * ks * (lat->data[i] + lat->data[last]));
            d = R * sqrt(dlat * dlat + dlon * dlon);
        }
        if (!isfinite(d) || d == 0)
            continue; /* same fix repeated */
        double dt = (double)(i - last) / pos->rate;
        double allowed = t->gps_factor * vmax_since * dt + t->gps_slack_m;
        if (d > allowed)
            qa_flag_mark(&f, last, i);
        last = i;
        vmax_since = 0;
    }
    cJSON *th = cJSON_CreateObject();
    cJSON_AddNumberToObject(th, "factor", t->gps_factor);
    cJSON_AddNumberToObject(th, "slack_m", t->gps_slack_m);
    cJSON_AddStringToObject(th, "speed_channel", v->name);
    cJSON *co = cJSON_GetObjectItem(chans, pos->name);
    qa_flag_end(&f, cJSON_GetObjectItem(co, "flags"), th);
}

/* A warning of one range [a, b] on channel c's flags in chans; returns its
 * (empty) threshold object to fill. */
static cJSON *run_warning(cJSON *chans, const sr_channel *c, const char *check, double a, double b)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "check", check);
    cJSON_AddStringToObject(o, "severity", "warn");
    double r[2] = {a, b};
    cJSON_AddItemToArray(cJSON_AddArrayToObject(o, "ranges"), cJSON_CreateDoubleArray(r, 2));
    cJSON_AddNumberToObject(o, "count", 1);
    cJSON *th = cJSON_AddObjectToObject(o, "threshold");
    cJSON_AddItemToArray(cJSON_GetObjectItem(cJSON_GetObjectItem(chans, c->name), "flags"), o);
    return th;
}

/* The reader's "possibly truncated" (a cut at a block boundary that the
 * format cannot prove): a warning on every channel, from its last sample. */
static void check_truncation(sr_run *run, cJSON *chans)
{
    const cJSON *pt = sr_json_path(run->extra, "ingest.possibly_truncated");
    if (!cJSON_IsString(pt))
        return;
    for (size_t i = 0; i < run->nchannels; i++) {
        const sr_channel *c = &run->channels[i];
        double e = sr_channel_time(c, c->n > 0 ? c->n - 1 : 0);
        cJSON_AddStringToObject(run_warning(chans, c, "possibly_truncated", e, e), "why",
                                pt->valuestring);
    }
}

static void check_durations(sr_run *run, const sr_qa_thresholds *t, cJSON *chans)
{
    double tend = -INFINITY;
    for (size_t i = 0; i < run->nchannels; i++) {
        const sr_channel *c = &run->channels[i];
        double e = c->t0 + (double)c->n / c->rate;
        tend = e > tend ? e : tend;
    }
    for (size_t i = 0; i < run->nchannels; i++) {
        const sr_channel *c = &run->channels[i];
        double e = c->t0 + (double)c->n / c->rate;
        if (tend - e <= t->duration_tol_s)
            continue;
        cJSON_AddNumberToObject(run_warning(chans, c, "duration", e, tend), "tolerance_s",
                                t->duration_tol_s);
    }
}

/* Passes from memory: every wanted channel's samples, in windows of the
 * size a re-read run store gives, so both paths run the same code. */
#define QA_WINDOW 8192
static sr_status feed_memory(void *user, qa_stream *q, const bool *want, sr_error *err)
{
    (void)err;
    const sr_run *run = user;
    for (size_t i = 0; i < run->nchannels; i++) {
        const sr_channel *c = &run->channels[i];
        for (int64_t k = 0; c->data && (!want || want[i]) && k < c->n; k += QA_WINDOW)
            qa_stream_feed(q, i, c->data + k, (size_t)(c->n - k < QA_WINDOW ? c->n - k : QA_WINDOW));
    }
    return SR_OK;
}

sr_status sr_qa_run(sr_run *run, const sr_qa_thresholds *th, cJSON **qa_json, int *nfail,
                    int *nwarn, sr_error *err)
{
    sr_qa_thresholds t = th ? *th : sr_qa_defaults();
    qa_stream *q;
    sr_status s = qa_stream_new(run, &t, &q, err);
    if (s == SR_OK)
        s = feed_memory(run, q, NULL, err);
    if (s != SR_OK) {
        qa_stream_free(q);
        return s;
    }
    return qa_complete(run, q, &t, feed_memory, run, qa_json, nfail, nwarn, err);
}

static cJSON *thresholds_json(const sr_qa_thresholds *t)
{
    const struct { const char *key; double value; } rows[] = {
        {"sat_frac", t->sat_frac}, {"clip_min_s", t->clip_min_s},
        {"clip_min_samples", t->clip_min_samples}, {"flat_min_s", t->flat_min_s},
        {"flat_rel", t->flat_rel}, {"spike_z", t->spike_z}, {"gps_factor", t->gps_factor},
        {"gps_slack_m", t->gps_slack_m}, {"duration_tol_s", t->duration_tol_s},
    };
    cJSON *tj = cJSON_CreateObject();
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++)
        cJSON_AddNumberToObject(tj, rows[i].key, rows[i].value);
    return tj;
}

sr_status qa_complete(sr_run *run, qa_stream *q, const sr_qa_thresholds *th, qa_source_fn src,
                      void *user, cJSON **qa_json, int *nfail, int *nwarn, sr_error *err)
{
    sr_qa_thresholds t = *th;
    bool *want = malloc((run->nchannels + 1) * sizeof *want);
    sr_status s = want ? SR_OK : sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "QA of run %s", run->id);
    while (s == SR_OK && qa_stream_next_pass(q, want, err, &s))
        s = src(user, q, want, err);
    free(want);
    if (s != SR_OK) {
        qa_stream_free(q);
        return s;
    }
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "run", run->id);
    cJSON_AddItemToObject(root, "thresholds", thresholds_json(&t));
    cJSON *chans = cJSON_AddObjectToObject(root, "channels");
    const cJSON *gaps_all = cJSON_GetObjectItem(cJSON_GetObjectItem(run->extra, "ingest"), "gaps");
    for (size_t i = 0; i < run->nchannels; i++) {
        sr_channel *c = &run->channels[i];
        cJSON *co = cJSON_AddObjectToObject(chans, c->name);
        const char *sname = c->source[0] ? c->source : c->name;
        cJSON_AddItemToObject(co, "flags", qa_stream_flags(q, i, cJSON_GetObjectItem(gaps_all, sname)));
    }
    qa_stream_free(q);
    check_gps(run, &t, chans);
    check_durations(run, &t, chans);
    check_truncation(run, chans);
    int fails = 0, warns = 0;
    for (size_t i = 0; i < run->nchannels; i++) {
        sr_channel *c = &run->channels[i];
        cJSON *co = cJSON_GetObjectItem(chans, c->name);
        const char *status = "ok";
        const cJSON *fl;
        cJSON_ArrayForEach(fl, cJSON_GetObjectItem(co, "flags")) {
            const char *sev = sr_json_string_or(fl, "severity", "warn");
            if (!strcmp(sev, "fail"))
                status = "fail";
            else if (strcmp(status, "fail"))
                status = "warn";
        }
        cJSON_AddStringToObject(co, "status", status);
        fails += !strcmp(status, "fail");
        warns += !strcmp(status, "warn");
        /* the channel keeps its flags in run.json too (range kept) */
        cJSON *range = c->qa ? cJSON_DetachItemFromObject(c->qa, "range") : NULL;
        cJSON_Delete(c->qa);
        c->qa = cJSON_Duplicate(co, 1);
        if (range)
            cJSON_AddItemToObject(c->qa, "range", range);
    }
    cJSON *sum = cJSON_AddObjectToObject(root, "summary");
    cJSON_AddNumberToObject(sum, "channels", (double)run->nchannels);
    cJSON_AddNumberToObject(sum, "fail", fails);
    cJSON_AddNumberToObject(sum, "warn", warns);
    if (nfail)
        *nfail = fails;
    if (nwarn)
        *nwarn = warns;
    *qa_json = root;
    return SR_OK;
}

void sr_qa_print(const cJSON *qa, FILE *out)
{
    const cJSON *co;
    cJSON_ArrayForEach(co, cJSON_GetObjectItem(qa, "channels")) {
        fprintf(out, "%-24s %-4s", co->string, sr_json_string_or(co, "status", "?"));
        const cJSON *fl;
        cJSON_ArrayForEach(fl, cJSON_GetObjectItem(co, "flags")) {
            const cJSON *r0 = cJSON_GetArrayItem(cJSON_GetObjectItem(fl, "ranges"), 0);
            fprintf(out, "  %s(%s, n=%.0f", sr_json_string_or(fl, "check", "?"),
                    sr_json_string_or(fl, "severity", "?"), sr_json_number_or(fl, "count", 0));
            if (cJSON_GetArraySize(r0) == 2)
                fprintf(out, ", first %.3f-%.3f s", cJSON_GetArrayItem(r0, 0)->valuedouble,
                        cJSON_GetArrayItem(r0, 1)->valuedouble);
            fprintf(out, ")");
        }
        fputc('\n', out);
    }
}
