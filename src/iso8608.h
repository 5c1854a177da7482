/* iso8608.h — random road profiles after ISO 8608 (vrsh-model(7), ISO 8608 ROADS): one-sided
 * PSD Gd(n) = Gd0 (n/n0)^-w, a sum of cosines on the DFT grid evaluated by
 * inverse FFT, seeded phases, optional left/right coherence.  Plain C. */
#ifndef VRSH_ISO8608_H
#define VRSH_ISO8608_H
#include <stddef.h>
#include "road.h"

#define ISO8608_N0 0.1   /* reference spatial frequency, cycle/m */

enum { ISO_INDEPENDENT, ISO_IDENTICAL, ISO_ISOTROPIC, ISO_AMMON, ISO_TABLE };

typedef struct IsoSpec {
    double Gd0;            /* m^3 at n0 */
    double w;              /* waviness */
    double length, dx;     /* m */
    double nmin, nmax;     /* band, cycle/m */
    double taper;          /* raised-cosine length at the start, m (0: none) */
    unsigned long seed;    /* 1 .. 2^32 - 1 (gsl_rng_mt19937) */
    int tracks;            /* ISO_* */
    double B;              /* track separation for the coherence models, m */
    double am_Op, am_a, am_w, am_p;   /* Ammon/Bormann parameters (ISO_AMMON); NaN Op/p: the class's */
    char cls[4];           /* class letter */
    const double *coh2_tab;   /* ISO_TABLE: squared coherence of each band bin, */
    size_t coh2_n;            /* in increasing frequency (see iso8608_bins) */
} IsoSpec;

/* defaults: class C, w = 2, 1000 m at 0.05 m, ISO band, taper 20 m, seed 1,
 * independent tracks 2.2 m apart, Ammon parameters of the class */
void iso8608_defaults(IsoSpec *s);

/* Gd0 of class "A".."H" (geometric mean), NaN for anything else */
double iso8608_class_Gd0(const char *cls);
/* the class whose limits (geometric mean x/÷ 2) contain Gd0: "A".."H" */
const char *iso8608_class_of(double Gd0);

/* published Ammon/Bormann Omega_p (rad/m) and p of class "A".."E"
 * (a = 1, w = 2); -1 for other classes */
int iso8608_ammon_class(const char *cls, double *Op, double *p);

/* target magnitude-squared coherence of the tracks at n (cycle/m) */
double iso8608_coherence2(const IsoSpec *s, double n);

/* variance of the continuous spectrum over the band (closed form for any w) */
double iso8608_variance(double Gd0, double w, double nmin, double nmax);

/* generate; NULL with a message on bad spec (band past Nyquist, ...) */
Road *iso8608_generate(const IsoSpec *s, char *err, size_t errlen);

/* the grid of a spec: n samples, FFT length N, dn = 1/(N dx), and the K
 * frequencies of the band n_i = (i0 + k) dn, k = 0 .. K-1 */
void iso8608_bins(const IsoSpec *s, size_t *n, size_t *N, double *dn, size_t *i0, size_t *K);

/* the FFT length used for n samples: the smallest 2^a 3^b 5^c >= n */
size_t iso8608_fft_size(size_t n);

#endif
