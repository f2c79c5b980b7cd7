/* cal_load.c — a pipeline output as a calibration problem: the chosen field
 * runs with their rebuilt profiles, torque replay tables and windows
 * (docs/pipeline.md "OUT/pipeline.json"). */
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/calibrate.h"
#include "snowride/coast.h"
#include "snowride/fsutil.h"
#include "snowride/json.h"
#include "cal_internal.h"

void sr_cal_opts_default(sr_cal_opts *o)
{
    memset(o, 0, sizeof *o);
    o->speed_dt = 1.0;
    o->jobs = 2;
    o->max_iter = 40; /* the whole default set converges in 25-35 (docs/calibrate.md) */
    o->starts = 1;
    o->fd_step = 0.02;
    o->broyden_max = 8;
    o->rtol = 1e-4;
    o->seed = 14;
    o->relative_levels = true;
}

/* The folder holding the day: two levels above a segment's survey path
 * (DAY/survey/S1.csv), "" when the index has none. */
static void day_folder(const cJSON *index, char *buf, size_t size)
{
    buf[0] = 0;
    const cJSON *segs = cJSON_GetObjectItemCaseSensitive(index, "segments");
    const cJSON *s0 = cJSON_IsArray(segs) ? cJSON_GetArrayItem(segs, 0) : NULL;
    const char *survey = sr_json_string_or(s0, "survey", NULL);
    if (!survey || survey[0] != '/')
        return;
    char tmp[1024];
    snprintf(tmp, sizeof tmp, "%s", survey);
    char *d = dirname(tmp);
    snprintf(buf, size, "%s", dirname(d));
}

/* The day's manifest, when the index points at one, must be the day the
 * index was made from. */
static sr_status check_manifest(const cJSON *index, const char *day_name, const char *where,
                                sr_error *err)
{
    char day[1024], path[1100];
    day_folder(index, day, sizeof day);
    if (!day[0])
        return SR_OK;
    snprintf(path, sizeof path, "%s/manifest.json", day);
    if (!sr_path_exists(path))
        return SR_OK;
    cJSON *m = NULL;
    sr_status st = sr_json_read_file(path, &m, err);
    if (st != SR_OK)
        return st;
    const char *name = sr_json_string_or(m, "day", "");
    if (strcmp(name, day_name))
        st = sr_error_set(err, SR_E_INVALID, where, -1, -1,
                          "pipeline output of day '%s', but its day folder %s holds day '%s' "
                          "(a pipeline folder from another day?)", day_name, day, name);
    cJSON_Delete(m);
    return st;
}

static const cJSON *segment_of(const cJSON *index, const char *name)
{
    const cJSON *s;
    cJSON_ArrayForEach(s, cJSON_GetObjectItemCaseSensitive(index, "segments"))
        if (!strcmp(sr_json_string_or(s, "name", ""), name))
            return s;
    return NULL;
}

/* The field run leaves its rest where its CM has moved MOVE_X (Xg, the
 * motion rebuild), less the MOVE_T that takes from rest at a launch's
 * 2-4 m/s^2: the rebuilt Vxl alone wanders on the rest by more than a
 * threshold would allow. */
#define MOVE_X 0.02
#define MOVE_T 0.1
static double launch_time(const sr_run *run)
{
    const sr_channel *xg = sr_run_find(run, "Xg");
    if (!xg || xg->n < 2 || !isfinite(xg->data[0]))
        return NAN;
    for (int64_t i = 1; i < xg->n; i++)
        if (fabs(xg->data[i] - xg->data[0]) > MOVE_X)
            return fmax(0.0, sr_channel_time(xg, i) - MOVE_T);
    return NAN;
}

static sr_status need_channels(const sr_cal_run *r, sr_error *err)
{
    static const char *const base[] = {"tau_b", "Vxl", "Axl", "Xg"};
    for (size_t i = 0; i < 4; i++)
        if (!sr_run_find(r->field, base[i]))
            return sr_error_set(err, SR_E_INVALID, r->path, -1, -1,
                                "run %s has no %s channel (the torque replay and its windows "
                                "need tau_b, Vxl, Axl and Xg)", r->id, base[i]);
    return SR_OK;
}

/* Torque replay (the pipeline's sim unit, docs/pipeline.md) with the drive
 * torque held at zero before the launch: a logger's tau_b at rest is the
 * brake or throttle of a sled that does not move (valid13 fixes the
 * embedded day's rests the same way). */
static sr_status replay_table(sr_cal_run *r, sr_error *err)
{
    sr_status st = sr_sim_torque_from_run(r->field, r->path, &r->tt, &r->tq, &r->tn, err);
    if (st != SR_OK)
        return st;
    for (size_t i = 0; i < r->tn; i++)
        if (r->tt[i] < r->t_launch - 0.05)
            r->tq[i] = 0.0;
    return SR_OK;
}

