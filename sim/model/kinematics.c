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

/* One body's share: M += m J^T J + I a a^T, h += m J^T (Jdot qdot) and
 * gravity, with J = [e_x e_z | the columns of phi_c, slide, rot]. The
 * translation columns are unit vectors, so their products are m, m J_c and
 * m acc themselves (what m (1 J_c0 + 0 J_c1) rounds to); the rest pair by
 * pair, each written to both halves (the products commute exactly). */
static inline void body_mass(const sr_vehicle *v, const sr_body *body, const sr_kstate *k, double *M, double *h,
                             double *Qg)
{
    enum { N = SR_SIM_NQ };
    sr_ppt pt;
    sr_point_eval(k, &body->at, &pt);
    int col[3], nc = 0;
    double J[3][2];
    col[nc] = SR_Q_PHI_C; J[nc][0] = pt.d_phi[0]; J[nc][1] = pt.d_phi[1]; nc++;
    if (pt.slide >= 0) { col[nc] = pt.slide; J[nc][0] = pt.d_slide[0]; J[nc][1] = pt.d_slide[1]; nc++; }
    if (pt.rot >= 0) { col[nc] = pt.rot; J[nc][0] = pt.d_rot[0]; J[nc][1] = pt.d_rot[1]; nc++; }
    double m = body->m;
    /* gravity on the CM, Q += J^T (0, -m g), while the Jacobian is at hand */
    if (Qg) {
        double mg = m * v->p.gravity;
        Qg[SR_Q_Z] -= mg;
        for (int a = 0; a < nc; a++)
            Qg[col[a]] -= mg * J[a][1];
    }
    M[SR_Q_X * N + SR_Q_X] += m;
    M[SR_Q_Z * N + SR_Q_Z] += m;
    h[SR_Q_X] += m * pt.acc_vp[0];
    h[SR_Q_Z] += m * pt.acc_vp[1];
    for (int a = 0; a < nc; a++) {
        int ca = col[a];
        double mx = m * J[a][0], mz = m * J[a][1];
        M[SR_Q_X * N + ca] += mx;
        M[ca * N + SR_Q_X] += mx;
        M[SR_Q_Z * N + ca] += mz;
        M[ca * N + SR_Q_Z] += mz;
        for (int c = a; c < nc; c++) {
            double mac = m * (J[a][0] * J[c][0] + J[a][1] * J[c][1]);
            M[ca * N + col[c]] += mac;
            if (c != a)
                M[col[c] * N + ca] += mac;
        }
        h[ca] += m * (J[a][0] * pt.acc_vp[0] + J[a][1] * pt.acc_vp[1]);
    }
    /* rotation: omega = phic_dot (+ q_rot dot) */
    double I = body->I;
    M[SR_Q_PHI_C * N + SR_Q_PHI_C] += I;
    if (body->at.rot >= 0) {
        int r = body->at.rot;
        M[SR_Q_PHI_C * N + r] += I;
        M[r * N + SR_Q_PHI_C] += I;
        M[r * N + r] += I;
    }
}

