/* vjob.c — snowride-validate's jobs (vjob.h): read the runs, compare,
 * write metrics.json, metrics.csv and index.html into one atomic folder. */
#include "snowride/vjob.h"

#include <libgen.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/cli.h"
#include "snowride/comparable.h"
#include "snowride/detect.h"
#include "snowride/fsutil.h"
#include "snowride/json.h"
#include "snowride/log.h"
#include "snowride/profile.h"
#include "snowride/runstore.h"
#include "snowride/vcsv.h"
#include "snowride/vreport.h"
#include "snowride/vtable.h"

#define MAX_RUNS 256
#define MAX_ITEMS 64

typedef struct item {
    char name[128];
    char path[1024];
    char extra[1024]; /* survey of a profile */
} item;

typedef struct report_in {
    size_t nruns;
    sr_cmp *cmps[MAX_RUNS];
    sr_comparable comp[MAX_RUNS];     /* same stretch, same speed? (comparable.h) */
    size_t nwarn;                     /* comparability warnings over every run */
    sr_cmp_opts opts;
    cJSON *truth;                     /* pipeline.json truth_vehicle (owned), NULL none */
    cJSON *detect;                    /* sr_detect_json of it, NULL none */
    char names[MAX_RUNS][128];
    char segs[MAX_RUNS][64];          /* segment of each run ("" unknown) */
    sr_run *measured[MAX_RUNS];
    size_t nprofiles, npsds;
    item profiles[MAX_ITEMS], psds[MAX_ITEMS];
    size_t nfail;
    char fail[MAX_RUNS][600];
    char title[256];
    char fit[1024];   /* spectral fit JSON of the segments ("" none) */
} report_in;

static void report_free(report_in *r)
{
    for (size_t i = 0; i < r->nruns; i++) {
        sr_cmp_free(r->cmps[i]);
        sr_run_free(r->measured[i]);
    }
    cJSON_Delete(r->truth);
    cJSON_Delete(r->detect);
    free(r);
}

static void add_failure(report_in *r, const char *what, const sr_error *e)
{
    if (r->nfail >= MAX_RUNS)
        return;
    char buf[512];
    snprintf(r->fail[r->nfail++], sizeof r->fail[0], "%s: %s", what,
             sr_error_format(e, buf, sizeof buf));
}

/* A survey file: columns named x and z, else the first two. */
static sr_status read_survey(const char *path, sr_vcsv *t, int *cx, int *cz, sr_error *err)
{
    sr_status st = sr_vcsv_read(path, t, err);
    if (st != SR_OK)
        return st;
    *cx = sr_vcsv_find(t, "x");
    *cz = sr_vcsv_find(t, "z");
    if (*cx < 0)
        *cx = 0;
    if (*cz < 0)
        *cz = t->ncols > 1 ? 1 : 0;
    if (t->ncols < 2) {
        sr_vcsv_free(t);
        return sr_error_set(err, SR_E_FORMAT, path, -1, -1, "survey needs x and z columns");
    }
    return SR_OK;
}

static sr_status profile_section(sr_html *h, report_in *r, sr_error *err)
{
    for (size_t i = 0; i < r->nprofiles; i++) {
        sr_profile p;
        memset(&p, 0, sizeof p);
        sr_error e;
        sr_error_clear(&e);
        if (sr_profile_read(r->profiles[i].path, &p, &e) != SR_OK) {
            add_failure(r, "profile", &e);
            continue;
        }
        sr_vcsv t;
        memset(&t, 0, sizeof t);
        int cx = 0, cz = 1;
        bool have_survey = r->profiles[i].extra[0] &&
                           read_survey(r->profiles[i].extra, &t, &cx, &cz, &e) == SR_OK;
        if (r->profiles[i].extra[0] && !have_survey)
            add_failure(r, "survey", &e);
        sr_status st = sr_vreport_profile(h, r->profiles[i].name, &p,
                                          have_survey ? t.col[cx] : NULL,
                                          have_survey ? t.col[cz] : NULL,
                                          have_survey ? t.nrows : 0, err);
        sr_vcsv_free(&t);
        sr_profile_free(&p);
        if (st != SR_OK)
            return st;
    }
    return SR_OK;
}

/* 95 % intervals of a fit's c0, s1, s2 (snowride-spectral fit's "ci95"). */
typedef struct fit_ci {
    double lo[3], hi[3];
    char method[32];
} fit_ci;

