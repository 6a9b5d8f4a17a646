/* Every allocation failure ends cleanly (the way SQLite and Lua test themselves): a test
 * allocator, installed with bc_set_allocator, fails the k-th allocation for every k from 1
 * to the N a flow makes, once alone ("fail one") and then with every later one ("fail from
 * k on", memory exhausted). cJSON allocates through the library's allocator (src/io/json_alloc.c), so that JSON
 * building fails too. Each run must end with BC_ERR_NOMEM and a message saying "out of
 * memory", or succeed with the very result of the run without failures (an allocation it
 * could do without); the library's bytes in use must come back to where they were (no
 * leak), and no result may be NaN. Under AddressSanitizer (-DBC_SANITIZE=ON) LeakSanitizer
 * also sees the third-party memory (GSL, SuiteSparse) of the error paths.
 *
 * The flows, small enough for every k: a cast (bc_cast_run, 33 profile points, 64 bath
 * steps), a bend by the cross-section FEM (6 x 1 elements, to 10 kPa), a rod hanging under
 * its weight with self-contact and then inflated (12 segments), and the inverse design of
 * two fingers with its Monte Carlo (200 samples, 1 thread, then 2), and the design of a finger
 * through the FEM (its waiting time a root, each trial a cast and an inflation). N: 263, 31,
 * 53, 5 and 1800 allocations; every k of each, but for the FEM design every k up to 100 and
 * about 100 more at a fixed stride, unless BC_ALLOC_FAIL_EVERY=1 (BC_ALLOC_FAIL_ONLY=name:
 * one flow; BC_ALLOC_TRACE=k: the call stack of the k-th refusal). */
#include "bubblecast/bubblecast.h"
#include "core/core.h"
#include "test.h"

#include <cjson/cJSON.h>
#include <omp.h>
#include <stdatomic.h>
#include <string.h>

/* ---- the failing allocator: failing_alloc.h ---- */
#include "failing_alloc.h"

/* ---- the flows: each fills a summary of its result (compared with the run without
 * failures) and returns the library's status ---------------------------------------------- */

#define SUMMARY_MAX 64

typedef struct summary {
    int n;
    double v[SUMMARY_MAX];
} summary;

static void put(summary *s, double v)
{
    if (s->n < SUMMARY_MAX)
        s->v[s->n++] = v;
}

static bc_cast_def small_cast(void)
{
    bc_cast_def d = bc_cast_def_default();
    bc_material_find("VPS-32", &d.material);
    d.radius = 2.4e-3;
    d.ca = 3;
    d.wait_time = 300;
    d.profile_points = 33;
    d.bath.steps = 64;
    return d;
}

/* A design file's text parsed, its cast run, written back as JSON and drawn. */
static const char k_design[] =
    "{\"material\": \"VPS-32\", // the paper's reference actuator, coarse\n"
    " \"cast\": {\"radius\": \"2.4mm\", \"ca\": 3, \"wait\": \"300s\", \"profile_points\": 33,"
    " \"bath_steps\": 64},\n"
    " \"goal\": {\"fingers\": [{\"length\": \"12mm\", \"angle\": \"90deg\", \"pressure\": "
    "\"35kPa\"},"
    " {\"length\": \"12mm\", \"angle\": \"90deg\", \"pressure\": \"45kPa\"}],"
    " \"uncertainty\": {\"mu0\": 0.1, \"samples\": 50, \"seed\": 3}}}";
static char g_svg[256];

