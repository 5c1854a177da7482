/* metrics.c — streaming statistics of the assessment factors.  Percentiles
 * come from a histogram of F/F_S (bins METRICS_BIN wide, linear
 * interpolation inside a bin, so the error is below one bin); exact zeros are
 * a separate point mass so that a percentile inside the lift-off share is
 * exactly 0.  An axle's force is the sum of its tyres, mirror pairs first.
 * A sample's channels are independent of each other: on a CPU with AVX2
 * four of them are updated at once, by the same IEEE operations on the same
 * values as one at a time, so the results are identical. */
#include "metrics.h"
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

/* A run's histogram (720 KB for the paper truck) is used only over the
 * range its forces cover, so a finished run's block is zeroed there and
 * kept for the thread's next run, whole zero: a batch of short runs spent
 * a sixth of a run's time on calloc's memset and its cache misses.  Each
 * thread keeps up to HCACHE blocks (its lanes hold four runs), freed when
 * the thread ends (the main thread's at exit). */
enum { HCACHE = 8 };
typedef struct HCache {
    int n;
    uint32_t *blk[HCACHE];
    size_t len[HCACHE];            /* in bins */
} HCache;
static pthread_key_t hkey;
static pthread_once_t honce = PTHREAD_ONCE_INIT;
static int hkey_ok;

static void hcache_free(void *p)
{
    HCache *c = p;
    for (int i = 0; i < c->n; i++) free(c->blk[i]);
    free(c);
}
static void hcache_exit(void)
{
    HCache *c = pthread_getspecific(hkey);
    if (c) { pthread_setspecific(hkey, NULL); hcache_free(c); }
}
static void hkey_make(void)
{
    hkey_ok = pthread_key_create(&hkey, hcache_free) == 0 && atexit(hcache_exit) == 0;
}
static HCache *hcache(int make)
{
    pthread_once(&honce, hkey_make);
    if (!hkey_ok) return NULL;
    HCache *c = pthread_getspecific(hkey);
    if (!c && make && (c = calloc(1, sizeof *c)) != NULL && pthread_setspecific(hkey, c) != 0) {
        free(c);
        c = NULL;
    }
    return c;
}

/* a zero histogram of at least len bins (its length in *have): the
 * thread's smallest kept block that is long enough, or a new one */
static uint32_t *hist_get(size_t len, size_t *have)
{
    HCache *c = hcache(0);
    int best = -1;
    for (int i = 0; c && i < c->n; i++)
        if (c->len[i] >= len && (best < 0 || c->len[i] < c->len[best])) best = i;
    *have = best < 0 ? len : c->len[best];
    if (best < 0) return calloc(len, sizeof(uint32_t));
    uint32_t *h = c->blk[best];
    c->n--;
    c->blk[best] = c->blk[c->n];
    c->len[best] = c->len[c->n];
    return h;
}

/* bin of F/F_S in a row: what add_chan, chans_avx2 and metrics_lanes.c's
 * chan count for 0 < u < METRICS_NBINS (u = F * inv_bin_Fs is monotone in
 * F, so every bin counted lies between those of min and max; the lanes'
 * min and max reach m when the run is detached, before it is freed) */
static size_t bin_of(double F, double inv)
{
    double u = F * inv;
    return u > 0.0 ? (u < (double)METRICS_NBINS ? (size_t)u : METRICS_NBINS - 1) : 0;
}

/* m's histogram back to the thread's blocks, zeroed where m counted:
 * channel c's bins from min[c]'s to max[c]'s and the spare ones (every
 * padding channel the same way: it sees F = 0 or nothing) */
static void hist_put(Metrics *m)
{
    HCache *c = hcache(1);
    if (!c || c->n == HCACHE) { free(m->hist); return; }
    for (int ch = 0; ch < m->npad; ch++) {
        uint32_t *row = m->hist + (size_t)ch * METRICS_HROW;
        if (m->min[ch] <= m->max[ch]) {
            size_t lo = bin_of(m->min[ch], m->inv_bin_Fs[ch]), hi = bin_of(m->max[ch], m->inv_bin_Fs[ch]);
            memset(row + lo, 0, (hi - lo + 1) * sizeof row[0]);
        }
        memset(row + METRICS_NBINS, 0, (METRICS_HROW - METRICS_NBINS) * sizeof row[0]);
    }
    c->blk[c->n] = m->hist;
    c->len[c->n++] = m->hlen;
}

