/* A cut cross-section measured from its photograph (exp_measure.h).
 *
 * The section (Jones et al., Nature 599, 229, 2021, Fig. 2; docs/models/cast.md) is a disc of
 * radius R with a void near its top; the wall's thickness along the ray at angle psi from
 * the top, from the disc's centre, is h(psi) = R - r_v(psi), r_v the void's outline's
 * distance from the centre (section.h's convention: the rays from the axis).
 *
 *  1. The picture is levelled and segmented (image.c): the section is the largest piece of
 *     elastomer, the void the largest hole in it.
 *  2. The outer boundary: along `rays` rays from the centroid of the filled disc, the last
 *     pixel of the disc, then the crossing of the level 1/2 within 4 px of it. The circle is
 *     fitted to these points, algebraically (Kasa) then by the geometric distances
 *     (Gauss-Newton); points more than 3 rms + 1 px off are dropped and it is fitted again
 *     (a nick in the cut).
 *  3. The top: by default the direction of the thinnest wall, taken as the direction from
 *     the circle's centre to the void's centroid (a void nearer the top is the thinner wall
 *     there; for a void centred within 1/2 px the picture's up is taken and said); or the
 *     picture's up (BC_MEASURE_TOP_UP).
 *  4. The void: along the same rays from the circle's centre, which must lie in the void,
 *     the first pixel out of the void, then the crossing of 1/2 within 4 px of it: r_v.
 *  5. The profile at psi_j = j pi / (n - 1): the mean of h over the rays within half a
 *     sample's spacing of +psi_j and -psi_j (the section's symmetry about the vertical: the
 *     two halves averaged, which also cancels a small error in the top's direction to first
 *     order); h_f = h(0). */
#include "bubblecast/exp_measure.h"

#include "core/core.h"
#include "measure/measure_internal.h"
#include "measure/lept.h"


#include <math.h>
#include <stdio.h>
#include <string.h>

enum { PROFILE_DEFAULT = 181, RAYS_DEFAULT = 1440, RAYS_MIN = 64, RAYS_MAX = 20000 };
#define EDGE_REACH 4.0 /* px: the level's crossing sought this far from the mask's edge */

void bc_exp_measure_section_def_init(bc_exp_measure_section_def *def)
{
    memset(def, 0, sizeof *def);
    def->scale = NAN;
    def->top = BC_MEASURE_TOP_THINNEST;
    def->profile_points = PROFILE_DEFAULT;
    def->rays = RAYS_DEFAULT;
}

void bc_exp_measure_section_destroy(bc_exp_measure_section_result *r)
{
    if (!r)
        return;
    bc_free(r->gray);
    bc_free(r->outline_x);
    bc_free(r->outline_y);
    bc_free(r->psi);
    bc_free(r->h);
    bc_free(r);
}

static int check_scale(double scale)
{
    if (isnan(scale))
        return bc_error(BC_ERR_INVALID, "scale: not given: the picture's pixels per length "
                                        "(e.g. 200px/mm or 5um/px)");
    if (!(scale >= 1 && scale <= 1e10))
        return bc_error(BC_ERR_INVALID, "scale = %g px/m: must be 1 to 1e10 px/m", scale);
    return BC_OK;
}

static int check_def(const bc_exp_measure_section_def *d)
{
    if (!d)
        return bc_error(BC_ERR_INVALID, "measure section: the definition is NULL");
    int s = check_scale(d->scale);
    if (s)
        return s;
    if (d->top != BC_MEASURE_TOP_THINNEST && d->top != BC_MEASURE_TOP_UP)
        return bc_error(BC_ERR_INVALID, "top = %d: must be thinnest (0) or up (1)", d->top);
    if (d->profile_points < 3 || d->profile_points > BC_MEASURE_PROFILE_MAX)
        return bc_error(BC_ERR_INVALID, "profile points = %d: must be 3 to %d", d->profile_points,
                        BC_MEASURE_PROFILE_MAX);
    if (d->rays < RAYS_MIN || d->rays > RAYS_MAX)
        return bc_error(BC_ERR_INVALID, "rays = %d: must be %d to %d", d->rays, RAYS_MIN, RAYS_MAX);
    return BC_OK;
}

