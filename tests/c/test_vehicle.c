/* test_vehicle.c — the general vehicle engine on its own: statics of a
 * determinate layout against equilibrium alone and of an indeterminate one
 * against a hand solution, mechanisms and validation errors, the paper's
 * truck as a description against its closed-form loads, energy conservation
 * of an undamped frictionless vehicle, exact mirror symmetry, and the tyre
 * footprint (its integral, the ramp over a step, L = 0 as point contact). */
#include "ctest.h"
#include "model.h"
#include "road.h"
#include "sim.h"
#include "truck.h"
#include "vehicle.h"
#include <stdlib.h>
#include <string.h>

static VehDesc *newdesc(void)
{
    VehDesc *d = malloc(sizeof *d);
    vehdesc_init(d);
    return d;
}

static VehBody *body(VehDesc *d, const char *name, double mass, double Iy, double Ix, double x)
{
    VehBody *b = &d->body[d->nbody++];
    snprintf(b->name, sizeof b->name, "%s", name);
    b->mass = mass; b->Iy = Iy; b->Ix = Ix; b->x = x;
    return b;
}

static VehLink *link(VehDesc *d, const char *name, const char *up, const char *lo, double x, double y, double k,
                     double c)
{
    VehLink *l = &d->link[d->nlink++];
    vehdesc_link_default(l);
    snprintf(l->name, sizeof l->name, "%s", name);
    snprintf(l->upper, sizeof l->upper, "%s", up);
    snprintf(l->lower, sizeof l->lower, "%s", lo);
    l->x = x; l->y = y; l->k = k; l->c = c;
    return l;
}

static VehTyre *tyre(VehDesc *d, const char *name, const char *b, double x, double y, double k, double c)
{
    VehTyre *t = &d->tyre[d->ntyre++];
    vehdesc_tyre_default(t);
    snprintf(t->name, sizeof t->name, "%s", name);
    snprintf(t->body, sizeof t->body, "%s", b);
    t->x = x; t->y = y; t->k = k; t->c = c;
    return t;
}

/* a rigid body (pitch, no roll) straight on tyres at x[i], centreline, left track */
static VehDesc *beam(int n, const double *x, const double *k, double M, double X)
{
    VehDesc *d = newdesc();
    body(d, "body", M, 1e4, NAN, X);
    for (int i = 0; i < n; i++) {
        char name[16];
        snprintf(name, sizeof name, "t%d", i + 1);
        VehTyre *t = tyre(d, name, "body", x[i], 0.0, k[i], 0.0);
        t->track = 0;
    }
    return d;
}

TEST(determinate_statics_are_equilibrium)
{
    const double x[2] = { 0.0, 4.0 }, k[2] = { 1e6, 3e6 };
    double M = 9000, X = 1.3, g = 9.81;
    VehDesc *d = beam(2, x, k, M, X);
    char err[300];
    Vehicle *v = vehicle_new(d, err, sizeof err);
    CHECK(v, "%s", err);
    if (!v) { free(d); return; }
    /* moments about each tyre: independent of the stiffnesses */
    NEAR(v->tFS[0], M * g * (x[1] - X) / (x[1] - x[0]), 1e-13, 0);
    NEAR(v->tFS[1], M * g * (X - x[0]) / (x[1] - x[0]), 1e-13, 0);
    CHECK(v->naxle == 2 && v->taxle[0] == 0 && v->taxle[1] == 1, "axles %d", v->naxle);
    vehicle_unref(v);
    free(d);
}

TEST(indeterminate_statics_by_hand)
{
    /* three tyres under one rigid body: w_i = z + (X - x_i) theta and
     * F_i = -k_i w_i with sum F = M g, sum (X - x_i) F_i = 0; by Cramer */
    const double x[3] = { 0.0, 3.2, 4.5 }, k[3] = { 8e5, 1.6e6, 1.2e6 };
    double M = 20000, X = 2.6, g = 9.81;
    double a11 = 0, a12 = 0, a22 = 0;
    for (int i = 0; i < 3; i++) {
        double a = X - x[i];
        a11 += k[i]; a12 += k[i] * a; a22 += k[i] * a * a;
    }
    double z = -M * g * a22 / (a11 * a22 - a12 * a12), th = -a12 * z / a22;
    VehDesc *d = beam(3, x, k, M, X);
    char err[300];
    Vehicle *v = vehicle_new(d, err, sizeof err);
    CHECK(v, "%s", err);
    if (!v) { free(d); return; }
    double sum = 0;
    for (int i = 0; i < 3; i++) {
        NEAR(v->tFS[i], -k[i] * (z + (X - x[i]) * th), 1e-12, 0);
        sum += v->tFS[i];
    }
    NEAR(sum, M * g, 1e-14, 0);
    /* and not what a lever rule on the outer tyres would give */
    CHECK(fabs(v->tFS[0] - M * g * (x[2] - X) / x[2]) > 1000, "indeterminate loads split like a determinate beam");
    vehicle_unref(v);
    free(d);
}

