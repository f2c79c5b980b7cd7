/* doe_report.c — report.html of a study: the tables Design-Expert gave the
 * seed (Tables 5.2, 5.4; the fitted model in coded and natural units with
 * R^2, adjusted and predicted R^2) and its figures as inline SVG through core
 * plot.h: the half-normal plot of effects (Fig. 5.3), the main effects
 * (Fig. 5.4) and the fitted surface over two factors (Figs. 5.6-5.8). */
#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe_io.h"
#include "snowride/fsutil.h"
#include "snowride/plot.h"

#define CONTOUR_GRID 41   /* points per axis of the fitted surface */
#define CONTOUR_LEVELS 12
#define HALFNORMAL_LABELLED 6 /* largest effects drawn as their own, named series */

static void html_text(FILE *f, const char *s)
{
    for (; *s; s++)
        switch (*s) {
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '&': fputs("&amp;", f); break;
        default: fputc(*s, f);
        }
}

/* Write svg with its element ids prefixed: PLplot names its clip path
 * "text-clipping0" in every file, and inline SVGs share one id space, so the
 * second figure's text would be clipped by the first figure's path. */
static void put_svg_prefixed(FILE *f, const char *svg, int fig)
{
    for (const char *c = svg; *c;) {
        if (!strncmp(c, "id=\"", 4)) {
            fprintf(f, "id=\"fig%d-", fig);
            c += 4;
        } else if (!strncmp(c, "url(#", 5)) {
            fprintf(f, "url(#fig%d-", fig);
            c += 5;
        } else if (!strncmp(c, "href=\"#", 7)) {
            fprintf(f, "href=\"#fig%d-", fig);
            c += 7;
        } else {
            fputc(*c++, f);
        }
    }
}

static void embed(FILE *f, sr_plot *p, const char *caption, int *fig)
{
    char *svg = NULL;
    size_t len = 0;
    sr_error e;
    fprintf(f, "<figure>");
    if (sr_plot_svg_string(p, &svg, &len, &e) == SR_OK) {
        /* skip the XML declaration: the SVG goes inline */
        const char *start = strstr(svg, "<svg");
        put_svg_prefixed(f, start ? start : svg, ++*fig);
    } else {
        char m[1400];
        fprintf(f, "<p>figure not drawn: ");
        html_text(f, sr_error_format(&e, m, sizeof m));
        fprintf(f, "</p>");
    }
    fprintf(f, "<figcaption>");
    html_text(f, caption);
    fprintf(f, "</figcaption></figure>\n");
    free(svg);
    sr_plot_free(p);
}

static void num(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "<td>%.6g</td>", v);
    else
        fprintf(f, "<td>&ndash;</td>");
}

static void fit_table(FILE *f, const sr_doe_fit *fit, const sr_doe_factors *fs, const char *what)
{
    char nm[64], lb[256];
    fprintf(f, "<h3>%s model (%s)</h3>\n<p>%zu observations, %zu terms, %zu residual degrees of "
               "freedom. R&sup2; %.5g, adjusted R&sup2; %.5g, predicted R&sup2; %.5g (PRESS %.5g), "
               "&sigma; %.5g.</p>\n",
            what, sr_doe_model_name(fit->model), fit->n, fit->p, fit->dof, fit->r2, fit->r2adj,
            fit->r2pred, fit->press, fit->sigma);
    if (fit->naliased) {
        fprintf(f, "<p>Aliased terms dropped (linear combinations of earlier terms in this "
                   "design):");
        for (size_t i = 0; i < fit->naliased; i++)
            fprintf(f, " %s", sr_doe_term_name(&fit->aliased[i], fit->k, nm, sizeof nm));
        fprintf(f, "</p>\n");
    }
    fprintf(f, "<table><tr><th>term</th><th>label</th><th>coefficient (coded)</th><th>std "
               "error</th><th>t</th><th>P-value</th><th>&beta;</th></tr>\n");
    for (size_t i = 0; i < fit->p; i++) {
        fprintf(f, "<tr><td>%s</td><td>", sr_doe_term_name(&fit->terms[i], fit->k, nm, sizeof nm));
        html_text(f, sr_doe_term_label(&fit->terms[i], fs, lb, sizeof lb));
        fprintf(f, "</td>");
        num(f, fit->b[i]);
        num(f, fit->se[i]);
        num(f, fit->t[i]);
        num(f, fit->pval[i]);
        num(f, fit->beta[i]);
        fprintf(f, "</tr>\n");
    }
    fprintf(f, "</table>\n<p>In natural units:</p>\n<table><tr><th>term</th><th>coefficient"
               "</th></tr>\n");
    for (size_t i = 0; i < fit->nnat; i++) {
        fprintf(f, "<tr><td>");
        html_text(f, sr_doe_term_label(&fit->nat_terms[i], fs, lb, sizeof lb));
        fprintf(f, "</td>");
        num(f, fit->nat_b[i]);
        fprintf(f, "</tr>\n");
    }
    fprintf(f, "</table>\n");
}

