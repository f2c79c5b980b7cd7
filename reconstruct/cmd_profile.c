/* cmd_profile.c — `snowride-reconstruct profile`: options only; the work is
 * sr_trail_rebuild_files (trail_rebuild.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "snowride/cli.h"
#include "snowride/fsutil.h"
#include "snowride/log.h"
#include "snowride/status.h"
#include "snowride/trail_rebuild.h"
#include "cmd.h"

static const sr_program prog = {
    "snowride-reconstruct profile",
    "rebuild a trail segment's profile from the ski IMU recording (seed 2.5.1)",
    "Usage: snowride-reconstruct profile RUN --geometry SKI.json --survey SURVEY.csv\n"
    "           [--limits t0,t1 | --events] [--drift endpoints|survey] [--spacing 0.05]\n"
    "           [--erd] -o PROFILE.csv\n"
    "\n"
    "RUN is a run store (snowride-ingest output) with Az_ski, Ax_ski, phi_ski at one rate.\n"
    "Writes PROFILE.csv (x_m,z_m at constant spacing from the first limit), its drift\n"
    "report PROFILE-stem.drift.json and, with --erd, PROFILE-stem.erd.\n"
    "\n"
    "Options:\n"
    "  --geometry F     ski sensor geometry JSON (lever arms, pivot height; required)\n"
    "  --survey F       survey CSV: x_m,z_m points, protractor inclinations (required)\n"
    "  --limits A,B     segment limits in s from the run start (default: --events)\n"
    "  --events         limits = first and last 'flag' event of the run (default)\n"
    "  --event-name N   event name used by --events (default flag)\n"
    "  --drift M        endpoints: the seed's linear X/Z scaling to the two ends;\n"
    "                   survey: corrected through every survey point (default survey)\n"
    "  --fit F          survey correction: auto (string-line survey: spline, else\n"
    "                   linear), linear (piecewise linear), spline (smoothing spline\n"
    "                   with the survey's sigma_m) (default auto)\n"
    "  --spacing D      output spacing, m (default 0.05, the seed's)\n"
    "  --theta0 DEG     initial ski inclination, deg, positive nose-down\n"
    "                   (default: the survey's inclination_start_deg)\n"
    "  --theta1 DEG     final inclination, deg (default: the survey's inclination_end_deg):\n"
    "                   with theta0, the closure that weighs into the constant gyro bias\n"
    "                   with the rests' mean rate\n"
    "  --theta1-correct the closure alone sets the gyro bias (the seed's linear\n"
    "                   gyro-bias correction)\n"
    "  --aa-delay S     IMU anti-alias filter delay against the switch, s (default\n"
    "                   0.0154: 6-pole Butterworth at 40 Hz, Table 2.2)\n"
    "  --no-bridging    no bridging compensation of the survey points\n"
    "  --no-align       no static alignment on the initial rest\n"
    "  --no-zupt        no zero-velocity update on the final stop\n"
    "  --rest-start S   length of the initial rest, s (default: found from the data,\n"
    "                   up to the first flag)\n"
    "  --rest-end S     length of the final rest, s (default: found from the data)\n"
    "  --incl-sigma DEG protractor reading error, weighs the closure theta1 - theta0\n"
    "                   against the rests in the gyro bias (default 0.05)\n"
    "  --no-smoother    the classic rebuild: one constant gyro bias from the rests, the\n"
    "                   closure and the length, a ramp zero-velocity update (default: the\n"
    "                   whole-record Kalman filter and RTS smoother, docs/reconstruct.md;\n"
    "                   --theta1-correct, --survey-slopes and --no-zupt act on this path)\n"
    "  --no-length      do not use the segment length as evidence on the gyro bias\n"
    "  --survey-slopes  also fit the gyro bias to the survey's slopes (off: on the\n"
    "                   issue-15 bench it raised the median error)\n"
    "  --z-from-angle   Z from the ski angle along X (dz/dx = -tan theta) instead of\n"
    "                   the doubly integrated accelerations: far better in endpoint mode\n"
    "                   at 12-bit datasheet errors, but blind to the ski's rotations\n"
    "                   about its contacts (several mm on error-free data)\n"
    "  --erd            also write the ERD file (ProVAL, RoadRuf)\n"
    "  -o, --output F   profile CSV to write (required; never overwritten without --force)\n"};

enum { O_GEOM = SR_OPT_FIRST_FREE, O_SURVEY, O_LIMITS, O_EVENTS, O_EVNAME, O_DRIFT, O_FIT,
       O_SPACING, O_ERD, O_T1C, O_AADELAY, O_NOBRIDGE, O_REST0, O_REST1, O_INCLSIG,
       O_NOLENGTH, O_SLOPES, O_ZANGLE, O_NOSMOOTH };

/* the command's options (GMT module shape: parse, check, run) */
typedef struct profile_cmd {
    sr_cli cli;
    sr_trail_opts o;
    const char *run, *geom, *survey;
    bool erd, limits, events;
} profile_cmd;