TEST(paper_truck_description_gives_closed_form_loads)
{
    Truck t;
    truck_default(&t);
    t.l2 = 3.1; t.M2 = 30000; t.l7 = 0.5;              /* unequal lever arms too */
    TruckStatic s;
    char err[300];
    CHECK(truck_static(&t, &s, err, sizeof err) == 0, "%s", err);
    VehDesc *d = newdesc();
    truck_describe(&t, d);
    Vehicle *v = vehicle_new(d, err, sizeof err);
    CHECK(v, "%s", err);
    if (!v) { free(d); return; }
    CHECK(v->ndof == 14 && v->ntyre == 10 && v->naxle == 5 && v->nsusp == 6, "layout %d %d %d %d", v->ndof,
          v->ntyre, v->naxle, v->nsusp);
    for (int a = 0; a < 5; a++)
        for (int side = 0; side < 2; side++) NEAR(v->tFS[2 * a + side], s.FS[a], 1e-12, 0);
    for (int g = 0; g < 3; g++)
        for (int side = 0; side < 2; side++) NEAR(v->S[2 * g + side], s.S[g] / 2, 1e-12, 0);
    NEAR(v->S[6] + v->S[7], s.Pk, 1e-12, 0);
    char name[64];
    CHECK(strcmp(vehicle_dof_name(v, 9, name, sizeof name), "bogie2.theta") == 0, "dof 9 is %s", name);
    CHECK(strcmp(vehicle_column(v, 11, name, sizeof name), "D1L") == 0, "column 11 is %s", name);
    /* mirror pairs everywhere: 4 link units, 5 tyre units */
    CHECK(v->nlunit == 4 && v->ntunit == 5, "units %d %d", v->nlunit, v->ntunit);
    vehicle_unref(v);
    free(d);
}

static void expect_error(VehDesc *d, const char *want)
{
    char err[300] = "";
    Vehicle *v = vehicle_new(d, err, sizeof err);
    CHECK(!v && strstr(err, want), "expected '%s', got '%s'", want, v ? "(no error)" : err);
    vehicle_unref(v);
}

/* a valid two-body vehicle to break one rule at a time */
static VehDesc *rigid2(void)
{
    VehDesc *d = newdesc();
    body(d, "body", 9000, 3e4, 5e3, 2.0);
    body(d, "axle1", 600, NAN, 300, 0.0);
    body(d, "axle2", 900, NAN, 500, 4.5);
    for (int s = 0; s < 2; s++) {
        double y = s ? -0.9 : 0.9;
        VehLink *l = link(d, s ? "1R" : "1L", "body", "axle1", 0.0, y, 2e5, 1e4);
        l->mu = 0.05; l->fd = 0.08; l->kbs = 2e6;
    }
    for (int s = 0; s < 2; s++) link(d, s ? "2R" : "2L", "body", "axle2", 4.5, s ? -0.9 : 0.9, 4e5, 2e4);
    for (int s = 0; s < 2; s++) tyre(d, s ? "1R" : "1L", "axle1", 0.0, s ? -1.0 : 1.0, 9e5, 1e3);
    for (int s = 0; s < 2; s++) tyre(d, s ? "2R" : "2L", "axle2", 4.5, s ? -0.95 : 0.95, 1.8e6, 2e3);
    return d;
}

