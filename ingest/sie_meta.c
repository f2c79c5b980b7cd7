/* sie_meta.c — the SIE metadata model built from group-0 XML elements.
 *
 * HBM "The SIE Format" 2.3.1 and 2.4: <ch>, <dim> and <test> elements
 * merge with earlier ones of the same key (id, index); <tag>, <xform> and
 * <data> replace; the attributes test=, ch= and dim= on any element are
 * shortcuts for the enclosing hierarchy; <ch base=> inherits (resolved
 * when channels are read, sie_read.c). The SIE 0.1 spelling of eDAQ/TCE
 * files (2005-2009: <channel>, <dimension>, <transform map="index"
 * channel= dimension=>, <units>) is accepted alongside. Decoders are
 * compiled once, when defined. */
#include "sie_internal.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void sie_meta_init(sie_meta *m, const char *path)
{
    memset(m, 0, sizeof *m);
    m->path = path;
}

void sie_tags_free(sie_tags *t)
{
    for (size_t i = 0; i < t->n; i++) {
        free(t->v[i].id);
        free(t->v[i].value);
    }
    free(t->v);
    memset(t, 0, sizeof *t);
}

static void chdef_free(sie_chdef *c)
{
    free(c->name);
    sie_tags_free(&c->tags);
    for (size_t i = 0; i < c->ndims; i++) {
        sie_tags_free(&c->dims[i].tags);
        free(c->dims[i].units);
    }
    free(c->dims);
}

void sie_meta_free(sie_meta *m)
{
    for (size_t i = 0; i < m->nch; i++)
        chdef_free(&m->ch[i]);
    free(m->ch);
    for (size_t i = 0; i < m->ntest; i++)
        sie_tags_free(&m->test[i].tags);
    free(m->test);
    for (size_t i = 0; i < m->ndec; i++)
        sie_program_free(m->dec[i].prog);
    free(m->dec);
    sie_tags_free(&m->tags);
    free(m->map_xml);
    free(m->map_file);
    memset(m, 0, sizeof *m);
}

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

const char *sie_tags_get(const sie_tags *t, const char *id)
{
    for (size_t i = 0; i < t->n; i++)
        if (strcmp(t->v[i].id, id) == 0)
            return t->v[i].value;
    return NULL;
}

sr_status sie_tags_set(sie_tags *t, const char *id, const char *value)
{
    char *v = dup_str(value ? value : "");
    if (!v)
        return SR_E_NOMEM;
    for (size_t i = 0; i < t->n; i++) {
        if (strcmp(t->v[i].id, id) == 0) { /* tags replace (2.3.1) */
            free(t->v[i].value);
            t->v[i].value = v;
            return SR_OK;
        }
    }
    if (t->n == t->cap) {
        size_t cap = t->cap ? 2 * t->cap : 8;
        sie_tagv *nv = realloc(t->v, cap * sizeof *nv);
        if (!nv) {
            free(v);
            return SR_E_NOMEM;
        }
        t->v = nv;
        t->cap = cap;
    }
    char *k = dup_str(id);
    if (!k) {
        free(v);
        return SR_E_NOMEM;
    }
    t->v[t->n].id = k;
    t->v[t->n].value = v;
    t->n++;
    return SR_OK;
}

sr_status sie_meta_map_add(sie_meta *m, uint64_t off, sr_error *err)
{
    if (m->nmap == m->capmap) {
        size_t cap = m->capmap ? 2 * m->capmap : 16;
        uint64_t *a = realloc(m->map_xml, cap * sizeof *a);
        if (!a)
            return sr_error_set(err, SR_E_NOMEM, m->path, -1, -1, "XML offset map");
        m->map_xml = a;
        uint64_t *b = realloc(m->map_file, cap * sizeof *b);
        if (!b)
            return sr_error_set(err, SR_E_NOMEM, m->path, -1, -1, "XML offset map");
        m->map_file = b;
        m->capmap = cap;
    }
    m->map_xml[m->nmap] = m->xml_fed;
    m->map_file[m->nmap] = off;
    m->nmap++;
    return SR_OK;
}

