/* linear.c — linear analysis of a vehicle (vrsh-model(7), LINEAR ANALYSIS).
 *
 * M is diagonal (masses and inertias); K and C sum k J^T J and c J^T J over
 * the rows J of the links (lower minus upper point) and of the tyres (their
 * point, as springs and dampers to the road).  Undamped modes come from the
 * symmetric problem M^-1/2 K M^-1/2; the damped ones from the state matrix
 * [0 I; -M^-1 K, -M^-1 C], each matched to the undamped mode whose shape it
 * resembles most (the modal assurance criterion, mass-weighted).  A response
 * solves (K - w^2 M + i w C) Q = sum_t J_t^T (k_t + i w c_t) R_t for a unit
 * height on one track, R_t = e^{-i w d_t / v} sinc(k L_t / 2) (the delay of
 * tyre t behind the front-most and its footprint's mean). */
#include "linear.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_complex.h>
#include <gsl/gsl_complex_math.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

/* K and C (n x n, row-major, zeroed by the caller) and the mass diagonal */
static void assemble(const Vehicle *v, int friction, double *K, double *C, double *M)
{
    const int n = v->ndof;
    for (int i = 0; i < n; i++) M[i] = 1.0 / v->inv_mass[i];
    for (int e = 0; e < v->nlink; e++) {
        double c = v->lc[e] + (friction == LIN_FRICTION_VISCOUS ? v->lfr[e] * v->linv_vmu[e] : 0.0);
        for (int a = 0; a < v->lnt[e]; a++)
            for (int b = 0; b < v->lnt[e]; b++) {
                double p = v->lcoef[e][a] * v->lcoef[e][b];
                K[v->ldof[e][a] * n + v->ldof[e][b]] += v->lk[e] * p;
                C[v->ldof[e][a] * n + v->ldof[e][b]] += c * p;
            }
    }
    for (int t = 0; t < v->ntyre; t++)
        for (int a = 0; a < v->tnt[t]; a++)
            for (int b = 0; b < v->tnt[t]; b++) {
                double p = v->tcoef[t][a] * v->tcoef[t][b];
                K[v->tdof[t][a] * n + v->tdof[t][b]] += v->tk[t] * p;
                C[v->tdof[t][a] * n + v->tdof[t][b]] += v->tc[t] * p;
            }
}

typedef struct { double f; int k; } Order;
static int by_f(const void *a, const void *b)
{
    const Order *x = a, *y = b;
    return x->f < y->f ? -1 : x->f > y->f ? 1 : x->k - y->k;
}

