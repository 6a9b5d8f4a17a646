/* The experiment layer (experiment.h, exp_rod.h, exp_bend.h) as a caller uses it: the life
 * cycle and its errors, an observer that reads the centerline and stops a run (the result
 * then holds what was computed), runs on several threads at once giving the serial bits,
 * the library's JSON against the command line's --format json, and the caller's dead loads
 * against the rod's own weight (a uniform load q on a cantilever is its weight per length
 * q; small, it gives the linear beam's tip deflection q L^4 / (8 B)). */
#define _POSIX_C_SOURCE 200809L

#include "bubblecast/api.h"
#include "bubblecast/bubblecast.h"
#include "bubblecast/exp_bend.h"
#include "bubblecast/exp_rod.h"
#include "bubblecast/experiment.h"
#include "test.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

static const char *k_vps16 = "{\"material\": \"VPS-16\", \"cast\": {\"radius\": \"1.6mm\"}}";
static const char *k_vps32 = "{\"material\": \"VPS-32\", \"cast\": {\"radius\": \"2mm\"}}";

/* ---- JSON helpers ------------------------------------------------------------------------ */

/* Wall times differ between two runs of the same input; nothing else may. */
static void strip_wall_time(cJSON *j)
{
    cJSON *c = j ? j->child : NULL;
    while (c) {
        cJSON *next = c->next;
        if (c->string && (strcmp(c->string, "seconds") == 0 || strcmp(c->string, "time_s") == 0))
            cJSON_Delete(cJSON_DetachItemViaPointer(j, c));
        else
            strip_wall_time(c);
        c = next;
    }
}

/* The JSON text parsed, wall times removed, printed again (free with free()); NULL when it
 * does not parse. */
static char *normalized(const char *text)
{
    cJSON *j = text ? cJSON_Parse(text) : NULL;
    if (!j)
        return NULL;
    strip_wall_time(j);
    char *p = cJSON_PrintUnformatted(j);
    cJSON_Delete(j);
    char *out = p ? malloc(strlen(p) + 1) : NULL;
    if (out)
        strcpy(out, p);
    cJSON_free(p);
    return out;
}

/* No NaN or infinity written as a number (the printer writes null for them). */
static int has_non_finite(const char *text)
{
    return strstr(text, "nan") || strstr(text, "NaN") || strstr(text, "inf") ||
           strstr(text, "Infinity");
}

static int array_size(const char *text, const char *key)
{
    cJSON *j = cJSON_Parse(text);
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(j, key);
    int n = cJSON_IsArray(a) ? cJSON_GetArraySize(a) : -1;
    cJSON_Delete(j);
    return n;
}

static char *rod_json_normalized(const bc_exp_rod_result *r)
{
    char *t = bc_exp_rod_json(r);
    char *n = normalized(t);
    bc_io_free(t);
    return n;
}

static char *bend_json_normalized(const bc_exp_bend_result *r)
{
    char *t = bc_exp_bend_json(r);
    char *n = normalized(t);
    bc_io_free(t);
    return n;
}

/* ---- the definitions used below ---------------------------------------------------------- */

/* A hanging muscle (Fig. 4d-e): VPS-16, R 1.6 mm, h_f 0.17 mm, L 320 mm, 0 to 30 kPa. */
static void hang_def(bc_exp_rod_def *d, const bc_design *dsg, int points)
{
    bc_exp_rod_def_init(d);
    d->design = dsg;
    d->scenario = BC_SCENARIO_HANG;
    d->section.h_f_target = 0.17e-3;
    d->length = 0.32;
    d->pressure_points = points;
    d->pressure_from = 0;
    d->pressure_to = 30e3;
}

/* A blocked cantilever (Fig. 3c): VPS-32, R 2 mm, h_f 200 um, L 60 mm, 0 to 15 kPa. */
static void block_def(bc_exp_rod_def *d, const bc_design *dsg)
{
    bc_exp_rod_def_init(d);
    d->design = dsg;
    d->scenario = BC_SCENARIO_BLOCK;
    d->section.h_f_target = 200e-6;
    d->length = 0.06;
    d->pressure_points = 6;
    d->pressure_from = 0;
    d->pressure_to = 15e3;
}

/* A free rod moving from rest under a pressure ramp, 40 segments, in water. */
static void motion_def(bc_exp_rod_def *d, const bc_design *dsg)
{
    bc_exp_rod_def_init(d);
    d->design = dsg;
    d->scenario = BC_SCENARIO_FREE;
    d->section.h_f_target = 0.17e-3;
    d->length = 0.05;
    d->segments = 40;
    d->duration = 0.5;
    d->pressure_points = 11;
    d->pressure_from = 0;
    d->pressure_to = 10e3;
    d->viscosity = 1e-3;
}

static void bend_energy_def(bc_exp_bend_def *d, const bc_design *dsg)
{
    bc_exp_bend_def_init(d);
    d->design = dsg;
    d->models = BC_BEND_ENERGY;
    d->section.h_f_target = 165e-6;
    d->pressure_points = 31;
    d->pressure_from = 0;
    d->pressure_to = 30e3;
}

static bc_design g_vps16, g_vps32;

/* ---- life cycle -------------------------------------------------------------------------- */

