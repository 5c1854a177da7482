/* lanes.c — model.c's right-hand side and sim.c's RK4 step for LANES runs
 * at once (lanes.h).  Each branch of the one-run code becomes both of its
 * arms, computed in every lane, and a per-lane select: a lane gets the arm
 * its own values take, computed by the same operations in the same order,
 * so the lanes reproduce the one-run path to the last bit.  (The build is
 * ISO C, so no multiply-add is contracted; the AVX2 clone has no FMA.) */
#include "lanes.h"
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* the vector types and helpers (sel, splat, exp_neg_v, tanh_v), the AVX2
 * clones and the FLT_EVAL_METHOD check: vmath.h */
#define LANES_CLONES VMATH_CLONES
#define LANES_INLINE VMATH_INLINE

LANES_INLINE vlane link_force_v(const LaneUnit *P, int fric, const vlane *dp, const vlane *ddp)
{
    vlane d = *dp, dd = *ddp;
    vlane F = P->k * d + P->c * dd;
    if (fric) F = sel(P->fr != 0.0, F + P->fr * tanh_v(dd * P->inv_vmu), F);
    return sel(d > P->fd, F + P->kbs * (d - P->fd), F);
}

LANES_INLINE vlane tyre_force_v(const LaneUnit *P, int s, const vlane *up, const vlane *udp)
{
    vlane u = *up, ud = *udp;
    vmask on = P->dS[s] + u > 0.0;
    vlane F = P->FS[s] + P->k * u + P->c * ud;
    return sel(on & (F > 0.0), F, splat(0.0));
}

/* model_rhs_road, line for line */
LANES_INLINE void rhs(const LaneModel *lm, const LaneRoad *in, const vlane *restrict y, vlane *restrict dy,
                      vlane *restrict FT, vlane *restrict D)
{
    const Vehicle *v = lm->layout;
    const int n = v->ndof;
    const vlane *q = y, *w = y + n;
    vlane SR[2 * (VEH_MAXLINK + VEH_MAXTYRE) + 1], dl[VEH_MAXLINK];
    const unsigned char *fric = lm->fric;

    for (int k = 0; k < v->nlunit; k++) {
        const VehUnit *U = &v->lu[k];
        const LaneUnit *P = &lm->lu[k];
        const int *i = U->zd, *ip = U->pd;
        const vlane *c = P->zc, *cp = P->pc;
        vlane z = (c[0] * q[i[0]] + c[1] * q[i[1]]) + (c[2] * q[i[2]] + c[3] * q[i[3]]);
        vlane zd = (c[0] * w[i[0]] + c[1] * w[i[1]]) + (c[2] * w[i[2]] + c[3] * w[i[3]]);
        vlane p = cp[0] * q[ip[0]] + cp[1] * q[ip[1]], pd = cp[0] * w[ip[0]] + cp[1] * w[ip[1]];
        vlane da = z + p, dda = zd + pd, db = z - p, ddb = zd - pd;
        vlane Fa = link_force_v(P, fric[k], &da, &dda);
        dl[U->e] = z + p;
        if (U->pair) {
            vlane Fb = link_force_v(P, fric[k], &db, &ddb);
            dl[U->e + 1] = z - p;
            SR[2 * k] = Fa + Fb;
            SR[2 * k + 1] = Fa - Fb;
        } else {
            SR[2 * k] = SR[2 * k + 1] = Fa;
        }
    }
    vlane *ST = SR + 2 * v->nlunit;
    for (int k = 0; k < v->ntunit; k++) {
        const VehUnit *U = &v->tu[k];
        const LaneUnit *P = &lm->tu[k];
        int t = U->e;
        const int *i = U->zd;
        const vlane *c = P->zc;
        vlane z = c[0] * q[i[0]] + c[1] * q[i[1]], zd = c[0] * w[i[0]] + c[1] * w[i[1]];
        vlane p = P->pc[0] * q[U->pd[0]], pd = P->pc[0] * w[U->pd[0]];
        vlane ua = in->r[t] - (z + p), uda = in->rd[t] - (zd + pd);
        vlane Fa = tyre_force_v(P, 0, &ua, &uda);
        if (FT) FT[t] = Fa;
        vlane Ta = Fa - P->FS[0];
        if (U->pair) {
            vlane ub = in->r[t + 1] - (z - p), udb = in->rd[t + 1] - (zd - pd);
            vlane Fb = tyre_force_v(P, 1, &ub, &udb);
            if (FT) FT[t + 1] = Fb;
            vlane Tb = Fb - P->FS[1];
            ST[2 * k] = Ta + Tb;
            ST[2 * k + 1] = Ta - Tb;
        } else {
            ST[2 * k] = ST[2 * k + 1] = Ta;
        }
    }
    if (D)
        for (int k = 0; k < v->nsusp; k++) D[k] = dl[v->susp_link[k]];
    for (int i = 0; i < n; i++) dy[i] = w[i];
    SR[v->zslot] = splat(0.0);
    const vlane *g = lm->g;
    if (v->gw == 3) {
        for (int i = 0; i < n; i++) {
            const int *s = v->gpslot[i];
            const vlane *c = g + 4 * i;
            dy[n + i] = c[0] * SR[s[0]] + c[1] * SR[s[1]] + c[2] * SR[s[2]];
        }
    } else if (v->gw == 4) {
        for (int i = 0; i < n; i++) {
            const int *s = v->gpslot[i];
            const vlane *c = g + 4 * i;
            dy[n + i] = (c[0] * SR[s[0]] + c[1] * SR[s[1]]) + (c[2] * SR[s[2]] + c[3] * SR[s[3]]);
        }
    } else {
        for (int i = 0; i < n; i++) {
            vlane a = splat(0.0);
            for (int j = v->gstart[i]; j < v->gstart[i + 1]; j++) a += g[j] * SR[v->gslot[j]];
            dy[n + i] = a * lm->inv_mass[i];
        }
    }
}

