/* lanes.c — model.c's right-hand side and sim.c's RK4 step for LANES runs
 * at once (lanes.h).  Each branch of the one-run code becomes both of its
 * arms, computed in every lane, and a per-lane select: a lane gets the arm
 * its own values take, computed by the same operations in the same order,
 * so the lanes reproduce the one-run path to the last bit.  (The build is
 * ISO C, so no multiply-add is contracted; the AVX2 clone has no FMA.)  An
 * arm no lane can take is skipped, and a select every lane passes is not
 * made (LaneUnit's flags, set with the lanes' numbers).  The RK4 step's
 * combinations and its blow-up check run in the loop of each stage's
 * gather, so a stage's derivative is never stored to be read back. */
#include "lanes.h"
#include "sim_run.h"
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* the vector types and helpers (sel, sel_gt, splat, exp_m2_v, tanh_v), the AVX2
 * clones and the FLT_EVAL_METHOD check: vmath.h */
#define LANES_CLONES VMATH_CLONES
#define LANES_INLINE VMATH_INLINE

/* a link's force in every lane: the friction arm where any lane has
 * friction (selected where fr is not 0, unless no lane's fr is 0), the
 * stop's where any lane has a stop (d > fd fails everywhere when every fd is
 * INFINITY, so that select would return F in every lane) */
LANES_INLINE vlane link_force_v(const LaneUnit *P, int fric, int stop, vlane d, vlane dd)
{
    vlane F = P->k * d + P->c * dd;
    if (fric) {
        vlane Ff = F + P->fr * tanh_v(dd * P->inv_vmu);
        F = fric == LANE_FRIC_ALL ? Ff : sel(P->fr != 0.0, Ff, F);
    }
    if (stop) F = sel_gt(d, P->fd, F + P->kbs * (d - P->fd), F);
    return F;
}

LANES_INLINE vlane tyre_force_v(const LaneUnit *P, int s, vlane u, vlane ud)
{
    vmask on = P->dS[s] + u > 0.0;
    vlane F = P->FS[s] + P->k * u + P->c * ud;
    return sel(on & (F > 0.0), F, splat(0.0));
}

/* the vector at byte offset off from x (the layout's offsets: LaneUnit) */
LANES_INLINE vlane at(const vlane *x, int off) { return *(const vlane *)(const void *)((const char *)x + off); }
LANES_INLINE vlane *at_w(vlane *x, int off) { return (vlane *)(void *)((char *)x + off); }

/* a link unit's S and R into SR[0], SR[1], its compressions into D's rows (when
 * not NULL), with its flags given (constants where the caller knows them) */
LANES_INLINE void link_unit(const LaneUnit *P, int pair, int fric, int stop, const vlane *q, const vlane *w,
                            vlane *SR, vlane *D)
{
    const int *i = P->zq, *ip = P->pq;
    const vlane *c = P->zc, *cp = P->pc;
    vlane z = (c[0] * at(q, i[0]) + c[1] * at(q, i[1])) + (c[2] * at(q, i[2]) + c[3] * at(q, i[3]));
    vlane zd = (c[0] * at(w, i[0]) + c[1] * at(w, i[1])) + (c[2] * at(w, i[2]) + c[3] * at(w, i[3]));
    vlane p = cp[0] * at(q, ip[0]) + cp[1] * at(q, ip[1]), pd = cp[0] * at(w, ip[0]) + cp[1] * at(w, ip[1]);
    vlane da = z + p, dda = zd + pd, db = z - p, ddb = zd - pd;
    vlane Fa = link_force_v(P, fric, stop, da, dda);
    if (D) *at_w(D, P->dq[0]) = da;
    if (pair) {
        vlane Fb = link_force_v(P, fric, stop, db, ddb);
        if (D) *at_w(D, P->dq[1]) = db;
        SR[0] = Fa + Fb;
        SR[1] = Fa - Fb;
    } else {
        SR[0] = SR[1] = Fa;
    }
}

