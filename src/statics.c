/* statics.c — static equilibrium of a vehicle (vrsh-model(7), STATIC
 * EQUILIBRIUM): K u = f with every link and tyre a linear spring, solved by
 * Cholesky (GSL) on K scaled to unit diagonal, with two steps of iterative
 * refinement on a long-double residual so that the loads satisfy equilibrium
 * to rounding.  A K that is not positive definite is a mechanism: the error
 * names the first DOF at which the leading block becomes singular.  Mirror
 * pairs of elements are assembled pairwise, so a symmetric vehicle has
 * exactly symmetric loads. */
#include "vehicle.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

static int mirrored(const Vehicle *v, int na, const int *da, const double *ca, int nb, const int *db,
                    const double *cb)
{
    if (na != nb) return 0;
    for (int j = 0; j < na; j++) {
        if (da[j] != db[j]) return 0;
        if (cb[j] != (v->dof_kind[da[j]] == DOF_PHI ? -ca[j] : ca[j])) return 0;
    }
    return 1;
}

/* K += k a^T a (+ k b^T b for a pair, summed first) */
static void add_spring(gsl_matrix *K, double k, int n, const int *da, const double *ca, const int *db,
                       const double *cb)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double s = k * ca[i] * ca[j];
            if (db) s += k * cb[i] * cb[j];
            *gsl_matrix_ptr(K, (size_t)da[i], (size_t)da[j]) += s;
        }
}

static double min_eig(const gsl_matrix *A, size_t n, gsl_vector *ev, gsl_matrix *tmp)
{
    gsl_eigen_symm_workspace *w = gsl_eigen_symm_alloc(n);   /* its size must be the block's */
    if (!w) return -1.0;
    gsl_matrix_const_view a = gsl_matrix_const_submatrix(A, 0, 0, n, n);
    gsl_matrix_view t = gsl_matrix_submatrix(tmp, 0, 0, n, n);
    gsl_vector_view e = gsl_vector_subvector(ev, 0, n);
    gsl_matrix_memcpy(&t.matrix, &a.matrix);
    int st = gsl_eigen_symm(&t.matrix, &e.vector, w);
    gsl_eigen_symm_free(w);
    if (st != GSL_SUCCESS) return -1.0;
    return gsl_vector_min(&e.vector);
}

static double row_value(int n, const int *d, const double *c, const double *u)
{
    double s = 0.0;
    for (int j = 0; j < n; j++) s += c[j] * u[d[j]];
    return s;
}

