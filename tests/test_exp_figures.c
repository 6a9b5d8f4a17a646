/* The paper's figures as an experiment (exp_figures.h), run through the library as
 * `bubblecast figures` runs it (Jones et al., Nature 599, 229, 2021):
 *   - the checks against the closed forms and published values tests/cli_figures.sh checks:
 *     Eq. 1 at Ca = 3 and its saturation 1/beta; Eq. 2's h_f ~ sqrt(R) (2c) and its
 *     waiting-time law (tau_c / (tau_c - tau_w))^((n + 1)/2) (2d), the band about it; the
 *     scaling law one line of slope 3.72 through 0.52 (3b); the elastica's blocking force at
 *     the propped elastica by shooting (3d); the hanging muscles' collapse in the law's group (4e); the
 *     pull's force from zero (4f);
 *   - a figure's table (CSV): its header and a row per point of its tabled series;
 *   - a selection gives only its figures, in order; bad selections leave no result;
 *   - the observer hears a step per figure of the selection (4d and 4e as one step of two);
 *     stopping after 2 gives BC_CANCELLED with the 2 figures done;
 *   - two threads running the experiment at once give the JSON of a serial run, bit for bit
 *     (the Monte Carlo band draws from a generator of each run's own, seeded the same);
 *   - every allocation of a run (2b, 2c, 2d) and of its JSON refused in turn: BC_ERR_NOMEM, or
 *     a result whose JSON is NULL, says the failed figure is out of memory, or is the very
 *     text; never a leak. */
#define _POSIX_C_SOURCE 200809L

#include "bubblecast/exp_figures.h"
#include "bubblecast/io.h"
#include "failing_alloc.h"
#include "test.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static bc_exp_figures_result *g_all;
static char *g_all_json;

static double check_of(const bc_figure *g, const char *key)
{
    for (int k = 0; g && k < g->check_count; k++)
        if (strcmp(g->check[k].key, key) == 0)
            return g->check[k].number;
    return NAN;
}

static double entry_of(const bc_figure *g, int i, const char *key)
{
    if (!g || i >= g->entry_count)
        return NAN;
    for (int k = 0; k < g->entry[i].count; k++)
        if (strcmp(g->entry[i].value[k].key, key) == 0)
            return g->entry[i].value[k].number;
    return NAN;
}

static const bc_figure_series *series_of(const bc_figure *g, const char *name)
{
    for (int k = 0; g && k < g->series_count; k++)
        if (strcmp(g->series[k].name, name) == 0)
            return &g->series[k];
    return NULL;
}

typedef struct steps {
    int count, done[16], total, stop_after;
    int bad_event;
} steps;

static int on_step(const bc_event *e, void *user)
{
    steps *s = user;
    if (strcmp(e->stage, "figures") != 0 || e->kind != BC_EVENT_STEP)
        s->bad_event++;
    if (s->count < 16)
        s->done[s->count] = e->done;
    s->count++;
    s->total = e->total;
    return s->stop_after > 0 && e->done >= s->stop_after;
}

