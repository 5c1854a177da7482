/* metrics.c — streaming statistics of the assessment factors.  Percentiles
 * come from a histogram of F/F_S (bins METRICS_BIN wide, linear
 * interpolation inside a bin, so the error is below one bin); exact zeros are
 * a separate point mass so that a percentile inside the lift-off share is
 * exactly 0.  An axle's force is the sum of its tyres, mirror pairs first. */
#include "metrics.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

int metrics_init(Metrics *m, const Vehicle *v)
{
    memset(m, 0, sizeof *m);
    m->veh = v;
    int nc = v->ntyre + v->naxle, ns = v->nsusp;
    m->nchan = nc;
    m->nsusp = ns;
    /* one block for the per-channel arrays */
    size_t nd = (size_t)nc * 5 + (size_t)ns * 2 + (size_t)v->naxle;
    double *blk = calloc(nd + 1, sizeof *blk);
    size_t *cnt = calloc((size_t)nc * 2 + (size_t)ns + 1, sizeof *cnt);
    m->hist = calloc((size_t)nc * METRICS_NBINS, sizeof *m->hist);
    if (!blk || !cnt || !m->hist) { free(blk); free(cnt); free(m->hist); m->hist = NULL; return -1; }
    m->Fs = blk; m->inv_bin_Fs = blk + nc; m->sumsq = blk + 2 * nc; m->min = blk + 3 * nc; m->max = blk + 4 * nc;
    m->fd = blk + 5 * nc; m->dmax = m->fd + ns; m->axf = m->dmax + ns;
    m->zeros = cnt; m->over = cnt + nc; m->bump = cnt + 2 * nc;
    for (int c = 0; c < nc; c++) {
        m->Fs[c] = c < v->ntyre ? v->tFS[c] : v->axle_FS[c - v->ntyre];
        m->inv_bin_Fs[c] = 1.0 / (m->Fs[c] * METRICS_BIN);
        m->min[c] = INFINITY;
        m->max[c] = -INFINITY;
    }
    for (int k = 0; k < ns; k++) {
        m->fd[k] = v->lfd[v->susp_link[k]];
        m->dmax[k] = -INFINITY;
    }
    return 0;
}

void metrics_free(Metrics *m)
{
    free(m->Fs);
    free(m->zeros);
    free(m->hist);
    m->Fs = NULL;
    m->zeros = NULL;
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
    m->hist[(size_t)c * METRICS_NBINS + (size_t)u]++;
}

void metrics_add(Metrics *m, const double *FT, const double *D)
{
    const Vehicle *v = m->veh;
    m->n++;
    for (int w = 0; w < v->ntyre; w++) add_chan(m, w, FT[w]);
    for (int a = 0; a < v->naxle; a++) m->axf[a] = 0.0;
    for (int u = 0; u < v->ntunit; u++) {
        int t = v->tunit[u];
        m->axf[v->taxle[t]] += v->tpair[u] ? FT[t] + FT[t + 1] : FT[t];
    }
    for (int a = 0; a < v->naxle; a++) add_chan(m, v->ntyre + a, m->axf[a]);
    for (int k = 0; k < m->nsusp; k++) {
        if (D[k] > m->fd[k]) m->bump[k]++;
        if (D[k] > m->dmax[k]) m->dmax[k] = D[k];
    }
}

/* the value below which a share p of the samples of channel c lie, in F/F_S */
static double percentile(const Metrics *m, int c, double p)
{
    double want = p * (double)m->n;
    double cum = (double)m->zeros[c];
    if (want <= cum) return 0.0;
    const uint32_t *h = m->hist + (size_t)c * METRICS_NBINS;
    for (int b = 0; b < METRICS_NBINS; b++) {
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