TEST(validation_rules_name_the_element)
{
    char err[300];
    VehDesc *d = rigid2();
    Vehicle *v = vehicle_new(d, err, sizeof err);
    CHECK(v, "the valid vehicle: %s", err);
    vehicle_unref(v);
    VehDesc *e;
    e = rigid2(); e->g = 0; expect_error(e, "vehicle: g must be > 0"); free(e);
    e = rigid2(); e->vmu = -1; expect_error(e, "vehicle: vmu must be > 0"); free(e);
    e = rigid2(); e->body[1].mass = -5; expect_error(e, "bodies[2] ('axle1'): mass must be > 0 kg (got -5)"); free(e);
    e = rigid2(); e->body[0].Iy = 0; expect_error(e, "bodies[1] ('body'): Iy must be > 0"); free(e);
    e = rigid2(); snprintf(e->body[2].name, VEH_NAMELEN, "axle1"); expect_error(e, "bodies[3] ('axle1'): duplicate name"); free(e);
    e = rigid2(); snprintf(e->link[2].lower, VEH_NAMELEN, "axel2");
    expect_error(e, "links[3] ('2L'): lower body 'axel2' not found (did you mean 'axle2'?)"); free(e);
    e = rigid2(); snprintf(e->link[0].lower, VEH_NAMELEN, "body"); expect_error(e, "links[1] ('1L'): upper and lower are the same body"); free(e);
    e = rigid2(); e->link[1].k = -1; expect_error(e, "links[2] ('1R'): k must be >= 0 N/m (got -1)"); free(e);
    e = rigid2(); e->link[1].friction = 100; expect_error(e, "links[2] ('1R'): give mu or friction, not both"); free(e);
    e = rigid2(); e->link[0].fd = NAN; expect_error(e, "links[1] ('1L'): fd (the clearance before the bump stop, m) is required when kbs > 0"); free(e);
    e = rigid2(); e->link[0].fd = 0; expect_error(e, "links[1] ('1L'): fd must be > 0 m (got 0)"); free(e);
    e = rigid2(); e->tyre[3].k = 0; expect_error(e, "tyres[4] ('2R'): k must be > 0 N/m (got 0)"); free(e);
    e = rigid2(); e->tyre[0].y = 0; expect_error(e, "tyres[1] ('1L'): track (\"left\" or \"right\") is required when y = 0"); free(e);
    e = rigid2(); e->tyre[2].footprint = -0.1; expect_error(e, "tyres[3] ('2L'): footprint must be >= 0 m"); free(e);
    e = rigid2(); e->tyre[2].axle = 4; e->tyre[3].axle = 4; expect_error(e, "no tyre has axle number 2"); free(e);
    e = rigid2(); e->tyre[1].x = INFINITY; expect_error(e, "tyres[2] ('1R'): x must be a finite number (got inf)"); free(e);
    e = rigid2(); e->ntyre = 0; expect_error(e, "at least one tyre"); free(e);
    /* statics: a tyre that carries nothing, a friction link in tension */
    e = rigid2(); e->body[0].x = 12; expect_error(e, "tyres[1] ('1L'): static load"); free(e);
    e = rigid2(); e->body[0].x = -3.5; e->link[2].mu = 0.1;
    expect_error(e, "not > 0"); free(e);
    free(d);
}

TEST(mechanisms_name_the_free_dof)
{
    /* a trailer that rests only on a kingpin at its CG: free to pitch */
    VehDesc *d = newdesc();
    body(d, "tractor", 5000, 2e4, NAN, 0.0);
    body(d, "trailer", 20000, 3e5, NAN, 6.0);
    link(d, "k", "trailer", "tractor", 6.0, 0.0, 1e7, 0);
    VehTyre *t;
    t = tyre(d, "1", "tractor", -1.0, 0.0, 1e6, 0); t->track = 0;
    t = tyre(d, "2", "tractor", 3.0, 0.0, 1e6, 0); t->track = 0;
    expect_error(d, "body 'trailer' pitch is not held");
    /* a roll DOF that nothing holds: every tyre on the centre line */
    d->body[0].Ix = 1e3;
    d->body[1].Iy = NAN;
    expect_error(d, "body 'tractor' roll is not held");
    free(d);
}

static int lifted, stopped;   /* what energy() saw: a tyre off the road, a bump stop closed */

/* energy of an undamped, frictionless vehicle: kinetic + links (spring,
 * bump stop) + tyres (spring while in contact, the static load once off) */
static double energy(const Vehicle *v, const double *y)
{
    const int n = v->ndof;
    double E = 0;
    for (int i = 0; i < n; i++) E += 0.5 * y[n + i] * y[n + i] / v->inv_mass[i];
    for (int e = 0; e < v->nlink; e++) {
        double d = 0;
        for (int j = 0; j < v->lnt[e]; j++) d += v->lcoef[e][j] * y[v->ldof[e][j]];
        E += 0.5 * v->lk[e] * d * d;
        if (d > v->lfd[e]) { E += 0.5 * v->lkbs[e] * (d - v->lfd[e]) * (d - v->lfd[e]); stopped = 1; }
    }
    for (int t = 0; t < v->ntyre; t++) {
        double xi = 0;
        for (int j = 0; j < v->tnt[t]; j++) xi += v->tcoef[t][j] * y[v->tdof[t][j]];
        if (xi >= v->tdS[t]) lifted = 1;
        E += xi < v->tdS[t] ? 0.5 * v->tk[t] * xi * xi
                            : 0.5 * v->tk[t] * v->tdS[t] * v->tdS[t] + v->tFS[t] * (xi - v->tdS[t]);
    }
    return E;
}

