/* The VTK polyline writers (legacy and XML unstructured grids of segments, in mm): the
 * files' structure read back, values to the last bit,
 * the new unit dimensions of the rod command, and every error path. */
#include "bubblecast/io.h"
#include "test.h"

#include <stdio.h>
#include <string.h>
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

/* A polylines definition with one point array and one line array. */
static bc_vtk_polylines lines_def(const char *title, int lines, const int *counts,
                                  const double *xyz, const char *pname, const double *pv,
                                  const char *lname, const double *lv)
{
    bc_vtk_polylines p;
    memset(&p, 0, sizeof p);
    p.title = title, p.lines = lines, p.counts = counts, p.xyz = xyz;
    if (pname) {
        p.point_arrays = 1;
        p.point[0].name = pname, p.point[0].values = pv;
    }
    if (lname) {
        p.line_arrays = 1;
        p.line[0].name = lname, p.line[0].values = lv;
    }
    return p;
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
    const double s[] = {0, 0.5, 1, 0, 1}, pressure[] = {2385.5, 12e3},
                 radius[] = {2.5, 2.5, 2.5, 1.5, 1.5};
    bc_vtk_polylines p = lines_def("rod centerlines", 2, counts, xyz, "s", s, "pressure", pressure);
    p.point_arrays = 2;
    p.point[1] = (bc_vtk_array){"radius", radius};
    CHECK_OK(bc_io_write_vtk_polylines(g_path, &p));
    char *text = slurp(g_path);
    CHECK(text != NULL);
    if (!text)
        return;
    const char *head = "# vtk DataFile Version 3.0\nrod centerlines; lengths in mm\nASCII\n"
                       "DATASET UNSTRUCTURED_GRID\nPOINTS 5 double\n";
    CHECK(strncmp(text, head, strlen(head)) == 0);
    /* the segments, two points each, VTK_LINE (3): 2 on the arc, 1 on the straight line */
    CHECK(strstr(text, "\nCELLS 3 9\n2 0 1\n2 1 2\n2 3 4\nCELL_TYPES 3\n3\n3\n3\n") != NULL);
    CHECK(strstr(text,
                 "\nPOINT_DATA 5\nSCALARS s double 1\nLOOKUP_TABLE default\n0\n0.5\n1\n0\n"
                 "1\nSCALARS radius double 1\nLOOKUP_TABLE default\n2.5\n2.5\n2.5\n1.5\n1.5\n"));
    /* each line's value on each of its segments */
    CHECK(strstr(text, "\nCELL_DATA 3\nSCALARS pressure double 1\nLOOKUP_TABLE default\n2385.5\n"
                       "2385.5\n12000\n"));
    /* The points in mm, read back bit for bit (17 significant digits) to the product. */
    const char *pts = strstr(text, "POINTS 5 double\n");
    CHECK(pts != NULL);
    if (pts) {
        pts += strlen("POINTS 5 double\n");
        for (int i = 0; i < 15; i++) {
            char *end;
            double v = strtod(pts, &end);
            CHECK(end != pts);
            CHECK(v == 1e3 * xyz[i]);
            pts = end;
        }
    }
    /* No arrays: the file ends after the cell types. */
    bc_vtk_polylines q = lines_def(NULL, 1, counts, xyz, NULL, NULL, NULL, NULL);
    CHECK_OK(bc_io_write_vtk_polylines(g_path, &q));
    text = slurp(g_path);
    CHECK(text && strstr(text, "\nbubblecast polylines; lengths in mm\n") &&
          !strstr(text, "POINT_DATA") && !strstr(text, "CELL_DATA"));
    const char *tail = "\nCELLS 2 6\n2 0 1\n2 1 2\nCELL_TYPES 2\n3\n3\n";
    size_t len = text ? strlen(text) : 0, tl = strlen(tail);
    CHECK(len > tl && strcmp(text + len - tl, tail) == 0);
}