static void read_ci(const cJSON *c, fit_ci *ci)
{
    static const char *const keys[3] = {"c0", "s1", "s2"};
    const cJSON *all = cJSON_GetObjectItemCaseSensitive(c, "ci95");
    for (int k = 0; k < 3; k++) {
        const cJSON *one = cJSON_GetObjectItemCaseSensitive(all, keys[k]);
        ci->lo[k] = one ? sr_json_number_or(one, "lo", NAN) : NAN;
        ci->hi[k] = one ? sr_json_number_or(one, "hi", NAN) : NAN;
    }
    snprintf(ci->method, sizeof ci->method, "%s", sr_json_string_or(c, "method", "?"));
}

/* The fitted law of a spectrum file in the fit JSON (snowride-spectral fit:
 * "curves": [{"source", "c0", "s1", "s2", "omega1", "ci95"}]), matched by
 * file name; its intervals into ci when given. */
static bool find_fit(const report_in *r, const char *psd_path, sr_powerlaw *law, fit_ci *ci)
{
    if (!r->fit[0])
        return false;
    cJSON *root = NULL;
    if (sr_json_read_file(r->fit, &root, NULL) != SR_OK)
        return false;
    const char *base = strrchr(psd_path, '/');
    base = base ? base + 1 : psd_path;
    bool found = false;
    const cJSON *c;
    cJSON_ArrayForEach(c, cJSON_GetObjectItemCaseSensitive(root, "curves"))
    {
        const char *src = sr_json_string_or(c, "source", "");
        const char *sb = strrchr(src, '/');
        sb = sb ? sb + 1 : src;
        if (strcmp(sb, base) != 0)
            continue;
        law->c0 = sr_json_number_or(c, "c0", NAN);
        law->s1 = sr_json_number_or(c, "s1", NAN);
        law->s2 = sr_json_number_or(c, "s2", NAN);
        law->omega1 = sr_json_number_or(c, "omega1", SR_POWERLAW_OMEGA1);
        found = isfinite(law->c0) && isfinite(law->s1) && isfinite(law->s2);
        if (ci)
            read_ci(c, ci);
        break;
    }
    cJSON_Delete(root);
    return found;
}

/* One table row: a segment's eq. 2.1 fit with its 95 % intervals. */
static void fit_row(sr_html *h, const char *name, const sr_powerlaw *law, const fit_ci *ci)
{
    const double v[3] = {law->c0, law->s1, law->s2};
    sr_html_raw(h, "<tr><td>%s</td>", name);
    for (int k = 0; k < 3; k++)
        sr_html_raw(h, "<td>%.4g [%.3g, %.3g]</td>", v[k], ci->lo[k], ci->hi[k]);
    sr_html_raw(h, "<td>%s</td></tr>\n", ci->method);
}

static sr_status roughness_section(sr_html *h, report_in *r, sr_error *err)
{
    bool table_open = false;
    for (size_t i = 0; i < r->npsds; i++) {
        sr_powerlaw law;
        fit_ci ci;
        if (!find_fit(r, r->psds[i].path, &law, &ci))
            continue;
        if (!table_open)
            sr_html_raw(h, "<table><caption>Eq. 2.1 fit per segment with 95 %% confidence "
                           "intervals (snowride-spectral fit; docs/spectral.md)</caption>\n"
                           "<tr><th>segment</th><th>c0 (m&sup2;/(cycle/m))</th><th>s1</th>"
                           "<th>s2</th><th>estimator</th></tr>\n");
        table_open = true;
        fit_row(h, r->psds[i].name, &law, &ci);
    }
    if (table_open)
        sr_html_raw(h, "</table>\n");
    for (size_t i = 0; i < r->npsds; i++) {
        sr_vcsv t;
        sr_error e;
        sr_error_clear(&e);
        if (sr_vcsv_read(r->psds[i].path, &t, &e) != SR_OK) {
            add_failure(r, "roughness", &e);
            continue;
        }
        if (t.ncols < 2) {
            sr_error_set(&e, SR_E_FORMAT, r->psds[i].path, -1, -1,
                         "a spectrum needs a frequency and a PSD column");
            add_failure(r, "roughness", &e);
            sr_vcsv_free(&t);
            continue;
        }
        const double *ys[SR_VCSV_MAX_COLS];
        const char *names[SR_VCSV_MAX_COLS];
        sr_plot_style styles[SR_VCSV_MAX_COLS];
        size_t ns = 0;
        for (size_t c = 1; c < t.ncols; c++) {
            ys[ns] = t.col[c];
            names[ns] = t.names[c][0] ? t.names[c] : "psd";
            /* envelope bounds dashed, fits dotted, the rest solid */
            styles[ns] = strstr(names[ns], "lower") || strstr(names[ns], "upper") ? SR_PLOT_DASHED
                         : strstr(names[ns], "fit")                               ? SR_PLOT_DOTTED
                                                                                  : SR_PLOT_SOLID;
            ns++;
        }
        char title[200];
        snprintf(title, sizeof title, "Roughness %s", r->psds[i].name);
        sr_powerlaw law;
        bool have_fit = find_fit(r, r->psds[i].path, &law, NULL);
        sr_status st = sr_vreport_roughness(h, title, t.col[0], t.nrows, ys, names, styles, ns,
                                            have_fit ? &law : NULL, err);
        sr_vcsv_free(&t);
        if (st != SR_OK)
            return st;
    }
    return SR_OK;
}

