/* sim.h — one simulation run: integrate the model of model.h over a road at
 * constant speed, sample every out_dt, feed the statistics (vrsh-model(7), ASSESSMENT FACTORS) and optionally
 * record.  Reentrant and thread-safe: no globals, no Lua; the Truck and Road
 * are only read, so worker threads may share them. */
#ifndef VRSH_SIM_H
#define VRSH_SIM_H
#include <stddef.h>
#include "metrics.h"
#include "model.h"
#include "road.h"
#include "vehicle.h"

enum { SIM_RK4, SIM_RKF45, SIM_RKCK, SIM_RK8PD, SIM_NMETHODS };
extern const char *const sim_method_names[SIM_NMETHODS];   /* "rk4", "rkf45", ... */

/* Statuses of sim_run. */
enum {
    SIM_OK = 0,
    SIM_EINVAL,    /* bad option or truck/road combination (message says which) */
    SIM_ENOMEM,    /* out of memory */
    SIM_EINTR,     /* vrsh_interrupted() was seen (polled every 100 steps) */
    SIM_EBLOWUP,   /* a coordinate became non-finite or absurd (|y| > 1e6) */
    SIM_ETOL       /* an adaptive stepper could not meet rtol/atol */
};

typedef struct SimOptions {
    double speed;      /* m/s, > 0 (required) */
    double warmup;     /* s, NaN: (x_last - x0)/v + 2 s */
    double duration;   /* s, whole run from t = 0; NaN: from distance or the road end */
    double distance;   /* m, front axle travel for the whole run; NaN: see duration */
    int method;        /* SIM_RK4 (fixed step) or an adaptive GSL stepper */
    double dt;         /* RK4 step, s; adaptive: first trial step.  NaN: 1e-3 / 1e-4 */
    double rtol, atol; /* adaptive steppers only */
    double out_dt;     /* sample interval for statistics and record, s */
    int record;        /* keep the samples (SimRecord) */
    int unchecked_dt;  /* 1: skip RK4's stability check (tests of the blow-up path only) */
    const double *y0;  /* initial state [q, qdot] (the vehicle's nstate values, deviations from
                        * static equilibrium), NULL: at rest; must live through the run */
    /* on_sample: when not NULL, called on the running thread with every
     * sample the statistics see (t, the tyre forces, the suspension
     * compressions, the state), e.g. to bin forces by road position */
    void (*on_sample)(void *ctx, double t, const double *FT, const double *D, const double *y);
    void *sample_ctx;
} SimOptions;

/* Defaults: speed NaN (must be set), warmup/duration/distance NaN, rk4,
 * dt NaN, rtol 1e-6, atol 1e-9, out_dt 1e-3, record 1. */
void sim_options_default(SimOptions *o);

/* The record: one row per sample of ncol = vehicle_ncol() columns (named
 * by vehicle_column): t, the tyre forces (N), the suspension compressions
 * (m), the coordinates (m, rad).  Rows live in chunks of SIM_CHUNK_BYTES
 * (one 2 MiB huge page: chunk_rows rows each) so growth never copies. */
enum { SIM_CHUNK_BYTES = 2 << 20 };
typedef struct SimRecord {
    size_t n;               /* rows */
    int ncol;
    size_t chunk_rows;      /* rows per chunk */
    size_t nchunks, cap;    /* chunks in use / allocated slots */
    double **chunk;         /* chunk[i]: chunk_rows rows of ncol */
} SimRecord;
static inline double sim_record_get(const SimRecord *r, size_t row, int col)
{
    return r->chunk[row / r->chunk_rows][(row % r->chunk_rows) * (size_t)r->ncol + (size_t)col];
}

typedef struct SimResult {
    const Vehicle *veh;               /* as run (not owned: the caller keeps it alive) */
    int nwheel, naxle, nsusp;
    ForceStats *wheel;                /* per tyre, description order */
    ForceStats *axle;                 /* per axle number, on the sum of its tyres */
    SuspStats *susp;                  /* per suspension link (bump stop or fd) */
    double speed;                     /* m/s */
    double warmup;                    /* s */
    double duration;                  /* s, end of the run */
    double distance;                  /* m, speed * duration */
    double t_first, t_last;           /* first and last sample times, s */
    size_t samples;                   /* samples in the statistics */
    long steps, nrhs;                 /* accepted steps, right-hand-side calls */
    int method;                       /* as run: SIM_RK4 ... */
    double dt, rtol, atol, out_dt;    /* as run (dt: RK4 step or first trial step) */
    SimRecord rec;                    /* empty unless options.record */
} SimResult;

/* Run vehicle v on road r (NULL: flat, then duration or distance is needed).
 * res is overwritten; on any status but SIM_OK it holds no record and err
 * has a message without a function prefix, e.g. "option 'dt' must be > 0 s
 * (got -1)" or "numerical blow-up at t = 1.234 s: bogie2.theta is nan".
 * The caller frees the record with sim_result_free. */
int sim_run(const Vehicle *v, const Road *r, const SimOptions *o, SimResult *res,
            char *err, size_t errlen);
void sim_result_free(SimResult *res);

#endif
