/* sim.c — the integration loop.  Fast path: hand-written classic RK4 with a
 * fixed step (4 right-hand sides per step).  Adaptive path: GSL's rkf45, rkck
 * or rk8pd driven by gsl_odeiv2_evolve_apply with rtol/atol, stepping to each
 * sample time exactly (no dense interpolation).  Samples are taken at
 * t = j*out_dt; for RK4 a sample on the step grid uses the state there, and
 * one between grid points is reached by a separate partial RK4 step from the
 * last grid point, which leaves the trajectory itself unchanged. */
#include "sim_run.h"
#include "vmath.h"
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

#define CHUNK_ALIGN ((size_t)SIM_CHUNK_BYTES)
#define MAX_WORK 1e9        /* samples per run */

const char *const sim_method_names[SIM_NMETHODS] = { "rk4", "rkf45", "rkck", "rk8pd" };
const char *const sim_cover_names[3] = { "auto", "road", "event" };
#define PROGRESS_EVERY 1000 /* steps between progress calls: a multiple of SIM_POLL_EVERY */
typedef char progress_on_a_poll[PROGRESS_EVERY % SIM_POLL_EVERY == 0 ? 1 : -1];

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
    o->on_sample_y = 1;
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

static int record_row(SimRecord *r, const SimRun *s, double t, const double *FT, const double *D, const double *y,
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
    int npoint = s->res->npoint;
    row[0] = t;
    memcpy(row + 1, FT, (size_t)s->ntyre * sizeof(double));
    memcpy(row + 1 + s->ntyre, D, (size_t)s->nsusp * sizeof(double));
    memcpy(row + 1 + s->ntyre + s->nsusp, y, (size_t)(s->n / 2) * sizeof(double));
    if (npoint) memcpy(row + 1 + s->ntyre + s->nsusp + s->n / 2, acc, (size_t)npoint * sizeof(double));
    r->n++;
    return 0;
}

/* one sample but its statistics (fed already): y the state, dy its
 * derivative (the accelerations are its second half) */
static int sample_rest(SimRun *s, double t, const double *FT, const double *D, const double *y, const double *dy)
{
    double acc[SIM_MAXPOINT];
    const double *ddq = dy + s->n / 2;
    if (s->o->on_sample) s->o->on_sample(s->o->sample_ctx, t, FT, D, s->o->on_sample_y ? y : NULL);
    for (int p = 0; p < s->res->npoint; p++) {
        PointRow *pr = &s->pt[p];
        double a = 0.0;
        for (int k = 0; k < pr->n; k++) a += pr->coef[k] * ddq[pr->dof[k]];
        double aw = comfort_wk_step(&pr->wk, a), aw2 = aw * aw;
        pr->sa2 += a * a;
        pr->sw2 += aw2;
        pr->sw4 += aw2 * aw2;
        if (fabs(a) > pr->peak) pr->peak = fabs(a);
        acc[p] = a;
    }
    if (s->o->record && s->nsamp % s->stride == 0 && record_row(&s->res->rec, s, t, FT, D, y, acc) != 0) {
        snprintf(s->err, s->errlen, "out of memory for the record");
        return SIM_ENOMEM;
    }
    s->nsamp++;
    return SIM_OK;
}

/* one sample */
static int take_sample(SimRun *s, double t, const double *FT, const double *D, const double *y, const double *dy)
{
    metrics_add(&s->met, FT, D);
    return sample_rest(s, t, FT, D, y, dy);
}

/* the progress callback, if any: non-zero stops the run */
static int progress(const SimRun *s, double t)
{
    if (!s->o->progress || s->o->progress(s->o->progress_ctx, s->res, t) == 0) return SIM_OK;
    snprintf(s->err, s->errlen, "stopped at t = %.6g s", t);
    return SIM_EINTR;
}

/* sim_blown (sim_run.h): off the hot paths (the RK4 loops take the same
 * truth in their last pass: rk4_sum, lanes_rk4); the adaptive steppers'
 * check of each accepted step.  |a| <= SIM_BLOWUP is false for a NaN too. */
