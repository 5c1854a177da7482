/* l_sim.c — the Lua binding of simulations: global `simulate(t, r, opts)`
 * and the `vrsh.result` userdata (fields wheels/axles/suspension/...,
 * methods csv/series/columns/psd/axle_minima, a compact __tostring).  Options
 * are read in km/h and converted; the run itself is sim_run (sim.c); option
 * 'minima' adds an on_sample hook (record_minima.c) whose data the result
 * owns.  A result keeps a copy of its truck and a reference to its road in
 * its user value. */
#include "vrsh.h"
#include "interrupt.h"
#include "cluster.h"
#include "sim.h"
#include "vehicle.h"
#include "names.h"
#include "road_analysis.h"
#include "record_minima.h"
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#define RESULT_MT "vrsh.result"
#define MAX_KMH 300.0

typedef struct LResult {
    SimResult res;                                /* first: a SimResult * is its LResult's */
    AxleMinima *minima;                           /* option 'minima' (malloc'd), or NULL */
} LResult;

static const char *const opt_names[] = {
    "speed", "warmup", "duration", "distance", "method", "dt", "rtol", "atol", "out_dt", "record", "initial",
    "cover", "points", "minima", NULL
};
static const char *const point_fields[] = { "name", "body", "x", "y", NULL };
static const char *const record_fields[] = { "every", NULL };
static const char *const minima_fields[] = { "axles", "block", NULL };

/* a string field of the point table at idx into dst; "" when absent */
static void point_name(lua_State *L, int idx, const char *key, char *dst, size_t len, const char *fname, int i)
{
    int t = vrsh_optfield(L, idx, key);
    dst[0] = '\0';
    if (t != LUA_TNIL) {
        size_t n;
        const char *v = lua_tolstring(L, -1, &n);
        if (t != LUA_TSTRING || n == 0 || n >= len)
            luaL_error(L, "%s: option 'points'[%d]: '%s' must be a name of 1 to %d characters", fname, i, key, (int)len - 1);
        memcpy(dst, v, n + 1);
    }
    lua_pop(L, 1);
}

/* option `points`: a list of "seat" (the default seat point) or {name =,
 * body =, x =, y =}; the vehicle-dependent checks are sim_run's */
static void read_points(lua_State *L, int idx, SimOptions *o, const char *fname)
{
    int t = vrsh_optfield(L, idx, "points");
    if (t == LUA_TNIL) { lua_pop(L, 1); return; }
    if (t != LUA_TTABLE)
        luaL_error(L, "%s: option 'points' must be a list of \"seat\" or {name =, body =, x =, y =} (got %s)", fname,
                   luaL_typename(L, -1));
    int pts = lua_gettop(L);
    lua_Integer n = (lua_Integer)lua_rawlen(L, pts);
    if (n > SIM_MAXPOINT) luaL_error(L, "%s: option 'points' has %d points, at most %d", fname, (int)n, SIM_MAXPOINT);
    for (lua_Integer i = 1; i <= n; i++) {
        SimPoint *p = &o->point[i - 1];
        p->x = p->y = NAN;
        p->body[0] = '\0';
        int pt = lua_rawgeti(L, pts, i);
        if (pt == LUA_TSTRING && strcmp(lua_tostring(L, -1), "seat") == 0) {
            strcpy(p->name, "seat");
        } else if (pt == LUA_TTABLE) {
            int e = lua_gettop(L);
            char fn[64];
            snprintf(fn, sizeof fn, "%s: option 'points'[%d]", fname, (int)i);
            vrsh_checkopts(L, e, fn, point_fields, VRSH_OPTS_LIST);
            point_name(L, e, "name", p->name, sizeof p->name, fname, (int)i);
            if (!p->name[0]) luaL_error(L, "%s: option 'points'[%d] needs a name", fname, (int)i);
            point_name(L, e, "body", p->body, sizeof p->body, fname, (int)i);
            vrsh_optnumber(L, e, fn, "x", &p->x);   /* finite numbers: sim_run checks */
            vrsh_optnumber(L, e, fn, "y", &p->y);
        } else {
            luaL_error(L, "%s: option 'points'[%d] must be \"seat\" or {name =, body =, x =, y =} (got %s)", fname,
                       (int)i, pt == LUA_TSTRING ? lua_tostring(L, -1) : luaL_typename(L, -1));
        }
        lua_pop(L, 1);
    }
    o->npoint = (int)n;
    lua_pop(L, 1);
}

/* Read simulate's options from the table at idx into o (speed in km/h
 * converted to m/s); raises "<fname>: option ..." on any bad option.  The
 * checks that need the truck and road are sim_run's. */
void vrsh_sim_options(lua_State *L, int idx, SimOptions *o, const char *fname)
{
    idx = lua_absindex(L, idx);
    vrsh_checkopts(L, idx, fname, opt_names, VRSH_OPTS_LIST);
    sim_options_default(o);
    double kmh;
    if (!vrsh_optnumber(L, idx, fname, "speed", &kmh)) luaL_error(L, "%s: option 'speed' (km/h) is required", fname);
    vrsh_checknum(L, fname, "speed", kmh, 0.0, VRSH_LO_OPEN | VRSH_ONE_BOUND, MAX_KMH, " km/h");
    o->speed = kmh / 3.6;
    const struct { const char *name; double *dst; double lo; int rule; double hi; const char *unit; } num[] = {
        { "warmup", &o->warmup, 0.0, 0, HUGE_VAL, " s" },
        { "duration", &o->duration, 0.0, VRSH_LO_OPEN, HUGE_VAL, " s" },
        { "distance", &o->distance, 0.0, VRSH_LO_OPEN, HUGE_VAL, " m" },
        { "dt", &o->dt, 0.0, VRSH_LO_OPEN, HUGE_VAL, " s" },
        { "rtol", &o->rtol, 0.0, VRSH_LO_OPEN | VRSH_HI_OPEN, 1.0, "" },
        { "atol", &o->atol, 0.0, 0, HUGE_VAL, "" },
        { "out_dt", &o->out_dt, 0.0, VRSH_LO_OPEN, HUGE_VAL, " s" },
    };
    for (size_t i = 0; i < sizeof num / sizeof num[0]; i++)
        *num[i].dst = vrsh_optnum(L, idx, fname, num[i].name, *num[i].dst, num[i].lo, num[i].rule, num[i].hi,
                                  num[i].unit);
    if (!isnan(o->duration) && !isnan(o->distance))
        luaL_error(L, "%s: give option 'duration' or 'distance', not both", fname);
    const char *methods[SIM_NMETHODS + 1] = { NULL };   /* sim.c's names, NULL-terminated */
    for (int i = 0; i < SIM_NMETHODS; i++) methods[i] = sim_method_names[i];
    o->method = vrsh_optchoice(L, idx, fname, "method", sim_method_names[o->method], methods);
    int t = vrsh_optfield(L, idx, "record");
    if (t != LUA_TNIL && t != LUA_TBOOLEAN && t != LUA_TTABLE)
        luaL_error(L, "%s: option 'record' must be a boolean (got %s) or a table {every = s}", fname, luaL_typename(L, -1));
    if (t == LUA_TBOOLEAN) o->record = lua_toboolean(L, -1);
    if (t == LUA_TTABLE) {                        /* a thinned record: {every = s} */
        char fn[64];
        snprintf(fn, sizeof fn, "%s: option 'record'", fname);
        vrsh_checkopts(L, -1, fn, record_fields, VRSH_OPTS_LIST);
        double every;
        if (!vrsh_optnumber(L, lua_gettop(L), fn, "every", &every))
            luaL_error(L, "%s: option 'record' as a table needs 'every' (s between rows)", fname);
        vrsh_checknum(L, fname, "record.every", every, 0.0, VRSH_LO_OPEN, HUGE_VAL, " s");
        o->record_every = every;
    }
    lua_pop(L, 1);
    const char *covers[] = { sim_cover_names[0], sim_cover_names[1], sim_cover_names[2], NULL };
    o->cover = vrsh_optchoice(L, idx, fname, "cover", sim_cover_names[o->cover], covers);
    read_points(L, idx, o, fname);
    if (vrsh_optfield(L, idx, "initial") != LUA_TNIL && strncmp(fname, "simulate_batch", 14) == 0)
        luaL_error(L, "%s: option 'initial' is for simulate only (a batch job starts at rest)", fname);
    lua_pop(L, 1);
}

