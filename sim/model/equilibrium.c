/* equilibrium.c — static equilibrium by Newton's method (GSL multiroot,
 * discrete Newton with a hybrid fallback): on the load-cell rig of §4.2
 * (sr_vehicle_static) and on the ground for the initial conditions of a run
 * (the IC analysis of §5.2, sr_sim_equilibrium). */
#include <math.h>
#include <string.h>
#include <gsl/gsl_multiroots.h>
#include "sim_internal.h"

static const sr_seed_static seed = {
    /* Table 4.2: FR, FL, centre front wheels, rear pivot arm (N) */
    {592.5, 592.5, 1360.9, 887.0},
    {572.1, 607.4, 1390.0, 837.8},
    3432.9, 3407.3,
    /* Table 4.1: Dlr, Dll, Dcs, Dp (m) */
    {0.0386, 0.0381, 0.0247, 0.0011},
    {0.035, 0.035, 0.0283, 0.00098},
    {0.1769, 0.1769, 0.090, 0.0488},
};

const sr_seed_static *sr_seed_static_tables(void) { return &seed; }

typedef struct eq_ctx {
    sr_sim *s;
    double y[SR_SIM_NY];      /* full state; free coordinates overwritten */
    int idx[SR_SIM_NQ];
    int n;
} eq_ctx;

static int eq_f(const gsl_vector *x, void *params, gsl_vector *f)
{
    eq_ctx *c = params;
    for (int i = 0; i < c->n; i++)
        c->y[c->idx[i]] = gsl_vector_get(x, (size_t)i);
    sr_kstate k;
    sr_kstate_set(&k, c->y);
    double Q[SR_SIM_NQ];
    sr_forces(c->s, 0.0, &k, Q, NULL);
    for (int i = 0; i < c->n; i++) {
        double r = Q[c->idx[i]];
        if (!isfinite(r))
            return GSL_EBADFUNC;
        gsl_vector_set(f, (size_t)i, r);
    }
    return GSL_SUCCESS;
}

/* Solve Q(q) = 0 for the coordinates listed in c->idx, from c->y. */
static sr_status newton(eq_ctx *c, int *iters, double *resid, sr_error *err)
{
    const gsl_multiroot_fsolver_type *types[2] = {gsl_multiroot_fsolver_dnewton,
                                                   gsl_multiroot_fsolver_hybrids};
    double y0[SR_SIM_NY];
    memcpy(y0, c->y, sizeof y0);
    for (int pass = 0; pass < 2; pass++) {
        memcpy(c->y, y0, sizeof y0);
        gsl_multiroot_function F = {eq_f, (size_t)c->n, c};
        gsl_vector *x = gsl_vector_alloc((size_t)c->n);
        gsl_multiroot_fsolver *sv = gsl_multiroot_fsolver_alloc(types[pass], (size_t)c->n);
        if (!x || !sv) {
            gsl_vector_free(x);
            gsl_multiroot_fsolver_free(sv);
            return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
        }
        for (int i = 0; i < c->n; i++)
            gsl_vector_set(x, (size_t)i, c->y[c->idx[i]]);
        int st = gsl_multiroot_fsolver_set(sv, &F, x);
        int it = 0;
        /* 1e-6 N of residual force: far below any load of interest */
        while (st == GSL_SUCCESS && it < 200) {
            it++;
            st = gsl_multiroot_fsolver_iterate(sv);
            if (st)
                break;
            if (gsl_multiroot_test_residual(sv->f, 1e-6) == GSL_SUCCESS)
                break;
        }
        double r = 0;
        for (int i = 0; i < c->n; i++)
            r = fmax(r, fabs(gsl_vector_get(sv->f, (size_t)i)));
        bool ok = st == GSL_SUCCESS && r < 1e-3;
        /* A root with the frame turned over or a joint wound up is a
         * spurious one (undamped Newton can jump there from a rough-trail
         * start): reject it and let the trust-region solver try. */
        for (int i = 0; i < c->n && ok; i++) {
            int q = c->idx[i];
            double xi = gsl_vector_get(sv->x, (size_t)i), x0 = y0[q];
            if ((q == SR_Q_PHI_C || q == SR_Q_PHI_S || q == SR_Q_PHI_R) && fabs(xi - x0) > 0.5)
                ok = false;
            if ((q == SR_Q_Z || q == SR_Q_DL || q == SR_Q_DR || q == SR_Q_DS) && fabs(xi - x0) > 0.5)
                ok = false;
        }
        /* keep the last iterate (also on failure: the caller diagnoses it) */
        for (int i = 0; i < c->n; i++)
            c->y[c->idx[i]] = gsl_vector_get(sv->x, (size_t)i);
        gsl_vector_free(x);
        gsl_multiroot_fsolver_free(sv);
        if (ok) {
            *iters = it;
            *resid = r;
            return SR_OK;
        }
    }
    return sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1,
                        "static equilibrium: Newton did not converge (check the stiffnesses and preloads)");
}

