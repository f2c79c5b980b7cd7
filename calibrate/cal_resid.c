/* cal_resid.c — the residuals of a calibration, chosen for what each
 * parameter moves (issue 14 item 2; docs/calibrate.md lists them with the
 * seed's sections), each with the noise of its measurement.
 *
 *   static  Dcs Dll Dlr Dp mean on the initial rest      springs + preloads
 *           (§4.2 Tables 4.1-4.2: the static deflections)
 *   mean    the same over the coasting window             (§4.3.2 Table 4.4 "Mean")
 *   launch  the same over the launch                      rates: the drive torque's
 *           load change (§2.5.2, eq. 3.16) moves them by delta F / k
 *   spread  their standard deviations over it             rate vs preload
 *   speed   tau_b(t) (Vxl(t) under the torque replay), medians over speed_dt
 *           from the launch                               rail friction, traction
 *           (§4.3.1: "initial slope" of Vxl, eq. 3.3 drag, eq. 3.16 traction)
 *   axle    phi_pb(t) likewise                            traction (slip, eq. 3.15)
 *   rms     0.3-20 Hz rms of Azl phi_pc Azs dDcs/dt       dampers (Table 4.3 RMS)
 *   band    energies of Azl phi_pc Azs dDcs/dt in 0.5-2, 2-6 Hz
 *                                                         dampers (§4.3.1 Fig. 4.2 PSDs)
 *
 * With relative levels (the default) a spread, rms or band residual is the
 * channel's ln level less the mean ln level of the run's other channels of
 * the group (cal_feature.c): the rebuilt profile's roughness error scales a
 * run's levels alike and cancels.
 *
 * Noise: a window mean's is the channel's scatter on the rest (sensor noise)
 * over the number of samples and its quantisation (a 12-bit logger over the
 * channel's range, Table 2.3; step^2/12, not averaged away: a still signal
 * quantises to the same step in every sample), plus, for means over a moving run, the
 * sampling variance of a mean of a random signal (process_var); a Vxl median's
 * also
 * SPEED_NOISE (the motion rebuild's speed error, which the rest cannot show:
 * the zero-velocity update pins it to zero there); an axle-speed sample's
 * plus one rpm (the timing light's resolution) and, in track mode, that
 * speed error carried to the axle; a statistic over a window
 * of T seconds of a band B Hz wide varies by 1/sqrt(B T) in ln (energy) or
 * half that (rms, std): the chi-square sampling law of a spectral estimate
 * (Bendat & Piersol, Random Data, §8.5). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cal_internal.h"
#include "snowride/grow.h"

#define SPEED_NOISE 0.05        /* m/s */
/* tau_b is the drive axle's torsional strain scaled to a torque (§2.3): the
 * scale is known to a few per cent, and at full throttle the logged torque
 * sits on the engine's limit however the vehicle moves. A relative floor
 * keeps those samples (0.5 N m of scatter on a flat 140 N m) from
 * outweighing everything else: measured on the embedded day's default
 * calibration, the tau_b group was 16529 of chi2 18564 and bent the springs
 * and traction far from the truth (docs/calibrate.md). */
#define TAU_REL 0.05
#define AXLE_RPM 0.10472        /* rad/s: 1 rpm */
#define AXLE_BLIND 1.5708       /* rad/s: the timing light is blind below 15 rpm */
#define LOGGER_BITS 12
#define DEFL_BAND 5.0           /* Hz: bandwidth of the suspension travel */
#define RMS_BAND 19.7           /* Hz: 0.3-20 Hz */
#define MIN_REST 0.5            /* s */
#define TRACK_SETTLE 1.0        /* s */
/* m: a parked vehicle stands on the rebuilt profile, whose error against
 * the ground is 1.4-4.4 mm rms (docs/reconstruct.md); through the stance
 * that moves the static deflections by 0.1-0.45 mm (measured: the truth
 * vehicle of the embedded day on its rebuilt profiles against its own
 * rests). The rest means get this floor so the static group does not
 * outweigh everything the profile cannot show. */