static sr_status windows(sr_cal_run *r, const sr_cal_opts *o, sr_error *err)
{
    r->t_launch = launch_time(r->field);
    if (!isfinite(r->t_launch))
        return sr_error_set(err, SR_E_INVALID, r->path, -1, -1,
                            "run %s: Xg never moves %.2f m: no launch", r->id, MOVE_X);
    /* the initial rest, less margins for the logger's start and the launch */
    r->t_rest_lo = 0.2;
    r->t_rest_hi = r->t_launch - 0.3;
    sr_coast_opts co;
    sr_coast_opts_default(&co);
    sr_coast cw;
    sr_status st = sr_coast_find(r->field, r->path, &co, &cw, err);
    if (st != SR_OK) {
        r->t_lo = r->t_hi = NAN; /* marks "no coasting window" for load_runs */
        return st;
    }
    r->t_lo = cw.t_start;
    r->t_hi = cw.t_end;
    if (o->max_window > 0 && r->t_hi > r->t_lo + o->max_window)
        r->t_hi = r->t_lo + o->max_window;
    r->duration = r->t_hi + 0.5;
    if (r->tn && r->duration > r->tt[r->tn - 1])
        r->duration = r->tt[r->tn - 1];
    return SR_OK;
}

/* The run store must be the run pipeline.json names, recorded on the day
 * the pipeline output was made from. */
static sr_status same_day(const sr_cal_run *r, const char *day, sr_error *err)
{
    if (strcmp(r->field->id, r->id))
        return sr_error_set(err, SR_E_INVALID, r->path, -1, -1,
                            "run store holds run '%s', pipeline.json names it '%s'",
                            r->field->id, r->id);
    size_t n = strlen(day);
    if (n && r->field->source[0] == '/' &&
        (strncmp(r->field->source, day, n) || r->field->source[n] != '/'))
        return sr_error_set(err, SR_E_INVALID, r->path, -1, -1,
                            "run %s was recorded in %s, not in this pipeline output's day %s "
                            "(a pipeline folder from another day?)",
                            r->id, r->field->source, day);
    return SR_OK;
}

/* The rebuilt profile spans the segment between its limits (docs/
 * reconstruct.md); the field run starts at rest with the ski pivot on the
 * first limit (§2.4.2) and brakes past the second. Like with like, the
 * simulation starts there too, so the profile is extended by level snow at
 * its end heights: LEAD_IN behind the first limit (the rail stands on it)
 * and RUN_OUT beyond the second (the run-out the vehicle stops on). */
#define LEAD_IN 8.0
#define RUN_OUT 80.0
static sr_status pad_profile(sr_cal_run *r, sr_error *err)
{
    sr_profile *p = &r->profile;
    size_t a = (size_t)ceil(LEAD_IN / p->dx), b = (size_t)ceil(RUN_OUT / p->dx);
    double *z = malloc((p->n + a + b) * sizeof *z);
    if (!z)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "profile");
    for (size_t i = 0; i < a; i++)
        z[i] = p->z[0];
    memcpy(z + a, p->z, p->n * sizeof *z);
    for (size_t i = 0; i < b; i++)
        z[a + p->n + i] = p->z[p->n - 1];
    r->x_start = p->x0;
    free(p->z);
    p->z = z;
    p->x0 -= (double)a * p->dx;
    p->n += a + b;
    return SR_OK;
}

static sr_status load_run(sr_cal_problem *c, const cJSON *index, const cJSON *jr,
                          const char *day, sr_cal_run *r, sr_error *err)
{
    char dir[1024];
    memcpy(dir, c->dir, sizeof dir);
    snprintf(r->id, sizeof r->id, "%s", sr_json_string_or(jr, "id", ""));
    snprintf(r->segment, sizeof r->segment, "%s", sr_json_string_or(jr, "segment", ""));
    snprintf(r->path, sizeof r->path, "%s/%s", dir, sr_json_string_or(jr, "measured", ""));
    const cJSON *seg = segment_of(index, r->segment);
    const char *prof = sr_json_string_or(seg, "profile", NULL);
    if (!prof)
        return sr_error_set(err, SR_E_INVALID, c->dir, -1, -1,
                            "pipeline.json: run %s: segment '%s' has no profile", r->id,
                            r->segment);
    snprintf(r->profile_path, sizeof r->profile_path, "%s/%s", dir, prof);
    sr_status st = sr_run_read(r->path, true, &r->field, err);
    if (st == SR_OK)
        st = same_day(r, day, err);
    if (st == SR_OK)
        st = need_channels(r, err);
    if (st == SR_OK)
        st = sr_profile_read(r->profile_path, &r->profile, err);
    if (st == SR_OK)
        st = pad_profile(r, err);
    if (st == SR_OK)
        st = windows(r, &c->opts, err);
    if (st == SR_OK)
        st = replay_table(r, err);
    if (st == SR_OK && c->opts.drive == SR_CAL_DRIVE_TRACK)
        st = sr_sim_track_from_run(r->field, r->path, &r->xt, &r->xx, &r->xv, &r->xn, err);
    if (st == SR_OK) {
        const sr_channel *vx = sr_run_find(r->field, "Vxl");
        r->v0 = isfinite(vx->data[0]) ? vx->data[0] : 0.0;
    }
    return st;
}