int sim_blown(const double *y, size_t n)
{
    int bad = 0;
    for (size_t i = 0; i < n; i++)
        if (!(fabs(y[i]) <= SIM_BLOWUP)) bad |= 1 << (i & 3);
    return bad;
}

/* after an accepted step to t: a bad coordinate of y ends the run with a
 * blow-up (the first one named); every SIM_POLL_EVERY steps Ctrl-C, every
 * PROGRESS_EVERY the progress callback */
int sim_stepped(SimRun *s, long steps, double t, const double *y)
{
    if (y && sim_blown(y, (size_t)s->n))
        for (int i = 0; i < s->n; i++) {
            if (fabs(y[i]) <= SIM_BLOWUP) continue;
            const Vehicle *v = s->m.veh;
            char name[2 * VEH_NAMELEN];
            vehicle_dof_name(v, i % v->ndof, name, sizeof name);
            snprintf(s->err, s->errlen, "numerical blow-up at t = %.6g s: %s%s is %g "
                     "(try a smaller dt or an adaptive method)",
                     t, i >= v->ndof ? "the rate of " : "", name, y[i]);
            return SIM_EBLOWUP;
        }
    if (steps % SIM_POLL_EVERY == 0 && vrsh_interrupted()) {
        snprintf(s->err, s->errlen, "interrupted at t = %.6g s", t);
        return SIM_EINTR;
    }
    if (steps % PROGRESS_EVERY == 0) return progress(s, t);
    return SIM_OK;
}

/* RK4's combinations, element by element, four at a time in a vector (the
 * same operation on each element as one at a time, so the same values):
 * out = y + a k, and the final weighted sum.  Inlined into rk4_step's
 * clones, rk4_step_road and rk4_step_road_il (AVX2 where the CPU has it),
 * loops unrolled by two: a call and the loop's own count were a fifth of
 * them (callgrind). */

VMATH_INLINE void rk4_stage(int N, double a, const double *restrict y, const double *restrict k,
                            double *restrict out)
{
    int i = 0;
#pragma GCC unroll 2
    for (; i + VW <= N; i += VW) vstore(out + i, vload(y + i) + a * vload(k + i));
    for (; i < N; i++) out[i] = y[i] + a * k[i];
}

/* the weighted sum, and in the same pass sim_blown's truth on it: non-zero
 * when a coordinate of out fails |x| <= SIM_BLOWUP (past it, or NaN).  A
 * lane's flag keeps the last failing magnitude (> SIM_BLOWUP or NaN,
 * never 0), written as sel_gt is, a compare and a blend per vector */
VMATH_INLINE int rk4_sum(int N, double h6, const double *restrict y, const double *restrict k1,
                         const double *restrict k2, const double *restrict k3, const double *restrict k4,
                         double *restrict out)
{
    const vbits mag = VMATH_4(0x7fffffffffffffffULL);
    vlane bad = splat(0.0);
    int i = 0, any = 0;
#pragma GCC unroll 2
    for (; i + VW <= N; i += VW) {
        vlane o = vload(y + i) + h6 * (vload(k1 + i) + 2.0 * (vload(k2 + i) + vload(k3 + i)) + vload(k4 + i));
        vstore(out + i, o);
        vlane a = (vlane)((vbits)o & mag);
        for (int l = 0; l < VW; l++) bad[l] = a[l] <= SIM_BLOWUP ? bad[l] : a[l];
    }
    for (; i < N; i++) {
        out[i] = y[i] + h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        any |= !(fabs(out[i]) <= SIM_BLOWUP);
    }
    for (int l = 0; l < VW; l++) any |= bad[l] != 0.0;
    return any;
}

/* one classic RK4 step of length h from y with k1 = f(t, y) given;
 * mid and end: the road at t + h/2 and at the step's end ((k+1) dt for a
 * full step, whose road is the next step's first; t + (ts - t) for the
 * partial step to a sample; the two midpoint stages share one road).
 * Non-zero when sim_blown would find a bad coordinate in out.  il: the
 * states interleaved (model_rhs_road_il); the combinations, element by
 * element, are the same in either layout. */
