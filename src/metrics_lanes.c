/* metrics_lanes.c — the statistics of the runs in lanes (metrics_lanes.h):
 * metrics_add's operations, lane by lane, on vectors of one value per lane.
 * A lane that does not sample this step is masked: its sums, extremes and
 * counts are selected unchanged, its histogram is not touched.
 *
 * The histogram: a sample's bins (below METRICS_HROW, so uint16_t) are
 * buffered, one store of the four lanes' bins per channel, and counted into
 * the runs' rows when ML_HBUF samples are buffered or a lane is detached,
 * channel by channel.  Counted at once, every sample moves a channel's bin
 * by up to ~40 bins (1 ms samples), so nearly every increment met a line of
 * one of the 4 x 15 rows (48 KB each, paper truck) that L1 had lost (perf:
 * 14-16 % of a batch, 13-15 % faster without the increments).  One
 * channel's ML_HBUF bins at a time stay on the lines of the range the
 * force covers in that time (paper truck batch: 7-8 % faster than counted
 * at once).  The counts are integers, so the order does not change them:
 * the histogram is the one metrics_add makes, spare bin (the samples
 * counted apart) included. */
#include "metrics_lanes.h"
#include <stdlib.h>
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
typedef uint16_t vlane_u16 __attribute__((vector_size(LANES * sizeof(uint16_t))));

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

void metrics_lanes_free(MetricsLanes *ml)
{
    free(ml->hbuf);
    ml->hbuf = NULL;
    ml->hcap = 0;
}

/* count the buffered bins of every attached lane into its run's
 * histogram, channel by channel (the lanes' four rows at a time; plain
 * code: no vector in it; out of line, once in ML_HBUF samples, so that
 * metrics_lanes_add stays small); the buffer is empty */
static __attribute__((noinline)) void hflush(MetricsLanes *ml)
{
    const int n = ml->hfill, nc = ml->nchan;
    const uint16_t *b = ml->hbuf;
    if (!ml->hpart) {
        /* every sample of every lane (all four attached): no ML_HNONE */
        uint32_t *r0 = ml->m[0]->hist, *r1 = ml->m[1]->hist, *r2 = ml->m[2]->hist, *r3 = ml->m[3]->hist;
        for (int c = 0; c < nc; c++, b += ML_HSTRIDE) {
            for (int i = 0; i < n; i++) {
                r0[b[i * LANES]]++;
                r1[b[i * LANES + 1]]++;
                r2[b[i * LANES + 2]]++;
                r3[b[i * LANES + 3]]++;
            }
            r0 += METRICS_HROW; r1 += METRICS_HROW; r2 += METRICS_HROW; r3 += METRICS_HROW;
        }
    } else {
        for (int l = 0; l < LANES; l++) {
            if (!ml->m[l]) continue;
            const uint16_t *bl = b + l;
            uint32_t *row = ml->m[l]->hist;
            for (int c = 0; c < nc; c++, bl += ML_HSTRIDE, row += METRICS_HROW)
                for (int i = 0; i < n; i++)
                    if (bl[i * LANES] != ML_HNONE) row[bl[i * LANES]]++;
        }
    }
    ml->hfill = 0;
    ml->hpart = 0;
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
        /* the buffer for this layout's channels, kept for the next (every
         * lane empty: the buffer is, since the last detach counted it) */
        size_t need = (size_t)m->nchan * ML_HSTRIDE;
        if (ml->hcap < need) {
            void *p;
            free(ml->hbuf);
            ml->hbuf = NULL;
            ml->hcap = 0;
            if (posix_memalign(&p, 64, need * sizeof *ml->hbuf) != 0) return -1;
            ml->hbuf = p;
            ml->hcap = need;
        }
        ml->nchan = m->nchan;
        ml->hfill = 0;
        ml->hpart = 0;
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
    /* every lane's bins: the lanes' entries are side by side, so the next
     * run in lane l starts on an empty buffer, and lane l's entries stay
     * ML_HNONE until it is attached again */
    if (ml->hfill) hflush(ml);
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
    /* channel 0's next entry in the buffer; a lane not sampling adds ML_HNONE */
    uint16_t *hb = ml->hbuf + (size_t)ml->hfill * LANES;
    const vlane_int none = { ML_HNONE, ML_HNONE, ML_HNONE, ML_HNONE }, act32 = __builtin_convertvector(act, vlane_int);
    if (!full) ml->hpart = 1;
    for (int l = 0; l < LANES; l++)
        if (act[l]) ml->m[l]->n++;
    for (int c = 0; c < nc; c++) {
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
         * goes to the row's spare bin; buffered, counted by hflush */
        vlane_int ix = __builtin_convertvector(sel(bin, u, nb), vlane_int);
        if (!full) ix = (ix & act32) | (none & ~act32);
        /* the four lanes' bins in one store of four uint16_t (< 2^16: exact) */
        vlane_u16 ix16 = __builtin_convertvector(ix, vlane_u16);
        memcpy(hb + (size_t)c * ML_HSTRIDE, &ix16, sizeof ix16);
    }
    if (++ml->hfill == ML_HBUF) hflush(ml);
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