/* option `initial` of the table at idx: {["<body>.<z|theta|phi>"] = m or rad,
 * rates = {...}} into a userdata state pushed on the stack (nil pushed and
 * NULL returned when absent) */
static const double *initial_state(lua_State *L, int idx, const Vehicle *v)
{
    if (vrsh_optfield(L, idx, "initial") == LUA_TNIL) return NULL;   /* the nil stays pushed */
    if (!lua_istable(L, -1))
        luaL_error(L, "simulate: option 'initial' must be a table {[\"tractor.z\"] = m, ..., rates = {...}} (got %s)",
                   luaL_typename(L, -1));
    int it = lua_gettop(L);
    double *y = lua_newuserdatauv(L, (size_t)v->nstate * sizeof *y, 0);
    memset(y, 0, (size_t)v->nstate * sizeof *y);
    char name[2 * VEH_NAMELEN];
    for (int part = 0; part < 2; part++) {
        int tab = it;
        if (part == 1) {
            if (vrsh_optfield(L, it, "rates") == LUA_TNIL) { lua_pop(L, 1); break; }
            if (!lua_istable(L, -1)) luaL_error(L, "simulate: option 'initial': 'rates' must be a table of DOF names");
            tab = lua_gettop(L);
        }
        lua_pushnil(L);
        while (lua_next(L, tab)) {
            lua_pop(L, 1);
            if (lua_type(L, -1) != LUA_TSTRING) luaL_error(L, "simulate: option 'initial': keys must be DOF names");
            const char *k = lua_tostring(L, -1);
            if (part == 0 && strcmp(k, "rates") == 0) continue;
            int d = -1;
            for (int i = 0; i < v->ndof && d < 0; i++)
                if (strcmp(vehicle_dof_name(v, i, name, sizeof name), k) == 0) d = i;
            if (d < 0) luaL_error(L, "simulate: option 'initial': unknown DOF '%s' (see res:columns() for the names)", k);
            lua_pushvalue(L, -1);
            lua_rawget(L, tab);
            double x = lua_tonumber(L, -1);
            if (lua_type(L, -1) != LUA_TNUMBER || !(fabs(x) <= 10.0))
                luaL_error(L, "simulate: option 'initial': '%s' must be a number of at most 10 m (rad, m/s) in size", k);
            lua_pop(L, 1);
            y[part * v->ndof + d] = x;
        }
        if (part == 1) lua_pop(L, 1);
    }
    lua_remove(L, it);                            /* stack: ..., y */
    return y;
}

static double record_bytes(const SimResult *res);
static const char *fmtbytes(char *buf, size_t len, double b);

static LResult *checkresult(lua_State *L, int idx)
{
    return luaL_checkudata(L, idx, RESULT_MT);
}

/* the record's chunks are malloc'd, out of the collector's sight: it is told
 * of them, so that garbage results are freed at the pace of their size */
void vrsh_sim_account(lua_State *L, const SimResult *res)
{
    /* LUA_GCSTEP with n: the collector works as if n KiB had been allocated */
    size_t kib = res->rec.nchunks * (size_t)SIM_CHUNK_BYTES / 1024;
    if (kib > 0) lua_gc(L, LUA_GCSTEP, kib > 1048576 ? 1048576 : (int)kib);
}

/* Push an empty result userdata that keeps a copy of the truck at truck_idx
 * and the road at road_idx (nil for flat) in its user value; returns its
 * SimResult for sim_run to fill. */
SimResult *vrsh_sim_newresult(lua_State *L, int truck_idx, int road_idx)
{
    truck_idx = lua_absindex(L, truck_idx);
    road_idx = lua_absindex(L, road_idx);
    vrsh_checkvehicle(L, truck_idx);
    LResult *u = lua_newuserdatauv(L, sizeof *u, 1);
    memset(u, 0, sizeof *u);
    luaL_setmetatable(L, RESULT_MT);
    lua_createtable(L, 0, 8);                     /* stack: result, uservalue */
    vrsh_pushtruck(L, truck_idx);                 /* a copy that shares (and keeps) the vehicle */
    lua_setfield(L, -2, "truck");
    lua_pushvalue(L, road_idx);
    lua_setfield(L, -2, "road");
    lua_setiuservalue(L, -2, 1);
    return &u->res;
}

/* the value at idx as a whole number (a Lua number only, not a string), or
 * *ok = 0 */
static lua_Integer whole_number(lua_State *L, int idx, int *ok)
{
    *ok = 0;
    return lua_type(L, idx) == LUA_TNUMBER ? lua_tointegerx(L, idx, ok) : 0;
}

/* the value at idx in messages: a number as written, else its type */
static const char *got_str(lua_State *L, int idx)
{
    return lua_type(L, idx) == LUA_TNUMBER ? luaL_tolstring(L, idx, NULL) : luaL_typename(L, idx);
}

/* the axle numbers at idx (a number, or a list of 1 .. naxle different
 * ones, each 1 .. naxle) into axles[] (0-based); returns how many.  what
 * names the argument in messages ("argument 'axles'", "option
 * 'minima.axles'"), item an element before its [i] ("axles", "option
 * 'minima.axles'") */
