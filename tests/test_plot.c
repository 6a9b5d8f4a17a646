/* Plots and pictures: the tick algorithm, the three output formats (magic bytes, PNG size
 * from the IHDR chunk), byte-for-byte determinism, every error path, and the picture of a
 * cross-section. The pictures are written to $BC_VALIDATION_DIR (plot_*.png|svg|pdf,
 * section_*.png|svg) to be looked at. */
#include "bubblecast/plot.h"
#include "io/plot_internal.h"
#include "test.h"

#include <cairo.h>
#include <stdint.h>
#include <stdlib.h>

#define PI_TEST 3.14159265358979323846
#define MINUS   "\xe2\x88\x92" /* U+2212 */
#define TIMES   "\xc3\x97"     /* U+00D7 */

static void out_path(char *buf, size_t size, const char *name)
{
    const char *dir = getenv("BC_VALIDATION_DIR");
    snprintf(buf, size, "%s/%s", dir ? dir : ".", name);
}

/* Whole file in a malloc'd buffer (NULL if unreadable); *size gets its length. */
static unsigned char *slurp(const char *path, size_t *size)
{
    *size = 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 1 << 16, n = 0;
    unsigned char *buf = malloc(cap);
    size_t got;
    while (buf && (got = fread(buf + n, 1, cap - n, f)) > 0) {
        n += got;
        if (n == cap) {
            unsigned char *b = realloc(buf, cap * 2);
            if (!b) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = b;
            cap *= 2;
        }
    }
    fclose(f);
    *size = n;
    return buf;
}

static uint32_t be32(const unsigned char *p)
{
    return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | p[3];
}

/* The file exists, is not empty and starts as its format must; a PNG has w x h pixels. */
static void check_file(const char *path, int w, int h)
{
    size_t n;
    unsigned char *b = slurp(path, &n);
    CHECK(b != NULL);
    if (!b) {
        T_FAIL("cannot read %s", path);
        return;
    }
    CHECK(n > 100);
    const char *ext = strrchr(path, '.');
    if (!strcmp(ext, ".png")) {
        CHECK(n > 24 && memcmp(b, "\x89PNG\r\n\x1a\n", 8) == 0);
        CHECK(memcmp(b + 12, "IHDR", 4) == 0);
        CHECK(be32(b + 16) == (uint32_t)w);
        CHECK(be32(b + 20) == (uint32_t)h);
    } else if (!strcmp(ext, ".svg")) {
        CHECK(memcmp(b, "<?xml", 5) == 0 || memcmp(b, "<svg", 4) == 0);
        CHECK(strstr((const char *)b, "</svg>") != NULL);
    } else if (!strcmp(ext, ".pdf")) {
        CHECK(memcmp(b, "%PDF", 4) == 0);
    }
    free(b);
}

static int same_bytes(const char *a, const char *b)
{
    size_t na, nb;
    unsigned char *ba = slurp(a, &na), *bb = slurp(b, &nb);
    int same = ba && bb && na == nb && memcmp(ba, bb, na) == 0;
    free(ba);
    free(bb);
    return same;
}

/* ---- Ticks --------------------------------------------------------------------------- */

