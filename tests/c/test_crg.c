/* test_crg.c — the OpenCRG reader and writer alone: a file in the layout of
 * the specification's examples (comments, '!' remarks, $!**** lines, a
 * U: channel, reference line channels read past, fields that touch, '*'
 * NaN), binary data assembled here byte by byte (big-endian), the tracks
 * between sections, NaN filling, every error with its line or byte
 * offset, and crg_write read back in all four formats. */
#include "ctest.h"
#include "crg.h"
#include "profile_io.h"
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static char dir[64];

static const char *path_of(const char *name)
{
    static char p[128];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return p;
}

static const char *write_bytes(const char *name, const void *data, size_t n)
{
    const char *p = path_of(name);
    FILE *f = fopen(p, "wb");
    fwrite(data, 1, n, f);
    fclose(f);
    return p;
}

static Road *load(const char *p, int has_v, double vl, double vr, char *err, size_t len)
{
    ProfileOpts o = { 0 };
    if (has_v) { o.v[0] = vl; o.v[1] = vr; o.given = PO_V; }
    return profile_load(p, &o, err, len);
}

/* 4 sections at v = -0.6, -0.2, 0.2, 0.6 (numbered right to left), 6 rows */
static const char head[] =
    "* Emacs: -*-CASCaDE-*-\n"
    "$CT                                                 ! comment text block\n"
    "test grid: 4 long sections 0.4 m apart, 6 cross sections 0.2 m apart\n"
    "$ROAD_CRG\n"
    "$!**********************************************************************\n"
    "$ROAD_CRG                                          ! crg road parameters\n"
    "reference_line_start_u   = 2.0\n"
    "REFERENCE_LINE_END_U     = 3.0\n"
    "REFERENCE_LINE_INCREMENT = 0.2           ! u step\n"
    "LONG_SECTION_V_RIGHT     =-0.60\n"
    "LONG_SECTION_V_INCREMENT = 0.40\n"
    "REFERENCE_LINE_START_B   = 0.02          ! banking: not read\n"
    "$!**********************************************************************\n"
    "$ROAD_CRG_OPTS\n"
    "BORDER_MODE_U = 2\n"
    "$\n"
    "$KD_Definition                        ! sequential data definition block\n"
    "#:LRFI\n"
    "U:reference line u,m,2.0,0.2     ! virtual channel\n"
    "D:reference line phi,rad\n"
    "D:long section 1,m\n"
    "D:long section 2,m\n"
    "D:long section 3,m\n"
    "D:long section 4,m\n"
    "$!**********************************************************************\n"
    "* the data below: phi, then sections 1 .. 4\n"
    "$$$$$$$$10$$$$$$$$20$$$$$$$$30$$$$$$$$40$$$$$$$$50$$$$$$$$60$$$$$$$$70$$$$$$$$80\n";

static const char rows[] =
    " 0.0000000 0.0010000 0.0020000 0.0030000 0.0040000\n"
    " 0.0000000-0.0010000-0.0020000 0.0031000 0.0041000\n"
    " 0.0000000********** 0.0022000 0.0032000*missing*\n"
    " 0.0000000 0.0013000-0.0023000-0.0033000 0.0043000\n"
    " 0.0000000 0.0014000 0.0024000 0.0034000 0.0044000\n"
    " 0.0000000 0.0015000 0.0025000 0.0035000 0.0045000\n";

/* the heights of the grid above, NaN filled from the inside out */
static const double Z[6][4] = {
    { 0.0010, 0.0020, 0.0030, 0.0040 }, { -0.0010, -0.0020, 0.0031, 0.0041 }, { 0.0022, 0.0022, 0.0032, 0.0032 },
    { 0.0013, -0.0023, -0.0033, 0.0043 }, { 0.0014, 0.0024, 0.0034, 0.0044 }, { 0.0015, 0.0025, 0.0035, 0.0045 } };

static double at(int i, double v)
{
    static const double V[4] = { -0.6, -0.2, 0.2, 0.6 };
    int j = 0;
    while (j < 2 && V[j + 1] <= v) j++;
    double w = (v - V[j]) / (V[j + 1] - V[j]);
    return (1 - w) * Z[i][j] + w * Z[i][j + 1];
}

