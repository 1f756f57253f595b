/* odesim_test_util.h -- helpers and tolerances shared by the odesim tests. */
#ifndef SX_ODESIM_TEST_UTIL_H
#define SX_ODESIM_TEST_UTIL_H

#include "odesim.h"
#include "sx_test.h"
#include "sx_test_case.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Joint separation: the one-step drift of the hinge points before ERP pulls them back,
 * O(dt^2) (measured 1.4e-5 m at dt = 1e-3, 8.6e-7 m at 2.5e-4 on the paper case):
 * bound SEPARATION_PER_DT2 * dt^2 with 40 % headroom. */
#define SEPARATION_PER_DT2 20.0 /* m/s^2: 2e-5 m at dt = 1e-3 */
/* Massive K0: F + f_y(on K0 by b_1) - m_K0 a_y is exact in one ODE step up to the
 * CFM slip and rounding; forces here reach 7e3 N. */
#define K0_RESIDUAL_TOL 1e-6 /* N */
/* Statics: the chain at rest must keep theta to rounding of a 0.25 s run. */
#define STATIC_THETA_TOL 1e-10 /* rad */
#define STATIC_OMEGA_TOL 1e-8  /* rad/s */
/* Statics forces of 10-40 N: the CFM warm-up transient (1e-7 N at steps 3-4) times the
 * factor 4 of the warm-up extrapolation to row 0 (measured 1.07e-6 N there). */
#define STATIC_FORCE_TOL 1e-5 /* N */
/* Energy: the work of the loads against the kinetic energy, leapfrog-read; measured
 * 3e-6 on the paper case at dt = 1e-4 (the stiff last millisecond), O(dt^2). */
#define ENERGY_TOL 2e-5
/* Self-convergence: observed order of theta and of |f_k1| between dt, dt/2, dt/4;
 * second order expected, measured 1.99-2.00. */
#define ORDER_MIN 1.85

static inline sx_result *run(const sx_case *c, const sx_topology *topo, const sx_odesim_options *o,
                      sx_odesim_stats *stats)
{
    char err[SX_ERRLEN];
    sx_result *r = sx_result_create(topo);
    sx_status st = sx_odesim_run(c, topo, o, r, stats, err, sizeof err);
    if (st != SX_OK) {
        fprintf(stderr, "%s: %s\n", c->path, err);
        exit(1);
    }
    return r;
}

static inline int joint_index(const sx_topology *topo, const char *name)
{
    for (int j = 0; j < topo->joint_count; j++) {
        if (strcmp(topo->joints[j].name, name) == 0) {
            return j;
        }
    }
    fprintf(stderr, "no joint %s\n", name);
    exit(1);
}

#endif
