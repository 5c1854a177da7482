/* l_road_analysis.c — the road's analysis methods: r:psd, r:coherence,
 * r:classify, r:iri and r:stats.  Thin, like the constructors in l_road.c:
 * checks the options, calls road_analysis.c, pushes the tables. */
#include "vrsh.h"
#include "l_road.h"
#include "road.h"
#include "profile_io.h"
#include "road_analysis.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Welch options shared by psd and coherence; returns bands per octave */
static int welch_opts(lua_State *L, int t, const char *fn, const Road *r, WelchSpec *ws, int *track)
{
    static const char *const names[] = { "track", "method", "segment", "overlap", "window", "bands", NULL };
    static const char *const tracks[] = { "left", "right", "both", NULL };
    static const char *const methods[] = { "welch", NULL };
    static const char *const windows[] = { "hann", "hamming", "rect", NULL };
    ws->seg = welch_default_segment(r); ws->overlap = 0.5; ws->window = WIN_HANN;
    if (track) *track = 0;
    if (lua_isnoneornil(L, t)) return 0;
    vrsh_checkopts(L, t, fn, names, VRSH_OPTS_ONE);
    if (track) *track = vrsh_optchoice(L, t, fn, "track", "left", tracks);
    (void)vrsh_optchoice(L, t, fn, "method", "welch", methods);
    double seg = vrsh_optnum(L, t, fn, "segment", (double)ws->seg * r->dx, 8.0 * r->dx, 0, road_length(r) + r->dx, " m");
    ws->seg = (size_t)floor(seg / r->dx + 0.5);
    if (ws->seg > r->n) ws->seg = r->n;
    ws->overlap = vrsh_optnum(L, t, fn, "overlap", 0.5, 0.0, 0, 0.95, "");
    ws->window = vrsh_optchoice(L, t, fn, "window", "hann", windows);
    double bands = vrsh_optnum(L, t, fn, "bands", 0.0, 0.0, 0, 24.0, " per octave");
    if (bands != floor(bands)) {                   /* not silently cut to a whole number */
        char b[32];
        luaL_error(L, "%s: option 'bands' must be a whole number of bands per octave (got %s)", fn,
                   vrsh_fmtnum(b, sizeof b, bands));
    }
    return (int)bands;
}

static int m_psd(lua_State *L)
{
    const char *fn = "road:psd";
    Road *r = vrsh_checkroad(L, 1);
    WelchSpec ws;
    int track;
    int bands = welch_opts(L, 2, fn, r, &ws, &track);
    double *n = NULL, *G[2] = { NULL, NULL };
    char err[200];
    /* the Lua-owned buffer first, so no Lua error can strike while the
     * core's malloc'd arrays are alive */
    double *buf = lua_newuserdatauv(L, 2 * (ws.seg / 2 + 1) * sizeof(double), 0);
    size_t m = road_welch(r, &ws, &n, &G[0], &G[1], NULL, NULL, err, sizeof err);
    if (!m) luaL_error(L, "%s: %s", fn, err);
    for (size_t k = 0; k < m; k++) {
        buf[k] = n[k];
        buf[m + k] = track == 2 ? 0.5 * (G[0][k] + G[1][k]) : G[track][k];
    }
    free(n); free(G[0]); free(G[1]);
    const double *pn = buf, *pg = buf + m;
    size_t nb = m;
    if (bands > 0) {
        size_t cap = 64 * (size_t)bands;
        double *nc = lua_newuserdatauv(L, 2 * cap * sizeof(double), 0), *gc = nc + cap;   /* stays on the stack */
        nb = psd_bands(m, buf, buf + m, buf[0], 0.5 / r->dx, bands, nc, gc, cap);
        pn = nc; pg = gc;
    }
    lua_createtable(L, 0, 4);
    vrsh_pusharray(L, pn, nb); lua_setfield(L, -2, "n");
    vrsh_pusharray(L, pg, nb); lua_setfield(L, -2, "Gd");
    static const char *tn[] = { "left", "right", "both" };
    lua_pushstring(L, tn[track]); lua_setfield(L, -2, "track");
    vrsh_setnum(L, "segment", (double)ws.seg * r->dx);
    return 1;
}

