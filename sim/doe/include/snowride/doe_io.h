/* doe_io.h — the files of a design-of-experiments study (docs/sim/doe.md):
 * design.csv, results.csv, model.json and report.html, and the analysis that
 * fills them (the seed's section 5.3 tools: fitted model, Table 5.2 ranking,
 * Fig. 5.3 half-normal plot, Fig. 5.4 main effects, Figs. 5.6-5.8 contours,
 * Table 5.4 increments). */
#ifndef SNOWRIDE_DOE_IO_H
#define SNOWRIDE_DOE_IO_H

#include <stdbool.h>
#include <stdio.h>
#include <cjson/cJSON.h>
#include "snowride/doe.h"

/* design.csv: '#' header lines "# design: ...", "# p: ...", "# generators:
 * G=ABCD H=ACEF J=CDEF", "# alpha: ...", "# factor: LETTER NAME PATH LOW HIGH"
 * then "run,kind,<factor names, natural>,x_<letter> (coded)...". */
sr_status sr_doe_design_write(const char *path, const sr_doe_factors *fs, const sr_doe_design *d,
                              bool force, sr_error *err);
/* Reads what sr_doe_design_write wrote (coded columns are authoritative);
 * errors name the file and line. */
sr_status sr_doe_design_read(const char *path, sr_doe_factors *fs, sr_doe_design *d,
                             sr_error *err);
/* The same from a buffer (name used in messages; the fuzz target's entry). */
sr_status sr_doe_design_parse(const char *name, const char *text, size_t size,
                              sr_doe_factors *fs, sr_doe_design *d, sr_error *err);
/* "G=ABCD H=ACEF J=CDEF" for a design with p generators. */
void sr_doe_generators_text(const sr_doe_design *d, char *buf, size_t size);

/* results.csv: the design columns, then response, status, seconds, message. */
sr_status sr_doe_results_write(const char *path, const sr_doe_factors *fs,
                               const sr_doe_design *d, const sr_doe_outcome *out,
                               const char *response_name, bool force, sr_error *err);

/* Everything the report shows. */
typedef struct sr_doe_analysis {
    const sr_doe_factors *fs;
    const sr_doe_design *d;
    const double *y;              /* n responses (NaN = failed) */
    const char *response_name;    /* "rms Azb (m/s^2)" */
    sr_doe_fit fit;               /* the chosen model */
    sr_doe_fit linear;            /* always: ranking and descent come from it */
    bool has_effects;             /* two-level design with every response */
    sr_doe_effect *effects;
    size_t neffects;
    double dnat[SR_DOE_MAX_FACTORS]; /* Table 5.4 increments, natural units */
    size_t key;                   /* the factor that steps one coded unit */
    size_t contour[2];            /* factors of the contour plot */
    size_t nfailed;
    const sr_doe_outcome *out;    /* optional (set by the caller): the failed runs' messages */
    sr_doe_alias alias;           /* when d->p > 0 */
} sr_doe_analysis;

/* Fit the model (and the linear one), effects, ranking, increments. The
 * contour factors default to the two largest linear |b| (contour[0] ==
 * contour[1] on entry selects the default). */
sr_status sr_doe_analyse(const sr_doe_factors *fs, const sr_doe_design *d, const double *y,
                         sr_doe_model_kind model, const char *response_name,
                         sr_doe_analysis *a, sr_error *err);
void sr_doe_analysis_free(sr_doe_analysis *a);
/* model.json content. */
cJSON *sr_doe_analysis_json(const sr_doe_analysis *a);
/* The ranking of Table 5.2 as text (stdout summary). */
void sr_doe_print_ranking(const sr_doe_analysis *a, FILE *out);
/* report.html with the tables and inline SVG figures (core plot.h). */
sr_status sr_doe_report_write(const char *path, const sr_doe_analysis *a, const char *title,
                              const char *notes_html, bool force, sr_error *err);

#endif
