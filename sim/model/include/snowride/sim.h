/* sim.h — the 9-DOF in-plane snowmobile ride model (seed chapter 3) as a
 * library: vehicle parameters, static equilibrium, the right-hand side of the
 * equations of motion and time-domain runs into a run store.
 *
 * The model (docs/sim/model.md has the derivation):
 *   bodies       frame (+ upper half of the track), ski group (both skis,
 *                roll locked), ski legs, rail group (+ lower half of the
 *                track), driver (on the seat and on a limb spring, §3.2.1);
 *                the drive axle, belt and wheels as one rotating inertia
 *                (eq. 3.4)
 *   coordinates  q = (X, Z, phi_c, D_l, phi_s, D_r, phi_r, phi_b, D_s)
 *                (Table 2.1); positions and angles of every body are
 *                functions of q, M(q) = sum J_i^T M_i J_i, and the forces of
 *                every element enter as Q = sum J_P^T F at their point.
 *   signs        inertial X forward, Z up; pitch about +Y, positive nose-down;
 *                D_l, D_r, D_s positive in compression (body moves towards
 *                the frame); phi_b positive when the belt moves backwards
 *                under the rail (forward drive).
 *   state        y = (q[0..8], dq/dt[0..8]), SR_SIM_NY = 18 doubles.
 *
 * Thread safety: there are no globals. An sr_vehicle is a plain value that
 * can be copied; an sr_sim owns its own copy of the vehicle, its workspace
 * and its counters. Distinct sr_sim objects may be used from distinct
 * threads at the same time (the design of experiments does). Nothing here
 * prints; errors come back as sr_status + sr_error (core status.h). */
#ifndef SNOWRIDE_SIM_H
#define SNOWRIDE_SIM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "snowride/profile.h"
#include "snowride/runstore.h"
#include "snowride/status.h"

/* ------------------------------------------------------------------ */
/* State layout                                                        */

#define SR_SIM_NQ 9            /* generalised coordinates */
#define SR_SIM_NY 18           /* first-order state: q then dq/dt */

typedef enum sr_sim_dof {
    SR_Q_X = 0,      /* m    frame CM, inertial X (forward) */
    SR_Q_Z = 1,      /* m    frame CM, inertial Z (up) */
    SR_Q_PHI_C = 2,  /* rad  frame pitch, positive nose-down */
    SR_Q_DL = 3,     /* m    ski leg travel along the leg axis, + compression */
    SR_Q_PHI_S = 4,  /* rad  ski pitch relative to the frame, + nose-down */
    SR_Q_DR = 5,     /* m    rail bounce relative to the frame, + compression */
    SR_Q_PHI_R = 6,  /* rad  rail pitch relative to the frame, + nose-down */
    SR_Q_PHI_B = 7,  /* rad  drive axle rotation relative to the frame */
    SR_Q_DS = 8      /* m    driver travel along frame -Z, + seat compression */
} sr_sim_dof;

/* Index of the velocity of coordinate i in y. */
#define SR_SIM_V(i) (SR_SIM_NQ + (i))

/* "X", "Z", "phi_c", "D_l", "phi_s", "D_r", "phi_r", "phi_b", "D_s";
 * NULL outside 0..8. */
const char *sr_sim_dof_name(int i);
/* "m" or "rad". */
const char *sr_sim_dof_unit(int i);
/* Index of a coordinate by name, -1 when unknown. */
int sr_sim_dof_index(const char *name);

/* ------------------------------------------------------------------ */
/* The vehicle: every parameter, with its unit and provenance          */

typedef struct sr_vehicle sr_vehicle;  /* opaque value type; see sr_vehicle_copy */

/* The default vehicle file: <prefix>/share/snowride/vehicles/mxz800-2004.json
 * beside the running program (core/datapath.h; source: sim/model/vehicles). */
const char *sr_vehicle_default_path(void);

