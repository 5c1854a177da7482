/* sim.c — the integration loop.  Fast path: hand-written classic RK4 with a
 * fixed step (4 right-hand sides per step).  Adaptive path: GSL's rkf45, rkck
 * or rk8pd driven by gsl_odeiv2_evolve_apply with rtol/atol, stepping to each
 * sample time exactly (no dense interpolation).  Samples are taken at
 * t = j*out_dt; for RK4 a sample on the step grid uses the state there, and
 * one between grid points is reached by a separate partial RK4 step from the
 * last grid point, which leaves the trajectory itself unchanged. */
#include "sim.h"
#include "stability.h"
#include "interrupt.h"
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#define POLL_EVERY 100
#define BLOWUP 1e6
#define CHUNK_ALIGN ((size_t)SIM_CHUNK_BYTES)
#define MAX_WORK 1e9        /* samples per run */

const char *const sim_method_names[SIM_NMETHODS] = { "rk4", "rkf45", "rkck", "rk8pd" };
const char *const sim_cover_names[3] = { "auto", "road", "event" };
#define PROGRESS_EVERY 1000 /* steps between progress calls */

void sim_options_default(SimOptions *o)
{
    o->speed = NAN;
    o->warmup = o->duration = o->distance = NAN;
    o->method = SIM_RK4;
    o->dt = NAN;
    o->rtol = 1e-6;
    o->atol = 1e-9;
    o->out_dt = 1e-3;
    o->unchecked_dt = 0;
    o->y0 = NULL;
    o->on_sample = NULL;
    o->record_every = NAN;
    o->cover = SIM_COVER_AUTO;
    o->npoint = 0;
    o->progress = NULL;
    o->progress_ctx = NULL;
    o->sample_ctx = NULL;
    o->record = 1;
}

void sim_result_free(SimResult *res)
{
    free(res->wheel);
    res->wheel = res->axle = NULL;
    res->susp = NULL;
    SimRecord *r = &res->rec;
    for (size_t i = 0; i < r->nchunks; i++) free(r->chunk[i]);
    free(r->chunk);
    memset(r, 0, sizeof *r);
}

/* per-run working state: everything the loop touches, on the caller's stack */
/* a point's vertical acceleration: sum of coef * (second derivative of dof) */
typedef struct PointRow {
    int n, dof[3];
    double coef[3];
    double sa2, sw2, sw4, peak;   /* sums of a^2, aw^2, aw^4; max |a| */
    WkFilter wk;
} PointRow;

typedef struct Run {
    const Model *m;
    int n, ntyre, nsusp;       /* state size, tyres, suspension links */
    Metrics met;
    SimRecord *rec;
    int record;
    long nrhs;
    const double *y0;          /* initial state, or NULL: at rest */
    void (*on_sample)(void *ctx, double t, const double *FT, const double *D, const double *y);
    void *sample_ctx;
    size_t stride, nsamp;      /* samples per recorded row; samples taken */
    int npoint;
    PointRow pt[SIM_MAXPOINT];
    const SimOptions *o;       /* for the progress callback */
    const SimResult *res;
} Run;

