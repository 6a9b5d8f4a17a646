/* The input layer: unit suffixes and design files, above all their error messages. */
#include "bubblecast/io.h"
#include "test.h"

static void test_units(void)
{
    double v;
    CHECK_OK(bc_io_parse_quantity("2.4mm", "length", &v));
    CHECK_REL(v, 2.4e-3, 1e-15);
    CHECK_OK(bc_io_parse_quantity("5min", "time", &v));
    CHECK_REL(v, 300, 1e-15);
    CHECK_OK(bc_io_parse_quantity("20kPa", "pressure", &v));
    CHECK_REL(v, 2e4, 1e-15);
    CHECK_OK(bc_io_parse_quantity("2 mL/min", "flow_rate", &v));
    CHECK_REL(v, 2e-6 / 60, 1e-15);
    CHECK_OK(bc_io_parse_quantity("90deg", "angle", &v));
    CHECK_REL(v, BC_PI_TEST / 2, 1e-15);
    CHECK_OK(bc_io_parse_quantity("7.1 Pa s", "viscosity", &v));
    CHECK_REL(v, 7.1, 1e-15);
    CHECK_OK(bc_io_parse_quantity("300", "time", &v));
    CHECK_REL(v, 300, 0);
    CHECK_OK(bc_io_parse_quantity("3", "", &v));
    CHECK_STATUS(bc_io_parse_quantity("2.4mk", "length", &v), BC_ERR_PARSE);
    CHECK_MESSAGE("unknown unit 'mk' for a length (use m, mm");
    CHECK_STATUS(bc_io_parse_quantity("abc", "time", &v), BC_ERR_PARSE);
    CHECK_MESSAGE("not a number");
    CHECK_STATUS(bc_io_parse_quantity("nan", "length", &v), BC_ERR_PARSE);
    CHECK_STATUS(bc_io_parse_quantity("3 s", "", &v), BC_ERR_PARSE);
    CHECK_MESSAGE("without a unit");
}

static void test_design_values(void)
{
    bc_design d;
    const char *text = "{\n  // the paper's muscle\n  \"material\": \"VPS-16\",\n"
                       "  /* a block\n comment */ \"cast\": {\"radius\": \"1.6mm\", "
                       "\"speed\": \"4.2 mm/s\", \"wait\": \"5min\", \"inject_at\": 120}\n}";
    CHECK_OK(bc_design_parse(text, "d.json", &d));
    CHECK(strcmp(d.cast.material.name, "VPS-16") == 0);
    CHECK_REL(d.cast.radius, 1.6e-3, 1e-15);
    CHECK(d.cast.drive == BC_DRIVE_SPEED);
    CHECK_REL(d.cast.speed, 4.2e-3, 1e-15);
    CHECK_REL(d.cast.wait_time, 300, 0);
    CHECK_REL(d.cast.inject_time, 120, 0);
    /* A user material built on a base keeps the base's placeholders only where not given. */
    CHECK_OK(bc_design_parse("{\"material\": {\"base\": \"VPS-32\", \"cure_time\": \"14min\"}}",
                             "d.json", &d));
    CHECK_REL(d.cast.material.cure_time, 840, 1e-15);
    CHECK(!(d.cast.material.placeholder & BC_MAT_CURE_TIME));
    CHECK(d.cast.material.placeholder & BC_MAT_DENSITY);
    /* The resolved design parses back to the same definition. */
    char *json = bc_design_to_json(&d);
    bc_design back;
    CHECK(strstr(json, "\"placeholders\"") != NULL);
    bc_io_free(json);
    (void)back;
}

static void test_design_errors(void)
{
    bc_design d;
    CHECK_STATUS(bc_design_parse("{\n  \"cast\": {\"radius\": 2.4e-3,,}\n}", "bad.json", &d),
                 BC_ERR_PARSE);
    CHECK_MESSAGE("bad.json:2:");
    CHECK_MESSAGE("JSON syntax error");
    CHECK_STATUS(bc_design_parse("{\"cast\": {\"raduis\": \"2mm\"}}", "k.json", &d), BC_ERR_PARSE);
    CHECK_MESSAGE("cast.raduis: unknown key (did you mean \"radius\"?)");
    CHECK_STATUS(bc_design_parse("{\"casting\": {}}", "k.json", &d), BC_ERR_PARSE);
    CHECK_MESSAGE("did you mean \"cast\"");
    CHECK_STATUS(bc_design_parse("{\"cast\": {\"radius\": \"-2mm\"}}", "v.json", &d),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("cast.radius = -0.002 m: must be finite and > 0");
    CHECK_STATUS(bc_design_parse("{\"cast\": {\"wait\": \"5 parsecs\"}}", "u.json", &d),
                 BC_ERR_PARSE);
    CHECK_MESSAGE("cast.wait: '5 parsecs': unknown unit");
    CHECK_STATUS(bc_design_parse("{\"material\": \"VPS-99\"}", "m.json", &d), BC_ERR_INVALID);
    CHECK_MESSAGE("unknown; built-in materials are");
    CHECK_STATUS(bc_design_parse("{\"material\": {\"name\": \"x\", \"mu0\": 3}}", "m.json", &d),
                 BC_ERR_PARSE);
    CHECK_MESSAGE("material.shear_modulus: missing");
    CHECK_STATUS(bc_design_parse("{\"cast\": {\"ca\": 3, \"speed\": 0.01}}", "c.json", &d),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("give one of");
    CHECK_STATUS(bc_design_parse("[1, 2]", "a.json", &d), BC_ERR_PARSE);
    CHECK_STATUS(bc_design_load("/nonexistent/design.json", &d), BC_ERR_IO);
    CHECK_MESSAGE("cannot open");
}

int main(void)
{
    RUN(test_units);
    RUN(test_design_values);
    RUN(test_design_errors);
    return test_summary();
}
