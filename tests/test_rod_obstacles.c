/* Rigid obstacles in the rod engine (rod.h's bc_rod_obstacle): a sphere under a cantilever's
 * tip against the propped cantilever of linear beam theory, a coiling rod confined in a
 * cylinder (the overlap the penalty's, scaling as 1/k), a hanging rod pushed aside by a post
 * (the forces' balance), the exact Hessian against central differences of the gradient, and
 * the refusals. */
#include "bubblecast/rod.h"
#include "rod/rod_internal.h"
#include "rod_hessian_fd.h"
#include "test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The non-dimensional cantilever: L = 1, B = 1, along +x, clamped, gravity -y. */
static bc_rod_def cantilever(int n, int planar)
{
    bc_rod_def d = bc_rod_def_default();
    d.length = 1;
    d.segments = n;
    d.bending_stiffness = 1;
    d.gravity[0] = 0, d.gravity[1] = -1, d.gravity[2] = 0;
    d.tangent[0] = 1, d.tangent[1] = 0, d.tangent[2] = 0;
    d.normal[0] = 0, d.normal[1] = 1, d.normal[2] = 0;
    d.planar = planar;
    d.tube_radius = 0.01;
    d.tolerance = 1e-10;
    return d;
}

/* A cantilever under its weight w (w L^3 / B = 0.01: the linear beam's range) whose tip rests
 * on a sphere's top, at its rest height (1e-7 L below: no node at the penalty's onset at
 * rest): a propped cantilever, whose support takes 3 w L / 8 (linear beam theory: a clamped
 * beam under a uniform load w, simply supported at its end), to the beam's deflection
 * (w L^4 / 8 B = 1.25e-3 L), the discretisation and the contact's place on the sphere: 3.2e-5
 * seen, 1e-3 allowed. The clamp takes the rest, 5 w L / 8. */
static void test_propped_on_sphere(void)
{
    for (int planar = 0; planar < 2; planar++) {
        bc_rod_def d = cantilever(100, planar);
        double w = 0.01, a = d.tube_radius, Rs = 0.05;
        d.weight_per_length = w;
        d.obstacles = 1;
        d.obstacle[0].kind = BC_ROD_SPHERE;
        d.obstacle[0].center[0] = 1.0;
        d.obstacle[0].center[1] = -(Rs + a) - 1e-7;
        d.obstacle[0].radius = Rs;
        d.obstacle[0].stiffness = NAN;
        bc_rod *r = NULL;
        CHECK_OK(bc_rod_create(&d, &r));
        bc_rod_point p;
        CHECK_OK(bc_rod_solve(r, 0, &p, NULL));
        double F[3];
        int c = 0;
        CHECK_OK(bc_rod_obstacle_force(r, 0, F, &c));
        printf("  %s: the sphere carries %.6f w L (3/8 = 0.375), %d node(s); the clamp %.6f\n",
               planar ? "planar" : "3D", -F[1] / w, c, p.reaction[1] / w);
        CHECK_REL(-F[1], 0.375 * w, 1e-3); /* 3.2e-5 seen */
        CHECK(c >= 1 && c <= 2);
        /* the balance: the clamp, the sphere's push and the weight */
        CHECK_ABS(p.reaction[1] - F[1] - w, 0, 1e-8 * w);
        CHECK_ABS(F[0], 0, 2e-2 * w);
        CHECK(p.converged && p.stable);
        /* the point's own balance counts the obstacle's push */
        CHECK(p.force_balance < 1e-8 && p.moment_balance < 1e-8);
        bc_rod_destroy(r);
    }
}

/* The same rod clamped pointing down, with a natural curvature kappa_n L = 20 that coils it
 * (coils of diameter 2 / kappa_n = 0.1 L) inside a vertical cylinder of radius 0.03 L around
 * the clamp: every node stays within R - a of the axis but for the penalty's overlap, force
 * over stiffness, which a hundred times the stiffness makes a hundred times smaller; without
 * the cylinder the coil reaches 0.1 L. */
