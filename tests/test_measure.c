/* Measurements from photographs (exp_measure.h), validated on pictures drawn by cairo from
 * known geometry, then blurred (a Gaussian), lit unevenly (a gradient of 30%), and made
 * noisy (5% of the contrast), in both polarities:
 *  (a) sections cast by the library (bc_exp_cast_run: the default recipe, R = 2.4 mm), drawn
 *      at 200 px/mm turned by 20 degrees: R within 0.5%, h_f within 2%, h(psi) within 3% of
 *      the local thickness at every psi;
 *  (b) bent tubes with a rounded free end at 20 px/mm: arcs of known curvature, a tube
 *      whose curvature grows along it (a clothoid, kappa = c s), and a free rod's shape from
 *      the library (bc_exp_rod_run: curled and sagging under its weight): length, mean
 *      curvature within 1% and tip angle within 1 degree;
 *  (c) the loop: the measured profile bent by the energy model (bc_exp_bend_run with the
 *      section's kind profile) gives the exact profile's kappa(P) within 1%;
 *  (d) bad input: a text file, an empty file, a blank picture, a disc without a void, no
 *      scale, a bad scale.
 * The pictures and their overlays are written into the validation directory
 * ($BC_VALIDATION_DIR); measure_section_half.png and measure_centerline_half.png, the
 * overlays at half size, are docs/figures/measure_section.png and measure_centerline.png. */
#define _POSIX_C_SOURCE 200809L

#include "bubblecast/exp_bend.h"
#include "bubblecast/exp_measure.h"
#include "bubblecast/exp_rod.h"
#include "bubblecast/io.h"
#include "test.h"

#include <cairo.h>

#include <stdint.h>

#define PI BC_PI_TEST

typedef struct picture {
    int w, h;
    double *v; /* grey levels, 0-255 */
} picture;

/* A deterministic normal deviate (xorshift64* and Box-Muller). */
static uint64_t g_rng = 0x9E3779B97F4A7C15ull;
static double uniform01(void)
{
    g_rng ^= g_rng >> 12, g_rng ^= g_rng << 25, g_rng ^= g_rng >> 27;
    return ((g_rng * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
}
static double normal(void)
{
    double u = uniform01(), v = uniform01();
    return sqrt(-2 * log(u + 1e-300)) * cos(2 * PI * v);
}

/* The shape's coverage drawn by fn (antialiased, white on black) into p, 0 to 1. */
typedef void (*drawer)(cairo_t *cr, const void *ctx);
static void coverage(picture *p, drawer fn, const void *ctx)
{
    cairo_surface_t *sf = cairo_image_surface_create(CAIRO_FORMAT_A8, p->w, p->h);
    cairo_t *cr = cairo_create(sf);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_BEST);
    fn(cr, ctx);
    cairo_destroy(cr);
    cairo_surface_flush(sf);
    unsigned char *d = cairo_image_surface_get_data(sf);
    int stride = cairo_image_surface_get_stride(sf);
    for (int y = 0; y < p->h; y++)
        for (int x = 0; x < p->w; x++)
            p->v[(size_t)y * p->w + x] = d[(size_t)y * stride + x] / 255.0;
    cairo_surface_destroy(sf);
}

static void blur(picture *p, double sigma)
{
    int rad = (int)ceil(3 * sigma), n = 2 * rad + 1;
    double *k = malloc(sizeof(double) * n), sum = 0;
    for (int i = 0; i < n; i++)
        sum += k[i] = exp(-0.5 * (i - rad) * (i - rad) / (sigma * sigma));
    double *t = malloc(sizeof(double) * (size_t)p->w * p->h);
    for (int pass = 0; pass < 2; pass++) {
        for (int y = 0; y < p->h; y++)
            for (int x = 0; x < p->w; x++) {
                double v = 0;
                for (int i = 0; i < n; i++) {
                    int xx = pass ? x : x + i - rad, yy = pass ? y + i - rad : y;
                    xx = xx < 0 ? 0 : xx >= p->w ? p->w - 1 : xx;
                    yy = yy < 0 ? 0 : yy >= p->h ? p->h - 1 : yy;
                    v += k[i] * p->v[(size_t)yy * p->w + xx];
                }
                t[(size_t)y * p->w + x] = v / sum;
            }
        memcpy(p->v, t, sizeof(double) * (size_t)p->w * p->h);
    }
    free(t);
    free(k);
}

/* Coverage into grey levels: elastomer and background levels, lit by 1 -+ gradient/2 along
 * the diagonal, then noise of sigma noise_frac of the contrast. */
static void develop(picture *p, bool dark, double gradient, double noise_frac)
{
    double fg = dark ? 70 : 190, bg = dark ? 200 : 60, contrast = fabs(fg - bg);
    for (int y = 0; y < p->h; y++)
        for (int x = 0; x < p->w; x++) {
            double c = p->v[(size_t)y * p->w + x];
            double light = 1 + gradient * (0.5 * ((double)x / p->w + (double)y / p->h) - 0.5);
            double v = light * (c * fg + (1 - c) * bg) + noise_frac * contrast * normal();
            p->v[(size_t)y * p->w + x] = v < 0 ? 0 : v > 255 ? 255 : v;
        }
}

typedef struct buffer {
    unsigned char *d;
    size_t n, cap;
} buffer;

static cairo_status_t to_buffer(void *c, const unsigned char *data, unsigned int len)
{
    buffer *b = c;
    if (b->n + len > b->cap) {
        b->cap = 2 * (b->n + len);
        b->d = realloc(b->d, b->cap);
    }
    memcpy(b->d + b->n, data, len);
    b->n += len;
    return CAIRO_STATUS_SUCCESS;
}

/* The picture as a PNG, in memory (and into the file path when not NULL). */
static buffer encode(const picture *p, const char *path)
{
    cairo_surface_t *sf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, p->w, p->h);
    cairo_surface_flush(sf);
    unsigned char *d = cairo_image_surface_get_data(sf);
    int stride = cairo_image_surface_get_stride(sf);
    for (int y = 0; y < p->h; y++) {
        uint32_t *row = (uint32_t *)(void *)(d + (size_t)y * stride);
        for (int x = 0; x < p->w; x++) {
            uint32_t g = (uint32_t)lround(p->v[(size_t)y * p->w + x]);
            row[x] = (g << 16) | (g << 8) | g;
        }
    }
    cairo_surface_mark_dirty(sf);
    buffer b = {0};
    cairo_surface_write_to_png_stream(sf, to_buffer, &b);
    if (path)
        cairo_surface_write_to_png(sf, path);
    cairo_surface_destroy(sf);
    return b;
}

