/* modal_full.h — the chapter-4 checks on the full vehicle model (sim.h):
 * its linearisation about static equilibrium (Table 4.7) and the system the
 * impulse and sine procedures shake (modal.h), the ground moved under the
 * skis and the rail through the model's ground-motion hook. */
#ifndef SNOWRIDE_MODAL_FULL_H
#define SNOWRIDE_MODAL_FULL_H

#include <complex.h>
#include <stdbool.h>
#include <stddef.h>
#include "snowride/modal.h"
#include "snowride/status.h"

#define SR_FULL_MAX_DOF 9

typedef struct sr_full_opts {
    const char *vehicle;          /* vehicle JSON; NULL = the default vehicle */
    const char *const *sets;      /* "path=value" overrides, applied in order */
    size_t nsets;
    bool driver_locked;           /* D_s held (the driver "rigidly locked", §4.3.3) */
    bool damped;                  /* false: every damper, friction and traction off
                                     (SR_OFF_DAMPING|FRICTION|TRACTION), the condition of
                                     Table 4.7 (§4.3.3, conclusion 11) */
    double speed;                 /* m/s: 0 at rest (modes, impulse); > 0 held by the PD
                                     speed controller on flat ground (sine, §4.3.4) */
    double kp;                    /* N m/m    PD gain on the position error */
    double kd;                    /* N m/(m/s) PD gain on the speed error */
    double tau_max;               /* N m      controller torque limit (symmetric) */
} sr_full_opts;

/* Driver locked, undamped, at rest; PD kp 400 N m/m, kd 400 N m s/m,
 * limit 600 N m (assumed: a closed loop of about 1 rad/s on the sled's
 * mass, docs/sim/modal.md). */
void sr_full_opts_default(sr_full_opts *o);

typedef struct sr_full_model sr_full_model;

/* Load the vehicle, apply the overrides, find the static equilibrium on
 * flat ground (at o->speed). No equilibrium: SR_E_NUMERIC or SR_E_RANGE
 * with the model's message. */
sr_status sr_full_model_new(const sr_full_opts *o, sr_full_model **out, sr_error *err);
void sr_full_model_free(sr_full_model *fm);
/* A system for modal.h's procedures; valid while fm lives. Thread safe. */
void sr_full_model_system(sr_full_model *fm, sr_modal_system *sys);
/* The vehicle's name, for titles. */
const char *sr_full_model_name(const sr_full_model *fm);
/* The stops engaged at the model's static equilibrium (issue 17: a stop's
 * stiffness then enters the linearisation): their count, and their names
 * comma-separated in names (len bytes). */
size_t sr_full_model_stops_engaged(const sr_full_model *fm, char *names, size_t len);

typedef struct sr_full_mode {
    double complex lambda;        /* eigenvalue (1/s), Im >= 0 kept */
    double omega_n;               /* |lambda|, rad/s */
    double freq;                  /* omega_n / 2 pi, Hz (the undamped frequency when zeta = 0) */
    double zeta;                  /* -Re(lambda)/|lambda| */
    bool oscillatory;             /* Im(lambda) > 0 */
    double complex q[SR_FULL_MAX_DOF]; /* displacement part of the eigenvector, by sim.h dof */
    double share[SR_FULL_MAX_DOF];     /* |q_i|^2 scaled (angles times the sprung radius of
                                          gyration), normalised to sum 1 */
    int dominant[3];              /* dof indices by decreasing share (-1 when fewer) */
} sr_full_mode;

typedef struct sr_full_modes {
    size_t n;                     /* modes kept (one per conjugate pair, plus real ones) */
    sr_full_mode mode[2 * SR_FULL_MAX_DOF];
    int bounce, pitch;            /* indices into mode[] of Table 4.7's two modes, -1 none */
    double shape_bounce, shape_pitch;   /* m/rad, eq. 4.1 sign (-Z/phi_c) */
    double k_gyration;            /* m, sprung radius of gyration used in share[] */
    size_t nfree;                 /* free coordinates in the linearisation */
    int free_dof[SR_FULL_MAX_DOF];
} sr_full_modes;

/* Linearise the state equations about the static equilibrium (central
 * differences of sr_sim_rhs, relative step SR_FULL_JAC_STEP) over the free
 * coordinates (X and the drive axle phi_b, whose motions are rigid-body
 * ones at rest, and D_s when the driver is locked, are held) and solve the
 * eigenproblem with gsl_eigen_nonsymmv. Sorted by frequency. */
#define SR_FULL_JAC_STEP 1e-6
sr_status sr_full_modes_solve(sr_full_model *fm, sr_full_modes *out, sr_error *err);

#endif
