/* l_road_io.c — the Lua binding of road files: road.load (the options of
 * every format checked and handed to profile_io.c) and r:save.  Thin: the
 * readers and writers are in profile_io.c, profile_csv.c, profile_erd.c
 * and crg.c. */
#include "l_road.h"
#include "road.h"
#include "profile_io.h"
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

/* a unit option: metres per unit, 0 when absent; the name in *name */
static double unit_opt(lua_State *L, int t, const char *fn, const char *key, const char **name)
{
    if (vrsh_optfield(L, t, key) == LUA_TNIL) { lua_pop(L, 1); return 0.0; }
    const char *u = lua_tostring(L, -1);
    double m = lua_type(L, -1) == LUA_TSTRING ? profile_unit(u) : 0.0;
    if (!m && strcmp(key, "units") == 0)
        luaL_error(L, "%s: option '%s' must be 'm', 'cm', 'mm', 'um', 'in' or 'ft' (got %s)", fn, key,
                   lua_type(L, -1) == LUA_TSTRING ? u : luaL_typename(L, -1));
    if (!m)
        luaL_error(L, "%s: option '%s' must be 'm', 'km', 'mi', 'ft', 'in', 'cm', 'mm' or 'um' (got %s)", fn, key,
                   lua_type(L, -1) == LUA_TSTRING ? u : luaL_typename(L, -1));
    *name = u;      /* the string stays alive in the options table */
    lua_pop(L, 1);
    return m;
}

/* a number option, any but nan (max_step = math.huge is no limit); 0 when absent, 1 when read */
static int num_opt(lua_State *L, int t, const char *fn, const char *key, double *v)
{
    if (!vrsh_optnumber(L, t, fn, key, v)) return 0;
    if (isnan(*v)) luaL_error(L, "%s: option '%s' must be a number, not nan", fn, key);
    return 1;
}

/* a one-character option from a list of spellings */
static char char_opt(lua_State *L, int t, const char *fn, const char *key, const char *const spell[], const char *chars,
                     const char *allowed)
{
    int ty = vrsh_optfield(L, t, key);
    if (ty == LUA_TNIL) { lua_pop(L, 1); return 0; }
    const char *s = ty == LUA_TSTRING ? lua_tostring(L, -1) : NULL;
    for (int i = 0; s && spell[i]; i++)
        if (strcmp(s, spell[i]) == 0) { lua_pop(L, 1); return chars[i]; }
    return (char)luaL_error(L, "%s: option '%s' must be %s (got %s)", fn, key, allowed, s ? s : luaL_typename(L, -1));
}

/* columns = {x =, left =, right =} or {x =, h =}: numbers (1-based) or
 * header names; channels = {left =, right =} or {h =}: numbers */
