/* test_profile.c — the trail rebuild (seed §2.5.1 steps 1-7) against the
 * forward model of profiling (fixtures/profiling.h), in memory: a forward
 * model that shares no code with the rebuild (ski bridging by a convex hull,
 * analytic kinematics, the logger's filter and 12-bit ADC), at the
 * datasheet error levels of issue 15 (no dither, biases and scale errors
 * drawn per seed), 1 s rests, a water-level survey every 10 m with 1 mm
 * readings, 10 noise seeds per figure, asserting the median and the worst.
 *
 * The truth is the profile the ski traces (the running surface under the
 * pivot, bridging included): what the method can measure (seed §2.5.1:
 * "large wavelength content limited at the low end by the ski length
 * bridging effect"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "recon_testutil.h"
#include "snowride/profiling.h"
#include "snowride/trail_rebuild.h"
#include "testlib.h"

/* Tolerances. Error-free sensors with an exact survey of the bridged truth:
 * 0.5 mm in both modes (issue 15). Datasheet errors, 130 m, no station
 * flags, rms against the ground over 10 seeds: issue 15's targets, survey
 * median <= 15 mm, worst <= 30 mm and endpoints median <= 100 mm (the
 * whole-record smoother, rts.h; docs/reconstruct.md "Measured"). With a flag
 * at every survey station: <= 5 mm median against the bridged truth. */
#define TOL_ERROR_FREE 0.0005
#define NSEEDS 10
#define LIM_SURVEY_MED 0.015
#define LIM_SURVEY_WORST 0.030
#define LIM_ENDPOINT_MED 0.100
#define LIM_FLAGS_MED 0.005
#define LIM_FLAGS_WORST 0.008

typedef struct scen {
    double length, c0, grade, speed;
    bool errors;
    bool bridged_survey;  /* survey of the ski's running surface, exact */
    uint64_t seed;
    double station_step;  /* m, flags at the survey stations (0: none) */
    double length_error;  /* fraction added to the survey's distances */
} scen;

typedef struct result {
    double rms_truth;     /* m */
    double rms_ground;    /* m, against the ground itself (bridging included) */
    double survey_rms;    /* m, drift report */
    size_t nwarn;         /* drift report warnings */
} result;

/* One recording of the scenario, rebuilt ncase times: mode[c], with the
 * station flags' events when flags[c] (the recording is simulated with them
 * when sc->station_step > 0; without, they are left out of the run). */
