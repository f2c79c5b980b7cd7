/* jobarray.c — a plan of units written for Slurm or GNU parallel, and what
 * the tasks left (jobarray.h; issue 19). */
#include "snowride/jobarray.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "snowride/fsutil.h"

#define PART_PATH 4400

typedef struct unit {
    int level;
    char *id, *kind, *command;
} unit;

struct sr_jobplan {
    unit *u;
    size_t n, cap;
};

static const sr_job_kind fallback_kind = {"", 1, 1024, 60, 0};

void sr_jobplan_opts_default(sr_jobplan_opts *o)
{
    memset(o, 0, sizeof *o);
    o->name = "snowride";
    o->max_array = 1001; /* Slurm's default MaxArraySize */
}

sr_jobplan *sr_jobplan_new(void)
{
    return calloc(1, sizeof(sr_jobplan));
}

void sr_jobplan_free(sr_jobplan *p)
{
    if (!p)
        return;
    for (size_t i = 0; i < p->n; i++) {
        free(p->u[i].id);
        free(p->u[i].kind);
        free(p->u[i].command);
    }
    free(p->u);
    free(p);
}

size_t sr_jobplan_count(const sr_jobplan *p) { return p ? p->n : 0; }

static bool id_ok(const char *id)
{
    if (!id[0] || strlen(id) > 200)
        return false;
    for (const char *c = id; *c; c++)
        if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
              *c == '.' || *c == '_' || *c == '-'))
            return false;
    return id[0] != '.';
}

sr_status sr_jobplan_add(sr_jobplan *p, int level, const char *id, const char *kind,
                         const char *command, sr_error *err)
{
    if (level < 0 || !id_ok(id))
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "unit id '%s' (level %d): ids are [A-Za-z0-9._-], levels >= 0", id, level);
    if (strchr(command, '\n'))
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "unit '%s': the command spans lines", id);
    for (size_t i = 0; i < p->n; i++)
        if (!strcmp(p->u[i].id, id))
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "unit id '%s' given twice", id);
    if (p->n == p->cap) {
        size_t cap = p->cap ? 2 * p->cap : 64;
        unit *u = realloc(p->u, cap * sizeof *u);
        if (!u)
            return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "job plan");
        p->u = u, p->cap = cap;
    }
    unit *u = &p->u[p->n];
    u->level = level;
    u->id = strdup(id);
    u->kind = strdup(kind ? kind : "");
    u->command = strdup(command);
    if (!u->id || !u->kind || !u->command) {
        free(u->id), free(u->kind), free(u->command);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "job plan");
    }
    p->n++;
    return SR_OK;
}

static int max_level(const sr_jobplan *p)
{
    int m = -1;
    for (size_t i = 0; i < p->n; i++)
        if (p->u[i].level > m)
            m = p->u[i].level;
    return m;
}

static const sr_job_kind *kind_of(const sr_jobplan_opts *o, const char *name)
{
    for (size_t k = 0; k < o->nkinds; k++)
        if (!strcmp(o->kinds[k].name, name))
            return &o->kinds[k];
    return &fallback_kind;
}

/* dir/name opened (mode "r" or "w") into *f; path gets its name. */
static sr_status open_in(const char *dir, const char *name, const char *mode, FILE **f,
                         char *path, sr_error *err)
{
    snprintf(path, PART_PATH, "%s/%s", dir, name);
    if ((*f = fopen(path, mode)))
        return SR_OK;
    return sr_error_set(err, SR_E_IO, path, -1, -1, "cannot %s: %s", *mode == 'r' ? "read" : "write",
                        strerror(errno));
}

static sr_status write_text(const char *dir, const char *name, const char *text, mode_t mode,
                            sr_error *err)
{
    char path[PART_PATH];
    FILE *f;
    sr_status s = open_in(dir, name, "w", &f, path, err);
    if (s)
        return s;
    bool ok = fputs(text, f) >= 0;
    ok = fclose(f) == 0 && ok;
    if (!ok)
        return sr_error_set(err, SR_E_IO, path, -1, -1, "write failed");
    if (chmod(path, mode) != 0)
        return sr_error_set(err, SR_E_IO, path, -1, -1, "chmod: %s", strerror(errno));
    return SR_OK;
}

/* The task runner every array script calls: a slice of units, each with its
 * own log and state. The slice is cut once (sed) and read by the shell's
 * own read, and a unit runs in a subshell: no process per unit but the
 * unit's own program (under load each spawn costs milliseconds, and a DOE
 * point is ~30 ms). */
