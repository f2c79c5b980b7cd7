/* calibrate.h — identify vehicle parameters from a test day's field runs
 * (issue 14; docs/calibrate.md).
 *
 * The seed compares its ADAMS model with the field runs (§4.3, Table 4.3)
 * and names the likely culprits of the mismatch (traction, ski and track
 * friction, the springs, §4.3.1-4.3.2) but never fits the model. This
 * library closes that loop: every field run of a pipeline output is
 * simulated again in-process, driven like its field run (the pipeline's
 * track driver, or the torque replay, on the rebuilt profile), and a set of vehicle parameters is
 * fitted by weighted nonlinear least squares (GSL multifit_nlinear, trust
 * region Levenberg-Marquardt, optionally with geodesic acceleration) to residuals chosen
 * for what each parameter moves (cal_resid.c):
 *
 *   static / steady / launch mean deflections          springs and preloads
 *   Dcs Dll Dlr Dp
 *   deflection spread (std) over the coasting window  spring rates vs preloads
 *   tau_b(t) to follow the field's X(t), phi_pb(t)    rail friction, traction
 *   (or Vxl(t), phi_pb(t) under the replayed torque), medians
 *   rms and band energies of Azl phi_pc Azs dDcs/dt    dampers
 *   (spreads, rms and bands relative to the run's other channels)
 *
 * each divided by its measurement noise (the channel's scatter on the rest,
 * the sensor resolution, and for spectral estimates their own sampling
 * variance). Bounds are kept by a logistic transformation; the Jacobian is
 * by forward differences, its columns simulated in parallel threads (each
 * its own sr_sim and vehicle copy, sim.h). Estimates come with 95 %
 * intervals from the covariance (scaled by the residual variance, and
 * clustered by segment when the runs cover 4 or more: the runs over one
 * segment share its rebuilt profile's error), the correlation matrix and
 * identifiability flags.
 *
 * Nothing here prints; errors come back as sr_status + sr_error. */
#ifndef SNOWRIDE_CALIBRATE_H
#define SNOWRIDE_CALIBRATE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "snowride/profile.h"
#include "snowride/runstore.h"
#include "snowride/sim.h"
#include "snowride/status.h"

#define SR_CAL_MAX_PARAMS 24
#define SR_CAL_MAX_RUNS 64
#define SR_CAL_MAX_ITER_HIST 200

/* ---- parameters --------------------------------------------------- */

typedef struct sr_cal_param {
    char path[128];        /* vehicle parameter (sim.h sr_vehicle_set) */
    double lo, hi;         /* bounds, lo < hi */
    double start;          /* value on the input vehicle, moved inside the bounds */
    double value;          /* estimate */
    double sd;             /* standard error (INFINITY when not identifiable) */
    double ci_lo, ci_hi;   /* 95 % interval */
    bool identifiable;
    char note[200];        /* why not identifiable, "" otherwise */
} sr_cal_param;

/* "PATH" or "PATH=LOW:HIGH". A bare PATH takes its default bounds (the
 * default set's, else 1/3..3 x its value, within the parameter's range).
 * Unknown path, a curve parameter, malformed or LOW >= HIGH, or bounds
 * outside the parameter's admissible range: SR_E_INVALID (SR_E_NOTFOUND for
 * an unknown path) naming the option text. */
sr_status sr_cal_param_parse(const char *text, const sr_vehicle *v, sr_cal_param *out,
                             sr_error *err);
/* The default set (issue 14 item 1): front and centre spring scales and
 * preloads, rear torsion spring scale, the front, centre, rear and seat
 * damper scales, rail Coulomb friction, traction scale. Returns how many
 * were written (at most max). */
size_t sr_cal_default_params(const sr_vehicle *v, sr_cal_param *out, size_t max);

/* Logistic transformation between the bounds: x = lo + (hi-lo)/(1+e^-u). */
double sr_cal_to_x(const sr_cal_param *p, double u);
double sr_cal_to_u(const sr_cal_param *p, double x);
double sr_cal_dxdu(const sr_cal_param *p, double u);

/* ---- residuals ---------------------------------------------------- */

typedef enum sr_cal_group {
    SR_CAL_G_STATIC = 0,   /* deflection means on the initial rest */
    SR_CAL_G_MEAN,         /* deflection means over the coasting window */
    SR_CAL_G_LAUNCH,       /* deflection means over the launch (known load change) */
    SR_CAL_G_SPREAD,       /* deflection standard deviations over it */
    SR_CAL_G_SPEED,        /* tau_b(t) (track) or Vxl(t) (torque replay): means over speed_dt */
    SR_CAL_G_AXLE,         /* phi_pb(t): likewise */
    SR_CAL_G_RMS,          /* rms over the coasting window */
    SR_CAL_G_BAND,         /* band energies over it */
    SR_CAL_G_COUNT
} sr_cal_group;
const char *sr_cal_group_name(sr_cal_group g);   /* "static", "mean", ... */

