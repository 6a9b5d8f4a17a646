/* A picture of a cast cross-section, drawn to scale.
 *
 * Geometry (cast.h): origin on the tube axis, y up, psi the central angle from the top,
 * a point at radius r and angle psi at (r sin psi, r cos psi); page coordinates
 * (c_x + k x, c_y - k y) with one scale k [pt/m] for both axes, so the picture is
 * undistorted. The cured elastomer is the disc of radius R minus the void, whose outline
 * (film inner surface, then the meniscus) comes from bc_cast_void_outline. It is shaded
 * in two tints split along the rays psi = +-psi*, psi* the contact angle of the meniscus
 * on the film: the drained film (|psi| < psi*, the upper wall of thickness ~ h_f) and the
 * bath (the liquid pooled below the meniscus, cured in place). The meniscus is outlined
 * in the bath's colour, the film's inner surface in the film's.
 *
 * Annotations: R and h_f (top left) with a key to the two tints (top right), the angle
 * psi* marked from the vertical to the right-hand contact point, a scale bar of the
 * largest 1, 2, 5 x 10^k length not above half the radius (bottom left) and psi* in
 * degrees (bottom right). Text is 3.2% of the picture's side, less if a band's text would
 * not fit. */
#include "plot_internal.h"

#include "core/core.h"

#include <math.h>
#include <stdio.h>

#define FILM_POINTS 181

static const double g_film_fill[3] = {0.70, 0.834, 0.909};  /* 30% of #0072B2 */
static const double g_film_line[3] = {0.0, 0.447, 0.698};   /* #0072B2 */
static const double g_bath_fill[3] = {0.950, 0.811, 0.700}; /* 30% of #D55E00 */
static const double g_bath_line[3] = {0.835, 0.369, 0.0};   /* #D55E00 */

typedef struct frame {
    double cx, cy, k; ///< page centre [pt] and scale [pt/m]
} frame;

static double page_x(const frame *f, double x) { return f->cx + f->k * x; }
static double page_y(const frame *f, double y) { return f->cy - f->k * y; }

static void rgb(cairo_t *cr, const double c[3]) { cairo_set_source_rgb(cr, c[0], c[1], c[2]); }

static int check_cast(const bc_cast_result *c)
{
    int s;
    if ((s = bc_check_positive("cast.radius", c->radius, "m")))
        return s;
    if ((s = bc_check_range("cast.h_f", c->h_f, "m", 0, false, c->radius, true)))
        return s;
    if (c->bath.n < 2 || c->bath.n > BC_BATH_MAX_POINTS)
        return bc_error(BC_ERR_INVALID, "cast.bath.n = %d: must be in [2, %d]", c->bath.n,
                        BC_BATH_MAX_POINTS);
    if ((s = bc_check_range("cast.bath.contact_psi", c->bath.contact_psi, "rad", 0, true, BC_PI,
                            false)))
        return s;
    for (int i = 0; i < c->bath.n; i++)
        if (!isfinite(c->bath.x[i]) || !isfinite(c->bath.y[i]))
            return bc_error(BC_ERR_INVALID, "cast.bath point %d = (%g, %g) m: must be finite", i,
                            c->bath.x[i], c->bath.y[i]);
    return BC_OK;
}

/* The void's outline from the casting model, in freshly allocated arrays. */
static int void_outline(const bc_cast_result *c, double **x, double **y, int *n)
{
    int capacity = 2 * FILM_POINTS + 2 * c->bath.n + 16;
    for (int attempt = 0; attempt < 2; attempt++) {
        *x = bc_malloc((size_t)capacity * sizeof(double));
        *y = bc_malloc((size_t)capacity * sizeof(double));
        if (!*x || !*y) {
            bc_free(*x);
            bc_free(*y);
            return BC_ERR_NOMEM;
        }
        int count = 0;
        int s = bc_cast_void_outline(c, FILM_POINTS, *x, *y, capacity, &count);
        if (s >= 0 && count >= 3 && count <= capacity) {
            for (int i = 0; i < count; i++)
                if (!(fabs((*x)[i]) <= 2 * c->radius && fabs((*y)[i]) <= 2 * c->radius)) {
                    int e = bc_error(BC_ERR_INVALID,
                                     "section picture: void outline point %d = (%g, %g) m: "
                                     "must be finite and inside the tube",
                                     i, (*x)[i], (*y)[i]);
                    bc_free(*x);
                    bc_free(*y);
                    *x = *y = NULL;
                    return e;
                }
            *n = count;
            return BC_OK;
        }
        bc_free(*x);
        bc_free(*y);
        *x = *y = NULL;
        if (count > capacity && attempt == 0) {
            capacity = count; /* asked for more room: once */
            continue;
        }
        if (s < 0)
            return bc_error_context(s, "section picture: ");
        return bc_error(BC_ERR_INVALID,
                        "section picture: void outline has %d points: needs 3 to %d", count,
                        capacity);
    }
    return bc_error(BC_ERR_INVALID, "section picture: void outline does not fit");
}

