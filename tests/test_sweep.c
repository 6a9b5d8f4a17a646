/* Sweeps (sweep.h): the spec read and refused with messages naming the key path, the value
 * and the range; the Latin hypercube's property (McKay, Beckman and Conover 1979: each of the
 * N strata of each variable holds exactly one row), the grid's Cartesian product, the rows'
 * values a pure function of (spec, index); a small sweep of the free rod (Jones et al.,
 * Nature 599, 229, 2021, Fig. 3) whose every row is the direct library run of the same design
 * and options bit for bit, on one thread and on two; rows serialised and read back bit for
 * bit; the store's refusals (a second sweep, another spec, a row twice). */
#include "bubblecast/exp_bend.h"
#include "bubblecast/exp_rod.h"
#include "bubblecast/io.h"
#include "bubblecast/sweep.h"

#include "test.h"

#include <cjson/cJSON.h>
#include <stdint.h>
#include <unistd.h>

static bc_sweep_spec *parse(const char *text)
{
    bc_sweep_spec *s = NULL;
    int st = bc_sweep_spec_parse(text, "spec.json", NULL, &s);
    if (st)
        T_FAIL("spec refused: %s", bc_last_error());
    return s;
}

static void refused(const char *text, const char *fragment)
{
    bc_sweep_spec *s = NULL;
    int st = bc_sweep_spec_parse(text, "spec.json", NULL, &s);
    if (st == BC_OK) {
        T_FAIL("spec accepted, expected a message with '%s': %s", fragment, text);
        bc_sweep_spec_destroy(s);
        return;
    }
    CHECK(st == BC_ERR_INVALID || st == BC_ERR_PARSE || st == BC_ERR_IO);
    CHECK(s == NULL);
    CHECK_MESSAGE(fragment);
}

#define ROD_FREE "\"command\": \"rod\", \"options\": {\"scenario\": \"free\"}, "

