/* doe_study.h — a whole study on the vehicle model: the seed's protocol of
 * section 5.2 (33 m of a segment-2-like trail at 15 m/s, P controller on the
 * drive-axle torque, equilibrium first), the default factors of Table 5.1,
 * the design, the runs in parallel, the analysis and the files of doe_io.h;
 * the job list for an external engine and its collection; the steepest
 * descent of Phase 1 (section 5.3.2). */
#ifndef SNOWRIDE_DOE_STUDY_H
#define SNOWRIDE_DOE_STUDY_H

#include <stdbool.h>
#include <stddef.h>
#include "snowride/doe.h"
#include "snowride/profile.h"

typedef struct sr_vehicle sr_vehicle;

/* The protocol of one run (section 5.2). */
typedef struct sr_doe_protocol {
    double speed;           /* m/s, initial and target speed (15) */
    double distance;        /* m travelled (33: "the first quarter of the measured segment") */
    double rate;            /* Hz, output rate of the run */
    double kp;              /* N m/(m/s), proportional speed controller gain */
    double tau_min, tau_max;/* N m, controller limits */
    const char *profile_path; /* a profile CSV, or NULL: synthesise */
    double trail_length;    /* m of synthesised trail; 0: distance + 27 m */
    double trail_dx;        /* m, synthesised spacing */
    unsigned long trail_seed;
    int trail_bound;        /* sr_trail_bound of Table 2.5 (mean) */
} sr_doe_protocol;
void sr_doe_protocol_default(sr_doe_protocol *p);

typedef struct sr_doe_study_opts {
    const char *vehicle_path;          /* NULL: sr_vehicle_default_path() */
    const char *const *sets;           /* "path=value" overrides of the base vehicle */
    size_t nsets;
    sr_doe_factors fs;                 /* fs.k == 0: Table 5.1's nine */
    char design[16];                   /* full, frac, ccd, fcc, lhs, dopt */
    int fraction;                      /* p of 2^(k-p); -1: the default */
    const char *generators;            /* "G=ABCD,H=ACEF,J=CDEF" or NULL */
    double alpha;                      /* CCD axial distance; <= 0 rotatable */
    long centre;                       /* centre points; -1: the design's default */
    size_t runs;                       /* LHS / D-optimal runs (0: default) */
    size_t levels;                     /* D-optimal candidate levels per factor (4) */
    unsigned long seed;                /* LHS / D-optimal seed */
    sr_doe_model_kind model;           /* 0: the design's default */
    size_t max_runs;                   /* refuse bigger designs */
    sr_doe_response response;
    bool response_given;               /* collect: override the emitted study's response */
    bool quiet;                        /* -q: no human summary on stdout */
    sr_doe_protocol protocol;
    int threads;
    const char *emit_jobs;             /* write the job list instead of running */
    const char *outdir;
    bool force;
    const char *contour_spec;          /* "Kr,Dr": factors of the contour plot, NULL: default */
    int sequences;                     /* descent: number of steepest-descent sequences */
    int max_steps;                     /* descent: steps per sequence at most */
    const char *program;               /* "snowride-sim" for the job lines */
    const char *cluster;               /* with emit: "slurm" or "parallel" job arrays in
                                          the study folder (core/jobarray.h), programs bare */
    int units_per_task;                /* --cluster: points per array task; 0: sized from a
                                          point's expected cost (jobarray.h) */
} sr_doe_study_opts;
void sr_doe_study_opts_default(sr_doe_study_opts *o);

/* Table 5.1 in Table 5.3's letter order (A a, B K_s, C D_s, D K_f, E D_f,
 * F K_ct, G D_ct, H K_r, J D_r): a +-10 % about the vehicle's layout.a, the
 * eight curve scales +-20 % about 1. */
sr_status sr_doe_default_factors(const sr_vehicle *v, sr_doe_factors *fs, sr_error *err);
/* The seed's Phase 1 factors (section 5.3.2): D_s, D_r, K_r, K_f, K_s, +-20 %. */
void sr_doe_phase1_factors(sr_doe_factors *fs);

/* Build the design of the options (no model needed). The seed's generators
 * are the default for nine factors; otherwise minimum aberration. More runs
 * than max_runs is SR_E_INVALID. */
sr_status sr_doe_build_design(const sr_doe_study_opts *o, const sr_doe_factors *fs,
                              sr_doe_design *d, sr_error *err);
