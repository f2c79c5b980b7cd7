/* test_report_chromium.c — the report opens in a browser (issue 8): a
 * comparison of three series is written by snowride-validate and its pages
 * (index.html, runs/C2P3.html: issue 13) loaded in headless Chromium; every
 * announced figure must be in the rendered DOM with its SVG, and the
 * console must stay silent. Skips (77) with a
 * message where Chromium is absent. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chromium_check.h"
#include "snowride/runstore.h"
#include "synth_run.h"
#include "testlib.h"

int main(void)
{
    sr_test_begin("report_chromium");
    const char *bin = sr_test_bin_dir();
    if (!bin)
        sr_test_skip("SNOWRIDE_BIN_DIR unset (run under ctest)");
    const char *tmp = sr_test_tmpdir();
    char f[1024], s1[1024], s2[1024], out[1024], cmd[8192], html[1100];
    snprintf(f, sizeof f, "%s/C2P3", tmp);
    snprintf(s1, sizeof s1, "%s/sim_orig", tmp);
    snprintf(s2, sizeof s2, "%s/sim_lp", tmp);
    snprintf(out, sizeof out, "%s/report", tmp);
    sr_run *a = synth_run("C2P3", 0, 1, true), *b = synth_run("orig", 0.2, 1.1, true),
           *c = synth_run("lp", 0.4, 0.9, false);
    SR_CHECK(sr_run_write(a, f, false, NULL) == SR_OK && sr_run_write(b, s1, false, NULL) == SR_OK &&
                 sr_run_write(c, s2, false, NULL) == SR_OK,
             "write three run stores");
    sr_run_free(a);
    sr_run_free(b);
    sr_run_free(c);
    snprintf(cmd, sizeof cmd, "%s/snowride-validate %s %s %s --labels Field,Sim_orig,Sim_LP -o %s",
             bin, f, s1, s2, out);
    char *log = NULL;
    int rc = sr_test_run(cmd, &log);
    SR_CHECK(rc == 0, "snowride-validate exits 0 (%d) %s", rc, log ? log : "");
    free(log);
    /* the main page holds the summary; the run's figures are on its page */
    snprintf(html, sizeof html, "%s/index.html", out);
    char why[512];
    size_t figs = 0;
    int r = chromium_check_report(html, &figs, why, sizeof why);
    if (r == 77)
        sr_test_skip("%s: cannot open the report in a browser", why);
    SR_CHECK(r == 0, "main page renders in Chromium: %s", why);
    snprintf(html, sizeof html, "%s/runs/C2P3.html", out);
    r = chromium_check_report(html, &figs, why, sizeof why);
    SR_CHECK(r == 0, "run page renders in Chromium: %s", why);
    /* 6 channels compared -> 6 overlays, 2 PSDs (Azl, Axl), 2 velocity
     * histograms (Dcs, Dp), 1 ratio chart, and the seed's Fig. 4.5 distance
     * against time and Fig. 4.9 velocities of Dcs and Dp (no Zg, phi_c,
     * Dll or Dlr in these runs: no further Fig. 4.5/4.6/4.9 panels) */
    SR_CHECK(figs == 14, "14 figures expected, %zu rendered", figs);
    return sr_test_end();
}
