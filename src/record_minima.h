/* record_minima.h — the smallest axle load ratio F_a(t)/F_Sa, over the whole
 * run and over consecutive blocks of samples: the windowed minima of a
 * record-length study, from a record or gathered while the run goes (an
 * on_sample hook, no record), without a Lua loop over every sample.
 * Plain C. */
#ifndef VRSH_RECORD_MINIMA_H
#define VRSH_RECORD_MINIMA_H
#include <stddef.h>
#include "sim.h"

/* At each sample: x = the smallest over the axles (0-based numbers, in the
 * order given) of (the sum of the axle's tyre forces, in tyre order) / (its
 * static load v->axle_FS[a], the res->axle[a].Fs of a run), smaller of two
 * kept by x < q ? x : q.  whole = min over every sample; blocks[b] = min over
 * samples b*block .. (b+1)*block - 1 of the full blocks (block 0: none).  A
 * minimum starts at HUGE_VAL and takes x when x < it, so the first of equal
 * values is kept (what the Lua loop it replaces did). */
typedef struct AxleMinima {
    int na;
    int axle[VEH_MAXTYRE];     /* 0-based axle numbers */
    int first[VEH_MAXTYRE + 1];/* axle i's tyres: tyre[first[i] .. first[i+1]-1] */
    int tyre[VEH_MAXTYRE];
    double Fs[VEH_MAXTYRE];
    size_t block, inb, nb, cap;
    double whole, m;
    double *blocks;            /* nb block minima; malloc'd when grown by samples */
    int oom;                   /* a block minimum could not be stored */
} AxleMinima;

/* axles[0 .. na-1] (each < v->naxle, 1 <= na <= VEH_MAXTYRE) */
void axle_minima_init(AxleMinima *a, const Vehicle *v, const int *axles, int na, size_t block);
/* sim_run's on_sample hook (ctx: the AxleMinima); blocks grow by realloc,
 * a failure sets oom */
void axle_minima_sample(void *ctx, double t, const double *FT, const double *D, const double *y);
void axle_minima_free(AxleMinima *a);

/* The same over the rows of res's record (axles as above, each < res->naxle):
 * *whole, and blocks[0 .. n/block - 1] (n rows; blocks may be NULL when block
 * is 0).  Returns n / block. */
size_t record_axle_minima(const SimResult *res, const int *axles, int na, size_t block,
                          double *whole, double *blocks);

#endif
