/* l_batch.c — simulate_batch(jobs [, opts]): many simulate() runs on worker
 * threads (batch.c).  The Lua side only describes the jobs and gets the
 * results; no Lua runs in a worker.  Each job's truck is copied and its road
 * kept referenced, so a progress callback cannot change what workers read.
 * The longest runs are handed out first, so that none is left running alone
 * at the end; results stay in the order of the jobs.
 * The main thread polls the batch and calls the progress function between
 * polls; Ctrl-C (or an error in the callback) stops the batch, joins every
 * thread and raises. */
#include "vrsh.h"
#include "batch.h"
#include "cluster.h"
#include "interrupt.h"
#include "sim.h"
#include "sim_pool.h"
#include "lanes.h"
#include "vehicle.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* a job's vehicle is kept alive by the result's copy of the truck (a change
 * to the Lua truck meanwhile compiles a new vehicle), its road by the refs
 * table of the call, its result is inside a result userdata (l_sim.c) */
typedef SimJob Job;

typedef struct JobArray {
    size_t n;
    Job *jobs;
    size_t *order;        /* hand-out order: the longest runs first */
    struct JobKey *keys;  /* scratch for sorting */
} JobArray;

typedef struct JobKey { double cost; size_t i; } JobKey;

/* cost descending, then index: a total order, so the permutation does not
 * depend on qsort */
static int by_cost(const void *pa, const void *pb)
{
    const JobKey *a = pa, *b = pb;
    if (a->cost != b->cost) return a->cost > b->cost ? -1 : 1;
    return a->i < b->i ? -1 : a->i > b->i;
}