static void test_defaults(void)
{
    bc_exp_rod_def d;
    memset(&d, 0x5a, sizeof d);
    bc_exp_rod_def_init(&d);
    CHECK(d.design == NULL);
    CHECK(d.scenario == -1 && d.mode == -1);
    CHECK(d.model == 0); /* the design's inflation model, else the scaling law */
    CHECK(isnan(d.section.law.prefactor) && isnan(d.section.law.exponent)); /* likewise */
    CHECK(isnan(d.length) && d.segments == 100);
    CHECK(d.pressure_points == 0 && d.curvature_points == 0 && d.elongation_points == 0);
    CHECK(isnan(d.bending_stiffness) && isnan(d.weight_per_length) && isnan(d.mass) &&
          isnan(d.bend_angle) && isnan(d.surface_at));
    CHECK(d.liquid_density == 0 && d.duration == 0 && d.viscosity == 0 && d.shapes == 0);
    CHECK(!d.planar && !d.gravity && d.program == BC_PRESSURE_RAMP);
    CHECK(d.node_force == NULL && d.load == NULL);
    CHECK(d.section.kind == BC_SECTION_CAST && isnan(d.section.h_f_target));

    bc_exp_bend_def b;
    memset(&b, 0x5a, sizeof b);
    bc_exp_bend_def_init(&b);
    CHECK(b.design == NULL && b.models == (BC_BEND_SCALING | BC_BEND_ENERGY));
    CHECK(b.pressure_points == 0 && isnan(b.length));

    /* destroy(NULL) does nothing, and a NULL definition or result address is refused */
    bc_exp_rod_destroy(NULL);
    bc_exp_bend_destroy(NULL);
    bc_exp_rod_result *r = (bc_exp_rod_result *)&d;
    CHECK_STATUS(bc_exp_rod_run(NULL, NULL, &r), BC_ERR_INVALID);
    CHECK(r == NULL);
    CHECK_STATUS(bc_exp_rod_run(&d, NULL, NULL), BC_ERR_INVALID);
    bc_exp_bend_result *br = (bc_exp_bend_result *)&b;
    CHECK_STATUS(bc_exp_bend_run(NULL, NULL, &br), BC_ERR_INVALID);
    CHECK(br == NULL);
    CHECK(bc_exp_rod_json(NULL) == NULL);
}

/* One bad field: BC_ERR_INVALID, *out NULL, and each of the texts in the message. */
static void expect_rod_invalid(const bc_exp_rod_def *d, const char *const *texts)
{
    bc_exp_rod_result *r = (bc_exp_rod_result *)d; /* anything but NULL */
    int s = bc_exp_rod_run(d, NULL, &r);
    if (s != BC_ERR_INVALID)
        T_FAIL("status %d, expected BC_ERR_INVALID (%s) for '%s'", s, bc_last_error(), texts[0]);
    if (r != NULL) {
        T_FAIL("result set on bad input ('%s')", texts[0]);
        if (s != BC_ERR_INVALID)
            bc_exp_rod_destroy(r);
    }
    for (int k = 0; texts[k]; k++)
        CHECK_MESSAGE(texts[k]);
}

