/* bubblecast: measurements from photographs, as experiments (experiment.h's life cycle).
 *
 * The section (bc_exp_measure_section_*): a photograph of a cut cross-section of an actuator,
 * a disc of elastomer of radius R with an off-centre void near its top (Jones et al., Nature
 * 599, 229, 2021, Fig. 2): the outer circle, the void's outline and the wall's thickness
 * along the rays from the circle's centre, h(psi), psi from the top, the membrane
 * h_f = h(0), as `bubblecast bend --profile` reads it.
 *
 * The centerline (bc_exp_measure_centerline_*): a photograph of a bent actuator (a tube with
 * a rounded free end) on a contrasting background: its centerline from the clamp, its
 * length, its curvature along s and mean curvature, its tip angle and, hanging, its depth
 * below the clamp and its end-to-end distance.
 *
 * The picture is read by Leptonica (PNG, JPEG, TIFF, BMP, PNM, WebP as its build allows);
 * the elastomer may be darker or lighter than the background (found from the picture's
 * border, which must be background), under uneven lighting (each of the background and the
 * elastomer's brightness fitted by a quadratic in x and y). The scale is the picture's
 * pixels per metre, parsed from text by bc_measure_scale_parse ("200px/mm", "5um/px").
 *
 *     bc_exp_measure_section_def def;
 *     bc_exp_measure_section_def_init(&def);
 *     def.path = "section.png";
 *     bc_measure_scale_parse("200px/mm", &def.scale);
 *     bc_exp_measure_section_result *r = NULL;
 *     int s = bc_exp_measure_section_run(&def, NULL, &r);  // r->h_f, r->radius, r->psi, r->h
 *     bc_exp_measure_section_destroy(r);
 *
 * Errors leave *out NULL, bc_last_error() saying what is wrong: BC_ERR_INVALID for a scale or
 * an option out of range, BC_ERR_PARSE for a file that is not an image Leptonica reads,
 * BC_ERR_IO for a file that cannot be read, BC_ERR_NO_CONVERGENCE when no section (no
 * actuator) is found in the picture. */
#ifndef BUBBLECAST_EXP_MEASURE_H
#define BUBBLECAST_EXP_MEASURE_H

#include "bubblecast/base.h"
#include "bubblecast/experiment.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A picture's scale as typed: "200px/mm", "2e5px/m", "5um/px", "0.005mm/px" (units of
 * length m, cm, mm, um or µm, nm, in); into pixels per metre [px/m], from 1 px/m to
 * 1e10 px/m. BC_ERR_INVALID with a message naming the text otherwise. */
int bc_measure_scale_parse(const char *text, double *pixels_per_metre);

/* Where psi = 0 (the top) of a section is. */
typedef enum bc_measure_top {
    BC_MEASURE_TOP_THINNEST = 0, ///< the direction of the thinnest wall (the void's offset)
    BC_MEASURE_TOP_UP = 1,       ///< the picture's up
} bc_measure_top;

/* The side of the picture the actuator is clamped at. */
typedef enum bc_measure_side {
    BC_MEASURE_LEFT = 0,
    BC_MEASURE_RIGHT = 1,
    BC_MEASURE_TOP = 2,
    BC_MEASURE_BOTTOM = 3,
} bc_measure_side;

/* "thinnest", "up" / "left", "right", "top", "bottom", and back (-1: none). */
const char *bc_measure_top_name(int top);
int bc_measure_top_find(const char *name);
const char *bc_measure_side_name(int side);
int bc_measure_side_find(const char *name);

/* A measurement's options as a JSON object of the command line's names, without the
 * dashes: "scale" ("200px/mm"), and "top", "points" (section) or "clamp", "hanging",
 * "window" (centerline), on top of def's values; the scale is needed. The command line's
 * messages. */
struct bc_exp_measure_section_def;
struct bc_exp_measure_centerline_def;
int bc_exp_measure_section_def_from_json(const char *options_json,
                                         struct bc_exp_measure_section_def *def);
int bc_exp_measure_centerline_def_from_json(const char *options_json,
                                            struct bc_exp_measure_centerline_def *def);

/* The picture: a file, or its bytes in memory. */
typedef struct bc_measure_image {
    const char *path;          ///< the file (NULL: data)
    const unsigned char *data; ///< the encoded picture (PNG, JPEG...), borrowed
    size_t size;               ///< its bytes
} bc_measure_image;

/* ---- The section ----------------------------------------------------------------------- */

#define BC_MEASURE_PROFILE_MAX 4097

typedef struct bc_exp_measure_section_def {
    bc_measure_image image;
    double scale;       ///< [px/m] (NaN: not given, an error)
    int top;            ///< bc_measure_top (default the thinnest wall)
    int profile_points; ///< samples of h(psi) from 0 to pi (default 181; 3 to 4097)
    int rays;           ///< rays around the void (default 1440; 64 to 20000)
} bc_exp_measure_section_def;

