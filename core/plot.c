/* plot.c — figures through PLplot's "svg" device (plot.h).
 *
 * The figure is kept as a list of series and rendered on demand into a fresh
 * PLplot stream (plmkstrm/plend1, so other streams are untouched), written by
 * the svg driver to a private temporary file that is read back and removed.
 * All axis, tick and label placement is PLplot's (no hand-made axis code).
 *
 * Deterministic: the svg driver writes no time stamp, and everything that goes
 * in (palette, page size, character height, the order of the series) is fixed
 * here, so the same figure gives the same bytes.
 *
 * Long series are reduced before drawing: when a line has more points than
 * SR_PLOT_POINTS_PER_COLUMN per pixel column, each pixel column keeps its
 * lowest and highest point (in x order). At the figure's
 * resolution the drawing is the same, and a 30 000-sample run no longer makes
 * a megabyte of SVG per trace. Only lines with non-decreasing x are reduced. */
#include "snowride/plot.h"

#include <errno.h>
#include <math.h>
#include <plplot.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "snowride/fsutil.h"
#include "lazy_plplot.h" /* PLplot loaded on first use: only what draws maps it */

/* Default size of a figure, px (plot.h). */
enum { SR_PLOT_DEFAULT_W = 800, SR_PLOT_DEFAULT_H = 500 };
/* Reduce a line when it has more than this many points per pixel column. */
#define SR_PLOT_POINTS_PER_COLUMN 2
/* Headroom added above and below the data range of a linear y axis. */
#define SR_PLOT_Y_MARGIN 0.05
/* Fill opacity of histogram bars, so overlaid histograms stay readable. */
#define SR_PLOT_BAR_ALPHA 0.35

typedef enum { SERIES_LINE, SERIES_HIST, SERIES_CONTOUR } series_kind;

typedef struct series {
    series_kind kind;
    sr_plot_style style;
    char label[128];
    double *x, *y; /* line: n points; hist: x = edges (n+1), y = counts (n) */
    size_t n;
    double *z;     /* contour: z[ny][nx]; x[nx], y[ny] */
    size_t nx, ny;
    int nlev;
} series;

struct sr_plot {
    char title[256], xlabel[128], ylabel[128];
    int flags;
    int width, height;
    bool fix_x, fix_y;
    double xlo, xhi, ylo, yhi;
    series *s;
    size_t ns, cap;
    bool failed; /* an allocation failed while adding a series */
};

/* Okabe & Ito's colour-blind-safe palette (without its yellow, too pale on
 * white). cmap0: 0 background, 1 axes and text, 2 grid, 3.. series. */
static const int PAL_R[] = {255, 0, 215, 0, 213, 0, 204, 230, 86, 0};
static const int PAL_G[] = {255, 0, 215, 114, 94, 158, 121, 159, 180, 0};
static const int PAL_B[] = {255, 0, 215, 178, 0, 115, 167, 0, 233, 0};
enum { COL_BG = 0, COL_FG = 1, COL_GRID = 2, COL_FIRST_SERIES = 3 };
#define PAL_N ((int)(sizeof PAL_R / sizeof PAL_R[0]))
#define N_SERIES_COLOURS (PAL_N - COL_FIRST_SERIES)

static void copy_text(char *dst, size_t size, const char *src)
{
    /* '#' is PLplot's text escape character: "##" draws one '#'. */
    size_t k = 0;
    for (const char *c = src ? src : ""; *c && k + 2 < size; c++) {
        if (*c == '#')
            dst[k++] = '#';
        dst[k++] = *c;
    }
    dst[k] = '\0';
}

sr_plot *sr_plot_new(const char *title, const char *xlabel, const char *ylabel, int flags)
{
    sr_plot *p = calloc(1, sizeof *p);
    if (!p)
        return NULL;
    copy_text(p->title, sizeof p->title, title);
    copy_text(p->xlabel, sizeof p->xlabel, xlabel);
    copy_text(p->ylabel, sizeof p->ylabel, ylabel);
    p->flags = flags;
    p->width = SR_PLOT_DEFAULT_W;
    p->height = SR_PLOT_DEFAULT_H;
    return p;
}