/* a tyre unit's S and R into SR[0], SR[1], its forces into FT (when not NULL) */
LANES_INLINE void tyre_unit(const LaneUnit *P, int pair, const vlane *q, const vlane *w, const LaneRoad *in,
                            vlane *SR, vlane *FT)
{
    const int *i = P->zq, t = P->eo;
    const vlane *c = P->zc;
    vlane z = c[0] * at(q, i[0]) + c[1] * at(q, i[1]), zd = c[0] * at(w, i[0]) + c[1] * at(w, i[1]);
    vlane p = P->pc[0] * at(q, P->pq[0]), pd = P->pc[0] * at(w, P->pq[0]);
    vlane ua = at(in->r, t) - (z + p), uda = at(in->rd, t) - (zd + pd);
    vlane Fa = tyre_force_v(P, 0, ua, uda);
    if (FT) *at_w(FT, t) = Fa;
    vlane Ta = Fa - P->FS[0];
    if (pair) {
        /* element e + 1: the next row (an address offset, not an offset's add) */
        vlane ub = at(in->r + 1, t) - (z - p), udb = at(in->rd + 1, t) - (zd - pd);
        vlane Fb = tyre_force_v(P, 1, ub, udb);
        if (FT) *at_w(FT + 1, t) = Fb;
        vlane Tb = Fb - P->FS[1];
        SR[0] = Ta + Tb;
        SR[1] = Ta - Tb;
    } else {
        SR[0] = SR[1] = Ta;
    }
}

/* model_rhs_road's forces, line for line: S and R of every unit into SR
 * (the link units', then the tyre units'; the zero slot after them is set
 * by the caller).
 * The common kinds of unit have their own code, the flags constants: a
 * paired link with friction in every lane and a stop, one with neither;
 * tyres all in pairs. */
LANES_INLINE void forces(const LaneModel *lm, const LaneRoad *in, const vlane *restrict y, vlane *restrict SR,
                         vlane *restrict FT, vlane *restrict D)
{
    const Vehicle *v = lm->layout;
    const vlane *q = y, *w = y + v->ndof;
    const LaneUnit *P = lm->lu, *Pend = P + v->nlunit;
    for (; P < Pend; P++, SR += 2) {
        switch (P->kind) {
        case LANE_KIND(1, LANE_FRIC_ALL, 1): link_unit(P, 1, LANE_FRIC_ALL, 1, q, w, SR, D); break;
        case LANE_KIND(1, 0, 0): link_unit(P, 1, 0, 0, q, w, SR, D); break;
        default: link_unit(P, P->pair, P->fric, P->stop, q, w, SR, D);
        }
    }
    P = lm->tu;
    Pend = P + v->ntunit;
    if (lm->tpairs)
        for (; P < Pend; P++, SR += 2) tyre_unit(P, 1, q, w, in, SR, FT);
    else
        for (; P < Pend; P++, SR += 2) tyre_unit(P, P->pair, q, w, in, SR, FT);
}

/* What a stage does with the derivative (w, a) of its state: the RK4
 * combinations, fused into the loop of the gather, DOF by DOF, so that no
 * derivative is stored to be read again (the velocity half of a stage's
 * derivative is its state's w, read there).  Each is sim.c's sum, the same
 * operations in the same order: y + h2 k2 and y + h k3 as y + h k, the end
 * y + h6 ((k1 + 2 (k2 + k3)) + k4) with its first sum s taken at the third
 * stage. */
enum { ST_RHS, ST_K2, ST_K3, ST_K4 };
typedef struct Stage {
    const vlane *y, *k1;      /* the step's start, its derivative */
    const vlane *w, *w2;      /* this stage's velocities; K3: k2's (the first stage state's) */
    vlane *out;               /* RHS: the derivative; K2, K3: the next stage state; K4: the new state */
    vlane *a2, *s;            /* k2's accelerations (K2 writes, K3 reads); the sum s (K3 writes, K4 reads) */
    vlane h;                  /* the stage's step: h/2, h, h/6 */
    vmask ok;                 /* K4: the lanes where every coordinate is within SIM_BLOWUP */
} Stage;

