/* bubblecast: sweeps, the library's experiments over many designs and options at once.
 *
 * A sweep spec (JSON with // comments, as design files) names a base design, one command
 * (rod, bend, cast, or design: the design programs), its options as the command line names
 * them, the variables varied (a design key path "cast.radius", or an option "options.length";
 * each a list of values, or a continuous range {"from", "to", "log"}), how they are sampled
 * (grid, lhs, random, or explicit rows), and the outputs kept (any number of the command's
 * JSON, or an array's element at the last pressure or at a named one):
 *
 *     bc_sweep_spec *spec = NULL;
 *     bc_sweep_spec_load("spec.json", &spec);       // validated whole, before anything runs
 *     bc_sweep_row row;  bc_sweep_row_init(spec, &row);
 *     bc_sweep_run_row(spec, 17, &row);             // row 17, on any thread, any machine
 *     bc_sweep_row_free(&row);
 *     bc_sweep_spec_destroy(spec);
 *
 * Row i's values are a pure function of (spec, i): the pseudo-random numbers come from the
 * seed and the index through splitmix64 (Steele, Lea and Flood, OOPSLA 2014), never from a
 * stream, and the Latin hypercube's strata from a keyed permutation of [0, N) (a Feistel
 * network walked in cycles), so that any subset of rows can be computed anywhere and gives
 * the bits a serial run gives. The store (SQLite, WAL mode) commits each row as it is
 * inserted; a sweep resumed computes only the rows the store lacks.
 *
 * A row's status: ok; infeasible (a design program whose goal cannot be met); invalid (a
 * value the design reader or the command refused: the message says which); failed (a solver
 * that did not converge: its message, and whatever outputs it computed). An output that is
 * absent or not finite is NaN in the row and NULL in the store, never a number.
 *
 * For sharding over processes (MPI or a batch queue): bc_sweep_run with rank and size runs
 * the rows i with i % size == rank; bc_sweep_row_json serialises a row to one line of JSON
 * (every double read back to the same bits) and bc_sweep_store_insert_json inserts such a
 * line, so that the rank that owns the store gathers the others' rows. */
#ifndef BUBBLECAST_SWEEP_H
#define BUBBLECAST_SWEEP_H

#include "bubblecast/base.h"
#include "bubblecast/experiment.h"

#include <stdbool.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The most samples a spec may ask for, and the most variables and outputs. */
#define BC_SWEEP_MAX_SAMPLES   10000000L
#define BC_SWEEP_MAX_VARIABLES 32
#define BC_SWEEP_MAX_OUTPUTS   64
#define BC_SWEEP_MAX_LIST      1000
#define BC_SWEEP_MESSAGE       512

typedef enum bc_sweep_command {
    BC_SWEEP_ROD = 0,
    BC_SWEEP_BEND = 1,
    BC_SWEEP_CAST = 2,
    BC_SWEEP_DESIGN = 3,
} bc_sweep_command;

typedef enum bc_sweep_method {
    BC_SWEEP_GRID = 0,
    BC_SWEEP_LHS = 1,
    BC_SWEEP_RANDOM = 2,
    BC_SWEEP_ROWS = 3,
} bc_sweep_method;

typedef enum bc_sweep_status {
    BC_SWEEP_OK = 0,
    BC_SWEEP_INFEASIBLE = 1,
    BC_SWEEP_INVALID = 2,
    BC_SWEEP_FAILED = 3,
} bc_sweep_status;
/* "ok", "infeasible", "invalid", "failed"; the status of a name, or -1. */
const char *bc_sweep_status_name(int status);
int bc_sweep_status_find(const char *name);

typedef struct bc_sweep_spec bc_sweep_spec;

/* Read and validate a spec: every key, every value's unit and range (the design reader's own
 * checks, applied to both ends of each range and to each listed value, and the command's
 * options reader), the outputs among the command's. source names it in messages; base_dir is
 * where "@design.json" is found (NULL: the current directory). BC_ERR_PARSE or
 * BC_ERR_INVALID with a message naming the key path ("vary.cast.radius.from: ..."). */
int bc_sweep_spec_parse(const char *text, const char *source, const char *base_dir,
                        bc_sweep_spec **out);
/* The same from a file, "@design.json" relative to it. */
int bc_sweep_spec_load(const char *path, bc_sweep_spec **out);
void bc_sweep_spec_destroy(bc_sweep_spec *spec);
/* Whether a JSON text (comments allowed) is a sweep spec rather than a design: a top-level
 * object with a "command" or a "vary" key (no design has either). */
bool bc_sweep_spec_detect(const char *text);

