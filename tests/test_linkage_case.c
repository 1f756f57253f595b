/* test_linkage_case.c -- a scissor case through the general IC solver the way
 * `scissor-xval linkage CASE.ini` runs it: sx_linkage_from_case, sx_linkage_solve,
 * sx_linkage_scissor_result.
 * - Equal units, every shipped case: against the closed form (analytic/): the same rows
 *   and times, theta within 1e-11 rad, every hinge force within 1e-10 of the peak, the
 *   hinges, prism_x, drive_force and the base wrench (the targets).
 * - Units of their own (tapered boom, arch): the energy balance from the written hinges
 *   alone (each pole's kinetic energy from its two ends' velocities: a uniform rod, its
 *   centre of mass at the middle; the drive's work F (y_i11 - y_i11(0)) for a constant
 *   F), and the unit angles against the geometry derived by hand (arch: eqs. 4-7 keep
 *   every theta_t = theta_1; tapered: l_t sin(theta_t/2) is the same for every unit, and
 *   its time derivative l_t cos(theta_t/2) omega_t too).
 * SX_VALGRIND_SKIP: thirteen full runs of both solvers (~2 s natively); scripts/valgrind
 * runs `scissor-xval linkage` on the tapered boom instead (the same path, one run). */
#include "analytic.h"
#include "mechanism_linkage_scissor.h"
#include "linkage_solver.h"
#include "mechanism.h"
#include "sx_test.h"
#include "sx_test_case.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define THETA_TOL 1e-11 /* rad */
#define FORCE_TOL 1e-10 /* of the peak hinge force */

static sx_result *run_linkage(const sx_case *c, const sx_topology *topo, sx_linkage_stats *stats,
                              const char *file)
{
    char err[SX_ERRLEN] = "";
    sx_linkage *L = NULL;
    sx_status st = sx_linkage_from_case(c, &L, err, sizeof err);
    sx_test_true(st == SX_OK, "%s: built: %s", file, err);
    sx_linkage_result *lr = NULL;
    if (st == SX_OK) {
        st = sx_linkage_solve(L, NULL, &lr, stats, err, sizeof err);
        sx_test_true(st == SX_OK, "%s: solved: %s", file, err);
    }
    sx_result *res = sx_result_create(topo);
    if (st == SX_OK) {
        st = sx_linkage_scissor_result(c, topo, L, lr, res, err, sizeof err);
        sx_test_true(st == SX_OK, "%s: mapped: %s", file, err);
    }
    sx_linkage_result_destroy(lr);
    sx_linkage_destroy(L);
    if (st != SX_OK) {
        sx_result_destroy(res);
        return NULL;
    }
    return res;
}

/* The case on a 5 ms sample grid (both solvers: the same adaptive steps, a fifth of the
 * rows to evaluate; measured on the 1 ms grid: the same agreement). */
static void load_coarse(const char *file, sx_case *c)
{
    sx_test_load_case(file, c);
    c->sample_interval = 0.005;
    char err[SX_ERRLEN] = "";
    sx_test_true(sx_case_validate(c, err, sizeof err) == SX_OK, "%s on 5 ms: %s", file, err);
}