static void test_errors(void)
{
    const double xyz[] = {0, 0, 0, 1, 0, 0};
    const int counts[] = {2}, one[] = {1};
    const double bad[] = {0, 0, 0, NAN, 0, 0};
    bc_vtk_polylines p = lines_def(NULL, 1, counts, xyz, NULL, NULL, NULL, NULL);
    remove(g_path);
    p.lines = 0;
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("lines = 0: must be >= 1");
    p.lines = 1;
    p.counts = one;
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("counts[0] = 1: must be >= 2");
    p.counts = counts;
    p.xyz = bad;
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("xyz[3] = nan: must be finite");
    p.xyz = xyz;
    p.point_arrays = 1;
    p.point[0] = (bc_vtk_array){"arc length", xyz};
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("must be one word");
    p.point[0] = (bc_vtk_array){"a<b", xyz};
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("without \", <, > or &");
    p.point[0] = (bc_vtk_array){"s", NULL};
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("values missing");
    p.point[0] = (bc_vtk_array){"s", bad + 2};
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("vtk s[1] = nan: must be finite");
    p.point_arrays = 2;
    p.point[0] = (bc_vtk_array){"s", xyz};
    p.point[1] = (bc_vtk_array){"s", xyz};
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("vtk point array 's': named twice");
    p.point_arrays = 1;
    p.line_arrays = 1;
    p.line[0] = (bc_vtk_array){"s", xyz};
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("both a point and a line array");
    p.line_arrays = 0;
    p.point_arrays = BC_VTK_MAX_ARRAYS + 1;
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("vtk point arrays = 9: must be 0 to 8");
    p.point_arrays = 0;
    p.title = "two\nlines";
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, &p), BC_ERR_INVALID);
    CHECK_MESSAGE("vtk title");
    p.title = NULL;
    CHECK(access(g_path, F_OK) != 0); /* nothing written by a refused call */
    CHECK_STATUS(bc_io_write_vtk_polylines("/nonexistent-dir/x.vtk", &p), BC_ERR_IO);
    CHECK_MESSAGE("cannot open");
    CHECK_STATUS(bc_io_write_vtu_polylines("/nonexistent-dir/x.vtu", &p), BC_ERR_IO);
    CHECK_MESSAGE("cannot open");
    CHECK_STATUS(bc_io_write_vtk_polylines("", &p), BC_ERR_INVALID);
    CHECK_STATUS(bc_io_write_vtk_polylines(g_path, NULL), BC_ERR_INVALID);
}

/* The XML form and the collection: the structure ParaView's and meshio's readers expect. */
static void test_vtu_pvd(void)
{
    const double xyz[] = {0, 0, 0, 0.1, 0, 0, 0.2, 0.05, 0};
    const int counts[] = {3};
    const double s[] = {0, 0.1, 0.2}, k[] = {7.5};
    bc_vtk_polylines p = lines_def("frame 3", 1, counts, xyz, "radius", s, "kappa", k);
    CHECK_OK(bc_io_write_vtu_polylines(g_path, &p));
    char *text = slurp(g_path);
    CHECK(text != NULL);
    if (!text)
        return;
    CHECK(strstr(text, "<!-- frame 3; lengths in mm -->") != NULL);
    CHECK(strstr(text, "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\"") != NULL);
    CHECK(strstr(text, "<Piece NumberOfPoints=\"3\" NumberOfCells=\"2\">") != NULL);
    CHECK(strstr(text, "<PointData Scalars=\"radius\">") != NULL);
    CHECK(strstr(text, "Name=\"connectivity\" format=\"ascii\">\n0 1\n1 2\n") != NULL);
    CHECK(strstr(text, "Name=\"offsets\" format=\"ascii\">\n2\n4\n") != NULL);
    CHECK(strstr(text, "Name=\"types\" format=\"ascii\">\n3\n3\n") != NULL);
    CHECK(strstr(text, "\n200 50 0\n") != NULL); /* 0.2 m, 0.05 m in mm */
    CHECK(strstr(text, "Name=\"kappa\" format=\"ascii\">\n7.5\n7.5\n") != NULL);
    const char *files[2] = {"a/f0.vtu", "a/f1.vtu"};
    const double t[2] = {0, 0.25};
    CHECK_OK(bc_io_write_pvd(g_path, 2, files, t));
    text = slurp(g_path);
    CHECK(text && strstr(text, "<VTKFile type=\"Collection\"") != NULL);
    CHECK(text &&
          strstr(text, "<DataSet timestep=\"0.25\" part=\"0\" file=\"a/f1.vtu\"/>") != NULL);
    const char *bad[1] = {"a<b.vtu"};
    CHECK_STATUS(bc_io_write_pvd(g_path, 1, bad, t), BC_ERR_INVALID);
    CHECK_MESSAGE("XML escapes");
    bc_vtk_polylines q = p;
    q.title = "a -- b";
    CHECK_STATUS(bc_io_write_vtu_polylines(g_path, &q), BC_ERR_INVALID);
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
    RUN(test_vtu_pvd);
    RUN(test_rod_units);
    remove(g_path);
    return test_summary();
}
