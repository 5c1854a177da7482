/* road_analysis.c — Welch spectra, ISO 8608 classification, IRI (ASTM E1926)
 * and height statistics of a sampled two-track road. */
#include "road_analysis.h"
#include "interrupt.h"
#include "iso8608.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_real.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

size_t welch_default_segment(const Road *r)
{
    size_t want = (size_t)ceil(400.0 / r->dx), s = 8;
    while (s < want) s *= 2;
    return s <= r->n ? s : r->n;
}

size_t road_welch(const Road *r, const WelchSpec *ws, double **pn, double **pGl, double **pGr,
                  double **pCre, double **pCim, char *err, size_t errlen)
{
    size_t L = ws->seg, nrun = r->n;
    if (L < 8 || L > nrun) { snprintf(err, errlen, "segment must be 8 .. %zu samples (got %zu)", nrun, L); return 0; }
    if (!(ws->overlap >= 0.0 && ws->overlap < 1.0)) { snprintf(err, errlen, "overlap must be in [0, 1)"); return 0; }
    size_t step = (size_t)floor((double)L * (1.0 - ws->overlap) + 0.5);
    if (step < 1) step = 1;
    size_t m = (L - 1) / 2, nseg = (nrun - L) / step + 1;
    double *win = malloc(L * sizeof *win), *a = malloc(L * sizeof *a), *b = malloc(L * sizeof *b);
    double *out[5] = { calloc(m, sizeof(double)), calloc(m, sizeof(double)), calloc(m, sizeof(double)),
                       calloc(m, sizeof(double)), calloc(m, sizeof(double)) };
    gsl_fft_real_wavetable *wt = gsl_fft_real_wavetable_alloc(L);
    gsl_fft_real_workspace *wk = gsl_fft_real_workspace_alloc(L);
    int ok = win && a && b && wt && wk;
    for (int k = 0; k < 5; k++) ok = ok && out[k];
    if (!ok) { snprintf(err, errlen, "out of memory"); m = 0; goto done; }
    double s2 = 0.0;
    for (size_t j = 0; j < L; j++) {
        double t = 2.0 * M_PI * (double)j / (double)L;   /* periodic window */
        win[j] = ws->window == WIN_HANN ? 0.5 * (1.0 - cos(t))
               : ws->window == WIN_HAMMING ? 0.54 - 0.46 * cos(t) : 1.0;
        s2 += win[j] * win[j];
    }
    double scale = 2.0 * r->dx / (s2 * (double)nseg);
    for (size_t sgi = 0; sgi < nseg; sgi++) {
        if ((sgi & 63) == 63 && vrsh_interrupted()) { snprintf(err, errlen, "interrupted"); m = 0; goto done; }
        const double *hl = r->h[0] + sgi * step, *hr = r->h[1] + sgi * step;
        double ml = 0.0, mr = 0.0;
        for (size_t j = 0; j < L; j++) { ml += hl[j]; mr += hr[j]; }
        ml /= (double)L; mr /= (double)L;
        for (size_t j = 0; j < L; j++) { a[j] = (hl[j] - ml) * win[j]; b[j] = (hr[j] - mr) * win[j]; }
        if (gsl_fft_real_transform(a, 1, L, wt, wk) != GSL_SUCCESS ||
            gsl_fft_real_transform(b, 1, L, wt, wk) != GSL_SUCCESS) {
            snprintf(err, errlen, "FFT failed"); m = 0; goto done;
        }
        for (size_t k = 1; k <= m; k++) {
            double ar = a[2 * k - 1], ai = a[2 * k], br = b[2 * k - 1], bi = b[2 * k];
            out[1][k - 1] += (ar * ar + ai * ai) * scale;
            out[2][k - 1] += (br * br + bi * bi) * scale;
            /* Glr = conj(A) B */
            out[3][k - 1] += (ar * br + ai * bi) * scale;
            out[4][k - 1] += (ar * bi - ai * br) * scale;
        }
    }
    for (size_t k = 1; k <= m; k++) out[0][k - 1] = (double)k / ((double)L * r->dx);
done:
    free(win); free(a); free(b);
    if (wt) gsl_fft_real_wavetable_free(wt);
    if (wk) gsl_fft_real_workspace_free(wk);
    double **dst[5] = { pn, pGl, pGr, pCre, pCim };
    for (int k = 0; k < 5; k++) {
        if (m && dst[k]) *dst[k] = out[k];
        else free(out[k]);
    }
    return m;
}

