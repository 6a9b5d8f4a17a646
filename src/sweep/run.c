/* A sweep's rows: the values applied to the base design (in its JSON tree, read by the design
 * reader as a file would be) and to the options, the command's experiment run in-process,
 * the outputs read from the experiment's one serialisation (its JSON), so that a row holds
 * the numbers `bubblecast <command> --format json` prints for the same design and options.
 *
 * An output "key" is a number of that JSON, by its key path ("section.h_f", "fingers.0.wait");
 * an array of numbers gives its element at the last point, or, with "at", at the point whose
 * pressure (the "pressure" array beside it, or above it) is the one named, within 1e-9 of it
 * relatively, else linearly between the two points that bracket it first; true and false
 * are 1 and 0. Anything else, absent or not finite, is NaN (NULL in the store).
 *
 * Rows run on OpenMP threads, dynamically scheduled, one writer: each row's values are a
 * function of its index alone and each experiment reads its definition only, so the rows do
 * not depend on the thread count (tests/test_sweep.c). */
#include "sweep/sweep_internal.h"

#include "bubblecast/exp_bend.h"
#include "bubblecast/exp_program.h"
#include "bubblecast/exp_rod.h"
#include "bubblecast/io.h"
#include "core/core.h"
#include "io/json_print.h"
#include "io/result_json.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int bc_sweep_row_init(const bc_sweep_spec *spec, bc_sweep_row *row)
{
    if (!spec || !row)
        return bc_error(BC_ERR_INVALID, "sweep row: missing spec or row");
    memset(row, 0, sizeof *row);
    row->variables = spec->nvars;
    row->outputs = spec->nouts;
    row->value = bc_calloc((size_t)spec->nvars + 1, sizeof(double));
    row->output = bc_calloc((size_t)spec->nouts + 1, sizeof(double));
    if (!row->value || !row->output) {
        bc_sweep_row_free(row);
        return bc_error(BC_ERR_NOMEM, "out of memory for a sweep row");
    }
    return BC_OK;
}

void bc_sweep_row_free(bc_sweep_row *row)
{
    if (!row)
        return;
    bc_free(row->value);
    bc_free(row->output);
    row->value = row->output = NULL;
}

int bc_sweep_row_inputs(const bc_sweep_spec *spec, long i, char **design_json, char **options_json)
{
    if (!spec || !design_json || !options_json)
        return bc_error(BC_ERR_INVALID, "sweep row inputs: missing argument");
    *design_json = *options_json = NULL;
    double values[BC_SWEEP_MAX_VARIABLES];
    int s = bc_sweep_sample(spec, i, values);
    return s ? s : bc_sweep_apply(spec, values, design_json, options_json);
}

/* Whether point k of a result is a state an experiment can hold: stable where the result
 * says (its "stable" array beside the values; a trace keeps unstable states too, those of no
 * real rod), else every point. */
static bool held_point(const cJSON *stable, int k)
{
    if (!cJSON_IsArray(stable))
        return true;
    const cJSON *v = cJSON_GetArrayItem(stable, k);
    return !v || !cJSON_IsBool(v) || cJSON_IsTrue(v);
}

/* The array's element at the output's point: the last stable one, or at its pressure (NaN
 * if the state there is unstable). */
static double array_value(const sweep_out *o, const cJSON *array, const cJSON *pressure,
                          const cJSON *stable)
{
    int n = cJSON_GetArraySize(array);
    if (n < 1)
        return NAN;
    if (!o->at) {
        int k = n - 1;
        while (k >= 0 && !held_point(stable, k))
            k--;
        const cJSON *v = k >= 0 ? cJSON_GetArrayItem(array, k) : NULL;
        return cJSON_IsNumber(v) ? v->valuedouble : NAN;
    }
    if (!cJSON_IsArray(pressure))
        return NAN;
    int np = cJSON_GetArraySize(pressure);
    if (np > n)
        np = n;
    double want = o->pressure, tol = 1e-9 * fmax(fabs(want), 1.0);
    for (int k = 0; k < np; k++) {
        const cJSON *p = cJSON_GetArrayItem(pressure, k);
        if (cJSON_IsNumber(p) && fabs(p->valuedouble - want) <= tol) {
            const cJSON *v = cJSON_GetArrayItem(array, k);
            return cJSON_IsNumber(v) && held_point(stable, k) ? v->valuedouble : NAN;
        }
    }
    for (int k = 0; k + 1 < np; k++) {
        const cJSON *p0 = cJSON_GetArrayItem(pressure, k),
                    *p1 = cJSON_GetArrayItem(pressure, k + 1);
        const cJSON *v0 = cJSON_GetArrayItem(array, k), *v1 = cJSON_GetArrayItem(array, k + 1);
        if (!cJSON_IsNumber(p0) || !cJSON_IsNumber(p1) || !cJSON_IsNumber(v0) ||
            !cJSON_IsNumber(v1) || !held_point(stable, k) || !held_point(stable, k + 1))
            continue;
        double a = p0->valuedouble, b = p1->valuedouble;
        if ((a < want && want < b) || (b < want && want < a)) {
            double t = (want - a) / (b - a);
            return v0->valuedouble + t * (v1->valuedouble - v0->valuedouble);
        }
    }
    return NAN;
}