typedef struct bc_exp_measure_section_result {
    int status;
    int width, height;   ///< the picture [px]
    double scale;        ///< [px/m]
    unsigned char *gray; ///< the picture in grey, width x height, row 0 on top (overlay)
    bool dark;           ///< the elastomer is darker than the background
    double contrast;     ///< elastomer minus background, mean, in grey levels [0-255]
    /* the outer circle, in the picture's pixels (x right, y down, from the top left
     * corner's centre) and in metres */
    double centre_x, centre_y; ///< [px]
    double radius_px;          ///< [px]
    double radius;             ///< R [m]
    double circle_rms;         ///< rms distance of the boundary points from the circle [m]
    int boundary_points;       ///< points of the outer boundary fitted
    /* the void */
    bool void_found;
    double void_area;              ///< [m^2]
    double void_offset;            ///< its centroid's distance from the circle's centre [m]
    double top_angle;              ///< psi = 0's direction, clockwise from the picture's up [rad]
    int outline_points;            ///< the void's outline: one point per ray
    double *outline_x, *outline_y; ///< [px], in the picture
    /* the wall, both halves averaged */
    int profile_points;
    double *psi;         ///< 0 to pi [rad]
    double *h;           ///< [m]
    double h_f;          ///< h(0) [m]
    double h_min, h_max; ///< [m]
    double asymmetry;    ///< rms of h(psi) - h(-psi) over the mean wall [-]
    char message[256];   ///< how the top was found, or why it failed
} bc_exp_measure_section_result;

void bc_exp_measure_section_def_init(bc_exp_measure_section_def *def);
int bc_exp_measure_section_run(const bc_exp_measure_section_def *def, const bc_observer *obs,
                               bc_exp_measure_section_result **out);
void bc_exp_measure_section_destroy(bc_exp_measure_section_result *r);
/* What `bubblecast measure section --format json` prints (SI units); free with bc_io_free. */
char *bc_exp_measure_section_json(const bc_exp_measure_section_result *r);
/* The profile as `bubblecast bend --profile` reads it: psi_deg,h_um. */
int bc_exp_measure_section_csv(const bc_exp_measure_section_result *r, FILE *f);
/* The picture with the circle, the void's outline and rays of h(psi) drawn, as PNG. */
int bc_exp_measure_section_overlay(const bc_exp_measure_section_result *r, FILE *f);

/* ---- The centerline ---------------------------------------------------------------------- */

typedef struct bc_exp_measure_centerline_def {
    bc_measure_image image;
    double scale;  ///< [px/m] (NaN: not given, an error)
    int clamp;     ///< bc_measure_side (default left)
    bool hanging;  ///< also the depth below the clamp and the end-to-end distance
    double window; ///< the smoothing window's half-width [m] (NaN: the tube's radius)
} bc_exp_measure_centerline_def;

typedef struct bc_exp_measure_centerline_result {
    int status;
    int width, height;
    double scale;        ///< [px/m]
    unsigned char *gray; ///< the picture in grey (overlay)
    bool dark;
    double contrast;
    int clamp; ///< bc_measure_side
    /* the centerline from the clamp to one tube radius before the tip, at 1 px spacing */
    int points;
    double *px, *py;       ///< in the picture [px] (x right, y down)
    double *x, *y;         ///< from the clamp point, x right, y up [m]
    double *s;             ///< arc length from the clamp [m]
    double *theta;         ///< tangent angle, counterclockwise from the picture's x, a
                           ///< local line over s +- window; at the two ends the ends'
                           ///< tangents (fitted over 6 windows) [rad]
    double *kappa;         ///< curvature d theta / ds, the local line's slope [1/m]
    double tube_radius;    ///< a: half the tube's width, median along it [m]
    double length;         ///< the centerline's length, clamp to the cap's centre [m]
    double length_to_tip;  ///< length + a: to the tip of the rounded end [m]
    double mean_curvature; ///< (theta(L) - theta(0)) / L [1/m]
    double tip_angle;      ///< theta(L) - theta(0): the clamp's tangent to the end's,
                           ///< unwrapped, counterclockwise positive [rad]
    double window;         ///< the smoothing half-width used [m]
    double tip_x, tip_y;   ///< the tip in the picture [px]
    bool hanging;
    double hang_depth;   ///< the centerline's end below the clamp point [m] (hanging)
    double end_to_end;   ///< the clamp point to the centerline's end [m] (hanging)
    int branches_pruned; ///< skeleton branches left out (spurs)
    char message[256];
} bc_exp_measure_centerline_result;

void bc_exp_measure_centerline_def_init(bc_exp_measure_centerline_def *def);
int bc_exp_measure_centerline_run(const bc_exp_measure_centerline_def *def, const bc_observer *obs,
                                  bc_exp_measure_centerline_result **out);
void bc_exp_measure_centerline_destroy(bc_exp_measure_centerline_result *r);
char *bc_exp_measure_centerline_json(const bc_exp_measure_centerline_result *r);
/* s_mm,x_mm,y_mm,theta_deg,kappa_1_per_m */
int bc_exp_measure_centerline_csv(const bc_exp_measure_centerline_result *r, FILE *f);
int bc_exp_measure_centerline_overlay(const bc_exp_measure_centerline_result *r, FILE *f);

#ifdef __cplusplus
}
#endif
#endif