size_t psd_bands(size_t m, const double *n, const double *G, double lo, double hi,
                 int per_octave, double *nc, double *Gc, size_t cap)
{
    size_t nb = 0;
    double half = pow(2.0, 0.5 / per_octave);
    int j0 = (int)floor(per_octave * log2(lo / ISO8608_N0)) - 1;
    int j1 = (int)ceil(per_octave * log2(hi / ISO8608_N0)) + 1;
    for (int j = j0; j <= j1 && nb < cap; j++) {
        double c = ISO8608_N0 * pow(2.0, (double)j / per_octave), e0 = c / half, e1 = c * half;
        if (e0 < lo * (1 - 1e-9) || e1 > hi * (1 + 1e-9)) continue;
        double s = 0.0;
        size_t cnt = 0;
        for (size_t k = 0; k < m; k++)
            if (n[k] >= e0 && n[k] < e1) { s += G[k]; cnt++; }
        if (!cnt) continue;
        nc[nb] = c; Gc[nb] = s / (double)cnt; nb++;
    }
    return nb;
}

int psd_fit(size_t m, const double *n, const double *G, double *Gd0, double *w)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    size_t c = 0;
    for (size_t k = 0; k < m; k++) {
        if (!(G[k] > 0.0) || !(n[k] > 0.0)) continue;
        double x = log10(n[k] / ISO8608_N0), y = log10(G[k]);
        sx += x; sy += y; sxx += x * x; sxy += x * y; c++;
    }
    if (c < 2) return -1;
    double den = (double)c * sxx - sx * sx;
    if (!(fabs(den) > 0)) return -1;
    double slope = ((double)c * sxy - sx * sy) / den, icpt = (sy - slope * sx) / (double)c;
    *w = -slope; *Gd0 = pow(10.0, icpt);
    return 0;
}

int road_classify(const Road *r, double nmin, double nmax, RoadClass *out, char *err, size_t errlen)
{
    WelchSpec ws = { welch_default_segment(r), 0.5, WIN_HANN };
    double *n = NULL, *G[2] = { NULL, NULL };
    size_t m = road_welch(r, &ws, &n, &G[0], &G[1], NULL, NULL, err, errlen);
    if (!m) return -1;
    double lo = 4.0 / ((double)ws.seg * r->dx), hi = 0.5 / r->dx;
    if (nmin > lo) lo = nmin;
    if (nmax < hi) hi = nmax;
    int rc = -1;
    enum { CAP = 256 };
    double nc[CAP], Gc[CAP], *Gm = malloc(m * sizeof *Gm);
    if (!Gm) { snprintf(err, errlen, "out of memory"); goto done; }
    for (size_t k = 0; k < m; k++) Gm[k] = 0.5 * (G[0][k] + G[1][k]);
    const double *src[3] = { Gm, G[0], G[1] };
    for (int t = 0; t < 3; t++) {
        size_t nb = psd_bands(m, n, src[t], lo, hi, 3, nc, Gc, CAP);
        double g0, w;
        if (nb < 6) {   /* two octaves at least, or the fit means little */
            snprintf(err, errlen, "the road is too short to classify (%g m resolves %zu third-octave bands in %g .. %g cycle/m, 6 needed)",
                     road_length(r), nb, nmin, nmax);
            goto done;
        }
        if (psd_fit(nb, nc, Gc, &g0, &w) != 0) {
            snprintf(err, errlen, "%s has no power in %g .. %g cycle/m (a flat road?)",
                     t == 0 ? "the road" : t == 1 ? "the left track" : "the right track", nmin, nmax);
            goto done;
        }
        if (t == 0) { out->Gd0 = g0; out->w = w; snprintf(out->cls, sizeof out->cls, "%s", iso8608_class_of(g0)); }
        else { out->Gd0_s[t - 1] = g0; out->w_s[t - 1] = w; snprintf(out->cls_s[t - 1], 4, "%s", iso8608_class_of(g0)); }
    }
    rc = 0;
done:
    free(n); free(G[0]); free(G[1]); free(Gm);
    return rc;
}

