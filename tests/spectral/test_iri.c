/* test_iri.c — the International Roughness Index (ASTM E1926) against
 * (1) an independent integration written here: the displacement form of the
 * golden-car quarter car driven by the 250 mm moving average of the profile
 * (piecewise linear in time), integrated by GSL's rk8pd ODE stepper to
 * 1e-13, sampled at the same points — the library uses the slope form and
 * the state-transition matrix instead; on a synthetic Table 2.5 trail at
 * 0.05 m and a road-like profile at 0.25 m;
 * (2) the closed form of a sine y = A sin(2 pi x / L): in steady state the
 * rectified slope averages to (2/pi) * kappa * A * G * |Hrel(omega)|, with
 * kappa = 2 pi / L, omega = kappa v, G the moving average's gain and Hrel
 * the quarter car's suspension-stroke response solved here from its two
 * equations in complex arithmetic;
 * (3) per-100 m values continue the car across boundaries (the mean of two
 * halves is the whole) and a too-short or too-coarse profile is refused. */
#include <complex.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "snowride/iri.h"
#include "snowride/synth.h"
#include "testlib.h"

#define PI 3.14159265358979323846

typedef struct {
    double y0, rate; /* input elevation y(t) = y0 + rate * (t - t0) over the interval */
    double t0;
} ode_in;

static int rhs(double t, const double x[], double f[], void *params)
{
    const ode_in *in = params;
    double y = in->y0 + in->rate * (t - in->t0);
    const double k1 = 653.0, k2 = 63.3, c = 6.0, mu = 0.15; /* E1926 golden car */
    f[0] = x[1];
    f[1] = -c * (x[1] - x[3]) - k2 * (x[0] - x[2]);
    f[2] = x[3];
    f[3] = (c * (x[1] - x[3]) + k2 * (x[0] - x[2]) - k1 * (x[2] - y)) / mu;
    return GSL_SUCCESS;
}

/* The rectified slope by ODE integration; returns the worst difference from
 * the library's relative to the library's mean. */
static double ode_check(const double *z, size_t n, double dx, const sr_iri_rs *lib)
{
    const double v = 80.0 / 3.6, dt = dx / v;
    size_t k = (size_t)fmax(1.0, floor(0.25 / dx + 0.5)), i11 = (size_t)floor(11.0 / dx + 0.5);
    size_t m = n - k + 1;
    double *ps = malloc(m * sizeof *ps);
    for (size_t i = 0; i < m; i++) {
        double s = 0.0;
        for (size_t j = 0; j < k; j++)
            s += z[i + j];
        ps[i] = s / (double)k;
    }
    double s11 = (z[i11] - z[0]) / ((double)i11 * dx);
    double x[4] = {ps[0], v * s11, ps[0], v * s11}, worst = 0.0, mean = 0.0;
    ode_in in = {0, 0, 0};
    gsl_odeiv2_system sys = {rhs, NULL, 4, &in};
    gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, dt / 4, 1e-13, 1e-13);
    for (size_t i = 0; i + 1 < m && i < lib->n; i++) {
        in.t0 = (double)i * dt;
        in.y0 = ps[i];
        in.rate = (ps[i + 1] - ps[i]) / dt;
        double t = in.t0;
        gsl_odeiv2_driver_reset(d);
        int st = gsl_odeiv2_driver_apply(d, &t, in.t0 + dt, x);
        if (st != GSL_SUCCESS)
            return INFINITY;
        double rs = fabs(x[1] - x[3]) / v;
        worst = fmax(worst, fabs(rs - lib->rs[i]));
        mean += lib->rs[i] / (double)lib->n;
    }
    gsl_odeiv2_driver_free(d);
    free(ps);
    return worst / mean;
}

