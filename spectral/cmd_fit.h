/* cmd_fit.h — the options and results of `snowride-spectral fit`, shared by
 * cmd_fit.c (parse, check, run) and cmd_fit_out.c (table, JSON, CSV, SVG). */
#ifndef SNOWRIDE_SPECTRAL_CMD_FIT_H
#define SNOWRIDE_SPECTRAL_CMD_FIT_H

#include <stdbool.h>
#include <stddef.h>
#include "snowride/cli.h"
#include "snowride/iso8608.h"
#include "snowride/psdfit.h"

#define FIT_MAX_CURVES 32

typedef enum { FIT_WHITTLE, FIT_SAE, FIT_LOGLS } fit_method;

typedef struct fit_options {
    sr_cli cli;
    const char *columns;   /* NULL: lower,mean,upper of an envelope, else psd */
    const char *method_name;
    fit_method method;
    bool joint;
    const char *svg, *csv;
    sr_fit_opts fo;
    char **files;
    size_t nfiles;
} fit_options;

typedef struct fit_curve {
    const char *file;
    const char *column;
    const double *freq;
    const double *psd;
    size_t n;
    bool space;            /* domain space (or not stated): a roughness PSD */
    sr_fit_result res;
    int iso_ok;            /* ISO 8608 of the data computed */
    sr_iso8608_result iso;
    char iso_why[160];     /* why there is no class */
} fit_curve;

const char *fit_method_text(fit_method m);
void fit_print_table(const fit_options *o, const fit_curve *cv, size_t ncv);
sr_status fit_write_json(const fit_options *o, const fit_curve *cv, size_t ncv, sr_error *err);
sr_status fit_write_csv(const fit_options *o, const fit_curve *cv, size_t ncv, sr_error *err);
sr_status fit_write_svg(const fit_options *o, const fit_curve *cv, size_t ncv, sr_error *err);

#endif