/* ASTM E1926 Golden Car, per unit sprung mass */
#define GC_K1 653.0
#define GC_K2 63.3
#define GC_C 6.0
#define GC_MU 0.15
#define GC_V (80.0 / 3.6)

/* The Golden Car advanced over one sample interval: z' = S z + p slope */
typedef struct GoldenCar { double s[4][4], p[4]; size_t base, i11; } GoldenCar;

static int golden_car(const Road *r, GoldenCar *g, char *err, size_t errlen)
{
    double dx = r->dx;
    size_t base = dx < 0.25 ? (size_t)floor(0.25 / dx + 0.5) : 1;
    if (base < 1) base = 1;
    size_t i11 = (size_t)floor(11.0 / dx + 0.5);
    if (r->n < i11 + base + 2) {
        snprintf(err, errlen, "IRI needs at least 11 m plus the 250 mm base (road is %g m)", road_length(r));
        return -1;
    }
    g->base = base;
    g->i11 = i11;
    double dt = dx / GC_V;
    gsl_matrix *A = gsl_matrix_calloc(4, 4), *S = gsl_matrix_alloc(4, 4), *LU = gsl_matrix_alloc(4, 4);
    gsl_permutation *perm = gsl_permutation_alloc(4);
    gsl_vector *rhs = gsl_vector_alloc(4), *pr = gsl_vector_alloc(4);
    int rc = -1, sg;
    if (!A || !S || !LU || !perm || !rhs || !pr) { snprintf(err, errlen, "out of memory"); goto done; }
    gsl_matrix_set(A, 0, 1, 1.0);
    gsl_matrix_set(A, 1, 0, -GC_K2); gsl_matrix_set(A, 1, 1, -GC_C);
    gsl_matrix_set(A, 1, 2, GC_K2);  gsl_matrix_set(A, 1, 3, GC_C);
    gsl_matrix_set(A, 2, 3, 1.0);
    gsl_matrix_set(A, 3, 0, GC_K2 / GC_MU); gsl_matrix_set(A, 3, 1, GC_C / GC_MU);
    gsl_matrix_set(A, 3, 2, -(GC_K1 + GC_K2) / GC_MU); gsl_matrix_set(A, 3, 3, -GC_C / GC_MU);
    gsl_matrix_memcpy(LU, A);
    gsl_matrix_scale(LU, dt);
    if (gsl_linalg_exponential_ss(LU, S, GSL_PREC_DOUBLE) != GSL_SUCCESS) { snprintf(err, errlen, "matrix exponential failed"); goto done; }
    /* PR = A^-1 (S - I) B, B = (0, 0, 0, k1/mu): the response to a slope held over dt */
    for (int i = 0; i < 4; i++)
        gsl_vector_set(rhs, i, (gsl_matrix_get(S, i, 3) - (i == 3)) * GC_K1 / GC_MU);
    gsl_matrix_memcpy(LU, A);
    if (gsl_linalg_LU_decomp(LU, perm, &sg) != GSL_SUCCESS || gsl_linalg_LU_solve(LU, perm, rhs, pr) != GSL_SUCCESS) {
        snprintf(err, errlen, "singular Golden Car matrix"); goto done;
    }
    for (int i = 0; i < 4; i++) {
        g->p[i] = gsl_vector_get(pr, i);
        for (int j = 0; j < 4; j++) g->s[i][j] = gsl_matrix_get(S, i, j);
    }
    rc = 0;
done:
    if (A) gsl_matrix_free(A);
    if (S) gsl_matrix_free(S);
    if (LU) gsl_matrix_free(LU);
    if (perm) gsl_permutation_free(perm);
    if (rhs) gsl_vector_free(rhs);
    if (pr) gsl_vector_free(pr);
    return rc;
}

