/* doe_analysis.c — one study's analysis, as the seed ran it in Design-Expert
 * (section 5.3): the chosen model with its statistics, the linear model's
 * ranking of Table 5.2 and steepest-descent increments of Table 5.4, the
 * effects of a two-level design (Fig. 5.3) and model.json. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe_io.h"
#include "snowride/json.h"

void sr_doe_analysis_free(sr_doe_analysis *a)
{
    sr_doe_fit_free(&a->fit);
    sr_doe_fit_free(&a->linear);
    free(a->effects);
    a->effects = NULL;
}

sr_status sr_doe_analyse(const sr_doe_factors *fs, const sr_doe_design *d, const double *y,
                         sr_doe_model_kind model, const char *response_name,
                         sr_doe_analysis *a, sr_error *err)
{
    size_t c0 = a->contour[0], c1 = a->contour[1];
    memset(a, 0, sizeof *a);
    a->fs = fs;
    a->d = d;
    a->y = y;
    a->response_name = response_name;
    for (size_t i = 0; i < d->n; i++)
        a->nfailed += !isfinite(y[i]);
    sr_status s = sr_doe_fit_model(d, y, SR_DOE_LINEAR, fs, &a->linear, err);
    if (s)
        return s;
    if ((s = sr_doe_fit_model(d, y, model, fs, &a->fit, err))) {
        sr_doe_analysis_free(a);
        return s;
    }
    /* linear coefficients in factor order (term j+1 is factor j unless aliased) */
    double b[SR_DOE_MAX_FACTORS] = {0};
    for (size_t t = 0; t < a->linear.p; t++)
        for (size_t j = 0; j < fs->k; j++)
            if (sr_doe_term_order(&a->linear.terms[t], fs->k) == 1 && a->linear.terms[t].e[j])
                b[j] = a->linear.b[t];
    sr_doe_descent_increments(fs, b, 1.0, a->dnat, &a->key);
    if (c0 == c1 || c0 >= fs->k || c1 >= fs->k) {
        size_t best = a->key, second = fs->k > 1 ? (a->key == 0 ? 1 : 0) : 0;
        for (size_t j = 0; j < fs->k; j++)
            if (j != best && fabs(b[j]) > fabs(b[second]))
                second = j;
        c0 = best;
        c1 = second;
    }
    a->contour[0] = c0;
    a->contour[1] = c1;
    if (d->p > 0)
        sr_doe_alias_compute(d->k, (size_t)d->p, d->gen, &a->alias, NULL);
    if (d->p >= 0 && a->nfailed == 0) {
        sr_error e2;
        a->has_effects = sr_doe_effects(d, y, &a->effects, &a->neffects, &e2) == SR_OK;
    }
    return SR_OK;
}

static cJSON *fit_json(const sr_doe_fit *f, const sr_doe_factors *fs)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "model", sr_doe_model_name(f->model));
    cJSON_AddNumberToObject(o, "observations", (double)f->n);
    cJSON_AddNumberToObject(o, "terms", (double)f->p);
    cJSON_AddNumberToObject(o, "residual_dof", (double)f->dof);
    sr_json_add_number(o, "r2", f->r2);
    sr_json_add_number(o, "r2_adjusted", f->r2adj);
    sr_json_add_number(o, "r2_predicted", f->r2pred);
    sr_json_add_number(o, "press", f->press);
    sr_json_add_number(o, "sigma", f->sigma);
    cJSON *terms = cJSON_AddArrayToObject(o, "coded");
    char nm[64], lb[256];
    for (size_t i = 0; i < f->p; i++) {
        cJSON *t = cJSON_CreateObject();
        cJSON_AddStringToObject(t, "term", sr_doe_term_name(&f->terms[i], f->k, nm, sizeof nm));
        cJSON_AddStringToObject(t, "label", sr_doe_term_label(&f->terms[i], fs, lb, sizeof lb));
        sr_json_add_number(t, "coefficient", f->b[i]);
        sr_json_add_number(t, "std_error", f->se[i]);
        sr_json_add_number(t, "t", f->t[i]);
        sr_json_add_number(t, "p_value", f->pval[i]);
        sr_json_add_number(t, "beta", f->beta[i]);
        cJSON_AddItemToArray(terms, t);
    }
    cJSON *al = cJSON_AddArrayToObject(o, "aliased_terms");
    for (size_t i = 0; i < f->naliased; i++)
        cJSON_AddItemToArray(al, cJSON_CreateString(sr_doe_term_name(&f->aliased[i], f->k, nm,
                                                                     sizeof nm)));
    cJSON *nat = cJSON_AddArrayToObject(o, "natural");
    for (size_t i = 0; i < f->nnat; i++) {
        cJSON *t = cJSON_CreateObject();
        cJSON_AddStringToObject(t, "term", sr_doe_term_label(&f->nat_terms[i], fs, lb, sizeof lb));
        sr_json_add_number(t, "coefficient", f->nat_b[i]);
        cJSON_AddItemToArray(nat, t);
    }
    return o;
}

