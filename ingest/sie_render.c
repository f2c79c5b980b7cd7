/* sie_render.c — the data rendering algorithm of HBM "The SIE Format" 2.5:
 * for every block of the channel's group, run the decoder of each
 * dimension on the payload, take element v_d of every output vector, apply
 * the dimension's xform (linear value*scale + offset, or an index lookup
 * into another channel's dimension), and append the row. Streams block by
 * block; the CRC of each data block is checked here, as it is read. */
#include "sie_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SIE_MAX_DECODERS_PER_CHANNEL 8
#define SIE_MAX_MAP_DEPTH 4

typedef struct lut {
    double *v;
    size_t n;
} lut;

typedef struct collect {
    double *v;
    size_t n, cap;   /* doubles */
    int ndims;
    int want_dim;    /* -1: every dimension */
} collect;

static sr_status collect_cb(void *user, const double *scans, size_t n, int ndims, sr_error *err)
{
    collect *c = user;
    size_t per = c->want_dim < 0 ? (size_t)ndims : 1;
    if (c->n + n * per > c->cap) {
        size_t cap = c->cap ? c->cap : 4096;
        while (cap < c->n + n * per)
            cap *= 2;
        double *v = realloc(c->v, cap * sizeof *v);
        if (!v)
            return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "decoded scans");
        c->v = v;
        c->cap = cap;
    }
    if (c->want_dim < 0) {
        memcpy(c->v + c->n, scans, n * (size_t)ndims * sizeof *scans);
    } else {
        for (size_t i = 0; i < n; i++)
            c->v[c->n + i] = scans[i * (size_t)ndims + (size_t)c->want_dim];
    }
    c->n += n * per;
    c->ndims = ndims;
    return SR_OK;
}

/* Column map_dim of channel map_ch, as the lookup table of an index map. */
static sr_status load_lut(sr_sie_file *f, const sie_xf *xf, lut *out, sr_error *err)
{
    long k = sr_sie_channel_find(f, xf->map_ch);
    if (k < 0)
        return sr_error_set(err, SR_E_FORMAT, f->src.path, -1, -1,
                            "index map refers to channel %lld, which has no data",
                            (long long)xf->map_ch);
    if (f->decode_depth >= SIE_MAX_MAP_DEPTH)
        return sr_error_set(err, SR_E_FORMAT, f->src.path, -1, -1,
                            "index maps nested deeper than %d (a loop?)", SIE_MAX_MAP_DEPTH);
    if (xf->map_dim >= f->eff[k].ndims)
        return sr_error_set(err, SR_E_FORMAT, f->src.path, -1, -1,
                            "index map refers to dimension %d of channel %lld, which has %d",
                            xf->map_dim, (long long)xf->map_ch, f->eff[k].ndims);
    collect c = {.want_dim = xf->map_dim};
    f->decode_depth++;
    sr_status s = sr_sie_decode_stream(f, (size_t)k, collect_cb, &c, err);
    f->decode_depth--;
    if (s != SR_OK) {
        free(c.v);
        return s;
    }
    out->v = c.v;
    out->n = c.n;
    return SR_OK;
}

/* The eDAQ time history: one fast-layout decoder, v0 -> time, v1 -> value,
 * no or linear xforms. NULL when channel i is anything else; else its
 * program, with the xforms in xf (scale0, offset0, scale1, offset1) and
 * has[d] = dimension d has one. */
static const sie_program *fused_program(const sr_sie_file *f, size_t i, double xf[4], bool has[2])
{
    const sie_eff *e = &f->eff[i];
    if (e->ndims != 2)
        return NULL;
    const sie_dimdef *d0 = sie_eff_dim(e, 0), *d1 = sie_eff_dim(e, 1);
    if (!d0 || !d1 || !d0->has_data || !d1->has_data || d0->v != 0 || d1->v != 1)
        return NULL;
    const sie_program *p = sie_meta_decoder(&f->meta, d0->decoder);
    if (!p || p != sie_meta_decoder(&f->meta, d1->decoder) || !sie_program_is_fast(p))
        return NULL;
    if ((d0->xf.kind != SIE_XF_NONE && d0->xf.kind != SIE_XF_LINEAR) ||
        (d1->xf.kind != SIE_XF_NONE && d1->xf.kind != SIE_XF_LINEAR))
        return NULL;
    has[0] = d0->xf.kind == SIE_XF_LINEAR;
    has[1] = d1->xf.kind == SIE_XF_LINEAR;
    xf[0] = has[0] ? d0->xf.scale : 1;
    xf[1] = has[0] ? d0->xf.offset : 0;
    xf[2] = has[1] ? d1->xf.scale : 1;
    xf[3] = has[1] ? d1->xf.offset : 0;
    return p;
}