VMATH_INLINE int rk4_step(SimRun *s, double h, const double *y, const double *k1, const ModelRoad *mid,
                          const ModelRoad *end, double *out, const int il)
{
    const int N = s->n;
    double yt[VEH_MAXSTATE], k2[VEH_MAXSTATE], k3[VEH_MAXSTATE], k4[VEH_MAXSTATE];
    if (N <= 0 || N > VEH_MAXSTATE) return 0;     /* never: a vehicle has 2..VEH_MAXSTATE states */
    const Model *m = &s->m;
    void (*const f)(const Model *, const ModelRoad *, const double *restrict, double *restrict,
                    double *restrict, double *restrict) = il ? model_rhs_road_il : model_rhs_road;
    rk4_stage(N, 0.5 * h, y, k1, yt);
    f(m, mid, yt, k2, NULL, NULL);
    rk4_stage(N, 0.5 * h, y, k2, yt);
    f(m, mid, yt, k3, NULL, NULL);
    rk4_stage(N, h, y, k3, yt);
    f(m, end, yt, k4, NULL, NULL);
    s->res->nrhs += 3;
    return rk4_sum(N, h / 6.0, y, k1, k2, k3, k4, out);
}
VMATH_CLONES static int rk4_step_road(SimRun *s, double h, const double *y, const double *k1,
                                      const ModelRoad *mid, const ModelRoad *end, double *out)
{
    return rk4_step(s, h, y, k1, mid, end, out, 0);
}
VMATH_CLONES static int rk4_step_road_il(SimRun *s, double h, const double *y, const double *k1,
                                         const ModelRoad *mid, const ModelRoad *end, double *out)
{
    return rk4_step(s, h, y, k1, mid, end, out, 1);
}

void sim_rk4_start(SimRun *s, double *y)
{
    memset(y, 0, (size_t)s->n * sizeof y[0]);
    if (s->o->y0) memcpy(y, s->o->y0, (size_t)s->n * sizeof y[0]);
    s->t = 0.0;
    s->k = 0;
    s->poll = SIM_POLL_EVERY;
    s->j = s->j0;
    s->ts = (double)s->j * s->res->out_dt;
}

/* samples in [t, t + dt): on the grid point, or by a partial step from it
 * (which leaves the trajectory itself unchanged) */
int sim_rk4_samples(SimRun *s, const double *y, const double *k1, const double *FT, const double *D, int *over)
{
    const double t = s->t, eps = s->eps;
    while (sim_rk4_due(s)) {
        int st;
        double ts = s->ts;
        if (ts <= t + eps) st = take_sample(s, ts, FT, D, y, k1);
        else {
            double ya[VEH_MAXSTATE], dya[VEH_MAXSTATE], FTa[VEH_MAXTYRE], Da[VEH_MAXLINK];
            ModelRoad mid, end;
            model_road2(&s->m, t + 0.5 * (ts - t), t + (ts - t), &mid, &end);
            rk4_step_road(s, ts - t, y, k1, &mid, &end, ya);
            model_rhs(&s->m, ts, ya, dya, FTa, Da);
            s->res->nrhs++;
            st = take_sample(s, ts, FTa, Da, ya, dya);
        }
        if (st != SIM_OK) return st;
        (void)sim_rk4_next_sample(s);
    }
    *over = s->j > s->j1;
    return SIM_OK;
}

int sim_rk4_took_sample(SimRun *s, const double *y, const double *k1, const double *FT, const double *D,
                        int *over)
{
    int st = sample_rest(s, s->ts, FT, D, y, k1);
    if (st != SIM_OK) return st;
    *over = sim_rk4_next_sample(s);
    return SIM_OK;
}

/* The one-run RK4 loop.  Its states are interleaved (model_rhs_road_il:
 * 6 % fewer instructions per right-hand side), and put back in the plain
 * layout only for what reads them: a sample that reads y or k1, and a
 * blow-up's message. */
