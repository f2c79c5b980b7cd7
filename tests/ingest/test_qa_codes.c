/* The QA of int16-coded channels from code counts (ingest/qa_codes.c, the
 * path `convert` takes for eDAQ integer channels) against
 *   (a) the general passes (sr_qa_run on the calibrated doubles in memory:
 *       qa_order.c's exact order statistics, which unit.ingest_qa_order
 *       holds to a full sort): qa.json byte for byte;
 *   (b) core's sr_percentile (selection, written independently) on the
 *       calibrated values: the flatline's max_variation = flat_rel x (p99 -
 *       p1) and the spike's sigma = 1.4826 x median |step| (floored at
 *       1e-3 x spread), as qa.json writes them;
 *   (c) the number of passes over the data: one check pass when the codes
 *       resolve everything (the point of it), more when the general passes
 *       take over — forced by a full hash table, and by a value that is no
 *       code's value — with the same qa.json.
 * Channels as hard as logger data: two tones plus noise, a quiet channel
 * with +-1 code steps (ties everywhere, median |step| 0 or 1), gap fills
 * (NaN) inside, clipping at the extreme codes -32768/32767, a constant and
 * a two-valued channel; scales positive and negative, an offset 1e6 codes
 * large (rounding inside every step), no transform at all, a calibration
 * on top; each with a flat stretch and spikes. The data are fed in windows
 * of random sizes (1..9000), so every block boundary of the vectorised
 * loops is crossed. Three seeds. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/json.h"
#include "snowride/numerics.h"
#include "snowride/qa.h"
#include "../../ingest/qa_internal.h"
#include "testlib.h"

#define RATE 2000.0
#define N 120000

typedef struct form {
    const char *what;
    double s, o;
    bool has;
    double cal[2]; /* slope, offset; slope 0: none */
} form;

static const form FORMS[] = {
    {"scale 16/32767", 16.0 / 32767, 0, true, {0, 0}},
    {"negative scale, offset, calibrated", -0.0123, 5.5, true, {9.80665, -2}},
    {"offset 1e6 codes", 1e-3, 1e3, true, {0, 0}},
    {"no transform", 1, 0, false, {0, 0}},
    {"no transform, calibrated", 1, 0, false, {-0.25, 7}},
};
enum { K_TONES, K_QUIET, K_GAPS, K_CLIP, K_CONST, K_TWO, K_N };

static uint64_t rng;
static double urand(void)
{
    rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng >> 11) / 9007199254740992.0;
}

static int clampi(double c)
{
    return c > 32767 ? 32767 : c < -32768 ? -32768 : (int)lrint(c);
}

/* Codes of one channel (NaN marks a gap fill). */
static void make_codes(int kind, double *code)
{
    for (int i = 0; i < N; i++) {
        double t = i / RATE, c;
        switch (kind) {
        case K_TONES:
        case K_GAPS: c = 6000 * sin(2 * M_PI * 3 * t) + 2000 * sin(2 * M_PI * 41 * t) + 9 * urand() - 4; break;
        case K_QUIET: c = 100 + (urand() < 0.1 ? (urand() < 0.5 ? -1 : 1) : 0); break;
        case K_CLIP: c = 50000 * sin(2 * M_PI * 0.5 * t) + 30 * urand(); break;
        case K_CONST: c = -7; break;
        default: c = urand() < 0.5 ? 3 : 4; break;
        }
        code[i] = clampi(c);
    }
    if (kind == K_CONST || kind == K_TWO)
        return;
    for (int i = 20000; i < 27000; i++) /* a flat stretch of 3.5 s */
        code[i] = code[20000];
    for (int k = 0; k < 6; k++) { /* spikes */
        int i = 30000 + (int)(urand() * 80000);
        code[i] = clampi(code[i] + (urand() < 0.5 ? -3000 : 3000));
    }
    if (kind == K_GAPS)
        for (int g = 0; g < 3; g++) {
            int a = 40000 + g * 20000 + (int)(urand() * 5000);
            for (int i = a; i < a + 1000 + g * 3000; i++)
                code[i] = NAN;
        }
}

static void calibrate(const void *ctx, double *x, size_t n)
{
    const double *c = ctx;
    for (size_t i = 0; i < n; i++)
        x[i] = c[0] * x[i] + c[1];
}

