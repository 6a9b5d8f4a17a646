/* bubblecast sweep: many designs and options through one command, sampled by a spec, each row
 * stored as it finishes (DIR/results.sqlite), with the table as CSV, a summary plot and
 * run.json. Reads the options, calls the library's sweep (sweep.h), writes the outputs. */
#include "cli.h"
#include "commands.h"

#include "bubblecast/io.h"
#include "bubblecast/plot.h"
#include "bubblecast/sweep.h"
#include "io/result_json.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *out)
{
    fprintf(out,
            "usage: bubblecast sweep SPEC.json --out DIR [--resume] [--threads N]\n"
            "                        [--progress auto|json|none]\n\n"
            "Runs one command (rod, bend, cast, or design: the programs) over many designs and\n"
            "options, as the spec samples them: a list of values or a continuous range of any\n"
            "key of the design file (\"cast.radius\") or option of the command\n"
            "(\"options.length\"), by grid, Latin hypercube (lhs), random draws or explicit\n"
            "rows, every row a function of the spec and its index alone (the same on every\n"
            "machine and for any --threads). The spec is checked whole before anything runs\n"
            "(bubblecast validate SPEC.json checks it too). See docs/sweep.md.\n\n"
            "options:\n"
            "  --out DIR           where the results go (required): results.sqlite (each row\n"
            "                      committed as it finishes), results.csv (ordered by sample),\n"
            "                      summary.png/svg (each output against each range, a picture\n"
            "                      per output after the first: summary_2.png ...), run.json\n"
            "  --resume            continue the sweep in DIR/results.sqlite: only its missing\n"
            "                      rows are computed (the spec must be the one that made it)\n"
            "  --threads N         rows computed at once, 1 to 1024 (default 1)\n"
            "  --progress M        the rows done on stderr: auto (a bar on a terminal, else a\n"
            "                      line at each tenth), json (one object a row) or none\n\n"
            "A row's status: ok; infeasible (a design program's goal cannot be met); invalid\n"
            "(a value the design reader or the command refused: the message says which);\n"
            "failed (a solver that did not converge: its message, and the outputs it has).\n\n"
            "exit status: 0 every row stored (whatever its status), 1 the sweep could not be\n"
            "computed or stored, 2 bad input (the spec, an option, a store of another spec).\n");
}

typedef struct options {
    const char *spec, *out;
    bool resume, help;
    int threads;
} options;

static int parse_options(int argc, char **argv, options *o)
{
    for (int i = 1; i < argc; i++) {
        const char *v;
        bool missing = false;
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            o->help = true;
            return CLI_OK;
        }
        if (strcmp(argv[i], "--resume") == 0) {
            o->resume = true;
        } else if (cli_option(argc, argv, &i, "--out", &v, &missing)) {
            if (missing || !v[0])
                return cli_error(CLI_BAD_INPUT, "--out needs a directory");
            o->out = v;
        } else if (cli_option(argc, argv, &i, "--threads", &v, &missing)) {
            if (missing)
                return cli_error(CLI_BAD_INPUT, "--threads needs a value (1 to 1024)");
            char *end = NULL;
            long n = strtol(v, &end, 10);
            if (end == v || *end || n < 1 || n > 1024)
                return cli_error(CLI_BAD_INPUT,
                                 "--threads '%s': must be a whole number in [1, "
                                 "1024]",
                                 v);
            o->threads = (int)n;
        } else if (cli_option(argc, argv, &i, "--progress", &v, &missing)) {
            if (missing)
                return cli_error(CLI_BAD_INPUT, "--progress needs a value (auto, json or none)");
            int s = cli_progress_parse(v);
            if (s)
                return s;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_error(CLI_BAD_INPUT, "sweep: unknown option '%s' (see --help)", argv[i]);
        } else if (o->spec) {
            return cli_error(CLI_BAD_INPUT,
                             "sweep: two specs given ('%s' and '%s'): one at a "
                             "time",
                             o->spec, argv[i]);
        } else {
            o->spec = argv[i];
        }
    }
    if (!o->spec)
        return cli_error(CLI_BAD_INPUT, "sweep: no spec given (bubblecast sweep SPEC.json --out "
                                        "DIR; see --help)");
    if (!o->out)
        return cli_error(CLI_BAD_INPUT, "sweep: --out DIR is required (the rows are stored in "
                                        "DIR/results.sqlite)");
    return CLI_OK;
}

