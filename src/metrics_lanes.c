/* metrics_lanes.c — the statistics of the runs in lanes (metrics_lanes.h):
 * metrics_add's operations, lane by lane, on vectors of one value per lane.
 * A lane that does not sample this step is masked: its sums, extremes and
 * counts are selected unchanged, its histogram is not touched. */
#include "metrics_lanes.h"
#include <string.h>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(VRSH_NO_CLONES)
/* metrics_lanes_add runs only where the CPU has AVX2 (worth) */
#define ML_AVX2 1
#define ML_TARGET __attribute__((target("avx2")))
#include <immintrin.h>
#else
#define ML_TARGET
#endif

/* The lanes' statistics pay with whole-vector compares (AVX2); the x86-64
 * baseline turns each compare of a vlane into one scalar compare and select
 * per lane, which costs more than metrics_add one lane at a time (callgrind:
 * 100 M instructions against 45 M for a batch of 8 paper-truck runs), so
 * without AVX2 no run is attached. */
static int worth(void)
{
#ifdef ML_AVX2
    return __builtin_cpu_supports("avx2");
#else
    return 0;
#endif
}

typedef int vlane_int __attribute__((vector_size(LANES * sizeof(int))));

/* m ? a : b lane by lane (a macro: a function passing vectors by value
 * would draw GCC's note on the AVX calling convention) */
#define sel(m, a, b) ((vlane)(((vlane_mask)(a) & (m)) | ((vlane_mask)(b) & ~(m))))
/* f < m ? f : m and f > m ? f : m, metrics_add's "if (F < min) min = F" (NaN
 * F keeps m): minpd and maxpd compute exactly that */
#ifdef ML_AVX2
#define vmin(f, m) ((vlane)_mm256_min_pd((__m256d)(f), (__m256d)(m)))
#define vmax(f, m) ((vlane)_mm256_max_pd((__m256d)(f), (__m256d)(m)))
#else
#define vmin(f, m) sel((vlane_mask)((f) < (m)), (f), (m))
#define vmax(f, m) sel((vlane_mask)((f) > (m)), (f), (m))
#endif

void metrics_lanes_init(MetricsLanes *ml)
{
    memset(ml, 0, sizeof *ml);
}

/* m's channels and axles are the lanes' */
static int fits(const MetricsLanes *ml, const Metrics *m)
{
    if (m->ntyre != ml->ntyre || m->naxle != ml->naxle || m->nsusp != ml->nsusp || m->ax0[m->naxle] != ml->nunit)
        return 0;
    for (int a = 0; a <= m->naxle; a++) if (m->ax0[a] != ml->ax0[a]) return 0;
    for (int k = 0; k < ml->nunit; k++) if (m->axt[k] != ml->axt[k] || m->axpair[k] != ml->axpair[k]) return 0;
    return 1;
}

int metrics_lanes_attach(MetricsLanes *ml, int l, Metrics *m)
{
    if (!worth()) return -1;
    if (ml->nlane == 0) {
        ml->ntyre = m->ntyre;
        ml->naxle = m->naxle;
        ml->nsusp = m->nsusp;
        ml->nunit = m->ax0[m->naxle];
        memcpy(ml->ax0, m->ax0, (size_t)(m->naxle + 1) * sizeof ml->ax0[0]);
        memcpy(ml->axt, m->axt, (size_t)ml->nunit * sizeof ml->axt[0]);
        memcpy(ml->axpair, m->axpair, (size_t)ml->nunit);
    } else if (!fits(ml, m)) {
        return -1;
    }
    for (int c = 0; c < m->nchan; c++) {
        ml->Fs[c][l] = m->Fs[c];
        ml->inv_bin_Fs[c][l] = m->inv_bin_Fs[c];
        ml->sumsq[c][l] = m->sumsq[c];
        ml->min[c][l] = m->min[c];
        ml->max[c][l] = m->max[c];
        ml->zeros[c][l] = (long long)m->zeros[c];
        ml->over[c][l] = (long long)m->over[c];
    }
    for (int k = 0; k < m->nsusp; k++) {
        ml->fd[k][l] = m->fd[k];
        ml->dmax[k][l] = m->dmax[k];
        ml->bump[k][l] = (long long)m->bump[k];
    }
    ml->m[l] = m;
    ml->nlane++;
    return 0;
}

