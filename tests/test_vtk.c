/* The VTK legacy polyline writer: the file's structure read back, values to the last bit,
 * the new unit dimensions of the rod command, and every error path. */
#include "bubblecast/io.h"
#include "test.h"

#include <stdio.h>
#include <unistd.h>

static char g_path[256];

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return NULL;
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    fclose(f);
    return buf;
}

static void test_two_lines(void)
{
    /* A quarter arc of radius 0.0375 m in 3 points and a straight segment of 2. */
    const double r = 0.0375;
    const double xyz[] = {0,
                          0,
                          0,
                          r * sin(BC_PI_TEST / 4),
                          r * (1 - cos(BC_PI_TEST / 4)),
                          0,
                          r,
                          r,
                          0,
                          0.1,
                          -0.2,
                          0.3,
                          0.15,
                          -0.2,
                          0.3};
    const int counts[] = {3, 2};
    const double s[] = {0, 0.5, 1, 0, 1}, pressure[] = {2385.5, 12e3};
    bc_vtk_polylines p = {"rod centerlines", 2, counts, xyz, "s", s, "pressure", pressure};
    CHECK_OK(bc_io_write_vtk_polylines(g_path, &p));
    char *text = slurp(g_path);
    CHECK(text != NULL);
    if (!text)
        return;
    const char *head = "# vtk DataFile Version 3.0\nrod centerlines\nASCII\nDATASET POLYDATA\n"
                       "POINTS 5 double\n";
    CHECK(strncmp(text, head, strlen(head)) == 0);
    CHECK(strstr(text, "\nLINES 2 7\n3 0 1 2\n2 3 4\n") != NULL);
    CHECK(strstr(text,
                 "\nPOINT_DATA 5\nSCALARS s double 1\nLOOKUP_TABLE default\n0\n0.5\n1\n0\n1\n"));
    CHECK(strstr(text, "\nCELL_DATA 2\nSCALARS pressure double 1\nLOOKUP_TABLE default\n2385.5\n"
                       "12000\n"));
    /* The points read back bit for bit (17 significant digits). */
    const char *pts = strstr(text, "POINTS 5 double\n");
    CHECK(pts != NULL);
    if (pts) {
        pts += strlen("POINTS 5 double\n");
        for (int i = 0; i < 15; i++) {
            char *end;
            double v = strtod(pts, &end);
            CHECK(end != pts);
            CHECK(v == xyz[i]);
            pts = end;
        }
    }
    /* No scalars: the file ends after the lines. */
    bc_vtk_polylines q = {NULL, 1, counts, xyz, NULL, NULL, NULL, NULL};
    CHECK_OK(bc_io_write_vtk_polylines(g_path, &q));
    text = slurp(g_path);
    CHECK(text && strstr(text, "\nbubblecast polylines\n") && !strstr(text, "POINT_DATA") &&
          !strstr(text, "CELL_DATA"));
    const char *tail = "POINTS 3 double\n";
    CHECK(text && strstr(text, tail) != NULL);
    size_t len = text ? strlen(text) : 0, tl = strlen("\nLINES 1 4\n3 0 1 2\n");
    CHECK(len > tl && strcmp(text + len - tl, "\nLINES 1 4\n3 0 1 2\n") == 0);
}

static void test_errors(void)
{
    const double xyz[] = {0, 0, 0, 1, 0, 0};
    const int counts[] = {2}, zero[] = {0};
    const double bad[] = {0, 0, 0, NAN, 0, 0};
    bc_vtk_polylines p = {NULL, 1, counts, xyz, NULL, NULL, NULL, NULL};
    remove(g_path);
    p.lines = 0;
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("lines = 0: must be >= 1");
    p.lines = 1;
    p.counts = zero;
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("counts[0] = 0");
    p.counts = counts;
    p.xyz = bad;
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("xyz[3] = nan: must be finite");
    p.xyz = xyz;
    p.point_scalar_name = "arc length";
    p.point_scalars = xyz;
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("must be one word");
    p.point_scalar_name = "s";
    p.point_scalars = NULL;
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("values missing");
    p.point_scalar_name = NULL;
    p.title = "two\nlines";
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("vtk title");
    p.title = NULL;
    CHECK(access(g_path, F_OK) != 0); /* nothing written by a refused call */
    CHECK_STATUS(bc_io_write_vtk_polylines("/nonexistent-dir/x.vtk", &p), BC_ERR_IO);
    CHECK_MESSAGE("cannot open");
    CHECK_STATUS(bc_io_write_vtk_polylines("", &p), BC_ERR_INVALID);
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, NULL), BC_ERR_INVALID);
}

