/* forces.c — the generalised forces Q(t, q, qdot) of every force element
 * (MODEL.md "Force elements"; docs/sim/model.md §3 has each law and its seed
 * reference) and the potential energy of the conservative ones. */
#include <math.h>
#include <string.h>
#include "sim_internal.h" /* before bracket_hint.h: complex.h defines I */
#include "bracket_hint.h"
#include "track.h"

/* ---- ground (profile + motion hook) ----
 * Natural cubic spline through the profile points: C2, so contact forces
 * (which use the slope through dg/dt) stay smooth across the profile nodes
 * and the adaptive stepper is not hit by a kink at every node under every
 * contact point. Per interval z = a + b u + c u^2 + d u^3, u in [0, 1).
 * Inline here for the contact loop (every point, every RHS call). */
typedef struct ground_spline {
    const double *spl, *z;
    double x0, inv_h;
    size_t n;
} ground_spline;

static inline double spline_at(const ground_spline *g, double x, double *zx)
{
    double u = (x - g->x0) * g->inv_h;
    *zx = 0.0;
    if (u <= 0)
        return g->z[0];
    if (u >= (double)(g->n - 1))
        return g->z[g->n - 1];
    size_t i = (size_t)u;
    if (i > g->n - 2)
        i = g->n - 2;
    double w = u - (double)i;
    const double *c = g->spl + 4 * i;
    *zx = (c[1] + w * (2.0 * c[2] + 3.0 * w * c[3])) * g->inv_h;
    return c[0] + w * (c[1] + w * (c[2] + w * c[3]));
}

/* The profile's spline, or false when the sim has none. */
static inline bool ground_spline_of(const sr_sim *s, ground_spline *g)
{
    const sr_profile *p = s->cfg.ground.profile;
    if (!(p && p->n >= 2 && s->spl))
        return false;
    g->spl = s->spl;
    g->z = p->z;
    g->x0 = p->x0;
    g->inv_h = s->spl_inv_h;
    g->n = p->n;
    return true;
}

static inline double ground_eval(const sr_sim *s, int part, double x, double t, double *dzdx, double *dzdt)
{
    double z = 0.0, zx = 0.0, zt = 0.0;
    ground_spline gs;
    if (ground_spline_of(s, &gs)) {
        z = spline_at(&gs, x, &zx);
        if (s->g_lambda != 1.0) {
            z = s->g_mean + s->g_lambda * (z - s->g_mean);
            zx *= s->g_lambda;
        }
    }
    if (s->cfg.ground.motion) {
        double mx = 0.0, mt = 0.0;
        z += s->cfg.ground.motion(s->cfg.ground.ctx, (sr_ground_part)part, x, t, &mx, &mt);
        zx += mx;
        zt += mt;
    }
    *dzdx = zx;
    *dzdt = zt;
    return z;
}

double sr_ground_eval(const sr_sim *s, int part, double x, double t, double *dzdx, double *dzdt)
{
    return ground_eval(s, part, x, t, dzdx, dzdt);
}

/* ---- drive line (issue 17 item 4) ----
 * The engine cannot turn the axle faster than its speed limit through the
 * CVT's high ratio and the chaincase: a positive (drive) torque falls
 * linearly to zero over the last governor_band of that axle speed and is
 * zero beyond it (the rev limiter cuts the ignition). Braking is untouched.
 * Without it the axle spun to 1411 rad/s with the track in the air. */
static double drive_line_limit(const sr_vparams *p, double tau, double phibd)
{
    if (tau <= 0.0)
        return tau;
    double wmax = sr_axle_speed_max(p), w0 = (1.0 - p->governor_band) * wmax;
    if (phibd <= w0)
        return tau;
    if (phibd >= wmax)
        return 0.0;
    return tau * (wmax - phibd) / (wmax - w0);
}

