/* The streaming convert (ingest/convert_stream.c: decode, calibrate, QA and
 * write block by block, QA passes re-reading the store) against the
 * whole-run path (every channel in memory, sr_run_write, sr_qa_run: the
 * earlier implementation, kept for --split/--csv/--mat and selected here by
 * SNOWRIDE_INGEST_WHOLE=1): every output file (run.json, qa.json, each WAV)
 * must be byte for byte the same, and a failing input must fail the same
 * way. Inputs: a two-test recording written by the SIE writer, 400 s at
 * 500 Hz (200,000 samples a channel: many windows and queue refills) with a
 * manifest (names, calibration, units), flag presses (events), a saturated
 * gyro, a spike, a dead (flat, clipped) sensor and a GPS jump, converted as
 * both tests and with --test; every real eDAQ file in ../shared/realdata
 * (skipped with a message when absent); and a real file cut mid-block,
 * with and without --salvage; the same recording with every 500 Hz channel
 * int16-coded (the eDAQ's integer channels). All of it twice: the QA's check pass decoding
 * the SIE file again (int16-coded channels: the default) and reading the
 * written store back (SNOWRIDE_CONVERT_REREAD_STORE=1, the fallback). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/fsutil.h"
#include "snowride/ingest.h"
#include "snowride/sie_write.h"
#include "testlib.h"

#define FS 500.0
#define SECONDS 400

static char dir[512];
static bool all_int16; /* every 500 Hz channel int16-coded (eDAQ integer channels) */

static double sample(int c, int i, int test)
{
    double t = i / FS;
    switch (c) {
    case 0: return 1.0 + 0.5 * sin(2 * M_PI * 1.3 * t) + 0.01 * sin(97.0 * i) + 0.1 * test;
    case 1: /* gyro: saturated 100-101 s, one spike at 200 s */
        if (t >= 100 && t < 101)
            return 150.0;
        return (i == 100000 ? 120.0 : 40.0 * sin(2 * M_PI * 0.7 * t)) + 0.3 * sin(31.0 * i);
    case 2: { /* flag presses at 50 s and 250 s, with contact bounce */
        for (double t0 = 50; t0 < 300; t0 += 200)
            if (t >= t0 && t < t0 + 0.4)
                return t < t0 + 0.006 && (i % 2) ? 0.0 : 5.0;
        return 0.0;
    }
    default: /* a sensor that dies at 300 s (stuck at its top) */
        return t >= 300 ? 2.5 : 0.2 * sin(2 * M_PI * 3.0 * t) + 0.001 * sin(13.0 * i);
    }
}

/* The two-test day into path. */
static void make_recording(const char *path)
{
    sr_error err;
    sr_sie_writer *w = NULL;
    sr_sie_writer_open(path, true, NULL, &w, &err);
    for (int test = 0; test < 2; test++) {
        sr_sie_writer_begin_test(w, "2007-02-14T10:00:00-0500", NULL, &err);
        sr_sie_channel_spec s = sr_sie_channel_spec_default();
        const char *names[] = {"ch1", "ch3", "ch13", "ch7"};
        const char *units[] = {"V", "deg/s", "V", "V"};
        int c[6];
        for (int k = 0; k < 4; k++) {
            s.name = names[k];
            s.units = units[k];
            s.rate = FS;
            s.type = k == 0 || all_int16 ? SR_SIE_INT16 : SR_SIE_FLOAT32;
            s.scale = k == 0 ? 5.0 / 32767 : !all_int16 ? 1.0 : k == 1 ? 160.0 / 32767 : 6.0 / 32767;
            s.range_min = k == 1 ? -150 : NAN;
            s.range_max = k == 1 ? 150 : NAN;
            sr_sie_writer_add_channel(w, &s, &c[k], &err);
        }
        s = sr_sie_channel_spec_default();
        s.rate = 10;
        s.type = SR_SIE_FLOAT64;
        s.name = "speed";
        s.units = "km/h";
        sr_sie_writer_add_channel(w, &s, &c[4], &err);
        s.name = "dist";
        s.units = "m";
        sr_sie_writer_add_channel(w, &s, &c[5], &err);
        int n = (test == 0 ? SECONDS : 30) * (int)FS;
        for (int i = 0; i < n; i++) {
            for (int k = 0; k < 4; k++) {
                double v = sample(k, i, test);
                sr_sie_writer_append(w, c[k], &v, 1, &err);
            }
            if (i % 50 == 0) {
                double kmh = 36.0, x = 10.0 * (i / FS) + (i / FS >= 120 ? 500.0 : 0.0);
                sr_sie_writer_append(w, c[4], &kmh, 1, &err);
                sr_sie_writer_append(w, c[5], &x, 1, &err);
            }
        }
        sr_sie_writer_end_test(w, &err);
    }
    SR_CHECK(sr_sie_writer_close(w, &err) == SR_OK, "recording written");
}

static const char *make_manifest(void)
{
    static char path[700];
    snprintf(path, sizeof path, "%s/manifest.json", dir);
    const char *text =
        "{\"channels\": {\n"
        "  \"ch1\": {\"name\": \"Azl\", \"slope\": 9.81, \"offset\": -9.81, \"unit\": \"m/s^2\"},\n"
        "  \"ch3\": {\"name\": \"phi_pc\"},\n"
        "  \"ch13\": {\"name\": \"flag\"},\n"
        "  \"speed\": {\"name\": \"V_gps\"},\n"
        "  \"dist\": {\"name\": \"X_gps\"}\n"
        " },\n"
        " \"events\": {\"channel\": \"flag\", \"debounce_s\": 0.02}\n}\n";
    sr_write_file_atomic(path, text, strlen(text), true, NULL);
    return path;
}

