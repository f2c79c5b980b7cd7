/* cli.h — the options every program shares (ARCHITECTURE.md "Conventions").
 *
 * Usage pattern in a main.c:
 *   static const sr_program prog = { "snowride-spectral", "Welch PSD ...",
 *                                    "usage text with every option, unit and default" };
 *   sr_cli cli; sr_cli_init(&cli, &prog, argc, argv);
 *   struct option opts[] = { SR_CLI_COMMON_LONGOPTS, {"segment",1,0,'N'}, {0,0,0,0} };
 *   while ((c = getopt_long(argc, argv, SR_CLI_COMMON_SHORTOPTS "N:", opts, NULL)) != -1) {
 *       int r = sr_cli_common(&cli, c, optarg);   // handles -h -V -v -q -o --force --progress
 *       if (r == SR_CLI_HANDLED) continue;
 *       if (r != SR_CLI_UNKNOWN) return r == SR_CLI_EXIT_OK ? 0 : 2;
 *       switch (c) { ... default: return sr_cli_usage_error(&cli, NULL); }
 *   }
 * sr_cli_init also calls gsl_set_error_handler_off() and sr_log_init(). */
#ifndef SNOWRIDE_CLI_H
#define SNOWRIDE_CLI_H

#include <getopt.h>
#include <stdbool.h>
#include <stdio.h>

#define SR_VERSION "0.1.0"

typedef struct sr_program {
    const char *name;     /* "snowride-ingest" */
    const char *purpose;  /* one line */
    const char *usage;    /* the full --help text after the purpose line */
} sr_program;

typedef struct sr_cli {
    const sr_program *prog;
    int verbose;          /* count of -v */
    bool quiet;           /* -q */
    bool force;           /* --force: overwrite existing outputs */
    bool progress;        /* --progress: progress even when stderr is not a tty */
    const char *output;   /* -o/--output, NULL when not given */
} sr_cli;

/* Long-option ids above the char range, for options without a short form. */
enum { SR_OPT_FORCE = 0x1000, SR_OPT_PROGRESS, SR_OPT_VERSION, SR_OPT_FIRST_FREE = 0x1100 };

/* Rows of a command's long-option table, several to a line:
 *   SR_OPT("run", OPT_RUN), SR_FLAG("joint", OPT_JOINT), SR_OPTS_END */
#define SR_OPT(name, id) {name, required_argument, 0, id}
#define SR_FLAG(name, id) {name, no_argument, 0, id}
#define SR_OPTS_END {0, 0, 0, 0}

#define SR_CLI_COMMON_SHORTOPTS "hvqo:V"
#define SR_CLI_COMMON_LONGOPTS                                   \
    {"help", no_argument, 0, 'h'},                               \
    {"version", no_argument, 0, 'V'},                            \
    {"verbose", no_argument, 0, 'v'},                            \
    {"quiet", no_argument, 0, 'q'},                              \
    {"output", required_argument, 0, 'o'},                       \
    {"force", no_argument, 0, SR_OPT_FORCE},                     \
    {"progress", no_argument, 0, SR_OPT_PROGRESS}

enum {
    SR_CLI_UNKNOWN = 0,   /* not a common option: the caller handles it */
    SR_CLI_HANDLED = 1,   /* handled, continue parsing */
    SR_CLI_EXIT_OK = 2,   /* --help or --version printed: exit 0 */
    SR_CLI_EXIT_USAGE = 3 /* '?' from getopt: message printed, exit 2 */
};

