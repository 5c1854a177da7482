/* test_lanes.c — the lanes (lanes.h) against the one-run model: on random
 * states that reach every arm of the force laws (lift-off, bump stops,
 * friction rates in each branch of tanh, a NaN), four different vehicles of
 * one layout on four roads give model_rhs_road's values to the last bit, for
 * layouts with the padded and the general gather; so does one RK4 step;
 * and the layouts that can share lanes are the ones that compile alike. */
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
/* a signed value of random magnitude 10^[lo, hi] */
static double logrand(double lo, double hi)
{
    double m = pow(10.0, lo + (hi - lo) * urand());
    return urand() < 0.5 ? -m : m;
}

static Vehicle *paper(int variant, char *err, size_t errlen)
{
    Truck t;
    truck_default(&t);
    VehDesc *d = malloc(sizeof *d);
    truck_describe(&t, d);
    for (int i = 0; i < d->nlink; i++) {
        d->link[i].k *= 1.0 + 0.07 * variant;
        d->link[i].c *= 1.0 - 0.05 * variant;
        /* pairs stay pairs: left and right alike */
        if (variant == 1 && i / 2 == 1) { d->link[i].mu = NAN; d->link[i].friction = 0.0; }
        if (variant == 2 && !isnan(d->link[i].fd)) d->link[i].fd = 0.004 + 0.001 * (i / 2);
    }
    for (int b = 0; b < d->nbody; b++) d->body[b].mass *= 1.0 + 0.03 * variant;
    for (int i = 0; i < d->ntyre; i++) d->tyre[i].k *= 1.0 - 0.02 * variant;
    Vehicle *v = vehicle_new(d, err, errlen);
    free(d);
    return v;
}

/* a pitching beam on n tyres: more than four terms per DOF, the general gather */
static Vehicle *beam(int n, int variant, char *err, size_t errlen)
{
    VehDesc *d = malloc(sizeof *d);
    vehdesc_init(d);
    VehBody *b = &d->body[d->nbody++];
    snprintf(b->name, sizeof b->name, "body");
    b->mass = 9000 + 500 * variant; b->Iy = 4e4; b->Ix = NAN; b->x = 2.0 + 0.1 * variant;
    for (int i = 0; i < n; i++) {
        VehTyre *t = &d->tyre[d->ntyre++];
        vehdesc_tyre_default(t);
        snprintf(t->name, sizeof t->name, "t%d", i + 1);
        snprintf(t->body, sizeof t->body, "body");
        t->x = 1.3 * i; t->y = 0.0; t->k = 8e5 * (1.0 + 0.1 * variant); t->c = 2e3; t->track = 0;
        if (i == 1) t->footprint = 0.2;
    }
    Vehicle *v = vehicle_new(d, err, errlen);
    free(d);
    return v;
}

static Road *random_road(double amp, char *err, size_t errlen)
{
    size_t n = 2001;
    double *l = malloc(n * sizeof *l), *r = malloc(n * sizeof *r);
    for (size_t i = 0; i < n; i++) { l[i] = amp * (urand() - 0.5); r[i] = amp * (urand() - 0.5); }
    Road *road = road_new(n, 0.05, l, r, err, errlen);
    free(l); free(r);
    return road;
}

