/* bubblecast experiments: the actuator as a rod (rod.h) in the paper's set-ups (Jones et
 * al. 2021, Figs. 3c-d, 4a-f), its natural curvature kappa_n(P) from an inflation model
 * (exp_bend.h): a floating or gravity-loaded cantilever (free), a cantilever blocked by a
 * plate at its tip (block), a muscle hanging from a clamp (hang), pulled down at its end
 * (pull), or lifting a mass (lift); a pressure program in time (motion); a design's branched
 * actuator (network). The experiment's life cycle is experiment.h's: bc_exp_rod_def_init,
 * bc_exp_rod_run, bc_exp_rod_json / bc_exp_rod_csv, bc_exp_rod_destroy; the pieces below
 * it (the curvature model, the set-up, the trace, the motion) are public for callers that
 * build their own experiments. */
#ifndef BUBBLECAST_EXP_ROD_H
#define BUBBLECAST_EXP_ROD_H

#include "bubblecast/exp_bend.h"
#include "bubblecast/experiment.h"
#include "bubblecast/io.h"
#include "bubblecast/rod.h"
#include "bubblecast/section.h"

#include <stdbool.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum bc_scenario { BC_SCENARIO_FREE, BC_SCENARIO_BLOCK, BC_SCENARIO_HANG, BC_SCENARIO_PULL, BC_SCENARIO_LIFT } bc_scenario;

/* How the values are followed: the equilibrium branch through its folds, stable and
 * unstable parts (bc_rod_trace); quasi-static loading, jumping at a fold to the stable
 * state an experiment reaches (bc_rod_sweep); the same up the values and back down. */
typedef enum bc_rod_mode { BC_ROD_MODE_TRACE, BC_ROD_MODE_SWEEP, BC_ROD_MODE_HYSTERESIS } bc_rod_mode;

/* "trace", "sweep", "hysteresis" */
const char *bc_rod_mode_name(int mode);
int bc_rod_mode_find(const char *name);

/* "free", "block", ... */
const char *bc_scenario_name(int scenario);
/* The scenario of a name, or -1. */
int bc_scenario_find(const char *name);

/* kappa_n(P): the scaling law in closed form, or an inflation model's curve tabulated on a
 * pressure grid (increasing), inverted by interpolation for the pressure at a fold. */
typedef struct bc_rod_curvature {
    unsigned model;        ///< BC_BEND_SCALING, BC_BEND_ENERGY or BC_BEND_FEM
    bc_scaling_law law;    ///< the scaling law's constants
    double radius;         ///< [m]
    double shear_modulus;  ///< [Pa]
    double h_f;            ///< [m]
    int n;                 ///< tabulated points (energy, fem)
    double *p, *k;         ///< [Pa], [1/m]
    int control;           ///< bc_bend_control: the table's variable, P or the volume
    double *v;             ///< volume control: V / V0 of each row [-] (else NULL); p is
                           ///< then the pump's pressure there
    bool monotone;         ///< k strictly increases with p (the inversion is defined)
    bool has_limit;        ///< the model's curve ends at a pressure limit point
    double limit_pressure; ///< [Pa]
    double limit_volume_ratio; ///< V / V0 there [-] (NaN: unknown)
    double limit_kappa;    ///< kappa_n there [1/m]
    bool snaps;            ///< past limit_pressure the table is the far branch a pressure
                           ///< source snaps to (a stiffening elastomer)
    unsigned flags;        ///< BC_FLAG_* of the model
} bc_rod_curvature;
/* What a point of kappa_n needs of the model: BC_FLAG_OUTSIDE_FIT (the scaling law past its
 * fitted range of kappa R), BC_FLAG_PAST_LIMIT (past the pressure maximum, held by a pump),
 * BC_FLAG_SNAP_THROUGH (on the far branch a pressure source snaps to); 0 within. */
unsigned bc_rod_curvature_point_flags(const bc_rod_curvature *c, double kappa);

/* Tabulate the model up to p_max (for the scaling law nothing is computed), with the
 * pressures of want (n_want, increasing) among the grid so that they are exact. Under
 * in->control = BC_CONTROL_VOLUME the table's variable is the volume ratio V / V0 (p_max and
 * want are volume ratios, the grid from 1; the energy model or the FEM only). */
int bc_rod_curvature_build(bc_rod_curvature *c, const bc_bend_input *in, unsigned model, double p_max,
                        const double *want, int n_want);
