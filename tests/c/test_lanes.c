/* test_lanes.c — the lanes (lanes.h) against the one-run model: on random
 * states that reach every arm of the force laws (lift-off, bump stops,
 * friction rates in each branch of tanh, a NaN), four different vehicles of
 * one layout on four roads give model_rhs_road's values to the last bit, for
 * layouts with the padded and the general gather and for one with single
 * links and tyres among its pairs (D's rows past nlink left alone); so
 * does one RK4 step, and its blow-up mask is sim_blown's, lane by lane, for
 * each coordinate at the limit, past it, infinite or NaN (and sim_blown's
 * at every length and position);
 * and the layouts that can share lanes are the ones that compile alike.
 * The pool (sim_pool.h): a mixed batch -- two layouts, parameter variants,
 * speeds, roads, flat runs, samples off the step grid, records, comfort
 * points, an initial state, an adaptive method, a bad option -- gives
 * every job sim_run's result and status to the last bit, on 1 and 2
 * workers, with and without lanes; a failure reports the lowest failing
 * job, as a serial run would. */
#include "ctest.h"
#include "lanes.h"
#include "road.h"
#include "batch.h"
#include "sim_pool.h"
#include "sim_run.h"
#include "truck.h"
#include "vehicle.h"
#include <float.h>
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

/* the paper truck's description with variant's numbers */
static void paper_desc(int variant, VehDesc *d)
{
    Truck t;
    truck_default(&t);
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
    /* variant 4: the same rows, but the tandem's two axles counted as one
     * (4 axles): it shares the lanes, not the lanes' statistics plan */
    if (variant == 4)
        for (int i = 0; i < d->ntyre; i++) d->tyre[i].axle = i / 2 < 2 ? i / 2 + 1 : i / 2;
}

static Vehicle *paper(int variant, char *err, size_t errlen)
{
    VehDesc *d = malloc(sizeof *d);
    paper_desc(variant, d);
    Vehicle *v = vehicle_new(d, err, errlen);
    free(d);
    return v;
}

/* the paper truck with single elements among its pairs (lanes.c's units
 * of one element, and its code for a mix): a central link without a stop
 * before the suspension's (so that D's rows are not in link order), one
 * with a stop after them, both with friction in variants 0 and 2 only, and
 * a central tyre on the drive bogie (not every tyre unit a pair) */