static const char *out_dir(void)
{
    const char *d = getenv("BC_VALIDATION_DIR");
    return d ? d : ".";
}

static void out_path(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/%s", out_dir(), name);
}

/* The PNG at src at half its size into dst (the figures of docs/calibration.md). */
static void half_size(const char *src, const char *dst)
{
    cairo_surface_t *in = cairo_image_surface_create_from_png(src);
    if (cairo_surface_status(in) == CAIRO_STATUS_SUCCESS) {
        int w = cairo_image_surface_get_width(in) / 2, h = cairo_image_surface_get_height(in) / 2;
        cairo_surface_t *out = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
        cairo_t *cr = cairo_create(out);
        cairo_scale(cr, 0.5, 0.5);
        cairo_set_source_surface(cr, in, 0, 0);
        cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_GOOD);
        cairo_paint(cr);
        cairo_destroy(cr);
        CHECK(cairo_surface_write_to_png(out, dst) == CAIRO_STATUS_SUCCESS);
        cairo_surface_destroy(out);
    }
    cairo_surface_destroy(in);
}

/* ---- (a) sections ----------------------------------------------------------------------- */

typedef struct section_shape {
    double cx, cy, R; /* [px] */
    double rot;       /* the top's direction, clockwise from up [rad] */
    const bc_cast_result *cast;
    double scale; /* [px/m] */
} section_shape;

static void draw_section(cairo_t *cr, const void *ctx)
{
    const section_shape *s = ctx;
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
    cairo_arc(cr, s->cx, s->cy, s->R, 0, 2 * PI);
    cairo_close_path(cr);
    int m = 2000;
    for (int k = 0; k < m; k++) {
        double a = 2 * PI * k / m, psi = a <= PI ? a : 2 * PI - a;
        double rv = s->R - bc_cast_thickness_at(s->cast, psi) * s->scale;
        double ang = a + s->rot; /* clockwise from up, in the picture */
        double x = s->cx + rv * sin(ang), y = s->cy - rv * cos(ang);
        (k ? cairo_line_to : cairo_move_to)(cr, x, y);
    }
    cairo_close_path(cr);
    cairo_fill(cr);
}

static bc_exp_cast_result *default_cast(void)
{
    bc_exp_cast_def cd;
    bc_exp_cast_def_init(&cd);
    bc_exp_cast_result *c = NULL;
    CHECK_OK(bc_exp_cast_run(&cd, NULL, &c));
    return c;
}

