/* modal.h — the chapter-4 checks of the seed as library calls: the linear
 * 2-DOF pitch-bounce model (§4.3.3, eq. 4.1, Tables 4.5, 4.6, 4.8), the
 * impulse FRF procedure (§4.3.3, eq. 4.2, Figs 4.12-4.14) and the sine-sweep
 * transmissibility (§4.3.4, eq. 4.3, Fig. 4.15), written once against a
 * "system" (anything that can be shaken from below and report its frame
 * motion) so the same procedure runs on the 2-DOF integrator and on the full
 * vehicle model.
 *
 * Sign conventions. Time histories follow MODEL.md: Z up, frame pitch phi_c
 * positive nose-down. Mode shapes are printed as the seed prints them, in the
 * convention of eq. 4.1 (its coupling term a*Kf - (d-a)*Kr means the front
 * contact moves by Z + a*phi, i.e. phi positive nose-up when Z is up), so
 * shape = Z / phi_eq41 = -Z / phi_c. The pitch centre is the point of the
 * frame (x measured ahead of the sprung CM) whose vertical motion vanishes in
 * the mode: x = -shape. */
#ifndef SNOWRIDE_MODAL_H
#define SNOWRIDE_MODAL_H

#include <complex.h>
#include <stdbool.h>
#include <stddef.h>
#include "snowride/status.h"

/* ------------------------------------------------------------------ */
/* The linear pitch-bounce model of eq. 4.1 (Fig. 4.11).               */

typedef struct sr_pb2_params {
    double kf;   /* N/m    front suspension vertical stiffness at the ground */
    double kr;   /* N/m    rear suspension vertical stiffness at the ground, rail horizontal */
    double d;    /* m      ski pivot to rail centre of pressure ("equivalent wheelbase") */
    double a;    /* m      ski pivot to sprung-mass CM */
    double m;    /* kg     sprung mass */
    double i;    /* kg m^2 sprung-mass pitch inertia at its CM */
    double cf;   /* N s/m  front viscous damping at the ground (0 in eq. 4.1) */
    double cr;   /* N s/m  rear viscous damping at the ground (0 in eq. 4.1) */
} sr_pb2_params;

/* Table 4.5, undamped. */
void sr_pb2_default(sr_pb2_params *p);

/* Named configurations of Table 4.8 applied to the Table 4.5 values:
 *   "original"          Table 4.5 itself
 *   "uncoupled"         a = d*Kr/(Kf+Kr), the static-uncoupling condition
 *                       a*Kf = (d-a)*Kr (the seed's row label "a/d = Kf/Ktot"
 *                       names the ratio measured from the rear; its linear
 *                       frequencies 1.429/1.9413 Hz are those of this a)
 *   "k2ab1"             I = m*a*(d-a), i.e. k^2/(ab) = 1
 *   "uncoupled-k2ab1"   both (a double eigenvalue)
 *   "a125"              a = 1.25 m, I = 75 kg m^2 (k^2/(ab) = 0.511)
 * An unknown name is SR_E_INVALID listing the accepted ones. */
sr_status sr_pb2_config(const char *name, sr_pb2_params *p, sr_error *err);
/* The names above, NULL-terminated, in Table 4.8's order. */
const char *const *sr_pb2_config_names(void);

/* One "key=value" override (keys kf kr d a m i cf cr, SI units; and the
 * derived k2ab=<value>, which sets i = value*m*a*(d-a) from the current
 * values). Unknown key: SR_E_NOTFOUND; malformed text or number:
 * SR_E_INVALID (a usage error); both name the assignment. */
sr_status sr_pb2_set(sr_pb2_params *p, const char *assignment, sr_error *err);

/* Physical admissibility: m, i > 0, 0 < a < d, cf, cr >= 0, and a stiffness
 * matrix that is positive definite (otherwise the model has no static
 * equilibrium: SR_E_RANGE saying so). */
sr_status sr_pb2_check(const sr_pb2_params *p, sr_error *err);

typedef enum {
    SR_SHAPE_FINITE = 0,  /* shape holds Z/phi */
    SR_SHAPE_INFINITE,    /* pure bounce: phi = 0 (uncoupled system) */
    SR_SHAPE_ZERO,        /* pure pitch: Z = 0 (uncoupled system) */
    SR_SHAPE_ANY          /* double eigenvalue: every combination is a mode */
} sr_shape_kind;