uint64_t sie_meta_file_offset(const sie_meta *m, uint64_t x)
{
    if (m->nmap == 0)
        return x;
    size_t lo = 0, hi = m->nmap;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (m->map_xml[mid] <= x)
            lo = mid;
        else
            hi = mid;
    }
    return m->map_file[lo] + (x - m->map_xml[lo]);
}

sie_chdef *sie_meta_channel(const sie_meta *m, int64_t id)
{
    for (size_t i = m->nch; i-- > 0;)
        if (m->ch[i].id == id)
            return &m->ch[i];
    return NULL;
}

sie_testdef *sie_meta_test(const sie_meta *m, int64_t id)
{
    for (size_t i = 0; i < m->ntest; i++)
        if (m->test[i].id == id)
            return &m->test[i];
    return NULL;
}

const sie_program *sie_meta_decoder(const sie_meta *m, int64_t id)
{
    for (size_t i = 0; i < m->ndec; i++)
        if (m->dec[i].id == id)
            return m->dec[i].prog;
    return NULL;
}

/* ---- element application ---- */

typedef struct actx {
    sie_meta *m;
    int64_t test;       /* enclosing test, -1 */
    sie_chdef *ch;      /* enclosing channel */
    sie_dimdef *dim;    /* enclosing dimension */
} actx;

static sr_status bad(const actx *a, const sie_node *n, sr_error *err, const char *what,
                     const char *arg)
{
    return sr_error_set(err, SR_E_FORMAT, a->m->path,
                        (int64_t)sie_meta_file_offset(a->m, n->xml_off), -1,
                        "<%s> in the XML metadata: %s%s", n->name, what, arg ? arg : "");
}

/* Integer attribute; *out untouched when absent. */
static sr_status int_attr(const actx *a, const sie_node *n, const char *name, int64_t *out,
                          bool *present, sr_error *err)
{
    const char *v = sie_node_attr(n, name);
    if (present)
        *present = v != NULL;
    if (!v)
        return SR_OK;
    char *e;
    errno = 0;
    long long x = strtoll(v, &e, 0);
    while (*e == ' ')
        e++;
    if (e == v || *e || errno || x < 0 || x > INT32_MAX) {
        char msg[96];
        snprintf(msg, sizeof msg, "attribute %s=\"%.40s\" is not a non-negative integer", name, v);
        return bad(a, n, err, msg, NULL);
    }
    *out = x;
    return SR_OK;
}

static sie_chdef *get_channel(sie_meta *m, int64_t id, uint64_t file_off, sr_error *err)
{
    sie_chdef *c = sie_meta_channel(m, id);
    if (c)
        return c;
    if (m->nch == m->capch) {
        size_t cap = m->capch ? 2 * m->capch : 32;
        sie_chdef *nc = realloc(m->ch, cap * sizeof *nc);
        if (!nc) {
            sr_error_set(err, SR_E_NOMEM, m->path, -1, -1, "channel table");
            return NULL;
        }
        m->ch = nc;
        m->capch = cap;
    }
    c = &m->ch[m->nch++];
    memset(c, 0, sizeof *c);
    c->id = id;
    c->base = c->group = c->test = -1;
    c->file_off = file_off;
    return c;
}

static sie_dimdef *get_dim(sie_chdef *c, int index, sr_error *err, const char *path)
{
    for (size_t i = 0; i < c->ndims; i++)
        if (c->dims[i].index == index)
            return &c->dims[i];
    if (c->ndims == c->capdims) {
        size_t cap = c->capdims ? 2 * c->capdims : 4;
        sie_dimdef *nd = realloc(c->dims, cap * sizeof *nd);
        if (!nd) {
            sr_error_set(err, SR_E_NOMEM, path, -1, -1, "dimension table");
            return NULL;
        }
        c->dims = nd;
        c->capdims = cap;
    }
    sie_dimdef *d = &c->dims[c->ndims++];
    memset(d, 0, sizeof *d);
    d->index = index;
    d->decoder = -1;
    d->group = -1;
    return d;
}

