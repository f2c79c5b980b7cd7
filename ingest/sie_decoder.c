/* sie_decoder.c — decoder programs of the SIE data-description language.
 *
 * HBM "The SIE Format" 2.4.3: <read> (int/uint of 8-64 bits, float of 32/64
 * bits, raw octets, big or little endian, optional value= assertion),
 * <loop> (optional var/start/end/increment), <if condition>, <set>,
 * <seek from= offset=> and <sample/> which emits [v0 ... vN].
 * Semantics fixed by HBM's decoder tests (realdata/sie/decoders):
 *   - a loop with var but no start counts from the variable's current value
 *     ("th16-big": v0 read from the header, then incremented per sample);
 *   - the end test is made before each pass: var < end for increment >= 0,
 *     var > end for a negative increment ("bit-decoder-1": 7 down to 0);
 *   - a loop without end runs until the payload is used up; a trailing piece
 *     too short for a whole item is ignored ("th16-big": one byte of trash);
 *   - a read without endian is little-endian; without type it is raw.
 * Anywhere else a read past the payload is an error naming the payload byte
 * (stricter than HBM's library, which stops silently: the issue asks for
 * the error). A program is compiled once per decoder; the eDAQ time-history
 * layout "u64 index, then loop var=v0 { read v1; sample }" is recognised at
 * compile time and run by a direct conversion loop. */
#include "sie_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { OP_READ, OP_SET, OP_SAMPLE, OP_SEEK, OP_LOOP, OP_IF };
enum { RT_INT, RT_UINT, RT_FLOAT, RT_RAW };
enum { SK_START, SK_CUR, SK_END };

#define SIE_MAX_OPS 4096
#define SIE_MAX_NEST 32

typedef struct op {
    int kind;
    int var;                 /* READ/SET/LOOP variable slot, -1 none */
    int rtype, bits;         /* READ */
    bool big;
    bool has_octets;
    sie_expr octets;         /* READ raw length in bytes */
    bool has_value;
    sie_expr value;          /* READ assertion, SET value, SEEK offset, IF condition */
    int from;                /* SEEK */
    bool has_start, has_end;
    sie_expr start, end, incr; /* LOOP */
    struct op *body;
    size_t nbody;
} op;

struct sie_program {
    op *ops;
    size_t nops;
    sie_symtab sym;
    int width;
    int nvars;
    /* fast path: header read + counted loop of one value */
    bool fast;
    int f_hdr_bytes;         /* bytes of the index header */
    int f_hdr_type;
    bool f_hdr_big;
    int f_val_type, f_val_bits;
    bool f_val_big;
};

/* ---- compile ---- */

typedef struct cctx {
    sie_symtab *sym;
    char *why;
    size_t whysz;
    size_t count;
    bool failed;
} cctx;

static void cfail(cctx *c, const sie_node *n, const char *fmt, const char *arg)
{
    if (c->failed)
        return;
    char msg[300];
    snprintf(msg, sizeof msg, fmt, arg ? arg : "");
    snprintf(c->why, c->whysz, "<%.20s> at XML byte %llu: %.220s", n->name,
             (unsigned long long)n->xml_off, msg);
    c->failed = true;
}

static bool cexpr(cctx *c, const sie_node *n, const char *attr, sie_expr *out)
{
    const char *t = sie_node_attr(n, attr);
    char why[200];
    if (sie_expr_compile(t, c->sym, out, why, sizeof why) != SR_OK) {
        char msg[240];
        snprintf(msg, sizeof msg, "%.20s=: %.200s", attr, why);
        cfail(c, n, "%s", msg);
        return false;
    }
    return true;
}

static int cvar(cctx *c, const sie_node *n, const char *name)
{
    if (!name || !*name)
        return -1;
    int s = sie_sym_slot(c->sym, name);
    if (s < 0)
        cfail(c, n, "out of memory", NULL);
    return s;
}

static void free_ops(op *ops, size_t n);

