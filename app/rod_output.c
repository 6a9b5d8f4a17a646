/* What the rod command prints and writes: JSON, CSV and a table of the traced branch, the
 * plots of its observable (stable and unstable parts and the folds told apart), pictures
 * of the rod's shapes, and the centerlines as VTK polylines with a ParaView series file. */
#include "rod_output.h"

#include "io/result_rod.h"
#include "io/result_json.h"

#include "bubblecast/plot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void print_flags(unsigned flags)
{
    printf("flags:%s\n", flags ? "" : " none");
    for (int b = 0; b < bc_flag_count(); b++)
        if (flags & (1u << b))
            printf("  %s: %s\n", bc_flag_key(b), bc_flag_text(b));
}

static void print_table(const bc_rod_report *r)
{
    const bc_rod_setup *s = r->setup;
    const bc_scenario_run *run = r->run;
    printf("rod %s (%s): L = %.4g mm, %d segments, B = %.4g N m^2, w = %.4g N/m, R = %.4g mm, "
           "kappa_n from %s%s\n",
           bc_scenario_name(s->scenario), bc_rod_mode_name(run->mode), s->length * 1e3, s->segments,
           s->bending_stiffness, s->gravity_on ? s->weight_per_length : 0.0, s->tube_radius * 1e3,
           strcmp(r->model, "given") == 0 ? "--natural-curvature" : r->model,
           strcmp(r->model, "given") == 0 ? "" : " model");
    if (s->scenario == BC_SCENARIO_PULL)
        printf("pulled at kappa_n = %.6g 1/m", run->pull_kappa);
    if (s->scenario == BC_SCENARIO_PULL && isfinite(run->pull_pressure))
        printf(" (P = %.6g kPa)", run->pull_pressure / 1e3);
    if (s->scenario == BC_SCENARIO_PULL)
        printf(", from the hanging tip (%.5g, %.5g) mm\n", run->hang_tip[0] * 1e3,
               run->hang_tip[1] * 1e3);
    for (int c = 0; c < bc_rod_column_count; c++)
        if (bc_rod_column_has(r, &bc_rod_columns[c], IN_TABLE))
            printf(" %12s", bc_rod_columns[c].head);
    printf(" %8s %6s\n", "contacts", "stable");
    for (int i = 0; i < run->count; i++) {
        const bc_rod_point *p = &run->point[i];
        for (int c = 0; c < bc_rod_column_count; c++) {
            if (!bc_rod_column_has(r, &bc_rod_columns[c], IN_TABLE))
                continue;
            double v = bc_rod_column_value(r, &bc_rod_columns[c], i) * bc_rod_columns[c].scale;
            if (isfinite(v))
                printf(" %12.6g", v);
            else
                printf(" %12s", "-");
        }
        printf(" %8d %6s%s\n", p->plane_contacts + p->self_contacts, p->stable ? "yes" : "no",
               p->fold ? "  fold" : "");
    }
    printf("folds: %d\n", run->stats.folds);
    printf("solver: %d iterations, %d steps (%d rejected), %.3g s; largest force balance "
           "error %.3g, moment %.3g\n",
           run->stats.iterations, run->stats.steps, run->stats.rejected, run->stats.time_s,
           run->max_force_balance, run->max_moment_balance);
    print_flags(r->flags);
}

void rod_report_print(cli_format format, const bc_rod_report *r)
{
    if (format == CLI_JSON) {
        cJSON *j = bc_rod_report_tree(r);
        cli_print_json(j);
        cJSON_Delete(j);
    } else if (format == CLI_CSV) {
        bc_rod_report_csv(stdout, r);
    } else {
        print_table(r);
    }
}

static void report_csv_writer(FILE *f, const void *ctx) { bc_rod_report_csv(f, ctx); }
static void motion_csv_writer(FILE *f, const void *ctx) { bc_rod_motion_csv(f, ctx); }

/* ---- plots ------------------------------------------------------------------------------- */

/* The horizontal axis: elongation (pull), pressure, or kappa_n when it was given. */
static const char *x_label(const bc_rod_report *r)
{
    if (r->setup->scenario == BC_SCENARIO_PULL)
        return "elongation D [mm]";
    return r->curvature_given ? "natural curvature kappa_{n} [1/m]" : "pressure P [kPa]";
}

