/* model.h — the right-hand side of the equations of motion of any vehicle
 * (vrsh-model(7), FORCES and EQUATIONS OF MOTION): loops over the compiled
 * links and tyres of a Vehicle (vehicle.h), in model.c; the road under the
 * tyres (model_road*) in model_road.c.  Plain C, reentrant: a Model is
 * read-only during a run and may be shared between threads. */
#ifndef VRSH_MODEL_H
#define VRSH_MODEL_H
#include <stddef.h>
#include "road.h"
#include "vehicle.h"

typedef struct Model {
    const Vehicle *veh;
    const Road *road;        /* NULL: flat road */
    double v;                /* speed, m/s */
} Model;

/* The constants of vehicle veh on road r (NULL: flat) at speed v (m/s). */
void model_init(Model *m, const Vehicle *veh, const Road *r, double v);

/* dy = f(t, y) for the state y = [q, qdot] (veh->nstate values).  When FT
 * is not NULL it receives the total force of every tyre (N, >= 0); when D is
 * not NULL the dynamic compression of every suspension link (m). */
void model_rhs(const Model *m, double t, const double *y, double *dy, double *FT, double *D);

/* model_rhs in two parts, for integrators that evaluate several states at
 * one time (RK4's two midpoint stages, the last stage and the next step's
 * first): the road under every tyre at t (height r, rate rd), then the
 * right-hand side on it.  Together they give model_rhs's result bit for bit.
 * y, dy, FT and D must not overlap. */
typedef struct ModelRoad { double r[VEH_MAXTYRE], rd[VEH_MAXTYRE]; } ModelRoad;
void model_road(const Model *m, double t, ModelRoad *in);
void model_rhs_road(const Model *m, const ModelRoad *in, const double *restrict y, double *restrict dy,
                    double *restrict FT, double *restrict D);

/* model_rhs_road for the state interleaved, yi = [q_0, qdot_0, q_1, qdot_1,
 * ...], and dy in the same layout: the same values bit for bit, in fewer
 * instructions (a DOF's q and qdot are one load), for sim.c's RK4 loop */
void model_rhs_road_il(const Model *m, const ModelRoad *in, const double *restrict yi, double *restrict dy,
                       double *restrict FT, double *restrict D);
/* y = [q, qdot] of v to the interleaved layout yi and back (y and yi apart) */
void model_interleave(const Vehicle *v, const double *y, double *yi);
void model_deinterleave(const Vehicle *v, const double *yi, double *y);

/* model_road's values written to r[k * stride] and rd[k * stride] for tyre k:
 * stride 1 is a ModelRoad's layout, LANES one lane of lanes.h's LaneRoad */
void model_road_strided(const Model *m, double t, double *r, double *rd, ptrdiff_t stride);
/* model_road at ta into a and at tb into b (an RK4 step's midpoint and
 * end), the same values, in fewer instructions than two calls */
void model_road2(const Model *m, double ta, double tb, ModelRoad *a, ModelRoad *b);

/* The friction's smoothed sign, tanh to 2.3e-16 (vrsh-model(7), NUMERICS). */
double model_tanh(double x);
/* Its exponential, e^-2a for 0 <= a <= 20 to 3.9e-16 relative (for the tests). */
double model_exp_m2(double a);

#endif