/* A value option of this command; returns 0 or the exit status (2). */
static int profile_value(profile_cmd *p, int c, const char *arg)
{
    sr_cli *cli = &p->cli;
    sr_trail_opts *o = &p->o;
    sr_error err;
    double deg;
    switch (c) {
    case O_LIMITS:
        p->limits = true;
        return sr_cli_parse_pair(cli, "--limits", arg, &o->t0, &o->t1) ? 0 : 2;
    case O_DRIFT:
        return sr_drift_mode_parse(arg, &o->drift, &err) ? sr_cli_usage_error(cli, "%s", err.what)
                                                         : 0;
    case O_FIT:
        return sr_survey_fit_parse(arg, &o->fit, &err) ? sr_cli_usage_error(cli, "%s", err.what)
                                                       : 0;
    case O_SPACING:
        if (!sr_cli_parse_double(cli, "--spacing", arg, &o->spacing))
            return 2;
        return o->spacing > 0 ? 0 : sr_cli_usage_error(cli, "--spacing must be > 0");
    case O_AADELAY:
        if (!sr_cli_parse_double(cli, "--aa-delay", arg, &o->aa_delay))
            return 2;
        return o->aa_delay >= 0 && o->aa_delay <= 1
                   ? 0
                   : sr_cli_usage_error(cli, "--aa-delay must be within 0 .. 1 s");
    case O_REST0:
    case O_REST1: {
        const char *name = c == O_REST0 ? "--rest-start" : "--rest-end";
        double *dst = c == O_REST0 ? &o->sd.rest_start_s : &o->sd.rest_end_s;
        if (!sr_cli_parse_double(cli, name, arg, dst))
            return 2;
        return *dst >= 0 ? 0 : sr_cli_usage_error(cli, "%s must be >= 0 s", name);
    }
    case O_INCLSIG:
        if (!sr_cli_parse_double(cli, "--incl-sigma", arg, &deg))
            return 2;
        if (!(deg > 0 && deg < 10))
            return sr_cli_usage_error(cli, "--incl-sigma must be within (0, 10) deg");
        o->sd.incl_sigma = deg * M_PI / 180.0;
        return 0;
    default: return sr_cli_usage_error(cli, NULL);
    }
}

