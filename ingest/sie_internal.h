/* sie_internal.h — pieces of the SIE reader shared between its files
 * (not installed: ingest/include/snowride/sie.h is the public API).
 *
 *   sie_block.c    block layer (section 2.2 of HBM "The SIE Format")
 *   sie_expr.c     {...} expressions of the decoder language (2.4.3)
 *   sie_decoder.c  decoder programs: compile once, run per block (2.4.3)
 *   sie_meta.c     group-0 XML through expat, merge and base= (2.3.1, 2.4)
 *   sie_read.c     the public reader: channels, rendering (2.5), run store */
#ifndef SNOWRIDE_SIE_INTERNAL_H
#define SNOWRIDE_SIE_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "snowride/status.h"

#define SIE_SYNC_WORD 0x51EDA7A0u
#define SIE_BLOCK_MIN 20u          /* size of a block with an empty payload */

/* ---- byte source: a file read with pread, or a caller's buffer ----
 * Files are read block by block into one buffer that grows to the largest
 * block: working memory does not grow with the file (the streaming
 * requirement), and no page of a block not asked for is touched. */
typedef struct sie_src {
    const unsigned char *mem;      /* caller's buffer, NULL for files */
    int fd;                        /* file, -1 for buffers */
    uint64_t size;
    char path[512];                /* for messages ("<memory>" for buffers) */
    unsigned char *buf;            /* view buffer (files) */
    size_t cap;
    /* small reads (block headers, trailers) are served from one 64-byte
     * window: a trailer and the next block's header come in one pread,
     * halving the system calls of a block walk (sie_block.c) */
    unsigned char peek[64];
    uint64_t peek_off;
    size_t peek_len;
} sie_src;

sr_status sie_src_open_file(const char *path, sie_src *src, sr_error *err);
void sie_src_memory(const void *data, size_t size, const char *name, sie_src *src);
void sie_src_close(sie_src *src);
/* Copy n bytes at off into dst (n small: headers, trailers). */
sr_status sie_src_read(sie_src *src, uint64_t off, void *dst, size_t n, sr_error *err);
/* Bytes [off, off+n), valid until the next view of the same source. */
const unsigned char *sie_src_view(sie_src *src, uint64_t off, size_t n, sr_error *err);

/* ---- block layer ---- */
/* Highest sample rate a time history may declare (1 GHz: beyond any data
 * logger; keeps sample positions of days of data far below 2^53). */
#define SIE_MAX_RATE 1e9

typedef struct sie_block {
    uint64_t offset;               /* of the first size field */
    uint32_t size;                 /* whole block, >= 20 */
    uint32_t group;
} sie_block;

static inline uint32_t sie_block_payload_size(const sie_block *b) { return b->size - SIE_BLOCK_MIN; }

/* Parse and check the block at off: sync word, size >= 20, block inside
 * the input (SR_E_TRUNCATED otherwise), size2 == size. CRC not checked. */
sr_status sie_block_at(sie_src *s, uint64_t off, sie_block *b, sr_error *err);
/* The whole block (view); with crc, its CRC-32 checked against the
 * checksum field (0 = not computed). The payload is the view + 12. */
const unsigned char *sie_block_load(sie_src *s, const sie_block *b, bool crc, sr_status *st,
                                    sr_error *err);
/* Sequential block reader (one-pass decodes): blocks visited in file order
 * are served from a window of `window` bytes refilled with one pread, so a
 * walk costs one system call per window instead of one per block; blocks
 * may straddle the window's end. Memory: one window (or the largest block). */
typedef struct sie_seq {
    sie_src *src;
    unsigned char *buf;
    size_t cap, window;
    uint64_t off;                  /* file offset of buf[0] */
    size_t len;                    /* valid bytes in buf */
} sie_seq;
void sie_seq_init(sie_seq *q, sie_src *src, size_t window);
void sie_seq_free(sie_seq *q);
/* sie_block_load through the window (same checks, same messages); the view
 * is valid until the next call. */
const unsigned char *sie_seq_block(sie_seq *q, const sie_block *b, bool crc, sr_status *st,
                                   sr_error *err);
/* Next offset >= from where a plausible block starts (sync word at +8,
 * size fits, size2 matches), or s->size when none (salvage resync). */
uint64_t sie_block_resync(sie_src *s, uint64_t from);

