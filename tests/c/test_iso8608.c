/* test_iso8608.c — the ISO 8608 generator (vrsh-model(7), ISO 8608 ROADS): power, spectrum,
 * slope, classes, coherence of the tracks, the documented random draws,
 * errors and speed.  Every expected value is computed here independently. */
#include "ctest.h"
#include "iso8608.h"
#include "road_analysis.h"
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_bessel.h>

static double var_of(const double *h, size_t n)
{
    double s = 0, s2 = 0;
    for (size_t i = 0; i < n; i++) { s += h[i]; s2 += h[i] * h[i]; }
    s /= (double)n;
    return s2 / (double)n - s * s;
}

/* closed form of vrsh-model(7), ISO 8608 ROADS, for w = 2 */
static double sigma2_w2(double Gd0, double nmin, double nmax)
{
    return Gd0 * 0.01 * (1.0 / nmin - 1.0 / nmax);
}

TEST(variance_matches_closed_form)
{
    /* 20 km, several seeds: realised variance within 3% of the integral
     * (a generator with the 1/pi power defect gives 0.32) */
    IsoSpec s; iso8608_defaults(&s);
    s.length = 20000; s.dx = 0.1;
    char err[200];
    double want = sigma2_w2(256e-6, 0.011, 2.83);
    NEAR(sqrt(want), 0.0152257, 1e-4, 0);            /* the number quoted in vrsh-model(7) */
    for (unsigned long seed = 1; seed <= 4; seed++) {
        s.seed = seed;
        Road *r = iso8608_generate(&s, err, sizeof err);
        CHECK(r, "%s", err);
        if (!r) return;
        for (int t = 0; t < 2; t++) {
            double v = var_of(r->h[t], r->n);
            if (getenv("VERBOSE")) fprintf(stderr, "seed %lu track %d: variance ratio %.5f\n", seed, t, v / want);
            CHECK(fabs(v / want - 1) < 0.03, "seed %lu track %d: variance %.4g, closed form %.4g (ratio %.4f)",
                  seed, t, v, want, v / want);
        }
        road_free(r);
    }
}

TEST(power_is_not_one_over_pi)
{
    /* The defect of the most used open-source generator: about 1/pi of the
     * ISO power.  Check both the variance and the PSD level at n0 directly. */
    IsoSpec s; iso8608_defaults(&s);
    s.length = 10000; s.dx = 0.1; s.seed = 7; s.Gd0 = 1024e-6;
    char err[200];
    Road *r = iso8608_generate(&s, err, sizeof err);
    CHECK(r, "%s", err);
    if (!r) return;
    double v = 0.5 * (var_of(r->h[0], r->n) + var_of(r->h[1], r->n)), want = sigma2_w2(1024e-6, 0.011, 2.83);
    CHECK(v / want > 0.97 && v / want < 1.03, "variance ratio %.4f (1/pi would be %.4f)", v / want, 1 / M_PI);
    WelchSpec ws = { 2000, 0.5, WIN_HANN };
    double *n, *Gl, *Gr;
    size_t m = road_welch(r, &ws, &n, &Gl, &Gr, NULL, NULL, err, sizeof err);
    CHECK(m > 0, "%s", err);
    double nc[64], gc[64], g2[64];
    size_t nb = psd_bands(m, n, Gl, 0.08, 0.126, 3, nc, gc, 64);
    psd_bands(m, n, Gr, 0.08, 0.126, 3, nc, g2, 64);
    CHECK(nb == 1 && fabs(nc[0] - 0.1) < 1e-12, "one band at n0 (got %zu)", nb);
    double ratio = 0.5 * (gc[0] + g2[0]) / 1024e-6;
    CHECK(fabs(ratio - 1) < 0.1, "Gd(n0) / Gd0 = %.4f (1/pi would be %.4f)", ratio, 1 / M_PI);
    free(n); free(Gl); free(Gr);
    road_free(r);
}