static double x_of(const bc_rod_report *r, int i)
{
    const bc_rod_point *p = &r->run->point[i];
    if (r->setup->scenario == BC_SCENARIO_PULL)
        return p->param * 1e3;
    return r->curvature_given ? p->kappa_n : r->run->point_pressure[i] / 1e3;
}

/* The branch in the order met: stable runs solid, unstable runs dashed with their points
 * marked, the folds as markers. Neighbouring runs share their boundary point. */
static void add_branch(bc_plot *p, const double *x, const double *y, const bc_rod_point *pt, int n)
{
    double *fx = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    double *fy = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    bool labelled[2] = {false, false};
    int start = 0, folds = 0;
    while (start < n) {
        int stable = pt[start].stable, end = start + 1;
        while (end < n && pt[end].stable == stable)
            end++;
        int last = end < n ? end : n - 1; /* through the first point of the next run */
        int count = last - start + 1;
        const char *label = labelled[stable] ? NULL : (stable ? "stable" : "unstable");
        labelled[stable] = true;
        bc_plot_add_colored(p, x + start, y + start, count, label,
                            stable ? BC_PLOT_LINE_MARKERS : BC_PLOT_DASHED, stable ? 0 : 1);
        if (!stable)
            bc_plot_add_colored(p, x + start, y + start, end - start, NULL, BC_PLOT_MARKERS, 1);
        start = end;
    }
    for (int i = 0; i < n && fx && fy; i++)
        if (pt[i].fold) {
            fx[folds] = x[i];
            fy[folds++] = y[i];
        }
    if (folds)
        bc_plot_add_colored(p, fx, fy, folds, "fold", BC_PLOT_MARKERS, 2);
    free(fx);
    free(fy);
}

static const bc_rod_column *find_column(const char *key)
{
    for (int c = 0; c < bc_rod_column_count; c++)
        if (strcmp(bc_rod_columns[c].key, key) == 0)
            return &bc_rod_columns[c];
    return NULL;
}

static int observable_plot(const char *dir, const bc_rod_report *r, const char *name,
                           const char *title, const char *ylabel, const bc_rod_column *col, double scale,
                           bool rescaled)
{
    const bc_scenario_run *run = r->run;
    int n = run->count;
    double *x = malloc(sizeof(double) * (size_t)(n + 1)),
           *y = malloc(sizeof(double) * (size_t)(n + 1));
    double *lin = malloc(sizeof(double) * (size_t)(n + 1));
    if (!x || !y || !lin) {
        free(x);
        free(y);
        free(lin);
        return cli_error(CLI_FAILED, "out of memory for the plots");
    }
    bc_plot_def d = bc_plot_def_default();
    d.title = title;
    d.xlabel = rescaled ? "P R / (G h_{f})" : x_label(r);
    d.ylabel = ylabel;
    for (int i = 0; i < n; i++) {
        x[i] = rescaled ? bc_rod_column_value(r, find_column("dimensionless_pressure"), i) : x_of(r, i);
        y[i] = bc_rod_column_value(r, col, i) * scale;
        lin[i] = find_column("force_linear")->get(r, &run->point[i], 0) * scale;
    }
    bc_plot *p = NULL;
    int s = CLI_OK;
    if (bc_plot_create(&d, &p) != BC_OK)
        s = cli_error(CLI_FAILED, "%s", bc_last_error());
    if (s == CLI_OK) {
        add_branch(p, x, y, run->point, n);
        if (r->setup->scenario == BC_SCENARIO_BLOCK)
            bc_plot_add_colored(p, x, lin, n, "linear beam 3 B kappa_{n} / (2 L)", BC_PLOT_LINE, 3);
        s = cli_save_plot(p, dir, name);
    }
    bc_plot_destroy(p);
    free(x);
    free(y);
    free(lin);
    return s;
}


