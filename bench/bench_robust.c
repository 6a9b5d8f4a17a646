/* Robustness of the rod's scenarios over the recipes that cast (Jones et al., Nature 599,
 * 229, 2021: Figs. 3c, 4a-f).
 *
 * Per scenario (free, block, hang, pull, lift) a fixed Latin hypercube of n recipes: the
 * material (VPS-08, VPS-16, VPS-32, categorical: a third of the strata each), the tube's
 * radius R log-uniform in 0.5-6.4 mm, the length L log-uniform in 10-400 mm, the membrane
 * h_f log-uniform in [max(50 um, 0.04 R), min(400 um, 0.25 R)] (a wall the casting gives,
 * its waiting time chosen by inverting Eq. 2), the pressure uniform in (0, P1], P1 the
 * scaling law's (Eq. 3) at kappa_n R = 1, the end of its fitted range; lift: a mass
 * log-uniform in 0.1-5 g. Each recipe is one experiment: the rod inflated from rest to its
 * pressure (pull: then its end pulled down, the default 21 elongations). The draw is this
 * file's own 64-bit generator, so the recipes are the same on every system.
 *
 * A recipe ends as: ok (BC_OK), a physical stop (the branch ended at a physical limit, its
 * points kept and the reason given: run.physical_stop), converged but coarse (the rod's
 * N = 100 segments do not resolve its coils, more than 1.5 rad a segment: r->unresolved, a
 * warning; counted apart, neither ok nor failed), refused (BC_ERR_INVALID: a recipe
 * the scenario does not take, e.g. a hanging rod shorter than 2 pi R; BC_ERR_INFEASIBLE: a
 * membrane the material does not cast, thinner than its film drains to), or a failure (any
 * other status, or a non-finite number in the points). Prints CSV per scenario: count, ok,
 * stops, refused, failures, the failure rate, the wall time; then the first few failures'
 * and stops' messages on stderr.
 *
 * Usage: bench_robust [recipes per scenario (default 1000)] [scenario name (default all)]
 * [threads (default 1)] [--slice I0:I1] [--each] [--points N]. --points N traces each
 * recipe over N pressures from 0 to its own (the scenario's default mode: for free and
 * block the trace through folds and unstable parts; default 1, the one pressure solved
 * from rest). --slice runs only the recipes I0 to
 * I1 - 1 of the n-recipe hypercube (the same recipes as in the whole run), so that a run of
 * 10^4 can be split across processes and its counts added up; --each prints one CSV line per
 * recipe run on stdout after the summary (recipe,index,...: the recipe, its outcome, the
 * status and the time). No assertions: read the rates. */
#define _POSIX_C_SOURCE 200809L

#include "bubblecast/bubblecast.h"
#include "bubblecast/exp_rod.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct recipe {
    int material;
    double radius, length, h_f, pressure, mass;
} recipe;

enum { OUT_OK, OUT_STOP, OUT_REFUSED, OUT_FAIL, OUT_COARSE };

typedef struct outcome {
    int kind, status;
    double seconds;
    char message[1100];
} outcome;

static const char *const k_materials[3] = {"VPS-08", "VPS-16", "VPS-32"};
static bc_design g_material[3];

