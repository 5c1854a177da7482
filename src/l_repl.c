/* l_repl.c — the interactive session: GNU readline (callback interface, so
 * Ctrl-C at the prompt is handled outside any signal handler), persistent
 * history (a multi-line chunk is one entry), the lua.c evaluation rules
 * (try "return <line>" first, "=expr" too; continue incomplete chunks),
 * printing through the pretty printer and the pager, `_`, and `;`.
 * Without a terminal on stdin (vrsh -i < file) lines are read plainly and
 * no prompts are shown, so the session can be driven from a pipe. */
#include "vrsh.h"
#include "host.h"
#include "interrupt.h"
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <unistd.h>
#include <readline/readline.h>
#include <readline/history.h>

#define HISTORY_LINES 5000

enum { READ_LINE, READ_EOF, READ_INTERRUPT };

static int use_readline;
static char *histfile;                 /* NULL: no history file */
static volatile sig_atomic_t winch_flag;

/* ---- reading a line -------------------------------------------------- */

static char *rl_got;                   /* the line handed over by readline */
static int got_line;

static void on_rl_line(char *line)
{
    rl_got = line;
    got_line = 1;
    rl_callback_handler_remove();      /* restores the terminal at once */
}

static void on_sigwinch(int sig) { (void)sig; winch_flag = 1; }

/* readline through its callback interface: pselect waits for a key or a
 * signal with SIGINT/SIGWINCH unblocked only inside pselect, so a Ctrl-C
 * can never slip in between checking the flag and waiting */
static int read_readline(const char *prompt, char **out)
{
    sigset_t block, orig;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGWINCH);
    sigprocmask(SIG_BLOCK, &block, &orig);
    got_line = 0;
    rl_got = NULL;
    rl_callback_handler_install(prompt, on_rl_line);
    int result = READ_EOF;
    for (;;) {
        if (vrsh_interrupt_flag) {
            /* show what was discarded, then leave readline's state clean */
            rl_callback_sigcleanup();         /* leaves i-search and other modes */
            rl_point = rl_end;
            rl_redisplay();
            fputs("^C", rl_outstream);
            rl_free_line_state();
            rl_replace_line("", 0);
            rl_point = rl_end = 0;
            rl_crlf();                        /* before the removal, which may emit "\r" */
            rl_on_new_line();                 /* the display starts afresh */
            fflush(rl_outstream);
            rl_callback_handler_remove();
            vrsh_interrupt_clear();
            result = READ_INTERRUPT;
            break;
        }
        if (winch_flag) { winch_flag = 0; rl_resize_terminal(); }
        fd_set fds;
        int fd = fileno(rl_instream);
        FD_ZERO(&fds);
        FD_SET(fd, &fds);
        int r = pselect(fd + 1, &fds, NULL, NULL, NULL, &orig);
        if (r < 0) {
            if (errno == EINTR) continue;
            rl_callback_handler_remove();
            break;
        }
        sigprocmask(SIG_SETMASK, &orig, NULL);   /* keys run with Ctrl-C live */
        rl_callback_read_char();
        sigprocmask(SIG_BLOCK, &block, NULL);
        if (got_line) {
            if (rl_got) { *out = rl_got; result = READ_LINE; }
            else rl_eof_found = 0;                /* Ctrl-D; readline ended the line */
            break;
        }
    }
    sigprocmask(SIG_SETMASK, &orig, NULL);
    return result;
}

static int read_plain(char **out)
{
    char *line = NULL;
    size_t cap = 0;
    /* a Ctrl-C between two commands was typed at the prompt: it discards
     * nothing and must not interrupt the next command (vrsh_docall keeps
     * a pending one); read_readline shows it as ^C instead */
    vrsh_interrupt_clear();
    errno = 0;
    ssize_t n = getline(&line, &cap, stdin);
    if (n < 0) {
        free(line);
        if (errno == EINTR || vrsh_interrupt_flag) {
            clearerr(stdin);
            vrsh_interrupt_clear();
            return READ_INTERRUPT;
        }
        return READ_EOF;
    }
    if (n > 0 && line[n - 1] == '\n') line[--n] = '\0';
    *out = line;
    return READ_LINE;
}

/* ---- history --------------------------------------------------------- */

