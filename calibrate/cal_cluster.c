/* cal_cluster.c — snowride-calibrate's multi-starts as cluster units, the
 * unit that picks the best, and collect (cal_cluster.h; issue 19). */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/fsutil.h"
#include "snowride/jobarray.h"
#include "snowride/json.h"
#include "snowride/log.h"
#include "snowride/proc.h"
#include "cal_cluster.h"

int sr_cal_cluster_option(const sr_cli *cli, int c, int argc, char **argv, sr_cal_cluster *k)
{
    k->argc = argc;
    k->argv = argv;
    switch (c) {
    case SR_CAL_O_CLUSTER: /* --cluster KIND DIR: the folder is the next argument */
        if (strcmp(optarg, "slurm") && strcmp(optarg, "parallel"))
            return sr_cli_usage_error(cli, "--cluster '%s': expected slurm or parallel", optarg);
        if (optind >= argc || argv[optind][0] == '-')
            return sr_cli_usage_error(cli, "--cluster %s needs the job folder: --cluster %s DIR",
                                      optarg, optarg);
        k->kind = optarg;
        k->dir = argv[optind++];
        return 0;
    case SR_CAL_O_UNIT: {
        char *end = NULL;
        k->unit = optarg;
        k->start = 0;
        if (!strncmp(optarg, "start-", 6)) {
            long n = strtol(optarg + 6, &end, 10);
            k->start = (*end || n < 1 || n > 64) ? -1 : (int)n;
        } else if (strcmp(optarg, "pick")) {
            k->start = -1;
        }
        if (k->start < 0)
            return sr_cli_usage_error(cli, "--cluster-unit '%s': expected start-N or pick", optarg);
        return 0;
    }
    case SR_CAL_O_UPT:
        if (!sr_cli_parse_long(cli, "--units-per-task", optarg, &k->units_per_task))
            return SR_EXIT_USAGE;
        if (k->units_per_task < 1 || k->units_per_task > 64)
            return sr_cli_usage_error(cli, "--units-per-task must be 1..64");
        return 0;
    default:
        return -1;
    }
}

bool sr_cal_cluster_writes_cal(const sr_cal_cluster *k)
{
    return !k->kind || (k->unit && k->start == 0);
}

/* Whether path points into arg (the option's value getopt left there), and
 * at which offset: "-oCAL" and "--vehicle=F" carry it inside the word. */
static bool path_at(const char *arg, const char *path, size_t *off)
{
    if (!path)
        return false;
    for (size_t i = 0, n = strlen(arg); i <= n; i++)
        if (arg + i == path) {
            *off = i;
            return true;
        }
    return false;
}

/* This command line as a unit's: the program bare, OUT, CAL, --vehicle and
 * DIR absolute (they were given relative to this machine's working folder),
 * every other word as it was, then --cluster-unit UNIT. malloc'ed. */
static char *unit_command(const sr_cal_cluster *k, const char *const paths[4], const char *unit,
                          sr_error *err)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) {
        sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "job line");
        return NULL;
    }
    fputs("snowride-calibrate", f);
    bool ok = true;
    for (int i = 1; ok && i < k->argc; i++) {
        const char *a = k->argv[i];
        size_t off = 0;
        int which = -1;
        for (int p = 0; p < 4 && which < 0; p++)
            if (path_at(a, paths[p], &off))
                which = p;
        fputc(' ', f);
        if (which < 0) {
            sr_shell_quote(f, a);
            continue;
        }
        char abs[PATH_MAX], word[PATH_MAX + 64];
        ok = sr_job_abspath(paths[which], abs, sizeof abs) &&
             (size_t)snprintf(word, sizeof word, "%.*s%s", (int)off, a, abs) < sizeof word;
        if (ok)
            sr_shell_quote(f, word);
    }
    fputs(" --cluster-unit ", f);
    sr_shell_quote(f, unit);
    fclose(f);
    if (!ok) {
        free(buf);
        sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "a path of the command line is too long");
        return NULL;
    }
    return buf;
}

static sr_status add_unit(sr_jobplan *jp, const sr_cal_cluster *k, const char *const paths[4],
                          int level, const char *id, const char *kind, sr_error *err)
{
    char *cmd = unit_command(k, paths, id, err);
    if (!cmd)
        return err->status;
    sr_status st = sr_jobplan_add(jp, level, id, kind, cmd, err);
    free(cmd);
    return st;
}

