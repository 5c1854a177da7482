/* vmath.h — four doubles in one vector (GCC vector extensions) and the
 * vector forms of model.c's exp_m2 and tanh_fast, for the two right-hand
 * sides that compute four things at once: the lanes (lanes.c, four runs)
 * and the one-run code (model.c, four units of one run).  A vector lane
 * performs the scalar code's operations in the same order, and a branch
 * becomes both arms and a per-lane select (sel), so each lane rounds as
 * the scalar code does, to the last bit.  Plain C, no Lua. */
#ifndef VRSH_VMATH_H
#define VRSH_VMATH_H
#include <float.h>
#include <string.h>

/* the scalar code must round as the vectors do: in double, not wider */
#if !defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD != 0
#error "vmath.h needs FLT_EVAL_METHOD 0 (SSE2 arithmetic), or a vector lane would not reproduce the scalar results"
#endif

enum { VW = 4 };   /* doubles per vector */
typedef double vlane __attribute__((vector_size(VW * sizeof(double))));
typedef long long vlane_mask __attribute__((vector_size(VW * sizeof(double))));   /* 0 or all bits */
typedef vlane_mask vmask;
typedef unsigned long long vbits __attribute__((vector_size(VW * sizeof(double))));

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(VRSH_NO_CLONES)
/* the AVX2 build for CPUs that have it, the baseline (SSE2) otherwise:
 * chosen once at load time (ifunc), never -march=native */
#define VMATH_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define VMATH_CLONES
#endif
#define VMATH_INLINE static inline __attribute__((always_inline))

/* GCC notes that passing a vector by value changed its ABI in GCC 4.6;
 * these helpers are always inlined, so no call crosses that ABI */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

VMATH_INLINE vlane sel(vmask m, vlane a, vlane b)
{
    return (vlane)(((vbits)m & (vbits)a) | (~(vbits)m & (vbits)b));
}

VMATH_INLINE vlane splat(double x) { return (vlane){ 0 } + x; }

/* a > b ? x : y (sel_gt) and a != 0 ? x : y (sel_ne0), lane by lane, with x and y already computed: written as
 * a loop over the lanes, which GCC turns into one compare and one blend
 * (AVX2) or and/andnot/or (SSE2), where sel of a compare's mask costs three
 * bit operations after the compare (GCC does not see that a mask of all or
 * no bits is what a blend needs). */
VMATH_INLINE vlane sel_gt(vlane a, vlane b, vlane x, vlane y)
{
    vlane o;
    for (int l = 0; l < VW; l++) o[l] = a[l] > b[l] ? x[l] : y[l];
    return o;
}
VMATH_INLINE vlane sel_ne0(vlane a, vlane x, vlane y)
{
    vlane o;
    for (int l = 0; l < VW; l++) o[l] = a[l] != 0.0 ? x[l] : y[l];
    return o;
}

/* four doubles from memory that need not be aligned, and back */
VMATH_INLINE vlane vload(const double *p)
{
    vlane x;
    memcpy(&x, p, sizeof x);
    return x;
}
VMATH_INLINE void vstore(double *p, vlane x) { memcpy(p, &x, sizeof x); }

#define VMATH_4(x) { x, x, x, x }

/* e^r's polynomial for |r| <= ln2/2 (exp_m2): degree 11, c0 = c1 = 1, the
 * Taylor series to r^24 economised on |r| <= 0.3466 (its Chebyshev terms
 * T12 .. T24 dropped, 3.1e-18 of e^r at most), its coefficients rounded to
 * double.  Two terms fewer than the Taylor series to r^13 at the same
 * accuracy: e^-2a within 3.9e-16 relative on 0 <= a <= 20, as before
 * (tests/c/test_lanes.c). */
/* the reduction y = k ln2 + r: 1/ln2, ln2 in two parts (k ln2_hi exact for
 * |k| < 2^11), and the shift whose addition rounds to an integer */
