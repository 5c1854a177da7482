/* vehicle.c — validation of a vehicle description and its compilation into
 * the flat arrays of a Vehicle (vrsh-model(7), THE DESCRIPTION and FRAME AND
 * KINEMATICS): DOFs body by body (z, theta, phi), one row of (dof, coef)
 * terms per link and tyre, automatic tracks and axle numbers, mirror pairs,
 * then the statics (statics.c). */
#include "vehicle.h"
#include "names.h"
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void vehdesc_init(VehDesc *d)
{
    memset(d, 0, sizeof *d);
    d->g = 9.81;
    d->vmu = 0.01;
}

void vehdesc_link_default(VehLink *l)
{
    memset(l, 0, sizeof *l);
    l->x = l->y = NAN;
    l->mu = l->friction = l->vmu = l->fd = NAN;
}

void vehdesc_tyre_default(VehTyre *t)
{
    memset(t, 0, sizeof *t);
    t->x = t->y = t->k = NAN;
    t->track = VEH_TRACK_AUTO;
}

static int fail(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
    return -1;
}

/* "links[3] ('2L')" */
static const char *where(char *buf, size_t len, const char *kind, int i, const char *name)
{
    snprintf(buf, len, "%s[%d] ('%s')", kind, i + 1, name);
    return buf;
}

/* rule checks: 0 or -1 with "<where>: <field> must be ... (got v)" */
static int need(int ok, char *err, size_t errlen, const char *w, const char *field, const char *rule,
                const char *unit, double v)
{
    if (ok) return 0;
    if (!isfinite(v) && !isnan(v))
        return fail(err, errlen, "%s: %s must be a finite number (got %g)", w, field, v);
    if (isnan(v)) return fail(err, errlen, "%s: %s is required (%s %s)", w, field, rule, unit);
    return fail(err, errlen, "%s: %s must be %s %s (got %g)", w, field, rule, unit, v);
}
#define POS(v) (isfinite(v) && (v) > 0.0)
#define NNG(v) (isfinite(v) && (v) >= 0.0)

static int find_body(const VehDesc *d, const char *name)
{
    for (int b = 0; b < d->nbody; b++)
        if (strcmp(d->body[b].name, name) == 0) return b;
    return -1;
}

static int body_not_found(const VehDesc *d, char *err, size_t errlen, const char *w, const char *role,
                          const char *name)
{
    const char *names[VEH_MAXBODY];
    for (int b = 0; b < d->nbody; b++) names[b] = d->body[b].name;
    char near[160];
    if (names_closest(name, names, sizeof names[0], d->nbody, 1, near, sizeof near))
        return fail(err, errlen, "%s: %s '%s' not found (did you mean '%s'?)", w, role, name, near);
    return fail(err, errlen, "%s: %s '%s' not found", w, role, name);
}

