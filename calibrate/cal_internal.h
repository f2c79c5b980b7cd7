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

/* The Jacobian d r / d u of the fit: forward differences or Broyden
 * updates between them (cal_jac.c). */
typedef struct cal_jac {
    size_t n, np;
    double *J;                   /* n x np, row-major */
    double *f;                   /* residuals at u */
    double u[SR_CAL_MAX_PARAMS]; /* the point J belongs to */
    double *X, *R;               /* batch buffers: np vectors and their residuals */
    bool valid;
    int updates;                 /* Broyden updates since the last difference Jacobian */
} cal_jac;
sr_status cal_jac_init(cal_jac *J, size_t n, size_t np, sr_error *err);
void cal_jac_free(cal_jac *J);
sr_status cal_jac_fd(sr_cal_problem *c, cal_jac *J, const double *u, const double *f, double h,
                     sr_error *err);
bool cal_jac_broyden(sr_cal_problem *c, cal_jac *J, const double *u, const double *f);
#endif
