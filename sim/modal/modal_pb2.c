/* modal_pb2.c — the linear pitch-bounce model of seed §4.3.3 (Fig. 4.11,
 * eq. 4.1): parameters (Table 4.5), the configurations of Table 4.8, its
 * undamped natural modes in closed form and its damped steady-state FRF.
 *
 * With q = (Z, phi), eq. 4.1 is (K - w^2 M) q = 0 with M = diag(m, I) and
 *   K = [ Kf+Kr          a Kf - b Kr     ]     b = d - a
 *       [ a Kf - b Kr    a^2 Kf + b^2 Kr ]
 * The 2x2 generalised eigenproblem has the closed form
 *   m I L^2 - (K11 I + K22 m) L + det K = 0,   L = w^2,
 * and the mode shape Z/phi = -K12/(K11 - m L) (first row). */
#include "snowride/modal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void sr_pb2_default(sr_pb2_params *p)
{
    /* Table 4.5 */
    p->kf = 10658.0;
    p->kr = 14141.0;
    p->d = 1.6319;
    p->a = 1.0506;
    p->m = 307.46;
    p->i = 108.78;
    p->cf = 0.0;
    p->cr = 0.0;
}

static const char *const config_names[] = {"original", "uncoupled", "k2ab1", "uncoupled-k2ab1",
                                           "a125", NULL};

const char *const *sr_pb2_config_names(void) { return config_names; }

/* Static uncoupling: a Kf = (d - a) Kr  <=>  a = d Kr / (Kf + Kr). */
static void make_uncoupled(sr_pb2_params *p) { p->a = p->d * p->kr / (p->kf + p->kr); }

static void set_k2ab(sr_pb2_params *p, double k2ab) { p->i = k2ab * p->m * p->a * (p->d - p->a); }

sr_status sr_pb2_config(const char *name, sr_pb2_params *p, sr_error *err)
{
    sr_pb2_default(p);
    if (!strcmp(name, "original"))
        return SR_OK;
    if (!strcmp(name, "uncoupled")) {
        make_uncoupled(p);
        return SR_OK;
    }
    if (!strcmp(name, "k2ab1")) {
        set_k2ab(p, 1.0);
        return SR_OK;
    }
    if (!strcmp(name, "uncoupled-k2ab1")) {
        make_uncoupled(p);
        set_k2ab(p, 1.0);
        return SR_OK;
    }
    if (!strcmp(name, "a125")) {
        /* Table 4.8 last row: "a = 1.25 & k^2/ab = 0.511". Its printed
         * shape 0.14026 m/rad needs I = 75 kg m^2 (k^2/ab = 0.51099, printed
         * rounded); I = 0.511 m a b = 75.0014 would give 0.140266. */
        p->a = 1.25;
        p->i = 75.0;
        return SR_OK;
    }
    return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                        "unknown 2-DOF configuration '%s' (expected original, uncoupled, k2ab1, "
                        "uncoupled-k2ab1 or a125)",
                        name);
}

sr_status sr_pb2_set(sr_pb2_params *p, const char *assignment, sr_error *err)
{
    const char *eq = strchr(assignment, '=');
    if (!eq || eq == assignment)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "--set '%s': expected KEY=VALUE (keys kf kr d a m i cf cr k2ab)",
                            assignment);
    size_t klen = (size_t)(eq - assignment);
    char *end = NULL;
    double v = strtod(eq + 1, &end);
    if (end == eq + 1 || *end != '\0' || !isfinite(v))
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "--set '%s': '%s' is not a finite number", assignment, eq + 1);
    struct {
        const char *key;
        double *field;
    } keys[] = {{"kf", &p->kf}, {"kr", &p->kr}, {"d", &p->d},   {"a", &p->a},
                {"m", &p->m},   {"i", &p->i},   {"cf", &p->cf}, {"cr", &p->cr}};
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        if (strlen(keys[k].key) == klen && !strncmp(assignment, keys[k].key, klen)) {
            *keys[k].field = v;
            return SR_OK;
        }
    }
    if (klen == 4 && !strncmp(assignment, "k2ab", 4)) {
        set_k2ab(p, v);
        return SR_OK;
    }
    return sr_error_set(err, SR_E_NOTFOUND, NULL, -1, -1,
                        "--set '%s': unknown key '%.*s' (keys kf kr d a m i cf cr k2ab)",
                        assignment, (int)klen, assignment);
}

static void stiffness(const sr_pb2_params *p, double *k11, double *k12, double *k22)
{
    double b = p->d - p->a;
    *k11 = p->kf + p->kr;
    *k12 = p->a * p->kf - b * p->kr;
    *k22 = p->a * p->a * p->kf + b * b * p->kr;
}

