/* comfort.h — ride comfort after ISO 2631-1:1997 (Annex A): the frequency
 * weighting Wk (vertical, seated person) as a formula and as a streaming
 * filter, so the weighted r.m.s. acceleration aw and the vibration dose
 * value of a sampled signal need no record.  Plain C. */
#ifndef VRSH_COMFORT_H
#define VRSH_COMFORT_H

/* |Wk| at f Hz: band limits 0.4 and 100 Hz, acceleration-velocity
 * transition 12.5 Hz (Q 0.63), upward step 2.37 / 3.35 Hz (Q 0.91) */
double comfort_wk_gain(double f);

/* Wk as a cascade of biquads (bilinear transform, each section prewarped
 * at its own corner frequency) for samples at fs Hz; the 100 Hz band limit
 * is left out when it is not below 0.4 fs (nothing is sampled up there). */
typedef struct WkFilter {
    int nsec, primed;
    double b[4][3], a[4][3];   /* a[k][0] = 1 */
    double s[4][2];            /* transposed direct form II states */
} WkFilter;
void comfort_wk_init(WkFilter *w, double fs);
/* the weighted value of the next sample; the first sample primes the
 * filter as if it had held that value for ever (no start transient) */
double comfort_wk_step(WkFilter *w, double x);

#endif
