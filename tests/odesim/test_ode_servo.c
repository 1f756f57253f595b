/* test_ode_servo.c -- motion mode of a scissor case on the linkage's ODE world: K0's servo
 * (the slider's motor for a massive K0, the second direction of the massless K0's guide row
 * otherwise; target K0's height at theta_1(t + dt) from the closed-form position analysis,
 * sx_scissor_linkage_poses) against the general IC solver's inverse dynamics of the same
 * linkage (sx_linkage_solve, rk8pd at 1e-12; on equal units the closed form to ~1e-13).
 * At dt 2.5e-4, on the common sample rows: theta within 1e-6 rad (the servo holds K0's
 * height; theta carries the joints' slip, O(dt^2)), the drive force (the servo's reaction)
 * within 1e-5 of its peak, every joint force within 1e-5 of the forces' peak. Measured:
 * theta 1.2e-7, 2.0e-7, 6.4e-9, 6.4e-9 rad; drive 7.9e-7, 1.8e-6, 1.1e-7, 1.5e-8; forces
 * 7.9e-7, 1.2e-6, 8.8e-7, 1.3e-8 (the scissor builder on the first two: theta the same,
 * drive 7.3e-7, 1.8e-6, forces 7.3e-7, 1.2e-6). Cases: the paper
 * chain along a cycloid (massless K0), the tapered boom (units of their own) along a
 * quintic, the same with a massive K0, gravity and pivot springs-dampers. The boom's runs were
 * refused before the servo existed (motion mode only on a hinge motor).
 * SX_VALGRIND_SKIP: whole runs, about 4e4 steps. */
