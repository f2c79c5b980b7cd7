/* runstore_stream.c — the run store written as the samples arrive, and read
 * back in windows (runstore.h "Streaming"), so that a recording of any length
 * is converted in bounded memory (issue 18 item 1).
 *
 * Each channel has a queue of samples: up to QUEUE_SAMPLES in memory, and
 * what comes beyond while the other columns of its sample file lag behind
 * goes to an unlinked spill file in the staging folder (a reader giving whole
 * channels one after another costs disk, never memory). Whenever every column
 * of a file holds CHUNK_FRAMES samples, that many frames are interleaved and
 * handed to libsndfile, which writes them in order and patches the header
 * sizes at sf_close. Same libsndfile calls, same format choice and the same
 * NaN padding as the whole-run writer (runstore.c), so the bytes are equal
 * (tests/core/test_runstore_stream.c). The format is chosen when the file is
 * opened, from the expected sample counts: plain WAV while the data fits
 * 4e9 bytes, RF64 beyond; a WAV that would grow past that is an error
 * naming the file. */
#define _GNU_SOURCE /* pread/pwrite, mkostemp */
#include "snowride/runstore.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sndfile.h>
#include "lazy_sndfile.h" /* libsndfile loaded on first use */
#include "runstore_internal.h"

#include "snowride/fsutil.h"
#include "snowride/json.h"

#define CHUNK_FRAMES 8192      /* frames per sf_writef_double / read chunk */
#define QUEUE_SAMPLES 65536    /* in-memory samples per channel queue (512 KiB) */

typedef struct queue {
    double *buf;               /* QUEUE_SAMPLES; live samples [head, head + len) */
    size_t head, len;
    int spill;                 /* -1 none; else older samples than buf's */
    int64_t spill_w, spill_r;  /* bytes written / consumed */
    int64_t total;             /* samples appended */
} queue;

typedef struct rate_file {
    double rate;
    char name[64];
    SNDFILE *sf;
    size_t ncol;
    size_t *cols;              /* channel index of each column */
    int64_t written;           /* frames written */
    bool rf64;
} rate_file;

struct sr_run_stream {
    sr_run *run;               /* the layout, not owned */
    sr_adir *dir;
    char target[4096];         /* the folder asked for (messages) */
    queue *q;                  /* per channel */
    size_t *file_of;           /* per channel: its rate file */
    rate_file *files;
    size_t nfiles;
    double *frame_buf, *col_buf;
    size_t nch;                /* the layout's channels (abort runs without it) */
    bool closed;
};

static sr_status spill_open(sr_run_stream *w, queue *q, sr_error *err)
{
    char path[4400];
    sr_path_join(path, sizeof path, sr_adir_path(w->dir), ".spill.XXXXXX");
    q->spill = mkostemp(path, O_CLOEXEC);
    if (q->spill < 0)
        return sr_error_set(err, SR_E_IO, w->target, -1, -1, "cannot create a spill file: %s",
                            strerror(errno));
    unlink(path); /* gone with the descriptor, whatever happens */
    return SR_OK;
}

static sr_status spill_write(sr_run_stream *w, queue *q, const double *v, size_t n, sr_error *err)
{
    sr_status s = q->spill < 0 ? spill_open(w, q, err) : SR_OK;
    const char *p = (const char *)v;
    size_t left = n * sizeof *v;
    while (s == SR_OK && left > 0) {
        ssize_t k = pwrite(q->spill, p, left, (off_t)q->spill_w);
        if (k <= 0)
            return sr_error_set(err, SR_E_IO, w->target, -1, -1, "spill file write failed: %s",
                                strerror(errno));
        p += k;
        left -= (size_t)k;
        q->spill_w += k;
    }
    return s;
}

/* Append n samples to a queue: into memory while it has room and nothing
 * older is spilled; else the memory part goes to the spill file first. */
