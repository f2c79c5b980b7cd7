/* test_day.c — the profiling half of the embedded test day end to end:
 * forward model -> SIE file (Table 2.2 layout, 12-bit codes) -> ingest with
 * the manifest's channel map -> snowride-reconstruct's library call ->
 * profile against the ski-bridged truth, for the four segments of the seed
 * (§2.4.1); prints also the rms against the ground, the endpoint mode and
 * the classic rebuild (docs/reconstruct.md's table). Also checks that the
 * generator is deterministic. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/fsutil.h"
#include "snowride/ingest.h"
#include "snowride/json.h"
#include "snowride/profiling_day.h"
#include "snowride/trail_rebuild.h"
#include "testlib.h"

/* Per-segment tolerance on the rms error against the ski-bridged truth with
 * --drift survey: 10 mm on the water-level segments (issue #5's figure), 5 mm
 * on the short mogul with its dense string-line survey (22 m, 13 s of
 * recording: little drift, a survey point every 0.1 m). */
#define TOL_WL 0.010
#define TOL_SL 0.005

/* rms of profile file a minus profile file b (interpolated at a's points);
 * NAN when either cannot be read */
static double rms_file(const char *a, const char *b)
{
    sr_profile pa, pb;
    sr_error err;
    if (sr_profile_read(a, &pa, &err))
        return NAN;
    if (sr_profile_read(b, &pb, &err)) {
        sr_profile_free(&pa);
        return NAN;
    }
    double s = 0;
    for (size_t i = 0; i < pa.n; i++) {
        double d = pa.z[i] - sr_profile_z_at(&pb, pa.x0 + pa.dx * (double)i);
        s += d * d;
    }
    double r = sqrt(s / (double)pa.n);
    sr_profile_free(&pa);
    sr_profile_free(&pb);
    return r;
}