static int write_plots(const char *dir, const bc_rod_report *r)
{
    switch (r->setup->scenario) {
    case BC_SCENARIO_FREE:
        return observable_plot(dir, r, "tip_angle", "Tip angle of the free actuator",
                               "tip angle [deg]", find_column("tip_angle"), 180 / 3.141592653589793,
                               false);
    case BC_SCENARIO_BLOCK:
        return observable_plot(dir, r, "force", "Blocking force (paper, Fig. 3c-d)", "force F [N]",
                               find_column("force"), 1, false);
    case BC_SCENARIO_PULL:
        return observable_plot(dir, r, "force", "Force against elongation (paper, Fig. 4f)",
                               "force F [N]", find_column("force"), 1, false);
    case BC_SCENARIO_LIFT:
        return observable_plot(dir, r, "lift", "Lift height of the hanging mass (paper, Fig. 4b)",
                               "lift [mm]", find_column("lift"), 1e3, false);
    default: {
        int s = observable_plot(dir, r, "contraction",
                                "Contraction of the hanging muscle "
                                "(paper, Fig. 4d)",
                                "contraction l / L", find_column("contraction"), 1, false);
        if (s == CLI_OK && !r->curvature_given)
            s = observable_plot(dir, r, "contraction_rescaled",
                                "Contraction against the dimensionless pressure (Fig. 4e)",
                                "contraction l / L", find_column("contraction"), 1, true);
        return s;
    }
    }
}

static void shape_label(const bc_rod_report *r, int k, char *buf, size_t size)
{
    const bc_scenario_run *run = r->run;
    if (run->shape_time)
        snprintf(buf, size, "t = %.3g s, P = %.3g kPa", run->shape_time[k],
                 run->shape_pressure[k] / 1e3);
    else if (r->setup->scenario == BC_SCENARIO_PULL)
        snprintf(buf, size, "D = %.3g mm", run->shape_value[k] * 1e3);
    else if (isfinite(run->shape_pressure[k]))
        snprintf(buf, size, "P = %.3g kPa", run->shape_pressure[k] / 1e3);
    else
        snprintf(buf, size, "kappa_{n} = %.3g 1/m", run->shape_value[k]);
}

/* Up to 6 shapes along the loading path, to scale, projected on the plane of coordinates
 * ax, ay (0 x, 1 y, 2 z): name.png and .svg. */
static int write_projection(const char *dir, const bc_rod_report *r, int ax, int ay, const char *title,
                            const char *ylabel, const char *name)
{
    const bc_scenario_run *run = r->run;
    bc_plot_def d = cli_shape_plot_def(title);
    d.ylabel = ylabel;
    bc_plot *p = NULL;
    if (bc_plot_create(&d, &p) != BC_OK)
        return cli_error(CLI_FAILED, "%s", bc_last_error());
    int n = run->shape_points, m = run->shapes < 6 ? run->shapes : 6;
    double *x = malloc(sizeof(double) * (size_t)n), *y = malloc(sizeof(double) * (size_t)n);
    int s = x && y ? CLI_OK : cli_error(CLI_FAILED, "out of memory for the shapes");
    for (int q = 0; q < m && s == CLI_OK; q++) {
        int k = m == 1 ? run->shapes - 1 : q * (run->shapes - 1) / (m - 1);
        const double *xyz = run->shape_xyz + (size_t)k * (size_t)n * 3;
        for (int i = 0; i < n; i++) {
            x[i] = xyz[3 * i + ax] * 1e3;
            y[i] = xyz[3 * i + ay] * 1e3;
        }
        char label[64];
        shape_label(r, k, label, sizeof label);
        bc_plot_add_colored(p, x, y, n, label, run->shape_stable[k] ? BC_PLOT_LINE : BC_PLOT_DASHED,
                            q);
    }
    if (s == CLI_OK && r->setup->scenario == BC_SCENARIO_BLOCK && ay == 1) {
        double px[2] = {-0.1 * r->setup->length * 1e3, 1.1 * r->setup->length * 1e3};
        double py[2] = {r->setup->tube_radius * 1e3, r->setup->tube_radius * 1e3};
        bc_plot_add_colored(p, px, py, 2, "plate", BC_PLOT_DASHED, 7);
    }
    if (s == CLI_OK)
        s = cli_save_plot(p, dir, name);
    bc_plot_destroy(p);
    free(x);
    free(y);
    return s;
}

/* The shapes in the x-y plane, and in the x-z plane too when they leave the first (3D
 * folding: a mold cast flat, a rod leaving its plane). */
