/* l_fleet.c — fleet.run{...}: many passes of one or many vehicles over one
 * road on worker threads (batch.c), each binning its tyre forces by road
 * position while it runs (fleet.c), summed in pass order; the aggregate and
 * fourth-power weighted forces along the road, the damage concentration and
 * the passes' spatial repeatability (vrsh-model(7), FLEETS).  Passes run in
 * chunks, so memory stays the grid's, whatever the number of passes.
 * lua/fleet_result.lua gives the result its methods and its printing. */
#include "vrsh.h"
#include "batch.h"
#include "cluster.h"
#include "fleet.h"
#include "interrupt.h"
#include "road.h"
#include "sim.h"
#include "sim_pool.h"
#include "lanes.h"
#include "vehicle.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#define FN "fleet.run"
#define MAX_PASSES 10000000
#define CHUNK 64            /* passes per batch: their bins are alive together */
#define KEEP 100            /* passes whose bins are kept for the repeatability */

/* the call's state, in a userdata so that an error frees it */
typedef struct Fleet {
    size_t n;                 /* passes */
    int nveh;
    Vehicle *veh[256];        /* references, dropped by __gc */
    int *pv;                  /* vehicle of each pass */
    double *ps;               /* speed of each pass, m/s */
    FleetSum sum;
    FleetPass keep[KEEP];
    int nkeep;
    /* the chunk in flight */
    FleetPass *pass;
    SimResult *res;
    SimJob *job;              /* the chunk's runs */
    size_t *order;            /* the passes this rank runs */
    int *st;
    char (*err)[256];
    size_t base;
    const Road *road;
    SimOptions o;
    gsl_rng *rng;             /* freed by __gc, so an error on the way cannot leak it */
} Fleet;

static int fleet_gc(lua_State *L)
{
    Fleet *f = luaL_checkudata(L, 1, "vrsh.fleetrun");
    for (int i = 0; i < f->nveh; i++) vehicle_unref(f->veh[i]);
    f->nveh = 0;
    free(f->pv); free(f->ps); f->pv = NULL; f->ps = NULL;
    fleet_sum_free(&f->sum);
    for (int i = 0; i < f->nkeep; i++) fleet_pass_free(&f->keep[i]);
    f->nkeep = 0;
    if (f->pass) for (size_t i = 0; i < CHUNK; i++) fleet_pass_free(&f->pass[i]);
    if (f->res) for (size_t i = 0; i < CHUNK; i++) sim_result_free(&f->res[i]);
    free(f->pass); free(f->res); free(f->st); free(f->err); free(f->job); free(f->order);
    if (f->rng) gsl_rng_free(f->rng);
    f->rng = NULL;
    f->pass = NULL; f->res = NULL; f->st = NULL; f->err = NULL; f->job = NULL; f->order = NULL;
    return 0;
}

/* the pool's callback, on the worker's thread: a pass that ran */
static void pass_done(void *ctx, size_t i)
{
    Fleet *f = ctx;
    fleet_pass_finish(&f->pass[i]);
}