/* The coordinates of a static solve: all but X and phi_b (no horizontal
 * support, no axle torque), and not the locked ones. */
static void free_coords(const sr_sim *s, eq_ctx *c)
{
    static const int order[7] = {SR_Q_Z, SR_Q_PHI_C, SR_Q_DL, SR_Q_PHI_S, SR_Q_DR, SR_Q_PHI_R, SR_Q_DS};
    c->n = 0;
    for (int i = 0; i < 7; i++)
        if (!(s->cfg.lock & (1u << order[i])))
            c->idx[c->n++] = order[i];
}

/* A starting pose: typical static travels, frame height putting the front
 * load cell point at z0. */
static void initial_guess(const sr_sim *s, double *y, double x_pivot, double z0)
{
    memset(y, 0, sizeof(double) * SR_SIM_NY);
    const sr_derived *d = &s->v.d;
    y[SR_Q_DL] = 0.04 / s->v.p.front.motion_ratio;
    y[SR_Q_DR] = 0.03;
    y[SR_Q_DS] = 0.05;
    y[SR_Q_X] = x_pivot + d->frame_ref[0];
    sr_kstate k;
    sr_kstate_set(&k, y);
    sr_ppt pt;
    sr_point_eval(&k, &d->cell_front, &pt);
    y[SR_Q_Z] = z0 - pt.r[1];
}

sr_status sr_vehicle_static(const sr_vehicle *v, sr_static_result *out, sr_error *err)
{
    memset(out, 0, sizeof *out);
    sr_sim_config cfg;
    sr_sim_config_init(&cfg);
    cfg.off = SR_OFF_DAMPING | SR_OFF_FRICTION | SR_OFF_TRACTION | SR_OFF_AERO;
    sr_sim *s;
    sr_status st = sr_sim_new(v, &cfg, &s, err);
    if (st)
        return st;
    s->rig = true;
    eq_ctx c = {.s = s};
    free_coords(s, &c);
    initial_guess(s, c.y, 0.0, 0.0);
    st = newton(&c, &out->iterations, &out->residual, err);
    if (!st) {
        sr_kstate k;
        sr_kstate_set(&k, c.y);
        double Q[SR_SIM_NQ];
        sr_forces_out fo;
        memset(&fo, 0, sizeof fo);
        sr_forces(s, 0.0, &k, Q, &fo);
        memcpy(out->q, c.y, sizeof out->q);
        double ski = s->rig_F[0] + s->rig_F[1];
        out->load_front_right = out->load_front_left = 0.5 * ski;
        out->load_centre = s->rig_F[2];
        out->load_rear = s->rig_F[3];
        out->load_total = ski + s->rig_F[2] + s->rig_F[3];
        out->d_front_right = out->d_front_left = fo.Dl;
        out->d_centre = fo.Dcs;
        out->d_rear_pivot = fo.Dp;
        /* system CM behind the ski pivot, in the equilibrium pose */
        double mx = 0, m = 0;
        sr_ppt pt;
        for (int b = 0; b < SR_NBODY; b++) {
            sr_point_eval(&k, &s->v.d.body[b].at, &pt);
            mx += s->v.d.body[b].m * pt.r[0];
            m += s->v.d.body[b].m;
        }
        sr_pdef piv = s->v.d.cell_ski;
        piv.c[0] = piv.c[1] = 0;
        sr_point_eval(&k, &piv, &pt);
        out->a_system = pt.r[0] - mx / m;
    }
    sr_sim_free(s);
    return st;
}

