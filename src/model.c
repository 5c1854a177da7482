/* model.c — forces of links and tyres and the equations of motion of any
 * vehicle (vrsh-model(7), FORCES, EQUATIONS OF MOTION), as loops over the
 * compiled rows of vehicle.c: each element's compression (or wheel
 * displacement) is a short dot product with the state, and its force goes
 * back through the same row (J^T F).  Mirror pairs are summed pairwise before
 * they reach a DOF, so mirrored roads give mirrored results to the last bit.
 * The right-hand side takes four units (or two tyre pairs, or four DOFs) at
 * a time in the lanes of a vector (vmath.h; AVX2 where the CPU has it), from
 * the groups vehicle.c compiles: each lane computes its element with the
 * scalar formulas' operations in their order, so the values are those of
 * one element at a time, to the last bit, and lanes.c's. */
#include "model.h"
#include "vmath.h"
#include <math.h>
#include <string.h>

void model_init(Model *m, const Vehicle *veh, const Road *r, double v)
{
    m->veh = veh;
    m->road = r;
    m->v = v;
}

/* e^-2a for 0 <= a <= 20 (what tanh_fast needs) to about 1 ulp, inline:
 * y = -2a = k ln2 + r with |r| <= ln2/2 (Cody-Waite: ln2 split so k ln2_hi is
 * exact), e^r by a polynomial of degree 11 (vmath.h's EXPN_*: the Taylor
 * series economised, within 3.1e-18 of e^r before rounding; e^y is within
 * 3.9e-16 relative), evaluated in Estrin's scheme for a short dependency
 * chain, times 2^k built from its bits: k is read from the bits of the
 * shifted sum, with no conversion to an integer, so a NaN flows through to
 * the result.  Five times cheaper than a call to the C library's exp. */
static inline double exp_m2(double a)
{
    const double inv_ln2 = EXPN_INV_LN2, ln2_hi = EXPN_LN2_HI, ln2_lo = EXPN_LN2_LO, shift = EXPN_SHIFT;
    union { double d; unsigned long long u; } ks, two;
    /* k in the low bits of the mantissa: a (-2 / ln2) is y / ln2 to the bit
     * (scaling by 2 is exact), so y = -2a is not on the path to k */
    ks.d = a * (-2.0 * inv_ln2) + shift;
    double y = -2.0 * a;
    double kf = ks.d - shift;
    double r = (y - kf * ln2_hi) - kf * ln2_lo;
    double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
    /* c0 = c1 = 1 */
    double p01 = 1.0 + r, p23 = EXPN_C2 + r * EXPN_C3, p45 = EXPN_C4 + r * EXPN_C5;
    double p67 = EXPN_C6 + r * EXPN_C7, p89 = EXPN_C8 + r * EXPN_C9, pab = EXPN_C10 + r * EXPN_C11;
    double p03 = p01 + r2 * p23, p47 = p45 + r2 * p67, p8b = p89 + r2 * pab;
    double p07 = p03 + r4 * p47;
    double p = p07 + r8 * p8b;
    two.u = (ks.u - 0x4338000000000000ULL + 1023) << 52;
    return p * two.d;
}

/* The friction's smoothing: tanh|x| = (1 - e)/(1 + e) with e = exp(-2|x|),
 * one exponential and one division, no branch.  Past |x| = 20 e is clamped
 * at e^-40, where the quotient is 1 exactly (as is tanh to double
 * precision from |x| = 19.1).  Near 0 the 1 - e cancels, which costs
 * relative accuracy but not absolute: the error is below 2.3e-16 for every
 * x (relative below 4.4e-16 once |x| >= 0.35; tests/c/test_lanes.c), far
 * under what a force of fr * tanh can show.  Odd, so mirrored roads stay mirrored; NaN stays NaN
 * (it fails the clamp's comparison).  lanes.c computes the same, lane by lane. */
static inline double tanh_fast(double x)
{
    double a = fabs(x);
    if (a > 20.0) a = 20.0;
    double e = exp_m2(a);
    return copysign((1.0 - e) / (1.0 + e), x);
}

double model_tanh(double x) { return tanh_fast(x); }
double model_exp_m2(double a) { return exp_m2(a); }

/* four units' values of one term: x[i[0]] .. x[i[3]] */
VMATH_INLINE vlane gather(const double *x, const int *i)
{
    return (vlane){ x[i[0]], x[i[1]], x[i[2]], x[i[3]] };
}

