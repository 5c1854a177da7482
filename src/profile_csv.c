/* profile_csv.c — delimited text profiles (CSV and the like): the separator
 * (',' ';' tab blanks) and decimal commas found or given, a header (and a
 * row of units under it) read for column names and units, the columns
 * chosen by number or name, rows without x spaced by dx. */
#include "profile_priv.h"
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define MAXCELLS 1024

static const char *const role[3] = { "x", "left", "right" };

/* the separator of a line when none is given: ';' or a tab if there is
 * one, blanks when two numbers stand side by side ("0,125 1,37"), else ','
 * if there is one (unless commas are decimal), else blanks */
static char guess_sep(const char *s, int comma_decimal)
{
    if (strchr(s, ';')) return ';';
    if (strchr(s, '\t')) return '\t';
    for (const char *p = s; *p; p++)
        if (isdigit((unsigned char)p[0]) && p[1] == ' ') {
            const char *q = p + 1;
            while (*q == ' ') q++;
            if (isdigit((unsigned char)*q) || *q == '-' || *q == '+' || *q == '.') return ' ';
        }
    if (!comma_decimal && strchr(s, ',')) return ',';
    return ' ';
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t') s++;
    size_t L = strlen(s);
    while (L > 0 && (s[L - 1] == ' ' || s[L - 1] == '\t')) s[--L] = 0;
    return s;
}

/* split s in place into at most max cells (trimmed); ' ' splits at runs of
 * blanks and tabs; returns the count or -1 when there are more than max */
static int split(char *s, char sep, char **cell, int max)
{
    int k = 0;
    if (sep == ' ') {
        for (;;) {
            while (*s == ' ' || *s == '\t') s++;
            if (!*s) return k;
            if (k == max) return -1;
            cell[k++] = s;
            while (*s && *s != ' ' && *s != '\t') s++;
            if (*s) *s++ = 0;
        }
    }
    for (;;) {
        if (k == max) return -1;
        char *e = strchr(s, sep);
        if (e) *e = 0;
        cell[k++] = trim(s);
        if (!e) return k;
        s = e + 1;
    }
}

/* "0,125", "-1,5e-3": a number with one decimal comma */
static int comma_number(const char *c)
{
    const char *p = c;
    if (*p == '-' || *p == '+') p++;
    int digits = 0;
    while (isdigit((unsigned char)*p)) { p++; digits++; }
    if (*p != ',') return 0;
    p++;
    int frac = 0;
    while (isdigit((unsigned char)*p)) { p++; frac++; }
    if (!frac) return 0;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '-' || *p == '+') p++;
        if (!isdigit((unsigned char)*p)) return 0;
        while (isdigit((unsigned char)*p)) p++;
    }
    return *p == 0 && digits + frac > 0;
}

/* the finite number in cell c (decimal dec); 0, -1 not a finite number,
 * -2 empty */
static int cell_number(const char *c, char dec, double *v)
{
    char buf[64];
    if (!*c) return -2;
    if (dec == ',') {
        size_t L = strlen(c);
        if (L >= sizeof buf) return -1;
        memcpy(buf, c, L + 1);
        char *k = strchr(buf, ',');
        if (k) { *k = '.'; if (strchr(k + 1, ',')) return -1; }
        c = buf;
    }
    char *end;
    double x = profile_strtod(c, &end);
    if (end == c || *end || !isfinite(x)) return -1;
    *v = x;
    return 0;
}

static int looks_number(const char *c)
{
    double v;
    return cell_number(c, '.', &v) == 0 || comma_number(c);
}

typedef struct Csv {
    const char *path;
    const ProfileOpts *o;
    char **hdr;             /* header cells (copies), NULL when none */
    int nhdr;
    long hdr_line;
    double hunit[MAXCELLS]; /* from a row of units under the header, 0 none */
    int has_units_row;
    char sep, dec;          /* sep resolved at the first data line, dec (0: not yet) at the first that shows it */
    int trailing;           /* every data line ends with a separator */
    int ncols, col[3];      /* 0-based; col[0] < 0: no x column */
    double xs;
    long rows;
    Sink sink;
} Csv;

static void free_header(Csv *c)
{
    for (int i = 0; i < c->nhdr; i++) free(c->hdr[i]);
    free(c->hdr);
    c->hdr = NULL;
    c->nhdr = 0;
}