static int record_row(SimRecord *r, const Run *run, double t, const double *FT, const double *D, const double *y,
                      const double *acc)
{
    size_t ncol = (size_t)r->ncol;
    if (r->n == r->nchunks * r->chunk_rows) {
        if (r->nchunks == r->cap) {
            size_t cap = r->cap ? 2 * r->cap : 16;
            double **c = realloc(r->chunk, cap * sizeof *c);
            if (!c) return -1;
            r->chunk = c;
            r->cap = cap;
        }
        /* one chunk is one 2 MiB huge page: page faults on first touch
         * otherwise cost as much as the integration (measured in a VM) */
        size_t bytes = SIM_CHUNK_BYTES;
        void *c = NULL;
        if (posix_memalign(&c, CHUNK_ALIGN, bytes) != 0) return -1;
#ifdef MADV_HUGEPAGE
        madvise(c, bytes, MADV_HUGEPAGE);
#endif
        r->chunk[r->nchunks] = c;
        r->nchunks++;
    }
    double *row = r->chunk[r->n / r->chunk_rows] + (r->n % r->chunk_rows) * ncol;
    row[0] = t;
    memcpy(row + 1, FT, (size_t)run->ntyre * sizeof(double));
    memcpy(row + 1 + run->ntyre, D, (size_t)run->nsusp * sizeof(double));
    memcpy(row + 1 + run->ntyre + run->nsusp, y, (size_t)(run->n / 2) * sizeof(double));
    if (run->npoint) memcpy(row + 1 + run->ntyre + run->nsusp + run->n / 2, acc, (size_t)run->npoint * sizeof(double));
    r->n++;
    return 0;
}

/* one sample: y the state, dy its derivative (the accelerations are its
 * second half) */
static int take_sample(Run *run, double t, const double *FT, const double *D, const double *y, const double *dy)
{
    double acc[SIM_MAXPOINT];
    const double *ddq = dy + run->n / 2;
    metrics_add(&run->met, FT, D);
    if (run->on_sample) run->on_sample(run->sample_ctx, t, FT, D, y);
    for (int p = 0; p < run->npoint; p++) {
        PointRow *pr = &run->pt[p];
        double a = 0.0;
        for (int k = 0; k < pr->n; k++) a += pr->coef[k] * ddq[pr->dof[k]];
        double aw = comfort_wk_step(&pr->wk, a), aw2 = aw * aw;
        pr->sa2 += a * a;
        pr->sw2 += aw2;
        pr->sw4 += aw2 * aw2;
        if (fabs(a) > pr->peak) pr->peak = fabs(a);
        acc[p] = a;
    }
    if (run->record && run->nsamp % run->stride == 0 && record_row(run->rec, run, t, FT, D, y, acc) != 0)
        return SIM_ENOMEM;
    run->nsamp++;
    return SIM_OK;
}

/* the progress callback, if any: non-zero stops the run */
static int progress(const Run *run, double t, char *err, size_t errlen)
{
    if (!run->o->progress || run->o->progress(run->o->progress_ctx, run->res, t) == 0) return SIM_OK;
    snprintf(err, errlen, "stopped at t = %.6g s", t);
    return SIM_EINTR;
}

/* first bad coordinate of y, or -1 */
static int bad_state(const double *y, int N)
{
    for (int i = 0; i < N; i++)
        if (!(fabs(y[i]) <= BLOWUP)) return i;
    return -1;
}

static int blowup(const Vehicle *v, int i, double t, const double *y, char *err, size_t errlen)
{
    char name[2 * VEH_NAMELEN];
    vehicle_dof_name(v, i % v->ndof, name, sizeof name);
    snprintf(err, errlen, "numerical blow-up at t = %.6g s: %s%s is %g "
             "(try a smaller dt or an adaptive method)",
             t, i >= v->ndof ? "the rate of " : "", name, y[i]);
    return SIM_EBLOWUP;
}

/* one classic RK4 step of length h from (t, y) with k1 = f(t, y) given;
 * mid and end: the road at t + h/2 and t + h (the two midpoint stages share
 * one road evaluation, and the last stage's is the next step's first) */