LANES_CLONES
void lanes_rhs(const LaneModel *lm, const LaneRoad *in, const vlane *restrict y, vlane *restrict dy,
               vlane *restrict FT, vlane *restrict D)
{
    rhs(lm, in, y, dy, FT, D);
}

LANES_CLONES
void lanes_rk4(const LaneModel *lm, const double *hl, const vlane *y, const vlane *k1, const LaneRoad *mid,
               const LaneRoad *end, vlane *out)
{
    const int N = lm->layout->nstate;
    vlane yt[VEH_MAXSTATE], k2[VEH_MAXSTATE], k3[VEH_MAXSTATE], k4[VEH_MAXSTATE], h;
    for (int l = 0; l < LANES; l++) h[l] = hl[l];
    vlane h2 = 0.5 * h;
    for (int i = 0; i < N; i++) yt[i] = y[i] + h2 * k1[i];
    rhs(lm, mid, yt, k2, NULL, NULL);
    for (int i = 0; i < N; i++) yt[i] = y[i] + h2 * k2[i];
    rhs(lm, mid, yt, k3, NULL, NULL);
    for (int i = 0; i < N; i++) yt[i] = y[i] + h * k3[i];
    rhs(lm, end, yt, k4, NULL, NULL);
    vlane h6 = h / 6.0;
    for (int i = 0; i < N; i++) out[i] = y[i] + h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

static int same_ints(const int *a, const int *b, int n) { return memcmp(a, b, (size_t)n * sizeof *a) == 0; }

static int same_unit(const VehUnit *a, const VehUnit *b)
{
    return a->e == b->e && a->pair == b->pair && a->nz == b->nz && a->np == b->np
        && same_ints(a->zd, b->zd, 4) && same_ints(a->pd, b->pd, 2);
}

int lanes_compatible(const Vehicle *a, const Vehicle *b)
{
    if (a == b) return 1;
    if (a->ndof != b->ndof || a->nstate != b->nstate || a->ntyre != b->ntyre || a->nlink != b->nlink
        || a->nlunit != b->nlunit || a->ntunit != b->ntunit || a->nsusp != b->nsusp
        || a->gw != b->gw || a->zslot != b->zslot)
        return 0;
    for (int k = 0; k < a->nlunit; k++) if (!same_unit(&a->lu[k], &b->lu[k])) return 0;
    for (int k = 0; k < a->ntunit; k++) if (!same_unit(&a->tu[k], &b->tu[k])) return 0;
    if (!same_ints(a->susp_link, b->susp_link, a->nsusp)) return 0;
    if (a->gw) {
        for (int i = 0; i < a->ndof; i++) if (!same_ints(a->gpslot[i], b->gpslot[i], 4)) return 0;
        return 1;
    }
    return same_ints(a->gstart, b->gstart, a->ndof + 1) && same_ints(a->gslot, b->gslot, a->gstart[a->ndof]);
}

int lanemodel_init(LaneModel *lm, const Vehicle *layout)
{
    memset(lm, 0, sizeof *lm);
    lm->layout = layout;
    lm->ng = layout->gw ? 4 * layout->ndof : layout->gstart[layout->ndof];
    size_t nv = (size_t)lm->ng + (size_t)layout->ndof;
    size_t units = (size_t)(layout->nlunit + layout->ntunit);
    size_t bytes = units * sizeof(LaneUnit) + (nv + 2 * (size_t)layout->ntunit) * sizeof(vlane)
                 + (size_t)(layout->nlunit + layout->ntunit) + 1;
    if (posix_memalign(&lm->mem, 64, bytes) != 0) { lm->mem = NULL; return -1; }
    memset(lm->mem, 0, bytes);
    lm->lu = lm->mem;
    lm->tu = lm->lu + layout->nlunit;
    lm->g = (vlane *)(void *)(lm->tu + layout->ntunit);
    lm->inv_mass = lm->g + lm->ng;
    lm->rtoff = lm->inv_mass + layout->ndof;
    lm->rswap = (vlane_mask *)(void *)(lm->rtoff + layout->ntunit);
    lm->fric = (unsigned char *)(lm->rswap + layout->ntunit);
    lm->rswapany = lm->fric + layout->nlunit;
    for (int l = 0; l < LANES; l++) lanemodel_set(lm, l, NULL);
    return 0;
}

void lanemodel_free(LaneModel *lm)
{
    free(lm->mem);
    memset(lm, 0, sizeof *lm);
}

static void set_road(LaneModel *lm, int l, const Model *m);

static void set_unit(LaneUnit *P, const VehUnit *U, int l)
{
    for (int j = 0; j < 4; j++) P->zc[j][l] = U->zc[j];
    for (int j = 0; j < 2; j++) {
        P->pc[j][l] = U->pc[j];
        P->FS[j][l] = U->FS[j];
        P->dS[j][l] = U->dS[j];
    }
    P->k[l] = U->k; P->c[l] = U->c; P->fr[l] = U->fr;
    P->inv_vmu[l] = U->inv_vmu; P->kbs[l] = U->kbs; P->fd[l] = U->fd;
}

void lanemodel_set(LaneModel *lm, int l, const Model *m)
{
    const Vehicle *v = m ? m->veh : lm->layout;
    lm->m[l] = m;
    for (int k = 0; k < v->nlunit; k++) set_unit(&lm->lu[k], &v->lu[k], l);
    for (int k = 0; k < v->ntunit; k++) set_unit(&lm->tu[k], &v->tu[k], l);
    if (v->gw) {
        for (int i = 0; i < v->ndof; i++)
            for (int j = 0; j < 4; j++) lm->g[4 * i + j][l] = v->gpcoef[i][j];
    } else {
        for (int j = 0; j < lm->ng; j++) lm->g[j][l] = v->gcoef[j];
    }
    for (int i = 0; i < v->ndof; i++) lm->inv_mass[i][l] = v->inv_mass[i];
    /* a unit needs the friction arm when any lane has friction there */
    for (int k = 0; k < v->nlunit; k++) {
        lm->fric[k] = 0;
        for (int j = 0; j < LANES; j++) lm->fric[k] |= lm->lu[k].fr[j] != 0.0;
    }
    set_road(lm, l, m);
}

/* what lanes_road reads of lane l: its road's numbers, or harmless ones
 * (a pointer to zeros, to read at index 0) when it reads no road in vectors */
static void set_road(LaneModel *lm, int l, const Model *m)
{
    static const double zeros[8];
    const Vehicle *v = m ? m->veh : lm->layout;
    const Road *r = m ? m->road : NULL;
    int vec = r && v->tplain;   /* vectors: no footprint */
    lm->rone &= ~(1 << l);
    if (r && !vec) lm->rone |= 1 << l;
    lm->rlive[l] = vec ? -1 : 0;
    lm->rv[l] = vec ? m->v : 0.0;
    lm->rinv_dx[l] = vec ? r->inv_dx : 0.0;
    lm->rdx[l] = vec ? r->dx : 0.0;
    lm->rumax[l] = vec ? (double)(long long)(r->n - 1) : 1.0;
    lm->rhend[0][l] = vec ? r->h[0][r->n - 1] : 0.0;
    lm->rhend[1][l] = vec ? r->h[1][r->n - 1] : 0.0;
    lm->rcf[l] = (long long)(intptr_t)(vec ? r->cf : zeros);
    for (int u = 0; u < v->ntunit; u++) {
        int k = v->tu[u].e;
        lm->rtoff[u][l] = v->toff[k];
        lm->rswap[u][l] = v->ttrack[k] ? -1 : 0;
        lm->rswapany[u] = 0;
        for (int j = 0; j < LANES; j++) lm->rswapany[u] |= lm->rswap[u][j] != 0;
    }
}

void lanes_road_lane(const LaneModel *lm, int l, double t, LaneRoad *in)
{
    /* straight into the lane's column: r[k][l] is double k * LANES + l */
    double *r = (double *)(void *)in->r + l, *rd = (double *)(void *)in->rd + l;
    if (lm->m[l]) {
        model_road_strided(lm->m[l], t, r, rd, LANES);
    } else {
        for (int k = 0; k < lm->layout->ntyre; k++) r[k * LANES] = rd[k * LANES] = 0.0;
    }
}

/* A vlane from 4 doubles anywhere (an unaligned load). */
LANES_INLINE vlane load4(const double *p)
{
    vlane x;
    memcpy(&x, p, sizeof x);
    return x;
}

typedef long long vsel __attribute__((vector_size(LANES * sizeof(long long))));

/* the transpose of rows a0..a3: t[j] = (a0[j], a1[j], a2[j], a3[j]) */
LANES_INLINE void transpose4(vlane a0, vlane a1, vlane a2, vlane a3, vlane t[4])
{
    vlane e0 = __builtin_shuffle(a0, a1, (vsel){ 0, 4, 2, 6 }), o0 = __builtin_shuffle(a0, a1, (vsel){ 1, 5, 3, 7 });
    vlane e1 = __builtin_shuffle(a2, a3, (vsel){ 0, 4, 2, 6 }), o1 = __builtin_shuffle(a2, a3, (vsel){ 1, 5, 3, 7 });
    t[0] = __builtin_shuffle(e0, e1, (vsel){ 0, 1, 4, 5 });
    t[2] = __builtin_shuffle(e0, e1, (vsel){ 2, 3, 6, 7 });
    t[1] = __builtin_shuffle(o0, o1, (vsel){ 0, 1, 4, 5 });
    t[3] = __builtin_shuffle(o0, o1, (vsel){ 2, 3, 6, 7 });
}

/* both tracks' cubics (road_eval2's) in every lane at tt: p[l] points to
 * lane l's piece, its two halves (y, b of both tracks; c2, c3) transposed
 * into one vector per coefficient and track */
LANES_INLINE void piece_v(const double *p0, const double *p1, const double *p2, const double *p3, vlane tt,
                          vlane *h0, vlane *dh0, vlane *h1, vlane *dh1)
{
    vlane lo[4], hi[4];
    transpose4(load4(p0), load4(p1), load4(p2), load4(p3), lo);
    transpose4(load4(p0 + 4), load4(p1 + 4), load4(p2 + 4), load4(p3 + 4), hi);
    *h0 = lo[0] + tt * (lo[2] + tt * (hi[0] + tt * hi[2]));
    *dh0 = lo[2] + tt * (2.0 * hi[0] + tt * 3.0 * hi[2]);
    *h1 = lo[1] + tt * (lo[3] + tt * (hi[1] + tt * hi[3]));
    *dh1 = lo[3] + tt * (2.0 * hi[1] + tt * 3.0 * hi[3]);
}

/* model_road_strided's plain loop (road_eval2 per unit) in every lane at
 * once, the same operations on the same values lane by lane: x = vt - toff,
 * flat before the start, the last heights past the end, else the spline
 * piece's cubic; then the lanes with footprints one by one.  A lane that
 * reads no road here has speed 0 and fails x > 0, so it gets 0 and 0 * 0. */
LANES_CLONES
void lanes_road(const LaneModel *lm, const double *t, LaneRoad *in)
{
    const Vehicle *v = lm->layout;
    const vlane V = lm->rv, inv_dx = lm->rinv_dx, dx = lm->rdx, umax = lm->rumax;
    const vmask live = lm->rlive;   /* others: speed 0, harmless numbers */
    const vlane zero = splat(0.0);
    vlane tl = load4(t);
    vlane vt = V * tl;
    for (int u = 0; u < v->ntunit; u++) {
        const int k = v->tu[u].e;
        vlane x = vt - lm->rtoff[u];
        vmask pos = (x > 0.0) & live;
        vlane uu = x * inv_dx;
        vmask mid = pos & ~(vmask)(uu >= umax);
        vlane us = sel(mid, uu, zero);
        /* i = (size_t)us and (double)i without conversions (0 <= us < 2^52):
         * adding 2^52 rounds us to an integer whose bits hold it, one too
         * many when it rounded up; the comparison's mask is -1 there */
        vlane kk = us + 0x1p52, ri = kk - 0x1p52;
        vmask up = ri > us;
        vlane fi = ri - (vlane)((vbits)up & (vbits)splat(1.0));
        vsel i = ((vsel)kk - 0x4330000000000000LL) + up;
        vlane tt = (us - fi) * dx;
        /* the pieces' addresses, cf + 8 i, in one vector of integers */
        vsel a = lm->rcf + (i << 6);
        const double *p0 = (const double *)(intptr_t)a[0], *p1 = (const double *)(intptr_t)a[1];
        const double *p2 = (const double *)(intptr_t)a[2], *p3 = (const double *)(intptr_t)a[3];
        vlane h0, dh0, h1, dh1;
        piece_v(p0, p1, p2, p3, tt, &h0, &dh0, &h1, &dh1);
        h0 = sel(mid, h0, sel(pos, lm->rhend[0], zero));
        h1 = sel(mid, h1, sel(pos, lm->rhend[1], zero));
        vlane hd0 = V * sel(mid, dh0, zero), hd1 = V * sel(mid, dh1, zero);
        if (lm->rswapany[u]) {
            vmask sw = lm->rswap[u];
            vlane g0 = sel(sw, h1, h0), g1 = sel(sw, h0, h1), gd0 = sel(sw, hd1, hd0), gd1 = sel(sw, hd0, hd1);
            h0 = g0; h1 = g1; hd0 = gd0; hd1 = gd1;
        }
        in->r[k] = h0;
        in->rd[k] = hd0;
        if (v->tu[u].pair) {
            in->r[k + 1] = h1;
            in->rd[k + 1] = hd1;
        }
    }
    /* lanes with no road (idle or flat) got 0 above, as model_road gives;
     * the lanes with footprints are read one by one */
    if (lm->rone)
        for (int l = 0; l < LANES; l++)
            if (lm->rone >> l & 1) lanes_road_lane(lm, l, t[l], in);
}