static void test_nice_ticks(void)
{
    double t[BC_PLOT_MAX_TICKS], step = 0;
    int n = bc_plot_nice_ticks(0, 0.37, 6, t, BC_PLOT_MAX_TICKS, &step);
    CHECK(n == 4);
    CHECK(step == 0.1);
    /* The double nearest each decimal, not k * 0.1 (3 * 0.1 = 0.30000000000000004). */
    double want1[] = {0, 0.1, 0.2, 0.3};
    for (int i = 0; i < 4 && i < n; i++)
        CHECK(t[i] == want1[i]);

    n = bc_plot_nice_ticks(2.385, 7.1, 6, t, BC_PLOT_MAX_TICKS, &step);
    CHECK(n == 5);
    CHECK(step == 1);
    for (int i = 0; i < 5 && i < n; i++)
        CHECK(t[i] == 3 + i);

    /* A step of 2 and 5: the smallest that keeps the count within the bound. */
    n = bc_plot_nice_ticks(-2.385, 13.7, 6, t, BC_PLOT_MAX_TICKS, &step);
    CHECK(step == 5 && n == 3 && t[0] == 0 && t[2] == 10);
    n = bc_plot_nice_ticks(-2.385, 7.1, 6, t, BC_PLOT_MAX_TICKS, &step);
    CHECK(step == 2 && n == 5 && t[0] == -2 && t[4] == 6);
    /* Ends count when within rounding of the range. */
    n = bc_plot_nice_ticks(0.1 + 0.2, 0.7, 6, t, BC_PLOT_MAX_TICKS, &step);
    CHECK(n == 5 && t[0] == 0.3 && t[4] == 0.7);
    /* Tiny and huge spans. */
    n = bc_plot_nice_ticks(2.385e-9, 7.1e-9, 6, t, BC_PLOT_MAX_TICKS, &step);
    CHECK(n == 5 && t[0] == 3e-9 && t[4] == 7e-9);
    n = bc_plot_nice_ticks(2.385e12, 7.1e12, 6, t, BC_PLOT_MAX_TICKS, &step);
    CHECK(n == 5 && t[0] == 3e12);
    /* Invalid input gives no ticks. */
    CHECK(bc_plot_nice_ticks(1, 1, 6, t, BC_PLOT_MAX_TICKS, &step) == 0);
    CHECK(bc_plot_nice_ticks(NAN, 1, 6, t, BC_PLOT_MAX_TICKS, &step) == 0);
    CHECK(bc_plot_nice_ticks(0, 1, 1, t, BC_PLOT_MAX_TICKS, &step) == 0);
    CHECK(bc_plot_nice_ticks(0, 1, 6, t, 2, &step) == 2);

    CHECK(bc_plot_nice_floor(1.2e-3) == 1e-3);
    CHECK(bc_plot_nice_floor(0.37) == 0.2);
    CHECK(bc_plot_nice_floor(7.1) == 5);
    CHECK(bc_plot_nice_floor(1000) == 1000);
    CHECK(isnan(bc_plot_nice_floor(-1)));
}

static void test_tick_labels(void)
{
    char b[BC_PLOT_LABEL_SIZE];
    bc_plot_tick_label(3 * 0.1, 0.1, 0.3, b, sizeof b);
    CHECK(strcmp(b, "0.3") == 0);
    bc_plot_tick_label(7, 1, 7, b, sizeof b);
    CHECK(strcmp(b, "7") == 0);
    bc_plot_tick_label(1500, 500, 2000, b, sizeof b);
    CHECK(strcmp(b, "1500") == 0);
    bc_plot_tick_label(-1e-17, 0.1, 0.3, b, sizeof b);
    CHECK(strcmp(b, "0.0") == 0);
    bc_plot_tick_label(-1e-17, 1, 3, b, sizeof b);
    CHECK(strcmp(b, "0") == 0);
    bc_plot_tick_label(-0.5, 0.5, 2, b, sizeof b);
    CHECK(strcmp(b, MINUS "0.5") == 0);
    bc_plot_tick_label(2.5e6, 5e5, 3e6, b, sizeof b);
    CHECK(strcmp(b, "2.5" TIMES "10^{6}") == 0);
    bc_plot_tick_label(4e-5, 2e-5, 8e-5, b, sizeof b);
    CHECK(strcmp(b, "4" TIMES "10^{" MINUS "5}") == 0);
    bc_plot_tick_label(0.025, 0.005, 0.03, b, sizeof b);
    CHECK(strcmp(b, "0.025") == 0);
}

