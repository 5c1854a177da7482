/* lanes.h — the right-hand side of LANES runs at once, in structure-of-arrays
 * form: every quantity is a vector of one value per lane (GCC vector
 * extensions; the AVX2 build of the hot functions is chosen at run time for
 * CPUs that have it).  The runs of one set of lanes share a layout -- the
 * same bodies, links and tyres, compiled into the same rows (lanes_compatible)
 * -- but each lane has its own parameters, road and speed.  Every lane
 * performs exactly the operations of model.c's one-run code in the same
 * order, so each lane's result equals model_rhs_road's bit for bit (tested
 * in tests/c/test_lanes.c).  Plain C, no Lua. */
#ifndef VRSH_LANES_H
#define VRSH_LANES_H
#include "model.h"
#include "vmath.h"

enum { LANES = VW };

/* a unit's numbers (VehUnit's), one per lane, and its layout's rows as
 * the right-hand side reads them: byte offsets of its terms' coordinates
 * into q (and w), of its first element into the rows of elements */
enum { LANE_FRIC_SOME = 1, LANE_FRIC_ALL = 2 };
typedef struct LaneUnit {
    vlane zc[4], pc[2];
    vlane k, c, fr, inv_vmu, kbs, fd;
    vlane FS[2], dS[2];
    int zq[4], pq[2];        /* VehUnit's zd, pd, times sizeof(vlane) */
    int eo, pair;            /* VehUnit's e, times sizeof(vlane); 1 for a mirror pair */
    int dq[2];               /* links: the rows of D for e, e + 1 (lanes_rhs), times sizeof(vlane) */
    int fric;                /* links: 0, or friction in some lanes or all (LANE_FRIC_*) */
    int stop;                /* links: 1 when some lane's fd is not INFINITY */
    int kind;                /* links: LANE_KIND of the three */
} LaneUnit;
#define LANE_KIND(pair, fric, stop) ((pair) | (fric) << 1 | (stop) << 3)

typedef struct LaneModel {
    const Vehicle *layout;   /* the rows' indices (any lane's vehicle: they agree) */
    const Model *m[LANES];   /* each lane's vehicle, road and speed; NULL: idle */
    int ng;                  /* gather terms: ndof * gw, or gstart[ndof] */
    LaneUnit *lu, *tu;       /* link units, tyre units */
    vlane *g;                /* gather coefficients (gpcoef or gcoef) */
    int *gso;                /* their slots (gpslot or gslot), times sizeof(vlane) */
    vlane *inv_mass;         /* per DOF (the unpadded gather only) */
    int tpairs;              /* 1: every tyre unit is a pair */
    /* the road reads of lanes_road, all lanes at once: each lane's speed and
     * road numbers (lanemodel_set; a lane that reads no road here holds
     * harmless values and is masked off) */
    vlane rv, rinv_dx, rdx, rumax, rhend[2];
    vlane_mask rlive;        /* lanes read in vectors: a road, no footprint */
    vlane_mask rcf;          /* each lane's road->cf, as an integer (addresses in vectors) */
    vlane *rtoff;            /* per tyre unit: the offset of its first tyre */
    vlane_mask *rswap;       /* per tyre unit: lanes whose first tyre is on track 1 */
    unsigned char *rswapany; /* per tyre unit: 1 when any lane's rswap is set */
    int rone;                /* bit l: lane l reads its road by model_road_strided (footprints) */
    void *mem;
} LaneModel;

typedef struct LaneRoad { vlane r[VEH_MAXTYRE], rd[VEH_MAXTYRE]; } LaneRoad;

/* 1 when vehicles a and b compile into the same rows (they may differ in
 * every number: masses, rates, positions, static loads), so that they can
 * share lanes */
int lanes_compatible(const Vehicle *a, const Vehicle *b);

/* Lanes for vehicles compatible with layout, every lane idle: 0, or -1
 * when out of memory.  lanemodel_free releases them. */
int lanemodel_init(LaneModel *lm, const Vehicle *layout);
void lanemodel_free(LaneModel *lm);

/* Put run m (its vehicle compatible with the layout; m must live while the
 * lane holds it, and its numbers, road and speed are read here: set the
 * lane again if they change) into lane l, or idle the lane (m NULL: the
 * layout's numbers on a flat road, so an idle lane computes finite values). */
void lanemodel_set(LaneModel *lm, int l, const Model *m);

/* The road under every tyre of every busy lane at its own time t[l]
 * (model_road's values); idle lanes get 0.  lanes_road_lane: lane l only. */
void lanes_road(const LaneModel *lm, const double *t, LaneRoad *in);
void lanes_road_lane(const LaneModel *lm, int l, double t, LaneRoad *in);

/* model_rhs_road for every lane; FT and D may be NULL.  D holds nlink rows:
 * the suspension links' compressions in rows 0 .. nsusp - 1, the rest
 * overwritten. */
void lanes_rhs(const LaneModel *lm, const LaneRoad *in, const vlane *restrict y, vlane *restrict dy,
               vlane *restrict FT, vlane *restrict D);

/* One classic RK4 step of length h[l] in every lane, as sim.c's one-run
 * step: h[LANES] the steps, k1 = f(t, y) given, mid and end the roads at
 * t + h/2 and at the step's end, (k+1) dt; out must not overlap y or k1.
 * Returns sim_blown of the new state: bit l set when a coordinate of lane l
 * is past SIM_BLOWUP or not finite. */
int lanes_rk4(const LaneModel *lm, const double *h, const vlane *y, const vlane *k1, const LaneRoad *mid,
               const LaneRoad *end, vlane *out);

#endif