int metrics_hist_kept_zero(void)
{
    HCache *c = hcache(0);
    for (int i = 0; c && i < c->n; i++)
        for (size_t b = 0; b < c->len[i]; b++)
            if (c->blk[i][b]) return 0;
    return 1;
}

int metrics_init(Metrics *m, const Vehicle *v)
{
    memset(m, 0, sizeof *m);
    m->veh = v;
    int nc = v->ntyre + v->naxle, ns = v->nsusp, np = (nc + 3) / 4 * 4, nsp = (ns + 3) / 4 * 4, nu = v->ntunit;
    m->nchan = nc;
    m->npad = np;
    m->nsusp = ns;
    m->naxle = v->naxle;
    m->ntyre = v->ntyre;
    /* one block for the per-channel arrays: doubles, counts, the axles' plan */
    size_t nd = (size_t)np * 5 + (size_t)nsp * 2, nn = (size_t)np * 2 + (size_t)nsp;
    size_t ni = (size_t)v->naxle + 1 + (size_t)nu;
    size_t bytes = nd * sizeof(double) + nn * sizeof(size_t) + ni * sizeof(int) + (size_t)nu + 1;
    if (posix_memalign(&m->mem, 64, bytes) != 0) m->mem = NULL;
    m->hist = hist_get((size_t)np * METRICS_HROW, &m->hlen);
    if (!m->mem || !m->hist) { free(m->mem); free(m->hist); m->mem = NULL; m->hist = NULL; return -1; }
    memset(m->mem, 0, bytes);
    double *blk = m->mem;
    m->Fs = blk; m->inv_bin_Fs = blk + np; m->sumsq = blk + 2 * np; m->min = blk + 3 * np; m->max = blk + 4 * np;
    m->fd = blk + 5 * np; m->dmax = m->fd + nsp;
    size_t *cnt = (size_t *)(void *)(blk + nd);
    m->zeros = cnt; m->over = cnt + np; m->bump = cnt + 2 * np;
    m->ax0 = (int *)(void *)(cnt + nn);
    m->axt = m->ax0 + v->naxle + 1;
    m->axpair = (unsigned char *)(m->axt + nu);
    /* the padding channels (never reported) see F = 0 against F_S = 1 */
    for (int c = 0; c < np; c++) {
        m->Fs[c] = c < v->ntyre ? v->tFS[c] : c < nc ? v->axle_FS[c - v->ntyre] : 1.0;
        m->inv_bin_Fs[c] = 1.0 / (m->Fs[c] * METRICS_BIN);
        m->min[c] = INFINITY;
        m->max[c] = -INFINITY;
    }
    /* the padding links see D = 0 against a clearance of 0 */
    m->nspad = nsp;
    for (int k = 0; k < nsp; k++) {
        m->fd[k] = k < ns ? v->lfd[v->susp_link[k]] : 0.0;
        m->dmax[k] = -INFINITY;
    }
    /* each axle's tyre units in unit order: its sum, 0 + each unit's force
     * in turn, is the one of adding every unit to its axle in unit order */
    int k = 0;
    for (int a = 0; a < v->naxle; a++) {
        m->ax0[a] = k;
        for (int u = 0; u < nu; u++)
            if (v->taxle[v->tunit[u]] == a) { m->axt[k] = v->tunit[u]; m->axpair[k] = v->tpair[u] != 0; k++; }
    }
    m->ax0[v->naxle] = k;
    return 0;
}

void metrics_free(Metrics *m)
{
    if (m->hist) hist_put(m);   /* metrics_init leaves both or neither */
    free(m->mem);
    m->mem = NULL;
    m->hist = NULL;
}

