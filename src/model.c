/* model.c — forces of links and tyres and the equations of motion of any
 * vehicle (vrsh-model(7), FORCES, EQUATIONS OF MOTION), as loops over the
 * compiled rows of vehicle.c: each element's compression (or wheel
 * displacement) is a short dot product with the state, and its force goes
 * back through the same row (J^T F).  Mirror pairs are summed pairwise before
 * they reach a DOF, so mirrored roads give mirrored results to the last bit. */
#include "model.h"
#include <math.h>
#include <string.h>

void model_init(Model *m, const Vehicle *veh, const Road *r, double v)
{
    m->veh = veh;
    m->road = r;
    m->v = v;
}

/* e^y for -40 <= y <= 0 (what tanh_fast needs) to about 1 ulp, inline:
 * y = k ln2 + r with |r| <= ln2/2 (Cody-Waite: ln2 split so k ln2_hi is
 * exact), e^r by its Taylor series to r^13 (the remainder is below 5e-18),
 * evaluated in Estrin's scheme for a short dependency chain, times 2^k built
 * from its bits: k is read from the bits of the shifted sum, with no
 * conversion to an integer, so a NaN flows through to the result.  Five
 * times cheaper than a call to the C library's exp. */
static inline double exp_neg(double y)
{
    const double inv_ln2 = 1.4426950408889634, ln2_hi = 0x1.62e42fee00000p-1, ln2_lo = 0x1.a39ef35793c76p-33;
    const double shift = 0x1.8p52;                 /* adding it rounds to an integer */
    union { double d; unsigned long long u; } ks, two;
    ks.d = y * inv_ln2 + shift;                    /* k in the low bits of the mantissa */
    double kf = ks.d - shift;
    double r = (y - kf * ln2_hi) - kf * ln2_lo;
    double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
    /* 1/n! for n = 0 .. 13 */
    double p01 = 1.0 + r, p23 = 0.5 + r * (1.0 / 6.0), p45 = (1.0 / 24.0) + r * (1.0 / 120.0);
    double p67 = (1.0 / 720.0) + r * (1.0 / 5040.0), p89 = (1.0 / 40320.0) + r * (1.0 / 362880.0);
    double pab = (1.0 / 3628800.0) + r * (1.0 / 39916800.0), pcd = (1.0 / 479001600.0) + r * (1.0 / 6227020800.0);
    double p03 = p01 + r2 * p23, p47 = p45 + r2 * p67, p8b = p89 + r2 * pab;
    double p07 = p03 + r4 * p47, p8d = p8b + r4 * pcd;
    double p = p07 + r8 * p8d;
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
    double a = fabs(x), y = -2.0 * a;
    if (y < -40.0) y = -40.0;
    double e = exp_neg(y);
    return copysign((1.0 - e) / (1.0 + e), x);
}

double model_tanh(double x) { return tanh_fast(x); }

#if defined(__GNUC__)
#define HOT_INLINE static inline __attribute__((always_inline))
#else
#define HOT_INLINE static inline
#endif

/* the force of a link (up on its upper body) at compression d, rate dd */
HOT_INLINE double link_force(const VehUnit *U, double d, double dd)
{
    double F = U->k * d + U->c * dd;
    if (U->fr != 0.0) F += U->fr * tanh_fast(dd * U->inv_vmu);
    if (d > U->fd) F += U->kbs * (d - U->fd);
    return F;
}

/* the total force of a tyre on the road (>= 0): static load FS and
 * compression dS, road minus wheel u, road rate minus wheel rate ud */
static inline double tyre_force(const VehUnit *U, int s, double u, double ud)
{
    if (!(U->dS[s] + u > 0.0)) return 0.0;
    /* k*delta + c*(rd - xid) with delta = dS + u; k*dS is F_S */
    double F = U->FS[s] + U->k * u + U->c * ud;
    return F > 0.0 ? F : 0.0;
}

void model_rhs(const Model *m, double t, const double *y, double *dy, double *FT, double *D)
{
    ModelRoad in;
    model_road(m, t, &in);
    model_rhs_road(m, &in, y, dy, FT, D);
}

