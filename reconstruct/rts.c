/* rts.c — error-state Kalman filter and Rauch-Tung-Striebel smoother over
 * a profiling recording; the model and the measurements are in rts.h. */
#include "snowride/rts.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

#define NS 10
enum { IX, IZ, IVX, IVZ, ITH, IBG, IBX, IBZ, IKX, IKG };

void sr_rts_opts_default(sr_rts_opts *o)
{
    memset(o, 0, sizeof *o);
    o->step = 10;
    o->theta1 = NAN;
    o->incl_sigma = 0.05 * M_PI / 180.0;
    o->length = NAN;
    /* the tape's length and a flag pressed within ~10 ms at 1.7 m/s */
    o->length_sigma = 0.03;
    /* Table 2.2 datasheet levels (docs/reconstruct.md "Sensor errors"):
     * 3.2e-3 m/s^2/sqrt(Hz) white, raised for the undithered 12-bit steps;
     * the gyro's 1.26e-4 rad/s/sqrt(Hz) likewise */
    o->acc_density = 5e-3;
    o->gyro_density = 1.5e-4;
    /* bias instability: 1e-6 rad/s^2/sqrt(Hz) lets the bias wander ~1e-5
     * rad/s over a 90 s run, a tenth of the datasheet's bound */
    o->bias_density = 1e-6;
    /* the ski rotating about a contact point 0.5 m from the pivot at a few
     * hundredths of a rad/s moves the running surface across the ski by a
     * few cm/s (seed §2.5.1: the ski bridges bumps) */
    o->nhc_sigma = 0.03;
    o->nhc_min_speed = 0.3;
    o->nhc_gate = 3.0;
    /* the violations come as the ski tips over a bump, about a metre of
     * travel: correlated over ~0.5 s, so the constraint is applied once per
     * 0.5 s with the whole variance (applied at every 20 ms step it would
     * count one tipping 25 times and pull the gyro scale state by the
     * ski's rotations about its contacts: 2 % on error-free data) */
    o->nhc_interval = 0.5;
    o->zupt_sigma = 1e-3;
}

static double block_mean(const double *v, size_t a, size_t b)
{
    double m = 0.0;
    for (size_t i = a; i < b; i++)
        m += v[i];
    return m / (double)(b - a);
}

/* smallest step between distinct readings: the ADC's quantum (0 for
 * unquantised data) */
static double quantum(const double *v, size_t n)
{
    double q = INFINITY;
    for (size_t i = 1; i < n; i++) {
        double d = fabs(v[i] - v[i - 1]);
        if (d > 1e-12 * (fabs(v[i]) + 1.0) && d < q)
            q = d;
    }
    return isfinite(q) ? q : 0.0;
}

/* one-sided white-noise density from the scatter of 0.1 s block means over
 * the rests: var(mean over tau) = N^2 / (2 tau) */
static double rest_density(const double *v, size_t n, double fs, size_t r0, size_t r1)
{
    size_t blk = (size_t)lround(0.1 * fs), nb = 0;
    if (blk < 1)
        blk = 1;
    double ss = 0.0, tau = (double)blk / fs;
    for (int e = 0; e < 2; e++) {
        size_t a = e ? n - r1 : 0, b = e ? n : r0;
        if (b < a + 2 * blk)
            continue;
        double m = block_mean(v, a, b);
        for (size_t i = a; i + blk <= b; i += blk) {
            double d = block_mean(v, i, i + blk) - m;
            ss += d * d;
            nb++;
        }
    }
    return nb > 2 ? sqrt(2.0 * tau * ss / (double)(nb - 2)) : NAN;
}

/* The noise model from the data (issue 15: no level assumed beyond the
 * recording's): the rests' scatter, and the ADC quantum q as white noise of
 * variance q^2 / 12 over the anti-alias filter's ~10 ms correlation time
 * (density q / sqrt(12) * sqrt(2 * 0.01 s)): undithered steps do not show
 * at rest but wander with the signal in motion. Without rests the defaults
 * (datasheet levels) stay. */
void sr_rts_noise_from_data(const double *ax, const double *az, const double *omega, size_t n,
                            double fs, sr_rts_opts *o)
{
    const double tq = sqrt(2.0 * 0.01 / 12.0);
    double na = fmax(rest_density(ax, n, fs, o->rest_start, o->rest_end),
                     rest_density(az, n, fs, o->rest_start, o->rest_end));
    double ng = rest_density(omega, n, fs, o->rest_start, o->rest_end);
    double qa = fmax(quantum(ax, n), quantum(az, n)), qg = quantum(omega, n);
    if (isfinite(na))
        o->acc_density = fmax(hypot(na, tq * qa), 1e-6);
    if (isfinite(ng))
        o->gyro_density = fmax(hypot(ng, tq * qg), 1e-7);
}