static void test_all(void)
{
    bc_exp_figures_def def;
    bc_exp_figures_def_init(&def);
    CHECK(def.figures == BC_FIGURES_ALL);
    steps st = {0};
    bc_observer obs = {on_step, &st};
    CHECK_OK(bc_exp_figures_run(&def, &obs, &g_all));
    if (!g_all)
        return;
    /* every figure, each ok; a step per figure, 4d and 4e together */
    const char *names[] = {"2b", "2c", "2d", "2d_sample", "3b", "3d", "4d", "4e", "4f"};
    CHECK(g_all->count == 9);
    for (int k = 0; k < 9 && k < g_all->count; k++) {
        CHECK(strcmp(g_all->figure[k].name, names[k]) == 0);
        CHECK(g_all->figure[k].status == BC_OK);
    }
    const int expected[7] = {1, 2, 3, 4, 5, 7, 8};
    CHECK(st.count == 7 && st.total == 8 && st.bad_event == 0);
    for (int k = 0; k < 7 && k < st.count; k++)
        CHECK(st.done[k] == expected[k]);
    CHECK(g_all->done == 8 && g_all->total == 8);

    /* 2b: Eq. 1, h_i/R = 1.34 Ca^(2/3) / (1 + 2.65 * 1.34 Ca^(2/3)) at Ca = 3 */
    const bc_figure *b = bc_exp_figures_get(g_all, "2b");
    double t = 1.34 * pow(3, 2.0 / 3.0);
    CHECK_REL(check_of(b, "h_i_over_R_at_ca_3"), t / (1 + 2.65 * t), 1e-12);
    CHECK_ABS(check_of(b, "h_i_over_R_at_ca_3"), 0.3324, 5e-5);
    CHECK_REL(check_of(b, "saturation"), 1 / 2.65, 1e-15);
    /* Eq. 1's table has three digits: 0.0129 at Ca = 1e-3 is off by 0.3 % */
    CHECK(check_of(b, "largest_relative_difference_from_table") < 5e-3);

    /* 2c: h_f ~ sqrt(R) by Eq. 2; psi* within 2.5 deg of the meniscus's shooting */
    const bc_figure *c = bc_exp_figures_get(g_all, "2c");
    CHECK_REL(check_of(c, "h_f_eq2_ratio_3.2mm_over_1.6mm"), sqrt(2), 1e-12);
    CHECK(c && c->entry_count == 3);
    for (int i = 0; c && i < c->entry_count; i++) {
        CHECK_ABS(entry_of(c, i, "contact_psi_deg"), entry_of(c, i, "contact_psi_deg_shooting"),
                  2.5);
        CHECK(entry_of(c, i, "h_f") < entry_of(c, i, "h_f_eq2"));
    }

    /* 2d: Eq. 2's law in the waiting time; the band holds both curves at 300 s */
    const bc_figure *d = bc_exp_figures_get(g_all, "2d");
    CHECK_REL(check_of(d, "ratio_300s_over_0s"), check_of(d, "ratio_predicted"), 1e-12);
    CHECK(check_of(d, "band_at_300s_low") < check_of(d, "h_f_memory_at_300s"));
    CHECK(check_of(d, "h_f_memory_at_300s") < check_of(d, "h_f_eq2_at_300s"));
    CHECK(check_of(d, "h_f_eq2_at_300s") < check_of(d, "band_at_300s_high"));
    CHECK(d && d->band_count == 1 && d->band[0].n == 41);
    CHECK(d && d->extra_key && strcmp(d->extra_key, "scatter") == 0);
    const bc_figure *ds = bc_exp_figures_get(g_all, "2d_sample");
    CHECK(check_of(ds, "deposit_time_at_1m") < 300);
    CHECK(check_of(ds, "variation_along_the_sample") < 0.01);
    const bc_figure_series *uni = series_of(ds, "eq2");
    CHECK(uni && uni->n == 51 && uni->y[50] == check_of(d, "h_f_eq2_at_300s"));

    /* 3b: the law's series kappa R^2/h_f = 0.52 p^3.72 for every h_f */
    const bc_figure *l = bc_exp_figures_get(g_all, "3b");
    const char *law[3] = {"scaling_130um", "scaling_165um", "scaling_273um"};
    for (int k = 0; k < 3; k++) {
        const bc_figure_series *s = series_of(l, law[k]);
        CHECK(s && s->table && !s->plot && s->z);
        for (int i = 0; s && i < s->n; i++)
            if (s->x[i] > 0)
                CHECK_REL(s->y[i], 0.52 * pow(s->x[i], 3.72), 1e-9);
    }
    CHECK(l && l->entry_count == 6);

    /* 3d: the elastica at the shooting's values (3 decimals and N = 100) */
    const bc_figure *e = bc_exp_figures_get(g_all, "3d");
    CHECK(check_of(e, "largest_difference_from_shooting") < 2e-3);
    CHECK_REL(check_of(e, "linear_at_3.65"), 1.5 * 3.65, 1e-12);

    /* 4d, 4e: thicker membranes half-contract later; one curve in the law's group */
    const bc_figure *m = bc_exp_figures_get(g_all, "4d");
    CHECK(entry_of(m, 0, "half_contraction_pressure_kPa") <
          entry_of(m, 1, "half_contraction_pressure_kPa"));
    CHECK(entry_of(m, 1, "half_contraction_pressure_kPa") <
          entry_of(m, 2, "half_contraction_pressure_kPa"));
    const bc_figure *ee = bc_exp_figures_get(g_all, "4e");
    CHECK(check_of(ee, "spread_in_the_law_group") < 0.05);
    CHECK(check_of(ee, "spread_in_the_law_group") < check_of(ee, "spread_in_PR_over_Gh_f") / 3);

    /* 4f: the force from zero, stiffer at higher pressure */
    const bc_figure *f = bc_exp_figures_get(g_all, "4f");
    const bc_figure_series *p20 = series_of(f, "P_20kPa");
    CHECK(p20 && p20->n > 2 && p20->x[0] == 0 && fabs(p20->y[0]) < 1e-6);
    CHECK(entry_of(f, 0, "initial_stiffness_N_per_m") <
          entry_of(f, 1, "initial_stiffness_N_per_m"));
    CHECK(entry_of(f, 1, "initial_stiffness_N_per_m") <
          entry_of(f, 2, "initial_stiffness_N_per_m"));

    g_all_json = bc_exp_figures_json(g_all);
    CHECK(g_all_json && strstr(g_all_json, "\"figure\":\t\"2d_sample\""));
}