static int write_shapes(const char *dir, const bc_rod_report *r)
{
    const bc_scenario_run *run = r->run;
    if (run->shapes == 0)
        return CLI_OK;
    int s = write_projection(dir, r, 0, 1, "Rod shapes (x-y plane, to scale)", "y [mm]", "shapes");
    double zmax = 0;
    size_t all = (size_t)run->shapes * (size_t)run->shape_points;
    for (size_t i = 0; i < all; i++)
        zmax = fmax(zmax, fabs(run->shape_xyz[3 * i + 2]));
    if (s == CLI_OK && zmax > 1e-6 * r->setup->length)
        s = write_projection(dir, r, 0, 2, "Rod shapes (x-z plane, to scale)", "z [mm]",
                             "shapes_xz");
    return s;
}

/* ---- surface ------------------------------------------------------------------------------ */

/* The last shape's surface, the tube of its outer radius: surface.stl (binary) and
 * surface.obj, in millimetres (what slicers and mesh viewers assume). */
static int write_surface(const char *dir, const bc_rod_report *r)
{
    const bc_scenario_run *run = r->run;
    if (run->shapes == 0)
        return CLI_OK;
    int n = run->shape_points;
    int k = run->surface_chosen && run->surface_frame < run->shapes ? run->surface_frame
                                                                    : run->shapes - 1;
    const double *xyz = run->shape_xyz + (size_t)k * (size_t)n * 3;
    const bc_rod_setup *s = r->setup;
    if (!s->radius_factor)
        return cli_write_surface(dir, xyz, 1, &n, NULL, s->tube_radius);
    /* the mold's segments of their own radius */
    double *radii = malloc(sizeof(double) * (size_t)n);
    if (!radii)
        return cli_error(CLI_FAILED, "out of memory");
    for (int j = 0; j < n; j++)
        radii[j] = s->tube_radius * s->radius_factor[j];
    int st = cli_write_surface(dir, xyz, 1, &n, radii, s->tube_radius);
    free(radii);
    return st;
}

/* ---- VTK ----------------------------------------------------------------------------------- */

/* The centerlines in mm, as every 3D file (cli_write_centerlines), with at each node the
 * arc length [mm], the tube's outer radius [mm] (the first array, the one ParaView's Tube
 * filter sizes the tube by) and the natural curvature the pressure gives, kappa_n times the
 * node's factor of a mold's segment [1/mm]: the engine takes it at the nodes (rod.h,
 * curvature_profile), so the node's own value, no average. The mold's pressure-free
 * curvature is the shape at no pressure, not in this array. */
typedef struct centerline_ctx {
    const bc_rod_report *r;
    const double *arc;    ///< [mm]
    const double *radius; ///< [mm]
    double *kappa;        ///< this frame's natural curvature [1/mm]
    double *line_value;   ///< this frame's pressure [Pa] or elongation [mm]
    int count;            ///< points on the centerline
} centerline_ctx;

/* Frame k of the loading path: its centerline with its arrays, and the pressure (or the
 * pull's elongation) on the line. */
static void centerline_frame(const void *ctx, int k, bc_vtk_polylines *pl, char *title, size_t size,
                             double *time)
{
    const centerline_ctx *c = ctx;
    const bc_rod_report *r = c->r;
    const bc_scenario_run *run = r->run;
    const bc_rod_setup *s = r->setup;
    bool pull = s->scenario == BC_SCENARIO_PULL;
    double kappa = pull ? run->pull_kappa : run->shape_value[k];
    int w = snprintf(title, size, "bubblecast rod %s: %s = %.10g %s", bc_scenario_name(s->scenario),
                     pull ? "elongation" : "kappa_n", pull ? run->shape_value[k] * 1e3 : kappa / 1e3,
                     pull ? "mm" : "1/mm");
    bool pressure = isfinite(run->shape_pressure[k]);
    if (pressure && w > 0 && (size_t)w < size)
        snprintf(title + w, size - (size_t)w, ", pressure = %.10g Pa", run->shape_pressure[k]);
    for (int j = 0; j < c->count; j++)
        c->kappa[j] = kappa / 1e3 * (s->curvature_factor ? s->curvature_factor[j] : 1.0);
    memset(pl, 0, sizeof *pl);
    pl->title = title;
    pl->lines = 1;
    pl->counts = &c->count;
    pl->xyz = run->shape_xyz + (size_t)k * (size_t)c->count * 3;
    pl->point_arrays = 3;
    pl->point[0] = (bc_vtk_array){"radius", c->radius};
    pl->point[1] = (bc_vtk_array){"natural_curvature", c->kappa};
    pl->point[2] = (bc_vtk_array){"arc_length", c->arc};
    if (pull || pressure) {
        c->line_value[0] = pull ? run->shape_value[k] * 1e3 : run->shape_pressure[k];
        pl->line_arrays = 1;
        pl->line[0] = (bc_vtk_array){pull ? "elongation" : "pressure_Pa", c->line_value};
    }
    /* ParaView's time: a motion's time; else the pressure where it is known, else the
     * parameter. */
    *time = run->shape_time ? run->shape_time[k]
            : pressure && !pull ? run->shape_pressure[k]
                                : run->shape_value[k];
}

