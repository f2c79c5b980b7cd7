/* pipeline_run.c — running the planned units as separate processes
 * (pipeline.h): fork/exec with stdout/stderr to the unit's log, at most
 * `jobs` at once, a unit skipped when its output is newer than every input,
 * a failure holding back only what depends on it. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "snowride/json.h"
#include "snowride/pipeline.h"
#include "snowride/proc.h"

/* mtime in ns, -1 when missing; a folder counts by its run.json. */
static long long mtime_ns(const char *path)
{
    struct stat sb;
    if (stat(path, &sb) != 0)
        return -1;
    if (S_ISDIR(sb.st_mode)) {
        char f[SR_PIPE_PATH + 16];
        snprintf(f, sizeof f, "%s/run.json", path);
        if (stat(f, &sb) != 0)
            return -1;
    }
    return (long long)sb.st_mtim.tv_sec * 1000000000LL + sb.st_mtim.tv_nsec;
}

static bool up_to_date(const sr_unit *u)
{
    long long out = mtime_ns(u->output);
    if (out < 0)
        return false;
    for (int i = 0; i < u->ninputs; i++) {
        long long in = mtime_ns(u->inputs[i]);
        if (in < 0 || in > out)
            return false;
    }
    return true;
}

/* Dependency level of each unit (0: no deps). */
void sr_pipeline_levels(const sr_pipeline *p, int *lev)
{
    for (size_t i = 0; i < p->nunits; i++) {
        int l = 0;
        for (int d = 0; d < p->units[i].ndeps; d++) {
            int dl = lev[p->units[i].deps[d]] + 1;
            if (dl > l)
                l = dl;
        }
        lev[i] = l; /* units are planned after their deps */
    }
}

/* One unit as a shell line: the program (by its name alone when bare, for a
 * cluster whose PATH or SNOWRIDE_PREFIX finds it), its arguments, stdout and
 * stderr redirected, the stamp touched after success. */
static void emit_unit(FILE *f, const sr_unit *u, bool bare)
{
    for (int a = 0; a < u->argc; a++) {
        if (a)
            fputc(' ', f);
        const char *slash = a == 0 && bare ? strrchr(u->argv[0], '/') : NULL;
        sr_shell_quote(f, slash ? slash + 1 : u->argv[a]);
    }
    if (u->out[0]) {
        fputs(" > ", f);
        sr_shell_quote(f, u->out);
    }
    fputs(" 2> ", f);
    sr_shell_quote(f, u->log);
    if (u->stamp[0]) {
        fputs(" && touch ", f);
        sr_shell_quote(f, u->stamp);
    }
}

void sr_pipeline_emit(const sr_pipeline *p, FILE *f)
{
    int *lev = calloc(p->nunits ? p->nunits : 1, sizeof *lev);
    if (!lev)
        return;
    sr_pipeline_levels(p, lev);
    int maxl = 0;
    for (size_t i = 0; i < p->nunits; i++)
        if (lev[i] > maxl)
            maxl = lev[i];
    fprintf(f, "# snowride pipeline: %zu units in %d levels; the commands of one level are\n"
               "# independent (e.g. `parallel < level-k.txt`), a level needs the ones above.\n",
            p->nunits, maxl + 1);
    for (int l = 0; l <= maxl; l++) {
        fprintf(f, "# level %d\n", l);
        for (size_t i = 0; i < p->nunits; i++) {
            if (lev[i] != l)
                continue;
            emit_unit(f, &p->units[i], false);
            fputc('\n', f);
        }
    }
    free(lev);
}

char *sr_pipeline_unit_command(const sr_unit *u, bool bare)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f)
        return NULL;
    emit_unit(f, u, bare);
    if (fclose(f) != 0) {
        free(buf);
        return NULL;
    }
    return buf;
}