static void test_rod_bad_input(void)
{
    bc_exp_rod_def d;
    hang_def(&d, &g_vps16, 31);
    d.segments = 1;
    expect_rod_invalid(&d, (const char *const[]){"segments = 1", "[2, 10000000]", NULL});

    hang_def(&d, &g_vps16, 31);
    d.length = -0.32;
    expect_rod_invalid(&d, (const char *const[]){"length = -0.32 m", "(0, 100] m", NULL});

    hang_def(&d, &g_vps16, 31);
    d.pressure_from = 30e3;
    d.pressure_to = 0;
    expect_rod_invalid(
        &d, (const char *const[]){"pressure = 30000 to 0 Pa", "V0 <= V1", "1e+08 Pa", NULL});

    hang_def(&d, &g_vps16, 31);
    d.pressure_to = NAN;
    expect_rod_invalid(&d, (const char *const[]){"pressure = 0 to nan Pa", NULL});

    hang_def(&d, &g_vps16, 31);
    d.pressure_points = 20000;
    expect_rod_invalid(&d, (const char *const[]){"pressure: 20000 points", "[0, 10000]", NULL});

    hang_def(&d, &g_vps16, 31);
    d.scenario = 7;
    expect_rod_invalid(&d, (const char *const[]){"scenario = 7", "free (0)", "lift (4)", NULL});

    bc_exp_rod_def_init(&d); /* the scenario is required */
    expect_rod_invalid(&d, (const char *const[]){"scenario = -1", NULL});

    hang_def(&d, &g_vps16, 31);
    d.mass = 2e-3;
    expect_rod_invalid(&d, (const char *const[]){"mass = 0.002 kg", "lift", "hang", NULL});

    hang_def(&d, &g_vps16, 31);
    d.scenario = BC_SCENARIO_LIFT;
    expect_rod_invalid(&d, (const char *const[]){"needs a mass", ">= 0 kg", NULL});

    hang_def(&d, &g_vps16, 31);
    d.mass = -1e-3;
    d.scenario = BC_SCENARIO_LIFT;
    expect_rod_invalid(&d, (const char *const[]){"mass = -0.001 kg", "[0, 1000] kg", NULL});

    hang_def(&d, &g_vps16, 31);
    d.bend_angle = 4;
    expect_rod_invalid(&d, (const char *const[]){"bend_angle = 4 rad", "[-pi, pi] rad", NULL});

    hang_def(&d, &g_vps16, 31);
    d.weight_per_length = INFINITY;
    expect_rod_invalid(
        &d, (const char *const[]){"weight_per_length = inf N/m", "[-1e+05, 1e+05] N/m", NULL});

    hang_def(&d, &g_vps16, 31);
    d.liquid_density = -1;
    expect_rod_invalid(&d, (const char *const[]){"liquid_density = -1 kg/m^3", NULL});

    hang_def(&d, &g_vps16, 31);
    d.bending_stiffness = 0;
    expect_rod_invalid(
        &d, (const char *const[]){"bending_stiffness = 0 N m^2", "(0, 1000] N m^2", NULL});

    hang_def(&d, &g_vps16, 31);
    d.duration = -2;
    expect_rod_invalid(&d, (const char *const[]){"duration = -2 s", "[0, 1e+05] s", NULL});

    hang_def(&d, &g_vps16, 31);
    d.gravity = true;
    expect_rod_invalid(&d, (const char *const[]){"gravity", "free or block", NULL});

    /* the hanging rod's coil must hold the tube: L > 2 pi R */
    hang_def(&d, &g_vps16, 31);
    d.length = 0.005;
    expect_rod_invalid(&d, (const char *const[]){"length = 5 mm", "2 pi R", NULL});

    /* a motion with a table: each row checked */
    double t[2] = {0, 0}, p[2] = {0, 1e4};
    motion_def(&d, &g_vps16);
    d.program = BC_PRESSURE_TABLE;
    d.program_points = 2;
    d.program_time = t;
    d.program_pressure = p;
    expect_rod_invalid(&d, (const char *const[]){"row 2", "increase", NULL});

    /* the options as JSON: an unknown key and a bad value name the option as the command
     * line spells it */
    bc_exp_rod_def_init(&d);
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"scenario\": \"hang\", \"lenght\": 0.3}", &d),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("rod: unknown option '--lenght'");
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"scenario\": \"swing\"}", &d), BC_ERR_INVALID);
    CHECK_MESSAGE("--scenario 'swing'");
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"length\": \"3 parsecs\"}", &d), BC_ERR_INVALID);
    CHECK_MESSAGE("--length '3 parsecs': unknown unit");
    CHECK_MESSAGE("unknown unit");
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"pressure\": \"0:30kN:4\"}", &d), BC_ERR_INVALID);
    CHECK_MESSAGE("--pressure '30kN': unknown unit 'kN' for a pressure");
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"pressure\": \"0:30kPa:0\"}", &d), BC_ERR_INVALID);
    CHECK_MESSAGE("--pressure '0:30kPa:0'");
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"nodes\": 1.5}", &d), BC_ERR_INVALID);
    CHECK_MESSAGE("--nodes '1.5': the number of segments must be a whole number in [2, 10000000]");
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"bend_angle\": \"3 m\"}", &d), BC_ERR_INVALID);
    CHECK_MESSAGE("--bend-angle '3 m': unknown unit 'm' for an angle");
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"shapes\": 3}", &d), BC_ERR_INVALID);
    CHECK_MESSAGE("--scenario is required");
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"scenario\": \"hang\", \"gravity\": true}", &d),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("--gravity goes with --scenario free or block");
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"scenario\": \"free\", \"shapes\": 3, "
                                          "\"pressure\": [0, 20000, 5]}", &d), BC_OK);
    CHECK(d.pressure_points == 5 && d.pressure_to == 20000 && d.mode == BC_ROD_MODE_TRACE);
    CHECK(d.shapes == 3 && d.shapes_in_json);

    /* the bend's options */
    bc_exp_bend_def bd;
    bc_exp_bend_def_init(&bd);
    CHECK_STATUS(bc_exp_bend_def_from_json("{\"model\": \"scaling,fem\", \"pressure\": "
                                           "\"0:40kPa:21\", \"hf\": \"165um\"}", &bd),
                 BC_OK);
    CHECK(bd.models == (BC_BEND_SCALING | BC_BEND_FEM) && bd.pressure_points == 21 &&
          bd.pressure_to == 40e3 && fabs(bd.section.h_f_target - 165e-6) < 1e-18);
    CHECK_STATUS(bc_exp_bend_def_from_json("{\"model\": \"scaling,energetic\"}", &bd),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("'energetic' is not a model");
    CHECK_STATUS(bc_exp_bend_def_from_json("{\"scenario\": \"free\"}", &bd), BC_ERR_INVALID);
    CHECK_MESSAGE("bend: unknown option '--scenario'");
    CHECK_STATUS(bc_exp_rod_def_from_json("[1, 2]", &d), BC_ERR_PARSE);

    /* and the options that parse give the fields */
    bc_exp_rod_def_init(&d);
    CHECK_OK(bc_exp_rod_def_from_json("{\"scenario\": \"hang\", \"pressure\": \"0:30kPa:31\", "
                                      "\"length\": \"320mm\", \"hf\": \"170um\", \"nodes\": 80}",
                                      &d));
    CHECK(d.scenario == BC_SCENARIO_HANG && d.pressure_points == 31 && d.segments == 80);
    CHECK_REL(d.pressure_to, 30e3, 1e-15);
    CHECK_REL(d.length, 0.32, 1e-15);
    CHECK_REL(d.section.h_f_target, 170e-6, 1e-15);
}

static void test_bend_bad_input(void)
{
    bc_exp_bend_def d;
    bc_exp_bend_result *r = NULL;
    bend_energy_def(&d, &g_vps16);
    d.models = 8;
    CHECK_STATUS(bc_exp_bend_run(&d, NULL, &r), BC_ERR_INVALID);
    CHECK(r == NULL);
    CHECK_MESSAGE("models = 8");

    bend_energy_def(&d, &g_vps16);
    d.pressure_from = 2e4;
    d.pressure_to = 1e4;
    CHECK_STATUS(bc_exp_bend_run(&d, NULL, &r), BC_ERR_INVALID);
    CHECK(r == NULL);
    CHECK_MESSAGE("pressure = 20000 to 10000 Pa");
    CHECK_MESSAGE("1e+08 Pa");

    bend_energy_def(&d, &g_vps16);
    d.pressure_points = -3;
    CHECK_STATUS(bc_exp_bend_run(&d, NULL, &r), BC_ERR_INVALID);
    CHECK(r == NULL);
    CHECK_MESSAGE("pressure_points = -3");

    bend_energy_def(&d, &g_vps16);
    d.length = 0;
    CHECK_STATUS(bc_exp_bend_run(&d, NULL, &r), BC_ERR_INVALID);
    CHECK(r == NULL);
    CHECK_MESSAGE("length = 0 m");
    CHECK_MESSAGE("(0, 100] m");
}

