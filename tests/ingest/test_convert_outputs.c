/* test_convert_outputs.c — what one convert writes (issue 18 items 3-4),
 * through the program:
 *   - a file with two tests (written here: test 0 with 300 samples of "a",
 *     test 1 with 500 of "a" and 200 of "b", example-style RN_1/RN_2) gives
 *     a run store per test, named <stem>_T<id>, with those sample counts;
 *     `info` lists both tests; --test 1 converts only test 1 into RUNDIR;
 *     --test 5 (not in the file) is an error naming it, nothing written;
 *   - a failed --mat export (channels a.b and a_b collide once made
 *     MATLAB-safe) exits 1 and leaves nothing: no run store, no qa.json;
 *     the message names the requested folder, not the staging one;
 *   - the two-test file cut at a block boundary inside test 1 (test 0
 *     closed by the writer's empty blocks): exit 1, "truncated";
 *   - SoMat unit spellings (Second, knots, Meters, Degrees, logic). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/fsutil.h"
#include "snowride/json.h"
#include "snowride/runstore.h"
#include "snowride/sie_write.h"
#include "testlib.h"

static char tmp[512];

static int run_cmd(const char *args, char **out)
{
    char cmd[3000];
    snprintf(cmd, sizeof cmd, "'%s/snowride-ingest' %s", sr_test_bin_dir(), args);
    return sr_test_run(cmd, out);
}

static double samples(const char *rundir, const char *ch)
{
    char p[900];
    snprintf(p, sizeof p, "%s/run.json", rundir);
    cJSON *j = NULL;
    if (sr_json_read_file(p, &j, NULL) != SR_OK)
        return -1;
    double n = -1;
    const cJSON *c;
    cJSON_ArrayForEach(c, cJSON_GetObjectItem(j, "channels")) {
        if (!strcmp(sr_json_string_or(c, "name", ""), ch))
            n = sr_json_number_or(c, "samples", -1);
    }
    cJSON_Delete(j);
    return n;
}

static void add(sr_sie_writer *w, const char *name, int nsamp)
{
    sr_sie_channel_spec s = sr_sie_channel_spec_default();
    s.name = name;
    s.units = "V";
    s.rate = 100;
    s.type = SR_SIE_FLOAT32;
    int ch;
    sr_error err;
    sr_sie_writer_add_channel(w, &s, &ch, &err);
    for (int i = 0; i < nsamp; i++) {
        double v = (double)((i * 7919) % 113) / 113.0;
        sr_sie_writer_append(w, ch, &v, 1, &err);
    }
}

static void multi_test(void)
{
    char path[700], out[800], args[2400];
    snprintf(path, sizeof path, "%s/RN.sie", tmp);
    sr_sie_writer *w;
    sr_error err;
    SR_CHECK(sr_sie_writer_open(path, false, NULL, &w, &err) == SR_OK, "writer");
    sr_sie_writer_begin_test(w, "2026-01-20T10:00:00+0100", NULL, &err);
    add(w, "a", 300);
    sr_sie_writer_begin_test(w, "2026-01-20T10:05:00+0100", NULL, &err);
    add(w, "a", 500);
    add(w, "b", 200);
    SR_CHECK(sr_sie_writer_close(w, &err) == SR_OK, "two tests written");

    char *o = NULL;
    snprintf(args, sizeof args, "info '%s'", path);
    int rc = run_cmd(args, &o);
    SR_CHECK(rc == 0 && o && strstr(o, "2 tests") && strstr(o, "test 0") && strstr(o, "test 1"),
             "info lists both tests — %s", o ? o : "");
    free(o);

    snprintf(out, sizeof out, "%s/all", tmp);
    snprintf(args, sizeof args, "convert '%s' -o '%s'", path, out);
    rc = run_cmd(args, &o);
    SR_CHECK(rc == 0 && o && strstr(o, "2 run store(s)"), "convert: both tests (%d: %s)", rc,
             o ? o : "");
    free(o);
    /* -q: nothing on stdout or stderr when all goes well (issue 12) */
    snprintf(args, sizeof args, "convert '%s' -o '%s' -q --force 2>&1", path, out);
    rc = run_cmd(args, &o);
    SR_CHECK(rc == 0 && o && !o[0], "-q: silent (%d: \"%s\")", rc, o ? o : "");
    free(o);
    char r0[900], r1[900];
    snprintf(r0, sizeof r0, "%s/RN_T0", out);
    snprintf(r1, sizeof r1, "%s/RN_T1", out);
    SR_CHECK(samples(r0, "a") == 300 && samples(r1, "a") == 500 && samples(r1, "b") == 200 &&
                 samples(r0, "b") == -1,
             "RN_T0: a 300; RN_T1: a 500, b 200 (%g %g %g)", samples(r0, "a"), samples(r1, "a"),
             samples(r1, "b"));

    snprintf(out, sizeof out, "%s/one", tmp);
    snprintf(args, sizeof args, "convert '%s' -o '%s' -q --test 1", path, out);
    rc = run_cmd(args, &o);
    free(o);
    SR_CHECK(rc == 0 && samples(out, "a") == 500 && samples(out, "b") == 200,
             "--test 1: test 1 alone at RUNDIR");

    /* cut at a block boundary inside test 1: test 0's groups are closed by
     * empty blocks, so test 1's open group proves the truncation */
    {
        char *d = NULL;
        size_t n = 0, off = 0, cut = 0;
        sr_read_file(path, &d, &n, NULL);
        const unsigned char *u = (const unsigned char *)d;
        bool closed_seen = false;
        while (d && off + 20 <= n && !cut) {
            size_t size = (size_t)u[off] << 24 | (size_t)u[off + 1] << 16 |
                          (size_t)u[off + 2] << 8 | u[off + 3];
            unsigned grp = (unsigned)u[off + 4] << 24 | (unsigned)u[off + 5] << 16 |
                           (unsigned)u[off + 6] << 8 | u[off + 7];
            if (size < 20)
                break;
            if (grp >= 2 && size == 20)
                closed_seen = true;
            else if (closed_seen && grp >= 2)
                cut = off + size; /* after test 1's first data block */
            off += size;
        }
        char cp[800];
        snprintf(cp, sizeof cp, "%s/RN_cut.sie", tmp);
        FILE *f = fopen(cp, "wb");
        if (f && cut) {
            fwrite(d, 1, cut, f);
        }
        if (f)
            fclose(f);
        free(d);
        snprintf(out, sizeof out, "%s/cut", tmp);
        snprintf(args, sizeof args, "convert '%s' -o '%s' -q", cp, out);
        rc = run_cmd(args, &o);
        char place[900];
        snprintf(place, sizeof place, "%s:%zu:", cp, cut);
        SR_CHECK(cut && rc == 1 && o && strstr(o, place) && strstr(o, "truncated") &&
                     !sr_path_exists(out),
                 "cut at a block boundary inside test 1: exit 1 at the file's end (%s), nothing "
                 "written (%d: %s)", place, rc, o ? o : "");
        free(o);
    }

    snprintf(out, sizeof out, "%s/none", tmp);
    snprintf(args, sizeof args, "convert '%s' -o '%s' -q --test 5", path, out);
    rc = run_cmd(args, &o);
    SR_CHECK(rc == 1 && o && strstr(o, "no test 5") && !sr_path_exists(out),
             "--test 5: exit 1 naming it, nothing written (%d: %s)", rc, o ? o : "");
    free(o);
}

