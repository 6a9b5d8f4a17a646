/* A bent actuator's centerline measured from its photograph (exp_measure.h).
 *
 *  1. The picture is levelled and segmented (image.c); the actuator is the largest piece of
 *     elastomer, its holes filled.
 *  2. Its skeleton: Leptonica's connectivity-preserving thinning (pixThinConnected, 8-connected
 *     skeleton). The skeleton's longest path (the tree's diameter, by two Dijkstra searches
 *     with steps of 1 and sqrt 2 px) runs from one end to the other; every other branch is a
 *     spur (of the corners of the clamped end, of noise on the edge) and is left out. The
 *     path's end nearer the clamp's side of the picture is the clamped end.
 *  3. The path is smoothed (a Gaussian of 3 px along it, the ends reflected through
 *     themselves), resampled at 1 px, and re-centred: each point moved to the middle of the
 *     two edges found along its normal (where the level crosses 1/2). Half the width,
 *     median over the middle half, is the tube's radius a.
 *  4. The ends: the path's first and last 2 a are dropped (there the skeleton turns into the
 *     corners of the flat clamped end, and into the rounded free end), and the centerline is
 *     continued from each cut along the circle of its end's tangent and curvature: back to the
 *     clamped end's face (where the level falls to 1/2), and forward to the tip; there it
 *     stops one tube radius a before the tip, at the centre of the rounded end (an end drawn
 *     as a half disc of the tube's radius). length is the centerline's; length_to_tip adds a.
 *  5. Along the centerline, at 1 px spacing, the tangent angle theta(s) is smoothed by a local
 *     least-squares line over s +- w (w = a by default; one-sided at the ends): theta and
 *     its slope kappa = d theta / ds at each s. A circular arc has a linear theta, which
 *     the local line gives exactly, at the ends too. The tip angle is theta(L) - theta(0)
 *     (unwrapped, so beyond half a turn too), the mean curvature that over L.
 * Angles are counterclockwise in the picture seen upright (y up). */
#include "bubblecast/exp_measure.h"

#include "core/core.h"
#include "measure/measure_internal.h"
#include "measure/lept.h"


#include <math.h>
#include <stdio.h>
#include <string.h>

#define SMOOTH_PX   3.0
#define CUT_CLAMP   1.6 /* tube radii cut at the clamped end (the corners' spurs) */
#define CUT_TIP     1.5 /* and at the free end (the skeleton in the rounded end) */
#define END_WINDOWS 6.0 /* the ends' quadratics of theta over this many windows w */

void bc_exp_measure_centerline_def_init(bc_exp_measure_centerline_def *def)
{
    memset(def, 0, sizeof *def);
    def->scale = NAN;
    def->clamp = BC_MEASURE_LEFT;
    def->window = NAN;
}

void bc_exp_measure_centerline_destroy(bc_exp_measure_centerline_result *r)
{
    if (!r)
        return;
    bc_free(r->gray);
    bc_free(r->px);
    bc_free(r->py);
    bc_free(r->x);
    bc_free(r->y);
    bc_free(r->s);
    bc_free(r->theta);
    bc_free(r->kappa);
    bc_free(r);
}

/* A growable list of points. */
typedef struct line {
    double *x, *y;
    int n, cap;
} line;

static int push(line *l, double x, double y)
{
    if (l->n == l->cap) {
        int cap = l->cap ? 2 * l->cap : 256;
        double *nx = bc_malloc(sizeof(double) * (size_t)cap),
               *ny = bc_malloc(sizeof(double) * (size_t)cap);
        if (!nx || !ny) {
            bc_free(nx), bc_free(ny);
            return bc_error(BC_ERR_NOMEM, "out of memory");
        }
        if (l->n) {
            memcpy(nx, l->x, sizeof(double) * (size_t)l->n);
            memcpy(ny, l->y, sizeof(double) * (size_t)l->n);
        }
        bc_free(l->x), bc_free(l->y);
        l->x = nx, l->y = ny, l->cap = cap;
    }
    l->x[l->n] = x, l->y[l->n] = y, l->n++;
    return BC_OK;
}

static void line_free(line *l)
{
    bc_free(l->x), bc_free(l->y);
    memset(l, 0, sizeof *l);
}

static double line_length(const line *l)
{
    double L = 0;
    for (int i = 1; i < l->n; i++)
        L += hypot(l->x[i] - l->x[i - 1], l->y[i] - l->y[i - 1]);
    return L;
}

