/* sim_internal.h — the vehicle's parameter block, its derived geometry and
 * the simulation workspace, shared by the sim/ sources (not installed). */
#ifndef SNOWRIDE_SIM_INTERNAL_H
#define SNOWRIDE_SIM_INTERNAL_H

#include <math.h>
#include <stdint.h>
#include <gsl/gsl_odeiv2.h>
#include "snowride/sim.h"

#define SR_CURVE_MAX 16
#define SR_CONTACT_MAX 48

/* A point table, piecewise linear, extrapolated with the end slopes. */
typedef struct sr_curve {
    double n;                 /* number of points (double so the registry is uniform) */
    double x[SR_CURVE_MAX];
    double y[SR_CURVE_MAX];
} sr_curve;

/* Coil-over-shock: coil with preload, polytropic gas spring, damper table,
 * bump stop at full travel, top-out at zero stroke. */
typedef struct sr_shock_p {
    double motion_ratio;      /* shock stroke per unit of body travel */
    double rate, preload, scale;          /* coil: N/m, N, K factor */
    double gas_pressure, gas_area, gas_volume, gas_exponent;  /* Pa, m^2, m^3, - */
    sr_curve damper;          /* N vs m/s (compression > 0) */
    double damper_scale;      /* D factor */
    double travel;            /* m of stroke to the bump stop */
    double bump_k, topout_k;  /* N/m */
    double bump_length;       /* m, rubber bump stop length: engages at travel - bump_length,
                                 solid at travel (the unit's full stroke) */
    double bump_c;            /* N s/m, bump stop damping, set in over SR_BUMP_DAMP_RAMP of
                                 penetration (ADAMS IMPACT's cmax and d) */
} sr_shock_p;

typedef struct sr_vparams {
    /* environment */
    double gravity, air_density;
    /* layout (Tables 4.2, 4.5, 5.1) */
    double total_mass, a, sprung_inertia, frame_cm_z, layout_driver_mass;
    /* driver (§3.2.1, §3.2.4) */
    double driver_mass, seat_fraction, driver_cm_x, driver_cm_z, driver_inertia, limb_c;
    double seat_x, seat_z;
    /* ski group and legs; the ski pivot in the design pose is the origin */
    double ski_mass, ski_inertia, ski_cm_x, ski_cm_z, ski_bottom_z, ski_x_rear, ski_x_front;
    double ski_tip_x, ski_tip_z, ski_points;
    double ski_pitch_k, ski_pitch_c, ski_pitch_min, ski_pitch_max, ski_pitch_stop_k;
    double leg_mass, leg_inertia, leg_cm_x, leg_cm_z, leg_axis_angle;
    sr_shock_p front;
    /* rail group */
    double rail_mass, rail_inertia, rail_cm_x, rail_cm_z, rail_axis_angle;
    double rail_x_front, rail_x_rear, rail_points;
    double arm_front_x, arm_front_z, arm_rear_x, arm_rear_z;
    double cell_front_x, cell_rear_x;
    sr_shock_p centre;
    double rear_rate, rear_preload, rear_scale;
    sr_curve rear_damper;
    double rear_damper_scale, rear_travel, rear_bump_k, rear_topout_k;
    double pivot_ratio, pivot_offset, pivot_travel, pivot_stop_k, pivot_stop_c, pivot_stop_onset;
    /* seat */
    sr_curve seat_spring;
    double seat_spring_scale, seat_c, seat_damper_scale, seat_ramp;
    /* track */
    double track_length, track_thickness, track_lug, track_density, track_pretension;
    double axle_x, axle_z, axle_r, axle_inertia;
    double front_x, front_z, front_r;
    double w4_x, w4_z, w4_r, w4_inertia;
    double w5_x, w5_z, w5_r, w5_inertia;
    double railw_r, railw_inertia;
    /* traction and drag */
    double slip_min, slip_max, slip_v_eps;
    double traction_scale;    /* multiplies eq. 3.16 (snow condition), 1 = the seed's law */
    /* drive line: engine speed limit through the CVT's high ratio and the
     * chaincase (issue 17 item 4) */
    double engine_max_speed, cvt_high_ratio, chaincase_ratio, governor_band;
    double rail_mu, rail_c, rail_exp, rail_split, ski_mu, fric_v_eps;
    double aero_cda, aero_x, aero_z;
    /* snow contact (§3.3) */
    double contact_exp;
    double ski_sinkage, ski_ref_load, ski_cmax, ski_dmax;
    double rail_sinkage, rail_ref_load, rail_cmax, rail_dmax;
} sr_vparams;