#include "mechanism_linkage_scissor.h"
#include "linkage_solver.h"
#include "odesim.h"
#include "sx_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void one_case(const char *name, const char *file, sx_motion_profile profile, double T,
                     int massive)
{
    char path[512], err[SX_ERRLEN] = "";
    snprintf(path, sizeof path, "%s/cases/%s", SX_DATA_DIR, file);
    sx_case *c = calloc(1, sizeof *c);
    sx_status st = sx_case_read(path, c, err, sizeof err);
    sx_test_true(st == SX_OK, "%s: case: %s", name, err);
    if (st != SX_OK) {
        free(c);
        return;
    }
    c->drive_mode = SX_DRIVE_MOTION;
    c->motion_profile = profile;
    c->motion_time = T;
    c->slider_force = 0.0;
    c->t_end = fmax(c->t_end, T + 1.0);
    if (massive) {
        c->slider_mass = 0.5;
        c->gravity[0] = 2.0;
        c->gravity[1] = -9.81;
        c->pivot_stiffness = 2.0;
        c->pivot_free_angle = 1.0;
        c->pivot_damping = 0.05;
    }
    sx_topology *topo = sx_topology_create(c->units);
    sx_linkage *L = NULL;
    sx_linkage_result *lr = NULL;
    sx_result *ref = sx_result_create(topo), *ode = sx_result_create(topo);
    st = sx_linkage_from_case(c, &L, err, sizeof err);
    if (st == SX_OK) {
        sx_linkage_options lo = sx_linkage_options_default();
        sx_linkage_stats ls;
        st = sx_linkage_solve(L, &lo, &lr, &ls, err, sizeof err);
    }
    if (st == SX_OK)
        st = sx_linkage_scissor_result(c, topo, L, lr, ref, err, sizeof err);
    sx_test_true(st == SX_OK, "%s: reference: %s", name, err);
    sx_odesim_options opt = sx_odesim_default_options();
    opt.dt = 2.5e-4;
    sx_odesim_stats os;
    const sx_status so = sx_odesim_run(c, topo, &opt, ode, &os, err, sizeof err);
    sx_test_true(so == SX_OK, "%s: ode runs in motion mode: %s", name, so == SX_OK ? "" : err);
    if (st == SX_OK && so == SX_OK) {
        double theta = 0.0, drive = 0.0, drive_peak = 0.0, force = 0.0, force_peak = 0.0;
        size_t common = 0;
        for (size_t k = 0, m = 0; k + 1 < ode->rows && m + 1 < ref->rows;) {
            if (fabs(ode->t[k] - ref->t[m]) > 1e-9) {
                if (ode->t[k] < ref->t[m])
                    k++;
                else
                    m++;
                continue;
            }
            common++;
            theta = fmax(theta, fabs(ode->theta[k] - ref->theta[m]));
            drive = fmax(drive, fabs(ode->drive_force[k] - ref->drive_force[m]));
            drive_peak = fmax(drive_peak, fabs(ref->drive_force[m]));
            for (int j = 0; j < topo->joint_count; j++) {
                const double *a = sx_result_force(ode, k, j), *b = sx_result_force(ref, m, j);
                force = fmax(force, hypot(a[0] - b[0], a[1] - b[1]));
                force_peak = fmax(force_peak, hypot(b[0], b[1]));
            }
            k++, m++;
        }
        sx_test_true(common > 100, "%s: %zu common rows", name, common);
        sx_test_true(theta <= 1e-6, "%s: theta within %.3g <= 1e-6 rad", name, theta);
        sx_test_true(drive <= 1e-5 * drive_peak, "%s: drive force within %.3g of its peak %.6g N",
                     name, drive / drive_peak, drive_peak);
        sx_test_true(force <= 1e-5 * force_peak, "%s: joint forces within %.3g of their peak %.6g N",
                     name, force / force_peak, force_peak);
        sx_test_true(os.run.stop_reason == SX_STOP_MOTION_TIME && fabs(os.run.t_stop - T) < 1e-12,
                     "%s: the run ends with the profile at T = %g s (t_stop %.12g)", name, T,
                     os.run.t_stop);
        /* the scissor run's health figures from the linkage's world: i_11's distance from
         * the Y axis (the guide's separation; 0 before they were read), K0's equation */
        sx_test_true(os.max_axis_offset > 0.0 && os.max_axis_offset <= 1e-6,
                     "%s: i_11 within %.3g m of the Y axis (> 0: measured)", name,
                     os.max_axis_offset);
        sx_test_true(!massive || os.run.k0_residual_max <= 1e-6,
                     "%s: K0's equation residual %.3g <= 1e-6 N", name, os.run.k0_residual_max);
        sx_test_true(fabs(os.peak_force_interp) <= 1e-3 * os.run.peak_force,
                     "%s: the peak's interpolation error %.3g within 1e-3 of the peak", name,
                     os.peak_force_interp);
        if (getenv("SX_TEST_VERBOSE") != NULL)
            printf("%s: theta %.2e rad, drive %.2e of %.6g N, forces %.2e of %.6g N, axis offset "
                   "%.2e m, K0 residual %.2e N, peak interp %.2e N\n", name, theta,
                   drive / drive_peak, drive_peak, force / force_peak, force_peak,
                   os.max_axis_offset, os.run.k0_residual_max, os.peak_force_interp);
    }
    sx_result_destroy(ref);
    sx_result_destroy(ode);
    sx_linkage_result_destroy(lr);
    sx_linkage_destroy(L);
    sx_topology_destroy(topo);
    free(c);
}

int main(void)
{
    one_case("paper, cycloid", "paper.ini", SX_MOTION_CYCLOIDAL, 2.675, 0);
    one_case("slider-mass, quintic, gravity, springs", "slider-mass.ini", SX_MOTION_QUINTIC, 2.0, 1);
    one_case("tapered boom, quintic", "tapered-boom.ini", SX_MOTION_QUINTIC, 2.0, 0);
    one_case("tapered boom, massive K0, gravity, springs", "tapered-boom.ini", SX_MOTION_QUINTIC,
             2.0, 1);
    return sx_test_summary("test_ode_servo");
}