void sr_plot_free(sr_plot *p)
{
    if (!p)
        return;
    for (size_t i = 0; i < p->ns; i++) {
        free(p->s[i].x);
        free(p->s[i].y);
        free(p->s[i].z);
    }
    free(p->s);
    free(p);
}

void sr_plot_size(sr_plot *p, int width, int height)
{
    if (p && width > 0 && height > 0) {
        p->width = width;
        p->height = height;
    }
}

void sr_plot_xrange(sr_plot *p, double lo, double hi)
{
    if (p && isfinite(lo) && isfinite(hi) && lo < hi) {
        p->fix_x = true;
        p->xlo = lo;
        p->xhi = hi;
    }
}

void sr_plot_yrange(sr_plot *p, double lo, double hi)
{
    if (p && isfinite(lo) && isfinite(hi) && lo < hi) {
        p->fix_y = true;
        p->ylo = lo;
        p->yhi = hi;
    }
}

static series *push_series(sr_plot *p, series_kind kind, const char *label)
{
    if (p->ns == p->cap) {
        size_t cap = p->cap ? 2 * p->cap : 8;
        series *s = realloc(p->s, cap * sizeof *s);
        if (!s) {
            p->failed = true;
            return NULL;
        }
        p->s = s;
        p->cap = cap;
    }
    series *s = &p->s[p->ns];
    memset(s, 0, sizeof *s);
    s->kind = kind;
    copy_text(s->label, sizeof s->label, label);
    return s;
}

static double *dup_array(const double *v, size_t n)
{
    if (n > SIZE_MAX / sizeof(double) / 2)
        return NULL; /* no figure holds that many points */
    double *c = malloc((n ? n : 1) * sizeof *c);
    if (c && n)
        memcpy(c, v, n * sizeof *c);
    return c;
}

/* Counts a series whose data were copied, or drops it and marks the plot
 * failed when a copy could not be made (z is NULL for line and histogram
 * series, so only their two arrays are checked). */
static void commit_series(sr_plot *p, series *s, bool need_z)
{
    if (!s->x || !s->y || (need_z && !s->z)) {
        free(s->x);
        free(s->y);
        free(s->z);
        p->failed = true;
        return;
    }
    p->ns++;
}

void sr_plot_line(sr_plot *p, const double *x, const double *y, size_t n, const char *label,
                  sr_plot_style style)
{
    if (!p || (n && (!x || !y)))
        return;
    series *s = push_series(p, SERIES_LINE, label);
    if (!s)
        return;
    s->style = style;
    s->x = dup_array(x, n);
    s->y = dup_array(y, n);
    s->n = n;
    commit_series(p, s, false);
}

void sr_plot_histogram(sr_plot *p, const double *edges, const double *counts, size_t nbins,
                       const char *label)
{
    if (!p || !nbins || !edges || !counts)
        return;
    series *s = push_series(p, SERIES_HIST, label);
    if (!s)
        return;
    s->x = dup_array(edges, nbins + 1);
    s->y = dup_array(counts, nbins);
    s->n = nbins;
    commit_series(p, s, false);
}

void sr_plot_contour(sr_plot *p, const double *x, size_t nx, const double *y, size_t ny,
                     const double *z, int nlev)
{
    if (!p || nx < 2 || ny < 2 || !x || !y || !z)
        return;
    series *s = push_series(p, SERIES_CONTOUR, "");
    if (!s)
        return;
    s->x = dup_array(x, nx);
    s->y = dup_array(y, ny);
    s->z = dup_array(z, nx * ny);
    s->nx = nx;
    s->ny = ny;
    s->nlev = nlev < 2 ? 2 : nlev;
    commit_series(p, s, true);
}

/* ---- rendering ---- */

/* A value as drawn on a possibly logarithmic axis; NAN when not drawable. */
static double axis_value(double v, bool logaxis)
{
    if (!isfinite(v))
        return NAN;
    if (logaxis)
        return v > 0 ? log10(v) : NAN;
    return v;
}