/* ---- driver input (§3.2.4, §4.3.4, §5.2) ---- */
double sr_drive_torque(sr_sim *s, double t, const sr_kstate *k)
{
    const sr_drive *d = &s->cfg.drive;
    double tau = 0.0;
    double vxl = k->qd[SR_Q_X] * k->cphi - k->qd[SR_Q_Z] * k->sphi;
    switch (d->mode) {
    case SR_DRIVE_NONE:
        tau = 0.0;
        break;
    case SR_DRIVE_SPEED_P:
        tau = d->tau_ff + d->kp * (d->v_target - vxl);
        break;
    case SR_DRIVE_SPEED_PD:
        tau = d->tau_ff + d->kp * (s->X0_pd + d->v_target * t - k->q[SR_Q_X]) +
              d->kd * (d->v_target - k->qd[SR_Q_X]);
        break;
    case SR_DRIVE_TORQUE_TABLE: {
        size_t n = d->table_n;
        if (t <= d->table_t[0]) {
            tau = d->table_tau[0];
        } else if (t >= d->table_t[n - 1]) {
            tau = d->table_tau[n - 1];
        } else {
            size_t lo = sr_bracket_hint(d->table_t, n, t, &s->drive_hint), hi = lo + 1;
            double w = (t - d->table_t[lo]) / (d->table_t[hi] - d->table_t[lo]);
            tau = d->table_tau[lo] + w * (d->table_tau[hi] - d->table_tau[lo]);
        }
        break;
    }
    case SR_DRIVE_TRACK: { /* driver_track.c */
        double xr, vr;
        sr_drive_track_ref_hint(d, t, &xr, &vr, &s->drive_hint);
        tau = d->tau_ff + d->kp * (s->X0_pd + xr - k->q[SR_Q_X]) + d->kd * (vr - k->qd[SR_Q_X]);
        break;
    }
    }
    if (d->mode == SR_DRIVE_SPEED_P || d->mode == SR_DRIVE_SPEED_PD || d->mode == SR_DRIVE_TRACK) {
        if (tau < d->tau_min)
            tau = d->tau_min;
        if (tau > d->tau_max)
            tau = d->tau_max;
    }
    tau = drive_line_limit(&s->v.p, tau, k->qd[SR_Q_PHI_B]);
    /* The brake (§2.4.2: the driver "braked so as to stop as soon as
     * possible", throttle released) is a friction torque on the drive axle:
     * it opposes the axle's rotation relative to the frame and can hold it at
     * rest, but never turns it backwards. The same holds for a negative axle
     * torque of a controller, a torque table or a replayed tau_b (MODEL.md:
     * braking is negative axle torque; the drive train has no reverse): its
     * magnitude acts as friction. Coulomb friction regularised as
     * tanh(phibdot / SR_BRAKE_W_EPS) keeps the RHS smooth through rest, as
     * the slip ratio's v_eps does for the traction (§3.2.3); at ride speeds
     * (150 rad/s at 15 m/s) the factor is 1 to machine precision. */
    double friction = 0.0;
    if (d->brake_torque > 0 && t >= d->brake_on && t < d->brake_off) {
        tau = 0.0;
        friction = d->brake_torque;
    }
    if (tau < 0.0) {
        friction -= tau;
        tau = 0.0;
    }
    if (friction > 0.0)
        tau -= friction * tanh(k->qd[SR_Q_PHI_B] / SR_BRAKE_W_EPS);
    return tau;
}

/* ---- rear suspension geometry (five-bar, Fig. 2.2) ----
 * Rise of a rail point a (rail axes, from the rail CM) relative to the
 * frame, along frame Z, from the design pose:
 *   delta = D_r e_z - a_x sin(phi_r) + a_z (cos(phi_r) - 1).
 * Dp = offset + ratio (delta_rear - delta_front): the rear pivot arm head
 * measures the rail pitch relative to the coupled bounce. */
void sr_rail_geometry(const sr_vehicle *v, const sr_kstate *k, sr_railgeo *g)
{
    double ez = v->d.e_rail[1], Dr = k->q[SR_Q_DR], ph = k->q[SR_Q_PHI_R];
    double c = cos(ph), sn = sin(ph);
    const double *af = v->d.arm_f, *ar = v->d.arm_r;
    g->df = Dr * ez - af[0] * sn + af[1] * (c - 1.0);
    g->dr = Dr * ez - ar[0] * sn + ar[1] * (c - 1.0);
    g->df_Dr = ez;
    g->dr_Dr = ez;
    g->df_phr = -af[0] * c - af[1] * sn;
    g->dr_phr = -ar[0] * c - ar[1] * sn;
    g->dfd = g->df_Dr * k->qd[SR_Q_DR] + g->df_phr * k->qd[SR_Q_PHI_R];
    g->drd = g->dr_Dr * k->qd[SR_Q_DR] + g->dr_phr * k->qd[SR_Q_PHI_R];
    double r = v->p.pivot_ratio;
    g->Dp = v->p.pivot_offset + r * (g->dr - g->df);
    g->Dp_Dr = r * (g->dr_Dr - g->df_Dr);
    g->Dp_phr = r * (g->dr_phr - g->df_phr);
    g->Dpd = r * (g->drd - g->dfd);
}

