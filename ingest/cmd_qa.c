/* cmd_qa.c — `snowride-ingest qa RUNDIR`: the QA checks of qa.h on an
 * existing run store; one line per channel on stdout, qa.json with -o. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "snowride/cli.h"
#include "snowride/fsutil.h"
#include "snowride/json.h"
#include "snowride/qa.h"
#include "snowride/runstore.h"
#include "snowride/status.h"

static const sr_program prog = {
    "snowride-ingest qa",
    "QA checks of a run store: saturation, clipping, flatline, spikes, NaN, gaps, GPS jumps",
    "usage: snowride-ingest qa RUNDIR [-o qa.json] [--strict] [--manifest M]\n\n"
    "Prints one line per channel (status ok/warn/fail, each flag with its count\n"
    "and first time range); thresholds in docs/ingest.md.\n\n"
    "options:\n"
    "  -o, --output FILE   also write the full report (qa.json); default: none\n"
    "  --manifest FILE     take QA thresholds from its \"qa\" object\n"
    "  --strict            exit 1 when any channel fails\n"
    "  --force             replace an existing -o file\n"
    "  -q                  no QA lines on stdout (errors and --strict failures print)\n"};

enum { OPT_STRICT = SR_OPT_FIRST_FREE, OPT_MANIFEST };

typedef struct qa_opts {
    const char *rundir;
    const char *manifest;
    const char *output;      /* qa.json, NULL none */
    bool strict, force, quiet;
} qa_opts;

/* argv -> options; the exit code of a usage error or --help, -1 to go on. */
static int qa_parse(int argc, char **argv, qa_opts *q)
{
    sr_cli cli;
    sr_cli_init(&cli, &prog, argc, argv);
    struct option opts[] = {SR_CLI_COMMON_LONGOPTS, {"strict", no_argument, 0, OPT_STRICT},
                            {"manifest", required_argument, 0, OPT_MANIFEST}, {0, 0, 0, 0}};
    int c, stop;
    while ((c = sr_cli_next_option(&cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts,
                                   &stop)) != SR_CLI_END) {
        if (c == SR_CLI_STOP)
            return stop;
        if (c == OPT_STRICT)
            q->strict = true;
        else if (c == OPT_MANIFEST)
            q->manifest = optarg;
        else
            return sr_cli_usage_error(&cli, NULL);
    }
    sr_cli_finish(&cli);
    if (optind + 1 != argc)
        return sr_cli_usage_error(&cli, "expected one RUNDIR");
    q->rundir = argv[optind];
    q->output = cli.output;
    q->force = cli.force;
    q->quiet = cli.quiet;
    return -1;
}

/* Inputs there, output free, before any work. */
static sr_status qa_check(const qa_opts *q, sr_error *err)
{
    if (!sr_path_is_dir(q->rundir))
        return sr_error_set(err, SR_E_NOTFOUND, q->rundir, -1, -1, "not a run store folder");
    if (q->manifest && !sr_path_exists(q->manifest))
        return sr_error_set(err, SR_E_NOTFOUND, q->manifest, -1, -1, "no such manifest");
    if (q->output && !q->force && sr_path_exists(q->output))
        return sr_error_set(err, SR_E_EXISTS, q->output, -1, -1,
                            "output exists (use --force to replace it)");
    return SR_OK;
}

static int qa_run(const qa_opts *q)
{
    sr_error err;
    sr_error_clear(&err);
    sr_qa_thresholds th = sr_qa_defaults();
    cJSON *m = NULL;
    sr_status s = qa_check(q, &err);
    if (s == SR_OK && q->manifest)
        s = sr_json_read_file(q->manifest, &m, &err);
    if (s == SR_OK)
        sr_qa_thresholds_from_json(&th, cJSON_GetObjectItem(m, "qa"));
    cJSON_Delete(m);
    sr_run *run = NULL;
    if (s == SR_OK)
        s = sr_run_read(q->rundir, true, &run, &err);
    cJSON *qa = NULL;
    int nf = 0, nw = 0;
    if (s == SR_OK)
        s = sr_qa_run(run, &th, &qa, &nf, &nw, &err);
    if (s == SR_OK && q->output)
        s = sr_json_write_file(q->output, qa, q->force, &err);
    if (s != SR_OK) {
        sr_error_print(&err);
        sr_run_free(run);
        cJSON_Delete(qa);
        return sr_status_exit_code(s);
    }
    if (!q->quiet)
        sr_qa_print(qa, stdout); /* the human summary: -q silences it */
    sr_run_free(run);
    cJSON_Delete(qa);
    if (q->strict && nf > 0) {
        fprintf(stderr, "snowride-ingest: %s: %d channel(s) failed QA (--strict)\n", q->rundir,
                nf);
        return 1;
    }
    return 0;
}

int sr_ingest_cmd_qa(int argc, char **argv)
{
    qa_opts q;
    memset(&q, 0, sizeof q);
    int rc = qa_parse(argc, argv, &q);
    return rc >= 0 ? rc : qa_run(&q);
}