typedef struct range {
    double lo, hi;
    bool any;
} range;

static void range_add(range *r, double v)
{
    if (!isfinite(v))
        return;
    if (!r->any) {
        r->lo = r->hi = v;
        r->any = true;
    } else {
        if (v < r->lo)
            r->lo = v;
        if (v > r->hi)
            r->hi = v;
    }
}

static void data_ranges(const sr_plot *p, range *rx, range *ry)
{
    bool lx = p->flags & SR_PLOT_LOGX, ly = p->flags & SR_PLOT_LOGY;
    for (size_t i = 0; i < p->ns; i++) {
        const series *s = &p->s[i];
        if (s->kind == SERIES_LINE) {
            for (size_t k = 0; k < s->n; k++) {
                double X = axis_value(s->x[k], lx), Y = axis_value(s->y[k], ly);
                if (isfinite(X) && isfinite(Y)) {
                    range_add(rx, X);
                    range_add(ry, Y);
                }
            }
        } else if (s->kind == SERIES_HIST) {
            for (size_t k = 0; k <= s->n; k++)
                range_add(rx, axis_value(s->x[k], lx));
            for (size_t k = 0; k < s->n; k++)
                range_add(ry, axis_value(s->y[k], ly));
            if (!ly)
                range_add(ry, 0.0); /* bars stand on zero */
        } else {
            for (size_t k = 0; k < s->nx; k++)
                range_add(rx, axis_value(s->x[k], lx));
            for (size_t k = 0; k < s->ny; k++)
                range_add(ry, axis_value(s->y[k], ly));
        }
    }
}

/* A drawable, non-empty interval: PLplot refuses plwind with lo == hi. */
static void settle_range(range *r, bool logaxis, double margin)
{
    if (!r->any) {
        r->lo = logaxis ? 0.0 : 0.0;
        r->hi = 1.0;
        return;
    }
    if (r->hi - r->lo <= 1e-12 * (fabs(r->lo) + fabs(r->hi)) || r->hi == r->lo) {
        double half = logaxis ? 0.5 : (fabs(r->lo) > 0 ? 0.1 * fabs(r->lo) : 1.0);
        r->lo -= half;
        r->hi += half;
        return;
    }
    double pad = margin * (r->hi - r->lo);
    r->lo -= pad;
    r->hi += pad;
}

static void set_line_style(sr_plot_style style)
{
    /* plstyl marks and spaces are in micrometres of the page. */
    static const PLINT dash_mark[] = {3000}, dash_space[] = {1500};
    static const PLINT dot_mark[] = {400}, dot_space[] = {1000};
    switch (style) {
    case SR_PLOT_DASHED:
        plstyl(1, dash_mark, dash_space);
        break;
    case SR_PLOT_DOTTED:
        plstyl(1, dot_mark, dot_space);
        break;
    default:
        plstyl(0, NULL, NULL);
        break;
    }
}

/* Append (x, y) keeping the min and max of each pixel column (see the file
 * comment); the column of a point follows from the x range. */
static size_t reduce_columns(const double *x, const double *y, size_t n, double xlo,
                             double xhi, int columns, double *ox, double *oy)
{
    size_t m = 0, i = 0;
    double scale = columns / (xhi - xlo);
    while (i < n) {
        long col = (long)floor((x[i] - xlo) * scale);
        size_t j = i, imin = i, imax = i;
        while (j < n && (long)floor((x[j] - xlo) * scale) == col) {
            if (y[j] < y[imin])
                imin = j;
            if (y[j] > y[imax])
                imax = j;
            j++;
        }
        /* the lowest and highest of the column in x order; the series' own
         * first and last points are kept too, so it starts and ends where
         * it does */
        size_t keep[4] = {i == 0 ? 0 : SIZE_MAX, imin < imax ? imin : imax,
                          imin < imax ? imax : imin, j == n ? n - 1 : SIZE_MAX};
        for (int k = 0; k < 4; k++) {
            if (keep[k] == SIZE_MAX)
                continue;
            if (m > 0 && ox[m - 1] == x[keep[k]] && oy[m - 1] == y[keep[k]])
                continue;
            ox[m] = x[keep[k]];
            oy[m] = y[keep[k]];
            m++;
        }
        i = j;
    }
    return m;
}

