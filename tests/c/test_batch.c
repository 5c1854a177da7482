/* test_batch.c — the worker-thread batch (src/batch.c): results identical to
 * the serial run for any thread count (synthetic jobs and real sim_run jobs
 * on a shared truck and road), the lowest failing job reported, progress
 * through batch_wait, and Ctrl-C (vrsh_interrupt_flag set
 * from another thread) stopping a batch cleanly. */
#include "ctest.h"
#include "paper.h"
#include "batch.h"
#include "interrupt.h"
#include "sim.h"
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* synthetic jobs: a chaotic iteration whose result depends on every bit */
typedef struct { size_t n; double *out; int *runs; int fail_mod; } Synth;

static int synth_job(void *ctx, size_t i)
{
    Synth *s = ctx;
    double x = 0.1 + 0.8 * (double)(i % 97) / 97.0, acc = 0;
    for (int k = 0; k < 20000 + (int)(i % 7) * 3000; k++) { x = 3.99 * x * (1 - x); acc += x * 1e-3; }
    s->out[i] = acc;
    __atomic_fetch_add(&s->runs[i], 1, __ATOMIC_RELAXED);
    if (s->fail_mod && i > 0 && i % (size_t)s->fail_mod == 0) return 100 + (int)i;
    return 0;
}

static int synth_run(size_t n, int workers, double *out, int *runs, int fail_mod, size_t *failed)
{
    Synth s = { n, out, runs, fail_mod };
    return batch_run(n, workers, synth_job, &s, failed);
}

TEST(synthetic_results_identical_for_1_2_5_workers)
{
    enum { N = 301 };
    static double out1[N], out2[N], out5[N];
    static int r1[N], r2[N], r5[N];
    size_t f;
    CHECK(synth_run(N, 1, out1, r1, 0, &f) == BATCH_OK, "1 worker failed");
    CHECK(synth_run(N, 2, out2, r2, 0, &f) == BATCH_OK, "2 workers failed");
    CHECK(synth_run(N, 5, out5, r5, 0, &f) == BATCH_OK && f == N, "5 workers failed");
    CHECK(memcmp(out1, out2, sizeof out1) == 0 && memcmp(out1, out5, sizeof out1) == 0, "results differ");
    for (int i = 0; i < N; i++) CHECK(r1[i] == 1 && r2[i] == 1 && r5[i] == 1, "job %d ran %d/%d/%d times", i, r1[i], r2[i], r5[i]);
}

TEST(lowest_failing_job_reported_whatever_the_thread_count)
{
    enum { N = 200 };
    static double out[N];
    for (int w = 1; w <= 4; w++) {
        static int runs[N];
        memset(runs, 0, sizeof runs);
        size_t f = 0;
        int st = synth_run(N, w, out, runs, 37, &f);
        CHECK(st == 137 && f == 37, "%d workers: status %d at job %zu, expected 137 at 37", w, st, f);
        for (int i = 0; i <= 37; i++) CHECK(runs[i] == 1, "%d workers: job %d before the failure ran %d times", w, i, runs[i]);
        if (w == 1) for (int i = 38; i < N; i++) CHECK(runs[i] == 0, "serial: job %d after the failure ran", i);
    }
}

static int nap_job(void *ctx, size_t i)
{
    int *runs = ctx;
    struct timespec d = { 0, 2000000 };
    nanosleep(&d, NULL);
    __atomic_fetch_add(&runs[i], 1, __ATOMIC_RELAXED);
    return 0;
}

TEST(progress_polled_from_the_callers_thread)
{
    enum { N = 60 };
    static double out[N];
    static int runs[N];
    Synth s = { N, out, runs, 0 };
    Batch *b = batch_start(N, 2, nap_job, runs);
    CHECK(b != NULL, "batch_start failed");
    if (!b) return;
    CHECK(batch_workers(b) == 2, "%d workers", batch_workers(b));
    size_t done = 0, last = 0;
    int polls = 0, over = 0;
    while (!over) {
        over = batch_wait(b, 0.5, &done);
        CHECK(done >= last && done <= N, "done went from %zu to %zu", last, done);
        last = done; polls++;
    }
    CHECK(done == N, "over with %zu of %d done", done, N);
    CHECK(polls >= 10, "only %d polls: batch_wait should return on each finished job", polls);
    for (int i = 0; i < N; i++) CHECK(runs[i] == 1, "job %d ran %d times", i, runs[i]);
    CHECK(batch_finish(b, NULL) == BATCH_OK, "finish");
    CHECK(batch_run(0, 3, synth_job, &s, NULL) == BATCH_OK, "an empty batch");
    CHECK(batch_cpus() >= 1, "cpus");
}