static void test_spec_messages(void)
{
    refused("{" ROD_FREE "\"vary\": {\"cast.radus\": {\"from\": \"1mm\", \"to\": \"2mm\"}}, "
            "\"samples\": 3, \"outputs\": [\"tip_angle\"]}",
            "vary.cast.radus.from: cast.radus: unknown key (did you mean \"radius\"?)");
    refused("{" ROD_FREE "\"vary\": {\"cast.radius\": {\"from\": \"-1mm\", \"to\": \"2mm\"}}, "
            "\"samples\": 3, \"outputs\": [\"tip_angle\"]}",
            "vary.cast.radius.from: cast.radius = -0.001 m: must be finite and > 0");
    refused("{" ROD_FREE "\"vary\": {\"cast.radius\": {\"from\": \"1s\", \"to\": \"2mm\"}}, "
            "\"samples\": 3, \"outputs\": [\"tip_angle\"]}",
            "vary.cast.radius.from: cast.radius: '1s'");
    refused("{" ROD_FREE "\"vary\": {\"cast.radius\": {\"from\": \"3mm\", \"to\": \"2mm\"}}, "
            "\"samples\": 3, \"outputs\": [\"tip_angle\"]}",
            "vary.cast.radius: from = 0.003 m, to = 0.002 m: need from < to");
    refused("{" ROD_FREE "\"vary\": {\"options.length\": {\"from\": \"1mm\", \"to\": \"2mm\", "
            "\"lg\": true}}, \"samples\": 3, \"outputs\": [\"tip_angle\"]}",
            "vary.options.length.lg: unknown key (did you mean \"log\"?)");
    refused("{" ROD_FREE "\"vary\": {\"options.lenght\": {\"from\": \"1mm\", \"to\": \"2mm\"}}, "
            "\"samples\": 3, \"outputs\": [\"tip_angle\"]}",
            "vary.options.lenght.from: rod: unknown option '--lenght'");
    refused("{" ROD_FREE "\"vary\": {\"material\": [\"VPS-08\", \"VPS-99\"]}, \"samples\": 3, "
            "\"outputs\": [\"tip_angle\"]}",
            "vary.material[1]: ");
    refused("{" ROD_FREE "\"vary\": {\"material\": [\"VPS-08\"]}, \"samples\": 0, "
            "\"outputs\": [\"tip_angle\"]}",
            "samples = 0: must be a whole number in [1, 10000000]");
    refused("{" ROD_FREE "\"vary\": {\"material\": [\"VPS-08\"]}, \"samples\": 2.5, "
            "\"outputs\": [\"tip_angle\"]}",
            "samples = 2.5");
    refused("{" ROD_FREE "\"vary\": {\"material\": [\"VPS-08\"]}, \"samples\": 3, "
            "\"outputs\": [\"tip_angel\"]}",
            "outputs[0] = 'tip_angel': not a key of the rod's JSON (did you mean \"tip_angle\"?)");
    refused("{" ROD_FREE "\"vary\": {\"material\": [\"VPS-08\"]}, \"samples\": 3, "
            "\"outputs\": [{\"key\": \"force\", \"at\": \"-1kPa\"}]}",
            "outputs[0].at = -1000 Pa: must be within [0, 1e+08] Pa");
    refused("{" ROD_FREE "\"vary\": {\"material\": [\"VPS-08\"]}, \"samples\": 3, "
            "\"outputs\": [\"stats.seconds\"]}",
            "a wall time");
    refused("{" ROD_FREE "\"vary\": {\"material\": [\"VPS-08\"]}, \"method\": \"grd\", "
            "\"outputs\": [\"tip_angle\"]}",
            "method = 'grd': must be grid, lhs, random or rows (did you mean \"grid\"?)");
    refused("{" ROD_FREE "\"vary\": {\"cast.radius\": {\"from\": \"1mm\", \"to\": \"2mm\"}}, "
            "\"method\": \"grid\", \"outputs\": [\"tip_angle\"]}",
            "vary.cast.radius: a range of a grid needs \"points\"");
    refused("{" ROD_FREE "\"vary\": {\"cast.radius\": {\"from\": \"1mm\", \"to\": \"2mm\"}}, "
            "\"rows\": [[\"1.5mm\"], [\"3mm\"]], \"outputs\": [\"tip_angle\"]}",
            "rows[1][0] (cast.radius) = 0.003 m: must be within the range [0.001, 0.002] m");
    refused("{\"command\": \"rod\", \"options\": {\"scenario\": \"blok\"}, \"vary\": "
            "{\"material\": [\"VPS-08\"]}, \"samples\": 3, \"outputs\": [\"tip_angle\"]}",
            "options: --scenario 'blok': must be free, block, hang, pull or lift");
    refused("{\"command\": \"rods\", \"vary\": {\"material\": [\"VPS-08\"]}, \"samples\": 3, "
            "\"outputs\": [\"tip_angle\"]}",
            "command = 'rods': must be rod, bend, cast or design (did you mean \"rod\"?)");
    refused("{" ROD_FREE "\"vary\": {\"material\": [\"VPS-08\"]}, \"sample\": 3, "
            "\"outputs\": [\"tip_angle\"]}",
            "sample: unknown key (did you mean \"samples\"?)");
    refused("{\"base\": {\"cast\": {\"ca\": -3}}, " ROD_FREE "\"vary\": {\"material\": "
            "[\"VPS-08\"]}, \"samples\": 3, \"outputs\": [\"tip_angle\"]}",
            "base: cast.ca = -3: must be finite and > 0");
    refused("{" ROD_FREE "\"vary\": {\"material\": [\"VPS-08\"]}, // a comment\n"
            "\"samples\": 3,, \"outputs\": [\"tip_angle\"]}",
            "spec.json:2:15: JSON syntax error");
    refused("{\"command\": \"cast\", \"vary\": {\"options.length\": [\"1mm\"]}, \"samples\": 3, "
            "\"outputs\": [\"h_f\"]}",
            "vary.options.length: the cast takes no options");
    refused("{\"command\": \"design\", \"vary\": {\"material\": [\"VPS-08\"]}, \"samples\": 3, "
            "\"outputs\": [\"feasible\"]}",
            "base: the design program needs a design with a \"goal\"");
    /* a valid one, its columns named with their SI units */
    bc_sweep_spec *s = parse("{" ROD_FREE "\"vary\": {\"cast.radius\": {\"from\": \"1mm\", "
                             "\"to\": \"2mm\"}, \"material\": [\"VPS-08\", \"VPS-16\"], "
                             "\"options.pressure\": [\"10kPa\", \"20kPa\"]}, \"samples\": 4, "
                             "\"outputs\": [\"tip_angle\", {\"key\": \"tip_angle\", \"at\": "
                             "\"10kPa\"}]}");
    if (!s)
        return;
    bc_sweep_variable v;
    CHECK_OK(bc_sweep_spec_variable(s, 0, &v));
    CHECK(strcmp(v.column, "cast_radius_m") == 0 && v.continuous && !v.categorical);
    CHECK_OK(bc_sweep_spec_variable(s, 1, &v));
    CHECK(strcmp(v.column, "material") == 0 && v.categorical && v.count == 2);
    CHECK_OK(bc_sweep_spec_variable(s, 2, &v));
    CHECK(strcmp(v.column, "options_pressure_Pa") == 0 && !v.categorical);
    CHECK(strcmp(bc_sweep_spec_output(s, 1), "tip_angle_at_10000Pa") == 0);
    CHECK(bc_sweep_spec_detect(bc_sweep_spec_text(s)));
    /* a material's key varied on a base that names no material: the default material's */
    bc_sweep_spec *m = parse("{\"command\": \"cast\", \"vary\": {\"material.mu0\": "
                             "{\"from\": \"5 Pa s\", \"to\": \"20 Pa s\"}}, \"samples\": 2, "
                             "\"outputs\": [\"h_f\"]}");
    if (m) {
        bc_sweep_row row;
        CHECK_OK(bc_sweep_row_init(m, &row));
        CHECK_OK(bc_sweep_run_row(m, 1, &row));
        CHECK(row.status == BC_SWEEP_OK && row.output[0] > 0);
        bc_sweep_row_free(&row);
        bc_sweep_spec_destroy(m);
    }
    CHECK(!bc_sweep_spec_detect("{\"cast\": {\"radius\": \"1mm\"}}"));
    bc_sweep_spec_destroy(s);
}

