/* truck.c — parameter table with vrsh-model(7), THE PAPER'S TRUCK defaults, validation, family
 * multipliers, closed-form static loads and axle distances (vrsh-model(7), THE
 * PAPER'S TRUCK), the truck as a description, and the
 * "did you mean" helper the bindings use for unknown names. */
#include "truck.h"
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define P(n, v, u, m, r, s) { #n, offsetof(Truck, n), v, u, m, r, s }
#define POS TRUCK_POSITIVE
#define NNG TRUCK_NONNEG
const TruckParam truck_params[] = {
    P(M1, 4871, "kg", "tractor sprung mass", POS, "Tab. 1"),
    P(M2, 27542, "kg", "semitrailer sprung mass", POS, "Tab. 1"),
    P(mA1, 584, "kg", "front axle mass", POS, "Tab. 1"),
    P(mA2, 1554, "kg", "drive tandem bogie mass (both axles)", POS, "Tab. 1"),
    P(mA3, 1314, "kg", "trailer tandem bogie mass (both axles)", POS, "Tab. 1"),
    P(K1, 1.1310e5, "N/m", "front suspension stiffness per side", POS, "Tab. 1"),
    P(C1, 1.2770e4, "N s/m", "front suspension damping per side", NNG, "Tab. 1"),
    P(K2, 8.9315e5, "N/m", "drive suspension stiffness per side", POS, "Tab. 1"),
    P(C2, 2.5539e4, "N s/m", "drive suspension damping per side", NNG, "Tab. 1"),
    P(K3, 7.8807e5, "N/m", "trailer suspension stiffness per side", POS, "Tab. 1"),
    P(C3, 3.3098e4, "N s/m", "trailer suspension damping per side", NNG, "Tab. 1"),
    P(KT1, 8.9665e5, "N/m", "front tyre stiffness per side", POS, "Tab. 1"),
    P(KT2, 1.7933e6, "N/m", "axle 2 tyre stiffness per side", POS, "Tab. 1"),
    P(KT3, 1.7933e6, "N/m", "axle 3 tyre stiffness per side", POS, "Tab. 1"),
    P(KT4, 1.7933e6, "N/m", "axle 4 tyre stiffness per side", POS, "Tab. 1"),
    P(KT5, 1.7933e6, "N/m", "axle 5 tyre stiffness per side", POS, "Tab. 1"),
    P(CT1, 1.105e3, "N s/m", "front tyre damping per side", NNG, "Tab. 1"),
    P(CT2, 2.414e3, "N s/m", "axle 2 tyre damping per side", NNG, "Tab. 1"),
    P(CT3, 2.414e3, "N s/m", "axle 3 tyre damping per side", NNG, "Tab. 1"),
    P(CT4, 2.414e3, "N s/m", "axle 4 tyre damping per side", NNG, "Tab. 1"),
    P(CT5, 2.414e3, "N s/m", "axle 5 tyre damping per side", NNG, "Tab. 1"),
    P(mu1, 0.05, "-", "front leaf-spring friction coefficient", NNG, "Tab. 1"),
    P(mu2, 0.06, "-", "drive suspension friction coefficient", NNG, "Tab. 1"),
    P(mu3, 0.06, "-", "trailer suspension friction coefficient", NNG, "Tab. 1"),
    P(l1, 0.847, "m", "tractor CG to front axle", POS, "Tab. 1"),
    P(l2, 3.356, "m", "tractor CG to drive bogie pivot", POS, "Tab. 1"),
    P(l3, 0.661, "m", "drive pivot to axle 2", POS, "Tab. 1"),
    P(l4, 0.661, "m", "drive pivot to axle 3", POS, "Tab. 1"),
    P(l6, 4.862, "m", "trailer CG to trailer bogie pivot", POS, "Tab. 1"),
    P(l7, 0.661, "m", "trailer pivot to axle 4", POS, "Tab. 1"),
    P(l8, 0.661, "m", "trailer pivot to axle 5", POS, "Tab. 1"),
    P(l9, 5.057, "m", "kingpin to trailer CG", POS, "Tab. 1"),
    P(l10, 3.121, "m", "kingpin to tractor CG", POS, "Tab. 1"),
    P(b1, 1.1, "m", "half-track, front axle", POS, "Tab. 1"),
    P(b2, 1.1, "m", "half-track, drive group", POS, "assumed"),
    P(b3, 1.1, "m", "half-track, trailer group", POS, "assumed"),
    P(Icy, 2.0e4, "kg m^2", "tractor pitch inertia", POS, "assumed"),
    P(Icx, 3.0e3, "kg m^2", "tractor roll inertia", POS, "assumed"),
    P(Isy, 4.0e5, "kg m^2", "semitrailer pitch inertia", POS, "assumed"),
    P(Isx, 3.0e4, "kg m^2", "semitrailer roll inertia", POS, "assumed"),
    P(I1x, 350, "kg m^2", "front axle roll inertia", POS, "assumed"),
    P(I2y, 700, "kg m^2", "drive bogie pitch inertia", POS, "assumed"),
    P(I2x, 900, "kg m^2", "drive bogie roll inertia", POS, "assumed"),
    P(I3y, 600, "kg m^2", "trailer bogie pitch inertia", POS, "assumed"),
    P(I3x, 750, "kg m^2", "trailer bogie roll inertia", POS, "assumed"),
    P(fd1, 0.08, "m", "front jounce clearance", NNG, "assumed"),
    P(fd2, 0.06, "m", "drive jounce clearance", NNG, "assumed"),
    P(fd3, 0.06, "m", "trailer jounce clearance", NNG, "assumed"),
    P(Kbs1, 1.1310e6, "N/m", "front bump-stop extra stiffness per side", POS, "assumed"),
    P(Kbs2, 8.9315e6, "N/m", "drive bump-stop extra stiffness per side", POS, "assumed"),
    P(Kbs3, 7.8807e6, "N/m", "trailer bump-stop extra stiffness per side", POS, "assumed"),
    P(Kk, 1.0e7, "N/m", "fifth-wheel vertical stiffness per side", POS, "assumed"),
    P(Ck, 5.0e4, "N s/m", "fifth-wheel damping per side", NNG, "assumed"),
    P(bk, 0.5, "m", "fifth-wheel half-width", POS, "assumed"),
    P(vmu, 0.01, "m/s", "friction smoothing velocity", POS, "assumed"),
    P(g, 9.81, "m/s^2", "gravity", POS, "-"),
};
const int truck_nparams = (int)(sizeof truck_params / sizeof truck_params[0]);

void truck_default(Truck *t)
{
    memset(t, 0, sizeof *t);
    for (int i = 0; i < truck_nparams; i++) *truck_param_ptr(t, i) = truck_params[i].value;
}

int truck_param_index(const char *name)
{
    for (int i = 0; i < truck_nparams; i++)
        if (strcmp(truck_params[i].name, name) == 0) return i;
    return -1;
}

int truck_check_value(int i, double v, char *err, size_t errlen)
{
    const TruckParam *p = &truck_params[i];
    if (!isfinite(v)) {
        snprintf(err, errlen, "must be a finite number (got %g)", v);
        return -1;
    }
    if (p->rule == TRUCK_POSITIVE ? !(v > 0.0) : !(v >= 0.0)) {
        snprintf(err, errlen, "must be %s 0 %s (got %g)", p->rule == TRUCK_POSITIVE ? ">" : ">=",
                 p->unit, v);
        return -1;
    }
    return 0;
}

int truck_static(const Truck *t, TruckStatic *s, char *err, size_t errlen)
{
    double Wc = t->M1 * t->g, Ws = t->M2 * t->g;
    s->Pk = Ws * t->l6 / (t->l9 + t->l6);
    s->S[2] = Ws * t->l9 / (t->l9 + t->l6);
    s->S[1] = (Wc * t->l1 + s->Pk * (t->l1 + t->l10)) / (t->l1 + t->l2);
    s->S[0] = Wc + s->Pk - s->S[1];
    double A1 = (s->S[0] + t->mA1 * t->g) / 2.0;
    double A2 = (s->S[1] + t->mA2 * t->g) / 2.0;
    double A3 = (s->S[2] + t->mA3 * t->g) / 2.0;
    s->FS[0] = A1;
    s->FS[1] = A2 * t->l4 / (t->l3 + t->l4);
    s->FS[2] = A2 * t->l3 / (t->l3 + t->l4);
    s->FS[3] = A3 * t->l8 / (t->l7 + t->l8);
    s->FS[4] = A3 * t->l7 / (t->l7 + t->l8);
    s->total = 0.0;
    for (int a = 0; a < 5; a++) s->total += 2.0 * s->FS[a];
    /* finite inputs whose products overflow (M1 = 1e308): no physical truck */
    int finite = isfinite(s->Pk) && isfinite(s->total);
    for (int g = 0; g < 3; g++) finite = finite && isfinite(s->S[g]);
    if (!finite) {
        snprintf(err, errlen, "statically impossible parameters: the static loads overflow "
                 "(weights %g N and %g N); masses, g and lengths must be of a physical size", Wc, Ws);
        return -1;
    }
    const char *bad = NULL; double val = 0; char buf[16];
    if (!(s->Pk > 0)) { bad = "kingpin load P_k"; val = s->Pk; }
    for (int g = 0; !bad && g < 3; g++)
        if (!(s->S[g] > 0)) { snprintf(buf, sizeof buf, "S%d", g + 1); bad = buf; val = s->S[g]; }
    for (int a = 0; !bad && a < 5; a++)
        if (!(s->FS[a] > 0)) { snprintf(buf, sizeof buf, "F_S%d", a + 1); bad = buf; val = s->FS[a]; }
    if (bad) {
        snprintf(err, errlen, "statically impossible parameters: static load %s = %g N is not > 0",
                 bad, val);
        return -1;
    }
    return 0;
}

int truck_validate(const Truck *t, char *err, size_t errlen)
{
    char msg[160];
    for (int i = 0; i < truck_nparams; i++)
        if (truck_check_value(i, truck_param_get(t, i), msg, sizeof msg) != 0) {
            snprintf(err, errlen, "parameter '%s' %s", truck_params[i].name, msg);
            return -1;
        }
    TruckStatic s;
    return truck_static(t, &s, err, errlen);
}

void truck_distances(const Truck *t, double d[5])
{
    double trailer = t->l1 + t->l10 + t->l9 + t->l6;
    d[0] = 0.0;
    d[1] = t->l1 + t->l2 - t->l3;
    d[2] = t->l1 + t->l2 + t->l4;
    d[3] = trailer - t->l7;
    d[4] = trailer + t->l8;
}

/* family name, then its members, NULL-terminated */
static const char *const families[][12] = {
    { "KT", "KT1", "KT2", "KT3", "KT4", "KT5", NULL },
    { "CT", "CT1", "CT2", "CT3", "CT4", "CT5", NULL },
    { "K", "K1", "K2", "K3", NULL },
    { "C", "C1", "C2", "C3", NULL },
    { "Kbs", "Kbs1", "Kbs2", "Kbs3", NULL },
    { "mu", "mu1", "mu2", "mu3", NULL },
    { "fd", "fd1", "fd2", "fd3", NULL },
    { "M", "M1", "M2", "Icy", "Icx", "Isy", "Isx", NULL },
    { "m", "mA1", "mA2", "mA3", "I1x", "I2y", "I2x", "I3y", "I3x", NULL },
};
enum { NFAM = sizeof families / sizeof families[0] };
const char *const truck_families[] = { "KT", "CT", "K", "C", "Kbs", "mu", "fd", "M", "m" };
const int truck_nfamilies = NFAM;

int truck_scale(Truck *t, const char *family, double f)
{
    for (int k = 0; k < NFAM; k++)
        if (strcmp(families[k][0], family) == 0) {
            for (int j = 1; families[k][j]; j++)
                *truck_param_ptr(t, truck_param_index(families[k][j])) *= f;
            return 0;
        }
    int i = truck_param_index(family);
    if (i < 0) return -1;
    *truck_param_ptr(t, i) *= f;
    return 0;
}

static void body(VehDesc *d, const char *name, double mass, double Iy, double Ix, double x)
{
    VehBody *b = &d->body[d->nbody++];
    snprintf(b->name, sizeof b->name, "%s", name);
    b->mass = mass; b->Iy = Iy; b->Ix = Ix; b->x = x;
}

static VehLink *link_pair(VehDesc *d, const char *g, const char *upper, const char *lower, double x, double b,
                          double k, double c)
{
    for (int s = 0; s < 2; s++) {
        VehLink *l = &d->link[d->nlink++];
        vehdesc_link_default(l);
        snprintf(l->name, sizeof l->name, "%s%c", g, s ? 'R' : 'L');
        snprintf(l->upper, sizeof l->upper, "%s", upper);
        snprintf(l->lower, sizeof l->lower, "%s", lower);
        l->x = x; l->y = s ? -b : b; l->k = k; l->c = c;
    }
    return &d->link[d->nlink - 2];
}

static void suspension(VehDesc *d, const char *g, const char *upper, const char *lower, double x, double b,
                       double k, double c, double mu, double fd, double kbs)
{
    VehLink *l = link_pair(d, g, upper, lower, x, b, k, c);
    for (int s = 0; s < 2; s++) { l[s].mu = mu; l[s].fd = fd; l[s].kbs = kbs; }
}

static void tyre_pair(VehDesc *d, int axle, const char *body_name, double x, double b, double k, double c)
{
    for (int s = 0; s < 2; s++) {
        VehTyre *t = &d->tyre[d->ntyre++];
        vehdesc_tyre_default(t);
        snprintf(t->name, sizeof t->name, "%d%c", axle, s ? 'R' : 'L');
        snprintf(t->body, sizeof t->body, "%s", body_name);
        t->x = x; t->y = s ? -b : b; t->k = k; t->c = c;
        t->track = s ? 1 : 0;
        t->axle = axle;
    }
}

void truck_describe(const Truck *t, VehDesc *d)
{
    vehdesc_init(d);
    snprintf(d->name, sizeof d->name, "quynh2011");
    d->g = t->g;
    d->vmu = t->vmu;
    d->fd_zero_ok = 1;
    /* reference point: the front axle; x rearward */
    double xc = t->l1, xk = t->l1 + t->l10, xs = xk + t->l9;
    double x2 = t->l1 + t->l2, x3 = xs + t->l6;
    body(d, "tractor", t->M1, t->Icy, t->Icx, xc);
    body(d, "trailer", t->M2, t->Isy, t->Isx, xs);
    body(d, "axle1", t->mA1, NAN, t->I1x, 0.0);
    body(d, "bogie2", t->mA2, t->I2y, t->I2x, x2);
    body(d, "bogie3", t->mA3, t->I3y, t->I3x, x3);
    suspension(d, "1", "tractor", "axle1", 0.0, t->b1, t->K1, t->C1, t->mu1, t->fd1, t->Kbs1);
    suspension(d, "2", "tractor", "bogie2", x2, t->b2, t->K2, t->C2, t->mu2, t->fd2, t->Kbs2);
    suspension(d, "3", "trailer", "bogie3", x3, t->b3, t->K3, t->C3, t->mu3, t->fd3, t->Kbs3);
    link_pair(d, "k", "trailer", "tractor", xk, t->bk, t->Kk, t->Ck);
    tyre_pair(d, 1, "axle1", 0.0, t->b1, t->KT1, t->CT1);
    tyre_pair(d, 2, "bogie2", x2 - t->l3, t->b2, t->KT2, t->CT2);
    tyre_pair(d, 3, "bogie2", x2 + t->l4, t->b2, t->KT3, t->CT3);
    tyre_pair(d, 4, "bogie3", x3 - t->l7, t->b3, t->KT4, t->CT4);
    tyre_pair(d, 5, "bogie3", x3 + t->l8, t->b3, t->KT5, t->CT5);
}