static int run_rk4(SimRun *s)
{
    const Model *m = &s->m;
    const Vehicle *v = m->veh;
    const double dt = s->dt;
    double ybuf[2][VEH_MAXSTATE], k1[VEH_MAXSTATE], FT[VEH_MAXTYRE], D[VEH_MAXLINK];
    double yp[VEH_MAXSTATE], kp[VEH_MAXSTATE];  /* y and k1 in the plain layout, where read */
    double *y = ybuf[0], *yn = ybuf[1];         /* the state and the next one, swapped by a step */
    ModelRoad road[2], mid, *now = &road[0], *end = &road[1];
    sim_rk4_start(s, yp);
    model_interleave(v, yp, y);
    model_road(m, s->t, now);
    for (;;) {
        int st, over, need;
        model_rhs_road_il(m, now, y, k1, FT, D);
        s->res->nrhs++;
        /* the common step (one sample on the grid that only the statistics
         * read, or none) without sim_rk4_samples' loop */
        if ((need = sim_rk4_needs(s)) == SIM_NEED_ANY) {
            metrics_add(&s->met, FT, D);
            over = sim_rk4_took(s);
        } else if (!need) over = s->j > s->j1;
        else {
            if (need & SIM_NEED_Y) model_deinterleave(v, y, yp);
            if (need & SIM_NEED_K1) model_deinterleave(v, k1, kp);
            if ((st = sim_rk4_samples(s, yp, kp, FT, D, &over)) != SIM_OK) return st;
        }
        if (over) break;
        /* the last stage runs at the next step's time (k+1) dt, not at t + dt
         * (which rounds otherwise in one step in three at dt = 1 ms): its road
         * is the next step's first */
        double t = s->t, tn = sim_rk4_next_t(s);
        model_road2(m, t + 0.5 * dt, tn, &mid, end);   /* both in one pass */
        int bad = rk4_step_road_il(s, dt, y, k1, &mid, end, yn);   /* sim_blown's truth on yn */
        double *ysw = y; y = yn; yn = ysw;
        ModelRoad *sw = now; now = end; end = sw;
        if (bad) model_deinterleave(v, y, yp);
        if ((st = sim_rk4_stepped_to(s, tn, bad ? yp : NULL)) != SIM_OK) return st;
    }
    return SIM_OK;
}

static int gsl_rhs(double t, const double y[], double dydt[], void *params)
{
    SimRun *s = params;
    model_rhs(&s->m, t, y, dydt, NULL, NULL);
    s->res->nrhs++;
    return GSL_SUCCESS;
}

static void errors_off(void) { gsl_set_error_handler_off(); }

static int run_adaptive(SimRun *s)
{
    static pthread_once_t once = PTHREAD_ONCE_INIT;
    pthread_once(&once, errors_off);
    const int method = s->o->method;
    const double rtol = s->o->rtol, atol = s->o->atol, out_dt = s->res->out_dt;
    double h = s->dt;
    const gsl_odeiv2_step_type *type = method == SIM_RKF45 ? gsl_odeiv2_step_rkf45
                                     : method == SIM_RKCK ? gsl_odeiv2_step_rkck
                                     : gsl_odeiv2_step_rk8pd;
    const size_t N = (size_t)s->n;
    gsl_odeiv2_system sys = { gsl_rhs, NULL, N, s };
    gsl_odeiv2_step *gs_step = gsl_odeiv2_step_alloc(type, N);
    gsl_odeiv2_control *c = gsl_odeiv2_control_y_new(atol, rtol);
    gsl_odeiv2_evolve *e = gsl_odeiv2_evolve_alloc(N);
    int st = SIM_OK;
    if (!gs_step || !c || !e) { snprintf(s->err, s->errlen, "out of memory for the stepper"); st = SIM_ENOMEM; goto done; }
    double y[VEH_MAXSTATE] = { 0 }, dy[VEH_MAXSTATE], FT[VEH_MAXTYRE], D[VEH_MAXLINK], t = 0.0;
    if (s->o->y0) memcpy(y, s->o->y0, N * sizeof y[0]);
    for (size_t j = s->j0; j <= s->j1; j++) {
        double ts = (double)j * out_dt;
        while (t < ts) {
            int gs = gsl_odeiv2_evolve_apply(e, c, gs_step, &sys, &t, ts, &h, y);
            /* a tyre touching down is a jump in the force: steps may get
             * tiny there, so only a step lost in the rounding of t fails */
            if (gs != GSL_SUCCESS || !(h > 1e-15 * (1.0 + t))) {
                snprintf(s->err, s->errlen, "the %s stepper failed at t = %.6g s (%s, step %g s) "
                         "with rtol %g, atol %g", sim_method_names[method], t,
                         gs != GSL_SUCCESS ? gsl_strerror(gs) : "step too small", h, rtol, atol);
                st = SIM_ETOL;
                goto done;
            }
            s->res->steps++;
            if ((st = sim_stepped(s, s->res->steps, t, y)) != SIM_OK) goto done;
        }
        model_rhs(&s->m, ts, y, dy, FT, D);
        s->res->nrhs++;
        if ((st = take_sample(s, ts, FT, D, y, dy)) != SIM_OK) goto done;
    }
done:
    if (e) gsl_odeiv2_evolve_free(e);
    if (c) gsl_odeiv2_control_free(c);
    if (gs_step) gsl_odeiv2_step_free(gs_step);
    return st;
}

