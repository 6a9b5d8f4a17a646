/* bubblecast: the experiments, the library's front door.
 *
 * Each experiment of the chain (the cast, the bend by each inflation model, the rod's
 * scenarios, a motion, a network, the design programs, the whole chain) has the same life
 * cycle:
 *
 *     bc_exp_X_def def;  bc_exp_X_def_init(&def);   // defaults, SI units on every field
 *     def.field = ...;                                // the caller's choices
 *     bc_exp_X_result *r = NULL;
 *     int s = bc_exp_X_run(&def, &observer, &r);      // observer may be NULL
 *     ... r's arrays, per-point flags, solver statistics ...
 *     char *json = bc_exp_X_json(r);                  // the one serialisation (src/io)
 *     bc_exp_X_destroy(r);
 *
 * A run returns a bc_status. On BC_OK, BC_LIMIT_POINT or BC_CANCELLED, and on a solver's
 * failure (BC_ERR_NO_CONVERGENCE ...), *result holds what was computed up to where it stopped,
 * with the reason in its message; on bad input (BC_ERR_INVALID ...) *result is NULL and
 * bc_last_error() names the field, its value, its unit and the allowed range. A run reads
 * its definition only (never a global), prints nothing and touches no file, so that runs
 * on different threads at once give the bits a serial run gives.
 *
 * The experiments' headers: exp_bend.h (cast, section, bend), exp_rod.h (rod scenarios,
 * motion, networks), exp_program.h (fingers, target shape, lift, Monte Carlo), exp_chain.h
 * (the whole chain), exp_figures.h (the paper's figures). Each declares its bc_exp_X_json (and _csv), made in src/io/result_X.c:
 * the text the command line prints, run.json holds and the bindings return. How they fit
 * together, and how a scenario is added: docs/architecture.md. */
#ifndef BUBBLECAST_EXPERIMENT_H
#define BUBBLECAST_EXPERIMENT_H

#include "bubblecast/base.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What a run tells its observer, between two of its steps. */
typedef enum bc_event_kind {
    BC_EVENT_STEP = 0,        ///< a step of a long computation (a model, a sample block)
    BC_EVENT_EQUILIBRIUM = 1, ///< a rod equilibrium of a sweep or trace (xyz set)
    BC_EVENT_FRAME = 2,       ///< a frame of a motion (xyz set, value the time)
    BC_EVENT_SAMPLE = 3,      ///< Monte Carlo samples or optimiser evaluations done
} bc_event_kind;

typedef struct bc_event {
    const char *stage;  ///< what runs: "rod sweep", "rod motion", "network motion", "fem", ...
    int kind;           ///< bc_event_kind
    int done;           ///< steps done so far (1-based at the first event)
    int total;          ///< steps expected (0: not known in advance)
    double value;       ///< the step's parameter in SI (kappa_n [1/m], time [s], P [Pa]), or NaN
    double pressure;    ///< the pressure there [Pa], or NaN
    int nodes;          ///< rod nodes in xyz (0: no state)
    const double *xyz;  ///< the centerline, 3 nodes [m]; valid during the call only
    int stable;         ///< an equilibrium's stability (1 stable, 0 not, -1 not known)
} bc_event;

/* Called on the running thread; returns 0 to go on, anything else to stop the run at
 * this step (the run then returns BC_CANCELLED with what it computed so far). */
typedef int (*bc_observer_fn)(const bc_event *event, void *user);

typedef struct bc_observer {
    bc_observer_fn fn; ///< NULL: nothing is told, nothing stops
    void *user;
} bc_observer;

/* Tell the observer (NULL, or NULL fn: nothing). Returns nonzero when it asks to stop. */
int bc_observe(const bc_observer *observer, const bc_event *event);

/* An event with no state: value and pressure NaN, no nodes, stability unknown. */
bc_event bc_event_step(const char *stage, int kind, int done, int total);

/* n values evenly from v0 to v1 (n = 1: v1), the ends exactly as given: the grids of
 * pressures, curvatures and elongations every experiment and every binding uses. */
void bc_linspace(double v0, double v1, int n, double *v);

#ifdef __cplusplus
}
#endif
#endif
