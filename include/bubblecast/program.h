/* bubblecast: programming, the chain run backwards, from a wanted motion to a casting
 * recipe (docs/models/program.md).
 *
 * Fingers (the paper's Fig. 1c): a straight sample of segments (digits) cast one after
 * another along one tube with one bubble, each with its own waiting time tau_w (the start
 * of its final drainage, set by turning its part of the mold a full turn at that time), so
 * that each has its own membrane h_f and bends by its own angle under one pressure ramp.
 * Finger k is to reach the bend angle theta_k at the pressure P_k; free of load, its bend
 * is the arc of its natural curvature, theta_k(P) = kappa(P; h_f,k) L_k, so:
 *   kappa_k = theta_k / L_k,
 *   h_f,k   = [C (P_k R / G)^alpha / (kappa_k R^2)]^(1/(alpha - 1))   (Eq. 3 inverted),
 *   tau_w,k from 1/h_f^2 = 1/h_i^2 + 2 rho g J(tau_w, tau_c) / (3 R)  (Eq. 2 with the
 *            memory of the deposited film h_i, J the fluidity integral of the melt),
 * and the bubble of the base recipe's drive (capillary number, speed, flow rate or film)
 * deposits h_i = R 1.34 Ca^(2/3) / (1 + 1.34 beta Ca^(2/3)) (Eq. 1), at the speed U = Ca
 * gamma / mu(t_inject) and the syringe flow rate Q = pi (R - h_i)^2 U. The forward chain
 * (bc_cast_run, then the scaling law) gives back the targets to its quadrature's tolerance.
 *
 * Feasibility, for each finger: its part of the mold is turned at tau_w once the bubble
 * has crossed the whole sample (t_inject + L / U) and before the cure (tau_c), which bounds
 * h_f between the film drained from the bubble's leaving to tau_c and the deposited h_i; a
 * target outside says which pressures (at that angle) or which angles (at that pressure)
 * are reachable, and what the recipe must change (a faster or earlier bubble when the melt
 * could drain thin enough from an earlier start). */
#ifndef BUBBLECAST_PROGRAM_H
#define BUBBLECAST_PROGRAM_H

#include "bubblecast/base.h"
#include "bubblecast/cast.h"
#include "bubblecast/energy.h"
#include "bubblecast/experiment.h"
#include "bubblecast/fem.h"
#include "bubblecast/inflate.h"

