/* bubblecast: the actuator as a discrete 3D Kirchhoff rod with a natural curvature that
 * grows with pressure.
 *
 * A rod of length L (arc length s from the start, 0..L) cut into N equal segments of
 * length h = L / N. Unknowns: the N + 1 node positions x_j and the N segment frames R_j
 * (directors d1, d2, d3 = R e1, R e2, R e3; d3 the tangent), the frames sitting at the
 * segment midpoints s = (j + 1/2) h. Strains (material components):
 *   stretch and shear of segment j   eps_j   = R_j^T (x_{j+1} - x_j) / h - e3,
 *   bending and twist at node j      kappa_j = axial(Q - Q^T) / (2 l),  Q = R_{j-1}^T R_j,
 * l = h between two segments and h/2 between a clamp's frame and the first segment (the
 * half-cell clamp: second order in h). The strain energy
 *   E = sum_j (h/2) eps_j . S eps_j + sum_j (l/2) (kappa_j - kappa0_j) . K (kappa_j - kappa0_j),
 * S = diag(GA, GA, EA), K = diag(B1, B2, C), with kappa0_j the natural strain measured
 * the same way on the exact helix of the natural curvature vector u0 (so the unloaded rod
 * is exactly its arc, node for node). A large EA and GA make the rod nearly inextensible
 * and unshearable (Kirchhoff): by default EA = 1e7 B / L^2 (the relative error of the
 * Kirchhoff limit is then about F L^2 / (1e7 B)) and GA = EA / 3.
 * Loads: weight per length along a direction (nodal, lumped), dead point forces and
 * moments at the end, dead forces at the nodes (an array, or a user callback evaluated
 * explicitly, once per step), a rigid frictionless plane (penalty), self-contact between distant
 * parts of the tube (node-to-segment penalty at the tube's radius). Equilibrium by Newton
 * with the exact Hessian (L D L^T: banded, or SuiteSparse's LDL in AMD's order with contacts), load
 * continuation by pseudo-arclength through folds, quasi-static sweeps that jump past them,
 * and the stability of each equilibrium from the inertia of the Hessian (Sylvester: the
 * signs of D). Equations and validation: src/rod/rod.c, docs/models/rod.md.
 *
 * Conventions. SI units. The start of the rod is at def.origin with tangent def.tangent
 * and first director def.normal (d2 = d3 x d1). The natural curvature is
 *   u0 = kappa_n (-sin beta, cos beta, 0) + def.intrinsic_curvature   (material components)
 * so that the rod bends towards cos(beta) d1 + sin(beta) d2 (away from its membrane, which
 * sits on the opposite side of the section), beta = def.bend_angle. In planar mode the
 * rod stays in the plane spanned by tangent and normal (z = 0 for the default frame:
 * tangent +x, normal +y), bending about d2. */
#ifndef BUBBLECAST_ROD_H
#define BUBBLECAST_ROD_H

#include "bubblecast/base.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum bc_rod_end {
    BC_ROD_FREE = 0,    ///< no kinematic condition
    BC_ROD_PINNED = 1,  ///< position held (def.origin or def.end_position), the frame free
                        ///< to turn about d2 only at the start (a hinge normal to the
                        ///< bending plane), freely at the end
    BC_ROD_CLAMPED = 2, ///< position and frame held (the frame of def.tangent, def.normal
                        ///< at the start; def.end_tangent, def.end_normal at the end)
} bc_rod_end;

typedef enum bc_rod_clamp {
    BC_ROD_CLAMP_HALF_CELL = 0, ///< the clamp's frame at s = 0, bending over h/2 to the first
                                ///< segment's frame: second order in h
    BC_ROD_CLAMP_ELEMENT = 1,   ///< the whole first segment held: first order (for comparison)
} bc_rod_clamp;