TEST(psd_within_15pct_and_slope)
{
    /* Welch estimate of long profiles in third-octave bands: within 15% of
     * Gd0 (n/n0)^-2 over the band; the log-log fit gives w = 2 +- 0.1 */
    IsoSpec s; iso8608_defaults(&s);
    s.length = 20000; s.dx = 0.05;
    char err[200];
    for (unsigned long seed = 11; seed <= 12; seed++) {
        s.seed = seed;
        Road *r = iso8608_generate(&s, err, sizeof err);
        CHECK(r, "%s", err);
        if (!r) return;
        WelchSpec ws = { 8192, 0.5, WIN_HANN };          /* 409.6 m segments */
        double *n, *G[2];
        size_t m = road_welch(r, &ws, &n, &G[0], &G[1], NULL, NULL, err, sizeof err);
        CHECK(m > 0, "%s", err);
        /* bands clear of the band edge by the Hann main lobe (2 bins) and of
         * the first bins (mean removal) */
        double lo = 0.011 + 3.0 / (8192 * 0.05);
        for (int t = 0; t < 2; t++) {
            double nc[128], gc[128], worst = 0, wn = 0;
            size_t nb = psd_bands(m, n, G[t], lo, 2.83 - 3.0 / (8192 * 0.05), 3, nc, gc, 128);
            CHECK(nb >= 20, "only %zu bands", nb);
            for (size_t k = 0; k < nb; k++) {
                /* the target averaged over the same bins */
                double e0 = nc[k] / pow(2.0, 1.0 / 6), e1 = nc[k] * pow(2.0, 1.0 / 6), sum = 0;
                int c = 0;
                for (size_t j = 0; j < m; j++)
                    if (n[j] >= e0 && n[j] < e1) { sum += 256e-6 * pow(n[j] / 0.1, -2); c++; }
                double e = fabs(gc[k] / (sum / c) - 1);
                if (e > worst) { worst = e; wn = nc[k]; }
            }
            if (getenv("VERBOSE")) fprintf(stderr, "seed %lu track %d: worst PSD band error %.4f at %.4g\n", seed, t, worst, wn);
            CHECK(worst < 0.15, "seed %lu track %d: worst band error %.3f at %.4g cycle/m", seed, t, worst, wn);
            double g0, w;
            CHECK(psd_fit(nb, nc, gc, &g0, &w) == 0, "fit failed");
            if (getenv("VERBOSE")) fprintf(stderr, "seed %lu track %d: fitted w %.4f Gd0 %.4g\n", seed, t, w, g0);
            CHECK(fabs(w - 2.0) < 0.1, "seed %lu track %d: slope %.4f", seed, t, -w);
            CHECK(fabs(g0 / 256e-6 - 1) < 0.15, "seed %lu track %d: Gd0 %.4g", seed, t, g0);
        }
        free(n); free(G[0]); free(G[1]);
        road_free(r);
    }
}

TEST(waviness_other_than_2)
{
    IsoSpec s; iso8608_defaults(&s);
    s.length = 20000; s.dx = 0.1; s.w = 2.5; s.seed = 5;
    char err[200];
    Road *r = iso8608_generate(&s, err, sizeof err);
    CHECK(r, "%s", err);
    if (!r) return;
    RoadClass c;
    CHECK(road_classify(r, 0.011, 2.83, &c, err, sizeof err) == 0, "%s", err);
    CHECK(fabs(c.w - 2.5) < 0.1, "fitted w %.4f, want 2.5", c.w);
    double v = var_of(r->h[0], r->n), want = iso8608_variance(256e-6, 2.5, 0.011, 2.83);
    /* independent closed form for w = 2.5: Gd0 n0^2.5 (nmin^-1.5 - nmax^-1.5) / 1.5 */
    NEAR(want, 256e-6 * pow(0.1, 2.5) * (pow(0.011, -1.5) - pow(2.83, -1.5)) / 1.5, 1e-12, 0);
    CHECK(fabs(v / want - 1) < 0.05, "variance ratio %.4f", v / want);
    road_free(r);
}

TEST(classify_A_to_H)
{
    const char *cls[] = { "A", "B", "C", "D", "E", "F", "G", "H" };
    char err[200];
    for (int k = 0; k < 8; k++) {
        IsoSpec s; iso8608_defaults(&s);
        s.Gd0 = iso8608_class_Gd0(cls[k]);
        NEAR(s.Gd0, 16e-6 * pow(4, k), 1e-12, 0);
        s.length = 2000; s.seed = 100 + k;
        Road *r = iso8608_generate(&s, err, sizeof err);
        CHECK(r, "%s", err);
        if (!r) return;
        RoadClass c;
        CHECK(road_classify(r, 0.011, 2.83, &c, err, sizeof err) == 0, "%s", err);
        CHECK(strcmp(c.cls, cls[k]) == 0, "class %s classified as %s (Gd0 %.4g, w %.3f)", cls[k], c.cls, c.Gd0, c.w);
        CHECK(fabs(c.Gd0 / s.Gd0 - 1) < 0.2 && fabs(c.w - 2) < 0.15, "class %s: Gd0 %.4g w %.3f", cls[k], c.Gd0, c.w);
        for (int t = 0; t < 2; t++)
            CHECK(strcmp(c.cls_s[t], cls[k]) == 0, "class %s track %d: %s", cls[k], t, c.cls_s[t]);
        road_free(r);
    }
    /* class limits: geometric mean x/÷ 2 */
    CHECK(strcmp(iso8608_class_of(127e-6), "B") == 0 && strcmp(iso8608_class_of(129e-6), "C") == 0, "B/C limit");
    CHECK(strcmp(iso8608_class_of(1e-3), "D") == 0 && strcmp(iso8608_class_of(1), "H") == 0, "D, H");
}

