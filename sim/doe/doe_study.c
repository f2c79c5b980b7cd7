/* doe_study.c — a whole study (seed section 5.3): the default factors of
 * Table 5.1, the design, the protocol's trail, the runs in parallel, the
 * analysis and the study folder (design.csv, results.csv, model.json,
 * report.html), written atomically as one folder. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "snowride/channels.h"
#include "snowride/doe_io.h"
#include "snowride/doe_study.h"
#include "snowride/fsutil.h"
#include "snowride/json.h"
#include "snowride/log.h"
#include "snowride/powerlaw.h"
#include "snowride/synth.h"

/* Table 5.1: a varies +-10 %, the curve scales +-20 % about their nominal 1. */
#define A_RANGE 0.10
#define SCALE_RANGE 0.20
#define DEFAULT_MAX_RUNS 4096
/* m of synthesised trail beyond the distance run: the vehicle's length
 * (about 3 m) standing on the profile at the start, and room to spare. */
#define TRAIL_MARGIN 27.0
/* D-optimal candidate grid bound: 65536 candidates x a 9-factor cubic's 220
 * terms is 115 MB of model rows. */
#define SR_DOE_MAX_CANDIDATES 65536

void sr_doe_protocol_default(sr_doe_protocol *p)
{
    memset(p, 0, sizeof *p);
    p->speed = 15.0;     /* section 5.2: "steady state longitudinal velocity of 15.0 m/s" */
    p->distance = 33.0;  /* section 5.2: "a span of 33 m" */
    p->rate = 500.0;     /* Hz: the logger rate of the seed's frame channels */
    /* Proportional speed controller: the seed gives no gain or limits; these
     * are `snowride-sim run --speed`'s defaults, so a job line and an
     * in-process run are the same run. */
    p->kp = 500.0;
    p->tau_min = -400.0;
    p->tau_max = 800.0;
    p->trail_length = 0.0;  /* auto: the distance + TRAIL_MARGIN (60 m for 33 m) */
    p->trail_dx = 0.05;     /* m: the profile spacing of ARCHITECTURE.md */
    p->trail_seed = 2;      /* "segment 2" */
    p->trail_bound = SR_TRAIL_MEAN;
}

void sr_doe_study_opts_default(sr_doe_study_opts *o)
{
    memset(o, 0, sizeof *o);
    snprintf(o->design, sizeof o->design, "frac");
    o->fraction = -1;
    o->alpha = 0;
    o->centre = -1;
    o->levels = 4;
    o->seed = 1;
    o->max_runs = DEFAULT_MAX_RUNS;
    sr_doe_response_parse("Azb:rms", &o->response, NULL);
    sr_doe_protocol_default(&o->protocol);
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    o->threads = ncpu > 0 ? (int)ncpu : 1;
    o->sequences = 1;
    o->max_steps = 25;
    o->program = "snowride-sim";
}

sr_status sr_doe_default_factors(const sr_vehicle *v, sr_doe_factors *fs, sr_error *err)
{
    /* Table 5.3's letters: A a, B K_s, C D_s, D K_f, E D_f, F K_ct, G D_ct,
     * H K_r, J D_r; parameter paths from sim.h. */
    static const struct { const char *name, *path; } t[] = {
        {"a", "layout.a"},
        {"Ks", "seat.spring.scale"},   {"Ds", "seat.damper.scale"},
        {"Kf", "front.spring.scale"},  {"Df", "front.damper.scale"},
        {"Kct", "centre.spring.scale"}, {"Dct", "centre.damper.scale"},
        {"Kr", "rear.spring.scale"},   {"Dr", "rear.damper.scale"},
    };
    memset(fs, 0, sizeof *fs);
    double a = 1.06226; /* m, Table 5.1 nominal, used when the vehicle lacks layout.a */
    if (v) {
        sr_doe_factors probe = {0};
        sr_doe_factors_add(&probe, "a", "layout.a", 0.5, 1.5, NULL);
        if (sr_doe_check_factors(v, &probe, NULL) == SR_OK)
            sr_doe_vehicle_value(v, "layout.a", &a, NULL);
    }
    for (size_t i = 0; i < sizeof t / sizeof *t; i++) {
        double nominal = i == 0 ? a : 1.0, r = i == 0 ? A_RANGE : SCALE_RANGE;
        sr_status s = sr_doe_factors_add(fs, t[i].name, t[i].path, nominal * (1 - r),
                                         nominal * (1 + r), err);
        if (s)
            return s;
    }
    return SR_OK;
}