/* The continuation parameter of bc_rod_solve and bc_rod_trace. */
typedef enum bc_rod_param {
    BC_ROD_PARAM_CURVATURE = 0,    ///< kappa_n [1/m] (the pressure, through kappa_n(P))
    BC_ROD_PARAM_END_FORCE = 1,    ///< magnitude of a dead force at the end along
                                   ///< def.param_direction [N], added to def.end_force
    BC_ROD_PARAM_END_POSITION = 2, ///< displacement of the end from def.end_position along
                                   ///< def.param_direction [m]; needs the end pinned or
                                   ///< clamped, or def.end_fix set along that direction
} bc_rod_param;

/* A user load (the def's load): the forces [N] at the N + 1 nodes (force, 3 (N + 1), xyz
 * interleaved, zeroed before the call; added to def.node_force) as a function of the
 * continuation parameter's value (statics) or the time [s] (dynamics) and of the node
 * positions xyz [m] (3 (N + 1)). Evaluated explicitly: the forces it returns are held
 * (dead) through the solve that follows. Statics: bc_rod_solve and bc_rod_sweep call it
 * once per value, at that value, with the state converged at the previous value (for the
 * first, the current state); bc_rod_trace once before it starts (at the current parameter)
 * and then once per continuation step, at the parameter the step aims at, with the state
 * at the step's start. Dynamics: once per step, at the step's start time t_n with x^n
 * (bc_rod_dynamics_start: at t = 0). A nonzero return stops the solve or the motion with
 * BC_CANCELLED, the state the last converged one. Not in networks. */
typedef int (*bc_rod_load_fn)(double param_or_time, int nodes, const double *xyz, double *force,
                              void *context);

/* A rigid obstacle the tube touches: a sphere, or an infinite cylinder the tube stays outside
 * of (a post, a finger's neighbour) or inside (a tube, a jar), frictionless. Each node not
 * held keeps its centerline at the tube's radius from the surface, by the plane's smooth
 * penalty: energy (k/2) s(d)^2, d the overlap (sphere: R + a - |x - c|; outside a cylinder:
 * R + a - rho; inside: rho - (R - a); rho the distance from the axis), s the softplus of
 * width 1e-10 L; the exact Hessian, with the surface's curvature. */
enum { BC_ROD_SPHERE = 0, BC_ROD_CYLINDER_OUTSIDE = 1, BC_ROD_CYLINDER_INSIDE = 2 };
#define BC_ROD_MAX_OBSTACLES 8
typedef struct bc_rod_obstacle {
    int kind;         ///< BC_ROD_SPHERE, BC_ROD_CYLINDER_OUTSIDE or BC_ROD_CYLINDER_INSIDE
    double center[3]; ///< the sphere's center, a point of the cylinder's axis [m]
    double axis[3];   ///< the cylinder's axis (normalised here; a sphere ignores it) [-]
    double radius;    ///< [m] (> 0; inside a cylinder, more than the tube's radius)
    double stiffness; ///< penalty k [N/m per node]; NaN: the plane's, 1e6 B1 / L^3
    double friction;  ///< Coulomb's mu (>= 0; 0: frictionless), see bc_rod_friction_anchor
} bc_rod_obstacle;

