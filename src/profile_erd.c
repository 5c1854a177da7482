/* profile_erd.c — UMTRI ERD text profiles (ERDFILEV2.00): line 2 (channel
 * count, sample count, spacing; trailing commas as LTPP and ProVAL write
 * them), the header keywords in their fixed-width form (UNITSNAMmm  mm) or
 * with blanks, one unit per channel, any number of channels (the tracks
 * chosen with channels =), values spread over lines at will. */
#include "profile_priv.h"
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define MAXCHAN 10000

/* the numbers of line 2, separated by commas and blanks (empty fields, as
 * after a trailing comma, are not numbers); count, or -1 with the bad text */
static int line2_numbers(const char *s, double *v, int max, char *tok, size_t toklen)
{
    int k = 0;
    for (const char *p = s;;) {
        while (*p == ' ' || *p == '\t' || *p == ',' || *p == ';' || *p == '\r') p++;
        if (!*p) return k;
        char *end;
        double x = profile_strtod(p, &end);
        if (end == p || (*end && !strchr(" \t,;\r", *end))) {
            size_t j = 0;
            while (p[j] && !strchr(" \t,;\r", p[j]) && j + 1 < toklen) { tok[j] = p[j]; j++; }
            tok[j] = 0;
            return -1;
        }
        if (k < max) v[k] = x;
        k++;
        p = end;
    }
}

/* a header keyword at the start of the line, in either form: "XUNITS  m",
 * "XUNITSm", "XUNITS m"; the value after it in *rest */
static int keyword(const char *s, const char *kw, const char **rest)
{
    size_t L = strlen(kw);
    if (strncasecmp(s, kw, L) != 0) return 0;
    *rest = s + L;
    return 1;
}

/* the idx-th (0-based) blank-separated word of s into w; 1, or 0 when s has fewer */
static int word(const char *s, int idx, char *w, size_t wl)
{
    for (int i = 0;; i++) {
        while (*s == ' ' || *s == '\t' || *s == ',') s++;
        if (!*s) return 0;
        size_t L = strcspn(s, " \t,");
        if (i == idx) { snprintf(w, wl, "%.*s", (int)L, s); return 1; }
        s += L;
    }
}

static int count_words(const char *s)
{
    int n = 0;
    char w[8];
    while (word(s, n, w, sizeof w)) n++;
    return n;
}

