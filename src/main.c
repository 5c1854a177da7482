/* main.c — the vrsh command line: options, VRSH_INIT, scripts (from files,
 * -e, stdin) and the hand-over to the session (l_repl.c).  Built like
 * Lua's own lua.c: everything runs under lua_pcall with a message handler
 * that appends a traceback, and Ctrl-C arms a hook that raises
 * "interrupted" in Lua code while C loops poll vrsh_interrupted(). */
#include "vrsh.h"
#include "host.h"
#include "cluster.h"
#include "interrupt.h"
#include <lualib.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef VRSH_VERSION
#define VRSH_VERSION "0.0"
#endif

static const char *const progname = "vrsh";   /* in messages, whatever argv[0] is */
static lua_State *globalL;

static void print_usage(FILE *f)
{
    fprintf(f,
        "usage: %s [options] [script [args]]\n"
        "Run a vrsh script, or the interactive session when there is none.\n"
        "Options:\n"
        "  -e CHUNK       run the Lua code CHUNK\n"
        "  -i             enter the session after running the script\n"
        "  -l [G=]MOD     require module MOD into global G (default: MOD's last name)\n"
        "  -q             quiet: no banner, no progress bars\n"
        "  -E             ignore the environment variable VRSH_INIT\n"
        "  -v, --version  print the version and exit\n"
        "  -h, --help     print this help and exit\n"
        "  --             stop handling options\n"
        "  -              run standard input as the script and stop handling options\n"
        "With no script and a terminal on standard input, the session starts;\n"
        "otherwise standard input is run as a script.  See vrsh(1).\n",
        progname);
}

static void print_version(void)
{
    printf("vrsh %s (%s)\n", VRSH_VERSION, LUA_RELEASE);
    fflush(stdout);
}

/* ---- running code ---------------------------------------------------- */

/* The hook armed by Ctrl-C.  It stays armed while the flag is set, so an
 * enclosing pcall in user code cannot swallow the interrupt: the next Lua
 * instruction raises again until the error reaches the top level.  Only a
 * count hook is used, so C functions (the message handler) are not hit. */
static void lstop(lua_State *L, lua_Debug *ar)
{
    (void)ar;
    if (!vrsh_interrupt_flag) { lua_sethook(L, NULL, 0, 0); return; }
    lua_pushliteral(L, "interrupted");
    lua_error(L);
}

static void on_interrupt(void)
{
    /* lua_sethook may be called from a signal handler (Lua manual 4.7) */
    if (globalL) lua_sethook(globalL, lstop, LUA_MASKCOUNT, 1);
}

/* message handler: turn any error object into a string and add a traceback */
static int msghandler(lua_State *L)
{
    const char *msg = lua_tostring(L, 1);
    if (msg == NULL) {
        if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING)
            return 1;                 /* the error object's own rendering */
        msg = lua_pushfstring(L, "(error object is a %s value)", luaL_typename(L, 1));
    }
    luaL_traceback(L, L, msg, 1);
    return 1;
}

static int last_interrupted;

int vrsh_interrupted_call(void) { return last_interrupted; }

int vrsh_docall(lua_State *L, int nargs, int nresults)
{
    int base = lua_gettop(L) - nargs;      /* the function's index */
    lua_pushcfunction(L, msghandler);
    lua_insert(L, base);                   /* stack: msgh, f, args */
    /* a Ctrl-C that came before the call (during start-up, while a script
     * was being loaded) is not dropped: the call is interrupted at once,
     * as in lua.c.  Only a delivered interrupt is cleared, after the call;
     * the session drops a Ctrl-C typed at the prompt itself (l_repl.c). */
    lua_sethook(L, NULL, 0, 0);            /* then check: a Ctrl-C in between arms it again */
    if (vrsh_interrupt_flag) lua_sethook(L, lstop, LUA_MASKCOUNT, 1);
    int status = lua_pcall(L, nargs, nresults, base);
    lua_sethook(L, NULL, 0, 0);
    last_interrupted = status != LUA_OK && vrsh_interrupt_flag;
    vrsh_interrupt_clear();               /* the interrupt has been delivered */
    lua_remove(L, base);
    return status;
}

/* print the error message on the stack top as "vrsh: message" and pop it */
static int report(lua_State *L, int status)
{
    if (status != LUA_OK) {
        const char *msg = lua_tostring(L, -1);
        fprintf(stderr, "%s: %s\n", progname, msg ? msg : "(error object is not a string)");
        fflush(stderr);
        lua_pop(L, 1);
    }
    return status;
}

