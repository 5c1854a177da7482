/* l_host.c — small host services for Lua: vrsh.embedded(name) returns a
 * file compiled into the binary (lua/help.lua reads the manual with it),
 * vrsh.terminal() the size of the terminal, vrsh.page(text) shows a long
 * text through a pager in the session, vrsh.clock() a wall clock,
 * vrsh.cores() the processor count and vrsh.interrupted() a pending Ctrl-C. */
#include "vrsh.h"
#include "host.h"
#include "cluster.h"
#include "names.h"
#include "interrupt.h"
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

/* vrsh.clock() -> seconds of a monotonic wall clock (os.clock is CPU time,
 * summed over the worker threads of a batch) */
static int l_clock(lua_State *L)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    lua_pushnumber(L, (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec);
    return 1;
}

/* vrsh.interrupted() -> whether a Ctrl-C is pending (progress displays
 * leave their line as it is then, for the "interrupted" that follows) */
static int l_interrupted(lua_State *L)
{
    lua_pushboolean(L, vrsh_interrupted());
    return 1;
}

/* vrsh.cores() -> the number of online processors (simulate_batch's default) */
static int l_cores(lua_State *L)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    lua_pushinteger(L, n > 0 ? n : 1);
    return 1;
}

/* vrsh.embedded(name) -> contents or nil; vrsh.embedded() -> array of names */
static int l_embedded(lua_State *L)
{
    if (lua_isnoneornil(L, 1)) {
        lua_newtable(L);
        for (int i = 0; vrsh_embedded_name(i); i++) {
            lua_pushstring(L, vrsh_embedded_name(i));
            lua_rawseti(L, -2, i + 1);
        }
        return 1;
    }
    size_t len;
    const char *data = vrsh_embedded(luaL_checkstring(L, 1), &len);
    if (data == NULL) lua_pushnil(L);
    else lua_pushlstring(L, data, len);
    return 1;
}

/* vrsh.terminal() -> rows, columns of the terminal on stdout, or nil */
static int l_terminal(lua_State *L)
{
    struct winsize ws;
    if (!isatty(STDOUT_FILENO) || ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) != 0 || ws.ws_row == 0) {
        lua_pushnil(L);
        return 1;
    }
    lua_pushinteger(L, ws.ws_row);
    lua_pushinteger(L, ws.ws_col);
    return 2;
}

/* is prog (a bare name) an executable on PATH? */
static int on_path(const char *prog)
{
    const char *path = getenv("PATH");
    char buf[4096];
    if (path == NULL) return 0;
    while (*path) {
        size_t n = strcspn(path, ":");
        if (n > 0 && n + strlen(prog) + 2 < sizeof buf) {
            memcpy(buf, path, n);
            buf[n] = '/';
            strcpy(buf + n + 1, prog);
            if (access(buf, X_OK) == 0) return 1;
        }
        path += n + (path[n] == ':');
    }
    return 0;
}

/* In the session on a terminal, a text taller than the screen goes through
 * $PAGER (default "less -FRX" when less exists; PAGER="" turns paging
 * off); otherwise it is written to stdout */
void vrsh_page(lua_State *L, const char *text, size_t len)
{
    const char *pager = getenv("PAGER");
    int lines = 0;
    for (size_t i = 0; i < len; i++) lines += text[i] == '\n';
    struct winsize ws;
    int tall = isatty(STDIN_FILENO) && isatty(STDOUT_FILENO)
            && ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_row > 0
            && lines + 1 >= ws.ws_row;
    if (pager == NULL) pager = on_path("less") ? "less -FRX" : NULL;
    if (!tall || !vrsh_interactive(L) || pager == NULL || *pager == '\0') {
        fwrite(text, 1, len, stdout);
        fflush(stdout);
        return;
    }
    fflush(stdout);
    /* the pager owns Ctrl-C while it runs, as system() would arrange; and
     * quitting it before the end of a text larger than the pipe must not
     * kill the session with SIGPIPE (the write just fails) */
    struct sigaction ign, old, oldpipe;
    ign.sa_handler = SIG_IGN;
    sigemptyset(&ign.sa_mask);
    ign.sa_flags = 0;
    sigaction(SIGINT, &ign, &old);
    sigaction(SIGPIPE, &ign, &oldpipe);
    FILE *p = popen(pager, "w");
    if (p == NULL) {
        sigaction(SIGINT, &old, NULL);
        sigaction(SIGPIPE, &oldpipe, NULL);
        fwrite(text, 1, len, stdout);
        fflush(stdout);
        return;
    }
    fwrite(text, 1, len, p);
    pclose(p);
    sigaction(SIGINT, &old, NULL);
    sigaction(SIGPIPE, &oldpipe, NULL);
    vrsh_interrupt_clear();
}

/* vrsh.rank(), vrsh.size(): this process's place on a cluster (0 and 1
 * without MPI) */
static int l_rank(lua_State *L) { lua_pushinteger(L, cluster_rank()); return 1; }
static int l_size(lua_State *L) { lua_pushinteger(L, cluster_size()); return 1; }

