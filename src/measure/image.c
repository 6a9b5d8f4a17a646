/* The picture of a measurement: read, levelled and segmented (measure_internal.h).
 *
 * Leptonica (libleptonica 1.82) reads the file (PNG, JPEG, TIFF, ...: no decoder of ours) and
 * does the binary work: Otsu's threshold, the opening and closing that clear specks, the
 * connected pieces, the holes. It was chosen over libvips for its C API of binary
 * morphology, thinning and connected components, and its size; libvips is built for large
 * images in streams, which these are not.
 *
 * The elastomer and the background are told apart in three steps:
 *  1. Otsu's threshold t of the grey levels (one tile: the whole picture). The picture's
 *     border is background, so the side of t most of the border pixels lie on is the
 *     background's: the elastomer is darker or lighter than it, found automatically.
 *  2. Uneven lighting: the background's grey level B(x, y) and the elastomer's F(x, y) are
 *     each fitted by a quadratic in x and y (least squares) to the pixels of each side at
 *     least 4 px from the boundary. The level L = (g - B) / (F - B), g the picture smoothed
 *     by a Gaussian of 1 px, is 0 on the background and 1 on the elastomer, whatever the
 *     lighting's gradient. Steps 2-3 are done twice, the second time from L's mask.
 *  3. The mask L > 1/2, opened and closed by 3 x 3 squares, and its largest connected piece
 *     (8-connected): the object. Its holes (4-connected background it encloses) are the
 *     voids.
 * Edges are then found to a fraction of a pixel where L crosses 1/2 along a line: the middle
 * of a blurred step, unbiased for a symmetric blur of a straight edge (for an edge of radius
 * of curvature rho the shift is about sigma^2 / (2 rho), 0.01 px for sigma = 2 px and
 * rho = 200 px). */
#define _POSIX_C_SOURCE 200809L

#include "measure/measure_internal.h"
#include "measure/lept.h"

#include "core/core.h"


#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

enum { SIZE_MIN = 16, SIZE_MAX_SIDE = 20000, OBJECT_MIN = 100 };
#define PIXELS_MAX   2.5e7 /* a 24-megapixel camera's picture */
#define CONTRAST_MIN 8.0   /* grey levels between the two sides of Otsu's threshold */

void bc_mpicture_free(bc_mpicture *p)
{
    if (!p)
        return;
    bc_free(p->gray);
    bc_free(p->level);
    if (bc_lept.p_pixDestroy) { /* nothing of Leptonica's was made if it is not loaded */
        pixDestroy(&p->object);
        pixDestroy(&p->holes);
    }
    memset(p, 0, sizeof *p);
}

int bc_mpicture_bit(struct Pix *m, int x, int y)
{
    if (!m || x < 0 || y < 0 || x >= pixGetWidth(m) || y >= pixGetHeight(m))
        return 0;
    const l_uint32 *line = pixGetData(m) + (size_t)y * (size_t)pixGetWpl(m);
    return (int)GET_DATA_BIT(line, x);
}

static void set_bit(PIX *m, int x, int y)
{
    l_uint32 *line = pixGetData(m) + (size_t)y * (size_t)pixGetWpl(m);
    SET_DATA_BIT(line, x);
}

double bc_mpicture_level(const bc_mpicture *p, double x, double y)
{
    if (!(x >= 0 && y >= 0 && x <= p->w - 1 && y <= p->h - 1))
        return 0;
    int i = (int)x, j = (int)y;
    if (i > p->w - 2)
        i = p->w - 2;
    if (j > p->h - 2)
        j = p->h - 2;
    double fx = x - i, fy = y - j;
    const double *a = p->level + (size_t)j * p->w + i, *b = a + p->w;
    return (1 - fy) * ((1 - fx) * a[0] + fx * a[1]) + fy * ((1 - fx) * b[0] + fx * b[1]);
}

bool bc_mpicture_edge(const bc_mpicture *p, double x0, double y0, double dx, double dy, double t0,
                      double reach, bool rising, double *t)
{
    const double step = 0.25;
    int n = (int)ceil(2 * reach / step);
    double best = NAN, ta = t0 - reach;
    double a = bc_mpicture_level(p, x0 + ta * dx, y0 + ta * dy);
    for (int k = 1; k <= n; k++) {
        double tb = t0 - reach + k * step;
        double b = bc_mpicture_level(p, x0 + tb * dx, y0 + tb * dy);
        bool cross = rising ? (a < 0.5 && b >= 0.5) : (a >= 0.5 && b < 0.5);
        if (cross) {
            double tc = ta + (0.5 - a) / (b - a) * step;
            if (isnan(best) || fabs(tc - t0) < fabs(best - t0))
                best = tc;
        }
        a = b;
        ta = tb;
    }
    if (isnan(best))
        return false;
    *t = best;
    return true;
}

