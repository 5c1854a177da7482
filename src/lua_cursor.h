/* lua_cursor.h — where the cursor is in a line of Lua being typed, for TAB
 * completion: in an expression (where it starts, through a.b, a:b, a[2]
 * and a["k"]), at a key of a table that is a call's argument (the call and
 * which argument: simulate(t, r, {sp and road.iso8608{cl), or inside a
 * string (its quote, and the call it is an argument of: help "sim).
 * Strings, long strings and comments are skipped.  Plain C, no Lua. */
#ifndef VRSH_LUA_CURSOR_H
#define VRSH_LUA_CURSOR_H
#include <stddef.h>

enum { CUR_EXPR, CUR_KEY, CUR_STRING, CUR_NONE };

typedef struct Cursor {
    int kind;              /* CUR_*; NONE: in a long string or comment */
    size_t word;           /* start of the word to complete (STRING: after the quote) */
    size_t callee, callee_end;   /* KEY, STRING: the called expression [callee, callee_end), empty when none */
    int arg;               /* KEY, STRING: which argument of the call, 1-based, as typed */
    char quote;            /* STRING: the quote */
} Cursor;

/* The cursor at the end of s[0..n). */
void cursor_find(const char *s, size_t n, Cursor *c);

#endif