static int read_axles(lua_State *L, int idx, int naxle, int *axles, const char *fn, const char *what,
                      const char *item)
{
    idx = lua_absindex(L, idx);
    int ok;
    if (lua_type(L, idx) == LUA_TNUMBER) {
        lua_Integer a = whole_number(L, idx, &ok);
        if (!ok || a < 1 || a > naxle)
            luaL_error(L, "%s: %s must be an axle number 1 .. %d (got %s)", fn, what, naxle, got_str(L, idx));
        axles[0] = (int)a - 1;
        return 1;
    }
    if (!lua_istable(L, idx))
        luaL_error(L, "%s: %s must be an axle number or a list of them (got %s)", fn, what, luaL_typename(L, idx));
    lua_Integer len = (lua_Integer)lua_rawlen(L, idx);
    if (len < 1 || len > naxle)
        luaL_error(L, "%s: %s must list 1 to %d axles (got %I)", fn, what, naxle, len);
    for (lua_Integer i = 1; i <= len; i++) {
        lua_rawgeti(L, idx, i);
        lua_Integer a = whole_number(L, -1, &ok);
        if (!ok || a < 1 || a > naxle)
            luaL_error(L, "%s: %s[%I] must be an axle number 1 .. %d (got %s)", fn, item, i, naxle, got_str(L, -1));
        lua_pop(L, 1);
        for (lua_Integer k = 1; k < i; k++)
            if (axles[k - 1] == (int)a - 1) luaL_error(L, "%s: %s[%I] repeats axle %I", fn, item, i, a);
        axles[i - 1] = (int)a - 1;
    }
    return (int)len;
}

/* a block length at idx: a whole number >= 1 (unit: "samples", "rows") */
static size_t read_block(lua_State *L, int idx, const char *fn, const char *what, const char *unit)
{
    int ok;
    lua_Integer b = whole_number(L, idx, &ok);
    if (!ok || b < 1) luaL_error(L, "%s: %s must be an integer >= 1 %s (got %s)", fn, what, unit, got_str(L, idx));
    return (size_t)b;
}

/* Option 'minima' = {axles =, block =} of the option table at optidx for the
 * result at residx (vrsh_sim_newresult's) of a run of v: the smallest axle load ratio,
 * whole and in blocks of samples, gathered by an on_sample hook into the
 * result (res.minima), with or without a record.  Nothing without it. */
void vrsh_sim_minima(lua_State *L, int optidx, int residx, const Vehicle *v, SimOptions *o, const char *fname)
{
    optidx = lua_absindex(L, optidx);
    residx = lua_absindex(L, residx);
    LResult *u = checkresult(L, residx);
    int t = vrsh_optfield(L, optidx, "minima");
    if (t == LUA_TNIL) { lua_pop(L, 1); return; }
    char fn[64];
    snprintf(fn, sizeof fn, "%s: option 'minima'", fname);
    if (t != LUA_TTABLE)
        luaL_error(L, "%s: option 'minima' must be a table {axles = {...}, block = rows} (got %s)", fname,
                   luaL_typename(L, -1));
    int mt = lua_gettop(L);
    vrsh_checkopts(L, mt, fn, minima_fields, VRSH_OPTS_LIST);
    int axles[VEH_MAXTYRE], naxle = v->naxle;
    if (vrsh_optfield(L, mt, "axles") == LUA_TNIL)
        luaL_error(L, "%s: option 'minima' needs 'axles' (axle numbers)", fname);
    int na = read_axles(L, -1, naxle, axles, fname, "option 'minima.axles'", "option 'minima.axles'");
    lua_pop(L, 1);
    size_t block = 0;
    if (vrsh_optfield(L, mt, "block") != LUA_TNIL) block = read_block(L, -1, fname, "option 'minima.block'", "samples");
    lua_pop(L, 2);
    if (!u->minima && !(u->minima = malloc(sizeof *u->minima)))
        luaL_error(L, "%s: out of memory for option 'minima'", fname);
    axle_minima_init(u->minima, v, axles, na, block);
    o->on_sample = axle_minima_sample;
    o->sample_ctx = u->minima;
    o->on_sample_y = 0;
}

/* option 'minima''s values in bytes (the cluster exchange): whole, the
 * number of blocks, the out-of-memory flag, the blocks; 0 bytes without
 * the option.  buf NULL: the length only */
size_t vrsh_sim_minima_pack(const SimResult *res, void *buf)
{
    const AxleMinima *m = ((const LResult *)res)->minima;
    if (!m) return 0;
    size_t len = sizeof(double) + 2 * sizeof(long long) + m->nb * sizeof(double);
    if (buf) {
        char *p = buf;
        long long n[2] = { (long long)m->nb, m->oom };
        memcpy(p, &m->whole, sizeof m->whole); p += sizeof m->whole;
        memcpy(p, n, sizeof n); p += sizeof n;
        if (m->nb) memcpy(p, m->blocks, m->nb * sizeof(double));
    }
    return len;
}

int vrsh_sim_minima_unpack(SimResult *res, const void *buf, size_t len)
{
    AxleMinima *m = ((LResult *)res)->minima;
    const char *p = buf;
    long long n[2];
    if (!m || len < sizeof(double) + sizeof n) return -1;
    memcpy(&m->whole, p, sizeof m->whole); p += sizeof m->whole;
    memcpy(n, p, sizeof n); p += sizeof n;
    if (n[0] < 0 || len != sizeof(double) + sizeof n + (size_t)n[0] * sizeof(double)) return -1;
    double *b = n[0] ? malloc((size_t)n[0] * sizeof *b) : NULL;
    if (n[0] && !b) return -1;
    if (n[0]) memcpy(b, p, (size_t)n[0] * sizeof *b);
    free(m->blocks);
    m->blocks = b;
    m->nb = m->cap = (size_t)n[0];
    m->oom = (int)n[1];
    return 0;
}

/* after the run of a result with option 'minima': 0, or -1 when a block
 * minimum could not be stored (out of memory) */
int vrsh_sim_minima_failed(const SimResult *res)
{
    const LResult *u = (const LResult *)res;
    return u->minima && u->minima->oom ? -1 : 0;
}

/* ---- a single run's progress and warnings ---------------------------------- */

#define WARN_RECORD_BYTES 256e6   /* a record worth noticing */
#define PROGRESS_AFTER 2.0        /* s of wall time before a run shows a bar */

typedef struct RunProgress {
    lua_State *L;
    double start;                 /* wall clock at t = 0 */
    int bar;                      /* registry ref of the progress bar, LUA_NOREF: none yet */
    int off;                      /* no bar: not a terminal, quiet, or it failed */
    int failed;                   /* the bar's Lua code raised: stop (the message is in ->bar) */
} RunProgress;

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* (total, label) -> bar or false: the progress bar of lua/progress.lua when
 * one is to be drawn */
static int new_bar(lua_State *L)
{
    lua_getglobal(L, "require");
    lua_pushliteral(L, "vrsh.progress");
    lua_call(L, 1, 1);
    lua_getfield(L, -1, "enabled");
    lua_call(L, 0, 1);
    if (!lua_toboolean(L, -1)) { lua_pushboolean(L, 0); return 1; }
    lua_pop(L, 1);
    lua_getfield(L, -1, "new");
    lua_pushvalue(L, 1);
    lua_newtable(L);
    lua_pushvalue(L, 2);
    lua_setfield(L, -2, "label");
    lua_call(L, 2, 1);
    return 1;
}

/* (bar, done, elapsed) or (bar) to finish */
static int call_bar(lua_State *L)
{
    int finish = lua_gettop(L) == 1;
    lua_getfield(L, 1, finish ? "finish" : "update");
    lua_insert(L, 1);
    lua_call(L, lua_gettop(L) - 1, 0);
    return 0;
}

