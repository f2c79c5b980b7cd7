/* cmd_fit_out.c — what `snowride-spectral fit` writes: the summary table
 * (stdout), the fit JSON, the per-curve CSV with the 95 % intervals and the
 * SVG of data, fits and reference terrains (seed Fig. 2.8). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cjson/cJSON.h>
#include "cmd_fit.h"
#include "snowride/fsutil.h"
#include "snowride/json.h"
#include "snowride/plot.h"

const char *fit_method_text(fit_method m)
{
    switch (m) {
    case FIT_WHITTLE: return "whittle";
    case FIT_SAE: return "sae";
    default: return "logls";
    }
}

static const char *base_name(const char *p)
{
    const char *b = strrchr(p, '/');
    return b ? b + 1 : p;
}

void fit_print_table(const fit_options *o, const fit_curve *cv, size_t ncv)
{
    (void)o;
    printf("%-24s %-6s %-8s %11s %23s %8s %17s %8s %17s %4s\n", "source", "column", "method", "c0",
           "c0 95%", "s1", "s1 95%", "s2", "s2 95%", "ISO");
    for (size_t k = 0; k < ncv; k++) {
        const sr_fit_result *r = &cv[k].res;
        char i0[40] = "-", i1[40] = "-", i2[40] = "-";
        if (r->has_ci) {
            snprintf(i0, sizeof i0, "%.4g..%.4g", r->c0_lo, r->c0_hi);
            snprintf(i1, sizeof i1, "%.4f..%.4f", r->s1_lo, r->s1_hi);
            snprintf(i2, sizeof i2, "%.4f..%.4f", r->s2_lo, r->s2_hi);
        }
        printf("%-24.24s %-6s %-8s %11.5g %23s %8.5f %17s %8.5f %17s %4c\n",
               base_name(cv[k].file), cv[k].column,
               fit_method_text(o->joint ? FIT_SAE : o->method), r->law.c0, i0, r->law.s1, i1,
               r->law.s2, i2, cv[k].iso_ok ? cv[k].iso.cls : '-');
    }
    printf("Table 2.5 (seed): lower c0 2.0815e-4, mean 0.0011273, upper 0.0019641; "
           "s1 1.13884, s2 5.3273\n");
}

static void add_interval(cJSON *ci, const char *name, double lo, double hi, double se)
{
    cJSON *a = cJSON_AddObjectToObject(ci, name);
    sr_json_add_number(a, "lo", lo);
    sr_json_add_number(a, "hi", hi);
    sr_json_add_number(a, "se", se);
}

static cJSON *curve_json(const fit_options *o, const fit_curve *c)
{
    const sr_fit_result *r = &c->res;
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "source", c->file);
    cJSON_AddStringToObject(j, "column", c->column);
    cJSON_AddStringToObject(j, "method", fit_method_text(o->joint ? FIT_SAE : o->method));
    sr_json_add_number(j, "c0", r->law.c0);
    sr_json_add_number(j, "s1", r->law.s1);
    sr_json_add_number(j, "s2", r->law.s2);
    sr_json_add_number(j, "omega1", r->law.omega1);
    sr_json_add_number(j, "C1", r->c1);
    if (r->has_ci) {
        cJSON *ci = cJSON_AddObjectToObject(j, "ci95");
        add_interval(ci, "c0", r->c0_lo, r->c0_hi, r->se_ln_c0);
        add_interval(ci, "s1", r->s1_lo, r->s1_hi, r->se_s1);
        add_interval(ci, "s2", r->s2_lo, r->s2_hi, r->se_s2);
        cJSON_AddStringToObject(ci, "note", "c0: exp(ln c0 +- 1.96 se) (se of ln c0); s1, s2: "
                                            "+- 1.96 se; sandwich covariance of the Whittle fit");
        sr_json_add_number(j, "dispersion", r->dispersion);
    } else {
        cJSON_AddNullToObject(j, "ci95");
    }
    sr_json_add_number(j, "weighted_sae", r->wsae);
    sr_json_add_number(j, "rms_log10_error", r->rms_log);
    cJSON_AddNumberToObject(j, "bins_used", (double)r->nused);
    cJSON_AddNumberToObject(j, "iterations", (double)r->iterations);
    cJSON *iso = cJSON_AddObjectToObject(j, "iso8608");
    if (c->iso_ok) {
        sr_json_add_number(iso, "gd_n0_m3", c->iso.gd_n0);
        char cls[2] = {c->iso.cls, 0};
        cJSON_AddStringToObject(iso, "class", cls);
        sr_json_add_number(iso, "class_value_m3", sr_iso8608_class_value(c->iso.cls));
        cJSON_AddNumberToObject(iso, "bins", (double)c->iso.nbins);
        cJSON_AddStringToObject(iso, "convention", SR_ISO8608_CONVENTION);
    } else {
        cJSON_AddNullToObject(iso, "class");
        cJSON_AddStringToObject(iso, "why_none", c->iso_why);
    }
    /* Gd(n0) of the fitted eq. 2.1 (its own slopes), beside the standard's. */
    sr_json_add_number(iso, "eq21_S_at_n0_m3", r->gd_n0);
    return j;
}

