/* crg.c — OpenCRG files: the text header ($CT, $ROAD_CRG, $KD_DEFINITION,
 * the $$$$ separator), the data block in any of the formats [LK][RD][FB]I
 * (formatted fields of 10 or 20 characters split by column, big-endian
 * IEEE binary, records of 80 bytes), NaN handling, the two tracks picked
 * out of the cross sections; and the writer. */
#include "crg.h"
#include <ctype.h>
#include <stdarg.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define MAXCHAN 100000

enum { S_NONE, S_CT, S_ROAD, S_KD, S_OTHER };

typedef struct Sec { double v; int idx, col; } Sec;

typedef struct Crg {
    const char *path;
    char *err;
    size_t errlen;
    /* $ROAD_CRG and the U: channel */
    double inc, startu, endu, vright, vleft, vinc, uinc_u, ustart_u;
    int has_inc, has_startu, has_endu, has_vright, has_vleft, has_vinc, has_uinc_u, has_ustart_u;
    /* $KD_DEFINITION */
    int longfmt, dbl, text, has_kd;
    int nch;
    Sec *sec;
    int nsec, seccap, byindex, byv;
    long kd_line;
    /* the tracks: between sections j and j+1 at weight w */
    double vt[2], w[2];
    int j[2];
    /* rows */
    double *row, *z, *out[2];
    int have;
    size_t n, cap, rows_read, pending;
    int bin;                 /* locations are byte offsets */
    long long row_at, pending_at;
} Crg;

/* "PATH:LINE: what" (text) or "PATH: byte N: what" (binary data); -1 */
#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
static int failf(Crg *c, int bin, long long at, const char *fmt, ...)
{
    char msg[300];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (bin) snprintf(c->err, c->errlen, "%s: byte %lld: %s", c->path, at, msg);
    else snprintf(c->err, c->errlen, "%s:%lld: %s", c->path, at, msg);
    return -1;
}
#define fail_line(c, ln, ...) failf((c), 0, (long long)(ln), __VA_ARGS__)
#define fail_at(c, at, ...) failf((c), (c)->bin, (at), __VA_ARGS__)

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t') s++;
    size_t L = strlen(s);
    while (L > 0 && (s[L - 1] == ' ' || s[L - 1] == '\t' || s[L - 1] == '\r')) s[--L] = 0;
    return s;
}

/* a whole number in s (blanks around it allowed); 0 or -1 */
static int number(const char *s, double *v)
{
    char *end;
    while (*s == ' ' || *s == '\t') s++;
    *v = strtod(s, &end);
    if (end == s) return -1;
    while (*end == ' ' || *end == '\t') end++;
    return *end || !isfinite(*v) ? -1 : 0;
}

static int road_key(Crg *c, long ln, char *s)
{
    static const char *const keys[] = { "REFERENCE_LINE_INCREMENT", "REFERENCE_LINE_START_U", "REFERENCE_LINE_END_U",
        "LONG_SECTION_V_RIGHT", "LONG_SECTION_V_LEFT", "LONG_SECTION_V_INCREMENT", NULL };
    char *eq = strchr(s, '=');
    if (!eq) return fail_line(c, ln, "expected KEY = value in $ROAD_CRG (got '%.60s')", s);
    *eq = 0;
    char *key = trim(s), *val = eq + 1;
    for (int k = 0; keys[k]; k++) {
        if (strcasecmp(key, keys[k]) != 0) continue;
        double v;
        if (number(val, &v) != 0) return fail_line(c, ln, "%s is not a number", keys[k]);
        double *dst[] = { &c->inc, &c->startu, &c->endu, &c->vright, &c->vleft, &c->vinc };
        int *has[] = { &c->has_inc, &c->has_startu, &c->has_endu, &c->has_vright, &c->has_vleft, &c->has_vinc };
        *dst[k] = v;
        *has[k] = 1;
    }
    return 0;   /* other keys (start x, y, heading, slope, banking, ...): not read */
}

