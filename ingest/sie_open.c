/* sie_open.c — opening an SIE file: locate the blocks (walk, or the group-1
 * index), stream the group-0 XML into the metadata model, resolve base=
 * inheritance and describe every channel (HBM "The SIE Format" 2.2-2.5,
 * core and somat schemas 1.0). No data payload is read here, so `info` is
 * fast on any file size. */
#include "sie_internal.h"
#include "snowride/grow.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SIE_MAX_BASE_DEPTH 32   /* base= chains longer than this are a loop */

sr_sie_read_options sr_sie_read_options_default(void)
{
    sr_sie_read_options o = {.salvage = false, .verify_crc = true, .use_index = true};
    return o;
}

void sie_file_problem(sr_sie_file *f, const sr_error *err)
{
    char buf[1700];
    sr_error_format(err, buf, sizeof buf);
    if (!f->damage.first[0])
        snprintf(f->damage.first, sizeof f->damage.first, "%.500s", buf);
    if (f->nproblems >= SIE_MAX_PROBLEMS)
        return;
    char **np = realloc(f->problems, (f->nproblems + 1) * sizeof *np);
    if (!np)
        return;
    f->problems = np;
    size_t n = strlen(buf) + 1;
    char *d = malloc(n);
    if (!d)
        return;
    memcpy(d, buf, n);
    f->problems[f->nproblems++] = d;
}

size_t sr_sie_problem_count(const sr_sie_file *f)
{
    return f->nproblems;
}

const char *sr_sie_problem_at(const sr_sie_file *f, size_t i)
{
    return i < f->nproblems ? f->problems[i] : NULL;
}

bool sr_sie_used_index(const sr_sie_file *f)
{
    return f->used_index;
}

const sr_sie_damage *sr_sie_damage_info(const sr_sie_file *f)
{
    return &f->damage;
}

static sr_status add_block(sr_sie_file *f, const sie_block *b)
{
    if (!sr_grow(&f->blocks, &f->capblocks, f->nblocks, sizeof *f->blocks, 256))
        return SR_E_NOMEM;
    f->blocks[f->nblocks++] = *b;
    return SR_OK;
}

/* One located block: XML goes to the parser, data blocks to the table. */
static sr_status take_block(sr_sie_file *f, sie_xml *x, const sie_block *b, sr_error *err)
{
    f->damage.blocks++;
    if (b->group == 0) {
        sr_status s;
        const unsigned char *p = sie_block_load(&f->src, b, f->opt.verify_crc, &s, err);
        if (!p) {
            if (!f->opt.salvage || s != SR_E_CHECKSUM)
                return s;
            sie_file_problem(f, err);
            f->damage.skipped++;
            return SR_OK;
        }
        if ((s = sie_meta_map_add(&f->meta, b->offset + 12, err)) != SR_OK)
            return s;
        s = sie_xml_feed(x, (const char *)p + 12, sie_block_payload_size(b), err);
        f->meta.xml_fed += sie_block_payload_size(b);
        if (s != SR_OK) {
            if (err && err->offset >= 0)
                err->offset = (int64_t)sie_meta_file_offset(&f->meta, (uint64_t)err->offset);
            if (err && !err->file[0])
                snprintf(err->file, sizeof err->file, "%s", f->src.path);
        }
        return s;
    }
    if (b->group == 1)
        return SR_OK; /* index blocks: used by locate_by_index only */
    if (add_block(f, b) != SR_OK)
        return sr_error_set(err, SR_E_NOMEM, f->src.path, -1, -1, "block table");
    return SR_OK;
}

static int cmp_block(const void *a, const void *b)
{
    uint64_t x = ((const sie_block *)a)->offset, y = ((const sie_block *)b)->offset;
    return x < y ? -1 : x > y;
}

static uint32_t be32(const unsigned char *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | (uint32_t)p[3];
}

/* Section 2.3.2: index blocks follow the blocks they index, each covering
 * the consecutive blocks that end just before it. Starting from the last
 * block of the file and stepping back index by index gives every block
 * without a walk; any inconsistency makes the caller walk instead. */