bool sr_sie_channel_int16(const sr_sie_file *f, size_t i, double *scale, double *offset,
                          bool *has)
{
    double xf[4];
    bool h[2];
    const sie_program *p = i < f->nch ? fused_program(f, i, xf, h) : NULL;
    if (!p || !sie_program_fast_int16(p))
        return false;
    *scale = xf[2];
    *offset = xf[3];
    *has = h[1];
    return true;
}

/* Every block of a fused channel (CRC checked as it is read, damage
 * handled as the general path does) handed to fn with its payload and
 * row count. */
typedef sr_status (*fused_fn)(void *ctx, const unsigned char *payload, int64_t rows,
                              sr_error *err);

/* One block of fused channel i after its load (blkp NULL and bs/e2 the
 * failure when the load failed): handed to fn, or, under salvage, a damaged
 * block recorded and skipped (SR_OK); otherwise the error. */
static sr_status fused_block(sr_sie_file *f, size_t i, const sie_program *p, const sie_block *blk,
                             const unsigned char *blkp, sr_status bs, sr_error *e2,
                             sie_rows *tmp, fused_fn fn, void *ctx, sr_error *err)
{
    const sie_eff *e = &f->eff[i];
    const sr_sie_channel_info *ci = &f->info[i];
    int64_t rows_in = blkp ? sie_program_fast_rows(p, sie_block_payload_size(blk)) : 0;
    if (blkp && sie_block_payload_size(blk) < 8 && rows_in == 0) {
        /* shorter than the sample index: the general path names the byte */
        int64_t at;
        char why[300];
        bs = sie_program_run(p, blkp + 12, sie_block_payload_size(blk), tmp, &at, why,
                             sizeof why);
        if (bs != SR_OK)
            sr_error_set(e2, bs, f->src.path, (int64_t)(blk->offset + 12 + (uint64_t)(at > 0 ? at : 0)),
                         -1, "channel %lld \"%s\", block at offset %llu: %s",
                         (long long)e->def.id, ci->name, (unsigned long long)blk->offset, why);
    }
    if (bs != SR_OK) {
        if (!f->opt.salvage) {
            if (err)
                *err = *e2;
            return bs;
        }
        if (f->decode_depth == 0) {
            sie_file_problem(f, e2);
            f->damage.skipped++;
        }
        return SR_OK;
    }
    return fn(ctx, blkp + 12, rows_in, err);
}

static sr_status fused_blocks(sr_sie_file *f, size_t i, const sie_program *p, fused_fn fn,
                              void *ctx, int64_t *block_off, sr_error *err)
{
    const sr_sie_channel_info *ci = &f->info[i];
    sie_rows tmp;
    memset(&tmp, 0, sizeof tmp);
    sr_status s = SR_OK;
    for (size_t b = 0; b < f->nblocks && s == SR_OK; b++) {
        const sie_block *blk = &f->blocks[b];
        if ((int64_t)blk->group != ci->group || sie_block_payload_size(blk) == 0)
            continue;
        sr_error e2;
        sr_error_clear(&e2);
        sr_status bs;
        const unsigned char *blkp = sie_block_load(&f->src, blk, f->opt.verify_crc, &bs, &e2);
        if (block_off)
            *block_off = (int64_t)blk->offset;
        s = fused_block(f, i, p, blk, blkp, bs, &e2, &tmp, fn, ctx, err);
    }
    sie_rows_free(&tmp);
    return s;
}

enum { CHUNK = 4096 };     /* rows per callback: 64 KB of scans stay in cache */

typedef struct scans_ctx {
    const sie_program *p;
    const double *xf;
    const bool *has;
    double *scans;
    sr_sie_scan_cb cb;
    void *user;
} scans_ctx;