static int add_section(Crg *c, long ln, char *name, const char *unit)
{
    char *p = trim(name + 12);                  /* after "long section" */
    Sec s = { 0.0, 0, c->nch };
    if (strncasecmp(p, "at v", 4) == 0) {
        p = trim(p + 4);
        if (*p != '=' || number(p + 1, &s.v) != 0)
            return fail_line(c, ln, "long section position must read 'at v = <metres>' (got '%.40s')", name);
        c->byv = 1;
    } else {
        double k;
        if (number(p, &k) != 0 || k != floor(k) || !(k >= 1 && k <= MAXCHAN))
            return fail_line(c, ln, "long section number must be a whole number 1, 2, ... (got '%.40s')", p);
        s.idx = (int)k;
        c->byindex = 1;
    }
    if (strcasecmp(unit, "m") != 0) return fail_line(c, ln, "the unit of a long section must be m (got '%.20s')", unit);
    if (c->nsec == c->seccap) {
        int nc = c->seccap ? 2 * c->seccap : 16;
        Sec *q = realloc(c->sec, (size_t)nc * sizeof *q);
        if (!q) return fail_line(c, ln, "out of memory");
        c->sec = q;
        c->seccap = nc;
    }
    c->sec[c->nsec++] = s;
    return 0;
}

static int kd_line(Crg *c, long ln, char *s)
{
    if (strncmp(s, "#:", 2) == 0) {
        char *f = trim(s + 2);
        char u[5] = "";
        size_t L = strlen(f);
        for (size_t i = 0; i < 4 && i < L; i++) u[i] = (char)toupper((unsigned char)f[i]);
        if (L != 4 || !strchr("LK", u[0]) || !strchr("RD", u[1]) || !strchr("FB", u[2]) || u[3] != 'I')
            return fail_line(c, ln, "unknown data format '#:%.20s' (OpenCRG: L or K, R or D, F or B, then I, e.g. KRBI or LRFI)", f);
        c->longfmt = u[0] == 'L';
        c->dbl = u[1] == 'D';
        c->text = u[2] == 'F';
        return 0;
    }
    int isu = strncmp(s, "U:", 2) == 0, isd = strncmp(s, "D:", 2) == 0;
    if (!isu && !isd) return 0;                 /* other definitions: not needed */
    char *name = s + 2, *comma = strchr(name, ',');
    char *unit = comma ? comma + 1 : (char *)"";
    if (comma) *comma = 0;
    char *more = strchr(unit, ',');
    if (more) *more++ = 0;
    name = trim(name);
    unit = trim(unit);
    if (isu) {                                  /* U:reference line u,m,START,INCREMENT */
        if (strcasecmp(name, "reference line u") == 0 && more) {
            char *inc = strchr(more, ',');
            if (inc) *inc++ = 0;
            double v;
            if (number(more, &v) == 0) { c->ustart_u = v; c->has_ustart_u = 1; }
            if (inc && number(inc, &v) == 0) { c->uinc_u = v; c->has_uinc_u = 1; }
        }
        return 0;
    }
    if (c->nch >= MAXCHAN) return fail_line(c, ln, "more than %d channels", MAXCHAN);
    int rc = strncasecmp(name, "long section", 12) == 0 ? add_section(c, ln, name, unit) : 0;
    c->nch++;                                   /* reference line channels: read past */
    return rc;
}

static int cmp_v(const void *a, const void *b)
{
    double u = ((const Sec *)a)->v, w = ((const Sec *)b)->v;
    return (u > w) - (u < w);
}

static int cmp_idx(const void *a, const void *b) { return ((const Sec *)a)->idx - ((const Sec *)b)->idx; }

