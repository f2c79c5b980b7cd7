/* sie_torun.c — one SIE test (run) into a run store object.
 *
 * Every constant-rate somat:sequential channel of the test becomes a run
 * channel (dimension 1 values, file units; SI conversion is ingest.c's job).
 * Sample positions come from dimension 0 (somat schema 1.0: "time"), so
 * missing samples between blocks - a gap or index jump - are found
 * exactly, filled with NAN and listed (up to SIE_MAX_GAP_S; a block whose
 * index jumps further, backwards, or away from both neighbours is damage),
 * every other channel of the test is
 * listed as present and not converted, with its schema. */
#include "sie_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/json.h"
#include "ingest_str.h"

#define SIE_MAX_GAP_S 600.0      /* a gap between blocks may last up to 10 min of the
                                    channel's own rate (docs/ingest.md "Time index") */
#define SIE_MAX_FILL 100000000   /* and never add more than 1e8 samples */
#define SIE_MAX_INDEX 9007199254740992.0 /* 2^53: sample positions stay exact integers */
#define SIE_TIME_REL_TOL 1e-6    /* a sample off its grid by more than this (in
                                    sample periods) is reported as a jump */

/* One channel's samples, and the block last received, held back until the
 * next block's index is known: a block whose index disagrees with both
 * neighbours while they agree with each other is a damaged index, not a gap
 * (one flipped bit used to become a 67 M-sample NaN fill, issue 18). */
typedef struct acc {
    sr_sie_file *f;
    const char *path;
    const char *name;
    double rate;
    double t0;
    bool started;
    double *v;
    int64_t n, cap;
    cJSON *gaps;                 /* array */
    int64_t jumps;
    bool used;                   /* a time history of the test being read */
    double *hv, *hk;             /* held block: values, sample positions (t - t0) * rate */
    size_t hn, hcap;
    int64_t hoff;                /* its byte offset, -1 unknown */
    int64_t base;                /* sample index of v[0]: streaming keeps only a window */
    const sr_sie_sink *sink;     /* NULL: the whole channel stays in v */
    size_t out;                  /* the channel's index in the sink's run */
} acc;

/* Room for samples up to index need - 1 (v holds those from base on). */
static sr_status grow(acc *a, int64_t need, sr_error *err)
{
    need -= a->base;
    if (need <= a->cap)
        return SR_OK;
    int64_t cap = a->cap ? a->cap : need > 65536 ? need : 65536;
    while (cap < need)
        cap *= 2;
    double *v = realloc(a->v, (size_t)cap * sizeof *v);
    if (!v)
        return sr_error_set(err, SR_E_NOMEM, a->path, -1, -1, "channel %s: %lld samples",
                            a->name, (long long)need);
    a->v = v;
    a->cap = cap;
    return SR_OK;
}

/* Streaming: the samples placed since the last call go to the sink, and
 * the window starts over (memory: one block per channel). */
static sr_status acc_emit(acc *a, sr_error *err)
{
    if (!a->sink || a->n == a->base)
        return SR_OK;
    sr_status s = a->sink->put(a->sink->user, a->out, a->v, (size_t)(a->n - a->base), err);
    a->base = a->n;
    return s;
}

/* count NaN samples (a gap's fill), in pieces when streaming: a gap of up
 * to 1e8 samples never sits in memory at once. */
static sr_status acc_nan(acc *a, int64_t count, sr_error *err)
{
    while (count > 0) {
        int64_t k = a->sink && count > 65536 ? 65536 : count;
        sr_status s = grow(a, a->n + k, err);
        for (int64_t i = 0; i < k && s == SR_OK; i++)
            a->v[a->n++ - a->base] = NAN;
        if (s == SR_OK)
            s = acc_emit(a, err);
        if (s != SR_OK)
            return s;
        count -= k;
    }
    return SR_OK;
}

static void note_gap(acc *a, int64_t from, int64_t to, const char *kind)
{
    cJSON *g = cJSON_CreateObject();
    cJSON_AddStringToObject(g, "kind", kind);
    sr_json_add_number(g, "t_start", a->t0 + (double)from / a->rate);
    sr_json_add_number(g, "t_end", a->t0 + (double)to / a->rate);
    cJSON_AddNumberToObject(g, "samples", (double)(to - from));
    cJSON_AddItemToArray(a->gaps, g);
}

