/* Cross-section properties: polygon integrals against closed forms (the regular polygon
 * exactly, the circle in the limit at second order), the parallel-axis theorem for
 * eccentric voids, a rectangle void with its exact ray thicknesses, orientation and unit
 * invariance, the profile-to-outline construction and every error path. */
#include "bubblecast/cast.h"
#include "bubblecast/section.h"

#include "test.h"

#define MAX_POINTS 8192

static const double PI = 3.14159265358979323846;

/* Regular polygon of n vertices on the circle of radius a about (xc, yc), first vertex at
 * the top, counterclockwise. */
static void regular_polygon(double a, double xc, double yc, int n, double *x, double *y)
{
    for (int k = 0; k < n; k++) {
        double psi = 2 * PI * k / n;
        x[k] = xc - a * sin(psi);
        y[k] = yc + a * cos(psi);
    }
}

/* Closed forms of a disc R minus a void of area av, centroid height e and own second
 * moment iv (about its centroid, either axis), centred on x = 0. */
static void disc_minus_void(double r, double av, double e, double iv, bc_section *s)
{
    double as = PI * r * r - av;
    double ys = -av * e / as;
    s->solid_area = as;
    s->void_area = av;
    s->solid_centroid_y = ys;
    s->void_centroid_y = e;
    s->offset = e - ys;
    s->void_second_moment = iv + av * (e - ys) * (e - ys);
    s->second_moment = PI * r * r * r * r / 4 + PI * r * r * ys * ys - s->void_second_moment;
    s->second_moment_y = PI * r * r * r * r / 4 - iv;
    s->void_first_moment = av * (e - ys);
}

static void check_properties(const bc_section *got, const bc_section *want, double tol)
{
    CHECK_REL(got->solid_area, want->solid_area, tol);
    CHECK_REL(got->void_area, want->void_area, tol);
    CHECK_ABS(got->solid_centroid_y, want->solid_centroid_y, tol * got->radius);
    CHECK_ABS(got->void_centroid_y, want->void_centroid_y, tol * got->radius);
    CHECK_ABS(got->offset, want->offset, tol * got->radius);
    CHECK_REL(got->second_moment, want->second_moment, tol);
    CHECK_REL(got->second_moment_y, want->second_moment_y, tol);
    CHECK_REL(got->void_second_moment, want->void_second_moment, tol);
    double scale = got->void_area * got->radius;
    CHECK_ABS(got->void_first_moment, want->void_first_moment, tol * scale);
}

/* A regular n-gon of circumradius a: area (n/2) a^2 sin(2 pi/n), centroidal second moment
 * (n a^4 / 24) sin(2 pi/n) (2 + cos(2 pi/n)) about every axis. Exact to rounding. */
static void test_regular_polygon_exact(void)
{
    static double x[MAX_POINTS], y[MAX_POINTS];
    const double r = 2.385e-3, a = 1.4e-3, e = 0.35e-3;
    const int sizes[] = {3, 4, 7, 64, 1000};
    for (int i = 0; i < 5; i++) {
        int n = sizes[i];
        regular_polygon(a, 0, e, n, x, y);
        double th = 2 * PI / n;
        double av = 0.5 * n * a * a * sin(th);
        double iv = n * a * a * a * a / 24 * sin(th) * (2 + cos(th));
        /* A regular polygon's centroid is its centre. */
        bc_section want = {0}, got;
        disc_minus_void(r, av, e, iv, &want);
        CHECK_OK(bc_section_from_outline(r, x, y, n, &got));
        check_properties(&got, &want, 1e-12);
        CHECK_REL(got.membrane_thickness, r - (e + a), 1e-12);
        /* The top vertex is the farthest from the axis when the void sits above it. */
        CHECK_REL(got.min_thickness, r - (e + a), 1e-12);
    }
}

/* Concentric and eccentric circular voids: the inscribed n-gon converges to the circle's
 * closed form (parallel-axis theorem) at second order in 1/n. */
