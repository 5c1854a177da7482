/* names.c — "did you mean": the names nearest to a misspelt one by
 * case-insensitive edit distance, for every error that names an unknown
 * parameter, option, field or element. */
#include "names.h"
#include <ctype.h>
#include <stdio.h>
#include <string.h>

/* case-insensitive Levenshtein distance of two short names */
static int edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63) la = 63;
    if (lb > 63) lb = 63;
    int row[64];
    for (size_t j = 0; j <= lb; j++) row[j] = (int)j;
    for (size_t i = 1; i <= la; i++) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= lb; j++) {
            int up = row[j];
            int cost = tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]);
            int best = diag + cost;
            if (up + 1 < best) best = up + 1;
            if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[lb];
}

int names_closest(const char *name, const void *base, size_t stride, int n, int max,
                  char *buf, size_t len)
{
    int limit = (int)strlen(name) / 2;
    if (limit < 2) limit = 2;
    int found = 0;
    size_t used = 0;
    if (len) buf[0] = '\0';
    /* best first: every candidate at distance 0, then 1, ... up to limit */
    for (int d = 0; d <= limit && found < max; d++)
        for (int i = 0; i < n && found < max; i++) {
            const char *c = *(const char *const *)((const char *)base + (size_t)i * stride);
            if (edit_distance(name, c) != d) continue;
            int w = snprintf(buf + used, used < len ? len - used : 0, "%s%s", found ? ", " : "", c);
            if (w > 0) used += (size_t)w;
            found++;
        }
    if (used >= len && len) buf[len - 1] = '\0';
    return found;
}