/* The main page: summary, ingest QA, profiles, roughness; the runs on
 * pages of their own (runs/<run>.html), so the page a reader opens first
 * stays small and quick (issue 13: <= 2 MB, <= 1.5 s in headless Chromium). */
static sr_status main_page(report_in *r, sr_html *h, sr_error *err)
{
    sr_html_raw(h, "<nav><a href=\"#summary\">Summary</a><a href=\"#qa\">Ingest QA</a>");
    if (r->nprofiles)
        sr_html_raw(h, "<a href=\"#profiles\">Profiles</a>");
    if (r->npsds)
        sr_html_raw(h, "<a href=\"#roughness\">Roughness</a>");
    sr_html_raw(h, "<span class=\"note\">runs:</span> ");
    for (size_t i = 0; i < r->nruns; i++) {
        sr_html_raw(h, "<a href=\"runs/");
        sr_html_text(h, r->names[i]);
        sr_html_raw(h, ".html\">");
        sr_html_text(h, r->names[i]);
        sr_html_raw(h, "</a>");
    }
    sr_html_raw(h, "</nav>\n<h1>");
    sr_html_text(h, r->title);
    sr_html_raw(h, "</h1>\n<p>Simulated against measured responses, the metrics of the seed's "
                   "§4.3.1&ndash;4.3.2 and the ISO/TS 18571 rating (docs/validate.md). Each run's "
                   "figures and tables are on its own page.</p>\n");
    sr_html_raw(h, "<section id=\"summary\"><h2>Summary</h2>\n");
    const char *names[MAX_RUNS], *segs[MAX_RUNS];
    bool have_segs = false;
    for (size_t i = 0; i < r->nruns; i++) {
        names[i] = r->names[i];
        segs[i] = r->segs[i];
        have_segs |= r->segs[i][0] != '\0';
    }
    sr_vreport_summary(h, (const sr_cmp *const *)r->cmps, r->comp, names, have_segs ? segs : NULL,
                       r->nruns, r->opts.band_lo, r->opts.band_hi, "runs/");
    if (r->nfail) {
        sr_html_raw(h, "<p class=\"flag\">Failed units (the rest went on):</p><ul class=\"flag\">");
        for (size_t i = 0; i < r->nfail; i++) {
            sr_html_raw(h, "<li>");
            sr_html_text(h, r->fail[i]);
            sr_html_raw(h, "</li>");
        }
        sr_html_raw(h, "</ul>\n");
    }
    if (r->truth)
        r->detect = sr_detect_json(r->truth, (const sr_cmp *const *)r->cmps, names, r->nruns);
    if (r->detect) {
        sr_html_raw(h, "<h3 id=\"detect\">Known differences of the field vehicle</h3>\n");
        sr_detect_html(h, r->detect);
    }
    sr_html_raw(h, "</section>\n<section id=\"qa\"><h2>Ingest QA</h2>\n");
    sr_vreport_qa(h, (const sr_run *const *)r->measured, r->nruns);
    sr_html_raw(h, "</section>\n");
    sr_status st = SR_OK;
    if (r->nprofiles) {
        sr_html_raw(h, "<section id=\"profiles\"><h2>Trail profiles</h2><div class=\"sr-grid\">\n");
        st = profile_section(h, r, err);
        sr_html_raw(h, "</div></section>\n");
    }
    if (st == SR_OK && r->npsds) {
        sr_html_raw(h, "<section id=\"roughness\"><h2>Trail roughness</h2><div class=\"sr-grid\">\n");
        st = roughness_section(h, r, err);
        sr_html_raw(h, "</div></section>\n");
    }
    return st;
}