/* argv -> options; -1 to go on, else the exit status */
static int profile_parse(int argc, char **argv, profile_cmd *p)
{
    memset(p, 0, sizeof *p);
    sr_cli_init(&p->cli, &prog, argc, argv);
    static const struct option opts[] = {
        SR_CLI_COMMON_LONGOPTS,
        RC_STRAPDOWN_LONGOPTS,
        {"geometry", required_argument, 0, O_GEOM},
        {"survey", required_argument, 0, O_SURVEY},
        {"limits", required_argument, 0, O_LIMITS},
        {"events", no_argument, 0, O_EVENTS},
        {"event-name", required_argument, 0, O_EVNAME},
        {"drift", required_argument, 0, O_DRIFT},
        {"fit", required_argument, 0, O_FIT},
        {"spacing", required_argument, 0, O_SPACING},
        {"erd", no_argument, 0, O_ERD},
        {"theta1-correct", no_argument, 0, O_T1C},
        {"aa-delay", required_argument, 0, O_AADELAY},
        {"no-bridging", no_argument, 0, O_NOBRIDGE},
        {"rest-start", required_argument, 0, O_REST0},
        {"rest-end", required_argument, 0, O_REST1},
        {"incl-sigma", required_argument, 0, O_INCLSIG},
        {"no-length", no_argument, 0, O_NOLENGTH},
        {"no-smoother", no_argument, 0, O_NOSMOOTH},
        {"survey-slopes", no_argument, 0, O_SLOPES},
        {"z-from-angle", no_argument, 0, O_ZANGLE},
        {0, 0, 0, 0}};
    sr_trail_opts_default(&p->o);
    int c, stop, rc;
    while ((c = sr_cli_next_option(&p->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts,
                                   &stop)) != SR_CLI_END) {
        if (c == SR_CLI_STOP)
            return stop;
        int sd = rc_strapdown_option(&p->cli, c, optarg, &p->o.theta0, &p->o.theta1, &p->o.sd);
        if (sd < 0)
            return 2;
        if (sd > 0)
            continue;
        switch (c) {
        case O_GEOM: p->geom = optarg; break;
        case O_SURVEY: p->survey = optarg; break;
        case O_EVENTS: p->events = true; break;
        case O_EVNAME: p->o.event_name = optarg; break;
        case O_ERD: p->erd = true; break;
        case O_T1C: p->o.sd.theta1_correct = true; break;
        case O_NOBRIDGE: p->o.bridging = false; break;
        case O_NOLENGTH: p->o.length_closure = false; break;
        case O_NOSMOOTH: p->o.smoother = false; break;
        case O_SLOPES: p->o.survey_slopes = true; break;
        case O_ZANGLE: p->o.z_from_angle = true; break;
        default:
            if ((rc = profile_value(p, c, optarg)))
                return rc;
        }
    }
    sr_cli_finish(&p->cli);
    if (optind + 1 != argc)
        return sr_cli_usage_error(&p->cli, optind >= argc ? "missing RUN" : "more than one RUN");
    p->run = argv[optind];
    if (!p->geom || !p->survey || !p->cli.output)
        return sr_cli_usage_error(&p->cli, "--geometry, --survey and -o are required");
    if (p->limits && p->events)
        return sr_cli_usage_error(&p->cli, "--limits and --events exclude each other");
    return -1;
}

/* the inputs exist (exit 1 naming the one missing) */
static int profile_check(const profile_cmd *p)
{
    const char *in[3] = {p->run, p->geom, p->survey};
    return rc_inputs_exist(in, 3);
}

static int profile_run(const profile_cmd *p)
{
    sr_error err;
    sr_error_clear(&err);
    sr_drift_report rep;
    sr_status st = sr_trail_rebuild_files(p->run, p->geom, p->survey, &p->o, p->cli.output,
                                          p->erd, p->cli.force, &rep, &err);
    if (st) {
        sr_error_print(&err);
        return sr_status_exit_code(st);
    }
    if (!p->cli.quiet)
        printf("profile %s: %.2f m, drift %s, x_scale %.5f, survey rms residual %.4f m "
               "(before correction %.4f m, %zu points), %zu warning%s\n",
               p->cli.output, rep.length, sr_drift_mode_name(rep.mode), rep.x_scale,
               rep.rms_after, rep.rms_before, rep.n, rep.nwarn, rep.nwarn == 1 ? "" : "s");
    sr_drift_report_free(&rep);
    return 0;
}

int sr_reconstruct_cmd_profile(int argc, char **argv)
{
    profile_cmd p;
    int rc = profile_parse(argc, argv, &p);
    if (rc >= 0)
        return rc;
    if ((rc = profile_check(&p)))
        return rc;
    return profile_run(&p);
}
