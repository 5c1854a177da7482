/* profile_io.c — road profile files: which format a file is (CSV, ERD,
 * OpenCRG) and which options it takes, units, the number parser the readers
 * share, and the atomic writer of every format. */
#include "profile_io.h"
#include "profile_priv.h"
#include "crg.h"
#include "interrupt.h"
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

double profile_unit(const char *u)
{
    static const struct { const char *name; double m; } units[] = {
        { "m", 1.0 }, { "metre", 1.0 }, { "metres", 1.0 }, { "meter", 1.0 }, { "meters", 1.0 },
        { "cm", 0.01 }, { "centimetre", 0.01 }, { "centimetres", 0.01 }, { "centimeter", 0.01 }, { "centimeters", 0.01 },
        { "mm", 0.001 }, { "millimetre", 0.001 }, { "millimetres", 0.001 }, { "millimeter", 0.001 }, { "millimeters", 0.001 },
        { "um", 1e-6 }, { "\xc2\xb5m", 1e-6 }, { "\xce\xbcm", 1e-6 }, { "micron", 1e-6 }, { "microns", 1e-6 },
        { "micrometre", 1e-6 }, { "micrometres", 1e-6 }, { "micrometer", 1e-6 }, { "micrometers", 1e-6 },
        { "in", 0.0254 }, { "inch", 0.0254 }, { "inches", 0.0254 },
        { "ft", 0.3048 }, { "foot", 0.3048 }, { "feet", 0.3048 },
        { "km", 1000.0 }, { "kilometre", 1000.0 }, { "kilometres", 1000.0 }, { "kilometer", 1000.0 }, { "kilometers", 1000.0 },
        { "mi", 1609.344 }, { "mile", 1609.344 }, { "miles", 1609.344 },
        { NULL, 0 } };
    for (int i = 0; units[i].name; i++)
        if (strcasecmp(u, units[i].name) == 0) return units[i].m;
    return 0.0;
}

/* strtod with a fast path for short decimals (most measured profiles):
 * up to 15 significant digits and a decimal exponent within +-22, where
 * mantissa and 10^k are exact doubles and one IEEE multiply or divide gives
 * the correctly rounded result (Clinger), the same double strtod returns.
 * Everything else (17-digit round-trip output, hex, inf, nan) is strtod's. */
static const double pow10_tab[23] = {
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22 };

double profile_strtod(const char *s, char **end)
{
    const char *p = s;
    int neg = 0;
    if (*p == '-' || *p == '+') neg = *p++ == '-';
    unsigned long long mant = 0;
    int digits = 0, scale = 0, any = 0;
    while (*p == '0') { p++; any = 1; }                 /* leading zeros */
    for (; *p >= '0' && *p <= '9'; p++, any = 1) {
        if (digits >= 15) return strtod(s, end);
        mant = mant * 10 + (unsigned)(*p - '0'); digits++;
    }
    if (*p == '.') {
        p++;
        if (!digits) while (*p == '0') { p++; scale--; any = 1; }
        for (; *p >= '0' && *p <= '9'; p++, any = 1) {
            if (digits >= 15) return strtod(s, end);
            mant = mant * 10 + (unsigned)(*p - '0'); digits++; scale--;
        }
    }
    if (!any) return strtod(s, end);
    if (*p == 'e' || *p == 'E') {
        const char *q = p + 1;
        int eneg = 0, e = 0, ed = 0;
        if (*q == '-' || *q == '+') eneg = *q++ == '-';
        for (; *q >= '0' && *q <= '9'; q++, ed++) { if (e < 10000) e = e * 10 + (*q - '0'); }
        if (!ed) return strtod(s, end);
        scale += eneg ? -e : e;
        p = q;
    }
    if (*p == 'x' || *p == 'X' || *p == 'p' || *p == 'P' || *p == '.') return strtod(s, end);
    double v = (double)mant;
    if (mant == 0) scale = 0;
    if (scale < -22 || scale > 22) return strtod(s, end);
    v = scale < 0 ? v / pow10_tab[-scale] : v * pow10_tab[scale];
    *end = (char *)(uintptr_t)p;
    return neg ? -v : v;
}