static void test_circle_convergence(void)
{
    static double x[MAX_POINTS], y[MAX_POINTS];
    const double r = 2.385e-3, a = 1.6e-3;
    const double offsets[] = {0.0, 0.4e-3};
    FILE *csv = test_validation_csv("section_convergence.csv", "n,err_area,err_I");
    for (int c = 0; c < 2; c++) {
        double e = offsets[c];
        bc_section want = {0};
        disc_minus_void(r, PI * a * a, e, PI * a * a * a * a / 4, &want);
        double hs[8], err_area[8], err_i[8];
        int count = 0;
        for (int n = 16; n <= 2048; n *= 2, count++) {
            regular_polygon(a, 0, e, n, x, y);
            bc_section got;
            CHECK_OK(bc_section_from_outline(r, x, y, n, &got));
            hs[count] = 1.0 / n;
            err_area[count] = fabs(got.solid_area - want.solid_area) / want.solid_area;
            err_i[count] = fabs(got.second_moment - want.second_moment) / want.second_moment;
            if (csv && c == 1)
                fprintf(csv, "%d,%.6e,%.6e\n", n, err_area[count], err_i[count]);
            if (n == 2048) {
                /* The inscribed polygon misses (2 pi/n)^2/6 of the void's area and about
                 * twice that of its second moment. */
                double th = 2 * PI / n;
                check_properties(&got, &want, th * th / 2);
                /* Vertex at the top: the membrane is exact; the nearest point of the void
                 * is approached from the inscribed side. */
                CHECK_REL(got.membrane_thickness, r - (e + a), 1e-12);
                CHECK_REL(got.min_thickness, r - (e + a), 1e-12);
                if (e == 0)
                    CHECK_REL(got.max_thickness, r - a * cos(PI / n), 1e-12);
                else
                    CHECK_ABS(got.max_thickness, r - (a - e), a * (1 - cos(PI / n)));
            }
        }
        CHECK_ORDER(hs, err_area, count, 2.0, 0.02);
        CHECK_ORDER(hs, err_i, count, 2.0, 0.02);
    }
    if (csv)
        fclose(csv);
}

/* A rectangle void, off the vertical axis and off the centre: every property in closed
 * form, the thickness extremes along rays included. */
static void test_rectangle_void(void)
{
    const double r = 3.1e-3, w = 2.2e-3, hgt = 1.3e-3, xc = 0.3e-3, yc = 0.5e-3;
    double x[4] = {xc - w / 2, xc + w / 2, xc + w / 2, xc - w / 2};
    double y[4] = {yc - hgt / 2, yc - hgt / 2, yc + hgt / 2, yc + hgt / 2};
    bc_section s;
    CHECK_OK(bc_section_from_outline(r, x, y, 4, &s));
    double av = w * hgt, as = PI * r * r - av;
    double ys = -av * yc / as, xs = -av * xc / as;
    CHECK_REL(s.void_area, av, 1e-14);
    CHECK_REL(s.solid_area, as, 1e-14);
    CHECK_REL(s.void_centroid_y, yc, 1e-13);
    CHECK_REL(s.solid_centroid_y, ys, 1e-13);
    double ivx = w * hgt * hgt * hgt / 12 + av * (yc - ys) * (yc - ys);
    double ivy = hgt * w * w * w / 12 + av * (xc - xs) * (xc - xs);
    CHECK_REL(s.void_second_moment, ivx, 1e-13);
    CHECK_REL(s.second_moment, PI * r * r * r * r / 4 + PI * r * r * ys * ys - ivx, 1e-13);
    CHECK_REL(s.second_moment_y, PI * r * r * r * r / 4 + PI * r * r * xs * xs - ivy, 1e-13);
    CHECK_REL(s.void_first_moment, av * (yc - ys), 1e-13);
    /* The top ray leaves through the top edge; the farthest corner is the top right; the
     * nearest edge (the origin is inside) is the bottom one, 0.15 mm away. */
    CHECK_REL(s.membrane_thickness, r - (yc + hgt / 2), 1e-14);
    CHECK_REL(s.min_thickness, r - hypot(xc + w / 2, yc + hgt / 2), 1e-14);
    CHECK_REL(s.max_thickness, r - (hgt / 2 - yc), 1e-14);
}