/* Each of the N strata of each continuous variable holds one row; a list's values as
 * evenly as N allows; every value within its range (log ranges in ln). */
static void test_lhs_strata(void)
{
    enum { N = 97 };
    bc_sweep_spec *s = parse("{" ROD_FREE "\"vary\": {\"cast.radius\": {\"from\": \"1mm\", "
                             "\"to\": \"4mm\"}, \"options.length\": {\"from\": \"20mm\", \"to\": "
                             "\"100mm\", \"log\": true}, \"material\": [\"VPS-08\", \"VPS-16\", "
                             "\"VPS-32\"]}, \"method\": \"lhs\", \"samples\": 97, \"seed\": 11, "
                             "\"outputs\": [\"tip_angle\"]}");
    if (!s)
        return;
    CHECK(bc_sweep_spec_samples(s) == N);
    int hit[2][N] = {{0}}, cat[3] = {0};
    for (long i = 0; i < N; i++) {
        double v[3];
        CHECK_OK(bc_sweep_sample(s, i, v));
        double f0 = (v[0] - 1e-3) / 3e-3, f1 = log(v[1] / 20e-3) / log(5.0);
        CHECK(f0 >= 0 && f0 < 1 && f1 >= 0 && f1 < 1);
        int a = (int)(f0 * N), b = (int)(f1 * N);
        if (a >= 0 && a < N)
            hit[0][a]++;
        if (b >= 0 && b < N)
            hit[1][b]++;
        CHECK(v[2] == 0 || v[2] == 1 || v[2] == 2);
        cat[(int)v[2] % 3]++;
    }
    for (int k = 0; k < N; k++) {
        if (hit[0][k] != 1 || hit[1][k] != 1)
            T_FAIL("stratum %d holds %d and %d rows, not 1 and 1", k, hit[0][k], hit[1][k]);
    }
    for (int j = 0; j < 3; j++)
        CHECK(cat[j] == N / 3 || cat[j] == N / 3 + 1);
    CHECK_STATUS(bc_sweep_sample(s, N, (double[3]){0}), BC_ERR_INVALID);
    CHECK_STATUS(bc_sweep_sample(s, -1, (double[3]){0}), BC_ERR_INVALID);
    bc_sweep_spec_destroy(s);
}

/* The grid is the Cartesian product, the last variable fastest, the range's ends exact. */
static void test_grid_product(void)
{
    bc_sweep_spec *s =
        parse("{" ROD_FREE "\"vary\": {\"material\": [\"VPS-08\", \"VPS-16\", "
              "\"VPS-32\"], \"cast.radius\": {\"from\": \"1mm\", \"to\": \"2.385mm\","
              " \"points\": 4}}, \"method\": \"grid\", \"outputs\": "
              "[\"tip_angle\"]}");
    if (!s)
        return;
    CHECK(bc_sweep_spec_samples(s) == 12);
    for (long i = 0; i < 12; i++) {
        double v[2];
        CHECK_OK(bc_sweep_sample(s, i, v));
        CHECK(v[0] == (double)(i / 4));
        double want = i % 4 == 3 ? 2.385e-3 : 1e-3 + (2.385e-3 - 1e-3) * (double)(i % 4) / 3.0;
        if (i % 4 == 0)
            want = 1e-3;
        CHECK(v[1] == want);
    }
    bc_sweep_spec_destroy(s);
}

/* The values are a function of (spec, index): the same from two parses, in any order; the
 * seed changes them; random draws lie in their ranges. */