static int check_desc(const VehDesc *d, char *err, size_t errlen)
{
    char w[96];
    if (!POS(d->g)) return need(0, err, errlen, "vehicle", "g", ">", "0 m/s^2", d->g);
    if (!POS(d->vmu)) return need(0, err, errlen, "vehicle", "vmu", ">", "0 m/s", d->vmu);
    if (d->nbody < 1) return fail(err, errlen, "bodies: at least one body is needed");
    if (d->ntyre < 1) return fail(err, errlen, "tyres: at least one tyre is needed");
    for (int b = 0; b < d->nbody; b++) {
        const VehBody *B = &d->body[b];
        where(w, sizeof w, "bodies", b, B->name);
        if (!B->name[0]) return fail(err, errlen, "bodies[%d]: name is required", b + 1);
        for (int o = 0; o < b; o++)
            if (strcmp(d->body[o].name, B->name) == 0)
                return fail(err, errlen, "%s: duplicate name (also bodies[%d])", w, o + 1);
        if (need(POS(B->mass), err, errlen, w, "mass", ">", "0 kg", B->mass)) return -1;
        if (!isnan(B->Iy) && need(POS(B->Iy), err, errlen, w, "Iy", ">", "0 kg m^2", B->Iy)) return -1;
        if (!isnan(B->Ix) && need(POS(B->Ix), err, errlen, w, "Ix", ">", "0 kg m^2", B->Ix)) return -1;
        if (need(isfinite(B->x), err, errlen, w, "x", "a finite number,", "m", B->x)) return -1;
    }
    for (int e = 0; e < d->nlink; e++) {
        const VehLink *l = &d->link[e];
        where(w, sizeof w, "links", e, l->name);
        for (int o = 0; o < e && l->name[0]; o++)
            if (strcmp(d->link[o].name, l->name) == 0)
                return fail(err, errlen, "%s: duplicate name (also links[%d])", w, o + 1);
        if (!l->upper[0]) return fail(err, errlen, "%s: upper body is required", w);
        if (!l->lower[0]) return fail(err, errlen, "%s: lower body is required", w);
        if (find_body(d, l->upper) < 0) return body_not_found(d, err, errlen, w, "upper body", l->upper);
        if (find_body(d, l->lower) < 0) return body_not_found(d, err, errlen, w, "lower body", l->lower);
        if (strcmp(l->upper, l->lower) == 0)
            return fail(err, errlen, "%s: upper and lower are the same body '%s'", w, l->upper);
        if (need(isfinite(l->x), err, errlen, w, "x", "a finite number,", "m", l->x)) return -1;
        if (need(isfinite(l->y), err, errlen, w, "y", "a finite number,", "m", l->y)) return -1;
        if (need(NNG(l->k), err, errlen, w, "k", ">=", "0 N/m", l->k)) return -1;
        if (need(NNG(l->c), err, errlen, w, "c", ">=", "0 N s/m", l->c)) return -1;
        if (!isnan(l->mu) && !isnan(l->friction))
            return fail(err, errlen, "%s: give mu or friction, not both", w);
        if (!isnan(l->mu) && need(NNG(l->mu), err, errlen, w, "mu", ">=", "0", l->mu)) return -1;
        if (!isnan(l->friction) && need(NNG(l->friction), err, errlen, w, "friction", ">=", "0 N", l->friction))
            return -1;
        if (!isnan(l->vmu) && need(POS(l->vmu), err, errlen, w, "vmu", ">", "0 m/s", l->vmu)) return -1;
        if (need(NNG(l->kbs), err, errlen, w, "kbs", ">=", "0 N/m", l->kbs)) return -1;
        if (!isnan(l->fd) && need(POS(l->fd) || (d->fd_zero_ok && l->fd == 0.0), err, errlen, w, "fd", ">", "0 m", l->fd)) return -1;
        if (l->kbs > 0 && isnan(l->fd))
            return fail(err, errlen, "%s: fd (the clearance before the bump stop, m) is required when kbs > 0", w);
    }
    for (int t = 0; t < d->ntyre; t++) {
        const VehTyre *T = &d->tyre[t];
        where(w, sizeof w, "tyres", t, T->name);
        for (int o = 0; o < t && T->name[0]; o++)
            if (strcmp(d->tyre[o].name, T->name) == 0)
                return fail(err, errlen, "%s: duplicate name (also tyres[%d])", w, o + 1);
        if (!T->body[0]) return fail(err, errlen, "%s: body is required", w);
        if (find_body(d, T->body) < 0) return body_not_found(d, err, errlen, w, "body", T->body);
        if (need(isfinite(T->x), err, errlen, w, "x", "a finite number,", "m", T->x)) return -1;
        if (need(isfinite(T->y), err, errlen, w, "y", "a finite number,", "m", T->y)) return -1;
        if (need(POS(T->k), err, errlen, w, "k", ">", "0 N/m", T->k)) return -1;
        if (need(NNG(T->c), err, errlen, w, "c", ">=", "0 N s/m", T->c)) return -1;
        if (need(NNG(T->footprint), err, errlen, w, "footprint", ">=", "0 m", T->footprint)) return -1;
        if (T->track == VEH_TRACK_AUTO && T->y == 0.0)
            return fail(err, errlen, "%s: track (\"left\" or \"right\") is required when y = 0", w);
        if (T->axle < 0) return fail(err, errlen, "%s: axle must be a whole number >= 1 (got %d)", w, T->axle);
    }
    return 0;
}