/* a job that polls the flag like sim_run does, for up to 5 s */
static int slow_job(void *ctx, size_t i)
{
    int *started = ctx;
    __atomic_fetch_add(&started[i], 1, __ATOMIC_RELAXED);
    double t0 = now();
    while (now() - t0 < 5.0) {
        if (vrsh_interrupted()) return 7;
        struct timespec d = { 0, 1000000 };
        nanosleep(&d, NULL);
    }
    return 0;
}

/* sets the flag once the first 3 jobs are running (or after 2 s) */
static void *interrupter(void *arg)
{
    int *started = arg;
    double t0 = now();
    for (;;) {
        int n = __atomic_load_n(&started[0], __ATOMIC_RELAXED) + __atomic_load_n(&started[1], __ATOMIC_RELAXED)
              + __atomic_load_n(&started[2], __ATOMIC_RELAXED);
        if (n == 3 || now() - t0 > 2.0) break;
        struct timespec d = { 0, 1000000 };
        nanosleep(&d, NULL);
    }
    struct timespec d = { 0, 20000000 };
    nanosleep(&d, NULL);
    vrsh_interrupt_flag = 1;
    return NULL;
}

TEST(interrupt_stops_the_batch_and_joins_every_thread)
{
    enum { N = 40 };
    static int started[N];
    pthread_t th;
    double t0 = now();
    Batch *b = batch_start(N, 3, slow_job, started);
    CHECK(b != NULL, "batch_start");
    if (!b) return;
    pthread_create(&th, NULL, interrupter, started);
    size_t done = 0;
    while (!batch_wait(b, 0.1, &done)) {}
    size_t f = 0;
    int st = batch_finish(b, &f);
    pthread_join(th, NULL);
    double wall = now() - t0;
    int nstarted = 0;
    for (int i = 0; i < N; i++) nstarted += started[i];
    CHECK(st == 7 && f < 3, "status %d at job %zu (expected the jobs' own code 7 from one of the first 3)", st, f);
    CHECK(nstarted == 3 && done == 3, "%d jobs started, %zu done (3 workers, nothing after the interrupt)", nstarted, done);
    CHECK(wall < 4.0, "took %.2f s to stop (a job alone takes 5 s)", wall);
    /* flag already up: no job is handed out at all */
    memset(started, 0, sizeof started);
    CHECK(batch_run(N, 2, slow_job, started, &f) == BATCH_EINTR && f == N, "pre-set flag: not BATCH_EINTR");
    CHECK(started[0] == 0, "a job ran while the flag was up");
    vrsh_interrupt_flag = 0;
}

TEST(cancel_stops_handing_out)
{
    enum { N = 1000 };
    static double out[N];
    static int runs[N];
    Synth s = { N, out, runs, 0 };
    Batch *b = batch_start(N, 2, synth_job, &s);
    CHECK(b != NULL, "start");
    if (!b) return;
    size_t done;
    batch_wait(b, 0.01, &done);
    batch_cancel(b);
    while (!batch_wait(b, 0.1, &done)) {}
    int st = batch_finish(b, NULL);
    CHECK(st == BATCH_EINTR && done < N, "status %d, %zu done", st, done);
}

/* real simulations: 6 jobs (3 speeds x 2 trucks) on one shared road */
typedef struct { const Truck *t[2]; const Road *road; SimResult res[6]; int st[6]; } SimBatch;

static int sim_job(void *ctx, size_t i)
{
    SimBatch *sb = ctx;
    SimOptions o;
    sim_options_default(&o);
    o.speed = 10.0 + 5.0 * (double)(i % 3);
    o.record = 0;
    char err[200];
    sb->st[i] = paper_sim_run(sb->t[i / 3], sb->road, &o, &sb->res[i], err, sizeof err);
    return sb->st[i];
}

static Road *test_road(void)
{
    /* 120 m, two different deterministic rough tracks (sums of sines) */
    enum { NS = 1201 };
    static double l[NS], r[NS];
    for (int k = 0; k < NS; k++) {
        double x = k * 0.1;
        l[k] = 0.004 * sin(2 * M_PI * x / 7.3) + 0.002 * sin(2 * M_PI * x / 1.9 + 1) + 0.001 * sin(2 * M_PI * x / 0.7);
        r[k] = 0.004 * sin(2 * M_PI * x / 6.1 + 2) + 0.002 * sin(2 * M_PI * x / 2.3) + 0.001 * sin(2 * M_PI * x / 0.9 + 3);
    }
    char err[200];
    return road_new(NS, 0.1, l, r, err, sizeof err);
}

