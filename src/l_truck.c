/* l_truck.c — the Lua binding of trucks: global `truck` (truck.new,
 * truck.build, truck.parameters) and the `vrsh.truck` userdata.  A truck is
 * one of three kinds, all with a compiled Vehicle (vehicle.c) that simulate
 * runs: the paper's truck (its C parameter table, truck.c), a library
 * vehicle (named parameters and a description in lua/vehicles/NAME.lua,
 * evaluated by lua/vehicles.lua), or a vehicle built from a description.
 * Changing a parameter compiles a new Vehicle and swaps it in, so copies,
 * results and batch jobs that share the old one never see a change.
 * Thin: the checks and the physics are in vehicle.c, statics.c, truck.c. */
#include "vrsh.h"
#include "truck.h"
#include "vehicle.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TRUCK_MT "vrsh.truck"

enum { KIND_PAPER, KIND_LIBRARY, KIND_BUILT };

typedef struct LTruck {
    Vehicle *veh;       /* never NULL once pushed */
    int kind;
    Truck p;            /* KIND_PAPER: the parameters */
} LTruck;
/* user value 1 of a library truck: { lib = name, values = {NAME = v} } */

static LTruck *checktruck(lua_State *L, int idx)
{
    return luaL_checkudata(L, idx, TRUCK_MT);
}

const Vehicle *vrsh_checkvehicle(lua_State *L, int idx)
{
    return checktruck(L, idx)->veh;
}

Vehicle *vrsh_checkvehicle_ref(lua_State *L, int idx)
{
    return vehicle_ref(checktruck(L, idx)->veh);
}

static LTruck *newtruck(lua_State *L, int kind)
{
    LTruck *t = lua_newuserdatauv(L, sizeof *t, 1);
    memset(t, 0, sizeof *t);
    t->kind = kind;
    truck_default(&t->p);
    luaL_setmetatable(L, TRUCK_MT);
    return t;
}

/* compile d into t (replacing its vehicle); raises "<fn>: <message>" */
static void compile(lua_State *L, LTruck *t, const VehDesc *d, const char *fn)
{
    char err[300];
    Vehicle *v = vehicle_new(d, err, sizeof err);
    if (!v) luaL_error(L, "%s: %s", fn, err);
    vehicle_unref(t->veh);
    t->veh = v;
}

/* a VehDesc as scratch: a userdata the collector frees, even on error */
static VehDesc *scratch_desc(lua_State *L)
{
    VehDesc *d = lua_newuserdatauv(L, sizeof *d, 0);
    vehdesc_init(d);
    return d;
}

static void compile_paper(lua_State *L, LTruck *t, const char *fn)
{
    VehDesc *d = scratch_desc(L);
    truck_describe(&t->p, d);
    compile(L, t, d, fn);
    lua_pop(L, 1);
}

static const char *const methods[] = { "params", "scale", "static", "distances", "copy", "describe", NULL };

/* ---- the description as a Lua table ------------------------------------ */

static const char *const top_fields[] = { "name", "g", "vmu", "bodies", "links", "tyres", NULL };

/* The fields of a body, a link and a tyre, in the order they are read and
 * listed: read_desc reads them, push_desc writes them back, checkfields
 * names them.  A number that is absent is NaN (DF_NUM: the core's "not
 * given") or 0 (DF_NUM0); push_desc leaves out a NaN. */
enum { DF_STR, DF_NUM, DF_NUM0, DF_TRACK, DF_AXLE };
typedef struct DescField {
    const char *name;
    int type;
    size_t offset;
    size_t size;                                   /* DF_STR: the buffer's */
} DescField;
#define DSTR(T, m) { #m, DF_STR, offsetof(T, m), sizeof ((T *)0)->m }
#define DNUM(T, m) { #m, DF_NUM, offsetof(T, m), 0 }
#define DNUM0(T, m) { #m, DF_NUM0, offsetof(T, m), 0 }
static const DescField body_fields[] = {
    DSTR(VehBody, name), DNUM(VehBody, mass), DNUM(VehBody, Iy), DNUM(VehBody, Ix), DNUM(VehBody, x), { NULL, 0, 0, 0 }
};
static const DescField link_fields[] = {
    DSTR(VehLink, name), DSTR(VehLink, upper), DSTR(VehLink, lower), DNUM(VehLink, x), DNUM(VehLink, y),
    DNUM0(VehLink, k), DNUM0(VehLink, c), DNUM(VehLink, mu), DNUM(VehLink, friction), DNUM(VehLink, vmu),
    DNUM0(VehLink, kbs), DNUM(VehLink, fd), { NULL, 0, 0, 0 }
};
static const DescField tyre_fields[] = {
    DSTR(VehTyre, name), DSTR(VehTyre, body), DNUM(VehTyre, x), DNUM(VehTyre, y), DNUM(VehTyre, k),
    DNUM0(VehTyre, c), DNUM0(VehTyre, footprint), { "track", DF_TRACK, offsetof(VehTyre, track), 0 },
    { "axle", DF_AXLE, offsetof(VehTyre, axle), 0 }, { NULL, 0, 0, 0 }
};
#undef DSTR
#undef DNUM
#undef DNUM0

/* the description's lists: key, fields, element size, most elements, and
 * where in a VehDesc the array and its count are */
