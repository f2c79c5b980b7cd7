/* test_doe_response.c — the response of a run: the seed's single-point spike
 * smoothing (section 5.2, Fig. 5.1: "a single numerical spike at 0.088 s and a
 * contact-induced peak at 0.433 s. Only the spikes are eliminated") and the
 * channel metrics (rms of a sine = A/sqrt 2). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe.h"
#include "testlib.h"

#define RATE 500.0   /* Hz, a logger-like rate */
#define N 1000

int main(void)
{
    sr_test_begin("doe_response");
    static double x[N], orig[N];
    for (size_t i = 0; i < N; i++)
        x[i] = 2000.0 * sin(2 * M_PI * 3.0 * (double)i / RATE);
    /* Fig. 5.1: a contact-induced peak (a 30 ms half-sine, 15 samples, of
     * 4x the signal) at 0.433 s and a single-point spike at 0.088 s. */
    size_t c0 = (size_t)(0.433 * RATE);
    for (size_t i = 0; i < 15; i++)
        x[c0 + i] += 8000.0 * sin(M_PI * (double)(i + 1) / 16.0);
    size_t sp = (size_t)(0.088 * RATE);
    memcpy(orig, x, sizeof x);
    x[sp] += 6000.0;
    double want = 0.5 * (x[sp - 1] + x[sp + 1]);
    size_t nsp = sr_doe_smooth_spikes(x, N, SR_DOE_SPIKE_THRESHOLD_DEFAULT);
    SR_CHECK(nsp == 1, "one spike removed (got %zu)", nsp);
    sr_check_close("spike replaced by its neighbours' mean", x[sp], want, 1e-9, "the averaging");
    int changed = 0;
    for (size_t i = 0; i < N; i++)
        changed += i != sp && x[i] != orig[i];
    SR_CHECK(changed == 0, "the contact peak and every other sample untouched (%d changed)",
             changed);

    sr_doe_response r;
    sr_error e;
    SR_CHECK(sr_doe_response_parse("Azb", &r, &e) == SR_OK && r.metric == SR_DOE_RMS &&
                 !strcmp(r.channel, "Azb"),
             "default metric is rms");
    SR_CHECK(sr_doe_response_parse("Dll:peak99", &r, &e) == SR_OK && r.metric == SR_DOE_PEAK99,
             "peak99 parsed");
    SR_CHECK(sr_doe_response_parse("Azb:median", &r, &e) == SR_E_INVALID, "unknown metric refused");
    double s[N], v;
    for (size_t i = 0; i < N; i++)
        s[i] = 3.0 * sin(2 * M_PI * 5.0 * (double)i / RATE); /* 10 whole periods */
    sr_doe_response_parse("Azb:rms", &r, &e);
    sr_doe_metric_value(&r, s, N, &v, &e);
    sr_check_close("rms of a 3 m/s^2 sine over whole periods", v, 3.0 / sqrt(2.0), 1e-12,
                   "A/sqrt(2)");
    s[10] = NAN;
    SR_CHECK(sr_doe_metric_value(&r, s, N, &v, &e) == SR_E_NUMERIC, "a NaN sample is an error");
    return sr_test_end();
}
