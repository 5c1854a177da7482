/* sim_pool.c — workers that run jobs in lanes (sim_pool.h).  One mutex
 * guards the hand-out: the jobs to run, in order, sorted into classes of
 * compatible vehicles (RK4 only; every other job is its own class of one
 * run at a time).  A worker takes the next job of its class for a free
 * lane; when its class is spent and its lanes are empty it takes the next
 * job in the global order, whose class becomes its own.  The lanes step
 * together; each run takes its samples, ends and is checked by sim.c's own
 * code (sim_run.h), and the statistics of its samples on the step grid are
 * metrics_lanes.c's, which repeats metrics_add lane by lane, so the results
 * are sim_run's. */
#include "sim_pool.h"
#include "batch.h"
#include "interrupt.h"
#include "lanes.h"
#include "metrics_lanes.h"
#include "sim_run.h"
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

struct SimPool {
    SimJob *jobs;
    size_t norder;
    size_t *order;            /* jobs to run, in hand-out order (owned copy) */
    size_t *cls;              /* class of order[k] */
    size_t ncls;
    size_t *cnext;            /* per class: next position in order to look at */
    size_t gnext;             /* global: next position in order to look at */
    unsigned char *taken;     /* per position in order */
    int lanes;
    void (*on_done)(void *ctx, size_t job);
    void *ctx;
    pthread_mutex_t mu;
    int stop;
    size_t done;
    size_t failed;            /* lowest failed job index; NONE: none */
    Batch *b;
};

#define NONE ((size_t)-1)

/* the next job of class c (NONE: of the class of the next job in the
 * order; *c receives it), or NONE.  After a failure the jobs with higher
 * indices are passed over, never started. */
static size_t take(SimPool *p, size_t *c)
{
    size_t got = NONE;
    pthread_mutex_lock(&p->mu);
    if (vrsh_interrupted()) p->stop = 1;
    if (!p->stop) {
        if (*c == NONE) {
            while (p->gnext < p->norder && (p->taken[p->gnext] || p->order[p->gnext] > p->failed))
                p->taken[p->gnext++] = 1;
            if (p->gnext < p->norder) *c = p->cls[p->gnext];
        }
        if (*c != NONE) {
            size_t k = p->cnext[*c];
            while (k < p->norder && (p->cls[k] != *c || p->taken[k] || p->order[k] > p->failed)) {
                if (p->cls[k] == *c) p->taken[k] = 1;
                k++;
            }
            p->cnext[*c] = k;
            if (k < p->norder) { p->taken[k] = 1; got = p->order[k]; }
        }
    }
    pthread_mutex_unlock(&p->mu);
    return got;
}

static void ended(SimPool *p, size_t i, int st)
{
    SimJob *j = &p->jobs[i];
    j->status = st;
    if (st == SIM_OK && p->on_done) p->on_done(p->ctx, i);
    pthread_mutex_lock(&p->mu);
    p->done++;
    if (st != SIM_OK && i < p->failed) p->failed = i;
    if (st == SIM_EINTR) p->stop = 1;
    pthread_mutex_unlock(&p->mu);
}

static void run_one(SimPool *p, size_t i)
{
    SimJob *j = &p->jobs[i];
    ended(p, i, sim_run(j->veh, j->road, &j->opts, j->res, j->err, sizeof j->err));
}

/* a lane's run */
typedef struct Slot {
    SimRun s;
    size_t job;               /* NONE: idle */
    int attached;             /* its statistics are in the lanes' (Lanes.ml) */
    int reads;                /* sim_rk4_reads: 0 when a sample on the grid feeds the statistics alone */
} Slot;

typedef struct Lanes {
    LaneModel lm;
    Slot slot[LANES];
    vlane ybuf[2][VEH_MAXSTATE], k1[VEH_MAXSTATE], FT[VEH_MAXTYRE], D[VEH_MAXLINK];
    vlane *y, *yn;            /* the state and the next one: ybuf's two halves, swapped by a step */
    LaneRoad road[2], mid;
    MetricsLanes ml;          /* the runs' statistics while they are here */
    int busy;                 /* bit l: lane l holds a run */
    /* each lane's k (its run's s->k, as a double) and step dt (0 in an idle
     * lane); the stages' times of the step, t + dt/2 and the next step's
     * start (k+1) dt, from them as sim.c's (t = k dt) */
    vlane kd, dt, tm, tn;
} Lanes;

