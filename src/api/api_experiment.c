/* The experiments through the flat interface (api.h): a rod or bend experiment from a
 * design's JSON and its options' JSON, run with an observer callback, its result kept
 * behind a handle that gives the library's JSON and the observables as arrays. Nothing is
 * printed, no lock is taken: calls on different threads run at once (a binding that
 * releases its interpreter's lock around them gets the cores). */
#include "bubblecast/api.h"

#include "bubblecast/exp_calibrate.h"
#include "bubblecast/exp_chain.h"
#include "bubblecast/exp_measure.h"
#include "bubblecast/exp_rod.h"
#include "api/api_internal.h"
#include "core/core.h"
#include "io/result_rod.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct bc_api_result {
    int kind; /* 0 rod, 1 bend, 2 cast, 3 program, 4 chain, 5 fit-bend, 6 and 7 measure,
               * 8 fit-elastic */
    bc_exp_rod_result *rod;
    bc_exp_bend_result *bend;
    bc_exp_cast_result *cast;
    bc_exp_program_result *program;
    bc_exp_chain_result *chain;
    bc_exp_fit_bend_result *fit_bend;
    bc_exp_fit_elastic_result *fit_elastic;
    bc_exp_measure_section_result *section;
    bc_exp_measure_centerline_result *centerline;
};

/* The result behind a handle (the result destroyed if the handle cannot be made). */
static void destroy_members(bc_api_result *r)
{
    bc_exp_measure_section_destroy(r->section);
    bc_exp_measure_centerline_destroy(r->centerline);
    bc_exp_fit_bend_destroy(r->fit_bend);
    bc_exp_fit_elastic_destroy(r->fit_elastic);
    bc_exp_rod_destroy(r->rod);
    bc_exp_bend_destroy(r->bend);
    bc_exp_cast_destroy(r->cast);
    bc_exp_program_destroy(r->program);
    bc_exp_chain_destroy(r->chain);
}

static int wrap(int kind, void *res, int status, bc_api_result **out)
{
    bc_api_result t;
    memset(&t, 0, sizeof t);
    t.kind = kind;
    switch (kind) {
    case 0: t.rod = res; break;
    case 1: t.bend = res; break;
    case 2: t.cast = res; break;
    case 3: t.program = res; break;
    case 4: t.chain = res; break;
    case 5: t.fit_bend = res; break;
    case 6: t.section = res; break;
    case 7: t.centerline = res; break;
    default: t.fit_elastic = res; break;
    }
    bc_api_result *h = bc_malloc(sizeof *h);
    if (!h) {
        destroy_members(&t);
        return bc_error(BC_ERR_NOMEM, "result: out of memory");
    }
    *h = t;
    *out = h;
    return status;
}

/* The start of every run: the result's address checked and cleared, the design read. */
static bc_design *begin(const char *design_json, bc_api_result **result, int *status)
{
    if (!result) {
        *status = bc_error(BC_ERR_INVALID, "result: NULL");
        return NULL;
    }
    *result = NULL;
    return bc_api_design_of(design_json, status);
}

int bc_api_relay(const bc_event *e, void *user)
{
    const bc_api_relay_ctx *r = user;
    return r->fn(e->kind, e->done, e->total, e->value, e->pressure, e->nodes, e->xyz, e->stable,
                 r->user);
}

int bc_api_rod_run(const char *design_json, const char *options_json,
                   const double *node_force, int node_force_count, bc_api_observer observer,
                   void *user, bc_api_result **result)
{
    return bc_api_rod_run_loaded(design_json, options_json, node_force, node_force_count, NULL,
                                 NULL, observer, user, result);
}

