/* metrics_lanes.h — the statistics of the runs in sim_pool.c's lanes, kept
 * in structure-of-arrays form while the runs are there: one sample of every
 * sampling lane at once, read from the lanes' tyre forces and compressions
 * in place.  Each lane performs metrics_add's operations on its own values
 * in the same order, so a run's statistics, folded back into its Metrics
 * when it leaves the lane, are the ones metrics_add would have made, bit
 * for bit (tests/c/test_lanes.c).  The histogram's counts are the one
 * exception to "in the same order": the lanes' bins of each channel are
 * buffered and counted into the runs' histograms when the buffer is full or
 * a lane is detached (integer counts, so a histogram is the same in any
 * order; it stays in L1 that way, metrics_lanes.c).  The zeros and the
 * overflows are counted there too, in the rows' spare bins (metrics.h),
 * and the samples in a vector: a lane's counts are added to its run's at
 * detach.  A run's Metrics is therefore complete only once detached:
 * nothing may read it while it is attached (sim_pool.c detaches a run
 * before sim.c reads or feeds it).  Plain C, no Lua. */
#ifndef VRSH_METRICS_LANES_H
#define VRSH_METRICS_LANES_H
#include "lanes.h"
#include "metrics.h"

typedef struct MetricsLanes {
    Metrics *m[LANES];             /* each lane's run's statistics; NULL: not here */
    int nlane, on;                 /* lanes attached; on: bit l set when lane l is */
    /* the plan the lanes share (the first attached run's) */
    int ntyre, naxle, nsusp, nunit;
    int ax0[VEH_MAXTYRE + 1], axt[VEH_MAXTYRE];
    unsigned char axpair[VEH_MAXTYRE];
    int axpairs;                   /* 1: every axle is one pair of tyres (unit a is axle a's) */
    /* per channel (tyres, then axles) and per suspension link */
    vlane Fs[2 * VEH_MAXTYRE], inv_bin_Fs[2 * VEH_MAXTYRE], sumsq[2 * VEH_MAXTYRE];
    vlane min[2 * VEH_MAXTYRE], max[2 * VEH_MAXTYRE];
    vlane fd[VEH_MAXLINK], dmax[VEH_MAXLINK];
    vlane_mask bump[VEH_MAXLINK], n;   /* counts, as the masks' -1 add up; n: the samples */
    /* each lane's row's METRICS_HZERO and METRICS_HOVER at attach (the
     * zeros and overflows since are their growth) */
    uint32_t hzero0[2 * VEH_MAXTYRE][LANES], hover0[2 * VEH_MAXTYRE][LANES];
    /* the histogram's bins not yet counted: hfill samples, channel c's
     * at hbuf[c * ML_HSTRIDE ...], each sample's LANES entries side by
     * side (lane l's bin, or skip[l] when lane l did not sample:
     * METRICS_HSKIP, 0 for an empty lane, whose entries count into sink);
     * hcap: hbuf's size, in entries, kept from one attached layout to the
     * next */
    int nchan, hfill;
    vlane skip;
    uint16_t *hbuf;
    size_t hcap;
    uint32_t sink;
} MetricsLanes;

/* the samples buffered before they are counted into the histograms:
 * enough that a channel's walk revisits the lines it brought into L1, few
 * enough that the buffer (8 bytes a channel and sample) stays in L2 (256,
 * 1024 and 2048 time alike for the paper truck) */
#define ML_HBUF 512
/* a channel's buffer plus one cache line, so that the channels' write
 * positions do not fall into the same few sets of L1 */
#define ML_HSTRIDE ((ML_HBUF + 8) * LANES)

/* every lane empty, no buffer yet: once, before the first attach */
void metrics_lanes_init(MetricsLanes *ml);
/* the buffer's memory (every lane empty) */
void metrics_lanes_free(MetricsLanes *ml);
/* Put m's statistics into lane l (empty): 0, or -1 when its channels or
 * axles do not match the other lanes', the CPU has no AVX2 or there is no
 * memory for the histogram's buffer (m is then fed one at a time, with
 * metrics_add).  Until detached, m's histogram lacks the buffered samples. */
int metrics_lanes_attach(MetricsLanes *ml, int l, Metrics *m);
/* Fold lane l's statistics back into its Metrics, the buffered bins
 * counted; the lane is empty. */
void metrics_lanes_detach(MetricsLanes *ml, int l);
/* metrics_add for every attached lane whose bit is set in mask, FT[k][l]
 * the tyre forces and D[k][l] the compressions of lane l. */
void metrics_lanes_add(MetricsLanes *ml, int mask, const vlane *FT, const vlane *D);

#endif
