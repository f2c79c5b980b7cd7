/* main.c — snowride-calibrate: fit vehicle parameters to a test day's field
 * runs (docs/calibrate.md). Options struct, parse, check, run. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "snowride/calibrate.h"
#include "snowride/cli.h"
#include "snowride/fsutil.h"
#include "snowride/log.h"
#include "cal_cluster.h"
#include "snowride/proc.h"

static const sr_program PROG = {
    "snowride-calibrate",
    "identify the vehicle's parameters from a test day's field runs (pipeline output)",
    "Usage:\n"
    "  snowride-calibrate OUT -o CAL [--vehicle FILE] [--param PATH[=LOW:HIGH]]... [options]\n"
    "  snowride-calibrate OUT -o CAL [options] --cluster slurm|parallel DIR\n"
    "  snowride-calibrate collect DIR\n"
    "\n"
    "OUT is a pipeline output (OUT/pipeline.json, runs/, profiles/). Every chosen field run\n"
    "is simulated again in-process, driven like its field run (by default following its\n"
    "distance-time history on its segment's rebuilt profile, --drive), and the parameters\n"
    "are fitted by weighted least squares (GSL trust region, Levenberg-Marquardt, optionally\n"
    "with geodesic acceleration; bounds by a logistic transformation; forward-difference\n"
    "Jacobian simulated in -j threads).\n"
    "CAL (a folder, written atomically) receives vehicle.json (the calibrated vehicle:\n"
    "each identified parameter with the day, runs and interval as its source),\n"
    "calibrate.json, calibrate.csv and index.html (residuals before/after, Table 4.3\n"
    "ratios of the input and the calibrated vehicle, convergence, intervals).\n"
    "\n"
    "Options:\n"
    "  --vehicle FILE       vehicle to start from (default: the built-in vehicle)\n"
    "  --param P[=LO:HI]    fit vehicle parameter P within [LO, HI] (repeatable; default\n"
    "                       set: front/centre spring scale and preload, rear spring scale,\n"
    "                       front/centre/rear/seat damper scale, drag.rail.mu,\n"
    "                       traction.scale)\n"
    "  --runs A,B,...       field runs to use (default: every vehicle run)\n"
    "  --drive MODE         track (default: follow each field run's distance-time history;\n"
    "                       the torque it needs is compared with tau_b) or torque (replay\n"
    "                       tau_b; Vxl is compared)\n"
    "  --no-residuals G,..  leave out residual groups: static, mean, launch, spread, speed,\n"
    "                       axle, rms, band (docs/calibrate.md)\n"
    "  --levels MODE        relative (default: spreads, rms and band energies each against\n"
    "                       the run's other channels, so the rebuilt profile's roughness\n"
    "                       error cancels) or absolute\n"
    "  --window S           coasting window cut to at most S seconds (default: whole)\n"
    "  --speed-dt S         length of the tau_b (Vxl) and phi_pb window means, s (default 1)\n"
    "  -j N                 simulation threads (default 2)\n"
    "  --starts N           multi-start: N starting points (default 1: the vehicle's values)\n"
    "  --max-iter N         trust-region iterations per start (default 40)\n"
    "  --accel              Levenberg-Marquardt with geodesic acceleration (default: plain\n"
    "                       LM, which converged better on simulated residuals)\n"
    "  --fd-step H          finite-difference step in the transformed variable (0.02)\n"
    "  --broyden N          Broyden updates of the Jacobian between difference Jacobians\n"
    "                       (default 8; 0: differences at every accepted step)\n"
    "  --rtol R             integrator tolerance of the calibration runs (default 1e-4)\n"
    SR_CAL_CLUSTER_HELP
    "\n"
    "Example:\n"
    "  snowride-calibrate out -o out/calibrate --runs C2P1,C2P2 -j 2\n"};

typedef struct cal_cli_opts {
    const char *out_dir, *cal_dir, *vehicle;
    const char *params[SR_CAL_MAX_PARAMS];
    size_t nparams;
    char runs_buf[1024];
    const char *runs[SR_CAL_MAX_RUNS];
    sr_cal_opts cal;
    bool force, quiet;
    sr_cal_cluster cluster;   /* --cluster KIND DIR, --cluster-unit (cal_cluster.h) */
} cal_cli_opts;

enum { O_VEH = SR_OPT_FIRST_FREE, O_PARAM, O_RUNS, O_NORES, O_WIN, O_SDT, O_STARTS, O_ITER,
       O_FD, O_RTOL, O_DRIVE, O_ACCEL, O_BROYDEN, O_LEVELS };