Road *profile_read_erd(LineReader *lr, const ProfileOpts *o, char *err, size_t errlen)
{
    const char *path = lr->path;
    char *line, tok[64];
    long ln = 0, nch = 0, npts = 0;
    int ch[2] = { 0, 1 }, in_data = 0, rc, have = 0, sinking = 0;
    double dx = 0.0, *row = NULL;
    double xs = (o->given & PO_XUNITS) ? o->xscale : 1.0, hu = (o->given & PO_UNITS) ? o->hscale : 1.0, hs[2] = { hu, hu };
    size_t nsamp = 0;
    Sink sink;
    memset(&sink, 0, sizeof sink);
    while ((rc = lr_next(lr, &line, err, errlen)) == 1) {
        ln = lr->lineno;
        if (ln == 1) continue;   /* ERDFILEV2.00, checked by the caller */
        char *s = profile_clean_line(line, ln);
        if (ln == 2) {
            double v[8];
            int k = line2_numbers(s, v, 8, tok, sizeof tok);
            if (k < 6) {
                snprintf(err, errlen, "%s:2: ERD line 2 needs at least 6 numeric fields (channels, samples, ..., spacing)%s%s%s",
                         path, k == -1 ? " ('" : "", k == -1 ? tok : "", k == -1 ? "' is not a number)" : "");
                goto fail;
            }
            /* range-check before converting: (long)1e300 is undefined */
            if (!(v[0] >= 1.0 && v[0] <= MAXCHAN) || v[0] != floor(v[0])) {
                snprintf(err, errlen, "%s:2: the channel count (field 1) must be an integer 1 .. %d (got %g)", path, MAXCHAN, v[0]);
                goto fail;
            }
            nch = (long)v[0];
            if (!(v[1] >= 2.0 && v[1] <= 1e15) || v[1] != floor(v[1])) {
                snprintf(err, errlen, "%s:2: sample count must be an integer >= 2 (got %g)", path, v[1]);
                goto fail;
            }
            npts = (long)v[1];
            dx = v[5];
            if (!(dx > 0.0) || !isfinite(dx)) { snprintf(err, errlen, "%s:2: sample spacing (field 6) must be > 0 (got %g)", path, dx); goto fail; }
            if (o->given & PO_CHANNELS) {
                for (int t = 0; t < 2; t++) {
                    if (o->chan[t] > nch) {
                        snprintf(err, errlen, "%s:2: channels.%s = %d, but the file has %ld channel%s", path,
                                 t ? "right" : "left", o->chan[t], nch, nch == 1 ? "" : "s");
                        goto fail;
                    }
                    ch[t] = o->chan[t] - 1;
                }
            } else if (nch == 1) ch[1] = 0;
            else if (nch > 2) {
                snprintf(err, errlen, "%s:2: %ld channels; vrsh reads 1 (both tracks) or 2 (left, right) by itself: "
                         "say which are the tracks with channels = {left = 1, right = %ld}", path, nch, nch);
                goto fail;
            }
            row = malloc((size_t)nch * sizeof *row);
            if (!row) { snprintf(err, errlen, "%s:2: out of memory", path); goto fail; }
            continue;
        }
        if (!*s) continue;
        if (!in_data) {
            const char *rest;
            if (strcasecmp(s, "END") == 0) {
                in_data = 1;
                /* an absurd spacing: (n - 1) dx would overflow */
                if (!((double)(npts - 1) * dx * xs <= 1e9)) {
                    snprintf(err, errlen, "%s:2: the road would be %g m long (%ld samples every %g m; at most 1e+09 m)",
                             path, (double)(npts - 1) * dx * xs, npts, dx * xs);
                    goto fail;
                }
                sink_init(&sink, path, o, hs[0], hs[1], ch[0] == ch[1]);
                sink.dx = dx * xs;
                sinking = 1;
                continue;
            }
            if (keyword(s, "UNITSNAM", &rest)) {
                /* one unit per channel (or one for all), in 8-character fields */
                int nw = count_words(rest);
                for (int t = 0; t < 2; t++) {
                    char u[32];
                    int idx = nw == 1 ? 0 : ch[t];
                    if (nw != 1 && nw < nch && idx >= nw) {
                        snprintf(err, errlen, "%s:%ld: UNITSNAM gives %d unit%s for %ld channels", path, ln, nw, nw == 1 ? "" : "s", nch);
                        goto fail;
                    }
                    if (!word(rest, idx, u, sizeof u)) continue;   /* no unit written: metres */
                    double m = profile_unit(u);
                    if (!m && !(o->given & PO_UNITS)) {
                        snprintf(err, errlen, "%s:%ld: unknown unit '%s' in UNITSNAM (channel %d); give units = 'm', 'cm', 'mm', 'in' or 'ft'",
                                 path, ln, u, idx + 1);
                        goto fail;
                    }
                    if (m && (o->given & PO_UNITS) && m != o->hscale) {
                        snprintf(err, errlen, "%s:%ld: UNITSNAM gives channel %d in %s, but option units = '%s' says otherwise",
                                 path, ln, idx + 1, u, o->hunit ? o->hunit : "?");
                        goto fail;
                    }
                    hs[t] = m ? m : o->hscale;
                }
            } else if (keyword(s, "XUNITS", &rest)) {
                char u[32];
                if (word(rest, 0, u, sizeof u)) {
                    double m = profile_unit(u);
                    if (!m && !(o->given & PO_XUNITS)) {
                        snprintf(err, errlen, "%s:%ld: unknown unit '%s' in XUNITS; give xunits = 'm', 'ft', ...", path, ln, u);
                        goto fail;
                    }
                    if (m && (o->given & PO_XUNITS) && m != o->xscale) {
                        snprintf(err, errlen, "%s:%ld: XUNITS gives %s, but option xunits = '%s' says otherwise", path, ln, u,
                                 o->xunit ? o->xunit : "?");
                        goto fail;
                    }
                    xs = m ? m : o->xscale;
                }
            }
            continue;   /* TITLE, SHORTNAM, DATE, ...: not needed */
        }
        /* data: any number of values per line, nch per sample */
        for (char *p = s; *p;) {
            while (*p == ' ' || *p == '\t' || *p == ',' || *p == ';' || *p == '\r') p++;
            if (!*p) break;
            char *end;
            double v = profile_strtod(p, &end);
            if (end == p || !isfinite(v) || (*end && !strchr(" \t,;\r", *end))) {
                size_t j = 0;
                while (p[j] && !strchr(" \t,;\r", p[j]) && j + 1 < sizeof tok) { tok[j] = p[j]; j++; }
                tok[j] = 0;
                snprintf(err, errlen, "%s:%ld: '%s' is not a finite number", path, ln, tok);
                goto fail;
            }
            p = end;
            row[have++] = v;
            if (have == nch) {
                if ((long)nsamp >= npts) {
                    snprintf(err, errlen, "%s:%ld: more samples than the %ld of line 2", path, ln, npts);
                    goto fail;
                }
                if (sink_push(&sink, ln, (double)nsamp * dx * xs, row[ch[0]], row[ch[1]], err, errlen) != 0) goto fail;
                nsamp++;
                have = 0;
            }
        }
    }
    if (rc < 0) goto fail;
    if (ln < 2) { snprintf(err, errlen, "%s:1: ERD file ends after its first line", path); goto fail; }
    if (!in_data) { snprintf(err, errlen, "%s:%ld: ERD header has no END line", path, ln); goto fail; }
    if ((long)nsamp != npts || have) {
        snprintf(err, errlen, "%s:%ld: ERD line 2 announces %ld samples of %ld channels, the file has %zu%s",
                 path, ln, npts, nch, nsamp, have ? " and a partial sample" : "");
        goto fail;
    }
    free(row);
    return sink_finish(&sink, ln, err, errlen);
fail:
    free(row);
    if (sinking) sink_free(&sink);
    return NULL;
}
