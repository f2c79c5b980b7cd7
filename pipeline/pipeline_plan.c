/* pipeline_plan.c — the units of a test day from its manifest (pipeline.h;
 * manifest fields: docs/formats.md "Manifest"). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/fsutil.h"
#include "snowride/json.h"
#include "snowride/pipeline.h"

void sr_pipeline_free(sr_pipeline *p)
{
    if (!p)
        return;
    for (size_t i = 0; i < p->nunits; i++) {
        for (int a = 0; a < p->units[i].argc; a++)
            free(p->units[i].argv[a]);
        for (int k = 0; k < p->units[i].ninputs; k++)
            free(p->units[i].inputs[k]);
    }
    free(p->units);
    free(p);
}

static sr_unit *new_unit(sr_pipeline *p, const char *stage, const char *name)
{
    if (p->nunits >= SR_PIPE_MAX_UNITS)
        return NULL;
    sr_unit *u = &p->units[p->nunits++];
    memset(u, 0, sizeof *u);
    snprintf(u->stage, sizeof u->stage, "%s", stage);
    snprintf(u->name, sizeof u->name, "%s %s", stage, name);
    char file[300];
    snprintf(file, sizeof file, "logs/%s-%s.log", stage, name);
    sr_path_join(u->log, sizeof u->log, p->out, file);
    return u;
}

static void arg(sr_unit *u, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void arg(sr_unit *u, const char *fmt, ...)
{
    if (u->argc >= SR_PIPE_MAX_ARGS - 1)
        return;
    char buf[SR_PIPE_PATH * 2];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    u->argv[u->argc++] = strdup(buf);
    u->argv[u->argc] = NULL;
}

static void input(sr_unit *u, const char *path)
{
    if (u->ninputs < SR_PIPE_MAX_INPUTS)
        u->inputs[u->ninputs++] = strdup(path);
}

static void dep(sr_unit *u, int d)
{
    if (d >= 0 && u->ndeps < SR_PIPE_MAX_INPUTS)
        u->deps[u->ndeps++] = d;
}

static void program(sr_pipeline *p, sr_unit *u, const char *stage)
{
    char name[64];
    snprintf(name, sizeof name, "snowride-%s", stage);
    char path[SR_PIPE_PATH];
    sr_path_join(path, sizeof path, p->bindir, name);
    arg(u, "%s", path);
}

/* Write part of the manifest as its own JSON file (the --geometry files). */
static sr_status write_part(const cJSON *part, const char *path, sr_error *err)
{
    char *text = cJSON_Print(part);
    if (!text)
        return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "geometry");
    /* rewrite only when it changed, so an unchanged day stays up to date */
    char *old = NULL;
    size_t oldn = 0;
    sr_status st = SR_OK;
    bool same = sr_read_file(path, &old, &oldn, NULL) == SR_OK && oldn == strlen(text) + 1 &&
                memcmp(old, text, oldn - 1) == 0;
    if (!same) {
        size_t n = strlen(text);
        text[n] = '\n';
        st = sr_write_file_atomic(path, text, n + 1, true, err);
        text[n] = '\0';
    }
    free(old);
    free(text);
    return st;
}

typedef struct seg_info {
    const char *id;
    char survey[SR_PIPE_PATH];
    int profile_unit, psd_unit;
    char profile[SR_PIPE_PATH], psd[SR_PIPE_PATH];
} seg_info;

#define MAX_SEGS 64

static seg_info *find_seg(seg_info *s, size_t n, const char *id)
{
    for (size_t i = 0; i < n; i++)
        if (id && strcmp(s[i].id, id) == 0)
            return &s[i];
    return NULL;
}

/* One day-level spectral unit over every segment's PSD (envelope, fit):
 * `snowride-spectral <command> PSD... -o output --force`. Returns its index,
 * or -1 when it could not be added. */
static int add_psd_unit(sr_pipeline *p, const char *command, const seg_info *seg, size_t nseg,
                        const char *output)
{
    sr_unit *u = new_unit(p, command, "day");
    if (!u)
        return -1;
    program(p, u, "spectral");
    arg(u, "%s", command);
    for (size_t i = 0; i < nseg; i++)
        if (seg[i].psd_unit >= 0) {
            arg(u, "%s", seg[i].psd);
            input(u, seg[i].psd);
            dep(u, seg[i].psd_unit);
        }
    arg(u, "-o");
    arg(u, "%s", output);
    arg(u, "--force");
    snprintf(u->output, sizeof u->output, "%s", output);
    return (int)(u - p->units);
}