static void against_closed_form(const char *file)
{
    sx_case *c = malloc(sizeof *c);
    load_coarse(file, c);
    sx_topology *topo = sx_topology_create(c->units);
    sx_result *ref = sx_result_create(topo);
    sx_analytic_options aopt = sx_analytic_default_options(c);
    sx_analytic_stats astats;
    char err[SX_ERRLEN] = "";
    sx_test_true(sx_analytic_run(c, topo, &aopt, ref, &astats, err, sizeof err) == SX_OK,
                 "%s: analytic: %s", file, err);
    sx_linkage_stats stats;
    sx_result *res = run_linkage(c, topo, &stats, file);
    if (res != NULL) {
        sx_test_true(res->rows == ref->rows && res->unit_angles == 0, "%s: %zu rows (closed form "
                     "%zu), no unit columns", file, res->rows, ref->rows);
        sx_test_true(stats.stop_reason == astats.run.stop_reason, "%s: the same stop reason", file);
        const size_t rows = res->rows < ref->rows ? res->rows : ref->rows;
        double theta = 0, omega = 0, force = 0, hinge = 0, prism = 0, drive = 0, base = 0;
        int times = 1;
        for (size_t k = 0; k < rows; k++) {
            times &= res->t[k] == ref->t[k] || k + 1 == rows;
            theta = fmax(theta, fabs(res->theta[k] - ref->theta[k]));
            omega = fmax(omega, fabs(res->omega[k] - ref->omega[k]));
            for (int j = 0; j < topo->joint_count; j++) {
                const double *f = sx_result_force(res, k, j), *g = sx_result_force(ref, k, j);
                force = fmax(force, hypot(f[0] - g[0], f[1] - g[1]));
            }
            for (int p = 0; p < topo->point_count; p++) {
                const double *h = sx_result_hinge(res, k, p), *g = sx_result_hinge(ref, k, p);
                hinge = fmax(hinge, hypot(h[SX_HX] - g[SX_HX], h[SX_HY] - g[SX_HY]));
            }
            prism = fmax(prism, fabs(res->prism_x[k] - ref->prism_x[k]));
            drive = fmax(drive, fabs(res->drive_force[k] - ref->drive_force[k]));
            const double *b = sx_result_base(res, k), *bg = sx_result_base(ref, k);
            base = fmax(base, hypot(b[0] - bg[0], b[1] - bg[1]));
        }
        const double peak = astats.run.peak_force;
        sx_test_true(times, "%s: the same sample times", file);
        sx_test_abs(res->t[rows - 1], ref->t[rows - 1], 1e-12, "%s: stop time (s)", file);
        sx_test_abs(theta, 0.0, THETA_TOL, "%s: theta vs the closed form (rad)", file);
        sx_test_abs(force / peak, 0.0, FORCE_TOL, "%s: hinge forces vs the closed form / peak",
                    file);
        sx_test_abs(prism / peak, 0.0, FORCE_TOL, "%s: prism_x / peak", file);
        sx_test_abs(base / peak, 0.0, FORCE_TOL, "%s: base force / peak", file);
        sx_test_abs(drive / peak, 0.0, FORCE_TOL, "%s: drive_force / peak", file);
        sx_test_abs(hinge, 0.0, 1e-11 * c->pole_length * c->units, "%s: hinge positions (m)",
                    file);
        printf("%s: theta %.2g rad, omega %.2g rad/s, hinge forces %.2g, prism_x %.2g, drive "
               "%.2g, base %.2g of the peak %.6g N, hinges %.2g m\n",
               file, theta, omega, force / peak, prism / peak, drive / peak, base / peak, peak,
               hinge);
    }
    sx_result_destroy(res);
    sx_result_destroy(ref);
    sx_topology_destroy(topo);
    free(c);
}

/* Kinetic energy from the hinges: a uniform rod moves with its ends (centre of mass at
 * the middle, v_c = (v_1 + v_2)/2, spin = (r_2 - r_1) x (v_2 - v_1) / L^2). */
static double kinetic_energy(const sx_case *c, const sx_topology *topo, const sx_result *r,
                             size_t k)
{
    double T = 0.0;
    for (int t = 1; t <= c->units; t++) {
        sx_unit_geometry g;
        sx_case_unit(c, t, &g);
        for (int f = 0; f < 2; f++) {
            const sx_pole *pole = &topo->poles[sx_pole_index(t, (sx_pole_family)f)];
            const double *s = sx_result_hinge(r, k, pole->start), *e = sx_result_hinge(r, k, pole->end);
            const double m = f ? g.b_mass : g.a_mass, I = f ? g.b_inertia : g.a_inertia;
            const double L = f ? g.b_length : g.a_length;
            const double vx = 0.5 * (s[SX_HVX] + e[SX_HVX]), vy = 0.5 * (s[SX_HVY] + e[SX_HVY]);
            const double spin = ((e[SX_HX] - s[SX_HX]) * (e[SX_HVY] - s[SX_HVY]) -
                                 (e[SX_HY] - s[SX_HY]) * (e[SX_HVX] - s[SX_HVX])) / (L * L);
            T += 0.5 * m * (vx * vx + vy * vy) + 0.5 * I * spin * spin;
        }
    }
    const double *k0 = sx_result_hinge(r, k, sx_point_top(c->units, 0));
    return T + 0.5 * c->slider_mass * (k0[SX_HVX] * k0[SX_HVX] + k0[SX_HVY] * k0[SX_HVY]);
}

