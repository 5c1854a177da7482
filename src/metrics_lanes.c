/* metrics_lanes.c — the statistics of the runs in lanes (metrics_lanes.h):
 * metrics_add's operations, lane by lane, on vectors of one value per lane.
 * A lane that does not sample this step is masked: it adds 0 to its sums
 * and counts, meets its extremes with -inf and +inf (the same bits), and
 * its histogram entry is the spare bin METRICS_HSKIP, which nothing reads.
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
 * the histogram is the one metrics_add makes.  Its spare bins count the
 * zeros and the overflows as well (their entries METRICS_HZERO and
 * METRICS_HOVER), so that a sample costs no vector of counts for them: a
 * run's zeros and overflows while attached are what those bins gained. */
#include "metrics_lanes.h"
#include <math.h>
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
/* sel in one instruction (the masks are 0 or all bits) */
#define blend(m, a, b) ((vlane)_mm256_blendv_pd((__m256d)(b), (__m256d)(a), (__m256d)(m)))
/* the four lanes' bins (integers below 2^16 in doubles) as four uint16_t */
#define store_bins(p, x) do { \
        __m128i i32_ = _mm256_cvttpd_epi32((__m256d)(x)); \
        _mm_storel_epi64((__m128i *)(void *)(p), _mm_packus_epi32(i32_, i32_)); \
    } while (0)
#else
#define vmin(f, m) sel((vlane_mask)((f) < (m)), (f), (m))
#define vmax(f, m) sel((vlane_mask)((f) > (m)), (f), (m))
#define blend(m, a, b) sel((m), (a), (b))
#define store_bins(p, x) do { \
        vlane_u16 u16_ = __builtin_convertvector(__builtin_convertvector((x), vlane_int), vlane_u16); \
        memcpy((p), &u16_, sizeof u16_); \
    } while (0)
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
 * histogram, channel by channel, the four lanes' rows at a time (plain
 * code: no vector in it; out of line, once in ML_HBUF samples, so that
 * metrics_lanes_add stays small); the buffer is empty.  Every entry of an
 * attached lane is a bin of its row (METRICS_HSKIP when it did not
 * sample) and every entry of an empty lane is 0, counted into ml->sink,
 * so none is tested. */
static __attribute__((noinline)) void hflush(MetricsLanes *ml)
{
    const int n = ml->hfill, nc = ml->nchan;
    const uint16_t *b = ml->hbuf;
    uint32_t *r[LANES];
    size_t step[LANES];
    for (int l = 0; l < LANES; l++) {
        r[l] = ml->m[l] ? ml->m[l]->hist : &ml->sink;
        step[l] = ml->m[l] ? METRICS_HROW : 0;
    }
    uint32_t *r0 = r[0], *r1 = r[1], *r2 = r[2], *r3 = r[3];
    for (int c = 0; c < nc; c++, b += ML_HSTRIDE) {
#pragma GCC unroll 4
        for (const uint16_t *e = b, *end = b + (size_t)n * LANES; e < end; e += LANES) {
            r0[e[0]]++;
            r1[e[1]]++;
            r2[e[2]]++;
            r3[e[3]]++;
        }
        r0 += step[0]; r1 += step[1]; r2 += step[2]; r3 += step[3];
    }
    ml->hfill = 0;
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
        ml->ntyre = m->ntyre;
        ml->naxle = m->naxle;
        ml->nsusp = m->nsusp;
        ml->nunit = m->ax0[m->naxle];
        memcpy(ml->ax0, m->ax0, (size_t)(m->naxle + 1) * sizeof ml->ax0[0]);
        memcpy(ml->axt, m->axt, (size_t)ml->nunit * sizeof ml->axt[0]);
        memcpy(ml->axpair, m->axpair, (size_t)ml->nunit);
        ml->axpairs = 1;
        for (int a = 0; a < ml->naxle; a++) ml->axpairs &= ml->ax0[a + 1] == a + 1 && ml->axpair[a];
    } else if (!fits(ml, m)) {
        return -1;
    }
    /* the entries buffered so far hold 0 for lane l (empty), to be counted
     * into the sink, not into m's first bins */
    if (ml->hfill) hflush(ml);
    for (int c = 0; c < m->nchan; c++) {
        const uint32_t *row = m->hist + (size_t)c * METRICS_HROW;
        ml->Fs[c][l] = m->Fs[c];
        ml->inv_bin_Fs[c][l] = m->inv_bin_Fs[c];
        ml->sumsq[c][l] = m->sumsq[c];
        ml->min[c][l] = m->min[c];
        ml->max[c][l] = m->max[c];
        ml->hzero0[c][l] = row[METRICS_HZERO];
        ml->hover0[c][l] = row[METRICS_HOVER];
    }
    for (int k = 0; k < m->nsusp; k++) {
        ml->fd[k][l] = m->fd[k];
        ml->dmax[k][l] = m->dmax[k];
        ml->bump[k][l] = (long long)m->bump[k];
    }
    ml->n[l] = (long long)m->n;
    ml->m[l] = m;
    ml->nlane++;
    ml->on |= 1 << l;
    ml->skip[l] = METRICS_HSKIP;
    return 0;
}