static void test_determinism(void)
{
    const char *text = "{" ROD_FREE "\"vary\": {\"cast.radius\": {\"from\": \"1mm\", \"to\": "
                       "\"4mm\"}, \"options.length\": {\"from\": \"20mm\", \"to\": \"100mm\", "
                       "\"log\": true}, \"cast.ca\": [1, 3, 10]}, \"method\": \"%s\", "
                       "\"samples\": 50, \"seed\": %d, \"outputs\": [\"tip_angle\"]}";
    const char *methods[] = {"lhs", "random"};
    for (int m = 0; m < 2; m++) {
        char a[1024], b[1024];
        snprintf(a, sizeof a, text, methods[m], 11);
        snprintf(b, sizeof b, text, methods[m], 12);
        bc_sweep_spec *s1 = parse(a), *s2 = parse(a), *s3 = parse(b);
        if (!s1 || !s2 || !s3) {
            bc_sweep_spec_destroy(s1), bc_sweep_spec_destroy(s2), bc_sweep_spec_destroy(s3);
            return;
        }
        CHECK(strcmp(bc_sweep_spec_hash(s1), bc_sweep_spec_hash(s2)) == 0);
        CHECK(strcmp(bc_sweep_spec_hash(s1), bc_sweep_spec_hash(s3)) != 0);
        int differ = 0;
        for (long i = 49; i >= 0; i--) {
            double v1[3], v2[3], v3[3];
            CHECK_OK(bc_sweep_sample(s1, i, v1));
            CHECK_OK(bc_sweep_sample(s2, 49 - (49 - i), v2));
            CHECK_OK(bc_sweep_sample(s3, i, v3));
            CHECK(memcmp(v1, v2, sizeof v1) == 0);
            differ += v1[0] != v3[0];
            CHECK(v1[0] >= 1e-3 && v1[0] <= 4e-3 && v1[1] >= 20e-3 && v1[1] <= 100e-3);
            CHECK(v1[2] == 0 || v1[2] == 1 || v1[2] == 2);
        }
        CHECK(differ > 40);
        bc_sweep_spec_destroy(s1), bc_sweep_spec_destroy(s2), bc_sweep_spec_destroy(s3);
    }
}

typedef struct collected {
    int n;
    long sample[64];
    int status[64];
    double out[64][3];
} collected;

static int keep(const bc_sweep_row *row, void *user)
{
    collected *c = user;
    if (c->n < 64) {
        c->sample[c->n] = row->sample;
        c->status[c->n] = row->status;
        memcpy(c->out[c->n], row->output, sizeof(double) * 3);
        c->n++;
    }
    return 0;
}

static const char k_free[] =
    "{\"base\": {\"cast\": {\"radius\": \"1.6mm\", \"ca\": 3}}, \"command\": \"rod\", "
    "\"options\": {\"scenario\": \"free\", \"pressure\": \"0:8kPa:5\", \"length\": \"40mm\", "
    "\"nodes\": 30}, \"vary\": {\"material\": [\"VPS-08\", \"VPS-16\", \"VPS-32\"], "
    "\"cast.radius\": {\"from\": \"1.2mm\", \"to\": \"2.4mm\", \"points\": 4}}, "
    "\"method\": \"grid\", \"outputs\": [\"tip_angle\", {\"key\": \"kappa_n\", \"at\": "
    "\"4kPa\"}, \"section.h_f\"]}";

/* The array's element at the last point, or at P, of a result's JSON. */
static double element(const cJSON *j, const char *key, double p)
{
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(j, key);
    const cJSON *ps = cJSON_GetObjectItemCaseSensitive(j, "pressure");
    int n = cJSON_GetArraySize(a);
    if (p < 0)
        return cJSON_GetArrayItem(a, n - 1)->valuedouble;
    for (int k = 0; k < n; k++)
        if (cJSON_GetArrayItem(ps, k)->valuedouble == p)
            return cJSON_GetArrayItem(a, k)->valuedouble;
    return NAN;
}

/* 12 rows of the free rod: each the direct library run of its design and options, bit for
 * bit, whether one thread computes them or two. */
