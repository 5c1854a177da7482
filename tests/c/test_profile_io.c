/* test_profile_io.c — CSV and ERD profiles: exact round trips, the accepted
 * variants (header, comments, CRLF, BOM, units, non-uniform x) and a
 * "file:line: what" message for every malformed input. */
#include "ctest.h"
#include "profile_io.h"
#include "iso8608.h"
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

static char dir[64];

static const char *path_of(const char *name)
{
    static char p[128];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return p;
}

static const char *write_file(const char *name, const char *text)
{
    const char *p = path_of(name);
    FILE *f = fopen(p, "wb");
    fputs(text, f);
    fclose(f);
    return p;
}

static Road *load(const char *p, char *err, size_t len)
{
    ProfileOpts o = { 0 };
    return profile_load(p, &o, err, len);
}

TEST(round_trip_csv_and_erd)
{
    IsoSpec s; iso8608_defaults(&s);
    s.length = 200; s.seed = 9;
    char err[300];
    Road *r = iso8608_generate(&s, err, sizeof err);
    const char *names[2] = { "rt.csv", "rt.erd" };
    for (int f = 0; f < 2; f++) {
        const char *p = path_of(names[f]);
        CHECK(profile_save(r, p, f == 0 ? PROFILE_CSV : PROFILE_ERD, err, sizeof err) == 0, "%s", err);
        Road *q = load(p, err, sizeof err);
        CHECK(q, "%s", err);
        if (!q) continue;
        CHECK(q->n == r->n, "%s: n %zu vs %zu", names[f], q->n, r->n);
        CHECK(fabs(q->dx - r->dx) <= 1e-15 * r->dx, "%s: dx %.17g vs %.17g", names[f], q->dx, r->dx);
        CHECK(memcmp(q->h[0], r->h[0], r->n * sizeof(double)) == 0 &&
              memcmp(q->h[1], r->h[1], r->n * sizeof(double)) == 0, "%s: heights not bit-exact", names[f]);
        road_free(q);
    }
    /* no temp files left behind, and saving over a file replaces it */
    CHECK(profile_save(r, path_of("rt.csv"), PROFILE_CSV, err, sizeof err) == 0, "%s", err);
    char cmd[160];
    snprintf(cmd, sizeof cmd, "ls %s | grep -c tmp > /dev/null", dir);
    CHECK(system(cmd) != 0, "temp file left in %s", dir);
    CHECK(profile_save(r, "/nonexistent/dir/x.csv", PROFILE_CSV, err, sizeof err) != 0 && strstr(err, "/nonexistent/dir/x.csv"),
          "unwritable: %s", err);
    road_free(r);
}

TEST(accepted_variants)
{
    char err[300];
    /* BOM, CRLF, header, comments, blank lines, spaces; x,h form */
    const char *p = write_file("v1.csv", "\xEF\xBB\xBFx,h\r\n# a comment\r\n\r\n0, 1.0\r\n 0.5 ,1.25 # trailing\r\n1.0,1.5\r\n");
    Road *r = load(p, err, sizeof err);
    CHECK(r, "%s", err);
    if (r) {
        CHECK(r->n == 3 && r->dx == 0.5, "n %zu dx %g", r->n, r->dx);
        CHECK(r->h[0][1] == 0.25 && r->h[1][2] == 0.5, "shifted to h(0) = 0: %g %g", r->h[0][1], r->h[1][2]);
        road_free(r);
    }
    /* millimetres */
    p = write_file("v2.csv", "0 0 0\n0.25 1 -2\n0.5 3 4\n");
    ProfileOpts o = { 0 }; o.hscale = 0.001; o.given = PO_UNITS;
    r = profile_load(p, &o, err, sizeof err);
    CHECK(r && fabs(r->h[1][1] + 0.002) < 1e-18 && fabs(r->h[0][2] - 0.003) < 1e-18, "mm: %s", r ? "" : err);
    road_free(r);
    /* non-uniform x: median spacing, linear interpolation, starts at x = 0 */
    p = write_file("v3.csv", "10,0,0\n10.1,0.01,0.01\n10.2,0.02,0.02\n10.35,0.035,0.035\n10.4,0.04,0.04\n10.5,0.05,0.05\n");
    r = load(p, err, sizeof err);
    CHECK(r, "%s", err);
    if (r) {
        CHECK(fabs(r->dx - 0.1) < 1e-12 && r->n == 6, "dx %g n %zu", r->dx, r->n);
        NEAR(r->h[0][3], 0.03, 1e-9, 0);       /* x = 10.3 between 10.2 (0.02) and 10.35 (0.035) */
        road_free(r);
    }
    /* ERD, one channel in mm, several values per line */
    p = write_file("v4.erd", "ERDFILEV2.00\n1, 4, 1, 1, 1, 0.25, 0\nTITLE t\nUNITSNAM mm\nXUNITS m\nEND\n0 1\n2 3\n");
    r = load(p, err, sizeof err);
    CHECK(r && r->n == 4 && r->dx == 0.25 && fabs(r->h[1][3] - 0.003) < 1e-18, "erd 1 channel: %s", r ? "" : err);
    road_free(r);
}