static bool compile_list(cctx *c, const sie_node *parent, op **out, size_t *nout, int nest);

/* The octet count or bit width of a read: raw reads are measured in whole
 * octets (bits= is accepted when it divides by 8), typed reads only in the
 * widths the machine can load directly. */
static bool compile_read_width(cctx *c, const sie_node *n, op *o, const char *bits)
{
    if (o->rtype == RT_RAW) {
        if (!o->has_octets && bits) {
            int b = atoi(bits);
            if (b <= 0 || b % 8) {
                cfail(c, n, "raw read of %s bits (must be a whole number of octets)", bits);
                return false;
            }
            o->has_octets = true;
            char num[32];
            snprintf(num, sizeof num, "%d", b / 8);
            sie_expr_compile(num, c->sym, &o->octets, NULL, 0);
        }
        if (!o->has_octets) {
            cfail(c, n, "raw read without octets=", NULL);
            return false;
        }
    } else {
        o->bits = bits ? atoi(bits) : 0;
        bool ok = o->rtype == RT_FLOAT ? (o->bits == 32 || o->bits == 64)
                                       : (o->bits == 8 || o->bits == 16 || o->bits == 32 ||
                                          o->bits == 64);
        if (!ok) {
            cfail(c, n, "unsupported read of %s bits", bits ? bits : "(missing)");
            return false;
        }
    }
    return true;
}

/* <read var= type= bits= endian= octets= value=>: type and byte order first,
 * then the width, then the optional value= transform. */
static bool compile_read(cctx *c, const sie_node *n, op *o)
{
    o->kind = OP_READ;
    o->var = cvar(c, n, sie_node_attr(n, "var"));
    const char *type = sie_node_attr(n, "type");
    const char *bits = sie_node_attr(n, "bits");
    const char *endian = sie_node_attr(n, "endian");
    if (!type || strcmp(type, "raw") == 0)
        o->rtype = RT_RAW;
    else if (strcmp(type, "int") == 0)
        o->rtype = RT_INT;
    else if (strcmp(type, "uint") == 0)
        o->rtype = RT_UINT;
    else if (strcmp(type, "float") == 0)
        o->rtype = RT_FLOAT;
    else {
        cfail(c, n, "unknown read type \"%.40s\" (int, uint, float or raw)", type);
        return false;
    }
    if (endian && strcmp(endian, "big") == 0)
        o->big = true;
    else if (endian && strcmp(endian, "little") != 0) {
        cfail(c, n, "unknown endian \"%.40s\" (big or little)", endian);
        return false;
    }
    if (sie_node_attr(n, "octets")) {
        o->has_octets = true;
        if (!cexpr(c, n, "octets", &o->octets))
            return false;
    }
    if (!compile_read_width(c, n, o, bits))
        return false;
    if (sie_node_attr(n, "value")) {
        o->has_value = true;
        if (!cexpr(c, n, "value", &o->value))
            return false;
    }
    return true;
}

/* <set var= value=>: both attributes are required. */
static bool compile_set(cctx *c, const sie_node *n, op *o)
{
    o->kind = OP_SET;
    o->var = cvar(c, n, sie_node_attr(n, "var"));
    if (o->var < 0) {
        cfail(c, n, "set without var=", NULL);
        return false;
    }
    if (!sie_node_attr(n, "value")) {
        cfail(c, n, "set without value=", NULL);
        return false;
    }
    o->has_value = true;
    return cexpr(c, n, "value", &o->value);
}

/* <seek from= offset=>: from= defaults to the current position. */
static bool compile_seek(cctx *c, const sie_node *n, op *o)
{
    o->kind = OP_SEEK;
    const char *from = sie_node_attr(n, "from");
    if (!from || strcmp(from, "current") == 0)
        o->from = SK_CUR;
    else if (strcmp(from, "start") == 0)
        o->from = SK_START;
    else if (strcmp(from, "end") == 0)
        o->from = SK_END;
    else {
        cfail(c, n, "seek from \"%.40s\" (start, current or end)", from);
        return false;
    }
    if (!sie_node_attr(n, "offset")) {
        cfail(c, n, "seek without offset=", NULL);
        return false;
    }
    o->has_value = true;
    return cexpr(c, n, "offset", &o->value);
}

