/* docs_plots: the validation plots of docs/, regenerated from the CSV files the tests write.
 *
 *   ctest --preset release && ./build/release/docs_plots build/release/validation docs/models/img
 *
 * Each figure is a list of curves, each curve two named columns of one CSV file, optionally
 * only the rows where a third column has a given value. A missing file is reported and its
 * curves left out; the tool fails only if no figure could be drawn. */
#include "bubblecast/plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_ROWS 200000
#define MAX_COLS 16

typedef struct curve {
    const char *file, *x, *y;
    const char *label;
    bc_plot_style style;
    const char *where;     /* column name, or NULL */
    double equals;         /* value of that column */
    double xscale, yscale; /* multiply the columns (0 means 1) */
} curve;

typedef struct figure {
    const char *name, *title, *xlabel, *ylabel;
    int xlog, ylog;
    curve curves[8];
    int equal_aspect;
} figure;

static const figure k_figures[] = {
    {"deposition",
     "Deposited film, Eq. 1 (beta = 2.65)",
     "capillary number Ca",
     "h_i / R",
     1,
     1,
     {{"deposition.csv", "ca", "h_over_R", "Eq. 1", BC_PLOT_LINE, NULL, 0, 0, 0},
      {"deposition.csv", "ca", "bretherton", "Bretherton 1.34 Ca^(2/3)", BC_PLOT_DASHED, NULL, 0, 0,
       0},
      {"deposition.csv", "ca", "saturation", "saturation 1/beta", BC_PLOT_DASHED, NULL, 0, 0, 0}},
     0},
    {"film_shape",
     "Drained film: similarity shape g(psi)",
     "psi [deg]",
     "h(psi) / h(0)",
     0,
     0,
     {{"film_shape.csv", "psi_rad", "g_closed_form", "closed form", BC_PLOT_LINE, NULL, 0,
       57.29577951308232, 0},
      {"film_shape.csv", "psi_rad", "g_ode", "ODE, RK8(9)", BC_PLOT_DASHED, NULL, 0,
       57.29577951308232, 0},
      {"thin_film_shape.csv", "psi_rad", "h_over_apex", "thin-film PDE, late time", BC_PLOT_MARKERS,
       NULL, 0, 57.29577951308232, 0}},
     0},
    {"thin_film_apex",
     "Apex drainage: finite volumes vs closed form",
     "reduced time T [s]",
     "apex thickness [m]",
     1,
     1,
     {{"thin_film_apex.csv", "reduced_time_s", "apex_exact_m",
       "1/h^2 = 1/h_i^2 + 2 rho g T/(3 mu0 R)", BC_PLOT_LINE, NULL, 0, 0, 0},
      {"thin_film_apex.csv", "reduced_time_s", "apex_numeric_m", "finite volumes", BC_PLOT_MARKERS,
       NULL, 0, 0, 0}},
     0},
    {"bath_sweep",
     "Film-bath junction against Bond number",
     "Bond number rho g a^2 / gamma",
     "psi* [deg]",
     1,
     0,
     {{"bath_sweep.csv", "bond", "psi_star_rad", "Young-Laplace bath", BC_PLOT_LINE_MARKERS, NULL,
       0, 0, 57.29577951308232}},
     0},
    {"bath_surfaces",
     "Bath free surfaces (zero contact angle)",
     "x / a",
     "y / a",
     0,
     0,
     {{"bath_surface_bo0.01.csv", "x_over_a", "y_over_a", "Bo = 0.01", BC_PLOT_LINE, NULL, 0, 0, 0},
      {"bath_surface_bo1.csv", "x_over_a", "y_over_a", "Bo = 1", BC_PLOT_LINE, NULL, 0, 0, 0},
      {"bath_surface_bo3.09.csv", "x_over_a", "y_over_a", "Bo = 3.09", BC_PLOT_LINE, NULL, 0, 0, 0},
      {"bath_surface_bo100.csv", "x_over_a", "y_over_a", "Bo = 100", BC_PLOT_LINE, NULL, 0, 0, 0}},
     1},
    {"profiles",
     "Wall thickness, VPS-32, tau_w = 300 s (cf. paper Fig. 2c)",
     "psi [deg]",
     "h [mm]",
     0,
     1,
     {{"cast_profiles.csv", "psi_rad", "h_m", "R = 1.6 mm", BC_PLOT_LINE, "radius_m", 1.6e-3,
       57.29577951308232, 1e3},
      {"cast_profiles.csv", "psi_rad", "h_m", "R = 2.4 mm", BC_PLOT_LINE, "radius_m", 2.4e-3,
       57.29577951308232, 1e3},
      {"cast_profiles.csv", "psi_rad", "h_m", "R = 3.2 mm", BC_PLOT_LINE, "radius_m", 3.2e-3,
       57.29577951308232, 1e3}},
     0},
    {"convergence",
     "Observed convergence",
     "resolution (steps, points, cells)",
     "error",
     1,
     1,
     {{"bath_convergence.csv", "steps", "err_psi", "bath psi*, RK4 (order 4)", BC_PLOT_LINE_MARKERS,
       NULL, 0, 0, 0},
      {"section_convergence.csv", "n", "err_I", "section I_x, polygon (order 2)",
       BC_PLOT_LINE_MARKERS, NULL, 0, 0, 0},
      {"thin_film_convergence.csv", "cells", "err_apex", "thin-film apex, finite volumes",
       BC_PLOT_LINE_MARKERS, NULL, 0, 0, 0},
      {"profile_convergence.csv", "steps", "err_h", "profile h(psi) in the bath, rms / R",
       BC_PLOT_LINE_MARKERS, NULL, 0, 0, 0}},
     0},
};

