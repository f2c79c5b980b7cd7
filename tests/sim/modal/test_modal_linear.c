/* test_modal_linear.c — the 2-DOF pitch-bounce model of eq. 4.1 against the
 * seed's Table 4.6 and the linear-theory columns of Table 4.8, and its
 * closed-form solution against the defining equations. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "snowride/modal.h"
#include "testlib.h"

/* Half a unit in the last printed digit: what "to its printed digits" means. */
static void check_printed(const char *what, double got, double printed, double last_digit)
{
    sr_check_close(what, got, printed, 0.5 * last_digit, "seed value rounded to its printed digits");
}

/* The eigen-equation residual (K - w^2 M) v = 0 for v = (shape, 1). */
static double residual(const sr_pb2_params *p, const sr_pb2_mode *md)
{
    double b = p->d - p->a;
    double k11 = p->kf + p->kr, k12 = p->a * p->kf - b * p->kr;
    double k22 = p->a * p->a * p->kf + b * b * p->kr;
    double l = md->omega * md->omega;
    double r1 = (k11 - p->m * l) * md->shape + k12;
    double r2 = k12 * md->shape + (k22 - p->i * l);
    return fmax(fabs(r1) / k11, fabs(r2) / k22);
}

int main(void)
{
    sr_test_begin("modal_linear");
    sr_pb2_params p;
    sr_pb2_modes m;
    sr_error err;

    /* Table 4.6: 8.782 rad/s [1.398 Hz], -2.74 m/rad; 12.47 rad/s [1.985 Hz], 0.129 m/rad. */
    sr_pb2_default(&p);
    SR_CHECK(sr_pb2_modes_solve(&p, &m, &err) == SR_OK, "Table 4.5 solves");
    check_printed("T4.6 mode 1 omega", m.mode[0].omega, 8.782, 0.001);
    check_printed("T4.6 mode 1 Hz", m.mode[0].freq, 1.398, 0.001);
    check_printed("T4.6 mode 1 shape", m.mode[0].shape, -2.74, 0.01);
    check_printed("T4.6 mode 2 omega", m.mode[1].omega, 12.47, 0.01);
    check_printed("T4.6 mode 2 Hz", m.mode[1].freq, 1.985, 0.001);
    check_printed("T4.6 mode 2 shape", m.mode[1].shape, 0.129, 0.001);
    SR_CHECK(m.mode[0].bounce_dominant && !m.mode[1].bounce_dominant,
             "mode 1 bounce-dominant, mode 2 pitch-dominant (Table 4.6 descriptions)");
    /* k^2/(ab): k^2 = I/m = 0.35380, ab = 0.61071 -> 0.5793 (the seed's "about
     * 0.61" is ab itself). */
    sr_check_close("k2/ab", m.k2ab, 108.78 / 307.46 / (1.0506 * 0.5813), 1e-12, "definition");
    for (int j = 0; j < 2; j++) {
        char what[64];
        snprintf(what, sizeof what, "eq. 4.1 residual mode %d", j + 1);
        sr_check_close(what, residual(&p, &m.mode[j]), 0.0, 1e-12, "closed form is exact");
        snprintf(what, sizeof what, "pitch centre = -shape, mode %d", j + 1);
        sr_check_close(what, m.mode[j].pitch_centre, -m.mode[j].shape, 0.0, "geometry");
    }
    /* M-orthogonality of the two modes: m Z1 Z2 + I phi1 phi2 = 0. */
    sr_check_close("M-orthogonality", p.m * m.mode[0].shape * m.mode[1].shape + p.i, 0.0,
                   1e-9 * p.i, "eigenvectors of a symmetric pencil");

    /* Table 4.8 linear theory. */
    struct { const char *cfg; double f1, f2, df1, df2; sr_shape_kind k1, k2; double s1, s2, ds1, ds2; } t48[] = {
        {"original", 1.398, 1.985, 0.001, 0.001, SR_SHAPE_FINITE, SR_SHAPE_FINITE, -2.74, 0.129, 0.01, 0.001},
        {"uncoupled", 1.429, 1.9413, 0.001, 0.0001, SR_SHAPE_INFINITE, SR_SHAPE_ZERO, 0, 0, 0, 0},
        {"k2ab1", 1.3452, 1.570, 0.0001, 0.001, SR_SHAPE_FINITE, SR_SHAPE_FINITE, -1.0506, 0.5813, 0.0001, 0.0001},
        {"uncoupled-k2ab1", 1.429, 1.429, 0.001, 0.001, SR_SHAPE_ANY, SR_SHAPE_ANY, 0, 0, 0, 0},
        {"a125", 1.2914, 2.5877, 0.0001, 0.0001, SR_SHAPE_FINITE, SR_SHAPE_FINITE, -1.7391, 0.14026, 0.0001, 0.00001},
    };
    for (size_t k = 0; k < sizeof t48 / sizeof t48[0]; k++) {
        char what[96];
        SR_CHECK(sr_pb2_config(t48[k].cfg, &p, &err) == SR_OK, "config %s", t48[k].cfg);
        SR_CHECK(sr_pb2_modes_solve(&p, &m, &err) == SR_OK, "config %s solves", t48[k].cfg);
        snprintf(what, sizeof what, "T4.8 %s f1", t48[k].cfg);
        check_printed(what, m.mode[0].freq, t48[k].f1, t48[k].df1);
        snprintf(what, sizeof what, "T4.8 %s f2", t48[k].cfg);
        check_printed(what, m.mode[1].freq, t48[k].f2, t48[k].df2);
        SR_CHECK(m.mode[0].kind == t48[k].k1 && m.mode[1].kind == t48[k].k2,
                 "T4.8 %s shape kinds %d %d (want %d %d)", t48[k].cfg, m.mode[0].kind,
                 m.mode[1].kind, t48[k].k1, t48[k].k2);
        if (t48[k].k1 == SR_SHAPE_FINITE) {
            snprintf(what, sizeof what, "T4.8 %s shape 1", t48[k].cfg);
            check_printed(what, m.mode[0].shape, t48[k].s1, t48[k].ds1);
            snprintf(what, sizeof what, "T4.8 %s shape 2", t48[k].cfg);
            check_printed(what, m.mode[1].shape, t48[k].s2, t48[k].ds2);
        }
        if (t48[k].k1 == SR_SHAPE_INFINITE)
            SR_CHECK(isinf(m.mode[0].shape) && m.mode[1].shape == 0.0,
                     "uncoupled: shapes are infinite and zero, not huge numbers");
    }

    /* --set and admissibility. */
    sr_pb2_default(&p);
    SR_CHECK(sr_pb2_set(&p, "kf=20000", &err) == SR_OK && p.kf == 20000, "--set kf");
    SR_CHECK(sr_pb2_set(&p, "k2ab=1", &err) == SR_OK &&
                 fabs(p.i - p.m * p.a * (p.d - p.a)) < 1e-12, "--set k2ab");
    SR_CHECK(sr_pb2_set(&p, "zz=1", &err) == SR_E_NOTFOUND, "unknown key rejected: %s", err.what);
    SR_CHECK(sr_pb2_set(&p, "kf=abc", &err) == SR_E_INVALID, "bad number rejected: %s", err.what);
    sr_pb2_default(&p);
    p.kf = 0;
    p.kr = 0;
    SR_CHECK(sr_pb2_modes_solve(&p, &m, &err) == SR_E_RANGE && strstr(err.what, "no static equilibrium"),
             "no springs -> no static equilibrium: %s", err.what);
    sr_pb2_default(&p);
    p.kf = -20000;
    SR_CHECK(sr_pb2_check(&p, &err) == SR_E_RANGE, "negative front stiffness: %s", err.what);
    sr_pb2_default(&p);
    p.a = 2.0;
    SR_CHECK(sr_pb2_check(&p, &err) == SR_E_RANGE, "a beyond d rejected: %s", err.what);

    /* Analytic FRF: at f -> 0 the frame follows the ground (Hz = 1, Hphi = 0
     * under bounce input); under pitch input (z_f = 1, z_r = -1) the frame
     * takes the ground's slope: phi_c = -(z_f - z_r)/d = -2/d (nose-down +). */
    sr_pb2_default(&p);
    double complex hz, hp;
    sr_pb2_frf(&p, 1e-6, 1.0, &hz, &hp);
    sr_check_close("FRF static bounce Hz", creal(hz), 1.0, 1e-9, "quasi-static");
    sr_check_close("FRF static bounce Hphi", cabs(hp), 0.0, 1e-9, "quasi-static");
    sr_pb2_frf(&p, 1e-6, -1.0, &hz, &hp);
    sr_check_close("FRF static pitch Hphi", creal(hp), -2.0 / p.d, 1e-9, "rigid rotation");
    sr_check_close("FRF static pitch Hz", creal(hz), 1.0 - 2.0 * p.a / p.d, 1e-9,
                   "CM height on the line between the contacts");
    return sr_test_end();
}