/* splitmix64: a fixed generator */
static double uniform(unsigned long long *s)
{
    unsigned long long z = (*s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

/* A random permutation of 0..n-1 (Fisher-Yates). */
static void permutation(int *p, int n, unsigned long long *s)
{
    for (int i = 0; i < n; i++)
        p[i] = i;
    for (int i = n - 1; i > 0; i--) {
        int j = (int)(uniform(s) * (i + 1));
        if (j > i)
            j = i;
        int t = p[i];
        p[i] = p[j];
        p[j] = t;
    }
}

static double log_between(double lo, double hi, double u) { return lo * pow(hi / lo, u); }

/* The Latin hypercube: each of the six coordinates in n strata, one recipe per stratum. */
static int draw(recipe *rc, int n, int scenario)
{
    unsigned long long seed = 0x5EED2021ULL + 7919ULL * (unsigned long long)scenario;
    int *perm = malloc(sizeof(int) * (size_t)n);
    double *u = malloc(sizeof(double) * 6 * (size_t)n);
    if (!perm || !u) {
        free(perm);
        free(u);
        return -1;
    }
    for (int d = 0; d < 6; d++) {
        permutation(perm, n, &seed);
        for (int i = 0; i < n; i++)
            u[6 * i + d] = (perm[i] + uniform(&seed)) / n;
    }
    bc_scaling_law law = bc_scaling_law_default();
    for (int i = 0; i < n; i++) {
        const double *x = u + 6 * i;
        recipe *r = &rc[i];
        r->material = (int)(3 * x[0]);
        if (r->material > 2)
            r->material = 2;
        r->radius = log_between(0.5e-3, 6.4e-3, x[1]);
        r->length = log_between(10e-3, 400e-3, x[2]);
        double lo = fmax(50e-6, 0.04 * r->radius), hi = fmin(400e-6, 0.25 * r->radius);
        r->h_f = log_between(lo, hi, x[3]);
        double G = g_material[r->material].cast.material.shear_modulus, p1 = NAN;
        if (bc_scaling_pressure(&law, 1.0 / r->radius, r->radius, G, r->h_f, &p1, NULL) ||
            !(p1 > 0))
            p1 = 30e3;
        r->pressure = fmax(1e-3, x[4]) * p1;
        r->mass = log_between(0.1e-3, 5e-3, x[5]);
    }
    free(perm);
    free(u);
    return 0;
}

static bool finite_points(const bc_exp_rod_result *r)
{
    for (int i = 0; i < r->run.count; i++) {
        const bc_rod_point *p = &r->run.point[i];
        double v[] = {p->param,  p->kappa_n,   p->tip[0],      p->tip[1],
                      p->tip[2], p->tip_angle, p->plane_force, p->energy};
        for (size_t k = 0; k < sizeof v / sizeof v[0]; k++)
            if (!isfinite(v[k]))
                return false;
    }
    return true;
}

static int g_points = 1; /* --points */

static void run_one(int scenario, const recipe *rc, outcome *o)
{
    bc_design d = g_material[rc->material];
    d.cast.radius = rc->radius;
    bc_exp_rod_def def;
    bc_exp_rod_def_init(&def);
    def.design = &d;
    def.scenario = scenario;
    def.length = rc->length;
    def.section.h_f_target = rc->h_f;
    def.pressure_points = g_points;
    def.pressure_from = g_points > 1 ? 0 : rc->pressure;
    def.pressure_to = rc->pressure;
    if (scenario == BC_SCENARIO_LIFT)
        def.mass = rc->mass;
    bc_exp_rod_result *r = NULL;
    double t0 = now();
    o->status = bc_exp_rod_run(&def, NULL, &r);
    o->seconds = now() - t0;
    const char *msg = r && r->run.message[0] ? r->run.message : bc_last_error();
    snprintf(o->message, sizeof o->message, "%s", o->status == BC_OK ? "" : msg);
    if (r && r->run.physical_stop == 1 && finite_points(r) && r->run.count > 0 &&
        (o->status == BC_OK || o->status == BC_LIMIT_POINT))
        o->kind = OUT_STOP, snprintf(o->message, sizeof o->message, "%s", r->run.message);
    else if (o->status == BC_OK && r && finite_points(r) && r->unresolved > 0)
        o->kind = OUT_COARSE, snprintf(o->message, sizeof o->message, "%s", r->warning);
    else if (o->status == BC_OK && r && finite_points(r))
        o->kind = OUT_OK;
    else if (o->status == BC_OK)
        o->kind = OUT_FAIL, snprintf(o->message, sizeof o->message, "a non-finite result");
    else if (o->status == BC_ERR_INVALID || o->status == BC_ERR_INFEASIBLE)
        o->kind = OUT_REFUSED;
    else
        o->kind = OUT_FAIL;
    bc_exp_rod_destroy(r);
}

typedef struct pool {
    atomic_int next;
    int n, scenario;
    const recipe *rc;
    outcome *out;
} pool;

static void *worker(void *arg)
{
    pool *p = arg;
    for (int k; (k = atomic_fetch_add(&p->next, 1)) < p->n;)
        run_one(p->scenario, &p->rc[k], &p->out[k]);
    return NULL;
}

static void show(const recipe *rc, int k, const outcome *o)
{
    fprintf(stderr,
            "  recipe %d (%s, R %.3g mm, L %.3g mm, h_f %.3g um, P %.4g kPa, M %.3g g): "
            "%s: %.400s\n",
            k, k_materials[rc->material], rc->radius * 1e3, rc->length * 1e3, rc->h_f * 1e6,
            rc->pressure / 1e3, rc->mass * 1e3, bc_status_name(o->status), o->message);
}

static const char *const k_kinds[5] = {"ok", "stop", "refused", "failure", "coarse"};

/* One CSV line per recipe run (--each). */
static void print_each(int scenario, const recipe *rc, int k, const outcome *o)
{
    printf("recipe,%s,%d,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%s,%s,%.3f\n", bc_scenario_name(scenario),
           k, k_materials[rc->material], rc->radius * 1e3, rc->length * 1e3, rc->h_f * 1e6,
           rc->pressure / 1e3, rc->mass * 1e3, k_kinds[o->kind], bc_status_name(o->status),
           o->seconds);
}

int main(int argc, char **argv)
{
    const char *pos[3] = {NULL, NULL, NULL};
    int npos = 0, i0 = 0, i1 = -1, each = 0, bad = 0;
    for (int a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--each") == 0)
            each = 1;
        else if (strcmp(argv[a], "--points") == 0 && a + 1 < argc) {
            g_points = atoi(argv[++a]);
            if (g_points < 1 || g_points > 10000)
                bad = 1;
        } else if (strcmp(argv[a], "--slice") == 0 && a + 1 < argc) {
            char end = 0;
            if (sscanf(argv[++a], "%d:%d%c", &i0, &i1, &end) != 2)
                bad = 1;
        } else if (argv[a][0] != '-' && npos < 3)
            pos[npos++] = argv[a];
        else
            bad = 1;
    }
    int n = pos[0] ? atoi(pos[0]) : 1000;
    const char *only = pos[1];
    int threads = pos[2] ? atoi(pos[2]) : 1;
    if (i1 < 0)
        i1 = n;
    if (bad || n < 1 || n > 10000000 || threads < 1 || threads > 64 || i0 < 0 || i1 > n ||
        i0 >= i1) {
        fprintf(stderr, "usage: bench_robust [recipes 1..1e7] [scenario] [threads 1..64] "
                        "[--slice I0:I1, 0 <= I0 < I1 <= recipes] [--each] [--points 1..10000]\n");
        return 2;
    }
    for (int m = 0; m < 3; m++) {
        bc_design_init(&g_material[m]);
        if (bc_material_find(k_materials[m], &g_material[m].cast.material) != BC_OK) {
            fprintf(stderr, "material %s: %s\n", k_materials[m], bc_last_error());
            return 1;
        }
    }
    recipe *rc = malloc(sizeof *rc * (size_t)n);
    outcome *out = calloc((size_t)n, sizeof *out);
    if (!rc || !out) {
        fprintf(stderr, "out of memory\n");
        return 1;
    }
    printf("case,count,ok,stops,coarse,refused,failures,failure_rate,time_s\n");
    for (int sc = BC_SCENARIO_FREE; sc <= BC_SCENARIO_LIFT; sc++) {
        if (only && strcmp(only, "all") != 0 && strcmp(only, bc_scenario_name(sc)) != 0)
            continue;
        if (draw(rc, n, sc)) {
            fprintf(stderr, "out of memory\n");
            return 1;
        }
        pool p = {i0, i1, sc, rc, out};
        double t0 = now();
        pthread_t th[64];
        for (int t = 1; t < threads; t++)
            pthread_create(&th[t], NULL, worker, &p);
        worker(&p);
        for (int t = 1; t < threads; t++)
            pthread_join(th[t], NULL);
        double t = now() - t0;
        int count[5] = {0, 0, 0, 0, 0};
        for (int k = i0; k < i1; k++)
            count[out[k].kind]++;
        int tried = i1 - i0 - count[OUT_REFUSED];
        printf("robust_%s,%d,%d,%d,%d,%d,%d,%.4f,%.2f\n", bc_scenario_name(sc), i1 - i0,
               count[OUT_OK], count[OUT_STOP], count[OUT_COARSE], count[OUT_REFUSED],
               count[OUT_FAIL], tried > 0 ? (double)count[OUT_FAIL] / tried : 0.0, t);
        fflush(stdout);
        const char *what[5] = {NULL, "physical stops", "refused", "failures",
                               "converged, coils unresolved by the segments"};
        for (int kind = OUT_STOP; kind <= OUT_COARSE; kind++) {
            int shown = 0;
            for (int k = i0; k < i1 && shown < (kind == OUT_FAIL ? 5 : 2); k++)
                if (out[k].kind == kind) {
                    if (shown == 0)
                        fprintf(stderr, "%s %s:\n", bc_scenario_name(sc), what[kind]);
                    show(&rc[k], k, &out[k]);
                    shown++;
                }
        }
        if (each)
            printf("recipe,scenario,index,material,R_mm,L_mm,h_f_um,P_kPa,M_g,outcome,status,"
                   "time_s\n");
        for (int k = i0; each && k < i1; k++)
            print_each(sc, &rc[k], k, &out[k]);
        fflush(stdout);
    }
    free(rc);
    free(out);
    return 0;
}
