/* ingest_internal.h — what ingest.c and the streaming convert
 * (convert_stream.c) share. Private to ingest. */
#ifndef SNOWRIDE_INGEST_INTERNAL_H
#define SNOWRIDE_INGEST_INTERNAL_H

#include <stdbool.h>
#include <stdint.h>
#include <cjson/cJSON.h>
#include "snowride/ingest.h"
#include "snowride/qa.h"
#include "snowride/runstore.h"
#include "snowride/sie.h"

/* ---- the flag switch's presses, fed in windows (events.c) ---- */
typedef struct ingest_switch {
    sr_run *run;
    size_t ch;
    int64_t n, hold, pos, next_i;
    double on, off;
    bool state, active;
    double *ring;
    size_t cap;
} ingest_switch;
/* lo, hi: the channel's finite extremes; n its samples. False (and no
 * events) when the channel never changes. */
bool ingest_switch_begin(ingest_switch *d, sr_run *run, size_t ch, double lo, double hi,
                         int64_t n, double debounce_s);
void ingest_switch_feed(ingest_switch *d, const double *v, size_t n);
void ingest_switch_end(ingest_switch *d);
void ingest_switch_free(ingest_switch *d);

/* ---- calibration of one channel, as steps applied to every sample ---- */
typedef struct ingest_calib {
    bool raw;                   /* the file's unit to the manifest's raw_unit */
    double a_scale, a_offset, b_scale, b_offset;
    bool linear;                /* EU = slope*raw + offset (seed Table 2.3) */
    double slope, offset;
    bool si;                    /* to SI (core units) */
    double si_scale, si_offset;
} ingest_calib;
void ingest_calib_apply(const ingest_calib *k, double *x, size_t n);
/* The same from in to out (may be in: the same operations, the same bits). */
void ingest_calib_apply_to(const ingest_calib *k, const double *in, double *out, size_t n);
/* sr_ingest_apply_manifest, also giving each channel's steps (cal: one per
 * channel, may be NULL); channels without data (a streaming layout) get
 * their metadata and steps only. */
sr_status ingest_apply_manifest(sr_run *run, const cJSON *m, const char *mpath, ingest_calib *cal,
                                sr_error *err);

/* The run's id, measured values and flag channel (with its quantity set to
 * "switch"), before any data: *flag = its index or -1, *debounce_s. */
sr_status ingest_name_run(sr_run *run, const char *input, const sr_ingest_options *o,
                          int64_t test_id, bool multi, const cJSON *m, const cJSON *mrun,
                          long *flag, double *debounce_s, sr_error *err);

/* One SIE test converted in bounded memory into the caller's staging
 * folder stage (at its root, or as stage/<run id>/): run store, qa.json.
 * SR_E_UNSUPPORTED when this test needs the whole path (a channel left
 * empty under --salvage); nothing is left on any failure. */
sr_status ingest_convert_stream(const char *input, const char *stage, bool at_root,
                                const sr_ingest_options *o, int64_t test_id, bool multi,
                                const cJSON *m, const cJSON *mrun, const sr_qa_thresholds *th,
                                sr_ingest_result *res, sr_error *err);
/* The streaming path applies: an SIE file, no --split, --csv or --mat
 * (those hold whole channels), and SNOWRIDE_INGEST_WHOLE unset (tests
 * compare both paths). */
bool ingest_streamable(const char *input, const sr_ingest_options *o);
/* sr_sie_open with the default options and salvage as asked. */
sr_status ingest_open_sie(const char *input, bool salvage, sr_sie_file **f, sr_error *err);
/* Record a written run's QA in res (as the whole path does); takes qa. */
void ingest_note_result(sr_ingest_result *res, const sr_run *run, cJSON *qa, int nf, int nw);

#endif