sr_status sr_pb2_check(const sr_pb2_params *p, sr_error *err)
{
    if (!(p->m > 0) || !(p->i > 0))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "2-DOF model: mass m = %g kg and inertia i = %g kg m^2 must be > 0",
                            p->m, p->i);
    if (!(p->d > 0) || !(p->a > 0) || !(p->a < p->d))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "2-DOF model: need 0 < a < d (a = %g m, d = %g m): the sprung CM "
                            "must lie between the ski pivot and the rail centre of pressure",
                            p->a, p->d);
    if (!(p->cf >= 0) || !(p->cr >= 0))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "2-DOF model: damping cf = %g, cr = %g N s/m must be >= 0", p->cf,
                            p->cr);
    double k11, k12, k22;
    stiffness(p, &k11, &k12, &k22);
    if (!(k11 > 0) || !(k11 * k22 - k12 * k12 > 0))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "2-DOF model has no static equilibrium: its stiffness matrix is not "
                            "positive definite (kf = %g N/m, kr = %g N/m)",
                            p->kf, p->kr);
    return SR_OK;
}

sr_status sr_pb2_modes_solve(const sr_pb2_params *p, sr_pb2_modes *out, sr_error *err)
{
    sr_status s = sr_pb2_check(p, err);
    if (s != SR_OK)
        return s;
    double k11, k12, k22;
    stiffness(p, &k11, &k12, &k22);
    double b = p->d - p->a;
    double k2 = p->i / p->m;
    out->k2ab = k2 / (p->a * b);
    out->coupling = k12 / sqrt(k11 * k22);

    /* Roots of m I L^2 - (K11 I + K22 m) L + det K = 0, written with the
     * uncoupled frequencies l1 = K11/m, l2 = K22/I to keep the
     * discriminant accurate: L = (l1 + l2)/2 -+ sqrt(((l1 - l2)/2)^2 + K12^2/(m I)). */
    double l1 = k11 / p->m, l2 = k22 / p->i;
    double mean = 0.5 * (l1 + l2);
    double half = 0.5 * (l1 - l2);
    double r = sqrt(half * half + k12 * k12 / (p->m * p->i));
    double lam[2] = {mean - r, mean + r};
    bool uncoupled = fabs(out->coupling) < SR_PB2_UNCOUPLED_TOL;
    bool degenerate = r < SR_PB2_DEGENERATE_TOL * mean;
    for (int j = 0; j < 2; j++) {
        sr_pb2_mode *md = &out->mode[j];
        md->omega = sqrt(lam[j]);
        md->freq = md->omega / (2.0 * M_PI);
        if (degenerate) {
            md->kind = SR_SHAPE_ANY;
            md->shape = NAN;
            md->pitch_centre = NAN;
            md->bounce_dominant = (j == 0);
            continue;
        }
        if (uncoupled) {
            /* Which uncoupled frequency is this root? */
            bool is_bounce = fabs(lam[j] - l1) <= fabs(lam[j] - l2);
            md->kind = is_bounce ? SR_SHAPE_INFINITE : SR_SHAPE_ZERO;
            md->shape = is_bounce ? INFINITY : 0.0;
            md->pitch_centre = is_bounce ? NAN : 0.0;
            md->bounce_dominant = is_bounce;
            continue;
        }
        /* Of the two rows, use the better conditioned one. */
        double r1 = k11 - p->m * lam[j];
        double r2 = k22 - p->i * lam[j];
        md->shape = fabs(r1) >= fabs(r2) ? -k12 / r1 : -r2 / k12;
        md->kind = SR_SHAPE_FINITE;
        md->pitch_centre = -md->shape;
        md->bounce_dominant = fabs(md->shape) > sqrt(k2);
    }
    return SR_OK;
}

void sr_pb2_frf(const sr_pb2_params *p, double freq, double rear_sign, double complex *hz,
                double complex *hphi)
{
    /* MODEL.md signs (phi_c nose-down +): front contact at Z - a phi_c, rear
     * at Z + b phi_c. Ground z_f = 1, z_r = rear_sign (complex amplitudes):
     *   (-w^2 M + j w C + K) q = (K_g + j w C_g) z. */
    double w = 2.0 * M_PI * freq;
    double b = p->d - p->a;
    double complex kf = p->kf + I * w * p->cf;
    double complex kr = p->kr + I * w * p->cr;
    double complex a11 = kf + kr - w * w * p->m;
    double complex a12 = -p->a * kf + b * kr;
    double complex a22 = p->a * p->a * kf + b * b * kr - w * w * p->i;
    double complex f1 = kf + rear_sign * kr;
    double complex f2 = -p->a * kf + rear_sign * b * kr;
    double complex det = a11 * a22 - a12 * a12;
    *hz = (f1 * a22 - a12 * f2) / det;
    *hphi = (a11 * f2 - a12 * f1) / det;
}
