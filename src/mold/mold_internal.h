/* Shared between the mold (mold.c) and the design reader (src/io/design.c), which names the
 * same fault in the design's own terms (the piece's points as the user wrote them). */
#ifndef BC_MOLD_INTERNAL_H
#define BC_MOLD_INTERNAL_H

#include "bubblecast/mold.h"

#include <stddef.h>

/* The largest turn between the chords before and after a point of a spline or a polyline
 * [rad], 120 degrees: a curve turning further at one point doubles back on itself (a tube
 * cannot be cast folded back along its own length, and a spline there has no tangent). */
#define MOLD_MAX_CORNER (2.0 * 3.14159265358979323846 / 3.0)

/* The shortest chord between successive points, relative to the piece's whole chord
 * length: closer points are repeated ones, and leave the spline's parameter not
 * increasing. */
#define MOLD_MIN_CHORD 1e-6

/* The index (into p->points, the start (0, 0, 0) being 0) of the first point of a POINTS
 * piece where its curve stalls or doubles back, with the reason in why; -1 if none. The
 * points must be finite. */
int mold_points_fault(const bc_mold_piece *p, char *why, size_t n);

#endif