void sr_doe_phase1_factors(sr_doe_factors *fs)
{
    /* Section 5.3.2: the five significant factors of the screening. */
    static const struct { const char *name, *path; } t[] = {
        {"Ds", "seat.damper.scale"}, {"Dr", "rear.damper.scale"}, {"Kr", "rear.spring.scale"},
        {"Kf", "front.spring.scale"}, {"Ks", "seat.spring.scale"}};
    memset(fs, 0, sizeof *fs);
    for (size_t i = 0; i < 5; i++)
        sr_doe_factors_add(fs, t[i].name, t[i].path, 1 - SCALE_RANGE, 1 + SCALE_RANGE, NULL);
}

sr_doe_model_kind sr_doe_default_model(const sr_doe_study_opts *o)
{
    if (o->model)
        return o->model;
    if (!strcmp(o->design, "ccd") || !strcmp(o->design, "fcc"))
        return SR_DOE_QUADRATIC;
    if (!strcmp(o->design, "lhs") || !strcmp(o->design, "dopt"))
        return SR_DOE_CUBIC;
    return SR_DOE_LINEAR;
}

/* "G=ABCD,H=ACEF,J=CDEF" or "ABCD,ACEF,CDEF" -> words. */
static sr_status split_generators(const char *text, char words[][32], size_t *n, sr_error *err)
{
    *n = 0;
    char buf[512];
    snprintf(buf, sizeof buf, "%s", text);
    char *save = NULL;
    for (char *t = strtok_r(buf, ", ", &save); t; t = strtok_r(NULL, ", ", &save)) {
        if (*n == 12)
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "more than 12 generators");
        char *eq = strchr(t, '=');
        snprintf(words[*n], 32, "%s", eq ? eq + 1 : t);
        (*n)++;
    }
    return SR_OK;
}

static bool is_seed_screening(const sr_doe_factors *fs)
{
    static const char *paths[] = {"layout.a", "seat.spring.scale", "seat.damper.scale",
                                  "front.spring.scale", "front.damper.scale",
                                  "centre.spring.scale", "centre.damper.scale",
                                  "rear.spring.scale", "rear.damper.scale"};
    if (fs->k != 9)
        return false;
    for (size_t j = 0; j < 9; j++)
        if (strcmp(fs->f[j].path, paths[j]))
            return false;
    return true;
}