int main(void)
{
    sr_test_begin("reconstruct_day");
    const char *tmp = sr_test_tmpdir();
    char day[1024], path[2048], run[2048], out[2048], out2[2100], sv[2048], geo[2048];
    snprintf(day, sizeof day, "%s/day", tmp);
    sr_error err;
    sr_error_clear(&err);
    SR_CHECK(sr_mkdirs(day, &err) == SR_OK, "mkdir");
    cJSON *m = cJSON_CreateObject();
    cJSON_AddStringToObject(m, "day", "test");
    sr_status st = sr_profiling_day_write(day, 2004, m, false, &err);
    SR_CHECK(st == SR_OK, "profiling day written: %s", err.what);
    snprintf(path, sizeof path, "%s/manifest.json", day);
    SR_CHECK(sr_json_write_file(path, m, false, &err) == SR_OK, "manifest");
    /* determinism: the same seed gives the same bytes */
    char day2[1024];
    snprintf(day2, sizeof day2, "%s/day2", tmp);
    sr_mkdirs(day2, &err);
    cJSON *m2 = cJSON_CreateObject();
    cJSON_AddStringToObject(m2, "day", "test");
    sr_profiling_day_write(day2, 2004, m2, false, &err);
    char *a = NULL, *b = NULL;
    size_t na = 0, nb = 0;
    snprintf(path, sizeof path, "%s/raw/PS2.sie", day);
    sr_read_file(path, &a, &na, &err);
    snprintf(path, sizeof path, "%s/raw/PS2.sie", day2);
    sr_read_file(path, &b, &nb, &err);
    SR_CHECK(a && b && na == nb && !memcmp(a, b, na), "same seed, same SIE bytes (%zu)", na);
    char *ja = cJSON_PrintUnformatted(m), *jb = cJSON_PrintUnformatted(m2);
    SR_CHECK(ja && jb && !strcmp(ja, jb), "same seed, same manifest");
    free(a), free(b), free(ja), free(jb);
    cJSON_Delete(m2);

    snprintf(path, sizeof path, "%s/manifest.json", day);
    const cJSON *runs = cJSON_GetObjectItem(m, "runs"), *r;
    int nrun = 0;
    cJSON_ArrayForEach(r, runs) {
        const char *id = sr_json_string_or(r, "id", ""), *seg = sr_json_string_or(r, "segment", "");
        nrun++;
        char sie[2048];
        snprintf(sie, sizeof sie, "%s/%s", day, sr_json_string_or(r, "file", ""));
        snprintf(run, sizeof run, "%s/runs/%s", tmp, id);
        sr_ingest_options io = sr_ingest_options_default();
        io.manifest = path;
        st = sr_ingest_convert(sie, run, &io, NULL, &err);
        SR_CHECK(st == SR_OK, "ingest %s: %s", id, err.what);
        if (st)
            continue;
        /* the manifest run's measured{} travels into run.json extra.measured
         * (docs/formats.md "Manifest"), where the rebuilds can read it */
        sr_run *rj = NULL;
        const cJSON *mm = cJSON_GetObjectItem(r, "measured");
        if (sr_run_read(run, false, &rj, &err) == SR_OK) {
            const cJSON *em = rj->extra ? cJSON_GetObjectItem(rj->extra, "measured") : NULL;
            SR_CHECK(cJSON_IsObject(mm) && em && cJSON_Compare(mm, em, 1),
                     "%s: run.json extra.measured equals the manifest run's measured", id);
        } else {
            SR_CHECK(0, "re-read %s: %s", run, err.what);
        }
        sr_run_free(rj);
        snprintf(sv, sizeof sv, "%s/survey/%s.csv", day, seg);
        snprintf(geo, sizeof geo, "%s/geometry/ski.json", day);
        snprintf(out, sizeof out, "%s/%s.csv", tmp, seg);
        sr_trail_opts o;
        sr_trail_opts_default(&o);
        sr_drift_report rep;
        st = sr_trail_rebuild_files(run, geo, sv, &o, out, true, false, &rep, &err);
        SR_CHECK(st == SR_OK, "rebuild %s: %s", seg, err.what);
        if (st)
            continue;
        char tp[2048];
        snprintf(tp, sizeof tp, "%s/truth/%s_ski.csv", day, seg);
        double rms = rms_file(out, tp);
        if (!SR_CHECK(isfinite(rms), "read %s and %s", out, tp))
            continue;
        /* for the docs' table: the endpoint mode and the classic rebuild
         * (--no-smoother) of the same run, not asserted here */
        double ep = NAN, cl = NAN;
        for (int v = 0; v < 2; v++) {
            sr_trail_opts o2 = o;
            if (v == 0)
                o2.drift = SR_DRIFT_ENDPOINTS;
            else
                o2.smoother = false;
            snprintf(out2, sizeof out2, "%s/%s-%d.csv", tmp, seg, v);
            if (sr_trail_rebuild_files(run, geo, sv, &o2, out2, false, false, NULL, &err) == SR_OK)
                *(v ? &cl : &ep) = rms_file(out2, tp);
        }
        bool sl = rep.fit == SR_SURVEY_FIT_SPLINE;
        printf("%s (%s survey, %zu points, %zu station flags): rms %.2f mm vs the ski-bridged "
               "truth, survey residual %.2f mm; endpoint mode %.1f mm, "
               "classic rebuild %.2f mm vs the bridged truth\n",
               seg, sl ? "string-line" : "water-level", rep.n, rep.x_stations, rms * 1e3, rep.rms_after * 1e3, ep * 1e3, cl * 1e3);
        sr_check_close("rms error vs truth (m)", rms, 0.0, sl ? TOL_SL : TOL_WL,
                       sl ? "string line every 0.1 m" : "water level every 10 m");
        sr_drift_report_free(&rep);
    }
    SR_CHECK(nrun == 4, "four profiling runs in the manifest (%d)", nrun);
    cJSON_Delete(m);
    return sr_test_end();
}
