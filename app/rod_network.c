/* A design's branched actuator (its "network" section) on the rod command: the branches of
 * the design's section, the stem clamped as the free scenario's rod, each branch at its
 * parent's tip (rod.h, "Networks"), solved at each value of kappa_n in turn; printed, and
 * written with --out (network.json, network.csv, the shapes seen from above and from the
 * side, the centerlines as VTK with their series, the surface of the last shape). */
#include "rod_output.h"

#include "io/result_rod.h"
#include "io/result_json.h"

#include "bubblecast/io.h"
#include "bubblecast/plot.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void network_csv_writer(FILE *f, const void *ctx) { bc_network_csv(f, ctx); }

void rod_network_print(cli_format format, const bc_network_run *nr, const bc_design *d)
{
    if (format == CLI_JSON) {
        cJSON *j = bc_network_tree(nr, d);
        cli_print_json(j);
        cJSON_Delete(j);
        return;
    }
    if (format == CLI_CSV) {
        bc_network_csv(stdout, nr);
        return;
    }
    printf("rod free (network%s): %d branches, stem %.4g mm\n", nr->time ? ", motion" : "",
           nr->branches, d->network.branch[0].length * 1e3);
    printf("%s%10s %13s %7s %12s %12s %12s\n", nr->time ? "  t [s]   " : "", "P [kPa]",
           "kappa_n [1/m]", "branch", "tip x [mm]", "tip y [mm]", "tip z [mm]");
    for (int v = 0; v < nr->done; v++)
        for (int k = 0; k < nr->branches; k++) {
            const double *t = nr->tip + 3 * (v * nr->branches + k);
            if (nr->time)
                printf("%9.4g ", nr->time[v]);
            printf("%10.4g %13.6g %7d %12.6g %12.6g %12.6g\n", nr->pressure[v] / 1e3, nr->kappa[v],
                   k, t[0] * 1e3, t[1] * 1e3, t[2] * 1e3);
        }
    if (nr->time) {
        printf("flapping amplitude over the last %.4g s (half the largest distance between two "
               "positions of the tip):\n",
               nr->window);
        for (int k = 0; k < nr->branches; k++)
            printf("  branch %d: %.6g mm\n", k, nr->amplitude[k] * 1e3);
        printf("motion: %d steps (%d rejected), %d Newton iterations over all branches at once, "
               "largest final residual %.2g, %.3g s; mass %.4g kg/m, drag c_n %.4g, c_t %.4g N "
               "s/m^2\n",
               nr->stats.steps, nr->stats.rejected, nr->stats.iterations, nr->stats.residual,
               nr->stats.time_s, nr->mass_per_length, nr->drag_normal, nr->drag_tangent);
    }
}

/* The shapes of up to 6 values, all branches, in the plane of coordinates ax, ay. */
static int write_view(const char *dir, const bc_network_run *nr, int ay, const char *name)
{
    bc_plot_def d = cli_shape_plot_def(ay == 2 ? "Branched actuator (x-z plane, to scale)"
                                               : "Branched actuator (x-y plane, to scale)");
    d.ylabel = ay == 2 ? "z [mm]" : "y [mm]";
    bc_plot *p = NULL;
    if (bc_plot_create(&d, &p) != BC_OK)
        return cli_error(CLI_FAILED, "%s", bc_last_error());
    int m = nr->done < 6 ? nr->done : 6;
    double *x = malloc(sizeof(double) * (size_t)nr->points),
           *y = malloc(sizeof(double) * (size_t)nr->points);
    for (int q = 0; q < m && x && y; q++) {
        int v = m == 1 ? nr->done - 1 : q * (nr->done - 1) / (m - 1);
        const double *xyz = nr->xyz + 3 * (size_t)nr->points * (size_t)v;
        int off = 0;
        for (int k = 0; k < nr->branches; k++) {
            int c = nr->segments[k] + 1;
            for (int i = 0; i < c; i++) {
                x[i] = xyz[3 * (off + i)] * 1e3;
                y[i] = xyz[3 * (off + i) + ay] * 1e3;
            }
            char label[64];
            if (nr->time)
                snprintf(label, sizeof label, "t = %.3g s", nr->time[v]);
            else
                snprintf(label, sizeof label, "P = %.3g kPa", nr->pressure[v] / 1e3);
            bc_plot_add_colored(p, x, y, c, k == 0 ? label : NULL, BC_PLOT_LINE, q);
            off += c;
        }
    }
    int s = x && y ? cli_save_plot(p, dir, name) : cli_error(CLI_FAILED, "out of memory");
    bc_plot_destroy(p);
    free(x);
    free(y);
    return s;
}