/* The cast's section drawn at scale px/m, turned by rot, blurred, lit, noisy. */
static buffer section_picture(const bc_cast_result *cast, double scale, double rot, bool dark,
                              const char *path)
{
    double R = cast->radius * scale;
    picture p = {(int)(2 * R + 160), (int)(2 * R + 120), NULL};
    p.v = malloc(sizeof(double) * (size_t)p.w * p.h);
    section_shape s = {p.w / 2.0 + 7.3, p.h / 2.0 - 4.6, R, rot, cast, scale};
    coverage(&p, draw_section, &s);
    blur(&p, 2.0);
    develop(&p, dark, 0.3, 0.05);
    buffer b = encode(&p, path);
    free(p.v);
    return b;
}

static bc_exp_measure_section_result *measure_section(const buffer *b, double scale)
{
    bc_exp_measure_section_def d;
    bc_exp_measure_section_def_init(&d);
    d.image.data = b->d;
    d.image.size = b->n;
    d.scale = scale;
    bc_exp_measure_section_result *r = NULL;
    CHECK_OK(bc_exp_measure_section_run(&d, NULL, &r));
    return r;
}

static void check_section(const bc_exp_measure_section_result *r, const bc_cast_result *cast,
                          double scale, double rot)
{
    if (!r)
        return;
    CHECK(r->void_found);
    CHECK_REL(r->radius, cast->radius, 0.005);
    CHECK_REL(r->h_f, cast->h[0], 0.02);
    CHECK_ABS(remainder(r->top_angle - rot, 2 * PI), 0, 0.5 * PI / 180);
    double worst = 0, worst_psi = 0;
    int checked = 0;
    for (int j = 0; j < r->profile_points; j++) {
        double truth = bc_cast_thickness_at(cast, r->psi[j]);
        if (truth * scale < 4)
            continue;
        double e = fabs(r->h[j] - truth) / truth;
        checked++;
        if (e > worst)
            worst = e, worst_psi = r->psi[j];
    }
    fprintf(stderr,
            "  R %.5g mm (true %.5g), h_f %.5g um (true %.5g), worst h(psi) %.2f%% at "
            "%.1f deg, circle rms %.3g um, top %.2f deg (true %.2f)\n",
            r->radius * 1e3, cast->radius * 1e3, r->h_f * 1e6, cast->h[0] * 1e6, 100 * worst,
            worst_psi * 180 / PI, r->circle_rms * 1e6, r->top_angle * 180 / PI, rot * 180 / PI);
    CHECK(checked == r->profile_points);
    CHECK(worst <= 0.03);
}

static void test_section_dark_and_light(void)
{
    bc_exp_cast_result *c = default_cast();
    if (!c)
        return;
    double scale = 200e3, rot = 20 * PI / 180;
    char path[4200];
    for (int dark = 1; dark >= 0; dark--) {
        out_path(path, sizeof path,
                 dark ? "measure_section_dark.png" : "measure_section_light.png");
        buffer b = section_picture(&c->cast, scale, rot, dark, path);
        bc_exp_measure_section_result *r = measure_section(&b, scale);
        check_section(r, &c->cast, scale, rot);
        if (r) {
            CHECK(r->dark == (bool)dark);
            if (dark) {
                out_path(path, sizeof path, "measure_section.png");
                FILE *f = fopen(path, "wb");
                CHECK(f && bc_exp_measure_section_overlay(r, f) == BC_OK);
                if (f)
                    fclose(f);
                char half[4200];
                out_path(half, sizeof half, "measure_section_half.png");
                half_size(path, half);
                out_path(path, sizeof path, "measure_section.csv");
                f = fopen(path, "w");
                CHECK(f && bc_exp_measure_section_csv(r, f) == BC_OK);
                if (f)
                    fclose(f);
            }
        }
        bc_exp_measure_section_destroy(r);
        free(b.d);
    }
    bc_exp_cast_destroy(c);
}

/* The picture's up as the top: a section drawn upright measures the same; and the file path
 * gives what the bytes give. */
static void test_section_top_up_and_file(void)
{
    bc_exp_cast_result *c = default_cast();
    if (!c)
        return;
    double scale = 200e3;
    char path[4200];
    out_path(path, sizeof path, "measure_section_upright.png");
    buffer b = section_picture(&c->cast, scale, 0, true, path);
    bc_exp_measure_section_def d;
    bc_exp_measure_section_def_init(&d);
    d.image.path = path;
    d.scale = scale;
    d.top = BC_MEASURE_TOP_UP;
    bc_exp_measure_section_result *r = NULL;
    CHECK_OK(bc_exp_measure_section_run(&d, NULL, &r));
    check_section(r, &c->cast, scale, 0);
    bc_exp_measure_section_result *m = measure_section(&b, scale);
    if (r && m)
        CHECK_REL(m->h_f, r->h_f, 0.005);
    if (r) {
        char *json = bc_exp_measure_section_json(r);
        CHECK(json && strstr(json, "\"h_f\"") && strstr(json, "\"profile\"") &&
              strstr(json, "\"circle_rms\""));
        bc_io_free(json);
    }
    bc_exp_measure_section_destroy(r);
    bc_exp_measure_section_destroy(m);
    free(b.d);
    bc_exp_cast_destroy(c);
}