static void history_open(void)
{
    const char *h = getenv("VRSH_HISTORY");
    if (h != NULL) {
        if (*h == '\0') return;                 /* VRSH_HISTORY="" : none */
        histfile = strdup(h);
    } else {
        const char *home = getenv("HOME");
        if (home == NULL || *home == '\0') return;
        size_t n = strlen(home) + sizeof "/.vrsh_history";
        histfile = malloc(n);
        if (histfile) snprintf(histfile, n, "%s/.vrsh_history", home);
    }
    if (histfile == NULL) return;
    using_history();
    stifle_history(HISTORY_LINES);
    /* a chunk of several lines is one entry: entries are written after a
     * "#<time>" line, and the lines between two of them read back as one */
    history_comment_char = '#';              /* makes the "#<time>" lines */
    history_write_timestamps = 1;
    history_multiline_entries = 1;
    int fd = open(histfile, O_WRONLY | O_CREAT | O_APPEND, 0600);   /* append needs it to exist */
    if (fd < 0) {
        fprintf(stderr, "vrsh: history file %s: %s (history is not saved)\n", histfile, strerror(errno));
        free(histfile);
        histfile = NULL;
        return;
    }
    close(fd);
    read_history(histfile);
    history_truncate_file(histfile, HISTORY_LINES);
}

/* every line reaches the file at once: a closed terminal loses nothing */
static void history_add(const char *line)
{
    if (line[strspn(line, " \t")] == '\0') return;
    HIST_ENTRY *last = history_length > 0 ? history_get(history_base + history_length - 1) : NULL;
    if (last && strcmp(last->line, line) == 0) return;
    add_history(line);
    if (histfile) append_history(1, histfile);
}

/* ---- prompts --------------------------------------------------------- */

static const char *get_prompt(lua_State *L, int first)
{
    const char *p = first ? "> " : ">> ";
    if (lua_getglobal(L, "vrsh") == LUA_TTABLE) {
        lua_pushstring(L, first ? "prompt" : "prompt2");
        if (lua_rawget(L, -2) == LUA_TSTRING) {
            p = lua_tostring(L, -1);
            lua_setfield(L, LUA_REGISTRYINDEX, first ? "vrsh.prompt" : "vrsh.prompt2");  /* anchor */
        } else lua_pop(L, 1);
    }
    lua_pop(L, 1);
    return p;
}

static int read_line(lua_State *L, int first, char **out)
{
    *out = NULL;
    if (!use_readline) return read_plain(out);
    return read_readline(get_prompt(L, first), out);
}

/* ---- evaluation ------------------------------------------------------ */

/* a syntax error at <eof> means the chunk is not finished yet */
static int incomplete(lua_State *L, int status)
{
    if (status != LUA_ERRSYNTAX) return 0;
    size_t len;
    const char *msg = lua_tolstring(L, -1, &len);
    return len >= 5 && strcmp(msg + len - 5, "<eof>") == 0;
}

/* Compile buf, first as "return buf" (an expression; "=buf" as in lua5.4
 * is the same), then as statements.  Returns LUA_OK with the function
 * pushed, 1 if more input is needed (nothing pushed), or an error status
 * with the message pushed; *expr says which form compiled.
 * The expression form runs as "return pass(buf)", pass being its first
 * argument (the identity): the call the line makes is then not a tail call,
 * so an error it raises at level 2 names the line ("stdin:1:") -- a tail
 * call would have lost the line. */
static int compile(lua_State *L, const char *buf, size_t len, int *expr)
{
    *expr = 0;
    if (buf[0] == '=') { buf++; len--; }
    const char *ret = lua_pushfstring(L, "return %s", buf);
    int status = luaL_loadbuffer(L, ret, strlen(ret), "=stdin");
    lua_remove(L, -2);
    if (status == LUA_OK) {
        *expr = 1;
        const char *wrapped = lua_pushfstring(L, "local vrsh_pass__ = ... return vrsh_pass__(%s\n)", buf);
        if (luaL_loadbuffer(L, wrapped, strlen(wrapped), "=stdin") == LUA_OK) {
            lua_remove(L, -2);                   /* stack: plain, wrapped */
            lua_remove(L, -2);
        } else lua_pop(L, 2);                    /* keep the plain form */
        return LUA_OK;
    }
    int expr_incomplete = incomplete(L, status);
    lua_pop(L, 1);
    status = luaL_loadbuffer(L, buf, len, "=stdin");
    if (status == LUA_OK) return LUA_OK;
    if (incomplete(L, status) || expr_incomplete) { lua_pop(L, 1); return 1; }
    return status;
}

/* a frame in one of vrsh's own modules (lua/sweep.lua ...), compiled into
 * the binary: noise for the user, whose own frames are the ones to show */