LANES_INLINE void stage_dof(Stage *S, int kind, int n, int i, vlane a)
{
    const vlane *y = S->y, *w = S->w;
    vlane *o = S->out;
    if (kind == ST_RHS) {
        o[i] = w[i];
        o[n + i] = a;
    } else if (kind == ST_K2) {
        S->a2[i] = a;
        o[i] = y[i] + S->h * w[i];
        o[n + i] = y[n + i] + S->h * a;
    } else if (kind == ST_K3) {
        o[i] = y[i] + S->h * w[i];
        o[n + i] = y[n + i] + S->h * a;
        S->s[i] = S->k1[i] + 2.0 * (S->w2[i] + w[i]);
        S->s[n + i] = S->k1[n + i] + 2.0 * (S->a2[i] + a);
    } else {
        vlane ov = y[i] + S->h * (S->s[i] + w[i]), oa = y[n + i] + S->h * (S->s[n + i] + a);
        o[i] = ov;
        o[n + i] = oa;
        /* sim_blown's test, |x| <= SIM_BLOWUP (false for a NaN) */
        const vbits mag = VMATH_4(0x7fffffffffffffffULL);
        S->ok &= (vmask)((vlane)((vbits)ov & mag) <= SIM_BLOWUP) & (vmask)((vlane)((vbits)oa & mag) <= SIM_BLOWUP);
    }
}

/* model_rhs_road's J^T F, DOF by DOF, each DOF's acceleration handed to
 * the stage (the padded gathers two DOFs an iteration: the loop's own
 * count and jump were a tenth of it) */
LANES_INLINE void gather(const LaneModel *lm, vlane *restrict SR, Stage *S, int kind)
{
    const Vehicle *v = lm->layout;
    const int n = v->ndof;
    const vlane *g = lm->g;
    const int *s = lm->gso;
    if (v->gw == 3) {
#pragma GCC unroll 2
        for (int i = 0; i < n; i++, g += 4, s += 4)
            stage_dof(S, kind, n, i, g[0] * at(SR, s[0]) + g[1] * at(SR, s[1]) + g[2] * at(SR, s[2]));
    } else if (v->gw == 4) {
#pragma GCC unroll 2
        for (int i = 0; i < n; i++, g += 4, s += 4)
            stage_dof(S, kind, n, i, (g[0] * at(SR, s[0]) + g[1] * at(SR, s[1])) + (g[2] * at(SR, s[2]) + g[3] * at(SR, s[3])));
    } else {
        for (int i = 0; i < n; i++) {
            vlane a = splat(0.0);
            for (int j = v->gstart[i]; j < v->gstart[i + 1]; j++) a += g[j] * at(SR, s[j]);
            stage_dof(S, kind, n, i, a * lm->inv_mass[i]);
        }
    }
}

/* SR's rows: S and R of every unit, and the zero slot after them (zslot,
 * which the forces never write: set once for every stage) */
enum { NSR = 2 * (VEH_MAXLINK + VEH_MAXTYRE) + 1 };

LANES_CLONES
void lanes_rhs(const LaneModel *lm, const LaneRoad *in, const vlane *restrict y, vlane *restrict dy,
               vlane *restrict FT, vlane *restrict D)
{
    vlane SR[NSR];
    Stage S = { .w = y + lm->layout->ndof, .out = dy };
    SR[lm->layout->zslot] = splat(0.0);
    forces(lm, in, y, SR, FT, D);
    gather(lm, SR, &S, ST_RHS);
}