/* runs/<run>.html for every run; their figure counts into pages. */
static sr_status run_pages(report_in *r, const char *tmp, cJSON *pages, size_t *figures,
                           sr_error *err)
{
    char path[4096];
    sr_path_join(path, sizeof path, tmp, "runs");
    sr_status st = sr_mkdirs(path, err);
    for (size_t i = 0; i < r->nruns && st == SR_OK; i++) {
        char title[400];
        snprintf(title, sizeof title, "%s: run %s", r->title, r->names[i]);
        sr_html *h = sr_html_new(title);
        if (!h)
            return sr_error_set(err, SR_E_NOMEM, tmp, -1, -1, "report page");
        sr_html_raw(h, "<nav><a href=\"../index.html\">&larr; Summary</a>");
        for (size_t j = 0; j < r->nruns; j++) {
            sr_html_raw(h, "<a href=\"");
            sr_html_text(h, r->names[j]);
            sr_html_raw(h, ".html\"%s>", j == i ? " class=\"ok\"" : "");
            sr_html_text(h, r->names[j]);
            sr_html_raw(h, "</a>");
        }
        sr_html_raw(h, "</nav>\n");
        st = sr_vreport_run(h, r->cmps[i], r->names[i], err);
        char rel[300];
        snprintf(rel, sizeof rel, "runs/%s.html", r->names[i]);
        sr_path_join(path, sizeof path, tmp, rel);
        if (st == SR_OK)
            st = sr_html_write(h, path, true, err);
        if (st == SR_OK) {
            cJSON *e = cJSON_CreateObject();
            cJSON_AddStringToObject(e, "page", rel);
            cJSON_AddNumberToObject(e, "figures", (double)sr_html_figure_count(h));
            cJSON_AddItemToArray(pages, e);
            *figures += sr_html_figure_count(h);
        }
        sr_html_free(h);
    }
    return st;
}

static sr_status write_metrics(report_in *r, const char *path, size_t main_figs, cJSON *pages,
                               sr_error *err)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "tool", "snowride-validate");
    cJSON_AddStringToObject(root, "version", SR_VERSION);
    cJSON_AddNumberToObject(root, "figures", (double)main_figs);
    cJSON_AddItemToObject(root, "pages", pages);
    cJSON *runs = cJSON_AddArrayToObject(root, "runs");
    for (size_t i = 0; i < r->nruns; i++) {
        cJSON *jr = sr_vtable_json(r->cmps[i], r->names[i]);
        cJSON_AddItemToObject(jr, "comparability", sr_comparable_json(&r->comp[i]));
        cJSON_AddItemToArray(runs, jr);
    }
    sr_json_add_number(root, "comparability_warnings", (double)r->nwarn);
    cJSON *band = cJSON_AddArrayToObject(root, "acceptance_band");
    cJSON_AddItemToArray(band, cJSON_CreateNumber(r->opts.band_lo));
    cJSON_AddItemToArray(band, cJSON_CreateNumber(r->opts.band_hi));
    cJSON *fails = cJSON_AddArrayToObject(root, "failures");
    for (size_t i = 0; i < r->nfail; i++)
        cJSON_AddItemToArray(fails, cJSON_CreateString(r->fail[i]));
    if (r->detect)
        cJSON_AddItemToObject(root, "detectability", cJSON_Duplicate(r->detect, true));
    sr_status st = sr_json_write_file(path, root, true, err);
    cJSON_Delete(root);
    return st;
}

static sr_status write_csv(report_in *r, const char *path, sr_error *err)
{
    sr_afile *f = NULL;
    sr_status st = sr_afile_open(path, true, &f, err);
    if (st != SR_OK)
        return st;
    for (size_t i = 0; i < r->nruns; i++)
        sr_vtable_csv(r->cmps[i], r->names[i], sr_afile_stream(f), i == 0);
    if (r->nruns == 0)
        fputs("run,channel,metric,unit,series,value,comparison,note\n", sr_afile_stream(f));
    return sr_afile_commit(f, err);
}