static double energy_drift(Vehicle *v, double lift, double dt, double T)
{
    Model m;
    model_init(&m, v, NULL, 10.0);
    double y[VEH_MAXSTATE] = { 0 }, k1[VEH_MAXSTATE], k2[VEH_MAXSTATE], k3[VEH_MAXSTATE], k4[VEH_MAXSTATE],
           yt[VEH_MAXSTATE];
    const int N = v->nstate;
    y[0] = lift; y[1] = 0.3 * lift / 2; y[2] = lift / 3;     /* body z, pitch, roll displaced */
    y[3] = -0.4 * lift;                                      /* an axle pushed down */
    double E0 = energy(v, y), worst = 0;
    for (long s = 0; s < (long)(T / dt); s++) {
        double t = s * dt;
        model_rhs(&m, t, y, k1, NULL, NULL);
        for (int i = 0; i < N; i++) yt[i] = y[i] + 0.5 * dt * k1[i];
        model_rhs(&m, t + 0.5 * dt, yt, k2, NULL, NULL);
        for (int i = 0; i < N; i++) yt[i] = y[i] + 0.5 * dt * k2[i];
        model_rhs(&m, t + 0.5 * dt, yt, k3, NULL, NULL);
        for (int i = 0; i < N; i++) yt[i] = y[i] + dt * k3[i];
        model_rhs(&m, t + dt, yt, k4, NULL, NULL);
        for (int i = 0; i < N; i++) y[i] += dt / 6 * (k1[i] + 2 * (k2[i] + k3[i]) + k4[i]);
        worst = fmax(worst, fabs(energy(v, y) / E0 - 1));
    }
    return worst;
}

TEST(undamped_frictionless_vehicle_conserves_energy)
{
    VehDesc *d = rigid2();
    for (int e = 0; e < d->nlink; e++) { d->link[e].c = 0; d->link[e].mu = NAN; }
    for (int t = 0; t < d->ntyre; t++) d->tyre[t].c = 0;
    char err[300];
    Vehicle *v = vehicle_new(d, err, sizeof err);
    CHECK(v, "%s", err);
    if (!v) { free(d); return; }
    /* small: linear; the error of RK4 shrinks as dt^4 */
    double a = energy_drift(v, 0.01, 2e-4, 3.0), b = energy_drift(v, 0.01, 1e-4, 3.0);
    printf("# energy drift %.3g (0.2 ms), %.3g (0.1 ms)\n", a, b);
    CHECK(a < 1e-8 && b < a / 8, "linear release: drift %.3g at 0.2 ms, %.3g at 0.1 ms", a, b);
    /* large: the bump stop closes and wheels leave the road (kinks) */
    lifted = stopped = 0;
    double c = energy_drift(v, 0.25, 5e-5, 2.0);
    CHECK(lifted && stopped, "the large release should lift a wheel (%d) and close a stop (%d)", lifted, stopped);
    printf("# energy drift with lift-off and bump stop %.3g\n", c);
    CHECK(c < 1e-5, "release with lift-off and bump stop: drift %.3g", c);
    vehicle_unref(v);
    free(d);
}

TEST(mirrored_roads_mirror_to_the_last_bit)
{
    char err[300];
    size_t n = 4001;
    double *l = malloc(n * sizeof *l), *r = malloc(n * sizeof *r);
    for (size_t i = 0; i < n; i++) {
        double x = 0.05 * (double)i;
        l[i] = 0.01 * sin(0.9 * x) + 0.004 * sin(3.1 * x + 1);
        r[i] = 0.012 * sin(0.7 * x + 2) + 0.02 * (x > 60 && x < 60.4);
    }
    Road *a = road_new(n, 0.05, l, r, err, sizeof err), *b = road_new(n, 0.05, r, l, err, sizeof err);
    VehDesc *d = rigid2();
    d->tyre[2].footprint = d->tyre[3].footprint = 0.25;
    Vehicle *v = vehicle_new(d, err, sizeof err);
    Truck t;
    truck_default(&t);
    VehDesc *pd = newdesc();
    truck_describe(&t, pd);
    Vehicle *p = vehicle_new(pd, err, sizeof err);
    CHECK(a && b && v && p, "%s", err);
    Vehicle *vs[2] = { v, p };
    for (int k = 0; k < 2 && a && b && v && p; k++) {
        SimOptions o;
        sim_options_default(&o);
        o.speed = 15;
        o.record = 0;
        SimResult ra, rb;
        CHECK(sim_run(vs[k], a, &o, &ra, err, sizeof err) == SIM_OK, "%s", err);
        CHECK(sim_run(vs[k], b, &o, &rb, err, sizeof err) == SIM_OK, "%s", err);
        for (int w = 0; w < ra.nwheel; w++) {
            const ForceStats *x = &ra.wheel[w], *y = &rb.wheel[w ^ 1];
            CHECK(x->dlc == y->dlc && x->kdmin == y->kdmin && x->kdmax_peak == y->kdmax_peak && x->liftoff == y->liftoff,
                  "vehicle %d wheel %d: %.17g vs %.17g", k, w, x->dlc, y->dlc);
        }
        for (int ax = 0; ax < ra.naxle; ax++) CHECK(ra.axle[ax].dlc == rb.axle[ax].dlc, "axle %d", ax);
        sim_result_free(&ra);
        sim_result_free(&rb);
    }
    vehicle_unref(v);
    vehicle_unref(p);
    road_free(a);
    road_free(b);
    free(l); free(r); free(d); free(pd);
}

