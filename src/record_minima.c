/* record_minima.c — the smallest axle load ratio, whole and in blocks
 * (record_minima.h): one function takes a sample's tyre forces, fed by a
 * record's rows or by sim_run's on_sample hook, so both give the same bits. */
#include "record_minima.h"
#include "vehicle.h"
#include <math.h>
#include <stdlib.h>

void axle_minima_init(AxleMinima *a, const Vehicle *v, const int *axles, int na, size_t block)
{
    a->na = na;
    int n = 0;
    for (int i = 0; i < na; i++) {
        a->axle[i] = axles[i];
        a->first[i] = n;
        for (int k = 0; k < v->ntyre && n < VEH_MAXTYRE; k++)
            if (v->taxle[k] == axles[i]) a->tyre[n++] = k;
        a->Fs[i] = v->axle_FS[axles[i]];
    }
    a->first[na] = n;
    a->block = block;
    a->inb = a->nb = a->cap = 0;
    a->whole = a->m = HUGE_VAL;
    a->blocks = NULL;
    a->oom = 0;
}

void axle_minima_free(AxleMinima *a)
{
    free(a->blocks);
    a->blocks = NULL;
    a->nb = a->cap = 0;
}

/* one sample: F[k] the force of tyre k */
static void add(AxleMinima *a, const double *F, int grow)
{
    double x = 0.0;
    for (int i = 0; i < a->na; i++) {
        /* from the first tyre's force, not 0 + it (every axle has a tyre) */
        double s = F[a->tyre[a->first[i]]];
        for (int j = a->first[i] + 1; j < a->first[i + 1]; j++) s += F[a->tyre[j]];
        double q = s / a->Fs[i];
        x = i == 0 ? q : (x < q ? x : q);
    }
    if (x < a->whole) a->whole = x;
    if (!a->block) return;
    if (x < a->m) a->m = x;
    if (++a->inb < a->block) return;
    if (a->nb == a->cap) {
        size_t cap = a->cap ? 2 * a->cap : 1024;
        double *b = grow ? realloc(a->blocks, cap * sizeof *b) : NULL;
        if (!b) { a->oom = 1; a->m = HUGE_VAL; a->inb = 0; return; }
        a->blocks = b;
        a->cap = cap;
    }
    a->blocks[a->nb++] = a->m;
    a->m = HUGE_VAL;
    a->inb = 0;
}

void axle_minima_sample(void *ctx, double t, const double *FT, const double *D, const double *y)
{
    (void)t; (void)D; (void)y;
    add(ctx, FT, 1);
}

size_t record_axle_minima(const SimResult *res, const int *axles, int na, size_t block,
                          double *whole, double *blocks)
{
    const SimRecord *r = &res->rec;
    AxleMinima a;
    axle_minima_init(&a, res->veh, axles, na, block);
    /* the caller's buffer holds exactly the n / block full blocks */
    a.blocks = blocks;
    a.cap = block ? r->n / block : 0;
    for (size_t row = 0; row < r->n; row++)
        add(&a, r->chunk[row / r->chunk_rows] + (row % r->chunk_rows) * (size_t)r->ncol + 1, 0);
    *whole = a.whole;
    return a.nb;
}