/* Time of value k of a chunk: explicit, or on the implicit grid of the
 * eDAQ layout (bit for bit dimension 0 of sr_sie_decode, see sie.h). */
static double chunk_time(const sr_sie_values *c, size_t k)
{
    return c->t ? c->t[k] : (c->index0 + (double)k) * c->time_scale + c->time_offset;
}

static int64_t max_gap(const acc *a)
{
    double g = SIE_MAX_GAP_S * a->rate;
    return g < SIE_MAX_FILL ? (int64_t)g : SIE_MAX_FILL;
}

/* A damaged time index: an error naming the block, or under --salvage a
 * problem on record and the block dropped (its place NaN-filled when the
 * neighbours fix it: `place` >= 0). */
static sr_status index_damage(acc *a, int64_t place, int64_t jump, const char *why,
                              sr_error *err)
{
    sr_error e;
    sr_error_clear(&e);
    sr_error_set(&e, SR_E_FORMAT, a->path, a->hoff, -1,
                 "channel %s: the time index of the block at sample %lld jumps by %lld "
                 "sample(s): %s", a->name, (long long)a->n, (long long)jump, why);
    if (!a->f->opt.salvage) {
        *err = e;
        return SR_E_FORMAT;
    }
    sie_file_problem(a->f, &e);
    a->f->damage.skipped++;
    size_t hn = a->hn;
    a->hn = 0;
    if (place >= 0) {
        note_gap(a, a->n, a->n + (int64_t)hn, "bad_index");
        return acc_nan(a, (int64_t)hn, err);
    }
    return SR_OK;
}

static sr_status place_held(acc *a, double knext, sr_error *err);

/* Place the held block; knext: position of the next block's first sample,
 * NAN at the end of the channel. Streaming: then hand it on. */
static sr_status flush_held(acc *a, double knext, sr_error *err)
{
    size_t n = a->hn;
    /* streaming, nothing pending, and the block continues the grid exactly
     * (place_held's fast case): handed on from the held block, no copy */
    if (a->sink && n > 0 && a->n == a->base && llround(a->hk[0]) == a->n &&
        fabs(a->hk[n - 1] - (double)(a->n + (int64_t)n - 1)) < 0.5) {
        a->hn = 0;
        sr_status s = a->sink->put(a->sink->user, a->out, a->hv, n, err);
        a->n += (int64_t)n;
        a->base = a->n;
        return s;
    }
    sr_status s = place_held(a, knext, err);
    return s == SR_OK ? acc_emit(a, err) : s;
}

static sr_status place_held(acc *a, double knext, sr_error *err)
{
    size_t n = a->hn;
    if (n == 0)
        return SR_OK;
    a->hn = 0;
    const double *kd = a->hk;
    int64_t k0 = (int64_t)llround(kd[0]);
    int64_t jump = k0 - a->n;
    if (jump != 0) {
        bool isolated = isfinite(knext) && llround(knext) == a->n + (int64_t)n;
        if (isolated) {
            a->hn = n;
            return index_damage(a, a->n, jump, "the blocks before and after it continue "
                                "without the jump (a damaged index)", err);
        }
        if (jump < 0 || jump > max_gap(a)) {
            char why[160];
            snprintf(why, sizeof why, jump < 0 ? "backwards" : "a gap beyond the bound of "
                     "%.0f s at the channel's rate (%g Hz)", SIE_MAX_GAP_S, a->rate);
            a->hn = n;
            return index_damage(a, -1, jump, why, err);
        }
    }
    sr_status st = grow(a, a->n + (int64_t)n, err);
    if (st != SR_OK)
        return st;
    /* fast case: the block continues the grid exactly */
    if (jump == 0 && fabs(kd[n - 1] - (double)(a->n + (int64_t)n - 1)) < 0.5) {
        memcpy(a->v + (a->n - a->base), a->hv, n * sizeof *a->hv);
        a->n += (int64_t)n;
        return SR_OK;
    }
    for (size_t i = 0; i < n; i++) {
        int64_t k = (int64_t)llround(kd[i]);
        if (k > a->n) {
            if (k - a->n > max_gap(a)) {
                a->hn = n;
                return index_damage(a, -1, k - a->n, "a gap inside the block beyond the "
                                    "bound", err);
            }
            note_gap(a, a->n, k, "gap");
            if ((st = acc_nan(a, k - a->n, err)) != SR_OK ||
                (st = grow(a, k + (int64_t)(n - i), err)) != SR_OK)
                return st;
        } else if (k < a->n) {
            note_gap(a, k, a->n, "index_backwards");
            a->jumps++;
        } else if (fabs(kd[i] - (double)k) > SIE_TIME_REL_TOL * (fabs(kd[i]) + 1) &&
                   a->jumps < 100) {
            a->jumps++;
        }
        a->v[a->n++ - a->base] = a->hv[i];
    }
    return SR_OK;
}

