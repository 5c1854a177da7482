/* names.h — "did you mean" for unknown names (names.c).  Plain C. */
#ifndef VRSH_NAMES_H
#define VRSH_NAMES_H
#include <stddef.h>

/* "did you mean": up to max names closest to name (case-insensitive edit
 * distance, names_distance) among n candidates, joined by ", " into buf; returns how many
 * (0 leaves buf "").  Candidate i is the const char * at
 * (char *)base + i * stride, so both a plain array of names
 * (stride sizeof(char *)) and an array of structs whose first member is the
 * name (truck_params, stride sizeof(TruckParam)) work. */
int names_closest(const char *name, const void *base, size_t stride, int n, int max,
                  char *buf, size_t len);
/* the same with the largest distance given (names_closest: half the name's
 * length, at least 2); ranked by distance, then the longest common prefix,
 * then the candidates' order */
int names_closest_within(const char *name, const void *base, size_t stride, int n, int max, int limit,
                         char *buf, size_t len);
/* case-insensitive edit distance, a swap of neighbours one edit (Damerau) */
int names_distance(const char *a, const char *b);

#endif