/* The "pressure" array beside the key's item, or in an object above it. */
static const cJSON *array_near(const cJSON *root, const char *key, const char *name)
{
    char path[160];
    snprintf(path, sizeof path, "%s", key);
    for (;;) {
        char *dot = strrchr(path, '.');
        if (!dot)
            return cJSON_GetObjectItemCaseSensitive(root, name);
        *dot = '\0';
        const cJSON *o = bc_sweep_tree_get(root, path, NULL);
        const cJSON *p = cJSON_IsObject(o) ? cJSON_GetObjectItemCaseSensitive(o, name) : NULL;
        if (cJSON_IsArray(p))
            return p;
    }
}

static double output_value(const sweep_out *o, const cJSON *root)
{
    const cJSON *v = bc_sweep_tree_get(root, o->key, NULL);
    double x = NAN;
    if (cJSON_IsNumber(v))
        x = v->valuedouble;
    else if (cJSON_IsBool(v))
        x = cJSON_IsTrue(v) ? 1 : 0;
    else if (cJSON_IsArray(v))
        x = array_value(o, v, array_near(root, o->key, "pressure"),
                        array_near(root, o->key, "stable"));
    return isfinite(x) ? x : NAN;
}

/* The message without the wall times a solver's statistics end with (", 0.246 s"), which
 * differ from run to run: the table is the same on every run. */
static void set_message(bc_sweep_row *row, const char *text)
{
    char *m = row->message;
    size_t n = 0, size = sizeof row->message;
    for (const char *p = text ? text : ""; *p && n + 1 < size;) {
        if (p[0] == ',' && p[1] == ' ') {
            const char *q = p + 2;
            while ((*q >= '0' && *q <= '9') || *q == '.' || *q == 'e' || *q == '-' || *q == '+')
                q++;
            if (q > p + 2 && q[0] == ' ' && q[1] == 's' &&
                (q[2] == '\0' || q[2] == ')' || q[2] == ',' || q[2] == ';' || q[2] == ' ')) {
                p = q + 2;
                continue;
            }
        }
        m[n++] = *p++;
    }
    m[n] = '\0';
}

/* The outputs from the experiment's JSON text (NULL: none). */
static int read_outputs(const bc_sweep_spec *spec, char *json, bc_sweep_row *row)
{
    for (int j = 0; j < spec->nouts; j++)
        row->output[j] = NAN;
    if (!json)
        return BC_OK;
    cJSON *root = cJSON_Parse(json);
    bc_io_free(json);
    if (!root)
        return bc_error(BC_ERR_NOMEM, "out of memory reading a row's result");
    for (int j = 0; j < spec->nouts; j++)
        row->output[j] = output_value(&spec->out[j], root);
    cJSON_Delete(root);
    return BC_OK;
}

static bool bad_input(int s)
{
    return s == BC_ERR_INVALID || s == BC_ERR_PARSE || s == BC_ERR_IO || s == BC_ERR_INFEASIBLE;
}

