/* metrics_lanes.h — the statistics of the runs in sim_pool.c's lanes, kept
 * in structure-of-arrays form while the runs are there: one sample of every
 * sampling lane at once, read from the lanes' tyre forces and compressions
 * in place.  Each lane performs metrics_add's operations on its own values
 * in the same order, so a run's statistics, folded back into its Metrics
 * when it leaves the lane, are the ones metrics_add would have made, bit
 * for bit (tests/c/test_lanes.c).  Plain C, no Lua. */
#ifndef VRSH_METRICS_LANES_H
#define VRSH_METRICS_LANES_H
#include "lanes.h"
#include "metrics.h"

typedef struct MetricsLanes {
    Metrics *m[LANES];             /* each lane's run's statistics; NULL: not here */
    int nlane;                     /* lanes attached */
    /* the plan the lanes share (the first attached run's) */
    int ntyre, naxle, nsusp, nunit;
    int ax0[VEH_MAXTYRE + 1], axt[VEH_MAXTYRE];
    unsigned char axpair[VEH_MAXTYRE];
    /* per channel (tyres, then axles) and per suspension link */
    vlane Fs[2 * VEH_MAXTYRE], inv_bin_Fs[2 * VEH_MAXTYRE], sumsq[2 * VEH_MAXTYRE];
    vlane min[2 * VEH_MAXTYRE], max[2 * VEH_MAXTYRE];
    vlane_mask zeros[2 * VEH_MAXTYRE], over[2 * VEH_MAXTYRE];   /* counts, as the masks' -1 add up */
    vlane fd[VEH_MAXLINK], dmax[VEH_MAXLINK];
    vlane_mask bump[VEH_MAXLINK];
} MetricsLanes;

/* every lane empty */
void metrics_lanes_init(MetricsLanes *ml);
/* Put m's statistics into lane l (empty): 0, or -1 when its channels or
 * axles do not match the other lanes', or the CPU has no AVX2 (m is then
 * fed one at a time, with metrics_add). */
int metrics_lanes_attach(MetricsLanes *ml, int l, Metrics *m);
/* Fold lane l's statistics back into its Metrics; the lane is empty. */
void metrics_lanes_detach(MetricsLanes *ml, int l);
/* metrics_add for every attached lane whose bit is set in mask, FT[k][l]
 * the tyre forces and D[k][l] the compressions of lane l. */
void metrics_lanes_add(MetricsLanes *ml, int mask, const vlane *FT, const vlane *D);

#endif