/* A plus-shaped void (not convex, not star-shaped about the axis): some rays cross its
 * boundary three times, and the nearest point is on the side of the lower arm. */
static void test_plus_void(void)
{
    const double mm = 1e-3, r = 2 * mm, b = 0.3 * mm, c = 0.5 * mm, l = 1.2 * mm;
    double x[12] = {b, -b, -b, -l, -l, -b, -b, b, b, l, l, b};
    double y[12] = {c + l, c + l, c + b, c + b, c - b, c - b,
                    c - l, c - l, c - b, c - b, c + b, c + b};
    bc_section s;
    CHECK_OK(bc_section_from_outline(r, x, y, 12, &s));
    double av = 8 * l * b - 4 * b * b;
    double iv = (2 * l * pow(2 * b, 3) + 2 * b * pow(2 * l, 3) - pow(2 * b, 4)) / 12;
    bc_section want = {0};
    disc_minus_void(r, av, c, iv, &want);
    check_properties(&s, &want, 1e-13);
    CHECK_REL(s.membrane_thickness, r - (c + l), 1e-13);
    CHECK_REL(s.max_thickness, r - b, 1e-13);
    CHECK_REL(s.min_thickness, r - hypot(b, c + l), 1e-13);
}

/* The same plus centred on the axis is star-shaped about it: every ray crosses one edge,
 * and the nearest points are the four reflex corners. */
static void test_plus_void_centred(void)
{
    const double mm = 1e-3, r = 2 * mm, b = 0.3 * mm, l = 1.2 * mm;
    double x[12] = {b, -b, -b, -l, -l, -b, -b, b, b, l, l, b};
    double y[12] = {l, l, b, b, -b, -b, -l, -l, -b, -b, b, b};
    bc_section s;
    CHECK_OK(bc_section_from_outline(r, x, y, 12, &s));
    CHECK_ABS(s.offset, 0, 1e-15 * r);
    CHECK_REL(s.membrane_thickness, r - l, 1e-13);
    CHECK_REL(s.max_thickness, r - b * sqrt(2.0), 1e-13);
    CHECK_REL(s.min_thickness, r - hypot(b, l), 1e-13);
}

/* A void that does not contain the axis: the rays that miss it see the full radius, and
 * the top ray meets the far side of the void. */
static void test_void_off_axis(void)
{
    const double r = 2.385e-3;
    double x[4] = {-0.5e-3, 0.5e-3, 0.5e-3, -0.5e-3};
    double y[4] = {0.8e-3, 0.8e-3, 1.9e-3, 1.9e-3};
    bc_section s;
    CHECK_OK(bc_section_from_outline(r, x, y, 4, &s));
    CHECK_REL(s.membrane_thickness, r - 1.9e-3, 1e-14);
    CHECK_REL(s.max_thickness, r, 1e-15);
    CHECK_REL(s.min_thickness, r - hypot(0.5e-3, 1.9e-3), 1e-14);
}

/* Reversing the orientation or rotating the starting vertex changes nothing. */
static void test_orientation_invariance(void)
{
    enum { N = 97 };
    double x[N], y[N], xr[N], yr[N], xs[N], ys[N];
    const double r = 2.385e-3;
    for (int k = 0; k < N; k++) {
        double psi = 2 * PI * k / N;
        double rho = 1.2e-3 * (1 + 0.25 * cos(2 * psi) + 0.1 * cos(3 * psi));
        x[k] = -rho * sin(psi);
        y[k] = 0.2e-3 + rho * cos(psi);
    }
    for (int k = 0; k < N; k++) {
        xr[k] = x[N - 1 - k];
        yr[k] = y[N - 1 - k];
        xs[k] = x[(k + 40) % N];
        ys[k] = y[(k + 40) % N];
    }
    bc_section a, b, c;
    CHECK_OK(bc_section_from_outline(r, x, y, N, &a));
    CHECK_OK(bc_section_from_outline(r, xr, yr, N, &b));
    CHECK_OK(bc_section_from_outline(r, xs, ys, N, &c));
    const bc_section *other[2] = {&b, &c};
    for (int i = 0; i < 2; i++) {
        check_properties(other[i], &a, 1e-12);
        CHECK_REL(other[i]->membrane_thickness, a.membrane_thickness, 1e-12);
        CHECK_REL(other[i]->max_thickness, a.max_thickness, 1e-12);
        CHECK_REL(other[i]->min_thickness, a.min_thickness, 1e-12);
    }
}