/* The sample positions (t - t0) * rate of a chunk's values into kd, each
 * as chunk_time gives its time, in loops the compiler vectorises; false
 * when one is not finite or beyond 2^53. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
static bool held_positions(const acc *a, const sr_sie_values *c, double *kd)
{
    double t0 = a->t0, rate = a->rate;
    size_t n = c->n;
    int64_t bad = 0;
    if (c->t) {
        const double *t = c->t;
        for (size_t i = 0; i < n; i++) {
            kd[i] = (t[i] - t0) * rate;
            bad |= !(fabs(kd[i]) < SIE_MAX_INDEX);
        }
    } else {
        /* (an int32 index where it fits: (double) of it vectorises, the
         * same value as (double) of the size_t) */
        double i0 = c->index0, sc = c->time_scale, of = c->time_offset;
        int32_t m = n < INT32_MAX ? (int32_t)n : 0;
        for (int32_t i = 0; i < m; i++) {
            kd[i] = ((i0 + (double)i) * sc + of - t0) * rate;
            bad |= !(fabs(kd[i]) < SIE_MAX_INDEX);
        }
        for (size_t i = (size_t)m; i < n; i++) {
            kd[i] = ((i0 + (double)i) * sc + of - t0) * rate;
            bad |= !(fabs(kd[i]) < SIE_MAX_INDEX);
        }
    }
    return !bad;
}

static sr_status acc_cb(void *user, const sr_sie_values *c, sr_error *err)
{
    acc *a = user;
    size_t n = c->n;
    if (n == 0)
        return SR_OK;
    if (!a->started) {
        a->t0 = chunk_time(c, 0);
        a->started = true;
    }
    double k_first = (chunk_time(c, 0) - a->t0) * a->rate;
    if (!(fabs(k_first) < SIE_MAX_INDEX))
        return sr_error_set(err, SR_E_FORMAT, a->path, c->block_off, -1,
                            "channel %s: sample time %g s is not a sample position at %g Hz",
                            a->name, chunk_time(c, 0), a->rate);
    sr_status st;
    if (c->block_start && (st = flush_held(a, k_first, err)) != SR_OK)
        return st;
    if (a->hn + n > a->hcap) {
        size_t cap = a->hcap ? a->hcap : 4096;
        while (cap < a->hn + n)
            cap *= 2;
        double *hv = realloc(a->hv, cap * sizeof *hv);
        if (hv)
            a->hv = hv;
        double *hk = hv ? realloc(a->hk, cap * sizeof *hk) : NULL;
        if (!hv || !hk)
            return sr_error_set(err, SR_E_NOMEM, a->path, -1, -1, "channel %s: block", a->name);
        a->hk = hk;
        a->hcap = cap;
    }
    if (a->hn == 0)
        a->hoff = c->block_off;
    if (!held_positions(a, c, a->hk + a->hn))
        return sr_error_set(err, SR_E_FORMAT, a->path, c->block_off, -1,
                            "channel %s: sample time is not finite or beyond 2^53 samples",
                            a->name);
    memcpy(a->hv + a->hn, c->v, n * sizeof *c->v);
    a->hn += n;
    return SR_OK;
}