static sie_testdef *get_test(sie_meta *m, int64_t id, uint64_t file_off, sr_error *err)
{
    sie_testdef *t = sie_meta_test(m, id);
    if (t)
        return t;
    if (m->ntest == m->captest) {
        size_t cap = m->captest ? 2 * m->captest : 8;
        sie_testdef *nt = realloc(m->test, cap * sizeof *nt);
        if (!nt) {
            sr_error_set(err, SR_E_NOMEM, m->path, -1, -1, "test table");
            return NULL;
        }
        m->test = nt;
        m->captest = cap;
    }
    t = &m->test[m->ntest++];
    memset(t, 0, sizeof *t);
    t->id = id;
    t->file_off = file_off;
    return t;
}

/* The shortcut attributes test=, ch=, dim= (2.3.1 "Path shortcut
 * expansion") re-target an element; ch/channel and dim/dimension read their
 * own id/index themselves. */
static sr_status shortcut(actx *a, const sie_node *n, bool is_ch, bool is_dim, sr_error *err)
{
    int64_t v;
    bool has;
    sr_status s;
    v = -1;
    if ((s = int_attr(a, n, "test", &v, &has, err)) != SR_OK)
        return s;
    if (has)
        a->test = v;
    if (is_ch)
        return SR_OK;
    v = -1;
    if ((s = int_attr(a, n, "ch", &v, &has, err)) != SR_OK)
        return s;
    if (has) {
        uint64_t off = sie_meta_file_offset(a->m, n->xml_off);
        a->ch = get_channel(a->m, v, off, err);
        if (!a->ch)
            return SR_E_NOMEM;
        if (a->test >= 0)
            a->ch->test = a->test;
        a->dim = NULL;
    }
    if (is_dim)
        return SR_OK;
    v = -1;
    if ((s = int_attr(a, n, "dim", &v, &has, err)) != SR_OK)
        return s;
    if (has) {
        if (!a->ch)
            return bad(a, n, err, "dim= outside a channel", NULL);
        a->dim = get_dim(a->ch, (int)v, err, a->m->path);
        if (!a->dim)
            return SR_E_NOMEM;
    }
    return SR_OK;
}

static sr_status apply(actx a, const sie_node *n, sr_error *err);

static sr_status apply_kids(actx a, const sie_node *n, sr_error *err)
{
    for (size_t i = 0; i < n->nkid; i++) {
        sr_status s = apply(a, n->kid[i], err);
        if (s != SR_OK)
            return s;
    }
    return SR_OK;
}

static sr_status parse_double_attr(const actx *a, const sie_node *n, const char *name,
                                   double dflt, double *out, sr_error *err)
{
    const char *v = sie_node_attr(n, name);
    if (!v) {
        *out = dflt;
        return SR_OK;
    }
    char *e;
    double x = strtod(v, &e);
    while (*e == ' ')
        e++;
    if (e == v || *e || !isfinite(x)) {
        char msg[96];
        snprintf(msg, sizeof msg, "attribute %s=\"%.40s\" is not a number", name, v);
        return bad(a, n, err, msg, NULL);
    }
    *out = x;
    return SR_OK;
}

static sr_status apply_decoder(actx *a, const sie_node *n, sr_error *err)
{
    int64_t id = -1;
    bool has;
    sr_status s = int_attr(a, n, "id", &id, &has, err);
    if (s != SR_OK)
        return s;
    if (!has)
        return bad(a, n, err, "decoder without id=", NULL);
    sie_program *p;
    char why[320];
    s = sie_program_compile_node(n, &p, why, sizeof why);
    if (s != SR_OK)
        return sr_error_set(err, s, a->m->path, (int64_t)sie_meta_file_offset(a->m, n->xml_off),
                            -1, "decoder %lld: %s", (long long)id, why);
    sie_meta *m = a->m;
    for (size_t i = 0; i < m->ndec; i++) {
        if (m->dec[i].id == id) {
            sie_program_free(m->dec[i].prog);
            m->dec[i].prog = p;
            return SR_OK;
        }
    }
    if (m->ndec == m->capdec) {
        size_t cap = m->capdec ? 2 * m->capdec : 16;
        sie_decdef *nd = realloc(m->dec, cap * sizeof *nd);
        if (!nd) {
            sie_program_free(p);
            return sr_error_set(err, SR_E_NOMEM, m->path, -1, -1, "decoder table");
        }
        m->dec = nd;
        m->capdec = cap;
    }
    m->dec[m->ndec++] = (sie_decdef){id, p, sie_meta_file_offset(m, n->xml_off)};
    return SR_OK;
}