int linear_modes(const Vehicle *v, int friction, LinMode *modes, char *err, size_t errlen)
{
    gsl_set_error_handler_off();
    const size_t n = (size_t)v->ndof, N = 2 * n;
    int rc = -1;
    double *K = calloc(n * n, sizeof *K), *C = calloc(n * n, sizeof *C), *M = calloc(n, sizeof *M);
    gsl_matrix *S = gsl_matrix_alloc(n, n), *phi = gsl_matrix_alloc(n, n), *A = gsl_matrix_calloc(N, N);
    gsl_vector *w2 = gsl_vector_alloc(n);
    gsl_vector_complex *lam = gsl_vector_complex_alloc(N);
    gsl_matrix_complex *psi = gsl_matrix_complex_alloc(N, N);
    gsl_eigen_symmv_workspace *ws = gsl_eigen_symmv_alloc(n);
    gsl_eigen_nonsymmv_workspace *wn = gsl_eigen_nonsymmv_alloc(N);
    Order *ord = malloc(n * sizeof *ord);
    int *used = calloc(N, sizeof *used);
    double *mac = calloc(N * n, sizeof *mac);
    LinMode *tmp = malloc(n * sizeof *tmp);
    if (!K || !C || !M || !S || !phi || !A || !w2 || !lam || !psi || !ws || !wn || !ord || !used || !tmp || !mac) {
        snprintf(err, errlen, "out of memory");
        goto done;
    }
    assemble(v, friction, K, C, M);
    /* undamped: M^-1/2 K M^-1/2 psi = w^2 psi, phi = M^-1/2 psi */
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) gsl_matrix_set(S, i, j, K[i * n + j] / sqrt(M[i] * M[j]));
    if (gsl_eigen_symmv(S, w2, phi, ws) != GSL_SUCCESS) {
        snprintf(err, errlen, "the undamped eigenproblem did not converge");
        goto done;
    }
    /* damped: the state matrix */
    for (size_t i = 0; i < n; i++) {
        gsl_matrix_set(A, i, n + i, 1.0);
        for (size_t j = 0; j < n; j++) {
            gsl_matrix_set(A, n + i, j, -K[i * n + j] / M[i]);
            gsl_matrix_set(A, n + i, n + j, -C[i * n + j] / M[i]);
        }
    }
    if (gsl_eigen_nonsymmv(A, lam, psi, wn) != GSL_SUCCESS) {
        snprintf(err, errlen, "the damped eigenproblem did not converge");
        goto done;
    }
    for (size_t k = 0; k < n; k++) {
        LinMode *m = &tmp[k];
        memset(m, 0, sizeof *m);
        double w = sqrt(fmax(gsl_vector_get(w2, k), 0.0));
        m->f = w / (2.0 * M_PI);
        m->zeta = NAN;
        /* the shape in the coordinates, largest component +1 */
        double big = 0.0, e = -1.0;
        for (size_t i = 0; i < n; i++) {
            double x = gsl_matrix_get(phi, i, k) / sqrt(M[i]);
            m->shape[i] = x;
            if (fabs(x) > fabs(big)) big = x;
            double ke = x * x * M[i];             /* kinetic energy share */
            if (ke > e) { e = ke; m->dominant = (int)i; }
        }
        for (size_t i = 0; i < n; i++) m->shape[i] /= big;
    }
    /* the modal assurance criterion of every undamped shape k with the
     * position part of every damped eigenvector j (one of each conjugate pair) */
    for (size_t j = 0; j < N; j++) {
        gsl_complex l = gsl_vector_complex_get(lam, j);
        if (GSL_IMAG(l) < 0.0) { used[j] = 1; continue; }
        double complex nn = 0.0;
        for (size_t i = 0; i < n; i++) {
            gsl_complex z = gsl_matrix_complex_get(psi, i, j);
            double complex zi = GSL_REAL(z) + I * GSL_IMAG(z);
            nn += conj(zi) * M[i] * zi;
        }
        for (size_t k = 0; k < n; k++) {
            double complex dot = 0.0;
            double np = 0.0;
            for (size_t i = 0; i < n; i++) {
                gsl_complex z = gsl_matrix_complex_get(psi, i, j);
                dot += tmp[k].shape[i] * M[i] * (GSL_REAL(z) + I * GSL_IMAG(z));
                np += tmp[k].shape[i] * tmp[k].shape[i] * M[i];
            }
            mac[j * n + k] = creal(dot * conj(dot)) / (creal(nn) * np);
        }
    }
    /* assign the best pairs first: a complex eigenvalue makes mode k
     * underdamped; real ones (up to two) overdamped */
    int *nreal = calloc(n, sizeof *nreal), *cplx = calloc(n, sizeof *cplx);
    if (!nreal || !cplx) { free(nreal); free(cplx); snprintf(err, errlen, "out of memory"); goto done; }
    for (;;) {
        double best = -1.0;
        size_t jb = 0, kb = 0;
        for (size_t j = 0; j < N; j++) {
            if (used[j]) continue;
            int real = GSL_IMAG(gsl_vector_complex_get(lam, j)) == 0.0;
            for (size_t k = 0; k < n; k++) {
                if (cplx[k] || nreal[k] == 2 || (nreal[k] == 1 && !real)) continue;
                if (mac[j * n + k] > best) { best = mac[j * n + k]; jb = j; kb = k; }
            }
        }
        if (best < 0.0) break;
        used[jb] = 1;
        LinMode *m = &tmp[kb];
        gsl_complex l = gsl_vector_complex_get(lam, jb);
        if (GSL_IMAG(l) > 0.0) {
            cplx[kb] = 1;
            m->fd = GSL_IMAG(l) / (2.0 * M_PI);
            m->zeta = -GSL_REAL(l) / gsl_complex_abs(l);
            m->rate[0] = m->rate[1] = GSL_REAL(l);
        } else {
            m->overdamped = 1;
            m->fd = 0.0;
            m->rate[nreal[kb]++] = GSL_REAL(l);
        }
    }
    for (size_t k = 0; k < n; k++) {
        LinMode *m = &tmp[k];
        if (!m->overdamped) continue;
        double om = 2.0 * M_PI * m->f, r1 = m->rate[0];
        /* two roots: r1 r2 = w^2, r1 + r2 = -2 zeta w; one: the other from the undamped w */
        double r2 = nreal[k] == 2 ? m->rate[1] : (r1 != 0.0 ? om * om / r1 : 0.0);
        double w0 = sqrt(fabs(r1 * r2));
        m->zeta = w0 > 0.0 ? -(r1 + r2) / (2.0 * w0) : INFINITY;
        m->rate[0] = fmax(r1, r2);
        m->rate[1] = fmin(r1, r2);
    }
    free(nreal);
    free(cplx);
    for (size_t k = 0; k < n; k++) { ord[k].f = tmp[k].f; ord[k].k = (int)k; }
    qsort(ord, n, sizeof *ord, by_f);
    for (size_t k = 0; k < n; k++) modes[k] = tmp[ord[k].k];
    rc = 0;