static void failed_export(void)
{
    char path[700], out[800], args[2400];
    snprintf(path, sizeof path, "%s/collide.csv", tmp);
    FILE *f = fopen(path, "w");
    fputs("time,a.b,a_b\n", f);
    for (int i = 0; i < 50; i++)
        fprintf(f, "%g,%d,%d\n", i * 0.01, i % 7, i % 5);
    fclose(f);
    snprintf(out, sizeof out, "%s/collide_run", tmp);
    snprintf(args, sizeof args, "convert '%s' -o '%s' -q --mat --csv", path, out);
    char *o = NULL;
    int rc = run_cmd(args, &o);
    SR_CHECK(rc == 1 && !sr_path_exists(out), "failed --mat: exit 1 and no run store (%d: %s)", rc,
             o ? o : "");
    char want[900];
    snprintf(want, sizeof want, "%s/collide.mat", out);
    SR_CHECK(o && strstr(o, want) && !strstr(o, ".tmp."),
             "the message names %s, not the staging folder — %s", want, o ? o : "");
    free(o);
    /* the same without --mat succeeds: the failure was the export's */
    snprintf(args, sizeof args, "convert '%s' -o '%s' -q --csv", path, out);
    rc = run_cmd(args, &o);
    free(o);
    SR_CHECK(rc == 0 && samples(out, "a.b") == 50, "without --mat: exit 0, 50 samples");
}