static void test_log_ticks(void)
{
    bc_plot_ticks t;
    bc_plot_axis_ticks(1e-3, 10, 1, 9, &t);
    CHECK(t.n_major == 5);
    CHECK(t.major[0] == 1e-3 && t.major[4] == 10);
    CHECK(strcmp(t.label[0], "10^{" MINUS "3}") == 0);
    CHECK(strcmp(t.label[3], "10^{0}") == 0);
    CHECK(t.n_minor == 4 * 8);
    CHECK(t.minor[0] == 2e-3);

    /* Twenty decades on a short axis: every fifth labelled, the others minor. */
    bc_plot_axis_ticks(1e-10, 1e10, 1, 6, &t);
    CHECK(t.n_major == 5);
    CHECK(t.major[1] == 1e-5 && t.major[2] == 1);
    CHECK(t.n_minor == 16);

    /* Less than two decades: the m 10^k ticks are labelled in plain numbers. */
    bc_plot_axis_ticks(15, 95, 1, 9, &t);
    CHECK(t.n_major == 8);
    CHECK(t.major[0] == 20 && strcmp(t.label[0], "20") == 0);
    bc_plot_axis_ticks(0.015, 0.095, 1, 3, &t);
    CHECK(t.n_major == 2 && t.major[0] == 0.02 && t.major[1] == 0.05);
    CHECK(strcmp(t.label[0], "0.02") == 0);
    /* No two of them in range: linear ticks. */
    bc_plot_axis_ticks(21, 29, 1, 6, &t);
    CHECK(t.n_major >= 2 && t.major[0] == 22);

    bc_plot_axis_ticks(0, 0.37, 0, 6, &t);
    CHECK(t.n_major == 4 && t.n_minor == 0);
    CHECK(strcmp(t.label[3], "0.3") == 0);
    CHECK(t.multiplier[0] == '\0');
    /* Large or small magnitudes: mantissas, and the power of ten once for the axis. */
    bc_plot_axis_ticks(-3.1e6, 7.1e6, 0, 6, &t);
    CHECK(t.n_major == 5 && t.major[0] == -2e6);
    CHECK(strcmp(t.label[0], MINUS "2") == 0);
    CHECK(strcmp(t.multiplier, TIMES "10^{6}") == 0);
    bc_plot_axis_ticks(-2.385e-5, 2.385e-5, 0, 6, &t);
    CHECK(t.n_major == 5 && strcmp(t.label[3], "1") == 0);
    CHECK(strcmp(t.multiplier, TIMES "10^{" MINUS "5}") == 0);
}

/* ---- Plots --------------------------------------------------------------------------- */

#define NPTS 60

static bc_plot *linear_plot(void)
{
    bc_plot_def d = bc_plot_def_default();
    d.title = "Bending of a bubble-cast actuator";
    d.xlabel = "pressure p [kPa]";
    d.ylabel = "curvature \xce\xba [m^{" MINUS "1}]";
    bc_plot *p = NULL;
    CHECK_OK(bc_plot_create(&d, &p));
    if (!p)
        return NULL;
    double x[NPTS], y[4][NPTS];
    for (int i = 0; i < NPTS; i++) {
        x[i] = 40.0 * i / (NPTS - 1);
        y[0][i] = 0.9 * x[i] + 2.385 * sin(x[i] / 6);
        y[1][i] = 0.6 * x[i] + 0.004 * x[i] * x[i];
        y[2][i] = 12 * (1 - exp(-x[i] / 9.1));
        y[3][i] = 0.35 * x[i] + 3;
    }
    /* A gap: the line breaks at NaN. */
    y[1][25] = NAN;
    double xm[8], ym[8];
    for (int i = 0; i < 8; i++) {
        xm[i] = 2.5 + 5 * i;
        ym[i] = 0.9 * xm[i] + 2.385 * sin(xm[i] / 6) + (i % 2 ? 1.1 : -0.8);
    }
    CHECK_OK(bc_plot_add(p, x, y[0], NPTS, "energy model", BC_PLOT_LINE));
    CHECK_OK(bc_plot_add(p, x, y[1], NPTS, "scaling law", BC_PLOT_DASHED));
    CHECK_OK(bc_plot_add(p, xm, ym, 8, "measured (Jones et al. 2021)", BC_PLOT_MARKERS));
    CHECK_OK(bc_plot_add(p, x, y[2], NPTS, "FEM, h_{f} = 85 \xc2\xb5m", BC_PLOT_LINE_MARKERS));
    CHECK_OK(bc_plot_add(p, x, y[3], NPTS, NULL, BC_PLOT_LINE));
    return p;
}

