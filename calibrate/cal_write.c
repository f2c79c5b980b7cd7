/* cal_write.c — the calibration's data outputs, each written atomically
 * (core/fsutil.h): the calibrated vehicle file, calibrate.json and
 * calibrate.csv (docs/calibrate.md gives their fields). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/fsutil.h"
#include "snowride/json.h"
#include "cal_internal.h"

static void run_list(const sr_cal_problem *c, char *buf, size_t size)
{
    size_t len = 0;
    buf[0] = 0;
    for (size_t k = 0; k < c->nruns && len + 2 < size; k++)
        len += (size_t)snprintf(buf + len, size - len, "%s%s", k ? " " : "", c->runs[k].id);
}

sr_status sr_cal_vehicle(const sr_cal_problem *c, sr_vehicle **out, sr_error *err)
{
    *out = sr_vehicle_copy(c->base);
    if (!*out)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "vehicle");
    for (size_t j = 0; j < c->np; j++) {
        if (!c->p[j].identifiable)
            continue;
        sr_status st = sr_vehicle_set(*out, c->p[j].path, c->p[j].value, err);
        if (st != SR_OK) {
            sr_vehicle_free(*out);
            *out = NULL;
            return st;
        }
    }
    return SR_OK;
}

/* The number a parameter path names in the vehicle JSON: a scalar leaf's
 * "value" (set through *obj, *key) or a curve point "<curve>.x|y.<i>"
 * (through *arr, *index). */
static bool find_leaf(cJSON *root, const char *path, cJSON **leaf, cJSON **arr, int *index)
{
    *leaf = sr_json_path(root, path);
    *arr = NULL;
    if (cJSON_IsObject(*leaf) && cJSON_IsNumber(cJSON_GetObjectItemCaseSensitive(*leaf, "value")))
        return true;
    char buf[128];
    snprintf(buf, sizeof buf, "%s", path);
    char *dot = strrchr(buf, '.');
    if (!dot)
        return false;
    *index = atoi(dot + 1);
    *dot = 0;
    char *axis = strrchr(buf, '.');
    if (!axis || (strcmp(axis + 1, "x") && strcmp(axis + 1, "y")))
        return false;
    *axis = 0;
    *leaf = sr_json_path(root, buf);
    *arr = cJSON_GetObjectItemCaseSensitive(*leaf, axis[1] == 'x' ? "x" : "y");
    return cJSON_IsObject(*leaf) && cJSON_IsArray(*arr) && *index >= 0 &&
           *index < cJSON_GetArraySize(*arr);
}

sr_status sr_cal_write_vehicle(const sr_cal_problem *c, const char *path, bool force,
                               sr_error *err)
{
    const char *src = c->vehicle_file[0] ? c->vehicle_file : sr_vehicle_file(c->base);
    cJSON *root = NULL;
    sr_status st = sr_json_read_file(src, &root, err);
    if (st != SR_OK)
        return st;
    char runs[512], why[900];
    run_list(c, runs, sizeof runs);
    for (size_t j = 0; j < c->np && st == SR_OK; j++) {
        const sr_cal_param *p = &c->p[j];
        if (!p->identifiable)
            continue;
        cJSON *leaf, *arr;
        int index = 0;
        if (!find_leaf(root, p->path, &leaf, &arr, &index)) {
            st = sr_error_set(err, SR_E_INVALID, src, -1, -1,
                              "no leaf '%s' to write the calibrated value into", p->path);
            break;
        }
        if (arr)
            cJSON_ReplaceItemInArray(arr, index, cJSON_CreateNumber(p->value));
        else
            cJSON_ReplaceItemInObjectCaseSensitive(leaf, "value", cJSON_CreateNumber(p->value));
        snprintf(why, sizeof why,
                 "calibrated (snowride-calibrate): day '%s', runs %s; 95 %% interval "
                 "[%.6g, %.6g]; was %.6g (%s)",
                 c->day_name, runs, p->ci_lo, p->ci_hi, p->start,
                 sr_json_string_or(leaf, "source", "no source"));
        cJSON_DeleteItemFromObjectCaseSensitive(leaf, "source");
        cJSON_AddStringToObject(leaf, "source", why);
    }
    if (st == SR_OK) {
        cJSON *name = cJSON_GetObjectItemCaseSensitive(root, "name");
        if (cJSON_IsString(name)) {
            snprintf(why, sizeof why, "%s, calibrated on day '%s'", name->valuestring,
                     c->day_name);
            cJSON_ReplaceItemInObjectCaseSensitive(root, "name", cJSON_CreateString(why));
        }
        st = sr_json_write_file(path, root, force, err);
    }
    cJSON_Delete(root);
    return st;
}

static double nan_null(double v)
{
    return isfinite(v) ? v : NAN;
}