static int flow_cast(summary *out)
{
    static bc_design d;
    static bc_cast_result r;
    int s = bc_design_parse(k_design, "coarse.json", &d);
    if (s != BC_OK)
        return s;
    if ((s = bc_cast_run(&d.cast, &r)) != BC_OK)
        return s;
    char *json = bc_design_to_json(&d);
    if (!json)
        return BC_ERR_NOMEM;
    put(out, (double)strlen(json));
    bc_io_free(json);
    remove(g_svg);
    if ((s = bc_plot_section(&r, 120, g_svg)) != BC_OK) {
        FILE *f = fopen(g_svg, "rb");
        if (f) { /* a failed drawing leaves no file behind */
            fclose(f);
            return bc_error(BC_ERR_IO, "%s left behind by a failed drawing", g_svg);
        }
        return s;
    }
    put(out, r.h_i);
    put(out, r.h_f);
    put(out, r.bath.void_area);
    for (int i = 0; i < r.n; i += 4)
        put(out, r.h[i]);
    return BC_OK;
}

static int flow_fem(summary *out)
{
    static bc_cast_result r;
    static bc_profile p;
    bc_cast_def d = small_cast();
    int s = bc_cast_run(&d, &r);
    if (s != BC_OK)
        return s;
    if ((s = bc_cast_profile(&r, 33, &p)) != BC_OK)
        return s;
    bc_fem_def fd = bc_fem_def_default();
    fd.shear_modulus = d.material.shear_modulus;
    fd.elements_around = 6;
    fd.elements_through = 1;
    bc_fem *fem = NULL;
    if ((s = bc_fem_create(&fd, &p, &fem)) != BC_OK)
        return s;
    bc_fem_point pts[4];
    int count = 0;
    bc_fem_stats st;
    s = bc_fem_sweep(fem, 1e4, 4, pts, &count, &st);
    if (s == BC_OK || s == BC_LIMIT_POINT) {
        bc_fem_point pt;
        s = bc_fem_solve(fem, 5e3, &pt, NULL);
        if (s == BC_OK || s == BC_LIMIT_POINT) {
            s = BC_OK;
            for (int i = 0; i < count; i++) {
                put(out, pts[i].kappa);
                put(out, pts[i].stretch_axial);
                put(out, pts[i].volume_per_length);
            }
            put(out, pt.kappa);
        }
    }
    bc_fem_destroy(fem);
    return s;
}

static int flow_rod(summary *out)
{
    bc_rod_def d = bc_rod_def_default();
    d.length = 0.06;
    d.segments = 12;
    d.bending_stiffness = 4.4e-4;
    d.weight_per_length = 0.5;
    d.gravity[0] = 0, d.gravity[1] = -1, d.gravity[2] = 0;
    d.tangent[0] = 0, d.tangent[1] = -1, d.tangent[2] = 0;
    d.normal[0] = 1, d.normal[1] = 0, d.normal[2] = 0;
    d.self_contact = 1;
    d.tube_radius = 1.6e-3;
    d.start = BC_ROD_CLAMPED;
    d.end = BC_ROD_FREE;
    bc_rod *rod = NULL;
    int s = bc_rod_create(&d, &rod);
    if (s != BC_OK)
        return s;
    bc_rod_point pt;
    s = bc_rod_solve(rod, 0, &pt, NULL);
    if (s == BC_OK) {
        put(out, pt.tip[0]);
        put(out, pt.tip[1]);
        double values[3] = {20, 60, 120};
        bc_rod_point pts[8];
        int count = 0;
        s = bc_rod_sweep(rod, values, 3, 8, pts, &count, NULL);
        for (int i = 0; s == BC_OK && i < count; i++) {
            put(out, pts[i].tip[0]);
            put(out, pts[i].tip[1]);
            put(out, pts[i].tip_angle);
            put(out, pts[i].self_contacts);
        }
    }
    bc_rod_destroy(rod);
    return s;
}

static int g_threads = 1;