void bc_rod_curvature_free(bc_rod_curvature *c);
/* kappa_n at P [1/m] (at the volume ratio under volume control); BC_ERR_NO_CONVERGENCE beyond
 * the model's curve. */
int bc_rod_curvature_at(const bc_rod_curvature *c, double p, double *kappa);
/* The pressure [Pa] at the table's variable x: x itself under pressure control, the pump's
 * pressure at the volume ratio x under volume control (NaN beyond the table). */
double bc_rod_curvature_program_pressure(const bc_rod_curvature *c, double x);
/* The volume ratio V / V0 at kappa_n under volume control (NaN otherwise, or beyond). */
double bc_rod_curvature_volume(const bc_rod_curvature *c, double kappa);
/* The pressure at kappa_n [Pa], NaN where it cannot be inverted. */
double bc_rod_curvature_pressure(const bc_rod_curvature *c, double kappa);
/* The energy model's and the FEM's tables are kept per process, keyed by every input they
 * are a function of (the section's wall, the elastomer, the model, the control, the range
 * and the values asked), so that a section's curve is computed once: a table found is the
 * one the same inputs compute, bit for bit. entries: how many are kept (0: none, at most 64;
 * default 32), the ones kept dropped; the hits and misses since. */
int bc_rod_curvature_cache_set(int entries);
void bc_rod_curvature_cache_stats(unsigned long *hits, unsigned long *misses);

/* What the rod is made of and how it is held. */
typedef struct bc_rod_setup {
    int scenario;             ///< bc_scenario
    double length;            ///< L [m]
    int segments;             ///< N
    double bending_stiffness; ///< B of the bend (about d2, the section's horizontal axis) [N m^2]
    double bending_stiffness_out; ///< B about d1 (out of the bending plane) [N m^2]
    double twist_stiffness;       ///< C [N m^2], NaN: the engine's default
    double stretch_stiffness;     ///< EA [N], NaN: the engine's default (1e7 B / L^2)
    double shear_stiffness;       ///< GA [N], NaN: EA / 3
    double weight_per_length;     ///< net weight, weight minus buoyancy [N/m] (< 0: it floats)
    double tube_radius;           ///< outer radius R [m]
    double mass;                  ///< lift: the hanging mass [kg]
    double gravity;               ///< g [m/s^2]
    double bend_angle;            ///< beta: the bend's direction in the section [rad]
    bool planar;
    bool gravity_on; ///< the weight acts (free, block: --gravity)
    /* A design's mold (free only): the rod starts at the mold's start in its membrane
     * frame, with the mold's pressure-free natural strain, and its weight acts as it was
     * cast (downwards, against the mold's up). NULL intrinsic: a straight tube. */
    const double *intrinsic; ///< 3 (N + 1) natural strains [1/m] (bc_mold_rod)
    double origin[3], tangent[3], normal[3], up[3];
    /* The mold's segments with recipes of their own: factors at the N + 1 nodes on the
     * bending stiffness, the weight, kappa_n, the tube's radius and the mass (NULL: 1), and what
     * each segment gives. */
    const double *stiffness_factor, *weight_factor, *curvature_factor, *radius_factor;
    const double *mass_factor; ///< on the mass per length with the added mass (motion)
    const double *node_force;  ///< the caller's dead loads at the nodes [N] (NULL: none)
    bc_rod_load_fn load;       ///< the caller's load callback (NULL: none)
    void *load_context;
    /* the nodes' natural curvature as a function of the base section's kappa_n (rod.h's
     * curvature_of), in place of curvature_factor: a mold's segments under the energy model
     * or the FEM, each on its own curve at the common pressure (NULL: the factor) */
    double (*curvature_of)(void *context, int node, double kappa_n);
    void *curvature_context;
    int nsegments;
    double seg_from[BC_DESIGN_MAX_SEGMENTS], seg_to[BC_DESIGN_MAX_SEGMENTS];
    double seg_h_f[BC_DESIGN_MAX_SEGMENTS], seg_B[BC_DESIGN_MAX_SEGMENTS];
    double seg_w[BC_DESIGN_MAX_SEGMENTS], seg_kappa_factor[BC_DESIGN_MAX_SEGMENTS];
    double seg_radius[BC_DESIGN_MAX_SEGMENTS]; ///< the segment's cast radius [m]
} bc_rod_setup;

