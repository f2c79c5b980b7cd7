/* modal_impulse.c — the impulse FRF procedure of seed §4.3.3: from static
 * equilibrium a smoothed ground pulse of 1 ms centred at t = 0.1 s under the
 * ski and the rail, in phase (bounce) or out of phase (pitch); a 5 s record;
 * the response windowed by a Hamming window with amplitude compensation, the
 * input rectangular, both zero padded to 32768 points; |H| = |Y|/|X|
 * (eq. 4.2; the spectral library's sr_frf_impulse does the transform). The
 * dominant peak gives the mode's frequency and the FRF ratio its shape. */
#include "snowride/modal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/frf.h"

void sr_impulse_opts_default(sr_impulse_opts *o)
{
    o->width = 0.001;     /* §4.3.3 "impulsive excitation of 0.001 s duration" */
    o->t0 = 0.1;          /* "centered at t = 0.1 s" */
    o->duration = 5.0;    /* "performed for a 5 s duration" */
    o->rate = 1000.0;     /* output rate: 5001 samples, bins of 0.03 Hz after padding */
    o->nfft = SR_FRF_IMPULSE_NFFT;
    o->fmin = 0.5;
    o->fmax = 5.0;
}

sr_status sr_impulse_opts_check(const sr_impulse_opts *o, sr_error *err)
{
    if (!(o->width > 0) || !(o->t0 > 0.5 * o->width) || !(o->duration > o->t0 + o->width))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "impulse: need width > 0, t0 > width/2 and duration > t0 + width "
                            "(width %g s, t0 %g s, duration %g s)",
                            o->width, o->t0, o->duration);
    if (!(o->rate > 0) || !isfinite(o->rate))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "impulse: rate %g Hz must be > 0",
                            o->rate);
    double n = floor(o->duration * o->rate) + 1;
    if (n < 16 || n > 1e7)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "impulse: %g samples (duration x rate) outside 16 .. 1e7", n);
    if (!(o->fmin > 0) || !(o->fmax > o->fmin) || !(o->fmax <= 0.5 * o->rate))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "impulse: peak band %g .. %g Hz must satisfy 0 < fmin < fmax <= "
                            "rate/2 = %g Hz",
                            o->fmin, o->fmax, 0.5 * o->rate);
    return SR_OK;
}

void sr_impulse_result_free(sr_impulse_result *r)
{
    if (!r)
        return;
    free(r->freq);
    free(r->hz);
    free(r->hphi);
    free(r->zo_amp);
    free(r->zc_amp);
    free(r->phi_amp);
    memset(r, 0, sizeof *r);
}

/* Vertex of the parabola through (k-1, k, k+1) of y, as an offset in bins. */
static double parabola_offset(double ym, double y0, double yp)
{
    double den = ym - 2.0 * y0 + yp;
    if (!(den < 0))
        return 0.0;
    double off = 0.5 * (ym - yp) / den;
    return fmax(-0.5, fmin(0.5, off));
}

static double complex lerp_c(const double complex *h, size_t k, double off)
{
    if (off >= 0)
        return h[k] + off * (h[k + 1] - h[k]);
    return h[k] + (-off) * (h[k - 1] - h[k]);
}

