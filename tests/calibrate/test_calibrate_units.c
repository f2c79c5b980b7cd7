/* test_calibrate_units.c — the calibrate library's pieces against closed forms
 * written here anew:
 *   - band energy of a sine: A^2/2 inside the band, the Butterworth
 *     attenuation |H|^2 = 1/(1+(f/fc)^4) outside it (2nd-order sections);
 *     rms of a sum of sines; a window mean and standard deviation;
 *   - the logistic bounds transformation and its derivative (central
 *     difference of the map itself);
 *   - --param parsing: bounds, defaults, every error;
 *   - the statistics on a linear problem whose covariance is known in
 *     closed form (sigma^2 (J^T J)^-1 for two columns), and a problem with
 *     a zero column and one with two identical columns (not identifiable);
 *   - the segment-clustered sandwich covariance on one parameter (closed
 *     form), the median, and the relative levels of four sines;
 *   - Broyden's update (cal_jac.c) against its defining properties (Dennis
 *     & Schnabel §8.1): the secant equation J+ du = df, no change on the
 *     directions orthogonal to du, and, on a linear map A, J = A after
 *     updates along np orthogonal steps. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/calibrate.h"
#include "testlib.h"
#include "../../calibrate/cal_internal.h"

#define TEST_ASSERT(c) SR_CHECK((c), "%s", #c)
#define TEST_ASSERT_NEAR(a, b, tol) sr_check_close(#a, (a), (b), (tol), "closed form")

static sr_run *sine_run(double fs, double T, const double *f, const double *a, size_t n)
{
    sr_run *r = sr_run_new("t");
    size_t ns = (size_t)(fs * T);
    double *x = malloc(ns * sizeof *x);
    for (size_t i = 0; i < ns; i++) {
        x[i] = 0.01;
        for (size_t k = 0; k < n; k++)
            x[i] += a[k] * sin(2 * M_PI * f[k] * (double)i / fs + 0.3 * (double)k);
    }
    sr_run_adopt_channel(r, "Azl", "acceleration", "m/s^2", fs, 0, x, (int64_t)ns, NULL, NULL);
    return r;
}

static void test_band(void)
{
    double f[] = {3.0}, a[] = {2.0};
    sr_run *r = sine_run(500, 20, f, a, 1);
    sr_cal_resid q = {0};
    snprintf(q.channel, sizeof q.channel, "Azl");
    q.kind = SR_CAL_K_BAND;
    q.t_lo = 5;
    q.t_hi = 15;
    q.f_lo = 2;
    q.f_hi = 6;
    double e = sr_cal_feature(&q, r);
    /* inside: A^2/2 times both sections' gains at 3 Hz */
    double g = 1.0 / (1 + pow(2.0 / 3.0, 4)) * 1.0 / (1 + pow(3.0 / 6.0, 4));
    TEST_ASSERT_NEAR(e, 2.0 * g, 0.02 * 2.0 * g);
    q.f_lo = 6;
    q.f_hi = 20;
    e = sr_cal_feature(&q, r);
    g = 1.0 / (1 + pow(6.0 / 3.0, 4));
    TEST_ASSERT_NEAR(e, 2.0 * g, 0.05 * 2.0 * g + 1e-3);
    sr_run_free(r);

    double f2[] = {1.0, 8.0}, a2[] = {1.0, 0.5};
    r = sine_run(500, 20, f2, a2, 2);
    q.kind = SR_CAL_K_RMS; /* 0.3-20 Hz */
    double want = 0;
    for (int k = 0; k < 2; k++)
        want += a2[k] * a2[k] / 2 / (1 + pow(0.3 / f2[k], 4)) / (1 + pow(f2[k] / 20.0, 4));
    TEST_ASSERT_NEAR(sr_cal_feature(&q, r), sqrt(want), 0.01 * sqrt(want));
    q.kind = SR_CAL_K_MEAN;
    TEST_ASSERT_NEAR(sr_cal_feature(&q, r), 0.01, 2e-3);
    q.kind = SR_CAL_K_STD;
    TEST_ASSERT_NEAR(sr_cal_feature(&q, r), sqrt(0.5 + 0.125), 0.01);
    /* a window outside the record */
    q.t_lo = 30;
    q.t_hi = 40;
    TEST_ASSERT(isnan(sr_cal_feature(&q, r)));
    sr_run_free(r);
}