/* after the header: the u grid, the v of every section, the tracks */
static int prepare(Crg *c, long ln, int has_v, const double v[2])
{
    if (!c->has_kd || c->nsec == 0)
        return fail_line(c, ln, "no long sections: $KD_DEFINITION needs 'D:long section ...,m' lines");
    if (c->nsec < 2) return fail_line(c, c->kd_line, "only one long section (OpenCRG needs at least 2)");
    if (c->byindex && c->byv)
        return fail_line(c, c->kd_line, "long sections given both by number and 'at v =' (one or the other)");
    if (!c->has_inc && !c->has_uinc_u)
        return fail_line(c, ln, "missing mandatory key REFERENCE_LINE_INCREMENT (the u step) in $ROAD_CRG");
    if (c->has_inc && c->has_uinc_u && fabs(c->inc - c->uinc_u) > 1e-9 * fabs(c->inc))
        return fail_line(c, ln, "REFERENCE_LINE_INCREMENT = %g, but the U: channel gives %g", c->inc, c->uinc_u);
    if (!c->has_inc) c->inc = c->uinc_u;
    if (!(c->inc >= 1e-6)) return fail_line(c, ln, "REFERENCE_LINE_INCREMENT must be at least 1e-06 m (got %g)", c->inc);
    if (!c->has_startu) c->startu = c->has_ustart_u ? c->ustart_u : 0.0;
    if (c->has_endu && !(c->endu > c->startu))
        return fail_line(c, ln, "REFERENCE_LINE_END_U = %g is not past START_U = %g", c->endu, c->startu);
    if (c->has_endu && !((c->endu - c->startu) / c->inc < 1e12))
        return fail_line(c, ln, "REFERENCE_LINE_END_U gives %g rows", (c->endu - c->startu) / c->inc);
    int n = c->nsec;
    if (c->byindex) {
        qsort(c->sec, (size_t)n, sizeof *c->sec, cmp_idx);
        for (int k = 0; k < n; k++)
            if (c->sec[k].idx != k + 1)
                return fail_line(c, c->kd_line, "long sections must be numbered 1 .. %d once each (section %d is missing or twice)",
                                 n, k + 1);
        double vinc = c->has_vinc ? c->vinc : c->has_vleft && c->has_vright ? (c->vleft - c->vright) / (n - 1) : 0.01;
        double vr = c->has_vright ? c->vright : c->has_vleft ? c->vleft - (n - 1) * vinc : -0.5 * vinc * (n - 1);
        if (!(vinc > 0)) return fail_line(c, ln, "LONG_SECTION_V_INCREMENT must be > 0 (got %g)", vinc);
        if (c->has_vinc && c->has_vleft && c->has_vright &&
            fabs(c->vleft - (c->vright + (n - 1) * vinc)) > 1e-6 * (1.0 + fabs(c->vleft)))
            return fail_line(c, ln, "LONG_SECTION_V_LEFT = %g does not match V_RIGHT + (N - 1) V_INCREMENT = %g",
                             c->vleft, c->vright + (n - 1) * vinc);
        for (int k = 0; k < n; k++) c->sec[k].v = vr + k * vinc;
    } else {
        qsort(c->sec, (size_t)n, sizeof *c->sec, cmp_v);
        for (int k = 1; k < n; k++)
            if (!(c->sec[k].v - c->sec[k - 1].v > 1e-9))
                return fail_line(c, c->kd_line, "two long sections at v = %g m", c->sec[k].v);
    }
    double lo = c->sec[0].v, hi = c->sec[n - 1].v;
    c->vt[0] = has_v ? v[0] : CRG_DEFAULT_V;
    c->vt[1] = has_v ? v[1] : -CRG_DEFAULT_V;
    for (int t = 0; t < 2; t++) {
        if (has_v && !(c->vt[t] >= lo - 1e-9 && c->vt[t] <= hi + 1e-9)) {
            snprintf(c->err, c->errlen, "%s: v.%s = %g m is outside the long sections (%g .. %g m)", c->path,
                     t ? "right" : "left", c->vt[t], lo, hi);
            return -1;
        }
        if (c->vt[t] < lo) c->vt[t] = lo;       /* the default at a narrow grid: its edges */
        if (c->vt[t] > hi) c->vt[t] = hi;
        int j = 0;
        while (j + 2 < n && c->sec[j + 1].v <= c->vt[t]) j++;
        double w = (c->vt[t] - c->sec[j].v) / (c->sec[j + 1].v - c->sec[j].v);
        /* on a section (to a nanometre: v from LONG_SECTION_V_RIGHT + k
         * INCREMENT is rounded) is that section, exactly */
        if (fabs(c->vt[t] - c->sec[j].v) <= 1e-9) w = 0;
        if (fabs(c->vt[t] - c->sec[j + 1].v) <= 1e-9) w = 1;
        c->j[t] = j;
        c->w[t] = w < 0 ? 0 : w > 1 ? 1 : w;
    }
    c->row = malloc((size_t)c->nch * sizeof *c->row);
    c->z = malloc((size_t)n * sizeof *c->z);
    if (!c->row || !c->z) return fail_line(c, ln, "out of memory");
    return 0;
}

