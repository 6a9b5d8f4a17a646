/* libFuzzer harness: the flat interface (include/bubblecast/api.h, src/api/api.c) that the
 * Python binding and any FFI call, with the fuzz input as design_json: the design resolved
 * (bc_api_design_resolve), the curing viscosity (bc_api_viscosity), Eq. 2 and its inverse
 * (bc_api_eq2, bc_api_wait_for_membrane), the scaling law (bc_api_scaling_curvature) and
 * the cast (bc_api_cast). The arrays passed are set from the design itself (times as
 * fractions of its cure time, membranes as fractions of its radius) so that the calls get
 * past their range checks, plus a few values that must be refused (negative, NaN, inf).
 * Inputs starting with '@' (a file name) are skipped, and so is the cast when the design
 * asks for more than 1024 profile points or bath steps, to keep each input to milliseconds.
 * Properties: no crash, no undefined behaviour, no leak; a failure returns a negative
 * status with a message; a success gives finite numbers in their physical range; the
 * resolved design resolves to itself. */
#include "fuzz_common.h"

#include "bubblecast/api.h"
#include "bubblecast/cast.h"
#include "bubblecast/io.h"

#include <math.h>

#define LIMIT_POINTS 1024
#define NVALUES      8

static bc_design g_design;
static double g_psi[BC_PROFILE_MAX_POINTS], g_h[BC_PROFILE_MAX_POINTS];

static void check_failure(int s, const char *call)
{
    FUZZ_CHECK(s < 0, "%s returned %d", call, s);
    FUZZ_CHECK_MESSAGE(s);
}

/* in[k] -> out[k] one element at a time (a bad element stops an array call there). */
typedef int (*api_fn)(const char *, int, const double *, double *);

static void each(api_fn fn, const char *call, const char *json, const double *in, int n, double lo,
                 double hi)
{
    for (int k = 0; k < n; k++) {
        double out = -12345.0;
        bc_clear_error();
        int s = fn(json, 1, &in[k], &out);
        if (s != BC_OK) {
            check_failure(s, call);
            continue;
        }
        FUZZ_CHECK(isfinite(in[k]), "%s accepted the input %g", call, in[k]);
        FUZZ_CHECK(isfinite(out) && out >= lo && out <= hi, "%s(%g) = %g, outside [%g, %g]", call,
                   in[k], out, lo, hi);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 64 * 1024 || (size > 0 && data[0] == '@'))
        return 0;
    char *json = fuzz_string(data, size);
    if (!json)
        return 0;

    /* resolve, and resolve the result again: the same text */
    char *resolved = NULL;
    bc_clear_error();
    int s = bc_api_design_resolve(json, &resolved);
    if (s != BC_OK) {
        check_failure(s, "bc_api_design_resolve");
        FUZZ_CHECK(resolved == NULL, "a failed resolve returned text");
        /* every other call reads the design the same way and must refuse it too */
        double t = 1, mu = 0;
        FUZZ_CHECK(bc_api_viscosity(json, 1, &t, &mu) != BC_OK, "viscosity of a bad design");
        free(json);
        return 0;
    }
    FUZZ_CHECK(resolved != NULL, "resolve succeeded without text");
    char *again = NULL;
    s = bc_api_design_resolve(resolved, &again);
    FUZZ_CHECK(s == BC_OK, "the resolved design does not resolve: %s\n%s", bc_last_error(),
               resolved);
    FUZZ_CHECK(strcmp(resolved, again) == 0, "resolving twice changes it:\n%s\n---\n%s", resolved,
               again);
    bc_api_free(again);
    bc_api_free(resolved);

    /* the design as the calls read it, for their arguments */
    s = json[0] ? bc_design_parse(json, "design", &g_design) : BC_OK;
    if (!json[0])
        bc_design_init(&g_design);
    FUZZ_CHECK(s == BC_OK, "resolve accepted what bc_design_parse refuses: %s", bc_last_error());
    const bc_material *m = &g_design.cast.material;
    const double tau = m->cure_time, R = g_design.cast.radius;

    const double times[NVALUES] = {0, 0.25 * tau, 0.5 * tau, 0.9 * tau, 0.999 * tau, tau, -1, NAN};
    each(bc_api_viscosity, "bc_api_viscosity", json, times, NVALUES, 0, INFINITY);
    const double waits[NVALUES] = {0,          0.1 * tau, 0.5 * tau, 0.9 * tau,
                                   0.99 * tau, 2 * tau,   -5,        INFINITY};
    each(bc_api_eq2, "bc_api_eq2", json, waits, NVALUES, 0, R);
    const double films[NVALUES] = {1e-4 * R, 1e-3 * R, 0.01 * R, 0.1 * R, 0.5 * R, R, 0, NAN};
    each(bc_api_wait_for_membrane, "bc_api_wait_for_membrane", json, films, NVALUES, 0, tau);

    const double pressures[NVALUES] = {0, 100, 5e3, 2e4, 5e4, 2e5, -1e3, NAN};
    for (int k = 0; k < NVALUES; k++) {
        double kappa = 0;
        unsigned flags = 0;
        bc_clear_error();
        s = bc_api_scaling_curvature(json, 0.05 * R, 1, &pressures[k], &kappa, &flags);
        if (s != BC_OK)
            check_failure(s, "bc_api_scaling_curvature");
        else
            FUZZ_CHECK(isfinite(kappa) && isfinite(pressures[k]), "kappa(%g Pa) = %g", pressures[k],
                       kappa);
    }

    if (g_design.cast.profile_points <= LIMIT_POINTS && g_design.cast.bath.steps <= LIMIT_POINTS) {
        double values[BC_API_CAST_VALUES];
        int count = -1;
        unsigned flags = 0;
        /* now and then too small a capacity, for that error path */
        int capacity = (size % 7 == 3) ? 16 : BC_PROFILE_MAX_POINTS;
        bc_clear_error();
        s = bc_api_cast(json, values, capacity, g_psi, g_h, &count, &flags);
        if (s != BC_OK) {
            check_failure(s, "bc_api_cast");
        } else {
            FUZZ_CHECK(count >= 2 && count <= capacity, "cast: %d profile points", count);
            for (int k = 0; k < BC_API_CAST_VALUES; k++)
                FUZZ_CHECK(isfinite(values[k]), "cast: %s = %g", bc_api_cast_value_name(k),
                           values[k]);
            /* the wall along the line through the axis: at most R while the void holds
             * the axis, else up to 2R where the line misses the void (src/cast/profile.c) */
            const double hmax = (flags & BC_FLAG_VOID_OFF_CENTRE) ? 2 * R : R;
            for (int k = 0; k < count; k++)
                FUZZ_CHECK(isfinite(g_psi[k]) && isfinite(g_h[k]) && g_h[k] >= 0 &&
                               g_h[k] <= hmax * (1 + 1e-12),
                           "cast: h(%g) = %g with R = %g, flags 0x%x", g_psi[k], g_h[k], R, flags);
        }
    }
    free(json);
    return 0;
}
