/* l_complete.c — TAB completion for the session, and vrsh.complete(line)
 * which returns the same candidates (for tests and for the curious).
 * What is completed depends on where the cursor is (lua_cursor.c): an
 * expression (globals, fields, methods, through a[2] and a["k"]), a key of
 * an options table (vrsh.options: simulate(t, r, {sp), or a string argument
 * (help topics, a result's columns, library vehicles; other strings are
 * file names, which readline completes).
 * Completion never runs user code: tables are read with lua_next/rawget,
 * metatables are followed only through __index fields that are tables (or
 * a vrsh object's own C accessor, res.axles), and a metatable's __complete
 * (an array of names, e.g. a truck's parameters) adds names that __index
 * functions would otherwise hide; __methods (an array of names or a map
 * name -> function), if present, is what follows ':'. */
#include "vrsh.h"
#include "host.h"
#include "lua_cursor.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <readline/readline.h>

#define CHAIN_MAX 10          /* __index tables followed per value */

static lua_State *complete_L;

static const char *const keywords[] = {
    "and", "break", "do", "else", "elseif", "end", "false", "for", "function",
    "goto", "if", "in", "local", "nil", "not", "or", "repeat", "return", "then",
    "true", "until", "while", NULL };

static int is_name(const char *s, size_t len)
{
    if (len == 0 || (s[0] >= '0' && s[0] <= '9')) return 0;
    for (size_t i = 0; i < len; i++) {
        char c = s[i];
        if (!(c == '_' || (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')))
            return 0;
    }
    return 1;
}

/* push the __index table of the value at idx, or return 0 (nothing pushed) */
static int push_index_table(lua_State *L, int idx)
{
    if (!lua_getmetatable(L, idx)) return 0;
    lua_pushliteral(L, "__index");
    lua_rawget(L, -2);                               /* stack: mt, __index */
    lua_remove(L, -2);
    if (lua_type(L, -1) == LUA_TTABLE) return 1;
    lua_pop(L, 1);
    return 0;
}

/* is the value at idx a vrsh object (its metatable registered as
 * registry[__name], __name "vrsh.*") whose __index is a C function?  Then
 * that accessor is vrsh's own and is run (protected) to read a field:
 * res.axles, t.KT1.  Pushes the type name ("result") and returns 1. */
static int push_vrsh_type(lua_State *L, int idx)
{
    idx = lua_absindex(L, idx);
    if (!lua_getmetatable(L, idx)) return 0;                 /* stack: mt */
    int ok = 0;
    lua_pushliteral(L, "__name");
    if (lua_rawget(L, -2) == LUA_TSTRING && strncmp(lua_tostring(L, -1), "vrsh.", 5) == 0) {
        lua_pushvalue(L, -1);
        lua_rawget(L, LUA_REGISTRYINDEX);                    /* stack: mt, name, registered */
        ok = lua_rawequal(L, -1, -3);
        lua_pop(L, 1);
    }
    if (ok) {
        lua_pushstring(L, lua_tostring(L, -1) + 5);
        lua_replace(L, -3);                                  /* stack: type, name */
        lua_pop(L, 1);
        return 1;
    }
    lua_pop(L, 2);
    return 0;
}

static int call_index(lua_State *L)                          /* (f, obj, key) -> f(obj, key) */
{
    lua_call(L, 2, 1);
    return 1;
}

/* push v[key] for the value at idx and the key on the stack top (popped)
 * without metamethods, except a vrsh object's own C accessor; nil if unknown */
static void safe_get(lua_State *L, int idx)
{
    idx = lua_absindex(L, idx);
    int key = lua_gettop(L);
    lua_pushvalue(L, idx);                                   /* stack: key, cur */
    for (int depth = 0; depth <= CHAIN_MAX; depth++) {
        if (lua_type(L, -1) == LUA_TTABLE) {
            lua_pushvalue(L, key);
            if (lua_rawget(L, -2) != LUA_TNIL) { lua_remove(L, -2); lua_remove(L, key); return; }
            lua_pop(L, 1);
        }
        if (lua_type(L, -1) == LUA_TUSERDATA && push_vrsh_type(L, -1)) {
            lua_pop(L, 1);
            if (luaL_getmetafield(L, -1, "__index") == LUA_TFUNCTION && lua_iscfunction(L, -1)) {
                lua_pushcfunction(L, call_index);
                lua_insert(L, -2);                           /* stack: key, cur, call, f */
                lua_pushvalue(L, -3);
                lua_pushvalue(L, key);
                if (lua_pcall(L, 3, 1, 0) == LUA_OK) { lua_remove(L, -2); lua_remove(L, key); return; }
            }
            lua_pop(L, 1);
        }
        if (!push_index_table(L, -1)) break;
        lua_remove(L, -2);                                   /* stack: key, next table in the chain */
    }
    lua_pop(L, 1);
    lua_remove(L, key);
    lua_pushnil(L);
}

/* names[name] = type of its value (-1 when unknown) for names matching prefix */
static void add_name(lua_State *L, int names, const char *s, size_t len, int type,
                     const char *prefix, size_t plen)
{
    if (!is_name(s, len) || len < plen || memcmp(s, prefix, plen) != 0) return;
    lua_pushlstring(L, s, len);
    if (lua_rawget(L, names) != LUA_TNIL) { lua_pop(L, 1); return; }   /* first one wins */
    lua_pop(L, 1);
    lua_pushlstring(L, s, len);
    lua_pushinteger(L, type);
    lua_rawset(L, names);
}

static void add_keys(lua_State *L, int names, int t, int methods_only, int skip_meta,
                     const char *prefix, size_t plen)
{
    lua_pushnil(L);
    while (lua_next(L, t)) {                         /* stack: key, value */
        if (lua_type(L, -2) == LUA_TSTRING) {
            size_t len;
            const char *s = lua_tolstring(L, -2, &len);
            int ty = lua_type(L, -1);
            if (ty == LUA_TTABLE && lua_getmetatable(L, -1)) {   /* callable table */
                lua_pushliteral(L, "__call");
                if (lua_rawget(L, -2) != LUA_TNIL) ty = LUA_TFUNCTION;
                lua_pop(L, 2);
            }
            if (!(skip_meta && len >= 2 && s[0] == '_' && s[1] == '_')
                && (!methods_only || ty == LUA_TFUNCTION))
                add_name(L, names, s, len, ty, prefix, plen);
        }
        lua_pop(L, 1);
    }
}

static int rawfield_type(lua_State *L, int idx, const char *field)
{
    idx = lua_absindex(L, idx);
    lua_pushstring(L, field);
    int t = lua_rawget(L, idx);
    lua_pop(L, 1);
    return t;
}

/* the names listed in t[field] (t at idx), read raw: the strings of an
 * array ({"KT1", "KT2"}) and the string keys of a map ({scale = f}) */
static void add_list(lua_State *L, int names, int idx, const char *field, int type,
                     const char *prefix, size_t plen)
{
    idx = lua_absindex(L, idx);
    lua_pushstring(L, field);
    if (lua_rawget(L, idx) == LUA_TTABLE) {
        int c = lua_gettop(L);
        lua_pushnil(L);
        while (lua_next(L, c)) {                     /* stack: list, key, value */
            size_t len;
            if (lua_type(L, -2) == LUA_TSTRING) {
                const char *s = lua_tolstring(L, -2, &len);
                add_name(L, names, s, len, type != -1 ? type : lua_type(L, -1), prefix, plen);
            } else if (lua_type(L, -1) == LUA_TSTRING) {
                const char *s = lua_tolstring(L, -1, &len);
                add_name(L, names, s, len, type, prefix, plen);
            }
            lua_pop(L, 1);
        }
    }
    lua_pop(L, 1);
}

/* every name reachable from the value at idx: its own keys (tables), its
 * metatable's __complete names, and the keys of its __index tables */
static void add_members(lua_State *L, int names, int idx, int methods_only,
                        const char *prefix, size_t plen)
{
    idx = lua_absindex(L, idx);
    if (lua_type(L, idx) == LUA_TTABLE)
        add_keys(L, names, idx, methods_only, 0, prefix, plen);
    lua_pushvalue(L, idx);
    for (int depth = 0; depth < CHAIN_MAX; depth++) {
        int cur = lua_gettop(L);
        if (!lua_getmetatable(L, cur)) break;       /* stack: cur, mt */
        /* after '.', the __complete names; after ':', the __methods names,
         * or the __complete ones when methods hide behind an __index function */
        const char *list = "__complete";
        if (methods_only) {
            if (rawfield_type(L, -1, "__methods") == LUA_TTABLE) list = "__methods";
            else if (rawfield_type(L, -1, "__index") != LUA_TFUNCTION) list = NULL;
        }
        if (list)   /* what follows ':' is a method: a function */
            add_list(L, names, -1, list, methods_only ? LUA_TFUNCTION : -1, prefix, plen);
        lua_pushliteral(L, "__index");
        if (lua_rawget(L, -2) != LUA_TTABLE) { lua_pop(L, 2); break; }
        add_keys(L, names, lua_gettop(L), methods_only, 1, prefix, plen);
        lua_remove(L, -2);                           /* stack: cur, __index */
        lua_remove(L, -2);
    }
    lua_settop(L, idx);
}

/* Walk the expression t[0..len) from the globals: names, .name, :name,
 * [integer] and ["string"].  full = 0: up to its last separator; pushes the
 * value there (nil when unknown or not a path) and returns the offset of
 * the partial name after it, *sep the separator ('.', ':', 0 at the start).
 * full = 1: the whole expression; pushes its value. */
static size_t walk(lua_State *L, const char *t, size_t len, int full, char *sep)
{
    *sep = 0;
    lua_rawgeti(L, LUA_REGISTRYINDEX, LUA_RIDX_GLOBALS);
    int cur = lua_gettop(L);
    size_t i = 0, j = 0;
    while (j < len && is_name(t + j, 1)) j++;
    if (j == len && !full) return 0;                             /* a global's name */
    if (j == 0) goto none;
    lua_pushlstring(L, t, j);
    safe_get(L, cur);
    lua_replace(L, cur);
    i = j;
    while (i < len) {
        char c = t[i];
        if (c == '.' || c == ':') {
            j = i + 1;
            while (j < len && is_name(t + j, 1)) j++;
            if (j == len && !full) { *sep = c; return i + 1; }
            if (c == ':' || j == i + 1) goto none;
            lua_pushlstring(L, t + i + 1, j - i - 1);
        } else if (c == '[') {
            j = i + 1;
            if (j < len && (t[j] == '"' || t[j] == '\'')) {
                size_t q = j + 1;
                while (q < len && t[q] != t[j] && t[q] != '\\') q++;
                if (q + 1 >= len || t[q] != t[j] || t[q + 1] != ']') goto none;
                lua_pushlstring(L, t + j + 1, q - j - 1);
                j = q + 2;
            } else {
                lua_Integer k = 0;
                size_t q = j;
                while (q < len && t[q] >= '0' && t[q] <= '9' && q - j < 15) k = 10 * k + (t[q++] - '0');
                if (q == j || q >= len || t[q] != ']') goto none;
                lua_pushinteger(L, k);
                j = q + 1;
            }
        } else goto none;
        safe_get(L, cur);
        lua_replace(L, cur);
        if (lua_isnil(L, cur)) goto none;
        i = j;
    }
    if (full) return len;
none:
    lua_settop(L, cur);
    lua_pushnil(L);
    lua_replace(L, cur);
    return len;
}

/* push the canonical name of the called expression t[0..len) for the
 * option and string tables: the text itself ("road.iso8608"), or for a
 * method of a vrsh object the type's ("r:psd" -> "road:psd") */
static void push_callee(lua_State *L, const char *t, size_t len)
{
    const char *colon = NULL;
    for (size_t i = 0; i < len; i++) if (t[i] == ':') colon = t + i;
    if (colon) {
        char sep;
        walk(L, t, (size_t)(colon - t), 1, &sep);
        if (push_vrsh_type(L, -1)) {
            lua_pushlstring(L, colon, len - (size_t)(colon - t));
            lua_concat(L, 2);
            lua_remove(L, -2);
            return;
        }
        lua_pop(L, 1);
    }
    lua_pushlstring(L, t, len);
}

/* the names of list (a table at idx: strings, or records with .name) that
 * start with prefix, into names with the given type */
static void add_strings(lua_State *L, int names, int idx, int type, const char *prefix, size_t plen)
{
    idx = lua_absindex(L, idx);
    if (lua_type(L, idx) != LUA_TTABLE) return;
    for (lua_Integer i = 1; lua_rawgeti(L, idx, i) != LUA_TNIL; i++) {
        if (lua_type(L, -1) == LUA_TTABLE) { lua_pushliteral(L, "name"); lua_rawget(L, -2); lua_remove(L, -2); }
        size_t len;
        const char *v = lua_type(L, -1) == LUA_TSTRING ? lua_tolstring(L, -1, &len) : NULL;
        if (v && len >= plen && memcmp(v, prefix, plen) == 0) {
            lua_pushvalue(L, -1);
            lua_pushinteger(L, type);
            lua_rawset(L, names);
        }
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
}

enum { TYPE_KEYWORD = -2, TYPE_OPTION = -3, TYPE_QUOTED = -4 };

/* the option names of the call callee's argument arg (vrsh.options, raw) */
static void add_options(lua_State *L, int names, const char *callee, int arg, const char *prefix, size_t plen)
{
    lua_rawgeti(L, LUA_REGISTRYINDEX, LUA_RIDX_GLOBALS);
    lua_pushliteral(L, "vrsh");
    if (lua_rawget(L, -2) == LUA_TTABLE) {
        lua_pushliteral(L, "options");
        if (lua_rawget(L, -2) == LUA_TTABLE) {
            lua_pushstring(L, callee);
            if (lua_rawget(L, -2) == LUA_TTABLE) {
                lua_rawgeti(L, -1, arg);
                add_strings(L, names, -1, TYPE_OPTION, prefix, plen);
            }
            lua_pop(L, 1);
        }
        lua_pop(L, 1);
    }
    lua_pop(L, 2);
}

/* (f, args...) -> f's first result, or nil on any error */
static void call_quiet(lua_State *L, int nargs)
{
    if (lua_pcall(L, nargs, 1, 0) != LUA_OK) { lua_pop(L, 1); lua_pushnil(L); }
}

/* the names a string argument can take: help "topics", res:series("columns"),
 * truck.new("vehicles"); 0 when the string is something else (a file name) */
static int add_string_names(lua_State *L, int names, const char *line, const Cursor *c, const char *prefix, size_t plen)
{
    size_t clen = c->callee_end - c->callee;
    if (clen == 0) return 0;
    push_callee(L, line + c->callee, clen);
    const char *callee = lua_tostring(L, -1);
    int known = 1;
    if (strcmp(callee, "help") == 0 && c->arg == 1) {
        lua_getglobal(L, "require");
        lua_pushliteral(L, "vrsh.help");
        call_quiet(L, 1);
        if (lua_type(L, -1) == LUA_TTABLE) {
            lua_getfield(L, -1, "names");
            call_quiet(L, 0);
            add_strings(L, names, -1, TYPE_QUOTED, prefix, plen);
            lua_pop(L, 1);
        }
        lua_pop(L, 1);
    } else if ((strcmp(callee, "result:series") == 0 || strcmp(callee, "result:psd") == 0) && c->arg == 1) {
        const char *colon = line + c->callee;
        for (size_t i = 0; i < clen; i++) if (line[c->callee + i] == ':') colon = line + c->callee + i;
        int top = lua_gettop(L);
        char sep;
        walk(L, line + c->callee, (size_t)(colon - (line + c->callee)), 1, &sep);   /* top + 1: the result */
        if (luaL_getmetafield(L, top + 1, "__methods") == LUA_TTABLE) {
            lua_pushliteral(L, "columns");
            lua_rawget(L, -2);
            if (lua_iscfunction(L, -1)) {
                lua_pushvalue(L, top + 1);
                call_quiet(L, 1);
                add_strings(L, names, -1, TYPE_QUOTED, prefix, plen);
            }
        }
        lua_settop(L, top);
    } else if (strcmp(callee, "truck.new") == 0 && c->arg == 1) {
        char sep;
        walk(L, "truck.library", 13, 1, &sep);
        if (lua_iscfunction(L, -1)) {
            call_quiet(L, 0);
            add_strings(L, names, -1, TYPE_QUOTED, prefix, plen);
        }
        lua_pop(L, 1);
    } else known = 0;
    lua_pop(L, 1);
    return known;
}

/* (line) -> sorted completions of the word at its end, their types, the
 * word's start (0-based) and what it is: "expr", "key", "string", "files"
 * (a string of no known kind: file names are readline's) or "none" */
static int complete_collect(lua_State *L)
{
    size_t n;
    const char *line = luaL_checklstring(L, 1, &n);
    lua_settop(L, 1);
    lua_newtable(L);                                 /* 2: names */
    Cursor c;
    cursor_find(line, n, &c);
    const char *kind = c.kind == CUR_NONE ? "none" : c.kind == CUR_STRING ? "string" : "expr";
    const char *text = line + c.word;
    size_t tlen = n - c.word, head = 0;
    if (c.kind == CUR_STRING) {
        if (!add_string_names(L, 2, line, &c, text, tlen)) kind = "files";
    } else if (c.kind == CUR_KEY) {
        push_callee(L, line + c.callee, c.callee_end - c.callee);
        add_options(L, 2, lua_tostring(L, -1), c.arg, text, tlen);
        lua_pop(L, 1);
        lua_pushnil(L);
        if (lua_next(L, 2)) { lua_pop(L, 2); kind = "key"; }   /* none: the word may be a value */
    }
    if (strcmp(kind, "expr") == 0) {
        char sep;
        head = walk(L, text, tlen, 0, &sep);         /* 3: the value reached */
        const char *partial = text + head;
        size_t plen = tlen - head;
        if (!lua_isnil(L, 3)) {
            add_members(L, 2, 3, sep == ':', partial, plen);
            if (sep == 0)
                for (int k = 0; keywords[k]; k++)
                    add_name(L, 2, keywords[k], strlen(keywords[k]), TYPE_KEYWORD, partial, plen);
        }
    }
    lua_settop(L, 2);
    /* sort the names into an array of full completions */
    lua_newtable(L);                                 /* 3: result */
    lua_newtable(L);                                 /* 4: types */
    int cnt = 0;
    lua_pushnil(L);
    while (lua_next(L, 2)) {
        lua_pushvalue(L, -2);
        lua_rawseti(L, 3, ++cnt);
        lua_rawseti(L, 4, cnt);
    }
    /* insertion sort keeps this free of table.sort (which a user could replace) */
    for (int i = 2; i <= cnt; i++) {
        for (int j = i; j > 1; j--) {
            lua_rawgeti(L, 3, j - 1);
            lua_rawgeti(L, 3, j);
            if (strcmp(lua_tostring(L, -2), lua_tostring(L, -1)) <= 0) { lua_pop(L, 2); break; }
            lua_rawseti(L, 3, j - 1);
            lua_rawseti(L, 3, j);
            lua_rawgeti(L, 4, j - 1);
            lua_rawgeti(L, 4, j);
            lua_rawseti(L, 4, j - 1);
            lua_rawseti(L, 4, j);
        }
    }
    for (int i = 1; i <= cnt; i++) {
        lua_pushlstring(L, text, head);
        lua_rawgeti(L, 3, i);
        lua_concat(L, 2);
        lua_rawseti(L, 3, i);
    }
    lua_pushinteger(L, (lua_Integer)c.word);
    lua_pushstring(L, kind);
    return 4;
}

/* vrsh.complete(line) -> array of the completions of the word at its end */
static int l_complete(lua_State *L)
{
    if (lua_type(L, 1) != LUA_TSTRING)
        return luaL_error(L, "vrsh.complete: text must be a string (got %s)", luaL_typename(L, 1));
    lua_settop(L, 1);
    lua_pushcfunction(L, complete_collect);
    lua_insert(L, 1);
    lua_call(L, 1, 1);
    return 1;
}

/* ---- readline -------------------------------------------------------- */

static char *dup_string(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

/* what attempt_completion hands to collect_matches and gets back */
typedef struct Matches {
    const char *line;  /* the line up to the cursor */
    size_t len, start; /* its length; where readline's word starts */
    char **m;          /* readline's array: m[0] the substitution, then the matches */
    int n;             /* entries m[1..n] (freed by the caller, also on an error) */
    int ok, files, whole;   /* files: let readline complete file names; whole: list whole matches */
} Matches;

/* (Matches *) -> nothing: the candidates for c->line copied into malloc'd
 * memory, rebased from the word vrsh finds (res.axles[2].d) to readline's
 * (its word break characters end words at '[').  All the Lua work of a TAB
 * press happens here, under lua_pcall: readline's callback is outside
 * protected mode, where a Lua error (out of memory, say) would abort the
 * process or unwind through readline */
static int collect_matches(lua_State *L)
{
    Matches *c = (Matches *)lua_touserdata(L, 1);
    lua_settop(L, 0);
    lua_pushcfunction(L, complete_collect);
    lua_pushlstring(L, c->line, c->len);
    lua_call(L, 1, 4);                               /* 1: names, 2: types, 3: word start, 4: kind */
    const char *kind = lua_tostring(L, 4);
    if (strcmp(kind, "files") == 0) { c->files = 1; c->ok = 1; return 0; }
    c->whole = strcmp(kind, "expr") != 0;
    size_t ws = (size_t)lua_tointeger(L, 3);
    int n = (int)lua_rawlen(L, 1);
    if (n == 0) return 0;
    if ((c->m = calloc((size_t)n + 2, sizeof *c->m)) == NULL) return 0;
    c->n = n;
    for (int i = 1; i <= n; i++) {
        lua_rawgeti(L, 1, i);
        size_t ml;
        const char *m = lua_tolstring(L, -1, &ml);
        /* readline replaces line[start..]: drop or add what lies between */
        if (ws <= c->start) {
            size_t cut = c->start - ws;
            if (cut > ml) cut = ml;
            lua_pushstring(L, m + cut);
        } else {
            lua_pushlstring(L, c->line + c->start, ws - c->start);
            lua_pushvalue(L, -2);
            lua_concat(L, 2);
        }
        c->m[i] = dup_string(lua_tostring(L, -1));
        lua_pop(L, 2);
        if (c->m[i] == NULL) return 0;
    }
    if (n == 1) {
        /* a single match: add what naturally comes next (a string's closing
         * quote is readline's) */
        lua_rawgeti(L, 2, 1);
        int ty = (int)lua_tointeger(L, -1);
        lua_pop(L, 1);
        const char *suffix = ty == LUA_TFUNCTION ? "(" : ty == LUA_TTABLE ? "." : ty == TYPE_KEYWORD ? " "
                           : ty == TYPE_OPTION ? " = " : "";
        char *s = malloc(strlen(c->m[1]) + 4);
        if (s == NULL) return 0;
        strcpy(s, c->m[1]);
        strcat(s, suffix);
        c->m[0] = s;
    } else {
        /* m[0] is the longest common prefix */
        size_t common = strlen(c->m[1]);
        for (int i = 2; i <= n; i++) {
            size_t k = 0;
            while (k < common && c->m[i][k] == c->m[1][k]) k++;
            common = k;
        }
        if ((c->m[0] = malloc(common + 1)) == NULL) return 0;
        memcpy(c->m[0], c->m[1], common);
        c->m[0][common] = '\0';
    }
    c->ok = 1;
    return 0;
}

static int list_whole;                               /* the last completion's kind, for the listing */

static char **attempt_completion(const char *text, int start, int end)
{
    lua_State *L = complete_L;
    (void)text;
    rl_completion_append_character = '\0';
    if (L == NULL || !lua_checkstack(L, 2) || start < 0 || end < start) return NULL;
    Matches c = { rl_line_buffer, (size_t)end, (size_t)start, NULL, 0, 0, 0, 0 };
    int top = lua_gettop(L);
    /* neither push allocates, so nothing before the pcall can raise */
    lua_pushcfunction(L, collect_matches);
    lua_pushlightuserdata(L, &c);
    int status = lua_pcall(L, 1, 0, 0);
    lua_settop(L, top);                              /* also drops an error message */
    if (status == LUA_OK && c.ok && c.files) return NULL;   /* readline completes the file name */
    rl_attempted_completion_over = 1;
    if (status != LUA_OK || !c.ok) {                 /* any error: no completions */
        if (c.m) for (int i = 0; i <= c.n; i++) free(c.m[i]);
        free(c.m);
        return NULL;
    }
    list_whole = c.whole;
    if (c.n == 1) { free(c.m[1]); c.m[1] = NULL; }
    return c.m;
}

/* list matches by their last name only: "format  find", not "string.format ...";
 * option names and strings whole */
static void display_matches(char **matches, int n, int maxlen)
{
    const char *sep = NULL;
    if (!list_whole) for (const char *p = matches[1]; *p; p++) if (*p == '.' || *p == ':') sep = p;
    size_t cut = sep ? (size_t)(sep - matches[1]) + 1 : 0;
    char **shown = calloc((size_t)n + 2, sizeof *shown);
    if (shown == NULL) { rl_display_match_list(matches, n, maxlen); rl_forced_update_display(); return; }
    shown[0] = matches[0];
    for (int i = 1; i <= n; i++) shown[i] = matches[i] + (strlen(matches[i]) >= cut ? cut : 0);
    rl_display_match_list(shown, n, maxlen - (int)cut);
    free(shown);
    rl_forced_update_display();
}

static char word_breaks[] = " \t\n\"\\'`@$><=;|&{(,+-*/%^#~[]!";
static char no_breaks[] = "";

/* inside a string the whole of it up to the cursor is the word, so that
 * "/tmp/x" and "~/x" complete as file names (a '/' or '~' after the quote
 * would otherwise start a word of its own) */
static char *word_break_hook(void)
{
    Cursor c;
    cursor_find(rl_line_buffer, (size_t)rl_point, &c);
    return c.kind == CUR_STRING ? no_breaks : word_breaks;
}

void vrsh_complete_setup(lua_State *L)
{
    complete_L = L;
    rl_attempted_completion_function = attempt_completion;
    rl_completion_display_matches_hook = display_matches;
    /* '.' and ':' are part of the word, so "road.is" completes as a path */
    rl_completer_word_break_characters = word_breaks;
    rl_completion_word_break_hook = word_break_hook;
    rl_completer_quote_characters = "\"'";
    rl_completion_query_items = 200;
}

int vrsh_open_complete(lua_State *L)
{
    vrsh_pushvrsh(L);
    lua_pushcfunction(L, l_complete);
    lua_setfield(L, -2, "complete");
    lua_pop(L, 1);
    return 0;
}
