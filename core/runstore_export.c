/* runstore_export.c — the run store in the tools test engineers already
 * use: CSV for spreadsheets, MATLAB .mat through libmatio. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <matio.h>
#include "lazy_matio.h" /* libmatio loaded on first use */

#include "snowride/fsutil.h"
#include "snowride/runstore.h"

sr_status sr_run_export_csv(const sr_run *run, const char *dir, bool force, sr_error *err)
{
    sr_adir *d;
    sr_status s = sr_adir_begin(dir, force, &d, err);
    if (s != SR_OK)
        return s;
    bool *done = calloc(run->nchannels + 1, sizeof *done);
    if (!done) {
        sr_adir_abort(d);
        return sr_error_set(err, SR_E_NOMEM, dir, -1, -1, "out of memory");
    }
    for (size_t i = 0; i < run->nchannels && s == SR_OK; i++) {
        if (done[i])
            continue;
        double rate = run->channels[i].rate;
        char name[64], path[4400];
        sr_run_rate_file(rate, name, sizeof name);
        char *dot = strrchr(name, '.');
        snprintf(dot, sizeof name - (size_t)(dot - name), ".csv");
        sr_path_join(path, sizeof path, sr_adir_path(d), name);
        FILE *f = fopen(path, "w");
        if (!f) {
            s = sr_error_set(err, SR_E_IO, path, -1, -1, "cannot create");
            break;
        }
        fprintf(f, "# run: %s\n# source: %s\n# rate_Hz: %.10g\n", run->id, run->source, rate);
        fprintf(f, "# units: s");
        int64_t frames = 0;
        double t0 = INFINITY;
        for (size_t j = i; j < run->nchannels; j++)
            if (run->channels[j].rate == rate) {
                fprintf(f, ",%s", run->channels[j].unit);
                if (run->channels[j].n > frames)
                    frames = run->channels[j].n;
                if (run->channels[j].t0 < t0)
                    t0 = run->channels[j].t0;
            }
        fprintf(f, "\ntime_s");
        for (size_t j = i; j < run->nchannels; j++)
            if (run->channels[j].rate == rate)
                fprintf(f, ",%s", run->channels[j].name);
        fputc('\n', f);
        /* Rows on the rate's time grid from the earliest start. */
        for (int64_t k = 0; k < frames; k++) {
            double t = t0 + (double)k / rate;
            fprintf(f, "%.17g", t);
            for (size_t j = i; j < run->nchannels; j++) {
                const sr_channel *c = &run->channels[j];
                if (c->rate != rate)
                    continue;
                int64_t idx = k - (int64_t)llround((c->t0 - t0) * rate);
                if (idx >= 0 && idx < c->n && c->data && isfinite(c->data[idx]))
                    fprintf(f, ",%.17g", c->data[idx]);
                else
                    fputc(',', f);
            }
            fputc('\n', f);
        }
        for (size_t j = i; j < run->nchannels; j++)
            if (run->channels[j].rate == rate)
                done[j] = true;
        if (fclose(f) != 0 || sr_fs_injected_failure())
            s = sr_error_set(err, SR_E_IO, path, -1, -1, "write failed");
    }
    free(done);
    if (s != SR_OK) {
        sr_adir_abort(d);
        return s;
    }
    return sr_adir_commit(d, err);
}

/* MATLAB variable names: letters, digits, underscores, starting with a letter. */
static void mat_name(const char *in, char *out, size_t size)
{
    size_t k = 0;
    if (!((in[0] >= 'A' && in[0] <= 'Z') || (in[0] >= 'a' && in[0] <= 'z')) && k + 1 < size)
        out[k++] = 'c';
    for (const char *p = in; *p && k + 1 < size; p++) {
        char c = *p;
        int ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
        out[k++] = ok ? c : '_';
    }
    out[k] = '\0';
}

static matvar_t *mat_double(const char *name, const double *v, size_t n)
{
    size_t dims[2] = {n, 1};
    return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, (void *)v, 0);
}

static matvar_t *mat_string(const char *name, const char *s)
{
    size_t dims[2] = {1, strlen(s)};
    return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, (void *)s, 0);
}

sr_status sr_run_export_mat(const sr_run *run, const char *path, bool force, sr_error *err)
{
    sr_afile *a;
    sr_status s = sr_afile_open(path, force, &a, err);
    if (s != SR_OK)
        return s;
    /* matio writes by name: write to the temporary, then commit it. */
    char tmp[4400];
    snprintf(tmp, sizeof tmp, "%s", sr_afile_tmp_path(a));
    /* A fixed header text: the default one holds the date, which would break
     * byte-identical outputs. */
    mat_t *mat = Mat_CreateVer(tmp, "MATLAB 5.0 MAT-file, written by snowride", MAT_FT_MAT5);
    if (!mat) {
        sr_afile_abort(a);
        return sr_error_set(err, SR_E_IO, path, -1, -1, "cannot create MAT file%s%s",
                            sr_matio() ? "" : ": ", sr_matio_why());
    }
    const char *fields[] = {"data", "fs", "t0", "unit", "quantity"};
    size_t one[2] = {1, 1};
    for (size_t i = 0; i < run->nchannels && s == SR_OK; i++) {
        const sr_channel *c = &run->channels[i];
        char vname[64];
        mat_name(c->name, vname, sizeof vname);
        matvar_t *st = Mat_VarCreateStruct(vname, 2, one, fields, 5);
        Mat_VarSetStructFieldByName(st, "data", 0, mat_double("data", c->data, (size_t)c->n));
        Mat_VarSetStructFieldByName(st, "fs", 0, mat_double("fs", &c->rate, 1));
        Mat_VarSetStructFieldByName(st, "t0", 0, mat_double("t0", &c->t0, 1));
        Mat_VarSetStructFieldByName(st, "unit", 0, mat_string("unit", c->unit));
        Mat_VarSetStructFieldByName(st, "quantity", 0, mat_string("quantity", c->quantity));
        if (Mat_VarWrite(mat, st, MAT_COMPRESSION_NONE) != 0)
            s = sr_error_set(err, SR_E_IO, path, -1, -1, "cannot write variable '%s'", vname);
        Mat_VarFree(st);
    }
    if (s == SR_OK) {
        const char *rf[] = {"id", "source", "start_time"};
        matvar_t *st = Mat_VarCreateStruct("run", 2, one, rf, 3);
        Mat_VarSetStructFieldByName(st, "id", 0, mat_string("id", run->id));
        Mat_VarSetStructFieldByName(st, "source", 0, mat_string("source", run->source));
        Mat_VarSetStructFieldByName(st, "start_time", 0, mat_string("start_time", run->start_time));
        if (Mat_VarWrite(mat, st, MAT_COMPRESSION_NONE) != 0)
            s = sr_error_set(err, SR_E_IO, path, -1, -1, "cannot write variable 'run'");
        Mat_VarFree(st);
    }
    Mat_Close(mat);
    if (s != SR_OK) {
        sr_afile_abort(a);
        return s;
    }
    return sr_afile_commit(a, err);
}