/* (c) the measured wall bent: kappa(P) of the energy model within 1% of the exact wall's. */
static void test_section_to_bend(void)
{
    bc_exp_cast_result *c = default_cast();
    if (!c)
        return;
    double scale = 200e3;
    buffer b = section_picture(&c->cast, scale, -35 * PI / 180, false, NULL);
    bc_exp_measure_section_result *m = measure_section(&b, scale);
    free(b.d);
    if (!m) {
        bc_exp_cast_destroy(c);
        return;
    }
    bc_exp_bend_result *bend[2] = {NULL, NULL};
    for (int k = 0; k < 2; k++) {
        bc_exp_bend_def d;
        bc_exp_bend_def_init(&d);
        d.models = BC_BEND_ENERGY;
        d.section.kind = BC_SECTION_PROFILE;
        d.section.profile_points = k ? m->profile_points : c->cast.n;
        d.section.profile_psi = k ? m->psi : c->cast.psi;
        d.section.profile_h = k ? m->h : c->cast.h;
        d.pressure_points = 5;
        d.pressure_from = 4e3;
        d.pressure_to = 20e3;
        CHECK_OK(bc_exp_bend_run(&d, NULL, &bend[k]));
    }
    if (bend[0] && bend[1]) {
        bc_bend_curve *e = &bend[0]->bend.curve[1], *g = &bend[1]->bend.curve[1];
        CHECK(e->points == 5 && g->points == 5);
        for (int i = 0; i < e->points && i < g->points; i++) {
            fprintf(stderr, "  P = %.0f Pa: kappa %.5g 1/m measured, %.5g exact\n",
                    bend[0]->input.pressure[i], g->kappa[i], e->kappa[i]);
            CHECK_REL(g->kappa[i], e->kappa[i], 0.01);
        }
    }
    bc_exp_bend_destroy(bend[0]);
    bc_exp_bend_destroy(bend[1]);
    bc_exp_measure_section_destroy(m);
    bc_exp_cast_destroy(c);
}

/* ---- (b) centerlines --------------------------------------------------------------------- */

typedef struct tube {
    double x0, y0, th0; /* the clamp point [px], the tangent's angle (y up) [rad] */
    double k0, k1;      /* curvature k0 + k1 s [1/px, 1/px^2] */
    double L, a;        /* length, tube radius [px] */
} tube;

/* The point at s along the tube's centerline (picture coordinates) and its angle. */
static void tube_point(const tube *t, double s, double *x, double *y, double *th)
{
    int n = (int)ceil(s / 0.25) + 1;
    double h = s / (n - 1), px = t->x0, py = t->y0;
    for (int i = 0; i < n - 1; i++) { /* midpoint rule on the exact angle */
        double sm = (i + 0.5) * h, a = t->th0 + t->k0 * sm + 0.5 * t->k1 * sm * sm;
        px += h * cos(a), py -= h * sin(a);
    }
    *x = px, *y = py;
    *th = t->th0 + t->k0 * s + 0.5 * t->k1 * s * s;
}

static void draw_tube(cairo_t *cr, const void *ctx)
{
    const tube *t = ctx;
    int n = (int)ceil(t->L) + 1;
    double x = t->x0, y = t->y0, th;
    for (int i = 0; i < n; i++) {
        tube_point(t, t->L * i / (n - 1), &x, &y, &th);
        (i ? cairo_line_to : cairo_move_to)(cr, x, y);
    }
    cairo_set_line_width(cr, 2 * t->a);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
    cairo_arc(cr, x, y, t->a, 0, 2 * PI);
    cairo_fill(cr);
}

/* A tube's picture: the clamp at (3 a, middle height), sized to hold it. */
static buffer tube_picture(tube *t, bool dark, const char *path, int *w, int *h)
{
    double xmin = 0, xmax = 0, ymin = 0, ymax = 0, x, y, th;
    t->x0 = t->y0 = 0;
    for (int i = 0; i <= 400; i++) {
        tube_point(t, t->L * i / 400, &x, &y, &th);
        xmin = fmin(xmin, x), xmax = fmax(xmax, x), ymin = fmin(ymin, y), ymax = fmax(ymax, y);
    }
    double margin = 3 * t->a;
    picture p = {(int)(xmax - xmin + 2 * margin), (int)(ymax - ymin + 2 * margin), NULL};
    t->x0 = margin - xmin + 0.37, t->y0 = margin - ymin + 0.21;
    p.v = malloc(sizeof(double) * (size_t)p.w * p.h);
    coverage(&p, draw_tube, t);
    blur(&p, 1.5);
    develop(&p, dark, 0.3, 0.05);
    buffer b = encode(&p, path);
    *w = p.w, *h = p.h;
    free(p.v);
    return b;
}

