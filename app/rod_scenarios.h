/* The paper's rod experiments as the rod command runs them (Jones et al. 2021, Figs. 3c-d,
 * 4a-f): an actuator as a Kirchhoff rod (rod.h) whose natural curvature kappa_n(P) comes
 * from an inflation model, set up as a floating or gravity-loaded cantilever (free), a
 * cantilever blocked by a plate at its tip (block), a muscle hanging from a clamp (hang),
 * pulled down at its end (pull), or lifting a mass (lift); and what the command prints
 * and writes. The physics is in the library: here only the set-up and the bookkeeping. */
#ifndef BC_APP_ROD_SCENARIOS_H
#define BC_APP_ROD_SCENARIOS_H

#include "bend_options.h"
#include "cli.h"

#include "bubblecast/io.h"
#include "bubblecast/rod.h"
#include "bubblecast/section.h"

typedef enum rod_scenario { ROD_FREE, ROD_BLOCK, ROD_HANG, ROD_PULL, ROD_LIFT } rod_scenario;

/* How the values are followed: the equilibrium branch through its folds, stable and
 * unstable parts (bc_rod_trace); quasi-static loading, jumping at a fold to the stable
 * state an experiment reaches (bc_rod_sweep); the same up the values and back down. */
typedef enum rod_mode { ROD_MODE_TRACE, ROD_MODE_SWEEP, ROD_MODE_HYSTERESIS } rod_mode;

/* "trace", "sweep", "hysteresis" */
const char *rod_mode_name(int mode);
int rod_mode_find(const char *name);

/* "free", "block", ... */
const char *rod_scenario_name(int scenario);
/* The scenario of a name, or -1. */
int rod_scenario_find(const char *name);

/* kappa_n(P): the scaling law in closed form, or an inflation model's curve tabulated on a
 * pressure grid (increasing), inverted by interpolation for the pressure at a fold. */
typedef struct rod_curvature {
    unsigned model;        ///< BEND_SCALING, BEND_ENERGY or BEND_FEM
    bc_scaling_law law;    ///< the scaling law's constants
    double radius;         ///< [m]
    double shear_modulus;  ///< [Pa]
    double h_f;            ///< [m]
    int n;                 ///< tabulated points (energy, fem)
    double *p, *k;         ///< [Pa], [1/m]
    bool monotone;         ///< k strictly increases with p (the inversion is defined)
    bool has_limit;        ///< the model's curve ends at a pressure limit point
    double limit_pressure; ///< [Pa]
    unsigned flags;        ///< BC_FLAG_* of the model
} rod_curvature;

/* Tabulate the model up to p_max (for the scaling law nothing is computed), with the
 * pressures of want (n_want, increasing) among the grid so that they are exact. */
int rod_curvature_build(rod_curvature *c, const bend_input *in, unsigned model, double p_max,
                        const double *want, int n_want);
void rod_curvature_free(rod_curvature *c);
/* kappa_n at P [1/m]; CLI_FAILED beyond the model's curve. */
int rod_curvature_at(const rod_curvature *c, double p, double *kappa);
/* The pressure at kappa_n [Pa], NaN where it cannot be inverted. */
double rod_curvature_pressure(const rod_curvature *c, double kappa);

/* What the rod is made of and how it is held. */
typedef struct rod_setup {
    int scenario;             ///< rod_scenario
    double length;            ///< L [m]
    int segments;             ///< N
    double bending_stiffness; ///< B of the bend (about d2, the section's horizontal axis) [N m^2]
    double bending_stiffness_out; ///< B about d1 (out of the bending plane) [N m^2]
    double twist_stiffness;       ///< C [N m^2], NaN: the engine's default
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
    int nsegments;
    double seg_from[BC_DESIGN_MAX_SEGMENTS], seg_to[BC_DESIGN_MAX_SEGMENTS];
    double seg_h_f[BC_DESIGN_MAX_SEGMENTS], seg_B[BC_DESIGN_MAX_SEGMENTS];
    double seg_w[BC_DESIGN_MAX_SEGMENTS], seg_kappa_factor[BC_DESIGN_MAX_SEGMENTS];
    double seg_radius[BC_DESIGN_MAX_SEGMENTS]; ///< the segment's cast radius [m]
} rod_setup;

