/* vehicle_derive.c — from the parameter block (reference coordinates: the
 * ski pivot of the design pose is the origin, x forward, z up, everything
 * fully extended) to what the equations use: bodies with CM offsets relative
 * to the frame CM, slider axes, track corners, load cells, contact points. */
#include <math.h>
#include <string.h>
#include "sim_internal.h"
#include "track.h"

static void set_frame_point(sr_pdef *d, double x, double z, const double rf[2])
{
    memset(d, 0, sizeof *d);
    d->p0[0] = x - rf[0];
    d->p0[1] = z - rf[1];
    d->slide = -1;
    d->rot = -1;
}

/* A point of a body that slides along e (coordinate slide) and pitches by
 * coordinate rot about the body reference (x0, z0) (reference coordinates). */
static void set_body_point(sr_pdef *d, double x0, double z0, int slide, const double e[2], int rot,
                           double x, double z, const double rf[2])
{
    memset(d, 0, sizeof *d);
    d->p0[0] = x0 - rf[0];
    d->p0[1] = z0 - rf[1];
    d->slide = slide;
    d->e[0] = e[0];
    d->e[1] = e[1];
    d->rot = rot;
    d->c[0] = x - x0;
    d->c[1] = z - z0;
}

/* n points from a to b, denser at both ends (cosine spacing, §3.3 "non-uniform
 * spacing"), with their tributary lengths. */
static void cosine_points(double a, double b, int n, double *x, double *w)
{
    double m = 0.5 * (a + b), h = 0.5 * (b - a);
    for (int i = 0; i < n; i++)
        x[i] = m - h * cos(M_PI * i / (n - 1));
    for (int i = 0; i < n; i++) {
        double lo = i ? 0.5 * (x[i] - x[i - 1]) : 0.0;
        double hi = i < n - 1 ? 0.5 * (x[i + 1] - x[i]) : 0.0;
        w[i] = lo + hi;
    }
}

static sr_status add_contact(sr_derived *d, const sr_pdef *at, double k, double c, double dmax, int part,
                             sr_error *err)
{
    if (d->ncontact >= SR_CONTACT_MAX)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "more than %d contact points", SR_CONTACT_MAX);
    sr_contact *ct = &d->contact[d->ncontact++];
    ct->at = *at;
    ct->k = k;
    ct->c = c;
    ct->dmax = dmax;
    ct->part = part;
    /* the contact loop computes a carrier's part once for its run of points */
    ct->same_carrier = d->ncontact > 1 && sr_pdef_same_carrier(&d->contact[d->ncontact - 2].at, at);
    return SR_OK;
}

/* Contact points (§3.3) on the ski and the rail, given the frame CM rf in
 * reference coordinates and the track's running-surface offset off. */
