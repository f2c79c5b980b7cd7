/* cmd_convert.c — `snowride-ingest convert FILE -o RUNDIR`: the thin
 * wrapper of sr_ingest_convert (ingest.h); prints the QA line per channel. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "snowride/cli.h"
#include "snowride/fsutil.h"
#include "snowride/ingest.h"
#include "snowride/qa.h"
#include "snowride/status.h"

static const sr_program prog = {
    "snowride-ingest convert",
    "recording (SIE or delimited text) to a calibrated, checked run store",
    "usage: snowride-ingest convert FILE -o RUNDIR [options]\n\n"
    "Reads FILE, maps and calibrates its channels with the manifest (EU =\n"
    "slope*raw + offset, units to SI), finds the time-flag events, runs the QA\n"
    "checks (qa.json and one line per channel on stdout) and writes the run\n"
    "store RUNDIR atomically. Nothing is written on any error: the run stores,\n"
    "qa.json, CSV and MAT of one call appear together or not at all.\n\n"
    "options:\n"
    "  -o, --output RUNDIR   run store to write (required; with --split: a folder\n"
    "                        holding RUNDIR/<id>_<k>/ per piece)\n"
    "  --manifest FILE       manifest.json: channel map, calibration, events, QA\n"
    "                        thresholds, run ids (docs/ingest.md); default none\n"
    "  --test N              SIE test (run) to convert; default: every test with\n"
    "                        data, each into RUNDIR/<stem>_T<id>/ when there are several\n"
    "  --run-id ID           run id; default: manifest, else the file name\n"
    "  --split               cut the recording into runs at the flag events\n"
    "  --flag-channel NAME   time-flag switch channel; default: manifest events.channel,\n"
    "                        else the channel mapped to \"flag\"\n"
    "  --debounce S          switch debounce in s; default manifest or 0.05 s\n"
    "  --rate HZ             sample rate of a text log without a time column\n"
    "  --salvage             keep the complete blocks of a damaged SIE file; report\n"
    "                        truncation, skipped blocks (bad CRC/size) in run.json\n"
    "  --strict              exit 1 (and write nothing) when any channel fails QA\n"
    "  --csv                 also export <rate>Hz.csv files into RUNDIR\n"
    "  --mat                 also export RUNDIR/<id>.mat (MATLAB)\n"
    "  --force               replace an existing RUNDIR\n"
    "  -q                    no QA lines on stdout, no summary on stderr (errors print)\n"};

enum {
    OPT_MANIFEST = SR_OPT_FIRST_FREE, OPT_TEST, OPT_RUNID, OPT_SPLIT, OPT_FLAG, OPT_DEBOUNCE,
    OPT_RATE, OPT_SALVAGE, OPT_STRICT, OPT_CSV, OPT_MAT
};

/* The command's options: the library's plus the common ones it uses. */
typedef struct convert_opts {
    sr_ingest_options ingest;
    const char *input;
    const char *output;
    bool quiet;
} convert_opts;

