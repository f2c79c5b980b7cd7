/* test_profile_formats.c — profile files as users have them (issue 16):
 * x rounded to its printed precision (a 1 ft grid printed to the mm, a
 * 1/3 m grid to 0.1 mm, a 0.25 m road profile), whitespace/tab/semicolon
 * columns with comment and header lines, units from the column header,
 * z-only files with a given spacing, ERD files (what sr_profile_write_erd
 * writes, and a 3-channel LTPP-style file with SCALEFAC), and the bad
 * inputs each named by line. Verified against the grids and values the
 * fixtures were printed from (closed forms in this file). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/profile.h"
#include "testlib.h"

static char dir[1024];

static const char *put(const char *name, const char *text)
{
    static char p[1200];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "w");
    fputs(text, f);
    fclose(f);
    return p;
}

/* A grid i*step printed with `dec` decimals, z = 1e-3*sin(i/7) printed %.6f. */
static char *rounded_grid(double step, int dec, size_t n, const char *sep, const char *head)
{
    size_t cap = n * 48 + 256, len = 0;
    char *t = malloc(cap);
    len += (size_t)snprintf(t + len, cap - len, "%s", head);
    for (size_t i = 0; i < n; i++)
        len += (size_t)snprintf(t + len, cap - len, "%.*f%s%.6f\n", dec, step * (double)i, sep,
                                1e-3 * sin((double)i / 7.0));
    return t;
}

static void check_grid(const char *name, double step, int dec, const char *sep, const char *head,
                       double xscale, double zscale)
{
    size_t n = 3000;
    char *t = rounded_grid(step, dec, n, sep, head);
    const char *p = put(name, t);
    free(t);
    sr_profile q;
    sr_error err;
    sr_error_clear(&err);
    sr_status s = sr_profile_read(p, &q, &err);
    SR_CHECK(s == SR_OK, "%s read (%s)", name, err.what);
    if (s != SR_OK)
        return;
    double half = 0.5 * pow(10.0, -dec);
    SR_CHECK(q.n == n, "%s: %zu points", name, q.n);
    SR_CHECK(fabs(q.dx / xscale - step) <= 2 * half / (double)(n - 1) + 1e-12,
             "%s: dx %.12g within the rounding of the span of %.12g", name, q.dx / xscale, step);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++)
        worst = fmax(worst, fabs(q.z[i] / zscale - 1e-3 * sin((double)i / 7.0)));
    SR_CHECK(worst <= 5e-7 + 1e-15, "%s: z as printed (worst %.2g)", name, worst);
    sr_profile_free(&q);
}

static void bad(const char *name, const char *text, const sr_profile_read_opts *o, const char *needle)
{
    const char *p = put(name, text);
    sr_profile q;
    sr_error err;
    sr_error_clear(&err);
    char buf[2048];
    sr_status s = sr_profile_read_ex(p, o, &q, &err);
    sr_error_format(&err, buf, sizeof buf);
    SR_CHECK(s != SR_OK && strstr(buf, needle), "%s refused: '%s'", name, buf);
    if (s == SR_OK)
        sr_profile_free(&q);
}