static double rear_unit_force(const sr_vparams *p, double x, double xd, bool damping)
{
    double F;
    if (x >= 0) {
        F = p->rear_preload + p->rear_scale * p->rear_rate * x;
        if (x > p->rear_travel)
            F += p->rear_bump_k * (x - p->rear_travel);
    } else {
        F = p->rear_preload + p->rear_topout_k * x;
    }
    if (damping)
        F += p->rear_damper_scale * sr_curve_eval(&p->rear_damper, xd);
    return F;
}

static double rear_unit_potential(const sr_vparams *p, double x)
{
    if (x < 0)
        return p->rear_preload * x + 0.5 * p->rear_topout_k * x * x;
    double V = p->rear_preload * x + 0.5 * p->rear_scale * p->rear_rate * x * x;
    if (x > p->rear_travel)
        V += 0.5 * p->rear_bump_k * (x - p->rear_travel) * (x - p->rear_travel);
    return V;
}

/* Rubber stops on Dp at 0 and at its travel (Table 4.1: 48.8 mm). */
/* Rubber stoppers on the rail (§2.2) with a domed face: the stiffness
 * grows linearly from zero at touch to stop.k over stop.onset of
 * penetration, then stays (force k p^2 / 2d, then k (p - d/2)). The modes
 * linearised about a state that just touches a stop then change
 * continuously (issue 17: a linear stop made the pitch mode jump by 37 %
 * for a 6 mm CM shift). */
static double pivot_stop_elastic(const sr_vparams *p, double pen)
{
    double k = p->pivot_stop_k, d = p->pivot_stop_onset;
    if (pen <= 0)
        return 0.0;
    if (pen < d)
        return 0.5 * k * pen * pen / d;
    return k * (pen - 0.5 * d);
}

static double pivot_stop_energy(const sr_vparams *p, double pen)
{
    double k = p->pivot_stop_k, d = p->pivot_stop_onset;
    if (pen <= 0)
        return 0.0;
    if (pen < d)
        return k * pen * pen * pen / (6.0 * d);
    return k * d * d / 6.0 + k * (0.5 * (pen * pen - d * d) - 0.5 * d * (pen - d));
}

static double pivot_stop_force(const sr_vparams *p, double Dp, double Dpd, bool damping)
{
    double pen = 0.0;
    if (Dp < 0)
        pen = Dp;
    else if (Dp > p->pivot_travel)
        pen = Dp - p->pivot_travel;
    if (pen == 0.0)
        return 0.0;
    double F = copysign(pivot_stop_elastic(p, fabs(pen)), pen);
    if (damping)
        F += sr_step_value(fabs(pen), 0.0, 0.0, 1e-3, p->pivot_stop_c) * Dpd;
    /* a stop pushes only out of itself */
    if (pen < 0 && F > 0)
        F = 0;
    if (pen > 0 && F < 0)
        F = 0;
    return F;
}

static double ski_pitch_torque(const sr_vparams *p, double ph, double phd, bool damping)
{
    double T = p->ski_pitch_k * ph;
    if (ph > p->ski_pitch_max)
        T += p->ski_pitch_stop_k * (ph - p->ski_pitch_max);
    if (ph < p->ski_pitch_min)
        T += p->ski_pitch_stop_k * (ph - p->ski_pitch_min);
    if (damping)
        T += p->ski_pitch_c * phd;
    return T;
}

/* Seat (§3.2.1): piecewise-linear stiffness (Fig. 3.2), equivalent viscous
 * damping (eq. 3.1) set in over seat.damper.ramp of compression, no
 * tension: the driver can leave the seat. */
static double seat_force(const sr_vparams *p, double Ds, double Dsd, bool damping)
{
    if (Ds <= 0)
        return 0.0;
    double F = p->seat_spring_scale * sr_curve_eval(&p->seat_spring, Ds);
    if (damping)
        F += sr_step_value(Ds, 0.0, 0.0, p->seat_ramp, p->seat_c * p->seat_damper_scale) * Dsd;
    return F > 0 ? F : 0.0;
}