static void test_small_sweep(void)
{
    bc_sweep_spec *s = parse(k_free);
    if (!s)
        return;
    CHECK(bc_sweep_spec_samples(s) == 12);
    collected c1 = {0}, c2 = {0};
    bc_sweep_def def;
    bc_sweep_def_init(&def);
    def.spec = s;
    def.on_row = keep;
    def.user = &c1;
    bc_sweep_stats st;
    CHECK_OK(bc_sweep_run(&def, NULL, &st));
    CHECK(st.rows == 12 && st.ok == 12 && c1.n == 12);
    def.threads = 2;
    def.user = &c2;
    CHECK_OK(bc_sweep_run(&def, NULL, &st));
    CHECK(c2.n == 12);
    static const char *const mats[] = {"VPS-08", "VPS-16", "VPS-32"};
    bc_design *d = malloc(sizeof *d);
    for (int r = 0; r < c1.n; r++) {
        long i = c1.sample[r];
        int q = -1;
        for (int k = 0; k < c2.n; k++)
            if (c2.sample[k] == i)
                q = k;
        CHECK(q >= 0 && memcmp(c1.out[r], c2.out[q], sizeof c1.out[r]) == 0);
        /* the direct run: the design and options written out by hand */
        double v[2];
        CHECK_OK(bc_sweep_sample(s, i, v));
        char text[512];
        snprintf(text, sizeof text,
                 "{\"cast\": {\"radius\": %.17g, \"ca\": 3}, "
                 "\"material\": \"%s\"}",
                 v[1], mats[(int)v[0]]);
        CHECK_OK(bc_design_parse(text, "direct", d));
        bc_exp_rod_def rd;
        bc_exp_rod_def_init(&rd);
        CHECK_OK(bc_exp_rod_def_from_json("{\"scenario\": \"free\", \"pressure\": \"0:8kPa:5\", "
                                          "\"length\": \"40mm\", \"nodes\": 30}",
                                          &rd));
        rd.design = d;
        bc_exp_rod_result *res = NULL;
        CHECK_OK(bc_exp_rod_run(&rd, NULL, &res));
        char *json = res ? bc_exp_rod_json(res) : NULL;
        cJSON *j = json ? cJSON_Parse(json) : NULL;
        if (j) {
            double want[3] = {element(j, "tip_angle", -1), element(j, "kappa_n", 4e3),
                              cJSON_GetObjectItemCaseSensitive(
                                  cJSON_GetObjectItemCaseSensitive(j, "section"), "h_f")
                                  ->valuedouble};
            if (memcmp(want, c1.out[r], sizeof want) != 0)
                T_FAIL("row %ld: %.17g %.17g %.17g, the direct run %.17g %.17g %.17g", i,
                       c1.out[r][0], c1.out[r][1], c1.out[r][2], want[0], want[1], want[2]);
            CHECK(want[0] > 1e-3); /* it bends */
        } else {
            T_FAIL("row %ld: no direct result", i);
        }
        cJSON_Delete(j);
        bc_io_free(json);
        bc_exp_rod_destroy(res);
    }
    free(d);
    /* the shards of two ranks are the whole, each row once */
    collected c3 = {0};
    def.threads = 1;
    def.user = &c3;
    def.size = 2;
    for (def.rank = 0; def.rank < 2; def.rank++)
        CHECK_OK(bc_sweep_run(&def, NULL, &st));
    CHECK(c3.n == 12);
    int seen[12] = {0};
    for (int k = 0; k < c3.n; k++)
        if (c3.sample[k] >= 0 && c3.sample[k] < 12)
            seen[c3.sample[k]]++;
    for (int k = 0; k < 12; k++)
        CHECK(seen[k] == 1);
    def.rank = 2;
    CHECK_STATUS(bc_sweep_run(&def, NULL, &st), BC_ERR_INVALID);
    bc_sweep_spec_destroy(s);
}

/* A row whose values the command refuses together is invalid with the message; the sweep
 * goes on. */
