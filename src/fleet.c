/* fleet.c — road-position bins of a fleet's tyre forces (vrsh-model(7),
 * FLEETS).  A tyre's force at time t belongs to road x = v t - (x_t - x0) on
 * its track; a bin of width dx holds, per pass, the mean F and the mean F^4
 * of each tyre's samples in it.  A tyre's first bin (it entered the record
 * there mid-bin) and the bin it is in when the run ends are partial and left
 * out, so every counted bin is one whole crossing. */
#include "fleet.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

int fleet_pass_init(FleetPass *p, const Vehicle *veh, double v, double road_length, double dx)
{
    memset(p, 0, sizeof *p);
    p->veh = veh;
    p->v = v;
    p->dx = dx;
    p->nb = (size_t)floor(road_length / dx);
    if (p->nb < 1) p->nb = 1;
    p->F = calloc(6 * p->nb, sizeof(double));
    p->n = calloc(2 * p->nb, sizeof(int));
    if (!p->F || !p->n) { fleet_pass_free(p); return -1; }
    p->F4 = p->F + 2 * p->nb;
    p->S4 = p->F + 4 * p->nb;
    for (int t = 0; t < VEH_MAXTYRE; t++) p->cur[t] = -1;
    return 0;
}

void fleet_pass_free(FleetPass *p)
{
    free(p->F);
    free(p->n);
    p->F = p->F4 = p->S4 = NULL;
    p->n = NULL;
}

/* close tyre t's current bin: a whole crossing (not its first bin) counts */
static void flush(FleetPass *p, int t, int whole)
{
    long b = p->cur[t];
    if (whole && b >= 0 && (size_t)b < p->nb && p->cnt[t] > 0) {
        size_t i = (size_t)p->veh->ttrack[t] * p->nb + (size_t)b;
        double fs = p->veh->tFS[t];
        p->F[i] += p->sF[t] / (double)p->cnt[t];
        p->F4[i] += p->sF4[t] / (double)p->cnt[t];
        p->S4[i] += fs * fs * fs * fs;
        p->n[i]++;
    }
    p->sF[t] = p->sF4[t] = 0.0;
    p->cnt[t] = 0;
}

void fleet_pass_sample(void *ctx, double t, const double *FT, const double *D, const double *y)
{
    (void)D; (void)y;
    FleetPass *p = ctx;
    const Vehicle *v = p->veh;
    for (int k = 0; k < v->ntyre; k++) {
        double x = p->v * t - v->toff[k];
        long b = x >= 0.0 ? (long)floor(x / p->dx) : -2;   /* -2: before the road's start */
        if (b != p->cur[k]) {
            if (p->cur[k] != -1) {
                flush(p, k, p->seen[k]);       /* whole unless the tyre entered it mid-bin */
                p->seen[k] = 1;
            }
            p->cur[k] = b;
        }
        double F = FT[k], F2 = F * F;
        p->sF[k] += F;
        p->sF4[k] += F2 * F2;
        p->cnt[k]++;
    }
}

void fleet_pass_finish(FleetPass *p)
{
    for (int k = 0; k < p->veh->ntyre; k++) flush(p, k, 0);   /* cut by the end of the run */
}

int fleet_sum_init(FleetSum *s, size_t nb, double dx)
{
    memset(s, 0, sizeof *s);
    s->nb = nb;
    s->dx = dx;
    s->F = calloc(6 * nb, sizeof(double));
    s->n = calloc(2 * nb, sizeof(long));
    if (!s->F || !s->n) { fleet_sum_free(s); return -1; }
    s->F4 = s->F + 2 * nb;
    s->S4 = s->F + 4 * nb;
    return 0;
}

void fleet_sum_free(FleetSum *s)
{
    free(s->F);
    free(s->n);
    s->F = s->F4 = s->S4 = NULL;
    s->n = NULL;
}

void fleet_sum_add(FleetSum *s, const FleetPass *p)
{
    size_t m = 2 * (s->nb < p->nb ? s->nb : p->nb);
    for (int tr = 0; tr < 2; tr++)
        for (size_t b = 0; b < m / 2; b++) {
            size_t i = (size_t)tr * s->nb + b, j = (size_t)tr * p->nb + b;
            s->F[i] += p->F[j];
            s->F4[i] += p->F4[j];
            s->S4[i] += p->S4[j];
            s->n[i] += p->n[j];
        }
    s->passes++;
}

double fleet_correlation(const FleetPass *a, const FleetPass *b, int s)
{
    int na = 0, nb = 0;
    for (int t = 0; t < a->veh->ntyre; t++) na += a->veh->ttrack[t] == s;
    for (int t = 0; t < b->veh->ntyre; t++) nb += b->veh->ttrack[t] == s;
    size_t m = a->nb < b->nb ? a->nb : b->nb;
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    long k = 0;
    for (size_t i = 0; i < m; i++) {
        size_t ia = (size_t)s * a->nb + i, ib = (size_t)s * b->nb + i;
        if (a->n[ia] != na || b->n[ib] != nb || na == 0 || nb == 0) continue;
        double x = a->F[ia], y = b->F[ib];
        sx += x; sy += y; sxx += x * x; syy += y * y; sxy += x * y;
        k++;
    }
    if (k < 3) return NAN;
    double mx = sx / (double)k, my = sy / (double)k;
    double cxx = sxx / (double)k - mx * mx, cyy = syy / (double)k - my * my, cxy = sxy / (double)k - mx * my;
    if (!(cxx > 0 && cyy > 0)) return NAN;
    return cxy / sqrt(cxx * cyy);
}
