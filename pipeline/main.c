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
#include <dirent.h>
#include <unistd.h>

#include "snowride/cli.h"
#include "snowride/fsutil.h"
#include "snowride/log.h"
#include "snowride/pipeline.h"
#include "snowride/proc.h"

static const sr_program PROG = {
    "snowride-pipeline",
    "run a whole test day: ingest -> reconstruct -> spectral -> sim -> validate report",
    "Usage:\n"
    "  snowride-pipeline DAY OUT [-j N] [--drive both|track|torque] [--force]\n"
    "  snowride-pipeline OUT [-j N] ...         the embedded test day (generated into OUT/day)\n"
    "  snowride-pipeline --default OUT ...      same\n"
    "  snowride-pipeline DAY OUT --emit-jobs DIR   the unit commands, not run\n"
    "  snowride-pipeline [DAY] OUT --cluster slurm|parallel DIR   job arrays, not run\n"
    "  snowride-pipeline collect DIR|OUT        what the cluster's tasks left\n"
    "\n"
    "DAY holds manifest.json and the recordings it lists (docs/formats.md); it is only\n"
    "read. OUT is the pipeline's own folder: a new or empty folder, or one an earlier\n"
    "pipeline run wrote (it holds OUT/.snowride-pipeline); any other existing folder is\n"
    "refused (exit 1, nothing written), so a folder of recordings is never taken for\n"
    "OUT. The embedded day is generated (and regenerated when the generator is newer)\n"
    "only in OUT/day of such a folder.\n"
    "\n"
    "Every unit of work (one recording, one segment, one simulation) is a separate\n"
    "process: the snowride-<stage> programs next to this one. A unit runs only when\n"
    "its output is missing or older than one of its inputs (--force: every unit runs);\n"
    "independent units run in parallel; a failing unit is reported (with its log under\n"
    "OUT/logs/) and only the units that need it are held back. Each vehicle run is\n"
    "simulated twice (--drive both): Sim_track follows the field run's distance-time\n"
    "history (same stretch, same speed: the ride ratios of Tables 4.3/4.4) and\n"
    "Sim_torque replays its measured drive torque (the seed's section 4.3; its Vxl\n"
    "initial slope tests traction and drag). Ends with Table 4.3 per run, the\n"
    "report's path and the wall time per stage.\n"
    "\n"
    "Options:\n"
    "  -j, --jobs N      units run at once (default: the online processors)\n"
    "  --drive D         both (default), track or torque: the simulations of each run\n"
    "  --emit-jobs DIR   write DIR/jobs.txt (the unit commands grouped by dependency\n"
    "                    level, for GNU parallel or a cluster scheduler; its first line\n"
    "                    sets OUT up) and the files the units read (DIR/pipeline.json,\n"
    "                    DIR/geometry/); nothing is written anywhere else\n"
    "  --cluster K DIR   K = slurm: DIR gets one job-array script and task file per\n"
    "                    dependency level (level 0 sets OUT up and, for the embedded\n"
    "                    day, generates it), run-task.sh and submit.sh (docs/cluster.md);\n"
    "                    K = parallel: DIR/level-K.txt for GNU parallel. Programs are\n"
    "                    named bare (PATH, or SNOWRIDE_PREFIX at submit time); nothing is\n"
    "                    written outside DIR. `collect DIR` (or OUT) then reports the\n"
    "                    units missing or failed with their logs, or the summary\n"
    "  --units-per-task K  --cluster slurm: K units per array task (default: one, as a\n"
    "                    day's levels are small; docs/cluster.md)\n"
    "  --vehicle FILE    the vehicle file of every simulation (default: the built-in\n"
    "                    mxz800-2004.json), e.g. snowride-calibrate's vehicle.json\n"
    "  --calibrate       add snowride-calibrate (docs/calibrate.md) once the runs' motion\n"
    "                    and the profiles are rebuilt: OUT/calibrate/ (vehicle.json and\n"
    "                    its report, linked from the day report), then a Sim_cal\n"
    "                    simulation of every vehicle run with that vehicle, which the\n"
    "                    report compares beside Sim_track\n"
    "  --calibrate-args 'A B ...'  snowride-calibrate options for that unit (implies\n"
    "                    --calibrate), e.g. '--runs C2P1,C4P1 --param centre.spring.scale'\n"
    "  --default         use the embedded test day (snowride-testday OUT/day)\n"
    "  --force           run every unit, even the up-to-date ones\n"
    "  -q                nothing on stdout or stderr but errors\n"
    "\n"
    "Progress (one line per unit, then the wall time per stage) goes to stderr when it\n"
    "is a terminal or with --progress; failures are always reported there.\n"
    "\n"
    "Examples:\n"
    "  snowride pipeline out                # embedded day, report in out/report/index.html\n"
    "  snowride pipeline /data/day1 out1    # a real day\n"};