/* sim_run's callback, on this thread: at t = 0 the plan (a warning for a
 * big record), then a bar once the run has taken PROGRESS_AFTER seconds */
static int run_progress(void *ctx, const SimResult *res, double t)
{
    RunProgress *p = ctx;
    lua_State *L = p->L;
    char b[32];
    if (t == 0.0) {
        p->start = wall();
        if (res->rec_bytes > WARN_RECORD_BYTES) {
            fflush(stdout);
            fprintf(stderr, "simulate: the record will hold %s (%.0f s of %d columns every %g s); "
                    "record = false or record = {every = ...} keeps less, and _ = nil frees a printed result\n",
                    fmtbytes(b, sizeof b, res->rec_bytes), res->duration - res->warmup,
                    vehicle_ncol(res->veh) + res->npoint, res->out_dt * (double)res->rec_stride);
            fflush(stderr);
        }
        return 0;
    }
    double el = wall() - p->start;
    if (p->off || el < PROGRESS_AFTER) return 0;
    if (p->bar == LUA_NOREF) {
        lua_pushcfunction(L, new_bar);
        lua_pushinteger(L, (lua_Integer)ceil(res->duration));
        lua_pushliteral(L, "simulate (s)");
        if (lua_pcall(L, 2, 1, 0) != LUA_OK || !lua_istable(L, -1)) {
            p->failed = !lua_isboolean(L, -1);      /* an error: stop; false: no bar */
            p->off = 1;
            if (p->failed) p->bar = luaL_ref(L, LUA_REGISTRYINDEX);   /* keeps the message */
            else lua_pop(L, 1);
            return p->failed;
        }
        p->bar = luaL_ref(L, LUA_REGISTRYINDEX);
    }
    lua_pushcfunction(L, call_bar);
    lua_rawgeti(L, LUA_REGISTRYINDEX, p->bar);
    lua_pushinteger(L, (lua_Integer)floor(t));
    lua_pushnumber(L, el);
    if (lua_pcall(L, 3, 0, 0) != LUA_OK) {
        luaL_unref(L, LUA_REGISTRYINDEX, p->bar);
        p->bar = luaL_ref(L, LUA_REGISTRYINDEX);      /* now the message */
        p->failed = p->off = 1;
        return 1;
    }
    return 0;
}

/* simulate(t, r, opts) -> result */
static int l_simulate(lua_State *L)
{
    vrsh_checkvehicle(L, 1);
    if (!lua_isnil(L, 2)) vrsh_checkroad(L, 2);
    if (lua_type(L, 3) != LUA_TTABLE)
        return luaL_error(L, "simulate: argument 3 must be the options table {speed = km/h, ...} (got %s)",
                          luaL_typename(L, 3));
    SimOptions o;
    vrsh_sim_options(L, 3, &o, "simulate");
    /* the road pointer only now: reading the options may run Lua code (an
     * __index), which could have freed the road by hand meanwhile */
    const Road *r = lua_isnil(L, 2) ? NULL : vrsh_checkroad(L, 2);
    const Vehicle *v = vrsh_checkvehicle(L, 1);
    o.y0 = initial_state(L, 3, v);                  /* stack: t, r, opts, y0 (or nil) */
    SimResult *res = vrsh_sim_newresult(L, 1, 2);   /* stack: t, r, opts, y0, result */
    vrsh_sim_minima(L, 3, -1, v, &o, "simulate");
    RunProgress pr = { L, 0.0, LUA_NOREF, 0, 0 };
    o.progress = run_progress;
    o.progress_ctx = &pr;
    char err[300];
    int st = sim_run(v, r, &o, res, err, sizeof err);
    if (st == SIM_OK && vrsh_sim_minima_failed(res)) return luaL_error(L, "simulate: out of memory for option 'minima'");
    if (pr.bar != LUA_NOREF) {                      /* the bar, or the message of its failure */
        lua_rawgeti(L, LUA_REGISTRYINDEX, pr.bar);
        luaL_unref(L, LUA_REGISTRYINDEX, pr.bar);
        if (pr.failed) return lua_error(L);
        lua_pushcfunction(L, call_bar);
        lua_insert(L, -2);
        lua_pcall(L, 1, 0, 0);                      /* finish; a failure here changes nothing */
        lua_settop(L, 5);
    }
    if (st == SIM_EINTR) return luaL_error(L, "interrupted");
    if (st != SIM_OK) return luaL_error(L, "simulate: %s", err);
    vrsh_sim_account(L, res);
    return 1;
}

/* ---- result fields ------------------------------------------------------ */

/* The nested tables of a result are read-only: each is an empty proxy whose
 * metatable holds the data as its __index table (so reads, ipairs, #, pairs
 * and completion see it), refuses writes, and is marked __readonly for the
 * pretty printer; __columns gives the display order of a list of records. */
static int ro_newindex(lua_State *L)
{
    lua_getmetatable(L, 1);
    lua_getfield(L, -1, "__path");
    const char *path = lua_tostring(L, -1);
    return luaL_error(L, "result: %s is read-only (tried to set '%s')", path ? path : "this table",
                      luaL_tolstring(L, 2, NULL));
}

static int ro_len(lua_State *L)
{
    lua_getmetatable(L, 1);
    lua_getfield(L, -1, "__index");
    lua_pushinteger(L, (lua_Integer)lua_rawlen(L, -1));
    return 1;
}

static int ro_next(lua_State *L)
{
    luaL_checktype(L, 1, LUA_TTABLE);
    lua_settop(L, 2);
    if (lua_next(L, 1)) return 2;
    lua_pushnil(L);
    return 1;
}

static int ro_pairs(lua_State *L)
{
    lua_pushcfunction(L, ro_next);
    lua_getmetatable(L, 1);
    lua_getfield(L, -1, "__index");
    lua_remove(L, -2);
    lua_pushnil(L);
    return 3;
}

/* replace the table on the stack top by its read-only proxy; path names it
 * in messages ("res.axles[2]"), columns (or NULL) is its display order */
static void make_readonly(lua_State *L, const char *path, const char *const *columns)
{
    static const luaL_Reg ro_meta[] = {
        { "__newindex", ro_newindex }, { "__len", ro_len }, { "__pairs", ro_pairs }, { NULL, NULL }
    };
    lua_newtable(L);                              /* stack: data, proxy */
    lua_createtable(L, 0, 8);                     /* stack: data, proxy, mt */
    lua_pushvalue(L, -3);
    lua_setfield(L, -2, "__index");
    luaL_setfuncs(L, ro_meta, 0);
    lua_pushboolean(L, 1);
    lua_setfield(L, -2, "__readonly");
    lua_pushstring(L, path);
    lua_setfield(L, -2, "__path");
    lua_pushliteral(L, "read-only result table");
    lua_setfield(L, -2, "__metatable");          /* getmetatable() cannot reach the data */
    if (columns) {
        lua_newtable(L);
        for (int i = 0; columns[i]; i++) { lua_pushstring(L, columns[i]); lua_rawseti(L, -2, i + 1); }
        lua_setfield(L, -2, "__columns");
    }
    lua_setmetatable(L, -2);
    lua_remove(L, -2);                            /* stack: proxy */
}