/* vrsh.closest(name, candidates [, max [, limit]]) -> {names}: the
 * candidates (a list, or the keys of a table) nearest to name, best first
 * (names.c: the one "did you mean" of every message) */
static int l_closest(lua_State *L)
{
    const char *name = luaL_checkstring(L, 1);
    luaL_checktype(L, 2, LUA_TTABLE);
    int max = (int)luaL_optinteger(L, 3, 1);
    lua_Number lim = luaL_optnumber(L, 4, -1);
    luaL_argcheck(L, max >= 1 && max <= 100, 3, "must be 1 .. 100");
    /* the candidates as C strings, kept alive by a table on the stack */
    lua_newtable(L);
    int list = lua_gettop(L), n = 0;
    lua_Integer len = (lua_Integer)lua_rawlen(L, 2);
    if (len > 0) {
        for (lua_Integer i = 1; i <= len && n < 4096; i++)
            if (lua_rawgeti(L, 2, i) == LUA_TSTRING) lua_rawseti(L, list, ++n); else lua_pop(L, 1);
    } else {
        lua_pushnil(L);
        while (lua_next(L, 2) && n < 4096) {
            lua_pop(L, 1);
            if (lua_type(L, -1) == LUA_TSTRING) { lua_pushvalue(L, -1); lua_rawseti(L, list, ++n); }
        }
    }
    const char **names = lua_newuserdatauv(L, (size_t)(n + 1) * sizeof *names, 0);
    for (int i = 0; i < n; i++) { lua_rawgeti(L, list, i + 1); names[i] = lua_tostring(L, -1); lua_pop(L, 1); }
    size_t cap = (size_t)max * 68 + 1;
    char *buf = lua_newuserdatauv(L, cap, 0);
    int limit = lim < 0 ? -1 : lim > 1e6 ? 1000000 : (int)lim;
    int found = limit < 0 ? names_closest(name, names, sizeof names[0], n, max, buf, cap)
                          : names_closest_within(name, names, sizeof names[0], n, max, limit, buf, cap);
    lua_createtable(L, found, 0);
    /* split "a, b, c" back into names: the candidates' own strings */
    const char *p = buf;
    for (int k = 1; k <= found && *p; k++) {
        const char *q = strstr(p, ", ");
        size_t l = q ? (size_t)(q - p) : strlen(p);
        lua_pushlstring(L, p, l);
        lua_rawseti(L, -2, k);
        p += l + (q ? 2 : 0);
    }
    return 1;
}

/* vrsh.names_distance(a, b) -> the edit distance closest() ranks by */
static int l_names_distance(lua_State *L)
{
    lua_pushinteger(L, names_distance(luaL_checkstring(L, 1), luaL_checkstring(L, 2)));
    return 1;
}

/* vrsh.page(text) */
static int l_page(lua_State *L)
{
    size_t len;
    const char *text = luaL_checklstring(L, 1, &len);
    vrsh_page(L, text, len);
    return 0;
}

/* vrsh.shortest(x) -> string: report.number's shortest "%.Ng" (N = 15, 16,
 * 17) that reads back as x, integers as "%d", nan, inf, -inf; the same
 * formats and strtod that string.format and tonumber use, in one C call
 * (report.csv and the plots format every number with it: the Lua form,
 * up to three string.format and a tonumber a number, took most of the
 * 0.3 s fig5_forces.csv cost) */
static int l_shortest(lua_State *L)
{
    char b[64];
    if (lua_isinteger(L, 1)) {
        snprintf(b, sizeof b, LUA_INTEGER_FMT, (LUAI_UACINT)lua_tointeger(L, 1));
        lua_pushstring(L, b);
        return 1;
    }
    if (lua_type(L, 1) != LUA_TNUMBER)
        return luaL_error(L, "vrsh.shortest: argument must be a number (got %s)", luaL_typename(L, 1));
    double v = lua_tonumber(L, 1);
    if (v != v) { lua_pushliteral(L, "nan"); return 1; }
    if (v == HUGE_VAL) { lua_pushliteral(L, "inf"); return 1; }
    if (v == -HUGE_VAL) { lua_pushliteral(L, "-inf"); return 1; }
    for (int p = 15; p <= 17; p++) {
        snprintf(b, sizeof b, "%.*g", p, v);
        if (p == 17 || strtod(b, NULL) == v) break;
    }
    lua_pushstring(L, b);
    return 1;
}

static const luaL_Reg host_funcs[] = {
    { "embedded", l_embedded }, { "terminal", l_terminal }, { "page", l_page }, { "clock", l_clock },
    { "cores", l_cores }, { "interrupted", l_interrupted }, { "rank", l_rank }, { "closest", l_closest },
    { "names_distance", l_names_distance }, { "size", l_size },
    { "shortest", l_shortest }, { NULL, NULL }
};

int vrsh_open_host(lua_State *L)
{
    vrsh_pushvrsh(L);
    luaL_setfuncs(L, host_funcs, 0);
    lua_pop(L, 1);
    return 0;
}