typedef struct bc_rod_def {
    double length;                   ///< L [m], typ. 0.32
    int segments;                    ///< N, typ. 100 (2..10^7)
    double bending_stiffness;        ///< B1 = E I about d1 [N m^2], typ. 4.4e-4 (> 0); also the
                                     ///< scale of the default penalties and tolerances
    double bending_stiffness_2;      ///< B2 about d2 [N m^2], the axis of the bend at
                                     ///< bend_angle = 0; NaN: B1, typ. NaN
    double twist_stiffness;          ///< C = G J [N m^2]; NaN: 2 B1 / 3 (solid round section,
                                     ///< incompressible: G J = (E / 3) 2 I), typ. NaN
    double stretch_stiffness;        ///< EA [N]; NaN: 1e7 B1 / L^2 (the Kirchhoff limit), typ. NaN
    double shear_stiffness;          ///< GA [N]; NaN: EA / 3, typ. NaN
    double weight_per_length;        ///< net weight w (weight minus buoyancy) [N/m], typ. 0.05
    double gravity[3];               ///< unit direction of the weight [-], typ. (0, -1, 0)
    double kappa_n;                  ///< natural curvature from the pressure [1/m], typ. 0
    double bend_angle;               ///< beta: direction of the bend in the section [rad], typ. 0
    double intrinsic_curvature[3];   ///< pressure-free natural strain (curved molds), material
                                     ///< components (bend d1, bend d2, twist) [1/m], typ. 0
    const double *curvature_profile; ///< optional, N + 1 factors multiplying kappa_n at the
                                     ///< nodes (local membrane), NULL: 1 everywhere
    /* optional: the natural curvature at a node as a function of kappa_n [1/m], in place of
     * kappa_n * curvature_profile, for a rod whose pieces' curvatures are not proportional
     * (a mold's segments cast by other recipes, each section with its own inflation curve);
     * called with the node and the parameter's kappa_n, pure (the same value for the same
     * arguments) and smooth enough to differentiate by central differences; NULL: the
     * profile. The context is borrowed: it outlives the rod. */
    double (*curvature_of)(void *context, int node, double kappa_n);
    void *curvature_context;
    const double *intrinsic_profile; ///< optional, 3 (N + 1) values: the pressure-free natural
                                     ///< strain at each node (material components), in place
                                     ///< of intrinsic_curvature (curved molds) [1/m]
    const double *stiffness_profile; ///< optional, N + 1 factors multiplying B1, B2, C at the
                                     ///< nodes (a section varying along the rod), NULL: 1
    const double *weight_profile;    ///< optional, N + 1 factors multiplying the weight per
                                     ///< length at the nodes, NULL: 1
    const double *radius_profile;    ///< optional, N + 1 factors (> 0) multiplying tube_radius
                                     ///< at the nodes (a tube whose radius varies: the plane
                                     ///< and self-contact at the local radii), NULL: 1
    double origin[3];                ///< position of the start [m], typ. (0, 0, 0)
    double tangent[3];               ///< d3 at the start [-], typ. (1, 0, 0)
    double normal[3];                ///< d1 at the start [-] (orthogonalised), typ. (0, 1, 0)
    int start;                       ///< bc_rod_end at s = 0, typ. BC_ROD_CLAMPED
    int clamp;                       ///< bc_rod_clamp, typ. BC_ROD_CLAMP_HALF_CELL
    int end;                         ///< bc_rod_end at s = L, typ. BC_ROD_FREE
    double end_position[3];          ///< held position of the end (pinned, clamped, end_fix) [m]
    double end_tangent[3];           ///< d3 of a clamped end [-]
    double end_normal[3];            ///< d1 of a clamped end [-]
    int end_fix[3];                  ///< with end = FREE: 1 holds that coordinate of the end at
                                     ///< end_position (a controlled displacement), typ. 0
    double end_force[3];             ///< dead force at the end [N], typ. 0
    double end_moment[3];            ///< dead moment at the end [N m], typ. 0
    const double *node_force;        ///< optional, 3 (N + 1) dead forces at the nodes, xyz
                                     ///< interleaved [N] (a distributed load q: q h per
                                     ///< node, q h / 2 at the ends); potential -sum F_j . x_j;
                                     ///< in planar mode z = 0; NULL: none
    bc_rod_load_fn load;             ///< optional user load (see bc_rod_load_fn), NULL: none
    void *load_context;              ///< passed to load
    int planar;                      ///< 1: motion restricted to the plane (see above), typ. 0
    int plane_contact;         ///< 1: a rigid frictionless plane (on every node not held), typ. 0
    double plane_point[3];     ///< a point of the plane [m]
    double plane_normal[3];    ///< its normal, pointing to the allowed side [-]
    double plane_stiffness;    ///< penalty k [N/m per node]: energy (k/2) s(d)^2, s a
                               ///< softplus of the overlap d of width 1e-10 L (smooth, and
                               ///< (k/2) d^2 beyond); NaN: 1e6 B1 / L^3, typ. NaN
    double plane_friction;     ///< Coulomb's mu on the plane (>= 0), typ. 0
    double friction_slip;      ///< the friction's regularisation eps [m]: below a slip eps
                               ///< from the anchor the friction grows smoothly from 0 to mu
                               ///< lambda (a stuck contact creeps by less than eps); NaN:
                               ///< 1e-6 L
    int obstacles;             ///< rigid obstacles in obstacle[] (0 .. BC_ROD_MAX_OBSTACLES)
    bc_rod_obstacle obstacle[BC_ROD_MAX_OBSTACLES]; ///< spheres and cylinders (see above)
    int self_contact;          ///< 1: self-contact between distant parts, typ. 0
    double tube_radius;        ///< radius of the tube for self-contact (and the plane: the
                               ///< centerline keeps this distance) [m], typ. 1.6e-3
    double contact_stiffness;  ///< self-contact penalty k [N/m]: energy (k/2) s(d)^2 for an
                               ///< overlap d of the tubes, s a softplus of width 1e-2 a
                               ///< (the tubes touch softly, within about 1% of a);
                               ///< NaN: 100 (B/L^2 + w L + |F|) / a, an overlap of 1% of a
                               ///< under that force
    int param;                 ///< bc_rod_param of continuation, typ. BC_ROD_PARAM_CURVATURE
    double param_direction[3]; ///< direction of END_FORCE and END_POSITION [-]
    double tolerance;          ///< Newton: max |gradient| scaled by F L (forces by F), F =
                               ///< B / L^2 + w L + |end force| + sum_j |node_force_j|
                               ///< [-], typ. 1e-9
    int max_iterations;        ///< Newton iterations per step, typ. 40
    double step_initial;       ///< first arclength step (scaled norm) [-], typ. 0.05
    double step_min;           ///< smallest, typ. 1e-8
    double step_max;           ///< largest, typ. 0.5
    int max_steps;             ///< continuation steps per call, typ. 100000
    int stop_at_instability;   ///< 1: bc_rod_solve and bc_rod_sweep stop where the stable
                               ///< branch ends (a fold, or a loss of stability without one,
                               ///< located to 1e-3 of the scaled step) and return
                               ///< BC_LIMIT_POINT, the rod in that last stable state (the
                               ///< point recorded, fold = 1 at a fold), instead of jumping;
                               ///< typ. 0
} bc_rod_def;