TEST(malformed_inputs)
{
    static const struct { const char *name, *text, *want; } cases[] = {
        { "e1.csv", "", "e1.csv:1: no data (empty file)" },
        { "e2.csv", "x,left,right\n# only comments\n", "e2.csv:2: no data" },
        { "e3.csv", "0,1,2\n0.1,1\n", "e3.csv:2: expected 3 columns like the first data line, got 2" },
        { "e4.csv", "0,1,2\n0.1,abc,2\n", "e4.csv:2: column 2 is not a finite number ('abc')" },
        { "e5.csv", "0,1,2\n0.1,nan,2\n", "e5.csv:2: column 2 is not a finite number ('nan')" },
        { "e6.csv", "0,1,2\n0.1,1,2\n0.1,1,2\n", "e6.csv:3: x is not increasing (0.1 after 0.1): a duplicate station" },
        { "e7.csv", "0,1,2\n0.2,1,2\n0.1,1,2\n", "e7.csv:3: x is not increasing" },
        { "e8.csv", "0\n", "e8.csv:1: expected 2 columns (x,h) or 3 (x,left,right), got 1" },
        { "e9.csv", "0,1,2,3\n", "e9.csv:1: expected 2 columns (x,h) or 3 (x,left,right), got more than 3" },
        { "e10.csv", "0,1,,2\n", "e10.csv:1: empty cell in column 3" },
        { "e11.csv", "0,1\n", "e11.csv:1: only one sample" },
        { "e12.csv", "0,1\n1,2\nx,h\n", "e12.csv:3: column 1 is not a finite number ('x')" },
        { "e13.csv", "0,1\n1,inf\n", "e13.csv:2: column 2 is not a finite number ('inf')" },
        { "e14.erd", "ERDFILEV2.00\n2, 3, 1, 1, 1, 0.25\nEND\n1 2\n3 4\n", "e14.erd:5: ERD line 2 announces 3 samples of 2 channels, the file has 2" },
        { "e15.erd", "ERDFILEV2.00\n2, 2, 1, 1, 1, 0.25\nEND\n1 2\n3 4\n5 6\n", "e15.erd:6: more samples than the 2 of line 2" },
        { "e16.erd", "ERDFILEV2.00\n2, 2, 1\nEND\n", "e16.erd:2: ERD line 2 needs at least 6 numeric fields" },
        { "e17.erd", "ERDFILEV2.00\n3, 2, 1, 1, 1, 0.25\nEND\n", "e17.erd:2: 3 channels" },
        { "e18.erd", "ERDFILEV2.00\n2, 2, 1, 1, 1, 0.25\nTITLE x\n1 2\n", "e18.erd:4: ERD header has no END line" },
        { "e19.erd", "ERDFILEV2.00\n2, 2, 1, 1, 1, 0.25\nEND\n1 2\n3 x4\n", "e19.erd:5: 'x4' is not a finite number" },
        { "e20.erd", "ERDFILEV2.00\n2, 2, 1, 1, 1, -1\nEND\n", "e20.erd:2: sample spacing (field 6) must be > 0" },
        { "e21.erd", "ERDFILEV2.00\n1, 2, 1, 1, 1, 0.1\nUNITSNAM furlong\nEND\n1 2\n", "e21.erd:3: unknown unit 'furlong' in UNITSNAM" },
        { "e22.erd", "ERDFILEV2.00\n", "e22.erd:1: ERD file ends after its first line" },
        { "e23.erd", "ERDFILEV2.00\n2, 2, 1, 1, 1, 0.25\nEND\n1 2\n3\n", "e23.erd:5: ERD line 2 announces 2 samples of 2 channels, the file has 1 and a partial sample" },
        { "e24.csv", "0,0\n1e4,2e4\n", "e24.csv:2: height out of range: the height is 20000 m from the first sample (at most 10000 m)" },
        { "e25.csv", "0,0\n1e-9,0\n2e-9,0\n", "e25.csv: sample spacing must be >= 1e-06 m" },
        { "e26.csv", "0,0\n1,0\n2,0\n1e7,0\n", "e26.csv: resampling 4 samples at the median spacing 1 m" },
    };
    char err[300];
    {   /* a NUL byte: text files only */
        const char *p = path_of("e27.csv");
        FILE *f = fopen(p, "wb");
        fwrite("0,0\n1,0\0\n2,0\n", 1, 13, f);
        fclose(f);
        Road *r = load(p, err, sizeof err);
        CHECK(!r && strstr(err, "e27.csv:2: NUL byte"), "NUL byte: %s", r ? "accepted" : err);
        road_free(r);
    }
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const char *p = write_file(cases[k].name, cases[k].text);
        Road *r = load(p, err, sizeof err);
        CHECK(r == NULL, "%s accepted", cases[k].name);
        road_free(r);
        const char *base = strrchr(err, '/');
        CHECK(base && strncmp(base + 1, cases[k].want, strlen(cases[k].want)) == 0,
              "%s: message '%s', want '%s...'", cases[k].name, err, cases[k].want);
    }
    Road *r = load(path_of("nosuch.csv"), err, sizeof err);
    CHECK(!r && strstr(err, "cannot open") && strstr(err, "nosuch.csv"), "missing file: %s", err);
}

