/* convert_stream.c — `convert` of an SIE test in bounded memory (issue 18
 * item 1): decode, calibrate, QA and write block by block.
 *
 * 1. The SIE reader streams each channel's values (sie.h sr_sie_file_stream:
 *    one block per channel in memory); before the first value the run's
 *    layout is mapped, calibrated and named (the manifest, the flag channel),
 *    so every value is calibrated as it arrives (ingest_calib_apply, the
 *    steps of the whole path in the same order: the same bits), appended to
 *    the streaming run-store writer (core runstore.h; queues of 512 KiB per
 *    channel) and counted by the QA's first pass in a second thread
 *    (convert_pipe.c); int16-coded channels are counted by code there
 *    (qa_codes.c), which spares them the order-statistics passes.
 * 2. The sample files are closed and read back in windows of 8192 frames
 *    for the QA's further passes (exact order statistics, then the checks,
 *    qa_stream.c) and the flag switch's events (events.c), each frame read
 *    once, the channels shared out between the reader and a worker thread
 *    (reread_two: the same bytes).
 * 3. The GPS check compares the position with the speed sample by sample
 *    and reads those channels whole (10 Hz in the seed's loggers: 0.6 MB
 *    for two hours).
 * 4. run.json and qa.json are written and the store committed, inside the
 *    caller's staging folder (all outputs of a convert appear together).
 * Memory: about 64 KiB x 8 B of queue + 300 KiB of QA state (int16 codes:
 * 512 KiB while decoding) per channel and 4 MiB of slots,
 * independent of the recording's length (bench/ingest_convert.c measures
 * it). --split, --csv and --mat take the whole path (ingest.c). */
#include "ingest_internal.h"

#include <math.h>
#include <stdio.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/fsutil.h"
#include "snowride/json.h"
#include "snowride/sie.h"
#include "convert_pipe.h"
#include "qa_internal.h"

#define BUF_SAMPLES CONV_PIPE_WINDOW

typedef struct conv {
    sr_sie_file *f;
    const char *input, *stage;
    bool at_root, multi;
    const sr_ingest_options *o;
    int64_t test_id;
    const cJSON *m, *mrun;
    const sr_qa_thresholds *th;
    sr_run *run;              /* the layout (no data), owned by the reader */
    ingest_calib *cal;
    qa_stream *qa;
    conv_pipe *pipe;          /* a QA worker beside the decode or the reader, or NULL */
    bool *side;               /* re-read: channel i to the worker */
    sr_run_stream *w;
    double *buf;
    long flag;
    double debounce_s;
    ingest_switch sw;
    int pass;                 /* re-read passes done */
    int64_t *fill;            /* GPS channels: samples loaded */
    bool *coded;              /* channel i int16-coded (re-read passes decode the SIE again) */
    const bool *want;         /* the re-read pass's channels */
    int64_t *got;             /* re-decode: values of each channel so far */
    struct stat st0;          /* the input when first opened */
} conv;

static void calibrate(const void *cal, double *x, size_t n)
{
    ingest_calib_apply(cal, x, n);
}

/* The run's int16-coded channels (the eDAQ's integer channels) to the QA:
 * their order statistics come from code counts (qa_codes.c). */
static void code_maps(conv *k, const sr_run *run)
{
    for (size_t c = 0; c < run->nchannels; c++)
        for (size_t i = 0; i < sr_sie_channel_count(k->f); i++) {
            const sr_sie_channel_info *ci = sr_sie_channel_at(k->f, i);
            double s, o;
            bool has;
            if (ci->test_id == run->test_id && ci->convertible &&
                !strcmp(ci->name, run->channels[c].source) &&
                sr_sie_channel_int16(k->f, i, &s, &o, &has)) {
                qa_stream_code_map(k->qa, c, s, o, has, calibrate, &k->cal[c]);
                k->coded[c] = true;
                break;
            }
        }
}