#define STATIC_GROUND 3e-4

static const char *const DEFL[] = {"Dcs", "Dll", "Dlr", "Dp"};
static const char *const DYN[] = {"Azl", "phi_pc", "Azs", "Dcs"};
static const double BANDS[][2] = {{0.5, 2.0}, {2.0, 6.0}};

const char *sr_cal_group_name(sr_cal_group g)
{
    static const char *const names[] = {"static", "mean",  "launch", "spread",
                                        "speed",  "axle", "rms",    "band"};
    return (unsigned)g < SR_CAL_G_COUNT ? names[g] : "?";
}

typedef struct builder {
    sr_cal_problem *c;
    size_t cap;
} builder;

static sr_cal_resid *add(builder *b, size_t run, sr_cal_group g, sr_cal_kind k,
                         const char *ch, double t_lo, double t_hi)
{
    sr_cal_problem *c = b->c;
    if (!sr_grow(&c->res, &b->cap, c->nres, sizeof *c->res, 256))
        return NULL;
    sr_cal_resid *r = &c->res[c->nres++];
    memset(r, 0, sizeof *r);
    r->run = run;
    r->group = g;
    r->kind = k;
    snprintf(r->channel, sizeof r->channel, "%s", ch);
    r->t_lo = t_lo;
    r->t_hi = t_hi;
    return r;
}

/* Scatter on the rest and quantisation step of a field channel. */
static void channel_noise(const sr_cal_run *run, const char *name, double *scatter,
                          double *step)
{
    sr_cal_resid q = {0};
    snprintf(q.channel, sizeof q.channel, "%s", name);
    q.kind = SR_CAL_K_STD;
    q.t_lo = run->t_rest_lo;
    q.t_hi = run->t_rest_hi;
    *scatter = run->t_rest_hi - run->t_rest_lo >= MIN_REST ? sr_cal_feature(&q, run->field) : 0;
    if (!isfinite(*scatter))
        *scatter = 0;
    *step = 0;
    const sr_channel *ch = sr_run_find(run->field, name);
    const cJSON *range = ch && ch->qa ? cJSON_GetObjectItemCaseSensitive(ch->qa, "range") : NULL;
    if (cJSON_IsArray(range) && cJSON_GetArraySize(range) == 2)
        *step = fabs(cJSON_GetArrayItem(range, 1)->valuedouble -
                     cJSON_GetArrayItem(range, 0)->valuedouble) / (double)(1 << LOGGER_BITS);
}

static double samples_in(const sr_cal_run *run, const char *name, double t_lo, double t_hi)
{
    const sr_channel *ch = sr_run_find(run->field, name);
    return ch ? fmax(1.0, (t_hi - t_lo) * ch->rate) : 1.0;
}

/* Sampling variance of a window mean of a band-limited random signal: its
 * variance over 2 B T independent values (Bendat & Piersol §8.2.1), B =
 * DEFL_BAND. The ground under the simulation is the rebuilt profile, another
 * realisation of the trail's roughness at the scale of the vehicle's
 * response, so a window mean can differ by this much with the right vehicle. */
static double process_var(const sr_cal_resid *mean, const sr_run *field, double T)
{
    sr_cal_resid q = *mean;
    q.kind = SR_CAL_K_STD;
    double sd = sr_cal_feature(&q, field);
    return isfinite(sd) ? sd * sd / (2.0 * DEFL_BAND * T) : 0.0;
}

static sr_status missing(const sr_cal_run *run, const char *ch, sr_cal_group g, sr_error *err)
{
    return sr_error_set(err, SR_E_INVALID, run->path, -1, -1,
                        "run %s has no usable %s channel, needed by the '%s' residuals "
                        "(--no-residuals %s does without them)",
                        run->id, ch, sr_cal_group_name(g), sr_cal_group_name(g));
}

/* The window of a deflection group: the rest, the launch (from
 * LAUNCH_SETTLE after it leaves the rest to the coasting window: the drive
 * torque's known load change, eq. 3.16, squats the rear and lifts the
 * skis, so the change of the means from the rest is delta F / k whatever
 * the preload), or the coasting window. False when the run has none. */
