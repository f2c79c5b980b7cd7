/* qa_flag.c — a QA flag under construction (qa_internal.h): the ranges of
 * flagged samples, given in increasing order, as time ranges (s from the run
 * start) with their count; at most QA_MAX_RANGES ranges are listed. Used by
 * the per-sample checks (qa_stream.c) and the run checks (qa.c). */
#include "qa_internal.h"

#include "snowride/json.h"

/* ---- flags under construction (qa_internal.h) ---- */

void qa_flag_begin(qa_flag *f, const sr_channel *ch, const char *check, const char *severity)
{
    f->obj = cJSON_CreateObject();
    cJSON_AddStringToObject(f->obj, "check", check);
    cJSON_AddStringToObject(f->obj, "severity", severity);
    f->ranges = cJSON_AddArrayToObject(f->obj, "ranges");
    f->count = f->nranges = 0;
    f->open_from = f->last = -2;
    f->ch = ch;
}

static void flag_close_range(qa_flag *f)
{
    if (f->open_from < 0)
        return;
    if (f->nranges < QA_MAX_RANGES) {
        double r[2] = {sr_channel_time(f->ch, f->open_from), sr_channel_time(f->ch, f->last)};
        cJSON_AddItemToArray(f->ranges, cJSON_CreateDoubleArray(r, 2));
    }
    f->nranges++;
    f->open_from = -2;
}

/* Mark samples [a, b] (inclusive). */
void qa_flag_mark(qa_flag *f, int64_t a, int64_t b)
{
    if (f->open_from >= 0 && a <= f->last + 1) {
        if (b > f->last) {
            f->count += b - f->last;
            f->last = b;
        }
        return;
    }
    flag_close_range(f);
    f->open_from = a;
    f->last = b;
    f->count += b - a + 1;
}

void qa_flag_end(qa_flag *f, cJSON *flags, cJSON *threshold)
{
    flag_close_range(f);
    if (f->count == 0) {
        cJSON_Delete(f->obj);
        cJSON_Delete(threshold);
    } else {
        cJSON_AddNumberToObject(f->obj, "count", (double)f->count);
        cJSON_AddNumberToObject(f->obj, "nranges", (double)f->nranges);
        cJSON_AddItemToObject(f->obj, "threshold", threshold);
        cJSON_AddItemToArray(flags, f->obj);
    }
    f->obj = NULL;
}

void qa_flag_drop(qa_flag *f)
{
    cJSON_Delete(f->obj);
    f->obj = NULL;
}