bc_rod_def bc_rod_def_default(void);

typedef struct bc_rod bc_rod;

/* One equilibrium. */
typedef struct bc_rod_point {
    double param;           ///< value of the continuation parameter
    double kappa_n;         ///< natural curvature [1/m]
    double tip[3];          ///< position of the end, s = L [m]
    double tip_tangent[3];  ///< the tangent at s = L (half a segment past the last one at
                            ///< the natural strain, the end being moment-free; a clamped
                            ///< end's own) [-]
    double tip_angle;       ///< angle turned from the start's tangent to tip_tangent:
                            ///< planar mode signed, positive towards the start's normal d1,
                            ///< summed (beyond pi when the rod coils); 3D the unsigned angle
                            ///< between the two [rad]
    double reaction[3];     ///< force the start's support exerts on the rod [N]
    double end_reaction[3]; ///< force the end's support (held coordinates) exerts [N]
    double plane_force;     ///< total normal force of the plane [N]
    double depth;           ///< the lowest centerline point's depth below the start, along
                            ///< the weight's direction (def.gravity) [m] (0: none below)
    int plane_contacts;     ///< nodes touching the plane
    int self_contacts;      ///< node-to-segment contacts pressing (overlap above -2 widths
                            ///< of the softplus)
    double energy;          ///< strain energy [J]
    double potential;       ///< total potential: strain, weight, end force, node forces,
                            ///< penalties (the end moment's work is not included) [J]
    double force_balance;   ///< |sum of external forces and reactions| / (w L + |F| +
                            ///< sum |F_j| + B/L^2), F_j the node forces
    double moment_balance;  ///< the same for moments about the start, / (that force * L)
    double residual;        ///< final scaled Newton residual [-]
    int negative_modes;     ///< negative eigenvalues of the constrained Hessian
    int stable;             ///< 1 if negative_modes == 0 (a local energy minimum)
    int fold;               ///< 1 if this point is a located turning point of the parameter
    int converged;          ///< 1 if the residual met the tolerance
} bc_rod_point;

