/* The picture shared by the measurements (image.c): read by Leptonica, its grey levels,
 * the elastomer's brightness relative to the background's, and the mask of the largest
 * piece of elastomer. Not installed. */
#ifndef BC_MEASURE_INTERNAL_H
#define BC_MEASURE_INTERNAL_H

#include "bubblecast/exp_measure.h"

#include <stdbool.h>

struct Pix;

typedef struct bc_mpicture {
    int w, h;
    unsigned char *gray; ///< w x h, row 0 on top (bc_malloc)
    double *level;       ///< the smoothed picture as 0 (background) to 1 (elastomer)
    struct Pix *object;  ///< 1 bpp: the largest connected piece of elastomer
    struct Pix *holes;   ///< 1 bpp: the background enclosed by it
    bool dark;           ///< the elastomer is darker than the background
    double contrast;     ///< mean |elastomer - background| [grey levels]
    double object_area;  ///< pixels of object
} bc_mpicture;

/* Read, grey, level and segment. what names the measurement in messages. */
int bc_mpicture_load(const bc_measure_image *img, const char *what, bc_mpicture *p);
void bc_mpicture_free(bc_mpicture *p);

/* The level at (x, y) [px], bilinear (0 outside). */
double bc_mpicture_level(const bc_mpicture *p, double x, double y);
/* A 1 bpp pixel (0 outside). */
int bc_mpicture_bit(struct Pix *m, int x, int y);

/* Where the level crosses 1/2 along the line (x0, y0) + t (dx, dy) (unit direction) for t in
 * [t0 - reach, t0 + reach], rising (background to elastomer) or not: the crossing nearest
 * t0, linear between samples a quarter pixel apart. false if none. */
bool bc_mpicture_edge(const bc_mpicture *p, double x0, double y0, double dx, double dy, double t0,
                      double reach, bool rising, double *t);

/* Solve the n x n system a x = b (n <= 6) in place, by Gaussian elimination with partial
 * pivoting; false if singular. */
bool bc_measure_solve(double a[6][6], double b[6], int n);

/* The least-squares circle through n points: algebraic (Kasa) first, then the geometric
 * distances by Gauss-Newton. rms of the distances. */
int bc_measure_fit_circle(const double *x, const double *y, int n, double *cx, double *cy,
                          double *r, double *rms);

#endif
