/* The design programs as an experiment (exp_program.h), the layer over program.h whose
 * physics tests/test_program.c validates:
 *   - the life cycle: the defaults; bad input leaves no result and names the field, its
 *     value and its range; a design that cannot be met is a result (feasible 0, message);
 *   - the four fingers of Fig. 1c (Jones et al., Nature 599, 229, 2021;
 *     examples/fig1c_fingers.json): the experiment gives the bits of the program functions
 *     called directly, each finger reaches its target angle at its own pressure (Eq. 3
 *     inverted and applied again), its curve rises from 0 through its target;
 *   - an observer that stops the Monte Carlo after k of its 20 blocks: BC_CANCELLED, the
 *     statistics of exactly k/20 of the samples, bit for bit those of a run of that many;
 *   - the target shape (examples/target_shape.json): an event per rod solve; stopped after
 *     k solves, BC_CANCELLED with k done and the best centerline so far; the achieved
 *     centerline clamped at the origin along +x, its nodes L/N apart (an inextensible rod);
 *   - the JSON is what `bubblecast design --format json` prints (the tool in BC_CLI), for
 *     the fingers, the shape and the gripper with its muscle (examples/fig4c_grip_and_lift);
 *   - four threads running one definition at once give the JSON of a serial run, bit for bit;
 *   - every allocation of a run and its JSON refused in turn: BC_ERR_NOMEM or the very JSON,
 *     and the library's bytes back where they were. */
#define _POSIX_C_SOURCE 200809L

#include "bubblecast/exp_program.h"
#include "bubblecast/io.h"
#include "failing_alloc.h"
#include "test.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI BC_PI_TEST

static bc_design *load_example(const char *name)
{
    const char *src = getenv("BC_SOURCE_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/examples/%s", src ? src : ".", name);
    bc_design *d = malloc(sizeof *d);
    if (!d)
        return NULL;
    if (bc_design_load(path, d) != BC_OK) {
        T_FAIL("%s: %s", path, bc_last_error());
        free(d);
        return NULL;
    }
    return d;
}

/* What `bubblecast design ARGS --format json --progress none` prints (NULL without BC_CLI). */
static char *cli_json(const char *args)
{
    const char *cli = getenv("BC_CLI");
    if (!cli)
        return NULL;
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "'%s' design %s --format json --progress none 2>/dev/null", cli,
             args);
    FILE *p = popen(cmd, "r");
    if (!p)
        return NULL;
    size_t cap = 1 << 16, len = 0;
    char *buf = malloc(cap);
    size_t got;
    while (buf && (got = fread(buf + len, 1, cap - len - 1, p)) > 0) {
        len += got;
        if (len + 1 == cap) {
            char *b = realloc(buf, cap *= 2);
            if (!b) {
                free(buf);
                buf = NULL;
            }
            buf = b;
        }
    }
    int rc = pclose(p);
    if (!buf || rc != 0) {
        T_FAIL("%s: exit %d", cmd, rc);
        free(buf);
        return NULL;
    }
    buf[len] = '\0';
    return buf;
}

/* The experiment's JSON against the tool's (which ends with a newline). */
static void check_same_as_cli(const bc_exp_program_result *r, const char *args)
{
    char *cli = cli_json(args);
    if (!cli) {
        T_FAIL("BC_CLI not set or the tool failed: the JSON is not compared");
        return;
    }
    char *mine = bc_exp_program_json(r);
    CHECK(mine != NULL);
    size_t n = mine ? strlen(mine) : 0;
    int same = mine && strlen(cli) == n + 1 && memcmp(cli, mine, n) == 0 && cli[n] == '\n';
    if (!same)
        T_FAIL("the JSON of `bubblecast design %s` differs from the experiment's", args);
    else
        fprintf(stderr, "  bubblecast design %s --format json: the experiment's JSON, %zu bytes\n",
                args, n);
    bc_io_free(mine);
    free(cli);
}

