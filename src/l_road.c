/* l_road.c — the Lua binding of roads: global `road` (constructors) and the
 * `vrsh.road` userdata (its own methods, + and tostring).  Thin: checks
 * arguments, calls the C core (road.c, iso8608.c); the analysis methods
 * are in l_road_analysis.c, road.load and r:save in l_road_io.c. */
#include "vrsh.h"
#include "l_road.h"
#include "road.h"
#include "iso8608.h"
#include "road_analysis.h"
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define ROAD_MT "vrsh.road"

typedef struct LRoad {
    Road *r;
    int held;        /* batches whose worker threads read r (vrsh_road_hold) */
} LRoad;

/* ---- helpers ---------------------------------------------------------- */

Road *vrsh_checkroad(lua_State *L, int idx)
{
    LRoad *u = luaL_checkudata(L, idx, ROAD_MT);
    if (!u->r) luaL_argerror(L, idx, "road has been freed");
    return u->r;
}

void vrsh_road_hold(lua_State *L, int idx, int delta)
{
    LRoad *u = luaL_testudata(L, idx, ROAD_MT);
    if (u) u->held += delta;
}

Road *vrsh_toroad(lua_State *L, int idx)
{
    LRoad *u = luaL_testudata(L, idx, ROAD_MT);
    return u ? u->r : NULL;
}

/* push an empty road userdata; the caller fills ->r (allocate first, then build) */
static LRoad *newroad(lua_State *L)
{
    LRoad *u = lua_newuserdatauv(L, sizeof *u, 0);
    u->r = NULL;
    u->held = 0;
    luaL_setmetatable(L, ROAD_MT);
    return u;
}

void vrsh_pushroad(lua_State *L, Road *r)
{
    newroad(L)->r = r;
}

Road **vrsh_road_slot(lua_State *L)
{
    return &newroad(L)->r;
}

/* array option t[key] of numbers → a temporary buffer (a userdata left on the
 * stack, so nothing leaks on error); NULL when absent */
static double *optarray(lua_State *L, int t, const char *fn, const char *key, size_t *n)
{
    if (vrsh_optfield(L, t, key) == LUA_TNIL) { lua_pop(L, 1); return NULL; }
    if (!lua_istable(L, -1))
        luaL_error(L, "%s: option '%s' must be an array of numbers (got %s)", fn, key, luaL_typename(L, -1));
    int a = lua_gettop(L);
    /* raw, like the reads below: a __len could claim any length, and one
     * near 2^61 would wrap the buffer's size */
    lua_Integer len = (lua_Integer)lua_rawlen(L, a);
    double *buf = lua_newuserdatauv(L, (len > 0 ? (size_t)len : 1) * sizeof(double), 0);
    for (lua_Integer i = 1; i <= len; i++) {
        lua_rawgeti(L, a, i);
        if (lua_type(L, -1) != LUA_TNUMBER)
            luaL_error(L, "%s: %s[%I] must be a number (got %s)", fn, key, i, luaL_typename(L, -1));
        double v = lua_tonumber(L, -1);
        if (!isfinite(v)) luaL_error(L, "%s: %s[%I] is not finite", fn, key, i);
        buf[i - 1] = v;
        lua_pop(L, 1);
    }
    lua_remove(L, a);                              /* keep only the buffer */
    *n = (size_t)len;
    return buf;
}

/* ---- constructors ----------------------------------------------------- */

static int road_l_flat(lua_State *L)
{
    static const char *const names[] = { "length", "dx", NULL };
    const char *fn = "road.flat";
    if (lua_isnoneornil(L, 1)) { lua_settop(L, 0); lua_newtable(L); }   /* road.flat(): the defaults */
    vrsh_checkopts(L, 1, fn, names, VRSH_OPTS_ONE);
    double length = vrsh_optnum(L, 1, fn, "length", 1000.0, 0.0, 1, 1e7, " m");
    double dx = vrsh_optnum(L, 1, fn, "dx", 0.05, 0.0, 1, 100.0, " m");
    char err[160];
    LRoad *u = newroad(L);
    u->r = road_flat(length, dx, err, sizeof err);
    if (!u->r) luaL_error(L, "%s: %s", fn, err);
    return 1;
}

