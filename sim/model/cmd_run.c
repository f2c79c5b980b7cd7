/* cmd_run.c — `snowride-sim run PROFILE ... -o SIMRUN`: a time-domain run
 * over a trail profile (IC analysis at the start, §5.2), channels into a run
 * store. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/cli.h"
#include "snowride/fsutil.h"
#include "snowride/log.h"
#include "snowride/numerics.h"
#include "snowride/profile.h"
#include "snowride/runstore.h"
#include "snowride/sim.h"
#include "cmd_vehicle_opts.h"

static const sr_program prog = {
    "snowride-sim run",
    "time-domain run of the 9-DOF model over a trail profile -> run store",
    "usage: snowride-sim run PROFILE (--speed V | --pd V | --torque-from RUN |\n"
    "                        --torque-table FILE | --coast) [options] -o SIMRUN\n\n"
    "PROFILE is a profile CSV (x_m,z_m; docs/formats.md) from reconstruct or synth.\n"
    "The run starts from static equilibrium on the profile at the initial speed\n"
    "(IC analysis, seed section 5.2) and writes every canonical channel (Azl Axl\n"
    "phi_pc Azs Azb Dcs Dll Dlr Dp tau_b phi_pb Vxl Vzl Xg Zg phi_c), the contact\n"
    "forces, slip, track tensions and the coordinates at --rate.\n\n"
    "driver input (one of):\n"
    "  --speed V          P speed controller holding V m/s (also the initial speed)\n"
    "  --pd V             PD position controller at V m/s (seed section 4.3.4)\n"
    "  --torque-from RUN  replay the tau_b channel of a run store (N m)\n"
    "  --torque-table F   piecewise-linear torque table, CSV lines 't_s,tau_Nm'\n"
    "  --coast            no torque\n"
    "options:\n"
    "  --v0 V             initial speed, m/s (default: the --speed/--pd value;\n"
    "                     with a replay, the run's first Vxl sample if present)\n"
    "  --kp K             controller gain (default 500 N m/(m/s) for --speed,\n"
    "                     2000 N m/m for --pd)\n"
    "  --kd K             PD derivative gain (default 600 N m/(m/s))\n"
    "  --ff TAU           feed-forward torque, N m (default 0)\n"
    "  --tau-max T, --tau-min T   controller limits, N m (default 800, -400)\n"
    "  --brake T:ON:OFF   braking torque T N m from ON to OFF s (default none)\n"
    "  --distance M       metres travelled by the frame CM (default: the whole\n"
    "                     profile; 0 with --duration)\n"
    "  --duration S       seconds, when --distance is 0 (default 1 s)\n"
    "  --x-start X        initial ski pivot abscissa on the profile, m (default:\n"
    "                     first position with the whole track on the profile)\n"
    "  --rate HZ          output sample rate (default 500 Hz)\n"
    "  --stepper NAME     rkck (default), rkf45, rk8pd, msbdf, rk4imp\n"
    "  --rtol R, --atol A integrator tolerances (default 1e-3, 1e-6)\n"
    "  --vehicle FILE     vehicle JSON (default: built-in mxz800-2004.json)\n"
    "  --set PATH=VALUE   override a vehicle parameter (repeatable)\n"
    "  --id ID            run id (default: sim)\n"
    "  -o, --output DIR   the run store to write (required)\n"
    "  --force            overwrite an existing output\n"
    "  -v, -q, --progress, -h/--help, --version\n"};

/* CSV "t,tau" with '#' comments and an optional non-numeric header line. */
static sr_status read_table(const char *path, double **t, double **tau, size_t *n, sr_error *err)
{
    char *text;
    size_t size;
    sr_status st = sr_read_file(path, &text, &size, err);
    if (st)
        return st;
    size_t cap = 64, k = 0;
    *t = malloc(cap * sizeof **t);
    *tau = malloc(cap * sizeof **tau);
    long line = 0;
    char *save = NULL;
    for (char *ln = strtok_r(text, "\n", &save); ln && !st; ln = strtok_r(NULL, "\n", &save)) {
        line++;
        while (*ln == ' ' || *ln == '\t')
            ln++;
        if (!*ln || *ln == '#' || *ln == '\r')
            continue;
        char *e1, *e2;
        errno = 0;
        double a = strtod(ln, &e1);
        if (e1 == ln) {
            if (k == 0 && line <= 2)
                continue; /* header */
            st = sr_error_set(err, SR_E_FORMAT, path, -1, line, "expected 't,tau' numbers");
            break;
        }
        while (*e1 == ' ' || *e1 == '\t')
            e1++;
        if (*e1 != ',' && *e1 != ';') {
            st = sr_error_set(err, SR_E_FORMAT, path, -1, line, "expected a comma after the time");
            break;
        }
        double b = strtod(e1 + 1, &e2);
        while (*e2 == ' ' || *e2 == '\t' || *e2 == '\r')
            e2++;
        if (e2 == e1 + 1 || *e2 || errno || !isfinite(a) || !isfinite(b)) {
            st = sr_error_set(err, SR_E_FORMAT, path, -1, line, "bad torque value");
            break;
        }
        if (k && a <= (*t)[k - 1]) {
            st = sr_error_set(err, SR_E_FORMAT, path, -1, line, "times must increase");
            break;
        }
        if (k == cap) {
            cap *= 2;
            *t = realloc(*t, cap * sizeof **t);
            *tau = realloc(*tau, cap * sizeof **tau);
        }
        (*t)[k] = a;
        (*tau)[k] = b;
        k++;
    }
    free(text);
    if (!st && k == 0)
        st = sr_error_set(err, SR_E_FORMAT, path, -1, -1, "no torque samples");
    *n = k;
    return st;
}