/* A point carried by a body: frame-fixed p0 (relative to the frame CM),
 * moved by slider coordinate `slide` along the frame-fixed unit e, plus the
 * offset c in a frame rotated by coordinate `rot` (relative to the frame). */
typedef struct sr_pdef {
    double p0[2];
    int slide;                /* -1 none */
    double e[2];
    int rot;                  /* -1 none (c then in frame axes) */
    double c[2];
} sr_pdef;

typedef struct sr_body {
    sr_pdef at;               /* its CM */
    double m, I;
} sr_body;

enum { SR_BODY_FRAME, SR_BODY_SKI, SR_BODY_LEG, SR_BODY_RAIL, SR_BODY_DRIVER, SR_NBODY };

typedef struct sr_contact {
    sr_pdef at;
    double k, c;              /* per point: N/m^e and N s/m (weights applied) */
    double dmax;
    int part;                 /* SR_GROUND_SKI / SR_GROUND_RAIL */
    bool same_carrier;        /* at's carrier is the previous point's (sr_pdef_same_carrier) */
} sr_contact;

typedef struct sr_derived {
    sr_body body[SR_NBODY];
    double frame_ref[2];      /* frame CM in the reference (design) coordinates */
    double e_leg[2], e_rail[2];
    double I_drive;           /* eq. 3.4 denominator */
    double limb_k;            /* N/m, limbs carrying (1 - seat_fraction) of the driver weight */
    double r_eff;             /* r_b + th/2 */
    /* rail attachment points relative to the rail CM (rail axes) */
    double arm_f[2], arm_r[2];
    /* track corners: axle and wheel 5 on the frame, rail front and wheel 4 on the rail */
    sr_pdef corner[4];        /* 0 axle, 1 rail front, 2 wheel 4, 3 wheel 5 */
    double corner_r[4];       /* belt centre-line radii */
    double belt_length_design;
    sr_pdef seat_pt, aero_pt, cell_ski, cell_ski2, cell_front, cell_rear;
    size_t ncontact, nski;
    sr_contact contact[SR_CONTACT_MAX];
} sr_derived;

struct sr_vehicle {
    char name[128];
    char file[512];
    sr_vparams p;
    sr_derived d;
    char (*source)[192];      /* per registry entry; owned */
};

/* registry (vehicle_params.c) */
typedef enum { SR_PK_SCALAR, SR_PK_CURVE, SR_PK_COUNT } sr_pkind;
typedef struct sr_preg {
    sr_param_info info;
    size_t offset;            /* into sr_vparams */
    sr_pkind kind;
} sr_preg;
size_t sr_preg_count(void);
const sr_preg *sr_preg_at(size_t i);
int sr_preg_find(const char *path);

/* derived (vehicle_derive.c): recompute d from p; SR_E_RANGE when the
 * parameters are inconsistent (e.g. negative frame mass). */
sr_status sr_vehicle_derive(sr_vehicle *v, sr_error *err);

/* x^e for x >= 0 with the common exponents done without pow() (the
 * contact law runs for every point in every RHS call). */
static inline double sr_powe(double x, double e)
{
    if (e == 1.0)
        return x;
    if (e == 1.5)
        return x * sqrt(x);
    if (e == 2.0)
        return x * x;
    return pow(x, e);
}

/* ADAMS STEP's value (sr_adams_step without the slope, laws.c), inline for
 * the force laws that call it for every contact point in every RHS call. */
static inline double sr_step_value(double x, double x0, double h0, double x1, double h1)
{
    if (x <= x0)
        return h0;
    if (x >= x1)
        return h1;
    double L = x1 - x0, u = (x - x0) / L;
    return h0 + (h1 - h0) * u * u * (3.0 - 2.0 * u);
}

/* curves */
double sr_curve_eval(const sr_curve *c, double x);
double sr_curve_integral(const sr_curve *c, double x);  /* int_0^x */

/* ---- kinematics (kinematics.c) ---- */
typedef struct sr_kstate {
    double q[SR_SIM_NQ], qd[SR_SIM_NQ];
    double cphi, sphi;        /* frame pitch */
    double crot[SR_SIM_NQ], srot[SR_SIM_NQ];  /* cos/sin of phi_c + q[rot] */
} sr_kstate;
void sr_kstate_set(sr_kstate *k, const double *y);