typedef enum sr_cal_kind {
    SR_CAL_K_MEAN = 0,     /* mean over [t_lo, t_hi] */
    SR_CAL_K_STD,          /* standard deviation over it (compared in ln) */
    SR_CAL_K_RMS,          /* rms of the 0.3-20 Hz band over the window (ln) */
    SR_CAL_K_BAND,         /* mean square in [f_lo, f_hi] over the window (ln) */
    SR_CAL_K_MEDIAN        /* median over [t_lo, t_hi] */
} sr_cal_kind;

typedef struct sr_cal_resid {
    size_t run;            /* index into the problem's runs */
    sr_cal_group group;
    sr_cal_kind kind;
    char channel[16];      /* canonical channel */
    bool deriv;            /* of its time derivative (dDcs/dt) */
    double t_lo, t_hi;     /* s from the run start */
    double f_lo, f_hi;     /* Hz, BAND */
    /* relative: the feature is ln(value) less the mean ln(value) of the same
     * statistic of the npeer channels peer[] (the channel among them): a
     * common factor of a run's levels (the rebuilt profile's roughness
     * error) cancels */
    unsigned npeer;
    char peer[4][16];
    double field;          /* the field run's value */
    double sigma;          /* its noise: residual = (sim - field)/sigma, or
                              ln(sim/field)/sigma for STD, RMS, BAND */
    char label[96];        /* "C2P1 Dcs mean rest" */
} sr_cal_resid;

/* The feature a residual compares, computed on any run store (field or
 * simulated) the same way. NaN when it cannot be formed (missing channel,
 * window outside the record, non-finite data). */
double sr_cal_feature(const sr_cal_resid *r, const sr_run *run);

/* ---- the problem -------------------------------------------------- */

typedef struct sr_cal_run {
    char id[64], segment[16];
    char path[2200];       /* the field run store */
    sr_run *field;         /* with data */
    sr_profile profile;    /* the segment's rebuilt profile, extended by level snow */
    double x_start;        /* m, the ski pivot's start: the first limit */
    char profile_path[2200];
    double *tt, *tq;       /* torque replay table */
    size_t tn;
    double *xt, *xx, *xv;  /* track reference: the field's Xg(t) and speed */
    size_t xn;
    double v0;             /* m/s, initial speed */
    double t_rest_lo, t_rest_hi;   /* initial rest, s (hi <= lo: none) */
    double t_lo, t_hi;     /* coasting window, s */
    double t_launch;       /* s, the field run leaves its rest */
    double duration;       /* s simulated */
    size_t r0, nr;         /* its residuals: res[r0 .. r0+nr) */
} sr_cal_run;

typedef enum sr_cal_drive {
    SR_CAL_DRIVE_TRACK = 0,    /* follow the field's distance-time history (sim.h track
                                  driver): like with like; the drive torque it needs is
                                  the friction / traction residual */
    SR_CAL_DRIVE_TORQUE        /* replay the field's tau_b; Vxl(t) is that residual */
} sr_cal_drive;

struct sr_cal_problem;
struct sr_cal_iter;
typedef struct sr_cal_opts {
    sr_cal_drive drive;        /* default track */
    const char *const *runs;   /* run ids to use; NULL/0: every vehicle run */
    size_t nruns;
    double max_window;         /* s: coasting window cut to at most this (0: whole) */
    double speed_dt;           /* s: length of the tau_b / Vxl / phi_pb means (default 1) */
    int jobs;                  /* threads (default 2) */
    int max_iter;              /* trust-region iterations per start (default 40) */
    int starts;                /* multi-start: 1 = from the vehicle's values */
    bool accel;                /* geodesic acceleration (lmaccel) instead of plain LM */
    double fd_step;            /* forward-difference step in the transformed variable (0.02) */
    int broyden_max;           /* Broyden updates between difference Jacobians (default 8;
                                  0: a difference Jacobian at every accepted step) */
    double rtol;               /* integrator rtol of the calibration runs (1e-4) */
    bool no_groups[SR_CAL_G_COUNT]; /* residual groups switched off */
    bool relative_levels;      /* spreads, rms and band energies relative to the run's
                                  other channels (a common level factor cancels) */
    unsigned seed;             /* multi-start points */
    int only_start;            /* 1-based: run that start alone (a cluster unit,
                                  cal_cluster.h); 0: every start */
    /* called after every iteration (progress lines; NULL: none) */
    void (*on_iter)(void *ctx, const struct sr_cal_problem *c, const struct sr_cal_iter *it);
    void *on_iter_ctx;
} sr_cal_opts;
void sr_cal_opts_default(sr_cal_opts *o);

typedef struct sr_cal_iter {
    int start, iter;
    double chi2;               /* sum of squared weighted residuals */
    double x[SR_CAL_MAX_PARAMS];
} sr_cal_iter;