static int road_l_profile(lua_State *L)
{
    static const char *const names[] = { "x", "left", "right", "h", NULL };
    const char *fn = "road.profile";
    vrsh_checkopts(L, 1, fn, names, VRSH_OPTS_ONE);
    size_t nx = 0, nl = 0, nr = 0, nh = 0;
    double *x = optarray(L, 1, fn, "x", &nx);
    double *h = optarray(L, 1, fn, "h", &nh);
    double *l = optarray(L, 1, fn, "left", &nl);
    double *r = optarray(L, 1, fn, "right", &nr);
    if (!x) luaL_error(L, "%s: option 'x' (positions, m) is required", fn);
    if (h && (l || r)) luaL_error(L, "%s: give either 'h' or 'left' and 'right', not both", fn);
    if (h) { l = r = h; nl = nr = nh; }
    if (!l || !r) luaL_error(L, "%s: options 'left' and 'right' (or 'h') are required", fn);
    if (nl != nx || nr != nx)
        luaL_error(L, "%s: 'x', 'left' and 'right' must have the same length (got %d, %d, %d)",
                   fn, (int)nx, (int)nl, (int)nr);
    char err[160];
    size_t bad;
    LRoad *u = newroad(L);
    u->r = road_from_xy(nx, x, l, r, &bad, err, sizeof err);
    if (!u->r) {
        if (bad < nx) luaL_error(L, "%s: x[%d]: %s", fn, (int)bad + 1, err);
        luaL_error(L, "%s: %s", fn, err);
    }
    snprintf(u->r->origin, sizeof u->r->origin, "profile");
    return 1;
}

static const char *const track_names[] = { "independent", "identical", "isotropic", "ammon", NULL };

