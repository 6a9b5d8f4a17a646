/* Line plots on linear or logarithmic axes, drawn with cairo (PNG, SVG, PDF).
 *
 * The figure imitates matplotlib's defaults, scaled by u = min(width, height) / 333
 * (clamped to 0.8..2.8) so that a 640 x 440 pt figure reads like matplotlib's at 100 dpi:
 * 10u pt tick and axis labels, 12u pt title, 1.5u pt lines, 6u pt markers, outward ticks
 * 3.5u (major) and 2u (minor) long on the bottom and left spines, all four spines drawn.
 *
 * Data to page: t = v (linear) or log10 v (log), p = p0 + (t - t0) / (t1 - t0) (p1 - p0).
 * A point is plottable when both coordinates are finite (and > 0 on a log axis); a line
 * breaks at any other point. Automatic ranges: linear, the data range widened by 5% of
 * its span on each side; log, the enclosing whole decades when they at most widen the data
 * span (in decades, plus 0.1) by half, else the data range widened by 5% in log10.
 * Segments are clipped to the plot box (Liang and Barsky, 1984) in double precision
 * before cairo sees them, so far-off points do not overflow its 24.8 fixed-point
 * coordinates; cairo's clip then trims line caps and markers at the box.
 *
 * Layout: the margins are the extents of the tick labels, axis labels and title, found by
 * iterating ticks -> label sizes -> margins until they settle (tick counts depend on the
 * axis lengths: at most 9, fewer until neighbouring labels leave a gap of one em).
 * The legend goes to the corner of the plot box that covers the fewest data points and
 * line segments, top-left first when they tie; the middles of the sides and the centre
 * are tried after the corners, and taken only if they cover strictly fewer.
 *
 * Colours: Okabe and Ito's palette ("Color Universal Design", 2008), distinguishable
 * under the common colour-vision deficiencies; markers also change shape from curve to
 * curve (circle, square, triangle, diamond) so that a grey-scale print keeps them apart.
 * Labels, titles and legend entries accept the ^{...} and _{...} markup of
 * plot_internal.h. */
#include "plot_internal.h"

#include "core/core.h"

#include <float.h>
#include <math.h>
#include <string.h>

typedef struct curve {
    double *x, *y;
    int n;
    char *label; ///< NULL: no legend entry
    bc_plot_style style;
    int index; ///< order of addition: colour and marker shape
} curve;

struct bc_plot {
    bc_plot_def def;
    curve *curves;
    int count, capacity;
};

/* Okabe-Ito, without yellow (too pale on white), black last. */
static const double g_palette[][3] = {
    {0.000, 0.447, 0.698}, /* blue #0072B2 */
    {0.835, 0.369, 0.000}, /* vermillion #D55E00 */
    {0.000, 0.620, 0.451}, /* bluish green #009E73 */
    {0.800, 0.475, 0.655}, /* reddish purple #CC79A7 */
    {0.902, 0.624, 0.000}, /* orange #E69F00 */
    {0.337, 0.706, 0.914}, /* sky blue #56B4E9 */
    {0.000, 0.000, 0.000}, /* black */
};
#define PALETTE_SIZE ((int)(sizeof g_palette / sizeof g_palette[0]))

bc_plot_def bc_plot_def_default(void)
{
    bc_plot_def d;
    memset(&d, 0, sizeof d);
    d.width = 640;
    d.height = 440;
    d.xmin = d.xmax = d.ymin = d.ymax = NAN;
    return d;
}

/* ---- Definition and curves ----------------------------------------------------------- */

static int check_range_pair(const char *lo_name, double lo, const char *hi_name, double hi, int log)
{
    if (isinf(lo))
        return bc_error(BC_ERR_INVALID, "%s = %g: must be finite, or NaN for automatic", lo_name,
                        lo);
    if (isinf(hi))
        return bc_error(BC_ERR_INVALID, "%s = %g: must be finite, or NaN for automatic", hi_name,
                        hi);
    if (log && lo <= 0)
        return bc_error(BC_ERR_INVALID, "%s = %g: must be > 0 on a logarithmic axis", lo_name, lo);
    if (log && hi <= 0)
        return bc_error(BC_ERR_INVALID, "%s = %g: must be > 0 on a logarithmic axis", hi_name, hi);
    if (lo >= hi)
        return bc_error(BC_ERR_INVALID, "%s = %g, %s = %g: must have %s < %s", lo_name, lo, hi_name,
                        hi, lo_name, hi_name);
    return BC_OK;
}

static char *dup_or_null(const char *s, int *status)
{
    if (!s)
        return NULL;
    char *d = bc_strdup(s);
    if (!d)
        *status = BC_ERR_NOMEM;
    return d;
}

