/* iso8608.c — ISO 8608 random profiles (vrsh-model(7), ISO 8608 ROADS).
 *
 * h(x) = sum_i sqrt(2 Gd(n_i) dn) cos(2 pi n_i x + phi_i), n_i = i dn,
 * dn = 1/Lp, Lp = N dx with N the FFT length (>= the samples of the road),
 * every n_i in [nmin, nmax] and below Nyquist.  The sum is one GSL
 * half-complex inverse FFT per track: bin i holds z_i = (A_i/2) e^{j phi_i}.
 *
 * Random draws (gsl_rng_mt19937 seeded with `seed`): phi = 2 pi u with u from
 * gsl_rng_uniform, first the left phases for the band's bins in increasing
 * frequency, then the same count for the right track (skipped for identical
 * tracks).  For coherent tracks the second set is the independent part:
 * Z_R = g Z_L + sqrt(1 - g^2) Z_ind, g = sqrt(target squared coherence), so
 * E|Z_R|^2 = |Z_L|^2 and the squared coherence of the pair is g^2. */
#include "iso8608.h"
#include "interrupt.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_fft_halfcomplex.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_bessel.h>
#include <gsl/gsl_sf_gamma.h>
#include <gsl/gsl_errno.h>

static const char classes[] = "ABCDEFGH";

void iso8608_defaults(IsoSpec *s)
{
    memset(s, 0, sizeof *s);
    s->Gd0 = 256e-6; s->w = 2.0;
    s->length = 1000.0; s->dx = 0.05;
    s->nmin = 0.011; s->nmax = 2.83;
    s->taper = 20.0; s->seed = 1;
    s->tracks = ISO_INDEPENDENT; s->B = 2.2;
    /* Ammon/Bormann squared coherence [1 + (Omega B^a / Omega_p)^w]^-p:
     * a = 1, w = 2; Omega_p and p NaN = the published values of the class */
    s->am_Op = NAN; s->am_a = 1.0; s->am_w = 2.0; s->am_p = NAN;
    strcpy(s->cls, "C");
}

double iso8608_class_Gd0(const char *cls)
{
    if (!cls || !cls[0] || cls[1]) return NAN;
    const char *p = strchr(classes, cls[0]);
    if (!p || !*p) return NAN;
    return 16e-6 * pow(4.0, (double)(p - classes));
}

const char *iso8608_class_of(double Gd0)
{
    static const char *names[] = { "A", "B", "C", "D", "E", "F", "G", "H" };
    if (!(Gd0 > 0)) return names[0];
    /* class k spans 16e-6 * 4^k x/÷ 2: k = round(log4(Gd0 / 16e-6)) */
    double k = floor(log(Gd0 / 16e-6) / log(4.0) + 0.5);
    if (k < 0) k = 0;
    if (k > 7) k = 7;
    return names[(int)k];
}

double iso8608_variance(double Gd0, double w, double nmin, double nmax)
{
    double n0 = ISO8608_N0;
    if (fabs(w - 1.0) < 1e-12) return Gd0 * n0 * log(nmax / nmin);
    return Gd0 * pow(n0, w) * (pow(nmax, 1.0 - w) - pow(nmin, 1.0 - w)) / (1.0 - w);
}

/* isotropic surface, Gd ~ n^-w: the 2D spectrum is ~ k^-(w+1), and the
 * cross-spectrum of tracks B apart over the auto-spectrum is
 *   g(n) = int (1+u^2)^-(w+1)/2 cos(a u) du / int (1+u^2)^-(w+1)/2 du
 *        = 2 / Gamma(w/2) (a/2)^(w/2) K_{w/2}(a),   a = 2 pi n B  (real, 0..1)
 * the squared coherence is g^2. */
static double isotropic_g(double w, double a)
{
    if (a <= 0.0) return 1.0;
    gsl_sf_result lk;
    if (gsl_sf_bessel_lnKnu_e(0.5 * w, a, &lk) != GSL_SUCCESS) return 0.0;
    double lg = log(2.0) - gsl_sf_lngamma(0.5 * w) + 0.5 * w * log(0.5 * a) + lk.val;
    double g = exp(lg);
    return g > 1.0 ? 1.0 : g;
}

/* Published Ammon/Bormann parameters per ISO class (Omega in rad/m, a = 1,
 * w = 2), as tabulated for classes A-E in the vehicle-dynamics literature
 * after Ammon (1992) and Bormann; there are none for F-H. */
