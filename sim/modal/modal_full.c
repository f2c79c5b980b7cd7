/* modal_full.c — the full vehicle model (sim.h) as a modal.h system and its
 * linearisation about static equilibrium (seed §4.3.3, Table 4.7).
 *
 * The ground under the skis and under the rail is moved through the
 * model's ground-motion hook (sr_ground.motion), which plays the seed's
 * motion generators: the height added is the excitation's, independent of
 * the abscissa (flat ground, "pure vertical excitation"). */
#include "snowride/modal_full.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/sim.h"

struct sr_full_model {
    sr_full_opts opts;
    sr_vehicle *vehicle;
    sr_sim_config cfg;        /* ground motion hook set per run */
    double y_eq[SR_SIM_NY];   /* static equilibrium (at opts.speed) */
    char name[256];
};

void sr_full_opts_default(sr_full_opts *o)
{
    memset(o, 0, sizeof *o);
    o->driver_locked = true;
    o->damped = false;
    o->speed = 0.0;
    o->kp = 400.0;
    o->kd = 400.0;
    o->tau_max = 600.0;
}

static double full_ground(void *ctx, sr_ground_part part, double x, double t, double *dz_dx,
                          double *dz_dt)
{
    (void)x;
    const sr_modal_excitation *e = ctx;
    double z = 0, zd = 0;
    if (e)
        sr_modal_ground(e, t, part == SR_GROUND_RAIL, &z, &zd, NULL);
    if (dz_dx)
        *dz_dx = 0;
    if (dz_dt)
        *dz_dt = zd;
    return z;
}

static void base_config(const sr_full_opts *o, sr_sim_config *c)
{
    sr_sim_config_init(c);
    c->ground.profile = NULL;       /* flat ground at z = 0 */
    c->ground.motion = full_ground;
    c->ground.ctx = NULL;
    c->v0 = o->speed;
    c->x_start = 0.0;
    c->equilibrium = false;
    /* A guard, not a limit: the longest sweep point (0.1 Hz, 30 s) takes
     * some 10^4 steps; a run that needs 200 times more has gone wrong and is
     * stopped with the model's divergence message instead of hanging. */
    c->max_steps = 2000000;
    /* "With all damping removed" (§4.3.3, conclusion 11): the dampers, and
     * the rail drag, ski friction and traction, which about rest act as
     * viscous terms too. */
    c->off = o->damped ? 0u : (SR_OFF_DAMPING | SR_OFF_FRICTION | SR_OFF_TRACTION);
    c->lock = o->driver_locked ? (1u << SR_Q_DS) : 0u;
    if (o->speed > 0) {
        c->drive.mode = SR_DRIVE_SPEED_PD;
        c->drive.v_target = o->speed;
        c->drive.kp = o->kp;
        c->drive.kd = o->kd;
        c->drive.tau_min = -o->tau_max;
        c->drive.tau_max = o->tau_max;
    } else {
        c->drive.mode = SR_DRIVE_NONE;
        /* At rest the vehicle stands: the frame's X and the belt are held
         * (rigid-body motions; the snow's static friction holds them). */
        c->lock |= (1u << SR_Q_X) | (1u << SR_Q_PHI_B);
    }
}

