/* test_benchmark_andrews.c -- Andrews' mechanism at t = 0.03 from three sources, component
 * by component (docs/benchmarks-problems.md, "Where the digits go"):
 * - the independent reference (benchmark/andrews_ode.c): the test set's own equations
 *   integrated by rk8pd; checked here against the test set's consistent y0 (its published
 *   accelerations and multipliers at t = 0), against itself at a looser tolerance, and by
 *   its residuals in the test set's equations at t = 0.03;
 * - the published reference (PSIDE, 1e-14): its residuals in the same equations, and what
 *   its own (q, q') imply for its accelerations and multipliers;
 * - the general IC solver (linkage/) on the builder's linkage at tolerance 1e-12: against
 *   the independent reference to 10 significant digits in all 27 components. This check
 *   fails when one mass or inertia of the linkage is changed by 1e-6 relative (checked:
 *   m4 and i6 each; docs). */
#include "benchmark.h"
#include "linkage_solver.h"
#include "sx_test.h"

#include <math.h>
#include <string.h>

/* the independent reference's own error: rk8pd at 1e-14 against 1e-13 differs by at most
 * 2.6e-12 relative (epsilon_rate), against a long-double RK4 of the same equations
 * (256000 steps, Richardson-checked; not in the test) by at most 1.4e-12 */
#define SELF_REL 1e-11
/* at y0 the test set publishes 30-digit accelerations and multipliers: the equations'
 * transcription reproduces them to rounding (measured 3e-16) */
#define Y0_REL 1e-13
/* the independent reference satisfies the equations to rounding (measured <= 4e-15) */
#define RESIDUAL_OWN 1e-12
/* the solver at 1e-12 against the independent reference: 10 digits, the target
 * (measured: at most 5.7e-11, beta_acc; the rates of bodies 3-7 3.6e-11) */
#define SOLVER_TOL 1e-12
#define SOLVER_REL 1e-10
/* the published reference against the independent one, per kind (measured: angles <=
 * 2.7e-10, gamma; rates of beta/Theta 1.3e-10, of the others <= 5.1e-8; accelerations <=
 * 1.3e-6; multipliers <= 1.3e-6, lambda6): the digits the published values carry */
#define PUBLISHED_ANGLE 5e-10
#define PUBLISHED_RATE 1e-7
#define PUBLISHED_INDEX23 2e-6

static double rel_diff(double a, double b)
{
    return fabs(a - b) / fabs(b);
}

static void check_independent(double y[SX_ANDREWS_COMPONENTS])
{
    /* at y0: the test set's consistent initial accelerations and multipliers */
    double acc[7], lambda[6];
    sx_test_true(sx_andrews_accelerations(sx_andrews_y0, acc, lambda) == SX_OK, "y0 solves");
    for (int i = 0; i < 7; i++)
        sx_test_close(acc[i], sx_andrews_y0[14 + i], 1e-9, Y0_REL, "y0: %s",
                      sx_andrews_component_names[14 + i]);
    for (int k = 0; k < 6; k++)
        sx_test_close(lambda[k], sx_andrews_y0[21 + k], 1e-12, Y0_REL, "y0: %s",
                      sx_andrews_component_names[21 + k]);

    long steps = 0, steps_loose = 0;
    double loose[SX_ANDREWS_COMPONENTS];
    sx_test_true(sx_andrews_integrate(SX_ANDREWS_ODE_TOLERANCE, SX_ANDREWS_T_END, y, &steps) ==
                     SX_OK,
                 "independent reference integrates");
    sx_test_true(sx_andrews_integrate(1e-13, SX_ANDREWS_T_END, loose, &steps_loose) == SX_OK,
                 "independent reference at 1e-13 integrates");
    sx_test_true(steps > steps_loose && steps_loose > 100, "steps %ld at 1e-14, %ld at 1e-13",
                 steps, steps_loose);
    for (int i = 0; i < SX_ANDREWS_COMPONENTS; i++)
        sx_test_rel(loose[i], y[i], SELF_REL, "independent 1e-13 vs 1e-14: %s",
                    sx_andrews_component_names[i]);
    sx_andrews_residual r;
    sx_andrews_residuals(y, &r);
    sx_test_true(r.position < 1e-14 && r.velocity < RESIDUAL_OWN && r.acceleration < RESIDUAL_OWN &&
                     r.dynamics < RESIDUAL_OWN,
                 "independent reference's residuals: position %.2g m, velocity %.2g, "
                 "acceleration %.2g, dynamics %.2g",
                 r.position, r.velocity, r.acceleration, r.dynamics);
    sx_test_true(sx_andrews_integrate(0, 0.03, loose, NULL) == SX_ERR_INPUT, "tolerance 0 refused");
    sx_test_true(sx_andrews_integrate(1e-10, 2, loose, NULL) == SX_ERR_INPUT, "t_end 2 refused");
}