/* Read a vehicle JSON file (format in docs/sim/model.md): nested objects whose
 * leaves are {"value": number, "unit": "...", "source": "..."} or, for
 * curves, {"x": [...], "y": [...], "unit_x", "unit_y", "source"}. Every
 * parameter of the model must be present, every leaf must be a known
 * parameter (an unknown or mistyped path is SR_E_NOTFOUND naming the file
 * and the path), units must be the SI unit of the parameter, and values are
 * range-checked (negative mass or stiffness: SR_E_RANGE). */
sr_status sr_vehicle_load(const char *path, sr_vehicle **out, sr_error *err);
/* Same as sr_vehicle_load(sr_vehicle_default_path(), ...). */
sr_status sr_vehicle_load_default(sr_vehicle **out, sr_error *err);
sr_vehicle *sr_vehicle_copy(const sr_vehicle *v);   /* NULL on no memory */
void sr_vehicle_free(sr_vehicle *v);                /* NULL-safe */
/* Name and file it came from. */
const char *sr_vehicle_name(const sr_vehicle *v);
const char *sr_vehicle_file(const sr_vehicle *v);

/* Get/set one number by dotted path. Scalars: "front.spring.scale",
 * "driver.mass", ... (sr_vehicle_param_at lists them all). Curve points:
 * "<curve>.x.<i>" / "<curve>.y.<i>" (0-based), e.g.
 * "front.damper.curve.y.3". Unknown path: SR_E_NOTFOUND; value out of the
 * parameter's range: SR_E_RANGE (the vehicle is then unchanged). Setting a
 * parameter recomputes everything derived from it.
 *
 * The curve scale factors of Table 5.1 (the DOE factors):
 *   front.spring.scale  K_f    front.damper.scale  D_f
 *   centre.spring.scale K_ct   centre.damper.scale D_ct
 *   rear.spring.scale   K_r    rear.damper.scale   D_r
 *   seat.spring.scale   K_s    seat.damper.scale   D_s
 * and the layout factor a (Table 5.1, "a"): "layout.a" = horizontal distance
 * from the ski pivot to the whole driver-vehicle CM in the design pose, m;
 * setting it moves the frame's CM (ballast) fore-aft, the rest of the
 * vehicle staying in place. Spring preloads stay fixed when the scales
 * change (§5.2). */
sr_status sr_vehicle_get(const sr_vehicle *v, const char *path, double *value, sr_error *err);
sr_status sr_vehicle_set(sr_vehicle *v, const char *path, double value, sr_error *err);
/* "path=value" (the --set option). Malformed text: SR_E_INVALID. */
sr_status sr_vehicle_apply_override(sr_vehicle *v, const char *assignment, sr_error *err);
/* Provenance string of a parameter ("Table 4.5", "assumed: ..."), NULL when
 * the path is unknown. Overridden values read "override (--set)". */
const char *sr_vehicle_source(const sr_vehicle *v, const char *path);

typedef struct sr_param_info {
    const char *path;         /* dotted path */
    const char *unit;         /* SI unit, "" dimensionless */
    const char *what;         /* description */
    double min, max;          /* admissible closed range */
    bool curve;               /* a point table (x/y arrays) rather than a scalar */
} sr_param_info;
size_t sr_vehicle_param_count(void);
const sr_param_info *sr_vehicle_param_at(size_t i);   /* NULL past the end */

/* A few derived figures (design pose, all in SI): total mass, whole-system
 * CM distance behind the ski pivot, sprung mass and its pitch inertia
 * (frame + driver, Table 4.5's m and I), track belt length. */
typedef struct sr_vehicle_summary {
    double mass_total;        /* kg */
    double weight_total;      /* N */
    double a_system;          /* m, ski pivot to whole-system CM (Table 5.1 a) */
    double mass_sprung;       /* kg, frame + driver */
    double inertia_sprung;    /* kg m^2 about the sprung CM */
    double a_sprung;          /* m, ski pivot to sprung CM (Table 4.5 a) */
    double belt_length;       /* m, of the track polygon in the design pose */
    double inertia_drive;     /* kg m^2, equivalent axle inertia (eq. 3.4 denominator) */
    size_t contact_points_ski, contact_points_rail;
} sr_vehicle_summary;
void sr_vehicle_summarise(const sr_vehicle *v, sr_vehicle_summary *s);

