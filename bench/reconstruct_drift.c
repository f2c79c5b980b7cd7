/* reconstruct_drift.c — the two drift modes of snowride-reconstruct side by
 * side on a 130 m segment (seed §2.4.1 segment 2, Table 2.5 mean curve), at
 * the datasheet sensor errors (issue 15: 12-bit, no dither, drawn biases and
 * scale errors), 1 s rests at both ends, a water-level survey every 10 m,
 * no station flags; several noise seeds (>= 10). Prints per seed and as
 * median / worst the rms elevation error against the ground (issue 15's
 * figure) and against the ski-bridged truth, and the rebuild's speed in
 * recording seconds per wall second (the peer: real time).
 *   bench_reconstruct_drift [nseeds] [station_step]
 * Environment knobs for the figures of docs/reconstruct.md: SR_BENCH_SLOPE
 * (--survey-slopes), SR_BENCH_NOLENGTH (--no-length), SR_BENCH_ZANGLE
 * (--z-from-angle), SR_BENCH_CLASSIC (--no-smoother: the constant-bias
 * rebuild of the previous round), SR_BENCH_VERBOSE (rests, bias terms,
 * x_scale per run). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "snowride/powerlaw.h"
#include "snowride/profiling.h"
#include "snowride/synth.h"
#include "snowride/testday.h"
#include "snowride/trail_rebuild.h"

#define LEN 130.0

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* a seed-like trail: Table 2.5 mean over 1/140 .. 5 cycle/m plus a 1 % grade */
static int ground_synth(uint64_t seed, sr_profile *g)
{
    sr_error err;
    double x0 = -10.0, dx = 0.01;
    size_t n = (size_t)((LEN + 35.0) / dx) + 1;
    if (sr_profile_init(g, x0, dx, n))
        return -1;
    sr_powerlaw law = sr_powerlaw_trail(SR_TRAIL_MEAN);
    sr_synth_opts o;
    sr_synth_opts_default(&o);
    o.fmax = 5.0;
    o.seed = seed;
    if (sr_synth_powerlaw(&law, dx, n, &o, g->z, &err))
        return -1;
    for (size_t i = 0; i < n; i++)
        g->z[i] -= 0.01 * (x0 + dx * (double)i);
    return 0;
}

static double rms_vs(const sr_profile *p, const sr_profile *t, double datum)
{
    double s = 0;
    for (size_t i = 0; i < p->n; i++) {
        double d = p->z[i] - (sr_profile_z_at(t, p->x0 + p->dx * (double)i) - datum);
        s += d * d;
    }
    return sqrt(s / (double)p->n);
}

static double g_station = 0.0; /* 0: no station flags */
#define MAXS 64
static double r_ep[2][MAXS], r_sv[2][MAXS]; /* [vs ground, vs truth][seed] */
static size_t nres;