static sr_status scans_block(void *ctx, const unsigned char *payload, int64_t rows, sr_error *err)
{
    scans_ctx *c = ctx;
    sr_status s = SR_OK;
    for (int64_t r = 0; r < rows && s == SR_OK; r += CHUNK) {
        size_t cnt = rows - r < CHUNK ? (size_t)(rows - r) : CHUNK;
        sie_program_fast_scans(c->p, payload, (size_t)r, cnt, c->xf, c->has, c->scans);
        s = c->cb(c->user, c->scans, cnt, 2, err);
    }
    return s;
}

/* Which decoder, value slot and transform feed each dimension: the distinct
 * decoders are run once per block however many dimensions share them, and
 * index-map tables are loaded up front, out of the block loop. */
static sr_status plan_dims(sr_sie_file *f, const sie_eff *e, int nd, const sie_program **progs,
                           int *nprog, int *slot, int *vidx, const sie_xf **xf, lut *luts,
                           sr_error *err)
{
    sr_status s = SR_OK;
    for (int d = 0; d < nd; d++) {
        const sie_dimdef *dd = sie_eff_dim(e, d);
        slot[d] = -1;
        if (!dd || !dd->has_data)
            continue;
        const sie_program *p = sie_meta_decoder(&f->meta, dd->decoder);
        int k;
        for (k = 0; k < *nprog && progs[k] != p; k++)
            ;
        if (k == *nprog) {
            if (*nprog == SIE_MAX_DECODERS_PER_CHANNEL) {
                s = sr_error_set(err, SR_E_UNSUPPORTED, f->src.path, (int64_t)e->def.file_off, -1,
                                 "channel %lld uses more than %d decoders",
                                 (long long)e->def.id, SIE_MAX_DECODERS_PER_CHANNEL);
                return s;
            }
            progs[(*nprog)++] = p;
        }
        slot[d] = k;
        vidx[d] = dd->v;
        if (dd->v >= sie_program_width(p)) {
            s = sr_error_set(err, SR_E_FORMAT, f->src.path, (int64_t)e->def.file_off, -1,
                             "channel %lld dimension %d takes v%d of decoder %lld, which "
                             "emits only v0..v%d",
                             (long long)e->def.id, d, dd->v, (long long)dd->decoder,
                             sie_program_width(p) - 1);
            return s;
        }
        xf[d] = dd->xf.kind != SIE_XF_NONE ? &dd->xf : NULL;
        if (xf[d] && xf[d]->kind == SIE_XF_MAP && (s = load_lut(f, xf[d], &luts[d], err)) != SR_OK)
            return s;
    }
    return s;
}

/* Runs every decoder of the channel over one block; they must agree on the
 * row count, which goes to *nrows. A failure is described in e2. */
static sr_status run_decoders(sr_sie_file *f, const sie_eff *e, const sr_sie_channel_info *ci,
                              const sie_block *blk, const unsigned char *blkp,
                              const sie_program *const *progs, int nprog, sie_rows *rows,
                              sr_status bs, size_t *nrows, sr_error *e2)
{
    size_t n = 0;
    for (int k = 0; k < nprog && bs == SR_OK; k++) {
        int64_t at;
        char why[300];
        bs = sie_program_run(progs[k], blkp + 12, sie_block_payload_size(blk), &rows[k], &at,
                             why, sizeof why);
        if (bs != SR_OK) {
            sr_error_set(e2, bs, f->src.path,
                         at >= 0 ? (int64_t)(blk->offset + 12 + (uint64_t)at)
                                 : (int64_t)blk->offset,
                         -1, "channel %lld \"%s\", block at offset %llu: %s",
                         (long long)e->def.id, ci->name, (unsigned long long)blk->offset,
                         why);
        } else if (k > 0 && rows[k].n != n) {
            bs = sr_error_set(e2, SR_E_FORMAT, f->src.path, (int64_t)blk->offset, -1,
                              "channel %lld: its decoders give %zu and %zu rows for one "
                              "block",
                              (long long)e->def.id, n, rows[k].n);
        }
        n = rows[k].n;
    }
    *nrows = n;
    return bs;
}

/* Interleaves the block's rows into n scans of nd values, applying each
 * dimension's transform; a dimension without data reads NaN. One tight loop
 * per dimension and transform kind (the hot path: no calls per sample). */