enum { PART_BODY, PART_LINK, PART_TYRE, NPART };
static const struct DescPart {
    const char *key;
    const DescField *fields;
    size_t size;
    int max;
    size_t array, count;
} parts[NPART] = {
    { "bodies", body_fields, sizeof(VehBody), VEH_MAXBODY, offsetof(VehDesc, body), offsetof(VehDesc, nbody) },
    { "links", link_fields, sizeof(VehLink), VEH_MAXLINK, offsetof(VehDesc, link), offsetof(VehDesc, nlink) },
    { "tyres", tyre_fields, sizeof(VehTyre), VEH_MAXTYRE, offsetof(VehDesc, tyre), offsetof(VehDesc, ntyre) },
};

/* every key of the table at idx is one of names, records stride bytes apart
 * whose first member is the name, the last one's NULL; w says where
 * ("bodies[2]") */
static void checkfields(lua_State *L, int idx, const char *fn, const char *w, const void *names, size_t stride)
{
    int n = 0;
#define NAME(i) (*(const char *const *)((const char *)names + (size_t)(i) * stride))
    while (NAME(n)) n++;
    lua_pushnil(L);
    while (lua_next(L, idx)) {
        lua_pop(L, 1);
        if (lua_type(L, -1) != LUA_TSTRING)
            luaL_error(L, "%s: %s: field names must be strings (got %s)", fn, w, luaL_typename(L, -1));
        const char *k = lua_tostring(L, -1);
        int ok = 0;
        for (int i = 0; i < n && !ok; i++) ok = strcmp(NAME(i), k) == 0;
        if (!ok) {
            char near[64];
            luaL_Buffer b;
            luaL_buffinit(L, &b);
            for (int i = 0; i < n; i++) { luaL_addstring(&b, i ? " " : ""); luaL_addstring(&b, NAME(i)); }
            luaL_pushresult(&b);
            if (names_closest(k, names, stride, n, 1, near, sizeof near))
                luaL_error(L, "%s: %s: unknown field '%s' (did you mean '%s'?)", fn, w, k, near);
            luaL_error(L, "%s: %s: unknown field '%s' (fields: %s)", fn, w, k, lua_tostring(L, -1));
        }
    }
#undef NAME
}

/* field k of the table at idx as a number; NaN when absent */
static double numfield(lua_State *L, int idx, const char *k, const char *fn, const char *w)
{
    lua_pushstring(L, k);
    int t = lua_rawget(L, idx);
    double v = NAN;
    if (t == LUA_TNUMBER) {
        v = lua_tonumber(L, -1);
        if (isnan(v)) luaL_error(L, "%s: %s: %s must be a finite number (got nan)", fn, w, k);
    } else if (t != LUA_TNIL)
        luaL_error(L, "%s: %s: %s must be a number (got %s)", fn, w, k, luaL_typename(L, -1));
    lua_pop(L, 1);
    return v;
}

static void strfield(lua_State *L, int idx, const char *k, char *dst, size_t len, const char *fn, const char *w)
{
    lua_pushstring(L, k);
    int t = lua_rawget(L, idx);
    if (t == LUA_TSTRING) {
        size_t n;
        const char *s = lua_tolstring(L, -1, &n);
        if (n >= len || strlen(s) != n)
            luaL_error(L, "%s: %s: %s must be a name of at most %d characters", fn, w, k, (int)len - 1);
        memcpy(dst, s, n + 1);
    } else if (t != LUA_TNIL) {
        luaL_error(L, "%s: %s: %s must be a string (got %s)", fn, w, k, luaL_typename(L, -1));
    }
    lua_pop(L, 1);
}

/* the array field k of the table at idx, pushed (nil when absent); its length */
static int arrayfield(lua_State *L, int idx, const char *k, int max, const char *fn)
{
    lua_pushstring(L, k);
    int t = lua_rawget(L, idx);
    if (t == LUA_TNIL) return 0;
    if (t != LUA_TTABLE) luaL_error(L, "%s: %s must be a list of tables (got %s)", fn, k, luaL_typename(L, -1));
    lua_Integer n = (lua_Integer)lua_rawlen(L, -1), count = 0;
    lua_pushnil(L);
    while (lua_next(L, -2)) {
        lua_pop(L, 1);
        if (!lua_isinteger(L, -1) || lua_tointeger(L, -1) < 1 || lua_tointeger(L, -1) > n)
            luaL_error(L, "%s: %s must be a list (1, 2, ...) of tables; it has a key %s", fn, k,
                       lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : luaL_typename(L, -1));
        count++;
    }
    if (count != n) luaL_error(L, "%s: %s must be a list without holes", fn, k);
    if (n > max) luaL_error(L, "%s: %s: at most %d (got %I)", fn, k, max, n);
    return (int)n;
}

/* element i of the array on the top, pushed and checked to be a table; w gets its place */
static int element(lua_State *L, const char *kind, int i, const char *fn, char *w, size_t wlen)
{
    lua_rawgeti(L, -1, i + 1);
    snprintf(w, wlen, "%s[%d]", kind, i + 1);
    if (!lua_istable(L, -1)) luaL_error(L, "%s: %s must be a table (got %s)", fn, w, luaL_typename(L, -1));
    lua_pushliteral(L, "name");
    if (lua_rawget(L, -2) == LUA_TSTRING) {
        size_t n = strlen(w);
        snprintf(w + n, wlen - n, " ('%s')", lua_tostring(L, -1));
    }
    lua_pop(L, 1);
    return lua_gettop(L);
}