sr_status sr_full_model_new(const sr_full_opts *o, sr_full_model **out, sr_error *err)
{
    *out = NULL;
    sr_full_model *fm = calloc(1, sizeof *fm);
    if (!fm)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "full model: out of memory");
    fm->opts = *o;
    sr_status s = o->vehicle ? sr_vehicle_load(o->vehicle, &fm->vehicle, err)
                             : sr_vehicle_load_default(&fm->vehicle, err);
    for (size_t k = 0; s == SR_OK && k < o->nsets; k++)
        s = sr_vehicle_apply_override(fm->vehicle, o->sets[k], err);
    if (s == SR_OK && !(o->speed >= 0))
        s = sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "speed %g m/s must be >= 0", o->speed);
    sr_sim *sim = NULL;
    if (s == SR_OK) {
        base_config(o, &fm->cfg);
        s = sr_sim_new(fm->vehicle, &fm->cfg, &sim, err);
    }
    if (s == SR_OK) {
        /* The PD controller's reference is X0 + v t with X0 = 0 for runs
         * driven by sr_sim_advance (sr_sim_run alone sets it from the initial
         * state), so put the frame CM at X = 0: solve once, then again with
         * the ski pivot moved by -X (flat ground: the same equilibrium). */
        s = sr_sim_equilibrium(sim, 0.0, o->speed, fm->y_eq, err);
        if (s == SR_OK && o->speed > 0)
            s = sr_sim_equilibrium(sim, -fm->y_eq[SR_Q_X], o->speed, fm->y_eq, err);
        if (s != SR_OK) {
            char buf[1200];
            sr_error_format(err, buf, sizeof buf);
            s = sr_error_set(err, s, sr_vehicle_file(fm->vehicle), -1, -1,
                             "no static equilibrium on flat ground: %s", buf);
        }
    }
    if (s == SR_OK) {
        /* An equilibrium below the snow strip is none (§3.3: the contact
         * model holds over the 0.3 m strip, cfg.max_penetration). */
        sr_sim_outputs so;
        if (sr_sim_outputs_at(sim, 0.0, fm->y_eq, &so) != SR_OK || !isfinite(so.pen_max))
            s = sr_error_set(err, SR_E_NUMERIC, sr_vehicle_file(fm->vehicle), -1, -1,
                             "no static equilibrium on flat ground: the model's outputs failed "
                             "at the solution");
        else if (so.pen_max > fm->cfg.max_penetration)
            s = sr_error_set(err, SR_E_RANGE, sr_vehicle_file(fm->vehicle), -1, -1,
                             "no static equilibrium on flat ground: the vehicle would sink %.3g m "
                             "into the snow, beyond the %.3g m strip of the contact model",
                             so.pen_max, fm->cfg.max_penetration);
    }
    sr_sim_free(sim);
    if (s != SR_OK) {
        sr_full_model_free(fm);
        return s;
    }
    snprintf(fm->name, sizeof fm->name, "%s (driver %s, %s)", sr_vehicle_name(fm->vehicle),
             o->driver_locked ? "locked" : "free", o->damped ? "damped" : "undamped");
    *out = fm;
    return SR_OK;
}

void sr_full_model_free(sr_full_model *fm)
{
    if (!fm)
        return;
    sr_vehicle_free(fm->vehicle);
    free(fm);
}

const char *sr_full_model_name(const sr_full_model *fm) { return fm->name; }

/* Steps inside the 1 ms pulse, as for the 2-DOF integrator. */
#define FULL_PULSE_STEPS 20
/* Largest step under a sine (s), and the fewest steps per period. */
#define FULL_SINE_HMAX 0.005
#define FULL_SINE_STEPS 20

/* Replace *sim by a fresh simulation object with step limit hmax (0: the
 * model's default, one output interval), continuing from the same state. */
static sr_status phase_sim(const sr_full_model *fm, sr_sim_config *cfg, double hmax,
                           sr_sim **sim, sr_error *err)
{
    sr_sim_free(*sim);
    *sim = NULL;
    cfg->hmax = hmax;
    return sr_sim_new(fm->vehicle, cfg, sim, err);
}

static sr_status full_simulate(void *ctx, const sr_modal_excitation *e, sr_modal_trace *tr,
                               sr_error *err)
{
    const sr_full_model *fm = ctx;
    sr_sim_config cfg = fm->cfg;
    cfg.ground.ctx = (void *)e;
    sr_sim *sim = NULL;
    /* Sine: the step may grow to 5 ms (the model's default limit is one
     * output interval, 2 ms), but stays below a twentieth of the period;
     * measured on the default vehicle: 25 % less time, H unchanged within
     * 0.2 % from 0.1 to 20 Hz. */
    double hmax = e->kind == SR_EXC_SINE ? fmin(FULL_SINE_HMAX, 1.0 / (FULL_SINE_STEPS * e->freq))
                                         : 0.0;
    sr_status s = phase_sim(fm, &cfg, hmax, &sim, err);
    double y[SR_SIM_NY];
    memcpy(y, fm->y_eq, sizeof y);
    double t = 0.0;
    /* Impulse: three phases, the middle one (the pulse) with the step held
     * below a twentieth of the pulse so the stepper cannot jump over it. */
    bool pulse = e->kind == SR_EXC_IMPULSE;
    double p0 = pulse ? e->t0 - 0.5 * e->width : INFINITY;
    double p1 = pulse ? e->t0 + 0.5 * e->width : INFINITY;
    int phase = 0;
    for (size_t k = 0; k < tr->n && s == SR_OK; k++) {
        double target = tr->t[k];
        while (s == SR_OK && phase < 2 && target > (phase == 0 ? p0 : p1)) {
            double edge = phase == 0 ? p0 : p1;
            if (t < edge)
                s = sr_sim_advance(sim, &t, edge, y, err);
            if (s == SR_OK)
                s = phase_sim(fm, &cfg, phase == 0 ? e->width / FULL_PULSE_STEPS : 0.0, &sim,
                              err);
            phase++;
        }
        if (s == SR_OK && target > t)
            s = sr_sim_advance(sim, &t, target, y, err);
        if (s != SR_OK)
            break;
        tr->zc[k] = y[SR_Q_Z] - fm->y_eq[SR_Q_Z];
        tr->phic[k] = y[SR_Q_PHI_C] - fm->y_eq[SR_Q_PHI_C];
        if (tr->azb) {
            sr_sim_outputs o;
            s = sr_sim_outputs_at(sim, t, y, &o);
            if (s != SR_OK) {
                s = sr_error_set(err, s, NULL, -1, -1, "model outputs failed at t = %g s", t);
                break;
            }
            tr->azb[k] = o.Azb;
        }
    }
    sr_sim_free(sim);
    return s;
}