/* the row of point (x, y) on body b: z, (X_B - x) theta, y phi; sign s */
static int point_row(const Vehicle *v, int b, double x, double y, double s, int *dof, double *coef)
{
    int n = 0;
    double c[3] = { 1.0, v->desc.body[b].x - x, y };
    for (int k = 0; k < 3; k++) {
        int i = v->body_dof[b][k];
        if (i < 0 || c[k] == 0.0) continue;
        dof[n] = i;
        coef[n] = s * c[k];
        n++;
    }
    return n;
}

/* tyres: tracks by the sign of y; axles walking front to back over every
 * tyre (a tyre within 1 mm of the front-most tyre of the current axle joins
 * it), then an explicit axle replaces that tyre's number only */
static int number_axles(Vehicle *v, char *err, size_t errlen)
{
    VehDesc *d = &v->desc;
    int order[VEH_MAXTYRE], n = 0, walk[VEH_MAXTYRE];
    for (int t = 0; t < d->ntyre; t++) {
        if (d->tyre[t].track == VEH_TRACK_AUTO) d->tyre[t].track = d->tyre[t].y > 0 ? 0 : 1;
        order[n++] = t;
    }
    /* stable insertion sort by x */
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && d->tyre[order[j]].x < d->tyre[order[j - 1]].x; j--) {
            int s = order[j]; order[j] = order[j - 1]; order[j - 1] = s;
        }
    int axle = 0;
    double front = -INFINITY;
    for (int i = 0; i < n; i++) {
        const VehTyre *T = &d->tyre[order[i]];
        if (axle == 0 || !(T->x - front <= 1e-3)) { axle++; front = T->x; }
        walk[order[i]] = axle;
    }
    for (int t = 0; t < d->ntyre; t++)
        if (d->tyre[t].axle == 0) d->tyre[t].axle = walk[t];
    int maxa = 0;
    for (int t = 0; t < d->ntyre; t++) if (d->tyre[t].axle > maxa) maxa = d->tyre[t].axle;
    for (int a = 1; a <= maxa; a++) {
        int used = 0;
        for (int t = 0; t < d->ntyre && !used; t++) used = d->tyre[t].axle == a;
        if (!used)
            return fail(err, errlen, "tyres: no tyre has axle number %d (axles are numbered 1 .. %d without gaps)",
                        a, maxa);
    }
    v->naxle = maxa;
    return 0;
}

static int same_row(int na, const int *da, const double *ca, int nb, const int *db, const double *cb,
                    const Vehicle *v)
{
    if (na != nb) return 0;
    for (int j = 0; j < na; j++) {
        if (da[j] != db[j]) return 0;
        double want = v->dof_kind[da[j]] == DOF_PHI ? -ca[j] : ca[j];
        if (cb[j] != want) return 0;
    }
    return 1;
}

/* split row (n, dof, coef) into the Z and P terms of unit u */
static void unit_row(const Vehicle *v, VehUnit *u, int n, const int *dof, const double *coef)
{
    /* padding terms (dof 0, coef 0) add exactly 0: the loops have fixed lengths */
    for (int j = 0; j < 4; j++) { u->zd[j] = 0; u->zc[j] = 0.0; }
    for (int j = 0; j < 2; j++) { u->pd[j] = 0; u->pc[j] = 0.0; }
    u->nz = u->np = 0;
    for (int j = 0; j < n; j++)
        if (v->dof_kind[dof[j]] == DOF_PHI) { u->pd[u->np] = dof[j]; u->pc[u->np] = coef[j]; u->np++; }
        else { u->zd[u->nz] = dof[j]; u->zc[u->nz] = coef[j]; u->nz++; }
}