static int parse_groups(const sr_cli *cli, char *s, sr_cal_opts *o)
{
    for (char *tok = strtok(s, ","); tok; tok = strtok(NULL, ",")) {
        int g = 0;
        while (g < SR_CAL_G_COUNT && strcmp(tok, sr_cal_group_name((sr_cal_group)g)))
            g++;
        if (g == SR_CAL_G_COUNT)
            return sr_cli_usage_error(cli, "--no-residuals: unknown group '%s'", tok);
        o->no_groups[g] = true;
    }
    return 0;
}

static int parse_option(const sr_cli *cli, int c, cal_cli_opts *o)
{
    long v;
    switch (c) {
    case O_VEH: o->vehicle = optarg; return 0;
    case O_PARAM:
        if (o->nparams == SR_CAL_MAX_PARAMS)
            return sr_cli_usage_error(cli, "at most %d --param options", SR_CAL_MAX_PARAMS);
        o->params[o->nparams++] = optarg;
        return 0;
    case O_RUNS:
        snprintf(o->runs_buf, sizeof o->runs_buf, "%s", optarg);
        o->cal.nruns = 0;
        for (char *t = strtok(o->runs_buf, ","); t && o->cal.nruns < SR_CAL_MAX_RUNS; t = strtok(NULL, ","))
            o->runs[o->cal.nruns++] = t;
        o->cal.runs = o->runs;
        return o->cal.nruns ? 0 : sr_cli_usage_error(cli, "--runs: empty list");
    case O_NORES: return parse_groups(cli, optarg, &o->cal);
    case O_ACCEL: o->cal.accel = true; return 0;
    case O_BROYDEN:
        if (!sr_cli_parse_long(cli, "--broyden", optarg, &v))
            return 2;
        if (v < 0 || v > 1000)
            return sr_cli_usage_error(cli, "--broyden must be 0..1000");
        o->cal.broyden_max = (int)v;
        return 0;
    case O_DRIVE:
        if (!strcmp(optarg, "track"))
            o->cal.drive = SR_CAL_DRIVE_TRACK;
        else if (!strcmp(optarg, "torque"))
            o->cal.drive = SR_CAL_DRIVE_TORQUE;
        else
            return sr_cli_usage_error(cli, "--drive: 'track' or 'torque', got '%s'", optarg);
        return 0;
    case O_LEVELS:
        if (strcmp(optarg, "relative") && strcmp(optarg, "absolute"))
            return sr_cli_usage_error(cli, "--levels: 'relative' or 'absolute', got '%s'", optarg);
        o->cal.relative_levels = !strcmp(optarg, "relative");
        return 0;
    case O_WIN: return sr_cli_parse_double(cli, "--window", optarg, &o->cal.max_window) ? 0 : 2;
    case O_SDT: return sr_cli_parse_double(cli, "--speed-dt", optarg, &o->cal.speed_dt) ? 0 : 2;
    case O_FD: return sr_cli_parse_double(cli, "--fd-step", optarg, &o->cal.fd_step) ? 0 : 2;
    case O_RTOL: return sr_cli_parse_double(cli, "--rtol", optarg, &o->cal.rtol) ? 0 : 2;
    case 'j': case O_STARTS: case O_ITER:
        if (!sr_cli_parse_long(cli, c == 'j' ? "-j" : c == O_STARTS ? "--starts" : "--max-iter",
                               optarg, &v))
            return 2;
        if (v < 1 || v > 64)
            return sr_cli_usage_error(cli, "%s must be 1..64",
                                      c == 'j' ? "-j" : c == O_STARTS ? "--starts" : "--max-iter");
        if (c == 'j')
            o->cal.jobs = (int)v;
        else if (c == O_STARTS)
            o->cal.starts = (int)v;
        else
            o->cal.max_iter = (int)v;
        return 0;
    default: return sr_cli_usage_error(cli, NULL);
    }
}