/* the fields of one element (the table at e) into el */
static void read_fields(lua_State *L, int e, void *el, const DescField *f, const char *fn, const char *w)
{
    for (; f->name; f++) {
        char *p = (char *)el + f->offset;
        if (f->type == DF_STR) {
            strfield(L, e, f->name, p, f->size, fn, w);
            continue;
        }
        if (f->type == DF_NUM || f->type == DF_NUM0) {
            double v = numfield(L, e, f->name, fn, w);
            *(double *)p = isnan(v) && f->type == DF_NUM0 ? 0.0 : v;
            continue;
        }
        lua_pushstring(L, f->name);
        int ty = lua_rawget(L, e);
        if (ty != LUA_TNIL && f->type == DF_TRACK) {
            const char *s = ty == LUA_TSTRING ? lua_tostring(L, -1) : NULL;
            if (s && strcmp(s, "left") == 0) *(int *)p = 0;
            else if (s && strcmp(s, "right") == 0) *(int *)p = 1;
            else luaL_error(L, "%s: %s: track must be \"left\" or \"right\" (got %s)", fn, w,
                            s ? s : luaL_typename(L, -1));
        } else if (ty != LUA_TNIL) {                 /* DF_AXLE */
            lua_Integer a = lua_isinteger(L, -1) ? lua_tointeger(L, -1) : 0;
            if (ty == LUA_TNUMBER && !lua_isinteger(L, -1)) {
                double x = lua_tonumber(L, -1);
                if (x == floor(x) && x >= 1 && x <= VEH_MAXTYRE) a = (lua_Integer)x;
            }
            if (!(a >= 1 && a <= VEH_MAXTYRE))
                luaL_error(L, "%s: %s: axle must be a whole number in 1 .. %d (got %s)", fn, w, VEH_MAXTYRE,
                           lua_type(L, -1) == LUA_TNUMBER ? lua_tostring(L, -1) : luaL_typename(L, -1));
            *(int *)p = (int)a;
        }
        lua_pop(L, 1);
    }
}

/* read the description table at idx into d (types and field names; the
 * rules are vehicle_new's) */
static void read_desc(lua_State *L, int idx, VehDesc *d, const char *fn)
{
    idx = lua_absindex(L, idx);
    if (!lua_istable(L, idx)) luaL_error(L, "%s: the description must be a table (got %s)", fn, luaL_typename(L, idx));
    checkfields(L, idx, fn, "description", top_fields, sizeof top_fields[0]);
    vehdesc_init(d);
    strfield(L, idx, "name", d->name, sizeof d->name, fn, "description");
    double g = numfield(L, idx, "g", fn, "vehicle"), vmu = numfield(L, idx, "vmu", fn, "vehicle");
    if (!isnan(g)) d->g = g;
    if (!isnan(vmu)) d->vmu = vmu;
    char w[80];
    for (int p = 0; p < NPART; p++) {
        const struct DescPart *dp = &parts[p];
        int *count = (int *)((char *)d + dp->count);
        *count = arrayfield(L, idx, dp->key, dp->max, fn);
        for (int i = 0; i < *count; i++) {
            void *el = (char *)d + dp->array + (size_t)i * dp->size;
            int e = element(L, dp->key, i, fn, w, sizeof w);
            checkfields(L, e, fn, w, dp->fields, sizeof dp->fields[0]);
            if (p == PART_LINK) vehdesc_link_default(el);
            if (p == PART_TYRE) vehdesc_tyre_default(el);
            read_fields(L, e, el, dp->fields, fn, w);
            lua_pop(L, 1);
        }
        lua_pop(L, 1);
    }
}

static void setstr(lua_State *L, const char *k, const char *v)
{
    lua_pushstring(L, v);
    lua_setfield(L, -2, k);
}

/* push d as a plain table (numbers only, tracks and axles resolved) */
static void push_desc(lua_State *L, const VehDesc *d)
{
    lua_createtable(L, 0, 6);
    if (d->name[0]) setstr(L, "name", d->name);
    vrsh_setnum(L, "g", d->g);
    vrsh_setnum(L, "vmu", d->vmu);
    for (int p = 0; p < NPART; p++) {
        const struct DescPart *dp = &parts[p];
        int n = *(const int *)((const char *)d + dp->count);
        lua_createtable(L, n, 0);
        for (int i = 0; i < n; i++) {
            const char *el = (const char *)d + dp->array + (size_t)i * dp->size;
            lua_createtable(L, 0, 12);
            for (const DescField *f = dp->fields; f->name; f++) {
                const char *v = el + f->offset;
                if (f->type == DF_STR) setstr(L, f->name, v);
                else if (f->type == DF_TRACK) setstr(L, f->name, *(const int *)v == 0 ? "left" : "right");
                else if (f->type == DF_AXLE) { lua_pushinteger(L, *(const int *)v); lua_setfield(L, -2, f->name); }
                else if (!isnan(*(const double *)v)) vrsh_setnum(L, f->name, *(const double *)v);
            }
            lua_rawseti(L, -2, i + 1);
        }
        lua_setfield(L, -2, dp->key);
    }
}

/* ---- library vehicles (lua/vehicles.lua) ------------------------------- */

/* call vehicles.<name>(args on the stack top) with nres results; an error
 * becomes "<fn>: <message>" */
static void lib_call(lua_State *L, const char *name, int nargs, int nres, const char *fn)
{
    lua_getglobal(L, "require");
    lua_pushliteral(L, "vrsh.vehicles");
    lua_call(L, 1, 1);
    lua_getfield(L, -1, name);
    lua_remove(L, -2);                            /* stack: args..., f */
    lua_insert(L, -1 - nargs);                    /* stack: f, args... */
    if (lua_pcall(L, nargs, nres, 0) != LUA_OK)
        luaL_error(L, "%s: %s", fn, lua_isstring(L, -1) ? lua_tostring(L, -1) : "error in lua/vehicles.lua");
}