static void lane_idle(Lanes *w, int l)
{
    w->slot[l].job = NONE;
    w->busy &= ~(1 << l);
    w->kd[l] = w->dt[l] = 0.0;
    lanemodel_set(&w->lm, l, NULL);
    for (int i = 0; i < w->lm.layout->nstate; i++) w->y[i][l] = 0.0;
}

static void lane_end(SimPool *p, Lanes *w, int l, int st)
{
    Slot *sl = &w->slot[l];
    size_t i = sl->job;
    if (sl->attached) metrics_lanes_detach(&w->ml, l);
    sl->attached = 0;
    ended(p, i, sim_end(&sl->s, st));
    lane_idle(w, l);
}

/* put job i into lane l: begun, at its initial state and road; a job that
 * ends at once (a bad option) leaves the lane idle */
static void lane_start(SimPool *p, Lanes *w, int l, size_t i, LaneRoad *now)
{
    SimJob *j = &p->jobs[i];
    Slot *sl = &w->slot[l];
    int st = sim_begin(&sl->s, j->veh, j->road, &j->opts, j->res, j->err, sizeof j->err);
    if (st != SIM_OK) { ended(p, i, st); return; }
    double y[VEH_MAXSTATE];
    sim_rk4_start(&sl->s, y);
    lanemodel_set(&w->lm, l, &sl->s.m);
    for (int k = 0; k < sl->s.n; k++) w->y[k][l] = y[k];
    lanes_road_lane(&w->lm, l, sl->s.t, now);
    sl->job = i;
    sl->reads = sim_rk4_reads(&sl->s);
    sl->attached = metrics_lanes_attach(&w->ml, l, &sl->s.met) == 0;
    w->busy |= 1 << l;
    w->kd[l] = 0.0;     /* sim_rk4_start's k */
    w->dt[l] = sl->s.dt;
    /* its first k1, which the lanes compute before anything else */
    sl->s.res->nrhs++;
}

/* lane l's samples at this step, any but the common one (a sample on the
 * grid that only the lanes' statistics read: run_lanes' own): need is
 * sim_rk4_needs, on_grid 1 when metrics_lanes_add has fed its statistics.
 * 1 when the lane's run has ended. */
static int lane_samples(SimPool *p, Lanes *w, int l, int need, int on_grid)
{
    Slot *sl = &w->slot[l];
    const int N = sl->s.n, nt = sl->s.ntyre;
    int over = 0, st = SIM_OK;
    if (need == SIM_NEED_ANY) {  /* nothing reads it but the statistics, not in the lanes' */
        metrics_add_strided(&sl->s.met, (const double *)w->FT + l, (const double *)w->D + l, LANES);
        over = sim_rk4_took(&sl->s);
    } else {
        /* a lane's values are copied out only where the sample reads them */
        double y[VEH_MAXSTATE], k1[VEH_MAXSTATE], FT[VEH_MAXTYRE], D[VEH_MAXLINK];
        if (need & SIM_NEED_Y) for (int i = 0; i < N; i++) y[i] = w->y[i][l];
        if (need & SIM_NEED_K1) for (int i = 0; i < N; i++) k1[i] = w->k1[i][l];
        for (int k = 0; k < nt; k++) FT[k] = w->FT[k][l];
        for (int k = 0; k < sl->s.nsusp; k++) D[k] = w->D[k][l];
        if (on_grid) st = sim_rk4_took_sample(&sl->s, y, k1, FT, D, &over);
        else {
            /* off the grid or several: sim.c's own loop, on the run's own statistics */
            if (sl->attached) metrics_lanes_detach(&w->ml, l);
            st = sim_rk4_samples(&sl->s, y, k1, FT, D, &over);
            if (sl->attached) sl->attached = metrics_lanes_attach(&w->ml, l, &sl->s.met) == 0;
        }
    }
    if (st != SIM_OK || over) { lane_end(p, w, l, st); return 1; }
    return 0;
}