typedef struct kstate {
    double x[NS];
    double P[NS][NS];
} kstate;

/* scalar measurement z = h . e + v, var(v) = r; gate > 0: rejected when
 * the innovation exceeds gate standard deviations (returns false) */
static bool kf_update(kstate *k, const double h[NS], double z, double r, double gate)
{
    double ph[NS], s = r, inn = z;
    for (int i = 0; i < NS; i++) {
        ph[i] = 0.0;
        for (int j = 0; j < NS; j++)
            ph[i] += k->P[i][j] * h[j];
        s += h[i] * ph[i];
        inn -= h[i] * k->x[i];
    }
    if (!(s > 0) || (gate > 0 && inn * inn > gate * gate * s))
        return false;
    for (int i = 0; i < NS; i++)
        k->x[i] += ph[i] * inn / s;
    for (int i = 0; i < NS; i++)
        for (int j = 0; j < NS; j++)
            k->P[i][j] -= ph[i] * ph[j] / s;
    return true;
}

static void kf_scalar(kstate *k, int idx, double hv, double z, double r)
{
    double h[NS] = {0};
    h[idx] = hv;
    kf_update(k, h, z, r, 0.0);
}

/* Transition over dt from the block's mean nominal: Phi = I + F dt + (F
 * dt)^2 / 2 (F from rts.h; second order is exact to 1e-6 at 50 Hz). */
static void transition(double fx, double fz, double th, double w, double dt, double Phi[NS][NS])
{
    double F[NS][NS] = {{0}};
    double c = cos(th), s = sin(th);
    F[IX][IVX] = 1.0;
    F[IZ][IVZ] = 1.0;
    F[IVX][ITH] = -fx * s + fz * c;
    F[IVX][IBX] = -c;
    F[IVX][IBZ] = -s;
    F[IVX][IKX] = -fx * c;
    F[IVZ][ITH] = -(fx * c + fz * s);
    F[IVZ][IBX] = s;
    F[IVZ][IBZ] = -c;
    F[IVZ][IKX] = fx * s;
    F[ITH][IBG] = -1.0;
    F[ITH][IKG] = -w;
    for (int i = 0; i < NS; i++)
        for (int j = 0; j < NS; j++) {
            double f2 = 0.0;
            for (int k = 0; k < NS; k++)
                f2 += F[i][k] * F[k][j];
            Phi[i][j] = (i == j) + F[i][j] * dt + 0.5 * f2 * dt * dt;
        }
}

static void kf_predict(kstate *k, double Phi[NS][NS], const sr_rts_opts *o, double dt)
{
    double x[NS], T[NS][NS];
    for (int i = 0; i < NS; i++) {
        x[i] = 0.0;
        for (int j = 0; j < NS; j++)
            x[i] += Phi[i][j] * k->x[j];
    }
    memcpy(k->x, x, sizeof x);
    /* Phi P Phi' (Phi is sparse: a third of it is non-zero) */
    memset(T, 0, sizeof T);
    for (int i = 0; i < NS; i++)
        for (int m = 0; m < NS; m++)
            if (Phi[i][m] != 0.0)
                for (int j = 0; j < NS; j++)
                    T[i][j] += Phi[i][m] * k->P[m][j];
    memset(k->P, 0, sizeof k->P);
    for (int j = 0; j < NS; j++)
        for (int m = 0; m < NS; m++)
            if (Phi[j][m] != 0.0)
                for (int i = 0; i < NS; i++)
                    k->P[i][j] += T[i][m] * Phi[j][m];
    /* white acceleration noise: velocity dt, position dt^3/3, cross dt^2/2 */
    double qa = o->acc_density * o->acc_density;
    for (int a = 0; a < 2; a++) {
        k->P[IX + a][IX + a] += qa * dt * dt * dt / 3.0;
        k->P[IX + a][IVX + a] += qa * dt * dt / 2.0;
        k->P[IVX + a][IX + a] += qa * dt * dt / 2.0;
        k->P[IVX + a][IVX + a] += qa * dt;
    }
    k->P[ITH][ITH] += o->gyro_density * o->gyro_density * dt;
    k->P[IBG][IBG] += o->bias_density * o->bias_density * dt;
    for (int i = IBX; i < NS; i++) /* constants: a floor keeps P positive */
        k->P[i][i] += 1e-18;
}

/* the per-step storage of the forward pass */
typedef struct rts_store {
    size_t K;
    double *xf, *Pf, *xp, *Pp, *Phi;  /* K * NS, K * NS * NS */
} rts_store;