static cJSON *num(double v)
{
    return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

static void params_json(const sr_cal_problem *c, cJSON *root)
{
    cJSON *arr = cJSON_AddArrayToObject(root, "parameters");
    for (size_t j = 0; j < c->np; j++) {
        const sr_cal_param *p = &c->p[j];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "path", p->path);
        cJSON_AddItemToObject(o, "low", num(p->lo));
        cJSON_AddItemToObject(o, "high", num(p->hi));
        cJSON_AddItemToObject(o, "start", num(p->start));
        cJSON_AddItemToObject(o, "value", num(p->value));
        cJSON_AddItemToObject(o, "sd", num(p->sd));
        cJSON_AddItemToObject(o, "ci95", cJSON_CreateArray());
        cJSON_AddItemToArray(cJSON_GetObjectItem(o, "ci95"), num(p->ci_lo));
        cJSON_AddItemToArray(cJSON_GetObjectItem(o, "ci95"), num(p->ci_hi));
        cJSON_AddBoolToObject(o, "identifiable", p->identifiable);
        cJSON_AddStringToObject(o, "note", p->note);
        cJSON_AddItemToArray(arr, o);
    }
    cJSON *corr = cJSON_AddArrayToObject(root, "correlation");
    for (size_t j = 0; j < c->np; j++) {
        cJSON *row = cJSON_CreateArray();
        for (size_t k = 0; k < c->np; k++)
            cJSON_AddItemToArray(row, num(c->corr ? c->corr[j * c->np + k] : NAN));
        cJSON_AddItemToArray(corr, row);
    }
}

static void residuals_json(const sr_cal_problem *c, cJSON *root)
{
    cJSON *arr = cJSON_AddArrayToObject(root, "residuals");
    for (size_t i = 0; i < c->nres; i++) {
        const sr_cal_resid *r = &c->res[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "label", r->label);
        cJSON_AddStringToObject(o, "run", c->runs[r->run].id);
        cJSON_AddStringToObject(o, "group", sr_cal_group_name(r->group));
        cJSON_AddStringToObject(o, "channel", r->channel);
        cJSON_AddItemToObject(o, "field", num(r->field));
        cJSON_AddItemToObject(o, "sigma", num(r->sigma));
        cJSON_AddItemToObject(o, "before", num(c->r_start ? c->r_start[i] : NAN));
        cJSON_AddItemToObject(o, "after", num(c->r_end ? c->r_end[i] : NAN));
        cJSON_AddItemToArray(arr, o);
    }
}

sr_status sr_cal_write_json(const sr_cal_problem *c, const char *path, bool force,
                            sr_error *err)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "format", "snowride-calibration-1");
    cJSON_AddStringToObject(root, "day_name", c->day_name);
    cJSON_AddStringToObject(root, "pipeline_output", c->dir);
    cJSON_AddStringToObject(root, "vehicle", c->vehicle_file[0] ? c->vehicle_file
                                                                 : sr_vehicle_file(c->base));
    cJSON *runs = cJSON_AddArrayToObject(root, "runs");
    for (size_t k = 0; k < c->nruns; k++) {
        const sr_cal_run *r = &c->runs[k];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "id", r->id);
        cJSON_AddStringToObject(o, "segment", r->segment);
        cJSON_AddItemToObject(o, "rest_s", cJSON_CreateDoubleArray((double[]){r->t_rest_lo, r->t_rest_hi}, 2));
        cJSON_AddItemToObject(o, "window_s", cJSON_CreateDoubleArray((double[]){r->t_lo, r->t_hi}, 2));
        cJSON_AddNumberToObject(o, "residuals", (double)r->nr);
        cJSON_AddItemToArray(runs, o);
    }
    cJSON_AddNumberToObject(root, "chi2_start", nan_null(c->chi2_start));
    cJSON_AddNumberToObject(root, "chi2_end", nan_null(c->chi2_end));
    cJSON_AddNumberToObject(root, "condition_number", isfinite(c->cond) ? c->cond : -1);
    cJSON_AddStringToObject(root, "stop", c->stop_reason);
    cJSON_AddNumberToObject(root, "simulations", (double)c->nsims);
    cJSON_AddNumberToObject(root, "simulations_failed", (double)c->nsim_failed);
    cJSON_AddNumberToObject(root, "jacobians_fd", (double)c->jac_fd);
    cJSON_AddNumberToObject(root, "jacobians_broyden", (double)c->jac_broyden);
    cJSON_AddNumberToObject(root, "best_start", c->start_best);
    params_json(c, root);
    cJSON *hist = cJSON_AddArrayToObject(root, "history");
    for (size_t h = 0; h < c->niter; h++) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddNumberToObject(o, "start", c->hist[h].start);
        cJSON_AddNumberToObject(o, "iter", c->hist[h].iter);
        cJSON_AddNumberToObject(o, "chi2", c->hist[h].chi2);
        cJSON_AddItemToObject(o, "x", cJSON_CreateDoubleArray(c->hist[h].x, (int)c->np));
        cJSON_AddItemToArray(hist, o);
    }
    residuals_json(c, root);
    sr_status st = sr_json_write_file(path, root, force, err);
    cJSON_Delete(root);
    return st;
}

sr_status sr_cal_write_csv(const sr_cal_problem *c, const char *path, bool force,
                           sr_error *err)
{
    sr_afile *f = NULL;
    sr_status st = sr_afile_open(path, force, &f, err);
    if (st != SR_OK)
        return st;
    FILE *o = sr_afile_stream(f);
    fprintf(o, "# snowride-calibrate: day '%s', %zu runs, %zu residuals, chi2 %.6g -> %.6g\n",
            c->day_name, c->nruns, c->nres, c->chi2_start, c->chi2_end);
    fprintf(o, "path,low,high,start,value,sd,ci95_low,ci95_high,identifiable,note\n");
    for (size_t j = 0; j < c->np; j++) {
        const sr_cal_param *p = &c->p[j];
        fprintf(o, "%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%s,\"%s\"\n", p->path, p->lo, p->hi,
                p->start, p->value, p->sd, p->ci_lo, p->ci_hi, p->identifiable ? "yes" : "no",
                p->note);
    }
    return sr_afile_commit(f, err);
}
