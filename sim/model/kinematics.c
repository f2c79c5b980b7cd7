/* kinematics.c — positions, velocities and Jacobians of body points as
 * functions of q, the mass matrix M(q) = sum m J^T J + I a a^T and the
 * velocity-product vector h = sum m J^T (Jdot qdot) (docs/sim/model.md §2).
 *
 * A point is r = (X, Z) + R(phi_c) (p0 + q_s e) + R(phi_c + q_r) c with
 * R(t) (a, b) = (a cos t + b sin t, -a sin t + b cos t): pitch positive
 * nose-down (MODEL.md). dR/dt v = R v_perp with v_perp = (b, -a), and
 * d2R/dt2 v = -R v, so with qdot fixed the acceleration is
 * Jdot qdot = -R(phi_c) p phic^2 + 2 R(phi_c) e_perp qs_dot phic_dot
 *             - R(phi_c + q_r) c (phic_dot + qr_dot)^2. */
#include <math.h>
#include <string.h>
#include "sim_internal.h"

static const char *const dof_names[SR_SIM_NQ] = {"X", "Z", "phi_c", "D_l", "phi_s",
                                                 "D_r", "phi_r", "phi_b", "D_s"};

const char *sr_sim_dof_name(int i) { return i >= 0 && i < SR_SIM_NQ ? dof_names[i] : NULL; }

const char *sr_sim_dof_unit(int i)
{
    if (i < 0 || i >= SR_SIM_NQ)
        return NULL;
    return (i == SR_Q_PHI_C || i == SR_Q_PHI_S || i == SR_Q_PHI_R || i == SR_Q_PHI_B) ? "rad" : "m";
}

int sr_sim_dof_index(const char *name)
{
    for (int i = 0; i < SR_SIM_NQ; i++)
        if (!strcmp(name, dof_names[i]))
            return i;
    return -1;
}

void sr_kstate_set(sr_kstate *k, const double *y)
{
    memcpy(k->q, y, sizeof k->q);
    memcpy(k->qd, y + SR_SIM_NQ, sizeof k->qd);
    k->cphi = cos(k->q[SR_Q_PHI_C]);
    k->sphi = sin(k->q[SR_Q_PHI_C]);
    for (int i = 0; i < SR_SIM_NQ; i++) {
        k->crot[i] = 0;
        k->srot[i] = 0;
    }
    double ts = k->q[SR_Q_PHI_C] + k->q[SR_Q_PHI_S], tr = k->q[SR_Q_PHI_C] + k->q[SR_Q_PHI_R];
    k->crot[SR_Q_PHI_S] = cos(ts);
    k->srot[SR_Q_PHI_S] = sin(ts);
    k->crot[SR_Q_PHI_R] = cos(tr);
    k->srot[SR_Q_PHI_R] = sin(tr);
}

static inline void rot(double c, double s, const double v[2], double out[2])
{
    out[0] = v[0] * c + v[1] * s;
    out[1] = -v[0] * s + v[1] * c;
}

void sr_point_eval(const sr_kstate *k, const sr_pdef *d, sr_ppt *o)
{
    double p[2] = {d->p0[0], d->p0[1]};
    double qs = 0, qsd = 0;
    if (d->slide >= 0) {
        qs = k->q[d->slide];
        qsd = k->qd[d->slide];
        p[0] += qs * d->e[0];
        p[1] += qs * d->e[1];
    }
    double Rp[2], Rpp[2], pperp[2] = {p[1], -p[0]};
    rot(k->cphi, k->sphi, p, Rp);
    rot(k->cphi, k->sphi, pperp, Rpp);
    double phid = k->qd[SR_Q_PHI_C];
    o->slide = d->slide;
    o->rot = d->rot;
    o->r[0] = k->q[SR_Q_X] + Rp[0];
    o->r[1] = k->q[SR_Q_Z] + Rp[1];
    o->d_phi[0] = Rpp[0];
    o->d_phi[1] = Rpp[1];
    o->acc_vp[0] = -Rp[0] * phid * phid;
    o->acc_vp[1] = -Rp[1] * phid * phid;
    if (d->slide >= 0) {
        double eperp[2] = {d->e[1], -d->e[0]}, Re[2], Rep[2];
        rot(k->cphi, k->sphi, d->e, Re);
        rot(k->cphi, k->sphi, eperp, Rep);
        o->d_slide[0] = Re[0];
        o->d_slide[1] = Re[1];
        o->acc_vp[0] += 2.0 * Rep[0] * qsd * phid;
        o->acc_vp[1] += 2.0 * Rep[1] * qsd * phid;
    } else {
        o->d_slide[0] = o->d_slide[1] = 0;
    }
    o->d_rot[0] = o->d_rot[1] = 0;
    if (d->rot >= 0) {
        double cc = k->crot[d->rot], ss = k->srot[d->rot];
        double Rc[2], Rcp[2], cperp[2] = {d->c[1], -d->c[0]};
        rot(cc, ss, d->c, Rc);
        rot(cc, ss, cperp, Rcp);
        double w = phid + k->qd[d->rot];
        o->r[0] += Rc[0];
        o->r[1] += Rc[1];
        o->d_phi[0] += Rcp[0];
        o->d_phi[1] += Rcp[1];
        o->d_rot[0] = Rcp[0];
        o->d_rot[1] = Rcp[1];
        o->acc_vp[0] -= Rc[0] * w * w;
        o->acc_vp[1] -= Rc[1] * w * w;
    }
    o->v[0] = k->qd[SR_Q_X] + o->d_phi[0] * phid;
    o->v[1] = k->qd[SR_Q_Z] + o->d_phi[1] * phid;
    if (d->slide >= 0) {
        o->v[0] += o->d_slide[0] * qsd;
        o->v[1] += o->d_slide[1] * qsd;
    }
    if (d->rot >= 0) {
        o->v[0] += o->d_rot[0] * k->qd[d->rot];
        o->v[1] += o->d_rot[1] * k->qd[d->rot];
    }
}

