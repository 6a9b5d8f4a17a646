/* bubblecast: the mold's centerline, and the natural shape it gives the rod.
 *
 * An actuator cast in a curved mold keeps the mold's shape when unpressurised, and its thin
 * membrane forms on the upper side of the tube as the film drains under gravity: at each
 * point on the side of the upward vertical `up` (projected normal to the tangent), so that
 * it bends towards the opposite side, downwards as cast, when inflated. This module builds
 * the centerline from pieces placed one after the other, and gives the rod engine (rod.h)
 * the material frame d1 = away from the membrane, d2 = d3 x d1, d3 = the tangent, and the
 * pressure-free natural strain (the mold's Darboux vector in that frame) at the rod's
 * nodes, so that bc_rod_def's kappa_n (bend_angle 0) bends every point away from its own
 * membrane. An actuator cast lying in a horizontal plane therefore folds out of that plane.
 *
 * The pieces continue from the current point and a frame carried along the curve (the
 * start: def.origin, def.tangent, def.normal; after a line, an arc or a spiral, the frame
 * turned with the piece, without twist; after a helix, its Frenet frame turned back by the
 * roll, which includes the helix's twist tau L about the tangent; after a spline or a
 * polyline, the start frame turned by the smallest rotation taking its first tangent to its
 * last). `roll` angles are measured from that carried normal. Each piece turns towards
 * n_r = cos(roll) n + sin(roll) b (b = t x n):
 *   LINE    straight, `length`;
 *   ARC     radius `radius`, turning by `angle`;
 *   HELIX   curvature and torsion of a helix of cylinder radius `radius` and rise `pitch` per
 *           turn (right-handed for pitch > 0), over `length`, its axis on the side of n_r;
 *   SPIRAL  planar, its radius of curvature growing from `radius` by `growth` per radian
 *           turned (R = sqrt(radius^2 + 2 growth s)), turning by `angle`;
 *   POINTS  through `npoints` points given relative to the piece's start in its frame's
 *           components (t, n, b), the first of them the start itself (0, 0, 0): a natural
 *           cubic spline in chord length (smooth = 1), reparametrised by arc length, or a
 *           polyline (smooth = 0), whose corners the rod takes as concentrated turns.
 * Lines, arcs and helices are exact (closed forms), spirals too; splines to the accuracy of
 * the arc-length quadrature (1e-12 relative). SI units. */
#ifndef BUBBLECAST_MOLD_H
#define BUBBLECAST_MOLD_H

#include "bubblecast/base.h"
#include "bubblecast/rod.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum bc_mold_kind {
    BC_MOLD_LINE = 0,
    BC_MOLD_ARC = 1,
    BC_MOLD_HELIX = 2,
    BC_MOLD_SPIRAL = 3,
    BC_MOLD_POINTS = 4,
} bc_mold_kind;

typedef struct bc_mold_piece {
    int kind;             ///< bc_mold_kind
    double length;        ///< LINE, HELIX: arc length [m] (> 0)
    double radius;        ///< ARC: radius of curvature; HELIX: of the cylinder; SPIRAL: the
                          ///< initial radius of curvature [m] (> 0)
    double angle;         ///< ARC, SPIRAL: angle turned [rad] (> 0)
    double pitch;         ///< HELIX: rise per turn along the axis [m] (signed)
    double growth;        ///< SPIRAL: radius of curvature gained per radian turned [m] (>= 0)
    double roll;          ///< ARC, HELIX, SPIRAL: the side turned towards [rad], typ. 0
    const double *points; ///< POINTS: 3 npoints coordinates (t, n, b) from the start [m]
    int npoints;          ///< POINTS: at least 2 (the first (0, 0, 0)), 3 for a spline
    int smooth;           ///< POINTS: 1 a cubic spline, 0 a polyline
} bc_mold_piece;

/* A rotation of the mold about its axis at the gel point (Fig. 1g of the paper): the
 * membrane of the part beyond `at` has formed turned by `angle` about the tangent
 * (right-handed), through a twisted transition of length `over` centred on `at` (the turn
 * grows there as a quintic smoothstep, so that the natural twist is C1). */
typedef struct bc_mold_turn {
    double at;    ///< arc length of the turn's centre [m] (inside the mold)
    double angle; ///< [rad]
    double over;  ///< length of the transition [m] (> 0)
} bc_mold_turn;

typedef struct bc_mold_def {
    double origin[3];  ///< the start of the centerline [m], typ. (0, 0, 0)
    double tangent[3]; ///< its tangent there [-], typ. (1, 0, 0)
    double normal[3];  ///< the pieces' reference normal there [-] (orthogonalised), typ.
                       ///< (0, 1, 0)
    double up[3];      ///< the upward vertical during casting [-], typ. (0, 0, 1): the
                       ///< membrane's side; the tangent must never be vertical
    const bc_mold_piece *pieces;
    int npieces;               ///< at least 1, at most 1000
    const bc_mold_turn *turns; ///< rotations at the gel point along the mold, or NULL
    int nturns;                ///< at most 1000, in increasing order of `at`
} bc_mold_def;

/* A default: origin 0, tangent +x, normal +y, up +z, no pieces. */
bc_mold_def bc_mold_def_default(void);

typedef struct bc_mold bc_mold;

/* Check def (a message naming the piece, the field, its value, unit and range) and build
 * the centerline. */
int bc_mold_create(const bc_mold_def *def, bc_mold **mold);
void bc_mold_destroy(bc_mold *mold);

/* The centerline's length [m]. */
double bc_mold_length(const bc_mold *mold);

/* At arc length s in [0, L]: the position x [m] and the material frame F (columns d1, d2,
 * d3: away from the membrane, d3 x d1, the tangent; row-major 3 x 3, turned about d3 by the
 * turns' angle there) as cast. At a
 * polyline's corner, the frame of the side towards s = L. BC_ERR_INVALID where the tangent
 * is vertical (within 1e-6 rad): the membrane's side is undefined there. */
int bc_mold_frame(const bc_mold *mold, double s, double x[3], double F[9]);

/* For a rod of def->segments segments along the whole centerline: sets def->length,
 * def->origin, def->tangent, def->normal (the material frame at s = 0, for a clamp there)
 * and fills intrinsic[3 (N + 1)] with the pressure-free natural strain at the nodes, the
 * rotation between the material frames at the segments' midpoints (and at the ends, over
 * the half segments): with def->intrinsic_profile = intrinsic the rod's natural shape has
 * the mold's frames at every midpoint. BC_ERR_INVALID if a segment turns by more than
 * 2 rad (too few segments for a corner). */
int bc_mold_rod(const bc_mold *mold, bc_rod_def *def, double *intrinsic);

#ifdef __cplusplus
}
#endif

#endif
