/* batch.h — run many independent jobs on worker threads (pthreads), e.g. one
 * sim_run per job over shared read-only trucks and roads.  Job i is a call
 * fn(ctx, i) that writes only its own output, so the results do not depend on
 * the number of workers.  The caller's thread stays free: it polls progress
 * with batch_wait and may cancel; Ctrl-C (vrsh_interrupted) stops the hand-out
 * of further jobs.  Plain C, no Lua. */
#ifndef VRSH_BATCH_H
#define VRSH_BATCH_H
#include <stddef.h>

/* Run job i; 0 on success, any other value is the job's own error code
 * (returned by batch_finish with the job's index). */
typedef int (*BatchFn)(void *ctx, size_t i);

/* batch_finish status when vrsh_interrupted() stopped the batch before a
 * job reported an error of its own. */
enum { BATCH_OK = 0, BATCH_EINTR = -1, BATCH_ENOMEM = -2 };

typedef struct Batch Batch;

/* Start min(workers, njobs) threads (workers <= 0: batch_cpus()).  NULL when
 * out of memory or when no thread could be created (errno is set).  Worker
 * threads block all signals, so Ctrl-C is handled by the caller's thread. */
Batch *batch_start(size_t njobs, int workers, BatchFn fn, void *ctx);

/* Wait until the batch is over or `timeout` seconds have passed (0: just
 * poll).  *done (may be NULL) receives the number of finished jobs.
 * Returns 1 when every worker has stopped (all jobs done, or the batch was
 * stopped by an error, an interrupt or batch_cancel), else 0.  After a job
 * fails, only jobs with lower indices are still started. */
int batch_wait(Batch *b, double timeout, size_t *done);

/* Stop handing out jobs; the jobs already running finish. */
void batch_cancel(Batch *b);

/* Join every thread and free the batch.  Returns BATCH_OK when every job
 * succeeded; otherwise the code of the failed job with the lowest index
 * (that index in *failed, may be NULL), or BATCH_EINTR when interrupted or
 * cancelled with no job failure. */
int batch_finish(Batch *b, size_t *failed);

/* batch_start + batch_finish: run all jobs and wait. */
int batch_run(size_t njobs, int workers, BatchFn fn, void *ctx, size_t *failed);

/* Online processor count (>= 1). */
int batch_cpus(void);

/* Threads in use by b (after batch_start). */
int batch_workers(const Batch *b);

#endif