static void free_run(sr_cal_run *r)
{
    sr_run_free(r->field);
    sr_profile_free(&r->profile);
    free(r->tt);
    free(r->tq);
    free(r->xt);
    free(r->xx);
    free(r->xv);
}

static bool wanted(const sr_cal_opts *o, const char *id)
{
    if (!o->nruns)
        return true;
    for (size_t i = 0; i < o->nruns; i++)
        if (!strcmp(o->runs[i], id))
            return true;
    return false;
}

/* Every run named by --runs must exist in the day. */
static sr_status check_named_runs(const cJSON *runs, const sr_cal_opts *o, const char *where,
                                  sr_error *err)
{
    for (size_t i = 0; i < o->nruns; i++) {
        bool found = false;
        const cJSON *jr;
        cJSON_ArrayForEach(jr, runs)
            found = found || !strcmp(sr_json_string_or(jr, "id", ""), o->runs[i]);
        if (!found)
            return sr_error_set(err, SR_E_INVALID, where, -1, -1,
                                "--runs: the day has no vehicle run '%s'", o->runs[i]);
    }
    return SR_OK;
}

static sr_status load_runs(sr_cal_problem *c, const cJSON *index, const char *where,
                           sr_error *err)
{
    char day[1024];
    day_folder(index, day, sizeof day);
    const cJSON *runs = cJSON_GetObjectItemCaseSensitive(index, "runs"), *jr;
    sr_status st = check_named_runs(runs, &c->opts, where, err);
    cJSON_ArrayForEach(jr, runs) {
        if (st != SR_OK)
            break;
        if (!wanted(&c->opts, sr_json_string_or(jr, "id", "")))
            continue;
        if (c->nruns == SR_CAL_MAX_RUNS)
            return sr_error_set(err, SR_E_INVALID, where, -1, -1, "more than %d runs",
                                SR_CAL_MAX_RUNS);
        sr_cal_run *r = &c->runs[c->nruns++];
        st = load_run(c, index, jr, day, r, err);
        if (st == SR_E_RANGE && isnan(r->t_lo) && !c->opts.nruns) {
            /* no coasting window (the jump's 22 m): left out unless named */
            size_t len = strlen(c->skipped);
            snprintf(c->skipped + len, sizeof c->skipped - len, "%s%s (%s)", len ? "; " : "",
                     r->id, err->what);
            free_run(r);
            memset(r, 0, sizeof *r);
            c->nruns--;
            st = SR_OK;
            sr_error_clear(err);
        }
    }
    if (st == SR_OK && c->nruns == 0)
        st = sr_error_set(err, SR_E_INVALID, where, -1, -1, "no vehicle run to calibrate on");
    return st;
}

sr_status sr_cal_load(const char *dir, const sr_vehicle *base, const char *vehicle_file,
                      const sr_cal_param *p, size_t np, const sr_cal_opts *o,
                      sr_cal_problem **out, sr_error *err)
{
    *out = NULL;
    if (np == 0 || np > SR_CAL_MAX_PARAMS)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "1 to %d parameters, got %zu",
                            SR_CAL_MAX_PARAMS, np);
    sr_cal_problem *c = calloc(1, sizeof *c);
    if (!c)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "calibration problem");
    snprintf(c->dir, sizeof c->dir, "%s", dir);
    snprintf(c->vehicle_file, sizeof c->vehicle_file, "%s", vehicle_file ? vehicle_file : "");
    c->opts = *o;
    c->np = np;
    memcpy(c->p, p, np * sizeof *p);
    c->base = sr_vehicle_copy(base);
    char where[1100];
    snprintf(where, sizeof where, "%s/pipeline.json", dir);
    cJSON *index = NULL;
    sr_status st = c->base ? sr_json_read_file(where, &index, err)
                           : sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "vehicle copy");
    if (st == SR_OK) {
        snprintf(c->day_name, sizeof c->day_name, "%s",
                 sr_json_string_or(index, "day_name", ""));
        st = check_manifest(index, c->day_name, where, err);
    }
    if (st == SR_OK)
        st = load_runs(c, index, where, err);
    cJSON_Delete(index);
    if (st == SR_OK)
        st = cal_build_residuals(c, err);
    if (st != SR_OK) {
        sr_cal_free(c);
        return st;
    }
    *out = c;
    return SR_OK;
}

void sr_cal_free(sr_cal_problem *c)
{
    if (!c)
        return;
    for (size_t k = 0; k < c->nruns; k++)
        free_run(&c->runs[k]);
    sr_vehicle_free(c->base);
    free(c->res);
    free(c->r_start);
    free(c->r_end);
    free(c->corr);
    free(c);
}