done:
    free(K); free(C); free(M); free(ord); free(used); free(tmp); free(mac);
    if (S) gsl_matrix_free(S);
    if (phi) gsl_matrix_free(phi);
    if (A) gsl_matrix_free(A);
    if (w2) gsl_vector_free(w2);
    if (lam) gsl_vector_complex_free(lam);
    if (psi) gsl_matrix_complex_free(psi);
    if (ws) gsl_eigen_symmv_free(ws);
    if (wn) gsl_eigen_nonsymmv_free(wn);
    return rc;
}

/* the sinc of a footprint: the mean of e^{ikx} over a length L */
static double footprint_filter(double k, double L)
{
    double a = 0.5 * k * L;
    return fabs(a) < 1e-8 ? 1.0 : sin(a) / a;
}

/* Work shared by linear_frf and linear_spectral: the responses at one
 * frequency into HL[ntyre], HR[ntyre]. */
typedef struct Frf {
    const Vehicle *v;
    size_t n;
    double *K, *C, *M;
    double *Ar, *Ai;             /* n x n */
    double *br, *bi;             /* two right-hand sides, n x 2 */
} Frf;

static void frf_free(Frf *w)
{
    free(w->K); free(w->C); free(w->M); free(w->Ar); free(w->br);
}

/* Solve A X = B in place (A n x n row-major, B n x 2; real and imaginary
 * parts apart) by Gaussian elimination with partial pivoting (on |re| +
 * |im|).  The response of a 14-DOF truck at one frequency is a 14 x 14
 * complex system, where the call overheads of a general LU (GSL's CBLAS)
 * and C99 complex arithmetic's NaN handling cost several times the
 * arithmetic.  -1 when a pivot vanishes. */
