/* Profile CSV: round trip, header entries, the constant-spacing check, and
 * bad input (non-increasing x, irregular spacing, non-numeric, too short)
 * with the line named; the `snowride profile` tool exits 1 on each; ERD
 * header after the LTPP example (REFERENCE.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/fsutil.h"
#include "snowride/profile.h"
#include "testlib.h"

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    fputs(text, f);
    fclose(f);
}

static void bad(const char *dir, const char *name, const char *text, const char *needle)
{
    char p[1200];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    write_text(p, text);
    sr_profile prof;
    sr_error err;
    sr_error_clear(&err);
    char buf[2048];
    sr_status s = sr_profile_read(p, &prof, &err);
    sr_error_format(&err, buf, sizeof buf);
    SR_CHECK(s == SR_E_FORMAT && strstr(buf, needle), "%s refused: '%s'", name, buf);
    const char *bin = sr_test_bin_dir();
    if (bin) {
        char cmd[2600], *out = NULL;
        snprintf(cmd, sizeof cmd, "%s/snowride profile %s", bin, p);
        int rc = sr_test_run(cmd, &out);
        SR_CHECK(rc == 1 && out && strstr(out, needle), "snowride profile %s exits %d: %s", name, rc, out ? out : "");
        free(out);
    }
}

int main(void)
{
    sr_test_begin("core_profile");
    const char *tmp = sr_test_tmpdir();
    sr_profile p;
    SR_CHECK(sr_profile_init(&p, 10.0, 0.05, 2001) == SR_OK, "init");
    for (size_t i = 0; i < p.n; i++)
        p.z[i] = 0.1 * sin(0.3 * (double)i) + 1e-4 * (double)i;
    sr_profile_set_meta(&p, "source", "synthetic");
    sr_profile_set_meta(&p, "drift", "survey (piecewise linear)");
    char path[1200];
    snprintf(path, sizeof path, "%s/seg2.csv", tmp);
    sr_error err;
    SR_CHECK(sr_profile_write(path, &p, false, &err) == SR_OK, "write");
    SR_CHECK(sr_profile_write(path, &p, false, &err) == SR_E_EXISTS, "no overwrite without --force");
    sr_profile q;
    SR_CHECK(sr_profile_read(path, &q, &err) == SR_OK, "read back");
    SR_CHECK(q.n == p.n && fabs(q.dx - 0.05) < 1e-12 && q.x0 == 10.0, "n %zu, dx %.15g, x0 %g", q.n, q.dx, q.x0);
    double worst = 0;
    for (size_t i = 0; i < p.n; i++)
        worst = fmax(worst, fabs(q.z[i] - p.z[i]));
    SR_CHECK(worst < 1e-10, "elevations round-trip to the printed 10 digits (max err %.2g m)", worst);
    SR_CHECK(sr_profile_get_meta(&q, "drift") && !strcmp(sr_profile_get_meta(&q, "drift"), "survey (piecewise linear)"),
             "header entries kept");
    sr_check_close("z at a node", sr_profile_z_at(&q, 10.0 + 0.05 * 7), q.z[7], 1e-15, "interpolation at a node");
    sr_check_close("z midway", sr_profile_z_at(&q, 10.0 + 0.05 * 7.5), 0.5 * (q.z[7] + q.z[8]), 1e-15, "linear");
    SR_CHECK(sr_profile_z_at(&q, -5) == q.z[0], "clamped before the start");
    sr_profile_free(&q);

    char erd[1200];
    snprintf(erd, sizeof erd, "%s/seg2.erd", tmp);
    SR_CHECK(sr_profile_write_erd(erd, &p, "segment 2", false, &err) == SR_OK, "ERD export");
    char *text = NULL;
    sr_read_file(erd, &text, NULL, NULL);
    SR_CHECK(text && !strncmp(text, "ERDFILEV2.00\n", 13) && strstr(text, "      1,   2001,") &&
                 strstr(text, "0.0500") && strstr(text, "\nEND\n"),
             "ERD header: channels 1, samples 2001, interval 0.05, END");
    free(text);
    sr_profile_free(&p);

    bad(tmp, "decreasing.csv", "x_m,z_m\n0,0\n0.05,0.1\n0.04,0.2\n", ":4: x must increase");
    bad(tmp, "repeated.csv", "# source: test\nx_m,z_m\n0,0\n0,0.1\n", ":4: x must increase");
    /* 0.16 after 0, 0.05, 0.10 is on a grid of 0.0517 printed to 0.01, but not
     * printed to 0.001 (issue 16: rounding is allowed, no more). */
    bad(tmp, "irregular.csv", "x_m,z_m\n0,0\n0.050,0\n0.100,0\n0.160,0\n", ":5: x 0.16 is off the uniform grid");
    bad(tmp, "text.csv", "x_m,z_m\n0,0\n0.05,abc\n", ":3: expected two finite numbers");
    bad(tmp, "short.csv", "x_m,z_m\n0,0\n", "at least two points");
    bad(tmp, "onefield.csv", "x_m,z_m\n0,0\n1\n", ":3: expected two finite numbers");
    bad(tmp, "zonly.csv", "z_m\n0\n1\n", "z only");
    return sr_test_end();
}