/* The layout, before any value: mapped, named, the writer and QA opened. */
static sr_status conv_begin(void *user, sr_run *run, const int64_t *expected, sr_error *err)
{
    conv *k = user;
    k->run = run;
    k->cal = calloc(run->nchannels + 1, sizeof *k->cal);
    k->buf = malloc(BUF_SAMPLES * sizeof *k->buf);
    k->coded = calloc(run->nchannels + 1, sizeof *k->coded);
    if (!k->cal || !k->buf || !k->coded)
        return sr_error_set(err, SR_E_NOMEM, k->input, -1, -1, "out of memory");
    sr_status s = ingest_apply_manifest(run, k->m, k->o->manifest, k->cal, err);
    if (s == SR_OK)
        s = ingest_name_run(run, k->input, k->o, k->test_id, k->multi, k->m, k->mrun, &k->flag,
                            &k->debounce_s, err);
    char dir[1200];
    if (k->at_root)
        snprintf(dir, sizeof dir, "%s", k->stage);
    else
        snprintf(dir, sizeof dir, "%s/%s", k->stage, run->id);
    if (s == SR_OK)
        s = sr_run_stream_begin(run, expected, dir, true, &k->w, err);
    if (s == SR_OK)
        s = qa_stream_new(run, k->th, &k->qa, err);
    if (s == SR_OK) {
        code_maps(k, run);
        k->pipe = conv_pipe_start(k->qa);
    }
    return s;
}

/* No calibration step: ingest_calib_apply_to is a copy. */
static bool identity(const ingest_calib *c)
{
    return !(c->raw || c->linear || c->si);
}

/* Values of one channel: calibrated, counted, written (without a
 * calibration, the decoded values themselves). */
static sr_status conv_put(void *user, size_t ch, const double *v, size_t n, sr_error *err)
{
    conv *k = user;
    sr_status s = SR_OK;
    bool same = identity(&k->cal[ch]);
    while (n > 0 && s == SR_OK) {
        size_t m = n < BUF_SAMPLES ? n : BUF_SAMPLES;
        double *raw = NULL, *cal = k->buf;
        if (k->pipe) {
            conv_pipe_slot(k->pipe, &raw, &cal);
            memcpy(raw, v, m * sizeof *v);
        } else {
            qa_stream_feed_raw(k->qa, ch, v, m);
        }
        if (same)
            cal = (double *)v; /* (only read from here on) */
        else
            ingest_calib_apply_to(&k->cal[ch], v, cal, m);
        if (k->pipe)
            conv_pipe_push(k->pipe, ch, m, same ? CONV_PIPE_SAME : CONV_PIPE_BOTH);
        else
            qa_stream_feed(k->qa, ch, cal, m);
        s = sr_run_stream_append(k->w, ch, cal, m, err);
        v += m;
        n -= m;
    }
    return s;
}

/* A window read back from the written store: to the QA's pass (the
 * worker's channels through its slots), and in the first pass to the flag
 * switch (the flag channel stays with the reader). */
static sr_status reread_chunk(void *user, size_t ch, const double *v, size_t n, sr_error *err)
{
    (void)err;
    conv *k = user;
    if (k->pipe && k->side[ch]) {
        for (size_t m; n > 0; v += m, n -= m) {
            m = n < BUF_SAMPLES ? n : BUF_SAMPLES;
            double *raw, *cal;
            conv_pipe_slot(k->pipe, &raw, &cal);
            memcpy(cal, v, m * sizeof *v);
            conv_pipe_push(k->pipe, ch, m, CONV_PIPE_CAL);
        }
        return SR_OK;
    }
    qa_stream_feed(k->qa, ch, v, n);
    if (k->pass == 1 && (long)ch == k->flag)
        ingest_switch_feed(&k->sw, v, n);
    return SR_OK;
}

