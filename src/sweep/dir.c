/* A sweep into a directory (sweep.h's bc_sweep_run_dir): DIR/results.sqlite opened (new, or
 * resumed), the rows it lacks computed and committed as they finish, DIR/results.csv from
 * the store, and the optimum from the sweep's best feasible row when the spec asks. What
 * `bubblecast sweep` and the Python binding share; the command adds the plots and run.json. */
#define _POSIX_C_SOURCE 200809L

#include "bubblecast/sweep.h"

#include "bubblecast/io.h"
#include "core/core.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

void bc_sweep_dir_def_init(bc_sweep_dir_def *def)
{
    memset(def, 0, sizeof *def);
    def->threads = 1;
}

void bc_sweep_free(void *p) { bc_free(p); }

void bc_sweep_dir_result_free(bc_sweep_dir_result *r)
{
    if (!r)
        return;
    bc_sweep_optimum_free(&r->optimum);
    bc_sweep_store_close(r->store);
    r->store = NULL;
    bc_io_free(r->design_json);
    bc_io_free(r->options_json);
    r->design_json = r->options_json = NULL;
}

static int path_in(const char *dir, const char *name, char *out, size_t size)
{
    if ((size_t)snprintf(out, size, "%s/%s", dir, name) >= size)
        return bc_error(BC_ERR_INVALID, "sweep: the directory name '%.64s...' is too long", dir);
    return BC_OK;
}

int bc_sweep_store_open_dir(const char *dir, const bc_sweep_spec *spec, bool resume,
                            bc_sweep_store **store, unsigned char **done, long *held)
{
    *store = NULL;
    *done = NULL;
    *held = 0;
    struct stat sb;
    if (!dir || !dir[0])
        return bc_error(BC_ERR_INVALID, "sweep: no directory given for the results");
    if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return bc_error(BC_ERR_IO, "sweep: %s: not a directory (create it first)", dir);
    char path[4200];
    int s = path_in(dir, "results.sqlite", path, sizeof path);
    if (s)
        return s;
    if (!resume && stat(path, &sb) == 0)
        return bc_error(BC_ERR_IO,
                        "%s: already holds a sweep: resume it (--resume) to compute only its "
                        "missing rows, or choose another directory (--out)",
                        path);
    if (resume && stat(path, &sb) != 0)
        return bc_error(BC_ERR_IO,
                        "resume: %s: no sweep to resume there (start one without --resume)",
                        path);
    if ((s = bc_sweep_store_open(path, spec, resume, store)))
        return s;
    *done = bc_calloc((size_t)bc_sweep_spec_samples(spec), 1);
    if (!*done)
        s = bc_error(BC_ERR_NOMEM, "out of memory for the flags of %ld rows",
                     bc_sweep_spec_samples(spec));
    else
        s = bc_sweep_store_done(*store, *done, held);
    if (s) {
        bc_free(*done);
        *done = NULL;
        bc_sweep_store_close(*store);
        *store = NULL;
    }
    return s;
}

/* DIR/results.csv written whole beside, then renamed over: never half a table. */
static int write_csv(const char *dir, bc_sweep_store *store)
{
    char path[4200], tmp[4210];
    int s = path_in(dir, "results.csv", path, sizeof path);
    if (s)
        return s;
    snprintf(tmp, sizeof tmp, "%s.part", path);
    FILE *f = bc_file_open("sweep: the table", tmp, "w");
    if (!f)
        return BC_ERR_IO;
    s = bc_sweep_store_csv(store, f);
    int c = bc_file_close(f, "sweep: the table", tmp);
    if (s || c) {
        remove(tmp);
        return s ? s : c;
    }
    if (rename(tmp, path) != 0) {
        int e = errno;
        remove(tmp);
        return bc_error(BC_ERR_IO, "sweep: the table %s: cannot write: %s", path, strerror(e));
    }
    return BC_OK;
}

typedef struct best_ctx {
    const bc_sweep_spec *spec;
    bc_sweep_row *row;
    double f;
    bool found, maximise;
} best_ctx;

/* The sweep's best feasible row: the optimiser's start (the first of equals, rows coming in
 * the order of samples). */
static int pick_best(const bc_sweep_row *row, void *user)
{
    best_ctx *b = user;
    double f;
    if (!bc_sweep_row_feasible(b->spec, row, &f))
        return 0;
    if (b->found && !(b->maximise ? f > b->f : f < b->f))
        return 0;
    b->found = true;
    b->f = f;
    b->row->sample = row->sample;
    b->row->status = row->status;
    memcpy(b->row->value, row->value, sizeof(double) * (size_t)row->variables);
    memcpy(b->row->output, row->output, sizeof(double) * (size_t)row->outputs);
    return 0;
}

static int optimise(const bc_sweep_spec *spec, bc_sweep_store *store, const bc_observer *obs,
                    bc_sweep_dir_result *r)
{
    bc_sweep_row start;
    if (bc_sweep_row_init(spec, &start))
        return bc_error(BC_ERR_NOMEM, "optimise: out of memory");
    best_ctx b = {spec, &start, 0, false, bc_sweep_spec_maximises(spec)};
    int s = bc_sweep_store_each(store, pick_best, &b);
    if (s == BC_OK) {
        r->started_from_sweep = b.found;
        r->start_sample = b.found ? start.sample : -1;
        s = bc_sweep_optimise(spec, b.found ? &start : NULL, obs, &r->optimum);
        if (s)
            s = bc_error_context(s, "optimise: ");
    }
    if (s == BC_OK && r->optimum.feasible &&
        (s = bc_sweep_design_of(spec, r->optimum.row.value, &r->design_json, &r->options_json)))
        s = bc_error_context(s, "optimise: the best design: ");
    r->optimised = s == BC_OK;
    bc_sweep_row_free(&start);
    return s;
}

