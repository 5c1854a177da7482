/* test_lua_cursor.c — the completion context of a line of Lua: a table of
 * lines with the word, the call and the argument the cursor is in. */
#include "ctest.h"
#include "lua_cursor.h"
#include <string.h>

static const struct { const char *line; int kind; const char *word, *callee; int arg; } cases[] = {
    { "string.fo", CUR_EXPR, "string.fo", "", 0 },
    { "x = res.axles[2].", CUR_EXPR, "res.axles[2].", "", 0 },
    { "print(res.wheels[\"1L\"].dl", CUR_EXPR, "res.wheels[\"1L\"].dl", "", 0 },
    { "simulate(t, r, {sp", CUR_KEY, "sp", "simulate", 3 },
    { "simulate(t, r, {speed = 72, re", CUR_KEY, "re", "simulate", 3 },
    { "simulate(t, r, {speed = spe", CUR_EXPR, "spe", "", 0 },          /* a value, not a key */
    { "road.iso8608{cl", CUR_KEY, "cl", "road.iso8608", 1 },
    { "r = road.iso8608{class = \"C\", ", CUR_KEY, "", "road.iso8608", 1 },
    { "r:psd{seg", CUR_KEY, "seg", "r:psd", 1 },
    { "f(g(1, 2), {a", CUR_KEY, "a", "f", 2 },
    { "x = {sp", CUR_EXPR, "sp", "", 0 },                               /* a table, not an argument */
    { "help \"sim", CUR_STRING, "sim", "help", 1 },
    { "help(\"sim", CUR_STRING, "sim", "help", 1 },
    { "res:series(\"F2", CUR_STRING, "F2", "res:series", 1 },
    { "print(\"a\", 'b", CUR_STRING, "b", "print", 2 },
    { "road.load(\"/tmp/ne", CUR_STRING, "/tmp/ne", "road.load", 1 },
    { "s = \"a\\\"b", CUR_STRING, "a\\\"b", "", 1 },                     /* an escaped quote stays inside */
    { "s = \"done\" .. x", CUR_EXPR, "x", "", 0 },
    { "-- help \"x", CUR_NONE, "", "", 0 },
    { "s = [==[ help \"x", CUR_NONE, "", "", 0 },
    { "s = [[x]] .. str", CUR_EXPR, "str", "", 0 },
};

TEST(cursor_cases)
{
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        Cursor c;
        const char *s = cases[i].line;
        cursor_find(s, strlen(s), &c);
        CHECK(c.kind == cases[i].kind, "'%s': kind %d, want %d", s, c.kind, cases[i].kind);
        if (c.kind == CUR_NONE) continue;
        CHECK(strcmp(s + c.word, cases[i].word) == 0, "'%s': word '%s', want '%s'", s, s + c.word, cases[i].word);
        CHECK(strlen(cases[i].callee) == c.callee_end - c.callee
              && strncmp(s + c.callee, cases[i].callee, c.callee_end - c.callee) == 0,
              "'%s': callee '%.*s', want '%s'", s, (int)(c.callee_end - c.callee), s + c.callee, cases[i].callee);
        if (c.kind != CUR_EXPR) CHECK(c.arg == cases[i].arg, "'%s': argument %d, want %d", s, c.arg, cases[i].arg);
    }
}

int main(void)
{
    RUN(cursor_cases);
    return ctest_failed != 0;
}
