/* profile_internal.h — helpers shared by the profile readers (private to
 * libsnowride-core). */
#ifndef SNOWRIDE_PROFILE_INTERNAL_H
#define SNOWRIDE_PROFILE_INTERNAL_H

#include "snowride/profile.h"

int sr_profile_cmp_double_(const void *a, const void *b);
/* A finite number spanning the field; *unit (may be NULL) = one unit of the
 * last printed digit. 0 ok, -1 not a number. */
int sr_profile_parse_num_(const char *s, double *v, double *unit);
/* Metres per unit name (m, mm, cm, km, in, ft, mi, mils, um); 0 unknown. */
double sr_profile_unit_factor_(const char *u);
/* The ERD reader on the whole text of a file starting "ERDFILEV". */
sr_status sr_profile_read_erd_text_(const char *path, char *text, const sr_profile_read_opts *o,
                                    sr_profile *p, sr_error *err);

#endif