typedef struct sr_pb2_mode {
    double omega;         /* rad/s */
    double freq;          /* Hz */
    sr_shape_kind kind;
    double shape;         /* m/rad, eq. 4.1 convention; +-INFINITY / 0 / NaN per kind */
    double pitch_centre;  /* m ahead of the sprung CM (= -shape); NaN when none */
    bool bounce_dominant; /* m Z^2 > I phi^2, i.e. |shape| > k */
} sr_pb2_mode;

typedef struct sr_pb2_modes {
    sr_pb2_mode mode[2];  /* ascending frequency */
    double k2ab;          /* k^2/(a b), k^2 = I/m, b = d - a (§4.3.3: "about 0.61") */
    double coupling;      /* (a Kf - b Kr)/sqrt(K11 K22): 0 when statically uncoupled */
} sr_pb2_modes;

/* Undamped natural modes of eq. 4.1 (closed form of the 2x2 generalised
 * eigenproblem). Relative tolerances below which the system is treated as
 * uncoupled or degenerate: SR_PB2_UNCOUPLED_TOL, SR_PB2_DEGENERATE_TOL. */
#define SR_PB2_UNCOUPLED_TOL 1e-9
#define SR_PB2_DEGENERATE_TOL 1e-9
sr_status sr_pb2_modes_solve(const sr_pb2_params *p, sr_pb2_modes *out, sr_error *err);

/* Steady-state complex response of the (damped) 2-DOF model to a ground
 * motion z_f = Z0 e^{jwt} under the front contact and z_r = rear_sign * Z0
 * e^{jwt} under the rear one: hz = Z/Z0, hphi = phi_c/Z0 (MODEL.md sign). */
void sr_pb2_frf(const sr_pb2_params *p, double freq, double rear_sign, double complex *hz,
                double complex *hphi);

/* ------------------------------------------------------------------ */
/* Ground excitations (applied under the ski and under the rail).      */

typedef enum { SR_EXC_NONE = 0, SR_EXC_IMPULSE, SR_EXC_SINE } sr_exc_kind;

typedef struct sr_modal_excitation {
    sr_exc_kind kind;
    double amplitude;   /* m: impulse peak height / sine amplitude */
    double rear_sign;   /* +1 in phase (bounce), -1 out of phase (pitch) */
    double t0;          /* impulse: centre time (s) */
    double width;       /* impulse: total duration (s), 0.001 in §4.3.3 */
    double freq;        /* sine: Hz */
    double ramp;        /* sine: amplitude ramp-in time (s), smooth STEP from 0 to 1 */
} sr_modal_excitation;

/* Ground height, velocity and acceleration under the front (rear = 0) or rear
 * (rear = 1) contact at time t. The impulse is two ADAMS STEP ramps (cubic,
 * C1; REFERENCE.md) up to the peak at t0 and back, the "smoothed, rather than
 * triangular" pulse of §4.3.3. Any output pointer may be NULL. */
void sr_modal_ground(const sr_modal_excitation *e, double t, int rear, double *z, double *zd,
                     double *zdd);
/* Mean ground height under the front contact over [t - dt/2, t + dt/2]:
 * the sampled input of the impulse FRF. The 1 ms pulse is not resolved at
 * the output rate; the box average keeps its area, hence its spectrum below
 * the rate (|sinc(f dt)| > 0.9999 at 5 Hz for dt = 1 ms). */
double sr_modal_ground_sample(const sr_modal_excitation *e, double t, double dt);

/* ------------------------------------------------------------------ */
/* A system to shake.                                                   */

typedef struct sr_modal_trace {
    size_t n;
    const double *t;    /* sample times, increasing (caller-owned) */
    double *zc;         /* frame CM vertical displacement from static equilibrium (m) */
    double *phic;       /* frame pitch from static equilibrium (rad, nose-down +) */
    double *azb;        /* driver buttock vertical acceleration (m/s^2); NULL when the
                           system has no driver */
} sr_modal_trace;

typedef struct sr_modal_system {
    const char *name;
    bool has_driver;    /* azb is produced */
    /* Simulate from static equilibrium under e and fill tr at tr->t. Must be
     * callable from several threads at once with the same ctx. */
    sr_status (*simulate)(void *ctx, const sr_modal_excitation *e, sr_modal_trace *tr,
                          sr_error *err);
    void *ctx;
} sr_modal_system;

/* The 2-DOF model of eq. 4.1 integrated in time (GSL rk8pd, tight tolerances;
 * the step is held below a twentieth of the pulse inside it). params must
 * outlive the system. */
sr_status sr_pb2_system(const sr_pb2_params *p, sr_modal_system *sys, sr_error *err);

/* ------------------------------------------------------------------ */
/* Impulse FRFs (§4.3.3).                                               */

