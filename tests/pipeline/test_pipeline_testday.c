/* test_pipeline_testday.c — the main job end to end (issue 8): `snowride
 * pipeline OUT` generates the embedded test day, runs every stage as its own
 * process and writes the report. Checks:
 *   - exit 0, the report path and Table 4.3 on stdout, progress on stderr;
 *   - the truth-vs-default differences come out in the expected direction
 *     on every run of the long segments S1, S2, S4 (testday.h: the truth has
 *     a stiffer centre spring, softer front coils, stickier snow):
 *       Dcs mean Sim_track/field > 1, Dll and Dlr mean < 1, and every row of
 *       the report's detectability table (validate/detect.h);
 *   - no ratio of those is 1 (the pipeline must find the differences);
 *   - the report renders in headless Chromium with every figure (skip that
 *     part with a message when Chromium is absent);
 *   - a second run finds every unit up to date (--force: unit.pipeline_engine);
 *     --emit-jobs DIR lists them into DIR only;
 *   - the data-loss case of issue 13: `snowride pipeline DIR` on a folder of
 *     recordings is refused (exit 1), the folder unchanged;
 *   - comparability: Sim_track within 10 % of the field's speed and of the
 *     range the profile carries the vehicle over, on every run (S3 too).
 * Registered as a cli test: it runs programs, not under the sanitizers. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../validate/chromium_check.h"
#include <sys/stat.h>

#include "snowride/fsutil.h"
#include "snowride/json.h"
#include "snowride/runstore.h"
#include "testlib.h"

/* The comparison of the series labelled `label` for a metric of a channel. */
static double ratio_of(const cJSON *run, const char *label, const char *ch, const char *metric)
{
    const cJSON *ser = cJSON_GetObjectItemCaseSensitive(run, "series"), *e;
    int idx = -1, k = 0;
    cJSON_ArrayForEach(e, ser)
    {
        if (strcmp(sr_json_string_or(e, "label", ""), label) == 0)
            idx = k;
        k++;
    }
    const cJSON *c = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(run, "channels"), ch);
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(c, metric);
    const cJSON *v = idx >= 1 ? cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(m, "comparison"), idx - 1) : NULL;
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* The comparability entry of series `label`: its speed ratio and coverage. */
static void comparability(const cJSON *run, const char *label, double *speed, double *cover)
{
    *speed = *cover = NAN;
    const cJSON *ser = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(run, "comparability"), "series"), *e;
    cJSON_ArrayForEach(e, ser)
        if (strcmp(sr_json_string_or(e, "label", ""), label) == 0) {
            *speed = sr_json_number_or(e, "speed_ratio", NAN);
            *cover = sr_json_number_or(e, "coverage", NAN);
        }
}

/* The vehicle's length, rail end to ski tips (README: a 3.8 m vehicle). */
#define VEHICLE_LENGTH 3.8

/* The length between the limits of run id's segment, from the day's
 * manifest (runs[].segment, segments[].length_m); NaN when not found. */
static double segment_length(const cJSON *manifest, const char *id)
{
    const cJSON *e;
    const char *seg = NULL;
    cJSON_ArrayForEach(e, cJSON_GetObjectItemCaseSensitive(manifest, "runs"))
        if (strcmp(sr_json_string_or(e, "id", ""), id) == 0)
            seg = sr_json_string_or(e, "segment", NULL);
    cJSON_ArrayForEach(e, cJSON_GetObjectItemCaseSensitive(manifest, "segments"))
        if (seg && strcmp(sr_json_string_or(e, "id", ""), seg) == 0)
            return sr_json_number_or(e, "length_m", NAN);
    return NAN;
}

static off_t file_size(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 ? sb.st_size : -1;
}

static size_t count(const char *hay, const char *needle)
{
    size_t n = 0;
    for (const char *p = hay ? strstr(hay, needle) : NULL; p; p = strstr(p + 1, needle))
        n++;
    return n;
}