#define EXPN_INV_LN2 1.4426950408889634
#define EXPN_LN2_HI 0x1.62e42fee00000p-1
#define EXPN_LN2_LO 0x1.a39ef35793c76p-33
#define EXPN_SHIFT 0x1.8p52
#define EXPN_C2 0x1.0000000000011p-1
#define EXPN_C3 0x1.5555555555562p-3
#define EXPN_C4 0x1.555555554f0bdp-5
#define EXPN_C5 0x1.111111110db6cp-7
#define EXPN_C6 0x1.6c16c187ff82fp-10
#define EXPN_C7 0x1.a01a01b80532ep-13
#define EXPN_C8 0x1.a01991a2e8693p-16
#define EXPN_C9 0x1.71dde763b5930p-19
#define EXPN_C10 0x1.28b40e50912c4p-22
#define EXPN_C11 0x1.af7868d2a36dap-26

/* model.c's exp_m2 and tanh_fast's constants, as whole vectors in memory:
 * read through a pointer the compiler cannot see through, they stay
 * operands in memory instead of being built or broadcast into registers
 * one by one (and kept there, or spilt, across the code around them) */
VMATH_INLINE const vlane *tanh_consts(void)
{
    static const vlane C[] = {
        VMATH_4(-2.0 * EXPN_INV_LN2), VMATH_4(EXPN_SHIFT), VMATH_4(EXPN_LN2_HI), VMATH_4(EXPN_LN2_LO),
        VMATH_4(1.0), VMATH_4(EXPN_C2), VMATH_4(EXPN_C3), VMATH_4(EXPN_C4), VMATH_4(EXPN_C5),
        VMATH_4(EXPN_C6), VMATH_4(EXPN_C7), VMATH_4(EXPN_C8), VMATH_4(EXPN_C9),
        VMATH_4(EXPN_C10), VMATH_4(EXPN_C11),
        VMATH_4(-2.0), VMATH_4(20.0)
    };
    const vlane *c = C;
    __asm__("" : "+r"(c));
    return c;
}

/* the bit patterns: the sign, all but the sign, and what turns the
 * shifted sum's low bits k into the biased exponent k + 1023 (modulo 2^64) */
VMATH_INLINE const vbits *tanh_bits(void)
{
    static const vbits B[] = {
        VMATH_4(0x8000000000000000ULL), VMATH_4(0x7fffffffffffffffULL), VMATH_4(1023 - 0x4338000000000000ULL)
    };
    const vbits *b = B;
    __asm__("" : "+r"(b));
    return b;
}

/* model.c's exp_m2, lane by lane */
VMATH_INLINE vlane exp_m2_v(vlane a)
{
    const vlane *C = tanh_consts();
    const vlane m2_inv_ln2 = C[0], shift = C[1], ln2_hi = C[2], ln2_lo = C[3];
    vlane ks = a * m2_inv_ln2 + shift;
    vlane y = C[15] * a;
    vlane kf = ks - shift;
    vlane r = (y - kf * ln2_hi) - kf * ln2_lo;
    vlane r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
    vlane p01 = C[4] + r, p23 = C[5] + r * C[6], p45 = C[7] + r * C[8];
    vlane p67 = C[9] + r * C[10], p89 = C[11] + r * C[12];
    vlane pab = C[13] + r * C[14];
    vlane p03 = p01 + r2 * p23, p47 = p45 + r2 * p67, p8b = p89 + r2 * pab;
    vlane p07 = p03 + r4 * p47;
    vlane p = p07 + r8 * p8b;
    vlane two = (vlane)(((vbits)ks + tanh_bits()[2]) << 52);
    return p * two;
}

/* b < a ? b : a, lane by lane: minpd's own rule (one minpd), so a NaN a
 * fails the compare and stays a NaN */
VMATH_INLINE vlane vmin_keep_nan(vlane a, vlane b)
{
    vlane o;
    for (int l = 0; l < VW; l++) o[l] = b[l] < a[l] ? b[l] : a[l];
    return o;
}

/* model.c's tanh_fast, lane by lane */
VMATH_INLINE vlane tanh_v(vlane x)
{
    const vlane *C = tanh_consts();
    const vbits *B = tanh_bits();
    vlane a = (vlane)((vbits)x & B[1]);
    a = vmin_keep_nan(a, C[16]);   /* a > 20 ? 20 : a */
    vlane e = exp_m2_v(a);
    vlane t = (C[4] - e) / (C[4] + e);
    return (vlane)(((vbits)t & B[1]) | ((vbits)x & B[0]));
}

#pragma GCC diagnostic pop
#endif