int bc_plot_create(const bc_plot_def *def, bc_plot **out)
{
    if (!out)
        return bc_error(BC_ERR_INVALID, "bc_plot_create: out must not be NULL");
    *out = NULL;
    if (!def)
        return bc_error(BC_ERR_INVALID, "bc_plot_create: def must not be NULL");
    int s = bc_check_range("plot.width", def->width, "pt", 64, false, 16384, false);
    if (s)
        return s;
    if ((s = bc_check_range("plot.height", def->height, "pt", 64, false, 16384, false)))
        return s;
    if ((s = check_range_pair("plot.xmin", def->xmin, "plot.xmax", def->xmax, def->xlog)))
        return s;
    if ((s = check_range_pair("plot.ymin", def->ymin, "plot.ymax", def->ymax, def->ylog)))
        return s;
    bc_plot *p = bc_calloc(1, sizeof *p);
    if (!p)
        return BC_ERR_NOMEM;
    p->def = *def;
    p->def.xlog = def->xlog != 0;
    p->def.ylog = def->ylog != 0;
    s = BC_OK;
    p->def.title = dup_or_null(def->title, &s);
    p->def.xlabel = dup_or_null(def->xlabel, &s);
    p->def.ylabel = dup_or_null(def->ylabel, &s);
    if (s) {
        bc_plot_destroy(p);
        return s;
    }
    *out = p;
    return BC_OK;
}

void bc_plot_destroy(bc_plot *p)
{
    if (!p)
        return;
    for (int i = 0; i < p->count; i++) {
        bc_free(p->curves[i].x);
        bc_free(p->curves[i].y);
        bc_free(p->curves[i].label);
    }
    bc_free(p->curves);
    bc_free((char *)p->def.title);
    bc_free((char *)p->def.xlabel);
    bc_free((char *)p->def.ylabel);
    bc_free(p);
}

int bc_plot_add(bc_plot *p, const double *x, const double *y, int n, const char *label,
                bc_plot_style style)
{
    return bc_plot_add_colored(p, x, y, n, label, style, -1);
}

int bc_plot_add_colored(bc_plot *p, const double *x, const double *y, int n, const char *label,
                        bc_plot_style style, int color)
{
    if (!p)
        return bc_error(BC_ERR_INVALID, "bc_plot_add: plot must not be NULL");
    if (!x || !y)
        return bc_error(BC_ERR_INVALID, "plot curve %d: x and y must not be NULL", p->count);
    if (n < 1)
        return bc_error(BC_ERR_INVALID, "plot curve %d: n = %d points: must be >= 1", p->count, n);
    if ((int)style < BC_PLOT_LINE || (int)style > BC_PLOT_BAND)
        return bc_error(BC_ERR_INVALID, "plot curve %d: style = %d: must be in [0, 4]", p->count,
                        (int)style);
    if (p->count == p->capacity) {
        int cap = p->capacity ? 2 * p->capacity : 8;
        curve *c = bc_malloc((size_t)cap * sizeof *c);
        if (!c)
            return BC_ERR_NOMEM;
        if (p->count)
            memcpy(c, p->curves, (size_t)p->count * sizeof *c);
        bc_free(p->curves);
        p->curves = c;
        p->capacity = cap;
    }
    curve c = {0};
    c.n = n;
    c.style = style;
    c.index = color >= 0 ? color : p->count;
    c.x = bc_malloc((size_t)n * sizeof(double));
    c.y = bc_malloc((size_t)n * sizeof(double));
    int s = BC_OK;
    c.label = (label && label[0]) ? dup_or_null(label, &s) : NULL;
    if (!c.x || !c.y || s) {
        bc_free(c.x);
        bc_free(c.y);
        bc_free(c.label);
        return BC_ERR_NOMEM;
    }
    memcpy(c.x, x, (size_t)n * sizeof(double));
    memcpy(c.y, y, (size_t)n * sizeof(double));
    p->curves[p->count++] = c;
    return BC_OK;
}

int bc_plot_add_band(bc_plot *p, const double *x, const double *lo, const double *hi, int n,
                     const char *label, int color)
{
    if (!x || !lo || !hi)
        return bc_error(BC_ERR_INVALID, "plot band: x, lo and hi must not be NULL");
    if (n < 2)
        return bc_error(BC_ERR_INVALID, "plot band: n = %d points: must be >= 2", n);
    double *px = bc_malloc(2 * (size_t)n * sizeof(double));
    double *py = bc_malloc(2 * (size_t)n * sizeof(double));
    int s = BC_ERR_NOMEM;
    if (px && py) {
        for (int k = 0; k < n; k++) {
            px[k] = x[k], py[k] = lo[k];
            px[2 * n - 1 - k] = x[k], py[2 * n - 1 - k] = hi[k];
        }
        s = bc_plot_add_colored(p, px, py, 2 * n, label, BC_PLOT_BAND, color);
    }
    bc_free(px);
    bc_free(py);
    return s;
}