static void print_summary(const report_in *r, FILE *summary)
{
    for (size_t i = 0; i < r->nruns; i++) {
        sr_vtable_print_43(r->cmps[i], r->names[i], summary);
        for (size_t w = 0; w < r->comp[i].nwarn; w++)
            fprintf(summary, "WARNING %s: %s\n", r->names[i], r->comp[i].warn[w]);
        fputc('\n', summary);
    }
    for (size_t i = 0; i < r->nfail; i++)
        fprintf(summary, "FAILED %s\n", r->fail[i]);
}

static sr_status write_outputs(report_in *r, const char *out, bool force, FILE *summary,
                               sr_error *err)
{
    if (r->opts.strict && r->nwarn) {
        for (size_t i = 0; i < r->nruns; i++)
            for (size_t w = 0; w < r->comp[i].nwarn; w++)
                sr_log_error("%s: %s", r->names[i], r->comp[i].warn[w]);
        return sr_error_set(err, SR_E_MISMATCH, out, -1, -1,
                            "%zu comparability warning(s) (--strict): nothing written", r->nwarn);
    }
    sr_adir *dir = NULL;
    sr_status st = sr_adir_begin(out, force, &dir, err);
    if (st != SR_OK)
        return st;
    const char *tmp = sr_adir_path(dir);
    sr_html *h = sr_html_new(r->title);
    if (!h) {
        sr_adir_abort(dir);
        return sr_error_set(err, SR_E_NOMEM, out, -1, -1, "report");
    }
    st = main_page(r, h, err);
    char path[4096];
    if (st == SR_OK) {
        sr_path_join(path, sizeof path, tmp, "index.html");
        st = sr_html_write(h, path, true, err);
    }
    cJSON *pages = cJSON_CreateArray();
    size_t run_figs = 0;
    if (st == SR_OK)
        st = run_pages(r, tmp, pages, &run_figs, err);
    if (st == SR_OK) {
        sr_path_join(path, sizeof path, tmp, "metrics.json");
        st = write_metrics(r, path, sr_html_figure_count(h), pages, err);
    } else {
        cJSON_Delete(pages);
    }
    if (st == SR_OK) {
        sr_path_join(path, sizeof path, tmp, "metrics.csv");
        st = write_csv(r, path, err);
    }
    sr_html_free(h);
    if (st != SR_OK) {
        sr_adir_abort(dir);
        return st;
    }
    st = sr_adir_commit(dir, err);
    if (st == SR_OK && summary)
        print_summary(r, summary);
    return st;
}

/* Read the measured run and its simulations and compare them; on success
 * the measured run is kept in r for the QA section. */
static sr_status compare_one(report_in *r, const char *name, const char *measured,
                             const char *const *sims, const char *const *labels, size_t nsims,
                             const sr_cmp_opts *o, sr_error *err)
{
    if (r->nruns >= MAX_RUNS)
        return sr_error_set(err, SR_E_RANGE, measured, -1, -1, "more than %d runs", MAX_RUNS);
    if (nsims + 1 > SR_CMP_MAX_SERIES)
        return sr_error_set(err, SR_E_INVALID, measured, -1, -1, "%zu simulations (at most %d)",
                            nsims, SR_CMP_MAX_SERIES - 1);
    sr_run *runs[SR_CMP_MAX_SERIES] = {0};
    sr_status st = sr_run_read(measured, true, &runs[0], err);
    for (size_t s = 0; s < nsims && st == SR_OK; s++)
        st = sr_run_read(sims[s], true, &runs[s + 1], err);
    sr_cmp *c = NULL;
    if (st == SR_OK)
        st = sr_cmp_run((const sr_run *const *)runs, labels, nsims + 1, o, measured, &c, err);
    if (st == SR_OK)
        st = sr_comparable_check((const sr_run *const *)runs, nsims + 1, c, o->comparable_tol,
                                 measured, &r->comp[r->nruns], err);
    for (size_t s = 1; s <= nsims; s++)
        sr_run_free(runs[s]);
    if (st != SR_OK) {
        sr_cmp_free(c);
        sr_run_free(runs[0]);
        return st;
    }
    r->nwarn += r->comp[r->nruns].nwarn;
    r->cmps[r->nruns] = c;
    r->measured[r->nruns] = runs[0];
    snprintf(r->names[r->nruns], sizeof r->names[0], "%s", name);
    r->nruns++;
    return SR_OK;
}

