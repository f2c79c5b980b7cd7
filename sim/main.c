/* snowride-sim — the 9-DOF snowmobile ride model (seed chapter 3) and its
 * analyses. Each subcommand lives in its own cmd_<name>.c beside the library
 * it uses: sim/model/cmd_run.c, sim/modal/cmd_{static,modes,impulse,sine}.c,
 * sim/doe/cmd_doe.c. The top-level --help is sr_cli_print_help's (common
 * options, exit status). */
#include <gsl/gsl_errno.h>
#include "snowride/cli.h"
#include "snowride/log.h"

int sr_sim_cmd_static(int argc, char **argv);
int sr_sim_cmd_run(int argc, char **argv);
int sr_sim_cmd_modes(int argc, char **argv);
int sr_sim_cmd_impulse(int argc, char **argv);
int sr_sim_cmd_sine(int argc, char **argv);
int sr_sim_cmd_doe(int argc, char **argv);

static const sr_program prog = {
    "snowride-sim",
    "the 9-DOF snowmobile ride model (seed chapter 3) and its analyses (chapters 4 and 5)",
    "usage: snowride-sim COMMAND [options]   (snowride-sim COMMAND --help for each)\n\n"
    "commands:\n"
    "  static   static equilibrium on level ground; load cells and deflections vs Tables 4.1-4.2\n"
    "  run      time-domain run over a profile at a speed or torque input -> run store\n"
    "  modes    natural modes: 2-DOF pitch-bounce (eq. 4.1) or the linearised full model\n"
    "  impulse  impulse FRFs, bounce and pitch (section 4.3.3)\n"
    "  sine     sine-sweep transmissibility H_b, H_Zc, H_phic (eq. 4.3)\n"
    "  doe      design of experiments and response surfaces of ride comfort (chapter 5)\n"};

static const sr_subcommand commands[] = {
    {"static", sr_sim_cmd_static}, {"run", sr_sim_cmd_run},   {"modes", sr_sim_cmd_modes},
    {"impulse", sr_sim_cmd_impulse}, {"sine", sr_sim_cmd_sine}, {"doe", sr_sim_cmd_doe},
};

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    sr_log_init("snowride-sim");
    return sr_cli_dispatch(&prog, commands, sizeof commands / sizeof commands[0],
                           "static, run, modes, impulse, sine or doe", argc, argv);
}
