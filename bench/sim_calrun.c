/* bench/sim_calrun — the cost of ONE calibration simulation (issue 14: the
 * whole default calibration of the embedded day must take <= 60 s wall on
 * 2 cores; calibrate/cal_eval.c makes K x nruns of these). Loads a pipeline
 * output (OUT of `snowride-pipeline OUT`), simulates every field run with
 * the input vehicle exactly as a calibration does (sr_cal_simulate: track
 * driver, the calibration's rtol, 500 Hz), REPEATS times, and prints per run
 * the simulated seconds, steps, RHS evaluations and the median CPU time,
 * then the CPU per simulation and per simulated second over the day beside
 * the figure (the lead's 117 ms per simulation at 10:50 UTC).
 *
 * With a second argument DUMP it also writes every channel of every
 * simulated run (name, n, then n doubles) and its weighted residuals (the
 * numbers the fit sees, record "wres") to DUMP, so that two builds can be
 * compared sample by sample and residual by residual
 * (bench/sim_calrun_compare.py).
 *
 * A fourth argument RUN simulates that run alone (for a profiler).
 *
 *   bench_sim_calrun OUT [DUMP|-] [REPEATS] [RUN] */
#include <math.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include "snowride/calibrate.h"
#include "snowride/json.h"
#include "snowride/proc.h"
#include "snowride/sim.h"

#define LEAD_MS_PER_SIM 117.0 /* issue 14 brief: 288 simulations at 117 ms (10:50 UTC, load 1.1) */

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void dump_record(FILE *f, const char *name, const double *data, uint64_t n)
{
    char nm[64] = {0};
    snprintf(nm, sizeof nm, "%s", name);
    fwrite(nm, 1, sizeof nm, f);
    fwrite(&n, sizeof n, 1, f);
    fwrite(data, sizeof(double), (size_t)n, f);
}

/* The run's weighted residuals (calibrate.h: (sim - field)/sigma, or
 * ln(sim/field)/sigma), the numbers the fit sees, in units of their noise. */
static void dump_wres(FILE *f, const sr_cal_problem *c, size_t k, const sr_run *r)
{
    const sr_cal_run *run = &c->runs[k];
    double w[4096];
    size_t n = 0;
    for (size_t i = run->r0; i < run->r0 + run->nr && n < 4096; i++) {
        const sr_cal_resid *re = &c->res[i];
        double sim = sr_cal_feature(re, r);
        bool ln = re->kind == SR_CAL_K_STD || re->kind == SR_CAL_K_RMS || re->kind == SR_CAL_K_BAND;
        w[n++] = (ln ? log(sim / re->field) : sim - re->field) / re->sigma;
    }
    dump_record(f, "wres", w, n);
}

static void dump_run(FILE *f, const sr_run *r)
{
    for (size_t c = 0; c < r->nchannels; c++) {
        const sr_channel *ch = &r->channels[c];
        dump_record(f, ch->name, ch->data, (uint64_t)ch->n);
    }
}

/* One run simulated `rep` times: median and least CPU seconds (the least is
 * the one other processes on the machine disturbed least), statistics. */
static int time_run(const sr_cal_problem *c, size_t k, int rep, FILE *dump, double *cpu_med, double *cpu_min,
                    double *steps,
                    double *rhs, double *simt)
{
    double cpu[64];
    for (int i = 0; i < rep; i++) {
        sr_error err;
        sr_run *r = sr_run_new(c->runs[k].id);
        double c0 = sr_cpu_s();
        sr_status st = r ? sr_cal_simulate(c, k, c->base, r, &err) : SR_E_NOMEM;
        cpu[i] = sr_cpu_s() - c0;
        if (st) {
            sr_error_print(&err);
            sr_run_free(r);
            return 1;
        }
        const cJSON *m = sr_json_path(r->extra, "sim");
        *steps = sr_json_number_or(m, "steps", 0);
        *rhs = sr_json_number_or(m, "rhs_evals", 0);
        *simt = sr_json_number_or(m, "duration", 0);
        if (i == 0 && dump) {
            dump_run(dump, r);
            dump_wres(dump, c, k, r);
        }
        sr_run_free(r);
    }
    qsort(cpu, (size_t)rep, sizeof cpu[0], cmp);
    *cpu_med = cpu[rep / 2];
    *cpu_min = cpu[0];
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_sim_calrun OUT [DUMP|-] [REPEATS] [RUN]\n");
        return 2;
    }
    gsl_set_error_handler_off();
#ifdef __GLIBC__
    /* the heap policy of calibrate/cal_eval.c (keep_heap): freed sample
     * buffers stay in the heap instead of being faulted in again */
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
#endif
    int rep = argc > 3 ? atoi(argv[3]) : 3;
    if (rep < 1 || rep > 64)
        rep = 3;
    FILE *dump = argc > 2 && strcmp(argv[2], "-") ? fopen(argv[2], "wb") : NULL;
    sr_error err;
    sr_vehicle *v = NULL;
    sr_cal_problem *c = NULL;
    sr_cal_param p[SR_CAL_MAX_PARAMS];
    sr_cal_opts o;
    sr_cal_opts_default(&o);
    if (sr_vehicle_load_default(&v, &err) ||
        sr_cal_load(argv[1], v, NULL, p, sr_cal_default_params(v, p, SR_CAL_MAX_PARAMS), &o, &c, &err)) {
        sr_error_print(&err);
        return 1;
    }
    double load0 = sr_load_average(), sum_cpu = 0, sum_min = 0, sum_t = 0, sum_rhs = 0;
    printf("machine load average %.2f; %zu runs, rtol %g, %d repeats each (median CPU)\n", load0, c->nruns,
           c->opts.rtol, rep);
    size_t nsim = 0;
    for (size_t k = 0; k < c->nruns; k++) {
        double cpu, cpu_min, steps, rhs, simt;
        if (argc > 4 && strcmp(argv[4], c->runs[k].id))
            continue;
        nsim++;
        if (time_run(c, k, rep, dump, &cpu, &cpu_min, &steps, &rhs, &simt))
            return 1;
        printf("  %-12s simulated %6.2f s  %6.0f steps  %7.0f RHS  CPU %7.2f ms  (%.2f ms per simulated s, "
               "%.2f us per RHS)\n",
               c->runs[k].id, simt, steps, rhs, 1e3 * cpu, 1e3 * cpu / simt, 1e6 * cpu / rhs);
        sum_cpu += cpu;
        sum_min += cpu_min;
        sum_t += simt;
        sum_rhs += rhs;
    }
    double per = 1e3 * sum_cpu / (double)(nsim ? nsim : 1);
    double per_min = 1e3 * sum_min / (double)(nsim ? nsim : 1);
    printf("CPU per calibration simulation: median %.2f ms, least %.2f ms (%.2f ms per simulated s, %.2f us per "
           "RHS); the issue's figure %.0f ms: ratio %.2f (least: %.2f)\n",
           per, per_min, 1e3 * sum_cpu / sum_t, 1e6 * sum_cpu / sum_rhs, LEAD_MS_PER_SIM, LEAD_MS_PER_SIM / per,
           LEAD_MS_PER_SIM / per_min);
    printf("load average at the end %.2f\n", sr_load_average());
    if (dump)
        fclose(dump);
    sr_cal_free(c);
    sr_vehicle_free(v);
    return 0;
}
