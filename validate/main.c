/* main.c — snowride-validate: simulated against measured runs (docs/validate.md). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "snowride/cli.h"
#include "snowride/log.h"
#include "snowride/vjob.h"

static const sr_program PROG = {
    "snowride-validate",
    "compare simulated runs with a measured one: metrics, ratios, ISO/TS 18571, HTML report",
    "Usage:\n"
    "  snowride-validate MEASURED SIM [SIM2 ...] -o OUT [options]\n"
    "  snowride-validate --day PIPEOUT -o OUT [options]\n"
    "  snowride-validate lowpass PROFILE.csv --speed V -o OUT.csv   (the seed's Sim_LP input)\n"
    "\n"
    "MEASURED and SIM are run stores (folders with run.json). Series 0 is the measured\n"
    "run (\"Field\"), the others are simulations. OUT receives index.html (the report,\n"
    "self-contained), metrics.json and metrics.csv; Table 4.3 is printed on stdout.\n"
    "\n"
    "Options:\n"
    "  --day DIR            every run of a pipeline output (DIR/pipeline.json)\n"
    "  --labels A,B,...     series labels (default Field,Sim1,Sim2,...)\n"
    "  --channels A,B,...   channels to compare (default Azl Axl phi_pc Azs Azb Vxl\n"
    "                       Vzl Zg phi_c phi_pb tau_b Dcs Dll Dlr Dp; +Xg by time)\n"
    "  --align MODE         distance (default: resample on distance travelled from Xg)\n"
    "                       or time (seconds from each run's start)\n"
    "  --range LO,HI        window in m (distance) or s (time) instead of the automatic\n"
    "                       coasting window (Axl launch end to tau_b braking)\n"
    "  --dx M               grid step by distance, m (default 0.05)\n"
    "  --dt S               grid step by time, s (default 0.002)\n"
    "  --trend-window W     central-tendency moving average, m or s (default 2 m / 0.25 s)\n"
    "  --psd-band LO,HI     dominant-peak search band, Hz (default 0.3,20)\n"
    "  --profile P[,S]      add a profile CSV (and its survey CSV) to the report (repeat)\n"
    "  --psd FILE           add a roughness spectrum CSV to the report (repeat)\n"
    "  --band LO,HI         acceptance band of a ratio, coloured in the report (default\n"
    "                       0.6,1.6: the seed's section 4.3 spread)\n"
    "  --tolerance F        comparability: a simulation whose median speed or covered\n"
    "                       distance range differs from the field run's by more than F\n"
    "                       (default 0.1) gets a warning (metrics.json, report, stdout)\n"
    "  --strict             such a warning is an error (exit 1, nothing written)\n"
    "  -q                   no Table 4.3 on stdout\n"
    "\n"
    "Example:\n"
    "  snowride-validate out/runs/C2P3 out/sim/C2P3 --labels Field,Sim_orig -o report\n"};

enum { OPT_DAY = SR_OPT_FIRST_FREE, OPT_LABELS, OPT_CHANNELS, OPT_ALIGN, OPT_RANGE, OPT_DX,
       OPT_DT, OPT_TREND, OPT_BAND, OPT_PROFILE, OPT_PSD, OPT_ABAND, OPT_TOL, OPT_STRICT };

#define MAX_LIST 64

/* Split "a,b,c" in place into at most max items. */
static size_t split(char *s, const char **items, size_t max)
{
    size_t n = 0;
    for (char *tok = strtok(s, ","); tok && n < max; tok = strtok(NULL, ","))
        items[n++] = tok;
    return n;
}

/* ---- options (GMT module shape: parse, check, run) ---- */
typedef struct val_opts {
    sr_cli cli;
    sr_vjob job;
    const char *day;
    const char *labels[MAX_LIST], *channels[MAX_LIST], *profiles[MAX_LIST], *psds[MAX_LIST];
    size_t nlabels, nprofiles, npsds;
} val_opts;

static const struct option val_longopts[] = {SR_CLI_COMMON_LONGOPTS,
                                             {"day", required_argument, 0, OPT_DAY},
                                             {"labels", required_argument, 0, OPT_LABELS},
                                             {"channels", required_argument, 0, OPT_CHANNELS},
                                             {"align", required_argument, 0, OPT_ALIGN},
                                             {"range", required_argument, 0, OPT_RANGE},
                                             {"dx", required_argument, 0, OPT_DX},
                                             {"dt", required_argument, 0, OPT_DT},
                                             {"trend-window", required_argument, 0, OPT_TREND},
                                             {"psd-band", required_argument, 0, OPT_BAND},
                                             {"profile", required_argument, 0, OPT_PROFILE},
                                             {"psd", required_argument, 0, OPT_PSD},
                                             {"band", required_argument, 0, OPT_ABAND},
                                             {"tolerance", required_argument, 0, OPT_TOL},
                                             {"strict", no_argument, 0, OPT_STRICT},
                                             {0, 0, 0, 0}};

/* A positive number option into *dst. */
static int positive(val_opts *o, const char *name, const char *arg, double *dst)
{
    double v;
    if (!sr_cli_parse_double(&o->cli, name, arg, &v))
        return SR_EXIT_USAGE;
    if (!(v > 0))
        return sr_cli_usage_error(&o->cli, "%s must be positive, got %s", name, arg);
    *dst = v;
    return 0;
}