int bc_sweep_finish_dir(const char *dir, const bc_sweep_spec *spec, bc_sweep_store *store,
                        const bc_observer *obs, bc_sweep_dir_result *r)
{
    int s = write_csv(dir, store);
    if (s == BC_OK && bc_sweep_spec_optimises(spec))
        s = optimise(spec, store, obs, r);
    return s;
}

typedef struct writer {
    bc_sweep_store *store;
    int status;
    char message[1024];
} writer;

static int store_row(const bc_sweep_row *row, void *user)
{
    writer *w = user;
    int s = bc_sweep_store_insert(w->store, row);
    if (s) {
        w->status = s;
        snprintf(w->message, sizeof w->message, "%s", bc_last_error());
        return 1;
    }
    return 0;
}

int bc_sweep_run_dir(const bc_sweep_dir_def *def, const bc_observer *obs, bc_sweep_dir_result *r)
{
    if (!r)
        return bc_error(BC_ERR_INVALID, "sweep: the result is NULL");
    memset(r, 0, sizeof *r);
    r->start_sample = -1;
    if (!def || !def->spec)
        return bc_error(BC_ERR_INVALID, "sweep: no spec given");
    r->samples = bc_sweep_spec_samples(def->spec);
    bc_sweep_store *store = NULL;
    unsigned char *done = NULL;
    int s = bc_sweep_store_open_dir(def->dir, def->spec, def->resume, &store, &done, &r->held);
    if (s)
        return s;
    writer w = {store, BC_OK, ""};
    bc_sweep_def d;
    bc_sweep_def_init(&d);
    d.spec = def->spec;
    d.threads = def->threads;
    d.done = done;
    d.on_row = store_row;
    d.user = &w;
    s = bc_sweep_run(&d, obs, &r->stats);
    if (w.status)
        s = bc_error(w.status, "%s", w.message);
    if (s == BC_OK)
        s = bc_sweep_finish_dir(def->dir, def->spec, store, obs, r);
    bc_free(done);
    if (def->keep_store)
        r->store = store;
    else
        bc_sweep_store_close(store);
    return s;
}

/* The optimum as the summary holds it. */
static cJSON *optimum_object(const bc_sweep_spec *spec, const bc_sweep_dir_result *r)
{
    const bc_sweep_optimum *opt = &r->optimum;
    cJSON *j = cJSON_CreateObject();
    cJSON_AddBoolToObject(j, "feasible", opt->feasible);
    cJSON_AddNumberToObject(j, "evaluations", opt->evaluations);
    cJSON_AddStringToObject(j, "message", opt->message);
    cJSON_AddBoolToObject(j, "started_from_sweep", r->started_from_sweep);
    if (r->started_from_sweep)
        cJSON_AddNumberToObject(j, "start_sample", (double)r->start_sample);
    if (opt->feasible) {
        cJSON *vals = cJSON_AddObjectToObject(j, "values");
        for (int k = 0; k < bc_sweep_spec_variables(spec); k++) {
            bc_sweep_variable v;
            bc_sweep_spec_variable(spec, k, &v);
            if (v.categorical)
                cJSON_AddStringToObject(vals, v.key,
                                        bc_sweep_spec_label(spec, k, (int)opt->row.value[k]));
            else
                cJSON_AddNumberToObject(vals, v.key, opt->row.value[k]);
        }
        cJSON *outs = cJSON_AddObjectToObject(j, "outputs");
        for (int q = 0; q < bc_sweep_spec_outputs(spec); q++)
            if (isfinite(opt->row.output[q]))
                cJSON_AddNumberToObject(outs, bc_sweep_spec_output(spec, q), opt->row.output[q]);
            else
                cJSON_AddNullToObject(outs, bc_sweep_spec_output(spec, q));
    }
    if (r->design_json) {
        cJSON *dt = cJSON_Parse(r->design_json), *ot = cJSON_Parse(r->options_json);
        cJSON_AddItemToObject(j, "design", dt ? dt : cJSON_CreateNull());
        cJSON_AddItemToObject(j, "options", ot ? ot : cJSON_CreateNull());
    }
    return j;
}

char *bc_sweep_summary_json(const bc_sweep_spec *spec, const bc_sweep_dir_result *r)
{
    cJSON *sum = cJSON_CreateObject();
    cJSON_AddNumberToObject(sum, "samples", (double)r->samples);
    cJSON_AddNumberToObject(sum, "held_before", (double)r->held);
    cJSON_AddNumberToObject(sum, "computed", (double)r->stats.rows);
    cJSON_AddNumberToObject(sum, "ok", (double)r->stats.ok);
    cJSON_AddNumberToObject(sum, "infeasible", (double)r->stats.infeasible);
    cJSON_AddNumberToObject(sum, "invalid", (double)r->stats.invalid);
    cJSON_AddNumberToObject(sum, "failed", (double)r->stats.failed);
    if (r->optimised)
        cJSON_AddItemToObject(sum, "optimum", optimum_object(spec, r));
    char *text = cJSON_PrintUnformatted(sum);
    cJSON_Delete(sum);
    if (!text)
        bc_error(BC_ERR_NOMEM, "sweep: out of memory for the summary");
    return text;
}
