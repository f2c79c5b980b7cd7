/* cli.c — the common options, so every program behaves alike. */
#include "snowride/cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>

#include "snowride/log.h"
#include "snowride/status.h"

void sr_cli_init(sr_cli *cli, const sr_program *prog, int argc, char **argv)
{
    (void)argc;
    (void)argv;
    memset(cli, 0, sizeof *cli);
    cli->prog = prog;
    /* GSL must report through status codes, never abort (CONVENTIONS.md 4). */
    gsl_set_error_handler_off();
    sr_log_init(prog->name);
    optind = 1;
    opterr = 1;
}

void sr_cli_print_help(const sr_program *prog)
{
    printf("%s — %s\n\n%s", prog->name, prog->purpose, prog->usage);
    size_t len = strlen(prog->usage);
    if (len && prog->usage[len - 1] != '\n')
        putchar('\n');
    sr_cli_print_common_help(stdout);
}

void sr_cli_print_common_help(FILE *out)
{
    fprintf(out, "\nCommon options (every program and command):\n"
                 "  -h, --help       print this help and exit\n"
                 "  -V, --version    print the version and exit\n"
                 "  -v, --verbose    more messages on stderr (repeat for debug)\n"
                 "  -q, --quiet      errors only: no summary or progress lines\n"
                 "  -o, --output P   output path\n"
                 "      --force      overwrite an existing output (never done otherwise)\n"
                 "      --progress   show progress on stderr even when it is not a terminal\n"
                 "\nExit status: 0 success, 1 bad input or failed check, 2 usage error, 3 internal error.\n");
}

int sr_cli_common(sr_cli *cli, int opt, const char *arg)
{
    switch (opt) {
    case 'h':
        sr_cli_print_help(cli->prog);
        return SR_CLI_EXIT_OK;
    case 'V':
    case SR_OPT_VERSION:
        printf("%s %s\n", cli->prog->name, SR_VERSION);
        return SR_CLI_EXIT_OK;
    case 'v':
        cli->verbose++;
        return SR_CLI_HANDLED;
    case 'q':
        cli->quiet = true;
        return SR_CLI_HANDLED;
    case 'o':
        cli->output = arg;
        return SR_CLI_HANDLED;
    case SR_OPT_FORCE:
        cli->force = true;
        return SR_CLI_HANDLED;
    case SR_OPT_PROGRESS:
        cli->progress = true;
        return SR_CLI_HANDLED;
    case '?':
    case ':':
        fprintf(stderr, "Try '%s --help'.\n", cli->prog->name);
        return SR_CLI_EXIT_USAGE;
    default:
        return SR_CLI_UNKNOWN;
    }
}

void sr_cli_finish(sr_cli *cli)
{
    if (cli->quiet)
        sr_log_set_level(SR_LOG_QUIET);
    else if (cli->verbose >= 2)
        sr_log_set_level(SR_LOG_DEBUG);
    else if (cli->verbose == 1)
        sr_log_set_level(SR_LOG_INFO);
    else
        sr_log_set_level(SR_LOG_WARN);
    sr_progress_enable(cli->progress);
}

int sr_cli_usage_error(const sr_cli *cli, const char *fmt, ...)
{
    fprintf(stderr, "%s: ", cli->prog->name);
    if (fmt) {
        va_list ap;
        va_start(ap, fmt);
        vfprintf(stderr, fmt, ap);
        va_end(ap);
    } else {
        fputs("invalid usage", stderr);
    }
    fprintf(stderr, "\nTry '%s --help'.\n", cli->prog->name);
    return SR_EXIT_USAGE;
}

bool sr_cli_parse_double(const sr_cli *cli, const char *opt, const char *arg, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = arg ? strtod(arg, &end) : NAN;
    if (!arg || end == arg || *end != '\0' || errno == ERANGE || !isfinite(v)) {
        sr_cli_usage_error(cli, "option %s expects a number, got '%s'", opt, arg ? arg : "");
        return false;
    }
    *out = v;
    return true;
}

bool sr_cli_parse_long(const sr_cli *cli, const char *opt, const char *arg, long *out)
{
    char *end = NULL;
    errno = 0;
    long v = arg ? strtol(arg, &end, 10) : 0;
    if (!arg || end == arg || *end != '\0' || errno == ERANGE) {
        sr_cli_usage_error(cli, "option %s expects an integer, got '%s'", opt, arg ? arg : "");
        return false;
    }
    *out = v;
    return true;
}

bool sr_cli_parse_pair(const sr_cli *cli, const char *opt, const char *arg, double *a, double *b)
{
    char *end = NULL;
    errno = 0;
    double x = arg ? strtod(arg, &end) : NAN;
    if (!arg || end == arg || *end != ',' || !isfinite(x)) {
        sr_cli_usage_error(cli, "option %s expects two numbers 'a,b', got '%s'", opt, arg ? arg : "");
        return false;
    }
    const char *second = end + 1;
    double y = strtod(second, &end);
    if (end == second || *end != '\0' || !isfinite(y) || errno == ERANGE) {
        sr_cli_usage_error(cli, "option %s expects two numbers 'a,b', got '%s'", opt, arg);
        return false;
    }
    *a = x;
    *b = y;
    return true;
}