/* ---- a re-read pass from the SIE file again ----
 * The store holds, for every channel, ingest_calib_apply_to of the values
 * the SIE stream gave (conv_put; float64 samples keep every bit), so a
 * second decode of the unchanged file, calibrated the same way, gives the
 * checks the same doubles in the same order. For int16-coded channels that
 * reads the file (2 bytes a sample) instead of the store (8 bytes a sample
 * through libsndfile): the check pass's input at a quarter of the bytes.
 * (Other channels come back the same way, at about the store's cost.)
 * Taken when int16-coded channels hold at least half of the wanted samples
 * and the input's size, time and inode are those of the first open; else
 * the store (also with SNOWRIDE_CONVERT_REREAD_STORE set: the tests compare
 * both). A count that differs from the store's (the file changed meanwhile)
 * is an error. */
static bool same_file(const struct stat *a, const struct stat *b)
{
    return a->st_dev == b->st_dev && a->st_ino == b->st_ino && a->st_size == b->st_size &&
           a->st_mtim.tv_sec == b->st_mtim.tv_sec && a->st_mtim.tv_nsec == b->st_mtim.tv_nsec;
}

static bool redecode_ok(const conv *k, const bool *w)
{
    struct stat st;
    if (getenv("SNOWRIDE_CONVERT_REREAD_STORE") || stat(k->input, &st) != 0 ||
        !same_file(&st, &k->st0))
        return false;
    int64_t coded = 0, all = 0;
    for (size_t i = 0; i < k->run->nchannels; i++)
        if (w[i]) {
            all += k->run->channels[i].n;
            coded += k->coded[i] ? k->run->channels[i].n : 0;
        }
    return coded > 0 && 2 * coded >= all;
}

static sr_status redo_begin(void *user, sr_run *layout, const int64_t *expected, sr_error *err)
{
    (void)expected;
    conv *k = user;
    bool same = layout->nchannels == k->run->nchannels;
    for (size_t i = 0; same && i < layout->nchannels; i++)
        same = !strcmp(layout->channels[i].source, k->run->channels[i].source);
    return same ? SR_OK
                : sr_error_set(err, SR_E_IO, k->input, -1, -1,
                               "the file changed while being converted (its channels differ)");
}

/* Values of one channel again: calibrated (into the worker's slot for its
 * channels), to the QA pass as reread_chunk gives them. */
static sr_status redo_put(void *user, size_t ch, const double *v, size_t n, sr_error *err)
{
    conv *k = user;
    if (!k->want[ch])
        return SR_OK;
    k->got[ch] += (int64_t)n;
    if (k->got[ch] > k->run->channels[ch].n)
        return sr_error_set(err, SR_E_IO, k->input, -1, -1,
                            "the file changed while being converted (channel %s)",
                            k->run->channels[ch].name);
    for (size_t m; n > 0; v += m, n -= m) {
        m = n < BUF_SAMPLES ? n : BUF_SAMPLES;
        if (k->pipe && k->side[ch]) {
            double *raw, *cal;
            conv_pipe_slot(k->pipe, &raw, &cal);
            ingest_calib_apply_to(&k->cal[ch], v, cal, m);
            conv_pipe_push(k->pipe, ch, m, CONV_PIPE_CAL);
        } else if (identity(&k->cal[ch])) {
            reread_chunk(k, ch, v, m, err);
        } else {
            ingest_calib_apply_to(&k->cal[ch], v, k->buf, m);
            reread_chunk(k, ch, k->buf, m, err);
        }
    }
    return SR_OK;
}

static sr_status redecode(conv *k, const bool *w, sr_error *err)
{
    sr_sie_file *f;
    sr_status s = ingest_open_sie(k->input, k->o->salvage, &f, err);
    if (s != SR_OK)
        return s;
    k->want = w;
    k->got = calloc(k->run->nchannels + 1, sizeof *k->got);
    sr_run *again = NULL;
    sr_sie_sink sink = {redo_begin, redo_put, k};
    s = k->got ? sr_sie_file_stream(f, k->test_id, &sink, &again, err)
               : sr_error_set(err, SR_E_NOMEM, k->input, -1, -1, "out of memory");
    for (size_t i = 0; i < k->run->nchannels && s == SR_OK; i++)
        if (w[i] && k->got[i] != k->run->channels[i].n)
            s = sr_error_set(err, SR_E_IO, k->input, -1, -1,
                             "the file changed while being converted (channel %s)",
                             k->run->channels[i].name);
    sr_run_free(again);
    sr_sie_close(f);
    free(k->got);
    k->got = NULL;
    return s;
}