/* lanes against one run at a time on `trials` random states */
static void compare(Vehicle *const v[LANES], Road *const road[LANES], int trials)
{
    LaneModel lm;
    Model m[LANES];
    CHECK(lanemodel_init(&lm, v[0]) == 0, "out of memory");
    for (int l = 0; l < LANES; l++) {
        model_init(&m[l], v[l], road[l], 10.0 + 5.0 * l);
        lanemodel_set(&lm, l, &m[l]);
    }
    const int N = v[0]->nstate, n = v[0]->ndof, T = v[0]->ntyre, S = v[0]->nsusp;
    int bad = 0;
    static LaneRoad in, mid;
    for (int trial = 0; trial < trials && !bad; trial++) {
        vlane y[VEH_MAXSTATE], dy[VEH_MAXSTATE], FT[VEH_MAXTYRE], D[VEH_MAXLINK], out[VEH_MAXSTATE];
        double t[LANES], h[LANES];
        for (int l = 0; l < LANES; l++) { t[l] = 1.0 + 20.0 * urand(); h[l] = 1e-3 * (1 + l); }
        lanes_road(&lm, t, &in);
        for (int l = 0; l < LANES; l++) t[l] += 0.5e-3;
        lanes_road(&lm, t, &mid);
        for (int i = 0; i < N; i++)
            for (int l = 0; l < LANES; l++)
                y[i][l] = i < n ? logrand(-4, -1.3) : logrand(-4.5, 0.5);
        if (trial == 7) y[n][2] = NAN;               /* a NaN stays in its own lane */
        lanes_rhs(&lm, &in, y, dy, FT, D);
        lanes_rk4(&lm, h, y, dy, &mid, &in, out);
        for (int l = 0; l < LANES && !bad; l++) {
            ModelRoad r, rm;
            double ys[VEH_MAXSTATE], dys[VEH_MAXSTATE], FTs[VEH_MAXTYRE], Ds[VEH_MAXLINK];
            model_road(&m[l], t[l] - 0.5e-3, &r);
            model_road(&m[l], t[l], &rm);
            for (int k = 0; k < T; k++)
                if (memcmp(&r.r[k], &((double *)&in.r[k])[l], sizeof(double)) || r.rd[k] != in.rd[k][l]) bad = 1;
            CHECK(!bad, "lane %d: the road differs from model_road", l);
            for (int i = 0; i < N; i++) ys[i] = y[i][l];
            model_rhs_road(&m[l], &r, ys, dys, FTs, Ds);
            for (int i = 0; i < N; i++) if (memcmp(&dys[i], &((double *)&dy[i])[l], sizeof(double))) bad = 1;
            for (int k = 0; k < T; k++) if (memcmp(&FTs[k], &((double *)&FT[k])[l], sizeof(double))) bad = 1;
            for (int k = 0; k < S; k++) if (memcmp(&Ds[k], &((double *)&D[k])[l], sizeof(double))) bad = 1;
            CHECK(!bad, "trial %d lane %d: the right-hand side differs from model_rhs_road", trial, l);
            /* one RK4 step as sim.c's: the same stages, the same sums */
            double k2[VEH_MAXSTATE], k3[VEH_MAXSTATE], k4[VEH_MAXSTATE], yt[VEH_MAXSTATE];
            double hh = h[l], h2 = 0.5 * hh, h6 = hh / 6.0;
            for (int i = 0; i < N; i++) yt[i] = ys[i] + h2 * dys[i];
            model_rhs_road(&m[l], &rm, yt, k2, NULL, NULL);
            for (int i = 0; i < N; i++) yt[i] = ys[i] + h2 * k2[i];
            model_rhs_road(&m[l], &rm, yt, k3, NULL, NULL);
            for (int i = 0; i < N; i++) yt[i] = ys[i] + hh * k3[i];
            model_rhs_road(&m[l], &r, yt, k4, NULL, NULL);
            for (int i = 0; i < N && !bad; i++) {
                double o = ys[i] + h6 * (dys[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
                if (memcmp(&o, &((double *)&out[i])[l], sizeof o)) bad = 1;
            }
            CHECK(!bad, "trial %d lane %d: the RK4 step differs", trial, l);
        }
    }
    lanemodel_free(&lm);
}

TEST(paper_truck_variants_in_lanes_equal_one_run_bit_for_bit)
{
    char err[300];
    Vehicle *v[LANES];
    Road *r[LANES];
    for (int l = 0; l < LANES; l++) {
        v[l] = paper(l, err, sizeof err);
        r[l] = random_road(0.06, err, sizeof err);
        CHECK(v[l] && r[l], "%s", err);
        if (!v[l] || !r[l]) return;
    }
    CHECK(v[0]->gw == 3 || v[0]->gw == 4, "the paper truck uses the padded gather (gw %d)", v[0]->gw);
    for (int l = 1; l < LANES; l++) CHECK(lanes_compatible(v[0], v[l]), "variant %d shares the layout", l);
    compare(v, r, 400);
    for (int l = 0; l < LANES; l++) { vehicle_unref(v[l]); road_free(r[l]); }
}

TEST(general_gather_in_lanes_equals_one_run_bit_for_bit)
{
    char err[300];
    Vehicle *v[LANES];
    Road *r[LANES];
    for (int l = 0; l < LANES; l++) {
        v[l] = beam(6, l, err, sizeof err);
        r[l] = l == 3 ? NULL : random_road(0.03, err, sizeof err);   /* lane 3: a flat road */
        CHECK(v[l] && (r[l] || l == 3), "%s", err);
        if (!v[l]) return;
    }
    CHECK(v[0]->gw == 0, "six tyres on one body use the general gather (gw %d)", v[0]->gw);
    compare(v, r, 400);
    for (int l = 0; l < LANES; l++) { vehicle_unref(v[l]); road_free(r[l]); }
}

TEST(only_layouts_that_compile_alike_share_lanes)
{
    char err[300];
    Vehicle *p = paper(0, err, sizeof err), *q = paper(2, err, sizeof err);
    Vehicle *b6 = beam(6, 0, err, sizeof err), *b5 = beam(5, 0, err, sizeof err), *b6b = beam(6, 3, err, sizeof err);
    CHECK(p && q && b6 && b5 && b6b, "%s", err);
    if (!p || !q || !b6 || !b5 || !b6b) return;
    CHECK(lanes_compatible(p, q), "paper variants");
    CHECK(lanes_compatible(b6, b6b), "beams of 6 tyres with other numbers");
    CHECK(!lanes_compatible(p, b6), "paper truck and a beam");
    CHECK(!lanes_compatible(b6, b5), "6 and 5 tyres");
    vehicle_unref(p); vehicle_unref(q); vehicle_unref(b6); vehicle_unref(b5); vehicle_unref(b6b);
}

int main(void)
{
    RUN(paper_truck_variants_in_lanes_equal_one_run_bit_for_bit);
    RUN(general_gather_in_lanes_equals_one_run_bit_for_bit);
    RUN(only_layouts_that_compile_alike_share_lanes);
    return ctest_failed != 0;
}
