/* test_lanes_road.c — the road reads (model_road, model_road2, lanes_road,
 * lanes_road_lane) against a plain reference, road_eval's definition
 * written out with its size_t conversions and tyre_road's footprint mean:
 * every value equal to the last bit, for lanes that mix vehicles (a
 * mirrored one, whose first tyre of a pair is on the right track; one with
 * footprints), roads of other lengths and spacings, a flat road and an idle
 * lane, at times before the start (x <= 0), NaN and infinite times, on the
 * road and past its end; so does model_road2 at two times. */
#include "ctest.h"
#include "lanes.h"
#include "road.h"
#include "truck.h"
#include "vehicle.h"
#include <stdlib.h>
#include <string.h>

static unsigned long long rng = 88172645463325252ULL;
static double urand(void)          /* xorshift64: [0, 1) */
{
    rng ^= rng << 13; rng ^= rng >> 7; rng ^= rng << 17;
    return (double)(rng >> 11) * 0x1.0p-53;
}

/* road_eval as it reads in vrsh-model(7), ROAD INPUT */
static void ref_eval(const Road *r, int side, double x, double *h, double *dh)
{
    if (!(x > 0.0)) { *h = 0.0; *dh = 0.0; return; }
    double u = x * r->inv_dx;
    if (u >= (double)(r->n - 1)) { *h = r->h[side][r->n - 1]; *dh = 0.0; return; }
    size_t i = (size_t)u;
    double t = (u - (double)i) * r->dx;
    /* the piece's coefficients from the samples and second derivatives, as road.c computes them */
    const double *y = r->h[side] + i, *m = r->m[side] + i;
    double c0 = y[0], c1 = (y[1] - y[0]) * r->inv_dx - r->dx * (2.0 * m[0] + m[1]) * (1.0 / 6.0);
    double c2 = 0.5 * m[0], c3 = (m[1] - m[0]) * r->inv_dx * (1.0 / 6.0);
    *h = c0 + t * (c1 + t * (c2 + t * c3));
    *dh = c1 + t * (2.0 * c2 + t * 3.0 * c3);
}

/* the road under every tyre, tyre by tyre (a unit's tyres share its first's x) */
static void ref_road(const Model *m, double t, ModelRoad *in)
{
    const Vehicle *v = m->veh;
    double vt = m->v * t;
    for (int u = 0; u < v->ntunit; u++) {
        int k = v->tu[u].e;
        double x = vt - v->toff[k];
        for (int j = 0; j <= v->tu[u].pair; j++) {
            double h, dh, L = v->tL[k + j];
            if (!m->road) {
                h = dh = 0.0;
            } else if (L > 0.0) {
                double h1, h2, s;
                h = road_integral(m->road, v->ttrack[k + j], x - 0.5 * L, x + 0.5 * L) / L;
                ref_eval(m->road, v->ttrack[k + j], x + 0.5 * L, &h2, &s);
                ref_eval(m->road, v->ttrack[k + j], x - 0.5 * L, &h1, &s);
                dh = (h2 - h1) / L;
            } else {
                ref_eval(m->road, v->ttrack[k + j], x, &h, &dh);
            }
            in->r[k + j] = h;
            in->rd[k + j] = m->road ? m->v * dh : 0.0;
        }
    }
}

/* the paper truck; variant 1 mirrored (every y and track swapped), 2 with footprints */
static Vehicle *paper(int variant, char *err, size_t errlen)
{
    Truck t;
    truck_default(&t);
    VehDesc *d = malloc(sizeof *d);
    truck_describe(&t, d);
    for (int i = 0; i < d->ntyre; i++) {
        d->tyre[i].x += 0.01 * variant;
        if (variant == 1) { d->tyre[i].y = -d->tyre[i].y; d->tyre[i].track = 1 - d->tyre[i].track; }
        if (variant == 2) d->tyre[i].footprint = 0.05 + 0.02 * (i / 2);
    }
    if (variant == 1)
        for (int i = 0; i < d->nlink; i++) d->link[i].y = -d->link[i].y;
    Vehicle *v = vehicle_new(d, err, errlen);
    free(d);
    return v;
}

static Road *random_road(size_t n, double dx, char *err, size_t errlen)
{
    double *l = malloc(n * sizeof *l), *r = malloc(n * sizeof *r);
    for (size_t i = 0; i < n; i++) { l[i] = 0.05 * (urand() - 0.5); r[i] = 0.05 * (urand() - 0.5); }
    Road *road = road_new(n, dx, l, r, err, errlen);
    free(l); free(r);
    return road;
}

/* a random time: before the start, on the road, past the end; now and then NaN, inf, 0 */
static double rand_time(void)
{
    double u = urand();
    return u < 0.03 ? NAN : u < 0.05 ? INFINITY : u < 0.07 ? -INFINITY : u < 0.1 ? 0.0 : -0.5 + 12.0 * urand();
}