TEST(sim_run_batch_bitwise_identical_on_1_and_2_workers)
{
    Truck a, b;
    truck_default(&a); truck_default(&b);
    b.KT2 *= 1.5; b.KT3 *= 1.5;
    Road *road = test_road();
    CHECK(road != NULL, "road_new");
    if (!road) return;
    static SimBatch s1, s2;
    s1.t[0] = s2.t[0] = &a; s1.t[1] = s2.t[1] = &b; s1.road = s2.road = road;
    size_t f;
    int st1 = batch_run(6, 1, sim_job, &s1, &f);
    int st2 = batch_run(6, 2, sim_job, &s2, &f);
    CHECK(st1 == SIM_OK && st2 == SIM_OK, "statuses %d %d", st1, st2);
    for (int i = 0; i < 6; i++) {
        CHECK(memcmp(s1.res[i].wheel, s2.res[i].wheel, PAPER_NWHEEL * sizeof s1.res[i].wheel[0]) == 0, "job %d: wheel stats differ", i);
        CHECK(memcmp(s1.res[i].axle, s2.res[i].axle, PAPER_NAXLE * sizeof s1.res[i].axle[0]) == 0, "job %d: axle stats differ", i);
        CHECK(memcmp(s1.res[i].susp, s2.res[i].susp, PAPER_NSUSP * sizeof s1.res[i].susp[0]) == 0, "job %d: suspension stats differ", i);
        CHECK(s1.res[i].steps == s2.res[i].steps && s1.res[i].samples == s2.res[i].samples && s1.res[i].samples > 0,
              "job %d: steps/samples differ or empty", i);
        /* and the jobs are genuinely different: speed and truck matter */
        if (i > 0) CHECK(s1.res[i].axle[1].dlc != s1.res[i - 1].axle[1].dlc, "jobs %d and %d equal", i - 1, i);
    }
    for (int i = 0; i < 6; i++) { sim_result_free(&s1.res[i]); sim_result_free(&s2.res[i]); }
    road_free(road);
}

/* real simulations interrupted: 8 long runs (2 km at 20 km/h) on 2 workers */
typedef struct { const Truck *t; const Road *road; SimResult res[8]; int started[8]; } LongBatch;

static int long_job(void *ctx, size_t i)
{
    LongBatch *lb = ctx;
    __atomic_fetch_add(&lb->started[i], 1, __ATOMIC_RELAXED);
    SimOptions o;
    sim_options_default(&o);
    o.speed = 20.0 / 3.6;
    char err[200];
    return paper_sim_run(lb->t, lb->road, &o, &lb->res[i], err, sizeof err);
}

static void *interrupt_after_two(void *arg)
{
    int *started = arg;
    double t0 = now();
    while (__atomic_load_n(&started[0], __ATOMIC_RELAXED) + __atomic_load_n(&started[1], __ATOMIC_RELAXED) < 2
           && now() - t0 < 5.0) {
        struct timespec d = { 0, 1000000 };
        nanosleep(&d, NULL);
    }
    struct timespec d = { 0, 50000000 };
    nanosleep(&d, NULL);
    vrsh_interrupt_flag = 1;
    return NULL;
}

TEST(sim_run_batch_interrupted_mid_run)
{
    enum { NS = 40001 };
    static double h[NS];
    for (int k = 0; k < NS; k++) h[k] = 0.005 * sin(2 * M_PI * k * 0.05 / 3.1);
    char err[200];
    Road *road = road_new(NS, 0.05, h, NULL, err, sizeof err);
    CHECK(road != NULL, "road_new: %s", err);
    if (!road) return;
    Truck t;
    truck_default(&t);
    static LongBatch lb;
    lb.t = &t; lb.road = road;
    pthread_t th;
    double t0 = now();
    Batch *b = batch_start(8, 2, long_job, &lb);
    CHECK(b != NULL, "start");
    if (!b) { road_free(road); return; }
    pthread_create(&th, NULL, interrupt_after_two, lb.started);
    size_t done;
    while (!batch_wait(b, 0.1, &done)) {}
    size_t f;
    int st = batch_finish(b, &f);
    pthread_join(th, NULL);
    vrsh_interrupt_flag = 0;
    double wall = now() - t0;
    int nstarted = 0;
    for (int i = 0; i < 8; i++) nstarted += lb.started[i];
    CHECK(st == SIM_EINTR && f < 2, "status %d at job %zu, expected SIM_EINTR from job 0 or 1", st, f);
    CHECK(nstarted == 2, "%d runs started after the interrupt", nstarted);
    CHECK(wall < 3.0, "%.2f s to stop (one run takes 360 s simulated)", wall);
    for (int i = 0; i < 8; i++) {
        CHECK(lb.res[i].rec.n == 0, "job %d holds a record after the interrupt", i);
        sim_result_free(&lb.res[i]);
    }
    road_free(road);
}

int main(void)
{
    RUN(synthetic_results_identical_for_1_2_5_workers);
    RUN(lowest_failing_job_reported_whatever_the_thread_count);
    RUN(progress_polled_from_the_callers_thread);
    RUN(interrupt_stops_the_batch_and_joins_every_thread);
    RUN(cancel_stops_handing_out);
    RUN(sim_run_batch_bitwise_identical_on_1_and_2_workers);
    RUN(sim_run_batch_interrupted_mid_run);
    return ctest_failed != 0;
}