static void rk4_step_road(Run *run, double h, const double *y, const double *k1,
                          const ModelRoad *mid, const ModelRoad *end, double *out)
{
    const int N = run->n;
    double yt[VEH_MAXSTATE], k2[VEH_MAXSTATE], k3[VEH_MAXSTATE], k4[VEH_MAXSTATE];
    if (N <= 0 || N > VEH_MAXSTATE) return;     /* never: a vehicle has 2..VEH_MAXSTATE states */
    const Model *m = run->m;
    double h2 = 0.5 * h;
    /* N is even (positions and rates): two at a time, no remainder loop */
    for (int i = 0; i < N; i += 2) { yt[i] = y[i] + h2 * k1[i]; yt[i + 1] = y[i + 1] + h2 * k1[i + 1]; }
    model_rhs_road(m, mid, yt, k2, NULL, NULL);
    for (int i = 0; i < N; i += 2) { yt[i] = y[i] + h2 * k2[i]; yt[i + 1] = y[i + 1] + h2 * k2[i + 1]; }
    model_rhs_road(m, mid, yt, k3, NULL, NULL);
    for (int i = 0; i < N; i += 2) { yt[i] = y[i] + h * k3[i]; yt[i + 1] = y[i + 1] + h * k3[i + 1]; }
    model_rhs_road(m, end, yt, k4, NULL, NULL);
    double h6 = h / 6.0;
    for (int i = 0; i < N; i += 2) {
        out[i] = y[i] + h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        out[i + 1] = y[i + 1] + h6 * (k1[i + 1] + 2.0 * (k2[i + 1] + k3[i + 1]) + k4[i + 1]);
    }
    run->nrhs += 3;
}

static void rk4_step(Run *run, double t, double h, const double *y, const double *k1, double *out)
{
    ModelRoad mid, end;
    model_road(run->m, t + 0.5 * h, &mid);
    model_road(run->m, t + h, &end);
    rk4_step_road(run, h, y, k1, &mid, &end, out);
}

static int run_rk4(Run *run, double dt, double out_dt, size_t j0, size_t j1, SimResult *res,
                   char *err, size_t errlen)
{
    const Model *m = run->m;
    const int N = run->n;
    double y[VEH_MAXSTATE] = { 0 }, k1[VEH_MAXSTATE], yn[VEH_MAXSTATE], FT[VEH_MAXTYRE], D[VEH_MAXLINK];
    if (run->y0) memcpy(y, run->y0, (size_t)N * sizeof y[0]);
    double t = 0.0, eps = 1e-9 * fmin(dt, out_dt);
    long k = 0;
    size_t j = j0;
    double ts = (double)j * out_dt;
    ModelRoad road[2], mid, *now = &road[0], *end = &road[1];
    model_road(m, t, now);
    for (;;) {
        model_rhs_road(m, now, y, k1, FT, D);
        run->nrhs++;
        /* samples in [t, t + dt): on the grid point, or by a partial step */
        while (j <= j1 && ts < t + dt - eps) {
            int st;
            if (ts <= t + eps) st = take_sample(run, ts, FT, D, y, k1);
            else {
                double ya[VEH_MAXSTATE], dya[VEH_MAXSTATE], FTa[VEH_MAXTYRE], Da[VEH_MAXLINK];
                rk4_step(run, t, ts - t, y, k1, ya);
                model_rhs(m, ts, ya, dya, FTa, Da);
                run->nrhs++;
                st = take_sample(run, ts, FTa, Da, ya, dya);
            }
            if (st != SIM_OK) { snprintf(err, errlen, "out of memory for the record"); return st; }
            j++;
            ts = (double)j * out_dt;
        }
        if (j > j1) break;
        /* the last stage runs at t + dt, the next step starts at (k+1) dt: the
         * same road when the two round alike (2 steps in 3 at dt = 1 ms; callgrind) */
        double tn = (double)(k + 1) * dt;
        model_road(m, t + 0.5 * dt, &mid);
        model_road(m, t + dt, end);
        rk4_step_road(run, dt, y, k1, &mid, end, yn);
        memcpy(y, yn, (size_t)N * sizeof y[0]);
        k++;
        ModelRoad *sw = now; now = end; end = sw;
        if (tn != t + dt) model_road(m, tn, now);
        t = tn;
        res->steps++;
        int bad = bad_state(y, N);
        if (bad >= 0) return blowup(m->veh, bad, t, y, err, errlen);
        if (k % POLL_EVERY == 0 && vrsh_interrupted()) {
            snprintf(err, errlen, "interrupted at t = %.6g s", t);
            return SIM_EINTR;
        }
        if (k % PROGRESS_EVERY == 0 && progress(run, t, err, errlen) != SIM_OK) return SIM_EINTR;
    }
    return SIM_OK;
}

