/* paper_rhs.c — the hand-written right-hand side of the paper's 14-DOF
 * truck as vrsh had it before the general vehicle engine (src/model.c of
 * commit 05924a6, renamed paper_*), kept for bench_core only: it times the
 * general engine against it on the same states, in one run.  Not part of
 * vrsh. */
#include <math.h>
#include <string.h>
#include "paper_rhs.h"

int paper_init(Paper *m, const Truck *t, const Road *r, double v, char *err, size_t errlen)
{
    memset(m, 0, sizeof *m);
    if (truck_validate(t, err, errlen) != 0) return -1;
    m->p = *t;
    truck_static(t, &m->st, err, errlen);
    m->road = r;
    m->v = v;
    truck_distances(t, m->d);
    const double KT[5] = { t->KT1, t->KT2, t->KT3, t->KT4, t->KT5 };
    const double CT[5] = { t->CT1, t->CT2, t->CT3, t->CT4, t->CT5 };
    for (int a = 0; a < 5; a++) {
        m->FS[a] = m->st.FS[a];
        m->KT[a] = KT[a];
        m->CT[a] = CT[a];
        m->dS[a] = m->FS[a] / KT[a];
    }
    const double K[3] = { t->K1, t->K2, t->K3 }, C[3] = { t->C1, t->C2, t->C3 };
    const double Kbs[3] = { t->Kbs1, t->Kbs2, t->Kbs3 }, fd[3] = { t->fd1, t->fd2, t->fd3 };
    const double mu[3] = { t->mu1, t->mu2, t->mu3 }, b[3] = { t->b1, t->b2, t->b3 };
    for (int g = 0; g < 3; g++) {
        m->K[g] = K[g]; m->C[g] = C[g]; m->Kbs[g] = Kbs[g]; m->fd[g] = fd[g];
        m->fr[g] = mu[g] * m->st.S[g] / 2.0;
        m->b[g] = b[g];
    }
    m->inv_vmu = 1.0 / t->vmu;
    const double mass[PAPER_OLD_NDOF] = {
        t->M1, t->Icy, t->Icx, t->M2, t->Isy, t->Isx, t->mA1, t->I1x,
        t->mA2, t->I2y, t->I2x, t->mA3, t->I3y, t->I3x
    };
    for (int i = 0; i < PAPER_OLD_NDOF; i++) m->inv_mass[i] = 1.0 / mass[i];
    return 0;
}

/* tanh to within a few ulp, about three times faster than the C library's
 * (whose expm1 path covers |x| < 22, where suspension rates over vmu mostly
 * are): tanh|x| = (1 - e)/(1 + e) with e = exp(-2|x|) when |x| >= 0.35, where
 * 1 - e >= 0.5 loses nothing; near 0, -E/(2 + E) with E = expm1(-2|x|); 1
 * past 19.1, where 1 - tanh < 2^-54.  Odd, so mirrored roads stay mirrored. */
static inline double paper_tanh_fast(double x)
{
    double a = fabs(x), t;
    if (a >= 19.1) t = 1.0;
    else if (a >= 0.35) { double e = exp(-2.0 * a); t = (1.0 - e) / (1.0 + e); }
    else { double e = expm1(-2.0 * a); t = -e / (2.0 + e); }
    return copysign(t, x);      /* NaN stays NaN */
}

/* Suspension force of group g (vrsh-model(7), FORCES), compression d, rate dd. */
static inline double paper_susp_force(const Paper *m, int g, double d, double dd)
{
    double F = m->K[g] * d + m->C[g] * dd + m->fr[g] * paper_tanh_fast(dd * m->inv_vmu);
    if (d > m->fd[g]) F += m->Kbs[g] * (d - m->fd[g]);
    return F;
}

/* Total tyre force of axle a (vrsh-model(7), FORCES): wheel displacement xi and rate
 * xid, road height r and rate rd under it. */
static inline double paper_tyre_force(const Paper *m, int a, double xi, double xid, double r, double rd)
{
    double u = r - xi;
    if (!(m->dS[a] + u > 0.0)) return 0.0;
    /* KT*delta + CT*(rd - xid) with delta = dS + u; KT*dS is F_S exactly */
    double F = m->FS[a] + m->KT[a] * u + m->CT[a] * (rd - xid);
    return F > 0.0 ? F : 0.0;
}

void paper_road(const Paper *m, double t, PaperRoadIn *in)
{
    double vt = m->v * t;
    for (int a = 0; a < 5; a++) {
        double x = vt - m->d[a];
        for (int s = 0; s < 2; s++) {
            double h = 0.0, dh = 0.0;
            if (m->road) road_eval(m->road, s, x, &h, &dh);
            in->r[a][s] = h;
            in->rd[a][s] = m->v * dh;
        }
    }
}

void paper_rhs(const Paper *m, double t, const double *y, double *dy, double *FT, double *D)
{
    PaperRoadIn in;
    paper_road(m, t, &in);
    paper_rhs_road(m, &in, y, dy, FT, D);
}

