/* test_road_analysis.c — IRI (ASTM E1926) against the closed-form frequency
 * response of the Golden Car, Welch PSD against Parseval, statistics. */
#include "ctest.h"
#include "road_analysis.h"
#include "iso8608.h"
#include <complex.h>
#include <stdlib.h>
#include <string.h>

/* |Zs - Zu| / |input slope| of the Golden Car at wavelength lam, 80 km/h,
 * solved here from the two equations of motion in the frequency domain */
static double golden_gain(double lam)
{
    const double k1 = 653, k2 = 63.3, c = 6.0, mu = 0.15, v = 80 / 3.6;
    double w = 2 * M_PI * v / lam;
    double complex jw = I * w;
    double complex T = (jw * c + k2) / (-w * w + jw * c + k2);           /* Zs / Zu */
    double complex Zu = k1 / (-mu * w * w + jw * c + k1 + k2 - (jw * c + k2) * T);
    return cabs((T - 1) * Zu);
}

static Road *sine_road(double lam, double amp, double len, double dx, double phase_r)
{
    size_t n = (size_t)(len / dx + 0.5) + 1;
    double *l = malloc(n * sizeof *l), *r = malloc(n * sizeof *r);
    for (size_t i = 0; i < n; i++) {
        l[i] = amp * sin(2 * M_PI * i * dx / lam);
        r[i] = 0.5 * amp * sin(2 * M_PI * i * dx / lam + phase_r);
    }
    char err[100];
    Road *road = road_new(n, dx, l, r, err, sizeof err);
    free(l); free(r);
    return road;
}

TEST(iri_sine_closed_form)
{
    /* IRI of a sine y = a sin(2 pi x / lam): steady state |Zs - Zu| =
     * gain * slope amplitude * |sinc(pi b / lam)| (250 mm moving average),
     * mean of |cos| = 2/pi; m/km = 1000 m/m */
    double lams[] = { 1.0, 2.4, 5.0, 15.0, 30.0 };
    for (int k = 0; k < 5; k++) {
        double lam = lams[k], a = 0.002, dx = 0.01, b = 0.25;
        Road *r = sine_road(lam, a, 3000, dx, 1.0);
        double iri[2];
        char err[100];
        CHECK(road_iri(r, iri, err, sizeof err) == 0, "%s", err);
        double u = M_PI * b / lam, sinc = sin(u) / u;
        double want = 1000 * golden_gain(lam) * a * 2 * M_PI / lam * fabs(sinc) * 2 / M_PI;
        if (getenv("VERBOSE")) fprintf(stderr, "IRI lambda %g: %.6g vs %.6g\n", lam, iri[0], want);
        CHECK(fabs(iri[0] / want - 1) < 0.01, "lambda %g m: IRI %.5g, closed form %.5g", lam, iri[0], want);
        CHECK(fabs(iri[1] / (0.5 * want) - 1) < 0.01, "lambda %g m right: IRI %.5g, closed form %.5g", lam, iri[1], 0.5 * want);
        road_free(r);
    }
    /* the filter's known shape: gain peaks near 2.4 m and 15 m wavelengths */
    CHECK(golden_gain(2.4) > golden_gain(5.0) && golden_gain(15) > golden_gain(5.0), "gain shape");
}

TEST(iri_of_random_road_from_its_spectrum)
{
    /* For a Gaussian profile the mean of |Zs' - Zu'| is sqrt(2/pi) sigma with
     * sigma^2 = int |H(n)|^2 (2 pi n)^2 sinc^2(pi n b) Gd(n) dn; the random-
     * phase sum of many cosines is close to Gaussian. */
    IsoSpec s; iso8608_defaults(&s);
    s.length = 20000; s.dx = 0.05; s.seed = 31;
    char err[200];
    Road *r = iso8608_generate(&s, err, sizeof err);
    CHECK(r, "%s", err);
    if (!r) return;
    double iri[2];
    CHECK(road_iri(r, iri, err, sizeof err) == 0, "%s", err);
    double var = 0, b = 0.25, lo = log(0.011), hi = log(2.83);
    int K = 20000;
    for (int k = 0; k < K; k++) {
        double n = exp(lo + (hi - lo) * (k + 0.5) / K), dn = n * (hi - lo) / K;
        double g = golden_gain(1.0 / n), u = M_PI * n * b, sinc = sin(u) / u;
        var += g * g * pow(2 * M_PI * n, 2) * sinc * sinc * 256e-6 * pow(n / 0.1, -2) * dn;
    }
    double want = 1000 * sqrt(2 / M_PI) * sqrt(var);
    if (getenv("VERBOSE")) fprintf(stderr, "IRI class C: %.4f %.4f, from the spectrum %.4f\n", iri[0], iri[1], want);
    for (int t = 0; t < 2; t++)
        CHECK(fabs(iri[t] / want - 1) < 0.03, "track %d: IRI %.4f, from the spectrum %.4f", t, iri[t], want);
    road_free(r);
}

