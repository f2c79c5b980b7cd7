/* cmd.h — the subcommands of snowride-reconstruct (private to the program). */
#ifndef SNOWRIDE_RECONSTRUCT_CMD_H
#define SNOWRIDE_RECONSTRUCT_CMD_H

#include "snowride/cli.h"
#include "snowride/strapdown.h"

int sr_reconstruct_cmd_profile(int argc, char **argv);
int sr_reconstruct_cmd_motion(int argc, char **argv);

/* The strapdown options both commands take; ids above each command's own. */
enum { RC_OPT_THETA0 = SR_OPT_FIRST_FREE + 0x80, RC_OPT_THETA1, RC_OPT_NOALIGN, RC_OPT_NOZUPT };
#define RC_STRAPDOWN_LONGOPTS                                   \
    {"theta0", required_argument, 0, RC_OPT_THETA0},            \
    {"theta1", required_argument, 0, RC_OPT_THETA1},            \
    {"no-align", no_argument, 0, RC_OPT_NOALIGN},               \
    {"no-zupt", no_argument, 0, RC_OPT_NOZUPT}

/* Handle one of them: --theta0/--theta1 DEG (stored in radians in *theta0,
 * *theta1), --no-align and --no-zupt (sd->align, sd->zupt). Returns 1 when
 * handled, 0 when c is not one of them, -1 on a malformed number (message
 * printed; exit 2). */
int rc_strapdown_option(const sr_cli *cli, int c, const char *arg, double *theta0,
                        double *theta1, sr_strapdown_opts *sd);

/* The input files in[0..n) exist: 0, else 1 with the first missing one
 * named on stderr. */
int rc_inputs_exist(const char *const *in, int n);

#endif