int iso8608_ammon_class(const char *cls, double *Op, double *p)
{
    static const double tab[5][2] = { {8.5, 3.5}, {5.3, 2.2}, {3.0, 1.3}, {1.6, 0.8}, {0.8, 0.5} };
    if (!cls || cls[0] < 'A' || cls[0] > 'E' || cls[1]) return -1;
    *Op = tab[cls[0] - 'A'][0];
    *p = tab[cls[0] - 'A'][1];
    return 0;
}

/* the Ammon parameters in force: the given ones, else the class's */
static int ammon_params(const IsoSpec *s, double *Op, double *p)
{
    double cOp = NAN, cp = NAN;
    iso8608_ammon_class(s->cls, &cOp, &cp);
    *Op = isnan(s->am_Op) ? cOp : s->am_Op;
    *p = isnan(s->am_p) ? cp : s->am_p;
    return isnan(*Op) || isnan(*p) ? -1 : 0;
}

double iso8608_coherence2(const IsoSpec *s, double n)
{
    switch (s->tracks) {
    case ISO_IDENTICAL: return 1.0;
    case ISO_ISOTROPIC: { double g = isotropic_g(s->w, 2.0 * M_PI * n * s->B); return g * g; }
    case ISO_AMMON: {
        double Om = 2.0 * M_PI * n, Op, p;
        if (ammon_params(s, &Op, &p) != 0) return NAN;
        return pow(1.0 + pow(Om * pow(s->B, s->am_a) / Op, s->am_w), -p);
    }
    default: return 0.0;
    }
}

void iso8608_bins(const IsoSpec *s, size_t *n, size_t *N, double *dn, size_t *i0, size_t *K)
{
    *n = (size_t)(floor(s->length / s->dx + 0.5) + 1.0);
    *N = iso8608_fft_size(*n);
    *dn = 1.0 / ((double)*N * s->dx);
    double ilo = ceil(s->nmin / *dn - 1e-9), ihi = floor(s->nmax / *dn + 1e-9);
    if (ilo < 1) ilo = 1;
    if (ihi > (double)((*N - 1) / 2)) ihi = (double)((*N - 1) / 2);   /* below Nyquist */
    *i0 = (size_t)ilo;
    *K = ihi >= ilo ? (size_t)(ihi - ilo) + 1 : 0;
}

size_t iso8608_fft_size(size_t n)
{
    for (size_t m = n < 2 ? 2 : n;; m++) {
        size_t k = m;
        while (k % 2 == 0) k /= 2;
        while (k % 3 == 0) k /= 3;
        while (k % 5 == 0) k /= 5;
        if (k == 1) return m;
    }
}