static void test_transform(void)
{
    sr_cal_param p = {.lo = 0.3, .hi = 4.0};
    for (double x = 0.31; x < 4.0; x += 0.37) {
        double u = sr_cal_to_u(&p, x);
        TEST_ASSERT_NEAR(sr_cal_to_x(&p, u), x, 1e-12);
        double h = 1e-6, d = (sr_cal_to_x(&p, u + h) - sr_cal_to_x(&p, u - h)) / (2 * h);
        TEST_ASSERT_NEAR(sr_cal_dxdu(&p, u), d, 1e-6);
        TEST_ASSERT(sr_cal_to_x(&p, u + 50) <= p.hi && sr_cal_to_x(&p, u - 50) >= p.lo);
    }
}

static void test_parse(void)
{
    sr_vehicle *v = NULL;
    sr_error e;
    TEST_ASSERT(sr_vehicle_load_default(&v, &e) == SR_OK);
    sr_cal_param p;
    TEST_ASSERT(sr_cal_param_parse("centre.spring.scale=0.5:3", v, &p, &e) == SR_OK);
    TEST_ASSERT(p.lo == 0.5 && p.hi == 3 && p.start == 1.0);
    TEST_ASSERT(sr_cal_param_parse("drag.rail.mu", v, &p, &e) == SR_OK);
    TEST_ASSERT(p.lo < 0.02 && p.hi > 0.06);
    TEST_ASSERT(sr_cal_param_parse("driver.mass", v, &p, &e) == SR_OK); /* 1/3..3 x */
    TEST_ASSERT_NEAR(p.lo, 83.9 / 3, 1e-9);
    TEST_ASSERT(sr_cal_param_parse("front.sprung.scale", v, &p, &e) == SR_E_NOTFOUND);
    TEST_ASSERT(strstr(e.what, "front.sprung.scale") != NULL);
    TEST_ASSERT(sr_cal_param_parse("centre.spring.scale=3:0.5", v, &p, &e) == SR_E_INVALID);
    TEST_ASSERT(sr_cal_param_parse("centre.spring.scale=1:1", v, &p, &e) == SR_E_INVALID);
    TEST_ASSERT(sr_cal_param_parse("centre.spring.scale=1", v, &p, &e) == SR_E_INVALID);
    TEST_ASSERT(sr_cal_param_parse("centre.spring.scale=a:b", v, &p, &e) == SR_E_INVALID);
    TEST_ASSERT(sr_cal_param_parse("drag.rail.mu=0:5", v, &p, &e) == SR_E_INVALID); /* max 2 */
    TEST_ASSERT(sr_cal_param_parse("front.damper.curve", v, &p, &e) == SR_E_INVALID);
    /* a curve point is a scalar parameter */
    TEST_ASSERT(sr_cal_param_parse("front.damper.curve.y.3=0:5000", v, &p, &e) == SR_OK);
    TEST_ASSERT(sr_cal_param_parse("front.damper.curve.y.999", v, &p, &e) == SR_E_NOTFOUND);
    sr_cal_param set[SR_CAL_MAX_PARAMS];
    TEST_ASSERT(sr_cal_default_params(v, set, SR_CAL_MAX_PARAMS) == 11);
    sr_vehicle_free(v);
}

/* y = a t + b with noise sigma: weighted residuals r_i = (a t_i + b - y_i)/sigma;
 * J = [t_i/sigma, 1/sigma]; cov = s^2 (J^T J)^-1, closed form for 2 x 2. */
