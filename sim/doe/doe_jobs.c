/* doe_jobs.c — a study for an external engine (ARCHITECTURE.md "Scale": GNU
 * parallel locally or over ssh, a Slurm job array): `--emit-jobs` writes the
 * study folder with design.csv, the trail, study.json and jobs.txt, one
 * `snowride-sim run` command line per design point writing runs/NNNN;
 * `doe collect` reads those run stores back into the same analysis. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "snowride/doe_io.h"
#include "snowride/doe_study.h"
#include "snowride/fsutil.h"
#include "snowride/jobarray.h"
#include "snowride/json.h"
#include "snowride/proc.h"
#include "snowride/log.h"
#include "snowride/runstore.h"

/* One argument of a job line: a space, then the word, quoted when needed. */
static void shell_arg(FILE *f, const char *s)
{
    fputc(' ', f);
    sr_shell_quote(f, s);
}

/* Too long: an empty path fails loudly where it is used. */
static void absolute(const char *path, char *buf, size_t size)
{
    if (!sr_job_abspath(path, buf, size))
        buf[0] = '\0';
}

static sr_status write_jobs(const char *path, const char *final_dir, const sr_doe_study_opts *o,
                            const sr_doe_factors *fs, const sr_doe_design *d, sr_error *err)
{
    sr_afile *af;
    sr_status s = sr_afile_open(path, true, &af, err);
    if (s)
        return s;
    FILE *f = sr_afile_stream(af);
    char vehicle[PATH_MAX], profile[PATH_MAX], buf[PATH_MAX + 64];
    if (o->vehicle_path)
        absolute(o->vehicle_path, vehicle, sizeof vehicle);
    if (o->protocol.profile_path)
        absolute(o->protocol.profile_path, profile, sizeof profile);
    else if (!sr_path_join(profile, sizeof profile, final_dir, "trail.csv"))
        profile[0] = '\0';
    for (size_t i = 0; i < d->n; i++) {
        fputs(o->program, f);
        shell_arg(f, "run");
        shell_arg(f, profile);
        if (o->vehicle_path) {
            shell_arg(f, "--vehicle");
            shell_arg(f, vehicle);
        }
        const struct { const char *opt; double v; } num[] = {
            {"--speed", o->protocol.speed},     {"--kp", o->protocol.kp},
            {"--tau-max", o->protocol.tau_max}, {"--tau-min", o->protocol.tau_min},
            {"--distance", o->protocol.distance}, {"--rate", o->protocol.rate}};
        for (size_t q = 0; q < sizeof num / sizeof *num; q++) {
            snprintf(buf, sizeof buf, "%.17g", num[q].v);
            shell_arg(f, num[q].opt);
            shell_arg(f, buf);
        }
        for (size_t j = 0; j < o->nsets; j++) {
            shell_arg(f, "--set");
            shell_arg(f, o->sets[j]);
        }
        for (size_t j = 0; j < fs->k; j++) {
            snprintf(buf, sizeof buf, "%s=%.17g", fs->f[j].path,
                     sr_doe_natural(&fs->f[j], d->x[i * d->k + j]));
            shell_arg(f, "--set");
            shell_arg(f, buf);
        }
        snprintf(buf, sizeof buf, "%s/runs/%04zu", final_dir, i + 1);
        shell_arg(f, "--force");
        shell_arg(f, "-o");
        shell_arg(f, buf);
        fputc('\n', f);
    }
    return sr_afile_commit(af, err);
}


/* --cluster: the job lines as one array (level 0: the points, several to a task) and
 * `doe collect` as level 1, written into the study folder (issue 19). */