TEST(text_file_in_the_specification_layout)
{
    char text[4096], err[300];
    snprintf(text, sizeof text, "%s%s", head, rows);
    const char *p = write_bytes("grid.crg", text, strlen(text));
    Road *r = load(p, 0, 0, 0, err, sizeof err);
    CHECK(r, "%s", err);
    if (!r) return;
    CHECK(r->n == 6 && fabs(r->dx - 0.2) < 1e-15, "n %zu dx %g", r->n, r->dx);
    /* +-0.9 lies outside the grid: the outermost sections */
    NEAR(r->v[0], 0.6, 0, 1e-15);
    NEAR(r->v[1], -0.6, 0, 1e-15);
    for (int i = 0; i < 6; i++) {
        CHECK(fabs(r->h[0][i] - (Z[i][3] - Z[0][3])) < 1e-15, "left row %d: %.17g", i, r->h[0][i]);
        CHECK(fabs(r->h[1][i] - (Z[i][0] - Z[0][0])) < 1e-15, "right row %d: %.17g", i, r->h[1][i]);
    }
    road_free(r);
    /* between sections, and the evaluation the truck sees */
    r = load(p, 1, 0.3, -0.5, err, sizeof err);
    CHECK(r, "%s", err);
    if (!r) return;
    for (int i = 0; i < 6; i++) {
        NEAR(r->h[0][i], at(i, 0.3) - at(0, 0.3), 0, 1e-15);
        NEAR(r->h[1][i], at(i, -0.5) - at(0, -0.5), 0, 1e-15);
        double h, dh;
        road_eval(r, ROAD_LEFT, 0.2 * i, &h, &dh);
        NEAR(h, r->h[0][i], 0, 1e-15);
    }
    road_free(r);
    r = load(p, 1, 0.61, 0, err, sizeof err);
    CHECK(!r && strstr(err, "grid.crg: v.left = 0.61 m is outside the long sections (-0.6 .. 0.6 m)"), "%s", r ? "accepted" : err);
    road_free(r);
}

static void put_be32(unsigned char *b, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    b[0] = (unsigned char)(u >> 24); b[1] = (unsigned char)(u >> 16); b[2] = (unsigned char)(u >> 8); b[3] = (unsigned char)u;
}

TEST(binary_data_and_its_errors)
{
    /* the same grid as KRBI: 6 rows of 5 floats = 120 bytes, padded with
     * NaN to 160; the header's "#:LRFI" becomes "#:KRBI" */
    char h[4096], err[300];
    snprintf(h, sizeof h, "%s", head);
    char *f = strstr(h, "#:LRFI");
    memcpy(f, "#:KRBI", 6);
    size_t hl = strlen(h), nb = 160;
    unsigned char *b = malloc(hl + nb);
    memcpy(b, h, hl);
    for (int i = 0; i < 6; i++) {
        put_be32(b + hl + (size_t)(20 * i), 0.0f);
        for (int k = 0; k < 4; k++) put_be32(b + hl + (size_t)(20 * i + 4 + 4 * k), (i == 2 && (k == 0 || k == 3)) ? NAN : (float)Z[i][k]);
    }
    for (size_t k = 120; k < nb; k += 4) put_be32(b + hl + k, NAN);
    Road *r = load(write_bytes("bin.crg", b, hl + nb), 1, 0.6, -0.6, err, sizeof err);
    CHECK(r, "%s", err);
    if (r) {
        for (int i = 0; i < 6; i++)
            CHECK(r->h[0][i] == (double)(float)Z[i][3] - (double)(float)Z[0][3], "left row %d: %.17g", i, r->h[0][i]);
        road_free(r);
    }
    /* cut after 5 rows: shorter than END_U says; cut inside a number and a row */
    r = load(write_bytes("short.crg", b, hl + 100), 0, 0, 0, err, sizeof err);
    char want[200];
    snprintf(want, sizeof want, "short.crg: byte %zu: the data block has 5 rows, the header says 6", hl + 100);
    CHECK(!r && strstr(err, want), "short: %s", r ? "accepted" : err);
    road_free(r);
    r = load(write_bytes("cut.crg", b, hl + 102), 0, 0, 0, err, sizeof err);
    snprintf(want, sizeof want, "cut.crg: byte %zu: the data block ends inside a number (of 4 bytes)", hl + 100);
    CHECK(!r && strstr(err, want), "cut: %s", r ? "accepted" : err);
    road_free(r);
    r = load(write_bytes("row.crg", b, hl + 108), 0, 0, 0, err, sizeof err);
    snprintf(want, sizeof want, "row.crg: byte %zu: the data block ends inside a row (2 of 5 values)", hl + 108);
    CHECK(!r && strstr(err, want), "row: %s", r ? "accepted" : err);
    road_free(r);
    /* an infinite value */
    put_be32(b + hl + 24, INFINITY);
    r = load(write_bytes("inf.crg", b, hl + nb), 0, 0, 0, err, sizeof err);
    snprintf(want, sizeof want, "inf.crg: byte %zu: an infinite value", hl + 24);
    CHECK(!r && strstr(err, want), "inf: %s", r ? "accepted" : err);
    road_free(r);
    free(b);
}