/* ---- Axes ---------------------------------------------------------------------------- */

typedef struct axis {
    double lo, hi; ///< data range
    int log;
    double p0, p1; ///< page coordinates of lo and hi [pt]
    bc_plot_ticks ticks;
} axis;

static int plottable(double v, int log) { return isfinite(v) && (!log || v > 0); }

static double axis_t(const axis *a, double v) { return a->log ? log10(v) : v; }

static double axis_map(const axis *a, double v)
{
    double t0 = axis_t(a, a->lo), t1 = axis_t(a, a->hi);
    return a->p0 + (axis_t(a, v) - t0) / (t1 - t0) * (a->p1 - a->p0);
}

static void data_extent(const bc_plot *p, int vertical, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int i = 0; i < p->count; i++) {
        const curve *c = &p->curves[i];
        for (int k = 0; k < c->n; k++) {
            if (!plottable(c->x[k], p->def.xlog) || !plottable(c->y[k], p->def.ylog))
                continue;
            double v = vertical ? c->y[k] : c->x[k];
            *lo = fmin(*lo, v);
            *hi = fmax(*hi, v);
        }
    }
}

static double clamp_finite(double v) { return fmax(-DBL_MAX, fmin(DBL_MAX, v)); }

static void auto_range(double dlo, double dhi, int log, double *lo, double *hi)
{
    if (!(dlo <= dhi)) {
        *lo = log ? 1 : 0;
        *hi = log ? 10 : 1;
        return;
    }
    if (!log) {
        double half = 0.5 * dhi - 0.5 * dlo;
        if (half == 0)
            half = dlo != 0 ? 0.5 * fabs(dlo) : 0.5;
        *lo = clamp_finite(dlo - 0.1 * half);
        *hi = clamp_finite(dhi + 0.1 * half);
        return;
    }
    double l0 = log10(dlo), l1 = log10(dhi);
    double f0 = floor(l0), c1 = ceil(l1);
    if (c1 == f0)
        c1 = f0 + 1;
    if (l0 == l1 && l0 == f0) {
        f0 -= 1;
        c1 = l0 + 1;
    }
    if (c1 - f0 <= 1.5 * (l1 - l0 + 0.1)) {
        *lo = pow(10.0, f0);
        *hi = pow(10.0, c1);
    } else {
        double m = 0.05 * (l1 - l0);
        *lo = pow(10.0, l0 - m);
        *hi = pow(10.0, l1 + m);
    }
}

static void resolve_range(const bc_plot *p, int vertical, double *lo, double *hi)
{
    int log = vertical ? p->def.ylog : p->def.xlog;
    double glo = vertical ? p->def.ymin : p->def.xmin;
    double ghi = vertical ? p->def.ymax : p->def.xmax;
    double dlo, dhi;
    data_extent(p, vertical, &dlo, &dhi);
    auto_range(dlo, dhi, log, lo, hi);
    if (!isnan(glo))
        *lo = glo;
    if (!isnan(ghi))
        *hi = ghi;
    if (*lo < *hi)
        return;
    /* One end given beyond the data: extend the other by a decade or a unit. */
    if (!isnan(glo))
        *hi = log ? *lo * 10 : *lo + fmax(fabs(*lo), 1);
    else
        *lo = log ? *hi / 10 : *hi - fmax(fabs(*hi), 1);
}

/* ---- Layout -------------------------------------------------------------------------- */

typedef struct layout {
    double u;                     ///< scale [pt per matplotlib pt]
    double fs, fs_title;          ///< font sizes [pt]
    double x0, x1, y0, y1;        ///< plot box: left, right, bottom, top [pt]
    double tick, minor, tick_pad; ///< tick lengths and label gap [pt]
    double label_pad, title_pad, edge;
    double frame_lw;
    axis ax, ay;
    double xlab_h, ylab_w; ///< largest x tick label height, y tick label width
} layout;

/* Pixel snapping of the frame: a 1-pt line centred on a half-integer fills one PNG row. */
static double snap(const layout *L, double v)
{
    double lw = L->frame_lw;
    return ((long)lround(lw) % 2) ? floor(v) + 0.5 : round(v);
}

