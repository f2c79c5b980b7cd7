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

/* Option c when it is one of SR_MODAL_LONGOPTS, as an apply function of
 * sr_cli_parse_options takes it: SR_CLI_TAKEN (--driver into
 * fo->driver_locked), the usage exit code for a bad --driver value, or
 * SR_CLI_UNKNOWN for the command's own options. */
static inline int sr_modal_args_option(const sr_cli *cli, int c, const char *arg, sr_modal_args *a,
                                       sr_full_opts *fo)
{
    switch (c) {
    case SR_MODAL_OPT_LINEAR: a->linear = true; return SR_CLI_TAKEN;
    case SR_MODAL_OPT_CONFIG: a->config = arg; return SR_CLI_TAKEN;
    case SR_MODAL_OPT_SET: a->sets[a->nsets++] = arg; return SR_CLI_TAKEN;
    case SR_MODAL_OPT_DRIVER:
        if (strcmp(arg, "locked") && strcmp(arg, "free"))
            return sr_cli_usage_error(cli, "--driver expects locked or free, got '%s'", arg);
        fo->driver_locked = !strcmp(arg, "locked");
        return SR_CLI_TAKEN;
    default: return SR_CLI_UNKNOWN;
    }
}

/* The operand after the options: the full model's vehicle file (at most
 * one; none with --linear). SR_CLI_GO_ON, or the usage exit code. */
static inline int sr_modal_vehicle_operand(const sr_cli *cli, int argc, char **argv,
                                           const sr_modal_args *a, sr_full_opts *fo)
{
    if (optind + 1 < argc || (a->linear && optind < argc))
        return sr_cli_usage_error(cli, "at most one vehicle file, none with --linear ('%s')",
                                  argv[optind]);
    fo->vehicle = optind < argc ? argv[optind] : NULL;
    return SR_CLI_GO_ON;
}

#endif