/* A file cut exactly at a block boundary has no half block to show it
 * (issue 18: 69 of 745 cut points converted with exit 0). Where the format
 * tells, it is truncation: a channel decoded to fewer samples than its
 * declared core:output_samples, or, in a file whose groups are closed by
 * empty blocks (snowride's writer: end of test), a data group left open.
 * Otherwise a file with index blocks whose last blocks no index follows, or
 * one ending with a data block, is "possibly truncated" (run.json
 * extra.ingest.possibly_truncated and a QA warning on every channel, exit 0):
 * HBM's real files end with index blocks, the writer's with closing blocks. */
static sr_status boundary_cut(sr_sie_file *f, const acc *accs, int64_t test_id, cJSON *ing,
                              sr_error *err)
{
    bool closes = false, index_seen = false, tail_unindexed = false;
    /* the last block a data block: complete files (eDAQ, the writer) end
     * with an index, metadata or the empty blocks closing the test */
    bool last_is_data = f->nblocks > 0 && f->blocks[f->nblocks - 1].group >= 2 &&
                        sie_block_payload_size(&f->blocks[f->nblocks - 1]) > 0;
    for (size_t b = 0; b < f->nblocks; b++) {
        const sie_block *blk = &f->blocks[b];
        closes |= blk->group >= 2 && sie_block_payload_size(blk) == 0;
        if (blk->group == 1) {
            index_seen = true;
            tail_unindexed = false;
        } else if (index_seen && blk->group >= 2 && sie_block_payload_size(blk) > 0) {
            tail_unindexed = true;
        }
    }
    char why[600] = "";
    for (size_t i = 0; i < f->nch && !why[0]; i++) {
        const sr_sie_channel_info *ci = &f->info[i];
        if (!accs[i].used || ci->test_id != test_id)
            continue;
        int64_t got = accs[i].n;
        if (ci->samples_declared && ci->samples > got && !f->damage.truncated &&
            f->damage.skipped == 0) {
            snprintf(why, sizeof why, "channel %.64s: %lld samples of the %lld declared: the file "
                     "ends at a block boundary before its data", ci->name, (long long)got,
                     (long long)ci->samples);
        }
        bool open_group = closes && ci->blocks > 0;
        for (size_t b = 0; b < f->nblocks && open_group; b++)
            open_group = !((int64_t)f->blocks[b].group == ci->group &&
                           sie_block_payload_size(&f->blocks[b]) == 0);
        if (!why[0] && open_group)
            snprintf(why, sizeof why, "channel %.64s: its group %lld is not closed (the writer "
                     "ends every test with empty blocks): the file ends at a block boundary",
                     ci->name, (long long)ci->group);
    }
    if (why[0]) {
        sr_error e;
        sr_error_clear(&e);
        sr_error_set(&e, SR_E_TRUNCATED, f->src.path, (int64_t)f->src.size, -1,
                     "truncated: %s", why);
        if (!f->opt.salvage) {
            *err = e;
            return SR_E_TRUNCATED;
        }
        sie_file_problem(f, &e);
        f->damage.truncated = true;
        f->damage.truncated_at = (int64_t)f->src.size;
    } else if (tail_unindexed || (!closes && last_is_data)) {
        cJSON_AddStringToObject(ing, "possibly_truncated",
                                tail_unindexed ? "data blocks after the last index block: the file "
                                                 "may have been cut at a block boundary"
                                               : "the file ends with a data block (no index, "
                                                 "metadata or closing block after it): it may "
                                                 "have been cut at a block boundary");
    }
    return SR_OK;
}

/* sr_sie_decode_values_all's callback: channel i's chunk to its accumulator. */
static sr_status acc_all_cb(void *user, size_t i, const sr_sie_values *c, sr_error *err)
{
    acc *accs = user;
    return accs[i].used ? acc_cb(&accs[i], c, err) : SR_OK;
}

static void file_stem(const char *path, char *out, size_t n)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    copy_str(out, n, b);
    char *dot = strrchr(out, '.');
    if (dot && dot != out)
        *dot = 0;
}