static sr_status derive_contacts(const sr_vparams *p, sr_derived *d, const double rf[2], double off,
                                 sr_error *err)
{
    double zb = p->front_z - p->front_r - off;
    /* Contact points (§3.3). Stiffness per point from the static sinkage
     * under the reference load, shared by tributary length; the curved ski
     * tip and the rail's curved front and rear carry extra points that only
     * touch on bumps. */
    double xs_[32], ws_[32], e = p->contact_exp;
    int ns = (int)p->ski_points, nr = (int)p->rail_points;
    cosine_points(p->ski_x_rear, p->ski_x_front, ns, xs_, ws_);
    double Ls = p->ski_x_front - p->ski_x_rear;
    double ks = p->ski_ref_load / pow(p->ski_sinkage, e) / Ls, cs = p->ski_cmax / Ls;
    sr_pdef pt;
    sr_status st;
    for (int i = 0; i < ns; i++) {
        set_body_point(&pt, 0, 0, SR_Q_DL, d->e_leg, SR_Q_PHI_S, xs_[i], p->ski_bottom_z, rf);
        if ((st = add_contact(d, &pt, ks * ws_[i], cs * ws_[i], p->ski_dmax, SR_GROUND_SKI, err)))
            return st;
    }
    double wt = 0.5 * (p->ski_tip_x - p->ski_x_front);
    double tipx[2] = {0.5 * (p->ski_x_front + p->ski_tip_x), p->ski_tip_x};
    double tipz[2] = {p->ski_bottom_z + 0.25 * (p->ski_tip_z - p->ski_bottom_z), p->ski_tip_z};
    for (int i = 0; i < 2; i++) {
        set_body_point(&pt, 0, 0, SR_Q_DL, d->e_leg, SR_Q_PHI_S, tipx[i], tipz[i], rf);
        if ((st = add_contact(d, &pt, ks * wt, cs * wt, p->ski_dmax, SR_GROUND_SKI, err)))
            return st;
    }
    d->nski = d->ncontact;
    cosine_points(p->rail_x_rear, p->rail_x_front, nr, xs_, ws_);
    double Lr = p->rail_x_front - p->rail_x_rear;
    double kr = p->rail_ref_load / pow(p->rail_sinkage, e) / Lr, cr = p->rail_cmax / Lr;
    for (int i = 0; i < nr; i++) {
        set_body_point(&pt, p->rail_cm_x, p->rail_cm_z, SR_Q_DR, d->e_rail, SR_Q_PHI_R, xs_[i], zb, rf);
        if ((st = add_contact(d, &pt, kr * ws_[i], cr * ws_[i], p->rail_dmax, SR_GROUND_RAIL, err)))
            return st;
    }
    /* Curved front (two points at 30 and 60 degrees) and wheel 4 (45 degrees). */
    double Rf = p->front_r + off, R4 = p->w4_r + off;
    double ang[3] = {M_PI / 6, M_PI / 3, M_PI / 4};
    for (int i = 0; i < 3; i++) {
        double x, z, w;
        if (i < 2) {
            x = p->front_x + Rf * sin(ang[i]);
            z = p->front_z - Rf * cos(ang[i]);
            w = Rf * M_PI / 6;
        } else {
            x = p->w4_x - R4 * sin(ang[i]);
            z = p->w4_z - R4 * cos(ang[i]);
            w = R4 * M_PI / 4;
        }
        set_body_point(&pt, p->rail_cm_x, p->rail_cm_z, SR_Q_DR, d->e_rail, SR_Q_PHI_R, x, z, rf);
        if ((st = add_contact(d, &pt, kr * w, cr * w, p->rail_dmax, SR_GROUND_RAIL, err)))
            return st;
    }
    return SR_OK;
}

/* The track polygon's corners (Fig. 3.3), its design length and the
 * equivalent drive inertia of eq. 3.4. */
static sr_status derive_track(const sr_vparams *p, sr_derived *d, const double rf[2], sr_error *err)
{
    /* Track corners (Fig. 3.3): radii of the belt centre line. */
    double th2 = 0.5 * p->track_thickness;
    set_frame_point(&d->corner[0], p->axle_x, p->axle_z, rf);
    set_body_point(&d->corner[1], p->rail_cm_x, p->rail_cm_z, SR_Q_DR, d->e_rail, SR_Q_PHI_R, p->front_x,
                   p->front_z, rf);
    set_body_point(&d->corner[2], p->rail_cm_x, p->rail_cm_z, SR_Q_DR, d->e_rail, SR_Q_PHI_R, p->w4_x,
                   p->w4_z, rf);
    set_frame_point(&d->corner[3], p->w5_x, p->w5_z, rf);
    d->corner_r[0] = p->axle_r + th2;
    d->corner_r[1] = p->front_r + th2;
    d->corner_r[2] = p->w4_r + th2;
    d->corner_r[3] = p->w5_r + th2;
    {
        double c[4][2] = {{p->axle_x, p->axle_z}, {p->front_x, p->front_z}, {p->w4_x, p->w4_z},
                          {p->w5_x, p->w5_z}};
        sr_track_geo tg;
        if (!sr_track_geometry(c, d->corner_r, &tg))
            return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                                "track: the corner wheels overlap (no belt polygon)");
        d->belt_length_design = tg.length;
    }
    d->r_eff = p->axle_r + th2;
    /* eq. 3.4 denominator: axle, belt, wheels 4 and 5, rail wheels */
    d->I_drive = p->axle_inertia + p->track_density * d->r_eff * d->r_eff * p->track_length +
                 p->w4_inertia * pow(p->axle_r / p->w4_r, 2) + p->w5_inertia * pow(p->axle_r / p->w5_r, 2) +
                 p->railw_inertia * pow(p->axle_r / p->railw_r, 2);
    if (d->I_drive <= 0)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "drive inertia (eq. 3.4) must be > 0");

    return SR_OK;
}