/* <test id=>: opens a test; the channels and tags inside it belong to it. */
static sr_status apply_test(actx a, const sie_node *n, uint64_t off, sr_error *err)
{
    sr_status s;
    int64_t id = -1;
    bool has;
    if ((s = int_attr(&a, n, "id", &id, &has, err)) != SR_OK)
        return s;
    if (!has)
        return bad(&a, n, err, "test without id=", NULL);
    if (!get_test(a.m, id, off, err))
        return SR_E_NOMEM;
    a.test = id;
    a.ch = NULL;
    a.dim = NULL;
    return apply_kids(a, n, err);
}

/* <ch id= name= base= group=>: declares or extends a channel (a repeated
 * id adds to the same channel), inside the current test if there is one. */
static sr_status apply_channel(actx a, const sie_node *n, uint64_t off, sr_error *err)
{
    sr_status s;
    int64_t id = -1, v;
    bool has;
    if ((s = int_attr(&a, n, "id", &id, &has, err)) != SR_OK)
        return s;
    if (!has)
        return bad(&a, n, err, "channel without id=", NULL);
    sie_chdef *c = get_channel(a.m, id, off, err);
    if (!c)
        return SR_E_NOMEM;
    if (a.test >= 0) {
        c->test = a.test;
        if (!sie_meta_test(a.m, a.test) && !get_test(a.m, a.test, off, err))
            return SR_E_NOMEM;
    }
    const char *name = sie_node_attr(n, "name");
    if (name) {
        char *d = dup_str(name);
        if (!d)
            return sr_error_set(err, SR_E_NOMEM, a.m->path, -1, -1, "channel name");
        free(c->name);
        c->name = d;
    }
    v = -1;
    if ((s = int_attr(&a, n, "base", &v, &has, err)) != SR_OK)
        return s;
    if (has) {
        if (v == id)
            return bad(&a, n, err, "channel is its own base", NULL);
        c->base = v;
    }
    if ((s = int_attr(&a, n, "group", &c->group, NULL, err)) != SR_OK)
        return s;
    a.ch = c;
    a.dim = NULL;
    return apply_kids(a, n, err);
}

/* <dim index= group=>: a dimension of the current channel (indexes fit a
 * byte, as the data v= does). */
static sr_status apply_dim(actx a, const sie_node *n, sr_error *err)
{
    sr_status s;
    int64_t idx = -1;
    bool has;
    if ((s = int_attr(&a, n, "index", &idx, &has, err)) != SR_OK)
        return s;
    if (!has)
        return bad(&a, n, err, "dimension without index=", NULL);
    if (!a.ch)
        return bad(&a, n, err, "dimension outside a channel", NULL);
    if (idx > 255)
        return bad(&a, n, err, "dimension index above 255", NULL);
    sie_dimdef *d = get_dim(a.ch, (int)idx, err, a.m->path);
    if (!d)
        return SR_E_NOMEM;
    if ((s = int_attr(&a, n, "group", &d->group, NULL, err)) != SR_OK)
        return s;
    a.dim = d;
    return apply_kids(a, n, err);
}

/* <tag id=>text</tag>: attaches to the innermost open dimension, channel,
 * test, or else the file. */
static sr_status apply_tag(actx a, const sie_node *n, uint64_t off, sr_error *err)
{
    const char *id = sie_node_attr(n, "id");
    if (!id)
        return bad(&a, n, err, "tag without id=", NULL);
    /* group= tags hold binary values in a group: kept as present, empty */
    const char *val = sie_node_attr(n, "group") ? "" : (n->text ? n->text : "");
    sie_tags *t = a.dim ? &a.dim->tags : a.ch ? &a.ch->tags : NULL;
    if (!t && a.test >= 0) {
        sie_testdef *td = get_test(a.m, a.test, off, err);
        if (!td)
            return SR_E_NOMEM;
        t = &td->tags;
    }
    if (!t)
        t = &a.m->tags;
    if (sie_tags_set(t, id, val) != SR_OK)
        return sr_error_set(err, SR_E_NOMEM, a.m->path, -1, -1, "tag");
    return SR_OK;
}

/* <xform>: either an index map into another channel's dimension or a
 * linear scale/offset (the default when no map is named). */