static int is_own_frame(const char *f, size_t fn)
{
    const char *colon = memchr(f, ':', fn);
    if (colon == NULL || colon == f || (size_t)(colon - f) > 200) return 0;
    char name[256];
    memcpy(name, f, (size_t)(colon - f));
    name[colon - f] = '\0';
    size_t len;
    return vrsh_embedded(name, &len) != NULL;
}

/* keep the traceback only when it shows a Lua frame besides the input
 * line itself; [C] frames, the main chunk alone and frames inside vrsh's
 * own modules are noise here */
static void print_error(lua_State *L)
{
    size_t len;
    const char *msg = lua_tolstring(L, -1, &len);
    if (msg == NULL) msg = "(error object is not a string)", len = strlen(msg);
    const char *tb = strstr(msg, "\nstack traceback:\n");
    fflush(stdout);
    if (vrsh_interrupted_call()) {
        /* one form for every interrupt (a Lua loop, a C loop, a sweep):
         * "interrupted" on a line of its own, after the ^C the terminal
         * has echoed, and no traceback */
        fputs(use_readline ? "\ninterrupted\n" : "interrupted\n", stderr);
        fflush(stderr);
        return;
    }
    if (tb == NULL) { fprintf(stderr, "%s\n", msg); return; }
    fprintf(stderr, "%.*s\n", (int)(tb - msg), msg);
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    int lua_frames = 0;
    const char *p = tb + strlen("\nstack traceback:\n");
    while (*p) {
        const char *e = strchr(p, '\n');
        size_t n = e ? (size_t)(e - p) : strlen(p);
        const char *f = p + strspn(p, "\t ");
        size_t fn = n - (size_t)(f - p);
        int is_c = fn >= 4 && strncmp(f, "[C]:", 4) == 0;
        int is_main = fn >= 13 && strncmp(f + fn - 13, "in main chunk", 13) == 0 && strncmp(f, "stdin:", 6) == 0;
        int is_tail = fn >= 3 && strncmp(f, "(...", 4) == 0;
        int is_noise = (fn == strlen("[C]: in ?") && strncmp(f, "[C]: in ?", fn) == 0)
                    || (fn == strlen("[C]: in function 'error'") && strncmp(f, "[C]: in function 'error'", fn) == 0)
                    || is_own_frame(f, fn);
        if (!is_main && !is_noise) {
            if (!is_c && !is_tail) lua_frames++;
            luaL_addchar(&b, '\t');
            luaL_addlstring(&b, f, fn);
            luaL_addchar(&b, '\n');
        }
        p += n + (e != NULL);
    }
    luaL_pushresult(&b);
    if (lua_frames > 0) fprintf(stderr, "stack traceback:\n%s", lua_tostring(L, -1));
    lua_pop(L, 1);
    fflush(stderr);
}

/* a string shown as its text: several lines and no control character
 * besides line breaks and tabs (a "\r" would hide what precedes it) */
static int as_text(const char *s, size_t len)
{
    if (!memchr(s, '\n', len)) return 0;
    for (size_t i = 0; i < len; i++) {
        unsigned char c = (unsigned char)s[i];
        if ((c < 32 && c != '\n' && c != '\t') || c == 127) return 0;
    }
    return 1;
}

/* the values, separated by tabs, except that a value of several lines
 * starts and ends a line of its own; through the pager when taller than
 * the screen */
static void print_results(lua_State *L, int base, int n)
{
    if (!lua_checkstack(L, n + 10)) {               /* table.unpack of a huge table */
        fflush(stdout);
        fprintf(stderr, "(%d values: too many to print; the first is in _)\n", n);
        return;
    }
    for (int i = 0; i < n; i++) {
        int idx = base + i;
        size_t len = 0;
        const char *str = lua_type(L, idx) == LUA_TSTRING ? lua_tolstring(L, idx, &len) : NULL;
        if (str && as_text(str, len)) lua_pushvalue(L, idx);   /* a text at top level: as it is */
        else vrsh_pp_push(L, idx);
    }
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    int prev_multi = 0;
    for (int i = 0; i < n; i++) {
        size_t len;
        const char *s = lua_tolstring(L, base + n + i, &len);
        int multi = memchr(s, '\n', len) != NULL;
        if (i > 0) luaL_addchar(&b, multi || prev_multi ? '\n' : '\t');
        luaL_addlstring(&b, s, len);
        prev_multi = multi;
    }
    luaL_addchar(&b, '\n');
    luaL_pushresult(&b);
    size_t len;
    const char *text = lua_tolstring(L, -1, &len);
    vrsh_page(L, text, len);
    lua_settop(L, base + n - 1);
    fflush(stdout);
}