sr_status sr_impulse_run(const sr_modal_system *sys, const sr_impulse_opts *o, double amplitude,
                         double rear_sign, sr_impulse_result *out, sr_error *err)
{
    memset(out, 0, sizeof *out);
    sr_status s = sr_impulse_opts_check(o, err);
    if (s != SR_OK)
        return s;
    if (!(amplitude > 0) || !isfinite(amplitude))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "impulse amplitude %g m must be > 0", amplitude);
    size_t n = (size_t)floor(o->duration * o->rate) + 1;
    double dt = 1.0 / o->rate;
    sr_modal_excitation e = {.kind = SR_EXC_IMPULSE, .amplitude = amplitude,
                             .rear_sign = rear_sign, .t0 = o->t0, .width = o->width};
    double *t = malloc(n * sizeof *t), *zc = malloc(n * sizeof *zc),
           *phi = malloc(n * sizeof *phi), *zo = malloc(n * sizeof *zo);
    sr_frf fz = {0}, fp = {0};
    if (!t || !zc || !phi || !zo) {
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "impulse: %zu samples", n);
        goto done;
    }
    for (size_t k = 0; k < n; k++) {
        t[k] = (double)k * dt;
        zo[k] = sr_modal_ground_sample(&e, t[k], dt);
    }
    sr_modal_trace tr = {.n = n, .t = t, .zc = zc, .phic = phi, .azb = NULL};
    s = sys->simulate(sys->ctx, &e, &tr, err);
    if (s != SR_OK)
        goto done;
    out->peak_zc = 0;
    out->peak_phic = 0;
    for (size_t k = 0; k < n; k++) {
        out->peak_zc = fmax(out->peak_zc, fabs(zc[k]));
        out->peak_phic = fmax(out->peak_phic, fabs(phi[k]));
    }
    sr_frf_impulse_opts fo;
    sr_frf_impulse_opts_default(&fo);
    fo.nfft = o->nfft;
    s = sr_frf_impulse(zo, zc, n, o->rate, &fo, "impulse Z_cm", &fz, err);
    if (s == SR_OK)
        s = sr_frf_impulse(zo, phi, n, o->rate, &fo, "impulse phi_c", &fp, err);
    if (s != SR_OK)
        goto done;
    size_t nf = fz.nfreq;
    out->amplitude = amplitude;
    out->rear_sign = rear_sign;
    out->nfreq = nf;
    out->freq = malloc(nf * sizeof *out->freq);
    out->hz = malloc(nf * sizeof *out->hz);
    out->hphi = malloc(nf * sizeof *out->hphi);
    out->zo_amp = malloc(nf * sizeof *out->zo_amp);
    out->zc_amp = malloc(nf * sizeof *out->zc_amp);
    out->phi_amp = malloc(nf * sizeof *out->phi_amp);
    if (!out->freq || !out->hz || !out->hphi || !out->zo_amp || !out->zc_amp || !out->phi_amp) {
        s = sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "impulse: %zu bins", nf);
        goto done;
    }
    memcpy(out->freq, fz.freq, nf * sizeof *out->freq);
    memcpy(out->hz, fz.h, nf * sizeof *out->hz);
    memcpy(out->hphi, fp.h, nf * sizeof *out->hphi);
    memcpy(out->zo_amp, fz.x_amp, nf * sizeof *out->zo_amp);
    memcpy(out->zc_amp, fz.y_amp, nf * sizeof *out->zc_amp);
    memcpy(out->phi_amp, fp.y_amp, nf * sizeof *out->phi_amp);

    /* The dominant peak: |Hz| under bounce input, |Hphi| under pitch input
     * (Figs 4.12, 4.13), searched in [fmin, fmax]. */
    const double complex *h = rear_sign > 0 ? out->hz : out->hphi;
    size_t best = 0;
    double bestv = -1;
    for (size_t k = 1; k + 1 < nf; k++) {
        if (out->freq[k] < o->fmin || out->freq[k] > o->fmax)
            continue;
        double v = cabs(h[k]);
        if (isfinite(v) && v > bestv) {
            bestv = v;
            best = k;
        }
    }
    if (bestv < 0) {
        s = sr_error_set(err, SR_E_NUMERIC, NULL, -1, -1,
                         "impulse: no finite FRF value in %g .. %g Hz", o->fmin, o->fmax);
        goto done;
    }
    double off = parabola_offset(cabs(h[best - 1]), cabs(h[best]), cabs(h[best + 1]));
    out->peak_freq = out->freq[best] + off * fz.df;
    /* Mode shape from the ratio of the vertical to the pitch FRF at the
     * peak (§4.3.3); its sign from their relative phase, printed in eq.
     * 4.1's convention (shape = -Z/phi_c). */
    double complex hz = lerp_c(out->hz, best, off), hp = lerp_c(out->hphi, best, off);
    double ratio = cabs(hz) / cabs(hp);
    double sgn = creal(hz * conj(hp)) >= 0 ? 1.0 : -1.0;
    out->peak_shape = -sgn * ratio;
    out->peak_kind = fabs(out->peak_shape) > SR_IMPULSE_SHAPE_INF ? SR_SHAPE_INFINITE
                                                                  : SR_SHAPE_FINITE;
done:
    sr_frf_free(&fz);
    sr_frf_free(&fp);
    free(t);
    free(zc);
    free(phi);
    free(zo);
    if (s != SR_OK)
        sr_impulse_result_free(out);
    return s;
}
