/* l_road.h — what the road bindings share (l_road.c: constructors and
 * analysis; l_road_io.c: road.load and r:save).  Not part of vrsh.h: only
 * these two files see it. */
#ifndef VRSH_L_ROAD_H
#define VRSH_L_ROAD_H
#include "vrsh.h"

struct Road;

/* push a new, empty road userdata and return its slot: the caller stores
 * the road it builds there (allocate first, then build, so that a Lua
 * error meanwhile leaks nothing) */
struct Road **vrsh_road_slot(lua_State *L);

/* string option t[key] from a NULL-terminated list, def when absent; its
 * index, or a Lua error listing the allowed values (with "did you mean") */
int vrsh_road_choice(lua_State *L, int t, const char *fn, const char *key, const char *def,
                     const char *const list[]);

int vrsh_road_load(lua_State *L);   /* road.load(path [, opts]) */
int vrsh_road_save(lua_State *L);   /* r:save(path [, opts]) */

#endif