/* A motion's tips against time: each branch's y (up) and z (across), solid and dashed. */
static int tip_plot(const char *dir, const bc_network_run *nr)
{
    bc_plot_def d = bc_plot_def_default();
    d.title = "Tips of the branches against time (y solid, z dashed)";
    d.xlabel = "time t [s]";
    d.ylabel = "tip position [mm]";
    bc_plot *p = NULL;
    if (bc_plot_create(&d, &p) != BC_OK)
        return cli_error(CLI_FAILED, "%s", bc_last_error());
    double *y = malloc(sizeof(double) * (size_t)nr->done);
    int s = y ? CLI_OK : cli_error(CLI_FAILED, "out of memory");
    for (int k = 0; k < nr->branches && y; k++)
        for (int c = 1; c <= 2; c++) {
            for (int f = 0; f < nr->done; f++)
                y[f] = nr->tip[3 * (f * nr->branches + k) + c] * 1e3;
            char label[48];
            snprintf(label, sizeof label, "branch %d %s", k, c == 1 ? "y" : "z");
            bc_plot_add_colored(p, nr->time, y, nr->done, label,
                                c == 1 ? BC_PLOT_LINE : BC_PLOT_DASHED, k);
        }
    if (s == CLI_OK)
        s = cli_save_plot(p, dir, "tip_motion");
    bc_plot_destroy(p);
    free(y);
    return s;
}

/* A motion's frames as pictures and as a video: the side (x-y) or the top (x-z), whichever shows more of
 * the motion (the coordinate whose range over time, at some point, is the largest). */
static void network_frame_label(const void *ctx, int k, char *buf, size_t size)
{
    const bc_network_run *nr = ctx;
    snprintf(buf, size, "t = %.4g s, P = %.4g kPa", nr->time[k], nr->pressure[k] / 1e3);
}

static int write_frames(const char *dir, const bc_network_run *nr)
{
    int counts[BC_DESIGN_MAX_SEGMENTS];
    for (int k = 0; k < nr->branches; k++)
        counts[k] = nr->segments[k] + 1;
    double span[3] = {0, 0, 0};
    for (int i = 0; i < nr->points; i++)
        for (int c = 1; c <= 2; c++) {
            double lo = INFINITY, hi = -INFINITY;
            for (int f = 0; f < nr->done; f++) {
                double v = nr->xyz[3 * ((size_t)f * (size_t)nr->points + (size_t)i) + (size_t)c];
                lo = fmin(lo, v), hi = fmax(hi, v);
            }
            span[c] = fmax(span[c], hi - lo);
        }
    return cli_write_frames(dir, nr->done, nr->xyz, nr->branches, counts, span[2] > span[1] ? 2 : 1,
                            network_frame_label, nr, nr->time[nr->done - 1] - nr->time[0]);
}

/* The centerlines, one VTK file per value (a line per branch), and their series; at each
 * node the tube's outer radius [mm], the natural curvature the pressure gives, kappa_n
 * [1/mm] (the same on every branch, the engine's value at the nodes; a branch's cast
 * curvature is its shape at no pressure, not in this array), and the arc length from the
 * clamp [mm]; on each line its branch's index and the pressure [Pa] where it is known. */
typedef struct centerline_ctx {
    const bc_network_run *nr;
    const int *counts;
    const double *radius, *arc; ///< [mm] at every point
    double *kappa;              ///< this value's, at every point [1/mm]
    const double *branch;       ///< each line's branch index
    double *pressure;           ///< this value's, on every line [Pa]
} centerline_ctx;