static int labels_overlap(cairo_t *cr, const layout *L, const axis *a, int vertical)
{
    double prev_pos = 0, prev_half = 0;
    for (int i = 0; i < a->ticks.n_major; i++) {
        bc_plot_text_box b = bc_plot_text_measure(cr, a->ticks.label[i]);
        double pos = axis_map(a, a->ticks.major[i]);
        double half = vertical ? 0.5 * (b.ascent + b.descent) : 0.5 * b.width;
        if (i > 0 && fabs(pos - prev_pos) < prev_half + half + (vertical ? 0.5 : 1.0) * L->fs)
            return 1;
        prev_pos = pos;
        prev_half = half;
    }
    return 0;
}

static void choose_ticks(cairo_t *cr, const layout *L, axis *a, int vertical)
{
    double len = fabs(a->p1 - a->p0);
    int n = (int)(len / ((vertical ? 2.2 : 3.0) * L->fs));
    n = n < 3 ? 3 : n > 9 ? 9 : n;
    for (;;) {
        bc_plot_axis_ticks(a->lo, a->hi, a->log, n, &a->ticks);
        if (n <= 2 || !labels_overlap(cr, L, a, vertical))
            break;
        n--;
    }
}

/* Widen one axis's range about its centre so that a unit has the same length on both
 * axes in the current plot box (shapes drawn to scale). */
static void equalise(const bc_plot *p, layout *L)
{
    resolve_range(p, 0, &L->ax.lo, &L->ax.hi);
    resolve_range(p, 1, &L->ay.lo, &L->ay.hi);
    double bw = L->x1 - L->x0, bh = L->y0 - L->y1;
    double sx = bw / (L->ax.hi - L->ax.lo), sy = bh / (L->ay.hi - L->ay.lo);
    if (!(bw > 0 && bh > 0 && sx > 0 && sy > 0))
        return;
    if (sx > sy) {
        double c = 0.5 * (L->ax.lo + L->ax.hi), half = 0.5 * bw / sy;
        L->ax.lo = c - half;
        L->ax.hi = c + half;
    } else {
        double c = 0.5 * (L->ay.lo + L->ay.hi), half = 0.5 * bh / sx;
        L->ay.lo = c - half;
        L->ay.hi = c + half;
    }
}

static void layout_compute(cairo_t *cr, const bc_plot *p, layout *L)
{
    const bc_plot_def *d = &p->def;
    double w = d->width, h = d->height;
    double u = fmin(w, h) / 333.0;
    L->u = u = u < 0.8 ? 0.8 : u > 2.8 ? 2.8 : u;
    L->fs = 10 * u;
    L->fs_title = 12 * u;
    L->tick = 3.5 * u;
    L->minor = 2 * u;
    L->tick_pad = 3.5 * u;
    L->label_pad = 4 * u;
    L->title_pad = 6 * u;
    L->edge = 0.8 * L->fs;
    L->frame_lw = fmax(1.0, round(0.8 * u));
    resolve_range(p, 0, &L->ax.lo, &L->ax.hi);
    resolve_range(p, 1, &L->ay.lo, &L->ay.hi);
    L->ax.log = d->xlog;
    L->ay.log = d->ylog;

    double left = 5 * L->fs, right = 1.5 * L->fs, top = 2 * L->fs, bottom = 3.5 * L->fs;
    bc_plot_font(cr, L->fs, 0);
    bc_plot_text_box title = {0}, xl = {0}, yl = {0};
    if (d->xlabel)
        xl = bc_plot_text_measure(cr, d->xlabel);
    if (d->ylabel)
        yl = bc_plot_text_measure(cr, d->ylabel);
    if (d->title) {
        bc_plot_font(cr, L->fs_title, 0);
        title = bc_plot_text_measure(cr, d->title);
        bc_plot_font(cr, L->fs, 0);
    }
    for (int iter = 0; iter < 6; iter++) {
        /* Keep a usable box on tiny figures. */
        left = fmin(left, 0.45 * w);
        right = fmin(right, 0.2 * w);
        top = fmin(top, 0.3 * h);
        bottom = fmin(bottom, 0.45 * h);
        L->x0 = left;
        L->x1 = w - right;
        L->y0 = h - bottom;
        L->y1 = top;
        L->ax.p0 = L->x0;
        L->ax.p1 = L->x1;
        L->ay.p0 = L->y0;
        L->ay.p1 = L->y1;
        if (d->equal_aspect && !d->xlog && !d->ylog)
            equalise(p, L);
        choose_ticks(cr, L, &L->ax, 0);
        choose_ticks(cr, L, &L->ay, 1);

        double xh = 0, yw = 0, over_right = 0, over_left = 0, over_top = 0;
        for (int i = 0; i < L->ax.ticks.n_major; i++) {
            bc_plot_text_box b = bc_plot_text_measure(cr, L->ax.ticks.label[i]);
            double pos = axis_map(&L->ax, L->ax.ticks.major[i]);
            xh = fmax(xh, b.ascent + b.descent);
            over_right = fmax(over_right, pos + 0.5 * b.width - L->x1);
            over_left = fmax(over_left, L->x0 - (pos - 0.5 * b.width));
        }
        for (int i = 0; i < L->ay.ticks.n_major; i++) {
            bc_plot_text_box b = bc_plot_text_measure(cr, L->ay.ticks.label[i]);
            double pos = axis_map(&L->ay, L->ay.ticks.major[i]);
            yw = fmax(yw, b.width);
            over_top = fmax(over_top, L->y1 - (pos - 0.5 * b.ascent));
        }
        L->xlab_h = xh;
        L->ylab_w = yw;
        bc_plot_text_box mx = bc_plot_text_measure(cr, L->ax.ticks.multiplier);
        bc_plot_text_box my = bc_plot_text_measure(cr, L->ay.ticks.multiplier);
        double row = d->xlabel ? xl.ascent + xl.descent : 0;
        if (L->ax.ticks.multiplier[0])
            row = fmax(row, mx.ascent + mx.descent);
        double nb = L->edge + L->tick + L->tick_pad + xh;
        if (row > 0)
            nb += L->label_pad + row;
        double nl = L->edge + L->tick + L->tick_pad + yw;
        if (d->ylabel)
            nl += L->label_pad + yl.ascent + yl.descent;
        nl = fmax(nl, L->edge + over_left);
        double nt = L->edge + fmax(0, over_top);
        if (L->ay.ticks.multiplier[0])
            nt = fmax(nt, L->edge + my.ascent + my.descent + 0.5 * L->title_pad);
        if (d->title)
            nt = fmax(nt, L->edge + title.ascent + title.descent + L->title_pad);
        double nr = L->edge + fmax(0, over_right);
        nl = ceil(nl);
        nb = ceil(nb);
        nt = ceil(nt);
        nr = ceil(nr);
        int settled = nl == left && nr == right && nt == top && nb == bottom;
        left = nl;
        right = nr;
        top = nt;
        bottom = nb;
        if (settled)
            break;
    }
    L->x0 = snap(L, L->x0);
    L->x1 = snap(L, L->x1);
    L->y0 = snap(L, L->y0);
    L->y1 = snap(L, L->y1);
    L->ax.p0 = L->x0;
    L->ax.p1 = L->x1;
    L->ay.p0 = L->y0;
    L->ay.p1 = L->y1;
}