static void track_forces(sr_sim *s, const sr_kstate *k, double F_lon, double Df, double phibdd,
                         double *Q, sr_forces_out *o)
{
    const sr_vparams *p = &s->v.p;
    const sr_derived *d = &s->v.d;
    sr_ppt pt[4];
    double c[4][2];
    for (int i = 0; i < 4; i++) {
        sr_point_eval_force(k, &d->corner[i], &pt[i]);
        c[i][0] = pt[i].r[0];
        c[i][1] = pt[i].r[1];
    }
    sr_track_geo g;
    if (!sr_track_geometry_forces(c, d->corner_r, &g))
        return;
    /* belt acceleration from eq. 3.4 */
    double a = d->r_eff * phibdd, rho = p->track_density;
    /* increments of the transient tension along the travel direction
     * (eqs. 3.5-3.6 generalised): span and arc inertia, wheel inertia
     * (I a / r^2), and on the bottom span the ground traction and the rail
     * friction acting on the belt. */
    double dT[8];
    dT[0] = 0.0;                                                   /* A->B: the driven arc */
    dT[1] = rho * g.span[0] * a;                                   /* B->C */
    dT[2] = rho * d->corner_r[1] * g.wrap[1] * a;                  /* C->D */
    dT[3] = rho * g.span[1] * a + F_lon + Df + p->railw_inertia * a / (p->railw_r * p->railw_r); /* D->E */
    dT[4] = rho * d->corner_r[2] * g.wrap[2] * a + p->w4_inertia * a / (p->w4_r * p->w4_r);    /* E->F */
    dT[5] = rho * g.span[2] * a;                                   /* F->G */
    dT[6] = rho * d->corner_r[3] * g.wrap[3] * a + p->w5_inertia * a / (p->w5_r * p->w5_r);    /* G->H */
    dT[7] = rho * g.span[3] * a;                                   /* H->A */
    double sum = 0;
    for (int i = 1; i < 8; i++)
        sum += dT[i];
    /* The switch of eq. 3.8: the last pulled belt element (zero transient
     * tension) is B when the belt is pulled towards A (sum > 0: the top span
     * AH is the tight side, forward drive) and A otherwise. Using the sign of
     * the net pull keeps the tensions continuous where it changes; it agrees
     * with eq. 3.8 in the four cases the seed discusses. */
    double T[8];
    if (sum >= 0) {
        T[1] = 0.0;
        for (int i = 2; i < 8; i++)
            T[i] = T[i - 1] + dT[i - 1];
        T[0] = T[7] + dT[7];
    } else {
        T[0] = 0.0;
        T[7] = -dT[7];
        for (int i = 6; i >= 1; i--)
            T[i] = T[i + 1] - dT[i];
    }
    for (int i = 0; i < 8; i++) {
        T[i] += p->track_pretension;
        if (T[i] < 0)
            T[i] = 0; /* a belt does not push */
    }
    /* Each corner is pulled along its two spans (eqs. 3.9-3.13 in vector
     * form): corner 0 by T_A towards H and T_B towards C, etc. */
    for (int i = 0; i < 4; i++) {
        int in = (i + 3) & 3;             /* span entering corner i */
        double Tin = T[2 * i], Tout = T[2 * i + 1];
        double F[2] = {-Tin * g.u[in][0] + Tout * g.u[i][0], -Tin * g.u[in][1] + Tout * g.u[i][1]};
        sr_point_force(&pt[i], F, Q);
    }
    if (o)
        memcpy(o->T, T, sizeof T);
}

/* Gravity on every body, unless the mass-matrix pass adds it. */
static inline void gravity_forces(const sr_sim *s, const sr_kstate *k, double *Q)
{
    const sr_vparams *p = &s->v.p;
    const sr_derived *d = &s->v.d;
    sr_ppt pt;
    for (int b = 0; b < (s->gravity_in_mass ? 0 : SR_NBODY); b++) {
        sr_point_eval_force(k, &d->body[b].at, &pt);
        double F[2] = {0.0, -d->body[b].m * p->gravity};
        sr_point_force(&pt, F, Q);
    }
}

/* Front: two coil-over-shocks on the ski legs and the ski pitch spring with
 * its limiters. Returns the leg travel at the shock (Dl). */
static inline double front_suspension(const sr_vparams *p, const sr_kstate *k, bool damp, double *Q)
{
    double mr = p->front.motion_ratio;
    double Ff = sr_shock_force(&p->front, mr * k->q[SR_Q_DL], mr * k->qd[SR_Q_DL], damp);
    Q[SR_Q_DL] -= 2.0 * mr * Ff;
    Q[SR_Q_PHI_S] -= ski_pitch_torque(p, k->q[SR_Q_PHI_S], k->qd[SR_Q_PHI_S], damp);
    return mr * k->q[SR_Q_DL];
}

