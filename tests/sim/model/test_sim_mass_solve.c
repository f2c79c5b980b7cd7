/* test_sim_mass_solve — the RHS's block solve of M(q) qdd = b
 * (kinematics.c sr_mass_solve: the bodies' blocks first, the frame's 3 x 3
 * Schur complement last) against GSL's LU decomposition with partial
 * pivoting (an independent method) on the default vehicle's mass matrix at
 * random states, with and without locked coordinates (rhs_solve's lock:
 * row and column cleared, 1 on the diagonal), and against the dense
 * Cholesky it replaced. Also: the block structure found for the default
 * vehicle is the one the model has (ski D_l+phi_s, rail D_r+phi_r, phi_b,
 * D_s), and a matrix that is not positive definite is refused. Seeds 1..3,
 * 200 states each. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <gsl/gsl_linalg.h>
#include "../../../sim/model/sim_internal.h"
#include "sim_test_util.h"

static double urand(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ull) >> 11) / 9007199254740992.0;
}

static void lu_solve(const double *M, const double *b, double *x)
{
    double A[SR_SIM_NQ * SR_SIM_NQ];
    memcpy(A, M, sizeof A);
    gsl_matrix_view Av = gsl_matrix_view_array(A, SR_SIM_NQ, SR_SIM_NQ);
    gsl_vector_const_view bv = gsl_vector_const_view_array(b, SR_SIM_NQ);
    gsl_vector_view xv = gsl_vector_view_array(x, SR_SIM_NQ);
    gsl_permutation *p = gsl_permutation_alloc(SR_SIM_NQ);
    int sg;
    gsl_linalg_LU_decomp(&Av.matrix, p, &sg);
    gsl_linalg_LU_solve(&Av.matrix, p, &bv.vector, &xv.vector);
    gsl_permutation_free(p);
}

/* largest |x - ref| over the largest |ref| */
static double rel_diff(const double *x, const double *ref)
{
    double d = 0, m = 0;
    for (int i = 0; i < SR_SIM_NQ; i++) {
        d = fmax(d, fabs(x[i] - ref[i]));
        m = fmax(m, fabs(ref[i]));
    }
    return d / m;
}

static void random_state(uint64_t *s, double *y)
{
    /* poses a ride reaches: pitch +-0.5 rad, strokes +-0.1 m, ski and rail +-0.3 rad */
    const double span[SR_SIM_NQ] = {10, 1, 0.5, 0.1, 0.3, 0.1, 0.3, 100, 0.05};
    for (int i = 0; i < SR_SIM_NQ; i++) {
        y[i] = (2 * urand(s) - 1) * span[i];
        y[SR_SIM_NQ + i] = (2 * urand(s) - 1) * 5.0;
    }
}

/* The blocks found for the default vehicle: the ones the model has. */
static void check_blocks(const sr_vehicle *v, sr_mblocks *mb)
{
    sr_mass_blocks(v, mb);
    SR_CHECK(mb->nblock == 4, "default vehicle: 4 blocks after X, Z, phi_c (got %d)", mb->nblock);
    SR_CHECK(mb->size[0] == 2 && mb->idx[0][0] == SR_Q_DL && mb->idx[0][1] == SR_Q_PHI_S, "ski block D_l, phi_s");
    SR_CHECK(mb->size[1] == 2 && mb->idx[1][0] == SR_Q_DR && mb->idx[1][1] == SR_Q_PHI_R, "rail block D_r, phi_r");
    SR_CHECK(mb->size[2] == 1 && mb->idx[2][0] == SR_Q_PHI_B, "rotor phi_b alone");
    SR_CHECK(mb->size[3] == 1 && mb->idx[3][0] == SR_Q_DS, "driver D_s alone");
}

/* |M x - b| / (|M| |x|) */
static double backward_error(const double *M, const double *b, const double *x)
{
    double r = 0, mm = 0, xm = 0;
    for (int i = 0; i < SR_SIM_NQ; i++) {
        double t = -b[i];
        for (int j = 0; j < SR_SIM_NQ; j++) {
            t += M[i * SR_SIM_NQ + j] * x[j];
            mm = fmax(mm, fabs(M[i * SR_SIM_NQ + j]));
        }
        r = fmax(r, fabs(t));
        xm = fmax(xm, fabs(x[i]));
    }
    return r / (mm * xm);
}

/* One random state's M and b (every fourth with a coordinate locked as
 * rhs_solve locks it: row and column cleared, 1 on the diagonal). */