static int csolve2(size_t n, double *Ar, double *Ai, double *Br, double *Bi)
{
    for (size_t c = 0; c < n; c++) {
        size_t p = c;
        double big = fabs(Ar[c * n + c]) + fabs(Ai[c * n + c]);
        for (size_t r = c + 1; r < n; r++) {
            double x = fabs(Ar[r * n + c]) + fabs(Ai[r * n + c]);
            if (x > big) { big = x; p = r; }
        }
        if (!(big > 0.0) || !isfinite(big)) return -1;
        if (p != c) {
            for (size_t j = c; j < n; j++) {
                double s = Ar[c * n + j]; Ar[c * n + j] = Ar[p * n + j]; Ar[p * n + j] = s;
                s = Ai[c * n + j]; Ai[c * n + j] = Ai[p * n + j]; Ai[p * n + j] = s;
            }
            for (int s = 0; s < 2; s++) {
                double x = Br[2 * c + s]; Br[2 * c + s] = Br[2 * p + s]; Br[2 * p + s] = x;
                x = Bi[2 * c + s]; Bi[2 * c + s] = Bi[2 * p + s]; Bi[2 * p + s] = x;
            }
        }
        double pr = Ar[c * n + c], pi = Ai[c * n + c], d = pr * pr + pi * pi;
        double ir = pr / d, ii = -pi / d;                  /* 1 / pivot */
        for (size_t r = c + 1; r < n; r++) {
            double ar = Ar[r * n + c], ai = Ai[r * n + c];
            if (ar == 0.0 && ai == 0.0) continue;
            double fr = ar * ir - ai * ii, fi = ar * ii + ai * ir;
            double *xr = Ar + r * n, *xi = Ai + r * n;
            const double *yr = Ar + c * n, *yi = Ai + c * n;
            for (size_t j = c + 1; j < n; j++) {
                xr[j] -= fr * yr[j] - fi * yi[j];
                xi[j] -= fr * yi[j] + fi * yr[j];
            }
            for (int s = 0; s < 2; s++) {
                double br = Br[2 * c + s], bi = Bi[2 * c + s];
                Br[2 * r + s] -= fr * br - fi * bi;
                Bi[2 * r + s] -= fr * bi + fi * br;
            }
        }
    }
    for (size_t c = n; c-- > 0;) {
        double pr = Ar[c * n + c], pi = Ai[c * n + c], d = pr * pr + pi * pi;
        double ir = pr / d, ii = -pi / d;
        for (int s = 0; s < 2; s++) {
            double sr = Br[2 * c + s], si = Bi[2 * c + s];
            for (size_t j = c + 1; j < n; j++) {
                double ar = Ar[c * n + j], ai = Ai[c * n + j], xr = Br[2 * j + s], xi = Bi[2 * j + s];
                sr -= ar * xr - ai * xi;
                si -= ar * xi + ai * xr;
            }
            Br[2 * c + s] = sr * ir - si * ii;
            Bi[2 * c + s] = sr * ii + si * ir;
        }
    }
    return 0;
}