static const char RUN_TASK[] =
    "#!/bin/sh\n"
    "# run-task.sh PART [TASK [K]]: runs the units on lines (TASK-1)*K+1 .. TASK*K\n"
    "# of PART.tasks (TASK: $SLURM_ARRAY_TASK_ID; K: units per task, default 1;\n"
    "# written by snowride, docs/cluster.md). Each unit: log in logs/ID.log,\n"
    "# state/ID.ok on success, state/ID.failed (the exit code) on failure; an ok\n"
    "# unit is not rerun. Exits with the first failure's code, after running the\n"
    "# slice's other units (they do not depend on each other).\n"
    "set -u\n"
    "dir=$(cd \"$(dirname \"$0\")\" && pwd)\n"
    "part=\"$1\"; task=\"${2:-${SLURM_ARRAY_TASK_ID:?not in a job array}}\"; k=\"${3:-1}\"\n"
    "# SNOWRIDE_PREFIX says where the programs are; they find their data from\n"
    "# their own location, so it is not passed on to them.\n"
    "[ -n \"${SNOWRIDE_PREFIX:-}\" ] && PATH=\"$SNOWRIDE_PREFIX/bin:$PATH\" && export PATH\n"
    "unset SNOWRIDE_PREFIX\n"
    "first=$(( (task - 1) * k + 1 )); last=$(( task * k ))\n"
    "[ \"$first\" -ge 1 ] || { echo \"run-task: no task $task in $part\" >&2; exit 2; }\n"
    "ids=$(sed -n \"${first},${last}p;${last}q\" \"$dir/$part.ids\")\n"
    "cmds=$(sed -n \"${first},${last}p;${last}q\" \"$dir/$part.tasks\")\n"
    "[ -n \"$ids\" ] || { echo \"run-task: no task $task in $part\" >&2; exit 2; }\n"
    "status=0\n"
    "while IFS= read -r id <&3 && IFS= read -r cmd <&4; do\n"
    "  [ -f \"$dir/state/$id.ok\" ] && continue\n"
    "  [ -f \"$dir/state/$id.failed\" ] && rm -f \"$dir/state/$id.failed\"\n"
    "  ( set +u; eval \"$cmd\" ) >\"$dir/logs/$id.log\" 2>&1 </dev/null 3<&- 4<&-\n"
    "  rc=$?\n"
    "  if [ $rc -eq 0 ]; then : >\"$dir/state/$id.ok\"\n"
    "  else echo $rc >\"$dir/state/$id.failed\"; [ $status -ne 0 ] || status=$rc; fi\n"
    "done 3<<EOF_IDS 4<<EOF_CMDS\n"
    "$ids\n"
    "EOF_IDS\n"
    "$cmds\n"
    "EOF_CMDS\n"
    "exit $status\n";

/* submit.sh: the levels in order, each part an array of the tasks that still
 * have a unit not ok (the state folder is listed once, not tested per unit). */
static const char SUBMIT_HEAD[] =
    "#!/bin/sh\n"
    "# submit.sh: submits every level's job arrays in order (written by snowride,\n"
    "# docs/cluster.md). Each level waits for the one before (afterok); a unit\n"
    "# whose dependency failed is cancelled (--kill-on-invalid-dep=yes). Only\n"
    "# tasks with a unit without state/ID.ok are submitted, so running it again\n"
    "# re-submits what is missing or failed (a task skips its units already ok).\n"
    "# Prints one line per job: PART JOBID.\n"
    "# Set SNOWRIDE_PREFIX to the install prefix if the programs are not on PATH.\n"
    "set -eu\n"
    "cd \"$(dirname \"$0\")\"\n"
    "site=$(scontrol show config 2>/dev/null | awk '$1 == \"MaxArraySize\" {print $3}')\n"
    "site=${site:-1001}\n"
    "prev=\"\"\n"
    "submit_part() { # PART K: sbatch the tasks (K units each) of PART not yet ok; appends to ids\n"
    "  todo=$(awk -v k=\"$2\" 'BEGIN { while ((\"ls state\" | getline f) > 0) if (sub(/\\.ok$/, \"\", f)) ok[f] = 1 }\n"
    "    !($0 in ok) { t = int((NR - 1) / k) + 1; if (!(t in seen)) { seen[t] = 1; printf \"%s%d\", (n++ ? \",\" : \"\"), t } }' \"$1.ids\")\n"
    "  [ -n \"$todo\" ] || return 0\n"
    "  n=$(( ($(wc -l < \"$1.ids\") + $2 - 1) / $2 ))\n"
    "  if [ \"$n\" -ge \"$site\" ]; then\n"
    "    echo \"submit.sh: $1 has $n tasks, the site's MaxArraySize is $site: emit again with a smaller part size\" >&2\n"
    "    exit 1\n"
    "  fi\n"
    "  dep=\"\"; [ -n \"$prev\" ] && dep=\"--dependency=afterok:$prev\"\n"
    "  j=$(sbatch --parsable --array=\"$todo\" $dep --kill-on-invalid-dep=yes \"$1.sbatch\")\n"
    "  j=${j%%;*}\n"
    "  echo \"$1 $j\"\n"
    "  ids=\"${ids:+$ids:}$j\"\n"
    "}\n";