/* push the spec of library truck t (at idx) */
static void lib_spec(lua_State *L, int idx, const char *fn)
{
    lua_getiuservalue(L, idx, 1);
    lua_getfield(L, -1, "lib");
    lua_remove(L, -2);
    lib_call(L, "spec", 1, 1, fn);
}

/* rebuild library truck at idx from the values table on the stack top (popped) */
static void lib_rebuild(lua_State *L, int idx, const char *fn)
{
    idx = lua_absindex(L, idx);
    int values = lua_gettop(L);
    lib_spec(L, idx, fn);
    lua_pushvalue(L, values);
    lib_call(L, "describe", 2, 1, fn);            /* stack: values, desc */
    VehDesc *d = scratch_desc(L);
    read_desc(L, -2, d, fn);
    compile(L, checktruck(L, idx), d, fn);
    lua_pop(L, 2);                                /* stack: values */
    lua_getiuservalue(L, idx, 1);
    lua_insert(L, -2);
    lua_setfield(L, -2, "values");
    lua_pop(L, 1);
}

/* values[name] = v of library truck at idx into the table on the top,
 * checked by vehicles.check_value; raises on an unknown name */
static void lib_setparam(lua_State *L, int idx, int vals, const char *fn, const char *name, int vidx)
{
    vidx = lua_absindex(L, vidx);
    lua_pushstring(L, name);
    if (lua_rawget(L, vals) == LUA_TNIL) {
        lua_pop(L, 1);
        lib_spec(L, idx, fn);
        lua_pushstring(L, name);
        lib_call(L, "unknown", 2, 1, fn);
        luaL_error(L, "%s: %s", fn, lua_tostring(L, -1));
    }
    lua_pop(L, 1);
    if (lua_type(L, vidx) != LUA_TNUMBER)
        luaL_error(L, "%s: parameter '%s' must be a number (got %s)", fn, name, luaL_typename(L, vidx));
    lib_spec(L, idx, fn);
    lua_pushstring(L, name);
    lua_pushvalue(L, vidx);
    lib_call(L, "check_value", 3, 1, fn);
    if (!lua_isnil(L, -1)) luaL_error(L, "%s: parameter '%s' %s", fn, name, lua_tostring(L, -1));
    lua_pop(L, 1);
    lua_pushstring(L, name);
    lua_pushvalue(L, vidx);
    lua_rawset(L, vals);
}

/* copy of the values table of library truck at idx, pushed */
static void lib_values_copy(lua_State *L, int idx)
{
    lua_getiuservalue(L, idx, 1);
    lua_getfield(L, -1, "values");
    lua_newtable(L);                              /* stack: uv, values, copy */
    lua_pushnil(L);
    while (lua_next(L, -3)) {
        lua_pushvalue(L, -2);
        lua_insert(L, -2);
        lua_rawset(L, -4);
    }
    lua_remove(L, -2);
    lua_remove(L, -2);
}

/* ---- the paper truck's parameters --------------------------------------- */

/* raise "<fn>: unknown parameter 'x' (did you mean a, b?)" */
static int unknown_param(lua_State *L, const char *fn, const char *what, const char *name)
{
    char near[160];
    if (names_closest(name, truck_params, sizeof(TruckParam), truck_nparams, 3, near, sizeof near) == 0)
        names_closest(name, methods, sizeof methods[0], 6, 3, near, sizeof near);
    if (near[0])
        return luaL_error(L, "%s: unknown %s '%s' (did you mean %s?)", fn, what, name, near);
    return luaL_error(L, "%s: unknown %s '%s' (see t:params() for the names)", fn, what, name);
}

/* l5 is derived: a value is accepted only when it is what l2, l9, l10
 * give (so that truck.new(t:params()) works) */
static void checkl5(lua_State *L, const Truck *t, const char *fn, double l5)
{
    if (!(fabs(l5 - truck_l5(t)) <= 1e-9)) {
        char buf[80];
        snprintf(buf, sizeof buf, "%g; l9 - (l2 - l10) = %g", l5, truck_l5(t));
        luaL_error(L, "%s: 'l5' is derived (l9 - (l2 - l10)), not settable; change l2, l9 or l10 (got %s)",
                   fn, buf);
    }
}

/* set parameter `name` of t from the value at idx, checking it; the static
 * loads are checked by the caller (after a whole table of changes) */
static void setparam(lua_State *L, Truck *t, const char *fn, const char *name, int idx)
{
    int i = truck_param_index(name);
    if (i < 0 && strcmp(name, "l5") != 0) unknown_param(L, fn, "parameter", name);
    if (lua_type(L, idx) != LUA_TNUMBER)
        luaL_error(L, "%s: parameter '%s' must be a number (got %s)", fn, name, luaL_typename(L, idx));
    double v = lua_tonumber(L, idx);
    char msg[120];
    if (i < 0) return;                                    /* l5: checked by the caller */
    if (truck_check_value(i, v, msg, sizeof msg) != 0)
        luaL_error(L, "%s: parameter '%s' %s", fn, name, msg);
    *truck_param_ptr(t, i) = v;
}

static void checkstatic(lua_State *L, const Truck *t, const char *fn)
{
    TruckStatic s;
    char msg[200];
    if (truck_static(t, &s, msg, sizeof msg) != 0) luaL_error(L, "%s: %s", fn, msg);
}

/* ---- truck.new, truck.build, truck.parameters --------------------------- */

