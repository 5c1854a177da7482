/* l_linear.c — the Lua binding of linear analysis (linear.c): the truck
 * methods t:modes and t:frf, and the global `spectral` with spectral.dlc.
 * Options are read raw and checked here; the physics is linear.c's, the
 * road spectra iso8608.c's and road_analysis.c's. */
#include "vrsh.h"
#include "iso8608.h"
#include "linear.h"
#include "road.h"
#include "road_analysis.h"
#include "vehicle.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_KMH 300.0
#define MAX_POINTS 100000

static const char *const friction_names[] = { "off", "viscous", NULL };

/* option `key` as a list of numbers in (lo, hi], pushed as a userdata array; its length */
static double *optlist(lua_State *L, int t, const char *fn, const char *key, double lo, double hi, size_t *n)
{
    *n = 0;
    if (vrsh_optfield(L, t, key) == LUA_TNIL) { lua_pop(L, 1); return NULL; }
    if (!lua_istable(L, -1)) luaL_error(L, "%s: option '%s' must be a list of numbers (got %s)", fn, key, luaL_typename(L, -1));
    size_t m = (size_t)lua_rawlen(L, -1);
    if (m < 1 || m > MAX_POINTS) luaL_error(L, "%s: option '%s' must hold 1 .. %d numbers (got %d)", fn, key, MAX_POINTS, (int)m);
    double *v = lua_newuserdatauv(L, m * sizeof *v, 0);   /* stack: list, array */
    for (size_t i = 0; i < m; i++) {
        int ty = lua_rawgeti(L, -2, (lua_Integer)i + 1);
        double x = lua_tonumber(L, -1);
        if (ty != LUA_TNUMBER || !(x > lo && x <= hi)) {
            char a[32], b[32];
            luaL_error(L, "%s: option '%s': entry %d must be a number > %s and <= %s (got %s)", fn, key, (int)i + 1,
                       vrsh_fmtnum(a, sizeof a, lo), vrsh_fmtnum(b, sizeof b, hi),
                       ty == LUA_TNUMBER ? lua_tostring(L, -1) : luaL_typename(L, -1));
        }
        v[i] = x;
        lua_pop(L, 1);
    }
    lua_remove(L, -2);                                   /* stack: array */
    *n = m;
    return v;
}

/* ---- t:modes ------------------------------------------------------------- */

static const char *const kind_word[3] = { "bounce", "pitch", "roll" };

/* t:modes([{friction = "off" | "viscous"}]) -> modes */
static int t_modes(lua_State *L)
{
    const char *fn = "truck:modes";
    const Vehicle *v = vrsh_checkvehicle(L, 1);
    static const char *const names[] = { "friction", NULL };
    int o = 0;
    if (!lua_isnoneornil(L, 2)) { vrsh_checkopts(L, 2, fn, names, VRSH_OPTS_ONE); o = 2; }
    int fr = vrsh_optchoice(L, o, fn, "friction", friction_names[LIN_FRICTION_OFF], friction_names);
    LinMode *m = lua_newuserdatauv(L, (size_t)v->ndof * sizeof *m, 0);
    int mi = lua_gettop(L);
    char err[200], name[2 * VEH_NAMELEN];
    if (linear_modes(v, fr, m, err, sizeof err) != 0) return luaL_error(L, "%s: %s", fn, err);
    lua_createtable(L, v->ndof, 0);
    for (int k = 0; k < v->ndof; k++) {
        lua_createtable(L, 0, 8);
        vrsh_setnum(L, "f", m[k].f);
        vrsh_setnum(L, "fd", m[k].fd);
        vrsh_setnum(L, "zeta", m[k].zeta);
        lua_pushboolean(L, m[k].overdamped); lua_setfield(L, -2, "overdamped");
        if (m[k].overdamped) {
            lua_createtable(L, 2, 0);
            lua_pushnumber(L, m[k].rate[0]); lua_rawseti(L, -2, 1);
            lua_pushnumber(L, m[k].rate[1]); lua_rawseti(L, -2, 2);
            lua_setfield(L, -2, "rates");
        }
        int d = m[k].dominant;
        lua_pushfstring(L, "%s %s", v->desc.body[v->dof_body[d]].name, kind_word[v->dof_kind[d]]);
        lua_setfield(L, -2, "dominant");
        lua_createtable(L, 0, v->ndof);
        for (int i = 0; i < v->ndof; i++) {
            lua_pushnumber(L, m[k].shape[i]);
            lua_setfield(L, -2, vehicle_dof_name(v, i, name, sizeof name));
        }
        lua_setfield(L, -2, "shape");
        lua_rawseti(L, -2, k + 1);
    }
    /* print shows a table: the metatable of lua/linear.lua */
    lua_getglobal(L, "require");
    lua_pushliteral(L, "vrsh.linear");
    lua_call(L, 1, 1);
    lua_getfield(L, -1, "modes_mt");
    lua_setmetatable(L, -3);
    lua_pop(L, 1);
    lua_remove(L, mi);
    return 1;
}

