/* l_util.c — small helpers the bindings share: the `vrsh` table, numbers
 * in messages, "did you mean" for a list of names, and the check that an
 * option table holds only known names.  The edit distance itself is the
 * core's names_closest (truck.c), so every suggestion in C ranks alike. */
#include "vrsh.h"
#include "truck.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

void vrsh_pushvrsh(lua_State *L)
{
    if (lua_getglobal(L, "vrsh") != LUA_TTABLE) {
        lua_pop(L, 1);
        lua_newtable(L);
        lua_pushvalue(L, -1);
        lua_setglobal(L, "vrsh");
    }
}

const char *vrsh_fmtnum(char *buf, size_t len, double v)
{
    if (isnan(v)) snprintf(buf, len, "nan");       /* not glibc's "-nan" for 0/0 */
    else snprintf(buf, len, "%.6g", v);
    return buf;
}

const char *vrsh_closest(const char *s, const char *const names[])
{
    int n = 0;
    while (names[n]) n++;
    char best[64];
    if (names_closest(s, names, sizeof names[0], n, 1, best, sizeof best) == 0) return NULL;
    for (int i = 0; i < n; i++)
        if (strcmp(best, names[i]) == 0) return names[i];
    return NULL;
}

void vrsh_setnum(lua_State *L, const char *k, double v)
{
    lua_pushnumber(L, v);
    lua_setfield(L, -2, k);
}

void vrsh_pusharray(lua_State *L, const double *v, size_t n)
{
    lua_createtable(L, (int)n, 0);
    for (size_t i = 0; i < n; i++) {
        lua_pushnumber(L, v[i]);
        lua_rawseti(L, -2, (lua_Integer)i + 1);
    }
}

int vrsh_optfield(lua_State *L, int idx, const char *key)
{
    idx = lua_absindex(L, idx);
    lua_pushstring(L, key);
    return lua_rawget(L, idx);
}

void vrsh_checkopts(lua_State *L, int idx, const char *fn, const char *const names[], int style)
{
    idx = lua_absindex(L, idx);
    luaL_checktype(L, idx, LUA_TTABLE);
    lua_pushnil(L);
    while (lua_next(L, idx)) {                     /* stack: key, value */
        lua_pop(L, 1);
        if (lua_type(L, -1) != LUA_TSTRING)
            luaL_error(L, "%s: option names must be strings (got %s)", fn, luaL_typename(L, -1));
        const char *k = lua_tostring(L, -1);
        int ok = 0;
        for (int i = 0; names[i] && !ok; i++) ok = strcmp(k, names[i]) == 0;
        if (!ok && style == VRSH_OPTS_ONE) {
            const char *m = vrsh_closest(k, names);
            if (m) luaL_error(L, "%s: unknown option '%s' (did you mean '%s'?)", fn, k, m);
            luaL_error(L, "%s: unknown option '%s'", fn, k);
        }
        if (!ok) {
            int n = 0;
            while (names[n]) n++;
            char near[120];
            if (names_closest(k, names, sizeof names[0], n, 3, near, sizeof near))
                luaL_error(L, "%s: unknown option '%s' (did you mean %s?)", fn, k, near);
            luaL_Buffer b;                         /* stack: key, then the list */
            luaL_buffinit(L, &b);
            for (int i = 0; i < n; i++) {
                if (i) luaL_addchar(&b, ' ');
                luaL_addstring(&b, names[i]);
            }
            luaL_pushresult(&b);
            luaL_error(L, "%s: unknown option '%s' (options: %s)", fn, k, lua_tostring(L, -1));
        }
    }
}

int vrsh_optnumber(lua_State *L, int t, const char *fn, const char *key, double *v)
{
    if (t == 0) return 0;
    int ty = vrsh_optfield(L, t, key);
    if (ty == LUA_TNIL) { lua_pop(L, 1); return 0; }
    if (ty != LUA_TNUMBER)                         /* not "100": numbers are numbers */
        luaL_error(L, "%s: option '%s' must be a number (got %s)", fn, key, luaL_typename(L, -1));
    *v = lua_tonumber(L, -1);
    lua_pop(L, 1);
    return 1;
}

void vrsh_checknum(lua_State *L, const char *fn, const char *key, double v, double lo, int rule, double hi,
                   const char *unit)
{
    int loopen = rule & VRSH_LO_OPEN, hiopen = rule & VRSH_HI_OPEN;
    int below = loopen ? !(v > lo) : !(v >= lo), above = hiopen ? !(v < hi) : !(v <= hi);
    if (isfinite(v) && !below && !above) return;
    char b1[32], b2[32], b3[32];
    vrsh_fmtnum(b1, sizeof b1, lo); vrsh_fmtnum(b2, sizeof b2, hi); vrsh_fmtnum(b3, sizeof b3, v);
    if (hi == HUGE_VAL || ((rule & VRSH_ONE_BOUND) && below))
        luaL_error(L, "%s: option '%s' must be %s %s%s (got %s)", fn, key, loopen ? ">" : ">=", b1, unit, b3);
    if (rule & VRSH_ONE_BOUND)
        luaL_error(L, "%s: option '%s' must be %s %s%s (got %s)", fn, key, hiopen ? "<" : "<=", b2, unit, b3);
    if (hiopen)
        luaL_error(L, "%s: option '%s' must be in %c%s, %s)%s (got %s)", fn, key, loopen ? '(' : '[', b1, b2, unit, b3);
    if (loopen)
        luaL_error(L, "%s: option '%s' must be > %s and <= %s%s (got %s)", fn, key, b1, b2, unit, b3);
    luaL_error(L, "%s: option '%s' must be between %s and %s%s (got %s)", fn, key, b1, b2, unit, b3);
}