static pid_t start(sr_unit *u)
{
    fflush(NULL);
    pid_t pid = fork();
    if (pid != 0)
        return pid;
    /* child: logs, then the stage program */
    int fd = open(u->log, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    if (fd >= 0) {
        dup2(fd, STDERR_FILENO);
        if (!u->out[0])
            dup2(fd, STDOUT_FILENO);
        close(fd);
    }
    if (u->out[0]) {
        int fo = open(u->out, O_WRONLY | O_CREAT | O_TRUNC, 0666);
        if (fo >= 0) {
            dup2(fo, STDOUT_FILENO);
            close(fo);
        }
    }
    int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) {
        dup2(devnull, STDIN_FILENO);
        close(devnull);
    }
    execv(u->argv[0], u->argv);
    fprintf(stderr, "snowride-pipeline: cannot run %s: %s\n", u->argv[0], strerror(errno));
    _exit(127);
}

/* The last line of a unit's log, for the failure message. */
static void last_line(const char *path, char *buf, size_t size)
{
    buf[0] = '\0';
    FILE *f = fopen(path, "r");
    if (!f)
        return;
    char line[1024];
    while (fgets(line, sizeof line, f)) {
        size_t n = strlen(line);
        while (n && (line[n - 1] == '\n' || line[n - 1] == '\r'))
            line[--n] = '\0';
        if (n)
            snprintf(buf, size, "%s", line);
    }
    fclose(f);
}

static void touch(const char *path)
{
    int fd = open(path, O_WRONLY | O_CREAT, 0666);
    if (fd >= 0) {
        futimens(fd, NULL);
        close(fd);
    }
}

static const char *state_name(sr_unit_state s)
{
    switch (s) {
    case SR_UNIT_PENDING: return "pending";
    case SR_UNIT_RUNNING: return "running";
    case SR_UNIT_DONE: return "done";
    case SR_UNIT_UPTODATE: return "up to date";
    case SR_UNIT_FAILED: return "failed";
    case SR_UNIT_BLOCKED: return "not run";
    }
    return "?";
}

/* OUT/logs/units.json: every unit's state so far, written before a soft unit
 * (the report) starts, so the report can list what failed and why. */
static void write_status(const sr_pipeline *p)
{
    cJSON *root = cJSON_CreateObject();
    cJSON *arr = cJSON_AddArrayToObject(root, "units");
    for (size_t i = 0; i < p->nunits; i++) {
        const sr_unit *u = &p->units[i];
        cJSON *e = cJSON_CreateObject();
        cJSON_AddStringToObject(e, "name", u->name);
        cJSON_AddStringToObject(e, "stage", u->stage);
        cJSON_AddStringToObject(e, "state", state_name(u->state));
        cJSON_AddNumberToObject(e, "exit", u->status);
        cJSON_AddStringToObject(e, "log", u->log);
        if (u->state == SR_UNIT_FAILED) {
            char why[600];
            last_line(u->log, why, sizeof why);
            cJSON_AddStringToObject(e, "why", why);
        }
        cJSON_AddItemToArray(arr, e);
    }
    char path[SR_PIPE_PATH + 32];
    snprintf(path, sizeof path, "%s/logs/units.json", p->out);
    sr_json_write_file(path, root, true, NULL);
    cJSON_Delete(root);
}