static bool nondecreasing(const double *x, size_t n)
{
    for (size_t i = 1; i < n; i++)
        if (x[i] < x[i - 1])
            return false;
    return true;
}

/* Draw one line: split at points that cannot be drawn (gaps). */
static sr_status draw_line(const sr_plot *p, const series *s, int colour, double xlo, double xhi)
{
    bool lx = p->flags & SR_PLOT_LOGX, ly = p->flags & SR_PLOT_LOGY;
    double *bx = malloc((s->n ? s->n : 1) * sizeof *bx);
    double *by = malloc((s->n ? s->n : 1) * sizeof *by);
    double *rx = malloc((s->n ? s->n : 1) * sizeof *rx);
    double *ry = malloc((s->n ? s->n : 1) * sizeof *ry);
    if (!bx || !by || !rx || !ry) {
        free(bx), free(by), free(rx), free(ry);
        return SR_E_NOMEM;
    }
    plcol0(colour);
    plwidth(1.5);
    set_line_style(s->style);
    size_t k = 0;
    while (k < s->n) {
        size_t m = 0;
        for (; k < s->n; k++) {
            double X = axis_value(s->x[k], lx), Y = axis_value(s->y[k], ly);
            if (!isfinite(X) || !isfinite(Y)) {
                k++;
                break;
            }
            bx[m] = X;
            by[m] = Y;
            m++;
        }
        if (m == 0)
            continue;
        if (s->style == SR_PLOT_POINTS) {
            plpoin((PLINT)m, bx, by, 4); /* Hershey code 4: small circle */
            continue;
        }
        const double *dx = bx, *dy = by;
        int columns = p->width;
        if (m > (size_t)SR_PLOT_POINTS_PER_COLUMN * (size_t)columns && nondecreasing(bx, m)) {
            m = reduce_columns(bx, by, m, xlo, xhi, columns, rx, ry);
            dx = rx;
            dy = ry;
        }
        if (m == 1)
            plpoin(1, dx, dy, 1);
        else
            plline((PLINT)m, dx, dy);
    }
    plstyl(0, NULL, NULL);
    free(bx), free(by), free(rx), free(ry);
    return SR_OK;
}

static void draw_histogram(const sr_plot *p, const series *s, int colour)
{
    bool lx = p->flags & SR_PLOT_LOGX, ly = p->flags & SR_PLOT_LOGY;
    double base = ly ? -300.0 : 0.0; /* log axis: bars from below the frame */
    plscol0a(colour, PAL_R[colour], PAL_G[colour], PAL_B[colour], SR_PLOT_BAR_ALPHA);
    plwidth(1.0);
    for (size_t k = 0; k < s->n; k++) {
        double x0 = axis_value(s->x[k], lx), x1 = axis_value(s->x[k + 1], lx);
        double y1 = axis_value(s->y[k], ly);
        if (!isfinite(x0) || !isfinite(x1) || !isfinite(y1) || (!ly && y1 == 0.0))
            continue;
        double bxs[4] = {x0, x0, x1, x1}, bys[4] = {base, y1, y1, base};
        plcol0(colour);
        plfill(4, bxs, bys);
    }
    /* outline at full opacity: the staircase of the bar tops */
    plscol0a(colour, PAL_R[colour], PAL_G[colour], PAL_B[colour], 1.0);
    plcol0(colour);
    for (size_t k = 0; k < s->n; k++) {
        double x0 = axis_value(s->x[k], lx), x1 = axis_value(s->x[k + 1], lx);
        double y1 = axis_value(s->y[k], ly);
        if (!isfinite(x0) || !isfinite(x1) || !isfinite(y1) || (!ly && y1 == 0.0))
            continue;
        double ox[4] = {x0, x0, x1, x1}, oy[4] = {base, y1, y1, base};
        plline(4, ox, oy);
    }
}