static inline void add_chan(Metrics *m, int c, double F)
{
    double e = F - m->Fs[c];
    m->sumsq[c] += e * e;
    if (F < m->min[c]) m->min[c] = F;
    if (F > m->max[c]) m->max[c] = F;
    if (F <= 0.0) { m->zeros[c]++; return; }
    double u = F * m->inv_bin_Fs[c];
    if (!(u < (double)METRICS_NBINS)) { m->over[c]++; return; }   /* NaN too: no (size_t)NaN index */
    m->hist[(size_t)c * METRICS_HROW + (size_t)u]++;
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(VRSH_NO_CLONES)
#define METRICS_AVX2 1
#include <immintrin.h>
#include "vmath.h"
typedef int v4i __attribute__((vector_size(4 * sizeof(int))));

/* add_chan for channels c..c+3 at a time, branch-free: a lane's select of
 * F or the old min/max is add_chan's "if", the counts add the masks' -1,
 * and the bin index (the row's spare bin METRICS_HOVER when the sample is
 * counted apart) comes from an in-range double */
__attribute__((target("avx2"))) static void chans_avx2(Metrics *m, const double *F, const double *D)
{
    /* the arrays in locals: the stores could alias m's fields otherwise */
    const double *Fs = m->Fs, *inv_bin_Fs = m->inv_bin_Fs, *fdk = m->fd;
    double *sumsq = m->sumsq, *min = m->min, *max = m->max, *dmax = m->dmax;
    size_t *zeros = m->zeros, *over = m->over, *bump = m->bump;
    const int np = m->npad, nsp = m->nspad;
    const vlane nb = { METRICS_NBINS, METRICS_NBINS, METRICS_NBINS, METRICS_NBINS };
    const v4i rows = { 0, METRICS_HROW, 2 * METRICS_HROW, 3 * METRICS_HROW };   /* the four channels' rows */
    uint32_t *row = m->hist;
    for (int c = 0; c < np; c += 4, row += 4 * METRICS_HROW) {
        vlane f, fs, inv, sq, mn, mx;
        vlane_mask zs, ov;
        memcpy(&f, F + c, sizeof f);
        memcpy(&fs, Fs + c, sizeof fs);
        memcpy(&inv, inv_bin_Fs + c, sizeof inv);
        memcpy(&sq, sumsq + c, sizeof sq);
        memcpy(&mn, min + c, sizeof mn);
        memcpy(&mx, max + c, sizeof mx);
        memcpy(&zs, zeros + c, sizeof zs);
        memcpy(&ov, over + c, sizeof ov);
        vlane e = f - fs;
        sq += e * e;
        /* minpd, maxpd: f < mn ? f : mn and f > mx ? f : mx, add_chan's "if" */
        mn = (vlane)_mm256_min_pd((__m256d)f, (__m256d)mn);
        mx = (vlane)_mm256_max_pd((__m256d)f, (__m256d)mx);
        vlane_mask zero = (vlane_mask)(f <= 0.0);
        vlane u = f * inv;
        vlane_mask below = (vlane_mask)(u < nb), bin = below & ~zero;
        zs -= zero;
        ov -= ~below & ~zero;
        v4i ix = __builtin_convertvector((vlane)(((vlane_mask)u & bin) | ((vlane_mask)nb & ~bin)), v4i) + rows;
        row[(uint32_t)ix[0]]++;
        row[(uint32_t)ix[1]]++;
        row[(uint32_t)ix[2]]++;
        row[(uint32_t)ix[3]]++;
        memcpy(sumsq + c, &sq, sizeof sq);
        memcpy(min + c, &mn, sizeof mn);
        memcpy(max + c, &mx, sizeof mx);
        memcpy(zeros + c, &zs, sizeof zs);
        memcpy(over + c, &ov, sizeof ov);
    }
    for (int k = 0; k < nsp; k += 4) {
        vlane d, fd, dm;
        vlane_mask bu;
        memcpy(&d, D + k, sizeof d);
        memcpy(&fd, fdk + k, sizeof fd);
        memcpy(&dm, dmax + k, sizeof dm);
        memcpy(&bu, bump + k, sizeof bu);
        bu -= (vlane_mask)(d > fd);
        dm = (vlane)_mm256_max_pd((__m256d)d, (__m256d)dm);
        memcpy(dmax + k, &dm, sizeof dm);
        memcpy(bump + k, &bu, sizeof bu);
    }
}
#endif

static inline __attribute__((always_inline)) void add(Metrics *m, const double *FT, const double *D, size_t stride)
{
    double F[VEH_MAXTYRE * 2 + 4];
    const int nt = m->ntyre, nc = m->nchan;
    m->n++;
    for (int w = 0; w < nt; w++) F[w] = FT[w * stride];
    const int *ax0 = m->ax0, *axt = m->axt;
    const unsigned char *axpair = m->axpair;
    for (int a = 0; a < m->naxle; a++) {
        const int k0 = ax0[a], k1 = ax0[a + 1];
        double s = 0.0;
        if (k1 == k0 + 1 && axpair[k0]) {   /* the common axle, one pair: the loop's one turn */
            const int t = axt[k0];
            s += FT[t * stride] + FT[(t + 1) * stride];
        } else {
            for (int k = k0; k < k1; k++) {
                int t = axt[k];
                s += axpair[k] ? FT[t * stride] + FT[(t + 1) * stride] : FT[t * stride];
            }
        }
        F[nt + a] = s;
    }
#ifdef METRICS_AVX2
    if (__builtin_cpu_supports("avx2")) {
        double Dp[VEH_MAXLINK + 4];
        const int ns = m->nsusp;
        for (int k = 0; k < ns; k++) Dp[k] = D[k * stride];
        F[nc] = F[nc + 1] = F[nc + 2] = 0.0;        /* the padding, up to 3 */
        Dp[ns] = Dp[ns + 1] = Dp[ns + 2] = 0.0;
        chans_avx2(m, F, Dp);
        return;
    }
#endif
    for (int c = 0; c < nc; c++) add_chan(m, c, F[c]);
    for (int k = 0; k < m->nsusp; k++) {
        double d = D[k * stride];
        if (d > m->fd[k]) m->bump[k]++;
        if (d > m->dmax[k]) m->dmax[k] = d;
    }
}

void metrics_add(Metrics *m, const double *FT, const double *D) { add(m, FT, D, 1); }

/* sim_pool.c's four lanes get their own copy, the stride a constant */
void metrics_add_strided(Metrics *m, const double *FT, const double *D, size_t stride)
{
    if (stride == 4) add(m, FT, D, 4);
    else add(m, FT, D, stride);
}

/* the value below which a share p of the samples of channel c lie, in F/F_S */
static double percentile(const Metrics *m, int c, double p)
{
    double want = p * (double)m->n;
    double cum = (double)m->zeros[c];
    if (want <= cum) return 0.0;
    const uint32_t *h = m->hist + (size_t)c * METRICS_HROW;
    /* whole blocks of bins that cannot reach want are passed in one sum:
     * the counts are integers, exact in a double, so cum is the same */
    enum { BLOCK = 16 };
    /* the bins below min's are empty */
    int b = m->min[c] <= m->max[c] ? (int)bin_of(m->min[c], m->inv_bin_Fs[c]) / BLOCK * BLOCK : 0;
    for (; b + BLOCK <= METRICS_NBINS; b += BLOCK) {
        uint64_t sum = 0;
        for (int k = 0; k < BLOCK; k++) sum += h[b + k];
        if (cum + (double)sum >= want) break;
        cum += (double)sum;
    }
    for (; b < METRICS_NBINS; b++) {
        if (!h[b]) continue;
        if (cum + h[b] >= want) return ((double)b + (want - cum) / h[b]) * METRICS_BIN;
        cum += h[b];
    }
    return m->max[c] / m->Fs[c];   /* inside the overflow: the best we know */
}

static void chan_result(const Metrics *m, int c, ForceStats *s)
{
    s->Fs = m->Fs[c];
    if (m->n == 0) {
        s->dlc = s->kdmin = s->kdmax = s->kdmax_peak = s->nu = NAN;
        s->kd_p05 = s->kd_p95 = s->liftoff = NAN;
        return;
    }
    double n = (double)m->n;
    double dlc = sqrt(m->sumsq[c] / n) / m->Fs[c];
    s->dlc = dlc;
    s->kdmin = m->min[c] > 0.0 ? m->min[c] / m->Fs[c] : 0.0;
    s->kdmax = 1.0 + 1.64 * dlc;
    s->kdmax_peak = m->max[c] / m->Fs[c];
    s->nu = 1.0 + 6.0 * dlc * dlc + 3.0 * dlc * dlc * dlc * dlc;
    s->kd_p05 = percentile(m, c, 0.05);
    s->kd_p95 = percentile(m, c, 0.95);
    s->liftoff = (double)m->zeros[c] / n;
}

void metrics_result(const Metrics *m, ForceStats *wheel, ForceStats *axle, SuspStats *susp)
{
    const Vehicle *v = m->veh;
    for (int w = 0; w < v->ntyre; w++) chan_result(m, w, &wheel[w]);
    for (int a = 0; a < v->naxle; a++) chan_result(m, v->ntyre + a, &axle[a]);
    for (int k = 0; k < m->nsusp; k++) {
        susp[k].fd = m->fd[k];
        susp[k].bumpstop = m->n ? (double)m->bump[k] / (double)m->n : NAN;
        susp[k].max_compression = m->n ? m->dmax[k] : NAN;
    }
}