static inline void fill_scans(double *scans, size_t n, int nd, const int *slot, const int *vidx,
                              const sie_xf *const *xf, const lut *luts, const sie_rows *rows)
{
    for (int d = 0; d < nd; d++) {
        double *o = scans + d;
        if (slot[d] < 0) {
            for (size_t r = 0; r < n; r++)
                o[r * (size_t)nd] = NAN;
            continue;
        }
        const sie_rows *rw = &rows[slot[d]];
        const double *src = rw->v + vidx[d];
        size_t w = (size_t)rw->width;
        const sie_xf *x = xf[d];
        if (!x) {
            for (size_t r = 0; r < n; r++)
                o[r * (size_t)nd] = src[r * w];
        } else if (x->kind == SIE_XF_LINEAR) {
            double sc = x->scale, of = x->offset;
            for (size_t r = 0; r < n; r++)
                o[r * (size_t)nd] = src[r * w] * sc + of;
        } else {
            const lut *l = &luts[d];
            for (size_t r = 0; r < n; r++) {
                double k = src[r * w];
                o[r * (size_t)nd] = k >= 0 && k < (double)l->n ? l->v[(size_t)k] : NAN;
            }
        }
    }
}

sr_status sr_sie_decode_stream(sr_sie_file *f, size_t i, sr_sie_scan_cb cb, void *user,
                               sr_error *err)
{
    if (i >= f->nch)
        return sr_error_set(err, SR_E_INVALID, f->src.path, -1, -1, "no channel %zu", i);
    const sie_eff *e = &f->eff[i];
    const sr_sie_channel_info *ci = &f->info[i];
    int nd = e->ndims;
    /* per dimension: which decoder slot, v, xform */
    const sie_program *progs[SIE_MAX_DECODERS_PER_CHANNEL];
    int nprog = 0;
    size_t ndz = nd > 0 ? (size_t)nd : 1;
    int *slot = calloc(ndz, sizeof *slot);
    int *vidx = calloc(ndz, sizeof *vidx);
    const sie_xf **xf = calloc(ndz, sizeof *xf);
    lut *luts = calloc(ndz, sizeof *luts);
    sie_rows rows[SIE_MAX_DECODERS_PER_CHANNEL];
    memset(rows, 0, sizeof rows);
    double *scans = NULL;
    size_t cap_scans = 0;
    sr_status s = SR_OK;
    if (!slot || !vidx || !xf || !luts) {
        s = sr_error_set(err, SR_E_NOMEM, f->src.path, -1, -1, "decoder state");
        goto done;
    }
    s = plan_dims(f, e, nd, progs, &nprog, slot, vidx, xf, luts, err);
    if (s != SR_OK)
        goto done;
    /* The eDAQ time history: decoded straight into cache-sized chunks of
     * scans, no intermediate rows. */
    double fxf[4] = {1, 0, 1, 0};
    bool fhas[2] = {false, false};
    bool fused = fused_program(f, i, fxf, fhas) != NULL;
    if (fused && !(scans = malloc(2 * CHUNK * sizeof *scans))) {
        s = sr_error_set(err, SR_E_NOMEM, f->src.path, -1, -1, "decoded scans");
        goto done;
    }
    if (fused) {
        scans_ctx sc = {progs[0], fxf, fhas, scans, cb, user};
        s = fused_blocks(f, i, progs[0], scans_block, &sc, NULL, err);
    }
    for (size_t b = 0; !fused && b < f->nblocks && s == SR_OK; b++) {
        const sie_block *blk = &f->blocks[b];
        if ((int64_t)blk->group != ci->group || sie_block_payload_size(blk) == 0)
            continue;
        sr_error e2;
        sr_error_clear(&e2);
        sr_status bs;
        const unsigned char *blkp = sie_block_load(&f->src, blk, f->opt.verify_crc, &bs, &e2);
        size_t n = 0;
        bs = run_decoders(f, e, ci, blk, blkp, progs, nprog, rows, bs, &n, &e2);
        if (bs != SR_OK) {
            if (!f->opt.salvage) {
                if (err)
                    *err = e2;
                s = bs;
                break;
            }
            if (f->decode_depth == 0) {
                sie_file_problem(f, &e2);
                f->damage.skipped++;
            }
            continue;
        }
        if (n == 0)
            continue;
        if (n * (size_t)nd > cap_scans) {
            double *ns = realloc(scans, n * (size_t)nd * sizeof *ns);
            if (!ns) {
                s = sr_error_set(err, SR_E_NOMEM, f->src.path, -1, -1, "decoded scans");
                break;
            }
            scans = ns;
            cap_scans = n * (size_t)nd;
        }
        fill_scans(scans, n, nd, slot, vidx, xf, luts, rows);
        s = cb(user, scans, n, nd, err);
    }
done:
    for (int k = 0; k < SIE_MAX_DECODERS_PER_CHANNEL; k++)
        sie_rows_free(&rows[k]);
    if (luts)
        for (int d = 0; d < nd; d++)
            free(luts[d].v);
    free(luts);
    free(slot);
    free(vidx);
    free(xf);
    free(scans);
    return s;
}

