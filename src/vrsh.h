/* vrsh.h — the API of the Lua bindings (l_*.c): their openers and the
 * helpers they share; the host's own API is host.h.  Each binding
 * file (l_*.c) exports one opener; l_libs.c installs them all and the
 * embedded Lua modules.  The C core never includes this header. */
#ifndef VRSH_H
#define VRSH_H
#include <stddef.h>
#include <lua.h>
#include <lauxlib.h>

/* openers: each leaves nothing on the stack and sets its globals */
int vrsh_open_truck(lua_State *L);   /* l_truck.c: global `truck`            */
int vrsh_open_road(lua_State *L);    /* l_road.c:  global `road`             */
int vrsh_open_linear(lua_State *L); /* l_linear.c: t:modes, t:frf, global `spectral` */
int vrsh_open_sim(lua_State *L);     /* l_sim.c:   global `simulate`, results */
int vrsh_open_batch(lua_State *L);   /* l_batch.c: global `simulate_batch` */
int vrsh_open_fleet(lua_State *L);   /* l_fleet.c: global `fleet`            */

/* l_road.c: the road userdata (metatable "vrsh.road"; struct Road is in road.h).
 * checkroad raises a Lua error unless idx holds a live road (toroad returns
 * NULL instead); pushroad hands
 * ownership of r to Lua (freed by __gc). */
struct Road *vrsh_checkroad(lua_State *L, int idx);
struct Road *vrsh_toroad(lua_State *L, int idx);   /* NULL unless a live road */
/* simulate_batch pins (+1) and releases (-1) the road at idx around its
 * worker threads: while pinned, a __gc called by hand frees nothing */
void vrsh_road_hold(lua_State *L, int idx, int delta);
void vrsh_pushroad(lua_State *L, struct Road *r);

/* l_truck.c: the truck userdata (metatable "vrsh.truck").  checkvehicle
 * raises unless idx holds a truck and returns its compiled vehicle (valid
 * while the truck lives and is not changed); checkvehicle_ref takes a
 * reference that the caller drops with vehicle_unref; pushtruck pushes a
 * copy of the truck at idx (sharing its vehicle). */
struct Vehicle;
const struct Vehicle *vrsh_checkvehicle(lua_State *L, int idx);
struct Vehicle *vrsh_checkvehicle_ref(lua_State *L, int idx);
void vrsh_pushtruck(lua_State *L, int idx);

/* l_sim.c: simulate()'s option parser (km/h in, SI out; raises naming fname)
 * and a new result userdata (metatable "vrsh.result") on the stack that keeps
 * the truck and road at those indices alive; shared with l_batch.c so a
 * batch job accepts and returns exactly what simulate() does. */
struct SimOptions;
struct SimResult;
void vrsh_sim_options(lua_State *L, int idx, struct SimOptions *o, const char *fname);
struct SimResult *vrsh_sim_newresult(lua_State *L, int truck_idx, int road_idx);
/* after a run: tell the collector about the record's malloc'd memory, which
 * it cannot see, so records of garbage results are freed at its pace */
void vrsh_sim_account(lua_State *L, const struct SimResult *res);
/* option 'minima' of the option table at optidx for the result at residx
 * of a run of v (after vrsh_sim_options and vrsh_sim_newresult: it sets o's on_sample
 * hook, which reads no state: on_sample_y 0); after the run
 * vrsh_sim_minima_failed is -1 when it ran out of memory */
void vrsh_sim_minima(lua_State *L, int optidx, int residx, const struct Vehicle *v, struct SimOptions *o,
                     const char *fname);
int vrsh_sim_minima_failed(const struct SimResult *res);
/* the same option's values as bytes for the cluster exchange (buf NULL:
 * the length; 0 without the option), and back into a result of a job
 * with the same option (-1: malformed, or out of memory) */
size_t vrsh_sim_minima_pack(const struct SimResult *res, void *buf);
int vrsh_sim_minima_unpack(struct SimResult *res, const void *buf, size_t len);

