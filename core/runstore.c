/* runstore.c — the run store: in-memory model, atomic writer and checked
 * reader of run.json plus one libsndfile file per sample rate
 * (ARCHITECTURE.md "Formats"; field-by-field in docs/formats.md). */
#include "snowride/runstore.h"
#include "snowride/grow.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sndfile.h>
#include "lazy_sndfile.h" /* libsndfile loaded on first use */
#include "runstore_internal.h"

#include "snowride/fsutil.h"
#include "snowride/json.h"

#define RUN_FORMAT "snowride-run"
#define RUN_VERSION 1
/* Frames per read/write chunk: bounds the interleave buffer. */
#define CHUNK_FRAMES 8192
/* libsndfile's own limit on channels per file. */
#define RUN_MAX_COLUMNS 1024

static void copy_str(char *dst, size_t size, const char *src)
{
    snprintf(dst, size, "%s", src ? src : "");
}

sr_run *sr_run_new(const char *id)
{
    sr_run *r = calloc(1, sizeof *r);
    if (!r)
        return NULL;
    copy_str(r->id, sizeof r->id, id);
    r->test_id = -1;
    return r;
}

static void channel_clear(sr_channel *c)
{
    free(c->data);
    cJSON_Delete(c->qa);
    c->data = NULL;
    c->qa = NULL;
}

void sr_run_free(sr_run *run)
{
    if (!run)
        return;
    for (size_t i = 0; i < run->nchannels; i++)
        channel_clear(&run->channels[i]);
    free(run->channels);
    free(run->events);
    cJSON_Delete(run->extra);
    free(run);
}

sr_channel *sr_run_find(const sr_run *run, const char *name)
{
    for (size_t i = 0; i < run->nchannels; i++)
        if (!strcmp(run->channels[i].name, name))
            return &run->channels[i];
    return NULL;
}

static sr_status new_channel(sr_run *run, const char *name, const char *quantity, const char *unit,
                             double rate, double t0, int64_t n, sr_channel **out, sr_error *err)
{
    if (!name || !name[0] || strlen(name) >= sizeof run->channels[0].name)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "channel name empty or longer than 63 bytes");
    if (sr_run_find(run, name))
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "duplicate channel name '%s'", name);
    if (!(rate > 0) || !isfinite(rate))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "channel '%s': sample rate %g must be > 0", name, rate);
    if (n < 0)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "channel '%s': negative sample count", name);
    if (!isfinite(t0))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "channel '%s': start time not finite", name);
    if (run->nchannels == run->cap_channels) {
        size_t cap = run->cap_channels ? 2 * run->cap_channels : 16;
        sr_channel *nc = realloc(run->channels, cap * sizeof *nc);
        if (!nc)
            return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
        run->channels = nc;
        run->cap_channels = cap;
    }
    sr_channel *c = &run->channels[run->nchannels];
    memset(c, 0, sizeof *c);
    copy_str(c->name, sizeof c->name, name);
    copy_str(c->quantity, sizeof c->quantity, quantity);
    copy_str(c->unit, sizeof c->unit, unit);
    c->rate = rate;
    c->t0 = t0;
    c->n = n;
    c->column = -1;
    if (out)
        *out = c;
    return SR_OK;
}

sr_status sr_run_add_channel(sr_run *run, const char *name, const char *quantity, const char *unit,
                             double rate, double t0, const double *data, int64_t n, sr_channel **out,
                             sr_error *err)
{
    sr_channel *c = NULL;
    sr_status s = new_channel(run, name, quantity, unit, rate, t0, n, &c, err);
    if (s != SR_OK)
        return s;
    c->data = malloc((size_t)(n > 0 ? n : 1) * sizeof(double));
    if (!c->data)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory for channel '%s'", name);
    if (n > 0 && data)
        memcpy(c->data, data, (size_t)n * sizeof(double));
    else if (n > 0)
        memset(c->data, 0, (size_t)n * sizeof(double));
    run->nchannels++;
    if (out)
        *out = c;
    return SR_OK;
}

sr_status sr_run_adopt_channel(sr_run *run, const char *name, const char *quantity, const char *unit,
                               double rate, double t0, double *data, int64_t n, sr_channel **out,
                               sr_error *err)
{
    sr_channel *c = NULL;
    sr_status s = new_channel(run, name, quantity, unit, rate, t0, n, &c, err);
    if (s != SR_OK)
        return s;
    c->data = data;
    run->nchannels++;
    if (out)
        *out = c;
    return SR_OK;
}

