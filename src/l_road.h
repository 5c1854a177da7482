/* l_road.h — what the road bindings share (l_road.c: the userdata and the
 * constructors; l_road_analysis.c: the analysis methods; l_road_io.c:
 * road.load and r:save).  Not part of vrsh.h: only these files see it. */
#ifndef VRSH_L_ROAD_H
#define VRSH_L_ROAD_H
#include "vrsh.h"

struct Road;

/* push a new, empty road userdata and return its slot: the caller stores
 * the road it builds there (allocate first, then build, so that a Lua
 * error meanwhile leaks nothing) */
struct Road **vrsh_road_slot(lua_State *L);

/* r:psd, r:coherence, r:classify, r:iri, r:stats (l_road_analysis.c),
 * methods of the road beside l_road.c's own */
extern const luaL_Reg vrsh_road_analysis[];

int vrsh_road_load(lua_State *L);   /* road.load(path [, opts]) */
int vrsh_road_save(lua_State *L);   /* r:save(path [, opts]) */

#endif
