/* The picture of docs/architecture.md: the layers of bubblecast and who calls whom, drawn
 * with cairo into docs/figures/architecture.svg and .png.
 *
 *   architecture [OUT_DIR]   (default docs/figures)
 */
#include <cairo-svg.h>
#include <cairo.h>
#include <stdio.h>
#include <string.h>

#define W 900
#define H 600

typedef struct box {
    double x, y, w, h;
    const char *title, *line1, *line2;
    double r, g, b; /* fill */
} box;

static const box k_boxes[] = {
    /* the layers over the library: they parse, print, write, never compute */
    {20, 20, 200, 86, "command line", "app/: options -> definition,", "print and write", .93, .93,
     .93},
    {240, 20, 200, 86, "report, studio", "app/cmd_run.c, cmd_serve.c:", "HTML; the page (HTTP)", .93,
     .93, .93},
    {460, 20, 200, 86, "Python binding", "python/ (ctypes): NumPy,", "observer, loads", .93, .93,
     .93},
    {680, 20, 200, 86, "your C program", "examples/c: find_package,", "pkg-config", .93, .93, .93},
    /* the flat interface for foreign functions */
    {460, 140, 200, 84, "flat interface", "src/api (api.h): JSON in,", "handles and arrays out", .86,
     .91, .97},
    /* the experiment layer */
    {20, 250, 860, 96, "experiment layer  src/experiment (experiment.h, exp_*.h)",
     "cast, bend (scaling, energy, FEM), rod (free, block, hang, pull, lift), motion, network,",
     "programs (fingers, shape, lift, Monte Carlo), the whole chain:  def_init -> run(observer) -> result -> destroy",
     .84, .93, .86},
    /* the one serialisation */
    {20, 386, 300, 80, "serialisation  src/io", "results as JSON and CSV (the only one),",
     "designs, units, VTK, STL, plots", .99, .93, .82},
    /* the models */
    {340, 386, 540, 80, "models", "src/cast  src/section  src/inflate  src/mold", "src/rod  src/program",
     .97, .88, .88},
    {20, 506, 860, 64, "core  src/core", "status and thread-local messages, allocator, checks, C locale",
     NULL, .92, .92, .92},
};

static void text(cairo_t *cr, double x, double y, const char *s, double size, int bold)
{
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr, s, &e);
    cairo_move_to(cr, x - e.width / 2 - e.x_bearing, y);
    cairo_show_text(cr, s);
}

static void draw_box(cairo_t *cr, const box *b)
{
    cairo_rectangle(cr, b->x, b->y, b->w, b->h);
    cairo_set_source_rgb(cr, b->r, b->g, b->b);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, .25, .25, .25);
    cairo_set_line_width(cr, 1.2);
    cairo_stroke(cr);
    double cx = b->x + b->w / 2;
    int lines = 1 + (b->line1 != NULL) + (b->line2 != NULL);
    double y = b->y + b->h / 2 - (lines - 1) * 10 + 5;
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, cx, y, b->title, 14, 1);
    if (b->line1)
        text(cr, cx, y + 20, b->line1, 12, 0);
    if (b->line2)
        text(cr, cx, y + 38, b->line2, 12, 0);
}

/* An arrow from (x0, y0) to (x1, y1): who calls whom. */
static void arrow(cairo_t *cr, double x0, double y0, double x1, double y1)
{
    cairo_set_source_rgb(cr, .15, .3, .6);
    cairo_set_line_width(cr, 2);
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
    cairo_stroke(cr);
    double dx = x1 - x0, dy = y1 - y0, n = dx * dx + dy * dy;
    if (n <= 0)
        return;
    double l = 9, s = 4.5, ux, uy;
    n = 1 / __builtin_sqrt(n);
    ux = dx * n;
    uy = dy * n;
    cairo_move_to(cr, x1, y1);
    cairo_line_to(cr, x1 - l * ux + s * uy, y1 - l * uy - s * ux);
    cairo_line_to(cr, x1 - l * ux - s * uy, y1 - l * uy + s * ux);
    cairo_close_path(cr);
    cairo_fill(cr);
}

static void draw(cairo_t *cr)
{
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    for (size_t k = 0; k < sizeof k_boxes / sizeof k_boxes[0]; k++)
        draw_box(cr, &k_boxes[k]);
    /* the layers call the experiments (the binding through the flat interface) */
    arrow(cr, 120, 106, 120, 250);
    arrow(cr, 340, 106, 340, 250);
    arrow(cr, 560, 106, 560, 140);
    arrow(cr, 560, 224, 560, 250);
    arrow(cr, 780, 106, 780, 250);
    /* and print and write through the one serialisation (round the experiments' box) */
    cairo_set_source_rgb(cr, .15, .3, .6);
    cairo_set_line_width(cr, 2);
    cairo_move_to(cr, 20, 63);
    cairo_line_to(cr, 10, 63);
    cairo_line_to(cr, 10, 426);
    cairo_stroke(cr);
    arrow(cr, 10, 426, 20, 426);
    /* the experiments run the models and serialise their results */
    arrow(cr, 610, 346, 610, 386);
    arrow(cr, 170, 346, 170, 386);
    /* everything stands on the core */
    arrow(cr, 450, 466, 450, 506);
    cairo_set_source_rgb(cr, .15, .3, .6);
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_ITALIC, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 11);
    cairo_move_to(cr, 128, 182);
    cairo_show_text(cr, "calls");
    cairo_save(cr);
    cairo_move_to(cr, 7, 372);
    cairo_rotate(cr, -1.5707963267948966);
    cairo_show_text(cr, "prints, writes");
    cairo_restore(cr);
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "docs/figures";
    char path[1024];
    snprintf(path, sizeof path, "%s/architecture.svg", dir);
    cairo_surface_t *svg = cairo_svg_surface_create(path, W, H);
    cairo_t *cr = cairo_create(svg);
    draw(cr);
    cairo_destroy(cr);
    cairo_surface_finish(svg);
    int bad = cairo_surface_status(svg) != CAIRO_STATUS_SUCCESS;
    cairo_surface_destroy(svg);
    cairo_surface_t *png = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 2 * W, 2 * H);
    cr = cairo_create(png);
    cairo_scale(cr, 2, 2);
    draw(cr);
    cairo_destroy(cr);
    snprintf(path, sizeof path, "%s/architecture.png", dir);
    bad |= cairo_surface_write_to_png(png, path) != CAIRO_STATUS_SUCCESS;
    cairo_surface_destroy(png);
    if (bad) {
        fprintf(stderr, "architecture: could not write %s\n", path);
        return 1;
    }
    printf("architecture: %s/architecture.svg and .png\n", dir);
    return 0;
}