/* two units' values of one term, each in two lanes: x[i[0]] twice, x[i[1]] twice */
VMATH_INLINE vlane gather2(const double *x, const int *i)
{
    return (vlane){ x[i[0]], x[i[0]], x[i[1]], x[i[1]] };
}

/* x + y in the even lanes, x - y in the odd (a pair's Z + P and Z - P, S and R) */
VMATH_INLINE vlane plus_minus(vlane x, vlane y)
{
    const vmask odd = { 0, 5, 2, 7 };
    return __builtin_shuffle(x + y, x - y, odd);
}

/* two tyre pairs (Vehicle's VehTPair h, an element in each lane: e, e + 1,
 * e + 2, e + 3), the values of their terms given (gather2's form: each
 * unit's in two lanes): forces into FV, S and R into ST.  The road is read
 * four elements at a time (past the last tyre into the padding lanes of an
 * odd last pair, within ModelRoad) */
VMATH_INLINE void tyre_pairs(const VehTPair *P, vlane q0, vlane w0, vlane q1, vlane w1, vlane qp, vlane wp,
                             const ModelRoad *in, int h, double *FV, double *ST)
{
    vlane c0 = vload(P->zc[0]), c1 = vload(P->zc[1]), cp = vload(P->pc);
    vlane z = c0 * q0 + c1 * q1;
    vlane zd = c0 * w0 + c1 * w1;
    vlane p = cp * qp, pd = cp * wp;
    vlane u = vload(in->r + VEH_GU * h) - plus_minus(z, p), ud = vload(in->rd + VEH_GU * h) - plus_minus(zd, pd);
    vmask on = vload(P->dS) + u > 0.0;
    vlane F = vload(P->FS) + vload(P->k) * u + vload(P->c) * ud;
    F = sel(on & (F > 0.0), F, splat(0.0));
    vstore(FV + VEH_GU * h, F);
    vlane T = F - vload(P->FS);
    const vmask first = { 0, 0, 2, 2 }, second = { 1, 1, 3, 3 };
    vstore(ST + VEH_GU * h, plus_minus(__builtin_shuffle(T, first), __builtin_shuffle(T, second)));
}

/* a group's sums and differences of its units' a and b forces: a + b and
 * a - b in the lanes whose unit is a pair, a and a in the others */
VMATH_INLINE void pair_sr(const VehGroup *G, const vlane *a, const vlane *b, vlane *S, vlane *R)
{
    *S = *a + *b;
    *R = *a - *b;
    if (!G->allpair) {
        vmask pm;
        memcpy(&pm, G->pairm, sizeof pm);
        *S = sel(pm, *S, *a);
        *R = sel(pm, *R, *a);
    }
}

/* four units' S and R at SR[2u], SR[2u + 1] */
VMATH_INLINE void store_sr(double *sr, vlane S, vlane R)
{
    const vmask lo = { 0, 4, 1, 5 }, hi = { 2, 6, 3, 7 };
    vstore(sr, __builtin_shuffle(S, R, lo));
    vstore(sr + VEH_GU, __builtin_shuffle(S, R, hi));
}

/* two doubles: x[s[0]], x[s[1]]; from memory */
typedef double vhalf __attribute__((vector_size(2 * sizeof(double))));
VMATH_INLINE vhalf gather_h(const double *x, const int *s) { return (vhalf){ x[s[0]], x[s[1]] }; }
VMATH_INLINE vhalf hload(const double *p)
{
    vhalf x;
    memcpy(&x, p, sizeof x);
    return x;
}

/* the interleaved state y = [q_0, qdot_0, q_1, qdot_1, ...]
 * (model_rhs_road_il): four units' values of one term, q in *q and qdot in
 * *w, from the pairs at y + i2[0 .. 3] (i2 = 2 dof): four loads of two */
VMATH_INLINE void gather_qw(const double *y, const int *i2, vlane *q, vlane *w)
{
    vhalf a = hload(y + i2[0]), b = hload(y + i2[1]), c = hload(y + i2[2]), d = hload(y + i2[3]);
    vlane ac = __builtin_shufflevector(a, c, 0, 1, 2, 3), bd = __builtin_shufflevector(b, d, 0, 1, 2, 3);
    *q = __builtin_shuffle(ac, bd, (vmask){ 0, 4, 2, 6 });
    *w = __builtin_shuffle(ac, bd, (vmask){ 1, 5, 3, 7 });
}