static void test_statistics(void)
{
    sr_cal_problem *c = calloc(1, sizeof *c);
    c->np = 2;
    c->nres = 20;
    const double sigma = 0.5;
    double J[40], St = 0, Stt = 0, chi2 = 0;
    for (size_t i = 0; i < 20; i++) {
        double t = (double)i * 0.5;
        J[2 * i] = t / sigma;
        J[2 * i + 1] = 1 / sigma;
        St += t;
        Stt += t * t;
        double r = (i % 2 ? 1.0 : -1.0) * 1.5; /* residuals of the fit, chi2 = 20 * 2.25 */
        chi2 += r * r;
    }
    for (int j = 0; j < 2; j++) {
        snprintf(c->p[j].path, sizeof c->p[j].path, "p%d", j);
        c->p[j].lo = -100;
        c->p[j].hi = 100;
        c->p[j].value = 1.0;
    }
    sr_cal_statistics(c, J, chi2);
    double n = 20, det = (n * Stt - St * St) / pow(sigma, 4), s2 = chi2 / (n - 2);
    double var_a = s2 * (n / (sigma * sigma)) / det, var_b = s2 * (Stt / (sigma * sigma)) / det;
    TEST_ASSERT_NEAR(c->p[0].sd, sqrt(var_a), 1e-9 * sqrt(var_a));
    TEST_ASSERT_NEAR(c->p[1].sd, sqrt(var_b), 1e-9 * sqrt(var_b));
    double rho = -(St / (sigma * sigma)) / sqrt(n / (sigma * sigma) * Stt / (sigma * sigma));
    TEST_ASSERT_NEAR(c->corr[1], rho, 1e-9);
    /* Student t(18) 97.5 % = 2.100922 (tables) */
    TEST_ASSERT_NEAR(c->p[0].ci_hi - c->p[0].value, 2.100922 * c->p[0].sd, 1e-5 * c->p[0].sd);
    TEST_ASSERT(c->p[0].identifiable && c->p[1].identifiable);
    /* a zero column */
    for (size_t i = 0; i < 20; i++)
        J[2 * i + 1] = 0;
    sr_cal_statistics(c, J, chi2);
    TEST_ASSERT(c->p[0].identifiable && !c->p[1].identifiable);
    TEST_ASSERT(strstr(c->p[1].note, "zero") != NULL);
    /* two identical columns: near-singular, both named */
    for (size_t i = 0; i < 20; i++)
        J[2 * i + 1] = J[2 * i];
    sr_cal_statistics(c, J, chi2);
    TEST_ASSERT(!c->p[0].identifiable && !c->p[1].identifiable);
    TEST_ASSERT(strstr(c->p[0].note, "p1") != NULL);
    /* a fit better than its noise weights (chi2 < n - p): the noise covariance
     * itself, never narrower (s^2 floored at 1) */
    for (size_t i = 0; i < 20; i++)
        J[2 * i + 1] = 1 / sigma;
    sr_cal_statistics(c, J, chi2 * 0.1);
    TEST_ASSERT_NEAR(c->p[0].sd, sqrt(var_a / s2), 1e-9 * sqrt(var_a / s2));
    free(c->corr);
    free(c);
}

/* The segment-clustered sandwich (cal_stats.c) on one parameter, in closed
 * form: J^T J = sum j_i^2, V = G/(G-1) sum_s (sum_{i in s} j_i r_i)^2 /
 * (J^T J)^2, the interval t(G-1) sqrt(V) when wider than the noise's. Four
 * segments whose residuals share a sign within each (a profile error). */