/* Run class c in lanes until it is spent and its lanes are empty. */
static void run_lanes(SimPool *p, Lanes *w, size_t c, size_t first)
{
    const int N = p->jobs[first].veh->nstate, full = (1 << p->lanes) - 1;
    LaneRoad *now = &w->road[0], *end = &w->road[1];
    w->y = w->ybuf[0];
    w->yn = w->ybuf[1];
    /* w->ml: every lane empty since the last class (lane_end detaches) */
    for (int l = 0; l < LANES; l++) {
        w->slot[l].job = NONE;
        w->slot[l].attached = 0;
        w->kd[l] = w->dt[l] = 0.0;
    }
    w->busy = 0;
    for (int i = 0; i < N; i++) w->y[i] = (vlane){ 0 };
    memset(now, 0, sizeof *now);
    memset(end, 0, sizeof *end);
    size_t next = first;
    int spent = 0;
    for (;;) {
        /* fill the free lanes */
        for (int l = 0; l < p->lanes && w->busy != full && !spent; l++) {
            while (!(w->busy >> l & 1)) {
                size_t i = next != NONE ? next : take(p, &c);
                next = NONE;
                if (i == NONE) { spent = 1; break; }
                lane_start(p, w, l, i, now);
            }
        }
        const int busy = w->busy;
        if (!busy) return;
        lanes_rhs(&w->lm, now, w->y, w->k1, w->FT, w->D);
        /* grid: the lanes with one sample, on the grid, whose statistics are
         * the lanes'; those of them that nothing else reads are taken here
         * (the statistics are fed below, before any lane ends);
         * slow: the lanes whose samples lane_samples takes; over: the runs
         * past their last sample */
        int need[LANES] = { 0 }, grid = 0, slow = 0, over = 0, freed = 0;
        for (int l = 0; l < LANES; l++) {
            Slot *sl = &w->slot[l];
            if (!(busy >> l & 1)) continue;
            int when = sim_rk4_when(&sl->s);
            if (!when) {
                over |= (sl->s.j > sl->s.j1) << l;
                continue;
            }
            if (when == SIM_NEED_ANY && sl->attached) {
                grid |= 1 << l;
                if (!sl->reads) {
                    over |= sim_rk4_took(&sl->s) << l;
                    continue;
                }
            }
            need[l] = when == SIM_NEED_ANY ? when | sl->reads : when;
            slow |= 1 << l;
        }
        /* the statistics of every lane with one sample, on the grid, at once */
        if (grid) metrics_lanes_add(&w->ml, grid, w->FT, w->D);
        for (int rest = slow | over; rest; rest &= rest - 1) {
            int l = __builtin_ctz((unsigned)rest);
            if (over >> l & 1) { lane_end(p, w, l, SIM_OK); freed = 1; }
            else freed |= lane_samples(p, w, l, need[l], grid >> l & 1);
        }
        /* a freed lane takes its next run before the others step on */
        if (freed && !spent) continue;
        /* the times of every lane at once, each the value sim.c computes
         * from its k (an idle lane's: 0): the midpoint t + dt/2, the last
         * stage at the next step's (k+1) dt, whose road is the next step's
         * first */
        const vlane t = w->kd * w->dt;
        w->tm = t + 0.5 * w->dt;
        w->tn = (w->kd + 1.0) * w->dt;
        const double *h = (const double *)&w->dt, *tm = (const double *)&w->tm;
        const double *tn = (const double *)&w->tn;
        lanes_road(&w->lm, tm, &w->mid);
        lanes_road(&w->lm, tn, end);
        /* bit l of bad: lane l's new state fails sim_blown */
        int bad = lanes_rk4(&w->lm, h, w->y, w->k1, &w->mid, end, w->yn);
        w->kd += 1.0;       /* sim_rk4_stepped_to's k++, below */
        vlane *ysw = w->y; w->y = w->yn; w->yn = ysw;
        LaneRoad *sw = now; now = end; end = sw;
        for (int l = 0; l < LANES; l++) {
            Slot *sl = &w->slot[l];
            if (!(w->busy >> l & 1)) continue;
            SimResult *res = sl->s.res;
            res->nrhs += 3;
            double y[VEH_MAXSTATE];
            if (bad >> l & 1) for (int i = 0; i < N; i++) y[i] = w->y[i][l];
            int st = sim_rk4_stepped_to(&sl->s, tn[l], bad >> l & 1 ? y : NULL);
            if (st != SIM_OK) lane_end(p, w, l, st);
            else res->nrhs++;   /* its next k1, which the lanes compute next */
        }
    }
}

static int worker(void *ctx, size_t k)
{
    (void)k;
    SimPool *p = ctx;
    Lanes *w = NULL;
    if (p->lanes > 1 && posix_memalign((void **)&w, 64, sizeof *w) != 0) w = NULL;
    /* the lanes' statistics once per worker: their histogram buffers
     * (metrics_lanes.h) serve every class of the same or fewer channels */
    if (w) metrics_lanes_init(&w->ml);
    for (;;) {
        size_t c = NONE, i = take(p, &c);
        if (i == NONE) break;
        SimJob *j = &p->jobs[i];
        /* a class's lanes take their indices from its first job's vehicle */
        if (!w || j->opts.method != SIM_RK4 || lanemodel_init(&w->lm, j->veh) != 0) { run_one(p, i); continue; }
        run_lanes(p, w, c, i);
        lanemodel_free(&w->lm);
    }
    if (w) metrics_lanes_free(&w->ml);
    free(w);
    return 0;
}