static const cJSON *channel(const cJSON *run, const char *name)
{
    const cJSON *c;
    cJSON_ArrayForEach(c, cJSON_GetObjectItem(run, "channels")) {
        if (!strcmp(sr_json_string_or(c, "name", ""), name))
            return c;
    }
    return NULL;
}

/* Units as SoMat writes them (issue 18 item 5 / issue 15): values after
 * conversion against factors written here (1 kn = 1852/3600 m/s). */
static void somat_units(void)
{
    char path[700], man[700], out[800], args[2400];
    snprintf(path, sizeof path, "%s/units.csv", tmp);
    FILE *f = fopen(path, "w");
    fputs("time [Second],speed_kn [knots],altitude [Meters],lat [Degrees],pitch [Degrees],"
          "dig [logic]\n", f);
    for (int i = 0; i < 400; i++)
        fprintf(f, "%g,%g,%g,%.7f,%g,%d\n", i * 0.01, 10.0 + 0.001 * i, 100.0 + 0.01 * i,
                46.5 + 1e-6 * i, 2.0, i >= 150 && i < 260);
    fclose(f);
    snprintf(man, sizeof man, "%s/units_manifest.json", tmp);
    f = fopen(man, "w");
    fputs("{\"channels\": {\"altitude\": {\"name\": \"X_gps\"}, "
          "\"speed_kn\": {\"name\": \"V_gps\", \"unit\": \"knots\"}}}\n", f);
    fclose(f);
    snprintf(out, sizeof out, "%s/units_run", tmp);
    snprintf(args, sizeof args, "convert '%s' -o '%s' -q --manifest '%s'", path, out, man);
    char *o = NULL;
    int rc = run_cmd(args, &o);
    SR_CHECK(rc == 0, "knots declarable, altitude [Meters] maps to X_gps (%d: %s)", rc,
             o ? o : "");
    free(o);
    char p[900];
    snprintf(p, sizeof p, "%s/run.json", out);
    cJSON *j = NULL;
    sr_json_read_file(p, &j, NULL);
    const cJSON *v = channel(j, "V_gps"), *x = channel(j, "X_gps"), *lat = channel(j, "lat");
    const cJSON *pitch = channel(j, "pitch"), *dig = channel(j, "dig");
    SR_CHECK(v && !strcmp(sr_json_string_or(v, "unit", ""), "m/s") && x &&
                 !strcmp(sr_json_string_or(x, "unit", ""), "m"),
             "speed in m/s, altitude in m");
    SR_CHECK(lat && !strcmp(sr_json_string_or(lat, "unit", ""), "deg") && pitch &&
                 !strcmp(sr_json_string_or(pitch, "unit", ""), "rad"),
             "latitude stays in degrees, another angle goes to rad");
    SR_CHECK(dig && !strcmp(sr_json_string_or(dig, "quantity", ""), "switch") &&
                 !strcmp(sr_json_string_or(sr_json_path(dig, "qa"), "status", ""), "ok"),
             "a logic channel is a switch and passes QA");
    cJSON_Delete(j);
    double *data = NULL;
    int64_t n = 0;
    if (sr_run_read_range(out, "V_gps", 0, 1e9, &data, &n, NULL, NULL) == SR_OK && n == 400)
        sr_check_rel("V_gps[100]", data[100], (10.0 + 0.1) * 1852.0 / 3600.0, 1e-12,
                     "10.1 kn = 10.1 * 1852/3600 m/s");
    else
        SR_CHECK(0, "V_gps readable");
    free(data);
    if (sr_run_read_range(out, "lat", 0, 1e9, &data, &n, NULL, NULL) == SR_OK && n == 400)
        sr_check_close("lat[399]", data[399], 46.5 + 399e-6, 1e-9, "degrees as written");
    free(data);
}

int main(void)
{
    sr_test_begin("ingest_convert_outputs");
    snprintf(tmp, sizeof tmp, "%s", sr_test_tmpdir());
    multi_test();
    failed_export();
    somat_units();
    return sr_test_end();
}