/* Run the command on the design and options; fill row's status, message and outputs. */
static int run_command(const bc_sweep_spec *spec, const bc_design *d, const char *options,
                       bc_sweep_row *row)
{
    char *json = NULL;
    int s = BC_OK, feasible = 1;
    char warning[BC_SWEEP_MESSAGE] = "";
    switch (spec->command) {
    case BC_SWEEP_ROD: {
        bc_exp_rod_def def;
        bc_exp_rod_def_init(&def);
        s = bc_exp_rod_def_from_json(options, &def);
        if (s)
            break;
        def.design = d;
        bc_exp_rod_result *r = NULL;
        s = bc_exp_rod_run(&def, NULL, &r);
        if (r) {
            json = bc_exp_rod_json(r);
            bc_sweep_copy(warning, sizeof warning, r->run.message[0] ? r->run.message : r->warning);
        }
        bc_exp_rod_destroy(r);
        break;
    }
    case BC_SWEEP_BEND: {
        bc_exp_bend_def def;
        bc_exp_bend_def_init(&def);
        s = bc_exp_bend_def_from_json(options, &def);
        if (s)
            break;
        def.design = d;
        bc_exp_bend_result *r = NULL;
        s = bc_exp_bend_run(&def, NULL, &r);
        if (r) {
            json = bc_exp_bend_json(r);
            for (int m = 0; m < BC_BEND_MODELS && !warning[0]; m++)
                if (r->bend.curve[m].ran && r->bend.curve[m].message[0])
                    snprintf(warning, sizeof warning, "%s: %s", r->bend.curve[m].name,
                             r->bend.curve[m].message);
        }
        bc_exp_bend_destroy(r);
        break;
    }
    case BC_SWEEP_CAST: {
        bc_exp_cast_def def;
        bc_exp_cast_def_init(&def);
        def.design = d;
        bc_exp_cast_result *r = NULL;
        s = bc_exp_cast_run(&def, NULL, &r);
        if (r)
            json = bc_exp_cast_json(r);
        bc_exp_cast_destroy(r);
        break;
    }
    default: {
        bc_exp_program_def def;
        bc_exp_program_def_init(&def);
        def.design = d;
        def.threads = 1;
        cJSON *o = cJSON_Parse(options);
        const cJSON *m = cJSON_GetObjectItemCaseSensitive(o, "model");
        if (cJSON_IsString(m))
            def.model = strcmp(m->valuestring, "energy") == 0 ? BC_PROGRAM_ENERGY
                        : strcmp(m->valuestring, "fem") == 0  ? BC_PROGRAM_FEM
                                                              : BC_PROGRAM_SCALING;
        const cJSON *n = cJSON_GetObjectItemCaseSensitive(o, "samples");
        if (n)
            def.samples = cJSON_IsNumber(n) ? (int)n->valuedouble : atoi(n->valuestring);
        const cJSON *sd = cJSON_GetObjectItemCaseSensitive(o, "seed");
        if (sd)
            def.seed = cJSON_IsNumber(sd) ? (long)sd->valuedouble : atol(sd->valuestring);
        cJSON_Delete(o);
        bc_exp_program_result *r = NULL;
        s = bc_exp_program_run(&def, NULL, &r);
        if (r) {
            json = bc_exp_program_json(r);
            feasible = r->feasible;
            bc_sweep_copy(warning, sizeof warning, r->message);
        }
        bc_exp_program_destroy(r);
        break;
    }
    }
    if (s == BC_ERR_NOMEM) {
        bc_io_free(json);
        return s;
    }
    if (bad_input(s)) {
        row->status = BC_SWEEP_INVALID;
        set_message(row, bc_last_error());
    } else if (s == BC_OK || s == BC_LIMIT_POINT) {
        /* an ok row keeps what the run warned of (a branch ended at a physical limit, coils
         * too fine for the segments): the reason its outputs stop where they do */
        row->status = feasible ? BC_SWEEP_OK : BC_SWEEP_INFEASIBLE;
        set_message(row, warning);
    } else {
        row->status = BC_SWEEP_FAILED;
        const char *why = bc_last_error();
        set_message(row, why && why[0] ? why : warning[0] ? warning : bc_status_string(s));
    }
    return read_outputs(spec, json, row);
}

int bc_sweep_run_row(const bc_sweep_spec *spec, long i, bc_sweep_row *row)
{
    if (!spec || !row || !row->value || !row->output)
        return bc_error(BC_ERR_INVALID, "sweep row: missing spec or row (bc_sweep_row_init)");
    int s = bc_sweep_sample(spec, i, row->value);
    if (s)
        return s;
    return bc_sweep_run_values(spec, row->value, i, row);
}