static double closed_form_sine(double A, double L, double dx)
{
    const double k1 = 653.0, k2 = 63.3, c = 6.0, mu = 0.15, v = 80.0 / 3.6;
    double kappa = 2 * PI / L, w = kappa * v;
    double complex a11 = -w * w + I * w * c + k2, a12 = -(I * w * c + k2);
    double complex a22 = -mu * w * w + I * w * c + k2 + k1;
    /* [a11 a12; a12 a22] [Zs; Zu] = [0; k1 Y], Y = 1 */
    double complex det = a11 * a22 - a12 * a12;
    double complex zs = -a12 * k1 / det, zu = a11 * k1 / det;
    size_t k = (size_t)fmax(1.0, floor(0.25 / dx + 0.5));
    double g = fabs(sin(0.5 * (double)k * kappa * dx) / ((double)k * sin(0.5 * kappa * dx)));
    return 1000.0 * (2.0 / PI) * kappa * A * g * cabs(zs - zu);
}

int main(void)
{
    sr_test_begin("spectral_iri");
    gsl_set_error_handler_off();
    sr_error err;
    sr_error_clear(&err);
    static const double spacing[2] = {0.05, 0.25};
    for (int s = 0; s < 2; s++) {
        double dx = spacing[s];
        size_t n = (size_t)(400.0 / dx);
        double *z = malloc(n * sizeof *z);
        sr_powerlaw law = sr_powerlaw_trail(SR_TRAIL_MEAN);
        sr_synth_opts so;
        sr_synth_opts_default(&so);
        so.seed = 31 + (uint64_t)s;
        SR_CHECK(sr_synth_powerlaw(&law, dx, n, &so, z, &err) == SR_OK, "synth");
        sr_iri_rs r;
        SR_CHECK(sr_iri_rectified_slope(z, n, 0.0, dx, &r, &err) == SR_OK, "IRI at dx %g (%s)", dx, err.what);
        double rel = ode_check(z, n, dx, &r);
        SR_CHECK(rel < 1e-6, "dx %g: state transition = GSL rk8pd ODE (worst %.2g of the mean RS)", dx, rel);
        double a = sr_iri_over(&r, 0, 100, NULL), b = sr_iri_over(&r, 100, 200, NULL);
        double ab = sr_iri_over(&r, 0, 200, NULL);
        size_t c1, c2;
        sr_iri_over(&r, 0, 100, &c1);
        sr_iri_over(&r, 100, 200, &c2);
        sr_check_close("halves", ab, (a * (double)c1 + b * (double)c2) / (double)(c1 + c2), 1e-12,
                       "per-100 m values continue across the boundary");
        printf("trail (Table 2.5 mean) at dx %.2f: IRI %.2f m/km over 400 m\n", dx,
               sr_iri_over(&r, 0, 1e9, NULL));
        sr_iri_rs_free(&r);
        free(z);
    }

    /* Sine of 5 mm amplitude, wavelengths 2, 5, 15 m, 1 km at 0.05 m. */
    static const double lambda[3] = {2.0, 5.0, 15.0};
    for (int j = 0; j < 3; j++) {
        double dx = 0.05, A = 0.005;
        size_t n = (size_t)(1000.0 / dx) + 1;
        double *z = malloc(n * sizeof *z);
        for (size_t i = 0; i < n; i++)
            z[i] = A * sin(2 * PI * (double)i * dx / lambda[j]);
        sr_iri_rs r;
        SR_CHECK(sr_iri_rectified_slope(z, n, 0.0, dx, &r, &err) == SR_OK, "IRI of a sine");
        double want = closed_form_sine(A, lambda[j], dx), worst = 0.0;
        for (double x = 300.0; x < 900.0; x += 100.0)
            worst = fmax(worst, fabs(sr_iri_over(&r, x, x + 90.0, NULL) / want - 1.0));
        SR_CHECK(worst < 5e-3, "sine L %g m: per-90 m IRI = closed form %.4f m/km (worst %.2g)",
                 lambda[j], want, worst);
        sr_iri_rs_free(&r);
        free(z);
    }

    double z[100] = {0};
    sr_iri_rs r;
    SR_CHECK(sr_iri_rectified_slope(z, 100, 0.0, 0.05, &r, &err) == SR_E_RANGE, "5 m refused: %s", err.what);
    SR_CHECK(sr_iri_rectified_slope(z, 100, 0.0, 0.5, &r, &err) == SR_E_RANGE, "0.5 m spacing refused: %s", err.what);
    return sr_test_end();
}