/* The engine's definition for the scenario, at kappa_n = 0. */
bc_rod_def bc_rod_setup_def(const bc_rod_setup *s);

/* One run: the parameter values traced (kappa_n, or the elongation for pull), the
 * equilibria recorded, the solver's statistics, and shapes along the loading path. */
typedef struct bc_scenario_run {
    int mode;             ///< bc_rod_mode
    int n;                ///< parameter values
    double *value;        ///< kappa_n [1/m] or elongation [m] to trace
    double *pressure;     ///< pressure of each value [Pa] (NaN: kappa_n given directly)
    double pull_kappa;    ///< pull: kappa_n of the fixed pressure [1/m]
    double pull_pressure; ///< pull: the fixed pressure [Pa] (NaN if kappa_n given)
    int count, capacity;  ///< points recorded (crossings and folds, in the order met)
    bc_rod_point *point;
    double *point_pressure;  ///< per point [Pa] (NaN: unknown)
    double reference_tip[3]; ///< tip at kappa_n = 0 (the lift's reference) [m]
    double hang_tip[3];      ///< pull: tip when the grip closes [m]
    bc_rod_stats stats;      ///< summed over the calls
    double max_force_balance, max_moment_balance;
    int shapes;             ///< shapes kept
    int shape_points;       ///< N + 1
    double *shape_xyz;      ///< shapes * (N + 1) * 3 [m]
    double *shape_value;    ///< parameter of each shape
    double *shape_pressure; ///< [Pa] or NaN
    int *shape_stable;
    double *shape_time; ///< a motion's frames: the time of each shape [s] (NULL: statics)
    int shapes_wanted;  ///< shapes to keep, at evenly spaced values
    int shapes_filled;  ///< of them, captured while the curve was computed
    int surface_chosen; ///< 1: the surface is surface_frame's shape, else the last one's
    int surface_frame;
    int observed; ///< equilibria met so far (the progress)
    bc_rod_info info;
    char message[1024]; ///< why a run failed
    char warning[256];  ///< what the caller should know of a run that went through
    const bc_observer *observer; ///< told of each equilibrium (set by the caller, may be NULL)
    int stopped;                 ///< the observer asked to stop
    double *event_xyz;           ///< the observer's centerline (owned)
    int shape_points_all;        ///< N + 1
    /* A branch that ended at a physical limit (bc_scenario_trace: BC_LIMIT_POINT;
     * bc_exp_rod_run: BC_OK, the reason also in the result's warning): message says where
     * and why in the experiment's terms (the blocked tip tips over or slides off, the tube
     * bent as tight as the law's range goes), then the solver's statistics; the points up
     * to there kept, the last one the state where it stopped. */
    int physical_stop; ///< 1: the branch stopped at a physical limit
    double stop_value; ///< the parameter there (kappa_n [1/m] or elongation [m]), else NaN
} bc_scenario_run;

/* Trace the scenario over run->value (set by the caller, with pressures). shapes > 0 also
 * solves up to that many values along the loading path (first crossing) and keeps their
 * centerlines. BC_OK, a failure (message set, and bc_last_error), or BC_ERR_INVALID for a
 * definition the engine refuses. curvature inverts the fold pressures (NULL: none). */
int bc_scenario_trace(const bc_rod_setup *s, const bc_rod_curvature *curvature, int shapes, bc_scenario_run *run);
void bc_scenario_run_free(bc_scenario_run *run);

/* A pressure program in time: P(t) from p0 to p1 as a ramp over the duration, a step at
 * t = 0+, a sine (p0 + (p1 - p0) (1 - cos(2 pi t / period)) / 2), or a table (time,
 * pressure; linear between its rows, held after the last). */
typedef enum bc_pressure_program_kind { BC_PRESSURE_RAMP, BC_PRESSURE_STEP, BC_PRESSURE_SINE, BC_PRESSURE_TABLE } bc_pressure_program_kind;
typedef struct bc_pressure_program {
    int kind;
    double p0, p1, period, duration; ///< [Pa], [Pa], [s], [s]
    int n;                           ///< table rows
    double *t, *p;                   ///< [s], [Pa]
} bc_pressure_program;
/* "ramp", "step", "sine", "table" */
const char *bc_pressure_program_name(int kind);
double bc_pressure_program_at(const bc_pressure_program *g, double t);

