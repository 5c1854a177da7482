/* cluster.h — runs beyond one machine (Open MPI): the rank and size of this
 * process, and the collective steps the batch and fleet bindings need to
 * deal jobs across ranks and give every rank the whole result.  Built with
 * MPI when VRSH_MPI is defined (make MPI=1); otherwise one process of rank 0
 * whose collectives are copies.  No Lua. */
#ifndef VRSH_CLUSTER_H
#define VRSH_CLUSTER_H
#include <stddef.h>
#include "sim.h"

/* MPI_Init / MPI_Finalize (no-ops without MPI) */
void cluster_init(int *argc, char ***argv);
void cluster_finalize(void);
int cluster_rank(void);
int cluster_size(void);

/* every rank's buffer of len bytes, concatenated in rank order into a new
 * malloc'd *out, with each rank's length in lens[size] (malloc'd too).
 * 0, or -1 when out of memory (on every rank) */
int cluster_allgatherv(const void *buf, size_t len, void **out, size_t **lens);

/* the largest of every rank's v */
long cluster_max(long v);

/* A SimResult as bytes (the struct, its statistics and its record) and back
 * (for vehicle veh, into res which must be empty): how the ranks exchange
 * results.  pack returns a malloc'd buffer and its length in *len, NULL when
 * out of memory; unpack returns 0, or -1 (out of memory or a bad buffer). */
void *sim_result_pack(const SimResult *res, size_t *len);
int sim_result_unpack(SimResult *res, const Vehicle *veh, const void *buf, size_t len);

#endif