static void erd_cases(void)
{
    /* Round trip of our own export: z in mm with 4 decimals. */
    sr_profile p;
    SR_CHECK(sr_profile_init(&p, 0.0, 0.05, 1001) == SR_OK, "init");
    for (size_t i = 0; i < p.n; i++)
        p.z[i] = 0.02 * sin(0.01 * (double)i);
    char path[1200];
    snprintf(path, sizeof path, "%s/own.erd", dir);
    sr_error err;
    sr_error_clear(&err);
    SR_CHECK(sr_profile_write_erd(path, &p, "own", false, &err) == SR_OK, "ERD written");
    sr_profile q;
    SR_CHECK(sr_profile_read(path, &q, &err) == SR_OK, "ERD read back (%s)", err.what);
    double worst = 0.0;
    for (size_t i = 0; i < p.n && q.z; i++)
        worst = fmax(worst, fabs(q.z[i] - p.z[i]));
    SR_CHECK(q.n == p.n && fabs(q.dx - 0.05) < 1e-12 && worst <= 0.5e-7 + 1e-15,
             "ERD round trip: n %zu, dx %g, worst %.2g m (4 decimals of mm)", q.n, q.dx, worst);
    sr_profile_free(&q);
    sr_profile_free(&p);

    /* A road profiler's file after the LTPP header of REFERENCE.md: three
     * channels, interval 0.0250 m, SCALEFAC, one sample per row. */
    char t[8192];
    size_t len = (size_t)snprintf(t, sizeof t,
                                  "ERDFILEV2.00\n      3,    100,     -1,      1,      5,       "
                                  "0.0250,     -1,\nTITLE   LTPP SPS Section 06B410SF: Run 1\n"
                                  "UNITSNAMmm      in      mm\nXUNITS  m\nSCALEFAC1.0 0.5 1.0\n"
                                  "DATE    11/Apr/1997\n\nEND\n");
    for (int i = 0; i < 100; i++)
        len += (size_t)snprintf(t + len, sizeof t - len, "%d, %d, %d\n", i, 2 * i, -i);
    const char *lt = put("ltpp.erd", t);
    sr_profile_read_opts o;
    sr_profile_read_opts_default(&o);
    o.erd_channel = 2;
    SR_CHECK(sr_profile_read_ex(lt, &o, &q, &err) == SR_OK, "LTPP ERD read (%s)", err.what);
    /* channel 2: value 2i, SCALEFAC 0.5, inches: i*0.0254 m */
    SR_CHECK(q.n == 100 && fabs(q.dx - 0.025) < 1e-15 && fabs(q.z[10] - 10 * 0.0254) < 1e-12,
             "channel 2 in metres: n %zu dx %g z[10] %.9g", q.n, q.dx, q.n ? q.z[10] : NAN);
    SR_CHECK(sr_profile_get_meta(&q, "title") && strstr(sr_profile_get_meta(&q, "title"), "06B410SF"),
             "ERD TITLE kept");
    sr_profile_free(&q);
    o.erd_channel = 4;
    bad("ch4.erd", t, &o, "channel 4 asked");
    bad("noend.erd", "ERDFILEV2.00\n1,3,-1,1,5,0.1,-1,\nTITLE x\n1\n2\n3\n", NULL, "no END");
    bad("count.erd", "ERDFILEV2.00\n1,3,-1,1,5,0.1,-1,\nEND\n1\n2\n", NULL, "header says 3 samples");
    bad("bin.erd", "ERDFILEV2.00\n1,3,-1,1,5,0.1,-1,\nEND\n", NULL, "binary data in a .bin");
    bad("nanerd.erd", "ERDFILEV2.00\n1,3,-1,1,5,0.1,-1,\nEND\n1\nnan\n3\n", NULL, ":5: ERD data");
}

int main(void)
{
    sr_test_begin("core_profile_formats");
    snprintf(dir, sizeof dir, "%s", sr_test_tmpdir());
    /* 1 ft to the mm: spacings 0.304/0.305 alternate (the refusal). */
    check_grid("foot.csv", 0.3048, 3, ",", "x_m,z_m\n", 1.0, 1.0);
    /* 1/3 m to 0.1 mm. */
    check_grid("third.csv", 1.0 / 3.0, 4, ",", "x_m,z_m\n", 1.0, 1.0);
    /* A public-style 0.25 m road profile: two blank-separated columns, comments, headers. */
    check_grid("road.txt", 0.25, 2, "   ", "% road profile, left wheel path\n# exported 2019\n"
               "Distance Elevation\n", 1.0, 1.0);
    check_grid("tabs.txt", 0.05, 2, "\t", "", 1.0, 1.0);
    check_grid("semi.csv", 0.05, 2, ";", "x;z\n", 1.0, 1.0);
    /* Units from the column header: feet and inches. */
    check_grid("feet.csv", 0.5, 1, ",", "Distance (ft),Elevation (in)\n", 0.3048, 0.0254);
    check_grid("mm.csv", 0.05, 2, ",", "x_m,z_mm\n", 1.0, 1e-3);

    /* z only: with --dx, or the header's spacing_m. */
    sr_profile_read_opts o;
    sr_profile_read_opts_default(&o);
    o.dx = 0.1;
    sr_profile q;
    sr_error err;
    sr_error_clear(&err);
    const char *zp = put("z.txt", "# elevations only\nz_m\n0.001\n0.002\n0.003\n0.004\n");
    SR_CHECK(sr_profile_read_ex(zp, &o, &q, &err) == SR_OK && q.n == 4 && q.dx == 0.1 &&
                 q.z[3] == 0.004, "z only with --dx 0.1 (%s)", err.what);
    sr_profile_free(&q);
    zp = put("z2.txt", "# spacing_m: 0.25\n1\n2\n3\n");
    SR_CHECK(sr_profile_read(zp, &q, &err) == SR_OK && q.n == 3 && q.dx == 0.25,
             "z only with the header's spacing_m (%s)", err.what);
    sr_profile_free(&q);
    bad("xdx.csv", "x,z\n0,1\n1,2\n", &o, "--dx is for files holding z only");

    /* Non-uniform beyond rounding, NaN, empty, three columns: named by line. */
    bad("offgrid.csv", "x,z\n0.000,0\n0.305,0\n0.610,0\n0.917,0\n", NULL, ":5: x 0.917 is off the uniform grid");
    bad("nan.csv", "x,z\n0,0\n0.05,nan\n", NULL, ":3: expected two finite numbers");
    bad("empty.csv", "", NULL, "at least two points");
    bad("three.csv", "x y z\n0 1 2\n1 2 3\n", NULL, ":2: expected one or two finite numbers");
    bad("late.csv", "x,z\n0,0\n1,1\ntrailer\n", NULL, ":4: expected two finite numbers");
    erd_cases();
    return sr_test_end();
}