/* The picture's grey levels smoothed by a Gaussian of 1 px (separable, radius 3 px, the
 * border repeated). */
static int smooth(const unsigned char *g, int w, int h, double *out)
{
    double k[7], sum = 0;
    for (int i = -3; i <= 3; i++)
        sum += k[i + 3] = exp(-0.5 * i * i);
    for (int i = 0; i < 7; i++)
        k[i] /= sum;
    double *tmp = bc_malloc(sizeof(double) * (size_t)w * (size_t)h);
    if (!tmp)
        return bc_error(BC_ERR_NOMEM, "out of memory");
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double v = 0;
            for (int i = -3; i <= 3; i++) {
                int xx = x + i < 0 ? 0 : x + i >= w ? w - 1 : x + i;
                v += k[i + 3] * g[(size_t)y * w + xx];
            }
            tmp[(size_t)y * w + x] = v;
        }
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double v = 0;
            for (int i = -3; i <= 3; i++) {
                int yy = y + i < 0 ? 0 : y + i >= h ? h - 1 : y + i;
                v += k[i + 3] * tmp[(size_t)yy * w + x];
            }
            out[(size_t)y * w + x] = v;
        }
    bc_free(tmp);
    return BC_OK;
}

/* Solve the n x n system a x = b (n <= 6) by Gaussian elimination with partial pivoting;
 * false if singular. */
bool bc_measure_solve(double a[6][6], double b[6], int n)
{
    for (int c = 0; c < n; c++) {
        int p = c;
        for (int r = c + 1; r < n; r++)
            if (fabs(a[r][c]) > fabs(a[p][c]))
                p = r;
        if (!(fabs(a[p][c]) > 1e-12))
            return false;
        for (int k = 0; k < n; k++) {
            double t = a[c][k];
            a[c][k] = a[p][k];
            a[p][k] = t;
        }
        double t = b[c];
        b[c] = b[p];
        b[p] = t;
        for (int r = c + 1; r < n; r++) {
            double f = a[r][c] / a[c][c];
            for (int k = c; k < n; k++)
                a[r][k] -= f * a[c][k];
            b[r] -= f * b[c];
        }
    }
    for (int c = n - 1; c >= 0; c--) {
        for (int k = c + 1; k < n; k++)
            b[c] -= a[c][k] * b[k];
        b[c] /= a[c][c];
    }
    return true;
}

static void basis(double x, double y, int w, int h, double f[6])
{
    double u = 2 * x / w - 1, v = 2 * y / h - 1;
    f[0] = 1, f[1] = u, f[2] = v, f[3] = u * u, f[4] = u * v, f[5] = v * v;
}

/* The quadratic c fitted to g over the pixels set in m (every second row and column); a
 * plane when there are few, a constant when fewer. false: no pixels. */
static bool fit_surface(const double *g, PIX *m, int w, int h, double c[6])
{
    double a[6][6] = {{0}}, b[6] = {0};
    long n = 0;
    for (int y = 0; y < h; y += 2)
        for (int x = 0; x < w; x += 2) {
            if (!bc_mpicture_bit(m, x, y))
                continue;
            double f[6];
            basis(x, y, w, h, f);
            for (int i = 0; i < 6; i++) {
                for (int j = 0; j < 6; j++)
                    a[i][j] += f[i] * f[j];
                b[i] += f[i] * g[(size_t)y * w + x];
            }
            n++;
        }
    memset(c, 0, sizeof(double) * 6);
    if (n == 0)
        return false;
    int terms = n >= 60 ? 6 : n >= 12 ? 3 : 1;
    double aa[6][6], bb[6];
    for (; terms >= 1; terms = terms == 6 ? 3 : terms == 3 ? 1 : 0) {
        memcpy(aa, a, sizeof aa);
        memcpy(bb, b, sizeof bb);
        if (bc_measure_solve(aa, bb, terms)) {
            memcpy(c, bb, sizeof(double) * (size_t)terms);
            return true;
        }
    }
    return false;
}