/* l_util.c: helpers shared by the bindings.  pushvrsh pushes the global
 * table `vrsh` (created when missing); fmtnum formats v with %.6g (for
 * messages: lua_pushfstring has no %g); closest is the name of the
 * NULL-terminated list nearest to s (names_closest), or NULL; checkopts
 * raises unless every key of the table at idx is a string in names:
 * VRSH_OPTS_ONE: "<fn>: unknown option 'k' (did you mean 'x'?)" (or no
 * hint); VRSH_OPTS_LIST: "(did you mean a, b?)" with up to three names,
 * or "(options: a b c)" listing them all. */
enum { VRSH_OPTS_ONE, VRSH_OPTS_LIST };
void vrsh_pushvrsh(lua_State *L);
const char *vrsh_fmtnum(char *buf, size_t len, double v);
const char *vrsh_closest(const char *s, const char *const names[]);
void vrsh_checkopts(lua_State *L, int idx, const char *fn, const char *const names[], int style);
/* setnum sets field k of the table on the stack top to v; pusharray pushes
 * v[0..n-1] as an array */
void vrsh_setnum(lua_State *L, const char *k, double v);
void vrsh_pusharray(lua_State *L, const double *v, size_t n);
/* optfield pushes t[key] of the option table at idx, raw (like checkopts'
 * lua_next: an option is what the table holds, and reading it runs no
 * __index that could free a road being worked on); returns its type */
int vrsh_optfield(lua_State *L, int idx, const char *key);
/* the option checks every binding shares.  optnumber reads option `key` of
 * the table at t (t 0: no table): 0 when absent, 1 with the number in *v,
 * and raises "<fn>: option 'k' must be a number (got string)" for anything
 * else.  checknum raises unless v is finite and within the rule's bounds,
 * naming them: "<fn>: option 'k' must be > 0 and <= 300 km/h (got -5)";
 * rule 0 is [lo, hi], VRSH_LO_OPEN (1) excludes lo, VRSH_HI_OPEN excludes
 * hi ("must be in (0, 1)"), VRSH_ONE_BOUND names only the bound that v
 * breaks ("must be > 0 km/h", "must be <= 300 km/h"); hi HUGE_VAL is no
 * upper bound ("must be >= 0 s").  optnum is the two together (def when
 * absent).  optchoice reads one of the strings of list (def when absent)
 * and returns its index, raising "<fn>: option 'k' must be 'a', 'b' or 'c'
 * (got 'x'; did you mean 'a'?)" */
enum { VRSH_LO_OPEN = 1, VRSH_HI_OPEN = 2, VRSH_ONE_BOUND = 4 };
int vrsh_optnumber(lua_State *L, int t, const char *fn, const char *key, double *v);
void vrsh_checknum(lua_State *L, const char *fn, const char *key, double v, double lo, int rule, double hi,
                   const char *unit);
double vrsh_optnum(lua_State *L, int t, const char *fn, const char *key, double def,
                   double lo, int rule, double hi, const char *unit);
int vrsh_optchoice(lua_State *L, int t, const char *fn, const char *key, const char *def, const char *const list[]);
/* optint: a whole number in lo..hi (def when absent), else "<fn>: option
 * 'k' must be an integer in 1..1024 (got 0.5)" */
lua_Integer vrsh_optint(lua_State *L, int t, const char *fn, const char *key, lua_Integer def,
                        lua_Integer lo, lua_Integer hi);
/* optbool: true or false (def when absent), else "<fn>: option 'k' must be
 * true or false (got number)" */
int vrsh_optbool(lua_State *L, int t, const char *fn, const char *key, int def);

/* addnames: what the session completes on an object and help() names.  To
 * the metatable at mt it adds n names to __complete (the first member, a
 * const char *, of each of n records stride bytes apart: a plain array of
 * names or a table like truck_params) and then meth's names, and meth's
 * functions to __methods (what completes after ':'); each list is created
 * when absent, so another binding can add its methods later.  meth may be
 * NULL. */
void vrsh_addnames(lua_State *L, int mt, const void *names, size_t stride, int n, const luaL_Reg meth[]);

/* l_libs.c: standard libraries, the openers above, the embedded-module
 * searcher (require "vrsh.X" finds lua/X.lua) and lua/init.lua. */
int vrsh_openlibs(lua_State *L);

#endif