static int gsl_rhs(double t, const double y[], double dydt[], void *params)
{
    Run *run = params;
    model_rhs(run->m, t, y, dydt, NULL, NULL);
    run->nrhs++;
    return GSL_SUCCESS;
}

static void errors_off(void) { gsl_set_error_handler_off(); }

static int run_adaptive(Run *run, int method, double h, double rtol, double atol, double out_dt,
                        size_t j0, size_t j1, SimResult *res, char *err, size_t errlen)
{
    static pthread_once_t once = PTHREAD_ONCE_INIT;
    pthread_once(&once, errors_off);
    const gsl_odeiv2_step_type *type = method == SIM_RKF45 ? gsl_odeiv2_step_rkf45
                                     : method == SIM_RKCK ? gsl_odeiv2_step_rkck
                                     : gsl_odeiv2_step_rk8pd;
    const size_t N = (size_t)run->n;
    gsl_odeiv2_system sys = { gsl_rhs, NULL, N, run };
    gsl_odeiv2_step *s = gsl_odeiv2_step_alloc(type, N);
    gsl_odeiv2_control *c = gsl_odeiv2_control_y_new(atol, rtol);
    gsl_odeiv2_evolve *e = gsl_odeiv2_evolve_alloc(N);
    int st = SIM_OK;
    if (!s || !c || !e) { snprintf(err, errlen, "out of memory for the stepper"); st = SIM_ENOMEM; goto done; }
    double y[VEH_MAXSTATE] = { 0 }, dy[VEH_MAXSTATE], FT[VEH_MAXTYRE], D[VEH_MAXLINK], t = 0.0;
    if (run->y0) memcpy(y, run->y0, N * sizeof y[0]);
    for (size_t j = j0; j <= j1; j++) {
        double ts = (double)j * out_dt;
        while (t < ts) {
            int gs = gsl_odeiv2_evolve_apply(e, c, s, &sys, &t, ts, &h, y);
            /* a tyre touching down is a jump in the force: steps may get
             * tiny there, so only a step lost in the rounding of t fails */
            if (gs != GSL_SUCCESS || !(h > 1e-15 * (1.0 + t))) {
                snprintf(err, errlen, "the %s stepper failed at t = %.6g s (%s, step %g s) "
                         "with rtol %g, atol %g", sim_method_names[method], t,
                         gs != GSL_SUCCESS ? gsl_strerror(gs) : "step too small", h, rtol, atol);
                st = SIM_ETOL;
                goto done;
            }
            res->steps++;
            int bad = bad_state(y, run->n);
            if (bad >= 0) { st = blowup(run->m->veh, bad, t, y, err, errlen); goto done; }
            if (res->steps % POLL_EVERY == 0 && vrsh_interrupted()) {
                snprintf(err, errlen, "interrupted at t = %.6g s", t);
                st = SIM_EINTR;
                goto done;
            }
            if (res->steps % PROGRESS_EVERY == 0 && (st = progress(run, t, err, errlen)) != SIM_OK) goto done;
        }
        model_rhs(run->m, ts, y, dy, FT, D);
        run->nrhs++;
        if (take_sample(run, ts, FT, D, y, dy) != SIM_OK) {
            snprintf(err, errlen, "out of memory for the record");
            st = SIM_ENOMEM;
            goto done;
        }
    }
done:
    if (e) gsl_odeiv2_evolve_free(e);
    if (c) gsl_odeiv2_control_free(c);
    if (s) gsl_odeiv2_step_free(s);
    return st;
}

/* flat (0 on both tracks) over the first SIM_EVENT_LEAD metres and not
 * flat everywhere: an event (a bump, a pothole, a step), where a run needs
 * no warm-up */