/* band-averaged realised squared coherence against the band-averaged target */
static void check_coherence(int model, const char *name)
{
    IsoSpec s; iso8608_defaults(&s);
    s.length = 100000; s.dx = 0.1; s.tracks = model; s.seed = 21;
    char err[200];
    Road *r = iso8608_generate(&s, err, sizeof err);
    CHECK(r, "%s", err);
    if (!r) return;
    WelchSpec ws = { 2048, 0.5, WIN_HANN };
    double *n, *Gl, *Gr, *Cr, *Ci;
    size_t m = road_welch(r, &ws, &n, &Gl, &Gr, &Cr, &Ci, err, sizeof err);
    CHECK(m > 0, "%s", err);
    double *c2 = malloc(m * sizeof *c2), *tg = malloc(m * sizeof *tg);
    for (size_t k = 0; k < m; k++) {
        c2[k] = (Cr[k] * Cr[k] + Ci[k] * Ci[k]) / (Gl[k] * Gr[k]);
        tg[k] = iso8608_coherence2(&s, n[k]);
    }
    double nc[128], ce[128], ct[128], worst = 0, wn = 0, maxt = 0, mint = 1;
    size_t nb = psd_bands(m, n, c2, 4.0 / (2048 * 0.1), 2.83, 3, nc, ce, 128);
    psd_bands(m, n, tg, 4.0 / (2048 * 0.1), 2.83, 3, nc, ct, 128);
    for (size_t k = 0; k < nb; k++) {
        double e = fabs(ce[k] - ct[k]);
        if (e > worst) { worst = e; wn = nc[k]; }
        if (ct[k] > maxt) maxt = ct[k];
        if (ct[k] < mint) mint = ct[k];
    }
    if (getenv("VERBOSE")) fprintf(stderr, "%s: worst coherence error %.4f at %.4g cycle/m\n", name, worst, wn);
    CHECK(worst < 0.05, "%s: realised coherence off by %.3f at %.4g cycle/m", name, worst, wn);
    CHECK(maxt > 0.8 && mint < 0.05, "%s: target should span the range (%.3f .. %.3f)", name, mint, maxt);
    /* PSD of the mixed right track is still the ISO one */
    double v = var_of(r->h[1], r->n), want = sigma2_w2(256e-6, 0.011, 2.83);
    CHECK(fabs(v / want - 1) < 0.03, "%s: right variance ratio %.4f", name, v / want);
    /* road_coherence: per bin the same ratio; banded, the ratio of the
     * band-averaged spectra (not the average of the per-bin ratios) */
    double *cn, *cc;
    size_t mc = road_coherence(r, &ws, 0, &cn, &cc, err, sizeof err);
    CHECK(mc == m, "%s: road_coherence bins %zu, Welch %zu", name, mc, m);
    for (size_t k = 0; k < m && k < mc; k++) NEAR(cc[k], c2[k], 1e-12, 1e-14);
    free(cn); free(cc);
    size_t mb = road_coherence(r, &ws, 3, &cn, &cc, err, sizeof err);
    double bn[128], bl[128], br[128], bre[128], bim[128];
    size_t nb2 = psd_bands(m, n, Gl, n[0], 0.5 / r->dx, 3, bn, bl, 128);
    psd_bands(m, n, Gr, n[0], 0.5 / r->dx, 3, bn, br, 128);
    psd_bands(m, n, Cr, n[0], 0.5 / r->dx, 3, bn, bre, 128);
    psd_bands(m, n, Ci, n[0], 0.5 / r->dx, 3, bn, bim, 128);
    CHECK(mb == nb2 && mb > 10, "%s: banded coherence %zu bands, expected %zu", name, mb, nb2);
    for (size_t k = 0; k < mb && k < nb2; k++) {
        NEAR(cn[k], bn[k], 1e-15, 0);
        NEAR(cc[k], (bre[k] * bre[k] + bim[k] * bim[k]) / (bl[k] * br[k]), 1e-12, 1e-14);
    }
    free(cn); free(cc);
    free(c2); free(tg); free(n); free(Gl); free(Gr); free(Cr); free(Ci);
    road_free(r);
}

