/* profile_read.c — profile text files as users have them (issue 16): CSV or
 * whitespace/semicolon-separated columns "x z" (or "z" alone with a given
 * spacing), any comment lines (# % ; ! //) and header lines before the data,
 * units taken from the column header (x_ft, "Elevation (in)", [mm]), x
 * printed with rounding. The spacing check allows for that rounding: x_i is
 * accepted when some grid x0 + i*dx lies within half a unit of the last
 * printed digit of every x read so far (a 1 ft grid printed to the mm,
 * 0, 0.305, 0.610, 0.914, ..., is uniform). ERD files go to profile_erd.c. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "profile_internal.h"
#include "snowride/fsutil.h"
#include "snowride/profile.h"
#include "snowride/text.h"

#define MAX_FIELDS 8

void sr_profile_read_opts_default(sr_profile_read_opts *o)
{
    memset(o, 0, sizeof *o);
    o->erd_channel = 1;
}

/* Unit of a header field: "x_ft", "Elevation (in)", "z [mm]"; 0 if none. */
static double field_unit(const char *f)
{
    char u[16] = "";
    const char *p = strpbrk(f, "([");
    if (p) {
        size_t k = 0;
        for (p++; *p && *p != ')' && *p != ']' && k + 1 < sizeof u; p++)
            if (!isspace((unsigned char)*p))
                u[k++] = *p;
        u[k] = '\0';
    } else if ((p = strrchr(f, '_')) != NULL) {
        snprintf(u, sizeof u, "%s", p + 1);
    }
    return u[0] ? sr_profile_unit_factor_(u) : 0.0;
}

/* Split a line on commas, else semicolons, else whitespace. */
static int split(char *l, char **f)
{
    int n = 0;
    const char *sep = strchr(l, ',') ? "," : strchr(l, ';') ? ";" : NULL;
    if (sep) {
        for (char *p = l; n < MAX_FIELDS; n++) {
            char *c = strpbrk(p, sep);
            if (c)
                *c = '\0';
            f[n] = sr_trim(p);
            if (!c) {
                n++;
                break;
            }
            p = c + 1;
        }
        return n;
    }
    for (char *p = strtok(l, " \t"); p && n < MAX_FIELDS; p = strtok(NULL, " \t"))
        f[n++] = p;
    return n;
}

static bool is_comment(const char *l)
{
    return *l == '#' || *l == '%' || *l == ';' || *l == '!' || (l[0] == '/' && l[1] == '/');
}

/* "# key: value" header entries (what sr_profile_write puts). */
static void meta_line(char *l, sr_profile *p)
{
    if (*l != '#')
        return;
    char *colon = strchr(l, ':');
    if (!colon)
        return;
    *colon = '\0';
    char *key = sr_trim(l + 1), *val = sr_trim(colon + 1);
    if (*key && strlen(key) < sizeof p->meta_key[0])
        sr_profile_set_meta(p, key, val);
}

typedef struct {
    size_t n, cap;
    double *x, *z, *hu; /* hu: half a unit of x's last printed digit */
    int64_t *line;
} rows;

static int rows_push(rows *r, double x, double z, double hu, int64_t line)
{
    if (r->n == r->cap) {
        size_t cap = r->cap ? 2 * r->cap : 1024;
        double *nx = realloc(r->x, cap * sizeof *nx);
        if (nx)
            r->x = nx;
        double *nz = nx ? realloc(r->z, cap * sizeof *nz) : NULL;
        if (nz)
            r->z = nz;
        double *nh = nz ? realloc(r->hu, cap * sizeof *nh) : NULL;
        if (nh)
            r->hu = nh;
        int64_t *nl = nh ? realloc(r->line, cap * sizeof *nl) : NULL;
        if (!nl)
            return -1;
        r->line = nl;
        r->cap = cap;
    }
    r->x[r->n] = x;
    r->z[r->n] = z;
    r->hu[r->n] = hu;
    r->line[r->n] = line;
    r->n++;
    return 0;
}

static void rows_free(rows *r)
{
    free(r->x);
    free(r->z);
    free(r->hu);
    free(r->line);
}

/* The feasible set {(u, v)} of grids x0 + u + i*(d0 + v) passing within
 * h_i of every x_i read: a convex polygon, clipped by two half-planes per
 * row (Sutherland-Hodgman against a line). Empty = no uniform grid fits. */
