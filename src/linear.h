/* linear.h — the vehicle linearised about static equilibrium on a flat road
 * (vrsh-model(7), LINEAR ANALYSIS): M, C, K from the compiled Vehicle with
 * every tyre in contact and no bump stop; the friction left out or taken as
 * the damper F_f / vmu.  Modes (undamped frequencies and shapes, damped
 * frequencies and damping ratios), frequency responses of the tyre forces to
 * each road track with the wheelbase delays and the footprint filter, and
 * the spectral DLC of every tyre and axle.  Plain C, no Lua. */
#ifndef VRSH_LINEAR_H
#define VRSH_LINEAR_H
#include <complex.h>
#include <stddef.h>
#include "vehicle.h"

enum { LIN_FRICTION_OFF, LIN_FRICTION_VISCOUS };

typedef struct LinMode {
    double f;              /* undamped natural frequency, Hz */
    double fd;             /* damped frequency, Hz (0: overdamped) */
    double zeta;           /* damping ratio (>= 1 when overdamped) */
    double rate[2];        /* the real parts of its eigenvalues, 1/s (overdamped: both roots) */
    int overdamped;
    int dominant;          /* the DOF with the largest share of the shape's kinetic energy */
    double shape[VEH_MAXDOF];  /* undamped shape, largest component +1 */
} LinMode;

/* The ndof modes of v sorted by f; 0, or -1 with a message. */
int linear_modes(const Vehicle *v, int friction, LinMode *modes, char *err, size_t errlen);

/* Frequency responses at nf frequencies f (Hz) and speed (m/s): the dynamic
 * force of every tyre (N) per metre of height of the left track (HL) and of
 * the right track (HR), both as nf x ntyre arrays (row = frequency).  The road
 * input at tyre t is h(v t - (x_t - x0)), averaged over its footprint.
 * 0, or -1 with a message. */
int linear_frf(const Vehicle *v, int friction, double speed, size_t nf, const double *f,
               double complex *HL, double complex *HR, char *err, size_t errlen);

/* The road's spectra on a grid of nn spatial frequencies n (cycle/m,
 * increasing): PSDs of the left and right tracks (m^3) and their
 * cross-spectrum conj(L) R (NULL: real coherence gamma times sqrt(Gl Gr)). */
typedef struct LinRoad {
    size_t nn;
    const double *n, *Gl, *Gr;
    const double *gamma;              /* coherence (not squared), or NULL */
    const double *Cre, *Cim;          /* cross-spectrum, or NULL */
} LinRoad;

/* Spectral standard deviation of every tyre force (sd_wheel[ntyre]) and
 * axle force (sd_axle[naxle]) at speed (m/s): the trapezoidal integral over
 * n of the force PSD.  0, or -1 with a message. */
int linear_spectral(const Vehicle *v, int friction, double speed, const LinRoad *road,
                    double *sd_wheel, double *sd_axle, char *err, size_t errlen);

#endif