static int m_coherence(lua_State *L)
{
    const char *fn = "road:coherence";
    Road *r = vrsh_checkroad(L, 1);
    WelchSpec ws;
    int bands = welch_opts(L, 2, fn, r, &ws, NULL);
    size_t m = ws.seg / 2 + 1, cap = bands > 0 ? 64 * (size_t)bands : m;
    /* the Lua-owned buffer first, so no Lua error can strike while the
     * core's malloc'd arrays are alive */
    double *buf = lua_newuserdatauv(L, 2 * (cap > m ? cap : m) * sizeof(double), 0);
    double *n = NULL, *coh2 = NULL;
    char err[200];
    size_t nb = road_coherence(r, &ws, bands, &n, &coh2, err, sizeof err);
    if (!nb) luaL_error(L, "%s: %s", fn, err);
    memcpy(buf, n, nb * sizeof(double));
    memcpy(buf + nb, coh2, nb * sizeof(double));
    free(n); free(coh2);
    lua_createtable(L, 0, 3);
    vrsh_pusharray(L, buf, nb); lua_setfield(L, -2, "n");
    vrsh_pusharray(L, buf + nb, nb); lua_setfield(L, -2, "coh2");
    vrsh_setnum(L, "segment", (double)ws.seg * r->dx);
    return 1;
}

static int m_classify(lua_State *L)
{
    static const char *const names[] = { "band", NULL };
    const char *fn = "road:classify";
    Road *r = vrsh_checkroad(L, 1);
    double nmin = 0.011, nmax = 2.83;
    if (!lua_isnoneornil(L, 2)) {
        vrsh_checkopts(L, 2, fn, names, VRSH_OPTS_ONE);
        if (vrsh_optfield(L, 2, "band") != LUA_TNIL) {
            if (!lua_istable(L, -1) || lua_rawlen(L, -1) != 2) luaL_error(L, "%s: option 'band' must be {nmin, nmax} in cycle/m", fn);
            lua_rawgeti(L, -1, 1); lua_rawgeti(L, -2, 2);
            nmin = lua_tonumber(L, -2); nmax = lua_tonumber(L, -1);
            if (!(nmin > 0) || !(nmax > nmin)) luaL_error(L, "%s: option 'band' must be {nmin, nmax} with 0 < nmin < nmax", fn);
            lua_pop(L, 2);
        }
        lua_pop(L, 1);
    }
    RoadClass c;
    char err[200];
    if (road_classify(r, nmin, nmax, &c, err, sizeof err) != 0) luaL_error(L, "%s: %s", fn, err);
    lua_createtable(L, 0, 5);
    lua_pushstring(L, c.cls); lua_setfield(L, -2, "class");
    vrsh_setnum(L, "Gd0", c.Gd0); vrsh_setnum(L, "w", c.w);
    static const char *tn[] = { "left", "right" };
    for (int t = 0; t < 2; t++) {
        lua_createtable(L, 0, 3);
        lua_pushstring(L, c.cls_s[t]); lua_setfield(L, -2, "class");
        vrsh_setnum(L, "Gd0", c.Gd0_s[t]); vrsh_setnum(L, "w", c.w_s[t]);
        lua_setfield(L, -2, tn[t]);
    }
    return 1;
}

/* a segment length: metres, or a string "0.1mi", "100 m", "1km", "528ft" */
static double segment_opt(lua_State *L, int t, const char *fn)
{
    int ty = vrsh_optfield(L, t, "segment");
    double seg = 0.0;
    if (ty == LUA_TNUMBER) seg = lua_tonumber(L, -1);
    else if (ty == LUA_TSTRING) {
        const char *s = lua_tostring(L, -1);
        char *end;
        double v = strtod(s, &end);
        while (*end == ' ') end++;
        double m = end > s && *end ? profile_unit(end) : 0.0;
        if (end == s || !*end || !m)
            luaL_error(L, "%s: option 'segment' must be metres or a length with its unit like '0.1mi', '100m', '1km', '528ft' (got '%s')", fn, s);
        seg = v * m;
    } else if (ty != LUA_TNIL)
        luaL_error(L, "%s: option 'segment' must be metres or a string like '0.1mi' (got %s)", fn, luaL_typename(L, -1));
    lua_pop(L, 1);
    if (ty != LUA_TNIL && !(seg > 0 && isfinite(seg))) {
        char b[32];
        luaL_error(L, "%s: option 'segment' must be > 0 m (got %s)", fn, vrsh_fmtnum(b, sizeof b, seg));
    }
    return seg;
}