enum { OPT_EMIT = SR_OPT_FIRST_FREE, OPT_DEFAULT, OPT_DRIVE, OPT_CLUSTER, OPT_VEHICLE, OPT_UPT,
       OPT_CALIBRATE, OPT_CAL_ARGS };
#define MAX_CAL_ARGS 24

/* Marker of a folder the pipeline created (or adopted empty). */
#define OUT_MARKER ".snowride-pipeline"
#define OUT_MARKER_TEXT "snowride-pipeline output folder (created by the pipeline; safe to regenerate)"
static long long mtime(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 ? (long long)sb.st_mtime : -1;
}

/* Generate the embedded day into dir unless it is newer than the generator. */
static int make_default_day(const char *bindir, const char *dir, bool progress, bool force)
{
    char gen[PATH_MAX + 32], manifest[PATH_MAX + 32];
    snprintf(gen, sizeof gen, "%s/snowride-testday", bindir);
    snprintf(manifest, sizeof manifest, "%s/manifest.json", dir);
    if (access(gen, X_OK) != 0) {
        sr_log_error("the embedded test day needs %s (not built)", gen);
        return SR_EXIT_INTERNAL;
    }
    if (!force && mtime(manifest) >= mtime(gen) && mtime(manifest) > 0) {
        if (progress)
            fprintf(stderr, "[day] %s up to date\n", dir);
        return 0;
    }
    double t = sr_monotonic_s();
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
        fprintf(stderr, "[day] embedded test day generated in %s (%.2f s)\n", dir, sr_monotonic_s() - t);
    return 0;
}

/* ---- options (GMT module shape: parse, check, run) ---- */
typedef struct pipe_opts {
    sr_cli cli;
    long jobs;
    const char *emit;          /* --emit-jobs DIR, or the --cluster DIR */
    const char *cluster;       /* --cluster KIND DIR: slurm or parallel */
    long units_per_task;       /* --units-per-task K (0: sized by core/jobarray) */
    const char *collect;       /* collect DIR|OUT */
    const char *vehicle;       /* --vehicle FILE (absolute) */
    char vehicle_abs[PATH_MAX];
    bool use_default;
    sr_pipe_drive drive;
    const char *day, *out;
    bool calibrate;            /* --calibrate */
    char cal_buf[2048];        /* --calibrate-args, split at blanks into cal_args */
    const char *cal_args[MAX_CAL_ARGS + 1];
} pipe_opts;

/* --calibrate-args 'A B ...': snowride-calibrate's own options, split at blanks. */
static int parse_cal_args(pipe_opts *o, const char *text)
{
    snprintf(o->cal_buf, sizeof o->cal_buf, "%s", text);
    size_t n = 0;
    for (char *t = strtok(o->cal_buf, " \t"); t; t = strtok(NULL, " \t")) {
        if (n == MAX_CAL_ARGS)
            return sr_cli_usage_error(&o->cli, "--calibrate-args: at most %d words", MAX_CAL_ARGS);
        o->cal_args[n++] = t;
    }
    o->cal_args[n] = NULL;
    o->calibrate = true;
    return -1;
}