static int frf_init(Frf *w, const Vehicle *v, int friction, char *err, size_t errlen)
{
    gsl_set_error_handler_off();
    memset(w, 0, sizeof *w);
    w->v = v;
    size_t n = w->n = (size_t)v->ndof;
    w->K = calloc(n * n, sizeof(double));
    w->C = calloc(n * n, sizeof(double));
    w->M = calloc(n, sizeof(double));
    w->Ar = malloc(2 * n * n * sizeof(double));
    w->br = malloc(4 * n * sizeof(double));
    if (!w->K || !w->C || !w->M || !w->Ar || !w->br) {
        frf_free(w);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    w->Ai = w->Ar + n * n;
    w->bi = w->br + 2 * n;
    assemble(v, friction, w->K, w->C, w->M);
    return 0;
}

static int frf_at(Frf *w, double f, double speed, double complex *HL, double complex *HR, char *err, size_t errlen)
{
    const Vehicle *v = w->v;
    const size_t n = w->n;
    double om = 2.0 * M_PI * f, k = om / speed;
    /* A = K - w^2 M + i w C */
    for (size_t i = 0; i < n * n; i++) { w->Ar[i] = w->K[i]; w->Ai[i] = om * w->C[i]; }
    for (size_t i = 0; i < n; i++) w->Ar[i * n + i] -= om * om * w->M[i];
    double complex R[VEH_MAXTYRE], Z[VEH_MAXTYRE];
    for (size_t i = 0; i < 2 * n; i++) w->br[i] = w->bi[i] = 0.0;
    for (int t = 0; t < v->ntyre; t++) {
        double ph = -k * v->toff[t], ff = footprint_filter(k, v->tL[t]);
        R[t] = (cos(ph) + I * sin(ph)) * ff;
        Z[t] = v->tk[t] + I * om * v->tc[t];
        double complex in = Z[t] * R[t];
        for (int q = 0; q < v->tnt[t]; q++) {
            size_t ix = 2 * (size_t)v->tdof[t][q] + (size_t)v->ttrack[t];
            w->br[ix] += v->tcoef[t][q] * creal(in);
            w->bi[ix] += v->tcoef[t][q] * cimag(in);
        }
    }
    if (csolve2(n, w->Ar, w->Ai, w->br, w->bi) != 0) {
        snprintf(err, errlen, "the dynamic stiffness is singular at %g Hz", f);
        return -1;
    }
    for (int t = 0; t < v->ntyre; t++) {
        double complex xi[2] = { 0.0, 0.0 };
        for (int s = 0; s < 2; s++)
            for (int q = 0; q < v->tnt[t]; q++) {
                size_t ix = 2 * (size_t)v->tdof[t][q] + (size_t)s;
                xi[s] += v->tcoef[t][q] * (w->br[ix] + I * w->bi[ix]);
            }
        double complex rl = v->ttrack[t] == 0 ? R[t] : 0.0, rr = v->ttrack[t] == 1 ? R[t] : 0.0;
        HL[t] = Z[t] * (rl - xi[0]);
        HR[t] = Z[t] * (rr - xi[1]);
    }
    return 0;
}

int linear_frf(const Vehicle *v, int friction, double speed, size_t nf, const double *f,
               double complex *HL, double complex *HR, char *err, size_t errlen)
{
    Frf w;
    if (frf_init(&w, v, friction, err, errlen) != 0) return -1;
    int rc = 0;
    for (size_t j = 0; j < nf && rc == 0; j++)
        rc = frf_at(&w, f[j], speed, HL + j * (size_t)v->ntyre, HR + j * (size_t)v->ntyre, err, errlen);
    frf_free(&w);
    return rc;
}

int linear_spectral(const Vehicle *v, int friction, double speed, const LinRoad *road,
                    double *sd_wheel, double *sd_axle, char *err, size_t errlen)
{
    Frf w;
    if (frf_init(&w, v, friction, err, errlen) != 0) return -1;
    const int nt = v->ntyre, na = v->naxle;
    double var[VEH_MAXTYRE] = { 0 }, vara[VEH_MAXTYRE] = { 0 };
    double complex HL[VEH_MAXTYRE], HR[VEH_MAXTYRE];
    int rc = 0;
    for (size_t k = 0; k < road->nn && rc == 0; k++) {
        double n = road->n[k];
        /* trapezoid weight on a grid of any spacing */
        double lo = k > 0 ? road->n[k - 1] : n, hi = k + 1 < road->nn ? road->n[k + 1] : n;
        double wk = 0.5 * (hi - lo);
        if (!(wk > 0.0)) continue;
        rc = frf_at(&w, n * speed, speed, HL, HR, err, errlen);
        if (rc) break;
        double gl = road->Gl[k], gr = road->Gr[k];
        double complex x = road->Cre ? road->Cre[k] - I * road->Cim[k]
                         : (road->gamma ? road->gamma[k] : 0.0) * sqrt(gl * gr);
        double complex al[VEH_MAXTYRE] = { 0 }, ar[VEH_MAXTYRE] = { 0 };
        for (int t = 0; t < nt; t++) {
            double s = creal(HL[t] * conj(HL[t])) * gl + creal(HR[t] * conj(HR[t])) * gr
                     + 2.0 * creal(HL[t] * conj(HR[t]) * x);
            var[t] += wk * s;
            al[v->taxle[t]] += HL[t];
            ar[v->taxle[t]] += HR[t];
        }
        for (int a = 0; a < na; a++)
            vara[a] += wk * (creal(al[a] * conj(al[a])) * gl + creal(ar[a] * conj(ar[a])) * gr
                             + 2.0 * creal(al[a] * conj(ar[a]) * x));
    }
    frf_free(&w);
    if (rc) return -1;
    for (int t = 0; t < nt; t++) sd_wheel[t] = sqrt(fmax(var[t], 0.0));
    for (int a = 0; a < na; a++) sd_axle[a] = sqrt(fmax(vara[a], 0.0));
    return 0;
}