/* The test to convert: the first one with a convertible channel when the
 * caller left it open (-1), else the one asked for, which must exist. */
static sr_status choose_test(const sr_sie_file *f, const char *path, int64_t *test_id,
                             sr_error *err)
{
    if (*test_id < 0) {
        for (size_t i = 0; i < f->nch && *test_id < 0; i++)
            if (f->info[i].convertible)
                *test_id = f->info[i].test_id;
        if (*test_id < 0) {
            /* name what there is, so the user sees why nothing converts */
            char what[800] = "";
            size_t used = 0;
            for (size_t i = 0; i < f->nch && used + 200 < sizeof what; i++)
                if (f->info[i].test_id >= 0)
                    used += (size_t)snprintf(what + used, sizeof what - used, "%s%s (%s: %.100s)",
                                             used ? ", " : "", f->info[i].name,
                                             f->info[i].schema, f->info[i].why_not);
            return sr_error_set(err, SR_E_NOTFOUND, path, -1, -1,
                                "no time-history channel to convert%s%s", used ? ": " : "",
                                what);
        }
    } else {
        bool found = false;
        for (size_t i = 0; i < f->ntests; i++)
            found |= f->tests[i].id == *test_id;
        if (!found)
            return sr_error_set(err, SR_E_NOTFOUND, path, -1, -1, "no test %lld in the file",
                                (long long)*test_id);
    }
    return SR_OK;
}

/* Lists the test's channels that are not converted (in nc) and opens an
 * accumulator for each time history, refusing two with one name. */
static sr_status open_accumulators(sr_sie_file *f, const char *path, int64_t test_id, acc *accs,
                                   cJSON *nc, const sr_sie_sink *sink, sr_error *err)
{
    sr_status s = SR_OK;
    for (size_t i = 0; i < f->nch && s == SR_OK; i++) {
        const sr_sie_channel_info *ci = &f->info[i];
        if (ci->test_id != test_id)
            continue;
        if (!ci->convertible) {
            cJSON *o = cJSON_CreateObject();
            cJSON_AddStringToObject(o, "name", ci->name);
            cJSON_AddNumberToObject(o, "id", (double)ci->id);
            cJSON_AddStringToObject(o, "schema", ci->schema);
            cJSON_AddStringToObject(o, "why", ci->why_not);
            cJSON_AddItemToArray(nc, o);
            continue;
        }
        for (size_t j = 0; j < i && s == SR_OK; j++)
            if (accs[j].used && strcmp(f->info[j].name, ci->name) == 0)
                s = sr_error_set(err, SR_E_FORMAT, path, (int64_t)f->eff[i].def.file_off, -1,
                                 "two channels named \"%s\" in test %lld", ci->name,
                                 (long long)test_id);
        accs[i] = (acc){.f = f, .path = path, .name = ci->name, .rate = ci->rate, .used = true,
                        .gaps = cJSON_CreateArray(), .hoff = -1};
        /* the eDAQ layout tells the count from the block sizes: one
         * allocation of the right size, no doubling copies */
        if (ci->samples > 0 && ci->samples <= SIE_MAX_FILL * 100LL && !sink)
            s = grow(&accs[i], ci->samples, err);
        accs[i].sink = sink;
    }
    return s;
}

/* A run channel for time history i: its name, units, rate, the logger's
 * name as source and the declared range (core:range_min/max, for the
 * saturation check) in its qa object. Takes v (may be NULL) on success. */
static sr_status add_channel(const sr_sie_channel_info *ci, double t0, double *v, int64_t n,
                             sr_run *run, sr_error *err)
{
    sr_channel *ch;
    sr_status s = sr_run_adopt_channel(run, ci->name, "", ci->units, ci->rate, t0, v, n, &ch, err);
    if (s != SR_OK)
        return s;
    copy_str(ch->source, sizeof ch->source, ci->name);
    if (isfinite(ci->range_min) && isfinite(ci->range_max) && ci->range_max > ci->range_min) {
        double r[2] = {ci->range_min, ci->range_max};
        ch->qa = cJSON_CreateObject();
        cJSON_AddItemToObject(ch->qa, "range", cJSON_CreateDoubleArray(r, 2));
    }
    return SR_OK;
}

