/* grow.h — room for one more element in a growing array, the one doubling
 * rule every list of the project (run events, SIE blocks, calibration
 * residuals, ...) follows instead of its own copy of the realloc dance. */
#ifndef SNOWRIDE_GROW_H
#define SNOWRIDE_GROW_H

#include <stdbool.h>
#include <stddef.h>

/* items points at the array pointer (T **), which holds n of *cap elements
 * of elem bytes. When n == *cap the capacity doubles (first when it is 0)
 * and the array is reallocated. Returns false when out of memory, the array
 * and *cap unchanged. */
bool sr_grow(void *items, size_t *cap, size_t n, size_t elem, size_t first);

#endif