/* What a spec holds. */
long bc_sweep_spec_samples(const bc_sweep_spec *spec); ///< N, rows 0 .. N-1
int bc_sweep_spec_command(const bc_sweep_spec *spec);  ///< bc_sweep_command
int bc_sweep_spec_method(const bc_sweep_spec *spec);   ///< bc_sweep_method
int bc_sweep_spec_variables(const bc_sweep_spec *spec);
int bc_sweep_spec_outputs(const bc_sweep_spec *spec);
/* The spec's text as read, the base design file's text when it names one (else ""), and
 * the hash of both (16 hex digits, FNV-1a 64): a store refuses to resume another spec. */
const char *bc_sweep_spec_text(const bc_sweep_spec *spec);
const char *bc_sweep_spec_hash(const bc_sweep_spec *spec);

typedef struct bc_sweep_variable {
    const char *key;    ///< as the spec's "vary" names it: "cast.radius", "options.length"
    const char *column; ///< its column: "cast_radius_m", "material"
    bool categorical;   ///< a list of words (a TEXT column): values are indices in it
    bool continuous;    ///< a range {"from", "to"} (else a list of values)
    bool log;           ///< sampled uniformly in log
    double from, to;    ///< a range's ends [SI]
    const char *unit;   ///< its SI unit ("m", "Pa", "" dimensionless)
    int count;          ///< a list's values
} bc_sweep_variable;
int bc_sweep_spec_variable(const bc_sweep_spec *spec, int k, bc_sweep_variable *out);
/* A categorical variable's value j as the spec gives it ("VPS-16"), or NULL. */
const char *bc_sweep_spec_label(const bc_sweep_spec *spec, int k, int j);
/* Output j's column: the key with '_' for '.', "_at_10000Pa" for a named pressure. */
const char *bc_sweep_spec_output(const bc_sweep_spec *spec, int j);

/* One row: its values (SI; a categorical value's index in its list) and outputs (NaN:
 * NULL). */
typedef struct bc_sweep_row {
    long sample;
    int status; ///< bc_sweep_status
    int variables, outputs;
    double *value;                  ///< [variables]
    double *output;                 ///< [outputs], NaN where absent
    char message[BC_SWEEP_MESSAGE]; ///< why not ok ("" when ok)
} bc_sweep_row;
/* Arrays sized for spec (BC_ERR_NOMEM otherwise); free with bc_sweep_row_free. */
int bc_sweep_row_init(const bc_sweep_spec *spec, bc_sweep_row *row);
void bc_sweep_row_free(bc_sweep_row *row);

/* Row i's values alone (a pure function of spec and i), 0 <= i < N. */
int bc_sweep_sample(const bc_sweep_spec *spec, long i, double *values);
/* The design file's text and the options' JSON text of row i, as they are run (free with
 * bc_io_free): what a caller runs to get row i directly. */
int bc_sweep_row_inputs(const bc_sweep_spec *spec, long i, char **design_json, char **options_json);
/* Compute row i: the values applied to a copy of the base design (in its JSON tree, before
 * the design reader) and to the options, the command's experiment run, the outputs read from
 * its JSON. BC_OK whatever the row's status (which is in row); BC_ERR_NOMEM or
 * BC_ERR_INVALID (i out of range) otherwise. */
int bc_sweep_run_row(const bc_sweep_spec *spec, long i, bc_sweep_row *row);
/* The same for values of the caller's (SI; a categorical value's index), recorded as sample
 * (an optimiser's evaluation: -1). */
int bc_sweep_run_values(const bc_sweep_spec *spec, const double *values, long sample,
                        bc_sweep_row *row);

/* ---- Optimising over the spec's continuous variables ----------------------------------- */

/* The spec has an "optimise" section: {"maximise": "force" (or "minimise"), "subject_to":
 * {"tip_angle": {"max": 1.5}, ...} (outputs' bounds, SI), "evaluations": 200 (the rows it
 * may compute), "tolerance": 1e-4 (the variables' relative change at which it stops)}. */
bool bc_sweep_spec_optimises(const bc_sweep_spec *spec);
/* Its objective is maximised (else minimised). */
bool bc_sweep_spec_maximises(const bc_sweep_spec *spec);

typedef struct bc_sweep_optimum {
    int status;      ///< BC_OK: stopped at the tolerance or the evaluations allowed
    bool feasible;   ///< the best row meets every constraint
    int evaluations; ///< rows computed
    double objective;      ///< the best row's objective (an output) [SI], NaN if none
    bc_sweep_row row;      ///< the best row (sample -1), its values and outputs
    char message[BC_SWEEP_MESSAGE]; ///< how it stopped, in words
} bc_sweep_optimum;