/* The elastomer: the disc minus the void (even-odd). */
static void solid_path(cairo_t *cr, const frame *f, double radius, const double *x, const double *y,
                       int n)
{
    cairo_new_path(cr);
    cairo_arc(cr, f->cx, f->cy, f->k * radius, 0, 2 * BC_PI);
    cairo_close_path(cr);
    cairo_move_to(cr, page_x(f, x[0]), page_y(f, y[0]));
    for (int i = 1; i < n; i++)
        cairo_line_to(cr, page_x(f, x[i]), page_y(f, y[i]));
    cairo_close_path(cr);
}

static void swatch(cairo_t *cr, double x, double y, double s, const double fill[3],
                   const double line[3])
{
    cairo_rectangle(cr, x, y - s, s, s);
    rgb(cr, fill);
    cairo_fill_preserve(cr);
    rgb(cr, line);
    cairo_stroke(cr);
}

static void length_text(double len, char *buf, size_t size)
{
    if (len >= 1e-3)
        snprintf(buf, size, "%g mm", len * 1e3);
    else
        snprintf(buf, size, "%g \xc2\xb5m", len * 1e6);
}

static void draw(cairo_t *cr, const bc_cast_result *c, double size, const double *vx,
                 const double *vy, int nv)
{
    double fs = fmin(28, fmax(8, 0.032 * size)), u = fs / 10, edge = 0.8 * fs;
    double band = 2.6 * fs;
    double rpx = 0.5 * (size - 2 * band) - 0.4 * fs;
    frame f = {0.5 * size, 0.5 * size, rpx / c->radius};
    double lw = fmax(0.6, 0.8 * u);

    /* The two tints: bath everywhere, the film over the wedge |psi| < psi*. */
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
    solid_path(cr, &f, c->radius, vx, vy, nv);
    rgb(cr, g_bath_fill);
    cairo_fill(cr);
    cairo_save(cr);
    double psi = c->bath.contact_psi;
    cairo_move_to(cr, f.cx, f.cy);
    cairo_arc(cr, f.cx, f.cy, 2 * rpx, -psi - 0.5 * BC_PI, psi - 0.5 * BC_PI);
    cairo_close_path(cr);
    cairo_clip(cr);
    /* ... and outside the film's thinnest inner radius, so that a void lying above the
     * axis does not tint the bath inside the wedge. */
    double r_in = (c->radius - bc_cast_thickness_at(c, psi)) * f.k;
    cairo_new_path(cr);
    cairo_arc(cr, f.cx, f.cy, 2 * rpx, 0, 2 * BC_PI);
    cairo_new_sub_path(cr);
    cairo_arc(cr, f.cx, f.cy, fmax(0.0, 0.999 * r_in), 0, 2 * BC_PI);
    cairo_clip(cr);
    solid_path(cr, &f, c->radius, vx, vy, nv);
    rgb(cr, g_film_fill);
    cairo_fill(cr);
    cairo_restore(cr);

    /* Outlines: the mould wall, the film's inner surface, the meniscus on both sides. */
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_set_line_width(cr, lw);
    cairo_new_path(cr);
    cairo_arc(cr, f.cx, f.cy, rpx, 0, 2 * BC_PI);
    cairo_stroke(cr);
    cairo_move_to(cr, page_x(&f, vx[0]), page_y(&f, vy[0]));
    for (int i = 1; i < nv; i++)
        cairo_line_to(cr, page_x(&f, vx[i]), page_y(&f, vy[i]));
    cairo_close_path(cr);
    rgb(cr, g_film_line);
    cairo_stroke(cr);
    const bc_bath *b = &c->bath;
    for (int side = -1; side <= 1; side += 2) {
        cairo_move_to(cr, page_x(&f, side * b->x[0]), page_y(&f, b->y[0]));
        for (int i = 1; i < b->n; i++)
            cairo_line_to(cr, page_x(&f, side * b->x[i]), page_y(&f, b->y[i]));
    }
    rgb(cr, g_bath_line);
    cairo_set_line_width(cr, 1.8 * u);
    cairo_stroke(cr);
    for (int side = -1; side <= 1; side += 2) {
        cairo_new_sub_path(cr);
        cairo_arc(cr, page_x(&f, side * b->x[b->n - 1]), page_y(&f, b->y[b->n - 1]), 2.2 * u, 0,
                  2 * BC_PI);
    }
    cairo_fill(cr);

    /* The angle psi*, from the vertical to the right-hand contact. */
    double cx = page_x(&f, b->x[b->n - 1]), cy = page_y(&f, b->y[b->n - 1]);
    double arm = hypot(cx - f.cx, cy - f.cy), arc = fmin(0.22 * rpx, 0.6 * arm);
    double dash[2] = {3 * u, 2 * u};
    cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
    cairo_set_line_width(cr, 0.7 * u);
    cairo_set_dash(cr, dash, 2, 0);
    cairo_move_to(cr, f.cx, f.cy - arm);
    cairo_line_to(cr, f.cx, f.cy);
    cairo_line_to(cr, cx, cy);
    cairo_stroke(cr);
    cairo_set_dash(cr, NULL, 0, 0);
    cairo_arc(cr, f.cx, f.cy, arc, -0.5 * BC_PI, psi - 0.5 * BC_PI);
    cairo_stroke(cr);
    char text[160], bar[32];
    bc_plot_font(cr, fs, 0);
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
    double mid = 0.5 * psi, lr = arc + 0.9 * fs;
    bc_plot_text_draw(cr, "\xcf\x88*", f.cx + lr * sin(mid), f.cy - lr * cos(mid), 0.5,
                      BC_PLOT_MIDDLE);

    /* Top band: dimensions on the left, the key on the right, smaller if they collide. */
    const char *keys[2] = {"bath", "drained film"};
    snprintf(text, sizeof text, "R = %.3g mm,  h_{f} = %.3g \xc2\xb5m", c->radius * 1e3,
             c->h_f * 1e6);
    double need = bc_plot_text_measure(cr, text).width + 4.4 * fs;
    for (int i = 0; i < 2; i++)
        need += bc_plot_text_measure(cr, keys[i]).width;
    double tfs = fs * fmin(1.0, (size - 2 * edge) / need);
    bc_plot_font(cr, tfs, 0);
    cairo_set_source_rgb(cr, 0, 0, 0);
    double top = edge + 0.5 * fs;
    bc_plot_text_draw(cr, text, edge, top, 0, BC_PLOT_MIDDLE);
    double sw = 0.8 * tfs, x = size - edge;
    const double *fills[2] = {g_bath_fill, g_film_fill}, *lines[2] = {g_bath_line, g_film_line};
    cairo_set_line_width(cr, lw);
    for (int i = 0; i < 2; i++) {
        bc_plot_text_box t = bc_plot_text_measure(cr, keys[i]);
        x -= t.width;
        cairo_set_source_rgb(cr, 0, 0, 0);
        bc_plot_text_draw(cr, keys[i], x, top, 0, BC_PLOT_MIDDLE);
        x -= 0.4 * tfs + sw;
        swatch(cr, x, top + 0.5 * sw, sw, fills[i], lines[i]);
        x -= 1.2 * tfs;
    }

    /* Bottom band: scale bar on the left, psi* on the right. */
    double len = bc_plot_nice_floor(0.5 * c->radius);
    double bar_px = f.k * len, base = size - edge - 0.5 * u;
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    cairo_set_line_width(cr, 2 * u);
    cairo_move_to(cr, edge, base - u);
    cairo_line_to(cr, edge + bar_px, base - u);
    cairo_stroke(cr);
    cairo_set_line_width(cr, lw);
    cairo_move_to(cr, edge + 0.5 * lw, base);
    cairo_line_to(cr, edge + 0.5 * lw, base - 0.6 * fs);
    cairo_move_to(cr, edge + bar_px - 0.5 * lw, base);
    cairo_line_to(cr, edge + bar_px - 0.5 * lw, base - 0.6 * fs);
    cairo_stroke(cr);
    length_text(len, bar, sizeof bar);
    bc_plot_font(cr, fs, 0);
    double bar_w = fmax(bar_px, bc_plot_text_measure(cr, bar).width);
    bc_plot_text_draw(cr, bar, edge + 0.5 * bar_px, base - 0.9 * fs, 0.5, BC_PLOT_BASELINE);
    snprintf(text, sizeof text, "meniscus contact \xcf\x88* = %.1f\xc2\xb0", psi * 180 / BC_PI);
    double room = size - 2 * edge - bar_w - 1.5 * fs;
    bc_plot_font(cr, fs * fmin(1.0, room / bc_plot_text_measure(cr, text).width), 0);
    bc_plot_text_draw(cr, text, size - edge, base, 1.0, BC_PLOT_BASELINE);
}

