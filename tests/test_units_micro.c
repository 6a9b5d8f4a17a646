/* The micro prefix at the input layer: "165um", "165µm" (U+00B5, the micro sign the tool's
 * own tables and plots write) and "165μm" (U+03BC, the Greek letter NFKC normalisation
 * gives) are the same length, and likewise for speeds, flow rates and forces; a lookalike
 * that is neither is refused with the units listed. */
#include "bubblecast/io.h"
#include "test.h"

#include <string.h>

static void test_lengths(void)
{
    const char *forms[] = {"165um", "165\u00b5m", "165\u03bcm", "165 \u00b5m", "0.165mm"};
    for (int k = 0; k < 5; k++) {
        double v = 0;
        CHECK_OK(bc_io_parse_quantity(forms[k], "length", &v));
        CHECK_REL(v, 165e-6, 1e-15);
    }
    /* the bytes of the two signs differ: C2 B5 against CE BC */
    CHECK(strcmp("\u00b5", "\xc2\xb5") == 0 && strcmp("\u03bc", "\xce\xbc") == 0);
}

static void test_other_dimensions(void)
{
    double v = 0;
    CHECK_OK(bc_io_parse_quantity("2.385\u00b5m/s", "speed", &v));
    CHECK_REL(v, 2.385e-6, 1e-15);
    CHECK_OK(bc_io_parse_quantity("2.385\u03bcm/s", "speed", &v));
    CHECK_REL(v, 2.385e-6, 1e-15);
    CHECK_OK(bc_io_parse_quantity("12\u03bcL/s", "flow_rate", &v));
    CHECK_REL(v, 12e-9, 1e-15);
    CHECK_OK(bc_io_parse_quantity("12\u00b5L/min", "flow_rate", &v));
    CHECK_REL(v, 12e-9 / 60, 1e-15);
    CHECK_OK(bc_io_parse_quantity("7.5\u03bcL/min", "flow_rate", &v));
    CHECK_REL(v, 7.5e-9 / 60, 1e-15);
    CHECK_OK(bc_io_parse_quantity("3.5\u00b5N", "force", &v));
    CHECK_REL(v, 3.5e-6, 1e-15);
    CHECK_OK(bc_io_parse_quantity("3.5\u03bcN", "force", &v));
    CHECK_REL(v, 3.5e-6, 1e-15);
}

static void test_refused(void)
{
    double v = 0;
    /* a capital M (mega) and a Latin-1 byte alone are not the micro sign */
    CHECK_STATUS(bc_io_parse_quantity("165Mm", "length", &v), BC_ERR_PARSE);
    CHECK_MESSAGE("unknown unit 'Mm' for a length (use m, mm, um, \u00b5m, \u03bcm, cm, nm");
    CHECK_STATUS(bc_io_parse_quantity("165\xb5m", "length", &v), BC_ERR_PARSE);
    CHECK_MESSAGE("unknown unit");
    CHECK_STATUS(bc_io_parse_quantity("165\u00b5m", "time", &v), BC_ERR_PARSE);
    CHECK_MESSAGE("for a time");
}

int main(void)
{
    RUN(test_lengths);
    RUN(test_other_dimensions);
    RUN(test_refused);
    return test_summary();
}