/* Centroid and pixel count of the set pixels of one or two masks together. */
static void centroid(const bc_mpicture *p, struct Pix *a, struct Pix *b, double *cx, double *cy,
                     double *area)
{
    double sx = 0, sy = 0, n = 0;
    for (int y = 0; y < p->h; y++)
        for (int x = 0; x < p->w; x++)
            if (bc_mpicture_bit(a, x, y) || (b && bc_mpicture_bit(b, x, y)))
                sx += x, sy += y, n++;
    *cx = n ? sx / n : NAN, *cy = n ? sy / n : NAN, *area = n;
}

/* The largest 4-connected piece of the holes: the void (NULL if there are none). */
static struct Pix *largest_hole(struct Pix *holes, int w, int h)
{
    PIXA *pixa = NULL;
    BOXA *boxa = pixConnComp(holes, &pixa, 4);
    int n = boxa ? boxaGetCount(boxa) : 0, best = -1, best_count = 0;
    for (int k = 0; k < n; k++) {
        PIX *c = pixaGetPix(pixa, k, L_CLONE);
        l_int32 count = 0;
        pixCountPixels(c, &count, NULL);
        pixDestroy(&c);
        if (count > best_count)
            best = k, best_count = count;
    }
    PIX *out = NULL;
    if (best >= 0 && best_count >= 16) {
        l_int32 bx, by, bw, bh;
        pixaGetBoxGeometry(pixa, best, &bx, &by, &bw, &bh);
        PIX *c = pixaGetPix(pixa, best, L_CLONE);
        out = pixCreate(w, h, 1);
        if (out && c)
            pixRasterop(out, bx, by, bw, bh, PIX_PAINT, c, 0, 0);
        pixDestroy(&c);
    }
    boxaDestroy(&boxa);
    pixaDestroy(&pixa);
    return out;
}

/* The outer boundary's points and the circle fitted to them. */
static int outer_circle(const bc_mpicture *p, struct Pix *filled, double cx0, double cy0, double r0,
                        int rays, bc_exp_measure_section_result *r)
{
    double *x = bc_malloc(sizeof(double) * (size_t)rays),
           *y = bc_malloc(sizeof(double) * (size_t)rays);
    if (!x || !y) {
        bc_free(x), bc_free(y);
        return bc_error(BC_ERR_NOMEM, "out of memory");
    }
    int n = 0;
    double tmax = 1.6 * r0 + 8;
    for (int k = 0; k < rays; k++) {
        double a = 2 * BC_PI * k / rays, dx = cos(a), dy = sin(a), last = -1, t;
        for (double s = 0; s <= tmax; s += 0.5)
            if (bc_mpicture_bit(filled, (int)lround(cx0 + s * dx), (int)lround(cy0 + s * dy)))
                last = s;
        if (last < 0 || !bc_mpicture_edge(p, cx0, cy0, dx, dy, last, EDGE_REACH, false, &t))
            continue;
        x[n] = cx0 + t * dx, y[n] = cy0 + t * dy;
        n++;
    }
    int s =
        bc_measure_fit_circle(x, y, n, &r->centre_x, &r->centre_y, &r->radius_px, &r->circle_rms);
    if (s == BC_OK) {
        int m = 0;
        double cut = 3 * r->circle_rms + 1;
        for (int i = 0; i < n; i++)
            if (fabs(hypot(x[i] - r->centre_x, y[i] - r->centre_y) - r->radius_px) <= cut)
                x[m] = x[i], y[m] = y[i], m++;
        if (m < n)
            s = bc_measure_fit_circle(x, y, m, &r->centre_x, &r->centre_y, &r->radius_px,
                                      &r->circle_rms);
        n = m;
    }
    r->boundary_points = n;
    bc_free(x), bc_free(y);
    if (s)
        return bc_error(BC_ERR_NO_CONVERGENCE, "section: the outer circle: %s", bc_last_error());
    return BC_OK;
}