static bool locate_by_index(sr_sie_file *f, sie_block **out, size_t *nout)
{
    sie_src *s = &f->src;
    sie_block *list = NULL;
    size_t n = 0, cap = 0;
    uint64_t end = s->size;
    while (end > 0) {
        unsigned char tail[4] = {0};
        if (end < SIE_BLOCK_MIN || sie_src_read(s, end - 4, tail, 4, NULL) != SR_OK)
            goto fail;
        uint32_t size = be32(tail);
        if (size < SIE_BLOCK_MIN || size > end)
            goto fail;
        sie_block ib;
        if (sie_block_at(s, end - size, &ib, NULL) != SR_OK || ib.group != 1)
            goto fail;
        uint32_t plen = sie_block_payload_size(&ib);
        if (plen == 0 || plen % 12)
            goto fail;
        sr_status lst;
        const unsigned char *p = sie_block_load(s, &ib, f->opt.verify_crc, &lst, NULL);
        if (!p)
            goto fail;
        p += 12;
        size_t k = plen / 12;
        if (n + k + 1 > cap) {
            cap = 2 * (n + k + 1);
            sie_block *nl = realloc(list, cap * sizeof *nl);
            if (!nl)
                goto fail;
            list = nl;
        }
        /* entries of this index, checked to tile [first, ib.offset) */
        uint64_t expect_end = ib.offset;
        size_t start = n;
        /* a block's size is where the next one starts (the entries tile);
         * its header and trailer are checked when it is read
         * (sie_block_load), not here: one pread per block at open was most
         * of the open time of a large file (docs/ingest.md "Performance") */
        for (size_t i = 0; i < k; i++) {
            uint64_t off = (uint64_t)be32(p + 12 * i) << 32 | be32(p + 12 * i + 4);
            uint64_t next = i + 1 < k ? (uint64_t)be32(p + 12 * (i + 1)) << 32 |
                                            be32(p + 12 * (i + 1) + 4)
                                      : expect_end;
            if (off >= expect_end || next > expect_end || next < off + SIE_BLOCK_MIN ||
                next - off > UINT32_MAX)
                goto fail;
            sie_block b = {off, (uint32_t)(next - off), be32(p + 12 * i + 8)};
            if (i > 0 && list[n - 1].offset + list[n - 1].size != off)
                goto fail;
            list[n++] = b;
        }
        if (list[n - 1].offset + list[n - 1].size != expect_end)
            goto fail;
        /* reverse this chunk later: collect chunks back to front */
        (void)start;
        end = list[start].offset;
    }
    /* chunks were appended last-first; restore file order */
    qsort(list, n, sizeof *list, cmp_block);
    *out = list;
    *nout = n;
    return true;
fail:
    free(list);
    return false;
}

static sr_status walk_blocks(sr_sie_file *f, sie_xml *x, sr_error *err)
{
    uint64_t off = 0;
    sie_src *s = &f->src;
    while (off < s->size) {
        sie_block b;
        sr_error e;
        sr_error_clear(&e);
        sr_status st = sie_block_at(s, off, &b, &e);
        if (st != SR_OK) {
            if (!f->opt.salvage) {
                if (err)
                    *err = e;
                return st;
            }
            sie_file_problem(f, &e);
            if (st == SR_E_TRUNCATED) {
                f->damage.truncated = true;
                f->damage.truncated_at = (int64_t)off;
                /* a later complete block may still follow a bad size field */
                uint64_t next = sie_block_resync(s, off + 1);
                if (next >= s->size)
                    return SR_OK;
                off = next;
                continue;
            }
            f->damage.skipped++;
            off = sie_block_resync(s, off + 1);
            continue;
        }
        if ((st = take_block(f, x, &b, err)) != SR_OK)
            return st;
        off += b.size;
    }
    return SR_OK;
}

/* ---- channel resolution ---- */