static void columns_opt(lua_State *L, int t, const char *fn, const char *key, int names_ok, int *col, const char **colname,
                        int nrole)
{
    static const char *const keys[] = { "x", "left", "right", "h", NULL };
    if (vrsh_optfield(L, t, key) == LUA_TNIL) { lua_pop(L, 1); return; }
    int c = lua_gettop(L);
    if (!lua_istable(L, c))
        luaL_error(L, "%s: option '%s' must be a table like %s (got %s)", fn, key,
                   nrole == 3 ? "{x = 1, left = 2, right = 4}" : "{left = 1, right = 3}", luaL_typename(L, c));
    char what[64];
    snprintf(what, sizeof what, "%s: %s", fn, key);
    vrsh_checkopts(L, c, what, keys + (nrole == 3 ? 0 : 1), VRSH_OPTS_ONE);
    int idx[4] = { 0, 0, 0, 0 };
    const char *nm[4] = { NULL, NULL, NULL, NULL };
    for (int k = nrole == 3 ? 0 : 1; k < 4; k++) {
        int ty = vrsh_optfield(L, c, keys[k]);
        if (ty == LUA_TNUMBER) {
            double v = lua_tonumber(L, -1);
            if (!(v >= 1 && v <= 1e6) || v != floor(v))
                luaL_error(L, "%s: %s.%s must be a column number 1, 2, ... (got %s)", fn, key, keys[k], lua_tostring(L, -1));
            idx[k] = (int)v;
        } else if (ty == LUA_TSTRING && names_ok) {
            nm[k] = lua_tostring(L, -1);   /* kept alive by the table */
        } else if (ty != LUA_TNIL) {
            luaL_error(L, "%s: %s.%s must be a column number%s (got %s)", fn, key, keys[k],
                       names_ok ? " or a name from the header" : "", luaL_typename(L, -1));
        }
        lua_pop(L, 1);
    }
    int hgiven = idx[3] || nm[3], lgiven = idx[1] || nm[1], rgiven = idx[2] || nm[2];
    if (hgiven && (lgiven || rgiven)) luaL_error(L, "%s: %s: give either 'h' or 'left' and 'right', not both", fn, key);
    if (!hgiven && lgiven != rgiven) luaL_error(L, "%s: %s: give both 'left' and 'right' (or 'h' for both tracks)", fn, key);
    if (!hgiven && !lgiven) luaL_error(L, "%s: %s: say which are the tracks ('left' and 'right', or 'h')", fn, key);
    int off = nrole == 3 ? 0 : 1;
    for (int k = off; k < 3; k++) {
        int src = hgiven && k > 0 ? 3 : k;
        col[k - off] = idx[src];
        if (colname) colname[k - off] = nm[src];
    }
    lua_pop(L, 1);
}

int vrsh_road_load(lua_State *L)
{
    static const char *const names[] = { "units", "xunits", "missing", "sep", "decimal", "columns", "channels", "dx",
                                         "reverse", "v", "max_step", NULL };
    static const char *const seps[] = { ",", ";", "\t", " ", NULL }, *const decs[] = { ".", ",", NULL };
    const char *fn = "road.load";
    const char *path = luaL_checkstring(L, 1);
    ProfileOpts o = { 0 };
    char b1[32], b2[32];
    if (!lua_isnoneornil(L, 2)) {
        vrsh_checkopts(L, 2, fn, names, VRSH_OPTS_ONE);
        if ((o.hscale = unit_opt(L, 2, fn, "units", &o.hunit)) > 0) o.given |= PO_UNITS;
        if ((o.xscale = unit_opt(L, 2, fn, "xunits", &o.xunit)) > 0) o.given |= PO_XUNITS;
        if (num_opt(L, 2, fn, "missing", &o.missing)) o.given |= PO_MISSING;
        if ((o.sep = char_opt(L, 2, fn, "sep", seps, ",;\t ", "',', ';', '\\t' or ' ' (blanks)"))) o.given |= PO_SEP;
        if ((o.decimal = char_opt(L, 2, fn, "decimal", decs, ".,", "'.' or ','"))) o.given |= PO_DECIMAL;
        if (o.sep == ',' && o.decimal == ',') luaL_error(L, "%s: options 'sep' and 'decimal' cannot both be ','", fn);
        columns_opt(L, 2, fn, "columns", 1, o.col, o.colname, 3);
        if (o.col[1] || o.colname[1]) o.given |= PO_COLUMNS;
        columns_opt(L, 2, fn, "channels", 0, o.chan, NULL, 2);
        if (o.chan[0]) o.given |= PO_CHANNELS;
        if (num_opt(L, 2, fn, "dx", &o.dx)) {
            if (!(o.dx > 0) || !(o.dx <= 1e3)) luaL_error(L, "%s: option 'dx' must be > 0 and <= 1000 (got %s)", fn, vrsh_fmtnum(b1, sizeof b1, o.dx));
            if (o.col[0] || o.colname[0]) luaL_error(L, "%s: options 'dx' and 'columns.x' exclude each other", fn);
            o.given |= PO_DX;
        }
        int ty = vrsh_optfield(L, 2, "reverse");
        if (ty != LUA_TNIL && ty != LUA_TBOOLEAN) luaL_error(L, "%s: option 'reverse' must be true or false (got %s)", fn, luaL_typename(L, -1));
        if (ty == LUA_TBOOLEAN && lua_toboolean(L, -1)) { o.reverse = 1; o.given |= PO_REVERSE; }
        lua_pop(L, 1);
        if (vrsh_optfield(L, 2, "v") != LUA_TNIL) {
            static const char *const vk[] = { "left", "right", NULL };
            int t = lua_gettop(L);
            if (!lua_istable(L, t)) luaL_error(L, "%s: option 'v' must be {left = 0.9, right = -0.9} in m (got %s)", fn, luaL_typename(L, t));
            vrsh_checkopts(L, t, "road.load: v", vk, VRSH_OPTS_ONE);
            for (int k = 0; k < 2; k++) {
                if (!num_opt(L, t, fn, vk[k], &o.v[k]) || !isfinite(o.v[k]))
                    luaL_error(L, "%s: option 'v' needs %s = a lateral position in m (left +, right -)", fn, vk[k]);
            }
            if (o.v[0] < o.v[1])
                luaL_error(L, "%s: option 'v' must have left >= right: v grows to the left (got left %s, right %s)", fn,
                           vrsh_fmtnum(b1, sizeof b1, o.v[0]), vrsh_fmtnum(b2, sizeof b2, o.v[1]));
            o.given |= PO_V;
        }
        lua_pop(L, 1);
        if (num_opt(L, 2, fn, "max_step", &o.max_step)) {
            if (!(o.max_step > 0)) luaL_error(L, "%s: option 'max_step' must be > 0 m (got %s; math.huge for no limit)", fn,
                                              vrsh_fmtnum(b1, sizeof b1, o.max_step));
            o.given |= PO_MAXSTEP;
        }
    }
    char err[700];
    Road **slot = vrsh_road_slot(L);
    *slot = profile_load(path, &o, err, sizeof err);
    if (!*slot && strcmp(err, "interrupted") == 0) luaL_error(L, "interrupted");
    if (!*slot) luaL_error(L, "%s: %s", fn, err);
    return 1;
}