LANES_CLONES
int lanes_rk4(const LaneModel *lm, const double *hl, const vlane *y, const vlane *k1, const LaneRoad *mid,
              const LaneRoad *end, vlane *out)
{
    const int N = lm->layout->nstate, n = lm->layout->ndof;
    vlane yt1[VEH_MAXSTATE], yt2[VEH_MAXSTATE], yt3[VEH_MAXSTATE], s[VEH_MAXSTATE], a2[VEH_MAXDOF], SR[NSR], h;
    for (int l = 0; l < LANES; l++) h[l] = hl[l];
    vlane h2 = 0.5 * h;
#pragma GCC unroll 4   /* three of the loop's six instructions were its own */
    for (int i = 0; i < N; i++) yt1[i] = y[i] + h2 * k1[i];
    Stage S = { .y = y, .k1 = k1, .a2 = a2, .s = s, .ok = ~(vmask){ 0 } };
    SR[lm->layout->zslot] = splat(0.0);
    forces(lm, mid, yt1, SR, NULL, NULL);
    S.w = yt1 + n; S.out = yt2; S.h = h2;
    gather(lm, SR, &S, ST_K2);
    forces(lm, mid, yt2, SR, NULL, NULL);
    S.w = yt2 + n; S.w2 = yt1 + n; S.out = yt3; S.h = h;
    gather(lm, SR, &S, ST_K3);
    forces(lm, end, yt3, SR, NULL, NULL);
    S.w = yt3 + n; S.out = out; S.h = h / 6.0;
    gather(lm, SR, &S, ST_K4);
    int bad = 0;
    for (int l = 0; l < LANES; l++) bad |= (S.ok[l] == 0) << l;
    return bad;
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

/* a unit's rows as byte offsets (LaneUnit), the same in every lane */
static void unit_rows(LaneUnit *P, const VehUnit *U)
{
    for (int j = 0; j < 4; j++) P->zq[j] = U->zd[j] * (int)sizeof(vlane);
    for (int j = 0; j < 2; j++) P->pq[j] = U->pd[j] * (int)sizeof(vlane);
    P->eo = U->e * (int)sizeof(vlane);
    P->pair = U->pair;
}

/* where link units write their compressions: suspension link k's in D's
 * row k, the other links' in the rows past nsusp (lanes.h) */
static void link_rows(LaneModel *lm, const Vehicle *v)
{
    int row[VEH_MAXLINK], spare = v->nsusp;
    for (int e = 0; e < v->nlink; e++) row[e] = -1;
    for (int k = 0; k < v->nsusp; k++) row[v->susp_link[k]] = k;
    for (int e = 0; e < v->nlink; e++) if (row[e] < 0) row[e] = spare++;
    for (int k = 0; k < v->nlunit; k++) {
        const VehUnit *U = &v->lu[k];
        lm->lu[k].dq[0] = row[U->e] * (int)sizeof(vlane);
        lm->lu[k].dq[1] = U->pair ? row[U->e + 1] * (int)sizeof(vlane) : 0;
    }
}

int lanemodel_init(LaneModel *lm, const Vehicle *layout)
{
    memset(lm, 0, sizeof *lm);
    lm->layout = layout;
    lm->ng = layout->gw ? 4 * layout->ndof : layout->gstart[layout->ndof];
    size_t nv = (size_t)lm->ng + (size_t)layout->ndof;
    size_t units = (size_t)(layout->nlunit + layout->ntunit);
    size_t bytes = units * sizeof(LaneUnit) + (nv + 2 * (size_t)layout->ntunit) * sizeof(vlane)
                 + (size_t)lm->ng * sizeof(int) + (size_t)layout->ntunit + 1;
    if (posix_memalign(&lm->mem, 64, bytes) != 0) { lm->mem = NULL; return -1; }
    memset(lm->mem, 0, bytes);
    lm->lu = lm->mem;
    lm->tu = lm->lu + layout->nlunit;
    lm->g = (vlane *)(void *)(lm->tu + layout->ntunit);
    lm->inv_mass = lm->g + lm->ng;
    lm->rtoff = lm->inv_mass + layout->ndof;
    lm->rswap = (vlane_mask *)(void *)(lm->rtoff + layout->ntunit);
    lm->gso = (int *)(void *)(lm->rswap + layout->ntunit);
    lm->rswapany = (unsigned char *)(lm->gso + lm->ng);
    for (int k = 0; k < layout->nlunit; k++) unit_rows(&lm->lu[k], &layout->lu[k]);
    link_rows(lm, layout);
    lm->tpairs = 1;
    for (int k = 0; k < layout->ntunit; k++) {
        unit_rows(&lm->tu[k], &layout->tu[k]);
        lm->tpairs &= layout->tu[k].pair;
    }
    for (int j = 0; j < lm->ng; j++)
        lm->gso[j] = (layout->gw ? layout->gpslot[j / 4][j % 4] : layout->gslot[j]) * (int)sizeof(vlane);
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
    /* a unit needs the friction arm when any lane has friction there (and
     * no select when every lane has), the stop's when any lane has a stop */
    for (int k = 0; k < v->nlunit; k++) {
        LaneUnit *P = &lm->lu[k];
        int some = 0, all = 1;
        P->stop = 0;
        for (int j = 0; j < LANES; j++) {
            some |= P->fr[j] != 0.0;
            all &= P->fr[j] != 0.0;
            P->stop |= P->fd[j] < INFINITY;
        }
        P->fric = all ? LANE_FRIC_ALL : some ? LANE_FRIC_SOME : 0;
        P->kind = LANE_KIND(P->pair, P->fric, P->stop);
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

/* the transpose of rows a0..a3: t[j] = (a0[j], a1[j], a2[j], a3[j]) */
LANES_INLINE void transpose4(vlane a0, vlane a1, vlane a2, vlane a3, vlane t[4])
{
    vlane e0 = __builtin_shuffle(a0, a1, (vmask){ 0, 4, 2, 6 }), o0 = __builtin_shuffle(a0, a1, (vmask){ 1, 5, 3, 7 });
    vlane e1 = __builtin_shuffle(a2, a3, (vmask){ 0, 4, 2, 6 }), o1 = __builtin_shuffle(a2, a3, (vmask){ 1, 5, 3, 7 });
    t[0] = __builtin_shuffle(e0, e1, (vmask){ 0, 1, 4, 5 });
    t[2] = __builtin_shuffle(e0, e1, (vmask){ 2, 3, 6, 7 });
    t[1] = __builtin_shuffle(o0, o1, (vmask){ 0, 1, 4, 5 });
    t[3] = __builtin_shuffle(o0, o1, (vmask){ 2, 3, 6, 7 });
}

/* both tracks' cubics (road_eval2's) in every lane at tt: p[l] points to
 * lane l's piece, its two halves (y, b of both tracks; c2, c3) transposed
 * into one vector per coefficient and track */
LANES_INLINE void piece_v(const double *p0, const double *p1, const double *p2, const double *p3, vlane tt,
                          vlane *h0, vlane *dh0, vlane *h1, vlane *dh1)
{
    vlane lo[4], hi[4];
    transpose4(vload(p0), vload(p1), vload(p2), vload(p3), lo);
    transpose4(vload(p0 + 4), vload(p1 + 4), vload(p2 + 4), vload(p3 + 4), hi);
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
    vlane tl = vload(t);
    vlane vt = V * tl;
    /* two passes: every unit's piece address first, then the pieces, so
     * that the loads of every unit are in flight together (in one pass each
     * unit's loads waited on its own chain of address arithmetic, and the
     * roads took a quarter longer) */
    vlane TT[VEH_MAXTYRE];
    vmask MID[VEH_MAXTYRE], POS[VEH_MAXTYRE], A[VEH_MAXTYRE];
    for (int u = 0; u < v->ntunit; u++) {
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
        vmask i = ((vmask)kk - 0x4330000000000000LL) + up;
        TT[u] = (us - fi) * dx;
        /* the pieces' addresses, cf + 8 i, in one vector of integers */
        A[u] = lm->rcf + (i << 6);
        MID[u] = mid;
        POS[u] = pos;
    }
    for (int u = 0; u < v->ntunit; u++) {
        const int k = v->tu[u].e;
        const vmask a = A[u], mid = MID[u], pos = POS[u];
        const double *p0 = (const double *)(intptr_t)a[0], *p1 = (const double *)(intptr_t)a[1];
        const double *p2 = (const double *)(intptr_t)a[2], *p3 = (const double *)(intptr_t)a[3];
        vlane h0, dh0, h1, dh1;
        piece_v(p0, p1, p2, p3, TT[u], &h0, &dh0, &h1, &dh1);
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