sr_status sr_vehicle_derive(sr_vehicle *v, sr_error *err)
{
    const sr_vparams *p = &v->p;
    sr_derived *d = &v->d;
    memset(d, 0, sizeof *d);
    if (p->ski_x_rear >= p->ski_x_front || p->ski_tip_x <= p->ski_x_front)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "ski: need ski.x_rear < ski.x_front < ski.tip_x");
    if (p->rail_x_rear >= p->rail_x_front)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "rail: need rail.x_rear < rail.x_front");

    /* The whole driver rides on D_s: the seat carries seat_fraction of the
     * weight (§3.2.1: 70 %, 576 N at 63.2 mm), the limbs (hands, feet on the
     * frame) the rest through a linear spring sized so that the split holds
     * at the nominal seat curve. */
    double m_drv = p->driver_mass;
    /* The layout figures (total mass, CM position a, sprung inertia) are
     * those of the seed's vehicle with its 83.9 kg test driver (Tables 4.2,
     * 4.5, 5.1): the frame is solved from them with that driver
     * (layout.driver_mass), then the actual driver.mass rides on the seat, so
     * a heavier or lighter rider changes the total mass, its CM and the
     * sprung inertia (issue 17: one parameter for a rider-mass study). */
    double m_ref = p->layout_driver_mass;
    double m_f = p->total_mass - m_ref - p->ski_mass - p->leg_mass - p->rail_mass;
    {
        double Ws = p->seat_fraction * m_drv * p->gravity, lo = 0.0, hi = 1.0;
        if (p->seat_fraction < 1.0) {
            if (!(sr_curve_eval(&p->seat_spring, hi) > Ws))
                return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "seat curve never carries %g N", Ws);
            for (int i = 0; i < 100; i++) {
                double mid = 0.5 * (lo + hi);
                if (sr_curve_eval(&p->seat_spring, mid) < Ws)
                    lo = mid;
                else
                    hi = mid;
            }
            d->limb_k = (1.0 - p->seat_fraction) * m_drv * p->gravity / (0.5 * (lo + hi));
        } else {
            d->limb_k = 0.0;
        }
    }
    if (m_f <= 0)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "frame mass %g kg <= 0: layout.total_mass is smaller than "
                            "layout.driver_mass plus skis, legs and rail", m_f);
    /* Frame CM from the whole-system CM position a (Table 5.1). */
    double sum = -p->a * p->total_mass - m_ref * p->driver_cm_x - p->ski_mass * p->ski_cm_x -
                 p->leg_mass * p->leg_cm_x - p->rail_mass * p->rail_cm_x;
    double rf[2] = {sum / m_f, p->frame_cm_z};
    d->frame_ref[0] = rf[0];
    d->frame_ref[1] = rf[1];
    /* Frame inertia from the sprung (frame + driver) inertia of Table 4.5. */
    double ms = m_f + m_ref;
    double xs = (m_f * rf[0] + m_ref * p->driver_cm_x) / ms;
    double zs = (m_f * rf[1] + m_ref * p->driver_cm_z) / ms;
    double I_f = p->sprung_inertia - p->driver_inertia -
                 m_f * ((rf[0] - xs) * (rf[0] - xs) + (rf[1] - zs) * (rf[1] - zs)) -
                 m_ref * ((p->driver_cm_x - xs) * (p->driver_cm_x - xs) +
                          (p->driver_cm_z - zs) * (p->driver_cm_z - zs));
    if (I_f <= 0)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "frame pitch inertia %g kg m^2 <= 0: layout.sprung_inertia too small for "
                            "the driver position", I_f);

    d->e_leg[0] = -sin(p->leg_axis_angle);
    d->e_leg[1] = cos(p->leg_axis_angle);
    d->e_rail[0] = -sin(p->rail_axis_angle);
    d->e_rail[1] = cos(p->rail_axis_angle);
    const double e_drv[2] = {0.0, -1.0};

    sr_body *b = d->body;
    set_frame_point(&b[SR_BODY_FRAME].at, rf[0], rf[1], rf);
    b[SR_BODY_FRAME].m = m_f;
    b[SR_BODY_FRAME].I = I_f;
    set_body_point(&b[SR_BODY_SKI].at, 0, 0, SR_Q_DL, d->e_leg, SR_Q_PHI_S, p->ski_cm_x, p->ski_cm_z, rf);
    b[SR_BODY_SKI].m = p->ski_mass;
    b[SR_BODY_SKI].I = p->ski_inertia;
    set_body_point(&b[SR_BODY_LEG].at, p->leg_cm_x, p->leg_cm_z, SR_Q_DL, d->e_leg, -1, p->leg_cm_x,
                   p->leg_cm_z, rf);
    b[SR_BODY_LEG].m = p->leg_mass;
    b[SR_BODY_LEG].I = p->leg_inertia;
    set_body_point(&b[SR_BODY_RAIL].at, p->rail_cm_x, p->rail_cm_z, SR_Q_DR, d->e_rail, SR_Q_PHI_R,
                   p->rail_cm_x, p->rail_cm_z, rf);
    b[SR_BODY_RAIL].m = p->rail_mass;
    b[SR_BODY_RAIL].I = p->rail_inertia;
    set_body_point(&b[SR_BODY_DRIVER].at, p->driver_cm_x, p->driver_cm_z, SR_Q_DS, e_drv, -1,
                   p->driver_cm_x, p->driver_cm_z, rf);
    b[SR_BODY_DRIVER].m = m_drv;
    b[SR_BODY_DRIVER].I = p->driver_inertia;

    d->arm_f[0] = p->arm_front_x - p->rail_cm_x;
    d->arm_f[1] = p->arm_front_z - p->rail_cm_z;
    d->arm_r[0] = p->arm_rear_x - p->rail_cm_x;
    d->arm_r[1] = p->arm_rear_z - p->rail_cm_z;

    sr_status ts = derive_track(p, d, rf, err);
    if (ts)
        return ts;
    set_frame_point(&d->seat_pt, p->seat_x, p->seat_z, rf);
    set_frame_point(&d->aero_pt, p->aero_x, p->aero_z, rf);
    /* Track running surface: under the belt and its lugs. */
    double off = p->track_thickness + p->track_lug;
    double zb = p->front_z - p->front_r - off;
    /* the ski stands on a 0.2 m block centred under its pivot (§4.2) */
    set_body_point(&d->cell_ski, 0, 0, SR_Q_DL, d->e_leg, SR_Q_PHI_S, -0.1, p->ski_bottom_z, rf);
    set_body_point(&d->cell_ski2, 0, 0, SR_Q_DL, d->e_leg, SR_Q_PHI_S, 0.1, p->ski_bottom_z, rf);
    set_body_point(&d->cell_front, p->rail_cm_x, p->rail_cm_z, SR_Q_DR, d->e_rail, SR_Q_PHI_R,
                   p->cell_front_x, zb, rf);
    set_body_point(&d->cell_rear, p->rail_cm_x, p->rail_cm_z, SR_Q_DR, d->e_rail, SR_Q_PHI_R,
                   p->cell_rear_x, zb, rf);

    return derive_contacts(p, d, rf, off, err);
}

