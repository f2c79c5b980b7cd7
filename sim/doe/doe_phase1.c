/* doe_phase1.c — `doe descent`: Phase 1 of the seed's RSM (section 5.3.2) on
 * the vehicle: sr_doe_descent_run over the section 5.2 protocol, then
 * descent.csv, descent.json and Fig. 5.5 (the response against the number
 * of increments) as descent.svg. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe_study.h"
#include "snowride/fsutil.h"
#include "snowride/json.h"
#include "snowride/plot.h"

static sr_status write_csv(const char *path, const sr_doe_factors *fs, const sr_doe_descent *r,
                           sr_error *err)
{
    sr_afile *af;
    sr_status s = sr_afile_open(path, true, &af, err);
    if (s)
        return s;
    FILE *f = sr_afile_stream(af);
    fprintf(f, "sequence,step");
    for (size_t j = 0; j < fs->k; j++)
        fprintf(f, ",%s", fs->f[j].name);
    fprintf(f, ",response\n");
    for (size_t i = 0; i < r->nsteps; i++) {
        fprintf(f, "%d,%d", r->steps[i].seq, r->steps[i].step);
        for (size_t j = 0; j < fs->k; j++)
            fprintf(f, ",%.10g", r->steps[i].x[j]);
        fprintf(f, ",%.10g\n", r->steps[i].y);
    }
    return sr_afile_commit(af, err);
}

static cJSON *descent_json(const sr_doe_factors *fs, const sr_doe_descent *r)
{
    cJSON *root = cJSON_CreateObject(), *seqs = cJSON_AddArrayToObject(root, "sequences");
    cJSON *names = cJSON_AddArrayToObject(root, "factors");
    for (size_t j = 0; j < fs->k; j++)
        cJSON_AddItemToArray(names, cJSON_CreateString(fs->f[j].name));
    for (int q = 0; q < r->nseq; q++) {
        const sr_doe_descent_seq *sq = &r->seq[q];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddNumberToObject(o, "sequence", q + 1);
        sr_json_add_array(o, "centre", sq->centre, fs->k);
        sr_json_add_array(o, "linear_coded_coefficients", sq->b, fs->k);
        sr_json_add_array(o, "increments_table_5_4", sq->dnat, fs->k);
        cJSON_AddStringToObject(o, "key_factor", fs->f[sq->key].name);
        sr_json_add_number(o, "linear_r2", sq->r2);
        cJSON_AddNumberToObject(o, "best_step", sq->best_step);
        sr_json_add_number(o, "best_response", sq->best);
        cJSON_AddItemToArray(seqs, o);
    }
    sr_json_add_array(root, "final_centre", r->centre, fs->k);
    return root;
}

sr_status sr_doe_study_descent(const sr_doe_study_opts *o, sr_error *err)
{
    sr_vehicle *v = NULL;
    sr_doe_factors fs = o->fs;
    if (fs.k == 0)
        sr_doe_phase1_factors(&fs);
    sr_profile trail;
    memset(&trail, 0, sizeof trail);
    sr_doe_descent r;
    memset(&r, 0, sizeof r);
    sr_status s = sr_doe_load_vehicle(o->vehicle_path, o->sets, o->nsets, &v, err);
    if (!s)
        s = sr_doe_check_factors(v, &fs, err);
    if (!s)
        s = sr_doe_trail(&o->protocol, &trail, err);
    sr_adir *dir = NULL;
    if (!s)
        s = sr_adir_begin(o->outdir, o->force, &dir, err);
    sr_doe_simctx ctx = {.base = v, .fs = &fs, .response = o->response, .protocol = &o->protocol,
                         .trail = &trail};
    if (!s)
        s = sr_doe_descent_run_feasible(&fs, sr_doe_sim_eval, &ctx, sr_doe_sim_feasible, &ctx, o->threads,
                                        o->sequences, o->max_steps, &r, err);
    for (int q = 0; !s && q < r.nseq; q++) {
        printf("sequence %d: key %s, best response %.6g at step %d:", q + 1,
               fs.f[r.seq[q].key].name, r.seq[q].best, r.seq[q].best_step);
        for (size_t j = 0; j < fs.k; j++)
            printf(" %s=%.5g", fs.f[j].name,
                   r.seq[q].centre[j] + r.seq[q].best_step * r.seq[q].dnat[j]);
        printf("\n");
        if (r.seq[q].halt[0])
            printf("  path ended: %s\n", r.seq[q].halt);
    }
    char path[PATH_MAX];
    if (!s)
        s = write_csv(sr_path_join(path, sizeof path, sr_adir_path(dir), "descent.csv"), &fs, &r,
                      err);
    if (!s) {
        cJSON *j = descent_json(&fs, &r);
        s = sr_json_write_file(sr_path_join(path, sizeof path, sr_adir_path(dir), "descent.json"),
                               j, true, err);
        cJSON_Delete(j);
    }
    if (!s && r.nsteps > 0) {
        sr_plot *p = sr_plot_new("Response along the steepest-descent path (Fig. 5.5)",
                                 "increments along the gradient", o->response.channel, 0);
        double *xs = malloc(r.nsteps * sizeof *xs), *ys = malloc(r.nsteps * sizeof *ys);
        for (int q = 1; xs && ys && q <= r.nseq; q++) {
            size_t n = 0;
            for (size_t i = 0; i < r.nsteps; i++)
                if (r.steps[i].seq == q) {
                    xs[n] = r.steps[i].step;
                    ys[n++] = r.steps[i].y;
                }
            char lab[32];
            snprintf(lab, sizeof lab, "sequence %d", q);
            sr_plot_line(p, xs, ys, n, lab, SR_PLOT_SOLID);
        }
        free(xs);
        free(ys);
        s = sr_plot_write_svg(p, sr_path_join(path, sizeof path, sr_adir_path(dir), "descent.svg"),
                              true, err);
        sr_plot_free(p);
    }
    if (!s)
        s = sr_adir_commit(dir, err);
    else
        sr_adir_abort(dir);
    sr_doe_descent_free(&r);
    sr_profile_free(&trail);
    sr_doe_free_vehicle(v);
    return s;
}