int sim_integrate(SimRun *s)
{
    return s->o->method == SIM_RK4 ? run_rk4(s) : run_adaptive(s);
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

int sim_begin(SimRun *s, const Vehicle *veh, const Road *r, const SimOptions *o, SimResult *res,
              char *err, size_t errlen)
{
    memset(res, 0, sizeof *res);
    memset(s, 0, sizeof *s);
    model_init(&s->m, veh, r, o->speed);
    s->o = o;
    s->res = res;
    s->err = err;
    s->errlen = errlen;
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
        /* the run in time and distance, not speed: a caller's unit of
         * speed (km/h in Lua) is not the core's m/s; and what to set */
        snprintf(err, errlen, "the warm-up (%g s) is not shorter than the run (%g s = %g m)%s: "
                 "set a shorter 'warmup', a longer 'duration' or 'distance' (or road)%s",
                 warm, tend, tend * v, isnan(o->warmup) ? " (the default warm-up: the rear-most tyre 2 s on the road)" : "",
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
    s->n = veh->nstate;
    s->ntyre = veh->ntyre;
    s->nsusp = veh->nsusp;
    s->stride = stride;
    if (resolve_points(veh, o, res, s->pt, 1.0 / o->out_dt, err, errlen) != 0) return SIM_EINVAL;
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
    if (!res->wheel || metrics_init(&s->met, veh) != 0) {
        sim_result_free(res);
        metrics_free(&s->met);
        snprintf(err, errlen, "out of memory for the statistics");
        return SIM_ENOMEM;
    }
    res->axle = res->wheel + veh->ntyre;
    res->susp = (SuspStats *)(void *)(res->wheel + nfs);
    s->dt = dt;
    s->eps = 1e-9 * fmin(dt, o->out_dt);
    s->j0 = j0;
    s->j1 = j1;
    return SIM_OK;
}

int sim_end(SimRun *s, int st)
{
    const SimOptions *o = s->o;
    SimResult *res = s->res;
    if (st == SIM_OK) {
        metrics_result(&s->met, res->wheel, res->axle, res->susp);
        for (int p = 0; p < res->npoint; p++) {
            const PointRow *pr = &s->pt[p];
            double n = (double)s->nsamp;
            res->pstat[p].rms = n > 0 ? sqrt(pr->sa2 / n) : NAN;
            res->pstat[p].aw = n > 0 ? sqrt(pr->sw2 / n) : NAN;
            res->pstat[p].peak = n > 0 ? pr->peak : NAN;
            res->pstat[p].vdv = n > 0 ? pow(pr->sw4 * o->out_dt, 0.25) : NAN;
        }
        res->t_first = (double)s->j0 * o->out_dt;
        res->t_last = (double)s->j1 * o->out_dt;
        res->samples = s->met.n;
        res->method = o->method;
        res->dt = s->dt;
        res->rtol = o->rtol;
        res->atol = o->atol;
    } else {
        sim_result_free(res);
    }
    metrics_free(&s->met);
    return st;
}

int sim_run(const Vehicle *veh, const Road *r, const SimOptions *o, SimResult *res,
            char *err, size_t errlen)
{
    SimRun s;
    int st = sim_begin(&s, veh, r, o, res, err, errlen);
    if (st != SIM_OK) return st;
    return sim_end(&s, sim_integrate(&s));
}