static int dochunk(lua_State *L, int status)
{
    if (status == LUA_OK) status = vrsh_docall(L, 0, 0);
    return report(L, status);
}

static int dostring(lua_State *L, const char *s, const char *name)
{
    return dochunk(L, luaL_loadbuffer(L, s, strlen(s), name));
}

/* -l [G=]MOD: G = require(MOD); G defaults to MOD's last dotted name */
static int dolibrary(lua_State *L, const char *spec)
{
    const char *eq = strchr(spec, '=');
    const char *mod = eq ? eq + 1 : spec;
    lua_getglobal(L, "require");
    lua_pushstring(L, mod);
    int status = vrsh_docall(L, 1, 1);
    if (status == LUA_OK) {
        if (eq) lua_pushlstring(L, spec, (size_t)(eq - spec));
        else {
            const char *dot = strrchr(mod, '.');
            lua_pushstring(L, dot ? dot + 1 : mod);
        }
        lua_insert(L, -2);                /* stack: name, module */
        lua_setglobal(L, lua_tostring(L, -2));
        lua_pop(L, 1);
    }
    return report(L, status);
}

static int handle_init(lua_State *L)
{
    const char *init = getenv("VRSH_INIT");
    if (init == NULL || *init == '\0') return LUA_OK;
    if (init[0] == '@') return dochunk(L, luaL_loadfile(L, init + 1));
    return dostring(L, init, "=VRSH_INIT");
}

/* ---- the command line ------------------------------------------------ */

typedef struct Options {
    int quiet, interactive, version, help, noenv, has_e;
    int script;       /* index of the script in argv (0: none); "-" is stdin */
} Options;

/* check the options; returns 0, or 2 on a usage error (message printed) */
static int collectargs(int argc, char **argv, Options *o)
{
    memset(o, 0, sizeof *o);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (a[0] != '-' || strcmp(a, "-") == 0) { o->script = i; return 0; }
        if (strcmp(a, "--") == 0) { if (i + 1 < argc) o->script = i + 1; return 0; }
        if (strcmp(a, "--version") == 0) { o->version = 1; continue; }
        if (strcmp(a, "--help") == 0) { o->help = 1; continue; }
        switch (a[1]) {
        case 'q': case 'i': case 'v': case 'h': case 'E':
            if (a[2] != '\0') goto bad;
            if (a[1] == 'q') o->quiet = 1;
            else if (a[1] == 'i') o->interactive = 1;
            else if (a[1] == 'v') o->version = 1;
            else if (a[1] == 'h') o->help = 1;
            else o->noenv = 1;
            break;
        case 'e': case 'l':
            if (a[1] == 'e') o->has_e = 1;
            /* -e '' is an empty chunk (as in lua.c); -l '' names no module */
            if (a[2] == '\0' && (++i >= argc || (a[1] == 'l' && argv[i][0] == '\0'))) {
                fprintf(stderr, "%s: option '%s' needs an argument\n", progname, a);
                return 2;
            }
            break;
        default:
            goto bad;
        }
        continue;
bad:
        fprintf(stderr, "%s: unrecognized option '%s'\n", progname, a);
        return 2;
    }
    return 0;
}

/* run -e and -l in the order given */
static int runargs(lua_State *L, char **argv, int n)
{
    for (int i = 1; i < n; i++) {
        const char *a = argv[i];
        if (a[0] != '-' || (a[1] != 'e' && a[1] != 'l')) continue;
        const char *v = a[2] ? a + 2 : argv[++i];
        int status = a[1] == 'e' ? dostring(L, v, "=(command line)") : dolibrary(L, v);
        if (status != LUA_OK) return status;
    }
    return LUA_OK;
}

/* arg[0] = script, arg[1..] = its arguments, arg[-k] = what came before */
static void createargtable(lua_State *L, char **argv, int argc, int script)
{
    if (script == 0) script = argc;       /* no script: everything is negative */
    lua_createtable(L, argc - script > 0 ? argc - script : 0, script + 1);
    for (int i = 0; i < argc; i++) {
        lua_pushstring(L, argv[i]);
        lua_rawseti(L, -2, i - script);
    }
    lua_setglobal(L, "arg");
}