#define POLY_MAX 64
typedef struct {
    int n;
    double u[POLY_MAX], v[POLY_MAX];
} poly;

/* Keep the part of g with a*u + b*v <= c. */
static void clip(poly *g, double a, double b, double c)
{
    poly out = {0, {0}, {0}};
    for (int k = 0; k < g->n && out.n < POLY_MAX - 1; k++) {
        int m = (k + 1) % g->n;
        double fk = a * g->u[k] + b * g->v[k] - c, fm = a * g->u[m] + b * g->v[m] - c;
        if (fk <= 0) {
            out.u[out.n] = g->u[k];
            out.v[out.n++] = g->v[k];
        }
        if ((fk < 0 && fm > 0) || (fk > 0 && fm < 0)) {
            double t = fk / (fk - fm);
            out.u[out.n] = g->u[k] + t * (g->u[m] - g->u[k]);
            out.v[out.n++] = g->v[k] + t * (g->v[m] - g->v[k]);
        }
    }
    *g = out;
}

/* Median of the units of x's last printed digits: the file's precision
 * (a %g format drops trailing zeros, so one value's own digits can
 * understate it). */
static double median_unit(const rows *r)
{
    double *u = malloc(r->n * sizeof *u);
    if (!u)
        return INFINITY;
    memcpy(u, r->hu, r->n * sizeof *u);
    qsort(u, r->n, sizeof *u, sr_profile_cmp_double_);
    double m = u[r->n / 2];
    free(u);
    return m;
}

/* Uniform spacing allowing for the printed rounding of x (see the top). */
static sr_status check_grid(const char *path, const rows *r, sr_error *err)
{
    double x0 = r->x[0], d0 = r->x[1] - r->x[0], hm = median_unit(r);
    double floor_tol = SR_PROFILE_SPACING_TOL * (r->x[r->n - 1] - x0) / (double)(r->n - 1);
    double h0 = fmax(fmin(r->hu[0], hm), floor_tol) + 1e-12 * fabs(x0);
    /* Rows 0 and 1 bound v by h0 + h1; start from twice that box. */
    double vb = 2.0 * (h0 + fmax(fmin(r->hu[1], hm), floor_tol) + 1e-12 * fabs(r->x[1]));
    poly g = {4, {-h0, h0, h0, -h0}, {-vb, -vb, vb, vb}};
    for (size_t i = 1; i < r->n; i++) {
        double h = fmax(fmin(r->hu[i], hm), floor_tol) + 1e-12 * fabs(r->x[i]);
        double res = r->x[i] - x0 - (double)i * d0, di = (double)i, slack = 1e-9 * h;
        clip(&g, 1.0, di, res + h + slack);
        clip(&g, -1.0, -di, -(res - h) + slack);
        if (g.n == 0)
            return sr_error_set(err, SR_E_FORMAT, path, -1, r->line[i],
                                "x %.9g is off the uniform grid of the lines before beyond the "
                                "rounding of its printed digits (+-%g m; constant spacing "
                                "required)", r->x[i], h);
    }
    return SR_OK;
}

typedef struct {
    const char *path;
    const sr_profile_read_opts *o;
    sr_profile *p;
    rows r;
    int ncol;
    double xf, zf;        /* unit factors from the column header (metres) */
    bool header_seen;
    int64_t lineno;
} text_reader;