/* The flat interface's models: the command line's words, a list of them, nothing else. */
static void test_api_bend_models(void)
{
    const char *design = "{\"material\": \"VPS-16\", \"cast\": {\"radius\": \"1.6mm\"}}";
    static const char *const bad[] = {"fem2", "scalingx", "energy,", "all,femm", "Scaling"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        bc_api_result *h = (bc_api_result *)design;
        CHECK_STATUS(bc_api_bend_run(design, bad[k], 0, 2e4, 5, 165e-6, &h), BC_ERR_INVALID);
        CHECK(h == NULL);
        CHECK_MESSAGE("is not a model: must be scaling, energy, fem or all");
    }
    /* a list, and all: the models asked for, no other */
    static const char *const good[] = {"scaling,energy", "energy", "all"};
    static const int ran[3][3] = {{1, 1, 0}, {0, 1, 0}, {1, 1, 1}};
    for (int k = 0; k < 3; k++) {
        bc_api_result *h = NULL;
        CHECK_OK(bc_api_bend_run(design, good[k], 0, 2e4, 3, 165e-6, &h));
        char *j = NULL;
        CHECK_OK(bc_api_result_json(h, &j));
        cJSON *t = j ? cJSON_Parse(j) : NULL;
        CHECK(t != NULL);
        static const char *const names[3] = {"scaling", "energy", "fem"};
        for (int m = 0; t && m < 3; m++) {
            const cJSON *models = cJSON_GetObjectItemCaseSensitive(t, "models");
            const cJSON *c = cJSON_GetObjectItemCaseSensitive(models ? models : t, names[m]);
            if ((c != NULL) != ran[k][m])
                T_FAIL("models '%s': %s %s", good[k], names[m], c ? "ran" : "did not run");
        }
        cJSON_Delete(t);
        bc_api_free(j);
        bc_api_result_destroy(h);
    }
}

/* ---- observers --------------------------------------------------------------------------- */

typedef struct watch {
    int stop_after; /* 0: never */
    int events, with_state, bad_state, kind_seen, last_done, total;
    int expected_nodes;
    double tip[64][3]; /* the centerline's last node at each event */
    double value[64];
    double pressure[64];
} watch;

static int watch_fn(const bc_event *e, void *user)
{
    watch *w = user;
    if (w->events < 64) {
        w->value[w->events] = e->value;
        w->pressure[w->events] = e->pressure;
        if (e->xyz && e->nodes > 0)
            memcpy(w->tip[w->events], e->xyz + 3 * (e->nodes - 1), 3 * sizeof(double));
    }
    w->events++;
    w->kind_seen = e->kind;
    w->last_done = e->done;
    w->total = e->total;
    if (e->xyz && e->nodes > 0) {
        w->with_state++;
        int ok = e->nodes == w->expected_nodes;
        for (int i = 0; ok && i < 3 * e->nodes; i++)
            ok = isfinite(e->xyz[i]);
        /* the clamp holds the first node at the origin */
        if (ok)
            ok = fabs(e->xyz[0]) + fabs(e->xyz[1]) + fabs(e->xyz[2]) < 1e-12;
        if (!ok)
            w->bad_state++;
    }
    return w->stop_after > 0 && w->events >= w->stop_after;
}

static void test_observer_stops_sweep(void)
{
    bc_exp_rod_def d;
    hang_def(&d, &g_vps16, 31);
    watch w = {.stop_after = 7, .expected_nodes = d.segments + 1};
    bc_observer obs = {watch_fn, &w};
    bc_exp_rod_result *r = NULL;
    CHECK_STATUS(bc_exp_rod_run(&d, &obs, &r), BC_CANCELLED);
    CHECK(r != NULL);
    if (!r)
        return;
    CHECK(r->status == BC_CANCELLED);
    CHECK(w.events == 7 && w.kind_seen == BC_EVENT_EQUILIBRIUM && w.total == 31);
    CHECK(w.with_state == 7 && w.bad_state == 0);
    /* the caller's stop is no failure: the message says what was done */
    CHECK(strstr(r->run.message, "stopped by the observer after 7 equilibria") != NULL);
    CHECK(strstr(r->run.message, "failed") == NULL);
    char *t = bc_exp_rod_json(r);
    CHECK(t != NULL);
    if (t) {
        cJSON *j = cJSON_Parse(t);
        CHECK(j != NULL);
        cJSON_Delete(j);
        CHECK(!has_non_finite(t));
        CHECK(array_size(t, "pressure") == 7);
        CHECK(array_size(t, "contraction") == 7);
        CHECK(array_size(t, "tip") == 7);
    }
    bc_io_free(t);
    /* the points kept are the serial run's first seven */
    bc_exp_rod_result *full = NULL;
    CHECK_OK(bc_exp_rod_run(&d, NULL, &full));
    if (full) {
        int n = 0;
        for (int i = 0; i < r->run.count && i < full->run.count; i++)
            n += memcmp(r->run.point[i].tip, full->run.point[i].tip, sizeof r->run.point[i].tip) !=
                 0;
        CHECK(n == 0);
    }
    bc_exp_rod_destroy(full);
    bc_exp_rod_destroy(r);
}

static void test_observer_stops_motion(void)
{
    bc_exp_rod_def d;
    motion_def(&d, &g_vps16);
    watch w = {.stop_after = 4, .expected_nodes = d.segments + 1};
    bc_observer obs = {watch_fn, &w};
    bc_exp_rod_result *r = NULL;
    CHECK_STATUS(bc_exp_rod_run(&d, &obs, &r), BC_CANCELLED);
    CHECK(r != NULL);
    if (!r)
        return;
    CHECK(r->kind == BC_EXP_ROD_MOTION && r->status == BC_CANCELLED);
    CHECK(w.events == 4 && w.kind_seen == BC_EVENT_FRAME && w.total == 11);
    CHECK(w.with_state == 4 && w.bad_state == 0);
    CHECK(r->motion.done == 4);
    CHECK(strstr(r->run.message, "stopped by the observer at t = 0.15 s") != NULL);
    /* the frames' times: 0, 0.05, 0.1, 0.15 s */
    CHECK_ABS(w.value[3], 0.15, 1e-15);
    char *t = bc_exp_rod_json(r);
    CHECK(t != NULL);
    if (t) {
        cJSON *j = cJSON_Parse(t);
        CHECK(j != NULL);
        cJSON_Delete(j);
        CHECK(!has_non_finite(t));
        CHECK(array_size(t, "time") == 4);
        CHECK(array_size(t, "tip") == 4);
        CHECK(array_size(t, "kinetic_energy") == 4);
    }
    bc_io_free(t);
    bc_exp_rod_destroy(r);
}

