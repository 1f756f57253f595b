/* test_forces.c -- the recursive dynamic-static forces (eqs. 36-38) against the
 * global Newton-Euler solve of all bodies at once (tests/newton_euler.c), with the
 * kinematics there from finite differences of the closed forms. */
#include "analytic_ic.h"
#include "newton_euler.h"
#include "sx_test.h"

#include <stdlib.h>

/* The global solve uses second differences at h = 1e-4 (relative error ~1e-8 in the
 * accelerations); forces agree to that relative to the largest joint force. */
#define FORCE_TOL 1e-6
/* The global system is consistent when delta comes from the EOM: its least-squares
 * residual is round-off and FD error only, relative to the largest force. */
#define RESIDUAL_TOL 1e-6

/* loads: 0 the paper's; 1 with gravity, pivot springs and dampers (force mode); 2 the
 * same in motion mode (F from the inverse dynamics against the global solve's F). */
static void check(int units, double slider_mass, double tip, int loads)
{
    sx_case c;
    sx_case_default(&c);
    c.units = units;
    c.pole_length = 0.5;
    c.pole_radius = 0.002;
    c.pole_mass = 1.0;
    c.slider_mass = slider_mass;
    c.slider_force = -40.0;
    c.tip_force_i[0] = -2.0 * tip;
    c.tip_force_i[1] = 1.5 * tip;
    c.tip_force_j[0] = -2.0 * tip;
    c.tip_force_j[1] = -0.5 * tip;
    if (loads) {
        c.gravity[0] = 1.5;
        c.gravity[1] = -9.81;
        c.pivot_stiffness = 4.0;
        c.pivot_free_angle = 2.0;
        c.pivot_damping = 0.7;
    }
    if (loads == 2) {
        c.drive_mode = SX_DRIVE_MOTION;
        c.slider_force = NAN;
        c.theta_stop = 0.5;
        c.theta0 = 3.0;
        c.motion_time = 2.0;
    }
    sx_topology *topo = sx_topology_create(units);
    sx_ic *ic = sx_ic_create(&c, topo);
    sx_eom eom;
    sx_eom_init(&eom, ic);
    sx_analytic_eval *ev = sx_analytic_eval_create(&c, topo); /* the public evaluator */
    double *rec = calloc((size_t)(2 * topo->joint_count), sizeof *rec);
    double *pub = calloc((size_t)(2 * topo->joint_count), sizeof *pub);
    double *glob = calloc((size_t)(2 * topo->joint_count), sizeof *glob);
    for (int k = 1; k < 24; k++) {
        const double theta = 3.14159265358979323846 * k / 24.0;
        const double omega = (k % 3 - 1) * 3.7; /* -3.7, 0, 3.7 */
        sx_ic_eval(ic, theta);
        /* motion mode: any delta, and the F that realises it */
        const double delta = loads == 2 ? 7.0 * (k % 5 - 2)
                                        : sx_eom_delta(&eom, SX_EOM_IC, 0.0, theta, omega);
        const double drive = loads == 2 ? sx_eom_inverse_drive(&eom, 0.0, theta, omega, delta)
                                        : c.slider_force;
        double prism = 0.0, resid = 0.0, prism_g = 0.0, drive_g = 0.0;
        sx_status st = sx_forces_eval(ic, omega, delta, drive, rec, &prism, &resid);
        sx_test_true(st == SX_OK, "N=%d theta=%g forces status", units, theta);
        double norm = sx_test_newton_euler_at(&c, topo, 0.0, theta, omega, delta, glob, &prism_g,
                                              &drive_g);
        double peak = 0.0;
        for (int j = 0; j < topo->joint_count; j++) {
            peak = fmax(peak, hypot(rec[2 * j], rec[2 * j + 1]));
        }
        sx_test_true(norm >= 0.0 && norm <= RESIDUAL_TOL * peak,
                     "N=%d theta=%g global residual %g vs peak %g", units, theta, norm, peak);
        for (int j = 0; j < 2 * topo->joint_count; j++) {
            sx_test_abs(rec[j], glob[j], FORCE_TOL * peak, "N=%d mK0=%g theta=%g omega=%g %s_f%c",
                        units, slider_mass, theta, omega, topo->joints[j / 2].name,
                        j % 2 ? 'y' : 'x');
        }
        sx_test_abs(prism, prism_g, FORCE_TOL * peak, "N=%d theta=%g prism_x", units, theta);
        sx_test_abs(drive, drive_g, FORCE_TOL * peak, "N=%d loads %d theta=%g drive force", units,
                    loads, theta);
        sx_test_true(sx_analytic_drive_force(ev, 0.0, theta, omega, delta) == drive,
                     "N=%d theta=%g public drive force", units, theta);
        /* the public evaluator (audit, probe) against the global solve too */
        double prism_p = 0.0;
        sx_test_true((loads == 2 || sx_analytic_delta(ev, SX_EOM_IC, theta, omega) == delta) &&
                         sx_analytic_forces(ev, theta, omega, delta, pub, &prism_p, NULL) == SX_OK,
                     "N=%d theta=%g public evaluator", units, theta);
        for (int j = 0; j < 2 * topo->joint_count; j++) {
            sx_test_abs(pub[j], glob[j], FORCE_TOL * peak, "N=%d theta=%g public %s_f%c", units,
                        theta, topo->joints[j / 2].name, j % 2 ? 'y' : 'x');
        }
        sx_test_abs(prism_p, prism_g, FORCE_TOL * peak, "N=%d theta=%g public prism_x", units,
                    theta);
        /* K0's own equation closes when delta is the EOM's */
        sx_test_abs(resid, 0.0, 1e-10 * peak, "N=%d theta=%g K0 residual", units, theta);
    }
    free(rec);
    free(pub);
    free(glob);
    sx_analytic_eval_destroy(ev);
    sx_ic_destroy(ic);
    sx_topology_destroy(topo);
}

/* Near the singular ends the unit systems are refused, elsewhere solved. */
static void check_singular(void)
{
    sx_case c;
    sx_case_default(&c);
    c.units = 4;
    c.pole_length = 0.5;
    c.pole_radius = 0.002;
    c.pole_mass = 1.0;
    c.slider_force = -40.0;
    sx_topology *topo = sx_topology_create(c.units);
    sx_ic *ic = sx_ic_create(&c, topo);
    double f[24], prism, resid;
    const double pi = 3.14159265358979323846;
    const double ok_angles[] = {1e-6, 0.01, 1.0, pi - 0.01, pi - 1e-6};
    for (int i = 0; i < 5; i++) {
        sx_ic_eval(ic, ok_angles[i]);
        sx_test_true(sx_forces_eval(ic, 0.0, 0.0, -40.0, f, &prism, &resid) == SX_OK,
                     "theta = %.17g solvable", ok_angles[i]);
    }
    const double bad_angles[] = {0.0, 1e-15, pi};
    for (int i = 0; i < 3; i++) {
        sx_ic_eval(ic, bad_angles[i]);
        sx_test_true(sx_forces_eval(ic, 0.0, 0.0, -40.0, f, &prism, &resid) == SX_ERR_SINGULAR,
                     "theta = %.17g refused as singular", bad_angles[i]);
    }
    sx_ic_destroy(ic);
    sx_topology_destroy(topo);
}

int main(void)
{
    check_singular();
    for (int units = 1; units <= 6; units++) {
        check(units, 0.0, 0.0, 0);
        check(units, 0.5, 1.0, 0);
        check(units, 0.5, 1.0, 1);
        check(units, 0.0, 1.0, 2);
        check(units, 0.5, 0.0, 2);
    }
    return sx_test_summary("test_forces");
}