/* gather2's form from the interleaved state: two units' q and qdot, each in two lanes */
VMATH_INLINE void gather2_qw(const double *y, const int *i2, vlane *q, vlane *w)
{
    vlane ab = __builtin_shufflevector(hload(y + i2[0]), hload(y + i2[1]), 0, 1, 2, 3);
    *q = __builtin_shuffle(ab, (vmask){ 0, 0, 2, 2 });
    *w = __builtin_shuffle(ab, (vmask){ 1, 1, 3, 3 });
}

/* d[0 .. n) = s[0 .. n) for n >= VW, a vector at a time (the last may
 * overlap the one before) */
VMATH_INLINE void copy_v(double *restrict d, const double *restrict s, int n)
{
    int i = 0;
    for (; i < n - VW; i += VW) {
        vstore(d + i, vload(s + i));
        __asm__("");   /* not a call of memcpy for a few vectors */
    }
    vstore(d + n - VW, vload(s + n - VW));
}

/* x[s[0]], x[s[0] + 1], x[s[2]], x[s[2] + 1], from two loads of four (x
 * must extend two past s[0] + 1 and s[2] + 1: the lanes read past the pairs
 * are dropped) */
VMATH_INLINE vlane gather_pairs(const double *x, const int *s)
{
    const vmask lo_lo = { 0, 1, 4, 5 };
    return __builtin_shuffle(vload(x + s[0]), vload(x + s[2]), lo_lo);
}

/* the forces of a group's links (up on their upper bodies) at
 * compressions d, rates dd, and th = tanh(dd / vmu) where the group has
 * friction: F = k d + c dd, plus fr th where fr is not 0, plus
 * kbs (d - fd) past the stop; each lane as one link alone */
VMATH_INLINE vlane link_force(const VehGroup *G, vlane d, vlane dd, vlane th)
{
    vlane F = vload(G->k) * d + vload(G->c) * dd;
    if (G->fric) {
        vlane fr = vload(G->fr);
        F = sel_ne0(fr, F + fr * th, F);
    }
    vlane fd = vload(G->fd);
    return sel_gt(d, fd, F + vload(G->kbs) * (d - fd), F);
}

/* the total forces of a group's tyres s (0: e, 1: e + 1) on the road
 * (>= 0): static load FS and compression dS, road minus wheel u, road rate
 * minus wheel rate ud; k*delta + c*(rd - xid) with delta = dS + u, k*dS
 * being FS, and 0 off the road */
VMATH_INLINE vlane tyre_force(const VehGroup *G, int s, vlane u, vlane ud)
{
    vmask on = vload(G->dS[s]) + u > 0.0;
    vlane F = vload(G->FS[s]) + vload(G->k) * u + vload(G->c) * ud;
    return sel(on & (F > 0.0), F, splat(0.0));
}

void model_rhs(const Model *m, double t, const double *y, double *dy, double *FT, double *D)
{
    ModelRoad in;
    model_road(m, t, &in);
    model_rhs_road(m, &in, y, dy, FT, D);
}

/* four DOFs' derivatives from d0 on, their accelerations a given: in the
 * plain layout a alone (the caller copies qdot), interleaved
 * [qdot_d0, a_0, qdot_d0+1, a_1] and [qdot_d0+2, a_2, qdot_d0+3, a_3] */
VMATH_INLINE void put_dofs(const double *y, double *dy, int n, int d0, vlane a, int il)
{
    if (il) {
        vlane y0 = vload(y + 2 * d0), y1 = vload(y + 2 * d0 + VW);
        vstore(dy + 2 * d0, __builtin_shuffle(y0, a, (vmask){ 1, 4, 3, 5 }));
        vstore(dy + 2 * d0 + VW, __builtin_shuffle(y1, a, (vmask){ 1, 6, 3, 7 }));
    } else {
        vstore(dy + n + d0, a);
    }
}

/* The units four at a time (Vehicle's groups), a unit in each lane of a
 * vector, the arms of the force laws selected per lane: every value is
 * computed by the operations of the one-element formulas (vrsh-model(7),
 * FORCES) in one order, the order lanes.c keeps too (tests/c/test_lanes.c).
 * Padding lanes compute values that are never stored where a result is.
 * il (a constant in each caller): the state and its derivative
 * interleaved, [q_0, qdot_0, q_1, qdot_1, ...], so that a DOF's q and qdot
 * are one load; the same operations on the same values otherwise. */
