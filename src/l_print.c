/* l_print.c — the pretty printer behind the session's output and the Lua
 * functions pp(...) and vrsh.pp(v [, opts]).  Tables are indented and fit
 * on one line when short, nested tables are limited in depth and items,
 * cycles are marked; userdata go through __tostring; numbers use %.14g.
 * A flat table (every value a number, string or boolean) is shown whole at
 * the top and fills its lines; a list of records at the top (a sweep's rows,
 * res.axles) is shown as a text table by report.table.  A result's
 * read-only tables (l_sim.c) are shown as the data behind them. */
#include "vrsh.h"
#include "host.h"
#include "interrupt.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct PP {
    int depth;        /* nesting shown before a table becomes {...}      */
    int items;        /* entries shown per table before "... (N more)"   */
    int width;        /* line width tried for the one-line form          */
    int seen;         /* stack index of the table of tables being shown  */
    int whole;        /* show a flat table at the top whole (no items option) */
} PP;

static void render(lua_State *L, PP *pp, int idx, int level);

/* a read-only proxy (metatable field __readonly): push the data behind it
 * and return 1; otherwise push nothing and return 0.  Raw reads only. */
static int push_readonly_data(lua_State *L, int idx)
{
    if (lua_type(L, idx) != LUA_TTABLE || !lua_getmetatable(L, idx)) return 0;
    lua_pushliteral(L, "__readonly");
    int ro = lua_rawget(L, -2) == LUA_TBOOLEAN && lua_toboolean(L, -1);
    lua_pop(L, 1);
    if (ro) {
        lua_pushliteral(L, "__index");
        if (lua_rawget(L, -2) == LUA_TTABLE) { lua_remove(L, -2); return 1; }
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
    return 0;
}

static int is_scalar(int type)
{
    return type == LUA_TNUMBER || type == LUA_TSTRING || type == LUA_TBOOLEAN;
}

static int is_identifier(const char *s, size_t len)
{
    static const char *const keywords[] = {
        "and", "break", "do", "else", "elseif", "end", "false", "for", "function",
        "goto", "if", "in", "local", "nil", "not", "or", "repeat", "return", "then",
        "true", "until", "while", NULL };
    if (len == 0 || !(s[0] == '_' || ((s[0] | 32) >= 'a' && (s[0] | 32) <= 'z'))) return 0;
    for (size_t i = 1; i < len; i++)
        if (!(s[i] == '_' || (s[i] >= '0' && s[i] <= '9') || ((s[i] | 32) >= 'a' && (s[i] | 32) <= 'z')))
            return 0;
    for (int k = 0; keywords[k]; k++)
        if (strlen(keywords[k]) == len && memcmp(keywords[k], s, len) == 0) return 0;
    return 1;
}

static void push_number(lua_State *L, int idx)
{
    char buf[64];
    if (lua_isinteger(L, idx)) {
        snprintf(buf, sizeof buf, LUA_INTEGER_FMT, (LUAI_UACINT)lua_tointeger(L, idx));
    } else {
        double x = (double)lua_tonumber(L, idx);
        if (isnan(x)) strcpy(buf, "nan");
        else if (isinf(x)) strcpy(buf, x > 0 ? "inf" : "-inf");
        else {
            snprintf(buf, sizeof buf, "%.14g", x);
            if (buf[strspn(buf, "-0123456789")] == '\0') strcat(buf, ".0");  /* looks like a float */
        }
    }
    lua_pushstring(L, buf);
}

static void push_quoted(lua_State *L, int idx)
{
    size_t len;
    const char *s = lua_tolstring(L, idx, &len);
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    luaL_addchar(&b, '"');
    for (size_t i = 0; i < len; i++) {
        unsigned char c = (unsigned char)s[i];
        char esc[8];
        switch (c) {
        case '"':  luaL_addstring(&b, "\\\""); break;
        case '\\': luaL_addstring(&b, "\\\\"); break;
        case '\n': luaL_addstring(&b, "\\n"); break;
        case '\t': luaL_addstring(&b, "\\t"); break;
        case '\r': luaL_addstring(&b, "\\r"); break;
        default:
            if (c < 32 || c == 127) {
                snprintf(esc, sizeof esc, "\\%d", c);
                luaL_addstring(&b, esc);
            } else luaL_addchar(&b, (char)c);
        }
    }
    luaL_addchar(&b, '"');
    luaL_pushresult(&b);
}

static int tostring_protected(lua_State *L)
{
    luaL_tolstring(L, 1, NULL);
    return 1;
}

/* call the function under the top nargs values, which show the value at idx
 * (absolute), for one result; on an error the result is "<type: what: message>" */
static void pcall_shown(lua_State *L, int idx, int nargs, const char *what)
{
    if (lua_pcall(L, nargs, 1, 0) != LUA_OK) {
        const char *msg = lua_tostring(L, -1);
        lua_pushfstring(L, "<%s: %s: %s>", luaL_typename(L, idx), what, msg ? msg : "?");
        lua_remove(L, -2);
    }
}

/* __tostring and friends run user code: protect them one value at a time */
static void push_tostring(lua_State *L, int idx)
{
    idx = lua_absindex(L, idx);
    lua_pushcfunction(L, tostring_protected);
    lua_pushvalue(L, idx);
    pcall_shown(L, idx, 1, "__tostring failed");
}

static void push_function(lua_State *L, int idx)
{
    lua_Debug ar;
    const void *p = lua_topointer(L, idx);
    lua_pushvalue(L, idx);
    if (lua_getinfo(L, ">S", &ar) && ar.what[0] != 'C' && ar.linedefined > 0)
        lua_pushfstring(L, "function: %s:%d", ar.short_src, ar.linedefined);
    else
        lua_pushfstring(L, "function: builtin: %p", p);
}

/* table key order: numbers ascending, then strings, then everything else */
typedef struct Key { int rank; double num; const char *str; size_t len; int pos; } Key;

static int keycmp(const void *a, const void *b)
{
    const Key *x = a, *y = b;
    if (x->rank != y->rank) return x->rank - y->rank;
    if (x->rank == 0) return x->num < y->num ? -1 : x->num > y->num;
    if (x->rank == 1) {
        size_t n = x->len < y->len ? x->len : y->len;
        int c = memcmp(x->str, y->str, n);
        return c ? c : (x->len > y->len) - (x->len < y->len);
    }
    return x->pos - y->pos;
}

/* push "key = " (or "" for the array part) for the key at idx */
static void push_keyprefix(lua_State *L, int idx)
{
    size_t len;
    if (lua_type(L, idx) == LUA_TSTRING) {
        const char *s = lua_tolstring(L, idx, &len);
        if (is_identifier(s, len)) { lua_pushfstring(L, "%s = ", s); return; }
        push_quoted(L, idx);
    } else if (lua_type(L, idx) == LUA_TNUMBER) push_number(L, idx);
    else push_tostring(L, idx);
    lua_pushfstring(L, "[%s] = ", lua_tostring(L, -1));
    lua_remove(L, -2);
}

static void render_table(lua_State *L, PP *pp, int t, int level)
{
    lua_pushvalue(L, t);
    if (lua_rawget(L, pp->seen) != LUA_TNIL) {       /* already on the path */
        lua_pop(L, 1);
        lua_pushfstring(L, "<cycle: %p>", lua_topointer(L, t));
        return;
    }
    lua_pop(L, 1);
    if (level >= pp->depth) {
        lua_Integer n = 0;
        lua_pushnil(L);
        while (lua_next(L, t)) { n++; lua_pop(L, 1); }
        if (n == 0) lua_pushliteral(L, "{}");
        else lua_pushfstring(L, "{...} (%I item%s)", (LUAI_UACINT)n, n == 1 ? "" : "s");
        return;
    }
    lua_pushvalue(L, t);
    lua_pushboolean(L, 1);
    lua_rawset(L, pp->seen);

    /* the array part 1..n, then the other keys, sorted */
    lua_Integer n = 0;
    while (lua_rawgeti(L, t, n + 1) != LUA_TNIL) { lua_pop(L, 1); n++; }
    lua_pop(L, 1);
    lua_newtable(L);                                 /* anchors the other keys */
    int keys = lua_gettop(L);
    int nk = 0, flat = 1;                            /* flat: every value a scalar */
    lua_pushnil(L);
    while (lua_next(L, t)) {
        if (!is_scalar(lua_type(L, -1))) flat = 0;
        lua_pop(L, 1);
        if (lua_isinteger(L, -1) && lua_tointeger(L, -1) >= 1 && lua_tointeger(L, -1) <= n) continue;
        lua_pushvalue(L, -1);
        lua_rawseti(L, keys, ++nk);
    }
    Key *k = nk ? lua_newuserdatauv(L, sizeof(Key) * (size_t)nk, 0) : NULL;
    for (int i = 0; i < nk; i++) {
        lua_rawgeti(L, keys, i + 1);
        int ty = lua_type(L, -1);
        k[i].pos = i + 1;
        k[i].rank = ty == LUA_TNUMBER ? 0 : ty == LUA_TSTRING ? 1 : 2;
        k[i].num = ty == LUA_TNUMBER ? (double)lua_tonumber(L, -1) : 0;
        k[i].str = ty == LUA_TSTRING ? lua_tolstring(L, -1, &k[i].len) : NULL;
        lua_pop(L, 1);                               /* still anchored in keys */
    }
    if (nk) qsort(k, (size_t)nk, sizeof *k, keycmp);

    /* a flat table at the top is shown whole; the rendered entries go into
     * a table, not onto the stack, so a long one does not overflow it */
    lua_Integer total = n + nk, shown = (total < pp->items || (flat && level == 0 && pp->whole)) ? total : pp->items;
    lua_createtable(L, shown < 1000000 ? (int)shown : 1000000, 0);
    int items = lua_gettop(L);
    int multiline = 0;
    size_t width = 2;
    for (lua_Integer i = 0; i < shown; i++) {
        int top = lua_gettop(L);
        if ((i & 4095) == 4095 && vrsh_interrupted()) luaL_error(L, "printing interrupted");
        if (i < n) {
            lua_pushliteral(L, "");                  /* stack: prefix */
            lua_rawgeti(L, t, i + 1);                /* stack: prefix, value */
        } else {
            lua_rawgeti(L, keys, k[i - n].pos);      /* stack: key */
            push_keyprefix(L, top + 1);              /* stack: key, prefix */
            lua_pushvalue(L, top + 1);
            lua_rawget(L, t);                        /* stack: key, prefix, value */
            lua_remove(L, top + 1);                  /* stack: prefix, value */
        }
        render(L, pp, top + 2, level + 1);           /* stack: prefix, value, text */
        lua_remove(L, top + 2);
        lua_concat(L, 2);                            /* stack: "prefix text" */
        size_t len;
        const char *s = lua_tolstring(L, -1, &len);
        if (memchr(s, '\n', len)) multiline = 1;
        width += len + 2;
        lua_rawseti(L, items, i + 1);
    }
    lua_Integer nitems = shown;
    if (shown < total) {
        lua_pushfstring(L, "... (%I more)", (LUAI_UACINT)(total - shown));
        lua_rawseti(L, items, ++nitems);
        width += 16;
    }
    if (width > (size_t)(pp->width - 2 * level)) multiline = 1;
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    if (nitems == 0) luaL_addstring(&b, "{}");
    else if (!multiline) {
        luaL_addchar(&b, '{');
        for (lua_Integer i = 1; i <= nitems; i++) {
            if (i > 1) luaL_addstring(&b, ", ");
            lua_rawgeti(L, items, i);
            luaL_addvalue(&b);
        }
        luaL_addchar(&b, '}');
    } else {
        /* one entry a line, except that short array items and the entries
         * of a flat table fill lines */
        lua_Integer arrayend = n < shown ? n : shown;      /* the last array item */
        size_t col = 0, room = (size_t)(pp->width - 2 * (level + 1));
        luaL_addstring(&b, "{\n");
        for (lua_Integer i = 1; i <= nitems; i++) {
            size_t len;
            lua_rawgeti(L, items, i);
            const char *s = lua_tolstring(L, -1, &len);
            int fill = (i <= arrayend || flat) && !memchr(s, '\n', len);
            /* the item stays on the stack top while the buffer grows: add
             * what goes before it, then the item itself */
            lua_pop(L, 1);
            if (col > 0 && (!fill || col + len + 3 > room)) { luaL_addstring(&b, ",\n"); col = 0; }   /* 3: ", " and the "," at the end */
            else if (col > 0) { luaL_addstring(&b, ", "); col += 2; }
            if (col == 0) for (int j = 0; j <= level; j++) luaL_addstring(&b, "  ");
            lua_rawgeti(L, items, i);
            luaL_addvalue(&b);
            col += len;
            if (!fill) { luaL_addstring(&b, i < nitems ? ",\n" : "\n"); col = 0; }
        }
        if (col > 0) luaL_addstring(&b, "\n");
        for (int j = 0; j < level; j++) luaL_addstring(&b, "  ");
        luaL_addchar(&b, '}');
    }
    luaL_pushresult(&b);
    lua_replace(L, keys);
    lua_settop(L, keys);

    lua_pushvalue(L, t);
    lua_pushnil(L);
    lua_rawset(L, pp->seen);
}

/* push the rendering of the value at idx */
static void render(lua_State *L, PP *pp, int idx, int level)
{
    idx = lua_absindex(L, idx);
    luaL_checkstack(L, 20, "pretty printer");
    switch (lua_type(L, idx)) {
    case LUA_TNUMBER:   push_number(L, idx); break;
    case LUA_TSTRING:   push_quoted(L, idx); break;
    case LUA_TFUNCTION: push_function(L, idx); break;
    case LUA_TTABLE:
        if (push_readonly_data(L, idx)) {
            render_table(L, pp, lua_gettop(L), level);
            lua_remove(L, -2);
        } else if (luaL_getmetafield(L, idx, "__tostring") != LUA_TNIL) {
            lua_pop(L, 1);
            push_tostring(L, idx);
        } else render_table(L, pp, idx, level);
        break;
    default:            push_tostring(L, idx); break;   /* nil, booleans, userdata, threads */
    }
}

/* ---- lists of records as text tables ------------------------------------ */

#define TABLE_MAX_KEYS 16   /* records without a column list: at most this many fields */

/* Is the value at idx a list of records to show as a text table?  A list
 * (keys 1..n, n >= 1, and at most a `columns` list besides) of tables; with
 * rows.columns or the read-only list's __columns those give the columns,
 * otherwise every row must be a record (string keys, scalar values) and
 * all of them together have at most TABLE_MAX_KEYS fields.  Pushes the
 * data and the column list (or nil: every field, sorted) and returns 1, or
 * pushes nothing and returns 0.  Raw reads only. */
static int push_table_form(lua_State *L, int idx)
{
    idx = lua_absindex(L, idx);
    if (lua_type(L, idx) != LUA_TTABLE) return 0;
    int base = lua_gettop(L);
    if (!push_readonly_data(L, idx)) lua_pushvalue(L, idx);      /* base + 1: data */
    int t = base + 1;
    lua_Integer n = (lua_Integer)lua_rawlen(L, t);
    if (n < 1) goto no;
    /* the columns: rows.columns, or the read-only list's __columns */
    lua_pushliteral(L, "columns");
    if (lua_rawget(L, t) != LUA_TTABLE) {
        lua_pop(L, 1);
        if (lua_getmetatable(L, idx)) {
            lua_pushliteral(L, "__columns");
            lua_rawget(L, -2);
            lua_remove(L, -2);
            if (lua_type(L, -1) != LUA_TTABLE) { lua_pop(L, 1); lua_pushnil(L); }
        } else lua_pushnil(L);
    }                                                            /* base + 2: columns or nil */
    int given = !lua_isnil(L, base + 2);
    lua_newtable(L);                                             /* base + 3: field names seen */
    int nfields = 0;
    lua_pushnil(L);
    while (lua_next(L, t)) {                                     /* stack: key, value */
        int ok = 0;
        if (lua_isinteger(L, -2) && lua_tointeger(L, -2) >= 1 && lua_tointeger(L, -2) <= n) {
            int row = lua_gettop(L);
            if (push_readonly_data(L, row)) lua_replace(L, row);
            ok = lua_type(L, row) == LUA_TTABLE;
            if (ok && !given) {                                  /* a record of scalars? */
                lua_pushnil(L);
                while (ok && lua_next(L, row)) {
                    ok = lua_type(L, -2) == LUA_TSTRING && is_scalar(lua_type(L, -1));
                    lua_pop(L, 1);
                    if (ok) {
                        lua_pushvalue(L, -1);
                        if (lua_rawget(L, base + 3) == LUA_TNIL) {
                            nfields++;
                            lua_pushvalue(L, -2);
                            lua_pushboolean(L, 1);
                            lua_rawset(L, base + 3);
                        }
                        lua_pop(L, 1);
                    } else lua_pop(L, 1);                        /* the key */
                }
                ok = ok && nfields <= TABLE_MAX_KEYS;
            }
        } else if (lua_type(L, -2) == LUA_TSTRING && strcmp(lua_tostring(L, -2), "columns") == 0) {
            ok = given;
        }
        lua_pop(L, 1);
        if (!ok) { lua_pop(L, 1); goto no; }
    }
    if (!given && nfields == 0) goto no;
    lua_pop(L, 1);                                               /* stack: data, columns */
    return 1;
no:
    lua_settop(L, base);
    return 0;
}

/* push vrsh.report's function `name`; 0 if it cannot be had */
static int push_report_fn(lua_State *L, const char *name)
{
    lua_getglobal(L, "require");
    lua_pushliteral(L, "vrsh.report");
    if (lua_pcall(L, 1, 1, 0) != LUA_OK || lua_type(L, -1) != LUA_TTABLE) { lua_pop(L, 1); return 0; }
    lua_getfield(L, -1, name);
    lua_remove(L, -2);
    if (lua_type(L, -1) == LUA_TFUNCTION) return 1;
    lua_pop(L, 1);
    return 0;
}

/* the text table of the list at idx (see push_table_form), with a note when
 * columns are left out; 0 (nothing pushed) when it is not such a list or
 * report.table fails */
static int push_text_table(lua_State *L, int idx)
{
    int base = lua_gettop(L);
    if (!push_table_form(L, idx)) return 0;                      /* base + 1, 2: data, columns */
    if (!push_report_fn(L, "table")) goto no;
    lua_pushvalue(L, base + 1);
    lua_pushvalue(L, base + 2);
    if (lua_pcall(L, 2, 1, 0) != LUA_OK || lua_type(L, -1) != LUA_TSTRING) goto no;   /* base + 3 */
    lua_Integer shown = lua_isnil(L, base + 2) ? -1 : (lua_Integer)lua_rawlen(L, base + 2);
    lua_Integer all = -1;
    if (shown >= 0 && push_report_fn(L, "columns")) {
        lua_pushvalue(L, base + 1);
        lua_pushboolean(L, 1);
        if (lua_pcall(L, 2, 1, 0) == LUA_OK && lua_type(L, -1) == LUA_TTABLE) all = (lua_Integer)lua_rawlen(L, -1);
        lua_pop(L, 1);
    }
    lua_Integer n = (lua_Integer)lua_rawlen(L, base + 1);
    if (all > shown) {
        lua_pushfstring(L, "(%I rows; %I of %I columns shown: report.print(_, report.columns(_, true)) shows all)",
                        (LUAI_UACINT)n, (LUAI_UACINT)shown, (LUAI_UACINT)all);
        lua_concat(L, 2);
    } else {
        size_t len;                                  /* the table's last line break: the caller's */
        const char *text = lua_tolstring(L, -1, &len);
        if (len > 0 && text[len - 1] == '\n') { lua_pushlstring(L, text, len - 1); lua_remove(L, -2); }
    }
    lua_replace(L, base + 1);
    lua_settop(L, base + 1);
    return 1;
no:
    lua_settop(L, base);
    return 0;
}

static int pp_render(lua_State *L)                   /* (value, depth, items, width, whole) */
{
    PP pp;
    pp.depth = (int)lua_tointeger(L, 2);
    pp.items = (int)lua_tointeger(L, 3);
    pp.width = (int)lua_tointeger(L, 4);
    pp.whole = lua_toboolean(L, 5);
    lua_settop(L, 1);
    if (pp.whole && push_text_table(L, 1)) return 1;
    lua_newtable(L);
    pp.seen = 2;
    render(L, &pp, 1, 0);
    return 1;
}

static void push_rendering(lua_State *L, int idx, int depth, int items, int width, int whole)
{
    idx = lua_absindex(L, idx);
    lua_pushcfunction(L, pp_render);
    lua_pushvalue(L, idx);
    lua_pushinteger(L, depth);
    lua_pushinteger(L, items);
    lua_pushinteger(L, width);
    lua_pushboolean(L, whole);
    pcall_shown(L, idx, 5, "cannot print");
}

void vrsh_pp_push(lua_State *L, int idx)
{
    push_rendering(L, idx, 4, 40, 78, 1);
}

static int opt_int(lua_State *L, int opts, const char *name, int dflt, int lo, int hi)
{
    if (lua_isnoneornil(L, opts)) return dflt;
    lua_getfield(L, opts, name);
    if (lua_isnil(L, -1)) { lua_pop(L, 1); return dflt; }
    int isint;
    lua_Integer v = lua_tointegerx(L, -1, &isint);
    if (!isint || v < lo || v > hi)
        luaL_error(L, "vrsh.pp: option '%s' must be an integer from %d to %d (got %s)",
                   name, lo, hi, luaL_tolstring(L, -1, NULL));
    lua_pop(L, 1);
    return (int)v;
}

/* vrsh.pp(v [, {depth=, items=, width=}]) -> string */
static int l_pp_string(lua_State *L)
{
    static const char *const opts[] = { "depth", "items", "width", NULL };
    luaL_checkany(L, 1);
    if (!lua_isnoneornil(L, 2)) vrsh_checkopts(L, 2, "vrsh.pp", opts, VRSH_OPTS_LIST);
    int depth = opt_int(L, 2, "depth", 4, 0, 100);
    int items = opt_int(L, 2, "items", 40, 1, 100000);
    int width = opt_int(L, 2, "width", 78, 10, 10000);
    int whole = lua_isnoneornil(L, 2) || (lua_getfield(L, 2, "items"), lua_isnil(L, -1));
    push_rendering(L, 1, depth, items, width, whole);
    return 1;
}

/* pp(...): print each value readably on its own line(s) */
static int l_pp(lua_State *L)
{
    int n = lua_gettop(L);
    if (n == 0) { fputs("nil\n", stdout); return 0; }
    for (int i = 1; i <= n; i++) {
        vrsh_pp_push(L, i);
        size_t len;
        const char *s = lua_tolstring(L, -1, &len);
        fwrite(s, 1, len, stdout);
        fputc('\n', stdout);
        lua_pop(L, 1);
    }
    fflush(stdout);
    return 0;
}

int vrsh_open_print(lua_State *L)
{
    lua_pushcfunction(L, l_pp);
    lua_setglobal(L, "pp");
    vrsh_pushvrsh(L);
    lua_pushcfunction(L, l_pp_string);
    lua_setfield(L, -2, "pp");
    lua_pop(L, 1);
    return 0;
}