sr_status fit_write_json(const fit_options *o, const fit_curve *cv, size_t ncv, sr_error *err)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "program", "snowride-spectral fit " SR_VERSION);
    cJSON_AddStringToObject(root, "model", "eq. 2.1: S = c0*W^-s1 (W < omega1), C1*W^-s2 "
                                           "(W >= omega1), C1 = c0*omega1^(s2-s1)");
    cJSON_AddStringToObject(root, "units", "W in cycle/m, S in m^2/(cycle/m), c0 in "
                                           "m^2/(cycle/m) at 1 cycle/m");
    cJSON_AddStringToObject(root, "method",
                            o->joint || o->method == FIT_SAE
                                ? "weighted SAE, GSL nmsimplex2 from the log-LS start"
                            : o->method == FIT_WHITTLE
                                ? "Whittle likelihood of the PSD bins (Newton), 95 % sandwich intervals"
                                : "log-space least squares (GSL multifit_linear)");
    cJSON_AddBoolToObject(root, "joint", o->joint);
    cJSON *bands = cJSON_AddArrayToObject(root, "bands");
    for (size_t b = 0; b < o->fo.nbands; b++) {
        cJSON *bo = cJSON_CreateObject();
        sr_json_add_number(bo, "lo", o->fo.bands[b].lo);
        sr_json_add_number(bo, "hi", o->fo.bands[b].hi);
        sr_json_add_number(bo, "weight", o->fo.bands[b].weight);
        cJSON_AddItemToArray(bands, bo);
    }
    cJSON *arr = cJSON_AddArrayToObject(root, "curves");
    for (size_t k = 0; k < ncv; k++)
        cJSON_AddItemToArray(arr, curve_json(o, &cv[k]));
    cJSON *ref = cJSON_AddArrayToObject(root, "reference_terrains");
    for (size_t t = 0; t < sr_terrain_count(); t++) {
        const sr_terrain *tr = sr_terrain_at(t);
        cJSON *to = cJSON_CreateObject();
        cJSON_AddStringToObject(to, "name", tr->name);
        cJSON_AddStringToObject(to, "source", tr->what);
        sr_json_add_number(to, "C", tr->c);
        sr_json_add_number(to, "N", tr->n);
        sr_json_add_number(to, "S_at_0.1", sr_terrain_eval(tr, 0.1));
        char cls[2] = {sr_iso8608_class(sr_terrain_eval(tr, 0.1)), 0};
        cJSON_AddStringToObject(to, "iso8608_class", cls);
        cJSON_AddItemToArray(ref, to);
    }
    sr_status st = sr_json_write_file(o->cli.output, root, o->cli.force, err);
    cJSON_Delete(root);
    return st;
}