/* ---- Curves -------------------------------------------------------------------------- */

/* Clip the segment (a)-(b) to the rectangle [x0, x1] x [y0, y1] (Liang-Barsky); returns
 * 0 if nothing is left, else overwrites a and b with the visible part. */
static int clip_segment(double *ax, double *ay, double *bx, double *by, double x0, double x1,
                        double y0, double y1)
{
    double dx = *bx - *ax, dy = *by - *ay, t0 = 0, t1 = 1;
    double pq[4][2] = {{-dx, *ax - x0}, {dx, x1 - *ax}, {-dy, *ay - y0}, {dy, y1 - *ay}};
    for (int i = 0; i < 4; i++) {
        double pk = pq[i][0], qk = pq[i][1];
        if (pk == 0) {
            if (qk < 0)
                return 0;
            continue;
        }
        double r = qk / pk;
        if (pk < 0) {
            if (r > t1)
                return 0;
            if (r > t0)
                t0 = r;
        } else {
            if (r < t0)
                return 0;
            if (r < t1)
                t1 = r;
        }
    }
    double sx = *ax, sy = *ay;
    if (t1 < 1) {
        *bx = sx + t1 * dx;
        *by = sy + t1 * dy;
    }
    if (t0 > 0) {
        *ax = sx + t0 * dx;
        *ay = sy + t0 * dy;
    }
    return 1;
}

/* Page coordinates of point k of c; 0 if it is not plottable. */
static int point_at(const layout *L, const curve *c, int k, double *px, double *py)
{
    if (!plottable(c->x[k], L->ax.log) || !plottable(c->y[k], L->ay.log))
        return 0;
    *px = axis_map(&L->ax, c->x[k]);
    *py = axis_map(&L->ay, c->y[k]);
    return isfinite(*px) && isfinite(*py);
}

static int has_line(const curve *c)
{
    return c->style != BC_PLOT_MARKERS && c->style != BC_PLOT_BAND;
}
static int has_markers(const curve *c)
{
    return c->style == BC_PLOT_MARKERS || c->style == BC_PLOT_LINE_MARKERS;
}

static void set_colour(cairo_t *cr, int index)
{
    const double *c = g_palette[index % PALETTE_SIZE];
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
}