sr_status sr_doe_build_design(const sr_doe_study_opts *o, const sr_doe_factors *fs,
                              sr_doe_design *d, sr_error *err)
{
    size_t k = fs->k;
    if (k == 0)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "no factors");
    char words[12][32];
    const char *ptrs[12];
    size_t ng = 0;
    sr_status s;
    if (o->generators) {
        if ((s = split_generators(o->generators, words, &ng, err)))
            return s;
    } else if (is_seed_screening(fs) && (o->fraction < 0 || o->fraction == 3) &&
               (!strcmp(o->design, "frac"))) {
        /* Section 5.3.1's 2^(9-3) (REFERENCE.md: G = ABCD, H = ACEF, J = CDEF) */
        snprintf(words[0], 32, "ABCD");
        snprintf(words[1], 32, "ACEF");
        snprintf(words[2], 32, "CDEF");
        ng = 3;
    }
    for (size_t g = 0; g < ng; g++)
        ptrs[g] = words[g];
    size_t p = o->fraction >= 0 ? (size_t)o->fraction : ng;
    if (!strcmp(o->design, "frac") && o->fraction < 0 && ng == 0)
        p = sr_doe_default_fraction(k);
    if (ng && ng != p)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "%zu generators given for a 2^(%zu-%zu) (need %zu)", ng, k, p, p);
    /* Refuse big designs before building them. */
    double runs;
    if (!strcmp(o->design, "full"))
        runs = pow(2.0, (double)k);
    else if (!strcmp(o->design, "frac"))
        runs = pow(2.0, (double)(k - (p < k ? p : 0)));
    else if (!strcmp(o->design, "ccd") || !strcmp(o->design, "fcc"))
        runs = pow(2.0, (double)(k - (p < k ? p : 0))) + 2.0 * (double)k +
               (double)(o->centre >= 0 ? o->centre : 2);
    else if (!strcmp(o->design, "lhs") || !strcmp(o->design, "dopt"))
        runs = (double)(o->runs ? o->runs : (k + 1) * (k + 2) / 2 * 2);
    else
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "unknown design '%s' (full, frac, ccd, fcc, lhs, dopt)", o->design);
    if (runs > (double)o->max_runs)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "the %s design of %zu factors needs %.0f runs, more than --max-runs "
                            "%zu",
                            o->design, k, runs, o->max_runs);
    const char *const *gp = ng ? ptrs : NULL;
    if (!strcmp(o->design, "full"))
        s = sr_doe_fractional(k, 0, NULL, d, err);
    else if (!strcmp(o->design, "frac"))
        s = sr_doe_fractional(k, p, gp, d, err);
    else if (!strcmp(o->design, "ccd") || !strcmp(o->design, "fcc"))
        s = sr_doe_ccd(k, o->fraction >= 0 ? (size_t)o->fraction : ng, gp,
                       !strcmp(o->design, "fcc") ? 1.0 : o->alpha,
                       o->centre >= 0 ? (size_t)o->centre : 2, d, err);
    else if (!strcmp(o->design, "lhs"))
        s = sr_doe_lhs(k, (size_t)runs, o->seed, d, err);
    else {
        /* The exchange keeps a model row per candidate: bound the grid. */
        if (pow((double)o->levels, (double)k) > (double)SR_DOE_MAX_CANDIDATES)
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                "D-optimal: %zu^%zu candidates exceed %d; use fewer --levels "
                                "or factors",
                                o->levels, k, SR_DOE_MAX_CANDIDATES);
        sr_doe_design cand;
        if ((s = sr_doe_full_factorial(k, o->levels, &cand, err)))
            return s;
        s = sr_doe_dopt(cand.x, cand.n, k, sr_doe_default_model(o), (size_t)runs, o->seed, d,
                        err);
        sr_doe_design_free(&cand);
    }
    return s;
}

sr_status sr_doe_trail(const sr_doe_protocol *p, sr_profile *out, sr_error *err)
{
    if (p->profile_path)
        return sr_profile_read(p->profile_path, out, err);
    double length = p->trail_length > 0 ? p->trail_length : p->distance + TRAIL_MARGIN;
    size_t n = (size_t)ceil(length / p->trail_dx) + 1;
    sr_status s = sr_profile_init(out, 0.0, p->trail_dx, n);
    if (s)
        return sr_error_set(err, s, NULL, -1, -1, "trail of %zu points", n);
    sr_powerlaw law = sr_powerlaw_trail((sr_trail_bound)p->trail_bound);
    sr_synth_opts so;
    sr_synth_opts_default(&so);
    so.seed = p->trail_seed;
    /* Table 2.4 fitted the envelope up to 10 cycle/m: no content above. */
    so.fmax = 10.0;
    if ((s = sr_synth_powerlaw(&law, p->trail_dx, n, &so, out->z, err))) {
        sr_profile_free(out);
        return s;
    }
    char v[64];
    sr_profile_set_meta(out, "source", "snowride-sim doe: synthesised from Table 2.5 (eq. 2.1)");
    snprintf(v, sizeof v, "%s curve, seed %lu, fmax 10 cycle/m",
             p->trail_bound == SR_TRAIL_LOWER ? "lower" : p->trail_bound == SR_TRAIL_UPPER ? "upper"
                                                                                         : "mean",
             p->trail_seed);
    sr_profile_set_meta(out, "psd", v);
    return SR_OK;
}

static void response_label(const sr_doe_response *r, char *buf, size_t size)
{
    const sr_canonical *c = sr_canonical_find(r->channel);
    snprintf(buf, size, "%s %s%s%s%s%s", sr_doe_metric_name(r->metric), r->channel,
             c && c->unit[0] ? " (" : "", c && c->unit[0] ? c->unit : "",
             c && c->unit[0] ? ")" : "", r->smooth_spikes ? ", spikes smoothed" : "");
}

