/* test_sim_brake — braking is friction, never a reverse drive (docs/sim/model.md
 * §3, "drive torque" and "brake"): a brake opposes the drive axle's rotation
 * and can hold it, but cannot turn it backwards, so a braked vehicle on flat
 * snow decelerates, stops and stays stopped (Coulomb friction and the
 * traction's sign: nothing pushes a vehicle at rest on level ground).
 *   1. 600 N m of brake from 15 m/s on flat snow (the behaviour test's
 *      braking case, held for 8 s): it slows down, stops, and for the rest of
 *      the run |Vxl| stays below STOP_V and it never rolls back beyond
 *      ROLLBACK_V; the frame does not creep (Xg still).
 *   2. a negative replayed axle torque (-300 N m from a torque table, as
 *      the pipeline replays a measured tau_b through braking) from 3 m/s:
 *      the same, the negative torque acting as the brake it is. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "snowride/numerics.h"
#include "snowride/sim.h"
#include "testlib.h"
#include "sim_test_util.h"
#include "sim_trail.h"

/* "stopped": the regularised friction (1 rad/s of axle speed, 0.1 m/s of
 * belt) lets the rest state decay smoothly; a few cm/s is a stop. */
#define STOP_V 0.05
/* the limit: a braked vehicle once rolled back to -3 m/s */
#define ROLLBACK_V (-0.2)
/* one second after the stop the remaining motion (the pitch settling on
 * the suspension) is below this, m/s */
#define SETTLED_V 0.005
/* frame creep after the stop, m */
#define CREEP_X 0.02
/* the vehicle must be stopped this long before the end of the run, s */
#define HOLD_S 3.0

static void check_stop(const char *label, const sr_run *r, double t_brake, double v_start, double rate)
{
    const sr_channel *vx = sr_run_find(r, "Vxl"), *xg = sr_run_find(r, "Xg"), *wb = sr_run_find(r, "phi_pb");
    const sr_channel *tb = sr_run_find(r, "tau_b");
    SR_CHECK(vx && xg && wb && tb, "%s: channels Vxl, Xg, phi_pb, tau_b", label);
    if (!vx || !xg || !wb || !tb)
        return;
    size_t n = (size_t)vx->n;
    int64_t ib = (int64_t)llround(t_brake * rate), i1 = ib + (int64_t)rate;
    SR_CHECK(vx->data[i1] < vx->data[ib] - 1.0, "%s: decelerates (Vxl %.2f -> %.2f m/s in 1 s)", label,
             vx->data[ib], vx->data[i1]);
    SR_CHECK(tb->data[ib + 5] < -10.0, "%s: tau_b reads the braking torque (%.1f N m)", label, tb->data[ib + 5]);
    int64_t istop = -1;
    for (int64_t i = ib; i < (int64_t)n; i++)
        if (fabs(vx->data[i]) < STOP_V) {
            istop = i;
            break;
        }
    double t_stop = istop >= 0 ? (double)istop / rate : NAN;
    double t_end = (double)(n - 1) / rate;
    SR_CHECK(istop >= 0 && t_stop <= t_end - HOLD_S, "%s: stopped at %.2f s, %.1f s before the end", label, t_stop,
             t_end - t_stop);
    if (istop < 0)
        return;
    size_t m = n - (size_t)istop;
    double vmin_after = sr_min(vx->data + istop, m), vmax_after = sr_max(vx->data + istop, m);
    double vmin = sr_min(vx->data, n), wmin = sr_min(wb->data + istop, m);
    double creep = xg->data[n - 1] - xg->data[istop];
    size_t is = (size_t)istop + (size_t)rate, ms = n - is;
    double settled = fmax(fabs(sr_min(vx->data + is, ms)), fabs(sr_max(vx->data + is, ms)));
    printf("%s: %.2f -> stop at %.2f s; after it Vxl %.4f .. %.4f m/s, axle %.4f rad/s min, creep %.4f m; "
           "min Vxl over the run %.4f m/s\n",
           label, v_start, t_stop, vmin_after, vmax_after, wmin, creep, vmin);
    SR_CHECK(fabs(vmin_after) < STOP_V && fabs(vmax_after) < STOP_V, "%s: stays stopped (|Vxl| < %.2f m/s)", label,
             STOP_V);
    SR_CHECK(settled < SETTLED_V, "%s: at rest 1 s after the stop (|Vxl| <= %.5f m/s < %.3f)", label, settled,
             SETTLED_V);
    SR_CHECK(vmin > ROLLBACK_V, "%s: never rolls back (min Vxl %.4f > %.1f m/s)", label, vmin, ROLLBACK_V);
    SR_CHECK(fabs(creep) < CREEP_X, "%s: no creep after the stop (%.4f m)", label, creep);
    SR_CHECK(wmin > -1.0, "%s: the axle is not turned backwards (%.4f rad/s)", label, wmin);
}

static sr_run *run(const sr_vehicle *v, sr_sim_config *c, const char *label)
{
    sr_sim *s = NULL;
    sr_error err;
    sr_status st = sr_sim_new(v, c, &s, &err);
    sr_run *r = st == SR_OK ? sr_run_new(label) : NULL;
    sr_sim_stats stats;
    if (r)
        st = sr_sim_run(s, NULL, r, &stats, &err);
    SR_CHECK(st == SR_OK, "%s: run completes (%s)", label, st ? err.what : "ok");
    if (st == SR_OK)
        printf("%s: %.2f s, %.2f m, %llu steps, %llu RHS\n", label, stats.t_end, stats.distance,
               (unsigned long long)stats.steps, (unsigned long long)stats.rhs_evals);
    sr_sim_free(s);
    if (st != SR_OK) {
        sr_run_free(r);
        return NULL;
    }
    return r;
}

int main(void)
{
    sr_error err;
    sr_vehicle *v = sim_test_begin_vehicle("sim_brake", &err);
    if (!v)
        return sr_test_end();
    sr_profile flat;
    sim_trail_mogul(&flat, 60.0, 1e9, 1.0, 0.0);
    const double rate = 100.0;

    /* 1. the brake from 15 m/s */
    sr_sim_config c;
    sim_test_config(&c, &flat, 15.0);
    c.duration = 8.0;
    c.rate = rate;
    c.drive.mode = SR_DRIVE_NONE;
    c.drive.brake_torque = 600.0;
    c.drive.brake_on = 0.3;
    c.drive.brake_off = 100.0;
    sr_run *r = run(v, &c, "brake 600 N m from 15 m/s");
    if (r)
        check_stop("brake", r, 0.3, 15.0, rate);
    sr_run_free(r);

    /* 2. a replayed negative axle torque from 3 m/s */
    static const double tt[2] = {0.0, 0.2}, tq[2] = {0.0, -300.0};
    sim_test_config(&c, &flat, 3.0);
    c.duration = 5.0;
    c.rate = rate;
    sim_test_torque_table(&c, tt, tq, 2);
    r = run(v, &c, "replayed -300 N m from 3 m/s");
    if (r)
        check_stop("negative torque", r, 0.2, 3.0, rate);
    sr_run_free(r);

    sr_profile_free(&flat);
    sr_vehicle_free(v);
    return sr_test_end();
}