static void set_line_style(cairo_t *cr, const layout *L, const curve *c)
{
    double lw = 1.5 * L->u;
    cairo_set_line_width(cr, lw);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    if (c->style == BC_PLOT_DASHED) {
        double dash[2] = {3.7 * lw, 1.6 * lw};
        cairo_set_dash(cr, dash, 2, 0);
    } else {
        cairo_set_dash(cr, NULL, 0, 0);
    }
}

static void marker_path(cairo_t *cr, const layout *L, int shape, double x, double y)
{
    double s = 6 * L->u;
    cairo_new_sub_path(cr);
    switch (shape % 4) {
    case 0:
        cairo_arc(cr, x, y, 0.5 * s, 0, 2 * BC_PI);
        break;
    case 1:
        cairo_rectangle(cr, x - 0.42 * s, y - 0.42 * s, 0.84 * s, 0.84 * s);
        break;
    case 2:
        cairo_move_to(cr, x, y - 0.62 * s);
        cairo_line_to(cr, x - 0.54 * s, y + 0.31 * s);
        cairo_line_to(cr, x + 0.54 * s, y + 0.31 * s);
        cairo_close_path(cr);
        break;
    default:
        cairo_move_to(cr, x, y - 0.6 * s);
        cairo_line_to(cr, x - 0.45 * s, y);
        cairo_line_to(cr, x, y + 0.6 * s);
        cairo_line_to(cr, x + 0.45 * s, y);
        cairo_close_path(cr);
        break;
    }
}

/* A band: its finite points as one closed polygon, filled at a quarter of its colour. */
static void draw_band(cairo_t *cr, const layout *L, const curve *c)
{
    const double *rgb = g_palette[c->index % PALETTE_SIZE];
    cairo_set_source_rgba(cr, rgb[0], rgb[1], rgb[2], 0.25);
    cairo_new_path(cr);
    int started = 0;
    for (int k = 0; k < c->n; k++) {
        double x, y;
        if (!point_at(L, c, k, &x, &y))
            continue;
        if (started)
            cairo_line_to(cr, x, y);
        else
            cairo_move_to(cr, x, y);
        started = 1;
    }
    if (started) {
        cairo_close_path(cr);
        cairo_fill(cr);
    }
}

static void draw_curve(cairo_t *cr, const layout *L, const curve *c)
{
    if (c->style == BC_PLOT_BAND) {
        draw_band(cr, L, c);
        return;
    }
    double m = 12 * L->u; /* beyond the box by more than a line cap or a marker */
    double cx0 = L->x0 - m, cx1 = L->x1 + m, cy0 = L->y1 - m, cy1 = L->y0 + m;
    set_colour(cr, c->index);
    if (has_line(c)) {
        set_line_style(cr, L, c);
        int prev = 0, pen = 0;
        double px = 0, py = 0, lx = 0, ly = 0;
        for (int k = 0; k < c->n; k++) {
            double x, y;
            if (!point_at(L, c, k, &x, &y)) {
                prev = pen = 0;
                continue;
            }
            if (prev) {
                double ax = px, ay = py, bx = x, by = y;
                if (clip_segment(&ax, &ay, &bx, &by, cx0, cx1, cy0, cy1)) {
                    if (!pen || ax != lx || ay != ly)
                        cairo_move_to(cr, ax, ay);
                    cairo_line_to(cr, bx, by);
                    lx = bx;
                    ly = by;
                    pen = 1;
                }
            }
            px = x;
            py = y;
            prev = 1;
        }
        cairo_stroke(cr);
    }
    if (has_markers(c)) {
        for (int k = 0; k < c->n; k++) {
            double x, y;
            if (point_at(L, c, k, &x, &y) && x >= cx0 && x <= cx1 && y >= cy0 && y <= cy1)
                marker_path(cr, L, c->index, x, y);
        }
        cairo_fill(cr);
    }
}

/* ---- Frame, ticks, labels ------------------------------------------------------------ */