/* l resampled at equal spacing of about ds along its length into out (both ends kept). */
static int resample(const line *l, double ds, line *out)
{
    memset(out, 0, sizeof *out);
    double L = line_length(l);
    int n = (int)ceil(L / ds) + 1;
    if (n < 2)
        n = 2;
    double step = L / (n - 1), acc = 0;
    int i = 0;
    for (int k = 0; k < n; k++) {
        double target = k * step;
        while (i < l->n - 2 && acc + hypot(l->x[i + 1] - l->x[i], l->y[i + 1] - l->y[i]) < target) {
            acc += hypot(l->x[i + 1] - l->x[i], l->y[i + 1] - l->y[i]);
            i++;
        }
        double seg = hypot(l->x[i + 1] - l->x[i], l->y[i + 1] - l->y[i]);
        double f = seg > 0 ? (target - acc) / seg : 0;
        f = f < 0 ? 0 : f > 1 ? 1 : f;
        int s =
            push(out, l->x[i] + f * (l->x[i + 1] - l->x[i]), l->y[i] + f * (l->y[i + 1] - l->y[i]));
        if (s)
            return s;
    }
    return BC_OK;
}

/* l smoothed by a Gaussian of sigma samples along it, each end reflected through itself
 * (x(-k) = 2 x(0) - x(k): a straight end stays straight). */
static int smooth_line(const line *l, double sigma, line *out)
{
    memset(out, 0, sizeof *out);
    int rad = (int)ceil(3 * sigma), n = l->n;
    for (int i = 0; i < n; i++) {
        double sx = 0, sy = 0, sw = 0;
        for (int k = -rad; k <= rad; k++) {
            int j = i + k;
            double x, y;
            if (j < 0) {
                int m = -j < n ? -j : n - 1;
                x = 2 * l->x[0] - l->x[m], y = 2 * l->y[0] - l->y[m];
            } else if (j >= n) {
                int m = 2 * (n - 1) - j;
                m = m < 0 ? 0 : m;
                x = 2 * l->x[n - 1] - l->x[m], y = 2 * l->y[n - 1] - l->y[m];
            } else {
                x = l->x[j], y = l->y[j];
            }
            double wgt = exp(-0.5 * k * k / (sigma * sigma));
            sx += wgt * x, sy += wgt * y, sw += wgt;
        }
        int s = push(out, sx / sw, sy / sw);
        if (s)
            return s;
    }
    return BC_OK;
}

/* The unit tangent of l at i (central differences over +-2 samples), picture coordinates. */
static void tangent(const line *l, int i, double *tx, double *ty)
{
    int a = i - 2 < 0 ? 0 : i - 2, b = i + 2 > l->n - 1 ? l->n - 1 : i + 2;
    double dx = l->x[b] - l->x[a], dy = l->y[b] - l->y[a], d = hypot(dx, dy);
    *tx = d > 0 ? dx / d : 1, *ty = d > 0 ? dy / d : 0;
}

/* ---- the skeleton's longest path ---------------------------------------------------------- */

typedef struct heap {
    int *node;
    double *key;
    int n;
} heap;

static void heap_push(heap *h, int v, double k)
{
    int i = h->n++;
    while (i > 0) {
        int p = (i - 1) / 2;
        if (h->key[p] <= k)
            break;
        h->node[i] = h->node[p], h->key[i] = h->key[p];
        i = p;
    }
    h->node[i] = v, h->key[i] = k;
}

static int heap_pop(heap *h, double *k)
{
    int top = h->node[0];
    *k = h->key[0];
    int v = h->node[--h->n];
    double kv = h->key[h->n];
    int i = 0;
    for (;;) {
        int c = 2 * i + 1;
        if (c >= h->n)
            break;
        if (c + 1 < h->n && h->key[c + 1] < h->key[c])
            c++;
        if (h->key[c] >= kv)
            break;
        h->node[i] = h->node[c], h->key[i] = h->key[c];
        i = c;
    }
    h->node[i] = v, h->key[i] = kv;
    return top;
}

typedef struct skeleton {
    int n, w;
    int *px, *py; ///< the pixels
    int *index;   ///< w x h: the pixel's number, or -1
    double *dist;
    int *prev;
    heap h;
} skeleton;

static void skeleton_free(skeleton *k)
{
    bc_free(k->px), bc_free(k->py), bc_free(k->index), bc_free(k->dist), bc_free(k->prev);
    bc_free(k->h.node), bc_free(k->h.key);
    memset(k, 0, sizeof *k);
}