/* "Kr,Dr" -> two distinct factor indices. */
static sr_status resolve_contour(const char *spec, const sr_doe_factors *fs, size_t idx[2],
                                 sr_error *err)
{
    char a[64] = "", b[64] = "";
    const char *comma = spec ? strchr(spec, ',') : NULL;
    int found[2] = {-1, -1};
    if (comma && (size_t)(comma - spec) < sizeof a) {
        memcpy(a, spec, (size_t)(comma - spec));
        snprintf(b, sizeof b, "%s", comma + 1);
        for (size_t j = 0; j < fs->k; j++) {
            if (!strcmp(fs->f[j].name, a))
                found[0] = (int)j;
            if (!strcmp(fs->f[j].name, b))
                found[1] = (int)j;
        }
    }
    if (found[0] < 0 || found[1] < 0 || found[0] == found[1])
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "--contour '%s': expected two different factor names of the study",
                            spec ? spec : "");
    idx[0] = (size_t)found[0];
    idx[1] = (size_t)found[1];
    return SR_OK;
}

/* Which design points engage a stop at rest on flat snow (issue 17 item 2:
 * a range that crosses a stop switches the vehicle's behaviour, and the
 * response then says more about the stop than about the factor). An HTML
 * paragraph for the report, and a warning. */
static void stop_notes(const sr_vehicle *v, const sr_doe_factors *fs, const sr_doe_design *d,
                       const sr_doe_protocol *p, const sr_profile *trail, sr_doe_response resp, char *out,
                       size_t len)
{
    sr_doe_simctx c = {.base = v, .fs = fs, .response = resp, .protocol = p, .trail = trail};
    size_t hits = 0, used = 0;
    char list[1536] = "";
    for (size_t i = 0; i < d->n; i++) {
        double nat[SR_DOE_MAX_FACTORS];
        for (size_t j = 0; j < fs->k; j++)
            nat[j] = sr_doe_natural(&fs->f[j], d->x[i * d->k + j]);
        char names[256];
        size_t n = sr_doe_sim_stops(&c, nat, names, sizeof names);
        if (n == 0)
            continue;
        hits++;
        if (used + 64 < sizeof list)
            used += (size_t)snprintf(list + used, sizeof list - used, "%srun %zu (%s)", hits > 1 ? "; " : "",
                                     i + 1, names);
    }
    if (hits == 0) {
        snprintf(out, len, "<p>Stops at rest: every design point is clear of every stop at rest on flat "
                           "snow.</p>\n");
        return;
    }
    sr_log_warn("%zu of %zu design points engage a stop at rest on flat snow: %s", hits, d->n, list);
    snprintf(out, len, "<p>Stops at rest: %zu of %zu design points engage a stop at rest on flat snow "
                       "(their responses include the stop's stiffness): %s.</p>\n", hits, d->n, list);
}

sr_status sr_doe_write_study(const char *dir, const sr_doe_study_opts *o,
                             const sr_doe_factors *fs, const sr_doe_design *d,
                             const sr_doe_outcome *out, const char *notes, sr_error *err)
{
    char label[128], path[1024];
    response_label(&o->response, label, sizeof label);
    double *y = malloc(d->n * sizeof *y);
    if (!y)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "responses");
    for (size_t i = 0; i < d->n; i++)
        y[i] = out[i].y;
    sr_doe_analysis a;
    memset(&a, 0, sizeof a);
    sr_status s = SR_OK;
    if (o->contour_spec)
        s = resolve_contour(o->contour_spec, fs, a.contour, err);
    if (!s)
        s = sr_doe_results_write(sr_path_join(path, sizeof path, dir, "results.csv"), fs, d, out,
                                 label, true, err);
    if (!s)
        s = sr_doe_analyse(fs, d, y, sr_doe_default_model(o), label, &a, err);
    if (!s) {
        a.out = out;
        cJSON *j = sr_doe_analysis_json(&a);
        s = sr_json_write_file(sr_path_join(path, sizeof path, dir, "model.json"), j, true, err);
        cJSON_Delete(j);
        if (!s)
            s = sr_doe_report_write(sr_path_join(path, sizeof path, dir, "report.html"), &a,
                                    "snowride-sim doe: response-surface study", notes, true, err);
        if (!s)
            sr_doe_print_ranking(&a, stdout);
        sr_doe_analysis_free(&a);
    }
    free(y);
    return s;
}