sr_status sr_run_remove_channel(sr_run *run, const char *name)
{
    sr_channel *c = sr_run_find(run, name);
    if (!c)
        return SR_E_NOTFOUND;
    size_t i = (size_t)(c - run->channels);
    channel_clear(c);
    memmove(&run->channels[i], &run->channels[i + 1], (run->nchannels - i - 1) * sizeof *c);
    run->nchannels--;
    return SR_OK;
}

sr_status sr_run_add_event(sr_run *run, const char *name, double t)
{
    if (!sr_grow(&run->events, &run->cap_events, run->nevents, sizeof *run->events, 8))
        return SR_E_NOMEM;
    copy_str(run->events[run->nevents].name, sizeof run->events[0].name, name);
    run->events[run->nevents].t = t;
    run->nevents++;
    return SR_OK;
}

void sr_run_rate_file(double rate, char *buf, size_t size)
{
    snprintf(buf, size, "%.10gHz.wav", rate);
}

/* The integer rate a WAV header can hold for a (possibly fractional) rate. */
int sr_runstore_wav_rate(double rate)
{
    long r = lround(rate);
    return r < 1 ? 1 : (int)r;
}

/* Distinct rates, highest first (deterministic file order). */
size_t sr_runstore_rates(const sr_run *run, double *rates)
{
    size_t k = 0;
    for (size_t i = 0; i < run->nchannels; i++) {
        size_t j = 0;
        while (j < k && rates[j] != run->channels[i].rate)
            j++;
        if (j == k)
            rates[k++] = run->channels[i].rate;
    }
    for (size_t a = 1; a < k; a++)
        for (size_t b = a; b > 0 && rates[b] > rates[b - 1]; b--) {
            double t = rates[b];
            rates[b] = rates[b - 1];
            rates[b - 1] = t;
        }
    return k;
}

static sr_status write_rate_file(const sr_run *run, double rate, const char *dir, cJSON *files,
                                 sr_error *err)
{
    char name[64], path[4400];
    sr_run_rate_file(rate, name, sizeof name);
    sr_path_join(path, sizeof path, dir, name);
    size_t ncol = 0;
    int64_t frames = 0;
    for (size_t i = 0; i < run->nchannels; i++)
        if (run->channels[i].rate == rate) {
            ncol++;
            if (run->channels[i].n > frames)
                frames = run->channels[i].n;
        }
    const sr_channel **cols = malloc(ncol * sizeof *cols);
    double *buf = malloc((size_t)CHUNK_FRAMES * ncol * sizeof(double));
    if (!cols || !buf) {
        free(cols);
        free(buf);
        return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "out of memory");
    }
    size_t k = 0;
    for (size_t i = 0; i < run->nchannels; i++)
        if (run->channels[i].rate == rate)
            cols[k++] = &run->channels[i];

    SF_INFO info = {0};
    info.samplerate = sr_runstore_wav_rate(rate);
    info.channels = (int)ncol;
    /* Plain WAV while the data fits its 32-bit sizes, RF64 beyond. Not RF64
     * with SFC_RF64_AUTO_DOWNGRADE: libsndfile 1.2.0 (Debian 12) then keeps
     * the PEAK chunk whatever SFC_SET_ADD_PEAK_CHUNK says, and its time stamp
     * made two writes of the same run differ (found by tests/cluster). */
    const double data_bytes = (double)frames * (double)ncol * (double)sizeof(double);
    const bool rf64 = data_bytes > SR_RUNSTORE_WAV_MAX_BYTES;
    info.format = (rf64 ? SF_FORMAT_RF64 : SF_FORMAT_WAV) | SF_FORMAT_DOUBLE;
    SNDFILE *sf = sf_open(path, SFM_WRITE, &info);
    sr_status s = SR_OK;
    if (!sf) {
        s = sr_error_set(err, SR_E_IO, path, -1, -1, "cannot create sample file: %s", sf_strerror(NULL));
        goto done;
    }
    /* No PEAK chunk (it holds a time stamp, which would break byte-identical
     * outputs; honoured for WAV, see above); values unscaled. */
    sf_command(sf, SFC_SET_ADD_PEAK_CHUNK, NULL, SF_FALSE);
    sf_command(sf, SFC_SET_NORM_DOUBLE, NULL, SF_FALSE);
    for (int64_t f0 = 0; f0 < frames && s == SR_OK; f0 += CHUNK_FRAMES) {
        int64_t nf = frames - f0 < CHUNK_FRAMES ? frames - f0 : CHUNK_FRAMES;
        for (int64_t f = 0; f < nf; f++)
            for (size_t c = 0; c < ncol; c++) {
                int64_t idx = f0 + f;
                buf[(size_t)f * ncol + c] = idx < cols[c]->n && cols[c]->data ? cols[c]->data[idx] : NAN;
            }
        if (sf_writef_double(sf, buf, nf) != nf)
            s = sr_error_set(err, SR_E_IO, path, -1, -1, "write failed: %s", sf_strerror(sf));
    }
    if (s == SR_OK && sr_fs_injected_failure())
        s = sr_error_set(err, SR_E_IO, path, -1, -1, "injected write failure (test)");
    if (sf_close(sf) != 0 && s == SR_OK)
        s = sr_error_set(err, SR_E_IO, path, -1, -1, "close failed");
    if (s == SR_OK) {
        cJSON *f = cJSON_CreateObject();
        cJSON_AddStringToObject(f, "name", name);
        cJSON_AddNumberToObject(f, "rate", rate);
        cJSON_AddNumberToObject(f, "channels", (double)ncol);
        cJSON_AddNumberToObject(f, "frames", (double)frames);
        cJSON_AddItemToArray(files, f);
    }
