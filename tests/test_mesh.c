/* The actuator's surface mesh (io.h: bc_tube_mesh) and its STL and OBJ files: closed and
 * outward (every edge twice, once each way; the divergence-theorem volume positive), the
 * volume of a straight tube exactly its polygon's area times its length (a tapered one's
 * the sum of its frusta's), a bent one's at
 * second order in the spacing (Pappus), no twist of the rings along a helix, the files'
 * sizes and contents, bad input. */
#include "bubblecast/io.h"
#include "test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI BC_PI_TEST

static int cmp_edge(const void *a, const void *b)
{
    const long *x = a, *y = b;
    return x[0] != y[0] ? (x[0] < y[0] ? -1 : 1) : (x[1] < y[1] ? -1 : x[1] > y[1]);
}

/* Every directed edge once, its reverse once: closed and consistently oriented. */
static int closed(const bc_tube_mesh *m)
{
    long ne = 3L * m->triangles, *e = malloc(sizeof(long) * 2 * ne);
    for (int q = 0; q < m->triangles; q++)
        for (int k = 0; k < 3; k++) {
            e[2 * (3 * q + k)] = m->tri[3 * q + k];
            e[2 * (3 * q + k) + 1] = m->tri[3 * q + (k + 1) % 3];
        }
    qsort(e, (size_t)ne, 2 * sizeof(long), cmp_edge);
    int ok = 1;
    for (long i = 0; i < ne && ok; i++) {
        if (i > 0 && e[2 * i] == e[2 * i - 2] && e[2 * i + 1] == e[2 * i - 1])
            ok = 0; /* twice the same way */
        long r[2] = {e[2 * i + 1], e[2 * i]};
        ok = ok && bsearch(r, e, (size_t)ne, 2 * sizeof(long), cmp_edge) != NULL;
    }
    free(e);
    return ok;
}

static void test_straight(void)
{
    const double a = 1.6e-3, L = 0.08;
    int n = 11, M = 24;
    double xyz[33];
    for (int j = 0; j < n; j++)
        xyz[3 * j] = 0.01 + L * j / (n - 1), xyz[3 * j + 1] = 0.02, xyz[3 * j + 2] = -0.003;
    bc_tube_mesh m;
    CHECK_OK(bc_tube_mesh_build(xyz, n, a, M, &m));
    CHECK(m.vertices == M * n + 2 && m.triangles == 2 * M * n);
    CHECK(closed(&m));
    double v = bc_tube_mesh_volume(&m), v0 = 0.5 * M * a * a * sin(2 * PI / M) * L;
    fprintf(stderr, "  straight tube: volume %.15g, polygon area x L %.15g\n", v, v0);
    CHECK_REL(v, v0, 1e-12);
    /* the vertices at the radius, in the planes of the points */
    double worst = 0;
    for (int j = 0; j < n; j++)
        for (int k = 0; k < M; k++) {
            const double *p = m.xyz + 3 * (M * j + k);
            worst =
                fmax(worst, fabs(hypot(p[1] - 0.02, p[2] + 0.003) - a) + fabs(p[0] - xyz[3 * j]));
        }
    CHECK(worst < 1e-15);
    bc_tube_mesh_free(&m);
}

/* A straight tube whose radius varies linearly, then steps (two casting segments): every
 * stretch between two rings is a frustum of a pyramid with similar, aligned polygons, so
 * the volume is exactly sum (h/3) (A0 + A1 + sqrt(A0 A1)); each ring at its radius. */
