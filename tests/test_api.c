/* The flat interface (api.h) the Python binding calls: its values are the library's own
 * calls on the design as bc_design_parse reads it, and its errors name the element. Run
 * under the sanitizers too (the Python tests are not). */
#include "bubblecast/api.h"
#include "bubblecast/cast.h"
#include "bubblecast/inflate.h"
#include "bubblecast/io.h"
#include "io/json_print.h"
#include "test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *k_vps16 = "{\"material\": \"VPS-16\", \"cast\": {\"radius\": \"1.6mm\", "
                             "\"wait\": \"4min\"}}";

static void test_elementwise(void)
{
    double ca[3] = {0.01, 1, 3}, h[3];
    CHECK_OK(bc_api_film_thickness(2.4e-3, 2.65, 3, ca, h));
    for (int k = 0; k < 3; k++)
        CHECK(h[k] == bc_cast_film_thickness(2.4e-3, ca[k], 2.65));
    double bad[2] = {1, -1};
    CHECK_STATUS(bc_api_film_thickness(2.4e-3, 2.65, 2, bad, h), BC_ERR_INVALID);
    CHECK_MESSAGE("ca[1] = -1");

    bc_design d;
    CHECK_OK(bc_design_parse(k_vps16, "t", &d));
    double wait[2] = {0, 240}, hf[2], back[2];
    CHECK_OK(bc_api_eq2(k_vps16, 2, wait, hf));
    for (int k = 0; k < 2; k++) {
        double ref;
        CHECK_OK(bc_cast_eq2(&d.cast.material, d.cast.radius, wait[k], d.cast.gravity, &ref));
        CHECK(hf[k] == ref);
    }
    CHECK_OK(bc_api_wait_for_membrane(k_vps16, 2, hf, back));
    CHECK_ABS(back[1], 240, 1e-9 * d.cast.material.cure_time);
    double late[1] = {1e6};
    CHECK_STATUS(bc_api_eq2(k_vps16, 1, late, hf), BC_ERR_INVALID);
    CHECK_MESSAGE("wait[0]: ");

    double t[2] = {0, 100}, mu[2];
    CHECK_OK(bc_api_viscosity(NULL, 2, t, mu));
    bc_material m = bc_cast_def_default().material;
    CHECK(mu[0] == m.mu0 && mu[1] == bc_material_viscosity(&m, 100));

    double p[2] = {0, 2e4}, kappa[2];
    unsigned flags = 0;
    CHECK_OK(bc_api_scaling_curvature(k_vps16, 165e-6, 2, p, kappa, &flags));
    bc_scaling_law law = bc_scaling_law_default();
    double ref;
    CHECK_OK(
        bc_scaling_curvature(&law, 2e4, 1.6e-3, d.cast.material.shear_modulus, 165e-6, &ref, NULL));
    CHECK(kappa[0] == 0 && kappa[1] == ref);
    /* the results no tube holds: refused, not returned */
    double near_cure[1] = {d.cast.material.cure_time * (1 - 1e-9)};
    CHECK_STATUS(bc_api_eq2(k_vps16, 1, near_cure, hf), BC_ERR_INFEASIBLE);
    CHECK_MESSAGE("not thinner than the tube's radius");
    double too_thick[1] = {3e-3};
    CHECK_STATUS(bc_api_wait_for_membrane(k_vps16, 1, too_thick, back), BC_ERR_INVALID);
    CHECK_MESSAGE("h_f[0]: h_f = 0.003 m: the membrane must be in (0, 0.0016) m");
    double huge[1] = {1e300};
    CHECK_STATUS(bc_api_scaling_curvature(k_vps16, 165e-6, 1, huge, kappa, &flags), BC_ERR_INVALID);
    CHECK_MESSAGE("the curvature overflows");
    CHECK_STATUS(bc_api_scaling_curvature(k_vps16, NAN, 2, p, kappa, &flags), BC_ERR_INVALID);
    CHECK_MESSAGE("h_f = nan m");
    CHECK_STATUS(bc_api_eq2(k_vps16, -1, wait, hf), BC_ERR_INVALID);
    CHECK_STATUS(bc_api_eq2(k_vps16, 1, NULL, hf), BC_ERR_INVALID);
}

