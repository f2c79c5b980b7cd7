/* profile_text.c — small text helpers shared by the profile readers
 * (profile_read.c, profile_erd.c): numbers with the unit of their
 * last printed digit, length-unit names. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "profile_internal.h"

int sr_profile_cmp_double_(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* One finite number spanning the whole field; *unit = 10^(exp - decimals),
 * the value of one unit of its last printed digit. */
int sr_profile_parse_num_(const char *s, double *v, double *unit)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    if (end == s || errno == ERANGE || !isfinite(*v))
        return -1;
    const char *q = end;
    while (isspace((unsigned char)*q))
        q++;
    if (*q)
        return -1;
    if (unit) {
        int dec = 0, ex = 0;
        const char *dot = strchr(s, '.');
        if (dot && dot < end)
            for (const char *c = dot + 1; c < end && isdigit((unsigned char)*c); c++)
                dec++;
        const char *e = strpbrk(s, "eE");
        if (e && e < end)
            ex = atoi(e + 1);
        *unit = pow(10.0, (double)(ex - dec));
    }
    return 0;
}

double sr_profile_unit_factor_(const char *u)
{
    static const struct { const char *name; double f; } units[] = {
        {"m", 1.0}, {"mm", 1e-3}, {"cm", 1e-2}, {"km", 1e3}, {"in", 0.0254}, {"inch", 0.0254},
        {"inches", 0.0254}, {"ft", 0.3048}, {"feet", 0.3048}, {"mi", 1609.344}, {"mils", 2.54e-5},
        {"um", 1e-6}, {"meter", 1.0}, {"meters", 1.0}, {"metres", 1.0}};
    for (size_t i = 0; i < sizeof units / sizeof *units; i++)
        if (strcasecmp(u, units[i].name) == 0)
            return units[i].f;
    return 0.0;
}