/* Rear: centre unit on the front arm, torsion springs + damper on the rear
 * arm, pivot arm stops, each through its travel's derivatives in (Dr, phi_r). */
static inline void rear_suspension(const sr_vparams *p, const sr_railgeo *rg, bool damp, double *Q)
{
    double mc = p->centre.motion_ratio;
    double Fc = sr_shock_force(&p->centre, mc * rg->df, mc * rg->dfd, damp);
    Q[SR_Q_DR] -= mc * Fc * rg->df_Dr;
    Q[SR_Q_PHI_R] -= mc * Fc * rg->df_phr;
    double Fr = rear_unit_force(p, rg->dr, rg->drd, damp);
    Q[SR_Q_DR] -= Fr * rg->dr_Dr;
    Q[SR_Q_PHI_R] -= Fr * rg->dr_phr;
    double Fp = pivot_stop_force(p, rg->Dp, rg->Dpd, damp);
    Q[SR_Q_DR] -= Fp * rg->Dp_Dr;
    Q[SR_Q_PHI_R] -= Fp * rg->Dp_phr;
}

/* Seat, then the limbs: the share of the driver weight not on the seat
 * (§3.2.1). Returns the seat force. */
static inline double seat_forces(const sr_vparams *p, const sr_derived *d, const sr_kstate *k, bool damp, double *Q)
{
    double Fs = seat_force(p, k->q[SR_Q_DS], k->qd[SR_Q_DS], damp);
    Q[SR_Q_DS] -= Fs;
    Q[SR_Q_DS] -= d->limb_k * k->q[SR_Q_DS] + (damp ? p->limb_c * k->qd[SR_Q_DS] : 0.0);
    return Fs;
}

/* The load-cell rig of §4.2: three cells (the two ski cells lumped) held at
 * z = 0, standing in for rigid supports; the ski cell is a block, two points. */
static inline void rig_forces(sr_sim *s, const sr_kstate *k, double *Q)
{
    const sr_derived *d = &s->v.d;
    const sr_pdef *cells[4] = {&d->cell_ski, &d->cell_ski2, &d->cell_front, &d->cell_rear};
    sr_ppt pt;
    for (int i = 0; i < 4; i++) {
        sr_point_eval_force(k, cells[i], &pt);
        double F[2] = {0.0, -s->rig_k * pt.r[1]};
        s->rig_F[i] = F[1];
        sr_point_force(&pt, F, Q);
    }
}

/* Summed normal loads and the deepest penetration of the snow contact. */
typedef struct contact_sum {
    double Fski, Frail, pen_max;
} contact_sum;

/* Snow contact (eq. 3.17) at every contact point, with ski friction. */
static inline void snow_contact(sr_sim *s, double t, const sr_kstate *k, bool damp, bool fric, double *Q,
                                contact_sum *cs)
{
    const sr_vparams *p = &s->v.p;
    const sr_derived *d = &s->v.d;
    double e = p->contact_exp;
    double mu_ski = p->ski_mu + p->rail_c * p->rail_split * sr_powe(fabs(k->qd[SR_Q_X]), p->rail_exp);
    sr_ppt pt;
    memset(&pt, 0, sizeof pt); /* set by the first carrier; the compiler cannot see that */
    /* the profile alone (no homotopy, no motion hook): its spline directly */
    ground_spline gs = {NULL, NULL, 0.0, 0.0, 0};
    bool plain = ground_spline_of(s, &gs) && s->g_lambda == 1.0 && !s->cfg.ground.motion;
    cs->Fski = cs->Frail = cs->pen_max = 0;
    for (size_t i = 0; i < (s->rig ? 0 : d->ncontact); i++) {
        const sr_contact *ct = &d->contact[i];
        /* the gap first: points off the snow stop here; the carrier's part
         * once for the points of a ski or of the rail (contact 0 never
         * shares: vehicle_derive.c) */
        if (!ct->same_carrier)
            sr_point_carrier(k, &ct->at, &pt);
        sr_point_offset(k, &ct->at, &pt);
        double zx, zt = 0.0;
        double zg = plain ? spline_at(&gs, pt.r[0], &zx) : ground_eval(s, ct->part, pt.r[0], t, &zx, &zt);
        double g = zg - pt.r[1];
        if (g <= 0)
            continue;
        if (g > cs->pen_max)
            cs->pen_max = g;
        sr_point_jac(k, &ct->at, &pt);
        double gd = zx * pt.v[0] + zt - pt.v[1];
        double Fn = ct->k * sr_powe(g, e);
        if (damp)
            Fn += sr_step_value(g, 0.0, 0.0, ct->dmax, ct->c) * gd;
        if (Fn <= 0)
            continue; /* IMPACT: the contact never pulls */
        /* force along -grad g = (-z', 1): conservative over a fixed profile */
        double F[2] = {-Fn * zx, Fn};
        if (ct->part == SR_GROUND_SKI) {
            cs->Fski += Fn;
            if (fric) {
                double ft = -mu_ski * Fn * tanh(pt.v[0] / p->fric_v_eps);
                F[0] += ft;
                F[1] += ft * zx;
            }
        } else {
            cs->Frail += Fn;
        }
        sr_point_force(&pt, F, Q);
    }
}