done:
    free(cols);
    free(buf);
    return s;
}

cJSON *sr_runstore_to_json(const sr_run *run, const double *rates, size_t nrates)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "format", RUN_FORMAT);
    cJSON_AddNumberToObject(root, "version", RUN_VERSION);
    cJSON_AddStringToObject(root, "id", run->id);
    cJSON_AddStringToObject(root, "source", run->source);
    cJSON_AddStringToObject(root, "start_time", run->start_time);
    cJSON_AddNumberToObject(root, "test_id", (double)run->test_id);
    cJSON *chs = cJSON_AddArrayToObject(root, "channels");
    for (size_t r = 0; r < nrates; r++) {
        int col = 0;
        char fname[64];
        sr_run_rate_file(rates[r], fname, sizeof fname);
        for (size_t i = 0; i < run->nchannels; i++) {
            const sr_channel *c = &run->channels[i];
            if (c->rate != rates[r])
                continue;
            cJSON *o = cJSON_CreateObject();
            cJSON_AddStringToObject(o, "name", c->name);
            cJSON_AddStringToObject(o, "quantity", c->quantity);
            cJSON_AddStringToObject(o, "unit", c->unit);
            cJSON_AddNumberToObject(o, "rate", c->rate);
            cJSON_AddNumberToObject(o, "t0", c->t0);
            cJSON_AddNumberToObject(o, "samples", (double)c->n);
            cJSON_AddStringToObject(o, "file", fname);
            cJSON_AddNumberToObject(o, "column", col++);
            cJSON_AddStringToObject(o, "sensor", c->sensor);
            cJSON_AddStringToObject(o, "calibration", c->calibration);
            cJSON_AddStringToObject(o, "source", c->source);
            if (c->qa)
                cJSON_AddItemToObject(o, "qa", cJSON_Duplicate(c->qa, 1));
            cJSON_AddItemToArray(chs, o);
        }
    }
    cJSON *evs = cJSON_AddArrayToObject(root, "events");
    for (size_t i = 0; i < run->nevents; i++) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "name", run->events[i].name);
        cJSON_AddNumberToObject(o, "t", run->events[i].t);
        cJSON_AddItemToArray(evs, o);
    }
    if (run->extra)
        cJSON_AddItemToObject(root, "extra", cJSON_Duplicate(run->extra, 1));
    return root;
}