/* the options each format takes */
static const struct { unsigned bit; const char *name; } optnames[] = {
    { PO_UNITS, "units" }, { PO_XUNITS, "xunits" }, { PO_MISSING, "missing" }, { PO_SEP, "sep" },
    { PO_DECIMAL, "decimal" }, { PO_COLUMNS, "columns" }, { PO_CHANNELS, "channels" }, { PO_DX, "dx" },
    { PO_REVERSE, "reverse" }, { PO_V, "v" }, { PO_MAXSTEP, "max_step" }, { 0, NULL } };

enum { FMT_CSV, FMT_ERD, FMT_CRG };

static int check_options(const char *path, int fmt, const ProfileOpts *o, char *err, size_t errlen)
{
    static const unsigned allowed[3] = {
        PO_UNITS | PO_XUNITS | PO_MISSING | PO_SEP | PO_DECIMAL | PO_COLUMNS | PO_DX | PO_REVERSE | PO_MAXSTEP,
        PO_UNITS | PO_XUNITS | PO_MISSING | PO_CHANNELS | PO_MAXSTEP,
        PO_V };
    static const char *const fname[3] = { "CSV", "ERD", "OpenCRG" };
    static const char *const hint[3] = { "", "", " (OpenCRG heights are metres with NaN for missing values)" };
    for (int i = 0; optnames[i].name; i++) {
        unsigned b = optnames[i].bit;
        if (!(o->given & b) || (allowed[fmt] & b)) continue;
        const char *for_ = b == PO_CHANNELS ? "ERD files (CSV: columns =)" : b == PO_COLUMNS ? "CSV files (ERD: channels =)"
                         : b == PO_V ? "OpenCRG files" : b == PO_UNITS || b == PO_XUNITS || b == PO_MISSING || b == PO_MAXSTEP
                         ? "CSV and ERD files" : "CSV files";
        snprintf(err, errlen, "%s: option '%s' is for %s; this is an %s file%s", path, optnames[i].name, for_,
                 fname[fmt], hint[fmt]);
        return -1;
    }
    if ((o->given & PO_DX) && (o->given & PO_REVERSE) && o->reverse) {
        snprintf(err, errlen, "%s: option 'reverse' needs an x column (with dx = the rows are in order)", path);
        return -1;
    }
    return 0;
}

/* the format from the first bytes: ERD by its first line, OpenCRG by a
 * first line (after '*' comments) that starts with '$', or the name */
static int detect(const char *path, const char *head, size_t n)
{
    const char *h = head, *e = head + n;
    if (n >= 3 && (unsigned char)h[0] == 0xEF && (unsigned char)h[1] == 0xBB && (unsigned char)h[2] == 0xBF) h += 3;
    if (e - h >= 9 && strncmp(h, "ERDFILEV2", 9) == 0) return FMT_ERD;
    size_t L = strlen(path);
    if (L >= 4 && strcasecmp(path + L - 4, ".crg") == 0) return FMT_CRG;
    while (h < e && *h == '*') {                       /* comment lines */
        const char *nl = memchr(h, '\n', (size_t)(e - h));
        if (!nl) return FMT_CSV;
        h = nl + 1;
    }
    return h < e && *h == '$' ? FMT_CRG : FMT_CSV;
}