typedef struct sr_impulse_opts {
    double width;       /* s, pulse duration (default 0.001) */
    double t0;          /* s, pulse centre (default 0.1) */
    double duration;    /* s, record length (default 5) */
    double rate;        /* Hz, output rate (default 1000) */
    size_t nfft;        /* zero padding (default 32768) */
    double fmin, fmax;  /* Hz, peak search band (default 0.5 .. 5) */
} sr_impulse_opts;
void sr_impulse_opts_default(sr_impulse_opts *o);
sr_status sr_impulse_opts_check(const sr_impulse_opts *o, sr_error *err);

/* A mode shape beyond 1e4 m/rad puts the pitch centre 10 km away: the FRF
 * ratio then measures numerical noise in H_phi, and the mode is pure
 * bounce (the seed printed 5.82E6 for such a row of Table 4.8). */
#define SR_IMPULSE_SHAPE_INF 1e4

typedef struct sr_impulse_result {
    double amplitude;          /* m */
    double rear_sign;          /* +1 bounce input, -1 pitch input */
    size_t nfreq;
    double *freq;              /* Hz */
    double complex *hz;        /* Z_cm(f)/Z_o(f), eq. 4.2 */
    double complex *hphi;      /* phi_c(f)/Z_o(f) (rad/m, MODEL.md sign) */
    double *zo_amp, *zc_amp, *phi_amp; /* amplitude spectra (Figs 4.12-4.13) */
    double peak_freq;          /* Hz: the dominant peak (|Hz| for bounce input, |Hphi| for pitch) */
    double peak_shape;         /* m/rad at peak_freq from |Hz|/|Hphi| (eq. 4.1 sign) */
    sr_shape_kind peak_kind;   /* SR_SHAPE_INFINITE when |shape| > SR_IMPULSE_SHAPE_INF
                                  (no pitch at the peak: pure bounce), else FINITE */
    double peak_zc;            /* max |Z_c(t)| over the record (m) */
    double peak_phic;          /* max |phi_c(t)| (rad) */
} sr_impulse_result;
void sr_impulse_result_free(sr_impulse_result *r);

/* One run: simulate, window, FFT, divide (eq. 4.2), find the dominant peak
 * in [fmin, fmax] (parabolic vertex through the 3 top bins) and its shape. */
sr_status sr_impulse_run(const sr_modal_system *sys, const sr_impulse_opts *o, double amplitude,
                         double rear_sign, sr_impulse_result *out, sr_error *err);

/* ------------------------------------------------------------------ */
/* Sine-sweep transmissibility (§4.3.4, eq. 4.3).                       */

typedef struct sr_sine_opts {
    double amplitude;   /* m (0.0005 or 0.010 in the seed) */
    double rate;        /* Hz: output rate; every frequency must be <= rate/2 (default 500) */
    double settle;      /* s: minimum time before the measured cycles (default 4) */
    int settle_cycles;  /* minimum whole cycles before measuring (default 1) */
    int cycles;         /* whole cycles measured (default 2) */
    int jobs;           /* threads (default 2) */
} sr_sine_opts;
void sr_sine_opts_default(sr_sine_opts *o);

typedef struct sr_sine_point {
    double freq;        /* Hz */
    double hb;          /* rms(Azb)/rms(AZg); NaN without a driver */
    double hzc;         /* rms(Zc)/rms(Zg) */
    double hphic;       /* rms(phi_c)/rms(Zg) (rad/m) */
    double t_measure;   /* s: start of the measured cycles */
    double wall;        /* s: wall time of this frequency */
} sr_sine_point;

/* Check a frequency list against the options: non-empty, every value finite,
 * > 0 and <= rate/2; amplitude > 0; cycles >= 1. Failures are SR_E_RANGE
 * (bad input, exit 1). */
sr_status sr_sine_check(const double *freqs, size_t nf, const sr_sine_opts *o, sr_error *err);
/* Log-spaced n frequencies from f0 to f1 inclusive. */
void sr_sine_logspace(double f0, double f1, size_t n, double *out);
/* The sweep, frequencies shared among o->jobs threads. out[nf]. */
sr_status sr_sine_sweep(const sr_modal_system *sys, const double *freqs, size_t nf,
                        const sr_sine_opts *o, sr_sine_point *out, sr_error *err);

/* Local maxima of y over the grid x (n points; non-finite skipped), vertex of
 * the parabola through the neighbours in (log x, y). Returns their count,
 * writing up to max of them (frequency, value) into fx, fy. */
size_t sr_modal_local_peaks(const double *x, const double *y, size_t n, double *fx, double *fy,
                            size_t max);

#endif
