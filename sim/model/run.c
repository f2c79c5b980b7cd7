/* run.c — time-domain runs: IC analysis (§5.2), adaptive integration with
 * GSL odeiv2 landing on every output time, divergence detection, channels
 * into a run store. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include "snowride/channels.h"
#include "snowride/json.h"
#include "sim_internal.h"

static void state_text(const double *y, char *buf, size_t size)
{
    size_t used = 0;
    for (int i = 0; i < SR_SIM_NQ && used < size; i++)
        used += (size_t)snprintf(buf + used, size - used, "%s%s=%.6g (rate %.6g)", i ? ", " : "",
                                 sr_sim_dof_name(i), y[i], y[SR_SIM_NQ + i]);
}

static sr_status diverged(const double *y, double t, const char *why, sr_error *err)
{
    char st[900];
    state_text(y, st, sizeof st);
    return sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1, "simulation diverged at t = %.6f s: %s; state: %s",
                        t, why, st);
}

/* A run over a distance that cannot finish stops at once with the state
 * (issue 17): the sled flipped (frame pitch beyond 90 degrees: it lies on
 * its side or back and cannot ride on), or stalled (forward speed along the
 * frame below SR_STALL_V for SR_STALL_T of simulated time: stuck against a
 * wall, or sliding back down a slope). *slow is the time the speed was last
 * above SR_STALL_V. */
#define SR_STALL_V 0.2   /* m/s */
#define SR_STALL_T 1.0   /* s */
static sr_status ride_check(const sr_sim_config *cfg, double X0, double t, const double *y, double *slow,
                            sr_error *err)
{
    char st[900];
    double phi = y[SR_Q_PHI_C];
    if (fabs(phi) > 0.5 * M_PI) {
        state_text(y, st, sizeof st);
        return sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1,
                            "sled flipped at t = %.3f s (frame pitch %.0f deg %s), X = %.2f m; state: %s", t,
                            phi * 180.0 / M_PI, phi > 0 ? "nose-down" : "nose-up", y[SR_Q_X], st);
    }
    if (cfg->distance <= 0)
        return SR_OK;
    double vx = y[SR_SIM_V(SR_Q_X)] * cos(phi) - y[SR_SIM_V(SR_Q_Z)] * sin(phi);
    if (vx > SR_STALL_V) {
        *slow = t;
        return SR_OK;
    }
    if (t - *slow < SR_STALL_T)
        return SR_OK;
    state_text(y, st, sizeof st);
    return sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1,
                        "run stalled at t = %.3f s: forward speed %.2f m/s, below %.1f m/s for %.1f s, X = %.2f m "
                        "(%.2f m of %.2f m); state: %s",
                        t, vx, SR_STALL_V, SR_STALL_T, y[SR_Q_X], y[SR_Q_X] - X0, cfg->distance, st);
}

sr_status sr_sim_advance(sr_sim *s, double *t, double t1, double y[SR_SIM_NY], sr_error *err)
{
    double hmax = s->cfg.hmax > 0 ? s->cfg.hmax : 1.0 / s->cfg.rate;
    while (*t < t1) {
        if (s->h > hmax)
            s->h = hmax;
        int st = gsl_odeiv2_evolve_apply(s->evolve, s->control, s->step, &s->sys, t, t1, &s->h, y);
        if (st != GSL_SUCCESS)
            return diverged(y, *t, st == GSL_EBADFUNC ? "non-finite forces or singular mass matrix"
                                                      : gsl_strerror(st), err);
        s->nsteps++;
        if (s->cfg.max_steps && s->nsteps > s->cfg.max_steps)
            return diverged(y, *t, "step limit reached", err);
        for (int i = 0; i < SR_SIM_NY; i++)
            if (!isfinite(y[i]))
                return diverged(y, *t, "non-finite state", err);
    }
    return SR_OK;
}

/* Largest step of a run, s: the samples are interpolated, so only the
 * error control and this cap limit the step. */
#define SR_SIM_RUN_HMAX 0.01

