/* record_minima.h — the smallest axle load ratio F_a(t)/F_Sa of a record,
 * over the whole record and over consecutive blocks of rows: the windowed
 * minima of a record-length study without a Lua loop over every sample.
 * Plain C. */
#ifndef VRSH_RECORD_MINIMA_H
#define VRSH_RECORD_MINIMA_H
#include <stddef.h>
#include "sim.h"

/* For every row k of res's record: x_k = the smallest over axles[0 .. na-1]
 * (0-based axle numbers, each < res->naxle) of (the sum of the axle's tyre
 * forces, in tyre order) / (its static load res->axle[a].Fs), smaller of two
 * kept by x < q ? x : q in the order given.  *whole = min over every row;
 * blocks[b] = min over rows b*block .. (b+1)*block - 1 for the nb = n / block
 * full blocks (block >= 1; blocks may be NULL when block is 0: no blocks).
 * A minimum starts at HUGE_VAL and takes x when x < it, so the first of
 * equal values is kept (what the Lua loop it replaces did).  Returns nb. */
size_t record_axle_minima(const SimResult *res, const int *axles, int na, size_t block,
                          double *whole, double *blocks);

#endif
