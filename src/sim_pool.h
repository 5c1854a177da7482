/* sim_pool.h — many sim_run jobs on worker threads, each worker stepping up
 * to LANES runs of one layout together (lanes.h): the jobs are sorted into
 * classes of vehicles that compile alike, and a worker fills its lanes from
 * one class, refilling a lane as soon as its run ends.  Every job's result
 * and status are those sim_run gives it, bit for bit, whatever the number of
 * workers, the lanes or the order.  RK4 jobs share lanes; jobs with an
 * adaptive method run one at a time.  Plain C, no Lua. */
#ifndef VRSH_SIM_POOL_H
#define VRSH_SIM_POOL_H
#include <stddef.h>
#include "sim.h"

/* the status of a job the pool never started (after a failure elsewhere);
 * callers set it before the run when they need to tell */
enum { SIM_NOTRUN = -100 };

typedef struct SimJob {
    const Vehicle *veh;       /* read only; alive until sim_pool_finish */
    const Road *road;         /* NULL: flat */
    SimOptions opts;
    SimResult *res;           /* filled by the run */
    int status;               /* SIM_OK ...; untouched for a job never started */
    char err[256];
} SimJob;

typedef struct SimPool SimPool;

/* Start running jobs[order[0]], jobs[order[1]], ... jobs[order[norder-1]]
 * (order NULL: 0 .. norder-1) on `workers` threads (<= 0: every CPU) with
 * up to `lanes` runs per worker (1: one at a time; else up to LANES, fewer
 * when there are few jobs for the workers).  on_done, when not
 * NULL, is called on the worker's thread with a job's index after it ended
 * with SIM_OK.  After a job fails only jobs with lower indices are started,
 * so the failure reported is the one a serial run stops at; Ctrl-C
 * (vrsh_interrupted) and sim_pool_cancel stop the hand-out.  NULL when out
 * of memory or no thread could start. */
SimPool *sim_pool_start(SimJob *jobs, const size_t *order, size_t norder, int workers, int lanes,
                        void (*on_done)(void *ctx, size_t job), void *ctx);

/* Wait until every worker has stopped (1) or timeout seconds passed (0);
 * *done (may be NULL) receives the number of jobs that have ended. */
int sim_pool_wait(SimPool *p, double timeout, size_t *done);
void sim_pool_cancel(SimPool *p);

/* Join and free.  BATCH_OK (batch.h) when every job ran and succeeded; the
 * status of the failed job with the lowest index (in *failed); or
 * BATCH_EINTR when stopped before every job ran, with no failure. */
int sim_pool_finish(SimPool *p, size_t *failed);

/* start + finish */
int sim_pool_run(SimJob *jobs, const size_t *order, size_t norder, int workers, int lanes, size_t *failed);

#endif