typedef struct data {
    sr_run *run;
    const form *f[K_N];
    double *raw[K_N], *cal[K_N];
    int passes;
} data;

static size_t window(void)
{
    return 1 + (size_t)(urand() * 9000);
}

/* Each wanted channel's calibrated values in windows of random sizes. */
static sr_status source(void *user, qa_stream *q, const bool *want, sr_error *err)
{
    (void)err;
    data *d = user;
    d->passes++;
    for (size_t c = 0; c < K_N; c++)
        for (size_t k = 0; want[c] && k < N;) {
            size_t m = window();
            m = m < N - k ? m : N - k;
            qa_stream_feed(q, c, d->cal[c] + k, m);
            k += m;
        }
    return SR_OK;
}

/* qa.json the way convert makes it: codes in the first pass. */
static char *coded_qa(data *d, const sr_qa_thresholds *t)
{
    qa_stream *q;
    sr_error err;
    SR_CHECK(qa_stream_new(d->run, t, &q, &err) == SR_OK, "qa_stream_new");
    for (size_t c = 0; c < K_N; c++)
        qa_stream_code_map(q, c, d->f[c]->s, d->f[c]->o, d->f[c]->has,
                           d->f[c]->cal[0] != 0 ? calibrate : NULL, d->f[c]->cal);
    for (size_t c = 0; c < K_N; c++)
        for (size_t k = 0; k < N;) {
            size_t m = window();
            m = m < N - k ? m : N - k;
            qa_stream_feed_raw(q, c, d->raw[c] + k, m);
            qa_stream_feed(q, c, d->cal[c] + k, m);
            k += m;
        }
    cJSON *qa = NULL;
    d->passes = 0;
    SR_CHECK(qa_complete(d->run, q, t, source, d, &qa, NULL, NULL, &err) == SR_OK, "qa_complete");
    char *s = cJSON_PrintUnformatted(qa);
    cJSON_Delete(qa);
    return s;
}

static const cJSON *threshold(const cJSON *qa, const char *ch, const char *check)
{
    const cJSON *fl, *flags = cJSON_GetObjectItem(sr_json_path(qa, ch), "flags");
    cJSON_ArrayForEach(fl, flags) {
        const cJSON *c = cJSON_GetObjectItem(fl, "check");
        if (cJSON_IsString(c) && !strcmp(c->valuestring, check))
            return cJSON_GetObjectItem(fl, "threshold");
    }
    return NULL;
}

/* A number of qa.json as written against v as written (cJSON prints 15
 * digits when they read back within its epsilon, else 17). */
static bool same_print(const cJSON *item, double v)
{
    cJSON *n = cJSON_CreateNumber(v);
    char *a = cJSON_PrintUnformatted(item), *b = cJSON_PrintUnformatted(n);
    bool same = a && b && !strcmp(a, b);
    free(a);
    free(b);
    cJSON_Delete(n);
    return same;
}

/* (b): the thresholds against sr_percentile on the calibrated values. */
static int independent(const data *d, const char *qa_text, const sr_qa_thresholds *t)
{
    cJSON *qa = cJSON_Parse(qa_text);
    int bad = 0, seen = 0;
    double *w = malloc(N * sizeof *w), *st = malloc(N * sizeof *st);
    for (size_t c = 0; c < K_N; c++) {
        size_t m = 0, ms = 0;
        for (size_t i = 0; i < N; i++) {
            if (isfinite(d->cal[c][i]))
                w[m++] = d->cal[c][i];
            if (i && isfinite(d->cal[c][i]) && isfinite(d->cal[c][i - 1]))
                st[ms++] = fabs(d->cal[c][i] - d->cal[c][i - 1]);
        }
        double p1 = sr_percentile(w, m, 1, NULL), p99 = sr_percentile(w, m, 99, NULL);
        double sigma = 1.4826 * sr_percentile(st, ms, 50, NULL);
        double fl = 1e-3 * (p99 - p1 > 0 ? p99 - p1 : 1.0);
        sigma = sigma > fl ? sigma : fl;
        char path[80];
        snprintf(path, sizeof path, "channels.%s", d->run->channels[c].name);
        const cJSON *tf = threshold(qa, path, "flatline"), *ts = threshold(qa, path, "spike");
        if (tf) {
            seen++;
            bad += !same_print(cJSON_GetObjectItem(tf, "max_variation"), t->flat_rel * (p99 - p1));
        }
        if (ts) {
            seen++;
            bad += !same_print(cJSON_GetObjectItem(ts, "sigma"), sigma);
        }
    }
    free(w);
    free(st);
    cJSON_Delete(qa);
    SR_CHECK(seen >= 6, "thresholds to compare: %d printed", seen);
    return bad;
}

