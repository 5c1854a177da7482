/* road.c — construction of a sampled two-track road and its natural cubic
 * spline (vrsh-model(7), ROAD INPUT).  Evaluation itself is inline in road.h. */
#include "road.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void road_free(Road *r)
{
    if (!r) return;
    for (int s = 0; s < 2; s++) { free(r->h[s]); free(r->m[s]); }
    free(r->cf);
    free(r);
}

/* Natural cubic spline on a uniform grid: second derivatives m_i with
 * m_0 = m_{n-1} = 0 and m_{i-1} + 4 m_i + m_{i+1} = 6 (y_{i+1} - 2 y_i + y_{i-1}) / dx^2,
 * solved by the Thomas algorithm.  The elimination factors c_i = 1/(4 - c_{i-1})
 * do not depend on the data and reach their limit 2 - sqrt(3) to machine
 * precision within 30 rows, so a small table replaces the usual work array
 * (the road's memory is touched once: page faults, not flops, dominate on
 * long roads). */
enum { CP_TAB = 40 };
static double cp_tab[CP_TAB + 1];

static void cp_init(void)
{
    if (cp_tab[1] != 0.0) return;
    double c = 0.0;
    for (int i = 1; i <= CP_TAB; i++) { c = 1.0 / (4.0 - c); cp_tab[i] = c; }
}

static inline double cp_at(size_t i) { return i <= CP_TAB ? cp_tab[i] : cp_tab[CP_TAB]; }

static void build_track(size_t n, double dx, const double *y, double *m)
{
    double q = 6.0 / (dx * dx), prevd = 0.0;
    m[0] = 0.0; m[n - 1] = 0.0;
    for (size_t i = 1; i + 1 < n; i++) {
        double rhs = q * (y[i + 1] - 2.0 * y[i] + y[i - 1]);
        prevd = (rhs - prevd) * cp_at(i);
        m[i] = prevd;
    }
    for (size_t i = n - 2; i >= 1 && i + 1 < n; i--)
        m[i] -= cp_at(i) * m[i + 1];
}

int road_build_spline(Road *r)
{
    cp_init();
    r->iri[0] = r->iri[1] = NAN;     /* the heights may have changed */
    for (int s = 0; s < 2; s++) {
        if (!r->m[s]) r->m[s] = malloc(r->n * sizeof(double));
        if (!r->m[s]) return -1;
        build_track(r->n, r->dx, r->h[s], r->m[s]);
    }
    /* the pieces' coefficients, computed once (road_eval used to compute
     * them at every evaluation, with these operations: the values are the same) */
    if (!r->cf) {
        void *p = NULL;
        if (posix_memalign(&p, 64, (r->n - 1) * 8 * sizeof(double)) != 0) return -1;
        r->cf = p;
    }
    double d = r->dx;
    for (size_t i = 0; i + 1 < r->n; i++)
        for (int s = 0; s < 2; s++) {
            const double *y = r->h[s] + i, *m = r->m[s] + i;
            double *c = r->cf + 8 * i + s;   /* the tracks interleaved (road.h) */
            c[0] = y[0];
            c[2] = (y[1] - y[0]) * r->inv_dx - d * (2.0 * m[0] + m[1]) * (1.0 / 6.0);
            c[4] = 0.5 * m[0];
            c[6] = (m[1] - m[0]) * r->inv_dx * (1.0 / 6.0);
        }
    return 0;
}

/* sane limits that keep the spline and road_eval finite */
#define ROAD_HMAX 1e4     /* m */
#define ROAD_DXMIN 1e-6   /* m */
#define ROAD_LMAX 1e9     /* m: a million km */