static int parse_pipe_opts(pipe_opts *o, int argc, char **argv)
{
    memset(o, 0, sizeof *o);
    sr_cli_init(&o->cli, &PROG, argc, argv);
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    o->jobs = ncpu >= 1 ? (ncpu > 256 ? 256 : ncpu) : 1;
    static const struct option opts[] = {SR_CLI_COMMON_LONGOPTS,
                                         {"jobs", required_argument, 0, 'j'},
                                         {"emit-jobs", required_argument, 0, OPT_EMIT},
                                         {"default", no_argument, 0, OPT_DEFAULT},
                                         {"drive", required_argument, 0, OPT_DRIVE},
                                         {"cluster", required_argument, 0, OPT_CLUSTER},
                                         {"vehicle", required_argument, 0, OPT_VEHICLE},
                                         {"units-per-task", required_argument, 0, OPT_UPT},
                                         {"calibrate", no_argument, 0, OPT_CALIBRATE},
                                         {"calibrate-args", required_argument, 0, OPT_CAL_ARGS},
                                         {0, 0, 0, 0}};
    int c, stop;
    while ((c = sr_cli_next_option(&o->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS "j:", opts,
                                   &stop)) != SR_CLI_END) {
        if (c == SR_CLI_STOP)
            return stop;
        switch (c) {
        case 'j':
            if (!sr_cli_parse_long(&o->cli, "--jobs", optarg, &o->jobs))
                return SR_EXIT_USAGE;
            if (o->jobs < 1 || o->jobs > 256)
                return sr_cli_usage_error(&o->cli, "--jobs must be 1..256, got %ld", o->jobs);
            break;
        case OPT_EMIT: o->emit = optarg; break;
        case OPT_VEHICLE:
            /* absolute: the units run from anywhere */
            if (!realpath(optarg, o->vehicle_abs)) {
                sr_log_error("--vehicle %s: %s", optarg, strerror(errno));
                return SR_EXIT_INPUT;
            }
            o->vehicle = o->vehicle_abs;
            break;
        case OPT_CLUSTER: /* --cluster KIND DIR: the folder is the next argument */
            if (strcmp(optarg, "slurm") && strcmp(optarg, "parallel"))
                return sr_cli_usage_error(&o->cli, "--cluster '%s': expected slurm or parallel", optarg);
            if (optind >= argc || argv[optind][0] == '-')
                return sr_cli_usage_error(&o->cli, "--cluster %s needs the job folder: --cluster %s DIR",
                                          optarg, optarg);
            o->cluster = optarg;
            o->emit = argv[optind++];
            break;
        case OPT_UPT:
            if (!sr_cli_parse_long(&o->cli, "--units-per-task", optarg, &o->units_per_task))
                return SR_EXIT_USAGE;
            if (o->units_per_task < 1 || o->units_per_task > 100000)
                return sr_cli_usage_error(&o->cli, "--units-per-task must be 1..100000");
            break;
        case OPT_DEFAULT: o->use_default = true; break;
        case OPT_CALIBRATE: o->calibrate = true; break;
        case OPT_CAL_ARGS:
            if ((stop = parse_cal_args(o, optarg)) >= 0)
                return stop;
            break;
        case OPT_DRIVE:
            if (strcmp(optarg, "both") == 0)
                o->drive = SR_PIPE_DRIVE_BOTH;
            else if (strcmp(optarg, "track") == 0)
                o->drive = SR_PIPE_DRIVE_TRACK;
            else if (strcmp(optarg, "torque") == 0)
                o->drive = SR_PIPE_DRIVE_TORQUE;
            else
                return sr_cli_usage_error(&o->cli, "--drive '%s': expected both, track or torque", optarg);
            break;
        default: return sr_cli_usage_error(&o->cli, NULL);
        }
    }
    sr_cli_finish(&o->cli);
    int npos = argc - optind;
    o->out = o->cli.output;
    if (npos == 2 && !strcmp(argv[optind], "collect")) {
        o->collect = argv[optind + 1];
        return -1;
    }
    if (npos == 2 && !o->use_default) {
        o->day = argv[optind];
        o->out = argv[optind + 1];
    } else if (npos == 1) {
        o->out = argv[optind];
        o->use_default = true;
    } else if (npos == 0 && o->out) {
        o->use_default = true;
    } else {
        return sr_cli_usage_error(&o->cli, "give DAY OUT, or OUT for the embedded test day");
    }
    return -1;
}

/* 0: absent or an empty folder; 1: a pipeline output (the marker, or an
 * output of a version before the marker: pipeline.json and logs/); 2: any
 * other file or folder. */