static void test_plot_linear(void)
{
    char path[1024];
    bc_plot *p = linear_plot();
    if (!p)
        return;
    const char *names[] = {"plot_linear.png", "plot_linear.svg", "plot_linear.pdf"};
    for (int i = 0; i < 3; i++) {
        out_path(path, sizeof path, names[i]);
        remove(path);
        CHECK_OK(bc_plot_save(p, path));
        check_file(path, 640, 440);
    }
    bc_plot_destroy(p);
}

static void test_plot_loglog(void)
{
    char path[1024];
    bc_plot_def d = bc_plot_def_default();
    d.width = 560;
    d.height = 420;
    d.xlog = d.ylog = 1;
    d.title = "Deposited film, Eq. 1";
    d.xlabel = "capillary number Ca";
    d.ylabel = "h_{i} / R";
    bc_plot *p = NULL;
    CHECK_OK(bc_plot_create(&d, &p));
    if (!p)
        return;
    double ca[80], h[80], h2[80], cm[9], hm[9];
    for (int i = 0; i < 80; i++) {
        ca[i] = pow(10, -3 + 4.0 * i / 79);
        double c23 = pow(ca[i], 2.0 / 3);
        h[i] = 1.34 * c23 / (1 + 1.34 * 2.65 * c23);
        h2[i] = 1.34 * c23;
    }
    /* Non-positive values are skipped on log axes: the line breaks. */
    h2[40] = 0;
    h2[41] = -1;
    for (int i = 0; i < 9; i++) {
        cm[i] = pow(10, -2.7 + 0.45 * i);
        double c23 = pow(cm[i], 2.0 / 3);
        hm[i] = 1.34 * c23 / (1 + 1.34 * 2.65 * c23) * (1 + 0.08 * ((i % 3) - 1));
    }
    CHECK_OK(bc_plot_add(p, ca, h, 80, "Aussillous & Qu\xc3\xa9r\xc3\xa9 (\xce\xb2 = 2.65)",
                         BC_PLOT_LINE));
    CHECK_OK(bc_plot_add(p, ca, h2, 80, "Bretherton, 1.34 Ca^{2/3}", BC_PLOT_DASHED));
    CHECK_OK(bc_plot_add(p, cm, hm, 9, "data", BC_PLOT_MARKERS));
    const char *names[] = {"plot_loglog.png", "plot_loglog.svg", "plot_loglog.pdf"};
    for (int i = 0; i < 3; i++) {
        out_path(path, sizeof path, names[i]);
        remove(path);
        CHECK_OK(bc_plot_save(p, path));
        check_file(path, 560, 420);
    }
    bc_plot_destroy(p);
}

/* Explicit ranges are honoured; data far outside them is clipped without trouble. */
static void test_plot_ranges(void)
{
    char path[1024];
    bc_plot_def d = bc_plot_def_default();
    d.width = 480;
    d.height = 360;
    d.xmin = -1;
    d.xmax = 1;
    d.ymin = 0.01;
    d.ymax = 100;
    d.ylog = 1;
    d.ylabel = "y";
    bc_plot *p = NULL;
    CHECK_OK(bc_plot_create(&d, &p));
    if (!p)
        return;
    double x[5] = {-1e300, -0.5, 0, 0.5, 1e300}, y[5] = {1e-300, 0.1, 1e300, 10, 5};
    CHECK_OK(bc_plot_add(p, x, y, 5, "far off", BC_PLOT_LINE_MARKERS));
    out_path(path, sizeof path, "plot_ranges.png");
    CHECK_OK(bc_plot_save(p, path));
    check_file(path, 480, 360);
    bc_plot_destroy(p);
}