sr_status sr_run_write(const sr_run *run, const char *dir, bool force, sr_error *err)
{
    for (size_t i = 0; i < run->nchannels; i++)
        if (run->channels[i].n > 0 && !run->channels[i].data)
            return sr_error_set(err, SR_E_INVALID, dir, -1, -1, "channel '%s' has no data to write",
                                run->channels[i].name);
    sr_adir *d;
    sr_status s = sr_adir_begin(dir, force, &d, err);
    if (s != SR_OK)
        return s;
    double *rates = malloc((run->nchannels + 1) * sizeof *rates);
    if (!rates) {
        sr_adir_abort(d);
        return sr_error_set(err, SR_E_NOMEM, dir, -1, -1, "out of memory");
    }
    size_t nrates = sr_runstore_rates(run, rates);
    cJSON *root = sr_runstore_to_json(run, rates, nrates);
    cJSON *files = cJSON_AddArrayToObject(root, "files");
    for (size_t r = 0; r < nrates && s == SR_OK; r++)
        s = write_rate_file(run, rates[r], sr_adir_path(d), files, err);
    if (s == SR_OK) {
        char path[4400];
        sr_path_join(path, sizeof path, sr_adir_path(d), "run.json");
        s = sr_json_write_file(path, root, true, err);
        if (s != SR_OK && err)
            snprintf(err->file, sizeof err->file, "%s/run.json", dir);
    }
    cJSON_Delete(root);
    free(rates);
    if (s != SR_OK) {
        sr_adir_abort(d);
        return s;
    }
    return sr_adir_commit(d, err);
}

/* ---- reading ---- */

static sr_status json_channel(const cJSON *o, size_t idx, const char *path, sr_run *run, sr_error *err)
{
    const cJSON *name = cJSON_GetObjectItemCaseSensitive(o, "name");
    const cJSON *rate = cJSON_GetObjectItemCaseSensitive(o, "rate");
    const cJSON *samples = cJSON_GetObjectItemCaseSensitive(o, "samples");
    const cJSON *file = cJSON_GetObjectItemCaseSensitive(o, "file");
    const cJSON *column = cJSON_GetObjectItemCaseSensitive(o, "column");
    if (!cJSON_IsString(name) || !cJSON_IsNumber(rate) || !cJSON_IsNumber(samples) ||
        !cJSON_IsString(file) || !cJSON_IsNumber(column))
        return sr_error_set(err, SR_E_FORMAT, path, -1, -1,
                            "channels[%zu]: needs string 'name', 'file' and numbers 'rate', 'samples', 'column'", idx);
    /* Whole numbers in range before any conversion (a huge column would
     * overflow int: found by fuzz_run_json). */
    double ns = samples->valuedouble, col = column->valuedouble;
    if (!(ns >= 0 && ns <= 9007199254740992.0 && ns == floor(ns)) ||
        !(col >= 0 && col < RUN_MAX_COLUMNS && col == floor(col)))
        return sr_error_set(err, SR_E_FORMAT, path, -1, -1,
                            "channels[%zu] '%s': 'samples' and 'column' must be whole numbers >= 0 (column < %d)",
                            idx, name->valuestring, RUN_MAX_COLUMNS);
    sr_channel *c = NULL;
    sr_status s = new_channel(run, name->valuestring, sr_json_string_or(o, "quantity", ""),
                              sr_json_string_or(o, "unit", ""), rate->valuedouble,
                              sr_json_number_or(o, "t0", 0.0), (int64_t)samples->valuedouble, &c, err);
    if (s != SR_OK) {
        char what[sizeof err->what];
        snprintf(what, sizeof what, "%s", err ? err->what : "invalid channel");
        return sr_error_set(err, SR_E_FORMAT, path, -1, -1, "channels[%zu]: %s", idx, what);
    }
    copy_str(c->sensor, sizeof c->sensor, sr_json_string_or(o, "sensor", ""));
    copy_str(c->calibration, sizeof c->calibration, sr_json_string_or(o, "calibration", ""));
    copy_str(c->source, sizeof c->source, sr_json_string_or(o, "source", ""));
    copy_str(c->file, sizeof c->file, file->valuestring);
    if (strchr(c->file, '/') || !strcmp(c->file, "..") || !c->file[0])
        return sr_error_set(err, SR_E_FORMAT, path, -1, -1, "channels[%zu]: file '%s' must be a plain name",
                            idx, c->file);
    c->column = (int)column->valuedouble;
    const cJSON *qa = cJSON_GetObjectItemCaseSensitive(o, "qa");
    if (qa)
        c->qa = cJSON_Duplicate(qa, 1);
    run->nchannels++;
    return SR_OK;
}

