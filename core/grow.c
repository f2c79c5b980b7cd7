/* grow.c — the doubling rule of growing arrays (grow.h). */
#include "snowride/grow.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

bool sr_grow(void *items, size_t *cap, size_t n, size_t elem, size_t first)
{
    if (n < *cap)
        return true;
    size_t ncap = *cap ? 2 * *cap : first;
    if (ncap < n + 1 || ncap > SIZE_MAX / elem)
        return false;
    void *old;
    memcpy(&old, items, sizeof old);
    void *p = realloc(old, ncap * elem);
    if (!p)
        return false;
    memcpy(items, &p, sizeof p);
    *cap = ncap;
    return true;
}