/* argv -> options; usage errors exit 2 (returns the exit code, or -1 to go on). */
static int convert_parse(int argc, char **argv, convert_opts *co)
{
    sr_cli cli;
    sr_cli_init(&cli, &prog, argc, argv);
    struct option opts[] = {SR_CLI_COMMON_LONGOPTS,
                            {"manifest", required_argument, 0, OPT_MANIFEST},
                            {"test", required_argument, 0, OPT_TEST},
                            {"run-id", required_argument, 0, OPT_RUNID},
                            {"split", no_argument, 0, OPT_SPLIT},
                            {"flag-channel", required_argument, 0, OPT_FLAG},
                            {"debounce", required_argument, 0, OPT_DEBOUNCE},
                            {"rate", required_argument, 0, OPT_RATE},
                            {"salvage", no_argument, 0, OPT_SALVAGE},
                            {"strict", no_argument, 0, OPT_STRICT},
                            {"csv", no_argument, 0, OPT_CSV},
                            {"mat", no_argument, 0, OPT_MAT},
                            {0, 0, 0, 0}};
    sr_ingest_options *o = &co->ingest;
    *o = sr_ingest_options_default();
    int c, stop;
    long lv;
    while ((c = sr_cli_next_option(&cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts,
                                   &stop)) != SR_CLI_END) {
        if (c == SR_CLI_STOP)
            return stop;
        switch (c) {
        case OPT_MANIFEST: o->manifest = optarg; break;
        case OPT_TEST:
            if (!sr_cli_parse_long(&cli, "--test", optarg, &lv))
                return 2;
            if (lv < 0)
                return sr_cli_usage_error(&cli, "--test must be >= 0");
            o->test_id = lv;
            break;
        case OPT_RUNID: o->run_id = optarg; break;
        case OPT_SPLIT: o->split = true; break;
        case OPT_FLAG: o->flag_channel = optarg; break;
        case OPT_DEBOUNCE:
            if (!sr_cli_parse_double(&cli, "--debounce", optarg, &o->debounce_s) ||
                o->debounce_s <= 0)
                return sr_cli_usage_error(&cli, "--debounce must be > 0 s");
            break;
        case OPT_RATE:
            if (!sr_cli_parse_double(&cli, "--rate", optarg, &o->sample_rate) ||
                o->sample_rate <= 0)
                return sr_cli_usage_error(&cli, "--rate must be > 0 Hz");
            break;
        case OPT_SALVAGE: o->salvage = true; break;
        case OPT_STRICT: o->strict = true; break;
        case OPT_CSV: o->csv = true; break;
        case OPT_MAT: o->mat = true; break;
        default: return sr_cli_usage_error(&cli, NULL);
        }
    }
    sr_cli_finish(&cli);
    if (optind + 1 != argc)
        return sr_cli_usage_error(&cli, "expected one FILE");
    if (!cli.output)
        return sr_cli_usage_error(&cli, "-o RUNDIR is required");
    co->input = argv[optind];
    co->output = cli.output;
    co->quiet = cli.quiet;
    o->force = cli.force;
    return -1;
}

/* Values consistent and files there before any work (exit 1 otherwise). */
static sr_status convert_check(const convert_opts *co, sr_error *err)
{
    const sr_ingest_options *o = &co->ingest;
    if (!sr_path_exists(co->input))
        return sr_error_set(err, SR_E_NOTFOUND, co->input, -1, -1, "no such file");
    if (o->manifest && !sr_path_exists(o->manifest))
        return sr_error_set(err, SR_E_NOTFOUND, o->manifest, -1, -1, "no such manifest");
    if (o->sample_rate > 1e9)
        return sr_error_set(err, SR_E_RANGE, co->input, -1, -1,
                            "--rate %g Hz is beyond 1e9 Hz", o->sample_rate);
    if (!o->force && sr_path_exists(co->output))
        return sr_error_set(err, SR_E_EXISTS, co->output, -1, -1,
                            "output exists (use --force to replace it)");
    return SR_OK;
}

/* The conversion and its report: QA lines on stdout and the summary on
 * stderr, both silenced by -q (errors always print). */
static int convert_run(const convert_opts *co)
{
    sr_error err;
    sr_error_clear(&err);
    sr_ingest_result res;
    memset(&res, 0, sizeof res);
    sr_status s = convert_check(co, &err);
    if (s == SR_OK)
        s = sr_ingest_convert(co->input, co->output, &co->ingest, &res, &err);
    if (s != SR_OK) {
        sr_error_print(&err);
        sr_ingest_result_free(&res);
        return sr_status_exit_code(s);
    }
    if (!co->quiet) {
        if (res.qa)
            sr_qa_print(res.qa, stdout);
        fprintf(stderr, "snowride-ingest: %d run store(s) written to %s; QA: %d channel(s) "
                "failing, %d with warnings\n", res.nruns, co->output, res.qa_fail, res.qa_warn);
        if (res.not_converted > 0)
            fprintf(stderr, "snowride-ingest: %d channel(s) of other schemas not converted "
                    "(listed in run.json extra.ingest.not_converted; `snowride-ingest info` "
                    "shows them)\n", res.not_converted);
    }
    sr_ingest_result_free(&res);
    return 0;
}

int sr_ingest_cmd_convert(int argc, char **argv)
{
    convert_opts co;
    memset(&co, 0, sizeof co);
    int rc = convert_parse(argc, argv, &co);
    return rc >= 0 ? rc : convert_run(&co);
}