static sr_status queue_put(sr_run_stream *w, queue *q, const double *v, size_t n, sr_error *err)
{
    q->total += (int64_t)n;
    if (q->head + q->len + n > QUEUE_SAMPLES && q->head > 0) {
        memmove(q->buf, q->buf + q->head, q->len * sizeof *q->buf);
        q->head = 0;
    }
    if (q->len + n <= QUEUE_SAMPLES && q->spill_w == q->spill_r) {
        memcpy(q->buf + q->head + q->len, v, n * sizeof *v);
        q->len += n;
        return SR_OK;
    }
    sr_status s = spill_write(w, q, q->buf + q->head, q->len, err);
    q->head = q->len = 0;
    return s == SR_OK ? spill_write(w, q, v, n, err) : s;
}

static size_t queue_avail(const queue *q)
{
    return (size_t)((q->spill_w - q->spill_r) / (int64_t)sizeof(double)) + q->len;
}

/* Take n samples (n <= queue_avail) into dst[0], dst[stride], ..., the
 * oldest first (stride > 1: straight into the interleaved frames; what is
 * spilled comes back through tmp, CHUNK_FRAMES samples). */
static sr_status queue_take(sr_run_stream *w, queue *q, double *dst, size_t stride, size_t n,
                            double *tmp, sr_error *err)
{
    while (n > 0 && q->spill_w > q->spill_r) {
        size_t bytes = (stride == 1 ? n : (n < CHUNK_FRAMES ? n : CHUNK_FRAMES)) * sizeof *dst;
        if ((int64_t)bytes > q->spill_w - q->spill_r)
            bytes = (size_t)(q->spill_w - q->spill_r);
        double *into = stride == 1 ? dst : tmp;
        ssize_t k = pread(q->spill, into, bytes, (off_t)q->spill_r);
        if (k <= 0 || k % (ssize_t)sizeof *dst)
            return sr_error_set(err, SR_E_IO, w->target, -1, -1, "spill file read failed");
        q->spill_r += k;
        size_t got = (size_t)k / sizeof *dst;
        for (size_t i = 0; stride > 1 && i < got; i++)
            dst[i * stride] = tmp[i];
        dst += got * stride;
        n -= got;
    }
    if (q->spill_w == q->spill_r && q->spill >= 0) {
        /* all read back: start the spill file over */
        q->spill_w = q->spill_r = 0;
        if (ftruncate(q->spill, 0) != 0)
            return sr_error_set(err, SR_E_IO, w->target, -1, -1, "spill file truncate failed");
    }
    const double *src = q->buf + q->head;
    if (stride == 1)
        memcpy(dst, src, n * sizeof *dst);
    else
        for (size_t i = 0; i < n; i++)
            dst[i * stride] = src[i];
    q->head += n;
    q->len -= n;
    return SR_OK;
}

/* The common case of put_frames: every column's nf samples in memory in
 * one piece (the caller's block or the queue's buffer, nothing spilled),
 * interleaved frame by frame (the stores in order) and taken from the
 * queues; false when a column has fewer or some are spilled. */
static bool interleave_whole(sr_run_stream *w, rate_file *f, size_t nf, size_t dc, const double *dv)
{
    enum { MAXC = 64 };
    const double *src[MAXC];
    if (f->ncol > MAXC)
        return false;
    for (size_t c = 0; c < f->ncol; c++) {
        queue *q = &w->q[f->cols[c]];
        if (c == dc && dv)
            src[c] = dv;
        else if (q->spill_w == q->spill_r && q->len >= nf)
            src[c] = q->buf + q->head;
        else
            return false;
    }
    size_t nc = f->ncol;
    double *o = w->frame_buf;
    for (size_t k = 0; k < nf; k++, o += nc)
        for (size_t c = 0; c < nc; c++)
            o[c] = src[c][k];
    for (size_t c = 0; c < nc; c++)
        if (!(c == dc && dv)) {
            w->q[f->cols[c]].head += nf;
            w->q[f->cols[c]].len -= nf;
        }
    return true;
}

/* nf frames of file f to libsndfile: column dc (< ncol) from dv, the caller's
 * block (the next samples of that column, its queue empty), the others from
 * their queues; columns that have run out are padded with NaN, as the
 * whole-run writer pads shorter channels. A one-column file is written from
 * the caller's block or the queue's memory without a copy (libsndfile writes
 * host-order doubles from the pointer given). */