static void test_confined_in_cylinder(void)
{
    bc_rod_def d = cantilever(100, 0);
    d.tangent[0] = 0, d.tangent[1] = -1;
    d.normal[0] = 1, d.normal[1] = 0;
    d.weight_per_length = 1;
    d.bend_angle = 0.01;
    double a = d.tube_radius, Rc = 0.03, overlap[2] = {0, 0};
    for (int run = 0; run < 3; run++) {
        d.obstacles = run > 0;
        d.obstacle[0].kind = BC_ROD_CYLINDER_INSIDE;
        memset(d.obstacle[0].center, 0, sizeof d.obstacle[0].center);
        d.obstacle[0].axis[0] = 0, d.obstacle[0].axis[1] = 1, d.obstacle[0].axis[2] = 0;
        d.obstacle[0].radius = Rc;
        d.obstacle[0].stiffness = run == 2 ? 1e8 : NAN; /* the default: 1e6 B / L^3 */
        bc_rod *r = NULL;
        CHECK_OK(bc_rod_create(&d, &r));
        bc_rod_point p;
        int s = bc_rod_solve(r, 20.0, &p, NULL);
        if (s)
            fprintf(stderr, "  %s\n", bc_last_error());
        CHECK_OK(s);
        double xyz[3 * 101], rho = 0;
        CHECK_OK(bc_rod_centerline(r, xyz, 101));
        for (int j = 0; j <= 100; j++)
            rho = fmax(rho, hypot(xyz[3 * j], xyz[3 * j + 2]));
        int c = 0;
        double F[3] = {0, 0, 0};
        if (run > 0) {
            CHECK_OK(bc_rod_obstacle_force(r, 0, F, &c));
            overlap[run - 1] = rho - (Rc - a);
            CHECK(c > 0);
        } else {
            CHECK(rho > 0.05);
        }
        printf("  %s: the farthest node %.6f L from the axis (R - a = %.3f), %d node(s) "
               "pressing\n",
               run == 0 ? "without the cylinder" : run == 1 ? "inside, k = 1e6 B/L^3"
                                                            : "inside, k = 1e8 B/L^3",
               rho, Rc - a, c);
        bc_rod_destroy(r);
    }
    CHECK(overlap[0] > 0 && overlap[0] < 1e-3);
    CHECK_REL(overlap[1], overlap[0] / 100, 0.3);
}

/* A rod hanging from its clamp over a horizontal cylinder (a post across its way, the rod
 * pushed aside by it): no node inside R + a; the post's push balances the clamp's lateral
 * reaction. */
static void test_over_a_post(void)
{
    bc_rod_def d = cantilever(100, 1);
    d.tangent[0] = 0, d.tangent[1] = -1;
    d.normal[0] = 1, d.normal[1] = 0;
    d.weight_per_length = 10;
    double a = d.tube_radius, Rp = 0.05;
    d.obstacles = 1;
    d.obstacle[0].kind = BC_ROD_CYLINDER_OUTSIDE;
    /* the post's axis along z, its surface 0.02 L to the side of the straight rod, so that
     * the rod, bent towards +x, meets it on its way */
    d.obstacle[0].center[0] = Rp + a + 0.02;
    d.obstacle[0].center[1] = -0.5;
    d.obstacle[0].axis[2] = 1;
    d.obstacle[0].radius = Rp;
    d.obstacle[0].stiffness = NAN;
    bc_rod *r = NULL;
    CHECK_OK(bc_rod_create(&d, &r));
    bc_rod_point p;
    CHECK_OK(bc_rod_solve(r, 4.0, &p, NULL));
    double xyz[3 * 101], gap = INFINITY;
    CHECK_OK(bc_rod_centerline(r, xyz, 101));
    for (int j = 0; j <= 100; j++)
        gap = fmin(gap, hypot(xyz[3 * j] - d.obstacle[0].center[0],
                              xyz[3 * j + 1] - d.obstacle[0].center[1]) -
                            (Rp + a));
    double F[3];
    int c = 0;
    CHECK_OK(bc_rod_obstacle_force(r, 0, F, &c));
    printf("  over the post: the nearest node %.2e L outside R + a, %d pressing, the post "
           "pushed by (%.4f, %.4f) w L\n",
           gap, c, F[0] / 10, F[1] / 10);
    CHECK(c > 0 && gap > -1e-5);
    CHECK(F[0] > 0);
    /* the clamp's reaction, the post's push on the rod (-F) and the weight balance */
    CHECK_ABS(p.reaction[0] - F[0], 0, 1e-8 * 10);
    CHECK_ABS(p.reaction[1] - F[1] - 10, 0, 1e-8 * 10);
    CHECK(p.converged);
    bc_rod_destroy(r);
}

