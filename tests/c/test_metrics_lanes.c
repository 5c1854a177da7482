/* test_metrics_lanes.c — the lanes' statistics (metrics_lanes.h) against
 * metrics_add one run at a time: random samples with zeros, negative
 * forces, overflows past the last bin, NaN and infinities, bump-stop hits,
 * lanes that do not sample at some steps, lanes left empty, runs detached
 * and attached again in the middle (as an off-grid sample does, fed by
 * metrics_add in between) and new runs started in a lane, across many
 * buffer flushes; every count (the samples, zeros, overflows, bumps and
 * each histogram bin) equal, and every sum and extreme equal to the bit (a
 * NaN to a NaN), for axles of one pair each and for a regrouped tandem. */
#include "ctest.h"
#include "metrics_lanes.h"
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

/* the paper truck; tandem: its drive bogie's two axles counted as one */
static Vehicle *paper(int tandem)
{
    char err[300];
    Truck t;
    truck_default(&t);
    VehDesc *d = malloc(sizeof *d);
    truck_describe(&t, d);
    if (tandem)
        for (int i = 0; i < d->ntyre; i++) d->tyre[i].axle = i / 2 < 2 ? i / 2 + 1 : i / 2;
    Vehicle *v = vehicle_new(d, err, sizeof err);
    free(d);
    CHECK(v, "%s", err);
    return v;
}

/* a tyre force of every kind metrics_add tells apart */
static double force(double Fs)
{
    double u = urand();
    if (u < 0.10) return 0.0;
    if (u < 0.12) return -Fs * urand();
    if (u < 0.14) return 6.0 * Fs * (1.0 + urand());      /* past the last bin */
    if (u < 0.145) return NAN;
    if (u < 0.15) return urand() < 0.5 ? INFINITY : -INFINITY;
    return 3.0 * Fs * urand();
}

/* the same bits, or both NaN: which NaN an add of two NaNs keeps depends on
 * the operands' order the compiler picks (-O0 and -O2 differ: +inf + -inf
 * in an axle's sum), which C leaves open */
static int same_bits(double a, double b) { return (isnan(a) && isnan(b)) || memcmp(&a, &b, sizeof a) == 0; }

/* m (the lanes') equals ref (metrics_add's) in everything the factors read and count */
static int same_metrics(const Metrics *m, const Metrics *ref)
{
    if (m->n != ref->n) return 0;
    for (int c = 0; c < ref->nchan; c++) {
        if (!same_bits(m->sumsq[c], ref->sumsq[c]) || !same_bits(m->min[c], ref->min[c])
            || !same_bits(m->max[c], ref->max[c]) || m->zeros[c] != ref->zeros[c] || m->over[c] != ref->over[c])
            return 0;
        /* the bins (the spare ones after them count otherwise: metrics.h) */
        if (memcmp(m->hist + (size_t)c * METRICS_HROW, ref->hist + (size_t)c * METRICS_HROW,
                   METRICS_NBINS * sizeof *m->hist))
            return 0;
    }
    for (int k = 0; k < ref->nsusp; k++)
        if (m->bump[k] != ref->bump[k] || !same_bits(m->dmax[k], ref->dmax[k])) return 0;
    return 1;
}

static void lanes_against_metrics_add(const Vehicle *v, int steps)
{
    MetricsLanes ml;
    Metrics m[LANES], ref[LANES];
    int on[LANES] = { 0 }, runs = 0, bad = 0;
    metrics_lanes_init(&ml);
    for (int l = 0; l < LANES; l++) {
        CHECK(metrics_init(&m[l], v) == 0 && metrics_init(&ref[l], v) == 0, "out of memory");
        /* lane 3 starts empty: the others' samples count alone at first */
        if (l < 3) {
            on[l] = metrics_lanes_attach(&ml, l, &m[l]) == 0;
            CHECK(on[l], "lane %d: attach failed", l);
        }
    }
    for (int s = 0; s < steps && !bad; s++) {
        vlane FT[VEH_MAXTYRE], D[VEH_MAXLINK];
        for (int k = 0; k < v->ntyre; k++)
            for (int l = 0; l < LANES; l++) FT[k][l] = force(v->tFS[k]);
        for (int k = 0; k < v->nsusp; k++)
            for (int l = 0; l < LANES; l++) D[k][l] = ref[0].fd[k] * (2.0 * urand() - 0.5);   /* past fd a third of the time */
        /* lanes 0 and 2 sample every step (the mask is often full); the
         * others now and then */
        int mask = 0;
        for (int l = 0; l < LANES; l++) mask |= (l % 2 == 0 || urand() < 0.5) << l;
        metrics_lanes_add(&ml, mask, FT, D);
        for (int l = 0; l < LANES; l++) {
            if (!on[l] || !(mask >> l & 1)) continue;
            double F[VEH_MAXTYRE], Dl[VEH_MAXLINK];
            for (int k = 0; k < v->ntyre; k++) F[k] = FT[k][l];
            for (int k = 0; k < v->nsusp; k++) Dl[k] = D[k][l];
            metrics_add(&ref[l], F, Dl);
        }
        double u = urand();
        int l = (int)(urand() * LANES);
        if (u < 0.01 && on[l]) {
            /* an off-grid sample: detached, fed by metrics_add, attached again */
            metrics_lanes_detach(&ml, l);
            if (!same_metrics(&m[l], &ref[l])) bad = 1;
            CHECK(!bad, "step %d lane %d: the statistics at a detach differ from metrics_add's", s, l);
            double F[VEH_MAXTYRE], Dl[VEH_MAXLINK];
            for (int k = 0; k < v->ntyre; k++) F[k] = force(v->tFS[k]);
            for (int k = 0; k < v->nsusp; k++) Dl[k] = 2.0 * ref[0].fd[k];
            metrics_add(&m[l], F, Dl);
            metrics_add(&ref[l], F, Dl);
            on[l] = metrics_lanes_attach(&ml, l, &m[l]) == 0;
        } else if (u < 0.015) {
            /* the lane's run ends (compared) and a new one starts, or the lane stays empty a while */
            if (on[l]) {
                metrics_lanes_detach(&ml, l);
                if (!same_metrics(&m[l], &ref[l])) bad = 1;
                CHECK(!bad, "step %d lane %d: a run's statistics differ from metrics_add's", s, l);
                runs++;
                on[l] = 0;
            } else {
                metrics_free(&m[l]);
                metrics_free(&ref[l]);
                CHECK(metrics_init(&m[l], v) == 0 && metrics_init(&ref[l], v) == 0, "out of memory");
                on[l] = metrics_lanes_attach(&ml, l, &m[l]) == 0;
            }
        }
    }
    for (int l = 0; l < LANES; l++) {
        if (on[l]) {
            metrics_lanes_detach(&ml, l);
            CHECK(same_metrics(&m[l], &ref[l]), "lane %d at the end: the statistics differ from metrics_add's", l);
            runs++;
        }
        metrics_free(&m[l]);
        metrics_free(&ref[l]);
    }
    CHECK(runs >= 8, "only %d runs compared", runs);
    /* the runs' histograms, kept for the next, are zero again: the lanes'
     * extremes reached each run at its detach */
    CHECK(metrics_hist_kept_zero(), "a kept histogram has counts left after the lanes");
    metrics_lanes_free(&ml);
}