/* The summary's points: for output j, each continuous variable's position in its range
 * against the output, the rows that are ok apart from the others. */
typedef struct plot_data {
    const bc_sweep_spec *spec;
    int out, nvar;
    int var[BC_SWEEP_MAX_VARIABLES];
    double from[BC_SWEEP_MAX_VARIABLES], to[BC_SWEEP_MAX_VARIABLES];
    bool log[BC_SWEEP_MAX_VARIABLES];
    long n, cap, missing_rows;
    double *x; /* n x nvar */
    double *y; /* n */
    bool *ok;  /* n */
    int status;
} plot_data;

static int collect(const bc_sweep_row *row, void *user)
{
    plot_data *p = user;
    if (p->n == p->cap) {
        long cap = p->cap ? 2 * p->cap : 1024;
        double *x = realloc(p->x, sizeof(double) * (size_t)cap * (size_t)(p->nvar ? p->nvar : 1));
        if (x)
            p->x = x;
        double *y = realloc(p->y, sizeof(double) * (size_t)cap);
        if (y)
            p->y = y;
        bool *ok = realloc(p->ok, sizeof(bool) * (size_t)cap);
        if (ok)
            p->ok = ok;
        if (!x || !y || !ok) {
            p->status = CLI_FAILED;
            return 1;
        }
        p->cap = cap;
    }
    if (!isfinite(row->output[p->out]))
        p->missing_rows++;
    for (int k = 0; k < p->nvar; k++) {
        double v = row->value[p->var[k]];
        double f = p->log[k] ? log(v / p->from[k]) / log(p->to[k] / p->from[k])
                             : (v - p->from[k]) / (p->to[k] - p->from[k]);
        p->x[(size_t)p->n * (size_t)p->nvar + (size_t)k] = f;
    }
    p->y[p->n] = isfinite(row->output[p->out]) ? row->output[p->out] : NAN;
    p->ok[p->n] = row->status == BC_SWEEP_OK;
    p->n++;
    return 0;
}

static int write_plot(const char *dir, const bc_sweep_spec *spec, bc_sweep_store *store, int out,
                      const char *name)
{
    plot_data p = {0};
    p.spec = spec;
    p.out = out;
    for (int k = 0; k < bc_sweep_spec_variables(spec); k++) {
        bc_sweep_variable v;
        bc_sweep_spec_variable(spec, k, &v);
        if (!v.continuous)
            continue;
        p.var[p.nvar] = k;
        p.from[p.nvar] = v.from;
        p.to[p.nvar] = v.to;
        p.log[p.nvar] = v.log;
        p.nvar++;
    }
    if (p.nvar == 0)
        return CLI_OK; /* lists only: nothing continuous to draw against */
    int s = bc_sweep_store_each(store, collect, &p);
    if (s || p.status) {
        free(p.x), free(p.y), free(p.ok);
        return cli_error(CLI_FAILED, "%s",
                         s ? bc_last_error() : "out of memory drawing the summary");
    }
    double *xs = malloc(sizeof(double) * (size_t)(p.n ? p.n : 1));
    double *ys = malloc(sizeof(double) * (size_t)(p.n ? p.n : 1));
    char title[300], ylabel[200];
    snprintf(title, sizeof title, "%s: %ld rows with a value", bc_sweep_spec_output(spec, out),
             p.n - p.missing_rows);
    if (p.missing_rows)
        snprintf(title + strlen(title), sizeof title - strlen(title),
                 ", %ld without (drawn below the others)", p.missing_rows);
    /* the rows without a value are drawn on a line below the lowest value */
    double lo = INFINITY, hi = -INFINITY;
    for (long r = 0; r < p.n; r++)
        if (isfinite(p.y[r]))
            lo = fmin(lo, p.y[r]), hi = fmax(hi, p.y[r]);
    double floor_y = isfinite(lo) ? lo - 0.08 * fmax(hi - lo, fabs(lo) > 0 ? fabs(lo) : 1) : 0;
    snprintf(ylabel, sizeof ylabel, "%s (SI)", bc_sweep_spec_output(spec, out));
    bc_plot_def def = bc_plot_def_default();
    def.title = title;
    def.xlabel = "position in the variable's range (0: from, 1: to; log ranges in ln)";
    def.ylabel = ylabel;
    def.xmin = -0.02;
    def.xmax = 1.02;
    bc_plot *plot = NULL;
    s = xs && ys ? bc_plot_create(&def, &plot) : BC_ERR_NOMEM;
    for (int k = 0; s == BC_OK && k < p.nvar; k++) {
        bc_sweep_variable v;
        bc_sweep_spec_variable(spec, p.var[k], &v);
        /* pass 0: ok; 1: a value, but not ok (failed with what it had); 2: no value */
        for (int pass = 0; s == BC_OK && pass < 3; pass++) {
            long m = 0;
            for (long r = 0; r < p.n; r++) {
                bool has = isfinite(p.y[r]);
                if ((pass == 0 && has && p.ok[r]) || (pass == 1 && has && !p.ok[r]) ||
                    (pass == 2 && !has)) {
                    xs[m] = p.x[(size_t)r * (size_t)p.nvar + (size_t)k];
                    ys[m++] = has ? p.y[r] : floor_y;
                }
            }
            if (m == 0)
                continue;
            static const char *const what[] = {"", ": not ok, with a value",
                                               ": no value (failed, invalid, infeasible)"};
            char label[300];
            snprintf(label, sizeof label, "%s%s", v.key, what[pass]);
            s = bc_plot_add_colored(plot, xs, ys, (int)m, label, BC_PLOT_MARKERS,
                                    pass ? 2 * k + 1 : 2 * k);
        }
    }
    free(xs), free(ys), free(p.x), free(p.y), free(p.ok);
    if (s != BC_OK) {
        bc_plot_destroy(plot);
        return cli_error(CLI_FAILED, "summary plot: %s", bc_last_error());
    }
    s = cli_save_plot(plot, dir, name);
    bc_plot_destroy(plot);
    return s;
}