int vehicle_statics(Vehicle *v, char *err, size_t errlen)
{
    gsl_set_error_handler_off();
    size_t n = (size_t)v->ndof;
    const VehDesc *d = &v->desc;
    int rc = -1;
    gsl_matrix *K = gsl_matrix_calloc(n, n), *Ks = gsl_matrix_alloc(n, n), *tmp = gsl_matrix_alloc(n, n);
    gsl_vector *f = gsl_vector_calloc(n), *u = gsl_vector_alloc(n), *r = gsl_vector_alloc(n);
    gsl_vector *du = gsl_vector_alloc(n), *sc = gsl_vector_alloc(n), *ev = gsl_vector_alloc(n);
    if (!K || !Ks || !tmp || !f || !u || !r || !du || !sc || !ev) {
        snprintf(err, errlen, "out of memory");
        goto done;
    }
    for (int e = 0; e < v->nlink; e++) {
        int pair = e + 1 < v->nlink && v->lk[e] == v->lk[e + 1]
            && mirrored(v, v->lnt[e], v->ldof[e], v->lcoef[e], v->lnt[e + 1], v->ldof[e + 1], v->lcoef[e + 1]);
        add_spring(K, v->lk[e], v->lnt[e], v->ldof[e], v->lcoef[e], pair ? v->ldof[e + 1] : NULL,
                   pair ? v->lcoef[e + 1] : NULL);
        if (pair) e++;
    }
    for (int t = 0; t < v->ntyre; t++) {
        int pair = t + 1 < v->ntyre && v->tk[t] == v->tk[t + 1]
            && mirrored(v, v->tnt[t], v->tdof[t], v->tcoef[t], v->tnt[t + 1], v->tdof[t + 1], v->tcoef[t + 1]);
        add_spring(K, v->tk[t], v->tnt[t], v->tdof[t], v->tcoef[t], pair ? v->tdof[t + 1] : NULL,
                   pair ? v->tcoef[t + 1] : NULL);
        if (pair) t++;
    }
    for (int b = 0; b < d->nbody; b++)
        gsl_vector_set(f, (size_t)v->body_dof[b][DOF_Z], -d->body[b].mass * d->g);
    /* scale to unit diagonal; a zero diagonal stays 0 (that DOF is free) */
    for (size_t i = 0; i < n; i++) {
        double kii = gsl_matrix_get(K, i, i);
        gsl_vector_set(sc, i, kii > 0 ? 1.0 / sqrt(kii) : 1.0);
    }
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            gsl_matrix_set(Ks, i, j, gsl_matrix_get(K, i, j) * gsl_vector_get(sc, i) * gsl_vector_get(sc, j));
    if (!(min_eig(Ks, n, ev, tmp) >= 1e-10)) {
        size_t j = 1;
        while (j < n && min_eig(Ks, j, ev, tmp) >= 1e-10) j++;
        static const char *const kind[3] = { "bounce", "pitch", "roll" };
        int dof = (int)j - 1;
        snprintf(err, errlen, "body '%s' %s is not held (no link or tyre restrains it: the vehicle is a mechanism)",
                 d->body[v->dof_body[dof]].name, kind[v->dof_kind[dof]]);
        goto done;
    }
    if (gsl_linalg_cholesky_decomp1(Ks) != GSL_SUCCESS) {
        snprintf(err, errlen, "the stiffness matrix is not positive definite");
        goto done;
    }
    /* u = S z with Ks z = S f; then refine on the residual of K u = f */
    gsl_vector_memcpy(r, f);
    gsl_vector_set_zero(u);
    for (int it = 0; it < 3; it++) {
        for (size_t i = 0; i < n; i++) gsl_vector_set(r, i, gsl_vector_get(r, i) * gsl_vector_get(sc, i));
        gsl_linalg_cholesky_svx(Ks, r);
        for (size_t i = 0; i < n; i++)
            gsl_vector_set(u, i, gsl_vector_get(u, i) + gsl_vector_get(r, i) * gsl_vector_get(sc, i));
        for (size_t i = 0; i < n; i++) {
            long double s = gsl_vector_get(f, i);
            for (size_t j = 0; j < n; j++) s -= (long double)gsl_matrix_get(K, i, j) * gsl_vector_get(u, j);
            gsl_vector_set(r, i, (double)s);
        }
    }
    const double *uu = u->data;
    for (int e = 0; e < v->nlink; e++) v->S[e] = v->lk[e] * row_value(v->lnt[e], v->ldof[e], v->lcoef[e], uu);
    for (int t = 0; t < v->ntyre; t++) {
        v->tFS[t] = -v->tk[t] * row_value(v->tnt[t], v->tdof[t], v->tcoef[t], uu);
        v->tdS[t] = v->tFS[t] / v->tk[t];
    }
    for (int t = 0; t < v->ntyre; t++)
        if (!(v->tFS[t] > 0.0) || !isfinite(v->tFS[t])) {
            snprintf(err, errlen, "tyres[%d] ('%s'): static load %.6g N is not > 0 (the vehicle does not rest on it)",
                     t + 1, d->tyre[t].name, v->tFS[t]);
            goto done;
        }
    for (int e = 0; e < v->nlink; e++) {
        const VehLink *l = &d->link[e];
        if (!isfinite(v->S[e])) {
            snprintf(err, errlen, "links[%d] ('%s'): static force is not finite", e + 1, l->name);
            goto done;
        }
        if (!isnan(l->mu) && l->mu > 0 && !(v->S[e] > 0.0)) {
            snprintf(err, errlen, "links[%d] ('%s'): static force %.6g N is not > 0 (friction mu is a share of it)",
                     e + 1, l->name, v->S[e]);
            goto done;
        }
    }
    rc = 0;
done:
    if (K) gsl_matrix_free(K);
    if (Ks) gsl_matrix_free(Ks);
    if (tmp) gsl_matrix_free(tmp);
    if (f) gsl_vector_free(f);
    if (u) gsl_vector_free(u);
    if (r) gsl_vector_free(r);
    if (du) gsl_vector_free(du);
    if (sc) gsl_vector_free(sc);
    if (ev) gsl_vector_free(ev);
    return rc;
}
