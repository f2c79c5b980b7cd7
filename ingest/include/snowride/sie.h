/* sie.h — SoMat/HBM SIE reader (library snowride-ingest).
 *
 * Implements HBM "The SIE Format" (2009) sections 2.2-2.5 with the core and
 * somat schemas 1.0, and the older SIE 0.1 spelling written by eDAQ/TCE
 * 2005-2009 (<channel>/<dimension>/<transform>, SIE:units, ...):
 *   - block layer: sync word, size == size2, CRC-32 (0 = not computed);
 *     a zero-length payload closes its group;
 *   - group 0 XML streamed through expat (the <sie> root is never closed),
 *     merge rules of section 2.3.1 (ch/dim/test merge, tag/xform/data
 *     replace), base= inheritance, ch=/test=/dim= shortcuts;
 *   - group 1 index blocks used to locate blocks when present;
 *   - decoder programs compiled once per decoder, run once per block;
 *   - somat:sequential channels (time histories) converted; every other
 *     schema reported as present and not converted.
 * Decoding streams block by block: working memory is one block plus the
 * decoded output of the channels asked for.
 */
#ifndef SNOWRIDE_SIE_H
#define SNOWRIDE_SIE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "snowride/status.h"
#include "snowride/runstore.h"

typedef struct sr_sie_read_options {
    bool salvage;     /* keep the complete blocks of a truncated file and skip
                         blocks with a bad CRC/size, reporting each (default
                         false: any damage is an error) */
    bool verify_crc;  /* check CRC-32 of every block (default true) */
    bool use_index;   /* locate blocks through group-1 index blocks when the
                         file ends with one (default true) */
} sr_sie_read_options;

sr_sie_read_options sr_sie_read_options_default(void);

/* One channel of the file as reported by sr_sie_open / `info`. */
typedef struct sr_sie_channel_info {
    int64_t test_id;       /* -1 when the channel belongs to no test */
    int64_t id;            /* channel id */
    char name[128];
    char schema[64];       /* core:schema, or derived from somat/SIE 0.1 tags */
    char units[64];        /* units of dim 1 (value), "" unknown */
    char time_units[32];   /* units of dim 0 */
    char label[128];       /* core:label of dim 1 */
    char data_format[16];  /* somat:data_format, "" unknown */
    double rate;           /* samples per second (core:sample_rate or 1/dim0
                              scale), 0 when not a constant-rate channel */
    double range_min;      /* core:range_min/max of dim 1, NAN unknown */
    double range_max;
    int ndims;
    int64_t group;         /* data group, -1 abstract (no data) */
    int64_t blocks;        /* data blocks in its group */
    int64_t samples;       /* core:output_samples / SampleCount tag, else counted
                              from the block sizes for the eDAQ layout; -1
                              unknown (sr_sie_decode fills in the true count) */
    bool samples_declared; /* samples is the declared count (a tag) */
    bool convertible;      /* constant-rate somat:sequential time history */
    char why_not[160];     /* reason when !convertible ("schema somat:histogram
                              is not a time history", "no data") */
} sr_sie_channel_info;

typedef struct sr_sie_test_info {
    int64_t id;
    char start_time[64];   /* core:start_time / StartTime, "" unknown */
} sr_sie_test_info;

typedef struct sr_sie_file sr_sie_file;

/* Open and read the metadata: walks the block headers (or the index),
 * parses group 0, compiles the decoders. Reads no data payloads. Blocks
 * located through the index are not read at open at all: their sync word,
 * sizes and group are checked when they are decoded (a damaged one is then
 * a decode error at its byte, or skipped and reported under salvage). */
sr_status sr_sie_open(const char *path, const sr_sie_read_options *opt,
                      sr_sie_file **out, sr_error *err);
void sr_sie_close(sr_sie_file *f);

size_t sr_sie_test_count(const sr_sie_file *f);
const sr_sie_test_info *sr_sie_test_at(const sr_sie_file *f, size_t i);
/* Every channel with data: those of the tests and support channels outside
 * any test (bin-edge tables, test_id -1). Abstract base channels (no data
 * group) are not listed. */
size_t sr_sie_channel_count(const sr_sie_file *f);
const sr_sie_channel_info *sr_sie_channel_at(const sr_sie_file *f, size_t i);
/* Index of the channel with this id, or -1. */
long sr_sie_channel_find(const sr_sie_file *f, int64_t id);
/* Value of tag `id` of channel i (its own, inherited or the test's, in
 * that order); dim < 0 for channel level. NULL when absent. */
const char *sr_sie_channel_tag(const sr_sie_file *f, size_t i, int dim, const char *id);

/* Every scan of channel i, all dimensions, xforms applied: *scans holds
 * nscans*ndims doubles row by row (malloc'ed). Raw (binary) dimensions are
 * given as NAN. Works for every schema with numeric dimensions. */
sr_status sr_sie_decode(sr_sie_file *f, size_t i, double **scans, int64_t *nscans,
                        sr_error *err);

/* Streaming form of sr_sie_decode: cb receives the scans block by block
 * (nscans rows of ndims doubles, valid during the call); memory is bounded
 * by the largest block. A non-OK return from cb stops the decode. */
typedef sr_status (*sr_sie_scan_cb)(void *user, const double *scans, size_t nscans,
                                    int ndims, sr_error *err);
sr_status sr_sie_decode_stream(sr_sie_file *f, size_t i, sr_sie_scan_cb cb, void *user,
                               sr_error *err);

