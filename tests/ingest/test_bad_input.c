/* test_bad_input.c — the bad-input list, one case each, through the
 * program: each must exit 1 with a message naming the file and the byte
 * offset of the fault, and leave no output behind. Where --salvage applies
 * (truncation, CRC mismatch) it must keep the complete blocks and report
 * the damage. Offsets are computed here from the block layout (HBM "The SIE
 * Format" 2.2), not copied from the program. */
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

static size_t blocks(const unsigned char *d, size_t n, blk *out, size_t max)
{
    size_t k = 0, off = 0;
    while (off + 20 <= n && k < max) {
        size_t s = (size_t)d[off] << 24 | (size_t)d[off + 1] << 16 | (size_t)d[off + 2] << 8 | d[off + 3];
        out[k].off = off;
        out[k].size = s;
        out[k].group = (unsigned)d[off + 4] << 24 | d[off + 5] << 16 | d[off + 6] << 8 | d[off + 7];
        k++;
        off += s;
    }
    return k;
}


static double good_sample(int i) { return (i % 50) * 0.01; }

static unsigned char *good_file(size_t *n)
{
    char path[700];
    snprintf(path, sizeof path, "%s/good.sie", tmp);
    if (!sr_path_exists(path))
        sie_test_write_acc(path, false, good_sample);
    char *d;
    sr_error err;
    sr_read_file(path, &d, n, &err);
    return (unsigned char *)d;
}

/* Run convert; expect exit 1, the file and ":<offset>:" in the message, no output. */
static void expect_bad(const char *what, const char *input, long long offset, const char *word,
                       const char *extra)
{
    char out[800], cmd[2400];
    snprintf(out, sizeof out, "%s/out_%d", tmp, rand());
    snprintf(cmd, sizeof cmd, "'%s/snowride-ingest' convert '%s' -o '%s' %s", sr_test_bin_dir(),
             input, out, extra ? extra : "");
    char *o = NULL;
    int rc = sr_test_run(cmd, &o);
    char place[1000];
    if (offset >= 0)
        snprintf(place, sizeof place, "%s:%lld:", input, offset);
    else
        snprintf(place, sizeof place, "%s", input);
    SR_CHECK(rc == 1 && o && strstr(o, place) && (!word || strstr(o, word)) && !sr_path_exists(out),
             "%s: exit 1 (%d), message names %s%s, no output — %s", what, rc, place,
             word ? word : "", o ? o : "");
    free(o);
}

static cJSON *salvage_ok(const char *what, const char *input)
{
    char out[800], cmd[2400], rj[900];
    snprintf(out, sizeof out, "%s/salv_%d", tmp, rand());
    snprintf(cmd, sizeof cmd, "'%s/snowride-ingest' convert '%s' -o '%s' --salvage -q",
             sr_test_bin_dir(), input, out);
    char *o = NULL;
    int rc = sr_test_run(cmd, &o);
    SR_CHECK(rc == 0, "%s with --salvage: exit 0 (%d: %s)", what, rc, o ? o : "");
    free(o);
    snprintf(rj, sizeof rj, "%s/run.json", out);
    cJSON *j = NULL;
    sr_json_read_file(rj, &j, NULL);
    return j;
}

static double samples_of(const cJSON *run, const char *name)
{
    const cJSON *c;
    cJSON_ArrayForEach(c, cJSON_GetObjectItem(run, "channels")) {
        if (!strcmp(sr_json_string_or(c, "name", ""), name))
            return sr_json_number_or(c, "samples", -1);
    }
    return -1;
}

