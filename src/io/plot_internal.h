/* Internal interfaces of the plotting module (src/io/plot*.c). Not installed.
 *
 * Ticks (plot_ticks.c): "nice" steps 1, 2, 5 x 10^k on linear axes, decades on log axes;
 * labels formatted from the step so that 3 x 0.1 prints "0.3". Output (plot_output.c):
 * a cairo surface chosen by the file's extension, written and checked. Text
 * (plot_output.c): cairo's toy API with DejaVu Sans and a two-token markup, "^{...}" for
 * a superscript and "_{...}" for a subscript, used for 10^{k} labels and symbols. */
#ifndef BC_PLOT_INTERNAL_H
#define BC_PLOT_INTERNAL_H

#include "bubblecast/plot.h"

#include <cairo.h>
#include <stddef.h>

/* The largest of 1, 2, 5 x 10^k that is <= x (x finite and > 0). */
double bc_plot_nice_floor(double x);

/* Ticks k s in [lo, hi] (ends included within 1e-9 of the span) with the smallest step
 * s in 1, 2, 5 x 10^k that yields at most max_ticks (>= 2) of them. Each tick is the
 * double nearest its decimal value (0.3, not 0.30000000000000004). Writes at most
 * capacity ticks and the step to *step (may be NULL); returns the number written, or 0
 * if lo < hi are not finite or max_ticks < 2. */
int bc_plot_nice_ticks(double lo, double hi, int max_ticks, double *ticks, int capacity,
                       double *step);

/* Label of the linear tick v on an axis of step `step` whose largest |tick| is
 * `magnitude`: fixed notation with the step's decimals ("0.3", "2.5", "1500"), or
 * "m×10^{e}" markup when magnitude >= 1e5 or < 1e-3 (then zero is "0"); zero is never
 * "-0" (rounding residues below 1e-9 step count as zero); a
 * typographic minus sign (U+2212) for negatives. */
void bc_plot_tick_label(double v, double step, double magnitude, char *buf, size_t size);

#define BC_PLOT_MAX_TICKS  32
#define BC_PLOT_MAX_MINOR  256
#define BC_PLOT_LABEL_SIZE 48

/* The ticks of one axis. Values are data values (not logarithms). */
typedef struct bc_plot_ticks {
    int n_major;
    double major[BC_PLOT_MAX_TICKS];
    char label[BC_PLOT_MAX_TICKS][BC_PLOT_LABEL_SIZE]; ///< markup
    int n_minor;
    double minor[BC_PLOT_MAX_MINOR];
    char multiplier[BC_PLOT_LABEL_SIZE]; ///< "×10^{e}" shared by the labels, or ""
} bc_plot_ticks;

/* Ticks of an axis over [lo, hi]: nice linear ticks (when their largest magnitude is
 * >= 1e5 or < 1e-3, labelled by mantissas with the power of ten in `multiplier`, as
 * matplotlib's offset text does), or, when log is set (0 < lo), decades
 * 10^{k} (every 2nd, 3rd, ... decade when there are more than max_ticks, the others then
 * minor) with minor ticks at 2..9 x 10^k. A log range with fewer than two decades labels
 * the 1..9 x 10^k ticks instead, and one with fewer than two of those falls back to
 * linear ticks. */
void bc_plot_axis_ticks(double lo, double hi, int log, int max_ticks, bc_plot_ticks *out);

/* ---- Text ---------------------------------------------------------------------------- */

typedef struct bc_plot_text_box {
    double width;   ///< advance width [pt]
    double ascent;  ///< above the baseline: cap height, raised by superscripts [pt]
    double descent; ///< below the baseline [pt]
} bc_plot_text_box;

enum { BC_PLOT_TOP, BC_PLOT_MIDDLE, BC_PLOT_BASELINE, BC_PLOT_BOTTOM };

/* Select DejaVu Sans (bold if set) at the given size [pt]. */
void bc_plot_font(cairo_t *cr, double size, int bold);
/* Measure markup text in the current font. */
bc_plot_text_box bc_plot_text_measure(cairo_t *cr, const char *markup);
/* Draw markup text anchored at (x, y): halign 0 left, 0.5 centre, 1 right; valign one
 * of BC_PLOT_TOP, _MIDDLE (between cap height and baseline), _BASELINE, _BOTTOM. */
void bc_plot_text_draw(cairo_t *cr, const char *markup, double x, double y, double halign,
                       int valign);

/* ---- Output -------------------------------------------------------------------------- */

/* An open output: a cairo surface of width x height [pt] for path, chosen by the path's
 * extension (.png, .svg, .pdf, any case) and painted white, with the file already open so
 * that an unwritable path fails before anything is drawn. */
typedef struct bc_plot_output {
    cairo_surface_t *surface;
    const char *path;
    void *file; ///< FILE *
    int format;
    unsigned char *data; ///< SVG text, held until it is renumbered
    size_t size, capacity;
    int nomem;
} bc_plot_output;

/* Check that path names a file of a known format: BC_ERR_INVALID otherwise. */
int bc_plot_check_path(const char *path);
/* BC_ERR_INVALID for a bad path, BC_ERR_IO if the file cannot be opened. */
/* The same text layout on every surface: font metrics and outlines unhinted, so that the
 * SVG, the PNG and the PDF of a plot place every glyph, tick and curve alike (hinted metrics
 * differ between the image and the vector surfaces, and the labels' widths move the axes). */
void bc_plot_text_options(cairo_t *cr);
int bc_plot_output_open(bc_plot_output *out, const char *path, double width, double height);
/* Finish and write the picture, close the file: BC_ERR_IO with the path and cairo's (or
 * the C library's) reason on failure. Always releases everything. */
int bc_plot_output_close(bc_plot_output *out);
/* Release everything after a failure elsewhere; the partial file is removed. */
void bc_plot_output_abort(bc_plot_output *out);

#endif