TEST(iri_flat_and_linear)
{
    double z[2000], y[2000], iri[2];
    char err[100];
    for (int i = 0; i < 2000; i++) { z[i] = 0; y[i] = 0.01 * i * 0.25; }   /* 1% grade */
    Road *r = road_new(2000, 0.25, z, y, err, sizeof err);
    CHECK(road_iri(r, iri, err, sizeof err) == 0, "%s", err);
    CHECK(iri[0] == 0.0, "flat road IRI %g", iri[0]);
    /* a constant grade starts in steady state thanks to the 11 m initial slope */
    CHECK(fabs(iri[1]) < 1e-9, "constant grade IRI %g", iri[1]);
    road_free(r);
    r = road_new(20, 0.25, z, z, err, sizeof err);
    CHECK(road_iri(r, iri, err, sizeof err) != 0 && strstr(err, "11 m"), "short road: %s", err);
    road_free(r);
}

TEST(welch_parseval_sine)
{
    /* a sine on a bin centre: integral of the one-sided PSD = a^2 / 2 */
    double dx = 0.05, lam = 409.6 / 40, a = 0.01;
    Road *r = sine_road(lam, a, 20000, dx, 0.0);
    WelchSpec ws = { 8192, 0.5, WIN_HANN };
    double *n, *Gl, *Gr, *Cr, *Ci;
    char err[100];
    size_t m = road_welch(r, &ws, &n, &Gl, &Gr, &Cr, &Ci, err, sizeof err);
    CHECK(m == 4095, "m = %zu", m);
    double sl = 0, sr = 0, dn = n[1] - n[0];
    for (size_t k = 0; k < m; k++) { sl += Gl[k] * dn; sr += Gr[k] * dn; }
    NEAR(sl, a * a / 2, 1e-3, 0);
    NEAR(sr, 0.25 * a * a / 2, 1e-3, 0);
    /* coherence of two sines at the peak is 1 */
    size_t pk = 39;
    NEAR(n[pk], 1 / lam, 1e-12, 0);
    NEAR((Cr[pk] * Cr[pk] + Ci[pk] * Ci[pk]) / (Gl[pk] * Gr[pk]), 1.0, 1e-9, 0);
    free(n); free(Gl); free(Gr); free(Cr); free(Ci);
    road_free(r);
}

TEST(stats)
{
    double l[5] = { 0, 1, 2, 3, 4 }, rr[5] = { 0, -1, 0, 1, 0 };
    char err[100];
    Road *r = road_new(5, 0.5, l, rr, err, sizeof err);
    TrackStats st[2];
    road_stats(r, st);
    NEAR(st[0].mean, 2.0, 1e-15, 0);
    NEAR(st[0].rms, sqrt(2.0), 1e-15, 0);
    NEAR(st[1].rms, sqrt(0.4), 1e-15, 0);
    CHECK(st[1].min == -1 && st[1].max == 1 && st[0].max == 4, "min/max");
    road_free(r);
}

TEST(fit_and_bands)
{
    /* exact power law through the fit; band means of n^-2 equal the value at
     * the geometric centre */
    double n[400], G[400], nc[64], gc[64], g0, w;
    for (int k = 0; k < 400; k++) { n[k] = 0.005 * (k + 1); G[k] = 3e-4 * pow(n[k] / 0.1, -2.3); }
    CHECK(psd_fit(400, n, G, &g0, &w) == 0, "fit");
    NEAR(g0, 3e-4, 1e-9, 0);
    NEAR(w, 2.3, 1e-9, 0);
    size_t nb = psd_bands(400, n, G, 0.05, 2.0, 3, nc, gc, 64);
    CHECK(nb >= 12, "%zu bands", nb);
    NEAR(nc[0], 0.1 * pow(2, -2.0 / 3), 1e-12, 0);
}

