/* pipeline_main.c — snowride-pipeline: a whole test day, stage by stage,
 * each unit a separate process (docs/pipeline.md). */
#include <errno.h>
#include <libgen.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "snowride/cli.h"
#include "snowride/fsutil.h"
#include "snowride/log.h"
#include "snowride/pipeline.h"

static const sr_program PROG = {
    "snowride-pipeline",
    "run a whole test day: ingest -> reconstruct -> spectral -> sim -> validate report",
    "Usage:\n"
    "  snowride-pipeline DAY OUT [-j N] [--emit-jobs]\n"
    "  snowride-pipeline OUT [-j N]            the embedded test day (generated into OUT/day)\n"
    "  snowride-pipeline --default OUT [-j N]  same\n"
    "\n"
    "DAY holds manifest.json and the recordings it lists (docs/formats.md). Every unit of\n"
    "work (one recording, one segment, one simulation) is a separate process: the\n"
    "snowride-<stage> programs next to this one. A unit runs only when its output is\n"
    "missing or older than one of its inputs; independent units run in parallel; a\n"
    "failing unit is reported (with its log under OUT/logs/) and only the units that\n"
    "need it are held back. Ends with the report's path and Table 4.3 per run.\n"
    "\n"
    "Options:\n"
    "  -j, --jobs N     units run at once (default 2: the cores of the reference machine)\n"
    "  --emit-jobs      print the unit commands, grouped by dependency level, for GNU\n"
    "                   parallel or a cluster scheduler, instead of running them\n"
    "  --default        use the embedded test day (snowride-testday OUT/day)\n"
    "\n"
    "Progress (one line per unit, then the wall time per stage) goes to stderr when it\n"
    "is a terminal or with --progress; failures are always reported there.\n"
    "\n"
    "Example:\n"
    "  snowride pipeline out            # embedded day, report in out/report/index.html\n"};

enum { OPT_EMIT = SR_OPT_FIRST_FREE, OPT_DEFAULT };

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static long long mtime(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 ? (long long)sb.st_mtime : -1;
}

/* Generate the embedded day into dir unless it is newer than the generator. */
static int make_default_day(const char *bindir, const char *dir, bool progress)
{
    char gen[PATH_MAX + 32], manifest[PATH_MAX + 32];
    snprintf(gen, sizeof gen, "%s/snowride-testday", bindir);
    snprintf(manifest, sizeof manifest, "%s/manifest.json", dir);
    if (access(gen, X_OK) != 0) {
        sr_log_error("the embedded test day needs %s (not built)", gen);
        return SR_EXIT_INTERNAL;
    }
    if (mtime(manifest) >= mtime(gen) && mtime(manifest) > 0) {
        if (progress)
            fprintf(stderr, "[day] %s up to date\n", dir);
        return 0;
    }
    double t = now();
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        execl(gen, gen, "-o", dir, "--force", (char *)NULL);
        fprintf(stderr, "snowride-pipeline: cannot run %s: %s\n", gen, strerror(errno));
        _exit(127);
    }
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status)) {
        sr_log_error("generating the embedded test day into %s failed", dir);
        return SR_EXIT_INPUT;
    }
    if (progress)
        fprintf(stderr, "[day] embedded test day generated in %s (%.2f s)\n", dir, now() - t);
    return 0;
}

