/* sim.c — the simulation object: configuration checks, the right-hand side
 * M(q) qdd = Q - h of the equations of motion (docs/sim/model.md §2), energy,
 * output channels, steppers. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include "sim_internal.h"

void sr_sim_config_init(sr_sim_config *c)
{
    memset(c, 0, sizeof *c);
    c->drive.mode = SR_DRIVE_NONE;
    c->drive.tau_min = -2000.0;
    c->drive.tau_max = 2000.0;
    c->x_start = NAN;
    c->duration = 1.0;
    c->rate = 500.0;
    c->stepper = SR_STEP_RKCK;
    c->rtol = 1e-3; /* measured: docs/sim/model.md "Integration", bench/sim_steppers */
    c->atol = 1e-6;
    c->h0 = 1e-4;
    c->equilibrium = true;
    c->max_penetration = 0.3;
}

static const char *const stepper_names[SR_STEP_COUNT] = {"rkck", "rkf45", "rk8pd", "msbdf", "rk4imp"};

const char *sr_stepper_name(sr_stepper s) { return s < SR_STEP_COUNT ? stepper_names[s] : "?"; }

sr_status sr_stepper_parse(const char *name, sr_stepper *out, sr_error *err)
{
    for (int i = 0; i < SR_STEP_COUNT; i++)
        if (!strcmp(name, stepper_names[i])) {
            *out = (sr_stepper)i;
            return SR_OK;
        }
    return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                        "unknown stepper '%s' (rkck, rkf45, rk8pd, msbdf, rk4imp)", name);
}

static int gsl_rhs(double t, const double y[], double f[], void *params)
{
    return sr_sim_rhs((sr_sim *)params, t, y, f) == SR_OK ? GSL_SUCCESS : GSL_EBADFUNC;
}

/* Finite-difference Jacobian for the implicit steppers: forward
 * differences, step sqrt(eps) relative with a floor per variable. */
static int gsl_jac(double t, const double y[], double *dfdy, double dfdt[], void *params)
{
    sr_sim *s = params;
    double f0[SR_SIM_NY], f1[SR_SIM_NY], yy[SR_SIM_NY];
    if (sr_sim_rhs(s, t, y, f0))
        return GSL_EBADFUNC;
    memcpy(yy, y, sizeof yy);
    for (int j = 0; j < SR_SIM_NY; j++) {
        double h = 1.5e-8 * fmax(fabs(y[j]), j < SR_SIM_NQ ? 1e-3 : 1e-2);
        yy[j] = y[j] + h;
        if (sr_sim_rhs(s, t, yy, f1))
            return GSL_EBADFUNC;
        yy[j] = y[j];
        for (int i = 0; i < SR_SIM_NY; i++)
            dfdy[i * SR_SIM_NY + j] = (f1[i] - f0[i]) / h;
    }
    double ht = 1e-7;
    if (sr_sim_rhs(s, t + ht, y, f1))
        return GSL_EBADFUNC;
    for (int i = 0; i < SR_SIM_NY; i++)
        dfdt[i] = (f1[i] - f0[i]) / ht;
    return GSL_SUCCESS;
}

static const gsl_odeiv2_step_type *step_type(sr_stepper s)
{
    switch (s) {
    case SR_STEP_RKF45: return gsl_odeiv2_step_rkf45;
    case SR_STEP_RK8PD: return gsl_odeiv2_step_rk8pd;
    case SR_STEP_MSBDF: return gsl_odeiv2_step_msbdf;
    case SR_STEP_RK4IMP: return gsl_odeiv2_step_rk4imp;
    default: return gsl_odeiv2_step_rkck;
    }
}

/* Natural cubic spline of the profile (second derivatives by the Thomas
 * algorithm), stored as cubic coefficients per interval in the local
 * variable u = (x - x_i)/h. */