/* <loop var= start= end= increment=>: the bounds are optional and the
 * increment defaults to 1; an end= needs a variable to compare against. */
static bool compile_loop_head(cctx *c, const sie_node *n, op *o)
{
    o->kind = OP_LOOP;
    o->var = cvar(c, n, sie_node_attr(n, "var"));
    if (sie_node_attr(n, "start")) {
        o->has_start = true;
        if (!cexpr(c, n, "start", &o->start))
            return false;
    }
    if (sie_node_attr(n, "end")) {
        o->has_end = true;
        if (!cexpr(c, n, "end", &o->end))
            return false;
    }
    if (sie_node_attr(n, "increment")) {
        if (!cexpr(c, n, "increment", &o->incr))
            return false;
    } else {
        sie_expr_compile("1", c->sym, &o->incr, NULL, 0);
    }
    if (o->has_end && o->var < 0) {
        cfail(c, n, "loop with end= but no var=", NULL);
        return false;
    }
    return true;
}

/* <if condition=>: the condition is required. */
static bool compile_if_head(cctx *c, const sie_node *n, op *o)
{
    o->kind = OP_IF;
    if (!sie_node_attr(n, "condition")) {
        cfail(c, n, "if without condition=", NULL);
        return false;
    }
    o->has_value = true;
    if (!cexpr(c, n, "condition", &o->value))
        return false;
    return true;
}

static bool compile_op(cctx *c, const sie_node *n, op *o, int nest)
{
    memset(o, 0, sizeof *o);
    o->var = -1;
    if (++c->count > SIE_MAX_OPS) {
        cfail(c, n, "decoder has more than 4096 operations", NULL);
        return false;
    }
    const char *name = n->name;
    if (strcmp(name, "read") == 0)
        return compile_read(c, n, o);
    if (strcmp(name, "set") == 0)
        return compile_set(c, n, o);
    if (strcmp(name, "sample") == 0) {
        o->kind = OP_SAMPLE;
        return true;
    }
    if (strcmp(name, "seek") == 0)
        return compile_seek(c, n, o);
    if (strcmp(name, "loop") == 0 || strcmp(name, "if") == 0) {
        if (nest >= SIE_MAX_NEST) {
            cfail(c, n, "loops and ifs nested deeper than 32", NULL);
            return false;
        }
        bool ok = name[0] == 'l' ? compile_loop_head(c, n, o) : compile_if_head(c, n, o);
        if (!ok)
            return false;
        return compile_list(c, n, &o->body, &o->nbody, nest + 1);
    }
    cfail(c, n, "unknown decoder operation", NULL);
    return false;
}

static bool compile_list(cctx *c, const sie_node *parent, op **out, size_t *nout, int nest)
{
    *out = NULL;
    *nout = 0;
    if (parent->nkid == 0)
        return true;
    op *ops = calloc(parent->nkid, sizeof *ops);
    if (!ops) {
        cfail(c, parent, "out of memory", NULL);
        return false;
    }
    for (size_t i = 0; i < parent->nkid; i++) {
        if (!compile_op(c, parent->kid[i], &ops[i], nest)) {
            free_ops(ops, i + 1);
            return false;
        }
    }
    *out = ops;
    *nout = parent->nkid;
    return true;
}

static void free_ops(op *ops, size_t n)
{
    if (!ops)
        return;
    for (size_t i = 0; i < n; i++) {
        sie_expr_free(&ops[i].octets);
        sie_expr_free(&ops[i].value);
        sie_expr_free(&ops[i].start);
        sie_expr_free(&ops[i].end);
        sie_expr_free(&ops[i].incr);
        free_ops(ops[i].body, ops[i].nbody);
    }
    free(ops);
}

