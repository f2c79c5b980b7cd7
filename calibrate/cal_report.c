/* cal_report.c — the calibration's report page (self-contained HTML, inline
 * SVG through core/plot.h): parameter intervals, Table 4.3 rms ratios with
 * the input and the calibrated vehicle side by side (§4.3.1), residuals per
 * group before and after, the convergence history. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/fsutil.h"
#include "snowride/plot.h"
#include "cal_internal.h"

static void esc(FILE *o, const char *s)
{
    for (; *s; s++)
        if (*s == '<')
            fputs("&lt;", o);
        else if (*s == '>')
            fputs("&gt;", o);
        else if (*s == '&')
            fputs("&amp;", o);
        else
            fputc(*s, o);
}

static void params_table(FILE *o, const sr_cal_problem *c)
{
    fputs("<h2>Parameters</h2>\n<table><tr><th>parameter</th><th>bounds</th><th>start</th>"
          "<th>estimate</th><th>95 % interval</th><th>identifiable</th></tr>\n", o);
    for (size_t j = 0; j < c->np; j++) {
        const sr_cal_param *p = &c->p[j];
        fprintf(o, "<tr><td>%s</td><td>%.4g … %.4g</td><td>%.5g</td><td>%.5g</td>"
                   "<td>[%.5g, %.5g]</td><td>",
                p->path, p->lo, p->hi, p->start, p->value, p->ci_lo, p->ci_hi);
        if (p->identifiable)
            fputs("yes", o);
        else {
            fputs("<b>no</b>: ", o);
            esc(o, p->note);
        }
        fputs("</td></tr>\n", o);
    }
    fprintf(o, "</table>\n<p>Condition number of the column-scaled Jacobian: %.3g.</p>\n",
            c->cond);
    fputs("<h3>Correlation</h3>\n<table><tr><th></th>", o);
    for (size_t j = 0; j < c->np; j++)
        fprintf(o, "<th>%zu</th>", j + 1);
    fputs("</tr>\n", o);
    for (size_t j = 0; j < c->np; j++) {
        fprintf(o, "<tr><td>%zu %s</td>", j + 1, c->p[j].path);
        for (size_t k = 0; k < c->np; k++)
            fprintf(o, "<td>%.2f</td>", c->corr ? c->corr[j * c->np + k] : NAN);
        fputs("</tr>\n", o);
    }
    fputs("</table>\n", o);
}

static sr_status ratio_table(FILE *o, const sr_cal_problem *c, sr_error *err)
{
    sr_vehicle *cal = NULL;
    sr_status st = sr_cal_vehicle(c, &cal, err);
    if (st != SR_OK)
        return st;
    fputs("<h2>Table 4.3 rms ratios (simulated / field)</h2>\n<table><tr><th>run</th>", o);
    for (size_t i = 0; i < SR_CAL_NRATIO; i++)
        fprintf(o, "<th>%s input</th><th>%s calibrated</th>", SR_CAL_RATIO_CHANNELS[i],
                SR_CAL_RATIO_CHANNELS[i]);
    fputs("</tr>\n", o);
    for (size_t k = 0; k < c->nruns && st == SR_OK; k++) {
        double a[SR_CAL_NRATIO], b[SR_CAL_NRATIO];
        st = sr_cal_ratios(c, k, c->base, a, err);
        if (st == SR_OK)
            st = sr_cal_ratios(c, k, cal, b, err);
        if (st != SR_OK)
            break;
        fprintf(o, "<tr><td>%s</td>", c->runs[k].id);
        for (size_t i = 0; i < SR_CAL_NRATIO; i++)
            fprintf(o, "<td>%.3f</td><td>%.3f</td>", a[i], b[i]);
        fputs("</tr>\n", o);
    }
    fputs("</table>\n<p>Window: each run's calibration window, aligned by time "
          "(the calibration's drive).</p>\n", o);
    sr_vehicle_free(cal);
    return st;
}

static void residual_table(FILE *o, const sr_cal_problem *c)
{
    fputs("<h2>Residuals (weighted, rms per group)</h2>\n<table><tr><th>run</th>", o);
    for (int g = 0; g < SR_CAL_G_COUNT; g++)
        fprintf(o, "<th>%s before</th><th>%s after</th>", sr_cal_group_name((sr_cal_group)g),
                sr_cal_group_name((sr_cal_group)g));
    fputs("</tr>\n", o);
    for (size_t k = 0; k < c->nruns; k++) {
        fprintf(o, "<tr><td>%s</td>", c->runs[k].id);
        for (int g = 0; g < SR_CAL_G_COUNT; g++) {
            double a = 0, b = 0;
            size_t n = 0;
            for (size_t i = c->runs[k].r0; i < c->runs[k].r0 + c->runs[k].nr; i++)
                if ((int)c->res[i].group == g) {
                    a += c->r_start[i] * c->r_start[i];
                    b += c->r_end[i] * c->r_end[i];
                    n++;
                }
            if (n)
                fprintf(o, "<td>%.3g</td><td>%.3g</td>", sqrt(a / (double)n), sqrt(b / (double)n));
            else
                fputs("<td>–</td><td>–</td>", o);
        }
        fputs("</tr>\n", o);
    }
    fputs("</table>\n", o);
}

static sr_status history_plot(FILE *o, const sr_cal_problem *c, sr_error *err)
{
    fputs("<h2>Convergence</h2>\n", o);
    sr_plot *p = sr_plot_new("cost per iteration", "iteration", "chi^2", SR_PLOT_LOGY);
    if (!p)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "plot");
    double x[SR_CAL_MAX_ITER_HIST], y[SR_CAL_MAX_ITER_HIST];
    int starts = c->opts.starts > 0 ? c->opts.starts : 1;
    for (int s = 0; s < starts; s++) {
        size_t n = 0;
        for (size_t h = 0; h < c->niter; h++)
            if (c->hist[h].start == s) {
                x[n] = c->hist[h].iter;
                y[n++] = c->hist[h].chi2;
            }
        char label[32];
        snprintf(label, sizeof label, "start %d", s + 1);
        if (n)
            sr_plot_line(p, x, y, n, label, SR_PLOT_SOLID);
    }
    char *svg = NULL;
    size_t len = 0;
    sr_status st = sr_plot_svg_string(p, &svg, &len, err);
    sr_plot_free(p);
    if (st != SR_OK)
        return st;
    fwrite(svg, 1, len, o);
    free(svg);
    fprintf(o, "<p>Stopped: %s; best start %d; %llu simulations (%llu failed).</p>\n",
            c->stop_reason, c->start_best + 1, (unsigned long long)c->nsims,
            (unsigned long long)c->nsim_failed);
    return SR_OK;
}

sr_status sr_cal_write_report(sr_cal_problem *c, const char *path, bool force, sr_error *err)
{
    sr_afile *f = NULL;
    sr_status st = sr_afile_open(path, force, &f, err);
    if (st != SR_OK)
        return st;
    FILE *o = sr_afile_stream(f);
    fputs("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>calibration</title>\n"
          "<style>body{font-family:sans-serif;max-width:1200px;margin:auto}"
          "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px;"
          "text-align:right}</style></head><body>\n", o);
    fputs("<h1>Calibration of day '", o);
    esc(o, c->day_name);
    fprintf(o, "'</h1>\n<p>%zu runs, %zu residuals, %zu parameters; chi<sup>2</sup> %.5g → "
               "%.5g. Vehicle: ", c->nruns, c->nres, c->np, c->chi2_start, c->chi2_end);
    esc(o, c->vehicle_file[0] ? c->vehicle_file : sr_vehicle_file(c->base));
    fputs(". Method: docs/calibrate.md.</p>\n", o);
    params_table(o, c);
    st = ratio_table(o, c, err);
    if (st == SR_OK) {
        residual_table(o, c);
        st = history_plot(o, c, err);
    }
    fputs("</body></html>\n", o);
    if (st != SR_OK) {
        sr_afile_abort(f);
        return st;
    }
    return sr_afile_commit(f, err);
}
