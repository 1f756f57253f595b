/* test_linkage_scissor.c -- the general IC solver (linkage/) against the paper's closed
 * form (analytic/) on the scissor chain: the chain built through the linkage builder
 * (linkage_chain.h) from each equal-units case, theta(t) on the common sample grid, the
 * stop time, and every hinge force (the same joints, the same sign convention). Two
 * independent derivations: absolute coordinates and Newton on the loop equations against
 * the closed-form geometry and the unit-by-unit force solve.
 * SX_VALGRIND_SKIP: 22 whole runs, 133 s under memcheck (the solver's code paths run there in
 * test_linkage_solver; this test runs under ASan+UBSan). */
#include "analytic.h"
#include "linkage_chain.h"
#include "linkage_solver.h"
#include "sx_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The targets: theta within 1e-11 rad, every hinge force within 1e-10 of its
 * peak. Measured (paper case, both at rk8pd 1e-12): see the printed line. */
#define THETA_TOL 1e-11
#define FORCE_TOL 1e-10
#define STOP_TIME_TOL 1e-12 /* s */
#define SAMPLE_INTERVAL 0.005 /* s */
#define NEWTON_PER_EVALUATION_MAX 0.25
#define CONSTRAINT_RESIDUAL_MAX 1.5e-15 /* m: the paper chain's lengths ~1 m */

static void compare_case(const char *file)
{
    char path[1024], err[SX_ERRLEN];
    snprintf(path, sizeof path, "%s/cases/%s", SX_DATA_DIR, file);
    sx_case *c = malloc(sizeof *c);
    if (c == NULL || sx_case_read(path, c, err, sizeof err) != SX_OK) {
        sx_test_true(0, "%s: %s", file, err);
        free(c);
        return;
    }
    /* both models on a 5 ms grid (the cases' 1 ms would make this test ~4x slower: rk8pd
     * takes at most a step per sample there); the comparison is row by row on it */
    c->sample_interval = fmax(c->sample_interval, SAMPLE_INTERVAL);
    sx_topology *topo = sx_topology_create(c->units);
    sx_result *ref = sx_result_create(topo);
    sx_analytic_options aopt = sx_analytic_default_options(c);
    sx_analytic_stats astats;
    sx_status st = sx_analytic_run(c, topo, &aopt, ref, &astats, err, sizeof err);
    sx_test_true(st == SX_OK, "%s: analytic: %s", file, err);
    chain_spec spec = {c->units, c->pole_length, c->pole_mass, sx_case_pole_inertia(c),
                       c->slider_mass, c->slider_force, c->theta0, c->omega0, c->theta_stop,
                       c->t_end, c->sample_interval, c->tolerance,
                       {c->gravity[0], c->gravity[1]}, {c->tip_force_i[0], c->tip_force_i[1]},
                       {c->tip_force_j[0], c->tip_force_j[1]}, c->pivot_stiffness,
                       c->pivot_free_angle, c->pivot_damping,
                       c->drive_mode == SX_DRIVE_FORCE ? NULL : c};
    sx_linkage *L = chain_build(&spec);
    sx_linkage_result *r = NULL;
    sx_linkage_stats stats;
    st = sx_linkage_solve(L, NULL, &r, &stats, err, sizeof err);
    sx_test_true(st == SX_OK, "%s: linkage: %s", file, err);
    if (st == SX_OK && r != NULL) {
        sx_test_true(r->rows == ref->rows, "%s: rows %zu vs %zu", file, r->rows, ref->rows);
        sx_test_abs(stats.t_stop, astats.run.t_stop, STOP_TIME_TOL, "%s: stop time", file);
        const size_t rows = r->rows < ref->rows ? r->rows : ref->rows;
        double theta_err = 0.0, force_err = 0.0, peak = astats.run.peak_force;
        for (size_t k = 0; k < rows; k++) {
            theta_err = fmax(theta_err, fabs(r->input[3 * k] - ref->theta[k]));
            for (int j = 0; j < topo->joint_count; j++) {
                const int lj = sx_linkage_find_joint(L, topo->joints[j].name);
                const double *f = sx_linkage_result_reaction(r, k, lj);
                const double *g = sx_result_force(ref, k, j);
                force_err = fmax(force_err, hypot(f[0] - g[0], f[1] - g[1]));
            }
        }
        sx_test_abs(theta_err, 0.0, THETA_TOL, "%s: theta vs the closed form (rad)", file);
        sx_test_abs(force_err / peak, 0.0, FORCE_TOL, "%s: hinge forces vs the closed form, of "
                    "the peak %g N", file, peak);
        printf("%s: theta error %.3g rad, hinge force error %.3g of the peak %.6g N, stop time "
               "error %.3g s, %zu rows\n", file, theta_err, force_err / peak, peak,
               fabs(stats.t_stop - astats.run.t_stop), rows);
        /* the cost's structure (linkage/solve.c): Newton's third-order guess closes the
         * loops at most evaluations (here 0.18 iterations per evaluation besides the
         * written rows' step; the second order: 0.32), and a written row takes a Newton
         * step, its loops closed to rounding (before: up to 1e-14 of the length scale) */
        const double per_evaluation = /* less the written rows' step each */
            (double)(stats.newton_iterations - (long)r->rows) /
            (double)(stats.evaluations > 0 ? stats.evaluations : 1);
        printf("%s: %.3f Newton iterations per evaluation (%ld, %zu rows, %ld evaluations), "
               "constraint residual %.3g m\n", file, per_evaluation, stats.newton_iterations,
               r->rows, stats.evaluations, stats.max_constraint_residual);
        if (strcmp(file, "paper.ini") == 0) {
            sx_test_true(per_evaluation < NEWTON_PER_EVALUATION_MAX,
                         "%s: %.3f Newton iterations per evaluation, expected < %g", file,
                         per_evaluation, NEWTON_PER_EVALUATION_MAX);
            sx_test_abs(stats.max_constraint_residual, 0.0, CONSTRAINT_RESIDUAL_MAX,
                        "%s: the written rows' constraint residual (m)", file);
        }
    }
    sx_linkage_result_destroy(r);
    sx_linkage_destroy(L);
    sx_result_destroy(ref);
    sx_topology_destroy(topo);
    free(c);
}

int main(void)
{
    static const char *const cases[] = {"paper.ini", "paper-omega0.ini", "folding.ini",
                                        "slider-mass.ini", "units-1.ini", "units-8.ini",
                                        "tip-load.ini", "springs-gravity.ini",
                                        "static-equilibrium.ini", "force-table.ini",
                                        "paper-smooth.ini"};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++)
        compare_case(cases[k]);
    return sx_test_summary("test_linkage_scissor");
}
