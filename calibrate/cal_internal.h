/* cal_internal.h — shared between the calibrate library's files. */
#ifndef SNOWRIDE_CAL_INTERNAL_H
#define SNOWRIDE_CAL_INTERNAL_H
#include "snowride/calibrate.h"

/* Build c->res for every loaded run (cal_resid.c). */
sr_status cal_build_residuals(sr_cal_problem *c, sr_error *err);
/* Weighted residual i from the simulated feature value (cal_resid.c). */
double cal_weighted(const sr_cal_resid *r, double sim);
/* Set the fitted parameters x[0..np) on v (cal_eval.c). */
sr_status cal_apply(const sr_cal_problem *c, sr_vehicle *v, const double *x, sr_error *err);
#endif