/* A network's motion stopped by its observer: the frames done, and the surface's frame
 * one of them (the last) when the frame asked for was not reached. */
static void test_observer_stops_network_motion(void)
{
    const char *src = getenv("BC_SOURCE_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/examples/fig1e_cross.json", src ? src : ".");
    bc_design *dsg = malloc(sizeof *dsg);
    if (!dsg || bc_design_load(path, dsg) != BC_OK) {
        T_FAIL("%s: %s", path, bc_last_error());
        free(dsg);
        return;
    }
    CHECK(dsg->has_network);
    bc_exp_rod_def d;
    bc_exp_rod_def_init(&d);
    d.design = dsg;
    d.scenario = BC_SCENARIO_FREE;
    d.duration = 0.3;
    d.pressure_points = 7;
    d.pressure_to = 10e3;
    d.viscosity = 1e-3;
    d.surface_at = 0.3;
    watch w = {.stop_after = 3, .expected_nodes = -1};
    bc_observer obs = {watch_fn, &w};
    bc_exp_rod_result *r = NULL;
    CHECK_STATUS(bc_exp_rod_run(&d, &obs, &r), BC_CANCELLED);
    if (r) {
        CHECK(r->kind == BC_EXP_ROD_NETWORK_MOTION && r->network.done == 3 && w.events == 3);
        char *t = bc_exp_rod_json(r);
        cJSON *j = t ? cJSON_Parse(t) : NULL;
        CHECK(j && !has_non_finite(t));
        const cJSON *f = cJSON_GetObjectItemCaseSensitive(j, "surface_frame");
        CHECK(cJSON_IsNumber(f) && f->valuedouble == 2);
        CHECK(array_size(t, "time") == 3);
        cJSON_Delete(j);
        bc_io_free(t);
    }
    bc_exp_rod_destroy(r);
    free(dsg);
}

/* The bend tells its observer after each model and stops between them. */
static void test_observer_stops_bend(void)
{
    bc_exp_bend_def d;
    bend_energy_def(&d, &g_vps16);
    d.models = BC_BEND_SCALING | BC_BEND_ENERGY;
    watch w = {.stop_after = 1};
    bc_observer obs = {watch_fn, &w};
    bc_exp_bend_result *r = NULL;
    CHECK_STATUS(bc_exp_bend_run(&d, &obs, &r), BC_CANCELLED);
    CHECK(r != NULL);
    if (!r)
        return;
    CHECK(w.events == 1 && w.kind_seen == BC_EVENT_STEP && w.total == 2 && w.with_state == 0);
    CHECK(r->status == BC_CANCELLED);
    CHECK(r->bend.curve[0].ran && r->bend.curve[0].points == 31 && !r->bend.curve[1].ran);
    CHECK_MESSAGE("after the scaling model");
    char *t = bc_exp_bend_json(r);
    cJSON *j = t ? cJSON_Parse(t) : NULL;
    CHECK(j != NULL && !has_non_finite(t));
    CHECK(cJSON_GetObjectItemCaseSensitive(j, "scaling") != NULL);
    CHECK(cJSON_GetObjectItemCaseSensitive(j, "energy") == NULL);
    cJSON_Delete(j);
    bc_io_free(t);
    bc_exp_bend_destroy(r);
}

/* At each equilibrium the observer sees the state of that equilibrium: the centerline's
 * last node is the point's tip. */
static void test_observer_sees_centerline(void)
{
    bc_exp_rod_def d;
    hang_def(&d, &g_vps16, 16);
    d.segments = 60;
    watch w = {.expected_nodes = 61};
    bc_observer obs = {watch_fn, &w};
    bc_exp_rod_result *r = NULL;
    CHECK_OK(bc_exp_rod_run(&d, &obs, &r));
    if (!r)
        return;
    CHECK(w.events == 16 && w.with_state == 16 && w.bad_state == 0);
    int k = 0, mismatched = 0;
    for (int i = 0; i < r->run.count && k < 64; i++) {
        const bc_rod_point *p = &r->run.point[i];
        if (p->fold)
            continue;
        if (p->param != w.value[k] || memcmp(p->tip, w.tip[k], sizeof p->tip) != 0)
            mismatched++;
        /* and its pressure, the grid's */
        if (w.pressure[k] != r->run.point_pressure[i] || w.pressure[k] != r->run.pressure[k])
            mismatched++;
        k++;
    }
    CHECK(k == w.events);
    CHECK(mismatched == 0);
    bc_exp_rod_destroy(r);

    /* a free rod traced through its branch: an event per value too */
    bc_exp_rod_def f;
    bc_exp_rod_def_init(&f);
    f.design = &g_vps16;
    f.scenario = BC_SCENARIO_FREE;
    f.segments = 50;
    f.curvature_points = 9;
    f.curvature_from = 0;
    f.curvature_to = 40;
    watch wf = {.expected_nodes = 51};
    bc_observer of = {watch_fn, &wf};
    CHECK_OK(bc_exp_rod_run(&f, &of, &r));
    CHECK(wf.events >= 9 && wf.bad_state == 0 && wf.with_state == wf.events);
    bc_exp_rod_destroy(r);
}

/* A trace through folds meets some values more than once: the observer is told of every
 * equilibrium recorded, not only of the first N, and can stop the trace past N. */
typedef struct counter {
    int events, stop_at, last_done, monotone, total_after_n, total_before_n;
} counter;

static int count_fn(const bc_event *e, void *user)
{
    counter *c = user;
    c->events++;
    c->monotone &= e->done == c->last_done + 1 && e->nodes > 0;
    c->last_done = e->done;
    if (e->done <= 26)
        c->total_before_n &= e->total == 26;
    else
        c->total_after_n &= e->total == 0;
    return c->stop_at > 0 && c->events >= c->stop_at;
}

