/* test_strict_files.c — geometry and survey files are read strictly (issue
 * 15): an unknown JSON key, a non-string or unknown "kind", an impossible
 * value are errors naming the key; in a survey header a misspelt known key
 * or method is an error naming it, while free comment lines stay allowed.
 * The bad "kind" case is the former use-after-free (the message printed from
 * freed JSON; run this test under ASan to see it stay fixed). Verified
 * against the key lists of docs/reconstruct.md "Input files". */
#include <stdio.h>
#include <string.h>
#include "snowride/fsutil.h"
#include "snowride/imu_geometry.h"
#include "snowride/survey.h"
#include "testlib.h"

static char dir[1024];

static void put(const char *name, const char *text, char *path, size_t size)
{
    snprintf(path, size, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

static void geom_case(const char *what, const char *json, sr_status want, const char *needle)
{
    char path[2048];
    put("g.json", json, path, sizeof path);
    sr_imu_geometry g;
    sr_error err;
    sr_error_clear(&err);
    sr_status st = sr_imu_geometry_read(path, &g, &err);
    SR_CHECK(st == want, "geometry %s: status %s (want %s; %s)", what, sr_strerror(st),
             sr_strerror(want), err.what);
    if (needle)
        SR_CHECK(strstr(err.what, needle) != NULL, "geometry %s: \"%s\" names \"%s\"", what,
                 err.what, needle);
}

static void survey_case(const char *what, const char *header, sr_status want, const char *needle)
{
    char path[2048], text[2048];
    snprintf(text, sizeof text, "# snowride survey\n%sx_m,z_m\n0,0\n10,-0.1\n", header);
    put("s.csv", text, path, sizeof path);
    sr_survey sv;
    sr_error err;
    sr_error_clear(&err);
    sr_status st = sr_survey_read(path, &sv, &err);
    SR_CHECK(st == want, "survey %s: status %s (want %s; %s)", what, sr_strerror(st),
             sr_strerror(want), err.what);
    if (needle)
        SR_CHECK(strstr(err.what, needle) != NULL, "survey %s: \"%s\" names \"%s\"", what,
                 err.what, needle);
    if (st == SR_OK) {
        SR_CHECK(sv.n == 2, "survey %s: two points", what);
        sr_survey_free(&sv);
    }
}

int main(void)
{
    sr_test_begin("reconstruct_strict_files");
    snprintf(dir, sizeof dir, "%s", sr_test_tmpdir());
    geom_case("good", "{\"kind\": \"ski\", \"ref_height_m\": 0.1, \"ski_length_m\": 1.1}", SR_OK,
              NULL);
    geom_case("typo ref_height", "{\"kind\": \"ski\", \"ref_height\": 0.12}", SR_E_FORMAT,
              "ref_height");
    geom_case("kind sky (former use-after-free)", "{\"kind\": \"sky\"}", SR_E_FORMAT, "sky");
    geom_case("kind not a string", "{\"kind\": 3}", SR_E_FORMAT, "kind");
    geom_case("negative height", "{\"ref_height_m\": -0.1}", SR_E_RANGE, "ref_height_m");
    geom_case("ski keys on a frame", "{\"kind\": \"frame\", \"ski_length_m\": 1.1}", SR_E_FORMAT,
              "ski_length_m");
    geom_case("pivot beyond the ski", "{\"ski_length_m\": 1.0, \"pivot_from_tail_m\": 1.2}",
              SR_E_RANGE, "pivot_from_tail_m");

    survey_case("good", "# method: water-level\n# sigma_m: 0.001\n", SR_OK, NULL);
    survey_case("free comments", "# levelled by: A. Smith\n# note: wind 5 m/s\n# 2004-02-11\n",
                SR_OK, NULL);
    survey_case("sigma for sigma_m", "# sigma: 0.001\n", SR_E_FORMAT, "sigma_m");
    survey_case("segment_lenght_m", "# segment_lenght_m: 130\n", SR_E_FORMAT, "segment_length_m");
    survey_case("inclination_start", "# inclination_start: 1.2\n", SR_E_FORMAT,
                "inclination_start_deg");
    survey_case("method water-levle", "# method: water-levle\n", SR_E_FORMAT, "water-levle");
    survey_case("negative sigma", "# sigma_m: -0.001\n", SR_E_RANGE, "sigma_m");
    survey_case("inclination 120 deg", "# inclination_end_deg: 120\n", SR_E_RANGE,
                "inclination_end_deg");
    return sr_test_end();
}