typedef struct bc_rod_stats {
    int iterations;  ///< Newton iterations in total
    int steps;       ///< accepted continuation steps
    int rejected;    ///< rejected (shortened) steps
    int folds;       ///< turning points passed
    double residual; ///< last scaled residual
    double time_s;   ///< wall-clock time [s]
    int status;      ///< the returned status
} bc_rod_stats;

/* Create from a definition: validated, every offending field named. The rod starts in
 * its natural (stress-free) shape at def.kappa_n with the loads off; the first solve or
 * trace switches the loads (and a held end's displacement) on by continuation in a load
 * factor, then follows the parameter. */
int bc_rod_create(const bc_rod_def *def, bc_rod **rod);
void bc_rod_destroy(bc_rod *rod);

/* Solve at the parameter value p (see bc_rod_param) by quasi-static loading from the
 * current state (as bc_rod_sweep with the one value): the stable equilibrium an experiment
 * reaches. The state stays at the solution. BC_ERR_NO_CONVERGENCE leaves the last
 * converged state in *point. point and stats may be NULL. */
int bc_rod_solve(bc_rod *rod, double p, bc_rod_point *point, bc_rod_stats *stats);

/* Quasi-static loading through the values in turn: along the branch by continuation while
 * it stays stable; at a fold (the branch turning back) the fold is located and recorded
 * (fold = 1, stats->folds), and the rod jumps, as a real one snaps, to a stable
 * equilibrium at the next value (a descent of the potential from the fold); then on. One
 * stable point per value (after a fold point where one was met), up to max_out. The
 * hysteresis of the paper's muscles comes from running the values up, then down. */
int bc_rod_sweep(bc_rod *rod, const double *values, int n_values, int max_out, bc_rod_point *out,
                 int *count, bc_rod_stats *stats);

/* Trace the branch from the current state with pseudo-arclength, through folds (where the
 * parameter turns back), until the parameter reaches values[n_values - 1]. values are
 * monotone, from the current parameter's side; a point is recorded each time the branch
 * crosses one of them (several times on an S-shaped branch: once per pass), at the current
 * state if it equals values[0], and at each fold (fold = 1), in the order met, up to
 * max_out points. *count is the number recorded; stats->folds the folds passed.
 * BC_ERR_NO_CONVERGENCE keeps what was recorded. */
int bc_rod_trace(bc_rod *rod, const double *values, int n_values, int max_out, bc_rod_point *out,
                 int *count, bc_rod_stats *stats);

/* Switch the continuation parameter (bc_rod_param, with its direction for END_FORCE and
 * END_POSITION); the current value becomes 0 for END_FORCE and END_POSITION (a force or a
 * displacement added to what is there), kappa_n for CURVATURE. */
int bc_rod_set_param(bc_rod *rod, int param, const double direction[3]);

/* Hold the end's coordinates where fix[i] = 1 at their current values (a grip closing on
 * the free end: the paper's pull test), or release them (0). The held values move with an
 * END_POSITION parameter. */
int bc_rod_set_end_fix(bc_rod *rod, const int fix[3]);

/* An observer called with each point bc_rod_trace and bc_rod_sweep record, while the rod
 * is in that state (read its centerline or frames then). NULL removes it. */
typedef void (*bc_rod_observer)(const bc_rod *rod, const bc_rod_point *point, void *context);
int bc_rod_set_observer(bc_rod *rod, bc_rod_observer observer, void *context);
/* A flag of the caller's (an observer sets it): bc_rod_trace and bc_rod_sweep read it before
 * each continuation step and each value, and return BC_CANCELLED, the rod in its last
 * converged state and the points recorded so far kept, once it is nonzero. NULL removes
 * it. It changes nothing else: the path is the same with or without it. */
