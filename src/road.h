/* road.h — a two-track road profile on a uniform grid and its evaluation
 * (vrsh-model(7), ROAD INPUT): natural cubic spline through the samples, value and slope of
 * each track at x in O(1) by direct index.  Plain C, no Lua. */
#ifndef VRSH_ROAD_H
#define VRSH_ROAD_H
#include <stddef.h>

enum { ROAD_LEFT = 0, ROAD_RIGHT = 1 };

/* the most samples per track a generated road may have (2500 km at 0.05 m;
 * the road then takes 4.8 GB), so a typo in length or dx fails cleanly */
#define ROAD_NMAX 5e7

typedef struct Road {
    size_t n;        /* samples per track (>= 2) */
    double dx;       /* sample spacing, m (> 0) */
    double *h[2];    /* heights, m, shifted so h[s][0] = 0; [0] left, [1] right */
    double *m[2];    /* spline second derivatives at the samples, m[s][0] = m[s][n-1] = 0 */
    /* the spline's pieces, for evaluation: interval i (< n - 1) holds the
     * cubics y + b t + c2 t^2 + c3 t^3 of both tracks at cf + 8 i,
     * interleaved as y0 y1 b0 b1 c2_0 c2_1 c3_0 c3_1 (track s every other
     * double from cf + 8 i + s), so one evaluation of both tracks reads one
     * 64-byte cache line, each coefficient of the two tracks as one pair */
    double *cf;
    double inv_dx;   /* 1 / dx */
    /* what is known about where it came from (NaN / "" when unknown) */
    char cls[4];     /* ISO 8608 class letter it was generated for */
    double Gd0, w;   /* PSD level at n0 = 0.1 cycle/m (m^3) and waviness */
    char origin[96]; /* how it was made, for tostring: "iso8608 seed=1", "profile.csv" */
    double iri[2];   /* IRI cache (m/km), NaN until road_analysis computes it */
    double v[2];     /* lateral positions of the tracks in the CRG file read (m), NaN otherwise */
    size_t missing;  /* samples read as missing values and bridged (or dropped at the ends) */
} Road;

/* A new road from samples (copied); right may be NULL (same as left).  Each
 * track is shifted so that its first sample is 0.  NULL on bad input (n < 2,
 * dx <= 0, non-finite sample) or out of memory, with a message in err. */
Road *road_new(size_t n, double dx, const double *left, const double *right,
               char *err, size_t errlen);
void road_free(Road *r);

/* A flat road: n = round(length/dx) + 1 samples of 0. */
Road *road_flat(double length, double dx, char *err, size_t errlen);

/* A road from samples at increasing positions x[0..n-1] (m, any origin; the
 * result starts at x = 0).  Uniform x (every spacing within 1e-6 relative of
 * the mean spacing) is taken as is with dx = the mean spacing; otherwise the
 * tracks are resampled by linear interpolation onto x[0] + k*dx,
 * k = 0 .. floor((x[n-1] - x[0]) / dx), dx = the median spacing.
 * right may be NULL.  On error (x not increasing, non-finite, n < 2) NULL
 * with a message in err; *bad gets the 0-based index of the offending sample
 * (or n when not about one sample). */
Road *road_from_xy(size_t n, const double *x, const double *left, const double *right,
                   size_t *bad, char *err, size_t errlen);

/* Like road_from_xy but takes ownership of the malloc'd x, left, right
 * (right may equal left); all are freed or adopted, on error too. */
Road *road_from_xy_adopt(size_t n, double *x, double *left, double *right,
                         size_t *bad, char *err, size_t errlen);

/* Copy of samples i0 .. i1 (inclusive), re-based to x = 0 and h(0) = 0. */
Road *road_slice(const Road *r, size_t i0, size_t i1, char *err, size_t errlen);

/* a + b: b resampled (spline) onto a's grid where they overlap when the dx
 * differ; the result has the finer dx and spans the longer road; past its
 * end the shorter road contributes its last height (as road_eval does). */
Road *road_add(const Road *a, const Road *b, char *err, size_t errlen);
static inline double road_length(const Road *r) { return (double)(r->n - 1) * r->dx; }

/* Height and slope of track `side` at x (m).  x < 0: 0, 0 (flat approach);
 * x past the last sample: the last height, slope 0.  NaN: 0, 0.
 * The index conversions go through long long (one instruction each, where
 * size_t's take a dozen): exact, as 0 <= u < n - 1 is far below 2^53. */
static inline void road_eval(const Road *r, int side, double x, double *h, double *dh)
{
    if (!(x > 0.0)) { *h = 0.0; *dh = 0.0; return; }       /* NaN too: never (size_t)NaN */
    double u = x * r->inv_dx;
    if (u >= (double)(long long)(r->n - 1)) { *h = r->h[side][r->n - 1]; *dh = 0.0; return; }
    long long i = (long long)u;
    double t = (u - (double)i) * r->dx;
    const double *c = r->cf + 8 * i + side;
    double b = c[2], c2 = c[4], c3 = c[6];
    *h = c[0] + t * (b + t * (c2 + t * c3));
    *dh = b + t * (2.0 * c2 + t * 3.0 * c3);
}

/* Height and slope of both tracks at one x (as road_eval twice, sharing
 * the interval lookup). */
static inline void road_eval2(const Road *r, double x, double *h0, double *dh0, double *h1, double *dh1)
{
    if (!(x > 0.0)) { *h0 = *dh0 = *h1 = *dh1 = 0.0; return; }
    double u = x * r->inv_dx;
    if (u >= (double)(long long)(r->n - 1)) {
        *h0 = r->h[0][r->n - 1]; *h1 = r->h[1][r->n - 1]; *dh0 = *dh1 = 0.0;
        return;
    }
    long long i = (long long)u;
    double t = (u - (double)i) * r->dx;
    const double *c = r->cf + 8 * i;
    *h0 = c[0] + t * (c[2] + t * (c[4] + t * c[6]));
    *dh0 = c[2] + t * (2.0 * c[4] + t * 3.0 * c[6]);
    *h1 = c[1] + t * (c[3] + t * (c[5] + t * c[7]));
    *dh1 = c[3] + t * (2.0 * c[5] + t * 3.0 * c[7]);
}

/* Integral of track `side` over [a, b] (a <= b), m^2: the exact integral
 * of the spline, 0 before the start and the last height past the end (as
 * road_eval).  Cost grows with (b - a) / dx. */
double road_integral(const Road *r, int side, double a, double b);

/* Rebuild the spline of both tracks from h (after editing h). */
int road_build_spline(Road *r);

/* Like road_new but takes ownership of the malloc'd arrays left and right
 * (distinct, at least n values each; shifted in place).  They are freed on
 * error too. */
Road *road_adopt(size_t n, double dx, double *left, double *right, char *err, size_t errlen);

/* A discrete event on a flat road: shape "cosine" (one raised-cosine period
 * over [at, at + length]), "step" (height over [at, at + length), a block or,
 * with negative height, a pothole) or "ramp" (linear rise over [at, at +
 * length], then the height holds to the end).  sides: bit 0 left, bit 1
 * right.  The road is total metres long (at least at + length + dx). */
enum { BUMP_COSINE, BUMP_STEP, BUMP_RAMP };
Road *road_bump(double height, double length, double at, int sides, int shape,
                double dx, double total, char *err, size_t errlen);

#endif