/* a complete row: NaN filled from the inside out, the two tracks kept */
static int take_row(Crg *c)
{
    int n = c->nsec, any = 0;
    for (int k = 0; k < n; k++) {
        c->z[k] = c->row[c->sec[k].col];
        any |= !isnan(c->z[k]);
    }
    c->have = 0;
    c->rows_read++;
    if (!any) {                                  /* padding, if only at the end */
        if (!c->pending++) c->pending_at = c->row_at;
        return 0;
    }
    if (c->pending)
        return fail_at(c, c->pending_at, "every long section is NaN in row %zu (only the end of the block may be NaN padding)",
                       c->rows_read - c->pending);
    for (int k = 1; k < n; k++) if (isnan(c->z[k])) c->z[k] = c->z[k - 1];
    for (int k = n - 2; k >= 0; k--) if (isnan(c->z[k])) c->z[k] = c->z[k + 1];
    if (c->n == c->cap) {
        size_t nc = c->cap ? 2 * c->cap : 4096;
        for (int t = 0; t < 2; t++) {
            double *q = realloc(c->out[t], nc * sizeof *q);
            if (!q) return fail_at(c, c->row_at, "out of memory");
            c->out[t] = q;
        }
        c->cap = nc;
    }
    for (int t = 0; t < 2; t++) {
        int j = c->j[t];
        double w = c->w[t];
        c->out[t][c->n] = w == 0 ? c->z[j] : w == 1 ? c->z[j + 1] : (1 - w) * c->z[j] + w * c->z[j + 1];
    }
    c->n++;
    return 0;
}

static int feed(Crg *c, double v, long long at)
{
    if (isinf(v)) return fail_at(c, at, "an infinite value");
    if (c->have == 0) c->row_at = at;
    c->row[c->have++] = v;
    return c->have == c->nch ? take_row(c) : 0;
}

/* one formatted field: blank or '*...' is NaN, else a number (a Fortran
 * D exponent too) */
static int field(Crg *c, long ln, const char *s, size_t w, double *v)
{
    char buf[32];
    memcpy(buf, s, w);
    buf[w] = 0;
    char *p = trim(buf);
    if (!*p || *p == '*') { *v = NAN; return 0; }
    for (char *q = p; *q; q++) if (*q == 'D' || *q == 'd') *q = 'E';
    char *end;
    *v = strtod(p, &end);
    if (end == p || *end || isinf(*v))
        return fail_line(c, ln, "'%s' is not a number (nor a '*' placeholder for NaN)", p);
    return 0;
}

static int read_text(Crg *c, LineReader *lr)
{
    size_t w = c->dbl ? 20 : 10, per = 80 / w;
    char *line;
    int rc;
    while ((rc = lr_next(lr, &line, c->err, c->errlen)) == 1) {
        long ln = lr->lineno;
        size_t L = strlen(line);
        while (L > 0 && (line[L - 1] == '\r' || line[L - 1] == ' ')) line[--L] = 0;
        if (L == 0) continue;
        if (L > 80) return fail_line(c, ln, "data record longer than 80 characters");
        char rec[81];
        memset(rec, ' ', 80);
        memcpy(rec, line, L);
        /* long: a row starts on a new record and takes what it needs;
         * kernel: every field of the record, in order; a record is 80
         * characters, the blanks a short line lacks are NaN fields */
        size_t nf = c->longfmt ? (size_t)(c->nch - c->have) : per;
        if (nf > per) nf = per;
        for (size_t k = 0; k < nf; k++) {
            double v;
            if (field(c, ln, rec + k * w, w, &v) != 0 || feed(c, v, ln) != 0) return -1;
        }
    }
    return rc;
}

static double get_be(const unsigned char *b, int dbl)
{
    if (dbl) {
        uint64_t u = 0;
        for (int i = 0; i < 8; i++) u = u << 8 | b[i];
        double d;
        memcpy(&d, &u, sizeof d);
        return d;
    }
    uint32_t u = (uint32_t)b[0] << 24 | (uint32_t)b[1] << 16 | (uint32_t)b[2] << 8 | b[3];
    float f;
    memcpy(&f, &u, sizeof f);
    return (double)f;
}

static int read_binary(Crg *c, LineReader *lr)
{
    size_t vs = c->dbl ? 8 : 4;
    size_t rowbytes = c->longfmt ? ((size_t)c->nch * vs + 79) / 80 * 80 : 80;
    unsigned char *buf = malloc(rowbytes);
    if (!buf) return fail_at(c, lr->off, "out of memory");
    int rc = 0;
    for (;;) {
        long long at = lr->off;
        long got = lr_read(lr, buf, rowbytes, c->err, c->errlen);
        if (got < 0) { rc = -1; break; }
        if (got == 0) break;
        size_t nv = (size_t)got / vs;
        if (c->longfmt && nv > (size_t)c->nch) nv = (size_t)c->nch;     /* the rest is padding */
        if ((size_t)got % vs && (!c->longfmt || nv < (size_t)c->nch)) {
            rc = fail_at(c, at + (long long)(got / (long)vs * (long)vs), "the data block ends inside a number (of %zu bytes)", vs);
            break;
        }
        for (size_t k = 0; k < nv && rc == 0; k++) rc = feed(c, get_be(buf + k * vs, c->dbl), at + (long long)(k * vs));
        if (rc || (size_t)got < rowbytes) break;
    }
    free(buf);
    return rc;
}