static char *dup_str(const char *s)
{
    if (!s)
        return NULL;
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

static sr_status copy_tags(sie_tags *dst, const sie_tags *src)
{
    for (size_t i = 0; i < src->n; i++)
        if (sie_tags_set(dst, src->v[i].id, src->v[i].value) != SR_OK)
            return SR_E_NOMEM;
    return SR_OK;
}

/* Overlay src onto dst (dst = base, src = the derived definition). */
static sr_status overlay(sie_chdef *dst, const sie_chdef *src)
{
    dst->id = src->id;
    if (src->name) {
        free(dst->name);
        if (!(dst->name = dup_str(src->name)))
            return SR_E_NOMEM;
    }
    if (src->group >= 0)
        dst->group = src->group;
    dst->test = src->test;
    dst->file_off = src->file_off;
    if (copy_tags(&dst->tags, &src->tags) != SR_OK)
        return SR_E_NOMEM;
    for (size_t i = 0; i < src->ndims; i++) {
        const sie_dimdef *sd = &src->dims[i];
        sie_dimdef *dd = NULL;
        for (size_t j = 0; j < dst->ndims; j++)
            if (dst->dims[j].index == sd->index)
                dd = &dst->dims[j];
        if (!dd) {
            if (dst->ndims == dst->capdims) {
                size_t cap = dst->capdims ? 2 * dst->capdims : 4;
                sie_dimdef *nd = realloc(dst->dims, cap * sizeof *nd);
                if (!nd)
                    return SR_E_NOMEM;
                dst->dims = nd;
                dst->capdims = cap;
            }
            dd = &dst->dims[dst->ndims++];
            memset(dd, 0, sizeof *dd);
            dd->index = sd->index;
            dd->decoder = -1;
            dd->group = -1;
        }
        if (copy_tags(&dd->tags, &sd->tags) != SR_OK)
            return SR_E_NOMEM;
        if (sd->xf.kind != SIE_XF_NONE)
            dd->xf = sd->xf;
        if (sd->has_data) {
            dd->has_data = true;
            dd->decoder = sd->decoder;
            dd->v = sd->v;
        }
        if (sd->group >= 0)
            dd->group = sd->group;
        if (sd->units) {
            free(dd->units);
            if (!(dd->units = dup_str(sd->units)))
                return SR_E_NOMEM;
        }
    }
    return SR_OK;
}

static void eff_free(sie_chdef *c)
{
    free(c->name);
    sie_tags_free(&c->tags);
    for (size_t i = 0; i < c->ndims; i++) {
        sie_tags_free(&c->dims[i].tags);
        free(c->dims[i].units);
    }
    free(c->dims);
    memset(c, 0, sizeof *c);
}

static sr_status resolve(const sr_sie_file *f, const sie_chdef *c, sie_chdef *out, int depth,
                         sr_error *err)
{
    if (depth > SIE_MAX_BASE_DEPTH)
        return sr_error_set(err, SR_E_FORMAT, f->src.path, (int64_t)c->file_off, -1,
                            "channel %lld: base= chain longer than %d (a loop?)",
                            (long long)c->id, SIE_MAX_BASE_DEPTH);
    memset(out, 0, sizeof *out);
    out->base = out->group = out->test = -1;
    if (c->base >= 0) {
        const sie_chdef *b = sie_meta_channel(&f->meta, c->base);
        if (!b)
            return sr_error_set(err, SR_E_FORMAT, f->src.path, (int64_t)c->file_off, -1,
                                "channel %lld: base channel %lld is not defined",
                                (long long)c->id, (long long)c->base);
        sr_status s = resolve(f, b, out, depth + 1, err);
        if (s != SR_OK)
            return s;
    }
    if (overlay(out, c) != SR_OK) {
        eff_free(out);
        return sr_error_set(err, SR_E_NOMEM, f->src.path, -1, -1, "channel %lld",
                            (long long)c->id);
    }
    return SR_OK;
}

const sie_dimdef *sie_eff_dim(const sie_eff *e, int index)
{
    for (size_t j = 0; j < e->def.ndims; j++)
        if (e->def.dims[j].index == index)
            return &e->def.dims[j];
    return NULL;
}

const char *sie_eff_tag(const sr_sie_file *f, const sie_eff *e, int dim, const char *id)
{
    if (dim >= 0) {
        const sie_dimdef *d = sie_eff_dim(e, dim);
        return d ? sie_tags_get(&d->tags, id) : NULL;
    }
    const char *v = sie_tags_get(&e->def.tags, id);
    if (!v && e->def.test >= 0) {
        const sie_testdef *t = sie_meta_test(&f->meta, e->def.test);
        if (t)
            v = sie_tags_get(&t->tags, id);
    }
    return v;
}

static const char *first_tag(const sr_sie_file *f, const sie_eff *e, int dim,
                             const char *const *ids)
{
    for (; *ids; ids++) {
        const char *v = sie_eff_tag(f, e, dim, *ids);
        if (v)
            return v;
    }
    return NULL;
}

static void copy_trim(char *dst, size_t n, const char *src)
{
    if (!src)
        src = "";
    while (isspace((unsigned char)*src))
        src++;
    size_t len = strlen(src);
    while (len > 0 && isspace((unsigned char)src[len - 1]))
        len--;
    if (len >= n)
        len = n - 1;
    memcpy(dst, src, len);
    dst[len] = 0;
}

static bool parse_num(const char *s, double *out)
{
    if (!s)
        return false;
    char *e;
    double v = strtod(s, &e);
    while (isspace((unsigned char)*e))
        e++;
    if (e == s || *e || !isfinite(v))
        return false;
    *out = v;
    return true;
}

/* The data schema (core schema 1.0 "core:schema"; somat schema 1.0 data
 * schemas). SIE 0.1 files say it with ChanType / DataModeType. */
static void find_schema(const sr_sie_file *f, const sie_eff *e, char *out, size_t n)
{
    static const char *const ids[] = {"core:schema", NULL};
    const char *s = first_tag(f, e, -1, ids);
    if (s && *s) {
        copy_trim(out, n, s);
        return;
    }
    static const struct { const char *tag, *value, *schema; } legacy[] = {
        {"ChanType", "SEQUENTIAL", "somat:sequential"},
        {"somat:datamode_type", "time_history", "somat:sequential"},
        {"somat:datamode_type", "burst_history", "somat:burst"},
        {"somat:datamode_type", "message_log", "somat:message"},
        {"somat:datamode_type", "peak_valley", "somat:sequential"},
        {"somat:datamode_type", "time_at_level", "somat:histogram"},
        {"DataModeType", "TIMHIS", "somat:sequential"},
        {"DataModeType", "MS_TIMHIS", "somat:sequential"},
        {"DataModeType", "TAL_1D", "somat:histogram"},
        {"DataModeType", "TAL_2D", "somat:histogram"},
        {"DataModeType", "TIMLEV", "somat:histogram"},
        {"DataModeType", "MSGLOG", "somat:message"},
        {"DataModeType", "BURST", "somat:burst"},
        {"DataModeType", "PEAK_VALLEY", "somat:sequential"},
        {"DataModeType", "RAINFLOW", "somat:rainflow"},
    };
    for (size_t i = 0; i < sizeof legacy / sizeof legacy[0]; i++) {
        const char *v = sie_eff_tag(f, e, -1, legacy[i].tag);
        char t[64];
        copy_trim(t, sizeof t, v);
        if (v && strcmp(t, legacy[i].value) == 0) {
            snprintf(out, n, "%s", legacy[i].schema);
            return;
        }
    }
    const char *dm = sie_eff_tag(f, e, -1, "somat:datamode_type");
    if (!dm)
        dm = sie_eff_tag(f, e, -1, "DataModeType");
    if (dm && (strstr(dm, "rainflow") || strstr(dm, "RAINFLOW")))
        snprintf(out, n, "somat:rainflow");
    else if (dm && (strstr(dm, "matrix") || strstr(dm, "TAL") || strstr(dm, "HIST")))
        snprintf(out, n, "somat:histogram");
    else if (dm && *dm) {
        char t[48];
        copy_trim(t, sizeof t, dm);
        snprintf(out, n, "unknown (datamode %.40s)", t);
    } else
        snprintf(out, n, "unknown");
}

static bool is_known_schema(const char *s)
{
    static const char *const known[] = {"somat:sequential", "somat:message", "somat:burst",
                                        "somat:histogram", "somat:rainflow", NULL};
    for (const char *const *k = known; *k; k++)
        if (strcmp(s, *k) == 0)
            return true;
    return false;
}

static bool time_units(const char *u)
{
    static const char *const t[] = {"s", "sec", "secs", "second", "seconds", "Seconds", "Sec",
                                    NULL};
    for (const char *const *k = t; *k; k++)
        if (strcmp(u, *k) == 0)
            return true;
    return u[0] == 0; /* SIE 0.1 files often leave time units out */
}

static void dim_units(const sie_eff *e, int dim, char *out, size_t n)
{
    const sie_dimdef *d = sie_eff_dim(e, dim);
    const char *u = NULL;
    if (d) {
        u = sie_tags_get(&d->tags, "core:units");
        if (!u)
            u = sie_tags_get(&d->tags, "SIE:units");
        if (!u)
            u = d->units;
    }
    copy_trim(out, n, u);
}

static void describe(sr_sie_file *f, sie_eff *e, sr_sie_channel_info *ci)
{
    memset(ci, 0, sizeof *ci);
    ci->test_id = e->def.test;
    ci->id = e->def.id;
    copy_trim(ci->name, sizeof ci->name, e->def.name ? e->def.name : "");
    find_schema(f, e, ci->schema, sizeof ci->schema);
    dim_units(e, 1, ci->units, sizeof ci->units);
    dim_units(e, 0, ci->time_units, sizeof ci->time_units);
    copy_trim(ci->label, sizeof ci->label, sie_eff_tag(f, e, 1, "core:label"));
    static const char *const fmt_ids[] = {"somat:data_format", "SIE:data_format", NULL};
    copy_trim(ci->data_format, sizeof ci->data_format, first_tag(f, e, -1, fmt_ids));
    ci->range_min = ci->range_max = NAN;
    double v;
    if (parse_num(sie_eff_tag(f, e, 1, "core:range_min"), &v) ||
        parse_num(sie_eff_tag(f, e, 1, "FS_Min"), &v))
        ci->range_min = v;
    if (parse_num(sie_eff_tag(f, e, 1, "core:range_max"), &v) ||
        parse_num(sie_eff_tag(f, e, 1, "FS_Max"), &v))
        ci->range_max = v;
    int nd = 0;
    for (size_t j = 0; j < e->def.ndims; j++)
        if (e->def.dims[j].index + 1 > nd)
            nd = e->def.dims[j].index + 1;
    e->ndims = nd;
    ci->ndims = nd;
    /* data group: the channel's, or a dimension's own (2.4.5) */
    ci->group = e->def.group;
    for (size_t j = 0; j < e->def.ndims; j++)
        if (ci->group < 0 && e->def.dims[j].group >= 0)
            ci->group = e->def.dims[j].group;
    for (size_t b = 0; b < f->nblocks; b++)
        if ((int64_t)f->blocks[b].group == ci->group && sie_block_payload_size(&f->blocks[b]) > 0)
            ci->blocks++;
    ci->samples = -1;
    static const char *const cnt_ids[] = {"core:output_samples", "SampleCount", NULL};
    ci->samples_declared = false;
    if (parse_num(first_tag(f, e, -1, cnt_ids), &v) && v >= 0) {
        ci->samples = (int64_t)v;
        ci->samples_declared = true;
    }
    /* the eDAQ layout tells its sample count from the block sizes alone */
    const sie_dimdef *dv = sie_eff_dim(e, 1);
    const sie_program *fp = dv && dv->has_data ? sie_meta_decoder(&f->meta, dv->decoder) : NULL;
    if (ci->samples < 0 && fp && sie_program_is_fast(fp)) {
        int64_t total = 0;
        for (size_t b = 0; b < f->nblocks; b++)
            if ((int64_t)f->blocks[b].group == ci->group)
                total += sie_program_fast_rows(fp, sie_block_payload_size(&f->blocks[b]));
        ci->samples = total;
    }
    /* sample rate: core:sample_rate, else the time step of dim 0 */
    ci->rate = 0;
    const sie_dimdef *d0 = sie_eff_dim(e, 0);
    const char *rate_tag = sie_eff_tag(f, e, -1, "core:sample_rate");
    if (rate_tag) {
        if (parse_num(rate_tag, &v) && v > 0)
            ci->rate = v; /* "0" marks an irregular (message) channel */
    } else if (d0 && d0->xf.kind == SIE_XF_LINEAR && d0->xf.scale > 0 && time_units(ci->time_units)) {
        double r = 1.0 / d0->xf.scale;
        double rr = nearbyint(r);
        /* 1/0.02 is 49.999999999999996 in binary: report the intended 50 Hz */
        ci->rate = fabs(r - rr) <= 1e-9 * r ? rr : r;
    }
    const sie_dimdef *d1 = sie_eff_dim(e, 1);
    const char *why = NULL;
    char buf[160];
    /* somat:sequential also carries the output of data reduction (peak-valley,
     * event slices) whose dimension 0 is a sequence number, not time */
    const char *dm = sie_eff_tag(f, e, -1, "somat:datamode_type");
    if (!dm)
        dm = sie_eff_tag(f, e, -1, "DataModeType");
    bool reduced = dm && (strstr(dm, "peak_valley") || strstr(dm, "PEAK_VALLEY") ||
                          strstr(dm, "event_slice") || strstr(dm, "EVENT"));
    if (strcmp(ci->schema, "somat:sequential") != 0) {
        snprintf(buf, sizeof buf, "schema %s is not a time history", ci->schema);
        why = buf;
    } else if (reduced) {
        char t[48];
        copy_trim(t, sizeof t, dm);
        snprintf(buf, sizeof buf, "somat:sequential output of %.40s (no time base)", t);
        why = buf;
    } else if (nd < 2 || !d0 || !d1 || !d0->has_data || !d1->has_data)
        why = "a time history needs data for dimensions 0 (time) and 1 (value)";
    else if (!(ci->rate > 0))
        why = "no constant sample rate (core:sample_rate or a time step)";
    else if (!(ci->rate <= SIE_MAX_RATE)) {
        /* 1e308 Hz made every sample position overflow (issue 18) */
        snprintf(buf, sizeof buf, "sample rate %.6g Hz is beyond %.0e Hz (no logger samples "
                 "that fast)", ci->rate, SIE_MAX_RATE);
        why = buf;
    }
    else if (ci->test_id < 0)
        why = "not part of a test";
    else if (d1->xf.kind == SIE_XF_MAP)
        why = "value dimension is an index map";
    ci->convertible = why == NULL;
    if (why)
        snprintf(ci->why_not, sizeof ci->why_not, "%s", why);
}

static sr_status build_channels(sr_sie_file *f, sr_error *err)
{
    const sie_meta *m = &f->meta;
    f->eff = calloc(m->nch ? m->nch : 1, sizeof *f->eff);
    f->info = calloc(m->nch ? m->nch : 1, sizeof *f->info);
    if (!f->eff || !f->info)
        return sr_error_set(err, SR_E_NOMEM, f->src.path, -1, -1, "channel table");
    for (size_t i = 0; i < m->nch; i++) {
        sie_eff e;
        memset(&e, 0, sizeof e);
        sr_status s = resolve(f, &m->ch[i], &e.def, 0, err);
        if (s != SR_OK)
            return s;
        bool has_data = false;
        for (size_t j = 0; j < e.def.ndims; j++)
            has_data |= e.def.dims[j].has_data;
        int64_t grp = e.def.group;
        for (size_t j = 0; j < e.def.ndims; j++)
            if (grp < 0)
                grp = e.def.dims[j].group;
        if (!has_data || grp < 0) { /* abstract: holds metadata for base= */
            eff_free(&e.def);
            continue;
        }
        f->eff[f->nch] = e;
        describe(f, &f->eff[f->nch], &f->info[f->nch]);
        /* every decoder a dimension names must exist */
        for (size_t j = 0; j < e.def.ndims; j++) {
            const sie_dimdef *d = &e.def.dims[j];
            if (d->has_data && !sie_meta_decoder(m, d->decoder)) {
                f->nch++;
                return sr_error_set(err, SR_E_FORMAT, f->src.path, (int64_t)e.def.file_off, -1,
                                    "channel %lld \"%s\" dimension %d uses decoder %lld, which "
                                    "is not defined",
                                    (long long)e.def.id, e.def.name ? e.def.name : "",
                                    d->index, (long long)d->decoder);
            }
        }
        f->nch++;
    }
    f->tests = calloc(m->ntest ? m->ntest : 1, sizeof *f->tests);
    if (!f->tests)
        return sr_error_set(err, SR_E_NOMEM, f->src.path, -1, -1, "test table");
    for (size_t i = 0; i < m->ntest; i++) {
        f->tests[i].id = m->test[i].id;
        const char *st = sie_tags_get(&m->test[i].tags, "core:start_time");
        if (!st)
            st = sie_tags_get(&m->test[i].tags, "StartTime");
        copy_trim(f->tests[i].start_time, sizeof f->tests[i].start_time, st);
    }
    f->ntests = m->ntest;
    return SR_OK;
}

/* Checks that make a file bad input rather than something to report:
 * a channel of a test whose schema nobody defines, a time history whose
 * group holds no block. Under salvage they are reported instead. */
static sr_status check_channels(sr_sie_file *f, sr_error *err)
{
    for (size_t i = 0; i < f->nch; i++) {
        sr_sie_channel_info *ci = &f->info[i];
        if (ci->test_id < 0)
            continue;
        sr_error e;
        sr_error_clear(&e);
        sr_status s = SR_OK;
        if (!is_known_schema(ci->schema))
            s = sr_error_set(&e, SR_E_UNSUPPORTED, f->src.path, (int64_t)f->eff[i].def.file_off,
                             -1, "channel %lld \"%s\": unknown schema \"%s\"",
                             (long long)ci->id, ci->name, ci->schema);
        else if (ci->convertible && ci->blocks == 0 && ci->samples != 0)
            s = sr_error_set(&e, SR_E_FORMAT, f->src.path, (int64_t)f->eff[i].def.file_off, -1,
                             "channel %lld \"%s\" has no data: no block of group %lld",
                             (long long)ci->id, ci->name, (long long)ci->group);
        if (s == SR_OK)
            continue;
        if (!f->opt.salvage) {
            if (err)
                *err = e;
            return s;
        }
        sie_file_problem(f, &e);
        if (ci->convertible) {
            ci->convertible = false;
            snprintf(ci->why_not, sizeof ci->why_not, "%s",
                     s == SR_E_UNSUPPORTED ? "unknown schema" : "no data blocks");
        }
    }
    return SR_OK;
}

static sr_status open_common(sr_sie_file *f, sr_error *err)
{
    sie_meta_init(&f->meta, f->src.path);
    f->damage.truncated_at = -1;
    sie_xml *x;
    sr_status s = sie_xml_new(1, sie_meta_element, &f->meta, &x, err);
    if (s != SR_OK)
        return s;
    sie_block *list = NULL;
    size_t n = 0;
    if (f->opt.use_index && locate_by_index(f, &list, &n)) {
        f->used_index = true;
        for (size_t i = 0; i < n && s == SR_OK; i++)
            s = take_block(f, x, &list[i], err);
        free(list);
    } else {
        s = walk_blocks(f, x, err);
    }
    if (s == SR_OK) {
        sr_error e;
        sr_error_clear(&e);
        s = sie_xml_finish(x, true, &e);
        if (s != SR_OK) {
            e.offset = e.offset >= 0 ? (int64_t)sie_meta_file_offset(&f->meta, (uint64_t)e.offset)
                                     : -1;
            snprintf(e.file, sizeof e.file, "%s", f->src.path);
            if (f->opt.salvage) {
                sie_file_problem(f, &e); /* the unfinished element is dropped */
                s = SR_OK;
            } else if (err) {
                *err = e;
            }
        }
    }
    sie_xml_free(x);
    if (s == SR_OK && f->meta.nmap == 0)
        s = sr_error_set(err, SR_E_FORMAT, f->src.path, 0, -1,
                         "no XML metadata (group 0) block: not an SIE file?");
    if (s == SR_OK)
        s = build_channels(f, err);
    if (s == SR_OK)
        s = check_channels(f, err);
    return s;
}

sr_status sr_sie_open(const char *path, const sr_sie_read_options *opt, sr_sie_file **out,
                      sr_error *err)
{
    *out = NULL;
    sr_sie_file *f = calloc(1, sizeof *f);
    if (!f)
        return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "SIE reader");
    f->opt = opt ? *opt : sr_sie_read_options_default();
    sr_status s = sie_src_open_file(path, &f->src, err);
    if (s == SR_OK)
        s = open_common(f, err);
    if (s != SR_OK) {
        sr_sie_close(f);
        return s;
    }
    *out = f;
    return SR_OK;
}

