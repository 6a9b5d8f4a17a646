/* A design's branched actuator (its "network" section) on the rod command: the branches of
 * the design's section, the stem clamped as the free scenario's rod, each branch at its
 * parent's tip (rod.h, "Networks"), solved at each value of kappa_n in turn; printed, and
 * written with --out (network.json, network.csv, the shapes seen from above and from the
 * side, the centerlines as VTK with their series, the surface of the last shape). */
#include "rod_network.h"

#include "bubblecast/io.h"
#include "bubblecast/plot.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The branch's start frame in its parent's tip frame: turned about d1, rolled about d3. */
static void offset(double turn, double roll, double Q[9])
{
    double c = cos(turn), s = sin(turn), cr = cos(roll), sr = sin(roll);
    double A[9] = {1, 0, 0, 0, c, -s, 0, s, c}, B[9] = {cr, -sr, 0, sr, cr, 0, 0, 0, 1};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            Q[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

static cJSON *result_json(const rod_network_run *nr, const bc_design *d)
{
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "scenario", "free");
    cJSON_AddStringToObject(j, "mode", "network");
    cJSON *no = cJSON_AddObjectToObject(j, "network");
    cJSON *ba = cJSON_AddArrayToObject(no, "branches");
    for (int k = 0; k < nr->branches; k++) {
        cJSON *bo = cJSON_CreateObject();
        cJSON_AddNumberToObject(bo, "length", d->network.branch[k].length);
        cJSON_AddNumberToObject(bo, "parent", d->network.branch[k].parent);
        cJSON_AddNumberToObject(bo, "turn", d->network.branch[k].turn);
        cJSON_AddNumberToObject(bo, "roll", d->network.branch[k].roll);
        cJSON_AddNumberToObject(bo, "curvature", d->network.branch[k].curvature);
        cJSON_AddNumberToObject(bo, "segments", nr->segments[k]);
        cJSON *tip = cJSON_AddArrayToObject(bo, "tip");
        for (int v = 0; v < nr->values; v++)
            cli_json_push(tip, cJSON_CreateDoubleArray(nr->tip + 3 * (v * nr->branches + k), 3));
        cli_json_push(ba, bo);
    }
    if (nr->time) {
        cJSON_AddStringToObject(j, "integrator", "backward Euler, one Newton over all branches");
        cli_json_add(j, "time", cJSON_CreateDoubleArray(nr->time, nr->done));
        cli_json_add(j, "kinetic", cJSON_CreateDoubleArray(nr->kinetic, nr->done));
        cli_json_add(j, "potential", cJSON_CreateDoubleArray(nr->potential, nr->done));
        cJSON_AddNumberToObject(j, "amplitude_window", nr->window);
        cJSON_AddNumberToObject(j, "surface_frame",
                                nr->surface_chosen ? nr->surface_frame : nr->done - 1);
        cli_json_add(j, "amplitude", cJSON_CreateDoubleArray(nr->amplitude, nr->branches));
        cJSON_AddNumberToObject(j, "mass_per_length", nr->mass_per_length);
        cJSON_AddNumberToObject(j, "drag_normal", nr->drag_normal);
        cJSON_AddNumberToObject(j, "drag_tangent", nr->drag_tangent);
        cJSON *st = cJSON_AddObjectToObject(j, "stats");
        cJSON_AddNumberToObject(st, "steps", nr->stats.steps);
        cJSON_AddNumberToObject(st, "rejected", nr->stats.rejected);
        cJSON_AddNumberToObject(st, "iterations", nr->stats.iterations);
        cJSON_AddNumberToObject(st, "residual", nr->stats.residual);
        cJSON_AddNumberToObject(st, "time_s", nr->stats.time_s);
    }
    cli_json_add(j, "pressure", cJSON_CreateDoubleArray(nr->pressure, nr->values));
    cli_json_add(j, "kappa_n", cJSON_CreateDoubleArray(nr->kappa, nr->values));
    cli_json_add(j, "sweeps", cJSON_CreateIntArray(nr->sweeps, nr->values));
    cli_json_add(j, "mismatch", cJSON_CreateDoubleArray(nr->mismatch, nr->values));
    cli_json_add(j, "flags", cli_flags_json(nr->flags));
    return j;
}

static void write_csv(FILE *f, const void *ctx)
{
    const rod_network_run *nr = ctx;
    fprintf(f, "%spressure_Pa,kappa_n_1_per_m,branch,tip_x_m,tip_y_m,tip_z_m\n",
            nr->time ? "time_s," : "");
    for (int v = 0; v < nr->done; v++)
        for (int k = 0; k < nr->branches; k++) {
            const double *t = nr->tip + 3 * (v * nr->branches + k);
            if (nr->time)
                fprintf(f, "%.10g,", nr->time[v]);
            fprintf(f, "%.10g,%.10g,%d,%.10g,%.10g,%.10g\n", nr->pressure[v], nr->kappa[v], k, t[0],
                    t[1], t[2]);
        }
}

void rod_network_print(cli_format format, const rod_network_run *nr, const bc_design *d)
{
    if (format == CLI_JSON) {
        cJSON *j = result_json(nr, d);
        cli_print_json(j);
        cJSON_Delete(j);
        return;
    }
    if (format == CLI_CSV) {
        write_csv(stdout, nr);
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

void rod_network_run_free(rod_network_run *nr)
{
    free(nr->time);
    free(nr->kinetic);
    free(nr->potential);
    free(nr->pressure);
    free(nr->kappa);
    free(nr->tip);
    free(nr->sweeps);
    free(nr->mismatch);
    free(nr->xyz);
    memset(nr, 0, sizeof *nr);
}

/* The design's branches (segments in proportion to their lengths, the longest with the
 * setup's), and the arrays for `values` values. */
static int branches(const rod_setup *rs, const bc_design *d, double kappa_n, int values,
                    bc_rod_branch *b, rod_network_run *nr)
{
    int n = d->network.n;
    double Lmax = 0;
    for (int k = 0; k < n; k++)
        Lmax = fmax(Lmax, d->network.branch[k].length);
    int total = 0;
    for (int k = 0; k < n; k++) {
        rod_setup s = *rs;
        s.length = d->network.branch[k].length;
        s.segments = (int)fmax(4, lround(rs->segments * s.length / Lmax));
        nr->segments[k] = s.segments;
        total += s.segments + 1;
        b[k].def = rod_setup_def(&s);
        b[k].def.kappa_n = kappa_n;
        /* an arc in the plane normal to d1, towards d2: a natural bend about d1 (rod.h's
         * convention: u0 = (-1, 0, 0) k turns d3 towards d2) */
        b[k].def.intrinsic_curvature[0] = -d->network.branch[k].curvature;
        b[k].parent = d->network.branch[k].parent;
        offset(d->network.branch[k].turn, d->network.branch[k].roll, b[k].offset);
    }
    nr->branches = n;
    nr->values = values;
    nr->points = total;
    nr->pressure = malloc(sizeof(double) * (size_t)values);
    nr->kappa = malloc(sizeof(double) * (size_t)values);
    nr->tip = malloc(sizeof(double) * 3 * (size_t)values * (size_t)n);
    nr->sweeps = malloc(sizeof(int) * (size_t)values);
    nr->mismatch = malloc(sizeof(double) * (size_t)values);
    nr->xyz = malloc(sizeof(double) * 3 * (size_t)total * (size_t)values);
    if (!nr->pressure || !nr->kappa || !nr->tip || !nr->sweeps || !nr->mismatch || !nr->xyz)
        return cli_error(CLI_FAILED, "out of memory for the network");
    return CLI_OK;
}

/* Value v's tips and centerlines from the network's current state. */
static void capture(bc_rod_network *net, rod_network_run *nr, int v)
{
    double *xyz = nr->xyz + 3 * (size_t)nr->points * (size_t)v;
    for (int k = 0; k < nr->branches; k++) {
        bc_rod *r = bc_rod_network_branch(net, k);
        int c = nr->segments[k] + 1;
        bc_rod_centerline(r, xyz, c);
        memcpy(nr->tip + 3 * (v * nr->branches + k), xyz + 3 * (c - 1), sizeof(double) * 3);
        xyz += 3 * c;
    }
    nr->done = v + 1;
}

int rod_network_run_values(const rod_setup *rs, const bc_design *d, const double *kappa,
                           const double *pressure, int values, rod_network_run *nr)
{
    memset(nr, 0, sizeof *nr);
    int n = d->network.n;
    bc_rod_branch b[BC_DESIGN_MAX_SEGMENTS];
    if (branches(rs, d, 0, values, b, nr))
        return CLI_FAILED;
    bc_rod_network *net = NULL;
    if (bc_rod_network_create(b, n, &net) != BC_OK)
        return cli_error(CLI_BAD_INPUT, "network: %s", bc_last_error());
    int s = CLI_OK;
    for (int v = 0; v < values; v++) {
        double mis;
        int its;
        if (bc_rod_network_solve(net, kappa[v], &mis, &its) != BC_OK) {
            s = cli_error(CLI_FAILED, "network at kappa_n = %g 1/m: %s", kappa[v], bc_last_error());
            break;
        }
        nr->pressure[v] = pressure ? pressure[v] : NAN;
        nr->kappa[v] = kappa[v];
        nr->sweeps[v] = its;
        nr->mismatch[v] = mis;
        capture(net, nr, v);
    }
    bc_rod_network_destroy(net);
    return s;
}

/* Half the largest distance between two positions of each tip over the frames in the
 * window at the end of the motion. */
static void amplitudes(rod_network_run *nr)
{
    int f1 = nr->done - 1;
    double t0 = nr->time[f1] - nr->window * (1 + 1e-9);
    for (int k = 0; k < nr->branches; k++) {
        double m = 0;
        for (int a = f1; a >= 0 && nr->time[a] >= t0; a--)
            for (int b = a - 1; b >= 0 && nr->time[b] >= t0; b--) {
                const double *p = nr->tip + 3 * (a * nr->branches + k),
                             *q = nr->tip + 3 * (b * nr->branches + k);
                m = fmax(m, hypot(hypot(p[0] - q[0], p[1] - q[1]), p[2] - q[2]));
            }
        nr->amplitude[k] = 0.5 * m;
    }
}

int rod_network_run_motion(const rod_setup *rs, const bc_design *d, const rod_curvature *c,
                           const rod_program *g, const bc_rod_dynamics *dyn, int frames,
                           double window, rod_network_run *nr)
{
    memset(nr, 0, sizeof *nr);
    int n = d->network.n;
    rod_motion_ctx ctx = {g, c, 0, 0};
    double k0 = rod_motion_kappa(0, &ctx);
    if (ctx.failed)
        return cli_error(CLI_FAILED, "the curvature model has no equilibrium at P = %g kPa",
                         ctx.failed_p / 1e3);
    bc_rod_branch b[BC_DESIGN_MAX_SEGMENTS];
    if (branches(rs, d, k0, frames, b, nr))
        return CLI_FAILED;
    nr->time = malloc(sizeof(double) * (size_t)frames);
    nr->kinetic = malloc(sizeof(double) * (size_t)frames);
    nr->potential = malloc(sizeof(double) * (size_t)frames);
    if (!nr->time || !nr->kinetic || !nr->potential)
        return cli_error(CLI_FAILED, "out of memory for %d frames", frames);
    nr->window = window;
    nr->mass_per_length = dyn->mass_per_length;
    nr->drag_normal = dyn->drag_normal;
    nr->drag_tangent = dyn->drag_tangent;
    bc_rod_network *net = NULL;
    if (bc_rod_network_create(b, n, &net) != BC_OK)
        return cli_error(CLI_BAD_INPUT, "network: %s", bc_last_error());
    int s = CLI_OK;
    if (bc_rod_network_dynamics_start(net, dyn) != BC_OK)
        s = cli_error(CLI_FAILED, "network: the rest state: %s", bc_last_error());
    for (int f = 0; f < frames && s == CLI_OK; f++) {
        cli_progress("network motion", f + 1, frames);
        double t = g->duration * f / (frames - 1);
        if (f > 0) {
            bc_rod_stats st;
            int a = bc_rod_network_advance(net, t, rod_motion_kappa, &ctx, &st);
            rod_stats_add(&nr->stats, &st);
            nr->stats.residual = fmax(nr->stats.residual, st.residual);
            if (ctx.failed) {
                s = cli_error(CLI_FAILED,
                              "the curvature model has no equilibrium at P = %g kPa (t = %g s): "
                              "the actuator cannot be inflated there",
                              ctx.failed_p / 1e3, t);
                break;
            }
            if (a != BC_OK) {
                s = cli_error(CLI_FAILED, "the network's motion stopped before t = %g s: %s", t,
                              bc_last_error());
                break;
            }
        }
        double K, V;
        bc_rod_network_dynamics_state(net, NULL, &K, &V, NULL);
        nr->time[f] = t;
        nr->pressure[f] = rod_program_pressure(g, t);
        nr->kappa[f] = rod_motion_kappa(t, &ctx);
        nr->sweeps[f] = 0;
        nr->mismatch[f] = 0;
        nr->kinetic[f] = K;
        nr->potential[f] = V;
        capture(net, nr, f);
    }
    bc_rod_network_destroy(net);
    if (nr->done > 1)
        amplitudes(nr);
    return s;
}

/* The shapes of up to 6 values, all branches, in the plane of coordinates ax, ay. */
static int write_view(const char *dir, const rod_network_run *nr, int ay, const char *name)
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
static int tip_plot(const char *dir, const rod_network_run *nr)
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

/* A motion's frames as pictures: the side (x-y) or the top (x-z), whichever shows more of
 * the motion (the coordinate whose range over time, at some point, is the largest). */
static void network_frame_label(const void *ctx, int k, char *buf, size_t size)
{
    const rod_network_run *nr = ctx;
    snprintf(buf, size, "t = %.4g s, P = %.4g kPa", nr->time[k], nr->pressure[k] / 1e3);
}

static int write_frames(const char *dir, const rod_network_run *nr)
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
                            network_frame_label, nr);
}

/* The centerlines, one VTK file per value (a line per branch), and their series. */
typedef struct centerline_ctx {
    const rod_network_run *nr;
    const int *counts;
} centerline_ctx;

/* Value v's centerlines, a line per branch, at its pressure (else its parameter). */
static void centerline_frame(const void *ctx, int v, bc_vtk_polylines *pl, char *title, size_t size,
                             double *time)
{
    (void)title, (void)size;
    const centerline_ctx *c = ctx;
    const rod_network_run *nr = c->nr;
    bc_vtk_polylines p = {"bubblecast branched actuator",
                          nr->branches,
                          c->counts,
                          nr->xyz + 3 * (size_t)nr->points * (size_t)v,
                          NULL,
                          NULL,
                          NULL,
                          NULL};
    *pl = p;
    *time = nr->time ? nr->time[v] : isfinite(nr->pressure[v]) ? nr->pressure[v] : nr->kappa[v];
}

static int write_vtk(const char *dir, const rod_network_run *nr)
{
    int counts[BC_DESIGN_MAX_SEGMENTS];
    for (int k = 0; k < nr->branches; k++)
        counts[k] = nr->segments[k] + 1;
    centerline_ctx c = {nr, counts};
    return cli_write_centerlines(dir, "network", nr->done, centerline_frame, &c);
}

/* The last value's surface: every branch's tube, one closed mesh each, in one file. */
static int write_surface(const char *dir, const rod_network_run *nr, double radius)
{
    int counts[BC_DESIGN_MAX_SEGMENTS];
    for (int k = 0; k < nr->branches; k++)
        counts[k] = nr->segments[k] + 1;
    int f = nr->surface_chosen && nr->surface_frame < nr->done ? nr->surface_frame : nr->done - 1;
    return cli_write_surface(dir, nr->xyz + 3 * (size_t)nr->points * (size_t)f, nr->branches,
                             counts, NULL, radius);
}

int rod_network_write(const char *dir, int argc, char **argv, cJSON *input, cJSON *options,
                      const rod_network_run *nr, const bc_design *d, double radius)
{
    cJSON *result = result_json(nr, d);
    int s = cli_make_dir(dir) ? CLI_FAILED : CLI_OK;
    if (s == CLI_OK)
        s = cli_write_text(dir, "network.csv", write_csv, nr);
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
        s = write_vtk(dir, nr);
    if (s == CLI_OK)
        s = write_surface(dir, nr, radius);
    return cli_finish_run(dir, argc, argv, s, input, options, result);
}