static int handle_script(lua_State *L, char **argv, int argc, int script)
{
    const char *fname = argv[script];
    if (strcmp(fname, "-") == 0 && strcmp(argv[script - 1], "--") != 0) fname = NULL;
    int status = luaL_loadfile(L, fname);
    if (status == LUA_OK) {
        int n = 0;
        luaL_checkstack(L, argc - script + 3, "too many arguments to script");
        for (int i = script + 1; i < argc; i++, n++) lua_pushstring(L, argv[i]);
        status = vrsh_docall(L, n, 0);
    }
    return report(L, status);
}

static void set_vrsh_table(lua_State *L, const Options *o, int interactive)
{
    lua_newtable(L);
    lua_pushliteral(L, VRSH_VERSION);
    lua_setfield(L, -2, "version");
    lua_pushboolean(L, o->quiet);
    lua_setfield(L, -2, "quiet");
    lua_pushboolean(L, interactive);
    lua_setfield(L, -2, "interactive");
    lua_pushboolean(L, isatty(STDERR_FILENO));
    lua_setfield(L, -2, "tty");
    lua_setglobal(L, "vrsh");
}

static int vrsh_flag(lua_State *L, const char *name)
{
    int on = 0;
    if (lua_getglobal(L, "vrsh") == LUA_TTABLE) {
        lua_pushstring(L, name);
        on = lua_toboolean(L, (lua_rawget(L, -2), -1));
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
    return on;
}

int vrsh_quiet(lua_State *L) { return vrsh_flag(L, "quiet"); }
int vrsh_interactive(lua_State *L) { return vrsh_flag(L, "interactive"); }

/* everything runs in protected mode: errors in set-up are reported, too */
static int pmain(lua_State *L)
{
    int argc = (int)lua_tointeger(L, 1);
    char **argv = (char **)lua_touserdata(L, 2);
    const Options *o = (const Options *)lua_touserdata(L, 3);
    int tty = isatty(STDIN_FILENO);
    /* the session runs with -i, or with neither script nor -e on a terminal */
    int session = o->interactive || (o->script == 0 && !o->has_e && tty);
    int script = o->script;
    if (script == 0 && !o->has_e && !session) script = -1;   /* stdin */
    set_vrsh_table(L, o, session);
    lua_pushcfunction(L, vrsh_openlibs);
    if (report(L, vrsh_docall(L, 0, 0)) != LUA_OK) return 0;
    createargtable(L, argv, argc, script > 0 ? script : 0);
    lua_gc(L, LUA_GCRESTART);
    lua_gc(L, LUA_GCGEN, 0, 0);
    if (!o->noenv && handle_init(L) != LUA_OK) return 0;
    /* with -i an error in -e, -l or the script is reported and the session
     * still starts, so what the script left behind can be looked at */
    int status = runargs(L, argv, script > 0 ? script : argc);
    if (status == LUA_OK && script > 0) status = handle_script(L, argv, argc, script);
    else if (status == LUA_OK && script < 0) status = dochunk(L, luaL_loadfile(L, NULL));
    if (status != LUA_OK && !o->interactive) return 0;
    if (session) {
        if (!o->quiet && tty)
            printf("vrsh %s, the vehicle-road shell (%s).  help() for help, Ctrl-D to leave.\n",
                   VRSH_VERSION, LUA_RELEASE);
        vrsh_repl(L);
    }
    lua_pushboolean(L, 1);
    return 1;
}

int main(int argc, char **argv)
{
    Options o;
    int rc = collectargs(argc, argv, &o);
    if (rc != 0) {
        print_usage(stderr);
        return 2;
    }
    if (o.help) { print_usage(stdout); return 0; }
    if (o.version) { print_version(); return 0; }
    cluster_init(&argc, &argv);                    /* MPI (make MPI=1), else nothing */
    lua_State *L = luaL_newstate();
    if (L == NULL) { fprintf(stderr, "%s: cannot create the Lua state: not enough memory\n", progname); return 1; }
    globalL = L;
    vrsh_interrupt_install(on_interrupt);
    lua_gc(L, LUA_GCSTOP);
    lua_pushcfunction(L, pmain);
    lua_pushinteger(L, argc);
    lua_pushlightuserdata(L, argv);
    lua_pushlightuserdata(L, &o);
    int status = lua_pcall(L, 3, 1, 0);
    int ok = lua_toboolean(L, -1);
    report(L, status);
    globalL = NULL;
    lua_close(L);
    cluster_finalize();
    return (status == LUA_OK && ok) ? EXIT_SUCCESS : EXIT_FAILURE;
}
