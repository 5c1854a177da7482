/* host.h — the API of the host: the program (main.c), the session
 * (l_repl.c), printing (l_print.c), completion (l_complete.c), the host
 * functions of the `vrsh` table (l_host.c) and the embedded files.  The
 * bindings' API is vrsh.h; the C core includes neither. */
#ifndef VRSH_HOST_H
#define VRSH_HOST_H
#include <stddef.h>
#include <lua.h>

/* The host (main.c, l_repl.c, l_print.c, l_complete.c).  The global table
 * `vrsh` holds version, quiet (-q), interactive (a session runs) and tty
 * (stderr is a terminal); C code asks through these helpers, which read
 * the table, so a script may change them. */
int vrsh_quiet(lua_State *L);        /* no banner, no progress output   */
int vrsh_interactive(lua_State *L);  /* the session runs (or will run)  */
int vrsh_open_print(lua_State *L);   /* l_print.c: pp, vrsh.pp          */
int vrsh_open_complete(lua_State *L);/* l_complete.c: vrsh.complete     */
void vrsh_complete_setup(lua_State *L); /* l_complete.c: readline's TAB  */
int vrsh_open_host(lua_State *L);    /* l_host.c: vrsh.embedded          */
/* l_host.c: write text to stdout, through the pager when the session runs
 * at a terminal and the text is taller than the screen (vrsh.page) */
void vrsh_page(lua_State *L, const char *text, size_t len);
/* l_print.c: push a readable rendering of the value at idx (tables
 * indented, depth- and item-limited, cycles marked); never raises. */
void vrsh_pp_push(lua_State *L, int idx);
/* l_repl.c: the interactive session on stdin; returns when it ends. */
void vrsh_repl(lua_State *L);
/* main.c: run the function on the stack top (with nargs arguments below
 * it) under a traceback handler with Ctrl-C armed; leaves nresults
 * values, or the error message and returns the status.  For top-level
 * commands only: it clears the interrupt flag before and after.
 * vrsh_interrupted_call: whether the last call failed because of Ctrl-C
 * (whatever its message says: "interrupted", "stdin:1: interrupted"). */
int vrsh_docall(lua_State *L, int nargs, int nresults);
int vrsh_interrupted_call(void);

/* build/embedded.c (tools/embed.c): files compiled into the binary, by the
 * path they have in the source tree ("lua/init.lua", "man/vrsh-lua.7"). */
const char *vrsh_embedded(const char *name, size_t *len);
const char *vrsh_embedded_name(int i);

/* l_signals.c: sets the SIGINT handler: each Ctrl-C sets the core's flag
 * (interrupt.h) and calls notify (which must be async-signal-safe; the host
 * uses it to set a Lua hook); Ctrl-C never ends vrsh.  At a terminal, Ctrl-\
 * (SIGQUIT) is the hard stop: the terminal is restored and vrsh dies of the
 * signal. */
void vrsh_interrupt_install(void (*notify)(void));

#endif
