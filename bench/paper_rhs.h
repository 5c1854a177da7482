/* paper_rhs.h — the old hand-written 14-DOF right-hand side (paper_rhs.c),
 * for bench_core only. */
#ifndef VRSH_PAPER_RHS_H
#define VRSH_PAPER_RHS_H
#include <stddef.h>
#include "road.h"
#include "truck.h"

enum { PAPER_OLD_NDOF = 14, PAPER_OLD_NSTATE = 28, PAPER_OLD_NWHEEL = 10, PAPER_OLD_NSUSP = 6 };

/* Wheel w = 2*(axle-1) + side and suspension k = 2*(group-1) + side,
 * side 0 = L (y = +b), 1 = R (y = -b): 1L 1R 2L 2R ... */

typedef struct Paper {
    Truck p;                 /* the parameters (copy) */
    TruckStatic st;          /* static loads */
    const Road *road;        /* NULL: flat road */
    double v;                /* speed, m/s */
    double d[5];             /* axle distances behind axle 1, m */
    double FS[5], dS[5];     /* static wheel load (N) and tyre compression (m) per side */
    double KT[5], CT[5];     /* tyre stiffness / damping per axle */
    double K[3], C[3], Kbs[3], fd[3], fr[3], b[3]; /* suspension groups; fr = mu*S/2 */
    double inv_vmu;
    double inv_mass[PAPER_OLD_NDOF]; /* 1 / (mass or inertia) per coordinate */
} Paper;

/* Precompute the constants for truck t on road r (NULL: flat) at speed v
 * (m/s).  0, or -1 with a message when t is invalid. */
int paper_init(Paper *m, const Truck *t, const Road *r, double v, char *err, size_t errlen);

/* dy = f(t, y) for the state y = [q0..q13, qdot0..qdot13].  When FT is not
 * NULL it receives the 10 total wheel forces (N, >= 0); when D is not NULL
 * the 6 dynamic suspension compressions (m). */
void paper_rhs(const Paper *m, double t, const double *y, double *dy, double *FT, double *D);

/* paper_rhs in two parts, for integrators that evaluate several states at one
 * time (RK4's two midpoint stages, the last stage and the next step's first):
 * the road under the wheels at t (height r and rate rd of track s under axle
 * a), then the right-hand side on it.  Together they give paper_rhs's result
 * bit for bit.  y, dy, FT and D must not overlap. */
typedef struct PaperRoadIn { double r[5][2], rd[5][2]; } PaperRoadIn;
void paper_road(const Paper *m, double t, PaperRoadIn *in);
void paper_rhs_road(const Paper *m, const PaperRoadIn *in, const double *restrict y, double *restrict dy,
                    double *restrict FT, double *restrict D);

#endif