static int flow_design(summary *out)
{
    bc_cast_def base = bc_cast_def_default();
    bc_material_find("VPS-32", &base.material);
    base.radius = 1.6e-3;
    base.ca = 3;
    base.inject_time = 60;
    bc_scaling_law law = bc_scaling_law_default();
    bc_program_finger f[2] = {{0.012, BC_PI / 2, 3.5e4}, {0.012, BC_PI / 2, 4.5e4}};
    static bc_program_fingers_result res;
    int s = bc_program_fingers(&base, &law, f, 2, &res);
    if (s != BC_OK)
        return s;
    if (!res.feasible)
        return bc_error(BC_ERR_INFEASIBLE, "the test's design is not feasible: %s", res.message);
    bc_program_scatter sc = bc_program_scatter_default();
    static bc_program_mc_result mc;
    s = bc_program_fingers_mc(&base, &law, f, &res, &sc, 200, 7, g_threads, &mc, NULL, NULL);
    if (s != BC_OK)
        return s;
    for (int k = 0; k < 2; k++) {
        put(out, res.finger[k].h_f);
        put(out, res.finger[k].wait_time);
        put(out, mc.h_f[k].q500);
        put(out, mc.pressure[k].q975);
    }
    put(out, mc.castable);
    put(out, mc.in_order);
    return BC_OK;
}

/* One finger designed through the cross-section FEM (coarse: 6 x 1 elements, 33 profile
 * points): a root in the waiting time, each trial a cast and an inflation. */
static int flow_design_fem(summary *out)
{
    bc_cast_def base = bc_cast_def_default();
    bc_material_find("VPS-32", &base.material);
    base.radius = 1.6e-3;
    base.ca = 3;
    base.inject_time = 60;
    base.profile_points = 33;
    base.bath.steps = 64;
    bc_program_inflation model = bc_program_inflation_default(BC_PROGRAM_FEM);
    model.fem.elements_around = 6;
    model.fem.elements_through = 1;
    bc_program_finger f[1] = {{0.012, BC_PI / 4, 3.5e4}}; /* within 0.4..59.8 deg there */
    static bc_program_fingers_result res;
    int s = bc_program_fingers_model(&base, &model, f, 1, &res);
    if (s != BC_OK)
        return s;
    if (!res.feasible)
        return bc_error(BC_ERR_INFEASIBLE, "the test's FEM design is not feasible: %s",
                        res.message);
    put(out, res.feasible);
    put(out, res.finger[0].h_f);
    put(out, res.finger[0].wait_time);
    put(out, res.finger[0].angle_min);
    put(out, res.finger[0].angle_max);
    return BC_OK;
}

/* ---- the loop ------------------------------------------------------------------------------ */

static int same(const summary *a, const summary *b)
{
    if (a->n != b->n)
        return 0;
    for (int i = 0; i < a->n; i++)
        if (!(a->v[i] == b->v[i]))
            return 0;
    return 1;
}

static int finite_all(const summary *a)
{
    for (int i = 0; i < a->n; i++)
        if (!isfinite(a->v[i]))
            return 0;
    return a->n > 0;
}

/* Every k when N <= 300 (all the flows but the FEM design); beyond, every k up to 100 and a
 * fixed stride making about 100 more and N itself, so that the test keeps to seconds; every
 * k with BC_ALLOC_FAIL_EVERY=1. */
static long next_k(long k, long n)
{
    const char *every = getenv("BC_ALLOC_FAIL_EVERY");
    if ((every && every[0] == '1') || n <= 300 || k < 100)
        return k + 1;
    long stride = (n - 100) / 100 > 1 ? (n - 100) / 100 : 1;
    return k + stride > n && k < n ? n : k + stride;
}

/* Run flow with the k-th allocation refused, for k = 1..N (N counted by a run without
 * failures), alone and then from k on. BC_ALLOC_FAIL_ONLY=name: that flow alone. */