typedef struct sr_cal_problem {
    char dir[1024];            /* the pipeline output */
    char day_name[256];
    char vehicle_file[1024];
    sr_vehicle *base;          /* the input vehicle */
    sr_cal_opts opts;
    size_t np;
    sr_cal_param p[SR_CAL_MAX_PARAMS];
    size_t nruns;
    sr_cal_run runs[SR_CAL_MAX_RUNS];
    size_t nres;
    sr_cal_resid *res;
    char skipped[1024];        /* runs left out (no coasting window), with why */
    /* results */
    double chi2_start, chi2_end;
    double *r_start, *r_end;   /* weighted residuals before / after (nres) */
    double *corr;              /* np x np correlation matrix (row-major) */
    double cond;               /* condition number of the column-scaled Jacobian */
    int start_best;
    size_t niter;
    sr_cal_iter hist[SR_CAL_MAX_ITER_HIST];
    char stop_reason[128];
    /* counters (guarded by the evaluator) */
    uint64_t nsims, nsim_failed;
    uint64_t jac_fd, jac_broyden; /* difference Jacobians taken, Broyden updates made */
    double sim_seconds;        /* summed over threads */
    struct cal_memo *memo;     /* simulations remembered (cal_cluster.h; the caller
                                  owns it), NULL: every simulation is made */
} sr_cal_problem;

/* Load a pipeline output (OUT/pipeline.json, runs/, profiles/) for the
 * vehicle `base` (copied) and the parameters p[0..np): every chosen run's
 * field store, profile, torque table and windows, and the residuals of
 * every group not switched off. A run without a channel a residual group
 * needs (tau_b for the replay, Vxl, the deflections, ...), a run named in
 * opts.runs that the day does not have, a run store whose id or source day
 * differs from pipeline.json's, or a pipeline.json from another day than
 * OUT/day's manifest: SR_E_INVALID naming the file. */
sr_status sr_cal_load(const char *dir, const sr_vehicle *base, const char *vehicle_file,
                      const sr_cal_param *p, size_t np, const sr_cal_opts *o,
                      sr_cal_problem **out, sr_error *err);
void sr_cal_free(sr_cal_problem *c);

/* Simulate run k of the problem with vehicle v (in-process; opts.drive).
 * out gets the simulated channels. */
sr_status sr_cal_simulate(const sr_cal_problem *c, size_t k, const sr_vehicle *v,
                          sr_run *out, sr_error *err);

/* Weighted residuals for K parameter vectors X[K][np] (values, not the
 * transformed variable) into R[K][nres], the K x nruns simulations spread
 * over opts.jobs threads. A simulation that fails (divergence) fills its
 * run's block with a large penalty (SR_CAL_PENALTY) and is counted. */
#define SR_CAL_PENALTY 1e4
sr_status sr_cal_eval(sr_cal_problem *c, size_t K, const double *X, double *R, sr_error *err);

/* The whole fit: the starts, the trust-region iterations, the covariance,
 * the intervals and the identifiability checks. */
sr_status sr_cal_solve(sr_cal_problem *c, sr_error *err);

/* After the fit, from the weighted Jacobian at the estimate (n x np,
 * row-major, d r / d x) and c->r_end: standard errors scaled by
 * max(1, chi2/(n-p)), or the segment-clustered sandwich's when wider (4 or
 * more segments), 95 % intervals (Student t), correlations,
 * identifiability (cal_stats.c). */
void sr_cal_statistics(sr_cal_problem *c, const double *J, double chi2);

/* ---- outputs ------------------------------------------------------ */

/* The calibrated vehicle file: the input vehicle's JSON with every
 * identified parameter's value replaced and its source reading the day, the
 * runs and the interval; unidentifiable parameters keep their value. */
sr_status sr_cal_write_vehicle(const sr_cal_problem *c, const char *path, bool force,
                               sr_error *err);
sr_status sr_cal_write_json(const sr_cal_problem *c, const char *path, bool force,
                            sr_error *err);
sr_status sr_cal_write_csv(const sr_cal_problem *c, const char *path, bool force,
                           sr_error *err);
/* The report page: residuals before/after, Table 4.3 ratios with the input
 * and the calibrated vehicle, convergence history, parameter intervals. */
sr_status sr_cal_write_report(sr_cal_problem *c, const char *path, bool force, sr_error *err);

/* Table 4.3 rms ratios (sim/field, §4.3.1) of Azl, Axl, phi_pc, Azs on run
 * k simulated with vehicle v, over the calibration's window (cal_ratio.c). */
#define SR_CAL_NRATIO 4
extern const char *const SR_CAL_RATIO_CHANNELS[SR_CAL_NRATIO];
sr_status sr_cal_ratios(const sr_cal_problem *c, size_t k, const sr_vehicle *v,
                        double ratio[SR_CAL_NRATIO], sr_error *err);

/* The calibrated vehicle (identified parameters set) as a new object. */
sr_status sr_cal_vehicle(const sr_cal_problem *c, sr_vehicle **out, sr_error *err);

#endif
