/* modal_pb2_ode.c — the 2-DOF pitch-bounce model of eq. 4.1 in the time
 * domain, shaken from below: the reference system on which the impulse and
 * sine procedures are verified against linear theory (issue 7, seed Table
 * 4.8 "2-DOF model simulated in ADAMS").
 *
 * State y = (Z, phi_c, dZ/dt, dphi_c/dt) measured from static equilibrium
 * (the model is linear, so gravity and the static deflections cancel).
 * MODEL.md signs: Z up, phi_c nose-down +; the ski contact is a ahead of the
 * CM at height Z - a phi_c, the rail contact b = d - a behind at Z + b phi_c.
 * Contact forces (up, on the body) F = K (z_g - z_p) + C (dz_g - dz_p);
 *   m Z''   = F_f + F_r,     I phi_c'' = -a F_f + b F_r. */
#include "snowride/modal.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>

typedef struct {
    const sr_pb2_params *p;
    const sr_modal_excitation *e;
} pb2_rhs_ctx;

static int pb2_rhs(double t, const double y[], double f[], void *params)
{
    const pb2_rhs_ctx *c = params;
    const sr_pb2_params *p = c->p;
    double b = p->d - p->a;
    double zf, zfd, zr, zrd;
    sr_modal_ground(c->e, t, 0, &zf, &zfd, NULL);
    sr_modal_ground(c->e, t, 1, &zr, &zrd, NULL);
    double pf = y[0] - p->a * y[1], pfd = y[2] - p->a * y[3];
    double pr = y[0] + b * y[1], prd = y[2] + b * y[3];
    double ff = p->kf * (zf - pf) + p->cf * (zfd - pfd);
    double fr = p->kr * (zr - pr) + p->cr * (zrd - prd);
    f[0] = y[2];
    f[1] = y[3];
    f[2] = (ff + fr) / p->m;
    f[3] = (-p->a * ff + b * fr) / p->i;
    return GSL_SUCCESS;
}

/* Error control: absolute 1e-12 m (0.005 % of the smallest 0.2 mm input),
 * relative 1e-10 — far below the FRF and rms accuracies checked. */
#define PB2_EPS_ABS 1e-12
#define PB2_EPS_REL 1e-10
/* Steps inside the 1 ms pulse: at most a twentieth of it, so the stepper
 * cannot jump over the input. */
#define PB2_PULSE_STEPS 20
/* Outside the pulse: no step limit beyond the error control. */
#define PB2_HMAX_FREE 1e300

static sr_status pb2_simulate(void *ctx, const sr_modal_excitation *e, sr_modal_trace *tr,
                              sr_error *err)
{
    const sr_pb2_params *p = ctx;
    pb2_rhs_ctx rc = {p, e};
    gsl_odeiv2_system sys = {pb2_rhs, NULL, 4, &rc};
    double h0 = 1e-4;
    gsl_odeiv2_driver *d =
        gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, h0, PB2_EPS_ABS, PB2_EPS_REL);
    if (!d)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "2-DOF integrator: out of memory");
    double y[4] = {0, 0, 0, 0};
    double t = 0.0;
    double p0 = INFINITY, p1 = -INFINITY;
    if (e->kind == SR_EXC_IMPULSE) {
        p0 = e->t0 - 0.5 * e->width;
        p1 = e->t0 + 0.5 * e->width;
    }
    sr_status st = SR_OK;
    bool in_pulse = false;
    for (size_t k = 0; k < tr->n && st == SR_OK; k++) {
        double target = tr->t[k];
        /* Cross the pulse in small pieces, the step held below a
         * twentieth of it (reset first: GSL requires h <= hmax). */
        while (t < target && t < p1 && target > p0) {
            double hp = e->width / PB2_PULSE_STEPS;
            double stop = t < p0 ? p0 : fmin(p1, t + hp);
            if (stop > target)
                stop = target;
            if (t >= p0 && !in_pulse) {
                gsl_odeiv2_driver_reset_hstart(d, hp);
                gsl_odeiv2_driver_set_hmax(d, hp);
                in_pulse = true;
            }
            int rc2 = gsl_odeiv2_driver_apply(d, &t, stop, y);
            if (rc2 != GSL_SUCCESS) {
                st = sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1,
                                  "2-DOF integrator failed at t = %g s (%s)", t,
                                  gsl_strerror(rc2));
                break;
            }
            if (t >= p1 && in_pulse) {
                gsl_odeiv2_driver_set_hmax(d, PB2_HMAX_FREE);
                in_pulse = false;
            }
        }
        if (st != SR_OK)
            break;
        if (t < target) {
            int rc2 = gsl_odeiv2_driver_apply(d, &t, target, y);
            if (rc2 != GSL_SUCCESS) {
                st = sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1,
                                  "2-DOF integrator failed at t = %g s (%s)", t,
                                  gsl_strerror(rc2));
                break;
            }
        }
        if (!isfinite(y[0]) || !isfinite(y[1])) {
            st = sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1,
                              "2-DOF integrator diverged at t = %g s (Z = %g, phi = %g)", t, y[0],
                              y[1]);
            break;
        }
        tr->zc[k] = y[0];
        tr->phic[k] = y[1];
        if (tr->azb) {
            /* No driver in eq. 4.1: the frame CM acceleration stands in. */
            double f[4];
            pb2_rhs(t, y, f, &rc);
            tr->azb[k] = f[2];
        }
    }
    gsl_odeiv2_driver_free(d);
    return st;
}

sr_status sr_pb2_system(const sr_pb2_params *p, sr_modal_system *sys, sr_error *err)
{
    sr_status s = sr_pb2_check(p, err);
    if (s != SR_OK)
        return s;
    sys->name = "2-DOF pitch-bounce model (eq. 4.1)";
    sys->has_driver = false;
    sys->simulate = pb2_simulate;
    sys->ctx = (void *)p;
    return SR_OK;
}