static void test_row_status(void)
{
    bc_sweep_spec *s =
        parse("{\"command\": \"rod\", \"options\": {\"scenario\": \"free\", \"hf\": \"165um\", "
              "\"pressure\": \"10kPa\", \"nodes\": 20}, \"vary\": {\"cast.radius\": {\"from\": "
              "\"0.1mm\", \"to\": \"2mm\"}}, \"rows\": [[\"1.6mm\"], [\"0.12mm\"]], \"outputs\": "
              "[\"tip_angle\", \"section.radius\"]}");
    if (!s)
        return;
    bc_sweep_row row;
    CHECK_OK(bc_sweep_row_init(s, &row));
    CHECK_OK(bc_sweep_run_row(s, 0, &row));
    CHECK(row.status == BC_SWEEP_OK && isfinite(row.output[0]) && row.output[1] == 1.6e-3);
    CHECK_OK(bc_sweep_run_row(s, 1, &row));
    CHECK(row.status == BC_SWEEP_INVALID);
    CHECK(row.message[0] != '\0');
    fprintf(stderr, "  the invalid row: %s\n", row.message);
    CHECK(isnan(row.output[0]));
    /* serialised and read back bit for bit, NaN as null */
    {
        /* a soft actuator blocked at its tip that tips over before 15 kPa: a physical stop,
         * the row ok with the reason in its message and the force of the last stable point,
         * nothing at 15 kPa */
        bc_sweep_spec *f = parse(
            "{\"base\": {\"material\": \"VPS-08\", \"cast\": {\"radius\": "
            "\"1.6mm\", \"ca\": 3}}, \"command\": \"rod\", \"options\": {\"scenario\": "
            "\"block\", \"pressure\": \"0:15kPa:4\"}, \"vary\": {\"cast.radius\": {\"from\": "
            "\"1mm\", \"to\": \"2.4mm\"}, \"options.length\": {\"from\": \"20mm\", \"to\": "
            "\"80mm\"}, \"options.hf\": {\"from\": \"130um\", \"to\": \"273um\"}}, "
            "\"rows\": [[0.0012415494691025706, 0.043254859291464165, 0.0001450129523660212]], "
            "\"outputs\": [\"force\", {\"key\": \"force\", \"at\": \"15kPa\"}]}");
        bc_sweep_row fr;
        if (f && bc_sweep_row_init(f, &fr) == BC_OK) {
            CHECK_OK(bc_sweep_run_row(f, 0, &fr));
            CHECK(fr.status == BC_SWEEP_OK);
            CHECK(strstr(fr.message, "tips over") != NULL);
            CHECK(isfinite(fr.output[0]) && fr.output[0] > 0); /* the last stable point's */
            CHECK(isnan(fr.output[1]));                        /* 15 kPa was not reached */
            fprintf(stderr, "  the stopped row: force %.6g N; %.120s\n", fr.output[0], fr.message);
            bc_sweep_row_free(&fr);
        }
        bc_sweep_spec_destroy(f);
        /* a free rod whose coils its 100 segments do not resolve (0.58 mm tube, 149 mm long,
         * to 41.8 kPa traced in 21 points): the trace fails; the row is failed, with the
         * solver's message, and the outputs it had */
        f = parse("{\"base\": {\"material\": \"VPS-16\", \"cast\": {\"radius\": "
                  "\"0.58162418129831606mm\", \"ca\": 3}}, \"command\": \"rod\", "
                  "\"options\": {\"scenario\": \"free\", \"mode\": \"trace\", "
                  "\"pressure\": \"0:41.829941525341297kPa:21\", "
                  "\"hf\": \"68.456795261022734um\"}, "
                  "\"vary\": {\"options.length\": {\"from\": \"20mm\", \"to\": \"400mm\"}}, "
                  "\"rows\": [[0.14904712920406149]], \"outputs\": [\"tip_angle\"]}");
        if (f && bc_sweep_row_init(f, &fr) == BC_OK) {
            CHECK_OK(bc_sweep_run_row(f, 0, &fr));
            CHECK(fr.status == BC_SWEEP_FAILED);
            CHECK(strstr(fr.message, "BC_ERR_NO_CONVERGENCE") != NULL);
            fprintf(stderr, "  the failed row: %.160s\n", fr.message);
            bc_sweep_row_free(&fr);
        }
        bc_sweep_spec_destroy(f);
    }
    CHECK_OK(bc_sweep_run_row(s, 0, &row));
    char *line = bc_sweep_row_json(s, &row);
    CHECK(line && !strchr(line, '\n'));
    bc_sweep_row back;
    CHECK_OK(bc_sweep_row_init(s, &back));
    if (line) {
        CHECK_OK(bc_sweep_row_parse(s, line, &back));
        CHECK(back.sample == 0 && back.status == row.status);
        CHECK(memcmp(back.output, row.output, 2 * sizeof(double)) == 0);
        CHECK(memcmp(back.value, row.value, sizeof(double)) == 0);
    }
    bc_io_free(line);
    row.output[1] = NAN;
    row.sample = 1;
    snprintf(row.message, sizeof row.message, "a \"quoted\" word, and a comma");
    line = bc_sweep_row_json(s, &row);
    CHECK(line && strstr(line, "null"));
    if (line) {
        CHECK_OK(bc_sweep_row_parse(s, line, &back));
        CHECK(isnan(back.output[1]) && strcmp(back.message, row.message) == 0);
    }
    bc_io_free(line);
    CHECK_STATUS(bc_sweep_row_parse(s,
                                    "{\"sample\": 5, \"status\": \"ok\", \"message\": \"\", "
                                    "\"values\": [0.001], \"outputs\": [1, 2]}",
                                    &back),
                 BC_ERR_PARSE);
    CHECK_MESSAGE("\"sample\": expected a whole number in [0, 1]");
    CHECK_STATUS(bc_sweep_row_parse(s,
                                    "{\"sample\": 1, \"status\": \"fine\", \"message\": \"\", "
                                    "\"values\": [0.001], \"outputs\": [1, 2]}",
                                    &back),
                 BC_ERR_PARSE);
    CHECK_STATUS(bc_sweep_row_parse(s,
                                    "{\"sample\": 1, \"status\": \"ok\", \"message\": \"\", "
                                    "\"values\": [0.001], \"outputs\": [1]}",
                                    &back),
                 BC_ERR_PARSE);
    bc_sweep_row_free(&back);
    bc_sweep_row_free(&row);
    bc_sweep_spec_destroy(s);
}