TEST(number_parser_equals_strtod)
{
    /* random decimals of every shape the fast path handles or hands over:
     * the same double and the same end as strtod, bit for bit */
    static const char *fixed[] = { "0", "-0", "+5", "5.", ".5", "-.5", "0.000123", "123.000", "1e22", "1e23",
        "9e-22", "1e-23", "123456789012345", "1234567890123456", "0.1", "1.5e", "e5", ".", "-", "0x1p3",
        "inf", "nan", "1.2.3", "1e5.3", "00012.5e-3", "4.9e-324", "1.7976931348623157e308", "1e400", "" };
    char buf[64], *e1, *e2;
    for (size_t k = 0; k < sizeof fixed / sizeof fixed[0]; k++) {
        double a = strtod(fixed[k], &e1), b = profile_strtod(fixed[k], &e2);
        CHECK((memcmp(&a, &b, sizeof a) == 0 || (a != a && b != b)) && e1 == e2, "'%s': %.17g vs %.17g", fixed[k], a, b);
    }
    unsigned long long z = 88172645463325252ULL;
    int bad = 0;
    for (int k = 0; k < 300000 && !bad; k++) {
        z ^= z << 13; z ^= z >> 7; z ^= z << 17;
        int nd = 1 + (int)(z % 17), pt = (int)((z >> 8) % (nd + 2)), ex = (int)((z >> 16) % 60) - 30;
        char *p = buf;
        if ((z >> 24) & 1) *p++ = '-';
        unsigned long long w = z;
        for (int d = 0; d < nd; d++) {
            if (d == pt) *p++ = '.';
            *p++ = (char)('0' + (w >> 33) % 10);
            w = w * 6364136223846793005ULL + 1442695040888963407ULL;
        }
        if ((z >> 30) & 1) p += sprintf(p, "e%d", ex);
        *p = 0;
        double a = strtod(buf, &e1), b = profile_strtod(buf, &e2);
        if (memcmp(&a, &b, sizeof a) != 0 || e1 != e2) { bad = 1; CHECK(0, "'%s': %.17g vs %.17g", buf, a, b); }
    }
}