/* Streaming: the run's channels before any data (the sink's layout). */
static sr_status layout_accumulators(const sr_sie_file *f, acc *accs, sr_run *run, sr_error *err)
{
    sr_status s = SR_OK;
    for (size_t i = 0; i < f->nch && s == SR_OK; i++)
        if (accs[i].used) {
            accs[i].out = run->nchannels;
            s = add_channel(&f->info[i], 0.0, NULL, 0, run, err);
        }
    return s;
}

/* Streaming: the layout to the sink, with the expected counts (declared or
 * counted from the block sizes; for the WAV/RF64 choice). */
static sr_status begin_sink(const sr_sie_file *f, acc *accs, const sr_sie_sink *sink, sr_run *run,
                            sr_error *err)
{
    int64_t *expected = calloc(f->nch + 1, sizeof *expected);
    sr_status s = expected ? layout_accumulators(f, accs, run, err)
                           : sr_error_set(err, SR_E_NOMEM, f->src.path, -1, -1, "out of memory");
    for (size_t i = 0, k = 0; s == SR_OK && i < f->nch; i++)
        if (accs[i].used)
            expected[k++] = f->info[i].samples;
    if (s == SR_OK && run->nchannels > 0)
        s = sink->begin(sink->user, run, expected, err);
    free(expected);
    return s;
}

/* Hands each filled accumulator to the run as a channel (the run takes the
 * values without a copy), with its declared range and its gaps; streaming:
 * completes the layout's channel (start time, count, gaps). An empty channel
 * is an error, or dropped under --salvage (streaming cannot drop a column it
 * has written: SR_E_UNSUPPORTED, the caller converts the whole way). */
static sr_status adopt_accumulators(sr_sie_file *f, const char *path, acc *accs, sr_run *run,
                                    cJSON *gaps_all, sr_error *err)
{
    sr_status s = SR_OK;
    for (size_t i = 0; i < f->nch && s == SR_OK; i++) {
        const sr_sie_channel_info *ci = &f->info[i];
        acc *a = &accs[i];
        if (!a->used)
            continue;
        if (a->n == 0 && !f->opt.salvage)
            s = sr_error_set(err, SR_E_FORMAT, path, (int64_t)f->eff[i].def.file_off, -1,
                             "channel %lld \"%s\" has no data: its blocks hold no samples",
                             (long long)ci->id, ci->name);
        else if (a->n == 0 && a->sink)
            s = sr_error_set(err, SR_E_UNSUPPORTED, path, -1, -1,
                             "channel %s is empty (streaming keeps every column)", ci->name);
        if (s != SR_OK || a->n == 0)
            continue;
        if (a->sink) {
            run->channels[a->out].t0 = a->t0;
            run->channels[a->out].n = a->n;
        } else if ((s = add_channel(ci, a->t0, a->v, a->n, run, err)) == SR_OK) {
            a->v = NULL; /* the run owns it now (not on failure) */
        }
        if (s == SR_OK && cJSON_GetArraySize(a->gaps) > 0) {
            cJSON_AddItemToObject(gaps_all, ci->name, a->gaps);
            a->gaps = NULL;
        }
    }
    return s;
}

static void free_accumulators(const sr_sie_file *f, acc *accs)
{
    for (size_t i = 0; accs && i < f->nch; i++) {
        free(accs[i].v);
        free(accs[i].hv);
        free(accs[i].hk);
        cJSON_Delete(accs[i].gaps);
    }
    free(accs);
}

/* What the reader met on the way (damaged and skipped blocks, truncation,
 * the problems it noted), kept with the run for the record. */
static void note_damage(const sr_sie_file *f, cJSON *ing)
{
    cJSON *dmg = cJSON_AddObjectToObject(ing, "damage");
    cJSON_AddNumberToObject(dmg, "blocks", (double)f->damage.blocks);
    cJSON_AddNumberToObject(dmg, "skipped", (double)f->damage.skipped);
    cJSON_AddBoolToObject(dmg, "truncated", f->damage.truncated);
    if (f->damage.truncated)
        cJSON_AddNumberToObject(dmg, "truncated_at", (double)f->damage.truncated_at);
    cJSON *pr = cJSON_AddArrayToObject(dmg, "problems");
    for (size_t i = 0; i < f->nproblems; i++)
        cJSON_AddItemToArray(pr, cJSON_CreateString(f->problems[i]));
    cJSON_AddBoolToObject(ing, "used_index", f->used_index);
}