int bc_sweep_run_values(const bc_sweep_spec *spec, const double *values, long sample,
                        bc_sweep_row *row)
{
    if (!spec || !values || !row || !row->value || !row->output)
        return bc_error(BC_ERR_INVALID, "sweep row: missing spec or row (bc_sweep_row_init)");
    int s;
    if (values != row->value)
        memcpy(row->value, values, sizeof(double) * (size_t)spec->nvars);
    row->sample = sample;
    row->status = BC_SWEEP_OK;
    row->message[0] = '\0';
    for (int j = 0; j < spec->nouts; j++)
        row->output[j] = NAN;
    char *design = NULL, *options = NULL;
    bc_clear_error();
    s = bc_sweep_apply(spec, row->value, &design, &options);
    if (s == BC_ERR_NOMEM)
        return s;
    if (s) {
        row->status = BC_SWEEP_INVALID;
        set_message(row, bc_last_error());
        return BC_OK;
    }
    bc_design *d = bc_malloc(sizeof *d);
    if (!d) {
        bc_free(design), bc_free(options);
        return bc_error(BC_ERR_NOMEM, "out of memory for a row's design");
    }
    s = bc_design_parse_at(design, spec->base_source, spec->base_dir[0] ? spec->base_dir : NULL, d);
    if (s == BC_ERR_NOMEM) {
        /* nothing more */
    } else if (s) {
        row->status = BC_SWEEP_INVALID;
        set_message(row, bc_last_error());
        s = BC_OK;
    } else {
        s = run_command(spec, d, options, row);
    }
    bc_free(d);
    bc_free(design);
    bc_free(options);
    return s;
}

/* ---- serialised rows ------------------------------------------------------------------- */

char *bc_sweep_row_json(const bc_sweep_spec *spec, const bc_sweep_row *row)
{
    if (!spec || !row) {
        bc_error(BC_ERR_INVALID, "sweep row: missing spec or row");
        return NULL;
    }
    unsigned long mark = bc_alloc_refused();
    cJSON *j = cJSON_CreateObject();
    cJSON_AddNumberToObject(j, "sample", (double)row->sample);
    cJSON_AddStringToObject(j, "status", bc_sweep_status_name(row->status));
    cJSON_AddStringToObject(j, "message", row->message);
    bc_json_add(j, "values", bc_json_values(row->value, spec->nvars));
    bc_json_add(j, "outputs", bc_json_values(row->output, spec->nouts));
    char *text = bc_json_print(j);
    cJSON_Delete(j);
    if (!text || bc_alloc_refused() != mark) {
        cJSON_free(text);
        bc_error(BC_ERR_NOMEM, "out of memory serialising a sweep row");
        return NULL;
    }
    /* one line: the printer's layout whitespace dropped, strings kept as they are */
    char *line = bc_malloc(strlen(text) + 1);
    if (line) {
        size_t n = 0;
        bool in_string = false;
        for (const char *p = text; *p; p++) {
            if (in_string) {
                line[n++] = *p;
                if (*p == '\\' && p[1])
                    line[n++] = *++p;
                else if (*p == '"')
                    in_string = false;
            } else if (*p == '"') {
                in_string = true;
                line[n++] = *p;
            } else if (*p != '\n' && *p != '\t' && *p != ' ' && *p != '\r') {
                line[n++] = *p;
            }
        }
        line[n] = '\0';
    } else {
        bc_error(BC_ERR_NOMEM, "out of memory serialising a sweep row");
    }
    cJSON_free(text);
    return line;
}

static int numbers(const cJSON *a, int n, double *out, const char *what)
{
    if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != n)
        return bc_error(BC_ERR_PARSE, "sweep row: \"%s\": expected %d numbers or nulls", what, n);
    int k = 0;
    const cJSON *v;
    cJSON_ArrayForEach(v, a)
    {
        if (cJSON_IsNumber(v))
            out[k] = v->valuedouble;
        else if (cJSON_IsNull(v))
            out[k] = NAN;
        else
            return bc_error(BC_ERR_PARSE, "sweep row: \"%s\"[%d]: expected a number or null", what,
                            k);
        k++;
    }
    return BC_OK;
}

int bc_sweep_row_parse(const bc_sweep_spec *spec, const char *line, bc_sweep_row *row)
{
    if (!spec || !line || !row || !row->value || !row->output)
        return bc_error(BC_ERR_INVALID, "sweep row: missing argument");
    cJSON *j = cJSON_Parse(line);
    if (!j)
        return bc_error(BC_ERR_PARSE, "sweep row: not JSON: '%.40s'", line);
    int s = BC_OK;
    const cJSON *sample = cJSON_GetObjectItemCaseSensitive(j, "sample");
    const cJSON *status = cJSON_GetObjectItemCaseSensitive(j, "status");
    const cJSON *message = cJSON_GetObjectItemCaseSensitive(j, "message");
    if (!cJSON_IsNumber(sample) || sample->valuedouble < 0 ||
        sample->valuedouble >= (double)spec->samples ||
        sample->valuedouble != floor(sample->valuedouble))
        s = bc_error(BC_ERR_PARSE, "sweep row: \"sample\": expected a whole number in [0, %ld]",
                     spec->samples - 1);
    else if (!cJSON_IsString(status) || bc_sweep_status_find(status->valuestring) < 0)
        s = bc_error(BC_ERR_PARSE, "sweep row: \"status\": expected ok, infeasible, invalid or "
                                   "failed");
    else if (!cJSON_IsString(message))
        s = bc_error(BC_ERR_PARSE, "sweep row: \"message\": expected a string");
    if (!s)
        s = numbers(cJSON_GetObjectItemCaseSensitive(j, "values"), spec->nvars, row->value,
                    "values");
    if (!s)
        s = numbers(cJSON_GetObjectItemCaseSensitive(j, "outputs"), spec->nouts, row->output,
                    "outputs");
    if (!s) {
        row->sample = (long)sample->valuedouble;
        row->status = bc_sweep_status_find(status->valuestring);
        set_message(row, message->valuestring);
    }
    cJSON_Delete(j);
    return s;
}