static void test_cast_and_design(void)
{
    double values[BC_API_CAST_VALUES], psi[BC_PROFILE_MAX_POINTS], h[BC_PROFILE_MAX_POINTS];
    int count = 0;
    unsigned flags = 0;
    CHECK_OK(bc_api_cast(k_vps16, values, BC_PROFILE_MAX_POINTS, psi, h, &count, &flags));
    bc_design d;
    CHECK_OK(bc_design_parse(k_vps16, "t", &d));
    static bc_cast_result r;
    CHECK_OK(bc_cast_run(&d.cast, &r));
    CHECK(count == r.n && count == d.cast.profile_points);
    CHECK(strcmp(bc_api_cast_value_name(6), "h_f") == 0 && values[6] == r.h_f);
    CHECK(strcmp(bc_api_cast_value_name(5), "h_i") == 0 && values[5] == r.h_i);
    CHECK(bc_api_cast_value_name(BC_API_CAST_VALUES) == NULL);
    CHECK(memcmp(h, r.h, sizeof(double) * (size_t)count) == 0 && flags == r.flags);
    CHECK_STATUS(bc_api_cast(k_vps16, values, 10, psi, h, &count, &flags), BC_ERR_INVALID);
    CHECK_MESSAGE("capacity = 10");
    CHECK_STATUS(bc_api_cast("{\"cast\": {\"radus\": 1}}", values, 1, psi, h, &count, NULL),
                 BC_ERR_PARSE);
    CHECK_MESSAGE("did you mean \"radius\"");
    /* a mold that doubles back on itself: refused, named, through the flat interface too */
    const char *back_and_forth = "{\"mold\":{\"pieces\":[{\"type\":\"spline\",\"points\":"
                                 "[[\"70mm\",0,0],[\"40mm\",0,0],[\"8mm\",0,0],"
                                 "[\"99mm\",0,0]]}]}}";
    CHECK_STATUS(bc_api_cast(back_and_forth, values, BC_PROFILE_MAX_POINTS, psi, h, &count, NULL),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("mold.pieces[0].points[0] = (70, 0, 0) mm: the spline doubles back on itself");

    /* "@path": the file read by the library, named in its messages */
    char path[1024];
    const char *dir = getenv("BC_VALIDATION_DIR");
    snprintf(path, sizeof path, "@%s/api_typo.json", dir ? dir : ".");
    FILE *f = fopen(path + 1, "w");
    CHECK(f != NULL);
    if (f) {
        fputs("{\"cast\": {\"radus\": 1}}", f);
        fclose(f);
        CHECK_STATUS(bc_api_cast(path, values, 1, psi, h, &count, NULL), BC_ERR_PARSE);
        CHECK_MESSAGE("api_typo.json");
        remove(path + 1);
    }
    char *json = NULL;
    CHECK_OK(bc_api_design_resolve(k_vps16, &json));
    CHECK(json && strstr(json, "\"VPS-16\"") && strstr(json, "0.0016"));
    bc_api_free(json);
}

/* Every double printed reads back as itself (cJSON's printer alone keeps 15 digits when
 * they come back within an epsilon). */
static void test_exact_numbers(void)
{
    cJSON *a = cJSON_CreateArray();
    double v[6] = {0.1 + 0.2, 1.0 / 3.0, 0.0174532925199433 + 2e-18, 181, -2.5e-300, 1e22};
    for (int k = 0; k < 6; k++)
        cJSON_AddItemToArray(a, cJSON_CreateNumber(v[k]));
    cJSON_AddItemToArray(a, cJSON_CreateNumber(NAN));
    char *text = bc_json_print(a);
    cJSON *back = cJSON_Parse(text);
    CHECK(back && cJSON_GetArraySize(back) == 7);
    for (int k = 0; k < 6; k++)
        CHECK(cJSON_GetArrayItem(back, k)->valuedouble == v[k]);
    CHECK(cJSON_IsNull(cJSON_GetArrayItem(back, 6)));
    CHECK(strstr(text, "181") != NULL);
    cJSON_free(text);
    cJSON_Delete(back);
    cJSON_Delete(a);
}

int main(void)
{
    RUN(test_elementwise);
    RUN(test_cast_and_design);
    RUN(test_exact_numbers);
    return test_summary();
}
