/* ingest_str.h — the bounded string copy the ingest readers share (private
 * to the library). */
#ifndef SNOWRIDE_INGEST_STR_H
#define SNOWRIDE_INGEST_STR_H

#include <stddef.h>
#include <string.h>

/* Copy src into dst[n], truncated to n - 1 bytes and terminated. No
 * snprintf: its truncation warnings are noise where truncation is meant. */
static inline void copy_str(char *dst, size_t n, const char *src)
{
    size_t len = strlen(src);
    if (len >= n)
        len = n - 1;
    memcpy(dst, src, len);
    dst[len] = 0;
}

#endif
