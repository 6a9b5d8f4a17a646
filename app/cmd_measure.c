/* bubblecast measure section|centerline IMAGE --scale S: measurements from photographs (a cut
 * cross-section's wall profile, a bent actuator's centerline). Parses the options, calls
 * bc_exp_measure_*_run, prints and writes the results; the measuring is the library's. */
#include "cli.h"
#include "commands.h"

#include "bubblecast/exp_measure.h"
#include "bubblecast/io.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *out)
{
    fprintf(out,
            "usage: bubblecast measure section IMAGE --scale S [--top thinnest|up]\n"
            "                          [--points N] [--format table|json|csv] [--out DIR]\n"
            "       bubblecast measure centerline IMAGE --scale S\n"
            "                          [--clamp left|right|top|bottom] [--hanging]\n"
            "                          [--window W] [--format table|json|csv] [--out DIR]\n\n"
            "Measures a photograph (PNG, JPEG, TIFF, BMP, PNM; the elastomer darker or lighter\n"
            "than the background, found from the picture's border, which must be background).\n\n"
            "section: a cut cross-section of an actuator, a disc with a void near its top. The\n"
            "  outer circle (centre, radius R: a least-squares fit to the outer boundary), the\n"
            "  void's outline, and the wall's thickness h(psi) along the rays from the centre,\n"
            "  psi from the top, both halves averaged; h_f = h(0). The top is the thinnest\n"
            "  wall's direction (toward the void's centroid) or, with --top up, the picture's up.\n"
            "  --format csv prints the profile as `bubblecast bend --profile` reads it.\n"
            "centerline: a bent actuator (a tube with a rounded free end) on a contrasting\n"
            "  background: its skeleton (thinning, spurs left out) from the clamped end to one\n"
            "  tube radius before the tip (the rounded end's centre), its length (and the\n"
            "  length to the tip, one radius more), its curvature along s and mean curvature,\n"
            "  its tip angle (between the clamp's and the end's tangents); --hanging adds the\n"
            "  end's depth below the clamp point and the end-to-end distance.\n\n"
            "options:\n"
            "  --scale S          the picture's scale: 200px/mm, 2e5px/m or 5um/px (needed)\n"
            "  --top T            section: thinnest (default) or up\n"
            "  --points N         section: samples of h(psi) from 0 to 180 deg (default 181)\n"
            "  --clamp SIDE       centerline: the side the clamp is on (default left)\n"
            "  --hanging          centerline: also the hanging depth and end-to-end distance\n"
            "  --window W         centerline: the curvature's smoothing half-width (default\n"
            "                     the tube's radius), e.g. 2mm\n"
            "  --format F         table (default), json (SI units) or csv\n"
            "  --out DIR          write profile.csv (section) or centerline.csv, the JSON,\n"
            "                     overlay.png (what was found, drawn on the picture), run.json\n\n"
            "exit status: 0 measured, 1 nothing found in the picture, 2 bad input.\n");
}

typedef struct options {
    const char *image, *out;
    cli_format format;
    cJSON *opts; ///< the measurement's options as typed, for the library to read
    bool help;
} options;

static int parse(int argc, char **argv, bool section, options *o)
{
    /* the measurement's options, read by the library (bc_exp_measure_*_def_from_json) */
    static const char *const k_section[] = {"--scale", "--top", "--points"};
    static const char *const k_centerline[] = {"--scale", "--clamp", "--window"};
    const char *const *names = section ? k_section : k_centerline;
    for (int i = 1; i < argc; i++) {
        const char *v;
        bool missing = false, taken = false;
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            o->help = true;
            return CLI_OK;
        }
        for (int k = 0; k < 3 && !taken; k++) {
            if (!cli_option(argc, argv, &i, names[k], &v, &missing))
                continue;
            if (missing)
                return cli_error(CLI_BAD_INPUT, "%s needs a value%s", names[k],
                                 k == 0 ? " (e.g. 200px/mm or 5um/px)" : "");
            cJSON_AddItemToObject(o->opts, names[k] + 2, cJSON_CreateString(v));
            taken = true;
        }
        if (taken)
            continue;
        if (!section && strcmp(argv[i], "--hanging") == 0) {
            cJSON_AddItemToObject(o->opts, "hanging", cJSON_CreateTrue());
        } else if (cli_option(argc, argv, &i, "--format", &v, &missing)) {
            if (missing)
                return cli_error(CLI_BAD_INPUT, "--format needs a value (table, json, csv)");
            if (cli_parse_format(v, &o->format))
                return CLI_BAD_INPUT;
        } else if (cli_option(argc, argv, &i, "--out", &v, &missing)) {
            if (missing || !v[0])
                return cli_error(CLI_BAD_INPUT, "--out needs a directory");
            o->out = v;
        } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            return cli_error(CLI_BAD_INPUT, "measure %s: unknown option '%s' (see --help)", argv[0],
                             argv[i]);
        } else if (o->image) {
            return cli_error(CLI_BAD_INPUT, "measure %s: one picture only ('%s' and '%s')", argv[0],
                             o->image, argv[i]);
        } else {
            o->image = argv[i];
        }
    }
    if (o->help)
        return CLI_OK;
    if (!o->image)
        return cli_error(CLI_BAD_INPUT, "measure %s: no picture given (see --help)", argv[0]);
    return CLI_OK;
}