typedef struct table {
    int cols, rows;
    char names[MAX_COLS][64];
    double *data; /* rows x cols */
} table;

static int read_table(const char *path, table *t)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    char line[4096];
    t->cols = t->rows = 0;
    t->data = NULL;
    while (fgets(line, sizeof line, f) && line[0] == '#') {
    }
    for (char *tok = strtok(line, ",\r\n"); tok && t->cols < MAX_COLS; tok = strtok(NULL, ",\r\n"))
        snprintf(t->names[t->cols++], sizeof t->names[0], "%s", tok);
    t->data = malloc(sizeof(double) * MAX_COLS * MAX_ROWS);
    while (t->data && t->rows < MAX_ROWS && fgets(line, sizeof line, f)) {
        char *p = line;
        for (int c = 0; c < t->cols; c++) {
            t->data[t->rows * t->cols + c] = strtod(p, &p);
            if (*p == ',')
                p++;
        }
        t->rows++;
    }
    fclose(f);
    return t->data ? 0 : -1;
}

static int column(const table *t, const char *name)
{
    for (int c = 0; c < t->cols; c++)
        if (strcmp(t->names[c], name) == 0)
            return c;
    return -1;
}

static int add_curve(bc_plot *p, const char *dir, const curve *c)
{
    char path[2048];
    snprintf(path, sizeof path, "%s/%s", dir, c->file);
    table t;
    if (read_table(path, &t) != 0) {
        fprintf(stderr, "docs_plots: %s: missing, curve '%s' left out\n", path, c->label);
        return 0;
    }
    int cx = column(&t, c->x), cy = column(&t, c->y), cw = c->where ? column(&t, c->where) : -1;
    if (cx < 0 || cy < 0 || (c->where && cw < 0)) {
        fprintf(stderr, "docs_plots: %s: no column %s or %s\n", path, c->x, c->y);
        free(t.data);
        return 0;
    }
    double *x = malloc(sizeof(double) * (t.rows + 1)), *y = malloc(sizeof(double) * (t.rows + 1));
    int n = 0;
    for (int r = 0; r < t.rows; r++) {
        const double *row = t.data + r * t.cols;
        if (cw >= 0 && fabs(row[cw] - c->equals) > 1e-9 * fabs(c->equals))
            continue;
        x[n] = row[cx] * (c->xscale ? c->xscale : 1);
        y[n] = row[cy] * (c->yscale ? c->yscale : 1);
        n++;
    }
    int added = n > 0 && bc_plot_add(p, x, y, n, c->label, c->style) == 0;
    free(x);
    free(y);
    free(t.data);
    return added;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: docs_plots VALIDATION_DIR IMAGE_DIR\n");
        return 2;
    }
    int drawn = 0;
    for (size_t k = 0; k < sizeof k_figures / sizeof k_figures[0]; k++) {
        const figure *fg = &k_figures[k];
        bc_plot_def d = bc_plot_def_default();
        d.title = fg->title;
        d.xlabel = fg->xlabel;
        d.ylabel = fg->ylabel;
        d.xlog = fg->xlog;
        d.ylog = fg->ylog;
        d.equal_aspect = fg->equal_aspect;
        bc_plot *p = NULL;
        if (bc_plot_create(&d, &p) != 0)
            return 1;
        int curves = 0;
        for (int c = 0; c < 8 && fg->curves[c].file; c++)
            curves += add_curve(p, argv[1], &fg->curves[c]);
        if (curves) {
            char path[2048];
            snprintf(path, sizeof path, "%s/%s.png", argv[2], fg->name);
            if (bc_plot_save(p, path) == 0) {
                drawn++;
                printf("%s\n", path);
            } else {
                fprintf(stderr, "docs_plots: %s: %s\n", path, bc_last_error());
            }
        }
        bc_plot_destroy(p);
    }
    return drawn ? 0 : 1;
}