sr_status sr_sim_equilibrium(sr_sim *s, double x_pivot, double v0, double y[SR_SIM_NY], sr_error *err)
{
    /* velocity-dependent forces off, no drive, rest */
    sr_sim_config saved = s->cfg;
    s->cfg.off |= SR_OFF_DAMPING | SR_OFF_FRICTION | SR_OFF_TRACTION | SR_OFF_AERO;
    s->cfg.drive.mode = SR_DRIVE_NONE;
    s->cfg.drive.brake_torque = 0;
    eq_ctx c = {.s = s};
    free_coords(s, &c);
    /* start from the rig equilibrium, lowered into the snow at the local
     * ground height */
    sr_static_result rs;
    sr_status st = sr_vehicle_static(&s->v, &rs, err);
    if (st) {
        s->cfg = saved;
        return st;
    }
    memset(c.y, 0, sizeof c.y);
    memcpy(c.y, rs.q, sizeof rs.q);
    c.y[SR_Q_X] = x_pivot + (rs.q[SR_Q_X] - 0.0);
    /* Homotopy from level snow at the mean height under the track to the
     * real profile (lambda 0 -> 1): Newton alone can stall when contact
     * points switch on and off between iterations on a rough trail. */
    double zx, zt, zm = 0.0;
    int nm = 0;
    for (double x = x_pivot + s->v.p.rail_x_rear; x <= x_pivot + s->v.p.ski_x_front; x += 0.05, nm++)
        zm += sr_ground_eval(s, SR_GROUND_RAIL, x, 0.0, &zx, &zt);
    zm /= nm > 0 ? nm : 1;
    s->g_mean = zm;
    /* snow sinkage of §3.3, roughly */
    c.y[SR_Q_Z] += zm - 0.5 * (s->v.p.rail_sinkage + s->v.p.ski_sinkage);
    int it = 0;
    double r = 0;
    /* 8 homotopy steps; 40 when that fails */
    st = SR_OK;
    bool has_profile = s->cfg.ground.profile != NULL;
    double y_start[SR_SIM_NY];
    memcpy(y_start, c.y, sizeof y_start);
    for (int pass = 0; pass < 2; pass++) {
        int nl = !has_profile ? 1 : pass == 0 ? 8 : 40;
        memcpy(c.y, y_start, sizeof y_start);
        st = SR_OK;
        for (int i = 0; i < nl && !st; i++) {
            s->g_lambda = nl == 1 ? 1.0 : (double)i / (nl - 1);
            st = newton(&c, &it, &r, err);
        }
        if (!st || !has_profile)
            break;
    }
    s->g_lambda = 1.0;
    /* an equilibrium deeper than the snow strip (or a Newton lost there) is
     * no equilibrium of this model (§3.3: 0.3 m strips) */
    {
        sr_kstate k;
        sr_kstate_set(&k, c.y);
        double Q[SR_SIM_NQ];
        sr_forces_out fo;
        memset(&fo, 0, sizeof fo);
        sr_forces(s, 0.0, &k, Q, &fo);
        bool finite = true;
        for (int i = 0; i < SR_SIM_NQ; i++)
            finite = finite && isfinite(c.y[i]);
        if (!finite || fo.pen_max > saved.max_penetration) {
            s->cfg = saved;
            return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                                "no static equilibrium on the snow: the vehicle sinks %.3g m, beyond the "
                                "%.2f m snow strip (contact stiffness too low for its weight?)",
                                fo.pen_max, saved.max_penetration);
        }
    }
    s->cfg = saved;
    if (st)
        return st;
    memcpy(y, c.y, sizeof(double) * SR_SIM_NY);
    for (int i = 0; i < SR_SIM_NQ; i++)
        y[SR_SIM_NQ + i] = 0.0;
    /* forward speed along the frame axis, belt at zero slip */
    if (!(s->cfg.lock & (1u << SR_Q_X)))
        y[SR_SIM_V(SR_Q_X)] = v0;
    if (!(s->cfg.lock & (1u << SR_Q_PHI_B)))
        y[SR_SIM_V(SR_Q_PHI_B)] = v0 / s->v.d.r_eff;
    return SR_OK;
}
