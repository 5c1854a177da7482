/* record_minima.c — the smallest axle load ratio of a record, whole and in
 * blocks (record_minima.h).  One pass over the rows, a chunk at a time. */
#include "record_minima.h"
#include "vehicle.h"
#include <math.h>

size_t record_axle_minima(const SimResult *res, const int *axles, int na, size_t block,
                          double *whole, double *blocks)
{
    const Vehicle *v = res->veh;
    const SimRecord *r = &res->rec;
    /* the record columns of each axle's tyres (column 0 is t) and its load */
    int col[VEH_MAXTYRE][VEH_MAXTYRE], ncol[VEH_MAXTYRE];
    double Fs[VEH_MAXTYRE];
    for (int i = 0; i < na; i++) {
        ncol[i] = 0;
        for (int k = 0; k < v->ntyre; k++)
            if (v->taxle[k] == axles[i]) col[i][ncol[i]++] = 1 + k;
        Fs[i] = res->axle[axles[i]].Fs;
    }
    size_t nb = block ? r->n / block : 0, b = 0, inb = 0;
    double all = HUGE_VAL, m = HUGE_VAL;
    for (size_t row = 0; row < r->n; row++) {
        const double *p = r->chunk[row / r->chunk_rows] + (row % r->chunk_rows) * (size_t)r->ncol;
        double x = 0.0;
        for (int i = 0; i < na; i++) {
            double s = ncol[i] ? p[col[i][0]] : 0.0;
            for (int j = 1; j < ncol[i]; j++) s += p[col[i][j]];
            double q = s / Fs[i];
            x = i == 0 ? q : (x < q ? x : q);
        }
        if (x < all) all = x;
        if (b < nb) {
            if (x < m) m = x;
            if (++inb == block) { blocks[b++] = m; m = HUGE_VAL; inb = 0; }
        }
    }
    *whole = all;
    return nb;
}
