/* Streaming run-store writer and windowed reader (runstore.h "Streaming").
 * Verified against the whole-run writer sr_run_write, written independently
 * of the queues and spill files: for the same data every file of the store
 * (run.json and each WAV) must be byte for byte equal, whatever order the
 * samples are appended in: round robin in random-sized pieces, one whole
 * channel after another (the spill path: a channel of 300,000 samples is
 * far beyond the in-memory queue), and last channel first. Channels of one
 * rate file have different lengths (NaN padding). Read back in windows, every
 * sample equals the original bit for bit. An aborted stream leaves nothing;
 * an expected size beyond 4e9 bytes gives an RF64 file that libsndfile
 * reads back exactly. Several seeds. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/fsutil.h"
#include "snowride/runstore.h"
#include "testlib.h"

static sr_run *make_run(sr_test_rng *rng, int64_t big)
{
    sr_run *run = sr_run_new("S1");
    snprintf(run->source, sizeof run->source, "raw/S1.sie");
    run->test_id = 2;
    struct { const char *name; double rate; int64_t n; } spec[] = {
        {"Azl", 2500, big}, {"Axl", 2500, big - 70001}, {"phi_pc", 2500, big / 3},
        {"Dcs", 100, 12345}, {"V_gps", 10, 17}, {"tau_b", 100, 12340},
    };
    for (size_t i = 0; i < sizeof spec / sizeof spec[0]; i++) {
        double *d = malloc((size_t)spec[i].n * sizeof *d);
        for (int64_t k = 0; k < spec[i].n; k++)
            d[k] = sr_test_normal(rng) * pow(10.0, (double)(k % 9) - 4.0);
        if (spec[i].n > 10)
            d[3] = NAN; /* a gap value travels too */
        sr_channel *c;
        sr_run_adopt_channel(run, spec[i].name, "acceleration", "m/s^2", spec[i].rate,
                             0.001 * (double)i, d, spec[i].n, &c, NULL);
        snprintf(c->source, sizeof c->source, "ch%zu", i);
    }
    sr_run_add_event(run, "flag", 3.5);
    run->extra = cJSON_CreateObject();
    cJSON_AddStringToObject(run->extra, "note", "stream");
    return run;
}

/* The layout the streaming writer takes: the run without data. */
static sr_run *layout_of(const sr_run *run)
{
    sr_run *l = sr_run_new(run->id);
    snprintf(l->source, sizeof l->source, "%s", run->source);
    l->test_id = run->test_id;
    for (size_t i = 0; i < run->nchannels; i++) {
        const sr_channel *c = &run->channels[i];
        sr_channel *nc;
        sr_run_add_channel(l, c->name, c->quantity, c->unit, c->rate, c->t0, NULL, 0, &nc, NULL);
        snprintf(nc->source, sizeof nc->source, "%s", c->source);
    }
    for (size_t i = 0; i < run->nevents; i++)
        sr_run_add_event(l, run->events[i].name, run->events[i].t);
    l->extra = cJSON_Duplicate(run->extra, 1);
    return l;
}

static unsigned char *slurp(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *b = malloc((size_t)n + 1);
    *size = fread(b, 1, (size_t)n, f);
    fclose(f);
    return b;
}

static void same_file(const char *a, const char *b, const char *name, const char *how)
{
    char pa[4400], pb[4400];
    sr_path_join(pa, sizeof pa, a, name);
    sr_path_join(pb, sizeof pb, b, name);
    size_t na = 0, nb = 0;
    unsigned char *da = slurp(pa, &na), *db = slurp(pb, &nb);
    SR_CHECK(da && db && na == nb && !memcmp(da, db, na),
             "%s: %s byte-identical to the whole-run writer's (%zu vs %zu bytes)", how, name, na, nb);
    free(da);
    free(db);
}

enum { ROUND_ROBIN, WHOLE_CHANNELS, LAST_FIRST };

static void stream_write(const sr_run *run, const char *dir, int order, sr_test_rng *rng,
                         const int64_t *expected)
{
    sr_run *l = layout_of(run);
    sr_run_stream *w;
    sr_error err;
    SR_CHECK(sr_run_stream_begin(l, expected, dir, true, &w, &err) == SR_OK, "begin: %s", err.what);
    size_t nch = run->nchannels;
    int64_t *pos = calloc(nch, sizeof *pos);
    sr_status s = SR_OK;
    if (order == ROUND_ROBIN) {
        bool more = true;
        while (more && s == SR_OK) {
            more = false;
            for (size_t c = 0; c < nch && s == SR_OK; c++) {
                int64_t k = 1 + (int64_t)(sr_test_uniform(rng) * 40000.0);
                int64_t left = run->channels[c].n - pos[c];
                k = k < left ? k : left;
                if (k > 0)
                    s = sr_run_stream_append(w, c, run->channels[c].data + pos[c], (size_t)k, &err);
                pos[c] += k;
                more |= pos[c] < run->channels[c].n;
            }
        }
    } else {
        for (size_t k = 0; k < nch && s == SR_OK; k++) {
            size_t c = order == LAST_FIRST ? nch - 1 - k : k;
            s = sr_run_stream_append(w, c, run->channels[c].data, (size_t)run->channels[c].n, &err);
        }
    }
    SR_CHECK(s == SR_OK, "append: %s", err.what);
    SR_CHECK(sr_run_stream_close_files(w, &err) == SR_OK, "close files: %s", err.what);
    for (size_t c = 0; c < nch; c++)
        SR_CHECK(l->channels[c].n == run->channels[c].n, "channel %zu: %lld samples counted",
                 c, (long long)l->channels[c].n);
    SR_CHECK(sr_run_stream_commit(w, &err) == SR_OK, "commit: %s", err.what);
    free(pos);
    sr_run_free(l);
}

