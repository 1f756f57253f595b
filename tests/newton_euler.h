/* newton_euler.h -- test-side global Newton-Euler solve of all bodies at once: an
 * independent second derivation of every hinge force for the recursive solver. */
#ifndef SX_TEST_NEWTON_EULER_H
#define SX_TEST_NEWTON_EULER_H

#include "mechanism.h"

/* At (theta, omega, delta) with kinematics from finite differences of docs/model.md's closed
 * forms: solve the 6N+2 equations (3 per pole, 2 for K0) for the 3N joint forces and
 * prism_x in the least-squares sense. force[2*joint_count], returns the residual norm
 * of the equations (N), or -1 on failure. */
double sx_test_newton_euler(const sx_case *c, const sx_topology *topo, double theta,
                            double omega, double delta, double *force, double *prism_x);

#endif