static int slot_of(const sie_program *p, const char *name)
{
    for (size_t i = 0; i < p->sym.n; i++)
        if (strcmp(p->sym.names[i], name) == 0)
            return (int)i;
    return -2;
}

/* The eDAQ time-history layout (somat:sequential): a read of the first
 * sample's index into v0, then a counter loop on v0 reading v1. */
static void detect_fast(sie_program *p)
{
    int v0 = slot_of(p, "v0"), v1 = slot_of(p, "v1");
    if (p->nops != 2 || p->width != 2 || p->sym.n != 2)
        return;
    const op *h = &p->ops[0], *l = &p->ops[1];
    if (h->kind != OP_READ || h->var != v0 || h->rtype == RT_RAW || h->rtype == RT_FLOAT ||
        h->has_value)
        return;
    if (l->kind != OP_LOOP || l->var != v0 || l->has_start || l->has_end || !l->incr.is_const ||
        l->incr.cval != 1.0 || l->nbody != 2)
        return;
    const op *r = &l->body[0], *s = &l->body[1];
    if (r->kind != OP_READ || r->var != v1 || r->rtype == RT_RAW || r->has_value ||
        s->kind != OP_SAMPLE)
        return;
    p->fast = true;
    p->f_hdr_bytes = h->bits / 8;
    p->f_hdr_type = h->rtype;
    p->f_hdr_big = h->big;
    p->f_val_type = r->rtype;
    p->f_val_bits = r->bits;
    p->f_val_big = r->big;
}

sr_status sie_program_compile_node(const sie_node *dec, sie_program **out, char *why,
                                   size_t whysz)
{
    *out = NULL;
    sie_program *p = calloc(1, sizeof *p);
    if (!p) {
        snprintf(why, whysz, "out of memory");
        return SR_E_NOMEM;
    }
    p->sym.vmax = -1;
    cctx c = {.sym = &p->sym, .why = why, .whysz = whysz};
    if (!compile_list(&c, dec, &p->ops, &p->nops, 0)) {
        sie_sym_free(&p->sym);
        free(p);
        return SR_E_FORMAT;
    }
    p->width = p->sym.vmax + 1 > 0 ? p->sym.vmax + 1 : 1;
    /* make sure v0..v(width-1) have slots, so sample can copy them */
    char nm[16];
    for (int i = 0; i < p->width; i++) {
        snprintf(nm, sizeof nm, "v%d", i);
        if (sie_sym_slot(&p->sym, nm) < 0) {
            sie_program_free(p);
            snprintf(why, whysz, "out of memory");
            return SR_E_NOMEM;
        }
    }
    p->nvars = (int)p->sym.n;
    detect_fast(p);
    *out = p;
    return SR_OK;
}

static sr_status keep_first(void *user, sie_node *n, sr_error *err)
{
    sie_node **slot = user;
    (void)err;
    if (*slot)
        sie_node_free(n);
    else
        *slot = n;
    return SR_OK;
}

sr_status sie_program_compile(const char *xml, size_t len, sie_program **out, char *why,
                              size_t whysz)
{
    *out = NULL;
    sie_node *root = NULL;
    sie_xml *x;
    sr_error e;
    sr_error_clear(&e);
    sr_status s = sie_xml_new(0, keep_first, &root, &x, &e);
    if (s == SR_OK) {
        s = sie_xml_feed(x, xml, len, &e);
        if (s == SR_OK)
            s = sie_xml_finish(x, false, &e);
        sie_xml_free(x);
    }
    if (s != SR_OK) {
        snprintf(why, whysz, "XML byte %lld: %s", (long long)e.offset, e.what);
        sie_node_free(root);
        return s;
    }
    if (!root || strcmp(root->name, "decoder") != 0) {
        snprintf(why, whysz, "expected a <decoder> element");
        sie_node_free(root);
        return SR_E_FORMAT;
    }
    s = sie_program_compile_node(root, out, why, whysz);
    sie_node_free(root);
    return s;
}