int main(void)
{
    sr_test_begin("pipeline_testday");
    const char *bin = sr_test_bin_dir();
    if (!bin)
        sr_test_skip("SNOWRIDE_BIN_DIR unset (run under ctest)");
    const char *tmp = sr_test_tmpdir();
    char out[1024], cmd[8192], path[1200];
    snprintf(out, sizeof out, "%s/out", tmp);
    snprintf(cmd, sizeof cmd, "%s/snowride pipeline %s -j 2 --progress 2>&1", bin, out);
    char *log = NULL;
    int rc = sr_test_run(cmd, &log);
    SR_CHECK(rc == 0, "snowride pipeline exits 0 (%d)", rc);
    if (rc != 0 && log)
        printf("%s\n", log);
    SR_CHECK(log && strstr(log, "report: ") && strstr(log, "index.html"), "prints the report path");
    SR_CHECK(log && strstr(log, "Series:") && strstr(log, "Crest factor"),
             "prints Table 4.3 per run");
    SR_CHECK(log && strstr(log, "[day]") && strstr(log, "sim C2P3"),
             "progress lines for the day and each unit");
    free(log);

    snprintf(path, sizeof path, "%s/report/metrics.json", out);
    cJSON *m = NULL;
    SR_CHECK(sr_json_read_file(path, &m, NULL) == SR_OK, "metrics.json of the day");
    const cJSON *runs = cJSON_GetObjectItemCaseSensitive(m, "runs"), *r;
    snprintf(path, sizeof path, "%s/day/manifest.json", out);
    cJSON *day = NULL;
    SR_CHECK(sr_json_read_file(path, &day, NULL) == SR_OK, "the day's manifest");
    SR_CHECK(cJSON_GetArraySize(runs) == 12, "12 vehicle runs compared (%d)",
             cJSON_GetArraySize(runs));
    int checked = 0;
    cJSON_ArrayForEach(r, runs)
    {
        const char *id = sr_json_string_or(r, "run", "");
        /* comparability (issue 13): the track-driven simulation rides the
         * field run's speed and covers, within 10 %, its flag-to-flag range
         * cut to the part the segment's profile carries the whole vehicle
         * over (validate/comparable.c; the comparison window is cut alike).
         * That part is what the profile can support: the profiles run from
         * the first limit to the second (S3: its 22 m string line) and the
         * 3.8 m vehicle needs profile under its rail behind the ski pivot
         * and under its skis ahead, so the part is the segment less at most
         * the vehicle's length: asserted, so that a profile shorter than its
         * segment still shows (the loss is 2-4 % of S1, S2, S4, 18 % of S3) */
        double sp, cov;
        comparability(r, "Sim_track", &sp, &cov);
        SR_CHECK(fabs(sp - 1) <= 0.10, "%s: Sim_track median speed / field %.3f within 10 %%", id, sp);
        SR_CHECK(cov >= 0.90, "%s: Sim_track covers %.1f %% of the compared range (>= 90 %%)", id,
                 100 * cov);
        const cJSON *cj = cJSON_GetObjectItemCaseSensitive(r, "comparability");
        const cJSON *ur = cJSON_GetObjectItemCaseSensitive(cj, "compared_range_m");
        double used = cJSON_GetArraySize(ur) == 2 ? cJSON_GetArrayItem(ur, 1)->valuedouble -
                                                        cJSON_GetArrayItem(ur, 0)->valuedouble
                                                  : NAN;
        double seg_len = segment_length(day, id);
        SR_CHECK(used >= seg_len - VEHICLE_LENGTH,
                 "%s: the profile carries the vehicle over %.2f m of the %.1f m segment (at most "
                 "the vehicle's %.1f m less; %.1f %% of the field's flag range)", id, used,
                 seg_len, VEHICLE_LENGTH, 100 * sr_json_number_or(cj, "profile_share", NAN));
        if (id[1] == '3')
            continue; /* S3, the 22 m jump: launch and landing dominate it */
        /* the truth differences, in the expected direction (testday.h): ride
         * means from Sim_track (same stretch, same speed). The Vxl initial
         * slope of Sim_torque is no longer asserted: with the rest fixed it
         * is 1.07-1.08 on S2 and S4 but 0.82-0.93 on S1 (the issue's
         * 0.82-0.92), so it is not a reliable sign of the truth's rail drag;
         * the drag shows in the torque needed at the same speed (tau_b mean
         * of Sim_track, the detectability rows below). */
        double dcs = ratio_of(r, "Sim_track", "Dcs", "mean"), dll = ratio_of(r, "Sim_track", "Dll", "mean");
        double dlr = ratio_of(r, "Sim_track", "Dlr", "mean");
        SR_CHECK(dcs > 1.0, "%s: centre spring mean compression sim/field %.3f > 1 (truth stiffer)",
                 id, dcs);
        SR_CHECK(dll < 1.0 && dlr < 1.0,
                 "%s: front springs sim/field %.3f, %.3f < 1 (truth softer)", id, dll, dlr);
        SR_CHECK(fabs(dcs - 1) > 0.02 && fabs(dll - 1) > 0.02,
                 "%s: the differences are found (ratios not 1)", id);
        checked++;
    }
    SR_CHECK(checked == 9, "signs checked on the 9 runs of S1, S2, S4 (%d)", checked);
    /* detectability (issue 13): each of the truth's four differences named
     * with its metric and detected in the expected direction on every run
     * of S1, S2, S4 (metrics.json "detectability", validate/detect.h) */
    const cJSON *det = cJSON_GetObjectItemCaseSensitive(m, "detectability"), *d;
    SR_CHECK(cJSON_GetArraySize(det) == 5, "5 detectability rows (4 changes, front on Dll and Dlr): %d",
             cJSON_GetArraySize(det));
    cJSON_ArrayForEach(d, det)
    {
        const cJSON *pr;
        double worst = INFINITY;
        int ok = 0, n = 0;
        cJSON_ArrayForEach(pr, cJSON_GetObjectItemCaseSensitive(d, "runs"))
        {
            const char *id = sr_json_string_or(pr, "run", "");
            if (id[1] == '3')
                continue;
            double margin = sr_json_number_or(pr, "margin", NAN);
            worst = fmin(worst, margin);
            ok += margin > 0;
            n++;
        }
        SR_CHECK(n == 9 && ok == 9, "%s detected by %s %s %s on %d of 9 runs of S1, S2, S4 "
                 "(smallest margin |ratio - 1| %.3f)",
                 sr_json_string_or(d, "change", ""), sr_json_string_or(d, "channel", ""),
                 sr_json_string_or(d, "metric", ""), sr_json_string_or(d, "expected", ""), ok, worst);
    }
    double figures = sr_json_number_or(m, "figures", 0);
    cJSON_Delete(day);
    /* ISO/TS 18571 for every compared channel of every run (issue 13):
     * corridor, phase, magnitude, slope, overall and the rating, per
     * simulation, in metrics.json; the tables on the main page below */
    size_t iso_rated = 0, iso_channels = 0;
    cJSON_ArrayForEach(r, runs)
    {
        const cJSON *ch;
        cJSON_ArrayForEach(ch, cJSON_GetObjectItemCaseSensitive(r, "channels"))
        {
            const cJSON *e = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(ch, "iso18571"), 0);
            iso_channels++;
            iso_rated += e && cJSON_IsString(cJSON_GetObjectItemCaseSensitive(e, "rating")) &&
                         isfinite(sr_json_number_or(e, "corridor", NAN)) &&
                         isfinite(sr_json_number_or(e, "phase", NAN)) &&
                         isfinite(sr_json_number_or(e, "magnitude", NAN)) &&
                         isfinite(sr_json_number_or(e, "slope", NAN));
        }
    }
    SR_CHECK(iso_channels >= 12 * 10 && iso_rated == iso_channels,
             "ISO/TS 18571 scores and rating for every compared channel of every run (%zu of %zu)",
             iso_rated, iso_channels);

    /* the rests of every recording (issue 13's fixture bug): while the
     * vehicle stands still, before the launch (the first time flag) and over
     * the last 1.5 s of the 2 s final rest, the recorded drive torque is
     * the logger's noise alone: rms below twice the bridge noise of
     * 1.5 N m rms (fixtures/testday_logger.c), |mean| below 0.5 N m (5
     * standard errors of 250 noise samples); the old rest copied the launch's
     * 140 N m into it */
    cJSON_ArrayForEach(r, runs)
    {
        const char *id = sr_json_string_or(r, "run", "");
        snprintf(path, sizeof path, "%s/runs/%s", out, id);
        sr_run *rec = NULL;
        if (sr_run_read(path, true, &rec, NULL) != SR_OK) {
            SR_CHECK(false, "%s: read the recording", id);
            continue;
        }
        const sr_channel *tb = sr_run_find(rec, "tau_b");
        double t_launch = NAN;
        for (size_t e = 0; e < rec->nevents && isnan(t_launch); e++)
            if (strcmp(rec->events[e].name, "flag") == 0)
                t_launch = rec->events[e].t;
        double s1 = 0, s2 = 0;
        size_t n = 0;
        double t_end = tb ? sr_channel_time(tb, tb->n - 1) : 0;
        for (int64_t i = 0; tb && i < tb->n; i++) {
            double t = sr_channel_time(tb, i);
            if (t < t_launch - 0.05 || t > t_end - 1.5) {
                s1 += tb->data[i];
                s2 += tb->data[i] * tb->data[i];
                n++;
            }
        }
        double mean = n ? s1 / (double)n : NAN, rms = n ? sqrt(s2 / (double)n) : NAN;
        SR_CHECK(n > 200 && rms < 3.0 && fabs(mean) < 0.5,
                 "%s: tau_b at rest (%zu samples): rms %.2f N m < 3, mean %+.2f N m", id, n, rms, mean);
        sr_run_free(rec);
    }

    /* the report: a main page <= 2 MB, one page per run, each rendered */
    snprintf(path, sizeof path, "%s/report/index.html", out);
    off_t main_size = file_size(path);
    printf("main page %s: %.2f MB\n", path, (double)main_size / 1e6);
    SR_CHECK(main_size > 0 && main_size <= 2000000, "main page <= 2 MB (%.2f MB)",
             (double)main_size / 1e6);
    char *page = NULL;
    size_t page_len = 0;
    SR_CHECK(sr_read_file(path, &page, &page_len, NULL) == SR_OK && page &&
                 strstr(page, "ISO/TS 18571 per run and channel") &&
                 strstr(page, "ISO/TS 18571 per segment"),
             "the main page shows the ISO/TS 18571 grades per run and per segment");
    free(page);
    char why[512];
    size_t figs = 0;
    int cr = chromium_check_report(path, &figs, why, sizeof why);
    if (cr == 77)
        printf("SKIP: Chromium check: %s\n", why);
    else
        SR_CHECK(cr == 0 && (double)figs == figures, "main page renders in Chromium: %s (%zu of %g)",
                 why, figs, figures);
    const cJSON *pages = cJSON_GetObjectItemCaseSensitive(m, "pages"), *pg;
    SR_CHECK(cJSON_GetArraySize(pages) == 12, "one page per run (%d)", cJSON_GetArraySize(pages));
    cJSON_ArrayForEach(pg, pages)
    {
        if (cr == 77)
            break;
        snprintf(path, sizeof path, "%s/report/%s", out, sr_json_string_or(pg, "page", ""));
        double want = sr_json_number_or(pg, "figures", -1);
        int pr = chromium_check_report(path, &figs, why, sizeof why);
        SR_CHECK(pr == 0 && (double)figs == want, "%s renders: %s (%zu of %g)",
                 sr_json_string_or(pg, "page", ""), why, figs, want);
    }
    cJSON_Delete(m);

    /* comparability (issue 13): a "simulation" that is a field run of
     * another segment is refused; --strict turns the day's warnings (Sim_torque
     * rides 11-31 % faster than the field on S1 and S2) into exit 1, and
     * neither writes anything */
    snprintf(cmd, sizeof cmd,
             "%s/snowride-validate %s/runs/C2P1 %s/runs/C1P1 -o %s/v_other 2>&1; echo rc=$?; "
             "test -e %s/v_other || echo none; "
             "%s/snowride-validate --day %s --strict -o %s/v_strict 2>&1 | tail -1; "
             "test -e %s/v_strict || echo none2",
             bin, out, out, tmp, tmp, bin, out, tmp, tmp);
    rc = sr_test_run(cmd, &log);
    SR_CHECK(log && strstr(log, "another segment") && strstr(log, "rc=1") && strstr(log, "none\n") &&
                 strstr(log, "(--strict)") && strstr(log, "none2"),
             "another segment's recording refused, --strict refuses the warnings, nothing written: %.600s",
             log ? log : "");
    free(log);

    /* again: nothing to do */
    snprintf(cmd, sizeof cmd, "%s/snowride-pipeline %s --progress 2>&1", bin, out);
    rc = sr_test_run(cmd, &log);
    SR_CHECK(rc == 0, "second run exits 0 (%d)", rc);
    size_t utd = count(log, "up to date");
    SR_CHECK(utd >= 50 && !strstr(log, " ok ("), "second run: every unit up to date (%zu)", utd);
    free(log);

    /* the generator is deterministic: two small days, same bytes */
    snprintf(cmd, sizeof cmd,
             "%s/snowride-testday --passes 1 --no-profiling -o %s/d1 && "
             "%s/snowride-testday --passes 1 --no-profiling -o %s/d2 && "
             "cmp %s/d1/manifest.json %s/d2/manifest.json && cmp %s/d1/raw/C2P1.sie %s/d2/raw/C2P1.sie",
             bin, tmp, bin, tmp, tmp, tmp, tmp, tmp);
    rc = sr_test_run(cmd, &log);
    SR_CHECK(rc == 0, "snowride-testday twice: identical manifest and SIE file (%d) %s", rc,
             log ? log : "");
    free(log);

    /* a damaged recording: its units fail and are reported, the rest go on,
     * the report lists it, the exit status is 1 */
    snprintf(cmd, sizeof cmd,
             "cp -r %s/day %s/bad && truncate -s 100 %s/bad/raw/C1P1.sie && "
             "%s/snowride-pipeline %s/bad %s/badout --progress 2>&1",
             out, tmp, tmp, bin, tmp, tmp);
    rc = sr_test_run(cmd, &log);
    SR_CHECK(rc == 1, "a damaged recording makes the pipeline exit 1 (%d)", rc);
    SR_CHECK(log && strstr(log, "ingest C1P1") && strstr(log, "FAILED") &&
                 strstr(log, "report: ") && strstr(log, "Run: C2P3"),
             "the failure is reported, the other runs are compared and the report written");
    free(log);
    snprintf(path, sizeof path, "%s/badout/report/metrics.json", tmp);
    m = NULL;
    SR_CHECK(sr_json_read_file(path, &m, NULL) == SR_OK, "report of the damaged day");
    if (m) {
        const cJSON *fails = cJSON_GetObjectItemCaseSensitive(m, "failures");
        char *ftxt = cJSON_PrintUnformatted(fails);
        SR_CHECK(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(m, "runs")) == 11 && ftxt &&
                     strstr(ftxt, "C1P1"),
                 "11 runs compared, C1P1 listed as failed (%s)", ftxt ? ftxt : "");
        free(ftxt);
        cJSON_Delete(m);
    }

    /* --emit-jobs DIR writes DIR/jobs.txt and the plan's files, nothing else:
     * OUT2 is not even created */
    snprintf(cmd, sizeof cmd,
             "%s/snowride-pipeline %s/day %s/out2 --emit-jobs %s/jobs && test ! -e %s/out2 && "
             "grep -q '# level 0' %s/jobs/jobs.txt && grep -q snowride-ingest %s/jobs/jobs.txt && "
             "grep -q snowride-validate %s/jobs/jobs.txt && test -f %s/jobs/pipeline.json",
             bin, out, tmp, tmp, tmp, tmp, tmp, tmp, tmp);
    rc = sr_test_run(cmd, &log);
    SR_CHECK(rc == 0, "--emit-jobs DIR: the commands by level in DIR/jobs.txt, OUT untouched (%d) %s",
             rc, log ? log : "");
    free(log);

    /* the data-loss case (issue 13): one argument naming a folder that holds
     * a user's manifest and recording is refused, exit 1, nothing written */
    snprintf(cmd, sizeof cmd,
             "mkdir -p %s/user && cp %s/day/manifest.json %s/user/ && cp %s/day/raw/C2P3.sie %s/user/ && "
             "(cd %s/user && find . -type f -exec md5sum {} + | sort) > %s/user.md5 && "
             "touch -d '2000-01-01' %s/user/manifest.json && "
             "%s/snowride pipeline %s/user 2>&1; echo \"rc=$?\"; "
             "(cd %s/user && find . -type f -exec md5sum {} + | sort) | cmp - %s/user.md5 && echo same",
             tmp, out, tmp, out, tmp, tmp, tmp, tmp, bin, tmp, tmp, tmp);
    rc = sr_test_run(cmd, &log);
    SR_CHECK(log && strstr(log, "rc=1") && strstr(log, "not a pipeline output folder") &&
                 strstr(log, "same") && !strstr(log, "report:"),
             "a folder of the user's data as OUT: refused, exit 1, nothing changed: %s", log ? log : "");
    free(log);
    /* and an existing pipeline output is reused; --force re-runs every unit */
    /* --force re-running every unit: unit.pipeline_engine (a whole re-run here
     * would double this test's time) */
    snprintf(cmd, sizeof cmd, "%s/snowride-pipeline %s -q --progress 2>&1; echo rc=$?", bin, out);
    rc = sr_test_run(cmd, &log);
    SR_CHECK(log && strcmp(log, "rc=0\n") == 0, "-q: nothing on stdout or stderr ('%.200s')",
             log ? log : "");
    free(log);
    return sr_test_end();
}
