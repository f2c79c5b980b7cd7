/* cmd_motion.c — `snowride-reconstruct motion`: options only; the work is
 * sr_motion_rebuild_dir (motion.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "snowride/cli.h"
#include "snowride/fsutil.h"
#include "snowride/motion.h"
#include "snowride/status.h"
#include "cmd.h"

static const sr_program prog = {
    "snowride-reconstruct motion",
    "rebuild the frame CM motion (Vxl, Vzl, Xg, Zg, phi_c) from Azl, Axl, phi_pc (seed 2.5.2)",
    "Usage: snowride-reconstruct motion RUN --geometry SENSORS.json [--force]\n"
    "\n"
    "Adds the channels Vxl, Vzl (m/s, frame axes), Xg, Zg (m, inertial, from the start\n"
    "position) and phi_c (rad, positive nose-down) to the run store RUN, in place.\n"
    "\n"
    "Options:\n"
    "  --geometry F     frame sensor geometry JSON (lever arms from the CM; required)\n"
    "  --theta0 DEG     initial frame inclination, deg (default: run.json\n"
    "                   extra.measured.inclination_start_deg; required one way or other)\n"
    "  --theta1 DEG     final inclination, deg (default: extra.measured.inclination_end_deg):\n"
    "                   with theta0, the closure that weighs into the constant gyro\n"
    "                   bias with the rests' mean rate\n"
    "  --final X,Z      CM position at the final stop, m (default:\n"
    "                   extra.measured.final_position_m; none: no endpoint correction)\n"
    "  --no-align       no static alignment on the initial rest\n"
    "  --no-zupt        no zero-velocity update on the final stop\n"
    "  --force          replace rebuilt channels already in the run\n"};

enum { O_GEOM = SR_OPT_FIRST_FREE, O_FINAL };

/* the command's options (GMT module shape: parse, check, run) */
typedef struct motion_cmd {
    sr_cli cli;
    sr_motion_opts o;
    const char *run, *geom;
} motion_cmd;

/* argv -> options; -1 to go on, else the exit status */
static int motion_parse(int argc, char **argv, motion_cmd *p)
{
    memset(p, 0, sizeof *p);
    sr_cli_init(&p->cli, &prog, argc, argv);
    static const struct option opts[] = {
        SR_CLI_COMMON_LONGOPTS,
        RC_STRAPDOWN_LONGOPTS,
        {"geometry", required_argument, 0, O_GEOM},
        {"final", required_argument, 0, O_FINAL},
        {0, 0, 0, 0}};
    sr_motion_opts_default(&p->o);
    int c, stop;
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
        case O_FINAL:
            if (!sr_cli_parse_pair(&p->cli, "--final", optarg, &p->o.final_x, &p->o.final_z))
                return 2;
            break;
        default: return sr_cli_usage_error(&p->cli, NULL);
        }
    }
    sr_cli_finish(&p->cli);
    if (optind + 1 != argc)
        return sr_cli_usage_error(&p->cli, optind >= argc ? "missing RUN" : "more than one RUN");
    p->run = argv[optind];
    if (!p->geom)
        return sr_cli_usage_error(&p->cli, "--geometry is required");
    if (p->cli.output)
        return sr_cli_usage_error(&p->cli, "motion writes into RUN; -o is not used");
    p->o.replace = p->cli.force;
    return -1;
}

/* the inputs exist (exit 1 naming the one missing) */
static int motion_check(const motion_cmd *p)
{
    const char *in[2] = {p->run, p->geom};
    return rc_inputs_exist(in, 2);
}

static int motion_run(const motion_cmd *p)
{
    sr_error err;
    sr_error_clear(&err);
    sr_motion_summary sum;
    sr_status st = sr_motion_rebuild_dir(p->run, p->geom, &p->o, &sum, &err);
    if (st) {
        sr_error_print(&err);
        return sr_status_exit_code(st);
    }
    if (!p->cli.quiet)
        printf("motion %s: %.2f m travelled, endpoint correction %s (x_scale %.5f), gyro bias "
               "%.3g rad/s, final-stop velocity removed %.3g/%.3g m/s\n",
               p->run, sum.distance, sum.endpoint_corrected ? "yes" : "no", sum.x_scale,
               sum.gyro_bias, sum.zupt_vx, sum.zupt_vz);
    return 0;
}

int sr_reconstruct_cmd_motion(int argc, char **argv)
{
    motion_cmd p;
    int rc = motion_parse(argc, argv, &p);
    if (rc >= 0)
        return rc;
    if ((rc = motion_check(&p)))
        return rc;
    return motion_run(&p);
}
