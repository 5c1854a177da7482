/* l_libs.c — installs the standard libraries, vrsh's bindings and its
 * embedded Lua modules into a fresh state. */
#include "vrsh.h"
#include "host.h"
#include <lualib.h>
#include <stdio.h>
#include <string.h>

/* package.searchers entry: require "vrsh.X" loads the embedded lua/X.lua */
static int searcher_embedded(lua_State *L)
{
    const char *name = luaL_checkstring(L, 1);
    char path[256];
    if (strncmp(name, "vrsh.", 5) != 0) {
        lua_pushfstring(L, "no embedded module '%s' (vrsh's own are vrsh.*)", name);
        return 1;
    }
    snprintf(path, sizeof path, "lua/%s.lua", name + 5);
    size_t len;
    const char *src = vrsh_embedded(path, &len);
    if (!src) { lua_pushfstring(L, "no embedded module '%s'", path); return 1; }
    char chunk[300];
    snprintf(chunk, sizeof chunk, "@%s", path);
    if (luaL_loadbuffer(L, src, len, chunk) != LUA_OK) return lua_error(L);
    lua_pushstring(L, path);
    return 2;
}

int vrsh_openlibs(lua_State *L)
{
    luaL_openlibs(L);
    vrsh_open_truck(L);
    vrsh_open_linear(L);
    vrsh_open_road(L);
    vrsh_open_sim(L);
    vrsh_open_batch(L);
    vrsh_open_fleet(L);
    vrsh_open_print(L);
    vrsh_open_complete(L);
    vrsh_open_host(L);
    /* put the embedded searcher right after the preload searcher */
    lua_getglobal(L, "package");
    lua_getfield(L, -1, "searchers");              /* stack: package, searchers */
    lua_Integer n = luaL_len(L, -1);
    for (lua_Integer i = n; i >= 2; i--) { lua_rawgeti(L, -1, i); lua_rawseti(L, -2, i + 1); }
    lua_pushcfunction(L, searcher_embedded);
    lua_rawseti(L, -2, 2);
    lua_pop(L, 2);
    size_t len;
    const char *init = vrsh_embedded("lua/init.lua", &len);
    if (init) {
        if (luaL_loadbuffer(L, init, len, "@lua/init.lua") != LUA_OK) return lua_error(L);
        lua_call(L, 0, 0);
    }
    return 0;
}
