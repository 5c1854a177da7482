/* bench_core.c — C-level figures for bench/bench.lua: the cost of one
 * right-hand side of the paper's truck through the general vehicle engine
 * (src/model.c) and through the hand-written 14-DOF code it replaced
 * (bench/paper_rhs.c), side by side on the same states of a real trajectory
 * (class C road, 72 km/h), and of their parts (the ten road evaluations and
 * the six tanh of the suspension friction); both also inside the same
 * fixed-step RK4 loop (real time factor, record off, no statistics); and
 * the lanes (lanes.h): four such states per evaluation, the same RK4 loop
 * with four runs in the lanes (per lane).
 * Prints "key value" lines.  Links the core objects like the C unit tests. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "iso8608.h"
#include "lanes.h"
#include "model.h"
#include "paper_rhs.h"
#include "road.h"
#include "sim.h"
#include "sim_pool.h"
#include "stability.h"
#include "truck.h"
#include "vehicle.h"

#define NST 2000       /* states kept from the trajectory */
#define REPS 7         /* repetitions; the median is printed */
#define NS 28          /* the paper truck's state size */

/* CPU time of this (single-threaded) process: time spent descheduled on a
 * busy machine does not count */
static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp);
    return v[n / 2];
}

static volatile double sink;   /* keeps the timed work from being optimised away */

/* the same classic RK4 loop (road shared by the two midpoint stages) over
 * `seconds` of travel for either engine; returns CPU seconds */