/* one column per output */
enum { NCH_FIXED = 28 };
typedef struct chdef {
    const char *name, *quantity, *unit;
} chdef;
static const chdef chans[NCH_FIXED] = {
    {"Azl", "acceleration", "m/s^2"},   {"Axl", "acceleration", "m/s^2"},
    {"phi_pc", "angular_velocity", "rad/s"}, {"Azs", "acceleration", "m/s^2"},
    {"Azb", "acceleration", "m/s^2"},   {"Dcs", "displacement", "m"},
    {"Dll", "displacement", "m"},       {"Dlr", "displacement", "m"},
    {"Dp", "displacement", "m"},        {"tau_b", "torque", "N m"},
    {"phi_pb", "angular_velocity", "rad/s"}, {"Vxl", "velocity", "m/s"},
    {"Vzl", "velocity", "m/s"},         {"Xg", "displacement", "m"},
    {"Zg", "displacement", "m"},        {"phi_c", "angle", "rad"},
    {"F_ski", "force", "N"},            {"F_rail", "force", "N"},
    {"F_lon", "force", "N"},            {"slip", "ratio", ""},
    {"T_A", "force", "N"}, {"T_B", "force", "N"}, {"T_C", "force", "N"}, {"T_D", "force", "N"},
    {"T_E", "force", "N"}, {"T_F", "force", "N"}, {"T_G", "force", "N"}, {"T_H", "force", "N"},
};
enum { NCH = NCH_FIXED + 2 + SR_SIM_NQ };

static void pack(const sr_sim_outputs *o, const double *y, double *v)
{
    double fx[NCH_FIXED] = {o->Azl, o->Axl, o->phi_pc, o->Azs, o->Azb, o->Dcs, o->Dll, o->Dlr,
                            o->Dp, o->tau_b, o->phi_pb, o->Vxl, o->Vzl, o->Xg, o->Zg, o->phi_c,
                            o->F_ski, o->F_rail, o->F_lon, o->slip, o->T[0], o->T[1], o->T[2],
                            o->T[3], o->T[4], o->T[5], o->T[6], o->T[7]};
    memcpy(v, fx, sizeof fx);
    v[NCH_FIXED] = o->F_seat;
    v[NCH_FIXED + 1] = o->pen_max;
    for (int i = 0; i < SR_SIM_NQ; i++)
        v[NCH_FIXED + 2 + i] = y[i];
}

/* Extent of the vehicle ahead of and behind the ski pivot on the ground. */
static void reach(const sr_sim *s, double *ahead, double *behind)
{
    const sr_vparams *p = &s->v.p;
    *ahead = p->ski_tip_x + 0.2;
    double rear = p->w4_x - p->w4_r - 0.2;
    *behind = -rear;
}

void sr_sim_profile_span(const sr_sim *s, double *x_start, double *max_distance)
{
    const sr_profile *prof = s->cfg.ground.profile;
    double ahead, behind;
    reach(s, &ahead, &behind);
    double xs = s->cfg.x_start;
    if (isnan(xs))
        xs = prof ? prof->x0 + behind : 0.0;
    *x_start = xs;
    *max_distance = prof ? sr_profile_x_end(prof) - ahead - xs : INFINITY;
}

static const char *drive_name(sr_drive_mode m)
{
    switch (m) {
    case SR_DRIVE_SPEED_P: return "speed-p";
    case SR_DRIVE_SPEED_PD: return "speed-pd";
    case SR_DRIVE_TORQUE_TABLE: return "torque-table";
    case SR_DRIVE_TRACK: return "track";
    default: return "none";
    }
}

/* The run's requests must be consistent and the profile must hold the whole
 * vehicle over the whole run: it is never extended (docs/sim/model.md). */
static sr_status check_span(const sr_sim_config *cfg, double x_start, double ahead, double behind, sr_error *err)
{
    const sr_profile *prof = cfg->ground.profile;
    if (cfg->distance < 0 || cfg->duration < 0)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "distance and duration must be >= 0");
    if (cfg->distance == 0 && !(cfg->duration > 0))
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "give a distance or a duration > 0");
    if (cfg->distance > 0 && !(cfg->v0 > 0) && cfg->drive.mode != SR_DRIVE_TORQUE_TABLE)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "a run over a distance needs an initial speed > 0 (got %g m/s)", cfg->v0);
    if (prof && cfg->distance > 0) {
        double x_end = sr_profile_x_end(prof);
        double need = x_start + cfg->distance + ahead;
        if (x_start - behind < prof->x0 - 1e-9 || need > x_end + 1e-9)
            return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                                "profile covers x = %.3f..%.3f m but the run needs %.3f..%.3f m "
                                "(start %.3f m, distance %.3f m, vehicle %.2f m behind and %.2f m "
                                "ahead of the ski pivot)",
                                prof->x0, x_end, x_start - behind, need, x_start, cfg->distance, behind, ahead);
    }
    return SR_OK;
}