/* ------------------------------------------------------------------ */
/* Static equilibrium on the load-cell rig of §4.2                      */

/* The vehicle stands on level ground on four virtual load cells (§4.2): one
 * under each ski, one under the rail between the first and second wheel
 * sets, one under the rear pivot arm joint to the rail; Newton solve (GSL
 * multiroot) of the static equations with the cells as rigid supports. */
typedef struct sr_static_result {
    double q[SR_SIM_NQ];          /* equilibrium coordinates */
    double load_front_right;      /* N */
    double load_front_left;       /* N */
    double load_centre;           /* N, centre front wheels cell */
    double load_rear;             /* N, rear pivot arm cell */
    double load_total;            /* N */
    double d_front_right;         /* m, Dlr: front right spring compression */
    double d_front_left;          /* m, Dll */
    double d_centre;              /* m, Dcs: centre spring compression */
    double d_rear_pivot;          /* m, Dp: rear pivot arm head displacement */
    double a_system;              /* m, ski pivot to system CM, horizontal */
    int iterations;               /* Newton iterations */
    double residual;              /* max |static force residual|, N */
} sr_static_result;

sr_status sr_vehicle_static(const sr_vehicle *v, sr_static_result *out, sr_error *err);

/* Clearance to every stop of the vehicle in pose q (issue 17 item 2): the
 * front, centre and rear units' bump stops (where their rubber starts) and
 * top-outs, the rear pivot arm's rear and front stops, the ski pitch
 * limiters, and the start of the seat's bottoming zone. clearance > 0: clear
 * by that much (m or rad); < 0: engaged. Writes up to cap entries and
 * returns how many there are (SR_CLEARANCE_MAX at most). */
#define SR_CLEARANCE_MAX 16
typedef struct sr_clearance {
    const char *stop;         /* "pivot arm rear stop", ... (static text) */
    const char *unit;         /* "m" or "rad" */
    double value;             /* the coordinate the stop acts on (stroke, Dp, ski pitch, D_s) */
    double clearance;         /* distance to the stop, same unit; < 0 engaged */
} sr_clearance;
size_t sr_vehicle_clearances(const sr_vehicle *v, const double q[SR_SIM_NQ], sr_clearance *out, size_t cap);
/* Number of stops engaged in pose q; their names, comma-separated, in names
 * (truncated to len; names may be NULL). */
size_t sr_vehicle_stops_engaged(const sr_vehicle *v, const double q[SR_SIM_NQ], char *names, size_t len);
/* Seat compression where the seat curve's last (bottoming) segment starts,
 * m (Fig. 3.2: beyond the 1250-1875 N zone). */
double sr_vehicle_seat_bottoming(const sr_vehicle *v);

/* The seed's Tables 4.1 and 4.2 (model and measured columns), SI units. */
typedef struct sr_seed_static {
    double load_model[4], load_measured[4];  /* N: FR, FL, centre, rear pivot */
    double load_total_model, load_total_measured;
    double defl_model[4], defl_measured[4];  /* m: Dlr, Dll, Dcs, Dp */
    double full_travel[4];                   /* m */
} sr_seed_static;
const sr_seed_static *sr_seed_static_tables(void);

/* ------------------------------------------------------------------ */
/* Run configuration: ground, driver input, integration                 */

/* Which contact set a ground query is for: the modal tests move the ground
 * under the skis and under the rail independently (the seed's motion
 * generators, §4.3.3-4.3.4). */
typedef enum sr_ground_part { SR_GROUND_SKI = 0, SR_GROUND_RAIL = 1 } sr_ground_part;

/* Ground motion added to the profile: height (m) at abscissa x (m, inertial)
 * and time t (s), with its partial derivatives. Must be pure (no side
 * effects on shared state) and finite. */
typedef double (*sr_ground_fn)(void *ctx, sr_ground_part part, double x, double t,
                               double *dz_dx, double *dz_dt);

typedef struct sr_ground {
    const sr_profile *profile;  /* borrowed; NULL = flat ground at z = 0 */
    sr_ground_fn motion;        /* NULL = none; else added to the profile */
    void *ctx;
} sr_ground;

