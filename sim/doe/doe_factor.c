/* doe_factor.c — factors of a designed experiment and the natural <-> coded
 * variables of the seed's eq. 5.1 (section 5.3.1, Table 5.3). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe.h"

char sr_doe_letter(size_t i)
{
    /* Table 5.3 letters the nine factors A..H, J: I is the identity of the
     * defining relation and is never a factor's name. */
    static const char letters[] = "ABCDEFGHJKLMNOPQRSTUVWXYZ";
    return i < sizeof letters - 1 ? letters[i] : '?';
}

double sr_doe_coded(const sr_doe_factor *f, double natural)
{
    double centre = 0.5 * (f->high + f->low), half = 0.5 * (f->high - f->low);
    return (natural - centre) / half;
}

double sr_doe_natural(const sr_doe_factor *f, double coded)
{
    double centre = 0.5 * (f->high + f->low), half = 0.5 * (f->high - f->low);
    return centre + coded * half;
}

sr_status sr_doe_factors_add(sr_doe_factors *fs, const char *name, const char *path, double low,
                             double high, sr_error *err)
{
    if (!path || !*path)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "factor %zu: empty parameter path",
                            fs->k + 1);
    if (!name || !*name)
        name = path;
    if (fs->k >= SR_DOE_MAX_FACTORS)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "factor '%s': more than %d factors", name, SR_DOE_MAX_FACTORS);
    if (strlen(path) >= sizeof fs->f[0].path || strlen(name) >= sizeof fs->f[0].name)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "factor '%s': name or path too long",
                            name);
    if (!isfinite(low) || !isfinite(high))
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "factor '%s' (%s): bounds must be finite numbers", name, path);
    if (!(low < high))
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "factor '%s' (%s): low %g must be below high %g", name, path, low,
                            high);
    for (size_t i = 0; i < fs->k; i++) {
        if (!strcmp(fs->f[i].path, path))
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                "factor '%s': parameter %s is already factor '%s'", name, path,
                                fs->f[i].name);
        if (!strcmp(fs->f[i].name, name))
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                "factor name '%s' is used twice", name);
    }
    sr_doe_factor *f = &fs->f[fs->k++];
    snprintf(f->name, sizeof f->name, "%s", name);
    snprintf(f->path, sizeof f->path, "%s", path);
    f->low = low;
    f->high = high;
    return SR_OK;
}

static bool parse_number(const char *s, double *v)
{
    char *end;
    if (!*s)
        return false;
    *v = strtod(s, &end);
    return *end == '\0' && isfinite(*v);
}

sr_status sr_doe_factor_parse(sr_doe_factors *fs, const char *spec, sr_error *err)
{
    char buf[256];
    const char *name = NULL;
    if (strlen(spec) >= sizeof buf)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "factor '%.40s...': too long", spec);
    snprintf(buf, sizeof buf, "%s", spec);
    char *body = buf, *eq = strchr(buf, '=');
    if (eq) {
        *eq = '\0';
        name = buf;
        body = eq + 1;
    }
    /* The last two colons separate the bounds (a path never holds one). */
    char *c2 = strrchr(body, ':'), *c1 = NULL;
    for (size_t i = c2 ? (size_t)(c2 - body) : 0; i > 0; i--)
        if (body[i - 1] == ':') {
            c1 = body + i - 1;
            break;
        }
    if (!c1 || !c2)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "factor '%s': expected [NAME=]PATH:LOW:HIGH", spec);
    *c1 = '\0';
    *c2 = '\0';
    double lo, hi;
    if (!parse_number(c1 + 1, &lo) || !parse_number(c2 + 1, &hi))
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "factor '%s': LOW and HIGH must be numbers", spec);
    return sr_doe_factors_add(fs, name && *name ? name : body, body, lo, hi, err);
}