/* Figure 2b's table: the header, then 121 + 81 + 121 + 6 rows of its four series. */
static void test_csv(void)
{
    if (!g_all)
        return;
    FILE *f = tmpfile();
    if (!f)
        return;
    CHECK_OK(bc_exp_figures_csv(g_all, 0, f));
    rewind(f);
    char line[256];
    int rows = 0, eq1 = 0;
    CHECK(fgets(line, sizeof line, f) && strcmp(line, "series,ca,h_i_over_R\n") == 0);
    while (fgets(line, sizeof line, f)) {
        rows++;
        eq1 += strncmp(line, "eq1,", 4) == 0;
    }
    fclose(f);
    CHECK(rows == 121 + 81 + 121 + 6 && eq1 == 121);
    CHECK_STATUS(bc_exp_figures_csv(g_all, 9, stdout), BC_ERR_INVALID);
}

static void test_selection(void)
{
    bc_exp_figures_def def;
    bc_exp_figures_def_init(&def);
    def.figures = (1u << BC_FIGURES_2D) | (1u << BC_FIGURES_4F) | (1u << BC_FIGURES_2B);
    bc_exp_figures_result *r = NULL;
    CHECK_OK(bc_exp_figures_run(&def, NULL, &r));
    CHECK(r && r->count == 4 && r->total == 3 && r->done == 3);
    const char *names[] = {"2b", "2d", "2d_sample", "4f"};
    for (int k = 0; r && k < 4 && k < r->count; k++)
        CHECK(strcmp(r->figure[k].name, names[k]) == 0);
    CHECK(bc_exp_figures_get(r, "3d") == NULL && bc_exp_figures_get(r, "4f") != NULL);
    /* the same figures, the same bits as in the whole run */
    const bc_figure *a = bc_exp_figures_get(r, "2d"), *b = bc_exp_figures_get(g_all, "2d");
    CHECK(a && b && a->band[0].n == b->band[0].n &&
          memcmp(a->band[0].lo, b->band[0].lo, sizeof(double) * (size_t)a->band[0].n) == 0);
    bc_exp_figures_destroy(r);

    CHECK(bc_figures_find("4e") == BC_FIGURES_4E && bc_figures_find("5a") == -1);
    CHECK(strcmp(bc_figures_id(BC_FIGURES_3B), "3b") == 0);
    static bc_exp_figures_result stale;
    r = &stale; /* must be reset to NULL */
    def.figures = 0;
    CHECK_STATUS(bc_exp_figures_run(&def, NULL, &r), BC_ERR_INVALID);
    CHECK(r == NULL);
    CHECK_MESSAGE("figures = 0x0");
    def.figures = 0x200;
    CHECK_STATUS(bc_exp_figures_run(&def, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("figures = 0x200");
    CHECK_STATUS(bc_exp_figures_run(NULL, NULL, &r), BC_ERR_INVALID);
    CHECK_STATUS(bc_exp_figures_run(&def, NULL, NULL), BC_ERR_INVALID);
    bc_exp_figures_destroy(NULL);
}

static void test_stop(void)
{
    bc_exp_figures_def def;
    bc_exp_figures_def_init(&def);
    steps st = {0};
    st.stop_after = 2;
    bc_observer obs = {on_step, &st};
    bc_exp_figures_result *r = NULL;
    CHECK_STATUS(bc_exp_figures_run(&def, &obs, &r), BC_CANCELLED);
    CHECK(st.count == 2);
    CHECK(r && r->status == BC_CANCELLED && r->done == 2 && r->count == 2);
    CHECK(r && strcmp(r->figure[0].name, "2b") == 0 && strcmp(r->figure[1].name, "2c") == 0);
    CHECK(r && strstr(r->message, "after 2 of 8"));
    bc_exp_figures_destroy(r);
}

static void *run_job(void *arg)
{
    char **json = arg;
    bc_exp_figures_def def;
    bc_exp_figures_def_init(&def);
    bc_exp_figures_result *r = NULL;
    if (bc_exp_figures_run(&def, NULL, &r) == BC_OK)
        *json = bc_exp_figures_json(r);
    bc_exp_figures_destroy(r);
    return NULL;
}

static void test_threads(void)
{
    char *json[2] = {NULL, NULL};
    pthread_t th[2];
    int started[2];
    for (int t = 0; t < 2; t++)
        started[t] = pthread_create(&th[t], NULL, run_job, &json[t]) == 0;
    for (int t = 0; t < 2; t++) {
        CHECK(started[t]);
        if (started[t])
            pthread_join(th[t], NULL);
    }
    for (int t = 0; t < 2; t++) {
        CHECK(json[t] && g_all_json && strcmp(json[t], g_all_json) == 0);
        bc_io_free(json[t]);
    }
}

static void test_out_of_memory(void)
{
    bc_exp_figures_def def;
    bc_exp_figures_def_init(&def);
    def.figures = (1u << BC_FIGURES_2B) | (1u << BC_FIGURES_2C) | (1u << BC_FIGURES_2D);
    bc_exp_figures_result *r = NULL;
    CHECK_OK(bc_exp_figures_run(&def, NULL, &r));
    char *want = r ? bc_exp_figures_json(r) : NULL;
    bc_exp_figures_destroy(r);
    if (!want)
        return;
    size_t before = bc_bytes_in_use();
    bc_set_allocator(failing_alloc, failing_free, NULL);
    arm(0, 0);
    r = NULL;
    bc_exp_figures_run(&def, NULL, &r);
    char *j = bc_exp_figures_json(r);
    long total = atomic_load(&g_calls);
    bc_io_free(j);
    bc_exp_figures_destroy(r);
    int bad = 0, nomem = 0, whole = 0;
    for (int from_on = 0; from_on < 2; from_on++)
        for (long k = 1; k <= total; k++) {
            arm(k, from_on);
            r = NULL;
            int s = bc_exp_figures_run(&def, NULL, &r);
            j = r ? bc_exp_figures_json(r) : NULL;
            if (s == BC_OK && j && strcmp(j, want) == 0)
                whole++;
            else if ((s == BC_ERR_NOMEM && !r) || (r && !j) ||
                     (s == BC_ERR_NOMEM && r && r->status == BC_ERR_NOMEM && j &&
                      strstr(j, "\"message\":\t\"out of memory\"")))
                nomem++;
            else
                bad++;
            bc_io_free(j);
            bc_exp_figures_destroy(r);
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
}

int main(void)
{
    RUN(test_all);
    RUN(test_csv);
    RUN(test_selection);
    RUN(test_stop);
    RUN(test_threads);
    RUN(test_out_of_memory);
    bc_io_free(g_all_json);
    bc_exp_figures_destroy(g_all);
    return test_summary();
}
