/* cal_cluster.h — snowride-calibrate on a cluster (issue 19; docs/cluster.md).
 *
 * `snowride-calibrate OUT -o CAL [options] --cluster slurm|parallel DIR`
 * writes DIR only: level 0 one unit per multi-start (`--cluster-unit
 * start-N`), level 1 the unit `pick`. A start unit runs its start alone
 * (sr_cal_opts.only_start) and keeps every simulation it made, keyed by the
 * parameter vector and the run, in DIR/starts/N.memo (cal_cluster_memo.c).
 * The pick unit runs the whole in-process calibration again with those
 * simulations remembered: every simulation the in-process run would make is
 * found in a memo (none made again when the starts are independent, as
 * cal_solve.c makes them), so CAL is what the in-process run writes, byte
 * for byte, by construction rather than by a second copy of the solver's
 * bookkeeping (best start, history, counts, intervals). A simulation not
 * found is simply made, so a solver that shares state between starts still
 * gives the in-process result, only slower; the pick's log says how many
 * were found. */
#ifndef SNOWRIDE_CAL_CLUSTER_H
#define SNOWRIDE_CAL_CLUSTER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "snowride/calibrate.h"
#include "snowride/cli.h"

/* ---- the memo of simulations (cal_cluster_memo.c) ---------------------- */

typedef struct cal_memo cal_memo;

cal_memo *cal_memo_new(size_t np);
void cal_memo_free(cal_memo *m);
/* The residual block r[0..nr) and ok of run `run` simulated at x[0..np),
 * when remembered (bitwise equal x); counts a hit or a miss. Thread-safe. */
bool cal_memo_find(cal_memo *m, size_t run, const double *x, double *r, size_t nr, bool *ok);
/* Remember one simulation (a copy); out of memory: not remembered (the memo
 * only saves work). Thread-safe. */
void cal_memo_put(cal_memo *m, size_t run, const double *x, const double *r, size_t nr, bool ok);
void cal_memo_counts(const cal_memo *m, uint64_t *hits, uint64_t *misses, size_t *entries);

/* What a memo file is valid for: the problem's shape and a fingerprint of
 * everything a simulation's residuals depend on (the vehicle file's bytes,
 * the parameters and bounds, the runs, the residuals' definitions and field
 * values, drive and tolerance). */
typedef struct cal_memo_shape {
    size_t np, nruns;
    size_t nr[SR_CAL_MAX_RUNS];   /* residuals per run */
    uint64_t fingerprint;
} cal_memo_shape;
sr_status cal_memo_shape_of(const sr_cal_problem *c, cal_memo_shape *s, sr_error *err);

/* The file: "SRCMEMO1", uint32 0x01020304 (byte order), uint32 np, uint32
 * nruns, uint32 0, uint64 fingerprint, uint64 count, then count entries of
 * uint32 run, uint32 ok (0/1), double x[np], double r[nr[run]] (host byte
 * order: the nodes of one cluster share it; another order is refused).
 * Written atomically. */
sr_status cal_memo_write(const cal_memo *m, const cal_memo_shape *s, const char *path,
                         sr_error *err);
/* Parse a memo file's bytes into m (name: for messages). Another shape or
 * fingerprint, a bad header, a run out of range, ok not 0/1, a short or
 * over-long file: SR_E_INVALID naming the file and the byte offset. */
sr_status cal_memo_parse(cal_memo *m, const cal_memo_shape *s, const unsigned char *buf,
                         size_t len, const char *name, sr_error *err);
sr_status cal_memo_read(cal_memo *m, const cal_memo_shape *s, const char *path, sr_error *err);

/* ---- the command line (cal_cluster.c) ---------------------------------- */

typedef struct sr_cal_cluster {
    const char *kind;      /* --cluster KIND DIR: "slurm" or "parallel"; NULL: in-process */
    const char *dir;       /* DIR */
    const char *unit;      /* --cluster-unit start-N|pick: this process is a unit of DIR */
    int start;             /* N of start-N (1-based); 0 for pick */
    long units_per_task;   /* --units-per-task K (0: sized by core/jobarray.h) */
    int argc;              /* the command line, for the units' commands */
    char **argv;
    cal_memo *memo;        /* a unit's memo */
} sr_cal_cluster;

#define SR_CAL_CLUSTER_HELP                                                                  \
    "  --cluster K DIR      write job arrays into DIR instead of running (docs/cluster.md):\n" \
    "                       K = slurm (DIR/submit.sh) or parallel (DIR/level-K.txt); one\n"  \
    "                       unit per start (--starts), then one that picks the best and\n"  \
    "                       writes CAL as this command would; nothing written outside DIR\n" \
    "  --units-per-task K   --cluster slurm: K starts per array task (default 1)\n"          \
    "  --cluster-unit U     run as unit U (start-N or pick) of --cluster's DIR: what the\n"  \
    "                       job lines of DIR add; not for use by hand\n"                    \
    "  collect DIR          (as the first argument) what the units left, then CAL's files\n"

/* The options' ids and getopt_long rows (after the program's own). */
enum { SR_CAL_O_CLUSTER = SR_OPT_FIRST_FREE + 0x80, SR_CAL_O_UNIT, SR_CAL_O_UPT };
#define SR_CAL_CLUSTER_LONGOPTS                                      \
    {"cluster", required_argument, 0, SR_CAL_O_CLUSTER},             \
    {"cluster-unit", required_argument, 0, SR_CAL_O_UNIT},           \
    {"units-per-task", required_argument, 0, SR_CAL_O_UPT}
/* One of the options above (optarg as getopt left it; --cluster takes DIR
 * from argv[optind]): 0 handled, SR_EXIT_USAGE after a usage message, -1
 * not one of them. */
int sr_cal_cluster_option(const sr_cli *cli, int c, int argc, char **argv, sr_cal_cluster *k);
/* Whether this process writes CAL (in-process, or the pick unit). */
bool sr_cal_cluster_writes_cal(const sr_cal_cluster *k);
/* --cluster without --cluster-unit: check the problem (loaded), write DIR.
 * The units' commands are this command line with OUT, CAL, --vehicle and DIR
 * made absolute, programs named bare. */
sr_status sr_cal_cluster_emit(const sr_cal_cluster *k, const sr_cal_problem *c,
                              const char *out_dir, const char *cal_dir, const char *vehicle,
                              bool force, bool quiet, sr_error *err);
/* A unit, after sr_cal_load and before sr_cal_solve: start-N runs start N
 * only and records; pick reads every start's memo. */
sr_status sr_cal_cluster_unit_begin(sr_cal_cluster *k, sr_cal_problem *c, sr_error *err);
/* After sr_cal_solve (st its status): start-N writes DIR/starts/N.memo and
 * N.json; pick says how many simulations the memos held. Frees the memo
 * either way; returns st when it is not SR_OK. */
sr_status sr_cal_cluster_unit_end(sr_cal_cluster *k, sr_cal_problem *c, sr_status st, bool quiet,
                                  sr_error *err);
/* `snowride-calibrate collect DIR [-q]` (argv[0] = "collect"). */
int sr_cal_cluster_collect_main(int argc, char **argv);

#endif
