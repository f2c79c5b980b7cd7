/* vehicle.c — reading a vehicle file, get/set by dotted path, --set
 * overrides, copies. The file format is in docs/sim/model.md: every leaf is
 * {"value", "unit", "source"} (or a curve {"x", "y", "unit_x", "unit_y",
 * "source"}), every model parameter must appear, and nothing else may. */
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/datapath.h"
#include "snowride/json.h"
#include "sim_internal.h"

/* The built-in vehicle is a data file beside the programs
 * (<prefix>/share/snowride/vehicles, core/datapath.h), so moved or installed
 * programs keep finding it. */
static char default_path[4096];

static void find_default_path(void)
{
    if (sr_data_path("vehicles/mxz800-2004.json", default_path, sizeof default_path, NULL) != SR_OK)
        snprintf(default_path, sizeof default_path, "share/snowride/vehicles/mxz800-2004.json");
}

const char *sr_vehicle_default_path(void)
{
    static pthread_once_t once = PTHREAD_ONCE_INIT;
    pthread_once(&once, find_default_path);
    return default_path;
}

static double *scalar_ptr(sr_vparams *p, const sr_preg *r)
{
    return (double *)((char *)p + r->offset);
}

static sr_curve *curve_ptr(sr_vparams *p, const sr_preg *r)
{
    return (sr_curve *)((char *)p + r->offset);
}

static sr_status check_range(const sr_preg *r, double x, const char *file, sr_error *err)
{
    if (!isfinite(x) || x < r->info.min || x > r->info.max)
        return sr_error_set(err, SR_E_RANGE, file, -1, -1,
                            "parameter '%s' = %g outside its range [%g, %g] %s", r->info.path, x,
                            r->info.min, r->info.max, r->info.unit);
    if (r->kind == SR_PK_COUNT && x != floor(x))
        return sr_error_set(err, SR_E_RANGE, file, -1, -1, "parameter '%s' = %g must be a whole number",
                            r->info.path, x);
    return SR_OK;
}

static sr_status check_curve(const sr_preg *r, const sr_curve *c, const char *file, sr_error *err)
{
    int n = (int)c->n;
    if (n < 2 || n > SR_CURVE_MAX)
        return sr_error_set(err, SR_E_RANGE, file, -1, -1, "curve '%s' needs 2 to %d points, has %d",
                            r->info.path, SR_CURVE_MAX, n);
    for (int i = 0; i < n; i++) {
        if (!isfinite(c->x[i]) || !isfinite(c->y[i]))
            return sr_error_set(err, SR_E_RANGE, file, -1, -1, "curve '%s' point %d is not finite",
                                r->info.path, i);
        if (i && c->x[i] <= c->x[i - 1])
            return sr_error_set(err, SR_E_RANGE, file, -1, -1,
                                "curve '%s': x must increase (point %d: %g after %g)", r->info.path,
                                i, c->x[i], c->x[i - 1]);
    }
    return SR_OK;
}

static sr_status read_curve(const cJSON *leaf, const sr_preg *r, sr_curve *c, const char *file,
                            sr_error *err)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(leaf, "x");
    const cJSON *y = cJSON_GetObjectItemCaseSensitive(leaf, "y");
    if (!cJSON_IsArray(x) || !cJSON_IsArray(y) || cJSON_GetArraySize(x) != cJSON_GetArraySize(y))
        return sr_error_set(err, SR_E_FORMAT, file, -1, -1,
                            "curve '%s' needs arrays \"x\" and \"y\" of equal length", r->info.path);
    int n = cJSON_GetArraySize(x);
    if (n < 2 || n > SR_CURVE_MAX)
        return sr_error_set(err, SR_E_RANGE, file, -1, -1, "curve '%s' needs 2 to %d points, has %d",
                            r->info.path, SR_CURVE_MAX, n);
    for (int i = 0; i < n; i++) {
        const cJSON *xi = cJSON_GetArrayItem(x, i), *yi = cJSON_GetArrayItem(y, i);
        if (!cJSON_IsNumber(xi) || !cJSON_IsNumber(yi))
            return sr_error_set(err, SR_E_FORMAT, file, -1, -1, "curve '%s' point %d is not a number",
                                r->info.path, i);
        c->x[i] = xi->valuedouble;
        c->y[i] = yi->valuedouble;
    }
    c->n = n;
    char units[64];
    snprintf(units, sizeof units, "%s;%s", sr_json_string_or(leaf, "unit_x", "?"),
             sr_json_string_or(leaf, "unit_y", "?"));
    if (strcmp(units, r->info.unit) != 0)
        return sr_error_set(err, SR_E_FORMAT, file, -1, -1,
                            "curve '%s' has units '%s', expected '%s' (SI only)", r->info.path, units,
                            r->info.unit);
    return check_curve(r, c, file, err);
}

typedef struct load_ctx {
    sr_vehicle *v;
    const char *file;
    unsigned char *seen;
} load_ctx;