/* ---- expressions ---- */
typedef struct sie_symtab {
    char **names;
    size_t n, cap;
    int vmax;                      /* highest vN index used, -1 none */
} sie_symtab;
int sie_sym_slot(sie_symtab *t, const char *name);   /* -1 on no memory */
void sie_sym_free(sie_symtab *t);

typedef struct sie_exins {
    int op;
    int var;
    double num;
} sie_exins;

typedef struct sie_expr {
    sie_exins *ins;
    int n;
    bool is_const;
    double cval;
} sie_expr;

/* "{...}" expression or a bare number ("0x51EDA7A0", "-1", "2.5e-08").
 * On failure why names what is wrong. */
sr_status sie_expr_compile(const char *text, sie_symtab *sym, sie_expr *out, char *why,
                           size_t whysz);
double sie_expr_eval(const sie_expr *e, const double *vars);
void sie_expr_free(sie_expr *e);

/* ---- XML elements (expat, sie_xml.c) ---- */
typedef struct sie_node {
    char *name;
    char **attr;                   /* name, value, name, value, ..., NULL */
    char *text;                    /* character data, NUL-terminated */
    size_t ntext;
    struct sie_node **kid;
    size_t nkid, capkid;
    uint64_t xml_off;              /* byte offset of its start tag in the XML */
} sie_node;

const char *sie_node_attr(const sie_node *n, const char *name);
void sie_node_free(sie_node *n);

/* Streaming parse: every element completed at depth emit_depth (1: the
 * children of an unclosed <sie> root; 0: a standalone element) is handed
 * to on_element, which takes ownership. */
typedef sr_status (*sie_xml_cb)(void *user, sie_node *n, sr_error *err);
typedef struct sie_xml sie_xml;
sr_status sie_xml_new(int emit_depth, sie_xml_cb cb, void *user, sie_xml **out, sr_error *err);
/* Feed bytes; errors carry the XML byte offset in err->offset (the caller
 * maps it to a file offset) and the expat message. */
sr_status sie_xml_feed(sie_xml *x, const char *data, size_t len, sr_error *err);
/* End of input: checks that nothing but the root is left open. */
sr_status sie_xml_finish(sie_xml *x, bool root_may_stay_open, sr_error *err);
uint64_t sie_xml_bytes(const sie_xml *x);
void sie_xml_free(sie_xml *x);

/* ---- decoders ---- */
typedef struct sie_program sie_program;

/* Compile a <decoder> element. */
sr_status sie_program_compile_node(const sie_node *dec, sie_program **out, char *why,
                                   size_t whysz);
/* Same from XML text holding one <decoder> element (tests, fuzzing). */
sr_status sie_program_compile(const char *xml, size_t len, sie_program **out, char *why,
                              size_t whysz);
void sie_program_free(sie_program *p);
/* Width of the output vectors (highest vN + 1, at least 1). */
int sie_program_width(const sie_program *p);
/* True when compiled to the fixed-layout time-history fast path. */
bool sie_program_is_fast(const sie_program *p);
/* Rows the fast path makes of a payload of len bytes, without reading it
 * (-1 when the program is not the fast layout). */
int64_t sie_program_fast_rows(const sie_program *p, size_t len);
/* True when the fast layout's values are 16-bit signed integers. */
bool sie_program_fast_int16(const sie_program *p);
/* Fast layout straight to scans: rows [from, from+count) of a payload as
 * (time, value) pairs with the dimensions' linear xforms applied (xf =
 * scale0, offset0, scale1, offset1; has[d] false = no xform), the same
 * arithmetic as the general path, into out (2*count doubles). */
void sie_program_fast_scans(const sie_program *p, const unsigned char *payload, size_t from,
                            size_t count, const double xf[4], const bool has[2], double *out);

/* Fast layout, value dimension only: the raw sample index of the payload's
 * first row (its header), and rows [from, from+count) of v1 with the
 * dimension's linear xform (has false = none) into out (count doubles),
 * the same values sie_program_fast_scans gives in its odd slots. */
double sie_program_fast_index(const sie_program *p, const unsigned char *payload);
void sie_program_fast_values(const sie_program *p, const unsigned char *payload, size_t from,
                             size_t count, double scale, double offset, bool has, double *out);

/* Output rows of one block: n rows of width doubles (raw values as NAN,
 * their byte range in raw_off/raw_len when want_raw). */
typedef struct sie_rows {
    double *v;
    size_t n, cap;                 /* rows */
    int width;
} sie_rows;
void sie_rows_free(sie_rows *r);