static void find_pairs(Vehicle *v)
{
    const VehDesc *d = &v->desc;
    v->nlunit = 0;
    for (int e = 0; e < v->nlink; e++) {
        int pair = 0;
        if (e + 1 < v->nlink) {
            int f = e + 1;
            const VehLink *a = &d->link[e], *b = &d->link[f];
            pair = a->y != 0.0 && a->y == -b->y && same_row(v->lnt[e], v->ldof[e], v->lcoef[e], v->lnt[f],
                                                            v->ldof[f], v->lcoef[f], v)
                && v->lk[e] == v->lk[f] && v->lc[e] == v->lc[f] && v->lfr[e] == v->lfr[f]
                && v->linv_vmu[e] == v->linv_vmu[f] && v->lkbs[e] == v->lkbs[f] && v->lfd[e] == v->lfd[f];
        }
        VehUnit *U = &v->lu[v->nlunit];
        memset(U, 0, sizeof *U);
        U->e = e;
        U->pair = pair;
        unit_row(v, U, v->lnt[e], v->ldof[e], v->lcoef[e]);
        U->k = v->lk[e]; U->c = v->lc[e]; U->fr = v->lfr[e]; U->inv_vmu = v->linv_vmu[e];
        U->kbs = v->lkbs[e]; U->fd = v->lfd[e];
        v->lunit[v->nlunit] = e;
        v->lpair[v->nlunit] = pair;
        v->nlunit++;
        if (pair) e++;
    }
    v->ntunit = 0;
    for (int t = 0; t < v->ntyre; t++) {
        int pair = 0;
        if (t + 1 < v->ntyre) {
            int u = t + 1;
            const VehTyre *a = &d->tyre[t], *b = &d->tyre[u];
            pair = a->y == -b->y && a->track != b->track && a->axle == b->axle
                && same_row(v->tnt[t], v->tdof[t], v->tcoef[t], v->tnt[u], v->tdof[u], v->tcoef[u], v)
                && v->tk[t] == v->tk[u] && v->tc[t] == v->tc[u] && v->toff[t] == v->toff[u]
                && v->tL[t] == v->tL[u] && v->tFS[t] == v->tFS[u];
        }
        VehUnit *U = &v->tu[v->ntunit];
        memset(U, 0, sizeof *U);
        U->e = t;
        U->pair = pair;
        unit_row(v, U, v->tnt[t], v->tdof[t], v->tcoef[t]);
        U->k = v->tk[t]; U->c = v->tc[t];
        U->FS[0] = v->tFS[t]; U->dS[0] = v->tdS[t];
        if (pair) { U->FS[1] = v->tFS[t + 1]; U->dS[1] = v->tdS[t + 1]; }
        v->tunit[v->ntunit] = t;
        v->tpair[v->ntunit] = pair;
        v->ntunit++;
        if (pair) t++;
    }
}

/* the gather lists of J^T F (see Vehicle): for each DOF, its terms in
 * unit order; links push down on their rows (-coef), tyres up (+coef) */
static void build_gather(Vehicle *v)
{
    int n = 0;
    for (int i = 0; i < v->ndof; i++) {
        v->gstart[i] = n;
        for (int kind = 0; kind < 2; kind++) {
            const VehUnit *U = kind == 0 ? v->lu : v->tu;
            int nu = kind == 0 ? v->nlunit : v->ntunit, base = kind == 0 ? 0 : v->nlunit;
            double sign = kind == 0 ? -1.0 : 1.0;
            for (int u = 0; u < nu; u++) {
                for (int j = 0; j < U[u].nz; j++)
                    if (U[u].zd[j] == i) { v->gslot[n] = 2 * (base + u); v->gcoef[n] = sign * U[u].zc[j]; n++; }
                for (int j = 0; j < U[u].np; j++)
                    if (U[u].pd[j] == i) { v->gslot[n] = 2 * (base + u) + 1; v->gcoef[n] = sign * U[u].pc[j]; n++; }
            }
        }
    }
    v->gstart[v->ndof] = n;
    v->zslot = 2 * (v->nlunit + v->ntunit);
    int most = 0;
    for (int i = 0; i < v->ndof; i++)
        if (v->gstart[i + 1] - v->gstart[i] > most) most = v->gstart[i + 1] - v->gstart[i];
    v->gw = most <= 3 ? 3 : most == 4 ? 4 : 0;
    for (int i = 0; i < v->ndof && v->gw; i++) {
        int m = v->gstart[i + 1] - v->gstart[i];
        for (int j = 0; j < 4; j++) {
            v->gpslot[i][j] = j < m ? v->gslot[v->gstart[i] + j] : v->zslot;
            v->gpcoef[i][j] = j < m ? v->gcoef[v->gstart[i] + j] * v->inv_mass[i] : 0.0;
        }
    }
}