/* a text file of `pre`, then n copies of ch, then `post` */
static const char *write_long_line(const char *name, const char *pre, int ch, size_t n, const char *post)
{
    const char *p = path_of(name);
    FILE *f = fopen(p, "wb");
    fputs(pre, f);
    for (size_t i = 0; i < n; i++) putc(ch, f);
    fputs(post, f);
    fclose(f);
    return p;
}

static long max_rss_kb(void)
{
    struct rusage u;
    return getrusage(RUSAGE_SELF, &u) == 0 ? u.ru_maxrss : 0;
}

TEST(line_length_cap)
{
    /* lines are capped at 1 MiB: a line of 1048576 bytes is read, one byte
     * more is "FILE:LINE: line longer than 1048576 bytes" */
    const size_t cap = 1048576;
    char err[300];
    const char *p = write_long_line("cap_ok.csv", "0,0\n#", 'x', cap - 1, "\n1,0.25\n");
    Road *r = load(p, err, sizeof err);
    CHECK(r && r->n == 2 && r->h[0][1] == 0.25, "a comment line of exactly 1 MiB: %s", r ? "" : err);
    road_free(r);
    p = write_long_line("cap_ok_last.csv", "0,0\n1,0.25\n#", 'x', cap - 1, "");
    r = load(p, err, sizeof err);
    CHECK(r && r->n == 2, "a last line of exactly 1 MiB without newline: %s", r ? "" : err);
    road_free(r);
    static const struct { const char *name, *pre; int ch; size_t n; const char *post, *want; } cases[] = {
        { "cap1.csv", "0,0\n#", 'x', 1048576, "\n1,2\n", "cap1.csv:2: line longer than 1048576 bytes (not a profile?)" },
        { "cap2.csv", "x,h\n0,0\n1,", '7', 2 << 20, "\n", "cap2.csv:3: line longer than 1048576 bytes (not a profile?)" },
        { "cap3.csv", "", '1', 2 << 20, "", "cap3.csv:1: line longer than 1048576 bytes (not a profile?)" },
        { "cap4.erd", "ERDFILEV2.00\n1, 2, 1, 1, 1, 0.1\n", ' ', 2 << 20, "\nEND\n1 2\n", "cap4.erd:3: line longer than 1048576 bytes" },
        { "cap5.erd", "ERDFILEV2.00", ' ', 2 << 20, "\n1, 2, 1, 1, 1, 0.1\nEND\n1 2\n", "cap5.erd:1: line longer than 1048576 bytes" },
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        p = write_long_line(cases[k].name, cases[k].pre, cases[k].ch, cases[k].n, cases[k].post);
        r = load(p, err, sizeof err);
        CHECK(r == NULL, "%s accepted", cases[k].name);
        road_free(r);
        const char *base = strrchr(err, '/');
        CHECK(base && strncmp(base + 1, cases[k].want, strlen(cases[k].want)) == 0,
              "%s: message '%s', want '%s...'", cases[k].name, err, cases[k].want);
        remove(p);
    }
    /* a sparse 2 GB file of NUL bytes: the same error after 1 MiB, quickly
     * and in bounded memory (getline grew one 2 GB line) */
    p = path_of("sparse.csv");
    FILE *f = fopen(p, "wb");
    int ok = f && ftruncate(fileno(f), (off_t)2 << 30) == 0;
    if (f) fclose(f);
    CHECK(ok, "cannot make the sparse file %s", p);
    if (ok) {
        long rss0 = max_rss_kb();
        clock_t t0 = clock();
        r = load(p, err, sizeof err);
        double sec = (double)(clock() - t0) / CLOCKS_PER_SEC;
        long grew = max_rss_kb() - rss0;
        CHECK(!r && strstr(err, "sparse.csv:1: line longer than 1048576 bytes"), "sparse 2 GB file: %s", r ? "accepted" : err);
        road_free(r);
        CHECK(sec < 0.5, "sparse 2 GB file took %.2f s of CPU", sec);
        CHECK(grew < 16 * 1024, "sparse 2 GB file: peak memory grew by %ld KiB", grew);
    }
    remove(p);
}

