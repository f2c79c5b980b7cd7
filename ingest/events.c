/* events.c — the time-flag switch's presses as run events, fed in windows
 * (ingest_internal.h), so the whole-run path and the streaming convert find
 * the same events with memory of one debounce interval.
 *
 * The time flag of the seed's sections 2.4.1-2.4.2 is a normally open
 * switch recorded at 500 Hz and 10 Hz. A press is the first rising crossing
 * of 60 % of the span that is still above 40 % debounce_s later: contact
 * bounce (a few ms) and glitches shorter than debounce_s are ignored, and
 * the event keeps the time of first contact. Releases are found the same
 * way. Sample i is decided when sample i + hold arrives (or at the end, with
 * the last sample), from a ring of hold + 1 samples. */
#include "ingest_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

bool ingest_switch_begin(ingest_switch *d, sr_run *run, size_t ch, double lo, double hi,
                         int64_t n, double debounce_s)
{
    memset(d, 0, sizeof *d);
    const sr_channel *c = &run->channels[ch];
    if (!(hi > lo) || n < 1)
        return false;
    d->run = run;
    d->ch = ch;
    d->n = n;
    d->on = lo + 0.6 * (hi - lo);
    d->off = lo + 0.4 * (hi - lo);
    double hd = ceil(debounce_s * c->rate); /* compared in double: no overflow */
    d->hold = hd < (double)n ? (int64_t)hd : n;
    if (d->hold < 1)
        d->hold = 1;
    d->cap = (size_t)d->hold + 1;
    d->ring = malloc(d->cap * sizeof *d->ring);
    d->next_i = 1;
    d->active = d->ring != NULL;
    return d->active;
}

static double at(const ingest_switch *d, int64_t i)
{
    return d->ring[(size_t)(i % (int64_t)d->cap)];
}

/* Decide sample i with its look-ahead sample j. */
static void decide(ingest_switch *d, int64_t i, int64_t j)
{
    double x = at(d, i), xj = at(d, j);
    const sr_channel *c = &d->run->channels[d->ch];
    if (!d->state && x >= d->on && xj > d->off) {
        sr_run_add_event(d->run, "flag", sr_channel_time(c, i));
        d->state = true;
        d->next_i = j + 1;
    } else if (d->state && x <= d->off && xj < d->on) {
        d->state = false;
        d->next_i = j + 1;
    } else {
        d->next_i = i + 1;
    }
}

void ingest_switch_feed(ingest_switch *d, const double *v, size_t n)
{
    if (!d->active)
        return;
    for (size_t k = 0; k < n; k++, d->pos++) {
        int64_t t = d->pos;
        d->ring[(size_t)(t % (int64_t)d->cap)] = v[k];
        if (t == 0) {
            d->state = v[k] >= d->on;
            continue;
        }
        int64_t i = t - d->hold;
        if (i >= 1 && i >= d->next_i)
            decide(d, i, t);
    }
}

void ingest_switch_end(ingest_switch *d)
{
    if (!d->active)
        return;
    /* the samples whose look-ahead runs past the end look at the last one */
    int64_t from = d->n - d->hold > d->next_i ? d->n - d->hold : d->next_i;
    for (int64_t i = from < 1 ? 1 : from; i < d->n; i++)
        if (i >= d->next_i)
            decide(d, i, d->n - 1);
    free(d->ring);
    d->ring = NULL;
    d->active = false;
}

void ingest_switch_free(ingest_switch *d)
{
    free(d->ring);
    d->ring = NULL;
    d->active = false;
}