/* Convert input both ways; the same files with the same bytes, or the same
 * error. */
static void both_ways(const char *what, const char *input, const sr_ingest_options *o)
{
    char a[800], b[800], cmd[2000];
    snprintf(a, sizeof a, "%s/stream", dir);
    snprintf(b, sizeof b, "%s/whole", dir);
    sr_ingest_options oo = *o;
    oo.force = true;
    sr_error ea, eb;
    sr_error_clear(&ea);
    sr_error_clear(&eb);
    snprintf(cmd, sizeof cmd, "rm -rf '%s' '%s'", a, b);
    if (system(cmd) != 0)
        SR_CHECK(false, "clean %s", a);
    unsetenv("SNOWRIDE_INGEST_WHOLE");
    sr_status sa = sr_ingest_convert(input, a, &oo, NULL, &ea);
    setenv("SNOWRIDE_INGEST_WHOLE", "1", 1);
    sr_status sb = sr_ingest_convert(input, b, &oo, NULL, &eb);
    unsetenv("SNOWRIDE_INGEST_WHOLE");
    if (sa != SR_OK || sb != SR_OK) {
        SR_CHECK(sa == sb && !strcmp(ea.what, eb.what) && !sr_path_exists(a),
                 "%s: both fail alike (stream %d '%s', whole %d '%s'), nothing written", what, sa,
                 ea.what, sb, eb.what);
        return;
    }
    snprintf(cmd, sizeof cmd, "diff -r '%s' '%s' >/dev/null 2>&1 && echo same", a, b);
    char *out = NULL;
    sr_test_run(cmd, &out);
    SR_CHECK(out && !strncmp(out, "same", 4), "%s: every file of the streaming convert equals "
             "the whole-run path's byte for byte", what);
    free(out);
}

/* shared: the folder holding realdata/ */
static void realdata(const char *shared)
{
    const char *files[] = {"sie_comprehensive2_VBM_20050908.sie", "sie_float_conversions_20050908.sie",
                           "sie_min_timhis_a_19EFAA61.sie", "sie_seek_test.sie",
                           "can_raw_test-v-1-5-0-129-build-1218.sie"};
    sr_ingest_options o = sr_ingest_options_default();
    for (size_t f = 0; f < sizeof files / sizeof files[0]; f++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/realdata/sie/%s", shared, files[f]);
        both_ways(files[f], path, &o);
    }
    /* cut mid-block: an error both ways; --salvage keeps the complete blocks */
    char src[1024], cut[800];
    snprintf(src, sizeof src, "%s/realdata/sie/sie_seek_test.sie", shared);
    snprintf(cut, sizeof cut, "%s/cut.sie", dir);
    size_t n = 0;
    FILE *fi = fopen(src, "rb");
    if (!fi)
        return;
    fseek(fi, 0, SEEK_END);
    n = (size_t)ftell(fi);
    fseek(fi, 0, SEEK_SET);
    unsigned char *buf = malloc(n);
    size_t got = fread(buf, 1, n, fi);
    fclose(fi);
    sr_write_file_atomic(cut, buf, got * 2 / 3 + 5, true, NULL);
    free(buf);
    both_ways("real file cut mid-block", cut, &o);
    o.salvage = true;
    both_ways("real file cut mid-block, --salvage", cut, &o);
}

int main(void)
{
    sr_test_begin("ingest_convert_stream");
    snprintf(dir, sizeof dir, "%s", sr_test_tmpdir());
    char rec[700];
    snprintf(rec, sizeof rec, "%s/day.sie", dir);
    make_recording(rec);
    char rec16[700];
    snprintf(rec16, sizeof rec16, "%s/day16.sie", dir);
    all_int16 = true; /* (the check pass takes the SIE decoded again on this one) */
    make_recording(rec16);
    for (int store = 0; store < 2; store++) {
        if (store)
            setenv("SNOWRIDE_CONVERT_REREAD_STORE", "1", 1);
        printf("test_convert_stream: check pass from %s\n",
               store ? "the store read back" : "the SIE file decoded again");
        sr_ingest_options o = sr_ingest_options_default();
        both_ways("two tests, no manifest", rec, &o);
        o.manifest = make_manifest();
        both_ways("two tests, manifest", rec, &o);
        o.test_id = 0;
        both_ways("--test 0, manifest", rec, &o);
        o.strict = true;
        both_ways("--test 0 --strict (QA fails)", rec, &o);
        o.strict = false;
        both_ways("int16 channels, --test 0, manifest", rec16, &o);
        o.test_id = -1;
        o.manifest = NULL;
        both_ways("int16 channels, two tests", rec16, &o);
        if (sr_test_shared_dir())
            realdata(sr_test_shared_dir());
        else
            printf("test_convert_stream: ../shared/realdata absent: real files skipped\n");
    }
    unsetenv("SNOWRIDE_CONVERT_REREAD_STORE");
    return sr_test_end();
}