static int road_l_iso8608(lua_State *L)
{
    static const char *const names[] = { "class", "Gd0", "w", "length", "dx", "band", "seed", "tracks",
                                         "taper", "track_width", "ammon", NULL };
    static const char *const amnames[] = { "Omega_p", "a", "w", "p", NULL };
    const char *fn = "road.iso8608";
    char b1[32], err[256];
    if (lua_isnoneornil(L, 1)) { lua_settop(L, 0); lua_newtable(L); }
    vrsh_checkopts(L, 1, fn, names, VRSH_OPTS_ONE);
    IsoSpec s;
    iso8608_defaults(&s);
    if (vrsh_optfield(L, 1, "class") != LUA_TNIL) {
        const char *c = lua_tostring(L, -1);
        if (lua_type(L, -1) != LUA_TSTRING || isnan(iso8608_class_Gd0(c)))
            luaL_error(L, "%s: option 'class' must be one of 'A' .. 'H' (got %s)", fn,
                       lua_type(L, -1) == LUA_TSTRING ? c : luaL_typename(L, -1));
        s.Gd0 = iso8608_class_Gd0(c);
        snprintf(s.cls, sizeof s.cls, "%s", c);
    }
    lua_pop(L, 1);
    s.Gd0 = vrsh_optnum(L, 1, fn, "Gd0", s.Gd0, 0.0, 1, 1.0, " m^3");
    snprintf(s.cls, sizeof s.cls, "%s", iso8608_class_of(s.Gd0));
    s.w = vrsh_optnum(L, 1, fn, "w", 2.0, 0.0, 1, 10.0, "");
    s.length = vrsh_optnum(L, 1, fn, "length", s.length, 0.0, 1, 1e7, " m");
    s.dx = vrsh_optnum(L, 1, fn, "dx", s.dx, 0.0, 1, 10.0, " m");
    s.taper = vrsh_optnum(L, 1, fn, "taper", s.taper, 0.0, 0, 1e6, " m");
    s.B = vrsh_optnum(L, 1, fn, "track_width", s.B, 0.0, 1, 100.0, " m");
    double seed = vrsh_optnum(L, 1, fn, "seed", 1.0, 1.0, 0, 4294967295.0, "");
    if (seed != floor(seed)) luaL_error(L, "%s: option 'seed' must be an integer (got %s)", fn, vrsh_fmtnum(b1, sizeof b1, seed));
    s.seed = (unsigned long)seed;
    int coh_fn = 0;
    if (vrsh_optfield(L, 1, "tracks") == LUA_TFUNCTION) coh_fn = lua_gettop(L);   /* stays on the stack */
    else { lua_pop(L, 1); s.tracks = vrsh_optchoice(L, 1, fn, "tracks", "independent", track_names); }
    if (vrsh_optfield(L, 1, "band") != LUA_TNIL) {
        if (!lua_istable(L, -1) || lua_rawlen(L, -1) != 2)
            luaL_error(L, "%s: option 'band' must be {nmin, nmax} in cycle/m", fn);
        lua_rawgeti(L, -1, 1); lua_rawgeti(L, -2, 2);
        if (lua_type(L, -2) != LUA_TNUMBER || lua_type(L, -1) != LUA_TNUMBER)
            luaL_error(L, "%s: option 'band' must be {nmin, nmax} in cycle/m (numbers)", fn);
        s.nmin = lua_tonumber(L, -2); s.nmax = lua_tonumber(L, -1);
        lua_pop(L, 2);
    }
    lua_pop(L, 1);
    if (vrsh_optfield(L, 1, "ammon") != LUA_TNIL) {
        int a = lua_gettop(L);
        if (!lua_istable(L, a)) luaL_error(L, "%s: option 'ammon' must be a table {Omega_p=, a=, w=, p=}", fn);
        vrsh_checkopts(L, a, "road.iso8608: ammon", amnames, VRSH_OPTS_ONE);
        s.am_Op = vrsh_optnum(L, a, fn, "Omega_p", s.am_Op, 0.0, 1, 1e6, "");
        s.am_a = vrsh_optnum(L, a, fn, "a", s.am_a, -10.0, 0, 10.0, "");
        s.am_w = vrsh_optnum(L, a, fn, "w", s.am_w, 0.0, 1, 20.0, "");
        s.am_p = vrsh_optnum(L, a, fn, "p", s.am_p, 0.0, 1, 20.0, "");
        if (s.tracks != ISO_AMMON) luaL_error(L, "%s: option 'ammon' needs tracks = 'ammon'", fn);
    }
    lua_pop(L, 1);
    if (coh_fn) {
        /* a user coherence model: its squared coherence at every frequency
         * of the band, evaluated here (Lua) so the core never calls back */
        size_t n, N, i0, K;
        double dn;
        iso8608_bins(&s, &n, &N, &dn, &i0, &K);
        double *tab = lua_newuserdatauv(L, (K ? K : 1) * sizeof(double), 0);
        for (size_t k = 0; k < K; k++) {
            double nk = (double)(i0 + k) * dn;
            lua_pushvalue(L, coh_fn);
            lua_pushnumber(L, nk);
            lua_call(L, 1, 1);
            int isnum;
            double c = lua_tonumberx(L, -1, &isnum);
            if (!isnum || !(c >= 0.0 && c <= 1.0))
                luaL_error(L, "%s: the 'tracks' function must return a squared coherence in [0, 1] (got %s at n = %s cycle/m)",
                           fn, isnum ? vrsh_fmtnum(b1, sizeof b1, c) : luaL_typename(L, -1), vrsh_fmtnum(err, 32, nk));
            tab[k] = c;
            lua_pop(L, 1);
        }
        s.tracks = ISO_TABLE; s.coh2_tab = tab; s.coh2_n = K;
    }
    LRoad *u = newroad(L);
    u->r = iso8608_generate(&s, err, sizeof err);
    if (!u->r) luaL_error(L, "%s: %s", fn, err);
    return 1;
}