/* The XML form and the collection: the structure ParaView's readers expect. */
static void test_vtp_pvd(void)
{
    const double xyz[] = {0, 0, 0, 0.1, 0, 0, 0.2, 0.05, 0};
    const int counts[] = {3};
    const double s[] = {0, 0.1, 0.2}, k[] = {7.5};
    bc_vtk_polylines p = {"frame 3", 1, counts, xyz, "s_m", s, "kappa", k};
    CHECK_OK(bc_io_write_vtp_polylines(g_path, &p));
    char *text = slurp(g_path);
    CHECK(text != NULL);
    if (!text)
        return;
    CHECK(strstr(text, "<VTKFile type=\"PolyData\" version=\"0.1\"") != NULL);
    CHECK(strstr(text, "<Piece NumberOfPoints=\"3\" NumberOfLines=\"1\">") != NULL);
    CHECK(strstr(text, "Name=\"connectivity\" format=\"ascii\">\n0\n1\n2\n") != NULL);
    CHECK(strstr(text, "Name=\"offsets\" format=\"ascii\">\n3\n") != NULL);
    CHECK(strstr(text, "\n0.20000000000000001 0.050000000000000003 0\n") != NULL);
    CHECK(strstr(text, "Name=\"kappa\" format=\"ascii\">\n7.5\n") != NULL);
    const char *files[2] = {"a/f0.vtp", "a/f1.vtp"};
    const double t[2] = {0, 0.25};
    CHECK_OK(bc_io_write_pvd(g_path, 2, files, t));
    text = slurp(g_path);
    CHECK(text && strstr(text, "<VTKFile type=\"Collection\"") != NULL);
    CHECK(text &&
          strstr(text, "<DataSet timestep=\"0.25\" part=\"0\" file=\"a/f1.vtp\"/>") != NULL);
    const char *bad[1] = {"a<b.vtp"};
    CHECK_STATUS(bc_io_write_pvd(g_path, 1, bad, t), BC_ERR_INVALID);
    CHECK_MESSAGE("XML escapes");
    bc_vtk_polylines q = p;
    q.title = "a -- b";
    CHECK_STATUS(bc_io_write_vtp_polylines(g_path, &q), BC_ERR_INVALID);
    CHECK_MESSAGE("XML comment");
}

static void test_rod_units(void)
{
    double v;
    CHECK_OK(bc_io_parse_quantity("12.5g", "mass", &v));
    CHECK_REL(v, 0.0125, 1e-15);
    CHECK_OK(bc_io_parse_quantity("53mN/m", "force_per_length", &v));
    CHECK_REL(v, 0.053, 1e-15);
    CHECK_OK(bc_io_parse_quantity("2385 N mm^2", "bending_stiffness", &v));
    CHECK_REL(v, 2.385e-3, 1e-15);
    CHECK_OK(bc_io_parse_quantity("4.4e-4", "bending_stiffness", &v));
    CHECK_REL(v, 4.4e-4, 0);
    CHECK_STATUS(bc_io_parse_quantity("3 N", "bending_stiffness", &v), BC_ERR_PARSE);
    CHECK_MESSAGE("for a bending stiffness (use N m^2");
}

int main(void)
{
    snprintf(g_path, sizeof g_path, "/tmp/bc_test_vtk_%ld.vtk", (long)getpid());
    RUN(test_two_lines);
    RUN(test_errors);
    RUN(test_vtp_pvd);
    RUN(test_rod_units);
    remove(g_path);
    return test_summary();
}
