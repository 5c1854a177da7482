/* names.c — "did you mean": the names nearest to a misspelt one by
 * case-insensitive edit distance, for every error that names an unknown
 * parameter, option, field or element. */
#include "names.h"
#include <ctype.h>
#include <stdio.h>
#include <string.h>

/* case-insensitive edit distance of two short names, counting a swap of
 * neighbours as one edit (optimal string alignment, Damerau) */
int names_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63) la = 63;
    if (lb > 63) lb = 63;
    int d[64][64];
    for (size_t i = 0; i <= la; i++) d[i][0] = (int)i;
    for (size_t j = 0; j <= lb; j++) d[0][j] = (int)j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            int ai = tolower((unsigned char)a[i - 1]), bj = tolower((unsigned char)b[j - 1]);
            int best = d[i - 1][j - 1] + (ai != bj);
            if (d[i - 1][j] + 1 < best) best = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < best) best = d[i][j - 1] + 1;
            if (i > 1 && j > 1 && ai == tolower((unsigned char)b[j - 2]) && tolower((unsigned char)a[i - 2]) == bj
                && d[i - 2][j - 2] + 1 < best)
                best = d[i - 2][j - 2] + 1;
            d[i][j] = best;
        }
    return d[la][lb];
}

static size_t common_prefix(const char *a, const char *b)
{
    size_t n = 0;
    while (a[n] && b[n] && tolower((unsigned char)a[n]) == tolower((unsigned char)b[n])) n++;
    return n;
}

int names_closest_within(const char *name, const void *base, size_t stride, int n, int max, int limit,
                         char *buf, size_t len)
{
    int found = 0;
    size_t used = 0;
    if (len) buf[0] = '\0';
    enum { CAP = 4096 };
    unsigned char taken[CAP] = { 0 };
    if (n > CAP) n = CAP;
    /* best first: the smallest distance, then the longest common prefix,
     * then the candidates' own order */
    while (found < max) {
        int bi = -1, bd = 0;
        size_t bp = 0;
        for (int i = 0; i < n; i++) {
            if (taken[i]) continue;
            const char *c = *(const char *const *)((const char *)base + (size_t)i * stride);
            int d = names_distance(name, c);
            if (d > limit) continue;
            size_t p = common_prefix(name, c);
            if (bi < 0 || d < bd || (d == bd && p > bp)) { bi = i; bd = d; bp = p; }
        }
        if (bi < 0) break;
        taken[bi] = 1;
        const char *c = *(const char *const *)((const char *)base + (size_t)bi * stride);
        int w = snprintf(buf + used, used < len ? len - used : 0, "%s%s", found ? ", " : "", c);
        if (w > 0) used += (size_t)w;
        found++;
    }
    if (used >= len && len) buf[len - 1] = '\0';
    return found;
}

int names_closest(const char *name, const void *base, size_t stride, int n, int max,
                  char *buf, size_t len)
{
    int limit = (int)strlen(name) / 2;
    if (limit < 2) limit = 2;
    return names_closest_within(name, base, stride, n, max, limit, buf, len);
}