static int cmpd(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static void stats(const char *what, double *v, size_t n)
{
    double w[MAXS];
    for (size_t i = 0; i < n; i++)
        w[i] = v[i];
    qsort(w, n, sizeof w[0], cmpd);
    double med = n % 2 ? w[n / 2] : 0.5 * (w[n / 2 - 1] + w[n / 2]);
    printf("  %-40s median %7.2f mm  worst %7.2f mm  (%zu seeds)\n", what, 1e3 * med,
           1e3 * w[n - 1], n);
}

static int one(const char *what, const sr_profile *ground, uint64_t seed)
{
    sr_error err;
    sr_imu_geometry ski;
    sr_imu_geometry_default_ski(&ski);
    sr_speed_plan plan;
    sr_speed_plan_profiling(LEN, 6.0 / 3.6, 4.0, 3.0, 2.0, 1.0, &plan, &err); /* 1 s rests */
    sr_daq_model daq;
    sr_daq_model_profiling_default(&daq);
    daq.seed = seed;
    sr_profiling_recording rec;
    sr_profile truth, prof;
    if (sr_profiling_simulate(ground, LEN, &ski, SR_SKI_TRACK_SMOOTH, &plan, &daq, g_station, 0.05,
                              &rec, &truth, &err)) {
        fprintf(stderr, "simulate: %s\n", err.what);
        return -1;
    }
    sr_survey sv;
    sr_survey_water_level(ground, LEN, 10.0, 0.001, seed + 1, &sv, &err);
    sv.incl_start = rec.incl_start;
    sv.incl_end = rec.incl_end;
    sr_run *run;
    sr_profiling_to_run(&rec, "bench", &run, &err);
    double e[2], eg[2], t0 = now();
    for (int m = 0; m < 2; m++) {
        sr_trail_opts o;
        sr_trail_opts_default(&o);
        o.drift = (sr_drift_mode)m;
        if (getenv("SR_BENCH_SLOPE"))
            o.survey_slopes = true;
        if (getenv("SR_BENCH_NOLENGTH"))
            o.length_closure = false;
        if (getenv("SR_BENCH_ZANGLE"))
            o.z_from_angle = true;
        if (getenv("SR_BENCH_CLASSIC"))
            o.smoother = false;
        if (sr_trail_rebuild(run, "bench", &ski, &sv, "survey", &o, &prof, NULL, &err)) {
            fprintf(stderr, "rebuild: %s\n", err.what);
            return -1;
        }
        if (getenv("SR_BENCH_VERBOSE"))
            fprintf(stderr, "  mode %d rests %s bias %s (%s) x_scale %s mismatch %s zupt %s\n", m,
                    sr_profile_get_meta(&prof, "rests_s"), sr_profile_get_meta(&prof, "gyro_bias_rad_s"),
                    sr_profile_get_meta(&prof, "gyro_bias_rests_closure_length_survey"),
                    sr_profile_get_meta(&prof, "x_scale"), sr_profile_get_meta(&prof, "theta1_mismatch_deg"),
                    sr_profile_get_meta(&prof, "zupt_removed_mps"));
        e[m] = rms_vs(&prof, &truth, 0.0);
        eg[m] = rms_vs(&prof, ground, sr_profile_z_at(ground, 0.0));
        sr_profile_free(&prof);
    }
    double wall = (now() - t0) / 2.0, dur = (double)rec.n / rec.fs;
    if (nres < MAXS) {
        r_ep[0][nres] = eg[0], r_ep[1][nres] = e[0];
        r_sv[0][nres] = eg[1], r_sv[1][nres] = e[1];
        nres++;
    }
    printf("%-22s seed %3llu  endpoints %7.2f mm  survey %6.2f mm  ratio %5.1fx  "
           "(vs bridged truth %6.2f / %6.2f mm)  %6.0fx real time\n",
           what, (unsigned long long)seed, 1e3 * eg[0], 1e3 * eg[1], eg[0] / eg[1], 1e3 * e[0],
           1e3 * e[1], dur / wall);
    sr_run_free(run);
    sr_survey_free(&sv);
    sr_profile_free(&truth);
    sr_profiling_recording_free(&rec);
    return 0;
}

static void summary(const char *what)
{
    printf("%s:\n", what);
    stats("survey mode, rms vs ground", r_sv[0], nres);
    stats("survey mode, rms vs bridged truth", r_sv[1], nres);
    stats("endpoint mode, rms vs ground", r_ep[0], nres);
    stats("endpoint mode, rms vs bridged truth", r_ep[1], nres);
    nres = 0;
}

int main(int argc, char **argv)
{
    int nseeds = argc > 1 ? atoi(argv[1]) : 10;
    if (nseeds < 1 || nseeds > MAXS)
        nseeds = 10;
    g_station = argc > 2 ? atof(argv[2]) : 0.0;
    printf("130 m segment, Table 2.5 mean, 6 km/h, datasheet sensor errors (docs/reconstruct.md),\n"
           "1 s rests, water-level survey every 10 m, %s;\n"
           "rms elevation error against the ground (issue 15: survey median <= 15 mm, worst <= 30 mm;\n"
           "endpoints median <= 100 mm)\n",
           g_station > 0 ? "a flag at every survey station" : "no station flags");
    for (int k = 0; k < nseeds; k++) {
        sr_profile g;
        if (ground_synth(100 + (uint64_t)k, &g) == 0)
            one("seed-like trail", &g, 1000 + (uint64_t)k);
        sr_profile_free(&g);
    }
    summary("seed-like trails");
    sr_profile g;
    sr_error err;
    if (sr_testday_ground(&SR_TESTDAY_SEGMENTS[1], &g, &err) == SR_OK) {
        for (int k = 0; k < nseeds; k++)
            one("test day S2", &g, 2000 + (uint64_t)k);
        sr_profile_free(&g);
        summary("test day S2 ground");
    }
    return 0;
}