VMATH_INLINE void rhs(const Model *m, const ModelRoad *in, const double *restrict y, double *restrict dy,
                      double *restrict FT, double *restrict D, const int il)
{
    const Vehicle *v = m->veh;
    const int n = v->ndof;
    const double *q = y, *w = y + n;
    /* rows of vectors, two per group (see Vehicle): S and R of every unit
     * and the zeros (and four to spare for gather_pairs); Delta_a and Delta_b
     * of the link groups; Fa and Fb of the tyre groups */
    double SR[VEH_GU * (2 * (VEH_MAXLINK + VEH_MAXTYRE) / VEH_GU + 2)] __attribute__((aligned(32)));
    double DL[2 * VEH_MAXLINK] __attribute__((aligned(32))), FV[2 * VEH_MAXTYRE] __attribute__((aligned(32)));

    for (int g = 0; g < v->nlgrp; g++) {
        const VehGroup *G = &v->lg[g];
        const int (*i)[VEH_GU] = G->zd, (*ip)[VEH_GU] = G->pd;
        vlane c0 = vload(G->zc[0]), c1 = vload(G->zc[1]), c2 = vload(G->zc[2]), c3 = vload(G->zc[3]);
        vlane cp0 = vload(G->pc[0]), cp1 = vload(G->pc[1]);
        vlane z, p, zd, pd;
        if (il) {
            /* each term's q and qdot at once, the sums in the order below */
            vlane a0, b0, a1, b1;
            gather_qw(y, G->zq[0], &a0, &b0);
            gather_qw(y, G->zq[1], &a1, &b1);
            vlane z01 = c0 * a0 + c1 * a1, zd01 = c0 * b0 + c1 * b1;
            gather_qw(y, G->zq[2], &a0, &b0);
            gather_qw(y, G->zq[3], &a1, &b1);
            z = z01 + (c2 * a0 + c3 * a1);
            zd = zd01 + (c2 * b0 + c3 * b1);
            gather_qw(y, G->pq[0], &a0, &b0);
            gather_qw(y, G->pq[1], &a1, &b1);
            p = cp0 * a0 + cp1 * a1;
            pd = cp0 * b0 + cp1 * b1;
        } else {
            /* two short sums, not one chain: the lower body's terms, the upper's */
            z = (c0 * gather(q, i[0]) + c1 * gather(q, i[1])) + (c2 * gather(q, i[2]) + c3 * gather(q, i[3]));
            p = cp0 * gather(q, ip[0]) + cp1 * gather(q, ip[1]);
            /* the rates' gathers read their indices again: the compiler would
             * keep all 24 in registers from the compressions' and spill them */
            __asm__("" ::: "memory");
            zd = (c0 * gather(w, i[0]) + c1 * gather(w, i[1])) + (c2 * gather(w, i[2]) + c3 * gather(w, i[3]));
            pd = cp0 * gather(w, ip[0]) + cp1 * gather(w, ip[1]);
        }
        vlane da = z + p, db = z - p, dda = zd + pd, ddb = zd - pd, tha = da, thb = db;
        if (G->fric) {
            /* the friction's tanh: of a and b in one vector when only units
             * 0 and 1 of the group have friction */
            vlane inv_vmu = vload(G->inv_vmu), xa = dda * inv_vmu, xb = ddb * inv_vmu;
            if (G->fric01) {
                const vmask lo_lo = { 0, 1, 4, 5 }, hi = { 2, 3, 2, 3 };
                tha = tanh_v(__builtin_shuffle(xa, xb, lo_lo));
                thb = __builtin_shuffle(tha, hi);
            } else {
                tha = tanh_v(xa);
                if (G->pair) thb = tanh_v(xb);
            }
        }
        vlane Fa = link_force(G, da, dda, tha), S = Fa, R = Fa;
        if (D) {
            if (v->vdrun) store_sr(DL + 2 * VEH_GU * g, da, db);   /* element order */
            else { vstore(DL + 2 * VEH_GU * g, da); vstore(DL + 2 * VEH_GU * g + VEH_GU, db); }
        }
        if (G->pair) {
            vlane Fb = link_force(G, db, ddb, thb);
            pair_sr(G, &Fa, &Fb, &S, &R);
        }
        store_sr(SR + 2 * VEH_GU * g, S, R);
    }
    double *ST = SR + 2 * VEH_GU * v->nlgrp;
    for (int g = 0; g < v->ntgrp; g++) {
        const VehGroup *G = &v->tg[g];
        const int *e = G->e;
        vlane c0 = vload(G->zc[0]), c1 = vload(G->zc[1]), cp = vload(G->pc[0]);
        vlane z, zd, p, pd;
        if (il) {
            vlane a0, b0, a1, b1;
            gather_qw(y, G->zq[0], &a0, &b0);
            gather_qw(y, G->zq[1], &a1, &b1);
            z = c0 * a0 + c1 * a1;
            zd = c0 * b0 + c1 * b1;
            gather_qw(y, G->pq[0], &a0, &b0);
            p = cp * a0;
            pd = cp * b0;
        } else {
            z = c0 * gather(q, G->zd[0]) + c1 * gather(q, G->zd[1]);
            zd = c0 * gather(w, G->zd[0]) + c1 * gather(w, G->zd[1]);
            p = cp * gather(q, G->pd[0]);
            pd = cp * gather(w, G->pd[0]);
        }
        vlane ra = gather(in->r, e), rda = gather(in->rd, e);
        vlane Fa = tyre_force(G, 0, ra - (z + p), rda - (zd + pd));
        vlane Ta = Fa - vload(G->FS[0]), S = Ta, R = Ta;   /* the dynamic part, felt by the body */
        vstore(FV + 2 * VEH_GU * g, Fa);
        if (G->pair) {
            vlane Fb = tyre_force(G, 1, gather(in->r + 1, e) - (z - p), gather(in->rd + 1, e) - (zd - pd));
            vlane Tb = Fb - vload(G->FS[1]);
            vstore(FV + 2 * VEH_GU * g + VEH_GU, Fb);
            pair_sr(G, &Ta, &Tb, &S, &R);
        }
        store_sr(ST + 2 * VEH_GU * g, S, R);
    }
    /* every tyre's second Z term is padding on one DOF (tz1): loaded once */
    const int tz1 = v->tz1;
    const vlane q1z = tz1 >= 0 ? splat(il ? y[2 * tz1] : q[tz1]) : splat(0.0);
    const vlane w1z = tz1 >= 0 ? splat(il ? y[2 * tz1 + 1] : w[tz1]) : splat(0.0);
    for (int h = 0; h < v->ntpair; h++) {
        const VehTPair *P = &v->tp[h];
        vlane q0, w0, q1 = q1z, w1 = w1z, qp, wp;
        if (il) {
            gather2_qw(y, P->zq[0], &q0, &w0);
            gather2_qw(y, P->pq, &qp, &wp);
            if (tz1 < 0) gather2_qw(y, P->zq[1], &q1, &w1);
        } else {
            q0 = gather2(q, P->zd[0]); w0 = gather2(w, P->zd[0]);
            qp = gather2(q, P->pd); wp = gather2(w, P->pd);
            if (tz1 < 0) { q1 = gather2(q, P->zd[1]); w1 = gather2(w, P->zd[1]); }
        }
        tyre_pairs(P, q0, w0, q1, w1, qp, wp, in, h, FV, ST);
    }
    if (FT) {
        if (v->ntpair && v->ntyre >= VW) copy_v(FT, FV, v->ntyre);
        else for (int t = 0; t < v->ntyre; t++) FT[t] = FV[v->vft[t]];
    }
    if (D) {
        if (v->vdrun) copy_v(D, DL, v->nsusp);
        else for (int k = 0; k < v->nsusp; k++) D[k] = DL[v->vdl[k]];
    }
    /* padding terms: coefficient 0 on the slot that holds 0, adding exactly 0 */
    vstore(SR + v->vzslot, splat(0.0));
    if (v->ndgrp) {
        /* four DOFs at a time, the paired groups first */
        int g = 0;
        for (; g < v->np2grp; g++) {
            /* the padding terms add (0 * 0 (+ 0 * 0)), exactly +0 */
            const int d0 = v->vd[g], (*s)[VEH_GU] = v->vdslot[g];
            const double (*c)[VEH_GU] = v->vdcoef[g];
            if (!il) vstore(dy + d0, vload(w + d0));
            vlane a = vload(c[0]) * gather_pairs(SR, s[0]) + vload(c[1]) * gather_pairs(SR, s[1]);
            put_dofs(y, dy, n, d0, a + splat(0.0), il);
        }
        for (; g < v->npgrp; g++) {
            const int d0 = v->vd[g], (*s)[VEH_GU] = v->vdslot[g];
            const double (*c)[VEH_GU] = v->vdcoef[g];
            if (!il) vstore(dy + d0, vload(w + d0));
            vlane a = vload(c[0]) * gather_pairs(SR, s[0]) + vload(c[1]) * gather_pairs(SR, s[1]);
            if (v->gw == 3) a = a + vload(c[2]) * gather_pairs(SR, s[2]);
            else a = a + (vload(c[2]) * gather_pairs(SR, s[2]) + vload(c[3]) * gather_pairs(SR, s[3]));
            put_dofs(y, dy, n, d0, a, il);
        }
        for (; g < v->ndgrp; g++) {
            const int d0 = v->vd[g], (*s)[VEH_GU] = v->vdslot[g];
            const double (*c)[VEH_GU] = v->vdcoef[g];
            if (!il) vstore(dy + d0, vload(w + d0));
            vlane a = vload(c[0]) * gather(SR, s[0]) + vload(c[1]) * gather(SR, s[1]);
            if (v->gw == 3) a = a + vload(c[2]) * gather(SR, s[2]);
            else a = a + (vload(c[2]) * gather(SR, s[2]) + vload(c[3]) * gather(SR, s[3]));
            put_dofs(y, dy, n, d0, a, il);
        }
        if (v->vd2 >= 0) {
            /* the last two DOFs, two lanes */
            const int d0 = v->vd2, (*s)[2] = v->vd2slot;
            const double (*c)[2] = v->vd2coef;
            vhalf a = hload(c[0]) * gather_h(SR, s[0]) + hload(c[1]) * gather_h(SR, s[1]);
            if (v->gw == 3) a = a + hload(c[2]) * gather_h(SR, s[2]);
            else a = a + (hload(c[2]) * gather_h(SR, s[2]) + hload(c[3]) * gather_h(SR, s[3]));
            if (il) {
                /* [qdot_d0, a_0, qdot_d0+1, a_1] */
                vlane yy = vload(y + 2 * d0), aa = __builtin_shufflevector(a, a, 0, 1, 0, 1);
                vstore(dy + 2 * d0, __builtin_shuffle(yy, aa, (vmask){ 1, 4, 3, 5 }));
            } else {
                memcpy(dy + d0, w + d0, 2 * sizeof(double));
                memcpy(dy + n + d0, &a, sizeof a);
            }
        }
        return;
    }
    /* the state's q_i, qdot_i, and the derivative's, where they are in either layout */
    const int qs = il ? 2 : 1, wo = il ? 1 : n;
    for (int k = 0; k < n; k++) dy[qs * k] = y[qs * k + wo];
    if (v->gw == 3) {
        for (int k = 0; k < n; k++) {
            const int *s = v->vpslot[k];
            const double *c = v->gpcoef[k];
            dy[qs * k + wo] = c[0] * SR[s[0]] + c[1] * SR[s[1]] + c[2] * SR[s[2]];
        }
    } else if (v->gw == 4) {
        for (int k = 0; k < n; k++) {
            const int *s = v->vpslot[k];
            const double *c = v->gpcoef[k];
            dy[qs * k + wo] = (c[0] * SR[s[0]] + c[1] * SR[s[1]]) + (c[2] * SR[s[2]] + c[3] * SR[s[3]]);
        }
    } else {
        for (int k = 0; k < n; k++) {
            double a = 0.0;
            for (int j = v->gstart[k]; j < v->gstart[k + 1]; j++) a += v->gcoef[j] * SR[v->vslot[j]];
            dy[qs * k + wo] = a * v->inv_mass[k];
        }
    }
}

VMATH_CLONES
void model_rhs_road(const Model *m, const ModelRoad *in, const double *restrict y, double *restrict dy,
                    double *restrict FT, double *restrict D)
{
    rhs(m, in, y, dy, FT, D, 0);
}

VMATH_CLONES
void model_rhs_road_il(const Model *m, const ModelRoad *in, const double *restrict y, double *restrict dy,
                       double *restrict FT, double *restrict D)
{
    rhs(m, in, y, dy, FT, D, 1);
}

void model_interleave(const Vehicle *v, const double *y, double *yi)
{
    const int n = v->ndof;
    for (int k = 0; k < n; k++) { yi[2 * k] = y[k]; yi[2 * k + 1] = y[n + k]; }
}

void model_deinterleave(const Vehicle *v, const double *yi, double *y)
{
    const int n = v->ndof;
    for (int k = 0; k < n; k++) { y[k] = yi[2 * k]; y[n + k] = yi[2 * k + 1]; }
}