/* Optimise the objective over the continuous variables with NLopt's COBYLA (Powell 1994:
 * derivative-free, with inequality constraints; each evaluation a row), the categorical and
 * listed variables held at start's values, from start (a row of the sweep, e.g. its best;
 * NULL: the ranges' midpoints and each list's first value), in the variables scaled to
 * [0, 1] (in log for log ranges). A row that is not ok counts as the worst objective met
 * so far, its constraints violated. Deterministic: the same spec and start give the same
 * optimum. The observer hears each evaluation (stage "optimise"). Free with
 * bc_sweep_optimum_free. */
int bc_sweep_optimise(const bc_sweep_spec *spec, const bc_sweep_row *start,
                      const bc_observer *obs, bc_sweep_optimum *out);
void bc_sweep_optimum_free(bc_sweep_optimum *o);
/* Whether row meets the spec's constraints (an ok row whose constrained outputs are within
 * their bounds), and its objective (NaN when it has none). */
bool bc_sweep_row_feasible(const bc_sweep_spec *spec, const bc_sweep_row *row, double *objective);
/* The design file and the options that make values, as they would be run, with the recipe
 * cast: a membrane asked by an option "hf" becomes the cast's waiting time in the design
 * ("cast.wait", inverting Eq. 2 as the command does) and leaves the options. Free both with
 * bc_io_free. */
int bc_sweep_design_of(const bc_sweep_spec *spec, const double *values, char **design_json,
                       char **options_json);

/* A row as one line of JSON (no newline): {"sample": i, "status": "ok", "message": "",
 * "values": [...], "outputs": [...]} with nulls for NaN, every double read back to the same
 * bits; and back (BC_ERR_PARSE naming what is wrong). Free the text with bc_io_free. */
char *bc_sweep_row_json(const bc_sweep_spec *spec, const bc_sweep_row *row);
int bc_sweep_row_parse(const bc_sweep_spec *spec, const char *line, bc_sweep_row *row);

/* Called with each row done, by one thread at a time; nonzero stops the sweep (the rows
 * under way finish, no new one starts). */
typedef int (*bc_sweep_row_fn)(const bc_sweep_row *row, void *user);

typedef struct bc_sweep_def {
    const bc_sweep_spec *spec;
    int threads;               ///< OpenMP threads over rows, 1 to 1024 (default 1; rows'
                               ///< values do not depend on it)
    long rank, size;           ///< run rows i with i % size == rank (default 0, 1)
    const unsigned char *done; ///< N flags: rows to skip (NULL: none)
    bc_sweep_row_fn on_row;    ///< each row (may be NULL)
    void *user;
} bc_sweep_def;

typedef struct bc_sweep_stats {
    long rows; ///< computed by this call
    long ok, infeasible, invalid, failed;
    double seconds; ///< wall time
} bc_sweep_stats;

void bc_sweep_def_init(bc_sweep_def *def);
/* Run the rows of def (observer: stage "sweep", BC_EVENT_SAMPLE after each row, from within
 * the writer's critical section; nonzero stops as on_row does). BC_OK, BC_CANCELLED when
 * stopped, BC_ERR_NOMEM, or BC_ERR_INVALID for a bad definition. stats (may be NULL) filled
 * always. */
int bc_sweep_run(const bc_sweep_def *def, const bc_observer *obs, bc_sweep_stats *stats);

typedef struct bc_sweep_store bc_sweep_store;

/* The process was started by mpirun (Open MPI's environment): bc_sweep_run_world applies. */
bool bc_sweep_world_launched(void);
/* The sweep over the MPI world mpirun started, Open MPI opened at run time (the tool links
 * none): rank 0 holds the store (store: its own, NULL on the other ranks), reads the rows it
 * has and sends every rank the spec's hash and those flags; each rank runs the rows
 * i % size == rank not held, with def->threads threads; the other ranks send rank 0 each row
 * as bc_sweep_row_json's line as it finishes, and rank 0 stores its own and theirs as they
 * come (def->on_row, if any, is called on rank 0 after each row is stored; def->rank, size
 * and done are the world's). A rank whose spec is not rank 0's stops every rank before any
 * row. *rank_out gets this process's rank; stats are the world's on rank 0, this rank's on
 * the others. The same rows, bit for bit, as one process. */
int bc_sweep_run_world(const bc_sweep_def *def, bc_sweep_store *store, const bc_observer *obs,
                       bc_sweep_stats *stats, int *rank_out);

/* ---- The store: DIR/results.sqlite ----------------------------------------------------- */

