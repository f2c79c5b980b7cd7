/* convert_pipe.c — the QA's first pass of `convert` in a second thread,
 * beside the decode (issue 18: convert within 4x the I/O bound).
 *
 * The decoding thread calibrates each window into a slot and writes it to
 * the run store; the worker takes the slots in the order they were filled
 * and feeds them to the QA (qa_stream_feed_raw, then qa_stream_feed); in
 * the QA's passes over the written store, the reader hands it half the
 * channels' windows the same way (calibrated values only). One
 * worker and first-in first-out: every channel's QA state sees the same
 * windows in the same order as without the thread, so the outputs are the
 * same bytes; the QA is only touched by the worker until conv_pipe_stop has
 * joined it. Memory: PIPE_SLOTS x 2 windows (4 MiB). */
#include "convert_pipe.h"

#include <pthread.h>
#include <stdlib.h>

#define PIPE_SLOTS 4

typedef struct slot {
    double *raw, *cal;
    size_t ch, n;
    int what;                /* CONV_PIPE_CAL / _BOTH / _SAME */
} slot;

struct conv_pipe {
    qa_stream *qa;
    pthread_t th;
    pthread_mutex_t mu;
    pthread_cond_t filled, freed;
    slot s[PIPE_SLOTS];
    size_t head, count;      /* the oldest filled slot; filled slots */
    bool done;
};

static void *pipe_run(void *arg)
{
    conv_pipe *p = arg;
    pthread_mutex_lock(&p->mu);
    for (;;) {
        while (p->count == 0 && !p->done)
            pthread_cond_wait(&p->filled, &p->mu);
        if (p->count == 0)
            break;
        slot *s = &p->s[p->head];
        pthread_mutex_unlock(&p->mu);
        if (s->what != CONV_PIPE_CAL)
            qa_stream_feed_raw(p->qa, s->ch, s->raw, s->n);
        qa_stream_feed(p->qa, s->ch, s->what == CONV_PIPE_SAME ? s->raw : s->cal, s->n);
        pthread_mutex_lock(&p->mu);
        p->head = (p->head + 1) % PIPE_SLOTS;
        p->count--;
        pthread_cond_signal(&p->freed);
    }
    pthread_mutex_unlock(&p->mu);
    return NULL;
}

static void pipe_free(conv_pipe *p)
{
    for (int i = 0; i < PIPE_SLOTS; i++) {
        free(p->s[i].raw);
        free(p->s[i].cal);
    }
    free(p);
}

conv_pipe *conv_pipe_start(qa_stream *qa)
{
    conv_pipe *p = calloc(1, sizeof *p);
    if (!p)
        return NULL;
    p->qa = qa;
    bool ok = true;
    for (int i = 0; i < PIPE_SLOTS; i++) {
        p->s[i].raw = malloc(CONV_PIPE_WINDOW * sizeof *p->s[i].raw);
        p->s[i].cal = malloc(CONV_PIPE_WINDOW * sizeof *p->s[i].cal);
        ok &= p->s[i].raw && p->s[i].cal;
    }
    if (!ok || pthread_mutex_init(&p->mu, NULL) != 0) {
        pipe_free(p);
        return NULL;
    }
    pthread_cond_init(&p->filled, NULL);
    pthread_cond_init(&p->freed, NULL);
    if (pthread_create(&p->th, NULL, pipe_run, p) != 0) {
        pthread_cond_destroy(&p->filled);
        pthread_cond_destroy(&p->freed);
        pthread_mutex_destroy(&p->mu);
        pipe_free(p);
        return NULL;
    }
    return p;
}

void conv_pipe_slot(conv_pipe *p, double **raw, double **cal)
{
    pthread_mutex_lock(&p->mu);
    while (p->count == PIPE_SLOTS)
        pthread_cond_wait(&p->freed, &p->mu);
    slot *s = &p->s[(p->head + p->count) % PIPE_SLOTS];
    pthread_mutex_unlock(&p->mu);
    *raw = s->raw;
    *cal = s->cal;
}

void conv_pipe_push(conv_pipe *p, size_t ch, size_t n, int what)
{
    pthread_mutex_lock(&p->mu);
    slot *s = &p->s[(p->head + p->count) % PIPE_SLOTS];
    s->ch = ch;
    s->n = n;
    s->what = what;
    p->count++;
    pthread_cond_signal(&p->filled);
    pthread_mutex_unlock(&p->mu);
}

void conv_pipe_stop(conv_pipe *p)
{
    if (!p)
        return;
    pthread_mutex_lock(&p->mu);
    p->done = true;
    pthread_cond_signal(&p->filled);
    pthread_mutex_unlock(&p->mu);
    pthread_join(p->th, NULL);
    pthread_cond_destroy(&p->filled);
    pthread_cond_destroy(&p->freed);
    pthread_mutex_destroy(&p->mu);
    pipe_free(p);
}