void sr_full_model_system(sr_full_model *fm, sr_modal_system *sys)
{
    sys->name = fm->name;
    sys->has_driver = !fm->opts.driver_locked;
    sys->simulate = full_simulate;
    sys->ctx = fm;
}

/* ---- linearisation ---- */

static int cmp_freq(const void *a, const void *b)
{
    const sr_full_mode *x = a, *y = b;
    return (x->omega_n > y->omega_n) - (x->omega_n < y->omega_n);
}

/* Reduced state z = (q_free, dq_free); column j of the Jacobian J by
 * central differences of the full RHS about the equilibrium. */
static sr_status full_jacobian(sr_sim *sim, const sr_full_model *fm, const sr_full_modes *out, gsl_matrix *J,
                               sr_error *err)
{
    size_t nf = out->nfree, n = 2 * nf;
    for (size_t j = 0; j < n; j++) {
        int dof = out->free_dof[j % nf];
        int yi = j < nf ? dof : SR_SIM_V(dof);
        double h = SR_FULL_JAC_STEP * fmax(1.0, fabs(fm->y_eq[yi]));
        double yp[SR_SIM_NY], ym[SR_SIM_NY], fp[SR_SIM_NY], fmn[SR_SIM_NY];
        memcpy(yp, fm->y_eq, sizeof yp);
        memcpy(ym, fm->y_eq, sizeof ym);
        yp[yi] += h;
        ym[yi] -= h;
        if (sr_sim_rhs(sim, 0.0, yp, fp) != SR_OK || sr_sim_rhs(sim, 0.0, ym, fmn) != SR_OK)
            return sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1,
                                "linearisation: the equations of motion failed near equilibrium "
                                "(perturbing %s)", sr_sim_dof_name(dof));
        for (size_t i = 0; i < n; i++) {
            int di = out->free_dof[i % nf];
            int fi = i < nf ? di : SR_SIM_V(di);
            gsl_matrix_set(J, i, j, (fp[fi] - fmn[fi]) / (2.0 * h));
        }
    }
    return SR_OK;
}

/* Mode md from eigenvector column j: each free coordinate's complex
 * amplitude and its energy-like share, angles scaled by the sprung radius
 * of gyration k so that rad and m compare. */
static void mode_shares(sr_full_mode *md, const gsl_matrix_complex *evec, size_t j, const sr_full_modes *out,
                        double k)
{
    double tot = 0;
    for (size_t i = 0; i < out->nfree; i++) {
        gsl_complex c = gsl_matrix_complex_get(evec, i, j);
        int dof = out->free_dof[i];
        md->q[dof] = GSL_REAL(c) + I * GSL_IMAG(c);
        double scale = !strcmp(sr_sim_dof_unit(dof), "rad") ? k : 1.0;
        md->share[dof] = pow(cabs(md->q[dof]) * scale, 2);
        tot += md->share[dof];
    }
    for (int i = 0; i < SR_SIM_NQ; i++)
        md->share[i] = tot > 0 ? md->share[i] / tot : 0;
}

/* The three coordinates with the largest shares, largest first (-1: none). */
static void dominant_dofs(sr_full_mode *md)
{
    for (int r = 0; r < 3; r++) {
        md->dominant[r] = -1;
        double best = 0;
        for (int i = 0; i < SR_SIM_NQ; i++) {
            bool used = false;
            for (int u = 0; u < r; u++)
                used |= md->dominant[u] == i;
            if (!used && md->share[i] > best) {
                best = md->share[i];
                md->dominant[r] = i;
            }
        }
    }
}

