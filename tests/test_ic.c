/* test_ic.c -- influence coefficients against central finite differences of the
 * positions, and positions against docs/model.md's closed forms, for N = 1..8. */
#include "analytic_ic.h"
#include "sx_test.h"

#include <string.h>

/* Central difference step for J = dr/dtheta: truncation ~ l h^2 / 24 ~ 2e-12 m and
 * round-off ~ eps l / h ~ 1e-11 m at h = 1e-5. */
#define FD_STEP 1e-5
/* J and H residual bound, m/rad and m/rad^2, scaled by N (the furthest point's position
 * grows with N l): about 10x the measured 8.3e-12 per unit (round-off dominates). */
#define FD_TOL_PER_UNIT 1e-10
/* Positions agree with the closed forms to a few ulps of N l. */
#define POSITION_TOL_PER_UNIT 1e-15

static double max_fd_residual = 0.0;

static void check_units(int units)
{
    sx_case c;
    sx_case_default(&c);
    c.units = units;
    c.pole_length = 0.5;
    c.pole_radius = 0.002;
    c.pole_mass = 1.0;
    sx_topology *topo = sx_topology_create(units);
    sx_ic *ic = sx_ic_create(&c, topo);
    sx_ic *ip = sx_ic_create(&c, topo);
    sx_ic *im = sx_ic_create(&c, topo);
    const double tol = FD_TOL_PER_UNIT * units;
    for (int k = 1; k < 64; k++) {
        const double theta = 3.14159265358979323846 * k / 64.0;
        sx_ic_eval(ic, theta);
        sx_ic_eval(ip, theta + FD_STEP);
        sx_ic_eval(im, theta - FD_STEP);
        for (int p = 0; p < topo->point_count; p++) {
            double ref[2];
            sx_reference_point(&c, topo, theta, p, ref);
            for (int d = 0; d < 2; d++) {
                sx_test_abs(ic->point[p].r[d], ref[d], POSITION_TOL_PER_UNIT * units * 4,
                            "N=%d theta=%g %s r[%d] vs closed form", units, theta,
                            topo->points[p].name, d);
                double j_fd = (ip->point[p].r[d] - im->point[p].r[d]) / (2 * FD_STEP);
                double h_fd = (ip->point[p].J[d] - im->point[p].J[d]) / (2 * FD_STEP);
                sx_test_abs(ic->point[p].J[d], j_fd, tol, "N=%d theta=%g %s J[%d] vs FD", units,
                            theta, topo->points[p].name, d);
                sx_test_abs(ic->point[p].H[d], h_fd, tol, "N=%d theta=%g %s H[%d] vs FD", units,
                            theta, topo->points[p].name, d);
                double res = fmax(fabs(ic->point[p].J[d] - j_fd), fabs(ic->point[p].H[d] - h_fd));
                max_fd_residual = fmax(max_fd_residual, res);
            }
        }
        for (int q = 0; q < topo->pole_count; q++) {
            const sx_pole *pole = &topo->poles[q];
            double g_fd = (ip->angle[q].phi - im->angle[q].phi) / (2 * FD_STEP);
            double h_fd = (ip->angle[q].G - im->angle[q].G) / (2 * FD_STEP);
            sx_test_abs(ic->angle[q].phi, sx_reference_pole_angle(pole, theta), 1e-15,
                        "N=%d %s angle", units, pole->name);
            sx_test_abs(ic->angle[q].G, g_fd, 1e-9, "N=%d %s G vs FD", units, pole->name);
            sx_test_abs(ic->angle[q].H, h_fd, 1e-9, "N=%d %s H_phi vs FD", units, pole->name);
            /* the pole's end points are l apart along its direction */
            const double *a = ic->point[pole->start].r, *b = ic->point[pole->end].r;
            sx_test_rel(hypot(b[0] - a[0], b[1] - a[1]), c.pole_length, 1e-14, "N=%d %s length",
                        units, pole->name);
            sx_test_abs(atan2(b[1] - a[1], b[0] - a[0]), ic->angle[q].phi, 1e-14,
                        "N=%d %s direction", units, pole->name);
        }
        /* a shared hinge computed from both units' frames is the same point */
        for (int t = 1; t < units; t++) {
            sx_ic_vec right_top, left_top, right_bottom, left_bottom;
            sx_ic_unit_point(ic, t, 3, &right_top);      /* i_t2 of unit t */
            sx_ic_unit_point(ic, t + 1, 1, &left_top);   /* i_(t+1)1 */
            sx_ic_unit_point(ic, t, 4, &right_bottom);   /* j_t2 */
            sx_ic_unit_point(ic, t + 1, 0, &left_bottom); /* j_(t+1)1 */
            for (int d = 0; d < 2; d++) {
                sx_test_abs(right_top.J[d], left_top.J[d], 1e-14, "N=%d shared i_%d2 J", units, t);
                sx_test_abs(right_top.H[d], left_top.H[d], 1e-14, "N=%d shared i_%d2 H", units, t);
                sx_test_abs(right_bottom.r[d], left_bottom.r[d], 1e-14, "N=%d shared j_%d2", units,
                            t);
                sx_test_abs(right_bottom.H[d], left_bottom.H[d], 1e-14, "N=%d shared j_%d2 H",
                            units, t);
            }
        }
    }
    sx_ic_destroy(ic);
    sx_ic_destroy(ip);
    sx_ic_destroy(im);
    sx_topology_destroy(topo);
}

int main(void)
{
    for (int units = 1; units <= 8; units++) {
        check_units(units);
    }
    printf("largest IC finite-difference residual: %.3g\n", max_fd_residual);
    return sx_test_summary("test_ic");
}