int vrsh_road_save(lua_State *L)
{
    static const char *const names[] = { "format", "crg", NULL };
    static const char *const formats[] = { "csv", "erd", "crg", NULL };
    static const char *const kinds[] = { "KRBI", "KDBI", "LRFI", "LDFI", NULL };
    const char *fn = "road:save";
    Road *r = vrsh_checkroad(L, 1);
    const char *path = luaL_checkstring(L, 2);
    int fmt = -1, kind = -1;
    if (!lua_isnoneornil(L, 3)) {
        vrsh_checkopts(L, 3, fn, names, VRSH_OPTS_ONE);
        if (vrsh_optfield(L, 3, "format") != LUA_TNIL) { lua_pop(L, 1); fmt = vrsh_optchoice(L, 3, fn, "format", "csv", formats); }
        else lua_pop(L, 1);
        if (vrsh_optfield(L, 3, "crg") != LUA_TNIL) { lua_pop(L, 1); kind = vrsh_optchoice(L, 3, fn, "crg", "KRBI", kinds); }
        else lua_pop(L, 1);
        if (kind >= 0 && fmt >= 0 && fmt != 2)
            luaL_error(L, "%s: option 'crg' (the CRG data format) needs format = 'crg' (got '%s')", fn, formats[fmt]);
    }
    if (fmt < 0) {   /* from the extension */
        size_t n = strlen(path);
        const char *ext = n >= 4 ? path + n - 4 : "";
        fmt = kind >= 0 || strcasecmp(ext, ".crg") == 0 ? 2 : strcasecmp(ext, ".erd") == 0 ? 1 : 0;
    }
    int pf = fmt == 0 ? PROFILE_CSV : fmt == 1 ? PROFILE_ERD : PROFILE_CRG_KRBI + (kind < 0 ? 0 : kind);
    char err[512];
    if (profile_save(r, path, pf, err, sizeof err) != 0) {
        if (strcmp(err, "interrupted") == 0) luaL_error(L, "interrupted");
        luaL_error(L, "%s: %s", fn, err);
    }
    lua_settop(L, 1);
    return 1;
}