int bc_api_rod_run_loaded(const char *design_json, const char *options_json,
                          const double *node_force, int node_force_count, bc_rod_load_fn load,
                          void *load_user, bc_api_observer observer, void *user,
                          bc_api_result **result)
{
    int s;
    bc_design *d = begin(design_json, result, &s);
    if (!d)
        return s;
    bc_exp_rod_def def;
    bc_exp_rod_def_init(&def);
    def.design = d;
    if ((s = bc_exp_rod_def_from_json(options_json, &def))) {
        bc_free(d);
        return s;
    }
    if (node_force_count != 0) {
        if (!node_force || node_force_count != 3 * (def.segments + 1)) {
            bc_free(d);
            return bc_error(BC_ERR_INVALID, "node_force: %d values: the rod of %d segments takes "
                                            "3 (N + 1) = %d", node_force_count, def.segments,
                            3 * (def.segments + 1));
        }
        def.node_force = node_force;
    }
    def.load = load;
    def.load_context = load_user;
    bc_api_relay_ctx rl = {observer, user};
    bc_observer obs = {observer ? bc_api_relay : NULL, &rl};
    bc_exp_rod_result *r = NULL;
    s = bc_exp_rod_run(&def, &obs, &r);
    bc_free(d);
    if (!r)
        return s;
    return wrap(0, r, s, result);
}

int bc_api_bend_run(const char *design_json, const char *models, double p0, double p1, int n,
                    double h_f, bc_api_result **result)
{
    int s;
    bc_design *d = begin(design_json, result, &s);
    if (!d)
        return s;
    bc_exp_bend_def def;
    bc_exp_bend_def_init(&def);
    def.design = d;
    def.section.h_f_target = h_f;
    if (models && models[0] && (s = bc_bend_models_parse(models, &def.models))) {
        bc_free(d);
        return s;
    }
    def.pressure_points = n;
    def.pressure_from = p0;
    def.pressure_to = p1;
    bc_exp_bend_result *r = NULL;
    s = bc_exp_bend_run(&def, NULL, &r);
    bc_free(d);
    if (!r)
        return s;
    return wrap(1, r, s, result);
}

int bc_api_bend_run_options(const char *design_json, const char *options_json,
                            bc_api_result **result)
{
    int s;
    bc_design *d = begin(design_json, result, &s);
    if (!d)
        return s;
    bc_exp_bend_def def;
    bc_exp_bend_def_init(&def);
    def.design = d;
    if ((s = bc_exp_bend_def_from_json(options_json, &def))) {
        bc_free(d);
        return s;
    }
    bc_exp_bend_result *r = NULL;
    s = bc_exp_bend_run(&def, NULL, &r);
    bc_free(d);
    if (!r)
        return s;
    return wrap(1, r, s, result);
}

int bc_api_cast_run(const char *design_json, bc_api_result **result)
{
    int s;
    bc_design *d = begin(design_json, result, &s);
    if (!d)
        return s;
    bc_exp_cast_def def;
    bc_exp_cast_def_init(&def);
    def.design = d;
    bc_exp_cast_result *r = NULL;
    s = bc_exp_cast_run(&def, NULL, &r);
    bc_free(d);
    if (!r)
        return s;
    return wrap(2, r, s, result);
}

int bc_api_program_run(const char *design_json, const char *model, int samples, long seed,
                       int threads, bc_api_observer observer, void *user, bc_api_result **result)
{
    int s;
    bc_design *d = begin(design_json, result, &s);
    if (!d)
        return s;
    if (!d->has_goal) {
        bc_free(d);
        return bc_error(BC_ERR_INVALID, "design: no \"goal\" section: the programs design "
                                        "towards a goal (fingers, a shape, a lift)");
    }
    bc_exp_program_def def;
    bc_exp_program_def_init(&def);
    def.design = d;
    if (model && model[0]) {
        if (strcmp(model, "scaling") == 0)
            def.model = BC_PROGRAM_SCALING;
        else if (strcmp(model, "energy") == 0)
            def.model = BC_PROGRAM_ENERGY;
        else if (strcmp(model, "fem") == 0)
            def.model = BC_PROGRAM_FEM;
        else {
            bc_free(d);
            return bc_error(BC_ERR_INVALID, "model = '%s': must be scaling, energy or fem", model);
        }
    }
    def.samples = samples;
    def.seed = seed;
    def.threads = threads;
    bc_api_relay_ctx rl = {observer, user};
    bc_observer obs = {observer ? bc_api_relay : NULL, &rl};
    bc_exp_program_result *r = NULL;
    s = bc_exp_program_run(&def, &obs, &r);
    bc_free(d);
    if (!r)
        return s;
    return wrap(3, r, s, result);
}

