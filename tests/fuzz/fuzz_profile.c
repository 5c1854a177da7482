/* fuzz_profile.c — fuzz target for the road profile readers (src/profile_io.c).
 *
 * The input is the whole file: it is written to a private temp file and read
 * with profile_load() (CSV, ERD or OpenCRG, chosen by the reader from the
 * content, exactly as road.load does), once with the default options and
 * once with a set of options picked by the input's size (missing-value
 * code, reverse, dx and decimal commas, columns and separator, channels,
 * CRG offsets).  Besides "no crash, no sanitizer report" the target checks
 * what a user relies on:
 *   - a rejected file gives a message that starts with the path and a line
 *     ("PATH:LINE: ...") or a byte offset ("PATH: byte N: ..."), never an
 *     empty or unterminated one;
 *   - an accepted file gives a usable road: n >= 2, finite dx > 0, finite
 *     heights with h[s][0] = 0, finite spline coefficients, finite values and
 *     slopes from road_eval, and at most MAX_GROWTH samples per input byte
 *     (a tiny file must not turn into gigabytes by resampling);
 *   - saving it as CSV, as ERD and as CRG of doubles (KDBI) and loading
 *     again gives the same heights bit for bit (the writers print %.17g or
 *     the bytes) and the same spacing; as CRG of floats (KRBI) each height
 *     rounded to the nearest float.
 * Built two ways (see the Makefile): with clang -fsanitize=fuzzer for `make
 * fuzz`, and with tests/fuzz/regress.c as a plain program that feeds every
 * corpus file to LLVMFuzzerTestOneInput and prints PASS/FAIL (make check). */
#include "profile_io.h"
#include "road.h"
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Oracle failures: the regression driver collects the message, the fuzzer
 * aborts so that libFuzzer saves the input. */
int fuzz_collect;            /* set by the regression driver */
char fuzz_why[512];

static int bad(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(fuzz_why, sizeof fuzz_why, fmt, ap);
    va_end(ap);
    if (!fuzz_collect) {
        fprintf(stderr, "fuzz_profile: %s\n", fuzz_why);
        abort();
    }
    return 0;
}

/* Resampling may refine the grid, but not without bound: 1e5 samples per
 * byte of input (plus a constant) is generous for any sane profile. */
#define MAX_GROWTH 100000.0

static char dir[256], in_path[300], out_path[300];

static void cleanup(void)
{
    unlink(in_path); unlink(out_path); rmdir(dir);
}

static void setup(void)
{
    if (dir[0]) return;
    const char *t = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/vrsh-fuzz-XXXXXX", t && *t ? t : "/tmp");
    if (!mkdtemp(dir)) { perror("fuzz_profile: mkdtemp"); exit(2); }
    snprintf(in_path, sizeof in_path, "%s/in", dir);
    snprintf(out_path, sizeof out_path, "%s/out", dir);
    atexit(cleanup);
}

static int write_file(const char *path, const uint8_t *data, size_t size)
{
    FILE *f = fopen(path, "wb");
    if (!f) return -1;
    size_t w = size ? fwrite(data, 1, size, f) : 0;
    return (fclose(f) != 0 || w != size) ? -1 : 0;
}

/* "PATH:" then a line number or, for messages about the whole file, a space */
static int check_message(const char *path, const char *err, size_t errlen)
{
    if (memchr(err, 0, errlen) == NULL) return bad("error message not terminated");
    size_t L = strlen(path);
    if (strncmp(err, path, L) != 0 || err[L] != ':')
        return bad("error message does not start with the path: '%s'", err);
    const char *p = err + L + 1;
    if (*p >= '0' && *p <= '9') {
        while (*p >= '0' && *p <= '9') p++;
        if (p[0] != ':' || p[1] != ' ') return bad("malformed PATH:LINE: prefix: '%s'", err);
        p += 2;
    } else if (strncmp(p, " byte ", 6) == 0) {   /* binary CRG data: PATH: byte N: */
        p += 6;
        if (!(*p >= '0' && *p <= '9')) return bad("malformed PATH: byte N: prefix: '%s'", err);
        while (*p >= '0' && *p <= '9') p++;
        if (p[0] != ':' || p[1] != ' ') return bad("malformed PATH: byte N: prefix: '%s'", err);
        p += 2;
    } else if (*p == ' ') p++;
    else return bad("malformed message: '%s'", err);
    if (!*p) return bad("empty error text: '%s'", err);
    return 1;
}

