/* cli_subcommand.c — what every program and subcommand repeated around
 * sr_cli_common (cli.h, "subcommand dispatch and option loop"): main() of a
 * program made of subcommands, and the getopt loop with the common options
 * (ARCHITECTURE.md "Conventions") already handled. */
#include <stdio.h>
#include <string.h>

#include "snowride/cli.h"
#include "snowride/status.h"

int sr_cli_dispatch(const sr_program *prog, const sr_subcommand *cmds, size_t ncmds,
                    const char *missing, int argc, char **argv)
{
    for (size_t i = 0; argc >= 2 && i < ncmds; i++)
        if (strcmp(argv[1], cmds[i].name) == 0)
            return cmds[i].run(argc - 1, argv + 1);
    sr_cli cli;
    sr_cli_init(&cli, prog, argc, argv);
    if (argc >= 2 && (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help"))) {
        sr_cli_print_help(prog);
        return SR_EXIT_OK;
    }
    if (argc >= 2 && (!strcmp(argv[1], "-V") || !strcmp(argv[1], "--version"))) {
        printf("%s %s\n", prog->name, SR_VERSION);
        return SR_EXIT_OK;
    }
    if (argc < 2)
        return sr_cli_usage_error(&cli, "missing command (%s)", missing);
    return sr_cli_usage_error(&cli, "unknown command '%s'", argv[1]);
}

int sr_cli_next_option(sr_cli *cli, int argc, char **argv, const char *shortopts,
                       const struct option *longopts, int *exit_code)
{
    for (;;) {
        int c = getopt_long(argc, argv, shortopts, longopts, NULL);
        if (c == -1)
            return SR_CLI_END;
        int r = sr_cli_common(cli, c, optarg);
        if (r == SR_CLI_HANDLED)
            continue;
        if (r == SR_CLI_UNKNOWN)
            return c;
        *exit_code = r == SR_CLI_EXIT_OK ? SR_EXIT_OK : SR_EXIT_USAGE;
        return SR_CLI_STOP;
    }
}

int sr_cli_parse_options(sr_cli *cli, int argc, char **argv, const char *shortopts,
                         const struct option *longopts, sr_cli_apply_fn apply, void *opts,
                         int max_operands)
{
    int c, stop;
    while ((c = sr_cli_next_option(cli, argc, argv, shortopts, longopts, &stop)) != SR_CLI_END) {
        if (c == SR_CLI_STOP)
            return stop;
        int r = apply(cli, c, optarg, opts);
        if (r == SR_CLI_UNKNOWN)
            return sr_cli_usage_error(cli, NULL);
        if (r != SR_CLI_TAKEN)
            return r;
    }
    sr_cli_finish(cli);
    if (max_operands >= 0 && argc - optind > max_operands)
        return sr_cli_usage_error(cli, "unexpected argument '%s'", argv[optind + max_operands]);
    return SR_CLI_GO_ON;
}

int sr_cli_take_double(const sr_cli *cli, const char *opt, const char *arg, double *out)
{
    return sr_cli_parse_double(cli, opt, arg, out) ? SR_CLI_TAKEN : SR_EXIT_USAGE;
}

int sr_cli_take_long(const sr_cli *cli, const char *opt, const char *arg, long *out)
{
    return sr_cli_parse_long(cli, opt, arg, out) ? SR_CLI_TAKEN : SR_EXIT_USAGE;
}

int sr_cli_take_pair(const sr_cli *cli, const char *opt, const char *arg, double *a, double *b)
{
    return sr_cli_parse_pair(cli, opt, arg, a, b) ? SR_CLI_TAKEN : SR_EXIT_USAGE;
}