/* The obstacles' exact Hessian against central differences of the gradient (1e-6 steps),
 * off equilibrium, with a sphere and a cylinder each overlapping one node by about 0.01 L
 * (deep in the penalty's quadratic range, a soft penalty so that the differences' round-off
 * stays small), in 3D and planar. */
static void test_hessian_fd(void)
{
    for (int planar = 0; planar < 2; planar++) {
        bc_rod_def d = cantilever(6, planar);
        d.tube_radius = 0.02;
        d.stretch_stiffness = 50;
        d.shear_stiffness = 20;
        d.weight_per_length = 1;
        d.obstacles = 2;
        d.obstacle[0].kind = BC_ROD_SPHERE;
        d.obstacle[0].center[0] = 0.5;
        d.obstacle[0].center[1] = -0.06;
        d.obstacle[0].radius = 0.05;
        d.obstacle[0].stiffness = 30;
        d.obstacle[1].kind = BC_ROD_CYLINDER_OUTSIDE;
        d.obstacle[1].center[0] = 5.0 / 6.0;
        d.obstacle[1].center[1] = 0.05;
        d.obstacle[1].axis[0] = 0.3, d.obstacle[1].axis[2] = 1; /* tilted: P is not diagonal */
        d.obstacle[1].radius = 0.04;
        d.obstacle[1].stiffness = 30;
        d.obstacle[0].friction = d.obstacle[1].friction = 0.4;
        bc_rod *r = NULL;
        CHECK_OK(bc_rod_create(&d, &r));
        if (!r)
            return;
        /* with friction anchored at the start (the slip of the offset, 3e-3 L, beyond eps:
         * its Hessian mu lambda (P - uh uh^T) / |u|); both obstacles pressed by one node
         * each, at the offset state */
        CHECK_OK(bc_rod_friction_anchor(r, 1));
        double hmax = 0, err = rod_hessian_fd_error(r, 0.003, &hmax);
        int c0 = 0, c1 = 0;
        CHECK_OK(bc_rod_obstacle_force(r, 0, NULL, &c0));
        CHECK_OK(bc_rod_obstacle_force(r, 1, NULL, &c1));
        CHECK(c0 == 1 && c1 == 1);
        printf("  Hessian with obstacles, %s: |H - sym(dg/dq)| = %.2e of max|H| = %.3g\n",
               planar ? "planar" : "3D", err, hmax);
        CHECK(err <= 1e-6);
        bc_rod_destroy(r);
    }
}

/* Coulomb friction, lagged (rod.h's bc_rod_friction_anchor): the propped cantilever of
 * test_propped_on_sphere, its tip on a sphere with mu = 0.5 (normal force lambda = 3 w L / 8),
 * anchored there, then pushed sideways (along z) at its tip by F. Below mu lambda it sticks:
 * the tip moves by less than the regularisation eps = 1e-6 L where without friction it would
 * move F L^3 / (3 B); above, it slides until the cantilever's lateral stiffness k = 3 B / L^3
 * takes what friction does not, helped by the sphere's slope under the displaced tip (the
 * normal force's share lambda z / (R + a)): z = (F - mu lambda) / (k - lambda / (R + a)). */
