/* metrics.h — streaming assessment factors (vrsh-model(7), ASSESSMENT
 * FACTORS): fed one sample of the tyre forces and suspension compressions of
 * a vehicle at a time, memory fixed at init (histograms for the
 * percentiles), no record needed. */
#ifndef VRSH_METRICS_H
#define VRSH_METRICS_H
#include <stddef.h>
#include <stdint.h>
#include "vehicle.h"

/* Histogram of F/F_S for the percentiles: bins METRICS_BIN wide on
 * [0, METRICS_NBINS * METRICS_BIN); exact zeros (lift-off) are counted apart. */
#define METRICS_BIN 0.0005
#define METRICS_NBINS 12000

typedef struct ForceStats {
    double Fs;          /* static load, N (wheel: F_S; axle: sum of its tyres') */
    double dlc;         /* RMS(F - Fs) / Fs */
    double kdmin;       /* min(F) / Fs, >= 0 */
    double kdmax;       /* 1 + 1.64 dlc */
    double kdmax_peak;  /* max(F) / Fs */
    double nu;          /* 1 + 6 dlc^2 + 3 dlc^4 */
    double kd_p05, kd_p95; /* 5th / 95th percentiles of F / Fs */
    double liftoff;     /* share of samples with F = 0 */
} ForceStats;

typedef struct SuspStats {
    double fd;              /* clearance, m (INFINITY: none) */
    double bumpstop;        /* share of samples with compression > fd */
    double max_compression; /* max dynamic compression, m */
} SuspStats;

/* a channel's row of the histogram: the bins, then three spare ones that
 * the factors never read, so that four channels (or lanes) at a time count
 * without a branch: METRICS_HOVER takes the samples past the last bin
 * (metrics.c's vector code: the zeros too), METRICS_HZERO the zeros and
 * METRICS_HSKIP the entries of lanes that did not sample (metrics_lanes.c,
 * which takes its runs' zeros and overflows from the first two) */
#define METRICS_HOVER METRICS_NBINS
#define METRICS_HZERO (METRICS_NBINS + 1)
#define METRICS_HSKIP (METRICS_NBINS + 2)
#define METRICS_HROW (METRICS_NBINS + 3)

/* channels: the tyres, then the axles; the per-channel arrays have npad
 * entries (nchan rounded up to 4, the vector code's groups) */
typedef struct Metrics {
    const Vehicle *veh;
    size_t n;                       /* samples so far */
    int nchan, npad, nsusp, nspad, naxle, ntyre;   /* nspad: nsusp rounded up to 4 */
    double *Fs, *inv_bin_Fs, *sumsq, *min, *max, *fd, *dmax;   /* fd, dmax, bump: nspad */
    size_t *zeros, *over, *bump;
    int *ax0, *axt;                 /* axle a: tyre units axt[ax0[a]..ax0[a+1]) in unit order, */
    unsigned char *axpair;          /* each its first tyre and whether it is a pair */
    uint32_t *hist;                 /* npad rows of METRICS_HROW */
    size_t hlen;                    /* hist's length in bins (a kept block may be longer) */
    void *mem;
} Metrics;

/* 0, or -1 when out of memory. */
int metrics_init(Metrics *m, const Vehicle *v);
void metrics_free(Metrics *m);
/* One sample: FT the tyre forces (N), D the suspension compressions (m). */
void metrics_add(Metrics *m, const double *FT, const double *D);
/* The same with tyre k's force at FT[k * stride] and D[k * stride] (one
 * lane of sim_pool.c's lanes, read in place) */
void metrics_add_strided(Metrics *m, const double *FT, const double *D, size_t stride);
/* 1 when every histogram block the calling thread keeps for its next run
 * is zero (metrics_free zeroes only the bins a run counted; for tests) */
int metrics_hist_kept_zero(void);
/* The factors so far (all NaN when there are no samples): wheel[ntyre],
 * axle[naxle], susp[nsusp]. */
void metrics_result(const Metrics *m, ForceStats *wheel, ForceStats *axle, SuspStats *susp);

#endif