/* the profile the car runs on: a track, or (t == 2) the mean of both */
static inline double prof(const Road *r, int t, size_t i)
{
    return t < 2 ? r->h[t][i] : 0.5 * (r->h[0][i] + r->h[1][i]);
}

/* One continuous run of the car over profile t.  Slope sample i, (y[i +
 * base] - y[i]) / (base dx), stands for the middle of its window, x =
 * (i + base/2) dx; its rectified slope |zs' - zu'| is added to the segment
 * holding that point (segments of length seg from 0, the last taking
 * everything past its start; seg = 0: one segment).  -1 when Ctrl-C
 * stopped it. */
static int run_car(const Road *r, const GoldenCar *g, int t, double seg, size_t nseg, double *sum, size_t *cnt)
{
    size_t base = g->base, i11 = g->i11, n = r->n - base;
    double z0 = (prof(r, t, i11) - prof(r, t, 0)) / 11.0;
    double z[4] = { z0, 0.0, z0, 0.0 }, inv = 1.0 / ((double)base * r->dx);
    double half = 0.5 * (double)base, kseg = seg > 0 ? r->dx / seg : 0.0;
    for (size_t i = 0; i < n; i++) {
        if ((i & 0xfffff) == 0xfffff && vrsh_interrupted()) return -1;
        double sp = (prof(r, t, i + base) - prof(r, t, i)) * inv, zn[4];
        for (int a = 0; a < 4; a++)
            zn[a] = g->s[a][0] * z[0] + g->s[a][1] * z[1] + g->s[a][2] * z[2] + g->s[a][3] * z[3] + g->p[a] * sp;
        memcpy(z, zn, sizeof z);
        size_t k = kseg > 0 ? (size_t)(((double)i + half) * kseg) : 0;
        if (k >= nseg) k = nseg - 1;
        sum[k] += fabs(z[2] - z[0]);
        cnt[k]++;
    }
    return 0;
}

int road_iri(Road *r, double iri[2], char *err, size_t errlen)
{
    if (!isnan(r->iri[0])) { iri[0] = r->iri[0]; iri[1] = r->iri[1]; return 0; }
    GoldenCar g;
    if (golden_car(r, &g, err, errlen) != 0) return -1;
    for (int t = 0; t < 2; t++) {
        double sum = 0.0;
        size_t cnt = 0;
        if (run_car(r, &g, t, 0.0, 1, &sum, &cnt) != 0) { snprintf(err, errlen, "interrupted"); return -1; }
        iri[t] = 1000.0 * sum / (double)cnt;
    }
    r->iri[0] = iri[0]; r->iri[1] = iri[1];   /* cached in the road */
    return 0;
}

int road_hri(const Road *r, double *hri, char *err, size_t errlen)
{
    GoldenCar g;
    if (golden_car(r, &g, err, errlen) != 0) return -1;
    double sum = 0.0;
    size_t cnt = 0;
    if (run_car(r, &g, 2, 0.0, 1, &sum, &cnt) != 0) { snprintf(err, errlen, "interrupted"); return -1; }
    *hri = 1000.0 * sum / (double)cnt;
    return 0;
}

size_t road_iri_nseg(const Road *r, double seg)
{
    double nn = ceil(road_length(r) / seg * (1 - 1e-12));
    if (!(nn >= 1)) nn = 1;
    return nn > IRI_MAXSEG ? (size_t)IRI_MAXSEG + 1 : (size_t)nn;
}

