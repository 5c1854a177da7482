/* profile_sink.c — the samples of a CSV or ERD profile as they are read:
 * missing-value codes, plausibility of every height (range, step), x order,
 * then the bridging of missing values and the road; plus the small text
 * helpers both readers use (line cleaning, units in column names). */
#include "profile_priv.h"
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define HMAX 1e4    /* m from the first sample, as road_adopt allows */

void sink_init(Sink *s, const char *path, const ProfileOpts *o, double hs_left, double hs_right, int same)
{
    memset(s, 0, sizeof *s);
    s->path = path;
    s->hs[0] = hs_left;
    s->hs[1] = hs_right;
    s->same = same;
    s->has_missing = (o->given & PO_MISSING) != 0;
    s->missing = o->missing;
    s->max_step = (o->given & PO_MAXSTEP) ? o->max_step : PROFILE_MAX_STEP;
    s->reverse = (o->given & PO_REVERSE) && o->reverse;
}

void sink_free(Sink *s)
{
    free(s->x); free(s->h[0]); free(s->h[1]);
    s->x = s->h[0] = s->h[1] = NULL;
    s->n = s->cap = 0;
}

static int grow(Sink *s)
{
    size_t nc = s->cap ? 2 * s->cap : 4096;
    double *p[3] = { s->x, s->h[0], s->h[1] };
    for (int j = 0; j < 3; j++) {
        double *q = realloc(p[j], nc * sizeof(double));
        if (!q) return -1;
        p[j] = q;
        if (j == 0) s->x = q; else s->h[j - 1] = q;
    }
    s->cap = nc;
    return 0;
}

int sink_push(Sink *s, long ln, double x, double raw_left, double raw_right, char *err, size_t errlen)
{
    static const char *const name[2] = { "left track", "right track" };
    if (s->n > 0) {
        double px = s->x[s->n - 1];
        if (s->reverse ? !(x < px) : !(x > px)) {
            const char *why = x == px ? ": a duplicate station" :
                s->n == 1 && !s->reverse ? ": x decreasing down the file needs reverse = true" : "";
            snprintf(err, errlen, "%s:%ld: x is not %s (%.9g after %.9g)%s", s->path, ln,
                     s->reverse ? "decreasing (reverse = true)" : "increasing", x, px, why);
            return -1;
        }
    }
    double raw[2] = { raw_left, raw_right }, h[2];
    int miss = 0;
    for (int t = 0; t < 2; t++) {
        if (t == 1 && s->same) { h[1] = h[0]; break; }
        if (s->has_missing && raw[t] == s->missing) { h[t] = NAN; miss = 1; continue; }
        double v = raw[t] * s->hs[t];
        if (!s->seen[t]) {
            s->first[t] = v;
        } else {
            /* implausible heights are reported after the whole file is
             * read, so that an error in its structure comes first */
            const char *what = s->same ? "height" : name[t];
            double step = fabs(v - s->last[t]), gap = fabs(x - s->lastx[t]);
            if (s->bad[0]) {
            } else if (!(fabs(v - s->first[t]) <= HMAX)) {
                snprintf(s->bad, sizeof s->bad, "%s:%ld: height out of range: the %s is %.6g m from the first sample (at most %g m)",
                         s->path, ln, what, v - s->first[t], HMAX);
            } else if (step > s->max_step + 0.5 * gap) {
                double code = fabs(raw[t]) > fabs(s->lastraw[t]) ? raw[t] : s->lastraw[t];
                snprintf(s->bad, sizeof s->bad, "%s:%ld: the %s jumps %.4g m between samples %.4g m apart (%.9g after %.9g in the file), "
                         "far beyond any road: a missing-value code (missing = %.9g) or heights in another unit (units = ...)? "
                         "(max_step = %g m plus a 50%% grade is the limit; raise it for a real step)",
                         s->path, ln, what, step, gap, raw[t], s->lastraw[t], code, s->max_step);
            }
        }
        s->seen[t] = 1;
        s->last[t] = v;
        s->lastx[t] = x;
        s->lastraw[t] = raw[t];
        h[t] = v;
    }
    if (s->n == s->cap && grow(s) != 0) { snprintf(err, errlen, "%s:%ld: out of memory", s->path, ln); return -1; }
    s->x[s->n] = x;
    s->h[0][s->n] = h[0];
    s->h[1][s->n] = h[1];
    s->n++;
    s->nmissing += (size_t)miss;
    return 0;
}