/* The energy balance from the written hinges and angles alone: kinetic energy, gravity's
 * potential (-m g . r of every rod's middle and of K0 at i_11), the pivot springs'
 * k (theta_t - free)^2 / 2, minus the work of the constant drive force and tip loads.
 * Returns max |E(t) - E(0)|, *scale the largest term. No dampers. */
static double energy_drift(const sx_case *c, const sx_topology *topo, const sx_result *r,
                           double *scale)
{
    const int N = c->units, i11 = sx_point_top(N, 0);
    const int tips[2] = {sx_point_top(N, N), sx_point_bottom(N, N)};
    const double *tip_force[2] = {c->tip_force_i, c->tip_force_j};
    double e0 = 0.0, drift = 0.0;
    *scale = 0.0;
    for (size_t k = 0; k < r->rows; k++) {
        const double T = kinetic_energy(c, topo, r, k);
        double V = 0.0, W = c->slider_force * (sx_result_hinge(r, k, i11)[SX_HY] -
                                               sx_result_hinge(r, 0, i11)[SX_HY]);
        for (int t = 1; t <= N; t++) {
            sx_unit_geometry g;
            sx_case_unit(c, t, &g);
            for (int f = 0; f < 2; f++) {
                const sx_pole *pole = &topo->poles[sx_pole_index(t, (sx_pole_family)f)];
                const double *a = sx_result_hinge(r, k, pole->start);
                const double *b = sx_result_hinge(r, k, pole->end);
                V -= (f ? g.b_mass : g.a_mass) * (c->gravity[0] * 0.5 * (a[SX_HX] + b[SX_HX]) +
                                                  c->gravity[1] * 0.5 * (a[SX_HY] + b[SX_HY]));
            }
            const double th = t == 1 ? r->theta[k] : sx_result_unit_angle(r, k, t)[0];
            V += 0.5 * c->pivot_stiffness * (th - c->pivot_free_angle) * (th - c->pivot_free_angle);
        }
        const double *k0 = sx_result_hinge(r, k, i11);
        V -= c->slider_mass * (c->gravity[0] * k0[SX_HX] + c->gravity[1] * k0[SX_HY]);
        for (int q = 0; q < 2; q++) {
            const double *p = sx_result_hinge(r, k, tips[q]), *p0 = sx_result_hinge(r, 0, tips[q]);
            W += tip_force[q][0] * (p[SX_HX] - p0[SX_HX]) + tip_force[q][1] * (p[SX_HY] - p0[SX_HY]);
        }
        const double E = T + V - W;
        if (k == 0) {
            e0 = E;
        }
        drift = fmax(drift, fabs(E - e0));
        *scale = fmax(*scale, fmax(T, fmax(fabs(W), fabs(V))));
    }
    return drift;
}