/* Dijkstra from src over the 8-connected pixels: the farthest pixel. Each pixel enters the
 * heap at most 8 times (once per neighbour that improves it), so the heap holds 8 n. */
static int farthest(skeleton *k, int src, int hgt)
{
    for (int i = 0; i < k->n; i++)
        k->dist[i] = INFINITY, k->prev[i] = -1;
    k->h.n = 0;
    k->dist[src] = 0;
    heap_push(&k->h, src, 0);
    int far = src;
    while (k->h.n) {
        double d;
        int v = heap_pop(&k->h, &d);
        if (d > k->dist[v])
            continue;
        if (d > k->dist[far])
            far = v;
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                int x = k->px[v] + dx, y = k->py[v] + dy;
                if ((!dx && !dy) || x < 0 || y < 0 || x >= k->w || y >= hgt)
                    continue;
                int u = k->index[(size_t)y * k->w + x];
                double nd = d + (dx && dy ? 1.4142135623730951 : 1.0);
                if (u >= 0 && nd < k->dist[u] && k->h.n < 9 * k->n) {
                    k->dist[u] = nd, k->prev[u] = v;
                    heap_push(&k->h, u, nd);
                }
            }
    }
    return far;
}

/* The skeleton of the mask and its longest path into path (pixel centres), and the count
 * of the skeleton's other end points. */
static int longest_path(struct Pix *mask, int w, int h, line *path, int *spurs)
{
    PIX *thin = pixThinConnected(mask, L_THIN_FG, 8, 0);
    if (!thin)
        return bc_error(BC_ERR_NOMEM, "out of memory thinning the picture");
    skeleton k = {0};
    k.w = w;
    int s = BC_OK;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            k.n += bc_mpicture_bit(thin, x, y);
    k.px = bc_malloc(sizeof(int) * (size_t)(k.n + 1));
    k.py = bc_malloc(sizeof(int) * (size_t)(k.n + 1));
    k.index = bc_malloc(sizeof(int) * (size_t)w * (size_t)h);
    k.dist = bc_malloc(sizeof(double) * (size_t)(k.n + 1));
    k.prev = bc_malloc(sizeof(int) * (size_t)(k.n + 1));
    k.h.node = bc_malloc(sizeof(int) * (size_t)(9 * k.n + 1));
    k.h.key = bc_malloc(sizeof(double) * (size_t)(9 * k.n + 1));
    if (!k.px || !k.py || !k.index || !k.dist || !k.prev || !k.h.node || !k.h.key) {
        s = bc_error(BC_ERR_NOMEM, "out of memory");
        goto done;
    }
    int m = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            int on = bc_mpicture_bit(thin, x, y);
            k.index[(size_t)y * w + x] = on ? m : -1;
            if (on)
                k.px[m] = x, k.py[m] = y, m++;
        }
    if (k.n < 2) {
        s = bc_error(BC_ERR_NO_CONVERGENCE, "the actuator's skeleton has %d pixels", k.n);
        goto done;
    }
    int ends = 0;
    for (int i = 0; i < k.n; i++) {
        int nb = 0;
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++)
                nb += (dx || dy) && bc_mpicture_bit(thin, k.px[i] + dx, k.py[i] + dy);
        ends += nb == 1;
    }
    *spurs = ends > 2 ? ends - 2 : 0;
    int a = farthest(&k, 0, h);
    int b = farthest(&k, a, h);
    for (int v = b; v >= 0; v = k.prev[v])
        if ((s = push(path, k.px[v], k.py[v])))
            goto done;
done:
    skeleton_free(&k);
    pixDestroy(&thin);
    return s;
}

/* ---- along the centerline ------------------------------------------------------------------ */

/* The local least-squares line of theta over s +- w at each sample (spacing ds): theta
 * and its slope. */
static void local_lines(const double *theta, int n, double ds, double w, double *th_out,
                        double *k_out)
{
    int half = (int)floor(w / ds + 0.5);
    if (half < 2)
        half = 2;
    for (int i = 0; i < n; i++) {
        int a = i - half < 0 ? 0 : i - half, b = i + half > n - 1 ? n - 1 : i + half;
        double sx = 0, sy = 0, sxx = 0, sxy = 0, m = b - a + 1;
        for (int j = a; j <= b; j++) {
            double x = (j - i) * ds;
            sx += x, sy += theta[j], sxx += x * x, sxy += x * theta[j];
        }
        double den = m * sxx - sx * sx;
        double slope = den > 0 ? (m * sxy - sx * sy) / den : 0;
        th_out[i] = (sy - slope * sx) / m;
        k_out[i] = slope;
    }
}

