/* test_road.c — the sampled road and its natural cubic spline (vrsh-model(7), ROAD INPUT). */
#include "ctest.h"
#include "road.h"
#include <stdlib.h>
#include <string.h>

TEST(spline_reproduces_samples)
{
    enum { N = 201 };
    double y[N]; char err[128];
    for (int i = 0; i < N; i++) y[i] = 0.01 * sin(0.37 * i) + 0.002 * i;
    Road *r = road_new(N, 0.05, y, NULL, err, sizeof err);
    CHECK(r != NULL, "road_new failed: %s", err);
    if (!r) return;
    double h, dh;
    for (int i = 0; i < N; i++) {
        road_eval(r, ROAD_LEFT, i * 0.05, &h, &dh);
        if (i == 0) NEAR(h, 0.0, 0, 1e-15);
        else NEAR(h, y[i] - y[0], 0, 1e-12);
    }
    road_free(r);
}

TEST(spline_slope_of_sine)
{
    /* a sampled sine, 2 m wavelength at 0.05 m: the spline slope at the
     * middle of intervals is within 0.1% of the exact derivative's amplitude */
    enum { N = 4001 };
    double dx = 0.05, k = 2 * M_PI / 2.0, y[N];
    char err[128];
    for (int i = 0; i < N; i++) y[i] = sin(k * i * dx);
    Road *r = road_new(N, dx, y, y, err, sizeof err);
    CHECK(r != NULL, "road_new failed: %s", err);
    if (!r) return;
    double worst = 0;
    for (double x = 20.0; x < 180.0; x += 0.0137) {
        double h, dh;
        road_eval(r, ROAD_RIGHT, x, &h, &dh);
        double e = fabs(dh - k * cos(k * x)) / k;
        if (e > worst) worst = e;
    }
    CHECK(worst < 1e-3, "worst slope error %.3g of amplitude", worst);
    road_free(r);
}

TEST(outside_the_samples)
{
    double y[3] = { 1.0, 1.5, 2.0 }, h, dh;
    char err[128];
    Road *r = road_new(3, 1.0, y, NULL, err, sizeof err);
    road_eval(r, ROAD_LEFT, -3.0, &h, &dh);
    CHECK(h == 0.0 && dh == 0.0, "before the road: %g %g", h, dh);
    road_eval(r, ROAD_LEFT, 10.0, &h, &dh);
    CHECK(h == 1.0 && dh == 0.0, "past the road: %g %g", h, dh);
    road_free(r);
    CHECK(road_new(1, 1.0, y, NULL, err, sizeof err) == NULL, "n = 1 accepted");
    CHECK(road_new(3, -1.0, y, NULL, err, sizeof err) == NULL, "dx < 0 accepted");
}

TEST(spline_is_natural_and_c2)
{
    /* interior knots: value, slope and curvature continuous; ends: S'' = 0 */
    enum { N = 50 };
    double y[N], dx = 0.3;
    char err[128];
    for (int i = 0; i < N; i++) y[i] = cos(0.7 * i) + 0.1 * i * i * dx;
    Road *r = road_new(N, dx, y, NULL, err, sizeof err);
    double e = 1e-10;
    for (int i = 1; i < N - 1; i++) {
        double hl, sl, hr, sr, h2, s2;
        road_eval(r, ROAD_LEFT, i * dx - e, &hl, &sl);
        road_eval(r, ROAD_LEFT, i * dx + e, &hr, &sr);
        NEAR(hl, hr, 0, 1e-6);
        NEAR(sl, sr, 0, 1e-5);
        /* curvature from one-sided second-order differences of the slope
         * (exact for the quadratic slope of a cubic piece) */
        double d = 1e-3, x = i * dx, s0, s1, s2l, s1r, s2r, s0r;
        road_eval(r, ROAD_LEFT, x - 1e-12, &h2, &s0);
        road_eval(r, ROAD_LEFT, x - d, &h2, &s1);
        road_eval(r, ROAD_LEFT, x - 2 * d, &h2, &s2l);
        road_eval(r, ROAD_LEFT, x, &h2, &s0r);
        road_eval(r, ROAD_LEFT, x + d, &h2, &s1r);
        road_eval(r, ROAD_LEFT, x + 2 * d, &h2, &s2r);
        double cl = (3 * s0 - 4 * s1 + s2l) / (2 * d), cr = (-3 * s0r + 4 * s1r - s2r) / (2 * d);
        NEAR(cl, cr, 1e-5, 1e-6);
        (void)s2;
    }
    CHECK(r->m[0][0] == 0 && r->m[0][N - 1] == 0, "natural ends");
    /* interior equations of the natural spline hold to rounding */
    for (int i = 1; i < N - 1; i++)
        NEAR(r->m[0][i - 1] + 4 * r->m[0][i] + r->m[0][i + 1],
             6 * (r->h[0][i + 1] - 2 * r->h[0][i] + r->h[0][i - 1]) / (dx * dx), 1e-10, 1e-10);
    road_free(r);
}