static sr_status run_from_json(const cJSON *root, const char *path, sr_run **out, sr_error *err)
{
    if (!cJSON_IsObject(root))
        return sr_error_set(err, SR_E_FORMAT, path, 0, 1, "run.json must be a JSON object");
    const char *fmt = sr_json_string_or(root, "format", "");
    if (strcmp(fmt, RUN_FORMAT) != 0)
        return sr_error_set(err, SR_E_FORMAT, path, -1, -1, "'format' must be \"%s\"", RUN_FORMAT);
    double version = sr_json_number_or(root, "version", -1);
    if (version != RUN_VERSION)
        return sr_error_set(err, SR_E_UNSUPPORTED, path, -1, -1, "run store version %g (this build reads %d)",
                            version, RUN_VERSION);
    const cJSON *chs = cJSON_GetObjectItemCaseSensitive(root, "channels");
    if (!cJSON_IsArray(chs))
        return sr_error_set(err, SR_E_FORMAT, path, -1, -1, "missing array 'channels'");
    sr_run *run = sr_run_new(sr_json_string_or(root, "id", ""));
    if (!run)
        return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "out of memory");
    copy_str(run->source, sizeof run->source, sr_json_string_or(root, "source", ""));
    copy_str(run->start_time, sizeof run->start_time, sr_json_string_or(root, "start_time", ""));
    run->test_id = (int64_t)sr_json_number_or(root, "test_id", -1);
    sr_status s = SR_OK;
    size_t idx = 0;
    const cJSON *o;
    cJSON_ArrayForEach(o, chs)
    {
        s = json_channel(o, idx++, path, run, err);
        if (s != SR_OK)
            break;
    }
    const cJSON *evs = cJSON_GetObjectItemCaseSensitive(root, "events");
    if (s == SR_OK && evs) {
        cJSON_ArrayForEach(o, evs)
        {
            const cJSON *t = cJSON_GetObjectItemCaseSensitive(o, "t");
            if (!cJSON_IsNumber(t)) {
                s = sr_error_set(err, SR_E_FORMAT, path, -1, -1, "event without a number 't'");
                break;
            }
            sr_run_add_event(run, sr_json_string_or(o, "name", ""), t->valuedouble);
        }
    }
    const cJSON *extra = cJSON_GetObjectItemCaseSensitive(root, "extra");
    if (s == SR_OK && extra)
        run->extra = cJSON_Duplicate(extra, 1);
    if (s != SR_OK) {
        sr_run_free(run);
        return s;
    }
    *out = run;
    return SR_OK;
}

sr_status sr_run_parse_json(const char *name, const char *text, size_t size, sr_run **out, sr_error *err)
{
    *out = NULL;
    cJSON *root;
    sr_status s = sr_json_parse(name, text, size, &root, err);
    if (s != SR_OK)
        return s;
    s = run_from_json(root, name, out, err);
    cJSON_Delete(root);
    return s;
}

/* Open a sample file and check it against what run.json declares. */
static sr_status open_rate_file(const char *dir, const sr_run *run, const char *fname, SNDFILE **sf,
                                SF_INFO *info, sr_error *err)
{
    char path[4400];
    sr_path_join(path, sizeof path, dir, fname);
    memset(info, 0, sizeof *info);
    *sf = sf_open(path, SFM_READ, info);
    if (!*sf)
        return sr_error_set(err, SR_E_FORMAT, path, -1, -1, "cannot open sample file: %s", sf_strerror(NULL));
    sf_command(*sf, SFC_SET_NORM_DOUBLE, NULL, SF_FALSE);
    int ncol = 0;
    double rate = 0;
    int64_t need = 0;
    for (size_t i = 0; i < run->nchannels; i++) {
        const sr_channel *c = &run->channels[i];
        if (strcmp(c->file, fname) != 0)
            continue;
        if (ncol == 0)
            rate = c->rate;
        else if (c->rate != rate) {
            sf_close(*sf);
            return sr_error_set(err, SR_E_FORMAT, path, -1, -1,
                                "run.json puts channels of rates %g and %g Hz in one sample file", rate, c->rate);
        }
        ncol = c->column + 1 > ncol ? c->column + 1 : ncol;
        if (c->n > need)
            need = c->n;
    }
    sr_status s = SR_OK;
    if (info->channels != ncol)
        s = sr_error_set(err, SR_E_MISMATCH, path, -1, -1, "sample file has %d channels, run.json declares %d",
                         info->channels, ncol);
    else if (info->samplerate != sr_runstore_wav_rate(rate))
        s = sr_error_set(err, SR_E_MISMATCH, path, -1, -1, "sample file rate %d Hz, run.json declares %g Hz",
                         info->samplerate, rate);
    else if (info->frames < need)
        s = sr_error_set(err, SR_E_MISMATCH, path, -1, -1,
                         "sample file has %lld frames, run.json declares %lld samples", (long long)info->frames,
                         (long long)need);
    if (s != SR_OK) {
        sf_close(*sf);
        *sf = NULL;
    }
    return s;
}