void sr_cli_init(sr_cli *cli, const sr_program *prog, int argc, char **argv);
int sr_cli_common(sr_cli *cli, int opt, const char *arg);
/* Apply -v/-q/--progress to logging; call after the option loop. */
void sr_cli_finish(sr_cli *cli);
/* Print "<prog>: <msg>\nTry '<prog> --help'." and return SR_EXIT_USAGE. */
int sr_cli_usage_error(const sr_cli *cli, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
void sr_cli_print_help(const sr_program *prog);
/* The common options and the exit-status line, as sr_cli_print_help ends:
 * for the top-level help of programs with subcommands. */
void sr_cli_print_common_help(FILE *out);

/* Strict number parsing for option values: whole string must parse and be
 * finite. Return false (and print a usage message naming opt) otherwise. */
bool sr_cli_parse_double(const sr_cli *cli, const char *opt, const char *arg, double *out);
bool sr_cli_parse_long(const sr_cli *cli, const char *opt, const char *arg, long *out);
/* "a,b" -> two doubles. */
bool sr_cli_parse_pair(const sr_cli *cli, const char *opt, const char *arg, double *a, double *b);

/* ---- subcommand dispatch and option loop (core/cli_subcommand.c) ------- */
#include <stddef.h>

typedef struct sr_subcommand {
    const char *name;                 /* "psd" */
    int (*run)(int argc, char **argv);  /* gets argv + 1: argv[0] is the name */
} sr_subcommand;

/* The whole main() of a program made of subcommands: argv[1] names one of
 * cmds[0..ncmds) and that command's exit code is returned; otherwise
 * -h/--help prints prog's help and -V/--version "<name> <version>" (exit 0),
 * and a missing command ("missing command (<missing>)") or an unknown one is
 * a usage error (exit 2). */
int sr_cli_dispatch(const sr_program *prog, const sr_subcommand *cmds, size_t ncmds,
                    const char *missing, int argc, char **argv);

/* The option loop of a program or subcommand, the common options handled:
 *   int c, stop;
 *   while ((c = sr_cli_next_option(&cli, argc, argv, SR_CLI_COMMON_SHORTOPTS "N:",
 *                                  opts, &stop)) != SR_CLI_END) {
 *       if (c == SR_CLI_STOP) return stop;     // --help/--version: 0; getopt error: 2
 *       switch (c) { ... default: return sr_cli_usage_error(&cli, NULL); }
 *   }
 * Returns the next option that sr_cli_common does not handle (optarg set as
 * by getopt_long), SR_CLI_END after the last option, or SR_CLI_STOP with
 * *exit_code set (SR_EXIT_OK, SR_EXIT_USAGE) when a common option ends the
 * program, its output printed. */
enum { SR_CLI_END = -1, SR_CLI_STOP = -2 };
int sr_cli_next_option(sr_cli *cli, int argc, char **argv, const char *shortopts,
                       const struct option *longopts, int *exit_code);

/* The whole option loop of a command in one call, for a command shaped as
 * GMT's modules are (an options struct, a parse function, a check, a run):
 * the common options are handled here, every other option is given to
 * apply(cli, opt, optarg, opts), which returns SR_CLI_TAKEN, SR_CLI_UNKNOWN
 * (a usage error is printed here) or the exit code to end with (2 after its
 * own usage message, 1 after a bad-input message). Then sr_cli_finish, and
 * at most max_operands operands may follow (-1: any number; one more is a
 * usage error naming it); optind is left at the first operand.
 * Returns SR_CLI_GO_ON, or the exit code to end the program with (0 after
 * --help/--version). */
enum { SR_CLI_TAKEN = -3, SR_CLI_GO_ON = -1 };
typedef int (*sr_cli_apply_fn)(sr_cli *cli, int opt, const char *arg, void *opts);
int sr_cli_parse_options(sr_cli *cli, int argc, char **argv, const char *shortopts,
                         const struct option *longopts, sr_cli_apply_fn apply, void *opts,
                         int max_operands);
/* An option value that must parse as a finite number: SR_CLI_TAKEN, or 2
 * after the usage message naming the option (for apply functions). */
int sr_cli_take_double(const sr_cli *cli, const char *opt, const char *arg, double *out);
int sr_cli_take_long(const sr_cli *cli, const char *opt, const char *arg, long *out);
int sr_cli_take_pair(const sr_cli *cli, const char *opt, const char *arg, double *a, double *b);
/* ---- end of subcommand dispatch and option loop -------------------------- */

#endif