static void random_system(const sr_vehicle *v, uint64_t *s, int it, double *M, double *b)
{
    double y[SR_SIM_NY], h[SR_SIM_NQ];
    random_state(s, y);
    sr_kstate k;
    sr_kstate_set(&k, y);
    sr_mass_matrix(v, &k, M, h, NULL);
    for (int i = 0; i < SR_SIM_NQ; i++)
        b[i] = (2 * urand(s) - 1) * 1e3 - h[i];
    if (it % 4 == 3) {
        int l = (int)(urand(s) * SR_SIM_NQ) % SR_SIM_NQ;
        for (int j = 0; j < SR_SIM_NQ; j++)
            M[l * SR_SIM_NQ + j] = M[j * SR_SIM_NQ + l] = 0.0;
        M[l * SR_SIM_NQ + l] = 1.0;
        b[l] = 0.0;
    }
}

/* Seeds 1..3, 200 states each: against LU and the dense Cholesky. */
static void check_random_states(const sr_vehicle *v, const sr_mblocks *mb)
{
    double worst_lu = 0, worst_chol = 0, worst_res = 0;
    int n = 0, failed = 0;
    for (uint64_t seed = 1; seed <= 3; seed++) {
        uint64_t s = seed * 0x9e3779b97f4a7c15ull;
        for (int it = 0; it < 200; it++, n++) {
            double M[SR_SIM_NQ * SR_SIM_NQ], b[SR_SIM_NQ];
            random_system(v, &s, it, M, b);
            double ref[SR_SIM_NQ], x[SR_SIM_NQ], xc[SR_SIM_NQ], M1[SR_SIM_NQ * SR_SIM_NQ], M2[SR_SIM_NQ * SR_SIM_NQ];
            lu_solve(M, b, ref);
            memcpy(M1, M, sizeof M1);
            memcpy(M2, M, sizeof M2);
            memcpy(x, b, sizeof x);
            memcpy(xc, b, sizeof xc);
            bool ok = sr_mass_solve(mb, M1, x) && sr_chol_solve(M2, xc, SR_SIM_NQ);
            failed += ok ? 0 : 1;
            worst_lu = fmax(worst_lu, rel_diff(x, ref));
            worst_chol = fmax(worst_chol, rel_diff(x, xc));
            worst_res = fmax(worst_res, backward_error(M, b, x));
        }
    }
    printf("  %d states: block solve vs LU %.2e, vs dense Cholesky %.2e, backward error %.2e\n", n, worst_lu,
           worst_chol, worst_res);
    /* 9 x 9, condition number below 1e5 here: a stable solver lands within
     * cond * eps of the exact solution (measured: 6e-16 of the largest
     * component), its backward error near eps (2e-17 - 4e-17) */
    SR_CHECK(failed == 0, "every state solved (%d refused)", failed);
    SR_CHECK(worst_lu < 1e-12, "block solve agrees with LU (%.2e)", worst_lu);
    SR_CHECK(worst_chol < 1e-12, "block solve agrees with the dense Cholesky (%.2e)", worst_chol);
    SR_CHECK(worst_res < 1e-14, "backward error at round-off (%.2e)", worst_res);
}

/* Not positive definite: a block pivot, and the frame's Schur complement. */
static void check_refusals(const sr_vehicle *v, const sr_mblocks *mb)
{
    double y0[SR_SIM_NY] = {0}, M[SR_SIM_NQ * SR_SIM_NQ], h[SR_SIM_NQ], b[SR_SIM_NQ] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
    sr_kstate k0;
    sr_kstate_set(&k0, y0);
    sr_mass_matrix(v, &k0, M, h, NULL);
    double Mb[SR_SIM_NQ * SR_SIM_NQ];
    memcpy(Mb, M, sizeof Mb);
    Mb[SR_Q_PHI_S * SR_SIM_NQ + SR_Q_PHI_S] = -1.0;
    SR_CHECK(!sr_mass_solve(mb, Mb, b), "negative block pivot refused");
    memcpy(Mb, M, sizeof Mb);
    Mb[SR_Q_Z * SR_SIM_NQ + SR_Q_Z] = 0.0;
    SR_CHECK(!sr_mass_solve(mb, Mb, b), "singular frame block refused");
}

int main(void)
{
    sr_error err;
    sr_vehicle *veh = sim_test_begin_vehicle("sim_mass_solve", &err);
    if (veh) {
        sr_mblocks mb;
        check_blocks(veh, &mb);
        check_random_states(veh, &mb);
        check_refusals(veh, &mb);
        sr_vehicle_free(veh);
    }
    return sr_test_end();
}