/* ---- t:frf ---------------------------------------------------------------- */

enum { IN_LEFT, IN_RIGHT, IN_BOTH, IN_ANTI };

static int t_frf(lua_State *L)
{
    const char *fn = "truck:frf";
    const Vehicle *v = vrsh_checkvehicle(L, 1);
    static const char *const names[] = { "speed", "f", "fmin", "fmax", "n", "input", "output", "friction", NULL };
    static const char *const inputs[] = { "left", "right", "both", "antiphase", NULL };
    static const char *const outputs[] = { "wheels", "axles", NULL };
    if (lua_type(L, 2) != LUA_TTABLE)
        return luaL_error(L, "%s: argument must be the options table {speed = km/h, ...} (got %s)", fn, luaL_typename(L, 2));
    lua_settop(L, 2);
    vrsh_checkopts(L, 2, fn, names, VRSH_OPTS_LIST);
    if (vrsh_optfield(L, 2, "speed") == LUA_TNIL) return luaL_error(L, "%s: option 'speed' (km/h) is required", fn);
    lua_pop(L, 1);
    double kmh = vrsh_optnum(L, 2, fn, "speed", 0, 0, 1, MAX_KMH, " km/h");
    int in = vrsh_optchoice(L, 2, fn, "input", inputs[IN_BOTH], inputs), out = vrsh_optchoice(L, 2, fn, "output", outputs[0], outputs);
    int fr = vrsh_optchoice(L, 2, fn, "friction", friction_names[LIN_FRICTION_OFF], friction_names);
    size_t nf;
    double *f = optlist(L, 2, fn, "f", 0, 1e4, &nf);     /* stack: opts, [f] */
    if (f) {
        if (vrsh_optfield(L, 2, "fmin") != LUA_TNIL || vrsh_optfield(L, 2, "fmax") != LUA_TNIL ||
            vrsh_optfield(L, 2, "n") != LUA_TNIL)
            return luaL_error(L, "%s: give option 'f' or 'fmin', 'fmax', 'n', not both", fn);
        lua_pop(L, 3);
    } else {
        double fmin = vrsh_optnum(L, 2, fn, "fmin", 0.5, 0, 1, 1e4, " Hz"), fmax = vrsh_optnum(L, 2, fn, "fmax", 30, 0, 1, 1e4, " Hz");
        double dn = vrsh_optnum(L, 2, fn, "n", 200, 0, 1, MAX_POINTS, "");
        if (dn != floor(dn)) return luaL_error(L, "%s: option 'n' must be a whole number of frequencies", fn);
        if (!(fmax > fmin) && dn > 1) return luaL_error(L, "%s: option 'fmax' must be > 'fmin'", fn);
        nf = (size_t)dn;
        f = lua_newuserdatauv(L, nf * sizeof *f, 0);
        for (size_t j = 0; j < nf; j++)                  /* log spaced */
            f[j] = nf == 1 ? fmin : fmin * pow(fmax / fmin, (double)j / (double)(nf - 1));
    }
    size_t nt = (size_t)v->ntyre;
    double complex *HL = lua_newuserdatauv(L, 2 * nf * nt * sizeof *HL, 0), *HR = HL + nf * nt;
    char err[200];
    if (linear_frf(v, fr, kmh / 3.6, nf, f, HL, HR, err, sizeof err) != 0) return luaL_error(L, "%s: %s", fn, err);
    int nout = out == 0 ? v->ntyre : v->naxle;
    lua_createtable(L, 0, 7);
    vrsh_setnum(L, "speed", kmh);
    lua_pushstring(L, inputs[in]); lua_setfield(L, -2, "input");
    lua_pushstring(L, outputs[out]); lua_setfield(L, -2, "output");
    lua_pushstring(L, friction_names[fr]); lua_setfield(L, -2, "friction");
    vrsh_pusharray(L, f, nf);
    lua_setfield(L, -2, "f");
    lua_createtable(L, nout, 0);
    for (int o = 0; o < nout; o++) {
        lua_createtable(L, 0, 7);
        if (out == 0) {
            lua_pushstring(L, v->desc.tyre[o].name); lua_setfield(L, -2, "name");
            lua_pushinteger(L, v->taxle[o] + 1); lua_setfield(L, -2, "axle");
            lua_pushstring(L, v->ttrack[o] ? "R" : "L"); lua_setfield(L, -2, "side");
        } else {
            lua_pushfstring(L, "%d", o + 1); lua_setfield(L, -2, "name");
            lua_pushinteger(L, o + 1); lua_setfield(L, -2, "axle");
        }
        const char *keys[4] = { "re", "im", "mag", "phase" };
        for (int q = 0; q < 4; q++) {
            lua_createtable(L, (int)nf, 0);
            for (size_t j = 0; j < nf; j++) {
                double complex h = 0.0;
                for (size_t t = 0; t < nt; t++) {
                    if (out == 0 ? (int)t != o : v->taxle[t] != o) continue;
                    double complex l = HL[j * nt + t], r = HR[j * nt + t];
                    h += in == IN_LEFT ? l : in == IN_RIGHT ? r : in == IN_BOTH ? l + r : l - r;
                }
                double x = q == 0 ? creal(h) : q == 1 ? cimag(h) : q == 2 ? cabs(h) : carg(h);
                lua_pushnumber(L, x);
                lua_rawseti(L, -2, (lua_Integer)j + 1);
            }
            lua_setfield(L, -2, keys[q]);
        }
        lua_rawseti(L, -2, o + 1);
    }
    lua_setfield(L, -2, outputs[out]);
    return 1;
}