/* Filled contours with a colour bar; NOMEM on allocation failure. */
static sr_status draw_contour(const sr_plot *p, const series *s)
{
    bool lx = p->flags & SR_PLOT_LOGX, ly = p->flags & SR_PLOT_LOGY;
    size_t nx = s->nx, ny = s->ny;
    PLFLT **a = malloc(nx * sizeof *a);
    double *cells = malloc(nx * ny * sizeof *cells);
    double *xg = malloc(nx * sizeof *xg), *yg = malloc(ny * sizeof *yg);
    double *lev = malloc(((size_t)s->nlev + 1) * sizeof *lev);
    if (!a || !cells || !xg || !yg || !lev) {
        free(a), free(cells), free(xg), free(yg), free(lev);
        return SR_E_NOMEM;
    }
    range rz = {0, 0, false};
    for (size_t i = 0; i < nx; i++) {
        a[i] = cells + i * ny;
        for (size_t j = 0; j < ny; j++) {
            a[i][j] = s->z[j * nx + i]; /* plshades wants a[ix][iy] */
            range_add(&rz, a[i][j]);
        }
    }
    for (size_t i = 0; i < nx; i++)
        xg[i] = axis_value(s->x[i], lx);
    for (size_t j = 0; j < ny; j++)
        yg[j] = axis_value(s->y[j], ly);
    settle_range(&rz, false, 0.0);
    for (int l = 0; l <= s->nlev; l++)
        lev[l] = rz.lo + (rz.hi - rz.lo) * l / s->nlev;
    PLcGrid grid = {xg, yg, NULL, (PLINT)nx, (PLINT)ny, 0};
    plshades((PLFLT_MATRIX)a, (PLINT)nx, (PLINT)ny, NULL, xg[0], xg[nx - 1], yg[0], yg[ny - 1],
             lev, (PLINT)s->nlev + 1, 0.0, 0, 0.0, plfill, true, pltr1, &grid);
    /* colour bar to the right of the frame, labelled by PLplot */
    PLFLT cw, ch;
    PLINT nvals[1] = {s->nlev + 1};
    const PLFLT *vals[1] = {lev};
    const char *axis_opts[1] = {"bcvtm"};
    PLFLT ticks[1] = {0.0};
    PLINT subticks[1] = {0};
    plcol0(COL_FG);
    plcolorbar(&cw, &ch, PL_COLORBAR_SHADE | PL_COLORBAR_SHADE_LABEL, PL_POSITION_RIGHT, 0.02,
               0.0, 0.03, 1.0, COL_BG, COL_FG, 1, 0.0, 0.0, 0, 0.0, 0, NULL, NULL, 1, axis_opts,
               ticks, subticks, nvals, (PLFLT_MATRIX)vals);
    free(a), free(cells), free(xg), free(yg), free(lev);
    return SR_OK;
}

static void draw_legend(const sr_plot *p)
{
    PLINT opt[64], tcol[64], lcol[64], lsty[64], bcol[64], bpat[64], scol[64], snum[64];
    PLFLT lw[64], bsc[64], blw[64], ssc[64];
    const char *text[64], *sym[64];
    PLINT n = 0;
    for (size_t i = 0; i < p->ns && n < 64; i++) {
        const series *s = &p->s[i];
        if (s->kind == SERIES_CONTOUR || !s->label[0])
            continue;
        int colour = COL_FIRST_SERIES + (int)(i % N_SERIES_COLOURS);
        opt[n] = s->kind == SERIES_HIST ? PL_LEGEND_COLOR_BOX
                 : s->style == SR_PLOT_POINTS ? PL_LEGEND_SYMBOL
                                              : PL_LEGEND_LINE;
        tcol[n] = COL_FG;
        text[n] = s->label;
        lcol[n] = colour;
        lsty[n] = s->style == SR_PLOT_DASHED ? 3 : s->style == SR_PLOT_DOTTED ? 2 : 1;
        lw[n] = 1.5;
        bcol[n] = colour;
        bpat[n] = 0;
        bsc[n] = 0.8;
        blw[n] = 1.0;
        scol[n] = colour;
        ssc[n] = 1.0;
        snum[n] = 3;
        sym[n] = "#(850)"; /* a small circle, as plpoin code 4 */
        n++;
    }
    if (n == 0)
        return;
    PLFLT w, h;
    plschr(0.0, 0.8);
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_RIGHT, 0.01, 0.01, 0.06, COL_BG,
             COL_FG, 1, 0, 0, n, opt, 0.8, 0.9, 1.6, 0.0, tcol, (PLCHAR_MATRIX)text, bcol, bpat,
             bsc, blw, lcol, lsty, lw, scol, ssc, snum, (PLCHAR_MATRIX)sym);
    plschr(0.0, 1.0);
}

