/* bench_experiment: the experiment layer (exp_rod.h) on threads.
 *   hang4: 4 contraction curves of the paper's muscle (Fig. 4d-e: VPS-16, R 1.6 mm, h_f
 *     0.17 mm, L 320 mm, 0 to 30 kPa in 31 points, quasi-static sweep with self-contact),
 *     one after another, then on 4 threads at once; their JSON compared bit for bit.
 *   sweep1000: 1000 blocking-force recipes (Fig. 3c), a seeded random draw of material
 *     (VPS-08, VPS-16, VPS-32), radius 1-4 mm, length 20-100 mm, h_f 100-300 um, at 15 kPa,
 *     on 1 thread, then on 2 (taking the next recipe as each is done); the forces compared, the
 *     failures (status != BC_OK) counted and the first few messages printed.
 *   models: the paper's muscle (hang4's, to 20 kPa: below every model's pressure maximum)
 *     driven by the scaling law, the energy model and the FEM (each tabulated once per
 *     section, kept for the process, and interpolated): the first rod of a section, then
 *     the rods of 8 other lengths of it, each model's time over the law's.
 * Prints CSV (case,threads,time_s,ratio,...), best of argv[1] repetitions (default 3), with
 * the spread (worst / best). No assertions: read the ratio; on a shared machine run it when
 * `uptime` is low. argv[2], if given, runs only the cases whose name contains it. */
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

/* The process's CPU time [s], all threads: against the wall time it says how many cores
 * the threads had, and against the serial run's whether the threads cost extra work
 * (contention) or only waited for a core (a loaded machine). */