static void units_of_their_own(const char *file, const char *text, int equal_angles)
{
    sx_case *c = malloc(sizeof *c);
    if (text == NULL) {
        load_coarse(file, c);
    } else {
        char err[SX_ERRLEN] = "";
        sx_test_true(sx_case_parse_text(file, text, strlen(text), c, err, sizeof err) == SX_OK,
                     "%s: %s", file, err);
    }
    sx_topology *topo = sx_topology_create(c->units);
    sx_linkage_stats stats;
    sx_result *res = run_linkage(c, topo, &stats, file);
    if (res == NULL) {
        sx_topology_destroy(topo);
        free(c);
        return;
    }
    const size_t last = res->rows - 1;
    sx_test_true(res->unit_angles == 1, "%s: unit angles kept", file);
    if (stats.stop_reason == SX_STOP_THETA) {
        sx_test_abs(res->theta[last], c->theta_stop, 1e-12, "%s: the stop row at theta_stop",
                    file);
    } else {
        sx_test_true(text != NULL && res->t[last] == c->t_end, "%s: ran to t_end", file);
    }
    double work_max = 0.0;
    const double resid = energy_drift(c, topo, res, &work_max);
    sx_test_true(work_max > 1.0, "%s: the loads do work (%g J)", file, work_max);
    sx_test_abs(resid / work_max, 0.0, 1e-10, "%s: energy balance from the hinges / work", file);
    /* the angles */
    double angle = 0.0, rate = 0.0;
    for (size_t k = 0; k < res->rows; k++) {
        for (int t = 2; t <= c->units; t++) {
            const double *u = sx_result_unit_angle(res, k, t);
            if (equal_angles) {
                angle = fmax(angle, fabs(u[0] - res->theta[k]));
                rate = fmax(rate, fabs(u[1] - res->omega[k]));
            } else { /* centred poles: the hinge line l_t sin(theta_t/2) is shared */
                sx_unit_geometry g, g1;
                sx_case_unit(c, t, &g);
                sx_case_unit(c, 1, &g1);
                angle = fmax(angle, fabs(g.a_length * sin(0.5 * u[0]) -
                                         g1.a_length * sin(0.5 * res->theta[k])));
                rate = fmax(rate, fabs(g.a_length * cos(0.5 * u[0]) * u[1] -
                                       g1.a_length * cos(0.5 * res->theta[k]) * res->omega[k]));
            }
        }
    }
    double omega_peak = 0.0;
    for (size_t k = 0; k < res->rows; k++) {
        omega_peak = fmax(omega_peak, fabs(res->omega[k]));
    }
    sx_test_abs(angle, 0.0, 1e-12, "%s: unit angles vs the geometry (%s)", file,
                equal_angles ? "theta_t - theta_1, rad" : "hinge lines, m");
    sx_test_abs(rate / omega_peak, 0.0, 1e-12, "%s: unit rates vs the geometry / peak omega", file);
    printf("%s: energy residual %.2g of the work %.6g J (solver's own: %.2g), angles %.2g, rates "
           "%.2g, constraint residual %.2g m, t_stop %.9g s, %zu rows\n",
           file, resid / work_max, work_max, stats.energy_residual, angle, rate / omega_peak,
           stats.max_constraint_residual, stats.t_stop, res->rows);
    sx_result_destroy(res);
    sx_topology_destroy(topo);
    free(c);
}

/* The rows mapped as they come (the command's path without --general-files: the row sink,
 * the run keeping the last row's bodies and points only) against the whole result mapped
 * after the run: the same bits in every array of the scissor result. */