/* Run the program over one payload, appending rows to out (cleared first).
 * A failure names the payload byte in *fail_at (-1 unknown) and why. */
sr_status sie_program_run(const sie_program *p, const unsigned char *payload, size_t len,
                          sie_rows *out, int64_t *fail_at, char *why, size_t whysz);

/* ---- metadata model (sie_meta.c) ---- */
typedef struct sie_tagv {
    char *id;
    char *value;
} sie_tagv;

typedef struct sie_tags {
    sie_tagv *v;
    size_t n, cap;
} sie_tags;

enum { SIE_XF_NONE = 0, SIE_XF_LINEAR, SIE_XF_MAP };

typedef struct sie_xf {
    int kind;
    double scale, offset;          /* linear: value*scale + offset */
    int64_t map_ch;                /* map: value = channel map_ch, dim map_dim, row value */
    int map_dim;
} sie_xf;

typedef struct sie_dimdef {
    int index;
    sie_tags tags;
    sie_xf xf;
    bool has_data;
    int64_t decoder;
    int v;
    int64_t group;                 /* -1: the channel's */
    char *units;                   /* SIE 0.1 <units> element, NULL none */
} sie_dimdef;

typedef struct sie_chdef {
    int64_t id;
    char *name;                    /* NULL: inherit */
    int64_t base, group, test;     /* -1 unset */
    sie_tags tags;
    sie_dimdef *dims;
    size_t ndims, capdims;
    uint64_t file_off;             /* of its first definition */
} sie_chdef;

typedef struct sie_testdef {
    int64_t id;
    sie_tags tags;
    uint64_t file_off;
} sie_testdef;

typedef struct sie_decdef {
    int64_t id;
    sie_program *prog;
    uint64_t file_off;
} sie_decdef;

typedef struct sie_meta {
    const char *path;
    sie_chdef *ch;
    size_t nch, capch;
    sie_testdef *test;
    size_t ntest, captest;
    sie_decdef *dec;
    size_t ndec, capdec;
    sie_tags tags;                 /* file-level tags */
    uint64_t *map_xml, *map_file;  /* XML byte -> file byte, per group-0 block */
    size_t nmap, capmap;
    uint64_t xml_fed;
} sie_meta;

void sie_meta_init(sie_meta *m, const char *path);
void sie_meta_free(sie_meta *m);
/* Callback for sie_xml: apply one top-level element (user = sie_meta). */
sr_status sie_meta_element(void *user, sie_node *n, sr_error *err);
/* Note that the next XML bytes come from the payload at file offset off. */
sr_status sie_meta_map_add(sie_meta *m, uint64_t off, sr_error *err);
/* File offset of XML byte x. */
uint64_t sie_meta_file_offset(const sie_meta *m, uint64_t x);

sie_chdef *sie_meta_channel(const sie_meta *m, int64_t id);
sie_testdef *sie_meta_test(const sie_meta *m, int64_t id);
const sie_program *sie_meta_decoder(const sie_meta *m, int64_t id);
const char *sie_tags_get(const sie_tags *t, const char *id);
sr_status sie_tags_set(sie_tags *t, const char *id, const char *value);
void sie_tags_free(sie_tags *t);

/* ---- the open file (sie_open.c, sie_render.c, sie_torun.c) ---- */
#include "snowride/sie.h"

#define SIE_MAX_PROBLEMS 200

typedef struct sie_eff {            /* a channel with base= resolved */
    sie_chdef def;                  /* owned deep copy */
    int ndims;                      /* highest dim index + 1 */
} sie_eff;

struct sr_sie_file {
    sie_src src;
    sie_meta meta;
    sr_sie_read_options opt;
    sie_block *blocks;              /* data blocks (group >= 2), file order */
    size_t nblocks, capblocks;
    sr_sie_channel_info *info;
    sie_eff *eff;                   /* parallel to info */
    size_t nch;
    sr_sie_test_info *tests;
    size_t ntests;
    sr_sie_damage damage;
    char **problems;
    size_t nproblems;
    bool used_index;
    int decode_depth;               /* index-map recursion guard */
};

/* Record a problem found under salvage (formatted from err). */
void sie_file_problem(sr_sie_file *f, const sr_error *err);
/* Value of a tag of an effective channel (dim < 0: channel level), falling
 * back to its test's tags at channel level. */
const char *sie_eff_tag(const sr_sie_file *f, const sie_eff *e, int dim, const char *id);
const sie_dimdef *sie_eff_dim(const sie_eff *e, int index);

#endif