/* The rail feels the belt's friction Df in the belt's direction of motion;
 * then the track model (or, without one, the traction Flon goes straight to
 * the rail bottom). */
static inline void rail_belt_forces(sr_sim *s, const sr_kstate *k, double Flon, double Df, double phibdd, double *Q,
                                    sr_forces_out *o)
{
    const sr_vparams *p = &s->v.p;
    const sr_derived *d = &s->v.d;
    sr_ppt pt;
    double rx[2] = {k->crot[SR_Q_PHI_R], -k->srot[SR_Q_PHI_R]};
    sr_pdef mid = d->body[SR_BODY_RAIL].at;
    mid.c[0] = 0.5 * (p->rail_x_front + p->rail_x_rear) - p->rail_cm_x;
    mid.c[1] = p->front_z - p->front_r - p->track_thickness - p->track_lug - p->rail_cm_z;
    if (!(s->cfg.off & SR_OFF_TRACK)) {
        if (Df != 0.0) {
            sr_point_eval_force(k, &mid, &pt);
            double F[2] = {-Df * rx[0], -Df * rx[1]};
            sr_point_force(&pt, F, Q);
        }
        track_forces(s, k, Flon, Df, phibdd, Q, o);
    } else {
        sr_point_eval_force(k, &mid, &pt);
        double F[2] = {Flon * rx[0], Flon * rx[1]};
        sr_point_force(&pt, F, Q);
        if (o)
            memset(o->T, 0, sizeof o->T);
    }
}

/* Aerodynamic drag, still air. */
static inline void aero_drag(const sr_vparams *p, const sr_derived *d, const sr_kstate *k, double *Q)
{
    sr_ppt pt;
    sr_point_eval_force(k, &d->aero_pt, &pt);
    double F[2] = {-0.5 * p->air_density * p->aero_cda * fabs(pt.v[0]) * pt.v[0], 0.0};
    sr_point_force(&pt, F, Q);
}