static sr_status put_frames(sr_run_stream *w, rate_file *f, size_t nf, size_t dc, const double *dv,
                            sr_error *err)
{
    sr_status s = SR_OK;
    const double *out = w->frame_buf;
    queue *q0 = &w->q[f->cols[0]];
    if (f->ncol == 1 && dv)
        out = dv;
    else if (f->ncol == 1 && q0->spill_w == q0->spill_r && q0->len >= nf) {
        out = q0->buf + q0->head; /* (consumed here; nothing writes it before sf_writef) */
        q0->head += nf;
        q0->len -= nf;
    }
    if (out == w->frame_buf && interleave_whole(w, f, nf, dc, dv))
        out = NULL; /* (done: frame_buf holds the frames) */
    for (size_t c = 0; c < f->ncol && s == SR_OK && out == w->frame_buf; c++) {
        double *dst = w->frame_buf + c;
        if (c == dc && dv) {
            for (size_t k = 0; k < nf; k++)
                dst[k * f->ncol] = dv[k];
            continue;
        }
        queue *q = &w->q[f->cols[c]];
        size_t have = queue_avail(q);
        size_t take = have < nf ? have : nf;
        s = queue_take(w, q, dst, f->ncol, take, w->col_buf, err);
        for (size_t k = take; k < nf; k++)
            dst[k * f->ncol] = NAN;
    }
    if (s != SR_OK)
        return s;
    double bytes = (double)(f->written + (int64_t)nf) * (double)f->ncol * (double)sizeof(double);
    if (!f->rf64 && bytes > SR_RUNSTORE_WAV_MAX_BYTES)
        return sr_error_set(err, SR_E_RANGE, w->target, -1, -1,
                            "%s: more samples than the recording declared, beyond what a plain "
                            "WAV holds (4e9 bytes)", f->name);
    if (!out)
        out = w->frame_buf;
    if (sf_writef_double(f->sf, out, (sf_count_t)nf) != (sf_count_t)nf)
        return sr_error_set(err, SR_E_IO, w->target, -1, -1, "%s: write failed: %s", f->name,
                            sf_strerror(f->sf));
    f->written += (int64_t)nf;
    return SR_OK;
}

static sr_status write_frames(sr_run_stream *w, rate_file *f, size_t nf, sr_error *err)
{
    return put_frames(w, f, nf, SIZE_MAX, NULL, err);
}

static sr_status open_rate_files(sr_run_stream *w, const int64_t *expected, sr_error *err)
{
    sr_run *run = w->run;
    double *rates = malloc((run->nchannels + 1) * sizeof *rates);
    w->files = calloc(run->nchannels + 1, sizeof *w->files);
    if (!rates || !w->files) {
        free(rates);
        return sr_error_set(err, SR_E_NOMEM, w->target, -1, -1, "out of memory");
    }
    w->nfiles = sr_runstore_rates(run, rates);
    sr_status s = SR_OK;
    for (size_t r = 0; r < w->nfiles && s == SR_OK; r++) {
        rate_file *f = &w->files[r];
        f->rate = rates[r];
        sr_run_rate_file(f->rate, f->name, sizeof f->name);
        f->cols = malloc(run->nchannels * sizeof *f->cols);
        if (!f->cols) {
            s = sr_error_set(err, SR_E_NOMEM, w->target, -1, -1, "out of memory");
            break;
        }
        int64_t frames = 0;
        for (size_t i = 0; i < run->nchannels; i++)
            if (run->channels[i].rate == f->rate) {
                w->file_of[i] = r;
                snprintf(run->channels[i].file, sizeof run->channels[i].file, "%.31s", f->name);
                run->channels[i].column = (int)f->ncol;
                f->cols[f->ncol++] = i;
                if (expected && expected[i] > frames)
                    frames = expected[i];
            }
        char path[4400];
        sr_path_join(path, sizeof path, sr_adir_path(w->dir), f->name);
        SF_INFO info = {0};
        info.samplerate = sr_runstore_wav_rate(f->rate);
        info.channels = (int)f->ncol;
        f->rf64 = (double)frames * (double)f->ncol * (double)sizeof(double) >
                  SR_RUNSTORE_WAV_MAX_BYTES;
        info.format = (f->rf64 ? SF_FORMAT_RF64 : SF_FORMAT_WAV) | SF_FORMAT_DOUBLE;
        f->sf = sf_open(path, SFM_WRITE, &info);
        if (!f->sf) {
            s = sr_error_set(err, SR_E_IO, w->target, -1, -1, "%s: cannot create sample file: %s",
                             f->name, sf_strerror(NULL));
            break;
        }
        /* as runstore.c: no time-stamped PEAK chunk, values unscaled */
        sf_command(f->sf, SFC_SET_ADD_PEAK_CHUNK, NULL, SF_FALSE);
        sf_command(f->sf, SFC_SET_NORM_DOUBLE, NULL, SF_FALSE);
    }
    free(rates);
    return s;
}