#ifdef __cplusplus
extern "C" {
#endif

#define BC_PROGRAM_MAX_FINGERS 16

/* A finger's target. */
typedef struct bc_program_finger {
    double length;   ///< L_k [m], typ. 0.01 (> 0)
    double angle;    ///< theta_k, its bend angle at P_k [rad], typ. pi/2 (> 0)
    double pressure; ///< P_k, its activation pressure [Pa], typ. 2e4 (> 0)
} bc_program_finger;

/* A finger's recipe. */
typedef struct bc_program_finger_recipe {
    double from, to;             ///< its place along the sample [m]
    double kappa;                ///< natural curvature at P_k [1/m]
    double h_f;                  ///< its membrane [m]
    double wait_time;            ///< tau_w,k from mixing [s]
    int order;                   ///< its rank in the closing sequence (0: first)
    int feasible;                ///< 1 if its recipe exists
    double h_f_min, h_f_max;     ///< the membranes the recipe can drain to: from the bubble's
                                 ///< leaving the sample (injection_end), h_i [m]
    double p_min, p_max;         ///< the pressures giving theta_k with those membranes [Pa]
    double angle_min, angle_max; ///< the angles reachable at P_k with them [rad]
    unsigned flags;              ///< BC_FLAG_* (the scaling law outside its fitted range)
} bc_program_finger_recipe;

typedef struct bc_program_fingers_result {
    int n;
    bc_program_finger_recipe finger[BC_PROGRAM_MAX_FINGERS];
    double length;        ///< the sample [m]
    double h_i;           ///< the deposited film [m]
    double ca;            ///< the bubble's capillary number [-]
    double speed;         ///< its speed [m/s]
    double flow_rate;     ///< the syringe pump's flow rate [m^3/s]
    double inject_time;   ///< the injection, from mixing [s]
    double injection_end; ///< when the bubble has crossed the sample [s]
    double first_turn;    ///< the earliest tau_w [s]
    double cure_time;     ///< tau_c [s]
    int feasible;         ///< every finger feasible and the steps in the working time
    char message[8192];   ///< why not, and what would make it feasible
} bc_program_fingers_result;

/* The recipe for n fingers (1 to BC_PROGRAM_MAX_FINGERS) laid end to end along the
 * sample, from the base recipe (material, radius, the bubble's drive, inject_time: NaN
 * means 60 s after mixing, the filling) and the scaling law. Returns BC_OK with
 * out->feasible 0 and the message set when a target cannot be met (every finger's
 * bounds filled); BC_ERR_INVALID on bad input, naming the field. */
int bc_program_fingers(const bc_cast_def *base, const bc_scaling_law *law,
                       const bc_program_finger *fingers, int n, bc_program_fingers_result *out);

/* The predicted bend angle of finger k at pressure P [rad] (the scaling law with its h_f). */
double bc_program_finger_angle(const bc_cast_def *base, const bc_scaling_law *law,
                               const bc_program_finger_recipe *finger, double pressure);

/* The same through the energy model (energy.h) or the cross-section FEM (fem.h) instead of
 * the scaling law: each finger's waiting time a root of its bend angle at P_k, cast forward
 * and inflated by the model (src/program/finger_model.c). A target past the limit point of
 * the membranes that would give it (the pressure maximum where a thin membrane balloons) is
 * infeasible; the message says so. p_min and p_max are not computed (NaN); angle_min and
 * angle_max are the angles at P_k of the thickest membrane the model takes and of the
 * thinnest that holds P_k. */
typedef enum bc_program_model {
    BC_PROGRAM_SCALING = 0, ///< the scaling law, Eq. 3 (closed forms: bc_program_fingers)
    BC_PROGRAM_ENERGY = 1,  ///< the energy model
    BC_PROGRAM_FEM = 2,     ///< the cross-section FEM
} bc_program_model;

typedef struct bc_program_inflation {
    int model;            ///< bc_program_model
    bc_energy_def energy; ///< its settings for BC_PROGRAM_ENERGY
    bc_fem_def fem;       ///< for BC_PROGRAM_FEM (its shear modulus: the material's)
} bc_program_inflation;

bc_program_inflation bc_program_inflation_default(int model);

int bc_program_fingers_model(const bc_cast_def *base, const bc_program_inflation *model,
                             const bc_program_finger *fingers, int n,
                             bc_program_fingers_result *out);

/* A finger's bend at P through the model (its recipe cast forward) [rad]; NaN past its
 * limit point. */
double bc_program_finger_angle_model(const bc_cast_def *base, const bc_program_inflation *model,
                                     const bc_program_finger_recipe *finger, double pressure);

/* A finger's bend through the model at n pressures (p_max (i + 1) / n) [rad]: one cast and
 * one continuation; NaN from its limit point on. */
int bc_program_finger_sweep_model(const bc_cast_def *base, const bc_program_inflation *model,
                                  const bc_program_finger_recipe *finger, double p_max, int n,
                                  double *angles);

/* ---- Uncertainty: the casting's scatter by Monte Carlo.
 * Each sample draws the material's mu0, tau_c, n and G, the tube's radius, the bubble's speed
 * (its capillary number, Ca ~ U) and every turn's time around the recipe's values, and casts
 * and inflates the designed fingers forward: the film h_i (Eq. 1), each finger's membrane
 * (the drainage from its drawn turn to the drawn cure, with h_i's memory), and the pressure
 * at which it reaches its target angle (the scaling law). A sample whose turn falls before
 * its drawn bubble has left the sample or after its cure, or whose film is thinner than the
 * membrane it would drain to, is not castable:
 * counted apart. The draws of sample s come from a generator seeded by a hash of (seed, s),
 * distinct for every sample of a run, so the results do not depend on the number of threads (OpenMP
 * across samples), and the statistics are taken over the samples in their order. */
typedef struct bc_program_scatter {
    double mu0;           ///< relative standard deviation (or half-range) of mu0 [-], typ. 0.1
    double cure_time;     ///< standard deviation of tau_c [s], typ. 20
    double exponent;      ///< of n [-], typ. 0.1
    double shear_modulus; ///< relative, of G [-], typ. 0.05
    double radius;        ///< of R [m], typ. 2e-5
    double timing;        ///< of each turn's time [s], typ. 3
    double speed;         ///< relative, of the bubble's speed [-], typ. 0.1
    int uniform;          ///< 0: normal draws, the values standard deviations; 1: uniform
                          ///< draws, the values half-ranges (the draw within +-value)
} bc_program_scatter;

bc_program_scatter bc_program_scatter_default(void);

/* A band: mean, standard deviation and the 2.5, 50 and 97.5% quantiles. */
typedef struct bc_program_band {
    double mean, sd, q025, q500, q975;
} bc_program_band;

#define BC_PROGRAM_MC_PRESSURES 12

typedef struct bc_program_mc_result {
    int samples;                                      ///< drawn
    int castable;                                     ///< of them, castable
    bc_program_band h_f[BC_PROGRAM_MAX_FINGERS];      ///< each finger's membrane [m]
    bc_program_band pressure[BC_PROGRAM_MAX_FINGERS]; ///< each finger's activation [Pa]
    bc_program_band h_i;                              ///< the deposited film [m]
    /* kappa(P): each finger's natural curvature at the pressures kappa_pressure, (i + 1) /
     * BC_PROGRAM_MC_PRESSURES of 1.25 times the largest activation pressure [Pa]; in every
     * sample kappa(P) / kappa(P') = (P / P')^alpha (the scaling law), so the bands scale */
    double kappa_pressure[BC_PROGRAM_MC_PRESSURES];
    bc_program_band kappa[BC_PROGRAM_MAX_FINGERS][BC_PROGRAM_MC_PRESSURES]; ///< [1/m]
    double in_order; ///< the fraction of castable samples whose fingers reach their targets
                     ///< in the designed order (by increasing activation pressure)
    int threads;     ///< used
    double time_s;   ///< wall-clock
} bc_program_mc_result;

/* The older progress hook of bc_program_fingers_mc, report(user, done, total) on the calling
 * thread, kept for the callers written before the experiments' observer (experiment.h),
 * which supersedes it (bc_program_fingers_mc_observe): the observer is told the same steps
 * and can also stop the run. A zeroed struct, or NULL, reports nothing. */
typedef struct bc_program_progress {
    void (*report)(void *user, int done, int total);
    void *user;
} bc_program_progress;

/* Monte Carlo of the designed fingers (design from bc_program_fingers, feasible) under the
 * scatter: samples 1 to 10^7, threads 0 for OpenMP's default. h_f_samples (may be NULL) gets
 * samples x n membranes, sample-major (NaN for a sample that is not castable). progress (may
 * be NULL) hears of the samples done, in 20 blocks. */
int bc_program_fingers_mc(const bc_cast_def *base, const bc_scaling_law *law,
                          const bc_program_finger *targets, const bc_program_fingers_result *design,
                          const bc_program_scatter *scatter, int samples, unsigned long seed,
                          int threads, bc_program_mc_result *out, double *h_f_samples,
                          const bc_program_progress *progress);

/* The same, told to an observer (experiment.h; may be NULL): after each of 20 blocks of
 * samples (one block under 20 samples), an event of stage "Monte Carlo", kind
 * BC_EVENT_SAMPLE, done the samples drawn so far of total. When the observer asks to stop,
 * the run returns BC_CANCELLED after that block (unless it was the last), with out's
 * statistics over the samples drawn (out->samples of them; h_f_samples NaN past them). Neither the blocks nor the
 * threads change a sample's draws, so a stopped run's statistics are those of a run of
 * out->samples samples. */
int bc_program_fingers_mc_observe(const bc_cast_def *base, const bc_scaling_law *law,
                                  const bc_program_finger *targets,
                                  const bc_program_fingers_result *design,
                                  const bc_program_scatter *scatter, int samples,
                                  unsigned long seed, int threads, bc_program_mc_result *out,
                                  double *h_f_samples, const bc_observer *observer);

/* ---- Target shape: the waiting-time profile that bends the actuator into a centerline.
 * A straight actuator of length L, clamped at the origin along +x with its membrane on the
 * -y side (it bends towards +y when inflated; with gravity its weight acts along -y, net of
 * the liquid's buoyancy), cut into K equal segments, each with its own tau_w. A segment's
 * tau_w gives its membrane (the drainage from tau_w with h_i's memory), hence its natural
 * curvature at P (the scaling law) and its section's stiffness and weight (the cast section,
 * interpolated between casts at 9 waiting times); the rod engine gives the shape at P
 * (rod.h, N segments). NLopt's BOBYQA (bounded, derivative-free) minimises the mean square
 * distance between the rod's centerline and the target's points, at the target's arc
 * lengths, over the K waiting times between the bubble's leaving the sample and the
 * waiting time of a membrane of 0.9 h_i. */
typedef struct bc_program_shape_def {
    double length;          ///< L [m], typ. 0.08
    int segments;           ///< K, 1 to BC_PROGRAM_MAX_FINGERS, typ. 8
    int controls;           ///< 0: a piecewise-constant profile, one waiting time per segment;
                            ///< 2 to K: a smooth profile, the natural curvature at P linear
                            ///< between this many control points spread over [0, L] (the
                            ///< optimisation's variables), sampled at each segment's middle,
                            ///< typ. 0
    double pressure;        ///< P [Pa], typ. 3e4
    int nodes;              ///< the rod's N, typ. 100 (4 to 10000)
    int gravity;            ///< 1: the weight acts (along -y), typ. 0
    double liquid_density;  ///< of the surrounding liquid [kg/m^3], typ. 0
    const double *target;   ///< M points of the target centerline (x, y, z) [m]
    const double *target_s; ///< their arc lengths [m], NULL: evenly spaced over (0, L]
    int target_points;      ///< M, 1 to 10000
    double tolerance;       ///< NLopt's relative tolerance on the waiting times, typ. 1e-8
    int max_evaluations;    ///< typ. 4000
    const double *initial;  ///< K first waiting times [s], NULL: the middle of the range
    /* told after each evaluation: stage "shape optimisation", kind BC_EVENT_SAMPLE, done the
     * evaluations so far, total their budget; when it asks to stop, no further evaluation
     * is made and bc_program_shape returns BC_CANCELLED with the best waiting times found so
     * far (evaluations = those done) */
    bc_observer observer;
} bc_program_shape_def;

bc_program_shape_def bc_program_shape_def_default(void);

typedef struct bc_program_shape_result {
    int segments;
    double wait_time[BC_PROGRAM_MAX_FINGERS];         ///< [s]
    double h_f[BC_PROGRAM_MAX_FINGERS];               ///< [m]
    double kappa[BC_PROGRAM_MAX_FINGERS];             ///< natural curvature at P [1/m]
    double bending_stiffness[BC_PROGRAM_MAX_FINGERS]; ///< [N m^2]
    double wait_min, wait_max;                        ///< the bounds [s]
    int controls;                                     ///< the smooth profile's (0: none)
    double control_kappa[BC_PROGRAM_MAX_FINGERS];     ///< its curvatures at P there [1/m]
    double rms;       ///< root mean square distance to the target's points / L
    double max_error; ///< the largest distance / L
    int evaluations;  ///< rod solves
    int nlopt_status; ///< NLopt's result code (> 0: converged)
    double time_s;    ///< wall-clock
} bc_program_shape_result;

/* The waiting times for the target shape (the best the bounds allow: rms says how close).
 * A rod that cannot be solved at some evaluation counts as the worst objective there.
 * BC_ERR_NO_CONVERGENCE, with the result of the last point filled, if NLopt failed or
 * stopped at max_evaluations before its tolerance, or the result's rod fails; BC_CANCELLED,
 * with the result of the best point so far filled, if def->observer stopped it. */
int bc_program_shape(const bc_cast_def *base, const bc_scaling_law *law,
                     const bc_program_shape_def *def, bc_program_shape_result *out);

/* The forward model the optimisation uses: the rod's centerline at P (N + 1 points into
 * xyz [m]) for the K waiting times. */
int bc_program_shape_forward(const bc_cast_def *base, const bc_scaling_law *law,
                             const bc_program_shape_def *def, const double *wait_times,
                             double *xyz);

/* ---- A gripper and a muscle on one supply (Fig. 4c).
 * The gripper's fingers (one recipe) close to their angle at P_g; the muscle, a straight
 * actuator hanging from its top under its weight and the load M at its end (the rod
 * command's lift scenario: clamped pointing down, d1 = +x, self-contact of the tube), is to
 * lift the load by a height at the higher pressure P_m. The gripper's recipe is a finger's
 * (bc_program_fingers). The muscle's is the waiting time whose membrane gives, through its
 * natural curvature at P_m (the scaling law) and its cast section's stiffness and weight,
 * the wanted lift when inflated from rest (the engine's quasi-static sweep from kappa_n = 0,
 * through the folds a real muscle snaps through): a root in the waiting time (GSL's Brent)
 * between the bubble's leaving the sample and the waiting time of a membrane of 0.9 h_i. */
typedef struct bc_program_lift_def {
    double gripper_length;   ///< [m], typ. 0.02
    double gripper_angle;    ///< its fingers' closing angle [rad], typ. pi/2
    double gripper_pressure; ///< P_g [Pa], typ. 3e4
    double muscle_length;    ///< [m], typ. 0.2
    double lift;             ///< the load's rise at P_m [m], typ. 0.02
    double mass;             ///< the load at the muscle's end [kg], typ. 2e-3
    double muscle_pressure;  ///< P_m > P_g [Pa], typ. 5e4
    double liquid_density;   ///< of the surrounding liquid [kg/m^3], typ. 0
    int nodes;               ///< the muscle rod's N, typ. 100
    int planar;              ///< 1: the muscle coils in its plane; 0: in 3D with the rod
                             ///< command's imperfection (the membrane turned by 0.01 rad)
} bc_program_lift_def;

bc_program_lift_def bc_program_lift_def_default(void);

typedef struct bc_program_lift_result {
    bc_program_fingers_result gripper; ///< the gripper's finger and the bubble
    double muscle_wait;                ///< the muscle's tau_w [s]
    double muscle_h_f;                 ///< its membrane [m]
    double muscle_kappa;               ///< its natural curvature at P_m [1/m]
    double muscle_stiffness;           ///< its bending stiffness about the bend [N m^2]
    double muscle_weight;              ///< its net weight per length [N/m]
    double lift_achieved;              ///< the muscle's lift at P_m with that recipe [m]
    double lift_min, lift_max;         ///< the lifts at P_m over the waiting times' range [m]
    double lift_at_grip;               ///< the muscle's lift when the gripper closes [m]
    int iterations;                    ///< of the root
    int feasible;
    char message[8704];
} bc_program_lift_result;

/* The pair of recipes. BC_OK with feasible 0 and the message when a target cannot be met. */
int bc_program_lift(const bc_cast_def *base, const bc_scaling_law *law,
                    const bc_program_lift_def *def, bc_program_lift_result *out);

/* The states along a pressure ramp: at each of the n pressures (increasing from 0), the
 * gripper's angle [rad] and the muscle's lift [m], inflated from rest through them. */
int bc_program_lift_states(const bc_cast_def *base, const bc_scaling_law *law,
                           const bc_program_lift_def *def, const bc_program_lift_result *res,
                           const double *pressures, int n, double *gripper_angle, double *lift);

#ifdef __cplusplus
}
#endif

#endif