/* A pass over the channels of w: one reader of the sample files (each
 * frame read once), the wanted channels dealt alternately to it and to a
 * worker thread (convert_pipe.c; the flag channel to the reader), each
 * feeding only its channels' QA state in the order read, so every channel
 * sees the same values in the same order as a single thread gives it: the
 * same bytes, whatever the scheduling. */
static sr_status reread_two(conv *k, const bool *w, sr_error *err)
{
    size_t nch = k->run->nchannels, nw = 0;
    k->side = calloc(nch + 1, sizeof *k->side);
    if (!k->side)
        return sr_error_set(err, SR_E_NOMEM, k->input, -1, -1, "out of memory");
    /* the reader keeps every second channel; one in four when it also
     * decodes (perf: the decode and calibration of 4 channels weigh about
     * two channels' checks) */
    bool dec = redecode_ok(k, w);
    size_t every = dec ? 4 : 2;
    for (size_t i = 0; i < nch; i++)
        if (w[i] && (long)i != k->flag)
            k->side[i] = nw++ % every != 0;
    k->pipe = nw > 1 ? conv_pipe_start(k->qa) : NULL;
    sr_status s = dec ? redecode(k, w, err)
                      : sr_run_stream_read(sr_run_stream_path(k->w), k->run, w, reread_chunk, k, err);
    conv_pipe_stop(k->pipe);
    k->pipe = NULL;
    free(k->side);
    k->side = NULL;
    return s;
}

static sr_status reread(void *user, qa_stream *q, const bool *want, sr_error *err)
{
    (void)q;
    conv *k = user;
    k->pass++;
    bool *w = malloc((k->run->nchannels + 1) * sizeof *w);
    if (!w)
        return sr_error_set(err, SR_E_NOMEM, k->input, -1, -1, "out of memory");
    for (size_t i = 0; i < k->run->nchannels; i++)
        w[i] = want[i] || (k->pass == 1 && (long)i == k->flag);
    sr_status s = reread_two(k, w, err);
    free(w);
    if (s == SR_OK && k->pass == 1 && k->flag >= 0)
        ingest_switch_end(&k->sw);
    return s;
}

static sr_status load_chunk(void *user, size_t ch, const double *v, size_t n, sr_error *err)
{
    (void)err;
    conv *k = user;
    memcpy(k->run->channels[ch].data + k->fill[ch], v, n * sizeof *v);
    k->fill[ch] += (int64_t)n;
    return SR_OK;
}

/* The GPS check's channels, whole (they are small: see the top). */
static sr_status load_gps(conv *k, sr_error *err)
{
    sr_run *run = k->run;
    bool *need = calloc(run->nchannels + 1, sizeof *need);
    k->fill = calloc(run->nchannels + 1, sizeof *k->fill);
    sr_status s = need && k->fill ? SR_OK
                                  : sr_error_set(err, SR_E_NOMEM, k->input, -1, -1, "memory");
    if (s == SR_OK)
        qa_gps_channels(run, need);
    for (size_t i = 0; i < run->nchannels && s == SR_OK; i++) {
        sr_channel *c = &run->channels[i];
        if (need[i] && !(c->data = malloc((size_t)(c->n > 0 ? c->n : 1) * sizeof *c->data)))
            s = sr_error_set(err, SR_E_NOMEM, k->input, -1, -1, "GPS channel %s", c->name);
    }
    if (s == SR_OK)
        s = sr_run_stream_read(sr_run_stream_path(k->w), run, need, load_chunk, k, err);
    free(need);
    return s;
}