static void fill_group(VehGroup *G, const VehUnit *U, int n)
{
    memset(G, 0, sizeof *G);
    G->allpair = G->fric01 = 1;
    for (int j = 0; j < VEH_GU; j++) {
        G->fd[j] = INFINITY;
        if (j >= n) continue;
        const VehUnit *u = &U[j];
        for (int t = 0; t < 4; t++) { G->zd[t][j] = u->zd[t]; G->zq[t][j] = 2 * u->zd[t]; G->zc[t][j] = u->zc[t]; }
        for (int t = 0; t < 2; t++) {
            G->pd[t][j] = u->pd[t]; G->pq[t][j] = 2 * u->pd[t]; G->pc[t][j] = u->pc[t];
            G->FS[t][j] = u->FS[t]; G->dS[t][j] = u->dS[t];
        }
        G->k[j] = u->k; G->c[j] = u->c; G->fr[j] = u->fr; G->inv_vmu[j] = u->inv_vmu;
        G->kbs[j] = u->kbs; G->fd[j] = u->fd;
        G->e[j] = u->e;
        G->pairm[j] = u->pair ? -1 : 0;
        G->fric |= u->fr != 0.0;
        if (j >= 2 && u->fr != 0.0) G->fric01 = 0;
        G->pair |= u->pair;
        G->allpair &= u->pair;
    }
}

/* unit u's (link units, then tyre units) lane in model.c's rows of
 * vectors of Fa, Fb and Delta_a, Delta_b: vector 2g (a) or 2g + 1 (b) of
 * its group g */
static int group_lane(const Vehicle *v, int u, int second)
{
    int g = u < v->nlunit ? u / VEH_GU : v->nlgrp + (u - v->nlunit) / VEH_GU;
    int j = u < v->nlunit ? u % VEH_GU : (u - v->nlunit) % VEH_GU;
    return (2 * g + second) * VEH_GU + j;
}

/* gather slot (see Vehicle) in model.c's SR */
static int group_slot(const Vehicle *v, int slot)
{
    if (slot == v->zslot) return v->vzslot;
    int u = slot / 2;
    return slot + (u < v->nlunit ? 0 : 2 * (VEH_GU * v->nlgrp - v->nlunit));
}

/* 1 when term j of DOF group g reads two runs of two slots */
static int paired(const Vehicle *v, int g, int j)
{
    const int *s = v->vdslot[g][j];
    return s[1] == s[0] + 1 && s[3] == s[2] + 1;
}

/* the tyres as pairs of pairs, when every unit is a pair in element order
 * (and the road read four elements at a time stays within ModelRoad) */
static void build_tpairs(Vehicle *v)
{
    v->ntpair = 0;
    v->tz1 = -1;
    for (int u = 0; u < v->ntunit; u++)
        if (!v->tu[u].pair || v->tu[u].e != 2 * u) return;
    int np = (v->ntunit + 1) / 2;
    if (v->ntunit == 0 || 2 * v->ntunit != v->ntyre || VEH_GU * np > VEH_MAXTYRE) return;
    v->ntpair = np;
    v->tz1 = v->tu[0].zd[1];
    for (int u = 0; u < v->ntunit; u++) if (v->tu[u].zd[1] != v->tz1) v->tz1 = -1;
    if (v->ntunit % 2 && v->tz1 != 0) v->tz1 = -1;   /* the padding unit's is 0 */
    for (int h = 0; h < np; h++) {
        VehTPair *P = &v->tp[h];
        memset(P, 0, sizeof *P);
        for (int j = 0; j < 2 && 2 * h + j < v->ntunit; j++) {
            const VehUnit *U = &v->tu[2 * h + j];
            P->zd[0][j] = U->zd[0]; P->zd[1][j] = U->zd[1]; P->pd[j] = U->pd[0];
            P->zq[0][j] = 2 * U->zd[0]; P->zq[1][j] = 2 * U->zd[1]; P->pq[j] = 2 * U->pd[0];
            for (int s = 0; s < 2; s++) {
                int l = 2 * j + s;
                P->zc[0][l] = U->zc[0]; P->zc[1][l] = U->zc[1]; P->pc[l] = U->pc[0];
                P->k[l] = U->k; P->c[l] = U->c; P->FS[l] = U->FS[s]; P->dS[l] = U->dS[s];
            }
        }
    }
}