cJSON *sr_doe_analysis_json(const sr_doe_analysis *a)
{
    cJSON *root = cJSON_CreateObject();
    const sr_doe_design *d = a->d;
    cJSON *des = cJSON_AddObjectToObject(root, "design");
    cJSON_AddStringToObject(des, "name", d->name);
    cJSON_AddNumberToObject(des, "runs", (double)d->n);
    cJSON_AddNumberToObject(des, "failed_runs", (double)a->nfailed);
    if (d->p > 0) {
        char g[256];
        sr_doe_generators_text(d, g, sizeof g);
        cJSON_AddStringToObject(des, "generators", g);
        cJSON_AddNumberToObject(des, "resolution", a->alias.resolution);
        cJSON *w = cJSON_AddArrayToObject(des, "word_length_pattern_from_3");
        for (size_t L = 3; L <= d->k; L++)
            cJSON_AddItemToArray(w, cJSON_CreateNumber((double)a->alias.wlp[L]));
    }
    if (d->alpha > 0)
        cJSON_AddNumberToObject(des, "alpha", d->alpha);
    cJSON *fa = cJSON_AddArrayToObject(root, "factors");
    for (size_t j = 0; j < a->fs->k; j++) {
        cJSON *f = cJSON_CreateObject();
        char L[2] = {sr_doe_letter(j), 0};
        cJSON_AddStringToObject(f, "letter", L);
        cJSON_AddStringToObject(f, "name", a->fs->f[j].name);
        cJSON_AddStringToObject(f, "path", a->fs->f[j].path);
        cJSON_AddNumberToObject(f, "low", a->fs->f[j].low);
        cJSON_AddNumberToObject(f, "high", a->fs->f[j].high);
        cJSON_AddItemToArray(fa, f);
    }
    cJSON_AddStringToObject(root, "response", a->response_name);
    cJSON_AddItemToObject(root, "fit", fit_json(&a->fit, a->fs));
    cJSON_AddItemToObject(root, "linear", fit_json(&a->linear, a->fs));
    size_t byp[SR_DOE_MAX_FACTORS + 1], byb[SR_DOE_MAX_FACTORS + 1];
    sr_doe_rank(&a->linear, byp, byb);
    cJSON *rk = cJSON_AddArrayToObject(root, "ranking_table_5_2");
    char lb[256];
    for (size_t r = 0; r < a->linear.p; r++) {
        cJSON *t = cJSON_CreateObject();
        cJSON_AddNumberToObject(t, "rank", (double)(r + 1));
        cJSON_AddStringToObject(t, "by_p_value",
                                sr_doe_term_label(&a->linear.terms[byp[r]], a->fs, lb, sizeof lb));
        sr_json_add_number(t, "p_value", a->linear.pval[byp[r]]);
        cJSON_AddStringToObject(t, "by_abs_beta",
                                sr_doe_term_label(&a->linear.terms[byb[r]], a->fs, lb, sizeof lb));
        sr_json_add_number(t, "abs_beta", fabs(a->linear.beta[byb[r]]));
        cJSON_AddItemToArray(rk, t);
    }
    cJSON *inc = cJSON_AddObjectToObject(root, "descent_increments_table_5_4");
    cJSON_AddStringToObject(inc, "key_factor", a->fs->f[a->key].name);
    for (size_t j = 0; j < a->fs->k; j++)
        sr_json_add_number(inc, a->fs->f[j].name, a->dnat[j]);
    if (a->has_effects) {
        cJSON *ef = cJSON_AddArrayToObject(root, "effects");
        for (size_t i = a->neffects; i-- > 0;) {
            cJSON *t = cJSON_CreateObject();
            cJSON_AddStringToObject(t, "alias_chain", a->effects[i].chain);
            sr_json_add_number(t, "effect", a->effects[i].effect);
            sr_json_add_number(t, "half_normal_quantile", a->effects[i].halfnormal);
            cJSON_AddItemToArray(ef, t);
        }
    }
    return root;
}

void sr_doe_print_ranking(const sr_doe_analysis *a, FILE *out)
{
    const sr_doe_fit *f = &a->linear;
    size_t byp[SR_DOE_MAX_FACTORS + 1], byb[SR_DOE_MAX_FACTORS + 1];
    sr_doe_rank(f, byp, byb);
    char l1[128], l2[128];
    fprintf(out, "# %s, %zu runs (%zu failed); linear model R^2 %.4f, adj %.4f, pred %.4f\n",
            a->d->name, a->d->n, a->nfailed, f->r2, f->r2adj, f->r2pred);
    fprintf(out, "# ranking (Table 5.2): by increasing P-value | by decreasing |beta|\n");
    fprintf(out, "%-4s  %-10s %-22s %11s | %-10s %9s\n", "rank", "term", "path", "P-value",
            "term", "|beta|");
    for (size_t r = 0; r < f->p; r++) {
        const sr_doe_term *tp = &f->terms[byp[r]];
        const char *path = "-";
        for (size_t j = 0; j < a->fs->k; j++)
            if (sr_doe_term_order(tp, a->fs->k) == 1 && tp->e[j])
                path = a->fs->f[j].path;
        fprintf(out, "%-4zu  %-10s %-22s %11.4g | %-10s %9.5g\n", r + 1,
                sr_doe_term_label(tp, a->fs, l1, sizeof l1), path, f->pval[byp[r]],
                sr_doe_term_label(&f->terms[byb[r]], a->fs, l2, sizeof l2),
                fabs(f->beta[byb[r]]));
    }
}