void sr_mass_matrix(const sr_vehicle *v, const sr_kstate *k, double *M, double *h, double *Qg)
{
    memset(M, 0, sizeof(double) * SR_SIM_NQ * SR_SIM_NQ);
    memset(h, 0, sizeof(double) * SR_SIM_NQ);
    for (int b = 0; b < SR_NBODY; b++)
        body_mass(v, &v->d.body[b], k, M, h, Qg);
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

/* Blocks of the coordinates after X, Z, phi_c: a body joins its slider and
 * its rotation (union of the two); a block of more than two, or a body
 * carried on a frame coordinate, leaves nblock 0 (dense solve). */
void sr_mass_blocks(const sr_vehicle *v, sr_mblocks *mb)
{
    const int NF = 3; /* X, Z, phi_c; the rotor's phi_b couples to phi_c only */
    int grp[SR_SIM_NQ];
    for (int i = 0; i < SR_SIM_NQ; i++)
        grp[i] = i;
    memset(mb, 0, sizeof *mb);
    for (int b = 0; b < SR_NBODY; b++) {
        int sl = v->d.body[b].at.slide, ro = v->d.body[b].at.rot;
        if ((sl >= 0 && sl < NF) || (ro >= 0 && ro < NF))
            return;
        if (sl >= 0 && ro >= 0) {
            int gs = grp[sl], gr = grp[ro];
            for (int i = 0; i < SR_SIM_NQ; i++)
                if (grp[i] == gr)
                    grp[i] = gs;
        }
    }
    int n = 0;
    for (int g = NF; g < SR_SIM_NQ; g++) {
        int sz = 0;
        for (int i = NF; i < SR_SIM_NQ; i++)
            if (grp[i] == g) {
                if (sz == 2)
                    return;
                mb->idx[n][sz++] = i;
            }
        if (sz)
            mb->size[n++] = sz;
    }
    mb->nblock = n;
}

/* One block's LDL^T factor (l10 and the reciprocal pivots id = 1/d; no
 * square roots, whose latency the RHS would wait for), W = L^-1 M[I, frame]
 * and w = L^-1 b[I]. */
typedef struct mblock_fac {
    double l10, id[2];
    double W[2][3], w[2];
} mblock_fac;

static bool block_factor(const double *M, const double *b, const int *I, int sz, mblock_fac *f)
{
    enum { N = SR_SIM_NQ };
    int i0 = I[0];
    double d0 = M[i0 * N + i0];
    if (!(d0 > 0))
        return false;
    f->id[0] = 1.0 / d0;
    for (int a = 0; a < 3; a++)
        f->W[0][a] = M[i0 * N + a];
    f->w[0] = b[i0];
    if (sz == 1)
        return true;
    int i1 = I[1];
    double m10 = M[i1 * N + i0];
    f->l10 = m10 * f->id[0];
    double d1 = M[i1 * N + i1] - f->l10 * m10;
    if (!(d1 > 0))
        return false;
    f->id[1] = 1.0 / d1;
    for (int a = 0; a < 3; a++)
        f->W[1][a] = M[i1 * N + a] - f->l10 * f->W[0][a];
    f->w[1] = b[i1] - f->l10 * f->w[0];
    return true;
}

/* S x = r for the 3 x 3 Schur complement (lower triangle read), LDL^T. */
static bool ldl3_solve(const double *S, double *r)
{
    double L[3][3] = {{0}}, d[3], id[3];
    for (int j = 0; j < 3; j++) {
        double dj = S[j * 3 + j];
        for (int k = 0; k < j; k++)
            dj -= L[j][k] * L[j][k] * d[k];
        if (!(dj > 0))
            return false;
        d[j] = dj;
        id[j] = 1.0 / dj;
        for (int i = j + 1; i < 3; i++) {
            double t = S[i * 3 + j];
            for (int k = 0; k < j; k++)
                t -= L[i][k] * L[j][k] * d[k];
            L[i][j] = t * id[j];
        }
    }
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < i; k++)
            r[i] -= L[i][k] * r[k];
    for (int i = 0; i < 3; i++)
        r[i] *= id[i];
    for (int i = 2; i >= 0; i--)
        for (int k = i + 1; k < 3; k++)
            r[i] -= L[k][i] * r[k];
    return true;
}

/* The permuted M = [D C; C^T A] (D the blocks, A the frame's 3 x 3),
 * D = L diag(d) L^T: W = L^-1 C, w = L^-1 b_D,
 * S = A - W^T diag(1/d) W, r = b_A - W^T diag(1/d) w; x_A = S^-1 r; back
 * x_D = L^-T diag(1/d) (w - W x_A). */
bool sr_mass_solve(const sr_mblocks *mb, double *M, double *b)
{
    enum { N = SR_SIM_NQ };
    if (mb->nblock == 0)
        return sr_chol_solve(M, b, N);
    double S[9], r[3];
    for (int a = 0; a < 3; a++) {
        r[a] = b[a];
        for (int c = 0; c <= a; c++)
            S[a * 3 + c] = M[a * N + c];
    }
    mblock_fac f[SR_SIM_NQ];
    for (int k = 0; k < mb->nblock; k++) {
        int sz = mb->size[k];
        if (!block_factor(M, b, mb->idx[k], sz, &f[k]))
            return false;
        for (int j = 0; j < sz; j++)
            for (int a = 0; a < 3; a++) {
                double v = f[k].W[j][a] * f[k].id[j];
                r[a] -= v * f[k].w[j];
                for (int c = 0; c <= a; c++)
                    S[a * 3 + c] -= v * f[k].W[j][c];
            }
    }
    if (!ldl3_solve(S, r))
        return false;
    for (int a = 0; a < 3; a++)
        b[a] = r[a];
    for (int k = 0; k < mb->nblock; k++) {
        const mblock_fac *fk = &f[k];
        const int *I = mb->idx[k];
        double t[2];
        for (int j = 0; j < mb->size[k]; j++)
            t[j] = (fk->w[j] - (fk->W[j][0] * r[0] + fk->W[j][1] * r[1] + fk->W[j][2] * r[2])) * fk->id[j];
        if (mb->size[k] == 2) {
            b[I[1]] = t[1];
            b[I[0]] = t[0] - fk->l10 * t[1];
        } else {
            b[I[0]] = t[0];
        }
    }
    return true;
}