/* the groups and plans of model.c (see Vehicle) */
static void build_groups(Vehicle *v)
{
    v->nlgrp = (v->nlunit + VEH_GU - 1) / VEH_GU;
    build_tpairs(v);
    v->ntgrp = v->ntpair ? 0 : (v->ntunit + VEH_GU - 1) / VEH_GU;
    for (int g = 0; g < v->nlgrp; g++) fill_group(&v->lg[g], v->lu + VEH_GU * g, v->nlunit - VEH_GU * g);
    for (int g = 0; g < v->ntgrp; g++) fill_group(&v->tg[g], v->tu + VEH_GU * g, v->ntunit - VEH_GU * g);
    v->vzslot = 2 * (v->nlgrp + v->ntgrp) * VEH_GU + VEH_GU * v->ntpair;
    for (int j = 0; j < v->gstart[v->ndof]; j++) v->vslot[j] = group_slot(v, v->gslot[j]);
    v->ndgrp = 0;
    if (v->gw) {
        for (int i = 0; i < v->ndof; i++)
            for (int j = 0; j < 4; j++) v->vpslot[i][j] = group_slot(v, v->gpslot[i][j]);
        if (v->ndof >= VEH_GU) v->ndgrp = (v->ndof + VEH_GU - 1) / VEH_GU;
    }
    v->vd2 = -1;
    if (v->ndgrp && v->ndof % VEH_GU == 2) {
        v->ndgrp--;
        v->vd2 = v->ndof - 2;
        for (int j = 0; j < 4; j++)
            for (int l = 0; l < 2; l++) {
                v->vd2slot[j][l] = v->vpslot[v->vd2 + l][j];
                v->vd2coef[j][l] = v->gpcoef[v->vd2 + l][j];
            }
    }
    for (int g = 0; g < v->ndgrp; g++) {
        v->vd[g] = VEH_GU * g < v->ndof - VEH_GU ? VEH_GU * g : v->ndof - VEH_GU;
        for (int j = 0; j < 4; j++)
            for (int l = 0; l < VEH_GU; l++) {
                v->vdslot[g][j][l] = v->vpslot[v->vd[g] + l][j];
                v->vdcoef[g][j][l] = v->gpcoef[v->vd[g] + l][j];
            }
        /* two padding slots in a row: the zeros' first two */
        for (int j = 0; j < 4; j++)
            for (int l = 0; l < VEH_GU; l += 2)
                if (v->vdslot[g][j][l] == v->vzslot && v->vdslot[g][j][l + 1] == v->vzslot)
                    v->vdslot[g][j][l + 1] = v->vzslot + 1;
    }
    /* the paired groups with two terms first, then the other paired ones
     * (the order of the groups is free: each writes its own DOFs) */
    v->npgrp = v->np2grp = 0;
    for (int pass = 0; pass < 2; pass++)
    for (int g = v->npgrp; g < v->ndgrp; g++) {
        int all = 1;
        for (int j = 0; j < v->gw; j++) all &= paired(v, g, j);
        for (int j = 2; j < v->gw && pass == 0; j++)
            for (int l = 0; l < VEH_GU; l++) all &= v->vdslot[g][j][l] >= v->vzslot;
        if (!all) continue;
        int d = v->vd[g], s[4][VEH_GU];
        double c[4][VEH_GU];
        memcpy(s, v->vdslot[g], sizeof s);
        memcpy(c, v->vdcoef[g], sizeof c);
        int p = v->npgrp++;
        v->vd[g] = v->vd[p];
        memcpy(v->vdslot[g], v->vdslot[p], sizeof s);
        memcpy(v->vdcoef[g], v->vdcoef[p], sizeof c);
        v->vd[p] = d;
        memcpy(v->vdslot[p], s, sizeof s);
        memcpy(v->vdcoef[p], c, sizeof c);
        if (pass == 0) v->np2grp = v->npgrp;
    }
    /* the tyre groups' own row: Fa, Fb of tyre group g at vectors 2g, 2g + 1
     * (the pairs of pairs: element order) */
    const int tl = 2 * VEH_GU * v->nlgrp;
    for (int u = 0; u < v->ntunit; u++) {
        const VehUnit *U = &v->tu[u];
        v->vft[U->e] = v->ntpair ? U->e : group_lane(v, v->nlunit + u, 0) - tl;
        if (U->pair) v->vft[U->e + 1] = v->ntpair ? U->e + 1 : group_lane(v, v->nlunit + u, 1) - tl;
    }
    int dl[VEH_MAXLINK];
    for (int u = 0; u < v->nlunit; u++) {
        dl[v->lu[u].e] = group_lane(v, u, 0);
        if (v->lu[u].pair) dl[v->lu[u].e + 1] = group_lane(v, u, 1);
    }
    for (int k = 0; k < v->nsusp; k++) v->vdl[k] = dl[v->susp_link[k]];
    /* then model.c keeps Delta in element order and copies D from it */
    v->vdrun = v->nsusp >= VEH_GU;
    for (int u = 0; u < v->nlunit; u++) v->vdrun &= v->lu[u].pair && v->lu[u].e == 2 * u;
    for (int k = 0; k < v->nsusp; k++) v->vdrun &= v->susp_link[k] == k;
}