/* Cubic Hermite interpolant of the state at ts inside the step (tp, t], from
 * the values and derivatives at both ends: the output rate does not cap the
 * step size, and the interpolant has the order of the stepper's dense output. */
static void hermite_state(double tp, const double *yp, const double *fp, double t, const double *y,
                          const double *f, double ts, double *ys)
{
    double hh = t - tp, u = (ts - tp) / hh, u2 = u * u, u3 = u2 * u;
    double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    for (int i = 0; i < SR_SIM_NY; i++)
        ys[i] = h00 * yp[i] + h10 * hh * fp[i] + h01 * y[i] + h11 * hh * f[i];
}

/* A ski deeper than the modelled snow strip leaves the contact law's range
 * (seed section 3.3): stop the run there rather than extrapolate. */
static sr_status check_penetration(const sr_sim_config *cfg, const sr_sim_outputs *o, const double *ys, double ts,
                                   sr_error *err)
{
    if (!(o->pen_max > cfg->max_penetration))
        return SR_OK;
    char why[128];
    snprintf(why, sizeof why, "penetration %.3f m beyond the %.3f m snow strip", o->pen_max, cfg->max_penetration);
    return diverged(ys, ts, why, err);
}

/* Sample buffers double when full; growing happens outside the RHS. */
static sr_status grow_buffers(double **buf, size_t *cap, sr_error *err)
{
    *cap *= 2;
    for (int c = 0; c < NCH; c++) {
        double *nb = realloc(buf[c], *cap * sizeof(double));
        if (!nb)
            return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
        buf[c] = nb;
    }
    return SR_OK;
}

/* One free adaptive step of the integrator, then the checks that end a run
 * which has left the model's validity (non-finite state, step limit). */
static sr_status take_step(sr_sim *s, double hmax, double *t, double *y, double *f, sr_error *err)
{
    const sr_sim_config *cfg = &s->cfg;
    if (s->h > hmax)
        s->h = hmax;
    int gst = gsl_odeiv2_evolve_apply(s->evolve, s->control, s->step, &s->sys, t, *t + 1e3, &s->h, y);
    if (gst != GSL_SUCCESS)
        return diverged(y, *t, gst == GSL_EBADFUNC ? "non-finite forces or singular mass matrix" : gsl_strerror(gst),
                        err);
    s->nsteps++;
    if (cfg->max_steps && s->nsteps > cfg->max_steps)
        return diverged(y, *t, "step limit reached", err);
    for (int i = 0; i < SR_SIM_NY; i++)
        if (!isfinite(y[i]))
            return diverged(y, *t, "non-finite state", err);
    if (sr_sim_rhs(s, *t, y, f))
        return diverged(y, *t, "non-finite forces or singular mass matrix", err);
    return SR_OK;
}

/* Channel c's name, quantity and unit: the fixed table, then the seat force,
 * the penetration and the coordinates; canonical names take the canonical
 * quantity and unit (docs/formats.md). */
static void channel_meta(int c, char *nm, size_t nmsize, const char **name, const char **q, const char **u)
{
    if (c < NCH_FIXED) {
        *name = chans[c].name;
        *q = chans[c].quantity;
        *u = chans[c].unit;
    } else if (c == NCH_FIXED) {
        *name = "F_seat"; *q = "force"; *u = "N";
    } else if (c == NCH_FIXED + 1) {
        *name = "pen_max"; *q = "displacement"; *u = "m";
    } else {
        int i = c - NCH_FIXED - 2;
        snprintf(nm, nmsize, "q_%s", sr_sim_dof_name(i));
        *name = nm;
        *q = i == SR_Q_PHI_C || i == SR_Q_PHI_S || i == SR_Q_PHI_R || i == SR_Q_PHI_B ? "angle" : "displacement";
        *u = sr_sim_dof_unit(i);
    }
    const sr_canonical *cn = sr_canonical_find(*name);
    if (cn) {
        *q = cn->quantity;
        *u = cn->unit;
    }
}

/* Hand every sample buffer to the run store; an adopted buffer is the
 * store's, so it is cleared here and not freed by the caller. */