int sr_pipeline_run(sr_pipeline *p, int jobs, bool progress)
{
    if (jobs < 1)
        jobs = 1;
    pid_t *pids = calloc(p->nunits ? p->nunits : 1, sizeof *pids);
    double *t0 = calloc(p->nunits ? p->nunits : 1, sizeof *t0);
    if (!pids || !t0) {
        free(pids);
        free(t0);
        return (int)p->nunits;
    }
    size_t finished = 0;
    int running = 0, failed = 0;
    while (finished < p->nunits) {
        /* start everything that is ready, up to the job limit */
        for (size_t i = 0; i < p->nunits && running < jobs; i++) {
            sr_unit *u = &p->units[i];
            if (u->state != SR_UNIT_PENDING)
                continue;
            bool ready = true, blocked = false, dep_ran = false;
            for (int d = 0; d < u->ndeps; d++) {
                sr_unit_state ds = p->units[u->deps[d]].state;
                if (ds == SR_UNIT_PENDING || ds == SR_UNIT_RUNNING)
                    ready = false;
                else if (ds == SR_UNIT_FAILED || ds == SR_UNIT_BLOCKED)
                    blocked = true;
                if (ds == SR_UNIT_DONE)
                    dep_ran = true;
            }
            if (!ready)
                continue;
            if (blocked && !u->soft) {
                u->state = SR_UNIT_BLOCKED;
                finished++;
                if (progress)
                    fprintf(stderr, "[%zu/%zu] %-24s not run: an input unit failed\n", finished,
                            p->nunits, u->name);
                continue;
            }
            if (!dep_ran && !p->force && up_to_date(u)) {
                u->state = SR_UNIT_UPTODATE;
                finished++;
                if (progress)
                    fprintf(stderr, "[%zu/%zu] %-24s up to date\n", finished, p->nunits, u->name);
                continue;
            }
            if (u->soft)
                write_status(p);
            t0[i] = sr_monotonic_s();
            pids[i] = start(u);
            if (pids[i] < 0) {
                u->state = SR_UNIT_FAILED;
                u->status = -1;
                finished++;
                failed++;
                fprintf(stderr, "snowride-pipeline: %s: fork failed: %s\n", u->name,
                        strerror(errno));
                continue;
            }
            u->state = SR_UNIT_RUNNING;
            running++;
        }
        if (running == 0)
            continue; /* everything left was decided without running */
        int status = 0;
        pid_t pid = waitpid(-1, &status, 0);
        if (pid < 0) {
            if (errno == EINTR)
                continue;
            break;
        }
        for (size_t i = 0; i < p->nunits; i++) {
            sr_unit *u = &p->units[i];
            if (u->state != SR_UNIT_RUNNING || pids[i] != pid)
                continue;
            running--;
            finished++;
            u->seconds = sr_monotonic_s() - t0[i];
            u->status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
            if (u->status == 0) {
                u->state = SR_UNIT_DONE;
                if (u->stamp[0])
                    touch(u->stamp);
                if (progress)
                    fprintf(stderr, "[%zu/%zu] %-24s ok (%.2f s)\n", finished, p->nunits, u->name,
                            u->seconds);
            } else {
                u->state = SR_UNIT_FAILED;
                failed++;
                char why[600];
                last_line(u->log, why, sizeof why);
                fprintf(stderr, "[%zu/%zu] %-24s FAILED (exit %d, %.2f s): %s [log %s]\n",
                        finished, p->nunits, u->name, u->status, u->seconds, why, u->log);
            }
        }
    }
    free(pids);
    free(t0);
    return failed;
}

void sr_pipeline_print_times(const sr_pipeline *p, FILE *f)
{
    static const char *const order[] = {"ingest", "profile", "psd", "envelope", "fit",
                                        "motion", "lowpass", "sim", "validate"};
    fprintf(f, "stage      units  ran  failed  wall s (sum over units)\n");
    for (size_t k = 0; k < sizeof order / sizeof *order; k++) {
        int n = 0, ran = 0, bad = 0;
        double t = 0;
        for (size_t i = 0; i < p->nunits; i++) {
            const sr_unit *u = &p->units[i];
            if (strcmp(u->stage, order[k]) != 0)
                continue;
            n++;
            ran += u->state == SR_UNIT_DONE || u->state == SR_UNIT_FAILED;
            bad += u->state == SR_UNIT_FAILED || u->state == SR_UNIT_BLOCKED;
            t += u->seconds;
        }
        if (n)
            fprintf(f, "%-10s %5d %4d %7d %8.2f\n", order[k], n, ran, bad, t);
    }
}