void sie_program_free(sie_program *p)
{
    if (!p)
        return;
    free_ops(p->ops, p->nops);
    sie_sym_free(&p->sym);
    free(p);
}

int sie_program_width(const sie_program *p)
{
    return p->width;
}

bool sie_program_is_fast(const sie_program *p)
{
    return p->fast;
}

int64_t sie_program_fast_rows(const sie_program *p, size_t len)
{
    if (!p->fast)
        return -1;
    size_t hb = (size_t)p->f_hdr_bytes, vb = (size_t)p->f_val_bits / 8;
    return len < hb ? 0 : (int64_t)((len - hb) / vb);
}

void sie_rows_free(sie_rows *r)
{
    free(r->v);
    memset(r, 0, sizeof *r);
}

/* ---- run ---- */

static uint64_t load(const unsigned char *p, int nbytes, bool big)
{
    uint64_t u = 0;
    if (big)
        for (int i = 0; i < nbytes; i++)
            u = u << 8 | p[i];
    else
        for (int i = nbytes - 1; i >= 0; i--)
            u = u << 8 | p[i];
    return u;
}

static double convert(uint64_t u, int type, int bits)
{
    switch (type) {
    case RT_UINT:
        return (double)u;
    case RT_INT:
        if (bits < 64 && (u >> (bits - 1)) & 1u)
            u |= ~0ULL << bits;
        return (double)(int64_t)u;
    default:
        if (bits == 32) {
            uint32_t w = (uint32_t)u;
            float f;
            memcpy(&f, &w, 4);
            return (double)f;
        } else {
            double d;
            memcpy(&d, &u, 8);
            return d;
        }
    }
}

typedef struct rctx {
    const sie_program *p;
    const unsigned char *data;
    size_t len, pos;
    double *vars;
    sie_rows *out;
    size_t max_rows;
    uint64_t steps, max_steps;   /* operations run, and the budget for one block */
    int64_t fail_at;
    char *why;
    size_t whysz;
} rctx;

enum { RUN_OK, RUN_SHORT, RUN_ERR };

static int rfail(rctx *r, sr_status *st, sr_status code, const char *fmt, double a, double b)
    __attribute__((format(printf, 4, 0)));
static int rfail(rctx *r, sr_status *st, sr_status code, const char *fmt, double a, double b)
{
    snprintf(r->why, r->whysz, fmt, a, b);
    r->fail_at = (int64_t)r->pos;
    *st = code;
    return RUN_ERR;
}

static int run_list(rctx *r, const op *ops, size_t n, int *vslots, sr_status *st);