static int write_vtk(const char *dir, const bc_rod_report *r)
{
    const bc_scenario_run *run = r->run;
    if (run->shapes == 0)
        return CLI_OK;
    int n = run->shape_points;
    const bc_rod_setup *s = r->setup;
    double *buf = malloc(sizeof(double) * (3 * (size_t)n + 1));
    if (!buf)
        return cli_error(CLI_FAILED, "out of memory for the centerlines");
    double *arc = buf, *radius = buf + n, *kappa = buf + 2 * (size_t)n;
    for (int i = 0; i < n; i++) {
        arc[i] = s->length * 1e3 * i / (n - 1);
        radius[i] = s->tube_radius * 1e3 * (s->radius_factor ? s->radius_factor[i] : 1.0);
    }
    centerline_ctx c = {r, arc, radius, kappa, buf + 3 * (size_t)n, n};
    int st = cli_write_centerlines(dir, "centerline", run->shapes, centerline_frame, &c);
    free(buf);
    return st;
}

/* ---- motion ------------------------------------------------------------------------------ */

void rod_motion_print(cli_format format, const bc_scenario_motion *mo, const bc_rod_report *r)
{
    if (format == CLI_JSON) {
        cJSON *j = bc_rod_motion_tree(mo, r);
        cli_print_json(j);
        cJSON_Delete(j);
        return;
    }
    if (format == CLI_CSV) {
        bc_rod_motion_csv(stdout, mo);
        return;
    }
    const bc_rod_setup *s = r->setup;
    printf("rod %s (motion): L = %.4g mm, %d segments, mu = %.4g kg/m, drag c_n = %.3g, c_t = "
           "%.3g N s/m^2, kappa_n from %s model\n",
           bc_scenario_name(s->scenario), s->length * 1e3, s->segments, mo->mass_per_length,
           mo->drag_normal, mo->drag_tangent, r->model);
    printf("%10s %10s %13s %12s %12s %12s %12s %12s\n", "t [s]", "P [kPa]", "kappa_n [1/m]",
           "tip x [mm]", "tip y [mm]", "tip z [mm]", "kinetic [J]", "potential [J]");
    for (int k = 0; k < mo->frames; k++)
        printf("%10.4g %10.4g %13.6g %12.6g %12.6g %12.6g %12.4g %12.4g\n", mo->time[k],
               mo->pressure[k] / 1e3, mo->kappa[k], mo->tip[3 * k] * 1e3, mo->tip[3 * k + 1] * 1e3,
               mo->tip[3 * k + 2] * 1e3, mo->kinetic[k], mo->potential[k]);
    printf("solver: %d steps (%d rejected), %d Newton iterations, %.3f s\n", mo->stats.steps,
           mo->stats.rejected, mo->stats.iterations, mo->stats.time_s);
    print_flags(r->flags);
}

/* The animation as a sequence of pictures and as a video (cli_write_frames): the
 * centerline to scale in the x-z plane, x-y if the motion stays in it. */
static void frame_label(const void *ctx, int k, char *buf, size_t size)
{
    shape_label(ctx, k, buf, size);
}