int bc_exp_measure_section_run(const bc_exp_measure_section_def *def, const bc_observer *obs,
                               bc_exp_measure_section_result **out)
{
    (void)obs;
    if (!out)
        return bc_error(BC_ERR_INVALID, "measure section: the result's pointer is NULL");
    *out = NULL;
    int s = check_def(def);
    if (s)
        return s;
    bc_mpicture p;
    if ((s = bc_mpicture_load(&def->image, "section", &p)))
        return s;
    const char *name = def->image.path ? def->image.path : "(in memory)";
    bc_exp_measure_section_result *r = bc_calloc(1, sizeof *r);
    struct Pix *hole = NULL, *filled = NULL;
    double *rv = NULL;
    int rays = def->rays, np = def->profile_points;
    if (!r) {
        s = bc_error(BC_ERR_NOMEM, "out of memory");
        goto fail;
    }
    r->width = p.w, r->height = p.h, r->scale = def->scale, r->dark = p.dark;
    r->contrast = p.contrast;
    r->gray = p.gray;
    p.gray = NULL;
    hole = largest_hole(p.holes, p.w, p.h);
    r->void_found = hole != NULL;
    filled = hole ? pixOr(NULL, p.object, hole) : pixClone(p.object);
    if (!filled) {
        s = bc_error(BC_ERR_NOMEM, "out of memory");
        goto fail;
    }
    double cx0, cy0, area;
    centroid(&p, filled, NULL, &cx0, &cy0, &area);
    if ((s = outer_circle(&p, filled, cx0, cy0, sqrt(area / BC_PI), rays, r)))
        goto fail;
    r->radius = r->radius_px / def->scale;
    r->circle_rms /= def->scale;
    if (!hole) {
        s = bc_error(BC_ERR_NO_CONVERGENCE,
                     "section: picture '%s': no void found in the "
                     "disc of radius %.4g mm (a section without a void "
                     "has no wall to measure)",
                     name, r->radius * 1e3);
        goto fail;
    }
    double vx, vy, varea;
    centroid(&p, hole, NULL, &vx, &vy, &varea);
    r->void_area = varea / (def->scale * def->scale);
    double ox = vx - r->centre_x, oy = vy - r->centre_y, off = hypot(ox, oy);
    r->void_offset = off / def->scale;
    /* the top's direction (ux, uy) in the picture (y down) */
    double ux = 0, uy = -1;
    if (def->top == BC_MEASURE_TOP_THINNEST && off >= 0.5) {
        ux = ox / off, uy = oy / off;
        snprintf(r->message, sizeof r->message,
                 "top: the thinnest wall, toward the void's "
                 "centroid (%.3g mm off the centre)",
                 r->void_offset * 1e3);
    } else if (def->top == BC_MEASURE_TOP_THINNEST) {
        snprintf(r->message, sizeof r->message,
                 "top: the picture's up (the void is centred "
                 "within half a pixel: no thinnest wall)");
    } else {
        snprintf(r->message, sizeof r->message, "top: the picture's up");
    }
    r->top_angle = atan2(ux, -uy);
    int cxi = (int)lround(r->centre_x), cyi = (int)lround(r->centre_y);
    if (!bc_mpicture_bit(hole, cxi, cyi)) {
        s = bc_error(BC_ERR_NO_CONVERGENCE,
                     "section: picture '%s': the circle's centre "
                     "(%.1f, %.1f) px is not in the void: the wall's "
                     "thickness along the rays from the centre is not "
                     "defined",
                     name, r->centre_x, r->centre_y);
        goto fail;
    }
    rv = bc_malloc(sizeof(double) * (size_t)rays);
    r->outline_x = bc_malloc(sizeof(double) * (size_t)rays);
    r->outline_y = bc_malloc(sizeof(double) * (size_t)rays);
    r->psi = bc_malloc(sizeof(double) * (size_t)np);
    r->h = bc_malloc(sizeof(double) * (size_t)np);
    if (!rv || !r->outline_x || !r->outline_y || !r->psi || !r->h) {
        s = bc_error(BC_ERR_NOMEM, "out of memory");
        goto fail;
    }
    /* ray k at angle a_k = 2 pi k / rays from the top, clockwise in the picture */
    int n_out = 0;
    for (int k = 0; k < rays; k++) {
        double a = 2 * BC_PI * k / rays, c = cos(a), sn = sin(a);
        double dx = ux * c - uy * sn, dy = ux * sn + uy * c, first = -1, t;
        for (double st = 0; st <= 1.2 * r->radius_px; st += 0.5)
            if (!bc_mpicture_bit(hole, (int)lround(r->centre_x + st * dx),
                                 (int)lround(r->centre_y + st * dy))) {
                first = st;
                break;
            }
        if (first < 0 ||
            !bc_mpicture_edge(&p, r->centre_x, r->centre_y, dx, dy, first, EDGE_REACH, true, &t))
            t = first; /* the mask's edge, when the level gives none */
        if (!(t > 0) || t >= r->radius_px) {
            s = bc_error(BC_ERR_NO_CONVERGENCE,
                         "section: picture '%s': the void reaches the "
                         "outer circle at %.1f deg from the top: no wall "
                         "there",
                         name, a * 180 / BC_PI);
            goto fail;
        }
        rv[k] = t;
        r->outline_x[n_out] = r->centre_x + t * dx;
        r->outline_y[n_out] = r->centre_y + t * dy;
        n_out++;
    }
    r->outline_points = n_out;
    /* the profile: both halves within half a sample's spacing */
    double half = 0.5 * BC_PI / (np - 1), asym2 = 0, mean = 0;
    int asym_n = 0;
    r->profile_points = np;
    r->h_min = INFINITY, r->h_max = 0;
    for (int j = 0; j < np; j++) {
        double psi = BC_PI * j / (np - 1), sum[2] = {0, 0};
        int cnt[2] = {0, 0};
        for (int k = 0; k < rays; k++) {
            double a = 2 * BC_PI * k / rays; /* [0, 2 pi): the right half first */
            double dr = fabs(remainder(a - psi, 2 * BC_PI)),
                   dl = fabs(remainder(a + psi, 2 * BC_PI));
            if (dr <= half + 1e-12)
                sum[0] += r->radius_px - rv[k], cnt[0]++;
            else if (dl <= half + 1e-12)
                sum[1] += r->radius_px - rv[k], cnt[1]++;
        }
        double hr = cnt[0] ? sum[0] / cnt[0] : NAN, hl = cnt[1] ? sum[1] / cnt[1] : NAN;
        double hpx = cnt[0] && cnt[1] ? 0.5 * (hr + hl) : cnt[0] ? hr : hl;
        if (cnt[0] && cnt[1] && j > 0 && j < np - 1)
            asym2 += (hr - hl) * (hr - hl), asym_n++;
        r->psi[j] = psi;
        r->h[j] = hpx / def->scale;
        mean += r->h[j];
        r->h_min = fmin(r->h_min, r->h[j]);
        r->h_max = fmax(r->h_max, r->h[j]);
    }
    mean /= np;
    r->asymmetry = asym_n ? sqrt(asym2 / asym_n) / def->scale / mean : 0;
    r->h_f = r->h[0];
    r->status = BC_OK;
    bc_free(rv);
    pixDestroy(&hole);
    pixDestroy(&filled);
    bc_mpicture_free(&p);
    *out = r;
    return BC_OK;
fail:
    bc_free(rv);
    pixDestroy(&hole);
    pixDestroy(&filled);
    bc_mpicture_free(&p);
    bc_exp_measure_section_destroy(r);
    return s;
}