static int run_op(rctx *r, const op *o, int *vslots, sr_status *st)
{
    /* nested loops can multiply: a budget of operations per block keeps a
     * hostile program from running for ever */
    if (++r->steps > r->max_steps)
        return rfail(r, st, SR_E_RANGE, "decoder runs more than %.0f operations on one block%.0f",
                     (double)r->max_steps, 0.0);
    switch (o->kind) {
    case OP_READ: {
        size_t nbytes;
        if (o->rtype == RT_RAW) {
            double len = sie_expr_eval(&o->octets, r->vars);
            if (!(len >= 0) || len > (double)(r->len - r->pos)) {
                if (len >= 0 && isfinite(len))
                    return RUN_SHORT;
                return rfail(r, st, SR_E_FORMAT, "raw read of %g octets%.0f", len, 0.0);
            }
            nbytes = (size_t)len;
            if (o->var >= 0)
                r->vars[o->var] = NAN; /* raw values are not numbers */
        } else {
            nbytes = (size_t)o->bits / 8;
            if (r->len - r->pos < nbytes)
                return RUN_SHORT;
            double v = convert(load(r->data + r->pos, (int)nbytes, o->big), o->rtype, o->bits);
            if (o->has_value) {
                double want = sie_expr_eval(&o->value, r->vars);
                if (v != want)
                    return rfail(r, st, SR_E_FORMAT, "read %.17g where the decoder requires %.17g",
                                 v, want);
            }
            if (o->var >= 0)
                r->vars[o->var] = v;
        }
        r->pos += nbytes;
        return RUN_OK;
    }
    case OP_SET:
        r->vars[o->var] = sie_expr_eval(&o->value, r->vars);
        return RUN_OK;
    case OP_SAMPLE: {
        sie_rows *out = r->out;
        if (out->n >= r->max_rows)
            return rfail(r, st, SR_E_RANGE, "decoder emits more than %.0f rows for one block%.0f",
                         (double)r->max_rows, 0.0);
        if (out->n == out->cap) {
            size_t cap = out->cap ? 2 * out->cap : 1024;
            double *v = realloc(out->v, cap * (size_t)out->width * sizeof *v);
            if (!v)
                return rfail(r, st, SR_E_NOMEM, "out of memory for decoder output%.0f%.0f", 0.0, 0.0);
            out->v = v;
            out->cap = cap;
        }
        double *row = out->v + out->n * (size_t)out->width;
        for (int i = 0; i < out->width; i++)
            row[i] = r->vars[vslots[i]];
        out->n++;
        return RUN_OK;
    }
    case OP_SEEK: {
        double off = sie_expr_eval(&o->value, r->vars);
        double base = o->from == SK_START ? 0.0 : o->from == SK_END ? (double)r->len
                                                                          : (double)r->pos;
        double to = base + off;
        if (!(to >= 0) || to > (double)r->len)
            return rfail(r, st, SR_E_FORMAT, "seek to payload byte %.0f, outside 0..%.0f", to,
                         (double)r->len);
        r->pos = (size_t)to;
        return RUN_OK;
    }
    case OP_IF:
        if (sie_expr_eval(&o->value, r->vars) != 0.0)
            return run_list(r, o->body, o->nbody, vslots, st);
        return RUN_OK;
    default: /* OP_LOOP */
        break;
    }
    if (o->var >= 0 && o->has_start)
        r->vars[o->var] = sie_expr_eval(&o->start, r->vars);
    for (uint64_t iter = 0;; iter++) {
        if (o->has_end) {
            double end = sie_expr_eval(&o->end, r->vars);
            double inc = sie_expr_eval(&o->incr, r->vars);
            double v = r->vars[o->var];
            if (inc >= 0 ? !(v < end) : !(v > end))
                return RUN_OK;
        } else if (r->pos >= r->len) {
            return RUN_OK; /* payload used up */
        }
        size_t before_pos = r->pos, before_rows = r->out->n;
        int res = run_list(r, o->body, o->nbody, vslots, st);
        if (res == RUN_ERR)
            return res;
        if (res == RUN_SHORT) {
            if (!o->has_end)
                return RUN_OK; /* trailing partial item ignored */
            return res;
        }
        if (o->var >= 0)
            r->vars[o->var] += sie_expr_eval(&o->incr, r->vars);
        if (!o->has_end && r->pos == before_pos && r->out->n == before_rows)
            return rfail(r, st, SR_E_FORMAT,
                         "loop without end makes no progress (pass %.0f)%.0f", (double)iter, 0.0);
        if (r->out->n > r->max_rows || iter > 4 * (uint64_t)r->max_rows)
            return rfail(r, st, SR_E_RANGE, "decoder loop runs more than %.0f passes%.0f",
                         4.0 * (double)r->max_rows, 0.0);
    }
}

static int run_list(rctx *r, const op *ops, size_t n, int *vslots, sr_status *st)
{
    for (size_t i = 0; i < n; i++) {
        int res = run_op(r, &ops[i], vslots, st);
        if (res != RUN_OK)
            return res;
    }
    return RUN_OK;
}

