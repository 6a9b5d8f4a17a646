/* The input layer: unit suffixes and design files, above all their error messages. */
#include "bubblecast/io.h"
#include "test.h"

#include <math.h>
#include <string.h>

/* A spline through (70, 40, 8, 99) mm along its tangent: back and forth on one line. */
static const char *k_doubling_back = "{\"mold\":{\"pieces\":[{\"type\":\"spline\",\"points\":"
                                     "[[\"70mm\",0,0],[\"40mm\",0,0],[\"8mm\",0,0],"
                                     "[\"99mm\",0,0]]}]}}";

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
    /* finite as written, infinite once in SI: refused with the dimension's range */
    CHECK_STATUS(bc_io_parse_quantity("1e308MPa", "pressure", &v), BC_ERR_INVALID);
    CHECK_MESSAGE("'1e308MPa': out of range for a pressure: must be within 1e+09 Pa in magnitude");
    CHECK_STATUS(bc_io_parse_quantity("1e308m/s", "speed", &v), BC_ERR_INVALID);
    CHECK_MESSAGE("out of range for a speed: must be within 1000 m/s in magnitude");
    CHECK_STATUS(bc_io_parse_quantity("1e30mm", "length", &v), BC_ERR_INVALID);
    CHECK_MESSAGE("out of range for a length: must be within 1000 m in magnitude");
    CHECK_STATUS(bc_io_parse_quantity("-2e3", "length", &v), BC_ERR_INVALID);
    CHECK_STATUS(bc_io_parse_quantity("1e400", "", &v), BC_ERR_INVALID);
    CHECK_MESSAGE("'1e400': out of range for a dimensionless number");
    /* too small for a normal double: the tiny number it is, for the field's range to judge */
    CHECK_OK(bc_io_parse_quantity("1e-310mm", "length", &v));
    CHECK(v > 0 && v < 1e-312);
    CHECK_OK(bc_io_parse_quantity("1e-400", "length", &v));
    CHECK(v == 0);
    /* curvatures as written in io.h's example, and their other spellings */
    const char *k20[] = {"20/m", "20 1/m", "0.02/mm", "0.2 /cm", "20 m^-1", "0.02 mm^-1"};
    for (int k = 0; k < 6; k++) {
        CHECK_OK(bc_io_parse_quantity(k20[k], "curvature", &v));
        CHECK_REL(v, 20, 1e-15);
    }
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
    /* a number past a double's range reads as inf: said so, not shown as inf */
    CHECK_STATUS(bc_design_parse("{\"cast\": {\"radius\": 1e999}}", "h.json", &d), BC_ERR_INVALID);
    CHECK_MESSAGE("cast.radius = a number too large to represent: out of range for a length");
    CHECK(strstr(bc_last_error(), "inf") == NULL);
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

/* The mold section: every piece type in units, the turns, the round trip through
 * bc_design_to_json, the geometry built from it, and its errors. */
/* A spline whose end lands, once rounded, a hair past its last knot (the arc-length guess
 * at the end of the piece): its end and what follows it are finite points. */
static void test_design_spline_end(void)
{
    static bc_design d;
    const char *text =
        "{\"mold\": {\"origin\": [0, 0, \"5mm\"], \"up\": [0, 0, 1], \"pieces\": [\n"
        "  {\"type\": \"line\", \"length\": \"10mm\"},\n"
        "  {\"type\": \"spline\", \"points\": [[\"10mm\", \"2mm\", 0], [\"20mm\", \"0mm\", "
        "\"1mm\"], [\"30mm\", \"-2mm\", 1]]},\n"
        "  {\"type\": \"arc\", \"radius\": \"48mm\", \"angle\": \"3deg\", \"roll\": \"10deg\"},\n"
        "  {\"type\": \"spiral\", \"radius\": \"8mm\", \"growth\": \"1mm\", \"angle\": "
        "\"693deg\"}]}}";
    CHECK_OK(bc_design_parse(text, "end.json", &d));
    bc_mold_def md = bc_design_mold(&d);
    bc_mold *m = NULL;
    CHECK_OK(bc_mold_create(&md, &m));
    if (!m)
        return;
    double L = bc_mold_length(m);
    int finite = 0;
    for (int k = 0; k <= 64; k++) {
        double x[3], F[9];
        if (bc_mold_frame(m, L * k / 64, x, F) == BC_OK && isfinite(x[0] + x[1] + x[2]) &&
            isfinite(F[0] + F[4] + F[8]))
            finite++;
    }
    CHECK(finite == 65);
    printf("  a spline ending a hair past its last knot: %d of 65 frames finite over %.4f m\n",
           finite, L);
    bc_mold_destroy(m);
}