static void figures(FILE *f, const sr_doe_analysis *a)
{
    int fig = 0; /* per report, so the same study gives the same bytes */
    const sr_doe_factors *fs = a->fs;
    size_t k = fs->k;
    if (a->has_effects && a->neffects > 0) {
        size_t m = a->neffects;
        double *x = malloc(m * sizeof *x), *y = malloc(m * sizeof *y);
        if (x && y) {
            for (size_t i = 0; i < m; i++) {
                x[i] = fabs(a->effects[i].effect);
                y[i] = a->effects[i].halfnormal;
            }
            sr_plot *p = sr_plot_new("Half-normal plot of the effects", "|effect|",
                                     "half-normal quantile", 0);
            /* room around the largest effect, which sits in the corner */
            sr_plot_xrange(p, 0.0, 1.08 * x[m - 1]);
            sr_plot_yrange(p, 0.0, 1.08 * y[m - 1]);
            sr_plot_line(p, x, y, m, "effects", SR_PLOT_POINTS);
            for (size_t r = 0; r < HALFNORMAL_LABELLED && r < m; r++) {
                size_t i = m - 1 - r;
                sr_plot_line(p, &x[i], &y[i], 1, a->effects[i].chain, SR_PLOT_POINTS);
            }
            embed(f, p, "Fig. 5.3 analogue: effects of the two-level design by magnitude against "
                        "half-normal quantiles; the labelled points are the largest effects "
                        "(alias chains up to 3-factor interactions).", &fig);
        }
        free(x);
        free(y);
    }
    /* Main effects from the linear model, others at their centre (Fig. 5.4). */
    {
        sr_plot *p = sr_plot_new("Main effects (linear model, others at centre)",
                                 "coded level", a->response_name, 0);
        for (size_t j = 0; j < k; j++) {
            double xs[2] = {-1, 1}, ys[2], pt[SR_DOE_MAX_FACTORS] = {0};
            for (int s = 0; s < 2; s++) {
                pt[j] = xs[s];
                ys[s] = sr_doe_predict(&a->linear, pt, NULL);
            }
            /* core plot.h cycles 7 colours: the next seven factors are dashed */
            sr_plot_line(p, xs, ys, 2, fs->f[j].name,
                         (j / 7) % 2 ? SR_PLOT_DASHED : SR_PLOT_SOLID);
        }
        embed(f, p, "Fig. 5.4 analogue: predicted response at each factor's low and high level "
                    "with every other factor at its centre. The 95 % intervals are in the "
                    "main-effects table.", &fig);
    }
    /* Fitted surface over two factors (Figs. 5.6-5.8). */
    if (k >= 2 && a->contour[0] != a->contour[1]) {
        size_t c0 = a->contour[0], c1 = a->contour[1];
        double lim = 1.0;
        for (size_t i = 0; i < a->d->n; i++)
            for (size_t j = 0; j < k; j++)
                lim = fmax(lim, fabs(a->d->x[i * k + j]));
        double gx[CONTOUR_GRID], gy[CONTOUR_GRID], *z = malloc(sizeof(double) * CONTOUR_GRID *
                                                              CONTOUR_GRID);
        if (z) {
            for (size_t i = 0; i < CONTOUR_GRID; i++) {
                double u = -lim + 2 * lim * (double)i / (CONTOUR_GRID - 1);
                gx[i] = sr_doe_natural(&fs->f[c0], u);
                gy[i] = sr_doe_natural(&fs->f[c1], u);
            }
            for (size_t r = 0; r < CONTOUR_GRID; r++)
                for (size_t c = 0; c < CONTOUR_GRID; c++) {
                    double pt[SR_DOE_MAX_FACTORS] = {0};
                    pt[c0] = sr_doe_coded(&fs->f[c0], gx[c]);
                    pt[c1] = sr_doe_coded(&fs->f[c1], gy[r]);
                    z[r * CONTOUR_GRID + c] = sr_doe_predict(&a->fit, pt, NULL);
                }
            char title[160];
            snprintf(title, sizeof title, "Fitted %s surface: %s", sr_doe_model_name(a->fit.model),
                     a->response_name);
            sr_plot *p = sr_plot_new(title, fs->f[c0].name, fs->f[c1].name, 0);
            sr_plot_contour(p, gx, CONTOUR_GRID, gy, CONTOUR_GRID, z, CONTOUR_LEVELS);
            double *px = malloc(a->d->n * sizeof *px), *py = malloc(a->d->n * sizeof *py);
            if (px && py) {
                for (size_t i = 0; i < a->d->n; i++) {
                    px[i] = sr_doe_natural(&fs->f[c0], a->d->x[i * k + c0]);
                    py[i] = sr_doe_natural(&fs->f[c1], a->d->x[i * k + c1]);
                }
                sr_plot_line(p, px, py, a->d->n, "design points", SR_PLOT_POINTS);
            }
            free(px);
            free(py);
            embed(f, p, "Figs. 5.6-5.8 analogue: the fitted model over the two factors with the "
                        "largest linear effects, every other factor at its centre; dots are the "
                        "design points (projected).", &fig);
        }
        free(z);
    }
}