static sr_status write_cluster(const char *tmp, const char *final_dir, const char *kind,
                               int units_per_task, sr_error *err)
{
    char path[PATH_MAX], line[64 * 1024], id[32];
    sr_path_join(path, sizeof path, tmp, "jobs.txt");
    FILE *f = fopen(path, "r");
    if (!f)
        return sr_error_set(err, SR_E_IO, path, -1, -1, "cannot read the job lines back");
    sr_jobplan *jp = sr_jobplan_new();
    sr_status s = jp ? SR_OK : sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "job plan");
    for (size_t n = 1; !s && fgets(line, sizeof line, f); n++) {
        line[strcspn(line, "\n")] = '\0';
        snprintf(id, sizeof id, "point-%04zu", n);
        s = sr_jobplan_add(jp, 0, id, "sim", line, err);
    }
    fclose(f);
    if (!s) {
        snprintf(line, sizeof line, "snowride-sim doe collect '%s' -q", final_dir);
        s = sr_jobplan_add(jp, 1, "collect", "analysis", line, err);
    }
    if (!s && !strcmp(kind, "slurm")) {
        /* A point is one `snowride-sim run` process: ~30 ms for the §5.2
         * protocol on this project's VM (bench_process_start), so the points
         * go many to a task (jobarray.h, units per task). */
        static const sr_job_kind kinds[] = {{"sim", 1, 512, 10, 0.05}, {"analysis", 1, 2048, 30, 5}};
        sr_jobplan_opts jo;
        sr_jobplan_opts_default(&jo);
        jo.name = "snowride-doe";
        jo.kinds = kinds;
        jo.nkinds = 2;
        jo.units_per_task = units_per_task;
        s = sr_jobplan_write_slurm_into(jp, tmp, &jo, err);
    } else if (!s) {
        s = sr_jobplan_write_parallel_into(jp, tmp, err);
    }
    sr_jobplan_free(jp);
    return s;
}

sr_status sr_doe_emit_jobs(const sr_doe_study_opts *o, sr_error *err)
{
    sr_doe_design d;
    memset(&d, 0, sizeof d);
    sr_profile trail;
    memset(&trail, 0, sizeof trail);
    sr_doe_factors fs;
    sr_vehicle *v;
    sr_status s = sr_doe_load_study(o, &v, &fs, err);
    if (!s)
        s = sr_doe_build_design(o, &fs, &d, err);
    if (!s && !o->protocol.profile_path)
        s = sr_doe_trail(&o->protocol, &trail, err);
    sr_adir *dir = NULL;
    if (!s)
        s = sr_adir_begin(o->outdir, o->force, &dir, err);
    char path[PATH_MAX], final_dir[PATH_MAX];
    absolute(o->outdir, final_dir, sizeof final_dir);
    const char *tmp = dir ? sr_adir_path(dir) : "";
    if (!s)
        s = sr_doe_design_write(sr_path_join(path, sizeof path, tmp, "design.csv"), &fs, &d, true,
                                err);
    if (!s && !o->protocol.profile_path)
        s = sr_profile_write(sr_path_join(path, sizeof path, tmp, "trail.csv"), &trail, true, err);
    if (!s)
        s = write_jobs(sr_path_join(path, sizeof path, tmp, "jobs.txt"), final_dir, o, &fs, &d,
                       err);
    if (!s) {
        cJSON *j = cJSON_CreateObject();
        char r[96];
        snprintf(r, sizeof r, "%s:%s", o->response.channel, sr_doe_metric_name(o->response.metric));
        cJSON_AddStringToObject(j, "response", r);
        cJSON_AddBoolToObject(j, "smooth_spikes", o->response.smooth_spikes);
        cJSON_AddNumberToObject(j, "spike_threshold", o->response.spike_threshold);
        cJSON_AddNumberToObject(j, "runs", (double)d.n);
        cJSON_AddStringToObject(j, "runs_folder", "runs/NNNN (1-based, 4 digits)");
        s = sr_json_write_file(sr_path_join(path, sizeof path, tmp, "study.json"), j, true, err);
        cJSON_Delete(j);
    }
    if (!s)
        s = sr_mkdirs(sr_path_join(path, sizeof path, tmp, "runs"), err);
    if (!s && o->cluster)
        s = write_cluster(tmp, final_dir, o->cluster, o->units_per_task, err);
    if (!s)
        s = sr_adir_commit(dir, err);
    else
        sr_adir_abort(dir);
    if (!s && !o->quiet && o->cluster)
        printf("%zu points and collect in %s (%s)\n", d.n, final_dir,
               strcmp(o->cluster, "slurm") ? "GNU parallel: level-0.txt then level-1.txt"
                                           : "submit with submit.sh; then doe collect");
    else if (!s && !o->quiet)
        printf("%zu jobs in %s/jobs.txt (e.g. parallel -j N < %s/jobs.txt; then snowride-sim doe "
               "collect %s)\n",
               d.n, final_dir, final_dir, final_dir);
    sr_profile_free(&trail);
    sr_doe_design_free(&d);
    sr_doe_free_vehicle(v);
    return s;
}