static double *spline_coeffs(const sr_profile *p)
{
    size_t n = p->n;
    double *m = calloc(n, sizeof *m), *c = calloc(n, sizeof *c), *k = malloc(4 * n * sizeof *k);
    if (!m || !c || !k) {
        free(m);
        free(c);
        free(k);
        return NULL;
    }
    double h = p->dx;
    /* rows i = 1..n-2: m[i-1] + 4 m[i] + m[i+1] = 6 (z[i+1] - 2 z[i] + z[i-1]) / h^2 */
    for (size_t i = 1; i + 1 < n; i++) {
        double r = 6.0 * (p->z[i + 1] - 2.0 * p->z[i] + p->z[i - 1]) / (h * h);
        double den = 4.0 - (i > 1 ? c[i - 1] : 0.0);
        c[i] = 1.0 / den;
        m[i] = (r - (i > 1 ? m[i - 1] : 0.0)) / den;
    }
    for (size_t i = n - 2; n >= 3 && i >= 1; i--) {
        m[i] -= c[i] * m[i + 1];
        if (i == 1)
            break;
    }
    for (size_t i = 0; i + 1 < n; i++) {
        double z0 = p->z[i], z1 = p->z[i + 1], h2 = h * h;
        k[4 * i + 0] = z0;
        k[4 * i + 1] = (z1 - z0) - h2 * (2.0 * m[i] + m[i + 1]) / 6.0;
        k[4 * i + 2] = h2 * m[i] / 2.0;
        k[4 * i + 3] = h2 * (m[i + 1] - m[i]) / 6.0;
    }
    free(m);
    free(c);
    return k;
}

sr_status sr_sim_new(const sr_vehicle *v, const sr_sim_config *cfg, sr_sim **out, sr_error *err)
{
    *out = NULL;
    const sr_drive *d = &cfg->drive;
    if (!(cfg->rate > 0) || !isfinite(cfg->rate))
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "output rate %g Hz must be > 0", cfg->rate);
    if (!(cfg->rtol > 0) || !(cfg->atol > 0))
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "integrator tolerances must be > 0");
    if (cfg->stepper >= SR_STEP_COUNT)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "unknown stepper %d", (int)cfg->stepper);
    if ((d->mode == SR_DRIVE_SPEED_P || d->mode == SR_DRIVE_SPEED_PD) && !(d->v_target > 0))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "target speed %g m/s under speed control must be > 0", d->v_target);
    if (d->mode == SR_DRIVE_TORQUE_TABLE) {
        if (!d->table_t || !d->table_tau || d->table_n < 1)
            return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "torque input: the table is empty");
        for (size_t i = 0; i < d->table_n; i++) {
            if (!isfinite(d->table_t[i]) || !isfinite(d->table_tau[i]))
                return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "torque input: sample %zu is not finite", i);
            if (i && d->table_t[i] <= d->table_t[i - 1])
                return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                    "torque input: times must increase (sample %zu)", i);
        }
    }
    if (d->mode == SR_DRIVE_TRACK) {
        sr_status tst = sr_drive_track_check(d, err);
        if (tst)
            return tst;
    }
    if (d->brake_torque < 0)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "brake torque must be >= 0");
    sr_sim *s = calloc(1, sizeof *s);
    if (!s)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
    s->v = *v;
    s->v.source = NULL;
    s->cfg = *cfg;
    s->rig_k = 1e7;
    sr_mass_blocks(&s->v, &s->mblocks);
    s->g_lambda = 1.0;
    if (cfg->ground.profile && cfg->ground.profile->n >= 2) {
        s->spl = spline_coeffs(cfg->ground.profile);
        s->spl_inv_h = 1.0 / cfg->ground.profile->dx;
        if (!s->spl) {
            free(s);
            return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
        }
    }
    s->sys.function = gsl_rhs;
    s->sys.jacobian = gsl_jac;
    s->sys.dimension = SR_SIM_NY;
    s->sys.params = s;
    /* A driver object ties stepper, control and evolve together; the
     * implicit steppers (msbdf, rk4imp) refuse to run without one. */
    s->driver = gsl_odeiv2_driver_alloc_y_new(&s->sys, step_type(cfg->stepper),
                                              cfg->h0 > 0 ? cfg->h0 : 1e-4, cfg->atol, cfg->rtol);
    if (s->driver) {
        s->step = s->driver->s;
        s->control = s->driver->c;
        s->evolve = s->driver->e;
    }
    if (!s->driver || !s->step || !s->control || !s->evolve) {
        sr_sim_free(s);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory (GSL stepper)");
    }
    s->h = cfg->h0 > 0 ? cfg->h0 : 1e-4;
    *out = s;
    return SR_OK;
}

