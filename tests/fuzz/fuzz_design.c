/* libFuzzer harness: design files (bc_design_parse, src/io/design.c), the text a user
 * writes by hand. Covers comment blanking, cJSON's parser, every section's keys (material,
 * cast, mold with its pieces, turns and segments, network, goal with fingers, shape, lift
 * and uncertainty), unit strings in every field, and the mold's geometry, which the parser
 * builds (bc_mold_create) to check it. Properties: no crash, no undefined behaviour, no
 * leak; a failure returns a status with a message; a mold that parses builds again into a
 * curve of finite length with finite frames along it; a design that parses resolves to
 * JSON (bc_design_to_json) which parses again to the same JSON. */
#include "fuzz_common.h"

#include "bubblecast/io.h"
#include "bubblecast/mold.h"

#include <math.h>

/* A bc_design is large (about 250 kB): one of each, reused. */
static bc_design g_design, g_again;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 64 * 1024)
        return 0;
    char *text = fuzz_string(data, size);
    if (!text)
        return 0;
    bc_clear_error();
    int s = bc_design_parse(text, "fuzz.json", &g_design);
    free(text);
    if (s != BC_OK) {
        FUZZ_CHECK(s < 0, "bc_design_parse returned %d", s);
        FUZZ_CHECK_MESSAGE(s);
        return 0;
    }
    /* A mold the parser accepted is a curve: finite length, finite points and frames. */
    if (g_design.has_mold) {
        bc_mold_def md = bc_design_mold(&g_design);
        bc_mold *m = NULL;
        s = bc_mold_create(&md, &m);
        FUZZ_CHECK(s == BC_OK, "the parser's mold does not build again: %s", bc_last_error());
        double L = bc_mold_length(m);
        FUZZ_CHECK(isfinite(L) && L > 0, "the mold's length is %g m", L);
        for (int k = 0; k <= 8; k++) {
            double x[3], F[9];
            if (bc_mold_frame(m, L * k / 8, x, F) != BC_OK)
                continue; /* a vertical tangent: refused with a message */
            for (int i = 0; i < 9; i++)
                FUZZ_CHECK(isfinite(F[i]) && (i >= 3 || isfinite(x[i])),
                           "the mold's frame at s = %g m of %g m is not finite", L * k / 8, L);
        }
        bc_mold_destroy(m);
    }
    /* What run.json records as the input must read back as the same design. */
    char *json = bc_design_to_json(&g_design);
    FUZZ_CHECK(json != NULL, "bc_design_to_json failed on a parsed design");
    bc_clear_error();
    s = bc_design_parse(json, "resolved.json", &g_again);
    FUZZ_CHECK(s == BC_OK, "the resolved design does not parse again: %s\n%s", bc_last_error(),
               json);
    char *again = bc_design_to_json(&g_again);
    FUZZ_CHECK(again != NULL, "bc_design_to_json failed on the resolved design");
    FUZZ_CHECK(strcmp(json, again) == 0, "resolving twice changes the design:\n%s\n---\n%s", json,
               again);
    bc_io_free(again);
    bc_io_free(json);
    return 0;
}
