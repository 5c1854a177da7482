/* profile_priv.h — what the CSV and ERD readers share: the sample sink
 * (missing-value codes, range and step checks, bridging, the road), line
 * cleaning and the header units.  Internal to profile_*.c. */
#ifndef VRSH_PROFILE_PRIV_H
#define VRSH_PROFILE_PRIV_H
#include <stddef.h>
#include "profile_io.h"
#include "lines.h"

/* Collects samples as they are read: heights in file units (raw) are
 * compared with the missing-value code, scaled, held within 10^4 m of the
 * first and within the step limit of the one before (the file's line in
 * every message, given once the whole file is read so that an error in its
 * structure comes first); x must increase (or decrease with reverse). */
typedef struct Sink {
    const char *path;
    double hs[2];           /* metres per file unit, left and right */
    int same;               /* one column for both tracks */
    int has_missing;
    double missing;
    double max_step;        /* m */
    int reverse;
    double dx;              /* > 0: the rows are this far apart (ERD, CSV with dx) */
    double *x, *h[2];
    size_t n, cap;
    size_t nmissing;        /* rows holding a missing value */
    double first[2], last[2], lastx[2], lastraw[2];
    int seen[2];
    char bad[512];          /* the first implausible height, reported at the end */
} Sink;

void sink_init(Sink *s, const char *path, const ProfileOpts *o, double hs_left, double hs_right, int same);
void sink_free(Sink *s);
/* one sample: x in metres, heights in file units; 0, or -1 with err */
int sink_push(Sink *s, long lineno, double x, double raw_left, double raw_right, char *err, size_t errlen);
/* the road (missing values bridged, a reversed profile turned round); the
 * sink is emptied either way */
Road *sink_finish(Sink *s, long lineno, char *err, size_t errlen);

/* strip a BOM (line 1), CR/LF, a # comment and blanks at both ends */
char *profile_clean_line(char *s, long lineno);

/* the unit written in a column name: "(mm)", "[ft]", "{m}", "height_in",
 * "x/m"; 1 with *m set, 0 when none is written, -1 when one is written in
 * brackets but is not a known unit (its text in unit) */
int profile_header_unit(const char *name, double *m, char *unit, size_t unitlen);

Road *profile_read_csv(LineReader *lr, const ProfileOpts *o, char *err, size_t errlen);
Road *profile_read_erd(LineReader *lr, const ProfileOpts *o, char *err, size_t errlen);

#endif