/* argv -> options; usage errors exit 2. */
static int cal_parse(int argc, char **argv, cal_cli_opts *o, sr_cli *cli, int *stop)
{
    memset(o, 0, sizeof *o);
    sr_cal_opts_default(&o->cal);
    sr_cli_init(cli, &PROG, argc, argv);
    struct option opts[] = {SR_CLI_COMMON_LONGOPTS,
                            {"vehicle", 1, 0, O_VEH}, {"param", 1, 0, O_PARAM},
                            {"runs", 1, 0, O_RUNS}, {"no-residuals", 1, 0, O_NORES},
                            {"window", 1, 0, O_WIN}, {"speed-dt", 1, 0, O_SDT},
                            {"starts", 1, 0, O_STARTS}, {"max-iter", 1, 0, O_ITER},
                            {"fd-step", 1, 0, O_FD}, {"rtol", 1, 0, O_RTOL},
                            {"drive", 1, 0, O_DRIVE}, {"accel", 0, 0, O_ACCEL},
                            {"broyden", 1, 0, O_BROYDEN}, {"levels", 1, 0, O_LEVELS}, SR_CAL_CLUSTER_LONGOPTS, {0, 0, 0, 0}};
    int c, rc;
    while ((c = sr_cli_next_option(cli, argc, argv, SR_CLI_COMMON_SHORTOPTS "j:", opts, stop)) !=
           SR_CLI_END) {
        if (c == SR_CLI_STOP)
            return 1;
        if ((rc = sr_cal_cluster_option(cli, c, argc, argv, &o->cluster)) < 0)
            rc = parse_option(cli, c, o);
        if (rc != 0) {
            *stop = SR_EXIT_USAGE;
            return 1;
        }
    }
    sr_cli_finish(cli);
    *stop = SR_EXIT_USAGE;
    if (optind + 1 != argc)
        return sr_cli_usage_error(cli, "expected one pipeline output folder OUT"), 1;
    if (!cli->output)
        return sr_cli_usage_error(cli, "-o CAL is required"), 1;
    o->out_dir = argv[optind];
    o->cal_dir = cli->output;
    o->force = cli->force;
    o->quiet = cli->quiet;
    return 0;
}

/* Values consistent, inputs there; the parameters parsed on the vehicle. */
static sr_status cal_check(const cal_cli_opts *o, sr_vehicle **v, sr_cal_param *p, size_t *np,
                           sr_error *err)
{
    char idx[1100];
    snprintf(idx, sizeof idx, "%s/pipeline.json", o->out_dir);
    if (!sr_path_exists(idx))
        return sr_error_set(err, SR_E_INVALID, o->out_dir, -1, -1,
                            "not a pipeline output (no pipeline.json)");
    if (sr_path_exists(o->cal_dir) && !o->force && o->cluster.start <= 0) /* a start: not CAL */
        return sr_error_set(err, SR_E_EXISTS, o->cal_dir, -1, -1, "output exists");
    if (!(o->cal.speed_dt > 0) || o->cal.max_window < 0 || !(o->cal.fd_step > 0) ||
        !(o->cal.rtol > 0))
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "--speed-dt, --fd-step and --rtol must be > 0, --window >= 0");
    sr_status st = o->vehicle ? sr_vehicle_load(o->vehicle, v, err) : sr_vehicle_load_default(v, err);
    if (st != SR_OK)
        return st;
    *np = 0;
    for (size_t i = 0; i < o->nparams && st == SR_OK; i++) {
        st = sr_cal_param_parse(o->params[i], *v, &p[*np], err);
        for (size_t j = 0; st == SR_OK && j < *np; j++)
            if (!strcmp(p[j].path, p[*np].path))
                st = sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "--param %s given twice",
                                  p[j].path);
        (*np)++;
    }
    if (st == SR_OK && o->nparams == 0)
        *np = sr_cal_default_params(*v, p, SR_CAL_MAX_PARAMS);
    return st;
}

static sr_status write_outputs(sr_cal_problem *c, const cal_cli_opts *o, sr_error *err)
{
    sr_adir *d = NULL;
    sr_status st = sr_adir_begin(o->cal_dir, o->force, &d, err);
    char path[1200];
    if (st == SR_OK)
        st = sr_cal_write_vehicle(c, sr_path_join(path, sizeof path, sr_adir_path(d), "vehicle.json"),
                                  false, err);
    if (st == SR_OK)
        st = sr_cal_write_json(c, sr_path_join(path, sizeof path, sr_adir_path(d), "calibrate.json"),
                               false, err);
    if (st == SR_OK)
        st = sr_cal_write_csv(c, sr_path_join(path, sizeof path, sr_adir_path(d), "calibrate.csv"),
                              false, err);
    if (st == SR_OK)
        st = sr_cal_write_report(c, sr_path_join(path, sizeof path, sr_adir_path(d), "index.html"),
                                 false, err);
    if (st == SR_OK)
        return sr_adir_commit(d, err);
    sr_adir_abort(d);
    return st;
}

