/* vehicle_registry.c — every parameter of the vehicle model: its dotted
 * path, SI unit, admissible range and meaning (docs/sim/model.md lists them with
 * their provenance, which lives in the vehicle file). */
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "sim_internal.h"

#define INF HUGE_VAL
#define S(path, field, unit, lo, hi, what) \
    {{path, unit, what, lo, hi, false}, offsetof(sr_vparams, field), SR_PK_SCALAR}
#define N(path, field, lo, hi, what) \
    {{path, "", what, lo, hi, false}, offsetof(sr_vparams, field), SR_PK_COUNT}
#define C(path, field, unit, what) \
    {{path, unit, what, -INF, INF, true}, offsetof(sr_vparams, field), SR_PK_CURVE}
#define SHOCK(pre, f, what)                                                                     \
    S(pre ".motion_ratio", f.motion_ratio, "", 1e-3, 10, what " shock stroke per unit of body travel"), \
    S(pre ".spring.rate", f.rate, "N/m", 0, INF, what " coil rate (one unit)"),                  \
    S(pre ".spring.preload", f.preload, "N", 0, INF, what " coil preload at zero stroke"),       \
    S(pre ".spring.scale", f.scale, "", 0, INF, what " stiffness curve scaling (Table 5.1)"),   \
    S(pre ".gas.pressure", f.gas_pressure, "Pa", 0, INF, what " gas charge pressure"),          \
    S(pre ".gas.rod_area", f.gas_area, "m^2", 0, INF, what " damper rod area"),                 \
    S(pre ".gas.volume", f.gas_volume, "m^3", 1e-9, INF, what " gas volume at zero stroke"),    \
    S(pre ".gas.exponent", f.gas_exponent, "", 1, 2, what " polytropic exponent"),              \
    C(pre ".damper.curve", f.damper, "m/s;N", what " damper force vs stroke speed (+ compression)"), \
    S(pre ".damper.scale", f.damper_scale, "", 0, INF, what " damper curve scaling (Table 5.1)"), \
    S(pre ".travel", f.travel, "m", 1e-3, 1, what " stroke to the bump stop"),                  \
    S(pre ".bump.k", f.bump_k, "N/m", 0, INF, what " bump stop stiffness"),                     \
    S(pre ".topout.k", f.topout_k, "N/m", 0, INF, what " top-out (rebound) stop stiffness"), \
    S(pre ".bump.length", f.bump_length, "m", 0, 0.1, what " rubber bump stop length (solid at travel)"), \
    S(pre ".bump.c", f.bump_c, "N s/m", 0, INF, what " bump stop damping (IMPACT cmax)")

