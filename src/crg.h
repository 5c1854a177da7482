/* crg.h — OpenCRG road files (ASAM OpenCRG 1.2): the two tracks of a road
 * as long sections of a CRG file (formatted or binary data, real or double,
 * long or kernel records), and a road written as a CRG file of two long
 * sections.  The reference line's geometry (x, y, heading, curvature),
 * slope and banking are not read.  Plain C. */
#ifndef VRSH_CRG_H
#define VRSH_CRG_H
#include <stdio.h>
#include "lines.h"
#include "road.h"

/* lateral position of the tracks when none is asked for, m (left +) */
#define CRG_DEFAULT_V 0.9

/* Read the CRG file behind lr: the left and right tracks are the profiles
 * along u at lateral positions v[0] (left, > 0) and v[1] (right), linear
 * between the neighbouring long sections; without has_v, at +-0.9 m or at
 * the outermost sections when those lie inside.  NaN in a cross section is
 * replaced by its nearest value towards the inside (OpenCRG's default).
 * NULL with "PATH:LINE: what" (text) or "PATH: byte N: what" (binary data)
 * in err. */
Road *crg_read(LineReader *lr, int has_v, const double v[2], char *err, size_t errlen);

/* data formats of crg_write */
enum { CRG_KRBI, CRG_KDBI, CRG_LRFI, CRG_LDFI };

/* Write r as a CRG file: a straight, level reference line from u = 0 in
 * steps of dx, the right and left tracks as long sections at r->v (or
 * -+0.9 m).  0, or -1 when a write failed (errno set). */
int crg_write(FILE *f, const Road *r, int kind);

#endif
