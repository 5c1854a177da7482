/* lua_cursor.c — the completion context of a line of Lua (lua_cursor.h):
 * one scan forward that follows strings, long brackets, comments and the
 * open brackets, then a look back from the end. */
#include "lua_cursor.h"
#include <stdlib.h>
#include <string.h>

enum { MAXDEPTH = 64 };

typedef struct Open { char ch; size_t pos; int commas; } Open;

static int namechar(char c)
{
    return c == '_' || (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

/* the level of a long bracket at s[i] ("[==[" -> 2), or -1 */
static int long_level(const char *s, size_t n, size_t i)
{
    if (i >= n || s[i] != '[') return -1;
    size_t j = i + 1;
    while (j < n && s[j] == '=') j++;
    return j < n && s[j] == '[' ? (int)(j - i - 1) : -1;
}

/* the start of the expression that ends at e: names, '.', ':', and [...]
 * groups (through open_of, the '[' of each ']') */
static size_t expr_start(const char *s, size_t e, const size_t *open_of)
{
    size_t k = e;
    for (;;) {
        while (k > 0 && (namechar(s[k - 1]) || s[k - 1] == '.' || s[k - 1] == ':')) k--;
        if (k > 0 && s[k - 1] == ']' && open_of[k - 1] != (size_t)-1) { k = open_of[k - 1]; continue; }
        return k;
    }
}

static size_t skip_space_back(const char *s, size_t k)
{
    while (k > 0 && (s[k - 1] == ' ' || s[k - 1] == '\t' || s[k - 1] == '\n')) k--;
    return k;
}

void cursor_find(const char *s, size_t n, Cursor *c)
{
    memset(c, 0, sizeof *c);
    c->kind = CUR_NONE;
    size_t *open_of = malloc((n + 1) * sizeof *open_of);
    if (!open_of) return;
    memset(open_of, 0xff, (n + 1) * sizeof *open_of);   /* (size_t)-1: no '[' */
    Open st[MAXDEPTH];
    int depth = 0, lvl = -1;
    size_t qpos = 0;
    enum { NORMAL, SHORT, LONG, LINE } mode = NORMAL;
    char quote = 0;
    for (size_t i = 0; i < n; i++) {
        char ch = s[i];
        switch (mode) {
        case SHORT:
            if (ch == '\\') i++;
            else if (ch == quote || ch == '\n') mode = NORMAL;
            break;
        case LONG:
            if (ch == ']') {
                size_t j = i + 1;
                while (j < n && s[j] == '=') j++;
                if (j < n && s[j] == ']' && (int)(j - i - 1) == lvl) {
                    i = j;
                    mode = NORMAL;
                }
            }
            break;
        case LINE:
            if (ch == '\n') mode = NORMAL;
            break;
        case NORMAL:
            if (ch == '-' && i + 1 < n && s[i + 1] == '-') {
                int l = long_level(s, n, i + 2);
                if (l >= 0) { mode = LONG; lvl = l; } else mode = LINE;
                i++;
            } else if (ch == '"' || ch == '\'') {
                mode = SHORT; quote = ch; qpos = i;
            } else if (ch == '[' && long_level(s, n, i) >= 0) {
                mode = LONG; lvl = long_level(s, n, i);
            } else if (ch == '(' || ch == '{' || ch == '[') {
                if (depth < MAXDEPTH) st[depth++] = (Open){ ch, i, 0 };
            } else if (ch == ')' || ch == '}' || ch == ']') {
                char want = ch == ')' ? '(' : ch == '}' ? '{' : '[';
                if (depth > 0 && st[depth - 1].ch == want) {
                    if (ch == ']') open_of[i] = st[depth - 1].pos;
                    depth--;
                }
            } else if (ch == ',' && depth > 0) {
                st[depth - 1].commas++;
            }
            break;
        }
    }
    if (mode == LONG || mode == LINE) { free(open_of); return; }
    if (mode == SHORT) {
        c->kind = CUR_STRING;
        c->word = qpos + 1;
        c->quote = quote;
        size_t k = skip_space_back(s, qpos);
        if (k > 0 && s[k - 1] == '(' && depth > 0 && st[depth - 1].pos == k - 1) {
            c->arg = st[depth - 1].commas + 1;
            c->callee_end = skip_space_back(s, k - 1);
        } else if (k > 0 && s[k - 1] == ',' && depth > 0 && st[depth - 1].ch == '(') {
            c->arg = st[depth - 1].commas + 1;
            c->callee_end = skip_space_back(s, st[depth - 1].pos);
        } else {
            c->arg = 1;                               /* f "x": a string call */
            c->callee_end = k;
        }
        c->callee = expr_start(s, c->callee_end, open_of);
        free(open_of);
        return;
    }
    c->kind = CUR_EXPR;
    c->word = expr_start(s, n, open_of);
    int plain = 1;
    for (size_t k = c->word; k < n; k++) if (!namechar(s[k])) plain = 0;
    size_t before = skip_space_back(s, c->word);
    if (plain && depth > 0 && st[depth - 1].ch == '{' && before > 0
        && (s[before - 1] == '{' || s[before - 1] == ',')) {
        /* a key of a table: is the table an argument of a call? */
        size_t b = skip_space_back(s, st[depth - 1].pos);
        if (b > 0 && (s[b - 1] == '(' || s[b - 1] == ',') && depth > 1 && st[depth - 2].ch == '(') {
            c->arg = st[depth - 2].commas + 1;
            c->callee_end = skip_space_back(s, st[depth - 2].pos);
        } else if (b > 0 && (namechar(s[b - 1]) || s[b - 1] == ']')) {
            c->arg = 1;                               /* f{...}: a table call */
            c->callee_end = b;
        }
        if (c->callee_end > 0) {
            c->callee = expr_start(s, c->callee_end, open_of);
            if (c->callee < c->callee_end) c->kind = CUR_KEY;
        }
    }
    free(open_of);
}