static const char *const wheel_cols[] = { "name", "axle", "side", "Fs", "dlc", "kdmin", "kdmax", "kdmax_peak",
    "nu", "kd_p05", "kd_p95", "liftoff", NULL };
static const char *const axle_cols[] = { "name", "axle", "Fs", "dlc", "kdmin", "kdmax", "kdmax_peak",
    "nu", "kd_p05", "kd_p95", "liftoff", NULL };
static const char *const susp_cols[] = { "name", "group", "side", "link", "fd", "bumpstop", "max_compression", NULL };

/* the numbers of the statistics, named as in the result's tables */
typedef struct StatField { const char *name; size_t offset; } StatField;
#define S(T, m) { #m, offsetof(T, m) }
static const StatField force_stats[] = {
    S(ForceStats, Fs), S(ForceStats, dlc), S(ForceStats, kdmin), S(ForceStats, kdmax), S(ForceStats, kdmax_peak),
    S(ForceStats, nu), S(ForceStats, kd_p05), S(ForceStats, kd_p95), S(ForceStats, liftoff), { NULL, 0 }
};
static const StatField susp_stats[] = {
    S(SuspStats, fd), S(SuspStats, bumpstop), S(SuspStats, max_compression), { NULL, 0 }
};
static const StatField point_place[] = { S(SimPoint, x), S(SimPoint, y), { NULL, 0 } };
static const StatField point_stats[] = {
    S(PointStats, rms), S(PointStats, aw), S(PointStats, peak), S(PointStats, vdv), { NULL, 0 }
};
#undef S

/* the fields f of the struct at s into the table on the top */
static void set_stats(lua_State *L, const void *s, const StatField *f)
{
    for (; f->name; f++) vrsh_setnum(L, f->name, *(const double *)((const char *)s + f->offset));
}

/* a read-only list of n read-only records, path[1] .. path[n] in messages:
 * entry sets the fields of record i (from 0) in the table on the top */
typedef void (*EntryFn)(lua_State *L, const SimResult *res, int i, void *ctx);
static void push_list(lua_State *L, const SimResult *res, const char *path, int n, const char *const *columns,
                      EntryFn entry, void *ctx)
{
    char p[48];
    lua_createtable(L, n, 0);
    for (int i = 0; i < n; i++) {
        lua_createtable(L, 0, 12);
        entry(L, res, i, ctx);
        snprintf(p, sizeof p, "%s[%d]", path, i + 1);
        make_readonly(L, p, NULL);
        lua_rawseti(L, -2, i + 1);
    }
    make_readonly(L, path, columns);
}

static void wheel_entry(lua_State *L, const SimResult *res, int w, void *ctx)
{
    const Vehicle *v = res->veh;
    (void)ctx;
    lua_pushstring(L, v->desc.tyre[w].name); lua_setfield(L, -2, "name");
    lua_pushinteger(L, v->taxle[w] + 1); lua_setfield(L, -2, "axle");
    lua_pushstring(L, v->ttrack[w] ? "R" : "L"); lua_setfield(L, -2, "side");
    set_stats(L, &res->wheel[w], force_stats);
}

static void push_wheels(lua_State *L, const SimResult *res)
{
    push_list(L, res, "res.wheels", res->nwheel, wheel_cols, wheel_entry, NULL);
}

static void axle_entry(lua_State *L, const SimResult *res, int a, void *ctx)
{
    (void)ctx;
    lua_pushfstring(L, "%d", a + 1); lua_setfield(L, -2, "name");
    lua_pushinteger(L, a + 1); lua_setfield(L, -2, "axle");
    set_stats(L, &res->axle[a], force_stats);
}

static void push_axles(lua_State *L, const SimResult *res)
{
    push_list(L, res, "res.axles", res->naxle, axle_cols, axle_entry, NULL);
}

/* suspension entries: name, side by the sign of y, group (a mirror pair of
 * links is one group, numbered in link order) */
typedef struct SuspGroups {
    int second[VEH_MAXLINK];      /* link e is the second of a mirror pair */
    int group;                    /* the last entry's */
} SuspGroups;

static void susp_entry(lua_State *L, const SimResult *res, int k, void *ctx)
{
    SuspGroups *g = ctx;
    const Vehicle *v = res->veh;
    int e = v->susp_link[k];
    const VehLink *l = &v->desc.link[e];
    if (!(g->second[e] && k > 0 && v->susp_link[k - 1] == e - 1)) g->group++;
    lua_pushstring(L, l->name); lua_setfield(L, -2, "name");
    lua_pushinteger(L, g->group); lua_setfield(L, -2, "group");
    lua_pushstring(L, l->y > 0 ? "L" : l->y < 0 ? "R" : "C"); lua_setfield(L, -2, "side");
    lua_pushinteger(L, e + 1); lua_setfield(L, -2, "link");
    set_stats(L, &res->susp[k], susp_stats);
}

static void push_suspension(lua_State *L, const SimResult *res)
{
    const Vehicle *v = res->veh;
    SuspGroups g = { { 0 }, 0 };
    for (int u = 0; u < v->nlunit; u++)
        if (v->lpair[u]) g.second[v->lunit[u] + 1] = 1;
    push_list(L, res, "res.suspension", res->nsusp, susp_cols, susp_entry, &g);
}

static const char *const point_cols[] = { "name", "body", "x", "y", "rms", "aw", "peak", "vdv", NULL };

/* the ride comfort of each point (simulate's option 'points') */
static void point_entry(lua_State *L, const SimResult *res, int p, void *ctx)
{
    const SimPoint *pt = &res->point[p];
    (void)ctx;
    lua_pushstring(L, pt->name); lua_setfield(L, -2, "name");
    lua_pushstring(L, pt->body); lua_setfield(L, -2, "body");
    set_stats(L, pt, point_place);
    set_stats(L, &res->pstat[p], point_stats);
}

static void push_points(lua_State *L, const SimResult *res)
{
    push_list(L, res, "res.points", res->npoint, point_cols, point_entry, NULL);
}

/* res.minima: {axles =, block =, whole =, blocks = {...}} of option
 * 'minima', or nil */
static void push_minima(lua_State *L, const SimResult *res)
{
    const AxleMinima *m = ((const LResult *)res)->minima;
    if (!m || !res->veh) { lua_pushnil(L); return; }
    lua_createtable(L, 0, 4);
    lua_createtable(L, m->na, 0);
    for (int i = 0; i < m->na; i++) { lua_pushinteger(L, m->axle[i] + 1); lua_rawseti(L, -2, i + 1); }
    make_readonly(L, "res.minima.axles", NULL);
    lua_setfield(L, -2, "axles");
    if (m->block) { lua_pushinteger(L, (lua_Integer)m->block); lua_setfield(L, -2, "block"); }
    vrsh_setnum(L, "whole", m->whole);
    vrsh_pusharray(L, m->blocks, m->nb);
    make_readonly(L, "res.minima.blocks", NULL);
    lua_setfield(L, -2, "blocks");
    make_readonly(L, "res.minima", NULL);
}