static double rk4_general(const Model *m, double seconds)
{
    double y[NS] = { 0 }, k1[NS], k2[NS], k3[NS], k4[NS], yt[NS], dt = 1e-3;
    ModelRoad ra, mid, rb, *a = &ra, *b = &rb;   /* swapped, not copied */
    long n = (long)(seconds / dt);
    double t0 = now();
    model_road(m, 0.0, a);
    for (long k = 0; k < n; k++) {
        double t = (double)k * dt;
        model_road(m, t + 0.5 * dt, &mid);
        model_road(m, t + dt, b);
        model_rhs_road(m, a, y, k1, NULL, NULL);
        for (int i = 0; i < NS; i++) yt[i] = y[i] + 0.5 * dt * k1[i];
        model_rhs_road(m, &mid, yt, k2, NULL, NULL);
        for (int i = 0; i < NS; i++) yt[i] = y[i] + 0.5 * dt * k2[i];
        model_rhs_road(m, &mid, yt, k3, NULL, NULL);
        for (int i = 0; i < NS; i++) yt[i] = y[i] + dt * k3[i];
        model_rhs_road(m, b, yt, k4, NULL, NULL);
        for (int i = 0; i < NS; i++) y[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        ModelRoad *s = a; a = b; b = s;
    }
    sink = y[3];
    return now() - t0;
}

static double rk4_paper(const Paper *m, double seconds)
{
    double y[NS] = { 0 }, k1[NS], k2[NS], k3[NS], k4[NS], yt[NS], dt = 1e-3;
    PaperRoadIn ra, mid, rb, *a = &ra, *b = &rb;   /* swapped, not copied */
    long n = (long)(seconds / dt);
    double t0 = now();
    paper_road(m, 0.0, a);
    for (long k = 0; k < n; k++) {
        double t = (double)k * dt;
        paper_road(m, t + 0.5 * dt, &mid);
        paper_road(m, t + dt, b);
        paper_rhs_road(m, a, y, k1, NULL, NULL);
        for (int i = 0; i < NS; i++) yt[i] = y[i] + 0.5 * dt * k1[i];
        paper_rhs_road(m, &mid, yt, k2, NULL, NULL);
        for (int i = 0; i < NS; i++) yt[i] = y[i] + 0.5 * dt * k2[i];
        paper_rhs_road(m, &mid, yt, k3, NULL, NULL);
        for (int i = 0; i < NS; i++) yt[i] = y[i] + dt * k3[i];
        paper_rhs_road(m, b, yt, k4, NULL, NULL);
        for (int i = 0; i < NS; i++) y[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        PaperRoadIn *s = a; a = b; b = s;
    }
    sink = y[3];
    return now() - t0;
}

/* the RK4 loop of rk4_general with LANES runs of m in the lanes (the
 * lanes' own step, road shared as there); CPU seconds.  roads 0: the roads
 * read before the loop, a cycle of NR steps from t = 2 s (every axle on
 * the road), and taken from memory in it: what the roads cost is the
 * difference */
static double rk4_lanes(const Model *m, double seconds, int roads)
{
    enum { NR = 256 };
    LaneModel lm;
    if (lanemodel_init(&lm, m->veh) != 0) return NAN;
    for (int l = 0; l < LANES; l++) lanemodel_set(&lm, l, m);
    static vlane y[NS], k1[NS], yn[NS];
    static LaneRoad ra, mid, rb, pre[2 * NR];
    double dt = 1e-3, h[LANES], tl[LANES];
    for (int l = 0; l < LANES; l++) h[l] = dt;
    for (int i = 0; i < NS; i++) y[i] = (vlane){ 0 };
    if (!roads)
        for (int k = 0; k < NR; k++) {
            for (int l = 0; l < LANES; l++) tl[l] = (double)(2000 + k) * dt + 0.5 * dt;
            lanes_road(&lm, tl, &pre[2 * k]);
            for (int l = 0; l < LANES; l++) tl[l] = (double)(2000 + k + 1) * dt;
            lanes_road(&lm, tl, &pre[2 * k + 1]);
        }
    long n = (long)(seconds / dt);
    double t0 = now();
    LaneRoad *a = &ra, *b = &rb;
    const LaneRoad *now_r = a, *mid_r = &mid, *end_r = b;
    for (int l = 0; l < LANES; l++) tl[l] = 0.0;
    lanes_road(&lm, tl, a);
    if (!roads) now_r = &pre[2 * NR - 1];
    for (long k = 0; k < n; k++) {
        if (roads) {
            double t = (double)k * dt;
            for (int l = 0; l < LANES; l++) tl[l] = t + 0.5 * dt;
            lanes_road(&lm, tl, &mid);
            for (int l = 0; l < LANES; l++) tl[l] = (double)(k + 1) * dt;
            lanes_road(&lm, tl, b);
            now_r = a; mid_r = &mid; end_r = b;
        } else {
            mid_r = &pre[2 * (k % NR)];
            end_r = &pre[2 * (k % NR) + 1];
        }
        lanes_rhs(&lm, now_r, y, k1, NULL, NULL);
        lanes_rk4(&lm, h, y, k1, mid_r, end_r, yn);
        memcpy(y, yn, sizeof y);
        if (roads) { LaneRoad *s = a; a = b; b = s; }
        else now_r = end_r;
    }
    sink = y[3][0];
    double cpu = now() - t0;
    lanemodel_free(&lm);
    return cpu;
}

/* a road of class cls, length m, seed: road.iso8608's defaults otherwise */
static Road *iso_road(const char *cls, double length, unsigned long seed, char *err, size_t errlen)
{
    IsoSpec spec;
    iso8608_defaults(&spec);
    snprintf(spec.cls, sizeof spec.cls, "%s", cls);
    spec.Gd0 = iso8608_class_Gd0(cls);
    spec.length = length;
    spec.seed = seed;
    return iso8608_generate(&spec, err, errlen);
}

/* BENCH_CORE_ONLY=targets: issue 18's one-run and batch targets against the
 * old code's RK4 loop, the two alternating in this one process, so that a
 * change of the machine's speed (the VM's changes by half within seconds)
 * meets both alike; sums of CPU time over the pairs.  One run: the bench's
 * (paper truck, class C, 1000 m, 72 km/h, record off) by sim_run, which is
 * simulate() without Lua, against 10 s of the old loop, 20 pairs; the
 * batch: bench.lua's 200 runs (5 classes x 4 seeds x 30..120 km/h, 500 m)
 * on one worker in lanes, 3 times, with 2 s of the old loop run on the
 * worker's thread as each job ends (the pool's on_done), its CPU time
 * taken out of the batch's. */
typedef struct OldBeside { const Paper *old; double cpu, sim; } OldBeside;
static double thread_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}
static void old_beside(void *ctx, size_t job)
{
    (void)job;
    OldBeside *b = ctx;
    double t0 = thread_now();
    (void)rk4_paper(b->old, 2.0);
    b->cpu += thread_now() - t0;
    b->sim += 2.0;
}

static int targets(const Vehicle *veh, const Paper *old)
{
    char err[256];
    Road *r = iso_road("C", 1000, 1, err, sizeof err);
    if (!r) { fprintf(stderr, "bench_core: %s\n", err); return 1; }
    double one_sim = 0.0, one_cpu = 0.0, old_sim = 0.0, old_cpu = 0.0;
    for (int pair = 0; pair < 20; pair++) {
        SimOptions o;
        sim_options_default(&o);
        o.speed = 20.0;
        o.record = 0;
        SimResult res;
        double t0 = now();
        int st = sim_run(veh, r, &o, &res, err, sizeof err);
        one_cpu += now() - t0;
        if (st != SIM_OK) { fprintf(stderr, "bench_core: %s\n", err); return 1; }
        one_sim += res.duration;
        sim_result_free(&res);
        old_cpu += rk4_paper(old, 10.0);
        old_sim += 10.0;
    }
    printf("one_x_realtime %.0f\nold_x_realtime %.0f\none_ratio %.4f\n", one_sim / one_cpu, old_sim / old_cpu,
           (one_sim / one_cpu) / (old_sim / old_cpu));
    road_free(r);
    enum { NJ = 200 };
    static SimJob jobs[NJ];
    Road *roads[20];
    const char *cls[5] = { "A", "B", "C", "D", "E" };
    int nr = 0;
    for (int c = 0; c < 5; c++)
        for (int seed = 1; seed <= 4; seed++)
            if (!(roads[nr++] = iso_road(cls[c], 500, (unsigned long)seed, err, sizeof err))) {
                fprintf(stderr, "bench_core: %s\n", err);
                return 1;
            }
    double b_sim = 0.0, b_cpu = 0.0;
    OldBeside ob = { old, 0.0, 0.0 };
    for (int pair = 0; pair < 3; pair++) {
        for (int j = 0; j < NJ; j++) {
            SimJob *J = &jobs[j];
            memset(J, 0, sizeof *J);
            J->veh = veh;
            J->road = roads[j / 10];
            sim_options_default(&J->opts);
            J->opts.speed = (30.0 + 10.0 * (j % 10)) / 3.6;
            J->opts.record = 0;
            J->res = calloc(1, sizeof *J->res);
            if (!J->res) return 1;
        }
        double t0 = now(), ob0 = ob.cpu;
        SimPool *pool = sim_pool_start(jobs, NULL, NJ, 1, LANES, old_beside, &ob);
        if (!pool) { fprintf(stderr, "bench_core: out of memory\n"); return 1; }
        size_t failed = 0;
        int st = sim_pool_finish(pool, &failed);   /* joins the worker */
        b_cpu += now() - t0 - (ob.cpu - ob0);
        if (st != 0) {
            fprintf(stderr, "bench_core: batch job %zu: %s\n", failed, failed < NJ ? jobs[failed].err : "stopped");
            return 1;
        }
        for (int j = 0; j < NJ; j++) {
            b_sim += jobs[j].res->duration;
            sim_result_free(jobs[j].res);
            free(jobs[j].res);
        }
    }
    printf("batch_x_realtime %.0f\nbatch_old_x_realtime %.0f\nbatch_ratio %.4f\n", b_sim / b_cpu, ob.sim / ob.cpu,
           (b_sim / b_cpu) / (ob.sim / ob.cpu));
    for (int k = 0; k < nr; k++) road_free(roads[k]);
    return 0;
}

int main(void)
{
    char err[256];
    IsoSpec spec;
    iso8608_defaults(&spec);
    spec.length = 1100;
    Road *r = iso8608_generate(&spec, err, sizeof err);
    if (!r) { fprintf(stderr, "bench_core: %s\n", err); return 1; }
    Truck t;
    truck_default(&t);
    VehDesc *desc = malloc(sizeof *desc);
    truck_describe(&t, desc);
    Vehicle *veh = vehicle_new(desc, err, sizeof err);
    free(desc);
    if (!veh) { fprintf(stderr, "bench_core: %s\n", err); return 1; }
    double v = 20.0;
    Model m;
    model_init(&m, veh, r, v);
    Paper old;
    if (paper_init(&old, &t, r, v, err, sizeof err) != 0) { fprintf(stderr, "bench_core: %s\n", err); return 1; }
    /* BENCH_CORE_ONLY: one figure alone.  targets: the targets alternating
     * with the old code (targets() above); old: the old code's RK4 loop
     * alone, best of three short runs (bench.lua measures it beside each
     * figure it scales); old1: one loop of it over 1000 s (about a second):
     * two at once against one alone are what this machine gives two
     * independent processes on two cores.  lanes: the lanes' RK4 loop
     * (four runs, the k1 right-hand side, the step, the two roads), ns per
     * step of the four, with its roads and without, alternating 10 times
     * each, the fastest of each: how a change to lanes.c is judged (two
     * builds, each run a few times in turn).  Anything else: every figure. */
    const char *only = getenv("BENCH_CORE_ONLY");
    if (only && (!strcmp(only, "targets") || !strcmp(only, "old") || !strcmp(only, "old1") || !strcmp(only, "lanes"))) {
        int st = 0;
        if (!strcmp(only, "targets")) st = targets(veh, &old);
        else if (!strcmp(only, "old1")) printf("paper_rk4_x_realtime %.0f\n", 1000.0 / rk4_paper(&old, 1000.0));
        else if (!strcmp(only, "lanes")) {
            double best[2] = { INFINITY, INFINITY }, sim = 20.0;
            for (int rep = 0; rep < 20; rep++) best[rep & 1] = fmin(best[rep & 1], rk4_lanes(&m, sim, rep & 1));
            printf("lanes_step_ns %.1f\nlanes_step_noroad_ns %.1f\n", best[1] / (sim / 1e-3) * 1e9,
                   best[0] / (sim / 1e-3) * 1e9);
        } else {
            double best = 0.0, sim = 20.0;
            for (int rep = 0; rep < 3; rep++) best = fmax(best, sim / rk4_paper(&old, sim));
            printf("paper_rk4_x_realtime %.0f\n", best);
        }
        road_free(r);
        vehicle_unref(veh);
        return st;
    }

    /* a trajectory by classic RK4 at 1 ms over 1000 m; keep NST states */
    static double ys[NST][NS], ts[NST];
    double y[NS] = { 0 }, k1[NS], k2[NS], k3[NS], k4[NS], yt[NS];
    double dt = 1e-3;
    long nsteps = (long)(1000.0 / v / dt), every = nsteps / NST;
    int kept = 0;
    for (long k = 0; k < nsteps; k++) {
        double tt = (double)k * dt;
        if (k % every == 0 && kept < NST) { memcpy(ys[kept], y, sizeof y); ts[kept++] = tt; }
        model_rhs(&m, tt, y, k1, NULL, NULL);
        for (int i = 0; i < NS; i++) yt[i] = y[i] + 0.5 * dt * k1[i];
        model_rhs(&m, tt + 0.5 * dt, yt, k2, NULL, NULL);
        for (int i = 0; i < NS; i++) yt[i] = y[i] + 0.5 * dt * k2[i];
        model_rhs(&m, tt + 0.5 * dt, yt, k3, NULL, NULL);
        for (int i = 0; i < NS; i++) yt[i] = y[i] + dt * k3[i];
        model_rhs(&m, tt + dt, yt, k4, NULL, NULL);
        for (int i = 0; i < NS; i++) y[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }

    /* the two engines agree on these states (to rounding) */
    double worst = 0.0;
    for (int i = 0; i < kept; i++) {
        double a[NS], b[NS];
        model_rhs(&m, ts[i], ys[i], a, NULL, NULL);
        paper_rhs(&old, ts[i], ys[i], b, NULL, NULL);
        for (int j = NS / 2; j < NS; j++) worst = fmax(worst, fabs(a[j] - b[j]) / (1e-3 + fabs(b[j])));
    }

    double rhs[REPS], rhsf[REPS], prhs[REPS], prhsf[REPS], road[REPS], th[REPS], rk[REPS], prk[REPS];
    int passes = getenv("BENCH_CORE_PASSES") ? atoi(getenv("BENCH_CORE_PASSES")) : 50;   /* 1: under callgrind */
    double calls = (double)passes * kept, sim_s = getenv("BENCH_CORE_SIM") ? atof(getenv("BENCH_CORE_SIM")) : 30.0;
    for (int rep = 0; rep < REPS; rep++) {
        double dy[NS], FT[16], D[16], acc = 0.0;
        double t0 = now();
        for (int p = 0; p < passes; p++)
            for (int i = 0; i < kept; i++) { model_rhs(&m, ts[i], ys[i], dy, NULL, NULL); acc += dy[20]; }
        rhs[rep] = (now() - t0) / calls * 1e9;
        t0 = now();
        for (int p = 0; p < passes; p++)
            for (int i = 0; i < kept; i++) { model_rhs(&m, ts[i], ys[i], dy, FT, D); acc += FT[3]; }
        rhsf[rep] = (now() - t0) / calls * 1e9;
        t0 = now();
        for (int p = 0; p < passes; p++)
            for (int i = 0; i < kept; i++) { paper_rhs(&old, ts[i], ys[i], dy, NULL, NULL); acc += dy[20]; }
        prhs[rep] = (now() - t0) / calls * 1e9;
        t0 = now();
        for (int p = 0; p < passes; p++)
            for (int i = 0; i < kept; i++) { paper_rhs(&old, ts[i], ys[i], dy, FT, D); acc += FT[3]; }
        prhsf[rep] = (now() - t0) / calls * 1e9;
        /* the road input of one evaluation: 5 axles x 2 tracks */
        t0 = now();
        for (int p = 0; p < passes; p++)
            for (int i = 0; i < kept; i++)
                for (int a = 0; a < 5; a++)
                    for (int s = 0; s < 2; s++) {
                        double h, dh;
                        road_eval(r, s, v * ts[i] - old.d[a], &h, &dh);
                        acc += h + dh;
                    }
        road[rep] = (now() - t0) / calls * 1e9;
        /* six tanh of suspension rates over vmu (rates from the trajectory) */
        t0 = now();
        for (int p = 0; p < passes; p++)
            for (int i = 0; i < kept; i++) {
                const double *w = ys[i] + NS / 2;
                for (int k = 0; k < 6; k++) acc += tanh((w[6 + k] - w[k % 3]) * old.inv_vmu);
            }
        th[rep] = (now() - t0) / calls * 1e9;
        sink = acc;
        /* both engines in the same RK4 loop, alternating */
        rk[rep] = sim_s / rk4_general(&m, sim_s);
        prk[rep] = sim_s / rk4_paper(&old, sim_s);
    }
    /* the lanes: the same states four at a time, the road included as in
     * model_rhs, and the RK4 loop with four runs in the lanes */
    double lrhs[REPS], lrk[REPS];
    {
        LaneModel lm;
        if (lanemodel_init(&lm, veh) != 0) { fprintf(stderr, "bench_core: out of memory\n"); return 1; }
        for (int l = 0; l < LANES; l++) lanemodel_set(&lm, l, &m);
        int groups = kept / LANES;
        vlane (*Y)[NS] = NULL;
        if (posix_memalign((void **)&Y, 64, (size_t)groups * sizeof *Y) != 0) return 1;
        for (int g = 0; g < groups; g++)
            for (int i = 0; i < NS; i++)
                for (int l = 0; l < LANES; l++) Y[g][i][l] = ys[LANES * g + l][i];
        static LaneRoad in;
        for (int rep = 0; rep < REPS; rep++) {
            vlane dy[NS];
            double acc = 0.0, t0 = now();
            for (int p = 0; p < passes; p++)
                for (int g = 0; g < groups; g++) {
                    lanes_road(&lm, &ts[LANES * g], &in);
                    lanes_rhs(&lm, &in, Y[g], dy, NULL, NULL);
                    acc += dy[20][1];
                }
            lrhs[rep] = (now() - t0) / ((double)passes * groups * LANES) * 1e9;
            sink = acc;
            lrk[rep] = LANES * sim_s / rk4_lanes(&m, sim_s, 1);
        }
        free(Y);
        lanemodel_free(&lm);
    }
    /* the same positions on a 100 km road: evaluation is a direct index */
    spec.length = 100000;
    Road *rl = iso8608_generate(&spec, err, sizeof err);
    if (!rl) { fprintf(stderr, "bench_core: %s\n", err); return 1; }
    double roadl[REPS];
    for (int rep = 0; rep < REPS; rep++) {
        double acc = 0.0, t0 = now();
        for (int p = 0; p < passes; p++)
            for (int i = 0; i < kept; i++)
                for (int a = 0; a < 5; a++)
                    for (int s = 0; s < 2; s++) {
                        double h, dh;
                        road_eval(rl, s, v * ts[i] - old.d[a], &h, &dh);
                        acc += h + dh;
                    }
        roadl[rep] = (now() - t0) / calls * 1e9;
        sink = acc;
    }
    road_free(rl);
    /* fixed costs of every run: building the vehicle (statics), the RK4
     * stability check of a new vehicle, and a whole sim_run of 0.1 s on the
     * road (set-up, statistics with their histogram; the limit is cached) */
    double build[REPS], stab[REPS], run[REPS];
    for (int rep = 0; rep < REPS; rep++) {
        VehDesc *d = malloc(sizeof *d);
        truck_describe(&t, d);
        double t0 = now();
        Vehicle *vs[20];
        for (int k = 0; k < 20; k++) vs[k] = vehicle_new(d, err, sizeof err);
        build[rep] = (now() - t0) / 20 * 1e6;
        t0 = now();
        for (int k = 0; k < 20; k++) { Stability sb; stability_rk4(vs[k], &sb, err, sizeof err); }
        stab[rep] = (now() - t0) / 20 * 1e6;
        for (int k = 0; k < 20; k++) vehicle_unref(vs[k]);
        free(d);
        SimOptions o;
        sim_options_default(&o);
        o.speed = v; o.warmup = 0.0; o.duration = 0.1; o.record = 0;
        t0 = now();
        for (int k = 0; k < 20; k++) {
            SimResult res;
            sim_run(veh, r, &o, &res, err, sizeof err);
            sim_result_free(&res);
        }
        run[rep] = (now() - t0) / 20 * 1e6;
    }
    printf("engines_max_rel_diff %.3g\n", worst);
    printf("build_us %.1f\n", median(build, REPS));
    printf("stability_us %.1f\n", median(stab, REPS));
    printf("run_0.1s_us %.1f\n", median(run, REPS));
    printf("rhs_ns %.1f\n", median(rhs, REPS));
    printf("rhs_out_ns %.1f\n", median(rhsf, REPS));
    printf("paper_rhs_ns %.1f\n", median(prhs, REPS));
    printf("paper_rhs_out_ns %.1f\n", median(prhsf, REPS));
    printf("rk4_x_realtime %.0f\n", median(rk, REPS));
    printf("paper_rk4_x_realtime %.0f\n", median(prk, REPS));
    printf("road10_ns %.1f\n", median(road, REPS));
    printf("tanh6_ns %.1f\n", median(th, REPS));
    printf("road10_long_ns %.1f\n", median(roadl, REPS));
    printf("lanes_rhs_ns_per_lane %.1f\n", median(lrhs, REPS));
    printf("lanes_rk4_x_realtime_per_core %.0f\n", median(lrk, REPS));
    road_free(r);
    vehicle_unref(veh);
    return 0;
}