static int new_paper(lua_State *L, int over)
{
    LTruck *t = newtruck(L, KIND_PAPER);
    int ti = lua_gettop(L);
    if (over) {
        lua_pushnil(L);
        while (lua_next(L, over)) {                       /* stack: ..., key, value */
            if (lua_type(L, -2) != LUA_TSTRING)
                return luaL_error(L, "truck.new: parameter names must be strings (got %s)", luaL_typename(L, -2));
            setparam(L, &t->p, "truck.new", lua_tostring(L, -2), lua_gettop(L));
            lua_pop(L, 1);
        }
        if (lua_getfield(L, over, "l5") != LUA_TNIL) checkl5(L, &t->p, "truck.new", lua_tonumber(L, -1));
        lua_pop(L, 1);
        checkstatic(L, &t->p, "truck.new");
    }
    compile_paper(L, t, "truck.new");
    lua_settop(L, ti);
    return 1;
}

static int new_library(lua_State *L, int nidx, int over)
{
    const char *fn = "truck.new";
    lua_pushvalue(L, nidx);
    lib_call(L, "spec", 1, 1, fn);                        /* stack: ..., spec */
    if (lua_getfield(L, -1, "builtin") == LUA_TBOOLEAN && lua_toboolean(L, -1)) {
        lua_pop(L, 2);
        return new_paper(L, over);
    }
    lua_pop(L, 1);
    lua_pushvalue(L, -1);
    lib_call(L, "defaults", 1, 1, fn);                    /* stack: ..., spec, values */
    int vals = lua_gettop(L);
    newtruck(L, KIND_LIBRARY);                            /* stack: ..., spec, values, t */
    int ti = lua_gettop(L);
    lua_createtable(L, 0, 2);
    lua_pushvalue(L, nidx);
    lua_setfield(L, -2, "lib");
    lua_pushvalue(L, vals);
    lua_setfield(L, -2, "values");
    lua_setiuservalue(L, ti, 1);
    if (over) {
        lua_pushnil(L);
        while (lua_next(L, over)) {
            if (lua_type(L, -2) != LUA_TSTRING)
                return luaL_error(L, "truck.new: parameter names must be strings (got %s)", luaL_typename(L, -2));
            lib_setparam(L, ti, vals, fn, lua_tostring(L, -2), -1);
            lua_pop(L, 1);
        }
    }
    lua_pushvalue(L, vals);
    lib_rebuild(L, ti, fn);
    lua_settop(L, ti);
    return 1;
}

/* truck.new([overrides]) or truck.new(name [, overrides]) */
static int truck_l_new(lua_State *L)
{
    if (lua_type(L, 1) == LUA_TSTRING) {
        int over = 0;
        if (!lua_isnoneornil(L, 2)) {
            if (!lua_istable(L, 2))
                return luaL_error(L, "truck.new: argument 2 must be a table of parameters (got %s)",
                                  luaL_typename(L, 2));
            over = 2;
        }
        return new_library(L, 1, over);
    }
    int has = !lua_isnoneornil(L, 1);
    if (has) luaL_checktype(L, 1, LUA_TTABLE);   /* or a vehicle name (above) */
    return new_paper(L, has ? 1 : 0);
}

/* truck.build(desc) */
static int truck_l_build(lua_State *L)
{
    if (!lua_istable(L, 1))
        return luaL_error(L, "truck.build: the description must be a table (got %s)", luaL_typename(L, 1));
    lua_settop(L, 1);
    VehDesc *d = scratch_desc(L);
    read_desc(L, 1, d, "truck.build");
    LTruck *t = newtruck(L, KIND_BUILT);
    compile(L, t, d, "truck.build");
    return 1;
}

/* truck.parameters() -> { {name=, value=, unit=, meaning=, source=}, ... } (paper defaults) */
static int truck_l_parameters(lua_State *L)
{
    lua_createtable(L, truck_nparams, 0);
    for (int i = 0; i < truck_nparams; i++) {
        const TruckParam *p = &truck_params[i];
        lua_createtable(L, 0, 5);
        lua_pushstring(L, p->name); lua_setfield(L, -2, "name");
        lua_pushnumber(L, p->value); lua_setfield(L, -2, "value");
        lua_pushstring(L, p->unit); lua_setfield(L, -2, "unit");
        lua_pushstring(L, p->meaning); lua_setfield(L, -2, "meaning");
        lua_pushstring(L, p->source); lua_setfield(L, -2, "source");
        lua_rawseti(L, -2, i + 1);
    }
    return 1;
}

/* truck.library() -> { {name=, axles=, description=}, ... } (lua/vehicles.lua) */
static int truck_l_library(lua_State *L)
{
    lib_call(L, "library", 0, 1, "truck.library");
    return 1;
}

/* ---- methods ------------------------------------------------------------- */

/* t:params() -> { name = value, ... } */
static int t_params(lua_State *L)
{
    LTruck *t = checktruck(L, 1);
    if (t->kind == KIND_LIBRARY) { lib_values_copy(L, 1); return 1; }
    if (t->kind == KIND_BUILT) { lua_newtable(L); return 1; }
    lua_createtable(L, 0, truck_nparams + 1);
    for (int i = 0; i < truck_nparams; i++) {
        lua_pushnumber(L, truck_param_get(&t->p, i));
        lua_setfield(L, -2, truck_params[i].name);
    }
    lua_pushnumber(L, truck_l5(&t->p));
    lua_setfield(L, -2, "l5");
    return 1;
}

/* generic families of a built vehicle */
static const char *const built_families[] = { "KT", "CT", "K", "C", "Kbs", "mu", "fd", "M", NULL };