/* The least-squares quadratic of theta over W of n samples from the first (start) or the
 * last, past skip samples, in
 * u the distance from that end (inward negative at the end, positive at the start):
 * theta ~ th + k u + q u^2 / 2. A circular arc (q = 0) and a curvature growing linearly are
 * both fitted exactly, at the end itself too. */
static void end_fit(const double *theta, int n, double ds, double W, int skip, bool start,
                    double *th, double *k, double *q)
{
    int m = (int)floor(W / ds + 0.5) + 1;
    m = m < 4 ? 4 : m > n ? n : m;
    skip = skip < 0 ? 0 : skip > n - m ? n - m : skip;
    double S[5] = {0}, T[3] = {0};
    for (int j = skip; j < skip + m; j++) {
        int i = start ? j : n - 1 - j;
        double x = (start ? j : -j) * ds, p = 1;
        for (int e = 0; e < 5; e++, p *= x)
            S[e] += p;
        T[0] += theta[i], T[1] += x * theta[i], T[2] += x * x * theta[i];
    }
    /* the normal equations [S0 S1 S2; S1 S2 S3; S2 S3 S4] c = T by Cramer's rule */
    double a11 = S[0], a12 = S[1], a13 = S[2], a22 = S[2], a23 = S[3], a33 = S[4];
    double det = a11 * (a22 * a33 - a23 * a23) - a12 * (a12 * a33 - a23 * a13) +
                 a13 * (a12 * a23 - a22 * a13);
    if (!(fabs(det) > 0)) {
        *th = T[0] / S[0], *k = 0, *q = 0;
        return;
    }
    double c0 = (T[0] * (a22 * a33 - a23 * a23) - a12 * (T[1] * a33 - a23 * T[2]) +
                 a13 * (T[1] * a23 - a22 * T[2])) /
                det;
    double c1 = (a11 * (T[1] * a33 - a23 * T[2]) - T[0] * (a12 * a33 - a23 * a13) +
                 a13 * (a12 * T[2] - T[1] * a13)) /
                det;
    double c2 = (a11 * (a22 * T[2] - T[1] * a23) - a12 * (a12 * T[2] - T[1] * a13) +
                 T[0] * (a12 * a23 - a22 * a13)) /
                det;
    *th = c0, *k = c1, *q = 2 * c2;
}

/* The tangent's angle at an end of l (samples ds apart; y up, in the direction of l), from
 * the points past skip samples within W of it: the curve x(s) = x0 + int cos(phi),
 * y(s) = y0 - int sin(phi) with phi = th + k s + q s^2 / 2 (an arc when q = 0, a
 * curvature growing linearly otherwise) fitted to the points by least squares on their
 * positions (Gauss-Newton from guess), the end's angle th. A fit of the positions rather
 * than of the angles between them weighs the points' noise as it is (white in position). */
static double end_tangent(const line *l, double ds, double W, int skip, bool start, double guess,
                          double k_guess)
{
    int m = (int)floor(W / ds + 0.5) + 1;
    m = m > l->n ? l->n : m;
    skip = skip > m - 8 ? 0 : skip;
    if (m < 8)
        return guess;
    double p[5], best = guess;
    /* the samples seen from the end: j = 0 the end itself */
#define PX(j) (start ? l->x[(j)] : l->x[l->n - 1 - (j)])
#define PY(j) (start ? l->y[(j)] : l->y[l->n - 1 - (j)])
    double phi0 = start ? guess : guess + BC_PI, k0 = start ? k_guess : -k_guess;
    p[0] = PX(0), p[1] = PY(0), p[2] = phi0, p[3] = k0, p[4] = 0;
    for (int it = 0; it < 30; it++) {
        double a[6][6] = {{0}}, g[6] = {0}, step[5] = {1e-3, 1e-3, 1e-6, 1e-8, 1e-10};
        double x[5][2], base[2];
        /* residuals and a forward-difference Jacobian, the curve integrated along s */
        double cx[6], cy[6], q[6][5];
        for (int v = 0; v < 6; v++) {
            for (int c = 0; c < 5; c++)
                q[v][c] = p[c] + (v > 0 && v - 1 == c ? step[c] : 0);
            cx[v] = q[v][0], cy[v] = q[v][1];
        }
        for (int j = 0; j < m; j++) {
            if (j > 0)
                for (int v = 0; v < 6; v++) {
                    double sm = (j - 0.5) * ds,
                           phi = q[v][2] + q[v][3] * sm + 0.5 * q[v][4] * sm * sm;
                    cx[v] += ds * cos(phi), cy[v] -= ds * sin(phi);
                }
            if (j < skip)
                continue;
            base[0] = PX(j) - cx[0], base[1] = PY(j) - cy[0];
            for (int c = 0; c < 5; c++)
                x[c][0] = (cx[c + 1] - cx[0]) / step[c], x[c][1] = (cy[c + 1] - cy[0]) / step[c];
            for (int r = 0; r < 5; r++) {
                for (int c = 0; c < 5; c++)
                    a[r][c] += x[r][0] * x[c][0] + x[r][1] * x[c][1];
                g[r] += x[r][0] * base[0] + x[r][1] * base[1];
            }
        }
        if (!bc_measure_solve(a, g, 5))
            break;
        for (int c = 0; c < 5; c++)
            p[c] += g[c];
        best = p[2];
        if (fabs(g[2]) < 1e-9)
            break;
    }
#undef PX
#undef PY
    if (!isfinite(best))
        return guess;
    double th = start ? best : best - BC_PI;
    return guess + remainder(th - guess, 2 * BC_PI);
}