static void test_varying_radius(void)
{
    const double L = 0.08;
    int n = 21, M = 24;
    double xyz[63], rad[21];
    for (int j = 0; j < n; j++) {
        xyz[3 * j] = L * j / (n - 1), xyz[3 * j + 1] = 0, xyz[3 * j + 2] = 0;
        rad[j] = j <= 10 ? 2.4e-3 - 0.8e-3 * j / 10 : 1.2e-3; /* a taper, then a step */
    }
    bc_tube_mesh m;
    CHECK_OK(bc_tube_mesh_build_radii(xyz, n, rad, M, &m));
    CHECK(closed(&m));
    double v = bc_tube_mesh_volume(&m), v0 = 0, k = 0.5 * M * sin(2 * PI / M);
    for (int j = 0; j + 1 < n; j++) {
        double A0 = k * rad[j] * rad[j], A1 = k * rad[j + 1] * rad[j + 1];
        v0 += (L / (n - 1)) / 3 * (A0 + A1 + sqrt(A0 * A1));
    }
    fprintf(stderr, "  tapered and stepped tube: volume %.15g, frusta %.15g\n", v, v0);
    CHECK_REL(v, v0, 1e-12);
    double worst = 0;
    for (int j = 0; j < n; j++)
        for (int q = 0; q < M; q++) {
            const double *p = m.xyz + 3 * (M * j + q);
            worst = fmax(worst, fabs(hypot(p[1], p[2]) - rad[j]));
        }
    CHECK(worst < 1e-15);
    bc_tube_mesh_free(&m);
    rad[3] = -1;
    CHECK_STATUS(bc_tube_mesh_build_radii(xyz, n, rad, M, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("tube mesh radius[3] = -1 m");
}

/* A half circle of radius R: the volume tends to the polygon's area times R pi (Pappus;
 * the polygon centred on the centerline) at second order in the spacing. */
static void test_bent(void)
{
    const double a = 1.6e-3, R = 0.025;
    int M = 32;
    double hs[3], err[3];
    for (int q = 0; q < 3; q++) {
        int n = 51 << q;
        double *xyz = malloc(sizeof(double) * 3 * n);
        for (int j = 0; j < n; j++) {
            double th = PI * j / (n - 1);
            xyz[3 * j] = R * sin(th), xyz[3 * j + 1] = R * (1 - cos(th)), xyz[3 * j + 2] = 0;
        }
        bc_tube_mesh m;
        CHECK_OK(bc_tube_mesh_build(xyz, n, a, M, &m));
        CHECK(closed(&m));
        double v = bc_tube_mesh_volume(&m), v0 = 0.5 * M * a * a * sin(2 * PI / M) * PI * R;
        hs[q] = PI * R / (n - 1);
        err[q] = fabs(v - v0) / v0;
        fprintf(stderr, "  half circle, %d rings: volume rel err %.3e\n", n, err[q]);
        bc_tube_mesh_free(&m);
        free(xyz);
    }
    CHECK_ORDER(hs, err, 3, 2.0, 0.2);
    CHECK(err[2] < 1e-4);
}

/* Along a helix the rings turn with the rotation-minimising frame: consecutive rings'
 * first vertices stay close (no spurious half turn). */
static void test_helix_no_twist(void)
{
    int n = 400, M = 16;
    double *xyz = malloc(sizeof(double) * 3 * n), a = 1e-3;
    for (int j = 0; j < n; j++) {
        double th = 6 * PI * j / (n - 1);
        xyz[3 * j] = 0.02 * cos(th), xyz[3 * j + 1] = 0.02 * sin(th), xyz[3 * j + 2] = 0.004 * th;
    }
    bc_tube_mesh m;
    CHECK_OK(bc_tube_mesh_build(xyz, n, a, M, &m));
    CHECK(closed(&m));
    CHECK(bc_tube_mesh_volume(&m) > 0);
    double worst = 0;
    for (int j = 1; j < n; j++) {
        const double *p = m.xyz + 3 * (M * j), *q = m.xyz + 3 * (M * (j - 1));
        const double *c = xyz + 3 * j, *d = xyz + 3 * (j - 1);
        double u[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]},
               w[3] = {q[0] - d[0], q[1] - d[1], q[2] - d[2]};
        worst = fmax(worst, acos(fmin(1, (u[0] * w[0] + u[1] * w[1] + u[2] * w[2]) / (a * a))));
    }
    fprintf(stderr, "  helix: the rings' first vertex turns by at most %.4f rad a ring\n", worst);
    CHECK(worst < 0.1);
    bc_tube_mesh_free(&m);
    free(xyz);
}

static void test_files(void)
{
    double xyz[9] = {0, 0, 0, 0.01, 0, 0, 0.02, 0.005, 0};
    bc_tube_mesh m;
    CHECK_OK(bc_tube_mesh_build(xyz, 3, 1e-3, 8, &m));
    const char *dir = getenv("BC_VALIDATION_DIR");
    char stl[1024], obj[1024];
    snprintf(stl, sizeof stl, "%s/mesh_test.stl", dir ? dir : ".");
    snprintf(obj, sizeof obj, "%s/mesh_test.obj", dir ? dir : ".");
    CHECK_OK(bc_io_write_stl(stl, &m, 1e3));
    CHECK_OK(bc_io_write_obj(obj, &m, 1e3));
    FILE *f = fopen(stl, "rb");
    if (f) {
        fseek(f, 0, SEEK_END);
        long size = ftell(f);
        CHECK(size == 84 + 50L * m.triangles);
        /* the header names the unit (and does not start with "solid", which readers take
         * for an ASCII STL) */
        char head[81] = {0};
        fseek(f, 0, SEEK_SET);
        CHECK(fread(head, 1, 80, f) == 80);
        CHECK(strcmp(head, "bubblecast actuator surface; unit: mm") == 0);
        /* the first triangle's normal is a unit vector, its vertices in mm */
        fseek(f, 80, SEEK_SET);
        unsigned char c[4];
        CHECK(fread(c, 1, 4, f) == 4);
        CHECK((c[0] | c[1] << 8 | c[2] << 16 | (unsigned)c[3] << 24) == (unsigned)m.triangles);
        float v[12];
        CHECK(fread(v, 4, 12, f) == 12);
        CHECK_ABS(v[0] * v[0] + v[1] * v[1] + v[2] * v[2], 1, 1e-6);
        CHECK_ABS(v[3], 1e3 * m.xyz[3 * m.tri[0]], 1e-4);
        fclose(f);
    } else {
        T_FAIL("cannot read %s back", stl);
    }
    f = fopen(obj, "r");
    if (f) {
        int nv = 0, nf = 0;
        char line[256];
        CHECK(fgets(line, sizeof line, f) && strstr(line, "; unit: mm\n"));
        while (fgets(line, sizeof line, f)) {
            nv += line[0] == 'v';
            nf += line[0] == 'f';
        }
        CHECK(nv == m.vertices && nf == m.triangles);
        fclose(f);
    }
    /* other scales name theirs: metres, or metres times the factor */
    const double scales[2] = {1, 25.4};
    const char *names[2] = {"; unit: m\n", "; unit: m x 25.4\n"};
    for (int k = 0; k < 2; k++) {
        CHECK_OK(bc_io_write_obj(obj, &m, scales[k]));
        CHECK_OK(bc_io_write_stl(stl, &m, scales[k]));
        f = fopen(obj, "r");
        char line[256] = {0}, head[81] = {0};
        CHECK(f && fgets(line, sizeof line, f) && strstr(line, names[k]));
        if (f)
            fclose(f);
        f = fopen(stl, "rb");
        CHECK(f && fread(head, 1, 80, f) == 80);
        if (f)
            fclose(f);
        char want[64];
        snprintf(want, sizeof want, "bubblecast actuator surface%.*s", (int)strlen(names[k]) - 1,
                 names[k]);
        CHECK(strcmp(head, want) == 0);
    }
    CHECK_STATUS(bc_io_write_stl("/nonexistent/dir/x.stl", &m, 1e3), BC_ERR_IO);
    CHECK_MESSAGE("cannot open");
    bc_tube_mesh_free(&m);
    bc_tube_mesh bad;
    CHECK_STATUS(bc_tube_mesh_build(xyz, 1, 1e-3, 8, &bad), BC_ERR_INVALID);
    CHECK_MESSAGE("points = 1");
    CHECK_STATUS(bc_tube_mesh_build(xyz, 3, -1, 8, &bad), BC_ERR_INVALID);
    CHECK_MESSAGE("tube mesh radius");
    CHECK_STATUS(bc_tube_mesh_build(xyz, 3, 1e-3, 2, &bad), BC_ERR_INVALID);
    CHECK_MESSAGE("sides = 2");
    /* (the counts would overflow an int: refused before anything is allocated) */
    CHECK_STATUS(bc_tube_mesh_build(xyz, 4194305, 1e-3, 1024, &bad), BC_ERR_INVALID);
    CHECK_MESSAGE("more than 2e8 vertices");
    double same[6] = {0, 0, 0, 0, 0, 0};
    CHECK_STATUS(bc_tube_mesh_build(same, 2, 1e-3, 8, &bad), BC_ERR_INVALID);
    CHECK_MESSAGE("coincide");
}

int main(void)
{
    RUN(test_straight);
    RUN(test_varying_radius);
    RUN(test_bent);
    RUN(test_helix_no_twist);
    RUN(test_files);
    return test_summary();
}
