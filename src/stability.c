/* stability.c — RK4's step limit from the model linearised at rest.
 *
 * The Jacobian J of the right-hand side at y = 0 on a flat road is built by
 * central differences (the model is smooth there: every tyre in contact, no
 * stopper touched, tanh at its steepest slope, so this is the stiffest the
 * friction ever gets).  For each eigenvalue l of J, RK4 is stable for the
 * steps h with |R(h l)| <= 1, R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24; the limit
 * along the ray of l is found by bisection (2.785/|l| for a real l).
 * About 0.2 ms for the paper's truck, remembered in the Vehicle. */
#include "stability.h"
#include <complex.h>
#include <pthread.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <gsl/gsl_complex_math.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>

static double rk4_amp(double complex z)
{
    return cabs(1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0))));
}

/* largest h with |R(h l)| <= 1 on [0, h]: R leaves the unit disc once along
 * a ray into the left half-plane (the region is star-shaped from 0 there) */
static double ray_limit(double complex l)
{
    double r = cabs(l);
    if (r == 0.0 || creal(l) > 0.0) return INFINITY;   /* neutral or growing: not a step limit */
    /* the region reaches |z| ~ 2.8 in the left half-plane: find a step
     * outside it before bisecting (a mode on the imaginary axis may never leave) */
    double lo = 0.0, hi = 3.0 / r;
    while (rk4_amp(hi * l) <= 1.0) {
        lo = hi;
        hi *= 1.5;
        if (hi > 100.0 / r) return INFINITY;
    }
    for (int k = 0; k < 60; k++) {
        double mid = 0.5 * (lo + hi);
        if (rk4_amp(mid * l) <= 1.0) lo = mid; else hi = mid;
    }
    return lo;
}

static int compute(const Vehicle *v, Stability *s, char *err, size_t errlen)
{
    const int N = v->nstate, nd = v->ndof;
    Model flat;
    model_init(&flat, v, NULL, 1.0);
    ModelRoad in;
    memset(&in, 0, sizeof in);
    gsl_matrix *J = gsl_matrix_alloc((size_t)N, (size_t)N);
    gsl_vector_complex *ev = gsl_vector_complex_alloc((size_t)N);
    gsl_matrix_complex *evec = gsl_matrix_complex_alloc((size_t)N, (size_t)N);
    gsl_eigen_nonsymmv_workspace *w = gsl_eigen_nonsymmv_alloc((size_t)N);
    int rc = -1;
    if (!J || !ev || !evec || !w) { snprintf(err, errlen, "out of memory"); goto done; }
    double y[VEH_MAXSTATE] = { 0 }, fp[VEH_MAXSTATE], fm[VEH_MAXSTATE];
    /* steps well inside the smooth region: 1e-7 m (rad, m/s) against
     * fd ~ 0.06 m, and far below the smallest vmu for the rates */
    double vmin = v->desc.vmu;
    for (int e = 0; e < v->nlink; e++) vmin = fmin(vmin, 1.0 / v->linv_vmu[e]);
    double h = 1e-7 * fmin(1.0, vmin / 0.01);
    for (int j = 0; j < N; j++) {
        y[j] = h;  model_rhs_road(&flat, &in, y, fp, NULL, NULL);
        y[j] = -h; model_rhs_road(&flat, &in, y, fm, NULL, NULL);
        y[j] = 0.0;
        for (int i = 0; i < N; i++) gsl_matrix_set(J, (size_t)i, (size_t)j, (fp[i] - fm[i]) / (2.0 * h));
    }
    if (gsl_eigen_nonsymmv(J, ev, evec, w) != GSL_SUCCESS) {
        snprintf(err, errlen, "the eigenvalues of the linearised vehicle did not converge");
        goto done;
    }
    s->dt_max = INFINITY; s->lambda_re = 0; s->lambda_im = 0; s->dof = 0;
    for (int k = 0; k < N; k++) {
        gsl_complex e = gsl_vector_complex_get(ev, (size_t)k);
        double complex l = GSL_REAL(e) + I * GSL_IMAG(e);
        double hk = ray_limit(l);
        if (hk < s->dt_max) {
            s->dt_max = hk; s->lambda_re = creal(l); s->lambda_im = cimag(l);
            double best = -1;
            for (int i = 0; i < nd; i++) {   /* the displacement with the largest part */
                double a = gsl_complex_abs(gsl_matrix_complex_get(evec, (size_t)i, (size_t)k)) / sqrt(v->inv_mass[i]);
                if (a > best) { best = a; s->dof = i; }
            }
        }
    }
    rc = 0;
done:
    if (J) gsl_matrix_free(J);
    if (ev) gsl_vector_complex_free(ev);
    if (evec) gsl_matrix_complex_free(evec);
    if (w) gsl_eigen_nonsymmv_free(w);
    return rc;
}

/* The limit depends on the vehicle only (the linearisation is at rest on a
 * flat road), and a batch runs the same vehicle many times: it is computed
 * on first use and kept in the Vehicle, under its lock, so sim_run stays
 * safe to call from any thread. */
int stability_rk4(const Vehicle *v, Stability *s, char *err, size_t errlen)
{
    Vehicle *mv = (Vehicle *)v;     /* only the cache fields change */
    pthread_mutex_lock(&mv->lock);
    int rc = 0;
    if (mv->stab_state == 0) {
        rc = compute(v, &mv->stab, err, errlen);
        mv->stab_state = rc == 0 ? 1 : -1;
    } else if (mv->stab_state < 0) {
        snprintf(err, errlen, "the eigenvalues of the linearised vehicle did not converge");
        rc = -1;
    }
    if (rc == 0) *s = mv->stab;
    pthread_mutex_unlock(&mv->lock);
    return rc;
}