/* The options into the definition, by the library (its messages). */
static int options_into(options *o, int (*read)(const char *, void *), void *def)
{
    char *text = cJSON_PrintUnformatted(o->opts);
    if (!text)
        return cli_error(CLI_FAILED, "out of memory");
    int s = read(text, def);
    cJSON_free(text);
    return s ? cli_error(cli_exit_code(s), "%s", bc_last_error()) : CLI_OK;
}

static int read_section(const char *j, void *d) { return bc_exp_measure_section_def_from_json(j, d); }
static int read_centerline(const char *j, void *d)
{
    return bc_exp_measure_centerline_def_from_json(j, d);
}

typedef int (*stream_writer)(const void *r, FILE *f);

static int write_stream(const char *dir, const char *name, stream_writer fn, const void *r)
{
    char tmp[4096];
    FILE *f = cli_file_open(dir, name, tmp, sizeof tmp);
    if (!f)
        return CLI_FAILED;
    if (fn(r, f) != BC_OK) {
        cli_error(CLI_FAILED, "%s: %s", name, bc_last_error());
        fclose(f);
        remove(tmp);
        cli_temp_untrack(tmp);
        return CLI_FAILED;
    }
    return cli_file_commit(f, dir, name, tmp);
}

static int write_json_text(const char *dir, const char *name, char *text, cJSON **parsed)
{
    if (!text)
        return cli_error(CLI_FAILED, "%s: %s", name, bc_last_error());
    char tmp[4096];
    FILE *f = cli_file_open(dir, name, tmp, sizeof tmp);
    if (!f) {
        bc_io_free(text);
        return CLI_FAILED;
    }
    fputs(text, f);
    fputc('\n', f);
    *parsed = cJSON_Parse(text);
    bc_io_free(text);
    return cli_file_commit(f, dir, name, tmp);
}

static cJSON *input_json(const options *o, const bc_exp_measure_section_def *sd,
                         const bc_exp_measure_centerline_def *cd)
{
    cJSON *in = cJSON_CreateObject();
    cJSON_AddStringToObject(in, "image", o->image);
    cJSON_AddNumberToObject(in, "scale_px_per_m", sd ? sd->scale : cd->scale);
    if (sd) {
        cJSON_AddStringToObject(in, "top", bc_measure_top_name(sd->top));
        cJSON_AddNumberToObject(in, "points", sd->profile_points);
    } else {
        cJSON_AddStringToObject(in, "clamp", bc_measure_side_name(cd->clamp));
        cJSON_AddBoolToObject(in, "hanging", cd->hanging);
        if (!isnan(cd->window))
            cJSON_AddNumberToObject(in, "window", cd->window);
    }
    return in;
}

static int section_csv(const void *r, FILE *f) { return bc_exp_measure_section_csv(r, f); }
static int section_png(const void *r, FILE *f) { return bc_exp_measure_section_overlay(r, f); }
static int centerline_csv(const void *r, FILE *f) { return bc_exp_measure_centerline_csv(r, f); }
static int centerline_png(const void *r, FILE *f)
{
    return bc_exp_measure_centerline_overlay(r, f);
}

static int print_json(char *text)
{
    if (!text)
        return cli_error(CLI_FAILED, "%s", bc_last_error());
    printf("%s\n", text);
    bc_io_free(text);
    return CLI_OK;
}


/* The table each measurement prints. */
static void section_table(const char *image, const void *result)
{
    const bc_exp_measure_section_result *r = result;
    printf("section measured from %s (%d x %d px, %.6g px/mm, elastomer %s)\n", image,
           r->width, r->height, r->scale / 1e3, r->dark ? "darker" : "lighter");
    printf("  %-26s %10.5g mm  (circle fit rms %.3g \u00b5m, %d points)\n", "radius R",
           r->radius * 1e3, r->circle_rms * 1e6, r->boundary_points);
    printf("  %-26s %10.5g \u00b5m\n", "membrane h_f = h(0)", r->h_f * 1e6);
    printf("  %-26s %10.5g \u00b5m to %.5g \u00b5m\n", "wall h(psi)", r->h_min * 1e6,
           r->h_max * 1e6);
    printf("  %-26s %10.5g mm\u00b2 (its centroid off the centre by %.4g mm)\n", "void area",
           r->void_area * 1e6, r->void_offset * 1e3);
    printf("  %-26s %10.2f deg clockwise from the picture's up\n", "top (psi = 0)",
           r->top_angle * 180 / 3.14159265358979);
    printf("  %-26s %10.3g %%\n", "asymmetry of the halves", 100 * r->asymmetry);
    printf("  %s\n", r->message);
    for (int deg = 0; deg <= 180; deg += 30) {
        int j = (int)lround(deg / 180.0 * (r->profile_points - 1));
        printf("    h(%3d deg) = %9.5g \u00b5m\n", deg, r->h[j] * 1e6);
    }
}