int bc_rod_set_stop(bc_rod *rod, const int *flag);

/* The current state. */
int bc_rod_current(const bc_rod *rod, bc_rod_point *point);

/* Centerline of the current state: N + 1 positions, xyz interleaved [m]; capacity is the
 * number of points xyz holds (>= N + 1). */
int bc_rod_centerline(const bc_rod *rod, double *xyz, int capacity);
/* Frames of the current state: N 3x3 rotations, row-major (9 doubles each, the columns
 * d1 d2 d3); capacity in frames (>= N). */
int bc_rod_frames(const bc_rod *rod, double *r9, int capacity);

/* Set the state: N + 1 positions and N frames (as bc_rod_frames), e.g. to start a branch
 * from a perturbed or saved shape. The loads count as switched on; the next solve or
 * trace corrects the state by Newton at the current parameter before it moves on. Held
 * coordinates (start, end) are overwritten by their held values. */
int bc_rod_set_state(bc_rod *rod, const double *xyz, const double *r9);

/* Coulomb friction on the plane and the obstacles (their friction, mu), lagged as in the
 * incremental-potential contact solvers (Li et al., ACM TOG 39, 49, 2020): each contact's
 * normal force lambda and tangent plane are taken at an anchor state and held through the
 * solves that follow, with the dissipation potential mu lambda f0(|u|), u the slip of the
 * node from its anchor in that plane and f0 the C1 mollifier of |u| over friction_slip
 * (f0 = -u^3/(3 eps^2) + u^2/eps + eps/3 below eps, |u| above): a contact sticks (creeping
 * by less than eps) while the tangential force is below mu lambda and slides at mu lambda
 * beyond. This takes the current state's normal forces and tangent planes, and with
 * move_anchor the current positions as the anchors (a new sticking state); without it the
 * anchors stay (to converge lambda by repeating: anchor, solve, update lambda, solve). No
 * friction acts until it is called. */
int bc_rod_friction_anchor(bc_rod *rod, int move_anchor);

/* A warm start: the rod put in its natural (unloaded) shape at kappa_n, its loads off, so
 * that the next bc_rod_solve(rod, kappa_n, ...) switches them on there by one Newton solve
 * instead of following kappa_n from the straight rod: a naturally curved cantilever under a
 * moderate load in a few iterations. For an equilibrium near the natural shape; where the
 * loads fold the branch (a hanging rod that jumps to a coil) the continuation from the
 * straight rod is the experiment's path. The parameter must be kappa_n; not in motion. */
int bc_rod_set_natural(bc_rod *rod, double kappa_n);

/* The force [N] the rod's current state presses obstacle k with (the sum over its nodes in
 * contact; minus the obstacle's push on the rod), and how many nodes touch it. */
int bc_rod_obstacle_force(const bc_rod *rod, int k, double force[3], int *contacts);

/* Size of the problem and memory held. */
typedef struct bc_rod_info {
    int nodes;           ///< N + 1
    int unknowns;        ///< free degrees of freedom
    size_t bytes;        ///< memory held by the rod (without the factor)
    size_t factor_bytes; ///< the Hessian, its factor (band or sparse) and workspace
} bc_rod_info;
int bc_rod_get_info(const bc_rod *rod, bc_rod_info *info);