/* Value v's centerlines, a line per branch, at its pressure (else its parameter). */
static void centerline_frame(const void *ctx, int v, bc_vtk_polylines *pl, char *title, size_t size,
                             double *time)
{
    const centerline_ctx *c = ctx;
    const bc_network_run *nr = c->nr;
    bool known = isfinite(nr->pressure[v]);
    int w = snprintf(title, size, "bubblecast branched actuator: kappa_n = %.10g 1/mm",
                     nr->kappa[v] / 1e3);
    if (known && w > 0 && (size_t)w < size)
        snprintf(title + w, size - (size_t)w, ", pressure = %.10g Pa", nr->pressure[v]);
    for (int i = 0; i < nr->points; i++)
        c->kappa[i] = nr->kappa[v] / 1e3;
    memset(pl, 0, sizeof *pl);
    pl->title = title;
    pl->lines = nr->branches;
    pl->counts = c->counts;
    pl->xyz = nr->xyz + 3 * (size_t)nr->points * (size_t)v;
    pl->point_arrays = 3;
    pl->point[0] = (bc_vtk_array){"radius", c->radius};
    pl->point[1] = (bc_vtk_array){"natural_curvature", c->kappa};
    pl->point[2] = (bc_vtk_array){"arc_length", c->arc};
    pl->line_arrays = 1;
    pl->line[0] = (bc_vtk_array){"branch", c->branch};
    if (known) {
        for (int k = 0; k < nr->branches; k++)
            c->pressure[k] = nr->pressure[v];
        pl->line_arrays = 2;
        pl->line[1] = (bc_vtk_array){"pressure_Pa", c->pressure};
    }
    *time = nr->time ? nr->time[v] : known ? nr->pressure[v] : nr->kappa[v];
}

static int write_vtk(const char *dir, const bc_network_run *nr, const bc_design *d, double radius)
{
    int counts[BC_DESIGN_MAX_SEGMENTS];
    double branch[BC_DESIGN_MAX_SEGMENTS], pressure[BC_DESIGN_MAX_SEGMENTS];
    double start[BC_DESIGN_MAX_SEGMENTS]; /* each branch's start along the actuator [mm] */
    for (int k = 0; k < nr->branches; k++) {
        counts[k] = nr->segments[k] + 1;
        branch[k] = k;
        int p = d->network.branch[k].parent;
        start[k] = p >= 0 && p < k ? start[p] + d->network.branch[p].length * 1e3 : 0;
    }
    double *buf = malloc(sizeof(double) * 3 * (size_t)nr->points);
    if (!buf)
        return cli_error(CLI_FAILED, "out of memory for the centerlines");
    double *rad = buf, *arc = buf + nr->points, *kappa = buf + 2 * (size_t)nr->points;
    int i = 0;
    for (int k = 0; k < nr->branches; k++)
        for (int j = 0; j < counts[k]; j++, i++) {
            rad[i] = radius * 1e3;
            arc[i] = start[k] + d->network.branch[k].length * 1e3 * j / (counts[k] - 1);
        }
    centerline_ctx c = {nr, counts, rad, arc, kappa, branch, pressure};
    int s = cli_write_centerlines(dir, "network", nr->done, centerline_frame, &c);
    free(buf);
    return s;
}

/* The last value's surface: every branch's tube, one closed mesh each, in one file. */
static int write_surface(const char *dir, const bc_network_run *nr, double radius)
{
    int counts[BC_DESIGN_MAX_SEGMENTS];
    for (int k = 0; k < nr->branches; k++)
        counts[k] = nr->segments[k] + 1;
    int f = nr->surface_chosen && nr->surface_frame < nr->done ? nr->surface_frame : nr->done - 1;
    return cli_write_surface(dir, nr->xyz + 3 * (size_t)nr->points * (size_t)f, nr->branches,
                             counts, NULL, radius);
}

int rod_network_write(const char *dir, int argc, char **argv, cJSON *input, cJSON *options,
                      const bc_network_run *nr, const bc_design *d, double radius)
{
    cJSON *result = bc_network_tree(nr, d);
    int s = cli_make_dir(dir) ? CLI_FAILED : CLI_OK;
    if (s == CLI_OK)
        s = cli_write_text(dir, "network.csv", network_csv_writer, nr);
    if (s == CLI_OK)
        s = cli_write_json(dir, "network.json", result);
    if (s == CLI_OK)
        s = write_view(dir, nr, 1, "shapes");
    if (s == CLI_OK)
        s = write_view(dir, nr, 2, "shapes_xz");
    if (s == CLI_OK && nr->time)
        s = tip_plot(dir, nr);
    if (s == CLI_OK && nr->time)
        s = write_frames(dir, nr);
    if (s == CLI_OK)
        s = write_vtk(dir, nr, d, radius);
    if (s == CLI_OK)
        s = write_surface(dir, nr, radius);
    return cli_finish_run(dir, argc, argv, s, input, options, result);
}