static void set_palette(void)
{
    plscmap0((PLINT *)PAL_R, (PLINT *)PAL_G, (PLINT *)PAL_B, PAL_N);
    /* cmap1 for contours: dark blue - teal - yellow (viridis-like ramp) */
    PLFLT pos[3] = {0.0, 0.5, 1.0};
    PLFLT r[3] = {0.27, 0.13, 0.99}, g[3] = {0.00, 0.57, 0.91}, b[3] = {0.33, 0.55, 0.14};
    plscmap1l(1, 3, pos, r, g, b, NULL);
}

/* Render into the already-initialised current stream. */
static sr_status render(const sr_plot *p)
{
    bool lx = p->flags & SR_PLOT_LOGX, ly = p->flags & SR_PLOT_LOGY;
    range rx = {0, 0, false}, ry = {0, 0, false};
    data_ranges(p, &rx, &ry);
    settle_range(&rx, lx, 0.0);
    settle_range(&ry, ly, ly ? 0.02 : SR_PLOT_Y_MARGIN);
    if (p->fix_x) {
        double lo = axis_value(p->xlo, lx), hi = axis_value(p->xhi, lx);
        if (isfinite(lo) && isfinite(hi) && lo < hi)
            rx.lo = lo, rx.hi = hi;
    }
    if (p->fix_y) {
        double lo = axis_value(p->ylo, ly), hi = axis_value(p->yhi, ly);
        if (isfinite(lo) && isfinite(hi) && lo < hi)
            ry.lo = lo, ry.hi = hi;
    }
    bool has_contour = false;
    for (size_t i = 0; i < p->ns; i++)
        has_contour |= p->s[i].kind == SERIES_CONTOUR;

    pladv(0);
    plschr(0.0, 1.0);
    plvsta();
    if (has_contour) {
        PLFLT xmin, xmax, ymin, ymax;
        plgvpd(&xmin, &xmax, &ymin, &ymax);
        plvpor(xmin, xmax - 0.12, ymin, ymax); /* room for the colour bar */
    }
    plwind(rx.lo, rx.hi, ry.lo, ry.hi);

    char xopt[16] = "bcnst", yopt[16] = "bcnstv";
    if (lx)
        strcat(xopt, "l");
    if (ly)
        strcat(yopt, "l");
    /* light grid first, so the data is drawn over it */
    plcol0(COL_GRID);
    plwidth(0.5);
    plbox(lx ? "gl" : "g", 0.0, 0, ly ? "gl" : "g", 0.0, 0);

    sr_status st = SR_OK;
    for (size_t i = 0; i < p->ns && st == SR_OK; i++) {
        const series *s = &p->s[i];
        int colour = COL_FIRST_SERIES + (int)(i % N_SERIES_COLOURS);
        if (s->kind == SERIES_LINE)
            st = draw_line(p, s, colour, rx.lo, rx.hi);
        else if (s->kind == SERIES_HIST)
            draw_histogram(p, s, colour);
        else
            st = draw_contour(p, s);
    }
    plcol0(COL_FG);
    plwidth(1.0);
    plbox(xopt, 0.0, 0, yopt, 0.0, 0);
    pllab(p->xlabel, p->ylabel, p->title);
    if (p->ns == 0)
        plmtex("t", -2.0, 0.5, 0.5, "(no data)");
    draw_legend(p);
    return st;
}