static void centerline_table(const char *image, const void *result)
{
    const bc_exp_measure_centerline_result *r = result;
    printf("centerline measured from %s (%d x %d px, %.6g px/mm, clamped at the %s)\n", image,
           r->width, r->height, r->scale / 1e3, bc_measure_side_name(r->clamp));
    printf("  %-28s %10.5g mm  (clamp to the rounded end's centre)\n", "length L",
           r->length * 1e3);
    printf("  %-28s %10.5g mm  (L + a)\n", "length to the tip", r->length_to_tip * 1e3);
    printf("  %-28s %10.5g mm\n", "tube radius a", r->tube_radius * 1e3);
    printf("  %-28s %10.5g 1/m\n", "mean curvature", r->mean_curvature);
    printf("  %-28s %10.3f deg\n", "tip angle", r->tip_angle * 180 / 3.14159265358979);
    if (r->hanging) {
        printf("  %-28s %10.5g mm\n", "depth below the clamp", r->hang_depth * 1e3);
        printf("  %-28s %10.5g mm\n", "end-to-end distance", r->end_to_end * 1e3);
    }
    printf("  %s\n", r->message);
}

/* What differs between the two measurements; the rest of the command is theirs alike. */
typedef struct measurement {
    bool section;
    int (*read)(const char *options_json, void *def); ///< the options, by the library
    int (*run)(void *def, const char *image, void **result);
    char *(*json)(const void *result);
    stream_writer csv, png;
    void (*table)(const char *image, const void *result);
    const char *csv_name, *json_name;
    void (*destroy)(void *result);
} measurement;

static int run_section(void *def, const char *image, void **result)
{
    bc_exp_measure_section_def *d = def;
    d->image.path = image;
    return bc_exp_measure_section_run(d, NULL, (bc_exp_measure_section_result **)result);
}
static int run_centerline(void *def, const char *image, void **result)
{
    bc_exp_measure_centerline_def *d = def;
    d->image.path = image;
    return bc_exp_measure_centerline_run(d, NULL, (bc_exp_measure_centerline_result **)result);
}
static char *section_json(const void *r) { return bc_exp_measure_section_json(r); }
static char *centerline_json(const void *r) { return bc_exp_measure_centerline_json(r); }
static void section_destroy(void *r) { bc_exp_measure_section_destroy(r); }
static void centerline_destroy(void *r) { bc_exp_measure_centerline_destroy(r); }

static const measurement k_section = {true, read_section, run_section, section_json,
                                      section_csv, section_png, section_table, "profile.csv",
                                      "section.json", section_destroy};
static const measurement k_centerline = {false, read_centerline, run_centerline,
                                         centerline_json, centerline_csv, centerline_png,
                                         centerline_table, "centerline.csv", "centerline.json",
                                         centerline_destroy};

static int measure(int argc, char **argv, const measurement *m)
{
    options o = {0};
    o.format = CLI_TABLE;
    o.opts = cJSON_CreateObject();
    bc_exp_measure_section_def sd;
    bc_exp_measure_centerline_def cd;
    bc_exp_measure_section_def_init(&sd);
    bc_exp_measure_centerline_def_init(&cd);
    void *def = m->section ? (void *)&sd : (void *)&cd;
    int s = o.opts ? parse(argc, argv, m->section, &o) : cli_error(CLI_FAILED, "out of memory");
    if (!s && !o.help)
        s = options_into(&o, m->read, def);
    cJSON_Delete(o.opts);
    if (s || o.help) {
        if (o.help)
            usage(stdout);
        return s;
    }
    if (o.out && (s = cli_out_dir_ready(o.out)))
        return s;
    void *r = NULL;
    int ms = m->run(def, o.image, &r);
    if (ms != BC_OK)
        return cli_error(cli_exit_code(ms), "%s", bc_last_error());
    if (o.format == CLI_JSON)
        s = print_json(m->json(r));
    else if (o.format == CLI_CSV)
        s = m->csv(r, stdout) ? cli_error(CLI_FAILED, "%s", bc_last_error()) : CLI_OK;
    else
        m->table(o.image, r);
    if (s == CLI_OK && o.out) {
        cJSON *summary = NULL;
        if (!(s = write_stream(o.out, m->csv_name, m->csv, r)) &&
            !(s = write_stream(o.out, "overlay.png", m->png, r)) &&
            !(s = write_json_text(o.out, m->json_name, m->json(r), &summary)))
            s = cli_write_run_json(o.out, argc, argv,
                                   input_json(&o, m->section ? &sd : NULL, m->section ? NULL : &cd),
                                   summary);
        else
            cJSON_Delete(summary);
    }
    m->destroy(r);
    return s;
}

int bc_cmd_measure(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? cli_error(CLI_BAD_INPUT, "measure: section or centerline?") : CLI_OK;
    }
    if (strcmp(argv[1], "section") == 0)
        return measure(argc - 1, argv + 1, &k_section);
    if (strcmp(argv[1], "centerline") == 0)
        return measure(argc - 1, argv + 1, &k_centerline);
    return cli_error(CLI_BAD_INPUT, "measure '%s': must be section or centerline (see --help)",
                     argv[1]);
}