void sr_vehicle_summarise(const sr_vehicle *v, sr_vehicle_summary *s)
{
    const sr_vparams *p = &v->p;
    const sr_derived *d = &v->d;
    memset(s, 0, sizeof *s);
    double mf = d->body[SR_BODY_FRAME].m, md = d->body[SR_BODY_DRIVER].m;
    double mu = p->ski_mass + p->leg_mass + p->rail_mass;
    s->mass_total = mf + md + mu;
    s->weight_total = s->mass_total * p->gravity;
    /* with the actual driver (equal to layout.a for the layout driver) */
    s->a_system = -(mf * d->frame_ref[0] + md * p->driver_cm_x + p->ski_mass * p->ski_cm_x +
                    p->leg_mass * p->leg_cm_x + p->rail_mass * p->rail_cm_x) / s->mass_total;
    s->mass_sprung = mf + md;
    s->a_sprung = -(mf * d->frame_ref[0] + md * p->driver_cm_x) / s->mass_sprung;
    {
        double xs = -s->a_sprung, zs = (mf * d->frame_ref[1] + md * p->driver_cm_z) / s->mass_sprung;
        s->inertia_sprung = d->body[SR_BODY_FRAME].I + p->driver_inertia +
                            mf * (pow(d->frame_ref[0] - xs, 2) + pow(d->frame_ref[1] - zs, 2)) +
                            md * (pow(p->driver_cm_x - xs, 2) + pow(p->driver_cm_z - zs, 2));
    }
    s->belt_length = d->belt_length_design;
    s->inertia_drive = d->I_drive;
    s->contact_points_ski = d->nski;
    s->contact_points_rail = d->ncontact - d->nski;
}
