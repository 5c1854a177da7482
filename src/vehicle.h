/* vehicle.h — a vehicle of any layout (vrsh-model(7), THE DESCRIPTION):
 * the plain description (VehDesc: bodies, links, tyres by name) and the
 * compiled, immutable Vehicle the right-hand side loops over (indices and
 * coefficients, structure of arrays, static loads solved).  Plain C, no Lua.
 * A Vehicle is shared by reference count; counts change on one thread only
 * (the one that owns the Lua state), workers only read. */
#ifndef VRSH_VEHICLE_H
#define VRSH_VEHICLE_H
#include <pthread.h>
#include <stddef.h>

enum {
    VEH_NAMELEN = 32,                   /* names, with the terminating 0 */
    VEH_MAXBODY = 32, VEH_MAXLINK = 128, VEH_MAXTYRE = 64,
    VEH_MAXDOF = 3 * VEH_MAXBODY, VEH_MAXSTATE = 2 * VEH_MAXDOF,
    VEH_TRACK_AUTO = -1                 /* tyre track by the sign of y */
};

typedef struct VehBody {
    char name[VEH_NAMELEN];
    double mass, Iy, Ix, x;             /* Iy, Ix NaN: no pitch / roll DOF */
} VehBody;

typedef struct VehLink {
    char name[VEH_NAMELEN], upper[VEH_NAMELEN], lower[VEH_NAMELEN];
    double x, y, k, c;
    double mu, friction;                /* NaN when not given (at most one is) */
    double vmu;                         /* NaN: the vehicle's */
    double kbs, fd;                     /* fd NaN: not given */
} VehLink;

typedef struct VehTyre {
    char name[VEH_NAMELEN], body[VEH_NAMELEN];
    double x, y, k, c, footprint;
    int track;                          /* VEH_TRACK_AUTO, 0 left, 1 right */
    int axle;                           /* 0: numbered automatically */
} VehTyre;

typedef struct VehDesc {
    char name[64];
    double g, vmu;
    int fd_zero_ok;                     /* paper truck only: its fd may be 0 */
    int nbody, nlink, ntyre;
    VehBody body[VEH_MAXBODY];
    VehLink link[VEH_MAXLINK];
    VehTyre tyre[VEH_MAXTYRE];
} VehDesc;

/* An empty description with g = 9.81, vmu = 0.01. */
void vehdesc_init(VehDesc *d);
/* Defaults of one element: every optional number NaN or 0 as the table says. */
void vehdesc_link_default(VehLink *l);
void vehdesc_tyre_default(VehTyre *t);

/* A point's vertical motion as a row of at most 3 (dof, coef) terms. */
enum { DOF_Z, DOF_THETA, DOF_PHI };

typedef struct Stability {
    double dt_max;     /* largest stable RK4 step, s */
    double lambda_re;  /* the eigenvalue that sets it, 1/s */
    double lambda_im;
    int dof;           /* the coordinate with the largest share in that mode */
} Stability;

/* one unit of elements for the right-hand side (see Vehicle) */
typedef struct VehUnit {
    int e, pair;                        /* first element, 1 if e and e + 1 are a mirror pair */
    int nz, np;
    int zd[4], pd[2];                   /* Z terms (bounce, pitch), P terms (roll) */
    double zc[4], pc[2];                /* coefficients of element e (e + 1: zc, -pc) */
    double k, c, fr, inv_vmu, kbs, fd;  /* links */
    double FS[2], dS[2];                /* tyres: static load and compression of e, e + 1 */
} VehUnit;

/* four units in one group, for model.c's right-hand side, which computes
 * a group's four units in the four lanes of a vector: VehUnit's numbers
 * as structure of arrays ([term][unit]).  The units past the last of a
 * kind pad the last group with index 0, coefficients and rates 0, no stop
 * (fd INFINITY), so they compute values that reach nothing. */
enum { VEH_GU = 4 };
typedef struct VehGroup {
    double zc[4][VEH_GU], pc[2][VEH_GU];
    double k[VEH_GU], c[VEH_GU];
    double fr[VEH_GU], inv_vmu[VEH_GU], kbs[VEH_GU], fd[VEH_GU];   /* links */
    double FS[2][VEH_GU], dS[2][VEH_GU];                           /* tyres */
    long long pairm[VEH_GU];            /* all bits set for a pair, 0 for a single (or padding) */
    int zd[4][VEH_GU], pd[2][VEH_GU];
    int zq[4][VEH_GU], pq[2][VEH_GU];   /* 2 zd, 2 pd: where a DOF's (q, qdot) pair starts in the
                                         * interleaved state of model_rhs_road_il */
    int e[VEH_GU];                      /* first element (tyres: where the road is read) */
    int fric, pair, allpair;            /* some unit has friction; some is a pair; all are */
    int fric01;                         /* the units with friction are among units 0 and 1 */
} VehGroup;