static void test_friction_sticks_then_slides(void)
{
    bc_rod_def d = cantilever(100, 0);
    double w = 0.01, a = d.tube_radius, Rs = 0.05, mu = 0.5;
    d.weight_per_length = w;
    d.obstacles = 1;
    d.obstacle[0].kind = BC_ROD_SPHERE;
    d.obstacle[0].center[0] = 1.0;
    d.obstacle[0].center[1] = -(Rs + a) - 1e-7;
    d.obstacle[0].radius = Rs;
    d.obstacle[0].friction = mu;
    d.param = BC_ROD_PARAM_END_FORCE;
    d.param_direction[0] = 0, d.param_direction[1] = 0, d.param_direction[2] = 1;
    double lam = 0.375 * w, muL = mu * lam;
    static const double push[4] = {0.5, 0.9, 1.5, 2.0}; /* F / (mu lambda) */
    for (int k = 0; k < 4; k++) {
        bc_rod *r = NULL;
        CHECK_OK(bc_rod_create(&d, &r));
        bc_rod_point p;
        CHECK_OK(bc_rod_solve(r, 0, &p, NULL)); /* resting on the sphere */
        double F0[3];
        CHECK_OK(bc_rod_obstacle_force(r, 0, F0, NULL));
        CHECK_OK(bc_rod_friction_anchor(r, 1));
        double F = push[k] * muL;
        /* lambda held at the anchor's, then updated once at the pushed state */
        int s = bc_rod_solve(r, F, &p, NULL);
        if (s == BC_OK && (s = bc_rod_friction_anchor(r, 0)) == BC_OK)
            s = bc_rod_solve(r, F, &p, NULL);
        CHECK_OK(s);
        double z = p.tip[2], free_z = F / 3.0, slide = (F - muL) / (3.0 - lam / (Rs + a));
        printf("  F = %.1f mu lambda: tip z = %.4e L (no friction %.4e; %s %.4e)\n", push[k], z,
               free_z, push[k] < 1 ? "stuck below" : "sliding, (F - mu lambda) / (k - lambda/(R+a)) =",
               push[k] < 1 ? 2e-6 : slide);
        if (push[k] < 1)
            CHECK(fabs(z) < 2e-6);
        else
            CHECK_REL(z, slide, 5e-3);
        CHECK_REL(-F0[1], lam, 1e-3);
        /* the balance counts the friction's force too */
        CHECK(p.force_balance < 1e-7 && p.moment_balance < 1e-7);
        bc_rod_destroy(r);
    }
}

static void test_refusals(void)
{
    bc_rod_def d = cantilever(20, 0);
    bc_rod *r = NULL;
    d.obstacles = 9;
    CHECK_STATUS(bc_rod_create(&d, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("obstacles");
    d.obstacles = 1;
    d.obstacle[0].kind = 3;
    d.obstacle[0].radius = 0.1;
    d.obstacle[0].stiffness = NAN;
    CHECK_STATUS(bc_rod_create(&d, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("obstacle[0].kind");
    d.obstacle[0].kind = BC_ROD_SPHERE;
    d.obstacle[0].radius = -1;
    CHECK_STATUS(bc_rod_create(&d, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("obstacle[0].radius");
    d.obstacle[0].radius = 0.1;
    d.obstacle[0].kind = BC_ROD_CYLINDER_OUTSIDE;
    memset(d.obstacle[0].axis, 0, sizeof d.obstacle[0].axis);
    CHECK_STATUS(bc_rod_create(&d, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("obstacle[0].axis");
    d.obstacle[0].kind = BC_ROD_CYLINDER_INSIDE;
    d.obstacle[0].axis[1] = 1;
    d.obstacle[0].radius = 0.005; /* narrower than the tube, 0.01 */
    CHECK_STATUS(bc_rod_create(&d, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("wider than itself");
    d.obstacle[0].radius = 0.1;
    d.obstacle[0].center[1] = NAN;
    CHECK_STATUS(bc_rod_create(&d, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("obstacle[0].center");
    CHECK(r == NULL);
}

int main(void)
{
    RUN(test_propped_on_sphere);
    RUN(test_confined_in_cylinder);
    RUN(test_over_a_post);
    RUN(test_hessian_fd);
    RUN(test_friction_sticks_then_slides);
    RUN(test_refusals);
    return test_summary();
}