TEST(isotropic_model_formula)
{
    /* the closed form 2/Gamma(w/2) (a/2)^(w/2) K_{w/2}(a) against the defining
     * integral ratio, computed here by brute force quadrature (w = 2, 2.5) */
    double ws_[2] = { 2.0, 2.5 };
    for (int q = 0; q < 2; q++) {
        IsoSpec s; iso8608_defaults(&s);
        s.tracks = ISO_ISOTROPIC; s.w = ws_[q]; s.B = 2.2;
        for (double nn = 0.01; nn < 0.5; nn *= 2.3) {
            double a = 2 * M_PI * nn * s.B, num = 0, den = 0, du = 1e-3;
            for (double u = du / 2; u < 2000; u += du) {
                double f = pow(1 + u * u, -(s.w + 1) / 2);
                num += f * cos(a * u); den += f;
            }
            double g = num / den;
            NEAR(sqrt(iso8608_coherence2(&s, nn)), g, 0, 2e-3);
        }
    }
}

TEST(coherence_isotropic)
{
    check_coherence(ISO_ISOTROPIC, "isotropic");
}

TEST(coherence_ammon)
{
    IsoSpec s; iso8608_defaults(&s);
    s.tracks = ISO_AMMON;
    /* class C's published parameters Omega_p = 3.0 rad/m, p = 1.3, a = 1, w = 2 */
    NEAR(iso8608_coherence2(&s, 0.1), pow(1 + pow(2 * M_PI * 0.1 * 2.2 / 3.0, 2), -1.3), 1e-12, 0);
    strcpy(s.cls, "A");
    NEAR(iso8608_coherence2(&s, 0.3), pow(1 + pow(2 * M_PI * 0.3 * 2.2 / 8.5, 2), -3.5), 1e-12, 0);
    strcpy(s.cls, "F");   /* no published values: the generator refuses */
    char err[200];
    CHECK(iso8608_generate(&s, err, sizeof err) == NULL && strstr(err, "classes A-E"), "class F ammon: %s", err);
    s.am_Op = 1.0; s.am_p = 1.0;
    NEAR(iso8608_coherence2(&s, 0.1), 1 / (1 + pow(2 * M_PI * 0.1 * 2.2, 2)), 1e-12, 0);
    check_coherence(ISO_AMMON, "ammon");
}

TEST(identical_and_independent_tracks)
{
    IsoSpec s; iso8608_defaults(&s);
    s.tracks = ISO_IDENTICAL; s.length = 500;
    char err[200];
    Road *r = iso8608_generate(&s, err, sizeof err);
    CHECK(r && memcmp(r->h[0], r->h[1], r->n * sizeof(double)) == 0, "identical tracks differ");
    road_free(r);
    /* independent tracks: realised coherence near 0 (bias ~ 1/segments) */
    s.tracks = ISO_INDEPENDENT; s.length = 50000; s.dx = 0.1;
    r = iso8608_generate(&s, err, sizeof err);
    WelchSpec ws = { 2048, 0.5, WIN_HANN };
    double *n, *Gl, *Gr, *Cr, *Ci, mean = 0;
    size_t m = road_welch(r, &ws, &n, &Gl, &Gr, &Cr, &Ci, err, sizeof err), c = 0;
    for (size_t k = 4; k < m && n[k] < 2.83; k++, c++) mean += (Cr[k] * Cr[k] + Ci[k] * Ci[k]) / (Gl[k] * Gr[k]);
    CHECK(mean / c < 0.02, "independent tracks: mean coherence %.4f", mean / c);
    free(n); free(Gl); free(Gr); free(Cr); free(Ci);
    road_free(r);
}