/* Scale every length by 2.385: areas go as s^2, first moments as s^3, second as s^4,
 * thicknesses as s. */
static void test_unit_invariance(void)
{
    enum { N = 61 };
    double x[N], y[N], xs[N], ys[N];
    const double r = 1.9e-3, sc = 2.385;
    for (int k = 0; k < N; k++) {
        double psi = 2 * PI * k / N;
        double rho = 1.1e-3 * (1 + 0.2 * cos(psi));
        x[k] = -rho * sin(psi);
        y[k] = 0.1e-3 + rho * cos(psi);
        xs[k] = sc * x[k];
        ys[k] = sc * y[k];
    }
    bc_section a, b;
    CHECK_OK(bc_section_from_outline(r, x, y, N, &a));
    CHECK_OK(bc_section_from_outline(sc * r, xs, ys, N, &b));
    CHECK_REL(b.solid_area, a.solid_area * sc * sc, 1e-12);
    CHECK_REL(b.void_area, a.void_area * sc * sc, 1e-12);
    CHECK_REL(b.solid_centroid_y, a.solid_centroid_y * sc, 1e-12);
    CHECK_REL(b.offset, a.offset * sc, 1e-12);
    CHECK_REL(b.second_moment, a.second_moment * pow(sc, 4), 1e-12);
    CHECK_REL(b.second_moment_y, a.second_moment_y * pow(sc, 4), 1e-12);
    CHECK_REL(b.void_second_moment, a.void_second_moment * pow(sc, 4), 1e-12);
    CHECK_REL(b.void_first_moment, a.void_first_moment * pow(sc, 3), 1e-12);
    CHECK_REL(b.membrane_thickness, a.membrane_thickness * sc, 1e-12);
    CHECK_REL(b.max_thickness, a.max_thickness * sc, 1e-12);
    CHECK_REL(b.min_thickness, a.min_thickness * sc, 1e-12);
}

/* A uniform profile gives the annulus (to the polygon's second-order error); an apex-thin
 * profile gives its apex thickness exactly and the mirrored polygon is symmetric. */
static void test_profile_outline(void)
{
    enum { M = 721 };
    static double psi[M], h[M], x[2 * M], y[2 * M];
    const double r = 2.385e-3, t = 0.41e-3;
    for (int i = 0; i < M; i++) {
        psi[i] = PI * i / (M - 1);
        h[i] = t;
    }
    int count = 0;
    CHECK_OK(bc_section_outline_from_profile(r, psi, h, M, x, y, 2 * M, &count));
    CHECK(count == 2 * M - 2);
    bc_section s, ann;
    CHECK_OK(bc_section_from_outline(r, x, y, count, &s));
    CHECK_OK(bc_section_annulus(r, t, &ann));
    double err = (2 * PI / count) * (2 * PI / count);
    CHECK_REL(s.solid_area, ann.solid_area, err);
    CHECK_REL(s.second_moment, ann.second_moment, err);
    CHECK_ABS(s.offset, 0, 1e-12 * r);
    CHECK_REL(s.membrane_thickness, t, 1e-12);
    CHECK_REL(s.min_thickness, t, 1e-12);

    for (int i = 0; i < M; i++)
        h[i] = 0.15e-3 + 0.6e-3 * (1 - cos(psi[i])) / 2;
    CHECK_OK(bc_section_outline_from_profile(r, psi, h, M, x, y, 2 * M, &count));
    CHECK_OK(bc_section_from_outline(r, x, y, count, &s));
    CHECK_REL(s.membrane_thickness, 0.15e-3, 1e-12);
    /* Near the bottom the chords cut inside the smooth outline by O(dpsi^2). */
    CHECK_REL(s.max_thickness, 0.75e-3, (PI / (M - 1)) * (PI / (M - 1)));
    CHECK(s.max_thickness >= 0.75e-3);
    CHECK(s.offset > 0);
    CHECK_ABS(x[1], -x[count - 1], 1e-18);
    CHECK_ABS(y[1], y[count - 1], 1e-18);
    CHECK(x[1] < 0);
}