Vehicle *vehicle_new(const VehDesc *src, char *err, size_t errlen)
{
    if (src->nbody > VEH_MAXBODY || src->nlink > VEH_MAXLINK || src->ntyre > VEH_MAXTYRE || src->nbody < 0
        || src->nlink < 0 || src->ntyre < 0) {
        fail(err, errlen, "too many elements (at most %d bodies, %d links, %d tyres)", VEH_MAXBODY, VEH_MAXLINK,
             VEH_MAXTYRE);
        return NULL;
    }
    if (check_desc(src, err, errlen) != 0) return NULL;
    Vehicle *v = calloc(1, sizeof *v);
    if (!v) { fail(err, errlen, "out of memory"); return NULL; }
    v->refs = 1;
    pthread_mutex_init(&v->lock, NULL);
    v->desc = *src;
    VehDesc *d = &v->desc;
    /* DOFs body by body: z, theta, phi */
    v->ndof = 0;
    v->weight = 0.0;
    for (int b = 0; b < d->nbody; b++) {
        const VehBody *B = &d->body[b];
        double inert[3] = { B->mass, B->Iy, B->Ix };
        for (int k = 0; k < 3; k++) {
            v->body_dof[b][k] = -1;
            if (isnan(inert[k])) continue;
            v->body_dof[b][k] = v->ndof;
            v->dof_body[v->ndof] = b;
            v->dof_kind[v->ndof] = k;
            v->inv_mass[v->ndof] = 1.0 / inert[k];
            v->ndof++;
        }
        v->weight += B->mass * d->g;
    }
    v->nstate = 2 * v->ndof;
    if (!isfinite(v->weight)) {
        fail(err, errlen, "the weight overflows (masses and g must be of a physical size)");
        vehicle_unref(v);
        return NULL;
    }
    /* links: Delta = w_lower - w_upper */
    v->nlink = d->nlink;
    for (int e = 0; e < d->nlink; e++) {
        VehLink *l = &d->link[e];
        if (!l->name[0]) snprintf(l->name, sizeof l->name, "%d", e + 1);
        int lo = find_body(d, l->lower), up = find_body(d, l->upper);
        int n = point_row(v, lo, l->x, l->y, 1.0, v->ldof[e], v->lcoef[e]);
        n += point_row(v, up, l->x, l->y, -1.0, v->ldof[e] + n, v->lcoef[e] + n);
        v->lnt[e] = n;
        v->lk[e] = l->k;
        v->lc[e] = l->c;
        v->linv_vmu[e] = 1.0 / (isnan(l->vmu) ? d->vmu : l->vmu);
        v->lkbs[e] = l->kbs;
        v->lfd[e] = isnan(l->fd) ? INFINITY : l->fd;
    }
    for (int e = 0; e < d->nlink; e++)     /* names defaulted to the index may clash */
        for (int o = 0; o < e; o++)
            if (strcmp(d->link[o].name, d->link[e].name) == 0) {
                fail(err, errlen, "links[%d] ('%s'): duplicate name (also links[%d])", e + 1, d->link[e].name, o + 1);
                vehicle_unref(v);
                return NULL;
            }
    v->nsusp = 0;
    for (int e = 0; e < d->nlink; e++)
        if (d->link[e].kbs > 0 || !isnan(d->link[e].fd)) v->susp_link[v->nsusp++] = e;
    /* tyres */
    v->ntyre = d->ntyre;
    v->x0 = INFINITY;
    v->xlast = -INFINITY;
    for (int t = 0; t < d->ntyre; t++) {
        VehTyre *T = &d->tyre[t];
        if (!T->name[0]) snprintf(T->name, sizeof T->name, "%d", t + 1);
        if (T->x < v->x0) v->x0 = T->x;
        if (T->x > v->xlast) v->xlast = T->x;
    }
    for (int t = 0; t < d->ntyre; t++)
        for (int o = 0; o < t; o++)
            if (strcmp(d->tyre[o].name, d->tyre[t].name) == 0) {
                fail(err, errlen, "tyres[%d] ('%s'): duplicate name (also tyres[%d])", t + 1, d->tyre[t].name, o + 1);
                vehicle_unref(v);
                return NULL;
            }
    if (number_axles(v, err, errlen) != 0) { vehicle_unref(v); return NULL; }
    for (int t = 0; t < d->ntyre; t++) {
        const VehTyre *T = &d->tyre[t];
        v->tnt[t] = point_row(v, find_body(d, T->body), T->x, T->y, 1.0, v->tdof[t], v->tcoef[t]);
        v->tk[t] = T->k;
        v->tc[t] = T->c;
        v->toff[t] = T->x - v->x0;
        v->tL[t] = T->footprint;
        v->ttrack[t] = T->track;
        v->taxle[t] = T->axle - 1;
    }
    if (vehicle_statics(v, err, errlen) != 0) { vehicle_unref(v); return NULL; }
    for (int e = 0; e < d->nlink; e++) {
        const VehLink *l = &d->link[e];
        v->lfr[e] = !isnan(l->friction) ? l->friction : !isnan(l->mu) ? l->mu * v->S[e] : 0.0;
    }
    for (int a = 0; a < v->naxle; a++) v->axle_FS[a] = 0.0;
    for (int t = 0; t < d->ntyre; t++) v->axle_FS[v->taxle[t]] += v->tFS[t];
    find_pairs(v);
    v->tplain = 1;
    for (int t = 0; t < v->ntyre; t++) if (v->tL[t] != 0.0) v->tplain = 0;
    build_gather(v);
    build_groups(v);
    return v;
}