/* The store: a row once, a second sweep refused without resume, another spec refused on
 * resume, the rows held found again. */
static void test_store(void)
{
    char dir[] = "/tmp/bc_sweep_storeXXXXXX";
    if (!mkdtemp(dir)) {
        T_FAIL("mkdtemp");
        return;
    }
    char path[256];
    snprintf(path, sizeof path, "%s/results.sqlite", dir);
    bc_sweep_spec *s = parse(k_free);
    bc_sweep_spec *other = parse("{" ROD_FREE "\"vary\": {\"material\": [\"VPS-08\"]}, "
                                 "\"samples\": 3, \"outputs\": [\"tip_angle\"]}");
    if (!s || !other) {
        bc_sweep_spec_destroy(s), bc_sweep_spec_destroy(other);
        return;
    }
    bc_sweep_store *st = NULL;
    CHECK_STATUS(bc_sweep_store_open(path, s, true, &st), BC_ERR_IO);
    CHECK_OK(bc_sweep_store_open(path, s, false, &st));
    bc_sweep_row row;
    CHECK_OK(bc_sweep_row_init(s, &row));
    CHECK_OK(bc_sweep_run_row(s, 5, &row));
    CHECK_OK(bc_sweep_store_insert(st, &row));
    CHECK_STATUS(bc_sweep_store_insert(st, &row), BC_ERR_INVALID);
    CHECK_MESSAGE("row 5 is held already");
    CHECK_OK(bc_sweep_run_row(s, 2, &row));
    char *line = bc_sweep_row_json(s, &row);
    CHECK_OK(bc_sweep_store_insert_json(st, line));
    bc_io_free(line);
    bc_sweep_store_close(st);
    st = NULL;
    CHECK_STATUS(bc_sweep_store_open(path, s, false, &st), BC_ERR_IO);
    CHECK_MESSAGE("already holds a sweep");
    CHECK_STATUS(bc_sweep_store_open(path, other, true, &st), BC_ERR_INVALID);
    CHECK_MESSAGE("made by another spec");
    CHECK_OK(bc_sweep_store_open(path, s, true, &st));
    unsigned char done[12];
    long count = 0;
    CHECK_OK(bc_sweep_store_done(st, done, &count));
    CHECK(count == 2 && done[2] && done[5] && !done[0]);
    char csv[256];
    snprintf(csv, sizeof csv, "%s/results.csv", dir);
    FILE *f = fopen(csv, "w+");
    if (f) {
        CHECK_OK(bc_sweep_store_csv(st, f));
        rewind(f);
        char header[512] = "", first[512] = "";
        CHECK(fgets(header, sizeof header, f) != NULL);
        CHECK(fgets(first, sizeof first, f) != NULL);
        CHECK(strcmp(header, "sample,material,cast_radius_m,tip_angle,kappa_n_at_4000Pa,"
                             "section_h_f,status,message\n") == 0);
        CHECK(strncmp(first, "2,VPS-08,", 9) == 0);
        fclose(f);
        remove(csv);
    }
    bc_sweep_store_close(st);
    bc_sweep_row_free(&row);
    char wal[300];
    snprintf(wal, sizeof wal, "%s-wal", path);
    remove(wal);
    snprintf(wal, sizeof wal, "%s-shm", path);
    remove(wal);
    remove(path);
    rmdir(dir);
    bc_sweep_spec_destroy(s);
    bc_sweep_spec_destroy(other);
}

/* The optimiser (NLopt's COBYLA over the continuous variables): the membrane h_f of a cast
 * grows with the waiting time (Eq. 2: less time to drain before the cure), so the largest
 * h_f below 150 um is the cast whose wait inverts Eq. 2 for 150 um, the waiting time the
 * bend's --hf finds (bc_bend_input_build). The constraint is active there: the optimum
 * meets it within COBYLA's tolerance (1e-7 of the range in the wait, ~1e-6 in h_f), is at
 * least as good as the sweep's best feasible row, and is the same on a second run. */
