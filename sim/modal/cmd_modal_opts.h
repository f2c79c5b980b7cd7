/* cmd_modal_opts.h — the model options that the modal subcommands impulse
 * and sine share: which model they shake (--linear: the 2-DOF model of
 * eq. 4.1 with --config and --set; otherwise the full model, --set then
 * naming vehicle parameters) and the driver (--driver locked|free).
 * Header-only, as cmd_vehicle_opts.h, so it stays out of the library. */
#ifndef SNOWRIDE_CMD_MODAL_OPTS_H
#define SNOWRIDE_CMD_MODAL_OPTS_H

#include <getopt.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/cli.h"
#include "snowride/modal_full.h"

/* Ids above each command's own option ids. */
enum { SR_MODAL_OPT_LINEAR = SR_OPT_FIRST_FREE + 0x80, SR_MODAL_OPT_CONFIG, SR_MODAL_OPT_SET,
       SR_MODAL_OPT_DRIVER };
#define SR_MODAL_LONGOPTS                                                   \
    {"linear", no_argument, 0, SR_MODAL_OPT_LINEAR},                        \
    {"config", required_argument, 0, SR_MODAL_OPT_CONFIG},                  \
    {"set", required_argument, 0, SR_MODAL_OPT_SET},                        \
    {"driver", required_argument, 0, SR_MODAL_OPT_DRIVER}

typedef struct sr_modal_args {
    bool linear;          /* --linear */
    const char *config;   /* --config NAME (Table 4.8), default "original" */
    const char **sets;    /* --set KEY=VALUE, in the order given */
    size_t nsets;
} sr_modal_args;

/* Room for every --set of argc arguments; false when out of memory. */
static inline bool sr_modal_args_init(sr_modal_args *a, int argc)
{
    a->linear = false;
    a->config = "original";
    a->nsets = 0;
    a->sets = calloc((size_t)argc + 1, sizeof *a->sets);
    return a->sets != NULL;
}

static inline void sr_modal_args_free(sr_modal_args *a)
{
    free(a->sets);
    a->sets = NULL;
}

/* Handle option c when it is one of SR_MODAL_LONGOPTS (true) — --driver
 * into fo->driver_locked; a bad --driver value sets *rc to the usage exit
 * code — or leave it to the caller (false). */
static inline bool sr_modal_args_option(const sr_cli *cli, int c, const char *arg,
                                        sr_modal_args *a, sr_full_opts *fo, int *rc)
{
    switch (c) {
    case SR_MODAL_OPT_LINEAR: a->linear = true; return true;
    case SR_MODAL_OPT_CONFIG: a->config = arg; return true;
    case SR_MODAL_OPT_SET: a->sets[a->nsets++] = arg; return true;
    case SR_MODAL_OPT_DRIVER:
        if (!strcmp(arg, "locked") || !strcmp(arg, "free"))
            fo->driver_locked = !strcmp(arg, "locked");
        else
            *rc = sr_cli_usage_error(cli, "--driver expects locked or free, got '%s'", arg);
        return true;
    default: return false;
    }
}

/* The option loop of impulse and sine: the common options, then
 * SR_MODAL_LONGOPTS, then the command's own through own(o, c, rc) (false:
 * a malformed value, exit 2). Returns the exit code to stop with, or -1 to
 * go on (sr_cli_finish done). */
static inline int sr_modal_parse_options(sr_cli *cli, int argc, char **argv, const struct option *opts,
                                         sr_modal_args *a, sr_full_opts *fo,
                                         bool (*own)(void *o, int c, int *rc), void *o)
{
    int c, rc = -1;
    while (rc < 0 && (c = sr_cli_next_option(cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts, &rc)) !=
                         SR_CLI_END) {
        if (c == SR_CLI_STOP)
            break;
        if (sr_modal_args_option(cli, c, optarg, a, fo, &rc))
            continue;
        if (!own(o, c, &rc))
            rc = SR_EXIT_USAGE;
    }
    if (rc >= 0)
        return rc;
    sr_cli_finish(cli);
    return -1;
}

#endif