/* PLplot's svg driver puts every attribute on its own indented line, which
 * is most of a figure's bytes. A run of white space that holds a line break
 * becomes one space (one line break after the XML declaration, kept for
 * readers that want the prolog on its own line): the driver writes text
 * content as character references, so no text is touched. */
static size_t compact_whitespace(char *s, size_t n)
{
    size_t w = 0;
    bool first_break = true;
    for (size_t r = 0; r < n;) {
        if (s[r] == ' ' || s[r] == '\n' || s[r] == '\t' || s[r] == '\r') {
            size_t e = r;
            bool brk = false;
            while (e < n && (s[e] == ' ' || s[e] == '\n' || s[e] == '\t' || s[e] == '\r'))
                brk |= s[e++] == '\n';
            if (brk) {
                s[w++] = first_break ? '\n' : ' ';
                first_break = false;
            } else {
                while (r < e)
                    s[w++] = s[r++];
            }
            r = e;
        } else {
            s[w++] = s[r++];
        }
    }
    if (w && s[w - 1] == ' ')
        s[w - 1] = '\n';
    s[w] = '\0';
    return w;
}

sr_status sr_plot_svg_string(sr_plot *p, char **svg, size_t *len, sr_error *err)
{
    if (!p || !svg)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "sr_plot_svg_string: no figure");
    *svg = NULL;
    if (len)
        *len = 0;
    if (p->failed)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1,
                            "figure '%s': a series could not be stored", p->title);

    if (!sr_plplot())
        return sr_error_set(err, SR_E_UNSUPPORTED, NULL, -1, -1, "figure '%s': %s", p->title,
                            sr_plplot_why());
    const char *tmpdir = getenv("TMPDIR");
    char path[512];
    snprintf(path, sizeof path, "%s/snowride-plot-XXXXXX", tmpdir && *tmpdir ? tmpdir : "/tmp");
    int fd = mkstemp(path);
    if (fd < 0)
        return sr_error_set(err, SR_E_IO, path, -1, -1, "cannot create a temporary file (%s)",
                            strerror(errno));
    close(fd);

    PLINT prev, strm;
    plgstrm(&prev);
    plmkstrm(&strm);
    if (strm < 0) {
        unlink(path);
        return sr_error_set(err, SR_E_INTERNAL, NULL, -1, -1, "PLplot: no free stream");
    }
    plsdev("svg");
    plsfnam(path);
    plspage(0.0, 0.0, p->width, p->height, 0, 0);
    set_palette();
    plinit();
    sr_status st = render(p);
    plend1();
    plsstrm(prev);

    char *data = NULL;
    size_t size = 0;
    sr_error rerr;
    sr_status rst = sr_read_file(path, &data, &size, &rerr);
    unlink(path);
    if (st != SR_OK) {
        free(data);
        return sr_error_set(err, st, NULL, -1, -1, "figure '%s': rendering failed", p->title);
    }
    if (rst != SR_OK) {
        if (err)
            *err = rerr;
        return rst;
    }
    if (size == 0 || !strstr(data, "</svg>")) {
        free(data);
        return sr_error_set(err, SR_E_INTERNAL, path, -1, -1,
                            "PLplot's svg device wrote no complete SVG for '%s'", p->title);
    }
    size = compact_whitespace(data, size);
    *svg = data;
    if (len)
        *len = size;
    return SR_OK;
}

sr_status sr_plot_write_svg(sr_plot *p, const char *path, bool force, sr_error *err)
{
    char *svg = NULL;
    size_t len = 0;
    sr_status st = sr_plot_svg_string(p, &svg, &len, err);
    if (st != SR_OK)
        return st;
    st = sr_write_file_atomic(path, svg, len, force, err);
    free(svg);
    return st;
}