/* A continuation of the centerline beyond an end: from (x, y), its direction's angle
 * phi(u) = th + k u + q u^2 / 2 (y up) at distance u. */
typedef struct extension {
    double x, y, th, k, q;
} extension;

/* The extension's point at u (picture coordinates), by the midpoint rule in steps of at
 * most 1/4 px. */
static void ext_point(const extension *e, double u, double *ox, double *oy)
{
    int n = (int)ceil(fabs(u) / 0.25);
    double h = n ? u / n : 0, x = e->x, y = e->y;
    for (int i = 0; i < n; i++) {
        double v = (i + 0.5) * h, phi = e->th + e->k * v + 0.5 * e->q * v * v;
        x += h * cos(phi), y -= h * sin(phi);
    }
    *ox = x, *oy = y;
}

/* The distance along the extension until the level falls below 1/2 (leaving the
 * actuator), up to umax; NaN if it does not. */
static double ext_exit(const bc_mpicture *p, const extension *e, double umax)
{
    double prev = bc_mpicture_level(p, e->x, e->y), step = 0.25, x = e->x, y = e->y;
    for (double u = step; u <= umax; u += step) {
        double v = u - 0.5 * step, phi = e->th + e->k * v + 0.5 * e->q * v * v;
        x += step * cos(phi), y -= step * sin(phi);
        double l = bc_mpicture_level(p, x, y);
        if (prev >= 0.5 && l < 0.5)
            return u - step + (prev - 0.5) / (prev - l) * step;
        prev = l;
    }
    return NAN;
}