static void test_plot_empty(void)
{
    char path[1024];
    bc_plot_def d = bc_plot_def_default();
    d.xlog = 1;
    d.title = "nothing to plot";
    bc_plot *p = NULL;
    CHECK_OK(bc_plot_create(&d, &p));
    if (!p)
        return;
    out_path(path, sizeof path, "plot_empty.png");
    CHECK_OK(bc_plot_save(p, path)); /* no curve at all */
    double x[3] = {-1, 0, NAN}, y[3] = {1, 2, 3};
    CHECK_OK(bc_plot_add(p, x, y, 3, "unplottable", BC_PLOT_LINE));
    CHECK_OK(bc_plot_save(p, path));
    check_file(path, 640, 440);
    out_path(path, sizeof path, "plot_empty.svg");
    CHECK_OK(bc_plot_save(p, path));
    check_file(path, 640, 440);
    bc_plot_destroy(p);

    /* A single point, and a constant curve: the range is widened around it. */
    d = bc_plot_def_default();
    CHECK_OK(bc_plot_create(&d, &p));
    if (!p)
        return;
    double one = 2.385, c[2] = {3, 3}, cx[2] = {1, 2};
    CHECK_OK(bc_plot_add(p, &one, &one, 1, "one point", BC_PLOT_MARKERS));
    CHECK_OK(bc_plot_add(p, cx, c, 2, "constant", BC_PLOT_LINE));
    out_path(path, sizeof path, "plot_single.png");
    CHECK_OK(bc_plot_save(p, path));
    check_file(path, 640, 440);
    bc_plot_destroy(p);
}

static void test_plot_deterministic(void)
{
    char a[1024], b[1024];
    bc_plot *p = linear_plot();
    if (!p)
        return;
    const char *ext[] = {"svg", "png"};
    for (int i = 0; i < 2; i++) {
        char na[64], nb[64];
        snprintf(na, sizeof na, "plot_repeat_a.%s", ext[i]);
        snprintf(nb, sizeof nb, "plot_repeat_b.%s", ext[i]);
        out_path(a, sizeof a, na);
        out_path(b, sizeof b, nb);
        CHECK_OK(bc_plot_save(p, a));
        CHECK_OK(bc_plot_save(p, b));
        if (!same_bytes(a, b))
            T_FAIL("%s and %s differ", a, b);
    }
    bc_plot_destroy(p);
}