int road_iri_segments(const Road *r, double seg, IriSegment *sg, size_t cap, size_t *nseg, char *err, size_t errlen)
{
    GoldenCar g;
    *nseg = 0;
    if (golden_car(r, &g, err, errlen) != 0) return -1;
    double len = road_length(r), b = (double)g.base * r->dx, least = r->dx > b ? r->dx : b;
    if (!(seg >= least * (1 - 1e-12)) || !isfinite(seg)) {
        snprintf(err, errlen, "the segment must be at least %g m (the larger of dx and the slope base; got %g)", least, seg);
        return -1;
    }
    size_t n = road_iri_nseg(r, seg);
    if (n > IRI_MAXSEG) {
        snprintf(err, errlen, "more than %d segments of %g m", IRI_MAXSEG, seg);
        return -1;
    }
    if (n > cap) { snprintf(err, errlen, "%zu segments, room for %zu", n, cap); return -1; }
    double *sum = calloc(n, sizeof *sum);
    size_t *cnt = calloc(n, sizeof *cnt);
    if (!sum || !cnt) { free(sum); free(cnt); snprintf(err, errlen, "out of memory"); return -1; }
    for (int t = 0; t < 3; t++) {
        memset(sum, 0, n * sizeof *sum);
        memset(cnt, 0, n * sizeof *cnt);
        if (run_car(r, &g, t, seg, n, sum, cnt) != 0) {
            free(sum); free(cnt);
            snprintf(err, errlen, "interrupted");
            return -1;
        }
        for (size_t k = 0; k < n; k++) {
            double v = cnt[k] ? 1000.0 * sum[k] / (double)cnt[k] : NAN;
            if (t < 2) sg[k].iri[t] = v; else sg[k].hri = v;
            sg[k].n = cnt[k];
        }
    }
    free(sum);
    free(cnt);
    /* a last piece too short to hold a slope sample joins the one before */
    while (n > 1 && sg[n - 1].n == 0) n--;
    for (size_t k = 0; k < n; k++) {
        sg[k].from = (double)k * seg;
        sg[k].to = k + 1 < n ? (double)(k + 1) * seg : len;
    }
    *nseg = n;
    return 0;
}

void road_stats(const Road *r, TrackStats st[2])
{
    for (int t = 0; t < 2; t++) {
        const double *h = r->h[t];
        double mn = h[0], mx = h[0], s = 0.0;
        for (size_t i = 0; i < r->n; i++) {
            s += h[i];
            if (h[i] < mn) mn = h[i];
            if (h[i] > mx) mx = h[i];
        }
        double mean = s / (double)r->n, v = 0.0;
        for (size_t i = 0; i < r->n; i++) v += (h[i] - mean) * (h[i] - mean);
        st[t].rms = sqrt(v / (double)r->n);
        st[t].mean = mean; st[t].min = mn; st[t].max = mx;
    }
}

size_t road_coherence(const Road *r, const WelchSpec *w, int per_octave, double **n, double **coh2,
                      char *err, size_t errlen)
{
    double *f = NULL, *S[4] = { NULL, NULL, NULL, NULL }, *B[4] = { NULL, NULL, NULL, NULL };
    size_t m = road_welch(r, w, &f, &S[0], &S[1], &S[2], &S[3], err, errlen);
    if (!m) return 0;
    size_t cap = per_octave > 0 ? 64 * (size_t)per_octave : m, nb = m;
    double *on = malloc(cap * sizeof *on), *oc = malloc(cap * sizeof *oc);
    int ok = on && oc;
    for (int j = 0; j < 4 && ok; j++) ok = (B[j] = malloc(cap * sizeof *B[j])) != NULL;
    if (ok) {
        for (int j = 0; j < 4; j++) {
            if (per_octave > 0) nb = psd_bands(m, f, S[j], f[0], 0.5 / r->dx, per_octave, on, B[j], cap);
            else memcpy(B[j], S[j], m * sizeof *B[j]);
        }
        if (per_octave <= 0) memcpy(on, f, m * sizeof *on);
        for (size_t k = 0; k < nb; k++) {
            double den = B[0][k] * B[1][k];
            oc[k] = den > 0 ? (B[2][k] * B[2][k] + B[3][k] * B[3][k]) / den : 0.0;
        }
    }
    free(f);
    for (int j = 0; j < 4; j++) { free(S[j]); free(B[j]); }
    if (!ok) {
        free(on); free(oc);
        snprintf(err, errlen, "out of memory for the coherence");
        return 0;
    }
    *n = on; *coh2 = oc;
    return nb;
}
