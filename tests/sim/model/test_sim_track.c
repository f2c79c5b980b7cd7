/* test_sim_track — the track driver (driver_track.c, issue 13): a vehicle
 * driven by a PD controller on position and speed follows a distance-time
 * history it did not make.
 *   1. the reference: sr_drive_track_ref against piecewise-linear values
 *      written anew here (hand arithmetic), held at the ends; the table
 *      checks reject what they must.
 *   2. the "field" runs are made by another driver: a torque table (rest,
 *      launch, cruise, braking to a stop) replayed on a vehicle that
 *      differs from the default as the test day's truth vehicle does
 *      (centre spring x2, front springs x0.75, traction x0.8) over a
 *      medium-roughness trail of eq. 2.1 (Table 2.5's mean curve), three
 *      trail seeds and three torque levels, top speeds within the test
 *      day's 7-22 m/s (above that, braking from 28 m/s locks the track and
 *      no driver can follow a vehicle with other grip: a physical limit,
 *      not the controller's). The default vehicle then follows
 *      each field run's Xg(t) with the default gains. Asserted, median and
 *      worst over the 9 cases: end distance within 1 % (issue 13's null-test
 *      tolerance), rms position error below 0.25 m and the median speed over
 *      the moving part within 2 %; the worst case is printed.
 *   3. sr_sim_trim_at_distance cuts every channel at the first sample past
 *      the distance. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include "snowride/sim.h"
#include "testlib.h"
#include "sim_trail.h"

static void test_reference(void)
{
    const double t[] = {0.0, 1.0, 3.0}, x[] = {10.0, 12.0, 18.0}, v[] = {1.0, 2.0, 4.0};
    sr_drive d;
    memset(&d, 0, sizeof d);
    sr_drive_track_init(&d, t, x, NULL, 3);
    double xr, vr;
    sr_drive_track_ref(&d, 0.5, &xr, &vr);
    sr_check_close("x_ref(0.5), slope table", xr, 1.0, 1e-12, "10 + 0.5*2 - 10");
    sr_check_close("v_ref(0.5), slope table", vr, 2.0, 1e-12, "(12-10)/1");
    sr_drive_track_ref(&d, 2.0, &xr, &vr);
    sr_check_close("x_ref(2)", xr, 5.0, 1e-12, "12 + 0.5*6 - 10");
    sr_check_close("v_ref(2)", vr, 3.0, 1e-12, "(18-12)/2");
    sr_drive_track_ref(&d, 9.0, &xr, &vr);
    sr_check_close("x_ref after the end", xr, 8.0, 1e-12, "held at 18 - 10");
    sr_check_close("v_ref after the end", vr, 0.0, 0.0, "stand still");
    d.track_v = v;
    sr_drive_track_ref(&d, 2.0, &xr, &vr);
    sr_check_close("v_ref(2), speed table", vr, 3.0, 1e-12, "2 + 0.5*(4-2)");
    SR_CHECK(d.kp == SR_TRACK_KP_DEFAULT && d.kd == SR_TRACK_KD_DEFAULT, "default gains set");
    sr_error err;
    sr_error_clear(&err);
    SR_CHECK(sr_drive_track_check(&d, &err) == SR_OK, "a good table passes");
    const double tbad[] = {0.0, 1.0, 1.0};
    d.track_t = tbad;
    SR_CHECK(sr_drive_track_check(&d, &err) == SR_E_INVALID, "equal times refused (%s)", err.what);
    d.track_t = t;
    d.track_n = 1;
    SR_CHECK(sr_drive_track_check(&d, &err) == SR_E_RANGE, "one sample refused (%s)", err.what);
}

static sr_status set_truth(sr_vehicle *v, sr_error *err)
{
    static const char *set[] = {"centre.spring.scale=2", "front.spring.scale=0.75",
                                "traction.scale=0.8"};
    for (size_t i = 0; i < 3; i++) {
        sr_status st = sr_vehicle_apply_override(v, set[i], err);
        if (st)
            return st;
    }
    return SR_OK;
}

/* A field run: the truth vehicle from rest under a torque table. */
static sr_status field_run(const sr_vehicle *truth, const sr_profile *p, double tau_cruise,
                           sr_run *out, sr_error *err)
{
    const double t[] = {0.0, 2.0, 2.1, 4.5, 5.0, 9.0, 9.1, 14.0};
    const double q[] = {0.0, 0.0, 200.0, 200.0, tau_cruise, tau_cruise, -200.0, -200.0};
    sr_sim_config c;
    sr_sim_config_init(&c);
    c.ground.profile = p;
    c.drive.mode = SR_DRIVE_TORQUE_TABLE;
    c.drive.table_t = t;
    c.drive.table_tau = q;
    c.drive.table_n = 8;
    c.drive.tau_min = -400;
    c.duration = 14.0;
    c.v0 = 0.0;
    sr_sim *s = NULL;
    sr_status st = sr_sim_new(truth, &c, &s, err);
    if (!st)
        st = sr_sim_run(s, NULL, out, NULL, err);
    sr_sim_free(s);
    return st;
}