sr_status sr_pipeline_plan(const char *day, const char *out, const char *bindir,
                           sr_pipeline **pp, sr_error *err)
{
    *pp = NULL;
    char mpath[SR_PIPE_PATH];
    sr_path_join(mpath, sizeof mpath, day, "manifest.json");
    cJSON *m = NULL;
    sr_status st = sr_json_read_file(mpath, &m, err);
    if (st != SR_OK)
        return st;
    sr_pipeline *p = calloc(1, sizeof *p);
    if (p)
        p->units = calloc(SR_PIPE_MAX_UNITS, sizeof *p->units);
    if (!p || !p->units) {
        free(p);
        cJSON_Delete(m);
        return sr_error_set(err, SR_E_NOMEM, mpath, -1, -1, "pipeline");
    }
    snprintf(p->day, sizeof p->day, "%s", day);
    snprintf(p->out, sizeof p->out, "%s", out);
    snprintf(p->bindir, sizeof p->bindir, "%s", bindir);
    char path[SR_PIPE_PATH], path2[SR_PIPE_PATH - 16];
    const char *sub[] = {"logs", "runs", "profiles", "roughness", "sim", "sim_lp", "geometry",
                         "stamps"};
    for (size_t i = 0; i < sizeof sub / sizeof *sub && st == SR_OK; i++) {
        sr_path_join(path, sizeof path, out, sub[i]);
        st = sr_mkdirs(path, err);
    }
    const cJSON *runs = cJSON_GetObjectItemCaseSensitive(m, "runs");
    const cJSON *segs = cJSON_GetObjectItemCaseSensitive(m, "segments");
    const cJSON *geom = cJSON_GetObjectItemCaseSensitive(m, "geometry");
    if (st == SR_OK && (!cJSON_IsArray(runs) || cJSON_GetArraySize(runs) == 0))
        st = sr_error_set(err, SR_E_FORMAT, mpath, -1, -1, "no \"runs\" array");
    char ski_geom[SR_PIPE_PATH] = "", frame_geom[SR_PIPE_PATH] = "";
    const cJSON *g;
    if (st == SR_OK && (g = cJSON_GetObjectItemCaseSensitive(geom, "ski"))) {
        sr_path_join(ski_geom, sizeof ski_geom, out, "geometry/ski.json");
        st = write_part(g, ski_geom, err);
    }
    if (st == SR_OK && (g = cJSON_GetObjectItemCaseSensitive(geom, "frame"))) {
        sr_path_join(frame_geom, sizeof frame_geom, out, "geometry/frame.json");
        st = write_part(g, frame_geom, err);
    }
    seg_info seg[MAX_SEGS];
    size_t nseg = 0;
    const cJSON *s;
    cJSON_ArrayForEach(s, segs)
    {
        const char *id = sr_json_string_or(s, "id", NULL);
        if (!id || nseg >= MAX_SEGS)
            continue;
        seg_info *si = &seg[nseg++];
        memset(si, 0, sizeof *si);
        si->id = id;
        si->profile_unit = si->psd_unit = -1;
        const char *sv = sr_json_string_or(s, "survey", NULL);
        if (sv)
            sr_path_join(si->survey, sizeof si->survey, day, sv);
    }

    /* ingest: one unit per recording */
    int ingest_unit[SR_PIPE_MAX_UNITS];
    int nrun = 0;
    const cJSON *r;
    cJSON_ArrayForEach(r, runs)
    {
        if (st != SR_OK)
            break;
        const char *id = sr_json_string_or(r, "id", NULL), *file = sr_json_string_or(r, "file", NULL);
        if (!id || !file) {
            st = sr_error_set(err, SR_E_FORMAT, mpath, -1, -1, "runs[%d] needs \"id\" and \"file\"",
                              nrun);
            break;
        }
        sr_unit *u = new_unit(p, "ingest", id);
        if (!u) {
            st = sr_error_set(err, SR_E_RANGE, mpath, -1, -1, "more than %d units",
                              SR_PIPE_MAX_UNITS);
            break;
        }
        ingest_unit[nrun++] = (int)(u - p->units);
        sr_path_join(path, sizeof path, day, file);
        snprintf(path2, sizeof path2, "%s/runs/%s", out, id);
        program(p, u, "ingest");
        arg(u, "convert");
        arg(u, "%s", path);
        arg(u, "--manifest");
        arg(u, "%s", mpath);
        arg(u, "-o");
        arg(u, "%s", path2);
        arg(u, "--force");
        input(u, path);
        input(u, mpath);
        snprintf(u->output, sizeof u->output, "%s/run.json", path2);
    }

    /* profiles and their PSDs: the first profiling run of each segment */
    int k = 0;
    cJSON_ArrayForEach(r, runs)
    {
        if (st != SR_OK)
            break;
        int iu = ingest_unit[k++];
        const char *kind = sr_json_string_or(r, "kind", "");
        seg_info *si = find_seg(seg, nseg, sr_json_string_or(r, "segment", NULL));
        if (strcmp(kind, "profiling") != 0 || !si || si->profile_unit >= 0)
            continue;
        const char *id = sr_json_string_or(r, "id", "");
        sr_unit *u = new_unit(p, "profile", si->id);
        if (!u)
            break;
        si->profile_unit = (int)(u - p->units);
        snprintf(si->profile, sizeof si->profile, "%s/profiles/%s.csv", out, si->id);
        program(p, u, "reconstruct");
        arg(u, "profile");
        arg(u, "%s/runs/%s", out, id);
        if (ski_geom[0]) {
            arg(u, "--geometry");
            arg(u, "%s", ski_geom);
            input(u, ski_geom);
        }
        if (si->survey[0]) {
            arg(u, "--survey");
            arg(u, "%s", si->survey);
            arg(u, "--drift");
            arg(u, "survey");
            input(u, si->survey);
        }
        arg(u, "--events");
        arg(u, "-o");
        arg(u, "%s", si->profile);
        arg(u, "--force");
        input(u, p->units[iu].output);
        dep(u, iu);
        snprintf(u->output, sizeof u->output, "%s", si->profile);

        sr_unit *v = new_unit(p, "psd", si->id);
        if (!v)
            break;
        si->psd_unit = (int)(v - p->units);
        snprintf(si->psd, sizeof si->psd, "%s/roughness/%s.csv", out, si->id);
        program(p, v, "spectral");
        arg(v, "psd");
        arg(v, "--profile");
        arg(v, "%s", si->profile);
        arg(v, "-o");
        arg(v, "%s", si->psd);
        arg(v, "--force");
        input(v, si->profile);
        dep(v, si->profile_unit);
        snprintf(v->output, sizeof v->output, "%s", si->psd);
    }
    /* the roughness envelope over the segments (seed Fig. 2.8) */
    int env_unit = -1;
    char envelope[SR_PIPE_PATH];
    snprintf(envelope, sizeof envelope, "%s/roughness/envelope.csv", out);
    size_t npsd = 0;
    for (size_t i = 0; i < nseg; i++)
        npsd += seg[i].psd_unit >= 0;
    if (st == SR_OK && npsd >= 2)
        env_unit = add_psd_unit(p, "envelope", seg, nseg, envelope);

    /* the power law of eq. 2.1 fitted to every segment (Table 2.5's method) */
    int fit_unit = -1;
    char fitpath[SR_PIPE_PATH];
    snprintf(fitpath, sizeof fitpath, "%s/roughness/fit.json", out);
    if (st == SR_OK && npsd >= 1)
        fit_unit = add_psd_unit(p, "fit", seg, nseg, fitpath);

    /* vehicle runs: motion rebuild, then the simulation on the segment */
    cJSON *index = cJSON_CreateObject();
    cJSON_AddStringToObject(index, "day_name", sr_json_string_or(m, "day", day));
    cJSON *jsegs = cJSON_AddArrayToObject(index, "segments");
    for (size_t i = 0; i < nseg; i++) {
        cJSON *e = cJSON_CreateObject();
        cJSON_AddStringToObject(e, "name", seg[i].id);
        if (seg[i].profile_unit >= 0) {
            snprintf(path, sizeof path, "profiles/%s.csv", seg[i].id);
            cJSON_AddStringToObject(e, "profile", path);
            snprintf(path, sizeof path, "roughness/%s.csv", seg[i].id);
            cJSON_AddStringToObject(e, "psd", path);
        }
        if (seg[i].survey[0])
            cJSON_AddStringToObject(e, "survey", seg[i].survey);
        cJSON_AddItemToArray(jsegs, e);
    }
    cJSON *jruns = cJSON_AddArrayToObject(index, "runs");
    cJSON *jrough = cJSON_AddArrayToObject(index, "roughness");
    if (env_unit >= 0)
        cJSON_AddItemToArray(jrough, cJSON_CreateString("roughness/envelope.csv"));
    if (fit_unit >= 0)
        cJSON_AddStringToObject(index, "fit", "roughness/fit.json");
    int sim_units[SR_PIPE_MAX_UNITS], nsim = 0, motion_units[SR_PIPE_MAX_UNITS], nmot = 0;
    k = 0;
    cJSON_ArrayForEach(r, runs)
    {
        if (st != SR_OK)
            break;
        int iu = ingest_unit[k++];
        if (strcmp(sr_json_string_or(r, "kind", ""), "vehicle") != 0)
            continue;
        const char *id = sr_json_string_or(r, "id", "");
        seg_info *si = find_seg(seg, nseg, sr_json_string_or(r, "segment", NULL));
        sr_unit *u = new_unit(p, "motion", id);
        if (!u)
            break;
        int mu = (int)(u - p->units);
        motion_units[nmot++] = mu;
        program(p, u, "reconstruct");
        arg(u, "motion");
        arg(u, "%s/runs/%s", out, id);
        if (frame_geom[0]) {
            arg(u, "--geometry");
            arg(u, "%s", frame_geom);
            input(u, frame_geom);
        }
        /* the protractor readings of the frame at the rests (§2.4.2) and
         * the surveyed final CM position: the manifest run's "measured"
         * object (docs/formats.md "Manifest"; ingest also copies it into
         * run.json extra.measured, the options make the unit's command
         * self-contained) */
        const cJSON *meas = cJSON_GetObjectItemCaseSensitive(r, "measured");
        double th0 = meas ? sr_json_number_or(meas, "inclination_start_deg", NAN) : NAN;
        double th1 = meas ? sr_json_number_or(meas, "inclination_end_deg", NAN) : NAN;
        const cJSON *fin = meas ? cJSON_GetObjectItemCaseSensitive(meas, "final_position_m") : NULL;
        if (isfinite(th0)) {
            arg(u, "--theta0");
            arg(u, "%.10g", th0);
        }
        if (isfinite(th1)) {
            arg(u, "--theta1");
            arg(u, "%.10g", th1);
        }
        if (cJSON_IsArray(fin) && cJSON_GetArraySize(fin) == 2 &&
            cJSON_IsNumber(cJSON_GetArrayItem(fin, 0)) &&
            cJSON_IsNumber(cJSON_GetArrayItem(fin, 1))) {
            arg(u, "--final");
            arg(u, "%.10g,%.10g", cJSON_GetArrayItem(fin, 0)->valuedouble,
                cJSON_GetArrayItem(fin, 1)->valuedouble);
        }
        arg(u, "--force");
        input(u, p->units[iu].output);
        dep(u, iu);
        /* motion edits the run store in place: a stamp marks it done */
        snprintf(u->output, sizeof u->output, "%s/stamps/motion-%s", out, id);
        snprintf(u->stamp, sizeof u->stamp, "%s", u->output);

        cJSON *jr = cJSON_CreateObject();
        cJSON_AddStringToObject(jr, "id", id);
        cJSON_AddStringToObject(jr, "segment", si ? si->id : "");
        snprintf(path, sizeof path, "runs/%s", id);
        cJSON_AddStringToObject(jr, "measured", path);
        cJSON *jsims = cJSON_AddArrayToObject(jr, "sims");
        cJSON_AddItemToArray(jruns, jr);
        if (!si || si->profile_unit < 0)
            continue; /* no profile: validate lists the run as not simulated */
        sr_unit *v = new_unit(p, "sim", id);
        if (!v)
            break;
        sim_units[nsim++] = (int)(v - p->units);
        snprintf(path2, sizeof path2, "%s/sim/%s", out, id);
        program(p, v, "sim");
        arg(v, "run");
        arg(v, "%s", si->profile);
        /* driven by the measured drive torque from rest, as the field run
         * started (§2.4.2); the speed controller when no torque was logged */
        double speed = sr_json_number_or(r, "speed_mps", 0);
        if (strcmp(sr_json_string_or(r, "drive", "torque"), "speed") == 0 && speed > 0) {
            arg(v, "--speed");
            arg(v, "%g", speed);
        } else {
            arg(v, "--torque-from");
            arg(v, "%s/runs/%s", out, id);
        }
        arg(v, "-o");
        arg(v, "%s", path2);
        arg(v, "--force");
        input(v, si->profile);
        input(v, u->output);
        dep(v, si->profile_unit);
        dep(v, mu);
        snprintf(v->output, sizeof v->output, "%s/run.json", path2);
        cJSON *js = cJSON_CreateObject();
        cJSON_AddStringToObject(js, "label", "Sim_orig");
        snprintf(path, sizeof path, "sim/%s", id);
        cJSON_AddStringToObject(js, "path", path);
        cJSON_AddItemToArray(jsims, js);

        /* the seed's second simulation of Table 4.3: the same run over the
         * profile low-pass filtered at the run's speed (§4.3.1, lowpass.h),
         * for the runs the manifest marks ("sim_lowpass": true) */
        if (!sr_json_bool_or(r, "sim_lowpass", false) || !(speed > 0))
            continue;
        sr_unit *w = new_unit(p, "lowpass", id);
        if (!w)
            break;
        int wu = (int)(w - p->units);
        char lp[SR_PIPE_PATH];
        snprintf(lp, sizeof lp, "%s/profiles/%s-lp.csv", out, id);
        program(p, w, "validate");
        arg(w, "lowpass");
        arg(w, "%s", si->profile);
        arg(w, "--speed");
        arg(w, "%g", speed);
        arg(w, "-o");
        arg(w, "%s", lp);
        arg(w, "--force");
        input(w, si->profile);
        dep(w, si->profile_unit);
        snprintf(w->output, sizeof w->output, "%s", lp);
        char lpid[96];
        snprintf(lpid, sizeof lpid, "%s-lp", id);
        sr_unit *x = new_unit(p, "sim", lpid);
        if (!x)
            break;
        sim_units[nsim++] = (int)(x - p->units);
        snprintf(path2, sizeof path2, "%s/sim_lp/%s", out, id);
        program(p, x, "sim");
        arg(x, "run");
        arg(x, "%s", lp);
        for (int a = 3; a < v->argc && strcmp(v->argv[a], "-o") != 0; a++)
            arg(x, "%s", v->argv[a]); /* the same drive as Sim_orig */
        arg(x, "-o");
        arg(x, "%s", path2);
        arg(x, "--force");
        input(x, lp);
        input(x, u->output);
        dep(x, wu);
        dep(x, mu);
        snprintf(x->output, sizeof x->output, "%s/run.json", path2);
        js = cJSON_CreateObject();
        cJSON_AddStringToObject(js, "label", "Sim_LP");
        snprintf(path, sizeof path, "sim_lp/%s", id);
        cJSON_AddStringToObject(js, "path", path);
        cJSON_AddItemToArray(jsims, js);
    }
    char ipath[SR_PIPE_PATH];
    sr_path_join(ipath, sizeof ipath, out, "pipeline.json");
    if (st == SR_OK)
        st = write_part(index, ipath, err);
    cJSON_Delete(index);

    /* the report over everything */
    if (st == SR_OK) {
        sr_unit *u = new_unit(p, "validate", "day");
        if (u) {
            u->soft = true;
            program(p, u, "validate");
            arg(u, "--day");
            arg(u, "%s", out);
            arg(u, "-o");
            arg(u, "%s/report", out);
            arg(u, "--force");
            input(u, ipath);
            for (int i = 0; i < nsim; i++) {
                input(u, p->units[sim_units[i]].output);
                dep(u, sim_units[i]);
            }
            for (int i = 0; i < nmot; i++) {
                input(u, p->units[motion_units[i]].output);
                dep(u, motion_units[i]);
            }
            for (size_t i = 0; i < nseg; i++)
                if (seg[i].psd_unit >= 0) {
                    input(u, seg[i].psd);
                    dep(u, seg[i].psd_unit);
                }
            if (env_unit >= 0) {
                input(u, envelope);
                dep(u, env_unit);
            }
            if (fit_unit >= 0) {
                input(u, fitpath);
                dep(u, fit_unit);
            }
            snprintf(u->output, sizeof u->output, "%s/report/index.html", out);
            snprintf(u->out, sizeof u->out, "%s/logs/validate-summary.txt", out);
            snprintf(p->report, sizeof p->report, "%s", u->output);
            snprintf(p->summary, sizeof p->summary, "%s", u->out);
        }
    }
    cJSON_Delete(m);
    if (st != SR_OK) {
        sr_pipeline_free(p);
        return st;
    }
    *pp = p;
    return SR_OK;
}