int main(int argc, char **argv)
{
    sr_cli cli;
    sr_cli_init(&cli, &PROG, argc, argv);
    struct option opts[] = {SR_CLI_COMMON_LONGOPTS,
                            {"jobs", required_argument, 0, 'j'},
                            {"emit-jobs", no_argument, 0, OPT_EMIT},
                            {"default", no_argument, 0, OPT_DEFAULT},
                            {0, 0, 0, 0}};
    long jobs = 2;
    bool emit = false, use_default = false;
    int c, stop;
    while ((c = sr_cli_next_option(&cli, argc, argv, SR_CLI_COMMON_SHORTOPTS "j:", opts,
                                   &stop)) != SR_CLI_END) {
        if (c == SR_CLI_STOP)
            return stop;
        switch (c) {
        case 'j':
            if (!sr_cli_parse_long(&cli, "--jobs", optarg, &jobs))
                return SR_EXIT_USAGE;
            if (jobs < 1 || jobs > 256)
                return sr_cli_usage_error(&cli, "--jobs must be 1..256, got %ld", jobs);
            break;
        case OPT_EMIT:
            emit = true;
            break;
        case OPT_DEFAULT:
            use_default = true;
            break;
        default:
            return sr_cli_usage_error(&cli, NULL);
        }
    }
    sr_cli_finish(&cli);
    int npos = argc - optind;
    const char *day = NULL, *out = cli.output;
    if (npos == 2 && !use_default) {
        day = argv[optind];
        out = argv[optind + 1];
    } else if (npos == 1) {
        out = argv[optind];
        use_default = true;
    } else if (!(npos == 0 && out)) {
        return sr_cli_usage_error(&cli, "give DAY OUT, or OUT for the embedded test day");
    } else {
        use_default = true;
    }
    /* progress on stderr when it is a terminal, or with --progress
     * (ARCHITECTURE.md "Conventions"); failures are always reported */
    bool progress = !cli.quiet && (cli.progress || isatty(STDERR_FILENO));

    char self[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) {
        sr_log_error("cannot find this program's folder (/proc/self/exe): %s", strerror(errno));
        return SR_EXIT_INTERNAL;
    }
    self[n] = '\0';
    char bindir[PATH_MAX];
    snprintf(bindir, sizeof bindir, "%s", dirname(self));

    /* absolute paths in every unit: the emitted jobs run from anywhere */
    char dayabs[PATH_MAX];
    if (!use_default) {
        if (!realpath(day, dayabs)) {
            sr_log_error("%s: %s", day, strerror(errno));
            return SR_EXIT_INPUT;
        }
        day = dayabs;
    }
    sr_error err;
    sr_error_clear(&err);
    if (sr_mkdirs(out, &err) != SR_OK) {
        sr_error_print(&err);
        return SR_EXIT_INPUT;
    }
    char outabs[PATH_MAX];
    if (!realpath(out, outabs)) {
        sr_log_error("%s: %s", out, strerror(errno));
        return SR_EXIT_INPUT;
    }
    char daybuf[PATH_MAX + 8];
    double t_start = now();
    if (use_default) {
        snprintf(daybuf, sizeof daybuf, "%s/day", outabs);
        if (!emit) {
            int rc = make_default_day(bindir, daybuf, progress);
            if (rc)
                return rc;
        }
        day = daybuf;
    }
    sr_pipeline *p = NULL;
    sr_status st = sr_pipeline_plan(day, outabs, bindir, &p, &err);
    if (st != SR_OK) {
        sr_error_print(&err);
        return sr_status_exit_code(st);
    }
    if (emit) {
        if (use_default)
            printf("# first: %s/snowride-testday -o %s --force\n", bindir, daybuf);
        sr_pipeline_emit(p, stdout);
        sr_pipeline_free(p);
        return SR_EXIT_OK;
    }
    if (progress)
        fprintf(stderr, "snowride-pipeline: %zu units, %ld at a time, logs in %s/logs\n", p->nunits,
                jobs, outabs);
    int failed = sr_pipeline_run(p, (int)jobs, progress);
    double wall = now() - t_start;

    /* the summary: Table 4.3 per run (validate's stdout), the report, times */
    char *summary = NULL;
    size_t slen = 0;
    if (p->summary[0] && sr_read_file(p->summary, &summary, &slen, NULL) == SR_OK && slen)
        fwrite(summary, 1, slen, stdout);
    free(summary);
    if (progress) {
        fputc('\n', stderr);
        sr_pipeline_print_times(p, stderr);
        fprintf(stderr, "total wall time %.2f s, %d failed unit(s)\n", wall, failed);
    }
    if (p->report[0] && sr_path_exists(p->report))
        printf("report: %s\n", p->report);
    else
        printf("report: not written (see %s/logs)\n", outabs);
    sr_pipeline_free(p);
    return failed ? SR_EXIT_INPUT : SR_EXIT_OK;
}
