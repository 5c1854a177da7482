/* batch.c — a fixed set of pthreads taking job indices in order from a
 * shared counter (see batch.h).  One mutex guards the counters; a condition
 * variable wakes the caller's thread on every finished job. */
#include "batch.h"
#include "interrupt.h"
#include <errno.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

struct Batch {
    BatchFn fn;
    void *ctx;
    size_t njobs;
    int nthreads;
    pthread_t *threads;
    pthread_mutex_t mu;
    pthread_cond_t cv;       /* signalled when a job ends or a worker exits */
    size_t next;             /* next job to hand out */
    size_t done;             /* jobs finished (successfully or not) */
    int running;             /* workers still in their loop */
    int stop;                /* no more hand-outs: interrupt or cancel */
    int status;              /* code of the failed job with the lowest index */
    size_t failed;           /* its index (njobs when none) */
};

int batch_cpus(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n >= 1 ? (n > 1024 ? 1024 : (int)n) : 1;
}

int batch_workers(const Batch *b) { return b->nthreads; }

static void *worker(void *arg)
{
    Batch *b = arg;
    pthread_mutex_lock(&b->mu);
    for (;;) {
        if (b->stop || b->next >= b->njobs) break;
        if (vrsh_interrupted()) { b->stop = 1; break; }
        size_t i = b->next++;
        /* after a failure only jobs below it still run: then the failure
         * reported is the lowest failing index, the one a serial run stops
         * at, whatever the number of threads */
        if (i > b->failed) continue;
        pthread_mutex_unlock(&b->mu);
        int rc = b->fn(b->ctx, i);
        pthread_mutex_lock(&b->mu);
        b->done++;
        if (rc != 0 && i < b->failed) { b->failed = i; b->status = rc; }
        pthread_cond_broadcast(&b->cv);
    }
    b->running--;
    pthread_cond_broadcast(&b->cv);
    pthread_mutex_unlock(&b->mu);
    return NULL;
}

Batch *batch_start(size_t njobs, int workers, BatchFn fn, void *ctx)
{
    Batch *b = calloc(1, sizeof *b);
    if (!b) { errno = ENOMEM; return NULL; }
    if (workers <= 0) workers = batch_cpus();
    if ((size_t)workers > njobs) workers = njobs > 0 ? (int)njobs : 1;
    b->fn = fn; b->ctx = ctx; b->njobs = njobs; b->failed = njobs;
    b->threads = calloc((size_t)workers, sizeof *b->threads);
    if (!b->threads) { free(b); errno = ENOMEM; return NULL; }
    if (pthread_mutex_init(&b->mu, NULL) != 0) { free(b->threads); free(b); errno = ENOMEM; return NULL; }
    if (pthread_cond_init(&b->cv, NULL) != 0) {
        pthread_mutex_destroy(&b->mu); free(b->threads); free(b); errno = ENOMEM; return NULL;
    }
    /* workers inherit a mask with every signal blocked: SIGINT reaches the caller */
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &old);
    int err = 0;
    pthread_mutex_lock(&b->mu);
    for (int k = 0; k < workers; k++) {
        err = pthread_create(&b->threads[k], NULL, worker, b);
        if (err != 0) break;
        b->nthreads++;
        b->running++;
    }
    pthread_mutex_unlock(&b->mu);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    if (b->nthreads == 0) {
        pthread_cond_destroy(&b->cv); pthread_mutex_destroy(&b->mu);
        free(b->threads); free(b);
        errno = err ? err : EAGAIN;
        return NULL;
    }
    return b;   /* fewer threads than asked is fine: they share the work */
}

int batch_wait(Batch *b, double timeout, size_t *done)
{
    pthread_mutex_lock(&b->mu);
    if (b->running > 0 && timeout > 0) {
        struct timespec until;
        clock_gettime(CLOCK_REALTIME, &until);
        double s = (double)until.tv_sec + until.tv_nsec * 1e-9 + timeout;
        until.tv_sec = (time_t)s;
        until.tv_nsec = (long)((s - (double)until.tv_sec) * 1e9);
        if (until.tv_nsec >= 1000000000L) { until.tv_sec++; until.tv_nsec -= 1000000000L; }
        size_t seen = b->done;
        /* one job finishing (or every worker leaving) ends the wait early */
        while (b->running > 0 && b->done == seen)
            if (pthread_cond_timedwait(&b->cv, &b->mu, &until) == ETIMEDOUT) break;
    }
    int over = b->running == 0;
    if (done) *done = b->done;
    pthread_mutex_unlock(&b->mu);
    return over;
}

void batch_cancel(Batch *b)
{
    pthread_mutex_lock(&b->mu);
    b->stop = 1;
    pthread_mutex_unlock(&b->mu);
}

int batch_finish(Batch *b, size_t *failed)
{
    for (int k = 0; k < b->nthreads; k++) pthread_join(b->threads[k], NULL);
    int status = b->failed < b->njobs ? b->status
               : b->done < b->njobs ? BATCH_EINTR : BATCH_OK;
    if (failed) *failed = b->failed;
    pthread_cond_destroy(&b->cv);
    pthread_mutex_destroy(&b->mu);
    free(b->threads);
    free(b);
    return status;
}

int batch_run(size_t njobs, int workers, BatchFn fn, void *ctx, size_t *failed)
{
    Batch *b = batch_start(njobs, workers, fn, ctx);
    if (!b) { if (failed) *failed = njobs; return BATCH_ENOMEM; }
    return batch_finish(b, failed);
}