static void test_cluster(void)
{
    sr_cal_problem *c = calloc(1, sizeof *c);
    c->np = 1;
    c->nruns = 8;
    c->nres = 40;
    c->res = calloc(40, sizeof *c->res);
    c->r_end = calloc(40, sizeof *c->r_end);
    double J[40], jj = 0, g[4] = {0}, chi2 = 0;
    const double shift[4] = {0.8, -0.5, 1.1, -0.9};
    for (size_t k = 0; k < 8; k++)
        snprintf(c->runs[k].segment, sizeof c->runs[k].segment, "S%zu", k % 4 + 1);
    for (size_t i = 0; i < 40; i++) {
        size_t k = i / 5;
        c->res[i].run = k;
        J[i] = 1.0 + 0.1 * (double)(i % 7);
        c->r_end[i] = shift[k % 4] + 0.2 * ((i % 3) - 1.0);
        jj += J[i] * J[i];
        g[k % 4] += J[i] * c->r_end[i];
        chi2 += c->r_end[i] * c->r_end[i];
    }
    snprintf(c->p[0].path, sizeof c->p[0].path, "p");
    c->p[0].lo = -100;
    c->p[0].hi = 100;
    c->p[0].value = 0;
    sr_cal_statistics(c, J, chi2);
    double V = 0;
    for (int q = 0; q < 4; q++)
        V += g[q] * g[q];
    V *= 4.0 / 3.0 / (jj * jj);
    double noise = sqrt(fmax(1.0, chi2 / 39.0) / jj);
    /* Student t 97.5 %: t(3) = 3.182446, t(39) = 2.022691 (tables) */
    TEST_ASSERT(3.182446 * sqrt(V) > 2.022691 * noise);
    TEST_ASSERT_NEAR(c->p[0].sd, sqrt(V), 1e-9 * sqrt(V));
    TEST_ASSERT_NEAR(c->p[0].ci_hi, 3.182446 * sqrt(V), 1e-5 * sqrt(V));
    /* three segments: too few clusters, the noise interval alone */
    for (size_t k = 0; k < 8; k++)
        snprintf(c->runs[k].segment, sizeof c->runs[k].segment, "S%zu", k % 3 + 1);
    sr_cal_statistics(c, J, chi2);
    TEST_ASSERT_NEAR(c->p[0].sd, noise, 1e-9 * noise);
    free(c->corr);
    free(c->res);
    free(c->r_end);
    free(c);
}

/* The median (speed and axle residuals) and the relative levels (spreads,
 * rms, band energies against the run's other channels) against values
 * written here: a median of a known sequence with spikes; four sines at
 * one frequency, amplitudes a_k, whose relative rms is ln a_k - mean ln a
 * (the filters' gain is common and cancels), and does not change when every
 * channel is scaled alike (a profile roughness factor); Azs against Azl
 * alone is ln(a_Azs/a_Azl)/2. */
static void test_median_relative(void)
{
    sr_run *r = sr_run_new("m");
    double *x = malloc(101 * sizeof *x);
    for (int i = 0; i < 101; i++)
        x[i] = i % 10 == 0 ? 50.0 : 2.0 + 0.01 * (i % 10); /* spikes every 10th */
    sr_run_adopt_channel(r, "phi_pb", "angular velocity", "rad/s", 100, 0, x, 101, NULL, NULL);
    sr_cal_resid q = {0};
    snprintf(q.channel, sizeof q.channel, "phi_pb");
    q.kind = SR_CAL_K_MEDIAN;
    q.t_lo = 0;
    q.t_hi = 1.0;
    /* 101 values: 90 of 2.01..2.09 (10 each), then 11 spikes; sorted, the
     * 51st is 2.06 (a mean would be 6.5) */
    TEST_ASSERT_NEAR(sr_cal_feature(&q, r), 2.06, 1e-12);
    sr_run_free(r);

    const char *names[4] = {"Azl", "phi_pc", "Azs", "Dcs"};
    const double a[4] = {2.0, 0.3, 3.0, 0.05};
    double first[4];
    for (int scale = 1; scale <= 2; scale++) {
        r = sr_run_new("rel");
        for (int k = 0; k < 4; k++) {
            double *y = malloc(5000 * sizeof *y);
            for (int i = 0; i < 5000; i++)
                y[i] = scale * a[k] * sin(2 * M_PI * 4.0 * i / 500.0 + k);
            sr_run_adopt_channel(r, names[k], "x", "-", 500, 0, y, 5000, NULL, NULL);
        }
        double lm = 0;
        for (int k = 0; k < 4; k++)
            lm += log(a[k]) / 4;
        for (int k = 0; k < 4; k++) {
            sr_cal_resid p = {.kind = SR_CAL_K_RMS, .t_lo = 3, .t_hi = 9, .npeer = 4};
            snprintf(p.channel, sizeof p.channel, "%s", names[k]);
            for (int m = 0; m < 4; m++)
                snprintf(p.peer[m], sizeof p.peer[m], "%s", names[m]);
            /* 5e-3: the 0.3 Hz high-pass, started 1 s before the window, has
             * not quite settled (each sine has its own phase) */
            double v = sr_cal_feature(&p, r);
            TEST_ASSERT_NEAR(v, log(a[k]) - lm, 5e-3);
            if (scale == 1)
                first[k] = v;
            else /* every channel x 2: a common factor cancels exactly */
                sr_check_close("relative rms, all channels doubled", v, first[k], 1e-12,
                               "the same value");
        }
        /* the seat's transmissibility (cal_resid.c): Azs against Azl alone,
         * ln(Azs/Azl)/2 whatever the other channels */
        sr_cal_resid t = {.kind = SR_CAL_K_RMS, .t_lo = 3, .t_hi = 9, .npeer = 2};
        snprintf(t.channel, sizeof t.channel, "Azs");
        snprintf(t.peer[0], sizeof t.peer[0], "Azs");
        snprintf(t.peer[1], sizeof t.peer[1], "Azl");
        TEST_ASSERT_NEAR(sr_cal_feature(&t, r), 0.5 * log(a[2] / a[0]), 5e-3);
        sr_run_free(r);
    }
}