sr_status sr_run_stream_begin(sr_run *layout, const int64_t *expected, const char *dir, bool force,
                              sr_run_stream **out, sr_error *err)
{
    *out = NULL;
    if (layout->nchannels == 0)
        return sr_error_set(err, SR_E_INVALID, dir, -1, -1, "a run store needs a channel");
    sr_run_stream *w = calloc(1, sizeof *w);
    if (!w)
        return sr_error_set(err, SR_E_NOMEM, dir, -1, -1, "out of memory");
    w->run = layout;
    snprintf(w->target, sizeof w->target, "%s", dir);
    size_t nch = layout->nchannels, maxcol = 0;
    w->nch = nch;
    w->q = calloc(nch, sizeof *w->q);
    w->file_of = calloc(nch, sizeof *w->file_of);
    sr_status s = w->q && w->file_of ? SR_OK
                                     : sr_error_set(err, SR_E_NOMEM, dir, -1, -1, "out of memory");
    for (size_t i = 0; i < nch && w->q; i++)
        w->q[i].spill = -1; /* before anything can fail: abort closes them */
    for (size_t i = 0; i < nch && s == SR_OK; i++) {
        layout->channels[i].n = 0;
        if (!(w->q[i].buf = malloc(QUEUE_SAMPLES * sizeof(double))))
            s = sr_error_set(err, SR_E_NOMEM, dir, -1, -1, "out of memory");
    }
    if (s == SR_OK)
        s = sr_adir_begin(dir, force, &w->dir, err);
    if (s == SR_OK)
        s = open_rate_files(w, expected, err);
    for (size_t r = 0; r < w->nfiles; r++)
        maxcol = w->files[r].ncol > maxcol ? w->files[r].ncol : maxcol;
    if (s == SR_OK) {
        w->frame_buf = malloc((size_t)CHUNK_FRAMES * maxcol * sizeof(double));
        w->col_buf = malloc((size_t)CHUNK_FRAMES * sizeof(double));
        if (!w->frame_buf || !w->col_buf)
            s = sr_error_set(err, SR_E_NOMEM, dir, -1, -1, "out of memory");
    }
    if (s != SR_OK) {
        sr_run_stream_abort(w);
        return s;
    }
    *out = w;
    return SR_OK;
}

/* Whole chunks of frames while every column of the file has them. */
static sr_status drain(sr_run_stream *w, rate_file *f, sr_error *err)
{
    for (;;) {
        size_t m = SIZE_MAX;
        for (size_t c = 0; c < f->ncol; c++) {
            size_t a = queue_avail(&w->q[f->cols[c]]);
            m = a < m ? a : m;
        }
        if (m < CHUNK_FRAMES)
            return SR_OK;
        sr_status s = write_frames(w, f, CHUNK_FRAMES, err);
        if (s != SR_OK)
            return s;
    }
}

/* The first samples of v that can go to the file at once, without a copy
 * into the queue: channel ch's queue is empty and every other column of its
 * file holds them (its frames are next in the file). */
static size_t direct_frames(const sr_run_stream *w, const rate_file *f, size_t ch, size_t n,
                            size_t *col)
{
    if (queue_avail(&w->q[ch]) > 0)
        return 0;
    size_t m = n;
    for (size_t c = 0; c < f->ncol; c++) {
        if (f->cols[c] == ch) {
            *col = c;
            continue;
        }
        size_t a = queue_avail(&w->q[f->cols[c]]);
        m = a < m ? a : m;
    }
    return m;
}