sr_status sr_vjob_single(const sr_vjob *job, const char *out, bool force, FILE *summary,
                         sr_error *err)
{
    report_in *r = calloc(1, sizeof *r);
    if (!r)
        return sr_error_set(err, SR_E_NOMEM, out, -1, -1, "report");
    r->opts = job->cmp;
    const char *labels[SR_CMP_MAX_SERIES];
    const char *const *lab = NULL;
    if (job->labels) {
        for (size_t s = 0; s <= job->nsims && s < SR_CMP_MAX_SERIES; s++)
            labels[s] = job->labels[s];
        lab = labels;
    }
    char copy[1024];
    snprintf(copy, sizeof copy, "%s", job->measured);
    size_t l = strlen(copy);
    while (l > 1 && copy[l - 1] == '/')
        copy[--l] = '\0';
    const char *base = basename(copy);
    sr_status st = compare_one(r, base, job->measured, job->sims, lab, job->nsims, &job->cmp, err);
    if (st != SR_OK) {
        report_free(r);
        return st;
    }
    snprintf(r->title, sizeof r->title, "snowride validation: %s", base);
    for (size_t i = 0; i < job->nprofiles && i < MAX_ITEMS; i++) {
        item *it = &r->profiles[r->nprofiles++];
        snprintf(it->path, sizeof it->path, "%s", job->profiles[i]);
        char *comma = strchr(it->path, ',');
        if (comma) {
            *comma = '\0';
            snprintf(it->extra, sizeof it->extra, "%s", comma + 1);
        }
        char c2[1024];
        snprintf(c2, sizeof c2, "%s", it->path);
        snprintf(it->name, sizeof it->name, "%s", basename(c2));
    }
    for (size_t i = 0; i < job->npsds && i < MAX_ITEMS; i++) {
        item *it = &r->psds[r->npsds++];
        snprintf(it->path, sizeof it->path, "%s", job->psds[i]);
        char c2[1024];
        snprintf(c2, sizeof c2, "%s", it->path);
        snprintf(it->name, sizeof it->name, "%s", basename(c2));
    }
    st = write_outputs(r, out, force, summary, err);
    report_free(r);
    return st;
}

/* PIPEOUT-relative or absolute path of a JSON string member. */
static bool member_path(const cJSON *o, const char *key, const char *base, char *buf, size_t n)
{
    const char *v = sr_json_string_or(o, key, NULL);
    if (!v || !*v)
        return false;
    if (v[0] == '/')
        snprintf(buf, n, "%s", v);
    else
        sr_path_join(buf, n, base, v);
    return true;
}

/* The day's profiles, spectra, fit and truth vehicle from pipeline.json. */
static void day_inputs(report_in *r, const cJSON *root, const char *pipeout)
{
    const cJSON *segs = cJSON_GetObjectItemCaseSensitive(root, "segments");
    const cJSON *seg;
    cJSON_ArrayForEach(seg, segs)
    {
        const char *name = sr_json_string_or(seg, "name", "segment");
        if (r->nprofiles < MAX_ITEMS) {
            item *it = &r->profiles[r->nprofiles];
            if (member_path(seg, "profile", pipeout, it->path, sizeof it->path)) {
                snprintf(it->name, sizeof it->name, "%s", name);
                if (!member_path(seg, "survey", pipeout, it->extra, sizeof it->extra))
                    it->extra[0] = '\0';
                r->nprofiles++;
            }
        }
        if (r->npsds < MAX_ITEMS) {
            item *it = &r->psds[r->npsds];
            if (member_path(seg, "psd", pipeout, it->path, sizeof it->path)) {
                snprintf(it->name, sizeof it->name, "%s", name);
                r->npsds++;
            }
        }
    }
    const cJSON *tv = cJSON_GetObjectItemCaseSensitive(root, "truth_vehicle");
    if (tv)
        r->truth = cJSON_Duplicate(tv, true);
    if (!member_path(root, "fit", pipeout, r->fit, sizeof r->fit))
        r->fit[0] = '\0';
    const cJSON *rough = cJSON_GetObjectItemCaseSensitive(root, "roughness");
    const cJSON *rf;
    cJSON_ArrayForEach(rf, rough)
    {
        if (!cJSON_IsString(rf) || r->npsds >= MAX_ITEMS)
            continue;
        item *it = &r->psds[r->npsds++];
        if (rf->valuestring[0] == '/')
            snprintf(it->path, sizeof it->path, "%s", rf->valuestring);
        else
            sr_path_join(it->path, sizeof it->path, pipeout, rf->valuestring);
        char c2[1024];
        snprintf(c2, sizeof c2, "%s", rf->valuestring);
        snprintf(it->name, sizeof it->name, "%s", basename(c2));
    }
}