sr_status sr_doe_study_run(const sr_doe_study_opts *o, sr_error *err)
{
    sr_vehicle *v;
    sr_doe_factors fs;
    sr_doe_design d;
    sr_profile trail;
    memset(&trail, 0, sizeof trail);
    memset(&d, 0, sizeof d);
    sr_adir *dir = NULL;
    sr_doe_outcome *out = NULL;
    sr_status s = sr_doe_load_study(o, &v, &fs, err);
    size_t cidx[2];
    if (!s && o->contour_spec) /* refuse a bad --contour before the runs */
        s = resolve_contour(o->contour_spec, &fs, cidx, err);
    if (!s)
        s = sr_doe_build_design(o, &fs, &d, err);
    if (!s)
        s = sr_doe_trail(&o->protocol, &trail, err);
    if (!s)
        s = sr_adir_begin(o->outdir, o->force, &dir, err);
    char path[1024];
    if (!s)
        s = sr_doe_design_write(sr_path_join(path, sizeof path, sr_adir_path(dir), "design.csv"),
                                &fs, &d, true, err);
    if (!s && !o->protocol.profile_path) {
        /* Run on the trail as the folder holds it (what --emit-jobs' runs read). */
        sr_path_join(path, sizeof path, sr_adir_path(dir), "trail.csv");
        s = sr_profile_write(path, &trail, true, err);
        sr_profile_free(&trail);
        if (!s)
            s = sr_profile_read(path, &trail, err);
    }
    if (!s && !(out = calloc(d.n, sizeof *out)))
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "outcomes");
    size_t nfailed = 0;
    if (!s) {
        sr_doe_simctx ctx = {.base = v, .fs = &fs, .response = o->response,
                             .protocol = &o->protocol, .trail = &trail};
        sr_log_info("%s: %zu runs on %d threads", d.name, d.n, o->threads);
        s = sr_doe_run(&d, &fs, sr_doe_sim_eval, &ctx, o->threads, out, &nfailed, err);
    }
    if (!s && nfailed == d.n)
        s = sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1, "every one of the %zu runs failed "
                         "(the first: %s)", d.n, out[0].message);
    char stops[2048] = "";
    if (!s)
        stop_notes(v, &fs, &d, &o->protocol, &trail, o->response, stops, sizeof stops);
    if (!s) {
        char notes[3072];
        snprintf(notes, sizeof notes,
                 "<p>Protocol (seed section 5.2): %.4g m at %.4g m/s, P controller (kp %.4g N m "
                 "per m/s), equilibrium first, output at %.4g Hz, trail %s.</p>\n",
                 o->protocol.distance, o->protocol.speed, o->protocol.kp, o->protocol.rate,
                 o->protocol.profile_path ? o->protocol.profile_path
                                          : "synthesised from Table 2.5 (trail.csv)");
        size_t used = strlen(notes);
        snprintf(notes + used, sizeof notes - used, "%s", stops);
        s = sr_doe_write_study(sr_adir_path(dir), o, &fs, &d, out, notes, err);
    }
    if (!s)
        s = sr_adir_commit(dir, err);
    else
        sr_adir_abort(dir);
    free(out);
    sr_profile_free(&trail);
    sr_doe_design_free(&d);
    sr_doe_free_vehicle(v);
    return s;
}

/* The study's vehicle (file plus --set overrides) and its factors: Table
 * 5.1's when none were given, each checked against the vehicle. */
sr_status sr_doe_load_study(const sr_doe_study_opts *o, sr_vehicle **v, sr_doe_factors *fs,
                            sr_error *err)
{
    *v = NULL;
    *fs = o->fs;
    sr_status s = sr_doe_load_vehicle(o->vehicle_path, o->sets, o->nsets, v, err);
    if (!s && fs->k == 0)
        s = sr_doe_default_factors(*v, fs, err);
    if (!s)
        s = sr_doe_check_factors(*v, fs, err);
    return s;
}