static int r_csv(lua_State *L);
static int r_series(lua_State *L);
static int r_columns(lua_State *L);
static int r_psd(lua_State *L);
static int r_axle_minima(lua_State *L);
static const luaL_Reg meth[] = {
    { "csv", r_csv }, { "series", r_series }, { "columns", r_columns }, { "psd", r_psd },
    { "axle_minima", r_axle_minima }, { NULL, NULL }
};

static void push_record_bytes(lua_State *L, const SimResult *res)
{
    lua_pushinteger(L, (lua_Integer)record_bytes(res));
}

static void push_record_every(lua_State *L, const SimResult *res)
{
    if (res->rec.n == 0) lua_pushnil(L);
    else lua_pushnumber(L, res->out_dt * (double)res->rec_stride);
}

/* The fields of a result: r_index reads them, the session completes them,
 * an unknown name is matched against them.  The tables are built once and
 * kept in the user value, the scalars read anew. */
enum {
    RF_NUM,      /* a double */
    RF_KMH,      /* a double in m/s, read in km/h */
    RF_TOL,      /* a double, nil for rk4 (a fixed step has no tolerance) */
    RF_SIZE,     /* a size_t */
    RF_LONG,     /* a long */
    RF_NAME,     /* an int, read as names[i] */
    RF_FN,       /* pushed by push */
    RF_TABLE,    /* built by push, then kept */
    RF_KEPT      /* in the user value from the start (a flat run's road: nil) */
};
typedef struct ResultField {
    const char *name;
    int type;
    size_t offset;                                 /* offsetof(SimResult, ...) */
    void (*push)(lua_State *L, const SimResult *res);
    const char *const *names;
} ResultField;

#define F(type, member) type, offsetof(SimResult, member), NULL, NULL
static const ResultField fields[] = {
    { "wheels", RF_TABLE, 0, push_wheels, NULL },
    { "axles", RF_TABLE, 0, push_axles, NULL },
    { "suspension", RF_TABLE, 0, push_suspension, NULL },
    { "speed", F(RF_KMH, speed) },
    { "duration", F(RF_NUM, duration) },
    { "distance", F(RF_NUM, distance) },
    { "warmup", F(RF_NUM, warmup) },
    { "samples", F(RF_SIZE, samples) },
    { "t_first", F(RF_NUM, t_first) },
    { "t_last", F(RF_NUM, t_last) },
    { "method", RF_NAME, offsetof(SimResult, method), NULL, sim_method_names },
    { "dt", F(RF_NUM, dt) },
    { "rtol", F(RF_TOL, rtol) },
    { "atol", F(RF_TOL, atol) },
    { "out_dt", F(RF_NUM, out_dt) },
    { "steps", F(RF_LONG, steps) },
    { "rhs_calls", F(RF_LONG, nrhs) },
    { "recorded", F(RF_SIZE, rec.n) },
    { "record_bytes", RF_FN, 0, push_record_bytes, NULL },
    { "record_every", RF_FN, 0, push_record_every, NULL },
    { "cover", RF_NAME, offsetof(SimResult, cover), NULL, sim_cover_names },
    { "points", RF_TABLE, 0, push_points, NULL },
    { "minima", RF_TABLE, 0, push_minima, NULL },
    { "truck", RF_KEPT, 0, NULL, NULL },
    { "road", RF_KEPT, 0, NULL, NULL },
};
#undef F
enum { NFIELDS = sizeof fields / sizeof fields[0], NMETH = sizeof meth / sizeof meth[0] - 1 };

/* res.k: methods, then fields */
static int r_index(lua_State *L)
{
    LResult *u = checkresult(L, 1);
    const SimResult *res = &u->res;
    const char *k = luaL_checkstring(L, 2);
    for (const luaL_Reg *m = meth; m->name; m++)
        if (strcmp(m->name, k) == 0) { lua_pushcfunction(L, m->func); return 1; }
    lua_getiuservalue(L, 1, 1);                   /* stack: res, k, cache */
    if (lua_getfield(L, 3, k) != LUA_TNIL) return 1;
    lua_pop(L, 1);
    const ResultField *f = NULL;
    for (int i = 0; i < NFIELDS && !f; i++)
        if (strcmp(fields[i].name, k) == 0) f = &fields[i];
    if (!f) {
        char near[120];
        if (names_closest(k, fields, sizeof fields[0], NFIELDS, 3, near, sizeof near) ||
            names_closest(k, meth, sizeof meth[0], NMETH, 3, near, sizeof near))
            return luaL_error(L, "result: unknown field '%s' (did you mean %s?)", k, near);
        return luaL_error(L, "result: unknown field '%s'", k);
    }
    const char *p = (const char *)res + f->offset;
    switch (f->type) {
    case RF_NUM: lua_pushnumber(L, *(const double *)p); break;
    case RF_KMH: lua_pushnumber(L, *(const double *)p * 3.6); break;
    case RF_TOL:
        if (res->method == SIM_RK4) lua_pushnil(L);
        else lua_pushnumber(L, *(const double *)p);
        break;
    case RF_SIZE: lua_pushinteger(L, (lua_Integer)*(const size_t *)p); break;
    case RF_LONG: lua_pushinteger(L, (lua_Integer)*(const long *)p); break;
    case RF_NAME: lua_pushstring(L, f->names[*(const int *)p]); break;
    case RF_FN: f->push(L, res); break;
    case RF_TABLE:
        f->push(L, res);
        lua_pushvalue(L, -1);
        lua_setfield(L, 3, k);
        break;
    default: lua_pushnil(L); break;               /* RF_KEPT: not in the user value */
    }
    return 1;
}

static int r_newindex(lua_State *L)
{
    return luaL_error(L, "result: fields are read-only (tried to set '%s')", luaL_checkstring(L, 2));
}

static int r_gc(lua_State *L)
{
    LResult *u = checkresult(L, 1);
    sim_result_free(&u->res);                     /* twice is harmless */
    if (u->minima) { axle_minima_free(u->minima); free(u->minima); u->minima = NULL; }
    return 0;
}

/* a factor in 4 decimals; a value that would round to 0 but is not 0 is
 * "<1e-4", so a rare lift-off does not read as none */
static const char *fmt4(char *buf, size_t len, double x)
{
    if (x == 0.0) snprintf(buf, len, "0");
    else if (fabs(x) < 0.00005) snprintf(buf, len, "<1e-4");
    else snprintf(buf, len, "%.4f", x);
    return buf;
}

/* "12.3 MB" */
static const char *fmtbytes(char *buf, size_t len, double b)
{
    if (b >= 1e9) snprintf(buf, len, "%.3g GB", b / 1e9);
    else if (b >= 1e6) snprintf(buf, len, "%.3g MB", b / 1e6);
    else snprintf(buf, len, "%.3g kB", b / 1e3);
    return buf;
}

static double record_bytes(const SimResult *res)
{
    return (double)res->rec.nchunks * (double)SIM_CHUNK_BYTES;
}