static void test_broyden(void)
{
    enum { N = 5, P = 3 };
    sr_cal_problem *c = calloc(1, sizeof *c);
    sr_error err;
    cal_jac J;
    TEST_ASSERT(cal_jac_init(&J, N, P, &err) == SR_OK);
    double A[N][P], f[N], u[P] = {0.1, -0.2, 0.3};
    for (int i = 0; i < N; i++) {
        f[i] = 0.5 * i;
        for (int j = 0; j < P; j++) {
            A[i][j] = sin(1.0 + i + 3.0 * j);
            J.J[i * P + j] = cos(2.0 * i - j); /* a wrong start */
        }
    }
    memcpy(J.u, u, sizeof u);
    memcpy(J.f, f, sizeof f);
    J.valid = true;
    /* three orthogonal steps on the linear map f(u) = f0 + A (u - u0) */
    const double steps[P][P] = {{0.02, 0.01, 0}, {-0.01, 0.02, 0.03}, {0.03, -0.06, 0.05}};
    for (int k = 0; k < P; k++) {
        double Jold[N * P], u1[P], f1[N], v[P] = {0};
        memcpy(Jold, J.J, sizeof Jold);
        for (int j = 0; j < P; j++)
            u1[j] = J.u[j] + steps[k][j];
        for (int i = 0; i < N; i++) {
            f1[i] = f[i];
            for (int j = 0; j < P; j++)
                f1[i] += A[i][j] * (u1[j] - u[j]);
        }
        double df[N];
        for (int i = 0; i < N; i++)
            df[i] = f1[i] - J.f[i];
        TEST_ASSERT(cal_jac_broyden(c, &J, u1, f1));
        /* v orthogonal to this step: (steps[k] x e_z) */
        v[0] = steps[k][1];
        v[1] = -steps[k][0];
        for (int i = 0; i < N; i++) {
            double sec = 0, keep = 0, keep_old = 0;
            for (int j = 0; j < P; j++) {
                sec += J.J[i * P + j] * steps[k][j];
                keep += J.J[i * P + j] * v[j];
                keep_old += Jold[i * P + j] * v[j];
            }
            TEST_ASSERT_NEAR(sec, df[i], 1e-13);
            TEST_ASSERT_NEAR(keep, keep_old, 1e-13);
        }
    }
    for (int i = 0; i < N; i++)
        for (int j = 0; j < P; j++)
            TEST_ASSERT_NEAR(J.J[i * P + j], A[i][j], 1e-12);
    TEST_ASSERT(c->jac_broyden == P && J.updates == P);
    /* a zero step changes nothing */
    TEST_ASSERT(!cal_jac_broyden(c, &J, J.u, J.f));
    cal_jac_free(&J);
    free(c);
}

int main(void)
{
    sr_test_begin("calibrate_units");
    test_band();
    test_transform();
    test_parse();
    test_statistics();
    test_cluster();
    test_median_relative();
    test_broyden();
    return sr_test_end();
}
