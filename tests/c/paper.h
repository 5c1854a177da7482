/* paper.h — the paper's truck (a Truck of parameters) as the compiled
 * vehicle the core runs, for the C tests: paper_sim_run and paper_model
 * take a Truck.  Vehicles made by paper_model live until the test exits. */
#ifndef VRSH_TEST_PAPER_H
#define VRSH_TEST_PAPER_H
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model.h"
#include "sim.h"
#include "truck.h"
#include "vehicle.h"

enum { PAPER_NCOL = 1 + PAPER_NWHEEL + PAPER_NSUSP + PAPER_NDOF };
static const char *const paper_wheel_names[PAPER_NWHEEL] = {
    "1L", "1R", "2L", "2R", "3L", "3R", "4L", "4R", "5L", "5R"
};

static inline Vehicle *paper_vehicle(const Truck *t, char *err, size_t len)
{
    if (truck_validate(t, err, len) != 0) return NULL;
    VehDesc *d = malloc(sizeof *d);
    if (!d) { snprintf(err, len, "out of memory"); return NULL; }
    truck_describe(t, d);
    Vehicle *v = vehicle_new(d, err, len);
    free(d);
    return v;
}

/* sim_run on truck t; the vehicle is dropped after the run (res->veh NULL) */
static inline int paper_sim_run(const Truck *t, const Road *r, const SimOptions *o, SimResult *res,
                                char *err, size_t len)
{
    Vehicle *v = paper_vehicle(t, err, len);
    if (!v) { memset(res, 0, sizeof *res); return SIM_EINVAL; }
    int st = sim_run(v, r, o, res, err, len);
    res->veh = NULL;
    vehicle_unref(v);
    return st;
}

static Vehicle *paper_pool[256];
static int paper_npool;
static pthread_mutex_t paper_lock = PTHREAD_MUTEX_INITIALIZER;
static inline void paper_pool_free(void)
{
    for (int i = 0; i < paper_npool; i++) vehicle_unref(paper_pool[i]);
    paper_npool = 0;
}

/* model_init on truck t; 0, or -1 with a message */
static inline int paper_model(Model *m, const Truck *t, const Road *r, double v, char *err, size_t len)
{
    Vehicle *veh = paper_vehicle(t, err, len);
    if (!veh) return -1;
    pthread_mutex_lock(&paper_lock);
    if (paper_npool == 0) atexit(paper_pool_free);
    if (paper_npool < 256) paper_pool[paper_npool++] = veh;
    pthread_mutex_unlock(&paper_lock);
    model_init(m, veh, r, v);
    return 0;
}
#endif
