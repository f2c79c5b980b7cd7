/* test_time_index.c — damaged SIE time indices (issue 18 item 2) and an
 * absurd sample rate, through the program. The files are the writer's
 * (5 data blocks of 200 int16 samples at 100 Hz), then the u64 index of a
 * block (payload bytes 0-7, the somat:sequential layout of HBM "The SIE
 * Format" 2.2-2.5) is changed and the block's CRC recomputed, so only the
 * index check can catch it. Verified against offsets and sample counts
 * computed here from the block layout:
 *   - one flipped bit (2^26) in the 3rd block: exit 1 naming that block's
 *     offset, no output, in well under the old 26 s / 2 GB; with --salvage
 *     exit 0, 1000 samples, the block's 200 samples NaN as "bad_index";
 *   - a real gap (blocks 4-5 shifted by 100 samples): exit 0, gap of 100;
 *   - a shift beyond the documented 600 s bound: exit 1;
 *   - the last block's index flipped (no neighbour after it): exit 1;
 *   - core:sample_rate 1e308 (UBSan overflow before): exit 1, the reason;
 *   - the file cut exactly at each block boundary before the test's end
 *     (no half block to see; this file has no index and declares no
 *     counts): never silent, exit 1 or a possibly_truncated QA warning. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/fsutil.h"
#include "snowride/json.h"
#include "snowride/sie_write.h"
#include "sie_test_blocks.h"
#include "testlib.h"

static char tmp[512];

typedef struct { size_t off, size; unsigned group; } blk;

static uint32_t be32(const unsigned char *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static size_t data_blocks(const unsigned char *d, size_t n, blk *out, size_t max)
{
    size_t k = 0, off = 0;
    while (off + 20 <= n && k < max) {
        blk b = {off, be32(d + off), be32(d + off + 4)};
        if (b.size < 20)
            break;
        if (b.group == 2 && b.size > 20)
            out[k++] = b;
        off += b.size;
    }
    return k;
}

static double good_sample(int i) { return 0.2 * ((i * 37) % 101) * 0.01 - 0.1; }

static unsigned char *good_file(size_t *n)
{
    char path[700];
    snprintf(path, sizeof path, "%s/good.sie", tmp);
    sie_test_write_acc(path, true, good_sample);
    char *d;
    sr_error err;
    sr_read_file(path, &d, n, &err);
    return (unsigned char *)d;
}

/* add `delta` to the u64 LE index of block b, CRC recomputed */
static void shift_index(unsigned char *d, const blk *b, uint64_t xor_mask, int64_t delta)
{
    unsigned char *p = d + b->off + 12;
    uint64_t v = 0;
    for (int i = 7; i >= 0; i--)
        v = v << 8 | p[i];
    v = (v ^ xor_mask) + (uint64_t)delta;
    for (int i = 0; i < 8; i++)
        p[i] = (unsigned char)(v >> (8 * i));
    size_t n = b->size - 20;
    put_be32(d + b->off + 12 + n, sr_sie_crc32(0, d + b->off, 12 + n));
}

static int convert(const char *input, const char *out, const char *extra, char **msg)
{
    char cmd[2400];
    snprintf(cmd, sizeof cmd, "'%s/snowride-ingest' convert '%s' -o '%s' -q %s",
             sr_test_bin_dir(), input, out, extra ? extra : "");
    return sr_test_run(cmd, msg);
}

static void expect_bad(const char *what, const char *input, long long off, const char *word)
{
    char out[800], place[900];
    snprintf(out, sizeof out, "%s/out_%d", tmp, rand());
    char *o = NULL;
    int rc = convert(input, out, NULL, &o);
    if (off >= 0)
        snprintf(place, sizeof place, "%s:%lld:", input, off);
    else
        snprintf(place, sizeof place, "%s", input);
    SR_CHECK(rc == 1 && o && strstr(o, place) && strstr(o, word) && !sr_path_exists(out),
             "%s: exit 1 (%d), names %s and \"%s\", nothing written — %s", what, rc, place, word,
             o ? o : "");
    free(o);
}

