/* bubblecast: a flat interface for other languages (the Python binding's ctypes, or any
 * FFI). Only ints, doubles, arrays of doubles and strings cross it; a design is passed as
 * its JSON text (as a design file, NULL or "" for the default design), or as "@path" to
 * read that file (then messages name it), and read by bc_design_parse, so that a caller resolves inputs exactly as the command line does.
 * Arrays are the caller's, of the length it says. Every function returns a bc_status; on
 * failure bc_last_error() says why, naming the field, its value and the allowed range.
 * Element-wise functions stop at the first bad element and leave the rest unwritten. */
#ifndef BUBBLECAST_API_H
#define BUBBLECAST_API_H

#ifdef __cplusplus
extern "C" {
#endif

/* The library's version, "0.1.0". */
const char *bc_api_version(void);

/* The design resolved (every field, SI numbers) as JSON, the text run.json holds as its
 * input; free with bc_api_free. */
int bc_api_design_resolve(const char *design_json, char **resolved_json);
void bc_api_free(void *p);

/* Eq. 1, Bretherton's film: h_i[k] [m] left by a bubble at capillary number ca[k] in a tube
 * of radius [m], with the coefficient beta (2.65 at low Ca; the design's default). */
int bc_api_film_thickness(double radius, double beta, int n, const double *ca, double *h_i);

/* The design material's curing viscosity mu(t[k]) [Pa s] at times from mixing t[k] [s]
 * (0 <= t < tau_c). */
int bc_api_viscosity(const char *design_json, int n, const double *t, double *mu);

/* Eq. 2: the membrane h_f[k] [m] drained from the waiting time wait[k] [s] to the cure, with
 * the design's material, radius and gravity; and its inverse, the waiting time for h_f.
 * A membrane no thinner than the tube (a wait close to the cure) is BC_ERR_INFEASIBLE. */
int bc_api_eq2(const char *design_json, int n, const double *wait, double *h_f);
int bc_api_wait_for_membrane(const char *design_json, int n, const double *h_f, double *wait);

/* Eq. 3, the scaling law: kappa[k] [1/m] at pressure[k] [Pa] for a membrane h_f [m], with the
 * design's radius and shear modulus; *flags gets the BC_FLAG_* bits raised. */
int bc_api_scaling_curvature(const char *design_json, double h_f, int n, const double *pressure,
                             double *kappa, unsigned *flags);

/* The cast of the design (bc_cast_run): the scalars in values, in the order of
 * bc_api_cast_value_name (BC_API_CAST_VALUES of them), and the wall's profile h(psi) at
 * the design's profile_points angles into psi and h (capacity each; *count gets the
 * profile's points, written unless capacity is too small, BC_ERR_INVALID then); *flags the
 * BC_FLAG_* bits. */
#define BC_API_CAST_VALUES 11
const char *bc_api_cast_value_name(int k);
int bc_api_cast(const char *design_json, double *values, int capacity, double *psi, double *h,
                int *count, unsigned *flags);

/* ---- The experiments (exp_rod.h, exp_bend.h) behind a handle ----------------------------
 * A run returns its status; *result is set (free with bc_api_result_destroy) whenever the
 * run computed something: on success, and on a solver's failure or an observer's stop
 * (BC_CANCELLED), with what was done. */
typedef struct bc_api_result bc_api_result;

/* Told of each equilibrium of a sweep, each frame of a motion: kind (bc_event_kind), the
 * steps done and expected, the parameter (kappa_n [1/m] or t [s]), the pressure [Pa] (NaN
 * if none), the centerline (nodes points, 3 nodes doubles [m], valid during the call) and
 * the stability (1, 0, -1 unknown). Return nonzero to stop the run there. */
typedef int (*bc_api_observer)(int kind, int done, int total, double value, double pressure,
                               int nodes, const double *xyz, int stable, void *user);

/* The rod experiment: options as bc_exp_rod_def_from_json takes them ({"scenario": "hang",
 * "pressure": "0:30kPa:31", "length": "320mm", "hf": "170um"}). node_force: dead loads at
 * the nodes (3 (N + 1) values [N]; count 0 for none). observer may be NULL. */
int bc_api_rod_run(const char *design_json, const char *options_json, const double *node_force,
                   int node_force_count, bc_api_observer observer, void *user,
                   bc_api_result **result);
/* The same with a load callback (rod.h's bc_rod_load_fn: force[3 (N + 1)] at the
 * parameter, or the time in a motion, from the nodes' positions xyz; nonzero stops the run),
 * called once per value, continuation step or time step (NULL: none). */
int bc_api_rod_run_loaded(const char *design_json, const char *options_json,
                          const double *node_force, int node_force_count,
                          int (*load)(double param_or_time, int nodes, const double *xyz,
                                      double *force, void *context),
                          void *load_user, bc_api_observer observer, void *user,
                          bc_api_result **result);
/* The bend experiment: models "scaling,energy,fem" or "all" (NULL: scaling and energy),
 * n pressures from p0 to p1 [Pa] (n 0: the default range), h_f [m] the membrane to cast
 * (NaN: the recipe's). */
int bc_api_bend_run(const char *design_json, const char *models, double p0, double p1, int n,
                    double h_f, bc_api_result **result);
/* The cast experiment of the design (its numbers, its section, its profile). */
/* The bend with its options as a JSON object, the command line's names
 * (bc_exp_bend_def_from_json: "model", "pressure", "hf", "control", "volume", "length", ...). */
int bc_api_bend_run_options(const char *design_json, const char *options_json,
                            bc_api_result **result);
int bc_api_cast_run(const char *design_json, bc_api_result **result);
/* The design programs of the design's goal: model "scaling" (NULL: the default), "energy" or
 * "fem"; samples 0 (the goal's Monte Carlo) or 1 to 10^7; seed -1 (the goal's) or 0 to
 * 2^31 - 1; threads 0 (all) or 1 to 1024. An infeasible goal is BC_OK with the result's
 * "feasible" false and its message. */
int bc_api_program_run(const char *design_json, const char *model, int samples, long seed,
                       int threads, bc_api_observer observer, void *user,
                       bc_api_result **result);
/* The whole chain (exp_chain.h), as `bubblecast run` runs it; its JSON is the stages. */
int bc_api_chain_run(const char *design_json, bc_api_observer observer, void *user,
                     bc_api_result **result);
/* The scaling law fitted to a table of measured curvatures, as `bubblecast fit-bend` fits it
 * (exp_calibrate.h's bc_exp_fit_bend_table): table the CSV's text or "@path"; options as the
 * command's, without dashes ({"radius": "1.6mm", "material": "VPS-16"}). */
int bc_api_fit_bend_run(const char *table, const char *options_json, bc_api_result **result);
/* Hyperelastic laws fitted to a tensile test's table, as `bubblecast fit-elastic` fits them
 * (exp_calibrate.h's bc_exp_fit_elastic_table): table the CSV's text or "@path"; options as
 * the command's, without dashes ({"model": "gent", "stretch_max": 3, "gauge_length": "25mm",
 * "area": "4mm^2"}). */
int bc_api_fit_elastic_run(const char *table, const char *options_json, bc_api_result **result);
/* A photograph measured, as `bubblecast measure WHAT IMAGE` measures it (exp_measure.h):
 * what "section" or "centerline", image its file, options as the command's without dashes
 * ({"scale": "200px/mm", "top": "up"}; {"scale": "20px/mm", "clamp": "left", "hanging": true}). */
int bc_api_measure_run(const char *what, const char *image, const char *options_json,
                       bc_api_result **result);
/* A sweep (sweep.h) into a directory, as `bubblecast sweep SPEC --out DIR`: spec is the
 * spec's JSON text ("@" relative paths from the current directory) or "@path" to read it;
 * options {"out": "DIR" (an existing directory), "threads": 1, "resume": false}. The rows go
 * to DIR/results.sqlite as they finish and DIR/results.csv at the end; *summary_json (free
 * with bc_api_free) gets {"samples", "held_before", "computed", "ok", "infeasible",
 * "invalid", "failed", "seconds", "store", "table", and "optimum" with the spec's
 * "optimise": {"feasible", "evaluations", "message", "values", "outputs", "design",
 * "options"}}, also when the sweep stopped on the way (the rows done are kept). The
 * observer hears each row (kind BC_EVENT_SAMPLE). */
int bc_api_sweep_run(const char *spec, const char *options_json, bc_api_observer observer,
                     void *user, char **summary_json);
void bc_api_result_destroy(bc_api_result *result);
/* The library's serialisation (what the command line prints with --format json); free
 * with bc_api_free. */
int bc_api_result_json(const bc_api_result *result, char **json);
/* Why a run stopped ("" if it did not). */
const char *bc_api_result_message(const bc_api_result *result);
/* The points of a rod result: the equilibria at the values asked (the folds between them
 * are in the JSON's "folds"), or the frames of a motion. */
int bc_api_result_points(const bc_api_result *result);
/* An observable of a rod result at each point into out (capacity values), the lists of its
 * JSON: pressure, kappa_n, tip_angle, force, contraction, lift, ..., tip_x/y/z, stable,
 * negative_modes; for a motion time, pressure, kappa_n, tip_x/y/z, kinetic_energy, potential_energy.
 * Returns the count (>= 0) or a negative status. */
int bc_api_rod_column(const bc_api_result *result, const char *key, double *out, int capacity);

#ifdef __cplusplus
}
#endif
#endif