sr_status fit_write_csv(const fit_options *o, const fit_curve *cv, size_t ncv, sr_error *err)
{
    sr_afile *a;
    sr_status st = sr_afile_open(o->csv, o->cli.force, &a, err);
    if (st != SR_OK)
        return st;
    FILE *f = sr_afile_stream(a);
    fprintf(f, "# snowride-spectral fit %s: eq. 2.1, W cycle/m, S m^2/(cycle/m); intervals 95 %%\n",
            SR_VERSION);
    fprintf(f, "source,column,method,c0,c0_lo,c0_hi,s1,s1_lo,s1_hi,s2,s2_lo,s2_hi,omega1,"
               "bins_used,iso8608_gd_n0_m3,iso8608_class\n");
    for (size_t k = 0; k < ncv; k++) {
        const sr_fit_result *r = &cv[k].res;
        double nan = NAN;
        fprintf(f, "%s,%s,%s,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%zu,%.8g,%c\n",
                cv[k].file, cv[k].column, fit_method_text(o->joint ? FIT_SAE : o->method),
                r->law.c0, r->has_ci ? r->c0_lo : nan, r->has_ci ? r->c0_hi : nan, r->law.s1,
                r->has_ci ? r->s1_lo : nan, r->has_ci ? r->s1_hi : nan, r->law.s2,
                r->has_ci ? r->s2_lo : nan, r->has_ci ? r->s2_hi : nan, r->law.omega1, r->nused,
                cv[k].iso_ok ? cv[k].iso.gd_n0 : nan, cv[k].iso_ok ? cv[k].iso.cls : '-');
    }
    return sr_afile_commit(a, err);
}

static void add_law_line(sr_plot *pl, double lo, double hi, const char *label, sr_plot_style st,
                         double (*fn)(const void *, double), const void *ctx)
{
    enum { NPT = 200 };
    double x[NPT], y[NPT];
    for (int i = 0; i < NPT; i++) {
        x[i] = lo * pow(hi / lo, (double)i / (NPT - 1));
        y[i] = fn(ctx, x[i]);
    }
    sr_plot_line(pl, x, y, NPT, label, st);
}

static double law_fn(const void *c, double w) { return sr_powerlaw_eval(c, w); }
static double terrain_fn(const void *c, double w) { return sr_terrain_eval(c, w); }

sr_status fit_write_svg(const fit_options *o, const fit_curve *cv, size_t ncv, sr_error *err)
{
    sr_plot *pl = sr_plot_new("Roughness PSD and eq. 2.1 fits", "spatial frequency (cycle/m)",
                              "PSD (m^2/(cycle/m))", SR_PLOT_LOGX | SR_PLOT_LOGY);
    double lo = INFINITY, hi = 0.0;
    for (size_t k = 0; k < ncv; k++) {
        size_t s0 = cv[k].freq[0] > 0.0 ? 0 : 1;
        sr_plot_line(pl, cv[k].freq + s0, cv[k].psd + s0, cv[k].n - s0, cv[k].column,
                     SR_PLOT_POINTS);
        lo = fmin(lo, cv[k].freq[s0]);
        hi = fmax(hi, cv[k].freq[cv[k].n - 1]);
    }
    for (size_t k = 0; k < ncv; k++) {
        char label[80];
        snprintf(label, sizeof label, "fit %s", cv[k].column);
        add_law_line(pl, lo, hi, label, SR_PLOT_SOLID, law_fn, &cv[k].res.law);
    }
    const char *refs[2] = {"smooth_road", "pasture"};
    for (int t = 0; t < 2; t++)
        add_law_line(pl, lo, hi, refs[t], SR_PLOT_DOTTED, terrain_fn, sr_terrain_find(refs[t]));
    sr_status st = sr_plot_write_svg(pl, o->svg, o->cli.force, err);
    sr_plot_free(pl);
    return st;
}
