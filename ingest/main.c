/* snowride-ingest — SoMat SIE and delimited-text logs to calibrated,
 * checked run stores (docs/ingest.md). Dispatches to cmd_<name>.c; the
 * top-level --help is sr_cli_print_help's (common options, exit status). */
#include "cmd.h"
#include "snowride/cli.h"

static const sr_program prog = {
    "snowride-ingest",
    "logger recordings (SoMat SIE, CSV/TSV) to run stores, with QA",
    "usage: snowride-ingest COMMAND [options]   (snowride-ingest COMMAND --help)\n\n"
    "commands:\n"
    "  info FILE                 tests, channels, rates, units, samples, schemas\n"
    "  convert FILE -o RUNDIR    calibrate (--manifest), check, write the run store(s):\n"
    "                            one per test of a multi-test file unless --test N\n"
    "  qa RUNDIR                 run the QA checks on a run store\n"};

static const sr_subcommand commands[] = {
    {"info", sr_ingest_cmd_info},
    {"convert", sr_ingest_cmd_convert},
    {"qa", sr_ingest_cmd_qa},
};

int main(int argc, char **argv)
{
    return sr_cli_dispatch(&prog, commands, sizeof commands / sizeof commands[0],
                           "info, convert or qa", argc, argv);
}