sr_status sr_doe_design_only(const sr_doe_study_opts *o, sr_error *err)
{
    sr_doe_factors fs;
    sr_vehicle *v;
    sr_status s = sr_doe_load_study(o, &v, &fs, err);
    sr_doe_design d;
    memset(&d, 0, sizeof d);
    if (!s)
        s = sr_doe_build_design(o, &fs, &d, err);
    if (!s)
        s = sr_doe_design_write(o->outdir, &fs, &d, o->force, err);
    if (!s && d.p > 0) {
        sr_doe_alias al;
        char g[256];
        sr_doe_alias_compute(d.k, (size_t)d.p, d.gen, &al, NULL);
        sr_doe_generators_text(&d, g, sizeof g);
        if (!o->quiet)
            printf("%s: %zu runs, generators %s, resolution %d\n", d.name, d.n, g, al.resolution);
    } else if (!s) {
        if (!o->quiet)
            printf("%s: %zu runs\n", d.name, d.n);
    }
    sr_doe_design_free(&d);
    sr_doe_free_vehicle(v);
    return s;
}

sr_status sr_doe_study_collect(const char *dir, const sr_doe_study_opts *o, sr_error *err)
{
    char path[PATH_MAX];
    sr_doe_factors fs;
    sr_doe_design d;
    sr_status s = sr_doe_design_read(sr_path_join(path, sizeof path, dir, "design.csv"), &fs, &d,
                                     err);
    if (s)
        return s;
    sr_doe_study_opts oo = *o;
    cJSON *study = NULL;
    if (!o->response_given &&
        sr_json_read_file(sr_path_join(path, sizeof path, dir, "study.json"), &study, NULL) ==
            SR_OK) {
        const char *r = sr_json_string_or(study, "response", NULL);
        if (r && (s = sr_doe_response_parse(r, &oo.response, err))) {
            cJSON_Delete(study);
            sr_doe_design_free(&d);
            return s;
        }
        oo.response.smooth_spikes = sr_json_bool_or(study, "smooth_spikes", false);
        oo.response.spike_threshold =
            sr_json_number_or(study, "spike_threshold", SR_DOE_SPIKE_THRESHOLD_DEFAULT);
        cJSON_Delete(study);
    }
    sr_doe_outcome *out = calloc(d.n, sizeof *out);
    if (!out) {
        sr_doe_design_free(&d);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "outcomes");
    }
    size_t nfailed = 0;
    for (size_t i = 0; i < d.n; i++) {
        char rel[32], run[PATH_MAX];
        snprintf(rel, sizeof rel, "runs/%04zu", i + 1);
        sr_path_join(run, sizeof run, dir, rel);
        double *data = NULL, t0;
        int64_t n = 0;
        sr_error e;
        sr_error_clear(&e);
        sr_status rs = sr_run_read_range(run, oo.response.channel, -INFINITY, INFINITY, &data, &n,
                                         &t0, &e);
        if (!rs)
            rs = sr_doe_metric_value(&oo.response, data, (size_t)n, &out[i].y, &e);
        free(data);
        out[i].status = rs;
        if (rs) {
            out[i].y = NAN;
            sr_error_format(&e, out[i].message, sizeof out[i].message);
            sr_log_error("run %zu: %s", i + 1, out[i].message);
            nfailed++;
        }
        sr_progress("doe collect", (double)(i + 1), (double)d.n);
    }
    sr_progress_done();
    if (nfailed == d.n) {
        s = sr_error_set(err, SR_E_NOTFOUND, dir, -1, -1,
                         "none of the %zu runs could be read (the first: %s)", d.n,
                         out[0].message);
    } else {
        char outdir[PATH_MAX];
        if (o->outdir)
            snprintf(outdir, sizeof outdir, "%s", o->outdir);
        else
            sr_path_join(outdir, sizeof outdir, dir, "analysis");
        sr_adir *ad = NULL;
        s = sr_adir_begin(outdir, o->force, &ad, err);
        if (!s) {
            char notes[PATH_MAX + 128];
            snprintf(notes, sizeof notes, "<p>Collected from the run stores of %s/runs.</p>\n",
                     dir);
            s = sr_doe_design_write(sr_path_join(path, sizeof path, sr_adir_path(ad),
                                                 "design.csv"),
                                    &fs, &d, true, err);
            if (!s)
                s = sr_doe_write_study(sr_adir_path(ad), &oo, &fs, &d, out, notes, err);
            if (!s)
                s = sr_adir_commit(ad, err);
            else
                sr_adir_abort(ad);
        }
    }
    free(out);
    sr_doe_design_free(&d);
    return s;
}
