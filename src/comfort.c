/* comfort.c — the ISO 2631-1 weighting Wk (see comfort.h).  The analogue
 * sections of Annex A, p = j 2 pi f:
 *   high pass  p^2 / (p^2 + sqrt2 w1 p + w1^2)              w1 = 2 pi 0.4
 *   low pass   w2^2 / (p^2 + sqrt2 w2 p + w2^2)             w2 = 2 pi 100
 *   transition (1 + p/w3) / (1 + p/(Q4 w4) + p^2/w4^2)      12.5, 12.5 Hz, Q4 0.63
 *   step       (w5/w6)^2 (1 + p/(Q5 w5) + p^2/w5^2) / (1 + p/(Q6 w6) + p^2/w6^2)
 *                                                           2.37, 3.35 Hz, Q5 = Q6 0.91 */
#include "comfort.h"
#include <complex.h>
#include <math.h>
#include <string.h>

#define F1 0.4
#define F2 100.0
#define F3 12.5
#define F4 12.5
#define Q4 0.63
#define F5 2.37
#define Q5 0.91
#define F6 3.35
#define Q6 0.91

/* the four sections as polynomials in p: num[k] + ... (ascending powers) */
typedef struct Section { double B[3], A[3], fw; } Section;

static int sections(Section *s, int with_lowpass)
{
    const double w1 = 2 * M_PI * F1, w2 = 2 * M_PI * F2, w3 = 2 * M_PI * F3, w4 = 2 * M_PI * F4;
    const double w5 = 2 * M_PI * F5, w6 = 2 * M_PI * F6, r = (w5 / w6) * (w5 / w6);
    int n = 0;
    s[n++] = (Section){ { 0, 0, 1 }, { w1 * w1, M_SQRT2 * w1, 1 }, F1 };
    if (with_lowpass) s[n++] = (Section){ { w2 * w2, 0, 0 }, { w2 * w2, M_SQRT2 * w2, 1 }, F2 };
    s[n++] = (Section){ { 1, 1 / w3, 0 }, { 1, 1 / (Q4 * w4), 1 / (w4 * w4) }, F4 };
    s[n++] = (Section){ { r, r / (Q5 * w5), r / (w5 * w5) }, { 1, 1 / (Q6 * w6), 1 / (w6 * w6) }, F6 };
    return n;
}

double comfort_wk_gain(double f)
{
    Section s[4];
    int n = sections(s, 1);
    double complex p = I * 2 * M_PI * f, h = 1;
    for (int k = 0; k < n; k++)
        h *= (s[k].B[0] + p * (s[k].B[1] + p * s[k].B[2])) / (s[k].A[0] + p * (s[k].A[1] + p * s[k].A[2]));
    return cabs(h);
}

void comfort_wk_init(WkFilter *w, double fs)
{
    Section s[4];
    memset(w, 0, sizeof *w);
    w->nsec = sections(s, F2 < 0.4 * fs);
    for (int k = 0; k < w->nsec; k++) {
        /* s = K (1 - 1/z) / (1 + 1/z), K prewarped so the corner maps exactly */
        double wp = 2 * M_PI * s[k].fw, K = wp / tan(wp / (2 * fs)), K2 = K * K;
        const double *B = s[k].B, *A = s[k].A;
        double a0 = A[0] + A[1] * K + A[2] * K2;
        w->b[k][0] = (B[0] + B[1] * K + B[2] * K2) / a0;
        w->b[k][1] = (2 * B[0] - 2 * B[2] * K2) / a0;
        w->b[k][2] = (B[0] - B[1] * K + B[2] * K2) / a0;
        w->a[k][0] = 1;
        w->a[k][1] = (2 * A[0] - 2 * A[2] * K2) / a0;
        w->a[k][2] = (A[0] - A[1] * K + A[2] * K2) / a0;
    }
}

double comfort_wk_step(WkFilter *w, double x)
{
    for (int k = 0; k < w->nsec; k++) {
        const double *b = w->b[k], *a = w->a[k];
        double *s = w->s[k], y;
        if (!w->primed) {
            /* the steady state of a constant input x: y = (DC gain) x */
            y = (b[0] + b[1] + b[2]) / (1 + a[1] + a[2]) * x;
            s[1] = b[2] * x - a[2] * y;
            s[0] = b[1] * x - a[1] * y + s[1];
        } else {
            y = b[0] * x + s[0];
            s[0] = b[1] * x - a[1] * y + s[1];
            s[1] = b[2] * x - a[2] * y;
        }
        x = y;
    }
    w->primed = 1;
    return x;
}
