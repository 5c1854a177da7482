/* road_analysis.h — what a profile is like: Welch PSD and cross-spectrum,
 * ISO 8608 classification (log-log fit over third-octave bands), IRI after
 * ASTM E1926 (Golden Car), height statistics.  Plain C. */
#ifndef VRSH_ROAD_ANALYSIS_H
#define VRSH_ROAD_ANALYSIS_H
#include <stddef.h>
#include "road.h"

enum { WIN_HANN, WIN_HAMMING, WIN_RECT };

typedef struct WelchSpec {
    size_t seg;        /* samples per segment (>= 8, <= n) */
    double overlap;    /* fraction, 0 <= overlap < 1 */
    int window;        /* WIN_* */
} WelchSpec;

/* default Welch segment for a road: about 400 m (2^k samples) so the ISO band
 * from 0.011 cycle/m is resolved, but at most the whole road */
size_t welch_default_segment(const Road *r);

/* Spectra of both tracks on bins k = 1 .. m (m = (seg-1)/2), n_k = k/(seg dx):
 * one-sided PSDs Gl, Gr (m^3) and the cross-spectrum Glr (re, im) (may be
 * NULL).  Each segment has its mean removed and is windowed.  Arrays of m
 * values are malloc'd into the out pointers; returns m, 0 on error. */
size_t road_welch(const Road *r, const WelchSpec *w, double **n, double **Gl, double **Gr,
                  double **Cre, double **Cim, char *err, size_t errlen);

/* Fractional-octave averaging of a spectrum: bands with centres
 * n0 * 2^(j/per_octave), edges x/÷ 2^(1/(2 per_octave)), kept when inside
 * [lo, hi] and holding at least one bin; returns the number of bands written
 * into nc/Gc (arrays of at least 64 * per_octave entries). */
size_t psd_bands(size_t m, const double *n, const double *G, double lo, double hi,
                 int per_octave, double *nc, double *Gc, size_t cap);

/* Squared coherence of the two tracks, |Glr|^2 / (Gl Gr), from the Welch
 * spectra; with per_octave > 0 the four spectra are band-averaged first
 * (psd_bands), then divided.  Arrays malloc'd into n and coh2; returns
 * their length, 0 on error. */
size_t road_coherence(const Road *r, const WelchSpec *w, int per_octave, double **n, double **coh2,
                      char *err, size_t errlen);

/* least-squares line log10 G = log10 Gd0 - w log10(n/n0) through points */
int psd_fit(size_t m, const double *n, const double *G, double *Gd0, double *w);

typedef struct RoadClass {
    double Gd0, w;           /* both tracks (mean PSD) */
    double Gd0_s[2], w_s[2]; /* per track */
    char cls[4], cls_s[2][4];
} RoadClass;

/* ISO 8608 classification over the band [nmin, nmax] (clipped to what the
 * Welch estimate resolves: from 4 bins up to Nyquist); 0 or -1 with err */
int road_classify(const Road *r, double nmin, double nmax, RoadClass *out, char *err, size_t errlen);

/* IRI, m/km, of both tracks after ASTM E1926 (Golden Car at 80 km/h, 250 mm
 * moving average of slope, exact state-transition matrix, 11 m initial slope).
 * -1 with err when the road is shorter than 11 m + the base length.  The
 * result is cached in r->iri (the road's heights do not change). */
int road_iri(Road *r, double iri[2], char *err, size_t errlen);

/* HRI, m/km: the same car on the mean of the two tracks */
int road_hri(const Road *r, double *hri, char *err, size_t errlen);

/* IRI by segment: one continuous run of the car over the whole profile for
 * each track and for their mean (HRI); slope sample i (window [x_i, x_i +
 * b], b the 250 mm base) belongs to the segment holding its middle x_i +
 * b/2; segments of seg metres from x = 0, the last one ending at the road's
 * end (a last piece without a slope sample is joined to the one before).
 * n is the number of slope samples of the segment, so the whole-road IRI
 * is sum(iri * n) / sum(n).  seg must be at least dx and b.  Fills up to
 * cap segments of out (road_iri_nseg of them are enough) and sets *nseg;
 * 0, or -1 with err. */
#define IRI_MAXSEG 1000000
typedef struct IriSegment { double from, to, iri[2], hri; size_t n; } IriSegment;
int road_iri_segments(const Road *r, double seg, IriSegment *out, size_t cap, size_t *nseg, char *err, size_t errlen);
/* how many segments of seg metres the road has (IRI_MAXSEG + 1 if more) */
size_t road_iri_nseg(const Road *r, double seg);

typedef struct TrackStats { double rms, mean, min, max; } TrackStats;
/* rms is about the mean (the standard deviation of the samples) */
void road_stats(const Road *r, TrackStats st[2]);

#endif