static bc_exp_measure_centerline_result *measure_tube(const buffer *b, double scale, int clamp,
                                                      bool hanging)
{
    bc_exp_measure_centerline_def d;
    bc_exp_measure_centerline_def_init(&d);
    d.image.data = b->d;
    d.image.size = b->n;
    d.scale = scale;
    d.clamp = clamp;
    d.hanging = hanging;
    bc_exp_measure_centerline_result *r = NULL;
    CHECK_OK(bc_exp_measure_centerline_run(&d, NULL, &r));
    return r;
}

static void check_tube(const bc_exp_measure_centerline_result *r, const tube *t, double scale)
{
    if (!r)
        return;
    double turn = t->k0 * t->L + 0.5 * t->k1 * t->L * t->L;
    double kmean = turn / t->L * scale;
    fprintf(stderr,
            "  L %.5g mm (true %.5g), a %.4g mm (true %.4g), mean kappa %.5g 1/m "
            "(true %.5g), tip angle %.3f deg (true %.3f), %d branches pruned\n",
            r->length * 1e3, t->L / scale * 1e3, r->tube_radius * 1e3, t->a / scale * 1e3,
            r->mean_curvature, kmean, r->tip_angle * 180 / PI, turn * 180 / PI, r->branches_pruned);
    {
        double xe, ye, the;
        tube_point(t, t->L, &xe, &ye, &the);
        fprintf(stderr,
                "  theta0 err %.3f deg, thetaL err %.3f deg, end (%.2f %.2f) true (%.2f %.2f)\n",
                remainder(r->theta[0] - t->th0, 2 * PI) * 180 / PI,
                remainder(r->theta[r->points - 1] - the, 2 * PI) * 180 / PI, r->px[r->points - 1],
                r->py[r->points - 1], xe - 0.5, ye - 0.5);
    }
    CHECK_REL(r->length, t->L / scale, 0.01);
    CHECK_REL(r->tube_radius, t->a / scale, 0.03);
    CHECK_REL(r->length_to_tip, r->length + r->tube_radius, 1e-12);
    if (fabs(kmean) > 0)
        CHECK_REL(r->mean_curvature, kmean, 0.01);
    else
        CHECK_ABS(r->mean_curvature, 0, 0.01 / (t->L / scale));
    CHECK_ABS(r->tip_angle * 180 / PI, turn * 180 / PI, 1.0);
    /* the clamp's tangent and the centerline's start */
    CHECK_ABS(remainder(r->theta[0] - t->th0, 2 * PI) * 180 / PI, 0, 1.0);
    /* the library's pixel centres are at whole numbers, cairo's at halves */
    CHECK_ABS(r->px[0], t->x0 - 0.5, 1.0);
    CHECK_ABS(r->py[0], t->y0 - 0.5, 1.0);
}

static void test_centerline_arcs(void)
{
    double scale = 20e3, a = 1.6e-3 * scale; /* 20 px/mm, R = 1.6 mm */
    const double turns_deg[] = {0, 60, 135, -170};
    char path[4200];
    for (int k = 0; k < 4; k++) {
        tube t = {0, 0, 0, turns_deg[k] * PI / 180 / (40e-3 * scale), 0, 40e-3 * scale, a};
        int w, h;
        const char *name = k == 2 ? "measure_centerline_arc.png" : NULL;
        if (name)
            out_path(path, sizeof path, name);
        buffer b = tube_picture(&t, k % 2 == 0, name ? path : NULL, &w, &h);
        bc_exp_measure_centerline_result *r = measure_tube(&b, scale, BC_MEASURE_LEFT, false);
        check_tube(r, &t, scale);
        if (r && k == 2) {
            out_path(path, sizeof path, "measure_centerline.png");
            FILE *f = fopen(path, "wb");
            CHECK(f && bc_exp_measure_centerline_overlay(r, f) == BC_OK);
            if (f)
                fclose(f);
            /* the curvature along s, a constant: each value (a line of theta over +-a) within
             * 10%, their mean within 1%, away from the ends */
            double kt = t.k0 * scale, sum = 0;
            int m = 0;
            for (int i = r->points / 10; i < r->points - r->points / 10; i++, m++) {
                sum += r->kappa[i];
                CHECK_ABS(r->kappa[i], kt, 0.10 * fabs(kt));
            }
            CHECK_REL(sum / m, kt, 0.01);
        }
        bc_exp_measure_centerline_destroy(r);
        free(b.d);
    }
}