/* Table 4.7's modes: the oscillatory modes with the largest frame bounce
 * and frame pitch share, and their shape ratio -Re(z conj(phi)) / abs(phi)^2. */
static void table_modes(sr_full_modes *out)
{
    size_t nm = out->n;
    out->bounce = out->pitch = -1;
    double bz = 0, bp = 0;
    for (size_t j = 0; j < nm; j++) {
        const sr_full_mode *md = &out->mode[j];
        if (!md->oscillatory)
            continue;
        if (md->share[SR_Q_Z] > bz) {
            bz = md->share[SR_Q_Z];
            out->bounce = (int)j;
        }
    }
    for (size_t j = 0; j < nm; j++) {
        const sr_full_mode *md = &out->mode[j];
        if (!md->oscillatory || (int)j == out->bounce)
            continue;
        if (md->share[SR_Q_PHI_C] > bp) {
            bp = md->share[SR_Q_PHI_C];
            out->pitch = (int)j;
        }
    }
    out->shape_bounce = out->shape_pitch = NAN;
    for (int r = 0; r < 2; r++) {
        int j = r == 0 ? out->bounce : out->pitch;
        if (j < 0)
            continue;
        const sr_full_mode *md = &out->mode[j];
        double complex z = md->q[SR_Q_Z], p = md->q[SR_Q_PHI_C];
        double shape = cabs(p) > 0 ? -creal(z * conj(p)) / (cabs(p) * cabs(p)) : INFINITY;
        if (r == 0)
            out->shape_bounce = shape;
        else
            out->shape_pitch = shape;
    }
}

sr_status sr_full_modes_solve(sr_full_model *fm, sr_full_modes *out, sr_error *err)
{
    memset(out, 0, sizeof *out);
    sr_sim_config cfg = fm->cfg;
    cfg.drive.mode = SR_DRIVE_NONE;
    sr_sim *sim = NULL;
    sr_status s = sr_sim_new(fm->vehicle, &cfg, &sim, err);
    if (s != SR_OK)
        return s;
    size_t nf = 0;
    for (int i = 0; i < SR_SIM_NQ; i++)
        if (!(cfg.lock & (1u << i)))
            out->free_dof[nf++] = i;
    out->nfree = nf;
    size_t n = 2 * nf;
    gsl_matrix *J = gsl_matrix_alloc(n, n);
    gsl_vector_complex *eval = gsl_vector_complex_alloc(n);
    gsl_matrix_complex *evec = gsl_matrix_complex_alloc(n, n);
    gsl_eigen_nonsymmv_workspace *w = gsl_eigen_nonsymmv_alloc(n);
    if (!J || !eval || !evec || !w) {
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "linearisation: out of memory");
        goto done;
    }
    if ((s = full_jacobian(sim, fm, out, J, err)))
        goto done;
    gsl_eigen_nonsymmv_params(1, w);   /* balance: the state mixes m, rad, m/s */
    if (gsl_eigen_nonsymmv(J, eval, evec, w) != GSL_SUCCESS) {
        s = sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1,
                         "linearisation: the eigensolver did not converge");
        goto done;
    }
    sr_vehicle_summary vs;
    sr_vehicle_summarise(fm->vehicle, &vs);
    double k = sqrt(vs.inertia_sprung / vs.mass_sprung);
    out->k_gyration = k;
    size_t nm = 0;
    for (size_t j = 0; j < n; j++) {
        gsl_complex l = gsl_vector_complex_get(eval, j);
        double re = GSL_REAL(l), im = GSL_IMAG(l);
        if (im < 0)
            continue;   /* keep one of each conjugate pair */
        sr_full_mode *md = &out->mode[nm++];
        md->lambda = re + I * im;
        md->omega_n = hypot(re, im);
        md->freq = md->omega_n / (2.0 * M_PI);
        md->zeta = md->omega_n > 0 ? -re / md->omega_n : 0.0;
        md->oscillatory = im > 0;
        mode_shares(md, evec, j, out, k);
        dominant_dofs(md);
    }
    out->n = nm;
    qsort(out->mode, nm, sizeof out->mode[0], cmp_freq);
    table_modes(out);
done:
    gsl_eigen_nonsymmv_free(w);
    gsl_matrix_complex_free(evec);
    gsl_vector_complex_free(eval);
    gsl_matrix_free(J);
    sr_sim_free(sim);
    return s;
}

size_t sr_full_model_stops_engaged(const sr_full_model *fm, char *names, size_t len)
{
    return sr_vehicle_stops_engaged(fm->vehicle, fm->y_eq, names, len);
}