typedef struct track_result {
    double end_rel, x_rms, v_rel;
} track_result;

static sr_status follow(const sr_vehicle *v, const sr_profile *p, const sr_run *field,
                        track_result *res, sr_error *err)
{
    double *t, *x, *vv;
    size_t n;
    sr_status st = sr_sim_track_from_run(field, "field", &t, &x, &vv, &n, err);
    if (st)
        return st;
    sr_sim_config c;
    sr_sim_config_init(&c);
    c.ground.profile = p;
    sr_drive_track_init(&c.drive, t, x, vv, n);
    c.duration = t[n - 1];
    c.v0 = 0.0;
    sr_sim *s = NULL;
    sr_run *r = sr_run_new("track");
    st = sr_sim_new(v, &c, &s, err);
    if (!st)
        st = sr_sim_run(s, NULL, r, NULL, err);
    if (!st) {
        const sr_channel *xs = sr_run_find(r, "Xg"), *xf = sr_run_find(field, "Xg");
        size_t m = (size_t)(xs->n < xf->n ? xs->n : xf->n);
        double se = 0, dsim = xs->data[m - 1] - xs->data[0], dfield = xf->data[m - 1] - xf->data[0];
        double *vs = malloc(m * sizeof *vs), *vf = malloc(m * sizeof *vf);
        size_t k = 0;
        for (size_t i = 0; i < m; i++) {
            double e = (xs->data[i] - xs->data[0]) - (xf->data[i] - xf->data[0]);
            se += e * e;
            /* speeds over 0.1 s where the field run moves faster than 1 m/s */
            if (i >= 25 && i + 25 < m) {
                double sf = (xf->data[i + 25] - xf->data[i - 25]) / 0.1;
                if (sf > 1.0) {
                    vf[k] = sf;
                    vs[k++] = (xs->data[i + 25] - xs->data[i - 25]) / 0.1;
                }
            }
        }
        gsl_sort(vs, 1, k);
        gsl_sort(vf, 1, k);
        res->end_rel = dsim / dfield - 1.0;
        res->x_rms = sqrt(se / (double)m);
        res->v_rel = k ? gsl_stats_median_from_sorted_data(vs, 1, k) /
                             gsl_stats_median_from_sorted_data(vf, 1, k) - 1.0
                       : NAN;
        free(vs);
        free(vf);
    }
    sr_sim_free(s);
    sr_run_free(r);
    free(t);
    free(x);
    free(vv);
    return st;
}

