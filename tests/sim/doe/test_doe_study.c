/* test_doe_study.c — the study machinery without the vehicle: the thread
 * pool (results identical to a serial evaluation, a failed point reported
 * while the others complete), design.csv round trip, the analysis with a
 * failed run, model.json and report.html with inline SVG figures. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe_io.h"
#include "snowride/fsutil.h"
#include "snowride/json.h"
#include "testlib.h"

#define FAILING_RUN 5

/* A smooth synthetic response of the natural values; run FAILING_RUN fails. */
static sr_status synthetic(void *ctx, size_t index, const double *x, double *y, sr_error *err)
{
    (void)ctx;
    if (index == FAILING_RUN)
        return sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1, "synthetic divergence at t = 1.5 s");
    *y = 4.0 + 2.0 * x[2] - 1.0 * x[8] + 0.5 * x[7] + 0.1 * x[2] * x[8];
    return SR_OK;
}

int main(void)
{
    sr_test_begin("doe_study");
    sr_error e;
    sr_doe_factors fs = {0};
    const char *names[] = {"a", "Ks", "Ds", "Kf", "Df", "Kct", "Dct", "Kr", "Dr"};
    for (size_t j = 0; j < 9; j++) {
        char path[32];
        snprintf(path, sizeof path, "p.%s", names[j]);
        sr_doe_factors_add(&fs, names[j], path, j == 0 ? 0.956 : 0.8, j == 0 ? 1.168 : 1.2, &e);
    }
    const char *gens[] = {"ABCD", "ACEF", "CDEF"};
    sr_doe_design d;
    sr_doe_fractional(9, 3, gens, &d, &e);
    sr_doe_outcome par[64], ser[64];
    size_t nf_par = 0, nf_ser = 0;
    SR_CHECK(sr_doe_run(&d, &fs, synthetic, NULL, 2, par, &nf_par, &e) == SR_OK, "2 threads");
    SR_CHECK(sr_doe_run(&d, &fs, synthetic, NULL, 1, ser, &nf_ser, &e) == SR_OK, "1 thread");
    int diff = 0;
    for (size_t i = 0; i < 64; i++)
        diff += i != FAILING_RUN && par[i].y != ser[i].y;
    SR_CHECK(diff == 0, "parallel responses identical to serial (%d differ)", diff);
    SR_CHECK(nf_par == 1 && par[FAILING_RUN].status == SR_E_NUMERIC &&
                 isnan(par[FAILING_RUN].y) && strstr(par[FAILING_RUN].message, "divergence"),
             "the failed point is reported with its message, the other 63 completed");
    double y[64];
    for (size_t i = 0; i < 64; i++)
        y[i] = par[i].y;

    sr_doe_analysis a;
    memset(&a, 0, sizeof a);
    SR_CHECK(sr_doe_analyse(&fs, &d, y, SR_DOE_LINEAR, "rms Azb", &a, &e) == SR_OK,
             "analysis with one failed run");
    SR_CHECK(a.nfailed == 1 && a.linear.n == 63 && !a.has_effects,
             "63 observations fitted; contrasts need every run (got n %zu)", a.linear.n);
    SR_CHECK(a.key == 2, "key factor of the descent is Ds (got %s)", fs.f[a.key].name);
    sr_check_close("Ds coded coefficient", a.linear.b[3], 2.0 * 0.2 + 0.1 * 0.2 * 1.0, 0.05,
                   "2 per unit x half-range, plus the interaction at Dr's centre; aliasing of "
                   "the 2FI with the missing run leaves a small bias");

    const char *dir = sr_test_tmpdir();
    char path[1024];
    sr_path_join(path, sizeof path, dir, "design.csv");
    SR_CHECK(sr_doe_design_write(path, &fs, &d, false, &e) == SR_OK, "design.csv written");
    SR_CHECK(sr_doe_design_write(path, &fs, &d, false, &e) == SR_E_EXISTS,
             "no overwrite without --force");
    sr_doe_factors fs2;
    sr_doe_design d2;
    SR_CHECK(sr_doe_design_read(path, &fs2, &d2, &e) == SR_OK, "design.csv read back");
    SR_CHECK(d2.n == 64 && d2.k == 9 && d2.p == 3 && !memcmp(d2.x, d.x, sizeof(double) * 64 * 9) &&
                 !memcmp(d2.gen, d.gen, 3 * sizeof *d.gen) && fs2.f[8].high == 1.2 &&
                 !strcmp(fs2.f[2].path, "p.Ds"),
             "round trip: matrix, generators and factors identical");
    sr_doe_design_free(&d2);

    cJSON *j = sr_doe_analysis_json(&a);
    const cJSON *res = sr_json_path(j, "design.resolution");
    SR_CHECK(res && cJSON_IsNumber(res) && res->valuedouble == 4, "model.json: resolution 4");
    const cJSON *first = sr_json_path(j, "ranking_table_5_2.1.by_p_value");
    SR_CHECK(first && cJSON_IsString(first) && !strcmp(first->valuestring, "Ds"),
             "model.json: Ds ranks first among the factors by P-value (got %s)",
             first && cJSON_IsString(first) ? first->valuestring : "?");
    cJSON_Delete(j);

    sr_path_join(path, sizeof path, dir, "report.html");
    a.out = par;
    SR_CHECK(sr_doe_report_write(path, &a, "test study", NULL, false, &e) == SR_OK,
             "report.html written");
    char *html = NULL;
    size_t size = 0;
    sr_read_file(path, &html, &size, &e);
    size_t nsvg = 0;
    for (const char *p = html; p && (p = strstr(p, "<svg")); p++)
        nsvg++;
    SR_CHECK(nsvg == 2, "main effects and contour inline as SVG (got %zu; no half-normal plot "
                        "with a failed run)", nsvg);
    SR_CHECK(html && strstr(html, "Table 5.2") && strstr(html, "Table 5.4"),
             "report has the ranking and increment tables");
    SR_CHECK(html && strstr(html, "Failed runs") && strstr(html, "synthetic divergence"),
             "report lists the failed run with its message");
    SR_CHECK(html && strstr(html, "D = AHJ"), "report gives the main effects' aliases (D = AHJ)");
    free(html);
    sr_doe_analysis_free(&a);

    /* With every run: the half-normal plot appears too. */
    for (size_t i = 0; i < 64; i++)
        if (!isfinite(y[i]))
            y[i] = 4.0;
    memset(&a, 0, sizeof a);
    sr_doe_analyse(&fs, &d, y, SR_DOE_2FI, "rms Azb", &a, &e);
    SR_CHECK(a.has_effects && a.neffects == 63, "63 effects with every run");
    sr_path_join(path, sizeof path, dir, "report2.html");
    sr_doe_report_write(path, &a, "test study", NULL, false, &e);
    sr_read_file(path, &html, &size, &e);
    nsvg = 0;
    for (const char *p = html; p && (p = strstr(p, "<svg")); p++)
        nsvg++;
    SR_CHECK(nsvg == 3, "half-normal, main effects and contour (got %zu)", nsvg);
    free(html);
    sr_doe_analysis_free(&a);
    sr_doe_design_free(&d);
    return sr_test_end();
}