Road *road_adopt(size_t n, double dx, double *left, double *right, char *err, size_t errlen)
{
    Road *r = NULL;
    if (n < 2) { snprintf(err, errlen, "a road needs at least 2 samples (got %zu)", n); goto fail; }
    if (!(dx > 0.0) || !isfinite(dx)) { snprintf(err, errlen, "sample spacing must be > 0 (got %g)", dx); goto fail; }
    if (dx < ROAD_DXMIN) { snprintf(err, errlen, "sample spacing must be >= %g m (got %g)", ROAD_DXMIN, dx); goto fail; }
    if (!((double)(n - 1) * dx <= ROAD_LMAX)) {      /* an absurd dx: the length would overflow */
        snprintf(err, errlen, "the road would be %g m long (%zu samples every %g m; at most %g m)", (double)(n - 1) * dx, n, dx, ROAD_LMAX);
        goto fail;
    }
    for (size_t i = 0; i < n; i++)
        if (!isfinite(left[i]) || !isfinite(right[i])) {
            snprintf(err, errlen, "sample %zu is not a finite number", i + 1);
            goto fail;
        }
    r = calloc(1, sizeof *r);
    if (!r) { snprintf(err, errlen, "out of memory"); goto fail; }
    r->n = n; r->dx = dx; r->inv_dx = 1.0 / dx; r->Gd0 = NAN; r->w = NAN;
    r->iri[0] = r->iri[1] = NAN;
    r->v[0] = r->v[1] = NAN;
    r->h[0] = left; r->h[1] = right;
    for (int s = 0; s < 2; s++) {
        double h0 = r->h[s][0];
        for (size_t i = 0; i < n; i++) r->h[s][i] -= h0;
    }
    if (road_build_spline(r) != 0) { road_free(r); snprintf(err, errlen, "out of memory"); return NULL; }
    /* finite samples can still overflow: h - h0 near 1e308, or 6/dx^2 times a
     * difference; such a road would only give inf/NaN in road_eval later.
     * With |h| <= ROAD_HMAX and dx >= ROAD_DXMIN every term stays < 1e30. */
    for (int s = 0; s < 2; s++)
        for (size_t i = 0; i < n; i++)
            if (!(fabs(r->h[s][i]) <= ROAD_HMAX) || !isfinite(r->m[s][i])) {
                snprintf(err, errlen, "sample %zu: height out of range (at most %g m from the first sample)", i + 1, ROAD_HMAX);
                road_free(r);
                return NULL;
            }
    return r;
fail:
    free(left); free(right);
    return NULL;
}

Road *road_new(size_t n, double dx, const double *left, const double *right,
               char *err, size_t errlen)
{
    if (n < 2) { snprintf(err, errlen, "a road needs at least 2 samples (got %zu)", n); return NULL; }
    if (!right) right = left;
    double *l = malloc(n * sizeof *l), *rr = malloc(n * sizeof *rr);
    if (!l || !rr) { free(l); free(rr); snprintf(err, errlen, "out of memory"); return NULL; }
    memcpy(l, left, n * sizeof *l);
    memcpy(rr, right, n * sizeof *rr);
    return road_adopt(n, dx, l, rr, err, errlen);
}

Road *road_flat(double length, double dx, char *err, size_t errlen)
{
    if (!(dx > 0.0) || !isfinite(dx)) { snprintf(err, errlen, "sample spacing must be > 0 (got %g)", dx); return NULL; }
    if (!(length > 0.0) || !isfinite(length)) { snprintf(err, errlen, "length must be > 0 m (got %g)", length); return NULL; }
    double nn = floor(length / dx + 0.5) + 1.0;
    if (nn > ROAD_NMAX) { snprintf(err, errlen, "too many samples (%.0f; at most %g)", nn, ROAD_NMAX); return NULL; }
    size_t n = (size_t)nn < 2 ? 2 : (size_t)nn;
    double *zl = calloc(n, sizeof *zl), *zr = calloc(n, sizeof *zr);
    if (!zl || !zr) { free(zl); free(zr); snprintf(err, errlen, "out of memory"); return NULL; }
    Road *r = road_adopt(n, dx, zl, zr, err, errlen);
    if (r) snprintf(r->origin, sizeof r->origin, "flat");
    return r;
}

static int cmp_double(const void *a, const void *b)
{
    double u = *(const double *)a, v = *(const double *)b;
    return (u > v) - (u < v);
}

Road *road_from_xy(size_t n, const double *x, const double *left, const double *right,
                   size_t *bad, char *err, size_t errlen)
{
    *bad = n;
    if (!right) right = left;
    if (n < 2) { snprintf(err, errlen, "a road needs at least 2 samples (got %zu)", n); return NULL; }
    double *xc = malloc(n * sizeof *xc), *l = malloc(n * sizeof *l), *rr = malloc(n * sizeof *rr);
    if (!xc || !l || !rr) { free(xc); free(l); free(rr); snprintf(err, errlen, "out of memory"); return NULL; }
    memcpy(xc, x, n * sizeof *xc); memcpy(l, left, n * sizeof *l); memcpy(rr, right, n * sizeof *rr);
    return road_from_xy_adopt(n, xc, l, rr, bad, err, errlen);
}

