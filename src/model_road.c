/* model_road.c — the road under every tyre of one run (model.h,
 * model_road; vrsh-model(7), ROAD INPUT): a vehicle without footprints
 * reads both tracks at each tyre unit's x, a vehicle with footprints tyre
 * by tyre.  Every value is road_eval's, to the last bit (tested in
 * tests/c/test_lanes_road.c); lanes.c reads the same for four runs at once. */
#include "model.h"
#include "vmath.h"
#include <string.h>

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

/* a road's numbers in locals (the stores could alias any double read
 * through a pointer) */
typedef struct RoadNums {
    double inv_dx, dx, umax;
    v2d hend;
    const double *cf;
} RoadNums;

VMATH_INLINE RoadNums road_nums(const Road *road)
{
    return (RoadNums){ road->inv_dx, road->dx, (double)(long long)(road->n - 1),
                       { road->h[0][road->n - 1], road->h[1][road->n - 1] }, road->cf };
}

/* road_eval2 at x, inline: both tracks in one pair of doubles */
VMATH_INLINE void eval_pair(const RoadNums *R, double x, v2d *h, v2d *dh)
{
    if (!(x > 0.0)) {
        *h = *dh = (v2d){ 0.0, 0.0 };
        return;
    }
    double uu = x * R->inv_dx;
    if (uu >= R->umax) {
        *h = R->hend;
        *dh = (v2d){ 0.0, 0.0 };
        return;
    }
    long long i = (long long)uu;
    double tt = (uu - (double)i) * R->dx;
    const double *c = R->cf + 8 * i;
    /* each coefficient of the two tracks side by side (road.h) */
    v2d c0, c1, c2, c3;
    memcpy(&c0, c, sizeof c0); memcpy(&c1, c + 2, sizeof c1);
    memcpy(&c2, c + 4, sizeof c2); memcpy(&c3, c + 6, sizeof c3);
    v2d T = { tt, tt }, T3 = T * 3.0;
    *h = c0 + T * (c1 + T * (c2 + T * c3));
    *dh = c1 + T * (2.0 * c2 + T3 * c3);
}

/* unit u's tyres from the pair h, hd at its x (track 0, track 1) */
VMATH_INLINE void put_pair(const Vehicle *v, int u, v2d h, v2d hd, double *r, double *rd, ptrdiff_t stride)
{
    const int k = v->tu[u].e;
    if (v->ttrack[k]) {   /* the unit's first tyre on track 1 */
        h = __builtin_shuffle(h, (v2i){ 1, 0 });
        hd = __builtin_shuffle(hd, (v2i){ 1, 0 });
    }
    r[k * stride] = h[0]; rd[k * stride] = hd[0];
    if (v->tu[u].pair) { r[(k + 1) * stride] = h[1]; rd[(k + 1) * stride] = hd[1]; }
}

/* put_pair for road_plain2: unit u's tyres at both times from h, hd (track
 * 0 and 1 at the first time, track 0 and 1 at the second); a pair's two
 * tyres, consecutive in ModelRoad, as one store of two at each time */
VMATH_INLINE void put_pair2(const Vehicle *v, int u, vlane h, vlane hd, ModelRoad *a, ModelRoad *b)
{
    const int k = v->tu[u].e;
    if (v->ttrack[k]) {   /* the unit's first tyre on track 1 */
        h = __builtin_shuffle(h, (vmask){ 1, 0, 3, 2 });
        hd = __builtin_shuffle(hd, (vmask){ 1, 0, 3, 2 });
    }
    if (v->tu[u].pair) {
        v2d ha = __builtin_shufflevector(h, h, 0, 1), hb = __builtin_shufflevector(h, h, 2, 3);
        v2d da = __builtin_shufflevector(hd, hd, 0, 1), db = __builtin_shufflevector(hd, hd, 2, 3);
        memcpy(a->r + k, &ha, sizeof ha); memcpy(a->rd + k, &da, sizeof da);
        memcpy(b->r + k, &hb, sizeof hb); memcpy(b->rd + k, &db, sizeof db);
    } else {
        a->r[k] = h[0]; a->rd[k] = hd[0];
        b->r[k] = h[2]; b->rd[k] = hd[2];
    }
}