static void store_free(rts_store *st)
{
    free(st->xf), free(st->Pf), free(st->xp), free(st->Pp), free(st->Phi);
}

/* The measurements at step sample j (rts.h). */
static void measure(kstate *k, const sr_strapdown *s, const double *om, size_t j, size_t j1,
                    bool last, const sr_rts_opts *o, size_t *hnext)
{
    size_t n = s->n;
    double fs = s->fs, h = o->ref_height;
    bool rest = j < o->rest_start || j >= n - o->rest_end;
    size_t every = (size_t)lround(o->nhc_interval * fs / (double)o->step);
    if (every < 1)
        every = 1;
    if (rest) {
        double rz = o->zupt_sigma * o->zupt_sigma;
        kf_scalar(k, IVX, 1.0, -s->VX[j], rz);
        kf_scalar(k, IVZ, 1.0, -s->VZ[j], rz);
        /* at rest the rate read is the bias: e_bg = the nominal rate */
        double rw = o->gyro_density * o->gyro_density * fs / (double)(j1 - j);
        kf_scalar(k, IBG, 1.0, block_mean(om, j, j1), rw);
    } else if (hypot(s->VX[j], s->VZ[j]) > o->nhc_min_speed &&
               (j / o->step) % every == 0) {
        double c = cos(s->theta[j]), sn = sin(s->theta[j]);
        double hv[NS] = {0};
        hv[IVX] = sn;
        hv[IVZ] = c;
        hv[ITH] = s->VX[j] * c - s->VZ[j] * sn;
        kf_update(k, hv, -(s->VX[j] * sn + s->VZ[j] * c), o->nhc_sigma * o->nhc_sigma, o->nhc_gate);
    }
    if (last && isfinite(o->theta1))
        kf_scalar(k, ITH, 1.0, o->theta1 - s->theta[j], o->incl_sigma * o->incl_sigma);
    size_t step = o->step;
    double gx0 = s->X[o->i0] - h * sin(s->theta[o->i0]);
    double gz0 = s->Z[o->i0] - h * cos(s->theta[o->i0]);
    double gx = s->X[j] - h * sin(s->theta[j]), gz = s->Z[j] - h * cos(s->theta[j]);
    if (isfinite(o->length) && (o->i1 + step / 2) / step == j / step) {
        double z = o->length - (gx - gx0), r = o->length_sigma * o->length_sigma;
        kf_scalar(k, IX, 1.0, z, r);
    }
    while (*hnext < o->nheights && (o->heights[*hnext].sample + step / 2) / step <= j / step) {
        const sr_rts_height *m = &o->heights[*hnext];
        if ((m->sample + step / 2) / step == j / step) {
            double hv[NS] = {0};
            hv[IZ] = 1.0;
            hv[IX] = -m->slope;
            double z = m->dz + m->slope * (gx - gx0 - m->x) - (gz - gz0);
            kf_update(k, hv, z, m->sigma * m->sigma, 0.0);
        }
        (*hnext)++;
    }
}

static void prior(kstate *k, const sr_rts_opts *o)
{
    memset(k, 0, sizeof *k);
    k->P[IX][IX] = k->P[IZ][IZ] = 1e-8;
    k->P[IVX][IVX] = k->P[IVZ][IVZ] = 1e-6;
    k->P[ITH][ITH] = o->incl_sigma * o->incl_sigma;
    /* datasheet bounds (uniform): sd = bound / sqrt 3 */
    k->P[IBG][IBG] = 1.5e-3 * 1.5e-3 / 3.0;
    k->P[IBX][IBX] = k->P[IBZ][IBZ] = 0.05 * 0.05 / 3.0;
    k->P[IKX][IKX] = k->P[IKG][IKG] = 0.01 * 0.01 / 3.0;
}