Road *road_from_xy_adopt(size_t n, double *x, double *left, double *right,
                         size_t *bad, char *err, size_t errlen)
{
    Road *r = NULL;
    double *l = NULL, *rr = NULL;
    *bad = n;
    if (n < 2) { snprintf(err, errlen, "a road needs at least 2 samples (got %zu)", n); goto out; }
    if (right == left) {
        right = malloc(n * sizeof *right);
        if (!right) { right = left; snprintf(err, errlen, "out of memory"); goto out; }
        memcpy(right, left, n * sizeof *right);
    }
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i]) || !isfinite(left[i]) || !isfinite(right[i])) {
            *bad = i; snprintf(err, errlen, "sample %zu is not a finite number", i + 1); goto out;
        }
        if (i > 0 && !(x[i] > x[i - 1])) {
            *bad = i;
            snprintf(err, errlen, "x is not increasing (%.9g after %.9g)", x[i], x[i - 1]);
            goto out;
        }
    }
    double span = x[n - 1] - x[0], mean = span / (double)(n - 1);
    int uniform = 1;
    for (size_t i = 1; i < n && uniform; i++)
        if (fabs((x[i] - x[i - 1]) - mean) > 1e-6 * mean) uniform = 0;
    if (uniform) {
        free(x);
        return road_adopt(n, mean, left, right, err, errlen);
    }
    /* non-uniform: median spacing, linear interpolation */
    double *d = malloc((n - 1) * sizeof *d);
    if (!d) { snprintf(err, errlen, "out of memory"); goto out; }
    for (size_t i = 1; i < n; i++) d[i - 1] = x[i] - x[i - 1];
    qsort(d, n - 1, sizeof *d, cmp_double);
    double dx = (n - 1) % 2 ? d[(n - 1) / 2] : 0.5 * (d[(n - 1) / 2 - 1] + d[(n - 1) / 2]);
    free(d);
    double mm = floor(span / dx * (1.0 + 1e-12)) + 1.0;
    /* a few wide gaps in x would otherwise turn a tiny file into gigabytes of
     * linear interpolation */
    if (mm > ROAD_NMAX || mm > 100.0 * (double)n + 1e6) {
        snprintf(err, errlen, "resampling %zu samples at the median spacing %g m would give %.0f samples (gaps in x?)", n, dx, mm);
        goto out;
    }
    size_t m = mm < 2 ? 2 : (size_t)mm;
    l = malloc(m * sizeof *l); rr = malloc(m * sizeof *rr);
    if (!l || !rr) { free(l); free(rr); snprintf(err, errlen, "out of memory"); goto out; }
    size_t j = 0;
    for (size_t k = 0; k < m; k++) {
        double xk = x[0] + (double)k * dx;
        if (xk > x[n - 1]) xk = x[n - 1];
        while (j + 2 < n && x[j + 1] < xk) j++;
        double t = (xk - x[j]) / (x[j + 1] - x[j]);
        if (t < 0.0) t = 0.0;
        if (t > 1.0) t = 1.0;
        l[k] = left[j] + t * (left[j + 1] - left[j]);
        rr[k] = right[j] + t * (right[j + 1] - right[j]);
    }
    r = road_adopt(m, dx, l, rr, err, errlen);
out:
    free(x); free(left);
    if (right != left) free(right);
    return r;
}

static void copy_meta(Road *dst, const Road *src)
{
    memcpy(dst->cls, src->cls, sizeof dst->cls);
    dst->Gd0 = src->Gd0; dst->w = src->w;
    memcpy(dst->origin, src->origin, sizeof dst->origin);
    dst->v[0] = src->v[0]; dst->v[1] = src->v[1];
}

Road *road_slice(const Road *r, size_t i0, size_t i1, char *err, size_t errlen)
{
    if (i1 >= r->n || i1 < i0 + 1) { snprintf(err, errlen, "a slice needs at least 2 samples"); return NULL; }
    Road *s = road_new(i1 - i0 + 1, r->dx, r->h[0] + i0, r->h[1] + i0, err, errlen);
    if (s) copy_meta(s, r);
    return s;
}

Road *road_add(const Road *a, const Road *b, char *err, size_t errlen)
{
    double dx = a->dx < b->dx ? a->dx : b->dx;
    double la = road_length(a), lb = road_length(b), len = la > lb ? la : lb;
    double nn = floor(len / dx * (1.0 + 1e-12)) + 1.0;
    /* a long coarse road plus a short fine one: the sum is long and fine */
    if (nn > ROAD_NMAX) {
        snprintf(err, errlen, "too many samples (%.0f = %g m at the finer dx %g m; at most %g)", nn, len, dx, ROAD_NMAX);
        return NULL;
    }
    size_t n = (size_t)nn;
    if (n < 2) n = 2;
    double *t[2];
    t[0] = malloc(n * sizeof(double)); t[1] = malloc(n * sizeof(double));
    if (!t[0] || !t[1]) { free(t[0]); free(t[1]); snprintf(err, errlen, "out of memory"); return NULL; }
    const Road *rs[2] = { a, b };
    for (int s = 0; s < 2; s++)
        for (size_t i = 0; i < n; i++) {
            double sum = 0.0;
            for (int k = 0; k < 2; k++) {
                const Road *q = rs[k];
                if (q->dx == dx) sum += q->h[s][i < q->n ? i : q->n - 1];   /* same grid: exact */
                else { double h, dh; road_eval(q, s, (double)i * dx, &h, &dh); sum += h; }
            }
            t[s][i] = sum;
        }
    Road *r = road_adopt(n, dx, t[0], t[1], err, errlen);
    if (r) {
        const Road *src = a->cls[0] ? a : b;   /* keep the random road's class */
        copy_meta(r, src);
        if (a->cls[0] && b->cls[0]) { r->cls[0] = 0; r->Gd0 = r->w = NAN; }
        for (int s = 0; s < 2; s++)     /* tracks of one lateral position only */
            r->v[s] = a->v[s] == b->v[s] ? a->v[s] : isnan(a->v[s]) ? b->v[s] : isnan(b->v[s]) ? a->v[s] : NAN;
        snprintf(r->origin, sizeof r->origin, "sum");
    }
    return r;
}