void model_rhs_road(const Model *m, const ModelRoad *in, const double *restrict y, double *restrict dy,
                    double *restrict FT, double *restrict D)
{
    const Vehicle *v = m->veh;
    const int n = v->ndof;
    const double *q = y, *w = y + n;
    double SR[2 * (VEH_MAXLINK + VEH_MAXTYRE) + 1], dl[VEH_MAXLINK];

    for (int k = 0; k < v->nlunit; k++) {
        const VehUnit *U = &v->lu[k];
        const int *i = U->zd, *ip = U->pd;
        const double *c = U->zc, *cp = U->pc;
        /* two short sums, not one chain: the lower body's terms, the upper's */
        double z = (c[0] * q[i[0]] + c[1] * q[i[1]]) + (c[2] * q[i[2]] + c[3] * q[i[3]]);
        double zd = (c[0] * w[i[0]] + c[1] * w[i[1]]) + (c[2] * w[i[2]] + c[3] * w[i[3]]);
        double p = cp[0] * q[ip[0]] + cp[1] * q[ip[1]], pd = cp[0] * w[ip[0]] + cp[1] * w[ip[1]];
        double Fa = link_force(U, z + p, zd + pd);
        dl[U->e] = z + p;
        if (U->pair) {
            double Fb = link_force(U, z - p, zd - pd);
            dl[U->e + 1] = z - p;
            SR[2 * k] = Fa + Fb;
            SR[2 * k + 1] = Fa - Fb;
        } else {
            SR[2 * k] = SR[2 * k + 1] = Fa;
        }
    }
    double *ST = SR + 2 * v->nlunit;
    for (int k = 0; k < v->ntunit; k++) {
        const VehUnit *U = &v->tu[k];
        int t = U->e;
        const int *i = U->zd;
        const double *c = U->zc;
        double z = c[0] * q[i[0]] + c[1] * q[i[1]], zd = c[0] * w[i[0]] + c[1] * w[i[1]];
        double p = U->pc[0] * q[U->pd[0]], pd = U->pc[0] * w[U->pd[0]];
        double Fa = tyre_force(U, 0, in->r[t] - (z + p), in->rd[t] - (zd + pd));
        if (FT) FT[t] = Fa;
        double Ta = Fa - U->FS[0];     /* the dynamic part, felt by the body */
        if (U->pair) {
            double Fb = tyre_force(U, 1, in->r[t + 1] - (z - p), in->rd[t + 1] - (zd - pd));
            if (FT) FT[t + 1] = Fb;
            double Tb = Fb - U->FS[1];
            ST[2 * k] = Ta + Tb;
            ST[2 * k + 1] = Ta - Tb;
        } else {
            ST[2 * k] = ST[2 * k + 1] = Ta;
        }
    }
    if (D)
        for (int k = 0; k < v->nsusp; k++) D[k] = dl[v->susp_link[k]];
    for (int i = 0; i < n; i++) dy[i] = w[i];
    /* padding terms: coefficient 0 on the slot that holds 0, adding exactly 0 */
    SR[v->zslot] = 0.0;
    if (v->gw == 3) {
        for (int i = 0; i < n; i++) {
            const int *s = v->gpslot[i];
            const double *c = v->gpcoef[i];
            dy[n + i] = c[0] * SR[s[0]] + c[1] * SR[s[1]] + c[2] * SR[s[2]];
        }
    } else if (v->gw == 4) {
        for (int i = 0; i < n; i++) {
            const int *s = v->gpslot[i];
            const double *c = v->gpcoef[i];
            dy[n + i] = (c[0] * SR[s[0]] + c[1] * SR[s[1]]) + (c[2] * SR[s[2]] + c[3] * SR[s[3]]);
        }
    } else {
        for (int i = 0; i < n; i++) {
            double a = 0.0;
            for (int j = v->gstart[i]; j < v->gstart[i + 1]; j++) a += v->gcoef[j] * SR[v->gslot[j]];
            dy[n + i] = a * v->inv_mass[i];
        }
    }
}