sr_status sr_sie_file_to_run(sr_sie_file *f, int64_t test_id, sr_run **out, sr_error *err)
{
    return sr_sie_file_stream(f, test_id, NULL, out, err);
}

sr_status sr_sie_file_stream(sr_sie_file *f, int64_t test_id, const sr_sie_sink *sink,
                             sr_run **out, sr_error *err)
{
    *out = NULL;
    const char *path = f->src.path;
    sr_status s = choose_test(f, path, &test_id, err);
    if (s != SR_OK)
        return s;
    char stem[256], id[300];
    file_stem(path, stem, sizeof stem);
    size_t ntest_used = 0;
    for (size_t i = 0; i < f->ntests; i++)
        ntest_used++;
    if (ntest_used > 1)
        snprintf(id, sizeof id, "%.200s_T%lld", stem, (long long)test_id);
    else
        snprintf(id, sizeof id, "%.200s", stem);
    sr_run *run = sr_run_new(id);
    if (!run)
        return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "run");
    copy_str(run->source, sizeof run->source, path);
    run->test_id = test_id;
    for (size_t i = 0; i < f->ntests; i++)
        if (f->tests[i].id == test_id)
            copy_str(run->start_time, sizeof run->start_time, f->tests[i].start_time);
    cJSON *extra = cJSON_CreateObject();
    cJSON *ing = cJSON_AddObjectToObject(extra, "ingest");
    cJSON_AddStringToObject(ing, "format", "sie");
    cJSON *nc = cJSON_AddArrayToObject(ing, "not_converted");
    cJSON *gaps_all = cJSON_AddObjectToObject(ing, "gaps");
    run->extra = extra;
    acc *accs = calloc(f->nch ? f->nch : 1, sizeof *accs);
    if (!accs)
        s = sr_error_set(err, SR_E_NOMEM, path, -1, -1, "channel accumulators");
    /* the channels not converted and duplicate names first; then one pass
     * over the file gives every time history its values (the blocks of the
     * channels interleave: sr_sie_decode_values_all reads them in file
     * order, not channel by channel) */
    if (s == SR_OK)
        s = open_accumulators(f, path, test_id, accs, nc, sink, err);
    if (s == SR_OK && sink)
        s = begin_sink(f, accs, sink, run, err);
    /* values only, times implicit where the layout allows (sie.h) */
    if (s == SR_OK)
        s = sr_sie_decode_values_all(f, test_id, acc_all_cb, accs, err);
    for (size_t i = 0; accs && i < f->nch && s == SR_OK; i++)
        if (accs[i].used)
            s = flush_held(&accs[i], NAN, err);
    if (s == SR_OK && accs)
        s = boundary_cut(f, accs, test_id, ing, err);
    if (s == SR_OK && accs)
        s = adopt_accumulators(f, path, accs, run, gaps_all, err);
    free_accumulators(f, accs);
    if (s == SR_OK && run->nchannels == 0)
        s = sr_error_set(err, SR_E_NOTFOUND, path, -1, -1,
                         "test %lld has no time-history channel with data", (long long)test_id);
    if (s == SR_OK)
        note_damage(f, ing);
    if (s != SR_OK) {
        sr_run_free(run);
        return s;
    }
    *out = run;
    return SR_OK;
}

sr_status sr_sie_read_to_run(const char *path, int64_t test_id, const sr_sie_read_options *opt,
                             sr_run **out, sr_error *err)
{
    *out = NULL;
    sr_sie_file *f;
    sr_status s = sr_sie_open(path, opt, &f, err);
    if (s != SR_OK)
        return s;
    s = sr_sie_file_to_run(f, test_id, out, err);
    sr_sie_close(f);
    return s;
}