Road *iso8608_generate(const IsoSpec *s, char *err, size_t errlen)
{
    char b1[32];
    if (!(s->dx > 0.0) || !isfinite(s->dx)) { snprintf(err, errlen, "'dx' must be > 0 m (got %g)", s->dx); return NULL; }
    if (!(s->length > s->dx) || !isfinite(s->length)) { snprintf(err, errlen, "'length' must be > dx (got %g m)", s->length); return NULL; }
    if (!(s->Gd0 > 0.0) || !isfinite(s->Gd0)) { snprintf(err, errlen, "'Gd0' must be > 0 m^3 (got %g)", s->Gd0); return NULL; }
    if (!isfinite(s->w)) { snprintf(err, errlen, "'w' must be finite"); return NULL; }
    if (!(s->nmin > 0.0) || !(s->nmax > s->nmin) || !isfinite(s->nmax)) {
        snprintf(err, errlen, "'band' must be {nmin, nmax} with 0 < nmin < nmax (got {%g, %g})", s->nmin, s->nmax);
        return NULL;
    }
    double nyq = 0.5 / s->dx;
    if (s->nmax > nyq * (1.0 + 1e-12)) {
        snprintf(b1, sizeof b1, "%g", nyq);
        snprintf(err, errlen, "band reaches %g cycle/m, past the Nyquist frequency 1/(2 dx) = %s cycle/m; use dx <= %g m",
                 s->nmax, b1, 0.5 / s->nmax);
        return NULL;
    }
    if (s->tracks == ISO_ISOTROPIC && !(s->w > 0.0)) { snprintf(err, errlen, "the isotropic model needs w > 0 (got %g)", s->w); return NULL; }
    double aOp, ap;
    if (s->tracks == ISO_AMMON && ammon_params(s, &aOp, &ap) != 0) {
        snprintf(err, errlen, "tracks 'ammon' has published parameters for classes A-E only (this road is class %s); "
                 "give ammon = {Omega_p = ..., p = ...}", s->cls);
        return NULL;
    }
    if (s->seed < 1 || s->seed > 4294967295UL) { snprintf(err, errlen, "'seed' must be between 1 and 4294967295"); return NULL; }
    double nn = floor(s->length / s->dx + 0.5) + 1.0;
    if (nn > ROAD_NMAX) { snprintf(err, errlen, "too many samples (%.0f; at most %g)", nn, ROAD_NMAX); return NULL; }
    size_t n, N, i0, K;
    double dn;
    iso8608_bins(s, &n, &N, &dn, &i0, &K);
    if (K == 0) {
        snprintf(err, errlen, "no frequency of the generated period (spacing %g cycle/m) lies in the band %g .. %g cycle/m",
                 dn, s->nmin, s->nmax);
        return NULL;
    }
    if (s->tracks == ISO_TABLE && (!s->coh2_tab || s->coh2_n != K)) {
        snprintf(err, errlen, "coherence table has %zu values for %zu frequencies", s->coh2_n, K);
        return NULL;
    }
    Road *r = NULL;
    double *d[2] = { calloc(N, sizeof(double)), calloc(N, sizeof(double)) };
    double *phi = malloc(2 * (K + 1) * sizeof(double));
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_fft_halfcomplex_wavetable *wt = gsl_fft_halfcomplex_wavetable_alloc(N);
    gsl_fft_real_workspace *ws = gsl_fft_real_workspace_alloc(N);
    if (!d[0] || !d[1] || !phi || !rng || !wt || !ws) { snprintf(err, errlen, "out of memory"); goto done; }

    gsl_rng_set(rng, s->seed);
    for (size_t k = 0; k < K; k++) phi[k] = 2.0 * M_PI * gsl_rng_uniform(rng);
    if (s->tracks != ISO_IDENTICAL)
        for (size_t k = 0; k < K; k++) phi[K + k] = 2.0 * M_PI * gsl_rng_uniform(rng);
    for (size_t k = 0; k < K; k++) {
        if ((k & 0xffff) == 0 && vrsh_interrupted()) { snprintf(err, errlen, "interrupted"); goto done; }
        size_t i = i0 + k;
        double ni = (double)i * dn;
        double A2 = 0.5 * sqrt(2.0 * s->Gd0 * pow(ni / ISO8608_N0, -s->w) * dn);   /* |z_i| */
        double zl[2] = { A2 * cos(phi[k]), A2 * sin(phi[k]) }, zr[2];
        if (s->tracks == ISO_IDENTICAL) { zr[0] = zl[0]; zr[1] = zl[1]; }
        else {
            double zi[2] = { A2 * cos(phi[K + k]), A2 * sin(phi[K + k]) };
            double c2 = s->tracks == ISO_TABLE ? s->coh2_tab[k] : iso8608_coherence2(s, ni);
            if (c2 < 0.0) c2 = 0.0;
            if (c2 > 1.0) c2 = 1.0;
            double g = sqrt(c2), h = sqrt(1.0 - c2);
            zr[0] = g * zl[0] + h * zi[0]; zr[1] = g * zl[1] + h * zi[1];
        }
        d[0][2 * i - 1] = zl[0]; d[0][2 * i] = zl[1];
        d[1][2 * i - 1] = zr[0]; d[1][2 * i] = zr[1];
    }
    /* Ctrl-C is seen between the steps (one FFT of 10^7 points takes ~1 s) */
    for (int t = 0; t < 2; t++) {
        if (vrsh_interrupted()) { snprintf(err, errlen, "interrupted"); goto done; }
        if (gsl_fft_halfcomplex_transform(d[t], 1, N, wt, ws) != GSL_SUCCESS) {
            snprintf(err, errlen, "FFT failed"); goto done;
        }
    }
    if (vrsh_interrupted()) { snprintf(err, errlen, "interrupted"); goto done; }
    if (s->taper > 0.0) {
        for (size_t j = 0; j < n; j++) {
            double x = (double)j * s->dx;
            if (x >= s->taper) break;
            double f = 0.5 * (1.0 - cos(M_PI * x / s->taper));
            d[0][j] *= f; d[1][j] *= f;
        }
    }
    r = road_adopt(n, s->dx, d[0], d[1], err, errlen);
    d[0] = d[1] = NULL;
    if (r) {
        memcpy(r->cls, s->cls, sizeof r->cls);
        r->Gd0 = s->Gd0; r->w = s->w;
        static const char *tn[] = { "independent", "identical", "isotropic", "ammon", "user coherence" };
        snprintf(r->origin, sizeof r->origin, "iso8608 seed=%lu, %s tracks", s->seed, tn[s->tracks]);
    }
done:
    free(d[0]); free(d[1]); free(phi);
    if (rng) gsl_rng_free(rng);
    if (wt) gsl_fft_halfcomplex_wavetable_free(wt);
    if (ws) gsl_fft_real_workspace_free(ws);
    return r;
}