/* A clothoid hanging from the top (kappa = c s): its curvature grows along it, and the
 * depth below the clamp and the end-to-end distance are the drawn ones. */
static void test_centerline_clothoid_hanging(void)
{
    double scale = 20e3, a = 1.6e-3 * scale, L = 50e-3 * scale;
    tube t = {0, 0, -PI / 2, 0, (150 * PI / 180) * 2 / (L * L), L, a};
    int w, h;
    char path[4200];
    out_path(path, sizeof path, "measure_centerline_hanging.png");
    buffer b = tube_picture(&t, true, path, &w, &h);
    bc_exp_measure_centerline_result *r = measure_tube(&b, scale, BC_MEASURE_TOP, true);
    check_tube(r, &t, scale);
    if (r) {
        double x, y, th;
        tube_point(&t, t.L, &x, &y, &th);
        out_path(path, sizeof path, "measure_centerline_hanging_overlay.png");
        FILE *f = fopen(path, "wb");
        CHECK(f && bc_exp_measure_centerline_overlay(r, f) == BC_OK);
        if (f)
            fclose(f);
        char half[4200];
        out_path(half, sizeof half, "measure_centerline_half.png");
        half_size(path, half);
        CHECK_REL(r->hang_depth, (y - t.y0) / scale, 0.01);
        CHECK_REL(r->end_to_end, hypot(x - t.x0, y - t.y0) / scale, 0.01);
        /* kappa(s) = c s in the middle */
        int i = r->points / 2;
        CHECK_REL(r->kappa[i], t.k1 * (r->s[i] * scale) * scale, 0.05);
        char *json = bc_exp_measure_centerline_json(r);
        CHECK(json && strstr(json, "\"hang_depth\"") && strstr(json, "\"tip_angle\""));
        bc_io_free(json);
    }
    bc_exp_measure_centerline_destroy(r);
    free(b.d);
}

/* The clamp on the right: the same tube mirrored measures the same (tip angle negated). */
static void test_centerline_clamp_right(void)
{
    double scale = 20e3, a = 1.6e-3 * scale;
    tube t = {0, 0, PI, (90 * PI / 180) / (35e-3 * scale), 0, 35e-3 * scale, a};
    int w, h;
    buffer b = tube_picture(&t, false, NULL, &w, &h);
    bc_exp_measure_centerline_result *r = measure_tube(&b, scale, BC_MEASURE_RIGHT, false);
    check_tube(r, &t, scale);
    /* clamped on the wrong side, the tip is taken for the clamp: the angle at the start is
     * then not the clamp's */
    bc_exp_measure_centerline_result *l = measure_tube(&b, scale, BC_MEASURE_LEFT, false);
    if (l)
        CHECK(fabs(remainder(l->theta[0] - t.th0, 2 * PI)) > 0.5);
    bc_exp_measure_centerline_destroy(r);
    bc_exp_measure_centerline_destroy(l);
    free(b.d);
}

/* A rod's shape from the library: a free rod of 60 mm, clamped level, with a natural
 * curvature of 40 1/m, sagging under its weight (bc_exp_rod_run, planar, gravity): its
 * curvature varies along it. Drawn through its 401 nodes at 20 px/mm. */
typedef struct polyline_tube {
    const double *x, *y;
    int n;
    double a;
} polyline_tube;

static void draw_polyline_tube(cairo_t *cr, const void *ctx)
{
    const polyline_tube *t = ctx;
    for (int i = 0; i < t->n; i++)
        (i ? cairo_line_to : cairo_move_to)(cr, t->x[i], t->y[i]);
    cairo_set_line_width(cr, 2 * t->a);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
    cairo_arc(cr, t->x[t->n - 1], t->y[t->n - 1], t->a, 0, 2 * PI);
    cairo_fill(cr);
}