static const sr_preg reg[] = {
    S("env.gravity", gravity, "m/s^2", 0, 100, "gravitational acceleration"),
    S("env.air_density", air_density, "kg/m^3", 0, 10, "air density"),
    S("layout.total_mass", total_mass, "kg", 1, 1e4, "driver + vehicle mass"),
    S("layout.a", a, "m", 0.1, 3, "ski pivot to whole-system CM, horizontal (Table 5.1 a)"),
    S("layout.driver_mass", layout_driver_mass, "kg", 0, 1e3,
      "driver mass behind layout.total_mass, a and sprung_inertia (the seed's test driver)"),
    S("layout.sprung_inertia", sprung_inertia, "kg m^2", 1e-3, 1e4,
      "pitch inertia of frame + driver about their CM (Table 4.5 I)"),
    S("frame.cm_z", frame_cm_z, "m", -2, 2, "frame CM height (reference coordinates)"),
    S("driver.mass", driver_mass, "kg", 0, 1e3, "driver mass"),
    S("driver.seat_fraction", seat_fraction, "", 0.01, 1, "fraction of the driver weight on the seat, the rest on the limbs"),
    S("driver.limb.c", limb_c, "N s/m", 0, INF, "damping of the limbs between torso and frame"),
    S("driver.cm_x", driver_cm_x, "m", -5, 5, "driver torso CM x, seat unloaded"),
    S("driver.cm_z", driver_cm_z, "m", -2, 3, "driver torso CM z, seat unloaded"),
    S("driver.inertia", driver_inertia, "kg m^2", 0, 1e3, "torso pitch inertia about its CM"),
    S("seat.x", seat_x, "m", -5, 5, "seat surface point x (Azs)"),
    S("seat.z", seat_z, "m", -2, 3, "seat surface point z (Azs)"),
    C("seat.spring.curve", seat_spring, "m;N", "seat force vs compression (Fig. 3.2 zones)"),
    S("seat.spring.scale", seat_spring_scale, "", 0, INF, "seat stiffness scaling K_s"),
    S("seat.damper.c", seat_c, "N s/m", 0, INF, "seat equivalent damping (eq. 3.1)"),
    S("seat.damper.scale", seat_damper_scale, "", 0, INF, "seat damping scaling D_s"),
    S("seat.damper.ramp", seat_ramp, "m", 1e-6, 0.1, "compression over which damping sets in"),
    S("ski.mass", ski_mass, "kg", 1e-3, 1e3, "both skis"),
    S("ski.inertia", ski_inertia, "kg m^2", 1e-6, 1e3, "both skis, pitch about their CM"),
    S("ski.cm_x", ski_cm_x, "m", -2, 2, "ski CM from the pivot, x"),
    S("ski.cm_z", ski_cm_z, "m", -2, 2, "ski CM from the pivot, z"),
    S("ski.bottom_z", ski_bottom_z, "m", -1, 0, "ski running surface below the pivot"),
    S("ski.x_rear", ski_x_rear, "m", -2, 0, "rear end of the flat running surface"),
    S("ski.x_front", ski_x_front, "m", 0, 2, "front end of the flat running surface"),
    S("ski.tip_x", ski_tip_x, "m", 0, 3, "ski tip point x"),
    S("ski.tip_z", ski_tip_z, "m", -1, 1, "ski tip point z"),
    N("ski.contact_points", ski_points, 2, 24, "contact points on the flat running surface"),
    S("ski.pitch.k", ski_pitch_k, "N m/rad", 0, INF, "ski pitch centring (rubber) stiffness"),
    S("ski.pitch.c", ski_pitch_c, "N m s/rad", 0, INF, "ski pitch damping"),
    S("ski.pitch.min", ski_pitch_min, "rad", -2, 0, "ski pitch limiter, nose-up"),
    S("ski.pitch.max", ski_pitch_max, "rad", 0, 2, "ski pitch limiter, nose-down"),
    S("ski.pitch.stop_k", ski_pitch_stop_k, "N m/rad", 0, INF, "ski pitch limiter stiffness"),
    S("leg.mass", leg_mass, "kg", 1e-3, 1e3, "both ski legs (spindles, arms share)"),
    S("leg.inertia", leg_inertia, "kg m^2", 0, 1e3, "ski legs, pitch"),
    S("leg.cm_x", leg_cm_x, "m", -2, 2, "ski leg CM x"),
    S("leg.cm_z", leg_cm_z, "m", -2, 2, "ski leg CM z"),
    S("leg.axis_angle", leg_axis_angle, "rad", -1, 1, "ski leg axis, backward tilt from frame Z"),
    SHOCK("front", front, "front"),
    S("rail.mass", rail_mass, "kg", 1e-3, 1e3, "rail, wheels, lower half of the track"),
    S("rail.inertia", rail_inertia, "kg m^2", 1e-6, 1e3, "rail group pitch about its CM"),
    S("rail.cm_x", rail_cm_x, "m", -5, 0, "rail group CM x"),
    S("rail.cm_z", rail_cm_z, "m", -2, 2, "rail group CM z"),
    S("rail.axis_angle", rail_axis_angle, "rad", -1, 1, "rail bounce axis, backward tilt"),
    S("rail.x_front", rail_x_front, "m", -5, 0, "front end of the flat track contact"),
    S("rail.x_rear", rail_x_rear, "m", -6, 0, "rear end of the flat track contact"),
    N("rail.contact_points", rail_points, 2, 32, "contact points on the flat track bottom"),
    S("rail.front_arm.x", arm_front_x, "m", -5, 0, "front arm (centre unit) attachment on the rail, x"),
    S("rail.front_arm.z", arm_front_z, "m", -2, 2, "front arm attachment on the rail, z"),
    S("rail.rear_arm.x", arm_rear_x, "m", -6, 0, "rear arm attachment on the rail, x"),
    S("rail.rear_arm.z", arm_rear_z, "m", -2, 2, "rear arm attachment on the rail, z"),
    S("rail.cell_front.x", cell_front_x, "m", -6, 0, "load cell under the centre front wheels, x (§4.2)"),
    S("rail.cell_rear.x", cell_rear_x, "m", -6, 0, "load cell under the rear pivot arm joint, x (§4.2)"),
    SHOCK("centre", centre, "centre"),
    S("rear.spring.rate", rear_rate, "N/m", 0, INF, "rear torsion springs, rate at the rail"),
    S("rear.spring.preload", rear_preload, "N", 0, INF, "rear torsion springs, preload at the rail"),
    S("rear.spring.scale", rear_scale, "", 0, INF, "rear stiffness scaling K_r (Table 5.1)"),
    C("rear.damper.curve", rear_damper, "m/s;N", "rear damper force vs rail point speed"),
    S("rear.damper.scale", rear_damper_scale, "", 0, INF, "rear damper scaling D_r (Table 5.1)"),
    S("rear.travel", rear_travel, "m", 1e-3, 1, "rear arm point travel to the bump stop"),
    S("rear.bump.k", rear_bump_k, "N/m", 0, INF, "rear bump stop stiffness"),
    S("rear.topout.k", rear_topout_k, "N/m", 0, INF, "rear extension limiter stiffness"),
    S("pivot_arm.ratio", pivot_ratio, "", 1e-3, 10, "Dp per unit of rear-minus-front arm rise"),
    S("pivot_arm.offset", pivot_offset, "m", -1, 1, "Dp in the design pose"),
    S("pivot_arm.travel", pivot_travel, "m", 1e-3, 1, "Dp range between the stops (Table 4.1)"),
    S("pivot_arm.stop.k", pivot_stop_k, "N/m", 0, INF, "pivot arm rubber stop stiffness"),
    S("pivot_arm.stop.c", pivot_stop_c, "N s/m", 0, INF, "pivot arm stop damping"),
    S("pivot_arm.stop.onset", pivot_stop_onset, "m", 0, 0.05,
      "pivot arm stop: penetration over which its stiffness grows from 0 to stop.k"),
    S("track.length", track_length, "m", 0.1, 20, "belt length L (eq. 3.4)"),
    S("track.thickness", track_thickness, "m", 0, 0.2, "belt thickness th (eq. 3.4)"),
    S("track.lug_height", track_lug, "m", 0, 0.2, "lug height below the belt"),
    S("track.density", track_density, "kg/m", 0, 1e3, "belt linear density rho (eq. 3.4)"),
    S("track.pretension", track_pretension, "N", 0, 1e5, "static belt tension T_s (eq. 3.9)"),
    S("track.axle.x", axle_x, "m", -5, 1, "drive axle centre x"),
    S("track.axle.z", axle_z, "m", -2, 2, "drive axle centre z"),
    S("track.axle.radius", axle_r, "m", 1e-3, 1, "drive sprocket radius r_b"),
    S("track.axle.inertia", axle_inertia, "kg m^2", 0, 100, "drive axle inertia I_b"),
    S("track.rail_front.x", front_x, "m", -5, 1, "rail curved front, centre x"),
    S("track.rail_front.z", front_z, "m", -2, 2, "rail curved front, centre z"),
    S("track.rail_front.radius", front_r, "m", 1e-3, 2, "rail curved front radius"),
    S("track.wheel4.x", w4_x, "m", -6, 0, "rear idler (wheel 4, on the rail) centre x"),
    S("track.wheel4.z", w4_z, "m", -2, 2, "wheel 4 centre z"),
    S("track.wheel4.radius", w4_r, "m", 1e-3, 1, "wheel 4 radius r_4"),
    S("track.wheel4.inertia", w4_inertia, "kg m^2", 0, 10, "wheel 4 group inertia I_4"),
    S("track.wheel5.x", w5_x, "m", -6, 0, "upper rear idler (wheel 5, on the frame) x"),
    S("track.wheel5.z", w5_z, "m", -2, 2, "wheel 5 centre z"),
    S("track.wheel5.radius", w5_r, "m", 1e-3, 1, "wheel 5 radius r_5"),
    S("track.wheel5.inertia", w5_inertia, "kg m^2", 0, 10, "wheel 5 group inertia I_5"),
    S("track.rail_wheels.radius", railw_r, "m", 1e-3, 1, "rail centre wheels radius r_rail"),
    S("track.rail_wheels.inertia", railw_inertia, "kg m^2", 0, 10, "rail centre wheels inertia I_rail"),
    S("traction.slip_min", slip_min, "", -1, 0, "slip ratio lower limit (§3.2.3)"),
    S("traction.slip_max", slip_max, "", 0, 100, "slip ratio upper limit (§3.2.3)"),
    S("traction.v_eps", slip_v_eps, "m/s", 1e-6, 10, "speed regularising eq. 3.15 near rest"),
    S("traction.scale", traction_scale, "", 0, 10,
      "multiplies the longitudinal force of eq. 3.16 (snow condition; 1 = the seed's law)"),
    S("drive.engine.max_speed", engine_max_speed, "rad/s", 1, 1e4, "engine speed limit (rev limiter)"),
    S("drive.cvt.high_ratio", cvt_high_ratio, "", 0.1, 10, "CVT ratio in high (engine / driven clutch speed)"),
    S("drive.chaincase.ratio", chaincase_ratio, "", 0.1, 10, "chaincase reduction (driven clutch / drive axle)"),
    S("drive.governor_band", governor_band, "", 1e-3, 1,
      "fraction of the axle speed limit over which the drive torque falls to zero"),
    S("drag.rail.mu", rail_mu, "", 0, 2, "rail Coulomb friction (eq. 3.3)"),
    S("drag.rail.c", rail_c, "", 0, 10, "rail velocity friction coefficient c (eq. 3.3)"),
    S("drag.rail.exponent", rail_exp, "", 0, 5, "rail friction velocity exponent D_exp (eq. 3.3)"),
    S("drag.rail.split", rail_split, "", 0, 1, "fraction of the velocity friction at the skis (eq. 3.3)"),
    S("drag.ski.mu", ski_mu, "", 0, 2, "ski-snow Coulomb friction"),
    S("drag.v_eps", fric_v_eps, "m/s", 1e-6, 10, "sliding speed regularising the friction signs"),
    S("drag.aero.cda", aero_cda, "m^2", 0, 20, "drag area Cd*A"),
    S("drag.aero.x", aero_x, "m", -5, 2, "aerodynamic centre x"),
    S("drag.aero.z", aero_z, "m", -2, 3, "aerodynamic centre z"),
    S("contact.exponent", contact_exp, "", 1, 3, "stiffness exponent e (eq. 3.17)"),
    S("contact.ski.sinkage", ski_sinkage, "m", 1e-5, 0.2, "static sinkage under the skis (§3.3)"),
    S("contact.ski.ref_load", ski_ref_load, "N", 1, 1e5, "load giving that sinkage"),
    S("contact.ski.c_max", ski_cmax, "N s/m", 0, INF, "full contact damping c_max under the skis (eq. 3.17)"),
    S("contact.ski.d_max", ski_dmax, "m", 1e-6, 0.2, "penetration of full damping d_max (eq. 3.17)"),
    S("contact.rail.sinkage", rail_sinkage, "m", 1e-5, 0.2, "static sinkage under the track (§3.3)"),
    S("contact.rail.ref_load", rail_ref_load, "N", 1, 1e5, "load giving that sinkage"),
    S("contact.rail.c_max", rail_cmax, "N s/m", 0, INF, "full contact damping under the track"),
    S("contact.rail.d_max", rail_dmax, "m", 1e-6, 0.2, "penetration of full damping under the track"),
};

size_t sr_preg_count(void) { return sizeof reg / sizeof reg[0]; }

const sr_preg *sr_preg_at(size_t i) { return i < sr_preg_count() ? &reg[i] : NULL; }

int sr_preg_find(const char *path)
{
    for (size_t i = 0; i < sr_preg_count(); i++)
        if (!strcmp(reg[i].info.path, path))
            return (int)i;
    return -1;
}

size_t sr_vehicle_param_count(void) { return sr_preg_count(); }

const sr_param_info *sr_vehicle_param_at(size_t i)
{
    return i < sr_preg_count() ? &reg[i].info : NULL;
}