/* The design: name, runs, and for a fraction its generators, resolution,
 * word-length pattern and the aliases of each main effect. */
static void design_section(FILE *f, const sr_doe_analysis *a)
{
    const sr_doe_factors *fs = a->fs;
    const sr_doe_design *d = a->d;
    fprintf(f, "<h2>Design</h2>\n<p>");
    html_text(f, d->name);
    fprintf(f, ": %zu runs, %zu failed. Response: ", d->n, a->nfailed);
    html_text(f, a->response_name);
    fprintf(f, ".</p>\n");
    if (d->p > 0) {
        char g[256];
        sr_doe_generators_text(d, g, sizeof g);
        fprintf(f, "<p>Generators %s; resolution %d; word-length pattern (from length 3):", g,
                a->alias.resolution);
        for (size_t L = 3; L <= d->k; L++)
            fprintf(f, " %zu", a->alias.wlp[L]);
        fprintf(f, ".</p>\n");
    }
    if (d->p > 0) {
        /* the aliases of each main effect up to three-factor interactions */
        fprintf(f, "<p>Aliases of the main effects (to 3-factor interactions):");
        for (size_t j = 0; j < fs->k; j++) {
            uint32_t al[1u << 12];
            size_t na = sr_doe_aliases_of(&a->alias, 1u << j, al, sizeof al / sizeof *al);
            fprintf(f, " %c", sr_doe_letter(j));
            for (size_t i = 0; i < na; i++)
                if (__builtin_popcount(al[i]) <= 3) {
                    char nm[32];
                    fprintf(f, " = %s", sr_doe_effect_name(al[i], nm, sizeof nm));
                }
            fprintf(f, j + 1 < fs->k ? ";" : ".");
        }
        fprintf(f, "</p>\n");
    }
}

