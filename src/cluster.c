/* cluster.c — the MPI layer of cluster.h, and the byte form of a SimResult
 * the ranks exchange.  Without VRSH_MPI the collectives are local copies, so
 * the same code paths run (and are tested) in every build. */
#include "cluster.h"
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#ifdef VRSH_MPI
#include <mpi.h>
#endif

#ifdef VRSH_MPI
static int inited;
void cluster_init(int *argc, char ***argv)
{
    int provided;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) == MPI_SUCCESS) {
        inited = 1;
        atexit(cluster_finalize);              /* os.exit() and error exits finalize too */
    }
}
void cluster_finalize(void)
{
    if (inited) { MPI_Finalize(); inited = 0; }
}
int cluster_rank(void)
{
    int r = 0;
    if (inited) MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}
int cluster_size(void)
{
    int s = 1;
    if (inited) MPI_Comm_size(MPI_COMM_WORLD, &s);
    return s;
}
long cluster_max(long v)
{
    long out = v;
    if (inited) MPI_Allreduce(&v, &out, 1, MPI_LONG, MPI_MAX, MPI_COMM_WORLD);
    return out;
}
int cluster_allgatherv(const void *buf, size_t len, void **out, size_t **lens)
{
    int n = cluster_size();
    long long mine = (long long)len;
    long long *all = malloc((size_t)n * sizeof *all);
    int *cnt = malloc((size_t)n * sizeof *cnt), *dis = malloc((size_t)n * sizeof *dis);
    *lens = malloc((size_t)n * sizeof **lens);
    int ok = all && cnt && dis && *lens;
    if (cluster_max(!ok) != 0) goto fail;
    MPI_Allgather(&mine, 1, MPI_LONG_LONG, all, 1, MPI_LONG_LONG, MPI_COMM_WORLD);
    long long total = 0;
    for (int r = 0; r < n; r++) {
        /* MPI counts are ints: a rank's share of a batch stays far below 2 GB */
        if (all[r] > INT32_MAX || total > INT32_MAX - all[r]) { ok = 0; break; }
        cnt[r] = (int)all[r]; dis[r] = (int)total; total += all[r];
        (*lens)[r] = (size_t)all[r];
    }
    *out = ok ? malloc((size_t)total + 1) : NULL;
    if (cluster_max(!*out) != 0) { free(*out); *out = NULL; goto fail; }
    MPI_Allgatherv(buf, (int)len, MPI_BYTE, *out, cnt, dis, MPI_BYTE, MPI_COMM_WORLD);
    free(all); free(cnt); free(dis);
    return 0;
fail:
    free(all); free(cnt); free(dis); free(*lens); *lens = NULL;
    return -1;
}
#else
void cluster_init(int *argc, char ***argv) { (void)argc; (void)argv; }
void cluster_finalize(void) {}
int cluster_rank(void) { return 0; }
int cluster_size(void) { return 1; }
long cluster_max(long v) { return v; }
int cluster_allgatherv(const void *buf, size_t len, void **out, size_t **lens)
{
    *out = malloc(len + 1);
    *lens = malloc(sizeof **lens);
    if (!*out || !*lens) { free(*out); free(*lens); *out = NULL; *lens = NULL; return -1; }
    memcpy(*out, buf, len);
    (*lens)[0] = len;
    return 0;
}
#endif

/* the byte form: the struct (its pointers meaningless on arrival), the
 * statistics (wheels, axles, then the suspension entries), the record rows */
void *sim_result_pack(const SimResult *res, size_t *len)
{
    size_t nfs = (size_t)(res->nwheel + res->naxle), ncol = (size_t)res->rec.ncol;
    size_t stats = nfs * sizeof(ForceStats) + (size_t)res->nsusp * sizeof(SuspStats);
    size_t rows = res->rec.n * ncol * sizeof(double);
    *len = sizeof *res + stats + rows;
    char *b = malloc(*len ? *len : 1), *p = b;
    if (!b) return NULL;
    memcpy(p, res, sizeof *res); p += sizeof *res;
    if (res->wheel) memcpy(p, res->wheel, stats);
    p += stats;
    for (size_t i = 0; i < res->rec.n; i++, p += ncol * sizeof(double))
        memcpy(p, res->rec.chunk[i / res->rec.chunk_rows] + (i % res->rec.chunk_rows) * ncol, ncol * sizeof(double));
    return b;
}

int sim_result_unpack(SimResult *res, const Vehicle *veh, const void *buf, size_t len)
{
    const char *p = buf;
    if (len < sizeof *res) return -1;
    memcpy(res, p, sizeof *res);
    p += sizeof *res;
    res->veh = veh;
    res->wheel = res->axle = NULL;
    res->susp = NULL;
    size_t n = res->rec.n, ncol = (size_t)res->rec.ncol, rows_per = res->rec.chunk_rows;
    memset(&res->rec, 0, sizeof res->rec);
    size_t nfs = (size_t)(res->nwheel + res->naxle);
    size_t stats = nfs * sizeof(ForceStats) + (size_t)res->nsusp * sizeof(SuspStats);
    if (res->nwheel != veh->ntyre || res->naxle != veh->naxle || res->nsusp != veh->nsusp
        || len != sizeof *res + stats + n * ncol * sizeof(double) || (n && (!rows_per || !ncol))) {
        memset(res, 0, sizeof *res);
        return -1;
    }
    res->wheel = malloc(stats + 1);
    if (!res->wheel) { memset(res, 0, sizeof *res); return -1; }
    memcpy(res->wheel, p, stats);
    p += stats;
    res->axle = res->wheel + res->nwheel;
    res->susp = (SuspStats *)(void *)(res->wheel + nfs);
    res->rec.ncol = (int)ncol;
    res->rec.chunk_rows = rows_per;
    if (n) {
        size_t nch = (n + rows_per - 1) / rows_per;
        res->rec.chunk = calloc(nch, sizeof *res->rec.chunk);
        if (!res->rec.chunk) { sim_result_free(res); return -1; }
        res->rec.cap = nch;
        for (size_t c = 0; c < nch; c++) {
            void *mem = NULL;
            if (posix_memalign(&mem, SIM_CHUNK_BYTES, SIM_CHUNK_BYTES) != 0) { sim_result_free(res); return -1; }
            res->rec.chunk[c] = mem;
            res->rec.nchunks = c + 1;
        }
        for (size_t i = 0; i < n; i++, p += ncol * sizeof(double))
            memcpy(res->rec.chunk[i / rows_per] + (i % rows_per) * ncol, p, ncol * sizeof(double));
        res->rec.n = n;
    }
    return 0;
}