typedef enum sr_drive_mode {
    SR_DRIVE_NONE = 0,       /* zero torque (coasting; modal tests) */
    SR_DRIVE_SPEED_P,        /* tau = ff + kp (v_target - Vxl), clamped to [tau_min, tau_max] */
    SR_DRIVE_SPEED_PD,       /* tau = kp (X0 + v_target t - X) + kd (v_target - dX/dt), clamped
                                (§4.3.4: speed held at 4 m/s on a motion-generated ground) */
    SR_DRIVE_TORQUE_TABLE,   /* tau(t) piecewise linear through (t[i], tau[i]), held at the
                                ends: a torque table, or the replay of a measured tau_b */
    SR_DRIVE_TRACK           /* follow a measured distance-time history (driver_track.c):
                                tau = ff + kp (X0 + x_ref(t) - X) + kd (v_ref(t) - dX/dt),
                                clamped to [tau_min, tau_max] (§4.3.4's PD controller on
                                position and speed, with a moving reference) */
} sr_drive_mode;

typedef struct sr_drive {
    sr_drive_mode mode;
    double v_target;          /* m/s, SPEED_P / SPEED_PD */
    double kp;                /* N m/(m/s) for SPEED_P, N m/m for SPEED_PD */
    double kd;                /* N m/(m/s), SPEED_PD */
    double tau_ff;            /* N m, feed-forward added by SPEED_P / SPEED_PD */
    double tau_min, tau_max;  /* N m, limits of the controllers */
    const double *table_t;    /* s, increasing; borrowed, must outlive the run */
    const double *table_tau;  /* N m */
    size_t table_n;
    /* Braking: between brake_on and brake_off (s) the throttle is released
     * (the drive input is ignored) and a friction torque of up to
     * brake_torque acts on the drive axle against its rotation relative to
     * the frame: -brake_torque tanh(phibdot / 1 rad/s). It holds the axle
     * but never turns it backwards. A negative torque of a controller or a
     * table (a replayed tau_b under braking) acts the same way, as friction
     * of its magnitude. tau_b records the resulting axle torque.
     * brake_torque = 0 disables. */
    double brake_torque;      /* N m, >= 0 */
    double brake_on, brake_off;
    /* SR_DRIVE_TRACK: the reference, piecewise linear through (track_t[i],
     * track_x[i] - track_x[0]) (m travelled by the frame CM since the first
     * sample) and (track_t[i], track_v[i]) (m/s, dX/dt); held at the ends
     * (position at its last value, speed 0 after the last sample). track_v
     * NULL: the slope of the position table. Borrowed, must outlive the run.
     * Gains: kp in N m/m, kd in N m/(m/s) (sr_drive_track_init's defaults). */
    const double *track_t;    /* s, increasing */
    const double *track_x;    /* m */
    const double *track_v;    /* m/s, or NULL */
    size_t track_n;
} sr_drive;

typedef enum sr_stepper {
    SR_STEP_RKCK = 0,   /* Cash-Karp 4(5), the default (chosen by measurement, docs/sim/model.md) */
    SR_STEP_RKF45,
    SR_STEP_RK8PD,
    SR_STEP_MSBDF,      /* implicit, finite-difference Jacobian */
    SR_STEP_RK4IMP,     /* implicit Gauss 2-stage, finite-difference Jacobian */
    SR_STEP_COUNT
} sr_stepper;
const char *sr_stepper_name(sr_stepper s);               /* "rkck", ... */
sr_status sr_stepper_parse(const char *name, sr_stepper *out, sr_error *err);

/* Force element groups that can be switched off (bit mask). */
enum {
    SR_OFF_DAMPING = 1u << 0,    /* every damper, seat and contact damping */
    SR_OFF_FRICTION = 1u << 1,   /* rail drag (eq. 3.3), ski friction */
    SR_OFF_TRACTION = 1u << 2,   /* traction (eq. 3.16) */
    SR_OFF_TRACK = 1u << 3,      /* pretension and transient tensions (eqs. 3.5-3.13) */
    SR_OFF_AERO = 1u << 4,       /* aerodynamic drag */
    /* The conservative configuration of the energy test: */
    SR_OFF_CONSERVATIVE = 0x1f
};