static bool is_leaf(const cJSON *o)
{
    return cJSON_IsObject(o) && (cJSON_GetObjectItemCaseSensitive(o, "value") ||
                                 cJSON_IsArray(cJSON_GetObjectItemCaseSensitive(o, "x")));
}

static sr_status walk(load_ctx *c, const cJSON *obj, const char *prefix, sr_error *err)
{
    for (const cJSON *it = obj->child; it; it = it->next) {
        char path[256];
        if (*prefix)
            snprintf(path, sizeof path, "%s.%s", prefix, it->string);
        else
            snprintf(path, sizeof path, "%s", it->string);
        if (!*prefix && (!strcmp(it->string, "name") || !strcmp(it->string, "description") ||
                         !strcmp(it->string, "format")))
            continue;
        if (!cJSON_IsObject(it))
            return sr_error_set(err, SR_E_FORMAT, c->file, -1, -1,
                                "'%s' must be an object (a group or a {\"value\",\"unit\",\"source\"} leaf)",
                                path);
        if (!is_leaf(it)) {
            sr_status st = walk(c, it, path, err);
            if (st)
                return st;
            continue;
        }
        int k = sr_preg_find(path);
        if (k < 0)
            return sr_error_set(err, SR_E_NOTFOUND, c->file, -1, -1, "unknown parameter '%s'", path);
        const sr_preg *r = sr_preg_at((size_t)k);
        if (c->seen[k])
            return sr_error_set(err, SR_E_FORMAT, c->file, -1, -1, "parameter '%s' given twice", path);
        c->seen[k] = 1;
        const char *src = sr_json_string_or(it, "source", NULL);
        if (!src || !*src)
            return sr_error_set(err, SR_E_FORMAT, c->file, -1, -1,
                                "parameter '%s' has no \"source\" (its provenance)", path);
        snprintf(c->v->source[k], sizeof c->v->source[k], "%s", src);
        if (r->kind == SR_PK_CURVE) {
            sr_status st = read_curve(it, r, curve_ptr(&c->v->p, r), c->file, err);
            if (st)
                return st;
            continue;
        }
        const cJSON *val = cJSON_GetObjectItemCaseSensitive(it, "value");
        if (!cJSON_IsNumber(val))
            return sr_error_set(err, SR_E_FORMAT, c->file, -1, -1, "parameter '%s': value is not a number",
                                path);
        const char *unit = sr_json_string_or(it, "unit", NULL);
        if (!unit || strcmp(unit, r->info.unit) != 0)
            return sr_error_set(err, SR_E_FORMAT, c->file, -1, -1,
                                "parameter '%s' has unit '%s', expected '%s' (SI only)", path,
                                unit ? unit : "(none)", r->info.unit);
        sr_status st = check_range(r, val->valuedouble, c->file, err);
        if (st)
            return st;
        *scalar_ptr(&c->v->p, r) = val->valuedouble;
    }
    return SR_OK;
}

static sr_vehicle *vehicle_alloc(void)
{
    sr_vehicle *v = calloc(1, sizeof *v);
    if (!v)
        return NULL;
    v->source = calloc(sr_preg_count(), sizeof *v->source);
    if (!v->source) {
        free(v);
        return NULL;
    }
    return v;
}

sr_status sr_vehicle_load(const char *path, sr_vehicle **out, sr_error *err)
{
    *out = NULL;
    cJSON *root = NULL;
    sr_status st = sr_json_read_file(path, &root, err);
    if (st)
        return st;
    sr_vehicle *v = vehicle_alloc();
    unsigned char *seen = calloc(sr_preg_count(), 1);
    if (!v || !seen) {
        cJSON_Delete(root);
        sr_vehicle_free(v);
        free(seen);
        return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "out of memory");
    }
    snprintf(v->file, sizeof v->file, "%s", path);
    snprintf(v->name, sizeof v->name, "%s", sr_json_string_or(root, "name", "unnamed"));
    load_ctx c = {v, path, seen};
    if (!cJSON_IsObject(root))
        st = sr_error_set(err, SR_E_FORMAT, path, -1, -1, "a vehicle file is a JSON object");
    else
        st = walk(&c, root, "", err);
    for (size_t i = 0; !st && i < sr_preg_count(); i++)
        if (!seen[i])
            st = sr_error_set(err, SR_E_NOTFOUND, path, -1, -1, "parameter '%s' is missing",
                              sr_preg_at(i)->info.path);
    if (!st)
        st = sr_vehicle_derive(v, err);
    if (st && err && !err->file[0])
        snprintf(err->file, sizeof err->file, "%s", path);
    cJSON_Delete(root);
    free(seen);
    if (st) {
        sr_vehicle_free(v);
        return st;
    }
    *out = v;
    return SR_OK;
}

sr_status sr_vehicle_load_default(sr_vehicle **out, sr_error *err)
{
    return sr_vehicle_load(sr_vehicle_default_path(), out, err);
}

