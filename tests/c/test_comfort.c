/* test_comfort.c — the ISO 2631-1 weighting Wk: the formula against the
 * standard's table of Wk (Table 3, one-third-octave centres 0.1 .. 400 Hz,
 * three significant digits), the streaming filter against the formula on
 * sines, and the filter's priming (a constant gives no output). */
#include "ctest.h"
#include "comfort.h"
#include <math.h>

TEST(wk_formula_matches_the_iso_table)
{
    static const double f[] = { 0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63, 0.8, 1, 1.25, 1.6, 2,
        2.5, 3.15, 4, 5, 6.3, 8, 10, 12.5, 16, 20, 25, 31.5, 40, 50, 63, 80, 100, 125, 160, 200, 250, 315, 400 };
    static const double wk[] = { 31.2, 48.6, 79.0, 121, 182, 263, 352, 418, 459, 477, 482, 484, 494, 531,
        631, 804, 967, 1039, 1054, 1036, 988, 902, 768, 636, 513, 405, 314, 246, 186, 132, 88.7, 54.0, 28.5,
        15.2, 7.90, 3.98, 1.95 };
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
        NEAR(1000 * comfort_wk_gain(f[i]), wk[i], 0.004, 0);   /* the table's rounding */
}

/* r.m.s. out / r.m.s. in of a sine after 20 s of settling, over a whole
 * number of periods (about 20 s) */
static double sine_gain(double f, double fs)
{
    WkFilter w;
    comfort_wk_init(&w, fs);
    double so = 0, si = 0;
    long n0 = (long)(fs * 20), n = n0 + (long)(floor(20 * f) * fs / f + 0.5);
    for (long k = 0; k < n; k++) {
        double x = sin(2 * M_PI * f * (double)k / fs), y = comfort_wk_step(&w, x);
        if (k >= n0) { so += y * y; si += x * x; }
    }
    return sqrt(so / si);
}

TEST(wk_filter_follows_the_formula)
{
    /* at 1 kHz (simulate's default out_dt) to 0.1 % up to 20 Hz, where a
     * truck's body accelerations lie; at 100 Hz sampling (no 100 Hz band
     * limit) to 1 % up to 10 Hz */
    for (double f = 0.5; f <= 20; f *= 1.5) NEAR(sine_gain(f, 1000), comfort_wk_gain(f), 1e-3, 0);
    for (double f = 0.5; f <= 10; f *= 1.5) NEAR(sine_gain(f, 100), comfort_wk_gain(f), 0.01, 0);
}

TEST(wk_filter_primes_on_the_first_sample)
{
    WkFilter w;
    comfort_wk_init(&w, 1000);
    double worst = 0;
    for (int k = 0; k < 5000; k++) worst = fmax(worst, fabs(comfort_wk_step(&w, 3.0)));
    CHECK(worst < 1e-9, "a constant 3 m/s^2 gives %g after weighting (the high pass removes it)", worst);
}

int main(void)
{
    RUN(wk_formula_matches_the_iso_table);
    RUN(wk_filter_follows_the_formula);
    RUN(wk_filter_primes_on_the_first_sample);
    return ctest_failed != 0;
}