static double surface(const double c[6], double x, double y, int w, int h)
{
    double f[6];
    basis(x, y, w, h, f);
    double v = 0;
    for (int i = 0; i < 6; i++)
        v += c[i] * f[i];
    return v;
}

/* Pixels of m at least 4 px inside it (a 9 x 9 erosion), and of its complement. */
static int interiors(PIX *m, PIX **inside, PIX **outside)
{
    PIX *inv = pixInvert(NULL, m);
    *inside = pixErodeBrick(NULL, m, 9, 9);
    *outside = inv ? pixErodeBrick(NULL, inv, 9, 9) : NULL;
    pixDestroy(&inv);
    if (!*inside || !*outside) {
        pixDestroy(inside);
        pixDestroy(outside);
        return bc_error(BC_ERR_NOMEM, "out of memory");
    }
    return BC_OK;
}

static int read_pix(const bc_measure_image *img, const char *what, PIX **out)
{
    *out = NULL;
    if (!img->path && !img->data)
        return bc_error(BC_ERR_INVALID, "%s: no picture given (a file or its bytes)", what);
    if (img->path) {
        struct stat st;
        if (stat(img->path, &st) != 0)
            return bc_error(BC_ERR_IO, "%s: picture '%s': cannot read: %s", what, img->path,
                            strerror(errno));
        if (!S_ISREG(st.st_mode))
            return bc_error(BC_ERR_IO, "%s: picture '%s': not a regular file", what, img->path);
        if (st.st_size == 0)
            return bc_error(BC_ERR_PARSE, "%s: picture '%s': an empty file, not an image", what,
                            img->path);
        FILE *f = fopen(img->path, "rb");
        if (!f)
            return bc_error(BC_ERR_IO, "%s: picture '%s': cannot read: %s", what, img->path,
                            strerror(errno));
        fclose(f);
        *out = pixRead(img->path);
        if (!*out)
            return bc_error(BC_ERR_PARSE,
                            "%s: picture '%s': not an image that can be read "
                            "(PNG, JPEG, TIFF, BMP, PNM)",
                            what, img->path);
    } else {
        if (img->size == 0)
            return bc_error(BC_ERR_PARSE, "%s: the picture's bytes: empty, not an image", what);
        *out = pixReadMem(img->data, img->size);
        if (!*out)
            return bc_error(BC_ERR_PARSE,
                            "%s: the picture's %zu bytes: not an image that can "
                            "be read (PNG, JPEG, TIFF, BMP, PNM)",
                            what, img->size);
    }
    return BC_OK;
}

/* The mask of L > 1/2, cleaned, and its largest piece with its holes, into p. */
static int segment(bc_mpicture *p)
{
    int w = p->w, h = p->h;
    PIX *m = pixCreate(w, h, 1);
    if (!m)
        return bc_error(BC_ERR_NOMEM, "out of memory");
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            if (p->level[(size_t)y * w + x] > 0.5)
                set_bit(m, x, y);
    PIX *o = pixOpenBrick(NULL, m, 3, 3);
    PIX *c = o ? pixCloseSafeBrick(NULL, o, 3, 3) : NULL;
    pixDestroy(&m);
    pixDestroy(&o);
    if (!c)
        return bc_error(BC_ERR_NOMEM, "out of memory");
    PIXA *pixa = NULL;
    BOXA *boxa = pixConnComp(c, &pixa, 8);
    pixDestroy(&c);
    int n = boxa ? boxaGetCount(boxa) : 0, best = -1, best_count = 0;
    for (int k = 0; k < n; k++) {
        PIX *comp = pixaGetPix(pixa, k, L_CLONE);
        l_int32 count = 0;
        pixCountPixels(comp, &count, NULL);
        pixDestroy(&comp);
        if (count > best_count)
            best = k, best_count = count;
    }
    int s = BC_OK;
    if (best >= 0) {
        l_int32 bx, by, bw, bh;
        pixaGetBoxGeometry(pixa, best, &bx, &by, &bw, &bh);
        PIX *comp = pixaGetPix(pixa, best, L_CLONE);
        p->object = pixCreate(w, h, 1);
        if (!comp || !p->object || pixRasterop(p->object, bx, by, bw, bh, PIX_PAINT, comp, 0, 0))
            s = bc_error(BC_ERR_NOMEM, "out of memory");
        pixDestroy(&comp);
        p->object_area = best_count;
        if (s == BC_OK && !(p->holes = pixHolesByFilling(p->object, 4)))
            s = bc_error(BC_ERR_NOMEM, "out of memory");
    }
    boxaDestroy(&boxa);
    pixaDestroy(&pixa);
    return s;
}