size_t sr_jobplan_units_per_task(const sr_jobplan_opts *o, double unit_seconds, size_t n)
{
    if (o->units_per_task > 0)
        return (size_t)o->units_per_task;
    if (!(unit_seconds > 0) || n <= SR_JOB_MIN_TASKS)
        return 1;
    double by_cost = ceil(SR_JOB_TASK_SECONDS / unit_seconds);
    size_t by_spread = (n + SR_JOB_MIN_TASKS - 1) / SR_JOB_MIN_TASKS;
    return by_cost < (double)by_spread ? (size_t)by_cost : by_spread;
}

/* One part: n units (idx) of a level, per_task to a task. */
static sr_status write_part(const sr_jobplan *p, const sr_jobplan_opts *o, const char *dir, int level,
                            size_t *idx, size_t n, size_t per_task, const char *part, FILE *submit,
                            sr_error *err)
{
    char path[PART_PATH];
    snprintf(path, sizeof path, "%s/%s.tasks", dir, part);
    FILE *tasks = fopen(path, "w");
    snprintf(path, sizeof path, "%s/%s.ids", dir, part);
    FILE *ids = fopen(path, "w");
    sr_job_kind need = {"", 1, 256, 1, 0};
    for (size_t i = 0; tasks && ids && i < n; i++) {
        const unit *u = &p->u[idx[i]];
        fprintf(tasks, "%s\n", u->command);
        fprintf(ids, "%s\n", u->id);
        const sr_job_kind *k = kind_of(o, u->kind);
        need.cpus = k->cpus > need.cpus ? k->cpus : need.cpus;
        need.mem_mb = k->mem_mb > need.mem_mb ? k->mem_mb : need.mem_mb;
        need.minutes = k->minutes > need.minutes ? k->minutes : need.minutes;
    }
    bool ok = tasks && ids;
    if (tasks)
        ok = fclose(tasks) == 0 && ok;
    if (ids)
        ok = fclose(ids) == 0 && ok;
    if (!ok)
        return sr_error_set(err, SR_E_IO, path, -1, -1, "cannot write the task list");
    char sb[2048];
    snprintf(sb, sizeof sb,
             "#!/bin/sh\n"
             "#SBATCH --job-name=%s-L%d\n"
             "#SBATCH --cpus-per-task=%d\n"
             "#SBATCH --mem=%dM\n"
             "#SBATCH --time=%d\n"
             "#SBATCH --output=logs/slurm-%%A_%%a.out\n"
             "%s%s%s"
             "# %zu units of level %d (%s.ids), %zu per task; submit with submit.sh, which sets --array\n"
             "exec sh \"$SLURM_SUBMIT_DIR/run-task.sh\" %s \"$SLURM_ARRAY_TASK_ID\" %zu\n",
             o->name, level, need.cpus, need.mem_mb, need.minutes * (int)per_task,
             o->partition ? "#SBATCH --partition=" : "", o->partition ? o->partition : "",
             o->partition ? "\n" : "", n, level, part, per_task, part, per_task);
    char name[256];
    snprintf(name, sizeof name, "%s.sbatch", part);
    sr_status s = write_text(dir, name, sb, 0755, err);
    if (!s)
        fprintf(submit, "submit_part %s %zu\n", part, per_task);
    return s;
}

