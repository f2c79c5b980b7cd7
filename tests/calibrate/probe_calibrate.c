/* probe_calibrate.c — a diagnostic, not a test: which residual group pulls
 * which parameter away from the truth. At the truth vehicle (day's manifest,
 * truth_vehicle.changes on the built-in vehicle) it takes a central-difference
 * Jacobian J (d r / d x, step 2 % of each value) of the default set's
 * residuals and the residuals r there, and prints the Gauss-Newton step
 * delta = -(J^T J)^-1 J^T r split by group (delta_g = -(J^T J)^-1 J_g^T r_g,
 * the parts sum to the whole step) and by run, and each group's chi^2 at the
 * truth. A group whose part is large against the parameter's sd is one that
 * a fit would follow away from the truth.
 * With --param K, parameter K's part is also split by run and group.
 *   probe_calibrate DAY OUT [--no-residuals G,...] [-j N] [--param K] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/calibrate.h"
#include "cal_truth.h"

/* Solve A y = b (n x n, general) by Gaussian elimination with partial pivoting. */
static int gauss_solve(size_t n, const double *A0, const double *b, double *y)
{
    double A[SR_CAL_MAX_PARAMS * SR_CAL_MAX_PARAMS], c[SR_CAL_MAX_PARAMS];
    memcpy(A, A0, n * n * sizeof *A);
    memcpy(c, b, n * sizeof *c);
    for (size_t k = 0; k < n; k++) {
        size_t piv = k;
        for (size_t i = k + 1; i < n; i++)
            if (fabs(A[i * n + k]) > fabs(A[piv * n + k]))
                piv = i;
        if (!(fabs(A[piv * n + k]) > 0))
            return -1;
        for (size_t j = 0; j < n; j++) {
            double t = A[k * n + j];
            A[k * n + j] = A[piv * n + j];
            A[piv * n + j] = t;
        }
        double t = c[k];
        c[k] = c[piv];
        c[piv] = t;
        for (size_t i = k + 1; i < n; i++) {
            double f = A[i * n + k] / A[k * n + k];
            for (size_t j = k; j < n; j++)
                A[i * n + j] -= f * A[k * n + j];
            c[i] -= f * c[k];
        }
    }
    for (size_t i = n; i-- > 0;) {
        double t = c[i];
        for (size_t j = i + 1; j < n; j++)
            t -= A[i * n + j] * y[j];
        y[i] = t / A[i * n + i];
    }
    return 0;
}

/* The groups documented to move a parameter of the default set
 * (docs/calibrate.md's table): springs and preloads the deflection groups,
 * dampers the rms and band groups, rail friction and traction the speed and
 * axle groups. */
static bool moves(const char *path, sr_cal_group g)
{
    if (strstr(path, "damper"))
        return g == SR_CAL_G_RMS || g == SR_CAL_G_BAND;
    if (strstr(path, "spring"))
        return g <= SR_CAL_G_SPREAD;
    return g == SR_CAL_G_SPEED || g == SR_CAL_G_AXLE;
}

static void print_step(const char *name, size_t np, const double *JtJ, const double *g,
                       double chi2, size_t nr)
{
    double d[SR_CAL_MAX_PARAMS], mg[SR_CAL_MAX_PARAMS];
    for (size_t i = 0; i < np; i++)
        mg[i] = -g[i];
    if (gauss_solve(np, JtJ, mg, d) != 0) {
        printf("%-10s singular\n", name);
        return;
    }
    printf("%-10s chi2 %8.1f n %4zu |", name, chi2, nr);
    for (size_t i = 0; i < np; i++)
        printf(" %+9.3g", d[i]);
    printf("\n");
}

/* The step split by group (and the whole), then by run. */
static void print_splits(const sr_cal_problem *c, const double *J, const double *R,
                         const double *JtJ)
{
    size_t n = c->nres, np = c->np;
    /* split by group, by run, and the whole */
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1)
            printf("by run:\n");
        size_t nk = pass == 0 ? SR_CAL_G_COUNT + 1 : c->nruns;
        for (size_t k = 0; k < nk; k++) {
            double g[SR_CAL_MAX_PARAMS] = {0}, chi2 = 0;
            size_t nr = 0;
            for (size_t r = 0; r < n; r++) {
                bool in = pass == 0 ? (k == SR_CAL_G_COUNT || c->res[r].group == (sr_cal_group)k)
                                    : c->res[r].run == k;
                if (!in)
                    continue;
                nr++;
                chi2 += R[r] * R[r];
                for (size_t i = 0; i < np; i++)
                    g[i] += J[r * np + i] * R[r];
            }
            if (nr == 0)
                continue;
            print_step(pass == 0 ? (k == SR_CAL_G_COUNT ? "ALL" : sr_cal_group_name((sr_cal_group)k))
                                 : c->runs[k].id,
                       np, JtJ, g, chi2, nr);
        }
    }
}

/* Parameter pk's part of the step, by run and group. */
static void print_param_split(const sr_cal_problem *c, const double *J, const double *R,
                              const double *JtJ, size_t pk)
{
    size_t n = c->nres, np = c->np;
    {
        /* parameter pk's row of -(J^T J)^-1: its part of the step from each residual */
        double row[SR_CAL_MAX_PARAMS], e1[SR_CAL_MAX_PARAMS] = {0};
        e1[pk] = 1;
        gauss_solve(np, JtJ, e1, row);
        printf("%s by run (rows) and group (columns):\n%-6s", c->p[pk].path, "");
        for (int g = 0; g < SR_CAL_G_COUNT; g++)
            printf(" %8s", sr_cal_group_name((sr_cal_group)g));
        printf("\n");
        for (size_t k = 0; k < c->nruns; k++) {
            double part[SR_CAL_G_COUNT] = {0};
            for (size_t r = 0; r < n; r++)
                if (c->res[r].run == k)
                    for (size_t i = 0; i < np; i++)
                        part[c->res[r].group] -= row[i] * J[r * np + i] * R[r];
            printf("%-6s", c->runs[k].id);
            for (int g = 0; g < SR_CAL_G_COUNT; g++)
                printf(" %+8.3g", part[g]);
            printf("\n");
        }
    }
}

