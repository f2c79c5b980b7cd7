/* cal_ratio.c — the seed's Table 4.3 rms ratios (simulated over field, §4.3.1)
 * of one run for any vehicle, through validate's comparison (compare.h), on
 * the calibration's own window and time base so that the input, the
 * calibrated and a truth vehicle are compared alike. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "snowride/compare.h"
#include "cal_internal.h"

const char *const SR_CAL_RATIO_CHANNELS[SR_CAL_NRATIO] = {"Azl", "Axl", "phi_pc", "Azs"};

sr_status sr_cal_ratios(const sr_cal_problem *c, size_t k, const sr_vehicle *v,
                        double ratio[SR_CAL_NRATIO], sr_error *err)
{
    const sr_cal_run *r = &c->runs[k];
    for (size_t i = 0; i < SR_CAL_NRATIO; i++)
        ratio[i] = NAN;
    sr_run *sim = sr_run_new(r->id);
    if (!sim)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "simulation");
    sr_status st = sr_cal_simulate(c, k, v, sim, err);
    sr_cmp *cmp = NULL;
    if (st == SR_OK) {
        sr_cmp_opts o;
        sr_cmp_opts_default(&o);
        o.align = SR_ALIGN_TIME;
        o.have_range = true;
        o.range_lo = r->t_lo;
        o.range_hi = r->t_hi;
        o.channels = SR_CAL_RATIO_CHANNELS;
        o.nchannels = SR_CAL_NRATIO;
        const sr_run *runs[2] = {r->field, sim};
        const char *labels[2] = {"Field", "Sim"};
        st = sr_cmp_run(runs, labels, 2, &o, r->path, &cmp, err);
    }
    for (size_t i = 0; st == SR_OK && i < SR_CAL_NRATIO; i++) {
        const sr_cmp_channel *ch = sr_cmp_find(cmp, SR_CAL_RATIO_CHANNELS[i]);
        char note[SR_CMP_NOTE];
        ratio[i] = ch ? sr_cmp_ratio(ch, SR_CM_RMS, 1, note, sizeof note) : NAN;
    }
    sr_cmp_free(cmp);
    sr_run_free(sim);
    return st;
}