/* Failed runs with their factor settings and the reason, so they can be rerun. */
static void failed_runs_table(FILE *f, const sr_doe_analysis *a)
{
    const sr_doe_factors *fs = a->fs;
    const sr_doe_design *d = a->d;
    fprintf(f, "<h3>Failed runs</h3>\n<table><tr><th>run</th>");
    for (size_t j = 0; j < fs->k; j++) {
        fprintf(f, "<th>");
        html_text(f, fs->f[j].name);
        fprintf(f, "</th>");
    }
    fprintf(f, "<th>message</th></tr>\n");
    for (size_t i = 0; i < d->n; i++) {
        if (!a->out[i].status)
            continue;
        fprintf(f, "<tr><td>%zu</td>", i + 1);
        for (size_t j = 0; j < fs->k; j++)
            num(f, sr_doe_natural(&fs->f[j], d->x[i * d->k + j]));
        fprintf(f, "<td style=\"text-align:left\">");
        html_text(f, a->out[i].message);
        fprintf(f, "</td></tr>\n");
    }
    fprintf(f, "</table>\n");
}

/* Coded letter, name, parameter path and the low/high levels of each factor. */
static void factor_table(FILE *f, const sr_doe_analysis *a)
{
    const sr_doe_factors *fs = a->fs;
    fprintf(f, "<table><tr><th>coded</th><th>factor</th><th>parameter</th><th>low</th>"
               "<th>high</th></tr>\n");
    for (size_t j = 0; j < fs->k; j++) {
        fprintf(f, "<tr><td>%c</td><td>", sr_doe_letter(j));
        html_text(f, fs->f[j].name);
        fprintf(f, "</td><td>");
        html_text(f, fs->f[j].path);
        fprintf(f, "</td><td>%.6g</td><td>%.6g</td></tr>\n", fs->f[j].low, fs->f[j].high);
    }
    fprintf(f, "</table>\n");
}

/* Table 5.2 of the seed: terms ranked by P-value and by |standardised beta|. */
static void ranking_table(FILE *f, const sr_doe_analysis *a)
{
    const sr_doe_factors *fs = a->fs;
    size_t byp[SR_DOE_MAX_FACTORS + 1], byb[SR_DOE_MAX_FACTORS + 1];
    sr_doe_rank(&a->linear, byp, byb);
    char lb[256];
    fprintf(f, "<h2>Ranking of the terms (Table 5.2)</h2>\n<table><tr><th>rank</th><th>term"
               "</th><th>P-value</th><th>term</th><th>|&beta;|</th></tr>\n");
    for (size_t r = 0; r < a->linear.p; r++) {
        fprintf(f, "<tr><td>%zu</td><td>", r + 1);
        html_text(f, sr_doe_term_label(&a->linear.terms[byp[r]], fs, lb, sizeof lb));
        fprintf(f, "</td>");
        num(f, a->linear.pval[byp[r]]);
        fprintf(f, "<td>");
        html_text(f, sr_doe_term_label(&a->linear.terms[byb[r]], fs, lb, sizeof lb));
        fprintf(f, "</td>");
        num(f, fabs(a->linear.beta[byb[r]]));
        fprintf(f, "</tr>\n");
    }
    fprintf(f, "</table>\n");
}