static int write_frames(const char *dir, const bc_rod_report *r)
{
    const bc_scenario_run *run = r->run;
    if (run->shapes == 0 || !run->shape_time)
        return CLI_OK;
    int n = run->shape_points;
    size_t all = (size_t)run->shapes * (size_t)n;
    double zmax = 0;
    for (size_t i = 0; i < all; i++)
        zmax = fmax(zmax, fabs(run->shape_xyz[3 * i + 2]));
    int ay = zmax > 1e-6 * r->setup->length ? 2 : 1;
    double span = run->shape_time[run->shapes - 1] - run->shape_time[0];
    return cli_write_frames(dir, run->shapes, run->shape_xyz, 1, &n, ay, frame_label, r, span);
}

/* The tip's coordinates against time. */
static int motion_plot(const char *dir, const bc_scenario_motion *mo)
{
    bc_plot_def d = bc_plot_def_default();
    d.title = "Tip of the actuator against time (backward Euler)";
    d.xlabel = "time t [s]";
    d.ylabel = "tip position [mm]";
    bc_plot *p = NULL;
    if (bc_plot_create(&d, &p) != BC_OK)
        return cli_error(CLI_FAILED, "%s", bc_last_error());
    double *y = malloc(sizeof(double) * (size_t)mo->frames);
    if (!y) {
        bc_plot_destroy(p);
        return cli_error(CLI_FAILED, "out of memory");
    }
    const char *names[3] = {"x", "y", "z"};
    for (int c = 0; c < 3; c++) {
        for (int k = 0; k < mo->frames; k++)
            y[k] = mo->tip[3 * k + c] * 1e3;
        bc_plot_add_colored(p, mo->time, y, mo->frames, names[c], BC_PLOT_LINE, c);
    }
    int s = cli_save_plot(p, dir, "tip_motion");
    bc_plot_destroy(p);
    free(y);
    return s;
}

/* What every rod --out shows of the shapes: the pictures, the centerlines for ParaView and
 * the last shape's surface. */
static int write_views(const char *dir, const bc_rod_report *r)
{
    int s = write_shapes(dir, r);
    if (s == CLI_OK)
        s = write_vtk(dir, r);
    if (s == CLI_OK)
        s = write_surface(dir, r);
    return s;
}

int rod_motion_write(const char *dir, int argc, char **argv, cJSON *input, cJSON *options,
                     const bc_scenario_motion *mo, const bc_rod_report *r)
{
    cJSON *result = bc_rod_motion_tree(mo, r);
    int s = cli_make_dir(dir) ? CLI_FAILED : CLI_OK;
    if (s == CLI_OK)
        s = cli_write_text(dir, "motion.csv", motion_csv_writer, mo);
    if (s == CLI_OK)
        s = cli_write_json(dir, "motion.json", result);
    if (s == CLI_OK)
        s = motion_plot(dir, mo);
    if (s == CLI_OK)
        s = write_frames(dir, r);
    if (s == CLI_OK)
        s = write_views(dir, r);
    return cli_finish_run(dir, argc, argv, s, input, options, result);
}

int rod_report_write(const char *dir, int argc, char **argv, cJSON *input, cJSON *options,
                     const bc_rod_report *r)
{
    cJSON *result = bc_rod_report_tree(r);
    int s = cli_make_dir(dir) ? CLI_FAILED : CLI_OK;
    if (s == CLI_OK)
        s = cli_write_text(dir, "rod.csv", report_csv_writer, r);
    if (s == CLI_OK)
        s = cli_write_json(dir, "rod.json", result);
    if (s == CLI_OK)
        s = write_plots(dir, r);
    if (s == CLI_OK)
        s = write_views(dir, r);
    return cli_finish_run(dir, argc, argv, s, input, options, result);
}

void rod_print(cli_format format, const bc_exp_rod_result *r)
{
    if (format == CLI_JSON) {
        char *text = bc_exp_rod_json(r);
        if (text)
            printf("%s\n", text);
        else
            cli_error(CLI_FAILED, "%s", bc_last_error());
        bc_io_free(text);
    } else if (format == CLI_CSV) {
        bc_exp_rod_csv(r, stdout);
    } else if (r->kind == BC_EXP_ROD_NETWORK || r->kind == BC_EXP_ROD_NETWORK_MOTION) {
        rod_network_print(format, &r->network, r->design);
    } else if (r->kind == BC_EXP_ROD_MOTION) {
        rod_motion_print(format, &r->motion, &r->report);
    } else {
        rod_report_print(format, &r->report);
    }
}