static void test_plot_errors(void)
{
    bc_plot_def d = bc_plot_def_default();
    bc_plot *p = NULL;
    d.width = NAN;
    CHECK_STATUS(bc_plot_create(&d, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("plot.width = nan pt");
    CHECK(p == NULL);
    d = bc_plot_def_default();
    d.height = -440;
    CHECK_STATUS(bc_plot_create(&d, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("plot.height = -440 pt");
    d = bc_plot_def_default();
    d.xmin = 3;
    d.xmax = 2.385;
    CHECK_STATUS(bc_plot_create(&d, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("plot.xmin = 3, plot.xmax = 2.385: must have plot.xmin < plot.xmax");
    d = bc_plot_def_default();
    d.ylog = 1;
    d.ymin = 0;
    CHECK_STATUS(bc_plot_create(&d, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("plot.ymin = 0: must be > 0 on a logarithmic axis");
    d = bc_plot_def_default();
    d.xmax = INFINITY;
    CHECK_STATUS(bc_plot_create(&d, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("plot.xmax = inf");
    CHECK_STATUS(bc_plot_create(NULL, &p), BC_ERR_INVALID);
    CHECK_STATUS(bc_plot_create(&d, NULL), BC_ERR_INVALID);

    d = bc_plot_def_default();
    CHECK_OK(bc_plot_create(&d, &p));
    if (!p)
        return;
    double x[2] = {1, 2}, y[2] = {3, 4};
    CHECK_STATUS(bc_plot_add(p, x, y, 0, "a", BC_PLOT_LINE), BC_ERR_INVALID);
    CHECK_MESSAGE("n = 0 points: must be >= 1");
    CHECK_STATUS(bc_plot_add(p, NULL, y, 2, "a", BC_PLOT_LINE), BC_ERR_INVALID);
    CHECK_MESSAGE("x and y must not be NULL");
    CHECK_STATUS(bc_plot_add(p, x, NULL, 2, "a", BC_PLOT_LINE), BC_ERR_INVALID);
    CHECK_STATUS(bc_plot_add(p, x, y, 2, "a", (bc_plot_style)7), BC_ERR_INVALID);
    CHECK_MESSAGE("style = 7");
    CHECK_STATUS(bc_plot_add(NULL, x, y, 2, "a", BC_PLOT_LINE), BC_ERR_INVALID);
    CHECK_OK(bc_plot_add(p, x, y, 2, "a", BC_PLOT_LINE));

    char path[1024];
    out_path(path, sizeof path, "plot_bad.jpg");
    CHECK_STATUS(bc_plot_save(p, path), BC_ERR_INVALID);
    CHECK_MESSAGE(path);
    CHECK_MESSAGE("unknown extension '.jpg'");
    CHECK_STATUS(bc_plot_save(p, "no_extension"), BC_ERR_INVALID);
    CHECK_MESSAGE("'no_extension'");
    CHECK_STATUS(bc_plot_save(p, "dir.png/file"), BC_ERR_INVALID);
    CHECK_STATUS(bc_plot_save(p, ""), BC_ERR_INVALID);
    CHECK_STATUS(bc_plot_save(p, NULL), BC_ERR_INVALID);
    CHECK_STATUS(bc_plot_save(NULL, path), BC_ERR_INVALID);
    const char *bad[] = {"/nonexistent/x.png", "/nonexistent/x.svg", "/nonexistent/x.PDF"};
    for (int i = 0; i < 3; i++) {
        CHECK_STATUS(bc_plot_save(p, bad[i]), BC_ERR_IO);
        CHECK_MESSAGE(bad[i]);
        CHECK_MESSAGE("cannot open for writing");
    }
    bc_plot_destroy(p);
    bc_plot_destroy(NULL);
}

/* Everything allocated is released; the strings of def are copies. */
static void test_plot_memory(void)
{
    size_t before = bc_bytes_in_use();
    char title[16] = "copied";
    bc_plot_def d = bc_plot_def_default();
    d.title = title;
    bc_plot *p = NULL;
    CHECK_OK(bc_plot_create(&d, &p));
    if (!p)
        return;
    title[0] = 'X';
    double x[3] = {1, 2, 3};
    for (int i = 0; i < 20; i++)
        CHECK_OK(bc_plot_add(p, x, x, 3, i % 2 ? "odd" : NULL, (bc_plot_style)(i % 4)));
    char path[1024];
    out_path(path, sizeof path, "plot_many.png");
    CHECK_OK(bc_plot_save(p, path));
    CHECK(bc_bytes_in_use() > before);
    bc_plot_destroy(p);
    CHECK(bc_bytes_in_use() == before);
}

/* ---- The cross-section picture ------------------------------------------------------ */

/* A cast built by hand: a film h_f (1 + psi^2/16) on the upper wall and a meniscus that
 * leaves the bottom flat and meets the film tangentially at psi*, its tangent angle
 * growing as t^3 along it. The profile h(psi) follows from rays through the axis. */
static bc_cast_result *hand_cast(double radius, double h_f, double psi_c)
{
    bc_cast_result *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    c->radius = radius;
    c->h_f = h_f;
    c->h_i = 2 * h_f;
    double r_w = radius - h_f * (1 + psi_c * psi_c / 16);
    double px = r_w * sin(psi_c), py = r_w * cos(psi_c), theta_c = PI_TEST - psi_c;
    bc_bath *b = &c->bath;
    b->n = 257;
    b->contact_psi = psi_c;
    b->wall_radius = r_w;
    double X[257], Y[257];
    X[0] = Y[0] = 0;
    for (int i = 1; i < b->n; i++) {
        double t = (i - 0.5) / (b->n - 1), dt = 1.0 / (b->n - 1), th = theta_c * t * t * t;
        X[i] = X[i - 1] + cos(th) * dt;
        Y[i] = Y[i - 1] + sin(th) * dt;
    }
    double scale = px / X[b->n - 1], y0 = py - scale * Y[b->n - 1];
    for (int i = 0; i < b->n; i++) {
        double t = (double)i / (b->n - 1);
        b->x[i] = scale * X[i];
        b->y[i] = y0 + scale * Y[i];
        b->theta[i] = theta_c * t * t * t;
    }
    b->y_bottom = y0;
    c->n = 181;
    for (int k = 0; k < c->n; k++) {
        double psi = PI_TEST * k / (c->n - 1);
        c->psi[k] = psi;
        if (psi <= psi_c) {
            c->h[k] = h_f * (1 + psi * psi / 16);
            continue;
        }
        c->h[k] = radius + y0; /* at the bottom, psi = pi */
        for (int i = 0; i + 1 < b->n; i++) {
            double a0 = atan2(b->x[i], b->y[i]), a1 = atan2(b->x[i + 1], b->y[i + 1]);
            if ((a0 - psi) * (a1 - psi) <= 0 && a0 != a1) {
                double s = (psi - a0) / (a1 - a0);
                double r0 = hypot(b->x[i], b->y[i]), r1 = hypot(b->x[i + 1], b->y[i + 1]);
                c->h[k] = radius - (r0 + s * (r1 - r0));
                break;
            }
        }
    }
    return c;
}

static void test_section_picture(void)
{
    bc_cast_result *c = hand_cast(2.4e-3, 85e-6, 2.2);
    CHECK(c != NULL);
    if (!c)
        return;
    char path[1024];
    const char *names[] = {"section_hand.png", "section_hand.svg", "section_hand.pdf"};
    for (int i = 0; i < 3; i++) {
        out_path(path, sizeof path, names[i]);
        remove(path);
        CHECK_OK(bc_plot_section(c, 480, path));
        check_file(path, 480, 480);
    }
    /* A thicker film and a shallower bath, on a smaller tube. */
    bc_cast_result *c2 = hand_cast(1.2e-3, 150e-6, 2.7);
    if (c2) {
        out_path(path, sizeof path, "section_thick.png");
        CHECK_OK(bc_plot_section(c2, 360, path));
        check_file(path, 360, 360);
        free(c2);
    }

    CHECK_STATUS(bc_plot_section(NULL, 480, path), BC_ERR_INVALID);
    CHECK_STATUS(bc_plot_section(c, NAN, path), BC_ERR_INVALID);
    CHECK_MESSAGE("section picture size = nan pt");
    CHECK_STATUS(bc_plot_section(c, 480, "/nonexistent/s.png"), BC_ERR_IO);
    CHECK_MESSAGE("/nonexistent/s.png");
    out_path(path, sizeof path, "section.gif");
    CHECK_STATUS(bc_plot_section(c, 480, path), BC_ERR_INVALID);
    CHECK_MESSAGE("unknown extension '.gif'");
    c->radius = -1;
    CHECK_STATUS(bc_plot_section(c, 480, path), BC_ERR_INVALID);
    CHECK_MESSAGE("cast.radius = -1 m");
    c->radius = 2.4e-3;
    c->bath.n = 1;
    CHECK_STATUS(bc_plot_section(c, 480, path), BC_ERR_INVALID);
    CHECK_MESSAGE("cast.bath.n = 1");
    free(c);
}

/* The default cast of the casting model, drawn: needs the whole chain of src/cast. */
static void test_section_from_cast(void)
{
    bc_cast_def d = bc_cast_def_default();
    bc_cast_result *c = calloc(1, sizeof *c);
    CHECK(c != NULL);
    if (!c)
        return;
    CHECK_OK(bc_cast_run(&d, c));
    char path[1024];
    const char *names[] = {"section_default.png", "section_default.svg"};
    for (int i = 0; i < 2; i++) {
        out_path(path, sizeof path, names[i]);
        remove(path);
        CHECK_OK(bc_plot_section(c, 480, path));
        check_file(path, 480, 480);
    }
    free(c);
}

/* A band: shaded in a quarter of its colour over the area between its bounds, under the
 * curves drawn after it; its errors. The band's pixels are counted in the PNG. */
static int band_pixels(const char *path, int *line_pixels)
{
    cairo_surface_t *img = cairo_image_surface_create_from_png(path);
    if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
        cairo_surface_destroy(img);
        return -1;
    }
    cairo_surface_flush(img);
    int w = cairo_image_surface_get_width(img), h = cairo_image_surface_get_height(img);
    int stride = cairo_image_surface_get_stride(img), count = 0;
    const unsigned char *d = cairo_image_surface_get_data(img);
    *line_pixels = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint32_t px = *(const uint32_t *)(d + (size_t)y * (size_t)stride + 4 * (size_t)x);
            int r = (px >> 16) & 255, g = (px >> 8) & 255, b = px & 255;
            /* blue #0072B2 at 0.25 over white: (191, 219, 236) */
            if (abs(r - 191) <= 2 && abs(g - 219) <= 2 && abs(b - 236) <= 2)
                count++;
            /* vermillion #D55E00, the line */
            if (abs(r - 213) <= 2 && abs(g - 94) <= 2 && b <= 2)
                (*line_pixels)++;
        }
    cairo_surface_destroy(img);
    return count;
}

static void test_plot_band(void)
{
    bc_plot_def d = bc_plot_def_default();
    d.xmin = 0, d.xmax = 10, d.ymin = 0, d.ymax = 10;
    double x[11], lo[11], hi[11], mid[11];
    for (int k = 0; k <= 10; k++)
        x[k] = k, lo[k] = 2, hi[k] = 4, mid[k] = 3;
    char path[1024], plain[1024];
    out_path(path, sizeof path, "plot_band.png");
    out_path(plain, sizeof plain, "plot_band_none.png");
    bc_plot *p = NULL;
    CHECK_OK(bc_plot_create(&d, &p));
    CHECK_OK(bc_plot_add_colored(p, x, mid, 11, "middle", BC_PLOT_LINE, 1));
    CHECK_OK(bc_plot_add_band(p, x, lo, hi, 11, "band", 0)); /* added last, drawn first */
    CHECK_OK(bc_plot_save(p, path));
    bc_plot_destroy(p);
    CHECK_OK(bc_plot_create(&d, &p));
    CHECK_OK(bc_plot_add_colored(p, x, mid, 11, "middle", BC_PLOT_LINE, 1));
    CHECK_OK(bc_plot_save(p, plain));
    int line = 0, line_plain = 0;
    int n = band_pixels(path, &line), n0 = band_pixels(plain, &line_plain);
    /* the band is a fifth of the axes' box, less the line across it; the legend's swatch */
    fprintf(stderr, "  band: %d shaded pixels (none without it), line %d pixels (%d without)\n", n,
            line, line_plain);
    CHECK(n0 == 0 && n > 15000 && n < 60000);
    CHECK(line > 0 && abs(line - line_plain) < line_plain / 20 + 10); /* the line on top */
    CHECK_STATUS(bc_plot_add_band(p, x, lo, hi, 1, "x", 0), BC_ERR_INVALID);
    CHECK_MESSAGE("n = 1 points: must be >= 2");
    CHECK_STATUS(bc_plot_add_band(p, x, NULL, hi, 3, "x", 0), BC_ERR_INVALID);
    bc_plot_destroy(p);
}

int main(void)
{
    RUN(test_nice_ticks);
    RUN(test_tick_labels);
    RUN(test_log_ticks);
    RUN(test_plot_linear);
    RUN(test_plot_loglog);
    RUN(test_plot_ranges);
    RUN(test_plot_empty);
    RUN(test_plot_deterministic);
    RUN(test_plot_errors);
    RUN(test_plot_band);
    RUN(test_plot_memory);
    RUN(test_section_picture);
    RUN(test_section_from_cast);
    return test_summary();
}
