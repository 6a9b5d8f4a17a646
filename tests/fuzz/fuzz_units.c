/* libFuzzer harness: quantities with unit suffixes (bc_io_parse_quantity, src/io/units.c),
 * the one place a "2.4mm" or "20 kPa" becomes SI. The input is tried as a value of every
 * dimension the parser knows, of an unknown one and with a NULL dimension, and the lists
 * of accepted units (bc_io_units) are built for each. Properties: no crash, no undefined
 * behaviour; a success gives a finite SI number (the standards never let NaN or infinity
 * through as a value: "1e308 kPa" must be refused, not turned into inf); a failure returns
 * BC_ERR_PARSE or BC_ERR_INVALID with a message. */
#include "fuzz_common.h"

#include "bubblecast/io.h"

#include <math.h>

static const char *const k_dimensions[] = {"length",
                                           "time",
                                           "pressure",
                                           "modulus",
                                           "speed",
                                           "flow_rate",
                                           "viscosity",
                                           "surface_tension",
                                           "density",
                                           "angle",
                                           "curvature",
                                           "force",
                                           "mass",
                                           "force_per_length",
                                           "bending_stiffness",
                                           "",
                                           "not_a_dimension"};

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 4096)
        return 0;
    char *text = fuzz_string(data, size);
    if (!text)
        return 0;
    for (size_t i = 0; i < sizeof k_dimensions / sizeof k_dimensions[0]; i++) {
        const char *dim = k_dimensions[i];
        double v = 12345.678;
        bc_clear_error();
        int s = bc_io_parse_quantity(text, dim, &v);
        if (s == BC_OK) {
            FUZZ_CHECK(isfinite(v), "'%s' as %s gives %g", text, dim[0] ? dim : "a number", v);
        } else {
            FUZZ_CHECK(s == BC_ERR_PARSE || s == BC_ERR_INVALID, "status %d for '%s' as %s", s,
                       text, dim);
            FUZZ_CHECK(v == 12345.678, "'%s' as %s: a failure wrote the value", text, dim);
            FUZZ_CHECK_MESSAGE(s);
        }
        const char *units = bc_io_units(dim);
        FUZZ_CHECK(units != NULL, "bc_io_units(%s) is NULL", dim);
    }
    /* a NULL dimension is the dimensionless one; a NULL text is a parse error */
    double v = 0;
    int s = bc_io_parse_quantity(text, NULL, &v);
    FUZZ_CHECK(s != BC_OK || isfinite(v), "'%s' without a dimension gives %g", text, v);
    FUZZ_CHECK(bc_io_parse_quantity(NULL, "length", &v) == BC_ERR_PARSE, "NULL text accepted");
    free(text);
    return 0;
}