static int road_l_bump(lua_State *L)
{
    static const char *const names[] = { "height", "length", "at", "side", "shape", "dx", "total", NULL };
    static const char *const sides[] = { "left", "right", "both", NULL };
    static const char *const shapes[] = { "cosine", "step", "ramp", NULL };
    const char *fn = "road.bump";
    char err[200];
    vrsh_checkopts(L, 1, fn, names, VRSH_OPTS_ONE);
    vrsh_optfield(L, 1, "height");
    if (lua_isnil(L, -1)) luaL_error(L, "%s: option 'height' (m, negative for a pothole) is required", fn);
    lua_pop(L, 1);
    double height = vrsh_optnum(L, 1, fn, "height", 0.0, -10.0, 0, 10.0, " m");
    double length = vrsh_optnum(L, 1, fn, "length", 0.5, 0.0, 1, 1e5, " m");
    double at = vrsh_optnum(L, 1, fn, "at", 10.0, 0.0, 0, 1e7, " m");
    double dx = vrsh_optnum(L, 1, fn, "dx", 0.05, 0.0, 1, 10.0, " m");
    double total = vrsh_optnum(L, 1, fn, "total", at + length + 20.0, 0.0, 1, 1e7, " m");
    int side = vrsh_optchoice(L, 1, fn, "side", "both", sides);
    int shape = vrsh_optchoice(L, 1, fn, "shape", "cosine", shapes);
    LRoad *u = newroad(L);
    u->r = road_bump(height, length, at, side == 2 ? 3 : 1 << side, shape, dx, total, err, sizeof err);
    if (!u->r) luaL_error(L, "%s: %s", fn, err);
    return 1;
}

/* ---- methods ---------------------------------------------------------- */

static int m_slice(lua_State *L)
{
    const char *fn = "road:slice";
    Road *r = vrsh_checkroad(L, 1);
    double len = road_length(r);
    double x0 = luaL_checknumber(L, 2), x1 = luaL_optnumber(L, 3, len);
    char b1[32], b2[32], b3[32], err[160];
    if (!(x0 >= 0.0) || !(x1 <= len * (1 + 1e-12)) || !(x1 - x0 >= r->dx * (1 - 1e-9)))
        luaL_error(L, "%s: need 0 <= x0 < x1 <= %s m with x1 - x0 >= dx (got %s, %s)", fn,
                   vrsh_fmtnum(b1, sizeof b1, len), vrsh_fmtnum(b2, sizeof b2, x0), vrsh_fmtnum(b3, sizeof b3, x1));
    size_t i0 = (size_t)ceil(x0 / r->dx - 1e-9), i1 = (size_t)floor(x1 / r->dx + 1e-9);
    if (i1 >= r->n) i1 = r->n - 1;
    LRoad *u = newroad(L);
    u->r = road_slice(r, i0, i1, err, sizeof err);
    if (!u->r) luaL_error(L, "%s: %s", fn, err);
    return 1;
}

static int m_samples(lua_State *L)
{
    Road *r = vrsh_checkroad(L, 1);
    lua_createtable(L, (int)r->n, 0);
    for (size_t i = 0; i < r->n; i++) { lua_pushnumber(L, (double)i * r->dx); lua_rawseti(L, -2, (lua_Integer)i + 1); }
    vrsh_pusharray(L, r->h[0], r->n);
    vrsh_pusharray(L, r->h[1], r->n);
    return 3;
}

static int m_info(lua_State *L)
{
    Road *r = vrsh_checkroad(L, 1);
    lua_createtable(L, 0, 6);
    vrsh_setnum(L, "length", road_length(r)); vrsh_setnum(L, "dx", r->dx);
    lua_pushinteger(L, (lua_Integer)r->n); lua_setfield(L, -2, "n");
    if (r->cls[0]) { lua_pushstring(L, r->cls); lua_setfield(L, -2, "class"); }
    if (!isnan(r->Gd0)) { vrsh_setnum(L, "Gd0", r->Gd0); vrsh_setnum(L, "w", r->w); }
    lua_pushstring(L, r->origin); lua_setfield(L, -2, "origin");
    if (r->missing) { lua_pushinteger(L, (lua_Integer)r->missing); lua_setfield(L, -2, "missing"); }
    if (!isnan(r->v[0])) {
        lua_createtable(L, 0, 2);
        vrsh_setnum(L, "left", r->v[0]); vrsh_setnum(L, "right", r->v[1]);
        lua_setfield(L, -2, "v");
    }
    return 1;
}

static int m_length(lua_State *L)
{
    lua_pushnumber(L, road_length(vrsh_checkroad(L, 1)));
    return 1;
}