/* Position, velocity and the non-zero columns of the Jacobian of a point. */
typedef struct sr_ppt {
    double r[2], v[2];
    double d_phi[2];          /* column phi_c */
    double d_slide[2];        /* column slide */
    double d_rot[2];          /* column rot */
    double acc_vp[2];         /* Jdot qdot (sr_point_eval only) */
    int slide, rot;
    double Rp[2], Rc[2];      /* R(phi_c) p and R(phi_c + q_rot) c (sr_point_pos) */
    double rb[2];             /* X + R(phi_c) p: the carrier's part of r */
} sr_ppt;

/* R(t) (a, b) = (a cos t + b sin t, -a sin t + b cos t) (kinematics.c) */
static inline void sr_rot2(double c, double s, const double v[2], double out[2])
{
    out[0] = v[0] * c + v[1] * s;
    out[1] = -v[0] * s + v[1] * c;
}

/* The part of a point its carrier fixes: R(phi_c) (p0 + q_s e), the base
 * X + that, and the slider column R(phi_c) e. Points with the same p0,
 * slide, e and rot (a ski's or the rail's contact points) get the same
 * numbers, so the contact loop computes them once per carrier
 * (sr_pdef_same_carrier). */
static inline void sr_point_carrier(const sr_kstate *k, const sr_pdef *d, sr_ppt *o)
{
    double p[2] = {d->p0[0], d->p0[1]};
    if (d->slide >= 0) {
        double qs = k->q[d->slide];
        p[0] += qs * d->e[0];
        p[1] += qs * d->e[1];
        sr_rot2(k->cphi, k->sphi, d->e, o->d_slide);
    } else {
        o->d_slide[0] = o->d_slide[1] = 0;
    }
    sr_rot2(k->cphi, k->sphi, p, o->Rp);
    o->slide = d->slide;
    o->rot = d->rot;
    o->rb[0] = k->q[SR_Q_X] + o->Rp[0];
    o->rb[1] = k->q[SR_Q_Z] + o->Rp[1];
}

static inline bool sr_pdef_same_carrier(const sr_pdef *a, const sr_pdef *b)
{
    return a->p0[0] == b->p0[0] && a->p0[1] == b->p0[1] && a->slide == b->slide && a->e[0] == b->e[0] &&
           a->e[1] == b->e[1] && a->rot == b->rot;
}

/* The point's own offset after sr_point_carrier: its position r. */
static inline void sr_point_offset(const sr_kstate *k, const sr_pdef *d, sr_ppt *o)
{
    o->r[0] = o->rb[0];
    o->r[1] = o->rb[1];
    if (d->rot >= 0) {
        sr_rot2(k->crot[d->rot], k->srot[d->rot], d->c, o->Rc);
        o->r[0] += o->Rc[0];
        o->r[1] += o->Rc[1];
    } else {
        o->Rc[0] = o->Rc[1] = 0.0;
    }
}

/* The point's position alone, r (and what sr_point_jac needs): the contact
 * loop needs the gap before anything else, and most RHS calls find some
 * points off the snow. */
static inline void sr_point_pos(const sr_kstate *k, const sr_pdef *d, sr_ppt *o)
{
    sr_point_carrier(k, d, o);
    sr_point_offset(k, d, o);
}

/* Jacobian columns and velocity after sr_point_pos (d_slide is set there). R(t) v_perp with
 * v_perp = (b, -a) is (R v)[1], -(R v)[0] in the same floating-point
 * operations (a product's sign and a sum's order do not change its
 * rounding), so the rotated perpendiculars are read off R p, R e, R c. */
static inline void sr_point_jac(const sr_kstate *k, const sr_pdef *d, sr_ppt *o)
{
    double phid = k->qd[SR_Q_PHI_C];
    o->d_phi[0] = o->Rp[1];
    o->d_phi[1] = -o->Rp[0];
    o->d_rot[0] = o->d_rot[1] = 0;
    if (d->rot >= 0) {
        o->d_phi[0] += o->Rc[1];
        o->d_phi[1] += -o->Rc[0];
        o->d_rot[0] = o->Rc[1];
        o->d_rot[1] = -o->Rc[0];
    }
    o->v[0] = k->qd[SR_Q_X] + o->d_phi[0] * phid;
    o->v[1] = k->qd[SR_Q_Z] + o->d_phi[1] * phid;
    if (d->slide >= 0) {
        double qsd = k->qd[d->slide];
        o->v[0] += o->d_slide[0] * qsd;
        o->v[1] += o->d_slide[1] * qsd;
    }
    if (d->rot >= 0) {
        o->v[0] += o->d_rot[0] * k->qd[d->rot];
        o->v[1] += o->d_rot[1] * k->qd[d->rot];
    }
}

