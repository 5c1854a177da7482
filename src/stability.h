/* stability.h — the step limit of fixed-step RK4 for a vehicle: the
 * eigenvalues of the model linearised at rest (where the smoothed friction
 * is stiffest) and the largest step that keeps every mode inside RK4's
 * region of absolute stability.  Plain C, reentrant; the result is kept in
 * the Vehicle (computed once, under its lock). */
#ifndef VRSH_STABILITY_H
#define VRSH_STABILITY_H
#include "model.h"

/* 0, or -1 with a message if the eigenproblem fails. */
int stability_rk4(const Vehicle *v, Stability *s, char *err, size_t errlen);

#endif