static void print_block(const sr_cal_problem *c, const double *J, const double *R)
{
    size_t n = c->nres, np = c->np;
    const sr_cal_param *p = c->p;
    /* the block estimating equations sum_{i in groups(j)} J_ij r_i = 0: their
     * linearised step from the truth, -(Jm^T J)^-1 Jm^T r (Jm: J with the
     * entries of the groups that do not move parameter j zeroed) */
    double A[SR_CAL_MAX_PARAMS * SR_CAL_MAX_PARAMS] = {0}, gm[SR_CAL_MAX_PARAMS] = {0};
    for (size_t r = 0; r < n; r++)
        for (size_t i = 0; i < np; i++) {
            if (!moves(p[i].path, c->res[r].group))
                continue;
            gm[i] -= J[r * np + i] * R[r];
            for (size_t j = 0; j < np; j++)
                A[i * np + j] += J[r * np + i] * J[r * np + j];
        }
    double dm[SR_CAL_MAX_PARAMS];
    if (gauss_solve(np, A, gm, dm) == 0) {
        printf("BLOCK      (each parameter on the groups that move it)  |");
        for (size_t i = 0; i < np; i++)
            printf(" %+9.3g", dm[i]);
        printf("\n");
    }
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: probe_calibrate DAY OUT [--no-residuals G,...] [-j N]\n");
        return 2;
    }
    sr_cal_opts o;
    sr_cal_opts_default(&o);
    int pk = -1;
    for (int a = 3; a + 1 < argc; a += 2) {
        if (!strcmp(argv[a], "--param"))
            pk = atoi(argv[a + 1]);
        else if (!strcmp(argv[a], "-j"))
            o.jobs = atoi(argv[a + 1]);
        else if (!strcmp(argv[a], "--no-residuals"))
            for (int g = 0; g < SR_CAL_G_COUNT; g++)
                if (strstr(argv[a + 1], sr_cal_group_name((sr_cal_group)g)))
                    o.no_groups[g] = true;
    }
    sr_error e;
    sr_vehicle *truth = cal_truth_vehicle(argv[1]), *input = NULL;
    if (!truth || sr_vehicle_load_default(&input, &e) != SR_OK)
        return 1;
    sr_cal_param p[SR_CAL_MAX_PARAMS];
    size_t np = sr_cal_default_params(input, p, SR_CAL_MAX_PARAMS);
    sr_cal_problem *c = NULL;
    if (sr_cal_load(argv[2], input, NULL, p, np, &o, &c, &e) != SR_OK) {
        fprintf(stderr, "load: %s\n", e.what);
        return 1;
    }
    size_t n = c->nres, K = 1 + 2 * np;
    double *X = calloc(K * np, sizeof *X), *R = calloc(K * n, sizeof *R);
    double xt[SR_CAL_MAX_PARAMS], h[SR_CAL_MAX_PARAMS];
    for (size_t i = 0; i < np; i++) {
        sr_vehicle_get(truth, p[i].path, &xt[i], &e);
        h[i] = 0.02 * fabs(xt[i]);
    }
    for (size_t k = 0; k < K; k++) {
        memcpy(X + k * np, xt, np * sizeof *xt);
        if (k > 0)
            X[k * np + (k - 1) / 2] += ((k - 1) % 2 ? -1 : 1) * h[(k - 1) / 2];
    }
    if (sr_cal_eval(c, K, X, R, &e) != SR_OK) {
        fprintf(stderr, "eval: %s\n", e.what);
        return 1;
    }
    double *J = calloc(n * np, sizeof *J);
    for (size_t r = 0; r < n; r++)
        for (size_t i = 0; i < np; i++)
            J[r * np + i] = (R[(1 + 2 * i) * n + r] - R[(2 + 2 * i) * n + r]) / (2 * h[i]);
    double JtJ[SR_CAL_MAX_PARAMS * SR_CAL_MAX_PARAMS] = {0};
    for (size_t r = 0; r < n; r++)
        for (size_t i = 0; i < np; i++)
            for (size_t j = 0; j < np; j++)
                JtJ[i * np + j] += J[r * np + i] * J[r * np + j];
    printf("truth   ");
    printf("%-27s|", "");
    for (size_t i = 0; i < np; i++)
        printf(" %9.4g", xt[i]);
    printf("\nnoise sd%-27s|", "");
    double inv[SR_CAL_MAX_PARAMS];
    for (size_t i = 0; i < np; i++) {
        double ei[SR_CAL_MAX_PARAMS] = {0};
        ei[i] = 1;
        gauss_solve(np, JtJ, ei, inv);
        printf(" %9.3g", sqrt(inv[i]));
    }
    printf("\nparams: ");
    for (size_t i = 0; i < np; i++)
        printf("%zu=%s ", i, p[i].path);
    printf("\nGauss-Newton step from the truth, by group (x units):\n");
    print_splits(c, J, R, JtJ);
    if (pk >= 0 && (size_t)pk < np)
        print_param_split(c, J, R, JtJ, (size_t)pk);
    print_block(c, J, R);
    free(J);
    free(X);
    free(R);
    sr_cal_free(c);
    sr_vehicle_free(truth);
    sr_vehicle_free(input);
    return 0;
}