Road *road_bump(double height, double length, double at, int sides, int shape,
                double dx, double total, char *err, size_t errlen)
{
    if (!(dx > 0.0) || !isfinite(dx)) { snprintf(err, errlen, "'dx' must be > 0 m (got %g)", dx); return NULL; }
    if (!(length >= 2.0 * dx) || !isfinite(length)) { snprintf(err, errlen, "'length' must be at least 2 dx = %g m (got %g)", 2.0 * dx, length); return NULL; }
    if (!(at >= 0.0) || !isfinite(at)) { snprintf(err, errlen, "'at' must be >= 0 m (got %g)", at); return NULL; }
    if (!isfinite(height)) { snprintf(err, errlen, "'height' must be finite"); return NULL; }
    if (shape == BUMP_STEP && at < dx) { snprintf(err, errlen, "a step needs 'at' >= dx = %g m (every track starts at height 0)", dx); return NULL; }
    double need = at + length + dx;
    if (!(total >= need)) { snprintf(err, errlen, "'total' must be at least at + length + dx = %g m (got %g)", need, total); return NULL; }
    double nn = floor(total / dx + 0.5) + 1.0;
    if (nn > ROAD_NMAX) { snprintf(err, errlen, "too many samples (%.0f; at most %g)", nn, ROAD_NMAX); return NULL; }
    size_t n = (size_t)nn;
    double *t[2] = { calloc(n, sizeof(double)), calloc(n, sizeof(double)) };
    if (!t[0] || !t[1]) { free(t[0]); free(t[1]); snprintf(err, errlen, "out of memory"); return NULL; }
    for (size_t i = 0; i < n; i++) {
        double u = ((double)i * dx - at) / length, h = 0.0;
        switch (shape) {
        case BUMP_COSINE: h = u >= 0.0 && u <= 1.0 ? 0.5 * height * (1.0 - cos(2.0 * M_PI * u)) : 0.0; break;
        case BUMP_STEP:   h = u >= 0.0 && u < 1.0 ? height : 0.0; break;
        default:          h = u <= 0.0 ? 0.0 : u >= 1.0 ? height : u * height; break;
        }
        if (sides & 1) t[0][i] = h;
        if (sides & 2) t[1][i] = h;
    }
    Road *r = road_adopt(n, dx, t[0], t[1], err, errlen);
    if (r) snprintf(r->origin, sizeof r->origin, "bump");
    return r;
}

/* the integral of the spline piece of interval i from its start to t (0 <= t <= dx) */
static double piece_integral(const Road *r, int side, size_t i, double t)
{
    const double *c = r->cf + 8 * i + side;
    double b = c[2], c2 = c[4], c3 = c[6];
    return t * (c[0] + t * (0.5 * b + t * (c2 / 3.0 + t * 0.25 * c3)));
}

/* the integral from the start of interval i(x) to x, and that interval */
static double partial(const Road *r, int side, double x, size_t *iout)
{
    double u = x * r->inv_dx;
    size_t i = (size_t)u;
    if (i >= r->n - 1) i = r->n - 2;
    *iout = i;
    return piece_integral(r, side, i, x - (double)i * r->dx);
}

double road_integral(const Road *r, int side, double a, double b)
{
    if (!(b > a)) return 0.0;
    double end = road_length(r), s = 0.0;
    if (b > end) {                           /* past the end: the last height */
        double lo = a > end ? a : end;
        s += r->h[side][r->n - 1] * (b - lo);
        b = lo;
    }
    if (a < 0.0) a = 0.0;                    /* the flat approach adds nothing */
    if (!(b > a)) return s;
    size_t ia, ib;
    double pa = partial(r, side, a, &ia), pb = partial(r, side, b, &ib);
    if (ia == ib) return s + (pb - pa);
    s += piece_integral(r, side, ia, r->dx) - pa;
    for (size_t i = ia + 1; i < ib; i++) s += piece_integral(r, side, i, r->dx);
    return s + pb;
}