static void loop(const char *name, int (*flow)(summary *))
{
    const char *only = getenv("BC_ALLOC_FAIL_ONLY");
    if (only && strcmp(only, name) != 0)
        return;
    summary ref = {0};
    size_t base = bc_bytes_in_use();
    arm(0, 0);
    int s = flow(&ref);
    long n = atomic_load(&g_calls);
    if (s != BC_OK) {
        T_FAIL("%s without failures: status %d (%s)", name, s, bc_last_error());
        return;
    }
    CHECK(finite_all(&ref));
    CHECK(bc_bytes_in_use() == base);
    CHECK(n > 0);
    for (int from_on = 0; from_on <= 1; from_on++) {
        int nomem = 0, spared = 0, bad = 0;
        for (long k = 1; k <= n; k = next_k(k, n)) {
            summary got = {0};
            bc_clear_error();
            arm(k, from_on);
            s = flow(&got);
            long refused = atomic_load(&g_failed);
            arm(0, 0);
            size_t now = bc_bytes_in_use();
            const char *why = NULL;
            if (now != base)
                why = "leaked library memory";
            else if (refused == 0 && s != BC_OK)
                why = "failed with no allocation refused";
            else if (s == BC_OK && !same(&got, &ref))
                why = finite_all(&got) ? "succeeded with a different result"
                                       : "succeeded with a NaN result";
            else if (s != BC_OK && s != BC_ERR_NOMEM)
                why = "returned another status than BC_ERR_NOMEM";
            else if (s == BC_ERR_NOMEM && !strstr(bc_last_error(), "out of memory"))
                why = "said nothing of memory";
            if (why) {
                if (bad++ < 400)
                    T_FAIL("%s, allocation %ld of %ld refused%s: %s (status %d, %zu bytes in use "
                           "for %zu, message '%s')",
                           name, k, n, from_on ? " and every later one" : "", why, s, now, base,
                           bc_last_error());
                if (now != base)
                    base = now; /* one leak reported once */
            } else if (s == BC_OK) {
                spared++;
            } else {
                nomem++;
            }
        }
        fprintf(stderr, "  %s, %s: N = %ld allocations: %d out of memory, %d spared, %d bad\n",
                name, from_on ? "fail from k on" : "fail one", n, nomem, spared, bad);
    }
}

static void test_cast(void) { loop("cast", flow_cast); }
static void test_fem_bend(void) { loop("FEM bend", flow_fem); }
static void test_rod_hang(void) { loop("rod hang", flow_rod); }

static void test_design_fem(void) { loop("design by the FEM", flow_design_fem); }

static void test_design_mc(void)
{
    g_threads = 1;
    loop("design with Monte Carlo, 1 thread", flow_design);
}

/* With two threads the allocations on the workers come in any order: a few k, each must
 * still end cleanly. */
static void test_design_mc_threads(void)
{
    g_threads = 2;
    summary ref = {0};
    size_t base = bc_bytes_in_use();
    arm(0, 0);
    CHECK_OK(flow_design(&ref));
    long n = atomic_load(&g_calls);
    for (long k = 1; k <= n; k += (n + 7) / 8) {
        for (int from_on = 0; from_on <= 1; from_on++) {
            summary got = {0};
            arm(k, from_on);
            int s = flow_design(&got);
            arm(0, 0);
            CHECK(bc_bytes_in_use() == base);
            CHECK(s == BC_ERR_NOMEM || (s == BC_OK && same(&got, &ref)));
            if (s == BC_ERR_NOMEM)
                CHECK_MESSAGE("out of memory");
        }
    }
    g_threads = 1;
}

int main(void)
{
    const char *trace = getenv("BC_ALLOC_TRACE");
    g_trace = trace ? atol(trace) : 0;
    snprintf(g_svg, sizeof g_svg, "%s/alloc_fail_section.svg",
             getenv("BC_VALIDATION_DIR") ? getenv("BC_VALIDATION_DIR") : ".");
    bc_set_allocator(failing_alloc, failing_free, NULL);
    omp_set_num_threads(1);
    RUN(test_cast);
    RUN(test_fem_bend);
    RUN(test_rod_hang);
    RUN(test_design_mc);
    RUN(test_design_fem);
    RUN(test_design_mc_threads);
    bc_set_allocator(NULL, NULL, NULL);
    return test_summary();
}