int bc_mpicture_load(const bc_measure_image *img, const char *what, bc_mpicture *p)
{
    memset(p, 0, sizeof *p);
    int loaded = bc_lept_load();
    if (loaded)
        return loaded;
    PIX *pix = NULL;
    int s = read_pix(img, what, &pix);
    if (s)
        return s;
    const char *name = img->path ? img->path : "(in memory)";
    int w = pixGetWidth(pix), h = pixGetHeight(pix);
    if (w < SIZE_MIN || h < SIZE_MIN || w > SIZE_MAX_SIDE || h > SIZE_MAX_SIDE ||
        (double)w * h > PIXELS_MAX) {
        pixDestroy(&pix);
        return bc_error(BC_ERR_INVALID,
                        "%s: picture '%s': %d x %d px: must be %d to %d px a "
                        "side, at most %.0e px",
                        what, name, w, h, SIZE_MIN, SIZE_MAX_SIDE, PIXELS_MAX);
    }
    PIX *g8 = pixConvertTo8(pix, 0);
    pixDestroy(&pix);
    p->w = w, p->h = h;
    size_t np = (size_t)w * (size_t)h;
    p->gray = bc_malloc(np);
    p->level = bc_malloc(sizeof(double) * np);
    double *g = bc_malloc(sizeof(double) * np);
    PIX *th = NULL, *dark = NULL, *mask = NULL, *in = NULL, *out = NULL;
    if (!g8 || !p->gray || !p->level || !g) {
        s = bc_error(BC_ERR_NOMEM, "out of memory reading the picture");
        goto done;
    }
    for (int y = 0; y < h; y++) {
        const l_uint32 *line = pixGetData(g8) + (size_t)y * (size_t)pixGetWpl(g8);
        for (int x = 0; x < w; x++)
            p->gray[(size_t)y * w + x] = (unsigned char)GET_DATA_BYTE(line, x);
    }
    /* 1. Otsu's threshold over the whole picture (one tile), and the border's side. */
    if (pixOtsuAdaptiveThreshold(g8, w, h, 0, 0, 0.0f, &th, &dark) || !th || !dark) {
        s = bc_error(BC_ERR_NOMEM, "out of memory thresholding the picture");
        goto done;
    }
    l_uint32 t = 0;
    pixGetPixel(th, 0, 0, &t);
    double lo = 0, hi = 0;
    long nlo = 0, nhi = 0, border = 0, border_dark = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            unsigned v = p->gray[(size_t)y * w + x];
            if (v < t)
                lo += v, nlo++;
            else
                hi += v, nhi++;
            if (x == 0 || y == 0 || x == w - 1 || y == h - 1)
                border++, border_dark += v < t;
        }
    if (nlo == 0 || nhi == 0 || hi / nhi - lo / nlo < CONTRAST_MIN) {
        s = bc_error(BC_ERR_NO_CONVERGENCE,
                     "%s: picture '%s': no %s found: the picture has no "
                     "contrast (grey levels %.0f and %.0f on either side "
                     "of its threshold; at least %.0f apart needed)",
                     what, name, strcmp(what, "section") == 0 ? "section" : "actuator",
                     nlo ? lo / nlo : hi / nhi, nhi ? hi / nhi : lo / nlo, CONTRAST_MIN);
        goto done;
    }
    p->dark = 2 * border_dark < border; /* the border is light: the elastomer is dark */
    mask = pixCreate(w, h, 1);
    if (!mask || (s = smooth(p->gray, w, h, g))) {
        s = s ? s : bc_error(BC_ERR_NOMEM, "out of memory");
        goto done;
    }
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            if ((p->gray[(size_t)y * w + x] < t) == p->dark)
                set_bit(mask, x, y);
    /* 2-3, twice: the lighting's two surfaces, the level, its mask. */
    for (int pass = 0; pass < 2; pass++) {
        double cf[6], cb[6];
        if ((s = interiors(mask, &in, &out)))
            goto done;
        bool okf = fit_surface(g, in, w, h, cf), okb = fit_surface(g, out, w, h, cb);
        pixDestroy(&in);
        pixDestroy(&out);
        if (!okf || !okb) {
            s = bc_error(BC_ERR_NO_CONVERGENCE,
                         "%s: picture '%s': no %s found: no %s wide "
                         "enough to measure its brightness",
                         what, name, strcmp(what, "section") == 0 ? "section" : "actuator",
                         okf ? "background" : "piece of elastomer");
            goto done;
        }
        double csum = 0;
        long cn = 0;
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                double b = surface(cb, x, y, w, h), f = surface(cf, x, y, w, h), d = f - b;
                if (fabs(d) < 1)
                    d = d < 0 ? -1 : 1;
                p->level[(size_t)y * w + x] = (g[(size_t)y * w + x] - b) / d;
                if (bc_mpicture_bit(mask, x, y))
                    csum += fabs(f - b), cn++;
            }
        p->contrast = cn ? csum / cn : 0;
        pixClearAll(mask);
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++)
                if (p->level[(size_t)y * w + x] > 0.5)
                    set_bit(mask, x, y);
    }
    if ((s = segment(p)))
        goto done;
    if (!p->object || p->object_area < OBJECT_MIN) {
        s = bc_error(BC_ERR_NO_CONVERGENCE,
                     "%s: picture '%s': no %s found: the largest piece "
                     "%s than the background is %.0f px (at least %d)",
                     what, name, strcmp(what, "section") == 0 ? "section" : "actuator",
                     p->dark ? "darker" : "lighter", p->object_area, OBJECT_MIN);
        goto done;
    }