static void draw_frame(cairo_t *cr, const layout *L, const bc_plot_def *d)
{
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_dash(cr, NULL, 0, 0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
    cairo_set_line_width(cr, L->frame_lw);
    cairo_rectangle(cr, L->x0, L->y1, L->x1 - L->x0, L->y0 - L->y1);
    cairo_stroke(cr);

    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    const axis *ax = &L->ax, *ay = &L->ay;
    double eps = 1e-6 * (L->x1 - L->x0);
    for (int pass = 0; pass < 2; pass++) {
        const bc_plot_ticks *tx = &ax->ticks, *ty = &ay->ticks;
        int nx = pass ? tx->n_minor : tx->n_major, ny = pass ? ty->n_minor : ty->n_major;
        double len = pass ? L->minor : L->tick;
        cairo_set_line_width(cr, pass ? fmax(1.0, round(0.6 * L->u)) : L->frame_lw);
        for (int i = 0; i < nx; i++) {
            double x = axis_map(ax, pass ? tx->minor[i] : tx->major[i]);
            if (x < L->x0 - eps || x > L->x1 + eps)
                continue;
            x = snap(L, x);
            cairo_move_to(cr, x, L->y0);
            cairo_line_to(cr, x, L->y0 + len);
        }
        for (int i = 0; i < ny; i++) {
            double y = axis_map(ay, pass ? ty->minor[i] : ty->major[i]);
            if (y < L->y1 - eps || y > L->y0 + eps)
                continue;
            y = snap(L, y);
            cairo_move_to(cr, L->x0, y);
            cairo_line_to(cr, L->x0 - len, y);
        }
        cairo_stroke(cr);
    }

    bc_plot_font(cr, L->fs, 0);
    double ty0 = L->y0 + L->tick + L->tick_pad;
    for (int i = 0; i < ax->ticks.n_major; i++)
        bc_plot_text_draw(cr, ax->ticks.label[i], snap(L, axis_map(ax, ax->ticks.major[i])), ty0,
                          0.5, BC_PLOT_TOP);
    double tx0 = L->x0 - L->tick - L->tick_pad;
    for (int i = 0; i < ay->ticks.n_major; i++)
        bc_plot_text_draw(cr, ay->ticks.label[i], tx0, snap(L, axis_map(ay, ay->ticks.major[i])),
                          1.0, BC_PLOT_MIDDLE);

    if (d->xlabel)
        bc_plot_text_draw(cr, d->xlabel, 0.5 * (L->x0 + L->x1), ty0 + L->xlab_h + L->label_pad, 0.5,
                          BC_PLOT_TOP);
    if (ax->ticks.multiplier[0])
        bc_plot_text_draw(cr, ax->ticks.multiplier, L->x1, ty0 + L->xlab_h + L->label_pad, 1.0,
                          BC_PLOT_TOP);
    if (ay->ticks.multiplier[0])
        bc_plot_text_draw(cr, ay->ticks.multiplier, L->x0, L->y1 - 0.5 * L->title_pad, 0.0,
                          BC_PLOT_BOTTOM);
    if (d->ylabel) {
        bc_plot_text_box b = bc_plot_text_measure(cr, d->ylabel);
        double x = tx0 - L->ylab_w - L->label_pad - b.descent;
        cairo_save(cr);
        cairo_translate(cr, x, 0.5 * (L->y0 + L->y1));
        cairo_rotate(cr, -0.5 * BC_PI);
        bc_plot_text_draw(cr, d->ylabel, 0, 0, 0.5, BC_PLOT_BASELINE);
        cairo_restore(cr);
    }
    if (d->title) {
        bc_plot_font(cr, L->fs_title, 0);
        bc_plot_text_draw(cr, d->title, 0.5 * (L->x0 + L->x1), L->y1 - L->title_pad, 0.5,
                          BC_PLOT_BOTTOM);
    }
}

/* ---- Legend -------------------------------------------------------------------------- */

/* Data points and segments of the plot inside the rectangle: the legend's cost there. */
static int covered(const bc_plot *p, const layout *L, double x0, double x1, double y0, double y1)
{
    int hits = 0;
    for (int i = 0; i < p->count; i++) {
        const curve *c = &p->curves[i];
        int prev = 0;
        double px = 0, py = 0;
        for (int k = 0; k < c->n; k++) {
            double x, y;
            if (!point_at(L, c, k, &x, &y)) {
                prev = 0;
                continue;
            }
            if (x >= x0 && x <= x1 && y >= y0 && y <= y1)
                hits++;
            else if (prev && has_line(c)) {
                double ax = px, ay = py, bx = x, by = y;
                hits += clip_segment(&ax, &ay, &bx, &by, x0, x1, y0, y1);
            }
            px = x;
            py = y;
            prev = 1;
        }
    }
    return hits;
}

static void draw_legend(cairo_t *cr, const bc_plot *p, const layout *L)
{
    int rows = 0;
    double text_w = 0;
    bc_plot_font(cr, L->fs, 0);
    for (int i = 0; i < p->count; i++)
        if (p->curves[i].label) {
            rows++;
            text_w = fmax(text_w, bc_plot_text_measure(cr, p->curves[i].label).width);
        }
    if (!rows)
        return;
    double em = L->fs, pad = 0.5 * em, handle = 2.0 * em, gap = 0.8 * em;
    double row_h = 1.0 * em, spacing = 0.5 * em, inset = 0.5 * em;
    double w = 2 * pad + handle + gap + text_w;
    double h = 2 * pad + rows * row_h + (rows - 1) * spacing;

    /* In order of preference: the corners top-left, top-right, bottom-left, bottom-right,
     * then the middles of the left, right, top and bottom sides, then the centre. */
    double xl = L->x0 + inset, xr = L->x1 - inset - w, xc = 0.5 * (L->x0 + L->x1 - w);
    double yt = L->y1 + inset, yb = L->y0 - inset - h, yc = 0.5 * (L->y0 + L->y1 - h);
    double cx[9] = {xl, xr, xl, xr, xl, xr, xc, xc, xc};
    double cy[9] = {yt, yt, yb, yb, yc, yc, yt, yb, yc};
    int best = 0, best_hits = -1;
    for (int k = 0; k < 9; k++) {
        int hits = covered(p, L, cx[k], cx[k] + w, cy[k], cy[k] + h);
        if (best_hits < 0 || hits < best_hits) {
            best = k;
            best_hits = hits;
        }
    }
    double x = cx[best], y = cy[best], r = 0.2 * em;

    cairo_new_path(cr);
    cairo_arc(cr, x + w - r, y + r, r, -0.5 * BC_PI, 0);
    cairo_arc(cr, x + w - r, y + h - r, r, 0, 0.5 * BC_PI);
    cairo_arc(cr, x + r, y + h - r, r, 0.5 * BC_PI, BC_PI);
    cairo_arc(cr, x + r, y + r, r, BC_PI, 1.5 * BC_PI);
    cairo_close_path(cr);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
    cairo_set_dash(cr, NULL, 0, 0);
    cairo_set_line_width(cr, 0.8 * L->u);
    cairo_stroke(cr);

    double row_y = y + pad + 0.5 * row_h;
    for (int i = 0; i < p->count; i++) {
        const curve *c = &p->curves[i];
        if (!c->label)
            continue;
        double hx = x + pad;
        set_colour(cr, c->index);
        if (c->style == BC_PLOT_BAND) {
            const double *rgb = g_palette[c->index % PALETTE_SIZE];
            cairo_set_source_rgba(cr, rgb[0], rgb[1], rgb[2], 0.25);
            cairo_rectangle(cr, hx, row_y - 0.3 * row_h, handle, 0.6 * row_h);
            cairo_fill(cr);
        }
        if (has_line(c)) {
            set_line_style(cr, L, c);
            cairo_move_to(cr, hx, row_y);
            cairo_line_to(cr, hx + handle, row_y);
            cairo_stroke(cr);
        }
        if (has_markers(c)) {
            marker_path(cr, L, c->index, hx + 0.5 * handle, row_y);
            cairo_fill(cr);
        }
        cairo_set_source_rgb(cr, 0, 0, 0);
        bc_plot_text_draw(cr, c->label, hx + handle + gap, row_y, 0, BC_PLOT_MIDDLE);
        row_y += row_h + spacing;
    }
}

/* ---- Saving -------------------------------------------------------------------------- */

static void render(cairo_t *cr, const bc_plot *p)
{
    layout L;
    memset(&L, 0, sizeof L);
    layout_compute(cr, p, &L);
    cairo_save(cr);
    cairo_rectangle(cr, L.x0, L.y1, L.x1 - L.x0, L.y0 - L.y1);
    cairo_clip(cr);
    for (int pass = 0; pass < 2; pass++) /* the bands under the curves */
        for (int i = 0; i < p->count; i++)
            if ((p->curves[i].style == BC_PLOT_BAND) == (pass == 0))
                draw_curve(cr, &L, &p->curves[i]);
    cairo_restore(cr);
    draw_frame(cr, &L, &p->def);
    draw_legend(cr, p, &L);
}

static int bc_plot_save_c_locale(const bc_plot *p, const char *path)
{
    if (!p)
        return bc_error(BC_ERR_INVALID, "bc_plot_save: plot must not be NULL");
    bc_plot_output out;
    int s = bc_plot_output_open(&out, path, p->def.width, p->def.height);
    if (s)
        return s;
    cairo_t *cr = cairo_create(out.surface);
    bc_plot_text_options(cr);
    render(cr, p);
    cairo_status_t st = cairo_status(cr);
    cairo_destroy(cr);
    if (st != CAIRO_STATUS_SUCCESS) {
        bc_plot_output_abort(&out);
        return bc_error(BC_ERR_IO, "plot path '%s': drawing failed: %s", path,
                        cairo_status_to_string(st));
    }
    return bc_plot_output_close(&out);
}

int bc_plot_save(const bc_plot *p, const char *path)
{
    void *locale = bc_c_locale_enter();
    int result_ = bc_plot_save_c_locale(p, path);
    bc_c_locale_leave(locale);
    return result_;
}
