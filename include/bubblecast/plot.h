/* bubblecast: plots and pictures, drawn with cairo.
 *
 * A plot is a set of curves on linear or logarithmic axes with ticks, labels, a title and
 * a legend, saved as PNG, SVG or PDF by the file's extension. Pictures of the actuator's
 * cross-section are drawn to scale. Text needs fonts-dejavu-core on the machine. */
#ifndef BUBBLECAST_PLOT_H
#define BUBBLECAST_PLOT_H

#include "bubblecast/base.h"
#include "bubblecast/cast.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct bc_plot bc_plot;

typedef struct bc_plot_def {
    double width;       ///< [pt] (1 pt = 1 px in PNG), typ. 640
    double height;      ///< [pt], typ. 440
    const char *title;  ///< may be NULL
    const char *xlabel; ///< may be NULL
    const char *ylabel; ///< may be NULL
    int xlog;           ///< logarithmic x axis
    int ylog;           ///< logarithmic y axis
    double xmin, xmax;  ///< axis range; NaN (default) for automatic
    double ymin, ymax;  ///< axis range; NaN (default) for automatic
    int equal_aspect;   ///< one unit on x is as long as one on y (linear axes; for shapes)
} bc_plot_def;

bc_plot_def bc_plot_def_default(void);

typedef enum bc_plot_style {
    BC_PLOT_LINE = 0,    ///< solid line
    BC_PLOT_DASHED = 1,  ///< dashed line
    BC_PLOT_MARKERS = 2, ///< markers only (data points)
    BC_PLOT_LINE_MARKERS = 3,
    BC_PLOT_BAND = 4, ///< the points as a closed polygon, filled half-transparent, under
                      ///< the curves (bc_plot_add_band builds it from two bounds)
} bc_plot_style;

/* The strings of def are copied. */
int bc_plot_create(const bc_plot_def *def, bc_plot **out);
void bc_plot_destroy(bc_plot *p);

/* Add a curve of n points (copied). Points with non-finite coordinates, or non-positive
 * ones on a log axis, are skipped (a line breaks there). label may be NULL (no legend
 * entry). Colours cycle through a fixed, colour-blind-safe palette. */
int bc_plot_add(bc_plot *p, const double *x, const double *y, int n, const char *label,
                bc_plot_style style);

/* The same with the palette's colour number color (>= 0), so that several curves (the
 * outer and inner boundaries of one shape) share a colour; -1 is bc_plot_add's choice. */
int bc_plot_add_colored(bc_plot *p, const double *x, const double *y, int n, const char *label,
                        bc_plot_style style, int color);

/* A shaded band between lo(x) and hi(x) (an uncertainty band), n >= 2 points, drawn under
 * the curves in the palette's colour color (-1: the next), its legend a filled swatch. */
int bc_plot_add_band(bc_plot *p, const double *x, const double *lo, const double *hi, int n,
                     const char *label, int color);

/* Save as .png, .svg or .pdf (by extension); BC_ERR_IO or BC_ERR_INVALID otherwise. */
int bc_plot_save(const bc_plot *p, const char *path);

/* A picture of a cast cross-section drawn to scale: the solid wall, the drained film and
 * the bath shaded apart, the void, a scale bar and the membrane thickness annotated.
 * Format by extension as above; size [pt] of the square picture. */
int bc_plot_section(const bc_cast_result *cast, double size, const char *path);

#ifdef __cplusplus
}
#endif
#endif