/* forward pass: filter, store */
static bool forward(const sr_strapdown *s, const double *fx, const double *fz,
                    const sr_rts_opts *o, rts_store *st)
{
    size_t step = o->step, n = s->n, K = (n - 1) / step + 1;
    st->K = K;
    st->xf = malloc(K * NS * sizeof(double));
    st->xp = malloc(K * NS * sizeof(double));
    st->Pf = malloc(K * NS * NS * sizeof(double));
    st->Pp = malloc(K * NS * NS * sizeof(double));
    st->Phi = malloc(K * NS * NS * sizeof(double));
    if (!st->xf || !st->xp || !st->Pf || !st->Pp || !st->Phi)
        return false;
    kstate k;
    prior(&k, o);
    size_t hnext = 0;
    double dt = (double)step / s->fs;
    for (size_t q = 0; q < K; q++) {
        size_t j = q * step;
        if (q > 0) {
            size_t a = j - step;
            double Phi[NS][NS];
            transition(block_mean(fx, a, j), block_mean(fz, a, j), s->theta[a],
                       block_mean(s->omega, a, j), dt, Phi);
            kf_predict(&k, Phi, o, dt);
            memcpy(st->Phi + q * NS * NS, Phi, sizeof Phi);
        }
        memcpy(st->xp + q * NS, k.x, sizeof k.x);
        memcpy(st->Pp + q * NS * NS, k.P, sizeof k.P);
        size_t j1 = j + step < n ? j + step : n;
        measure(&k, s, s->omega, j, j1, q == K - 1, o, &hnext);
        memcpy(st->xf + q * NS, k.x, sizeof k.x);
        memcpy(st->Pf + q * NS * NS, k.P, sizeof k.P);
    }
    return true;
}

/* backward pass: x_s(q) = x_f(q) + P_f(q) Phi(q+1)' P_p(q+1)^-1 (x_s(q+1) -
 * x_p(q+1)), in place of xf */
static bool backward(rts_store *st)
{
    gsl_matrix *A = gsl_matrix_alloc(NS, NS);
    gsl_vector *d = gsl_vector_alloc(NS);
    bool ok = A && d;
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    for (size_t q = st->K - 1; ok && q-- > 0;) {
        const double *Pp = st->Pp + (q + 1) * NS * NS, *Phi = st->Phi + (q + 1) * NS * NS;
        const double *Pf = st->Pf + q * NS * NS;
        for (int i = 0; i < NS; i++) {
            gsl_vector_set(d, (size_t)i, st->xf[(q + 1) * NS + i] - st->xp[(q + 1) * NS + i]);
            for (int j = 0; j < NS; j++)
                gsl_matrix_set(A, (size_t)i, (size_t)j, 0.5 * (Pp[i * NS + j] + Pp[j * NS + i]));
        }
        if (gsl_linalg_cholesky_decomp1(A) || gsl_linalg_cholesky_svx(A, d)) {
            ok = false;
            break;
        }
        double u[NS];
        for (int i = 0; i < NS; i++) { /* Phi' y */
            u[i] = 0.0;
            for (int j = 0; j < NS; j++)
                u[i] += Phi[j * NS + i] * gsl_vector_get(d, (size_t)j);
        }
        for (int i = 0; i < NS; i++)
            for (int j = 0; j < NS; j++)
                st->xf[q * NS + i] += Pf[i * NS + j] * u[j];
    }
    gsl_set_error_handler(old);
    gsl_matrix_free(A);
    gsl_vector_free(d);
    return ok;
}

/* the smoothed errors, linear between steps, added to the nominal */
static void apply(sr_strapdown *s, const rts_store *st, size_t step)
{
    double bsum = 0.0;
    for (size_t i = 0; i < s->n; i++) {
        size_t q = i / step;
        double f = (double)(i - q * step) / (double)step;
        const double *a = st->xf + q * NS;
        const double *b = q + 1 < st->K ? a + NS : a;
        double e[NS];
        for (int m = 0; m < NS; m++)
            e[m] = (1.0 - f) * a[m] + f * b[m];
        s->X[i] += e[IX];
        s->Z[i] += e[IZ];
        s->VX[i] += e[IVX];
        s->VZ[i] += e[IVZ];
        s->theta[i] += e[ITH];
        s->omega[i] -= e[IBG] + e[IKG] * s->omega[i];
        bsum += e[IBG];
    }
    s->gyro_bias += bsum / (double)s->n;
}

sr_status sr_rts_correct(sr_strapdown *s, const double *fx, const double *fz,
                         const sr_rts_opts *o, sr_rts_result *res, sr_error *err)
{
    sr_rts_result local;
    if (!res)
        res = &local;
    res->ax_scale = res->gyro_scale = NAN;
    if (s->n < 2 * o->step || o->step < 1 || o->i1 >= s->n || o->i0 > o->i1)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "smoother: %zu samples are too few for a %zu-sample step", s->n,
                            o->step);
    rts_store st = {0};
    sr_status rc = SR_OK;
    if (!forward(s, fx, fz, o, &st))
        rc = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory (smoother)");
    else if (!backward(&st))
        rc = sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1,
                          "smoother: a predicted covariance is not positive definite");
    else {
        apply(s, &st, o->step);
        res->ax_scale = st.xf[IKX];
        res->gyro_scale = st.xf[IKG];
    }
    store_free(&st);
    return rc;
}
