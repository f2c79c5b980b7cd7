/* cmd.h — the subcommands of snowride-spectral and the helpers they share
 * (private to the program; the work is in libsnowride-spectral). */
#ifndef SNOWRIDE_SPECTRAL_CMD_H
#define SNOWRIDE_SPECTRAL_CMD_H

#include <stdbool.h>
#include <stddef.h>
#include "snowride/cli.h"
#include "snowride/profile.h"
#include "snowride/spectrum_csv.h"
#include "snowride/status.h"
#include "snowride/welch.h"

int sr_spectral_cmd_psd(int argc, char **argv);
int sr_spectral_cmd_envelope(int argc, char **argv);
int sr_spectral_cmd_fit(int argc, char **argv);
int sr_spectral_cmd_synth(int argc, char **argv);
int sr_spectral_cmd_peaks(int argc, char **argv);
int sr_spectral_cmd_frf(int argc, char **argv);
int sr_spectral_cmd_comfort(int argc, char **argv);
int sr_spectral_cmd_iri(int argc, char **argv);

/* Long-option ids shared by the subcommands. */
enum {
    OPT_RUN = SR_OPT_FIRST_FREE, OPT_CHANNEL, OPT_FROM, OPT_TO, OPT_PROFILE, OPT_OVERLAP,
    OPT_WINDOW, OPT_DETREND, OPT_AVERAGE, OPT_HIGHPASS, OPT_HP_ORDER, OPT_SVG, OPT_COLUMN,
    OPT_METHOD, OPT_JOINT, OPT_OMEGA1, OPT_BANDS, OPT_LAW, OPT_C0, OPT_S1, OPT_S2, OPT_TABLE,
    OPT_SPACING, OPT_LENGTH, OPT_SEED, OPT_FMIN, OPT_FMAX, OPT_TIME, OPT_PROMINENCE, OPT_MAX,
    OPT_GAP, OPT_MIN_LISTS, OPT_INPUT, OPT_OUTPUT_CH, OPT_NFFT, OPT_OUT_WINDOW, OPT_WEIGHTING,
    OPT_K, OPT_HOURS, OPT_UNIT, OPT_QUANTITY, OPT_NSAMPLES, OPT_INPUT_RUN, OPT_JSON,
    OPT_CSV, OPT_DX, OPT_HP_CONVENTION, OPT_ERD_CHANNEL, OPT_INTERVAL, OPT_SEGMENTS
};

/* One uniformly sampled record: a run-store channel (time domain, fs in Hz)
 * or a profile (space domain, fs = 1/dx in samples per metre). */
typedef struct sp_signal {
    double *x;
    size_t n;
    double fs;
    double t0;             /* time (s) or position (m) of sample 0 */
    bool space;
    char unit[32];         /* unit of x */
    char quantity[64];
    char source[700];      /* "RUN:channel" or the profile path */
} sp_signal;
void sp_signal_free(sp_signal *s);

/* Exactly one of (run, channel) or profile. from/to select a time range
 * (run) or an x range (profile); pass -INFINITY/INFINITY for all. Prints
 * the error and returns the exit code (0 when loaded). */
int sp_load_signal(const sr_cli *cli, const char *run, const char *channel, const char *profile,
                   const sr_profile_read_opts *ro, double from, double to, sp_signal *out);

/* Handle the profile-reading options (--dx, --erd-channel), as an apply
 * function of sr_cli_parse_options does: SR_CLI_TAKEN, SR_CLI_UNKNOWN when
 * not one of them, or the exit code 2 after the usage message. */
int sp_profile_read_option(const sr_cli *cli, int c, const char *arg, sr_profile_read_opts *ro);

/* Handle the Welch options (-N, --overlap PCT, --window, --detrend,
 * --average, --highpass, --highpass-order, --highpass-convention), as an
 * apply function does: SR_CLI_TAKEN, SR_CLI_UNKNOWN when not a Welch
 * option, or the exit code after the message (1 for a bad name or a value
 * out of range, 2 for a malformed number). */
int sp_welch_option(const sr_cli *cli, int c, const char *arg, sr_welch_opts *o);
#define SP_WELCH_SHORTOPTS "N:"
#define SP_WELCH_LONGOPTS                                         \
    {"nperseg", required_argument, 0, 'N'},                      \
    {"overlap", required_argument, 0, OPT_OVERLAP},              \
    {"window", required_argument, 0, OPT_WINDOW},                \
    {"detrend", required_argument, 0, OPT_DETREND},              \
    {"average", required_argument, 0, OPT_AVERAGE},              \
    {"highpass", required_argument, 0, OPT_HIGHPASS},            \
    {"highpass-order", required_argument, 0, OPT_HP_ORDER},      \
    {"highpass-convention", required_argument, 0, OPT_HP_CONVENTION}
#define SP_WELCH_HELP                                                                        \
    "  -N, --nperseg N       segment length, samples (default: 2048 when the record has\n"  \
    "                        >= 4096 samples, else 256; the seed's rule, §2.5.1)\n"          \
    "      --overlap PCT     segment overlap, percent, 0 <= PCT < 100 (default 75)\n"        \
    "      --window W        hann (periodic, default), hamming, rect, blackman\n"            \
    "      --detrend D       per segment: none, constant (default), linear\n"                \
    "      --average A       mean (default) or median (bias-corrected as scipy)\n"           \
    "      --highpass F      zero-phase Butterworth high-pass before segmenting, Hz or\n"    \
    "                        cycle/m (default: none; the seed high-passed profiles)\n"       \
    "      --highpass-order K  order of that filter, applied forward and backward\n"       \
    "                        (default 2)\n"                                                 \
    "      --highpass-convention C  pair (default: the forward-backward pair is -3 dB\n"  \
    "                        at F) or scipy (filtfilt(butter(K, F)): the one-pass design\n" \
    "                        at F, the pair -6 dB at F)\n"

/* Print err as the program's error and return its exit code. */
int sp_fail(const sr_error *err);
/* Same, but exit 1: an unknown name (window, weighting, method, curve) is a
 * bad input of the command line (issue 4), not a malformed usage. */
int sp_fail_input(const sr_error *err);
/* Units of a PSD of x: "unit^2/Hz" or "m^2/(cycle/m)". */
void sp_psd_unit(const sp_signal *s, char *buf, size_t size);

#endif