TEST(large_file)
{
    /* 10^6 samples of three columns, read back exactly (%.17g round trip,
     * each track shifted by its first sample).  Its load time is a figure of
     * `make bench` (bench/bench.lua), never an assertion here. */
    const char *p = path_of("big.csv");
    FILE *f = fopen(p, "w");
    for (int i = 0; i < 1000000; i++) fprintf(f, "%.17g,%.17g,%.17g\n", i * 0.05, sin(i * 0.001) * 0.01, cos(i * 0.0013) * 0.01);
    fclose(f);
    char err[300];
    Road *r = load(p, err, sizeof err);
    CHECK(r && r->n == 1000000 && fabs(r->dx - 0.05) < 1e-12, "big load: %s", r ? "" : err);
    if (r && r->n == 1000000) {
        const int at[] = { 1, 4711, 500000, 999999 };
        for (int k = 0; k < 4; k++) {
            int i = at[k];
            CHECK(r->h[0][i] == sin(i * 0.001) * 0.01, "left sample %d: %.17g", i, r->h[0][i]);
            CHECK(r->h[1][i] == cos(i * 0.0013) * 0.01 - 0.01, "right sample %d: %.17g", i, r->h[1][i]);
        }
    }
    road_free(r);
    remove(p);
}

/* the profile formats engineers have (issue 14): each case a file, the
 * options and either the message or the left height at x (metres) */