static void crg_free(Crg *c)
{
    free(c->sec); free(c->row); free(c->z); free(c->out[0]); free(c->out[1]);
}

Road *crg_read(LineReader *lr, int has_v, const double v[2], char *err, size_t errlen)
{
    Crg c;
    memset(&c, 0, sizeof c);
    c.path = lr->path;
    c.err = err;
    c.errlen = errlen;
    c.bin = 1;
    c.dbl = 0; c.text = 0; c.longfmt = 0;        /* KRBI when no #: line says otherwise */
    int section = S_NONE, rc = 0, data = 0;
    char *line;
    long ln = 0;
    while (!data && (rc = lr_next(lr, &line, err, errlen)) == 1) {
        ln = lr->lineno;
        char *s = line;
        if (ln == 1 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB && (unsigned char)s[2] == 0xBF) s += 3;
        if (s[0] == '*') continue;               /* a comment line */
        if (s[0] == '$') {
            if (strncmp(s, "$$$$", 4) == 0) { data = 1; break; }
            char name[32];
            size_t L = strcspn(s, " \t!\r");
            snprintf(name, sizeof name, "%.*s", (int)(L < sizeof name ? L : sizeof name - 1), s);
            if (strcasecmp(name, "$") == 0) section = S_NONE;
            else if (strncasecmp(name, "$ROAD_CRG_FILE", 14) == 0) {
                fail_line(&c, ln, "$ROAD_CRG_FILE (data in another file) is not read by vrsh: load the file it names");
                goto fail;
            } else if (strncasecmp(name, "$ROAD_CRG_", 10) == 0) section = S_OTHER;   /* _MODS, _OPTS, _MPRO */
            else if (strncasecmp(name, "$ROAD_CRG", 9) == 0) section = S_ROAD;
            else if (strncasecmp(name, "$CT", 3) == 0) section = S_CT;
            else if (strncasecmp(name, "$KD_DEFINITION", 14) == 0) { section = S_KD; c.has_kd = 1; c.kd_line = ln; }
            else section = S_OTHER;
            continue;
        }
        if (section != S_ROAD && section != S_KD) continue;
        char *bang = strchr(s, '!');
        if (bang) *bang = 0;
        s = trim(s);
        if (!*s) continue;
        if ((section == S_ROAD ? road_key(&c, ln, s) : kd_line(&c, ln, s)) != 0) goto fail;
    }
    if (!data) {
        if (rc >= 0) fail_line(&c, ln < 1 ? 1 : ln, "no data block (the $$$$ line that starts it is missing)");
        goto fail;
    }
    if (prepare(&c, ln, has_v, v) != 0) goto fail;
    c.bin = !c.text;
    if ((c.text ? read_text(&c, lr) : read_binary(&c, lr)) != 0) goto fail;
    long long end_at = c.bin ? lr->off : lr->lineno;
    if (c.have) {                                /* kernel formats end with NaN padding */
        for (int k = 0; k < c.have; k++)
            if (!isnan(c.row[k])) {
                fail_at(&c, end_at, "the data block ends inside a row (%d of %d values)", c.have, c.nch);
                goto fail;
            }
    }
    size_t rows = c.n;
    if (c.has_endu) {
        double want = floor((c.endu - c.startu) / c.inc + 0.5) + 1;
        /* the header may count all-NaN rows at the end, which are dropped */
        if (!((double)rows <= want && want <= (double)c.rows_read)) {
            fail_at(&c, end_at, "the data block has %zu rows, the header says %.0f (REFERENCE_LINE_START_U .. END_U every INCREMENT)",
                    rows, want);
            goto fail;
        }
    }
    if (rows < 2) {
        fail_at(&c, end_at, "%zu row%s of data: a road needs at least 2", rows, rows == 1 ? "" : "s");
        goto fail;
    }
    double *l = c.out[0], *r = c.out[1];
    c.out[0] = c.out[1] = NULL;
    Road *road = road_adopt(rows, c.inc, l, r, err, errlen);
    if (!road) {
        char m[200];
        snprintf(m, sizeof m, "%s", err);
        snprintf(err, errlen, "%s: %s", c.path, m);
    } else {
        road->v[0] = c.vt[0];
        road->v[1] = c.vt[1];
    }
    crg_free(&c);
    return road;
fail:
    crg_free(&c);
    return NULL;
}