static sr_status adopt_channels(sr_run *out, double rate, double **buf, size_t n, sr_error *err)
{
    sr_status st = SR_OK;
    for (int c = 0; c < NCH && !st; c++) {
        const char *name, *q, *u;
        char nm[32];
        channel_meta(c, nm, sizeof nm, &name, &q, &u);
        st = sr_run_adopt_channel(out, name, q, u, rate, 0.0, buf[c], (int64_t)n, NULL, err);
        if (!st)
            buf[c] = NULL;
    }
    return st;
}

/* The run's provenance in run.json's "sim" object, so a run can be repeated. */
static void write_metadata(sr_run *out, const sr_sim *s, double x_start, const sr_sim_stats *stt)
{
    const sr_sim_config *cfg = &s->cfg;
    if (!out->extra)
        out->extra = cJSON_CreateObject();
    if (!out->extra)
        return;
    cJSON *m = cJSON_CreateObject();
    cJSON_AddStringToObject(m, "vehicle", s->v.name);
    cJSON_AddStringToObject(m, "vehicle_file", s->v.file);
    cJSON_AddStringToObject(m, "drive", drive_name(cfg->drive.mode));
    sr_json_add_number(m, "v0", cfg->v0);
    sr_json_add_number(m, "v_target", cfg->drive.v_target);
    sr_json_add_number(m, "x_start", x_start);
    sr_json_add_number(m, "distance", stt->distance);
    sr_json_add_number(m, "duration", stt->t_end);
    cJSON_AddStringToObject(m, "stepper", sr_stepper_name(cfg->stepper));
    sr_json_add_number(m, "rtol", cfg->rtol);
    sr_json_add_number(m, "atol", cfg->atol);
    sr_json_add_number(m, "steps", (double)stt->steps);
    sr_json_add_number(m, "rhs_evals", (double)stt->rhs_evals);
    sr_json_add_number(m, "pen_max", stt->pen_max);
    cJSON_DeleteItemFromObject(out->extra, "sim");
    cJSON_AddItemToObject(out->extra, "sim", m);
}