static cJSON *input_json(const options *o, const bc_sweep_spec *spec)
{
    cJSON *in = cJSON_CreateObject();
    cJSON_AddStringToObject(in, "spec_file", o->spec);
    cJSON_AddStringToObject(in, "spec", bc_sweep_spec_text(spec));
    cJSON_AddStringToObject(in, "hash", bc_sweep_spec_hash(spec));
    cJSON_AddNumberToObject(in, "threads", o->threads);
    cJSON_AddBoolToObject(in, "resume", o->resume);
    return in;
}

/* The table's plots, the optimum's files and run.json, from the store and the result. */
static int finish(const options *o, const bc_sweep_spec *spec, bc_sweep_store *store,
                  const bc_sweep_dir_result *res, int argc, char **argv);

/* DIR made, then its store for the run (bc_sweep_store_open_dir): a new one, refused if one
 * is there without --resume, or the one to resume; the rows it holds. */
static int open_store(const options *o, const bc_sweep_spec *spec, bc_sweep_store **store,
                      unsigned char **done, long *held)
{
    int s = cli_out_dir_ready(o->out);
    if (s)
        return s;
    int os = bc_sweep_store_open_dir(o->out, spec, o->resume, store, done, held);
    if (os)
        return cli_error(cli_exit_code(os) ? cli_exit_code(os) : CLI_FAILED, "%s",
                         bc_last_error());
    return CLI_OK;
}

/* Under mpirun: rank 0 opens the store and writes the outputs, every rank computes its share
 * of the rows (bc_sweep_run_world); the other ranks write nothing and print nothing. */
static int run_world(const options *o, bc_sweep_spec *spec, int argc, char **argv)
{
    /* rank 0 is the one with OMPI_COMM_WORLD_RANK 0 (known before MPI starts) */
    const char *r = getenv("OMPI_COMM_WORLD_RANK");
    bool root = !r || strcmp(r, "0") == 0;
    bc_sweep_store *store = NULL;
    unsigned char *done = NULL; /* rank 0 reads them again in the world: here, the count */
    bc_sweep_dir_result res;
    memset(&res, 0, sizeof res);
    res.samples = bc_sweep_spec_samples(spec);
    int s = root ? open_store(o, spec, &store, &done, &res.held) : CLI_OK;
    bc_sweep_free(done);
    /* every rank enters the world, rank 0 with or without its store (then all stop) */
    bc_sweep_def def;
    bc_sweep_def_init(&def);
    def.spec = spec;
    def.threads = o->threads;
    bc_observer obs = cli_progress_observer();
    int rank = 0;
    int ws = bc_sweep_run_world(&def, store, root ? &obs : NULL, &res.stats, &rank);
    if (s == CLI_OK && ws)
        s = cli_error(cli_exit_code(ws) ? cli_exit_code(ws) : CLI_FAILED, "%s", bc_last_error());
    if (s == CLI_OK && rank == 0) {
        int fs = bc_sweep_finish_dir(o->out, spec, store, &obs, &res);
        s = fs ? cli_error(cli_exit_code(fs) ? cli_exit_code(fs) : CLI_FAILED, "%s",
                           bc_last_error())
               : finish(o, spec, store, &res, argc, argv);
    }
    bc_sweep_dir_result_free(&res);
    bc_sweep_store_close(store);
    bc_sweep_spec_destroy(spec);
    return s;
}