sr_status sr_run_stream_append(sr_run_stream *w, size_t ch, const double *v, size_t n, sr_error *err)
{
    if (w->closed || ch >= w->run->nchannels)
        return sr_error_set(err, SR_E_INVALID, w->target, -1, -1, "append after close or to no channel");
    queue *q = &w->q[ch];
    rate_file *f = &w->files[w->file_of[ch]];
    sr_status s = SR_OK;
    /* frames that are next in the file straight from v, in chunks (the
     * bytes written are the same however the frames are cut) */
    size_t col = 0, d = direct_frames(w, f, ch, n, &col);
    for (size_t k; d > 0 && s == SR_OK; d -= k, v += k, n -= k) {
        k = d < CHUNK_FRAMES || f->ncol == 1 ? d : CHUNK_FRAMES;
        q->total += (int64_t)k;
        w->run->channels[ch].n += (int64_t)k;
        s = put_frames(w, f, k, col, v, err);
    }
    /* the rest in pieces of at most a queue, so a huge append never sits
     * in memory */
    while (n > 0 && s == SR_OK) {
        size_t k = n < QUEUE_SAMPLES ? n : QUEUE_SAMPLES;
        s = queue_put(w, q, v, k, err);
        if (s == SR_OK)
            s = drain(w, f, err);
        w->run->channels[ch].n += (int64_t)k;
        v += k;
        n -= k;
    }
    return s;
}

const char *sr_run_stream_path(const sr_run_stream *w)
{
    return sr_adir_path(w->dir);
}

sr_status sr_run_stream_close_files(sr_run_stream *w, sr_error *err)
{
    sr_status s = SR_OK;
    for (size_t r = 0; r < w->nfiles; r++) {
        rate_file *f = &w->files[r];
        int64_t frames = 0;
        for (size_t c = 0; c < f->ncol; c++)
            frames = w->q[f->cols[c]].total > frames ? w->q[f->cols[c]].total : frames;
        while (s == SR_OK && f->written < frames) {
            int64_t left = frames - f->written;
            s = write_frames(w, f, left < CHUNK_FRAMES ? (size_t)left : CHUNK_FRAMES, err);
        }
        if (s == SR_OK && sr_fs_injected_failure())
            s = sr_error_set(err, SR_E_IO, w->target, -1, -1, "injected write failure (test)");
        if (f->sf && sf_close(f->sf) != 0 && s == SR_OK)
            s = sr_error_set(err, SR_E_IO, w->target, -1, -1, "%s: close failed", f->name);
        f->sf = NULL;
    }
    for (size_t i = 0; i < w->run->nchannels; i++) {
        queue *q = &w->q[i];
        if (q->spill >= 0)
            close(q->spill);
        q->spill = -1;
        free(q->buf);
        q->buf = NULL;
    }
    w->closed = true;
    return s;
}

sr_status sr_run_stream_commit(sr_run_stream *w, sr_error *err)
{
    sr_status s = w->closed ? SR_OK : sr_run_stream_close_files(w, err);
    double *rates = malloc((w->run->nchannels + 1) * sizeof *rates);
    if (s == SR_OK && !rates)
        s = sr_error_set(err, SR_E_NOMEM, w->target, -1, -1, "out of memory");
    if (s == SR_OK) {
        size_t nrates = sr_runstore_rates(w->run, rates);
        cJSON *root = sr_runstore_to_json(w->run, rates, nrates);
        cJSON *files = cJSON_AddArrayToObject(root, "files");
        for (size_t r = 0; r < w->nfiles; r++) {
            cJSON *f = cJSON_CreateObject();
            cJSON_AddStringToObject(f, "name", w->files[r].name);
            cJSON_AddNumberToObject(f, "rate", w->files[r].rate);
            cJSON_AddNumberToObject(f, "channels", (double)w->files[r].ncol);
            cJSON_AddNumberToObject(f, "frames", (double)w->files[r].written);
            cJSON_AddItemToArray(files, f);
        }
        char path[4400];
        sr_path_join(path, sizeof path, sr_adir_path(w->dir), "run.json");
        s = sr_json_write_file(path, root, true, err);
        if (s != SR_OK && err)
            snprintf(err->file, sizeof err->file, "%.400s/run.json", w->target);
        cJSON_Delete(root);
    }
    free(rates);
    if (s == SR_OK) {
        s = sr_adir_commit(w->dir, err);
        w->dir = NULL;
    }
    sr_run_stream_abort(w);
    return s;
}