/* The tangent angle (y up, unwrapped) along l at each sample. */
static void angles(const line *l, double *theta)
{
    for (int i = 0; i < l->n; i++) {
        int a = i > 0 ? i - 1 : 0, b = i < l->n - 1 ? i + 1 : l->n - 1;
        theta[i] = atan2(-(l->y[b] - l->y[a]), l->x[b] - l->x[a]);
        if (i > 0)
            theta[i] = theta[i - 1] + remainder(theta[i] - theta[i - 1], 2 * BC_PI);
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static int check_def(const bc_exp_measure_centerline_def *d)
{
    if (!d)
        return bc_error(BC_ERR_INVALID, "measure centerline: the definition is NULL");
    if (isnan(d->scale))
        return bc_error(BC_ERR_INVALID, "scale: not given: the picture's pixels per length "
                                        "(e.g. 20px/mm or 50um/px)");
    if (!(d->scale >= 1 && d->scale <= 1e10))
        return bc_error(BC_ERR_INVALID, "scale = %g px/m: must be 1 to 1e10 px/m", d->scale);
    if (d->clamp < BC_MEASURE_LEFT || d->clamp > BC_MEASURE_BOTTOM)
        return bc_error(BC_ERR_INVALID,
                        "clamp = %d: must be left (0), right (1), top (2) or "
                        "bottom (3)",
                        d->clamp);
    if (!isnan(d->window) && !(d->window > 0 && isfinite(d->window)))
        return bc_error(BC_ERR_INVALID,
                        "window = %g m: must be > 0 (or NaN: the tube's "
                        "radius)",
                        d->window);
    return BC_OK;
}

/* Re-centre each point of l between the two edges along its normal, where both are found
 * within 1.6 a of it; half the width at each point into hw (NaN where not found). */
static void recentre(const bc_mpicture *p, struct Pix *mask, line *l, double a_guess, double *hw,
                     int from, int to)
{
    double reach = 1.6 * a_guess + 6;
    for (int i = 0; i < l->n; i++)
        hw[i] = NAN;
    for (int i = from; i < to; i++) {
        double tx, ty, t[2];
        tangent(l, i, &tx, &ty);
        double nx = -ty, ny = tx;
        bool ok = true;
        for (int sgn = 0; sgn < 2 && ok; sgn++) {
            double dx = sgn ? -nx : nx, dy = sgn ? -ny : ny, last = -1;
            for (double u = 0; u <= reach; u += 0.5) {
                if (!bc_mpicture_bit(mask, (int)lround(l->x[i] + u * dx),
                                     (int)lround(l->y[i] + u * dy)))
                    break;
                last = u;
            }
            ok = last >= 0 &&
                 bc_mpicture_edge(p, l->x[i], l->y[i], dx, dy, last + 0.5, 4, false, &t[sgn]);
        }
        hw[i] = ok ? 0.5 * (t[0] + t[1]) : NAN;
        if (ok && a_guess > 0 && fabs(hw[i] - a_guess) < 0.3 * a_guess) {
            double off = 0.5 * (t[0] - t[1]);
            l->x[i] += off * nx, l->y[i] += off * ny;
        }
    }
}

int bc_exp_measure_centerline_run(const bc_exp_measure_centerline_def *def, const bc_observer *obs,
                                  bc_exp_measure_centerline_result **out)
{
    (void)obs;
    if (!out)
        return bc_error(BC_ERR_INVALID, "measure centerline: the result's pointer is NULL");
    *out = NULL;
    int s = check_def(def);
    if (s)
        return s;
    bc_mpicture p;
    if ((s = bc_mpicture_load(&def->image, "centerline", &p)))
        return s;
    const char *name = def->image.path ? def->image.path : "(in memory)";
    bc_exp_measure_centerline_result *r = bc_calloc(1, sizeof *r);
    line raw = {0}, sm = {0}, rs = {0}, cl = {0}, fin = {0};
    double *hw = NULL, *tmp = NULL, *theta = NULL, *th = NULL, *kk = NULL;
    struct Pix *mask = NULL;
    if (!r || !(mask = pixOr(NULL, p.object, p.holes))) {
        s = bc_error(BC_ERR_NOMEM, "out of memory");
        goto fail;
    }
    r->width = p.w, r->height = p.h, r->scale = def->scale, r->dark = p.dark;
    r->contrast = p.contrast, r->clamp = def->clamp, r->hanging = def->hanging;
    r->gray = p.gray;
    p.gray = NULL;
    if ((s = longest_path(mask, p.w, p.h, &raw, &r->branches_pruned))) {
        s = bc_error(s, "centerline: picture '%s': %s", name, bc_last_error());
        goto fail;
    }
    /* the clamped end first */
    double e0 = 0, e1 = 0;
    int last = raw.n - 1;
    switch (def->clamp) {
    case BC_MEASURE_LEFT:
        e0 = raw.x[0], e1 = raw.x[last];
        break;
    case BC_MEASURE_RIGHT:
        e0 = -raw.x[0], e1 = -raw.x[last];
        break;
    case BC_MEASURE_TOP:
        e0 = raw.y[0], e1 = raw.y[last];
        break;
    default:
        e0 = -raw.y[0], e1 = -raw.y[last];
        break;
    }
    if (e1 < e0)
        for (int i = 0, j = last; i < j; i++, j--) {
            double t = raw.x[i];
            raw.x[i] = raw.x[j], raw.x[j] = t;
            t = raw.y[i];
            raw.y[i] = raw.y[j], raw.y[j] = t;
        }
    /* smoothed, resampled at 1 px, re-centred (twice: the radius's guess, then with it) */
    if ((s = smooth_line(&raw, SMOOTH_PX, &sm)) || (s = resample(&sm, 1.0, &rs)))
        goto fail;
    hw = bc_malloc(sizeof(double) * (size_t)rs.n);
    tmp = bc_malloc(sizeof(double) * (size_t)rs.n);
    if (!hw || !tmp) {
        s = bc_error(BC_ERR_NOMEM, "out of memory");
        goto fail;
    }
    /* the radius's first guess: the area over twice the skeleton's length */
    double a = p.object_area / (2 * fmax(line_length(&rs), 1));
    for (int pass = 0; pass < 2; pass++) {
        recentre(&p, mask, &rs, a, hw, 0, rs.n);
        int m = 0;
        for (int i = rs.n / 4; i < rs.n - rs.n / 4; i++)
            if (!isnan(hw[i]))
                tmp[m++] = hw[i];
        if (m < 3) {
            s = bc_error(BC_ERR_NO_CONVERGENCE,
                         "centerline: picture '%s': no actuator found: "
                         "the piece found has no width along its "
                         "skeleton",
                         name);
            goto fail;
        }
        qsort(tmp, (size_t)m, sizeof(double), cmp_double);
        a = tmp[m / 2];
        line_free(&sm);
        if ((s = smooth_line(&rs, 2.0, &sm)))
            goto fail;
        line_free(&rs);
        if ((s = resample(&sm, 1.0, &rs)))
            goto fail;
        bc_free(hw);
        bc_free(tmp);
        hw = bc_malloc(sizeof(double) * (size_t)rs.n);
        tmp = bc_malloc(sizeof(double) * (size_t)rs.n);
        if (!hw || !tmp) {
            s = bc_error(BC_ERR_NOMEM, "out of memory");
            goto fail;
        }
    }
    double Lraw = line_length(&rs);
    if (Lraw < 6 * a) {
        s = bc_error(BC_ERR_NO_CONVERGENCE,
                     "centerline: picture '%s': no actuator found: the "
                     "piece found is %.0f px long and %.0f px wide (a "
                     "tube at least 3 times as long as wide is needed)",
                     name, Lraw + 2 * a, 2 * a);
        goto fail;
    }
    double w = isnan(def->window) ? a : def->window * def->scale;
    r->window = w / def->scale;
    r->tube_radius = a / def->scale;
    /* the path without its first and last 2 a */
    int i0 = (int)ceil(CUT_CLAMP * a), i1 = rs.n - 1 - (int)ceil(CUT_TIP * a);
    for (int i = i0; i <= i1; i++)
        if ((s = push(&cl, rs.x[i], rs.y[i])))
            goto fail;
    theta = bc_malloc(sizeof(double) * (size_t)cl.n);
    th = bc_malloc(sizeof(double) * (size_t)cl.n);
    kk = bc_malloc(sizeof(double) * (size_t)cl.n);
    if (!theta || !th || !kk) {
        s = bc_error(BC_ERR_NOMEM, "out of memory");
        goto fail;
    }
    angles(&cl, theta);
    local_lines(theta, cl.n, 1.0, w, th, kk);
    /* back to the clamped end's face, forward to the tip, along the circles of the ends'
     * lines of theta over 3 w */
    double wend = fmin(END_WINDOWS * w, line_length(&cl) / 3);
    extension back = {cl.x[0], cl.y[0], 0, 0, 0}, fwd = {cl.x[cl.n - 1], cl.y[cl.n - 1], 0, 0, 0};
    end_fit(theta, cl.n, 1.0, wend, 0, true, &back.th, &back.k, &back.q);
    end_fit(theta, cl.n, 1.0, wend, 0, false, &fwd.th, &fwd.k, &fwd.q);
    back.th += BC_PI, back.k = -back.k; /* backward: u = -x */
    double uc = ext_exit(&p, &back, 4 * a + 8);
    double ut = ext_exit(&p, &fwd, 4 * a + 8);
    if (isnan(uc))
        uc = 0;
    if (isnan(ut)) {
        s = bc_error(BC_ERR_NO_CONVERGENCE,
                     "centerline: picture '%s': the actuator's free end "
                     "was not found beyond its skeleton",
                     name);
        goto fail;
    }
    ext_point(&fwd, ut, &r->tip_x, &r->tip_y);
    line full = {0};
    for (double u = uc; u > 0; u -= 1.0) {
        double x, y;
        ext_point(&back, u, &x, &y);
        if ((s = push(&full, x, y)))
            break;
    }
    /* the tip's end: one radius before the tip, on the arc or back inside the path */
    double ue = ut - a;
    int keep = cl.n;
    if (ue < 0) {
        keep = cl.n - (int)ceil(-ue);
        keep = keep < 2 ? 2 : keep;
    }
    for (int i = 0; s == BC_OK && i < keep; i++)
        s = push(&full, cl.x[i], cl.y[i]);
    for (double u = 1.0; s == BC_OK && ue > 0 && u < ue + 1.0; u += 1.0) {
        double x, y;
        ext_point(&fwd, fmin(u, ue), &x, &y);
        s = push(&full, x, y);
    }
    /* the continued ends re-centred between the tube's walls too (a flat end's walls reach
     * its face, but blurred there: not the first a / 2; a rounded end's reach its centre),
     * smoothed and resampled */
    line rf = {0}, sf = {0};
    if (s == BC_OK)
        s = resample(&full, 1.0, &rf);
    line_free(&full);
    double *hwf = s == BC_OK ? bc_malloc(sizeof(double) * (size_t)rf.n) : NULL;
    if (s == BC_OK && !hwf)
        s = bc_error(BC_ERR_NOMEM, "out of memory");
    if (s == BC_OK) {
        int skip = (int)ceil(0.5 * a);
        recentre(&p, mask, &rf, a, hwf, skip, rf.n);
        s = smooth_line(&rf, 2.0, &sf);
    }
    if (s == BC_OK)
        s = resample(&sf, 1.0, &fin);
    bc_free(hwf);
    line_free(&rf);
    line_free(&sf);
    if (s)
        goto fail;
    int n = fin.n;
    r->points = n;
    r->px = bc_malloc(sizeof(double) * (size_t)n);
    r->py = bc_malloc(sizeof(double) * (size_t)n);
    r->x = bc_malloc(sizeof(double) * (size_t)n);
    r->y = bc_malloc(sizeof(double) * (size_t)n);
    r->s = bc_malloc(sizeof(double) * (size_t)n);
    r->theta = bc_malloc(sizeof(double) * (size_t)n);
    r->kappa = bc_malloc(sizeof(double) * (size_t)n);
    bc_free(theta);
    theta = bc_malloc(sizeof(double) * (size_t)n);
    if (!r->px || !r->py || !r->x || !r->y || !r->s || !r->theta || !r->kappa || !theta) {
        s = bc_error(BC_ERR_NOMEM, "out of memory");
        goto fail;
    }
    double L = line_length(&fin), ds = L / (n - 1);
    angles(&fin, theta);
    local_lines(theta, n, ds, w, r->theta, r->kappa);
    for (int i = 0; i < n; i++) {
        r->px[i] = fin.x[i], r->py[i] = fin.y[i];
        r->x[i] = (fin.x[i] - fin.x[0]) / def->scale;
        r->y[i] = -(fin.y[i] - fin.y[0]) / def->scale;
        r->s[i] = i * ds / def->scale;
        r->kappa[i] *= def->scale;
    }
    r->length = L / def->scale;
    r->length_to_tip = r->length + r->tube_radius;
    /* the ends' tangents: lines of theta over the first and last 3 w (less noisy than the
     * local lines of w at the ends, which rest on half a window) */
    double tha, thb, ka, kb, qa, qb;
    end_fit(theta, n, ds, fmin(END_WINDOWS * w, L / 3), (int)ceil(0.5 * a / ds), true, &tha, &ka,
            &qa);
    end_fit(theta, n, ds, fmin(END_WINDOWS * w, L / 3), 0, false, &thb, &kb, &qb);
    tha =
        end_tangent(&fin, ds, fmin(END_WINDOWS * w, L / 3), (int)ceil(0.5 * a / ds), true, tha, ka);
    thb = end_tangent(&fin, ds, fmin(END_WINDOWS * w, L / 3), 0, false, thb, kb);
    r->theta[0] = tha, r->theta[n - 1] = thb;
    r->tip_angle = thb - tha;
    r->mean_curvature = r->tip_angle / r->length;
    if (def->hanging) {
        r->hang_depth = -r->y[n - 1];
        r->end_to_end = hypot(r->x[n - 1], r->y[n - 1]);
    } else {
        r->hang_depth = r->end_to_end = NAN;
    }
    snprintf(r->message, sizeof r->message,
             "clamped at the %s; %d skeleton branch%s left out; "
             "the centerline stops one tube radius (%.3g mm) "
             "before the tip",
             bc_measure_side_name(def->clamp), r->branches_pruned,
             r->branches_pruned == 1 ? "" : "es", r->tube_radius * 1e3);
    r->status = BC_OK;
    *out = r;
    r = NULL;
fail:
    line_free(&raw), line_free(&sm), line_free(&rs), line_free(&cl), line_free(&fin);
    bc_free(hw), bc_free(tmp), bc_free(theta), bc_free(th), bc_free(kk);
    pixDestroy(&mask);
    bc_mpicture_free(&p);
    bc_exp_measure_centerline_destroy(r);
    return s;
}