static void test_observer_told_every_traced_equilibrium(void)
{
    bc_exp_rod_def d;
    hang_def(&d, &g_vps16, 26);
    d.mode = BC_ROD_MODE_TRACE;
    d.planar = true;
    counter c = {0, 0, 0, 1, 1, 1};
    bc_observer obs = {count_fn, &c};
    bc_exp_rod_result *r = NULL;
    CHECK_OK(bc_exp_rod_run(&d, &obs, &r));
    if (!r)
        return;
    int equilibria = 0;
    for (int i = 0; i < r->run.count; i++)
        equilibria += !r->run.point[i].fold;
    CHECK(equilibria > 26); /* the branch crosses some pressures again */
    CHECK(c.events == equilibria && c.monotone && c.total_before_n && c.total_after_n);
    bc_exp_rod_destroy(r);
    /* and a stop past the N values is heard */
    counter s = {0, 30, 0, 1, 1, 1};
    bc_observer stop = {count_fn, &s};
    CHECK_STATUS(bc_exp_rod_run(&d, &stop, &r), BC_CANCELLED);
    CHECK(s.events == 30);
    if (r) {
        char *t = bc_exp_rod_json(r);
        CHECK(t && array_size(t, "pressure") == 30 && !has_non_finite(t));
        bc_io_free(t);
    }
    bc_exp_rod_destroy(r);
}

static int never_stop(const bc_event *e, void *user)
{
    (void)e;
    (*(int *)user)++;
    return 0;
}

/* Attaching an observer changes no bit of the result. */
static void test_observer_changes_nothing(void)
{
    bc_exp_rod_def defs[3];
    hang_def(&defs[0], &g_vps16, 31);
    block_def(&defs[1], &g_vps32);
    motion_def(&defs[2], &g_vps16);
    for (int k = 0; k < 3; k++) {
        int count = 0;
        bc_observer obs = {never_stop, &count};
        bc_exp_rod_result *a = NULL, *b = NULL;
        CHECK_OK(bc_exp_rod_run(&defs[k], NULL, &a));
        CHECK_OK(bc_exp_rod_run(&defs[k], &obs, &b));
        CHECK(count > 0);
        char *ja = a ? rod_json_normalized(a) : NULL, *jb = b ? rod_json_normalized(b) : NULL;
        CHECK(ja && jb && strcmp(ja, jb) == 0);
        free(ja);
        free(jb);
        bc_exp_rod_destroy(a);
        bc_exp_rod_destroy(b);
    }
}

/* ---- threads ----------------------------------------------------------------------------- */

#define NEXP 4

/* Experiment k's normalized JSON (NULL on failure). */
static char *run_experiment(int k)
{
    bc_exp_rod_def d;
    bc_exp_rod_result *r = NULL;
    if (k == 2) {
        bc_exp_bend_def b;
        bend_energy_def(&b, &g_vps16);
        bc_exp_bend_result *br = NULL;
        char *j = bc_exp_bend_run(&b, NULL, &br) == BC_OK ? bend_json_normalized(br) : NULL;
        bc_exp_bend_destroy(br);
        return j;
    }
    if (k == 0)
        hang_def(&d, &g_vps16, 31);
    else if (k == 1)
        block_def(&d, &g_vps32);
    else
        motion_def(&d, &g_vps16);
    char *j = bc_exp_rod_run(&d, NULL, &r) == BC_OK ? rod_json_normalized(r) : NULL;
    bc_exp_rod_destroy(r);
    return j;
}

typedef struct worker {
    int first;
    char *json[NEXP];
} worker;

static void *work(void *arg)
{
    worker *w = arg;
    for (int i = 0; i < NEXP; i++) {
        int k = (w->first + i) % NEXP;
        w->json[k] = run_experiment(k);
    }
    return NULL;
}

static void test_threads_give_serial_bits(void)
{
    char *serial[NEXP];
    for (int k = 0; k < NEXP; k++) {
        serial[k] = run_experiment(k);
        CHECK(serial[k] != NULL);
    }
    worker w[NEXP];
    pthread_t th[NEXP];
    int started = 0;
    for (int t = 0; t < NEXP; t++) {
        memset(&w[t], 0, sizeof w[t]);
        w[t].first = t; /* each thread runs all four, starting with a different one */
        if (pthread_create(&th[t], NULL, work, &w[t]) == 0)
            started++;
        else
            T_FAIL("pthread_create %d", t);
    }
    for (int t = 0; t < started; t++)
        pthread_join(th[t], NULL);
    int differ = 0;
    for (int t = 0; t < started; t++)
        for (int k = 0; k < NEXP; k++) {
            if (!w[t].json[k] || !serial[k] || strcmp(w[t].json[k], serial[k]) != 0) {
                differ++;
                fprintf(stderr, "  thread %d, experiment %d differs from the serial run\n", t, k);
            }
            free(w[t].json[k]);
        }
    CHECK(started == NEXP && differ == 0);
    for (int k = 0; k < NEXP; k++)
        free(serial[k]);
}

/* ---- the command line -------------------------------------------------------------------- */

/* The tool's stdout for the arguments (stderr dropped) and its exit code; NULL without
 * BC_CLI. */
static char *cli_output(const char *args, int *code)
{
    const char *cli = getenv("BC_CLI");
    *code = -1;
    if (!cli)
        return NULL;
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "'%s' %s 2>/dev/null", cli, args);
    FILE *p = popen(cmd, "r");
    if (!p)
        return NULL;
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    for (;;) {
        if (!buf)
            break;
        if (n + 4096 > cap) {
            char *nb = realloc(buf, cap *= 2);
            if (!nb) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
        }
        size_t got = fread(buf + n, 1, 4096, p);
        n += got;
        if (got == 0)
            break;
    }
    int st = pclose(p);
    *code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    if (buf)
        buf[n] = '\0';
    return buf;
}