static int r_tostring(lua_State *L)
{
    const SimResult *res = &checkresult(L, 1)->res;
    luaL_Buffer b;
    char line[300], f[6][16];
    luaL_buffinit(L, &b);
    if (res->method == SIM_RK4)
        snprintf(line, sizeof line, "result: %g km/h, %.6g s (%.6g m), cover %s, warm-up %.4g s, %zu samples, "
                 "rk4 dt %g s\n", res->speed * 3.6, res->duration, res->distance, sim_cover_names[res->cover],
                 res->warmup, res->samples, res->dt);
    else
        snprintf(line, sizeof line, "result: %g km/h, %.6g s (%.6g m), cover %s, warm-up %.4g s, %zu samples, "
                 "%s rtol %g\n", res->speed * 3.6, res->duration, res->distance, sim_cover_names[res->cover],
                 res->warmup, res->samples, sim_method_names[res->method], res->rtol);
    luaL_addstring(&b, line);
    if (res->rec.n > 0)
        snprintf(line, sizeof line, "record: %zu rows x %d columns every %g s, %s\n", res->rec.n, res->rec.ncol,
                 res->out_dt * (double)res->rec_stride, fmtbytes(f[0], sizeof f[0], record_bytes(res)));
    else snprintf(line, sizeof line, "record: none (record = false)\n");
    luaL_addstring(&b, line);
    luaL_addstring(&b, "axle   Fs/kN     DLC   kdmin   kdmax  kdmax_peak      nu  liftoff");
    for (int a = 0; a < res->naxle; a++) {
        const ForceStats *s = &res->axle[a];
        snprintf(line, sizeof line, "\n%4d %7.2f %7s %7s %7s %11s %7s %8s", a + 1, s->Fs / 1000,
                 fmt4(f[0], 16, s->dlc), fmt4(f[1], 16, s->kdmin), fmt4(f[2], 16, s->kdmax),
                 fmt4(f[3], 16, s->kdmax_peak), fmt4(f[4], 16, s->nu), fmt4(f[5], 16, s->liftoff));
        luaL_addstring(&b, line);
    }
    for (int p = 0; p < res->npoint; p++) {
        const PointStats *ps = &res->pstat[p];
        snprintf(line, sizeof line, "\npoint %s (%s, x %g m, y %g m): aw %.3g m/s^2 (ISO 2631-1 Wk), rms %.3g m/s^2, "
                 "peak %.3g m/s^2, vdv %.3g m/s^1.75", res->point[p].name, res->point[p].body, res->point[p].x,
                 res->point[p].y, ps->aw, ps->rms, ps->peak, ps->vdv);
        luaL_addstring(&b, line);
    }
    luaL_pushresult(&b);
    return 1;
}

/* ---- the record -------------------------------------------------------- */

static const SimResult *checkrecord(lua_State *L, const char *fn)
{
    const SimResult *res = &checkresult(L, 1)->res;
    if (res->rec.n == 0)
        luaL_error(L, "%s: nothing was recorded (simulate with record = true)", fn);
    return res;
}

static int r_columns(lua_State *L)
{
    const SimResult *res = &checkresult(L, 1)->res;
    if (!res->veh) { lua_newtable(L); return 1; }
    int nc = sim_ncol(res);
    char buf[2 * VEH_NAMELEN];
    lua_createtable(L, nc, 0);
    for (int c = 0; c < nc; c++) {
        lua_pushstring(L, sim_column(res, c, buf, sizeof buf));
        lua_rawseti(L, -2, c + 1);
    }
    return 1;
}

/* the index of column `name`, or an error of fn naming the closest ones */
static int column_index(lua_State *L, const SimResult *res, const char *name, const char *fn)
{
    int c = sim_column_index(res, name);
    if (c < 0) {
        enum { MAXCOL = VEH_MAXTYRE + VEH_MAXLINK + VEH_MAXDOF + SIM_MAXPOINT + 1 };
        char near[120], names[MAXCOL][2 * VEH_NAMELEN];
        const char *ptr[MAXCOL];
        int nc = sim_ncol(res);
        for (int i = 0; i < nc; i++) ptr[i] = sim_column(res, i, names[i], sizeof names[i]);
        if (names_closest(name, ptr, sizeof ptr[0], nc, 3, near, sizeof near))
            return luaL_error(L, "%s: unknown column '%s' (did you mean %s?)", fn, name, near);
        return luaL_error(L, "%s: unknown column '%s' (see res:columns())", fn, name);
    }
    return c;
}

/* res:series(name) -> { v1, v2, ... } */
static int r_series(lua_State *L)
{
    const SimResult *res = checkrecord(L, "result:series");
    const char *name = luaL_checkstring(L, 2);
    int c = column_index(L, res, name, "result:series");
    size_t n = res->rec.n;
    if (n > (size_t)0x7fffffff) return luaL_error(L, "result:series: record too long for a table");
    lua_createtable(L, (int)n, 0);
    for (size_t i = 0; i < n; i++) {
        if ((i & 0xffff) == 0xffff && vrsh_interrupted()) return luaL_error(L, "interrupted");
        lua_pushnumber(L, sim_record_get(&res->rec, i, c));
        lua_rawseti(L, -2, (lua_Integer)i + 1);
    }
    return 1;
}

/* res:axle_minima(axles [, block]) -> whole, {block minima}: the smallest
 * F_a/F_Sa of the axles listed (record_minima.c), over the whole record and
 * over each full block of `block` rows */
static int r_axle_minima(lua_State *L)
{
    const char *fn = "result:axle_minima";
    const SimResult *res = checkrecord(L, fn);
    int axles[VEH_MAXTYRE];
    int na = read_axles(L, 2, res->naxle, axles, fn, "argument 'axles'", "axles");
    size_t block = lua_isnoneornil(L, 3) ? 0 : read_block(L, 3, fn, "argument 'block'", "rows");
    size_t nb = block ? res->rec.n / block : 0;
    if (nb > (size_t)0x7fffffff) return luaL_error(L, "%s: too many blocks for a table", fn);
    /* the block minima in a userdata: freed by the collector on any error */
    double *buf = lua_newuserdatauv(L, (nb ? nb : 1) * sizeof *buf, 0);
    double whole;
    record_axle_minima(res, axles, na, block, &whole, buf);
    lua_pushnumber(L, whole);
    vrsh_pusharray(L, buf, nb);
    return 2;
}

/* the unit of column c, squared per Hz (its PSD's) */
static const char *psd_unit(const SimResult *res, int c)
{
    const Vehicle *v = res->veh;
    if (c >= 1 && c <= v->ntyre) return "N^2/Hz";
    if (c > v->ntyre && c <= v->ntyre + v->nsusp) return "m^2/Hz";
    c -= 1 + v->ntyre + v->nsusp;
    if (c < v->ndof) return v->dof_kind[c] == DOF_Z ? "m^2/Hz" : "rad^2/Hz";
    return "(m/s^2)^2/Hz";
}

/* res:psd(name [, {segment = s, overlap = 0.5, window = "hann"}]) ->
 * {f = {Hz...}, G = {...}, column =, unit =, segment =}: the one-sided PSD
 * of a recorded column by Welch's method (road_welch on the samples as a
 * profile in time), each segment's mean removed, scaled so that sum G df
 * is the variance */