TEST(iri_segments)
{
    /* 1000 m at 0.05 m: base 5 samples (b = 0.25 m), slope samples at the
     * middles of their windows, (i + 2.5) dx: 2000 per 100 m segment, b/2
     * fewer (1998) in the first and the last; weighted by those counts the
     * segments give the whole-road IRI and HRI */
    IsoSpec s; iso8608_defaults(&s);
    s.length = 1000; s.dx = 0.05; s.seed = 17;
    char err[200];
    Road *r = iso8608_generate(&s, err, sizeof err);
    CHECK(r, "%s", err);
    if (!r) return;
    IriSegment sg[12];
    size_t n = 0;
    CHECK(road_iri_nseg(r, 100) == 10, "nseg %zu", road_iri_nseg(r, 100));
    CHECK(road_iri_segments(r, 100, sg, 12, &n, err, sizeof err) == 0 && n == 10, "%zu segments: %s", n, err);
    double iri[2], hri, sum[3] = { 0, 0, 0 };
    size_t tot = 0;
    CHECK(road_iri(r, iri, err, sizeof err) == 0 && road_hri(r, &hri, err, sizeof err) == 0, "%s", err);
    for (size_t k = 0; k < n; k++) {
        size_t want = k == 0 || k == n - 1 ? 1998 : 2000;
        CHECK(sg[k].n == want, "segment %zu: %zu slope samples, want %zu", k, sg[k].n, want);
        CHECK(sg[k].from == 100.0 * (double)k && sg[k].to == 100.0 * (double)(k + 1), "segment %zu: %g .. %g", k, sg[k].from, sg[k].to);
        CHECK(sg[k].hri <= 0.5 * (sg[k].iri[0] + sg[k].iri[1]), "segment %zu: HRI %g above the MRI", k, sg[k].hri);
        sum[0] += sg[k].iri[0] * (double)sg[k].n; sum[1] += sg[k].iri[1] * (double)sg[k].n; sum[2] += sg[k].hri * (double)sg[k].n;
        tot += sg[k].n;
    }
    CHECK(tot == r->n - 5, "%zu slope samples in all, want %zu", tot, r->n - 5);
    NEAR(sum[0] / (double)tot, iri[0], 1e-13, 0);
    NEAR(sum[1] / (double)tot, iri[1], 1e-13, 0);
    NEAR(sum[2] / (double)tot, hri, 1e-13, 0);
    /* too short a segment, too little room, too many segments */
    CHECK(road_iri_segments(r, 0.2, sg, 12, &n, err, sizeof err) != 0 && strstr(err, "at least 0.25 m"), "%s", err);
    CHECK(road_iri_segments(r, 50, sg, 12, &n, err, sizeof err) != 0 && strstr(err, "20 segments, room for 12"), "%s", err);
    CHECK(road_iri_nseg(r, 0.0005) == IRI_MAXSEG + 1, "nseg cap");
    road_free(r);
    /* dx >= 0.25: no smoothing, the sample's middle is x_i + dx/2: 100.5 m
     * at 0.5 m have 201 slope samples at 0.25 .. 100.25 m, so 50 m segments
     * leave one for the last 0.5 m, and 100.4 m segments none for the last
     * 0.1 m, which joins the segment before */
    double h[202];
    for (int i = 0; i < 202; i++) h[i] = 0.003 * sin(0.7 * i);
    r = road_new(202, 0.5, h, h, err, sizeof err);
    CHECK(road_iri_segments(r, 50, sg, 12, &n, err, sizeof err) == 0, "%s", err);
    CHECK(n == 3 && sg[0].n == 100 && sg[1].n == 100 && sg[2].n == 1 && sg[2].to == 100.5, "%zu segments, last %zu samples to %g",
          n, sg[n - 1].n, sg[n - 1].to);
    CHECK(road_iri_segments(r, 100.4, sg, 12, &n, err, sizeof err) == 0, "%s", err);
    CHECK(n == 1 && sg[0].to == 100.5 && sg[0].n == 201, "a last piece without samples joins: %zu segments to %g", n, sg[0].to);
    road_free(r);
}

int main(void)
{
    RUN(iri_sine_closed_form);
    RUN(iri_of_random_road_from_its_spectrum);
    RUN(iri_flat_and_linear);
    RUN(welch_parseval_sine);
    RUN(stats);
    RUN(fit_and_bands);
    RUN(iri_segments);
    return ctest_failed != 0;
}