void sr_sim_free(sr_sim *s)
{
    if (!s)
        return;
    if (s->driver)
        gsl_odeiv2_driver_free(s->driver);
    free(s->spl);
    free(s);
}

const sr_vehicle *sr_sim_vehicle(const sr_sim *s) { return &s->v; }
const sr_sim_config *sr_sim_get_config(const sr_sim *s) { return &s->cfg; }

static sr_status rhs_solve(sr_sim *s, double t, const double *y, double *f, sr_forces_out *o, sr_kstate *k);

static inline bool memo_hit(const sr_sim *s, double t, const double *y)
{
    return s->memo_ok && t == s->memo_t && !memcmp(y, s->memo_y, sizeof s->memo_y);
}

/* The RHS, through the run's memo (sim_internal.h): the stored result when
 * (t, y) repeats the last evaluation of the stepper bit for bit. An output
 * sample (o set) lies inside a step: it reads the memo but does not replace
 * the step end. */
static sr_status rhs_eval(sr_sim *s, double t, const double *y, double *f, sr_forces_out *o)
{
    if (!s->memo_on)
        return rhs_solve(s, t, y, f, o, NULL);
    if (memo_hit(s, t, y)) {
        memcpy(f, s->memo_f, sizeof s->memo_f);
        if (o)
            *o = s->memo_fo;
        return SR_OK;
    }
    if (o)
        return rhs_solve(s, t, y, f, o, NULL);
    /* the force channels too, so that a sample at a step end hits */
    sr_forces_out fo;
    memset(&fo, 0, sizeof fo);
    sr_status st = rhs_solve(s, t, y, f, &fo, NULL);
    s->memo_ok = st == SR_OK;
    if (s->memo_ok) {
        s->memo_t = t;
        memcpy(s->memo_y, y, sizeof s->memo_y);
        memcpy(s->memo_f, f, sizeof s->memo_f);
        s->memo_fo = fo;
    }
    return st;
}

void sr_sim_memo(sr_sim *s, bool on)
{
    s->memo_on = on;
    s->memo_ok = false;
}

/* The RHS proper; the kinematic state it computed goes to *kout when
 * given (the output channels need it too). */
static sr_status rhs_solve(sr_sim *s, double t, const double *y, double *f, sr_forces_out *o, sr_kstate *kout)
{
    s->nrhs++;
    sr_kstate kl, *kp = kout ? kout : &kl;
    sr_kstate_set(kp, y);
    const sr_kstate *k = kp;
    double M[SR_SIM_NQ * SR_SIM_NQ], h[SR_SIM_NQ], Q[SR_SIM_NQ];
    s->gravity_in_mass = true;
    sr_forces(s, t, k, Q, o);
    s->gravity_in_mass = false;
    sr_mass_matrix(&s->v, k, M, h, Q);
    double b[SR_SIM_NQ];
    for (int i = 0; i < SR_SIM_NQ; i++)
        b[i] = Q[i] - h[i];
    for (int i = 0; i < SR_SIM_NQ; i++) {
        if (!(s->cfg.lock & (1u << i)))
            continue;
        for (int j = 0; j < SR_SIM_NQ; j++)
            M[i * SR_SIM_NQ + j] = M[j * SR_SIM_NQ + i] = 0.0;
        M[i * SR_SIM_NQ + i] = 1.0;
        b[i] = 0.0;
    }
    if (!sr_mass_solve(&s->mblocks, M, b))
        return SR_E_NUMERIC;
    for (int i = 0; i < SR_SIM_NQ; i++) {
        bool locked = s->cfg.lock & (1u << i);
        f[i] = locked ? 0.0 : y[SR_SIM_NQ + i];
        f[SR_SIM_NQ + i] = b[i];
        if (!isfinite(b[i]))
            return SR_E_NUMERIC;
    }
    return SR_OK;
}

sr_status sr_sim_rhs(sr_sim *s, double t, const double y[SR_SIM_NY], double f[SR_SIM_NY])
{
    return rhs_eval(s, t, y, f, NULL);
}