static Vehicle *paper_singles(int variant, char *err, size_t errlen)
{
    VehDesc *d = malloc(sizeof *d);
    paper_desc(variant, d);
    memmove(&d->link[1], &d->link[0], (size_t)d->nlink * sizeof d->link[0]);
    d->nlink++;
    VehLink *a = &d->link[0], *b = &d->link[d->nlink++];
    vehdesc_link_default(a);
    snprintf(a->name, sizeof a->name, "c1");
    snprintf(a->upper, sizeof a->upper, "trailer");
    snprintf(a->lower, sizeof a->lower, "tractor");
    a->x = d->link[d->nlink - 2].x + 0.4; a->y = 0.0; a->k = 1e5 * (1.0 + 0.1 * variant); a->c = 2e3;
    vehdesc_link_default(b);
    snprintf(b->name, sizeof b->name, "c2");
    snprintf(b->upper, sizeof b->upper, "tractor");
    snprintf(b->lower, sizeof b->lower, "axle1");
    b->x = 0.0; b->y = 0.0; b->k = 5e4; b->c = 1e3 * (1.0 + 0.1 * variant); b->fd = 0.003; b->kbs = 2e6;
    if (variant % 2 == 0) a->friction = b->friction = 400.0 + 50.0 * variant;
    VehTyre *t = &d->tyre[d->ntyre++];
    vehdesc_tyre_default(t);
    snprintf(t->name, sizeof t->name, "2C");
    snprintf(t->body, sizeof t->body, "bogie2");
    t->x = d->tyre[2].x + 0.3; t->y = 0.0; t->track = 0; t->k = 3e5 * (1.0 - 0.05 * variant); t->c = 1e3;
    t->axle = 2;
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
        if (i == 1 && variant == 1) t->footprint = 0.2;   /* one lane reads its road by model_road */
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

/* lm's lanes: vehicle v[l] on road[l] at speed v0 + dv l, the models in m; 0 when out of memory */
static int lanes_of(LaneModel *lm, Model m[LANES], Vehicle *const v[LANES], Road *const road[LANES], double v0,
                    double dv)
{
    CHECK(lanemodel_init(lm, v[0]) == 0, "out of memory");
    if (!lm->mem) return -1;
    for (int l = 0; l < LANES; l++) {
        model_init(&m[l], v[l], road[l], v0 + dv * l);
        lanemodel_set(lm, l, &m[l]);
    }
    return 0;
}

/* lanes against one run at a time on `trials` random states */
static void compare(Vehicle *const v[LANES], Road *const road[LANES], int trials)
{
    LaneModel lm;
    Model m[LANES];
    if (lanes_of(&lm, m, v, road, 10.0, 5.0) != 0) return;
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
        /* D's rows past nlink are the caller's (lanes.h: D holds nlink rows) */
        for (int k = v[0]->nlink; k < VEH_MAXLINK; k++) for (int l = 0; l < LANES; l++) D[k][l] = -7.0;
        lanes_rhs(&lm, &in, y, dy, FT, D);
        for (int k = v[0]->nlink; k < VEH_MAXLINK; k++)
            for (int l = 0; l < LANES; l++) if (D[k][l] != -7.0) bad = 1;
        CHECK(!bad, "trial %d: lanes_rhs wrote D past its nlink rows", trial);
        int blown = lanes_rk4(&lm, h, y, dy, &mid, &in, out);
        CHECK(blown == sim_blown((const double *)out, (size_t)N * LANES),
              "trial %d: lanes_rk4's blow-up mask %d, sim_blown's %d", trial, blown,
              sim_blown((const double *)out, (size_t)N * LANES));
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

/* four vehicles, variants 0 .. 3 of make, on four random roads of
 * amplitude amp (flat: lane 3's road flat, NULL); 0 when one is missing */
typedef Vehicle *(*MakeVehicle)(int variant, char *err, size_t errlen);
static int four(MakeVehicle make, double amp, int flat, Vehicle *v[LANES], Road *r[LANES])
{
    char err[300];
    int ok = 1;
    for (int l = 0; l < LANES; l++) {
        v[l] = make(l, err, sizeof err);
        r[l] = flat && l == 3 ? NULL : random_road(amp, err, sizeof err);
        CHECK(v[l] && (r[l] || (flat && l == 3)), "%s", err);
        ok &= v[l] && (r[l] || (flat && l == 3));
    }
    for (int l = 1; l < LANES && ok; l++) CHECK(lanes_compatible(v[0], v[l]), "variant %d shares the layout", l);
    return ok;
}

static void free_four(Vehicle *v[LANES], Road *r[LANES])
{
    for (int l = 0; l < LANES; l++) { vehicle_unref(v[l]); road_free(r[l]); }
}

static Vehicle *beam6(int variant, char *err, size_t errlen) { return beam(6, variant, err, errlen); }

TEST(paper_truck_variants_in_lanes_equal_one_run_bit_for_bit)
{
    Vehicle *v[LANES];
    Road *r[LANES];
    if (four(paper, 0.06, 0, v, r)) {
        CHECK(v[0]->gw == 3 || v[0]->gw == 4, "the paper truck uses the padded gather (gw %d)", v[0]->gw);
        compare(v, r, 400);
    }
    free_four(v, r);
}

TEST(general_gather_in_lanes_equals_one_run_bit_for_bit)
{
    Vehicle *v[LANES];
    Road *r[LANES];
    if (four(beam6, 0.03, 1, v, r)) {   /* lane 3: a flat road */
        CHECK(v[0]->gw == 0, "six tyres on one body use the general gather (gw %d)", v[0]->gw);
        compare(v, r, 400);
    }
    free_four(v, r);
}

TEST(single_links_and_tyres_in_lanes_equal_one_run_bit_for_bit)
{
    Vehicle *v[LANES];
    Road *r[LANES];
    if (!four(paper_singles, 0.06, 0, v, r)) { free_four(v, r); return; }
    /* what the vehicle is for: units of one element among the pairs, and
     * suspension links whose D rows are not their link numbers */
    int lsingle = 0, tsingle = 0, tpair = 0;
    for (int k = 0; k < v[0]->nlunit; k++) lsingle += !v[0]->lu[k].pair;
    for (int k = 0; k < v[0]->ntunit; k++) { tsingle += !v[0]->tu[k].pair; tpair += v[0]->tu[k].pair; }
    CHECK(lsingle == 2 && tsingle == 1 && tpair == 5, "units of one element: %d links, %d tyres", lsingle, tsingle);
    CHECK(v[0]->nsusp == 7 && v[0]->susp_link[0] == 1 && v[0]->susp_link[6] == 9,
          "suspension links %d, the first %d", v[0]->nsusp, v[0]->susp_link[0]);
    compare(v, r, 400);
    free_four(v, r);
}

/* model_rhs_road_il (sim.c's one-run loop) against model_rhs_road: the
 * same derivative, tyre forces and compressions to the bit, for random
 * states (tyres off the road and links past their stops among them) of
 * every layout the builders make: pairs of pairs and tyre groups, single
 * links and tyres, the padded and the general gather, fewer than four DOFs
 * (no DOF groups), footprints; interleave and back is the identity */
TEST(interleaved_rhs_equals_plain_bit_for_bit)
{
    char err[300];
    Road *road = random_road(0.05, err, sizeof err);
    CHECK(road, "%s", err);
    int checked = 0, bad = 0, ngrp = 0, nogrp = 0, ntg = 0;
    for (int k = 0; k < 17 && !bad; k++) {
        Vehicle *v = k < 5 ? paper(k, err, sizeof err) : k < 9 ? paper_singles(k - 5, err, sizeof err)
                   : beam(3 + (k - 9) / 2, (k - 9) % 2, err, sizeof err);
        CHECK(v, "vehicle %d: %s", k, err);
        if (!v) continue;
        ngrp += v->ndgrp > 0;
        nogrp += v->ndgrp == 0;
        ntg += v->ntgrp > 0;
        Model m;
        model_init(&m, v, k % 3 ? road : NULL, 12.0 + k);
        for (int trial = 0; trial < 200 && !bad; trial++) {
            ModelRoad in;
            model_road(&m, 0.37 * trial, &in);
            double y[VEH_MAXSTATE], yi[VEH_MAXSTATE], yb[VEH_MAXSTATE], dy[VEH_MAXSTATE], dyi[VEH_MAXSTATE];
            double dyb[VEH_MAXSTATE], FT[VEH_MAXTYRE], FTi[VEH_MAXTYRE], D[VEH_MAXLINK], Di[VEH_MAXLINK];
            double amp = trial % 4 == 0 ? 0.2 : 0.02;
            for (int i = 0; i < v->nstate; i++) y[i] = amp * (2.0 * urand() - 1.0) * (i >= v->ndof ? 30.0 : 1.0);
            model_interleave(v, y, yi);
            model_deinterleave(v, yi, yb);
            const int out = trial % 2;   /* with FT and D, and without */
            model_rhs_road(&m, &in, y, dy, out ? FT : NULL, out ? D : NULL);
            model_rhs_road_il(&m, &in, yi, dyi, out ? FTi : NULL, out ? Di : NULL);
            model_deinterleave(v, dyi, dyb);
            bad = memcmp(y, yb, (size_t)v->nstate * sizeof y[0]) != 0;
            CHECK(!bad, "vehicle %d: interleave and back changes the state", k);
            bad = memcmp(dy, dyb, (size_t)v->nstate * sizeof dy[0]) != 0
                  || (out && (memcmp(FT, FTi, (size_t)v->ntyre * sizeof FT[0])
                              || memcmp(D, Di, (size_t)v->nsusp * sizeof D[0])));
            CHECK(!bad, "vehicle %d (%d DOFs), trial %d: the interleaved right-hand side differs", k, v->ndof, trial);
            checked++;
        }
        vehicle_unref(v);
    }
    CHECK(checked == 17 * 200 && ngrp > 0 && nogrp > 0 && ntg > 0,
          "%d states; layouts with DOF groups %d, without %d, with tyre groups %d", checked, ngrp, nogrp, ntg);
    road_free(road);
}

/* lanes_rk4's blow-up mask, lane by lane and coordinate by coordinate: with
 * h = 0 the new state is the old one to the bit (y + 0 x), so a coordinate
 * of one lane can be put at the limit (SIM_BLOWUP itself is within), just
 * past it, at +-inf or NaN; the mask must be that lane's bit or none, and
 * sim_blown of the new state must agree */
static void blow_up_masks(Vehicle *const v[LANES], Road *const road[LANES])
{
    LaneModel lm;
    Model m[LANES];
    if (lanes_of(&lm, m, v, road, 12.0, 3.0) != 0) return;
    const int N = v[0]->nstate, n = v[0]->ndof;
    const double B = SIM_BLOWUP, past = nextafter(SIM_BLOWUP, INFINITY);
    const double val[] = { B, -B, past, -past, INFINITY, -INFINITY, NAN };
    const int over[] = { 0, 0, 1, 1, 1, 1, 1 };
    static LaneRoad in;
    double t[LANES], h[LANES] = { 0 };
    for (int l = 0; l < LANES; l++) t[l] = 2.0 + l;
    lanes_road(&lm, t, &in);
    vlane y0[VEH_MAXSTATE];
    for (int i = 0; i < N; i++)
        for (int l = 0; l < LANES; l++) y0[i][l] = i < n ? logrand(-4, -2) : logrand(-3, -1);
    int fails = 0;
    for (int i = 0; i < N; i++)
        for (int l = 0; l < LANES; l++)
            for (int k = 0; k < (int)(sizeof val / sizeof val[0]); k++) {
                vlane y[VEH_MAXSTATE], k1[VEH_MAXSTATE], out[VEH_MAXSTATE];
                memcpy(y, y0, sizeof y);
                y[i][l] = val[k];
                lanes_rhs(&lm, &in, y, k1, NULL, NULL);
                int got = lanes_rk4(&lm, h, y, k1, &in, &in, out), want = over[k] << l;
                int sb = sim_blown((const double *)out, (size_t)N * LANES);
                if ((got != want || sb != want) && fails++ < 3)
                    CHECK(0, "coordinate %d of lane %d at %g: mask %d, sim_blown %d, expected %d", i, l, val[k],
                          got, sb, want);
            }
    CHECK(!fails, "%d masks wrong", fails);
    lanemodel_free(&lm);
}

TEST(blow_up_mask_lane_by_lane_at_every_coordinate)
{
    Vehicle *v[LANES];
    Road *r[LANES];
    if (four(paper, 0.03, 0, v, r)) blow_up_masks(v, r);    /* the padded gather */
    free_four(v, r);
    if (four(beam6, 0.03, 1, v, r)) blow_up_masks(v, r);    /* the general one */
    free_four(v, r);
}

/* sim_blown itself, at every length to 40 and every position: the
 * position mod 4's bit, or none */
TEST(sim_blown_at_every_length_and_position)
{
    const double B = SIM_BLOWUP, past = nextafter(SIM_BLOWUP, INFINITY);
    const double val[] = { B, -B, past, -past, INFINITY, -INFINITY, NAN };
    const int over[] = { 0, 0, 1, 1, 1, 1, 1 };
    double y[40];
    int fails = 0;
    for (int n = 1; n <= 40; n++)
        for (int i = 0; i < n; i++)
            for (int k = 0; k < (int)(sizeof val / sizeof val[0]); k++) {
                for (int j = 0; j < n; j++) y[j] = 0.5 * B * (j % 2 ? -1.0 : 1.0);
                y[i] = val[k];
                int got = sim_blown(y, (size_t)n), want = over[k] << (i & 3);
                if (got != want && fails++ < 3) CHECK(0, "n %d, y[%d] = %g: %d, expected %d", n, i, val[k], got, want);
            }
    CHECK(!fails, "%d masks wrong", fails);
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


static int same_result(const SimResult *a, const SimResult *b)
{
    if (a->nwheel != b->nwheel || a->naxle != b->naxle || a->nsusp != b->nsusp || a->samples != b->samples
        || a->steps != b->steps || a->nrhs != b->nrhs || a->npoint != b->npoint || a->rec.n != b->rec.n
        || a->rec.ncol != b->rec.ncol)
        return 0;
    if (memcmp(a->wheel, b->wheel, (size_t)(a->nwheel + a->naxle) * sizeof(ForceStats))
        || memcmp(a->susp, b->susp, (size_t)a->nsusp * sizeof(SuspStats))
        || memcmp(a->pstat, b->pstat, (size_t)a->npoint * sizeof(PointStats)))
        return 0;
    for (size_t r = 0; r < a->rec.n; r++)
        for (int c = 0; c < a->rec.ncol; c++) {
            double x = sim_record_get(&a->rec, r, c), y = sim_record_get(&b->rec, r, c);
            if (memcmp(&x, &y, sizeof x)) return 0;
        }
    return 1;
}

enum { NJOB = 23 };

/* what a sample callback saw: its calls, the sums of the first tyre's
 * force and of the state's first coordinate, and the calls whose y was
 * other than asked (NULL when the job said it reads none, else given) */
typedef struct HookAcc {
    int want_y;
    long calls, wrong_y;
    double sF, sy;
} HookAcc;
static void hook(void *ctx, double t, const double *FT, const double *D, const double *y)
{
    (void)t; (void)D;
    HookAcc *a = ctx;
    a->calls++;
    a->sF += FT[0];
    if ((y != NULL) != a->want_y) a->wrong_y++;
    if (y) a->sy += y[0];
}

static void mixed_jobs(SimJob *job, Vehicle **veh, Road **road, double *y0, HookAcc *acc)
{
    for (int i = 0; i < NJOB; i++) {
        SimJob *j = &job[i];
        memset(j, 0, sizeof *j);
        j->veh = veh[i % 5];
        j->road = road[i % 3];
        sim_options_default(&j->opts);
        j->opts.speed = 8.0 + 0.9 * i;
        j->opts.record = i % 4 == 0;
        if (i % 6 == 1) j->opts.out_dt = 2.5e-3;             /* samples between the steps */
        if (i % 7 == 2) { j->opts.npoint = 1; snprintf(j->opts.point[0].name, VEH_NAMELEN, "seat");
                          j->opts.point[0].x = NAN; j->opts.point[0].y = 0.3; }
        if (i == 5) j->opts.method = SIM_RKF45;
        if (i == 9) j->opts.y0 = y0;
        if (i == 11) { j->road = NULL; j->opts.duration = 3.0; }
        if (i == 13) j->opts.dt = 0.5e-3;
        /* sample callbacks, with the state and without (the lanes then copy none out) */
        memset(&acc[i], 0, sizeof acc[i]);
        if (i % 5 >= 3) {
            j->opts.on_sample = hook;
            j->opts.sample_ctx = &acc[i];
            acc[i].want_y = j->opts.on_sample_y = i % 5 == 4;
        }
        j->res = calloc(1, sizeof *j->res);
    }
}

TEST(pool_gives_every_job_sim_runs_result_bit_for_bit)
{
    char err[300];
    Vehicle *veh[5] = { paper(0, err, sizeof err), paper(2, err, sizeof err), beam(6, 0, err, sizeof err),
                        paper(4, err, sizeof err), beam(6, 2, err, sizeof err) };
    Road *road[3];
    for (int k = 0; k < 3; k++) road[k] = random_road(0.02 + 0.01 * k, err, sizeof err);
    for (int k = 0; k < 5; k++) CHECK(veh[k], "%s", err);
    if (!veh[0] || !veh[1] || !veh[2] || !veh[3] || !veh[4]) return;
    /* the regrouped axles share the paper truck's lanes with other statistics */
    CHECK(lanes_compatible(veh[0], veh[3]) && veh[3]->naxle == 4 && veh[0]->naxle == 5, "variant 4: %d axles",
          veh[3]->naxle);
    double y0[VEH_MAXSTATE] = { 0 };
    for (int i = 0; i < veh[9 % 5]->nstate; i++) y0[i] = 0.002 * (i % 3) - 0.001;
    SimJob ref[NJOB], job[NJOB];
    static HookAcc acc_ref[NJOB], acc_job[NJOB];
    mixed_jobs(ref, veh, road, y0, acc_ref);
    for (int i = 0; i < NJOB; i++) ref[i].status = sim_run(ref[i].veh, ref[i].road, &ref[i].opts, ref[i].res,
                                                           ref[i].err, sizeof ref[i].err);
    for (int i = 0; i < NJOB; i++) CHECK(ref[i].status == SIM_OK, "job %d: %s", i, ref[i].err);
    const int cfg[4][2] = { { 1, LANES }, { 2, LANES }, { 2, 1 }, { 1, 1 } };
    for (int c = 0; c < 4; c++) {
        mixed_jobs(job, veh, road, y0, acc_job);
        size_t order[NJOB], failed = 0;
        for (int i = 0; i < NJOB; i++) order[i] = (size_t)(NJOB - 1 - i);   /* any order */
        int st = sim_pool_run(job, order, NJOB, cfg[c][0], cfg[c][1], &failed);
        CHECK(st == BATCH_OK, "workers %d lanes %d: status %d (job %zu)", cfg[c][0], cfg[c][1], st, failed);
        for (int i = 0; i < NJOB; i++) {
            CHECK(job[i].status == SIM_OK && same_result(job[i].res, ref[i].res),
                  "workers %d lanes %d: job %d differs from sim_run (%s)", cfg[c][0], cfg[c][1], i, job[i].err);
            const HookAcc *a = &acc_job[i], *b = &acc_ref[i];
            CHECK(a->calls == b->calls && a->wrong_y == 0 && b->wrong_y == 0 && !memcmp(&a->sF, &b->sF, sizeof a->sF)
                  && !memcmp(&a->sy, &b->sy, sizeof a->sy) && (i % 5 < 3 || (b->calls == (long)job[i].res->samples
                  && b->calls > 0)),
                  "workers %d lanes %d: job %d's sample callback: %ld calls (sim_run %ld, samples %zu), "
                  "%ld and %ld with y other than asked", cfg[c][0], cfg[c][1], i, a->calls, b->calls,
                  (size_t)job[i].res->samples, a->wrong_y, b->wrong_y);
            sim_result_free(job[i].res);
            free(job[i].res);
        }
    }
    for (int i = 0; i < NJOB; i++) { sim_result_free(ref[i].res); free(ref[i].res); }
    for (int k = 0; k < 5; k++) vehicle_unref(veh[k]);
    for (int k = 0; k < 3; k++) road_free(road[k]);
}

TEST(pool_reports_the_lowest_failing_job)
{
    char err[300];
    Vehicle *veh[5] = { paper(0, err, sizeof err), paper(1, err, sizeof err), beam(6, 0, err, sizeof err),
                        paper(0, err, sizeof err), beam(6, 1, err, sizeof err) };
    Road *road[3];
    for (int k = 0; k < 3; k++) road[k] = random_road(0.02, err, sizeof err);
    for (int k = 0; k < 5; k++) if (!veh[k]) { CHECK(0, "%s", err); return; }
    SimJob job[NJOB];
    size_t reversed[NJOB];
    for (int i = 0; i < NJOB; i++) reversed[i] = (size_t)(NJOB - 1 - i);
    for (int w = 1; w <= 4; w++) {
        /* in order and reversed: 17 fails first when reversed, yet 8 is reported */
        static HookAcc acc[NJOB];
        mixed_jobs(job, veh, road, NULL, acc);
        job[17].opts.dt = 1.0;                          /* past the RK4 limit */
        job[8].opts.speed = -1.0;                       /* not a speed */
        size_t failed = 0;
        int st = sim_pool_run(job, w > 2 ? reversed : NULL, NJOB, (w - 1) % 2 + 1, LANES, &failed);
        CHECK(st == SIM_EINVAL && failed == 8, "run %d: status %d, failed job %zu (%s)", w, st, failed,
              failed < NJOB ? job[failed].err : "");
        CHECK(strstr(job[8].err, "speed") != NULL, "the message names the option: %s", job[8].err);
        for (int i = 0; i < 8; i++) CHECK(job[i].status == SIM_OK, "job %d below the failure ran: %s", i, job[i].err);
        for (int i = 0; i < NJOB; i++) { sim_result_free(job[i].res); free(job[i].res); }
    }
    for (int k = 0; k < 5; k++) vehicle_unref(veh[k]);
    for (int k = 0; k < 3; k++) road_free(road[k]);
}

/* a run that blows up in a lane ends with sim_run's status and message; the others run on */
TEST(pool_blow_up_in_a_lane_is_sim_runs)
{
    char err[300];
    Vehicle *veh[5] = { paper(0, err, sizeof err), paper(1, err, sizeof err), paper(2, err, sizeof err),
                        paper(3, err, sizeof err), paper(0, err, sizeof err) };
    Road *road[3];
    for (int k = 0; k < 3; k++) road[k] = random_road(0.02, err, sizeof err);
    for (int k = 0; k < 5; k++) if (!veh[k]) { CHECK(0, "%s", err); return; }
    SimJob job[NJOB], ref;
    static HookAcc acc[NJOB];
    mixed_jobs(job, veh, road, NULL, acc);
    for (int i = 0; i < NJOB; i++) job[i].opts.method = SIM_RK4;
    job[3].opts.dt = 0.02;                          /* unstable: the friction mode */
    job[3].opts.unchecked_dt = 1;
    ref = job[3];
    ref.res = calloc(1, sizeof *ref.res);
    ref.status = sim_run(ref.veh, ref.road, &ref.opts, ref.res, ref.err, sizeof ref.err);
    size_t failed = 0;
    int st = sim_pool_run(job, NULL, NJOB, 1, LANES, &failed);
    CHECK(ref.status == SIM_EBLOWUP, "the reference blows up (%d: %s)", ref.status, ref.err);
    CHECK(st == SIM_EBLOWUP && failed == 3 && strcmp(job[3].err, ref.err) == 0,
          "status %d, job %zu: '%s' against '%s'", st, failed, job[3].err, ref.err);
    for (int i = 0; i < 3; i++) CHECK(job[i].status == SIM_OK, "job %d: %s", i, job[i].err);
    for (int i = 0; i < NJOB; i++) { sim_result_free(job[i].res); free(job[i].res); }
    sim_result_free(ref.res);
    free(ref.res);
    for (int k = 0; k < 5; k++) vehicle_unref(veh[k]);
    for (int k = 0; k < 3; k++) road_free(road[k]);
}

/* the vector forms the right-hand sides call (vmath.h's tanh_v and
 * exp_m2_v: the lanes' and the one-run code's), four values at a time, in
 * the build the CPU runs (AVX2 or SSE2) */
VMATH_CLONES static void vector_forms(const double *x, const double *a, int n, double *t, double *e)
{
    for (int i = 0; i + VW <= n; i += VW) {
        vstore(t + i, tanh_v(vload(x + i)));
        vstore(e + i, exp_m2_v(vload(a + i)));
    }
}

static int same_bits(double p, double q)
{
    if (isnan(p) || isnan(q)) return isnan(p) && isnan(q);   /* a NaN's payload may differ */
    return memcmp(&p, &q, sizeof p) == 0;
}

/* the bounds below are measured on the scalar model_tanh and model_exp_m2;
 * what the simulation calls is the vector forms: they agree to the bit, on
 * the special values (signed zeros, NaN, infinities, subnormals, the clamp
 * at 20 and its neighbours, the reduction's boundaries) and random ones */
TEST(friction_vector_forms_equal_the_scalar_ones)
{
    enum { N = 4096 };
    static double x[N], a[N], t[N], e[N];
    const double special[] = { 0.0, -0.0, NAN, -NAN, INFINITY, -INFINITY, 20.0, -20.0, 0x1.4000000000001p+4,
                               0x1.3ffffffffffffp+4, 0x1p-1074, -0x1p-1074, 0x1p-1022, 1e-300, 1e300, -1e300,
                               0.5 * 0x1.62e42fefa39efp-1, 19.1, 0.35, -0.35 };
    const int ns = (int)(sizeof special / sizeof special[0]);
    for (int i = 0; i < N; i++) {
        if (i < ns) x[i] = special[i];
        else if (i < 2 * 58 + ns)   /* both sides of (j + 1/2) ln2 / 2, j = 0 .. 57 */
            x[i] = (double)((i - ns) / 2 + 0.5) * 0x1.62e42fefa39efp-2 * (1.0 + ((i - ns) % 2 ? 0x1p-52 : -0x1p-52));
        else x[i] = (urand() - 0.5) * (i % 3 ? 8.0 : 50.0) * pow(10.0, -(double)(i % 9));
        /* exp_m2's domain, 0 <= a <= 20 (what tanh_v hands it) */
        a[i] = fabs(x[i]) > 20.0 ? 20.0 : fabs(x[i]);
        if (isnan(x[i])) a[i] = x[i];
    }
    vector_forms(x, a, N, t, e);
    int bad_t = 0, bad_e = 0, first_t = -1, first_e = -1;
    for (int i = 0; i < N; i++) {
        if (!same_bits(t[i], model_tanh(x[i]))) { bad_t++; if (first_t < 0) first_t = i; }
        if (!same_bits(e[i], model_exp_m2(a[i]))) { bad_e++; if (first_e < 0) first_e = i; }
    }
    CHECK(bad_t == 0, "tanh_v differs from model_tanh at %d of %d points (first x = %.17g: %.17g against %.17g)", bad_t,
          N, first_t < 0 ? 0.0 : x[first_t], first_t < 0 ? 0.0 : t[first_t], first_t < 0 ? 0.0 : model_tanh(x[first_t]));
    CHECK(bad_e == 0, "exp_m2_v differs from model_exp_m2 at %d of %d points (first a = %.17g)", bad_e, N,
          first_e < 0 ? 0.0 : a[first_e]);
    CHECK(signbit(t[1]) && t[1] == 0.0 && !signbit(t[0]), "tanh_v(-0) = %g, tanh_v(+0) = %g", t[1], t[0]);
}

/* the tanh's exponential on its whole range, e^-2a for 0 <= a <= 20:
 * within 3.9e-16 relative (vrsh-model(7)); the points include both sides
 * of every reduction boundary, -2a = -(j + 1/2) ln 2 for j = 0 .. 57,
 * where |r| is largest */
TEST(friction_exp_within_its_bound)
{
    volatile long double one = 1.0L, tiny = LDBL_EPSILON;
    int extended = one + tiny != one && LDBL_MANT_DIG > DBL_MANT_DIG;
    /* the C library's exp (within an ulp) where long double is no wider */
    long double slack = extended ? 0.0L : 2.3e-16L, worst = 0;
    double wa = 0;
    for (long i = 0; i <= 400000; i++) {
        double a = 20.0 * (double)i / 4e5;
        if (i % 4 == 1) a = (double)(i % 58 + 0.5) * 0x1.62e42fefa39efp-2 * (1.0 + (double)(i % 7 - 3) * 0x1p-52);
        if (i % 4 == 3) a = 1e-12 * pow(1e12, (double)i / 4e5);
        long double want = extended ? expl(-2.0L * (long double)a) : (long double)exp(-2.0 * a);
        long double e = fabsl((long double)model_exp_m2(a) - want) / want;
        if (e > worst) { worst = e; wa = a; }
    }
    CHECK(worst <= 3.9e-16L + slack, "largest relative error %Lg at a = %.17g", worst, wa);
    CHECK(model_exp_m2(0.0) == 1.0 && model_exp_m2(-0.0) == 1.0, "e^0: %.17g", model_exp_m2(0.0));
    CHECK(isnan(model_exp_m2(NAN)), "NaN: %g", model_exp_m2(NAN));
}

/* the friction's tanh: the bound the manual states, odd, NaN and the limits */
TEST(friction_tanh_within_its_bound)
{
    long double worst = 0, worst_rel = 0;
    int odd = 1;
    /* the reference: tanhl in extended precision; where long double is
     * no wider than double (valgrind's emulation), the C library's tanh,
     * itself within half an ulp (1.2e-16 below 1), added to the bounds */
    volatile long double one = 1.0L, tiny = LDBL_EPSILON;
    int extended = one + tiny != one && LDBL_MANT_DIG > DBL_MANT_DIG;
    long double slack = extended ? 0.0L : 1.2e-16L;
    for (long i = 0; i < 400000; i++) {
        double x = i % 2 ? 1e-12 * pow(1e14, (double)i / 4e5) : 25.0 * (double)i / 4e5;
        long double t = extended ? tanhl((long double)x) : (long double)tanh(x);
        long double e = fabsl((long double)model_tanh(x) - t);
        if (e > worst) worst = e;
        if (x >= 0.35 && e / t > worst_rel) worst_rel = e / t;
        if (model_tanh(-x) != -model_tanh(x)) odd = 0;
    }
    CHECK(worst <= 2.3e-16L + slack, "largest error %Lg", worst);
    CHECK(worst_rel <= 4.4e-16L + 2 * slack, "largest relative error past 0.35: %Lg", worst_rel);
    CHECK(odd, "tanh(-x) = -tanh(x) to the bit");
    CHECK(isnan(model_tanh(NAN)) && model_tanh(INFINITY) == 1.0 && model_tanh(-1e300) == -1.0 && model_tanh(20.0) == 1.0,
          "NaN, inf, huge, 20: %g %g %g %g", model_tanh(NAN), model_tanh(INFINITY), model_tanh(-1e300), model_tanh(20.0));
}

int main(void)
{
    RUN(paper_truck_variants_in_lanes_equal_one_run_bit_for_bit);
    RUN(general_gather_in_lanes_equals_one_run_bit_for_bit);
    RUN(single_links_and_tyres_in_lanes_equal_one_run_bit_for_bit);
    RUN(blow_up_mask_lane_by_lane_at_every_coordinate);
    RUN(sim_blown_at_every_length_and_position);
    RUN(only_layouts_that_compile_alike_share_lanes);
    RUN(pool_gives_every_job_sim_runs_result_bit_for_bit);
    RUN(pool_reports_the_lowest_failing_job);
    RUN(pool_blow_up_in_a_lane_is_sim_runs);
    RUN(friction_vector_forms_equal_the_scalar_ones);
    RUN(friction_exp_within_its_bound);
    RUN(friction_tanh_within_its_bound);
    RUN(interleaved_rhs_equals_plain_bit_for_bit);
    return ctest_failed != 0;
}