static void summary(const sr_cal_problem *c, double wall)
{
    printf("calibration of day '%s' on %zu runs, %zu residuals: chi2 %.4g -> %.4g (%s)\n",
           c->day_name, c->nruns, c->nres, c->chi2_start, c->chi2_end, c->stop_reason);
    printf("%-24s %12s %12s %26s  %s\n", "parameter", "start", "estimate", "95 % interval", "");
    for (size_t j = 0; j < c->np; j++) {
        const sr_cal_param *p = &c->p[j];
        printf("%-24s %12.5g %12.5g   [%10.5g, %10.5g]  %s%s\n", p->path, p->start, p->value,
               p->ci_lo, p->ci_hi, p->identifiable ? "" : "NOT IDENTIFIABLE: ", p->note);
    }
    double load[3] = {0, 0, 0};
    if (getloadavg(load, 3) < 1)
        load[0] = NAN;
    printf("%llu simulations (%llu failed) in %.1f s wall, %.1f ms per simulation, "
           "%llu difference Jacobians + %llu Broyden updates, load average %.2f\n",
           (unsigned long long)c->nsims, (unsigned long long)c->nsim_failed, wall,
           c->nsims ? 1e3 * c->sim_seconds / (double)c->nsims : 0.0,
           (unsigned long long)c->jac_fd, (unsigned long long)c->jac_broyden, load[0]);
}

/* One progress line per iteration on stderr (not with -q). */
static void on_iter(void *ctx, const sr_cal_problem *c, const sr_cal_iter *it)
{
    const double *t0 = ctx;
    fprintf(stderr, "snowride-calibrate: start %d iteration %d: chi2 %.5g, %llu simulations, "
                    "%llu + %llu Jacobians (differences + Broyden), %.1f s\n",
            it->start, it->iter, it->chi2, (unsigned long long)c->nsims,
            (unsigned long long)c->jac_fd, (unsigned long long)c->jac_broyden,
            sr_monotonic_s() - *t0);
}

static int cal_run(const cal_cli_opts *o)
{
    sr_error err;
    sr_error_clear(&err);
    sr_vehicle *v = NULL;
    sr_cal_param p[SR_CAL_MAX_PARAMS];
    size_t np = 0;
    sr_cal_problem *c = NULL;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    sr_status st = cal_check(o, &v, p, &np, &err);
    double t_start = sr_monotonic_s();
    sr_cal_opts co = o->cal;
    if (!o->quiet) {
        co.on_iter = on_iter;
        co.on_iter_ctx = &t_start;
    }
    if (st == SR_OK)
        st = sr_cal_load(o->out_dir, v, o->vehicle, p, np, &co, &c, &err);
    sr_cal_cluster k = o->cluster; /* --cluster: emit, or be one of its units */
    bool emit = k.kind && !k.unit;
    if (st == SR_OK && emit)
        st = sr_cal_cluster_emit(&k, c, o->out_dir, o->cal_dir, o->vehicle, o->force, o->quiet, &err);
    else if (st == SR_OK && k.unit)
        st = sr_cal_cluster_unit_begin(&k, c, &err);
    if (st == SR_OK && !emit) {
        if (!o->quiet)
            fprintf(stderr, "snowride-calibrate: %zu parameters, %zu runs, %zu residuals%s%s\n",
                    c->np, c->nruns, c->nres, c->skipped[0] ? "; left out: " : "", c->skipped);
        st = sr_cal_solve(c, &err);
    }
    if (k.unit)
        st = sr_cal_cluster_unit_end(&k, c, st, o->quiet, &err);
    bool writes = !emit && sr_cal_cluster_writes_cal(&k);
    if (st == SR_OK && writes)
        st = write_outputs(c, o, &err);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    if (st == SR_OK && !o->quiet && writes)
        summary(c, (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec));
    if (st != SR_OK)
        sr_error_print(&err);
    sr_cal_free(c);
    sr_vehicle_free(v);
    return st == SR_OK ? SR_EXIT_OK : sr_status_exit_code(st);
}

int main(int argc, char **argv)
{
    cal_cli_opts o;
    sr_cli cli;
    int stop = 0;
    if (argc > 1 && !strcmp(argv[1], "collect")) /* what the cluster units left */
        return sr_cal_cluster_collect_main(argc - 1, argv + 1);
    if (cal_parse(argc, argv, &o, &cli, &stop))
        return stop;
    return cal_run(&o);
}