/* kappa_n of the program at t through the curvature model (a bc_rod_program); NaN beyond
 * the model's curve, with failed and failed_p set. */
typedef struct bc_motion_ctx {
    const bc_pressure_program *g;
    const bc_rod_curvature *c;
    int failed;
    double failed_p;
} bc_motion_ctx;
double bc_motion_kappa(double t, void *ctx);
/* Add one advance's steps, rejections, iterations and time to a motion's sums. */
void bc_rod_stats_add(bc_rod_stats *sum, const bc_rod_stats *s);

/* A motion: frames evenly spaced in time, each with its pressure, kappa_n, tip, energies. */
typedef struct bc_scenario_motion {
    int frames;
    int done; ///< frames computed (frames unless the motion stopped)
    double *time, *pressure, *kappa, *tip, *kinetic, *potential;
    bc_rod_stats stats;
    double mass_per_length, drag_normal, drag_tangent;
    int integrator;   ///< the dynamics' (rod.h's BC_ROD_*)
    double tolerance; ///< its error control's (0: none)
} bc_scenario_motion;

/* Run the scenario's rod from rest at P(0) for g->duration, by backward Euler (rod.h),
 * kappa_n following P(t) through the curvature model; frames >= 2 evenly spaced, their
 * shapes into run (shape_time set). dyn: the inertia and drag. */
int bc_scenario_motion_run(const bc_rod_setup *s, const bc_rod_curvature *curvature, const bc_pressure_program *g,
                   const bc_rod_dynamics *dyn, int frames, bc_scenario_motion *mo, bc_scenario_run *run);
void bc_scenario_motion_free(bc_scenario_motion *mo);

typedef struct bc_network_run {
    int branches, values, done, points;
    int segments[BC_DESIGN_MAX_SEGMENTS];
    double *pressure, *kappa; ///< [Pa] (NaN: kappa_n given), [1/m]
    double *tip;              ///< values x branches x 3 [m]
    int *sweeps;
    double *mismatch;
    double *xyz; ///< values x points x 3, the branches one after another [m]
    unsigned flags;
    /* A motion (time != NULL): the values are frames evenly spaced in time. */
    double *time;                             ///< [s]
    double *kinetic, *potential;              ///< [J]
    double window;                            ///< the amplitude's window, the last period [s]
    double amplitude[BC_DESIGN_MAX_SEGMENTS]; ///< half the largest distance between two
                                              ///< positions of each tip in the window [m]
    bc_rod_stats stats;                       ///< summed over the frames
    double mass_per_length, drag_normal, drag_tangent;
    int surface_chosen; ///< 1: the surface is surface_frame's, else the last value's
    int surface_frame;
} bc_network_run;

/* Solve the network (the free scenario's stem, rs's section) at each of the values. */
int bc_network_run_values(const bc_rod_setup *rs, const bc_design *d, const double *kappa,
                           const double *pressure, int values, const bc_observer *obs,
                           bc_network_run *nr);
/* The network's motion from rest at P(0) for g->duration (rod.h, the networks' motion),
 * kappa_n following the program through the curvature model; frames >= 2 evenly spaced;
 * window: the amplitude's, ending with the motion (the program's period for a sine). */
int bc_network_run_motion(const bc_rod_setup *rs, const bc_design *d, const bc_rod_curvature *c,
                           const bc_pressure_program *g, const bc_rod_dynamics *dyn, int frames,
                           double window, const bc_observer *obs, bc_network_run *nr);
void bc_network_run_free(bc_network_run *nr);
/* Everything the outputs need. */
typedef struct bc_rod_report {
    const bc_rod_setup *setup;
    const bc_scenario_run *run;
    const bc_bend_input *in;      ///< the section's wall (NULL if none was built)
    const bc_section *section; ///< (NULL if none)
    const char *model;         ///< "scaling", "energy", "fem" or "given"
    bool stiffness_given, weight_given, curvature_given;
    double liquid_density; ///< [kg/m^3]
    unsigned flags;
    const bc_rod_curvature *curvature; ///< kappa_n(P) (NULL: kappa_n given)
} bc_rod_report;

/* ---- The experiment ---------------------------------------------------------------------- */

enum bc_rod_stretch {
    BC_STRETCH_DEFAULT = 0,
    BC_STRETCH_ELASTOMER = 1,
    BC_STRETCH_INEXTENSIBLE = 2,
    BC_STRETCH_GIVEN = 3,
};

