/* sim_run.h — the inside of one run, shared by sim.c's loops and the lanes
 * of sim_pool.c: a run is begun (every check, the plan, the statistics),
 * integrated, and ended (the factors, or everything freed).  RK4 is exposed
 * step by step so that lanes can step several runs together and still take
 * each run's samples exactly as the one-run loop does.  Not a public API. */
#ifndef VRSH_SIM_RUN_H
#define VRSH_SIM_RUN_H
#include "sim.h"

/* a coordinate or rate past this (or not finite) is a blow-up */
#define SIM_BLOWUP 1e6

/* a point's vertical acceleration: sum of coef * (second derivative of dof) */
typedef struct PointRow {
    int n, dof[3];
    double coef[3];
    double sa2, sw2, sw4, peak;   /* sums of a^2, aw^2, aw^4; max |a| */
    WkFilter wk;
} PointRow;

/* per-run working state: everything the loop touches */
typedef struct SimRun {
    Model m;
    const SimOptions *o;
    SimResult *res;
    char *err;
    size_t errlen;
    int n, ntyre, nsusp;       /* state size, tyres, suspension links */
    Metrics met;
    size_t stride, nsamp;      /* samples per recorded row; samples taken */
    PointRow pt[SIM_MAXPOINT];
    double dt, eps;            /* RK4 step; sample-time tolerance */
    size_t j0, j1;             /* samples j0..j1 at j * out_dt */
    /* where the integration is: t = k dt, the next sample j at ts */
    double t, ts;
    long k;
    size_t j;
} SimRun;

/* Check o against v and r, plan the run and allocate its statistics:
 * SIM_OK, or a status with res cleared and err set.  s must stay where it
 * is until sim_end (it points into itself). */
int sim_begin(SimRun *s, const Vehicle *v, const Road *r, const SimOptions *o, SimResult *res,
              char *err, size_t errlen);
/* The whole integration of a begun run, one run at a time. */
int sim_integrate(SimRun *s);
/* The factors into res when st is SIM_OK, else res freed; returns st. */
int sim_end(SimRun *s, int st);

/* RK4 by steps: sim_rk4_start sets y to the initial state (t = 0); at each
 * t, with k1 = f(t, y) and its tyre forces FT and compressions D,
 * sim_rk4_samples takes the samples in [t, t + dt) (1 when past the last
 * sample: the run is over); after the caller has stepped y to
 * sim_rk4_next_t, sim_rk4_stepped checks the new state and polls. */
void sim_rk4_start(SimRun *s, double *y);
int sim_rk4_samples(SimRun *s, const double *y, const double *k1, const double *FT, const double *D,
                    int *over);
static inline double sim_rk4_next_t(const SimRun *s) { return (double)(s->k + 1) * s->dt; }
/* 1 when sim_rk4_samples has a sample to take at this t */
static inline int sim_rk4_due(const SimRun *s) { return s->j <= s->j1 && s->ts < s->t + s->dt - s->eps; }
/* what sim_rk4_samples reads at this t besides FT and D: SIM_NEED_Y (the
 * state), SIM_NEED_K1 (its derivative); SIM_NEED_ANY alone when a sample is
 * due that needs neither; 0 when no sample is due */
enum { SIM_NEED_ANY = 1, SIM_NEED_Y = 2, SIM_NEED_K1 = 4 };
int sim_rk4_needs(const SimRun *s);
/* y NULL: the caller has checked that every coordinate is finite and within
 * the blow-up limit */
int sim_rk4_stepped(SimRun *s, const double *y);

#endif