/* fill the NaN of track h between finite neighbours, linearly in x */
static void bridge(size_t n, const double *x, double *h)
{
    size_t prev = 0;
    for (size_t i = 1; i < n; i++) {
        if (isnan(h[i])) continue;
        if (i > prev + 1)
            for (size_t k = prev + 1; k < i; k++)
                h[k] = h[prev] + (h[i] - h[prev]) * ((x[k] - x[prev]) / (x[i] - x[prev]));
        prev = i;
    }
}

Road *sink_finish(Sink *s, long ln, char *err, size_t errlen)
{
    Road *road = NULL;
    if (ln < 1) ln = 1;
    if (s->bad[0]) { snprintf(err, errlen, "%s", s->bad); goto out; }
    if (s->n < 2) {
        snprintf(err, errlen, "%s:%ld: %s", s->path, ln,
                 s->n ? "only one sample (a road needs at least 2)" : "no data (empty file)");
        goto out;
    }
    size_t i0 = 0, i1 = s->n;                 /* rows [i0, i1) with both tracks read */
    if (s->nmissing) {
        while (i0 < s->n && (isnan(s->h[0][i0]) || isnan(s->h[1][i0]))) i0++;
        while (i1 > i0 && (isnan(s->h[0][i1 - 1]) || isnan(s->h[1][i1 - 1]))) i1--;
        if (i1 - i0 < 2) {
            snprintf(err, errlen, "%s:%ld: fewer than 2 samples with both tracks measured (the other %zu hold the missing-value code %.9g)",
                     s->path, ln, s->n - (i1 - i0), s->missing);
            goto out;
        }
        for (int t = 0; t < 2; t++) bridge(i1 - i0, s->x + i0, s->h[t] + i0);
    }
    size_t n = i1 - i0;
    if (i0 > 0) {
        memmove(s->x, s->x + i0, n * sizeof(double));
        memmove(s->h[0], s->h[0] + i0, n * sizeof(double));
        memmove(s->h[1], s->h[1] + i0, n * sizeof(double));
    }
    if (s->reverse)                           /* the road follows the file's order */
        for (size_t i = 0; i < n; i++) s->x[i] = -s->x[i];
    size_t bad, nmiss = s->nmissing;
    double *x = s->x, *l = s->h[0], *r = s->h[1];
    s->x = s->h[0] = s->h[1] = NULL;          /* adopted, freed on error too */
    if (s->dx > 0) {                          /* equally spaced rows: dx exactly as given */
        free(x);
        road = road_adopt(n, s->dx, l, r, err, errlen);
    } else road = road_from_xy_adopt(n, x, l, r, &bad, err, errlen);
    if (!road) {
        char m[300];
        snprintf(m, sizeof m, "%s", err);
        snprintf(err, errlen, "%s: %s", s->path, m);
    } else road->missing = nmiss;
out:
    sink_free(s);
    return road;
}

char *profile_clean_line(char *s, long lineno)
{
    if (lineno == 1 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB && (unsigned char)s[2] == 0xBF) s += 3;
    char *h = strchr(s, '#');
    if (h) *h = 0;
    size_t L = strlen(s);
    while (L > 0 && (s[L - 1] == '\n' || s[L - 1] == '\r' || s[L - 1] == ' ' || s[L - 1] == '\t')) s[--L] = 0;
    while (*s == ' ' || *s == '\t') s++;
    return s;
}

int profile_header_unit(const char *name, double *m, char *unit, size_t unitlen)
{
    static const char open[] = "([{", close[] = ")]}";
    size_t L = strlen(name);
    while (L > 0 && isspace((unsigned char)name[L - 1])) L--;
    /* a bracketed unit at the end: "Elevation (mm)", "x [ft]" */
    if (L > 0 && strchr(close, name[L - 1])) {
        char c = open[strchr(close, name[L - 1]) - close];
        size_t b = L - 1;
        while (b > 0 && name[b - 1] != c) b--;
        if (b > 0) {
            size_t i = b, j = L - 1;
            while (i < j && isspace((unsigned char)name[i])) i++;
            while (j > i && isspace((unsigned char)name[j - 1])) j--;
            snprintf(unit, unitlen, "%.*s", (int)(j - i), name + i);
            *m = profile_unit(unit);
            return *m > 0 ? 1 : -1;
        }
    }
    /* a suffix after '_' or '/': "height_in", "x_m", "h/mm"; not a unit
     * ("h_left") means no unit is written */
    for (size_t k = L; k > 0; k--) {
        if (name[k - 1] == '_' || name[k - 1] == '/') {
            snprintf(unit, unitlen, "%.*s", (int)(L - k), name + k);
            *m = profile_unit(unit);
            return *m > 0 ? 1 : 0;
        }
    }
    return 0;
}