done:
    pixDestroy(&g8);
    pixDestroy(&th);
    pixDestroy(&dark);
    pixDestroy(&mask);
    bc_free(g);
    if (s)
        bc_mpicture_free(p);
    return s;
}

int bc_measure_fit_circle(const double *x, const double *y, int n, double *cx, double *cy,
                          double *r, double *rms)
{
    if (n < 3)
        return bc_error(BC_ERR_NO_CONVERGENCE, "circle fit: %d points, at least 3 needed", n);
    /* Kasa: x^2 + y^2 + D x + E y + F = 0 by linear least squares, about the points' mean. */
    double mx = 0, my = 0;
    for (int i = 0; i < n; i++)
        mx += x[i], my += y[i];
    mx /= n, my /= n;
    double a[6][6] = {{0}}, b[6] = {0};
    for (int i = 0; i < n; i++) {
        double u = x[i] - mx, v = y[i] - my, z = u * u + v * v, f[3] = {u, v, 1};
        for (int p = 0; p < 3; p++) {
            for (int q = 0; q < 3; q++)
                a[p][q] += f[p] * f[q];
            b[p] -= f[p] * z;
        }
    }
    if (!bc_measure_solve(a, b, 3))
        return bc_error(BC_ERR_NO_CONVERGENCE, "circle fit: the points are on a line");
    double u0 = -b[0] / 2, v0 = -b[1] / 2, r2 = u0 * u0 + v0 * v0 - b[2];
    if (!(r2 > 0))
        return bc_error(BC_ERR_NO_CONVERGENCE, "circle fit: no circle through the points");
    double rr = sqrt(r2);
    /* Gauss-Newton on the geometric distances d_i = |p_i - c| - r. */
    for (int it = 0; it < 50; it++) {
        double m[6][6] = {{0}}, g[6] = {0};
        for (int i = 0; i < n; i++) {
            double du = x[i] - mx - u0, dv = y[i] - my - v0, d = hypot(du, dv);
            if (d == 0)
                continue;
            double J[3] = {-du / d, -dv / d, -1}, res = d - rr;
            for (int p = 0; p < 3; p++) {
                for (int q = 0; q < 3; q++)
                    m[p][q] += J[p] * J[q];
                g[p] -= J[p] * res;
            }
        }
        if (!bc_measure_solve(m, g, 3))
            break;
        u0 += g[0], v0 += g[1], rr += g[2];
        if (fabs(g[0]) + fabs(g[1]) + fabs(g[2]) < 1e-10 * (1 + rr))
            break;
    }
    double ss = 0;
    for (int i = 0; i < n; i++) {
        double d = hypot(x[i] - mx - u0, y[i] - my - v0) - rr;
        ss += d * d;
    }
    *cx = mx + u0, *cy = my + v0, *r = rr, *rms = sqrt(ss / n);
    return isfinite(rr) && rr > 0 ? BC_OK
                                  : bc_error(BC_ERR_NO_CONVERGENCE, "circle fit: did not converge");
}