/* ---- spectral.dlc --------------------------------------------------------- */

static const char *const tracks_names[] = { "independent", "identical", "isotropic", "ammon", NULL };

/* the road argument at idx as spectra on a grid, in userdata arrays on the stack */
static void road_spectra(lua_State *L, int idx, int o, const char *fn, LinRoad *lr, char *label, size_t llen)
{
    const char *fnn = fn;
    double band[2] = { 0.011, 2.83 };
    int has_band = 0;
    /* the band: option 'band', or the road table's own */
    if (lua_istable(L, idx) && !vrsh_toroad(L, idx) && vrsh_optfield(L, idx, "band") != LUA_TNIL) {
        if (!lua_istable(L, -1) || lua_rawlen(L, -1) != 2) luaL_error(L, "%s: the road's 'band' must be {nmin, nmax} in cycle/m", fn);
        for (int i = 0; i < 2; i++) { lua_rawgeti(L, -1, i + 1); band[i] = lua_tonumber(L, -1); lua_pop(L, 1); }
        if (!(band[0] > 0 && band[1] > band[0] && band[1] < 1e3)) luaL_error(L, "%s: the road's 'band' must be 0 < nmin < nmax (cycle/m)", fn);
        has_band = 1;
        lua_pop(L, 1);
    } else if (lua_istable(L, idx) && !vrsh_toroad(L, idx)) lua_pop(L, 1);
    if (o && vrsh_optfield(L, o, "band") != LUA_TNIL) {
        if (!lua_istable(L, -1) || lua_rawlen(L, -1) != 2) luaL_error(L, "%s: option 'band' must be {nmin, nmax} in cycle/m", fn);
        for (int i = 0; i < 2; i++) { lua_rawgeti(L, -1, i + 1); band[i] = lua_tonumber(L, -1); lua_pop(L, 1); }
        if (!(band[0] > 0 && band[1] > band[0] && band[1] < 1e3)) luaL_error(L, "%s: option 'band' must be 0 < nmin < nmax (cycle/m)", fn);
        has_band = 1;
    }
    lua_pop(L, o ? 1 : 0);
    Road *r = vrsh_toroad(L, idx);
    if (r) {
        /* a road object: its Welch spectra and cross-spectrum */
        WelchSpec ws = { welch_default_segment(r), 0.5, WIN_HANN };
        double *n = NULL, *Gl = NULL, *Gr = NULL, *Cr = NULL, *Ci = NULL;
        char err[200];
        size_t cap = ws.seg / 2 + 1;
        double *buf = lua_newuserdatauv(L, 5 * cap * sizeof(double), 0);   /* before the mallocs */
        size_t m = road_welch(r, &ws, &n, &Gl, &Gr, &Cr, &Ci, err, sizeof err);
        if (!m) luaL_error(L, "%s: %s", fnn, err);
        size_t k = 0;
        for (size_t j = 0; j < m; j++) {
            if (has_band && (n[j] < band[0] || n[j] > band[1])) continue;
            buf[k] = n[j]; buf[cap + k] = Gl[j]; buf[2 * cap + k] = Gr[j]; buf[3 * cap + k] = Cr[j]; buf[4 * cap + k] = Ci[j];
            k++;
        }
        free(n); free(Gl); free(Gr); free(Cr); free(Ci);
        if (k < 2) luaL_error(L, "%s: the road's spectrum has fewer than 2 points in the band", fnn);
        lr->nn = k; lr->n = buf; lr->Gl = buf + cap; lr->Gr = buf + 2 * cap; lr->Cre = buf + 3 * cap; lr->Cim = buf + 4 * cap;
        lr->gamma = NULL;
        snprintf(label, llen, "road (Welch)");
        return;
    }
    IsoSpec s;
    iso8608_defaults(&s);
    s.nmin = band[0]; s.nmax = band[1];
    const char *cls = NULL;
    if (lua_type(L, idx) == LUA_TSTRING) {
        cls = lua_tostring(L, idx);
        s.Gd0 = iso8608_class_Gd0(cls);
        if (isnan(s.Gd0)) luaL_error(L, "%s: road class must be one of A .. H (got %s)", fn, cls);
    } else if (lua_istable(L, idx)) {
        static const char *const names[] = { "Gd0", "w", "class", "band", NULL };
        vrsh_checkopts(L, idx, fn, names, VRSH_OPTS_ONE);
        if (vrsh_optfield(L, idx, "class") == LUA_TSTRING) {
            cls = lua_tostring(L, -1);
            s.Gd0 = iso8608_class_Gd0(cls);
            if (isnan(s.Gd0)) luaL_error(L, "%s: road class must be one of A .. H (got %s)", fn, cls);
        }
        lua_pop(L, 1);
        s.Gd0 = vrsh_optnum(L, idx, fn, "Gd0", cls ? s.Gd0 : NAN, 0, 1, 1, " m^3");
        if (isnan(s.Gd0)) luaL_error(L, "%s: the road table needs 'Gd0' (m^3) or 'class'", fn);
        s.w = vrsh_optnum(L, idx, fn, "w", 2.0, 0, 1, 10, "");
    } else {
        luaL_error(L, "%s: argument 2 must be a road, an ISO class letter or {Gd0 =, w =} (got %s)", fn,
                   luaL_typename(L, idx));
    }
    if (cls) snprintf(s.cls, sizeof s.cls, "%s", cls);
    s.tracks = vrsh_optchoice(L, o, fn, "tracks", tracks_names[ISO_INDEPENDENT], tracks_names);
    s.B = vrsh_optnum(L, o, fn, "separation", s.B, 0, 1, 100, " m");
    if (s.tracks == ISO_AMMON) {
        if (!cls || iso8608_ammon_class(cls, &s.am_Op, &s.am_p) < 0)
            luaL_error(L, "%s: tracks = \"ammon\" needs a road of class A .. E", fn);
    }
    double pts = vrsh_optnum(L, o, fn, "points", 2000, 1, 1, MAX_POINTS, "");
    size_t np = (size_t)pts;
    double *buf = lua_newuserdatauv(L, 4 * np * sizeof(double), 0);
    double *n = buf, *G = buf + np, *g = buf + 2 * np;
    for (size_t k = 0; k < np; k++) {
        n[k] = s.nmin * pow(s.nmax / s.nmin, (double)k / (double)(np - 1));
        G[k] = s.Gd0 * pow(n[k] / ISO8608_N0, -s.w);
        g[k] = sqrt(fmax(0.0, fmin(1.0, iso8608_coherence2(&s, n[k]))));
    }
    lr->nn = np; lr->n = n; lr->Gl = lr->Gr = G; lr->gamma = g; lr->Cre = lr->Cim = NULL;
    snprintf(label, llen, "Gd0 %g, w %g", s.Gd0, s.w);
}