void sr_mass_matrix(const sr_vehicle *v, const sr_kstate *k, double *M, double *h, double *Qg)
{
    memset(M, 0, sizeof(double) * SR_SIM_NQ * SR_SIM_NQ);
    memset(h, 0, sizeof(double) * SR_SIM_NQ);
    for (int b = 0; b < SR_NBODY; b++) {
        const sr_body *body = &v->d.body[b];
        sr_ppt pt;
        sr_point_eval(k, &body->at, &pt);
        /* non-zero Jacobian columns of the CM */
        int col[5];
        double J[5][2];
        int nc = 0;
        col[nc] = SR_Q_X; J[nc][0] = 1; J[nc][1] = 0; nc++;
        col[nc] = SR_Q_Z; J[nc][0] = 0; J[nc][1] = 1; nc++;
        col[nc] = SR_Q_PHI_C; J[nc][0] = pt.d_phi[0]; J[nc][1] = pt.d_phi[1]; nc++;
        if (pt.slide >= 0) { col[nc] = pt.slide; J[nc][0] = pt.d_slide[0]; J[nc][1] = pt.d_slide[1]; nc++; }
        if (pt.rot >= 0) { col[nc] = pt.rot; J[nc][0] = pt.d_rot[0]; J[nc][1] = pt.d_rot[1]; nc++; }
        double m = body->m;
        /* gravity on the CM, Q += J^T (0, -m g), while the Jacobian is at hand */
        if (Qg)
            for (int a = 0; a < nc; a++)
                Qg[col[a]] -= m * v->p.gravity * J[a][1];
        for (int a = 0; a < nc; a++) {
            for (int c = 0; c < nc; c++)
                M[col[a] * SR_SIM_NQ + col[c]] += m * (J[a][0] * J[c][0] + J[a][1] * J[c][1]);
            h[col[a]] += m * (J[a][0] * pt.acc_vp[0] + J[a][1] * pt.acc_vp[1]);
        }
        /* rotation: omega = phic_dot (+ q_rot dot) */
        double I = body->I;
        M[SR_Q_PHI_C * SR_SIM_NQ + SR_Q_PHI_C] += I;
        if (body->at.rot >= 0) {
            int r = body->at.rot;
            M[SR_Q_PHI_C * SR_SIM_NQ + r] += I;
            M[r * SR_SIM_NQ + SR_Q_PHI_C] += I;
            M[r * SR_SIM_NQ + r] += I;
        }
    }
    /* drive axle, belt and wheels: one rotor at angle phi_c + phi_b (eq. 3.4) */
    double Id = v->d.I_drive;
    M[SR_Q_PHI_C * SR_SIM_NQ + SR_Q_PHI_C] += Id;
    M[SR_Q_PHI_C * SR_SIM_NQ + SR_Q_PHI_B] += Id;
    M[SR_Q_PHI_B * SR_SIM_NQ + SR_Q_PHI_C] += Id;
    M[SR_Q_PHI_B * SR_SIM_NQ + SR_Q_PHI_B] += Id;
}

bool sr_chol_solve(double *A, double *b, int n)
{
    /* L L^T with the reciprocals of the diagonal kept, so that the
     * substitutions multiply instead of divide (n <= SR_SIM_NQ) */
    double inv[SR_SIM_NQ];
    if (n > SR_SIM_NQ)
        return false;
    for (int j = 0; j < n; j++) {
        double s = A[j * n + j];
        for (int k = 0; k < j; k++)
            s -= A[j * n + k] * A[j * n + k];
        if (!(s > 0))
            return false;
        double d = sqrt(s);
        inv[j] = 1.0 / d;
        A[j * n + j] = d;
        for (int i = j + 1; i < n; i++) {
            double t = A[i * n + j];
            for (int k = 0; k < j; k++)
                t -= A[i * n + k] * A[j * n + k];
            A[i * n + j] = t * inv[j];
        }
    }
    for (int i = 0; i < n; i++) {
        double t = b[i];
        for (int k = 0; k < i; k++)
            t -= A[i * n + k] * b[k];
        b[i] = t * inv[i];
    }
    for (int i = n - 1; i >= 0; i--) {
        double t = b[i];
        for (int k = i + 1; k < n; k++)
            t -= A[k * n + i] * b[k];
        b[i] = t * inv[i];
    }
    return true;
}