#define LAUNCH_SETTLE 1.0
#define MIN_LAUNCH 0.5
static bool defl_window(const sr_cal_run *run, sr_cal_group g, double *lo, double *hi)
{
    *lo = g == SR_CAL_G_STATIC ? run->t_rest_lo
          : g == SR_CAL_G_LAUNCH ? run->t_launch + LAUNCH_SETTLE : run->t_lo;
    *hi = g == SR_CAL_G_STATIC ? run->t_rest_hi : g == SR_CAL_G_LAUNCH ? run->t_lo : run->t_hi;
    return *hi - *lo >= (g == SR_CAL_G_STATIC ? MIN_REST : g == SR_CAL_G_LAUNCH ? MIN_LAUNCH : 0);
}

/* Relative spreads: each deflection's std against the run's others that
 * move (a travel resting on its stop has none), when levels are relative. */
static unsigned spread_peers(const sr_cal_run *run, double t_lo, double t_hi, char peer[4][16])
{
    unsigned n = 0;
    for (size_t i = 0; i < 4; i++) {
        sr_cal_resid q = {.kind = SR_CAL_K_STD, .t_lo = t_lo, .t_hi = t_hi};
        snprintf(q.channel, sizeof q.channel, "%s", DEFL[i]);
        if (sr_cal_feature(&q, run->field) > 0)
            snprintf(peer[n++], 16, "%s", DEFL[i]);
    }
    return n;
}

static sr_status deflections(builder *b, size_t k, sr_error *err)
{
    sr_cal_problem *c = b->c;
    const sr_cal_run *run = &c->runs[k];
    double T = run->t_hi - run->t_lo;
    char peer[4][16];
    unsigned npeer = c->opts.relative_levels ? spread_peers(run, run->t_lo, run->t_hi, peer) : 0;
    for (size_t i = 0; i < 4; i++) {
        double sc, step;
        channel_noise(run, DEFL[i], &sc, &step);
        double noise2 = sc * sc, quant2 = step * step / 12.0;
        for (int g = SR_CAL_G_STATIC; g <= SR_CAL_G_SPREAD; g++) {
            double lo, hi;
            if (c->opts.no_groups[g] || !defl_window(run, (sr_cal_group)g, &lo, &hi))
                continue;
            bool spread = g == SR_CAL_G_SPREAD;
            sr_cal_resid *r = add(b, k, (sr_cal_group)g, spread ? SR_CAL_K_STD : SR_CAL_K_MEAN,
                                  DEFL[i], lo, hi);
            if (!r)
                return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "residuals");
            r->field = sr_cal_feature(r, run->field);
            if (!isfinite(r->field))
                return missing(run, DEFL[i], (sr_cal_group)g, err);
            if (spread && !(r->field > 0)) {
                c->nres--; /* a travel resting on its stop: no spread to compare */
                continue;
            }
            double n = samples_in(run, DEFL[i], lo, hi);
            if (spread) {
                r->sigma = 0.5 / sqrt(DEFL_BAND * T);
                if (npeer > 1) {
                    r->npeer = npeer;
                    memcpy(r->peer, peer, sizeof peer);
                    r->field = sr_cal_feature(r, run->field);
                    r->sigma *= sqrt(1.0 - 1.0 / npeer);
                }
            } else if (g == SR_CAL_G_STATIC) {
                r->sigma = sqrt(noise2 / n + quant2 + STATIC_GROUND * STATIC_GROUND);
            } else {
                r->sigma = sqrt(noise2 / n + quant2 + process_var(r, run->field, hi - lo)) + 1e-7;
            }
            snprintf(r->label, sizeof r->label, "%s %s %s", run->id, DEFL[i],
                     sr_cal_group_name((sr_cal_group)g));
        }
    }
    return SR_OK;
}