static void sie_cases(void)
{
    size_t n;
    unsigned char *g = good_file(&n);
    blk b[64];
    size_t nb = blocks(g, n, b, 64);
    /* the data blocks of group 2, in order */
    size_t data[16], nd = 0;
    for (size_t i = 0; i < nb; i++)
        if (b[i].group == 2 && b[i].size > 20)
            data[nd++] = i;
    if (!SR_CHECK(nd == 5, "five data blocks of 200 samples (%zu)", nd))
        return;
    unsigned char *d = malloc(n);

    /* truncated inside the 4th data block */
    blk t = b[data[3]];
    const char *p = sie_test_write_bytes(tmp, "truncated.sie", g, t.off + t.size / 2);
    expect_bad("truncated file", p, (long long)t.off, "truncated", NULL);
    cJSON *j = salvage_ok("truncated file", p);
    const cJSON *dmg = sr_json_path(j, "extra.ingest.damage");
    SR_CHECK(sr_json_bool_or(dmg, "truncated", false) &&
                 sr_json_number_or(dmg, "truncated_at", -1) == (double)t.off,
             "truncation reported at offset %zu", t.off);
    SR_CHECK(samples_of(j, "acc") == 600, "three complete blocks kept (600 samples, got %g)",
             samples_of(j, "acc"));
    cJSON_Delete(j);

    /* bad sync word of the 2nd data block */
    memcpy(d, g, n);
    d[b[data[1]].off + 8] ^= 0xFF;
    p = sie_test_write_bytes(tmp, "badsync.sie", d, n);
    expect_bad("bad sync word", p, (long long)b[data[1]].off + 8, "sync", NULL);

    /* size != size2 */
    memcpy(d, g, n);
    d[b[data[2]].off + b[data[2]].size - 1] ^= 0x01;
    p = sie_test_write_bytes(tmp, "size2.sie", d, n);
    expect_bad("size != size2", p, (long long)(b[data[2]].off + b[data[2]].size - 4), "size", NULL);

    /* CRC mismatch in the 3rd data block's payload */
    memcpy(d, g, n);
    d[b[data[2]].off + 40] ^= 0x10;
    p = sie_test_write_bytes(tmp, "crc.sie", d, n);
    expect_bad("CRC mismatch", p, (long long)(b[data[2]].off + b[data[2]].size - 8), "CRC", NULL);
    j = salvage_ok("CRC mismatch", p);
    const cJSON *pr = sr_json_path(j, "extra.ingest.damage.problems");
    SR_CHECK(cJSON_GetArraySize(pr) == 1 && strstr(cJSON_GetArrayItem(pr, 0)->valuestring, "CRC"),
             "the skipped block is reported");
    SR_CHECK(sr_json_number_or(sr_json_path(j, "extra.ingest.damage"), "skipped", 0) == 1,
             "one block skipped");
    const cJSON *gaps = sr_json_path(j, "extra.ingest.gaps.acc");
    SR_CHECK(cJSON_GetArraySize(gaps) == 1 &&
                 sr_json_number_or(cJSON_GetArrayItem(gaps, 0), "t_start", -1) == 4.0,
             "and appears as a gap at 4 s (samples 400-599)");
    cJSON_Delete(j);

    /* empty file, a directory */
    p = sie_test_write_bytes(tmp, "empty.sie", "", 0);
    expect_bad("empty file", p, 0, "empty", NULL);
    expect_bad("directory given as a file", tmp, -1, "directory", NULL);
    free(d);
    free(g);
}

/* Hand-made files: XML + one data block. */
static const char *handmade(const char *name, const char *xml_body, const void *payload,
                            size_t plen, long long *xml_off_of, const char *needle)
{
    static unsigned char buf[1 << 16];
    char xml[8192];
    snprintf(xml, sizeof xml, "<?xml version=\"1.0\"?>\n<sie version=\"1.0\">\n%s", xml_body);
    size_t at = add_block(buf, 0, 0, xml, strlen(xml));
    if (xml_off_of && needle) {
        const char *q = strstr(xml, needle);
        *xml_off_of = q ? 12 + (long long)(q - xml) : -1;
    }
    if (payload)
        at = add_block(buf, at, 2, payload, plen);
    return sie_test_write_bytes(tmp, name, buf, at);
}

#define TH_DECODER                                                                        \
    "<decoder id=\"2\"><read var=\"v0\" bits=\"64\" type=\"uint\" endian=\"little\"/>"    \
    "<loop var=\"v0\"><read var=\"v1\" bits=\"16\" type=\"int\" endian=\"little\"/>"      \
    "<sample/></loop></decoder>\n"
#define TH_CHANNEL(schema, group)                                                         \
    "<test id=\"0\"/><ch id=\"1\" test=\"0\" name=\"x\" group=\"" group "\">"             \
    "<tag id=\"core:schema\">" schema "</tag><tag id=\"core:sample_rate\">10</tag>"       \
    "<dim index=\"0\"><xform scale=\"0.1\" offset=\"0\"/><data decoder=\"2\" v=\"0\"/></dim>" \
    "<dim index=\"1\"><data decoder=\"2\" v=\"1\"/></dim></ch>\n"

