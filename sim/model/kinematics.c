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
        /* each pair once, written to both halves (the products commute
         * exactly, so both halves are what the full loop wrote) */
        for (int a = 0; a < nc; a++) {
            for (int c = a; c < nc; c++) {
                double mac = m * (J[a][0] * J[c][0] + J[a][1] * J[c][1]);
                M[col[a] * SR_SIM_NQ + col[c]] += mac;
                if (c != a)
                    M[col[c] * SR_SIM_NQ + col[a]] += mac;
            }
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

/* L L^T with the reciprocals of the diagonal kept, so that the
 * substitutions multiply instead of divide (n <= SR_SIM_NQ). Inline so that
 * the RHS's call with n = SR_SIM_NQ gets loops of known length (unrolled
 * by the compiler, the same operations in the same order). */
static inline bool chol_solve_n(double *A, double *b, const int n)
{
    double inv[SR_SIM_NQ];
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

bool sr_chol_solve(double *A, double *b, int n)
{
    if (n == SR_SIM_NQ)
        return chol_solve_n(A, b, SR_SIM_NQ);
    if (n > SR_SIM_NQ)
        return false;
    return chol_solve_n(A, b, n);
}