sr_status sr_sie_open_memory(const void *data, size_t size, const char *name,
                             const sr_sie_read_options *opt, sr_sie_file **out, sr_error *err)
{
    *out = NULL;
    sr_sie_file *f = calloc(1, sizeof *f);
    if (!f)
        return sr_error_set(err, SR_E_NOMEM, name, -1, -1, "SIE reader");
    f->opt = opt ? *opt : sr_sie_read_options_default();
    sie_src_memory(data, size, name, &f->src);
    sr_status s = size == 0 ? sr_error_set(err, SR_E_TRUNCATED, f->src.path, 0, -1,
                                           "empty input, expected SIE blocks")
                            : open_common(f, err);
    if (s != SR_OK) {
        sr_sie_close(f);
        return s;
    }
    *out = f;
    return SR_OK;
}

void sr_sie_close(sr_sie_file *f)
{
    if (!f)
        return;
    for (size_t i = 0; i < f->nch; i++)
        eff_free(&f->eff[i].def);
    free(f->eff);
    free(f->info);
    free(f->tests);
    free(f->blocks);
    for (size_t i = 0; i < f->nproblems; i++)
        free(f->problems[i]);
    free(f->problems);
    sie_meta_free(&f->meta);
    sie_src_close(&f->src);
    free(f);
}

size_t sr_sie_test_count(const sr_sie_file *f)
{
    return f->ntests;
}

const sr_sie_test_info *sr_sie_test_at(const sr_sie_file *f, size_t i)
{
    return i < f->ntests ? &f->tests[i] : NULL;
}

size_t sr_sie_channel_count(const sr_sie_file *f)
{
    return f->nch;
}

const sr_sie_channel_info *sr_sie_channel_at(const sr_sie_file *f, size_t i)
{
    return i < f->nch ? &f->info[i] : NULL;
}

long sr_sie_channel_find(const sr_sie_file *f, int64_t id)
{
    for (size_t i = 0; i < f->nch; i++)
        if (f->info[i].id == id)
            return (long)i;
    return -1;
}

const char *sr_sie_channel_tag(const sr_sie_file *f, size_t i, int dim, const char *id)
{
    return i < f->nch ? sie_eff_tag(f, &f->eff[i], dim, id) : NULL;
}
