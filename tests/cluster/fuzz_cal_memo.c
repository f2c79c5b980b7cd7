/* Fuzz target: the memo file parser of snowride-calibrate's cluster units
 * (calibrate/cal_cluster_memo.c), for a problem of 2 parameters and 2 runs
 * of 3 and 1 residuals with the fingerprint FP below (the corpus files carry
 * it; tests/cluster/corpus/cal_memo/make.py wrote them). Any result but a
 * crash or a sanitizer report is fine; an accepted file must give back, for
 * its first entry, exactly the residuals it holds (read back through the memo). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../../calibrate/cal_cluster.h"

#define FP 0x5eed5eed12345678ULL

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    cal_memo_shape s = {.np = 2, .nruns = 2, .nr = {3, 1}, .fingerprint = FP};
    cal_memo *m = cal_memo_new(2);
    if (!m)
        abort();
    sr_error err;
    if (cal_memo_parse(m, &s, data, size, "fuzz", &err) == SR_OK && size >= 40) {
        /* the first entry, when there is one, is found again */
        uint64_t count;
        memcpy(&count, data + 32, 8);
        if (count > 0) {
            uint32_t run;
            memcpy(&run, data + 40, 4);
            double x[2], r[3], want[3];
            memcpy(x, data + 48, sizeof x);
            memcpy(want, data + 64, s.nr[run] * sizeof(double));
            bool ok;
            /* found, with the first entry's values (a later one with the same key is not kept) */
            if (!cal_memo_find(m, run, x, r, s.nr[run], &ok) ||
                memcmp(r, want, s.nr[run] * sizeof(double)) || ok != (data[44] == 1))
                abort();
        }
    }
    cal_memo_free(m);
    return 0;
}