typedef struct back { const sr_run *run, *read; int64_t *pos; int bad; } back;

static sr_status check_chunk(void *user, size_t ch, const double *v, size_t n, sr_error *err)
{
    (void)err;
    back *b = user;
    /* run.json groups the channels by file: match them by name */
    const sr_channel *c = sr_run_find(b->run, b->read->channels[ch].name);
    if (b->pos[ch] + (int64_t)n > c->n || memcmp(v, c->data + b->pos[ch], n * sizeof *v))
        b->bad++;
    b->pos[ch] += (int64_t)n;
    return SR_OK;
}

static void read_back(const sr_run *run, const char *dir)
{
    sr_run *r;
    sr_error err;
    SR_CHECK(sr_run_read(dir, false, &r, &err) == SR_OK, "read: %s", err.what);
    if (!r)
        return;
    back b = {run, r, calloc(run->nchannels, sizeof(int64_t)), 0};
    SR_CHECK(sr_run_stream_read(dir, r, NULL, check_chunk, &b, &err) == SR_OK, "windowed read: %s",
             err.what);
    SR_CHECK(b.bad == 0, "windowed read equals the data bit for bit (%d bad chunks)", b.bad);
    for (size_t c = 0; c < r->nchannels; c++)
        SR_CHECK(b.pos[c] == sr_run_find(run, r->channels[c].name)->n, "%s: %lld samples read back",
                 r->channels[c].name, (long long)b.pos[c]);
    free(b.pos);
    sr_run_free(r);
}

int main(void)
{
    sr_test_begin("core_runstore_stream");
    char whole[4096], dir[4096];
    snprintf(whole, sizeof whole, "%s/whole", sr_test_tmpdir());
    snprintf(dir, sizeof dir, "%s/stream", sr_test_tmpdir());
    const char *how[] = {"round robin", "whole channels (spill)", "last first"};
    for (unsigned seed = 1; seed <= 3; seed++) {
        sr_test_rng rng;
        sr_test_rng_seed(&rng, seed);
        sr_run *run = make_run(&rng, 300000 + 1111 * seed);
        sr_error err;
        SR_CHECK(sr_run_write(run, whole, true, &err) == SR_OK, "whole write: %s", err.what);
        for (int order = 0; order < 3; order++) {
            stream_write(run, dir, order, &rng, NULL);
            same_file(whole, dir, "run.json", how[order]);
            same_file(whole, dir, "2500Hz.wav", how[order]);
            same_file(whole, dir, "100Hz.wav", how[order]);
            same_file(whole, dir, "10Hz.wav", how[order]);
        }
        read_back(run, dir);
        if (seed == 1) {
            /* declared beyond 4e9 bytes: RF64, read back exactly */
            int64_t expected[6] = {200000000, 0, 0, 0, 0, 0};
            stream_write(run, dir, ROUND_ROBIN, &rng, expected);
            char p[4400];
            sr_path_join(p, sizeof p, dir, "2500Hz.wav");
            size_t n = 0;
            unsigned char *h = slurp(p, &n);
            SR_CHECK(h && n > 4 && !memcmp(h, "RF64", 4), "declared > 4e9 bytes: an RF64 file");
            free(h);
            read_back(run, dir);
            /* abort: nothing left, not even the staging folder */
            char gone[4096];
            snprintf(gone, sizeof gone, "%s/aborted", sr_test_tmpdir());
            sr_run *l = layout_of(run);
            sr_run_stream *w;
            SR_CHECK(sr_run_stream_begin(l, NULL, gone, false, &w, &err) == SR_OK, "begin");
            sr_run_stream_append(w, 0, run->channels[0].data, 200000, &err);
            sr_run_stream_append(w, 4, run->channels[4].data, 17, &err);
            sr_run_stream_abort(w);
            SR_CHECK(!sr_path_exists(gone), "an aborted stream leaves no folder");
            char cmd[4400], *out = NULL;
            snprintf(cmd, sizeof cmd, "ls -a %s | grep -c aborted", sr_test_tmpdir());
            sr_test_run(cmd, &out);
            SR_CHECK(out && atoi(out) == 0, "and no staging folder (%s)", out ? out : "");
            free(out);
            sr_run_free(l);
        }
        sr_run_free(run);
    }
    return sr_test_end();
}
