/* jobarray.h — units of work emitted for a scheduler, and collected after.
 *
 * A plan is a list of levels; the units of one level are independent, and a
 * level needs every unit of the levels before it (the pipeline's stages,
 * a DOE's points then its analysis). Written to a folder DIR (issue 19):
 *
 *   slurm    DIR/level-K[-partJ].tasks  one unit's shell command per line
 *            DIR/level-K[-partJ].ids    the unit ids, line for line
 *            DIR/level-K[-partJ].sbatch a job-array script (#SBATCH --array,
 *                                       resources from the units' kinds)
 *            DIR/run-task.sh            runs task $SLURM_ARRAY_TASK_ID of a part:
 *                                       its slice of K lines (units per task),
 *                                       each unit with its log in DIR/logs/ID.log,
 *                                       DIR/state/ID.ok on success,
 *                                       DIR/state/ID.failed (exit code) on
 *                                       failure; skips a unit already ok; the
 *                                       task fails when one of its units did
 *            DIR/submit.sh              submits the levels in order, each with
 *                                       --dependency=afterok on the level before
 *                                       and --kill-on-invalid-dep=yes (units held
 *                                       back by a failure are cancelled, not left
 *                                       pending); only units not yet ok; prints
 *                                       the job ids. Re-running it re-submits
 *                                       what is missing or failed, nothing else.
 *   parallel DIR/level-K.txt            the commands of level K, for GNU parallel
 *                                       (docs/cluster.md gives the command)
 *
 * Commands name the programs bare (snowride-sim ...): run-task.sh puts
 * $SNOWRIDE_PREFIX/bin first on PATH when SNOWRIDE_PREFIX is set at submit
 * time, so no path of the emitting machine is baked in. Levels larger than
 * the site's MaxArraySize (Slurm's default 1001) tasks are split into parts.
 *
 * Units per task: an array task costs the scheduler about a second (on a
 * small VM 0.5-1 s of sbatch/slurmstepd per task was measured), so a level
 * of 20 ms units (DOE points) gives each task a slice of K consecutive lines.
 * K is the option's, or by default sized from the kinds' expected seconds:
 * a task of about SR_JOB_TASK_SECONDS of work, yet at least SR_JOB_MIN_TASKS
 * tasks per level so the nodes all get some. */
#ifndef SNOWRIDE_JOBARRAY_H
#define SNOWRIDE_JOBARRAY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include "snowride/status.h"

typedef struct sr_jobplan sr_jobplan;

/* Resources a unit of one kind asks for (the largest of a level's kinds is
 * the level's request). */
typedef struct sr_job_kind {
    const char *name;  /* "sim", "ingest", ... */
    int cpus;          /* --cpus-per-task */
    int mem_mb;        /* --mem */
    int minutes;       /* --time, per unit (a task of K units asks K times) */
    double seconds;    /* expected run time of one unit; 0: unknown (one unit per task) */
} sr_job_kind;

#define SR_JOB_TASK_SECONDS 60.0
#define SR_JOB_MIN_TASKS 32

typedef struct sr_jobplan_opts {
    const char *name;            /* job name prefix, e.g. "snowride-pipeline" */
    int max_array;               /* MaxArraySize the parts must fit (default 1001) */
    const char *partition;       /* --partition, NULL: the site's default */
    const sr_job_kind *kinds;    /* resources per kind; unknown kinds get 1 cpu, 1 GB, 60 min */
    size_t nkinds;
    int units_per_task;          /* K lines per array task; 0: sized from the kinds (above) */
} sr_jobplan_opts;

/* The units per task of a level of n units, unit_seconds the largest expected
 * run time of its kinds: o->units_per_task when > 0, else sized as above. */
size_t sr_jobplan_units_per_task(const sr_jobplan_opts *o, double unit_seconds, size_t n);

void sr_jobplan_opts_default(sr_jobplan_opts *o);

sr_jobplan *sr_jobplan_new(void);
void sr_jobplan_free(sr_jobplan *p);

/* Add a unit to level (0-based; levels may be added in any order). id must be
 * unique and made of [A-Za-z0-9._-]; command is one shell command line. */
sr_status sr_jobplan_add(sr_jobplan *p, int level, const char *id, const char *kind,
                         const char *command, sr_error *err);

size_t sr_jobplan_count(const sr_jobplan *p);

/* Write the Slurm folder (above) or the GNU parallel files into dir, which
 * must not exist (or force). Nothing is written outside dir; dir appears
 * whole or not at all. */
sr_status sr_jobplan_write_slurm(const sr_jobplan *p, const char *dir, const sr_jobplan_opts *o,
                                 bool force, sr_error *err);
sr_status sr_jobplan_write_parallel(const sr_jobplan *p, const char *dir, bool force, sr_error *err);
/* The same into an existing folder that the caller fills and commits itself
 * (a pipeline's job folder also holds its plan). */
sr_status sr_jobplan_write_slurm_into(const sr_jobplan *p, const char *dir, const sr_jobplan_opts *o,
                                      sr_error *err);
sr_status sr_jobplan_write_parallel_into(const sr_jobplan *p, const char *dir, sr_error *err);

/* What the tasks of a Slurm folder left: counts of units ok, failed and not
 * (yet) run; one line per unit not ok to report ("failed (exit 3): ID, log
 * DIR/logs/ID.log" / "missing: ID"), when report is non-NULL. */
typedef struct sr_jobplan_tally {
    size_t ok, failed, missing;
} sr_jobplan_tally;
sr_status sr_jobplan_collect(const char *dir, FILE *report, sr_jobplan_tally *t, sr_error *err);
/* The same, then "units: N done, F failed, M not run (job folder DIR)" on
 * report (NULL: nothing printed); SR_E_INVALID (naming DIR and saying to run submit.sh again) unless
 * every unit is done. */
sr_status sr_jobplan_collect_report(const char *dir, FILE *report, sr_error *err);

/* path as a job line must carry it (the unit runs from another folder):
 * resolved (realpath) when it exists, else its parent resolved and the last
 * name appended (an output not made yet), else joined to the working folder.
 * NULL when it does not fit in size. */
char *sr_job_abspath(const char *path, char *buf, size_t size);

#endif