static void test_following(void)
{
    sr_error err;
    sr_error_clear(&err);
    sr_vehicle *def = NULL, *truth = NULL;
    SR_CHECK(sr_vehicle_load_default(&def, &err) == SR_OK, "default vehicle (%s)", err.what);
    if (!def)
        return;
    truth = sr_vehicle_copy(def);
    SR_CHECK(set_truth(truth, &err) == SR_OK, "truth overrides (%s)", err.what);
    double end[9], xr[9], vr[9];
    int nc = 0;
    const double cruise[] = {40.0, 80.0, 120.0};
    for (int seed = 1; seed <= 3; seed++)
        for (int c = 0; c < 3; c++) {
            sr_profile p;
            memset(&p, 0, sizeof p);
            if (sim_trail_medium(&p, 220.0, 10.0, (uint64_t)seed, &err)) {
                SR_CHECK(false, "trail (%s)", err.what);
                continue;
            }
            sr_run *f = sr_run_new("field");
            track_result res = {NAN, NAN, NAN};
            sr_status st = field_run(truth, &p, cruise[c], f, &err);
            if (!st)
                st = follow(def, &p, f, &res, &err);
            SR_CHECK(st == SR_OK, "seed %d, cruise %g N m: runs (%s)", seed, cruise[c], err.what);
            if (!st) {
                printf("  seed %d cruise %3.0f N m: end distance %+.3f %%, rms X error %.3f m, "
                       "median speed %+.3f %%\n",
                       seed, cruise[c], 100 * res.end_rel, res.x_rms, 100 * res.v_rel);
                end[nc] = fabs(res.end_rel);
                xr[nc] = res.x_rms;
                vr[nc++] = fabs(res.v_rel);
            }
            sr_run_free(f);
            sr_profile_free(&p);
        }
    if (nc == 9) {
        gsl_sort(end, 1, 9);
        gsl_sort(xr, 1, 9);
        gsl_sort(vr, 1, 9);
        printf("  median/worst: end %.3f/%.3f %%, rms X %.3f/%.3f m, speed %.3f/%.3f %%\n",
               100 * end[4], 100 * end[8], xr[4], xr[8], 100 * vr[4], 100 * vr[8]);
        SR_CHECK(end[8] < 0.01, "end distance within 1 %% in every case (worst %.3f %%)", 100 * end[8]);
        SR_CHECK(xr[8] < 0.25, "rms position error < 0.25 m (worst %.3f m)", xr[8]);
        SR_CHECK(vr[8] < 0.02, "median speed within 2 %% (worst %.3f %%)", 100 * vr[8]);
    }
    sr_vehicle_free(def);
    sr_vehicle_free(truth);
}

static void test_trim(void)
{
    sr_run *r = sr_run_new("trim");
    sr_error err;
    double *x = malloc(101 * sizeof *x), *y = malloc(21 * sizeof *y);
    for (int i = 0; i <= 100; i++)
        x[i] = 5.0 + 0.1 * i; /* 100 Hz, 10 m/s */
    for (int i = 0; i <= 20; i++)
        y[i] = i;
    sr_run_adopt_channel(r, "Xg", "displacement", "m", 100.0, 0.0, x, 101, NULL, &err);
    sr_run_adopt_channel(r, "Dcs", "displacement", "m", 20.0, 0.0, y, 21, NULL, &err);
    sr_sim_trim_at_distance(r, 3.95);
    const sr_channel *a = sr_run_find(r, "Xg"), *b = sr_run_find(r, "Dcs");
    SR_CHECK(a->n == 41, "Xg cut at the first sample reaching 4 m (n %lld, want 41)", (long long)a->n);
    SR_CHECK(b->n == 9, "a 20 Hz channel cut at the same time, 0.4 s (n %lld, want 9)", (long long)b->n);
    sr_check_close("run distance", sr_sim_run_distance(r), 4.0, 1e-9, "Xg end less start");
    sr_run_free(r);
}

int main(void)
{
    sr_test_begin("sim_track");
    test_reference();
    test_trim();
    test_following();
    return sr_test_end();
}
