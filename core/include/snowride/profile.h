/* profile.h — trail profiles (ARCHITECTURE.md "Formats"): CSV "x_m,z_m" at
 * constant spacing with '#' header lines "# key: value"; ERD export. */
#ifndef SNOWRIDE_PROFILE_H
#define SNOWRIDE_PROFILE_H

#include <stdbool.h>
#include <stddef.h>
#include "status.h"

#define SR_PROFILE_MAX_META 32

typedef struct sr_profile {
    double x0;      /* m, first abscissa */
    double dx;      /* m, constant spacing (> 0) */
    size_t n;       /* points */
    double *z;      /* elevations, m; owned */
    size_t nmeta;   /* header "key: value" pairs (source, spacing, drift, ...) */
    char meta_key[SR_PROFILE_MAX_META][48];
    char meta_value[SR_PROFILE_MAX_META][208];
} sr_profile;

/* Allocate z for n points (zeroed). */
sr_status sr_profile_init(sr_profile *p, double x0, double dx, size_t n);
void sr_profile_free(sr_profile *p);
/* Set or replace a header entry. */
void sr_profile_set_meta(sr_profile *p, const char *key, const char *value);
const char *sr_profile_get_meta(const sr_profile *p, const char *key);

/* Reads a profile (profile_read.c, profile_erd.c): CSV, semicolon- or
 * whitespace-separated text with any comment (# % ; ! //) and header lines
 * before the data; columns "x z" or "z" alone (spacing from opts->dx or the
 * header entry spacing_m); units from the column header (x_ft, "z (in)",
 * [mm]; default m); or an ERD file (ERDFILEV2.00). x must increase on a
 * uniform grid within half a unit of its last printed digit (floor:
 * SR_PROFILE_SPACING_TOL of dx); an x off that grid, a non-numeric line, a
 * NaN or a missing field is an SR_E_FORMAT naming the line. */
#define SR_PROFILE_SPACING_TOL 1e-6
typedef struct sr_profile_read_opts {
    double dx;        /* > 0: the file holds z only at this spacing, m (0: not given) */
    double x0;        /* first x of a z-only file, m (default 0) */
    int erd_channel;  /* ERD channel to read, 1-based (default 1) */
} sr_profile_read_opts;
void sr_profile_read_opts_default(sr_profile_read_opts *o);
sr_status sr_profile_read_ex(const char *path, const sr_profile_read_opts *o, sr_profile *p,
                             sr_error *err);
/* sr_profile_read_ex with the default options. */
sr_status sr_profile_read(const char *path, sr_profile *p, sr_error *err);
sr_status sr_profile_write(const char *path, const sr_profile *p, bool force, sr_error *err);
/* ERD (UMTRI ERDFILEV2.00, text data, one channel, elevations in mm). */
sr_status sr_profile_write_erd(const char *path, const sr_profile *p, const char *title,
                               bool force, sr_error *err);

/* Elevation at x by linear interpolation; clamped to the end values outside. */
double sr_profile_z_at(const sr_profile *p, double x);
/* Slope dz/dx at x (of the linear interpolant). */
double sr_profile_slope_at(const sr_profile *p, double x);
static inline double sr_profile_x_end(const sr_profile *p)
{
    return p->x0 + p->dx * (double)(p->n ? p->n - 1 : 0);
}

#endif