static sr_status run_fast(const sie_program *p, const unsigned char *d, size_t len,
                          sie_rows *out, int64_t *fail_at, char *why, size_t whysz)
{
    size_t hb = (size_t)p->f_hdr_bytes;
    if (len < hb) {
        *fail_at = 0;
        snprintf(why, whysz, "decoder reads past the end of its %zu-byte payload (its sample "
                 "index takes %zu bytes)", len, hb);
        return SR_E_FORMAT;
    }
    double first = convert(load(d, (int)hb, p->f_hdr_big), p->f_hdr_type, (int)hb * 8);
    size_t vb = (size_t)p->f_val_bits / 8;
    size_t n = (len - hb) / vb;
    if (n > out->cap) {
        double *v = realloc(out->v, n * 2 * sizeof *v);
        if (!v) {
            snprintf(why, whysz, "out of memory for decoder output");
            return SR_E_NOMEM;
        }
        out->v = v;
        out->cap = n;
    }
    const unsigned char *q = d + hb;
    double *o = out->v;
    int t = p->f_val_type, bits = p->f_val_bits;
    bool big = p->f_val_big;
    if (t == RT_INT && bits == 16 && !big) {
        for (size_t i = 0; i < n; i++, q += 2) {
            o[2 * i] = first + (double)i;
            o[2 * i + 1] = (double)(int16_t)(uint16_t)(q[0] | q[1] << 8);
        }
    } else if (t == RT_FLOAT && bits == 32 && !big) {
        for (size_t i = 0; i < n; i++, q += 4) {
            uint32_t w = (uint32_t)q[0] | (uint32_t)q[1] << 8 | (uint32_t)q[2] << 16 |
                         (uint32_t)q[3] << 24;
            float f;
            memcpy(&f, &w, 4);
            o[2 * i] = first + (double)i;
            o[2 * i + 1] = (double)f;
        }
    } else {
        for (size_t i = 0; i < n; i++, q += vb) {
            o[2 * i] = first + (double)i;
            o[2 * i + 1] = convert(load(q, (int)vb, big), t, bits);
        }
    }
    out->n = n;
    return SR_OK;
}

sr_status sie_program_run(const sie_program *p, const unsigned char *payload, size_t len,
                          sie_rows *out, int64_t *fail_at, char *why, size_t whysz)
{
    out->n = 0;
    if (out->width != p->width) {
        free(out->v);
        out->v = NULL;
        out->cap = 0;
        out->width = p->width;
    }
    *fail_at = -1;
    if (p->fast)
        return run_fast(p, payload, len, out, fail_at, why, whysz);
    double vars_small[64];
    double *vars = p->nvars <= 64 ? vars_small : calloc((size_t)p->nvars, sizeof *vars);
    if (!vars) {
        snprintf(why, whysz, "out of memory");
        return SR_E_NOMEM;
    }
    /* Variables start at zero on entering a decoder (2.4.3). */
    memset(vars, 0, (size_t)p->nvars * sizeof *vars);
    int vslots_small[64];
    int *vslots = p->width <= 64 ? vslots_small : malloc((size_t)p->width * sizeof *vslots);
    if (!vslots) {
        if (vars != vars_small)
            free(vars);
        snprintf(why, whysz, "out of memory");
        return SR_E_NOMEM;
    }
    char nm[16];
    for (int i = 0; i < p->width; i++) {
        snprintf(nm, sizeof nm, "v%d", i);
        vslots[i] = slot_of(p, nm);
    }
    rctx r = {.p = p, .data = payload, .len = len, .vars = vars, .out = out,
              .max_rows = 8 * len + 65536, .max_steps = 256 * (uint64_t)len + (1u << 22),
              .fail_at = -1, .why = why, .whysz = whysz};
    sr_status st = SR_OK;
    int res = run_list(&r, p->ops, p->nops, vslots, &st);
    if (res == RUN_SHORT) {
        snprintf(why, whysz, "decoder reads past the end of its %zu-byte payload", len);
        r.fail_at = (int64_t)r.pos;
        st = SR_E_FORMAT;
    }
    *fail_at = r.fail_at;
    if (vars != vars_small)
        free(vars);
    if (vslots != vslots_small)
        free(vslots);
    return st;
}