/* "exit" or "quit" typed alone, with no such global: say how to leave */
static int leave_hint(lua_State *L, const char *buf)
{
    const char *s = buf + strspn(buf, " \t");
    size_t n = strcspn(s, " \t;");
    if (s[n + strspn(s + n, " \t;")] != '\0') return 0;
    if (!((n == 4 && strncmp(s, "exit", 4) == 0) || (n == 4 && strncmp(s, "quit", 4) == 0))) return 0;
    lua_rawgeti(L, LUA_REGISTRYINDEX, LUA_RIDX_GLOBALS);
    lua_pushlstring(L, s, n);
    int defined = lua_rawget(L, -2) != LUA_TNIL;
    lua_pop(L, 2);
    if (defined) return 0;
    printf("Ctrl-D (or os.exit()) leaves vrsh\n");
    fflush(stdout);
    return 1;
}

/* the identity: the expression form's "return pass(...)" */
static int pass(lua_State *L)
{
    return lua_gettop(L);
}

/* run one complete chunk from the session */
static void run_chunk(lua_State *L, const char *buf, size_t len)
{
    int base = lua_gettop(L);
    if (leave_hint(L, buf)) return;
    int expr;
    int status = compile(L, buf, len, &expr);
    if (status == LUA_OK && expr) {
        lua_pushcfunction(L, pass);
        status = vrsh_docall(L, 1, LUA_MULTRET);
    } else if (status == LUA_OK) status = vrsh_docall(L, 0, LUA_MULTRET);
    if (status != LUA_OK) { print_error(L); lua_settop(L, base); return; }
    int n = lua_gettop(L) - base;
    if (n > 0) {
        lua_pushvalue(L, base + 1);
        lua_setglobal(L, "_");
        size_t end = len;
        while (end > 0 && strchr(" \t\r\n", buf[end - 1])) end--;
        if (!(end > 0 && buf[end - 1] == ';')) print_results(L, base + 1, n);
    }
    lua_settop(L, base);
    fflush(stdout);
}

void vrsh_repl(lua_State *L)
{
    use_readline = isatty(STDIN_FILENO);
    if (use_readline) {
        struct sigaction sa;
        sa.sa_handler = on_sigwinch;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = 0;
        sigaction(SIGWINCH, &sa, NULL);
        rl_readline_name = "vrsh";
        rl_catch_signals = 0;                /* our SIGINT handler stays in charge */
        rl_catch_sigwinch = 0;
        rl_instream = stdin;
        rl_outstream = stdout;
        vrsh_complete_setup(L);
        history_open();
    }
    for (;;) {
        char *line;
        int r = read_line(L, 1, &line);
        if (r == READ_EOF) break;
        if (r == READ_INTERRUPT) continue;
        /* accumulate until the chunk compiles or fails for real */
        size_t len = strlen(line), cap = len + 1;
        char *buf = line;
        for (;;) {
            int expr;
            int status = compile(L, buf, len, &expr);
            if (status != 1) {
                if (use_readline) history_add(buf);   /* the whole chunk: one entry */
                if (status != LUA_OK) { print_error(L); lua_pop(L, 1); buf[0] = '\0'; }
                else lua_pop(L, 1);
                break;
            }
            char *more;
            r = read_line(L, 0, &more);
            if (r != READ_LINE) {               /* Ctrl-C or Ctrl-D: drop the chunk */
                if (r == READ_EOF) {
                    /* the input ended inside a chunk: say what is missing.
                     * At a terminal Ctrl-D only drops the chunk; from a
                     * pipe the input is over. */
                    if (luaL_loadbuffer(L, buf, len, "=stdin") == LUA_OK)
                        lua_pushliteral(L, "stdin: unfinished chunk");
                    print_error(L);
                    lua_pop(L, 1);
                    if (use_readline) r = READ_INTERRUPT;
                }
                buf[0] = '\0';
                len = 0;
                free(more);
                break;
            }
            size_t mlen = strlen(more);
            if (len + mlen + 2 > cap) {
                cap = 2 * (len + mlen + 2);
                char *nb = realloc(buf, cap);
                if (nb == NULL) { free(more); buf[0] = '\0'; break; }
                buf = nb;
            }
            buf[len++] = '\n';
            memcpy(buf + len, more, mlen + 1);
            len += mlen;
            free(more);
        }
        if (buf[0] != '\0') run_chunk(L, buf, len);
        free(buf);
        if (r == READ_EOF) break;
    }
    free(histfile);
    histfile = NULL;
}