double vrsh_optnum(lua_State *L, int t, const char *fn, const char *key, double def,
                   double lo, int rule, double hi, const char *unit)
{
    double v;
    if (!vrsh_optnumber(L, t, fn, key, &v)) return def;
    vrsh_checknum(L, fn, key, v, lo, rule, hi, unit);
    return v;
}

lua_Integer vrsh_optint(lua_State *L, int t, const char *fn, const char *key, lua_Integer def,
                        lua_Integer lo, lua_Integer hi)
{
    int ty = t ? vrsh_optfield(L, t, key) : (lua_pushnil(L), LUA_TNIL);
    if (ty == LUA_TNIL) { lua_pop(L, 1); return def; }
    int isint;
    lua_Integer v = lua_tointegerx(L, -1, &isint);
    if (!isint || v < lo || v > hi) {
        const char *got = ty == LUA_TNUMBER ? luaL_tolstring(L, -1, NULL) : luaL_typename(L, -1);
        return luaL_error(L, "%s: option '%s' must be an integer in %I..%I (got %s)", fn, key, lo, hi, got);
    }
    lua_pop(L, 1);
    return v;
}

int vrsh_optbool(lua_State *L, int t, const char *fn, const char *key, int def)
{
    int ty = t ? vrsh_optfield(L, t, key) : (lua_pushnil(L), LUA_TNIL);
    if (ty != LUA_TNIL && ty != LUA_TBOOLEAN)
        return luaL_error(L, "%s: option '%s' must be true or false (got %s)", fn, key, luaL_typename(L, -1));
    int v = ty == LUA_TNIL ? def : lua_toboolean(L, -1);
    lua_pop(L, 1);
    return v;
}

int vrsh_optchoice(lua_State *L, int t, const char *fn, const char *key, const char *def, const char *const list[])
{
    const char *v = def;
    int ty = t ? vrsh_optfield(L, t, key) : (lua_pushnil(L), LUA_TNIL);
    if (ty != LUA_TNIL) {
        if (ty != LUA_TSTRING) luaL_error(L, "%s: option '%s' must be a string (got %s)", fn, key, luaL_typename(L, -1));
        v = lua_tostring(L, -1);
    }
    for (int i = 0; list[i]; i++)
        if (strcmp(v, list[i]) == 0) { lua_pop(L, 1); return i; }
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    for (int i = 0; list[i]; i++) {
        if (i) luaL_addstring(&b, list[i + 1] ? ", " : " or ");
        lua_pushfstring(L, "'%s'", list[i]);
        luaL_addvalue(&b);
    }
    luaL_pushresult(&b);
    const char *m = vrsh_closest(v, list);
    if (m) luaL_error(L, "%s: option '%s' must be %s (got '%s'; did you mean '%s'?)", fn, key, lua_tostring(L, -1), v, m);
    return luaL_error(L, "%s: option '%s' must be %s (got '%s')", fn, key, lua_tostring(L, -1), v);
}

void vrsh_addnames(lua_State *L, int mt, const void *names, size_t stride, int n, const luaL_Reg meth[])
{
    mt = lua_absindex(L, mt);
    if (lua_getfield(L, mt, "__complete") != LUA_TTABLE) {
        lua_pop(L, 1);
        lua_createtable(L, n, 0);
        lua_pushvalue(L, -1);
        lua_setfield(L, mt, "__complete");
    }
    lua_Integer k = (lua_Integer)lua_rawlen(L, -1);   /* stack: __complete */
    for (int i = 0; i < n; i++) {
        lua_pushstring(L, *(const char *const *)((const char *)names + (size_t)i * stride));
        lua_rawseti(L, -2, ++k);
    }
    for (const luaL_Reg *m = meth; m && m->name; m++) {
        lua_pushstring(L, m->name);
        lua_rawseti(L, -2, ++k);
    }
    lua_pop(L, 1);
    if (!meth) return;
    if (lua_getfield(L, mt, "__methods") != LUA_TTABLE) {
        lua_pop(L, 1);
        lua_newtable(L);
        lua_pushvalue(L, -1);
        lua_setfield(L, mt, "__methods");
    }
    luaL_setfuncs(L, meth, 0);                    /* stack: __methods */
    lua_pop(L, 1);
}