double sr_sim_energy(sr_sim *s, const double y[SR_SIM_NY])
{
    sr_kstate k;
    sr_kstate_set(&k, y);
    double M[SR_SIM_NQ * SR_SIM_NQ], h[SR_SIM_NQ];
    sr_mass_matrix(&s->v, &k, M, h, NULL);
    double T = 0.0;
    for (int i = 0; i < SR_SIM_NQ; i++)
        for (int j = 0; j < SR_SIM_NQ; j++)
            T += 0.5 * k.qd[i] * M[i * SR_SIM_NQ + j] * k.qd[j];
    return T + sr_potential(s, &k);
}

static void point_acc(const sr_kstate *k, const sr_pdef *d, const double *qdd, double a[2])
{
    sr_ppt pt;
    sr_point_eval(k, d, &pt);
    a[0] = qdd[SR_Q_X] + pt.d_phi[0] * qdd[SR_Q_PHI_C] + pt.acc_vp[0];
    a[1] = qdd[SR_Q_Z] + pt.d_phi[1] * qdd[SR_Q_PHI_C] + pt.acc_vp[1];
    if (pt.slide >= 0) {
        a[0] += pt.d_slide[0] * qdd[pt.slide];
        a[1] += pt.d_slide[1] * qdd[pt.slide];
    }
    if (pt.rot >= 0) {
        a[0] += pt.d_rot[0] * qdd[pt.rot];
        a[1] += pt.d_rot[1] * qdd[pt.rot];
    }
}

sr_status sr_sim_outputs_at(sr_sim *s, double t, const double y[SR_SIM_NY], sr_sim_outputs *o)
{
    double f[SR_SIM_NY];
    sr_forces_out fo;
    memset(&fo, 0, sizeof fo);
    sr_kstate k;
    bool memo = memo_hit(s, t, y); /* else the RHS hands over its kinematic state */
    sr_status st = memo ? rhs_eval(s, t, y, f, &fo) : rhs_solve(s, t, y, f, &fo, &k);
    if (st)
        return st;
    const double *qdd = f + SR_SIM_NQ;
    if (memo)
        sr_kstate_set(&k, y);
    const sr_derived *d = &s->v.d;
    double c = k.cphi, sn = k.sphi;
    double a[2];
    point_acc(&k, &d->body[SR_BODY_FRAME].at, qdd, a);
    o->Azl = a[0] * sn + a[1] * c;
    o->Axl = a[0] * c - a[1] * sn;
    point_acc(&k, &d->body[SR_BODY_DRIVER].at, qdd, a);
    o->Azb = a[0] * sn + a[1] * c;
    /* Azs is the seed's seat-pad accelerometer (§2.3: a pad on the seat
     * surface under the driver's buttock): squeezed between buttock and
     * seat it moves with the buttock; with the driver off the seat it lies
     * on the (massless) foam, back at the frame's seat point. */
    if (fo.F_seat > 0) {
        o->Azs = o->Azb;
    } else {
        point_acc(&k, &d->seat_pt, qdd, a);
        o->Azs = a[0] * sn + a[1] * c;
    }
    o->phi_pc = k.qd[SR_Q_PHI_C];
    o->Dcs = fo.Dcs;
    o->Dll = o->Dlr = fo.Dl;
    o->Dp = fo.Dp;
    o->tau_b = fo.tau;
    o->phi_pb = k.qd[SR_Q_PHI_B];
    o->Vxl = k.qd[SR_Q_X] * c - k.qd[SR_Q_Z] * sn;
    o->Vzl = k.qd[SR_Q_X] * sn + k.qd[SR_Q_Z] * c;
    o->Xg = k.q[SR_Q_X];
    o->Zg = k.q[SR_Q_Z];
    o->phi_c = k.q[SR_Q_PHI_C];
    o->F_ski = fo.F_ski;
    o->F_rail = fo.F_rail;
    o->F_lon = fo.F_lon;
    o->slip = fo.slip;
    memcpy(o->T, fo.T, sizeof o->T);
    o->F_seat = fo.F_seat;
    o->pen_max = fo.pen_max;
    return SR_OK;
}

void sr_sim_get_stats(const sr_sim *s, sr_sim_stats *st)
{
    memset(st, 0, sizeof *st);
    st->steps = s->nsteps;
    st->rhs_evals = s->nrhs;
    st->pen_max = s->pen_max_run;
}

void sr_sim_reset_stats(sr_sim *s)
{
    s->nsteps = 0;
    s->nrhs = 0;
    s->pen_max_run = 0;
}