void sr_run_stream_abort(sr_run_stream *w)
{
    if (!w)
        return;
    for (size_t r = 0; r < w->nfiles; r++) {
        if (w->files[r].sf)
            sf_close(w->files[r].sf);
        free(w->files[r].cols);
    }
    for (size_t i = 0; w->q && i < w->nch; i++) {
        if (w->q[i].spill >= 0)
            close(w->q[i].spill);
        free(w->q[i].buf);
    }
    if (w->dir)
        sr_adir_abort(w->dir);
    void *owned[] = {w->files, w->q, w->file_of, w->frame_buf, w->col_buf, w};
    for (size_t i = 0; i < sizeof owned / sizeof owned[0]; i++)
        free(owned[i]);
}

/* ---- reading in windows ---- */

sr_status sr_run_stream_read(const char *dir, const sr_run *run, const bool *want,
                             sr_run_chunk_cb cb, void *user, sr_error *err)
{
    double *frames = NULL, *col = malloc(CHUNK_FRAMES * sizeof *col);
    sr_status s = col ? SR_OK : sr_error_set(err, SR_E_NOMEM, dir, -1, -1, "out of memory");
    for (size_t i = 0; i < run->nchannels && s == SR_OK; i++) {
        const sr_channel *first = &run->channels[i];
        bool seen = false, any = false;
        for (size_t j = 0; j < i; j++)
            seen |= !strcmp(run->channels[j].file, first->file);
        for (size_t j = i; j < run->nchannels && !seen; j++)
            any |= !strcmp(run->channels[j].file, first->file) && (!want || want[j]);
        if (seen || !any)
            continue;
        char path[4400];
        sr_path_join(path, sizeof path, dir, first->file);
        SF_INFO info = {0};
        SNDFILE *sf = sf_open(path, SFM_READ, &info);
        if (!sf) {
            s = sr_error_set(err, SR_E_FORMAT, path, -1, -1, "cannot open sample file: %s",
                             sf_strerror(NULL));
            break;
        }
        sf_command(sf, SFC_SET_NORM_DOUBLE, NULL, SF_FALSE);
        free(frames);
        frames = malloc((size_t)CHUNK_FRAMES * (size_t)info.channels * sizeof *frames);
        int64_t need = 0;
        for (size_t j = i; j < run->nchannels; j++)
            if (!strcmp(run->channels[j].file, first->file) && run->channels[j].n > need)
                need = run->channels[j].n;
        if (!frames)
            s = sr_error_set(err, SR_E_NOMEM, dir, -1, -1, "out of memory");
        for (int64_t f0 = 0; f0 < need && s == SR_OK; f0 += CHUNK_FRAMES) {
            int64_t nf = need - f0 < CHUNK_FRAMES ? need - f0 : CHUNK_FRAMES;
            if (sf_readf_double(sf, frames, nf) != nf) {
                s = sr_error_set(err, SR_E_TRUNCATED, path, -1, -1, "sample file ends early");
                break;
            }
            for (size_t j = i; j < run->nchannels && s == SR_OK; j++) {
                const sr_channel *c = &run->channels[j];
                if (strcmp(c->file, first->file) || (want && !want[j]) || f0 >= c->n ||
                    c->column >= info.channels)
                    continue;
                int64_t m = c->n - f0 < nf ? c->n - f0 : nf;
                for (int64_t k = 0; k < m; k++)
                    col[k] = frames[(size_t)k * (size_t)info.channels + (size_t)c->column];
                s = cb(user, j, col, (size_t)m, err);
            }
        }
        sf_close(sf);
    }
    free(frames);
    free(col);
    return s;
}
