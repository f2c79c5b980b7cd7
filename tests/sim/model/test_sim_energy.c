/* test_sim_energy — the first check of M(q), h and Q (MODEL.md): with every
 * non-conservative element off (damping, friction, traction, transient
 * track tensions, aero, drive), 5 s of free motion from a perturbed state
 * that keeps the snow contact springs working must conserve the total
 * mechanical energy (kinetic + gravity + springs + stops + contact
 * stiffness + pretension x belt length). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "snowride/sim.h"
#include "testlib.h"

/* Required by issue 6: relative drift <= 1e-6 with tight tolerances. The
 * drift is measured against the energy of the perturbation (total minus the
 * static equilibrium's), which does not depend on the height datum. */
#define DRIFT_TOL 1e-6

static double run_case(const sr_vehicle *v, unsigned off, const char *label)
{
    sr_sim_config cfg;
    sr_sim_config_init(&cfg);
    cfg.off = off;
    cfg.stepper = SR_STEP_RK8PD;
    cfg.rtol = 1e-12;  /* tight: the test is of the equations, not the integrator */
    cfg.atol = 1e-13;
    cfg.rate = 200;
    sr_sim *s;
    sr_error err;
    SR_CHECK(sr_sim_new(v, &cfg, &s, &err) == SR_OK, "%s: sim created", label);
    double y[SR_SIM_NY];
    sr_status st = sr_sim_equilibrium(s, 0.0, 0.0, y, &err);
    SR_CHECK(st == SR_OK, "%s: equilibrium (%s)", label, st ? err.what : "ok");
    double E_eq = sr_sim_energy(s, y);
    /* perturbation: drop from 15 mm, pitched, every coordinate moving */
    y[SR_Q_Z] += 0.015;
    y[SR_Q_PHI_C] += 0.01;
    y[SR_SIM_V(SR_Q_X)] = 2.0;
    y[SR_SIM_V(SR_Q_Z)] = -0.2;
    y[SR_SIM_V(SR_Q_PHI_C)] = 0.3;
    y[SR_SIM_V(SR_Q_DL)] = 0.2;
    y[SR_SIM_V(SR_Q_PHI_S)] = 0.5;
    y[SR_SIM_V(SR_Q_DR)] = -0.1;
    y[SR_SIM_V(SR_Q_PHI_R)] = 0.2;
    y[SR_SIM_V(SR_Q_PHI_B)] = 5.0;
    y[SR_SIM_V(SR_Q_DS)] = 0.1;
    double E0 = sr_sim_energy(s, y), drift = 0.0, t = 0.0;
    sr_sim_outputs o;
    double fmin_rail = 1e9;
    for (int i = 1; i <= 500; i++) {
        st = sr_sim_advance(s, &t, 0.01 * i, y, &err);
        if (st)
            break;
        drift = fmax(drift, fabs(sr_sim_energy(s, y) - E0));
        sr_sim_outputs_at(s, t, y, &o);
        fmin_rail = fmin(fmin_rail, o.F_rail);
    }
    SR_CHECK(st == SR_OK, "%s: 5 s integrated (%s)", label, st ? err.what : "ok");
    double rel = drift / (E0 - E_eq);
    sr_sim_stats stt;
    sr_sim_get_stats(s, &stt);
    printf("%s: E_eq %.6f J, E0 %.6f J, perturbation %.4f J, max |E - E0| %.3g J, relative %.3g "
           "(%.3g of E0); %llu steps, %llu RHS; min rail load %.1f N\n",
           label, E_eq, E0, E0 - E_eq, drift, rel, drift / fabs(E0), (unsigned long long)stt.steps,
           (unsigned long long)stt.rhs_evals, fmin_rail);
    SR_CHECK(E0 - E_eq > 1.0, "%s: the perturbation carries energy (%.3f J)", label, E0 - E_eq);
    SR_CHECK(fmin_rail >= 0, "%s: contacts loaded through the run", label);
    sr_sim_free(s);
    return rel;
}

int main(void)
{
    sr_test_begin("sim_energy");
    sr_vehicle *v;
    sr_error err;
    sr_status st = sr_vehicle_load_default(&v, &err);
    SR_CHECK(st == SR_OK, "default vehicle loads (%s)", st ? err.what : "ok");
    if (st)
        return sr_test_end();
    double r1 = run_case(v, SR_OFF_CONSERVATIVE, "conservative");
    SR_CHECK(r1 <= DRIFT_TOL, "conservative: relative energy drift %.3g <= %.0e", r1, DRIFT_TOL);
    /* pretension alone is conservative too (potential T_s L(q), track.c) */
    double r2 = run_case(v, SR_OFF_CONSERVATIVE & ~SR_OFF_TRACK, "conservative + pretension");
    SR_CHECK(r2 <= DRIFT_TOL, "with pretension: relative energy drift %.3g <= %.0e", r2, DRIFT_TOL);
    sr_vehicle_free(v);
    return sr_test_end();
}