/* After the decode: QA passes over the written store, events, qa.json,
 * commit. */
static sr_status conv_finish(conv *k, sr_ingest_result *res, sr_error *err)
{
    sr_status s = sr_run_stream_close_files(k->w, err);
    bool want_sw = false;
    if (s == SR_OK && k->flag >= 0) {
        double lo, hi;
        qa_stream_range(k->qa, (size_t)k->flag, &lo, &hi);
        want_sw = ingest_switch_begin(&k->sw, k->run, (size_t)k->flag, lo, hi,
                                      k->run->channels[k->flag].n, k->debounce_s);
    }
    if (!want_sw)
        k->flag = -1;
    if (s == SR_OK)
        s = load_gps(k, err);
    cJSON *qa = NULL;
    int nf = 0, nw = 0;
    if (s == SR_OK) {
        s = qa_complete(k->run, k->qa, k->th, reread, k, &qa, &nf, &nw, err);
        k->qa = NULL;
    }
    /* (the flag channel has samples, so its QA's check pass, the first
     * re-read, fed the switch) */
    if (s == SR_OK && k->o->strict && nf > 0)
        s = sr_error_set(err, SR_E_RANGE, k->run->source, -1, -1,
                         "run %s: %d channel(s) failed QA (--strict)", k->run->id, nf);
    if (s == SR_OK) {
        char p[4400];
        sr_path_join(p, sizeof p, sr_run_stream_path(k->w), "qa.json");
        s = sr_json_write_file(p, qa, true, err);
    }
    if (s == SR_OK) {
        s = sr_run_stream_commit(k->w, err);
        k->w = NULL;
    }
    if (s != SR_OK) {
        cJSON_Delete(qa);
        return s;
    }
    ingest_note_result(res, k->run, qa, nf, nw);
    return SR_OK;
}

sr_status ingest_convert_stream(const char *input, const char *stage, bool at_root,
                                const sr_ingest_options *o, int64_t test_id, bool multi,
                                const cJSON *m, const cJSON *mrun, const sr_qa_thresholds *th,
                                sr_ingest_result *res, sr_error *err)
{
    sr_sie_file *f;
    struct stat st0;
    if (stat(input, &st0) != 0)
        memset(&st0, 0, sizeof st0); /* (never equal to a later stat: the store is read) */
    sr_status s = ingest_open_sie(input, o->salvage, &f, err);
    if (s != SR_OK)
        return s;
    conv k = {.f = f, .input = input, .stage = stage, .at_root = at_root, .multi = multi, .o = o,
              .test_id = test_id, .m = m, .mrun = mrun, .th = th, .flag = -1, .st0 = st0};
    sr_sie_sink sink = {conv_begin, conv_put, &k};
    sr_run *run = NULL;
    s = sr_sie_file_stream(f, test_id, &sink, &run, err);
    conv_pipe_stop(k.pipe); /* the QA's first pass complete */
    k.pipe = NULL;
    sr_sie_close(f);
    if (s == SR_OK && !k.w)
        s = sr_error_set(err, SR_E_NOTFOUND, input, -1, -1,
                         "test %lld has no time-history channel with data", (long long)test_id);
    if (s == SR_OK) {
        /* run.json's keys in the whole path's order: the reader's record
         * first, then what the manifest left unmapped */
        cJSON *ing = cJSON_GetObjectItem(run->extra, "ingest");
        cJSON *um = cJSON_DetachItemFromObject(ing, "unmapped");
        if (um)
            cJSON_AddItemToObject(ing, "unmapped", um);
        s = conv_finish(&k, res, err);
    }
    sr_run_stream_abort(k.w);
    qa_stream_free(k.qa);
    ingest_switch_free(&k.sw);
    free(k.cal);
    free(k.buf);
    free(k.fill);
    free(k.coded);
    sr_run_free(run);
    return s;
}
