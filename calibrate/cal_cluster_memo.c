/* cal_cluster_memo.c — simulations remembered by parameter vector and run
 * (cal_cluster.h): what a cluster's start units hand to the pick unit. A
 * hash table (open addressing, FNV-1a over the run index and the bytes of
 * x) over entries kept in one growing pool of doubles. */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/fsutil.h"
#include "cal_cluster.h"

typedef struct entry {
    size_t run, off, nr;   /* pool[off .. off+np) = x, then nr residuals */
    bool ok;
} entry;

struct cal_memo {
    size_t np;
    entry *e;
    size_t n, cap;
    double *pool;
    size_t pool_n, pool_cap;
    size_t *slot;          /* entry index + 1; 0 empty */
    size_t nslot;          /* power of two */
    uint64_t hits, misses;
    pthread_mutex_t lock;
};

static const char MAGIC[8] = {'S', 'R', 'C', 'M', 'E', 'M', 'O', '1'};
#define HEADER_BYTES 40

static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++)
        h = (h ^ b[i]) * 1099511628211ULL;
    return h;
}

static uint64_t key_hash(size_t run, const double *x, size_t np)
{
    uint64_t h = fnv(14695981039346656037ULL, &run, sizeof run);
    return fnv(h, x, np * sizeof *x);
}

cal_memo *cal_memo_new(size_t np)
{
    cal_memo *m = calloc(1, sizeof *m);
    if (!m)
        return NULL;
    m->np = np;
    pthread_mutex_init(&m->lock, NULL);
    return m;
}

void cal_memo_free(cal_memo *m)
{
    if (!m)
        return;
    pthread_mutex_destroy(&m->lock);
    free(m->e);
    free(m->pool);
    free(m->slot);
    free(m);
}

/* The slot of (run, x): its entry, or the empty slot where it belongs. */
static size_t probe(const cal_memo *m, size_t run, const double *x)
{
    size_t i = (size_t)key_hash(run, x, m->np) & (m->nslot - 1);
    while (m->slot[i]) {
        const entry *e = &m->e[m->slot[i] - 1];
        if (e->run == run && !memcmp(m->pool + e->off, x, m->np * sizeof *x))
            break;
        i = (i + 1) & (m->nslot - 1);
    }
    return i;
}

static bool grow_slots(cal_memo *m)
{
    size_t nslot = m->nslot ? 2 * m->nslot : 1024;
    size_t *old = m->slot, nold = m->nslot;
    if (!(m->slot = calloc(nslot, sizeof *m->slot))) {
        m->slot = old;
        return false;
    }
    m->nslot = nslot;
    for (size_t i = 0; i < nold; i++)
        if (old[i]) {
            const entry *e = &m->e[old[i] - 1];
            m->slot[probe(m, e->run, m->pool + e->off)] = old[i];
        }
    free(old);
    return true;
}

bool cal_memo_find(cal_memo *m, size_t run, const double *x, double *r, size_t nr, bool *ok)
{
    pthread_mutex_lock(&m->lock);
    bool found = false;
    if (m->nslot) {
        size_t i = probe(m, run, x);
        const entry *e = m->slot[i] ? &m->e[m->slot[i] - 1] : NULL;
        if (e && e->nr == nr) {
            memcpy(r, m->pool + e->off + m->np, nr * sizeof *r);
            *ok = e->ok;
            found = true;
        }
    }
    if (found)
        m->hits++;
    else
        m->misses++;
    pthread_mutex_unlock(&m->lock);
    return found;
}

static bool reserve(void **p, size_t *cap, size_t need, size_t size)
{
    if (need <= *cap)
        return true;
    size_t c = *cap ? *cap : 256;
    while (c < need)
        c *= 2;
    void *q = realloc(*p, c * size);
    if (!q)
        return false;
    *p = q;
    *cap = c;
    return true;
}

