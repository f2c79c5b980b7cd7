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
#include "snowride/json.h"
#include "snowride/log.h"
#include "snowride/numerics.h"
#include "snowride/profile.h"
#include "snowride/runstore.h"
#include "snowride/sim.h"
#include "cmd_vehicle_opts.h"

static const sr_program prog = {
    "snowride-sim run",
    "time-domain run of the 9-DOF model over a trail profile -> run store",
    "usage: snowride-sim run PROFILE (--speed V | --pd V | --drive torque|track --from RUN |\n"
    "                        --torque-table FILE | --coast) [options] -o SIMRUN\n\n"
    "PROFILE is a profile CSV (x_m,z_m; docs/formats.md) from reconstruct or synth.\n"
    "The run starts from static equilibrium on the profile at the initial speed\n"
    "(IC analysis, seed section 5.2) and writes every canonical channel (Azl Axl\n"
    "phi_pc Azs Azb Dcs Dll Dlr Dp tau_b phi_pb Vxl Vzl Xg Zg phi_c), the contact\n"
    "forces, slip, track tensions and the coordinates at --rate. A run that needs\n"
    "more profile than PROFILE holds is an error (exit 1, nothing written): the\n"
    "profile is never extended.\n\n"
    "driver input (one of):\n"
    "  --speed V          P speed controller holding V m/s (also the initial speed)\n"
    "  --pd V             PD position controller at V m/s (seed section 4.3.4)\n"
    "  --drive torque --from RUN   replay the tau_b channel of run store RUN (N m;\n"
    "                     the seed's section 4.3); alias --torque-from RUN\n"
    "  --drive track --from RUN    follow RUN's distance-time history Xg(t) with a\n"
    "                     PD controller on position and speed (section 4.3.4's\n"
    "                     controller, moving reference); alias --track-from RUN\n"
    "  --torque-table F   piecewise-linear torque table, CSV lines 't_s,tau_Nm'\n"
    "  --coast            no torque\n"
    "  With --from, the run lasts as long as RUN and stops at RUN's end distance\n"
    "  (its last Xg less its first, when RUN has Xg). Under track it joins RUN where\n"
    "  RUN reaches the run's start on the profile (RUN's speed there; its channels'\n"
    "  times are RUN's). Needing more profile than PROFILE holds is an error, unless\n"
    "  --on-profile: then the run covers the part of RUN that lies on the profile\n"
    "  and records the cut (extra.sim.cut; validate compares the distance ranges).\n"
    "options:\n"
    "  --v0 V             initial speed, m/s (default: the --speed/--pd value;\n"
    "                     with --from, RUN's first Vxl sample if present)\n"
    "  --kp K             controller gain (default 500 N m/(m/s) for --speed,\n"
    "                     2000 N m/m for --pd and track)\n"
    "  --kd K             PD derivative gain (default 600 N m/(m/s))\n"
    "  --ff TAU           feed-forward torque, N m (default 0)\n"
    "  --tau-max T, --tau-min T   controller limits, N m (default 800, -400)\n"
    "  --brake T:ON:OFF   braking torque T N m from ON to OFF s (default none)\n"
    "  --distance M       metres travelled by the frame CM (default: the whole\n"
    "                     profile; with --from, RUN's end distance; 0 with --duration)\n"
    "  --duration S       seconds, when --distance is 0 (default 1 s)\n"
    "  --x-start X        initial ski pivot abscissa on the profile, m (default:\n"
    "                     first position with the whole track on the profile)\n"
    "  --rate HZ          output sample rate (default 500 Hz)\n"
    "  --stepper NAME     rkck (default), rkf45, rk8pd, msbdf, rk4imp\n"
    "  --rtol R, --atol A integrator tolerances (default 1e-3, 1e-6)\n"
    "  --vehicle FILE     vehicle JSON (default: built-in mxz800-2004.json)\n"
    "  --set PATH=VALUE   override a vehicle parameter (repeatable)\n"
    "  --id ID            run id (default: sim)\n"
    "  --on-profile       with --from: stop where the profile ends (recorded), not an error\n"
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

/* ---- options (GMT module shape: parse, check, run) ---- */
typedef enum { D_NONE, D_SPEED, D_PD, D_TORQUE, D_TRACK, D_TABLE, D_COAST } drive_kind;

typedef struct run_opts {
    sr_cli cli;
    sr_vehicle_opts vo;
    sr_sim_config cfg;        /* integration, brake, start; the drive is set in run */
    drive_kind drive;
    const char *profile, *from, *table, *id;
    double speed, v0, kp, kd, ff, tmax, tmin, distance;
    bool on_profile;          /* --on-profile: cover the part of --from RUN on the profile */
} run_opts;

enum { O_VEH = SR_OPT_FIRST_FREE, O_SET, O_SPEED, O_PD, O_FROM_T, O_TRACK_FROM, O_DRIVE, O_FROM,
       O_TABLE, O_COAST, O_V0, O_KP, O_KD, O_FF, O_TMAX, O_TMIN, O_BRAKE, O_DIST, O_DUR, O_XS,
       O_RATE, O_STEP, O_RTOL, O_ATOL, O_ID, O_ONPROF };
static const struct option run_longopts[] = {
    SR_CLI_COMMON_LONGOPTS,
    {"vehicle", 1, 0, O_VEH}, {"set", 1, 0, O_SET}, {"speed", 1, 0, O_SPEED},
    {"pd", 1, 0, O_PD}, {"torque-from", 1, 0, O_FROM_T}, {"track-from", 1, 0, O_TRACK_FROM},
    {"drive", 1, 0, O_DRIVE}, {"from", 1, 0, O_FROM},
    {"torque-table", 1, 0, O_TABLE}, {"coast", 0, 0, O_COAST},
    {"v0", 1, 0, O_V0}, {"kp", 1, 0, O_KP}, {"kd", 1, 0, O_KD},
    {"ff", 1, 0, O_FF}, {"tau-max", 1, 0, O_TMAX}, {"tau-min", 1, 0, O_TMIN},
    {"brake", 1, 0, O_BRAKE}, {"distance", 1, 0, O_DIST},
    {"duration", 1, 0, O_DUR}, {"x-start", 1, 0, O_XS}, {"rate", 1, 0, O_RATE},
    {"stepper", 1, 0, O_STEP}, {"rtol", 1, 0, O_RTOL}, {"atol", 1, 0, O_ATOL},
    {"id", 1, 0, O_ID}, {"on-profile", 0, 0, O_ONPROF}, {0, 0, 0, 0}};

/* One option into o: 0 continue, else the exit code (usage errors 2). */
static int parse_one(run_opts *o, int c, const char *arg)
{
    sr_cli *cli = &o->cli;
    sr_sim_config *cfg = &o->cfg;
    sr_error err;
    bool ok = true;
    switch (c) {
    case O_VEH: o->vo.file = arg; break;
    case O_SET:
        if (o->vo.nsets == SR_SIM_MAX_SETS)
            return sr_cli_usage_error(cli, "too many --set options");
        o->vo.sets[o->vo.nsets++] = arg;
        break;
    case O_SPEED: o->drive = D_SPEED; ok = sr_cli_parse_double(cli, "--speed", arg, &o->speed); break;
    case O_PD: o->drive = D_PD; ok = sr_cli_parse_double(cli, "--pd", arg, &o->speed); break;
    case O_FROM_T: o->drive = D_TORQUE; o->from = arg; break;
    case O_TRACK_FROM: o->drive = D_TRACK; o->from = arg; break;
    case O_FROM: o->from = arg; break;
    case O_DRIVE:
        if (strcmp(arg, "torque") == 0)
            o->drive = D_TORQUE;
        else if (strcmp(arg, "track") == 0)
            o->drive = D_TRACK;
        else
            return sr_cli_usage_error(cli, "--drive '%s': expected torque or track", arg);
        break;
    case O_TABLE: o->drive = D_TABLE; o->table = arg; break;
    case O_COAST: o->drive = D_COAST; break;
    case O_V0: ok = sr_cli_parse_double(cli, "--v0", arg, &o->v0); break;
    case O_KP: ok = sr_cli_parse_double(cli, "--kp", arg, &o->kp); break;
    case O_KD: ok = sr_cli_parse_double(cli, "--kd", arg, &o->kd); break;
    case O_FF: ok = sr_cli_parse_double(cli, "--ff", arg, &o->ff); break;
    case O_TMAX: ok = sr_cli_parse_double(cli, "--tau-max", arg, &o->tmax); break;
    case O_TMIN: ok = sr_cli_parse_double(cli, "--tau-min", arg, &o->tmin); break;
    case O_BRAKE:
        if (!parse_brake(arg, &cfg->drive.brake_torque, &cfg->drive.brake_on, &cfg->drive.brake_off))
            return sr_cli_usage_error(cli, "--brake '%s': expected TORQUE:ON:OFF (N m, s, s)", arg);
        break;
    case O_DIST: ok = sr_cli_parse_double(cli, "--distance", arg, &o->distance); break;
    case O_DUR: ok = sr_cli_parse_double(cli, "--duration", arg, &cfg->duration); break;
    case O_XS: ok = sr_cli_parse_double(cli, "--x-start", arg, &cfg->x_start); break;
    case O_RATE: ok = sr_cli_parse_double(cli, "--rate", arg, &cfg->rate); break;
    case O_STEP:
        sr_error_clear(&err);
        if (sr_stepper_parse(arg, &cfg->stepper, &err))
            return sr_cli_usage_error(cli, "%s", err.what);
        break;
    case O_RTOL: ok = sr_cli_parse_double(cli, "--rtol", arg, &cfg->rtol); break;
    case O_ATOL: ok = sr_cli_parse_double(cli, "--atol", arg, &cfg->atol); break;
    case O_ID: o->id = arg; break;
    case O_ONPROF: o->on_profile = true; break;
    default: return sr_cli_usage_error(cli, NULL);
    }
    return ok ? 0 : SR_EXIT_USAGE;
}

/* argv -> options; usage errors exit 2. Returns -1 to go on. */
static int parse_run_opts(run_opts *o, int argc, char **argv)
{
    memset(o, 0, sizeof *o);
    sr_cli_init(&o->cli, &prog, argc, argv);
    sr_sim_config_init(&o->cfg);
    o->id = "sim";
    o->speed = o->v0 = o->kp = o->distance = NAN;
    o->kd = SR_TRACK_KD_DEFAULT;
    o->tmax = SR_TRACK_TAU_MAX_DEFAULT;
    o->tmin = SR_TRACK_TAU_MIN_DEFAULT;
    int c, stop;
    while ((c = sr_cli_next_option(&o->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, run_longopts,
                                   &stop)) != SR_CLI_END) {
        if (c == SR_CLI_STOP)
            return stop;
        int rc = parse_one(o, c, optarg);
        if (rc)
            return rc;
    }
    if (optind + 1 != argc)
        return sr_cli_usage_error(&o->cli, "expected one PROFILE argument");
    o->profile = argv[optind];
    if (!o->cli.output)
        return sr_cli_usage_error(&o->cli, "-o SIMRUN is required");
    if (o->drive == D_NONE)
        return sr_cli_usage_error(&o->cli, "choose a driver input: --speed, --pd, --drive torque|track "
                                           "--from RUN, --torque-table or --coast");
    if ((o->drive == D_TORQUE || o->drive == D_TRACK) && !o->from)
        return sr_cli_usage_error(&o->cli, "--drive %s needs --from RUN",
                                  o->drive == D_TORQUE ? "torque" : "track");
    if (o->from && o->drive != D_TORQUE && o->drive != D_TRACK)
        return sr_cli_usage_error(&o->cli, "--from RUN goes with --drive torque or --drive track");
    if (o->on_profile && (!o->from || !isnan(o->distance)))
        return sr_cli_usage_error(&o->cli, "--on-profile goes with --from RUN (and no --distance)");
    sr_cli_finish(&o->cli);
    return -1;
}

/* Values consistent, output free: 0 or the exit code (the message printed). */
static int check_run_opts(const run_opts *o)
{
    sr_error err;
    sr_error_clear(&err);
    if (sr_path_exists(o->cli.output) && !o->cli.force) {
        sr_error_set(&err, SR_E_EXISTS, o->cli.output, -1, -1, "output exists (use --force to overwrite)");
        sr_error_print(&err);
        return 1;
    }
    if (!(o->tmax > o->tmin) || (!isnan(o->kp) && o->kp < 0) || o->kd < 0) {
        sr_error_set(&err, SR_E_INVALID, NULL, -1, -1,
                     "controller: need --tau-max > --tau-min and gains >= 0");
        sr_error_print(&err);
        return 1;
    }
    if (!isnan(o->distance) && o->distance < 0) {
        sr_error_set(&err, SR_E_INVALID, NULL, -1, -1, "--distance %g m must be >= 0", o->distance);
        sr_error_print(&err);
        return 1;
    }
    return 0;
}

/* What the run reads and owns besides the options. */
typedef struct run_inputs {
    sr_profile prof;
    sr_run *src;              /* the --from run */
    double *tt, *tx, *tv;     /* torque table (tt, tx) or track reference (tt, tx, tv) */
    size_t tn;
    double end_distance;      /* m, the --from run's end distance (NaN: none) */
    /* --from: how the run covers it */
    double field_x0;          /* m, trail abscissa of RUN's start (extra.trail/sim.x_start, else 0) */
    double join_t;            /* s, RUN's time at which the run starts (track; 0 under torque) */
    double join_x;            /* m, RUN's distance travelled by then */
    double stop;              /* m, distance this run travels before it is cut (NaN: none) */
    const char *cut;          /* why it stops there: "field end" or "profile end" */
} run_inputs;

static void run_inputs_free(run_inputs *in)
{
    sr_profile_free(&in->prof);
    sr_run_free(in->src);
    free(in->tt);
    free(in->tx);
    free(in->tv);
}

/* The drive of cfg from the options and the inputs (read here). */
static sr_status setup_drive(const run_opts *o, sr_sim_config *cfg, run_inputs *in, sr_error *err)
{
    sr_drive *d = &cfg->drive;
    sr_status st = SR_OK;
    in->end_distance = NAN;
    d->kd = o->kd;
    d->tau_ff = o->ff;
    d->tau_max = o->tmax;
    d->tau_min = o->tmin;
    if (o->drive == D_SPEED || o->drive == D_PD) {
        d->mode = o->drive == D_SPEED ? SR_DRIVE_SPEED_P : SR_DRIVE_SPEED_PD;
        d->v_target = o->speed;
        d->kp = isnan(o->kp) ? (o->drive == D_SPEED ? 500.0 : SR_TRACK_KP_DEFAULT) : o->kp;
        cfg->v0 = isnan(o->v0) ? o->speed : o->v0;
        return SR_OK;
    }
    if (o->drive == D_TABLE) {
        st = read_table(o->table, &in->tt, &in->tx, &in->tn, err);
        d->mode = SR_DRIVE_TORQUE_TABLE;
    } else if (o->drive == D_COAST) {
        d->mode = SR_DRIVE_NONE;
    } else {
        st = sr_run_read(o->from, true, &in->src, err);
        if (!st && o->drive == D_TORQUE) {
            st = sr_sim_torque_from_run(in->src, o->from, &in->tt, &in->tx, &in->tn, err);
            d->mode = SR_DRIVE_TORQUE_TABLE;
        } else if (!st) {
            st = sr_sim_track_from_run(in->src, o->from, &in->tt, &in->tx, &in->tv, &in->tn, err);
            if (!st) {
                double brake = d->brake_torque, on = d->brake_on, off = d->brake_off;
                sr_drive_track_init(d, in->tt, in->tx, in->tv, in->tn);
                d->brake_torque = brake;
                d->brake_on = on;
                d->brake_off = off;
                d->kd = o->kd;
                d->tau_ff = o->ff;
                d->tau_max = o->tmax;
                d->tau_min = o->tmin;
                if (!isnan(o->kp))
                    d->kp = o->kp;
            }
        }
        if (!st) {
            const sr_channel *vx = sr_run_find(in->src, "Vxl");
            double vfirst = vx && vx->n > 0 && isfinite(vx->data[0]) ? vx->data[0] : 0.0;
            cfg->v0 = !isnan(o->v0) ? o->v0 : vfirst;
            in->end_distance = sr_sim_run_distance(in->src);
        }
    }
    if (st)
        return st;
    if (d->mode == SR_DRIVE_TORQUE_TABLE) {
        d->table_t = in->tt;
        d->table_tau = in->tx;
        d->table_n = in->tn;
    }
    if (o->drive == D_TABLE || o->drive == D_COAST)
        cfg->v0 = isnan(o->v0) ? 0.0 : o->v0;
    return SR_OK;
}

/* How far the run goes: cfg->distance / cfg->duration. With --from and no
 * --distance the run lasts as long as its input (trimmed later at the end
 * distance); under speed control the whole profile. */
static sr_status setup_extent(const run_opts *o, sr_sim_config *cfg, const sr_vehicle *v,
                              const run_inputs *in, sr_error *err)
{
    cfg->distance = isnan(o->distance) ? 0.0 : o->distance;
    if (!isnan(o->distance))
        return SR_OK;
    if (o->from && in->tn)
        cfg->duration = in->tt[in->tn - 1];
    if (o->drive != D_SPEED && o->drive != D_PD)
        return SR_OK;
    sr_sim *s = NULL;
    sr_status st = sr_sim_new(v, cfg, &s, err);
    if (st)
        return st;
    double xs, dmax;
    sr_sim_profile_span(s, &xs, &dmax);
    sr_sim_free(s);
    if (!(dmax > 0.05))
        return sr_error_set(err, SR_E_RANGE, o->profile, -1, -1, "profile too short for the vehicle");
    cfg->distance = dmax - 0.01;
    return SR_OK;
}

/* The run may not leave its profile: the samples written (after the cut
 * at the end distance) must stay on it (core/profile.c would extend it
 * flat, silently; issue 13). */
static sr_status check_on_profile(const run_opts *o, const sr_sim *s, const sr_run *run, sr_error *err)
{
    double xs, dmax;
    sr_sim_profile_span(s, &xs, &dmax);
    const sr_channel *xg = sr_run_find(run, "Xg");
    if (!xg || xg->n < 1 || !isfinite(dmax))
        return SR_OK;
    double far = 0.0;
    for (int64_t i = 0; i < xg->n; i++)
        far = fmax(far, xg->data[i] - xg->data[0]);
    if (far <= dmax + 1e-6)
        return SR_OK;
    return sr_error_set(err, SR_E_RANGE, o->profile, -1, -1,
                        "the profile is too short for this run: it allows %.2f m from the start "
                        "x = %.2f m, the run travelled %.2f m%s (a profile is never extended)",
                        dmax, xs, far, o->from ? " before reaching its input's end distance" : "");
}

/* Trail abscissa at which a run store starts: extra.trail.x_start or
 * extra.sim.x_start (what validate aligns on, align.h), else 0. */
static double run_x_start(const sr_run *r)
{
    const char *keys[] = {"trail", "sim"};
    for (size_t k = 0; k < 2; k++) {
        const cJSON *o = r->extra ? cJSON_GetObjectItemCaseSensitive(r->extra, keys[k]) : NULL;
        const cJSON *x = o ? cJSON_GetObjectItemCaseSensitive(o, "x_start") : NULL;
        if (cJSON_IsNumber(x) && isfinite(x->valuedouble))
            return x->valuedouble;
    }
    return 0.0;
}

/* With --from: where the run joins RUN and where it stops. The run starts
 * at xs on the profile (the first place that carries the whole vehicle).
 * Under track it joins RUN when RUN's position reaches xs, at RUN's speed
 * there, so both ride the same stretch at the same time and speed (the
 * reference is shifted to start there); under torque it starts from rest
 * at t = 0, as the field run did (the seed's §4.3 replay). It stops at
 * RUN's end distance, or with --on-profile where the profile ends. */
static sr_status plan_from(const run_opts *o, sr_sim_config *cfg, const sr_vehicle *v,
                           run_inputs *in, sr_error *err)
{
    in->stop = NAN;
    in->field_x0 = run_x_start(in->src);
    in->join_t = in->join_x = 0.0;
    sr_sim *s = NULL;
    sr_status st = sr_sim_new(v, cfg, &s, err);
    if (st)
        return st;
    double xs, dmax;
    sr_sim_profile_span(s, &xs, &dmax);
    sr_sim_free(s);
    if (o->drive == D_TRACK && xs > in->field_x0) {
        size_t j = 0;
        while (j + 1 < in->tn && in->tx[j] - in->tx[0] < xs - in->field_x0)
            j++;
        if (j + 1 >= in->tn)
            return sr_error_set(err, SR_E_RANGE, o->from, -1, -1,
                                "the run never reaches x = %.2f m, where the simulation starts on %s",
                                xs, o->profile);
        in->join_t = in->tt[j];
        in->join_x = in->tx[j] - in->tx[0];
        size_t m = in->tn - j;
        for (size_t i = 0; i < m; i++) {
            in->tt[i] = in->tt[i + j] - in->join_t;
            in->tx[i] = in->tx[i + j];
            in->tv[i] = in->tv[i + j];
        }
        in->tn = m;
        sr_drive_track_init(&cfg->drive, in->tt, in->tx, in->tv, in->tn);
        cfg->drive.brake_torque = o->cfg.drive.brake_torque;
        cfg->drive.brake_on = o->cfg.drive.brake_on - in->join_t;
        cfg->drive.brake_off = o->cfg.drive.brake_off - in->join_t;
        cfg->drive.kd = o->kd;
        cfg->drive.tau_ff = o->ff;
        cfg->drive.tau_max = o->tmax;
        cfg->drive.tau_min = o->tmin;
        if (!isnan(o->kp))
            cfg->drive.kp = o->kp;
        if (isnan(o->v0))
            cfg->v0 = in->tv[0];
    }
    cfg->duration = in->tt[in->tn - 1];
    if (isfinite(in->end_distance)) {
        in->stop = in->end_distance - in->join_x;
        in->cut = "field end";
    }
    /* margin: the cut falls on the first sample past stop (4.4 cm at 22 m/s, 500 Hz) */
    if (o->on_profile && isfinite(dmax) && !(in->stop <= dmax - 0.1)) {
        in->stop = dmax - 0.1;
        in->cut = "profile end";
    }
    return SR_OK;
}

static void update_meta(sr_run *run, const run_opts *o, const run_inputs *in)
{
    cJSON *m = run->extra ? cJSON_GetObjectItemCaseSensitive(run->extra, "sim") : NULL;
    if (!m)
        return;
    const sr_channel *xg = sr_run_find(run, "Xg");
    if (xg && xg->n > 0) {
        cJSON_DeleteItemFromObject(m, "distance");
        cJSON_DeleteItemFromObject(m, "duration");
        sr_json_add_number(m, "distance", xg->data[xg->n - 1] - xg->data[0]);
        sr_json_add_number(m, "duration", sr_channel_time(xg, xg->n - 1) - xg->t0);
    }
    if (o->from) {
        cJSON_AddStringToObject(m, "drive_from", o->from);
        sr_json_add_number(m, "field_end_distance", in->end_distance);
        sr_json_add_number(m, "field_x_start", in->field_x0);
        sr_json_add_number(m, "join_t", in->join_t);
        sr_json_add_number(m, "join_x", in->join_x);
        if (in->cut)
            cJSON_AddStringToObject(m, "cut", in->cut);
    }
}

/* Under track the run's clock is RUN's: its samples start at join_t. */
static void shift_time(sr_run *run, double dt)
{
    for (size_t c = 0; c < run->nchannels && dt != 0; c++)
        run->channels[c].t0 += dt;
}

static int run_sim(const run_opts *o)
{
    sr_error err;
    sr_error_clear(&err);
    sr_vehicle *v = NULL;
    int rc = sr_vehicle_opts_load(&o->vo, &v);
    if (rc)
        return rc;
    run_inputs in;
    memset(&in, 0, sizeof in);
    sr_sim_config cfg = o->cfg;
    sr_run *run = NULL;
    sr_sim *s = NULL;
    sr_sim_stats stats;
    sr_status st = sr_profile_read(o->profile, &in.prof, &err);
    cfg.ground.profile = &in.prof;
    if (!st)
        st = setup_drive(o, &cfg, &in, &err);
    if (!st)
        st = setup_extent(o, &cfg, v, &in, &err);
    if (!st && o->from && isnan(o->distance))
        st = plan_from(o, &cfg, v, &in, &err);
    if (!st)
        st = sr_sim_new(v, &cfg, &s, &err);
    if (!st && !(run = sr_run_new(o->id)))
        st = sr_error_set(&err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
    if (!st) {
        snprintf(run->source, sizeof run->source, "%s", o->profile);
        st = sr_sim_run(s, NULL, run, &stats, &err);
        if (st && !err.file[0])
            snprintf(err.file, sizeof err.file, "%s", o->profile);
    }
    if (!st && o->from && isnan(o->distance))
        sr_sim_trim_at_distance(run, in.stop);
    if (!st)
        st = check_on_profile(o, s, run, &err);
    if (!st) {
        update_meta(run, o, &in);
        shift_time(run, in.join_t);
        st = sr_run_write(run, o->cli.output, o->cli.force, &err);
    }
    if (!st && !o->cli.quiet) {
        const sr_channel *azb = sr_run_find(run, "Azb"), *xg = sr_run_find(run, "Xg");
        double dist = xg && xg->n ? xg->data[xg->n - 1] - xg->data[0] : stats.distance;
        double t_end = xg && xg->n ? sr_channel_time(xg, xg->n - 1) - xg->t0 : stats.t_end;
        printf("%s: %.2f m in %.3f s, %lld samples at %g Hz; %llu steps, %llu RHS evaluations (%s); "
               "rms Azb %.3f m/s^2; peak penetration %.1f mm\n",
               o->cli.output, dist, t_end, azb ? (long long)azb->n : 0LL, cfg.rate,
               (unsigned long long)stats.steps, (unsigned long long)stats.rhs_evals,
               sr_stepper_name(cfg.stepper), azb ? sr_rms(azb->data, (size_t)azb->n) : NAN,
               1e3 * stats.pen_max);
    }
    if (st)
        sr_error_print(&err);
    sr_sim_free(s);
    sr_run_free(run);
    run_inputs_free(&in);
    sr_vehicle_free(v);
    return st ? sr_status_exit_code(st) : 0;
}

int sr_sim_cmd_run(int argc, char **argv)
{
    run_opts o;
    int rc = parse_run_opts(&o, argc, argv);
    if (rc >= 0)
        return rc;
    rc = check_run_opts(&o);
    return rc ? rc : run_sim(&o);
}