static double cpu(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* ---- hang4 ------------------------------------------------------------------------------- */

static bc_design g_vps16;

typedef struct hang_job {
    int status;
    char *json; /* the result's JSON with its wall time cut off (stats.seconds) */
} hang_job;

/* The JSON up to its wall time: everything before "seconds" and after its number. */
static char *without_seconds(char *t)
{
    if (!t)
        return NULL;
    char *k = strstr(t, "\"seconds\"");
    if (k) {
        char *e = k + 9;
        while (*e && *e != ',' && *e != '}')
            e++;
        memmove(k, e, strlen(e) + 1);
    }
    return t;
}

static void *hang_one(void *arg)
{
    hang_job *j = arg;
    bc_exp_rod_def d;
    bc_exp_rod_def_init(&d);
    d.design = &g_vps16;
    d.scenario = BC_SCENARIO_HANG;
    d.section.h_f_target = 0.17e-3;
    d.length = 0.32;
    d.pressure_points = 31;
    d.pressure_from = 0;
    d.pressure_to = 30e3;
    bc_exp_rod_result *r = NULL;
    j->status = bc_exp_rod_run(&d, NULL, &r);
    j->json = r ? without_seconds(bc_exp_rod_json(r)) : NULL;
    bc_exp_rod_destroy(r);
    return NULL;
}

static void free_jobs(hang_job *j, int n)
{
    for (int k = 0; k < n; k++) {
        bc_io_free(j[k].json);
        j[k].json = NULL;
    }
}

static void bench_hang4(int reps)
{
    double best_serial = INFINITY, worst_serial = 0, best_par = INFINITY, worst_par = 0;
    double cpu_serial = 0, cpu_par = 0;
    int differ = 0, failed = 0;
    for (int rep = 0; rep < reps; rep++) {
        hang_job s[4], p[4];
        memset(s, 0, sizeof s);
        memset(p, 0, sizeof p);
        double t0 = now(), c0 = cpu();
        for (int k = 0; k < 4; k++)
            hang_one(&s[k]);
        double t1 = now(), c1 = cpu();
        pthread_t th[4];
        for (int k = 0; k < 4; k++)
            pthread_create(&th[k], NULL, hang_one, &p[k]);
        for (int k = 0; k < 4; k++)
            pthread_join(th[k], NULL);
        double t2 = now(), c2 = cpu();
        if (t1 - t0 < best_serial)
            cpu_serial = c1 - c0;
        if (t2 - t1 < best_par)
            cpu_par = c2 - c1;
        best_serial = fmin(best_serial, t1 - t0);
        worst_serial = fmax(worst_serial, t1 - t0);
        best_par = fmin(best_par, t2 - t1);
        worst_par = fmax(worst_par, t2 - t1);
        for (int k = 0; k < 4; k++) {
            failed += s[k].status != BC_OK || p[k].status != BC_OK;
            differ += !s[k].json || !p[k].json || strcmp(s[k].json, s[0].json) != 0 ||
                      strcmp(p[k].json, s[0].json) != 0;
        }
        free_jobs(s, 4);
        free_jobs(p, 4);
    }
    printf("hang4,1,%.4f,1.000,spread %.2f,,\n", best_serial, worst_serial / best_serial);
    printf("hang4,4,%.4f,%.3f,spread %.2f,failed %d,differ %d\n", best_par, best_serial / best_par,
           worst_par / best_par, failed, differ);
    printf("# hang4: CPU %.3f s in a row, %.3f s on 4 threads (x%.3f); cores busy on the "
           "threads: %.2f\n",
           cpu_serial, cpu_par, cpu_par / cpu_serial, cpu_par / best_par);
}

/* ---- sweep1000 --------------------------------------------------------------------------- */

#define RECIPES 1000

typedef struct recipe {
    int material;
    double radius, length, h_f;
} recipe;

static recipe g_recipe[RECIPES];
static bc_design g_material[3];
static const char *const k_materials[3] = {"VPS-08", "VPS-16", "VPS-32"};

typedef struct sweep_out {
    int status;
    double force;
    double seconds; /* wall time of the recipe */
    char message[1024];
} sweep_out;

/* A fixed draw: the C library's generator would differ between systems, so a 64-bit LCG. */
static double uniform(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

static void draw_recipes(void)
{
    unsigned long long seed = 20211111ULL;
    for (int k = 0; k < RECIPES; k++) {
        g_recipe[k].material = (int)(3 * uniform(&seed)) % 3;
        g_recipe[k].radius = 1e-3 + 3e-3 * uniform(&seed);
        g_recipe[k].length = 20e-3 + 80e-3 * uniform(&seed);
        g_recipe[k].h_f = 100e-6 + 200e-6 * uniform(&seed);
    }
}

static void block_one(int k, sweep_out *o)
{
    const recipe *rc = &g_recipe[k];
    bc_design d = g_material[rc->material];
    d.cast.radius = rc->radius;
    bc_exp_rod_def def;
    bc_exp_rod_def_init(&def);
    def.design = &d;
    def.scenario = BC_SCENARIO_BLOCK;
    def.length = rc->length;
    def.section.h_f_target = rc->h_f;
    def.pressure_points = 1;
    def.pressure_from = def.pressure_to = 15e3;
    bc_exp_rod_result *r = NULL;
    double t0 = now();
    o->status = bc_exp_rod_run(&def, NULL, &r);
    o->seconds = now() - t0;
    o->force = r && r->run.count > 0 ? r->run.point[r->run.count - 1].plane_force : NAN;
    snprintf(o->message, sizeof o->message, "%s",
             o->status == BC_OK       ? ""
             : r && r->run.message[0] ? r->run.message
                                      : bc_last_error());
    bc_exp_rod_destroy(r);
}

/* The recipes are handed out one at a time (a shared counter), as a pool of workers takes
 * them: the failing recipes, several times slower than the others, balance out. */
typedef struct sweep_part {
    atomic_int *next;
    sweep_out *out;
    double busy; /* the thread's time in recipes */
} sweep_part;

static void *sweep_part_run(void *arg)
{
    sweep_part *p = arg;
    for (int k; (k = atomic_fetch_add(p->next, 1)) < RECIPES;) {
        block_one(k, &p->out[k]);
        p->busy += p->out[k].seconds;
    }
    return NULL;
}

static double g_busy_spread; /* the busiest thread's time over the least busy's */

static double sweep(int threads, sweep_out *out)
{
    double t0 = now();
    pthread_t th[8];
    sweep_part part[8];
    atomic_int next = 0;
    for (int t = 0; t < threads; t++) {
        part[t] = (sweep_part){&next, out, 0};
        if (threads == 1)
            sweep_part_run(&part[t]);
        else
            pthread_create(&th[t], NULL, sweep_part_run, &part[t]);
    }
    if (threads > 1)
        for (int t = 0; t < threads; t++)
            pthread_join(th[t], NULL);
    double lo = INFINITY, hi = 0;
    for (int t = 0; t < threads; t++) {
        lo = fmin(lo, part[t].busy);
        hi = fmax(hi, part[t].busy);
    }
    g_busy_spread = hi / lo;
    return now() - t0;
}

static void bench_sweep(int reps)
{
    for (int m = 0; m < 3; m++) {
        bc_design_init(&g_material[m]);
        if (bc_material_find(k_materials[m], &g_material[m].cast.material) != BC_OK)
            fprintf(stderr, "material %s: %s\n", k_materials[m], bc_last_error());
    }
    draw_recipes();
    static sweep_out one[RECIPES], two[RECIPES];
    double b1 = INFINITY, w1 = 0, b2 = INFINITY, w2 = 0, cpu1 = 0, cpu2 = 0;
    for (int rep = 0; rep < reps; rep++) {
        double c0 = cpu(), t1 = sweep(1, one), c1 = cpu(), t2 = sweep(2, two), c2 = cpu();
        if (t1 < b1)
            cpu1 = c1 - c0;
        if (t2 < b2)
            cpu2 = c2 - c1;
        b1 = fmin(b1, t1);
        w1 = fmax(w1, t1);
        b2 = fmin(b2, t2);
        w2 = fmax(w2, t2);
    }
    int failed = 0, differ = 0;
    double t_failed = 0, t_all = 0;
    for (int k = 0; k < RECIPES; k++) {
        failed += one[k].status != BC_OK;
        t_all += one[k].seconds;
        t_failed += one[k].status != BC_OK ? one[k].seconds : 0;
        differ += one[k].status != two[k].status ||
                  (isfinite(one[k].force) && one[k].force != two[k].force);
    }
    printf("sweep1000,1,%.4f,1.000,spread %.2f,failed %d,\n", b1, w1 / b1, failed);
    printf("sweep1000,2,%.4f,%.3f,spread %.2f,failed %d,differ %d\n", b2, b1 / b2, w2 / b2, failed,
           differ);
    printf("# sweep1000: CPU %.2f s on 1 thread, %.2f s on 2 (x%.3f); cores busy on 2 threads: "
           "%.2f\n",
           cpu1, cpu2, cpu2 / cpu1, cpu2 / b2);
    printf("# sweep1000: the failed recipes take %.0f%% of the serial time; the 2 threads' busy "
           "times differ by a factor %.3f (last run)\n",
           100 * t_failed / t_all, g_busy_spread);
    int shown = 0;
    for (int k = 0; k < RECIPES && shown < 5; k++)
        if (one[k].status != BC_OK) {
            const recipe *rc = &g_recipe[k];
            fprintf(stderr, "recipe %d (%s, R %.3g mm, L %.3g mm, h_f %.3g um): %s: %s\n", k,
                    k_materials[rc->material], rc->radius * 1e3, rc->length * 1e3, rc->h_f * 1e6,
                    bc_status_name(one[k].status), one[k].message);
            shown++;
        }
}

/* ---- models: the rod driven by each inflation model ------------------------------------ */

/* The paper's muscle (Fig. 4d) of length L with kappa_n(P) from the scaling law, the energy
 * model and the FEM: the models' curves are tabulated once per section (16 FEM pressures
 * and the 31 asked, 241 of the energy model's) and kept for the process
 * (bc_rod_curvature_cache_set), so that a rod driven by the FEM costs, once its section's
 * curve is known, what one driven by the law costs. */
static double models_one(unsigned model, double length, int *failed)
{
    bc_exp_rod_def d;
    bc_exp_rod_def_init(&d);
    d.design = &g_vps16;
    d.scenario = BC_SCENARIO_HANG;
    d.model = model;
    d.section.h_f_target = 0.17e-3;
    d.length = length;
    d.pressure_points = 31;
    d.pressure_from = 0;
    d.pressure_to = 20e3; /* below every model's pressure maximum: the same 31 points */
    bc_exp_rod_result *r = NULL;
    double t0 = now();
    int s = bc_exp_rod_run(&d, NULL, &r);
    double t = now() - t0;
    *failed += s != BC_OK || !r || r->run.n != 31;
    bc_exp_rod_destroy(r);
    return t;
}

/* Per model: the first rod of a section (its curve computed: "_first"), then a sweep of 8
 * lengths (0.24 to 0.40 m) of the same section in the same process, per rod ("_sweep"). */
static void bench_models(int reps)
{
    static const unsigned models[3] = {BC_BEND_SCALING, BC_BEND_ENERGY, BC_BEND_FEM};
    static const char *const names[3] = {"rod_scaling", "rod_energy", "rod_fem"};
    double first[3], sweep[3], worst[3];
    int failed[3] = {0, 0, 0};
    unsigned long hits = 0, misses = 0;
    for (int m = 0; m < 3; m++) {
        first[m] = sweep[m] = INFINITY;
        worst[m] = 0;
        for (int rep = 0; rep < reps; rep++) {
            bc_rod_curvature_cache_set(32); /* emptied: the section's curve is new */
            double t = models_one(models[m], 0.32, &failed[m]);
            first[m] = fmin(first[m], t);
            double sum = 0;
            for (int i = 0; i < 8; i++)
                sum += models_one(models[m], 0.24 + 0.02 * i, &failed[m]);
            sweep[m] = fmin(sweep[m], sum / 8);
            worst[m] = fmax(worst[m], sum / 8);
            if (models[m] == BC_BEND_FEM)
                bc_rod_curvature_cache_stats(&hits, &misses);
        }
    }
    for (int m = 0; m < 3; m++) {
        printf("%s_first,1,%.4f,%.3f,%.3f,%d,0\n", names[m], first[m], first[m] / first[0], 1.0,
               failed[m]);
        printf("%s_sweep,1,%.4f,%.3f,%.3f,%d,0\n", names[m], sweep[m], sweep[m] / sweep[0],
               worst[m] / sweep[m], failed[m]);
    }
    printf("# models: the FEM's curve computed %lu time(s) for the %d rods of its last repetition "
           "(%lu found kept)\n",
           misses, 9, hits);
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 3;
    const char *only = argc > 2 ? argv[2] : NULL;
    if (reps < 1)
        reps = 1;
    if (bc_design_parse("{\"material\": \"VPS-16\", \"cast\": {\"radius\": \"1.6mm\"}}", "VPS-16",
                        &g_vps16) != BC_OK) {
        fprintf(stderr, "design: %s\n", bc_last_error());
        return 1;
    }
    printf("case,threads,time_s,ratio,spread,failed,differ\n");
    if (!only || strstr("hang4", only))
        bench_hang4(reps);
    if (!only || strstr("sweep1000", only))
        bench_sweep(reps);
    if (!only || strstr("models", only))
        bench_models(reps);
    return 0;
}