/* One option: 0 to go on, else the exit code. */
static int parse_one(val_opts *o, int c, char *arg)
{
    sr_cmp_opts *co = &o->job.cmp;
    switch (c) {
    case OPT_DAY: o->day = arg; return 0;
    case OPT_LABELS: o->nlabels = split(arg, o->labels, MAX_LIST); return 0;
    case OPT_CHANNELS:
        co->nchannels = split(arg, o->channels, MAX_LIST);
        co->channels = o->channels;
        return 0;
    case OPT_ALIGN:
        if (strcmp(arg, "distance") == 0)
            co->align = SR_ALIGN_DISTANCE;
        else if (strcmp(arg, "time") == 0)
            co->align = SR_ALIGN_TIME;
        else
            return sr_cli_usage_error(&o->cli, "--align expects distance or time, got '%s'", arg);
        return 0;
    case OPT_RANGE:
        if (!sr_cli_parse_pair(&o->cli, "--range", arg, &co->range_lo, &co->range_hi))
            return SR_EXIT_USAGE;
        if (!(co->range_hi > co->range_lo))
            return sr_cli_usage_error(&o->cli, "--range %s: HI must exceed LO", arg);
        co->have_range = true;
        return 0;
    case OPT_DX: return positive(o, "--dx", arg, &co->dx);
    case OPT_DT: return positive(o, "--dt", arg, &co->dt);
    case OPT_TREND: return positive(o, "--trend-window", arg, &co->trend_window);
    case OPT_TOL: return positive(o, "--tolerance", arg, &co->comparable_tol);
    case OPT_STRICT: co->strict = true; return 0;
    case OPT_BAND:
        if (!sr_cli_parse_pair(&o->cli, "--psd-band", arg, &co->psd_fmin, &co->psd_fmax))
            return SR_EXIT_USAGE;
        if (!(co->psd_fmax > co->psd_fmin && co->psd_fmin >= 0))
            return sr_cli_usage_error(&o->cli, "--psd-band %s: need 0 <= LO < HI", arg);
        return 0;
    case OPT_ABAND:
        if (!sr_cli_parse_pair(&o->cli, "--band", arg, &co->band_lo, &co->band_hi))
            return SR_EXIT_USAGE;
        if (!(co->band_hi > co->band_lo && co->band_lo > 0))
            return sr_cli_usage_error(&o->cli, "--band %s: need 0 < LO < HI", arg);
        return 0;
    case OPT_PROFILE:
        if (o->nprofiles < MAX_LIST)
            o->profiles[o->nprofiles++] = arg;
        return 0;
    case OPT_PSD:
        if (o->npsds < MAX_LIST)
            o->psds[o->npsds++] = arg;
        return 0;
    default: return sr_cli_usage_error(&o->cli, NULL);
    }
}

/* argv -> options, their consistency (usage errors exit 2); -1 to go on. */
static int parse_val_opts(val_opts *o, int argc, char **argv)
{
    memset(o, 0, sizeof *o);
    sr_cli_init(&o->cli, &PROG, argc, argv);
    sr_cmp_opts_default(&o->job.cmp);
    int c, stop;
    while ((c = sr_cli_next_option(&o->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, val_longopts,
                                   &stop)) != SR_CLI_END) {
        if (c == SR_CLI_STOP)
            return stop;
        int rc = parse_one(o, c, optarg);
        if (rc)
            return rc;
    }
    sr_cli_finish(&o->cli);
    if (!o->cli.output)
        return sr_cli_usage_error(&o->cli, "the output folder is required (-o OUT)");
    if (o->day) {
        if (optind != argc)
            return sr_cli_usage_error(&o->cli, "--day takes no run arguments");
        return -1;
    }
    int nruns = argc - optind;
    if (nruns < 2)
        return sr_cli_usage_error(&o->cli, "need MEASURED and at least one SIM run store");
    if (nruns > SR_CMP_MAX_SERIES)
        return sr_cli_usage_error(&o->cli, "at most %d simulations", SR_CMP_MAX_SERIES - 1);
    if (o->nlabels && o->nlabels != (size_t)nruns)
        return sr_cli_usage_error(&o->cli, "--labels has %zu names for %d series", o->nlabels,
                                  nruns);
    sr_vjob *j = &o->job;
    j->measured = argv[optind];
    j->sims = (const char *const *)argv + optind + 1;
    j->nsims = (size_t)nruns - 1;
    j->labels = o->nlabels ? o->labels : NULL;
    j->profiles = o->profiles;
    j->nprofiles = o->nprofiles;
    j->psds = o->psds;
    j->npsds = o->npsds;
    return -1;
}

static int run_validate(const val_opts *o)
{
    sr_error err;
    sr_error_clear(&err);
    FILE *summary = o->cli.quiet ? NULL : stdout;
    sr_status st = o->day ? sr_vjob_day(o->day, &o->job.cmp, o->cli.output, o->cli.force, summary, &err)
                          : sr_vjob_single(&o->job, o->cli.output, o->cli.force, summary, &err);
    if (st != SR_OK) {
        sr_error_print(&err);
        return sr_status_exit_code(st);
    }
    sr_log_info("report: %s/index.html", o->cli.output);
    return SR_EXIT_OK;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "lowpass") == 0)
        return sr_validate_cmd_lowpass(argc - 1, argv + 1);
    static val_opts o;
    int rc = parse_val_opts(&o, argc, argv);
    return rc >= 0 ? rc : run_validate(&o);
}