int bc_api_chain_run(const char *design_json, bc_api_observer observer, void *user,
                     bc_api_result **result)
{
    int s;
    bc_design *d = begin(design_json, result, &s);
    if (!d)
        return s;
    bc_exp_chain_def def;
    bc_exp_chain_def_init(&def);
    def.design = d;
    def.program_curves = true;
    bc_api_relay_ctx rl = {observer, user};
    bc_observer obs = {observer ? bc_api_relay : NULL, &rl};
    bc_exp_chain_result *r = NULL;
    s = bc_exp_chain_run(&def, &obs, &r);
    bc_free(d);
    if (!r)
        return s;
    return wrap(4, r, s, result);
}

int bc_api_fit_bend_run(const char *table, const char *options_json, bc_api_result **result)
{
    if (!result)
        return bc_error(BC_ERR_INVALID, "result: NULL");
    *result = NULL;
    bc_exp_fit_bend_result *r = NULL;
    int s = bc_exp_fit_bend_table(table, NULL, options_json, &r);
    if (!r)
        return s;
    return wrap(5, r, s, result);
}

int bc_api_fit_elastic_run(const char *table, const char *options_json, bc_api_result **result)
{
    if (!result)
        return bc_error(BC_ERR_INVALID, "result: NULL");
    *result = NULL;
    bc_exp_fit_elastic_result *r = NULL;
    int s = bc_exp_fit_elastic_table(table, NULL, options_json, &r);
    if (!r)
        return s;
    return wrap(8, r, s, result);
}

int bc_api_measure_run(const char *what, const char *image, const char *options_json,
                       bc_api_result **result)
{
    if (!result)
        return bc_error(BC_ERR_INVALID, "result: NULL");
    *result = NULL;
    bool section = what && strcmp(what, "section") == 0;
    if (!section && !(what && strcmp(what, "centerline") == 0))
        return bc_error(BC_ERR_INVALID, "measure '%s': must be section or centerline",
                        what ? what : "");
    if (!image || !image[0])
        return bc_error(BC_ERR_INVALID, "measure %s: no picture given", what);
    bc_api_result *h = bc_calloc(1, sizeof *h);
    if (!h)
        return bc_error(BC_ERR_NOMEM, "result: out of memory");
    int s;
    if (section) {
        bc_exp_measure_section_def d;
        bc_exp_measure_section_def_init(&d);
        d.image.path = image;
        s = bc_exp_measure_section_def_from_json(options_json, &d);
        if (!s)
            s = bc_exp_measure_section_run(&d, NULL, &h->section);
        h->kind = 6;
    } else {
        bc_exp_measure_centerline_def d;
        bc_exp_measure_centerline_def_init(&d);
        d.image.path = image;
        s = bc_exp_measure_centerline_def_from_json(options_json, &d);
        if (!s)
            s = bc_exp_measure_centerline_run(&d, NULL, &h->centerline);
        h->kind = 7;
    }
    if (!h->section && !h->centerline) {
        bc_free(h);
        return s;
    }
    *result = h;
    return s;
}

void bc_api_result_destroy(bc_api_result *r)
{
    if (!r)
        return;
    destroy_members(r);
    bc_free(r);
}

int bc_api_result_json(const bc_api_result *r, char **json)
{
    if (!r || !json)
        return bc_error(BC_ERR_INVALID, "result, json: NULL");
    switch (r->kind) {
    case 0:
        *json = bc_exp_rod_json(r->rod);
        break;
    case 1:
        *json = bc_exp_bend_json(r->bend);
        break;
    case 2:
        *json = bc_exp_cast_json(r->cast);
        break;
    case 3:
        *json = bc_exp_program_json(r->program);
        break;
    case 5:
        *json = bc_exp_fit_bend_json(r->fit_bend);
        break;
    case 8:
        *json = bc_exp_fit_elastic_json(r->fit_elastic);
        break;
    case 6:
        *json = bc_exp_measure_section_json(r->section);
        break;
    case 7:
        *json = bc_exp_measure_centerline_json(r->centerline);
        break;
    default:
        *json = bc_exp_chain_json(r->chain);
    }
    return *json ? BC_OK : BC_ERR_NOMEM;
}

