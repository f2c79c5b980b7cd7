/* main.c — snowride-spectral: roughness and response spectra, power-law fits,
 * synthesis, peaks, FRFs and ISO 2631-1 comfort (seed §1.2.4, §2.5.1,
 * §2.5.3, §4.3.3). Thin: the work is in libsnowride-spectral; each command
 * parses its options in cmd_<name>.c. */
#include "cmd.h"
#include "snowride/cli.h"

static const sr_program prog = {
    "snowride-spectral",
    "Welch PSDs, roughness envelopes and power-law fits, synthesis, peaks, FRFs, ISO 2631-1 "
    "comfort",
    "Usage:\n"
    "  snowride-spectral psd      (--run DIR --channel NAME | --profile FILE) [Welch options] [-o PSD.csv]\n"
    "  snowride-spectral envelope PSD.csv... [-o ENVELOPE.csv] [--svg FILE]\n"
    "  snowride-spectral fit      PSD.csv... [--method whittle|sae|logls] [--joint] [-o FIT.json]\n"
    "                             [--csv FIT.csv] [--svg FILE]\n"
    "  snowride-spectral synth    (--law mean | --c0 C --s1 S --s2 S | --table PSD.csv)\n"
    "                             --spacing D (--length L | -n N) [--seed S] [--time] -o OUT\n"
    "  snowride-spectral peaks    PSD.csv... [--prominence DB] [--gap HZ] [-o PEAKS.json]\n"
    "  snowride-spectral frf      --run DIR --input NAME --output-channel NAME [--method h1|impulse]\n"
    "  snowride-spectral comfort  --run DIR --channel NAME [--weighting Wk] [--k 1] [-o METRICS.json]\n"
    "  snowride-spectral iri      --profile FILE [--interval 100] [--segments a:b,...] [-o IRI.csv]\n"
    "  snowride-spectral COMMAND --help     options of one command\n"};

static const sr_subcommand commands[] = {
    {"psd", sr_spectral_cmd_psd},     {"envelope", sr_spectral_cmd_envelope},
    {"fit", sr_spectral_cmd_fit},     {"synth", sr_spectral_cmd_synth},
    {"peaks", sr_spectral_cmd_peaks}, {"frf", sr_spectral_cmd_frf},
    {"comfort", sr_spectral_cmd_comfort}, {"iri", sr_spectral_cmd_iri},
};

int main(int argc, char **argv)
{
    return sr_cli_dispatch(&prog, commands, sizeof commands / sizeof commands[0],
                           "psd, envelope, fit, synth, peaks, frf, comfort, iri", argc, argv);
}