TEST(header_errors)
{
    static const struct { const char *name, *text, *want; } cases[] = {
        { "h1.crg", "$CT\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\n$KD_DEFINITION\n#:KRBX\n", "h1.crg:5: unknown data format '#:KRBX'" },
        { "h2.crg", "$CT\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\n$KD_DEFINITION\n#:LRFI\nD:long section 1,m\nD:long section 2,m\n$\n",
          "h2.crg:8: no data block (the $$$$ line that starts it is missing)" },
        { "h3.crg", "$CT\n$KD_DEFINITION\n#:LRFI\nD:long section 1,m\nD:long section 2,m\n$\n$$$$\n",
          "h3.crg:7: missing mandatory key REFERENCE_LINE_INCREMENT (the u step) in $ROAD_CRG" },
        { "h4.crg", "$CT\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT\n", "h4.crg:3: expected KEY = value in $ROAD_CRG (got 'REFERENCE_LINE_INCREMENT')" },
        { "h5.crg", "$CT\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 0\n$KD_DEFINITION\nD:long section 1,m\nD:long section 2,m\n$$$$\n",
          "h5.crg:7: REFERENCE_LINE_INCREMENT must be at least 1e-06 m (got 0)" },
        { "h6.crg", "$CT\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\n$KD_DEFINITION\nD:long section at v = 1,m\nD:long section 2,m\n$$$$\n",
          "h6.crg:4: long sections given both by number and 'at v =' (one or the other)" },
        { "h7.crg", "$CT\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\n$KD_DEFINITION\nD:long section at v = 1,m\nD:long section at v = 1.0,m\n$$$$\n",
          "h7.crg:4: two long sections at v = 1 m" },
        { "h8.crg", "$CT\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\nLONG_SECTION_V_RIGHT = -1\nLONG_SECTION_V_LEFT = 1\n"
                    "LONG_SECTION_V_INCREMENT = 0.5\n$KD_DEFINITION\nD:long section 1,m\nD:long section 2,m\n$$$$\n",
          "h8.crg:10: LONG_SECTION_V_LEFT = 1 does not match V_RIGHT + (N - 1) V_INCREMENT = -0.5" },
        { "h9.crg", "$CT\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\n$KD_DEFINITION\nD:long section at v = x,m\n",
          "h9.crg:5: long section position must read 'at v = <metres>'" },
        { "h10.crg", "$CT\n$ROAD_CRG\nREFERENCE_LINE_START_U = 5\nREFERENCE_LINE_END_U = 4\nREFERENCE_LINE_INCREMENT = 1\n"
                     "$KD_DEFINITION\nD:long section 1,m\nD:long section 2,m\n$$$$\n",
          "h10.crg:9: REFERENCE_LINE_END_U = 4 is not past START_U = 5" },
        { "h11.crg", "$CT\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\n$KD_DEFINITION\n#:LRFI\nD:long section 1,m\nD:long section 2,m\n$$$$\n"
                     " 0.1       0.2\n 0.1       0.2       0.3       0.4       0.5       0.6       0.7       0.8       0.9\n",
          "h11.crg:10: data record longer than 80 characters" },
        { "h12.crg", "$CT\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\n$KD_DEFINITION\n#:LRFI\nD:long section 1,m\nD:long section 2,m\n$$$$\n"
                     " 0.1       0.2\n",
          "h12.crg:9: 1 row of data: a road needs at least 2" },
    };
    char err[300];
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const char *p = write_bytes(cases[k].name, cases[k].text, strlen(cases[k].text));
        Road *r = load(p, 0, 0, 0, err, sizeof err);
        CHECK(r == NULL, "%s accepted", cases[k].name);
        road_free(r);
        const char *base = strrchr(err, '/');
        CHECK(base && strncmp(base + 1, cases[k].want, strlen(cases[k].want)) == 0, "%s: '%s', want '%s...'", cases[k].name, err, cases[k].want);
    }
}

