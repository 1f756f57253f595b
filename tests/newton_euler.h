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

/* The same at time t with every load of the case: gravity on the pole centres and K0,
 * the pivot torques -k_p (theta - theta_free) - c_p omega (+ on a_t, - on b_t), the drive
 * F(t) (*drive gets it); in motion mode F is one more unknown of the (then square)
 * system: *drive gets the solve's F, an independent inverse dynamics. */
double sx_test_newton_euler_at(const sx_case *c, const sx_topology *topo, double t,
                               double theta, double omega, double delta, double *force,
                               double *prism_x, double *drive);

#endif