static int run_cases(const scen *sc, size_t ncase, const sr_drift_mode *mode, const bool *flags,
                     result *res)
{
    sr_profile ground, truth, prof;
    sr_error err;
    sr_error_clear(&err);
    if (rt_make_ground(-10.0, sc->length + 25.0, sc->c0, sc->grade, sc->seed, &ground))
        return -1;
    sr_imu_geometry ski;
    sr_imu_geometry_default_ski(&ski);
    sr_speed_plan plan;
    if (sr_speed_plan_profiling(sc->length, sc->speed, 4.0, 3.0, 2.0, 1.0, &plan, &err))
        return -1;
    sr_daq_model daq;
    sr_daq_model_profiling_default(&daq);
    daq.seed = sc->seed + 100;
    if (!sc->errors)
        sr_daq_model_error_free(&daq);
    sr_profiling_recording rec;
    sr_status st = sr_profiling_simulate(&ground, sc->length, &ski, SR_SKI_TRACK_SMOOTH, &plan,
                                         &daq, sc->station_step, 0.05, &rec, &truth, &err);
    if (!SR_CHECK(st == SR_OK, "simulate: %s", err.what))
        return -1;
    sr_survey sv;
    sr_survey_init(&sv);
    if (sc->bridged_survey) {
        double xs[64], zs[64];
        size_t m = 0;
        for (double x = 0; x < sc->length - 1e-9 && m < 63; x += 10.0, m++) {
            xs[m] = x;
            zs[m] = sr_profile_z_at(&truth, x);
        }
        xs[m] = sc->length;
        zs[m] = sr_profile_z_at(&truth, sc->length);
        st = sr_survey_set(&sv, xs, zs, m + 1, &err);
        snprintf(sv.method, sizeof sv.method, "water-level");
    } else {
        /* seed §2.4.2: 10 m water-level intervals; 1 mm per reading (assumed) */
        st = sr_survey_water_level(&ground, sc->length, 10.0, 0.001, sc->seed + 7, &sv, &err);
    }
    SR_CHECK(st == SR_OK, "survey: %s", err.what);
    sv.incl_start = rec.incl_start;
    sv.incl_end = rec.incl_end;
    if (sc->length_error != 0.0) { /* a tape read 10 % long: every station and the length */
        for (size_t i = 0; i < sv.n; i++)
            sv.x[i] *= 1.0 + sc->length_error;
        if (isfinite(sv.length))
            sv.length *= 1.0 + sc->length_error;
    }
    int rc = 0;
    size_t nst = rec.nstation;
    for (size_t c = 0; c < ncase && !rc; c++) {
        sr_run *run = NULL;
        rec.nstation = flags[c] ? nst : 0;
        st = sr_profiling_to_run(&rec, "test", &run, &err);
        rec.nstation = nst;
        sr_trail_opts o;
        sr_trail_opts_default(&o);
        o.drift = mode[c];
        o.bridging = !sc->bridged_survey;
        /* an error-free recording has an exact protractor too; the rebuild
         * is told so (--incl-sigma), else the smoother may trade the start
         * pitch against the ski's rotations about its contacts */
        if (!sc->errors)
            o.sd.incl_sigma = 1e-7;
        sr_drift_report rep;
        if (!st)
            st = sr_trail_rebuild(run, "test", &ski, &sv, "survey", &o, &prof, &rep, &err);
        rc = SR_CHECK(st == SR_OK, "rebuild: %s", err.what) ? 0 : -1;
        if (!rc) {
            res[c].rms_truth = rt_rms_error(&prof, &truth);
            double s2 = 0, datum = sr_profile_z_at(&ground, 0.0);
            for (size_t i = 0; i < prof.n; i++) {
                double x = prof.x0 + (double)i * prof.dx;
                double d = prof.z[i] - (sr_profile_z_at(&ground, x) - datum);
                s2 += d * d;
            }
            res[c].rms_ground = sqrt(s2 / (double)prof.n);
            res[c].survey_rms = rep.rms_after;
            res[c].nwarn = rep.nwarn;
            SR_CHECK(fabs(prof.dx - 0.05) < 1e-12 &&
                         fabs(sr_profile_x_end(&prof) - sr_survey_length(&sv)) < 0.05,
                     "resampled at 0.05 m over the segment (%zu points)", prof.n);
            sr_drift_report_free(&rep);
            sr_profile_free(&prof);
        }
        sr_run_free(run);
    }
    sr_profile_free(&truth);
    sr_profile_free(&ground);
    sr_survey_free(&sv);
    sr_profiling_recording_free(&rec);
    return rc;
}

static int run_case(const scen *sc, sr_drift_mode mode, result *res)
{
    bool fl = sc->station_step > 0;
    return run_cases(sc, 1, &mode, &fl, res);
}

