/* The measurements drawn over their picture, as PNG (cairo): what was found, to be looked
 * at before the numbers are used. */
#include "bubblecast/exp_measure.h"

#include "core/core.h"

#include <cairo.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

static cairo_status_t to_file(void *closure, const unsigned char *data, unsigned int length)
{
    return fwrite(data, 1, length, (FILE *)closure) == length ? CAIRO_STATUS_SUCCESS
                                                              : CAIRO_STATUS_WRITE_ERROR;
}

/* The grey picture as a cairo surface (NULL: out of memory). */
static cairo_surface_t *picture(const unsigned char *gray, int w, int h)
{
    cairo_surface_t *sf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    if (cairo_surface_status(sf) != CAIRO_STATUS_SUCCESS) {
        cairo_surface_destroy(sf);
        return NULL;
    }
    cairo_surface_flush(sf);
    unsigned char *d = cairo_image_surface_get_data(sf);
    int stride = cairo_image_surface_get_stride(sf);
    for (int y = 0; y < h; y++) {
        unsigned int *row = (unsigned int *)(void *)(d + (size_t)y * (size_t)stride);
        for (int x = 0; x < w; x++) {
            unsigned v = gray[(size_t)y * (size_t)w + x];
            row[x] = (v << 16) | (v << 8) | v;
        }
    }
    cairo_surface_mark_dirty(sf);
    return sf;
}

static int finish(cairo_surface_t *sf, cairo_t *cr, FILE *f, const char *what)
{
    int bad = cairo_status(cr) != CAIRO_STATUS_SUCCESS;
    cairo_destroy(cr);
    bad = bad || cairo_surface_write_to_png_stream(sf, to_file, f) != CAIRO_STATUS_SUCCESS;
    cairo_surface_destroy(sf);
    return bad ? bc_error(BC_ERR_IO, "%s overlay: cannot draw or write the PNG", what) : BC_OK;
}

static void label(cairo_t *cr, double x, double y, double size, const char *text)
{
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    cairo_set_font_size(cr, size);
    cairo_move_to(cr, x, y);
    cairo_text_path(cr, text);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, size / 6);
    cairo_stroke_preserve(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_fill(cr);
}

int bc_exp_measure_section_overlay(const bc_exp_measure_section_result *r, FILE *f)
{
    if (!r || !f || !r->gray)
        return bc_error(BC_ERR_INVALID, "section overlay: no result or no stream");
    cairo_surface_t *sf = picture(r->gray, r->width, r->height);
    if (!sf)
        return bc_error(BC_ERR_NOMEM, "out of memory drawing the overlay");
    cairo_t *cr = cairo_create(sf);
    double lw = fmax(1.5, r->radius_px / 150);
    cairo_set_line_width(cr, lw);
    /* the outer circle, red, and its centre */
    cairo_set_source_rgb(cr, 0.9, 0.1, 0.1);
    cairo_arc(cr, r->centre_x, r->centre_y, r->radius_px, 0, 2 * BC_PI);
    cairo_stroke(cr);
    cairo_arc(cr, r->centre_x, r->centre_y, 2 * lw, 0, 2 * BC_PI);
    cairo_fill(cr);
    /* the void's outline, cyan */
    cairo_set_source_rgb(cr, 0.0, 0.8, 0.9);
    for (int i = 0; i < r->outline_points; i++)
        (i ? cairo_line_to : cairo_move_to)(cr, r->outline_x[i], r->outline_y[i]);
    cairo_close_path(cr);
    cairo_stroke(cr);
    /* rays of h(psi) every 30 degrees on both sides, green; psi = 0 thicker, yellow */
    double ux = sin(r->top_angle), uy = -cos(r->top_angle);
    for (int deg = -150; deg <= 180; deg += 30) {
        double a = deg * BC_PI / 180, c = cos(a), sn = sin(a);
        double dx = ux * c - uy * sn, dy = ux * sn + uy * c;
        int j = (int)lround(fabs(a) / BC_PI * (r->profile_points - 1));
        double hp = r->h[j] * r->scale, rin = r->radius_px - hp;
        cairo_set_line_width(cr, deg == 0 ? 2.5 * lw : 1.5 * lw);
        if (deg == 0)
            cairo_set_source_rgb(cr, 1.0, 0.85, 0.0);
        else
            cairo_set_source_rgb(cr, 0.1, 0.85, 0.2);
        cairo_move_to(cr, r->centre_x + rin * dx, r->centre_y + rin * dy);
        cairo_line_to(cr, r->centre_x + r->radius_px * dx, r->centre_y + r->radius_px * dy);
        cairo_stroke(cr);
        cairo_set_line_width(cr, 0.5 * lw);
        cairo_move_to(cr, r->centre_x, r->centre_y);
        cairo_line_to(cr, r->centre_x + rin * dx, r->centre_y + rin * dy);
        cairo_stroke(cr);
    }
    char text[160];
    double size = fmax(12, r->width / 40.0);
    snprintf(text, sizeof text, "R = %.4g mm   h_f = %.4g \u00b5m   (circle rms %.2g \u00b5m)",
             r->radius * 1e3, r->h_f * 1e6, r->circle_rms * 1e6);
    label(cr, size / 2, 1.4 * size, size, text);
    return finish(sf, cr, f, "section");
}