static void handmade_cases(void)
{
    unsigned char pay[8 + 20] = {0};
    long long off;
    const char *p = handmade("malformed.sie", TH_DECODER "<ch id=\"1\" <tag/>\n", pay, sizeof pay,
                             &off, "<ch id=\"1\" <tag");
    /* expat reports the byte where the bad token starts ("<tag" inside the tag) */
    char msg[64];
    snprintf(msg, sizeof msg, "malformed XML");
    expect_bad("malformed XML", p, off + 11, msg, NULL);

    unsigned char short_pay[4] = {1, 2, 3, 4};
    p = handmade("pastend.sie", TH_DECODER TH_CHANNEL("somat:sequential", "2"), short_pay, 4, NULL,
                 NULL);
    /* the payload of the data block starts 12 bytes into it; the u64 read
     * fails at payload byte 0 */
    {
        size_t n;
        char *d;
        sr_read_file(p, &d, &n, NULL);
        blk b[4];
        size_t nb = blocks((unsigned char *)d, n, b, 4);
        expect_bad("decoder reading past its payload", p, nb == 2 ? (long long)b[1].off + 12 : -1,
                   "past the end", NULL);
        free(d);
    }
    p = handmade("unknown_schema.sie", TH_DECODER TH_CHANNEL("acme:weird", "2"), pay, sizeof pay,
                 &off, "<ch id=\"1\"");
    expect_bad("unknown schema", p, off, "unknown schema", NULL);
    p = handmade("nodata.sie", TH_DECODER TH_CHANNEL("somat:sequential", "7"), pay, sizeof pay,
                 &off, "<ch id=\"1\"");
    expect_bad("channel without data", p, off, "no data", NULL);
}

/* Other schemas are listed, not converted, and do not stop the time history. */
static void other_schemas(void)
{
    unsigned char pay[8 + 20] = {0};
    const char *p = handmade(
        "schemas.sie",
        TH_DECODER TH_CHANNEL("somat:sequential", "2")
        "<ch id=\"2\" test=\"0\" name=\"pv\" group=\"2\"><tag id=\"core:schema\">somat:sequential</tag>"
        "<tag id=\"somat:datamode_type\">peak_valley</tag><dim index=\"0\"><data decoder=\"2\" v=\"0\"/></dim>"
        "<dim index=\"1\"><data decoder=\"2\" v=\"1\"/></dim></ch>\n"
        "<ch id=\"3\" test=\"0\" name=\"burst\" group=\"2\"><tag id=\"core:schema\">somat:burst</tag>"
        "<dim index=\"0\"><data decoder=\"2\" v=\"0\"/></dim><dim index=\"1\"><data decoder=\"2\" v=\"1\"/></dim>"
        "<dim index=\"2\"><data decoder=\"2\" v=\"1\"/></dim></ch>\n",
        pay, sizeof pay, NULL, NULL);
    cJSON *j = salvage_ok("time history with peak-valley and burst channels", p);
    const cJSON *nc = sr_json_path(j, "extra.ingest.not_converted"), *o;
    int pv = 0, burst = 0;
    cJSON_ArrayForEach(o, nc) {
        const char *n = sr_json_string_or(o, "name", ""), *sc = sr_json_string_or(o, "schema", "");
        pv += !strcmp(n, "pv") && !strcmp(sc, "somat:sequential");
        burst += !strcmp(n, "burst") && !strcmp(sc, "somat:burst");
    }
    SR_CHECK(pv == 1 && burst == 1 && samples_of(j, "x") == 10,
             "peak-valley and burst listed with their schemas, the time history converted");
    cJSON_Delete(j);
}

static void text_cases(void)
{
    struct { const char *name, *text, *needle, *word; } c[] = {
        {"ragged.csv", "time,a,b\n0,1,2\n0.1,1\n0.2,1,2\n", "0.1,1\n", "ragged"},
        {"nonnum.csv", "time,a,b\n0,1,2\n0.1,1,abc\n", "abc", "not a number"},
        {"nonmono.csv", "time,a\n0,1\n0.1,1\n0.1,2\n0.3,1\n", "0.1,2", "increase"},
        {"dup.csv", "time,a,a\n0,1,2\n", "a\n", "duplicate"},
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        const char *p = sie_test_write_bytes(tmp, c[i].name, c[i].text, strlen(c[i].text));
        const char *q = strstr(c[i].text, c[i].needle);
        expect_bad(c[i].name, p, (long long)(q - c[i].text), c[i].word, NULL);
    }
}

int main(void)
{
    sr_test_begin("ingest_bad_input");
    if (!sr_test_bin_dir())
        sr_test_skip("SNOWRIDE_BIN_DIR unset: run through ctest");
    snprintf(tmp, sizeof tmp, "%s", sr_test_tmpdir());
    srand(1);
    sie_cases();
    handmade_cases();
    other_schemas();
    text_cases();
    return sr_test_end();
}