/* Under the lock. */
static void put_locked(cal_memo *m, size_t run, const double *x, const double *r, size_t nr, bool ok)
{
    if ((2 * (m->n + 1) > m->nslot && !grow_slots(m)))
        return;
    size_t i = probe(m, run, x);
    if (m->slot[i])
        return; /* already there (a start met the same point twice) */
    if (!reserve((void **)&m->e, &m->cap, m->n + 1, sizeof *m->e) ||
        !reserve((void **)&m->pool, &m->pool_cap, m->pool_n + m->np + nr, sizeof *m->pool))
        return;
    entry *e = &m->e[m->n];
    *e = (entry){run, m->pool_n, nr, ok};
    memcpy(m->pool + m->pool_n, x, m->np * sizeof *x);
    memcpy(m->pool + m->pool_n + m->np, r, nr * sizeof *r);
    m->pool_n += m->np + nr;
    m->slot[i] = ++m->n;
}

void cal_memo_put(cal_memo *m, size_t run, const double *x, const double *r, size_t nr, bool ok)
{
    pthread_mutex_lock(&m->lock);
    put_locked(m, run, x, r, nr, ok);
    pthread_mutex_unlock(&m->lock);
}

void cal_memo_counts(const cal_memo *m, uint64_t *hits, uint64_t *misses, size_t *entries)
{
    *hits = m->hits;
    *misses = m->misses;
    *entries = m->n;
}

static uint64_t fnv_str(uint64_t h, const char *s)
{
    return fnv(h, s, strlen(s) + 1);
}

static uint64_t fnv_num(uint64_t h, double v)
{
    return fnv(h, &v, sizeof v);
}

sr_status cal_memo_shape_of(const sr_cal_problem *c, cal_memo_shape *s, sr_error *err)
{
    memset(s, 0, sizeof *s);
    s->np = c->np;
    s->nruns = c->nruns;
    uint64_t h = 14695981039346656037ULL;
    const char *vf = c->vehicle_file[0] ? c->vehicle_file : c->base ? sr_vehicle_file(c->base) : NULL;
    if (vf) {
        char *text = NULL;
        size_t len = 0;
        sr_status st = sr_read_file(vf, &text, &len, err);
        if (st != SR_OK)
            return st;
        h = fnv(h, text, len);
        free(text);
    }
    for (size_t j = 0; j < c->np; j++)
        h = fnv_num(fnv_num(fnv_str(h, c->p[j].path), c->p[j].lo), c->p[j].hi);
    for (size_t k = 0; k < c->nruns; k++) {
        s->nr[k] = c->runs[k].nr;
        h = fnv_num(fnv_num(fnv_str(h, c->runs[k].id), (double)c->runs[k].nr), c->runs[k].duration);
    }
    for (size_t i = 0; i < c->nres; i++) {
        const sr_cal_resid *r = &c->res[i];
        h = fnv_num(fnv_num(fnv_num(fnv_str(h, r->label), r->field), r->sigma), r->t_lo);
        h = fnv_num(fnv_num(fnv_num(h, r->t_hi), r->f_lo), r->f_hi);
    }
    h = fnv_num(fnv_num(fnv_num(h, (double)c->opts.drive), c->opts.rtol), c->opts.speed_dt);
    s->fingerprint = h;
    return SR_OK;
}

static void put32(unsigned char *p, uint32_t v) { memcpy(p, &v, 4); }
static void put64(unsigned char *p, uint64_t v) { memcpy(p, &v, 8); }
static uint32_t get32(const unsigned char *p) { uint32_t v; memcpy(&v, p, 4); return v; }
static uint64_t get64(const unsigned char *p) { uint64_t v; memcpy(&v, p, 8); return v; }