static int m_eval(lua_State *L)
{
    Road *r = vrsh_checkroad(L, 1);
    double x = luaL_checknumber(L, 2), h[2], s[2];
    luaL_argcheck(L, !isnan(x), 2, "x must be a position in metres, not nan");
    road_eval(r, ROAD_LEFT, x, &h[0], &s[0]);
    road_eval(r, ROAD_RIGHT, x, &h[1], &s[1]);
    lua_pushnumber(L, h[0]); lua_pushnumber(L, h[1]);
    lua_pushnumber(L, s[0]); lua_pushnumber(L, s[1]);
    return 4;
}

static int mm_add(lua_State *L)
{
    Road *a = vrsh_checkroad(L, 1), *b = vrsh_checkroad(L, 2);
    char err[160];
    LRoad *u = newroad(L);
    u->r = road_add(a, b, err, sizeof err);
    if (!u->r) luaL_error(L, "road + road: %s", err);
    return 1;
}

static int mm_len(lua_State *L)
{
    lua_pushinteger(L, (lua_Integer)vrsh_checkroad(L, 1)->n);
    return 1;
}

static int mm_gc(lua_State *L)
{
    LRoad *u = luaL_checkudata(L, 1, ROAD_MT);
    /* held: called by hand (getmetatable(r).__gc(r)) while worker threads
     * read the road; the collector's own call comes once nothing refers to
     * it, and so after the batch has let go */
    if (u->held > 0) return 0;
    road_free(u->r);
    u->r = NULL;
    return 0;
}

static int mm_tostring(lua_State *L)
{
    LRoad *u = luaL_checkudata(L, 1, ROAD_MT);
    if (!u->r) { lua_pushstring(L, "road (freed)"); return 1; }
    Road *r = u->r;
    char buf[400], cls[64] = "", iri[80] = "", more[96] = "";
    TrackStats st[2];
    double v[2];
    road_stats(r, st);
    if (r->cls[0]) snprintf(cls, sizeof cls, ", class %s (Gd0 %.4g m^3, w %.3g)", r->cls, r->Gd0, r->w);
    if (road_iri(r, v, buf, sizeof buf) == 0) snprintf(iri, sizeof iri, ", IRI %.3g/%.3g m/km", v[0], v[1]);
    if (!isnan(r->v[0])) snprintf(more, sizeof more, " (v %.4g/%.4g m)", r->v[0], r->v[1]);
    if (r->missing) snprintf(more + strlen(more), sizeof more - strlen(more), ", %zu missing sample%s", r->missing, r->missing == 1 ? "" : "s");
    snprintf(buf, sizeof buf, "road: %.6g m, dx %.4g m%s, RMS %.3g/%.3g mm%s%s%s%s", road_length(r), r->dx, cls,
             1e3 * st[0].rms, 1e3 * st[1].rms, iri, r->origin[0] ? ", " : "", r->origin, more);
    lua_pushstring(L, buf);
    return 1;
}

static const luaL_Reg funcs[] = {
    { "iso8608", road_l_iso8608 },
    { "flat", road_l_flat },
    { "profile", road_l_profile },
    { "bump", road_l_bump },
    { "load", vrsh_road_load },
    { NULL, NULL }
};

static const luaL_Reg meth[] = {
    { "length", m_length },
    { "eval", m_eval },
    { "samples", m_samples },
    { "info", m_info },
    { "save", vrsh_road_save },
    { "slice", m_slice },
    { NULL, NULL }
};

static const luaL_Reg metameth[] = {
    { "__index", NULL },
    { "__gc", mm_gc },
    { "__add", mm_add },
    { "__len", mm_len },
    /* no __close: `local r <close> = job.road` in a batch's progress
     * callback would free the road under the worker threads reading it */
    { "__tostring", mm_tostring },
    { NULL, NULL }
};

static void createmeta(lua_State *L)
{
    luaL_newmetatable(L, ROAD_MT);
    luaL_setfuncs(L, metameth, 0);
    lua_newtable(L);
    luaL_setfuncs(L, meth, 0);
    luaL_setfuncs(L, vrsh_road_analysis, 0);
    lua_setfield(L, -2, "__index");
    lua_pop(L, 1);
}

int vrsh_open_road(lua_State *L)
{
    gsl_set_error_handler_off();   /* statuses are checked; never abort */
    createmeta(L);
    luaL_newlib(L, funcs);
    lua_setglobal(L, "road");
    return 0;
}