static int flat_lead(const Road *r)
{
    size_t i = 0;
    for (; i < r->n && (double)i * r->dx <= SIM_EVENT_LEAD; i++)
        if (r->h[0][i] != 0.0 || r->h[1][i] != 0.0) return 0;
    for (; i < r->n; i++)
        if (r->h[0][i] != 0.0 || r->h[1][i] != 0.0) return 1;
    return 0;
}

/* the points of o, resolved on vehicle v into res->point and their rows */
static int resolve_points(const Vehicle *v, const SimOptions *o, SimResult *res, PointRow *pt, double fs,
                          char *err, size_t errlen)
{
    if (o->npoint < 0 || o->npoint > SIM_MAXPOINT) {
        snprintf(err, errlen, "option 'points' must have at most %d points (got %d)", SIM_MAXPOINT, o->npoint);
        return -1;
    }
    /* the seat body: the one the front-most tyre's body hangs from (the
     * upper body of its first link), or that body itself */
    int front = 0;
    for (int t = 1; t < v->ntyre; t++) if (v->desc.tyre[t].x < v->desc.tyre[front].x) front = t;
    int tb = 0;
    for (int b = 0; b < v->desc.nbody; b++) if (strcmp(v->desc.body[b].name, v->desc.tyre[front].body) == 0) tb = b;
    int seat = tb;
    for (int l = 0; l < v->desc.nlink; l++)
        if (strcmp(v->desc.link[l].lower, v->desc.body[tb].name) == 0) {
            for (int b = 0; b < v->desc.nbody; b++)
                if (strcmp(v->desc.body[b].name, v->desc.link[l].upper) == 0) seat = b;
            break;
        }
    res->npoint = o->npoint;
    for (int p = 0; p < o->npoint; p++) {
        const SimPoint *in = &o->point[p];
        SimPoint *out = &res->point[p];
        *out = *in;
        if (!in->name[0]) { snprintf(err, errlen, "option 'points'[%d] needs a name", p + 1); return -1; }
        for (int q = 0; q < p; q++)
            if (strcmp(o->point[q].name, in->name) == 0) {
                snprintf(err, errlen, "option 'points'[%d]: the name '%s' is taken by point %d", p + 1, in->name, q + 1);
                return -1;
            }
        int b = seat;
        if (in->body[0]) {
            b = -1;
            for (int k = 0; k < v->desc.nbody; k++) if (strcmp(v->desc.body[k].name, in->body) == 0) b = k;
            if (b < 0) {
                char names[200] = "";
                for (int k = 0; k < v->desc.nbody && strlen(names) + VEH_NAMELEN + 3 < sizeof names; k++)
                    snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", k ? ", " : "", v->desc.body[k].name);
                snprintf(err, errlen, "option 'points'[%d] ('%s'): no body '%s' (bodies: %s)", p + 1, in->name, in->body, names);
                return -1;
            }
        }
        snprintf(out->body, sizeof out->body, "%s", v->desc.body[b].name);
        out->x = isnan(in->x) ? v->desc.tyre[front].x : in->x;
        out->y = isnan(in->y) ? 0.0 : in->y;
        if (!isfinite(out->x) || !isfinite(out->y)) {
            snprintf(err, errlen, "option 'points'[%d] ('%s'): x and y must be finite numbers (m)", p + 1, in->name);
            return -1;
        }
        /* w = z + (X_B - x) theta + y phi (vrsh-model(7), FRAME AND KINEMATICS) */
        double c[3] = { 1.0, v->desc.body[b].x - out->x, out->y };
        PointRow *pr = &pt[p];
        memset(pr, 0, sizeof *pr);
        for (int k = 0; k < 3; k++) {
            int i = v->body_dof[b][k];
            if (i < 0 || c[k] == 0.0) continue;
            pr->dof[pr->n] = i;
            pr->coef[pr->n] = c[k];
            pr->n++;
        }
        comfort_wk_init(&pr->wk, fs);
    }
    return 0;
}