static sr_status apply_xform(actx a, const sie_node *n, sr_error *err)
{
    sr_status s;
    if (!a.dim)
        return bad(&a, n, err, "transform outside a dimension", NULL);
    sie_xf xf = {0};
    const char *map = sie_node_attr(n, "map");
    const char *ich = sie_node_attr(n, "index_ch") ? "index_ch" : "channel";
    const char *idim = sie_node_attr(n, "index_dim") ? "index_dim" : "dimension";
    if ((map && strcmp(map, "index") == 0) || sie_node_attr(n, "index_ch")) {
        int64_t ch = -1, dim = -1;
        bool h1, h2;
        if ((s = int_attr(&a, n, ich, &ch, &h1, err)) != SR_OK ||
            (s = int_attr(&a, n, idim, &dim, &h2, err)) != SR_OK)
            return s;
        if (!h1 || !h2)
            return bad(&a, n, err, "index map without channel and dimension", NULL);
        xf.kind = SIE_XF_MAP;
        xf.map_ch = ch;
        xf.map_dim = (int)dim;
    } else if (map) {
        return bad(&a, n, err, "unknown map kind ", map);
    } else {
        xf.kind = SIE_XF_LINEAR;
        if ((s = parse_double_attr(&a, n, "scale", 1.0, &xf.scale, err)) != SR_OK ||
            (s = parse_double_attr(&a, n, "offset", 0.0, &xf.offset, err)) != SR_OK)
            return s;
    }
    a.dim->xf = xf; /* xform replaces (2.3.1) */
    return SR_OK;
}

/* <data decoder= v=>: where the current dimension's values come from. */
static sr_status apply_data(actx a, const sie_node *n, sr_error *err)
{
    sr_status s;
    if (!a.dim)
        return bad(&a, n, err, "data outside a dimension", NULL);
    int64_t dec = -1, v = 0;
    bool h1, h2;
    if ((s = int_attr(&a, n, "decoder", &dec, &h1, err)) != SR_OK ||
        (s = int_attr(&a, n, "v", &v, &h2, err)) != SR_OK)
        return s;
    if (!h1)
        return bad(&a, n, err, "data without decoder=", NULL);
    if (v > 255)
        return bad(&a, n, err, "data v= above 255", NULL);
    a.dim->has_data = true;
    a.dim->decoder = dec;
    a.dim->v = (int)v;
    return SR_OK;
}

static sr_status apply(actx a, const sie_node *n, sr_error *err)
{
    const char *nm = n->name;
    bool is_ch = strcmp(nm, "ch") == 0 || strcmp(nm, "channel") == 0;
    bool is_dim = strcmp(nm, "dim") == 0 || strcmp(nm, "dimension") == 0;
    sr_status s;
    if (strcmp(nm, "decoder") == 0)
        return apply_decoder(&a, n, err);
    if ((s = shortcut(&a, n, is_ch, is_dim, err)) != SR_OK)
        return s;
    uint64_t off = sie_meta_file_offset(a.m, n->xml_off);
    if (strcmp(nm, "test") == 0)
        return apply_test(a, n, off, err);
    if (is_ch)
        return apply_channel(a, n, off, err);
    if (is_dim)
        return apply_dim(a, n, err);
    if (strcmp(nm, "tag") == 0)
        return apply_tag(a, n, off, err);
    if (strcmp(nm, "xform") == 0 || strcmp(nm, "transform") == 0)
        return apply_xform(a, n, err);
    if (strcmp(nm, "data") == 0)
        return apply_data(a, n, err);
    if (strcmp(nm, "units") == 0) {
        if (!a.dim)
            return SR_OK;
        char *u = dup_str(n->text ? n->text : "");
        if (!u)
            return sr_error_set(err, SR_E_NOMEM, a.m->path, -1, -1, "units");
        free(a.dim->units);
        a.dim->units = u;
        return SR_OK;
    }
    /* Elements of other schemas are kept out of the model, not errors. */
    return SR_OK;
}

sr_status sie_meta_element(void *user, sie_node *n, sr_error *err)
{
    sie_meta *m = user;
    actx a = {m, -1, NULL, NULL};
    sr_status s = apply(a, n, err);
    sie_node_free(n);
    return s;
}