/* keep the header's cells; with blanks as separator "Distance (m)" came
 * apart and is joined again */
static int keep_header(Csv *c, char **cell, int k)
{
    c->hdr = calloc((size_t)k + 1, sizeof *c->hdr);
    if (!c->hdr) return -1;
    for (int i = 0; i < k; i++) {
        if (c->nhdr > 0 && strchr("([{", cell[i][0])) {
            char *prev = c->hdr[c->nhdr - 1];
            size_t a = strlen(prev), b = strlen(cell[i]);
            char *j = realloc(prev, a + b + 2);
            if (!j) return -1;
            j[a] = ' ';
            memcpy(j + a + 1, cell[i], b + 1);
            c->hdr[c->nhdr - 1] = j;
            continue;
        }
        c->hdr[c->nhdr] = strdup(cell[i]);
        if (!c->hdr[c->nhdr]) return -1;
        c->nhdr++;
    }
    return 0;
}

/* a row of units under the header: every cell a unit or empty */
static int units_row(Csv *c, char **cell, int k)
{
    int any = 0;
    for (int i = 0; i < k; i++) {
        double m = 0;
        if (cell[i][0] && !(m = profile_unit(cell[i]))) return 0;
        any |= m > 0;
    }
    if (!any) return 0;
    for (int i = 0; i < k && i < MAXCELLS; i++) c->hunit[i] = cell[i][0] ? profile_unit(cell[i]) : 0.0;
    c->has_units_row = 1;
    return 1;
}

/* compare a header cell with a name asked for: the whole cell or the part
 * before its unit, any case */
static int name_matches(const char *cell, const char *want)
{
    if (strcasecmp(cell, want) == 0) return 1;
    size_t L = strcspn(cell, "([{");
    while (L > 0 && cell[L - 1] == ' ') L--;
    return strlen(want) == L && strncasecmp(cell, want, L) == 0;
}

/* which columns are x, left and right, from the options or the count */
static int map_columns(Csv *c, long ln, char *err, size_t errlen)
{
    const ProfileOpts *o = c->o;
    int k = c->ncols, has_dx = (o->given & PO_DX) != 0;
    c->col[0] = c->col[1] = c->col[2] = -1;
    if (o->given & PO_COLUMNS) {
        for (int r = 0; r < 3; r++) {
            if (o->col[r] > 0) c->col[r] = o->col[r] - 1;
            else if (o->colname[r]) {
                if (!c->hdr) {
                    snprintf(err, errlen, "%s:%ld: columns.%s = '%s' names a column, but the file has no header line",
                             c->path, ln, role[r], o->colname[r]);
                    return -1;
                }
                for (int i = 0; i < c->nhdr && c->col[r] < 0; i++)
                    if (name_matches(c->hdr[i], o->colname[r])) c->col[r] = i;
                if (c->col[r] < 0) {
                    char list[200] = "";
                    for (int i = 0; i < c->nhdr && strlen(list) < 150; i++)
                        snprintf(list + strlen(list), sizeof list - strlen(list), "%s'%s'", i ? ", " : "", c->hdr[i]);
                    snprintf(err, errlen, "%s:%ld: no column named '%s' (columns.%s) in the header (%s)",
                             c->path, c->hdr_line, o->colname[r], role[r], list);
                    return -1;
                }
            }
            if (c->col[r] >= k) {
                snprintf(err, errlen, "%s:%ld: columns.%s = %d, but the first data line has %d column%s",
                         c->path, ln, role[r], c->col[r] + 1, k, k == 1 ? "" : "s");
                return -1;
            }
        }
        if (c->col[0] < 0 && !has_dx) {
            snprintf(err, errlen, "%s:%ld: columns gives no x column: give columns.x, or dx = for a file without x", c->path, ln);
            return -1;
        }
        return 0;
    }
    if (has_dx) {
        if (k == 1) { c->col[1] = c->col[2] = 0; return 0; }
        if (k == 2) { c->col[1] = 0; c->col[2] = 1; return 0; }
        snprintf(err, errlen, "%s:%ld: %d columns without x (dx = given): say which are the tracks with columns = {left = 1, right = 2}",
                 c->path, ln, k);
        return -1;
    }
    if (k == 2) { c->col[0] = 0; c->col[1] = c->col[2] = 1; return 0; }
    if (k == 3) { c->col[0] = 0; c->col[1] = 1; c->col[2] = 2; return 0; }
    if (k == 1)
        snprintf(err, errlen, "%s:%ld: expected 2 columns (x,h) or 3 (x,left,right), got 1 (heights alone need dx =, the spacing)", c->path, ln);
    else
        snprintf(err, errlen, "%s:%ld: expected 2 columns (x,h) or 3 (x,left,right), got more than 3 (%d): "
                 "say which are x and the tracks with columns = {x = 1, left = 2, right = %d}", c->path, ln, k, k);
    return -1;
}