int sim_ncol(const SimResult *res)
{
    return res->veh ? vehicle_ncol(res->veh) + res->npoint : 0;
}

const char *sim_column(const SimResult *res, int col, char *buf, size_t len)
{
    int nv = vehicle_ncol(res->veh);
    if (col < nv) return vehicle_column(res->veh, col, buf, len);
    snprintf(buf, len, "A%s", res->point[col - nv].name);
    return buf;
}

int sim_column_index(const SimResult *res, const char *name)
{
    char buf[VEH_NAMELEN * 2];
    int nc = sim_ncol(res);
    for (int c = 0; c < nc; c++)
        if (strcmp(sim_column(res, c, buf, sizeof buf), name) == 0) return c;
    return -1;
}

static int invalid(char *err, size_t errlen, const char *opt, const char *rule, double got)
{
    snprintf(err, errlen, "option '%s' must be %s (got %g)", opt, rule, got);
    return SIM_EINVAL;
}

int sim_run(const Vehicle *veh, const Road *r, const SimOptions *o, SimResult *res,
            char *err, size_t errlen)
{
    memset(res, 0, sizeof *res);
    Model m;
    model_init(&m, veh, r, o->speed);
    double v = o->speed;
    if (!(v > 0.0) || !isfinite(v)) return invalid(err, errlen, "speed", "> 0 m/s", v);
    if (o->method < 0 || o->method >= SIM_NMETHODS) {
        snprintf(err, errlen, "unknown method %d", o->method);
        return SIM_EINVAL;
    }
    double dt = o->dt;
    if (isnan(dt)) dt = o->method == SIM_RK4 ? 1e-3 : 1e-4;
    if (!(dt > 0.0) || !isfinite(dt)) return invalid(err, errlen, "dt", "> 0 s", dt);
    if (!(o->out_dt > 0.0) || !isfinite(o->out_dt)) return invalid(err, errlen, "out_dt", "> 0 s", o->out_dt);
    if (o->method != SIM_RK4) {
        if (!(o->rtol > 0.0 && o->rtol < 1.0)) return invalid(err, errlen, "rtol", "in (0, 1)", o->rtol);
        if (!(o->atol >= 0.0) || !isfinite(o->atol)) return invalid(err, errlen, "atol", ">= 0", o->atol);
    }
    double d5 = veh->xlast - veh->x0;
    if (r && road_length(r) < d5) {
        snprintf(err, errlen, "the road (%g m) is shorter than the truck (%g m from the front-most to the "
                 "rear-most tyre)", road_length(r), d5);
        return SIM_EINVAL;
    }
    double tend;
    if (!isnan(o->duration) && !isnan(o->distance)) {
        snprintf(err, errlen, "give option 'duration' or 'distance', not both");
        return SIM_EINVAL;
    } else if (!isnan(o->duration)) {
        if (!(o->duration > 0.0) || !isfinite(o->duration))
            return invalid(err, errlen, "duration", "> 0 s", o->duration);
        tend = o->duration;
    } else if (!isnan(o->distance)) {
        if (!(o->distance > 0.0) || !isfinite(o->distance))
            return invalid(err, errlen, "distance", "> 0 m", o->distance);
        tend = o->distance / v;
    } else {
        tend = NAN;                           /* by what the run covers, below */
    }
    if (o->cover < SIM_COVER_AUTO || o->cover > SIM_COVER_EVENT) {
        snprintf(err, errlen, "unknown cover %d", o->cover);
        return SIM_EINVAL;
    }
    int cover = o->cover != SIM_COVER_AUTO ? o->cover : r && flat_lead(r) ? SIM_COVER_EVENT : SIM_COVER_ROAD;
    if (isnan(o->duration) && isnan(o->distance)) {
        if (!r) {
            snprintf(err, errlen, "a flat run needs option 'duration' or 'distance'");
            return SIM_EINVAL;
        }
        /* road: the front-most tyre reaches the road's end; event: the
         * rear-most tyre does, and 2 s more let every axle settle */
        tend = cover == SIM_COVER_EVENT ? (road_length(r) + d5) / v + 2.0 : road_length(r) / v;
    }
    double warm = !isnan(o->warmup) ? o->warmup : cover == SIM_COVER_EVENT ? 0.0 : d5 / v + 2.0;
    if (!(warm >= 0.0) || !isfinite(warm)) return invalid(err, errlen, "warmup", ">= 0 s", warm);
    if (warm >= tend) {
        /* the speed as the user gave it (km/h), not the core's m/s; and
         * what to set */
        snprintf(err, errlen, "the warm-up (%g s) is not shorter than the run (%g s = %g m at %g km/h)%s: "
                 "set a shorter 'warmup', a longer 'duration' or 'distance' (or road)%s",
                 warm, tend, tend * v, v * 3.6, isnan(o->warmup) ? " (the default warm-up: the rear-most tyre 2 s on the road)" : "",
                 cover == SIM_COVER_EVENT ? "" : ", or cover = \"event\" (from the start until every axle has "
                 "passed the road's end)");
        return SIM_EINVAL;
    }
    /* a tiny fixed step would run for days (Ctrl-C is the only way out) */
    if (o->method == SIM_RK4 && tend / dt > 1e9)
        return invalid(err, errlen, "dt", "larger: over 1e9 RK4 steps", dt);
    /* RK4 past the friction mode's stability limit does not blow up (tanh
     * bounds the unstable mode) but spoils the factors without a sign:
     * refuse such steps (stability.c: 0.2 ms for a new truck, then cached) */
    if (o->method == SIM_RK4 && !o->unchecked_dt) {
        Stability sb;
        if (stability_rk4(veh, &sb, err, errlen) != 0) return SIM_EINVAL;
        if (dt > sb.dt_max) {
            char coord[2 * VEH_NAMELEN];
            vehicle_dof_name(veh, sb.dof, coord, sizeof coord);
            snprintf(err, errlen, "option 'dt' must be <= %.4g s for rk4 with this truck (got %g): "
                     "its fastest mode (%s, eigenvalue %.5g 1/s, the smoothed friction at rest) is "
                     "unstable past that step; use a smaller dt or an adaptive method",
                     sb.dt_max, dt, coord, sb.lambda_re);
            return SIM_EINVAL;
        }
    }
    /* sample indices j0..j1: j*out_dt in [warm, tend] */
    double jf0 = ceil(warm / o->out_dt - 1e-9), jf1 = floor(tend / o->out_dt + 1e-9);
    if (jf1 < jf0) {
        snprintf(err, errlen, "no sample between the warm-up (%g s) and the end (%g s) with out_dt %g s",
                 warm, tend, o->out_dt);
        return SIM_EINVAL;
    }
    /* runs that could never finish or never fit: refuse them up front */
    if (jf1 - jf0 + 1 > MAX_WORK) {
        snprintf(err, errlen, "option 'out_dt' is too small for this run: over 1e9 samples (got %g)", o->out_dt);
        return SIM_EINVAL;
    }
    /* the record's rows: every stride-th sample */
    size_t stride = 1;
    if (!isnan(o->record_every)) {
        double k = floor(o->record_every / o->out_dt + 0.5);
        if (!(o->record_every > 0.0) || !isfinite(o->record_every) || k < 1
            || fabs(k * o->out_dt - o->record_every) > 1e-9 * o->record_every) {
            snprintf(err, errlen, "option 'record.every' must be a multiple of out_dt (%g s) (got %g)",
                     o->out_dt, o->record_every);
            return SIM_EINVAL;
        }
        stride = (size_t)k;
    }
    Run run = { &m, veh->nstate, veh->ntyre, veh->nsusp, { 0 }, &res->rec, o->record, 0, o->y0,
                o->on_sample, o->sample_ctx, stride, 0, 0, { { 0 } }, o, res };
    if (resolve_points(veh, o, res, run.pt, 1.0 / o->out_dt, err, errlen) != 0) return SIM_EINVAL;
    run.npoint = res->npoint;
    int ncol = vehicle_ncol(veh) + res->npoint;
    double rows = floor((jf1 - jf0) / (double)stride) + 1;
    double need = rows * (double)((size_t)ncol * sizeof(double));
    double mem = (double)sysconf(_SC_PHYS_PAGES) * (double)sysconf(_SC_PAGESIZE);
    if (o->record && mem > 0 && need > 0.5 * mem) {
        snprintf(err, errlen, "the record would need %.3g GB (%.0f rows), more than half of the "
                 "memory (%.3g GB): use record = false, record = {every = ...} or a larger out_dt",
                 need / 1e9, rows, mem / 1e9);
        return SIM_EINVAL;
    }
    size_t j0 = (size_t)jf0, j1 = (size_t)jf1;
    /* the plan, for the progress callback */
    res->veh = veh;
    res->out_dt = o->out_dt;
    res->cover = cover;
    res->rec_stride = stride;
    res->rec_bytes = o->record ? need : 0.0;
    res->speed = v;
    res->warmup = warm;
    res->duration = tend;
    res->distance = v * tend;
    if (o->progress && o->progress(o->progress_ctx, res, 0.0) != 0) {
        snprintf(err, errlen, "stopped at t = 0 s");
        return SIM_EINTR;
    }
    res->rec.ncol = ncol;
    res->rec.chunk_rows = SIM_CHUNK_BYTES / ((size_t)ncol * sizeof(double));
    res->veh = veh;
    res->nwheel = veh->ntyre;
    res->naxle = veh->naxle;
    res->nsusp = veh->nsusp;
    /* one block: wheels, axles, then the suspension entries */
    size_t nfs = (size_t)(veh->ntyre + veh->naxle);
    res->wheel = calloc(nfs * sizeof(ForceStats) + (size_t)veh->nsusp * sizeof(SuspStats) + 1, 1);
    if (!res->wheel || metrics_init(&run.met, veh) != 0) {
        sim_result_free(res);
        snprintf(err, errlen, "out of memory for the statistics");
        return SIM_ENOMEM;
    }
    res->axle = res->wheel + veh->ntyre;
    res->susp = (SuspStats *)(void *)(res->wheel + nfs);
    int st = o->method == SIM_RK4
        ? run_rk4(&run, dt, o->out_dt, j0, j1, res, err, errlen)
        : run_adaptive(&run, o->method, dt, o->rtol, o->atol, o->out_dt, j0, j1, res, err, errlen);
    if (st == SIM_OK) {
        metrics_result(&run.met, res->wheel, res->axle, res->susp);
        for (int p = 0; p < res->npoint; p++) {
            const PointRow *pr = &run.pt[p];
            double n = (double)run.nsamp;
            res->pstat[p].rms = n > 0 ? sqrt(pr->sa2 / n) : NAN;
            res->pstat[p].aw = n > 0 ? sqrt(pr->sw2 / n) : NAN;
            res->pstat[p].peak = n > 0 ? pr->peak : NAN;
            res->pstat[p].vdv = n > 0 ? pow(pr->sw4 * o->out_dt, 0.25) : NAN;
        }
        res->speed = v;
        res->warmup = warm;
        res->duration = tend;
        res->distance = v * tend;
        res->t_first = (double)j0 * o->out_dt;
        res->t_last = (double)j1 * o->out_dt;
        res->samples = run.met.n;
        res->nrhs = run.nrhs;
        res->method = o->method;
        res->dt = dt;
        res->rtol = o->rtol;
        res->atol = o->atol;
        res->out_dt = o->out_dt;
    } else {
        sim_result_free(res);
    }
    metrics_free(&run.met);
    return st;
}
