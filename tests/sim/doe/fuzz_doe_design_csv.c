/* fuzz_doe_design_csv.c — design.csv parser (doe collect's input): any bytes
 * must give SR_OK or a clean error, never a crash, hang or leak; a parsed
 * design must be self-consistent. */
#include <stdint.h>
#include <stdlib.h>
#include "snowride/doe_io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sr_doe_factors fs;
    sr_doe_design d;
    sr_error e;
    if (sr_doe_design_parse("fuzz", (const char *)data, size, &fs, &d, &e) == SR_OK) {
        if (d.k != fs.k || d.n == 0)
            abort();
        if (d.p > 0) { /* the alias structure of what was read */
            sr_doe_alias al;
            sr_doe_alias_compute(d.k, (size_t)d.p, d.gen, &al, &e);
        }
        sr_doe_design_free(&d);
    }
    return 0;
}