static int out_kind(const char *out)
{
    struct stat sb;
    if (stat(out, &sb) != 0)
        return 0;
    if (!S_ISDIR(sb.st_mode))
        return 2;
    char f[PATH_MAX + 32], g[PATH_MAX + 32];
    snprintf(f, sizeof f, "%s/" OUT_MARKER, out);
    if (access(f, F_OK) == 0)
        return 1;
    snprintf(f, sizeof f, "%s/pipeline.json", out);
    snprintf(g, sizeof g, "%s/logs", out);
    if (access(f, F_OK) == 0 && stat(g, &sb) == 0 && S_ISDIR(sb.st_mode))
        return 1;
    DIR *d = opendir(out);
    if (!d)
        return 2;
    int kind = 0;
    struct dirent *e;
    while (kind == 0 && (e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            kind = 2;
    closedir(d);
    return kind;
}

/* OUT (or the --emit-jobs folder) is safe to write; DAY is readable and not OUT. */
static int check_pipe_opts(const pipe_opts *o)
{
    if (o->collect)
        return 0;
    const char *target = o->emit ? o->emit : o->out;
    int kind = out_kind(target);
    if (o->cluster) {
        char mark[PATH_MAX + 32];
        snprintf(mark, sizeof mark, "%s/out.txt", o->emit);
        if (kind == 2 && (!o->cli.force || access(mark, F_OK) != 0)) {
            sr_log_error("%s: exists%s: refusing to write into it; give a new or empty folder", o->emit,
                         access(mark, F_OK) == 0 ? " (a job folder: --force to write it again)"
                                                 : " and is not a job folder (no out.txt)");
            return SR_EXIT_INPUT;
        }
    } else if (o->emit) {
        char jobs[PATH_MAX + 32];
        snprintf(jobs, sizeof jobs, "%s/jobs.txt", o->emit);
        if (kind == 2 && access(jobs, F_OK) != 0) {
            sr_log_error("%s: exists and is not an --emit-jobs folder (no jobs.txt): refusing to "
                         "write into it; give a new or empty folder", o->emit);
            return SR_EXIT_INPUT;
        }
    } else if (kind == 2) {
        char man[PATH_MAX + 32];
        snprintf(man, sizeof man, "%s/manifest.json", o->out);
        bool is_day = access(man, F_OK) == 0;
        sr_log_error("%s: exists and is not a pipeline output folder (no %s): refusing to write "
                     "into it; give a new or empty folder%s", o->out, OUT_MARKER,
                     is_day ? " (it holds a manifest.json: to process that day, run "
                              "`snowride pipeline DAY OUT` with a new OUT)" : "");
        return SR_EXIT_INPUT;
    }
    if (o->day) {
        char a[PATH_MAX], b[PATH_MAX];
        if (!realpath(o->day, a)) {
            sr_log_error("%s: %s", o->day, strerror(errno));
            return SR_EXIT_INPUT;
        }
        if (realpath(o->out, b) && strcmp(a, b) == 0) {
            sr_log_error("%s: DAY and OUT are the same folder; OUT must be a folder of its own", o->out);
            return SR_EXIT_INPUT;
        }
    }
    return 0;
}

/* Create OUT and mark it as the pipeline's. */
static int make_out(const char *out)
{
    sr_error err;
    sr_error_clear(&err);
    char f[PATH_MAX + 32];
    snprintf(f, sizeof f, "%s/" OUT_MARKER, out);
    static const char text[] = OUT_MARKER_TEXT "\n";
    if (sr_mkdirs(out, &err) != SR_OK ||
        (access(f, F_OK) != 0 &&
         sr_write_file_atomic(f, text, sizeof text - 1, true, &err) != SR_OK)) {
        sr_error_print(&err);
        return SR_EXIT_INPUT;
    }
    return 0;
}

static char *abs_path(const char *path, char *buf)
{
    if (!realpath(path, buf)) {
        sr_log_error("%s: %s", path, strerror(errno));
        return NULL;
    }
    return buf;
}

/* The shell line that sets OUT up from the plan's files in the job folder. */
static void setup_line(const pipe_opts *o, const sr_pipeline *p, char *buf, size_t size)
{
    snprintf(buf, size,
             "mkdir -p '%s' && cp -R '%s/pipeline.json' '%s/geometry' '%s/' && echo '" OUT_MARKER_TEXT "' > "
             "'%s/" OUT_MARKER "' && mkdir -p '%s'/logs '%s'/runs '%s'/profiles '%s'/roughness "
             "'%s'/sim '%s'/sim_torque '%s'/sim_lp '%s'/stamps%s%s%s",
             p->out, o->emit, o->emit, p->out, p->out, p->out, p->out, p->out, p->out, p->out, p->out,
             p->out, p->out, o->calibrate ? " '" : "", o->calibrate ? p->out : "",
             o->calibrate ? "'/sim_cal" : "");
}

/* --cluster KIND DIR: job arrays (or GNU parallel level files) in DIR, whose
 * setup job also records DIR in OUT/.snowride-jobs for `collect OUT`. */
static int cluster_jobs(const pipe_opts *o, const sr_pipeline *p, const char *day, const char *emitabs)
{
    char setup[4 * PATH_MAX + 16 * 1024], path[PATH_MAX + 32];
    setup_line(o, p, setup, sizeof setup);
    size_t n = strlen(setup);
    snprintf(setup + n, sizeof setup - n, " && echo '%s' > '%s/.snowride-jobs'", emitabs, p->out);
    sr_error err;
    sr_error_clear(&err);
    snprintf(path, sizeof path, "%s/out.txt", o->emit);
    char text[PATH_MAX + 2];
    snprintf(text, sizeof text, "%s\n", p->out);
    sr_status st = sr_write_file_atomic(path, text, strlen(text), true, &err);
    if (!st)
        st = sr_pipeline_cluster(p, o->cluster, o->emit, setup, o->use_default ? day : NULL,
                                 (int)o->units_per_task, &err);
    if (st) {
        sr_error_print(&err);
        return sr_status_exit_code(st);
    }
    if (!o->cli.quiet)
        printf("jobs: %s (%zu units and setup; %s)\n", o->emit, p->nunits,
               strcmp(o->cluster, "slurm") ? "GNU parallel: level-K.txt" : "submit with submit.sh");
    return 0;
}

/* collect DIR|OUT: what the job arrays left (pipeline/cluster.c). */
static int collect_jobs(const pipe_opts *o)
{
    sr_error err;
    sr_error_clear(&err);
    sr_status st = sr_pipeline_collect(o->collect, o->cli.quiet ? stderr : stdout, &err);
    if (st)
        sr_error_print(&err);
    return sr_status_exit_code(st);
}

/* --emit-jobs DIR: DIR/jobs.txt, the setup line first. */
static int emit_jobs(const pipe_opts *o, const sr_pipeline *p, const char *bindir, const char *day)
{
    char path[PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/jobs.txt", o->emit);
    FILE *f = fopen(path, "w");
    if (!f) {
        sr_log_error("%s: %s", path, strerror(errno));
        return SR_EXIT_INPUT;
    }
    char setup[4 * PATH_MAX + 16 * 1024];
    setup_line(o, p, setup, sizeof setup);
    fprintf(f, "# setup: %s\n", setup);
    if (o->use_default)
        fprintf(f, "# first: %s/snowride-testday -o %s --force\n", bindir, day);
    sr_pipeline_emit(p, f);
    fclose(f);
    if (!o->cli.quiet)
        printf("jobs: %s (%zu units)\n", path, p->nunits);
    return 0;
}

/* The summary: Table 4.3 per run (validate's stdout), the report, times. */
static void print_summary(const pipe_opts *o, const sr_pipeline *p, bool progress, double wall,
                          int failed, const char *outabs)
{
    if (o->cli.quiet)
        return;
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
}

static int run_pipeline(const pipe_opts *o)
{
    /* progress on stderr when it is a terminal, or with --progress
     * (ARCHITECTURE.md "Conventions"); failures are always reported */
    bool progress = !o->cli.quiet && (o->cli.progress || isatty(STDERR_FILENO));
    char self[PATH_MAX], bindir[PATH_MAX], dayabs[PATH_MAX], outabs[PATH_MAX], emitabs[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) {
        sr_log_error("cannot find this program's folder (/proc/self/exe): %s", strerror(errno));
        return SR_EXIT_INTERNAL;
    }
    self[n] = '\0';
    snprintf(bindir, sizeof bindir, "%s", dirname(self));
    /* absolute paths in every unit: the emitted jobs run from anywhere */
    const char *day = o->day;
    if (day && !(day = abs_path(day, dayabs)))
        return SR_EXIT_INPUT;
    sr_error err;
    sr_error_clear(&err);
    const char *aux = NULL;
    if (o->emit) {
        if (sr_mkdirs(o->emit, &err) != SR_OK) {
            sr_error_print(&err);
            return SR_EXIT_INPUT;
        }
        if (!(aux = abs_path(o->emit, emitabs)))
            return SR_EXIT_INPUT;
        /* OUT need not exist: its absolute path from its parent */
        char parent[PATH_MAX], base[PATH_MAX], tmp[PATH_MAX];
        snprintf(tmp, sizeof tmp, "%s", o->out);
        snprintf(base, sizeof base, "%s", basename(tmp));
        snprintf(tmp, sizeof tmp, "%s", o->out);
        if (!abs_path(dirname(tmp), parent))
            return SR_EXIT_INPUT;
        snprintf(outabs, sizeof outabs, "%.2000s/%.1000s", parent, base);
    } else {
        int rc = make_out(o->out);
        if (rc || !abs_path(o->out, outabs))
            return rc ? rc : SR_EXIT_INPUT;
    }
    char daybuf[PATH_MAX + 8];
    double t_start = sr_monotonic_s();
    char plan_day[PATH_MAX + 16] = "", plan_manifest[PATH_MAX + 32] = "";
    if (o->use_default) {
        snprintf(daybuf, sizeof daybuf, "%s/day", outabs);
        if (!o->emit) {
            int rc = make_default_day(bindir, daybuf, progress, o->cli.force);
            if (rc)
                return rc;
        } else {
            /* The setup job generates OUT/day on the cluster; the plan needs its
             * manifest now: a copy generated inside the job folder (the generator
             * is deterministic), removed once planned. */
            snprintf(plan_day, sizeof plan_day, "%s/plan-day", aux);
            snprintf(plan_manifest, sizeof plan_manifest, "%s/manifest.json", plan_day);
            int rc = make_default_day(bindir, plan_day, false, true);
            if (rc)
                return rc;
        }
        day = daybuf;
    }
    sr_pipeline_opts po;
    sr_pipeline_opts_init(&po);
    po.day = day;
    po.out = outabs;
    po.bindir = bindir;
    po.aux = aux;
    po.drive = o->drive;
    po.manifest_from = plan_manifest[0] ? plan_manifest : NULL;
    po.vehicle = o->vehicle;
    po.calibrate = o->calibrate;
    po.calibrate_args = o->cal_args;
    sr_pipeline *p = NULL;
    sr_status st = sr_pipeline_plan(&po, &p, &err);
    if (plan_day[0])
        sr_remove_tree(plan_day);
    if (st != SR_OK) {
        sr_error_print(&err);
        return sr_status_exit_code(st);
    }
    p->force = o->cli.force;
    if (o->emit) {
        int rc = o->cluster ? cluster_jobs(o, p, daybuf, aux) : emit_jobs(o, p, bindir, daybuf);
        sr_pipeline_free(p);
        return rc;
    }
    if (progress)
        fprintf(stderr, "snowride-pipeline: %zu units, %ld at a time, logs in %s/logs\n",
                p->nunits, o->jobs, outabs);
    int failed = sr_pipeline_run(p, (int)o->jobs, progress);
    print_summary(o, p, progress, sr_monotonic_s() - t_start, failed, outabs);
    sr_pipeline_free(p);
    return failed ? SR_EXIT_INPUT : SR_EXIT_OK;
}

int main(int argc, char **argv)
{
    pipe_opts o;
    int rc = parse_pipe_opts(&o, argc, argv);
    if (rc >= 0)
        return rc;
    rc = check_pipe_opts(&o);
    if (!rc && o.collect)
        return collect_jobs(&o);
    return rc ? rc : run_pipeline(&o);
}