TEST(resampling_and_xy)
{
    char err[128];
    size_t bad;
    double x[4] = { 5, 6, 7, 8 }, h[4] = { 1, 2, 4, 8 };
    Road *r = road_from_xy(4, x, h, NULL, &bad, err, sizeof err);
    CHECK(r && r->n == 4 && r->dx == 1 && r->h[1][3] == 7, "uniform x: %s", r ? "" : err);
    road_free(r);
    double xb[4] = { 0, 1, 1, 2 };
    CHECK(!road_from_xy(4, xb, h, NULL, &bad, err, sizeof err) && bad == 2 && strstr(err, "increasing"), "x repeated: %s", err);
    /* non-uniform: median spacing 0.5, linear interpolation onto 0, 0.5, ... */
    double xn[5] = { 0, 0.5, 1.0, 2.0, 2.5 }, hn[5] = { 0, 1, 2, 4, 5 };
    r = road_from_xy(5, xn, hn, NULL, &bad, err, sizeof err);
    CHECK(r && r->n == 6 && r->dx == 0.5, "resampled n %zu dx %g", r ? r->n : 0, r ? r->dx : 0);
    if (r) NEAR(r->h[0][3], 3.0, 1e-12, 0);
    road_free(r);
}

TEST(slice_add_bump)
{
    char err[128];
    double y[101];
    for (int i = 0; i <= 100; i++) y[i] = 0.001 * i + 0.01 * sin(0.3 * i);
    Road *a = road_new(101, 0.1, y, NULL, err, sizeof err);
    Road *s = road_slice(a, 20, 60, err, sizeof err);
    CHECK(s && s->n == 41 && s->h[0][0] == 0, "slice");
    if (s) NEAR(s->h[0][10], a->h[0][30] - a->h[0][20], 1e-15, 1e-15);
    road_free(s);
    /* same grid: sample-wise sum; the longer road's length */
    Road *f = road_flat(4.0, 0.1, err, sizeof err);
    Road *b = road_bump(0.05, 1.0, 2.0, 2, BUMP_COSINE, 0.1, 4.0, err, sizeof err);
    CHECK(b != NULL, "%s", err);
    Road *c = road_add(a, b, err, sizeof err);
    CHECK(c && c->n == 101 && c->dx == 0.1, "sum grid");
    if (c) {
        NEAR(c->h[1][25], a->h[1][25] + 0.05 * 0.5 * (1 - cos(2 * M_PI * 0.5)), 1e-12, 1e-15);   /* bump top at 2.5 m */
        NEAR(c->h[0][25], a->h[0][25], 0, 1e-15);   /* left untouched */
        NEAR(c->h[1][80], a->h[1][80], 0, 1e-15);   /* past the short road: + its last height 0 */
    }
    road_free(c);
    /* different dx: the finer grid, the coarser road evaluated by its spline */
    Road *fine = road_flat(3.0, 0.05, err, sizeof err);
    c = road_add(a, fine, err, sizeof err);
    CHECK(c && c->dx == 0.05 && c->n == 201, "mixed dx: n %zu", c ? c->n : 0);
    if (c) {
        double h, dh;
        road_eval(a, 0, 0.05 * 33, &h, &dh);
        NEAR(c->h[0][33], h, 1e-12, 1e-15);
        NEAR(c->h[0][40], a->h[0][20], 1e-12, 1e-15);
    }
    road_free(c); road_free(fine); road_free(f); road_free(b);
    /* shapes */
    Road *st = road_bump(-0.03, 0.5, 1.0, 3, BUMP_STEP, 0.1, 3.0, err, sizeof err);
    CHECK(st && st->h[0][9] == 0 && st->h[0][10] == -0.03 && st->h[1][14] == -0.03 && st->h[0][15] == 0, "pothole");
    road_free(st);
    Road *rp = road_bump(0.1, 1.0, 1.0, 1, BUMP_RAMP, 0.1, 3.0, err, sizeof err);
    CHECK(rp && fabs(rp->h[0][15] - 0.05) < 1e-12 && rp->h[0][30] == 0.1 && rp->h[1][30] == 0, "ramp");
    road_free(rp);
    CHECK(!road_bump(0.1, 0.05, 1.0, 1, BUMP_COSINE, 0.1, 3.0, err, sizeof err) && strstr(err, "length"), "short bump: %s", err);
    CHECK(!road_bump(0.1, 1, 0, 1, BUMP_STEP, 0.1, 3.0, err, sizeof err) && strstr(err, "at"), "step at 0: %s", err);
    road_free(a);
}

int main(void)
{
    RUN(spline_reproduces_samples);
    RUN(spline_slope_of_sine);
    RUN(outside_the_samples);
    RUN(spline_is_natural_and_c2);
    RUN(resampling_and_xy);
    RUN(slice_add_bump);
    return ctest_failed != 0;
}