/* simulated time of a job: what sim_run will integrate, roughly */
static double job_cost(const Job *j)
{
    if (!isnan(j->opts.duration)) return j->opts.duration;
    double x = !isnan(j->opts.distance) ? j->opts.distance : j->road ? road_length(j->road) : 0.0;
    return j->opts.speed > 0 ? x / j->opts.speed : 0.0;
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* __gc of the job array: the results own their data, so only the array goes */
static int jobs_gc(lua_State *L)
{
    JobArray *a = luaL_checkudata(L, 1, "vrsh.batchjobs");
    free(a->jobs);
    free(a->order);
    free(a->keys);
    a->jobs = NULL;
    a->order = NULL;
    a->keys = NULL;
    a->n = 0;
    return 0;
}


/* After a batch on a cluster: every rank sends the jobs it ran (status,
 * message, result) and takes the others'; returns the status every rank
 * then reports: the lowest failing job's (its index in *failed), or
 * BATCH_EINTR when any rank was interrupted. */
static int exchange(JobArray *a, size_t n, int rank, int size, int st, size_t *failed, int cb_failed)
{
    int local_intr = st == BATCH_EINTR || cb_failed || (st == SIM_EINTR);
    /* pack: [job index, status, message (256), result length, result,
     * minima length, minima (option 'minima')] for each own job */
    size_t cap = 0, len = 0;
    char *buf = NULL;
    int oom = 0;
    for (size_t i = (size_t)rank; i < n && !local_intr; i += (size_t)size) {
        Job *j = &a->jobs[i];
        size_t rl = 0;
        void *r = j->status == SIM_OK ? sim_result_pack(j->res, &rl) : NULL;
        if (j->status == SIM_OK && !r) { oom = 1; break; }
        size_t ml = j->status == SIM_OK ? vrsh_sim_minima_pack(j->res, NULL) : 0;
        size_t need = len + 2 * sizeof(long long) + sizeof j->err + 2 * sizeof(long long) + rl + ml;
        if (need > cap) {
            size_t nc = cap ? 2 * cap : 1 << 16;
            while (nc < need) nc *= 2;
            char *nb = realloc(buf, nc);
            if (!nb) { free(r); oom = 1; break; }
            buf = nb; cap = nc;
        }
        long long hdr[2] = { (long long)i, j->status };
        memcpy(buf + len, hdr, sizeof hdr); len += sizeof hdr;
        memcpy(buf + len, j->err, sizeof j->err); len += sizeof j->err;
        long long rll = (long long)rl;
        memcpy(buf + len, &rll, sizeof rll); len += sizeof rll;
        if (rl) memcpy(buf + len, r, rl);
        len += rl;
        free(r);
        long long mll = (long long)ml;
        memcpy(buf + len, &mll, sizeof mll); len += sizeof mll;
        if (ml) vrsh_sim_minima_pack(j->res, buf + len);
        len += ml;
    }
    long flags = cluster_max((long)(local_intr ? 1 : 0) | (oom ? 2 : 0));
    void *all = NULL;
    size_t *lens = NULL;
    int gst = cluster_allgatherv(buf, len, &all, &lens);
    free(buf);
    if (gst != 0) { free(all); free(lens); return BATCH_ENOMEM; }
    int result = BATCH_OK;
    size_t lowest = n;
    const char *p = all;
    for (int r = 0; r < size; r++) {
        const char *end = p + lens[r];
        while (p < end) {
            long long hdr[2], rll;
            memcpy(hdr, p, sizeof hdr); p += sizeof hdr;
            Job *j = &a->jobs[hdr[0]];
            if ((int)hdr[0] % size != rank) {           /* another rank's job */
                j->status = (int)hdr[1];
                memcpy(j->err, p, sizeof j->err);
            }
            p += sizeof j->err;
            memcpy(&rll, p, sizeof rll); p += sizeof rll;
            int theirs = (int)hdr[0] % size != rank && j->status == SIM_OK;
            if (theirs && sim_result_unpack(j->res, j->veh, p, (size_t)rll) != 0) result = BATCH_ENOMEM;
            p += rll;
            long long mll;
            memcpy(&mll, p, sizeof mll); p += sizeof mll;
            if (theirs && mll && vrsh_sim_minima_unpack(j->res, p, (size_t)mll) != 0) result = BATCH_ENOMEM;
            p += mll;
            if (j->status != SIM_OK && j->status != SIM_NOTRUN && (size_t)hdr[0] < lowest) lowest = (size_t)hdr[0];
        }
    }
    free(all);
    free(lens);
    if (flags & 1) return BATCH_EINTR;
    if (flags & 2) return BATCH_ENOMEM;
    if (lowest < n) { *failed = lowest; return a->jobs[lowest].status; }
    return result;
}

/* pin (+1) or release (-1) the jobs' roads (refs table at index 4) while
 * worker threads read them; see vrsh_road_hold */
static void hold_roads(lua_State *L, size_t n, int delta)
{
    for (size_t i = 0; i < n; i++) {
        lua_rawgeti(L, 4, (lua_Integer)i + 1);
        vrsh_road_hold(L, -1, delta);
        lua_pop(L, 1);
    }
}

/* the options of job table at idx: a copy without truck and road, checked by
 * simulate's own option parser */
static void job_options(lua_State *L, int idx, size_t i, SimOptions *o)
{
    char fname[64];
    snprintf(fname, sizeof fname, "simulate_batch: job %zu", i);
    lua_newtable(L);                                 /* stack: ..., opts */
    lua_pushnil(L);
    while (lua_next(L, idx)) {
        if (lua_type(L, -2) == LUA_TSTRING) {
            const char *k = lua_tostring(L, -2);
            if (strcmp(k, "truck") == 0 || strcmp(k, "road") == 0) { lua_pop(L, 1); continue; }
        }
        lua_pushvalue(L, -2);
        lua_insert(L, -2);
        lua_rawset(L, -4);
    }
    vrsh_sim_options(L, lua_gettop(L), o, fname);
    lua_pop(L, 1);
}

static const char *const batch_opts[] = { "workers", "lanes", "progress", "quiet", "label", NULL };

/* The progress callback: opts.progress (a function, or false for none), else
 * the default bar of lua/progress.lua (which decides whether to draw).
 * Pushes update and finish functions (either may be nil). */
static void push_progress(lua_State *L, int oidx, size_t n)
{
    int t = LUA_TNIL;
    if (oidx) t = vrsh_optfield(L, oidx, "progress");
    else lua_pushnil(L);                              /* popped below like the field */
    if (t == LUA_TFUNCTION) { lua_pushnil(L); return; }   /* its type was checked by batch_l_run */
    if (t == LUA_TBOOLEAN && !lua_toboolean(L, -1)) { lua_pop(L, 1); lua_pushnil(L); lua_pushnil(L); return; }
    lua_pop(L, 1);
    lua_getglobal(L, "require");
    lua_pushliteral(L, "vrsh.progress");
    lua_call(L, 1, 1);                                /* stack: progress */
    lua_getfield(L, -1, "callback");
    lua_remove(L, -2);
    lua_pushinteger(L, (lua_Integer)n);
    lua_newtable(L);
    if (oidx) {
        vrsh_optfield(L, oidx, "quiet"); lua_setfield(L, -2, "quiet");
        vrsh_optfield(L, oidx, "label"); lua_setfield(L, -2, "label");
    }
    lua_call(L, 2, 2);                                /* stack: update, finish */
}

/* simulate_batch(jobs [, opts]) -> {result, ...} */
static int batch_l_run(lua_State *L)
{
    luaL_checktype(L, 1, LUA_TTABLE);
    int oidx = 0;
    if (!lua_isnoneornil(L, 2)) {
        vrsh_checkopts(L, 2, "simulate_batch", batch_opts, VRSH_OPTS_LIST);
        oidx = 2;
    }
    lua_settop(L, 2);
    int workers = (int)vrsh_optint(L, oidx, "simulate_batch", "workers", batch_cpus(), 1, 1024);
    int lanes = vrsh_optbool(L, oidx, "simulate_batch", "lanes", 1);   /* runs of one layout step together */
    if (oidx) {
        int t = vrsh_optfield(L, oidx, "label");
        if (t != LUA_TNIL && t != LUA_TSTRING)
            return luaL_error(L, "simulate_batch: option 'label' must be a string (got %s)", luaL_typename(L, -1));
        lua_pop(L, 1);
        t = vrsh_optfield(L, oidx, "progress");        /* checked here too: an empty batch returns early */
        if (t != LUA_TNIL && t != LUA_TBOOLEAN && t != LUA_TFUNCTION)
            return luaL_error(L, "simulate_batch: option 'progress' must be a function(done, total, elapsed) "
                              "or false (got %s)", luaL_typename(L, -1));
        lua_pop(L, 1);
    }
    /* raw, like the lua_rawgeti of each job: a __len could say -1 or 2^40
     * (then "out of memory for -1 jobs") */
    size_t n = (size_t)lua_rawlen(L, 1);

    /* 3: job array (userdata, freed by __gc), 4: refs to roads, 5: results */
    JobArray *a = lua_newuserdatauv(L, sizeof *a, 0);
    a->n = 0; a->jobs = NULL; a->order = NULL; a->keys = NULL;
    if (luaL_newmetatable(L, "vrsh.batchjobs")) {
        lua_pushcfunction(L, jobs_gc);
        lua_setfield(L, -2, "__gc");
    }
    lua_setmetatable(L, -2);
    if (n > 0) {
        a->jobs = calloc(n, sizeof *a->jobs);
        a->order = calloc(n, sizeof *a->order);
        a->keys = calloc(n, sizeof *a->keys);
        if (!a->jobs || !a->order || !a->keys)
            return luaL_error(L, "simulate_batch: out of memory for %I jobs", (lua_Integer)n);
        a->n = n;
    }
    lua_createtable(L, (int)n, 0);                   /* 4: refs */
    lua_createtable(L, (int)n, 0);                   /* 5: results */
    for (size_t i = 0; i < n; i++) {
        Job *j = &a->jobs[i];
        if (lua_rawgeti(L, 1, (lua_Integer)i + 1) != LUA_TTABLE)
            return luaL_error(L, "simulate_batch: job %I must be a table {truck=, road=, speed=, ...} (got %s)",
                              (lua_Integer)i + 1, luaL_typename(L, -1));
        int jidx = lua_gettop(L);                    /* stack: ..., job */
        vrsh_optfield(L, jidx, "truck");
        if (!luaL_testudata(L, -1, "vrsh.truck"))
            return luaL_error(L, "simulate_batch: job %I: 'truck' must be a truck (got %s)",
                              (lua_Integer)i + 1, luaL_typename(L, -1));
        vrsh_optfield(L, jidx, "road");
        if (lua_isnil(L, -1)) j->road = NULL;        /* flat: duration or distance needed */
        else {
            if (!luaL_testudata(L, -1, "vrsh.road"))
                return luaL_error(L, "simulate_batch: job %I: 'road' must be a road (got %s)",
                                  (lua_Integer)i + 1, luaL_typename(L, -1));
            j->road = vrsh_toroad(L, -1);
            if (!j->road)                            /* vrsh_checkroad would say 'bad argument #-1' */
                return luaL_error(L, "simulate_batch: job %I: 'road' has been freed", (lua_Integer)i + 1);
        }
        lua_pushvalue(L, -1);
        lua_rawseti(L, 4, (lua_Integer)i + 1);       /* keep the road alive */
        job_options(L, jidx, i + 1, &j->opts);
        /* stack: ..., job, truck, road */
        j->res = vrsh_sim_newresult(L, jidx + 1, jidx + 2);
        j->veh = vrsh_checkvehicle(L, jidx + 1);   /* the vehicle the result's truck copy holds */
        char fname[64];
        snprintf(fname, sizeof fname, "simulate_batch: job %zu", i + 1);
        vrsh_sim_minima(L, jidx, -1, j->veh, &j->opts, fname);
        lua_rawseti(L, 5, (lua_Integer)i + 1);
        lua_settop(L, 5);
    }

    if (n == 0) return 1;                            /* the empty results table */
    push_progress(L, oidx, n);                       /* 6: update, 7: finish */
    for (size_t i = 0; i < n; i++) { a->keys[i].cost = job_cost(&a->jobs[i]); a->keys[i].i = i; }
    qsort(a->keys, n, sizeof *a->keys, by_cost);
    for (size_t i = 0; i < n; i++) a->order[i] = a->keys[i].i;
    /* the roads as they are now (Lua code ran since they were read) */
    for (size_t i = 0; i < n; i++) {
        if (lua_rawgeti(L, 4, (lua_Integer)i + 1) != LUA_TNIL && !(a->jobs[i].road = vrsh_toroad(L, -1)))
            return luaL_error(L, "simulate_batch: job %I: 'road' has been freed", (lua_Integer)i + 1);
        lua_pop(L, 1);
    }
    /* on a cluster this rank runs every size-th job (by index), the longest
     * of them first (own[]: in the cost order); the others' results arrive
     * after the batch */
    int rank = cluster_rank(), size = cluster_size();
    size_t mine = n;
    if (size > 1) {
        mine = 0;
        for (size_t k = 0; k < n; k++)
            if (a->order[k] % (size_t)size == (size_t)rank) a->order[mine++] = a->order[k];
        for (size_t k = 0; k < mine; k++) a->jobs[a->order[k]].status = SIM_NOTRUN;
    }
    hold_roads(L, n, 1);
    SimPool *b = sim_pool_start(a->jobs, a->order, mine, workers, lanes ? LANES : 1, NULL, NULL);
    if (!b) {
        hold_roads(L, n, -1);
        return luaL_error(L, "simulate_batch: cannot start worker threads");
    }
    /* from here until batch_finish no Lua error may escape: workers use a */
    double t0 = wall_now();
    size_t done = 0, shown = (size_t)-1;
    int cb_failed = 0, over = 0;
    while (!over) {
        over = sim_pool_wait(b, 0.1, &done);
        if (!cb_failed && !lua_isnil(L, 6) && (done != shown || over)) {
            lua_pushvalue(L, 6);
            lua_pushinteger(L, (lua_Integer)done);
            lua_pushinteger(L, (lua_Integer)n);
            lua_pushnumber(L, wall_now() - t0);
            if (lua_pcall(L, 3, 0, 0) != LUA_OK) {   /* stack: ..., message */
                cb_failed = 1;
                sim_pool_cancel(b);
            }
            shown = done;
        }
    }
    size_t failed = n;
    int st = sim_pool_finish(b, &failed);
    hold_roads(L, n, -1);
    if (size > 1) st = exchange(a, n, rank, size, st, &failed, cb_failed);
    if (!lua_isnil(L, 7)) {
        /* clear the bar, whatever happened: even with Ctrl-C's hook armed */
        lua_Hook hook = lua_gethook(L);
        int mask = lua_gethookmask(L), count = lua_gethookcount(L);
        lua_sethook(L, NULL, 0, 0);
        lua_pushvalue(L, 7);
        if (lua_pcall(L, 0, 0, 0) != LUA_OK) lua_pop(L, 1);
        lua_sethook(L, hook, mask, count);
    }
    if (cb_failed) return lua_error(L);              /* the callback's error (e.g. "interrupted") */
    if (st == BATCH_EINTR || (st == SIM_EINTR && failed < n)) return luaL_error(L, "interrupted");
    if (st != BATCH_OK) {
        if (failed < n)
            return luaL_error(L, "simulate_batch: job %I: %s", (lua_Integer)failed + 1, a->jobs[failed].err);
        return luaL_error(L, "simulate_batch: out of memory");
    }
    for (size_t i = 0; i < n; i++) {
        if (vrsh_sim_minima_failed(a->jobs[i].res))
            return luaL_error(L, "simulate_batch: job %I: out of memory for option 'minima'", (lua_Integer)i + 1);
        vrsh_sim_account(L, a->jobs[i].res);
    }
    lua_settop(L, 5);
    return 1;
}

int vrsh_open_batch(lua_State *L)
{
    lua_pushcfunction(L, batch_l_run);
    lua_setglobal(L, "simulate_batch");
    return 0;
}