static void test_optimise(void)
{
    const char *text =
        "{\"base\": {\"material\": \"VPS-32\", \"cast\": {\"radius\": \"2.4mm\", "
        "\"inject_at\": \"60s\"}}, \"command\": \"cast\", \"vary\": {\"cast.wait\": "
        "{\"from\": \"100s\", \"to\": \"800s\"}}, \"method\": \"lhs\", \"samples\": 8, "
        "\"seed\": 2, \"outputs\": [\"h_f\", \"h_i\"], \"optimise\": {\"maximise\": \"h_f\", "
        "\"subject_to\": {\"h_f\": {\"max\": 150e-6}}, \"evaluations\": 200, "
        "\"tolerance\": 1e-9}}";
    bc_sweep_spec *s = parse(text);
    if (!s)
        return;
    CHECK(bc_sweep_spec_optimises(s) && bc_sweep_spec_maximises(s));
    bc_sweep_row row;
    CHECK_OK(bc_sweep_row_init(s, &row));
    double best = -1;
    for (long i = 0; i < 8; i++) {
        double f;
        CHECK_OK(bc_sweep_run_row(s, i, &row));
        if (bc_sweep_row_feasible(s, &row, &f) && f > best)
            best = f;
    }
    bc_sweep_optimum a, b;
    CHECK_OK(bc_sweep_optimise(s, NULL, NULL, &a));
    CHECK_OK(bc_sweep_optimise(s, NULL, NULL, &b));
    CHECK(a.feasible && a.evaluations > 3 && a.evaluations <= 200);
    CHECK(a.objective >= best);
    CHECK(a.objective <= 150e-6);
    CHECK_REL(a.objective, 150e-6, 1e-5);
    CHECK(memcmp(a.row.value, b.row.value, sizeof(double)) == 0 && a.objective == b.objective);
    /* the waiting time Eq. 2's inversion gives for 150 um */
    static bc_design d;
    CHECK_OK(bc_design_parse("{\"material\": \"VPS-32\", \"cast\": {\"radius\": \"2.4mm\", "
                             "\"inject_at\": \"60s\"}}",
                             "d", &d));
    bc_section_setup sec;
    bc_section_setup_init(&sec);
    sec.h_f_target = 150e-6;
    bc_bend_input in;
    CHECK_OK(bc_bend_input_build(&sec, &d.cast, &in));
    CHECK_REL(a.row.value[0], in.recipe.wait_time, 1e-4);
    bc_bend_input_free(&in);
    /* its design file casts the optimum */
    char *design = NULL, *options = NULL;
    CHECK_OK(bc_sweep_design_of(s, a.row.value, &design, &options));
    CHECK(design && strstr(design, "\"wait\"") != NULL);
    bc_io_free(design);
    bc_io_free(options);
    bc_sweep_optimum_free(&a);
    bc_sweep_optimum_free(&b);
    bc_sweep_row_free(&row);
    bc_sweep_spec_destroy(s);
    /* what the optimiser's section refuses */
    refused("{\"command\": \"cast\", \"vary\": {\"cast.wait\": {\"from\": \"100s\", \"to\": "
            "\"800s\"}}, \"samples\": 2, \"outputs\": [\"h_f\"], \"optimise\": {\"maximise\": "
            "\"h_g\"}}",
            "optimise.maximise = 'h_g': not one of the outputs (h_f)");
    refused("{\"command\": \"cast\", \"vary\": {\"cast.wait\": {\"from\": \"100s\", \"to\": "
            "\"800s\"}}, \"samples\": 2, \"outputs\": [\"h_f\"], \"optimise\": {\"maximise\": "
            "\"h_f\", \"minimise\": \"h_f\"}}",
            "give one of");
    refused("{\"command\": \"cast\", \"vary\": {\"material\": [\"VPS-16\", \"VPS-32\"]}, "
            "\"samples\": 2, \"outputs\": [\"h_f\"], \"optimise\": {\"maximise\": \"h_f\"}}",
            "no continuous variable");
    refused("{\"command\": \"cast\", \"vary\": {\"cast.wait\": {\"from\": \"100s\", \"to\": "
            "\"800s\"}}, \"samples\": 2, \"outputs\": [\"h_f\"], \"optimise\": {\"maximise\": "
            "\"h_f\", \"subject_to\": {\"h_f\": {\"below\": 1}}}}",
            "optimise.subject_to.h_f.below: unknown key (min or max)");
    refused("{\"command\": \"cast\", \"vary\": {\"cast.wait\": {\"from\": \"100s\", \"to\": "
            "\"800s\"}}, \"samples\": 2, \"outputs\": [\"h_f\"], \"optimise\": {\"maximize\": "
            "\"h_f\"}}",
            "optimise.maximize: unknown key");
}

int main(void)
{
    RUN(test_optimise);
    RUN(test_spec_messages);
    RUN(test_lhs_strata);
    RUN(test_grid_product);
    RUN(test_determinism);
    RUN(test_small_sweep);
    RUN(test_row_status);
    RUN(test_store);
    return test_summary();
}