typedef struct sr_sim_config {
    sr_ground ground;
    sr_drive drive;
    double v0;                 /* m/s, initial forward speed (belt at zero slip) */
    double x_start;            /* m, initial abscissa of the ski pivot; NaN = the
                                  first position with the whole rail on the profile */
    double distance;           /* m travelled by the frame CM; 0 = use duration */
    double duration;           /* s, used when distance == 0 */
    double rate;               /* Hz, output sample rate (> 0) */
    sr_stepper stepper;
    double rtol, atol;         /* integrator error control (GSL y-control on q and dq) */
    double h0;                 /* s, first trial step */
    double hmax;               /* s, largest step (0: 10 ms in sr_sim_run, whose samples are
                                  Hermite-interpolated; 1/rate in sr_sim_advance) */
    unsigned off;              /* SR_OFF_* mask */
    unsigned lock;             /* bit i: coordinate i held at its initial value */
    bool equilibrium;          /* start from the ground equilibrium (IC analysis, §5.2);
                                  false = start from y0 given to sr_sim_run */
    double max_penetration;    /* m, divergence threshold (the 0.3 m strip, §3.3) */
    uint64_t max_steps;        /* 0 = no limit */
} sr_sim_config;

/* Defaults: flat ground, no drive, v0 = 0, x_start NaN, duration 1 s,
 * rate 500 Hz, rkck, rtol 1e-3, atol 1e-6 (chosen by measurement: fewest RHS
 * evaluations, rms Azb of the §5.2 protocol within 1e-6 of a 1e-10 rk8pd
 * reference; bench/sim_steppers, docs/sim/model.md §6),
 * h0 1e-4 s, equilibrium on,
 * max_penetration 0.3 m. */
void sr_sim_config_init(sr_sim_config *c);

/* ------------------------------------------------------------------ */
/* A simulation object: RHS, equilibrium, energy, outputs               */

typedef struct sr_sim sr_sim;

/* Copies the vehicle and the configuration (the profile and tables stay
 * borrowed). Checks the configuration (rate, tolerances, drive input:
 * speed <= 0 under speed control, an empty torque table are SR_E_INVALID). */
sr_status sr_sim_new(const sr_vehicle *v, const sr_sim_config *cfg, sr_sim **out, sr_error *err);
void sr_sim_free(sr_sim *s);
const sr_vehicle *sr_sim_vehicle(const sr_sim *s);
const sr_sim_config *sr_sim_get_config(const sr_sim *s);

/* dy/dt = f(t, y) of the first-order system: dq/dt and M(q)^-1 (Q - h).
 * Allocation-free; counts one RHS evaluation. Locked coordinates get zero
 * acceleration. Returns SR_E_NUMERIC when M is not positive definite or the
 * result is not finite. Use it for numerical Jacobians (modal
 * linearisation): the drive torque is that of cfg->drive at (t, y). */
sr_status sr_sim_rhs(sr_sim *s, double t, const double y[SR_SIM_NY], double dydt[SR_SIM_NY]);

/* Static equilibrium on the configured ground with the ski pivot at
 * abscissa x_pivot (X held), all velocity-dependent forces off; then sets
 * the velocities for forward speed v0 (dX/dt = v0, belt at zero slip, the
 * rest at rest). Newton (GSL multiroot) on the 7 remaining coordinates
 * (fewer when locked; locked ones keep their rig-static values), by
 * homotopy from level snow to the profile. No equilibrium within the snow
 * strip (cfg.max_penetration): SR_E_RANGE "no static equilibrium ...";
 * no convergence: SR_E_NUMERIC. */
sr_status sr_sim_equilibrium(sr_sim *s, double x_pivot, double v0, double y[SR_SIM_NY],
                             sr_error *err);

/* Total mechanical energy (kinetic + gravity + every spring, stop and
 * contact stiffness potential), J. Conserved when cfg.off includes
 * SR_OFF_CONSERVATIVE, no drive and no ground motion. */
