/* laws.c — scalar force laws: ADAMS STEP (eq. 3.17, REFERENCE.md), the
 * traction law (eqs. 3.15-3.16), point tables, and the coil-over-shock unit
 * (coil with preload, polytropic gas spring, damper table, stops). */
#include <math.h>
#include "sim_internal.h"

double sr_adams_step(double x, double x0, double h0, double x1, double h1, double *dstep)
{
    if (dstep) {
        double L = x1 - x0, u = (x - x0) / L;
        *dstep = x <= x0 || x >= x1 ? 0.0 : (h1 - h0) * 6.0 * u * (1.0 - u) / L;
    }
    return sr_step_value(x, x0, h0, x1, h1);
}

/* eq. 3.16. The two branches meet at gamma = 0, where both vanish
 * (5000/2 - 2500 = 0, 5200/2 - 2600 = 0): continuity near zero slip. */
double sr_traction_force(double gamma, double N)
{
    if (gamma < -1.0)
        gamma = -1.0;
    if (gamma > 7.0)
        gamma = 7.0;
    if (N < 0.0)
        N = 0.0;
    if (gamma < 0.0)
        return 0.5 * (5000.0 / (1.0 + exp(-6.0 * gamma)) - 2500.0 - 111.5 * gamma) * (1.0 - exp(-N / 150.0));
    return 1.4 * (5200.0 / (1.0 + exp(-9.0 * gamma)) - 2600.0 - 111.5 * gamma) /
           (1.0 + exp(-0.005 * (N - 800.0)));
}

/* eq. 3.15 with the denominator sqrt(Vx^2 + v_eps^2), so that the ratio
 * stays finite at rest and is 0 when both speeds vanish; at 15 m/s and
 * v_eps = 0.5 m/s the change is 6e-4 relative. The denominator is positive
 * for either sign of Vx, so the ratio has the sign of the slip velocity
 * r w - Vx and eq. 3.16's force pushes the belt's way relative to the snow:
 * a locked track sliding backwards is pushed forwards. (Keeping the sign of
 * Vx there made the force of a braked track push a vehicle that had crept
 * backwards further back, and a stop was unstable.) The model has no reverse
 * gear; backwards motion is only ever a slide. */
double sr_slip_ratio(double belt_speed, double vx, double v_eps)
{
    double den = sqrt(vx * vx + v_eps * v_eps);
    double g = (belt_speed - vx) / den;
    if (g < -1.0)
        g = -1.0;
    if (g > 7.0)
        g = 7.0;
    return g;
}

double sr_curve_eval(const sr_curve *c, double x)
{
    int n = (int)c->n, i = 0;
    if (x <= c->x[0])
        i = 0;
    else if (x >= c->x[n - 1])
        i = n - 2;
    else
        while (i < n - 2 && x > c->x[i + 1])
            i++;
    double s = (c->y[i + 1] - c->y[i]) / (c->x[i + 1] - c->x[i]);
    return c->y[i] + s * (x - c->x[i]);
}

/* int_0^x of the piecewise-linear curve (for the seat potential). */
double sr_curve_integral(const sr_curve *c, double x)
{
    /* Simpson on each linear piece is exact; integrate in small pieces
     * through the breakpoints between 0 and x. */
    double a = 0.0, b = x, sgn = 1.0, sum = 0.0;
    if (b < a) {
        double t = a;
        a = b;
        b = t;
        sgn = -1.0;
    }
    double cur = a;
    int n = (int)c->n;
    for (int i = 0; i <= n; i++) {
        double nxt = i < n ? c->x[i] : b;
        if (nxt <= cur)
            continue;
        if (nxt > b)
            nxt = b;
        sum += 0.5 * (nxt - cur) * (sr_curve_eval(c, cur) + sr_curve_eval(c, nxt));
        cur = nxt;
        if (cur >= b)
            break;
    }
    if (cur < b)
        sum += 0.5 * (b - cur) * (sr_curve_eval(c, cur) + sr_curve_eval(c, b));
    return sgn * sum;
}

/* Polytropic gas spring: F = p A (V / (V - A x))^n (the damper's gas charge
 * stiffens with stroke, §4.2 "exponential function of piston displacement"). */
static double gas_force(const sr_shock_p *sp, double x)
{
    double A = sp->gas_area, V = sp->gas_volume;
    double xm = 0.9 * V / (A > 0 ? A : 1.0);
    if (x > xm)
        x = xm;
    return sp->gas_pressure * A * pow(V / (V - A * x), sp->gas_exponent);
}