const char *bc_api_result_message(const bc_api_result *r)
{
    if (!r)
        return "";
    if (r->rod)
        return r->rod->run.message;
    if (r->program)
        return r->program->message;
    if (r->fit_elastic && r->fit_elastic->status)
        return r->fit_elastic->message;
    return "";
}

int bc_api_result_points(const bc_api_result *r)
{
    if (!r || !r->rod)
        return 0;
    switch (r->rod->kind) {
    case BC_EXP_ROD_MOTION:
        return r->rod->motion.done;
    case BC_EXP_ROD_NETWORK:
    case BC_EXP_ROD_NETWORK_MOTION:
        return r->rod->network.done;
    default: {
        int n = 0; /* the equilibria at the values, as the JSON lists them (folds aside) */
        for (int i = 0; i < r->rod->run.count; i++)
            n += !r->rod->run.point[i].fold;
        return n;
    }
    }
}

int bc_api_rod_column(const bc_api_result *r, const char *key, double *out, int capacity)
{
    if (!r || !r->rod || !key || (capacity > 0 && !out))
        return bc_error(BC_ERR_INVALID, "rod column: NULL argument");
    const bc_exp_rod_result *x = r->rod;
    int n = bc_api_result_points(r);
    if (n > capacity)
        return bc_error(BC_ERR_INVALID, "capacity = %d: the result has %d points", capacity, n);
    if (x->kind == BC_EXP_ROD_MOTION) {
        const bc_scenario_motion *m = &x->motion;
        const double *src = strcmp(key, "time") == 0               ? m->time
                            : strcmp(key, "pressure") == 0         ? m->pressure
                            : strcmp(key, "kappa_n") == 0          ? m->kappa
                            : strcmp(key, "kinetic_energy") == 0   ? m->kinetic
                            : strcmp(key, "potential_energy") == 0 ? m->potential
                                                                   : NULL;
        int axis = strcmp(key, "tip_x") == 0 ? 0 : strcmp(key, "tip_y") == 0 ? 1
                                              : strcmp(key, "tip_z") == 0   ? 2 : -1;
        if (!src && axis < 0)
            return bc_error(BC_ERR_INVALID, "column '%s': a motion has time, pressure, kappa_n, "
                                            "tip_x, tip_y, tip_z, kinetic_energy, potential_energy",
                            key);
        for (int i = 0; i < n; i++)
            out[i] = src ? src[i] : m->tip[3 * i + axis];
        return n;
    }
    if (x->kind != BC_EXP_ROD_STATICS)
        return bc_error(BC_ERR_INVALID, "column '%s': a network's values are in its JSON", key);
    const bc_scenario_run *run = &x->run;
    const bc_rod_column *col = NULL;
    for (int c = 0; c < bc_rod_column_count && !col; c++)
        if (strcmp(bc_rod_columns[c].key, key) == 0)
            col = &bc_rod_columns[c];
    int other = strcmp(key, "stable") == 0 ? 1 : strcmp(key, "negative_modes") == 0 ? 2 : 0;
    if (!col && !other)
        return bc_error(BC_ERR_INVALID, "column '%s': not an observable of the rod", key);
    if (col && !bc_rod_column_has(&x->report, col, 7u))
        return bc_error(BC_ERR_INVALID, "column '%s': not an observable of the %s scenario", key,
                        bc_scenario_name(x->setup.scenario));
    int m = 0;
    for (int i = 0; i < run->count; i++) {
        if (run->point[i].fold)
            continue; /* the folds are the JSON's "folds" */
        out[m++] = col          ? bc_rod_column_value(&x->report, col, i)
                   : other == 1 ? run->point[i].stable
                                : run->point[i].negative_modes;
    }
    return m;
}