static void test_annulus(void)
{
    const double r = 2.385e-3, t = 0.5e-3, a = r - t;
    bc_section s;
    CHECK_OK(bc_section_annulus(r, t, &s));
    CHECK_REL(s.solid_area, PI * (r * r - a * a), 1e-14);
    CHECK_REL(s.second_moment, PI / 4 * (r * r * r * r - a * a * a * a), 1e-14);
    CHECK_REL(s.second_moment_y, s.second_moment, 1e-15);
    CHECK_ABS(s.offset, 0, 0);
    CHECK_REL(s.membrane_thickness, t, 1e-15);
    const double g = 1.72e5;
    CHECK_REL(bc_section_bending_stiffness(&s, g), 3 * g * s.second_moment, 1e-15);
    /* The full disc is the limit t = R. */
    CHECK_OK(bc_section_annulus(r, r, &s));
    CHECK_REL(s.second_moment, PI / 4 * r * r * r * r, 1e-14);
}

static void test_errors(void)
{
    double x[4] = {-1e-3, 1e-3, 1e-3, -1e-3};
    double y[4] = {-1e-3, -1e-3, 1e-3, 1e-3};
    bc_section s;
    CHECK_STATUS(bc_section_from_outline(1.2e-3, x, y, 4, &s), BC_ERR_INVALID);
    CHECK_MESSAGE("must lie inside the disc");
    CHECK_STATUS(bc_section_from_outline(2e-3, x, y, 2, &s), BC_ERR_INVALID);
    CHECK_MESSAGE("needs >= 3");
    CHECK_STATUS(bc_section_from_outline(-2e-3, x, y, 4, &s), BC_ERR_INVALID);
    CHECK_MESSAGE("radius = -0.002 m");
    double yn[4] = {-1e-3, NAN, 1e-3, 1e-3};
    CHECK_STATUS(bc_section_from_outline(2e-3, x, yn, 4, &s), BC_ERR_INVALID);
    CHECK_MESSAGE("point 1");
    CHECK_MESSAGE("must be finite");
    double xl[3] = {0, 1e-3, 2e-4}, yl[3] = {0, 0.5e-3, 1e-4};
    CHECK_STATUS(bc_section_from_outline(2e-3, xl, yl, 3, &s), BC_ERR_INVALID);
    CHECK_MESSAGE("area");
    CHECK_STATUS(bc_section_from_outline(2e-3, NULL, y, 4, &s), BC_ERR_INVALID);

    double psi[3] = {0, PI / 2, PI}, h[3] = {0.2e-3, 0.3e-3, 0.4e-3}, ox[4], oy[4];
    int count;
    CHECK_OK(bc_section_outline_from_profile(1e-3, psi, h, 3, ox, oy, 4, &count));
    CHECK(count == 4);
    CHECK_STATUS(bc_section_outline_from_profile(1e-3, psi, h, 3, ox, oy, 3, &count),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("capacity = 3");
    double hb[3] = {0.2e-3, 1.1e-3, 0.4e-3};
    CHECK_STATUS(bc_section_outline_from_profile(1e-3, psi, hb, 3, ox, oy, 4, &count),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("h[1] = 0.0011 m");
    double pb[3] = {0, PI, PI / 2};
    CHECK_STATUS(bc_section_outline_from_profile(1e-3, pb, h, 3, ox, oy, 4, &count),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("increasing");
    double pe[3] = {0.1, PI / 2, PI};
    CHECK_STATUS(bc_section_outline_from_profile(1e-3, pe, h, 3, ox, oy, 4, &count),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("psi[0] = 0.1 rad");

    CHECK_STATUS(bc_section_annulus(1e-3, 1.5e-3, &s), BC_ERR_INVALID);
    CHECK_MESSAGE("thickness = 0.0015 m");
    CHECK_STATUS(bc_section_annulus(1e-3, 0, &s), BC_ERR_INVALID);
    CHECK_OK(bc_section_annulus(1e-3, 0.2e-3, &s));
    CHECK(isnan(bc_section_bending_stiffness(&s, -1)));
    CHECK_MESSAGE("shear_modulus = -1 Pa");
}

/* The section a cast leaves: its solid is the liquid the bubble deposited, exactly (the
 * drainage and the bath conserve it to 1e-12), not the polygon's area, whose chords cut the
 * void's curved outline short by about 6e-6 of the solid with 400 points per side; the
 * polygon's area converges to it at second order in the spacing. */
static void test_from_cast(void)
{
    static bc_cast_result r;
    bc_cast_def d = bc_cast_def_default();
    d.radius = 2.385e-3;
    CHECK_OK(bc_cast_run(&d, &r));
    bc_section sec;
    CHECK_OK(bc_section_from_cast(&r, 400, &sec));
    CHECK_REL(sec.solid_area, r.deposited_area, 1e-12);
    CHECK_REL(sec.void_area, PI * d.radius * d.radius - r.deposited_area, 1e-12);
    CHECK_REL(sec.solid_area + sec.void_area, PI * d.radius * d.radius, 1e-15);
    /* the polygon's own area, through bc_section_from_outline, against the exact one: its
     * error is the meniscus's chords (the film's, at 3200 points a side, are 64 times
     * smaller), second order in the bath's steps */
    static double x[2 * 3200 + 2 * BC_BATH_MAX_POINTS + 8],
        y[2 * 3200 + 2 * BC_BATH_MAX_POINTS + 8];
    const int cap = (int)(sizeof x / sizeof x[0]);
    double h[3], e[3];
    static bc_cast_result rq;
    for (int q = 0; q < 3; q++) {
        bc_cast_def dq = d;
        dq.bath.steps = 64 << q;
        CHECK_OK(bc_cast_run(&dq, &rq));
        int n = 0;
        bc_section poly;
        CHECK_OK(bc_cast_void_outline(&rq, 3200, x, y, cap, &n));
        CHECK_OK(bc_section_from_outline(d.radius, x, y, n, &poly));
        h[q] = 1.0 / dq.bath.steps;
        e[q] = fabs(poly.solid_area - rq.deposited_area) / rq.deposited_area;
        fprintf(stderr, "  %4d bath steps: the polygon's solid area off the deposited by %.3e\n",
                dq.bath.steps, e[q]);
    }
    CHECK(e[0] > 1e-7); /* the polygon alone misses the 1e-12 the model holds */
    CHECK_ORDER(h, e, 3, 2.0, 0.2);
    /* the same section otherwise: centroid and second moment of the 400-point polygon */
    int n = 0;
    bc_section poly;
    CHECK_OK(bc_cast_void_outline(&r, 400, x, y, cap, &n));
    CHECK_OK(bc_section_from_outline(d.radius, x, y, n, &poly));
    CHECK(poly.second_moment == sec.second_moment && poly.offset == sec.offset);
    CHECK_STATUS(bc_section_from_cast(&r, 1, &sec), BC_ERR_INVALID);
    CHECK_MESSAGE("film_points = 1");
    CHECK_STATUS(bc_section_from_cast(NULL, 400, &sec), BC_ERR_INVALID);
}

int main(void)
{
    RUN(test_regular_polygon_exact);
    RUN(test_circle_convergence);
    RUN(test_rectangle_void);
    RUN(test_plus_void);
    RUN(test_plus_void_centred);
    RUN(test_void_off_axis);
    RUN(test_orientation_invariance);
    RUN(test_unit_invariance);
    RUN(test_profile_outline);
    RUN(test_annulus);
    RUN(test_errors);
    RUN(test_from_cast);
    return test_summary();
}