TEST(lanes_statistics_equal_metrics_add_bit_for_bit)
{
    MetricsLanes probe;
    Metrics m;
    Vehicle *v = paper(0), *w = paper(1);
    if (!v || !w) return;
    metrics_lanes_init(&probe);
    CHECK(metrics_init(&m, v) == 0, "out of memory");
    int worth = metrics_lanes_attach(&probe, 0, &m) == 0;
    if (worth) metrics_lanes_detach(&probe, 0);
    metrics_free(&m);
    metrics_lanes_free(&probe);
    if (!worth) {
        printf("# no AVX2 (or a build without the clones): metrics_lanes_attach declines every run\n");
    } else {
        lanes_against_metrics_add(v, 6000);   /* five axles of one pair each */
        lanes_against_metrics_add(w, 6000);   /* the tandem: an axle of two pairs */
    }
    vehicle_unref(v);
    vehicle_unref(w);
}

/* the lanes share one plan of channels: a run of another is refused while
 * any lane is attached, and taken once every lane is empty */
TEST(lanes_statistics_share_one_plan)
{
    MetricsLanes ml;
    Metrics a, b;
    Vehicle *v = paper(0), *w = paper(1);
    if (!v || !w) return;
    metrics_lanes_init(&ml);
    CHECK(metrics_init(&a, v) == 0 && metrics_init(&b, w) == 0, "out of memory");
    if (metrics_lanes_attach(&ml, 0, &a) == 0) {
        CHECK(metrics_lanes_attach(&ml, 1, &b) != 0, "the tandem's plan joined the paper truck's");
        metrics_lanes_detach(&ml, 0);
        CHECK(metrics_lanes_attach(&ml, 1, &b) == 0, "the tandem refused in empty lanes");
        metrics_lanes_detach(&ml, 1);
    }
    metrics_free(&a);
    metrics_free(&b);
    metrics_lanes_free(&ml);
    vehicle_unref(v);
    vehicle_unref(w);
}

/* a finished run's histogram is kept for the next with only the bins it
 * counted zeroed (metrics.c): every kept block must be whole zero, and a
 * run on a kept block counts what a run on a new one does, for two
 * channel layouts taking each other's blocks (the tandem's last channel is
 * padding where the paper truck's is an axle) and with every kind of force */
TEST(kept_histograms_are_zero)
{
    Vehicle *v[2] = { paper(0), paper(1) };
    enum { K = 6 };
    for (int round = 0; round < 12; round++) {
        const Vehicle *w = v[round % 2];
        Metrics m[K];
        for (int i = 0; i < K; i++) {
            CHECK(metrics_init(&m[i], w) == 0, "out of memory");
            size_t len = (size_t)m[i].npad * METRICS_HROW, nz = 0;
            for (size_t b = 0; b < len; b++) nz += m[i].hist[b] != 0;
            CHECK(nz == 0, "round %d: a run's histogram starts with %zu bins not zero", round, nz);
            /* a narrow force range now and then: few bins to zero */
            double spread = i % 3 == 0 ? 0.01 : 1.0;
            for (int s = 0; s < 3000; s++) {
                double F[VEH_MAXTYRE], D[VEH_MAXLINK];
                for (int k = 0; k < w->ntyre; k++)
                    F[k] = spread < 1.0 ? w->tFS[k] * (1.0 + spread * urand()) : force(w->tFS[k]);
                for (int k = 0; k < w->nsusp; k++) D[k] = 0.1 * urand();
                metrics_add(&m[i], F, D);
            }
        }
        for (int i = 0; i < K; i++) metrics_free(&m[i]);
        CHECK(metrics_hist_kept_zero(), "round %d: a kept histogram has counts left", round);
    }
    vehicle_unref(v[0]);
    vehicle_unref(v[1]);
}

int main(void)
{
    RUN(lanes_statistics_equal_metrics_add_bit_for_bit);
    RUN(lanes_statistics_share_one_plan);
    RUN(kept_histograms_are_zero);
    return ctest_failed != 0;
}