void metrics_lanes_detach(MetricsLanes *ml, int l)
{
    Metrics *m = ml->m[l];
    if (!m) return;
    /* every lane's bins: the lanes' entries are side by side, so the next
     * run in lane l starts on an empty buffer */
    if (ml->hfill) hflush(ml);
    for (int c = 0; c < m->nchan; c++) {
        const uint32_t *row = m->hist + (size_t)c * METRICS_HROW;
        m->sumsq[c] = ml->sumsq[c][l];
        m->min[c] = ml->min[c][l];
        m->max[c] = ml->max[c][l];
        /* what the spare bins gained here (uint32_t: exact across a wrap) */
        m->zeros[c] += (uint32_t)(row[METRICS_HZERO] - ml->hzero0[c][l]);
        m->over[c] += (uint32_t)(row[METRICS_HOVER] - ml->hover0[c][l]);
    }
    for (int k = 0; k < m->nsusp; k++) {
        m->dmax[k] = ml->dmax[k][l];
        m->bump[k] = (size_t)ml->bump[k][l];
    }
    m->n = (size_t)ml->n[l];
    ml->m[l] = NULL;
    ml->nlane--;
    ml->on &= ~(1 << l);
    ml->skip[l] = 0.0;
}

/* one channel of add: f its values, c its index, hb its entry in the
 * buffer.  A binned lane's bin from its in-range u; a sample past the last
 * bin (or NaN) gets METRICS_HOVER, a zero METRICS_HZERO, a lane not
 * sampling ml->skip's entry: counted by hflush */
ML_TARGET static inline __attribute__((always_inline)) void chan(MetricsLanes *ml, int c, const vlane *fp,
                                                                 vlane_mask act, const vlane *skip, int full,
                                                                 uint16_t *hb)
{
    const vlane nb = VMATH_4((double)METRICS_NBINS), hzero = VMATH_4((double)METRICS_HZERO);
    const vlane inf = VMATH_4(INFINITY);
    vlane f = *fp, e = f - ml->Fs[c], fmin = f, fmax = f;
    if (!full) {
        /* a lane not sampling adds 0 to its sum and meets its extremes with
         * +-inf: the same sum and extremes, bit for bit */
        e = (vlane)((vlane_mask)e & act);
        fmin = blend(act, f, inf);
        fmax = blend(act, f, -inf);
    }
    ml->sumsq[c] += e * e;
    ml->min[c] = vmin(fmin, ml->min[c]);
    ml->max[c] = vmax(fmax, ml->max[c]);
    vlane_mask zero = (vlane_mask)(f <= 0.0);
    /* u < nb ? u : nb, NaN u too: metrics_add's "!(u < NBINS)" */
    vlane bin = blend(zero, hzero, vmin(f * ml->inv_bin_Fs[c], nb));
    if (!full) bin = blend(act, bin, *skip);
    store_bins(hb, bin);
}

/* the body of metrics_lanes_add for the lanes in act; full: act is every
 * lane (a constant, so that the selects fold away in the common case) */
ML_TARGET static inline __attribute__((always_inline)) void add(MetricsLanes *ml, vlane_mask act, int full,
                                                                const vlane *FT, const vlane *D)
{
    /* in locals: the stores could alias them otherwise */
    const int nt = ml->ntyre, na = ml->naxle, ns = ml->nsusp, axpairs = ml->axpairs;
    const vlane skip = ml->skip;
    if (full) act = ~(vlane_mask){ 0 };
    /* channel 0's next entry in the buffer */
    uint16_t *hb = ml->hbuf + (size_t)ml->hfill * LANES;
    ml->n -= act;
#pragma GCC unroll 2
    for (int c = 0; c < nt; c++) chan(ml, c, &FT[c], act, &skip, full, hb + (size_t)c * ML_HSTRIDE);
    for (int a = 0; a < na; a++) {
        /* the axle's sum as metrics_add's: 0, then each unit in unit order
         * (the rule: one pair, without the loop) */
        vlane f = { 0 };
        if (axpairs) {
            int t = ml->axt[a];
            f += FT[t] + FT[t + 1];
        } else {
            for (int k = ml->ax0[a]; k < ml->ax0[a + 1]; k++) {
                int t = ml->axt[k];
                f += ml->axpair[k] ? FT[t] + FT[t + 1] : FT[t];
            }
        }
        chan(ml, nt + a, &f, act, &skip, full, hb + (size_t)(nt + a) * ML_HSTRIDE);
    }
    if (++ml->hfill == ML_HBUF) hflush(ml);
    for (int k = 0; k < ns; k++) {
        vlane d = D[k];
        ml->bump[k] -= (vlane_mask)(d > ml->fd[k]) & act;
        ml->dmax[k] = vmax(full ? d : blend(act, d, -(vlane)VMATH_4(INFINITY)), ml->dmax[k]);
    }
}

ML_TARGET void metrics_lanes_add(MetricsLanes *ml, int mask, const vlane *FT, const vlane *D)
{
    const vlane_mask bit = { 1, 2, 4, 8 };
    mask &= ml->on;
    if (mask == (1 << LANES) - 1) add(ml, bit, 1, FT, D);
    else add(ml, (vlane_mask)((bit & mask) != 0), 0, FT, D);
}