int bc_cmd_sweep(int argc, char **argv)
{
    options o = {0};
    o.threads = 1;
    int s = parse_options(argc, argv, &o);
    if (s || o.help) {
        if (o.help)
            usage(stdout);
        return s;
    }
    bc_sweep_spec *spec = NULL;
    int ls = bc_sweep_spec_load(o.spec, &spec);
    if (ls)
        return cli_error(cli_exit_code(ls), "%s", bc_last_error());
    if (bc_sweep_world_launched())
        return run_world(&o, spec, argc, argv);
    if ((s = cli_out_dir_ready(o.out))) {
        bc_sweep_spec_destroy(spec);
        return s;
    }
    bc_sweep_dir_def def;
    bc_sweep_dir_def_init(&def);
    def.spec = spec;
    def.dir = o.out;
    def.threads = o.threads;
    def.resume = o.resume;
    def.keep_store = true;
    bc_observer obs = cli_progress_observer();
    bc_sweep_dir_result res;
    int rs = bc_sweep_run_dir(&def, &obs, &res);
    if (rs != BC_OK)
        s = cli_error(cli_exit_code(rs) ? cli_exit_code(rs) : CLI_FAILED, "%s", bc_last_error());
    if (s == CLI_OK)
        s = finish(&o, spec, res.store, &res, argc, argv);
    bc_sweep_dir_result_free(&res);
    bc_sweep_spec_destroy(spec);
    return s;
}

/* DIR/optimum.json and DIR/optimum_design.json from the summary's optimum. */
static int write_optimum(const options *o, const bc_sweep_dir_result *res, const cJSON *j)
{
    const cJSON *dt = cJSON_GetObjectItemCaseSensitive(j, "design");
    int s = cJSON_IsObject(dt) ? cli_write_json(o->out, "optimum_design.json", dt) : CLI_OK;
    if (s == CLI_OK) {
        fprintf(stderr, "optimise: %s%s\n", res->optimum.feasible ? "" : "no feasible design: ",
                res->optimum.message);
        s = cli_write_json(o->out, "optimum.json", j);
    }
    return s;
}

static int finish(const options *o, const bc_sweep_spec *spec, bc_sweep_store *store,
                  const bc_sweep_dir_result *res, int argc, char **argv)
{
    const bc_sweep_stats *st = &res->stats;
    long n = res->samples, held = res->held;
    int s = CLI_OK;
    for (int j = 0; s == CLI_OK && j < bc_sweep_spec_outputs(spec); j++) {
        char name[32];
        snprintf(name, sizeof name, j ? "summary_%d" : "summary", j + 1);
        s = write_plot(o->out, spec, store, j, name);
    }
    if (s != CLI_OK)
        return s;
    fprintf(stderr,
            "sweep: %ld rows: %ld held already, %ld computed (%ld ok, %ld infeasible, %ld "
            "invalid, %ld failed) in %.3g s\n",
            n, held, st->rows, st->ok, st->infeasible, st->invalid, st->failed, st->seconds);
    char *text = bc_sweep_summary_json(spec, res);
    cJSON *sum = text ? cJSON_Parse(text) : NULL;
    bc_io_free(text);
    if (!sum)
        return cli_error(CLI_FAILED, "sweep: out of memory for the summary");
    cJSON_AddStringToObject(sum, "store", "results.sqlite");
    cJSON_AddStringToObject(sum, "table", "results.csv");
    const cJSON *opt = cJSON_GetObjectItemCaseSensitive(sum, "optimum");
    if (opt && (s = write_optimum(o, res, opt))) {
        cJSON_Delete(sum);
        return s;
    }
    return cli_write_run_json(o->out, argc, argv, input_json(o, spec), sum);
}