/* metres per unit of column role r: the option, else the header; an
 * unreadable or contradicting header unit is an error */
static int column_scale(Csv *c, int r, double *scale, char *err, size_t errlen)
{
    const ProfileOpts *o = c->o;
    int isx = r == 0;
    double opt = isx ? ((o->given & PO_XUNITS) ? o->xscale : 0) : ((o->given & PO_UNITS) ? o->hscale : 0);
    const char *optname = isx ? "xunits" : "units", *optval = isx ? o->xunit : o->hunit;
    int i = c->col[r];
    double hm = 0;
    int st = 0;
    char unit[64] = "";
    if (c->hdr && i >= 0 && i < c->nhdr) st = profile_header_unit(c->hdr[i], &hm, unit, sizeof unit);
    if (c->has_units_row && i >= 0 && i < MAXCELLS && c->hunit[i] > 0) {
        if (st == 1 && hm != c->hunit[i]) {
            snprintf(err, errlen, "%s:%ld: column %d ('%s') and the row of units under the header give different units",
                     c->path, c->hdr_line, i + 1, c->hdr[i]);
            return -1;
        }
        hm = c->hunit[i]; st = 1;
    }
    if (st == 1 && opt > 0 && hm != opt) {
        snprintf(err, errlen, "%s:%ld: column %d ('%s') is in %s by its header, but option %s = '%s' says otherwise",
                 c->path, c->hdr_line, i + 1, c->hdr[i], unit[0] ? unit : "the unit of the units row", optname, optval ? optval : "?");
        return -1;
    }
    if (st == -1 && opt == 0) {
        snprintf(err, errlen, "%s:%ld: cannot read the unit '%s' of column %d ('%s'): give %s = 'm', 'cm', 'mm', 'in' or 'ft'",
                 c->path, c->hdr_line, unit, i + 1, c->hdr[i], optname);
        return -1;
    }
    *scale = opt > 0 ? opt : st == 1 ? hm : 1.0;
    return 0;
}

/* the first data line: separator, decimal mark, columns, units */
static int first_row(Csv *c, char **cell, int k, long ln, char *err, size_t errlen)
{
    const ProfileOpts *o = c->o;
    if (!(o->given & PO_DECIMAL) && c->sep == ',') c->dec = '.';
    c->ncols = k;
    if (!(o->given & PO_COLUMNS))          /* every cell is used: none may be empty */
        for (int i = 0; i < k; i++)
            if (!cell[i][0]) { snprintf(err, errlen, "%s:%ld: empty cell in column %d", c->path, ln, i + 1); return -1; }
    if (map_columns(c, ln, err, errlen) != 0) return -1;
    double hs[2];
    if (c->col[0] >= 0) { if (column_scale(c, 0, &c->xs, err, errlen) != 0) return -1; }
    else c->xs = (o->given & PO_XUNITS) ? o->xscale : 1.0;
    if (column_scale(c, 1, &hs[0], err, errlen) != 0 || column_scale(c, 2, &hs[1], err, errlen) != 0) return -1;
    sink_init(&c->sink, c->path, o, hs[0], hs[1], c->col[1] == c->col[2]);
    if (c->col[0] < 0) c->sink.dx = o->dx * c->xs;
    return 0;
}

static int bad_cell(Csv *c, long ln, int i, const char *cell, int rc, const char *line_had_semicolon, char *err, size_t errlen)
{
    if (rc == -2) { snprintf(err, errlen, "%s:%ld: empty cell in column %d", c->path, ln, i + 1); return -1; }
    const char *hint = "";
    if (strchr(cell, ';') || (line_had_semicolon && c->sep != ';')) hint = " (a ';'-separated file? give sep = ';')";
    else if (c->dec != ',' && comma_number(cell)) hint = " (a decimal comma? give decimal = ',')";
    snprintf(err, errlen, "%s:%ld: column %d is not a finite number ('%.40s')%s", c->path, ln, i + 1, cell, hint);
    return -1;
}