Road *profile_load(const char *path, const ProfileOpts *o, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    if (!f) { snprintf(err, errlen, "cannot open %s: %s", path, strerror(errno)); return NULL; }
    /* a device or a pipe: rewind needs a file (and /dev/zero would only
     * end at the line-length cap) */
    struct stat st;
    if (fstat(fileno(f), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "%s: not a regular file", path);
        fclose(f);
        return NULL;
    }
    char head[4096];
    size_t got = fread(head, 1, sizeof head, f);
    int fmt = detect(path, head, got);
    Road *r = NULL;
    if (check_options(path, fmt, o, err, errlen) == 0) {
        rewind(f);
        LineReader lr;
        lr_init(&lr, f, path);
        if (fmt == FMT_ERD) r = profile_read_erd(&lr, o, err, errlen);
        else if (fmt == FMT_CRG) r = crg_read(&lr, (o->given & PO_V) != 0, o->v, err, errlen);
        else r = profile_read_csv(&lr, o, err, errlen);
        lr_free(&lr);
    }
    fclose(f);
    if (r) {
        const char *base = strrchr(path, '/');
        snprintf(r->origin, sizeof r->origin, "%s", base ? base + 1 : path);
    }
    return r;
}

int profile_save(const Road *r, const char *path, int format, char *err, size_t errlen)
{
    size_t L = strlen(path);
    char *tmp = malloc(L + 16);
    if (!tmp) { snprintf(err, errlen, "out of memory"); return -1; }
    memcpy(tmp, path, L);
    memcpy(tmp + L, ".tmpXXXXXX", 11);
    int fd = mkstemp(tmp);
    if (fd < 0) { snprintf(err, errlen, "cannot create a file next to %s: %s", path, strerror(errno)); free(tmp); return -1; }
    mode_t um = umask(0);
    umask(um);
    (void)fchmod(fd, 0666 & ~um);          /* mkstemp makes 0600 */
    FILE *f = fdopen(fd, "wb");
    if (!f) { snprintf(err, errlen, "cannot write %s: %s", path, strerror(errno)); close(fd); remove(tmp); free(tmp); return -1; }
    int bad = 0, intr = 0;
    errno = 0;
    /* a 2000 km text profile takes tens of seconds to write: Ctrl-C reaches it */
#define POLL(i) (((i) & 0xffff) == 0xffff && vrsh_interrupted() && (intr = bad = 1))
    if (format == PROFILE_ERD) {
        char title[sizeof r->origin];
        snprintf(title, sizeof title, "%s", r->origin[0] ? r->origin : "vrsh");
        for (char *c = title; *c; c++)
            if ((unsigned char)*c < 32 || *c == '#') *c = '_';     /* one header line, no comment */
        bad |= fprintf(f, "ERDFILEV2.00\n%d, %zu, 1, 1, 1, %.17g, 0\n", 2, r->n, r->dx) < 0;
        bad |= fprintf(f, "TITLE vrsh road profile (%s)\nSHORTNAM left right\nLONGNAME left track, right track\n"
                          "UNITSNAM m m\nXNAME distance\nXUNITS m\nEND\n", title) < 0;
        for (size_t i = 0; i < r->n && !bad && !POLL(i); i++)
            bad |= fprintf(f, "%.17g %.17g\n", r->h[0][i], r->h[1][i]) < 0;
    } else if (format == PROFILE_CSV) {
        bad |= fprintf(f, "x_m,left_m,right_m\n") < 0;
        for (size_t i = 0; i < r->n && !bad && !POLL(i); i++)
            bad |= fprintf(f, "%.17g,%.17g,%.17g\n", (double)i * r->dx, r->h[0][i], r->h[1][i]) < 0;
    } else {
        static const int kind[4] = { CRG_KRBI, CRG_KDBI, CRG_LRFI, CRG_LDFI };
        bad |= crg_write(f, r, kind[format - PROFILE_CRG_KRBI]) != 0;
    }
    int e = errno ? errno : EIO;
    if (fflush(f) != 0) { bad = 1; e = errno; }
    if (fclose(f) != 0) { bad = 1; e = errno; }
    if (!bad && rename(tmp, path) != 0) { bad = 1; e = errno; }
#undef POLL
    if (bad) {
        if (intr) snprintf(err, errlen, "interrupted");
        else snprintf(err, errlen, "cannot write %s: %s", path, strerror(e));
        remove(tmp);
    }
    free(tmp);
    return bad ? -1 : 0;
}
