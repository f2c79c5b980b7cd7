/* fuzz_modal_args.c — the two small text parsers of the modal commands:
 * the comma-separated number lists (--freqs, --amplitudes) and the 2-DOF
 * "key=value" overrides (--set). Any input must give a status, never a
 * crash, and a successful list must hold finite numbers only. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/modal.h"
#include "snowride/modal_target.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';   /* the parsers take C strings, as argv gives them */
    double *v = NULL;
    size_t n = 0;
    sr_error err;
    if (sr_modal_parse_list("--freqs", text, 1.0, &v, &n, &err) == SR_OK) {
        for (size_t k = 0; k < n; k++)
            if (!isfinite(v[k]))
                abort();
    }
    free(v);
    sr_pb2_params p;
    sr_pb2_default(&p);
    if (sr_pb2_set(&p, text, &err) == SR_OK) {
        sr_pb2_modes m;
        (void)sr_pb2_modes_solve(&p, &m, &err);
    }
    free(text);
    return 0;
}