TEST(real_world_files)
{
    static const struct {
        const char *name, *text;
        unsigned given;
        double missing, dx, x, want;
        int col[3], chan[2], reverse;
        const char *msg;
    } cases[] = {
        { "r1.erd", "ERDFILEV2.00\n      2,      3,     -1,      1,      5,       0.2500,     -1,\nUNITSNAMmm      mm\nXUNITS  m\nEND\n0 0\n1 2\n2 4\n",
          0, 0, 0, 0.25, 0.001, { 0 }, { 0 }, 0, NULL },
        { "r2.erd", "ERDFILEV2.00\n3,3,-1,1,5,0.25,-1,\nUNITSNAMmm      mm      in\nEND\n0 0 0\n1 2 0.1\n2 4 0.2\n",
          PO_CHANNELS, 0, 0, 0.5, 0.002, { 0 }, { 1, 3 }, 0, NULL },
        { "r3.erd", "ERDFILEV2.00\n3,3,-1,1,5,0.25,-1,\nEND\n0 0 0\n1 2 0.1\n2 4 0.2\n",
          0, 0, 0, 0, 0, { 0 }, { 0 }, 0, "r3.erd:2: 3 channels; vrsh reads 1 (both tracks) or 2 (left, right) by itself" },
        { "r4.csv", "Distance (m),Elevation (mm)\n0,0\n0.5,1\n1,2\n", 0, 0, 0, 1.0, 0.002, { 0 }, { 0 }, 0, NULL },
        { "r5.csv", "x [ft],height_in\n0,0\n1,1\n2,2\n", 0, 0, 0, 0.6096, 0.0508, { 0 }, { 0 }, 0, NULL },
        { "r6.csv", "x,h (thou)\n0,0\n1,1\n", 0, 0, 0, 0, 0, { 0 }, { 0 }, 0,
          "r6.csv:1: cannot read the unit 'thou' of column 2 ('h (thou)'): give units =" },
        { "r7.csv", "x,h\n0,0.001\n0.1,0.002\n0.2,-9999\n0.3,0.004\n", PO_MISSING, -9999, 0, 0.2, 0.002, { 0 }, { 0 }, 0, NULL },
        { "r8.csv", "x,h\n0,0.001\n0.1,0.002\n0.2,-9999\n0.3,0.004\n", 0, 0, 0, 0, 0, { 0 }, { 0 }, 0,
          "r8.csv:4: the height jumps 9999 m between samples 0.1 m apart (-9999 after 0.002 in the file)" },
        { "r9.csv", "0;0\n0,125;0,0137\n0,25;0,015\n", 0, 0, 0, 0.125, 0.0137, { 0 }, { 0 }, 0, NULL },
        { "r10.csv", "x,a,b,c\n0,0,0,0\n1,0.001,0.002,0.003\n", PO_COLUMNS, 0, 0, 1.0, 0.001, { 1, 2, 4 }, { 0 }, 0, NULL },
        { "r11.csv", "0\n0.001\n0.002\n", PO_DX, 0, 0.5, 0.5, 0.001, { 0 }, { 0 }, 0, NULL },
        { "r12.csv", "x,h\n10,0\n9,0.001\n8,0.003\n", PO_REVERSE, 0, 0, 2.0, 0.003, { 0 }, { 0 }, 1, NULL },
        { "r13.csv", "x,h\n10,0\n9,0.001\n8,0.003\n", 0, 0, 0, 0, 0, { 0 }, { 0 }, 0,
          "r13.csv:3: x is not increasing (9 after 10): x decreasing down the file needs reverse = true" },
        { "r14.csv", "x,h\n0,0\n1,0.001\n", PO_CHANNELS, 0, 0, 0, 0, { 0 }, { 1, 2 }, 0,
          "r14.csv: option 'channels' is for ERD files (CSV: columns =); this is an CSV file" },
        { "r15.csv", "x,h\n0,0\n1,50\n2,0,0\n", 0, 0, 0, 0, 0, { 0 }, { 0 }, 0,
          "r15.csv:4: expected 2 columns like the first data line, got 3" },
        { "r16.csv", "x,h,\n0,0,\n1,0.002,\n", 0, 0, 0, 1.0, 0.002, { 0 }, { 0 }, 0, NULL },
    };
    char err[600];
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const char *p = write_file(cases[k].name, cases[k].text);
        ProfileOpts o = { 0 };
        o.given = cases[k].given;
        o.missing = cases[k].missing;
        o.dx = cases[k].dx;
        o.reverse = cases[k].reverse;
        memcpy(o.col, cases[k].col, sizeof o.col);
        memcpy(o.chan, cases[k].chan, sizeof o.chan);
        Road *r = profile_load(p, &o, err, sizeof err);
        if (cases[k].msg) {
            const char *base = strrchr(err, '/');
            CHECK(!r && base && strncmp(base + 1, cases[k].msg, strlen(cases[k].msg)) == 0, "%s: %s, want '%s...'",
                  cases[k].name, r ? "accepted" : err, cases[k].msg);
        } else {
            CHECK(r, "%s: %s", cases[k].name, err);
            if (r) {
                double h, dh;
                road_eval(r, ROAD_LEFT, cases[k].x, &h, &dh);
                CHECK(fabs(h - cases[k].want) < 1e-12, "%s: left at %g m is %.17g, want %g", cases[k].name, cases[k].x, h, cases[k].want);
            }
        }
        road_free(r);
    }
}

int main(void)
{
    snprintf(dir, sizeof dir, "/tmp/vrsh_pio_XXXXXX");
    if (!mkdtemp(dir)) { printf("FAIL setup: mkdtemp\n"); return 1; }
    RUN(round_trip_csv_and_erd);
    RUN(accepted_variants);
    RUN(malformed_inputs);
    RUN(number_parser_equals_strtod);
    RUN(line_length_cap);
    RUN(real_world_files);
    RUN(large_file);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0) return 1;
    return ctest_failed != 0;
}