static void test_life_cycle(void)
{
    bc_exp_program_def def;
    bc_exp_program_def_init(&def);
    CHECK(def.design == NULL && def.model == BC_PROGRAM_SCALING && def.samples == 0 &&
          def.seed == -1 && def.threads == 0 && def.curves == 0);
    bc_exp_program_result *r = (bc_exp_program_result *)&def; /* any non-NULL */
    CHECK_STATUS(bc_exp_program_run(NULL, NULL, &r), BC_ERR_INVALID);
    CHECK(r == NULL);
    CHECK_STATUS(bc_exp_program_run(&def, NULL, NULL), BC_ERR_INVALID);
    r = (bc_exp_program_result *)&def;
    CHECK_STATUS(bc_exp_program_run(&def, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("program design: NULL");
    CHECK(r == NULL);
    bc_design *d = load_example("fig1c_fingers.json");
    if (!d)
        return;
    def.design = d;
    struct {
        int model, samples, threads;
        long seed;
        const char *says;
    } bad[] = {
        {7, 0, 0, -1, "program model = 7: must be 0"},
        {0, -3, 0, -1, "program samples = -3: must be 0 (the goal's) or 1 to 10000000"},
        {0, 0, 2000, -1, "program threads = 2000: must be 0 (all) or 1 to 1024"},
        {0, 0, 0, -5, "program seed = -5: must be -1"},
        {BC_PROGRAM_ENERGY, 0, 0, -1, "runs on the scaling law only"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        def.model = bad[i].model;
        def.samples = bad[i].samples;
        def.threads = bad[i].threads;
        def.seed = bad[i].seed;
        r = (bc_exp_program_result *)&def;
        CHECK_STATUS(bc_exp_program_run(&def, NULL, &r), BC_ERR_INVALID);
        CHECK_MESSAGE(bad[i].says);
        CHECK(r == NULL);
    }
    bc_exp_program_def_init(&def);
    def.design = d;
    /* a finger's bad length: the program's own check names it, with its unit */
    d->goal.finger[2].length = -0.012;
    r = (bc_exp_program_result *)&def;
    CHECK_STATUS(bc_exp_program_run(&def, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("fingers[2].length = -0.012 m");
    CHECK(r == NULL);
    /* the scatter too wide for a single castable sample: bad input, no result */
    d->goal.finger[2].length = 12e-3;
    d->goal.uncertainty.timing = 1e4;
    d->goal.uncertainty.samples = 40;
    r = (bc_exp_program_result *)&def;
    int s = bc_exp_program_run(&def, NULL, &r);
    CHECK(s == BC_ERR_INFEASIBLE || s == BC_ERR_INVALID);
    CHECK(r == NULL);
    /* a design that cannot be met is a result: feasible 0, the message, no Monte Carlo */
    d->goal.uncertainty.timing = 3;
    d->goal.finger[0].angle = 40 * PI;
    CHECK_STATUS(bc_exp_program_run(&def, NULL, &r), BC_ERR_INVALID); /* > 4 pi rad */
    CHECK_MESSAGE("fingers[0].angle");
    d->goal.finger[0].angle = 3.9 * PI;
    CHECK_OK(bc_exp_program_run(&def, NULL, &r));
    if (r) {
        CHECK(r->status == BC_OK && !r->feasible && !r->fingers.finger[0].feasible);
        CHECK(strlen(r->message) > 0 && strcmp(r->message, r->fingers.message) == 0);
        CHECK(!r->mc_on && isnan(r->angle[0][1]));
        fprintf(stderr, "  a finger to 702 deg: infeasible, \"%.90s...\"\n", r->message);
    }
    bc_exp_program_destroy(r);
    bc_exp_program_destroy(NULL);
    free(d);
}

static void test_fingers(void)
{
    bc_design *d = load_example("fig1c_fingers.json");
    if (!d)
        return;
    bc_exp_program_def def;
    bc_exp_program_def_init(&def);
    def.design = d;
    def.samples = 2000;
    def.curves = 1;
    bc_exp_program_result *r = NULL;
    CHECK_OK(bc_exp_program_run(&def, NULL, &r));
    if (!r) {
        free(d);
        return;
    }
    CHECK(r->goal == BC_EXP_PROGRAM_FINGERS && r->feasible && r->n == 4 && r->mc_on);
    CHECK(r->mc.samples == 2000 && r->samples_asked == 2000 && r->seed == 1);
    CHECK(r->message[0] == '\0');
    /* the bits of the program functions called directly */
    bc_scaling_law law = bc_scaling_law_default();
    static bc_program_fingers_result direct;
    static bc_program_mc_result mc;
    CHECK_OK(bc_program_fingers(&d->cast, &law, r->target, 4, &direct));
    CHECK(memcmp(direct.finger, r->fingers.finger, sizeof direct.finger) == 0 &&
          direct.h_i == r->fingers.h_i && direct.first_turn == r->fingers.first_turn);
    CHECK_OK(bc_program_fingers_mc(&d->cast, &law, r->target, &direct, &r->scatter, 2000, 1, 0, &mc,
                                   NULL, NULL));
    CHECK(memcmp(mc.h_f, r->mc.h_f, sizeof mc.h_f) == 0 &&
          memcmp(mc.pressure, r->mc.pressure, sizeof mc.pressure) == 0 &&
          mc.in_order == r->mc.in_order && mc.castable == r->mc.castable);
    /* each finger at its own pressure: its target angle, 90 deg (Eq. 3 inverted, then
     * applied); before its pressure below it, after above it (the closing sequence) */
    double worst = 0;
    for (int k = 0; k < 4; k++) {
        worst = fmax(worst, fabs(r->angle[k][k] / (PI / 2) - 1));
        for (int q = 0; q < 4; q++)
            CHECK(q < k ? r->angle[k][q] < PI / 2 : q > k ? r->angle[k][q] > PI / 2 : 1);
    }
    fprintf(stderr,
            "  four fingers of Fig. 1c: each at 90 deg at its pressure to %.1e; waits %.2f, "
            "%.2f, %.2f, %.2f s; the Monte Carlo of 2000: %d castable, in order %.4f\n",
            worst, r->fingers.finger[0].wait_time, r->fingers.finger[1].wait_time,
            r->fingers.finger[2].wait_time, r->fingers.finger[3].wait_time, r->mc.castable,
            r->mc.in_order);
    CHECK(worst < 1e-9);
    /* the curves: 201 pressures from 0 to 1.25 x 50 kPa, each finger rising from 0 and
     * through its target at its pressure (linear interpolation between the points) */
    CHECK(r->curve_points == BC_EXP_PROGRAM_CURVE_POINTS);
    if (r->curve_points == BC_EXP_PROGRAM_CURVE_POINTS) {
        CHECK(r->curve_pressure[0] == 0 && r->curve_pressure[200] == 1.25 * 50e3);
        for (int k = 0; k < 4; k++) {
            const double *a = r->curve_angle + 201 * k;
            int rising = a[0] == 0;
            for (int i = 1; i < 201; i++)
                rising = rising && a[i] > a[i - 1];
            CHECK(rising);
            double P = r->target[k].pressure, h = r->curve_pressure[1];
            int i = (int)(P / h);
            double at = a[i] + (P / h - i) * (a[i + 1] - a[i]);
            CHECK_REL(at, PI / 2, 2e-3);
        }
        char *buf = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&buf, &len);
        CHECK(f != NULL);
        if (f) {
            CHECK_OK(bc_exp_program_csv(r, f));
            fclose(f);
            CHECK(strncmp(buf,
                          "pressure_Pa,finger_0_angle_deg,finger_1_angle_deg,"
                          "finger_2_angle_deg,finger_3_angle_deg\n0,0,0,0,0\n",
                          80) == 0);
            int lines = 0;
            for (size_t i = 0; i < len; i++)
                lines += buf[i] == '\n';
            CHECK(lines == 202);
            free(buf);
        }
    }
    /* the table is computed only when asked: without curves, no CSV */
    def.curves = 0;
    bc_exp_program_result *r0 = NULL;
    CHECK_OK(bc_exp_program_run(&def, NULL, &r0));
    if (r0) {
        CHECK(r0->curve_points == 0 && r0->curve_angle == NULL);
        FILE *f = tmpfile();
        if (f) {
            CHECK_STATUS(bc_exp_program_csv(r0, f), BC_ERR_INVALID);
            CHECK_MESSAGE("curves = 0");
            fclose(f);
        }
        /* the curves are not in the JSON: the same text with and without them */
        char *a = bc_exp_program_json(r), *b = bc_exp_program_json(r0);
        CHECK(a && b && strcmp(a, b) == 0);
        bc_io_free(a);
        bc_io_free(b);
    }
    bc_exp_program_destroy(r0);
    char args[1200];
    snprintf(args, sizeof args, "'%s/examples/fig1c_fingers.json' --samples 2000",
             getenv("BC_SOURCE_DIR") ? getenv("BC_SOURCE_DIR") : ".");
    check_same_as_cli(r, args);
    bc_exp_program_destroy(r);
    free(d);
}

/* An observer that stops the run at its stop-th event, and counts them. */
typedef struct stopper {
    int stop, events, last_done, last_total;
    const char *stage;
} stopper;

static int stop_at(const bc_event *e, void *user)
{
    stopper *s = user;
    s->events++;
    s->last_done = e->done;
    s->last_total = e->total;
    s->stage = e->stage;
    return s->stop > 0 && s->events >= s->stop;
}

static void test_cancel_monte_carlo(void)
{
    bc_design *d = load_example("fig1c_fingers.json");
    if (!d)
        return;
    bc_exp_program_def def;
    bc_exp_program_def_init(&def);
    def.design = d;
    def.samples = 2000;
    def.curves = 1;
    stopper st = {3, 0, 0, 0, NULL};
    bc_observer obs = {stop_at, &st};
    bc_exp_program_result *r = NULL;
    CHECK_STATUS(bc_exp_program_run(&def, &obs, &r), BC_CANCELLED);
    CHECK(r != NULL);
    if (!r) {
        free(d);
        return;
    }
    CHECK(st.events == 3 && st.last_done == 300 && st.last_total == 2000);
    CHECK(st.stage && strcmp(st.stage, "Monte Carlo") == 0);
    CHECK(r->status == BC_CANCELLED && r->mc.samples == 300 && r->samples_asked == 2000);
    CHECK(strstr(r->message, "stopped by the observer after 300 of 2000 samples") != NULL);
    CHECK(r->curve_points == 0); /* stopped before */
    /* the statistics of the 300 samples drawn: those of a run of 300 */
    def.samples = 300;
    bc_exp_program_result *r300 = NULL;
    CHECK_OK(bc_exp_program_run(&def, NULL, &r300));
    if (r300) {
        CHECK(memcmp(r->mc.h_f, r300->mc.h_f, sizeof r->mc.h_f) == 0 &&
              memcmp(r->mc.pressure, r300->mc.pressure, sizeof r->mc.pressure) == 0 &&
              memcmp(r->mc.kappa, r300->mc.kappa, sizeof r->mc.kappa) == 0 &&
              memcmp(&r->mc.h_i, &r300->mc.h_i, sizeof r->mc.h_i) == 0 &&
              r->mc.castable == r300->mc.castable && r->mc.in_order == r300->mc.in_order);
        fprintf(stderr,
                "  the Monte Carlo stopped after 3 of 20 blocks: 300 samples, %d castable, "
                "the bits of a run of 300\n",
                r->mc.castable);
    }
    /* the stopped run's JSON says what was done */
    char *j = bc_exp_program_json(r);
    CHECK(j && strstr(j, "\"samples\":\t300,"));
    bc_io_free(j);
    /* an observer that never stops hears all 20 blocks, and changes nothing */
    def.samples = 2000;
    stopper all = {0, 0, 0, 0, NULL};
    obs.user = &all;
    bc_exp_program_result *ra = NULL, *rn = NULL;
    CHECK_OK(bc_exp_program_run(&def, &obs, &ra));
    CHECK_OK(bc_exp_program_run(&def, NULL, &rn));
    CHECK(all.events == 20 && all.last_done == 2000);
    if (ra && rn) {
        char *a = bc_exp_program_json(ra), *b = bc_exp_program_json(rn);
        CHECK(a && b && strcmp(a, b) == 0);
        bc_io_free(a);
        bc_io_free(b);
    }
    /* a stop asked at the last block stops nothing: the whole run */
    stopper last = {20, 0, 0, 0, NULL};
    obs.user = &last;
    bc_exp_program_result *rl = NULL;
    CHECK_OK(bc_exp_program_run(&def, &obs, &rl));
    CHECK(rl && rl->status == BC_OK && rl->mc.samples == 2000 && rl->curve_points == 201);
    bc_exp_program_destroy(rl);
    bc_exp_program_destroy(ra);
    bc_exp_program_destroy(rn);
    bc_exp_program_destroy(r300);
    bc_exp_program_destroy(r);
    free(d);
}

static void test_shape(void)
{
    bc_design *d = load_example("target_shape.json");
    if (!d)
        return;
    bc_exp_program_def def;
    bc_exp_program_def_init(&def);
    def.design = d;
    stopper count = {0, 0, 0, 0, NULL};
    bc_observer obs = {stop_at, &count};
    bc_exp_program_result *r = NULL;
    CHECK_OK(bc_exp_program_run(&def, &obs, &r));
    if (!r) {
        free(d);
        return;
    }
    const bc_design_shape *g = &d->goal.shape;
    CHECK(r->goal == BC_EXP_PROGRAM_SHAPE && r->feasible && r->n == g->segments);
    CHECK(count.events == r->shape.evaluations && count.last_done == r->shape.evaluations);
    CHECK(count.stage && strcmp(count.stage, "shape optimisation") == 0);
    CHECK(r->shape.nlopt_status > 0 && r->shape.rms <= 1e-3);
    CHECK(r->centerline_points == g->nodes + 1);
    /* clamped at the origin along +x; an inextensible rod: each edge the chord of an arc of
     * length h = L / N, 2 sin(kappa h / 2) / kappa, between h (straight) and the chord of
     * the largest natural curvature (free of load, the rod takes its natural curvature) */
    double L = g->length, N = g->nodes, h = L / N, kmax = 0, lo = 1, hi = 0;
    for (int k = 0; k < r->n; k++)
        kmax = fmax(kmax, fabs(r->shape.kappa[k]));
    double shortest = 2 * sin(kmax * h / 2) / kmax / h;
    if (r->centerline_points == g->nodes + 1) {
        CHECK(r->centerline[0] == 0 && r->centerline[1] == 0 && r->centerline[2] == 0);
        for (int i = 0; i < g->nodes; i++) {
            const double *a = r->centerline + 3 * i, *b = a + 3;
            double ds = sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                             (b[2] - a[2]) * (b[2] - a[2]));
            lo = fmin(lo, ds / h);
            hi = fmax(hi, ds / h);
        }
    }
    fprintf(stderr,
            "  target shape, %d segments: rms %.2e L in %d rod solves (%d events); the "
            "centerline's edges %.8f to %.8f h, the chord of the largest curvature (%.4g 1/m) "
            "%.8f h\n",
            r->n, r->shape.rms, r->shape.evaluations, count.events, lo, hi, kmax, shortest);
    CHECK(hi <= 1 + 1e-9);
    CHECK_REL(lo, shortest, 1e-6);
    char args[1200];
    snprintf(args, sizeof args, "'%s/examples/target_shape.json'",
             getenv("BC_SOURCE_DIR") ? getenv("BC_SOURCE_DIR") : ".");
    check_same_as_cli(r, args);
    /* stopped after 25 rod solves: the best 25 gave, its centerline and statistics */
    stopper st = {25, 0, 0, 0, NULL};
    obs.user = &st;
    bc_exp_program_result *rc = NULL;
    CHECK_STATUS(bc_exp_program_run(&def, &obs, &rc), BC_CANCELLED);
    CHECK(rc != NULL);
    if (rc) {
        CHECK(st.events == 25 && rc->shape.evaluations == 25 && rc->status == BC_CANCELLED);
        CHECK(strstr(rc->message, "stopped by the observer after 25 rod solves") != NULL);
        CHECK(rc->centerline_points == g->nodes + 1 && isfinite(rc->shape.rms));
        CHECK(rc->shape.rms >= r->shape.rms);
        char *j = bc_exp_program_json(rc);
        CHECK(j && strstr(j, "\"evaluations\":\t25,"));
        bc_io_free(j);
        fprintf(stderr, "  stopped after 25 rod solves: rms %.2e L so far\n", rc->shape.rms);
    }
    bc_exp_program_destroy(rc);
    bc_exp_program_destroy(r);
    free(d);
}

static void test_lift(void)
{
    bc_design *d = load_example("fig4c_grip_and_lift.json");
    if (!d)
        return;
    bc_exp_program_def def;
    bc_exp_program_def_init(&def);
    def.design = d;
    bc_exp_program_result *r = NULL;
    CHECK_OK(bc_exp_program_run(&def, NULL, &r));
    if (r) {
        CHECK(r->goal == BC_EXP_PROGRAM_LIFT && r->feasible &&
              r->states == BC_EXP_PROGRAM_LIFT_STATES);
        /* the ramp from rest: no lift at 0, the designed lift at the muscle's pressure */
        CHECK(r->state_pressure[0] == 0 && r->state_lift[0] == 0);
        CHECK_REL(r->lift.lift_achieved, r->lift_def.lift, 1e-5);
        char args[1200];
        snprintf(args, sizeof args, "'%s/examples/fig4c_grip_and_lift.json'",
                 getenv("BC_SOURCE_DIR") ? getenv("BC_SOURCE_DIR") : ".");
        check_same_as_cli(r, args);
    }
    bc_exp_program_destroy(r);
    free(d);
}

/* ---- runs on several threads at once ---- */

typedef struct thread_job {
    const bc_exp_program_def *def;
    char *json;
    int status;
} thread_job;

static void *run_job(void *arg)
{
    thread_job *j = arg;
    bc_exp_program_result *r = NULL;
    j->status = bc_exp_program_run(j->def, NULL, &r);
    j->json = r ? bc_exp_program_json(r) : NULL;
    bc_exp_program_destroy(r);
    return NULL;
}

static void same_on_threads(const bc_exp_program_def *def, const char *what)
{
    thread_job serial = {def, NULL, 0};
    run_job(&serial);
    CHECK(serial.status == BC_OK && serial.json);
    thread_job jobs[4];
    pthread_t th[4];
    int started[4];
    for (int t = 0; t < 4; t++) {
        jobs[t] = (thread_job){def, NULL, -99};
        started[t] = pthread_create(&th[t], NULL, run_job, &jobs[t]) == 0;
        CHECK(started[t]);
    }
    int same = 0;
    for (int t = 0; t < 4; t++) {
        if (started[t])
            pthread_join(th[t], NULL);
        CHECK(jobs[t].status == BC_OK);
        same += serial.json && jobs[t].json && strcmp(serial.json, jobs[t].json) == 0;
        bc_io_free(jobs[t].json);
    }
    fprintf(stderr, "  %s on 4 threads at once: %d of 4 JSON texts those of a serial run\n", what,
            same);
    CHECK(same == 4);
    bc_io_free(serial.json);
}

static void test_threads(void)
{
    bc_design *d = load_example("fig1c_fingers.json");
    bc_design *s = load_example("target_shape.json");
    if (d) {
        bc_exp_program_def def;
        bc_exp_program_def_init(&def);
        def.design = d;
        def.samples = 4000;
        def.curves = 1;
        same_on_threads(&def, "four fingers with a Monte Carlo of 4000");
    }
    if (s) {
        bc_exp_program_def def;
        bc_exp_program_def_init(&def);
        def.design = s;
        same_on_threads(&def, "the target shape");
    }
    free(d);
    free(s);
}

/* Every allocation of a run and of its JSON refused in turn (one at a time, then from it
 * on): BC_ERR_NOMEM and no result, or a result whose JSON is NULL (out of memory) or the
 * very text; never a leak. */
static void test_out_of_memory(void)
{
    bc_design *d = load_example("fig1c_fingers.json");
    if (!d)
        return;
    bc_exp_program_def def;
    bc_exp_program_def_init(&def);
    def.design = d;
    def.samples = 40;
    def.threads = 1;
    def.curves = 1;
    bc_exp_program_result *r = NULL;
    CHECK_OK(bc_exp_program_run(&def, NULL, &r));
    char *want = r ? bc_exp_program_json(r) : NULL;
    bc_exp_program_destroy(r);
    if (!want) {
        free(d);
        return;
    }
    size_t before = bc_bytes_in_use();
    bc_set_allocator(failing_alloc, failing_free, NULL);
    arm(0, 0);
    r = NULL;
    bc_exp_program_run(&def, NULL, &r);
    char *j = bc_exp_program_json(r);
    long total = atomic_load(&g_calls);
    bc_io_free(j);
    bc_exp_program_destroy(r);
    int bad = 0, nomem = 0, whole = 0;
    for (int from_on = 0; from_on < 2; from_on++)
        for (long k = 1; k <= total; k++) {
            arm(k, from_on);
            r = NULL;
            int s = bc_exp_program_run(&def, NULL, &r);
            j = r ? bc_exp_program_json(r) : NULL;
            if (s == BC_OK && j && strcmp(j, want) == 0)
                whole++;
            else if ((s == BC_ERR_NOMEM && !r) || (r && !j) ||
                     (s == BC_ERR_NOMEM && r && r->status == BC_ERR_NOMEM))
                nomem++;
            else
                bad++;
            bc_io_free(j);
            bc_exp_program_destroy(r);
            arm(0, 0);
            if (bc_bytes_in_use() != before)
                bad++;
        }
    bc_set_allocator(NULL, NULL, NULL);
    fprintf(stderr,
            "  %ld allocations of a run and its JSON, each refused alone and from it on: %d out "
            "of memory, %d whole, %d otherwise\n",
            total, nomem, whole, bad);
    CHECK(bad == 0 && nomem > 0);
    bc_io_free(want);
    free(d);
}

int main(void)
{
    RUN(test_life_cycle);
    RUN(test_fingers);
    RUN(test_cancel_monte_carlo);
    RUN(test_shape);
    RUN(test_lift);
    RUN(test_threads);
    RUN(test_out_of_memory);
    return test_summary();
}