sr_status sr_jobplan_write_slurm_into(const sr_jobplan *p, const char *dir, const sr_jobplan_opts *o,
                                      sr_error *err)
{
    char sub[PART_PATH];
    snprintf(sub, sizeof sub, "%s/logs", dir);
    sr_status s = sr_mkdirs(sub, err);
    snprintf(sub, sizeof sub, "%s/state", dir);
    if (!s)
        s = sr_mkdirs(sub, err);
    if (!s)
        s = write_text(dir, "run-task.sh", RUN_TASK, 0755, err);
    snprintf(sub, sizeof sub, "%s/submit.sh", dir);
    FILE *submit = s ? NULL : fopen(sub, "w");
    if (!s && !submit)
        s = sr_error_set(err, SR_E_IO, sub, -1, -1, "cannot write: %s", strerror(errno));
    size_t *idx = malloc((p->n ? p->n : 1) * sizeof *idx);
    if (!s && !idx)
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "job plan");
    if (!s)
        fputs(SUBMIT_HEAD, submit);
    size_t tasks_per_part = (size_t)(o->max_array > 1 ? o->max_array - 1 : 1);
    for (int l = 0; !s && l <= max_level(p); l++) {
        size_t n = 0;
        double unit_seconds = 0;
        for (size_t i = 0; i < p->n; i++)
            if (p->u[i].level == l) {
                idx[n++] = i;
                double t = kind_of(o, p->u[i].kind)->seconds;
                unit_seconds = t > unit_seconds ? t : unit_seconds;
            }
        if (!n)
            continue;
        size_t k = sr_jobplan_units_per_task(o, unit_seconds, n);
        k = k < n ? k : n; /* a level of fewer units: one task, asking for them only */
        size_t per_part = tasks_per_part * k;
        fprintf(submit, "ids=\"\"\n");
        size_t nparts = (n + per_part - 1) / per_part;
        for (size_t q = 0; !s && q < nparts; q++) {
            char part[64];
            if (nparts == 1)
                snprintf(part, sizeof part, "level-%d", l);
            else
                snprintf(part, sizeof part, "level-%d-part%zu", l, q + 1);
            size_t m = n - q * per_part < per_part ? n - q * per_part : per_part;
            s = write_part(p, o, dir, l, idx + q * per_part, m, k, part, submit, err);
        }
        fprintf(submit, "[ -n \"$ids\" ] && prev=\"$ids\"\n");
    }
    free(idx);
    if (submit) {
        fputs("exit 0\n", submit);
        if (fclose(submit) != 0 && !s)
            s = sr_error_set(err, SR_E_IO, sub, -1, -1, "write failed");
        if (!s && chmod(sub, 0755) != 0)
            s = sr_error_set(err, SR_E_IO, sub, -1, -1, "chmod: %s", strerror(errno));
    }
    return s;
}

sr_status sr_jobplan_write_slurm(const sr_jobplan *p, const char *dir, const sr_jobplan_opts *o,
                                 bool force, sr_error *err)
{
    sr_adir *d;
    sr_status s = sr_adir_begin(dir, force, &d, err);
    if (s)
        return s;
    s = sr_jobplan_write_slurm_into(p, sr_adir_path(d), o, err);
    if (s) {
        sr_adir_abort(d);
        return s;
    }
    return sr_adir_commit(d, err);
}

sr_status sr_jobplan_write_parallel_into(const sr_jobplan *p, const char *dir, sr_error *err)
{
    sr_status s = SR_OK;
    for (int l = 0; !s && l <= max_level(p); l++) {
        char path[PART_PATH], name[32];
        snprintf(name, sizeof name, "level-%d.txt", l);
        FILE *f;
        if ((s = open_in(dir, name, "w", &f, path, err)))
            return s;
        for (size_t i = 0; i < p->n; i++)
            if (p->u[i].level == l)
                fprintf(f, "%s\n", p->u[i].command);
        if (fclose(f) != 0)
            s = sr_error_set(err, SR_E_IO, path, -1, -1, "write failed");
    }
    return s;
}

sr_status sr_jobplan_write_parallel(const sr_jobplan *p, const char *dir, bool force, sr_error *err)
{
    sr_adir *d;
    sr_status s = sr_adir_begin(dir, force, &d, err);
    if (s)
        return s;
    s = sr_jobplan_write_parallel_into(p, sr_adir_path(d), err);
    if (s) {
        sr_adir_abort(d);
        return s;
    }
    return sr_adir_commit(d, err);
}