static int scale_built(VehDesc *d, const char *fam, double f)
{
    int k;
    for (k = 0; built_families[k] && strcmp(built_families[k], fam) != 0; k++) {}
    if (!built_families[k]) return -1;
    for (int i = 0; i < d->ntyre; i++) {
        if (k == 0) d->tyre[i].k *= f;
        if (k == 1) d->tyre[i].c *= f;
    }
    for (int i = 0; i < d->nlink; i++) {
        VehLink *l = &d->link[i];
        if (k == 2) l->k *= f;
        if (k == 3) l->c *= f;
        if (k == 4) l->kbs *= f;
        if (k == 5) { l->mu *= f; l->friction *= f; }     /* NaN stays NaN: not given */
        if (k == 6) l->fd *= f;
    }
    for (int i = 0; i < d->nbody && k == 7; i++) {
        d->body[i].mass *= f; d->body[i].Iy *= f; d->body[i].Ix *= f;
    }
    return 0;
}

/* the next entry of t:scale's factor table (argument 2; the key of the last
 * one on the stack top): its family name, with its factor in *f and the
 * key and value left on the stack; NULL after the last */
static const char *next_factor(lua_State *L, double *f)
{
    if (!lua_next(L, 2)) return NULL;
    if (lua_type(L, -2) != LUA_TSTRING)
        luaL_error(L, "truck:scale: family names must be strings (got %s)", luaL_typename(L, -2));
    const char *name = lua_tostring(L, -2);
    if (lua_type(L, -1) != LUA_TNUMBER)
        luaL_error(L, "truck:scale: factor '%s' must be a number (got %s)", name, luaL_typename(L, -1));
    *f = lua_tonumber(L, -1);
    if (!(*f >= 0.0) || *f > 1e300) {
        char buf[32];
        luaL_error(L, "truck:scale: factor '%s' must be a finite number >= 0 (got %s)", name,
                   vrsh_fmtnum(buf, sizeof buf, *f));
    }
    return name;
}

/* t:scale{family = factor, ...} -> new truck */
static int t_scale(lua_State *L)
{
    LTruck *src = checktruck(L, 1);
    luaL_checktype(L, 2, LUA_TTABLE);
    LTruck *t = newtruck(L, src->kind);                   /* stack: t, factors, new */
    int ti = lua_gettop(L);
    double f;
    t->p = src->p;
    if (src->kind == KIND_LIBRARY) {
        lua_getiuservalue(L, 1, 1);
        lua_getfield(L, -1, "lib");
        lib_values_copy(L, 1);                            /* stack: ..., uv, lib, values */
        int vals = lua_gettop(L);
        lua_createtable(L, 0, 2);
        lua_pushvalue(L, vals - 1); lua_setfield(L, -2, "lib");
        lua_pushvalue(L, vals); lua_setfield(L, -2, "values");
        lua_setiuservalue(L, ti, 1);
        lua_pushnil(L);
        for (const char *name; (name = next_factor(L, &f)) != NULL;) {
            lib_spec(L, 1, "truck:scale");
            lua_pushvalue(L, vals);
            lua_pushstring(L, name);
            lua_pushnumber(L, f);
            lib_call(L, "scale", 4, 1, "truck:scale");    /* returns nil or an error message */
            if (!lua_isnil(L, -1)) return luaL_error(L, "truck:scale: %s", lua_tostring(L, -1));
            lua_pop(L, 2);
        }
        lua_pushvalue(L, vals);
        lib_rebuild(L, ti, "truck:scale");
        lua_settop(L, ti);
        return 1;
    }
    if (src->kind == KIND_BUILT) {
        VehDesc *d = scratch_desc(L);
        *d = src->veh->desc;
        lua_pushnil(L);
        for (const char *name; (name = next_factor(L, &f)) != NULL;) {
            if (scale_built(d, name, f) != 0) {
                const char *near = vrsh_closest(name, built_families);
                if (near) return luaL_error(L, "truck:scale: unknown family '%s' (did you mean '%s'?)", name, near);
                return luaL_error(L, "truck:scale: unknown family '%s' (families of a built vehicle: KT CT K C "
                                  "Kbs mu fd M)", name);
            }
            lua_pop(L, 1);
        }
        compile(L, t, d, "truck:scale");
        lua_settop(L, ti);
        return 1;
    }
    lua_pushnil(L);
    for (const char *name; (name = next_factor(L, &f)) != NULL;) {
        if (truck_scale(&t->p, name, f) != 0) {
            char near[160];
            if (names_closest(name, truck_families, sizeof truck_families[0], truck_nfamilies, 3, near, sizeof near) ||
                names_closest(name, truck_params, sizeof(TruckParam), truck_nparams, 3, near, sizeof near))
                return luaL_error(L, "truck:scale: unknown family '%s' (did you mean %s?)", name, near);
            return luaL_error(L, "truck:scale: unknown family '%s' (families: KT CT K C Kbs mu fd M m, "
                              "or a parameter name)", name);
        }
        lua_pop(L, 1);
    }
    char msg[200];
    if (truck_validate(&t->p, msg, sizeof msg) != 0) return luaL_error(L, "truck:scale: %s", msg);
    compile_paper(L, t, "truck:scale");
    return 1;
}

/* t:static() -> { tyres = {{name, axle, force}}, links = {{name, force}}, wheels, axles, total }
 * (the paper's truck also suspension = {S1, S2, S3} and kingpin) */
