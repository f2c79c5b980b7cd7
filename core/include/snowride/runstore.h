/* runstore.h — the run store (ARCHITECTURE.md "Formats", docs/formats.md).
 *
 * One folder per run: run.json (metadata) and one libsndfile file per sample
 * rate ("500Hz.wav"; RF64/WAV, 64-bit float, normalisation off, values in SI
 * engineering units). Channels of one rate share a file, one column each;
 * shorter channels are padded with NaN and their true length is in run.json. */
#ifndef SNOWRIDE_RUNSTORE_H
#define SNOWRIDE_RUNSTORE_H

#include <stdbool.h>
#include <stdint.h>
#include <cjson/cJSON.h>
#include "status.h"

typedef struct sr_channel {
    char name[64];         /* canonical name (Azl, ...) or the logger's name */
    char quantity[64];     /* "acceleration", "angular_velocity", ... ("" unknown) */
    char unit[32];         /* SI unit ("m/s^2"); "" dimensionless */
    double rate;           /* samples per second, > 0 */
    double t0;             /* time of sample 0 from the run start, s */
    int64_t n;             /* number of samples */
    double *data;          /* n values, owned; NULL when read without data */
    char sensor[128];      /* sensor description, "" unknown */
    char calibration[160]; /* calibration applied, e.g. "EU = 9.81*V - 9.81" */
    char source[64];       /* logger channel name it came from, "" same */
    cJSON *qa;             /* QA flags object, owned, NULL when none */
    /* set by the reader: */
    char file[32];         /* sample file name ("500Hz.wav") */
    int column;            /* 0-based column in that file */
} sr_channel;

typedef struct sr_event {
    char name[64];         /* "flag", "segment_start", ... */
    double t;              /* s from run start */
} sr_event;

typedef struct sr_run {
    char id[128];          /* run id ("C2P3") */
    char source[512];      /* recording it came from ("" synthetic) */
    char start_time[64];   /* ISO 8601, "" unknown */
    int64_t test_id;       /* logger test number, -1 unknown */
    size_t nchannels;
    sr_channel *channels;
    size_t nevents;
    sr_event *events;
    cJSON *extra;          /* stage metadata object (owned, may be NULL):
                              e.g. {"sim": {...}}, {"ingest": {...}} */
    size_t cap_channels, cap_events;
} sr_run;

sr_run *sr_run_new(const char *id);
void sr_run_free(sr_run *run);

/* Copy data (n samples) into a new channel. name must be unique in the run.
 * out (may be NULL) receives the channel, valid until the next add. */
sr_status sr_run_add_channel(sr_run *run, const char *name, const char *quantity,
                             const char *unit, double rate, double t0,
                             const double *data, int64_t n, sr_channel **out,
                             sr_error *err);
/* Same but takes ownership of data (malloc'ed) — on success only: when it
 * fails the caller still owns data and must free it. */
sr_status sr_run_adopt_channel(sr_run *run, const char *name, const char *quantity,
                               const char *unit, double rate, double t0,
                               double *data, int64_t n, sr_channel **out,
                               sr_error *err);
sr_channel *sr_run_find(const sr_run *run, const char *name);
/* Remove a channel by name (SR_E_NOTFOUND when absent). */
sr_status sr_run_remove_channel(sr_run *run, const char *name);
sr_status sr_run_add_event(sr_run *run, const char *name, double t);
/* Time of sample i of ch. */
static inline double sr_channel_time(const sr_channel *ch, int64_t i)
{
    return ch->t0 + (double)i / ch->rate;
}

/* Write atomically into dir (must not exist unless force). */
sr_status sr_run_write(const sr_run *run, const char *dir, bool force, sr_error *err);
/* Read run.json and, when with_data, every channel's samples. Checks every
 * sample file's channel count, rate and length against run.json. */
sr_status sr_run_read(const char *dir, bool with_data, sr_run **out, sr_error *err);
/* Samples of one channel with t_from <= t <= t_to (pass -INFINITY/INFINITY
 * for all). *data is malloc'ed; *t_first is the time of its first sample. */
sr_status sr_run_read_range(const char *dir, const char *name, double t_from,
                            double t_to, double **data, int64_t *n,
                            double *t_first, sr_error *err);
/* Parse run.json text (name used in messages) into a run without data and
 * without looking at sample files. */
sr_status sr_run_parse_json(const char *name, const char *text, size_t size, sr_run **out,
                            sr_error *err);
/* Read the samples of the channels of a run read without data. */
sr_status sr_run_load_data(sr_run *run, const char *dir, sr_error *err);

/* Export: one CSV per sample rate "<dir>/<rate>Hz.csv" with a time column,
 * names and units in the header. dir is written as a whole (atomically): with
 * force an existing dir is replaced entirely, so give it a folder of its own. */
sr_status sr_run_export_csv(const sr_run *run, const char *dir, bool force, sr_error *err);
/* MATLAB v7.3-compatible .mat (libmatio, MAT5): one struct per channel with
 * fields data, fs, t0, unit, quantity; plus a struct "run" with the id. */
sr_status sr_run_export_mat(const sr_run *run, const char *path, bool force, sr_error *err);

/* Sample-file name for a rate: "500Hz.wav", "12.5Hz.wav". */
void sr_run_rate_file(double rate, char *buf, size_t size);

/* ---- Streaming (bounded memory, issue 18) ----
 * Write a run as its samples arrive: begin with the layout (the run's
 * channels: names, units, rates; no data), append samples per channel in any
 * interleaving, close the sample files, set what is known only at the end
 * (t0, qa, events, extra: the writer sets each channel's n, file and column)
 * and commit (run.json, then the folder moves into place atomically). Memory:
 * 512 KiB per channel plus one chunk of frames per file; a channel far ahead
 * of the others of its file spills to disk in the staging folder. The bytes
 * equal those of sr_run_write for the same data, except that the WAV/RF64
 * choice is made at begin from expected (per channel sample counts, may be
 * NULL = small), not from the final size. */
typedef struct sr_run_stream sr_run_stream;
sr_status sr_run_stream_begin(sr_run *layout, const int64_t *expected, const char *dir,
                              bool force, sr_run_stream **out, sr_error *err);
sr_status sr_run_stream_append(sr_run_stream *w, size_t channel, const double *v, size_t n,
                               sr_error *err);
/* Pads shorter channels with NaN and closes the sample files, which can
 * then be read back (sr_run_stream_read) in the staging folder below. */
sr_status sr_run_stream_close_files(sr_run_stream *w, sr_error *err);
const char *sr_run_stream_path(const sr_run_stream *w);
/* run.json from the layout, commit; frees w (also on failure). */
sr_status sr_run_stream_commit(sr_run_stream *w, sr_error *err);
/* Remove everything written; frees w. NULL-safe. */
void sr_run_stream_abort(sr_run_stream *w);

/* Read the samples of a run's channels (file and column set, as by
 * sr_run_read or the streaming writer) from dir in windows of 8192 frames:
 * cb(user, channel index, values, n) in sample order per channel, one
 * sample file after another. want: per channel, NULL = all; files with no
 * wanted channel are not read. */
typedef sr_status (*sr_run_chunk_cb)(void *user, size_t channel, const double *v, size_t n,
                                     sr_error *err);
sr_status sr_run_stream_read(const char *dir, const sr_run *run, const bool *want,
                             sr_run_chunk_cb cb, void *user, sr_error *err);

#endif