TEST(sum_of_cosines_and_order_of_draws)
{
    /* The FFT result equals the defining sum with phases drawn in the
     * documented order (mt19937, left phases in increasing frequency, then
     * right), evaluated here term by term. */
    IsoSpec s; iso8608_defaults(&s);
    s.length = 300; s.dx = 0.05; s.seed = 42;
    char err[200];
    Road *r = iso8608_generate(&s, err, sizeof err);
    CHECK(r, "%s", err);
    if (!r) return;
    size_t n = r->n, N = iso8608_fft_size(n);
    CHECK(N >= n && N < n * 1.1, "fft size %zu for %zu", N, n);
    double dn = 1.0 / (N * s.dx);
    size_t i0 = (size_t)ceil(0.011 / dn - 1e-9), i1 = (size_t)floor(2.83 / dn + 1e-9), K = i1 - i0 + 1;
    double *phi = malloc(2 * K * sizeof *phi);
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 42);
    for (size_t k = 0; k < 2 * K; k++) phi[k] = 2 * M_PI * gsl_rng_uniform(g);
    gsl_rng_free(g);
    double worst = 0;
    for (size_t j = 500; j < n; j += 397) {        /* past the 20 m taper */
        double x = j * s.dx, hl = 0, hr = 0;
        for (size_t k = 0; k < K; k++) {
            double ni = (i0 + k) * dn, A = sqrt(2 * 256e-6 * pow(ni / 0.1, -2) * dn);
            hl += A * cos(2 * M_PI * ni * x + phi[k]);
            hr += A * cos(2 * M_PI * ni * x + phi[K + k]);
        }
        double e = fabs(hl - r->h[0][j]) + fabs(hr - r->h[1][j]);
        if (e > worst) worst = e;
    }
    CHECK(worst < 1e-12, "FFT vs direct sum: %.3g m", worst);
    /* taper: h(x) = sum * (1 - cos(pi x / 20)) / 2 on the first 20 m */
    {
        size_t j = 123;
        double x = j * s.dx, hl = 0;
        for (size_t k = 0; k < K; k++) {
            double ni = (i0 + k) * dn, A = sqrt(2 * 256e-6 * pow(ni / 0.1, -2) * dn);
            hl += A * cos(2 * M_PI * ni * x + phi[k]);
        }
        NEAR(r->h[0][j], hl * 0.5 * (1 - cos(M_PI * x / 20)), 0, 1e-12);
        CHECK(r->h[0][0] == 0 && r->h[1][0] == 0, "starts at 0");
    }
    free(phi);
    /* same seed, same road; another seed, another road */
    Road *r2 = iso8608_generate(&s, err, sizeof err);
    CHECK(memcmp(r->h[0], r2->h[0], n * sizeof(double)) == 0, "same seed gave a different road");
    road_free(r2);
    s.seed = 43;
    r2 = iso8608_generate(&s, err, sizeof err);
    CHECK(fabs(r->h[0][1000] - r2->h[0][1000]) > 1e-9, "seed 43 equals seed 42");
    road_free(r2);
    road_free(r);
}

TEST(errors)
{
    IsoSpec s; iso8608_defaults(&s);
    char err[200];
    s.dx = 0.2;    /* Nyquist 2.5 < 2.83 */
    CHECK(iso8608_generate(&s, err, sizeof err) == NULL && strstr(err, "Nyquist"), "band past Nyquist: %s", err);
    s.dx = 0.05; s.nmin = 0.5; s.nmax = 0.4;
    CHECK(iso8608_generate(&s, err, sizeof err) == NULL && strstr(err, "band"), "inverted band: %s", err);
    iso8608_defaults(&s); s.Gd0 = -1;
    CHECK(iso8608_generate(&s, err, sizeof err) == NULL && strstr(err, "Gd0"), "negative Gd0: %s", err);
    iso8608_defaults(&s); s.seed = 0;
    CHECK(iso8608_generate(&s, err, sizeof err) == NULL && strstr(err, "seed"), "seed 0: %s", err);
    /* taper 0 allowed: then h(0) = 0 only by the shift */
    iso8608_defaults(&s); s.taper = 0; s.length = 100;
    Road *r = iso8608_generate(&s, err, sizeof err);
    CHECK(r && r->h[0][0] == 0, "taper 0: %s", r ? "" : err);
    road_free(r);
}

TEST(road_10km)
{
    /* the 10 km road of the benchmark: its generation time is a figure of
     * `make bench` (bench/bench.lua), never an assertion here */
    IsoSpec s; iso8608_defaults(&s);
    s.length = 10000;
    char err[200];
    Road *r = iso8608_generate(&s, err, sizeof err);
    CHECK(r && r->n == 200001 && r->dx == 0.05, "10 km road: %s", r ? "" : err);
    road_free(r);
}

int main(void)
{
    RUN(variance_matches_closed_form);
    RUN(power_is_not_one_over_pi);
    RUN(psd_within_15pct_and_slope);
    RUN(waviness_other_than_2);
    RUN(classify_A_to_H);
    RUN(isotropic_model_formula);
    RUN(coherence_isotropic);
    RUN(coherence_ammon);
    RUN(identical_and_independent_tracks);
    RUN(sum_of_cosines_and_order_of_draws);
    RUN(errors);
    RUN(road_10km);
    return ctest_failed != 0;
}