/* ---- the runner ------------------------------------------------------------------------ */

static int halt_now(int *stop)
{
    int v;
#pragma omp atomic read
    v = *stop;
    return v;
}

void bc_sweep_def_init(bc_sweep_def *def)
{
    if (!def)
        return;
    memset(def, 0, sizeof *def);
    def->threads = 1;
    def->rank = 0;
    def->size = 1;
}

int bc_sweep_run(const bc_sweep_def *def, const bc_observer *obs, bc_sweep_stats *stats)
{
    bc_sweep_stats st = {0};
    double t0 = bc_wall_time();
    if (stats)
        *stats = st;
    if (!def || !def->spec)
        return bc_error(BC_ERR_INVALID, "sweep: no spec");
    if (def->threads < 1 || def->threads > 1024)
        return bc_error(BC_ERR_INVALID, "threads = %d: must be in [1, 1024]", def->threads);
    if (def->size < 1 || def->rank < 0 || def->rank >= def->size)
        return bc_error(BC_ERR_INVALID, "rank = %ld, size = %ld: need 0 <= rank < size", def->rank,
                        def->size);
    const bc_sweep_spec *spec = def->spec;
    long n = spec->samples, mine = (n - def->rank + def->size - 1) / def->size, total = 0;
    for (long k = 0; k < mine; k++) {
        long i = def->rank + k * def->size;
        if (!def->done || !def->done[i])
            total++;
    }
    int stop = 0, failure = BC_OK;
    long done = 0;
    char failure_message[BC_SWEEP_MESSAGE] = "";
#pragma omp parallel num_threads(def->threads)
    {
        bc_sweep_row row;
        int rs = bc_sweep_row_init(spec, &row);
        if (rs) {
#pragma omp critical(bc_sweep_writer)
            {
#pragma omp atomic write
                stop = 1;
                failure = rs;
                snprintf(failure_message, sizeof failure_message, "%s", bc_last_error());
            }
        }
#pragma omp for schedule(dynamic, 1)
        for (long k = 0; k < mine; k++) {
            long i = def->rank + k * def->size;
            int halt;
#pragma omp atomic read
            halt = stop;
            if (halt || rs || (def->done && def->done[i]))
                continue;
            int s = bc_sweep_run_row(spec, i, &row);
#pragma omp critical(bc_sweep_writer)
            {
                if (s) {
#pragma omp atomic write
                    stop = 1;
                    if (!failure) {
                        failure = s;
                        snprintf(failure_message, sizeof failure_message, "%s", bc_last_error());
                    }
                } else if (!halt_now(&stop)) {
                    st.rows++;
                    if (row.status == BC_SWEEP_OK)
                        st.ok++;
                    else if (row.status == BC_SWEEP_INFEASIBLE)
                        st.infeasible++;
                    else if (row.status == BC_SWEEP_INVALID)
                        st.invalid++;
                    else
                        st.failed++;
                    done++;
                    if (def->on_row && def->on_row(&row, def->user)) {
#pragma omp atomic write
                        stop = 1;
                    } else {
                        bc_event e = bc_event_step("sweep", BC_EVENT_SAMPLE, (int)done, (int)total);
                        if (bc_observe(obs, &e)) {
#pragma omp atomic write
                            stop = 1;
                        }
                    }
                }
            }
        }
        bc_sweep_row_free(&row);
    }
    st.seconds = bc_wall_time() - t0;
    if (stats)
        *stats = st;
    if (failure)
        return bc_error(failure, "%s", failure_message);
    return stop ? BC_CANCELLED : BC_OK;
}