static int t_static(lua_State *L)
{
    LTruck *t = checktruck(L, 1);
    const Vehicle *v = t->veh;
    lua_createtable(L, 0, 7);
    vrsh_pusharray(L, v->tFS, (size_t)v->ntyre); lua_setfield(L, -2, "wheels");
    vrsh_pusharray(L, v->axle_FS, (size_t)v->naxle); lua_setfield(L, -2, "axles");
    double total = 0.0;
    for (int i = 0; i < v->ntyre; i++) total += v->tFS[i];
    vrsh_setnum(L, "total", total);
    lua_createtable(L, v->ntyre, 0);
    for (int i = 0; i < v->ntyre; i++) {
        lua_createtable(L, 0, 3);
        setstr(L, "name", v->desc.tyre[i].name);
        lua_pushinteger(L, v->taxle[i] + 1); lua_setfield(L, -2, "axle");
        vrsh_setnum(L, "force", v->tFS[i]);
        lua_rawseti(L, -2, i + 1);
    }
    lua_setfield(L, -2, "tyres");
    lua_createtable(L, v->nlink, 0);
    for (int i = 0; i < v->nlink; i++) {
        lua_createtable(L, 0, 2);
        setstr(L, "name", v->desc.link[i].name);
        vrsh_setnum(L, "force", v->S[i]);
        lua_rawseti(L, -2, i + 1);
    }
    lua_setfield(L, -2, "links");
    if (t->kind == KIND_PAPER) {
        TruckStatic s;
        char msg[200];
        if (truck_static(&t->p, &s, msg, sizeof msg) != 0) return luaL_error(L, "truck:static: %s", msg);
        vrsh_pusharray(L, s.S, (size_t)3); lua_setfield(L, -2, "suspension");
        vrsh_setnum(L, "kingpin", s.Pk);
    }
    return 1;
}

/* t:distances() -> per axle, the distance of its front-most tyre behind the front-most tyre (m) */
static int t_distances(lua_State *L)
{
    const Vehicle *v = checktruck(L, 1)->veh;
    double d[VEH_MAXTYRE];
    for (int a = 0; a < v->naxle; a++) d[a] = INFINITY;
    for (int i = 0; i < v->ntyre; i++) d[v->taxle[i]] = fmin(d[v->taxle[i]], v->toff[i]);
    vrsh_pusharray(L, d, (size_t)v->naxle);
    return 1;
}

static void copy_into(lua_State *L, int src_idx)
{
    src_idx = lua_absindex(L, src_idx);
    LTruck *src = checktruck(L, src_idx);
    LTruck *t = newtruck(L, src->kind);
    t->p = src->p;
    t->veh = vehicle_ref(src->veh);
    if (src->kind == KIND_LIBRARY) {
        lua_createtable(L, 0, 2);
        lua_getiuservalue(L, src_idx, 1);
        lua_getfield(L, -1, "lib");
        lua_setfield(L, -3, "lib");
        lua_pop(L, 1);
        lib_values_copy(L, src_idx);
        lua_setfield(L, -2, "values");
        lua_setiuservalue(L, -2, 1);
    }
}

void vrsh_pushtruck(lua_State *L, int idx)
{
    copy_into(L, idx);
}

static int t_copy(lua_State *L)
{
    checktruck(L, 1);
    copy_into(L, 1);
    return 1;
}

static int t_describe(lua_State *L)
{
    push_desc(L, &checktruck(L, 1)->veh->desc);
    return 1;
}

static const luaL_Reg meth[] = {
    { "params", t_params }, { "scale", t_scale }, { "static", t_static },
    { "distances", t_distances }, { "copy", t_copy }, { "describe", t_describe }, { NULL, NULL }
};

/* a method another binding added to the metatable's __methods: pushed, 1 */
static int other_method(lua_State *L, const char *k)
{
    luaL_getmetatable(L, TRUCK_MT);
    if (lua_getfield(L, -1, "__methods") != LUA_TTABLE) { lua_pop(L, 2); return 0; }
    if (lua_getfield(L, -1, k) == LUA_TFUNCTION) {        /* stack: mt, methods, f */
        lua_replace(L, -3);
        lua_pop(L, 1);
        return 1;
    }
    lua_pop(L, 3);
    return 0;
}

/* t.name: a method, a parameter, or l5 */
static int t_index(lua_State *L)
{
    LTruck *t = checktruck(L, 1);
    const char *k = luaL_checkstring(L, 2);
    for (const luaL_Reg *m = meth; m->name; m++)
        if (strcmp(m->name, k) == 0) { lua_pushcfunction(L, m->func); return 1; }
    if (other_method(L, k)) return 1;                     /* t:modes, t:frf (l_linear.c) */
    if (t->kind == KIND_LIBRARY) {
        lua_getiuservalue(L, 1, 1);
        lua_getfield(L, -1, "values");
        lua_pushvalue(L, 2);
        if (lua_rawget(L, -2) == LUA_TNUMBER) return 1;
        lib_spec(L, 1, "truck");
        lua_pushvalue(L, 2);
        lib_call(L, "unknown", 2, 1, "truck");
        return luaL_error(L, "truck: %s", lua_tostring(L, -1));
    }
    if (t->kind == KIND_BUILT) {
        const char *near = vrsh_closest(k, methods);
        if (near) return luaL_error(L, "truck: unknown method '%s' (did you mean '%s'?)", k, near);
        return luaL_error(L, "truck: unknown field '%s' (a built vehicle has no named parameters; "
                          "see t:describe())", k);
    }
    int i = truck_param_index(k);
    if (i >= 0) { lua_pushnumber(L, truck_param_get(&t->p, i)); return 1; }
    if (strcmp(k, "l5") == 0) { lua_pushnumber(L, truck_l5(&t->p)); return 1; }
    return unknown_param(L, "truck", "parameter or method", k);
}