/* every unit of a vehicle without footprints, both tracks at its x.  The
 * AVX2 build's three-operand instructions save a sixth of the SSE2 build's. */
VMATH_CLONES
static void road_plain(const Model *m, double t, double *r, double *rd, ptrdiff_t stride)
{
    const Vehicle *v = m->veh;
    const RoadNums R = road_nums(m->road);
    const double V = m->v, vt = V * t;
    for (int u = 0; u < v->ntunit; u++) {
        v2d h, dh;
        eval_pair(&R, vt - v->toff[v->tu[u].e], &h, &dh);
        put_pair(v, u, h, V * dh, r, rd, stride);
    }
}

/* road_plain at two times: where both x of a unit lie on the road (the
 * rule, away from its ends) their four cubics (two tracks at each x) share
 * the vector operations, each lane computed as road_eval2 computes it */
VMATH_CLONES
static void road_plain2(const Model *m, double ta, double tb, ModelRoad *a, ModelRoad *b)
{
    const Vehicle *v = m->veh;
    const RoadNums R = road_nums(m->road);
    const double V = m->v, vta = V * ta, vtb = V * tb;
    const vlane VV = { V, V, V, V };
    for (int u = 0; u < v->ntunit; u++) {
        const int k = v->tu[u].e;
        const double xa = vta - v->toff[k], xb = vtb - v->toff[k];
        const double ua = xa * R.inv_dx, ub = xb * R.inv_dx;
        /* on the road: x > 0 and u < umax (u is no NaN when x > 0) */
        if (!(xa > 0.0 && xb > 0.0 && ua < R.umax && ub < R.umax)) {
            v2d h, dh;
            eval_pair(&R, xa, &h, &dh);
            put_pair(v, u, h, V * dh, a->r, a->rd, 1);
            eval_pair(&R, xb, &h, &dh);
            put_pair(v, u, h, V * dh, b->r, b->rd, 1);
            continue;
        }
        long long ia = (long long)ua, ib = (long long)ub;
        double tta = (ua - (double)ia) * R.dx, ttb = (ub - (double)ib) * R.dx;
        const double *pa = R.cf + 8 * ia, *pb = R.cf + 8 * ib;
        /* lanes: track 0 and 1 at xa, track 0 and 1 at xb; each piece's
         * halves (y, b of both tracks; c2, c3) are one load each */
        vlane la, ha, lb, hb;
        memcpy(&la, pa, sizeof la); memcpy(&ha, pa + 4, sizeof ha);
        memcpy(&lb, pb, sizeof lb); memcpy(&hb, pb + 4, sizeof hb);
        vlane c0 = __builtin_shuffle(la, lb, (vmask){ 0, 1, 4, 5 }), c1 = __builtin_shuffle(la, lb, (vmask){ 2, 3, 6, 7 });
        vlane c2 = __builtin_shuffle(ha, hb, (vmask){ 0, 1, 4, 5 }), c3 = __builtin_shuffle(ha, hb, (vmask){ 2, 3, 6, 7 });
        vlane T = { tta, tta, ttb, ttb }, T3 = T * 3.0;
        vlane h = c0 + T * (c1 + T * (c2 + T * c3));
        vlane hd = VV * (c1 + T * (2.0 * c2 + T3 * c3));
        put_pair2(v, u, h, hd, a, b);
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

void model_road2(const Model *m, double ta, double tb, ModelRoad *a, ModelRoad *b)
{
    if (m->road && m->veh->tplain) {
        road_plain2(m, ta, tb, a, b);
    } else {
        model_road(m, ta, a);
        model_road(m, tb, b);
    }
}