double sr_sim_energy(sr_sim *s, const double y[SR_SIM_NY]);

/* Everything the run writes, evaluated at one state. */
typedef struct sr_sim_outputs {
    /* canonical channels (channels.h) */
    double Azl, Axl;          /* m/s^2, frame CM acceleration along frame Z / X (no gravity) */
    double phi_pc;            /* rad/s, frame pitch rate */
    double Azs;               /* m/s^2, seat pad (§2.3) along frame Z: the buttock while the driver
                                 sits, the frame seat point (seat.x, seat.z) while he is off it */
    double Azb;               /* m/s^2, driver buttock acceleration along frame Z */
    double Dcs, Dll, Dlr, Dp; /* m, centre / front left / front right spring compression,
                                 rear pivot arm head displacement */
    double tau_b;             /* N m, drive axle torque applied */
    double phi_pb;            /* rad/s, drive axle speed relative to the frame */
    double Vxl, Vzl;          /* m/s, frame CM velocity along frame X / Z */
    double Xg, Zg;            /* m, frame CM position */
    double phi_c;             /* rad, frame pitch */
    /* model channels */
    double F_ski, F_rail;     /* N, total normal contact force under skis / rail */
    double F_lon;             /* N, traction force (eq. 3.16) */
    double slip;              /* slip ratio (eq. 3.15, limited) */
    double T[8];              /* N, belt tension at A..H (pretension + transient) */
    double F_seat;            /* N, seat force on the driver */
    double pen_max;           /* m, deepest penetration of any contact point */
} sr_sim_outputs;
sr_status sr_sim_outputs_at(sr_sim *s, double t, const double y[SR_SIM_NY], sr_sim_outputs *o);

/* ------------------------------------------------------------------ */
/* Runs                                                                */

typedef struct sr_sim_stats {
    uint64_t steps;           /* accepted integrator steps */
    uint64_t rhs_evals;       /* RHS evaluations (including Jacobians, outputs) */
    uint64_t samples;         /* output samples written */
    double t_end;             /* s simulated */
    double distance;          /* m travelled by the frame CM */
    double pen_max;           /* m, deepest penetration over the run */
} sr_sim_stats;

/* Counters of a simulation object since sr_sim_new (or the last reset). */
void sr_sim_get_stats(const sr_sim *s, sr_sim_stats *st);
void sr_sim_reset_stats(sr_sim *s);

/* The torque replay input: the tau_b channel of a run (times from its t0,
 * non-finite samples skipped) as a table for SR_DRIVE_TORQUE_TABLE. *t and
 * *tau are malloc'ed. No tau_b channel: SR_E_NOTFOUND naming `where` (the
 * run store's path) and the channel. */
sr_status sr_sim_torque_from_run(const sr_run *run, const char *where, double **t, double **tau,
                                 size_t *n, sr_error *err);

/* ---- The track driver (driver_track.c) ----
 * A validation run that compares like with like rides the same stretch at
 * the same speed as the field run: the drive-axle torque follows the field
 * run's measured distance-time history Xg(t) with a PD controller on
 * position and speed, the controller of the seed's §4.3.4 (there holding
 * 4 m/s; here with the measured X(t) as a moving reference).
 * Default gains: the drive axle's effective radius (about 0.1 m) turns
 * 2000 N m/m into about 2e4 N/m on the 340 kg vehicle and driver, a 1.2 Hz
 * tracking loop, and 600 N m/(m/s) into 6e3 N s/m, about critical damping
 * (zeta ~ 1.1); the limits are the existing controller's (docs/sim/model.md). */
#define SR_TRACK_KP_DEFAULT 2000.0    /* N m/m */
#define SR_TRACK_KD_DEFAULT 600.0     /* N m/(m/s) */
#define SR_TRACK_TAU_MAX_DEFAULT 800.0   /* N m */
#define SR_TRACK_TAU_MIN_DEFAULT -400.0  /* N m (braking, as friction) */
#define SR_TRACK_V_WINDOW 0.1         /* s, central-difference span of the speed reference */

