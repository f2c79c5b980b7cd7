/* doe_simrun.c — one design point as one run of the seed's protocol
 * (section 5.2): the vehicle with the point's parameter values, the initial
 * condition analysis ("an initial condition (IC) analysis is always
 * performed"), 33 m at 15 m/s held by a proportional controller on the
 * drive-axle torque, and the response metric of the chosen channel.
 * Thread-safe: each call works on its own vehicle copy and sr_sim object
 * (sim.h: "distinct sr_sim objects may be used from distinct threads"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe_study.h"
#include "snowride/sim.h"

sr_status sr_doe_load_vehicle(const char *path, const char *const *sets, size_t nsets,
                              sr_vehicle **out, sr_error *err)
{
    sr_vehicle *v = NULL;
    sr_status s = path ? sr_vehicle_load(path, &v, err) : sr_vehicle_load_default(&v, err);
    if (s)
        return s;
    for (size_t i = 0; i < nsets; i++)
        if ((s = sr_vehicle_apply_override(v, sets[i], err))) {
            sr_vehicle_free(v);
            return s;
        }
    *out = v;
    return SR_OK;
}

sr_status sr_doe_vehicle_value(const sr_vehicle *v, const char *path, double *value,
                               sr_error *err)
{
    return sr_vehicle_get(v, path, value, err);
}

void sr_doe_free_vehicle(sr_vehicle *v)
{
    sr_vehicle_free(v);
}

sr_status sr_doe_check_factors(const sr_vehicle *v, const sr_doe_factors *fs, sr_error *err)
{
    sr_vehicle *w = sr_vehicle_copy(v);
    if (!w)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "vehicle copy");
    sr_status s = SR_OK;
    for (size_t j = 0; j < fs->k && !s; j++) {
        const sr_doe_factor *f = &fs->f[j];
        double nominal;
        sr_error e;
        if (sr_vehicle_get(w, f->path, &nominal, &e)) {
            s = sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                             "factor '%s': '%s' is not a parameter of vehicle %s (%s)", f->name,
                             f->path, sr_vehicle_name(v), e.what);
            break;
        }
        const double bounds[2] = {f->low, f->high};
        for (int b = 0; b < 2 && !s; b++)
            if (sr_vehicle_set(w, f->path, bounds[b], &e))
                s = sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                 "factor '%s' (%s): %s bound %g is not admissible (%s)", f->name,
                                 f->path, b ? "high" : "low", bounds[b], e.what);
        sr_vehicle_set(w, f->path, nominal, NULL);
    }
    sr_vehicle_free(w);
    return s;
}

sr_status sr_doe_sim_eval(void *vctx, size_t index, const double *natural, double *y,
                          sr_error *err)
{
    const sr_doe_simctx *c = vctx;
    const sr_doe_protocol *p = c->protocol;
    sr_vehicle *v = sr_vehicle_copy(c->base);
    if (!v)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "vehicle copy for run %zu", index + 1);
    sr_status s = SR_OK;
    for (size_t j = 0; j < c->fs->k && !s; j++)
        s = sr_vehicle_set(v, c->fs->f[j].path, natural[j], err);
    sr_sim_config cfg;
    sr_sim_config_init(&cfg);
    cfg.ground.profile = c->trail;
    cfg.drive.mode = SR_DRIVE_SPEED_P;
    cfg.drive.v_target = p->speed;
    cfg.drive.kp = p->kp;
    cfg.drive.tau_min = p->tau_min;
    cfg.drive.tau_max = p->tau_max;
    cfg.v0 = p->speed;
    cfg.distance = p->distance;
    cfg.rate = p->rate;
    cfg.equilibrium = true;
    sr_sim *sim = NULL;
    sr_run *run = NULL;
    if (!s)
        s = sr_sim_new(v, &cfg, &sim, err);
    if (!s && !(run = sr_run_new("doe")))
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "run store");
    if (!s)
        s = sr_sim_run(sim, NULL, run, NULL, err);
    if (!s) {
        const sr_channel *ch = sr_run_find(run, c->response.channel);
        if (!ch)
            s = sr_error_set(err, SR_E_NOTFOUND, NULL, -1, -1,
                             "the run has no channel '%s' for the response", c->response.channel);
        else
            s = sr_doe_metric_value(&c->response, ch->data, (size_t)ch->n, y, err);
    }
    sr_run_free(run);
    sr_sim_free(sim);
    sr_vehicle_free(v);
    return s;
}

/* The point's vehicle at rest on flat snow: its equilibrium pose q. */
static sr_status point_at_rest(const sr_doe_simctx *c, const double *natural, sr_vehicle **vout,
                               double q[SR_SIM_NQ], sr_error *err)
{
    sr_vehicle *v = sr_vehicle_copy(c->base);
    if (!v)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "vehicle copy");
    sr_status s = SR_OK;
    for (size_t j = 0; j < c->fs->k && !s; j++)
        s = sr_vehicle_set(v, c->fs->f[j].path, natural[j], err);
    sr_sim_config cfg;
    sr_sim_config_init(&cfg);
    sr_sim *sim = NULL;
    double y[SR_SIM_NY];
    if (!s)
        s = sr_sim_new(v, &cfg, &sim, err);
    if (!s)
        s = sr_sim_equilibrium(sim, 0.0, 0.0, y, err);
    sr_sim_free(sim);
    if (s) {
        sr_vehicle_free(v);
        return s;
    }
    memcpy(q, y, SR_SIM_NQ * sizeof(double));
    *vout = v;
    return SR_OK;
}

size_t sr_doe_sim_stops(const sr_doe_simctx *c, const double *natural, char *names, size_t len)
{
    sr_vehicle *v = NULL;
    double q[SR_SIM_NQ];
    sr_error e;
    if (point_at_rest(c, natural, &v, q, &e)) {
        if (names && len)
            snprintf(names, len, "no equilibrium: %s", e.what);
        return (size_t)-1;
    }
    size_t n = sr_vehicle_stops_engaged(v, q, names, len);
    sr_vehicle_free(v);
    return n;
}

bool sr_doe_sim_feasible(void *ctx, const double *natural, char *why, size_t len)
{
    const sr_doe_simctx *c = ctx;
    for (size_t j = 0; j < c->fs->k; j++) {
        const char *p = c->fs->f[j].path;
        size_t lp = strlen(p);
        bool scale = lp > 6 && !strcmp(p + lp - 6, ".scale");
        if (scale && (natural[j] < SR_DOE_SCALE_MIN || natural[j] > SR_DOE_SCALE_MAX)) {
            snprintf(why, len, "%s = %.4g outside its physical limits %.2g..%.2g", c->fs->f[j].name,
                     natural[j], SR_DOE_SCALE_MIN, SR_DOE_SCALE_MAX);
            return false;
        }
    }
    char names[160];
    size_t n = sr_doe_sim_stops(c, natural, names, sizeof names);
    if (n == (size_t)-1) {
        snprintf(why, len, "%s", names);
        return false;
    }
    if (n > 0) {
        /* the seat bottoming zone is one of the stops (clearance.c) */
        snprintf(why, len, "engaged at rest: %s", names);
        return false;
    }
    return true;
}