/* ---- Dynamics: implicit integrators on the incremental potential.
 * Backward Euler (the default): a step of length dt from (x^n, R^n) with velocities v^n,
 * angular velocities w^n (material) minimises, by the statics' Newton with the exact
 * Hessian of V,
 *   V(q) + sum_j m_j |x_j - x_j^n - dt v_j^n|^2 / (2 dt^2)
 *        + sum_s J_s |log((R_s^n exp(dt [w_s^n]))^T R_s)|^2 / (2 dt^2)
 *        + sum_j (x_j - x_j^n)^T C_j (x_j - x_j^n) / (2 dt),
 * V the rod's potential at the parameter's value at t + dt (def.param: kappa_n for a
 * pressure program), m_j = mu h the lumped masses (h/2 at the ends), J_s = j h the
 * segments' rotary inertia (isotropic), C_j = h (c_t t t^T + c_n (I - t t^T)) the drag of
 * resistive force theory with the tangent of the step's start; then v^{n+1} = (x^{n+1} -
 * x^n) / dt, w^{n+1} = log(R^{n T} R^{n+1}) / dt. Unconditionally stable and dissipative
 * (its numerical damping of a mode of frequency omega is about omega^2 dt / 2 per unit
 * time), first order; contact as in statics.
 * TR-BDF2 (Bank et al. 1985; BC_ROD_TR_BDF2): second order, L-stable, a trapezoidal stage
 * to t + gamma dt and a BDF2 stage to t + dt, gamma = 2 - sqrt 2, each stage the
 * minimisation of an incremental potential of the same form with the step gamma dt / 2
 * (inertial target and drag anchor of the stage), the rotations in the chart
 * R = R^n exp([psi]) of the step's start; with inertia, drag, gravity, contact and the
 * loads as backward Euler; its error estimated by the embedded third-order difference
 * (Hosea & Shampine 1996), filtered through the stage's Hessian.
 * Steps: with tolerance set (TR-BDF2, backward Euler), each step's estimated error of the
 * positions, relative to L, is kept below tolerance (dt from the estimate, a step over it
 * rejected); without, as before: halved when Newton fails, x1.5 after a step of 3
 * iterations or fewer, x0.7 after 8 or more; always within dt_min..dt_max. */
typedef struct bc_rod_dynamics {
    double mass_per_length;     ///< mu [kg/m] (> 0)
    const double *mass_profile; ///< optional, N + 1 factors (> 0) multiplying mu at the nodes
                                ///< (a section varying along the rod), NULL: 1
    double rotary_inertia;      ///< j per length [kg m]; NaN: mu (a/2)^2, a the tube radius (a
                                ///< solid rod's), or mu (L/1000)^2 without one
    double drag_normal;         ///< c_n [N s / m^2] (>= 0), typ. 4 pi eta / (ln(L/a) + 1/2)
    double drag_tangent;        ///< c_t [N s / m^2] (>= 0), typ. 2 pi eta / (ln(L/a) - 1/2)
    int integrator;             ///< BC_ROD_BACKWARD_EULER (default), BC_ROD_TR_BDF2 or
                                ///< BC_ROD_ENERGY_CONSERVING
    double dt_initial;          ///< first step [s] (> 0)
    double dt_min, dt_max;      ///< [s], dt_min <= dt_initial <= dt_max
    double tolerance;           ///< local error of a step's positions / L [-] (1e-12 to 0.1),
                                ///< typ. 1e-5; NaN (default): the steps follow Newton's
                                ///< iterations instead; not with ENERGY_CONSERVING
} bc_rod_dynamics;

/* The integrators. BC_ROD_ENERGY_CONSERVING: the midpoint rule with Gonzalez's discrete
 * gradient (Gonzalez 1996), in the positions and the rotations' increments from each step's
 * start, without rotary inertia (the frames follow the positions quasi-statically) and
 * without drag or contact; it conserves K + V to the solver's tolerance while the loads
 * are constant, second order, no numerical damping. BC_ROD_TR_BDF2: see above. */
enum { BC_ROD_BACKWARD_EULER = 0, BC_ROD_ENERGY_CONSERVING = 1, BC_ROD_TR_BDF2 = 2 };

bc_rod_dynamics bc_rod_dynamics_default(void);

/* Start the dynamics at time 0 from the current state (the loads switched on first, as a
 * solve does), at rest. */
int bc_rod_dynamics_start(bc_rod *rod, const bc_rod_dynamics *dyn);

/* The continuation parameter's value (def.param: kappa_n [1/m], an end force [N], an end
 * displacement [m]) at time t [s]: the loading program. */
typedef double (*bc_rod_program)(double t, void *context);

