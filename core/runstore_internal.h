/* runstore_internal.h — what the whole-run writer (runstore.c) and the
 * streaming writer (runstore_stream.c) share, so that both write the same
 * bytes for the same data. Private to core. */
#ifndef SNOWRIDE_RUNSTORE_INTERNAL_H
#define SNOWRIDE_RUNSTORE_INTERNAL_H

#include <cjson/cJSON.h>
#include "snowride/runstore.h"

/* The integer rate a WAV header can hold for a (possibly fractional) rate. */
int sr_runstore_wav_rate(double rate);
/* Distinct rates of the run's channels, highest first (the file order);
 * rates must hold nchannels entries. */
size_t sr_runstore_rates(const sr_run *run, double *rates);
/* run.json of the run (without "files"), channels grouped by rate file. */
cJSON *sr_runstore_to_json(const sr_run *run, const double *rates, size_t nrates);
/* Plain WAV while the data fits its 32-bit sizes, RF64 beyond. */
#define SR_RUNSTORE_WAV_MAX_BYTES 4.0e9

#endif