static void test_centerline_rod_shape(void)
{
    bc_exp_rod_def d;
    bc_exp_rod_def_init(&d);
    d.scenario = BC_SCENARIO_FREE;
    d.planar = true;
    d.gravity = true;
    d.length = 0.06;
    d.segments = 400;
    d.shapes = 1;
    d.curvature_points = 2;
    d.curvature_from = 0;
    d.curvature_to = 40;
    bc_exp_rod_result *rod = NULL;
    CHECK_OK(bc_exp_rod_run(&d, NULL, &rod));
    if (!rod)
        return;
    int n = rod->run.shape_points;
    const double *xyz = rod->run.shape_xyz + (size_t)(rod->run.shapes - 1) * n * 3;
    double scale = 20e3, a = 1.6e-3 * scale, xmin = 0, xmax = 0, ymin = 0, ymax = 0, L = 0;
    for (int i = 0; i < n; i++) {
        xmin = fmin(xmin, xyz[3 * i]), xmax = fmax(xmax, xyz[3 * i]);
        ymin = fmin(ymin, xyz[3 * i + 1]), ymax = fmax(ymax, xyz[3 * i + 1]);
        if (i)
            L += hypot(xyz[3 * i] - xyz[3 * i - 3], xyz[3 * i + 1] - xyz[3 * i - 2]);
    }
    double margin = 3 * a;
    picture p = {(int)((xmax - xmin) * scale + 2 * margin),
                 (int)((ymax - ymin) * scale + 2 * margin), NULL};
    double *px = malloc(sizeof(double) * n), *py = malloc(sizeof(double) * n);
    for (int i = 0; i < n; i++) {
        px[i] = margin + (xyz[3 * i] - xmin) * scale;
        py[i] = margin + (ymax - xyz[3 * i + 1]) * scale;
    }
    /* the end tangents, to second order from the last two segments */
    double t0a = atan2(xyz[4] - xyz[1], xyz[3] - xyz[0]);
    double t0b = atan2(xyz[7] - xyz[4], xyz[6] - xyz[3]);
    const double *e = xyz + 3 * (n - 1);
    double t1a = atan2(e[1] - e[-2], e[0] - e[-3]), t1b = atan2(e[-2] - e[-5], e[-3] - e[-6]);
    double th0 = t0a - 0.5 * remainder(t0b - t0a, 2 * PI);
    double th1 = t1a + 0.5 * remainder(t1a - t1b, 2 * PI);
    double turn = th1 - th0;
    p.v = malloc(sizeof(double) * (size_t)p.w * p.h);
    polyline_tube pt = {px, py, n, a};
    coverage(&p, draw_polyline_tube, &pt);
    blur(&p, 1.5);
    develop(&p, true, 0.3, 0.05);
    buffer b = encode(&p, NULL);
    bc_exp_measure_centerline_result *r = measure_tube(&b, scale, BC_MEASURE_LEFT, false);
    if (r) {
        fprintf(stderr,
                "  rod: L %.5g mm (true %.5g), mean kappa %.5g 1/m (true %.5g), tip "
                "angle %.3f deg (true %.3f)\n",
                r->length * 1e3, L * 1e3, r->mean_curvature, turn / L, r->tip_angle * 180 / PI,
                turn * 180 / PI);
        CHECK_REL(r->length, L, 0.01);
        CHECK_REL(r->mean_curvature, turn / L, 0.01);
        CHECK_ABS(r->tip_angle * 180 / PI, turn * 180 / PI, 1.0);
        CHECK_ABS(remainder(r->theta[0] - th0, 2 * PI) * 180 / PI, 0, 1.0);
    }
    bc_exp_measure_centerline_destroy(r);
    free(b.d);
    free(p.v);
    free(px);
    free(py);
    bc_exp_rod_destroy(rod);
}

/* ---- (d) bad input ------------------------------------------------------------------------ */

