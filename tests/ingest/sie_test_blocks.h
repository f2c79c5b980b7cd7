/* sie_test_blocks.h — hand-built SIE blocks for the ingest tests: the block
 * layout of the spec's section 2.2 (u32 size | u32 group | u32 sync |
 * payload | u32 CRC-32 | u32 size, all big-endian) with a real checksum. */
#ifndef SNOWRIDE_SIE_TEST_BLOCKS_H
#define SNOWRIDE_SIE_TEST_BLOCKS_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "snowride/sie_write.h"

static inline void put_be32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v >> 24);
    p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8);
    p[3] = (unsigned char)v;
}

/* Append one block at buf + at with a real CRC; returns the next offset. */
static inline size_t add_block(unsigned char *buf, size_t at, unsigned group, const void *pay, size_t n)
{
    uint32_t size = (uint32_t)n + 20;
    put_be32(buf + at, size);
    put_be32(buf + at + 4, group);
    put_be32(buf + at + 8, 0x51EDA7A0u);
    if (n) /* pay may be NULL for the empty block that closes a group */
        memcpy(buf + at + 12, pay, n);
    put_be32(buf + at + 12 + n, sr_sie_crc32(0, buf + at, 12 + n));
    put_be32(buf + at + 16 + n, size);
    return at + size;
}

/* Write the n bytes at d to dir/name (a damaged copy for the program to
 * read); returns the path, in a static buffer. */
static inline const char *sie_test_write_bytes(const char *dir, const char *name, const void *d, size_t n)
{
    static char path[700];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    fwrite(d, 1, n, f);
    fclose(f);
    return path;
}

/* A valid file at path through the library's writer: one int16 channel
 * "acc" (g, 100 Hz, scale 1e-3) of 1000 samples sample(i), 200 a block. */
static inline void sie_test_write_acc(const char *path, bool force, double (*sample)(int i))
{
    sr_sie_writer_options o = sr_sie_writer_options_default();
    o.block_samples = 200;
    sr_sie_writer *w;
    sr_error err;
    sr_sie_writer_open(path, force, &o, &w, &err);
    sr_sie_channel_spec s = sr_sie_channel_spec_default();
    s.name = "acc";
    s.units = "g";
    s.rate = 100;
    s.type = SR_SIE_INT16;
    s.scale = 1e-3;
    int ch;
    sr_sie_writer_add_channel(w, &s, &ch, &err);
    for (int i = 0; i < 1000; i++) {
        double v = sample(i);
        sr_sie_writer_append(w, ch, &v, 1, &err);
    }
    sr_sie_writer_close(w, &err);
}

#endif