sr_status sr_run_load_data(sr_run *run, const char *dir, sr_error *err)
{
    sr_status s = SR_OK;
    for (size_t i = 0; i < run->nchannels && s == SR_OK; i++) {
        sr_channel *first = &run->channels[i];
        if (first->data)
            continue;
        /* Read every channel of this file in one pass. */
        SNDFILE *sf;
        SF_INFO info;
        s = open_rate_file(dir, run, first->file, &sf, &info, err);
        if (s != SR_OK)
            break;
        int64_t frames = 0;
        for (size_t j = i; j < run->nchannels; j++) {
            sr_channel *c = &run->channels[j];
            if (strcmp(c->file, first->file) != 0)
                continue;
            if (c->n > frames)
                frames = c->n;
            c->data = malloc((size_t)(c->n > 0 ? c->n : 1) * sizeof(double));
            if (!c->data)
                s = sr_error_set(err, SR_E_NOMEM, dir, -1, -1, "out of memory for channel '%s'", c->name);
        }
        double *buf = malloc((size_t)CHUNK_FRAMES * (size_t)info.channels * sizeof(double));
        if (!buf && s == SR_OK)
            s = sr_error_set(err, SR_E_NOMEM, dir, -1, -1, "out of memory");
        for (int64_t f0 = 0; f0 < frames && s == SR_OK; f0 += CHUNK_FRAMES) {
            int64_t nf = frames - f0 < CHUNK_FRAMES ? frames - f0 : CHUNK_FRAMES;
            if (sf_readf_double(sf, buf, nf) != nf) {
                s = sr_error_set(err, SR_E_TRUNCATED, first->file, -1, -1, "sample file ends early");
                break;
            }
            for (size_t j = i; j < run->nchannels; j++) {
                sr_channel *c = &run->channels[j];
                if (strcmp(c->file, first->file) != 0)
                    continue;
                for (int64_t f = 0; f < nf && f0 + f < c->n; f++)
                    c->data[f0 + f] = buf[(size_t)f * (size_t)info.channels + (size_t)c->column];
            }
        }
        free(buf);
        sf_close(sf);
    }
    return s;
}

sr_status sr_run_read(const char *dir, bool with_data, sr_run **out, sr_error *err)
{
    *out = NULL;
    char path[4400];
    if (!sr_path_is_dir(dir))
        return sr_error_set(err, SR_E_NOTFOUND, dir, -1, -1, "not a run store folder");
    sr_path_join(path, sizeof path, dir, "run.json");
    cJSON *root;
    sr_status s = sr_json_read_file(path, &root, err);
    if (s != SR_OK)
        return s;
    sr_run *run = NULL;
    s = run_from_json(root, path, &run, err);
    cJSON_Delete(root);
    if (s != SR_OK)
        return s;
    if (with_data)
        s = sr_run_load_data(run, dir, err);
    else {
        /* Still check every sample file's shape against run.json. */
        for (size_t i = 0; i < run->nchannels && s == SR_OK; i++) {
            bool seen = false;
            for (size_t j = 0; j < i; j++)
                if (!strcmp(run->channels[j].file, run->channels[i].file))
                    seen = true;
            if (seen)
                continue;
            SNDFILE *sf;
            SF_INFO info;
            s = open_rate_file(dir, run, run->channels[i].file, &sf, &info, err);
            if (s == SR_OK)
                sf_close(sf);
        }
    }
    if (s != SR_OK) {
        sr_run_free(run);
        return s;
    }
    *out = run;
    return SR_OK;
}