/* The model the design supports by default: linear for two-level designs,
 * quadratic for CCD, cubic for LHS and D-optimal (as the seed fitted them). */
sr_doe_model_kind sr_doe_default_model(const sr_doe_study_opts *o);

/* The synthesised trail of the protocol (Table 2.5 curve, seeded), or the
 * profile file. */
sr_status sr_doe_trail(const sr_doe_protocol *p, sr_profile *out, sr_error *err);

/* `doe run`: the whole study into o->outdir; prints the ranking on stdout. */
sr_status sr_doe_study_run(const sr_doe_study_opts *o, sr_error *err);
/* `doe run --emit-jobs`: the study folder with jobs.txt instead of runs. */
sr_status sr_doe_emit_jobs(const sr_doe_study_opts *o, sr_error *err);
/* `doe design -o FILE`: only design.csv. */
sr_status sr_doe_design_only(const sr_doe_study_opts *o, sr_error *err);
/* `doe collect DIR`: the runs of an emitted job list into the analysis. */
sr_status sr_doe_study_collect(const char *dir, const sr_doe_study_opts *o, sr_error *err);
/* `doe descent`: Phase 1 steepest descent with re-centring. */
sr_status sr_doe_study_descent(const sr_doe_study_opts *o, sr_error *err);

/* Shared tail of run and collect: results.csv, model.json and report.html
 * into dir (an existing folder); prints the ranking on stdout. */
sr_status sr_doe_write_study(const char *dir, const sr_doe_study_opts *o,
                             const sr_doe_factors *fs, const sr_doe_design *d,
                             const sr_doe_outcome *out, const char *notes, sr_error *err);

/* ---- lower level (doe_simrun.c) ---- */
/* A vehicle parameter's value by dotted path. */
sr_status sr_doe_vehicle_value(const sr_vehicle *v, const char *path, double *value,
                               sr_error *err);
/* The evaluator context: the base vehicle and the run configuration of the
 * protocol; every design point runs on its own copy of the vehicle. */
typedef struct sr_doe_simctx {
    const sr_vehicle *base;
    const sr_doe_factors *fs;
    sr_doe_response response;
    const sr_doe_protocol *protocol;
    const sr_profile *trail;
} sr_doe_simctx;
/* Feasibility of a design point for the descent (issue 17 item 3), an
 * sr_doe_feasible_fn on an sr_doe_simctx: every curve scale within
 * SR_DOE_SCALE_MIN..MAX of nominal (the declared physical limits: a spring
 * wound or a damper valved to at most 5 times, at least 1/5 of, its
 * nominal), and at rest on flat snow no stop engaged and the seat's static
 * compression short of its bottoming zone. */
#define SR_DOE_SCALE_MIN 0.2
#define SR_DOE_SCALE_MAX 5.0
bool sr_doe_sim_feasible(void *ctx, const double *natural, char *why, size_t len);
/* The stops engaged at rest on flat snow for a design point (names
 * comma-separated in names): their count, or (size_t)-1 when the point has
 * no equilibrium. */
size_t sr_doe_sim_stops(const sr_doe_simctx *c, const double *natural, char *names, size_t len);
/* Load the vehicle (NULL: default) and apply the --set overrides. */
sr_status sr_doe_load_vehicle(const char *path, const char *const *sets, size_t nsets,
                              sr_vehicle **out, sr_error *err);
void sr_doe_free_vehicle(sr_vehicle *v);
/* Every factor path must be a vehicle parameter accepting both bounds:
 * an unknown path or a bound out of the parameter's range is SR_E_INVALID
 * naming the factor. */
sr_status sr_doe_check_factors(const sr_vehicle *v, const sr_doe_factors *fs, sr_error *err);
/* What every study command starts from: o's vehicle (sr_doe_load_vehicle)
 * in *v and o's factors in *fs (Table 5.1's, sr_doe_default_factors, when o
 * gives none), checked against that vehicle (sr_doe_check_factors). *v is
 * NULL or the vehicle, to be freed with sr_doe_free_vehicle, also on error. */
sr_status sr_doe_load_study(const sr_doe_study_opts *o, sr_vehicle **v, sr_doe_factors *fs,
                            sr_error *err);
/* sr_doe_eval_fn over an sr_doe_simctx: one run of the protocol. */
sr_status sr_doe_sim_eval(void *ctx, size_t index, const double *natural, double *y,
                          sr_error *err);

#endif
