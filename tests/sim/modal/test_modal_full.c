/* test_modal_full.c — the chapter-4 checks on the full vehicle model:
 * the linearised default vehicle, driver locked and dampers off (the
 * condition of Table 4.7), against the seed's 1.431 and 1.837 Hz; the
 * impulse procedure on the same model against that linearisation (the
 * seed's §4.3.3 compares exactly these two); and a vehicle with no static
 * equilibrium rejected. */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "snowride/modal.h"
#include "snowride/modal_full.h"
#include "testlib.h"

/* Issue 7: bounce and pitch within 10 % of Table 4.7. */
#define TABLE47_TOL 0.10
/* Impulse peaks vs the linearisation of the same model: the procedure is
 * within 0.05 % on the 2-DOF model when the modes are well separated; the
 * full model's small-amplitude nonlinearity (contact, stops) and the
 * 0.03 Hz bins leave 3 %. */
#define IMPULSE_VS_LINEAR_TOL 0.03
/* At 0.1 Hz, a decade below the bounce mode, |H| - 1 ~ (f/fn)^2 ~ 0.5 %
 * for a 1.4 Hz mode; 2 % leaves room for the damping and the pitch terms. */
#define QUASI_STATIC_TOL 0.02

int main(void)
{
    sr_test_begin("modal_full");
    gsl_set_error_handler_off();
    sr_error err;
    sr_full_opts o;
    sr_full_opts_default(&o);
    sr_full_model *fm = NULL;
    if (sr_full_model_new(&o, &fm, &err) != SR_OK) {
        SR_CHECK(false, "default vehicle in static equilibrium: %s", err.what);
        return sr_test_end();
    }
    sr_full_modes m;
    SR_CHECK(sr_full_modes_solve(fm, &m, &err) == SR_OK, "linearisation: %s", err.what);
    SR_CHECK(m.bounce >= 0 && m.pitch >= 0, "bounce and pitch modes identified");
    if (m.bounce >= 0 && m.pitch >= 0) {
        double fb = m.mode[m.bounce].freq, fp = m.mode[m.pitch].freq;
        printf("  linearised: bounce %.4f Hz shape %.4g m/rad, pitch %.4f Hz shape %.4g m/rad\n",
               fb, m.shape_bounce, fp, m.shape_pitch);
        sr_check_rel("bounce vs Table 4.7 (1.431 Hz)", fb, 1.431, TABLE47_TOL, "issue 7: 10 %");
        sr_check_rel("pitch vs Table 4.7 (1.837 Hz)", fp, 1.837, TABLE47_TOL, "issue 7: 10 %");
        SR_CHECK(fabs(m.mode[m.bounce].zeta) < 1e-3 && fabs(m.mode[m.pitch].zeta) < 1e-3,
                 "dampers off: bounce and pitch undamped (zeta %.2g, %.2g)",
                 m.mode[m.bounce].zeta, m.mode[m.pitch].zeta);

        sr_modal_system sys;
        sr_full_model_system(fm, &sys);
        sr_impulse_opts io;
        sr_impulse_opts_default(&io);
        sr_impulse_result rb, rp;
        SR_CHECK(sr_impulse_run(&sys, &io, 0.002, +1, &rb, &err) == SR_OK, "impulse bounce: %s", err.what);
        SR_CHECK(sr_impulse_run(&sys, &io, 0.002, -1, &rp, &err) == SR_OK, "impulse pitch: %s", err.what);
        printf("  impulse 2 mm: bounce %.4f Hz shape %.4g, pitch %.4f Hz shape %.4g\n",
               rb.peak_freq, rb.peak_shape, rp.peak_freq, rp.peak_shape);
        sr_check_rel("impulse bounce vs linearisation", rb.peak_freq, fb, IMPULSE_VS_LINEAR_TOL,
                     "same model, two procedures");
        sr_check_rel("impulse pitch vs linearisation", rp.peak_freq, fp, IMPULSE_VS_LINEAR_TOL,
                     "same model, two procedures");
        sr_impulse_result_free(&rb);
        sr_impulse_result_free(&rp);
    }
    sr_full_model_free(fm);

    /* Sine on the full model, driver free, dampers on, at 4 m/s (§4.3.4):
     * at 0.1 Hz the vehicle rides the ground quasi-statically (H_Zc and H_b
     * -> 1, the 0.1 Hz row of Fig. 4.15); at 20 Hz the suspension and seat
     * isolate (H_b << 1). */
    sr_full_opts so;
    sr_full_opts_default(&so);
    so.driver_locked = false;
    so.damped = true;
    so.speed = 4.0;
    if (sr_full_model_new(&so, &fm, &err) == SR_OK) {
        sr_modal_system sys;
        sr_full_model_system(fm, &sys);
        double f[2] = {0.1, 20.0};
        sr_sine_opts o2;
        sr_sine_opts_default(&o2);
        sr_sine_point pt[2];
        SR_CHECK(sr_sine_sweep(&sys, f, 2, &o2, pt, &err) == SR_OK, "full-model sine: %s", err.what);
        printf("  sine 10 mm: 0.1 Hz H_b %.4f H_Zc %.4f; 20 Hz H_b %.4g H_Zc %.4g\n", pt[0].hb,
               pt[0].hzc, pt[1].hb, pt[1].hzc);
        sr_check_rel("H_Zc at 0.1 Hz", pt[0].hzc, 1.0, QUASI_STATIC_TOL, "quasi-static following");
        sr_check_rel("H_b at 0.1 Hz", pt[0].hb, 1.0, QUASI_STATIC_TOL, "quasi-static following");
        SR_CHECK(pt[1].hb < 0.1, "isolation at 20 Hz (H_b = %.3g)", pt[1].hb);
        sr_full_model_free(fm);
    } else {
        SR_CHECK(false, "default vehicle at 4 m/s: %s", err.what);
    }

    /* No static equilibrium: snow so soft (1 N sinks it 0.2 m) that the
     * vehicle would sink beyond the contact model's strip. */
    const char *sets[] = {"contact.rail.sinkage=0.2", "contact.rail.ref_load=1",
                          "contact.ski.sinkage=0.2", "contact.ski.ref_load=1"};
    o.sets = sets;
    o.nsets = 4;
    sr_status s = sr_full_model_new(&o, &fm, &err);
    SR_CHECK(s == SR_E_RANGE && strstr(err.what, "no static equilibrium"),
             "vehicle sinking beyond the strip rejected (status %d): %s", s, err.what);
    if (s == SR_OK)
        sr_full_model_free(fm);
    return sr_test_end();
}