void sie_program_fast_scans(const sie_program *p, const unsigned char *d, size_t from,
                            size_t count, const double xf[4], const bool has[2], double *out)
{
    size_t hb = (size_t)p->f_hdr_bytes, vb = (size_t)p->f_val_bits / 8;
    double first = convert(load(d, (int)hb, p->f_hdr_big), p->f_hdr_type, (int)hb * 8);
    const unsigned char *q = d + hb + from * vb;
    /* no xform is the identity: scale 1, offset 0 give the same values
     * except for the sign of a zero, so keep the two cases apart */
    double s0 = has[0] ? xf[0] : 1.0, o0 = has[0] ? xf[1] : 0.0;
    double s1 = has[1] ? xf[2] : 1.0, o1 = has[1] ? xf[3] : 0.0;
    double base = first + (double)from;
    if (p->f_val_type == RT_INT && p->f_val_bits == 16 && !p->f_val_big && has[0] && has[1]) {
        /* the common eDAQ case in one pass: time and value per sample */
        for (size_t i = 0; i < count; i++) {
            int16_t v = (int16_t)(uint16_t)(q[2 * i] | q[2 * i + 1] << 8);
            out[2 * i] = (base + (double)i) * s0 + o0;
            out[2 * i + 1] = (double)v * s1 + o1;
        }
        return;
    }
    for (size_t i = 0; i < count; i++, q += vb) {
        double t = base + (double)i;
        double v = convert(load(q, (int)vb, p->f_val_big), p->f_val_type, p->f_val_bits);
        out[2 * i] = has[0] ? t * s0 + o0 : t;
        out[2 * i + 1] = has[1] ? v * s1 + o1 : v;
    }
}

bool sie_program_fast_int16(const sie_program *p)
{
    return p->fast && p->f_val_type == RT_INT && p->f_val_bits == 16;
}

double sie_program_fast_index(const sie_program *p, const unsigned char *d)
{
    size_t hb = (size_t)p->f_hdr_bytes;
    return convert(load(d, (int)hb, p->f_hdr_big), p->f_hdr_type, (int)hb * 8);
}

/* The int16 little-endian loop, compiled three times on x86-64 (the loader
 * picks the widest the CPU has: 8 samples per instruction with AVX-512, 4
 * with AVX2, 2 with the SSE2 baseline; same arithmetic in each) */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
static void int16le_values(const unsigned char *q, size_t count, double scale, double offset,
                           double *out)
{
    for (size_t i = 0; i < count; i++) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
        int16_t v;
        memcpy(&v, q + 2 * i, 2);
#else
        int16_t v = (int16_t)(uint16_t)(q[2 * i] | q[2 * i + 1] << 8);
#endif
        out[i] = (double)v * scale + offset;
    }
}

void sie_program_fast_values(const sie_program *p, const unsigned char *d, size_t from,
                             size_t count, double scale, double offset, bool has, double *out)
{
    size_t hb = (size_t)p->f_hdr_bytes, vb = (size_t)p->f_val_bits / 8;
    const unsigned char *q = d + hb + from * vb;
    /* same arithmetic as sie_program_fast_scans (v * scale + offset, never
     * a fused multiply-add: gcc with -std=c11 uses -ffp-contract=off), so
     * both paths agree bit for bit */
    if (p->f_val_type == RT_INT && p->f_val_bits == 16 && !p->f_val_big && has) {
        /* the eDAQ int16 case: one independent multiply and add per
         * sample, a loop gcc -O3 vectorises */
        int16le_values(q, count, scale, offset, out);
        return;
    }
    for (size_t i = 0; i < count; i++, q += vb) {
        double v = convert(load(q, (int)vb, p->f_val_big), p->f_val_type, p->f_val_bits);
        out[i] = has ? v * scale + offset : v;
    }
}