/* The track driver follows the motion rebuild's Xg(t), whose speed is in
 * error by SPEED_NOISE (the zero-velocity updates pin it only on the rests):
 * a simulation driven at that speed turns its drive axle faster or slower in
 * proportion, by phi_pb SPEED_NOISE / Vxl. Without it an axle mean at steady
 * speed (1 rpm in 660) outweighed every deflection residual. */
static double axle_drive_error(const sr_cal_run *run, const sr_cal_resid *axle)
{
    sr_cal_resid q = *axle;
    snprintf(q.channel, sizeof q.channel, "Vxl");
    double v = fabs(sr_cal_feature(&q, run->field));
    return v > 1.0 ? SPEED_NOISE * fabs(axle->field) / v : 0.0;
}

static sr_status speeds(builder *b, size_t k, sr_cal_group g, sr_error *err)
{
    sr_cal_problem *c = b->c;
    const sr_cal_run *run = &c->runs[k];
    bool track = c->opts.drive == SR_CAL_DRIVE_TRACK;
    const char *name = g == SR_CAL_G_AXLE ? "phi_pb" : track ? "tau_b" : "Vxl";
    if (!sr_run_find(run->field, name))
        return missing(run, name, g, err);
    double sc, step;
    channel_noise(run, name, &sc, &step);
    double floor = g == SR_CAL_G_AXLE ? AXLE_RPM : track ? 0.0 : SPEED_NOISE;
    double quant2 = step * step / 12.0;
    size_t used = 0;
    /* from TRACK_SETTLE after the launch: the track driver's PD loop (about
     * 1.2 Hz, sim.h) takes that long to take up the reference from rest */
    double t0 = run->t_launch + (track ? TRACK_SETTLE : c->opts.speed_dt);
    for (double t = t0; t + 0.5 * c->opts.speed_dt <= run->t_hi + 1e-9; t += c->opts.speed_dt) {
        /* the median over dt about t: the speed (torque) at t without the
         * axle's spin-ups over single bumps, which the rebuilt profile cannot
         * reproduce. With means, the embedded day's default calibration made
         * the centre spring 2.64 for 2: a stiffer centre unit spins the axle up
         * more over the smoother rebuilt profile (docs/calibrate.md) */
        double h = 0.5 * c->opts.speed_dt;
        sr_cal_resid *r = add(b, k, g, SR_CAL_K_MEDIAN, name, t - h, t + h);
        if (!r)
            return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "residuals");
        r->field = sr_cal_feature(r, run->field);
        if (!isfinite(r->field) || (g == SR_CAL_G_AXLE && fabs(r->field) < AXLE_BLIND)) {
            c->nres--; /* a gap or the blind timing light: no sample */
            continue;
        }
        double n = samples_in(run, name, r->t_lo, r->t_hi);
        double rel = track && g == SR_CAL_G_SPEED ? TAU_REL * r->field
                     : track ? axle_drive_error(run, r) : 0.0;
        r->sigma = sqrt(sc * sc / n + quant2 + floor * floor + rel * rel +
                        process_var(r, run->field, c->opts.speed_dt)) + 1e-9;
        snprintf(r->label, sizeof r->label, "%s %s(%.2f s)", run->id, name, t);
        used++;
    }
    return used ? SR_OK : missing(run, name, g, err);
}

/* The peers of a relative rms or band level: the run's four channels, but
 * for the seat's Azs Azl alone: ln(Azs/Azl)/2, the seat's transmissibility
 * from the frame (the seat cushion and damper under the driver's mass,
 * §2.5.1), which the seat damper moves and the rebuilt profile's errors
 * hardly do. Against the mean of all four, a frame channel the profile gets
 * wrong (phi_pc 3 sigma high, Azl 2 sigma low on S3's jump with the truth
 * vehicle) moved Azs's relative level, and the fit made the seat damper
 * soft to follow it: 0.68 for 1, Azs's Table 4.3 ratio 0.07 off on S3
 * (a Gauss-Newton step from the truth: seat damper -0.20, of it -0.14 from
 * the rms group; with this, +0.02; docs/calibrate.md). */