void paper_rhs_road(const Paper *m, const PaperRoadIn *in, const double *restrict y, double *restrict dy,
                    double *restrict FT, double *restrict D)
{
    const Truck *p = &m->p;
    const double *q = y, *w = y + PAPER_OLD_NDOF;
    const double b1 = m->b[0], b2 = m->b[1], b3 = m->b[2], bk = p->bk;

    double Fs[3][2], Dl[3][2], Fk[2], T[5][2];
    for (int s = 0; s < 2; s++) {
        double sg = s == 0 ? 1.0 : -1.0;
        /* suspensions: axle point minus body point */
        double d1 = (q[Q_Z1] + sg * b1 * q[Q_PH1]) - (q[Q_ZC] + p->l1 * q[Q_THC] + sg * b1 * q[Q_PHC]);
        double v1 = (w[Q_Z1] + sg * b1 * w[Q_PH1]) - (w[Q_ZC] + p->l1 * w[Q_THC] + sg * b1 * w[Q_PHC]);
        double d2 = (q[Q_Z2] + sg * b2 * q[Q_PH2]) - (q[Q_ZC] - p->l2 * q[Q_THC] + sg * b2 * q[Q_PHC]);
        double v2 = (w[Q_Z2] + sg * b2 * w[Q_PH2]) - (w[Q_ZC] - p->l2 * w[Q_THC] + sg * b2 * w[Q_PHC]);
        double d3 = (q[Q_Z3] + sg * b3 * q[Q_PH3]) - (q[Q_ZS] - p->l6 * q[Q_THS] + sg * b3 * q[Q_PHS]);
        double v3 = (w[Q_Z3] + sg * b3 * w[Q_PH3]) - (w[Q_ZS] - p->l6 * w[Q_THS] + sg * b3 * w[Q_PHS]);
        Dl[0][s] = d1; Dl[1][s] = d2; Dl[2][s] = d3;
        Fs[0][s] = paper_susp_force(m, 0, d1, v1);
        Fs[1][s] = paper_susp_force(m, 1, d2, v2);
        Fs[2][s] = paper_susp_force(m, 2, d3, v3);
        /* fifth wheel: tractor point at x = -l10, trailer point at x = +l9 */
        double wt = q[Q_ZC] - p->l10 * q[Q_THC] + sg * bk * q[Q_PHC];
        double ws = q[Q_ZS] + p->l9 * q[Q_THS] + sg * bk * q[Q_PHS];
        double vtr = w[Q_ZC] - p->l10 * w[Q_THC] + sg * bk * w[Q_PHC];
        double vs = w[Q_ZS] + p->l9 * w[Q_THS] + sg * bk * w[Q_PHS];
        Fk[s] = p->Kk * (wt - ws) + p->Ck * (vtr - vs);
        /* tyres: wheel points */
        double xi[5], xid[5];
        xi[0] = q[Q_Z1] + sg * b1 * q[Q_PH1];
        xid[0] = w[Q_Z1] + sg * b1 * w[Q_PH1];
        xi[1] = q[Q_Z2] + p->l3 * q[Q_TH2] + sg * b2 * q[Q_PH2];
        xid[1] = w[Q_Z2] + p->l3 * w[Q_TH2] + sg * b2 * w[Q_PH2];
        xi[2] = q[Q_Z2] - p->l4 * q[Q_TH2] + sg * b2 * q[Q_PH2];
        xid[2] = w[Q_Z2] - p->l4 * w[Q_TH2] + sg * b2 * w[Q_PH2];
        xi[3] = q[Q_Z3] + p->l7 * q[Q_TH3] + sg * b3 * q[Q_PH3];
        xid[3] = w[Q_Z3] + p->l7 * w[Q_TH3] + sg * b3 * w[Q_PH3];
        xi[4] = q[Q_Z3] - p->l8 * q[Q_TH3] + sg * b3 * q[Q_PH3];
        xid[4] = w[Q_Z3] - p->l8 * w[Q_TH3] + sg * b3 * w[Q_PH3];
        for (int a = 0; a < 5; a++) {
            double F = paper_tyre_force(m, a, xi[a], xid[a], in->r[a][s], in->rd[a][s]);
            if (FT) FT[2 * a + s] = F;
            T[a][s] = F - m->FS[a];     /* dynamic part felt by the axle */
        }
    }
    if (D)
        for (int g = 0; g < 3; g++) { D[2 * g] = Dl[g][0]; D[2 * g + 1] = Dl[g][1]; }

    /* sums over sides (S) and roll differences (R: L - R) */
    double S1 = Fs[0][0] + Fs[0][1], R1 = Fs[0][0] - Fs[0][1];
    double S2 = Fs[1][0] + Fs[1][1], R2 = Fs[1][0] - Fs[1][1];
    double S3 = Fs[2][0] + Fs[2][1], R3 = Fs[2][0] - Fs[2][1];
    double Sk = Fk[0] + Fk[1], Rk = Fk[0] - Fk[1];
    double ST[5], RT[5];
    for (int a = 0; a < 5; a++) { ST[a] = T[a][0] + T[a][1]; RT[a] = T[a][0] - T[a][1]; }

    double acc[PAPER_OLD_NDOF];
    acc[Q_ZC] = S1 + S2 - Sk;
    acc[Q_THC] = p->l1 * S1 - p->l2 * S2 + p->l10 * Sk;
    acc[Q_PHC] = b1 * R1 + b2 * R2 - bk * Rk;
    acc[Q_ZS] = S3 + Sk;
    acc[Q_THS] = -p->l6 * S3 + p->l9 * Sk;
    acc[Q_PHS] = b3 * R3 + bk * Rk;
    acc[Q_Z1] = ST[0] - S1;
    acc[Q_PH1] = b1 * (RT[0] - R1);
    acc[Q_Z2] = ST[1] + ST[2] - S2;
    acc[Q_TH2] = p->l3 * ST[1] - p->l4 * ST[2];
    acc[Q_PH2] = b2 * (RT[1] + RT[2] - R2);
    acc[Q_Z3] = ST[3] + ST[4] - S3;
    acc[Q_TH3] = p->l7 * ST[3] - p->l8 * ST[4];
    acc[Q_PH3] = b3 * (RT[3] + RT[4] - R3);
    for (int i = 0; i < PAPER_OLD_NDOF; i++) {
        dy[i] = w[i];
        dy[PAPER_OLD_NDOF + i] = acc[i] * m->inv_mass[i];
    }
}
