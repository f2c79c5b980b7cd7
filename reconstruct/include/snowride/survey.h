/* survey.h — the manual survey of a trail segment (seed §2.4.2): water-level
 * heights over successive 10 m intervals, or for a short discrete mogul the
 * string-line offsets every 0.1 m already turned into elevations, plus the
 * protractor readings of the ski inclination at the start and end.
 *
 * CSV (docs/reconstruct.md, docs/formats.md):
 *   # snowride survey
 *   # method: water-level            (or string-line)
 *   # segment: S2
 *   # segment_length_m: 130          (default: the last x)
 *   # sigma_m: 0.001                 (measurement error of one point, m)
 *   # inclination_start_deg: -1.20   (protractor, positive nose-down)
 *   # inclination_end_deg: 0.35      (optional)
 *   x_m,z_m
 *   0,0
 *   10,-0.132
 * x strictly increasing, in metres from the first segment limit; z in metres
 * (any datum). Other '#' lines are free comments and ignored, except a
 * one-word key before a colon that is a misspelling of a known key (within
 * two edits, or a known key's stem: "# sigma: 0.001"), an error naming it
 * (issue 15); a method other than water-level or string-line and values
 * out of range are errors too. Blank lines are skipped. */
#ifndef SNOWRIDE_SURVEY_H
#define SNOWRIDE_SURVEY_H

#include <stdbool.h>
#include <stddef.h>
#include "snowride/status.h"

typedef struct sr_survey {
    char method[32];        /* "water-level", "string-line", "" unknown */
    char segment[64];
    double length;          /* m, segment length (NAN: last x) */
    double sigma;           /* m, point error (NAN unknown) */
    double incl_start;      /* rad, NAN unknown */
    double incl_end;        /* rad, NAN unknown */
    size_t n;
    double *x, *z;          /* owned */
} sr_survey;

/* Point error assumed when the file gives none: 1 mm for a string line,
 * 2 mm for a water level (reading a tube against a ruler). */
double sr_survey_default_sigma(const sr_survey *s);

void sr_survey_init(sr_survey *s);
void sr_survey_free(sr_survey *s);
/* Copy n points in (x strictly increasing is checked). */
sr_status sr_survey_set(sr_survey *s, const double *x, const double *z, size_t n, sr_error *err);
sr_status sr_survey_read(const char *path, sr_survey *s, sr_error *err);
sr_status sr_survey_write(const char *path, const sr_survey *s, bool force, sr_error *err);
/* Segment length: s->length when finite, else the last x. */
double sr_survey_length(const sr_survey *s);

#endif
