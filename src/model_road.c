/* model_road.c — the road under every tyre of one run (model.h,
 * model_road; vrsh-model(7), ROAD INPUT): a vehicle without footprints
 * reads both tracks at each tyre unit's x, a vehicle with footprints tyre
 * by tyre.  Every value is road_eval's, to the last bit (tested in
 * tests/c/test_lanes_road.c); lanes.c reads the same for four runs at once. */
#include "model.h"
#include <string.h>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(VRSH_NO_CLONES)
#define ROAD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define ROAD_CLONES
#endif

typedef double v2d __attribute__((vector_size(2 * sizeof(double))));
typedef long long v2i __attribute__((vector_size(2 * sizeof(long long))));

/* the road under tyre k at x: height and slope (footprint: the mean and its rate) */
static inline void tyre_road(const Vehicle *v, const Road *r, int k, double x, double *h, double *dh)
{
    double L = v->tL[k];
    if (L > 0.0) {
        double h1, h2, s;
        *h = road_integral(r, v->ttrack[k], x - 0.5 * L, x + 0.5 * L) / L;
        road_eval(r, v->ttrack[k], x + 0.5 * L, &h2, &s);
        road_eval(r, v->ttrack[k], x - 0.5 * L, &h1, &s);
        *dh = (h2 - h1) / L;
    } else {
        road_eval(r, v->ttrack[k], x, h, dh);
    }
}

/* a vehicle with footprints: tyre_road per tyre, but a mirror pair without
 * footprint reads both tracks at its one x */
static void road_general(const Model *m, double t, double *r, double *rd, ptrdiff_t stride)
{
    const Vehicle *v = m->veh;
    double vt = m->v * t;
    for (int u = 0; u < v->ntunit; u++) {
        int k = v->tu[u].e;
        double x = vt - v->toff[k], h[2], dh[2];
        if (v->tu[u].pair && v->tL[k] == 0.0) {
            road_eval2(m->road, x, &h[0], &dh[0], &h[1], &dh[1]);
            int s = v->ttrack[k];
            r[k * stride] = h[s]; rd[k * stride] = m->v * dh[s];
            r[(k + 1) * stride] = h[1 - s]; rd[(k + 1) * stride] = m->v * dh[1 - s];
        } else {
            for (int j = 0; j <= v->tu[u].pair; j++) {
                tyre_road(v, m->road, k + j, x, &h[0], &dh[0]);
                r[(k + j) * stride] = h[0];
                rd[(k + j) * stride] = m->v * dh[0];
            }
        }
    }
}

/* every unit of a vehicle without footprints: road_eval2 inline, both
 * tracks in one pair of doubles, with the road's numbers in locals (the
 * stores could alias any double read through a pointer).  The AVX2 build's
 * three-operand instructions save a sixth of the SSE2 build's. */
ROAD_CLONES
static void road_plain(const Model *m, double t, double *r, double *rd, ptrdiff_t stride)
{
    const Vehicle *v = m->veh;
    const Road *road = m->road;
    const double V = m->v, vt = V * t;
    const double inv_dx = road->inv_dx, dx = road->dx, umax = (double)(long long)(road->n - 1);
    const v2d hend = { road->h[0][road->n - 1], road->h[1][road->n - 1] };
    const double *cf = road->cf;
    for (int u = 0; u < v->ntunit; u++) {
        const int k = v->tu[u].e;
        double x = vt - v->toff[k];
        v2d h, dh;
        if (!(x > 0.0)) {
            h = dh = (v2d){ 0.0, 0.0 };
        } else {
            double uu = x * inv_dx;
            if (uu >= umax) {
                h = hend;
                dh = (v2d){ 0.0, 0.0 };
            } else {
                long long i = (long long)uu;
                double tt = (uu - (double)i) * dx;
                const double *c = cf + 8 * i;
                /* each coefficient of the two tracks side by side (road.h) */
                v2d c0, c1, c2, c3;
                memcpy(&c0, c, sizeof c0); memcpy(&c1, c + 2, sizeof c1);
                memcpy(&c2, c + 4, sizeof c2); memcpy(&c3, c + 6, sizeof c3);
                v2d T = { tt, tt }, T3 = T * 3.0;
                h = c0 + T * (c1 + T * (c2 + T * c3));
                dh = c1 + T * (2.0 * c2 + T3 * c3);
            }
        }
        v2d hd = V * dh;
        if (v->ttrack[k]) {   /* the unit's first tyre on track 1 */
            h = __builtin_shuffle(h, (v2i){ 1, 0 });
            hd = __builtin_shuffle(hd, (v2i){ 1, 0 });
        }
        r[k * stride] = h[0]; rd[k * stride] = hd[0];
        if (v->tu[u].pair) { r[(k + 1) * stride] = h[1]; rd[(k + 1) * stride] = hd[1]; }
    }
}

void model_road_strided(const Model *m, double t, double *r, double *rd, ptrdiff_t stride)
{
    const Vehicle *v = m->veh;
    if (!m->road) {
        for (int k = 0; k < v->ntyre; k++) r[k * stride] = rd[k * stride] = 0.0;
    } else if (v->tplain) {
        road_plain(m, t, r, rd, stride);
    } else {
        road_general(m, t, r, rd, stride);
    }
}

void model_road(const Model *m, double t, ModelRoad *in)
{
    model_road_strided(m, t, in->r, in->rd, 1);
}
