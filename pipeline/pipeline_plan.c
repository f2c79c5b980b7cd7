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

/* u reads unit d's output and runs after it. */
static void needs(const sr_pipeline *p, sr_unit *u, int d)
{
    if (d < 0)
        return;
    input(u, p->units[d].output);
    dep(u, d);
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

/* ---- the plan, step by step (each step one kind of unit) ---- */

#define MAX_RUNS SR_PIPE_MAX_UNITS

typedef struct plan {
    sr_pipeline *p;
    const sr_pipeline_opts *o;
    const char *out;                    /* OUT: every unit's paths */
    cJSON *m;                           /* the manifest */
    char mpath[SR_PIPE_PATH];
    const cJSON *runs, *segs;
    char ski_geom[SR_PIPE_PATH], frame_geom[SR_PIPE_PATH];
    seg_info seg[MAX_SEGS];
    size_t nseg;
    int ingest_unit[MAX_RUNS];
    int env_unit, fit_unit;
    char envelope[SR_PIPE_PATH], fitpath[SR_PIPE_PATH];
    int sim_units[SR_PIPE_MAX_UNITS], nsim;
    int motion_units[SR_PIPE_MAX_UNITS], nmot;
    cJSON *index;                       /* pipeline.json */
    cJSON *jruns;
} plan;

/* Where a file of the plan itself goes (pipeline.json, geometry): the
 * aux folder (--emit-jobs DIR) or OUT. */
static void aux_path(const plan *pl, char *buf, size_t size, const char *rel)
{
    sr_path_join(buf, size, pl->o->aux ? pl->o->aux : pl->out, rel);
}

static const char *const OUT_SUBDIRS[] = {"logs", "runs", "profiles", "roughness", "sim",
                                          "sim_torque", "sim_lp", "geometry", "stamps",
                                          "sim_cal"};

static sr_status plan_dirs(plan *pl, sr_error *err)
{
    char path[SR_PIPE_PATH];
    sr_status st = SR_OK;
    if (pl->o->aux) {
        sr_path_join(path, sizeof path, pl->o->aux, "geometry");
        return sr_mkdirs(path, err);
    }
    size_t nsub = sizeof OUT_SUBDIRS / sizeof *OUT_SUBDIRS - (pl->o->calibrate ? 0 : 1);
    for (size_t i = 0; i < nsub && st == SR_OK; i++) {
        sr_path_join(path, sizeof path, pl->out, OUT_SUBDIRS[i]);
        st = sr_mkdirs(path, err);
    }
    return st;
}

/* The manifest's geometry objects as files the reconstruct units take. */
static sr_status plan_geometry(plan *pl, sr_error *err)
{
    const cJSON *geom = cJSON_GetObjectItemCaseSensitive(pl->m, "geometry"), *g;
    const char *part[2] = {"ski", "frame"};
    char *dst[2] = {pl->ski_geom, pl->frame_geom};
    sr_status st = SR_OK;
    for (int i = 0; i < 2 && st == SR_OK; i++) {
        if (!(g = cJSON_GetObjectItemCaseSensitive(geom, part[i])))
            continue;
        char rel[64], where[SR_PIPE_PATH];
        snprintf(rel, sizeof rel, "geometry/%s.json", part[i]);
        sr_path_join(dst[i], SR_PIPE_PATH, pl->out, rel);
        aux_path(pl, where, sizeof where, rel);
        st = write_part(g, where, err);
    }
    return st;
}

static void plan_segments(plan *pl)
{
    const cJSON *s;
    cJSON_ArrayForEach(s, pl->segs)
    {
        const char *id = sr_json_string_or(s, "id", NULL);
        if (!id || pl->nseg >= MAX_SEGS)
            continue;
        seg_info *si = &pl->seg[pl->nseg++];
        memset(si, 0, sizeof *si);
        si->id = id;
        si->profile_unit = si->psd_unit = -1;
        const char *sv = sr_json_string_or(s, "survey", NULL);
        if (sv)
            sr_path_join(si->survey, sizeof si->survey, pl->o->day, sv);
    }
}

/* ingest: one unit per recording */
static sr_status plan_ingest(plan *pl, sr_error *err)
{
    sr_pipeline *p = pl->p;
    char path[SR_PIPE_PATH], path2[SR_PIPE_PATH - 16];
    int nrun = 0;
    const cJSON *r;
    cJSON_ArrayForEach(r, pl->runs)
    {
        const char *id = sr_json_string_or(r, "id", NULL), *file = sr_json_string_or(r, "file", NULL);
        if (!id || !file)
            return sr_error_set(err, SR_E_FORMAT, pl->mpath, -1, -1,
                                "runs[%d] needs \"id\" and \"file\"", nrun);
        sr_unit *u = nrun < MAX_RUNS ? new_unit(p, "ingest", id) : NULL;
        if (!u)
            return sr_error_set(err, SR_E_RANGE, pl->mpath, -1, -1, "more than %d units",
                                SR_PIPE_MAX_UNITS);
        pl->ingest_unit[nrun++] = (int)(u - p->units);
        sr_path_join(path, sizeof path, pl->o->day, file);
        snprintf(path2, sizeof path2, "%s/runs/%s", pl->out, id);
        program(p, u, "ingest");
        arg(u, "convert");
        arg(u, "%s", path);
        arg(u, "--manifest");
        arg(u, "%s", pl->mpath);
        arg(u, "-o");
        arg(u, "%s", path2);
        arg(u, "--force");
        input(u, path);
        input(u, pl->mpath);
        snprintf(u->output, sizeof u->output, "%s/run.json", path2);
    }
    return SR_OK;
}

/* The profile of one segment from a profiling run, and its PSD. */
static sr_status plan_profile(plan *pl, seg_info *si, const char *run_id, int iu, sr_error *err)
{
    sr_pipeline *p = pl->p;
    sr_unit *u = new_unit(p, "profile", si->id);
    if (!u)
        return sr_error_set(err, SR_E_RANGE, pl->mpath, -1, -1, "too many units");
    si->profile_unit = (int)(u - p->units);
    snprintf(si->profile, sizeof si->profile, "%s/profiles/%s.csv", pl->out, si->id);
    program(p, u, "reconstruct");
    arg(u, "profile");
    arg(u, "%s/runs/%s", pl->out, run_id);
    if (pl->ski_geom[0]) {
        arg(u, "--geometry");
        arg(u, "%s", pl->ski_geom);
        input(u, pl->ski_geom);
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
        return sr_error_set(err, SR_E_RANGE, pl->mpath, -1, -1, "too many units");
    si->psd_unit = (int)(v - p->units);
    snprintf(si->psd, sizeof si->psd, "%s/roughness/%s.csv", pl->out, si->id);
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
    return SR_OK;
}

/* profiles and their PSDs: the first profiling run of each segment; then
 * the day's roughness envelope (Fig. 2.8) and power-law fit (Table 2.5) */
static sr_status plan_roughness(plan *pl, sr_error *err)
{
    int k = 0;
    const cJSON *r;
    sr_status st = SR_OK;
    cJSON_ArrayForEach(r, pl->runs)
    {
        int iu = pl->ingest_unit[k++];
        const char *kind = sr_json_string_or(r, "kind", "");
        seg_info *si = find_seg(pl->seg, pl->nseg, sr_json_string_or(r, "segment", NULL));
        if (strcmp(kind, "profiling") != 0 || !si || si->profile_unit >= 0)
            continue;
        if ((st = plan_profile(pl, si, sr_json_string_or(r, "id", ""), iu, err)) != SR_OK)
            return st;
    }
    pl->env_unit = pl->fit_unit = -1;
    snprintf(pl->envelope, sizeof pl->envelope, "%s/roughness/envelope.csv", pl->out);
    snprintf(pl->fitpath, sizeof pl->fitpath, "%s/roughness/fit.json", pl->out);
    size_t npsd = 0;
    for (size_t i = 0; i < pl->nseg; i++)
        npsd += pl->seg[i].psd_unit >= 0;
    if (npsd >= 2)
        pl->env_unit = add_psd_unit(pl->p, "envelope", pl->seg, pl->nseg, pl->envelope);
    if (npsd >= 1)
        pl->fit_unit = add_psd_unit(pl->p, "fit", pl->seg, pl->nseg, pl->fitpath);
    return SR_OK;
}

/* pipeline.json: the day, its segments and roughness files (runs follow) */
static void plan_index(plan *pl, const char *day_name)
{
    char path[SR_PIPE_PATH];
    cJSON *index = pl->index = cJSON_CreateObject();
    cJSON_AddStringToObject(index, "day_name", sr_json_string_or(pl->m, "day", day_name));
    cJSON_AddStringToObject(index, "drive", sr_pipeline_drive_name(pl->o->drive));
    /* a field vehicle known to differ from the default (the embedded day's
     * truth): validate shows where each difference is detected */
    const cJSON *tv = cJSON_GetObjectItemCaseSensitive(pl->m, "truth_vehicle");
    if (tv)
        cJSON_AddItemToObject(index, "truth_vehicle", cJSON_Duplicate(tv, true));
    cJSON *jsegs = cJSON_AddArrayToObject(index, "segments");
    for (size_t i = 0; i < pl->nseg; i++) {
        cJSON *e = cJSON_CreateObject();
        cJSON_AddStringToObject(e, "name", pl->seg[i].id);
        if (pl->seg[i].profile_unit >= 0) {
            snprintf(path, sizeof path, "profiles/%s.csv", pl->seg[i].id);
            cJSON_AddStringToObject(e, "profile", path);
            snprintf(path, sizeof path, "roughness/%s.csv", pl->seg[i].id);
            cJSON_AddStringToObject(e, "psd", path);
        }
        if (pl->seg[i].survey[0])
            cJSON_AddStringToObject(e, "survey", pl->seg[i].survey);
        cJSON_AddItemToArray(jsegs, e);
    }
    pl->jruns = cJSON_AddArrayToObject(index, "runs");
    cJSON *jrough = cJSON_AddArrayToObject(index, "roughness");
    if (pl->env_unit >= 0)
        cJSON_AddItemToArray(jrough, cJSON_CreateString("roughness/envelope.csv"));
    if (pl->fit_unit >= 0)
        cJSON_AddStringToObject(index, "fit", "roughness/fit.json");
}

/* motion: the frame sensors -> Vxl Vzl Xg Zg phi_c of a vehicle run */
static int plan_motion(plan *pl, const cJSON *r, const char *id, int iu)
{
    sr_pipeline *p = pl->p;
    sr_unit *u = new_unit(p, "motion", id);
    if (!u)
        return -1;
    int mu = (int)(u - p->units);
    pl->motion_units[pl->nmot++] = mu;
    program(p, u, "reconstruct");
    arg(u, "motion");
    arg(u, "%s/runs/%s", pl->out, id);
    if (pl->frame_geom[0]) {
        arg(u, "--geometry");
        arg(u, "%s", pl->frame_geom);
        input(u, pl->frame_geom);
    }
    /* the protractor readings of the frame at the rests (§2.4.2) and the
     * surveyed final CM position: the manifest run's "measured" object
     * (docs/formats.md "Manifest"; ingest also copies it into run.json
     * extra.measured, the options make the unit's command self-contained) */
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
        cJSON_IsNumber(cJSON_GetArrayItem(fin, 0)) && cJSON_IsNumber(cJSON_GetArrayItem(fin, 1))) {
        arg(u, "--final");
        arg(u, "%.10g,%.10g", cJSON_GetArrayItem(fin, 0)->valuedouble,
            cJSON_GetArrayItem(fin, 1)->valuedouble);
    }
    arg(u, "--force");
    input(u, p->units[iu].output);
    dep(u, iu);
    /* motion edits the run store in place: a stamp marks it done */
    snprintf(u->output, sizeof u->output, "%s/stamps/motion-%s", pl->out, id);
    snprintf(u->stamp, sizeof u->stamp, "%s", u->output);
    return mu;
}

/* One simulation unit: `snowride-sim run PROFILE <drive> -o OUT/<dir>/<id>`,
 * listed in the run's "sims" with its label and drive. */
static sr_unit *plan_sim(plan *pl, cJSON *jsims, const char *unit_name, const char *profile,
                         const char *dir, const char *id, const char *label, const char *drive,
                         const char *from, double speed, const char *vehicle)
{
    sr_pipeline *p = pl->p;
    sr_unit *v = new_unit(p, "sim", unit_name);
    if (!v)
        return NULL;
    pl->sim_units[pl->nsim++] = (int)(v - p->units);
    char rel[SR_PIPE_PATH - 64], path[SR_PIPE_PATH - 16];
    snprintf(rel, sizeof rel, "%s/%s", dir, id);
    sr_path_join(path, sizeof path, pl->out, rel);
    program(p, v, "sim");
    arg(v, "run");
    arg(v, "%s", profile);
    if (strcmp(drive, "speed") == 0) {
        arg(v, "--speed");
        arg(v, "%g", speed);
    } else {
        /* the field run's own drive (torque replay, §4.3) or its distance-
         * time history (track, §4.3.4's controller), over the part of the
         * field run that lies on the segment's profile (the cut is recorded
         * and validate compares the distance ranges) */
        arg(v, "--drive");
        arg(v, "%s", drive);
        arg(v, "--from");
        arg(v, "%s", from);
        arg(v, "--on-profile");
    }
    if (vehicle) { /* --vehicle FILE: validate any vehicle file (a calibrated one) */
        arg(v, "--vehicle");
        arg(v, "%s", vehicle);
        input(v, vehicle);
    }
    arg(v, "-o");
    arg(v, "%s", path);
    arg(v, "--force");
    input(v, profile);
    snprintf(v->output, sizeof v->output, "%s/run.json", path);
    cJSON *js = cJSON_CreateObject();
    cJSON_AddStringToObject(js, "label", label);
    cJSON_AddStringToObject(js, "path", rel);
    cJSON_AddStringToObject(js, "drive", drive);
    cJSON_AddItemToArray(jsims, js);
    return v;
}

/* The seed's second simulation of Table 4.3: the same run over the profile
 * low-pass filtered at the run's speed (§4.3.1, lowpass.h), for the runs
 * the manifest marks ("sim_lowpass": true); driven as the first sim. */
static void plan_lowpass(plan *pl, cJSON *jsims, const seg_info *si, const char *id, int mu,
                         const char *drive, const char *from, double speed)
{
    sr_pipeline *p = pl->p;
    sr_unit *w = new_unit(p, "lowpass", id);
    if (!w)
        return;
    int wu = (int)(w - p->units);
    char lp[SR_PIPE_PATH];
    snprintf(lp, sizeof lp, "%s/profiles/%s-lp.csv", pl->out, id);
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
    sr_unit *x = plan_sim(pl, jsims, lpid, lp, "sim_lp", id, "Sim_LP", drive, from, speed,
                          pl->o->vehicle);
    if (!x)
        return;
    input(x, p->units[mu].output);
    dep(x, wu);
    dep(x, mu);
}

/* The simulations of one vehicle run: track (ride ratios, listed first),
 * torque (the seed's replay), and Sim_LP when marked. */
static void plan_run_sims(plan *pl, const cJSON *r, cJSON *jsims, const seg_info *si,
                          const char *id, int mu)
{
    sr_pipeline *p = pl->p;
    char from[SR_PIPE_PATH];
    snprintf(from, sizeof from, "%s/runs/%s", pl->out, id);
    double speed = sr_json_number_or(r, "speed_mps", 0);
    bool by_speed = strcmp(sr_json_string_or(r, "drive", "torque"), "speed") == 0 && speed > 0;
    struct { const char *label, *drive, *dir; bool on; } kinds[] = {
        {"Sim_track", "track", "sim", pl->o->drive != SR_PIPE_DRIVE_TORQUE},
        {"Sim_torque", "torque", "sim_torque", pl->o->drive != SR_PIPE_DRIVE_TRACK},
    };
    const char *first = NULL;
    for (size_t k = 0; k < 2; k++) {
        if (!kinds[k].on)
            continue;
        const char *drive = by_speed ? "speed" : kinds[k].drive;
        if (by_speed && first)
            break; /* no field drive to follow: one speed-controlled run */
        char uname[96];
        snprintf(uname, sizeof uname, "%s%s", id, k ? "-torque" : "");
        sr_unit *v = plan_sim(pl, jsims, uname, si->profile, kinds[k].dir, id,
                              by_speed ? "Sim_speed" : kinds[k].label, drive, from, speed,
                              pl->o->vehicle);
        if (!v)
            return;
        input(v, p->units[mu].output);
        dep(v, si->profile_unit);
        dep(v, mu);
        if (!first)
            first = drive;
    }
    if (first && sr_json_bool_or(r, "sim_lowpass", false) && speed > 0)
        plan_lowpass(pl, jsims, si, id, mu, first, from, speed);
}

/* vehicle runs: motion rebuild, then the simulations on the segment */
static sr_status plan_vehicle_runs(plan *pl, sr_error *err)
{
    int k = 0;
    const cJSON *r;
    cJSON_ArrayForEach(r, pl->runs)
    {
        int iu = pl->ingest_unit[k++];
        if (strcmp(sr_json_string_or(r, "kind", ""), "vehicle") != 0)
            continue;
        const char *id = sr_json_string_or(r, "id", "");
        seg_info *si = find_seg(pl->seg, pl->nseg, sr_json_string_or(r, "segment", NULL));
        int mu = plan_motion(pl, r, id, iu);
        if (mu < 0)
            return sr_error_set(err, SR_E_RANGE, pl->mpath, -1, -1, "too many units");
        cJSON *jr = cJSON_CreateObject();
        char path[SR_PIPE_PATH];
        cJSON_AddStringToObject(jr, "id", id);
        cJSON_AddStringToObject(jr, "segment", si ? si->id : "");
        snprintf(path, sizeof path, "runs/%s", id);
        cJSON_AddStringToObject(jr, "measured", path);
        cJSON *jsims = cJSON_AddArrayToObject(jr, "sims");
        cJSON_AddItemToArray(pl->jruns, jr);
        if (si && si->profile_unit >= 0) /* no profile: validate lists it as not simulated */
            plan_run_sims(pl, r, jsims, si, id, mu);
    }
    return SR_OK;
}

/* --calibrate: one snowride-calibrate unit over every vehicle run once its
 * motion is rebuilt and its segment profiled (docs/calibrate.md), then a
 * Sim_cal simulation of each run, track-driven like Sim_track, with the
 * calibrated vehicle.json; validate depends on them like on every sim. */
static sr_status plan_calibrate(plan *pl, sr_error *err)
{
    sr_pipeline *p = pl->p;
    sr_unit *u = new_unit(p, "calibrate", "day");
    if (!u)
        return sr_error_set(err, SR_E_RANGE, pl->mpath, -1, -1, "too many units");
    int cu = (int)(u - p->units);
    char cal[SR_PIPE_PATH - 32], veh[SR_PIPE_PATH], ipath[SR_PIPE_PATH];
    snprintf(cal, sizeof cal, "%s/calibrate", pl->out);
    snprintf(veh, sizeof veh, "%s/vehicle.json", cal);
    sr_path_join(ipath, sizeof ipath, pl->out, "pipeline.json");
    program(p, u, "calibrate");
    arg(u, "%s", pl->out);
    arg(u, "-o");
    arg(u, "%s", cal);
    arg(u, "--force");
    if (pl->o->vehicle) {
        arg(u, "--vehicle");
        arg(u, "%s", pl->o->vehicle);
        input(u, pl->o->vehicle);
    }
    for (const char *const *a = pl->o->calibrate_args; a && *a; a++)
        arg(u, "%s", *a);
    input(u, ipath);
    for (int i = 0; i < pl->nmot; i++)
        needs(p, u, pl->motion_units[i]);
    for (size_t i = 0; i < pl->nseg; i++)
        needs(p, u, pl->seg[i].profile_unit); /* its output is the profile */
    snprintf(u->output, sizeof u->output, "%s", veh);
    /* the runs in pipeline.json's order are the motion units' order */
    int k = 0;
    const cJSON *jr;
    cJSON_ArrayForEach(jr, pl->jruns)
    {
        int mu = pl->motion_units[k++];
        const char *id = sr_json_string_or(jr, "id", "");
        seg_info *si = find_seg(pl->seg, pl->nseg, sr_json_string_or(jr, "segment", NULL));
        if (!si || si->profile_unit < 0)
            continue;
        char from[SR_PIPE_PATH], uname[96];
        snprintf(from, sizeof from, "%s/runs/%s", pl->out, id);
        snprintf(uname, sizeof uname, "%s-cal", id);
        sr_unit *v = plan_sim(pl, cJSON_GetObjectItemCaseSensitive(jr, "sims"), uname,
                              si->profile, "sim_cal", id, "Sim_cal", "track", from, 0, veh);
        if (!v)
            return sr_error_set(err, SR_E_RANGE, pl->mpath, -1, -1, "too many units");
        input(v, p->units[mu].output);
        dep(v, cu);
        dep(v, si->profile_unit);
        dep(v, mu);
    }
    cJSON_AddStringToObject(pl->index, "calibrate", "calibrate/index.html");
    return SR_OK;
}

/* the report over everything */
static void plan_report(plan *pl, const char *ipath)
{
    sr_pipeline *p = pl->p;
    sr_unit *u = new_unit(p, "validate", "day");
    if (!u)
        return;
    u->soft = true;
    program(p, u, "validate");
    arg(u, "--day");
    arg(u, "%s", pl->out);
    arg(u, "-o");
    arg(u, "%s/report", pl->out);
    arg(u, "--force");
    input(u, ipath);
    for (int i = 0; i < pl->nsim; i++)
        needs(p, u, pl->sim_units[i]);
    for (int i = 0; i < pl->nmot; i++)
        needs(p, u, pl->motion_units[i]);
    for (size_t i = 0; i < pl->nseg; i++)
        needs(p, u, pl->seg[i].psd_unit); /* its output is the PSD */
    int day_units[2] = {pl->env_unit, pl->fit_unit};
    const char *day_files[2] = {pl->envelope, pl->fitpath};
    for (int i = 0; i < 2; i++)
        if (day_units[i] >= 0) {
            input(u, day_files[i]);
            dep(u, day_units[i]);
        }
    snprintf(u->output, sizeof u->output, "%s/report/index.html", pl->out);
    snprintf(u->out, sizeof u->out, "%s/logs/validate-summary.txt", pl->out);
    snprintf(p->report, sizeof p->report, "%s", u->output);
    snprintf(p->summary, sizeof p->summary, "%s", u->out);
}

const char *sr_pipeline_drive_name(sr_pipe_drive d)
{
    return d == SR_PIPE_DRIVE_TRACK ? "track" : d == SR_PIPE_DRIVE_TORQUE ? "torque" : "both";
}

void sr_pipeline_opts_init(sr_pipeline_opts *o)
{
    memset(o, 0, sizeof *o);
    o->drive = SR_PIPE_DRIVE_BOTH;
}

static sr_pipeline *pipeline_new(const sr_pipeline_opts *o)
{
    sr_pipeline *p = calloc(1, sizeof *p);
    if (p)
        p->units = calloc(SR_PIPE_MAX_UNITS, sizeof *p->units);
    if (!p || !p->units) {
        free(p);
        return NULL;
    }
    snprintf(p->day, sizeof p->day, "%s", o->day);
    snprintf(p->out, sizeof p->out, "%s", o->out);
    snprintf(p->bindir, sizeof p->bindir, "%s", o->bindir);
    return p;
}

sr_status sr_pipeline_plan(const sr_pipeline_opts *o, sr_pipeline **pp, sr_error *err)
{
    *pp = NULL;
    plan *pl = calloc(1, sizeof *pl);
    if (!pl)
        return sr_error_set(err, SR_E_NOMEM, o->day, -1, -1, "pipeline plan");
    pl->o = o;
    pl->out = o->out;
    sr_path_join(pl->mpath, sizeof pl->mpath, o->day, "manifest.json");
    sr_status st = sr_json_read_file(o->manifest_from ? o->manifest_from : pl->mpath, &pl->m, err);
    if (st == SR_OK && !(pl->p = pipeline_new(o)))
        st = sr_error_set(err, SR_E_NOMEM, pl->mpath, -1, -1, "pipeline");
    if (st == SR_OK) {
        pl->runs = cJSON_GetObjectItemCaseSensitive(pl->m, "runs");
        pl->segs = cJSON_GetObjectItemCaseSensitive(pl->m, "segments");
        if (!cJSON_IsArray(pl->runs) || cJSON_GetArraySize(pl->runs) == 0)
            st = sr_error_set(err, SR_E_FORMAT, pl->mpath, -1, -1, "no \"runs\" array");
    }
    if (st == SR_OK)
        st = plan_dirs(pl, err);
    if (st == SR_OK)
        st = plan_geometry(pl, err);
    plan_segments(pl);
    if (st == SR_OK)
        st = plan_ingest(pl, err);
    if (st == SR_OK)
        st = plan_roughness(pl, err);
    char ipath[SR_PIPE_PATH];
    if (st == SR_OK) {
        plan_index(pl, o->day);
        st = plan_vehicle_runs(pl, err);
        if (st == SR_OK && o->calibrate)
            st = plan_calibrate(pl, err);
        aux_path(pl, ipath, sizeof ipath, "pipeline.json");
        if (st == SR_OK)
            st = write_part(pl->index, ipath, err);
        sr_path_join(ipath, sizeof ipath, pl->out, "pipeline.json");
    }
    if (st == SR_OK)
        plan_report(pl, ipath);
    cJSON_Delete(pl->index);
    cJSON_Delete(pl->m);
    if (st == SR_OK)
        *pp = pl->p;
    else
        sr_pipeline_free(pl->p);
    free(pl);
    return st;
}