void sr_forces(sr_sim *s, double t, const sr_kstate *k, double *Q, sr_forces_out *o)
{
    const sr_vparams *p = &s->v.p;
    const sr_derived *d = &s->v.d;
    unsigned off = s->cfg.off;
    bool damp = !(off & SR_OFF_DAMPING);
    memset(Q, 0, sizeof(double) * SR_SIM_NQ);

    gravity_forces(s, k, Q);
    double Dl = front_suspension(p, k, damp, Q);
    sr_railgeo rg;
    sr_rail_geometry(&s->v, k, &rg);
    rear_suspension(p, &rg, damp, Q);
    double Fs = seat_forces(p, d, k, damp, Q);
    if (s->rig)
        rig_forces(s, k, Q);

    bool fric = !(off & SR_OFF_FRICTION);
    contact_sum cs;
    snow_contact(s, t, k, damp, fric, Q, &cs);

    /* traction (eqs. 3.15-3.16), rail drag (eq. 3.3), drive axle (eq. 3.4, 3.14) */
    double vxl = k->qd[SR_Q_X] * k->cphi - k->qd[SR_Q_Z] * k->sphi;
    double wb = k->qd[SR_Q_PHI_B];
    double slip = sr_slip_ratio(d->r_eff * wb, vxl, p->slip_v_eps);
    if (slip < p->slip_min)
        slip = p->slip_min;
    if (slip > p->slip_max)
        slip = p->slip_max;
    /* traction.scale: the snow condition (sticky, grainy snow, §4.3.1) as a
     * factor on eq. 3.16; 1 is the seed's law. Zero slip stays zero force. */
    double Flon = (off & SR_OFF_TRACTION) ? 0.0 : p->traction_scale * sr_traction_force(slip, cs.Frail);
    double vbelt = wb * p->axle_r;
    double Df = 0.0;
    if (fric)
        Df = (p->rail_mu + p->rail_c * (1.0 - p->rail_split) * sr_powe(fabs(vbelt), p->rail_exp)) * cs.Frail *
             tanh(vbelt / p->fric_v_eps);
    double tau = sr_drive_torque(s, t, k);
    s->last_tau = tau;
    double Tload = Flon * d->r_eff + Df * p->axle_r; /* eq. 3.14 (friction opposing the belt) */
    Q[SR_Q_PHI_B] += tau - Tload;
    double phibdd = (tau - Tload) / d->I_drive;      /* eq. 3.4 */
    rail_belt_forces(s, k, Flon, Df, phibdd, Q, o);

    if (!(off & SR_OFF_AERO))
        aero_drag(p, d, k, Q);

    if (o) {
        o->F_ski = cs.Fski;
        o->F_rail = cs.Frail;
        o->F_lon = Flon;
        o->slip = slip;
        o->F_seat = Fs;
        o->pen_max = cs.pen_max;
        o->tau = tau;
        o->Dcs = p->centre.motion_ratio * rg.df;
        o->Dl = Dl;
        o->Dp = rg.Dp;
    }
}

double sr_potential(const sr_sim *s, const sr_kstate *k)
{
    const sr_vparams *p = &s->v.p;
    const sr_derived *d = &s->v.d;
    double V = 0.0;
    sr_ppt pt;
    for (int b = 0; b < SR_NBODY; b++) {
        sr_point_eval(k, &d->body[b].at, &pt);
        V += d->body[b].m * p->gravity * pt.r[1];
    }
    double mr = p->front.motion_ratio;
    V += 2.0 * sr_shock_potential(&p->front, mr * k->q[SR_Q_DL]);
    double ph = k->q[SR_Q_PHI_S];
    V += 0.5 * p->ski_pitch_k * ph * ph;
    if (ph > p->ski_pitch_max)
        V += 0.5 * p->ski_pitch_stop_k * (ph - p->ski_pitch_max) * (ph - p->ski_pitch_max);
    if (ph < p->ski_pitch_min)
        V += 0.5 * p->ski_pitch_stop_k * (ph - p->ski_pitch_min) * (ph - p->ski_pitch_min);
    sr_railgeo rg;
    sr_rail_geometry(&s->v, k, &rg);
    double mc = p->centre.motion_ratio;
    V += sr_shock_potential(&p->centre, mc * rg.df);
    V += rear_unit_potential(p, rg.dr);
    double pen = rg.Dp < 0 ? rg.Dp : (rg.Dp > p->pivot_travel ? rg.Dp - p->pivot_travel : 0.0);
    V += pivot_stop_energy(p, fabs(pen));
    if (k->q[SR_Q_DS] > 0)
        V += p->seat_spring_scale * sr_curve_integral(&p->seat_spring, k->q[SR_Q_DS]);
    V += 0.5 * d->limb_k * k->q[SR_Q_DS] * k->q[SR_Q_DS];
    double e = p->contact_exp;
    for (size_t i = 0; i < d->ncontact; i++) {
        const sr_contact *ct = &d->contact[i];
        sr_point_eval(k, &ct->at, &pt);
        double zx, zt;
        double g = sr_ground_eval(s, ct->part, pt.r[0], 0.0, &zx, &zt) - pt.r[1];
        if (g > 0)
            V += ct->k * pow(g, e + 1.0) / (e + 1.0);
    }
    if (!(s->cfg.off & SR_OFF_TRACK)) {
        /* pretension: constant tension around a belt of length L(q) */
        double c[4][2];
        for (int i = 0; i < 4; i++) {
            sr_point_eval(k, &d->corner[i], &pt);
            c[i][0] = pt.r[0];
            c[i][1] = pt.r[1];
        }
        sr_track_geo g;
        if (sr_track_geometry(c, d->corner_r, &g))
            V += p->track_pretension * g.length;
    }
    return V;
}