/* two tyre pairs in one vector, for model.c when every tyre unit is a pair
 * and unit u holds elements 2u and 2u + 1: one element in each lane (2u,
 * 2u + 1, 2u + 2, 2u + 3), its unit's numbers; padding as in VehGroup */
typedef struct VehTPair {
    double zc[2][VEH_GU], pc[VEH_GU];
    double k[VEH_GU], c[VEH_GU], FS[VEH_GU], dS[VEH_GU];
    int zd[2][2], pd[2];                /* the two units' terms */
    int zq[2][2], pq[2];                /* 2 zd, 2 pd (VehGroup's zq) */
} VehTPair;

typedef struct Vehicle {
    int refs;
    VehDesc desc;                       /* as given, names resolved: tracks, axles, link names */
    int ndof, nstate;
    int dof_body[VEH_MAXDOF], dof_kind[VEH_MAXDOF];
    int body_dof[VEH_MAXBODY][3];       /* -1: absent */
    double inv_mass[VEH_MAXDOF];

    /* links: Delta = sum_j lcoef[e][j] * q[ldof[e][j]] (lower +, upper -) */
    int nlink;
    int lnt[VEH_MAXLINK], ldof[VEH_MAXLINK][6];
    double lcoef[VEH_MAXLINK][6];
    double lk[VEH_MAXLINK], lc[VEH_MAXLINK], lfr[VEH_MAXLINK], linv_vmu[VEH_MAXLINK];
    double lkbs[VEH_MAXLINK], lfd[VEH_MAXLINK];   /* lfd INFINITY: no stop */
    double S[VEH_MAXLINK];              /* static link forces, N (compression +) */

    /* tyres: xi = sum_j tcoef[t][j] * q[tdof[t][j]] */
    int ntyre;
    int tnt[VEH_MAXTYRE], tdof[VEH_MAXTYRE][3];
    double tcoef[VEH_MAXTYRE][3];
    double tk[VEH_MAXTYRE], tc[VEH_MAXTYRE], tFS[VEH_MAXTYRE], tdS[VEH_MAXTYRE];
    double toff[VEH_MAXTYRE];           /* x - x0: distance behind the front-most tyre */
    double tL[VEH_MAXTYRE];             /* footprint, m */
    int ttrack[VEH_MAXTYRE], taxle[VEH_MAXTYRE];  /* taxle 0-based */

    /* mirror pairs: units of 1 or 2 consecutive elements; a pair is the same
     * element at -y (on the other track), so its rows share the bounce and
     * pitch terms (Z) and have opposite roll terms (P): Delta = Z + P and
     * Z - P, and its forces reach the DOFs as a sum (Z terms) and a
     * difference (P terms) -- so mirrored roads give mirrored results to the
     * last bit, and a pair costs little more than one element */
    int nlunit, lunit[VEH_MAXLINK], lpair[VEH_MAXLINK];
    int ntunit, tunit[VEH_MAXTYRE], tpair[VEH_MAXTYRE];
    VehUnit lu[VEH_MAXLINK], tu[VEH_MAXTYRE];
    int tplain;                         /* 1: no tyre has a footprint (every tL 0), so the
                                         * road is read at one x per unit (model_road) */
    /* J^T F as a gather: the generalised force of DOF i is the sum over
     * j in [gstart[i], gstart[i+1]) of gcoef[j] * SR[gslot[j]], where SR
     * holds each unit's sum S (slot 2u) and difference R (slot 2u + 1),
     * link units first; summed in a register, in unit order */
    int gstart[VEH_MAXDOF + 1];
    int gslot[6 * VEH_MAXLINK + 3 * VEH_MAXTYRE];
    double gcoef[6 * VEH_MAXLINK + 3 * VEH_MAXTYRE];
    /* the same padded to gw = 3 or 4 terms per DOF (slot zslot holds 0)
     * when no DOF has more, with the coefficients divided by the DOF's mass
     * or inertia: fixed-length sums for small layouts (gw 0: not used) */
    int gw, zslot;
    int gpslot[VEH_MAXDOF][4];
    double gpcoef[VEH_MAXDOF][4];

    /* the same units in groups of VEH_GU for model.c (lanes.c keeps to lu
     * and tu).  Its SR holds S and R of each unit (slots 2u, 2u + 1 of its
     * kind), the link groups' units, then the tyres' (from slot 2 VEH_GU
     * nlgrp), then four zeros: the gather's slots renumbered for it (vslot
     * for gslot, vzslot for zslot, vpslot for gpslot), and the padded
     * gather as groups of four DOFs, dof vd[g] .. vd[g] + 3 (the last group
     * ends at ndof and may overlap the one before; none when gw is 0 or
     * ndof < 4; see vd2), [term][dof].  The first npgrp groups read every term in
     * two runs of two slots, vdslot[g][j][0] and [2] and the slots after
     * them (the DOFs of axles and their units in a row often do), and of
     * those the first np2grp have padding only past their first two terms */
    int nlgrp, ntgrp;
    VehGroup lg[VEH_MAXLINK / VEH_GU], tg[VEH_MAXTYRE / VEH_GU];
    /* the tyres in pairs of pairs instead of tyre groups (ntgrp 0), when
     * they allow: ntpair vectors, their S, R in unit order (2u, 2u + 1) */
    int ntpair, tz1;                    /* tz1: the DOF of every second Z term, when one (else -1) */
    VehTPair tp[VEH_MAXTYRE / VEH_GU];
    int vslot[6 * VEH_MAXLINK + 3 * VEH_MAXTYRE], vzslot, vpslot[VEH_MAXDOF][4];
    int ndgrp, np2grp, npgrp, vd[VEH_MAXDOF / VEH_GU];
    int vdslot[VEH_MAXDOF / VEH_GU][4][VEH_GU];
    double vdcoef[VEH_MAXDOF / VEH_GU][4][VEH_GU];
    /* when ndof % 4 is 2, its last two DOFs vd2, vd2 + 1 as a half group
     * (-1: none) */
    int vd2, vd2slot[4][2];
    double vd2coef[4][2];
    /* where model.c finds tyre t's force (FT) and suspension link k's
     * compression (D): in its row of vectors Fa, Fb per tyre group (or the
     * forces in element order, from the pairs of pairs), and Delta_a,
     * Delta_b per link group */
    int vft[VEH_MAXTYRE], vdl[VEH_MAXLINK];
    int vdrun;                          /* 1: D is links 0 .. nsusp - 1 (>= 4), every unit a pair in element order */

    int naxle;
    double axle_FS[VEH_MAXTYRE];        /* static axle loads, N */
    int nsusp, susp_link[VEH_MAXLINK];  /* links with a bump stop or fd */
    double x0, xlast;                   /* front-most and rear-most tyre x */
    double weight;                      /* sum of mass * g, N */

    /* RK4 limit, computed on first use (stability.c) */
    pthread_mutex_t lock;
    int stab_state;                     /* 0 not yet, 1 done, -1 failed */
    Stability stab;
} Vehicle;

/* Validate and compile d (checked in the order: top level, bodies, links,
 * tyres, statics).  NULL with a message naming the element, e.g.
 * "links[3] ('2L'): lower body 'bogy2' not found (did you mean 'bogie2'?)",
 * or "body 'trailer' pitch is not held".  Reference count 1. */
Vehicle *vehicle_new(const VehDesc *d, char *err, size_t errlen);
Vehicle *vehicle_ref(Vehicle *v);
void vehicle_unref(Vehicle *v);

/* "tractor.z", "tractor.theta", "tractor.phi" */
const char *vehicle_dof_name(const Vehicle *v, int dof, char *buf, size_t len);
/* Record columns: t, F<tyre>..., D<link>... (suspension links), DOFs. */
int vehicle_ncol(const Vehicle *v);
const char *vehicle_column(const Vehicle *v, int col, char *buf, size_t len);
int vehicle_column_index(const Vehicle *v, const char *name);   /* -1 when unknown */

/* statics.c: the static equilibrium of vrsh-model(7), STATIC EQUILIBRIUM,
 * into v->S, v->tFS (and tdS, axle_FS).  0, or -1 with a message. */
int vehicle_statics(Vehicle *v, char *err, size_t errlen);

#endif