static int check_road(const Road *r, size_t insize)
{
    if (r->n < 2) return bad("accepted a road with %zu samples", r->n);
    if (!(r->dx > 0.0) || !isfinite(r->dx) || !isfinite(r->inv_dx))
        return bad("accepted a road with dx = %g (1/dx = %g)", r->dx, r->inv_dx);
    if ((double)r->n > MAX_GROWTH * (double)insize + 1e6)
        return bad("a %zu-byte file gave %zu samples", insize, r->n);
    for (int s = 0; s < 2; s++) {
        if (r->h[s][0] != 0.0) return bad("track %d does not start at 0 (%g)", s, r->h[s][0]);
        for (size_t i = 0; i < r->n; i++) {
            if (!isfinite(r->h[s][i])) return bad("track %d sample %zu is %g", s, i, r->h[s][i]);
            if (!isfinite(r->m[s][i])) return bad("track %d spline coefficient %zu is %g (dx %g)", s, i, r->m[s][i], r->dx);
        }
    }
    double len = road_length(r);
    for (int k = 0; k <= 64; k++) {
        double x = len * k / 64.0 + (k & 1 ? 0.37 * r->dx : 0.0), h, dh;
        for (int s = 0; s < 2; s++) {
            road_eval(r, s, x, &h, &dh);
            if (!isfinite(h) || !isfinite(dh)) return bad("road_eval(track %d, x=%g) = %g, slope %g", s, x, h, dh);
        }
    }
    return 1;
}

static int round_trip(const Road *r, int format)
{
    static const char *const names[] = { "CSV", "ERD", "CRG KRBI", "CRG KDBI", "CRG LRFI", "CRG LDFI" };
    char err[512];
    if (profile_save(r, out_path, format, err, sizeof err) != 0)
        return bad("saving an accepted road failed: %s", err);
    ProfileOpts o = { 0 };
    if (format == PROFILE_CSV || format == PROFILE_ERD) {   /* steps the first load allowed */
        o.max_step = HUGE_VAL;
        o.given = PO_MAXSTEP;
    }
    Road *q = profile_load(out_path, &o, err, sizeof err);
    const char *what = names[format];
    if (!q) return bad("reloading the saved %s failed: %s", what, err);
    int ok = 1;
    if (q->n != r->n) ok = bad("%s round trip: %zu samples, was %zu", what, q->n, r->n);
    else if (fabs(q->dx - r->dx) > 1e-12 * r->dx) ok = bad("%s round trip: dx %.17g, was %.17g", what, q->dx, r->dx);
    else
        for (int s = 0; s < 2 && ok; s++)
            for (size_t i = 0; i < r->n && ok; i++) {
                double want = format == PROFILE_CRG_KRBI ? (double)(float)r->h[s][i] : r->h[s][i];
                if (q->h[s][i] != want)
                    ok = bad("%s round trip: track %d sample %zu is %.17g, want %.17g", what, s, i, q->h[s][i], want);
            }
    road_free(q);
    return ok;
}

/* a second set of options, picked by the input's size */
static void variant(ProfileOpts *o, size_t size)
{
    memset(o, 0, sizeof *o);
    switch (size % 6) {
    case 0: o->missing = -9999; o->max_step = HUGE_VAL; o->given = PO_MISSING | PO_MAXSTEP; break;
    case 1: o->reverse = 1; o->hscale = 0.001; o->hunit = "mm"; o->given = PO_REVERSE | PO_UNITS; break;
    case 2: o->dx = 0.1; o->decimal = ','; o->given = PO_DX | PO_DECIMAL; break;
    case 3: o->col[0] = 1; o->col[1] = 2; o->col[2] = 4; o->sep = ';'; o->given = PO_COLUMNS | PO_SEP; break;
    case 4: o->chan[0] = 1; o->chan[1] = 3; o->xscale = 0.3048; o->xunit = "ft"; o->given = PO_CHANNELS | PO_XUNITS; break;
    default: o->v[0] = 0.5; o->v[1] = -0.5; o->given = PO_V; break;
    }
}

static void one_load(const ProfileOpts *o, size_t size)
{
    char err[512];
    memset(err, 'X', sizeof err);              /* an unterminated message shows */
    Road *r = profile_load(in_path, o, err, sizeof err);
    if (!r) { check_message(in_path, err, sizeof err); return; }
    /* round trips of big roads (a few bytes resampled to 10^5 samples) are
     * slow under the sanitizers: CRG only up to 20000 samples */
    if (check_road(r, size) && r->n <= 200000) {
        if (round_trip(r, PROFILE_CSV) && round_trip(r, PROFILE_ERD) && r->n <= 20000 && round_trip(r, PROFILE_CRG_KDBI))
            round_trip(r, PROFILE_CRG_KRBI);
    }
    road_free(r);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    setup();
    fuzz_why[0] = 0;
    if (write_file(in_path, data, size) != 0) { perror("fuzz_profile: write"); exit(2); }
    ProfileOpts o = { 0 };
    one_load(&o, size);
    if (!fuzz_why[0]) {
        variant(&o, size);
        one_load(&o, size);
    }
    return 0;
}