sr_status sr_sim_run(sr_sim *s, const double *y0, sr_run *out, sr_sim_stats *stats, sr_error *err)
{
    const sr_sim_config *cfg = &s->cfg;
    const sr_profile *prof = cfg->ground.profile;
    double ahead, behind;
    reach(s, &ahead, &behind);
    double x_start = cfg->x_start;
    if (isnan(x_start))
        x_start = prof ? prof->x0 + behind : 0.0;
    sr_status st0 = check_span(cfg, x_start, ahead, behind, err);
    if (st0)
        return st0;
    double y[SR_SIM_NY];
    if (cfg->equilibrium || !y0) {
        sr_status st = sr_sim_equilibrium(s, x_start, cfg->v0, y, err);
        if (st)
            return st;
    } else {
        memcpy(y, y0, sizeof y);
    }
    s->X0_pd = y[SR_Q_X];
    gsl_odeiv2_evolve_reset(s->evolve);
    gsl_odeiv2_step_reset(s->step);
    s->h = cfg->h0 > 0 ? cfg->h0 : 1e-4;
    sr_sim_memo(s, true); /* the step ends' repeated RHS (sim_internal.h) */

    /* sample buffers, grown as needed (outside the RHS) */
    double T_est = cfg->distance > 0 ? 2.0 * cfg->distance / fmax(cfg->v0, 1.0) + 1.0 : cfg->duration;
    size_t cap = (size_t)(T_est * cfg->rate) + 2, n = 0;
    double *buf[NCH];
    for (int c = 0; c < NCH; c++)
        buf[c] = NULL;
    sr_status st = SR_OK;
    double t_last = 0.0, X_last = y[SR_Q_X];
    for (int c = 0; c < NCH && !st; c++)
        if (!(buf[c] = malloc(cap * sizeof(double))))
            st = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
    /* Free adaptive steps; the samples at k/rate are cubic Hermite
     * interpolants of y between the step ends (values and derivatives
     * there), so the output rate does not cap the step size. */
    double t = 0.0, X0 = y[SR_Q_X], dt = 1.0 / cfg->rate;
    double hmax = cfg->hmax > 0 ? cfg->hmax : SR_SIM_RUN_HMAX;
    size_t nmax = cfg->distance > 0 ? SIZE_MAX : (size_t)floor(cfg->duration * cfg->rate + 1e-9) + 1;
    double pen_run = 0.0;
    double f[SR_SIM_NY], yp[SR_SIM_NY], fp[SR_SIM_NY], ys[SR_SIM_NY];
    if (sr_sim_rhs(s, t, y, f))
        st = diverged(y, t, "non-finite forces or singular mass matrix", err);
    double tp = t;
    memcpy(yp, y, sizeof yp);
    memcpy(fp, f, sizeof fp);
    bool done = false;
    double t_fast = 0.0;
    while (!st && !done) {
        /* every sample time inside (tp, t], the first one at t = 0 */
        while (!st && !done) {
            double ts = (double)n * dt;
            if (ts > t + 1e-12 * dt)
                break;
            if (n == 0 || t == tp) {
                memcpy(ys, y, sizeof ys);
            } else {
                hermite_state(tp, yp, fp, t, y, f, ts, ys);
            }
            sr_sim_outputs o;
            if (sr_sim_outputs_at(s, ts, ys, &o)) {
                st = diverged(ys, ts, "non-finite forces or singular mass matrix", err);
                break;
            }
            if ((st = check_penetration(cfg, &o, ys, ts, err)))
                break;
            pen_run = fmax(pen_run, o.pen_max);
            if (n == cap && (st = grow_buffers(buf, &cap, err)))
                break;
            double v[NCH];
            pack(&o, ys, v);
            for (int c = 0; c < NCH; c++)
                buf[c][n] = v[c];
            n++;
            t_last = ts;
            X_last = ys[SR_Q_X];
            if (n >= nmax || (cfg->distance > 0 && ys[SR_Q_X] - X0 >= cfg->distance))
                done = true;
        }
        if (st || done)
            break;
        if (cfg->distance > 0 && t > 10.0 * T_est + 10.0) {
            st = sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1,
                              "run stalled: %.3f of %.3f m after %.1f s", y[SR_Q_X] - X0, cfg->distance, t);
            break;
        }
        /* one adaptive step */
        tp = t;
        memcpy(yp, y, sizeof yp);
        memcpy(fp, f, sizeof fp);
        st = take_step(s, hmax, &t, y, f, err);
        if (!st)
            st = ride_check(cfg, X0, t, y, &t_fast, err);
    }
    sr_sim_memo(s, false);
    s->pen_max_run = fmax(s->pen_max_run, pen_run);
    if (!st)
        st = adopt_channels(out, cfg->rate, buf, n, err);
    for (int c = 0; c < NCH; c++)
        free(buf[c]);
    if (st)
        return st;
    sr_sim_stats stt;
    sr_sim_get_stats(s, &stt);
    stt.samples = n;
    stt.t_end = t_last;
    stt.distance = X_last - X0;
    stt.pen_max = pen_run;
    if (stats)
        *stats = stt;
    write_metadata(out, s, x_start, &stt);
    return SR_OK;
}

sr_status sr_sim_torque_from_run(const sr_run *run, const char *where, double **t, double **tau,
                                 size_t *n, sr_error *err)
{
    *t = *tau = NULL;
    *n = 0;
    const sr_channel *ch = sr_run_find(run, "tau_b");
    if (!ch || !ch->data)
        return sr_error_set(err, SR_E_NOTFOUND, where, -1, -1,
                            "the run has no channel 'tau_b' (drive axle torque) to replay");
    size_t m = (size_t)ch->n, k = 0;
    *t = malloc((m ? m : 1) * sizeof **t);
    *tau = malloc((m ? m : 1) * sizeof **tau);
    if (!*t || !*tau) {
        free(*t);
        free(*tau);
        *t = *tau = NULL;
        return sr_error_set(err, SR_E_NOMEM, where, -1, -1, "out of memory");
    }
    for (size_t i = 0; i < m; i++)
        if (isfinite(ch->data[i])) {
            (*t)[k] = (double)i / ch->rate;
            (*tau)[k++] = ch->data[i];
        }
    if (k == 0) {
        free(*t);
        free(*tau);
        *t = *tau = NULL;
        return sr_error_set(err, SR_E_RANGE, where, -1, -1, "channel 'tau_b' has no finite sample");
    }
    *n = k;
    return SR_OK;
}