/* Set d to SR_DRIVE_TRACK over the borrowed tables (v may be NULL) with the
 * default gains, no feed-forward and the default limits; other fields of d
 * (the brake) are left as they are. */
void sr_drive_track_init(sr_drive *d, const double *t, const double *x, const double *v, size_t n);
/* Reference at time t: *x m since the first sample, *v m/s. */
void sr_drive_track_ref(const sr_drive *d, double t, double *x, double *v);
/* The tables of an SR_DRIVE_TRACK drive: at least 2 samples, finite,
 * times increasing; SR_E_INVALID / SR_E_RANGE otherwise. */
sr_status sr_drive_track_check(const sr_drive *d, sr_error *err);
/* The track reference of a run store: its Xg channel (times from its t0,
 * non-finite samples skipped) and the speed from central differences over
 * SR_TRACK_V_WINDOW s. *t, *x, *v are malloc'ed. No Xg channel (the run
 * has not been through `reconstruct motion`): SR_E_NOTFOUND naming `where`. */
sr_status sr_sim_track_from_run(const sr_run *run, const char *where, double **t, double **x,
                                double **v, size_t *n, sr_error *err);
/* Distance travelled over a run store, m: its last finite Xg less its first
 * (NaN without Xg); the end distance a validation run stops at. */
double sr_sim_run_distance(const sr_run *run);
/* Cut the channels of a simulated run at the first sample where Xg - Xg(0)
 * reaches distance (the field run's end distance); unchanged when never. */
void sr_sim_trim_at_distance(sr_run *run, double distance);

/* Integrate from the initial state and append the channels, at cfg.rate,
 * into out (one channel per sr_sim_outputs field: the canonical names of
 * channels.h, plus F_ski, F_rail, F_lon, slip, T_A..T_H, F_seat, pen_max,
 * and q_<name> for every coordinate). y0: the initial state when
 * cfg.equilibrium is false (else ignored, may be NULL; the IC analysis puts
 * the vehicle in equilibrium at cfg.x_start with speed cfg.v0).
 * Divergence (non-finite state, penetration beyond cfg.max_penetration,
 * step failure) stops the run with SR_E_NUMERIC and a message giving the
 * time and the state; out then holds nothing new. A profile shorter than
 * the run needs is SR_E_RANGE before anything is integrated. The run's
 * "sim" metadata (vehicle, drive, stepper, counters) goes into out->extra. */
sr_status sr_sim_run(sr_sim *s, const double *y0, sr_run *out, sr_sim_stats *stats,
                     sr_error *err);

/* The default start (the first ski pivot abscissa with the whole vehicle on
 * the profile, or cfg.x_start when set) and the longest distance the
 * profile allows from there, m. Without a profile: 0 and +INFINITY. */
void sr_sim_profile_span(const sr_sim *s, double *x_start, double *max_distance);

/* Lower-level stepping for custom analyses: integrate y from *t to t1 with
 * the configured stepper (adaptive; lands on t1). Divergence as above. */
sr_status sr_sim_advance(sr_sim *s, double *t, double t1, double y[SR_SIM_NY], sr_error *err);

/* ------------------------------------------------------------------ */
/* Force laws exposed for tests and other stages                        */

/* ADAMS STEP(x, x0, h0, x1, h1) (REFERENCE.md) and its derivative d/dx. */
double sr_adams_step(double x, double x0, double h0, double x1, double h1, double *dstep);
/* Traction force of eq. 3.16, N, for slip ratio gamma (limited to [-1, 7]
 * first) and rail normal load N >= 0 (the seed's law; the model multiplies
 * it by the vehicle's traction.scale). */
double sr_traction_force(double gamma, double normal_load);
/* Slip ratio of eq. 3.15 from belt speed r_b*phi_pb and forward speed Vx,
 * limited to [-1, 7], regularised near rest: the denominator is
 * sqrt(Vx^2 + v_eps^2) (positive for either sign of Vx, so the ratio has
 * the sign of the slip velocity), and the ratio is 0 when both speeds
 * vanish (§3.2.3). */
double sr_slip_ratio(double belt_speed, double vx, double v_eps);

#endif