TEST(kernel_text_and_double_fields)
{
    /* KDFI: 4 fields of 20 per record, filled continuously across rows;
     * two sections; the last record ends early: its missing fields are
     * blanks, NaN padding; a Fortran D exponent */
    const char *t = "$CT\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 0.5\nLONG_SECTION_V_RIGHT = -1\nLONG_SECTION_V_INCREMENT = 2\n$\n"
                    "$KD_DEFINITION\n#:KDFI\nD:long section 1,m\nD:long section 2,m\n$\n$$$$\n"
                    " 0.00000000000000000 0.10000000000000001 0.00100000000000000-0.20000000000000001\n"
                    " 0.00200000000000000 0.30000000000000004              1.0D-3\n";
    char err[300];
    Road *r = load(write_bytes("kdfi.crg", t, strlen(t)), 1, 1, -1, err, sizeof err);
    CHECK(r && r->n == 4, "%s", r ? "4 rows?" : err);
    if (!r) return;
    CHECK(r->h[1][1] == 0.001 && r->h[0][1] == -0.20000000000000001 - 0.10000000000000001, "row 2: %.17g %.17g", r->h[1][1], r->h[0][1]);
    CHECK(r->h[1][2] == 0.002 && r->h[0][2] == 0.30000000000000004 - 0.10000000000000001, "row 3: %.17g %.17g", r->h[1][2], r->h[0][2]);
    /* row 4: a NaN right section takes the value next to it (the left, 1e-3) */
    CHECK(r->h[1][3] == 0.001 && r->h[0][3] == 0.001 - 0.10000000000000001, "row 4: %.17g %.17g", r->h[1][3], r->h[0][3]);
    road_free(r);
}

TEST(writer_read_back)
{
    size_t n = 500;
    double *l = malloc(n * sizeof *l), *rr = malloc(n * sizeof *rr);
    for (size_t i = 0; i < n; i++) { l[i] = 0.01 * sin(0.013 * (double)i) + 1e-9 * (double)i; rr[i] = -0.02 * cos(0.007 * (double)i); }
    char err[300];
    Road *g = road_new(n, 0.1, l, rr, err, sizeof err);
    free(l); free(rr);
    static const int kinds[4] = { PROFILE_CRG_KRBI, PROFILE_CRG_KDBI, PROFILE_CRG_LRFI, PROFILE_CRG_LDFI };
    static const double tol[4] = { 0, 0, 0.5e-7, 1e-17 };
    for (int k = 0; k < 4; k++) {
        const char *p = path_of("w.crg");
        CHECK(profile_save(g, p, kinds[k], err, sizeof err) == 0, "%s", err);
        Road *q = load(p, 0, 0, 0, err, sizeof err);
        CHECK(q && q->n == n && q->dx == g->dx, "kind %d: %s", k, q ? "n or dx" : err);
        if (!q) continue;
        int bad = 0;
        for (size_t i = 0; i < n && !bad; i++)
            for (int s = 0; s < 2; s++) {
                double want = k == 0 ? (double)(float)g->h[s][i] : g->h[s][i];
                if (fabs(q->h[s][i] - want) > tol[k]) { bad = 1; CHECK(0, "kind %d track %d sample %zu: %.17g, want %.17g", k, s, i, q->h[s][i], want); }
            }
        CHECK(q->v[0] == CRG_DEFAULT_V && q->v[1] == -CRG_DEFAULT_V, "v %g %g", q->v[0], q->v[1]);
        road_free(q);
    }
    CHECK(profile_save(g, "/nonexistent/dir/x.crg", PROFILE_CRG_KRBI, err, sizeof err) != 0 && strstr(err, "/nonexistent/dir/x.crg"), "%s", err);
    road_free(g);
}

int main(void)
{
    snprintf(dir, sizeof dir, "/tmp/vrsh_crg_XXXXXX");
    if (!mkdtemp(dir)) { printf("FAIL setup: mkdtemp\n"); return 1; }
    RUN(text_file_in_the_specification_layout);
    RUN(binary_data_and_its_errors);
    RUN(header_errors);
    RUN(kernel_text_and_double_fields);
    RUN(writer_read_back);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0) return 1;
    return ctest_failed != 0;
}