static cJSON *convert_ok(const char *what, const char *input, const char *extra)
{
    char out[800], rj[900];
    snprintf(out, sizeof out, "%s/ok_%d", tmp, rand());
    char *o = NULL;
    int rc = convert(input, out, extra, &o);
    SR_CHECK(rc == 0, "%s: exit 0 (%d: %s)", what, rc, o ? o : "");
    free(o);
    snprintf(rj, sizeof rj, "%s/run.json", out);
    cJSON *j = NULL;
    sr_json_read_file(rj, &j, NULL);
    return j;
}

static double samples_of(const cJSON *run)
{
    return sr_json_number_or(cJSON_GetArrayItem(cJSON_GetObjectItem(run, "channels"), 0),
                             "samples", -1);
}

int main(void)
{
    sr_test_begin("ingest_time_index");
    snprintf(tmp, sizeof tmp, "%s", sr_test_tmpdir());
    size_t n;
    unsigned char *g = good_file(&n), *d = malloc(n);
    blk b[8];
    size_t nb = data_blocks(g, n, b, 8);
    if (!SR_CHECK(nb == 5, "five data blocks (%zu)", nb))
        return sr_test_end();

    memcpy(d, g, n);
    shift_index(d, &b[2], 1ull << 26, 0);
    const char *p = sie_test_write_bytes(tmp, "bitflip.sie", d, n);
    expect_bad("one flipped index bit", p, (long long)b[2].off, "time index");
    cJSON *j = convert_ok("flipped bit with --salvage", p, "--salvage");
    SR_CHECK(samples_of(j) == 1000, "salvage: 1000 samples, not a 67 M fill (%g)", samples_of(j));
    const cJSON *gap = cJSON_GetArrayItem(sr_json_path(j, "extra.ingest.gaps.acc"), 0);
    SR_CHECK(!strcmp(sr_json_string_or(gap, "kind", ""), "bad_index") &&
                 sr_json_number_or(gap, "t_start", -1) == 4.0 &&
                 sr_json_number_or(gap, "samples", -1) == 200,
             "the block's place (4 s, 200 samples) is listed as bad_index");
    SR_CHECK(sr_json_number_or(sr_json_path(j, "extra.ingest.damage"), "skipped", 0) == 1 &&
                 cJSON_GetArraySize(sr_json_path(j, "extra.ingest.damage.problems")) == 1,
             "salvage: one block skipped, one problem on record");
    cJSON_Delete(j);

    /* a real gap: blocks 4 and 5 both 100 samples later */
    memcpy(d, g, n);
    shift_index(d, &b[3], 0, 100);
    shift_index(d, &b[4], 0, 100);
    p = sie_test_write_bytes(tmp, "gap.sie", d, n);
    j = convert_ok("a consistent 1 s gap", p, NULL);
    gap = cJSON_GetArrayItem(sr_json_path(j, "extra.ingest.gaps.acc"), 0);
    SR_CHECK(samples_of(j) == 1100 && sr_json_number_or(gap, "samples", -1) == 100 &&
                 !strcmp(sr_json_string_or(gap, "kind", ""), "gap"),
             "gap of 100 samples filled (1100 samples: %g)", samples_of(j));
    cJSON_Delete(j);

    /* beyond the bound: 601 s at 100 Hz */
    memcpy(d, g, n);
    shift_index(d, &b[3], 0, 60100);
    shift_index(d, &b[4], 0, 60100);
    p = sie_test_write_bytes(tmp, "biggap.sie", d, n);
    expect_bad("a gap beyond 600 s", p, (long long)b[3].off, "beyond the bound");

    /* the last block: no neighbour after it to compare with */
    memcpy(d, g, n);
    shift_index(d, &b[4], 1ull << 40, 0);
    p = sie_test_write_bytes(tmp, "lastflip.sie", d, n);
    expect_bad("last block's index flipped", p, (long long)b[4].off, "time index");

    /* backwards (bit cleared): block 3 claims samples 0.. again */
    memcpy(d, g, n);
    shift_index(d, &b[2], 0, -400);
    p = sie_test_write_bytes(tmp, "backwards.sie", d, n);
    expect_bad("block index going back", p, (long long)b[2].off, "time index");

    /* core:sample_rate 1e308 */
    {
        static unsigned char buf[1 << 14];
        const char *xml =
            "<?xml version=\"1.0\"?>\n<sie version=\"1.0\">\n"
            "<decoder id=\"2\"><read var=\"v0\" bits=\"64\" type=\"uint\" endian=\"little\"/>"
            "<loop var=\"v0\"><read var=\"v1\" bits=\"16\" type=\"int\" endian=\"little\"/>"
            "<sample/></loop></decoder>\n"
            "<test id=\"0\"/><ch id=\"1\" test=\"0\" name=\"x\" group=\"2\">"
            "<tag id=\"core:schema\">somat:sequential</tag>"
            "<tag id=\"core:sample_rate\">1e308</tag>"
            "<dim index=\"0\"><xform scale=\"1e-308\" offset=\"0\"/><data decoder=\"2\" v=\"0\"/></dim>"
            "<dim index=\"1\"><data decoder=\"2\" v=\"1\"/></dim></ch>\n";
        unsigned char pay[8 + 20];
        memset(pay, 0, sizeof pay);
        pay[0] = 0;
        for (int i = 0; i < 10; i++)
            pay[8 + 2 * i] = (unsigned char)i;
        size_t at = add_block(buf, 0, 0, xml, strlen(xml));
        at = add_block(buf, at, 2, pay, sizeof pay);
        p = sie_test_write_bytes(tmp, "rate1e308.sie", buf, at);
        expect_bad("sample rate 1e308", p, -1, "beyond 1e+09 Hz");
    }
    /* cut exactly at every block boundary before the test's end (the
     * writer closes the data group with an empty block): exit 1 each time,
     * never a silent short run; with --salvage the cut is reported */
    {
        size_t off = 0, close_off = 0;
        while (off + 20 <= n) {
            uint32_t size = be32(g + off), grp = be32(g + off + 4);
            if (grp == 2 && size == 20)
                close_off = off;
            off += size;
        }
        int cuts = 0, exit1 = 0, warn = 0;
        for (off = 0; off + 20 <= n && off <= close_off && close_off;) {
            if (off > 0) {
                char name[64];
                snprintf(name, sizeof name, "cut_%zu.sie", off);
                const char *cp = sie_test_write_bytes(tmp, name, g, off);
                char out[800];
                snprintf(out, sizeof out, "%s/cut_%zu", tmp, off);
                char *o = NULL;
                int rc = convert(cp, out, NULL, &o);
                cuts++;
                bool warned = false;
                if (rc == 0) {
                    char q[900];
                    snprintf(q, sizeof q, "%s/qa.json", out);
                    cJSON *qa = NULL;
                    sr_json_read_file(q, &qa, NULL);
                    const cJSON *fl = cJSON_GetArrayItem(
                        sr_json_path(qa, "channels.acc.flags"), 0);
                    const cJSON *fj;
                    cJSON_ArrayForEach(fj, sr_json_path(qa, "channels.acc.flags"))
                        warned |= !strcmp(sr_json_string_or(fj, "check", ""),
                                          "possibly_truncated");
                    (void)fl;
                    cJSON_Delete(qa);
                }
                exit1 += rc == 1 && !sr_path_exists(out);
                warn += warned;
                if (rc != 1 && !warned)
                    SR_CHECK(0, "cut at byte %zu: exit %d, no warning — %s", off, rc,
                             o ? o : "");
                free(o);
            }
            off += be32(g + off);
        }
        SR_CHECK(cuts >= 6 && exit1 + warn == cuts,
                 "%d block-boundary cuts: %d exit 1, %d flagged possibly_truncated in the QA, "
                 "none silent", cuts, exit1, warn);
        const char *cp = sie_test_write_bytes(tmp, "cut_data3.sie", g, b[2].off + b[2].size);
        cJSON *jc = convert_ok("cut after the 3rd data block", cp, NULL);
        SR_CHECK(samples_of(jc) == 600 &&
                     cJSON_IsString(sr_json_path(jc, "extra.ingest.possibly_truncated")),
                 "600 samples, run.json notes possibly_truncated");
        cJSON_Delete(jc);
    }
    free(d);
    free(g);
    return sr_test_end();
}
