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

/* channels: the tyres, then the axles */
typedef struct Metrics {
    const Vehicle *veh;
    size_t n;                       /* samples so far */
    int nchan, nsusp;
    double *Fs, *inv_bin_Fs, *sumsq, *min, *max, *fd, *dmax, *axf;
    size_t *zeros, *over, *bump;
    uint32_t *hist;                 /* nchan * METRICS_NBINS */
} Metrics;

/* 0, or -1 when out of memory. */
int metrics_init(Metrics *m, const Vehicle *v);
void metrics_free(Metrics *m);
/* One sample: FT the tyre forces (N), D the suspension compressions (m). */
void metrics_add(Metrics *m, const double *FT, const double *D);
/* The factors so far (all NaN when there are no samples): wheel[ntyre],
 * axle[naxle], susp[nsusp]. */
void metrics_result(const Metrics *m, ForceStats *wheel, ForceStats *axle, SuspStats *susp);

#endif