TEST(footprint_integral_ramp_and_point_contact)
{
    char err[300];
    size_t n = 3001;
    double dx = 0.01, H = 0.05, xs = 10.0, L = 0.3;
    double *h = malloc(n * sizeof *h);
    for (size_t i = 0; i < n; i++) {
        double x = dx * (double)i;
        h[i] = x < xs ? 0.002 * sin(x) : H + 0.002 * sin(x);
    }
    Road *r = road_new(n, dx, h, NULL, err, sizeof err);
    CHECK(r, "%s", err);
    if (!r) { free(h); return; }
    /* the integral against Simpson's rule on road_eval, across pieces and past both ends */
    const double ab[][2] = { { 3.333, 3.337 }, { 4.1, 4.95 }, { -0.4, 0.25 }, { 29.7, 31.2 }, { 9.85, 10.15 } };
    for (int k = 0; k < 5; k++) {
        double a = ab[k][0], b = ab[k][1], s = 0;
        int m = 20000;
        for (int i = 0; i <= m; i++) {
            double x = a + (b - a) * i / m, y, dy;
            road_eval(r, 0, x, &y, &dy);
            s += (i == 0 || i == m ? 1 : i % 2 ? 4 : 2) * y;
        }
        s *= (b - a) / (3.0 * m);
        NEAR(road_integral(r, 0, a, b), s, 1e-9, 1e-13);
    }
    /* a vehicle with footprint L over the step: the mean height rises over L */
    VehDesc *d = beam(2, (const double[]){ 0.0, 4.0 }, (const double[]){ 1e6, 1e6 }, 5000, 2.0);
    d->tyre[0].footprint = L;
    Vehicle *v = vehicle_new(d, err, sizeof err);
    Model m;
    model_init(&m, v, r, 1.0);
    double worst = 0, worst0 = 0;
    for (double X = xs - 0.4; X <= xs + 0.4; X += 0.0125) {
        ModelRoad in;
        model_road(&m, X, &in);                 /* speed 1 m/s: t = X */
        double ramp = H * fmin(1.0, fmax(0.0, (X + L / 2 - xs) / L));
        double hs = 0;
        /* the smooth part of the road, averaged the same way, is 0.002 sin(x) */
        hs = 0.002 * (cos(X - L / 2) - cos(X + L / 2)) / L;
        worst = fmax(worst, fabs(in.r[0] - ramp - hs));
        double h0, s0;
        road_eval(r, 0, X - 4.0, &h0, &s0);      /* tyre 2: point contact, 4 m behind */
        worst0 = fmax(worst0, fabs(in.r[1] - h0) + fabs(in.rd[1] - s0));
    }
    /* the spline through a sampled step rings within a few dx of it: its
     * mean over 0.3 m follows the ramp to a few percent of the step */
    printf("# footprint: mean off the ramp by at most %.3g m (step %g m)\n", worst, H);
    CHECK(worst < 0.025 * H, "footprint mean off the ramp by %.3g m", worst);
    CHECK(worst0 == 0, "point contact differs from road_eval by %g", worst0);
    vehicle_unref(v);
    free(d);
    road_free(r);
    free(h);
}

int main(void)
{
    RUN(determinate_statics_are_equilibrium);
    RUN(indeterminate_statics_by_hand);
    RUN(paper_truck_description_gives_closed_form_loads);
    RUN(validation_rules_name_the_element);
    RUN(mechanisms_name_the_free_dof);
    RUN(undamped_frictionless_vehicle_conserves_energy);
    RUN(mirrored_roads_mirror_to_the_last_bit);
    RUN(footprint_integral_ramp_and_point_contact);
    return ctest_failed != 0;
}
