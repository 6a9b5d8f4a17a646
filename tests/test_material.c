/* Materials, the rheology law, status strings, the allocator hooks and byte counter. */
#include "bubblecast/material.h"
#include "core/core.h"
#include "test.h"

static void test_builtins(void)
{
    CHECK(bc_material_builtin_count() == 3);
    bc_material m;
    CHECK_OK(bc_material_find("vps16", &m));
    CHECK(strcmp(m.name, "VPS-16") == 0);
    CHECK_REL(m.shear_modulus, 172e3, 0);
    CHECK_OK(bc_material_find("VPS-08", &m));
    CHECK_REL(m.shear_modulus, 72.4e3, 0);
    CHECK_OK(bc_material_find("Vps 32", &m));
    CHECK_REL(m.shear_modulus, 368e3, 0);
    /* G is the paper's; the curing time is a placeholder; VPS-32's mu0 is from the
     * literature, the others' are placeholders. */
    CHECK(!(m.placeholder & BC_MAT_SHEAR_MODULUS));
    CHECK(m.placeholder & BC_MAT_CURE_TIME);
    CHECK(!(m.placeholder & BC_MAT_MU0));
    CHECK(bc_material_builtin(0)->placeholder & BC_MAT_MU0);
    for (int i = 0; i < bc_material_builtin_count(); i++)
        CHECK_OK(bc_material_validate(bc_material_builtin(i)));
    CHECK(bc_material_builtin(3) == NULL);
    CHECK_STATUS(bc_material_find("VPS-64", &m), BC_ERR_INVALID);
    CHECK_MESSAGE("material = \"VPS-64\": unknown");
}

static void test_viscosity_law(void)
{
    bc_material m;
    bc_material_find("VPS-32", &m);
    m.exponent = 2.385;
    CHECK_REL(bc_material_viscosity(&m, 0), m.mu0, 1e-15);
    CHECK_REL(bc_material_viscosity(&m, 450), m.mu0 * pow(0.5, -2.385), 1e-14);
    CHECK(isinf(bc_material_viscosity(&m, m.cure_time)));
    CHECK(isnan(bc_material_viscosity(&m, -1)));
    /* J by the closed form against composite Simpson's rule (order 4) on [t0, t1]. */
    double t0 = 123.4, t1 = 876.5, exact = bc_material_fluidity_integral(&m, t0, t1);
    double hs[4], errs[4];
    for (int k = 0; k < 4; k++) {
        int n = 16 << k;
        double h = (t1 - t0) / n, sum = 0;
        for (int i = 0; i <= n; i++) {
            double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
            sum += w / bc_material_viscosity(&m, t0 + i * h);
        }
        hs[k] = h;
        errs[k] = fabs(sum * h / 3 - exact);
    }
    CHECK_ORDER(hs, errs, 4, 4.0, 0.15);
    CHECK(isnan(bc_material_fluidity_integral(&m, 500, 100)));
}

static void test_validation_messages(void)
{
    bc_material m = bc_material_default();
    CHECK_STATUS(bc_material_validate(&m), BC_ERR_INVALID);
    CHECK_MESSAGE("material.shear_modulus = nan Pa");
    bc_material_find("VPS-16", &m);
    m.density = -1150;
    CHECK_STATUS(bc_material_validate(&m), BC_ERR_INVALID);
    CHECK_MESSAGE("material.density = -1150 kg/m^3: must be in [100, 100000] kg/m^3");
    /* every field in a range: a gas's density, a modulus of 1e12 Pa, a surface tension of
     * 1e3 N/m, a viscosity of 1e30 Pa s and a cure of a year passed finite-and-positive */
    const struct {
        double *field, value;
        const char *message;
    } wide[] = {
        {&m.density, 1.2, "material.density = 1.2 kg/m^3: must be in [100, 100000] kg/m^3"},
        {&m.shear_modulus, 1e12, "material.shear_modulus = 1e+12 Pa: must be in [100, 1e+09] Pa"},
        {&m.surface_tension, 1e3, "material.surface_tension = 1000 N/m: must be in [0.001, 1] N/m"},
        {&m.mu0, 1e30, "material.mu0 = 1e+30 Pa s: must be in [0.0001, 1e+06] Pa s"},
        {&m.cure_time, 3.2e7, "material.cure_time = 3.2e+07 s: must be in [0.1, 1e+07] s"},
    };
    for (size_t k = 0; k < sizeof wide / sizeof wide[0]; k++) {
        bc_material_find("VPS-16", &m);
        *wide[k].field = wide[k].value;
        CHECK_STATUS(bc_material_validate(&m), BC_ERR_INVALID);
        CHECK_MESSAGE(wide[k].message);
    }
    bc_material_find("VPS-16", &m);
    m.exponent = 0;
    CHECK_STATUS(bc_material_validate(&m), BC_ERR_INVALID);
    CHECK_MESSAGE("material.exponent = 0: must be in (0, 20]");
}

static void test_status_and_flags(void)
{
    CHECK(strcmp(bc_status_string(BC_ERR_NO_CONVERGENCE), "solver did not converge") == 0);
    CHECK(strcmp(bc_status_name(BC_ERR_INVALID), "BC_ERR_INVALID") == 0);
    CHECK(strcmp(bc_status_string(-99), "unknown status") == 0);
    CHECK(bc_flag_count() >= 7);
    CHECK(strcmp(bc_flag_key(0), "placeholder_material") == 0);
    CHECK(strcmp(bc_flag_key(99), "unknown_flag") == 0);
    bc_clear_error();
    CHECK(bc_last_error()[0] == '\0');
}

static size_t g_hook_calls;
static void *counting_alloc(size_t n, void *user)
{
    (void)user;
    g_hook_calls++;
    return malloc(n);
}
static void counting_free(void *p, void *user)
{
    (void)user;
    free(p);
}

static void test_allocator(void)
{
    bc_set_allocator(counting_alloc, counting_free, NULL);
    size_t before = bc_bytes_in_use();
    bc_reset_peak();
    void *a = bc_malloc(1000), *b = bc_calloc(10, 24);
    CHECK(a && b);
    CHECK(bc_bytes_in_use() == before + 1240);
    bc_free(a);
    CHECK(bc_bytes_in_use() == before + 240);
    CHECK(bc_bytes_peak() >= before + 1240);
    bc_free(b);
    bc_free(NULL);
    CHECK(bc_bytes_in_use() == before);
    CHECK(g_hook_calls == 2);
    CHECK(bc_calloc((size_t)-1, 16) == NULL);
    CHECK_MESSAGE("too large");
    bc_set_allocator(NULL, NULL, NULL);
}

int main(void)
{
    RUN(test_builtins);
    RUN(test_viscosity_law);
    RUN(test_validation_messages);
    RUN(test_status_and_flags);
    RUN(test_allocator);
    return test_summary();
}
