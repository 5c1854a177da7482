/* truck.h — the parameters of the 5-axle tractor-semitrailer (vrsh-model(7), THE PAPER'S TRUCK),
 * their validation, the family multipliers, the closed-form static loads and
 * the axle distances (vrsh-model(7), THE PAPER'S TRUCK).  Plain C, no Lua; a Truck is plain copyable data. */
#ifndef VRSH_TRUCK_H
#define VRSH_TRUCK_H
#include <stddef.h>
#include "names.h"
#include "vehicle.h"

typedef struct Truck {
    double M1, M2, mA1, mA2, mA3;             /* masses, kg */
    double K1, C1, K2, C2, K3, C3;            /* suspension per side, N/m, N s/m */
    double KT1, KT2, KT3, KT4, KT5;           /* tyre stiffness per side, N/m */
    double CT1, CT2, CT3, CT4, CT5;           /* tyre damping per side, N s/m */
    double mu1, mu2, mu3;                     /* leaf-spring friction coefficients */
    double l1, l2, l3, l4, l6, l7, l8, l9, l10; /* lengths, m (l5 is derived) */
    double b1, b2, b3;                        /* half-tracks, m */
    double Icy, Icx, Isy, Isx;                /* sprung-body inertias, kg m^2 */
    double I1x, I2y, I2x, I3y, I3x;           /* axle / bogie inertias, kg m^2 */
    double fd1, fd2, fd3;                     /* jounce clearances, m */
    double Kbs1, Kbs2, Kbs3;                  /* bump-stop stiffness, N/m */
    double Kk, Ck, bk;                        /* fifth wheel per side: N/m, N s/m, m */
    double vmu;                               /* friction smoothing velocity, m/s */
    double g;                                 /* gravity, m/s^2 */
} Truck;

/* How a parameter is checked: > 0 (masses, inertias, stiffnesses, lengths,
 * vmu, g) or >= 0 (damping, friction, clearances). */
enum { TRUCK_POSITIVE = 0, TRUCK_NONNEG = 1 };

typedef struct TruckParam {
    const char *name;     /* vrsh-model(7), THE PAPER'S TRUCK name */
    size_t offset;        /* offsetof(Truck, name) */
    double value;         /* default */
    const char *unit;
    const char *meaning;
    int rule;             /* TRUCK_POSITIVE or TRUCK_NONNEG */
    const char *source;   /* "Tab. 1" of the paper, "assumed" or "-" */
} TruckParam;

extern const TruckParam truck_params[];
extern const int truck_nparams;

/* Static equilibrium on a flat road (vrsh-model(7), THE PAPER'S TRUCK); all loads in N. */
typedef struct TruckStatic {
    double Pk;          /* kingpin load (both sides) */
    double S[3];        /* suspension loads S1, S2, S3 (both sides) */
    double FS[5];       /* static wheel load per side, axle 1..5 at [0..4] */
    double total;       /* sum of the 10 wheel loads */
} TruckStatic;

void truck_default(Truck *t);
int truck_param_index(const char *name);          /* -1 when unknown */
static inline double *truck_param_ptr(Truck *t, int i)
{
    return (double *)((char *)t + truck_params[i].offset);
}
static inline double truck_param_get(const Truck *t, int i)
{
    return *(const double *)((const char *)t + truck_params[i].offset);
}
/* l5 = l9 - (l2 - l10): trailer CG -> drive pivot (derived, vrsh-model(7), THE PAPER'S TRUCK) */
static inline double truck_l5(const Truck *t) { return t->l9 - (t->l2 - t->l10); }

/* Is v allowed for parameter i (finite, sign rule)?  0 or -1 with err set
 * to e.g. "must be > 0 kg (got -1)". */
int truck_check_value(int i, double v, char *err, size_t errlen);

/* Static loads; 0, or -1 when P_k, S1..S3, F_S1..F_S5 are not all > 0
 * (err names the first offending load). */
int truck_static(const Truck *t, TruckStatic *s, char *err, size_t errlen);

/* Every parameter and the static loads; 0 or -1 with a message. */
int truck_validate(const Truck *t, char *err, size_t errlen);

/* The truck as a vehicle description (vrsh-model(7), THE PAPER'S TRUCK):
 * bodies tractor, trailer, axle1, bogie2, bogie3 (14 DOFs in the paper's
 * order), links 1L 1R 2L 2R 3L 3R kL kR, tyres 1L 1R ... 5R. */
void truck_describe(const Truck *t, VehDesc *d);
/* The paper truck's layout, for C code that indexes its DOFs and elements. */
enum {
    Q_ZC, Q_THC, Q_PHC, Q_ZS, Q_THS, Q_PHS, Q_Z1, Q_PH1,
    Q_Z2, Q_TH2, Q_PH2, Q_Z3, Q_TH3, Q_PH3,
    PAPER_NDOF = 14, PAPER_NSTATE = 28, PAPER_NWHEEL = 10, PAPER_NAXLE = 5, PAPER_NSUSP = 6
};

/* Distances of axles 1..5 behind the front axle, m (vrsh-model(7), ROAD INPUT). */
void truck_distances(const Truck *t, double d[5]);

/* Family multipliers (vrsh-model(7), THE PAPER'S TRUCK): KT CT K C Kbs mu fd M m.  A family name
 * or a single parameter name; multiplies every member by f.  0 or -1 when
 * the name is unknown. */
int truck_scale(Truck *t, const char *family, double f);
extern const char *const truck_families[];
extern const int truck_nfamilies;

#endif