/* One part's units against the state folder. */
static sr_status collect_part(const char *dir, const char *ids_name, FILE *report, sr_jobplan_tally *t,
                              sr_error *err)
{
    char path[PART_PATH];
    FILE *f;
    sr_status s = open_in(dir, ids_name, "r", &f, path, err);
    if (s)
        return s;
    char id[256];
    while (fgets(id, sizeof id, f)) {
        id[strcspn(id, "\n")] = '\0';
        if (!id[0])
            continue;
        char st[PART_PATH];
        snprintf(st, sizeof st, "%s/state/%s.ok", dir, id);
        if (sr_path_exists(st)) {
            t->ok++;
            continue;
        }
        snprintf(st, sizeof st, "%s/state/%s.failed", dir, id);
        FILE *fl = fopen(st, "r");
        if (fl) {
            int rc = -1;
            if (fscanf(fl, "%d", &rc) != 1)
                rc = -1;
            fclose(fl);
            t->failed++;
            if (report)
                fprintf(report, "failed (exit %d): %s, log %s/logs/%s.log\n", rc, id, dir, id);
        } else {
            t->missing++;
            if (report)
                fprintf(report, "missing: %s (not run, or cancelled after a failure before it)\n", id);
        }
    }
    fclose(f);
    return SR_OK;
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

sr_status sr_jobplan_collect(const char *dir, FILE *report, sr_jobplan_tally *t, sr_error *err)
{
    memset(t, 0, sizeof *t);
    char sub[PART_PATH];
    snprintf(sub, sizeof sub, "%s/submit.sh", dir);
    if (!sr_path_exists(sub))
        return sr_error_set(err, SR_E_NOTFOUND, dir, -1, -1, "not a job folder written by snowride (no submit.sh)");
    DIR *d = opendir(dir);
    if (!d)
        return sr_error_set(err, SR_E_IO, dir, -1, -1, "cannot read: %s", strerror(errno));
    char **names = NULL;
    size_t n = 0, cap = 0;
    struct dirent *e;
    sr_status s = SR_OK;
    while (!s && (e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        if (strncmp(e->d_name, "level-", 6) != 0 || len < 4 || strcmp(e->d_name + len - 4, ".ids") != 0)
            continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 16;
            char **nn = realloc(names, cap * sizeof *nn);
            if (!nn) {
                s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "collect");
                break;
            }
            names = nn;
        }
        if (!(names[n] = strdup(e->d_name)))
            s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "collect");
        else
            n++;
    }
    closedir(d);
    if (names)
        qsort(names, n, sizeof *names, by_name);
    for (size_t i = 0; i < n; i++) {
        if (!s)
            s = collect_part(dir, names[i], report, t, err);
        free(names[i]);
    }
    free(names);
    return s;
}

sr_status sr_jobplan_collect_report(const char *dir, FILE *report, sr_error *err)
{
    sr_jobplan_tally t;
    sr_status s = sr_jobplan_collect(dir, report, &t, err);
    if (s)
        return s;
    if (report)
        fprintf(report, "units: %zu done, %zu failed, %zu not run (job folder %s)\n", t.ok,
                t.failed, t.missing, dir);
    if (t.failed || t.missing)
        return sr_error_set(err, SR_E_INVALID, dir, -1, -1,
                            "%zu unit(s) not done: fix what their logs say, then run %s/submit.sh again "
                            "(only those units and the ones after them are submitted)",
                            t.failed + t.missing, dir);
    return SR_OK;
}

char *sr_job_abspath(const char *path, char *buf, size_t size)
{
    /* resolved, so "../x" from a folder that is gone later still names x:
     * the path itself if it exists, else its parent folder and the name */
    char real[PATH_MAX], parent[PATH_MAX];
    int n = -1;
    const char *slash = strrchr(path, '/');
    if (realpath(path, real)) {
        n = snprintf(buf, size, "%s", real);
    } else if (slash && slash != path && (size_t)(slash - path) < sizeof parent) {
        snprintf(parent, sizeof parent, "%.*s", (int)(slash - path), path);
        if (realpath(parent, real))
            n = snprintf(buf, size, "%s/%s", real, slash + 1);
    } else if (!slash && getcwd(real, sizeof real)) {
        n = snprintf(buf, size, "%s/%s", real, path);
    }
    if (n < 0) /* the parent is not there either: as given, joined to the working folder */
        n = (path[0] == '/' || !getcwd(real, sizeof real)) ? snprintf(buf, size, "%s", path)
                                                           : snprintf(buf, size, "%s/%s", real, path);
    return n < 0 || (size_t)n >= size ? NULL : buf;
}
