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
/* steps between polls of Ctrl-C; the progress callback's interval
 * (sim.c) is a multiple of it */
#define SIM_POLL_EVERY 100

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
    int poll;                  /* RK4: steps to the next k that is a multiple of SIM_POLL_EVERY */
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
 * sim_rk4_next_t, sim_rk4_stepped_to checks the new state and polls. */
void sim_rk4_start(SimRun *s, double *y);
int sim_rk4_samples(SimRun *s, const double *y, const double *k1, const double *FT, const double *D,
                    int *over);
static inline double sim_rk4_next_t(const SimRun *s) { return (double)(s->k + 1) * s->dt; }
/* 1 when sim_rk4_samples has a sample to take at this t */
static inline int sim_rk4_due(const SimRun *s) { return s->j <= s->j1 && s->ts < s->t + s->dt - s->eps; }
/* what sim_rk4_samples reads at this t besides FT and D: SIM_NEED_Y (the
 * state), SIM_NEED_K1 (its derivative), SIM_NEED_CB (the sample callback
 * is called, with the state or not); SIM_NEED_ANY alone when a sample is due that
 * only the statistics read; 0 when no sample is due.  SIM_NEED_STEP (with
 * all the others): a sample off the grid or more than one; without it the
 * step has one sample, on the grid. */
enum { SIM_NEED_ANY = 1, SIM_NEED_Y = 2, SIM_NEED_K1 = 4, SIM_NEED_STEP = 8, SIM_NEED_CB = 16 };
/* sim_rk4_needs' timing alone: 0, SIM_NEED_ANY (one sample, on the grid)
 * or every bit (SIM_NEED_STEP) */
static inline int sim_rk4_when(const SimRun *s)
{
    if (!sim_rk4_due(s)) return 0;
    const double t = s->t, eps = s->eps;
    /* a sample off the step grid is reached by a partial step from y with
     * k1: the first due one when it is past t, or a second one in the step
     * (the same comparisons as sim_rk4_samples' loop) */
    double next = (double)(s->j + 1) * s->res->out_dt;
    if (s->ts > t + eps || (s->j + 1 <= s->j1 && next < t + s->dt - eps))
        return SIM_NEED_ANY | SIM_NEED_Y | SIM_NEED_K1 | SIM_NEED_STEP | SIM_NEED_CB;
    return SIM_NEED_ANY;
}
/* what one sample on the grid reads besides FT and D, the same at every
 * step of a run: take_sample reads y for the record and for the sample
 * callback unless it takes none (on_sample_y 0), k1 for the points'
 * accelerations */
static inline int sim_rk4_reads(const SimRun *s)
{
    const SimOptions *o = s->o;
    return (o->record || (o->on_sample && o->on_sample_y) ? SIM_NEED_Y : 0) | (o->on_sample ? SIM_NEED_CB : 0)
           | (s->res->npoint ? SIM_NEED_K1 : 0);
}
static inline int sim_rk4_needs(const SimRun *s)
{
    int when = sim_rk4_when(s);
    return when == SIM_NEED_ANY ? when | sim_rk4_reads(s) : when;
}
/* When sim_rk4_needs is without SIM_NEED_STEP (one sample, on the grid),
 * a caller may feed FT and D to s->met's statistics itself (metrics_add or
 * metrics_lanes_add) and then call sim_rk4_took_sample for the rest of
 * what sim_rk4_samples does (the sample callback, the points, the record,
 * the next sample due), or sim_rk4_took when sim_rk4_needs is SIM_NEED_ANY
 * alone (nothing else reads the sample).  *over / the return of
 * sim_rk4_took: 1 when the run is over. */
int sim_rk4_took_sample(SimRun *s, const double *y, const double *k1, const double *FT, const double *D,
                        int *over);
static inline int sim_rk4_next_sample(SimRun *s)
{
    s->j++;
    s->ts = (double)s->j * s->res->out_dt;
    return s->j > s->j1;
}
static inline int sim_rk4_took(SimRun *s)
{
    s->nsamp++;
    return sim_rk4_next_sample(s);
}
/* the coordinates of y[0..n-1] past SIM_BLOWUP or not finite, as a mask:
 * bit k set when some y[i] with i mod 4 = k is (0: all within the limit;
 * for states of four runs stored lane by lane, bit l is run l's) */
int sim_blown(const double *y, size_t n);
/* after an accepted step to t: a bad coordinate of y (NULL: none) ends the
 * run with a blow-up; every SIM_POLL_EVERY steps Ctrl-C, and the progress
 * callback */
int sim_stepped(SimRun *s, long steps, double t, const double *y);
/* sim_rk4_stepped_to: the step to tn = sim_rk4_next_t(s), which the caller
 * has already (its last stage's time); y NULL: the caller has checked that
 * every coordinate is finite and within the blow-up limit */
static inline int sim_rk4_stepped_to(SimRun *s, double tn, const double *y)
{
    s->t = tn;
    s->k++;
    s->res->steps++;
    /* k % SIM_POLL_EVERY == 0, counted down (cheaper than the division) */
    int poll = --s->poll == 0;
    if (poll) s->poll = SIM_POLL_EVERY;
    if (!y && !poll) return SIM_OK;   /* nothing to check, nothing to poll */
    return sim_stepped(s, s->k, s->t, y);
}

#endif