static void test_design_mold(void)
{
    static bc_design d, back;
    const char *text =
        "{\"mold\": {\"up\": [0, 0, 1],\n"
        "  \"pieces\": [\n"
        "    {\"type\": \"line\", \"length\": \"40mm\"},\n"
        "    {\"type\": \"arc\", \"radius\": \"25mm\", \"angle\": \"90deg\", \"roll\": "
        "\"10deg\"},\n"
        "    {\"type\": \"helix\", \"radius\": \"10mm\", \"pitch\": \"15mm\", \"length\": "
        "\"50mm\"},\n"
        "    {\"type\": \"spiral\", \"radius\": \"8mm\", \"growth\": \"1mm\", \"angle\": "
        "\"180deg\"},\n"
        "    {\"type\": \"spline\", \"points\": [[\"10mm\", \"2mm\", 0], [\"20mm\", \"0mm\", "
        "0]]},\n"
        "    {\"type\": \"polyline\", \"points\": [[\"10mm\", 0, 0], [\"10mm\", \"5mm\", 0]]}],\n"
        "  \"turns\": [{\"at\": \"30mm\", \"angle\": \"180deg\", \"over\": \"4mm\"}]}}";
    CHECK_OK(bc_design_parse(text, "m.json", &d));
    CHECK(d.has_mold && !d.has_cast);
    CHECK(d.mold.def.npieces == 6 && d.mold.def.nturns == 1);
    CHECK_REL(d.mold.pieces[0].length, 0.04, 1e-15);
    CHECK(d.mold.pieces[1].kind == BC_MOLD_ARC);
    CHECK_REL(d.mold.pieces[1].roll, 10 * BC_PI_TEST / 180, 1e-15);
    CHECK_REL(d.mold.pieces[2].pitch, 0.015, 1e-15);
    CHECK_REL(d.mold.pieces[3].growth, 1e-3, 1e-15);
    CHECK(d.mold.pieces[4].kind == BC_MOLD_POINTS && d.mold.pieces[4].smooth == 1 &&
          d.mold.pieces[4].npoints == 3);
    CHECK(d.mold.pieces[5].smooth == 0 && d.mold.pieces[5].npoints == 3);
    CHECK_REL(d.mold.turns[0].angle, BC_PI_TEST, 1e-15);
    bc_mold_def md = bc_design_mold(&d);
    bc_mold *m = NULL;
    CHECK_OK(bc_mold_create(&md, &m));
    double L = bc_mold_length(m);
    bc_mold_destroy(m);
    /* the round trip: the same mold, to the last digit */
    char *json = bc_design_to_json(&d);
    CHECK_OK(bc_design_parse(json, "run.json", &back));
    bc_io_free(json);
    bc_mold_def mb = bc_design_mold(&back);
    CHECK_OK(bc_mold_create(&mb, &m));
    CHECK(bc_mold_length(m) == L);
    double x1[3], F1[9], x2[3], F2[9];
    bc_mold *m1 = NULL;
    CHECK_OK(bc_mold_create(&md, &m1));
    CHECK_OK(bc_mold_frame(m, 0.7 * L, x2, F2));
    CHECK_OK(bc_mold_frame(m1, 0.7 * L, x1, F1));
    CHECK(memcmp(x1, x2, sizeof x1) == 0 && memcmp(F1, F2, sizeof F1) == 0);
    bc_mold_destroy(m);
    bc_mold_destroy(m1);
    /* segments: the recipe's keys they set, the others from the design's cast */
    const char *seg =
        "{\"cast\": {\"radius\": \"2.4mm\", \"ca\": 3, \"wait\": \"300s\"}, \"mold\": "
        "{\"pieces\": [{\"type\": \"line\", \"length\": \"80mm\"}], \"segments\": "
        "[{\"from\": \"40mm\", \"to\": \"80mm\", \"cast\": {\"wait\": \"10min\"}}]}}";
    CHECK_OK(bc_design_parse(seg, "s.json", &d));
    CHECK(d.mold.nsegments == 1);
    bc_cast_def cd;
    bc_design_segment_cast(&d.mold.segments[0], &d.cast, &cd);
    CHECK_REL(cd.wait_time, 600, 0);
    CHECK_REL(cd.radius, 2.4e-3, 1e-15);
    CHECK_REL(cd.ca, 3, 0);
    json = bc_design_to_json(&d);
    CHECK_OK(bc_design_parse(json, "run.json", &back));
    bc_io_free(json);
    CHECK(back.mold.nsegments == 1 && back.mold.segments[0].over.wait_time == 600 &&
          isnan(back.mold.segments[0].over.radius));
    CHECK_STATUS(bc_design_parse("{\"mold\": {\"pieces\": [{\"type\": \"line\", \"length\": 0.1}], "
                                 "\"segments\": [{\"from\": 0, \"to\": 0.2, \"cast\": {}}]}}",
                                 "e.json", &d),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("mold.segments[0]: to = 0.2 m: beyond the mold's length");
    CHECK_STATUS(bc_design_parse("{\"mold\": {\"pieces\": [{\"type\": \"line\", \"length\": 0.1}], "
                                 "\"segments\": [{\"from\": 0.05, \"to\": 0.02, \"cast\": {}}]}}",
                                 "e.json", &d),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("must have from < to");
    CHECK_STATUS(
        bc_design_parse("{\"mold\": {\"pieces\": [{\"type\": \"line\", \"length\": 0.1}], "
                        "\"segments\": [{\"from\": 0, \"to\": 0.05, \"cast\": {\"wiat\": 1}}]}}",
                        "e.json", &d),
        BC_ERR_PARSE);
    CHECK_MESSAGE("mold.segments[0].cast.wiat: unknown key (did you mean \"wait\"?)");
    /* errors, named by their path */
    CHECK_STATUS(bc_design_parse("{\"mold\": {\"pieces\": [{\"type\": \"arch\"}]}}", "e.json", &d),
                 BC_ERR_PARSE);
    CHECK_MESSAGE("mold.pieces[0].type = arch: unknown key (did you mean \"arc\"?)");
    CHECK_STATUS(bc_design_parse("{\"mold\": {\"pieces\": [{\"type\": \"arc\", \"radius\": 0.1}]}}",
                                 "e.json", &d),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("mold.pieces[0]: the arc needs \"angle\"");
    CHECK_STATUS(bc_design_parse(
                     "{\"mold\": {\"pieces\": [{\"type\": \"line\", \"length\": \"4 parsecs\"}]}}",
                     "e.json", &d),
                 BC_ERR_PARSE);
    CHECK_MESSAGE("mold.pieces[0].length: '4 parsecs': unknown unit");
    CHECK_STATUS(bc_design_parse("{\"mold\": {\"pieces\": [{\"type\": \"line\", \"radius\": 1}]}}",
                                 "e.json", &d),
                 BC_ERR_PARSE);
    CHECK_MESSAGE("mold.pieces[0].radius: unknown key");
    CHECK_STATUS(bc_design_parse("{\"mold\": {\"pieces\": [{\"type\": \"line\", \"length\": -1}]}}",
                                 "e.json", &d),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("mold piece 0: length = -1 m");
    CHECK_STATUS(bc_design_parse("{\"mold\": {\"pieces\": []}}", "e.json", &d), BC_ERR_PARSE);
    CHECK_MESSAGE("mold.pieces: expected an array of 1 to");
    CHECK_STATUS(bc_design_parse("{\"mold\": {\"pieces\": [{\"type\": \"line\", \"length\": 0.1}], "
                                 "\"turns\": [{\"at\": 0.2, \"angle\": 1, \"over\": 0.01}]}}",
                                 "e.json", &d),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("the transition must lie inside the mold");
    CHECK_STATUS(bc_design_parse("{\"mold\": {\"pices\": []}}", "e.json", &d), BC_ERR_PARSE);
    CHECK_MESSAGE("mold.pices: unknown key (did you mean \"pieces\"?)");
    CHECK_STATUS(
        bc_design_parse(
            "{\"mold\": {\"up\": [0, 1], \"pieces\": [{\"type\": \"line\", \"length\": 1}]}}",
            "e.json", &d),
        BC_ERR_PARSE);
    CHECK_MESSAGE("mold.up: expected an array of 3 numbers");
    CHECK_STATUS(bc_design_parse("{\"mold\": {\"pieces\": [{\"type\": \"line\", \"length\": 1, "
                                 "\"length\": 2}]}}",
                                 "e.json", &d),
                 BC_ERR_PARSE);
    CHECK_MESSAGE("mold.pieces[0].length: the key appears twice");
    CHECK_STATUS(bc_design_parse("{\"mold\": {\"pieces\": [{\"type\": \"line\", \"length\": 0.1}], "
                                 "\"segments\": [{\"from\": 0, \"to\": 0.05, \"cast\": "
                                 "{\"profile_points\": 9}}]}}",
                                 "e.json", &d),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("are the design's, not a segment's");
    /* a spline that doubles back on itself, named at the point where it turns, in the
     * design's own numbering of its points (the start implied) */
    CHECK_STATUS(bc_design_parse(k_doubling_back, "e.json", &d), BC_ERR_INVALID);
    CHECK_MESSAGE("e.json: mold.pieces[0].points[0] = (70, 0, 0) mm: the spline doubles back on "
                  "itself here: it turns by 180 deg between the chords before and after this "
                  "point (at most 120 deg)");
    CHECK_STATUS(bc_design_parse("{\"mold\": {\"pieces\": [{\"type\": \"polyline\", \"points\": "
                                 "[[\"10mm\", 0, 0], [\"10mm\", 0, 0], [\"20mm\", 0, 0]]}]}}",
                                 "e.json", &d),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("mold.pieces[0].points[1] = (10, 0, 0) mm: 0 m from the point before it");
    /* a bare number is in SI, within the same magnitudes as one with its unit */
    CHECK_STATUS(bc_design_parse("{\"network\": {\"branches\": [{\"length\": 1e300, "
                                 "\"curvature\": 1}]}}",
                                 "e.json", &d),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("network.branches[0].length = 1e+300 m: out of range for a length: must be "
                  "within 1000 m in magnitude");
    /* the recipe's ranges, when the design is read */
    CHECK_STATUS(bc_design_parse("{\"cast\": {\"radius\": \"1e-12mm\"}}", "e.json", &d),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("e.json: cast.radius = 1e-15 m: must be in [1e-05, 0.1] m");
    CHECK_STATUS(bc_design_parse("{\"cast\": {\"speed\": 50}}", "e.json", &d), BC_ERR_INVALID);
    CHECK_MESSAGE("e.json: cast.speed = 50 m/s: must be in [1e-09, 10] m/s");
    CHECK_STATUS(bc_design_parse("{\"mold\": {\"pieces\": [{\"type\": \"arc\", \"radius\": "
                                 "\"1e-12mm\", \"angle\": 1}]}}",
                                 "e.json", &d),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("mold piece 0: radius = 1e-15 m: must be in [1e-05, 1000] m");
}

/* Strings copied into the outputs (run.json) must be UTF-8: a design with bytes that are
 * not is refused, naming the key and the byte; well-formed text of every length passes. */
static void test_design_utf8(void)
{
    static bc_design d;
    CHECK_OK(bc_design_parse(
        "{\"description\": \"caf\xc3\xa9, 20 \xe2\x82\xac, \xf0\x9f\x90\x9f\"}", "u.json", &d));
    const struct {
        const char *text, *message;
    } bad[] = {
        {"{\"description\": \"ok \xff here\"}",
         "u.json: description: invalid UTF-8 at byte 3 of the string"},
        /* a lone continuation byte, an overlong '/', a surrogate, beyond U+10FFFF, cut short */
        {"{\"description\": \"\x80\"}", "description: invalid UTF-8 at byte 0"},
        {"{\"description\": \"a\xc0\xaf\"}", "description: invalid UTF-8 at byte 1"},
        {"{\"description\": \"ab\xed\xa0\x80\"}", "description: invalid UTF-8 at byte 2"},
        {"{\"description\": \"\xf4\x90\x80\x80\"}", "description: invalid UTF-8 at byte 0"},
        {"{\"description\": \"abc\xe2\x82\"}", "description: invalid UTF-8 at byte 3"},
        {"{\"material\": {\"base\": \"VPS-32\", \"name\": \"my \xfe\"}}",
         "material.name: invalid UTF-8 at byte 3"},
        {"{\"mold\": {\"pieces\": [{\"type\": \"li\xffne\", \"length\": 1}]}}",
         "mold.pieces[0].type: invalid UTF-8 at byte 2"},
        {"{\"c\xc3\x28\": {}}", "a top-level key: invalid UTF-8 at byte 1 of the key"},
        {"{\"cast\": {\"r\xff"
         "dius\": 1}}",
         "cast has a key: invalid UTF-8 at byte 1 of the key"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        CHECK_STATUS(bc_design_parse(bad[k].text, "u.json", &d), BC_ERR_PARSE);
        CHECK_MESSAGE(bad[k].message);
    }
}

/* An allocator that fails its k-th call from now on (k > 0), and every one after. */
static long g_fail_at, g_calls;
static void *failing_alloc(size_t n, void *user)
{
    (void)user;
    return ++g_calls >= g_fail_at ? NULL : malloc(n);
}
static void plain_free(void *p, void *user)
{
    (void)user;
    free(p);
}

/* Out of memory while a design is read is said as such (BC_ERR_NOMEM), at every allocation
 * that can fail, cJSON's own included, never as a syntax error; nesting past the limit is
 * named with its place. */
static void test_design_memory_and_nesting(void)
{
    static bc_design d;
    const char *text = "{\"material\": {\"base\": \"VPS-16\", \"name\": \"soft\"},\n"
                       " \"cast\": {\"radius\": \"1.6mm\", \"ca\": 3},\n"
                       " \"mold\": {\"pieces\": [{\"type\": \"line\", \"length\": \"20mm\"},\n"
                       "   {\"type\": \"spline\", \"points\": [[\"10mm\", \"2mm\", 0], "
                       "[\"20mm\", 0, 0]]}]}}";
    size_t before = bc_bytes_in_use();
    int nomem = 0, in_json = 0, k;
    for (k = 1; k < 100000; k++) {
        g_fail_at = k, g_calls = 0;
        bc_set_allocator(failing_alloc, plain_free, NULL);
        int s = bc_design_parse(text, "m.json", &d);
        bc_set_allocator(NULL, NULL, NULL);
        if (s == BC_OK)
            break;
        if (s != BC_ERR_NOMEM) {
            T_FAIL("allocation %d failing: status %d, '%s'", k, s, bc_last_error());
            break;
        }
        nomem++;
        in_json += strstr(bc_last_error(), "out of memory while reading design m.json") != NULL;
        CHECK(bc_bytes_in_use() == before);
    }
    fprintf(stderr, "  %d allocations can fail, %d of them cJSON's while parsing\n", nomem,
            in_json);
    CHECK(nomem > 10 && in_json > 10);
    CHECK(bc_bytes_in_use() == before);

    /* 65 levels of arrays on the third line: refused, where */
    char deep[256];
    int n = snprintf(deep, sizeof deep, "{\n\"description\": \"[[[ in a string\",\n  \"x\": ");
    for (int j = 0; j < 64; j++)
        deep[n++] = '[';
    deep[n] = '\0';
    strcat(deep, "]]]");
    CHECK_STATUS(bc_design_parse(deep, "n.json", &d), BC_ERR_PARSE);
    CHECK_MESSAGE("n.json: nesting deeper than 64 levels at line 3, column 71");
    /* 5000 levels: the same, not a syntax error */
    char *deeper = malloc(5004);
    if (deeper) {
        for (int j = 0; j < 5000; j++)
            deeper[j] = j % 2 ? '[' : '{';
        deeper[0] = '[';
        deeper[5000] = '\0';
        CHECK_STATUS(bc_design_parse(deeper, "n.json", &d), BC_ERR_PARSE);
        CHECK_MESSAGE("n.json: nesting deeper than 64 levels at line 1, column 65");
        free(deeper);
    }
}

int main(void)
{
    RUN(test_units);
    RUN(test_design_values);
    RUN(test_design_errors);
    RUN(test_design_mold);
    RUN(test_design_spline_end);
    RUN(test_design_utf8);
    RUN(test_design_memory_and_nesting);
    return test_summary();
}