static double gas_energy(const sr_shock_p *sp, double x)
{
    double A = sp->gas_area, V = sp->gas_volume, n = sp->gas_exponent;
    if (A <= 0 || sp->gas_pressure <= 0)
        return 0.0;
    if (fabs(n - 1.0) < 1e-12)
        return -sp->gas_pressure * V * log((V - A * x) / V);
    return sp->gas_pressure * pow(V, n) / (n - 1.0) * (pow(V - A * x, 1.0 - n) - pow(V, 1.0 - n));
}

/* One unit: x stroke (m, + compression), xd stroke speed. Static part:
 * preload + gas(0) + scale (rate x + gas(x) - gas(0)) on 0 <= x, plus the
 * bump stop beyond travel; below zero the top-out stop (preload and gas at
 * zero stroke held, falling with topout_k). Preloads do not scale (§5.2).
 * The bump stop (sr_bump_force) is the rubber's last bump_length of the
 * stroke, solid at travel. */
/* A rubber bump stop compresses towards its solid height: the force of a
 * stop of free length L grows as k pen / (1 - pen/L) (tangent k at contact,
 * unbounded at pen = L), so the unit cannot pass its full stroke (issue 17:
 * the centre unit travelled 128 mm on its 90 mm with a linear stop). Past
 * 99.9 % of L (force 1000 k L) it continues along its tangent there (1e6 k)
 * so that a trial step of the integrator beyond solid stays finite; with
 * 97 % (1100 k) a landing pushed the centre unit 2 mm past solid. */
#define SR_BUMP_U 0.999
#define SR_BUMP_DAMP_RAMP 0.005 /* m */
double sr_bump_force(double k, double L, double pen)
{
    if (pen <= 0)
        return 0.0;
    if (L <= 0)
        return k * pen;
    double u = pen / L;
    if (u < SR_BUMP_U)
        return k * pen / (1.0 - u);
    double kt = k / ((1.0 - SR_BUMP_U) * (1.0 - SR_BUMP_U));
    return k * SR_BUMP_U * L / (1.0 - SR_BUMP_U) + kt * (pen - SR_BUMP_U * L);
}

double sr_bump_potential(double k, double L, double pen)
{
    if (pen <= 0)
        return 0.0;
    if (L <= 0)
        return 0.5 * k * pen * pen;
    double u = pen / L;
    /* integral of k p / (1 - p/L) dp = k L^2 (-ln(1 - u) - u) */
    if (u < SR_BUMP_U)
        return k * L * L * (-log1p(-u) - u);
    double V9 = k * L * L * (-log1p(-SR_BUMP_U) - SR_BUMP_U), dp = pen - SR_BUMP_U * L;
    double kt = k / ((1.0 - SR_BUMP_U) * (1.0 - SR_BUMP_U));
    return V9 + k * SR_BUMP_U * L / (1.0 - SR_BUMP_U) * dp + 0.5 * kt * dp * dp;
}

double sr_axle_speed_max(const sr_vparams *p)
{
    return p->engine_max_speed / (p->cvt_high_ratio * p->chaincase_ratio);
}

double sr_shock_force(const sr_shock_p *sp, double x, double xd, bool damping)
{
    double g0 = sp->gas_pressure * sp->gas_area;
    double F;
    if (x >= 0) {
        F = sp->preload + g0 + sp->scale * (sp->rate * x + gas_force(sp, x) - g0);
        double pen = x - (sp->travel - sp->bump_length);
        double Fb = sr_bump_force(sp->bump_k, sp->bump_length, pen);
        /* ADAMS IMPACT (REFERENCE.md): damping STEP-ramped over the first
         * SR_BUMP_DAMP_RAMP of penetration; the stop never pulls */
        if (damping && pen > 0 && sp->bump_c > 0) {
            Fb += sr_step_value(pen, 0.0, 0.0, SR_BUMP_DAMP_RAMP, sp->bump_c) * xd;
            if (Fb < 0)
                Fb = 0;
        }
        F += Fb;
    } else {
        F = sp->preload + g0 + sp->topout_k * x;
    }
    if (damping)
        F += sp->damper_scale * sr_curve_eval(&sp->damper, xd);
    return F;
}

double sr_shock_potential(const sr_shock_p *sp, double x)
{
    double g0 = sp->gas_pressure * sp->gas_area;
    if (x < 0)
        return (sp->preload + g0) * x + 0.5 * sp->topout_k * x * x;
    double V = (sp->preload + g0) * x + sp->scale * (0.5 * sp->rate * x * x + gas_energy(sp, x) - g0 * x);
    V += sr_bump_potential(sp->bump_k, sp->bump_length, x - (sp->travel - sp->bump_length));
    return V;
}