Vehicle *vehicle_ref(Vehicle *v)
{
    if (v) v->refs++;
    return v;
}

void vehicle_unref(Vehicle *v)
{
    if (!v || --v->refs > 0) return;
    pthread_mutex_destroy(&v->lock);
    free(v);
}

const char *vehicle_dof_name(const Vehicle *v, int dof, char *buf, size_t len)
{
    static const char *const kind[3] = { "z", "theta", "phi" };
    snprintf(buf, len, "%s.%s", v->desc.body[v->dof_body[dof]].name, kind[v->dof_kind[dof]]);
    return buf;
}

int vehicle_ncol(const Vehicle *v)
{
    return 1 + v->ntyre + v->nsusp + v->ndof;
}

const char *vehicle_column(const Vehicle *v, int col, char *buf, size_t len)
{
    if (col == 0) snprintf(buf, len, "t");
    else if ((col -= 1) < v->ntyre) snprintf(buf, len, "F%s", v->desc.tyre[col].name);
    else if ((col -= v->ntyre) < v->nsusp) snprintf(buf, len, "D%s", v->desc.link[v->susp_link[col]].name);
    else vehicle_dof_name(v, col - v->nsusp, buf, len);
    return buf;
}

int vehicle_column_index(const Vehicle *v, const char *name)
{
    char buf[VEH_NAMELEN * 2];
    for (int c = 0; c < vehicle_ncol(v); c++)
        if (strcmp(vehicle_column(v, c, buf, sizeof buf), name) == 0) return c;
    return -1;
}