sr_status sr_sie_decode(sr_sie_file *f, size_t i, double **scans, int64_t *nscans, sr_error *err)
{
    *scans = NULL;
    *nscans = 0;
    collect c = {.want_dim = -1};
    sr_status s = sr_sie_decode_stream(f, i, collect_cb, &c, err);
    if (s != SR_OK) {
        free(c.v);
        return s;
    }
    int nd = f->eff[i].ndims;
    *scans = c.v;
    *nscans = nd > 0 ? (int64_t)(c.n / (size_t)nd) : 0;
    if (f->decode_depth == 0 && i < f->nch)
        f->info[i].samples = *nscans;
    return SR_OK;
}

/* ---- values-only streaming (sr_sie_decode_values_stream) ---- */

enum { VCHUNK = 4096 };    /* values per callback: 32 KB, the size of L1d */

typedef struct values_ctx {
    const sie_program *p;
    double xf[4];
    bool has[2];
    double *v, *t;         /* reusable buffers */
    size_t cap;
    sr_sie_values_cb cb;
    void *user;
    int64_t block_off;     /* of the block being rendered (set by the block loop) */
} values_ctx;

static sr_status values_block(void *ctx, const unsigned char *payload, int64_t rows,
                              sr_error *err)
{
    values_ctx *c = ctx;
    double first = sie_program_fast_index(c->p, payload);
    sr_status s = SR_OK;
    for (int64_t r = 0; r < rows && s == SR_OK; r += VCHUNK) {
        size_t cnt = rows - r < VCHUNK ? (size_t)(rows - r) : VCHUNK;
        sie_program_fast_values(c->p, payload, (size_t)r, cnt, c->xf[2], c->xf[3], c->has[1],
                                c->v);
        /* index0 + k is the same exact integer sum sie_program_fast_scans
         * forms as (first + from) + k */
        sr_sie_values ch = {c->v, cnt, NULL, first + (double)r, c->xf[0], c->xf[1],
                            c->block_off, r == 0};
        s = c->cb(c->user, &ch, err);
    }
    return s;
}

/* Any other layout: the general decoder, dimensions 0 and 1 split out. */
static sr_status values_split(void *user, const double *scans, size_t n, int nd, sr_error *err)
{
    values_ctx *c = user;
    if (n > c->cap) {
        double *v = realloc(c->v, n * sizeof *v), *t = v ? realloc(c->t, n * sizeof *t) : NULL;
        if (v)
            c->v = v;
        if (!v || !t)
            return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "decoded values");
        c->t = t;
        c->cap = n;
    }
    for (size_t k = 0; k < n; k++) {
        c->t[k] = scans[k * (size_t)nd];
        c->v[k] = scans[k * (size_t)nd + 1];
    }
    sr_sie_values ch = {c->v, n, c->t, n ? c->t[0] : 0, 1, 0, -1, true};
    return c->cb(c->user, &ch, err);
}

sr_status sr_sie_decode_values_stream(sr_sie_file *f, size_t i, sr_sie_values_cb cb,
                                      void *user, sr_error *err)
{
    if (i >= f->nch)
        return sr_error_set(err, SR_E_INVALID, f->src.path, -1, -1, "no channel %zu", i);
    if (f->eff[i].ndims < 2)
        return sr_error_set(err, SR_E_INVALID, f->src.path, (int64_t)f->eff[i].def.file_off, -1,
                            "channel %lld \"%s\" has %d dimension(s), a time history needs 2",
                            (long long)f->eff[i].def.id, f->info[i].name, f->eff[i].ndims);
    values_ctx c;
    memset(&c, 0, sizeof c);
    c.cb = cb;
    c.user = user;
    c.p = fused_program(f, i, c.xf, c.has);
    sr_status s;
    if (c.p) {
        if (!(c.v = malloc(VCHUNK * sizeof *c.v)))
            return sr_error_set(err, SR_E_NOMEM, f->src.path, -1, -1, "decoded values");
        s = fused_blocks(f, i, c.p, values_block, &c, &c.block_off, err);
    } else {
        s = sr_sie_decode_stream(f, i, values_split, &c, err);
    }
    free(c.v);
    free(c.t);
    return s;
}

