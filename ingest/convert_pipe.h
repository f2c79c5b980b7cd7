/* convert_pipe.h — the QA's first pass of convert in a worker thread
 * (convert_pipe.c). Private to ingest. */
#ifndef SNOWRIDE_CONVERT_PIPE_H
#define SNOWRIDE_CONVERT_PIPE_H

#include <stddef.h>
#include "qa_internal.h"

#define CONV_PIPE_WINDOW 65536 /* samples a slot holds */

typedef struct conv_pipe conv_pipe;
/* The worker for q; NULL (no memory or no thread): feed q directly. */
conv_pipe *conv_pipe_start(qa_stream *q);
/* The next free slot's buffers (CONV_PIPE_WINDOW samples each; waits for
 * the worker when all are queued): the decoded values go to raw, the
 * calibrated to cal. */
void conv_pipe_slot(conv_pipe *p, double **raw, double **cal);
/* The slot just filled, n values of channel ch, to the worker: what is
 * CONV_PIPE_CAL (cal only, no qa_stream_feed_raw), CONV_PIPE_BOTH, or
 * CONV_PIPE_SAME (raw only, the calibrated values equal to it: no
 * calibration, so no copy into cal). */
enum { CONV_PIPE_CAL, CONV_PIPE_BOTH, CONV_PIPE_SAME };
void conv_pipe_push(conv_pipe *p, size_t ch, size_t n, int what);
/* Waits until every slot is fed, ends the worker, frees p (NULL: nothing). */
void conv_pipe_stop(conv_pipe *p);

#endif
