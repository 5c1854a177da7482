/* lanes.c — model.c's right-hand side and sim.c's RK4 step for LANES runs
 * at once (lanes.h).  Each branch of the one-run code becomes both of its
 * arms, computed in every lane, and a per-lane select: a lane gets the arm
 * its own values take, computed by the same operations in the same order,
 * so the lanes reproduce the one-run path to the last bit.  (The build is
 * ISO C, so no multiply-add is contracted; the AVX2 clone has no FMA.) */
#include "lanes.h"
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
    size_t bytes = units * sizeof(LaneUnit) + nv * sizeof(vlane) + (size_t)layout->nlunit + 1;
    if (posix_memalign(&lm->mem, 64, bytes) != 0) { lm->mem = NULL; return -1; }
    memset(lm->mem, 0, bytes);
    lm->lu = lm->mem;
    lm->tu = lm->lu + layout->nlunit;
    lm->g = (vlane *)(void *)(lm->tu + layout->ntunit);
    lm->inv_mass = lm->g + lm->ng;
    lm->fric = (unsigned char *)(lm->inv_mass + layout->ndof);
    for (int l = 0; l < LANES; l++) lanemodel_set(lm, l, NULL);
    return 0;
}

void lanemodel_free(LaneModel *lm)
{
    free(lm->mem);
    memset(lm, 0, sizeof *lm);
}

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
}

void lanes_road_lane(const LaneModel *lm, int l, double t, LaneRoad *in)
{
    const int nt = lm->layout->ntyre;
    ModelRoad r;
    if (lm->m[l]) model_road(lm->m[l], t, &r);
    for (int k = 0; k < nt; k++) {
        in->r[k][l] = lm->m[l] ? r.r[k] : 0.0;
        in->rd[k][l] = lm->m[l] ? r.rd[k] : 0.0;
    }
}

void lanes_road(const LaneModel *lm, const double *t, LaneRoad *in)
{
    for (int l = 0; l < LANES; l++) lanes_road_lane(lm, l, t[l], in);
}