static unsigned relative_peers(const char *ch, char peer[4][16])
{
    static const char *const ALL[] = {"Azl", "phi_pc", "Azs", "Dcs'"};
    if (!strcmp(ch, "Azs")) {
        snprintf(peer[0], 16, "Azs");
        snprintf(peer[1], 16, "Azl");
        return 2;
    }
    for (unsigned m = 0; m < 4; m++)
        snprintf(peer[m], 16, "%s", ALL[m]);
    return 4;
}

static sr_status dynamics(builder *b, size_t k, sr_cal_group g, sr_error *err)
{
    sr_cal_problem *c = b->c;
    const sr_cal_run *run = &c->runs[k];
    double T = run->t_hi - run->t_lo;
    size_t nb = g == SR_CAL_G_RMS ? 1 : sizeof BANDS / sizeof *BANDS;
    const char *const *chans = DYN;
    const unsigned nch = 4;
    for (size_t i = 0; i < nch; i++) {
        for (size_t j = 0; j < nb; j++) {
            sr_cal_resid *r = add(b, k, g, g == SR_CAL_G_RMS ? SR_CAL_K_RMS : SR_CAL_K_BAND,
                                  chans[i], run->t_lo, run->t_hi);
            if (!r)
                return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "residuals");
            r->deriv = !strcmp(chans[i], "Dcs");
            r->f_lo = g == SR_CAL_G_RMS ? 0.3 : BANDS[j][0];
            r->f_hi = g == SR_CAL_G_RMS ? 20.0 : BANDS[j][1];
            r->field = sr_cal_feature(r, run->field);
            if (!(r->field > 0))
                return missing(run, chans[i], g, err);
            r->sigma = g == SR_CAL_G_RMS ? 0.5 / sqrt(RMS_BAND * T)
                                         : 1.0 / sqrt((r->f_hi - r->f_lo) * T);
            if (c->opts.relative_levels) {
                r->npeer = relative_peers(chans[i], r->peer);
                r->field = sr_cal_feature(r, run->field);
                if (!isfinite(r->field))
                    return missing(run, chans[i], g, err);
                r->sigma *= sqrt(1.0 - 1.0 / r->npeer);
            }
            if (g == SR_CAL_G_RMS)
                snprintf(r->label, sizeof r->label, "%s %s%s rms", run->id, chans[i],
                         r->deriv ? "'" : "");
            else
                snprintf(r->label, sizeof r->label, "%s %s%s %g-%g Hz", run->id, chans[i],
                         r->deriv ? "'" : "", r->f_lo, r->f_hi);
        }
    }
    return SR_OK;
}

sr_status cal_build_residuals(sr_cal_problem *c, sr_error *err)
{
    builder b = {c, 0};
    sr_status st = SR_OK;
    for (size_t k = 0; k < c->nruns && st == SR_OK; k++) {
        c->runs[k].r0 = c->nres;
        st = deflections(&b, k, err);
        for (int g = SR_CAL_G_SPEED; g < SR_CAL_G_COUNT && st == SR_OK; g++)
            if (!c->opts.no_groups[g])
                st = g <= SR_CAL_G_AXLE ? speeds(&b, k, (sr_cal_group)g, err)
                                        : dynamics(&b, k, (sr_cal_group)g, err);
        c->runs[k].nr = c->nres - c->runs[k].r0;
    }
    if (st == SR_OK && c->nres <= c->np)
        st = sr_error_set(err, SR_E_INVALID, c->dir, -1, -1,
                          "%zu residuals for %zu parameters: choose more runs or residuals",
                          c->nres, c->np);
    return st;
}

double cal_weighted(const sr_cal_resid *r, double sim)
{
    bool ln = !r->npeer &&
              (r->kind == SR_CAL_K_STD || r->kind == SR_CAL_K_RMS || r->kind == SR_CAL_K_BAND);
    if (!isfinite(sim) || (ln && !(sim > 0)))
        return SR_CAL_PENALTY;
    double d = ln ? log(sim / r->field) : sim - r->field;
    return d / r->sigma;
}