/* t.name = value: checked, and the static loads must stay possible */
static int t_newindex(lua_State *L)
{
    LTruck *t = checktruck(L, 1);
    const char *k = luaL_checkstring(L, 2);
    for (const luaL_Reg *m = meth; m->name; m++)
        if (strcmp(m->name, k) == 0) return luaL_error(L, "truck: '%s' is a method, not a parameter", k);
    if (other_method(L, k)) return luaL_error(L, "truck: '%s' is a method, not a parameter", k);
    if (t->kind == KIND_LIBRARY) {
        lib_values_copy(L, 1);
        int vals = lua_gettop(L);
        lib_setparam(L, 1, vals, "truck", k, 3);
        lib_rebuild(L, 1, "truck");
        return 0;
    }
    if (t->kind == KIND_BUILT)
        return luaL_error(L, "truck: a built vehicle has no named parameters (tried to set '%s'); "
                          "change its description and build it again: d = t:describe(); ...; truck.build(d)", k);
    Truck trial = t->p;
    setparam(L, &trial, "truck", k, 3);
    if (strcmp(k, "l5") == 0) checkl5(L, &trial, "truck", lua_tonumber(L, 3));
    checkstatic(L, &trial, "truck");
    Truck old = t->p;
    t->p = trial;
    VehDesc *d = scratch_desc(L);
    truck_describe(&t->p, d);
    char err[300];
    Vehicle *v = vehicle_new(d, err, sizeof err);
    if (!v) { t->p = old; return luaL_error(L, "truck: %s", err); }
    vehicle_unref(t->veh);
    t->veh = v;
    return 0;
}

static int t_tostring(lua_State *L)
{
    LTruck *t = checktruck(L, 1);
    const Vehicle *v = t->veh;
    char buf[600];
    double tonne = v->desc.g * 1000.0;
    if (t->kind == KIND_PAPER) {
        const Truck *p = &t->p;
        TruckStatic s;
        char msg[200];
        if (truck_static(p, &s, msg, sizeof msg) != 0) { lua_pushfstring(L, "truck (%s)", msg); return 1; }
        Truck d;
        truck_default(&d);
        int changed = 0;
        char names[120] = "";
        for (int i = 0; i < truck_nparams; i++)
            if (truck_param_get(p, i) != truck_param_get(&d, i)) {
                if (changed < 4) {
                    size_t len = strlen(names);
                    snprintf(names + len, sizeof names - len, "%s%s", changed ? " " : "", truck_params[i].name);
                }
                changed++;
            }
        snprintf(buf, sizeof buf, "truck: %.3f t (M1 %.0f kg, M2 %.0f kg); axle loads %.2f %.2f %.2f %.2f %.2f t",
                 s.total / tonne, p->M1, p->M2, 2 * s.FS[0] / tonne, 2 * s.FS[1] / tonne,
                 2 * s.FS[2] / tonne, 2 * s.FS[3] / tonne, 2 * s.FS[4] / tonne);
        if (changed)
            lua_pushfstring(L, "%s; %d changed: %s%s", buf, changed, names, changed > 4 ? " ..." : "");
        else
            lua_pushfstring(L, "%s; paper defaults", buf);
        return 1;
    }
    size_t n = 0;
    double total = 0.0;
    for (int i = 0; i < v->ntyre; i++) total += v->tFS[i];
    n += (size_t)snprintf(buf + n, sizeof buf - n, "truck '%s': %.3f t; %d axle%s, loads",
                          v->desc.name[0] ? v->desc.name : "built", total / tonne, v->naxle, v->naxle == 1 ? "" : "s");
    for (int a = 0; a < v->naxle && n < sizeof buf - 16; a++)
        n += (size_t)snprintf(buf + n, sizeof buf - n, " %.2f", v->axle_FS[a] / tonne);
    if (n < sizeof buf)
        snprintf(buf + n, sizeof buf - n, " t; %d bod%s, %d DOF%s, %d link%s, %d tyre%s",
                 v->desc.nbody, v->desc.nbody == 1 ? "y" : "ies", v->ndof, v->ndof == 1 ? "" : "s",
                 v->nlink, v->nlink == 1 ? "" : "s", v->ntyre, v->ntyre == 1 ? "" : "s");
    lua_pushstring(L, buf);
    return 1;
}

static int t_gc(lua_State *L)
{
    LTruck *t = checktruck(L, 1);
    vehicle_unref(t->veh);                        /* twice is harmless */
    t->veh = NULL;
    return 0;
}

static const luaL_Reg metameth[] = {
    { "__index", t_index }, { "__newindex", t_newindex }, { "__tostring", t_tostring },
    { "__gc", t_gc }, { NULL, NULL }
};

static const luaL_Reg truck_lib[] = {
    { "new", truck_l_new }, { "build", truck_l_build }, { "library", truck_l_library },
    { "parameters", truck_l_parameters }, { NULL, NULL }
};

int vrsh_open_truck(lua_State *L)
{
    luaL_newmetatable(L, TRUCK_MT);
    luaL_setfuncs(L, metameth, 0);
    static const char *const derived[] = { "l5" };
    vrsh_addnames(L, -1, truck_params, sizeof truck_params[0], truck_nparams, NULL);
    vrsh_addnames(L, -1, derived, sizeof derived[0], 1, meth);
    lua_pop(L, 1);
    luaL_newlib(L, truck_lib);
    lua_setglobal(L, "truck");
    return 0;
}
