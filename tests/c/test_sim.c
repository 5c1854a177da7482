/* test_sim.c — the model and the integrator: equilibrium, natural
 * frequencies against vrsh-model(7), NUMERICS (K and M from finite differences of the
 * right-hand side, generalized symmetric eigenproblem), symmetry, RK4
 * convergence order, lift-off and bump stops, friction, streaming
 * statistics against the record, and the default's accuracy.
 * VRSH_ACCURACY=1 runs the full accuracy sweep (classes A-E, 10-120 km/h)
 * and prints the table quoted in man/vrsh-lua.7. */
#include "ctest.h"
#include "paper.h"
#include "model.h"
#include "sim.h"
#include "interrupt.h"
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_sort_vector.h>

static uint64_t rng_state;
static double uniform(void)   /* xorshift64*, [0, 1) */
{
    rng_state ^= rng_state >> 12; rng_state ^= rng_state << 25; rng_state ^= rng_state >> 27;
    return (double)((rng_state * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
}

/* vrsh-model(7), ISO 8608 ROADS by direct sum of cosines, w = 2, band 0.011..2.83, taper 20 m */
static void iso_track(double *h, size_t n, double dx, double Gd0)
{
    double L = (double)(n - 1) * dx, dn = 1.0 / L;
    memset(h, 0, n * sizeof *h);
    for (long i = (long)ceil(0.011 / dn); i * dn <= 2.83; i++) {
        double ni = i * dn, Gd = Gd0 * pow(ni / 0.1, -2.0);
        double A = sqrt(2 * Gd * dn), ph = 2 * M_PI * uniform();
        for (size_t k = 0; k < n; k++) h[k] += A * cos(2 * M_PI * ni * (double)k * dx + ph);
    }
    for (size_t k = 0; k < n && (double)k * dx < 20.0; k++) h[k] *= 0.5 * (1 - cos(M_PI * (double)k * dx / 20.0));
}

static Road *iso_road(double Gd0, double L, uint64_t seed)
{
    double dx = 0.05;
    size_t n = (size_t)(L / dx) + 1;
    double *l = malloc(n * sizeof *l), *r = malloc(n * sizeof *r);
    rng_state = seed * 0x9E3779B97F4A7C15ULL + 1;
    iso_track(l, n, dx, Gd0);
    iso_track(r, n, dx, Gd0);
    char err[128];
    Road *road = road_new(n, dx, l, r, err, sizeof err);
    free(l); free(r);
    return road;
}

static double max_abs_q(const SimResult *res, int first_col, int ncol)
{
    double m = 0;
    for (size_t i = 0; i < res->rec.n; i++)
        for (int c = first_col; c < first_col + ncol; c++) {
            double v = fabs(sim_record_get(&res->rec, i, c));
            if (v > m) m = v;
        }
    return m;
}
#define COL_F 1
#define COL_D (1 + PAPER_NWHEEL)
#define COL_Q (1 + PAPER_NWHEEL + PAPER_NSUSP)

TEST(equilibrium_at_rest)
{
    Truck t; truck_default(&t);
    double zero[400] = { 0 };
    char err[200];
    Road *r = road_new(400, 0.5, zero, NULL, err, sizeof err);
    SimOptions o; sim_options_default(&o);
    o.speed = 1.0; o.duration = 10.0; o.warmup = 0; o.out_dt = 0.01;
    SimResult res;
    int st = paper_sim_run(&t, r, &o, &res, err, sizeof err);
    CHECK(st == SIM_OK, "%s", err);
    if (st != SIM_OK) { road_free(r); return; }
    CHECK(res.rec.n == 1001, "%zu samples", res.rec.n);
    double m = max_abs_q(&res, COL_Q, PAPER_NDOF);
    CHECK(m < 1e-9, "max |q| = %g after 10 s", m);
    NEAR(res.wheel[2].dlc, 0, 0, 1e-12);
    NEAR(res.wheel[2].kdmin, 1, 1e-12, 0);
    NEAR(res.axle[0].Fs, 5.23 * 9810, 1e-3, 0);
    sim_result_free(&res);
    road_free(r);
}

/* K and M from the right-hand side: a_j = -(M^-1 K)_ji eps */
TEST(natural_frequencies)
{
    Truck t; truck_default(&t);
    Model m; char err[200];
    CHECK(paper_model(&m, &t, NULL, 20.0, err, sizeof err) == 0, "%s", err);
    enum { n = PAPER_NDOF };
    gsl_matrix *K = gsl_matrix_alloc(n, n), *M = gsl_matrix_calloc(n, n);
    double y[PAPER_NSTATE], dyp[PAPER_NSTATE], dym[PAPER_NSTATE], eps = 1e-6;
    for (int i = 0; i < n; i++) {
        memset(y, 0, sizeof y);
        y[i] = eps;  model_rhs(&m, 0, y, dyp, NULL, NULL);
        y[i] = -eps; model_rhs(&m, 0, y, dym, NULL, NULL);
        for (int j = 0; j < n; j++)
            gsl_matrix_set(K, j, i, -(dyp[n + j] - dym[n + j]) / (2 * eps) / m.veh->inv_mass[j]);
        gsl_matrix_set(M, i, i, 1.0 / m.veh->inv_mass[i]);
    }
    double kmax = 0, asym = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            kmax = fmax(kmax, fabs(gsl_matrix_get(K, i, j)));
            asym = fmax(asym, fabs(gsl_matrix_get(K, i, j) - gsl_matrix_get(K, j, i)));
        }
    CHECK(asym < 1e-6 * kmax, "K not symmetric: %g of %g", asym, kmax);
    gsl_vector *ev = gsl_vector_alloc(n);
    gsl_eigen_gensymm_workspace *w = gsl_eigen_gensymm_alloc(n);
    gsl_eigen_gensymm(K, M, ev, w);
    gsl_sort_vector(ev);
    const double want[n] = { 1.09, 1.54, 1.56, 2.00, 7.81, 9.37, 10.65, 11.50, 11.99,
                             13.01, 13.31, 17.60, 18.92, 20.87 };
    for (int i = 0; i < n; i++) {
        double f = sqrt(gsl_vector_get(ev, i)) / (2 * M_PI);
        CHECK(fabs(f - want[i]) <= 0.0051, "mode %d: %.4f Hz, vrsh-model(7) says %.2f", i + 1, f, want[i]);
    }
    gsl_eigen_gensymm_free(w);
    gsl_vector_free(ev); gsl_matrix_free(K); gsl_matrix_free(M);
}

/* the end of a road is a kink (slope 0 past the last sample), so runs that
 * compare time histories stop short of it when end_margin > 0 (m) */
static double end_margin;
static int run(const Truck *t, const Road *r, double kmh, int method, double dt, double rtol,
               int record, SimResult *res)
{
    SimOptions o; sim_options_default(&o);
    if (end_margin > 0) o.distance = road_length(r) - end_margin;
    o.speed = kmh / 3.6; o.method = method; o.dt = dt; o.rtol = rtol; o.atol = rtol * 1e-3;
    o.record = record;
    char err[300];
    int st = paper_sim_run(t, r, &o, res, err, sizeof err);
    if (st != SIM_OK) printf("# sim_run: %s\n", err);
    return st;
}

TEST(identical_tracks_no_roll_and_mirror)
{
    Truck t; truck_default(&t);
    Road *a = iso_road(256e-6, 150, 7);
    char err[100];
    Road *same = road_new(a->n, a->dx, a->h[0], a->h[0], err, sizeof err);
    Road *swap = road_new(a->n, a->dx, a->h[1], a->h[0], err, sizeof err);
    SimResult r1, r2, r3;
    CHECK(run(&t, same, 60, SIM_RK4, NAN, 0, 1, &r1) == SIM_OK, "same");
    double roll = 0;
    const int rolls[] = { Q_PHC, Q_PHS, Q_PH1, Q_PH2, Q_PH3 };
    for (int k = 0; k < 5; k++) roll = fmax(roll, max_abs_q(&r1, COL_Q + rolls[k], 1));
    CHECK(roll == 0.0, "roll %g on identical tracks", roll);
    for (size_t i = 0; i < r1.rec.n; i += 97)
        CHECK(sim_record_get(&r1.rec, i, COL_F + 4) == sim_record_get(&r1.rec, i, COL_F + 5), "F3L != F3R");
    CHECK(run(&t, a, 60, SIM_RK4, NAN, 0, 1, &r2) == SIM_OK, "a");
    CHECK(run(&t, swap, 60, SIM_RK4, NAN, 0, 1, &r3) == SIM_OK, "swap");
    double worst = 0, fmaxv = 0;
    for (size_t i = 0; i < r2.rec.n; i++) {
        for (int w = 0; w < PAPER_NWHEEL; w++) {
            double f2 = sim_record_get(&r2.rec, i, COL_F + w), f3 = sim_record_get(&r3.rec, i, COL_F + (w ^ 1));
            worst = fmax(worst, fabs(f2 - f3)); fmaxv = fmax(fmaxv, fabs(f2));
        }
        for (int k = 0; k < 5; k++) {
            double p2 = sim_record_get(&r2.rec, i, COL_Q + rolls[k]), p3 = sim_record_get(&r3.rec, i, COL_Q + rolls[k]);
            CHECK(fabs(p2 + p3) <= 1e-12 * fabs(p2) + 1e-18, "roll %d not mirrored: %g vs %g", k, p2, p3);
        }
    }
    CHECK(worst <= 1e-9 * fmaxv, "mirror: forces differ by %g N", worst);
    for (int w = 0; w < PAPER_NWHEEL; w++) NEAR(r2.wheel[w].dlc, r3.wheel[w ^ 1].dlc, 1e-9, 0);
    CHECK(roll == 0.0 && r2.wheel[0].dlc != r2.wheel[1].dlc, "independent tracks should differ");
    sim_result_free(&r1); sim_result_free(&r2); sim_result_free(&r3);
    road_free(a); road_free(same); road_free(swap);
}

/* max |F2L - F2L_ref| over the samples */
static double force_error(const SimResult *a, const SimResult *ref)
{
    double e = 0;
    for (size_t i = 0; i < a->rec.n && i < ref->rec.n; i++)
        for (int w = 0; w < PAPER_NWHEEL; w++)
            e = fmax(e, fabs(sim_record_get(&a->rec, i, COL_F + w) - sim_record_get(&ref->rec, i, COL_F + w)));
    return e;
}

TEST(rk4_fourth_order)
{
    /* a smooth long-wave road (class B, short) so that nothing switches */
    Truck t; truck_default(&t);
    Road *r = iso_road(64e-6, 80, 3);
    SimResult ref, a, b, c;
    end_margin = 1.0;
    CHECK(run(&t, r, 50, SIM_RK8PD, 1e-4, 1e-11, 1, &ref) == SIM_OK, "ref");
    CHECK(run(&t, r, 50, SIM_RK4, 1e-3, 0, 1, &a) == SIM_OK, "1 ms");
    CHECK(run(&t, r, 50, SIM_RK4, 5e-4, 0, 1, &b) == SIM_OK, "0.5 ms");
    CHECK(run(&t, r, 50, SIM_RK4, 2.5e-4, 0, 1, &c) == SIM_OK, "0.25 ms");
    double ea = force_error(&a, &ref), eb = force_error(&b, &ref), ec = force_error(&c, &ref);
    end_margin = 0;
    printf("# rk4 max force error: 1 ms %.3g N, 0.5 ms %.3g N, 0.25 ms %.3g N; ratios %.1f %.1f\n",
           ea, eb, ec, ea / eb, eb / ec);
    CHECK(ea / eb > 11 && ea / eb < 22, "halving 1 ms -> 0.5 ms: ratio %.2f", ea / eb);
    CHECK(eb / ec > 11 && eb / ec < 22, "halving 0.5 ms -> 0.25 ms: ratio %.2f", eb / ec);
    sim_result_free(&ref); sim_result_free(&a); sim_result_free(&b); sim_result_free(&c);
    road_free(r);
}

/* relative DLC error of the default against rk8pd at rtol 1e-10, worst wheel
 * or axle; *dlc_ref the largest DLC, *ext the largest absolute difference of
 * kdmin and kdmax_peak */
static double default_error(const Truck *t, const Road *r, double kmh, double *dlc_ref, double *ext)
{
    SimResult ref, def;
    if (run(t, r, kmh, SIM_RK8PD, 1e-4, 1e-10, 0, &ref) != SIM_OK) return INFINITY;
    if (run(t, r, kmh, SIM_RK4, NAN, 0, 0, &def) != SIM_OK) { sim_result_free(&ref); return INFINITY; }
    double e = 0;
    *dlc_ref = 0;
    *ext = 0;
    for (int c = 0; c < PAPER_NWHEEL + 5; c++) {
        const ForceStats *a = c < PAPER_NWHEEL ? &def.wheel[c] : &def.axle[c - PAPER_NWHEEL];
        const ForceStats *b = c < PAPER_NWHEEL ? &ref.wheel[c] : &ref.axle[c - PAPER_NWHEEL];
        e = fmax(e, fabs(a->dlc - b->dlc) / b->dlc);
        *dlc_ref = fmax(*dlc_ref, b->dlc);
        *ext = fmax(*ext, fmax(fabs(a->kdmin - b->kdmin), fabs(a->kdmax_peak - b->kdmax_peak)));
    }
    sim_result_free(&ref);
    sim_result_free(&def);
    return e;
}

TEST(default_accuracy)
{
    Truck t; truck_default(&t);
    const char *full = getenv("VRSH_ACCURACY");
    const double Gd[5] = { 16e-6, 64e-6, 256e-6, 1024e-6, 4096e-6 };
    const double speeds_full[] = { 10, 20, 30, 50, 72, 90, 120 }, speeds_short[] = { 72 };
    const double *speeds = full ? speeds_full : speeds_short;
    int ns = full ? 7 : 1;
    double L = full ? 500 : 150, worst = 0;
    for (int c = full ? 0 : 2; c < 5; c += full ? 1 : 2) {
        Road *r = iso_road(Gd[c], L, 11 + (uint64_t)c);
        for (int k = 0; k < ns; k++) {
            double dref = 0, ext = 0, e = default_error(&t, r, speeds[k], &dref, &ext);
            if (full) printf("# class %c %5.0f km/h: max DLC %.4f, worst relative DLC error %.2e, "
                             "kdmin/kdmax_peak %.1e\n", 'A' + c, speeds[k], dref, e, ext);
            worst = fmax(worst, e);
        }
        road_free(r);
    }
    printf("# default (rk4, dt 1 ms) vs rk8pd rtol 1e-10: worst relative DLC error %.2e\n", worst);
    CHECK(worst < 0.005, "default DLC error %.3g > 0.5%%", worst);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* a raised-cosine bump of height H and length len at x0 on both tracks */
static Road *bump_road(double H, double len, double x0, double L)
{
    double dx = 0.02;
    size_t n = (size_t)(L / dx) + 1;
    double *h = calloc(n, sizeof *h), *hr = calloc(n, sizeof *hr);
    for (size_t k = 0; k < n; k++) {
        double x = (double)k * dx - x0;
        if (x > 0 && x < len) { h[k] = 0.5 * H * (1 - cos(2 * M_PI * x / len)); hr[k] = 0.8 * h[k]; }
    }
    char err[100];
    Road *r = road_new(n, dx, h, hr, err, sizeof err);
    free(h); free(hr);
    return r;
}

TEST(big_bump_liftoff_and_bumpstop)
{
    Truck t; truck_default(&t);
    Road *r = bump_road(0.12, 1.0, 40, 100);
    SimOptions o; sim_options_default(&o);
    o.speed = 60 / 3.6; o.warmup = 1.0;
    SimResult res; char err[300];
    int st = paper_sim_run(&t, r, &o, &res, err, sizeof err);
    CHECK(st == SIM_OK, "%s", err);
    if (st != SIM_OK) { road_free(r); return; }
    double Fmin = INFINITY;
    int lifted = 0, stopped = 0;
    for (size_t i = 0; i < res.rec.n; i++)
        for (int w = 0; w < PAPER_NWHEEL; w++) Fmin = fmin(Fmin, sim_record_get(&res.rec, i, COL_F + w));
    CHECK(Fmin == 0.0, "smallest wheel force %g N (never negative, 0 off the road)", Fmin);
    for (int w = 0; w < PAPER_NWHEEL; w++)
        if (res.wheel[w].liftoff > 0) {
            lifted++;
            CHECK(res.wheel[w].kdmin == 0.0, "wheel %s lifted but kdmin %g", paper_wheel_names[w], res.wheel[w].kdmin);
        }
    for (int k = 0; k < PAPER_NSUSP; k++)
        if (res.susp[k].bumpstop > 0) {
            stopped++;
            CHECK(res.susp[k].max_compression > res.susp[k].fd, "bumpstop without compression > fd");
        }
    printf("# bump 0.12 m at 60 km/h: %d wheels lift off, %d suspension sides hit the stopper\n", lifted, stopped);
    CHECK(lifted >= 2 && stopped >= 1, "lifted %d, stopped %d", lifted, stopped);

    /* the streaming statistics against the record, computed here */
    size_t n = res.rec.n;
    CHECK(n == res.samples, "record %zu rows, %zu samples", n, res.samples);
    double *v = malloc(n * sizeof *v);
    for (int c = 0; c < PAPER_NWHEEL + 5; c++) {
        const ForceStats *fs = c < PAPER_NWHEEL ? &res.wheel[c] : &res.axle[c - PAPER_NWHEEL];
        double ss = 0, mn = INFINITY, mx = -INFINITY;
        size_t zeros = 0;
        for (size_t i = 0; i < n; i++) {
            double F = c < PAPER_NWHEEL ? sim_record_get(&res.rec, i, COL_F + c)
                : sim_record_get(&res.rec, i, COL_F + 2 * (c - PAPER_NWHEEL)) + sim_record_get(&res.rec, i, COL_F + 2 * (c - PAPER_NWHEEL) + 1);
            ss += (F - fs->Fs) * (F - fs->Fs);
            mn = fmin(mn, F); mx = fmax(mx, F);
            zeros += F == 0.0;
            v[i] = F / fs->Fs;
        }
        double dlc = sqrt(ss / (double)n) / fs->Fs;
        NEAR(fs->dlc, dlc, 1e-10, 0);
        NEAR(fs->kdmax, 1 + 1.64 * dlc, 1e-10, 0);
        NEAR(fs->nu, 1 + 6 * dlc * dlc + 3 * pow(dlc, 4), 1e-10, 0);
        NEAR(fs->kdmin, mn / fs->Fs, 1e-12, 0);
        NEAR(fs->kdmax_peak, mx / fs->Fs, 1e-12, 0);
        NEAR(fs->liftoff, (double)zeros / (double)n, 0, 1e-15);
        qsort(v, n, sizeof *v, cmp_double);
        NEAR(fs->kd_p05, v[(size_t)(0.05 * (double)n)], 0, 1e-3);
        NEAR(fs->kd_p95, v[(size_t)(0.95 * (double)n)], 0, 1e-3);
    }
    for (int k = 0; k < PAPER_NSUSP; k++) {
        size_t over = 0; double mx = -INFINITY;
        for (size_t i = 0; i < n; i++) {
            double d = sim_record_get(&res.rec, i, COL_D + k);
            over += d > res.susp[k].fd; mx = fmax(mx, d);
        }
        NEAR(res.susp[k].bumpstop, (double)over / (double)n, 0, 1e-15);
        NEAR(res.susp[k].max_compression, mx, 0, 0);
    }
    free(v);
    sim_result_free(&res);
    road_free(r);
}

/* |F_mu| -> mu S/2 once |dDelta/dt| >> vmu, odd in the rate: Coulomb friction */
TEST(friction_is_coulomb_for_small_vmu)
{
    Truck t; truck_default(&t);
    t.vmu = 1e-5;
    Model m; char err[200];
    paper_model(&m, &t, NULL, 10, err, sizeof err);
    double y[PAPER_NSTATE] = { 0 }, dy[PAPER_NSTATE];
    for (int sgn = -1; sgn <= 1; sgn += 2)
        for (double rate = 1e-3; rate < 2; rate *= 10) {
            /* both front springs compress at `rate` (axle rises): body force = 2 (C1 rate + F_mu) */
            memset(y, 0, sizeof y);
            y[PAPER_NDOF + Q_Z1] = sgn * rate;
            model_rhs(&m, 0, y, dy, NULL, NULL);
            double Fbody = dy[PAPER_NDOF + Q_ZC] / m.veh->inv_mass[Q_ZC];  /* + front, - nothing else */
            double Fmu = Fbody / 2 - t.C1 * sgn * rate;
            TruckStatic st; truck_static(&t, &st, err, sizeof err);
            NEAR(Fmu, sgn * t.mu1 * st.S[0] / 2, 1e-9, 0);
        }
    memset(y, 0, sizeof y);
    model_rhs(&m, 0, y, dy, NULL, NULL);
    NEAR(dy[PAPER_NDOF + Q_ZC], 0, 0, 0);
    /* dynamically: a friction-dominated run converges as vmu -> 0 */
    Truck a = t, b = t;
    truck_scale(&a, "mu", 4); truck_scale(&b, "mu", 4);
    a.vmu = 2e-3; b.vmu = 1e-3;
    Road *r = iso_road(64e-6, 60, 5);
    SimOptions o; sim_options_default(&o);
    o.speed = 50 / 3.6; o.dt = 2.5e-5; o.record = 0;   /* mu x4 at vmu 1e-3: RK4 limit 4.7e-5 s */
    SimResult ra, rb;
    CHECK(paper_sim_run(&a, r, &o, &ra, err, sizeof err) == SIM_OK, "%s", err);
    CHECK(paper_sim_run(&b, r, &o, &rb, err, sizeof err) == SIM_OK, "%s", err);
    double worst = 0;
    for (int w = 0; w < PAPER_NWHEEL; w++) worst = fmax(worst, fabs(ra.wheel[w].dlc / rb.wheel[w].dlc - 1));
    printf("# friction x4: DLC changes by at most %.2g%% from vmu 2e-3 to 1e-3 m/s\n", 100 * worst);
    CHECK(worst < 0.03, "DLC changed by %g from vmu 2e-3 to 1e-3", worst);
    sim_result_free(&ra); sim_result_free(&rb);
    road_free(r);
}

TEST(errors)
{
    Truck t; truck_default(&t);
    Road *r = iso_road(64e-6, 60, 5);
    SimOptions o; SimResult res; char err[300];
    struct { const char *opt; double *field; double val; const char *pat; } cases[] = {
        { "speed", &o.speed, 0, "'speed' must be > 0" },
        { "speed", &o.speed, NAN, "'speed' must be > 0" },
        { "dt", &o.dt, -1e-3, "'dt' must be > 0 s (got -0.001)" },
        { "out_dt", &o.out_dt, 0, "'out_dt' must be > 0" },
        { "warmup", &o.warmup, 100, "warm-up (100 s) is not shorter than the run (3 s = 60 m): " },
        { "warmup", &o.warmup, -1, "'warmup' must be >= 0" },
        { "duration", &o.duration, -2, "'duration' must be > 0" },
        { "dt", &o.dt, 1e-12, "'dt' must be larger: over 1e9 RK4 steps (got 1e-12)" },
        { "out_dt", &o.out_dt, 1e-10, "'out_dt' is too small for this run: over 1e9 samples (got 1e-10)" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        sim_options_default(&o);
        o.speed = 20;
        *cases[i].field = cases[i].val;
        int st = paper_sim_run(&t, r, &o, &res, err, sizeof err);
        CHECK(st == SIM_EINVAL && strstr(err, cases[i].pat), "%s: status %d '%s'", cases[i].opt, st, err);
    }
    /* a record that would not fit in memory is refused before it starts */
    sim_options_default(&o);
    o.speed = 20; o.warmup = 0;
    double mem = (double)sysconf(_SC_PHYS_PAGES) * (double)sysconf(_SC_PAGESIZE);
    o.out_dt = 3.0 / (0.6 * mem / (PAPER_NCOL * sizeof(double)));
    CHECK(paper_sim_run(&t, r, &o, &res, err, sizeof err) == SIM_EINVAL && strstr(err, "the record would need "), "%s", err);
    sim_options_default(&o);
    o.speed = 20; o.duration = 2; o.distance = 20;
    CHECK(paper_sim_run(&t, r, &o, &res, err, sizeof err) == SIM_EINVAL && strstr(err, "not both"), "%s", err);
    Road *shortr = bump_road(0.01, 1, 2, 10);
    sim_options_default(&o);
    o.speed = 20;
    CHECK(paper_sim_run(&t, shortr, &o, &res, err, sizeof err) == SIM_EINVAL && strstr(err, "shorter than the truck"), "%s", err);
    /* RK4 past its stability limit is refused up front, naming the limit */
    sim_options_default(&o);
    o.speed = 20; o.dt = 0.002;
    CHECK(paper_sim_run(&t, r, &o, &res, err, sizeof err) == SIM_EINVAL && strstr(err, "must be <= 0.001778 s"), "%s", err);
    /* and with the check off, far beyond it: a blow-up naming time and coordinate */
    sim_options_default(&o);
    o.speed = 20; o.dt = 0.05; o.out_dt = 0.05; o.unchecked_dt = 1;
    int st = paper_sim_run(&t, r, &o, &res, err, sizeof err);
    CHECK(st == SIM_EBLOWUP && strstr(err, "blow-up at t = ") && strstr(err, "is "), "status %d '%s'", st, err);
    printf("# %s\n", err);
    t.M1 = -1;
    sim_options_default(&o);
    o.speed = 20;
    CHECK(paper_sim_run(&t, r, &o, &res, err, sizeof err) == SIM_EINVAL && strstr(err, "'M1'"), "%s", err);
    road_free(r); road_free(shortr);
}

TEST(sampling_off_the_grid_and_adaptive)
{
    /* out_dt not a multiple of dt: samples by partial steps; the factors
     * agree with a run whose grid contains the samples */
    Truck t; truck_default(&t);
    Road *r = iso_road(256e-6, 80, 9);
    SimOptions o; sim_options_default(&o);
    SimResult a, b, c; char err[300];
    o.speed = 72 / 3.6; o.dt = 4e-4; o.out_dt = 1e-3; o.record = 0;
    CHECK(paper_sim_run(&t, r, &o, &a, err, sizeof err) == SIM_OK, "%s", err);
    o.dt = 2e-4;
    CHECK(paper_sim_run(&t, r, &o, &b, err, sizeof err) == SIM_OK, "%s", err);
    o.method = SIM_RKF45; o.rtol = 1e-8; o.atol = 1e-11; o.dt = NAN;
    CHECK(paper_sim_run(&t, r, &o, &c, err, sizeof err) == SIM_OK, "%s", err);
    CHECK(a.samples == b.samples && a.samples == c.samples, "samples %zu %zu %zu", a.samples, b.samples, c.samples);
    for (int w = 0; w < PAPER_NWHEEL; w++) {
        NEAR(a.wheel[w].dlc, b.wheel[w].dlc, 1e-5, 0);
        NEAR(c.wheel[w].dlc, b.wheel[w].dlc, 1e-5, 0);
        NEAR(a.wheel[w].kdmin, b.wheel[w].kdmin, 0, 1e-5);
    }
    NEAR(a.t_first, ceil((14.548 / 20 + 2) * 1000) / 1000, 0, 1e-12);
    NEAR(a.t_last, 4.0, 0, 1e-12);
    sim_result_free(&a); sim_result_free(&b); sim_result_free(&c);
    road_free(r);
}

TEST(interrupt_stops_the_run)
{
    Truck t; truck_default(&t);
    Road *r = iso_road(64e-6, 60, 5);
    SimOptions o; sim_options_default(&o);
    o.speed = 20;
    SimResult res; char err[200];
    vrsh_interrupt_flag = 1;
    int st = paper_sim_run(&t, r, &o, &res, err, sizeof err);
    vrsh_interrupt_flag = 0;
    CHECK(st == SIM_EINTR && strstr(err, "interrupted at t = 0.1 s") && res.rec.n == 0,
          "status %d '%s', %zu rows", st, err, res.rec.n);
    o.method = SIM_RKCK;
    vrsh_interrupt_flag = 1;
    st = paper_sim_run(&t, r, &o, &res, err, sizeof err);
    vrsh_interrupt_flag = 0;
    CHECK(st == SIM_EINTR && strstr(err, "interrupted"), "adaptive: status %d '%s'", st, err);
    road_free(r);
}

int main(void)
{
    RUN(equilibrium_at_rest);
    RUN(natural_frequencies);
    RUN(identical_tracks_no_roll_and_mirror);
    RUN(rk4_fourth_order);
    RUN(big_bump_liftoff_and_bumpstop);
    RUN(friction_is_coulomb_for_small_vmu);
    RUN(errors);
    RUN(interrupt_stops_the_run);
    RUN(sampling_off_the_grid_and_adaptive);
    RUN(default_accuracy);
    return ctest_failed != 0;
}
