/* main.c — snowride-reconstruct: trail profiles from the ski IMU and the
 * frame CM motion (seed §2.5.1, §2.5.2). Thin: the work is in the library
 * (trail_rebuild.h, motion.h); the subcommands parse options (cmd_*.c). */
#include "snowride/cli.h"
#include "cmd.h"

static const sr_program prog = {
    "snowride-reconstruct",
    "rebuild trail profiles from the ski IMU and the frame CM motion from the frame sensors",
    "Usage:\n"
    "  snowride-reconstruct profile RUN --geometry SKI.json --survey SURVEY.csv\n"
    "        [--limits t0,t1 | --events] [--drift endpoints|survey] [--spacing 0.05]\n"
    "        [--erd] -o PROFILE.csv\n"
    "  snowride-reconstruct motion RUN --geometry SENSORS.json [--force]\n"
    "  snowride-reconstruct COMMAND --help     options of one command\n"};

static const sr_subcommand commands[] = {
    {"profile", sr_reconstruct_cmd_profile},
    {"motion", sr_reconstruct_cmd_motion},
};

int main(int argc, char **argv)
{
    return sr_cli_dispatch(&prog, commands, sizeof commands / sizeof commands[0],
                           "profile or motion", argc, argv);
}