/* ---- writer ------------------------------------------------------------ */

static int put_be(FILE *f, double v, int dbl)
{
    unsigned char b[8];
    if (dbl) {
        uint64_t u;
        memcpy(&u, &v, sizeof u);
        for (int i = 7; i >= 0; i--) { b[i] = (unsigned char)(u & 0xff); u >>= 8; }
        return fwrite(b, 1, 8, f) == 8 ? 0 : -1;
    }
    float x = (float)v;
    uint32_t u;
    memcpy(&u, &x, sizeof u);
    for (int i = 3; i >= 0; i--) { b[i] = (unsigned char)(u & 0xff); u >>= 8; }
    return fwrite(b, 1, 4, f) == 4 ? 0 : -1;
}

/* v in a field of w characters with as many decimals as fit (at most w - 3:
 * " 0.0111111" in 10); fields of negative numbers touch the one before */
static int put_field(FILE *f, double v, int w)
{
    char b[64];
    for (int d = w - 3; d >= 0; d--) {
        int n = snprintf(b, sizeof b, "%.*f", d, v);
        if (n <= w) return fprintf(f, "%*s", w, b) < 0 ? -1 : 0;
    }
    return fprintf(f, "%*.*e", w, w - 8, v) < 0 ? -1 : 0;
}

/* the shortest %g form that reads back as v */
static const char *exact(char *b, size_t len, double v)
{
    for (int p = 15; p <= 17; p++) {
        snprintf(b, len, "%.*g", p, v);
        if (strtod(b, NULL) == v) break;
    }
    return b;
}

int crg_write(FILE *f, const Road *r, int kind)
{
    char b1[32], b2[32];
    static const char *const fmt[4] = { "KRBI", "KDBI", "LRFI", "LDFI" };
    double vl = r->v[0], vr = r->v[1];
    if (!(vl > vr) || !isfinite(vl) || !isfinite(vr)) { vl = CRG_DEFAULT_V; vr = -CRG_DEFAULT_V; }
    char origin[64];
    snprintf(origin, sizeof origin, "%.60s", r->origin[0] ? r->origin : "vrsh");
    for (char *p = origin; *p; p++) if ((unsigned char)*p < 32 || (unsigned char)*p > 126) *p = '_';
    int bad = 0;
    bad |= fprintf(f, "$CT\nvrsh road profile: the left and right tracks of a road as two long\n"
                      "sections along a straight, level reference line (heights in m).\n"
                      "origin: %s\n$\n", origin) < 0;
    bad |= fprintf(f, "$ROAD_CRG\nREFERENCE_LINE_START_U   = 0\nREFERENCE_LINE_END_U     = %s\n"
                      "REFERENCE_LINE_INCREMENT = %s\n$\n", exact(b1, sizeof b1, road_length(r)), exact(b2, sizeof b2, r->dx)) < 0;
    bad |= fprintf(f, "$KD_DEFINITION\n#:%s\nD:long section at v = %s,m\n", fmt[kind], exact(b1, sizeof b1, vr)) < 0;
    bad |= fprintf(f, "D:long section at v = %s,m\n$\n", exact(b2, sizeof b2, vl)) < 0;
    for (int k = 0; k < 72; k++) bad |= fputc('$', f) == EOF;   /* the separator */
    bad |= fputc('\n', f) == EOF;
    int dbl = kind == CRG_KDBI || kind == CRG_LDFI;
    if (kind == CRG_KRBI || kind == CRG_KDBI) {
        for (size_t i = 0; i < r->n && !bad; i++)
            bad |= put_be(f, r->h[1][i], dbl) | put_be(f, r->h[0][i], dbl);
        size_t per = dbl ? 10 : 20;
        for (size_t k = (2 * r->n) % per; k && k < per && !bad; k++) bad |= put_be(f, NAN, dbl);   /* NaN to 80 bytes */
    } else {
        int w = dbl ? 20 : 10;
        for (size_t i = 0; i < r->n && !bad; i++)
            bad |= put_field(f, r->h[1][i], w) | put_field(f, r->h[0][i], w) | (fputc('\n', f) == EOF);
    }
    return bad ? -1 : 0;
}