int bc_exp_measure_centerline_overlay(const bc_exp_measure_centerline_result *r, FILE *f)
{
    if (!r || !f || !r->gray)
        return bc_error(BC_ERR_INVALID, "centerline overlay: no result or no stream");
    cairo_surface_t *sf = picture(r->gray, r->width, r->height);
    if (!sf)
        return bc_error(BC_ERR_NOMEM, "out of memory drawing the overlay");
    cairo_t *cr = cairo_create(sf);
    double a = r->tube_radius * r->scale, lw = fmax(1.5, a / 10);
    cairo_set_line_width(cr, lw);
    cairo_set_source_rgb(cr, 0.9, 0.1, 0.1);
    for (int i = 0; i < r->points; i++)
        (i ? cairo_line_to : cairo_move_to)(cr, r->px[i], r->py[i]);
    cairo_stroke(cr);
    /* the clamp point (blue), the centerline's end with the rounded end's circle (yellow),
     * the tip (green), and the tangents at both ends */
    int n = r->points - 1;
    cairo_set_source_rgb(cr, 0.2, 0.4, 1.0);
    cairo_arc(cr, r->px[0], r->py[0], 3 * lw, 0, 2 * BC_PI);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 1.0, 0.85, 0.0);
    cairo_arc(cr, r->px[n], r->py[n], a, 0, 2 * BC_PI);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.1, 0.85, 0.2);
    cairo_arc(cr, r->tip_x, r->tip_y, 3 * lw, 0, 2 * BC_PI);
    cairo_fill(cr);
    double len = 4 * a;
    cairo_set_source_rgb(cr, 0.2, 0.4, 1.0);
    cairo_move_to(cr, r->px[0], r->py[0]);
    cairo_line_to(cr, r->px[0] + len * cos(r->theta[0]), r->py[0] - len * sin(r->theta[0]));
    cairo_move_to(cr, r->px[n], r->py[n]);
    cairo_line_to(cr, r->px[n] + len * cos(r->theta[n]), r->py[n] - len * sin(r->theta[n]));
    cairo_stroke(cr);
    char text[200];
    double size = fmax(12, r->width / 45.0);
    snprintf(text, sizeof text, "L = %.4g mm   mean \u03ba = %.4g 1/m   tip angle %.1f\u00b0",
             r->length * 1e3, r->mean_curvature, r->tip_angle * 180 / BC_PI);
    label(cr, size / 2, 1.4 * size, size, text);
    return finish(sf, cr, f, "centerline");
}