/* One line of a text profile; SR_OK to go on. */
static sr_status text_line(text_reader *t, char *line, sr_error *err)
{
    char *l = sr_trim(line), *f[MAX_FIELDS];
    if (!*l)
        return SR_OK;
    if (is_comment(l)) {
        meta_line(l, t->p);
        return SR_OK;
    }
    char copy[512];
    snprintf(copy, sizeof copy, "%s", l);
    int nf = split(l, f);
    double v[2], unit[2];
    bool numeric = nf >= 1 && nf <= 2;
    for (int k = 0; numeric && k < nf; k++)
        numeric = sr_profile_parse_num_(f[k], &v[k], &unit[k]) == 0;
    if (!numeric && t->r.n == 0 && !(nf >= 1 && sr_profile_parse_num_(f[0], &v[0], NULL) == 0)) {
        /* A header line before the data: keep the units of its columns. */
        int nh = split(copy, f);
        t->header_seen = true;
        if (nh == 2) {
            t->xf = field_unit(f[0]);
            t->zf = field_unit(f[1]);
        } else if (nh == 1) {
            t->zf = field_unit(f[0]);
        }
        return SR_OK;
    }
    if (!numeric || (t->ncol && nf != t->ncol))
        return sr_error_set(err, SR_E_FORMAT, t->path, -1, t->lineno,
                            "expected %s finite numbers ('x z' or 'z' alone), found '%.80s'",
                            t->ncol == 1 ? "one" : t->ncol == 2 ? "two" : "one or two", copy);
    t->ncol = nf;
    double xv = nf == 2 ? v[0] : (double)t->r.n, zv = v[nf - 1], hu = nf == 2 ? 0.5 * unit[0] : 0.0;
    if (t->r.n && !(xv > t->r.x[t->r.n - 1]))
        return sr_error_set(err, SR_E_FORMAT, t->path, -1, t->lineno,
                            "x must increase: %.9g follows %.9g", xv, t->r.x[t->r.n - 1]);
    if (rows_push(&t->r, xv, zv, hu, t->lineno))
        return sr_error_set(err, SR_E_NOMEM, t->path, -1, t->lineno, "out of memory");
    return SR_OK;
}

/* Rows -> profile: spacing from the whole span (x) or from --dx / the
 * header's spacing_m (z only); units applied. */
static sr_status text_finish(text_reader *t, sr_error *err)
{
    rows *r = &t->r;
    if (r->n < 2)
        return sr_error_set(err, SR_E_FORMAT, t->path, -1, t->lineno,
                            "a profile needs at least two points, found %zu", r->n);
    double xf = t->xf > 0 ? t->xf : 1.0, zf = t->zf > 0 ? t->zf : 1.0, x0, dx;
    if (t->ncol == 2) {
        if (t->o->dx > 0)
            return sr_error_set(err, SR_E_INVALID, t->path, -1, -1,
                                "the file has an x column: --dx is for files holding z only");
        sr_status s = check_grid(t->path, r, err);
        if (s != SR_OK)
            return s;
        x0 = r->x[0] * xf;
        dx = (r->x[r->n - 1] - r->x[0]) / (double)(r->n - 1) * xf;
    } else {
        const char *sp = sr_profile_get_meta(t->p, "spacing_m");
        dx = t->o->dx > 0 ? t->o->dx : sp ? strtod(sp, NULL) : 0.0;
        if (!(dx > 0) || !isfinite(dx))
            return sr_error_set(err, SR_E_FORMAT, t->path, -1, -1,
                                "one column (z only) and no spacing: give it (--dx, m)");
        x0 = t->o->x0;
    }
    double *z = r->z;
    for (size_t i = 0; i < r->n; i++)
        z[i] *= zf;
    t->p->x0 = x0;
    t->p->dx = dx;
    t->p->n = r->n;
    t->p->z = z;
    r->z = NULL;
    return SR_OK;
}

sr_status sr_profile_read_ex(const char *path, const sr_profile_read_opts *o, sr_profile *p,
                             sr_error *err)
{
    memset(p, 0, sizeof *p);
    sr_profile_read_opts def;
    if (!o) {
        sr_profile_read_opts_default(&def);
        o = &def;
    }
    char *text;
    size_t size;
    sr_status s = sr_read_file(path, &text, &size, err);
    if (s != SR_OK)
        return s;
    if (strlen(text) != size) {
        free(text);
        return sr_error_set(err, SR_E_FORMAT, path, -1, -1, "binary data (a NUL byte) in a text profile");
    }
    if (strncmp(text, "ERDFILEV", 8) == 0) {
        s = sr_profile_read_erd_text_(path, text, o, p, err);
        free(text);
        return s;
    }
    text_reader t = {path, o, p, {0, 0, NULL, NULL, NULL, NULL}, 0, 0.0, 0.0, false, 0};
    for (char *line = text; s == SR_OK && line && *line;) {
        char *next = strchr(line, '\n');
        if (next)
            *next++ = '\0';
        t.lineno++;
        s = text_line(&t, line, err);
        line = next;
    }
    if (s == SR_OK)
        s = text_finish(&t, err);
    rows_free(&t.r);
    free(text);
    if (s != SR_OK) {
        free(p->z);
        p->z = NULL;
        p->n = 0;
    }
    return s;
}

sr_status sr_profile_read(const char *path, sr_profile *p, sr_error *err)
{
    return sr_profile_read_ex(path, NULL, p, err);
}