void metrics_lanes_detach(MetricsLanes *ml, int l)
{
    Metrics *m = ml->m[l];
    if (!m) return;
    for (int c = 0; c < m->nchan; c++) {
        m->sumsq[c] = ml->sumsq[c][l];
        m->min[c] = ml->min[c][l];
        m->max[c] = ml->max[c][l];
        m->zeros[c] = (size_t)ml->zeros[c][l];
        m->over[c] = (size_t)ml->over[c][l];
    }
    for (int k = 0; k < m->nsusp; k++) {
        m->dmax[k] = ml->dmax[k][l];
        m->bump[k] = (size_t)ml->bump[k][l];
    }
    ml->m[l] = NULL;
    ml->nlane--;
}

/* the body of metrics_lanes_add for the lanes in act; full: act is every
 * lane (a constant, so that the selects fold away in the common case) */
ML_TARGET static inline __attribute__((always_inline)) void add(MetricsLanes *ml, vlane_mask act, int full,
                                                                const vlane *FT, const vlane *D)
{
    const vlane nb = { METRICS_NBINS, METRICS_NBINS, METRICS_NBINS, METRICS_NBINS };
    const int nt = ml->ntyre, nc = nt + ml->naxle;
    if (full) act = ~(vlane_mask){ 0 };
    uint32_t *hist[LANES];
    int on[LANES];
    for (int l = 0; l < LANES; l++) {
        on[l] = act[l] != 0;
        hist[l] = on[l] ? ml->m[l]->hist : NULL;
        if (on[l]) ml->m[l]->n++;
    }
    /* the row of channel c and the bin in it, as one index (below 2^31) */
    vlane_int off = { 0, 0, 0, 0 };
    const vlane_int hrow = { METRICS_HROW, METRICS_HROW, METRICS_HROW, METRICS_HROW };
    for (int c = 0; c < nc; c++, off += hrow) {
        vlane f;
        if (c < nt) f = FT[c];
        else {
            /* the axle's sum as metrics_add's: 0, then each unit in unit order */
            const int a = c - nt;
            f = (vlane){ 0 };
            for (int k = ml->ax0[a]; k < ml->ax0[a + 1]; k++) {
                int t = ml->axt[k];
                f += ml->axpair[k] ? FT[t] + FT[t + 1] : FT[t];
            }
        }
        vlane e = f - ml->Fs[c];
        ml->sumsq[c] = sel(act, ml->sumsq[c] + e * e, ml->sumsq[c]);
        ml->min[c] = sel(act, vmin(f, ml->min[c]), ml->min[c]);
        ml->max[c] = sel(act, vmax(f, ml->max[c]), ml->max[c]);
        vlane_mask zero = (vlane_mask)(f <= 0.0);
        vlane u = f * ml->inv_bin_Fs[c];
        vlane_mask below = (vlane_mask)(u < nb), bin = below & ~zero & act;
        ml->zeros[c] -= zero & act;
        ml->over[c] -= ~below & ~zero & act;
        /* a binned lane's bin from its in-range u; a sample counted apart
         * goes to the row's spare bin */
        vlane_int ix = __builtin_convertvector(sel(bin, u, nb), vlane_int) + off;
#pragma GCC unroll 4
        for (int l = 0; l < LANES; l++)
            if (full || on[l]) hist[l][(uint32_t)ix[l]]++;
    }
    for (int k = 0; k < ml->nsusp; k++) {
        vlane d = D[k];
        ml->bump[k] -= (vlane_mask)(d > ml->fd[k]) & act;
        ml->dmax[k] = sel(act, vmax(d, ml->dmax[k]), ml->dmax[k]);
    }
}

ML_TARGET void metrics_lanes_add(MetricsLanes *ml, int mask, const vlane *FT, const vlane *D)
{
    vlane_mask act;
    int full = 1;
    for (int l = 0; l < LANES; l++) {
        act[l] = (mask >> l & 1) && ml->m[l] ? -1 : 0;
        full &= act[l] != 0;
    }
    if (full) add(ml, act, 1, FT, D);
    else add(ml, act, 0, FT, D);
}