/* Values-only streaming decode of a time history (dimension 1 = value,
 * dimension 0 = time), the fast path for bulk conversion: cb receives the
 * values block by block in one reusable buffer (valid during the call; no
 * allocation per block). For the eDAQ layout (a sample-index header and a
 * run of samples, linear xforms) the time is not materialised: the time of
 * v[k] is (index0 + k) * time_scale + time_offset, bit for bit the
 * dimension-0 value sr_sie_decode gives; t is then NULL. Other layouts go
 * through sr_sie_decode_stream and t holds the n times. Values equal
 * dimension 1 of sr_sie_decode exactly. CRC checking, salvage and error
 * messages are those of sr_sie_decode_stream. Channels with fewer than two
 * dimensions are SR_E_INVALID. */
typedef struct sr_sie_values {
    const double *v;       /* n values, xform applied */
    size_t n;
    const double *t;       /* n times, or NULL: implicit grid below */
    double index0;         /* raw dimension-0 value (sample index) of v[0] */
    double time_scale;     /* dimension-0 xform (1, 0 when none) */
    double time_offset;
    int64_t block_off;     /* byte offset of the block the values come from, -1 unknown */
    bool block_start;      /* the first chunk of its block (or of a general-layout call) */
} sr_sie_values;
typedef sr_status (*sr_sie_values_cb)(void *user, const sr_sie_values *chunk, sr_error *err);
sr_status sr_sie_decode_values_stream(sr_sie_file *f, size_t i, sr_sie_values_cb cb,
                                      void *user, sr_error *err);

/* True when time history i's values are decoded as (double)code * scale +
 * offset (has false: (double)code) from signed 16-bit codes, the eDAQ's
 * integer channels: the QA of convert bins them by code (qa_stream.c) and
 * checks every value against this form. */
bool sr_sie_channel_int16(const sr_sie_file *f, size_t i, double *scale, double *offset,
                          bool *has);

/* One pass over every convertible time history of test test_id (channels
 * with sr_sie_channel_info.test_id == test_id, so -1 = those outside any
 * test): the eDAQ layout's blocks are read once, in file order, with large
 * sequential reads (one pread per MiB, not one per block and channel), their
 * CRC checked, and each block's values handed to cb with the channel index
 * i (as in sr_sie_channel_at). Per channel, cb receives exactly the chunks
 * sr_sie_decode_values_stream gives, in the same order, with the same
 * values and implicit times; chunks of different channels interleave in
 * file order. Channels of other layouts follow, one by one, through
 * sr_sie_decode_values_stream. Salvage, damage records and error messages
 * are those of sr_sie_decode_values_stream; a non-OK return from cb stops. */
typedef sr_status (*sr_sie_values_all_cb)(void *user, size_t i, const sr_sie_values *chunk,
                                          sr_error *err);
sr_status sr_sie_decode_values_all(sr_sie_file *f, int64_t test_id, sr_sie_values_all_cb cb,
                                   void *user, sr_error *err);

/* Open a buffer instead of a file (fuzzing, tests); name is used in
 * messages; data must outlive the handle. */
sr_status sr_sie_open_memory(const void *data, size_t size, const char *name,
                             const sr_sie_read_options *opt, sr_sie_file **out,
                             sr_error *err);

/* Every problem found so far (salvage), one formatted message each. */
size_t sr_sie_problem_count(const sr_sie_file *f);
const char *sr_sie_problem_at(const sr_sie_file *f, size_t i);
/* True when the blocks were located through the file's group-1 index. */
bool sr_sie_used_index(const sr_sie_file *f);

/* Blocks / damage found while reading (after open and every decode). */
typedef struct sr_sie_damage {
    int64_t blocks;          /* blocks read */
    int64_t skipped;         /* blocks skipped under salvage */
    bool truncated;          /* file ends inside a block */
    int64_t truncated_at;    /* byte offset of the incomplete block, -1 */
    char first[512];         /* first problem, formatted, "" none */
} sr_sie_damage;
const sr_sie_damage *sr_sie_damage_info(const sr_sie_file *f);

/* Read test `test_id` (-1: the first test that has convertible channels)
 * into a new run store object: one channel per convertible channel, values
 * of dim 1 in the file's units (no SI conversion: see ingest.h), rate,
 * t0 = time of its first sample, and in run->extra {"ingest": {"format":
 * "sie", "not_converted": [{"name","id","schema","why"}], "gaps": [...],
 * "damage": {...}}}. Missing sample indices between blocks (gaps) are
 * filled with NAN and listed. Each channel's declared range, when known,
 * is put in its qa object as "range": [min, max] (for the QA checks).
 * run id = "<file stem>", or "<file stem>_T<test>" when the file holds
 * several tests. */
sr_status sr_sie_read_to_run(const char *path, int64_t test_id,
                             const sr_sie_read_options *opt, sr_run **out,
                             sr_error *err);
/* Same from an open file. */
sr_status sr_sie_file_to_run(sr_sie_file *f, int64_t test_id, sr_run **out,
                             sr_error *err);

/* Streaming form (bounded memory: one block per channel): begin receives
 * the run's channels (metadata, no data; expected[k] = channel k's declared
 * or block-counted samples, -1 unknown) before any value; put receives each
 * channel's values in order (file units; gap fills as NaN) in pieces, the
 * channels interleaved in file order; *out is then the run as
 * sr_sie_file_to_run gives it but without data (n, t0, gaps, damage set).
 * A channel that stays empty (--salvage) is SR_E_UNSUPPORTED here: use the
 * whole form. */
typedef struct sr_sie_sink {
    sr_status (*begin)(void *user, sr_run *layout, const int64_t *expected, sr_error *err);
    sr_status (*put)(void *user, size_t channel, const double *v, size_t n, sr_error *err);
    void *user;
} sr_sie_sink;
sr_status sr_sie_file_stream(sr_sie_file *f, int64_t test_id, const sr_sie_sink *sink,
                             sr_run **out, sr_error *err);

#endif