static int m_iri(lua_State *L)
{
    static const char *const names[] = { "segment", NULL };
    const char *fn = "road:iri";
    Road *r = vrsh_checkroad(L, 1);
    double seg = 0.0;
    char err[200];
    if (!lua_isnoneornil(L, 2)) {
        vrsh_checkopts(L, 2, fn, names, VRSH_OPTS_ONE);
        seg = segment_opt(L, 2, fn);
    }
    if (seg == 0.0) {                              /* the whole road */
        double iri[2], hri;
        if (road_iri(r, iri, err, sizeof err) != 0 || road_hri(r, &hri, err, sizeof err) != 0) {
            if (strcmp(err, "interrupted") == 0) luaL_error(L, "interrupted");
            luaL_error(L, "%s: %s", fn, err);
        }
        lua_createtable(L, 0, 4);
        vrsh_setnum(L, "left", iri[0]); vrsh_setnum(L, "right", iri[1]);
        vrsh_setnum(L, "mean", 0.5 * (iri[0] + iri[1])); vrsh_setnum(L, "hri", hri);
        return 1;
    }
    static const char *const cols[] = { "from", "to", "left", "right", "mean", "hri" };
    size_t cap = road_iri_nseg(r, seg), n;
    if (cap > IRI_MAXSEG) {
        char b1[32];
        luaL_error(L, "%s: more than %d segments of %s m", fn, IRI_MAXSEG, vrsh_fmtnum(b1, sizeof b1, seg));
    }
    IriSegment *sg = lua_newuserdatauv(L, cap * sizeof *sg, 0);     /* Lua's memory: nothing leaks */
    if (road_iri_segments(r, seg, sg, cap, &n, err, sizeof err) != 0) {
        if (strcmp(err, "interrupted") == 0) luaL_error(L, "interrupted");
        luaL_error(L, "%s: %s", fn, err);
    }
    lua_createtable(L, (int)n, 1);
    for (size_t k = 0; k < n; k++) {
        lua_createtable(L, 0, 6);
        double v[6] = { sg[k].from, sg[k].to, sg[k].iri[0], sg[k].iri[1], 0.5 * (sg[k].iri[0] + sg[k].iri[1]), sg[k].hri };
        for (int c = 0; c < 6; c++) { lua_pushnumber(L, v[c]); lua_setfield(L, -2, cols[c]); }
        lua_rawseti(L, -2, (lua_Integer)k + 1);
    }
    lua_createtable(L, 6, 0);                      /* report's column order */
    for (int c = 0; c < 6; c++) { lua_pushstring(L, cols[c]); lua_rawseti(L, -2, c + 1); }
    lua_setfield(L, -2, "columns");
    return 1;
}

static int m_stats(lua_State *L)
{
    Road *r = vrsh_checkroad(L, 1);
    TrackStats st[2];
    road_stats(r, st);
    lua_createtable(L, 0, 5);
    vrsh_setnum(L, "length", road_length(r)); vrsh_setnum(L, "dx", r->dx);
    lua_pushinteger(L, (lua_Integer)r->n); lua_setfield(L, -2, "n");
    static const char *tn[] = { "left", "right" };
    for (int t = 0; t < 2; t++) {
        lua_createtable(L, 0, 4);
        vrsh_setnum(L, "rms", st[t].rms); vrsh_setnum(L, "mean", st[t].mean);
        vrsh_setnum(L, "min", st[t].min); vrsh_setnum(L, "max", st[t].max);
        lua_setfield(L, -2, tn[t]);
    }
    return 1;
}

const luaL_Reg vrsh_road_analysis[] = {
    { "psd", m_psd },
    { "coherence", m_coherence },
    { "classify", m_classify },
    { "iri", m_iri },
    { "stats", m_stats },
    { NULL, NULL }
};
