/* fleet.h — where on the road a fleet's wheel forces land (vrsh-model(7),
 * FLEETS): each pass bins its tyre forces by road position while it runs
 * (FleetPass, fed by sim_run's on_sample hook), and the passes are summed in
 * pass order into the fleet's aggregate and fourth-power weighted forces
 * (FleetSum).  Memory: the grid, not the record.  Plain C, no Lua. */
#ifndef VRSH_FLEET_H
#define VRSH_FLEET_H
#include <stddef.h>
#include "vehicle.h"

/* one pass's bins: per track s and bin b (width dx from road x = 0),
 * F[s][b] = sum over the pass's tyres on track s of their mean force in the
 * bin, F4 the same of the mean F^4, S4 of F_S^4, n the number of tyres that
 * crossed the bin in full */
typedef struct FleetPass {
    const Vehicle *veh;
    double v, dx;             /* speed, m/s; bin width, m */
    size_t nb;
    double *F, *F4, *S4;      /* 2 * nb each (left track first) */
    int *n;                   /* 2 * nb */
    /* per tyre: the bin it is in and its running sums */
    long cur[VEH_MAXTYRE];
    double sF[VEH_MAXTYRE], sF4[VEH_MAXTYRE];
    long cnt[VEH_MAXTYRE];
    int seen[VEH_MAXTYRE];    /* 1 once the tyre has left a bin: it enters the next at its start */
} FleetPass;

/* 0, or -1 when out of memory */
int fleet_pass_init(FleetPass *p, const Vehicle *veh, double v, double road_length, double dx);
void fleet_pass_free(FleetPass *p);
/* the on_sample hook of sim_run (ctx: the FleetPass) */
void fleet_pass_sample(void *ctx, double t, const double *FT, const double *D, const double *y);
/* flush the bins the tyres are still in (call once after the run) */
void fleet_pass_finish(FleetPass *p);

/* the sums of every pass so far */
typedef struct FleetSum {
    size_t nb;
    double dx;
    double *F, *F4, *S4;      /* 2 * nb each */
    long *n;                  /* tyre crossings per bin */
    size_t passes;
} FleetSum;

int fleet_sum_init(FleetSum *s, size_t nb, double dx);
void fleet_sum_free(FleetSum *s);
/* add one pass (in pass order, so the result does not depend on threads) */
void fleet_sum_add(FleetSum *s, const FleetPass *p);

/* Pearson correlation of two passes' aggregate force on track s over the
 * bins both crossed in full (NaN when fewer than 3 such bins) */
double fleet_correlation(const FleetPass *a, const FleetPass *b, int s);

#endif
