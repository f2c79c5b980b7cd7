/* snowride-sim — the 9-DOF snowmobile ride model (seed chapter 3) and its
 * analyses. Each subcommand lives in its own cmd_<name>.c beside the library
 * it uses. */
#include <stdio.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include "snowride/cli.h"
#include "snowride/log.h"
#include "snowride/status.h"

/* The subcommands: sim/model/cmd_run.c, sim/modal/cmd_{static,modes,
 * impulse,sine}.c, sim/doe/cmd_doe.c. */
int sr_sim_cmd_static(int argc, char **argv);
int sr_sim_cmd_run(int argc, char **argv);
int sr_sim_cmd_modes(int argc, char **argv);
int sr_sim_cmd_impulse(int argc, char **argv);
int sr_sim_cmd_sine(int argc, char **argv);
int sr_sim_cmd_doe(int argc, char **argv);

typedef struct {
    const char *name;
    int (*fn)(int, char **);
    const char *what;
} sim_command;

static const sim_command *commands(size_t *n)
{
    static sim_command table[6];
    size_t k = 0;
    table[k++] = (sim_command){"static", sr_sim_cmd_static,
                               "static equilibrium on level ground; load cells and deflections vs Tables 4.1-4.2"};
    table[k++] = (sim_command){"run", sr_sim_cmd_run,
                               "time-domain run over a profile at a speed or torque input -> run store"};
    table[k++] = (sim_command){"modes", sr_sim_cmd_modes,
                               "natural modes: 2-DOF pitch-bounce (eq. 4.1) or the linearised full model"};
    table[k++] = (sim_command){"impulse", sr_sim_cmd_impulse,
                               "impulse FRFs, bounce and pitch (section 4.3.3)"};
    table[k++] = (sim_command){"sine", sr_sim_cmd_sine,
                               "sine-sweep transmissibility H_b, H_Zc, H_phic (eq. 4.3)"};
    table[k++] = (sim_command){"doe", sr_sim_cmd_doe,
                               "design of experiments and response surfaces of ride comfort (chapter 5)"};
    *n = k;
    return table;
}

static void usage(FILE *out)
{
    size_t n;
    const sim_command *c = commands(&n);
    fprintf(out, "snowride-sim — the 9-DOF snowmobile ride model (seed chapter 3)\n\n"
                 "usage: snowride-sim COMMAND [options]   (snowride-sim COMMAND --help for each)\n\n"
                 "commands:\n");
    for (size_t i = 0; i < n; i++)
        fprintf(out, "  %-8s %s\n", c[i].name, c[i].what);
    fprintf(out, "\noptions: -h/--help, --version\n");
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    sr_log_init("snowride-sim");
    if (argc < 2) {
        usage(stderr);
        return SR_EXIT_USAGE;
    }
    if (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
        usage(stdout);
        return SR_EXIT_OK;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("snowride-sim %s\n", SR_VERSION);
        return SR_EXIT_OK;
    }
    size_t n;
    const sim_command *c = commands(&n);
    for (size_t i = 0; i < n; i++) {
        if (strcmp(argv[1], c[i].name) != 0)
            continue;
        return c[i].fn(argc - 1, argv + 1);
    }
    fprintf(stderr, "snowride-sim: error: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return SR_EXIT_USAGE;
}
