/* sim.h — one simulation run: integrate the model of model.h over a road at
 * constant speed, sample every out_dt, feed the statistics (vrsh-model(7), ASSESSMENT FACTORS) and optionally
 * record.  Reentrant and thread-safe: no globals, no Lua; the Truck and Road
 * are only read, so worker threads may share them. */
#ifndef VRSH_SIM_H
#define VRSH_SIM_H
#include <stddef.h>
#include "comfort.h"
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

/* What a run covers by default (SimOptions.cover): SIM_COVER_ROAD, the
 * paper's, from 2 s after the rear-most tyre is on the road to the front-most
 * tyre at the road's end; SIM_COVER_EVENT, from t = 0 until the rear-most
 * tyre has passed the road's end and 2 s more (every axle over the event and
 * settled); SIM_COVER_AUTO: EVENT for a road that is flat (0 on both tracks)
 * over its first SIM_EVENT_LEAD metres but not everywhere -- a bump, a
 * pothole -- ROAD otherwise (a random road, a flat one, a flat run). */
enum { SIM_COVER_AUTO, SIM_COVER_ROAD, SIM_COVER_EVENT };
extern const char *const sim_cover_names[3];      /* "auto", "road", "event" */
#define SIM_EVENT_LEAD 1.0

/* A point on a body whose vertical acceleration is recorded and weighted
 * (ride comfort): body "" is the seat body (the one the front-most tyre's
 * body hangs from, or that body itself), x NaN the front-most tyre's x,
 * y NaN 0.  sim_run resolves them into SimResult.point. */
enum { SIM_MAXPOINT = 8 };
typedef struct SimPoint {
    char name[VEH_NAMELEN], body[VEH_NAMELEN];
    double x, y;
} SimPoint;

struct SimResult;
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
    double record_every; /* s between recorded rows, a multiple of out_dt; NaN: every sample */
    int cover;         /* SIM_COVER_*: the default warm-up and end */
    int npoint;        /* acceleration points (ride comfort) */
    SimPoint point[SIM_MAXPOINT];
    int unchecked_dt;  /* 1: skip RK4's stability check (tests of the blow-up path only) */
    const double *y0;  /* initial state [q, qdot] (the vehicle's nstate values, deviations from
                        * static equilibrium), NULL: at rest; must live through the run */
    /* on_sample: when not NULL, called on the running thread with every
     * sample the statistics see (t, the tyre forces, the suspension
     * compressions, the state), e.g. to bin forces by road position */
    void (*on_sample)(void *ctx, double t, const double *FT, const double *D, const double *y);
    void *sample_ctx;
    /* 1 (the default): on_sample reads the state y; 0: it is given NULL for
     * y, and a run in lanes copies no lane's state out for it */
    int on_sample_y;
    /* progress: when not NULL, called on the running thread once the checks
     * have passed (t = 0; res holds the plan: duration, warmup, rec_bytes)
     * and then about every 1000 steps with the simulated time t; a
     * non-zero return stops the run with SIM_EINTR */
    int (*progress)(void *ctx, const struct SimResult *res, double t);
    void *progress_ctx;
} SimOptions;

/* Defaults: speed NaN (must be set), warmup/duration/distance NaN, rk4,
 * dt NaN, rtol 1e-6, atol 1e-9, out_dt 1e-3, record 1 (every sample), cover
 * auto, no points, no progress. */
void sim_options_default(SimOptions *o);

/* The record: one row per recorded sample of ncol = vehicle_ncol() + npoint
 * columns (named by sim_column): t, the tyre forces (N), the suspension
 * compressions (m), the coordinates (m, rad), the points' accelerations
 * (m/s^2, column "A<point>").  Rows live in chunks of SIM_CHUNK_BYTES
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

/* the ride comfort of one point: r.m.s. of the vertical acceleration, the
 * Wk-weighted r.m.s. aw (ISO 2631-1), the largest |a| and the vibration
 * dose value of the weighted signal (m/s^1.75), over the samples */
typedef struct PointStats { double rms, aw, peak, vdv; } PointStats;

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
    int cover;                        /* SIM_COVER_ROAD or SIM_COVER_EVENT, as run */
    size_t rec_stride;                /* samples per recorded row (record_every / out_dt) */
    double rec_bytes;                 /* the record's planned size (set before the run) */
    int npoint;
    SimPoint point[SIM_MAXPOINT];     /* resolved: body named, x and y numbers */
    PointStats pstat[SIM_MAXPOINT];
    SimRecord rec;                    /* empty unless options.record */
} SimResult;

/* Record column names: vehicle_column, then "A<point>" */
int sim_ncol(const SimResult *res);
const char *sim_column(const SimResult *res, int col, char *buf, size_t len);
int sim_column_index(const SimResult *res, const char *name);   /* -1 when unknown */

/* Run vehicle v on road r (NULL: flat, then duration or distance is needed).
 * res is overwritten; on any status but SIM_OK it holds no record and err
 * has a message without a function prefix, e.g. "option 'dt' must be > 0 s
 * (got -1)" or "numerical blow-up at t = 1.234 s: bogie2.theta is nan".
 * The caller frees the record with sim_result_free. */
int sim_run(const Vehicle *v, const Road *r, const SimOptions *o, SimResult *res,
            char *err, size_t errlen);
void sim_result_free(SimResult *res);

#endif
