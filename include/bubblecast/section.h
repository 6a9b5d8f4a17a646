/* bubblecast: the cured cross-section, its geometry and stiffness.
 *
 * The section is a disc of radius R with a void, given as a closed polygon (from the cast
 * model, or built from a measured thickness profile h(psi)). Areas, centroids and second
 * moments follow from Green's theorem on the polygon, exactly for the polygon and with
 * second-order convergence to a smooth outline as it is refined. The actuator bends in the
 * vertical plane (membrane on top), so the bending stiffness is B = E I_x with E = 3 G and
 * I_x the second moment of the solid about its horizontal centroidal axis. */
#ifndef BUBBLECAST_SECTION_H
#define BUBBLECAST_SECTION_H

#include "bubblecast/base.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct bc_section {
    double radius;             ///< outer radius R [m]
    double solid_area;         ///< [m^2]
    double void_area;          ///< [m^2]
    double solid_centroid_y;   ///< height of the solid's centroid [m]
    double void_centroid_y;    ///< height of the void's centroid [m]
    double offset;             ///< void centroid minus solid centroid [m]
    double second_moment;      ///< I_x of the solid about its horizontal centroidal axis [m^4]
    double second_moment_y;    ///< I_y of the solid about its vertical centroidal axis [m^4]
    double void_second_moment; ///< I_x of the void about the solid's centroidal axis [m^4]
    double void_first_moment;  ///< S_v: first moment of the void about that axis [m^3]
    double membrane_thickness; ///< wall thickness at the apex psi = 0 [m]
    double max_thickness;      ///< largest wall thickness along the rays [m]
    double min_thickness;      ///< smallest wall thickness along the rays [m]
} bc_section;

/* Properties of a disc of radius R with a void bounded by the closed polygon (x, y),
 * counterclockwise or clockwise, first point not repeated, n >= 3. The polygon must lie
 * inside the disc (checked). Thicknesses are measured along rays from the axis. */
int bc_section_from_outline(double radius, const double *x, const double *y, int n,
                            bc_section *out);

/* The section a cast leaves (cast.h): its void's outline (bc_cast_void_outline, film_points
 * per side of the film, 400 typical) through bc_section_from_outline, with the areas
 * exact rather than the polygon's: solid_area the liquid the bubble deposited,
 * cast->deposited_area = pi (R^2 - (R - h_i)^2), which the drainage and the bath conserve
 * (to 1e-12), and void_area = pi R^2 - solid_area. The polygon's chords cut the void's
 * curved outline short, by about 6e-6 of the solid with 400 points; the centroids and second
 * moments are the polygon's (second order in the spacing). */
struct bc_cast_result;
int bc_section_from_cast(const struct bc_cast_result *cast, int film_points, bc_section *out);

/* The void outline of a star-shaped profile h(psi) given at m samples
 * 0 = psi_0 < ... < psi_(m-1) = pi (symmetric about the vertical; 0 < h < R), mirrored to a
 * closed polygon of 2 m - 2 points written to x, y (capacity >= 2 m - 2). */
int bc_section_outline_from_profile(double radius, const double *psi, const double *h, int m,
                                    double *x, double *y, int capacity, int *count);

/* The section of a concentric annulus of wall thickness t, in closed form. */
int bc_section_annulus(double radius, double thickness, bc_section *out);

/* Bending stiffness B = 3 G I_x [N m^2]. */
double bc_section_bending_stiffness(const bc_section *s, double shear_modulus);

/* ---- Wall-thickness profiles -------------------------------------------------------- */

#define BC_SECTION_PROFILE_MAX 4097

/* The wall of a section as its thickness along the rays from the axis, h(psi), symmetric
 * about the vertical, sampled at n points 0 = psi_0 < ... < psi_(n-1) = pi and interpolated
 * by monotone piecewise cubics (Steffen 1990: C1, no overshoot at the film-bath kink). The
 * void must be star-shaped about the axis (0 < h < R). Plain data: no allocation. */
typedef struct bc_profile {
    double radius;                       ///< outer radius R [m]
    int n;                               ///< samples, 2..BC_SECTION_PROFILE_MAX
    double psi[BC_SECTION_PROFILE_MAX];  ///< central angle from the top [rad]
    double h[BC_SECTION_PROFILE_MAX];    ///< wall thickness [m]
    double dh[BC_SECTION_PROFILE_MAX];   ///< dh/dpsi at the samples (Steffen) [m/rad]
    double membrane_half_angle;          ///< psi* of the thin membrane if known, else NaN [rad]
} bc_profile;

/* From samples (psi strictly increasing from 0 to pi, 0 < h < R); psi* unknown (NaN). */
int bc_profile_from_samples(double radius, const double *psi, const double *h, int n,
                            bc_profile *out);
/* A concentric annulus of wall thickness t. */
int bc_profile_uniform(double radius, double thickness, int n, bc_profile *out);
/* h(psi) at any psi in [-pi, pi] (h(-psi) = h(psi)) [m]; NaN outside. */
double bc_profile_thickness(const bc_profile *p, double psi);
/* dh/dpsi at any psi in [-pi, pi] [m/rad]; NaN outside. */
double bc_profile_slope(const bc_profile *p, double psi);

#ifdef __cplusplus
}
#endif
#endif