static void one_form(const form *f, uint64_t seed)
{
    rng = seed;
    data d = {.run = sr_run_new("codes")};
    sr_error err;
    for (int c = 0; c < K_N; c++) {
        d.f[c] = f;
        d.raw[c] = malloc(N * sizeof(double));
        double *cal = malloc(N * sizeof *cal);
        make_codes(c, d.raw[c]);
        for (int i = 0; i < N; i++)
            d.raw[c][i] = isnan(d.raw[c][i]) ? NAN : f->has ? d.raw[c][i] * f->s + f->o : d.raw[c][i];
        memcpy(cal, d.raw[c], N * sizeof *cal);
        if (f->cal[0] != 0)
            calibrate(f->cal, cal, N);
        d.cal[c] = cal;
        char name[32];
        snprintf(name, sizeof name, "ch%d", c);
        sr_channel *ch;
        sr_run_adopt_channel(d.run, name, "", "m", RATE, 0, cal, N, &ch, &err);
        double r[2] = {-32768 * fabs(f->s) - 1, 32767 * fabs(f->s) + 1};
        ch->qa = cJSON_CreateObject();
        cJSON_AddItemToObject(ch->qa, "range", cJSON_CreateDoubleArray(r, 2));
    }
    sr_qa_thresholds t = sr_qa_defaults();
    cJSON *ref = NULL;
    SR_CHECK(sr_qa_run(d.run, &t, &ref, NULL, NULL, &err) == SR_OK, "sr_qa_run");
    char *want = cJSON_PrintUnformatted(ref);
    cJSON_Delete(ref);
    /* sr_qa_run copied each channel's flags into c->qa: back to the range only */
    for (size_t c = 0; c < K_N; c++) {
        cJSON *range = cJSON_DetachItemFromObject(d.run->channels[c].qa, "range");
        cJSON_Delete(d.run->channels[c].qa);
        d.run->channels[c].qa = cJSON_CreateObject();
        cJSON_AddItemToObject(d.run->channels[c].qa, "range", range);
    }
    char *got = coded_qa(&d, &t);
    int passes = d.passes;
    SR_CHECK(!strcmp(got, want), "%s, seed %llu: qa.json from code counts = the general passes'",
             f->what, (unsigned long long)seed);
    SR_CHECK(passes == 1, "%s: one pass after the decode (got %d)", f->what, passes);
    SR_CHECK(independent(&d, got, &t) == 0,
             "%s: max_variation and sigma as sr_percentile gives them", f->what);
    /* (c) the general passes taking over: a full hash table */
    size_t keep = qa_codes_hash_max;
    qa_codes_hash_max = 0;
    char *full = coded_qa(&d, &t);
    SR_CHECK(!strcmp(full, want) && d.passes > 1,
             "%s: hash table full -> general passes (%d), same qa.json", f->what, d.passes);
    qa_codes_hash_max = keep;
    /* a value that is no code's (a third of a code step off): general passes */
    double keep_v = d.raw[K_TONES][5000];
    d.raw[K_TONES][5000] += f->s / 3;
    char *off = coded_qa(&d, &t);
    SR_CHECK(!strcmp(off, want) && d.passes > 1,
             "%s: a value off the codes -> general passes (%d), same qa.json", f->what, d.passes);
    d.raw[K_TONES][5000] = keep_v;
    free(want);
    free(got);
    free(full);
    free(off);
    for (int c = 0; c < K_N; c++)
        free(d.raw[c]);
    sr_run_free(d.run);
}

int main(void)
{
    sr_test_begin("ingest_qa_codes");
    for (uint64_t seed = 1; seed <= 3; seed++)
        for (size_t f = 0; f < sizeof FORMS / sizeof FORMS[0]; f++)
            one_form(&FORMS[f], seed * 7919);
    return sr_test_end();
}