/* Jdot qdot after sr_point_jac (the mass matrix's h, point accelerations). */
static inline void sr_point_acc(const sr_kstate *k, const sr_pdef *d, sr_ppt *o)
{
    double phid = k->qd[SR_Q_PHI_C];
    o->acc_vp[0] = -o->Rp[0] * phid * phid;
    o->acc_vp[1] = -o->Rp[1] * phid * phid;
    if (d->slide >= 0) {
        double qsd = k->qd[d->slide];
        /* R(phi_c) e_perp = (d_slide[1], -d_slide[0]) */
        o->acc_vp[0] += 2.0 * o->d_slide[1] * qsd * phid;
        o->acc_vp[1] += 2.0 * -o->d_slide[0] * qsd * phid;
    }
    if (d->rot >= 0) {
        double w = phid + k->qd[d->rot];
        o->acc_vp[0] -= o->Rc[0] * w * w;
        o->acc_vp[1] -= o->Rc[1] * w * w;
    }
}

/* Everything of a point: position, Jacobian, velocity, Jdot qdot. */
static inline void sr_point_eval(const sr_kstate *k, const sr_pdef *d, sr_ppt *o)
{
    sr_point_pos(k, d, o);
    sr_point_jac(k, d, o);
    sr_point_acc(k, d, o);
}
/* Position, Jacobian and velocity: what a force needs (sr_point_force). */
static inline void sr_point_eval_force(const sr_kstate *k, const sr_pdef *d, sr_ppt *o)
{
    sr_point_pos(k, d, o);
    sr_point_jac(k, d, o);
}
/* Q += J^T F */
static inline void sr_point_force(const sr_ppt *pt, const double F[2], double *Q)
{
    Q[SR_Q_X] += F[0];
    Q[SR_Q_Z] += F[1];
    Q[SR_Q_PHI_C] += pt->d_phi[0] * F[0] + pt->d_phi[1] * F[1];
    if (pt->slide >= 0)
        Q[pt->slide] += pt->d_slide[0] * F[0] + pt->d_slide[1] * F[1];
    if (pt->rot >= 0)
        Q[pt->rot] += pt->d_rot[0] * F[0] + pt->d_rot[1] * F[1];
}

/* ---- the simulation object ---- */
/* The sparsity of M (kinematics.c): X, Z and phi_c couple to every
 * coordinate, every other coordinate only to those of its own bodies (a
 * body's slider and rotation; the drive rotor's phi_b to phi_c alone). The
 * other coordinates fall into blocks of at most two (the ski's D_l, phi_s,
 * the rail's D_r, phi_r, phi_b, D_s); nblock 0 when they do not (a vehicle
 * description with other couplings): then the dense Cholesky solves. */
typedef struct sr_mblocks {
    int nblock;
    int size[SR_SIM_NQ];
    int idx[SR_SIM_NQ][2];
} sr_mblocks;

typedef struct sr_forces_out {
    double F_ski, F_rail, F_lon, slip, T[8], F_seat, pen_max, tau;
    double Dcs, Dl, Dp;
} sr_forces_out;

struct sr_sim {
    sr_vehicle v;             /* own copy (source strings not copied) */
    sr_sim_config cfg;
    double X0_pd;             /* PD controller reference start */
    uint64_t nrhs, nsteps;
    double pen_max_run;
    /* GSL */
    gsl_odeiv2_system sys;
    gsl_odeiv2_step *step;
    gsl_odeiv2_control *control;
    gsl_odeiv2_evolve *evolve;
    gsl_odeiv2_driver *driver;  /* owns step, control, evolve (implicit steppers need it) */
    sr_status rhs_status;
    double *spl;              /* natural cubic spline of the profile: 4 coefficients per interval */
    double spl_inv_h;
    double h;                 /* current step size */
    double last_tau;          /* drive torque of the last RHS call */
    bool rig;                 /* static on the load-cell rig: cells instead of snow */
    bool gravity_in_mass;     /* set during rhs_eval: gravity comes from sr_mass_matrix */
    double g_lambda, g_mean;  /* equilibrium homotopy: profile z -> mean + lambda (z - mean) */
    double rig_k;             /* N/m, stiffness standing in for the rigid cells */
    double rig_F[4];          /* cell loads of the last force evaluation (ski block x2, centre, rear) */
    size_t drive_hint;        /* last interval of the drive's time table (bracket_hint.h) */
    sr_mblocks mblocks;       /* M's block structure (sr_mass_blocks) */
    /* The last RHS of the stepper in a run (sr_sim_run sets memo_on): GSL's
     * rkck evaluates the derivative at the end of every step it tries
     * (dydt_out, also the next step's dydt_in), and the run evaluates it
     * there again for the Hermite samples (run.c take_step). The RHS is a
     * pure function of (t, y) while a run lasts, so a repeat of the same
     * bits returns the stored result: one evaluation fewer per step,
     * bit-identical. */
    bool memo_on, memo_ok;
    double memo_t, memo_y[SR_SIM_NY], memo_f[SR_SIM_NY];
    sr_forces_out memo_fo;
};