static void push_stats(lua_State *L, double Fs, double sd)
{
    double dlc = sd / Fs;
    vrsh_setnum(L, "Fs", Fs);
    vrsh_setnum(L, "sd", sd);
    vrsh_setnum(L, "dlc", dlc);
    vrsh_setnum(L, "kdmax", 1.0 + 1.64 * dlc);
    vrsh_setnum(L, "nu", 1.0 + 6.0 * dlc * dlc + 3.0 * dlc * dlc * dlc * dlc);
    vrsh_setnum(L, "kd_p05", 1.0 - 1.6448536269514722 * dlc);     /* a Gaussian force */
    vrsh_setnum(L, "kd_p95", 1.0 + 1.6448536269514722 * dlc);
}

/* spectral.dlc(t, road, {speed = | speeds =, tracks =, friction =, ...}) */
static int l_spectral_dlc(lua_State *L)
{
    const char *fn = "spectral.dlc";
    const Vehicle *v = vrsh_checkvehicle(L, 1);
    static const char *const names[] = { "speed", "speeds", "tracks", "friction", "separation", "points", "band", NULL };
    if (lua_type(L, 3) != LUA_TTABLE)
        return luaL_error(L, "%s: argument 3 must be the options table {speed = km/h, ...} (got %s)", fn, luaL_typename(L, 3));
    lua_settop(L, 3);
    vrsh_checkopts(L, 3, fn, names, VRSH_OPTS_LIST);
    int fr = vrsh_optchoice(L, 3, fn, "friction", friction_names[LIN_FRICTION_OFF], friction_names);
    size_t ns = 0;
    double *speeds = optlist(L, 3, fn, "speeds", 0, MAX_KMH, &ns);   /* stack: ..., [speeds] */
    int many = speeds != NULL;
    double one;
    if (!many) {
        if (vrsh_optfield(L, 3, "speed") == LUA_TNIL) return luaL_error(L, "%s: option 'speed' (km/h) or 'speeds' is required", fn);
        lua_pop(L, 1);
        one = vrsh_optnum(L, 3, fn, "speed", 0, 0, 1, MAX_KMH, " km/h");
        speeds = &one;
        ns = 1;
    } else if (vrsh_optfield(L, 3, "speed") != LUA_TNIL) {
        return luaL_error(L, "%s: give option 'speed' or 'speeds', not both", fn);
    } else lua_pop(L, 1);
    LinRoad lr;
    char label[64];
    road_spectra(L, 2, 3, fn, &lr, label, sizeof label);
    const char *tr = "measured";
    if (!vrsh_toroad(L, 2)) {
        int ti = vrsh_optchoice(L, 3, fn, "tracks", tracks_names[ISO_INDEPENDENT], tracks_names);
        tr = tracks_names[ti];
    }
    double sdw[VEH_MAXTYRE], sda[VEH_MAXTYRE];
    char err[200];
    if (many) lua_createtable(L, (int)ns, 0);
    for (size_t s = 0; s < ns; s++) {
        if (linear_spectral(v, fr, speeds[s] / 3.6, &lr, sdw, sda, err, sizeof err) != 0)
            return luaL_error(L, "%s: %s", fn, err);
        lua_createtable(L, 0, 8);
        vrsh_setnum(L, "speed", speeds[s]);
        lua_pushliteral(L, "spectral"); lua_setfield(L, -2, "method");
        lua_pushstring(L, friction_names[fr]); lua_setfield(L, -2, "friction");
        lua_pushstring(L, tr); lua_setfield(L, -2, "tracks");
        lua_pushstring(L, label); lua_setfield(L, -2, "road");
        lua_pushinteger(L, (lua_Integer)lr.nn); lua_setfield(L, -2, "points");
        lua_createtable(L, v->ntyre, 0);
        for (int t = 0; t < v->ntyre; t++) {
            lua_createtable(L, 0, 10);
            lua_pushstring(L, v->desc.tyre[t].name); lua_setfield(L, -2, "name");
            lua_pushinteger(L, v->taxle[t] + 1); lua_setfield(L, -2, "axle");
            lua_pushstring(L, v->ttrack[t] ? "R" : "L"); lua_setfield(L, -2, "side");
            push_stats(L, v->tFS[t], sdw[t]);
            lua_rawseti(L, -2, t + 1);
        }
        lua_setfield(L, -2, "wheels");
        lua_createtable(L, v->naxle, 0);
        for (int a = 0; a < v->naxle; a++) {
            lua_createtable(L, 0, 9);
            lua_pushfstring(L, "%d", a + 1); lua_setfield(L, -2, "name");
            lua_pushinteger(L, a + 1); lua_setfield(L, -2, "axle");
            push_stats(L, v->axle_FS[a], sda[a]);
            lua_rawseti(L, -2, a + 1);
        }
        lua_setfield(L, -2, "axles");
        if (many) lua_rawseti(L, -2, (lua_Integer)s + 1);
    }
    return 1;
}

static const luaL_Reg truck_methods[] = { { "modes", t_modes }, { "frf", t_frf }, { NULL, NULL } };
static const luaL_Reg spectral_lib[] = { { "dlc", l_spectral_dlc }, { NULL, NULL } };

int vrsh_open_linear(lua_State *L)
{
    /* the methods join the truck's __methods (l_truck.c's __index finds them
     * there) and its completion list */
    luaL_getmetatable(L, "vrsh.truck");
    vrsh_addnames(L, -1, NULL, 0, 0, truck_methods);
    lua_pop(L, 1);
    luaL_newlib(L, spectral_lib);
    lua_setglobal(L, "spectral");
    return 0;
}