/* ---- one pass over every channel of a test (sr_sie_decode_values_all) ---- */

/* Bytes per pread of the one-pass walk: 16 blocks of the eDAQ's 64 KB, few
 * system calls, and small enough that a window's blocks are still in the
 * L2/L3 cache when their CRC and values are computed right after the copy. */
enum { SEQ_WINDOW = 1u << 20 };

typedef struct all_one {
    values_ctx c;          /* c.user points back here */
    size_t i;              /* channel index */
    sr_sie_values_all_cb cb;
    void *user;
} all_one;

static sr_status all_tramp(void *user, const sr_sie_values *chunk, sr_error *err)
{
    all_one *o = user;
    return o->cb(o->user, o->i, chunk, err);
}

static bool all_wanted(const sr_sie_file *f, size_t i, int64_t test_id)
{
    return f->info[i].test_id == test_id && f->info[i].convertible && f->eff[i].ndims >= 2;
}

sr_status sr_sie_decode_values_all(sr_sie_file *f, int64_t test_id, sr_sie_values_all_cb cb,
                                   void *user, sr_error *err)
{
    size_t nz = f->nch ? f->nch : 1;
    all_one *fast = calloc(nz, sizeof *fast);
    all_one *slow = calloc(nz, sizeof *slow);
    double *vbuf = malloc(VCHUNK * sizeof *vbuf);
    size_t nfast = 0, nslow = 0;
    sr_status s = SR_OK;
    sie_rows tmp;
    memset(&tmp, 0, sizeof tmp);
    sie_seq q;
    sie_seq_init(&q, &f->src, SEQ_WINDOW);
    if (!fast || !slow || !vbuf) {
        s = sr_error_set(err, SR_E_NOMEM, f->src.path, -1, -1, "decoded values");
        goto done;
    }
    for (size_t i = 0; i < f->nch; i++) {
        if (!all_wanted(f, i, test_id))
            continue;
        all_one o;
        memset(&o, 0, sizeof o);
        o.i = i;
        o.cb = cb;
        o.user = user;
        o.c.p = fused_program(f, i, o.c.xf, o.c.has);
        o.c.v = vbuf; /* chunks are handed over one at a time: one buffer */
        o.c.cb = all_tramp;
        if (o.c.p)
            fast[nfast++] = o;
        else
            slow[nslow++] = o;
    }
    for (size_t k = 0; k < nfast; k++)
        fast[k].c.user = &fast[k];
    /* the eDAQ layout: every block once, in file order, through the window */
    for (size_t b = 0; b < f->nblocks && nfast && s == SR_OK; b++) {
        const sie_block *blk = &f->blocks[b];
        if (sie_block_payload_size(blk) == 0)
            continue;
        const unsigned char *blkp = NULL;
        bool loaded = false;
        sr_status bs = SR_OK;
        sr_error e2;
        sr_error_clear(&e2);
        for (size_t k = 0; k < nfast && s == SR_OK; k++) {
            if (f->info[fast[k].i].group != (int64_t)blk->group)
                continue;
            if (!loaded) {
                blkp = sie_seq_block(&q, blk, f->opt.verify_crc, &bs, &e2);
                loaded = true;
            }
            sr_error e3 = e2; /* fused_block may rewrite it: keep the load's */
            fast[k].c.block_off = (int64_t)blk->offset;
            s = fused_block(f, fast[k].i, fast[k].c.p, blk, blkp, bs, &e3, &tmp, values_block,
                            &fast[k].c, err);
        }
    }
    /* any other layout: the per-channel path */
    for (size_t k = 0; k < nslow && s == SR_OK; k++)
        s = sr_sie_decode_values_stream(f, slow[k].i, all_tramp, &slow[k], err);
done:
    sie_seq_free(&q);
    sie_rows_free(&tmp);
    free(vbuf);
    free(fast);
    free(slow);
    return s;
}
