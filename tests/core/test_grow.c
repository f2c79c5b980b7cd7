/* sr_grow (core/grow.h): checked against the contract written in grow.h —
 * nothing happens while there is room, the first capacity is `first`, each
 * growth doubles, the elements already stored survive every reallocation,
 * and a size that cannot be allocated leaves the array as it was. */
#include <stdint.h>
#include <stdlib.h>
#include "snowride/grow.h"
#include "testlib.h"

int main(void)
{
    double *a = NULL;
    size_t n = 0, cap = 0, growths = 0;
    for (size_t i = 0; i < 1000; i++) {
        size_t before = cap;
        SR_CHECK(sr_grow(&a, &cap, n, sizeof *a, 8), "grow at n = %zu", n);
        if (cap != before) {
            growths++;
            SR_CHECK(cap == (before ? 2 * before : 8), "capacity %zu after %zu", cap, before);
        }
        a[n++] = (double)i;
    }
    SR_CHECK(cap == 1024 && growths == 8, "1000 elements: capacity %zu, %zu growths", cap, growths);
    int same = 1;
    for (size_t i = 0; i < n; i++)
        same &= a[i] == (double)i;
    SR_CHECK(same, "the elements survive the reallocations");
    double *kept = a;
    size_t huge = SIZE_MAX / 4;
    SR_CHECK(!sr_grow(&a, &huge, huge, 16, 8) && a == kept && huge == SIZE_MAX / 4,
             "an impossible size fails and leaves the array and capacity unchanged");
    free(a);
    return sr_test_end();
}