static void streamed_rows(const char *file)
{
    sx_case *c = malloc(sizeof *c);
    load_coarse(file, c);
    sx_topology *topo = sx_topology_create(c->units);
    sx_linkage_stats stats;
    sx_result *whole = run_linkage(c, topo, &stats, file);
    char err[SX_ERRLEN] = "";
    sx_linkage *L = NULL;
    sx_result *streamed = sx_result_create(topo);
    sx_linkage_scissor_sink sink = {0};
    sx_status st = sx_linkage_from_case(c, &L, err, sizeof err);
    if (st == SX_OK)
        st = sx_linkage_scissor_sink_init(&sink, c, topo, L, streamed, err, sizeof err);
    sx_linkage_options opt = sx_linkage_options_default();
    opt.row_sink = sx_linkage_scissor_sink_row;
    opt.sink_ctx = &sink;
    opt.last_kinematics = 1;
    sx_linkage_result *lr = NULL;
    if (st == SX_OK)
        st = sx_linkage_solve(L, &opt, &lr, &stats, err, sizeof err);
    sx_test_true(st == SX_OK && lr->last_kinematics, "%s streamed: %s", file, err);
    if (st == SX_OK && whole != NULL) {
        const size_t n = whole->rows, hp = (size_t)topo->point_count * SX_HINGE_FIELDS;
        const size_t fj = (size_t)topo->joint_count * 2;
        int same = streamed->rows == n && streamed->unit_angles == whole->unit_angles;
        same = same && memcmp(streamed->t, whole->t, n * sizeof(double)) == 0 &&
               memcmp(streamed->theta, whole->theta, n * sizeof(double)) == 0 &&
               memcmp(streamed->omega, whole->omega, n * sizeof(double)) == 0 &&
               memcmp(streamed->delta, whole->delta, n * sizeof(double)) == 0 &&
               memcmp(streamed->prism_x, whole->prism_x, n * sizeof(double)) == 0 &&
               memcmp(streamed->drive_force, whole->drive_force, n * sizeof(double)) == 0 &&
               memcmp(streamed->hinge, whole->hinge, n * hp * sizeof(double)) == 0 &&
               memcmp(streamed->force, whole->force, n * fj * sizeof(double)) == 0 &&
               memcmp(streamed->base, whole->base, n * SX_BASE_FIELDS * sizeof(double)) == 0;
        for (size_t k = 0; same && whole->unit_angles && k < n; k++)
            same = memcmp(sx_result_unit_angle(streamed, k, 2), sx_result_unit_angle(whole, k, 2),
                          2 * (size_t)(c->units - 1) * sizeof(double)) == 0;
        sx_test_true(same,
                     "%s: the rows mapped as they come are the whole run's mapped (%zu "
                     "and %zu rows)",
                     file, streamed->rows, n);
        /* a result without every row's bodies and points cannot be mapped afterwards */
        sx_result *again = sx_result_create(topo);
        sx_test_true(sx_linkage_scissor_result(c, topo, L, lr, again, err, sizeof err) ==
                         SX_ERR_INPUT,
                     "%s: the last row's kinematics only: refused by the whole mapping", file);
        sx_result_destroy(again);
    }
    sx_linkage_scissor_sink_free(&sink);
    sx_linkage_result_destroy(lr);
    sx_linkage_destroy(L);
    sx_result_destroy(streamed);
    sx_result_destroy(whole);
    sx_topology_destroy(topo);
    free(c);
}

int main(void)
{
    streamed_rows("paper.ini");
    streamed_rows("tapered-boom.ini");
    static const char *const equal[] = {"paper.ini", "paper-omega0.ini", "folding.ini",
                                        "slider-mass.ini", "units-1.ini", "units-8.ini",
                                        "tip-load.ini", "springs-gravity.ini",
                                        "static-equilibrium.ini", "force-table.ini",
                                        "paper-smooth.ini"};
    for (size_t k = 0; k < sizeof equal / sizeof equal[0]; k++) {
        against_closed_form(equal[k]);
    }
    units_of_their_own("scissor-arch.ini", NULL, 1);
    units_of_their_own("tapered-boom.ini", NULL, 0);
    /* the arch with everything else a case may have: a heavier pole and a thicker one,
     * a slide block, pivot springs, gravity, tip loads (no dampers: the balance is exact) */
    static const char loaded[] =
        "[mechanism]\nunits = 4\npole_length = 0.5\npole_radius = 0.002\npole_mass = 1\n"
        "slider_mass = 0.3\npivot_stiffness = 0.5\npivot_free_angle = 1\n"
        "[unit.1]\na_left = 0.3\na_right = 0.2\nb_left = 0.2\nb_right = 0.3\n"
        "[unit.2]\na_left = 0.3\na_right = 0.2\nb_left = 0.2\nb_right = 0.3\n"
        "[unit.3]\na_left = 0.3\na_right = 0.2\nb_left = 0.2\nb_right = 0.3\na_mass = 1.7\n"
        "b_radius = 0.004\n[unit.4]\na_left = 0.3\na_right = 0.2\nb_left = 0.2\nb_right = 0.3\n"
        "[load]\nslider_force = -60\ngravity_y = -9.81\ntip_force_i_x = 3\ntip_force_j_y = -2\n"
        "[initial]\ntheta = 3.041592653589793\n[run]\ntheta_stop = 1.2\nt_end = 2\n"
        "sample_interval = 0.005\n";
    units_of_their_own("loaded arch", loaded, 1);
    return sx_test_summary("test_linkage_case");
}