/* The library's JSON (normalized) equals the tool's for the arguments. */
static void same_as_cli(const char *label, const char *library_json, const char *args)
{
    int code;
    char *out = cli_output(args, &code);
    if (!out) {
        T_FAIL("%s: the tool did not run (BC_CLI = %s)", label,
               getenv("BC_CLI") ? getenv("BC_CLI") : "unset");
        return;
    }
    char *c = normalized(out);
    if (code != 0 || !c || !library_json || strcmp(c, library_json) != 0) {
        T_FAIL("%s: the library's JSON differs from `bubblecast %s --format json` (exit %d)", label,
               args, code);
        if (c && library_json) {
            size_t i = 0;
            while (c[i] && c[i] == library_json[i])
                i++;
            fprintf(stderr, "    first difference at %zu: tool '%.80s' library '%.80s'\n", i, c + i,
                    library_json + i);
        }
    }
    free(c);
    free(out);
}

static void test_examples_match_cli(void)
{
    const char *src = getenv("BC_SOURCE_DIR");
    if (!src || !getenv("BC_CLI")) {
        T_FAIL("BC_SOURCE_DIR and BC_CLI must be set (CTest sets them)");
        return;
    }
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/examples", src);
    DIR *dp = opendir(dir);
    CHECK(dp != NULL);
    if (!dp)
        return;
    int compared = 0, refused = 0;
    struct dirent *e;
    while ((e = readdir(dp))) {
        size_t len = strlen(e->d_name);
        if (len < 6 || strcmp(e->d_name + len - 5, ".json") != 0)
            continue;
        char path[2048], args[4096];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        snprintf(args, sizeof args, "rod --scenario free '%s' --format json", path);
        int code;
        char *out = cli_output(args, &code);
        if (code == 2) { /* the tool refuses the design for this command */
            refused++;
            free(out);
            continue;
        }
        bc_design *d = malloc(sizeof *d);
        int s = d ? bc_design_load(path, d) : BC_ERR_NOMEM;
        CHECK_OK(s);
        if (s) {
            free(d);
            free(out);
            continue;
        }
        bc_exp_rod_def def;
        bc_exp_rod_def_init(&def);
        def.design = d;
        def.scenario = BC_SCENARIO_FREE;
        bc_exp_rod_result *r = NULL;
        s = bc_exp_rod_run(&def, NULL, &r);
        if (code != 0) {
            /* a computation the tool could not do (exit 1): nor can the library */
            if (s == BC_OK || s == BC_LIMIT_POINT)
                T_FAIL("%s: the tool exits %d, the library returns %d", e->d_name, code, s);
        } else {
            CHECK(s == BC_OK || s == BC_LIMIT_POINT);
            char *lib = r ? rod_json_normalized(r) : NULL;
            char *c = normalized(out);
            if (!lib || !c || strcmp(lib, c) != 0)
                T_FAIL("%s: the library's JSON differs from the tool's", e->d_name);
            else
                compared++;
            free(lib);
            free(c);
        }
        bc_exp_rod_destroy(r);
        free(d);
        free(out);
    }
    closedir(dp);
    fprintf(stderr, "  examples: %d compared with the tool, %d refused by it\n", compared, refused);
    CHECK(compared >= 3);
}

static void test_options_match_cli(void)
{
    if (!getenv("BC_CLI")) {
        T_FAIL("BC_CLI must be set (CTest sets it)");
        return;
    }
    const char *vps16 = "--material VPS-16 --radius 1.6mm";
    char args[1024];
    bc_exp_rod_def d;
    bc_exp_rod_result *r = NULL;
    char *lib;

    hang_def(&d, &g_vps16, 31);
    CHECK_OK(bc_exp_rod_run(&d, NULL, &r));
    lib = r ? rod_json_normalized(r) : NULL;
    snprintf(args, sizeof args,
             "rod --scenario hang %s --hf 0.17mm --length 320mm --pressure 0:30kPa:31 "
             "--format json",
             vps16);
    same_as_cli("hang", lib, args);
    free(lib);
    bc_exp_rod_destroy(r);

    block_def(&d, &g_vps32);
    d.model = BC_BEND_ENERGY;
    CHECK_OK(bc_exp_rod_run(&d, NULL, &r));
    lib = r ? rod_json_normalized(r) : NULL;
    same_as_cli("block, energy model", lib,
                "rod --scenario block --material VPS-32 --radius 2mm --hf 200um --length 60mm "
                "--pressure 0:15kPa:6 --model energy --format json");
    free(lib);
    bc_exp_rod_destroy(r);

    hang_def(&d, &g_vps16, 11);
    d.scenario = BC_SCENARIO_LIFT;
    d.mass = 2e-3;
    d.pressure_to = 20e3;
    d.segments = 80;
    CHECK_OK(bc_exp_rod_run(&d, NULL, &r));
    lib = r ? rod_json_normalized(r) : NULL;
    snprintf(args, sizeof args,
             "rod --scenario lift --mass 2g %s --hf 0.17mm --length 320mm --pressure 0:20kPa:11 "
             "--nodes 80 --format json",
             vps16);
    same_as_cli("lift", lib, args);
    free(lib);
    bc_exp_rod_destroy(r);

    motion_def(&d, &g_vps16);
    d.liquid_density = 1000;
    CHECK_OK(bc_exp_rod_run(&d, NULL, &r));
    lib = r ? rod_json_normalized(r) : NULL;
    snprintf(args, sizeof args,
             "rod --scenario free %s --hf 0.17mm --length 50mm --nodes 40 --motion 0.5s "
             "--pressure 0:10kPa:11 --viscosity 0.001 --liquid-density 1000 --format json",
             vps16);
    same_as_cli("motion", lib, args);
    free(lib);
    bc_exp_rod_destroy(r);

    bc_exp_rod_def_init(&d);
    d.design = &g_vps16;
    d.scenario = BC_SCENARIO_FREE;
    d.planar = true;
    d.gravity = true;
    d.bending_stiffness = 2e-6;
    d.weight_per_length = 0.04;
    d.length = 0.08;
    d.curvature_points = 7;
    d.curvature_from = 0;
    d.curvature_to = 60;
    CHECK_OK(bc_exp_rod_run(&d, NULL, &r));
    lib = r ? rod_json_normalized(r) : NULL;
    snprintf(args, sizeof args,
             "rod --scenario free %s --planar --gravity --bending-stiffness 2e-6 "
             "--weight-per-length 0.04 --length 80mm --natural-curvature 0:60:7 --format json",
             vps16);
    same_as_cli("free, given B, w and kappa_n", lib, args);
    free(lib);
    bc_exp_rod_destroy(r);

    bc_exp_bend_def b;
    bend_energy_def(&b, &g_vps16);
    b.models = BC_BEND_SCALING | BC_BEND_ENERGY;
    b.pressure_points = 16;
    bc_exp_bend_result *br = NULL;
    CHECK_OK(bc_exp_bend_run(&b, NULL, &br));
    lib = br ? bend_json_normalized(br) : NULL;
    snprintf(args, sizeof args,
             "bend %s --hf 165um --pressure 0:30kPa:16 --model scaling,energy --format json",
             vps16);
    same_as_cli("bend", lib, args);
    free(lib);
    bc_exp_bend_destroy(br);

    bc_exp_bend_def_init(&b);
    b.design = &g_vps32;
    b.models = BC_BEND_SCALING;
    CHECK_OK(bc_exp_bend_run(&b, NULL, &br));
    lib = br ? bend_json_normalized(br) : NULL;
    same_as_cli("bend, defaults", lib,
                "bend --material VPS-32 --radius 2mm --model scaling --format json");
    free(lib);
    bc_exp_bend_destroy(br);
}

