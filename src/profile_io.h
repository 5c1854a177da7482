/* profile_io.h — measured road profiles on disk: CSV, UMTRI ERD text files
 * (ERDFILEV2.00) and OpenCRG files, read by streaming with a file:line (or
 * byte offset) message for every malformed input, written atomically (a
 * temp file in the same directory, then rename).  Plain C. */
#ifndef VRSH_PROFILE_IO_H
#define VRSH_PROFILE_IO_H
#include <stddef.h>
#include "road.h"

/* which options were given (ProfileOpts.given): each format accepts some */
enum {
    PO_UNITS = 1 << 0, PO_XUNITS = 1 << 1, PO_MISSING = 1 << 2, PO_SEP = 1 << 3,
    PO_DECIMAL = 1 << 4, PO_COLUMNS = 1 << 5, PO_CHANNELS = 1 << 6, PO_DX = 1 << 7,
    PO_REVERSE = 1 << 8, PO_V = 1 << 9, PO_MAXSTEP = 1 << 10
};

/* Reading options; all zero is the default (everything from the file). */
typedef struct ProfileOpts {
    double hscale;          /* metres per height unit (PO_UNITS), else 0 */
    double xscale;          /* metres per x unit (PO_XUNITS), else 0 */
    const char *hunit;      /* the unit names given, for messages */
    const char *xunit;
    double missing;         /* PO_MISSING: the code of a missing height */
    char sep;               /* PO_SEP: ',', ';', '\t' or ' ' (runs of blanks) */
    char decimal;           /* PO_DECIMAL: '.' or ',' */
    int col[3];             /* PO_COLUMNS: x, left, right, 1-based (0: none; left == right: one column) */
    const char *colname[3]; /* ... or header names (when col[k] is 0) */
    int chan[2];            /* PO_CHANNELS: ERD channels left, right, 1-based */
    double dx;              /* PO_DX: CSV without x, spacing in x units */
    int reverse;            /* PO_REVERSE: x decreases down the file */
    double v[2];            /* PO_V: CRG lateral positions of left, right (m) */
    double max_step;        /* PO_MAXSTEP: largest plausible height step, m */
    unsigned given;         /* PO_* */
} ProfileOpts;

/* the default largest plausible step between neighbouring heights, m
 * (plus half the spacing: a 50 % grade) */
#define PROFILE_MAX_STEP 0.5

/* metres per unit for "m", "cm", "mm", "um", "in", "ft", "km", "mi" and
 * spelled-out forms (metres, inches, feet, ...), any case; 0 if unknown */
double profile_unit(const char *name);

/* Load a CSV, ERD (first line ERDFILEV2...) or OpenCRG file (name ending
 * in .crg, or a first line that is not a '*' comment starting with '$').
 * NULL on error, with "PATH:LINE: what", "PATH: byte N: what" (binary CRG
 * data) or "PATH: what" in err; polls vrsh_interrupted() and then fails
 * with err = "interrupted". */
Road *profile_load(const char *path, const ProfileOpts *o, char *err, size_t errlen);

/* strtod (C locale), faster on short decimals; same results, bit for bit */
double profile_strtod(const char *s, char **end);

enum { PROFILE_CSV, PROFILE_ERD, PROFILE_CRG_KRBI, PROFILE_CRG_KDBI, PROFILE_CRG_LRFI, PROFILE_CRG_LDFI };
/* Write the road: CSV and ERD heights with %.17g (a load gives the same
 * doubles back), CRG as two long sections in the given data format; -1
 * and err on failure ("interrupted" after a Ctrl-C), the old file untouched. */
int profile_save(const Road *r, const char *path, int format, char *err, size_t errlen);

#endif