typedef struct bc_exp_rod_def {
    const bc_design *design;  ///< the design (borrowed; NULL: the default): recipe, mold, network
    bc_section_setup section; ///< which section and which scaling law
    int scenario;             ///< bc_scenario (required: -1 is refused)
    int mode;                 ///< bc_rod_mode, -1: sweep for hang, pull, lift; trace else
    unsigned model;           ///< BC_BEND_* bit: the inflation model giving kappa_n(P)
                              ///< (0: the design's "inflation" model, else the scaling law)
    /* The values followed: pressures (N = 0: the scenario's default range), or natural
     * curvatures given directly, or (pull) elongations. */
    int pressure_points;       ///< N, 0: default
    double pressure_from, pressure_to;       ///< [Pa]
    int control;               ///< bc_bend_control: a pressure source, or a syringe pump
                               ///< whose volume program drives the rod (energy, fem)
    bool control_given;        ///< control was chosen (else a pressure source, or the
                               ///< design's "inflation": {"control": "volume"} when no
                               ///< pressure or curvature is asked)
    int volume_points;         ///< volume control: N, 0: default (1 to 3, 41 points)
    double volume_from, volume_to;           ///< volume control: V / V0 [-]
    int curvature_points;      ///< N > 0: kappa_n given, replacing kappa(P)
    double curvature_from, curvature_to;     ///< [1/m]
    int elongation_points;     ///< pull: N > 0, else 0.9 of the slack in 21 steps
    double elongation_from, elongation_to;   ///< [m]
    double length;            ///< L [m] (NaN: 0.1 m, or the mold's)
    int segments;             ///< N, 2 to 10^7 (default 100)
    double bending_stiffness; ///< B [N m^2] (NaN: the section's)
    /* The rod's stretching stiffness EA (bc_rod_stretch): the engine's default, 1e7 B1/L^2 (the
     * Kirchhoff limit to about 1e-7 F L^2 / B: a nearly inextensible rod; B1 the bending
     * stiffness out of the bending plane, the engine's), the elastomer's own (EA = 3 G A and
     * GA = G A over the section's solid area A: the cured tube stretches under its weight and
     * loads), inextensible (1e9 B1/L^2: 100 times closer to the limit, at a residual floor
     * 100 times higher), or given [N]. */
    int stretch;              ///< bc_rod_stretch (default BC_STRETCH_DEFAULT)
    double stretch_stiffness; ///< with BC_STRETCH_GIVEN: EA [N] (GA = EA / 3)
    double weight_per_length; ///< net weight [N/m] (NaN: the section's in the liquid)
    double liquid_density;    ///< [kg/m^3] (default 0: air)
    double mass;              ///< lift: the mass lifted [kg] (NaN otherwise)
    double bend_angle;        ///< beta [rad] (NaN: 0, 0.01 for a hanging rod in 3D)
    bool planar;              ///< in the plane only
    bool gravity;             ///< the weight acts (free, block; hanging rods always)
    int shapes;               ///< centerlines kept along the loading path (0: none)
    bool shapes_in_json;      ///< the result's JSON lists them ("shapes": value, pressure or
                              ///< time, and the N + 1 nodes' centerline [m])
    /* A motion: duration > 0 follows the pressure program from rest; frames are the
     * pressure_points (41 by default), the pressure from pressure_from to pressure_to (one
     * point: 0 to it). */
    double duration;          ///< [s], 0: statics
    int program;              ///< bc_pressure_program_kind
    double period;            ///< sine: [s] (0: the duration)
    int program_points;       ///< table: rows
    const double *program_time, *program_pressure; ///< table: [s], [Pa] (borrowed)
    double viscosity;         ///< the liquid's, for the drag [Pa s]
    int integrator;           ///< rod.h's BC_ROD_BACKWARD_EULER (0, default), BC_ROD_TR_BDF2
                              ///< or BC_ROD_ENERGY_CONSERVING (no drag, no contact)
    double tolerance;         ///< the motion's error control: each step's error of the
                              ///< positions below tolerance L dt / T1 (rod.h) [-], 1e-12 to
                              ///< 0.1; 0: none, the steps follow Newton's iterations
    double surface_at;        ///< the frame whose surface is drawn [s] (NaN: the last)
    /* The caller's loads (rod.h): dead forces at the N + 1 nodes, 3 (N + 1) values [N]
     * (borrowed, NULL: none), and a load callback (NULL: none), on statics and motion of a
     * single rod (not a network). */
    const double *node_force;
    bc_rod_load_fn load;
    void *load_context;
} bc_exp_rod_def;