/* ---- the caller's loads ------------------------------------------------------------------ */

/* The tips of a free cantilever's trace in kappa_n, loaded by its weight (w_on) or by
 * the caller's node forces (f). */
static int cantilever_tips(const double *f, double w, bool w_on, int segments, int points,
                           double *tips)
{
    bc_exp_rod_def d;
    bc_exp_rod_def_init(&d);
    d.design = &g_vps16;
    d.scenario = BC_SCENARIO_FREE;
    d.segments = segments;
    d.length = 0.05;
    d.bending_stiffness = 1.5e-6;
    d.weight_per_length = w;
    d.gravity = w_on;
    d.node_force = f;
    d.curvature_points = points;
    d.curvature_from = 0;
    d.curvature_to = points > 1 ? 30 : 0;
    bc_exp_rod_result *r = NULL;
    int s = bc_exp_rod_run(&d, NULL, &r);
    if (s == BC_OK) {
        int k = 0;
        for (int i = 0; i < r->run.count; i++)
            if (!r->run.point[i].fold && k < points)
                memcpy(tips + 3 * k++, r->run.point[i].tip, 3 * sizeof(double));
        if (k != points)
            s = BC_ERR_NO_CONVERGENCE;
    }
    bc_exp_rod_destroy(r);
    return s;
}

static void test_node_force_is_weight(void)
{
    enum { N = 100, P = 7 };
    const double L = 0.05, q = 0.01, h = L / N;
    double *f = calloc(3 * (N + 1), sizeof(double));
    if (!f) {
        T_FAIL("out of memory");
        return;
    }
    /* q ds at each node, half at the ends: the weight's lumping */
    for (int j = 0; j <= N; j++)
        f[3 * j + 1] = -q * h * (j == 0 || j == N ? 0.5 : 1.0);
    double a[3 * P], b[3 * P], none[3 * P];
    CHECK_OK(cantilever_tips(f, q, false, N, P, a));
    CHECK_OK(cantilever_tips(NULL, q, true, N, P, b));
    CHECK_OK(cantilever_tips(NULL, q, false, N, P, none));
    for (int k = 0; k < P; k++) {
        double dist = hypot(a[3 * k] - b[3 * k], a[3 * k + 1] - b[3 * k + 1]);
        CHECK(dist <= 1e-9 * hypot(b[3 * k], b[3 * k + 1]));
        CHECK(fabs(a[3 * k + 2] - b[3 * k + 2]) <= 1e-9 * L);
        /* and the load moved the tip: several mm down at kappa_n = 0 */
        if (k == 0)
            CHECK(none[1] - a[1] > 1e-3);
    }
    /* small: the linear beam's tip deflection q L^4 / (8 B) (the discretisation's error
     * O(1/N^2), the geometric nonlinearity O((delta/L)^2)) */
    const double qs = 1e-5, B = 1.5e-6;
    for (int j = 0; j <= N; j++)
        f[3 * j + 1] = -qs * h * (j == 0 || j == N ? 0.5 : 1.0);
    double t1[3];
    CHECK_OK(cantilever_tips(f, qs, false, N, 1, t1));
    CHECK_REL(-t1[1], qs * L * L * L * L / (8 * B), 1e-3);
    /* a load that is not a number: refused, the message quoting the engine's once */
    f[121] = NAN;
    CHECK_STATUS(cantilever_tips(f, qs, false, N, 1, t1), BC_ERR_INVALID);
    if (strncmp(bc_last_error(), "rod: node_force[121] = nan N: must be in", 40) != 0)
        T_FAIL("message '%s'", bc_last_error());
    free(f);
}

int main(void)
{
    if (bc_design_parse(k_vps16, "VPS-16", &g_vps16) ||
        bc_design_parse(k_vps32, "VPS-32", &g_vps32)) {
        fprintf(stderr, "the test designs do not parse: %s\n", bc_last_error());
        return 1;
    }
    RUN(test_defaults);
    RUN(test_rod_bad_input);
    RUN(test_bend_bad_input);
    RUN(test_api_bend_models);
    RUN(test_observer_stops_sweep);
    RUN(test_observer_stops_motion);
    RUN(test_observer_stops_bend);
    RUN(test_observer_stops_network_motion);
    RUN(test_observer_sees_centerline);
    RUN(test_observer_told_every_traced_equilibrium);
    RUN(test_observer_changes_nothing);
    RUN(test_threads_give_serial_bits);
    RUN(test_examples_match_cli);
    RUN(test_options_match_cli);
    RUN(test_node_force_is_weight);
    return test_summary();
}