/* Main effects with 95 % intervals (Fig. 5.4's I-beams). */
static void main_effects_table(FILE *f, const sr_doe_analysis *a)
{
    const sr_doe_factors *fs = a->fs;
    fprintf(f, "<h2>Main effects</h2>\n<table><tr><th>factor</th><th>at low</th><th>&plusmn;95 "
               "%%</th><th>at high</th><th>&plusmn;95 %%</th></tr>\n");
    for (size_t j = 0; j < fs->k; j++) {
        double pt[SR_DOE_MAX_FACTORS] = {0}, se_lo, se_hi, lo, hi;
        pt[j] = -1;
        lo = sr_doe_predict(&a->linear, pt, &se_lo);
        pt[j] = 1;
        hi = sr_doe_predict(&a->linear, pt, &se_hi);
        double tq = 1.96; /* normal quantile when the t quantile is not available */
        if (a->linear.dof > 0)
            tq = gsl_cdf_tdist_Qinv(0.025, (double)a->linear.dof);
        fprintf(f, "<tr><td>");
        html_text(f, fs->f[j].name);
        fprintf(f, "</td>");
        num(f, lo);
        num(f, tq * se_lo);
        num(f, hi);
        num(f, tq * se_hi);
        fprintf(f, "</tr>\n");
    }
    fprintf(f, "</table>\n");
}

/* Table 5.4 of the seed: steepest-descent increments in natural units. */
static void descent_table(FILE *f, const sr_doe_analysis *a)
{
    const sr_doe_factors *fs = a->fs;
    fprintf(f, "<h2>Steepest-descent increments (Table 5.4 rule)</h2>\n<p>The key factor ");
    html_text(f, fs->f[a->key].name);
    fprintf(f, " moves one coded unit against the gradient of the linear model, the others in "
               "proportion to their coefficients. Natural units:</p>\n<table><tr>");
    for (size_t j = 0; j < fs->k; j++) {
        fprintf(f, "<th>");
        html_text(f, fs->f[j].name);
        fprintf(f, "</th>");
    }
    fprintf(f, "</tr><tr>");
    for (size_t j = 0; j < fs->k; j++)
        num(f, a->dnat[j]);
    fprintf(f, "</tr></table>\n");
}

/* Effects by alias chain, largest first. */
static void effects_table(FILE *f, const sr_doe_analysis *a)
{
    fprintf(f, "<h2>Effects (largest first)</h2>\n<table><tr><th>alias chain</th><th>effect"
               "</th></tr>\n");
    for (size_t i = a->neffects; i-- > 0;) {
        fprintf(f, "<tr><td>");
        html_text(f, a->effects[i].chain);
        fprintf(f, "</td>");
        num(f, a->effects[i].effect);
        fprintf(f, "</tr>\n");
    }
    fprintf(f, "</table>\n");
}

sr_status sr_doe_report_write(const char *path, const sr_doe_analysis *a, const char *title,
                              const char *notes_html, bool force, sr_error *err)
{
    sr_afile *af;
    sr_status s = sr_afile_open(path, force, &af, err);
    if (s)
        return s;
    FILE *f = sr_afile_stream(af);
    const sr_doe_factors *fs = a->fs;
    fprintf(f, "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>");
    html_text(f, title);
    fprintf(f, "</title>\n<style>body{font-family:sans-serif;max-width:1000px;margin:auto}"
               "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #aaa;"
               "padding:2px 6px;text-align:right}figure{margin:12px 0}</style></head><body>\n<h1>");
    html_text(f, title);
    fprintf(f, "</h1>\n");
    if (notes_html)
        fputs(notes_html, f);
    design_section(f, a);
    if (a->out && a->nfailed)
        failed_runs_table(f, a);
    factor_table(f, a);
    ranking_table(f, a);
    main_effects_table(f, a);
    descent_table(f, a);
    fprintf(f, "<h2>Models</h2>\n");
    fit_table(f, &a->linear, fs, "Linear");
    if (a->fit.model != SR_DOE_LINEAR)
        fit_table(f, &a->fit, fs, "Chosen");
    if (a->has_effects)
        effects_table(f, a);
    fprintf(f, "<h2>Figures</h2>\n");
    figures(f, a);
    fprintf(f, "</body></html>\n");
    return sr_afile_commit(af, err);
}