/* Advance to t_end [s] (> the current time); the parameter follows program (NULL: held).
 * stats: the steps taken and rejected, the Newton iterations, the last step in time_s'
 * place... time_s is the wall-clock time. On failure (a step below dt_min) the state is
 * the last accepted one. */
int bc_rod_advance(bc_rod *rod, double t_end, bc_rod_program program, void *context,
                   bc_rod_stats *stats);

/* The dynamics' time [s], kinetic energy and the rod's potential [J] (strain, weight,
 * loads, penalties), and the last step [s]; any pointer may be NULL. */
int bc_rod_dynamics_state(bc_rod *rod, double *t, double *kinetic, double *potential, double *dt);
/* The last accepted step's estimated local error of the positions / L (the error control's,
 * rod.h above); NaN without a tolerance, before the first step, or for a NULL rod. */
double bc_rod_dynamics_error(const bc_rod *rod);

/* ---- Networks: branches joined at junctions (Figs. 1e-f: crosses, the fish tail).
 * A tree: branch 0 the stem, held as its def says; every other branch clamped rigidly at
 * the tip of its parent, its start frame the parent's tip frame times `offset`; all at one
 * kappa_n (one pressure). Solved by block Gauss-Seidel over the junctions: each branch by
 * the engine at fixed junction states, the parents loaded at their tips by the weight their
 * branches hang from them (force, and its moment about the junction), until the junctions'
 * states and loads no longer change. */
typedef struct bc_rod_branch {
    bc_rod_def def;   ///< the branch; for branch k > 0 its start is set at the junction
                      ///< (def.origin, tangent, normal ignored) and must be CLAMPED
    int parent;       ///< the branch whose tip it starts from; -1 for the stem (branch 0)
    double offset[9]; ///< its start frame in its parent's tip frame (a rotation, row-major:
                      ///< columns d1 d2 d3 in the parent's (d1, d2, d3)), typ. identity
} bc_rod_branch;

typedef struct bc_rod_network bc_rod_network;

/* n (1 to 1000) branches, each parent before its children; a branch carrying others has a
 * free end. */
int bc_rod_network_create(const bc_rod_branch *branches, int n, bc_rod_network **net);
void bc_rod_network_destroy(bc_rod_network *net);
/* Equilibrium at kappa_n: the sweeps taken and the last sweep's largest relative change
 * (below 1e-11 when converged). */
int bc_rod_network_solve(bc_rod_network *net, double kappa_n, double *mismatch, int *iterations);
/* Branch k's rod (its centerline, frames, current point), owned by the network; once the
 * motion has started, the rod that moves (its start free, joined to its parent's tip). */
bc_rod *bc_rod_network_branch(bc_rod_network *net, int k);

/* The network's motion: backward Euler as for one rod (bc_rod_dynamics, the same mass,
 * inertia and drag per length on every branch), all branches in one Newton: a child's
 * first node is its parent's last, and a massless junction frame at a parent's tip joins
 * them by two half-cell bending terms, so each junction's force and moment balance hold to
 * Newton's tolerance at every step (src/rod/rod_network_dynamics.c). Start: from the
 * equilibrium at the current kappa_n (bc_rod_network_solve, then the joint system's own),
 * at rest; 3D branches, backward Euler only. Advance: to t_end with kappa_n following the
 * program (NULL: held), steps adapting as bc_rod_advance's. State: time, kinetic energy,
 * potential (strain, weight, loads, the junctions' bending), the next step. */
int bc_rod_network_dynamics_start(bc_rod_network *net, const bc_rod_dynamics *dyn);
int bc_rod_network_advance(bc_rod_network *net, double t_end, bc_rod_program program, void *ctx,
                           bc_rod_stats *stats);
int bc_rod_network_dynamics_state(bc_rod_network *net, double *t, double *kinetic,
                                  double *potential, double *dt);
/* The junction frame at branch k's tip in the motion (columns d1 d2 d3), k carrying
 * branches. */
int bc_rod_network_junction_frame(const bc_rod_network *net, int k, double F[9]);

#ifdef __cplusplus
}
#endif

#endif