/* What the experiment ran. */
typedef enum bc_exp_rod_kind {
    BC_EXP_ROD_STATICS = 0,
    BC_EXP_ROD_MOTION = 1,
    BC_EXP_ROD_NETWORK = 2,
    BC_EXP_ROD_NETWORK_MOTION = 3,
} bc_exp_rod_kind;

typedef struct bc_exp_rod_result {
    int kind;                  ///< bc_exp_rod_kind
    int status;                ///< the run's status
    bc_exp_rod_def def;        ///< the definition, its defaults resolved (length, ranges)
    bc_design *design;         ///< the design run (a copy, owned; def.design points to it)
    const char *model;         ///< "scaling", "energy", "fem" or "given"
    bc_bend_input input;       ///< the section's wall
    bc_section section;        ///< its geometry and stiffness
    bc_rod_setup setup;        ///< the rod made of it
    bc_rod_curvature curvature;///< kappa_n(P)
    bc_scenario_run run;       ///< the equilibria (statics), the frames' shapes (motion)
    bc_scenario_motion motion; ///< a motion's frames
    bc_network_run network;    ///< a network's values or frames
    bc_rod_report report;      ///< the view the outputs read
    unsigned flags;
    char warning[512];         ///< what was cut short (a model's limit point), or ""
    double *mold_strain, *segment_factors; ///< owned by the result
    /* A mold's segments under the energy model or the FEM: each segment's own kappa_n(P)
     * (its section's curve, not the base section's scaled), and each segment's share of
     * the nodes' cells (nsegments x (N + 1)), for setup.curvature_of; NULL share: the
     * scaling law's ratio in curvature_factor (exact for the law). */
    bc_rod_curvature segment_curvature[BC_DESIGN_MAX_SEGMENTS];
    double *segment_share;
    /* Pressures past the scaling law's fitted range (kappa_n R above its upper end, 1: a
     * tube bent tighter than its own radius) are not traced: the branch ends at the range's
     * end, run.physical_stop set, the reason in run.message and the warning. */
    int fit_dropped;           ///< pressures left out (0: none)
    double fit_pressure_asked; ///< the last pressure asked [Pa]
    double fit_kappa_asked;    ///< the law's kappa_n there [1/m]
    /* Values of kappa_n whose coils the N segments do not resolve (|kappa_n| L / N above
     * 1.5 rad a segment, near where the discrete bending measure, sin(theta) / h, stops
     * growing): traced, counted here and told in warning. */
    int unresolved;          ///< values past that (0: none)
    double unresolved_kappa; ///< the largest |kappa_n| among them [1/m]
} bc_exp_rod_result;

void bc_exp_rod_def_init(bc_exp_rod_def *def);
int bc_exp_rod_run(const bc_exp_rod_def *def, const bc_observer *obs, bc_exp_rod_result **out);
void bc_exp_rod_destroy(bc_exp_rod_result *r);
/* The result as the command line prints it (--format json; rod.json, motion.json or
 * network.json): free with bc_io_free; NULL when out of memory. The CSV table into f. */
char *bc_exp_rod_json(const bc_exp_rod_result *r);
int bc_exp_rod_csv(const bc_exp_rod_result *r, FILE *f);
/* Options as a JSON object into def (on top of its values): the command line's option
 * names with underscores ("scenario", "pressure", "length", "hf", "nodes", "motion", ...),
 * strings as typed on it ("320mm"; a range "0:30kPa:31"), numbers in SI (a range
 * [0, 30000, 31]), true for a flag ("planar"); "program" is ramp, step, sine or table (the
 * caller then sets the table's rows). Then what does not go together is refused, and the
 * mode defaults to the scenario's. An unknown key or a bad value is BC_ERR_INVALID with the
 * command line's message, naming the option as it spells it (--bend-angle). */
int bc_exp_rod_def_from_json(const char *options_json, bc_exp_rod_def *def);
/* The resolved options, as run.json records them. */
char *bc_exp_rod_options_json(const bc_exp_rod_result *r);

#ifdef __cplusplus
}
#endif
#endif
