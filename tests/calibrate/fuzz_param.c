/* Fuzz target: the --param parser (calibrate/cal_param.c) on the built-in
 * vehicle. Any result but a crash or a sanitizer report is fine; an accepted
 * parameter must have finite bounds lo < hi and a start strictly inside them
 * (the logistic transformation is open at both ends). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/calibrate.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static sr_vehicle *v;
    sr_error err;
    if (!v && sr_vehicle_load_default(&v, &err) != SR_OK)
        abort();
    char text[512];
    if (size >= sizeof text)
        size = sizeof text - 1;
    memcpy(text, data, size);
    text[size] = 0;
    sr_cal_param p;
    if (sr_cal_param_parse(text, v, &p, &err) == SR_OK) {
        if (!isfinite(p.lo) || !isfinite(p.hi) || !(p.lo < p.hi) || !(p.start > p.lo) ||
            !(p.start < p.hi))
            abort();
        double u = sr_cal_to_u(&p, p.start);
        if (!isfinite(u) || fabs(sr_cal_to_x(&p, u) - p.start) > 1e-9 * (p.hi - p.lo) + 1e-12)
            abort();
    }
    return 0;
}