/* The pipeline's failed units (logs/units.json) as failures of the report. */
static void day_failures(report_in *r, const char *pipeout)
{
    /* the pipeline's failed units (logs/units.json, written before the
     * report starts), with the last line of their logs */
    char upath[4096];
    sr_path_join(upath, sizeof upath, pipeout, "logs/units.json");
    cJSON *units = NULL;
    if (sr_path_exists(upath) && sr_json_read_file(upath, &units, NULL) == SR_OK) {
        const cJSON *u;
        cJSON_ArrayForEach(u, cJSON_GetObjectItemCaseSensitive(units, "units"))
        {
            const char *state = sr_json_string_or(u, "state", "");
            if (strcmp(state, "failed") != 0 && strcmp(state, "not run") != 0)
                continue;
            if (r->nfail < MAX_RUNS)
                snprintf(r->fail[r->nfail++], sizeof r->fail[0], "%s: %s: %s [log %s]",
                         sr_json_string_or(u, "name", "unit"), state,
                         sr_json_string_or(u, "why", "an input unit failed"),
                         sr_json_string_or(u, "log", ""));
        }
        cJSON_Delete(units);
    }
}

sr_status sr_vjob_day(const char *pipeout, const sr_cmp_opts *o, const char *out, bool force,
                      FILE *summary, sr_error *err)
{
    char index[4096];
    sr_path_join(index, sizeof index, pipeout, "pipeline.json");
    cJSON *root = NULL;
    sr_status st = sr_json_read_file(index, &root, err);
    if (st != SR_OK)
        return st;
    report_in *r = calloc(1, sizeof *r);
    if (!r) {
        cJSON_Delete(root);
        return sr_error_set(err, SR_E_NOMEM, out, -1, -1, "report");
    }
    r->opts = *o;
    snprintf(r->title, sizeof r->title, "snowride validation: test day %s",
             sr_json_string_or(root, "day_name", pipeout));
    day_inputs(r, root, pipeout);
    day_failures(r, pipeout);
    const cJSON *runs = cJSON_GetObjectItemCaseSensitive(root, "runs");
    const cJSON *run;
    size_t total = 0;
    cJSON_ArrayForEach(run, runs)
    {
        total++;
        const char *id = sr_json_string_or(run, "id", "run");
        char measured[1024];
        static char simpaths[SR_CMP_MAX_SERIES][1024];
        const char *sims[SR_CMP_MAX_SERIES], *labels[SR_CMP_MAX_SERIES];
        size_t nsims = 0;
        labels[0] = "Field";
        if (!member_path(run, "measured", pipeout, measured, sizeof measured))
            continue;
        const cJSON *sl = cJSON_GetObjectItemCaseSensitive(run, "sims"), *sim;
        cJSON_ArrayForEach(sim, sl)
        {
            if (nsims + 1 >= SR_CMP_MAX_SERIES)
                break;
            if (!member_path(sim, "path", pipeout, simpaths[nsims], sizeof simpaths[0]))
                continue;
            sims[nsims] = simpaths[nsims];
            labels[nsims + 1] = sr_json_string_or(sim, "label", "Sim");
            nsims++;
        }
        sr_error e;
        sr_error_clear(&e);
        if (nsims == 0) {
            sr_error_set(&e, SR_E_NOTFOUND, measured, -1, -1, "no simulation of run %s", id);
            add_failure(r, id, &e);
            continue;
        }
        size_t before = r->nruns;
        if (compare_one(r, id, measured, sims, labels, nsims, o, &e) == SR_OK && r->nruns > before)
            snprintf(r->segs[before], sizeof r->segs[0], "%s", sr_json_string_or(run, "segment", ""));
        else {
            char buf[600];
            sr_log_warn("run %s not compared: %s", id, sr_error_format(&e, buf, sizeof buf));
            add_failure(r, id, &e);
        }
    }
    cJSON_Delete(root);
    if (r->nruns == 0 && total > 0) {
        st = sr_error_set(err, SR_E_NOTFOUND, index, -1, -1,
                          "none of the %zu runs could be compared (first: %s)", total,
                          r->nfail ? r->fail[0] : "no simulation");
        report_free(r);
        return st;
    }
    st = write_outputs(r, out, force, summary, err);
    report_free(r);
    return st;
}