static void test_scale_parse(void)
{
    double v = 0;
    CHECK_OK(bc_measure_scale_parse("200px/mm", &v));
    CHECK_REL(v, 200e3, 1e-15);
    CHECK_OK(bc_measure_scale_parse("2e5px/m", &v));
    CHECK_REL(v, 2e5, 1e-15);
    CHECK_OK(bc_measure_scale_parse("5um/px", &v));
    CHECK_REL(v, 2e5, 1e-12);
    CHECK_OK(bc_measure_scale_parse("0.05 mm / px", &v));
    CHECK_REL(v, 2e4, 1e-12);
    CHECK_OK(bc_measure_scale_parse("5\u00b5m/px", &v));
    CHECK_REL(v, 2e5, 1e-12);
    const char *bad[] = {"",       "200", "px/mm",   "200px",          "200px/furlong", "-3px/mm",
                         "0px/mm", "5um", "5um/pix", "200px/mm extra", "1e20px/mm",     "nanpx/mm"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        v = 7;
        CHECK_STATUS(bc_measure_scale_parse(bad[i], &v), BC_ERR_INVALID);
        CHECK(v == 7);
        CHECK_MESSAGE("scale");
    }
    CHECK_STATUS(bc_measure_scale_parse("200px/furlong", &v), BC_ERR_INVALID);
    CHECK_MESSAGE("unknown length unit");
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

static void draw_disc(cairo_t *cr, const void *ctx)
{
    const double *c = ctx;
    cairo_arc(cr, c[0], c[1], c[2], 0, 2 * PI);
    cairo_fill(cr);
}

static void test_bad_pictures(void)
{
    char path[4200];
    bc_exp_measure_section_def d;
    bc_exp_measure_section_result *r = (void *)&d;
    bc_exp_measure_section_def_init(&d);
    d.scale = 200e3;
    /* a text file */
    out_path(path, sizeof path, "measure_not_an_image.png");
    write_file(path, "psi_deg,h_um\n0,150\n");
    d.image.path = path;
    CHECK_STATUS(bc_exp_measure_section_run(&d, NULL, &r), BC_ERR_PARSE);
    CHECK(r == NULL);
    CHECK_MESSAGE("not an image");
    /* an empty file, and empty bytes */
    out_path(path, sizeof path, "measure_empty.png");
    write_file(path, "");
    CHECK_STATUS(bc_exp_measure_section_run(&d, NULL, &r), BC_ERR_PARSE);
    CHECK_MESSAGE("empty");
    d.image.path = NULL;
    d.image.data = (const unsigned char *)"x";
    d.image.size = 0;
    CHECK_STATUS(bc_exp_measure_section_run(&d, NULL, &r), BC_ERR_PARSE);
    CHECK_MESSAGE("empty");
    /* no file */
    d.image.data = NULL;
    d.image.path = "/nonexistent/section.png";
    CHECK_STATUS(bc_exp_measure_section_run(&d, NULL, &r), BC_ERR_IO);
    CHECK_MESSAGE("cannot read");
    /* a blank picture */
    picture p = {300, 200, NULL};
    p.v = calloc((size_t)p.w * p.h, sizeof(double));
    develop(&p, true, 0.3, 0.01);
    buffer b = encode(&p, NULL);
    d.image.path = NULL;
    d.image.data = b.d;
    d.image.size = b.n;
    CHECK_STATUS(bc_exp_measure_section_run(&d, NULL, &r), BC_ERR_NO_CONVERGENCE);
    CHECK_MESSAGE("no section found");
    bc_exp_measure_centerline_def cd;
    bc_exp_measure_centerline_def_init(&cd);
    cd.scale = 20e3;
    cd.image = d.image;
    bc_exp_measure_centerline_result *cr = NULL;
    CHECK_STATUS(bc_exp_measure_centerline_run(&cd, NULL, &cr), BC_ERR_NO_CONVERGENCE);
    CHECK_MESSAGE("no actuator found");
    free(b.d);
    /* a disc without a void: no wall to measure; and as an actuator, too short */
    double disc[3] = {150.3, 100.2, 60};
    coverage(&p, draw_disc, disc);
    blur(&p, 2);
    develop(&p, false, 0.3, 0.05);
    b = encode(&p, NULL);
    d.image.data = cd.image.data = b.d;
    d.image.size = cd.image.size = b.n;
    CHECK_STATUS(bc_exp_measure_section_run(&d, NULL, &r), BC_ERR_NO_CONVERGENCE);
    CHECK_MESSAGE("no void found");
    CHECK_STATUS(bc_exp_measure_centerline_run(&cd, NULL, &cr), BC_ERR_NO_CONVERGENCE);
    CHECK_MESSAGE("no actuator found");
    CHECK(cr == NULL);
    /* no scale, and options out of range */
    d.scale = NAN;
    CHECK_STATUS(bc_exp_measure_section_run(&d, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("scale: not given");
    d.scale = 200e3;
    d.profile_points = 2;
    CHECK_STATUS(bc_exp_measure_section_run(&d, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("profile points = 2");
    cd.scale = NAN;
    CHECK_STATUS(bc_exp_measure_centerline_run(&cd, NULL, &cr), BC_ERR_INVALID);
    CHECK_MESSAGE("scale: not given");
    cd.scale = 20e3;
    cd.clamp = 9;
    CHECK_STATUS(bc_exp_measure_centerline_run(&cd, NULL, &cr), BC_ERR_INVALID);
    CHECK_MESSAGE("clamp = 9");
    free(b.d);
    free(p.v);
    CHECK(bc_measure_side_find("bottom") == BC_MEASURE_BOTTOM && bc_measure_side_find("up") < 0);
    CHECK(bc_measure_top_find("thinnest") == BC_MEASURE_TOP_THINNEST);
}

int main(void)
{
    RUN(test_scale_parse);
    RUN(test_bad_pictures);
    RUN(test_section_dark_and_light);
    RUN(test_section_top_up_and_file);
    RUN(test_section_to_bend);
    RUN(test_centerline_arcs);
    RUN(test_centerline_clothoid_hanging);
    RUN(test_centerline_clamp_right);
    RUN(test_centerline_rod_shape);
    return test_summary();
}