/* classes: RK4 jobs of compatible vehicles share one; any other job has its own */
static int classify(SimPool *p)
{
    size_t *rep = malloc(p->norder * sizeof *rep), nrep = 0;   /* the RK4 classes' first positions */
    if (!rep) return -1;
    p->ncls = 0;
    for (size_t k = 0; k < p->norder; k++) {
        const SimJob *j = &p->jobs[p->order[k]];
        size_t c = NONE;
        int lanes = j->opts.method == SIM_RK4 && p->lanes > 1;
        for (size_t q = 0; lanes && q < nrep && c == NONE; q++)
            if (lanes_compatible(p->jobs[p->order[rep[q]]].veh, j->veh)) c = p->cls[rep[q]];
        if (c == NONE) {
            c = p->ncls++;
            p->cnext[c] = k;
            if (lanes) rep[nrep++] = k;
        }
        p->cls[k] = c;
    }
    free(rep);
    return 0;
}

static void pool_free(SimPool *p)
{
    free(p->order); free(p->cls); free(p->cnext); free(p->taken);
    free(p);
}

SimPool *sim_pool_start(SimJob *jobs, const size_t *order, size_t norder, int workers, int lanes,
                        void (*on_done)(void *ctx, size_t job), void *ctx)
{
    SimPool *p = calloc(1, sizeof *p);
    if (!p) return NULL;
    p->jobs = jobs;
    p->norder = norder;
    if (workers <= 0) workers = batch_cpus();
    /* lanes per worker: as many as keep every worker busy, up to LANES (8
     * jobs on 8 cores run one per core, 200 on 2 fill four lanes each) */
    size_t per = lanes > 1 ? (norder + (size_t)workers - 1) / (size_t)workers : 1;
    p->lanes = per < 1 ? 1 : per > LANES ? LANES : (int)per;
    p->on_done = on_done;
    p->ctx = ctx;
    p->failed = NONE;
    size_t n1 = norder ? norder : 1;
    p->order = malloc(n1 * sizeof *p->order);
    p->cls = malloc(n1 * sizeof *p->cls);
    p->cnext = malloc(n1 * sizeof *p->cnext);
    p->taken = calloc(n1, 1);
    if (!p->order || !p->cls || !p->cnext || !p->taken) { pool_free(p); return NULL; }
    for (size_t k = 0; k < norder; k++) p->order[k] = order ? order[k] : k;
    if (classify(p) != 0) { pool_free(p); return NULL; }
    if (pthread_mutex_init(&p->mu, NULL) != 0) { pool_free(p); return NULL; }
    size_t want = (norder + (size_t)p->lanes - 1) / (size_t)p->lanes;
    if (want < 1) want = 1;
    if ((size_t)workers > want) workers = (int)want;
    p->b = batch_start((size_t)workers, workers, worker, p);
    if (!p->b) { pthread_mutex_destroy(&p->mu); pool_free(p); return NULL; }
    return p;
}

int sim_pool_wait(SimPool *p, double timeout, size_t *done)
{
    int over = batch_wait(p->b, timeout, NULL);
    if (done) {
        pthread_mutex_lock(&p->mu);
        *done = p->done;
        pthread_mutex_unlock(&p->mu);
    }
    return over;
}

void sim_pool_cancel(SimPool *p)
{
    pthread_mutex_lock(&p->mu);
    p->stop = 1;
    pthread_mutex_unlock(&p->mu);
}

int sim_pool_finish(SimPool *p, size_t *failed)
{
    batch_finish(p->b, NULL);
    int st = BATCH_OK;
    if (p->failed != NONE) st = p->jobs[p->failed].status;
    else if (p->done < p->norder) st = BATCH_EINTR;
    if (failed) *failed = p->failed;
    pthread_mutex_destroy(&p->mu);
    pool_free(p);
    return st;
}

int sim_pool_run(SimJob *jobs, const size_t *order, size_t norder, int workers, int lanes, size_t *failed)
{
    SimPool *p = sim_pool_start(jobs, order, norder, workers, lanes, NULL, NULL);
    if (!p) { if (failed) *failed = NONE; return BATCH_ENOMEM; }
    return sim_pool_finish(p, failed);
}