static bool parse_brake(const char *s, double *T, double *on, double *off)
{
    return sscanf(s, "%lf:%lf:%lf", T, on, off) == 3 && *T >= 0 && *off > *on;
}

int sr_sim_cmd_run(int argc, char **argv)
{
    sr_cli cli;
    sr_cli_init(&cli, &prog, argc, argv);
    sr_vehicle_opts vo = {0};
    sr_sim_config cfg;
    sr_sim_config_init(&cfg);
    enum { D_NONE, D_SPEED, D_PD, D_FROM, D_TABLE, D_COAST } dmode = D_NONE;
    const char *dsrc = NULL, *id = "sim";
    double speed = NAN, v0 = NAN, kp = NAN, kd = 600, ff = 0, tmax = 800, tmin = -400;
    double distance = NAN;
    enum { O_VEH = SR_OPT_FIRST_FREE, O_SET, O_SPEED, O_PD, O_FROM, O_TABLE, O_COAST, O_V0, O_KP,
           O_KD, O_FF, O_TMAX, O_TMIN, O_BRAKE, O_DIST, O_DUR, O_XS, O_RATE, O_STEP, O_RTOL, O_ATOL, O_ID };
    struct option opts[] = {SR_CLI_COMMON_LONGOPTS,
                            {"vehicle", 1, 0, O_VEH}, {"set", 1, 0, O_SET}, {"speed", 1, 0, O_SPEED},
                            {"pd", 1, 0, O_PD}, {"torque-from", 1, 0, O_FROM},
                            {"torque-table", 1, 0, O_TABLE}, {"coast", 0, 0, O_COAST},
                            {"v0", 1, 0, O_V0}, {"kp", 1, 0, O_KP}, {"kd", 1, 0, O_KD},
                            {"ff", 1, 0, O_FF}, {"tau-max", 1, 0, O_TMAX}, {"tau-min", 1, 0, O_TMIN},
                            {"brake", 1, 0, O_BRAKE}, {"distance", 1, 0, O_DIST},
                            {"duration", 1, 0, O_DUR}, {"x-start", 1, 0, O_XS}, {"rate", 1, 0, O_RATE},
                            {"stepper", 1, 0, O_STEP}, {"rtol", 1, 0, O_RTOL}, {"atol", 1, 0, O_ATOL},
                            {"id", 1, 0, O_ID}, {0, 0, 0, 0}};
    int c, stop;
    sr_error err;
    sr_error_clear(&err);
    while ((c = sr_cli_next_option(&cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts,
                                   &stop)) != SR_CLI_END) {
        if (c == SR_CLI_STOP)
            return stop;
        bool ok = true;
        switch (c) {
        case O_VEH: vo.file = optarg; break;
        case O_SET:
            if (vo.nsets == SR_SIM_MAX_SETS)
                return sr_cli_usage_error(&cli, "too many --set options");
            vo.sets[vo.nsets++] = optarg;
            break;
        case O_SPEED: dmode = D_SPEED; ok = sr_cli_parse_double(&cli, "--speed", optarg, &speed); break;
        case O_PD: dmode = D_PD; ok = sr_cli_parse_double(&cli, "--pd", optarg, &speed); break;
        case O_FROM: dmode = D_FROM; dsrc = optarg; break;
        case O_TABLE: dmode = D_TABLE; dsrc = optarg; break;
        case O_COAST: dmode = D_COAST; break;
        case O_V0: ok = sr_cli_parse_double(&cli, "--v0", optarg, &v0); break;
        case O_KP: ok = sr_cli_parse_double(&cli, "--kp", optarg, &kp); break;
        case O_KD: ok = sr_cli_parse_double(&cli, "--kd", optarg, &kd); break;
        case O_FF: ok = sr_cli_parse_double(&cli, "--ff", optarg, &ff); break;
        case O_TMAX: ok = sr_cli_parse_double(&cli, "--tau-max", optarg, &tmax); break;
        case O_TMIN: ok = sr_cli_parse_double(&cli, "--tau-min", optarg, &tmin); break;
        case O_BRAKE:
            if (!parse_brake(optarg, &cfg.drive.brake_torque, &cfg.drive.brake_on, &cfg.drive.brake_off))
                return sr_cli_usage_error(&cli, "--brake '%s': expected TORQUE:ON:OFF (N m, s, s)", optarg);
            break;
        case O_DIST: ok = sr_cli_parse_double(&cli, "--distance", optarg, &distance); break;
        case O_DUR: ok = sr_cli_parse_double(&cli, "--duration", optarg, &cfg.duration); break;
        case O_XS: ok = sr_cli_parse_double(&cli, "--x-start", optarg, &cfg.x_start); break;
        case O_RATE: ok = sr_cli_parse_double(&cli, "--rate", optarg, &cfg.rate); break;
        case O_STEP:
            if (sr_stepper_parse(optarg, &cfg.stepper, &err))
                return sr_cli_usage_error(&cli, "%s", err.what);
            break;
        case O_RTOL: ok = sr_cli_parse_double(&cli, "--rtol", optarg, &cfg.rtol); break;
        case O_ATOL: ok = sr_cli_parse_double(&cli, "--atol", optarg, &cfg.atol); break;
        case O_ID: id = optarg; break;
        default: return sr_cli_usage_error(&cli, NULL);
        }
        if (!ok)
            return SR_EXIT_USAGE;
    }
    if (optind + 1 != argc)
        return sr_cli_usage_error(&cli, "expected one PROFILE argument");
    if (!cli.output)
        return sr_cli_usage_error(&cli, "-o SIMRUN is required");
    if (dmode == D_NONE)
        return sr_cli_usage_error(&cli, "choose a driver input: --speed, --pd, --torque-from, --torque-table or --coast");
    sr_cli_finish(&cli);
    const char *pfile = argv[optind];
    if (sr_path_exists(cli.output) && !cli.force) {
        sr_error_set(&err, SR_E_EXISTS, cli.output, -1, -1, "output exists (use --force to overwrite)");
        sr_error_print(&err);
        return 1;
    }
    sr_vehicle *v = NULL;
    int rc = sr_vehicle_opts_load(&vo, &v);
    if (rc)
        return rc;
    sr_profile prof;
    memset(&prof, 0, sizeof prof);
    double *tt = NULL, *tq = NULL;
    size_t tn = 0;
    sr_run *run = NULL, *src = NULL;
    sr_sim *s = NULL;
    sr_status st = sr_profile_read(pfile, &prof, &err);
    if (st)
        goto fail;
    cfg.ground.profile = &prof;
    cfg.drive.kd = kd;
    cfg.drive.tau_ff = ff;
    cfg.drive.tau_max = tmax;
    cfg.drive.tau_min = tmin;
    if (dmode == D_SPEED || dmode == D_PD) {
        cfg.drive.mode = dmode == D_SPEED ? SR_DRIVE_SPEED_P : SR_DRIVE_SPEED_PD;
        cfg.drive.v_target = speed;
        cfg.drive.kp = isnan(kp) ? (dmode == D_SPEED ? 500.0 : 2000.0) : kp;
        cfg.v0 = isnan(v0) ? speed : v0;
    } else if (dmode == D_FROM) {
        st = sr_run_read(dsrc, true, &src, &err);
        if (st)
            goto fail;
        st = sr_sim_torque_from_run(src, dsrc, &tt, &tq, &tn, &err);
        if (st)
            goto fail;
        cfg.drive.mode = SR_DRIVE_TORQUE_TABLE;
        const sr_channel *vx = sr_run_find(src, "Vxl");
        cfg.v0 = !isnan(v0) ? v0 : (vx && vx->n > 0 && isfinite(vx->data[0]) ? vx->data[0] : 0.0);
        if (isnan(distance) && tn)
            cfg.duration = tt[tn - 1];
    } else if (dmode == D_TABLE) {
        st = read_table(dsrc, &tt, &tq, &tn, &err);
        if (st)
            goto fail;
        cfg.drive.mode = SR_DRIVE_TORQUE_TABLE;
        cfg.v0 = isnan(v0) ? 0.0 : v0;
    } else {
        cfg.drive.mode = SR_DRIVE_NONE;
        cfg.v0 = isnan(v0) ? 0.0 : v0;
    }
    cfg.drive.table_t = tt;
    cfg.drive.table_tau = tq;
    cfg.drive.table_n = tn;
    cfg.distance = isnan(distance) ? 0.0 : distance;
    bool whole = isnan(distance) && (dmode == D_SPEED || dmode == D_PD);
    st = sr_sim_new(v, &cfg, &s, &err);
    if (!st && whole) {
        /* the whole profile under speed control */
        double xs, dmax;
        sr_sim_profile_span(s, &xs, &dmax);
        sr_sim_free(s);
        s = NULL;
        if (!(dmax > 0.05)) {
            st = sr_error_set(&err, SR_E_RANGE, pfile, -1, -1, "profile too short for the vehicle");
            goto fail;
        }
        cfg.distance = dmax - 0.01;
    }
    if (st)
        goto fail;
    if (!s)
        st = sr_sim_new(v, &cfg, &s, &err);
    if (st)
        goto fail;
    run = sr_run_new(id);
    if (!run) {
        st = sr_error_set(&err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
        goto fail;
    }
    snprintf(run->source, sizeof run->source, "%s", pfile);
    sr_sim_stats stats;
    st = sr_sim_run(s, NULL, run, &stats, &err);
    if (st) {
        if (!err.file[0])
            snprintf(err.file, sizeof err.file, "%s", pfile);
        goto fail;
    }
    st = sr_run_write(run, cli.output, cli.force, &err);
    if (st)
        goto fail;
    const sr_channel *azb = sr_run_find(run, "Azb");
    printf("%s: %.2f m in %.3f s, %llu samples at %g Hz; %llu steps, %llu RHS evaluations (%s); "
           "rms Azb %.3f m/s^2; peak penetration %.1f mm\n",
           cli.output, stats.distance, stats.t_end, (unsigned long long)stats.samples, cfg.rate,
           (unsigned long long)stats.steps, (unsigned long long)stats.rhs_evals,
           sr_stepper_name(cfg.stepper), azb ? sr_rms(azb->data, (size_t)azb->n) : NAN, 1e3 * stats.pen_max);
fail:
    if (st)
        sr_error_print(&err);
    sr_sim_free(s);
    sr_run_free(run);
    sr_run_free(src);
    free(tt);
    free(tq);
    sr_profile_free(&prof);
    sr_vehicle_free(v);
    return st ? sr_status_exit_code(st) : 0;
}