/* Open the store at path for spec: a new one (BC_ERR_IO "... already holds a sweep" if the
 * file exists and resume is false), or an existing one (resume: its spec's hash must be
 * spec's, else BC_ERR_INVALID). Tables: results (sample INTEGER PRIMARY KEY, a column per
 * variable, REAL in SI or TEXT, a REAL column per output, status TEXT, message TEXT) and
 * spec (text, base, hash); WAL mode, each row its own transaction. */
int bc_sweep_store_open(const char *path, const bc_sweep_spec *spec, bool resume,
                        bc_sweep_store **out);
void bc_sweep_store_close(bc_sweep_store *store);
/* The rows held: done[i] = 1 for each (done has N bytes, zeroed first), *count of them. */
int bc_sweep_store_done(bc_sweep_store *store, unsigned char *done, long *count);
/* Insert (and commit) one row; a row already held is BC_ERR_INVALID. */
int bc_sweep_store_insert(bc_sweep_store *store, const bc_sweep_row *row);
/* Insert a row serialised by bc_sweep_row_json (another process's). */
int bc_sweep_store_insert_json(bc_sweep_store *store, const char *line);
/* Every row held, ordered by sample, as CSV (the header the columns' names; REAL as %.17g,
 * NULL empty). */
int bc_sweep_store_csv(bc_sweep_store *store, FILE *f);
/* Each row held, in the order of samples, to fn (nonzero stops: BC_CANCELLED). */
int bc_sweep_store_each(bc_sweep_store *store, bc_sweep_row_fn fn, void *user);

/* ---- A sweep into a directory: what `bubblecast sweep SPEC --out DIR` runs -------------- */

typedef struct bc_sweep_dir_def {
    const bc_sweep_spec *spec;
    const char *dir; ///< an existing directory: DIR/results.sqlite, DIR/results.csv
    int threads;     ///< as bc_sweep_def's (default 1)
    bool resume;     ///< compute only the rows the store lacks (it must exist)
    bool keep_store; ///< leave the store open in the result (to read its rows after)
} bc_sweep_dir_def;

typedef struct bc_sweep_dir_result {
    long samples;          ///< the spec's rows
    long held;             ///< held in the store before this run
    bc_sweep_stats stats;  ///< the rows this run computed
    bool optimised;        ///< the spec's "optimise" ran: optimum below
    bool started_from_sweep;   ///< from the sweep's best feasible row (else the midpoints)
    long start_sample;         ///< that row's sample (-1: none)
    bc_sweep_optimum optimum;  ///< the optimiser's best row
    char *design_json, *options_json; ///< the optimum as a design and options (NULL: none)
    bc_sweep_store *store; ///< with keep_store: the store, open (bc_sweep_dir_result_free
                           ///< closes it)
} bc_sweep_dir_result;

void bc_sweep_dir_def_init(bc_sweep_dir_def *def);
/* Open DIR/results.sqlite (a new store: BC_ERR_IO if one is there and resume is false; with
 * resume, the one there, BC_ERR_IO if none), run the rows it lacks (each committed as it
 * finishes), write DIR/results.csv from the store (whole, then renamed over), and optimise
 * from the best feasible row when the spec has an "optimise" section. The result is filled
 * as far as it went; free it with bc_sweep_dir_result_free. */
int bc_sweep_run_dir(const bc_sweep_dir_def *def, const bc_observer *obs, bc_sweep_dir_result *r);
void bc_sweep_dir_result_free(bc_sweep_dir_result *r);
/* Its parts, for a caller that runs the rows itself (over MPI): the store of DIR with the
 * rows it holds (done: N flags, release with bc_sweep_free) and their count; and, after
 * the rows, the table and the optimum (r zeroed by the caller first). */
int bc_sweep_store_open_dir(const char *dir, const bc_sweep_spec *spec, bool resume,
                            bc_sweep_store **store, unsigned char **done, long *held);
int bc_sweep_finish_dir(const char *dir, const bc_sweep_spec *spec, bc_sweep_store *store,
                        const bc_observer *obs, bc_sweep_dir_result *r);
/* The result as JSON: {"samples", "held_before", "computed", "ok", "infeasible", "invalid",
 * "failed"} and, when the spec optimised, "optimum": {"feasible", "evaluations", "message",
 * "started_from_sweep", "start_sample", "values", "outputs", "design", "options"}; free with
 * bc_io_free, NULL out of memory. */
char *bc_sweep_summary_json(const bc_sweep_spec *spec, const bc_sweep_dir_result *r);
/* Memory the sweep's functions hand out (the done flags). */
void bc_sweep_free(void *p);

#ifdef __cplusplus
}
#endif
#endif