Road *profile_read_csv(LineReader *lr, const ProfileOpts *o, char *err, size_t errlen)
{
    Csv c;
    memset(&c, 0, sizeof c);
    c.path = lr->path;
    c.o = o;
    c.sep = (o->given & PO_SEP) ? o->sep : 0;
    c.dec = (o->given & PO_DECIMAL) ? o->decimal : 0;
    char *line, *cell[MAXCELLS];
    long ln = 0;
    int rc, started = 0, header_done = 0, expect_units = 0;
    while ((rc = lr_next(lr, &line, err, errlen)) == 1) {
        ln = lr->lineno;
        char *s = profile_clean_line(line, ln);
        if (!*s) continue;
        char sep = c.sep ? c.sep : guess_sep(s, c.dec == ',');
        const char *semi = strchr(s, ';');
        int k = split(s, sep, cell, MAXCELLS);
        if (k < 0) { snprintf(err, errlen, "%s:%ld: more than %d columns", c.path, ln, MAXCELLS); goto fail; }
        /* a separator ending every line ("1,2,3,", as exporters write) adds
         * no column: decided by the header and the first data line */
        int trailing = k > 1 && !cell[k - 1][0] && sep != ' ';
        if (started ? c.trailing : trailing) k -= trailing;
        if (!started) {
            if (!header_done && !looks_number(cell[0])) {      /* the header: names (and units) */
                header_done = 1;
                c.hdr_line = ln;
                if (keep_header(&c, cell, k) != 0) { snprintf(err, errlen, "%s:%ld: out of memory", c.path, ln); goto fail; }
                expect_units = 1;
                continue;
            }
            if (expect_units) {                                  /* a row of units under it? */
                expect_units = 0;
                if (!looks_number(cell[0]) && units_row(&c, cell, k)) continue;
            }
            started = 1;
            c.sep = sep;
            c.trailing = trailing;
            if (first_row(&c, cell, k, ln, err, errlen) != 0) goto fail;
        } else if (k != c.ncols) {
            snprintf(err, errlen, "%s:%ld: expected %d columns like the first data line, got %d%s", c.path, ln, c.ncols, k,
                     semi && c.sep != ';' ? " (a ';'-separated file? give sep = ';')" : "");
            goto fail;
        }
        if (!c.dec) {        /* the decimal mark, from the first cell that shows one */
            for (int i = 0; i < k && !c.dec; i++)
                c.dec = comma_number(cell[i]) ? ',' : strchr(cell[i], '.') && looks_number(cell[i]) ? '.' : 0;
        }
        double v[3] = { 0, 0, 0 };
        for (int r = 0; r < 3; r++) {
            int i = c.col[r];
            if (i < 0) continue;
            int st = cell_number(cell[i], c.dec, &v[r]);
            if (st != 0) { bad_cell(&c, ln, i, cell[i], st, semi, err, errlen); goto fail; }
        }
        /* with every column in use (no columns = ...), every cell is checked */
        if (!(o->given & PO_COLUMNS))
            for (int i = 0; i < k; i++) {
                double w;
                int st = cell_number(cell[i], c.dec, &w);
                if (st != 0) { bad_cell(&c, ln, i, cell[i], st, semi, err, errlen); goto fail; }
            }
        double x = c.col[0] >= 0 ? v[0] * c.xs : (double)c.rows * o->dx * c.xs;
        if (c.col[0] >= 0 && !isfinite(x)) { snprintf(err, errlen, "%s:%ld: x is out of range", c.path, ln); goto fail; }
        if (sink_push(&c.sink, ln, x, v[1], v[2], err, errlen) != 0) goto fail;
        c.rows++;
    }
    if (rc < 0) goto fail;
    free_header(&c);
    if (!started) sink_init(&c.sink, c.path, o, 1.0, 1.0, 1);
    return sink_finish(&c.sink, ln, err, errlen);
fail:
    free_header(&c);
    sink_free(&c.sink);
    return NULL;
}