/* A sample buffer for a whole channel. From 4 MB up: 2 MB-aligned and
 * advised to transparent huge pages, so that filling 10^7 doubles costs
 * ~40 page faults instead of ~20,000 (about half of `snowride-spectral psd`'s
 * time on such a channel, issue 16). Freed with free(); where huge pages are
 * off, madvise is a no-op and this is an ordinary allocation. */
#define BIG_SAMPLES_BYTES ((size_t)4 << 20)
#define HUGE_PAGE_BYTES ((size_t)2 << 20)
static double *alloc_samples(size_t count)
{
    size_t bytes = (count ? count : 1) * sizeof(double);
    if (bytes < BIG_SAMPLES_BYTES)
        return malloc(bytes);
    size_t rounded = (bytes + HUGE_PAGE_BYTES - 1) / HUGE_PAGE_BYTES * HUGE_PAGE_BYTES;
    void *p = aligned_alloc(HUGE_PAGE_BYTES, rounded);
#ifdef MADV_HUGEPAGE
    if (p)
        (void)madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return p;
}

sr_status sr_run_read_range(const char *dir, const char *name, double t_from, double t_to, double **data,
                            int64_t *n, double *t_first, sr_error *err)
{
    *data = NULL;
    *n = 0;
    sr_run *run = NULL;
    sr_status s = sr_run_read(dir, false, &run, err);
    if (s != SR_OK)
        return s;
    sr_channel *c = sr_run_find(run, name);
    if (!c) {
        sr_run_free(run);
        return sr_error_set(err, SR_E_NOTFOUND, dir, -1, -1, "no channel '%s' in the run store", name);
    }
    /* First and last sample index inside [t_from, t_to]. */
    int64_t i0 = 0, i1 = c->n;
    if (isfinite(t_from))
        i0 = (int64_t)ceil((t_from - c->t0) * c->rate - 1e-9);
    if (isfinite(t_to))
        i1 = (int64_t)floor((t_to - c->t0) * c->rate + 1e-9) + 1;
    if (i0 < 0)
        i0 = 0;
    if (i1 > c->n)
        i1 = c->n;
    int64_t count = i1 > i0 ? i1 - i0 : 0;
    SNDFILE *sf;
    SF_INFO info;
    s = open_rate_file(dir, run, c->file, &sf, &info, err);
    double *out = NULL, *buf = NULL;
    if (s == SR_OK) {
        out = alloc_samples((size_t)(count > 0 ? count : 1));
        buf = malloc((size_t)CHUNK_FRAMES * (size_t)info.channels * sizeof(double));
        if (!out || !buf)
            s = sr_error_set(err, SR_E_NOMEM, dir, -1, -1, "out of memory");
        else if (count > 0 && sf_seek(sf, i0, SEEK_SET) < 0)
            s = sr_error_set(err, SR_E_IO, c->file, -1, -1, "cannot seek to sample %lld", (long long)i0);
        /* One column: read straight into the result, no interleave copy. */
        if (s == SR_OK && info.channels == 1 && count > 0 && sf_readf_double(sf, out, count) != count)
            s = sr_error_set(err, SR_E_TRUNCATED, c->file, -1, -1, "sample file ends early");
        for (int64_t f0 = 0; info.channels != 1 && f0 < count && s == SR_OK; f0 += CHUNK_FRAMES) {
            int64_t nf = count - f0 < CHUNK_FRAMES ? count - f0 : CHUNK_FRAMES;
            if (sf_readf_double(sf, buf, nf) != nf) {
                s = sr_error_set(err, SR_E_TRUNCATED, c->file, -1, -1, "sample file ends early");
                break;
            }
            for (int64_t f = 0; f < nf; f++)
                out[f0 + f] = buf[(size_t)f * (size_t)info.channels + (size_t)c->column];
        }
        sf_close(sf);
    }
    if (t_first)
        *t_first = c->t0 + (double)i0 / c->rate;
    free(buf);
    sr_run_free(run);
    if (s != SR_OK) {
        free(out);
        return s;
    }
    *data = out;
    *n = count;
    return SR_OK;
}