/* The published reference: positions and the dynamics hold, its accelerations and
 * multipliers break the acceleration constraint; recomputed from its own (q, q') they
 * land on the independent reference, not on the published values. */
static void check_published(const double y[SX_ANDREWS_COMPONENTS])
{
    const double *pub = sx_andrews_reference;
    sx_andrews_residual r;
    sx_andrews_residuals(pub, &r);
    sx_test_true(r.position < 1e-15 && r.dynamics < 1e-9,
                 "published: position %.2g m, dynamics %.2g", r.position, r.dynamics);
    sx_test_true(r.velocity > 1e-11 && r.velocity < 1e-9, "published: velocity residual %.2g",
                 r.velocity);
    sx_test_true(r.acceleration > 1e-8, "published: acceleration residual %.2g (inconsistent)",
                 r.acceleration);
    double acc[7], lambda[6];
    sx_test_true(sx_andrews_accelerations(pub, acc, lambda) == SX_OK, "published (q, q') solves");
    for (int k = 0; k < 6; k++) {
        /* from the published (q, q'): within 5e-9 of the independent multipliers (measured
         * <= 2.8e-9, lambda2: the published q, q' carry ~10 digits), 7e-8 .. 1.3e-6 from
         * the published ones */
        sx_test_rel(lambda[k], y[21 + k], 5e-9, "lambda%d from the published (q, q')", k + 1);
        sx_test_true(rel_diff(lambda[k], pub[21 + k]) > 5e-8,
                     "lambda%d: the published value is not its state's (%.2g)", k + 1,
                     rel_diff(lambda[k], pub[21 + k]));
    }
    for (int i = 0; i < SX_ANDREWS_COMPONENTS; i++) {
        const double tol = i < 7 || i == 7 || i == 8 ? PUBLISHED_ANGLE
                           : i < 14                  ? PUBLISHED_RATE
                                                     : PUBLISHED_INDEX23;
        sx_test_rel(pub[i], y[i], tol, "published vs independent: %s",
                    sx_andrews_component_names[i]);
    }
}

/* the solver's 27 quantities at the last row (as cli/cmd_benchmark.c extracts them) */
static int solver_quantities(double y[SX_ANDREWS_COMPONENTS], double *energy_residual)
{
    sx_linkage *L = NULL;
    if (sx_benchmark_andrews(&L) != SX_OK)
        return 0;
    sx_linkage_options opt = sx_linkage_options_default();
    opt.tolerance = SOLVER_TOL;
    sx_linkage_result *res = NULL;
    sx_linkage_stats stats;
    char err[SX_ERRLEN];
    int ok = sx_linkage_solve(L, &opt, &res, &stats, err, sizeof err) == SX_OK;
    if (ok) {
        const size_t last = res->rows - 1;
        ok = fabs(res->t[last] - SX_ANDREWS_T_END) < 1e-12;
        double phi[8] = {0}, omega[8] = {0}, alpha[8] = {0}, reaction[3][2];
        for (int b = 1; b <= 7; b++) {
            const double *q = sx_linkage_result_body(res, last, b);
            phi[b] = q[SX_LB_PHI];
            omega[b] = q[SX_LB_OMEGA];
            alpha[b] = q[SX_LB_ALPHA];
        }
        static const char *const e_joints[3] = {"E3", "E4", "E6"};
        for (int k = 0; k < 3; k++) {
            const double *f =
                sx_linkage_result_reaction(res, last, sx_linkage_find_joint(L, e_joints[k]));
            reaction[k][0] = f[SX_LJ_FX];
            reaction[k][1] = f[SX_LJ_FY];
        }
        sx_benchmark_andrews_quantities(phi, omega, alpha, (const double(*)[2])reaction, y);
        *energy_residual = stats.energy_residual;
    } else {
        fprintf(stderr, "andrews: %s\n", err);
    }
    sx_linkage_result_destroy(res);
    sx_linkage_destroy(L);
    return ok;
}

static void check_solver(const double ref[SX_ANDREWS_COMPONENTS])
{
    double y[SX_ANDREWS_COMPONENTS], energy = NAN;
    sx_test_true(solver_quantities(y, &energy), "the solver runs Andrews to t = 0.03");
    double worst = 0;
    for (int i = 0; i < SX_ANDREWS_COMPONENTS; i++) {
        sx_test_rel(y[i], ref[i], SOLVER_REL, "solver vs independent: %s",
                    sx_andrews_component_names[i]);
        if (rel_diff(y[i], ref[i]) > worst)
            worst = rel_diff(y[i], ref[i]);
    }
    printf("andrews: solver at %.0e vs the independent reference: %.2f digits (worst), "
           "energy residual %.2g\n",
           SOLVER_TOL, -log10(worst), energy);
}

int main(void)
{
    double independent[SX_ANDREWS_COMPONENTS];
    check_independent(independent);
    check_published(independent);
    check_solver(independent);
    return sx_test_summary("test_benchmark_andrews");
}