sr_status cal_memo_write(const cal_memo *m, const cal_memo_shape *s, const char *path,
                         sr_error *err)
{
    char *data = NULL;
    size_t size = 0;
    FILE *o = open_memstream(&data, &size);
    if (!o)
        return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "memo");
    unsigned char h[HEADER_BYTES];
    memcpy(h, MAGIC, 8);
    put32(h + 8, 0x01020304u);
    put32(h + 12, (uint32_t)s->np);
    put32(h + 16, (uint32_t)s->nruns);
    put32(h + 20, 0);
    put64(h + 24, s->fingerprint);
    put64(h + 32, (uint64_t)m->n);
    bool ok = fwrite(h, 1, sizeof h, o) == sizeof h;
    for (size_t i = 0; ok && i < m->n; i++) {
        const entry *e = &m->e[i];
        unsigned char eh[8];
        put32(eh, (uint32_t)e->run);
        put32(eh + 4, e->ok ? 1u : 0u);
        ok = fwrite(eh, 1, 8, o) == 8 &&
             fwrite(m->pool + e->off, sizeof(double), m->np + e->nr, o) == m->np + e->nr;
    }
    ok = fclose(o) == 0 && ok;
    sr_status st = ok ? sr_write_file_atomic(path, data, size, true, err)
                      : sr_error_set(err, SR_E_NOMEM, path, -1, -1, "memo");
    free(data);
    return st;
}

static sr_status bad(sr_error *err, const char *name, size_t off, const char *what)
{
    return sr_error_set(err, SR_E_INVALID, name, (long long)off, -1, "memo of simulations: %s", what);
}

sr_status cal_memo_parse(cal_memo *m, const cal_memo_shape *s, const unsigned char *buf,
                         size_t len, const char *name, sr_error *err)
{
    if (m->np != s->np)
        return sr_error_set(err, SR_E_INTERNAL, name, -1, -1, "memo of %zu parameters for %zu",
                            m->np, s->np);
    if (len < HEADER_BYTES || memcmp(buf, MAGIC, 8))
        return bad(err, name, 0, "not a memo file (no SRCMEMO1 header)");
    if (get32(buf + 8) != 0x01020304u)
        return bad(err, name, 8, "written on a machine of another byte order");
    if (get32(buf + 12) != s->np || get32(buf + 16) != s->nruns || get32(buf + 20) != 0)
        return bad(err, name, 12, "written for another number of parameters or runs");
    if (get64(buf + 24) != s->fingerprint)
        return bad(err, name, 24,
                   "written for another calibration (vehicle, parameters, runs or options changed "
                   "since the emit: emit again)");
    uint64_t count = get64(buf + 32);
    size_t off = HEADER_BYTES;
    double x[SR_CAL_MAX_PARAMS], r[4096];
    for (uint64_t i = 0; i < count; i++) {
        if (len - off < 8)
            return bad(err, name, off, "ends inside an entry");
        uint32_t run = get32(buf + off), ok = get32(buf + off + 4);
        if (run >= s->nruns)
            return bad(err, name, off, "run index out of range");
        if (ok > 1)
            return bad(err, name, off + 4, "ok flag neither 0 nor 1");
        size_t nr = s->nr[run];
        if (s->np > SR_CAL_MAX_PARAMS || nr > sizeof r / sizeof *r)
            return bad(err, name, off, "entry larger than a calibration's");
        size_t need = (s->np + nr) * sizeof(double);
        if ((len - off - 8) < need)
            return bad(err, name, off, "ends inside an entry");
        memcpy(x, buf + off + 8, s->np * sizeof(double));
        memcpy(r, buf + off + 8 + s->np * sizeof(double), nr * sizeof(double));
        cal_memo_put(m, run, x, r, nr, ok == 1);
        off += 8 + need;
    }
    if (off != len)
        return bad(err, name, off, "bytes after the last entry");
    return SR_OK;
}

sr_status cal_memo_read(cal_memo *m, const cal_memo_shape *s, const char *path, sr_error *err)
{
    char *text = NULL;
    size_t len = 0;
    sr_status st = sr_read_file(path, &text, &len, err);
    if (st != SR_OK)
        return st;
    st = cal_memo_parse(m, s, (const unsigned char *)text, len, path, err);
    free(text);
    return st;
}