sr_vehicle *sr_vehicle_copy(const sr_vehicle *v)
{
    sr_vehicle *c = vehicle_alloc();
    if (!c)
        return NULL;
    char(*src)[192] = c->source;
    *c = *v;
    c->source = src;
    if (v->source)
        memcpy(c->source, v->source, sr_preg_count() * sizeof *c->source);
    return c;
}

void sr_vehicle_free(sr_vehicle *v)
{
    if (!v)
        return;
    free(v->source);
    free(v);
}

const char *sr_vehicle_name(const sr_vehicle *v) { return v->name; }
const char *sr_vehicle_file(const sr_vehicle *v) { return v->file; }

/* "<curve>.x.<i>" / "<curve>.y.<i>" */
static int split_curve_path(const char *path, int *axis, int *index)
{
    const char *dot = strrchr(path, '.');
    if (!dot || dot == path)
        return -1;
    char *end;
    errno = 0;
    long i = strtol(dot + 1, &end, 10);
    if (*end || errno || i < 0 || i >= SR_CURVE_MAX || end == dot + 1)
        return -1;
    const char *ax = dot - 1;
    if (ax <= path || ax[-1] != '.' || (*ax != 'x' && *ax != 'y'))
        return -1;
    char base[256];
    size_t len = (size_t)(ax - 1 - path);
    if (len >= sizeof base)
        return -1;
    memcpy(base, path, len);
    base[len] = 0;
    int k = sr_preg_find(base);
    if (k < 0 || sr_preg_at((size_t)k)->kind != SR_PK_CURVE)
        return -1;
    *axis = *ax == 'y';
    *index = (int)i;
    return k;
}

sr_status sr_vehicle_get(const sr_vehicle *v, const char *path, double *value, sr_error *err)
{
    int k = sr_preg_find(path);
    if (k >= 0 && sr_preg_at((size_t)k)->kind != SR_PK_CURVE) {
        *value = *scalar_ptr((sr_vparams *)&v->p, sr_preg_at((size_t)k));
        return SR_OK;
    }
    int axis, idx;
    k = split_curve_path(path, &axis, &idx);
    if (k >= 0) {
        const sr_curve *c = curve_ptr((sr_vparams *)&v->p, sr_preg_at((size_t)k));
        if (idx < (int)c->n) {
            *value = axis ? c->y[idx] : c->x[idx];
            return SR_OK;
        }
    }
    return sr_error_set(err, SR_E_NOTFOUND, v->file, -1, -1, "unknown parameter '%s'", path);
}

sr_status sr_vehicle_set(sr_vehicle *v, const char *path, double value, sr_error *err)
{
    sr_vparams saved = v->p;
    int k = sr_preg_find(path);
    if (k >= 0 && sr_preg_at((size_t)k)->kind != SR_PK_CURVE) {
        const sr_preg *r = sr_preg_at((size_t)k);
        sr_status st = check_range(r, value, NULL, err);
        if (st)
            return st;
        *scalar_ptr(&v->p, r) = value;
    } else {
        int axis, idx;
        k = split_curve_path(path, &axis, &idx);
        if (k < 0)
            return sr_error_set(err, SR_E_NOTFOUND, NULL, -1, -1, "unknown parameter '%s'", path);
        const sr_preg *r = sr_preg_at((size_t)k);
        sr_curve *c = curve_ptr(&v->p, r);
        if (idx >= (int)c->n)
            return sr_error_set(err, SR_E_NOTFOUND, NULL, -1, -1,
                                "curve '%s' has %d points: no point %d", r->info.path, (int)c->n, idx);
        if (axis)
            c->y[idx] = value;
        else
            c->x[idx] = value;
        sr_status st = check_curve(r, c, NULL, err);
        if (st) {
            v->p = saved;
            return st;
        }
    }
    sr_status st = sr_vehicle_derive(v, err);
    if (st) {
        v->p = saved;
        sr_vehicle_derive(v, NULL);
        return st;
    }
    if (v->source && k >= 0)
        snprintf(v->source[k], sizeof v->source[k], "override (--set)");
    return SR_OK;
}

sr_status sr_vehicle_apply_override(sr_vehicle *v, const char *assignment, sr_error *err)
{
    const char *eq = strchr(assignment, '=');
    if (!eq || eq == assignment || !eq[1])
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "--set '%s': expected path=value (e.g. front.spring.scale=0.8)", assignment);
    char path[256];
    size_t len = (size_t)(eq - assignment);
    if (len >= sizeof path)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "--set: path too long");
    memcpy(path, assignment, len);
    path[len] = 0;
    char *end;
    errno = 0;
    double x = strtod(eq + 1, &end);
    if (*end || errno || !isfinite(x))
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "--set %s: '%s' is not a number", path,
                            eq + 1);
    return sr_vehicle_set(v, path, x, err);
}

const char *sr_vehicle_source(const sr_vehicle *v, const char *path)
{
    int k = sr_preg_find(path);
    if (k < 0) {
        int axis, idx;
        k = split_curve_path(path, &axis, &idx);
    }
    if (k < 0 || !v->source)
        return NULL;
    return v->source[k];
}