/* sim.c: switch the RHS memo on (for the length of a run) or off; either
 * way it starts empty. */
void sr_sim_memo(sr_sim *s, bool on);

/* forces.c: generalised forces Q(t, q, qd) (without inertia) and, when o is
 * non-NULL, the force channels. Q is overwritten; gravity included unless
 * s->gravity_in_mass (then sr_mass_matrix adds it). */
void sr_forces(sr_sim *s, double t, const sr_kstate *k, double *Q, sr_forces_out *o);
double sr_potential(const sr_sim *s, const sr_kstate *k);
/* kinematics.c: M(q) (row-major 9x9) and h = sum m J^T Jdot qdot; when Qg
 * is non-NULL the gravity forces are added to it. */
void sr_mass_matrix(const sr_vehicle *v, const sr_kstate *k, double *M, double *h, double *Qg);
/* Solve M x = b in place (Cholesky); false when not positive definite. */
bool sr_chol_solve(double *M, double *b, int n);

void sr_mass_blocks(const sr_vehicle *v, sr_mblocks *mb);
/* Solve M x = b in place by block LDL^T with the blocks eliminated first
 * and the frame's 3 x 3 Schur complement last: no fill-in, a fifth of the
 * dense factorisation's operations, no square root; false when M is not
 * positive definite. */
bool sr_mass_solve(const sr_mblocks *mb, double *M, double *b);

/* Ground height and its partials for a contact part. */
double sr_ground_eval(const sr_sim *s, int part, double x, double t, double *dzdx, double *dzdt);
/* Axle speed over which the brake's (and a negative axle torque's) Coulomb
 * friction is regularised, rad/s: 1 rad/s is 0.1 m/s of belt (r_eff 0.098 m). */
#define SR_BRAKE_W_EPS 1.0
/* Axle torque at (t, state): the drive input of cfg.drive, its negative part
 * and the brake acting as friction against the axle rotation (docs/sim/model.md §3). */
double sr_drive_torque(sr_sim *s, double t, const sr_kstate *k);
/* sr_drive_track_ref from the remembered table index *hint (bracket_hint.h:
 * the same answer for any hint, found faster from the last one). */
void sr_drive_track_ref_hint(const sr_drive *d, double t, double *x, double *v, size_t *hint);

/* shock force (one unit) at stroke x and stroke speed xd; V: potential */
double sr_shock_force(const sr_shock_p *sp, double x, double xd, bool damping);
double sr_shock_potential(const sr_shock_p *sp, double x);
/* Progressive rubber bump stop on penetration pen >= 0 of a stop of free
 * length L (N, and its potential, J): k pen / (1 - pen/L), solid at L. */
double sr_bump_force(double k, double L, double pen);
double sr_bump_potential(double k, double L, double pen);
/* Highest drive-axle speed the engine can turn (rad/s, relative to the
 * frame): engine.max_speed / (cvt.high_ratio * chaincase.ratio). */
double sr_axle_speed_max(const sr_vparams *p);

/* rail suspension deflections: front/rear arm point rise and Dp, with
 * their partials in D_r and phi_r. */
typedef struct sr_railgeo {
    double df, dr;            /* front/rear arm attachment rise, m */
    double df_Dr, df_phr, dr_Dr, dr_phr;
    double dfd, drd;          /* rates */
    double Dp, Dp_Dr, Dp_phr, Dpd;
} sr_railgeo;
void sr_rail_geometry(const sr_vehicle *v, const sr_kstate *k, sr_railgeo *g);

#endif