static int same(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* the lanes hold m[l] (NULL: idle); every read equals ref_road's */
static void check_lanes(const Vehicle *layout, const Model *const m[LANES], const char *what)
{
    LaneModel lm;
    CHECK(lanemodel_init(&lm, layout) == 0, "out of memory");
    for (int l = 0; l < LANES; l++) lanemodel_set(&lm, l, m[l]);
    static LaneRoad in, one;
    const int T = layout->ntyre;
    int bad = 0;
    for (int trial = 0; trial < 3000 && !bad; trial++) {
        double t[LANES];
        for (int l = 0; l < LANES; l++) {
            t[l] = rand_time();
        }
        memset(&in, 0x55, sizeof in);
        memset(&one, 0x55, sizeof one);
        lanes_road(&lm, t, &in);
        for (int l = 0; l < LANES; l++) lanes_road_lane(&lm, l, t[l], &one);
        for (int l = 0; l < LANES && !bad; l++) {
            ModelRoad ref, mr;
            if (m[l]) {
                ref_road(m[l], t[l], &ref);
                model_road(m[l], t[l], &mr);
            } else {
                for (int k = 0; k < T; k++) ref.r[k] = ref.rd[k] = mr.r[k] = mr.rd[k] = 0.0;
            }
            for (int k = 0; k < T && !bad; k++) {
                bad = !same(mr.r[k], ref.r[k]) || !same(mr.rd[k], ref.rd[k]);
                CHECK(!bad, "%s: model_road, lane %d tyre %d at t = %g: %.17g %.17g, expected %.17g %.17g", what, l,
                      k, t[l], mr.r[k], mr.rd[k], ref.r[k], ref.rd[k]);
                bad = !same(in.r[k][l], ref.r[k]) || !same(in.rd[k][l], ref.rd[k]);
                CHECK(!bad, "%s: lanes_road, lane %d tyre %d at t = %g: %.17g %.17g, expected %.17g %.17g", what, l,
                      k, t[l], in.r[k][l], in.rd[k][l], ref.r[k], ref.rd[k]);
                bad = !same(one.r[k][l], ref.r[k]) || !same(one.rd[k][l], ref.rd[k]);
                CHECK(!bad, "%s: lanes_road_lane, lane %d tyre %d at t = %g", what, l, k, t[l]);
            }
        }
    }
    lanemodel_free(&lm);
}

/* model_road2 at two times equals ref_road at each */
static void check_two(const Model *m, const char *what)
{
    int bad = 0;
    for (int trial = 0; trial < 3000 && !bad; trial++) {
        double ta = rand_time(), tb = urand() < 0.5 ? ta + 0.5e-3 : rand_time();
        ModelRoad a, b, ra, rb;
        memset(&a, 0x55, sizeof a);
        memset(&b, 0x55, sizeof b);
        model_road2(m, ta, tb, &a, &b);
        ref_road(m, ta, &ra);
        ref_road(m, tb, &rb);
        for (int k = 0; k < m->veh->ntyre && !bad; k++) {
            bad = !same(a.r[k], ra.r[k]) || !same(a.rd[k], ra.rd[k]) || !same(b.r[k], rb.r[k])
                  || !same(b.rd[k], rb.rd[k]);
            CHECK(!bad, "%s: model_road2, tyre %d at t = %g, %g", what, k, ta, tb);
        }
    }
}

TEST(road_reads_in_lanes_and_one_run_equal_the_reference_bit_for_bit)
{
    char err[300];
    Vehicle *v[3];
    for (int i = 0; i < 3; i++) {
        v[i] = paper(i, err, sizeof err);
        CHECK(v[i], "%s", err);
        if (!v[i]) return;
    }
    CHECK(v[0]->tplain && v[1]->tplain && !v[2]->tplain, "footprints: variant 2 only");
    CHECK(v[1]->ttrack[v[1]->tu[0].e] == 1, "the mirrored truck's first tyre is on the right track");
    for (int i = 1; i < 3; i++) CHECK(lanes_compatible(v[0], v[i]), "variant %d shares the layout", i);
    /* 100 m at 0.05, 30 m at 0.1, 2 samples (one piece), 61 m at 0.031 */
    Road *r[4] = { random_road(2001, 0.05, err, sizeof err), random_road(301, 0.1, err, sizeof err),
                   random_road(2, 0.05, err, sizeof err), random_road(1968, 0.031, err, sizeof err) };
    for (int i = 0; i < 4; i++) CHECK(r[i], "%s", err);
    if (!r[0] || !r[1] || !r[2] || !r[3]) return;
    Model m[8];
    model_init(&m[0], v[0], r[0], 10.0);
    model_init(&m[1], v[1], r[1], 17.3);
    model_init(&m[2], v[0], NULL, 25.0);
    model_init(&m[3], v[2], r[3], 12.5);
    model_init(&m[4], v[1], r[2], 0.7);
    model_init(&m[5], v[0], r[3], 31.0);
    model_init(&m[6], v[2], r[0], 8.0);
    model_init(&m[7], v[1], r[0], 22.2);
    const Model *a[LANES] = { &m[0], &m[1], &m[2], NULL };           /* road, mirrored, flat, idle */
    const Model *b[LANES] = { &m[3], &m[4], &m[5], &m[7] };          /* a footprint lane, a one-piece road */
    const Model *c[LANES] = { &m[0], &m[5], &m[7], &m[1] };          /* every lane in vectors */
    const Model *d[LANES] = { &m[6], NULL, &m[3], &m[2] };           /* footprints, idle, flat */
    check_lanes(v[0], a, "road, mirrored, flat, idle");
    check_lanes(v[0], b, "footprints, one piece");
    check_lanes(v[0], c, "all in vectors");
    check_lanes(v[0], d, "no lane in vectors");
    for (int i = 0; i < 8; i++) {
        char what[40];
        snprintf(what, sizeof what, "run %d", i);
        check_two(&m[i], what);
    }
    for (int i = 0; i < 3; i++) vehicle_unref(v[i]);
    for (int i = 0; i < 4; i++) road_free(r[i]);
}

int main(void)
{
    RUN(road_reads_in_lanes_and_one_run_equal_the_reference_bit_for_bit);
    return ctest_failed != 0;
}