/* the vehicle at the stack top: its index in f->veh (added once) */
static int add_vehicle(lua_State *L, Fleet *f, const char *what)
{
    if (!luaL_testudata(L, -1, "vrsh.truck")) luaL_error(L, FN ": %s must be a truck (got %s)", what, luaL_typename(L, -1));
    const Vehicle *v = vrsh_checkvehicle(L, -1);
    for (int i = 0; i < f->nveh; i++) if (f->veh[i] == v) return i;
    if (f->nveh == 256) luaL_error(L, FN ": at most 256 different vehicles");
    f->veh[f->nveh] = vrsh_checkvehicle_ref(L, -1);
    return f->nveh++;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* After a chunk on a cluster: every rank sends the passes it ran (status,
 * message, statistics, bins) and takes the others'; -1 when out of memory */
static int exchange(Fleet *f, size_t m)
{
    int rank = cluster_rank(), size = cluster_size();
    size_t cap = 0, len = 0;
    char *buf = NULL;
    int oom = 0;
    for (size_t i = 0; i < m && !oom; i++) {
        if ((f->base + i) % (size_t)size != (size_t)rank) continue;
        size_t rl = 0, nb = f->pass[i].nb;
        void *r = f->st[i] == SIM_OK ? sim_result_pack(&f->res[i], &rl) : NULL;
        if (f->st[i] == SIM_OK && !r) { oom = 1; break; }
        size_t bins = 6 * nb * sizeof(double) + 2 * nb * sizeof(int);
        size_t need = len + 3 * sizeof(long long) + sizeof f->err[0] + rl + bins;
        if (need > cap) {
            size_t nc = cap ? 2 * cap : 1 << 16;
            while (nc < need) nc *= 2;
            char *nbuf = realloc(buf, nc);
            if (!nbuf) { free(r); oom = 1; break; }
            buf = nbuf; cap = nc;
        }
        long long hdr[3] = { (long long)i, f->st[i], (long long)rl };
        memcpy(buf + len, hdr, sizeof hdr); len += sizeof hdr;
        memcpy(buf + len, f->err[i], sizeof f->err[0]); len += sizeof f->err[0];
        if (rl) memcpy(buf + len, r, rl);
        len += rl;
        free(r);
        memcpy(buf + len, f->pass[i].F, 6 * nb * sizeof(double)); len += 6 * nb * sizeof(double);
        memcpy(buf + len, f->pass[i].n, 2 * nb * sizeof(int)); len += 2 * nb * sizeof(int);
    }
    if (cluster_max(oom) != 0) { free(buf); return -1; }
    void *all = NULL;
    size_t *lens = NULL;
    int gst = cluster_allgatherv(buf, len, &all, &lens);
    free(buf);
    if (gst != 0) return -1;
    const char *p = all;
    int bad = 0;
    for (int r = 0; r < size; r++) {
        const char *end = p + lens[r];
        while (p < end) {
            long long hdr[3];
            memcpy(hdr, p, sizeof hdr); p += sizeof hdr;
            size_t i = (size_t)hdr[0], nb = f->pass[i].nb;
            int theirs = r != rank;
            if (theirs) { f->st[i] = (int)hdr[1]; memcpy(f->err[i], p, sizeof f->err[0]); }
            p += sizeof f->err[0];
            if (theirs && f->st[i] == SIM_OK &&
                sim_result_unpack(&f->res[i], f->veh[f->pv[f->base + i]], p, (size_t)hdr[2]) != 0) bad = 1;
            p += hdr[2];
            if (theirs) {
                memcpy(f->pass[i].F, p, 6 * nb * sizeof(double));
                memcpy(f->pass[i].n, p + 6 * nb * sizeof(double), 2 * nb * sizeof(int));
            }
            p += 6 * nb * sizeof(double) + 2 * nb * sizeof(int);
        }
    }
    free(all);
    free(lens);
    return cluster_max(bad) ? -1 : 0;
}

/* fleet.run{road =, vehicles = | mix =, passes =, speed =, seed =, dx =, workers =, lanes =, progress =} */
static int fleet_l_run(lua_State *L)
{
    static const char *const names[] = { "road", "vehicles", "mix", "passes", "speed", "seed", "dx", "workers",
                                         "lanes", "progress", "quiet", "label", NULL };
    luaL_checktype(L, 1, LUA_TTABLE);
    lua_settop(L, 1);
    vrsh_checkopts(L, 1, FN, names, VRSH_OPTS_LIST);
    Fleet *f = lua_newuserdatauv(L, sizeof *f, 0);    /* 2: the state */
    memset(f, 0, sizeof *f);
    if (luaL_newmetatable(L, "vrsh.fleetrun")) { lua_pushcfunction(L, fleet_gc); lua_setfield(L, -2, "__gc"); }
    lua_setmetatable(L, 2);
    if (vrsh_optfield(L, 1, "road") == LUA_TNIL) return luaL_error(L, FN ": option 'road' is required");
    int road_idx = lua_gettop(L);                     /* 3: the road */
    vrsh_checkroad(L, road_idx);
    double passes = vrsh_optnum(L, 1, FN, "passes", 100, 1, 0, MAX_PASSES, "");
    if (passes != floor(passes)) return luaL_error(L, FN ": option 'passes' must be a whole number");
    size_t n = f->n = (size_t)passes;
    double dx = vrsh_optnum(L, 1, FN, "dx", 0.5, 0.01, 0, 100, "");
    double seed = vrsh_optnum(L, 1, FN, "seed", 1, 1, 0, 4294967295.0, "");
    int workers = (int)vrsh_optint(L, 1, FN, "workers", batch_cpus(), 1, 1024);
    int lanes = vrsh_optbool(L, 1, FN, "lanes", 1);
    f->pv = calloc(n, sizeof *f->pv);
    f->ps = calloc(n, sizeof *f->ps);
    if (!f->pv || !f->ps) return luaL_error(L, FN ": out of memory for %I passes", (lua_Integer)n);
    gsl_rng *rng = f->rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!rng) return luaL_error(L, FN ": out of memory");
    gsl_rng_set(rng, (unsigned long)seed);
    /* the vehicles: a list (cycled) or a mix (drawn by share) */
    int hv = vrsh_optfield(L, 1, "vehicles") != LUA_TNIL, hm;
    lua_pop(L, 1);
    hm = vrsh_optfield(L, 1, "mix") != LUA_TNIL;
    lua_pop(L, 1);
    if (hv == hm) { return luaL_error(L, FN ": give option 'vehicles' (a list of trucks) or 'mix' ({{truck =, share =}, ...})"); }
    double share[256], total = 0;
    int idx[256], nlist = 0;
    vrsh_optfield(L, 1, hv ? "vehicles" : "mix");
    if (!lua_istable(L, -1) || lua_rawlen(L, -1) < 1 || lua_rawlen(L, -1) > 256) {
        return luaL_error(L, FN ": option '%s' must be a list of 1 .. 256 %s", hv ? "vehicles" : "mix",
                          hv ? "trucks" : "{truck =, share =}");
    }
    nlist = (int)lua_rawlen(L, -1);
    for (int i = 0; i < nlist; i++) {
        lua_rawgeti(L, -1, i + 1);
        if (hm) {
            if (!lua_istable(L, -1)) { return luaL_error(L, FN ": mix[%d] must be {truck =, share =}", i + 1); }
            lua_getfield(L, -1, "share");
            double s = lua_tonumber(L, -1);
            if (lua_type(L, -1) != LUA_TNUMBER || !(s > 0 && s < 1e300)) {
                return luaL_error(L, FN ": mix[%d].share must be a number > 0", i + 1);
            }
            lua_pop(L, 1);
            share[i] = s; total += s;
            lua_getfield(L, -1, "truck");
            char what[32];
            snprintf(what, sizeof what, "mix[%d].truck", i + 1);
            idx[i] = add_vehicle(L, f, what);
            lua_pop(L, 2);
        } else {
            char what[32];
            snprintf(what, sizeof what, "vehicles[%d]", i + 1);
            idx[i] = add_vehicle(L, f, what);
            lua_pop(L, 1);
        }
    }
    lua_pop(L, 1);
    /* the speeds: one, a normal distribution, or a list */
    int ts = vrsh_optfield(L, 1, "speed");
    double mean = 72, sd = 0, list[256];
    int nsp = 0;
    if (ts == LUA_TNUMBER) mean = lua_tonumber(L, -1);
    else if (ts == LUA_TTABLE) {
        lua_getfield(L, -1, "mean");
        if (lua_type(L, -1) == LUA_TNUMBER) {
            mean = lua_tonumber(L, -1);
            lua_getfield(L, -2, "sd");
            sd = lua_tonumber(L, -1);
            lua_pop(L, 1);
        } else {
            nsp = (int)lua_rawlen(L, -2);
            if (nsp < 1 || nsp > 256) { return luaL_error(L, FN ": option 'speed' must be km/h, {mean =, sd =} or a list of 1 .. 256 speeds"); }
            for (int i = 0; i < nsp; i++) {
                lua_rawgeti(L, -2, i + 1);
                list[i] = lua_tonumber(L, -1);
                if (!(list[i] > 0 && list[i] <= 300)) { return luaL_error(L, FN ": speed[%d] must be in (0, 300] km/h", i + 1); }
                lua_pop(L, 1);
            }
        }
        lua_pop(L, 1);
    } else if (ts != LUA_TNIL) { return luaL_error(L, FN ": option 'speed' must be km/h, {mean =, sd =} or a list"); }
    lua_pop(L, 1);
    if (!nsp && !(mean > 0 && mean <= 300 && sd >= 0 && sd <= 100)) {
        return luaL_error(L, FN ": option 'speed' must be in (0, 300] km/h with sd in [0, 100]");
    }
    for (size_t p = 0; p < n; p++) {
        if (hv) f->pv[p] = idx[p % (size_t)nlist];
        else {
            double u = gsl_rng_uniform(rng) * total, c = 0;
            int k = 0;
            while (k < nlist - 1 && (c += share[k]) <= u) k++;
            f->pv[p] = idx[k];
        }
        double v = nsp ? list[gsl_rng_uniform_int(rng, (unsigned long)nsp)] : mean;
        if (!nsp && sd > 0) {
            do v = mean + gsl_ran_gaussian(rng, sd); while (!(v >= 1.0 && v <= 300.0));
        }
        f->ps[p] = v / 3.6;
    }
    /* the road, the grid, the chunk buffers */
    const Road *road = vrsh_checkroad(L, road_idx);
    double len = road_length(road);
    size_t nb = (size_t)floor(len / dx);
    if (fleet_sum_init(&f->sum, nb < 1 ? 1 : nb, dx) != 0) return luaL_error(L, FN ": out of memory for the grid");
    f->pass = calloc(CHUNK, sizeof *f->pass);
    f->res = calloc(CHUNK, sizeof *f->res);
    f->st = calloc(CHUNK, sizeof *f->st);
    f->err = calloc(CHUNK, sizeof *f->err);
    f->job = calloc(CHUNK, sizeof *f->job);
    f->order = calloc(CHUNK, sizeof *f->order);
    if (!f->pass || !f->res || !f->st || !f->err || !f->job || !f->order) return luaL_error(L, FN ": out of memory");
    sim_options_default(&f->o);
    f->o.record = 0;
    /* progress: lua/progress.lua's bar, or the caller's function, or none */
    int has_progress = 1;
    if (vrsh_optfield(L, 1, "progress") == LUA_TBOOLEAN && !lua_toboolean(L, -1)) has_progress = 0;
    int pfun = lua_type(L, -1) == LUA_TFUNCTION;
    lua_pop(L, 1);
    if (pfun) { vrsh_optfield(L, 1, "progress"); lua_pushnil(L); }
    else if (has_progress) {
        lua_getglobal(L, "require");
        lua_pushliteral(L, "vrsh.progress");
        lua_call(L, 1, 1);
        lua_getfield(L, -1, "callback");
        lua_remove(L, -2);
        lua_pushinteger(L, (lua_Integer)n);
        lua_createtable(L, 0, 2);
        vrsh_optfield(L, 1, "quiet"); lua_setfield(L, -2, "quiet");
        if (vrsh_optfield(L, 1, "label") == LUA_TNIL) { lua_pop(L, 1); lua_pushliteral(L, "fleet"); }
        lua_setfield(L, -2, "label");
        lua_call(L, 2, 2);
    } else { lua_pushnil(L); lua_pushnil(L); }
    int upd = lua_gettop(L) - 1, fin = lua_gettop(L);   /* update, finish */
    lua_createtable(L, (int)(n < 100000 ? n : 100000), 0);   /* the passes' factors */
    int tpass = lua_gettop(L);
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    int failed = 0, interrupted = 0;
    char ferr[256] = "";
    for (size_t base = 0; base < n && !failed && !interrupted; base += CHUNK) {
        size_t m = n - base < CHUNK ? n - base : CHUNK;
        f->base = base;
        f->road = vrsh_checkroad(L, road_idx);
        for (size_t i = 0; i < m; i++) {
            if (fleet_pass_init(&f->pass[i], f->veh[f->pv[base + i]], f->ps[base + i], len, dx) != 0)
                return luaL_error(L, FN ": out of memory for the bins");
        }
        vrsh_road_hold(L, road_idx, 1);
        /* on a cluster a rank runs the chunk's passes i with (base + i) % size == rank */
        int size = cluster_size(), rank = cluster_rank();
        size_t mine = 0;
        for (size_t i = 0; i < m; i++) {
            size_t p = base + i;
            SimJob *j = &f->job[i];
            j->veh = f->veh[f->pv[p]];
            j->road = f->road;
            j->opts = f->o;
            j->opts.speed = f->ps[p];
            j->opts.on_sample = fleet_pass_sample;
            j->opts.sample_ctx = &f->pass[i];
            j->opts.on_sample_y = 0;
            j->res = &f->res[i];
            j->status = SIM_NOTRUN;          /* until the pool starts it */
            j->err[0] = 0;
            if (size == 1 || p % (size_t)size == (size_t)rank) f->order[mine++] = i;
        }
        SimPool *b = sim_pool_start(f->job, f->order, mine, workers, lanes ? LANES : 1, pass_done, f);
        if (!b) { vrsh_road_hold(L, road_idx, -1); return luaL_error(L, FN ": cannot start worker threads"); }
        int over = 0, cb_failed = 0;
        size_t done = 0;
        while (!over) {
            over = sim_pool_wait(b, 0.1, &done);
            if (!cb_failed && !lua_isnil(L, upd)) {
                struct timespec t1;
                clock_gettime(CLOCK_MONOTONIC, &t1);
                lua_pushvalue(L, upd);
                lua_pushinteger(L, (lua_Integer)(base + done));
                lua_pushinteger(L, (lua_Integer)n);
                lua_pushnumber(L, (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec));
                if (lua_pcall(L, 3, 0, 0) != LUA_OK) { cb_failed = 1; sim_pool_cancel(b); lua_pop(L, 1); interrupted = 1; }
            }
        }
        size_t fi = m;
        int st = sim_pool_finish(b, &fi);
        for (size_t k = 0; k < mine; k++) {
            size_t i = f->order[k];
            f->st[i] = f->job[i].status;
            snprintf(f->err[i], sizeof f->err[i], "%s", f->job[i].err);
        }
        vrsh_road_hold(L, road_idx, -1);
        if (size > 1) {
            /* every rank learns every pass; the same verdict everywhere */
            long intr = cluster_max(st == BATCH_EINTR || st == SIM_EINTR || interrupted);
            if (intr) { interrupted = 1; st = BATCH_EINTR; }
            else if (exchange(f, m) != 0) return luaL_error(L, FN ": out of memory exchanging the passes");
            else {
                st = BATCH_OK;
                for (size_t i = 0; i < m; i++) if (f->st[i] != SIM_OK) { st = f->st[i]; fi = i; break; }
            }
        }
        if (st == BATCH_EINTR || (st == SIM_EINTR)) interrupted = 1;
        else if (st != BATCH_OK) {
            failed = 1;
            if (fi < m) snprintf(ferr, sizeof ferr, "pass %zu: %s", base + fi + 1, f->err[fi]);
            else snprintf(ferr, sizeof ferr, "out of memory");
        }
        /* in pass order: the sums, the kept bins, each pass's factors */
        for (size_t i = 0; i < m && !failed && !interrupted; i++) {
            size_t p = base + i;
            fleet_sum_add(&f->sum, &f->pass[i]);
            const SimResult *r = &f->res[i];
            lua_createtable(L, 0, 8);
            lua_pushinteger(L, f->pv[p] + 1); lua_setfield(L, -2, "vehicle");
            vrsh_setnum(L, "speed", f->ps[p] * 3.6);
            double dlc = 0, kdmax = 0, nu = 0, lift = 0;
            lua_createtable(L, r->naxle, 0);
            for (int a = 0; a < r->naxle; a++) {
                const ForceStats *s = &r->axle[a];
                if (s->dlc > dlc) dlc = s->dlc;
                if (s->kdmax > kdmax) kdmax = s->kdmax;
                if (s->nu > nu) nu = s->nu;
                if (s->liftoff > lift) lift = s->liftoff;
                lua_pushnumber(L, s->dlc);
                lua_rawseti(L, -2, a + 1);
            }
            lua_setfield(L, -2, "axle_dlc");
            vrsh_setnum(L, "dlc", dlc); vrsh_setnum(L, "kdmax", kdmax); vrsh_setnum(L, "nu", nu); vrsh_setnum(L, "liftoff", lift);
            lua_rawseti(L, tpass, (lua_Integer)p + 1);
            if (f->nkeep < KEEP) { f->keep[f->nkeep++] = f->pass[i]; memset(&f->pass[i], 0, sizeof f->pass[i]); }
        }
        for (size_t i = 0; i < m; i++) { fleet_pass_free(&f->pass[i]); sim_result_free(&f->res[i]); }
    }
    if (!lua_isnil(L, fin)) {
        lua_pushvalue(L, fin);
        if (lua_pcall(L, 0, 0, 0) != LUA_OK) lua_pop(L, 1);
    }
    if (interrupted || vrsh_interrupted()) return luaL_error(L, "interrupted");
    if (failed) return luaL_error(L, FN ": %s", ferr);

    /* the result */
    const FleetSum *s = &f->sum;
    lua_createtable(L, 0, 12);                        /* result */
    int res = lua_gettop(L);
    lua_pushvalue(L, tpass); lua_setfield(L, res, "passes");
    lua_pushinteger(L, (lua_Integer)n); lua_setfield(L, res, "npasses");
    vrsh_setnum(L, "dx", dx);
    /* full coverage: the bins every tyre of every pass crossed */
    long full[2] = { 0, 0 };
    for (int tr = 0; tr < 2; tr++)
        for (size_t b = 0; b < s->nb; b++) if (s->n[tr * s->nb + b] > full[tr]) full[tr] = s->n[tr * s->nb + b];
    size_t nv = 0;
    for (size_t b = 0; b < s->nb; b++) nv += s->n[b] == full[0] && s->n[s->nb + b] == full[1];
    if (nv < 1) return luaL_error(L, FN ": no stretch of the road was crossed by every wheel (the road is too short)");
    lua_createtable(L, (int)nv, 0);
    size_t k = 0;
    for (size_t b = 0; b < s->nb; b++)
        if (s->n[b] == full[0] && s->n[s->nb + b] == full[1]) { lua_pushnumber(L, (b + 0.5) * dx); lua_rawseti(L, -2, (lua_Integer)++k); }
    lua_setfield(L, res, "x");
    double nu_all = 0;
    const char *tname[2] = { "left", "right" };
    for (int tr = 0; tr < 2; tr++) {
        const double *F = s->F + tr * s->nb, *F4 = s->F4 + tr * s->nb, *S4 = s->S4 + tr * s->nb;
        const long *cn = s->n + tr * s->nb;
        double meanF = 0;
        for (size_t b = 0; b < s->nb; b++) if (cn[b] == full[0 + tr] && s->n[(1 - tr) * s->nb + b] == full[1 - tr]) meanF += F[b];
        meanF /= (double)nv;
        lua_createtable(L, 0, 6);
        lua_createtable(L, (int)nv, 0);               /* aggregate */
        lua_createtable(L, (int)nv, 0);               /* weighted */
        double *w = lua_newuserdatauv(L, nv * sizeof *w, 0);
        double sumw = 0, maxw = -INFINITY;
        k = 0;
        for (size_t b = 0; b < s->nb; b++) {
            if (!(cn[b] == full[tr] && s->n[(1 - tr) * s->nb + b] == full[1 - tr])) continue;
            double A = meanF > 0 ? F[b] / meanF : NAN, W = S4[b] > 0 ? F4[b] / S4[b] : NAN;
            k++;
            lua_pushnumber(L, A); lua_rawseti(L, -4, (lua_Integer)k);
            lua_pushnumber(L, W); lua_rawseti(L, -3, (lua_Integer)k);
            w[k - 1] = W;
            sumw += W;
            if (W > maxw) maxw = W;
        }
        qsort(w, nv, sizeof *w, cmp_double);
        double pos = 0.95 * (double)(nv - 1);
        size_t lo = (size_t)floor(pos);
        double p95 = lo + 1 < nv ? w[lo] + (pos - (double)lo) * (w[lo + 1] - w[lo]) : w[lo];
        lua_pop(L, 1);                                /* w */
        lua_setfield(L, -3, "weighted");
        lua_setfield(L, -2, "aggregate");
        vrsh_setnum(L, "weighted_p95", p95);
        vrsh_setnum(L, "weighted_max", maxw);
        vrsh_setnum(L, "nu", sumw / (double)nv);
        vrsh_setnum(L, "concentration", p95 / (sumw / (double)nv));
        nu_all += 0.5 * sumw / (double)nv;
        lua_setfield(L, res, tname[tr]);
    }
    vrsh_setnum(L, "nu", nu_all);
    /* spatial repeatability among the first passes: the correlation of their
     * aggregate force along each track, averaged over the two tracks */
    int K = f->nkeep;
    size_t nvv = (size_t)f->nveh * (size_t)f->nveh;
    double *tsum = lua_newuserdatauv(L, nvv * (sizeof(double) + sizeof(long)), 0);   /* by vehicle pair */
    long *tcnt = (long *)(void *)(tsum + nvv);
    memset(tsum, 0, nvv * (sizeof(double) + sizeof(long)));
    lua_createtable(L, 0, 5);
    lua_createtable(L, K, 0);
    double msum = 0;
    long mcount = 0;

    for (int a = 0; a < K; a++) {
        lua_createtable(L, K, 0);
        for (int b = 0; b < K; b++) {
            double c = a == b ? 1.0 : 0.5 * (fleet_correlation(&f->keep[a], &f->keep[b], 0) +
                                             fleet_correlation(&f->keep[a], &f->keep[b], 1));
            lua_pushnumber(L, c);
            lua_rawseti(L, -2, b + 1);
            if (b > a && !isnan(c)) {
                msum += c; mcount++;
                int va = f->pv[a], vb = f->pv[b];
                if (va > vb) { int t = va; va = vb; vb = t; }
                tsum[va * f->nveh + vb] += c; tcnt[va * f->nveh + vb]++;
            }
        }
        lua_rawseti(L, -2, a + 1);
    }
    lua_setfield(L, -2, "matrix");
    vrsh_setnum(L, "mean", mcount ? msum / (double)mcount : NAN);
    lua_pushinteger(L, mcount); lua_setfield(L, -2, "pairs");
    lua_pushinteger(L, K); lua_setfield(L, -2, "of_passes");
    lua_createtable(L, f->nveh, 0);
    for (int a = 0; a < f->nveh; a++) {
        lua_createtable(L, f->nveh, 0);
        for (int b = 0; b < f->nveh; b++) {
            int x = a < b ? a : b, y = a < b ? b : a;
            size_t q = (size_t)x * (size_t)f->nveh + (size_t)y;
            lua_pushnumber(L, tcnt[q] ? tsum[q] / (double)tcnt[q] : NAN);
            lua_rawseti(L, -2, b + 1);
        }
        lua_rawseti(L, -2, a + 1);
    }
    lua_setfield(L, -2, "by_vehicle");
    lua_setfield(L, res, "repeatability");
    lua_pop(L, 1);                                    /* the pair sums */
    /* the vehicles, for the wrapper's labels */
    vrsh_optfield(L, 1, hv ? "vehicles" : "mix");
    lua_setfield(L, res, hv ? "vehicles" : "mix");
    lua_pushvalue(L, road_idx); lua_setfield(L, res, "road");
    /* lua/fleet.lua: methods and printing */
    lua_getglobal(L, "require");
    lua_pushliteral(L, "vrsh.fleet_result");
    lua_call(L, 1, 1);
    lua_getfield(L, -1, "wrap");
    lua_pushvalue(L, res);
    lua_call(L, 1, 1);
    return 1;
}

static const luaL_Reg fleet_lib[] = { { "run", fleet_l_run }, { NULL, NULL } };

int vrsh_open_fleet(lua_State *L)
{
    luaL_newlib(L, fleet_lib);
    lua_setglobal(L, "fleet");
    return 0;
}