static int cmpd(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* median and worst of n values (sorted in place) */
static void med_worst(double *v, size_t n, double *med, double *worst)
{
    qsort(v, n, sizeof *v, cmpd);
    *med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    *worst = v[n - 1];
}

int main(void)
{
    sr_test_begin("reconstruct_profile");
    /* error-free sensors, exact survey of the bridged truth: segment 2 (130 m,
     * Table 2.5 mean) at 6 km/h and segment 1 (91.7 m moguls, upper bound,
     * steep grade) at 7 km/h, both modes */
    scen ef[2] = {{130.0, RT_C0_MEAN, -0.01, 6.0 / 3.6, false, true, 11, 0.0, 0.0},
                  {91.7, RT_C0_UPPER, -0.047, 7.0 / 3.6, false, true, 21, 0.0, 0.0}};
    for (int k = 0; k < 2; k++)
        for (int m = 0; m < 2; m++) {
            result r;
            if (run_case(&ef[k], (sr_drift_mode)m, &r) == 0)
                sr_check_close(m ? "error-free, --drift survey: rms vs bridged truth (m)"
                                 : "error-free, --drift endpoints: rms vs bridged truth (m)",
                               r.rms_truth, 0.0, TOL_ERROR_FREE,
                               "ideal sensors: only integration and filter-delay errors remain");
        }
    /* datasheet errors, 130 m, water-level survey of the ground, no flags;
     * then a flag at every survey station */
    double sv_g[NSEEDS], ep_g[NSEEDS], fl_t[NSEEDS];
    size_t n = 0;
    for (uint64_t seed = 31; seed < 31 + NSEEDS; seed++) {
        /* one recording with the station flags pressed; the no-flag cases
         * rebuild it without their events */
        scen s = {130.0, RT_C0_MEAN, -0.01, 6.0 / 3.6, true, false, seed, 10.0, 0.0};
        static const sr_drift_mode modes[3] = {SR_DRIFT_ENDPOINTS, SR_DRIFT_SURVEY,
                                               SR_DRIFT_SURVEY};
        static const bool fl[3] = {false, false, true};
        result r3[3];
        if (run_cases(&s, 3, modes, fl, r3))
            continue;
        result re = r3[0], rs = r3[1], rf = r3[2];
        printf("seed %llu: vs ground endpoints %.2f mm, survey %.2f mm; with station flags "
               "%.2f mm vs bridged truth\n",
               (unsigned long long)seed, re.rms_ground * 1e3, rs.rms_ground * 1e3,
               rf.rms_truth * 1e3);
        ep_g[n] = re.rms_ground, sv_g[n] = rs.rms_ground, fl_t[n] = rf.rms_truth;
        n++;
    }
    if (SR_CHECK(n == NSEEDS, "all %d seeds rebuilt (%zu)", NSEEDS, n)) {
        double med, worst;
        med_worst(sv_g, n, &med, &worst);
        printf("survey mode vs ground: median %.2f mm, worst %.2f mm\n", med * 1e3, worst * 1e3);
        sr_check_close("datasheet errors, survey, no flags: median rms vs ground (m)", med, 0.0,
                       LIM_SURVEY_MED, "issue 15 target");
        sr_check_close("datasheet errors, survey, no flags: worst rms vs ground (m)", worst, 0.0,
                       LIM_SURVEY_WORST, "issue 15 target");
        med_worst(ep_g, n, &med, &worst);
        printf("endpoint mode vs ground: median %.2f mm, worst %.2f mm\n", med * 1e3,
               worst * 1e3);
        sr_check_close("datasheet errors, endpoints: median rms vs ground (m)", med, 0.0,
                       LIM_ENDPOINT_MED, "issue 15 target");
        med_worst(fl_t, n, &med, &worst);
        printf("station flags vs bridged truth: median %.2f mm, worst %.2f mm\n", med * 1e3,
               worst * 1e3);
        sr_check_close("datasheet errors, station flags: median rms vs bridged truth (m)", med,
                       0.0, LIM_FLAGS_MED, "issue 15 target");
        sr_check_close("datasheet errors, station flags: worst rms vs bridged truth (m)", worst,
                       0.0, LIM_FLAGS_WORST, "worst case, 1.6x the median target");
    }
    /* survey distances 20 % long: the rebuild must say so. The smoother
     * explains the mismatch by the Ax scale error state; beyond 3 % (the
     * datasheet bounds it at 1 %) it warns */
    scen bad = {130.0, RT_C0_MEAN, -0.01, 6.0 / 3.6, true, false, 41, 0.0, 0.20};
    result rb;
    if (run_case(&bad, SR_DRIFT_SURVEY, &rb) == 0)
        SR_CHECK(rb.nwarn >= 1, "survey distances 20 %% long: %zu warning(s) in drift.json",
                 rb.nwarn);
    return sr_test_end();
}