static int r_psd(lua_State *L)
{
    static const char *const opts[] = { "segment", "overlap", "window", NULL };
    static const char *const windows[] = { "hann", "hamming", "rect", NULL };
    const SimResult *res = checkrecord(L, "result:psd");
    const char *name = luaL_checkstring(L, 2);
    int c = column_index(L, res, name, "result:psd");
    if (c == 0) return luaL_error(L, "result:psd: column 't' is the time itself; give a force, a "
                                     "compression, a coordinate or an acceleration");
    size_t n = res->rec.n;
    double dt = res->out_dt * (double)res->rec_stride;
    if (n < 16) return luaL_error(L, "result:psd: the record has %d rows, too few for a spectrum (16 at least)", (int)n);
    WelchSpec ws = { 0, 0.5, WIN_HANN };
    size_t seg = 64;                                 /* default: the largest 2^k <= n/4, at least 64 */
    while (seg * 2 <= n / 4) seg *= 2;
    if (seg > n) seg = n;
    if (!lua_isnoneornil(L, 3)) {
        luaL_checktype(L, 3, LUA_TTABLE);
        vrsh_checkopts(L, 3, "result:psd", opts, VRSH_OPTS_LIST);
        double s;
        if (vrsh_optnumber(L, 3, "result:psd", "segment", &s)) {
            double k = floor(s / dt + 0.5);
            if (!(isfinite(s) && k >= 16 && k <= (double)n)) {
                char b1[32], b2[32], b3[32];
                return luaL_error(L, "result:psd: option 'segment' must be between 16 samples (%s s) and the record "
                                  "(%s s) (got %s)", vrsh_fmtnum(b1, sizeof b1, 16 * dt),
                                  vrsh_fmtnum(b2, sizeof b2, (double)n * dt), vrsh_fmtnum(b3, sizeof b3, s));
            }
            seg = (size_t)k;
        }
        ws.overlap = vrsh_optnum(L, 3, "result:psd", "overlap", ws.overlap, 0.0, VRSH_HI_OPEN, 1.0, "");
        ws.window = vrsh_optchoice(L, 3, "result:psd", "window", windows[ws.window], windows);
    }
    ws.seg = seg;
    /* the column as a one-track "road" in time: dx = the row interval;
     * scaled into a road's range of heights (forces are 1e4 N), and the
     * spectrum scaled back by the square */
    double *x = lua_newuserdatauv(L, n * sizeof *x, 0);   /* freed by the GC, also on an error */
    double amax = 0.0;
    for (size_t i = 0; i < n; i++) { x[i] = sim_record_get(&res->rec, i, c); if (fabs(x[i]) > amax) amax = fabs(x[i]); }
    double scale = amax > 0.0 ? amax / 100.0 : 1.0;
    for (size_t i = 0; i < n; i++) x[i] /= scale;
    char err[200];
    Road *rd = road_new(n, dt, x, NULL, err, sizeof err);
    if (!rd) return luaL_error(L, "result:psd: %s", err);
    double *f = NULL, *G = NULL, *G2 = NULL;
    size_t m = road_welch(rd, &ws, &f, &G, &G2, NULL, NULL, err, sizeof err);
    road_free(rd);
    if (m == 0) {
        free(f); free(G); free(G2);
        if (strcmp(err, "interrupted") == 0) return luaL_error(L, "interrupted");
        return luaL_error(L, "result:psd: %s", err);
    }
    lua_createtable(L, 0, 5);
    vrsh_pusharray(L, f, m);
    lua_setfield(L, -2, "f");
    for (size_t k = 0; k < m; k++) G[k] *= scale * scale;
    vrsh_pusharray(L, G, m);
    lua_setfield(L, -2, "G");
    free(f); free(G); free(G2);
    lua_pushstring(L, name);
    lua_setfield(L, -2, "column");
    lua_pushstring(L, psd_unit(res, c));
    lua_setfield(L, -2, "unit");
    lua_pushnumber(L, (double)seg * dt);
    lua_setfield(L, -2, "segment");
    return 1;
}

/* res:csv(path) -> path; written to a temp file in the same directory, renamed;
 * on a cluster only rank 0 writes, the others return the path */
static int r_csv(lua_State *L)
{
    const SimResult *res = checkrecord(L, "result:csv");
    const char *path = luaL_checkstring(L, 2);
    if (cluster_rank() != 0) {                    /* on a cluster only rank 0 writes */
        lua_pushstring(L, path);
        return 1;
    }
    size_t plen = strlen(path);
    char *tmp = lua_newuserdatauv(L, plen + 16, 0);   /* freed by the GC, even on error */
    snprintf(tmp, plen + 16, "%s.tmpXXXXXX", path);
    int fd = mkstemp(tmp);
    if (fd < 0) return luaL_error(L, "result:csv: cannot create a file next to '%s': %s", path, strerror(errno));
    mode_t um = umask(0);
    umask(um);
    (void)fchmod(fd, 0666 & ~um);                 /* mkstemp makes 0600: a CSV only its owner could read */
    FILE *f = fdopen(fd, "w");
    if (!f) {
        int e = errno;
        close(fd); unlink(tmp);
        return luaL_error(L, "result:csv: cannot write '%s': %s", path, strerror(e));
    }
    const int ncol = res->rec.ncol;
    char cname[2 * VEH_NAMELEN];
    for (int c = 0; c < ncol; c++) fprintf(f, "%s%s", c ? "," : "", sim_column(res, c, cname, sizeof cname));
    fputc('\n', f);
    for (size_t i = 0; i < res->rec.n; i++) {
        /* an hour's record takes ~17 s to write: Ctrl-C must reach it */
        if (i % 8192 == 0 && vrsh_interrupted()) {
            fclose(f);
            unlink(tmp);
            return luaL_error(L, "interrupted");
        }
        for (int c = 0; c < ncol; c++)
            fprintf(f, c + 1 < ncol ? "%.15g," : "%.15g\n", sim_record_get(&res->rec, i, c));
    }
    int bad = ferror(f);
    int e = errno;
    if (fclose(f) != 0 && !bad) { bad = 1; e = errno; }
    if (!bad && rename(tmp, path) != 0) { bad = 1; e = errno; }
    if (bad) {
        unlink(tmp);
        return luaL_error(L, "result:csv: cannot write '%s': %s", path, strerror(e));
    }
    lua_pushstring(L, path);
    return 1;
}

static const luaL_Reg metameth[] = {
    { "__index", r_index }, { "__newindex", r_newindex }, { "__tostring", r_tostring },
    { "__gc", r_gc }, { NULL, NULL }
};

int vrsh_open_sim(lua_State *L)
{
    luaL_newmetatable(L, RESULT_MT);
    luaL_setfuncs(L, metameth, 0);
    vrsh_addnames(L, -1, fields, sizeof fields[0], NFIELDS, meth);
    lua_pop(L, 1);
    lua_pushcfunction(L, l_simulate);
    lua_setglobal(L, "simulate");
    return 0;
}