/* The engine's definition for the scenario, at kappa_n = 0. */
bc_rod_def rod_setup_def(const rod_setup *s);

/* One run: the parameter values traced (kappa_n, or the elongation for pull), the
 * equilibria recorded, the solver's statistics, and shapes along the loading path. */
typedef struct rod_run {
    int mode;             ///< rod_mode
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
} rod_run;

/* Trace the scenario over run->value (set by the caller, with pressures). shapes > 0 also
 * solves up to that many values along the loading path (first crossing) and keeps their
 * centerlines. CLI_OK, CLI_FAILED (message set), or CLI_BAD_INPUT for a definition the
 * engine refuses. curvature inverts the fold pressures (NULL: none). */
int rod_run_trace(const rod_setup *s, const rod_curvature *curvature, int shapes, rod_run *run);
void rod_run_free(rod_run *run);

/* A pressure program in time: P(t) from p0 to p1 as a ramp over the duration, a step at
 * t = 0+, a sine (p0 + (p1 - p0) (1 - cos(2 pi t / period)) / 2), or a table (time,
 * pressure; linear between its rows, held after the last). */
typedef enum rod_program_kind { PROG_RAMP, PROG_STEP, PROG_SINE, PROG_TABLE } rod_program_kind;
typedef struct rod_program {
    int kind;
    double p0, p1, period, duration; ///< [Pa], [Pa], [s], [s]
    int n;                           ///< table rows
    double *t, *p;                   ///< [s], [Pa]
} rod_program;
double rod_program_pressure(const rod_program *g, double t);

/* kappa_n of the program at t through the curvature model (a bc_rod_program); NaN beyond
 * the model's curve, with failed and failed_p set. */
typedef struct rod_motion_ctx {
    const rod_program *g;
    const rod_curvature *c;
    int failed;
    double failed_p;
} rod_motion_ctx;
double rod_motion_kappa(double t, void *ctx);
/* Add one advance's steps, rejections, iterations and time to a motion's sums. */
void rod_stats_add(bc_rod_stats *sum, const bc_rod_stats *s);

/* A motion: frames evenly spaced in time, each with its pressure, kappa_n, tip, energies. */
typedef struct rod_motion {
    int frames;
    double *time, *pressure, *kappa, *tip, *kinetic, *potential;
    bc_rod_stats stats;
    double mass_per_length, drag_normal, drag_tangent;
} rod_motion;

/* Run the scenario's rod from rest at P(0) for g->duration, by backward Euler (rod.h),
 * kappa_n following P(t) through the curvature model; frames >= 2 evenly spaced, their
 * shapes into run (shape_time set). dyn: the inertia and drag. */
int rod_run_motion(const rod_setup *s, const rod_curvature *curvature, const rod_program *g,
                   const bc_rod_dynamics *dyn, int frames, rod_motion *mo, rod_run *run);
void rod_motion_free(rod_motion *mo);

/* Everything the outputs need. */
typedef struct rod_report {
    const rod_setup *setup;
    const rod_run *run;
    const bend_input *in;      ///< the section's wall (NULL if none was built)
    const bc_section *section; ///< (NULL if none)
    const char *model;         ///< "scaling", "energy", "fem" or "given"
    bool stiffness_given, weight_given, curvature_given;
    double liquid_density; ///< [kg/m^3]
    unsigned flags;
} rod_report;

cJSON *rod_report_json(const rod_report *r);
/* A motion's table, JSON or CSV; and --out DIR: motion.csv, motion.json, tip_motion.png
 * and .svg, the frames' shapes, centerlines (VTK, a series in time) and the last frame's
 * surface, run.json (input and options consumed). */
void rod_motion_print(cli_format format, const rod_motion *mo, const rod_report *r);
int rod_motion_write(const char *dir, int argc, char **argv, cJSON *input, cJSON *options,
                     const rod_motion *mo, const rod_report *r);
void rod_report_print(cli_format format, const rod_report *r);
/* --out DIR: rod.csv, rod.json, the plots, the shapes, the VTK centerlines, and run.json
 * with input (the design, taken) as its resolved input and the resolved rod options
 * (taken) among its results. */
int rod_report_write(const char *dir, int argc, char **argv, cJSON *input, cJSON *options,
                     const rod_report *r);

#endif