/* The plan: level 0 a unit per start, level 1 pick. */
static sr_status write_plan(const sr_cal_cluster *k, const sr_cal_problem *c,
                            const char *const paths[4], const char *tmp, sr_error *err)
{
    sr_jobplan *jp = sr_jobplan_new();
    if (!jp)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "job plan");
    int starts = c->opts.starts > 0 ? c->opts.starts : 1;
    sr_status st = SR_OK;
    for (int s = 1; s <= starts && st == SR_OK; s++) {
        char id[32];
        snprintf(id, sizeof id, "start-%d", s);
        st = add_unit(jp, k, paths, 0, id, "start", err);
    }
    if (st == SR_OK)
        st = add_unit(jp, k, paths, 1, "pick", "pick", err);
    if (st == SR_OK && !strcmp(k->kind, "slurm")) {
        /* A start is max_iter x (np + 1) x runs simulations in -j threads:
         * minutes, so one start per task unless asked (jobarray.h). */
        int cpus = c->opts.jobs > 0 ? c->opts.jobs : 1;
        sr_job_kind kinds[] = {{"start", cpus, 2048, 240, 600}, {"pick", cpus, 2048, 60, 60}};
        sr_jobplan_opts jo;
        sr_jobplan_opts_default(&jo);
        jo.name = "snowride-calibrate";
        jo.kinds = kinds;
        jo.nkinds = 2;
        jo.units_per_task = (int)k->units_per_task;
        st = sr_jobplan_write_slurm_into(jp, tmp, &jo, err);
    } else if (st == SR_OK) {
        st = sr_jobplan_write_parallel_into(jp, tmp, err);
    }
    sr_jobplan_free(jp);
    return st;
}

sr_status sr_cal_cluster_emit(const sr_cal_cluster *k, const sr_cal_problem *c,
                              const char *out_dir, const char *cal_dir, const char *vehicle,
                              bool force, bool quiet, sr_error *err)
{
    const char *paths[4] = {out_dir, cal_dir, vehicle, k->dir};
    char path[PATH_MAX + 32], cal_abs[PATH_MAX + 2];
    if (!sr_job_abspath(cal_dir, cal_abs, sizeof cal_abs - 1))
        return sr_error_set(err, SR_E_INVALID, cal_dir, -1, -1, "path too long");
    sr_adir *d = NULL;
    sr_status st = sr_adir_begin(k->dir, force, &d, err);
    if (st != SR_OK)
        return st;
    const char *tmp = sr_adir_path(d);
    st = sr_mkdirs(sr_path_join(path, sizeof path, tmp, "starts"), err);
    if (st == SR_OK) {
        strcat(cal_abs, "\n"); /* collect finds CAL here */
        st = sr_write_file_atomic(sr_path_join(path, sizeof path, tmp, "cal.txt"), cal_abs,
                                  strlen(cal_abs), true, err);
    }
    if (st == SR_OK)
        st = write_plan(k, c, paths, tmp, err);
    if (st != SR_OK) {
        sr_adir_abort(d);
        return st;
    }
    st = sr_adir_commit(d, err);
    if (st == SR_OK && !quiet)
        printf("jobs: %s (%d starts, then pick; %s)\n", k->dir,
               c->opts.starts > 0 ? c->opts.starts : 1,
               strcmp(k->kind, "slurm") ? "GNU parallel: level-0.txt then level-1.txt"
                                        : "submit with submit.sh; then snowride-calibrate collect");
    return st;
}

static void memo_path(const sr_cal_cluster *k, int s, const char *ext, char *buf, size_t size)
{
    snprintf(buf, size, "%s/starts/%d.%s", k->dir, s, ext);
}

sr_status sr_cal_cluster_unit_begin(sr_cal_cluster *k, sr_cal_problem *c, sr_error *err)
{
    int starts = c->opts.starts > 0 ? c->opts.starts : 1;
    if (k->start > starts)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "--cluster-unit %s: the calibration has %d start(s)", k->unit, starts);
    if (!(k->memo = cal_memo_new(c->np)))
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "memo");
    c->memo = k->memo;
    if (k->start > 0) {
        c->opts.only_start = k->start;
        return SR_OK;
    }
    cal_memo_shape shape;
    sr_status st = cal_memo_shape_of(c, &shape, err);
    for (int s = 1; s <= starts && st == SR_OK; s++) {
        char path[PATH_MAX];
        memo_path(k, s, "memo", path, sizeof path);
        if (!sr_path_exists(path))
            return sr_error_set(err, SR_E_NOTFOUND, path, -1, -1,
                                "start %d has not finished (collect says why)", s);
        st = cal_memo_read(k->memo, &shape, path, err);
    }
    return st;
}

/* DIR/starts/N.json: the start's own result, for people and collect. */
static sr_status write_start_json(const sr_cal_cluster *k, const sr_cal_problem *c, sr_error *err)
{
    cJSON *j = cJSON_CreateObject(), *p = cJSON_CreateObject();
    cJSON_AddNumberToObject(j, "start", k->start);
    cJSON_AddNumberToObject(j, "chi2", c->chi2_end);
    cJSON_AddStringToObject(j, "stop", c->stop_reason);
    cJSON_AddNumberToObject(j, "simulations", (double)c->nsims);
    for (size_t i = 0; i < c->np; i++)
        cJSON_AddNumberToObject(p, c->p[i].path, c->p[i].value);
    cJSON_AddItemToObject(j, "parameters", p);
    char path[PATH_MAX];
    memo_path(k, k->start, "json", path, sizeof path);
    sr_status st = sr_json_write_file(path, j, true, err);
    cJSON_Delete(j);
    return st;
}

