/* pipeline.h — a whole test day, stage by stage, each unit of work a
 * separate process (ARCHITECTURE.md "Data path", docs/pipeline.md):
 *
 *   ingest       DAY/raw/<file>          -> OUT/runs/<run>/
 *   profile      profiling run + survey  -> OUT/profiles/<segment>.csv
 *   psd          profile                 -> OUT/roughness/<segment>.csv
 *   envelope     every segment's PSD     -> OUT/roughness/envelope.csv
 *   motion       vehicle run             -> Vxl Vzl Xg Zg phi_c added to OUT/runs/<run>/
 *   sim          vehicle run's segment profile, driven as the field run:
 *                track (follows its Xg(t))  -> OUT/sim/<run>/         label Sim_track
 *                torque (replays its tau_b) -> OUT/sim_torque/<run>/  label Sim_torque
 *                (the manifest's "drive": "speed" runs: a speed-controlled Sim_speed)
 *   calibrate    (--calibrate) every run and profile -> OUT/calibrate/ (vehicle.json, report),
 *                then per run track-driven with it  -> OUT/sim_cal/<run>/ label Sim_cal
 *   validate     everything              -> OUT/report/index.html, metrics.json/.csv
 *
 * A unit runs when its output is missing or older than one of its inputs;
 * independent units run in parallel (jobs); a failing unit is reported and
 * only the units that need its output are held back. */
#ifndef SNOWRIDE_PIPELINE_H
#define SNOWRIDE_PIPELINE_H

#include <stdbool.h>
#include <stdio.h>
#include "snowride/status.h"

#define SR_PIPE_MAX_UNITS 512
#define SR_PIPE_MAX_ARGS 40
#define SR_PIPE_MAX_INPUTS 64
#define SR_PIPE_PATH 1024

typedef enum {
    SR_UNIT_PENDING = 0, SR_UNIT_RUNNING, SR_UNIT_DONE, SR_UNIT_UPTODATE, SR_UNIT_FAILED,
    SR_UNIT_BLOCKED
} sr_unit_state;

typedef struct sr_unit {
    char name[128];                 /* "sim C2P3" */
    char stage[16];                 /* "sim" */
    int argc;
    char *argv[SR_PIPE_MAX_ARGS];   /* argv[0] = the program's full path; owned */
    int ninputs;
    char *inputs[SR_PIPE_MAX_INPUTS];  /* files whose mtime the output must not predate */
    char output[SR_PIPE_PATH];      /* the file that marks the unit done */
    char stamp[SR_PIPE_PATH];       /* touched after success when the output is in place
                                       (a stage that edits its input), else "" */
    char log[SR_PIPE_PATH];         /* stderr of the unit */
    char out[SR_PIPE_PATH];         /* stdout of the unit ("" = the log) */
    int ndeps;
    int deps[SR_PIPE_MAX_INPUTS];
    bool soft;                      /* runs once its deps have finished, even when some
                                       failed (the report lists what is missing) */
    sr_unit_state state;
    double seconds;                 /* wall time of its run */
    int status;                     /* exit status */
} sr_unit;

typedef struct sr_pipeline {
    char day[SR_PIPE_PATH], out[SR_PIPE_PATH], bindir[SR_PIPE_PATH];
    bool force;                     /* run every unit, up to date or not (--force) */
    size_t nunits;
    sr_unit *units;
    char report[SR_PIPE_PATH];      /* OUT/report/index.html */
    char summary[SR_PIPE_PATH];     /* validate's stdout (Table 4.3) */
} sr_pipeline;

/* Which simulations a vehicle run gets (both: track first, its ride
 * ratios are the headline; torque second, its Vxl initial slope measures
 * the traction and drag models as the seed's §4.3 did). */
typedef enum { SR_PIPE_DRIVE_BOTH = 0, SR_PIPE_DRIVE_TRACK, SR_PIPE_DRIVE_TORQUE } sr_pipe_drive;
const char *sr_pipeline_drive_name(sr_pipe_drive d);   /* "both", "track", "torque" */

typedef struct sr_pipeline_opts {
    const char *day, *out, *bindir;  /* DAY (manifest.json), OUT, the programs' folder */
    const char *aux;                 /* NULL: the plan's own files (pipeline.json, geometry/)
                                        go into OUT, its folders are created; else they go
                                        into aux only and nothing else is written
                                        (--emit-jobs DIR) */
    sr_pipe_drive drive;
    const char *vehicle;             /* NULL: the built-in vehicle; else the vehicle file
                                        every simulation uses (--vehicle FILE) */
    bool calibrate;                  /* --calibrate: a calibrate unit after the motion and
                                        profile units (OUT/calibrate, snowride-calibrate)
                                        and a Sim_cal simulation of every vehicle run with
                                        its vehicle.json, which validate compares too */
    const char *const *calibrate_args; /* extra snowride-calibrate arguments (NULL-ended) */
    const char *manifest_from;       /* NULL: DAY/manifest.json; else where to read it now,
                                        the units still naming DAY/manifest.json (a job
                                        folder plans the embedded day from a copy generated
                                        in it, before its setup job generates DAY) */
} sr_pipeline_opts;
void sr_pipeline_opts_init(sr_pipeline_opts *o);

/* Plan the units of DAY into OUT. Writes pipeline.json (the index validate
 * reads) and the geometry files the reconstruct units take (into OUT, or
 * o->aux). */
sr_status sr_pipeline_plan(const sr_pipeline_opts *o, sr_pipeline **p, sr_error *err);
void sr_pipeline_free(sr_pipeline *p);

/* Print every unit's command line, shell-quoted, grouped by dependency level
 * ("# level k" lines): each group can go to GNU parallel or a job array once
 * the previous one has finished. */
void sr_pipeline_emit(const sr_pipeline *p, FILE *f);

/* Dependency level of every unit into lev[nunits] (0: needs nothing). */
void sr_pipeline_levels(const sr_pipeline *p, int *lev);
/* One unit's shell line (malloc'd; NULL when out of memory); bare: the
 * program by its name alone (found on PATH), not by the planning machine's path. */
char *sr_pipeline_unit_command(const sr_unit *u, bool bare);

/* --cluster slurm|parallel DIR (issue 19; pipeline/cluster.c): the plan as
 * job arrays (core/jobarray.h) in DIR, which holds the plan's own files too
 * (DIR/plan: pipeline.json, geometry/); level 0 is setup, the shell line that
 * creates OUT from DIR/plan (and then generates the embedded day when
 * embedded_day), then every unit by its dependency level; units_per_task
 * units to an array task (0: sized by core/jobarray.h from the stages' costs). */
sr_status sr_pipeline_cluster(const sr_pipeline *p, const char *kind, const char *dir,
                              const char *setup, const char *embedded_day, int units_per_task,
                              sr_error *err);

/* `collect`: what the tasks of DIR (or of OUT's job folder, recorded in
 * OUT/.snowride-jobs by setup) left: units missing or failed with their
 * logs on report; then, all done, validate's summary and the report's path.
 * SR_OK when every unit is done. */
sr_status sr_pipeline_collect(const char *dir_or_out, FILE *report, sr_error *err);

/* Run with at most jobs processes at once; progress on stderr when
 * progress. Returns the number of failed units (blocked ones not counted). */
int sr_pipeline_run(sr_pipeline *p, int jobs, bool progress);

/* Wall time spent per stage (sum over its units), for the summary. */
void sr_pipeline_print_times(const sr_pipeline *p, FILE *f);

#endif
