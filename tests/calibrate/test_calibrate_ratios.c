/* test_calibrate_ratios.c — after calibration, the Table 4.3 rms ratios
 * (sim/field) of Azl, Axl, phi_pc, Azs lie within ±0.05 of the ratios the
 * truth vehicle itself gives on the same rebuilt profiles (the best any
 * calibration can do; issue 14), on every run the calibration used, in
 * track mode. Verified against the truth vehicle built here from day A's
 * manifest (truth_vehicle.changes on the built-in vehicle); the calibrated
 * vehicle is cli.calibrate_recovery's CAL/vehicle.json.
 *   test_calibrate_ratios WORKDIR
 *   test_calibrate_ratios DAY OUT CAL_VEHICLE [TOL]   every run, whole windows
 *                                               (the whole default calibration's
 *                                               check, cli.calibrate_whole and
 *                                               bench/calibrate_day); TOL instead of
 *                                               0.05 where a caller says why */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/calibrate.h"
#include "cal_truth.h"
#include "testlib.h"

int main(int argc, char **argv)
{
    sr_test_begin("calibrate_ratios");
    if (argc < 2)
        sr_test_skip("usage: test_calibrate_ratios WORKDIR");
    char day[900], out[900], veh[900];
    bool whole = argc >= 4;
    double tol = argc >= 5 ? atof(argv[4]) : 0.05;
    if (!(tol > 0))
        tol = 0.05;
    snprintf(day, sizeof day, whole ? "%s" : "%s/dayA", argv[1]);
    snprintf(out, sizeof out, whole ? "%s" : "%s/outA", whole ? argv[2] : argv[1]);
    snprintf(veh, sizeof veh, whole ? "%s" : "%s/calA/vehicle.json", whole ? argv[3] : argv[1]);
    sr_error e;
    sr_vehicle *truth = cal_truth_vehicle(day), *cal = NULL;
    SR_CHECK(truth != NULL, "truth vehicle from %s", day);
    SR_CHECK(sr_vehicle_load(veh, &cal, &e) == SR_OK, "calibrated vehicle %s loads", veh);
    if (!truth || !cal)
        return sr_test_end();
    /* the runs and window of cli.calibrate_recovery */
    const char *runs[] = {"C2P1", "C4P1"};
    sr_cal_opts o;
    sr_cal_opts_default(&o);
    o.runs = whole ? NULL : runs;
    o.nruns = whole ? 0 : 2;
    o.max_window = whole ? 0 : 3;
    sr_cal_param p;
    SR_CHECK(sr_cal_param_parse("centre.spring.scale", cal, &p, &e) == SR_OK, "a parameter");
    sr_cal_problem *c = NULL;
    sr_vehicle *input = NULL;
    SR_CHECK(sr_vehicle_load_default(&input, &e) == SR_OK, "built-in vehicle");
    SR_CHECK(sr_cal_load(out, input, NULL, &p, 1, &o, &c, &e) == SR_OK, "load %s: %s", out, e.what);
    sr_vehicle_free(input);
    for (size_t k = 0; c && k < c->nruns; k++) {
        double rt[SR_CAL_NRATIO], rc[SR_CAL_NRATIO];
        SR_CHECK(sr_cal_ratios(c, k, truth, rt, &e) == SR_OK, "truth ratios %s", c->runs[k].id);
        SR_CHECK(sr_cal_ratios(c, k, cal, rc, &e) == SR_OK, "calibrated ratios %s", c->runs[k].id);
        double cworst = 0;
        for (size_t i = 0; i < SR_CAL_NRATIO; i++) {
            cworst = fmax(cworst, fabs(rc[i] - rt[i]));
            char what[96];
            snprintf(what, sizeof what, "%s %s rms ratio, calibrated vs truth", c->runs[k].id,
                     SR_CAL_RATIO_CHANNELS[i]);
            sr_check_close(what, rc[i], rt[i], tol, "issue 14: within ±0.05 of the truth's own");
        }
        /* for scale: the input vehicle's distance from the truth's ratios */
        double rd[SR_CAL_NRATIO], worst = 0;
        if (sr_cal_ratios(c, k, c->base, rd, &e) == SR_OK)
            for (size_t i = 0; i < SR_CAL_NRATIO; i++)
                worst = fmax(worst, fabs(rd[i] - rt[i]));
        printf("INFO: %s worst |ratio - truth's|: calibrated %.3f, input (built-in) vehicle %.3f\n",
               c->runs[k].id, cworst, worst);
    }
    sr_cal_free(c);
    sr_vehicle_free(truth);
    sr_vehicle_free(cal);
    return sr_test_end();
}