/* start-N: the start's result and memo into DIR/starts. */
static sr_status end_start(const sr_cal_cluster *k, const sr_cal_problem *c, bool quiet,
                           sr_error *err)
{
    uint64_t hits, misses;
    size_t entries;
    cal_memo_counts(k->memo, &hits, &misses, &entries);
    cal_memo_shape shape;
    char path[PATH_MAX];
    memo_path(k, k->start, "memo", path, sizeof path);
    sr_status st = cal_memo_shape_of(c, &shape, err);
    if (st == SR_OK)
        st = write_start_json(k, c, err);
    if (st == SR_OK) /* last: its presence says the start is complete */
        st = cal_memo_write(k->memo, &shape, path, err);
    if (st == SR_OK && !quiet)
        printf("start %d: chi2 %.6g (%s); %zu simulations kept in %s\n", k->start, c->chi2_end,
               c->stop_reason, entries, path);
    return st;
}

sr_status sr_cal_cluster_unit_end(sr_cal_cluster *k, sr_cal_problem *c, sr_status st, bool quiet,
                                  sr_error *err)
{
    if (st == SR_OK && k->memo && k->start > 0) {
        st = end_start(k, c, quiet, err);
    } else if (st == SR_OK && k->memo && !quiet) {
        uint64_t hits, misses;
        size_t entries;
        cal_memo_counts(k->memo, &hits, &misses, &entries);
        fprintf(stderr, "snowride-calibrate: %llu of %llu simulations found in the starts' memos, "
                        "%llu made here\n", (unsigned long long)hits,
                (unsigned long long)(hits + misses), (unsigned long long)misses);
    }
    if (c)
        c->memo = NULL;
    cal_memo_free(k->memo);
    k->memo = NULL;
    return st;
}

static const sr_program COLLECT = {
    "snowride-calibrate collect",
    "what the cluster units of a calibration left (docs/cluster.md)",
    "Usage:\n"
    "  snowride-calibrate collect DIR [-q]\n"
    "\n"
    "DIR is a job folder written by snowride-calibrate ... --cluster slurm DIR. Lists every\n"
    "unit that failed (exit code, log) or did not run; when all are done, the pick unit's\n"
    "summary and the calibrated vehicle's path. Exit 0 only then.\n"};

/* The pick unit's log (the in-process summary) and CAL's files. */
static sr_status report_cal(const char *dir, FILE *rep, bool quiet, sr_error *err)
{
    char path[2 * PATH_MAX], *text = NULL, cal[PATH_MAX];
    size_t len = 0;
    snprintf(path, sizeof path, "%s/cal.txt", dir);
    sr_status st = sr_read_file(path, &text, &len, err);
    if (st != SR_OK)
        return st;
    snprintf(cal, sizeof cal, "%.*s", (int)strcspn(text, "\n"), text);
    free(text);
    snprintf(path, sizeof path, "%s/vehicle.json", cal);
    if (!sr_path_exists(path))
        return sr_error_set(err, SR_E_NOTFOUND, path, -1, -1, "the pick unit reported success "
                            "but the calibrated vehicle is not there");
    if (quiet)
        return SR_OK;
    snprintf(path, sizeof path, "%s/logs/pick.log", dir);
    if (sr_read_file(path, &text, &len, NULL) == SR_OK)
        fwrite(text, 1, len, rep);
    free(text);
    fprintf(rep, "calibrated vehicle: %s/vehicle.json\nreport: %s/index.html\n", cal, cal);
    return SR_OK;
}

int sr_cal_cluster_collect_main(int argc, char **argv)
{
    sr_cli cli;
    sr_error err;
    sr_error_clear(&err);
    sr_cli_init(&cli, &COLLECT, argc, argv);
    static const struct option opts[] = {SR_CLI_COMMON_LONGOPTS, {0, 0, 0, 0}};
    int c, stop = SR_EXIT_USAGE;
    optind = 1;
    /* only the common options (-q, -h, ...) */
    if ((c = sr_cli_next_option(&cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts, &stop)) != SR_CLI_END)
        return c == SR_CLI_STOP ? stop : sr_cli_usage_error(&cli, NULL);
    sr_cli_finish(&cli);
    if (argc - optind != 1)
        return sr_cli_usage_error(&cli, "expected the job folder DIR");
    FILE *rep = cli.quiet ? NULL : stdout; /* -q: only the error says what is not done */
    sr_status st = sr_jobplan_collect_report(argv[optind], rep, &err);
    if (st == SR_OK)
        st = report_cal(argv[optind], rep, cli.quiet, &err);
    if (st != SR_OK)
        sr_error_print(&err);
    return sr_status_exit_code(st);
}