static int bc_plot_section_c_locale(const bc_cast_result *cast, double size, const char *path)
{
    if (!cast)
        return bc_error(BC_ERR_INVALID, "bc_plot_section: cast must not be NULL");
    int s = bc_check_range("section picture size", size, "pt", 64, false, 16384, false);
    if (s || (s = check_cast(cast)) || (s = bc_plot_check_path(path)))
        return s;
    double *vx = NULL, *vy = NULL;
    int nv = 0;
    if ((s = void_outline(cast, &vx, &vy, &nv)))
        return s;
    bc_plot_output out;
    if ((s = bc_plot_output_open(&out, path, size, size))) {
        bc_free(vx);
        bc_free(vy);
        return s;
    }
    cairo_t *cr = cairo_create(out.surface);
    bc_plot_text_options(cr);
    draw(cr, cast, size, vx, vy, nv);
    cairo_status_t st = cairo_status(cr);
    cairo_destroy(cr);
    bc_free(vx);
    bc_free(vy);
    if (st != CAIRO_STATUS_SUCCESS) {
        bc_plot_output_abort(&out);
        return bc_error(BC_ERR_IO, "section picture '%s': drawing failed: %s", path,
                        cairo_status_to_string(st));
    }
    return bc_plot_output_close(&out);
}

int bc_plot_section(const bc_cast_result *cast, double size, const char *path)
{
    void *locale = bc_c_locale_enter();
    int result_ = bc_plot_section_c_locale(cast, size, path);
    bc_c_locale_leave(locale);
    return result_;
}
